"""Inside by a tension certificate over affine columns, at one orientation or over a cell.

This proof labels a box **inside** when the Lipschitz bound of :mod:`.bounds` cannot. It holds
for a fixed orientation R (φ = 0; a cell of orientations within φ: "An orientation cell") and
for wrench closure, the static workspace and the
wrench-feasible workspace.

**Affine columns.** Scale each cable's wrench by the constant ``α_i = 1/ℓ_i`` (ℓ_i the cable's
length at the box centre p₀, as computed): the column

    c_i(p) = α_i [v_i ; (R b̃_i) × v_i / L],   v_i = a_i − p − R b_i,

(the centred normalised wrench space of :mod:`.bounds`) is **affine** in p at a fixed R:
``c_i(p) = c_i(p₀) + Σ_j Δp_j g_ij`` with ``g_ij = −α_i [e_j ; (R b̃_i) × e_j / L]`` exactly. Write
``W(p) = W₀ + ΔW``, ``ΔW = Σ_j Δp_j G_j`` (n × m), ``|Δp_j| ≤ h_j``. The unit wrench is
``u_i(p) = c_i(p)/ρ_i(p)`` with ``ρ_i(p) = α_i |v_i(p)|``; since ``||v_i(p)| − |v_i(p₀)|| ≤ |Δp|``,
``ρ_i ∈ [1 − α_i|h| − κ, 1 + α_i|h| + κ]`` (κ = 1e-12 for ``α_i |v_i(p₀)| = 1`` in floating
point). Per axis it is tighter (:func:`length_ratio_bounds`): with ``û = v_i(p₀)/ℓ_i`` (the
position rows of c_i(p₀)) and ``s_i = Σ_j h_j |û_j|`` (≤ |h|), ``|v| ≥ û·v = ℓ_i − û·Δp ≥
ℓ_i − s_i``, and ``|v|² = a² + |Δp_⊥|²`` with ``a = ℓ_i − û·Δp`` gives
``|v| ≤ a + |Δp|²/(2a) ≤ ℓ_i + s_i + |h|²/(2(ℓ_i − s_i))``; so
``ρ_i ∈ [ρ_lo, ρ_hi] = [1 − α_i s_i − κ, 1 + min(α_i |h|, α_i s_i + α_i |h|²/(2(ℓ_i − s_i))) + κ]``,
positive when ``ℓ_i > s_i``.

**The certificate.** At p₀ take a solution μ of ``W₀ μ ≈ b`` (b the required point, constant
over the box at a fixed R: ``−(w_g + w_k)`` in the centred space, 0 for closure) well inside the
limits — the compiled tension QP :func:`cablespan.tensions` nearest the middle of the limits
(closure: nearest the middle of [1, :data:`CLOSURE_SPAN`], with b = 0; then a search in the null
space of W₀ where that fails). Any right inverse P of W₀ (here ``P = D W₀ᵀ (W₀ D W₀ᵀ)⁻¹`` as
computed, D > 0 diagonal, :func:`_weights`) gives ``W(p) P = I + E``,
``E = (W₀ P − I) + Σ_j Δp_j G_j P``, ``‖E‖₂ ≤ e := ‖W₀P − I‖_F + Σ_j h_j ‖G_j P‖₂`` (each
‖·‖₂ bounded by the smaller of ‖·‖_F and √(‖·‖₁‖·‖_∞)). If e < 1, ``I + E`` is invertible
and ``μ(p) = μ + P y``, ``y = (I + E)⁻¹ z``, ``z = b − W(p) μ =
r₀ − Σ_j Δp_j G_j μ`` (``r₀ = b − W₀ μ``), solves ``W(p) μ(p) = b``. From
``y = z − E y`` and ``|y| ≤ |z|/(1 − e)``:

    |μ_i(p) − μ_i| ≤ Δ_i := |(P r₀)_i| + Σ_j h_j |(P G_j μ)_i|
                            + q_i/(1 − e) · (|r₀| + Σ_j h_j |G_j μ|),
    q_i = |(P (W₀P − I))_i| + Σ_j h_j |(P G_j P)_i|   (≥ the norm of row i of P E),

the first-order term exact per axis (no 1/(shortest length) factor, no |h| over-estimate).
The tensions ``t_i(p) = μ_i(p) ρ_i(p)`` supply b with the unit wrenches: ``U(p) t(p) = W(p) μ(p)
= b``. So if every product of ``[μ_i − Δ_i, μ_i + Δ_i]`` and ``[ρ_lo, ρ_hi]`` lies strictly
within ``(t_min,i, t_max,i)`` for every pose of the box, tensions strictly within the limits
exist (static, feasible: **inside**, for every required vertex, each with its own μ). For
**closure** (b = 0, limits (0, ∞)): μ(p) > 0 with ``W(p) μ(p) = 0`` and W(p) of full row rank
(``W(p) P = I + E`` invertible) is exactly positive spanning (for any y, ``y = W(p) P y`` and
``P y + s μ(p) ≥ 0`` for s large), which does not change under the positive scalings ρ_i.
Every cable must also be longer than the kernels' zero-length bound over the box:
``ℓ_i − |h| > min_length``.

**Tension to first order.** The product of the two intervals lets μ_i and ρ_i move their
worst ways independently; both move with the pose. Split ``μ_i(p) = μ_i + L_i + R_i`` with
``L_i = −Σ_j Δp_j (P G_j μ)_i`` (the first-order part of ``P z``; ``|L_i| ≤ Σ_j h_j |(P G_j
μ)_i|``) and ``|R_i| ≤ Δ_i − Σ_j h_j |(P G_j μ)_i|`` (the rest of Δ_i: ``P r₀`` and the
remainder), and ``ρ_i(p) = 1 + ρ_L + ρ_R`` with ``ρ_L = −û·Δp/ℓ_i`` (``|ρ_L| ≤ s_i/ℓ_i``) and
``ρ_R ∈ [0, ρ₂]``, ``ρ₂ = |h|²/(2ℓ_i(ℓ_i − s_i))`` (+κ) (the bounds of ``|v|`` above). Then

    t_i(p) − μ_i = (L_i + μ_i ρ_L) + R_i (1 + ρ_L + ρ_R) + μ_i ρ_R + L_i (ρ_L + ρ_R),
    |t_i(p) − μ_i| ≤ D_i := Σ_j h_j |a_ij| + |R_i| (1 + s_i/ℓ_i + ρ₂) + |μ_i| ρ₂
                            + Σ_j h_j |(P G_j μ)_i| (s_i/ℓ_i + ρ₂),

``a_ij = −(P G_j μ)_i − μ_i û_j/ℓ_i``: the two first orders are summed before the absolute
value. Each tension's interval is the intersection of ``[μ_i − D_i, μ_i + D_i]`` with the
product above (each holds t_i(p), so both do), all multiplied by ``1 + η``.

**An orientation cell.** For an orientation R within an angle φ of the cell's centre R_j
(:mod:`.bounds`: ``|R b − R_j b| ≤ φ |b|``), write ``W(p, R) = W(p, R_j) + Ε`` with the columns
of W(p, R_j) those above. With ``v = a_i − p − R_j b_i``, ``v' = a_i − p − R b_i``,
``|v' − v| ≤ φ|b_i|`` and ``(R b̃) × v' − (R_j b̃) × v = ((R − R_j) b̃) × v' + (R_j b̃) × (v' − v)``,
so column i of Ε has the norm at most

    ε_i = α_i φ √(|b_i|² + (|b̃_i| (ℓ_i + |h| + (1 + φ)|b_i|) / L)²)

(:func:`rotation_motion`; |v'| ≤ ℓ_i + |h| + φ|b_i|), and ρ_i moves by at most
``κ_i = α_i φ |b_i|`` more. The required point moves by at most δb (:mod:`.bounds`, Step 3).
Then ``‖Ε P‖₂ ≤ Σ_k ε_k |P_k|`` joins e, ``|P_i| Σ_k ε_k |P_k|`` joins q_i,
``Σ_k ε_k |μ_k| + δb`` joins |z| (and, times |P_i|, Δ_i), κ_i widens ``[ρ_lo, ρ_hi]`` and ρ₂,
and every cable must be longer than ``min_length`` by ``|h| + φ|b_i|``. A box of an orientation
box is inside when it is inside at every cell (each with its own μ).

**Rounding.** W₀, G_j, P, r₀ are computed in float64; the true W₀ and G_j differ from the
computed ones by a few units in the last place of their entries (|c_i| ≈ 1, |g_ij| ≤ α_i (1 +
|b̃_i|/L)). The bound adds ``η (1 + ‖W₀‖_F) ‖P‖_F`` to e (times |P_i| to q_i) and
``η ‖P_i‖ (|b| + Σ_i |μ_i| |c_i|)`` to Δ_i (η = :data:`ETA` = 1e-9, some 10⁶ times the
entries' rounding), and multiplies Δ_i and e by ``1 + η`` for the rounding of the sums and
norms themselves.
"""

from __future__ import annotations

import numpy as np

from .centring import tension_centres

__all__ = [
    "CLOSURE_SPAN",
    "ETA",
    "SEARCH_STEPS",
    "affine_columns",
    "rotation_motion",
    "tension_certificate",
]

#: Rounding allowance η (module docstring).
ETA: float = 1e-9
#: Closure's certificate μ is sought in [1, CLOSURE_SPAN] (module docstring).
CLOSURE_SPAN: float = 30.0
#: Compass-search steps for a better μ (:func:`tension_certificate`).
SEARCH_STEPS: int = 6
#: Compass steps after closure's screened null direction: 0 (on IPAnema 1 at 100k boxes, 6
#: steps prove 17.9 m³ in 29 s, none 17.4 m³ in 25 s: more boxes pay more than the search).
CLOSURE_SEARCH_STEPS: int = 0
#: Multiplies Δ_i (1: the proof). Only the tests change it (the mutant).
_FACTOR = 1.0


def _n_rows(code: int) -> int:
    return (2, 3, 3, 6)[code]


def affine_columns(geo, code: int, centres: np.ndarray, rotation: np.ndarray):
    """The columns c_i(p₀), their lengths ℓ_i and the derivatives G_j (module docstring).

    Parameters
    ----------
    geo : BoxGeometry
    code : int
        The kernels' motion code (0 planar point, 1 planar, 2 spatial point, 3 spatial).
    centres : ndarray, shape (K, 3)
    rotation : ndarray, shape (3, 3)

    Returns
    -------
    C0 : ndarray, shape (K, n, m)
    ell : ndarray, shape (K, m)
    G : ndarray, shape (K, d, n, m)
        ``G[:, j]`` = G_j, d = 2 (planar) or 3 position axes.
    """
    m = geo.A.shape[0]
    n = _n_rows(code)
    d = 2 if code in (0, 1) else 3
    K = centres.shape[0]
    RB = geo.B @ rotation.T  # R b_i
    RBc = geo.Bc @ rotation.T  # R b̃_i
    v = geo.A[None] - centres[:, None, :] - RB[None]  # (K, m, 3)
    ell = np.linalg.norm(v, axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = 1.0 / ell
    raw = np.zeros((K, m, n))  # rows before the scaling α_i
    graw = np.zeros((d, m, n))  # ∂/∂p_j before the scaling
    E = np.eye(3)
    if code in (0, 2):
        raw[:, :, :d] = v[:, :, :d]
        for j in range(d):
            graw[j, :, j] = -1.0
    elif code == 1:
        raw[:, :, :2] = v[:, :, :2]
        raw[:, :, 2] = (RBc[None, :, 0] * v[:, :, 1] - RBc[None, :, 1] * v[:, :, 0]) / geo.L
        for j in range(2):
            graw[j, :, j] = -1.0
            graw[j, :, 2] = -(RBc[:, 0] * E[j, 1] - RBc[:, 1] * E[j, 0]) / geo.L
    else:
        raw[:, :, :3] = v
        raw[:, :, 3:] = np.cross(RBc[None], v) / geo.L
        for j in range(3):
            graw[j, :, j] = -1.0
            graw[j, :, 3:] = -np.cross(RBc, E[j]) / geo.L
    C0 = (raw * alpha[:, :, None]).transpose(0, 2, 1)
    G = (graw[None] * alpha[:, None, :, None]).transpose(0, 1, 3, 2)
    return np.ascontiguousarray(C0), ell, np.ascontiguousarray(G)


def rotation_motion(geo, ell: np.ndarray, half: np.ndarray, phi: float):
    """``(ε, κ)``, each (K, m): how far each affine column and each length ratio can move over
    an orientation cell of half-angle φ (module docstring, "An orientation cell"); zeros at
    φ = 0."""
    K, m = ell.shape
    if phi == 0.0:
        return np.zeros((K, m)), np.zeros((K, m))
    radius = np.linalg.norm(np.abs(half), axis=1)[:, None]
    b, bc = geo.bnorm[None], geo.bcnorm[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        arm = bc * (ell + radius + (1.0 + phi) * b) / geo.L
        eps = phi * np.sqrt(b**2 + arm**2) / ell * (1.0 + ETA)
        kappa = phi * b / ell * (1.0 + ETA)
    return np.where(np.isfinite(eps), eps, np.inf), np.where(np.isfinite(kappa), kappa, np.inf)


def length_ratio_bounds(C0: np.ndarray, ell: np.ndarray, half: np.ndarray):
    """``(ρ_lo, ρ_hi)``, each (K, m): the bounds of ``ρ_i(p) = |v_i(p)|/ℓ_i`` over the box
    (module docstring), from the position rows of the columns (``û_i``), their lengths ℓ_i and
    the half-widths h (K, d)."""
    h = np.abs(half)
    d = h.shape[1]
    radius = np.linalg.norm(h, axis=1)[:, None]
    s = np.einsum("kj,kjm->km", h, np.abs(np.where(np.isfinite(C0[:, :d]), C0[:, :d], np.inf)))
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.minimum(radius / ell, (s + radius**2 / (2.0 * (ell - s))) / ell)
        up = np.where(ell > s, up, radius / ell)
        rlo = 1.0 - s / ell - 1e-12
        rhi = 1.0 + up + 1e-12
    return np.where(np.isfinite(rlo), rlo, -np.inf), np.where(np.isfinite(rhi), rhi, np.inf)


def _weights(mu, t_min, t_max):
    """D of the right inverse ``P = D W₀ᵀ (W₀ D W₀ᵀ)⁻¹``: each μ_i's distance to its nearer
    limit (at least 1e-3 of the largest), so that the correction moves each tension roughly in
    proportion to its room (any D > 0 gives a right inverse, and the proof measures
    ``W₀ P − I``; on IPAnema 1 this D proves 17.1 m³ where D = I proves 15.3 m³ at 100k
    boxes, and D = room² makes e ≥ 1 on many boxes)."""
    room = np.minimum(mu - t_min[None], t_max[None] - mu)
    room = np.where(np.isfinite(room) & (room > 0), room, 0.0)
    top = np.max(room, axis=1, keepdims=True)
    w = np.maximum(room, 1e-3 * top)
    w = np.where(top > 0, w / np.where(top > 0, top, 1.0), 1.0)
    return w


class _Prepared:
    """The μ-independent part of the certificate for K boxes: P, e, ρ (module docstring)."""

    def __init__(self, C0, G, ell, half, b, t_min, t_max, min_length, weights=None, rot=None):
        K, n, m = C0.shape
        self.h = h = np.abs(half)
        radius = np.linalg.norm(h, axis=1)
        self.b = np.broadcast_to(np.asarray(b, dtype=float), (K, n))
        # an orientation cell ("An orientation cell"): ε (K, m), κ (K, m), δb (K,)
        eps, kappa, db = rot if rot is not None else (np.zeros((K, m)), np.zeros((K, m)), 0.0)
        self.eps, self.db = eps, np.broadcast_to(np.asarray(db, dtype=float), (K,))
        good = np.all(np.isfinite(C0), axis=(1, 2)) & np.all(np.isfinite(G), axis=(1, 2, 3))
        good &= np.all(ell * (1.0 - kappa) - radius[:, None] > min_length, axis=1)
        good &= np.all(np.isfinite(eps), axis=1) & np.isfinite(self.db)
        self.C = C = np.where(np.isfinite(C0), C0, 0.0)
        self.G = Gs = np.where(np.isfinite(G), G, 0.0)
        CD = C if weights is None else C * weights[:, None, :]
        gram = CD @ C.transpose(0, 2, 1)
        ok = np.linalg.det(gram) > 0.0
        gram[~ok] = np.eye(n)
        P = np.linalg.solve(gram, CD).transpose(0, 2, 1)  # (K, m, n): D Cᵀ (C D Cᵀ)⁻¹
        good &= ok & np.all(np.isfinite(P), axis=(1, 2))
        self.P = P = np.where(np.isfinite(P), P, 0.0)
        self.Pn = np.linalg.norm(P, axis=2)  # |P_i|, (K, m)
        PF = np.linalg.norm(self.Pn, axis=1)  # ‖P‖_F
        F = C @ P - np.eye(n)
        EP = Gs @ P[:, None]  # G_j P, (K, d, n, n)
        Fn = np.linalg.norm(F, axis=(1, 2))
        tiny = ETA * (1.0 + np.linalg.norm(C, axis=(1, 2))) * PF
        aEP = np.abs(EP)  # ‖·‖₂ ≤ min(‖·‖_F, √(‖·‖₁ ‖·‖_∞)), both cheap
        spec = np.sqrt(aEP.sum(axis=2).max(axis=2) * aEP.sum(axis=3).max(axis=2))
        spec = np.minimum(spec, np.linalg.norm(EP, axis=(2, 3)))
        rotE = np.einsum("km,km->k", np.where(np.isfinite(eps), eps, 0.0), self.Pn)  # ‖ΕP‖₂
        e = Fn + np.einsum("kj,kj->k", h, spec) + rotE
        e = (e + tiny) * (1.0 + ETA)
        good &= e < 1.0
        # rows of P E: |(P F)_i| + Σ_j h_j |(P G_j P)_i| (+ the rounding allowance)
        PEP = P[:, None] @ EP  # (K, d, m, n)
        self.PGP = PGP = np.linalg.norm(PEP, axis=3)  # |(P G_j P)_i|, (K, d, m)
        rows = np.linalg.norm(P @ F, axis=2)
        rows = rows + np.einsum("kj,kjm->km", h, PGP)
        rows = (rows + (tiny + rotE)[:, None] * self.Pn) * (1.0 + ETA)
        with np.errstate(divide="ignore", invalid="ignore"):
            self.amp = np.where(good[:, None], rows / (1.0 - e)[:, None], np.inf)  # (K, m)
            self.damp = np.where(good[:, None], self.amp / (1.0 - e)[:, None], np.inf)
            self.inv1e = np.where(good, 1.0 / (1.0 - e), np.inf)
        self.spec = spec  # (K, d): the bound of ‖G_j P‖₂ in e
        self.Cn = np.linalg.norm(C, axis=1)  # |c_i|, (K, m)
        self.ell = ell
        self.rlo, self.rhi = length_ratio_bounds(C0, ell, h)
        self.rlo, self.rhi = self.rlo - kappa, self.rhi + kappa
        good &= np.all(self.rlo > 0.0, axis=1)
        d = h.shape[1]
        self.U = np.where(np.isfinite(C0[:, :d]), C0[:, :d], 0.0)  # û_ij, (K, d, m)
        self.slen = np.einsum("kj,kjm->km", h, np.abs(self.U))  # s_i
        with np.errstate(divide="ignore", invalid="ignore"):
            rho2 = radius[:, None] ** 2 / (2.0 * ell * (ell - self.slen))
        self.rho2 = np.where((ell > self.slen) & np.isfinite(rho2), rho2, np.inf) + 1e-12
        self.rho2 = self.rho2 + kappa  # ρ_R ∈ [−κ, ρ₂ + κ]
        self.good = good
        self.t_min, self.t_max = np.asarray(t_min, float), np.asarray(t_max, float)

    def take(self, idx):
        """The same for a subset of the boxes."""
        new = object.__new__(_Prepared)
        for k, v in vars(self).items():
            new.__dict__[k] = v if k in ("t_min", "t_max") else v[idx]
        return new

    def slack(self, mu: np.ndarray, relative: bool = False, scores: bool = False):
        """The smallest distance of the proven tension intervals to the limits, (K,): > 0 proves
        the box inside. ``relative``: divided by ``max|μ_i|`` (closure, where only μ's
        direction counts). ``scores``: also ``(K, d)``, how much of the tightest tension's
        interval each axis costs, ``h_j ∂(Δ_i + |μ_i| (ρ_hi − 1))/∂h_j`` (the axis to bisect;
        a choice only, not part of the proof)."""
        fin = np.all(np.isfinite(mu), axis=1)
        mu = np.where(np.isfinite(mu), mu, 0.0)
        h, P = self.h, self.P
        Gmu = np.einsum("kjnm,km->kjn", self.G, mu)  # G_j μ, (K, d, n)
        PGmu = np.einsum("kmn,kjn->kmj", P, Gmu)  # (K, m, d)
        r0 = self.b - np.einsum("knm,km->kn", self.C, mu)
        turn = np.einsum("km,km->k", self.eps, np.abs(mu)) + self.db  # |Ε μ| + δb
        first = np.abs(np.einsum("kmn,kn->km", P, r0)) + np.einsum("kmj,kj->km", np.abs(PGmu), h)
        first = first + self.Pn * turn[:, None]
        z = np.linalg.norm(r0, axis=1) + np.einsum("kj,kj->k", h, np.linalg.norm(Gmu, axis=2))
        z = z + turn
        with np.errstate(invalid="ignore"):
            second = self.amp * z[:, None]
        scale = np.linalg.norm(self.b, axis=1) + np.einsum("km,km->k", np.abs(mu), self.Cn)
        delta = (first + second + ETA * self.Pn * scale[:, None]) * (1.0 + ETA) * _FACTOR
        mlo, mhi = mu - delta, mu + delta
        prods = np.stack([mlo * self.rlo, mlo * self.rhi, mhi * self.rlo, mhi * self.rhi])
        tlo, thi = prods.min(axis=0), prods.max(axis=0)
        # "Tension to first order" (module docstring): t_i = μ_i(p) ρ_i(p) with both first
        # orders summed before the absolute value
        with np.errstate(invalid="ignore"):
            lin_abs = np.einsum("kmj,kj->km", np.abs(PGmu), h) * (1.0 + ETA)
            a = -PGmu - (mu / self.ell)[:, :, None] * self.U.transpose(0, 2, 1)  # (K, m, d)
            rest = delta - lin_abs * _FACTOR  # |R_i|: what Δ_i holds beyond first order
            rlin = self.slen / self.ell  # |ρ_L| ≤ s_i/ℓ_i
            D = (
                np.einsum("kmj,kj->km", np.abs(a), h) * _FACTOR
                + np.maximum(rest, 0.0) * (1.0 + rlin + self.rho2)
                + np.abs(mu) * self.rho2
                + lin_abs * _FACTOR * (rlin + self.rho2)
            ) * (1.0 + ETA)
            tlo = np.maximum(tlo, mu - D)
            thi = np.minimum(thi, mu + D)
        with np.errstate(invalid="ignore"):
            gap = np.minimum(tlo - self.t_min[None], self.t_max[None] - thi)
        s = np.min(gap, axis=1)
        if relative:
            s = s / np.maximum(np.max(np.abs(mu), axis=1), 1e-300)
        ok = self.good & fin & np.all(np.isfinite(delta), axis=1)
        s = np.where(ok & np.isfinite(s), s, -np.inf)
        if not scores:
            return s
        K = len(s)
        crit = np.argmin(np.where(np.isfinite(gap), gap, -np.inf), axis=1)  # tightest tension
        k = np.arange(K)
        with np.errstate(invalid="ignore", divide="ignore"):
            deriv = (
                np.abs(a[k, crit])  # first order of t_i = μ_i ρ_i
                + self.amp[k, crit, None] * np.linalg.norm(Gmu, axis=2)  # amp · ∂z
                + (z * self.inv1e)[:, None] * self.PGP[k, :, crit]  # ∂rows · z/(1 − e)
                + (self.damp[k, crit] * z)[:, None] * self.spec  # ∂e
            )
        return s, np.where(np.isfinite(deriv), deriv * h, np.nan)


def _positive_arc(N: np.ndarray):
    """The angles a of the null plane where every ``λ_i(a) = N_0i cos a + N_1i sin a > 0``:
    ``(lo, hi, nonempty)``, each (K,). λ_i > 0 on the half-circle ``|a − φ_i| < π/2``,
    ``φ_i = atan2(N_1i, N_0i)``; relative to φ_0 the half-circles are centred at
    ``δ_i = φ_i − φ_0`` wrapped to (−π, π], and their intersection is
    ``(max δ − π/2, min δ + π/2)`` (no other copy of a half-circle meets φ_0's)."""
    phi = np.arctan2(N[:, 1], N[:, 0])  # (K, m)
    delta = np.angle(np.exp(1j * (phi - phi[:, :1])))
    lo = phi[:, 0] + np.max(delta, axis=1) - np.pi / 2
    hi = phi[:, 0] + np.min(delta, axis=1) + np.pi / 2
    return lo, hi, hi > lo


def _best_null_direction(pre: _Prepared, N: np.ndarray, angles: int = 32) -> np.ndarray:
    """Closure with a 2-dimensional null space: the unit null vector λ = N (cos a, sin a) of
    largest ``min_i (λ_i − Δ_i(λ))`` over ``angles`` directions, then as many again within a
    step of the best (Δ_i: the first-order term and the remainder of :meth:`_Prepared.slack`
    with r₀ = 0). Where the arc of positive λ (:func:`_positive_arc`) is known, the
    directions are spread over it instead: near a face of the workspace it is far narrower
    than a step of the circle. Only the choice of the certificate; :meth:`_Prepared.slack`
    proves."""
    h = pre.h
    GN = np.einsum("kjnm,kpm->kjpn", pre.G, N)  # (K, d, 2, n)
    PGN = np.einsum("kmn,kjpn->kjpm", pre.P, GN)  # (K, d, 2, m)
    G0, G1 = GN[:, :, 0], GN[:, :, 1]
    P0, P1 = PGN[:, :, 0], PGN[:, :, 1]
    amp = np.where(np.isfinite(pre.amp), pre.amp, 1e300)

    def score(a):
        c, s = np.cos(a)[:, None], np.sin(a)[:, None]
        lam = c * N[:, 0] + s * N[:, 1]
        c3, s3 = c[:, :, None], s[:, :, None]
        first = (h[:, :, None] * np.abs(c3 * P0 + s3 * P1)).sum(axis=1)
        z = (h * np.linalg.norm(c3 * G0 + s3 * G1, axis=2)).sum(axis=1)
        return np.min(lam - first - amp * z[:, None], axis=1), lam

    K = N.shape[0]
    best = np.full(K, -np.inf)
    arg = np.zeros(K)
    lo, hi, arc = _positive_arc(N)
    width = np.where(arc, hi - lo, 2.0 * np.pi)
    start = np.where(arc, lo, 0.0)
    step = width / angles
    for q in range(angles):
        a = start + (q + 0.5) * step
        sc, _ = score(a)
        better = sc > best
        best[better], arg[better] = sc[better], a[better]
    centre = arg.copy()
    for t in np.linspace(-1.0, 1.0, angles // 4 + 1):
        t = t * step
        a = centre + t
        sc, _ = score(a)
        better = sc > best
        best[better], arg[better] = sc[better], a[better]
    return score(arg)[1]


def tension_certificate(
    C0: np.ndarray,
    G: np.ndarray,
    ell: np.ndarray,
    half: np.ndarray,
    mu: np.ndarray,
    b: np.ndarray,
    t_min: np.ndarray,
    t_max: np.ndarray,
    min_length: float,
    search: int = SEARCH_STEPS,
    scores: bool = False,
    rot=None,
):
    """Which boxes the certificate proves inside (module docstring), shape (K,) bool; with
    ``scores`` also each axis's cost in the final certificate, (K, d) (:meth:`_Prepared.slack`;
    NaN where no certificate was computed), to choose the axis to bisect.

    Parameters
    ----------
    C0, G, ell : from :func:`affine_columns`
    half : ndarray, shape (K, d)
        Half-widths h_j.
    mu : ndarray, shape (K, m)
        The centre's solution μ, the search's start (not finite: the null vector nearest
        the all-ones direction for closure, no proof otherwise).
    b : ndarray, shape (n,) or (K, n)
        The required point in the centred normalised space.
    t_min, t_max : ndarray, shape (m,)
        Strict limits of the tensions (closure: 0 and ∞).
    min_length : float
    search : int
        Compass-search steps moving μ in the null space of W₀ where the start fails (any μ is
        a valid certificate: the search only looks for a better one); closure with a null
        plane first screens its directions, then takes at most :data:`CLOSURE_SEARCH_STEPS`.
    """
    _, n, m = C0.shape
    closure = not np.any(np.isfinite(t_max))
    mu = np.array(mu, dtype=float)
    args = (C0, G, ell, half, b, t_min, t_max, min_length)
    pre = _Prepared(*args, weights=_weights(mu, t_min, t_max), rot=rot)
    best, axis_cost = pre.slack(mu, closure, scores=True)
    todo = np.flatnonzero(~(best > 0) & pre.good)
    if not len(todo) or m <= n or (search <= 0 and not (closure and m - n == 2)):
        return (best > 0, axis_cost) if scores else best > 0
    sub = pre.take(todo)
    Q, _ = np.linalg.qr(sub.C.transpose(0, 2, 1), mode="complete")
    N = Q[:, :, n:].transpose(0, 2, 1)  # (k', m − n, m): a basis of the null space of W₀
    x = mu[todo]
    if closure and m - n == 2:  # the best direction of the null plane, screened
        x = _best_null_direction(sub, N)
        step = 0.05 * np.linalg.norm(x, axis=1)
        search = min(search, CLOSURE_SEARCH_STEPS)
    elif closure:  # start, where the QP failed, from the null vector nearest all ones
        bad = ~np.all(np.isfinite(x), axis=1)
        ones = np.einsum("kqm,kq->km", N, N.sum(axis=2))
        x[bad] = ones[bad]
        size = np.linalg.norm(x, axis=1)
        step = 0.5 * size
    else:
        bad = ~np.all(np.isfinite(x), axis=1)
        if m - n in (1, 2) and np.all(np.isfinite(t_max)):  # the QP's μ sits on a limit
            centred = tension_centres(x, N, t_min, t_max)
            x = np.where(np.isfinite(centred), centred, x)
            bad = ~np.all(np.isfinite(x), axis=1)
        x[bad] = 0.5 * (pre.t_min + pre.t_max)[None]  # a poor start; the search moves it
        step = np.full(len(todo), 0.25 * float(np.max(pre.t_max - pre.t_min)))
        step = np.where(bad, step, 0.05 * step)  # from the centre, a finer search
    sub_rot = None if rot is None else tuple(np.broadcast_to(r, (len(C0), *np.shape(r)[1:]))[todo]
                                             for r in rot)  # fmt: skip
    b_sub = b[todo] if np.ndim(b) == 2 else b  # per box (K, n) or one point (n,)
    sub = _Prepared(C0[todo], G[todo], ell[todo], half[todo], b_sub, t_min, t_max, min_length,
                    weights=_weights(x, t_min, t_max), rot=sub_rot)  # fmt: skip
    cur = sub.slack(x, closure)
    live = np.ones(len(todo), dtype=bool)
    dirs = [(q, sgn) for q in range(m - n) for sgn in (1.0, -1.0)]
    for _ in range(search):
        idx = np.flatnonzero(live)
        if not len(idx):
            break
        part = sub.take(idx)
        improved = np.zeros(len(idx), dtype=bool)
        for q, sgn in dirs:
            cand = x[idx] + (sgn * step[idx])[:, None] * N[idx, q]
            sc = part.slack(cand, closure)
            better = sc > cur[idx]
            if np.any(better):
                j = idx[better]
                x[j], cur[j] = cand[better], sc[better]
                improved |= better
        step[idx[~improved]] *= 0.5
        live[idx] = ~(cur[idx] > 0)
    out = best > 0
    out[todo] = cur > 0
    if not scores:
        return out
    axis_cost[todo] = sub.slack(x, closure, scores=True)[1]
    return out, axis_cost
