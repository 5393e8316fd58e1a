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
direction c, and ``h(c) ≤ atol_open`` proves ``K ⊂ {c·x ≤ atol_open}``: not force-closure at
working precision (ε = 0, c returned; ``atol_open = 1e-11·R``, R the largest support point of
the start). Once it does, every round has

    L = min_f d_f  ≤  ε  ≤  U = min_{queried u} h(u).

*Lower bound.* Every point y of a simplex f has ``|y| ≥ c_f·y ≥ d_f`` (for any unit ``c_f``, so
rounding in the normal cannot break it). The simplices form a closed surface S ⊂ P around the
origin; a ball about the origin of radius below ``dist(0, S) ≥ L`` meets no simplex and
contains the origin, so it lies in the region S encloses, which is in ``co S ⊂ P ⊂ K``. So
``L ≤ r(P) ≤ r(K) = ε`` for every round's P (each is the hull of points of K), and the largest
L of all rounds is kept. *Upper bound.* ``ε ≤ h(u)`` for every unit u by the definition; each
query is an exact support value.

*Iteration.* Each round queries the normal of the nearest facet (``batch`` facets, default 1);
the support point, if beyond it, joins P and qhull updates the hull incrementally
(``ConvexHull(..., incremental=True).add_points``: only the facets the new point sees are
replaced). It stops when ``U − L ≤ rtol·U + atol`` (``atol = 1e-13·R``, above the rounding of
the offsets; ``converged=True``). *Termination:* if the nearest facet's query has
``h(c) − d_f ≤ rtol·U + atol`` the bracket is closed (``U ≤ h(c)``); otherwise its support point
lies more than that beyond the facet, hence at that distance from P, and the points so added
are pairwise farther apart than ``rtol·ε`` in the compact K, so there are finitely many (a
packing bound). In practice ``max_steps`` (support queries) caps the work, and
``converged=False`` reports the bracket reached. For Linf the verdict comes first from the
same iteration on K₁ (the origin is interior to K∞ iff to K₁ ⊂ K∞, both spanning the cone of
∪ Wᵢ, and a direction with ``maxᵢ h_{Wᵢ}(u) ≤ atol_open`` bounds every contact, so K∞ too).

*Degeneracy, without joggling.* qhull never gets ``QJ`` (which moves points outwards, off K,
so that its facets no longer bound ε from below). The incremental hull uses ``Q0`` (no facet
merging: every facet stays a simplex of input points, and a configuration qhull cannot build
without merging raises an error instead of being merged). The points of one contact's friction
circle lie in one 2-plane (a soft finger's in a 3-plane), which qhull cannot triangulate
without merging, so it then runs on the points moved *inwards*, each by a fraction in
``[δ/2, δ]`` towards a point z of K: convex combinations of points of K, so still points of K
and the bound still holds, but no longer coplanar. Until the origin is proven inside P, z is
the start's centroid and ``δ = 1e-9`` (L ≤ 0 then: nothing is lost); from then on z is the
origin and ``δ = min(1e-9, rtol/2)``: a shrink of P by at most the factor ``1 − δ``, so the lower
bound loses at most the fraction δ of itself, and the points still leave their circle's plane
by about δ (the planes pass at a distance ~1 from the origin). Should an incremental update
fail, the hull is rebuilt from scratch on the moved points with ``Qx Q12`` (exact merges,
wide merges allowed), as it is for every later round; where qhull's merged facets leave a
simplex with a vertex below qhull's facet plane, the simplex's own plane is used when it gives
the larger ``d_f``. A flat start (the support points span less than R^d) queries the normals
of their affine hull until K is proven flat (``h(v) + h(−v) ≤ atol_open``: no interior, ε = 0)
or the points span R^d.

The value returned is U with its direction (an attained support value, ``h(direction) =
value``: the unit wrench where the largest ball touches the boundary of K) and ``lower = L``.

*Cost.* Each round costs a qhull update, linear in the hull's facets (scipy re-reads them all),
and the facets multiply with the points on each curved contact set, so the work is in keeping
the point set small: one point per round, near the minimiser. Frictionless grasps (polytopes)
take milliseconds. On 1,500 random 3–5-contact grasps with friction cones and linear soft
fingers (``scripts/epsilon_crosscheck.py``) a closed one took 0.4 s for both norms together to
``rtol = 1e-9`` (development machine, shared); the seed's grasp (b), symmetric, 1.4 s (L1) and
0.6 s (Linf), against 8 s and 65 s for the previous method, which rebuilt the hull every round
(``scripts/epsilon_bench.py``, side by side). About 1% of the closed random grasps stop short of
``rtol`` (qhull's precision or the step cap): ``converged=False``, still a proven bracket.

*Why not a smooth local refinement.* Minimising h over the sphere locally (after the polytope)
improves U only: it proves no lower bound (h is convex on R^d but not on the sphere, which may
hold several local minima, e.g. the mirror images of a symmetric grasp), and h is not smooth at
the minimiser (for L1 a maximum of several active ``h_{Wᵢ}``), where gradient methods stall.

The test truth is qhull: exactly on polytopes (frictionless contacts: qhull's facets for L1,
the zonotope's facets for Linf), and for L1 on linearised cones from both sides, inscribed
polygons (a subset of K, ε below) and circumscribed ones (a superset, ε above), which bracket
the exact value; for Linf on curved cones (whose linearised Minkowski sums are too large for
qhull) the value is checked to be attained between the polygons' support values and the proven
ball to lie inside the circumscribed sum along sampled directions (HiGHS)
(``scripts/epsilon_crosscheck.py``).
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
_VISIBLE = 1e-14
#: Where qhull needs it, every point of the inner polytope is moved towards a point of K (the
#: start's centroid, then the origin) by a fraction in [δ/2, δ], δ ≤ this: still a point of K,
#: but no longer exactly coplanar with the other points of its contact's circle (a 2-plane),
#: which qhull cannot triangulate without merging or perturbing the input outwards.
_INWARD = 1e-9
#: Random starting directions, per dimension (besides ±e_k).
_START_RANDOM = 2
#: The absolute floor of the bracket (relative to R): above the rounding of the facet offsets.
_ATOL = 1e-13
#: A grasp whose origin is proven within this (relative to R) of K's boundary is reported not
#: force-closure (ε = 0): the working precision of the verdict.
_ATOL_OPEN = 1e-11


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
        every contact's ``h_{Wᵢ}(u) ≤ atol_open`` (every wrench of every contact has
        ``u·w ≤ atol_open = 1e-11·R``).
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
    """h of K₁ or K∞ and its support point (a point of K), from the member sets' support mappings.

    ``__call__(u)`` returns ``h(u)`` and, as an array of one row, the support point: for L1
    ``s_{Wᵢ}(u) ∈ Wᵢ ⊂ K₁`` of the contact with the largest ``h_{Wᵢ}(u)``, for Linf
    ``Σ_{hᵢ>0} sᵢ`` (a sum of points of the ``co({0} ∪ Wᵢ)``, so in K∞). Only this point joins the
    inner polytope: adding the other contacts' support points (L1) or the sums with one contact
    toggled (Linf), points of K below the support plane, multiplied the polytope's facets, and so
    the cost of every qhull update, for no better bound.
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
            top = int(np.argmax(hs))
            return float(hs[top]), X[top : top + 1]
        on = hs > 0.0
        total = X[on].sum(axis=0) if on.any() else np.zeros(u.shape[0])
        return float(hs[on].sum()), total[None, :]


class _InnerPolytope:
    """The inner polytope P: points of K, its boundary triangulated by qhull, kept incrementally.

    qhull (:class:`scipy.spatial.ConvexHull`) runs in incremental mode (``add_points``) with
    option ``Q0``: no facet merging, so every facet is a simplex of its input points and scipy's
    re-triangulation after each addition has nothing to do; a point within qhull's precision of a
    facet is kept as a coplanar point, and a configuration qhull cannot build without merging
    raises :class:`~scipy.spatial.QhullError`. Never ``QJ`` (module docstring). For each simplex
    f and any unit vector c, every point y of the simplex has ``|y| ≥ c·y ≥ min over its vertices
    v of c·v``; ``D[f]`` is that bound for the better of two normals, qhull's facet normal and the
    simplex's own (the null vector of its edges), and ``C[f]`` that normal. ``min D`` bounds the
    distance from the origin to the boundary surface from below, whatever the rounding in either
    normal (module docstring).

    *Degeneracy.* qhull first gets the points as they are. If it fails (points of one contact's
    circle lie in a 2-plane), it is rebuilt on the points each moved towards a centre z by a
    fraction in ``[δ/2, δ]`` (``raw − t·(raw − z)``): convex combinations of points of K, so still
    points of K. Until the origin is proven inside P, z is the start's centroid and ``δ = 1e-9``
    (a shift of at most ``δ·max|x − z|``); once it is (:meth:`origin_inside`), z is the origin and
    ``δ = min(1e-9, rtol/2)`` (1e-12 for rtol = 0), which shrinks P by the factor ``1 − δ`` at
    most: the lower bound loses at most the fraction δ of itself. If an incremental addition
    fails, the hull is rebuilt from scratch (``Qx Q12``, merging allowed, no increments) on the
    moved points, and is rebuilt so for every later addition.
    """

    def __init__(self, points, rtol):
        self.raw = np.asarray(points, dtype=float)
        self.z = self.raw.mean(axis=0)  # in P, so in K
        self.delta = _INWARD
        self.delta_origin = min(_INWARD, 0.5 * rtol) if rtol > 0.0 else 1e-12
        self.t = self._fractions(len(self.raw), 1)
        self.seen = {x.tobytes() for x in self.raw}
        self.shifted = False  # points moved towards z
        self.incremental = True
        self.hull = None
        self._fresh()

    def _fractions(self, n, seed):
        return np.random.default_rng(seed).uniform(0.5, 1.0, size=n) * self.delta

    def _moved(self, raw, t):
        return raw - t[:, None] * (raw - self.z) if self.shifted else raw

    def _fresh(self):
        """Build the hull from scratch on all points (raises QhullError if qhull cannot)."""
        from scipy.spatial import QhullError

        if self.hull is not None:
            self.hull.close()
            self.hull = None
        while True:
            try:
                self.hull = _qhull(self._moved(self.raw, self.t), self.incremental)
                break
            except QhullError:  # next: the moved points; then without increments (merging)
                if not self.shifted:
                    self.shifted = True
                elif self.incremental:
                    self.incremental = False
                else:
                    raise
        self._facets()

    def _facets(self):
        hull = self.hull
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
        if not self.incremental:  # interior and coplanar points leave
            keep = hull.vertices
            self.raw, self.t = self.raw[keep], self.t[keep]

    def origin_inside(self):
        """The origin is proven inside P: from now on points move towards it (a shrink)."""
        if self.z.any():
            self.z = np.zeros_like(self.z)
            self.delta = self.delta_origin
            self.t = self._fractions(len(self.raw), 2)
            if self.shifted:
                self._fresh()

    def add(self, new) -> bool:
        """Add the points not yet in P's list; False if there were none."""
        from scipy.spatial import QhullError

        new = [x for x in np.asarray(new, dtype=float) if x.tobytes() not in self.seen]
        if not new:
            return False
        new = np.array(new)
        self.seen.update(x.tobytes() for x in new)
        t = self._fractions(len(new), len(self.seen))
        self.raw = np.vstack([self.raw, new])
        self.t = np.concatenate([self.t, t])
        if self.incremental:
            try:
                self.hull.add_points(self._moved(new, t))
                self._facets()
                return True
            except QhullError:  # rebuilt from scratch: on the moved points, then merging
                if self.shifted:
                    self.incremental = False
                self.shifted = True
        self._fresh()
        return True


def _qhull(points, incremental=False):
    try:
        from scipy.spatial import ConvexHull
    except ImportError:  # pragma: no cover - scipy is in the quality and dev extras
        raise ImportError(
            "epsilon_quality needs scipy (qhull triangulates the inner polytope): "
            "pip install 'cablespan[quality]'"
        ) from None
    if incremental:
        return ConvexHull(points, incremental=True, qhull_options="Q0")
    return ConvexHull(points, qhull_options="Qx Q12")


def _start(h, d, rng):
    """The starting cloud (supports at ±e_k and 4d seeded random directions) and a simplex of it.

    Returns ``(simplex, cloud, best, flat, scale)``: d + 1 affinely independent points of K (None
    if K is flat), the points found, the best query ``(h, u)``, the direction proving K flat
    (None otherwise) and R, the largest norm of the points found.
    """
    dirs = np.vstack([np.eye(d), -np.eye(d), rng.normal(size=(_START_RANDOM * d, d))])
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
        if hp + hm <= _ATOL_OPEN * scale:  # K lies in the hyperplane v·x = const: no interior
            return None, cloud, best, v if hp <= hm else -v, scale
        cloud = np.unique(np.vstack([cloud, Xp, Xm]), axis=0)
    return None, cloud, best, best[1], scale  # pragma: no cover - d + 1 rounds always suffice


def epsilon_of_sets(
    sets, norm: str = "L1", *, rtol: float = 1e-9, max_steps: int = 2000, batch: int = 1
) -> EpsilonQuality:
    """ε-quality of ``K₁ = co(∪ sets)`` or ``K∞ = ⊕ co({0} ∪ set)`` (module docstring).

    Parameters
    ----------
    sets : sequence of SupportSet
        The contact wrench sets (``support(u) -> (h, point, label)``), all of one dimension d.
    norm : {"L1", "Linf"}
    rtol : float
        Stop when ``value − lower ≤ rtol·value + atol`` (``atol = 1e-13·R``).
    max_steps : int
        Support queries before giving up (``converged=False``, the bracket reached).
    batch : int
        Facets refined per qhull update (the nearest ones, while below U).
    """
    if norm not in NORMS:
        raise ValueError(f"norm: expected one of {', '.join(NORMS)}, got {norm!r}")
    sets = list(sets)
    if not sets:
        raise ValueError("sets: expected at least one contact wrench set, got none")
    if not (np.isfinite(rtol) and rtol >= 0.0):
        raise ValueError(f"rtol: expected a number ≥ 0, got {rtol!r}")
    d = sets[0].dim
    steps = 0
    if norm == "Linf":
        # The verdict first, on K₁ ⊂ K∞ (cheaper): the origin is interior to K∞ iff it is to K₁
        # (both span the cone of ∪ Wᵢ); a direction with h₁(u) = maxᵢ h_{Wᵢ}(u) ≤ atol has
        # every h_{Wᵢ}(u) ≤ atol, so it proves K∞ not closed as well.
        h1 = _Support(sets, "L1")
        value, direction, lower, closed, converged = _iterate(
            h1, d, rtol, max_steps, batch, verdict_only=True
        )
        steps = h1.queries
        if not closed:
            return EpsilonQuality(0.0, direction, 0.0, norm, False, converged, steps, 1.0)
    h = _Support(sets, norm)
    value, direction, lower, closed, converged = _iterate(h, d, rtol, max_steps - steps, batch)
    return EpsilonQuality(
        value=float(value),
        direction=np.asarray(direction, dtype=float),
        lower=float(lower),
        norm=norm,
        closed=closed,
        converged=converged,
        steps=steps + h.queries,
        moment_length=1.0,
    )


def _iterate(h, d, rtol, max_steps, batch, verdict_only=False):
    """The expanding inner polytope on the support h (module docstring): ``(value, direction,
    lower, closed, converged)``; with ``verdict_only``, stop once the origin is proven inside."""
    simplex, cloud, (U, u_best), flat, scale = _start(h, d, np.random.default_rng(0))
    if simplex is None:
        return 0.0, flat, 0.0, False, True
    atol, atol_open = _ATOL * scale, _ATOL_OPEN * scale
    if U <= atol_open:  # K ⊂ {u·x ≤ atol_open}: the origin is not interior (working precision)
        return 0.0, u_best, 0.0, False, True
    from scipy.spatial import QhullError

    try:
        P = _InnerPolytope(cloud, rtol)
    except QhullError:  # pragma: no cover - the start holds a nondegenerate simplex
        return 0.0, u_best, 0.0, False, False
    lower = 0.0
    while True:
        L = float(np.min(P.D))
        if L > 0.0 and lower <= 0.0:  # the origin is inside P
            if verdict_only:
                return U, u_best, L, True, False
            try:  # points move towards the origin from now on
                P.origin_inside()
            except QhullError:  # pragma: no cover - P was built from these points before
                break
        lower = max(lower, L)  # each round's bound holds (each round's P is in K)
        if lower > 0.0 and U - lower <= rtol * U + atol:
            return U, u_best, min(lower, U), True, True
        if h.queries >= max_steps:
            break
        new = []
        near = np.argpartition(P.D, batch)[:batch] if len(P.D) > batch else np.arange(len(P.D))
        for k, f in enumerate(near[np.argsort(P.D[near])]):
            if k and P.D[f] > U - rtol * U - atol:
                break
            c = P.C[f]
            hc, X = h(c)
            if hc < U:
                U, u_best = hc, c.copy()
            if L <= 0.0 and k == 0 and hc <= atol_open:  # K ⊂ {c·x ≤ atol_open}: not closed
                return 0.0, c, 0.0, False, True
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
        return U, u_best, min(lower, U), True, U - lower <= rtol * U + atol
    return 0.0, u_best, 0.0, False, False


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
        absolute floor of 1e-13 of the wrench set's size applies below it).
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
