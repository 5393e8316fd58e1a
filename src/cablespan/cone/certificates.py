"""The closure kernel's certificates, per pose, compiled: proofs before any cone distance.

:func:`certify` seeks a strictly positive null vector of W with a proven margin (closed) or, for
a null space of dimension 1 or 2, proves the opposite from the null basis; :func:`certify_open`
seeks a direction with every generator strictly on its negative side (open);
:func:`open_from_null` is the open proof from a null basis the SIMD lanes computed
(:mod:`cablespan.cone.lanes` runs the same steps on blocks of poses). Neither proves anything
when it fails: the pose then goes on to the cone distances (:mod:`.pose`).
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import njit
from .active import dot, norm
from .lanes import arc
from .params import P_ROUNDING, P_UNIT, SOURCES

__all__ = ["certify", "certify_open", "open_from_null"]


# --------------------------------------------------------------------------------------------------
# Closure certificate: a strictly positive null vector
# --------------------------------------------------------------------------------------------------
@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _gram_cholesky(U, mz, n, S, zb):
    """``W Wᵀ = C Cᵀ`` (C in the lower triangle of S[:n], ``1/C_dd`` in S[n]) and
    ``σ = 1/|C⁻¹|_F ≤ σ_min(W)``; σ = 0 if ``W Wᵀ`` is not positive definite at working
    precision."""
    for d in range(n):
        for e in range(d + 1):
            s = 0.0
            for j in range(mz):
                s += U[j, d] * U[j, e]
            S[d, e] = s
    for d in range(n):
        for e in range(d + 1):
            s = S[d, e]
            for f in range(e):
                s -= S[d, f] * S[e, f]
            if d == e:
                if not s > 0.0:
                    return 0.0
                S[d, d] = math.sqrt(s)
                S[n, d] = 1.0 / S[d, d]  # row n: the reciprocals, so solves multiply
            else:
                S[d, e] = s * S[n, e]
    fro = 0.0
    for col in range(n):
        for d in range(col, n):
            s = 1.0 if d == col else 0.0
            for f in range(col, d):
                s -= S[d, f] * zb[f]
            zb[d] = s * S[n, d]
            fro += zb[d] * zb[d]
    return 1.0 / math.sqrt(fro)


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _gram_solve(S, n, z):
    """``z ← (W Wᵀ)⁻¹ z`` in place: forward ``C u = z``, back ``Cᵀ z = u``, with the Cholesky
    factor C in S[:n] and its reciprocal diagonal in S[n] (:func:`_gram_cholesky`)."""
    for d in range(n):
        s = z[d]
        for f in range(d):
            s -= S[d, f] * z[f]
        z[d] = s * S[n, d]
    for d in range(n - 1, -1, -1):
        s = z[d]
        for f in range(d + 1, n):
            s -= S[f, d] * z[f]
        z[d] = s * S[n, d]


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _project_null(U, mz, n, S, zb, t0, t):
    """``t = t0 − Wᵀ (W Wᵀ)⁻¹ W t0`` (entries 0 … mz − 1) with the Cholesky factor in S."""
    for d in range(n):
        s = 0.0
        for j in range(mz):
            s += U[j, d] * t0[j]
        zb[d] = s
    _gram_solve(S, n, zb)
    for j in range(mz):
        s = 0.0
        for d in range(n):
            s += U[j, d] * zb[d]
        t[j] = t0[j] - s


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _check_null(U, mz, n, t, sigma, prm):
    """True if ``t`` proves closure: ``t_min > 0`` and ``√m (|W t| + floor) < σ t_min``."""
    tmin = np.inf
    tsum = 0.0
    for j in range(mz):
        if t[j] < tmin:
            tmin = t[j]
        tsum += abs(t[j])
    if not tmin > 0.0:
        return False
    en = 0.0
    for d in range(n):
        s = 0.0
        for j in range(mz):
            s += U[j, d] * t[j]
        en += s * s
    floor = prm[P_ROUNDING] * n * prm[P_UNIT] * tsum
    return math.sqrt(mz) * (math.sqrt(en) + floor) < sigma * tmin


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def certify(U, mz, n, S, zb, Nb, t0, t, prm, tw, use_tw, yv, want_open):
    """Try to prove closure with a strictly positive null vector of W; for a null space of
    dimension k ≤ 2 (m = n + 1, n + 2), or else to prove non-closure from the same null basis.
    Returns 1 (closure proven), 0 (non-closure proven; only with ``want_open``) or −1 (neither).

    **Claim.** Let ``t`` have ``t_min = min t_i > 0``, ``e = W t`` and ``σ ≤ σ_min(W)``. If
    ``√m |e| < σ t_min`` then W positively spans R^n.

    *Proof.* Otherwise a unit y has ``y·w_i ≤ 0`` for all i. Then
    ``t_i |y·w_i| ≤ Σ_j t_j |y·w_j| = −y·e ≤ |e|``, so ``|Wᵀ y| ≤ √m |e| / t_min < σ``,
    contradicting ``|Wᵀ y| ≥ σ_min(W)``. ∎ (|e| is taken with the rounding floor of its terms,
    σ = 1/|C⁻¹|_F from the Cholesky factor of ``W Wᵀ``; both bounds are on the safe side.)

    **The candidate t.** The null space of W has dimension k = m − n (rank n); it is spanned by
    the projections ``P e_j`` (``P = I − Wᵀ(WWᵀ)⁻¹W``). For k = 1 the candidate is ``±P e_j``; for
    k = 2 the rows of the null basis N (m × 2) are points of the plane, ``N α > 0`` asks for a
    direction inside every half-plane ``{α : N_i·α > 0}``, an arc of directions (kept as its two
    end rays, by sign tests, no trigonometry), and α is the bisector of the arc (the most interior
    direction); for k ≥ 3 the
    candidate is the projection ``P 1`` of the all-ones tension. With ``use_tw`` the previous
    pose's certificate ``tw``, projected, is tried first. A candidate that does not prove closure
    proves nothing: the caller falls back to the simplex test.

    **Non-closure from the null basis (k ≤ 2).** If no α has ``N α > 0`` (the half-planes have an
    empty intersection; k = 1: the null vector has entries of both signs), look for ``s > 0``
    with ``Nᵀ s = 0`` (:func:`_open_weights`). Such an s lies in the row space of W, so
    ``y = −(W Wᵀ)⁻¹ W s`` has ``Wᵀ y = −s < 0``: every generator strictly on the negative side of
    y, the certificate of :func:`certify_open`, which then checks it against the rounding floor
    (that check is the proof; s and y are only candidates).
    """
    k = mz - n
    if k < 1:
        return -1
    sigma = _gram_cholesky(U, mz, n, S, zb)
    if not sigma > 0.0:
        return -1
    m = U.shape[0]
    if use_tw:  # the previous pose's certificate, projected on this pose's null space
        _project_null(U, mz, n, S, zb, tw, t)
        if _check_null(U, mz, n, t, sigma, prm):
            return 1
    for j in range(m):
        t0[j] = 0.0
        t[j] = 0.0
    if k >= 3:
        for jj in range(mz):
            t0[jj] = 1.0
        _project_null(U, mz, n, S, zb, t0, t)
        return 1 if _check_null(U, mz, n, t, sigma, prm) else -1
    # A null basis of k orthonormal vectors (columns of Nb) from P e_j, j = 0, 1, ...
    got = 0
    for jj in range(mz):
        if got == k:
            break
        j0 = jj
        t0[j0] = 1.0
        _project_null(U, mz, n, S, zb, t0, t)
        t0[j0] = 0.0
        before = 0.0
        for ii in range(mz):
            before += t[ii] * t[ii]
        for g in range(got):
            s = 0.0
            for ii in range(mz):
                s += Nb[ii, g] * t[ii]
            for ii in range(mz):
                t[ii] -= s * Nb[ii, g]
        after = 0.0
        for ii in range(mz):
            after += t[ii] * t[ii]
        if not after > 0.25 * before or not after > 0.0:
            continue
        nrm = math.sqrt(after)
        for ii in range(mz):
            Nb[ii, got] = t[ii] / nrm
        got += 1
    if got < k:
        return -1
    if k == 1:
        pos = 0
        neg = 0
        for ii in range(mz):
            v = Nb[ii, 0]
            if v > 0.0:
                pos += 1
            elif v < 0.0:
                neg += 1
        if pos > 0 and neg > 0:  # entries of both signs: no positive null vector
            return open_from_null(U, mz, n, S, Nb, k, t0, yv, prm) if want_open else -1
        sgn = 1.0 if pos > 0 else -1.0
        for ii in range(mz):
            t[ii] = sgn * Nb[ii, 0]
        return 1 if _check_null(U, mz, n, t, sigma, prm) else -1
    # k == 2: a direction inside every half-plane {α : N_i·α > 0} (:func:`lanes.arc`)
    inside, ca, sa = arc(Nb, mz)
    if not inside:  # no direction inside every half-plane
        return open_from_null(U, mz, n, S, Nb, k, t0, yv, prm) if want_open else -1
    for j in range(mz):
        t[j] = Nb[j, 0] * ca + Nb[j, 1] * sa
    return 1 if _check_null(U, mz, n, t, sigma, prm) else -1


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _open_weights(mz, Nb, k, s):
    """``s ≥ 1`` on the generators with ``Σ s_i N_i = 0`` (N_i the rows of the null basis Nb,
    k = 1 or 2 columns), if found: True. Start from ``s = 1`` with residual ``v = Σ N_i``; cancel
    it with ``−v = α N_a + β N_b``, ``α, β ≥ 0`` (k = 1: one entry of the opposite sign), so the
    weights stay ≥ 1. Found whenever the rows positively span R^k; a candidate only."""
    v0 = 0.0
    v1 = 0.0
    for j in range(mz):
        s[j] = 1.0
        v0 += Nb[j, 0]
        if k == 2:
            v1 += Nb[j, 1]
    if k == 1:
        best = -1
        for j in range(mz):  # the entry of the opposite sign with the largest magnitude
            if Nb[j, 0] * v0 < 0.0 and (best < 0 or abs(Nb[j, 0]) > abs(Nb[best, 0])):
                best = j
        if v0 == 0.0:
            return True
        if best < 0:
            return False
        s[best] += abs(v0) / abs(Nb[best, 0])
        return True
    if v0 == 0.0 and v1 == 0.0:
        return True
    for ia in range(mz):
        a = ia
        for ib in range(ia + 1, mz):
            b = ib
            det = Nb[a, 0] * Nb[b, 1] - Nb[a, 1] * Nb[b, 0]
            if det == 0.0:
                continue
            # −v = α N_a + β N_b by Cramer's rule
            al = (-v0 * Nb[b, 1] + v1 * Nb[b, 0]) / det
            be = (-Nb[a, 0] * v1 + Nb[a, 1] * v0) / det
            if al >= 0.0 and be >= 0.0:
                s[a] += al
                s[b] += be
                return True
    return False


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def open_from_null(U, mz, n, S, Nb, k, s, yv, prm):
    """0 if ``y = −(W Wᵀ)⁻¹ W s`` (s from :func:`_open_weights`) proves non-closure
    (:func:`certify_open`'s check, no steps), else −1. S holds the Cholesky factor of W Wᵀ."""
    if not _open_weights(mz, Nb, k, s):
        return -1
    for d in range(n):
        acc = 0.0
        for j in range(mz):
            acc += U[j, d] * s[j]
        yv[d] = acc
    _gram_solve(S, n, yv)
    for d in range(n):
        yv[d] = -yv[d]
    return 0 if certify_open(U, mz, n, yv, prm, np.int64(0)) else -1


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def certify_open(U, mz, n, y, prm, steps):
    """Try to prove non-closure: a y with ``w_j·y < −floor(|y|)`` for every generator. True if
    proven (then ``co W ⊂ {x : y·x ≤ 0}`` ≠ R^n, and by the inradius argument of
    :mod:`cablespan.cone.closure` some target is at least ρ from the cone: the reference says open).

    The candidate starts at ``y = −Σ w_j`` (or the caller's y) and each step moves y away from the
    generator that violates most; any y is allowed, the test alone is the proof.
    """
    for _ in range(steps + 1):
        yn = norm(y, n)
        worst = -np.inf
        wj = -1
        for j in range(mz):
            v = dot(U, j, y, n)
            if v > worst:
                worst = v
                wj = j
        if worst < -(prm[P_ROUNDING] * n * prm[P_UNIT] * yn):
            return True
        if wj < 0 or not yn > 0.0:
            return False
        step = worst + 0.1 * yn
        for d in range(n):
            y[d] -= step * U[wj, d]
    return False
