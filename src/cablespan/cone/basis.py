"""A well-conditioned basis among unit vectors, for the one-query closure tests.

Shared by the compiled cable kernel (:func:`cablespan.kernel._one_query`) and the compiled grasp
test (:func:`cablespan.grasp_kernel._one_query`): pivoted modified Gram–Schmidt picks n of the
given unit vectors, largest residual first, and returns the proven margin of the basis.
"""

from __future__ import annotations

import math

from ..jit import njit


@njit(cache=True, fastmath=False, error_model="numpy")
def pivoted_basis(A, rows, count, n, gram, E, Q, R, piv, qv):
    """n linearly independent rows of ``A`` (unit vectors) and the margin ``σ = 1/|R⁻¹|_F``.

    Pivoted modified Gram–Schmidt over the rows ``A[rows[:count]]`` (largest squared residual
    first, the first on ties; ``E`` holds the working copies, indexed like ``A``). Rank < n is
    declared, and 0.0 returned, when the largest squared residual is at most ``gram``
    (:data:`cablespan.tolerances.GRAM_PIVOT`, the iteration's own test for "in the span").

    Otherwise ``piv[:n]`` receives the chosen row indices of ``A``, ``R`` the upper-triangular
    factor of the basis ``B = [A[piv[0]] … A[piv[n−1]]] = QR`` (``Q`` receives the rows of Qᵀ),
    ``qv`` the query point ``q = −Σ A[piv[k]]``, and the return value is
    ``σ = 1/|R⁻¹|_F ≤ 1/|R⁻¹|_2 = σ_min(B)``, computed column by column of R⁻¹ by back
    substitution. σ is exact up to a relative error of about ``cond(B)·u``.
    """
    for jj in range(count):
        j = rows[jj]
        for d in range(n):
            E[j, d] = A[j, d]
    for k in range(n):
        best = -1.0
        bj = -1
        for jj in range(count):
            j = rows[jj]
            used = False
            for i in range(k):
                if piv[i] == j:
                    used = True
                    break
            if used:
                continue
            s = 0.0
            for d in range(n):
                s += E[j, d] * E[j, d]
            if s > best:
                best = s
                bj = j
        if bj < 0 or not best > gram:
            return 0.0
        piv[k] = bj
        nb = math.sqrt(best)
        for d in range(n):
            Q[k, d] = E[bj, d] / nb
        for jj in range(count):
            j = rows[jj]
            s = 0.0
            for d in range(n):
                s += Q[k, d] * E[j, d]
            for d in range(n):
                E[j, d] -= s * Q[k, d]
    for k in range(n):
        for i in range(n):
            s = 0.0
            if i <= k:
                for d in range(n):
                    s += Q[i, d] * A[piv[k], d]
            R[i, k] = s
    fro = 0.0
    for col in range(n):
        for i in range(n - 1, -1, -1):
            s = 1.0 if i == col else 0.0
            for ll in range(i + 1, n):
                s -= R[i, ll] * qv[ll]
            qv[i] = s / R[i, i]
            fro += qv[i] * qv[i]
    for d in range(n):
        s = 0.0
        for k in range(n):
            s += A[piv[k], d]
        qv[d] = -s
    return 1.0 / math.sqrt(fro)
