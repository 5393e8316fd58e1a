"""The feasibility kernel's per-pose decision and per-chunk loops, compiled.

:func:`decide` runs one pose (the certificate after a feasible pose, else the facets);
:func:`chunk_matrices` runs it on given structure matrices
(:func:`cablespan.feasible.feasible_batch`), :func:`chunk_poses` on the geometry, the columns
and the gravity wrench built per pose (:func:`cablespan.feasible.feasible_poses`; the columns
by :mod:`cablespan.cone.columns`).
"""

from __future__ import annotations

import numpy as np

from ..cone.columns import cable_columns, pose_rotation, wrenches_about_centroid
from ..jit import njit
from .certificate import certificate_scratch, certify
from .facets import facet_margin, facet_scratch
from .params import P_INVLEVER, P_REMAP, SOURCES

__all__ = ["chunk_matrices", "chunk_poses", "decide"]


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def decide(p, Wc, n, gen, combos, half, lo, hi, tc, base, X, H, want, prm, st, ct, Tw, wst,
            feas, marg):  # fmt: skip
    """One pose: the certificate first after a feasible pose (verdicts only), else the facets.

    With zonotope generators ``H`` (h > 0) there is no certificate (it balances points, not a
    zonotope): the facets decide, from the warm facet, with the early exit.

    ``wst`` holds the warm state: [warm facet, previous verdict (1 feasible), tensions kept] and
    the number of subsets visited for this pose (``wst[3]``, reported as ``facets``).
    """
    K = combos.shape[0]
    wst[3] = 0
    cert = H.shape[0] == 0
    if not want and cert and wst[1] == 1:
        if certify(Wc, n, lo, hi, tc, base, X, Tw, wst[2] == 1, ct, prm):
            feas[p] = True
            wst[2] = 1
            return
        if wst[2] == 1 and certify(Wc, n, lo, hi, tc, base, X, Tw, np.bool_(False), ct, prm):
            feas[p] = True
            wst[2] = 1
            return
    elif not want and cert:
        # after an infeasible pose: its worst facet first, then the certificate from the centre
        mg, bk, seen = facet_margin(Wc, n, gen, gen.shape[0], combos, half, tc, base, X, H,
                                    np.bool_(False), wst[0], np.int64(1), prm, st)  # fmt: skip
        wst[3] += seen
        if mg < 0.0:
            feas[p] = False
            return
        if certify(Wc, n, lo, hi, tc, base, X, Tw, np.bool_(False), ct, prm):
            feas[p] = True
            wst[1] = 1
            wst[2] = 1
            return
    mg, bk, seen = facet_margin(Wc, n, gen, gen.shape[0], combos, half, tc, base, X, H, want,
                                wst[0], K, prm, st)  # fmt: skip
    wst[3] += seen
    feas[p] = mg >= 0.0
    if want:
        marg[p] = mg
    wst[0] = bk
    if feas[p] and not want and cert:
        wst[1] = 1
        wst[2] = 1 if certify(Wc, n, lo, hi, tc, base, X, Tw, np.bool_(False), ct, prm) else 0
    else:
        wst[1] = 0
        wst[2] = 0


# --------------------------------------------------------------------------------------------------
# Batches of structure matrices
# --------------------------------------------------------------------------------------------------
@njit(cache=True, sources=SOURCES, nogil=True, fastmath=False, error_model="numpy")
def chunk_matrices(lo, hi, chunk, W, valid, gen, combos, half, tlo, thi, tc, B, X, want, prm,
                    feas, marg, nfac):  # fmt: skip
    n = W.shape[1]
    m = W.shape[2]
    st = facet_scratch(m, n, X.shape[0])
    ct, Tw = certificate_scratch(m, n, X.shape[0])
    wst = np.zeros(4, dtype=np.int64)
    Wc = np.zeros((m, n))
    base = np.zeros(n)
    H = np.zeros((0, n))  # no zonotope of required wrenches here
    fresh = lo + chunk  # where the next chunk starts (lo is a multiple of chunk)
    for p in range(lo, hi):
        if p == fresh:  # each chunk starts afresh, whichever thread runs it (cone.threads)
            fresh += chunk
            st = facet_scratch(m, n, X.shape[0])
            ct, Tw = certificate_scratch(m, n, X.shape[0])
            wst = np.zeros(4, dtype=np.int64)
        ok = valid[p]
        if ok:
            for j in range(m):
                for d in range(n):
                    v = W[p, d, j]
                    if not abs(v) < np.inf:
                        ok = False
                    Wc[j, d] = v
            bi = p if B.shape[0] > 1 else 0
            for d in range(n):
                base[d] = B[bi, d]
                if not abs(base[d]) < np.inf:
                    ok = False
        if not ok:
            feas[p] = False
            if want:
                marg[p] = -np.inf
            wst[1] = 0
            wst[2] = 0
            continue
        decide(p, Wc, n, gen, combos, half, tlo, thi, tc, base, X, H, want, prm, st, ct, Tw,
                wst, feas, marg)  # fmt: skip
        nfac[p] = wst[3]


@njit(cache=True, sources=SOURCES, fastmath=False, error_model="numpy")
def _gravity(code, Rm, com, fg, base, n, prm):
    """``w_g = [m g ; (R c) × m g / L]`` reduced to the motion's rows, into ``base`` (``com``
    relative to the moment reference point: :func:`.kernel.feasible_poses` passes ``c − c̄``)."""
    il = prm[P_INVLEVER]
    rc0 = Rm[0, 0] * com[0] + Rm[0, 1] * com[1] + Rm[0, 2] * com[2]
    rc1 = Rm[1, 0] * com[0] + Rm[1, 1] * com[1] + Rm[1, 2] * com[2]
    rc2 = Rm[2, 0] * com[0] + Rm[2, 1] * com[1] + Rm[2, 2] * com[2]
    if code == 0:
        base[0], base[1] = fg[0], fg[1]
    elif code == 1:
        base[0], base[1] = fg[0], fg[1]
        base[2] = (rc0 * fg[1] - rc1 * fg[0]) * il
    elif code == 2:
        base[0], base[1], base[2] = fg[0], fg[1], fg[2]
    else:
        base[0], base[1], base[2] = fg[0], fg[1], fg[2]
        base[3] = (rc1 * fg[2] - rc2 * fg[1]) * il
        base[4] = (rc2 * fg[0] - rc0 * fg[2]) * il
        base[5] = (rc0 * fg[1] - rc1 * fg[0]) * il


@njit(cache=True, sources=SOURCES, nogil=True, fastmath=False, error_model="numpy")
def chunk_poses(
    lo, hi, chunk, code, A, Bt, P, Rs, thetas, com, fg, gen, combos, half, tlo, thi, tc, X, H,
    want, prm, feas, marg, valid, nfac
):  # fmt: skip
    m = A.shape[0]
    n = X.shape[1]
    st = facet_scratch(m, n, X.shape[0])
    ct, Tw = certificate_scratch(m, n, X.shape[0])
    wst = np.zeros(4, dtype=np.int64)
    Wc = np.zeros((m, n))
    base = np.zeros(n)
    Rm = np.eye(3)
    # the required wrenches about p + R c̄, per pose (they depend on R), unless mapped already
    remap = prm[P_REMAP] > 0.0
    Xc = X.copy() if remap else X
    Hc = H.copy() if remap else H
    fresh = lo + chunk  # where the next chunk starts (lo is a multiple of chunk)
    for p in range(lo, hi):
        if p == fresh:  # each chunk starts afresh, whichever thread runs it (cone.threads)
            fresh += chunk
            st = facet_scratch(m, n, X.shape[0])
            ct, Tw = certificate_scratch(m, n, X.shape[0])
            wst = np.zeros(4, dtype=np.int64)
        pose_rotation(code, Rs, thetas, p, Rm)
        ok = cable_columns(code, A, Bt, P, p, Rm, Wc, n, prm)
        valid[p] = ok
        if not ok:
            feas[p] = False
            if want:
                marg[p] = -np.inf
            wst[1] = 0
            wst[2] = 0
            continue
        _gravity(code, Rm, com, fg, base, n, prm)
        if remap:
            wrenches_about_centroid(code, Rm, X, Xc, prm)
            wrenches_about_centroid(code, Rm, H, Hc, prm)
        decide(p, Wc, n, gen, combos, half, tlo, thi, tc, base, Xc, Hc, want, prm, st, ct, Tw,
                wst, feas, marg)  # fmt: skip
        nfac[p] = wst[3]
