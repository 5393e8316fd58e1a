"""Random cones (generators and a query point) for testing :func:`cablespan.cone_distance`.

One generator serves the property tests (``tests/test_cone.py``) and the accuracy script
(``scripts/cone_accuracy.py``), so that the script measures exactly the cases the tests check.
Each case is a generator matrix ``A`` (one generator per row) and a point ``b``; the kinds cover
the situations that are hard for a cone-distance algorithm:

* ``plain`` — Gaussian generators;
* ``scaled`` — generators scaled by 1e-4, 1 or 1e4 (badly scaled sets);
* ``duplicated`` — up to 5 generators repeated exactly;
* ``parallel`` — up to 5 generators repeated with positive factors 0.01…100;
* ``lowrank`` — a rank-deficient set (rank n − 1, for n > 1).

Usage::

    rng = np.random.default_rng(0)
    A, b = make_cone(rng, n=3, m=10, kind="parallel", b_exponent=4.0)
    cablespan.cone_distance(A, b)

The draws depend only on ``rng`` and the arguments: the same seed gives the same cases.
"""

from __future__ import annotations

import numpy as np

__all__ = ["KINDS", "make_cone"]

#: The kinds of cone :func:`make_cone` draws (its ``kind`` argument).
KINDS = ("plain", "scaled", "duplicated", "parallel", "lowrank")


def make_cone(
    rng: np.random.Generator, n: int, m: int, kind: str, b_exponent: float
) -> tuple[np.ndarray, np.ndarray]:
    """Generators A (m′, n) and a point b in R^n.

    ``kind``: ``plain`` (Gaussian rows), ``scaled`` (rows scaled by 1e-4, 1 or 1e4),
    ``duplicated`` (up to 5 rows repeated), ``parallel`` (up to 5 rows repeated with positive
    factors 0.01…100), ``lowrank`` (rank n − 1 for n > 1). ``|b|`` is about ``10**b_exponent``.
    ``m′`` is ``m``, or up to ``m + 5`` for ``duplicated`` and ``parallel``.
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
