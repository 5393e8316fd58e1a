"""The certification seam: a criterion with a margin and a bound on how far it moves.

A :class:`Certifiable` says, for one criterion,

* ``margin(robot, positions, rotations, thetas)`` — the signed margin at many poses in one
  batched compiled call: > 0 only where the criterion holds strictly, and ``−margin`` a lower
  bound of the distance of the required point to the set when it is negative (−∞: no proof);
* ``set_motion(robot, delta)`` — the Hausdorff motion of the set the margin is measured to,
  from the unit-wrench motions δ_i (K, m) of :mod:`.bounds`: ``max_i δ_i`` for the hull of the
  unit wrenches (closure), ``Σ τ_i δ_i`` for the available wrench set with tensions in
  ``[t_min, t_max]``, ``τ_i = max(|t_min,i|, |t_max,i|)`` (static, feasible);
* ``point_motion(robot, geo, half, phi)`` — how far the required points (gravity, the required
  wrenches, an inertial wrench) move over a box, in the same normalised space, shape (K,);
* ``point_scale(robot, geo)`` — a bound of ``max |x|`` for the rounding slack;
* ``weighted`` — the margin takes per-pose positive ``weights`` (N, m) of the wrenches, which the
  certificate sets to ``1/δ_i`` of the box: closure is the same for any positive scaling of the
  wrenches (``0 ∈ int conv{α_i w_i}`` iff the w_i positively span), the scaled hull moves by at
  most ``max_i α_i δ_i = 1``, and the slowest-moving wrenches count the most. Measured on
  IPAnema 1 (2,000 poses, boxes of 1 cm): the margin over the bound is 1.17–1.80 times (10th–90th
  percentile) that of the unscaled hull.

The three criteria here are closure, static and feasible; a later one (dynamic feasibility: the
inertial wrench's motion over the box in ``point_motion``) registers itself with
:func:`register`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..cone.columns import MOTIONS
from ..criteria.feasible import STATIC as _STATIC
from ..criteria.feasible import (
    check_finite_limits,
    gravity_of,
    require,
    required_wrenches,
)
from ..feasible import feasible_poses
from ..model.structure import CABLE_LENGTH_REL, KERNEL_MOTION, structure_matrices
from .hull import hull_margin

__all__ = ["CERTIFIABLE", "Certifiable", "get", "kernel_motion", "register"]


def kernel_motion(robot) -> tuple[str, int]:
    """(the kernels' motion name, its code) of the robot (:data:`KERNEL_MOTION`, ``MOTIONS``)."""
    name = KERNEL_MOTION[robot.motion]
    return name, MOTIONS[name][0]


@dataclass(frozen=True)
class Certifiable:
    """One criterion the certificate can prove (module docstring)."""

    name: str
    title: str
    margin: Callable[..., np.ndarray]
    set_motion: Callable[[Any, np.ndarray], np.ndarray]
    set_scale: Callable[[Any, np.ndarray], float]
    point_motion: Callable[..., np.ndarray]
    point_scale: Callable[..., float]
    check: Callable[[Any], None] = lambda robot: None
    aliases: tuple[str, ...] = ()
    weighted: bool = False
    #: ``targets(robot, centres, orient)`` → ``[(μ, b, t_min, t_max, t*), …]``, one per required
    #: point: μ (K, m) the centre's QP tensions (NaN where infeasible), b (n,), the limits (m,)
    #: and t* (K, m) the QP's least-violation tensions, for the proofs of :mod:`.affine` and
    #: :mod:`.separate` at one orientation cell (None: no such proofs).
    targets: Callable[..., list] | None = None


CERTIFIABLE: dict[str, Certifiable] = {}


def register(c: Certifiable) -> Certifiable:
    for key in (c.name, *c.aliases):
        CERTIFIABLE[key] = c
    return c


def get(name: str) -> Certifiable:
    from ..errors import ArgumentError

    try:
        return CERTIFIABLE[name]
    except KeyError:
        names = ", ".join(sorted({c.name for c in CERTIFIABLE.values()}))
        raise ArgumentError(
            "criterion", f"expected one of {names} (criteria with a margin), got {name!r}"
        ) from None


def _kernel_margin(robot, positions, rotations, thetas, lo, hi, wrenches, gravity: bool):
    motion, code = kernel_motion(robot)
    mass, com, g = gravity_of(robot) if gravity else (0.0, np.zeros(3), np.zeros(3))
    res = feasible_poses(
        motion,
        robot.anchors,
        robot.attachments if code in (1, 3) else None,
        positions,
        lo,
        hi,
        wrenches,
        rotations=rotations if code == 3 else None,
        thetas=thetas if code == 1 else None,
        mass=mass,
        com=com,
        gravity=g,
        margin=True,
        min_length=CABLE_LENGTH_REL * robot.scale,
        moment_length=float(robot.moment_length) if code in (1, 3) else 1.0,
    )
    return np.asarray(res.margin)


def _no_motion(robot, geo, half, phi):
    return np.zeros(half.shape[0])


def _gravity_motion(with_requirements: bool):
    def motion(robot, geo, half, phi):
        if not geo.rigid or phi == 0.0:
            return np.zeros(half.shape[0])
        mass, com, g = gravity_of(robot)
        c = np.zeros(3)
        c[: len(com)] = com
        f = 0.0
        if with_requirements:
            X = required_wrenches(robot)
            nf = 2 if robot.motion == "planar" else 3
            f = float(np.max(np.linalg.norm(X[:, :nf], axis=1)))
        mg = mass * float(np.linalg.norm(g))
        dx = phi * (mg * np.linalg.norm(c - geo.centre) + np.linalg.norm(geo.centre) * f) / geo.L
        return np.full(half.shape[0], dx)

    return motion


def _gravity_scale(with_requirements: bool):
    def scale(robot, geo):
        mass, com, g = gravity_of(robot)
        c = np.zeros(3)
        c[: len(com)] = com
        mg = mass * float(np.linalg.norm(g))
        s = mg * (1.0 + np.linalg.norm(c - geo.centre) / geo.L)
        if with_requirements:
            X = required_wrenches(robot)
            nf = 2 if robot.motion == "planar" else 3
            f = np.linalg.norm(X[:, :nf], axis=1)
            t = np.linalg.norm(X[:, nf:], axis=1)
            s += float(np.max(f * (1.0 + np.linalg.norm(geo.centre) / geo.L) + t / geo.L))
        return float(s)

    return scale


def _closure_margin(robot, positions, rotations, thetas, weights=None):
    _, code = kernel_motion(robot)
    orient = rotations if code == 3 else thetas if code == 1 else None
    W, valid = structure_matrices(robot, positions, orient, normalized=True, centred=True)
    rows = W.transpose(0, 2, 1)
    if weights is not None:
        rows = rows * weights[:, :, None]
    s = hull_margin(np.ascontiguousarray(rows))
    s[~valid] = -np.inf
    return s


def _centre_positions(robot, centres):
    return centres[:, :2] if robot.motion in ("planar", "planar-point") else centres


def _orient_arg(robot, orient):
    return orient if robot.motion in ("planar", "spatial") else None


#: The static / feasible certificate starts from the QP tensions nearest
#: ``t_min + STATIC_REFERENCE (t_max − t_min)``: the first-order term grows with the tensions,
#: and so does the room to t_min: on CoGiRo at 100k boxes 0.05, 0.15 and 0.5 prove 388, 386 and
#: 383 m³ (the compass search of :mod:`.affine` moves μ anyway); 0.5 is the QP's ``"mid"``.
STATIC_REFERENCE: float = 0.5


def _closure_targets(robot, centres, orient):
    """μ nearest the middle of [1, CLOSURE_SPAN] with W₀ μ = 0 (the tension QP)."""
    from ..model.robot import CableRobot
    from ..tensions import tensions
    from .affine import CLOSURE_SPAN

    twin = CableRobot.from_arrays(
        robot.motion,
        robot.anchors,
        robot.attachments if robot.motion in ("planar", "spatial") else None,
        tension_limits=np.tile([1.0, CLOSURE_SPAN], (robot.m, 1)),
        gravity=None,
    )
    P = _centre_positions(robot, centres)
    res = tensions(twin, P, _orient_arg(robot, orient), np.zeros(robot.n), reference="mid")
    mu = np.where(res.feasible[:, None], res.tensions, np.nan)
    m = robot.m
    return [(mu, np.zeros(robot.n), np.zeros(m), np.full(m, np.inf), res.tensions)]


def _feasible_targets(static: bool):
    def targets(robot, centres, orient):
        """μ nearest the middle of the limits supplying each required point (the tension QP)."""
        from ..dynamics import cable_wrenches
        from ..tensions import tensions
        from ..tensions.distribution import centred_wrenches

        lim = np.asarray(robot.tension_limits, dtype=float)
        P = _centre_positions(robot, centres)
        o = _orient_arg(robot, orient)
        ext = [None] if static else list(required_wrenches(robot))
        out = []
        for w in ext:
            bphys = cable_wrenches(robot, P[:1], o, wrenches=w)  # constant over p at one R
            b = centred_wrenches(robot, o, bphys)[0]
            ref = lim[:, 0] + STATIC_REFERENCE * (lim[:, 1] - lim[:, 0])
            res = tensions(robot, P, o, np.broadcast_to(bphys[0], (len(P), robot.n)),
                           reference=ref)  # fmt: skip
            mu = np.where(res.feasible[:, None], res.tensions, np.nan)
            out.append((mu, b, lim[:, 0], lim[:, 1], res.tensions))
        return out

    return targets


def _tau(robot):
    return np.max(np.abs(np.asarray(robot.tension_limits, dtype=float)), axis=1)


def _feasible_margin(static: bool):
    def margin(robot, positions, rotations, thetas):
        lim = np.asarray(robot.tension_limits, dtype=float)
        X = np.zeros((1, robot.n)) if static else required_wrenches(robot)
        return _kernel_margin(robot, positions, rotations, thetas, lim[:, 0], lim[:, 1], X, True)

    return margin


def _aws_motion(robot, delta):
    return delta @ _tau(robot)


def _aws_scale(robot, wnorm):
    return float(_tau(robot) @ wnorm)


CLOSURE = register(
    Certifiable(
        name="closure",
        title="wrench closure (signed distance of 0 to the hull of the unit wrenches)",
        margin=_closure_margin,
        set_motion=lambda robot, delta: np.max(delta, axis=1),
        set_scale=lambda robot, wnorm: float(np.max(wnorm)),
        point_motion=_no_motion,
        point_scale=lambda robot, geo: 0.0,
        aliases=("wrench_closure",),
        weighted=True,
        targets=_closure_targets,
    )
)


def _capacity(static: bool, name: str, title: str, check, alias: str) -> Certifiable:
    """The static or the wrench-feasible workspace: the capacity margin of gravity alone, or of
    gravity and the required wrenches (every part takes the flag)."""
    return Certifiable(
        name=name,
        title=title,
        margin=_feasible_margin(static=static),
        set_motion=_aws_motion,
        set_scale=_aws_scale,
        point_motion=_gravity_motion(with_requirements=not static),
        point_scale=_gravity_scale(with_requirements=not static),
        check=check,
        aliases=(alias,),
        targets=_feasible_targets(static=static),
    )


STATIC = register(
    _capacity(
        True, "static", "static workspace (capacity margin of gravity alone)",
        lambda robot: require(_STATIC, robot), "static_workspace",
    )
)  # fmt: skip
FEASIBLE = register(
    _capacity(
        False, "feasible",
        "wrench-feasible workspace (capacity margin of gravity and the required wrenches)",
        check_finite_limits, "wrench_feasible",
    )
)  # fmt: skip
