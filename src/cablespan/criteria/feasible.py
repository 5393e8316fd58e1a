"""Wrench feasibility and the static workspace, the second and third workspace criteria.

At a pose with structure matrix W (n × m) and tensions in the box ``t_min ≤ t ≤ t_max`` (each
cable's ``tension = [min, max]``), the cables produce the *available wrench set*
``AWS = {W t}``, a zonotope. With the platform's gravity wrench
``w_g = [m g ; (R c) × m g]`` (mass m, centre of mass c in P, gravity g in W; force first, then
the moment about the platform origin, world frame):

* the pose is in the **static workspace** when ``−w_g ∈ AWS``: some tensions within the limits
  hold the platform still (:func:`static_feasible`, criterion ``static``);
* it is **wrench-feasible** when ``−(w_g + w) ∈ AWS`` for every w of the required wrench set
  (``[requirements]``: a box of forces and moments, and/or wrench vertices;
  :class:`~cablespan.model.requirements.Requirements`). The set is convex and the condition is
  convex in w, so its vertices decide.

The number is the **capacity margin** (Guay, Cardou, Ruiz-Hidalgo & Caro 2014): the smallest
signed Euclidean distance of the points ``−(w_g + w_i)`` to the facets of AWS, positive inside;
the pose is feasible iff it is ≥ 0. The facets come from hyperplane shifting over the
(n − 1)-subsets of the cables (Bouchard, Gosselin & Moore 2010; Gouttefarde & Krut 2010), exact,
with no linearisation and no sampled direction: :mod:`cablespan.feasible` (numpy reference
:func:`cablespan.feasible.capacity_margin`, compiled :func:`cablespan.feasible.feasible_poses`).

Units and the moment reference point. The test runs in the centred normalised wrench space of
wrench closure: every moment (of W, of ``w_g`` and of the required wrenches) taken about the
attachments' centroid ``p + R c̄`` (``c̄ = Σ b_i / m``,
:func:`cablespan.cone.columns.attachment_centroid`) and divided by the characteristic length L
(default ``robot.moment_length``, the largest attachment radius about c̄), so that the margin is
in newtons on every axis. Both steps are one invertible linear map ``T`` of the wrench space,
applied to AWS and to the points together (``W t = −w_e`` iff ``T W t = −T w_e``): no verdict
depends on the unit of length or on where the platform frame's origin is, and since the centred
columns are the same for every frame origin, neither does the margin (about a far frame origin
the moment rows of AWS would be nearly proportional to its force rows: a flat, distorted set).
The required wrenches and gravity are *given* about the platform origin (``[requirements]``
moments are about it): moving the frame moves that point, and the same physical requirement then
reads ``τ' = τ − (R c) × f``. Stores record L in the ``moment_length`` attribute.

Tension limits must be finite: an upper limit of ``inf`` makes AWS unbounded, and the margin
is then not defined; such a robot gets one error naming the cable.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..deprecation import renamed_attribute
from ..errors import ConfigError
from ..feasible import feasible_poses, feasible_tensions, gravity_wrench
from ..model.orientation import rotation_about_z
from ..model.robot import check_finite_limits
from ..model.structure import CABLE_LENGTH_REL, structure_matrices
from ..model.structure import KERNEL_MOTION as _KERNEL_MOTION
from ..model.structure import pose_positions as _positions
from ..model.structure import pose_rotations as _rotations
from ..model.structure import pose_thetas as _thetas
from .base import Criterion, Label, Variable, provides, register

if TYPE_CHECKING:
    from ..model.robot import CableRobot

__all__ = [
    "CAPACITY_FIELDS",
    "STATIC",
    "WRENCH_FEASIBLE",
    "WrenchFeasible",
    "certificate",
    "check_finite_limits",
    "gravity_left_out",
    "gravity_of",
    "require",
    "required_wrenches",
    "static_feasible",
    "stored_gravity_left_out",
    "wrench_feasible",
]


@dataclass(frozen=True)
class WrenchFeasible:
    """Per-pose outcome of :func:`wrench_feasible`.

    Attributes
    ----------
    feasible : ndarray of bool, shape (N,)
        True where every required wrench, gravity included, can be balanced within the limits.
    valid : ndarray of bool, shape (N,)
        False where a cable has zero length (not feasible, capacity margin −inf).
    capacity_margin : ndarray, shape (N,), or None
        Capacity margin (N, in the centred normalised wrench space: moments about the
        attachments' centroid, divided by :attr:`moment_length`): ≥ 0 exactly where feasible;
        −inf where AWS is flat or the pose invalid. Only with ``margin=True``. ``margin`` is
        its deprecated alias.
    wrenches : ndarray, shape (k, n)
        The required external wrenches checked (physical units, without gravity).
    moment_length : float
        L, in m.
    """

    feasible: np.ndarray
    valid: np.ndarray
    capacity_margin: np.ndarray | None
    wrenches: np.ndarray
    moment_length: float

    margin = renamed_attribute("capacity_margin")


def require(criterion: Any, robot: CableRobot) -> None:
    """What ``criterion`` (or each part of a combination) needs from the robot, or one
    :class:`ConfigError` naming the file's field: finite tension limits, the platform's mass."""
    for part in getattr(criterion, "parts", ()) or (criterion,):
        if "tension_limits" in part.needs:
            check_finite_limits(robot, f"criterion {part.short_name}")
        if "mass" in part.needs and "mass" not in provides(robot):
            raise ConfigError(
                getattr(robot, "path", None),
                "platform.mass",
                f"criterion {part.short_name} needs the platform's mass (kg) in a [platform] table",
            )


def _left_out_text(g: np.ndarray) -> str:
    shown = ", ".join(f"{v:g}" for v in g)
    return (
        f"criterion feasible leaves gravity ({shown}) m/s² out: no platform mass is given; add "
        "[platform] mass (kg) to balance the weight, or gravity = [0, 0, 0] if none is meant"
    )


def _feasible_parts(criterion: Any) -> bool:
    return any(p.name == "wrench_feasible" for p in getattr(criterion, "parts", ()) or (criterion,))


def gravity_left_out(criterion: Any, robot: CableRobot) -> str | None:
    """The warning for wrench feasibility on a robot with gravity but no platform mass, or None.

    Such a sweep checks the required wrenches alone: :func:`wrench_feasible` adds no weight
    without a mass. That is a question one may mean (the weight folded into ``[requirements]``,
    a platform too light to matter), so it is answered, with this warning (one line naming the
    file and ``platform.mass``); ``gravity = [0, 0, 0]`` in the file says no gravity is meant
    and silences it. The static criterion needs the mass and refuses such a robot instead
    (:func:`require`): without gravity it asks nothing.
    """
    mass, _, g = gravity_of(robot)
    if not _feasible_parts(criterion) or mass > 0.0 or not np.any(g):
        return None
    return str(ConfigError(getattr(robot, "path", None), "platform.mass", _left_out_text(g)))


def stored_gravity_left_out(criterion: Any, attrs: Any) -> str | None:
    """:func:`gravity_left_out` of a results dataset, from its attributes (``platform_mass``,
    ``gravity``, ``robot_file``), for the summary of a store opened later."""
    if not _feasible_parts(criterion) or "platform_mass" not in attrs or "gravity" not in attrs:
        return None
    try:
        mass, g = float(attrs["platform_mass"]), np.asarray(json.loads(attrs["gravity"]), float)
    except (TypeError, ValueError):
        return None
    if mass > 0.0 or not np.any(g):
        return None
    return str(ConfigError(attrs.get("robot_file") or None, "platform.mass", _left_out_text(g)))


def gravity_of(robot: CableRobot) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com (3,), gravity (3,)) of the robot; mass 0 when it has none."""
    p = getattr(robot, "platform", None)
    mass = 0.0 if p is None or p.mass is None else float(p.mass)
    com = np.zeros(3) if p is None or p.com is None else np.asarray(p.com, dtype=float)
    g = getattr(robot, "gravity", None)
    return mass, com, np.zeros(3) if g is None else np.asarray(g, dtype=float)


def required_wrenches(robot: CableRobot, wrenches: Any = None) -> np.ndarray:
    """The required external wrenches, shape (k, n): ``wrenches`` or the file's requirements."""
    if wrenches is None:
        return robot.requirements.vertices(robot.motion)
    W = np.asarray(wrenches, dtype=float)
    if W.ndim == 1:
        W = W[None]
    if W.ndim != 2 or W.shape[1] != robot.n or W.shape[0] < 1:
        raise ValueError(
            f"wrenches: expected shape (k ≥ 1, {robot.n}) for motion {robot.motion!r}, "
            f"got {W.shape}"
        )
    if not np.all(np.isfinite(W)):
        raise ValueError("wrenches: expected finite numbers, got NaN or infinity")
    return W


def wrench_feasible(
    robot: CableRobot,
    positions: Any,
    orientations: Any = None,
    wrenches: Any = None,
    *,
    margin: bool = False,
    gravity: bool = True,
    moment_length: float | None = None,
) -> WrenchFeasible:
    """Wrench feasibility of ``robot`` at each pose (compiled, parallel over poses).

    The test runs with every moment about the attachments' centroid (module docstring), the
    wrenches mapped there per pose: the verdicts and the margin do not depend on where the
    platform frame's origin is (only on the physical wrenches asked for).

    Parameters
    ----------
    robot : CableRobot
        With finite tension limits on every cable.
    positions : array_like, shape (N, 2) or (N, 3)
        Platform origins in W.
    orientations : optional
        As :func:`cablespan.wrench_closure`: (3, 3) or (N, 3, 3) rotations, planar θ (rad).
    wrenches : array_like, shape (k, n), optional
        Required external wrenches (force N first, then moment N·m about the platform origin, in
        W), gravity excluded. None: the file's ``[requirements]`` (only the zero wrench if it
        has none: the static workspace). Pass ``np.zeros((1, n))`` for the static workspace.
    margin : bool
        Also compute the capacity margin (slower: no early exit).
    gravity : bool
        Add the platform's gravity wrench (its ``[platform]`` mass and com, the file's
        ``gravity``); a robot without a mass has none.
    moment_length : float, optional
        L (m): the moment rows are divided by it (default ``robot.moment_length``).

    Returns
    -------
    WrenchFeasible

    Raises
    ------
    ConfigError
        A cable without finite tension limits [min, max].
    ValueError
        Shapes that do not fit the robot, NaN or infinity, matrices that are not rotations.
    """
    check_finite_limits(robot)
    X = required_wrenches(robot, wrenches)
    L = float(robot.moment_length if moment_length is None else moment_length)
    P = _positions(robot, positions)
    N = P.shape[0]
    if robot.motion in ("planar", "planar-point"):
        thetas, R = _thetas(N, orientations), None
    else:
        thetas, R = None, np.ascontiguousarray(_rotations(robot, N, orientations))
    mass, com, g = gravity_of(robot) if gravity else (0.0, np.zeros(3), np.zeros(3))
    res = feasible_poses(
        _KERNEL_MOTION[robot.motion],
        robot.anchors,
        robot.attachments,
        P,
        robot.tension_limits[:, 0],
        robot.tension_limits[:, 1],
        X,
        rotations=R if robot.motion == "spatial" else None,
        thetas=thetas if robot.motion == "planar" else None,
        mass=mass,
        com=com,
        gravity=g,
        margin=margin,
        min_length=CABLE_LENGTH_REL * robot.scale,
        moment_length=L,
    )
    valid = np.asarray(res.valid, dtype=bool)
    return WrenchFeasible(
        feasible=np.asarray(res.feasible, dtype=bool) & valid,
        valid=valid,
        capacity_margin=None if res.margin is None else np.asarray(res.margin),
        wrenches=X,
        moment_length=L,
    )


def static_feasible(
    robot: CableRobot,
    positions: Any,
    orientations: Any = None,
    *,
    margin: bool = False,
    moment_length: float | None = None,
) -> WrenchFeasible:
    """The static workspace test (criterion ``static``, ``cablespan check --criterion static``)
    at each pose: gravity alone balanced within the tension limits, the file's
    ``[requirements]`` ignored.

    :func:`wrench_feasible` with the zero wrench only and the platform's gravity, after the
    checks of the ``static`` criterion (:func:`require`): parameters and result as there.

    Raises
    ------
    ConfigError
        A robot without a platform mass (``platform.mass``), or a cable without a finite upper
        tension limit.
    """
    require(STATIC, robot)
    zero = np.zeros((1, robot.n))
    return wrench_feasible(
        robot, positions, orientations, zero, margin=margin, moment_length=moment_length
    )


def certificate(
    robot: CableRobot,
    position: Any,
    orientation: Any = None,
    wrenches: Any = None,
    *,
    gravity: bool = True,
):
    """One tension vector per required wrench at one pose, or None where there is none.

    ``gravity=False`` leaves the gravity wrench out (``w_e = w_i``): the wrenches are then the
    whole external wrench (the dynamic criterion's, gravity and inertia folded in).

    Returns a list of ``(w_e, t)``: the external wrench ``w_e = w_g + w_i`` (physical units,
    moment about the platform origin) and tensions t within the limits with ``W t + w_e = 0`` to
    the rounding floor (t None if the wrench cannot be balanced). Anyone can check it:
    :func:`cablespan.structure_matrices` gives W (physical units, ``normalized=False``). The
    tensions are sought in the centred normalised wrench space (moments about the attachments'
    centroid, divided by L: the map T of the module docstring, which changes no solution t).
    """
    check_finite_limits(robot)
    X = required_wrenches(robot, wrenches)
    W, valid = structure_matrices(
        robot, np.atleast_2d(position), orientation, normalized=True, centred=True
    )
    L = float(robot.moment_length)
    mass, com, g = gravity_of(robot) if gravity else (0.0, np.zeros(3), np.zeros(3))
    motion = _KERNEL_MOTION[robot.motion]
    if robot.motion == "spatial":
        Rm = _rotations(robot, 1, orientation)[0]
    elif robot.motion == "planar":
        Rm = rotation_about_z(float(_thetas(1, orientation)[0]))
    else:
        Rm = np.eye(3)
    wg = gravity_wrench(mass, com, g, Rm, motion, 1.0)
    rc = Rm @ robot.attachments.mean(axis=0) if robot.rigid and robot.m else np.zeros(3)
    out = []
    for w in X:
        we = wg + w
        wc = we.copy()  # about p + R c̄ (τ_c = τ_p − (R c̄) × f), moment rows divided by L
        if robot.motion == "planar":
            wc[2] = (we[2] - (rc[0] * we[1] - rc[1] * we[0])) / L
        elif robot.motion == "spatial":
            wc[3:] = (we[3:] - np.cross(rc, we[:3])) / L
        t = None
        if bool(valid[0]):
            t = feasible_tensions(W[0], robot.tension_limits[:, 0], robot.tension_limits[:, 1], wc)
        out.append((we, t))
    return out


def _evaluate(static: bool):
    def evaluate(robot: Any, positions: Any, orientations: Any, metric: bool = False) -> dict:
        n = robot.n
        res = wrench_feasible(
            robot, positions, orientations, np.zeros((1, n)) if static else None, margin=True
        )
        return {
            "feasible": res.feasible,
            "valid": res.valid,
            "capacity_margin": res.capacity_margin,
        }

    return evaluate


def _describe(static: bool):
    def describe(robot: Any) -> dict:
        mass, com, g = gravity_of(robot)
        X = np.zeros((1, robot.n)) if static else required_wrenches(robot)
        return {
            "moment_length": float(robot.moment_length),
            "required_wrenches": json.dumps(X.tolist()),
            "platform_mass": mass,
            "platform_com": json.dumps(com.tolist()),
            "gravity": json.dumps(g.tolist()),
            "tension_limits": json.dumps(np.asarray(robot.tension_limits).tolist()),
        }

    return describe


def _margin_variable(what: str) -> Variable:
    return Variable(
        "capacity_margin",
        "float64",
        {
            "long_name": f"capacity margin of {what} (≥ 0 exactly where it holds): the smallest "
            "signed distance of −(w_g + w_i) to a facet of the available wrench set, in the "
            "centred normalised wrench space (force rows in N, moment rows about the "
            "attachments' centroid divided by the store's moment_length attribute); -inf where "
            "the set is flat or the pose invalid",
            "units": "N",
        },
    )


#: What every capacity-margin criterion (wrench_feasible, static, dynamic) declares alike: the
#: valid flag, the metric's kind and name (the margin itself is each one's own), the labels.
CAPACITY_FIELDS: dict[str, Any] = dict(
    valid=Variable("valid", "bool", {"long_name": "pose valid (no zero-length cable)"}),
    metric_kind="margin",
    metric_always=True,
    metric_name="capacity margin [N]",
    labels=(
        Label("invalid", (214, 39, 40, 255)),
        Label("infeasible", (205, 205, 205, 255)),
        Label("feasible", (44, 160, 44, 255)),
    ),
)

WRENCH_FEASIBLE = register(
    Criterion(
        name="wrench_feasible",
        title="wrench-feasible",
        needs=("geometry", "tension_limits"),
        evaluate=_evaluate(static=False),
        verdict=Variable(
            "feasible",
            "bool",
            {
                "long_name": "wrench-feasible: every required wrench, gravity included, balanced "
                "by tensions within the limits"
            },
        ),
        metric=_margin_variable("the required wrench set"),
        **CAPACITY_FIELDS,
        aliases=("feasible",),
        describe=_describe(static=False),
    )
)

STATIC = register(
    Criterion(
        name="static",
        title="statically feasible",
        needs=("geometry", "tension_limits", "mass"),
        evaluate=_evaluate(static=True),
        verdict=Variable(
            "feasible",
            "bool",
            {"long_name": "static: gravity balanced by tensions within the limits"},
        ),
        metric=_margin_variable("gravity alone"),
        **CAPACITY_FIELDS,
        aliases=("static_workspace",),
        describe=_describe(static=True),
    )
)
