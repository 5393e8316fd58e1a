"""The main job, run by ``make demo``: everything a newcomer should see, written into ``--out``.

1. The seed paper's grasp examples (Section V): seven distances per grasp and a Fig. 2 bar chart.
2. Once sweeps exist: a sweep of a shipped robot, writing the results store, ``.rrd`` and plots.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    steps = [[sys.executable, str(HERE / "seed_examples.py"), "--out", str(args.out)]]
    for cmd in steps:
        print("+", " ".join(cmd), flush=True)
        status = subprocess.call(cmd)
        if status:
            return status
    return 0


if __name__ == "__main__":
    sys.exit(main())
