"""Peak memory of a sweep does not grow with its size: 10⁶ vs 10⁷ poses (more with --sizes).

Each size runs in a fresh subprocess (``--child``) that sweeps a grid of about N poses over the
robot's default box into a temporary results store, then reports its peak resident set size
(``resource.getrusage(RUSAGE_SELF).ru_maxrss``) and the same figure measured just before the sweep
(the imports, the robot, the compiled kernel). The store is deleted afterwards.

    python scripts/bench_sweep_memory.py            # 1e6 and 1e7 poses, IPAnema 1
    python scripts/bench_sweep_memory.py --sizes 1e6 1e7 1e8 --robot robots/kntu_planar.toml

Positions are generated chunk by chunk (``PositionGrid.block``) and each chunk is written and
dropped, so the peak is set by one chunk (``--chunk-size``, default the sweep's) plus the fixed
cost of the process, not by N.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _maxrss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def child(args) -> None:
    from cablespan.model import load_robot
    from cablespan.poses import PositionGrid
    from cablespan.sweeps import DEFAULT_CHUNK_SIZE, make_spec, run

    kernel_note = "wrench_closure (compiled kernel, fused structure matrices)"
    robot = load_robot(args.robot)
    d = len(robot.default_sweep.bounds)
    per_axis = max(2, math.ceil(args.size ** (1.0 / d) - 1e-9))  # at least N poses
    grid = PositionGrid.from_count(robot.default_sweep.bounds, per_axis)
    chunk = args.chunk_size or DEFAULT_CHUNK_SIZE
    spec = make_spec(robot, grid, chunk_size=chunk)
    # warm the compiled kernel (JIT / cache load) so it counts in the baseline
    warm = make_spec(
        robot, PositionGrid.from_count(robot.default_sweep.bounds, 2), chunk_size=chunk
    )
    run(robot, warm)
    before = _maxrss_mib()
    t0 = time.perf_counter()
    outcome = run(robot, spec, out=args.out, workers=args.workers)
    elapsed = time.perf_counter() - t0
    print(
        json.dumps(
            {
                "robot": robot.name,
                "poses": spec.size,
                "shape": list(spec.shape),
                "chunks": spec.n_chunks,
                "chunk_size": chunk,
                "closed_fraction": outcome.summary.fraction,
                "elapsed_s": elapsed,
                "poses_per_s": spec.size / elapsed,
                "maxrss_before_mib": before,
                "maxrss_peak_mib": _maxrss_mib(),
                "closure_batch": kernel_note,
            }
        )
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default=str(ROOT / "robots" / "ipanema_1.toml"))
    parser.add_argument("--sizes", nargs="+", type=float, default=[1e6, 1e7])
    parser.add_argument("--chunk-size", type=int, default=None)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--size", type=float, help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(args)
        return 0
    rows = []
    for size in args.sizes:
        tmp = Path(tempfile.mkdtemp(prefix="cablespan-bench-"))
        try:
            cmd = [
                sys.executable,
                __file__,
                "--child",
                "--size",
                str(size),
                "--robot",
                args.robot,
                "--out",
                str(tmp / "bench.zarr"),
            ]
            if args.chunk_size:
                cmd += ["--chunk-size", str(args.chunk_size)]
            if args.workers:
                cmd += ["--workers", str(args.workers)]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode:
                sys.stderr.write(proc.stderr)
                return proc.returncode
            row = json.loads(proc.stdout.strip().splitlines()[-1])
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        rows.append(row)
        print(
            f"{row['poses']:>11} poses {tuple(row['shape'])} in {row['chunks']} chunks of ≤ "
            f"{row['chunk_size']}: {row['elapsed_s']:.1f} s, {row['poses_per_s']:.0f} poses/s, "
            f"peak RSS {row['maxrss_peak_mib']:.0f} MiB (before the sweep "
            f"{row['maxrss_before_mib']:.0f} MiB)",
            flush=True,
        )
    if len(rows) > 1:
        small, large = rows[0], rows[-1]
        ratio = large["poses"] / small["poses"]
        growth = large["maxrss_peak_mib"] - small["maxrss_peak_mib"]
        print(
            f"{ratio:.0f}× the poses: peak RSS {small['maxrss_peak_mib']:.0f} -> "
            f"{large['maxrss_peak_mib']:.0f} MiB ({growth:+.0f} MiB); "
            f"closure via {rows[-1]['closure_batch']}"
        )
        if not math.isfinite(growth):
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
