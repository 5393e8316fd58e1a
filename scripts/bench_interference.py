"""Benchmark of the interference criterion, with the ratios measured side by side in one run.

1. **Cable–cable clearance, 8 cables (28 pairs)**: the compiled kernel
   (:func:`cablespan.criteria.interference`) on IPAnema 1 without shapes, N random poses inside
   the frame at random orientations (within 30° of level), with all threads and with one. Printed:
   wall-clock poses/s (best and median of ``--repeat``), and poses per CPU-second of the process
   (``time.process_time``), which a machine shared with other jobs does not dilute; twice that is
   what 2 idle cores would give, if the kernel scales (it has no shared state).
2. **Combined sweep against closure alone** on IPAnema 1's default sweep (73 × 57 × 29 = 120669
   poses): ``sweeps.run`` in memory with ``wrench_closure`` and with
   ``wrench_closure,interference``, on ``robots/ipanema_1.toml`` (cable–cable only) and on
   ``robots/ipanema_1_platform.toml`` (plus a box platform and a box obstacle). The two runs
   alternate (A B A B ...) so that both see the same load; the ratios are of the best and of the
   median wall times and CPU times (the process's, all threads).

The load average before and after is printed: on a shared machine, read the CPU-second figures.
Usage::

    PYTHONPATH=src .venv/bin/python scripts/bench_interference.py            # 10^6 poses
    PYTHONPATH=src .venv/bin/python scripts/bench_interference.py --quick    # 2·10^5 poses
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numba
import numpy as np

from cablespan.criteria import interference, parse
from cablespan.model import load_robot
from cablespan.model.orientation import from_rpy
from cablespan.sweeps import make_spec, run

ROOT = Path(__file__).resolve().parents[1]


def timed(fn, repeat: int) -> tuple[float, float, float]:
    """Best wall time, median wall time and median CPU time over ``repeat`` runs."""
    walls, cpus = [], []
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return min(walls), float(np.median(walls)), float(np.median(cpus))


def cable_cable(n: int, repeat: int) -> None:
    robot = load_robot(ROOT / "robots" / "ipanema_1.toml")
    rng = np.random.default_rng(0)
    P = rng.uniform([-1.8, -1.3, 0.2], [1.8, 1.3, 1.8], size=(n, 3))
    rpy = rng.uniform(-np.pi / 6, np.pi / 6, size=(n, 3))
    R = np.array([from_rpy(*a) for a in rpy[:1000]])[rng.integers(0, 1000, n)]
    interference(robot, P[:100], R[:100])  # compile (or load the cache)
    threads = numba.get_num_threads()
    print(f"cable–cable clearance, {robot.m} cables ({robot.m * (robot.m - 1) // 2} pairs), "
          f"{n} poses")  # fmt: skip
    for k in sorted({threads, 1}, reverse=True):
        numba.set_num_threads(k)
        best, wall, cpu = timed(lambda: interference(robot, P, R), repeat)
        print(
            f"  {k} thread(s): {n / best / 1e6:6.2f} M poses/s wall (best), "
            f"{n / wall / 1e6:6.2f} (median)   {n / cpu / 1e6:6.2f} M poses per CPU-s (median; "
            f"2 idle cores: ≈ {2 * n / cpu / 1e6:.2f} M poses/s)"
        )
    numba.set_num_threads(threads)
    res = interference(robot, P, R)
    print(f"  interference-free: {res.free.mean():.4f} of the poses")


def combined(file: str, repeat: int) -> None:
    robot = load_robot(ROOT / "robots" / file)
    alone = make_spec(robot, criterion="wrench_closure")
    both = make_spec(robot, criterion=parse("closure,interference"))
    run(robot, make_spec(robot, [[0.0, 0.0, 1.0]], criterion=both.criterion))  # compile
    times = {"alone": [], "both": []}
    for _ in range(repeat):
        for key, spec in (("alone", alone), ("both", both)):
            w, c = time.perf_counter(), time.process_time()
            out = run(robot, spec)
            times[key].append((time.perf_counter() - w, time.process_time() - c))
    ds = out.dataset
    print(
        f"{file}: default sweep {alone.size} poses (closed {float(ds.closure.mean()):.4f}, "
        f"closed and interference-free {float(ds.workspace.mean()):.4f})"
    )
    for what, k in (("wall", 0), ("CPU ", 1)):
        for how, pick in (("best", min), ("median", np.median)):
            a = float(pick([t[k] for t in times["alone"]]))
            b = float(pick([t[k] for t in times["both"]]))
            print(
                f"  {what} {how:6s}: closure alone {a:.3f} s, closure + interference {b:.3f} s, "
                f"ratio {b / a:.2f}×"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="2·10^5 poses instead of 10^6")
    parser.add_argument("--repeat", type=int, default=7, help="runs of each (default 7)")
    args = parser.parse_args()
    print(f"load average before: {' '.join(f'{x:.1f}' for x in os.getloadavg())} "
          f"on {os.cpu_count()} cores, numba threads {numba.get_num_threads()}")  # fmt: skip
    cable_cable(200_000 if args.quick else 1_000_000, args.repeat)
    for file in ("ipanema_1.toml", "ipanema_1_platform.toml"):
        combined(file, args.repeat)
    print(f"load average after:  {' '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
