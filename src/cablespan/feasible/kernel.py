"""Compiled batch wrench feasibility: the capacity margin of :mod:`.zonotope` in numba.

(Constants passed to other compiled functions are written ``np.bool_(False)``, ``np.int64(1)``:
a bare literal compiles the callee once more, see :mod:`cablespan.cone.kernel`.)

Entry points, parallel over poses as in :mod:`cablespan.cone.kernel` (chunks of consecutive
poses handed to threads by :func:`cablespan.cone.threads.run_chunks`, fixed-size scratch per
chunk, no Python and no allocation per pose):

* :func:`feasible_batch` — structure matrices (N, n, m) in, verdicts and margins out;
* :func:`feasible_poses` — the same on the geometry (anchors, attachments, positions,
  rotations/θ), with the gravity wrench ``w_g = [m g ; (R (c − c̄)) × m g / L]`` built per pose,
  so that no (N, n, m) array exists; it works in the centred normalised wrench space of the
  closure kernel (moments about the attachments' centroid c̄, see *The moment reference point*
  below);
* :func:`.distances.aws_distance_batch` — the distance from one point per pose to its AWS, the
  compiled :func:`cablespan.feasible.aws_distance` (Wolfe's iteration; its docstring has the
  termination and tolerance argument), for "how far from feasible".

**What is computed per pose** is :func:`cablespan.feasible.zonotope.capacity_margin`, operation
for operation: the unit normal of every independent (n−1)-subset of generators by modified
Gram–Schmidt (pivot :data:`~.zonotope.FACET_PIVOT`, then ``c = e_d − Q Qᵀe_d`` for the shortest
row d of Q and one re-orthogonalisation), the flatness test (:data:`~.zonotope.FLAT_SINE`), the
half-width ``R(c) = Σ_j |c·g_j|`` and ``s = min_i min_S (R(c_S) − |c_S·(x_i − z₀)|)`` with
``x_i = −(w_g + w_i)``. The pose is feasible iff ``s ≥ 0``; a flat AWS gives ``s = −∞``.

Speed-ups, none of which changes a verdict or a margin:

* *prefix reuse*: subsets are visited in lexicographic order and the Gram–Schmidt levels of the
  common prefix of two consecutive subsets are kept (a level depends only on the columns at and
  before it, so the normal of a subset is the same bits whichever path reached it);
* *early exit* (verdicts only, ``margin=False``): the first facet with ``R − |c·(x_i − z₀)| < 0``
  decides "not feasible" — the minimum is then negative whatever the other facets give;
* *warm facet*: a chunk's poses start from the subset that gave the previous pose's smallest
  value (neighbouring grid poses usually fail on the same facet); the order of a minimum does not
  change it. After an infeasible pose, that one facet is probed first;
* *tension certificate* (verdicts only): after a feasible pose (or a passed probe), tensions in the
  box balancing every required wrench are sought by alternating projections from the previous pose's
  tensions or the box centre (:func:`.certificate.certify`); found, they prove feasibility at
  working precision (residual within the rounding floor, as the reference's
  :func:`cablespan.feasible.feasible_tensions`). Not found proves nothing, and the facets decide. A
  certificate can thus call feasible a point within the rounding floor outside AWS, where the facet
  scan's sign is rounding too: verdicts agree wherever ``|s|`` exceeds the floor.

``facets`` in the result counts the subsets visited per pose (the work; 0 for a certificate).

**The moment reference point** (:func:`feasible_poses`). The cable wrenches, the gravity wrench
and the required wrenches are all taken about the attachments' centroid ``p + R c̄``
(:func:`cablespan.cone.columns.attachment_centroid`), then divided by L: every wrench ``w`` about
the platform origin p is mapped by ``T = D [[I, 0], [−[R c̄]×, I]]`` (``τ_c = τ_p − (R c̄) × f``,
``D = diag(I, I/L)``), an invertible linear map of the wrench space. ``T W t = −T w_e`` iff
``W t = −w_e``, so the set of balancing tensions, and with it every verdict, is that of the
physical robot in exact arithmetic, whatever the platform frame; and the centred columns
``[u ; R (b − c̄) × u / L]`` are the same for every frame origin (``b − c̄`` and the cable vectors
do not change when the frame moves), so the margin, measured in this space, does not depend on
the frame either. About a frame origin far from the attachments the moment rows would instead be
nearly the same linear function of the force rows for every cable (AWS flat to |b|/|c̄|): the
margin would be that of a distorted set and verdicts would follow the rounding.

**Invalid poses** follow the closure kernel's rule (:func:`cablespan.cone.kernel.closure_poses`): a
cable with ``|a − p − R b|`` at or below ``max(ROUNDING·d·u·(|a| + |p| + |R b|), min_length)``, or
non-finite geometry, makes the pose invalid: not feasible, margin −∞, never a NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np

from ..cone.columns import MOTIONS, centred_attachments, pose_arrays, wrenches_about_centroid_once
from ..cone.threads import run_chunks
from .chunks import chunk_matrices, chunk_poses
from .params import feasible_params
from .zonotope import check_limits, check_pose_rows, check_valid

__all__ = ["MOTIONS", "FeasibleBatch", "feasible_batch", "feasible_poses"]


@dataclass(frozen=True)
class FeasibleBatch:
    """Verdicts of a batch of poses.

    Attributes
    ----------
    feasible : ndarray of bool, shape (N,)
        Every required wrench balanced within the tension limits (``margin ≥ 0``).
    margin : ndarray, shape (N,), or None
        The capacity margin (wrench-space units: N, moments per L); −∞ for a flat AWS or an
        invalid pose. None unless asked for.
    valid : ndarray of bool, shape (N,)
        False where a cable has zero length or the geometry is not finite.
    facets : ndarray of int32, shape (N,)
        (n−1)-subsets visited for the pose (0 when a certificate decided it): the work done.
    """

    feasible: np.ndarray
    margin: np.ndarray | None
    valid: np.ndarray
    facets: np.ndarray


# --------------------------------------------------------------------------------------------------
# Python API
# --------------------------------------------------------------------------------------------------
def _setup(n: int, m: int, t_min, t_max, wrenches):
    """Generators, subsets, box half-widths and centre, required wrenches (k, n)."""
    lo, hi = check_limits(t_min, t_max, m)
    gen = np.flatnonzero(hi > lo).astype(np.int64)
    if gen.size >= n:
        combos = np.array(list(combinations(gen.tolist(), n - 1)), dtype=np.int64)
        combos = combos.reshape(-1, n - 1)
    else:
        combos = np.zeros((0, n - 1), dtype=np.int64)  # flat: every pose has margin −∞
    X = np.zeros((1, n)) if wrenches is None else np.asarray(wrenches, dtype=np.float64)
    if X.ndim == 1:
        X = X[None]
    if X.ndim != 2 or X.shape[1] != n or X.shape[0] < 1 or not np.all(np.isfinite(X)):
        raise ValueError(
            f"wrenches: expected finite required wrenches of shape (k ≥ 1, {n}), got {X.shape}"
        )
    return gen, combos, lo, hi, np.ascontiguousarray(X)


def _flat_fix(combos, feas, marg, want):
    """No independent subset at all (fewer generators than n): every pose is flat."""
    if combos.shape[0] == 0:
        feas[:] = False
        if want:
            marg[:] = -np.inf


def feasible_batch(
    W,
    t_min,
    t_max,
    wrenches=None,
    offsets=None,
    valid=None,
    *,
    margin: bool = False,
    chunk: int = 256,
) -> FeasibleBatch:
    """Wrench feasibility of each structure matrix of a batch (compiled).

    Parameters
    ----------
    W : array_like, shape (N, n, m)
        Structure matrices (columns: wrench per unit tension), 2 ≤ n ≤ 6, in the caller's wrench
        space (moment rows divided by the characteristic length, if any, as for ``wrenches``).
        The margin is measured in that space, so the rows should be of one scale and the moments
        taken about a point near the attachments, e.g. ``structure_matrices(robot, ...,
        normalized=True, centred=True)`` with the wrenches mapped there (:func:`feasible_poses`
        does so itself); about a far point the set is nearly flat.
    t_min, t_max : array_like, shape (m,) or scalar
        Finite tension limits.
    wrenches : array_like, shape (k, n), optional
        Required external wrenches (default: one zero wrench).
    offsets : array_like, shape (N, n) or (n,), optional
        A per-pose wrench added to every required one (the gravity wrench ``w_g``): the tested
        points are ``−(offsets[p] + wrenches[i])``.
    valid : array_like of bool, shape (N,), optional
        Invalid poses are not feasible, margin −∞.
    margin : bool
        Also return the capacity margin (disables the early exit).
    chunk : int
        Consecutive poses per parallel task.
    """
    W = np.ascontiguousarray(np.asarray(W, dtype=np.float64))
    if W.ndim != 3 or not 2 <= W.shape[1] <= 6 or W.shape[2] < 1:
        raise ValueError(f"W: expected an array of shape (N, 2 ≤ n ≤ 6, m ≥ 1), got {W.shape}")
    N, n, m = W.shape
    gen, combos, tlo, thi, X = _setup(n, m, t_min, t_max, wrenches)
    half, tc = (thi - tlo) / 2.0, (thi + tlo) / 2.0
    B = check_pose_rows(np.zeros(n) if offsets is None else offsets, N, n, "offsets")
    v = check_valid(valid, N)
    feas = np.zeros(N, dtype=np.bool_)
    marg = np.zeros(N if margin else 0)
    nfac = np.zeros(N, dtype=np.int32)
    if N and combos.shape[0]:
        args = (W, np.ascontiguousarray(v), gen, combos, half, tlo, thi, tc,
                np.ascontiguousarray(B), X, bool(margin), feasible_params(), feas, marg,
                nfac)  # fmt: skip
        run_chunks(chunk_matrices, N, chunk, args)
    _flat_fix(combos, feas, marg, margin)
    if margin:
        marg[~v] = -np.inf
    return FeasibleBatch(
        feasible=feas, margin=marg if margin else None, valid=v.copy(), facets=nfac
    )


def _vector3(value: Any, name: str) -> np.ndarray:
    """A vector of 2 or 3 finite numbers as 3 (z = 0 for 2); zeros for None."""
    out = np.zeros(3)
    if value is not None:
        v = np.asarray(value, dtype=np.float64).ravel()
        if v.shape not in ((2,), (3,)) or not np.all(np.isfinite(v)):
            raise ValueError(f"{name}: expected a finite vector of 2 or 3, got {v.tolist()}")
        out[: v.size] = v
    return out


def feasible_poses(
    motion: str,
    anchors,
    attachments,
    positions,
    t_min,
    t_max,
    wrenches=None,
    *,
    rotations=None,
    thetas=None,
    mass: float = 0.0,
    com=None,
    gravity=None,
    margin: bool = False,
    min_length: float = 0.0,
    moment_length: float | None = None,
    chunk: int = 256,
    generators=None,
) -> FeasibleBatch:
    """Wrench feasibility of many poses, structure matrices and gravity built in the kernel.

    Parameters
    ----------
    motion : str
        One of :data:`MOTIONS`.
    anchors, attachments, positions, rotations, thetas, min_length
        As :func:`cablespan.cone.kernel.closure_poses`.
    t_min, t_max : array_like, shape (m,) or scalar
        Finite tension limits (N).
    wrenches : array_like, shape (k, n), optional
        Required external wrenches in physical units (force N, moment N·m about the platform
        origin, world frame); default one zero wrench (the static workspace). They are mapped
        to moments about the attachments' centroid per pose, as gravity and the cables are.
    mass : float
        Platform mass (kg); 0: no gravity.
    com : array_like, shape (3,) or (2,), optional
        Centre of mass in the platform frame (m); default the origin.
    gravity : array_like, shape (3,) or (2,), optional
        Gravity vector (m/s²), world frame; default (0, 0, −9.81) for spatial motions and none
        (zero) for planar ones.
    margin : bool
        Also return the capacity margin.
    generators : array_like, shape (h, n), optional
        Generators H_l of a zonotope added to every required wrench (physical units, moments
        about the platform origin, like ``wrenches``): the required set is then
        ``{w_i + Σ_l s_l H_l : |s_l| ≤ 1}``, decided and measured exactly through its support
        function (:func:`.facets.facet_margin`), with no certificate. Default none.
    moment_length : float, optional
        L: moment rows of W, of the wrenches and of ``w_g`` are divided by it (default: the
        largest attachment radius about the attachments' centroid for rigid bodies, 1 for point
        masses, as for closure). Verdicts do not depend on L except at rounding (L rescales the
        moment axes, an invertible map that maps AWS onto the new AWS).

    The test runs in the centred normalised wrench space of the closure kernel: every moment
    (of the cables, of ``w_g``, of the required wrenches) is taken about the attachments'
    centroid ``p + R c̄`` (:func:`cablespan.cone.columns.attachment_centroid`) and divided by L
    (*The moment reference point* in the module docstring): the verdicts are those of the
    physical robot and the margin is the same wherever the platform frame's origin is. The
    margin is measured in that space (N; moment rows about ``p + R c̄``, per L).
    """
    code, n, A, Bt, P, Rs, th = pose_arrays(
        motion, anchors, attachments, positions, rotations, thetas
    )
    m = A.shape[0]
    N = P.shape[0]
    # moments about the attachments' centroid (module docstring), as the closure kernel's
    Bt, centre, moment_length = centred_attachments(Bt, code, moment_length)
    if not (np.isfinite(min_length) and min_length >= 0.0):
        raise ValueError(f"min_length: expected a finite number ≥ 0, got {min_length!r}")
    if not (np.isfinite(mass) and mass >= 0.0):
        raise ValueError(f"mass: expected a finite number ≥ 0, got {mass!r}")
    g = _vector3(gravity, "gravity")
    if gravity is None and code >= 2:
        g[2] = -9.81
    c3 = _vector3(com, "com") - centre  # the centre of mass relative to the moment reference point
    gen, combos, tlo, thi, X = _setup(n, m, t_min, t_max, wrenches)
    half, tc = (thi - tlo) / 2.0, (thi + tlo) / 2.0
    H = np.zeros((0, n)) if generators is None else np.asarray(generators, dtype=np.float64)
    if H.ndim != 2 or H.shape[1] != n or not np.all(np.isfinite(H)):
        raise ValueError(f"generators: expected finite rows of shape (h, {n}), got {H.shape}")
    X, H = X.copy(), np.ascontiguousarray(H.copy())
    for Z in (X, H):
        if code == 1:
            Z[:, 2] /= moment_length
        elif code == 3:
            Z[:, 3:] /= moment_length
    feas = np.zeros(N, dtype=np.bool_)
    marg = np.zeros(N if margin else 0)
    nfac = np.zeros(N, dtype=np.int32)
    valid = np.zeros(N, dtype=np.bool_)
    remap = code in (1, 3) and bool(np.any(centre))
    if remap and (Rs.shape[0] == 1 if code == 3 else th.shape[0] == 1):  # one R for every pose
        Rm = Rs[0]
        if code == 1:  # as pose_rotation builds it
            ct, sn = math.cos(float(th[0])), math.sin(float(th[0]))
            Rm = np.array([[ct, -sn, 0.0], [sn, ct, 0.0], [0.0, 0.0, 1.0]])
        X = wrenches_about_centroid_once(code, Rm, X, centre, 1.0 / moment_length)
        H = wrenches_about_centroid_once(code, Rm, H, centre, 1.0 / moment_length)
        remap = False
    prm = feasible_params(float(min_length), float(moment_length), centre, remap)
    if N:
        args = (code, A, Bt, P, Rs, th, c3, float(mass) * g, gen,
                combos if combos.shape[0] else np.zeros((1, n - 1), dtype=np.int64), half, tlo,
                thi, tc, X, H, bool(margin), prm, feas, marg, valid, nfac)  # fmt: skip
        run_chunks(chunk_poses, N, chunk, args)
    _flat_fix(combos, feas, marg, margin)
    if margin:
        marg[~valid] = -np.inf
    return FeasibleBatch(feasible=feas, margin=marg if margin else None, valid=valid, facets=nfac)
