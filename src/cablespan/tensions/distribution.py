"""Tension distribution: the cable tensions that supply a wrench, for many poses at once.

:func:`tensions` is the library's entry point (``cablespan.tensions``); the per-pose solver is
:mod:`cablespan.tensions.kernel` (its docstring has the algorithm and the tolerances).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..cone.columns import MOTIONS, centred_attachments
from ..cone.threads import run_chunks
from ..cone.tolerances import CABLE_LENGTH_REL
from ..dynamics import cable_wrenches
from ..feasible.kernel import feasible_batch
from ..feasible.params import feasible_params
from ..model.robot import check_finite_limits
from ..model.structure import KERNEL_MOTION as _KERNEL_MOTION
from ..model.structure import pose_positions, pose_rotations, pose_thetas, structure_matrices
from .kernel import chunk_tensions

__all__ = [
    "METHODS",
    "TensionDistribution",
    "capacity_margins",
    "centred_wrenches",
    "tensions",
]

#: The distribution methods by name.
METHODS = ("qp",)


@dataclass(frozen=True)
class TensionDistribution:
    """Tensions that supply each pose's wrench (:func:`tensions`).

    Attributes
    ----------
    tensions : ndarray, shape (N, m)
        N; within the limits at every pose (exactly). Where infeasible, the least-violation
        point (:func:`tensions`). Zero at an invalid pose.
    feasible : ndarray of bool, shape (N,)
        ``W t = w`` holds within the limits (to ``FEASIBLE_REL`` of the scale).
    residual : ndarray, shape (N,)
        ``‖W̃ t − w̃‖₂`` in the centred normalised wrench space (forces N, moments about the
        attachments' centroid divided by ``moment_length``, so N too); inf at an invalid pose.
    valid : ndarray of bool, shape (N,)
        False where a cable has zero length or the geometry or wrench is not finite.
    wrenches : ndarray, shape (N, n)
        The wrenches the cables supply, as given or computed (physical units: N, N·m about the
        platform origin, world frame).
    moment_length : float
        L (m) of the residual's moment rows.
    iterations : ndarray of int32, shape (N,)
        Active-set iterations (0: the previous pose's working set was optimal at once).
    """

    tensions: np.ndarray
    feasible: np.ndarray
    residual: np.ndarray
    valid: np.ndarray
    wrenches: np.ndarray
    moment_length: float
    iterations: np.ndarray


def _reference(reference: Any, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    m = lo.shape[0]
    if reference is None:
        return np.zeros(m)
    if isinstance(reference, str):
        if reference != "mid":
            raise ValueError(f"reference: expected None, 'mid' or {m} tensions, got {reference!r}")
        return 0.5 * (lo + hi)
    r = np.asarray(reference, dtype=float)
    if r.shape != (m,) or not np.all(np.isfinite(r)):
        raise ValueError(
            f"reference: expected None, 'mid' or {m} finite tensions (N), got {np.shape(r)}"
        )
    return np.ascontiguousarray(r)


def tensions(
    robot: Any,
    positions: Any,
    orientations: Any = None,
    wrenches: Any = None,
    *,
    method: str = "qp",
    reference: Any = None,
    chunk: int = 256,
) -> TensionDistribution:
    """The tension distribution of ``robot`` at each pose (compiled, parallel over poses).

    Parameters
    ----------
    robot : CableRobot
        With finite tension limits on every cable.
    positions : array_like, shape (N, 2) or (N, 3)
        Platform origins in W (m).
    orientations : optional
        As :func:`cablespan.wrench_closure`: (3, 3) or (N, 3, 3) rotations, planar θ (rad).
    wrenches : array_like, shape (n,) or (N, n), optional
        What the cables must supply, ``W t = w``: force (N) then moment (N·m) about the platform
        origin, world frame. None: the platform's static load ``−w_g`` (its gravity wrench,
        :func:`cablespan.dynamics.cable_wrenches` at rest; zero without a mass). For a motion,
        pass :func:`cablespan.dynamics.cable_wrenches` of its accelerations and velocities.
    method : str
        ``"qp"`` (the only one): exact. t minimises ``‖t − t_ref‖₂`` subject to ``W t = w`` and
        ``t_min ≤ t ≤ t_max``.
    reference : None, "mid" or array_like, shape (m,)
        t_ref: None gives 0 (the minimum-norm distribution), ``"mid"`` the middle of the limits
        (the centred distribution, which keeps the cables stiff), or given tensions (N).
    chunk : int
        Consecutive poses per parallel task (the previous pose's active set is the next one's
        first guess within a chunk; the results do not depend on the threads).

    Where no t in the limits gives ``W t = w`` (``feasible`` False), ``tensions`` is the
    **least-violation point**: of the t in the box that minimise ``‖W̃ t − w̃‖₂``, the one
    nearest t_ref, and ``residual`` is that minimum. ``W̃, w̃`` are W and w in the centred
    normalised wrench space (moments about the attachments' centroid ``p + R c̄`` divided by
    ``robot.moment_length``, as the feasibility kernel measures its margin): an invertible map
    of the wrench space, so it changes no feasible solution and no verdict, and it makes the
    residual independent of where the platform frame's origin is. The minimisers of the
    residual are a face ``{t : W̃ t = w̃*}`` of the box's image (``w̃*`` the nearest available
    wrench, unique), so the point is well defined.

    Returns
    -------
    TensionDistribution

    Raises
    ------
    ConfigError
        A cable without finite tension limits [min, max].
    ValueError
        Shapes that do not fit the robot, NaN or infinity, an unknown method or reference.
    """
    if method not in METHODS:
        raise ValueError(f"method: expected one of {list(METHODS)}, got {method!r}")
    check_finite_limits(robot, "tension distribution")
    lim = np.asarray(robot.tension_limits, dtype=float)
    lo, hi = np.ascontiguousarray(lim[:, 0]), np.ascontiguousarray(lim[:, 1])
    r = _reference(reference, lo, hi)
    P = pose_positions(robot, positions)
    N = P.shape[0]
    code, n = MOTIONS[_KERNEL_MOTION[robot.motion]]
    if robot.motion == "spatial":
        Rs = np.ascontiguousarray(pose_rotations(robot, N, orientations), dtype=float)
        th = np.zeros(1)
    elif robot.motion == "planar":
        Rs, th = np.eye(3)[None], np.ascontiguousarray(pose_thetas(N, orientations))
    else:
        if orientations is not None:
            raise ValueError(f"orientations: a point mass (motion {robot.motion!r}) has none")
        Rs, th = np.eye(3)[None], np.zeros(1)
    if wrenches is None:
        X = cable_wrenches(robot, P, None if code in (0, 2) else orientations)
    else:
        X = np.asarray(wrenches, dtype=float)
        if X.shape == (n,):
            X = np.broadcast_to(X, (N, n))
        if X.shape != (N, n):
            raise ValueError(
                f"wrenches: expected {n} numbers or an array of shape ({N}, {n}) for motion "
                f"{robot.motion!r}, got shape {np.shape(wrenches)}"
            )
        if not np.all(np.isfinite(X)):
            row = int(np.flatnonzero(~np.all(np.isfinite(X), axis=1))[0])
            raise ValueError(
                f"wrenches: expected finite numbers, got {X[row].tolist()} at row {row}"
            )
    X = np.array(X, dtype=float)
    L = float(robot.moment_length)
    B = np.zeros((robot.m, 3))
    B[:, : robot.attachments.shape[1]] = robot.attachments
    Bt, centre, L = centred_attachments(np.ascontiguousarray(B), code, L)
    Xs = X.copy()
    if code == 1:
        Xs[:, 2] /= L
    elif code == 3:
        Xs[:, 3:] /= L
    remap = code in (1, 3) and bool(np.any(centre))
    A = np.zeros((robot.m, 3))
    A[:, : robot.anchors.shape[1]] = robot.anchors
    prm = feasible_params(CABLE_LENGTH_REL * robot.scale, L, centre, remap)
    T = np.zeros((N, robot.m))
    feas = np.zeros(N, dtype=np.bool_)
    res = np.zeros(N)
    valid = np.zeros(N, dtype=np.bool_)
    iters = np.zeros(N, dtype=np.int32)
    if N:
        geometry = (code, np.ascontiguousarray(A), Bt, np.ascontiguousarray(P), Rs, th)
        args = (
            *geometry,
            np.ascontiguousarray(Xs),
            remap,
            prm,
            lo,
            hi,
            r,
            T,
            feas,
            res,
            valid,
            iters,
        )
        run_chunks(chunk_tensions, N, chunk, args)
    return TensionDistribution(
        tensions=T,
        feasible=feas & valid,
        residual=res,
        valid=valid,
        wrenches=X,
        moment_length=L,
        iterations=iters,
    )


def centred_wrenches(robot: Any, orientations: Any, wrenches: Any) -> np.ndarray:
    """Wrenches (N, n) about the platform origin → the centred normalised wrench space: moments
    about the attachments' centroid ``p + R c̄`` (``τ_c = τ_p − (R c̄) × f``), divided by
    ``robot.moment_length``; forces unchanged (point masses: unchanged)."""
    X = np.array(wrenches, dtype=float)
    N = X.shape[0]
    if robot.motion not in ("planar", "spatial"):
        return X
    c = np.zeros(3)
    c[: robot.attachments.shape[1]] = robot.attachments.mean(axis=0)
    L = float(robot.moment_length)
    if robot.motion == "planar":
        c[2] = 0.0
        th = pose_thetas(N, orientations)
        rc = np.column_stack([np.cos(th) * c[0] - np.sin(th) * c[1],
                              np.sin(th) * c[0] + np.cos(th) * c[1]])  # fmt: skip
        X[:, 2] = (X[:, 2] - (rc[:, 0] * X[:, 1] - rc[:, 1] * X[:, 0])) / L
        return X
    rc = np.asarray(pose_rotations(robot, N, orientations)) @ c
    X[:, 3:] = (X[:, 3:] - np.cross(rc, X[:, :3])) / L
    return X


def capacity_margins(robot: Any, positions: Any, orientations: Any, wrenches: Any) -> np.ndarray:
    """The capacity margin of each pose's wrench ``w`` (what the cables must supply), shape (N,).

    :func:`cablespan.feasible.feasible_batch`'s margin of the point ``w̃`` (the wrench in the
    centred normalised space, :func:`centred_wrenches`) against the available wrench set of the
    pose: ≥ 0 iff tensions in the limits supply it, and how much (N) any wrench could change
    before that stops; negative outside; −inf at an invalid pose or a flat set.
    """
    W, valid = structure_matrices(robot, positions, orientations, normalized=True, centred=True)
    Xc = centred_wrenches(robot, orientations, wrenches)
    lim = np.asarray(robot.tension_limits, dtype=float)
    res = feasible_batch(W, lim[:, 0], lim[:, 1], None, offsets=-Xc, valid=valid, margin=True)
    return np.asarray(res.margin, dtype=float)
