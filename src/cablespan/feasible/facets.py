"""The capacity margin of one pose by the facets of its zonotope, compiled.

:func:`cablespan.feasible.zonotope.capacity_margin` operation for operation, with prefix reuse,
the early exit and the warm facet (the module docstring of :mod:`cablespan.feasible.kernel`
states them and why none changes a verdict or a margin).
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import njit
from .params import P_FLAT, P_PIVOT, SOURCES

__all__ = ["facet_margin", "facet_scratch"]


# --------------------------------------------------------------------------------------------------
# One pose
# --------------------------------------------------------------------------------------------------
@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def facet_margin(Wc, n, gen, ng, combos, half, tc, base, X, H, want, start, count, prm, st):
    """Capacity margin of one pose: (margin, the subset attaining it, subsets visited).

    ``count`` subsets are visited from ``start`` on (cyclically): all of them (``count = K``) for
    the margin; fewer is a probe whose minimum is an upper bound of the margin.

    ``Wc`` (m, n): the columns of W as rows. ``gen[:ng]``: the generator columns; ``half``,
    ``tc``: ``(t_max − t_min)/2`` and ``(t_min + t_max)/2``. ``base`` (n,): the pose's gravity
    wrench; ``X`` (k, n): the required wrenches. ``H`` (h, n): generators of a zonotope added to
    every required wrench (the set is ``{X_i + Σ_l s_l H_l : |s_l| ≤ 1}``; h = 0: the points
    alone). Its support is ``Σ_l |c·H_l|``, so a facet's value is ``R − |c·Y_i| − Σ_l |c·H_l|``:
    the smallest over the 2^h vertices, exactly, without visiting them (the support function of
    a Minkowski sum is the sum of the support functions). ``want``: the margin is wanted (no
    early exit).
    """
    Uh, Y, Q, qcol, c, z0 = st
    m = Wc.shape[0]
    k = X.shape[0]
    K = combos.shape[0]
    nl = n - 1
    pivot = prm[P_PIVOT]
    flat = prm[P_FLAT]
    for d in range(n):
        s = 0.0
        for j in range(m):
            s += Wc[j, d] * tc[j]
        z0[d] = s
    for g in range(ng):
        j = gen[g]
        s = 0.0
        for d in range(n):
            s += Wc[j, d] * Wc[j, d]
        nj = math.sqrt(s)
        for d in range(n):
            Uh[j, d] = Wc[j, d] / nj if nj > 0.0 else 0.0
    for i in range(k):
        for d in range(n):
            Y[i, d] = -(base[d] + X[i, d]) - z0[d]
    best = np.inf
    bk = start
    depth = 0
    seen = 0
    for kk in range(min(count, K)):
        ci = start + kk
        if ci >= K:
            ci -= K
        # Gram–Schmidt levels from the first one that differs from the kept prefix
        lev = 0
        while lev < depth and qcol[lev] == combos[ci, lev]:
            lev += 1
        depth = lev
        ok = True
        while depth < nl:
            j = combos[ci, depth]
            for d in range(n):
                Q[depth, d] = Uh[j, d]
            for q in range(depth):
                s = 0.0
                for d in range(n):
                    s += Q[q, d] * Q[depth, d]
                for d in range(n):
                    Q[depth, d] -= s * Q[q, d]
            lam = 0.0
            for d in range(n):
                lam += Q[depth, d] * Q[depth, d]
            if not lam > pivot:
                ok = False
                break
            r = 1.0 / math.sqrt(lam)
            for d in range(n):
                Q[depth, d] *= r
            qcol[depth] = j
            depth += 1
        seen += 1
        if not ok:
            continue
        # c = e_d − Q Qᵀ e_d for the shortest row d of Q, re-orthogonalised, normalised
        dm = 0
        rmin = np.inf
        for d in range(n):
            s = 0.0
            for q in range(nl):
                s += Q[q, d] * Q[q, d]
            if s < rmin:
                rmin = s
                dm = d
        for d in range(n):
            c[d] = 0.0
        c[dm] = 1.0
        for q in range(nl):
            s = Q[q, dm]
            for d in range(n):
                c[d] -= s * Q[q, d]
        for q in range(nl):
            s = 0.0
            for d in range(n):
                s += Q[q, d] * c[d]
            for d in range(n):
                c[d] -= s * Q[q, d]
        s = 0.0
        for d in range(n):
            s += c[d] * c[d]
        r = 1.0 / math.sqrt(s)
        for d in range(n):
            c[d] *= r
        # half-width R(c) and the flatness test
        R = 0.0
        sine = 0.0
        for g in range(ng):
            j = gen[g]
            s = 0.0
            u = 0.0
            for d in range(n):
                s += c[d] * Wc[j, d]
                u += c[d] * Uh[j, d]
            R += abs(s) * half[j]
            if abs(u) > sine:
                sine = abs(u)
        if not sine > flat:
            return -np.inf, ci, seen
        sh = 0.0
        for q in range(H.shape[0]):
            s = 0.0
            for d in range(n):
                s += c[d] * H[q, d]
            sh += abs(s)
        for i in range(k):
            s = 0.0
            for d in range(n):
                s += c[d] * Y[i, d]
            v = R - abs(s) - sh
            if v < best:
                best = v
                bk = ci
        if not want and best < 0.0:
            return best, bk, seen
    return best, bk, seen


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def facet_scratch(m, n, k):
    return (
        np.zeros((m, n)),  # Uh: unit columns
        np.zeros((k, n)),  # Y: x_i − z₀
        np.zeros((n, n)),  # Q: Gram–Schmidt levels
        np.full(n, -1, dtype=np.int64),  # qcol: the column at each level
        np.zeros(n),  # c
        np.zeros(n),  # z0
    )
