"""The ``[design]`` table of a robot file: what a geometry optimisation may change, and how.

Schema (``cablespan design FILE``; the optimiser is :mod:`cablespan.design`)::

    [design]
    objective = "volume"        # what is MAXIMISED:
                                #   "volume"   the area (planar) / volume (spatial) of criterion's
                                #              workspace in the [sweep] box, m² / m³, on a grid;
                                #   "fraction" the fraction of the [design.task] box where
                                #              criterion holds, 0 … 1;
                                #   "margin"   the worst per-pose margin over the task box
                                #              (a criterion with a margin: feasible, static)
    criterion = "closure"       # any registered criterion (cablespan.criteria.get)
    resolution = 0.05           # optional: the objective grid's step (m); default: the box's own
    points = "grid"             # optional: where the objective looks: "grid" (cell centres, the
                                #   default) or "lattice" (as many points of a low-discrepancy
                                #   Kronecker sequence: no aliasing with slanted faces)
    optimiser = "cma"           # optional: "cma" (CMA-ES, default) or "differential_evolution"
    population = 12             # optional: candidates per generation (default: the optimiser's)
    sigma = 0.25                # optional: CMA-ES initial step, a fraction of each bound's width

    [design.task]               # the task box of "fraction" and "margin" (x, y, and z spatial)
    x = [-1.0, 1.0]
    y = [-1.0, 1.0]
    z = [2.0, 3.0]
    resolution = 0.25           # grid step (m)

    [[design.vary]]             # one table per varied field
    cable = "c1"                # a cable name, or "*" for every cable not tied in this field
    field = "anchor"            # anchor | attachment | tension
    lower = [0.0, 0.0]          # bounds, one per coordinate (d for anchor / attachment,
    upper = [1.0, 1.0]          #   2 for tension [min, max]); lower = upper fixes a coordinate

    [[design.tie]]              # a symmetry: one cable's field follows another's
    cable = "c2"                # the tied cable
    field = "anchor"
    to = "c1"                   # the varied cable it follows
    mirror = ["x"]              # optional: coordinates negated about `centre` (a mirror plane)
    rotate_deg = 0.0            # optional: then a rotation about z through `centre` (degrees)
    centre = [0.0, 0.0, 0.0]    # optional, d numbers (default the origin)

    [design.constraints]        # optional; a design that breaks one is infeasible
    min_length = 0.1            # every cable ≥ this long (m) at every pose of the objective grid
    footprint = { x = [-4, 4], y = [-3, 3] }   # every anchor within these bounds (m)

A tied field is ``centre + Rz(rotate) · S · (source − centre)`` (S negates the mirrored
coordinates); a tension tie copies the limits. The file's own values are the initial design: each
varied coordinate must lie within its bounds. Every error is one line naming the field,
``robot.toml: design.vary[1].lower: expected 3 numbers, got 2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, Field, ValidationError

from ..errors import ConfigError
from ..poses import MAX_LENGTH
from .schema import STRICT, GridBox, Int, Num, pydantic_message

__all__ = ["FIELDS", "OBJECTIVES", "DesignTable", "Tie", "Vary", "check_design"]

#: What a [[design.vary]] may change.
FIELDS = ("anchor", "attachment", "tension")
#: The objectives, each maximised.
OBJECTIVES = ("volume", "fraction", "margin")


class _Vary(BaseModel):
    model_config = STRICT
    cable: str
    field: Literal["anchor", "attachment", "tension"]
    lower: list[Num]
    upper: list[Num]


class _Tie(BaseModel):
    model_config = STRICT
    cable: str
    field: Literal["anchor", "attachment", "tension"]
    to: str
    mirror: list[Literal["x", "y", "z"]] = []
    rotate_deg: Num = 0.0
    centre: list[Num] | None = None


class _Footprint(BaseModel):
    model_config = STRICT
    x: list[Num] | None = None
    y: list[Num] | None = None
    z: list[Num] | None = None


class _Constraints(BaseModel):
    model_config = STRICT
    min_length: Num | None = None
    footprint: _Footprint | None = None


class _Design(BaseModel):
    model_config = STRICT
    objective: Literal["volume", "fraction", "margin"]
    criterion: str
    resolution: Num | None = None
    points: Literal["grid", "lattice"] = "grid"
    optimiser: Literal["cma", "differential_evolution"] = "cma"
    population: Int | None = None
    sigma: Num = 0.25
    task: GridBox | None = None
    vary: list[_Vary] = Field(min_length=1)
    tie: list[_Tie] = []
    constraints: _Constraints | None = None


@dataclass(frozen=True)
class Vary:
    """One varied field of one cable: ``lower[k] ≤ value[k] ≤ upper[k]``."""

    cable: int
    field: str
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    where: str  # the table's location, for messages: ``design.vary[0]``


@dataclass(frozen=True)
class Tie:
    """``cable``'s ``field`` = ``centre + rotation · (source's field − centre)``."""

    cable: int
    field: str
    to: int
    linear: tuple[tuple[float, ...], ...]  # d × d (tension: identity 2 × 2)
    centre: tuple[float, ...]
    where: str


@dataclass(frozen=True)
class DesignTable:
    """A validated ``[design]`` table (see the module docstring).

    Attributes
    ----------
    objective : {"volume", "fraction", "margin"}
        Maximised.
    criterion : str
    box : tuple of (min, max)
        The objective's box: the [sweep] box (volume) or the task box.
    resolution : float
        The objective grid's step (m).
    points : {"grid", "lattice"}
        The objective's points: cell centres, or as many points of a Kronecker sequence.
    vary, ties : tuple
    min_length : float or None
    footprint : tuple of (min, max) or None, one per axis
    optimiser, population, sigma
    """

    objective: str
    criterion: str
    box: tuple[tuple[float, float], ...]
    resolution: float
    vary: tuple[Vary, ...]
    points: str = "grid"
    ties: tuple[Tie, ...] = ()
    min_length: float | None = None
    footprint: tuple[tuple[float, float] | None, ...] | None = None
    optimiser: str = "cma"
    population: int | None = None
    sigma: float = 0.25


def _fail(path: Path | None, where: str, message: str):
    raise ConfigError(path, where, message)


def _interval(path, v: list[float], where: str) -> tuple[float, float]:
    if len(v) != 2:
        _fail(path, where, f"expected [min, max], 2 numbers, got {len(v)}")
    lo, hi = float(v[0]), float(v[1])
    if lo > hi or abs(lo) > MAX_LENGTH or abs(hi) > MAX_LENGTH:
        _fail(path, where, f"expected [min, max] with min ≤ max within ±{MAX_LENGTH:g}, got {v}")
    return lo, hi


def check_design(raw: Any, path: Path | None, robot: Any) -> DesignTable | None:
    """Validate a ``[design]`` table (a dict, or None) against ``robot``; one-line
    :class:`ConfigError` naming the field otherwise."""
    if raw is None:
        return None
    try:
        cfg = _Design.model_validate(raw)
    except ValidationError as exc:
        loc, message = pydantic_message(exc.errors()[0], "kind", ())
        where = "design" + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc)
        raise ConfigError(path, where, message) from None
    d = 2 if robot.motion.startswith("planar") else 3
    axes = ("x", "y", "z")[:d]
    names = {name: i for i, name in enumerate(robot.cable_names)}
    # the objective's box
    if cfg.objective == "volume":
        sweep = robot.default_sweep
        if sweep is None:
            _fail(path, "design.objective", "'volume' is measured in the [sweep] box: add one")
        box, step = sweep.bounds, sweep.resolution
    else:
        t = cfg.task
        if t is None:
            _fail(path, "design.task", f"objective {cfg.objective!r} needs a task box")
        if d == 2 and t.z is not None:
            _fail(path, "design.task.z", "expected no z bounds for a planar robot")
        if d == 3 and t.z is None:
            _fail(path, "design.task", "missing required key 'z'")
        box = tuple(_interval(path, getattr(t, a), f"design.task.{a}") for a in axes)
        step = t.resolution
        if not step > 0:
            _fail(path, "design.task.resolution", f"expected a step > 0 (m), got {step:g}")
    if cfg.resolution is not None:
        if not cfg.resolution > 0:
            _fail(path, "design.resolution", f"expected a step > 0 (m), got {cfg.resolution:g}")
        step = cfg.resolution
    cells = math.prod(max(1.0, (hi - lo) / step) for lo, hi in box)  # a float: never overflows
    if not cells <= 1e7:
        where = "design.resolution" if cfg.resolution is not None else (
            "sweep.resolution" if cfg.objective == "volume" else "design.task.resolution"
        )  # fmt: skip
        _fail(path, where, f"{cells:.3g} points per design: expected ≤ 1e7 (a coarser step)")
    # ties first: "*" in vary means every cable not tied in that field
    ties: list[Tie] = []
    tied: set[tuple[int, str]] = set()
    for k, t in enumerate(cfg.tie):
        where = f"design.tie[{k}]"
        for key in ("cable", "to"):
            if getattr(t, key) not in names:
                _fail(path, f"{where}.{key}", f"expected a cable name, got {getattr(t, key)!r}")
        i, j = names[t.cable], names[t.to]
        if i == j:
            _fail(path, f"{where}.to", f"a cable cannot follow itself ({t.cable!r})")
        if (i, t.field) in tied:
            _fail(path, f"{where}.cable", f"{t.cable!r} {t.field} is tied twice")
        tied.add((i, t.field))
        if t.field == "tension":
            if t.mirror or t.rotate_deg or t.centre is not None:
                _fail(path, where, "a tension tie copies the limits: no mirror, rotate or centre")
            ties.append(Tie(i, t.field, j, ((1.0, 0.0), (0.0, 1.0)), (0.0, 0.0), where))
            continue
        if t.field == "attachment" and not robot.rigid:
            _fail(path, f"{where}.field", "a point mass has no attachments")
        S = np.eye(d)
        for a in t.mirror:
            if a not in axes:
                _fail(path, f"{where}.mirror", f"expected some of {', '.join(axes)}, got {a!r}")
            S[axes.index(a), axes.index(a)] = -1.0
        c, s = math.cos(math.radians(t.rotate_deg)), math.sin(math.radians(t.rotate_deg))
        Rz = np.eye(d)
        Rz[:2, :2] = [[c, -s], [s, c]]
        centre = [0.0] * d if t.centre is None else t.centre
        if len(centre) != d:
            _fail(path, f"{where}.centre", f"expected {d} numbers, got {len(centre)}")
        L = Rz @ S
        L[np.abs(L) < 1e-15] = 0.0  # 90°, 180° rotations: exact zeros, so ties hold exactly
        L[np.abs(np.abs(L) - 1.0) < 1e-15] = np.sign(L[np.abs(np.abs(L) - 1.0) < 1e-15])
        linear = tuple(tuple(map(float, row)) for row in L)
        ties.append(Tie(i, t.field, j, linear, tuple(map(float, centre)), where))
    for t in ties:
        if (t.to, t.field) in tied:
            _fail(path, f"{t.where}.to", "follows a tied cable: tie to the varied one")
    vary: list[Vary] = []
    varied: dict[tuple[int, str], str] = {}
    for k, v in enumerate(cfg.vary):
        where = f"design.vary[{k}]"
        if v.cable != "*" and v.cable not in names:
            _fail(path, f"{where}.cable", f"expected a cable name or '*', got {v.cable!r}")
        if v.field == "attachment" and not robot.rigid:
            _fail(path, f"{where}.field", "a point mass has no attachments: vary its anchors")
        size = 2 if v.field == "tension" else d
        for key in ("lower", "upper"):
            if len(getattr(v, key)) != size:
                n = len(getattr(v, key))
                _fail(path, f"{where}.{key}", f"expected {size} numbers, got {n}")
        lo, hi = np.array(v.lower), np.array(v.upper)
        if np.any(lo > hi):
            _fail(path, where, f"expected lower ≤ upper, got {v.lower} and {v.upper}")
        if np.any(np.abs(np.r_[lo, hi]) > MAX_LENGTH) and v.field != "tension":
            _fail(path, where, f"expected bounds within ±{MAX_LENGTH:g} m")
        if v.field == "tension" and lo[0] < 0:
            _fail(
                path, f"{where}.lower", f"expected tensions ≥ 0 (cables only pull), got {lo[0]:g}"
            )
        cables = (
            [i for i in range(robot.m) if (i, v.field) not in tied]
            if v.cable == "*"
            else [names[v.cable]]
        )
        for i in cables:
            key = (i, v.field)
            if key in tied:
                _fail(path, f"{where}.cable", f"{robot.cable_names[i]!r} {v.field} is tied")
            if key in varied:
                _fail(
                    path,
                    f"{where}.cable",
                    f"{robot.cable_names[i]!r} {v.field} is also varied by {varied[key]}",
                )
            varied[key] = where
            value = _value(robot, i, v.field, d)
            if np.any(value < lo) or np.any(value > hi):
                _fail(
                    path,
                    where,
                    f"cable {robot.cable_names[i]!r}: the file's {v.field} {value.tolist()} "
                    "(the initial design) is outside [lower, upper]",
                )
            vary.append(Vary(i, v.field, tuple(map(float, lo)), tuple(map(float, hi)), where))
    if not any(a != b for v in vary for a, b in zip(v.lower, v.upper, strict=True)):
        _fail(path, "design.vary", "expected at least one coordinate with lower < upper")
    min_length, footprint = None, None
    if cfg.constraints is not None:
        min_length = cfg.constraints.min_length
        if min_length is not None and min_length < 0:
            _fail(path, "design.constraints.min_length", f"expected ≥ 0 (m), got {min_length:g}")
        fp = cfg.constraints.footprint
        if fp is not None:
            if d == 2 and fp.z is not None:
                _fail(path, "design.constraints.footprint.z", "expected no z for a planar robot")
            footprint = tuple(
                None
                if getattr(fp, a) is None
                else _interval(path, getattr(fp, a), f"design.constraints.footprint.{a}")
                for a in axes
            )
    if cfg.population is not None and cfg.population < 4:
        _fail(path, "design.population", f"expected ≥ 4 candidates, got {cfg.population}")
    if not 0 < cfg.sigma <= 1:
        _fail(
            path,
            "design.sigma",
            f"expected 0 < sigma ≤ 1 (of each bound's width), got {cfg.sigma:g}",
        )
    return DesignTable(
        objective=cfg.objective,
        criterion=cfg.criterion,  # checked by cablespan.design (a layer above)
        box=tuple((float(a), float(b)) for a, b in box),
        resolution=float(step),
        vary=tuple(vary),
        points=cfg.points,
        ties=tuple(ties),
        min_length=min_length,
        footprint=footprint,
        optimiser=cfg.optimiser,
        population=cfg.population,
        sigma=float(cfg.sigma),
    )


def _value(robot: Any, i: int, field: str, d: int) -> np.ndarray:
    if field == "anchor":
        return np.asarray(robot.anchors[i, :d], dtype=float)
    if field == "attachment":
        return np.asarray(robot.attachments[i, :d], dtype=float)
    return np.asarray(robot.tension_limits[i], dtype=float)
