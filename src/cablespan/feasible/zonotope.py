"""The available wrench set (a zonotope) and the capacity margin: the readable numpy reference.

**The set.** At a pose with structure matrix ``W`` (n × m, column ``w_j`` the wrench of cable j per
unit tension) and tension limits ``t_min ≤ t ≤ t_max`` the cables produce the *available wrench
set*

    AWS = {W t : t_min ≤ t ≤ t_max} = z₀ + Σ_j [−1, 1] g_j,
    z₀ = W (t_min + t_max)/2,   g_j = w_j (t_max_j − t_min_j)/2,

a zonotope: the Minkowski sum of the segments ``[−g_j, g_j]`` about its centre ``z₀``. A cable with
``t_min_j = t_max_j`` (or a zero column) only shifts the centre; the others are its *generators*.
An external wrench ``w_e`` is balanced (``W t + w_e = 0`` with t in the box) iff ``−w_e ∈ AWS``.

**Support function.** For a direction c,

    h(c) = max_{t in box} c·W t = Σ_j max(c·w_j t_min_j, c·w_j t_max_j) = c·z₀ + Σ_j |c·g_j|,

attained at ``t_j = t_max_j`` where ``c·w_j > 0`` and ``t_min_j`` elsewhere (the trivial support
mapping that the GJK verdict of :mod:`cablespan.feasible.gjk` uses).

**Facets: hyperplane shifting** (Bouchard, Gosselin & Moore, "On the ability of a cable-driven
robot to generate a prescribed set of wrenches", J. Mechanisms Robotics 2(1), 2010; Gouttefarde &
Krut, "Characterization of parallel manipulator available wrench set facets", ARK 2010). If the
generators span R^n, every facet of a zonotope is parallel to n − 1 linearly independent
generators, and conversely every set S of n − 1 independent generators spans a hyperplane whose
two shifted copies ``{x : ±c·x = h(±c)}`` (c the unit normal of span S) support facets: the face
of AWS in direction c is ``z₀ + Σ_{j∉S} sign(c·g_j) g_j + Σ_{j∈S} [−1, 1] g_j`` (+ the segments of
the other generators in the hyperplane), of dimension n − 1. Hence, with ``R(c) = Σ_j |c·g_j|``,

    AWS = {x : |c_S·(x − z₀)| ≤ R(c_S) for every independent (n−1)-subset S}.

For n = 2 a subset is a single generator and c its rotation by 90°. Subsets whose generators are
dependent are skipped; parallel cables give repeated normals, which are harmless (the same
inequality twice). There are at most ``C(m, n − 1)`` subsets (56 for m = 8, n = 6).

**Capacity margin** (Guay, Cardou, Ruiz-Hidalgo & Caro, "Measuring how well a structure supports
varying external wrenches", New Advances in Mechanisms, Transmissions and Applications, 2014): for
required external wrenches ``w_e,i`` (gravity included),

    s = min_i min_S ( R(c_S) − |c_S·(−w_e,i − z₀)| ),

the smallest signed Euclidean distance of a point ``−w_e,i`` to a facet hyperplane, positive
inside. For a point inside, it is its distance to the boundary of AWS; outside, it is minus the
largest violation of a facet inequality (a lower bound on ``−dist``). The pose is feasible iff
``s ≥ 0``. qhull's facet equations of the convex hull of the 2^m vertices give the same number.

**The closure margin of issue 18** is this margin with ``t ∈ [0, 1]^m`` and the single wrench
0: ``capacity_margin(W, 0, 1, zeros(n))`` is the inradius about the origin of the zonotope
``W [0, 1]^m``, positive iff W is wrench-closure, 0 on the boundary (tested against the LP).

**Flat AWS.** When the generators do not span R^n (rank-deficient layout, too few cables with
slack, a singular pose) AWS has no interior. This module then reports ``s = −∞`` and *not
feasible*, whatever the point: like a rank-deficient layout for closure, a defined outcome. (A
point may still lie in the flat set; :func:`cablespan.feasible.gjk.aws_distance` returns 0 for it.)

**Tolerances** (the module constants, relative, each with its reason):

``FACET_PIVOT``
    In the Gram–Schmidt of a subset's *unit* generators, a generator whose component orthogonal to
    the previous ones has squared length ``≤ FACET_PIVOT`` (1e-16, a sine of 1e-8) counts as
    dependent and the subset is skipped. A computed normal is off by about ``u/sin θ`` (u the
    unit roundoff, θ the smallest such sine), and skipping a subset whose generators are within
    θ of dependence moves the facet set by O(θ); the worst case of both, ``√u ≈ 1e-8`` relative,
    is at ``sin θ = √u``. Parallel cables (θ at rounding, ~1e-16) are always skipped.
``FLAT_SINE``
    The generators are *flat* along a computed normal c when every unit generator has
    ``|c·ĝ_j| ≤ FLAT_SINE`` (√FACET_PIVOT): the set is then numerically of dimension < n.

The margin is computed with an absolute rounding error of about ``n·u·(|x| + |z₀| + Σ|g_j|)``
(:func:`margin_floor`): verdicts are exact wherever ``|s|`` exceeds it.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from ..cone import tolerances as tol

__all__ = [
    "FACET_PIVOT",
    "FLAT_SINE",
    "Facets",
    "aws_facets",
    "aws_vertices",
    "capacity_margin",
    "check_limits",
    "check_pose_rows",
    "check_valid",
    "feasible",
    "gravity_wrench",
    "margin_floor",
]

#: Squared sine below which a generator is in the span of the previous ones of its subset.
FACET_PIVOT: float = 1e-16

#: Sine below which every generator lies in a facet's hyperplane: the AWS is flat.
FLAT_SINE: float = 1e-8


@dataclass(frozen=True)
class Facets:
    """The facet pairs of an available wrench set: ``|normals[k]·(x − centre)| ≤ radii[k]``.

    Attributes
    ----------
    normals : ndarray, shape (K, n)
        Unit normals c_S, one per independent (n−1)-subset (both ``±c_S`` are facets).
    radii : ndarray, shape (K,)
        ``R(c_S) = Σ_j |c_S·g_j|``: the half-width of AWS along ``c_S``.
    centre : ndarray, shape (n,)
        ``z₀ = W (t_min + t_max)/2``.
    subsets : ndarray of int, shape (K, n − 1)
        The column indices of W that span each hyperplane.
    flat : bool
        True when the generators do not span R^n (then K = 0): AWS has no interior.
    """

    normals: np.ndarray
    radii: np.ndarray
    centre: np.ndarray
    subsets: np.ndarray
    flat: bool

    @property
    def offsets(self) -> np.ndarray:
        """``h(c)`` for the 2K normals ``[c_S ; −c_S]``: AWS = {x : C x ≤ h}."""
        h_plus = self.radii + self.normals @ self.centre
        h_minus = self.radii - self.normals @ self.centre
        return np.concatenate([h_plus, h_minus])

    @property
    def halfspaces(self) -> np.ndarray:
        """The 2K normals ``[c_S ; −c_S]`` matching :attr:`offsets`."""
        return np.concatenate([self.normals, -self.normals])


def check_limits(t_min, t_max, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Tension limits as two float arrays of shape (m,); ValueError unless finite with min ≤ max."""
    lo = np.broadcast_to(np.asarray(t_min, dtype=float), (m,)).copy()
    hi = np.broadcast_to(np.asarray(t_max, dtype=float), (m,)).copy()
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise ValueError(
            "tension limits: expected finite t_min and t_max (the available wrench set of an "
            f"unbounded box is not a zonotope), got t_min={lo.tolist()}, t_max={hi.tolist()}"
        )
    if np.any(lo > hi):
        j = int(np.flatnonzero(lo > hi)[0])
        raise ValueError(f"tension limits: expected t_min ≤ t_max, cable {j} has {lo[j]} > {hi[j]}")
    return lo, hi


def check_pose_rows(values, N: int, n: int, name: str) -> np.ndarray:
    """One n-vector per pose, or one for all: a float array of shape (N, n) or (1, n) (a shape
    (n,) is taken as (1, n)); ValueError naming ``name`` otherwise."""
    X = np.asarray(values, dtype=np.float64)
    if X.ndim == 1:
        X = X[None]
    if X.ndim != 2 or X.shape[1] != n or X.shape[0] not in (1, N):
        raise ValueError(f"{name}: expected shape ({N}, {n}) or ({n},), got {X.shape}")
    return X


def check_valid(valid, N: int) -> np.ndarray:
    """The poses' validity mask, shape (N,) (all valid when None); ValueError otherwise."""
    v = np.ones(N, dtype=np.bool_) if valid is None else np.asarray(valid, dtype=np.bool_)
    if v.shape != (N,):
        raise ValueError(f"valid: expected shape ({N},), got {v.shape}")
    return v


def check_structure(W) -> np.ndarray:
    W = np.asarray(W, dtype=float)
    if W.ndim != 2 or not 1 <= W.shape[0] <= 6 or W.shape[1] < 1:
        raise ValueError(f"W: expected an array of shape (n ≤ 6, m ≥ 1), got shape {W.shape}")
    if not np.all(np.isfinite(W)):
        raise ValueError("W: expected finite entries, got NaN or infinity")
    return W


def _normal(units: np.ndarray) -> np.ndarray | None:
    """Unit normal of the span of ``units`` (n − 1 unit rows in R^n), None if dependent.

    Modified Gram–Schmidt with the :data:`FACET_PIVOT` test; then ``c = e_d − Q Qᵀ e_d`` for the
    coordinate d whose row of Q is shortest (``|c_d|² = 1 − |Q_d|² ≥ 1/n``: no cancellation).
    """
    n = units.shape[1]
    Q = np.zeros((n - 1, n))
    for i, a in enumerate(units):
        v = a.copy()
        for q in Q[:i]:
            v -= (q @ v) * q
        lam = v @ v
        if not lam > FACET_PIVOT:
            return None
        Q[i] = v / np.sqrt(lam)
    d = int(np.argmin(np.sum(Q * Q, axis=0)))
    c = -Q[:, d] @ Q
    c[d] += 1.0
    for q in Q:  # one re-orthogonalisation pass
        c -= (q @ c) * q
    return c / np.linalg.norm(c)


def aws_facets(W, t_min, t_max) -> Facets:
    """The facets of AWS = {W t : t_min ≤ t ≤ t_max} by hyperplane shifting (module docstring).

    Parameters
    ----------
    W : array_like, shape (n, m)
        Structure matrix (columns: wrench per unit tension).
    t_min, t_max : array_like, shape (m,) or scalar
        Finite tension limits, ``t_min ≤ t_max``.

    Returns
    -------
    Facets
    """
    W = check_structure(W)
    n, m = W.shape
    lo, hi = check_limits(t_min, t_max, m)
    centre = W @ ((lo + hi) / 2.0)
    G = W * ((hi - lo) / 2.0)  # half-generators g_j as columns
    norms = np.linalg.norm(G, axis=0)
    gen = np.flatnonzero(norms > 0.0)
    empty = Facets(np.zeros((0, n)), np.zeros(0), centre, np.zeros((0, n - 1), dtype=int), True)
    if gen.size < n:
        return empty
    units = (G[:, gen] / norms[gen]).T  # (m_g, n)
    if n == 1:  # the segment [z₀ − R, z₀ + R] on the line: the normal is ±1
        return Facets(
            np.ones((1, 1)), np.array([norms.sum()]), centre, np.zeros((1, 0), int), False
        )
    normals, radii, subsets = [], [], []
    for S in combinations(range(gen.size), n - 1):
        c = _normal(units[list(S)])
        if c is None:
            continue
        if np.max(np.abs(units @ c)) <= FLAT_SINE:
            return empty  # every generator lies in this hyperplane
        normals.append(c)
        radii.append(np.sum(np.abs(c @ G)))
        subsets.append(gen[list(S)])
    if not normals:  # no independent subset: rank ≤ n − 2
        return empty
    return Facets(np.array(normals), np.array(radii), centre, np.array(subsets), False)


def _wrenches(wrenches, n: int) -> np.ndarray:
    w = np.asarray(wrenches, dtype=float)
    if w.ndim == 1:
        w = w[None]
    if w.ndim != 2 or w.shape[1] != n or w.shape[0] < 1 or not np.all(np.isfinite(w)):
        raise ValueError(
            f"wrenches: expected finite external wrenches of shape (k ≥ 1, {n}), got {w.shape}"
        )
    return w


def capacity_margin(W, t_min, t_max, wrenches, *, facets: Facets | None = None) -> float:
    """The capacity margin s of balancing every external wrench of ``wrenches`` (module docstring).

    Parameters
    ----------
    W : array_like, shape (n, m)
    t_min, t_max : array_like, shape (m,) or scalar
    wrenches : array_like, shape (k, n) or (n,)
        External wrenches ``w_e = w_g + w_i`` (gravity included) to balance: the points tested are
        ``−w_e``. In the units of W's rows (divide the moment rows by the same characteristic
        length as W's).
    facets : Facets, optional
        Precomputed :func:`aws_facets` of the same W and limits.

    Returns
    -------
    float
        ``s = min_i min_S (R(c_S) − |c_S·(−w_e,i − z₀)|)``; −inf if AWS is flat.
    """
    F = aws_facets(W, t_min, t_max) if facets is None else facets
    x = -_wrenches(wrenches, F.centre.shape[0])
    if F.flat:
        return -np.inf
    return float(np.min(F.radii[None, :] - np.abs((x - F.centre) @ F.normals.T)))


def margin_floor(W, t_min, t_max, wrenches) -> float:
    """Absolute rounding floor of :func:`capacity_margin`: ``γ n u (max|x| + |z₀| + Σ_j |g_j|)``."""
    W = check_structure(W)
    n, m = W.shape
    lo, hi = check_limits(t_min, t_max, m)
    x = _wrenches(wrenches, n)
    scale = (
        np.max(np.linalg.norm(x, axis=1))
        + np.linalg.norm(W @ ((lo + hi) / 2))
        + np.sum(np.linalg.norm(W, axis=0) * (hi - lo) / 2)
    )
    return tol.rounding_floor(n, float(scale))


def feasible(W, t_min, t_max, wrenches) -> bool:
    """True iff every ``−w_e`` of ``wrenches`` is in AWS: the capacity margin is ≥ 0."""
    return capacity_margin(W, t_min, t_max, wrenches) >= 0.0


def aws_vertices(W, t_min, t_max) -> np.ndarray:
    """All 2^m images ``W t`` of the box's corners, shape (2^m, n) (for qhull; small m only)."""
    W = check_structure(W)
    m = W.shape[1]
    lo, hi = check_limits(t_min, t_max, m)
    bits = (np.arange(2**m)[:, None] >> np.arange(m)[None, :]) & 1
    T = np.where(bits == 1, hi[None, :], lo[None, :])
    return T @ W.T


def gravity_wrench(
    mass: float,
    com,
    gravity,
    rotation=None,
    motion: str = "spatial_rigid",
    moment_length: float = 1.0,
) -> np.ndarray:
    """``w_g = [m g ; (R c) × m g / L]`` in the wrench space of ``motion`` (force first).

    Parameters
    ----------
    mass : float
        kg.
    com : array_like, shape (3,)
        Centre of mass in the platform frame (m).
    gravity : array_like, shape (3,)
        m/s² in the world frame.
    rotation : array_like, shape (3, 3), optional
        ``world_R_platform`` (identity by default); planar motions pass the rotation about z.
    motion : str
        ``planar_point`` (fx, fy), ``planar_rigid`` (fx, fy, mz), ``spatial_point`` (f),
        ``spatial_rigid`` (f, m).
    moment_length : float
        L: the moment rows are divided by it, as the structure matrix's are.
    """
    f = float(mass) * np.asarray(gravity, dtype=float).reshape(3)
    R = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
    mom = np.cross(R @ np.asarray(com, dtype=float).reshape(3), f) / moment_length
    if motion == "planar_point":
        return f[:2].copy()
    if motion == "planar_rigid":
        return np.array([f[0], f[1], mom[2]])
    if motion == "spatial_point":
        return f
    if motion == "spatial_rigid":
        return np.concatenate([f, mom])
    raise ValueError(
        f"motion: expected one of planar_point, planar_rigid, spatial_point, "
        f"spatial_rigid, got {motion!r}"
    )
