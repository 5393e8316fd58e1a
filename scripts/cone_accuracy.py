"""Largest disagreement of :func:`cablespan.cone_distance` with scipy's NNLS on random cones.

The cases come from the property tests' own generator (:mod:`cablespan.testing.cones`:
n = 1…8, m ≤ 60, generators scaled by 1e-4 and 1e4, duplicated and parallel generators,
rank-deficient sets, |b| from 1e-4 to 1e4). The NNLS residual is recomputed as |A x − b|.
Usage: ``python scripts/cone_accuracy.py [--cases N] [--seed S]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import nnls

from cablespan import cone_distance
from cablespan.testing.cones import KINDS, make_cone  # the tests' generator


def random_case(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, str]:
    """A case of the property tests' generator (cablespan.testing.cones), drawn from ``rng``."""
    n = int(rng.integers(1, 9))
    m = int(rng.integers(1, 61))
    kind = str(rng.choice(KINDS))
    A, b = make_cone(rng, n, m, kind, float(rng.choice([-4.0, 0.0, 4.0])))
    return A, b, kind


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    worst: dict[str, float] = {}
    statuses: dict[str, int] = {}
    t0 = time.perf_counter()
    for _ in range(args.cases):
        A, b, kind = random_case(rng)
        res = cone_distance(A, b)
        x, _ = nnls(A.T, b, maxiter=50 * A.shape[0])
        ref = float(np.linalg.norm(A.T @ x - b))
        err = abs(res.distance - ref) / float(np.linalg.norm(b))
        worst[kind] = max(worst.get(kind, 0.0), err)
        statuses[res.status] = statuses.get(res.status, 0) + 1
    dt = time.perf_counter() - t0
    print(f"{args.cases} random cones (seed {args.seed}) in {dt:.1f} s")
    print("largest |d − d_nnls| / |b| by case kind:")
    for kind, err in sorted(worst.items()):
        print(f"  {kind:>10}: {err:.2e}")
    print(f"  {'overall':>10}: {max(worst.values()):.2e}")
    print("termination status counts:", dict(sorted(statuses.items())))


if __name__ == "__main__":
    main()
