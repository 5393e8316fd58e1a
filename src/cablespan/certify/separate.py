"""Outside by a separating direction over affine columns, at one orientation or over a cell.

This proof labels a box **outside** when the Lipschitz bound of :mod:`.bounds` cannot. With the
affine columns of :mod:`.affine` (``c_i(p) = c_i(p₀) + Σ_j Δp_j g_ij`` exactly at a fixed R, unit
wrenches ``u_i(p) = c_i(p)/ρ_i(p)``, ``ρ_i ∈ [ρ_lo, ρ_hi]``, ``ρ_lo > 0``, per axis by
:func:`cablespan.certify.affine.length_ratio_bounds`) and any unit direction
ν of the wrench space:

    ν·c_i(p) ∈ [γ_i − β_i, γ_i + β_i],   γ_i = ν·c_i(p₀),   β_i = Σ_j h_j |ν·g_ij|

for every pose of the box (exact per axis). The available wrench set ``Z(p) = {U(p) t :
t_min ≤ t ≤ t_max}`` has the support ``σ_Z(p)(ν) = Σ_i max_t t ν·c_i(p)/ρ_i(p)``, and
``t g/ρ`` is monotone in each of t, g, 1/ρ over the box of the three intervals, so its maximum
is at one of the eight corners: ``σ_Z(p)(ν) ≤ Σ_i max_corners``.

**Signed sum.** That bound lets every column move its worst way at once; the columns move
together. Where ``ν·c_i(p)`` keeps one sign over the box (``γ_i − β_i > 0`` or ``γ_i + β_i <
0``: the set F), the maximising tension is known, ``t*_i = t_max,i`` or ``t_min,i``, and
``t*_i ν·c_i(p)/ρ_i = t*_i ν·c_i(p) + t*_i ν·c_i(p) (1/ρ_i − 1)``, with
``|1/ρ_i − 1| ≤ σ_i = max(1/ρ_lo − 1, 1 − 1/ρ_hi)``. The first parts sum to an affine function of
p, ``Σ_F t*_i γ_i + Σ_j Δp_j Σ_F t*_i ν·g_ij``, so

    σ_Z(p)(ν) ≤ S := Σ_F t*_i γ_i + Σ_j h_j |Σ_F t*_i ν·g_ij| + Σ_F |t*_i| (|γ_i| + β_i) σ_i
                     + Σ_(i ∉ F) max_corners,

exact to first order (on CoGiRo's static workspace the corner bound grows some 16 times faster
with the box than the distance it must beat; this one about as fast), and the smaller of the two
bounds is used (with ``η = 0`` in the tracking bound below). If ``S < ν·b − ε`` the
required point b (constant over the box at one R) is not in Z(p) for any pose: the box is
**outside** (static, feasible: one required vertex suffices). For **closure** (t in [0, ∞)):
if every ``γ_i + β_i < −ε`` then ``ν·w < 0`` for every nonnegative combination w ≠ 0 of the
columns, so ν is not one: no pose of the box is wrench-closure.

**Tracking.** A direction may move with the pose: any ``ν(p)`` proves the box outside if
``σ_Z(p)(ν(p)) < ν(p)·b`` for every pose of it. Take ``ν(p) = ν + Σ_j Δp_j η_j``. Then
``x_i(p) = ν(p)·c_i(p) = γ_i + Σ_j Δp_j a_ij + Σ_(j,l) Δp_j Δp_l η_j·g_il`` exactly, with
``a_ij = ν·g_ij + η_j·c_i(p₀)``, so ``x_i ∈ [γ_i − β'_i, γ_i + β'_i]``,
``β'_i = Σ_j h_j |a_ij| + Q_i``, ``Q_i = Σ_(j,l) h_j h_l |η_j·g_il|``. With F now the columns of
one sign under β'_i and t*_i as above,

    σ_Z(p)(ν(p)) − ν(p)·b ≤ Σ_F t*_i γ_i − ν·b + Σ_j h_j |Σ_F t*_i a_ij − η_j·b|
        + Σ_F |t*_i| (Q_i + (|γ_i| + β'_i) σ_i) + Σ_(i ∉ F) max_corners(β'_i),

and the box is outside if this is < −ε (ε multiplied by ``1 + Σ_j h_j |η_j|``, the largest
|ν(p)|). η = 0 is the signed sum. The support has a kink at every column that ν meets at 0
(the least-violation tensions strictly within their limits): a fixed ν pays the full t_max
there at first order, while the distance itself does not (the nearest direction turns).
:func:`_tracking` chooses the least-norm η_j with ``η_j·c_i(p₀) = −ν·g_ij`` on those columns,
so that they stay at 0 to first order and only ``Q_i`` (second order) is left. The smaller of
this bound and the corner bound of the fixed ν is used: either proves the box by itself.

**The direction.** ν is the centre's separating direction from the tension QP
(:func:`cablespan.tensions`): where no tension in the limits supplies b, the QP returns the
least-violation tensions t*, ``W₀ t*`` is the point of Z(p₀) nearest b, and
``ν = (b − W₀ t*)/|b − W₀ t*|`` separates them (closure: ν = −W₀ t*/|W₀ t*| of the QP in
[1, :data:`cablespan.certify.affine.CLOSURE_SPAN`] with b = 0). For closure that ν is weak
(columns the QP holds at the upper limit 30 lean towards it), so :func:`closure_direction`
chooses instead the most separating hyperplane through n of the unit columns
``û_i = c_i/|c_i|``: for each n-subset S, ν_S solves ``û_jᵀ ν = −1`` (j ∈ S), and the ν_S of
smallest ``max_i ν̂_S·û_i`` is taken (when 0 lies beyond a facet of ``conv{û_i}``, its normal
separates with the facet's distance; near the workspace's face that is the origin's distance to
the hull). Any ν is sound: the choice only decides how often the test succeeds.

**An orientation cell** (:mod:`.affine`, "An orientation cell"): at an orientation within φ of
the cell's centre each column moves by at most ε_i more, so ``x_i`` gains ``ν(p)·Ε_i``,
``|ν(p)·Ε_i| ≤ ε_i |ν(p)|`` with ``|ν(p)| ≤ 1 + Σ_j h_j |η_j|``. It joins β_i (β'_i: the
corners and the sign of the columns), and, for the columns of F, whose affine part is summed
exactly, ``Σ_F |t*_i| ε_i |ν(p)|`` joins the left side; ``[ρ_lo, ρ_hi]`` widens by κ_i, and
ν(p)·b moves by at most δb |ν(p)|, which joins the left side too. A box of an orientation box
is outside when one cell proves it (every pose at that cell's orientations is outside).

**Rounding.** γ_i, β_i and S are sums of a few products of numbers of size |c_i| ≈ 1, |g_ij|
and the limits; ε = η (|b| + Σ_i τ_i (|c_i| + Σ_j h_j |g_ij|)) with η = 1e-9 (τ_i the larger
|limit|; closure: ε = η max_i (|c_i| + Σ_j h_j |g_ij|)) covers their float64 rounding many
times over, as in :mod:`.affine`.
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np

from .affine import ETA, length_ratio_bounds

__all__ = ["closure_direction", "separated", "separating_direction"]

#: Multiplies β_i (1: the proof). Only the tests change it (the mutant).
_FACTOR = 1.0
#: :func:`closure_direction` tries every n-subset of the columns up to this many subsets.
MAX_SUBSETS: int = 256


def separating_direction(C0: np.ndarray, tstar: np.ndarray, b: np.ndarray) -> np.ndarray:
    """ν = (b − W₀ t*)/|b − W₀ t*| per box, (K, n); NaN where t* is not finite or b is reached."""
    r = np.asarray(b, dtype=float)[None] - np.einsum("knm,km->kn", C0, tstar)
    norm = np.linalg.norm(r, axis=1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        nu = r / norm
    return np.where(np.isfinite(nu) & (norm > 0), nu, np.nan)


def closure_direction(C0: np.ndarray) -> np.ndarray:
    """The most separating hyperplane normal through n unit columns (module docstring), (K, n);
    NaN where no subset gives ``max_i ν̂·û_i < 0``, or C(m, n) > :data:`MAX_SUBSETS` (then
    :func:`separating_direction` is used)."""
    K, n, m = C0.shape
    out = np.full((K, n), np.nan)
    if m < n or math.comb(m, n) > MAX_SUBSETS:
        return out
    with np.errstate(divide="ignore", invalid="ignore"):
        U = C0 / np.linalg.norm(C0, axis=1, keepdims=True)
    U = np.where(np.isfinite(U), U, 0.0)
    best = np.zeros(K)  # only strictly separating directions (max < 0) are kept
    rhs = -np.ones((K, n, 1))
    for S in combinations(range(m), n):
        A = U[:, :, list(S)].transpose(0, 2, 1)  # rows û_j, j ∈ S
        ok = np.abs(np.linalg.det(A)) > 1e-12
        A = np.where(ok[:, None, None], A, np.eye(n))
        nu = np.linalg.solve(A, rhs)[:, :, 0]
        nu /= np.linalg.norm(nu, axis=1, keepdims=True)
        worst = np.max(np.einsum("kn,knm->km", nu, U), axis=1)
        better = ok & np.isfinite(worst) & (worst < best)
        best[better] = worst[better]
        out[better] = nu[better]
    return out


def separated(
    C0: np.ndarray,
    G: np.ndarray,
    ell: np.ndarray,
    half: np.ndarray,
    nu: np.ndarray,
    b: np.ndarray,
    t_min: np.ndarray,
    t_max: np.ndarray,
    scores: bool = False,
    rot=None,
):
    """Which boxes ν proves outside (module docstring), shape (K,) bool; with ``scores`` also
    each axis's share of the bound, (K, d) (closure: ``h_j |ν·g_ij|`` of the column nearest to
    failing; otherwise ``Σ_i τ_i h_j |ν·g_ij|``), to choose the axis to bisect.

    Parameters
    ----------
    C0, G, ell : from :func:`cablespan.certify.affine.affine_columns`
    half : ndarray, shape (K, d)
    nu : ndarray, shape (K, n)
        Unit directions (not finite: no proof).
    b : ndarray, shape (n,)
        The required point (closure: 0, with ``t_max`` infinite).
    t_min, t_max : ndarray, shape (m,)
    rot : tuple, optional
        ``(ε, κ, δb)`` of an orientation cell (:func:`cablespan.certify.affine.rotation_motion`,
        module docstring "An orientation cell"): each column moves by ε_i more, each length
        ratio by κ_i, the required point by δb.
    """
    h = np.abs(half)
    fin = np.all(np.isfinite(nu), axis=1) & np.all(np.isfinite(C0), axis=(1, 2))
    nu = np.where(np.isfinite(nu), nu, 0.0)
    C = np.where(np.isfinite(C0), C0, 0.0)
    Gs = np.where(np.isfinite(G), G, 0.0)
    K, _, m = C.shape
    turn, kappa, db = rot if rot is not None else (np.zeros((K, m)), np.zeros((K, m)), 0.0)
    db = np.broadcast_to(np.asarray(db, dtype=float), (K,))
    fin &= np.all(np.isfinite(turn), axis=1) & np.isfinite(db)
    turn = np.where(np.isfinite(turn), turn, 0.0)
    gamma = np.einsum("kn,knm->km", nu, C)
    nug = np.abs(np.einsum("kn,kjnm->kjm", nu, Gs))  # |ν·g_ij|, (K, d, m)
    beta = (np.einsum("kj,kjm->km", h, nug) + turn) * _FACTOR
    reach = np.linalg.norm(C, axis=1) + np.einsum("kj,kjm->km", h, np.linalg.norm(Gs, axis=2))
    closure = not np.any(np.isfinite(t_max))
    if closure:
        eps = ETA * np.max(reach, axis=1)
        out = fin & np.all(gamma + beta < -eps[:, None], axis=1)
        if not scores:
            return out
        worst = np.argmax(gamma + beta, axis=1)
        return out, h * nug[np.arange(len(h)), :, worst]
    rlo, rhi = length_ratio_bounds(C0, ell, h)
    rlo, rhi = rlo - kappa, rhi + kappa
    fin &= np.all(rlo > 0.0, axis=1)
    bb = np.asarray(b, dtype=float)
    tau = np.maximum(np.abs(t_min), np.abs(t_max))
    with np.errstate(invalid="ignore"):
        sigma = np.maximum(1.0 / rlo - 1.0, 1.0 - 1.0 / rhi)  # |1/ρ_i − 1| ≤ σ_i
    # the fixed direction ν (η = 0): the eight corners of every column
    plain = _corners(gamma, beta, rlo, rhi, t_min, t_max).sum(axis=1) - nu @ bb + db
    # the tracking direction ν(p) = ν + Σ_j Δp_j η_j ("Tracking", module docstring)
    eta = _tracking(C, nu, Gs, gamma, t_min, t_max)  # (K, d, n)
    a = nug_signed = np.einsum("kn,kjnm->kjm", nu, Gs)
    a = nug_signed + np.einsum("kjn,knm->kjm", eta, C)  # a_ij, (K, d, m)
    etag = np.abs(np.einsum("kjn,klnm->kjlm", eta, Gs))  # |η_j·g_il|, (K, d, d, m)
    Q = np.einsum("kj,kl,kjlm->km", h, h, etag)
    etan = 1.0 + np.einsum("kj,kj->k", h, np.linalg.norm(eta, axis=2))  # the largest |ν(p)|
    beta2 = (np.einsum("kj,kjm->km", h, np.abs(a)) + turn * etan[:, None]) * _FACTOR + Q
    glo, ghi = gamma - beta2, gamma + beta2
    fixed = (glo > 0.0) | (ghi < 0.0)
    tstar = np.where(fixed, np.where(ghi < 0.0, t_min[None], t_max[None]), 0.0)
    with np.errstate(invalid="ignore"):
        lin = np.einsum("km,kjm->kj", tstar, a) - eta @ bb  # (K, d)
        tracked = (
            np.einsum("km,km->k", tstar, gamma)
            - nu @ bb
            + np.einsum("kj,kj->k", h, np.abs(lin)) * _FACTOR
            + np.einsum("km,km->k", np.abs(tstar), Q + (np.abs(gamma) + beta2) * sigma)
            + np.sum(np.where(fixed, 0.0, _corners(gamma, beta2, rlo, rhi, t_min, t_max)), 1)
            + np.einsum("km,km->k", np.abs(tstar), turn) * etan  # ν(p)·Ε_i of the columns in F
            + db * etan
        )
    eps = ETA * (np.linalg.norm(bb) + reach @ tau) * etan
    gap = np.minimum(plain, np.where(np.isfinite(tracked), tracked, np.inf))
    out = fin & np.isfinite(gap) & (gap < -eps)
    if not scores:
        return out
    free = np.where(fixed, 0.0, np.where(np.isfinite(tau), tau, 0.0)[None])
    return out, h * (np.abs(lin) + np.einsum("kjm,km->kj", np.abs(a), free))


def _corners(gamma, beta, rlo, rhi, t_min, t_max):
    """``max t g/ρ`` over the eight corners of ``t ∈ [t_min, t_max]``, ``g ∈ [γ − β, γ + β]``,
    ``ρ ∈ [ρ_lo, ρ_hi]``, per column (K, m)."""
    best = np.full(gamma.shape, -np.inf)
    for t in (t_min[None], t_max[None]):
        for g in (gamma - beta, gamma + beta):
            for r in (rlo, rhi):
                with np.errstate(invalid="ignore"):
                    best = np.maximum(best, t * g / r)
    return best


#: A column counts as one the direction must keep at 0 (:func:`_tracking`) below this
#: ``|ν·c_i|`` relative to the largest.
TRACK_REL: float = 1e-6


def _tracking(C, nu, G, gamma, t_min, t_max):
    """η_j, (K, d, n): the least-norm solution of ``η_j·c_i = −ν·g_ij`` over the columns i
    that ν meets at 0 (the least-violation tensions are strictly within their limits there),
    so that ν(p) = ν + Σ_j Δp_j η_j stays orthogonal to them to first order as the pose moves
    (any η is sound; this one makes the bound exact to first order)."""
    scale = np.max(np.abs(gamma), axis=1, keepdims=True)
    on = np.abs(gamma) <= TRACK_REL * np.where(scale > 0, scale, 1.0)
    rhs = -np.einsum("kn,kjnm->kjm", nu, G) * on[:, None, :]  # (K, d, m)
    M = C.transpose(0, 2, 1) * on[:, :, None]  # rows c_iᵀ of the tracked columns, (K, m, n)
    with np.errstate(invalid="ignore"):
        pinv = np.linalg.pinv(M)  # (K, n, m)
    eta = np.einsum("knm,kjm->kjn", pinv, rhs)
    return np.where(np.isfinite(eta), eta, 0.0)
