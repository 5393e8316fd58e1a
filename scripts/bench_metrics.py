"""Cost per pose of each quality metric of issue 18, against its independent solver, side by side.

* tension factor: :func:`cablespan.criteria.tension_factor_batch` (closed forms / Bland's
  simplex, compiled, parallel) vs HiGHS (:func:`cablespan.testing.lp.tension_factor`), one pose
  at a time;
* closure margin: :func:`cablespan.feasible.feasible_batch` (hyperplane shifting) vs qhull over
  the 2^m vertices of W [0, 1]^m;

on closed poses of IPAnema 1 (n = 6, m = 8). Called from ``scripts/bench.py``; alone::

    PYTHONPATH=src .venv/bin/python scripts/bench_metrics.py --poses 2000
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.spatial import ConvexHull

import cablespan
from cablespan.criteria import tension_factor_batch
from cablespan.feasible import aws_vertices, feasible_batch
from cablespan.model.structure import structure_matrices
from cablespan.testing import lp

ROBOT = "robots/ipanema_1.toml"


def _per_pose(fn, count, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best / count


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--poses", type=int, default=2000, help="closed poses for the kernels")
    p.add_argument("--truth", type=int, default=100, help="poses for HiGHS and qhull")
    args = p.parse_args(argv)
    robot = cablespan.load_robot(ROBOT)
    rng = np.random.default_rng(0)
    P = rng.uniform(-1, 1, size=(4 * args.poses, 3)) * [1.2, 0.8, 0.6] + [0, 0, 1.0]
    P = P[cablespan.wrench_closure(robot, P).closure][: args.poses]
    W, _ = structure_matrices(robot, P, normalized=True)
    N, k = len(W), min(args.truth, len(W))
    tension_factor_batch(W[:2])
    feasible_batch(W[:2], 0.0, 1.0, margin=True)
    print(f"\n## quality metrics: {N} closed poses of IPAnema 1 (n = 6, m = 8)")
    t_tf = _per_pose(lambda: tension_factor_batch(W), N)
    t_hi = _per_pose(lambda: [lp.tension_factor(w) for w in W[:k]], k, 1)
    print(
        f"tension factor  cablespan {t_tf * 1e6:9.2f} µs/pose   HiGHS {t_hi * 1e6:9.1f} µs/pose"
        f"   ratio {t_hi / t_tf:8.0f}×"
    )
    t_m = _per_pose(lambda: feasible_batch(W, 0.0, 1.0, margin=True), N)
    t_q = _per_pose(lambda: [ConvexHull(aws_vertices(w, 0.0, 1.0)) for w in W[:k]], k, 1)
    print(
        f"closure margin  cablespan {t_m * 1e6:9.2f} µs/pose   qhull {t_q * 1e6:9.1f} µs/pose"
        f"   ratio {t_q / t_m:8.0f}×"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
