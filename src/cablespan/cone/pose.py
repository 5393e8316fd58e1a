"""The closure of one pose, compiled: the one-query test, a carried combination, the targets.

:func:`one_pose` is the whole per-pose decision (certificates, then the one-query test, then
:func:`per_target`); :func:`per_target` is what the SIMD lanes leave to a pose
(:func:`cablespan.cone.chunks.chunk_lanes`); :func:`pose_scratch` is the fixed-size per-thread
scratch. The reasons of each step are in :mod:`cablespan.cone.kernel`'s docstring.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import njit
from . import project
from .active import CUT, INSIDE, OUTSIDE, norm, query
from .basis import cholesky, cholesky_solve, pivoted_basis
from .certificates import certify, certify_open
from .params import (
    CERTIFICATES,
    EARLY_EXIT,
    MARGIN_CUT,
    ONE_QUERY,
    P_ANGLE,
    P_GRAM,
    P_RHO,
    P_ROUNDING,
    P_UNIT,
    SOURCES,
    WARM_POSES,
    WARM_TARGETS,
    closure_flags,
    closure_params,
)

__all__ = [
    "compile_per_target",
    "one_pose",
    "one_query",
    "per_target",
    "per_target_types",
    "pose_scratch",
]


# --------------------------------------------------------------------------------------------------
@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def one_query(U, mz, m, n, st, E, Q, R, qv, seed, nseed, prm, use_cut, rows):
    """The one-query closure test. Returns (verdict, iterations, size): 1 closed, 0 open, −1 unsure.

    **Claim.** Let ``â_1 … â_n`` be linearly independent unit generators among the columns of W.
    Then W positively spans R^n iff ``rank W = n`` and ``q = −Σ â_i ∈ co W``.

    *Proof.* (⇐) co W then contains ``â_1 … â_n`` and ``−Σ â_i``; these positively span R^n: any
    ``x = Σ x_i â_i`` (the â_i are a basis) equals ``Σ (x_i + t) â_i + t (−Σ â_i)``, and with
    ``t ≥ max(0, −min x_i)`` every coefficient is ≥ 0; so co W = R^n. (⇒) closure means
    co W = R^n, so rank W = n and q ∈ co W. ∎

    **The margin.** If W is not closed, co W = K ≠ R^n is a closed convex cone, so its polar
    ``K° = {y : y·x ≤ 0 ∀ x ∈ K}`` holds a unit y. With ``s = −Aᵀ y ≥ 0`` (A = [â_1 … â_n],
    â_i ∈ K): ``d(q, K) ≥ y·q = Σ s_i ≥ |s| = |Aᵀ y| ≥ σ_min(A)`` (Moreau). And the computed
    distance is the distance to a subcone, an upper bound of ``d(q, K)``. So, exactly as the
    reference decides at half the simplex inradius ρ, this test decides at ``σ/2`` with
    ``σ = 1/|R⁻¹|_F ≤ σ_min(A)`` (A = QR): closed iff ``d(q, co W) < σ/2`` — a verdict that no
    numerical error below σ/2 can flip. The iteration may stop as soon as ``|r_k| < σ/2``.

    **Consistency with the reference.** The basis is chosen by pivoted modified Gram–Schmidt on
    the unit generators (largest residual first), which maximises the margin; rank < n is declared
    when the largest squared residual is ≤ ``GRAM_PIVOT``, the reference's own test for "in the
    active span". The verdict is used only when the stop's tolerance at the scale of the query,
    ``τ|q| + noise``, is below ``σ/4``, half the decision margin; otherwise (−1) the caller runs
    the simplex test itself. The noise is infinite, so the test hands over, when the query's
    "outside" is no proof at this precision (:func:`query`: a stall, the cap, a stop reached
    only through the state's defect, a polar start within rounding). (A clean tolerance stop
    guarantees ``d_k − τ‖c*‖₁ ≤ d``, :mod:`cablespan.cone.tolerances`, so calling a closed system
    open needs ``‖c*‖₁ ≥ σ/(4τ)``, the same kind of bound as the simplex test's ``ρ/(2τ)``.)
    """
    piv = st[1]  # reuse the key array as the pivot list (it is rewritten by the query below)
    sigma = pivoted_basis(U, rows, mz, n, prm[P_GRAM], E, Q, R, piv, qv)  # rows: 0 … m − 1
    if sigma == 0.0:
        return 0, 0, 0  # rank W < n: not closed
    qn = 0.0
    for d in range(n):
        qn += qv[d] * qv[d]
    qn = math.sqrt(qn)
    cut = 0.5 * sigma if use_cut else 0.0
    out, dist, it, kk, nz = query(U, mz, m, n, qv, st, seed, nseed, cut, prm)
    if not prm[P_ANGLE] * qn + nz < 0.25 * sigma:
        return -1, it, kk  # the error bound is not below half the decision margin: unsure
    if out == INSIDE or out == CUT or dist < 0.5 * sigma:
        return 1, it, kk
    return 0, it, kk


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _carried_bound(U, S, cS, k, n, b, prm):
    """An upper bound on ``d(b, co W)`` from a carried combination ``Σ cS_i U[S_i]`` (cS ≥ 0).

    ``|b − Σ cS_i U[S_i]|`` plus the rounding floor of its terms: the combination lies in co W,
    so the distance can only be smaller.
    """
    res = 0.0
    bn = 0.0
    sc = 0.0
    for i in range(k):
        sc += cS[i]
    for d in range(n):
        s = 0.0
        for i in range(k):
            s += U[S[i], d] * cS[i]
        t = b[d] - s
        res += t * t
        bn += b[d] * b[d]
    return math.sqrt(res) + prm[P_ROUNDING] * n * prm[P_UNIT] * (math.sqrt(bn) + sc)


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _refit(U, S, cS, k, n, b, G, y):
    """Re-project ``b`` on span U[S] at this pose (Cholesky of the k×k Gram matrix), keeping
    ``cS = max(c, 0)``; False if the Gram matrix is not positive definite at working precision."""
    for i in range(k):
        for l2 in range(i + 1):
            s = 0.0
            for d in range(n):
                s += U[S[i], d] * U[S[l2], d]
            G[i, l2] = s
        s = 0.0
        for d in range(n):
            s += U[S[i], d] * b[d]
        y[i] = s
    if not cholesky(G, k, 0.0):  # G = C Cᵀ, C lower triangular, in place
        return False
    cholesky_solve(G, k, y)
    for i in range(k):
        cS[i] = y[i] if y[i] > 0.0 else 0.0
    return True


# --------------------------------------------------------------------------------------------------
# One pose, one chunk, the parallel drivers
# --------------------------------------------------------------------------------------------------
@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _minus_sum(U, mz, n, y):
    """``y = −Σ w_j`` over the generators (a candidate separating direction); returns y."""
    for d in range(n):
        s = 0.0
        for jj in range(mz):
            s += U[jj, d]
        y[d] = -s
    return y


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def one_pose(U, mz, m, n, T, st, aux, warm, wc, nwarm, have_prev, flags, prm, want_dist, drow, ps):
    """Closure of one pose (generators = rows of ``U[:mz]``): (closed, iterations).

    ``warm[v, :nwarm[v]]`` and ``wc[v, :nwarm[v]]`` are the final active set of target v at the
    previous pose and its coefficients; ``nwarm[k]`` (k = number of targets) is the target that
    failed there (−1: none). All are updated in place.

    Order of work, each step a proof that agrees with the reference's verdict:

    1. with warm poses, a carried combination (the previous pose's coefficients on its active
       set, else their re-projection at this pose) whose residual plus rounding floor is below
       ``ρ/2`` passes the target: ``d(w_v, co W)`` is below it, and the reference passes every
       target closer than ``ρ/2``. When distances are asked it must instead be at the rounding
       floor (the reference's "interior": distance 0);
    2. else, with no carried state, the one-query test;
    3. with distances (``ps``, the scratch of :mod:`cablespan.cone.project`; None for labels,
       and numba then prunes the branch, so a labels-only run never compiles that module), the
       lean projection of :func:`cablespan.cone.project.target_distance`, warm-started from the
       carried set, used only where it proves its answer;
    4. else the target's own iteration, warm-started from the carried set.

    Steps 1, 3 and 4 are :func:`per_target`, all that the lanes leave to a pose
    (:func:`.chunks.chunk_lanes`).
    """
    E, Q, R, qv, seed, _, S, Nb, t0, tt, yv, last, tw, rows = aux
    k_t = T.shape[0]
    rho = prm[P_RHO]
    total = 0
    warm_ok = flags[WARM_POSES] and have_prev
    if flags[CERTIFICATES] and rho > 0.0:
        labels_mode = not want_dist
        # with a null space of dimension 1 or 2 the null basis decides open poses too
        # (certify), and −Σ w_j is only checked as it is; otherwise certify_open takes steps
        by_null = 1 <= mz - n <= 2
        steps = 0 if by_null else 8
        tried_open = labels_mode and last[0] == 0  # after an open pose, the open proof first
        if tried_open and certify_open(U, mz, n, _minus_sum(U, mz, n, yv), prm, steps):
            return False, 0
        use_tw = warm_ok and last[0] == 1
        verdict = certify(U, mz, n, S, qv, Nb, t0, tt, prm, tw, use_tw, yv, labels_mode)
        if verdict == 1:
            last[0] = 1
            for jj in range(mz):
                tw[jj] = tt[jj]
            if want_dist:
                for tv in range(k_t):
                    drow[tv] = 0.0
            return True, 0
        if verdict == 0 or (
            labels_mode
            and not tried_open
            and not by_null
            and certify_open(U, mz, n, _minus_sum(U, mz, n, yv), prm, steps)
        ):
            last[0] = 0
            return False, 0
        last[0] = -1
    if flags[ONE_QUERY] and not want_dist and rho > 0.0 and not warm_ok:
        verdict, it, _ = one_query(
            U, mz, m, n, st, E, Q, R, qv, seed, np.int64(0), prm, flags[MARGIN_CUT], rows
        )
        total += it
        if verdict >= 0:
            for tv in range(k_t):
                nwarm[tv] = 0
            nwarm[k_t] = -1
            return verdict == 1, total
    closed, it = per_target(
        U, mz, m, n, T, st, aux, warm, wc, nwarm, have_prev, flags, prm, want_dist, drow, ps
    )
    return closed, total + it


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def per_target(
    U, mz, m, n, T, st, aux, warm, wc, nwarm, have_prev, flags, prm, want_dist, drow, ps
):
    """The per-target steps of :func:`one_pose` (1, 3 and 4 there): a carried combination, with
    distances the lean projection, else the target's own iteration; (closed, iterations). No
    certificate and no one-query test."""
    qv = aux[3]
    seed = aux[4]
    G = aux[5]
    act = st[0]
    c = st[4]
    k_t = T.shape[0]
    rho = prm[P_RHO]
    total = 0
    warm_ok = flags[WARM_POSES] and have_prev
    closed = True
    cut = 0.5 * rho if (flags[MARGIN_CUT] and not want_dist and rho > 0.0) else 0.0
    labels_only = not want_dist and rho > 0.0
    first = nwarm[k_t] if warm_ok else -1
    nwarm[k_t] = -1
    prev_k = -1
    if ps is not None:
        project.pose_setup(U, mz, n, T, ps)
    for step in range(k_t):
        if first >= 0:  # the target that failed at the previous pose goes first
            tv = first if step == 0 else (step - 1 if step - 1 < first else step)
        else:
            tv = step
        k = nwarm[tv]
        if ps is not None:
            k0 = k if warm_ok else np.int64(0)
            proven, dp, it, kk = project.target_distance(U, mz, n, T, tv, ps, warm, wc, k0, prm)
            if proven:
                total += it
                nwarm[tv] = kk
                prev_k = -1
                drow[tv] = dp
                if not (dp == 0.0 or dp < 0.5 * rho):
                    if closed:
                        nwarm[k_t] = tv
                    closed = False
                continue
        if warm_ok and k > 0:
            b = T[tv]
            floor = prm[P_ROUNDING] * n * prm[P_UNIT] * norm(b, n)
            bound = _carried_bound(U, warm[tv], wc[tv], k, n, b, prm) if labels_only else np.inf
            if not bound < 0.5 * rho and (labels_only or k == n):
                if _refit(U, warm[tv], wc[tv], k, n, b, G, qv):
                    bound = _carried_bound(U, warm[tv], wc[tv], k, n, b, prm)
            if (labels_only and bound < 0.5 * rho) or (not labels_only and bound <= 2.0 * floor):
                if want_dist:
                    drow[tv] = 0.0
                prev_k = -1
                continue
        ns = np.int64(0)
        if warm_ok and k > 0:
            ns = k
            for i in range(ns):
                seed[i] = warm[tv, i]
        elif flags[WARM_TARGETS] and prev_k > 0:
            ns = prev_k
            for i in range(ns):
                seed[i] = act[i]
        out, dist, it, kk, nz = query(U, mz, m, n, T[tv], st, seed, ns, cut, prm)
        total += it
        if ns > 0 and out == OUTSIDE and not nz < np.inf and not dist < 0.5 * rho:
            # a warm start ended "outside" without a proof (a stall, the cap, a stop through
            # the defect): the reference's cold iteration decides instead
            out, dist, it, kk, nz = query(U, mz, m, n, T[tv], st, seed, np.int64(0), cut, prm)
            total += it
        prev_k = kk
        for i in range(kk):
            warm[tv, i] = act[i]
            wc[tv, i] = c[i] if c[i] > 0.0 else 0.0
        nwarm[tv] = kk
        if want_dist:
            drow[tv] = dist
        ok = out == INSIDE or out == CUT or dist == 0.0 or dist < 0.5 * rho
        if not ok:
            if closed:
                nwarm[k_t] = tv
            closed = False
            if flags[EARLY_EXIT] and not want_dist:
                break
    return closed, total


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def pose_scratch(m, n, k_t):
    # np.zeros only (np.full, np.arange each compile an allocator of their own, into every caller)
    last = np.zeros(1, dtype=np.int64)
    last[0] = -1
    rows = np.zeros(m, dtype=np.int64)
    for j in range(m):
        rows[j] = j
    st = (
        np.zeros(n + 1, dtype=np.int64),  # act
        np.zeros(n + 1, dtype=np.int64),  # key
        np.zeros((n + 1, n + 1)),  # M
        np.zeros(n + 1),  # Atb
        np.zeros(n + 1),  # c
        np.zeros(n + 1),  # x
        np.zeros(n),  # r
        np.zeros(n + 1),  # v
        np.zeros(n + 1),  # w
        np.zeros(n),  # ap
        np.zeros(n + 1, dtype=np.int64),  # pool
    )
    aux = (
        np.zeros((m, n)),  # E: Gram–Schmidt residuals
        np.zeros((n, n)),  # Q
        np.zeros((n, n)),  # R
        np.zeros(n),  # qv: the query point / a column of R⁻¹
        np.zeros(n + 1, dtype=np.int64),  # seed: a warm-start active set
        np.zeros((n + 1, n + 1)),  # G: Cholesky factor of a carried set's Gram matrix
        np.zeros((n + 1, n)),  # S: Cholesky factor of W Wᵀ (row n: 1 / its diagonal)
        np.zeros((m, 2)),  # Nb: a null basis (k ≤ 2)
        np.zeros(m),  # t0
        np.zeros(m),  # tt: a candidate null vector
        np.zeros(n),  # yv: a candidate separating direction
        last,  # previous certified verdict (1 closed, 0 open, −1 none)
        np.zeros(m),  # tw: the previous pose's closure certificate
        rows,  # 0 … m − 1, the generators' rows for pivoted_basis
    )
    warm = np.zeros((k_t + 1, n + 1), dtype=np.int64)
    wc = np.zeros((k_t + 1, n + 1))
    nwarm = np.zeros(k_t + 1, dtype=np.int64)
    return st, aux, warm, wc, nwarm


def per_target_types(m: int, n: int, k_t: int, distances: bool) -> tuple:
    """The numba types of the arguments that the chunk functions pass to :func:`per_target`
    (m cables, wrench dimension n, k_t targets, with or without distances): objects built as
    they build theirs (:func:`pose_scratch` run as Python, ``np.zeros``, ``project.scratch``), then
    typed by ``numba.typeof``."""
    import numba

    scratch = getattr(pose_scratch, "py_func", pose_scratch)
    st, aux, warm, wc, nwarm = scratch(m, n, k_t)
    flags = closure_flags(True, False, True, True, True, True)
    ps = project.scratch(m, n, k_t) if distances else None
    U, T, drow = np.zeros((m, n)), np.zeros((k_t, n)), np.zeros(k_t)
    args = (U, m, m, n, T, st, aux, warm, wc, nwarm, np.bool_(False), flags, closure_params(1.0),
            bool(distances), drow, ps)  # fmt: skip
    return tuple(numba.typeof(a) for a in args)


def compile_per_target(spec: dict) -> None:
    """The helper process's job (:mod:`cablespan.cone.precompile`): compile :func:`per_target`
    for ``spec`` (``m``, ``n``, ``k_t``, ``distances``) into numba's disk cache."""
    per_target.compile(per_target_types(spec["m"], spec["n"], spec["k_t"], spec["distances"]))
