"""``cablespan design FILE --out DIR``: optimise a robot's geometry by its ``[design]`` table.

Writes into DIR: ``best.toml`` (the best design, a validated robot file whose ``[source]`` says
where it came from), ``history.zarr`` (every evaluation: parameters, objective, feasibility),
``convergence.png``, ``design.rrd`` (candidate frames on a ``generation`` timeline, the best
highlighted) and ``summary.txt`` (the summary it prints). Running the same command again
continues the run from ``history.zarr`` (a larger ``--budget`` goes further).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..errors import ArgumentError, OutputError

__all__ = ["add_args", "run"]

DEFAULT_BUDGET = 400


def _integer_at_least(low: int):
    """An argparse ``type``: an integer ≥ ``low`` (else one line saying what was expected)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected an integer ≥ {low}, got {value}")
        return value

    return parse


_positive = _integer_at_least(1)
_seed = _integer_at_least(0)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "file",
        metavar="FILE",
        help='a robot file with a [design] table, or a design file (robot = "FILE", [design])',
    )
    p.add_argument("--out", required=True, metavar="DIR", help="the output directory")
    p.add_argument(
        "--budget",
        type=_positive,
        default=DEFAULT_BUDGET,
        metavar="N",
        help=f"the most evaluations, in whole generations (default {DEFAULT_BUDGET})",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="evaluate each generation on this Dask scheduler (tcp://HOST:8786)",
    )
    p.add_argument(
        "--seed", type=_seed, metavar="S", help="the optimiser's seed (default: a fresh one)"
    )
    p.add_argument(
        "--threads",
        type=_positive,
        metavar="N",
        help="designs evaluated at once in this process (default: the kernel's thread count)",
    )


def _progress(evaluations: int, budget: int, best: float) -> None:
    if sys.stderr.isatty():
        print(f"\r  {evaluations}/{budget} evaluations, best {best:.6g}", end="", file=sys.stderr,
              flush=True)  # fmt: skip


def run(args) -> int:
    from ..design import load_problem, write_best
    from ..design.search import run as search

    problem = load_problem(args.file)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ArgumentError("--out", f"expected a directory, got the file {out}")
    source = Path(args.file).resolve()
    if source.parent == out.resolve() and source.name in ("best.toml", "summary.txt"):
        raise ArgumentError("--out", f"{out} would overwrite the input {args.file}")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out}: cannot create the directory: {exc.strerror or exc}") from None
    store = out / "history.zarr"
    start = time.perf_counter()
    try:
        result = search(
            problem,
            budget=args.budget,
            seed=args.seed,
            scheduler=args.scheduler,
            threads=args.threads,
            out=store,
            progress=_progress,
        )
    except KeyboardInterrupt:
        print(
            f"\ncablespan design: interrupted; the evaluations so far are in {store}: run the "
            "same command to continue",
            file=sys.stderr,
        )
        return 130
    if sys.stderr.isatty():
        print(file=sys.stderr)
    written = [write_best(result, out / "best.toml"), store]
    written += _views(result, out)
    text = summary(result, time.perf_counter() - start, written)
    (out / "summary.txt").write_text(text, encoding="utf-8")
    print(text, end="")
    return 0


def _views(result, out: Path) -> list[Path]:
    import numpy as np

    from ..outputs.design_views import convergence_figure, design_recording

    p, h = result.problem, result.history
    fig = convergence_figure(
        h["objective"].values,
        h["feasible"].values,
        result.initial_value,
        out / "convergence.png",
        what=f"{p.label}, maximised",
        title=f"{p.robot.name}: {p.describe()}, {result.optimiser}, seed {result.seed}",
    )
    arrays = [p.arrays(x) for x in h["parameters"].values]
    A = np.array([a for a, _, _ in arrays]).reshape(len(arrays), p.robot.m, 3)
    B = np.array([b for _, b, _ in arrays]).reshape(len(arrays), p.robot.m, 3)
    rrd = design_recording(
        A, B, h["generation"].values, h["objective"].values, h["feasible"].values,
        p.table.box, out / "design.rrd", name=p.robot.name,
    )  # fmt: skip
    return [fig, rrd]


def summary(result, seconds: float, written) -> str:
    """The closing summary: objective, initial against best, evaluations, time, parameters."""
    p = result.problem
    gens = int(result.history["generation"].max()) + 1 if result.evaluations else 0
    ratio = (
        f" (×{result.best_value / result.initial_value:.3g})"
        if result.initial_value and result.initial_value > 0
        else ""
    )
    computed = result.evaluations - result.resumed
    rate = f", {computed / result.seconds:.3g} designs/s" if computed and result.seconds else ""
    lines = [
        f"design: {p.path} ({len(p.names)} parameters)",
        f"objective: {p.describe()}, on {len(p.positions)} {p.table.points} points"
        + (f" × {p.k} orientations" if p.k > 1 else ""),
        f"initial: {result.initial_value:.6g}",
        f"best:    {result.best_value:.6g}{ratio}",
        f"evaluations: {result.evaluations} in {gens} generations ({result.optimiser}, seed "
        f"{result.seed}; {result.resumed} from the store)",
        f"time: {seconds:.3g} s{rate}",
        *(f"note: {n}" for n in result.notes),
        "best parameters:",
        *(
            f"  {name} = {value:.6g}"
            for name, value in zip(p.names, result.best_parameters, strict=True)
        ),
        "wrote: " + ", ".join(str(w) for w in written),
    ]
    return "\n".join(lines) + "\n"
