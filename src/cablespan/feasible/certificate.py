"""The tension certificate of the feasibility kernel, compiled: tensions in the box that
balance every required wrench, sought by alternating projections; found, they prove feasibility
at working precision, not found, they prove nothing (the facets decide,
:mod:`cablespan.feasible.facets`).
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import njit
from .params import P_ROUNDING, P_UNIT, SOURCES

__all__ = ["certificate_scratch", "certify"]

#: Alternating projections (affine set, box) tried by the certificate before the facet scan, and
#: the inset of the box it projects on (a fraction of each range): work limits, not tolerances —
#: the certificate is checked against the true box and the rounding floor whatever they are.
_CERT_STEPS = 8
_CERT_INSET = 1e-3
#: Relative pivot below which the certificate gives up on the Cholesky factor of W Wᵀ (a work
#: limit too: giving up only sends the pose to the facet scan).
_CERT_CHOL = 1e-12


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def certify(Wc, n, lo, hi, tc, base, X, Tw, have, ct, prm):
    """Prove feasibility without the facets: tensions in the box that balance every wrench.

    For each required wrench, from the previous pose's tensions ``Tw[i]`` (``have``) or the box
    centre, alternating projections (von Neumann): the minimum-norm correction
    ``t ← t + Wᵀ(W Wᵀ)⁻¹(x_i − W t)`` onto the affine set ``W t = x_i``, then, if t left the box,
    a clip into it, at most ``_CERT_STEPS`` times; the pose is proven
    feasible when every corrected t is inside ``[t_min, t_max]`` and ``|W t − x_i|`` is within
    the rounding floor ``γ n u (|x_i| + Σ_j |w_j| t_j)`` (the certificate of
    :func:`cablespan.feasible.feasible_tensions`, to the same floor). False proves nothing: the
    caller then scans the facets. The tensions found are kept in ``Tw`` for the next pose.
    """
    G, y, r, t = ct
    m = Wc.shape[0]
    k = X.shape[0]
    for a in range(n):
        for b in range(a + 1):
            s = 0.0
            for j in range(m):
                s += Wc[j, a] * Wc[j, b]
            G[a, b] = s
    gmax = 0.0
    for a in range(n):
        if G[a, a] > gmax:
            gmax = G[a, a]
    for a in range(n):  # Cholesky, lower triangle in place
        for b in range(a + 1):
            s = G[a, b]
            for q in range(b):
                s -= G[a, q] * G[b, q]
            if a == b:
                if not s > _CERT_CHOL * gmax:  # ill-conditioned W Wᵀ: leave it to the facets
                    return False
                G[a, a] = math.sqrt(s)
            else:
                G[a, b] = s / G[b, b]
    unit = prm[P_ROUNDING] * n * prm[P_UNIT]
    for i in range(k):
        for j in range(m):
            t[j] = Tw[i, j] if have else tc[j]
        inside = False
        for _ in range(_CERT_STEPS):
            for d in range(n):
                s = 0.0
                for j in range(m):
                    s += Wc[j, d] * t[j]
                r[d] = -(base[d] + X[i, d]) - s
            for a in range(n):
                s = r[a]
                for q in range(a):
                    s -= G[a, q] * y[q]
                y[a] = s / G[a, a]
            for a in range(n - 1, -1, -1):
                s = y[a]
                for q in range(a + 1, n):
                    s -= G[q, a] * y[q]
                y[a] = s / G[a, a]
            inside = True
            for j in range(m):
                s = 0.0
                for d in range(n):
                    s += Wc[j, d] * y[d]
                t[j] += s
                if not (t[j] >= lo[j] and t[j] <= hi[j]):
                    inside = False
            if inside:
                break
            for j in range(m):  # back into the box, a little inside it (alternating projections)
                e = _CERT_INSET * (hi[j] - lo[j])
                t[j] = min(max(t[j], lo[j] + e), hi[j] - e)
        if not inside:
            return False
        res = 0.0
        xs = 0.0
        sc = 0.0
        for d in range(n):
            s = 0.0
            for j in range(m):
                s += Wc[j, d] * t[j]
            xd = -(base[d] + X[i, d])
            res += (s - xd) * (s - xd)
            xs += xd * xd
        for j in range(m):
            s = 0.0
            for d in range(n):
                s += Wc[j, d] * Wc[j, d]
            sc += math.sqrt(s) * abs(t[j])
        if not math.sqrt(res) <= unit * (math.sqrt(xs) + sc):
            return False
        for j in range(m):
            Tw[i, j] = t[j]
    return True


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def certificate_scratch(m, n, k):
    return (np.zeros((n, n)), np.zeros(n), np.zeros(n), np.zeros(m)), np.zeros((k, m))
