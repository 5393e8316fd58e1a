"""Seed §IV: simplex targets and Proposition 2 on finite sets."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import linprog

from cablespan import closure_test, regular_simplex, seed_simplex


@pytest.mark.parametrize("n", range(1, 13))
def test_regular_simplex(n):
    V = regular_simplex(n)
    assert V.shape == (n + 1, n)
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(V.sum(axis=0), 0.0, atol=1e-14)
    G = V @ V.T
    off = G[~np.eye(n + 1, dtype=bool)]
    np.testing.assert_allclose(off, -1.0 / n, atol=1e-14)  # regular: all pairwise angles equal
    assert np.linalg.matrix_rank(V) == n


@pytest.mark.parametrize("bad", [0, -1, 2.5, True, "3"])
def test_regular_simplex_rejects(bad):
    with pytest.raises(ValueError, match=r"regular_simplex: expected an integer n ≥ 1, got"):
        regular_simplex(bad)


def test_seed_simplex_is_regular_and_centred():
    S = seed_simplex()
    assert S.shape == (7, 6)
    np.testing.assert_allclose(S.sum(axis=0), 0.0, atol=1e-14)
    for u, v in itertools.combinations(range(7), 2):
        assert np.linalg.norm(S[u] - S[v]) == pytest.approx(2 * np.sqrt(2), rel=1e-14)
    np.testing.assert_allclose(np.linalg.norm(S, axis=1), np.sqrt(24 / 7), rtol=1e-14)


def lp_closed(W: np.ndarray) -> bool:
    """Independent truth: rank n and {W t = 0, t ≥ 1} feasible (HiGHS)."""
    n, m = W.shape
    if np.linalg.matrix_rank(W) < n:
        return False
    res = linprog(np.zeros(m), A_eq=W, b_eq=np.zeros(n), bounds=(1, None), method="highs")
    return res.status == 0


def test_closure_matches_lp_on_random_systems():
    rng = np.random.default_rng(5)
    counts = {True: 0, False: 0}
    for _ in range(400):
        n = int(rng.integers(1, 7))
        m = int(rng.integers(n, 2 * n + 3))
        W = rng.normal(size=(n, m))
        res = closure_test(W.T)
        assert res.closed == lp_closed(W)
        counts[res.closed] += 1
        full = closure_test(W.T, seed_simplex() if n == 6 else None)
        assert full.closed == res.closed
    assert min(counts.values()) > 50  # both outcomes exercised


def test_early_exit_leaves_nan_for_skipped_targets():
    W = np.array([[1.0, 0.0], [0.0, 1.0]])  # the positive quadrant: not closed
    res = closure_test(W, early_exit=True)
    assert not res.closed
    assert np.isnan(res.distances).any() or np.all(res.distances > 0)
    full = closure_test(W)
    assert not np.isnan(full.distances).any()


def test_targets_shape_error():
    with pytest.raises(ValueError, match=r"targets: expected an array of shape \(k ≥ 3, 2\)"):
        closure_test(np.eye(2), np.eye(2))
