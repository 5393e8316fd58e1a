"""Random cones for the cone-distance tests and ``scripts/cone_accuracy.py`` (one generator, so
that the script measures the cases the property tests check)."""

from __future__ import annotations

import numpy as np

KINDS = ("plain", "scaled", "duplicated", "parallel", "lowrank")


def make_cone(
    rng: np.random.Generator, n: int, m: int, kind: str, b_exponent: float
) -> tuple[np.ndarray, np.ndarray]:
    """Generators A (m′, n) and a point b in R^n.

    ``kind``: ``plain`` (Gaussian rows), ``scaled`` (rows scaled by 1e-4, 1 or 1e4),
    ``duplicated`` (up to 5 rows repeated), ``parallel`` (up to 5 rows repeated with positive
    factors 0.01…100), ``lowrank`` (rank n − 1 for n > 1). ``|b|`` is about ``10**b_exponent``.
    """
    A = rng.normal(size=(m, n))
    if kind == "scaled":
        A *= 10.0 ** rng.choice([-4.0, 0.0, 4.0], size=(m, 1))
    elif kind == "duplicated":
        A = np.vstack([A, A[rng.integers(0, m, size=min(m, 5))]])
    elif kind == "parallel":
        A = np.vstack([A, A[: min(m, 5)] * rng.uniform(0.01, 100.0, size=(min(m, 5), 1))])
    elif kind == "lowrank" and n > 1:
        A = A @ rng.normal(size=(n, n - 1)) @ rng.normal(size=(n - 1, n))
    b = rng.normal(size=n) * 10.0**b_exponent
    return A, b
