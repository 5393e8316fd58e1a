"""Small dense linear algebra shared by the compiled cable and grasp kernels.

* :func:`pivoted_basis` — a well-conditioned basis among unit vectors, for the one-query closure
  tests (:func:`cablespan.cone.pose.one_query`, :func:`cablespan.grasp.kernel._one_query`):
  pivoted modified Gram–Schmidt picks n of the given unit vectors, largest residual first, and
  returns the proven margin of the basis;
* :func:`symmetric_pinv` — the pseudo-inverse of a small symmetric matrix by cyclic Jacobi, for
  the kernels' rare rebuild of a Gram inverse that rounding has spoilt. It replaces
  ``np.linalg.pinv`` there, whose LAPACK wrappers cost 4 s of every first run's compile (they
  are compiled into each caller up to the sweep's entry point: ``scripts/compile_time.py``);
* :func:`cholesky` and :func:`cholesky_solve` — the Cholesky factor of a small symmetric
  positive definite matrix in place and the solve with it (forward, then back substitution,
  dividing by the diagonal), for the closure kernel's refit (:mod:`cablespan.cone.pose`) and,
  the solve, the tension distribution (:mod:`cablespan.tensions.kernel`). They are inlined
  (``inline="always"``): each caller compiles the same loops it had, and keeps this file in its
  ``njit(sources=...)``.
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
    (:data:`cablespan.cone.tolerances.GRAM_PIVOT`, the iteration's own test for "in the span").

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


@njit(cache=True, fastmath=False, error_model="numpy")
def symmetric_pinv(G, k, V, M):
    """``M[:k, :k] = pinv(G[:k, :k])`` for a symmetric ``G``, by cyclic Jacobi; ``G`` is destroyed.

    The rule is ``np.linalg.pinv``'s (rcond 1e-15): with the eigen-decomposition ``G = V Λ Vᵀ``
    (the singular values of a symmetric matrix are ``|λ_i|``), ``M = Σ v_i v_iᵀ / λ_i`` over the
    ``|λ_i| > 1e-15 · max |λ|``. Jacobi rotations give the eigenvalues of a symmetric matrix to
    high relative accuracy; an off-diagonal entry is dropped when it is below the unit roundoff
    of its diagonal pair, ``|g_pq| ≤ u · sqrt(|g_pp g_qq|)``. ``V`` is a (≥ k, ≥ k) work array.
    """
    for p in range(k):
        for q in range(k):
            V[p, q] = 1.0 if p == q else 0.0
    for _ in range(64):  # quadratic convergence: a handful of sweeps for k ≤ 7
        rotated = False
        for p in range(k - 1):
            for q in range(p + 1, k):
                gpq = G[p, q]
                if gpq == 0.0:
                    continue
                gpp = G[p, p]
                gqq = G[q, q]
                if abs(gpq) <= 1.1102230246251565e-16 * math.sqrt(abs(gpp)) * math.sqrt(abs(gqq)):
                    G[p, q] = 0.0
                    G[q, p] = 0.0
                    continue
                rotated = True
                theta = (gqq - gpp) / (2.0 * gpq)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for r in range(k):  # G J, then Jᵀ (G J); V J
                    grp = G[r, p]
                    grq = G[r, q]
                    G[r, p] = c * grp - s * grq
                    G[r, q] = s * grp + c * grq
                for r in range(k):
                    gpr = G[p, r]
                    gqr = G[q, r]
                    G[p, r] = c * gpr - s * gqr
                    G[q, r] = s * gpr + c * gqr
                G[p, q] = 0.0
                G[q, p] = 0.0
                for r in range(k):
                    vrp = V[r, p]
                    vrq = V[r, q]
                    V[r, p] = c * vrp - s * vrq
                    V[r, q] = s * vrp + c * vrq
        if not rotated:
            break
    top = 0.0
    for i in range(k):
        top = max(top, abs(G[i, i]))
    cut = 1e-15 * top
    for p in range(k):
        for q in range(k):
            s = 0.0
            for i in range(k):
                lam = G[i, i]
                if abs(lam) > cut:
                    s += V[p, i] * V[q, i] / lam
            M[p, q] = s


@njit(cache=True, fastmath=False, error_model="numpy", inline="always", _nrt=False)
def cholesky(G, k, floor):
    """``G[:k, :k] = C Cᵀ`` in place, C lower triangular (the lower triangle of G read, C written
    over it). False as soon as a pivot is not above ``floor`` (0: not positive definite at
    working precision; a NaN fails too), when C is incomplete."""
    for i in range(k):
        for j in range(i + 1):
            s = G[i, j]
            for e in range(j):
                s -= G[i, e] * G[j, e]
            if i == j:
                if not s > floor:
                    return False
                G[i, i] = math.sqrt(s)
            else:
                G[i, j] = s / G[j, j]
    return True


@njit(cache=True, fastmath=False, error_model="numpy", inline="always", _nrt=False)
def cholesky_solve(C, k, y):
    """``y ← (C Cᵀ)⁻¹ y`` in place (first k entries), C the factor of :func:`cholesky` (or any
    lower-triangular k × k block): forward ``C z = y``, then back ``Cᵀ y = z``, dividing by the
    diagonal."""
    for i in range(k):
        s = y[i]
        for e in range(i):
            s -= C[i, e] * y[e]
        y[i] = s / C[i, i]
    for i in range(k - 1, -1, -1):
        s = y[i]
        for e in range(i + 1, k):
            s -= C[e, i] * y[e]
        y[i] = s / C[i, i]
