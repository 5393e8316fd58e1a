"""The numerical core of wrench feasibility (issue 13) against independent truth.

* HiGHS (``scipy.optimize.linprog``): is ``W t = −w_e`` feasible within the tension box?
* qhull (``scipy.spatial.ConvexHull``) over the 2^m corners' images: the facet equations of AWS,
  hence the capacity margin, to 1e-9 relative.
* analytic cases: with ``t_min = 0``, a large ``t_max`` and no gravity, a small centred wrench box
  is feasible iff the pose is wrench-closure; a point mass hanging from two cables in a vertical
  plane has tensions ``t₁ = F (a − x) ℓ₁ / (2 a d)``, ``t₂ = F (a + x) ℓ₂ / (2 a d)`` (anchors
  ``(∓a, h)``, ``d = h − y``, ``ℓ_i`` the cable lengths, F = m g), so its static workspace is
  ``|x| < a`` and ``d ≥ max(d₁(x), d₂(x))`` with ``d₁ = F (a² − x²)/√(4a²T² − F²(a − x)²)``,
  ``d₂`` the same with ``a + x`` (from ``t_i = T``);
* scale invariance, batch independence, reference = kernel.

Comparisons leave out only points with ``|s|`` within 1e-9 of the scale (the LP's own feasibility
tolerance is 1e-7 absolute on a problem scaled to O(1) here; the margin's rounding floor is far
below).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from cablespan.feasible import (
    aws_distance,
    aws_facets,
    aws_vertices,
    capacity_margin,
    feasible,
    feasible_tensions,
    gravity_wrench,
)
from lp_reference import lp_closed

SETTINGS = settings(database=None, derandomize=True, deadline=None, max_examples=60)
BAND = 1e-9


def lp_feasible(W, lo, hi, w_e) -> bool:
    """HiGHS: is there t in [lo, hi] with W t = −w_e?"""
    m = W.shape[1]
    box = list(zip(lo, hi, strict=True))
    res = linprog(np.zeros(m), A_eq=W, b_eq=-np.asarray(w_e), bounds=box, method="highs")
    assert res.status in (0, 2), res.message
    return res.status == 0


def qhull_margin(W, lo, hi, x) -> float:
    """min over qhull's facets of the signed distance of x, positive inside."""
    hull = ConvexHull(aws_vertices(W, lo, hi))
    eq = hull.equations  # a·p + b ≤ 0 inside, |a| = 1
    return float(np.min(-(eq[:, :-1] @ x + eq[:, -1])))


def random_problem(seed: int, n: int, m: int, degenerate: bool = False):
    rng = np.random.default_rng(seed)
    W = rng.standard_normal((n, m))
    if degenerate and m > n:
        W[:, 1] = W[:, 0] * rng.uniform(0.5, 2.0)  # two parallel cables
    lo = rng.uniform(0.0, 1.0, m)
    hi = lo + rng.uniform(0.1, 3.0, m)
    x = rng.standard_normal(n) * 1.5 + W @ ((lo + hi) / 2) * rng.uniform(0.0, 1.0)
    return W, lo, hi, x


# --------------------------------------------------------------------------------------------------
# Reference against qhull and HiGHS
# --------------------------------------------------------------------------------------------------
@SETTINGS
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(2, 4),
    extra=st.integers(0, 4),
    degenerate=st.booleans(),
)
def test_margin_matches_qhull(seed, n, extra, degenerate):
    W, lo, hi, x = random_problem(seed, n, n + extra, degenerate)
    s = capacity_margin(W, lo, hi, -x)
    sq = qhull_margin(W, lo, hi, x)
    scale = np.abs(aws_vertices(W, lo, hi)).max()
    assert abs(s - sq) <= 1e-9 * scale, (s, sq)


@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6), extra=st.integers(0, 5))
def test_verdicts_match_lp(seed, n, extra):
    W, lo, hi, x = random_problem(seed, n, n + extra)
    s = capacity_margin(W, lo, hi, -x)
    d = aws_distance(W, lo, hi, x)
    scale = np.abs(W).sum() * hi.max()
    truth = lp_feasible(W, lo, hi, -x)
    if abs(s) > BAND * scale:
        assert (s >= 0) == truth
        assert d.feasible == truth
    assert d.lower <= d.distance
    if truth and d.feasible:
        t = feasible_tensions(W, lo, hi, -x)
        assert np.all(t >= lo) and np.all(t <= hi)
        assert np.linalg.norm(W @ t - x) <= d.floor


@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 4), extra=st.integers(0, 3))
def test_distance_bounds_bracket_the_qp(seed, n, extra):
    """lower ≤ d(x, AWS) ≤ distance, d from a projected-gradient QP on t (independent)."""
    W, lo, hi, x = random_problem(seed, n, n + extra)
    r = aws_distance(W, lo, hi, x)
    from scipy.optimize import lsq_linear

    q = lsq_linear(W, x, bounds=(lo, hi), tol=1e-14, lsmr_tol="auto", max_iter=10_000)
    d_true = float(np.linalg.norm(W @ q.x - x))
    scale = np.abs(W).sum() * hi.max()
    assert r.lower <= d_true + 1e-9 * scale
    assert d_true <= r.distance + 1e-9 * scale
    assert r.distance - r.lower <= 1e-9 * scale


def test_several_wrenches_take_the_worst():
    W, lo, hi, x = random_problem(3, 3, 6)
    X = np.stack([x, 0.5 * x, -x])
    each = [capacity_margin(W, lo, hi, -xi) for xi in X]
    assert capacity_margin(W, lo, hi, -X) == min(each)
    assert feasible(W, lo, hi, -X) == all(e >= 0 for e in each)


def test_flat_aws_is_never_feasible():
    W = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]])  # rank 2 in R^3
    F = aws_facets(W, 0.0, 1.0)
    assert F.flat and F.normals.shape == (0, 3)
    assert capacity_margin(W, 0.0, 1.0, -np.array([0.5, 0.5, 0.0])) == -np.inf
    # the point is in the flat set: the distance says so, the margin does not (documented)
    assert aws_distance(W, 0.0, 1.0, np.array([0.5, 0.5, 0.0])).distance == 0.0
    # a cable with t_min = t_max is not a generator
    W2 = np.eye(2)
    assert aws_facets(W2, [0.0, 1.0], [1.0, 1.0]).flat


def test_parallel_and_duplicate_cables():
    rng = np.random.default_rng(7)
    W = rng.standard_normal((3, 5))
    W[:, 4] = W[:, 0]  # a duplicate cable
    W[:, 3] = -2.0 * W[:, 1]  # an opposite one
    lo, hi = np.zeros(5), np.full(5, 2.0)
    for _ in range(20):
        x = rng.standard_normal(3)
        assert abs(capacity_margin(W, lo, hi, -x) - qhull_margin(W, lo, hi, x)) < 1e-9 * 10


def test_errors_name_what_was_expected():
    W = np.eye(2)
    with pytest.raises(ValueError, match="finite t_min and t_max"):
        aws_facets(W, 0.0, np.inf)
    with pytest.raises(ValueError, match="t_min ≤ t_max"):
        aws_facets(W, [0.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="shape"):
        capacity_margin(W, 0.0, 1.0, np.zeros(3))
    with pytest.raises(ValueError, match="shape"):
        aws_facets(np.zeros((7, 8)), 0.0, 1.0)


# --------------------------------------------------------------------------------------------------
# Analytic cases
# --------------------------------------------------------------------------------------------------
@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 4), extra=st.integers(0, 4))
def test_small_centred_box_is_feasible_iff_closure(seed, n, extra):
    """t ∈ [0, T], no gravity: s(0) = T·(inradius of W[0,1]^m) > 0 iff closed, else s = 0; a box
    of half-width r < s(0)/√n is feasible iff closed, any box is infeasible if open."""
    rng = np.random.default_rng(seed)
    m = n + extra
    W = rng.standard_normal((n, m))
    if rng.uniform() < 0.5:
        W[0] = np.abs(W[0])  # every cable pulls one way along x: never closed
    T = 1e6
    closed = lp_closed(W)
    s0 = capacity_margin(W, 0.0, T, np.zeros(n))
    if closed:
        assert s0 > 0
        r = 0.5 * s0 / np.sqrt(n)
    else:
        assert abs(s0) <= 1e-9 * T
        r = 1e-3 * T
    box = r * (((np.arange(2**n)[:, None] >> np.arange(n)) & 1) * 2.0 - 1.0)
    assert feasible(W, 0.0, T, box) == closed


def hanging_mass(a=1.5, h=2.0, F=9.81 * 3.0, T=40.0):
    """Planar point: anchors (∓a, h), weight F, tensions in [0, T]; returns (W_of, boundary)."""
    A = np.array([[-a, h], [a, h]])

    def W_of(p):
        L = A - p
        return (L / np.linalg.norm(L, axis=1, keepdims=True)).T

    def d_bound(x):
        d1 = F * (a * a - x * x) / np.sqrt(4 * a * a * T * T - F * F * (a - x) ** 2)
        d2 = F * (a * a - x * x) / np.sqrt(4 * a * a * T * T - F * F * (a + x) ** 2)
        return max(d1, d2)

    return A, W_of, d_bound, np.array([0.0, -F]), T


def test_hanging_mass_static_workspace_boundary():
    a, h = 1.5, 2.0
    A, W_of, d_bound, w_g, T = hanging_mass(a, h)
    for x in np.linspace(-0.95 * a, 0.95 * a, 41):
        d = d_bound(x)
        for f, want in ((0.99, False), (1.01, True), (3.0, True)):
            p = np.array([x, h - f * d])
            W = W_of(p)
            assert feasible(W, 0.0, T, w_g) == want, (x, f)
            assert lp_feasible(W, np.zeros(2), np.full(2, T), w_g) == want
        # on the curve the margin vanishes (to the rounding of the closed form)
        s = capacity_margin(W_of(np.array([x, h - d])), 0.0, T, w_g)
        assert abs(s) < 1e-9 * T
        # the tensions of the closed form are the certificate's (m = n: unique)
        p = np.array([x, h - 2 * d])
        ell = np.linalg.norm(A - p, axis=1)
        F = -w_g[1]
        t_exact = np.array([F * (a - x) * ell[0], F * (a + x) * ell[1]]) / (2 * a * 2 * d)
        t = feasible_tensions(W_of(p), 0.0, T, w_g)
        np.testing.assert_allclose(t, t_exact, rtol=1e-10)
    # outside the vertical strip of the anchors one cable would push
    assert not feasible(W_of(np.array([1.01 * a, 0.0])), 0.0, T, w_g)


def test_gravity_wrench_formula():
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    w = gravity_wrench(10.0, [0.0, 0.0, 0.5], [0.0, 0.0, -9.81], R, "spatial_rigid", 0.5)
    np.testing.assert_allclose(w, [0, 0, -98.1, 0, 0, 0], atol=1e-12)
    w = gravity_wrench(2.0, [1.0, 0.0, 0.0], [0.0, 0.0, -10.0], R, "spatial_rigid", 2.0)
    # R c = (0, 1, 0); (0,1,0) × (0,0,−20) = (−20, 0, 0); / L = 2
    np.testing.assert_allclose(w, [0, 0, -20, -10, 0, 0], atol=1e-12)
    w = gravity_wrench(1.0, [1.0, 0.0, 0.0], [0.0, -10.0, 0.0], None, "planar_rigid", 1.0)
    np.testing.assert_allclose(w, [0, -10, -10], atol=1e-12)
