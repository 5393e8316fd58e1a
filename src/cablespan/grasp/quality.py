"""The Ferrari–Canny ε-quality of a grasp, on the seed's exact friction cones and soft fingers.

**Definition** (Ferrari & Canny, "Planning optimal grasps", ICRA 1992): the grasp's quality is
the radius ε of the largest ball about the origin inside the set K of wrenches the contacts can
exert with a unit budget of normal force,

``L1``  (the sum of the normal forces ≤ 1): ``K₁ = co(∪ᵢ Wᵢ)``, the convex hull of the
        primitive contact wrench sets ``Wᵢ = Gᵢ(Uᵢ)`` (seed (27)–(29), unit normal force);
        support function ``h₁(u) = maxᵢ h_{Wᵢ}(u)``;
``Linf`` (every normal force ≤ 1): ``K∞ = ⊕ᵢ co({0} ∪ Wᵢ)``, the Minkowski sum;
        ``h∞(u) = Σᵢ max(0, h_{Wᵢ}(u))``.

Both sets are convex and compact, so ``ε = min_{|u|=1} h(u)`` when the origin is interior
(the grasp is force-closure), and ε = 0 otherwise (Ferrari and Canny's convention). The wrenches
are those of the closure test: **in the normalised wrench space**, moment rows divided by the
grasp's moment length L (the largest ``|qᵢ|``, :func:`cablespan.grasp.contacts.moment_length`),
so ε does not depend on the unit of length. The friction cones and soft-finger sets are the
seed's exact support mappings (33)–(36) — never linearised.

**Method: an expanding polytope with a bracket.** P is the convex hull of support points of K
(points of K, so P ⊂ K), its facets ``{x : c_f·x ≤ d_f}`` (unit outward normals) computed by
qhull (:class:`scipy.spatial.ConvexHull`, rebuilt from P's vertices and the new points each
round), started from the supports at ±e_k and 4·6 fixed random directions. Each query u adds
the support point of *every* contact (L1) or the support point and its one-contact toggles
(Linf), all points of K. While the origin is not inside P, the facet with the smallest
``d_f < 0`` gives a direction c; if ``h(c) ≤ 0`` then K ⊂ {c·x ≤ 0} and the grasp is proven not
force-closure (ε = 0, c returned). Once the origin is inside P, every round has

    L = min_f d_f  ≤  ε  ≤  U = min_{queried u} h(u),

because P ⊂ K gives ``min_{|u|=1} h_P(u) = L ≤ ε`` and ε ≤ h(u) for any unit u by
definition. The ``batch`` nearest facets are refined: their normals are queried
(``U ← min(U, h(c))``) and the support points beyond them added. The iteration stops when
``U − L ≤ rtol·U`` (default 1e-6): the value returned is U with its direction (an attained
support value, ``h(u) = U``) and ``lower`` = L, so ε ∈ [lower, value]; ``converged`` says so.

**Known limits.** U is exact (a support value of the exact sets). L is exact only as far as
qhull's facets are: the inner polytope's points cluster near the touching point as the bracket
closes, qhull then merges near-coplanar facets (option ``Q12``) or, failing that, joggles the
points (``QJ``, ~1e-11 of the scale or more), and its facet offsets can then exceed the true
ones. A lower bound above U is caught (``converged=False``, ``lower = value``), but a slightly
high L below U is not. For curved cones the bracket closes slowly (each round a qhull rebuild in
R^6); ``max_steps`` (default 40) caps the rounds, and ``converged=False`` reports the bracket
reached. The seed's symmetric gold-ingot grasps are the hard case (many coplanar points).

The test truth is qhull over finely linearised cones from both sides: inscribed polygons (a
subset of K, ε below) and circumscribed ones (a superset, ε above) bracket the exact value.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .contacts import Grasp, contact_list, moment_length

__all__ = ["NORMS", "EpsilonQuality", "epsilon_of_sets", "epsilon_quality"]

#: The norms of :func:`epsilon_quality`.
NORMS = ("L1", "Linf")

#: Relative (to the largest support point) distance beyond a facet that makes it visible.
_VISIBLE = 1e-13


@dataclass(frozen=True)
class EpsilonQuality:
    """The ε-quality of a grasp (module docstring).

    Attributes
    ----------
    value : float
        ε: the upper end of the proven bracket, ``h(direction)``; 0 if not force-closure.
    direction : ndarray, shape (6,)
        A unit wrench direction u with ``h(u) = value`` (where the ball touches the boundary of
        K), in the normalised wrench space; for a grasp proven not closed, a direction with
        ``h(u) ≤ 0`` (every wrench of K has ``u·w ≤ 0``).
    lower : float
        Proven lower bound: ε ∈ [lower, value].
    norm : {"L1", "Linf"}
    closed : bool
        The origin is inside K (force-closure), as proven by the iteration.
    converged : bool
        ``value − lower ≤ rtol·value`` was reached (False: the step cap stopped it).
    steps : int
        Support queries made after the initial simplex.
    moment_length : float
        L (m): the moment rows were divided by it.
    """

    value: float
    direction: np.ndarray
    lower: float
    norm: str
    closed: bool
    converged: bool
    steps: int
    moment_length: float

    def __float__(self) -> float:
        return float(self.value)


class _Support:
    """h of K₁ or K∞ and the points of K it yields, from the member sets' support mappings.

    ``points(u)`` returns, besides ``h(u)``, several points of K found on the way (each a point
    of K, so each may join the inner polytope): for L1 the support point of *every* contact
    (``s_{Wᵢ}(u) ∈ Wᵢ ⊂ K₁``), for Linf the support point ``Σ_{hᵢ>0} sᵢ`` and the sums with one
    contact toggled (any sum of points of ``co({0} ∪ Wᵢ)`` is in K∞). A facet of K spanned by
    several contacts is then found from one query near its normal.
    """

    def __init__(self, sets, norm):
        self.sets = list(sets)
        self.linf = norm == "Linf"

    def __call__(self, u):
        hs, xs = [], []
        for s in self.sets:
            hi, si, _ = s.support(u)
            hs.append(float(hi))
            xs.append(np.asarray(si, dtype=float))
        hs = np.array(hs)
        X = np.array(xs)
        if not self.linf:
            return float(hs.max()), X
        on = hs > 0.0
        total = X[on].sum(axis=0) if on.any() else np.zeros(u.shape[0])
        toggled = total[None, :] + np.where(on[:, None], -X, X)
        return float(hs[on].sum()), np.vstack([total[None, :], toggled])


def _hull(points):
    """qhull's hull of the points (scipy.spatial.ConvexHull, default options)."""
    try:
        from scipy.spatial import ConvexHull, QhullError
    except ImportError:  # pragma: no cover - scipy is in the quality and dev extras
        raise ImportError(
            "epsilon_quality needs scipy (qhull keeps the inner polytope): "
            "pip install 'cablespan[quality]'"
        ) from None
    try:
        return ConvexHull(points, qhull_options="Qx Q12")
    except QhullError:  # near-coplanar points: joggled (perturbed by ~1e-11 of the scale)
        return ConvexHull(points, qhull_options="QJ")


def epsilon_of_sets(
    sets, norm: str = "L1", *, rtol: float = 1e-6, max_steps: int = 40, batch: int = 4
) -> EpsilonQuality:
    """ε-quality of ``K₁ = co(∪ sets)`` or ``K∞ = ⊕ co({0} ∪ set)`` (module docstring).

    Parameters
    ----------
    sets : sequence of SupportSet
        The contact wrench sets (``support(u) -> (h, point, label)``), all of one dimension d.
    norm : {"L1", "Linf"}
    rtol : float
        Stop when ``value − lower ≤ rtol·value``.
    max_steps : int
        Refinement rounds before giving up (``converged=False``).
    batch : int
        Facets refined per round (the nearest ones).
    """
    try:
        from scipy.spatial import QhullError
    except ImportError:  # pragma: no cover - scipy is in the quality and dev extras
        raise ImportError(
            "epsilon_quality needs scipy (qhull keeps the inner polytope): "
            "pip install 'cablespan[quality]'"
        ) from None

    if norm not in NORMS:
        raise ValueError(f"norm: expected one of {', '.join(NORMS)}, got {norm!r}")
    sets = list(sets)
    if not sets:
        raise ValueError("sets: expected at least one contact wrench set, got none")
    d = sets[0].dim
    h = _Support(sets, norm)

    def result(value, direction, lower, closed, converged, steps):
        return EpsilonQuality(
            value=float(value),
            direction=np.asarray(direction, dtype=float),
            lower=float(lower),
            norm=norm,
            closed=closed,
            converged=converged,
            steps=steps,
            moment_length=1.0,
        )

    rng = np.random.default_rng(0)
    dirs = np.vstack([np.eye(d), -np.eye(d), rng.normal(size=(4 * d, d))])
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    U, u_best = np.inf, dirs[0]
    pts = []
    for u in dirs:
        hu, X = h(u)
        if hu < U:
            U, u_best = hu, u.copy()
        if hu <= 0.0:  # K ⊂ {u·x ≤ 0}
            return result(0.0, u, 0.0, False, True, 0)
        pts.append(X)
    P = np.unique(np.vstack(pts), axis=0)  # FPC contacts give the same point every time
    scale = float(np.max(np.linalg.norm(P, axis=1)))
    try:
        hull = _hull(P)
    except QhullError:  # flat: K has no interior
        return result(0.0, u_best, 0.0, False, True, 0)
    lower = -np.inf
    if True:
        for step in range(1, max_steps + 1):
            C = hull.equations[:, :d]
            D = -hull.equations[:, d]  # facet k: C[k]·x ≤ D[k], |C[k]| = 1
            order = np.argsort(D)
            d_min = float(D[order[0]])
            if d_min > 0.0:
                lower = max(lower, d_min)
                if lower > U:  # qhull's facets are off by more than the bracket: unproven
                    return result(U, u_best, U, True, False, step)
                if U - lower <= rtol * U:
                    return result(U, u_best, lower, True, True, step)
            new = []
            seen = 0
            for f in order:
                if seen >= batch or (seen and D[f] >= U):
                    break
                c = C[f]
                hc, X = h(c)
                if hc < U:
                    U, u_best = hc, c.copy()
                if d_min <= 0.0 and hc <= 0.0:
                    return result(0.0, c, 0.0, False, True, step)  # K ⊂ {c·x ≤ 0}
                beyond = X @ c - D[f] > _VISIBLE * scale
                if beyond.any():
                    new.append(X[beyond])
                seen += 1
            if not new:  # the nearest facets are facets of K at working precision
                if d_min > 0.0:
                    return result(
                        U,
                        u_best,
                        max(lower, U if U - d_min <= rtol * U else d_min),
                        True,
                        True,
                        step,
                    )
                return result(0.0, u_best, 0.0, False, True, step)  # origin on the boundary
            try:
                hull = _hull(np.vstack([hull.points[hull.vertices], *new]))
            except QhullError:  # the new points are within qhull's precision of the hull
                break
        else:
            step = max_steps
    closed = lower > 0.0
    return result(U if closed else 0.0, u_best, min(max(lower, 0.0), U), closed, False, step)


def epsilon_quality(
    grasp: Grasp | Any, norm: str = "L1", *, rtol: float = 1e-6, max_steps: int = 40
) -> EpsilonQuality:
    """The Ferrari–Canny ε-quality of a grasp on the exact cones, as a bracket (module docstring).

    Parameters
    ----------
    grasp : Grasp or sequence of Contact
    norm : {"L1", "Linf"}
        ``"L1"``: the convex hull of the contact wrench sets (a unit sum of normal forces);
        ``"Linf"``: their Minkowski sum (every normal force ≤ 1).
    rtol : float
        Relative width of the proven bracket at which the iteration stops.
    max_steps : int
        Cap on the support queries.

    Returns
    -------
    EpsilonQuality
        ``value`` (ε, 0 if not force-closure) and ``direction`` (the unit wrench where the ball
        touches the boundary), in the normalised wrench space (moments divided by L =
        ``moment_length``); ``lower``: ε is proven to lie in ``[lower, value]``.
    """
    contacts = contact_list(grasp)
    L = moment_length([c.position for c in contacts], [c.mu_spin or 0.0 for c in contacts])
    res = epsilon_of_sets(
        [c.scaled_wrench_set(L) for c in contacts], norm, rtol=rtol, max_steps=max_steps
    )
    return EpsilonQuality(
        value=res.value,
        direction=res.direction,
        lower=res.lower,
        norm=res.norm,
        closed=res.closed,
        converged=res.converged,
        steps=res.steps,
        moment_length=float(L),
    )
