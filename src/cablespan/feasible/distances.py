"""The distance from one point per pose to its AWS, compiled: Wolfe's iteration (GJK).

The compiled :func:`cablespan.feasible.aws_distance` (:mod:`cablespan.feasible.gjk`: its
docstring has the termination and tolerance argument), for "how far from feasible", parallel
over poses as the other kernels (:func:`cablespan.cone.threads.run_chunks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..cone import tolerances as tol
from ..cone.threads import run_chunks
from ..jit import njit
from .params import P_ROUNDING, P_UNIT, SOURCES, feasible_params
from .zonotope import check_limits, check_pose_rows, check_valid

__all__ = ["DISTANCE_STATUS", "DistanceBatch", "aws_distance_batch"]

#: Status codes of :func:`aws_distance_batch`.
DISTANCE_STATUS = ("inside", "outside", "stalled", "invalid")


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _support_point(Wc, n, lo, hi, x, y, v, tv):
    """``v = W t − x`` with ``t_j = t_min_j`` where ``(Wᵀy)_j > 0``, else ``t_max_j``."""
    m = Wc.shape[0]
    for d in range(n):
        v[d] = -x[d]
    for j in range(m):
        s = 0.0
        for d in range(n):
            s += Wc[j, d] * y[d]
        tj = lo[j] if s > 0.0 else hi[j]
        tv[j] = tj
        for d in range(n):
            v[d] += Wc[j, d] * tj


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _affine_weights(S, k, n, alpha, A, rhs):
    """Weights (Σα = 1) of the point of aff(S[:k]) nearest the origin; False if degenerate.

    Normal equations of ``min |s₀ + Σ β_i (s_i − s₀)|`` by Gaussian elimination with partial
    pivoting; for a full corral (n + 1 points) the square system ``D β = −s₀`` instead, whose
    solution is the barycentric coordinates of the origin to accuracy κ·u (the normal equations
    would give κ²·u, and a point inside at a distance above the floor: a false stall). A pivot
    at rounding level (an affinely dependent corral: 1e-14 of the Gram scale, or 1e-7 of the
    entries' scale for the square system, the same relative level) returns False.
    """
    if k == 1:
        alpha[0] = 1.0
        return True
    q = k - 1
    amax = 0.0
    if q == n:  # a full corral: the square system D β = −s₀ itself (condition κ, not κ²)
        for a in range(n):
            for b in range(q):
                A[a, b] = S[b + 1, a] - S[0, a]
                if abs(A[a, b]) > amax:
                    amax = abs(A[a, b])
            rhs[a] = -S[0, a]
        amax *= 1e7  # the pivot test below is on |A| here (a sine), not on a Gram's (a sine²)
    else:
        for a in range(q):
            for b in range(q):
                s = 0.0
                for d in range(n):
                    s += (S[a + 1, d] - S[0, d]) * (S[b + 1, d] - S[0, d])
                A[a, b] = s
                if abs(s) > amax:
                    amax = abs(s)
            s = 0.0
            for d in range(n):
                s += (S[a + 1, d] - S[0, d]) * S[0, d]
            rhs[a] = -s
    for c in range(q):
        piv = c
        for a in range(c + 1, q):
            if abs(A[a, c]) > abs(A[piv, c]):
                piv = a
        if not abs(A[piv, c]) > 1e-14 * amax:
            return False
        if piv != c:
            for b in range(q):
                A[c, b], A[piv, b] = A[piv, b], A[c, b]
            rhs[c], rhs[piv] = rhs[piv], rhs[c]
        for a in range(c + 1, q):
            f = A[a, c] / A[c, c]
            for b in range(c, q):
                A[a, b] -= f * A[c, b]
            rhs[a] -= f * rhs[c]
    tot = 0.0
    for a in range(q - 1, -1, -1):
        s = rhs[a]
        for b in range(a + 1, q):
            s -= A[a, b] * alpha[b + 1]
        alpha[a + 1] = s / A[a, a]
        tot += alpha[a + 1]
    alpha[0] = 1.0 - tot
    return True


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _distance(Wc, n, lo, hi, tc, x, floor, angle, cap, ds):
    """Wolfe's iteration for ``d(x, AWS)``: (distance, lower bound, iterations, status)."""
    S, lam, alpha, A, rhs, y, v, tv = ds
    m = Wc.shape[0]
    for d in range(n):
        s = 0.0
        for j in range(m):
            s += Wc[j, d] * tc[j]
        y[d] = s - x[d]  # towards the centre
    _support_point(Wc, n, lo, hi, x, y, v, tv)
    k = 1
    for d in range(n):
        S[0, d] = v[d]
        y[d] = v[d]
    lam[0] = 1.0
    best = np.inf
    lower = 0.0
    it = 0
    status = 2
    while it < cap:
        it += 1
        ny = 0.0
        for d in range(n):
            ny += y[d] * y[d]
        ny = math.sqrt(ny)
        if ny <= floor:
            return 0.0, 0.0, it, 0
        _support_point(Wc, n, lo, hi, x, y, v, tv)
        s = 0.0
        for d in range(n):
            s += y[d] * v[d]
        lower = min(max(0.0, s / ny), ny)
        if ny - lower <= angle * ny + floor:
            status = 1
            break
        if not ny < best or k > n:
            break  # no decrease at rounding level (or a full corral that did not close): stalled
        best = ny
        for d in range(n):
            S[k, d] = v[d]
        lam[k] = 0.0
        k += 1
        for _ in range(n + 2):
            if not _affine_weights(S, k, n, alpha, A, rhs):
                k -= 1  # the new point is affinely dependent at rounding level: drop it
                break
            allpos = True
            for i in range(k):
                if not alpha[i] > 0.0:
                    allpos = False
            if allpos:
                for i in range(k):
                    lam[i] = alpha[i]
                break
            imin = -1
            rmin = np.inf
            for i in range(k):
                if not alpha[i] > 0.0:
                    gap = lam[i] - alpha[i]  # 0 only when λ = α = 0: that weight vanishes now
                    r = lam[i] / gap if gap > 0.0 else 0.0
                    if r < rmin:
                        rmin = r
                        imin = i
            kk = 0
            tot = 0.0
            for i in range(k):
                li = lam[i] + rmin * (alpha[i] - lam[i])
                if i != imin and li > 0.0:
                    for d in range(n):
                        S[kk, d] = S[i, d]
                    lam[kk] = li
                    tot += li
                    kk += 1
            k = kk
            for i in range(k):
                lam[i] /= tot
        for d in range(n):
            s = 0.0
            for i in range(k):
                s += lam[i] * S[i, d]
            y[d] = s
    ny = 0.0
    for d in range(n):
        ny += y[d] * y[d]
    ny = math.sqrt(ny)
    if ny <= floor:
        return 0.0, 0.0, it, 0
    return ny, lower, it, status


@njit(cache=True, sources=SOURCES, nogil=True, fastmath=False, error_model="numpy")
def chunk_distance(lo_i, hi_i, chunk, W, valid, X, lo, hi, tc, prm, angle, cap, dist, low, iters,
                    stat):  # fmt: skip
    n = W.shape[1]
    m = W.shape[2]
    ds = (
        np.zeros((n + 1, n)),  # S: the corral
        np.zeros(n + 1),  # lam
        np.zeros(n + 1),  # alpha
        np.zeros((n, n)),  # A: normal equations
        np.zeros(n),  # rhs
        np.zeros(n),  # y
        np.zeros(n),  # v
        np.zeros(m),  # tv
    )
    Wc = np.zeros((m, n))
    x = np.zeros(n)
    for p in range(lo_i, hi_i):
        ok = valid[p]
        xi = p if X.shape[0] > 1 else 0
        scale = 0.0
        if ok:
            for d in range(n):
                x[d] = X[xi, d]
                if not abs(x[d]) < np.inf:
                    ok = False
                scale += x[d] * x[d]
            scale = math.sqrt(scale)
            for j in range(m):
                s = 0.0
                for d in range(n):
                    Wc[j, d] = W[p, d, j]
                    s += Wc[j, d] * Wc[j, d]
                if not s < np.inf:
                    ok = False
                scale += math.sqrt(s) * max(abs(lo[j]), abs(hi[j]))
        if not ok:
            dist[p] = np.inf
            low[p] = 0.0
            iters[p] = 0
            stat[p] = 3
            continue
        floor = prm[P_ROUNDING] * n * prm[P_UNIT] * scale
        dd, lb, it, sc = _distance(Wc, n, lo, hi, tc, x, floor, angle, cap, ds)
        dist[p] = dd
        low[p] = lb
        iters[p] = it
        stat[p] = sc


@dataclass(frozen=True)
class DistanceBatch:
    """Distances from one point per pose to its AWS (see :func:`aws_distance_batch`).

    Attributes
    ----------
    distance : ndarray, shape (N,)
        Upper bound of ``d(x, AWS)``; exactly 0 at or below the rounding floor (feasible); inf
        for an invalid pose.
    lower : ndarray, shape (N,)
        Proven lower bound (a separating plane).
    iterations : ndarray of int32, shape (N,)
    status : ndarray of int8, shape (N,)
        Index into :data:`DISTANCE_STATUS`.
    """

    distance: np.ndarray
    lower: np.ndarray
    iterations: np.ndarray
    status: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        return self.distance == 0.0


def aws_distance_batch(W, t_min, t_max, points, valid=None, *, chunk: int = 256) -> DistanceBatch:
    """``d(x_p, AWS_p)`` for every pose p: :func:`cablespan.feasible.aws_distance`, compiled.

    Parameters
    ----------
    W : array_like, shape (N, n, m)
        Structure matrices.
    t_min, t_max : array_like, shape (m,) or scalar
        Finite tension limits.
    points : array_like, shape (N, n) or (n,)
        The points, ``x = −w_e`` for a balance question.
    valid : array_like of bool, shape (N,), optional
        Invalid poses get distance inf, status ``invalid``.
    """
    from .gjk import ITERATION_CAP

    W = np.ascontiguousarray(np.asarray(W, dtype=np.float64))
    if W.ndim != 3 or not 1 <= W.shape[1] <= 6 or W.shape[2] < 1:
        raise ValueError(f"W: expected an array of shape (N, n ≤ 6, m ≥ 1), got {W.shape}")
    N, n, m = W.shape
    lo, hi = check_limits(t_min, t_max, m)
    X = check_pose_rows(points, N, n, "points")
    v = check_valid(valid, N)
    dist = np.zeros(N)
    low = np.zeros(N)
    iters = np.zeros(N, dtype=np.int32)
    stat = np.zeros(N, dtype=np.int8)
    if N:
        args = (W, np.ascontiguousarray(v), np.ascontiguousarray(X), lo, hi, (lo + hi) / 2.0,
                feasible_params(), tol.ANGLE, ITERATION_CAP, dist, low, iters, stat)  # fmt: skip
        run_chunks(chunk_distance, N, chunk, args)
    return DistanceBatch(distance=dist, lower=low, iterations=iters, status=stat)
