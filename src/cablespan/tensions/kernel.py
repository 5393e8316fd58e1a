"""Compiled tension distribution: a primal active-set method on the small dense QP of each pose.

Per pose, in the centred normalised wrench space of the feasibility kernel (moments about the
attachments' centroid ``p + R c̄``, divided by L: :func:`cablespan.feasible.feasible_poses`,
*The moment reference point*), with the columns ``W̃`` and the required wrench ``w̃`` (what the
cables must supply, ``W̃ t = w̃``), the kernel finds

    t* = argmin ‖t − r‖₂   subject to   W̃ t = w̃,   lo ≤ t ≤ hi                       (QP)

or, when no t in the box balances ``w̃``, the *least-violation point*: among the t of the box
minimising ``‖W̃ t − w̃‖₂``, the one nearest r. (The minimisers form the face ``{t ∈ box :
W̃ t = w̃*}``, ``w̃*`` the point of the available wrench set nearest ``w̃``, which is unique: the
least-violation point is (QP) for ``w̃*``.) The residual reported is ``‖W̃ t − w̃‖₂`` at the
returned t, in that space (N; moment rows per L about the centroid).

**Algorithm** (all with a *working set*: each cable free, or held at its lower or upper limit):

1. *Warm guess.* The previous pose's working set (a chunk's first pose: all cables free) gives
   the equality-constrained problem ``min ‖t_F − r_F‖ s.t. W̃_F t_F = w̃ − W̃_A t_A``, solved by
   ``t_F = r_F + W̃_Fᵀ λ``, ``(W̃_F W̃_Fᵀ) λ = w̃ − W̃_A t_A − W̃_F r_F`` (Cholesky with diagonal
   pivoting, :func:`_psd_solve`). If W̃_F has rank n, the free tensions lie in their limits and
   the multipliers ``μ_j = t_j − r_j − (W̃ᵀλ)_j`` of the held cables have the signs of a minimum
   (≥ 0 at a lower limit, ≤ 0 at an upper one, to :data:`MULTIPLIER_REL` of the tension scale),
   these are the KKT conditions of the convex (QP): the point is its solution. Along a
   trajectory this is the usual case (one 6 × 6 solve a step).
2. Otherwise *phase 1*: a primal active-set method (bounded-variable least squares, Stark and
   Parker 1995) for ``min ‖W̃ t − w̃‖²`` over the box, from the box centre: each iteration solves
   the least-squares problem of the free tensions (normal equations ``W̃_Fᵀ W̃_F δ = W̃_Fᵀ e``,
   pivoted Cholesky) and steps towards it until a limit blocks; at a stationary point the
   held cable whose gradient ``(W̃ᵀ(W̃ t − w̃))_j`` points into the box the most is freed.
3. *Phase 2*: the primal active-set method of Nocedal and Wright (Algorithm 16.3) for (QP) with
   right-hand side b from phase 1's point: b = w̃ if its residual is within
   :data:`CANDIDATE_REL` of the scale (then the final residual decides, below), else
   ``b = W̃ t₁`` (the nearest available wrench: the least-violation point). Steps go to the
   working set's minimiser (step 1's formula), blocked by the first limit reached; at a
   minimiser the held cable with the most negative multiplier is freed.

A pose is **feasible** when the returned t (in the box, by construction: held tensions are their
limits exactly, free ones are checked to lie within them) has ``‖W̃ t − w̃‖ ≤ FEASIBLE_REL ·
scale``, ``scale = ‖w̃‖ + Σ_j ‖W̃_j‖ max(|lo_j|, |hi_j|)`` (the size of the terms of ``W̃ t``,
so the test is unit-free). If phase 2 with b = w̃ ends above it, the pose is infeasible and
phase 2 runs again with b = ``W̃ t₁``.

Both active-set loops stop after :data:`ITERATION_CAP` iterations (a guard against cycling at
rounding level; the result is then what the last iterate gives, and the feasibility test
above still holds for it).

Invalid poses (a zero-length cable, non-finite geometry or wrench): tensions 0, feasible False,
residual inf, valid False (no NaN in the results).
"""

from __future__ import annotations

import math

import numpy as np

from ..cone.basis import cholesky_solve
from ..cone.columns import cable_columns, pose_rotation, wrenches_about_centroid
from ..jit import njit

#: The files this kernel compiles in (numba's cache checks only a function's own file):
#: the cable geometry of :mod:`cablespan.cone.columns`, the Cholesky solve of
#: :mod:`cablespan.cone.basis`, and this file.
SOURCES = ("cone/basis.py", "cone/columns.py", "tensions/kernel.py")

__all__ = ["CANDIDATE_REL", "FEASIBLE_REL", "ITERATION_CAP", "MULTIPLIER_REL", "chunk_tensions"]

#: A pose is feasible when the returned tensions balance the wrench to this fraction of the
#: scale (module docstring). Far above the rounding of the solve (κ(W̃_F)·u), far below any
#: physical tolerance.
FEASIBLE_REL = 1e-10
#: Phase 1's residual below which phase 2 is tried with the exact right-hand side w̃.
CANDIDATE_REL = 1e-8
#: Multipliers of held cables may have the wrong sign by this fraction of the tension scale
#: (max |limit|, |reference|), and a step this small (same scale) counts as none.
MULTIPLIER_REL = 1e-11
#: Active-set iterations per phase, at most (per cable: each iteration holds or frees one).
ITERATION_CAP = 64
#: Relative pivot below which the Cholesky factor drops a direction (a dependent column).
PIVOT_REL = 1e-13


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _psd_solve(A, k, c, y, perm):
    """Solve ``A y = c`` (A: k × k, symmetric positive semidefinite, overwritten) by Cholesky
    with diagonal pivoting; directions with a pivot ≤ PIVOT_REL · max diagonal are dropped (their
    y is 0: the basic solution, exact when c is in the range of A). Returns the rank."""
    amax = 0.0
    for i in range(k):
        perm[i] = i
        if A[i, i] > amax:
            amax = A[i, i]
    tol = PIVOT_REL * amax
    rank = 0
    for j in range(k):
        p = j
        for i in range(j + 1, k):
            if A[i, i] > A[p, p]:
                p = i
        if not A[p, p] > tol:
            break
        if p != j:
            for i in range(k):
                A[i, j], A[i, p] = A[i, p], A[i, j]
            for i in range(k):
                A[j, i], A[p, i] = A[p, i], A[j, i]
            perm[j], perm[p] = perm[p], perm[j]
        d = math.sqrt(A[j, j])
        A[j, j] = d
        for i in range(j + 1, k):
            A[i, j] /= d
        for i in range(j + 1, k):  # the trailing block, both triangles (pivots swap rows/cols)
            for q in range(j + 1, k):
                A[i, q] -= A[i, j] * A[q, j]
        rank += 1
    # forward (L z = c_perm) and back (Lᵀ x = z) substitution on the leading rank × rank block
    for i in range(rank):  # c_perm, then z, then x, in permuted order (the caller unpermutes)
        y[i] = c[perm[i]]
    cholesky_solve(A, rank, y)
    for i in range(rank, k):
        y[i] = 0.0
    return rank


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _unpermute(y, perm, k, out):
    for i in range(k):
        out[perm[i]] = y[i]


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _eqp(Wc, n, flags, lo, hi, r, b, tt, lam, sc):
    """Minimiser of ‖t − r‖ on the working set (module docstring, step 1) into ``tt``, its
    multiplier λ into ``lam``; returns the rank of W̃_F."""
    G, c, yp, perm = sc
    m = Wc.shape[0]
    for d in range(n):
        c[d] = b[d]
        for e in range(n):
            G[d, e] = 0.0
    for j in range(m):
        if flags[j] == 0:
            v = r[j]
            for d in range(n):
                wd = Wc[j, d]
                for e in range(d + 1):
                    G[d, e] += wd * Wc[j, e]
        else:
            v = lo[j] if flags[j] < 0 else hi[j]
        for d in range(n):
            c[d] -= Wc[j, d] * v
    for d in range(n):
        for e in range(d + 1, n):
            G[d, e] = G[e, d]
    rank = _psd_solve(G, n, c, yp, perm)
    _unpermute(yp, perm, n, lam)
    for j in range(m):
        if flags[j] == 0:
            s = r[j]
            for d in range(n):
                s += Wc[j, d] * lam[d]
            tt[j] = s
        else:
            tt[j] = lo[j] if flags[j] < 0 else hi[j]
    return rank


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _residual(Wc, n, t, b):
    m = Wc.shape[0]
    s2 = 0.0
    for d in range(n):
        s = -b[d]
        for j in range(m):
            s += Wc[j, d] * t[j]
        s2 += s * s
    return math.sqrt(s2)


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _ratio_step(flags, lo, hi, t, tt):
    """Step t towards tt, stopped by the first limit reached (that cable is then held).
    Returns the largest |step| component (before the step)."""
    m = t.shape[0]
    alpha = 1.0
    block = -1
    big = 0.0
    for j in range(m):
        if flags[j] != 0:
            continue
        p = tt[j] - t[j]
        if abs(p) > big:
            big = abs(p)
        if p < 0.0 and tt[j] < lo[j]:
            a = (lo[j] - t[j]) / p
            if a < alpha:
                alpha = a
                block = j
        elif p > 0.0 and tt[j] > hi[j]:
            a = (hi[j] - t[j]) / p
            if a < alpha:
                alpha = a
                block = j
    alpha = max(alpha, 0.0)
    for j in range(m):
        if flags[j] == 0:
            t[j] = t[j] + alpha * (tt[j] - t[j])
            if t[j] < lo[j]:  # rounding of the step: the limits hold exactly
                t[j] = lo[j]
            elif t[j] > hi[j]:
                t[j] = hi[j]
    if block >= 0:
        if tt[block] < lo[block]:
            t[block] = lo[block]
            flags[block] = -1
        else:
            t[block] = hi[block]
            flags[block] = 1
    return big


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _phase2(Wc, n, flags, lo, hi, r, b, t, tt, lam, sc, tscale):
    """Nocedal–Wright 16.3 for (QP) with right-hand side b from t (in the box); iterations."""
    m = Wc.shape[0]
    tiny = MULTIPLIER_REL * tscale
    it = 0
    while it < ITERATION_CAP:
        it += 1
        _eqp(Wc, n, flags, lo, hi, r, b, tt, lam, sc)
        big = 0.0
        for j in range(m):
            if flags[j] == 0 and abs(tt[j] - t[j]) > big:
                big = abs(tt[j] - t[j])
        if big > tiny:
            _ratio_step(flags, lo, hi, t, tt)
            continue
        for j in range(m):  # at the working set's minimiser: t = tt (within the limits)
            if flags[j] == 0:
                t[j] = min(max(tt[j], lo[j]), hi[j])
        worst = -tiny
        jw = -1
        for j in range(m):
            if flags[j] == 0:
                continue
            s = t[j] - r[j]
            for d in range(n):
                s -= Wc[j, d] * lam[d]
            mu = s if flags[j] < 0 else -s
            if mu < worst:
                worst = mu
                jw = j
        if jw < 0:
            return it
        flags[jw] = 0
    return it


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _phase1(Wc, n, flags, lo, hi, w, t, tt, sc1, gscale, tscale):
    """Bounded-variable least squares ``min ‖W̃ t − w̃‖`` over the box from t; iterations."""
    H, g, yp, perm, idx, e, dl = sc1
    m = Wc.shape[0]
    tiny = MULTIPLIER_REL * tscale
    gtol = MULTIPLIER_REL * gscale
    it = 0
    while it < ITERATION_CAP:
        it += 1
        for d in range(n):
            s = -w[d]
            for j in range(m):
                s += Wc[j, d] * t[j]
            e[d] = -s  # w̃ − W̃ t
        k = 0
        for j in range(m):
            if flags[j] == 0:
                idx[k] = j
                k += 1
        for a in range(k):
            ja = idx[a]
            s = 0.0
            for d in range(n):
                s += Wc[ja, d] * e[d]
            g[a] = s
            for q in range(a + 1):
                jq = idx[q]
                s = 0.0
                for d in range(n):
                    s += Wc[ja, d] * Wc[jq, d]
                H[a, q] = s
                H[q, a] = s
        big = 0.0
        if k:
            _psd_solve(H, k, g, yp, perm)
            _unpermute(yp, perm, k, dl)
            for a in range(k):
                if abs(dl[a]) > big:
                    big = abs(dl[a])
        if big > tiny:
            for j in range(m):
                tt[j] = t[j]
            for a in range(k):
                tt[idx[a]] = t[idx[a]] + dl[a]
            _ratio_step(flags, lo, hi, t, tt)
            continue
        worst = gtol
        jw = -1
        for j in range(m):
            if flags[j] == 0:
                continue
            s = 0.0
            for d in range(n):
                s += Wc[j, d] * e[d]  # −gradient: > 0 asks t_j up
            v = s if flags[j] < 0 else -s
            if v > worst:
                worst = v
                jw = j
        if jw < 0:
            return it
        flags[jw] = 0
    return it


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _scratches(m, n):
    sc = (np.zeros((n, n)), np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int64))
    sc1 = (
        np.zeros((m, m)),
        np.zeros(m),
        np.zeros(m),
        np.zeros(m, dtype=np.int64),
        np.zeros(m, dtype=np.int64),
        np.zeros(n),
        np.zeros(m),
    )
    return sc, sc1


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def solve_pose(Wc, n, lo, hi, r, w, t, flags, tt, lam, sc, sc1, t1, f1, bb):
    """One pose (module docstring): t (m,) and the working set ``flags`` in and out (the warm
    guess), returns (feasible, residual, iterations); the other arguments are scratch."""
    m = Wc.shape[0]
    scale = 0.0
    for d in range(n):
        scale += w[d] * w[d]
    scale = math.sqrt(scale)
    tscale = 0.0
    for j in range(m):
        s = 0.0
        for d in range(n):
            s += Wc[j, d] * Wc[j, d]
        big = max(abs(lo[j]), abs(hi[j]))
        scale += math.sqrt(s) * big
        tscale = max(tscale, big, abs(r[j]))
    if not tscale > 0.0:
        tscale = 1.0
    ftol = FEASIBLE_REL * scale
    tiny = MULTIPLIER_REL * tscale
    # 1. the warm guess
    rank = _eqp(Wc, n, flags, lo, hi, r, w, tt, lam, sc)
    ok = rank == n
    if ok:
        for j in range(m):
            if flags[j] == 0:
                if not (tt[j] >= lo[j] and tt[j] <= hi[j]):
                    ok = False
                    break
            else:
                s = tt[j] - r[j]
                for d in range(n):
                    s -= Wc[j, d] * lam[d]
                mu = s if flags[j] < 0 else -s
                if mu < -tiny:
                    ok = False
                    break
    if ok:
        res = _residual(Wc, n, tt, w)
        if res <= ftol:
            for j in range(m):
                t[j] = tt[j]
            return True, res, 0
    # 2. phase 1 from the box centre, all cables free
    for j in range(m):
        t1[j] = 0.5 * (lo[j] + hi[j])
        f1[j] = 0
    it = _phase1(Wc, n, f1, lo, hi, w, t1, tt, sc1, scale, tscale)
    res1 = _residual(Wc, n, t1, w)
    # 3. phase 2
    if res1 <= CANDIDATE_REL * scale:
        for j in range(m):
            t[j] = t1[j]
            flags[j] = f1[j]
        it += _phase2(Wc, n, flags, lo, hi, r, w, t, tt, lam, sc, tscale)
        res = _residual(Wc, n, t, w)
        if res <= ftol:
            return True, res, it
    for d in range(n):  # the nearest available wrench: b = W̃ t₁
        s = 0.0
        for j in range(m):
            s += Wc[j, d] * t1[j]
        bb[d] = s
    for j in range(m):
        t[j] = t1[j]
        flags[j] = f1[j]
    it += _phase2(Wc, n, flags, lo, hi, r, bb, t, tt, lam, sc, tscale)
    return False, _residual(Wc, n, t, w), it


@njit(cache=True, sources=SOURCES, nogil=True, fastmath=False, error_model="numpy")
def chunk_tensions(lo_i, hi_i, chunk, code, A, Bt, P, Rs, thetas, X, remap, prm, lo, hi, r, T,
                   feas, resid, valid, iters):  # fmt: skip
    """Poses ``lo_i … hi_i − 1`` (:func:`cablespan.cone.threads.run_chunks`): the columns of each
    pose (:func:`cablespan.cone.columns.cable_columns`), its required wrench ``X[p]`` (moments
    already divided by L) moved to the attachments' centroid when ``remap``, then
    :func:`solve_pose`. The warm working set restarts at every multiple of ``chunk``."""
    m = A.shape[0]
    n = X.shape[1]
    Wc = np.zeros((m, n))
    Rm = np.eye(3)
    Xc = np.zeros((1, n))
    w = np.zeros(n)
    t = np.zeros(m)
    tt = np.zeros(m)
    t1 = np.zeros(m)
    lam = np.zeros(n)
    bb = np.zeros(n)
    flags = np.zeros(m, dtype=np.int64)
    f1 = np.zeros(m, dtype=np.int64)
    sc, sc1 = _scratches(m, n)
    fresh = lo_i + chunk
    for p in range(lo_i, hi_i):
        if p == fresh:
            fresh += chunk
            for j in range(m):
                flags[j] = 0
        pose_rotation(code, Rs, thetas, p, Rm)
        ok = cable_columns(code, A, Bt, P, p, Rm, Wc, n, prm)
        if ok:
            if remap:
                wrenches_about_centroid(code, Rm, X[p : p + 1], Xc, prm)
                for d in range(n):
                    w[d] = Xc[0, d]
            else:
                for d in range(n):
                    w[d] = X[p, d]
            for d in range(n):
                if not abs(w[d]) < np.inf:
                    ok = False
        valid[p] = ok
        if not ok:
            for j in range(m):
                T[p, j] = 0.0
                flags[j] = 0
            feas[p] = False
            resid[p] = np.inf
            iters[p] = 0
            continue
        f, res, it = solve_pose(Wc, n, lo, hi, r, w, t, flags, tt, lam, sc, sc1, t1, f1, bb)
        for j in range(m):
            T[p, j] = t[j]
        feas[p] = f
        resid[p] = res
        iters[p] = it
