"""The tension factor of a structure matrix, exact, compiled and parallel over poses.

**Definition** (Pham, Yeo, Yang, Kong & Chen, "Workspace analysis of fully restrained
cable-driven manipulators", Robotics and Autonomous Systems 57(9), 2009, eq. (9)): for a pose
with structure matrix W (n × m), the tension factor is

    TF = max { min_i t_i / max_i t_i : W t = 0, t ≥ 0, t ≠ 0 } ∈ [0, 1],

how evenly the cables can share an internal (self-balanced) tension. It is > 0 iff W has a
strictly positive null vector, i.e. (with rank W = n) iff the pose is wrench-closure; 1 means a
null vector with all tensions equal. Scaling t to ``max t = 1`` makes it the LP

    TF = max { s : W t = 0, s ≤ t_i ≤ 1 }.

The null space of W is that of D W for any invertible D, so TF is the same in physical and in
normalised wrench units (moment rows divided by ``robot.moment_length``) and at every scale.

**Methods** (chosen by the null-space dimension k = m − rank W; ``method`` in the result):

``k = 1`` (m = n + 1) — closed form. The null space is the line of one vector v (Gaussian
    elimination with complete pivoting, :func:`_null_basis`); oriented so that ``Σ v > 0``,
    ``TF = min v / max v`` if ``min v > 0``, else 0.
``k = 2`` (m = n + 2) — closed form. ``t(x) = x₁ a + x₂ b`` for a null basis (a, b). On the arc
    of directions x where t > 0, the ratio ``min t / max t`` is, between two consecutive
    *breakpoints* (directions where two entries t_i = t_j cross), a ratio ``t_i(x)/t_j(x)`` of two
    fixed linear forms: monotone along the arc (a linear-fractional function) or constant. It is
    0 at the arc's ends, so its maximum is at a breakpoint. The breakpoints of (i, j) are the two
    directions ``x = ±(b_j − b_i, a_i − a_j)``; all C(m, 2) pairs are tried (O(m³) work).
``k ≥ 3`` — the LP above by the dense tableau simplex with **Bland's rule** (Bland, "New finite
    pivoting rules for the simplex method", Math. Oper. Res. 2(2), 1977), which cannot cycle, so
    it stops after finitely many pivots (at most the number of bases) in exact arithmetic; a
    cap of ``_SIMPLEX_CAP`` pivots guards against rounding and reports method ``"cap"`` (never
    reached in the tests). Standard form: ``t = s·1 + y``, variables ``s, y, z ≥ 0``, rows
    ``(W 1) s + W y = 0`` and ``s + y_i + z_i = 1``; the basis of the slacks z and n artificial
    variables (at 0: phase 1 is already optimal) is feasible, and the artificials are pivoted
    out (degenerate pivots, right-hand sides unchanged) before phase 2 maximises s. The value is
    re-solved from the original rows at the optimal basis (Gaussian elimination with partial
    pivoting), so the tableau's accumulated rounding does not reach the result.

Every method is exact up to rounding: no tolerance enters the value, only the decisions
"pivot is zero" (``_PIVOT``, relative to the unit-column scale of W) and "reduced cost is
positive" (``_COST``). The tests compare all three with HiGHS (``cablespan.testing.lp``).
"""

from __future__ import annotations

import numpy as np

from ..cone.threads import run_chunks
from ..feasible.zonotope import check_valid
from ..jit import njit

__all__ = ["METHOD_NAMES", "TensionFactorBatch", "tension_factor", "tension_factor_batch"]

#: Method codes in :attr:`TensionFactorBatch.method`.
METHOD_NAMES = ("none", "closed_form_1", "closed_form_2", "simplex", "cap")

#: Relative pivot below which an entry counts as zero (Gaussian elimination, simplex pivots).
_PIVOT = 1e-12
#: Reduced cost above which a column may enter the basis (Bland's rule).
_COST = 1e-13
#: Pivot cap of the simplex per (n + m) (a guard: Bland's rule terminates without it).
_SIMPLEX_CAP = 200


@njit(cache=True, fastmath=False, error_model="numpy")
def _null_basis(W, tol):
    """Null-space basis of W (n, m) by Gaussian elimination with complete pivoting.

    Returns (N, k): N (m, k) with column f the null vector that has 1 at the f-th free column
    and 0 at the other free ones; k = m − rank. Entries of W are O(1) (unit columns).
    """
    n, m = W.shape
    A = W.copy()
    piv_col = np.full(n, -1, dtype=np.int64)
    is_piv = np.zeros(m, dtype=np.bool_)
    rank = 0
    scale = 0.0
    for i in range(n):
        for j in range(m):
            scale = max(scale, abs(A[i, j]))
    if scale == 0.0:
        scale = 1.0
    for r in range(n):
        # complete pivoting on the remaining rows and the columns not yet pivots
        best = 0.0
        bi = -1
        bj = -1
        for i in range(r, n):
            for j in range(m):
                if not is_piv[j] and abs(A[i, j]) > best:
                    best = abs(A[i, j])
                    bi = i
                    bj = j
        if best <= tol * scale:
            break
        if bi != r:
            for j in range(m):
                tmp = A[r, j]
                A[r, j] = A[bi, j]
                A[bi, j] = tmp
        p = A[r, bj]
        for j in range(m):
            A[r, j] /= p
        for i in range(n):
            if i != r and A[i, bj] != 0.0:
                f = A[i, bj]
                for j in range(m):
                    A[i, j] -= f * A[r, j]
        piv_col[r] = bj
        is_piv[bj] = True
        rank += 1
    k = m - rank
    N = np.zeros((m, k))
    f = 0
    for j in range(m):
        if is_piv[j]:
            continue
        N[j, f] = 1.0
        for r in range(rank):
            N[piv_col[r], f] = -A[r, j]
        f += 1
    return N, k


@njit(cache=True, fastmath=False, error_model="numpy")
def _ratio(t):
    """min t / max t of t oriented positive, or 0 if t has entries of both signs (or zeros)."""
    lo = np.inf
    hi = -np.inf
    for x in t:
        lo = min(lo, x)
        hi = max(hi, x)
    if lo > 0.0:
        return lo / hi
    if hi < 0.0:
        return hi / lo
    return 0.0


@njit(cache=True, fastmath=False, error_model="numpy")
def _closed_form_2(N):
    """Largest ratio over the breakpoints of a 2-D null space (module docstring)."""
    m = N.shape[0]
    best = 0.0
    t = np.empty(m)
    for i in range(m):
        for j in range(i + 1, m):
            x0 = N[j, 1] - N[i, 1]
            x1 = N[i, 0] - N[j, 0]
            if x0 == 0.0 and x1 == 0.0:
                continue
            for q in range(m):
                t[q] = x0 * N[q, 0] + x1 * N[q, 1]
            t[i] = t[j] = 0.5 * (t[i] + t[j])  # equal in exact arithmetic
            best = max(best, _ratio(t))
    return best


@njit(cache=True, fastmath=False, error_model="numpy")
def _pivot(T, r, c):
    rows, cols = T.shape
    p = T[r, c]
    for j in range(cols):
        T[r, j] /= p
    T[r, c] = 1.0
    for i in range(rows):
        if i != r:
            f = T[i, c]
            if f != 0.0:
                for j in range(cols):
                    T[i, j] -= f * T[r, j]
                T[i, c] = 0.0


@njit(cache=True, fastmath=False, error_model="numpy")
def _solve(A, b):
    """x with A x = b (square, nonsingular) by Gaussian elimination with partial pivoting."""
    k = A.shape[0]
    M = A.copy()
    x = b.copy()
    for c in range(k):
        p = c
        for i in range(c + 1, k):
            if abs(M[i, c]) > abs(M[p, c]):
                p = i
        if p != c:
            for j in range(k):
                tmp = M[c, j]
                M[c, j] = M[p, j]
                M[p, j] = tmp
            tmp = x[c]
            x[c] = x[p]
            x[p] = tmp
        for i in range(c + 1, k):
            f = M[i, c] / M[c, c]
            if f != 0.0:
                for j in range(c, k):
                    M[i, j] -= f * M[c, j]
                x[i] -= f * x[c]
    for c in range(k - 1, -1, -1):
        s = x[c]
        for j in range(c + 1, k):
            s -= M[c, j] * x[j]
        x[c] = s / M[c, c]
    return x


@njit(cache=True, fastmath=False, error_model="numpy")
def _simplex(W, pivot_tol, cost_tol, cap):
    """max s : W t = 0, s ≤ t ≤ 1, by the tableau simplex with Bland's rule: (s, status).

    status 0: optimal; 1: the pivot cap stopped it (s is then a feasible value, a lower bound).
    """
    n, m = W.shape
    rows = n + m
    nvar = 1 + 2 * m  # s, y_1..y_m, z_1..z_m (artificials are the columns nvar..nvar+n−1)
    ncol = nvar + n
    T = np.zeros((rows, ncol + 1))
    A0 = np.zeros((rows, nvar))  # the original rows (without artificials)
    for r in range(n):
        sw = 0.0
        for j in range(m):
            T[r, 1 + j] = W[r, j]
            sw += W[r, j]
        T[r, 0] = sw
        T[r, nvar + r] = 1.0
    for i in range(m):
        r = n + i
        T[r, 0] = 1.0
        T[r, 1 + i] = 1.0
        T[r, 1 + m + i] = 1.0
        T[r, ncol] = 1.0
    for r in range(rows):
        for j in range(nvar):
            A0[r, j] = T[r, j]
    basis = np.empty(rows, dtype=np.int64)
    for r in range(n):
        basis[r] = nvar + r
    for i in range(m):
        basis[n + i] = 1 + m + i
    alive = np.ones(rows, dtype=np.bool_)
    # drive the artificials (all at 0) out of the basis: degenerate pivots
    for r in range(n):
        best = 0.0
        bc = -1
        for j in range(nvar):
            isb = False
            for q in range(rows):
                if basis[q] == j:
                    isb = True
                    break
            if not isb and abs(T[r, j]) > best:
                best = abs(T[r, j])
                bc = j
        if best > pivot_tol:
            _pivot(T, r, bc)
            basis[r] = bc
        else:
            alive[r] = False  # a redundant row (rank W < n)
    status = 0
    steps = 0
    while True:
        # reduced costs of max s: d_j = c_j − Σ_r c_basis[r] T[r, j], c = e_0
        enter = -1
        for j in range(nvar):
            d = 1.0 if j == 0 else 0.0
            for r in range(rows):
                if alive[r] and basis[r] == 0:
                    d -= T[r, j]
            if d > cost_tol:
                isb = False
                for r in range(rows):
                    if alive[r] and basis[r] == j:
                        isb = True
                        break
                if not isb:
                    enter = j
                    break  # Bland: the smallest index
        if enter < 0:
            break
        leave = -1
        best = np.inf
        for r in range(rows):
            if alive[r] and T[r, enter] > pivot_tol:
                ratio = T[r, ncol] / T[r, enter]
                if ratio < best or (leave >= 0 and ratio == best and basis[r] < basis[leave]):
                    best = ratio
                    leave = r
        if leave < 0:
            break  # unbounded: impossible (s ≤ 1), rounding only
        _pivot(T, leave, enter)
        basis[leave] = enter
        steps += 1
        if steps >= cap:
            status = 1
            break
    # the value at the final basis, re-solved from the original rows
    k = 0
    for r in range(rows):
        if alive[r]:
            k += 1
    B = np.zeros((k, k))
    rhs = np.zeros(k)
    q = 0
    for r in range(rows):
        if not alive[r]:
            continue
        c = 0
        for r2 in range(rows):
            if alive[r2]:
                B[q, c] = A0[r, basis[r2]] if basis[r2] < nvar else 0.0
                c += 1
        rhs[q] = 1.0 if r >= n else 0.0
        q += 1
    x = _solve(B, rhs)
    s = 0.0
    c = 0
    for r2 in range(rows):
        if alive[r2]:
            if basis[r2] == 0:
                s = x[c]
            c += 1
    if not np.isfinite(s):  # a singular re-solve (rounding): the tableau's own value
        s = 0.0
        for r in range(rows):
            if alive[r] and basis[r] == 0:
                s = T[r, ncol]
    return min(max(s, 0.0), 1.0), status


@njit(cache=True, fastmath=False, error_model="numpy")
def _one(W, force_simplex):
    """Tension factor of one structure matrix: (value, method code)."""
    n, m = W.shape
    for i in range(n):
        for j in range(m):
            if not np.isfinite(W[i, j]):
                return 0.0, 0
    N, k = _null_basis(W, _PIVOT)
    if k == 0:
        return 0.0, 0
    if not force_simplex:
        if k == 1:
            return _ratio(N[:, 0]), 1
        if k == 2:
            return _closed_form_2(N), 2
    s, status = _simplex(W, _PIVOT, _COST, _SIMPLEX_CAP * (n + m))
    return s, 3 + status


@njit(cache=True, nogil=True, fastmath=False, error_model="numpy")
def _batch(lo, hi, chunk, W, valid, force_simplex, out, method):
    """Poses ``lo … hi − 1``, each on its own (``chunk``, of :func:`run_chunks`, is not needed)."""
    for p in range(lo, hi):
        if valid[p]:
            out[p], method[p] = _one(W[p], force_simplex)
        else:
            out[p] = np.nan
            method[p] = 0


class TensionFactorBatch:
    """Tension factors of a batch of structure matrices.

    Attributes
    ----------
    value : ndarray, shape (N,)
        TF in [0, 1] (0: no strictly positive null vector); NaN where ``valid`` is False.
    method : ndarray of int8, shape (N,)
        Index into :data:`METHOD_NAMES`: how each value was computed.
    """

    def __init__(self, value: np.ndarray, method: np.ndarray):
        self.value = value
        self.method = method

    @property
    def method_names(self) -> list[str]:
        return [METHOD_NAMES[int(c)] for c in self.method]


def tension_factor_batch(W, valid=None, *, method: str = "auto") -> TensionFactorBatch:
    """Tension factor of each structure matrix of a batch (compiled, parallel over poses).

    Parameters
    ----------
    W : array_like, shape (N, n, m)
        Structure matrices (columns: wrench per unit tension; physical or normalised units give
        the same value). Columns of order 1 (unit cable wrenches) are assumed by the pivot
        tolerance.
    valid : array_like of bool, shape (N,), optional
        Poses to skip (NaN).
    method : {"auto", "simplex"}
        ``"auto"``: the closed forms for null-space dimension 1 and 2, the simplex otherwise;
        ``"simplex"``: the simplex everywhere (to cross-check the closed forms).

    Returns
    -------
    TensionFactorBatch
    """
    if method not in ("auto", "simplex"):
        raise ValueError(f"method: expected 'auto' or 'simplex', got {method!r}")
    W = np.ascontiguousarray(np.asarray(W, dtype=np.float64))
    if W.ndim != 3 or W.shape[1] < 1 or W.shape[2] < 1:
        raise ValueError(f"W: expected an array of shape (N, n, m), got shape {W.shape}")
    N = W.shape[0]
    v = check_valid(valid, N)
    out = np.zeros(N)
    code = np.zeros(N, dtype=np.int8)
    if N:
        run_chunks(
            _batch, W.shape[0], 64, (W, np.ascontiguousarray(v), method == "simplex", out, code)
        )
    return TensionFactorBatch(out, code)


def tension_factor(W, *, method: str = "auto") -> float:
    """Tension factor of one structure matrix ``W`` (n, m) (see :func:`tension_factor_batch`)."""
    W = np.asarray(W, dtype=np.float64)
    if W.ndim != 2:
        raise ValueError(f"W: expected an array of shape (n, m), got shape {W.shape}")
    return float(tension_factor_batch(W[None], method=method).value[0])
