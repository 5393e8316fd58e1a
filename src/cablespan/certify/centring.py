"""The centre of the tensions that supply a wrench, compiled: the start of the tension certificate.

With ``x`` the coordinates of the null space of W₀ (dimension q = 1 or 2, rows of ``N``), the
tensions ``t = μ + Nᵀx`` with ``W₀ t = W₀ μ`` that lie within the limits form an interval (q = 1)
or a convex polygon (q = 2), cut by the 2m lines ``t_i = t_min,i`` and ``t_i = t_max,i``. Its
vertices are the points where two of those lines meet (q = 2; q = 1: where one meets the line)
within every limit, up to ``tol``; their mean lies inside it (a convex combination). This is only
the choice of the certificate's starting tensions (:func:`cablespan.certify.affine.
tension_certificate` proves, whatever the start): the QP's μ nearest the middle of the limits
lies *on* a limit wherever the middle cannot be reached, and from there no box is proven.
"""

from __future__ import annotations

import numpy as np

from ..jit import njit

__all__ = ["tension_centres"]


@njit(cache=True, nogil=True, error_model="numpy")
def _centres(mu, N, t_min, t_max, tol, out):  # pragma: no cover - compiled
    K, q, m = N.shape
    lines = 2 * m
    for k in range(K):
        sx = 0.0
        sy = 0.0
        count = 0
        for a in range(lines):
            ia = a % m
            ca = (t_min[ia] if a < m else t_max[ia]) - mu[k, ia]
            ax = N[k, 0, ia]
            ay = N[k, 1, ia] if q == 2 else 0.0
            first = a + 1 if q == 2 else a
            last = lines if q == 2 else a + 1
            for b in range(first, last):
                if q == 2:
                    ib = b % m
                    cb = (t_min[ib] if b < m else t_max[ib]) - mu[k, ib]
                    bx = N[k, 0, ib]
                    by = N[k, 1, ib]
                    det = ax * by - ay * bx
                    if det == 0.0:
                        continue
                    px = (ca * by - cb * ay) / det
                    py = (ax * cb - bx * ca) / det
                else:
                    if ax == 0.0:
                        continue
                    px = ca / ax
                    py = 0.0
                if not (np.isfinite(px) and np.isfinite(py)):
                    continue
                ok = True
                for i in range(m):
                    t = mu[k, i] + N[k, 0, i] * px + (N[k, 1, i] * py if q == 2 else 0.0)
                    if t < t_min[i] - tol or t > t_max[i] + tol:
                        ok = False
                        break
                if ok:
                    sx += px
                    sy += py
                    count += 1
        if count == 0:
            for i in range(m):
                out[k, i] = np.nan
            continue
        sx /= count
        sy /= count
        for i in range(m):
            out[k, i] = mu[k, i] + N[k, 0, i] * sx + (N[k, 1, i] * sy if q == 2 else 0.0)


def tension_centres(mu, N, t_min, t_max):
    """The mean of the vertices of the tensions that supply ``W₀ μ`` (module docstring), (K, m);
    NaN where μ is not finite or the set has no vertex.

    Parameters
    ----------
    mu : ndarray, shape (K, m)
    N : ndarray, shape (K, q, m)
        An orthonormal basis of the null space of each W₀, q = 1 or 2.
    t_min, t_max : ndarray, shape (m,)
        Finite limits.
    """
    mu = np.ascontiguousarray(mu, dtype=float)
    N = np.ascontiguousarray(N, dtype=float)
    if N.shape[1] not in (1, 2):
        raise ValueError(f"the null space must have dimension 1 or 2, got {N.shape[1]}")
    out = np.full(mu.shape, np.nan)
    fin = np.all(np.isfinite(mu), axis=1) & np.all(np.isfinite(N), axis=(1, 2))
    if fin.any():
        lo = np.ascontiguousarray(t_min, dtype=float)
        hi = np.ascontiguousarray(t_max, dtype=float)
        tol = 1e-9 * max(float(np.max(np.abs(hi))), 1.0)
        part = np.empty((int(fin.sum()), mu.shape[1]))
        _centres(np.ascontiguousarray(mu[fin]), np.ascontiguousarray(N[fin]), lo, hi, tol, part)
        out[fin] = part
    return out
