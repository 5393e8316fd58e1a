"""A/B speed comparison of two source trees of cablespan, measured side by side in one run.

What it measures: the pose rate (poses/s) of ``cablespan.wrench_closure(robot, positions,
orientations)`` -- the default ``method="kernel"``, the fused compiled kernel that builds the
structure matrices itself -- for two source trees A and B (say the code before and after a
change), on four fixed pose sets of ~10^6 poses each (~10^5 with ``--quick``):

1. ``ipanema open``   -- IPAnema 1, its default sweep box as a grid, identity orientation; the box
   reaches far outside the frame, so most poses are open (not wrench-closure);
2. ``ipanema inside`` -- IPAnema 1, a grid over the anchors' bounding box shrunk to 80 % about its
   centre, identity orientation: mostly closed poses (the expensive ones, every simplex target
   is computed);
3. ``ipanema roll5``  -- the inside set with a fixed 5° roll (a rotation about x);
4. ``planar``         -- the planar robot ``planar_basic``, a grid over its anchors' box, θ = 0.

Each timing is the best of 3 calls after one untimed warm-up call, in a fresh worker process that
has ``PYTHONPATH=SRC`` prepended (the worker checks that ``cablespan.__file__`` lies under SRC).
Before the timed rounds one warm-up worker per tree runs every set once and is not counted: the
first import of a tree compiles its numba code (~1 minute) into that tree's on-disk cache, which
the timed workers then load.

Why alternating processes. The machine is shared and noisy, so two runs minutes apart are not
comparable: the load, the clock and the thermal state drift. Rounds therefore run A then B, then
B then A, ... so that a drift in time falls on both trees equally, and the ratio B/A is taken
within a round, from two measurements seconds apart; the median over rounds discards an outlier
round. A fresh process per measurement also matters because compiled kernels are sensitive to
code layout (alignment, inlining, which specialisations were compiled first): a tree measured in
one long-lived process could be favoured or penalised by what ran before it. Each worker loads
the same pose arrays (written once by the parent, so both trees see bit-identical inputs) and
reports a hash of its closure labels, so that the speed comparison is also a check that A and B
label every pose the same way.

Usage::

    .venv/bin/python scripts/bench_ab.py --a /work/wt-old/src --b /work/main/src [--rounds 3]
    .venv/bin/python scripts/bench_ab.py --a ... --b ... --quick     # ~10^5 poses per set
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REPEAT = 3  # timed calls per set and worker (best of), after one warm-up call
INSIDE_SHRINK = 0.8  # the "inside" sets: the anchors' bounding box shrunk to 80 % about its centre
ROLL_DEG = 5.0
SETS = ("ipanema open", "ipanema inside", "ipanema roll5", "planar")


# --------------------------------------------------------------------------------------------------
# Pose sets (parent: plain numpy and the TOML files, no cablespan import)
# --------------------------------------------------------------------------------------------------
def box_grid(bounds: list[tuple[float, float]], n: int) -> np.ndarray:
    """~n grid points over an axis-aligned box, the same step on every axis, shape (P, d)."""
    ext = np.array([hi - lo for lo, hi in bounds], dtype=float)
    h = (math.prod(ext) / n) ** (1.0 / len(ext))
    counts = [max(2, round(e / h) + 1) for e in ext]
    axes = [np.linspace(lo, hi, k) for (lo, hi), k in zip(bounds, counts, strict=True)]
    grid = np.meshgrid(*axes, indexing="ij")
    return np.ascontiguousarray(np.stack([g.reshape(-1) for g in grid], axis=1))


def anchor_box(toml: dict, shrink: float = 1.0) -> list[tuple[float, float]]:
    A = np.array([c["anchor"] for c in toml["cables"]], dtype=float)
    lo, hi = A.min(axis=0), A.max(axis=0)
    c, half = (lo + hi) / 2, (hi - lo) / 2 * shrink
    return [(float(a), float(b)) for a, b in zip(c - half, c + half, strict=True)]


def roll_matrix(deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def write_sets(out: Path, n: int) -> dict:
    """Write the pose sets as .npy files into ``out``; return the manifest the workers read."""
    ipa = tomllib.loads((ROOT / "robots" / "ipanema_1.toml").read_text())
    pla = tomllib.loads((ROOT / "robots" / "planar_basic.toml").read_text())
    sweep_box = [tuple(ipa["sweep"][k]) for k in ("x", "y", "z")]  # = robot.default_sweep.bounds
    inside = box_grid(anchor_box(ipa, INSIDE_SHRINK), n)
    sets = {
        "ipanema open": ("ipanema_1.toml", box_grid(sweep_box, n), None),
        "ipanema inside": ("ipanema_1.toml", inside, None),
        "ipanema roll5": ("ipanema_1.toml", inside, roll_matrix(ROLL_DEG)),
        "planar": ("planar_basic.toml", box_grid(anchor_box(pla), n), None),
    }
    manifest: dict = {"sweep_box": sweep_box, "sets": {}}
    for i, (name, (robot, P, R)) in enumerate(sets.items()):
        entry = {"robot": str(ROOT / "robots" / robot), "positions": str(out / f"p{i}.npy")}
        np.save(entry["positions"], P)
        if R is not None:
            entry["orientation"] = str(out / f"r{i}.npy")
            np.save(entry["orientation"], R)
        manifest["sets"][name] = entry
    return manifest


# --------------------------------------------------------------------------------------------------
# Worker (a fresh process per tree and round, PYTHONPATH=SRC)
# --------------------------------------------------------------------------------------------------
def tree_digest(pkg: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(pkg.rglob("*.py")):
        h.update(str(f.relative_to(pkg)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:12]


def worker(src: str, manifest_path: str, repeat: int) -> None:
    import numba

    import cablespan

    src_dir = Path(src).resolve()
    where = Path(cablespan.__file__).resolve()
    if not where.is_relative_to(src_dir):
        sys.exit(f"worker: cablespan imported from {where}, not under {src_dir}")
    manifest = json.loads(Path(manifest_path).read_text())
    out: dict = {
        "file": str(where),
        "digest": tree_digest(where.parent),
        "threads": numba.get_num_threads(),
        "sets": {},
    }
    robots: dict = {}
    for name, entry in manifest["sets"].items():
        if entry["robot"] not in robots:
            robots[entry["robot"]] = cablespan.load_robot(entry["robot"])
        robot = robots[entry["robot"]]
        if robot.name == "ipanema_1":  # the parent read the sweep box from the TOML file
            assert [list(b) for b in robot.default_sweep.bounds] == manifest["sweep_box"]
        P = np.load(entry["positions"])
        R = np.load(entry["orientation"]) if "orientation" in entry else None
        t0 = time.perf_counter()
        res = cablespan.wrench_closure(robot, P, R)  # warm-up (not timed)
        first = time.perf_counter() - t0
        labels = np.ascontiguousarray(res.closure, dtype=bool)
        digest = hashlib.sha256(labels.tobytes()).hexdigest()[:16]
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            res = cablespan.wrench_closure(robot, P, R)
            times.append(time.perf_counter() - t0)
            if not np.array_equal(res.closure, labels):
                sys.exit(f"worker: {name}: labels differ between calls")
        out["sets"][name] = {
            "poses": int(P.shape[0]),
            "closed": float(labels.mean()),
            "hash": digest,
            "first": first,
            "best": min(times) if times else None,
        }
    print("RESULT " + json.dumps(out), flush=True)


def run_worker(src: Path, manifest: Path, repeat: int, threads: int) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(src), *filter(None, [env.get("PYTHONPATH")])])
    env["NUMBA_NUM_THREADS"] = str(threads)
    cmd = [sys.executable, __file__, "--worker", str(src), str(manifest), str(repeat)]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    if proc.returncode != 0 or not lines:
        sys.exit(f"worker for {src} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return json.loads(lines[-1][len("RESULT ") :])


# --------------------------------------------------------------------------------------------------
# Parent
# --------------------------------------------------------------------------------------------------
def fmt_rate(x: float) -> str:
    return f"{x / 1e3:8.1f}k"


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        worker(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--a", required=True, type=Path, help="source tree A (the dir holding cablespan)"
    )
    ap.add_argument("--b", required=True, type=Path, help="source tree B")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="~1e5 poses per set instead of ~1e6")
    ap.add_argument("--threads", type=int, default=2, help="NUMBA_NUM_THREADS of the workers")
    args = ap.parse_args()
    trees = {"A": args.a.resolve(), "B": args.b.resolve()}
    for label, src in trees.items():
        if not (src / "cablespan" / "__init__.py").is_file():
            sys.exit(f"--{label.lower()} {src}: no cablespan package there")
    n = 100_000 if args.quick else 1_000_000

    with tempfile.TemporaryDirectory(prefix="bench_ab_") as tmp:
        tmp_path = Path(tmp)
        manifest = write_sets(tmp_path, n)
        mpath = tmp_path / "manifest.json"
        mpath.write_text(json.dumps(manifest))

        print(
            f"bench_ab: {n:.0e} poses per set, {args.rounds} rounds, {args.threads} threads, "
            f"best of {REPEAT} calls after 1 warm-up call, fresh process per tree and round"
        )
        warm: dict = {}
        for label, src in trees.items():
            t0 = time.perf_counter()
            warm[label] = run_worker(src, mpath, 0, args.threads)
            w = warm[label]
            print(
                f"{label}: {src}\n   cablespan.__file__ = {w['file']}  (tree digest "
                f"{w['digest']}, numba threads {w['threads']}; warm-up worker "
                f"{time.perf_counter() - t0:.1f} s, not counted)"
            )

        runs: dict = {"A": [], "B": []}
        for r in range(args.rounds):
            order = ("A", "B") if r % 2 == 0 else ("B", "A")
            for label in order:
                res = run_worker(trees[label], mpath, REPEAT, args.threads)
                if res["file"] != warm[label]["file"] or res["digest"] != warm[label]["digest"]:
                    print(
                        f"WARNING: round {r + 1}: tree {label} changed during the run "
                        f"(digest {warm[label]['digest']} -> {res['digest']})"
                    )
                runs[label].append(res)
            rates = {
                lb: [
                    runs[lb][-1]["sets"][s]["poses"] / runs[lb][-1]["sets"][s]["best"] for s in SETS
                ]
                for lb in order
            }
            print(
                f"round {r + 1} ({' then '.join(order)}): B/A "
                + ", ".join(
                    f"{s} {b / a:.3f}" for s, a, b in zip(SETS, rates["A"], rates["B"], strict=True)
                )
            )

    print()
    head = (
        f"{'set':<15} {'poses':>8} {'closed A':>9} {'closed B':>9} {'labels':>9} "
        f"{'round':>6} {'A poses/s':>10} {'B poses/s':>10} {'B/A':>6}"
    )
    print(head)
    print("-" * len(head))
    for s in SETS:
        sa = [run["sets"][s] for run in runs["A"]]
        sb = [run["sets"][s] for run in runs["B"]]
        hashes_a = {x["hash"] for x in sa} | {warm["A"]["sets"][s]["hash"]}
        hashes_b = {x["hash"] for x in sb} | {warm["B"]["sets"][s]["hash"]}
        if len(hashes_a) == 1 and hashes_a == hashes_b:
            same = "identical"
        else:
            same = "DIFFER"
        ra = [x["poses"] / x["best"] for x in sa]
        rb = [x["poses"] / x["best"] for x in sb]
        ratio = [b / a for a, b in zip(ra, rb, strict=True)]
        lead = (
            f"{s:<15} {sa[0]['poses']:>8} {sa[0]['closed']:>9.4f} {sb[0]['closed']:>9.4f} {same:>9}"
        )
        for r in range(args.rounds):
            print(
                f"{lead if r == 0 else '':<{len(lead)}} {r + 1:>6} {fmt_rate(ra[r]):>10} "
                f"{fmt_rate(rb[r]):>10} {ratio[r]:>6.3f}"
            )
        print(
            f"{'':<{len(lead)}} {'median':>6} {fmt_rate(statistics.median(ra)):>10} "
            f"{fmt_rate(statistics.median(rb)):>10} {statistics.median(ratio):>6.3f}"
        )
        if same == "DIFFER":
            print(f"{'':<{len(lead)}} label hashes: A {sorted(hashes_a)}, B {sorted(hashes_b)}")
    print(
        "poses/s: best of 3 calls per worker (k = 1e3); B/A > 1: B faster; labels: sha256 of "
        "the closure array, equal in every A and B worker"
    )


if __name__ == "__main__":
    main()
