"""The Ferrari–Canny ε-quality of a grasp, exact, on the seed's friction cones and soft fingers.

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
so ε does not depend on the unit of length. The friction cones and soft-finger sets enter only
through the seed's exact support mappings (33)–(36): nothing is linearised, no direction sampled.

**Method: an expanding inner polytope with a proven bracket** (the expanding-polytope idea of
GJK/EPA, van den Bergen 2001, run on the exact support mappings). P is the convex hull of points
of K (support points ``s(u) ∈ K``), its boundary triangulated into simplices by qhull; for each
simplex f a unit normal ``c_f`` and ``d_f = min over the vertices v of f of c_f·v``. While P
does not contain the origin (some ``d_f ≤ 0``), the facet with the smallest ``d_f`` gives a
direction c, and ``h(c) ≤ atol`` proves ``K ⊂ {c·x ≤ atol}``: not force-closure (ε = 0, c
returned). Once it does, every round has

    L = min_f d_f  ≤  ε  ≤  U = min_{queried u} h(u).

*Lower bound.* Every point y of a simplex f has ``|y| ≥ c_f·y ≥ d_f`` (for any unit ``c_f``, so
rounding in the normal cannot break it). The simplices form a closed surface S ⊂ P around the
origin; a ball about the origin of radius below ``dist(0, S) ≥ L`` meets no simplex and
contains the origin, so it lies in the region S encloses, which is in ``co S ⊂ P ⊂ K``. So
``L ≤ r(P) ≤ r(K) = ε``; the largest L of all rounds is kept (P only grows). *Upper bound.*
``ε ≤ h(u)`` for every unit u by the definition; each query is an exact support value.

*Iteration.* Each round queries the normals of the ``batch`` nearest facets (those below U);
the support points beyond them (for L1 the support point of every contact in that direction,
for Linf the sum and its one-contact toggles, all points of K) join P and qhull rebuilds its
boundary. It stops when ``U − L ≤ rtol·U + atol`` (``atol = 1e-11·R``, R the largest support
point of the start; ``converged=True``). *Termination:* if the nearest facet's query has
``h(c) − d_f ≤ rtol·U + atol`` the bracket is closed (``U ≤ h(c)``); otherwise its support point
lies more than that beyond the facet, hence at that distance from P, and the points so added
are pairwise farther apart than ``rtol·ε`` in the compact K, so there are finitely many (a
packing bound). In practice ``max_steps`` (support queries) caps the work, and
``converged=False`` reports the bracket reached.

*Degeneracy, without joggling.* qhull runs with ``Qx Q12`` and never ``QJ`` (which moves points
outwards, off K, so that its facets no longer bound ε from below). The points of one contact's
friction circle lie in one 2-plane (a soft finger's in a 3-plane), so P has many exactly
coplanar points, and qhull then often fails ("wide merge", "twisted facet"). It is then run on
the points moved *inwards*, each towards the centroid z of the start by a fraction in
``[δ/2, δ]``, ``δ = 1e-9``: convex combinations of points of K, so still points of K and the
bound still holds, but no longer coplanar. This costs the lower bound at most ``δ·max|x − z|``.
Where qhull's merged facets leave a simplex with a vertex below qhull's facet plane, the
simplex's own plane is used when it gives the larger ``d_f``. A flat start (the support points
span less than R^d) queries the normals of their affine hull until K is proven flat
(``h(v) + h(−v) ≤ atol``: no interior, ε = 0) or the points span R^d.

The value returned is U with its direction (an attained support value, ``h(direction) =
value``: the unit wrench where the largest ball touches the boundary of K) and ``lower = L``.

*Cost.* Frictionless grasps (polytopes) take milliseconds (L1) to a few tenths of a second
(Linf). Curved cones converge slowly: each round is a qhull rebuild in R^6 over a growing point
set; the seed's grasp (b) takes about 20 s (L1) and 60 s (Linf) to ``rtol = 1e-9`` on the
development machine, 7 s and 35 s to ``rtol = 1e-6``.

*Why not a smooth local refinement.* Minimising h over the sphere locally (after the polytope)
improves U only: it proves no lower bound (h is convex on R^d but not on the sphere, which may
hold several local minima, e.g. the mirror images of a symmetric grasp), and h is not smooth at
the minimiser (for L1 a maximum of several active ``h_{Wᵢ}``), where gradient methods stall.

The test truth is qhull: exactly on polytopes (frictionless contacts), and on finely
linearised cones from both sides, inscribed polygons (a subset of K, ε below) and circumscribed
ones (a superset, ε above), which bracket the exact value (``scripts/epsilon_crosscheck.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .contacts import Grasp, contact_list, moment_length

__all__ = ["NORMS", "EpsilonQuality", "epsilon_of_sets", "epsilon_quality"]

#: The norms of :func:`epsilon_quality`.
NORMS = ("L1", "Linf")

#: A point is beyond a facet when farther than this (relative to the set's size R) past it.
_VISIBLE = 1e-12
#: Every point of the inner polytope is moved towards its centroid by a fraction in [δ/2, δ]:
#: still a point of K, but no longer exactly coplanar with the other points of its contact's
#: circle (a 2-plane), which qhull cannot triangulate without perturbing the input outwards.
_INWARD = 1e-9
#: The absolute floor of the bracket (relative to R): the rounding of the facet offsets.
_ATOL = 1e-11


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
        ``h(u) ≤ atol`` (every wrench of K has ``u·w ≤ atol``, ``atol = 1e-11·R``).
    lower : float
        Proven lower bound: ε ∈ [lower, value].
    norm : {"L1", "Linf"}
    closed : bool
        The origin is inside K (force-closure), as proven by the iteration.
    converged : bool
        ``value − lower ≤ rtol·value + atol`` was reached (False: the step cap stopped it).
    steps : int
        Support queries made.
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

    ``__call__(u)`` returns ``h(u)`` and several points of K found on the way (each may join the
    inner polytope), the support point first: for L1 the support point of *every* contact
    (``s_{Wᵢ}(u) ∈ Wᵢ ⊂ K₁``), for Linf the support point ``Σ_{hᵢ>0} sᵢ`` and the sums with one
    contact toggled (any sum of points of ``co({0} ∪ Wᵢ)`` is in K∞). A facet of K spanned by
    several contacts is then found from one query near its normal.
    """

    def __init__(self, sets, norm):
        self.sets = list(sets)
        self.linf = norm == "Linf"
        self.queries = 0

    def __call__(self, u):
        self.queries += 1
        hs, xs = [], []
        for s in self.sets:
            hi, si, _ = s.support(u)
            hs.append(float(hi))
            xs.append(np.asarray(si, dtype=float))
        hs = np.array(hs)
        X = np.array(xs)
        if not self.linf:
            order = np.argsort(-hs)
            return float(hs[order[0]]), X[order]
        on = hs > 0.0
        total = X[on].sum(axis=0) if on.any() else np.zeros(u.shape[0])
        toggled = total[None, :] + np.where(on[:, None], -X, X)
        return float(hs[on].sum()), np.vstack([total[None, :], toggled])


class _InnerPolytope:
    """The inner polytope P: points of K, its boundary triangulated by qhull.

    :class:`scipy.spatial.ConvexHull` with options ``Qx Q12`` and never ``QJ``: qhull merges
    facets that are coplanar to its precision (the points of one contact's circle or disk lie in
    a 2- or 3-plane, so such facets are common; ``Q12`` lets it merge wide ones rather than fail)
    and triangulates them (``Qt``, which scipy always adds); nothing is perturbed. For each
    simplex f of the triangulation and any unit vector c, every point y of the simplex has
    ``|y| ≥ c·y ≥ min over its vertices v of c·v``; ``D[f]`` is that bound for the better of two
    normals, qhull's facet normal and the simplex's own (the null vector of its edges; they differ
    where qhull merged a wide facet), and ``C[f]`` that normal. ``min D`` bounds the distance
    from the origin to the boundary surface from below, whatever the rounding in either normal
    (module docstring). If qhull fails on the points as they are, it runs (from then on) on the
    points moved inwards (``raw − shift·(raw − z)``, module docstring: *Degeneracy*).
    """

    def __init__(self, points):
        self.raw = np.asarray(points, dtype=float)
        self.z = self.raw.mean(axis=0)  # in P, so in K
        self.shift = np.random.default_rng(1).uniform(0.5, 1.0, size=len(self.raw)) * _INWARD
        self.seen = {x.tobytes() for x in self.raw}
        self.shifted = False
        self._build()

    def _build(self):
        from scipy.spatial import QhullError

        try:  # the points as they are; if qhull cannot, moved inwards (still points of K)
            if self.shifted:
                raise QhullError("shifted")
            hull = _qhull(self.raw)
        except QhullError:
            self.shifted = True
            hull = _qhull(self.raw - self.shift[:, None] * (self.raw - self.z))
        C = hull.equations[:, :-1].copy()
        V = hull.points[hull.simplices]  # (f, d, d)
        D = np.min(np.einsum("fj,fij->fi", C, V), axis=1)
        # simplices with a vertex below qhull's lowest facet: their own planes
        low = np.flatnonzero(D < np.min(-hull.equations[:, -1]))
        if len(low):
            Vl = V[low]
            own = np.linalg.svd(Vl[:, 1:] - Vl[:, :1])[2][:, -1]
            own[np.einsum("fj,fj->f", own, C[low]) < 0.0] *= -1.0
            Dl = np.min(np.einsum("fj,fij->fi", own, Vl), axis=1)
            better = Dl > D[low]
            C[low[better]] = own[better]
            D[low[better]] = Dl[better]
        self.C, self.D = C, D
        keep = hull.vertices  # interior and coplanar points leave
        self.raw, self.shift = self.raw[keep], self.shift[keep]

    def add(self, new) -> bool:
        """Add the points not yet in P's list; False if there were none."""
        new = [x for x in np.asarray(new, dtype=float) if x.tobytes() not in self.seen]
        if not new:
            return False
        self.seen.update(x.tobytes() for x in new)
        shift = np.random.default_rng(len(self.seen)).uniform(0.5, 1.0, size=len(new)) * _INWARD
        self.raw = np.vstack([self.raw, new])
        self.shift = np.concatenate([self.shift, shift])
        self._build()
        return True


def _qhull(points):
    try:
        from scipy.spatial import ConvexHull
    except ImportError:  # pragma: no cover - scipy is in the quality and dev extras
        raise ImportError(
            "epsilon_quality needs scipy (qhull triangulates the inner polytope): "
            "pip install 'cablespan[quality]'"
        ) from None
    return ConvexHull(points, qhull_options="Qx Q12")


def _start(h, d, rng):
    """The starting cloud (supports at ±e_k and 4d seeded random directions) and a simplex of it.

    Returns ``(simplex, cloud, best, flat, scale)``: d + 1 affinely independent points of K (None
    if K is flat), the points found, the best query ``(h, u)``, the direction proving K flat
    (None otherwise) and R, the largest norm of the points found.
    """
    dirs = np.vstack([np.eye(d), -np.eye(d), rng.normal(size=(4 * d, d))])
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    best = (np.inf, dirs[0])
    pts = []
    for u in dirs:
        hu, X = h(u)
        if hu < best[0]:
            best = (hu, u.copy())
        pts.append(X)
    cloud = np.unique(np.vstack(pts), axis=0)
    scale = float(np.max(np.linalg.norm(cloud, axis=1)))
    if not scale > 0.0:  # K = {0}
        return None, cloud, best, dirs[0], scale
    for _ in range(d + 1):
        p0 = cloud[int(np.argmax(np.linalg.norm(cloud - cloud.mean(axis=0), axis=1)))]
        chosen, Q = [p0], np.zeros((0, d))
        for _k in range(d):
            R = cloud - p0
            R = R - (R @ Q.T) @ Q
            norms = np.linalg.norm(R, axis=1)
            i = int(np.argmax(norms))
            if norms[i] <= 1e-9 * scale:
                break
            chosen.append(cloud[i])
            Q = np.vstack([Q, R[i] / norms[i]])
        if len(chosen) == d + 1:
            return np.array(chosen), cloud, best, None, scale
        # the points span less than R^d: query a normal of their affine hull, both ways
        v = np.linalg.svd(np.vstack([Q, np.zeros((1, d))]))[2][-1]
        hp, Xp = h(v)
        hm, Xm = h(-v)
        for hv, uv in ((hp, v), (hm, -v)):
            if hv < best[0]:
                best = (hv, uv.copy())
        if hp + hm <= _ATOL * scale:  # K lies in the hyperplane v·x = const: no interior
            return None, cloud, best, v if hp <= hm else -v, scale
        cloud = np.unique(np.vstack([cloud, Xp, Xm]), axis=0)
    return None, cloud, best, best[1], scale  # pragma: no cover - d + 1 rounds always suffice


def epsilon_of_sets(
    sets, norm: str = "L1", *, rtol: float = 1e-9, max_steps: int = 2000, batch: int = 16
) -> EpsilonQuality:
    """ε-quality of ``K₁ = co(∪ sets)`` or ``K∞ = ⊕ co({0} ∪ set)`` (module docstring).

    Parameters
    ----------
    sets : sequence of SupportSet
        The contact wrench sets (``support(u) -> (h, point, label)``), all of one dimension d.
    norm : {"L1", "Linf"}
    rtol : float
        Stop when ``value − lower ≤ rtol·value + atol`` (``atol = 1e-11·R``).
    max_steps : int
        Support queries before giving up (``converged=False``, the bracket reached).
    batch : int
        Facets refined per qhull rebuild (the nearest ones, while below U).
    """
    if norm not in NORMS:
        raise ValueError(f"norm: expected one of {', '.join(NORMS)}, got {norm!r}")
    sets = list(sets)
    if not sets:
        raise ValueError("sets: expected at least one contact wrench set, got none")
    if not (np.isfinite(rtol) and rtol >= 0.0):
        raise ValueError(f"rtol: expected a number ≥ 0, got {rtol!r}")
    d = sets[0].dim
    h = _Support(sets, norm)

    def result(value, direction, lower, closed, converged):
        return EpsilonQuality(
            value=float(value),
            direction=np.asarray(direction, dtype=float),
            lower=float(lower),
            norm=norm,
            closed=closed,
            converged=converged,
            steps=h.queries,
            moment_length=1.0,
        )

    simplex, cloud, (U, u_best), flat, scale = _start(h, d, np.random.default_rng(0))
    if simplex is None:
        return result(0.0, flat, 0.0, False, True)
    atol = _ATOL * scale
    if U <= atol:  # K ⊂ {u·x ≤ atol}: the origin is not interior (at working precision)
        return result(0.0, u_best, 0.0, False, True)
    from scipy.spatial import QhullError

    try:
        P = _InnerPolytope(cloud)
    except QhullError:  # pragma: no cover - the start holds a nondegenerate simplex
        return result(0.0, u_best, 0.0, False, False)
    lower = 0.0
    while True:
        L = float(np.min(P.D))
        lower = max(lower, L)  # each round's bound holds (P only grows)
        if lower > 0.0 and U - lower <= rtol * U + atol:
            return result(U, u_best, min(lower, U), True, True)
        if h.queries >= max_steps:
            break
        new = []
        for k, f in enumerate(np.argsort(P.D)[:batch]):
            if k and P.D[f] > U - rtol * U - atol:
                break
            c = P.C[f]
            hc, X = h(c)
            if hc < U:
                U, u_best = hc, c.copy()
            if L <= 0.0 and k == 0 and hc <= atol:  # K ⊂ {c·x ≤ atol}: not force-closure
                return result(0.0, c, 0.0, False, True)
            beyond = X[X @ c - P.D[f] > _VISIBLE * scale]
            if len(beyond):
                new.append(beyond)
        if not new:  # the nearest facets are within rounding of K's boundary
            break
        try:
            if not P.add(np.vstack(new)):  # nothing new: the nearest facets are K's
                break
        except QhullError:  # qhull's precision reached: report the bracket
            break
    if lower > 0.0:
        return result(U, u_best, min(lower, U), True, U - lower <= rtol * U + atol)
    return result(0.0, u_best, 0.0, False, False)


def epsilon_quality(
    grasp: Grasp | Any, norm: str = "L1", *, rtol: float = 1e-9, max_steps: int = 2000
) -> EpsilonQuality:
    """The Ferrari–Canny ε-quality of a grasp on the exact cones, with its proof (module docstring).

    Parameters
    ----------
    grasp : Grasp or sequence of Contact
    norm : {"L1", "Linf"}
        ``"L1"``: the convex hull of the contact wrench sets (a unit sum of normal forces);
        ``"Linf"``: their Minkowski sum (every normal force ≤ 1).
    rtol : float
        Relative width of the proven bracket at which the iteration stops (default 1e-9; an
        absolute floor of 1e-11 of the wrench set's size applies below it).
    max_steps : int
        Cap on the support queries.

    Returns
    -------
    EpsilonQuality
        ``value`` (ε, 0 if not force-closure) and ``direction`` (the unit wrench where the ball
        touches the boundary), in the normalised wrench space (moments divided by L =
        ``moment_length``); ``lower``: ε is proven to lie in ``[lower, value]``.
    """
    if norm not in NORMS:
        raise ValueError(f"norm: expected one of {', '.join(NORMS)}, got {norm!r}")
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
