"""The closure margin of the certificate: the origin's signed distance to the unit wrenches' hull.

A pose is wrench-closure iff the unit wrenches w_i positively span R^n iff the origin is in the
*interior* of ``H = conv{w_i}`` (for every unit y, ``max_i y·w_i > 0``). The margin here is

* inside: ``r = min`` over the facets of H of the origin's distance to the facet's hyperplane,
  the radius of the largest ball about 0 in H;
* outside (or on the boundary): ``−σ`` with ``σ = max`` over the facets whose hyperplane
  separates 0 from H of that distance (a lower bound of ``dist(0, H)``: H lies beyond the
  hyperplane); 0 when no facet separates by more than the rounding tolerance.

Facets are found by enumeration: every n-subset S of the wrenches spans a hyperplane; its unit
normal ĉ is the complement of the orthonormalised differences ``w_j − w_{S0}`` (modified
Gram–Schmidt with one re-orthogonalisation, then ``c = e_d − Q Qᵀ e_d`` for the coordinate d
whose row of Q is shortest, as :mod:`cablespan.feasible.zonotope` builds its facet normals), and
its offset ``h = ĉ·w_{S0} ≥ 0`` (ĉ oriented away from 0). It is a facet with 0 on its inner side
when every ``ĉ·w_i ≤ h + η``, one separating 0 when every ``ĉ·w_i ≥ h − η`` (η =
:data:`HULL_TOL` times the largest |w_i|: a hyperplane accepted with points up to η beyond it
only lowers r and σ, the safe direction). Every facet of a full-dimensional H contains an
affinely independent n-subset, so none is missed except through near-dependent subsets (a sine
below 1e-8 in the Gram–Schmidt: the zonotope's ``FACET_PIVOT``), a rounding-level effect absorbed
by the certificate's slack. If 0 lies outside H some facet separates it; so "no separating
facet" and ``r > 0`` prove the interior. Cost: ``C(m, n)`` subsets of O(n³ + m n) each per pose,
compiled, parallel over poses (:func:`cablespan.cone.threads.run_chunks`).

Over a box each w_i moves by at most δ_i (:mod:`.bounds`), so H moves by at most ``max_i δ_i``
in Hausdorff distance, and both r and σ are support-function gaps, 1-Lipschitz in it. The
certificate passes the rows scaled by ``1/δ_i`` (the hull of the scaled rows then moves by at most
1; closure does not change under a positive scaling of each wrench).
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np

from ..cone.threads import run_chunks
from ..jit import njit

__all__ = ["HULL_TOL", "hull_margin"]

#: η relative to the largest unit-wrench norm (module docstring).
HULL_TOL: float = 1e-9
#: Squared sine below which a difference counts as in the span of the previous ones.
_PIVOT: float = 1e-16


def hull_margin(rows: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Signed margin of the origin in ``conv`` of each pose's unit wrenches (module docstring).

    Parameters
    ----------
    rows : ndarray, shape (N, m, n)
        The unit wrenches of each pose as rows (centred normalised wrench space), n ≥ 2.

    Returns
    -------
    ndarray, shape (N,)
        ``r > 0`` inside, ``−σ ≤ 0`` otherwise; −inf when no n-subset is independent or a row is
        not finite (no proof).
    """
    W = np.ascontiguousarray(rows, dtype=np.float64)
    N, m, n = W.shape
    out = np.full(N, -np.inf)
    if m < n or N == 0:
        return out
    combos = np.array(list(combinations(range(m), n)), dtype=np.int64)
    run_chunks(_hull_chunk, N, chunk, (W, combos, out, HULL_TOL, _PIVOT))
    return out


@njit(cache=True, nogil=True, fastmath=False, error_model="numpy")
def _hull_chunk(lo, hi, chunk, W, combos, out, eta_rel, pivot):
    m = W.shape[1]
    n = W.shape[2]
    nl = n - 1
    Q = np.empty((nl, n))
    c = np.empty(n)
    for k in range(lo, hi):
        scale = 0.0
        bad = False
        for i in range(m):
            s = 0.0
            for d in range(n):
                x = W[k, i, d]
                if not (x > -np.inf and x < np.inf):
                    bad = True
                s += x * x
            scale = max(scale, math.sqrt(s))
        if bad:
            out[k] = -np.inf
            continue
        eta = eta_rel * scale
        r_in = np.inf
        sep = -np.inf
        found = False
        for ci in range(combos.shape[0]):
            j0 = combos[ci, 0]
            ok = True
            for q in range(nl):
                j = combos[ci, q + 1]
                n0 = 0.0
                for d in range(n):
                    Q[q, d] = W[k, j, d] - W[k, j0, d]
                    n0 += Q[q, d] * Q[q, d]
                for _ in range(2):  # modified Gram–Schmidt, one re-orthogonalisation
                    for p in range(q):
                        t = 0.0
                        for d in range(n):
                            t += Q[p, d] * Q[q, d]
                        for d in range(n):
                            Q[q, d] -= t * Q[p, d]
                lam = 0.0
                for d in range(n):
                    lam += Q[q, d] * Q[q, d]
                if not lam > pivot * n0 or not n0 > 0.0:
                    ok = False
                    break
                r = 1.0 / math.sqrt(lam)
                for d in range(n):
                    Q[q, d] *= r
            if not ok:
                continue
            dm = 0
            rmin = np.inf
            for d in range(n):
                t = 0.0
                for q in range(nl):
                    t += Q[q, d] * Q[q, d]
                if t < rmin:
                    rmin = t
                    dm = d
            for d in range(n):
                c[d] = 0.0
            c[dm] = 1.0
            for _ in range(2):
                for q in range(nl):
                    t = 0.0
                    for d in range(n):
                        t += Q[q, d] * c[d]
                    for d in range(n):
                        c[d] -= t * Q[q, d]
            t = 0.0
            for d in range(n):
                t += c[d] * c[d]
            t = 1.0 / math.sqrt(t)
            h = 0.0
            for d in range(n):
                c[d] *= t
                h += c[d] * W[k, j0, d]
            if h < 0.0:
                h = -h
                for d in range(n):
                    c[d] = -c[d]
            gmax = -np.inf
            gmin = np.inf
            for i in range(m):
                g = 0.0
                for d in range(n):
                    g += c[d] * W[k, i, d]
                gmax = max(gmax, g)
                gmin = min(gmin, g)
            inner = gmax <= h + eta
            outer = gmin >= h - eta
            if inner or outer:
                found = True
            if inner and not outer:
                r_in = min(r_in, h)
            if outer:
                sep = max(sep, h - eta)
        if not found:
            out[k] = -np.inf
        elif sep > -np.inf:
            out[k] = -max(sep, 0.0)
        elif r_in < np.inf:
            out[k] = r_in - eta
        else:
            out[k] = -np.inf
