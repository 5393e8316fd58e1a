"""The steps of the seed's distance iteration (§III) on the active cone of the grasp kernel.

The rows of ``C`` are the unit generators of the active cone, ``M`` their Gram matrix's inverse
or factor and ``c`` the coefficients: a generator is added by (8)–(12) with ``λ = |a − A_k w|²``
(:func:`add_generator`), dropped by (17); the subproblem over ``A_{k+1}`` is Lawson–Hanson
(:func:`subproblem`); one refinement step (:func:`refine`); a QR refresh (:func:`refresh`) when
the orthogonality defect exceeds ``τ|r| + floor`` (:func:`orthogonality_defect`,
:func:`rounding_floor`).
Equation numbers are the seed paper's. :mod:`cablespan.grasp.distance` drives them.

(Compiled with :data:`cablespan.grasp.support.JIT`, whose ``sources`` key numba's cache on
every grasp kernel file: :mod:`~cablespan.grasp.support` says why.)
"""

from __future__ import annotations

import math

import numpy as np

from ..cone.basis import symmetric_pinv
from ..jit import njit
from .support import JIT

__all__ = [
    "add_generator",
    "evaluate",
    "orthogonality_defect",
    "refine",
    "refresh",
    "rounding_floor",
    "subproblem",
    "vec_norm",
]


@njit(**JIT, inline="always")
def vec_norm(y, n):
    s = 0.0
    for d in range(n):
        s += y[d] * y[d]
    return math.sqrt(s)


@njit(**JIT, inline="always")
def _residual(C, k, n, b, c, r):
    """``r = b − Σ c_j C_j``."""
    for d in range(n):
        r[d] = b[d]
    for j in range(k):
        for d in range(n):
            r[d] -= c[j] * C[j, d]


@njit(**JIT, inline="always")
def rounding_floor(k, n, bnorm, c, prm):
    """Rounding floor ``γ n u (|b| + Σ|c_j|)``."""
    s = bnorm
    for j in range(k):
        s += abs(c[j])
    return prm[1] * n * s


@njit(**JIT, inline="always")
def orthogonality_defect(C, k, n, r):
    """``max_j |C_j·r|`` (zero in exact arithmetic)."""
    m = 0.0
    for j in range(k):
        s = 0.0
        for d in range(n):
            s += C[j, d] * r[d]
        if abs(s) > m:
            m = abs(s)
    return m


@njit(**JIT, inline="always")
def evaluate(C, k, n, b, c, tmp):
    """``|b − Σ max(c_j, 0) C_j|``."""
    for d in range(n):
        tmp[d] = b[d]
    for j in range(k):
        cj = max(c[j], 0.0)
        for d in range(n):
            tmp[d] -= cj * C[j, d]
    return vec_norm(tmp, n)


@njit(**JIT, inline="always")
def add_generator(C, k, n, a, b, r, M, Atb, c, keys, key, v, w, ap, prm):
    """Append unit generator ``a`` by (8)–(12); False if ``λ = |a − A_k w|² ≤ GRAM_PIVOT``."""
    if k >= C.shape[0]:
        return False
    for i in range(k):
        s = 0.0
        for d in range(n):
            s += C[i, d] * a[d]
        v[i] = s
    for i in range(k):
        s = 0.0
        for j in range(k):
            s += M[i, j] * v[j]
        w[i] = s
    lam = 0.0
    for d in range(n):
        x = a[d]
        for j in range(k):
            x -= C[j, d] * w[j]
        ap[d] = x
        lam += x * x
    if not lam > prm[2]:
        return False
    ar = 0.0
    ab = 0.0
    for d in range(n):
        ar += a[d] * r[d]
        ab += a[d] * b[d]
    for i in range(k):
        for j in range(k):
            M[i, j] += w[i] * w[j] / lam
        M[i, k] = -w[i] / lam
        M[k, i] = -w[i] / lam
    M[k, k] = 1.0 / lam
    t = ar / lam
    for i in range(k):
        c[i] -= w[i] * t
    c[k] = t
    for d in range(n):
        r[d] -= t * ap[d]
        C[k, d] = a[d]
    Atb[k] = ab
    keys[k] = key
    return True


@njit(**JIT)
def _drop(C, k, n, i, M, Atb, c, keys, x, nx, b, r, QA, qb):
    """Remove generator ``i`` of ``k``: the reduced Gram inverse by (17), ``C11 − C12 C21/C22``.

    ``x`` (length ``nx``, the Lawson–Hanson iterate) loses its entry ``i`` too when ``nx > 0``.
    """
    C22 = M[i, i]
    if C22 > 0.0 and math.isfinite(C22):
        for p in range(k):
            if p == i:
                continue
            for q in range(k):
                if q == i:
                    continue
                M[p, q] -= M[p, i] * M[i, q] / C22
        _compact_matrix(M, k, i)
    else:  # rounding destroyed positive definiteness: rebuild M = (A_iᵀA_i)⁻¹
        # The reference takes pinv(A_iᵀA_i); for independent columns that is R⁻¹R⁻ᵀ from A_i = QR
        # (Householder, no allocation beyond R⁻¹), used here; pinv (Jacobi) only if R is singular.
        _compact_rows(C, k, i, n)
        _compact_vec(Atb, k, i)
        _compact_vec(c, k, i)
        _compact_ivec(keys, k, i)
        if nx > 0:
            _compact_vec(x, nx, i)
        refresh(C, k - 1, n, b, r, M, c, QA, qb)  # c, r are re-projected by the caller
        ok = True
        for p in range(k - 1):
            if not (math.isfinite(M[p, p]) and M[p, p] > 0.0):
                ok = False
        if ok:
            return
        G = np.empty((k - 1, k - 1))
        V = np.empty((k - 1, k - 1))
        for p in range(k - 1):
            for q in range(k - 1):
                s = 0.0
                for d in range(n):
                    s += C[p, d] * C[q, d]
                G[p, q] = s
        symmetric_pinv(G, k - 1, V, M)
        return
    _compact_rows(C, k, i, n)
    _compact_vec(Atb, k, i)
    _compact_vec(c, k, i)
    _compact_ivec(keys, k, i)
    if nx > 0:
        _compact_vec(x, nx, i)


@njit(**JIT, inline="always")
def _compact_matrix(M, k, i):
    for p in range(k):
        pp = p if p < i else p + 1
        if p >= k - 1:
            break
        for q in range(k - 1):
            qq = q if q < i else q + 1
            M[p, q] = M[pp, qq]


@njit(**JIT, inline="always")
def _compact_rows(C, k, i, n):
    for p in range(i, k - 1):
        for d in range(n):
            C[p, d] = C[p + 1, d]


@njit(**JIT, inline="always")
def _compact_vec(y, k, i):
    for p in range(i, k - 1):
        y[p] = y[p + 1]


@njit(**JIT, inline="always")
def _compact_ivec(y, k, i):
    for p in range(i, k - 1):
        y[p] = y[p + 1]


@njit(**JIT, inline="always")
def _project(C, k, n, b, r, M, Atb, c):
    """(5)–(7): ``c = M A_kᵀb``, ``r = b − A_k c``."""
    for i in range(k):
        s = 0.0
        for j in range(k):
            s += M[i, j] * Atb[j]
        c[i] = s
    _residual(C, k, n, b, c, r)


@njit(**JIT, inline="always")
def refine(C, k, n, b, r, M, c, v):
    """One step of iterative refinement: ``c += M A_kᵀ(b − A_k c)``; then ``r = b − A_k c``."""
    if k == 0:
        return
    _residual(C, k, n, b, c, r)
    for i in range(k):
        s = 0.0
        for d in range(n):
            s += C[i, d] * r[d]
        v[i] = s
    for i in range(k):
        s = 0.0
        for j in range(k):
            s += M[i, j] * v[j]
        c[i] += s
    _residual(C, k, n, b, c, r)


@njit(**JIT)
def refresh(C, k, n, b, r, M, c, A, qb):
    """Rebuild ``M`` and ``c`` from ``A_k = QR``: ``c = R⁻¹Qᵀb``, ``M = R⁻¹R⁻ᵀ``.

    Householder QR written out (k ≤ n + 1 columns of length n; ``A`` (n, ≥ k) and ``qb`` (≥ n)
    are scratch): ``A`` is overwritten by R in its upper triangle, ``qb`` by ``Qᵀb``; then
    ``R⁻¹`` by back substitution into ``M``'s lower part and ``M = R⁻¹R⁻ᵀ``.
    """
    for j in range(k):
        for d in range(n):
            A[d, j] = C[j, d]
    for d in range(n):
        qb[d] = b[d]
    if k > n:  # n + 1 columns cannot be independent: keep the recursive state
        return
    for j in range(k):
        # reflector annihilating A[j+1:, j]
        sigma = 0.0
        for d in range(j, n):
            sigma += A[d, j] * A[d, j]
        alpha = math.sqrt(sigma)
        if alpha == 0.0:
            continue
        if A[j, j] > 0.0:
            alpha = -alpha
        # v = A[j:, j] - alpha e_j, stored in A[j:, j]; vᵀv = 2 alpha (alpha - A[j, j])
        A[j, j] -= alpha
        vv = 0.0
        for d in range(j, n):
            vv += A[d, j] * A[d, j]
        if vv > 0.0:
            for q in range(j + 1, k):
                s = 0.0
                for d in range(j, n):
                    s += A[d, j] * A[d, q]
                f = 2.0 * s / vv
                for d in range(j, n):
                    A[d, q] -= f * A[d, j]
            s = 0.0
            for d in range(j, n):
                s += A[d, j] * qb[d]
            f = 2.0 * s / vv
            for d in range(j, n):
                qb[d] -= f * A[d, j]
        A[j, j] = alpha
    # R⁻¹ (upper triangular) by back substitution.
    Rinv = np.zeros((k, k))
    for j in range(k):
        Rinv[j, j] = 1.0 / A[j, j]
        for i in range(j - 1, -1, -1):
            s = 0.0
            for p in range(i + 1, j + 1):
                s += A[i, p] * Rinv[p, j]
            Rinv[i, j] = -s / A[i, i]
    for i in range(k):
        for j in range(k):
            s = 0.0
            for p in range(max(i, j), k):
                s += Rinv[i, p] * Rinv[j, p]
            M[i, j] = s
    for i in range(k):
        s = 0.0
        for p in range(i, k):
            s += Rinv[i, p] * qb[p]
        c[i] = s
    _residual(C, k, n, b, c, r)


@njit(**JIT, inline="always")
def subproblem(C, k, n, b, bnorm, r, M, Atb, c, keys, x, P, npool, v, w, ap, prm, QA, qb):
    """Lawson–Hanson over the pool ``P[:npool]`` (A_{k+1}) from the feasible ``x``; returns k.

    Mirrors :meth:`cablespan.cone._ActiveCone.solve_subproblem`: drop the first coefficient to
    reach zero on the segment from ``x`` to ``c`` (17) and re-project (5)–(7) while some
    ``c_j < 0``; then add back the pool generator with the largest ``r·a`` above
    ``max(floor, defect) + τ|r|``.
    """
    for _ in range(4 * (n + 1) * (n + 1)):
        anyneg = False
        kmin = -1
        amin = np.inf
        for j in range(k):
            if c[j] < 0.0:
                anyneg = True
                alpha = x[j] / (x[j] - c[j])
                if alpha < amin:
                    amin, kmin = alpha, j
        if anyneg:
            alpha = min(max(amin, 0.0), 1.0)
            for j in range(k):
                x[j] = max(x[j] + alpha * (c[j] - x[j]), 0.0)
            _drop(C, k, n, kmin, M, Atb, c, keys, x, k, b, r, QA, qb)
            k -= 1
            _project(C, k, n, b, r, M, Atb, c)
            continue
        for j in range(k):
            x[j] = c[j]
        noise = max(rounding_floor(k, n, bnorm, c, prm), orthogonality_defect(C, k, n, r))
        best = -1
        best_val = noise + prm[0] * vec_norm(r, n)
        for key in range(npool):
            active = False
            for j in range(k):
                if keys[j] == key:
                    active = True
                    break
            if active:
                continue
            val = 0.0
            for d in range(n):
                val += P[key, d] * r[d]
            if val > best_val:
                best, best_val = key, val
        if best < 0:
            return k
        if not add_generator(C, k, n, P[best], b, r, M, Atb, c, keys, best, v, w, ap, prm):
            return k
        k += 1
        x[k - 1] = 0.0
    return k
