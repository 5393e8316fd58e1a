"""The seed's cone-distance algorithm (§III) against independent truth.

References used here: scipy.optimize.nnls (with the residual recomputed as |A x − b|), HiGHS via
scipy.optimize.linprog, and closed-form distances to circular cones.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog, nnls

from cablespan import FiniteSet, LinearImage, SupportSet, Union, cone_distance
from cablespan.testing.cones import KINDS, make_cone

REL = 1e-9  # agreement with the reference, relative to |b|


def nnls_distance(A: np.ndarray, b: np.ndarray) -> float:
    x, _ = nnls(A.T, b, maxiter=50 * A.shape[0])
    return float(np.linalg.norm(A.T @ x - b))  # recomputed, not trusting rnorm


def in_cone_lp(A: np.ndarray, b: np.ndarray) -> bool:
    """HiGHS: is b = Aᵀ x for some x ≥ 0 (to HiGHS' own feasibility tolerance)?"""
    res = linprog(np.zeros(A.shape[0]), A_eq=A.T, b_eq=b, bounds=(0, None), method="highs")
    return res.status == 0


@st.composite
def cones(draw):
    n = draw(st.integers(1, 8))
    m = draw(st.integers(1, 60))
    seed = draw(st.integers(0, 2**32 - 1))
    kind = draw(st.sampled_from(KINDS))
    return make_cone(
        np.random.default_rng(seed), n, m, kind, draw(st.sampled_from([-4.0, 0.0, 4.0]))
    )


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cones())
def test_distance_matches_nnls_and_optimality(case):
    A, b = case
    res = cone_distance(A, b)
    bn = np.linalg.norm(b)
    assert res.converged
    assert np.isfinite(res.distance)
    assert abs(res.distance - nnls_distance(A, b)) <= REL * bn
    # The point lies in the cone: p = Σ c_i a_i with c ≥ 0.
    assert np.all(res.coefficients >= 0)
    p = A[res.active].T @ res.coefficients if res.active else np.zeros_like(b)
    np.testing.assert_allclose(res.point, p, rtol=0, atol=1e-12 * (bn + np.abs(p).sum()))
    # Optimality (the seed's conditions): r·a ≤ tol for every generator, r ⟂ p.
    r = b - res.point
    units = A / np.maximum(np.linalg.norm(A, axis=1, keepdims=True), 1e-300)
    assert np.max(units @ r) <= REL * bn
    assert abs(r @ res.point) <= REL * bn * max(np.linalg.norm(res.point), bn)
    if res.distance == 0.0:
        assert np.linalg.norm(r) <= 1e-10 * bn
    else:
        assert res.distance == pytest.approx(np.linalg.norm(r), rel=1e-12)


@settings(max_examples=100, deadline=None)
@given(cones(), st.sampled_from([1e-6, 1e6]), st.sampled_from(["A", "b", "both"]))
def test_scale_invariance(case, s, which):
    A, b = case
    ref = cone_distance(A, b)
    As = A * s if which in ("A", "both") else A
    bs = b * s if which in ("b", "both") else b
    res = cone_distance(As, bs)
    factor = s if which in ("b", "both") else 1.0
    assert res.distance == pytest.approx(ref.distance * factor, rel=1e-9, abs=1e-12 * factor)
    assert (res.distance == 0.0) == (ref.distance == 0.0)


def test_membership_agrees_with_highs():
    rng = np.random.default_rng(7)
    agree = 0
    for _ in range(300):
        n = int(rng.integers(2, 7))
        m = int(rng.integers(n, 3 * n))
        A = rng.normal(size=(m, n))
        b = rng.normal(size=n)
        res = cone_distance(A, b)
        lp = in_cone_lp(A, b)
        # Away from the boundary both must agree; HiGHS has its own ~1e-7 tolerance.
        if res.distance > 1e-6 or res.distance == 0.0:
            assert (res.distance == 0.0) == lp
            agree += 1
    assert agree > 250


# --------------------------------------------------------------------------------------------------
# Degenerate input: a defined result, never a hang and never NaN.
# --------------------------------------------------------------------------------------------------
def test_b_zero():
    res = cone_distance(np.eye(3), np.zeros(3))
    assert res.distance == 0.0 and res.status == "origin" and res.converged
    assert res.active == [] and res.iterations == 0
    np.testing.assert_array_equal(res.point, 0.0)


def test_zero_generators():
    res = cone_distance(np.zeros((4, 3)), np.array([1.0, 2.0, 2.0]))
    assert res.distance == 3.0 and res.status == "polar" and res.active == []
    res = cone_distance(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([2.0, 1.0]))
    assert res.distance == pytest.approx(1.0) and res.active == [1]


def test_duplicate_and_parallel_generators():
    A = np.array([[1.0, 0.0], [1.0, 0.0], [3.0, 0.0], [0.0, 1.0], [0.0, 1e-3]])
    res = cone_distance(A, np.array([1.0, -1.0]))
    assert res.distance == pytest.approx(1.0, rel=1e-15)
    np.testing.assert_allclose(res.point, [1.0, 0.0], atol=1e-15)
    assert len(res.active) == 1
    res = cone_distance(A, np.array([2.0, 5.0]))
    assert res.distance == 0.0 and len(res.active) == 2


def test_rank_deficient():
    # Three generators in the plane z = 0 of R^3: b above the plane projects onto it.
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, -1.0, 0.0]])
    res = cone_distance(A, np.array([0.3, -0.2, 2.0]))
    assert res.distance == pytest.approx(2.0, rel=1e-14)
    np.testing.assert_allclose(res.point, [0.3, -0.2, 0.0], atol=1e-14)


def test_b_on_boundary():
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    for b in ([1.0, 2.0, 0.0], [0.0, 0.0, 5.0], [1e-3, 0.0, 1e3]):
        res = cone_distance(A, np.array(b))
        assert res.distance == 0.0, b


def test_polar_h_r0_nonpositive():
    A = np.array([[1.0, 0.0], [0.0, 1.0]])
    for b in ([-1.0, -2.0], [-1.0, 0.0]):
        res = cone_distance(A, np.array(b))
        assert res.status == "polar" and res.distance == pytest.approx(np.linalg.norm(b))
        np.testing.assert_array_equal(res.point, 0.0)


@pytest.mark.parametrize(
    ("a", "b", "d"),
    [(2.0, 3.0, 0.0), (2.0, -3.0, 3.0), (-1.0, -1e-9, 0.0), (1e-300, -5.0, 5.0)],
)
def test_one_dimensional(a, b, d):
    res = cone_distance(np.array([[a]]), np.array([b]))
    assert res.distance == d
    assert np.all(np.isfinite(res.point))


def test_iterations_and_active_are_reported():
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -1.0, -1.0]])
    res = cone_distance(A, np.array([-1.0, 2.0, 0.5]))
    assert res.distance == 0.0 and res.iterations >= 1
    np.testing.assert_allclose(A[res.active].T @ res.coefficients, [-1.0, 2.0, 0.5], atol=1e-14)


# --------------------------------------------------------------------------------------------------
# Bad input: ValueError saying what was expected and what came.
# --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("A", "b", "match"),
    [
        (np.array([[np.nan, 1.0]]), [1.0, 0.0], r"generators: expected finite numbers, got nan"),
        (np.array([[1.0, np.inf]]), [1.0, 0.0], r"generators: expected finite numbers, got inf"),
        (
            np.ones(3),
            [1.0, 0.0, 0.0],
            r"generators: expected an array of shape \(m, n\), got shape",
        ),
        (np.ones((0, 3)), [1.0, 0.0, 0.0], r"expected at least one row .* got shape \(0, 3\)"),
        (
            np.ones((2, 3)),
            [1.0, 0.0],
            r"point: expected a vector of shape \(3,\), got shape \(2,\)",
        ),
        (np.ones((2, 2)), [1.0, np.nan], r"point: expected finite numbers, got \[1.0, nan\]"),
        ([["a", "b"]], [1.0, 0.0], r"generators: expected a numeric array"),
    ],
)
def test_bad_input_messages(A, b, match):
    with pytest.raises(ValueError, match=match):
        cone_distance(A, b)


# --------------------------------------------------------------------------------------------------
# Support-mapping sets (Theorem 1) and sets that are not finite.
# --------------------------------------------------------------------------------------------------
class Circle(SupportSet):
    """The circle {(ρ cos t, ρ sin t, 1)}: its cone is a circular cone of half-angle atan ρ."""

    def __init__(self, rho: float):
        self.rho = rho
        self.dim = 3
        self.radius = float(np.hypot(rho, 1.0))

    def support(self, r):
        t = np.hypot(r[0], r[1])
        d = np.array([1.0, 0.0]) if t == 0 else r[:2] / t
        s = np.array([self.rho * d[0], self.rho * d[1], 1.0])
        return float(r @ s), s, None


def circular_cone_distance(rho: float, b: np.ndarray) -> float:
    alpha = np.arctan(rho)
    theta = np.arctan2(np.hypot(b[0], b[1]), b[2])  # angle of b from the axis
    if theta <= alpha:
        return 0.0
    if theta >= alpha + np.pi / 2:
        return float(np.linalg.norm(b))
    return float(np.linalg.norm(b) * np.sin(theta - alpha))


def test_circular_cone_matches_closed_form():
    rng = np.random.default_rng(3)
    for _ in range(200):
        rho = float(rng.uniform(0.1, 2.0))
        b = rng.normal(size=3)
        res = cone_distance(Circle(rho), b)
        assert res.converged and res.status in ("tolerance", "interior", "polar")
        assert res.distance == pytest.approx(
            circular_cone_distance(rho, b), abs=1e-9 * np.linalg.norm(b)
        )


class Ellipse(SupportSet):
    """{(a cos t, b sin t, 1)}: an elliptic cone; the iteration converges only in the limit."""

    dim = 3

    def __init__(self, a: float, b: float):
        self.ab = np.array([a, b])
        self.radius = float(np.hypot(max(a, b), 1.0))

    def support(self, r):
        v = self.ab * r[:2]
        t = np.hypot(*v)
        d = np.array([1.0, 0.0]) if t == 0 else v / t
        s = np.array([*(self.ab * d), 1.0])
        return float(r @ s), s, None


def test_iteration_cap_is_reported():
    b = np.array([2.0, 1.5, 1.0])
    full = cone_distance(Ellipse(1.0, 0.2), b)
    assert full.converged and full.iterations > 3
    capped = cone_distance(Ellipse(1.0, 0.2), b, max_iterations=2)
    assert not capped.converged and capped.status == "iteration-cap"
    assert capped.iterations == 2
    assert np.isfinite(capped.distance) and capped.distance >= full.distance


class DuckSet:
    """Only h and s, no SupportSet base: the protocol the issue asks for."""

    def __init__(self, pts):
        self.pts = np.asarray(pts, dtype=float)

    def h(self, r):
        return float(np.max(self.pts @ r))

    def s(self, r):
        return self.pts[int(np.argmax(self.pts @ r))]


def test_duck_typed_set_and_compositions():
    rng = np.random.default_rng(11)
    P = rng.normal(size=(8, 3))
    Q = rng.normal(size=(5, 3))
    G = rng.normal(size=(4, 3))
    b = rng.normal(size=4)
    union = Union(FiniteSet(P), DuckSet(Q))
    image = LinearImage(G, union)
    res = cone_distance(image, b)
    ref = cone_distance(np.vstack([P, Q]) @ G.T, b)
    assert res.distance == pytest.approx(ref.distance, abs=1e-12)
    # Labels of a set are the points themselves (duck set) or (member, row) for unions.
    assert all(isinstance(lbl, tuple) for lbl in res.active)
    np.testing.assert_allclose(
        sum(
            c * G @ (P[j] if i == 0 else j)
            for c, (i, j) in zip(res.coefficients, res.active, strict=True)
        ),
        res.point,
        atol=1e-12,
    )
    # A duck set alone: the active generators are its points.
    res = cone_distance(DuckSet(P), rng.normal(size=3))
    assert all(isinstance(a, np.ndarray) and a.shape == (3,) for a in res.active)


def test_composition_errors():
    with pytest.raises(ValueError, match="Union: expected sets of one dimension, got \\[2, 3\\]"):
        Union(FiniteSet(np.eye(2)), FiniteSet(np.eye(3)))
    with pytest.raises(
        ValueError, match="LinearImage: G has 2 columns but the set has dimension 3"
    ):
        LinearImage(np.eye(2), FiniteSet(np.eye(3)))
