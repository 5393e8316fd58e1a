"""The robot file: its schema, loading and validation into a :class:`~cablespan.model.CableRobot`.

A robot is one TOML file. Coordinates in metres, tensions in newtons; keys that take degrees end
in ``_deg``. Frames (docs/criteria.md, "Wrench closure"): anchors ``a_i`` are in the world frame W,
attachments ``b_i`` in the platform frame P, a pose is ``world_T_platform``.

Schema
------
::

    name = "ipanema_1"                       # required, string
    description = "IPAnema 1, 8 cables"      # optional
    motion = "spatial"                       # required: "planar-point" (x, y; n = 2),
                                             #   "planar" (x, y, θ; n = 3),
                                             #   "spatial-point" (x, y, z; n = 3), "spatial" (n = 6)

    [source]                                 # optional; all keys optional strings
    repository = "darwinlau/CASPR"
    commit = "a6971ee"
    file = "data/model_config/models/.../IPAnema_1_cables.xml"
    cable_set = "original"
    notes = "free text: what was changed when transcribing"

    bodies = "data/.../IPAnema_1_bodies.xml" #   the file the [platform] values come from

    [platform]                               # optional; the static / wrench-feasible criteria
    mass = 10.0                              #   kg, > 0
    com = [0.0, 0.0, 0.0]                    #   centre of mass in P, 3 numbers
    inertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]   # about the com, in P; symmetric 3×3, kg m²

    gravity = [0.0, 0.0, -9.81]              # optional, m/s² in W: 3 numbers (spatial), 2
                                             #   (planar); default (0, 0, −9.81) for spatial
                                             #   robots, none for planar ones
    [requirements]                           # optional: the required wrench set of the
    force = [10.0, 10.0, 10.0]               #   wrench-feasible criterion: box half-widths (N),
    moment = [1.0, 1.0, 1.0]                 #   (N·m), and/or wrench vertices (n numbers each);
    wrenches = [[0, 0, -50, 0, 0, 0]]        #   see cablespan.model.requirements
    [geometry]                               # optional: cable diameters, platform shape,
                                             #   obstacles (schema: cablespan.model.shapes)
    [design]                                 # optional: what `cablespan design` may change
                                             #   (schema: cablespan.model.design_table)

    [[cables]]                               # one table per cable, at least one
    name = "c1"                              #   required, unique
    anchor = [-2.0, 1.5, 2.0]                #   required, in W: 2 numbers for planar motions
                                             #   ([x, y]), 3 for spatial ones
    attachment = [-0.06, 0.06, 0.0]          #   in P, same length as anchor; required for
                                             #   "planar"/"spatial", omitted for point masses
    tension = [0.0, 720.0]                   #   optional [min, max], 0 ≤ min ≤ max

    [sweep]                                  # optional: the default sweep (`cablespan sweep FILE`)
    x = [-2.0, 2.0]                          #   bounds per axis [min, max], min ≤ max;
    y = [-1.5, 1.5]                          #   x, y always, z for spatial motions only
    z = [0.0, 2.0]
    resolution = 0.05                        #   grid step in m, > 0 (the same on every axis)
    criterion = "closure"                    #   optional: "closure" (default), "feasible" or
                                             #   "static" (`cablespan sweep --criterion`)
    # orientation: at most one of the following (none = identity / θ = 0)
    rpy_deg = [0.0, 0.0, 0.0]                #   spatial: one orientation, roll-pitch-yaw (degrees)
    theta_deg = 0.0                          #   planar: one orientation θ (degrees)
    [sweep.orientations]                     #   or an orientation set, chosen by `kind`:
    kind = "rpy_grid"                        #   spatial: roll_deg, pitch_deg, yaw_deg = [min, max],
    roll_deg = [-10, 10]                     #     counts = [k_roll, k_pitch, k_yaw] (≥ 1 each)
    pitch_deg = [-10, 10]
    yaw_deg = [0, 0]
    counts = [3, 3, 1]
    # kind = "theta_range": planar; theta_deg = [min, max], count = k
    # kind = "uniform_so3": spatial; count = N, seed = 0 (optional)
    # kind = "tilt_cone":   spatial; max_tilt_deg = 15, count = N, nominal_rpy_deg = [0, 0, 0]
    #                        (optional), seed = 0 (optional)

Point-mass robots have no orientation keys at all.

Internal representation: ``anchors`` and ``attachments`` are always arrays of shape (m, 3); planar
robots store z = 0 (the planar motion is in the world xy plane, θ about z). Point masses have zero
attachments. ``tension_limits`` is an (m, 2) array; a cable without limits gets ``[0, inf]``.

Validation
----------
The file is parsed with :mod:`tomllib` and validated in two steps: pydantic (strict numbers, no NaN
or infinity, no unknown or missing keys, a tagged union for the orientation set) checks each value
against its type; hand-written checks then cover what depends on several values (vector lengths
that depend on ``motion``, duplicate names, min ≤ max, coincident cables). Either step raises a
:class:`~cablespan.errors.ConfigError` of one line, ``file: location: what was expected, what
came``, e.g. ``robots/x.toml: cables[2] ('c3').anchor: expected 3 numbers, got 2``. Fewer
than n + 1 cables is a warning (:func:`warnings.warn`), not an error: no pose of such a robot
is wrench-closure.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
import warnings
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, Field, ValidationError

from ..errors import ArgumentError, ConfigError
from ..poses import MAX_LENGTH, grid_counts
from .design_table import check_design
from .orientation import OrientationSet
from .requirements import FORCE_MOMENT, Requirements, default_gravity
from .robot import MOTIONS, CableRobot, DefaultSweep, PlatformInertia
from .schema import STRICT, GridBox, Int, Num, pydantic_message
from .shapes import load_geometry

__all__ = ["MAX_LOAD", "MAX_MOTION", "identity_hash", "load_robot"]

#: The largest mass (kg), gravity component (m/s²) and required force (N) or moment (N·m) a
#: file may give: far beyond any cable robot, and far from overflow in w_g = m g and the margin.
MAX_LOAD = 1e12

# --------------------------------------------------------------------------------------------------
# pydantic schema (types only; cross-field rules are checked by hand afterwards)
# --------------------------------------------------------------------------------------------------


class _Source(BaseModel):
    model_config = STRICT
    repository: str | None = None
    commit: str | None = None
    file: str | None = None
    cable_set: str | None = None
    bodies: str | None = None
    notes: str | None = None


class _Platform(BaseModel):
    model_config = STRICT
    mass: Num | None = None
    com: list[Num] | None = None
    inertia: list[list[Num]] | None = None


class _Cable(BaseModel):
    model_config = STRICT
    name: str
    anchor: list[Num]
    attachment: list[Num] | None = None
    tension: list[Num] | None = None


class _RpyGrid(BaseModel):
    model_config = STRICT
    kind: Literal["rpy_grid"]
    roll_deg: list[Num]
    pitch_deg: list[Num]
    yaw_deg: list[Num]
    counts: list[Int]


class _ThetaRange(BaseModel):
    model_config = STRICT
    kind: Literal["theta_range"]
    theta_deg: list[Num]
    count: Int


class _UniformSO3(BaseModel):
    model_config = STRICT
    kind: Literal["uniform_so3"]
    count: Int
    seed: Int = 0


class _TiltCone(BaseModel):
    model_config = STRICT
    kind: Literal["tilt_cone"]
    max_tilt_deg: Num
    count: Int
    nominal_rpy_deg: list[Num] = [0.0, 0.0, 0.0]
    seed: Int = 0


_Orientations = Annotated[
    _RpyGrid | _ThetaRange | _UniformSO3 | _TiltCone, Field(discriminator="kind")
]
_ORIENTATION_TAGS = ("rpy_grid", "theta_range", "uniform_so3", "tilt_cone")


class _Sweep(GridBox):
    rpy_deg: list[Num] | None = None
    theta_deg: Num | None = None
    orientations: _Orientations | None = None
    criterion: Literal["closure", "feasible", "static", "dynamic"] | None = None


class _Requirements(BaseModel):
    model_config = STRICT
    force: list[Num] | None = None
    moment: list[Num] | None = None
    wrenches: list[list[Num]] | None = None
    acceleration: list[Num] | None = None
    angular_acceleration: list[Num] | None = None
    velocity: list[Num] | None = None
    angular_velocity: list[Num] | None = None


class _Config(BaseModel):
    model_config = STRICT
    name: str
    description: str = ""
    motion: Literal["planar-point", "planar", "spatial-point", "spatial"]
    source: _Source | None = None
    platform: _Platform | None = None
    gravity: list[Num] | None = None
    requirements: _Requirements | None = None
    cables: list[_Cable] = Field(min_length=1)
    sweep: _Sweep | None = None
    geometry: dict[str, Any] | None = None  # checked by cablespan.model.shapes
    design: dict[str, Any] | None = None  # checked by cablespan.model.design_table


# --------------------------------------------------------------------------------------------------
# Error formatting
# --------------------------------------------------------------------------------------------------
def _cable_label(raw: Any, i: int) -> str:
    name = None
    try:
        name = raw["cables"][i].get("name")
    except (KeyError, IndexError, TypeError, AttributeError):
        pass
    return f"cables[{i}] ({name!r})" if isinstance(name, str) else f"cables[{i}]"


def _location(loc: tuple, raw: Any) -> str:
    parts: list[str] = []
    items = [x for x in loc if x not in _ORIENTATION_TAGS]
    k = 0
    while k < len(items):
        item = items[k]
        if item == "cables" and k + 1 < len(items) and isinstance(items[k + 1], int):
            parts.append(("." if parts else "") + _cable_label(raw, items[k + 1]))
            k += 2
            continue
        if isinstance(item, int):
            parts.append(f"[{item}]")
        else:
            parts.append(("." if parts else "") + str(item))
        k += 1
    return "".join(parts)


def _pydantic_message(err: dict) -> tuple[tuple, str]:
    if err["type"] == "too_short" and tuple(err["loc"]) == ("cables",):
        return ("cables",), "expected at least one cable, got none"
    return pydantic_message(err, "kind", _ORIENTATION_TAGS)


# --------------------------------------------------------------------------------------------------
# Hand-written checks
# --------------------------------------------------------------------------------------------------
class _Checker:
    def __init__(self, path: Path | None, raw: Any):
        self.path = path
        self.raw = raw

    def fail(self, location: str, message: str) -> None:
        raise ConfigError(self.path, location, message)

    def vector(self, v: list[float], length: int, location: str) -> np.ndarray:
        if len(v) != length:
            self.fail(location, f"expected {length} numbers, got {len(v)}")
        return np.asarray(v, dtype=float)

    def length(self, v: list[float], length: int, location: str) -> np.ndarray:
        """A vector of coordinates (m), each within ±MAX_LENGTH."""
        x = self.vector(v, length, location)
        if np.any(np.abs(x) > MAX_LENGTH):
            self.fail(location, f"expected coordinates within ±{MAX_LENGTH:g} m, got {x.tolist()}")
        return x

    def interval(self, v: list[float], location: str, what: str = "min") -> tuple[float, float]:
        lo, hi = self.vector(v, 2, location)
        if lo > hi:
            self.fail(location, f"expected [{what}, max] with {what} ≤ max, got [{lo:g}, {hi:g}]")
        return float(lo), float(hi)


def _check_cables(cfg: _Config, ck: _Checker) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    _, d, rigid = MOTIONS[cfg.motion]
    m = len(cfg.cables)
    anchors = np.zeros((m, 3))
    attachments = np.zeros((m, 3))
    limits = np.tile([0.0, np.inf], (m, 1))
    seen: dict[str, int] = {}
    for i, c in enumerate(cfg.cables):
        label = _cable_label(ck.raw, i)
        if c.name in seen:
            j = seen[c.name]
            ck.fail(f"{label}.name", f"duplicate cable name {c.name!r} (also cables[{j}])")
        seen[c.name] = i
        anchors[i, :d] = ck.length(c.anchor, d, f"{label}.anchor")
        if rigid:
            if c.attachment is None:
                ck.fail(label, f"missing required key 'attachment' (motion {cfg.motion!r})")
            attachments[i, :d] = ck.length(c.attachment, d, f"{label}.attachment")
        elif c.attachment is not None:
            ck.fail(
                f"{label}.attachment",
                f"expected no attachment for a point mass (motion {cfg.motion!r}): omit the key",
            )
        if c.tension is not None:
            lo, hi = ck.interval(c.tension, f"{label}.tension")
            if lo < 0:
                ck.fail(f"{label}.tension", f"expected min ≥ 0 (cables only pull), got {lo:g}")
            limits[i] = lo, hi
    for i in range(m):
        for j in range(i):
            if np.array_equal(anchors[i], anchors[j]) and np.array_equal(
                attachments[i], attachments[j]
            ):
                ck.fail(
                    _cable_label(ck.raw, i),
                    f"same anchor and attachment as {_cable_label(ck.raw, j)}: "
                    "expected distinct cables",
                )
    return anchors, attachments, limits


def _check_orientations(cfg: _Config, sw: _Sweep, ck: _Checker) -> OrientationSet:
    planar = cfg.motion in ("planar-point", "planar")
    rigid = MOTIONS[cfg.motion][2]
    given = [k for k in ("rpy_deg", "theta_deg", "orientations") if getattr(sw, k) is not None]
    if len(given) > 1:
        ck.fail("sweep", f"expected at most one of rpy_deg, theta_deg, orientations; got {given}")
    if not given:
        return OrientationSet()
    key = given[0]
    if not rigid:
        ck.fail(f"sweep.{key}", f"expected no orientation for a point mass (motion {cfg.motion!r})")
    o = sw.orientations
    if planar:
        allowed = ("theta_deg", "theta_range")
    else:
        allowed = ("rpy_deg", "rpy_grid", "uniform_so3", "tilt_cone")
    name = o.kind if o is not None else key
    if name not in allowed:
        where = f"sweep.{key}" + (".kind" if o is not None else "")
        ck.fail(where, f"expected one of {', '.join(allowed)} for motion {cfg.motion!r}")
    rad = math.radians
    if key == "rpy_deg":
        rpy = ck.vector(sw.rpy_deg, 3, "sweep.rpy_deg")
        return OrientationSet(kind="fixed", rpy=tuple(float(rad(a)) for a in rpy))
    if key == "theta_deg":
        return OrientationSet(kind="fixed", theta=rad(sw.theta_deg))
    base = "sweep.orientations"
    if isinstance(o, _RpyGrid):
        ranges = tuple(
            tuple(rad(a) for a in ck.interval(getattr(o, k), f"{base}.{k}"))
            for k in ("roll_deg", "pitch_deg", "yaw_deg")
        )
        counts = ck.vector(o.counts, 3, f"{base}.counts").astype(int)
        if np.any(counts < 1):
            ck.fail(f"{base}.counts", f"expected counts ≥ 1, got {counts.tolist()}")
        return OrientationSet(kind="rpy_grid", ranges=ranges, counts=tuple(int(c) for c in counts))
    if isinstance(o, _ThetaRange):
        lo, hi = ck.interval(o.theta_deg, f"{base}.theta_deg")
        if o.count < 1:
            ck.fail(f"{base}.count", f"expected count ≥ 1, got {o.count}")
        return OrientationSet(kind="theta_range", ranges=((rad(lo), rad(hi)),), counts=(o.count,))
    if o.count < 1:
        ck.fail(f"{base}.count", f"expected count ≥ 1, got {o.count}")
    if o.seed < 0:  # numpy's generators take seeds ≥ 0 only
        ck.fail(f"{base}.seed", f"expected a seed ≥ 0, got {o.seed}")
    if isinstance(o, _UniformSO3):
        return OrientationSet(kind="uniform_so3", count=o.count, seed=o.seed)
    if not 0.0 <= o.max_tilt_deg <= 180.0:
        ck.fail(f"{base}.max_tilt_deg", f"expected 0 ≤ max_tilt_deg ≤ 180, got {o.max_tilt_deg:g}")
    nominal = ck.vector(o.nominal_rpy_deg, 3, f"{base}.nominal_rpy_deg")
    return OrientationSet(
        kind="tilt_cone",
        rpy=tuple(float(rad(a)) for a in nominal),
        max_tilt=rad(o.max_tilt_deg),
        count=o.count,
        seed=o.seed,
    )


def _check_sweep(cfg: _Config, ck: _Checker) -> DefaultSweep | None:
    sw = cfg.sweep
    if sw is None:
        return None
    d = MOTIONS[cfg.motion][1]
    axes = ("x", "y", "z")[:d]
    if d == 2 and sw.z is not None:
        ck.fail("sweep.z", f"expected no z bounds for a planar robot (motion {cfg.motion!r})")
    if d == 3 and sw.z is None:
        ck.fail("sweep", "missing required key 'z'")
    bounds = tuple(ck.interval(getattr(sw, a), f"sweep.{a}") for a in axes)
    for a, (lo, hi) in zip(axes, bounds, strict=True):
        ck.length([lo, hi], 2, f"sweep.{a}")
    if not sw.resolution > 0:
        ck.fail("sweep.resolution", f"expected a step > 0 (metres), got {sw.resolution:g}")
    try:
        grid_counts(bounds, sw.resolution)  # arithmetic: a step too fine for the bounds
    except ArgumentError as exc:
        ck.fail("sweep.resolution", exc.message)
    return DefaultSweep(
        axes=axes,
        bounds=bounds,
        resolution=float(sw.resolution),
        orientations=_check_orientations(cfg, sw, ck),
        criterion=sw.criterion,
    )


def _check_platform(cfg: _Config, ck: _Checker) -> PlatformInertia | None:
    p = cfg.platform
    if p is None:
        return None
    if p.mass is not None and not 0 < p.mass <= MAX_LOAD:
        ck.fail("platform.mass", f"expected a mass > 0 and ≤ {MAX_LOAD:g} (kg), got {p.mass:g}")
    com = None if p.com is None else tuple(ck.length(p.com, 3, "platform.com").tolist())
    inertia = None
    if p.inertia is not None:
        rows = p.inertia
        if len(rows) != 3 or any(len(r) != 3 for r in rows):
            ck.fail("platform.inertia", "expected a 3×3 matrix (3 lists of 3 numbers)")
        I3 = np.asarray(rows, dtype=float)
        if not np.allclose(I3, I3.T, rtol=0, atol=1e-12 * max(1.0, np.abs(I3).max())):
            ck.fail("platform.inertia", "expected a symmetric matrix")
        # an inertia is positive semi-definite (pinocchio refuses anything else)
        lowest = float(np.linalg.eigvalsh((I3 + I3.T) / 2.0).min())
        if lowest < 0.0:
            ck.fail(
                "platform.inertia",
                f"expected a positive semi-definite matrix (kg m²), got an eigenvalue {lowest:g}",
            )
        # symmetric to rounding: keep the exact symmetric part, which pin.Inertia requires
        inertia = tuple(tuple(r) for r in ((I3 + I3.T) / 2.0).tolist())
    return PlatformInertia(mass=p.mass, com=com, inertia=inertia)


def _check_gravity(cfg: _Config, ck: _Checker) -> tuple[float, float, float] | None:
    d = MOTIONS[cfg.motion][1]
    if cfg.gravity is None:
        return default_gravity(cfg.motion)
    g = ck.vector(cfg.gravity, d, "gravity")
    if np.any(np.abs(g) > MAX_LOAD):
        ck.fail("gravity", f"expected components within ±{MAX_LOAD:g} m/s², got {g.tolist()}")
    return (float(g[0]), float(g[1]), float(g[2]) if d == 3 else 0.0)


def _check_requirements(cfg: _Config, ck: _Checker) -> Requirements:
    r = cfg.requirements
    if r is None:
        return Requirements()
    nf, nm = FORCE_MOMENT[cfg.motion]
    if r.moment is not None and nm == 0:
        ck.fail("requirements.moment", f"a point mass (motion {cfg.motion!r}) takes no moment")
    force = () if r.force is None else tuple(ck.vector(r.force, nf, "requirements.force"))
    moment = () if r.moment is None else tuple(ck.vector(r.moment, nm, "requirements.moment"))
    for where, h in (("force", force), ("moment", moment)):
        if any(x < 0 for x in h):
            ck.fail(f"requirements.{where}", f"expected half-widths ≥ 0, got {list(h)}")
    wrenches = tuple(
        tuple(float(x) for x in ck.vector(w, nf + nm, f"requirements.wrenches[{i}]"))
        for i, w in enumerate(r.wrenches or ())
    )
    for where, values in (("force", force), ("moment", moment), ("wrenches", wrenches)):
        if np.any(np.abs(np.asarray(values, dtype=float)) > MAX_LOAD):
            ck.fail(f"requirements.{where}", f"expected values within ±{MAX_LOAD:g} (N, N·m)")
    return Requirements(
        force=tuple(map(float, force)),
        moment=tuple(map(float, moment)),
        wrenches=wrenches,
        **_check_motion(cfg, ck, nf, nm),
    )


#: Largest acceleration (m/s², rad/s²) and velocity (m/s, rad/s) a file may ask for.
MAX_MOTION = 1e6


def _check_motion(cfg: _Config, ck: _Checker, nf: int, nm: int) -> dict:
    """The motion keys of ``[requirements]`` (the dynamic criterion's), one line per error."""
    r, out = cfg.requirements, {}
    for key, size, box in (("acceleration", nf, True), ("angular_acceleration", nm, True),
                           ("velocity", nf, False), ("angular_velocity", nm, False)):  # fmt: skip
        raw = getattr(r, key)
        if raw is None:
            continue
        where = f"requirements.{key}"
        if size == 0:
            ck.fail(where, f"a point mass (motion {cfg.motion!r}) has no angular motion")
        v = ck.vector(raw, size, where)
        if box and np.any(v < 0):
            ck.fail(where, f"expected half-widths ≥ 0, got {v.tolist()}")
        if np.any(np.abs(v) > MAX_MOTION):
            ck.fail(where, f"expected values within ±{MAX_MOTION:g}, got {v.tolist()}")
        out[key] = tuple(float(x) for x in v)
    return out


def identity_hash(data: bytes, geometry: Any = None) -> str:
    """The robot's identity: sha256 of the config file's bytes, and of every mesh file it names.

    A store refuses to resume with another robot by this hash (``robot_hash``). A mesh platform or
    obstacle is read from its own file, so that file's content enters too (its name and the sha256
    of its bytes, :attr:`cablespan.model.shapes.Shape.digest`): editing the mesh changes the hash
    although the config's bytes did not change. A robot without mesh files keeps the hash of its
    file's bytes alone (stores written before still resume).
    """
    digest = hashlib.sha256(data)
    for shape in getattr(geometry, "shapes", ()) if geometry is not None else ():
        if shape.digest:
            digest.update(f"\0mesh {shape.name} sha256 {shape.digest}".encode())
    return digest.hexdigest()


def load_robot(path: str | Path) -> CableRobot:
    """Load and validate a robot config (TOML); see the module docstring for the schema.

    Raises
    ------
    ConfigError
        One line: ``file: location: what was expected, what came``.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(path, None, f"cannot read file: {exc.strerror or exc}") from None
    if not data.strip():
        raise ConfigError(path, None, "empty file: expected a robot config (TOML)")
    try:
        raw = tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ConfigError(path, None, f"expected UTF-8 text, got {exc.reason}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, None, f"TOML syntax error: {exc}") from None
    except RecursionError:  # arrays or tables nested thousands deep
        raise ConfigError(path, None, "TOML syntax error: values nested too deeply") from None
    if "contacts" in raw and "cables" not in raw:
        raise ConfigError(path, None, "a grasp (contacts), not a cable robot: use cablespan grasp")
    try:
        cfg = _Config.model_validate(raw)
    except RecursionError:
        raise ConfigError(path, None, "values nested too deeply for a robot config") from None
    except ValidationError as exc:
        loc, message = _pydantic_message(exc.errors()[0])
        raise ConfigError(path, _location(loc, raw) or None, message) from None
    ck = _Checker(path, raw)
    anchors, attachments, limits = _check_cables(cfg, ck)
    robot = CableRobot(
        motion=cfg.motion,
        anchors=anchors,
        attachments=attachments,
        cable_names=tuple(c.name for c in cfg.cables),
        tension_limits=limits,
        name=cfg.name,
        description=cfg.description,
        platform=_check_platform(cfg, ck),
        gravity=_check_gravity(cfg, ck),
        requirements=_check_requirements(cfg, ck),
        default_sweep=_check_sweep(cfg, ck),
        source=cfg.source.model_dump(exclude_none=True) if cfg.source else {},
        path=path,
        source_hash=hashlib.sha256(data).hexdigest(),
    )
    robot.geometry = load_geometry(cfg.geometry, path, robot)
    robot.design = check_design(cfg.design, path, robot)
    robot.source_hash = identity_hash(data, robot.geometry)
    for w in robot.warnings:
        warnings.warn(f"{path}: {w}", stacklevel=2)
    return robot
