"""The closure kernel's 1 → 2 thread scaling on large pose sets, measured side by side in one run.

Two IPAnema 1 sets, each about 10^6 poses: random positions inside the frame (the anchors' box,
mostly closed) and the default sweep box as a grid (mostly open). For each, ``wrench_closure``
runs with 1 and 2 threads (``numba.set_num_threads``, which the kernels' thread pool follows),
alternated twice, best of 3 calls each; the closed fraction is printed beside the rates. Small
sets scale worse: a run of 0.03–0.09 s is short next to starting threads and the last ranges.

    .venv/bin/python scripts/thread_scaling.py
    .venv/bin/python scripts/thread_scaling.py --poses 300000 --step 0.1
"""

from __future__ import annotations

import argparse
import os
import time

import numba
import numpy as np

import cablespan
from cablespan.model.robot import load_robot


def _rate(robot, P, repeat: int) -> tuple[float, float]:
    cablespan.wrench_closure(robot, P[:2000])  # compiled (cached) before timing
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        res = cablespan.wrench_closure(robot, P)
        best = min(best, time.perf_counter() - t)
    return len(P) / best, float(np.mean(res.closure))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=1_000_000, help="random poses inside")
    parser.add_argument("--step", type=float, default=0.0625, help="grid step of the box, m")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    robot = load_robot("robots/ipanema_1.toml")
    lo, hi = robot.anchors.min(0), robot.anchors.max(0)
    inside = lo + (hi - lo) * np.random.default_rng(0).random((args.poses, 3))
    (x0, x1), (y0, y1), (z0, z1) = robot.default_sweep.bounds
    axes = [np.arange(a, b + 1e-9, args.step) for a, b in ((x0, x1), (y0, y1), (z0, z1))]
    box = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    top = min(2, numba.config.NUMBA_NUM_THREADS)
    print(f"load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs, up to {top} threads")
    for name, P in (("inside the frame", inside), ("default sweep box", box)):
        rates: dict[int, float] = {}
        for threads in (1, top, 1, top):
            numba.set_num_threads(threads)
            r, closed = _rate(robot, P, args.repeat)
            rates[threads] = max(rates.get(threads, 0.0), r)
        print(
            f"{name:18s} {len(P):>10,} poses, closed {closed:.3f}: 1 thread "
            f"{rates[1] / 1e6:.2f} M/s, {top} threads {rates[top] / 1e6:.2f} M/s, "
            f"{rates[top] / rates[1]:.2f}×"
        )


if __name__ == "__main__":
    main()
