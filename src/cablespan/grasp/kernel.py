"""Compiled seed §IV force-closure test for grasps: the cone distance to ``W = ∪ G_i(U_i)``.

Reference: the seed paper, "A New Distance Algorithm and Its Application to General Force-Closure
Test" (Y. Zheng and C.-M. Chew), Section III (the distance iteration), Section
IV (the grasp wrench set (27)–(32)) and the closed-form support mappings (33)–(36). Equation
numbers below are the paper's.

This is the same algorithm, step for step and with the same tolerances, as the reference path
``grasp.force_closure`` → :func:`cablespan.cone.closure.closure_test` →
:func:`cablespan.cone_distance` on the support-mapping set :func:`cablespan.grasp.wrench_set`,
compiled with numba:

* the support of the union is the member with the largest ``h`` (Theorem 1a, (30)), first member
  on ties, each member by its linear image (Theorem 1b, (31)–(32)): ``h_{W_i}(r) = h_{U_i}(G_iᵀr)``
  and ``s_{W_i}(r) = G_i s_{U_i}(G_iᵀr)`` with ``h_{U_i}``/``s_{U_i}`` of FPC (33), PCwF (34),
  SFCl (35) and SFCe (36); when ``h_T = 0`` the point ``(1, μ, 0[, 0])`` of ``U_i``;
* support points are normalised to unit length; a generator is added by (8)–(12) with
  ``λ = |a − A_k w|²``, dropped by (17); the subproblem over ``A_{k+1}`` is Lawson–Hanson; one
  refinement step; a QR refresh when the orthogonality defect exceeds ``τ|r| + floor``; the best
  state is kept on a stall; the distance is ``|b − A_k c⁺|``, reported as exactly 0 when it is at
  most the rounding floor (:mod:`cablespan.cone.tolerances`);
* the verdict is Proposition 2 with the decision at half the simplex inradius ρ, as in
  :func:`cablespan.cone.closure.closure_test`.

For the verdict alone (``distances=False``) three shortcuts, each a proof (the verdict is the
reference's except within about 1e-6 of a friction threshold, where the reference can stall above
ρ/2 on a closed grasp while the one-query test proves closure; see :func:`_one_query`): the
**one-query test** (:func:`_one_query`: one cone distance, to ``−Σ â_i`` for a
basis of points of W, decided at half its proven margin σ; the targets run only when it cannot
decide), the **margin cut** (a target's iteration stops once its distance bound is below ρ/2) and
the **separation probe** (:func:`separation`: a direction with all of W strictly on its negative
side proves the grasp open, whatever the distances). ``scripts/bench_grasp.py`` times them.

Files, one idea each: :mod:`~cablespan.grasp.support` (packed contacts and the support
mapping of W), :mod:`~cablespan.grasp.steps` (the iteration's steps on the active cone),
:mod:`~cablespan.grasp.distance` (one target's distance), this module (the per-grasp test:
Proposition 2 over the targets, the one-query test) and :mod:`~cablespan.grasp.batch` (many
grasps in parallel). Only distances, iteration counts and the convergence flag are returned (no
active sets or coefficients); use the reference path for those. All five are compiled with
:data:`cablespan.grasp.support.JIT`, whose ``sources`` key numba's cache on every one of them
(:mod:`~cablespan.grasp.support` says why).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..cone import tolerances as tol
from ..cone.basis import pivoted_basis
from ..cone.closure import regular_simplex, simplex_inradius
from ..deprecation import renamed_attribute
from ..jit import njit
from .distance import CAP, CERTIFIED, SEPARATED, STALLED, UNPROVEN, target_distance
from .support import JIT, grasp_scale, pack_contacts

__all__ = [
    "ITERATION_CAP",
    "CompiledClosure",
    "force_closure_compiled",
    "grasp_closure",
    "prepare_targets",
]


@njit(**JIT)
def _basis(kinds, GT, mus, mss, n, prm, E, Q, R, piv, qv):
    """A well-conditioned basis of n unit points of ``W``, for the one-query test.

    Candidates, per contact, are points of ``U_i`` mapped by ``G_i`` and normalised: the normal
    force ``(1, 0, 0, 0)``; for friction the four edges ``(1, ±μ, 0, 0)``, ``(1, 0, ±μ, 0)``; for a
    soft finger also ``(1, 0, 0, ±μ_s)`` (all in U_i for PCwF (34), SFCl (35) and SFCe (36)). They
    span ``span W``: the edges span G_i's friction columns and, with the normal, the spin column.
    The basis is chosen by pivoted modified Gram–Schmidt (largest residual first), which keeps
    ``σ_min`` of the basis large; ``rank W < n`` is declared when the largest squared residual is
    at most ``GRAM_PIVOT``, the iteration's own test for "in the span".

    Writes ``q = −Σ â_i`` into ``qv`` and returns ``σ = 1/|R⁻¹|_F ≤ σ_min(A)`` (A = [â_1 … â_n]
    = QR), or 0.0 if ``rank W < n``. ``E`` (≥ 14m, n: the working copies, then the unit
    candidates kept from row ``E.shape[0] // 2`` on), ``Q``, ``R`` (n, n), ``piv`` (n) are scratch.

    σ is computed in floating point, a lower bound of σ_min up to a relative error of about
    ``cond(A)·u``: for an ill-conditioned basis it can exceed σ_min by far (seen: 5.5e-4 against
    5.5e-14). :func:`_one_query` uses it only when ``σ ≥ ρ/4``; an accurate σ that large means
    ``cond(A) ≤ |A|_F/σ ≤ 4√n/ρ`` (about 59 for n = 6, ρ = 1/6), where σ is exact to ~1e-14,
    while a spurious one would need pivoted Gram–Schmidt to keep every ``|R_ii| ≥ σ`` with
    σ_min tiny (possible only for Kahan-like matrices; 40,000 random bases never came within
    a factor 10 of the gate).
    """
    half = E.shape[0] // 2
    m = 0
    for i in range(kinds.shape[0]):
        kind = kinds[i]
        mu = mus[i]
        ncand = 1 if kind == 0 else (5 if kind == 1 else 7)
        for j in range(ncand):
            t2 = 0.0
            t3 = 0.0
            t4 = 0.0
            if j == 1:
                t2 = mu
            elif j == 2:
                t2 = -mu
            elif j == 3:
                t3 = mu
            elif j == 4:
                t3 = -mu
            elif j == 5:
                t4 = mss[i]
            elif j == 6:
                t4 = -mss[i]
            s = 0.0
            for d in range(n):
                x = GT[i, 0, d] + GT[i, 1, d] * t2 + GT[i, 2, d] * t3 + GT[i, 3, d] * t4
                E[half + m, d] = x
                s += x * x
            s = math.sqrt(s)
            if s > 0.0:
                for d in range(n):
                    E[half + m, d] /= s  # the unit candidate
                m += 1
    rows = np.arange(m)
    # the unit candidates are rows half… of E; rows 0… hold the working copies
    return pivoted_basis(E[half:], rows, m, n, prm[2], E[:half], Q, R, piv, qv)


@njit(**JIT)
def _one_query(kinds, GT, mus, mss, n, prm, cap, probe, C, M, P, QA, ws, keys, info):
    """The one-query force-closure test. Returns 1 closed, 0 open, −1 unsure.

    **Claim.** Let ``â_1 … â_n`` be linearly independent points of the closed convex cone
    ``K = co W``. Then ``K = R^n`` iff ``q = −Σ â_i ∈ K``.

    *Proof.* (⇐) Any ``x = Σ x_i â_i`` equals ``Σ (x_i + t) â_i + t q``, and with
    ``t ≥ max(0, −min x_i)`` every coefficient is ≥ 0, so ``x ∈ K``. (⇒) is trivial. ∎

    **The margin.** If ``K ≠ R^n``, its polar holds a unit ``y``; with ``s = −Aᵀy ≥ 0``
    (A = [â_1 … â_n], â_i ∈ K): ``d(q, K) ≥ y·q = Σ s_i ≥ |s| = |Aᵀy| ≥ σ_min(A)`` (Moreau). So
    ``d(q, K)`` is 0 or at least ``σ_min(A) ≥ σ = 1/|R⁻¹|_F`` (A = QR), and the test decides at
    ``σ/2`` exactly as Proposition 2 decides at ``ρ/2``: the iteration stops (closed) as soon as
    its upper bound ``|q − A_k c⁺|`` is below ``σ/2``, or (open) at a separating direction
    (:func:`separation`), at the half-space certificate ``d ≥ r̂·q ≥ σ/2``, at a polar start, or
    at a *clean* tolerance stop (``h ≤ τ|r| + floor``) with the best bound still ``≥ σ/2``. At a
    clean stop a closed ``K`` (``d = 0``) would have ``d_k ≤ (τ + floor/|r|)‖c*‖₁``
    (:mod:`cablespan.cone.tolerances`), so calling it open needs ``‖c*‖₁`` of order ``σ/(2τ)``, the
    same kind of bound as the simplex test's ``ρ/(2τ)``. A stop reached only through the state's
    defect is no such proof (the bound weakens to ``(τ + defect/|r|)‖c*‖₁``; a review found a
    truly closed grasp, μ = 1/√3 + 1.7e-7 on grasp (a), called open that way): it hands over.

    **When it is not used** (−1: the caller runs the simplex test): ``σ < ρ/4`` (a basis this
    ill-conditioned would make the query's margin much smaller than the simplex test's, and its
    open verdict the more delicate of the two; the factor is a choice, which the seed's grasps
    clear with σ/ρ = 0.71 and 0.57), an unproven stop (above), a stall above ``σ/2``, or the
    iteration cap. ``probe`` is the grasp's :func:`grasp_scale` (computed once by the caller);
    ``info`` receives ``(d_query, σ, iterations, status)``.

    **Against the reference.** Where the reference's verdict is a proof the two agree. Within
    about 1e-7 (relative) of a friction threshold the reference may stall above ρ/2 on a grasp
    that is closed, and call it open; the query's closed verdict (an upper bound below σ/2) is a
    proof, so there the compiled verdict is the right one and differs (seen: 120 of 1,040 cases
    on 40 random grasps within 1e-9…1e-5, relative, of the full test's own threshold in μ; none
    the other way, see tests/test_grasp_kernel.py).
    """
    E = np.empty((2 * 7 * kinds.shape[0], n))
    Qm = np.empty((n, n))
    R = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    qv = np.empty(n)
    sigma = _basis(kinds, GT, mus, mss, n, prm, E, Qm, R, piv, qv)
    info[0] = np.nan
    info[1] = sigma
    info[2] = 0.0
    info[3] = -1.0
    if sigma == 0.0:
        return 0  # rank W < n: no target set can be reached, K ≠ R^n
    if sigma < 0.25 * prm[3]:
        return -1
    half = 0.5 * sigma
    level = half * (1.0 + 1e-9) + 1e-12
    d, it, st = target_distance(
        kinds, GT, mus, mss, qv, prm, cap, True, level, half, probe, C, M, P, QA, ws, keys
    )
    info[0] = d
    info[2] = it
    info[3] = st
    if st == CAP or st == UNPROVEN:
        return -1
    if st == SEPARATED:
        return 0
    if d == 0.0 or d < half:
        return 1
    if st == STALLED:
        return -1
    return 0  # separated, certified, polar, or a clean tolerance stop with d ≥ σ/2


@njit(**JIT)
def grasp_closure(
    kinds, GT, mus, mss, T, prm, cap, early_exit, use_query, dist, iters, status, info
):
    """Proposition 2 over the targets ``T`` (rows); returns ``(closed, converged)``.

    ``dist``/``iters``/``status`` are filled per target (NaN / 0 / −1 for targets skipped). The
    verdict is the reference's: closed iff each distance is 0 or below ``ρ/2``. With
    ``early_exit`` (verdict only) each target's iteration stops as soon as its distance bound is
    below ``ρ/2`` (the margin cut) or a lower bound certifies ``d ≥ ρ/2`` (see
    :func:`target_distance`), and the targets stop at the first one outside. With ``use_query``
    too the one-query test (:func:`_one_query`) runs first; when it decides, every target is
    skipped. ``info`` receives the query's ``(d, σ, iterations, status)`` (NaN/−1 if not run).
    """
    n = T.shape[1]
    C = np.zeros((n + 2, n))
    P = np.zeros((n + 2, n))
    M = np.zeros((n + 2, n + 2))
    QA = np.zeros((n, n + 2))
    ws = np.zeros((12, n + 2))
    keys = np.zeros(n + 2, dtype=np.int64)
    half = 0.5 * prm[3]
    # the certificate must clear ρ/2 by more than the rounding of the bound itself
    level = half * (1.0 + 1e-9) + 1e-12
    cut = early_exit and half > 0.0
    below = half if cut else 0.0
    probe = grasp_scale(kinds, GT, mus, mss) if early_exit else 0.0
    for v in range(T.shape[0]):
        dist[v] = np.nan
        iters[v] = 0
        status[v] = -1
    for j in range(4):
        info[j] = np.nan
    info[3] = -1.0
    if early_exit and use_query:
        verdict = _one_query(kinds, GT, mus, mss, n, prm, cap, probe, C, M, P, QA, ws, keys, info)
        if verdict >= 0:
            return verdict == 1, True
    closed = True
    converged = True
    for v in range(T.shape[0]):
        d, it, st = target_distance(
            kinds, GT, mus, mss, T[v], prm, cap, cut, level, below, probe, C, M, P, QA, ws, keys
        )
        dist[v] = d
        iters[v] = it
        status[v] = st
        if st == CAP:
            converged = False
        if st == CERTIFIED or st == SEPARATED or not (d == 0.0 or d < half):
            closed = False
            if early_exit:
                break
    return closed, converged


_STATUS_NAMES = (
    "tolerance",
    "interior",
    "polar",
    "origin",
    "stalled",
    "iteration-cap",
    "certified",
    "passed",
    "separated",
    "unproven",
)


@dataclass(frozen=True)
class CompiledClosure:
    """Outcome of :func:`force_closure_compiled` (the fields of :class:`~cablespan.ClosureResult`
    that the compiled test computes).

    Attributes
    ----------
    closed : bool
        Proposition 2, decided at half the margin ρ (as
        :func:`cablespan.cone.closure.closure_test`).
    distances : ndarray, shape (k,)
        ``d(w_v, co W)`` per target; NaN for targets skipped after an early exit.
    iterations : ndarray of int, shape (k,)
        Outer iterations per target (0 for skipped targets).
    converged : bool
        False if any computed target stopped at the iteration cap.
    status_codes : ndarray of int, shape (k,)
        The stop reason per target as a code (−1 for a skipped target); see :attr:`statuses`.
    decision_margin : float
        ρ, the inradius of the targets' simplex (``margin``: its deprecated alias).
    decided_by : {"simplex", "one-query"}
        Which test gave the verdict: Proposition 2 over the targets, or the one-query test
        (:func:`_one_query`; then every target is ``"skipped"``).
    query : tuple of float
        The one-query test's ``(distance bound, margin σ, iterations, status code)``; NaN (and
        status −1) when it did not run (``distances=True`` or ``one_query=False``).
    """

    closed: bool
    distances: np.ndarray
    iterations: np.ndarray
    converged: bool
    status_codes: np.ndarray
    decision_margin: float = 0.0
    decided_by: str = "simplex"
    query: tuple[float, float, float, float] = (math.nan, math.nan, math.nan, -1.0)

    margin = renamed_attribute("decision_margin")

    @property
    def statuses(self) -> tuple[str, ...]:
        """The stop reason per target, as ``ConeDistance.status`` (``"skipped"`` after an early
        exit or a one-query verdict; ``"certified"`` when the early exit's half-space bound
        decided it; ``"passed"`` when the margin cut stopped it below ρ/2)."""
        return tuple("skipped" if s < 0 else _STATUS_NAMES[s] for s in self.status_codes)


_DEFAULT_TARGETS = regular_simplex(6)
_PREPARED: dict[bytes, tuple[np.ndarray, float, np.ndarray]] = {}


def prepare_targets(targets: Any) -> tuple[np.ndarray, float, np.ndarray]:
    """``(T, ρ, params)`` for the targets, memoised (ρ costs seven 6×6 solves)."""
    T = _DEFAULT_TARGETS if targets is None else np.asarray(targets, dtype=float)
    if T.ndim != 2 or T.shape[1] != 6 or T.shape[0] < 7:
        raise ValueError(f"targets: expected an array of shape (k ≥ 7, 6), got shape {T.shape}")
    key = T.tobytes() + bytes(T.shape[0])
    hit = _PREPARED.get(key)
    if hit is not None:
        return hit
    if not np.all(np.isfinite(T)):
        raise ValueError("targets: expected finite numbers")
    T = np.ascontiguousarray(T)
    rho = simplex_inradius(T)
    prm = np.array(
        [tol.ANGLE, tol.ROUNDING * tol.UNIT_ROUNDOFF, tol.GRAM_PIVOT, rho], dtype=np.float64
    )
    if len(_PREPARED) < 64:
        _PREPARED[key] = (T, rho, prm)
    return T, rho, prm


ITERATION_CAP = tol.ITERATION_CAP_PER_DIM * 6 + tol.ITERATION_CAP_BASE


def force_closure_compiled(
    contacts: Any, targets: Any = None, distances: bool = True, one_query: bool = True
) -> CompiledClosure:
    """Seed Proposition 2 for a grasp, compiled: the algorithm, tolerances and (with
    ``distances=True``) verdicts of :func:`cablespan.grasp.force_closure` (``method="reference"``).

    Parameters
    ----------
    contacts : sequence of Contact, a Grasp, or the tuple returned by :func:`pack_contacts`
    targets : array_like, shape (k ≥ 7, 6), optional
        Default ``regular_simplex(6)``.
    distances : bool
        True (default): all k distances. False: the verdict only — each target stops once its
        distance bound is below ρ/2 (the margin cut) and the targets stop at the first one found
        outside the cone (later distances are NaN).
    one_query : bool
        With ``distances=False``: try the one-query test first (:func:`_one_query`: one cone
        distance instead of k; it hands over to the targets when its margin is below ρ/4 or it
        cannot decide; its closed verdict is a proof, also near a friction threshold where the
        targets may stall). Ignored when ``distances=True``.

    Returns
    -------
    CompiledClosure
    """
    if isinstance(contacts, tuple) and len(contacts) == 4 and isinstance(contacts[0], np.ndarray):
        kinds, GT, mus, mss = contacts
    else:
        kinds, GT, mus, mss = pack_contacts(contacts)
    T, rho, prm = prepare_targets(targets)
    k = T.shape[0]
    dist = np.empty(k)
    iters = np.empty(k, dtype=np.int64)
    status = np.empty(k, dtype=np.int64)
    info = np.empty(4)
    closed, converged = grasp_closure(
        kinds, GT, mus, mss, T, prm, ITERATION_CAP, not distances, one_query, dist, iters,
        status, info,
    )  # fmt: skip
    return CompiledClosure(
        closed=bool(closed),
        distances=dist,
        iterations=iters,
        converged=bool(converged),
        status_codes=status,
        decision_margin=rho,
        decided_by="one-query" if status[0] < 0 else "simplex",
        query=(float(info[0]), float(info[1]), float(info[2]), float(info[3])),
    )
