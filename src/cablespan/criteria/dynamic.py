"""The dynamic-feasible workspace: where the platform can follow every acceleration of a set.

**Definition** (Gagliardini, Gouttefarde & Caro, "Determination of a dynamic feasible workspace
for cable-driven parallel robots", ARK 2016; CASPR's ``DynamicFeasibleCondition``). At a pose
(p, R), for one constant twist (v, ω), the cables must supply (:mod:`cablespan.dynamics`)

    W t = M_w(R) [a − g ; α] + b(R, ω) − w                                              (1)

for the acceleration (a, α) of the platform origin and the external wrench w (force first, then
the moment about the origin, world frame; ``M_w`` the spatial inertia about the origin in world
axes, ``b`` the velocity terms, g gravity). The pose is **dynamic-feasible** when every (a, α) of
the required acceleration set 𝒜 (a box of half-widths ``[requirements] acceleration`` and
``angular_acceleration``, or a vertex list) and every w of the required wrench set 𝒲
(``force``/``moment``/``wrenches``, as for the ``feasible`` criterion) have tensions
``t_min ≤ t ≤ t_max`` solving (1). Its number is the capacity margin of the required set
``𝒮 = {M_w [a − g ; α] + b − w : (a, α) ∈ 𝒜, w ∈ 𝒲}`` in the available wrench set
``AWS = {W t}`` (centred normalised wrench space, :mod:`cablespan.criteria.feasible`).

**The vertices decide** (proof). Let 𝒜 = conv{a_k} and 𝒲 = conv{w_i}. At a fixed pose and twist
the map ``φ(a, w) = M_w [a − g ; α] + b − w`` is affine, so 𝒮 = φ(𝒜 × 𝒲) is the convex hull of the
points ``φ(a_k, w_i)`` (an affine map sends the convex hull of a set to the convex hull of its
image, and conv(𝒜 × 𝒲) = 𝒜 × 𝒲 has the vertices (a_k, w_i)). AWS is convex (a zonotope), so
𝒮 ⊂ AWS iff every ``φ(a_k, w_i)`` ∈ AWS: if the points are in AWS, so is every convex combination
of them. The condition "for all (a, w) in the sets" is thus decided by the finitely many vertex
combinations, and it is exact (no sampling). 𝒜 being a box of half-widths h makes 𝒮 the
Minkowski sum ``{φ(0, w_i)} ⊕ Σ_l [−1, 1] M_w h_l e_l``: a zonotope about each point, with the
generators ``H_l = M_w h_l e_l``; with 𝒲 a box too, 𝒮 is a zonotope.

**The margin is the smallest over the vertex combinations.** AWS = {x : |c_S·(x − z₀)| ≤ R_S}
(its facets, :mod:`cablespan.feasible.zonotope`), and the capacity margin of a point set is
``s = min_S min_x (R_S − |c_S·(x − z₀)|)``. For fixed S, ``x ↦ R_S − |c_S·(x − z₀)|`` is concave,
so its minimum over the polytope 𝒮 is at a vertex: the margin of 𝒮 is the smallest margin of the
vertex combinations ``φ(a_k, w_i)``, and ``s ≥ 0`` iff 𝒮 ⊂ AWS. The kernel does not visit the
2^h · |𝒲| combinations: ``max_{x∈𝒮} |c·(x − z₀)| = max_i |c·(φ(0, w_i) − z₀)| + Σ_l |c·H_l|``
(the support function of a Minkowski sum is the sum of the support functions, and that of the
segment [−H_l, H_l] is |c·H_l|), which is the same number, computed per facet with i over 𝒲
only (:func:`cablespan.feasible.kernel.feasible_poses`, ``generators``). A vertex list for 𝒜 is
combined with 𝒲 point by point.

**What is fixed per orientation.** ``M_w(R) = X M_P Xᵀ`` and ``b(R, ω)`` do not depend on the
position p, nor does the gravity wrench ``M_w [g ; 0]``: the points ``φ(0, w_i)`` and the
generators are computed once per orientation (in numpy, by :func:`cablespan.dynamics.
cable_wrenches`) and every position of that orientation runs the compiled feasibility kernel
on them. The velocity v of the origin does not enter (classical accelerations); ω does, through
b: centripetal ``m ω × (ω × R c)`` and gyroscopic ``ω × (I_w ω)``.

**At rest** (zero box, zero twist) 𝒮 = {−w_g − w_i}: the ``feasible`` criterion, and with no
``[requirements]`` wrench the ``static`` one. A box that contains 0 contains the rest state,
so at zero velocity the dynamic workspace is contained in the wrench-feasible one (and, without
required wrenches, in the static one).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..deprecation import renamed_attribute
from ..dynamics import MOTION_ROWS, cable_wrenches, platform_inertia
from ..feasible import feasible_poses
from ..model.requirements import box_vertices
from ..model.structure import CABLE_LENGTH_REL, KERNEL_MOTION
from ..model.structure import pose_positions as _positions
from ..model.structure import pose_rotations as _rotations
from ..model.structure import pose_thetas as _thetas
from .base import Criterion, Variable, register
from .feasible import (
    CAPACITY_FIELDS,
    certificate,
    check_finite_limits,
    gravity_of,
    require,
    required_wrenches,
)

if TYPE_CHECKING:
    from ..model.robot import CableRobot

__all__ = [
    "DYNAMIC",
    "DynamicFeasible",
    "dynamic_feasible",
    "motion_of",
    "worst_combination",
]


@dataclass(frozen=True)
class DynamicFeasible:
    """Per-pose outcome of :func:`dynamic_feasible`.

    Attributes
    ----------
    feasible : ndarray of bool, shape (N,)
        True where every vertex combination (acceleration, external wrench) has tensions within
        the limits, at the given twist.
    valid : ndarray of bool, shape (N,)
        False where a cable has zero length.
    capacity_margin : ndarray, shape (N,), or None
        The capacity margin of the required set (N, centred normalised wrench space): the
        smallest over the vertex combinations; ≥ 0 exactly where feasible. With ``margin=True``.
        ``margin`` is its deprecated alias.
    accelerations : ndarray, shape (K, n)
        The acceleration vertices (a, α) checked (m/s², rad/s²).
    box : ndarray, shape (n,), or None
        The box's half-widths when the accelerations are the file's box, else None.
    velocity : ndarray, shape (n,)
        The twist (v, ω) (m/s, rad/s).
    wrenches : ndarray, shape (k, n)
        The required external wrenches (N, N·m about the platform origin).
    moment_length : float
        L (m) of the capacity margin's moment rows.
    """

    feasible: np.ndarray
    valid: np.ndarray
    capacity_margin: np.ndarray | None
    accelerations: np.ndarray
    box: np.ndarray | None
    velocity: np.ndarray
    wrenches: np.ndarray
    moment_length: float

    margin = renamed_attribute("capacity_margin")


def _vector(robot: CableRobot, value: Any, what: str, unit: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (robot.n,) or not np.all(np.isfinite(v)):
        raise ValueError(
            f"{what}: expected {robot.n} finite numbers ({unit}) for motion {robot.motion!r}, "
            f"got {np.asarray(value).tolist()}"
        )
    return v


def motion_of(
    robot: CableRobot, accelerations: Any = None, velocity: Any = None
) -> tuple[np.ndarray | None, np.ndarray, np.ndarray]:
    """(box half-widths (n,) or None, acceleration vertices (K, n), twist (n,)).

    None takes the file's ``[requirements]``: the box of ``acceleration`` and
    ``angular_acceleration`` (its 2^k vertices, k nonzero half-widths; the zero acceleration
    when there is none) and the twist of ``velocity`` and ``angular_velocity`` (zero if absent).
    """
    req = robot.requirements
    if velocity is None:
        twist = req.twist(robot.motion)
    else:
        twist = _vector(robot, velocity, "velocity", "m/s, then rad/s")
    if accelerations is None:
        box = req.acceleration_box(robot.motion)
        return box, box_vertices(box), twist
    A = np.asarray(accelerations, dtype=float)
    if A.ndim == 1:
        A = A[None]
    if A.ndim != 2 or A.shape[1] != robot.n or A.shape[0] < 1 or not np.all(np.isfinite(A)):
        raise ValueError(
            f"accelerations: expected finite vertices of shape (K ≥ 1, {robot.n}) (m/s², then "
            f"rad/s²) for motion {robot.motion!r}, got shape {np.shape(accelerations)}"
        )
    return None, A, twist


def _groups(robot: CableRobot, N: int, orientations: Any):
    """(orientation per group or None, pose indices per group): poses of one orientation."""
    if robot.motion.endswith("point"):
        return [(None, np.arange(N))]
    one = np.ndim(orientations) == (0 if robot.motion == "planar" else 2)
    if orientations is None or one:  # one orientation for every pose: no sorting
        o = _thetas(1, orientations)[0] if robot.motion == "planar" else None
        if robot.motion == "spatial":
            o = np.asarray(_rotations(robot, 1, orientations), float)[0]
        return [(o, np.arange(N))]
    if robot.motion == "planar":
        th = np.asarray(_thetas(N, orientations), dtype=float)
        th = np.broadcast_to(th, (N,))
        keys, inv = np.unique(th, return_inverse=True)
    else:
        R = np.broadcast_to(np.asarray(_rotations(robot, N, orientations), float), (N, 3, 3))
        keys, inv = np.unique(R.reshape(N, 9), axis=0, return_inverse=True)
        keys = keys.reshape(-1, 3, 3)
    inv = np.asarray(inv).ravel()
    order = np.argsort(inv, kind="stable")
    cuts = np.searchsorted(inv[order], np.arange(1, len(keys)))
    return list(zip(keys, np.split(order, cuts), strict=True))


def required_set(
    robot: CableRobot,
    orientation: Any,
    box: np.ndarray | None,
    accelerations: np.ndarray,
    twist: np.ndarray,
    wrenches: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The required set at one orientation as (points (k', n), generators (h, n)).

    What the cables must supply is ``points_i + Σ_l s_l H_l`` (|s_l| ≤ 1), equation (1), returned
    negated as the feasibility kernel's *external* wrenches (it tests ``−x ∈ AWS``). For a box:
    the points are ``φ(0, w_i)``, the generators ``M_w h_l e_l``; for a vertex list: every
    combination ``φ(a_k, w_i)`` and no generator.
    """
    n = robot.n
    d = 2 if robot.motion.startswith("planar") else 3
    o = orientation

    def supply(acc, twists, ext, gravity=True):
        k = acc.shape[0]
        return cable_wrenches(robot, np.zeros((k, d)), o, acc, twists, ext, gravity=gravity)

    if box is not None:
        A = np.zeros((1, n))
        rows = np.flatnonzero(box)
        H = supply(np.diag(box)[rows], np.zeros((rows.size, n)), None, gravity=False)
    else:
        A, H = accelerations, np.zeros((0, n))
    K, k = A.shape[0], wrenches.shape[0]
    AA = np.repeat(A, k, axis=0)
    WW = np.tile(wrenches, (K, 1))
    X = -supply(AA, np.broadcast_to(twist, (K * k, n)), WW)
    return np.ascontiguousarray(X), np.ascontiguousarray(H)


def dynamic_feasible(
    robot: CableRobot,
    positions: Any,
    orientations: Any = None,
    *,
    accelerations: Any = None,
    velocity: Any = None,
    wrenches: Any = None,
    margin: bool = False,
) -> DynamicFeasible:
    """Dynamic feasibility of ``robot`` at each pose (module docstring; compiled, parallel).

    Parameters
    ----------
    robot : CableRobot
        With finite tension limits and a platform mass (``[platform]``).
    positions : array_like, shape (N, 2) or (N, 3)
        Platform origins in W (m).
    orientations : optional
        As :func:`cablespan.wrench_feasible`: (3, 3) or (N, 3, 3) rotations, planar θ (rad).
    accelerations : array_like, shape (K, n), optional
        Acceleration vertices (a, α) in W (m/s², then rad/s²; the rows of
        :data:`cablespan.dynamics.MOTION_ROWS`); None: the file's box.
    velocity : array_like, shape (n,), optional
        One twist (v, ω) in W (m/s, then rad/s); None: the file's.
    wrenches : array_like, shape (k, n), optional
        Required external wrenches, as :func:`cablespan.wrench_feasible`; None: the file's.
    margin : bool
        Also return the capacity margin (the smallest over the vertex combinations).

    Returns
    -------
    DynamicFeasible

    Raises
    ------
    ConfigError
        No platform mass, or a cable without finite tension limits [min, max].
    ValueError
        Shapes that do not fit the robot, NaN or infinity.
    """
    require(DYNAMIC, robot)
    check_finite_limits(robot, "criterion dynamic")
    box, A, twist = motion_of(robot, accelerations, velocity)
    Wr = required_wrenches(robot, wrenches)
    P = _positions(robot, positions)
    N = P.shape[0]
    feas = np.zeros(N, dtype=bool)
    valid = np.zeros(N, dtype=bool)
    marg = np.full(N, -np.inf) if margin else None
    L = float(robot.moment_length)
    motion = KERNEL_MOTION[robot.motion]
    for o, idx in _groups(robot, N, orientations) if N else ():
        X, H = required_set(robot, o, box, A, twist, Wr)
        res = feasible_poses(
            motion,
            robot.anchors,
            robot.attachments,
            P[idx],
            robot.tension_limits[:, 0],
            robot.tension_limits[:, 1],
            X,
            rotations=o if robot.motion == "spatial" else None,
            thetas=o if robot.motion == "planar" else None,
            mass=0.0,  # gravity is in X (equation (1))
            margin=margin,
            min_length=CABLE_LENGTH_REL * robot.scale,
            moment_length=L,
            generators=H,
        )
        feas[idx] = np.asarray(res.feasible, bool) & np.asarray(res.valid, bool)
        valid[idx] = res.valid
        if margin:
            marg[idx] = res.margin
    return DynamicFeasible(
        feasible=feas,
        valid=valid,
        capacity_margin=marg,
        accelerations=A,
        box=box,
        velocity=twist,
        wrenches=Wr,
        moment_length=L,
    )


def worst_combination(robot: CableRobot, position: Any, orientation: Any = None, **kw) -> dict:
    """At one pose: the vertex combination of smallest capacity margin and one tension vector.

    Returns a dict: ``acceleration`` (n,), ``wrench`` (n,) (the external one, without gravity),
    ``capacity_margin`` (N), ``supply`` (what the cables must supply, equation (1),
    N and N·m about the origin) and ``tensions`` ((m,) within the limits with ``W t`` equal to
    ``supply`` to the rounding floor, or None where there are none), ``combinations`` (how
    many were compared).
    """
    _, A, twist = motion_of(robot, kw.get("accelerations"), kw.get("velocity"))
    Wr = required_wrenches(robot, kw.get("wrenches"))
    P = np.atleast_2d(np.asarray(position, dtype=float))
    o = None if robot.motion.endswith("point") else orientation
    X, _ = required_set(robot, o, None, A, twist, Wr)
    best, at = np.inf, 0
    for j in range(X.shape[0]):
        r = dynamic_feasible(
            robot, P, orientation, accelerations=A[j // Wr.shape[0]], velocity=twist,
            wrenches=Wr[j % Wr.shape[0]], margin=True,
        )  # fmt: skip
        if r.capacity_margin[0] < best:
            best, at = float(r.capacity_margin[0]), j
    ((_, t),) = certificate(robot, P[0], orientation, X[at : at + 1], gravity=False)
    return {
        "acceleration": A[at // Wr.shape[0]],
        "wrench": Wr[at % Wr.shape[0]],
        "capacity_margin": best,
        "supply": -X[at],
        "tensions": t,
        "combinations": int(X.shape[0]),
    }


def _evaluate(robot: Any, positions: Any, orientations: Any, metric: bool = False) -> dict:
    res = dynamic_feasible(robot, positions, orientations, margin=True)
    return {"feasible": res.feasible, "valid": res.valid, "capacity_margin": res.capacity_margin}


def _describe(robot: Any) -> dict:
    mass, com, g = gravity_of(robot)
    box, _, twist = motion_of(robot)
    _, _, inertia = platform_inertia(robot)
    return {
        "moment_length": float(robot.moment_length),
        "acceleration_box": json.dumps(box.tolist()),
        "velocity": json.dumps(twist.tolist()),
        "motion_rows": json.dumps(list(MOTION_ROWS[robot.motion])),
        "required_wrenches": json.dumps(required_wrenches(robot).tolist()),
        "platform_mass": mass,
        "platform_com": json.dumps(com.tolist()),
        "platform_inertia": json.dumps(inertia.tolist()),
        "gravity": json.dumps(g.tolist()),
        "tension_limits": json.dumps(np.asarray(robot.tension_limits).tolist()),
    }


DYNAMIC = register(
    Criterion(
        name="dynamic",
        title="dynamic-feasible",
        needs=("geometry", "tension_limits", "mass"),
        evaluate=_evaluate,
        verdict=Variable(
            "feasible",
            "bool",
            {
                "long_name": "dynamic-feasible: every acceleration of the required box and every "
                "required wrench, gravity and the twist's velocity terms included, balanced by "
                "tensions within the limits"
            },
        ),
        metric=Variable(
            "capacity_margin",
            "float64",
            {
                "long_name": "capacity margin of the required motion set (≥ 0 exactly where it "
                "holds): the smallest over the vertex combinations (acceleration, wrench) of "
                "the signed distance to a facet of the available wrench set, centred normalised "
                "wrench space (moment rows divided by the store's moment_length); -inf where "
                "the set is flat or the pose invalid",
                "units": "N",
            },
        ),
        **CAPACITY_FIELDS,
        aliases=("dynamic_feasible",),
        describe=_describe,
    )
)
