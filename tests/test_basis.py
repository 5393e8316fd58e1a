"""cablespan.basis.pivoted_basis: the one-query tests' basis and margin, against numpy's SVD."""

from __future__ import annotations

import numpy as np

from cablespan.cone import tolerances as tol
from cablespan.cone.basis import pivoted_basis


def run(A, rows=None):
    m, n = A.shape
    rows = np.arange(m) if rows is None else np.asarray(rows)
    E, Q, R = np.empty_like(A), np.empty((n, n)), np.empty((n, n))
    piv, qv = np.empty(n, dtype=np.int64), np.empty(n)
    sigma = pivoted_basis(A, rows, len(rows), n, tol.GRAM_PIVOT, E, Q, R, piv, qv)
    return sigma, piv, qv, Q, R


def test_margin_is_a_lower_bound_of_the_smallest_singular_value():
    rng = np.random.default_rng(1)
    for _ in range(200):
        n = int(rng.integers(2, 7))
        A = rng.normal(size=(int(rng.integers(n, 3 * n)), n))
        A /= np.linalg.norm(A, axis=1, keepdims=True)
        sigma, piv, qv, Q, R = run(A)
        B = A[piv].T
        smin = np.linalg.svd(B, compute_uv=False)[-1]
        assert len(set(piv.tolist())) == n
        assert smin / np.sqrt(n) * (1 - 1e-12) <= sigma <= smin * (1 + 1e-12)
        np.testing.assert_allclose(Q.T @ R, B, atol=1e-13)  # B = QR
        assert np.allclose(np.tril(R, -1), 0.0)
        np.testing.assert_allclose(qv, -B.sum(axis=1), atol=1e-14)


def test_pivoting_takes_the_largest_residual_and_only_the_given_rows():
    A = np.array([[1.0, 0.0], [0.6, 0.8], [0.0, 1.0], [-1.0, 0.0]])
    sigma, piv, _, _, _ = run(A)
    assert piv.tolist() == [0, 2]  # e_x first (tie: the first), then the most orthogonal, e_y
    assert sigma == 1.0 / np.sqrt(2.0)  # orthonormal basis: |R⁻¹|_F = √n
    _, piv, _, _, _ = run(A, rows=[1, 3])
    assert piv.tolist() == [1, 3]


def test_rank_deficiency_is_declared():
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.6, 0.8, 0.0], [-1.0, 0.0, 0.0]])
    assert run(A)[0] == 0.0
    B = np.array([[1.0, 0.0], [1.0, 1e-14]])
    B /= np.linalg.norm(B, axis=1, keepdims=True)
    assert run(B)[0] == 0.0  # residual² ≈ 1e-28 ≤ GRAM_PIVOT: numerically in the span
