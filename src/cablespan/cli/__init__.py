"""The ``cablespan`` command line: one module per subcommand, each with ``add_args`` and ``run``."""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import CablespanError
from ..version import __version__

#: subcommand name -> module in this package (each defines HELP, add_args(parser), run(args))
SUBCOMMANDS = {
    "grasp": "grasp",
    "info": "info",
    "check": "check",
    "sweep": "sweep",
    "record": "record",
    "plot": "plot",
    "shape": "shape",
    "import": "import_",
    "export": "export",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cablespan",
        description="Wrench-closure workspaces of cable-driven parallel robots "
        "(seed cone-distance algorithm).",
    )
    parser.add_argument("--version", action="version", version=f"cablespan {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, module_name in SUBCOMMANDS.items():
        module = importlib.import_module(f"{__name__}.{module_name}")
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_args(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (0 success, 1 a domain error, 2 a usage error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except CablespanError as exc:
        print(f"cablespan {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print(
            f"cablespan {args.command}: error: out of memory; for large sweeps write a results "
            "store with --out (it is computed chunk by chunk)",
            file=sys.stderr,
        )
        return 1


#: Exit statuses of an interrupted run (SIGINT, SIGTERM): :func:`entry` ends the process at once.
INTERRUPTED = (130, 143)


def entry() -> None:  # pragma: no cover - exercised by the real-process tests
    """The console script: :func:`main`, then exit. After an interruption the process ends at
    once (``os._exit``, streams flushed): everything it wrote is already whole or removed, and
    the interpreter's shutdown (joining worker and writer threads) took up to 18 s on a loaded
    machine after Ctrl-C, while the user waits for the prompt."""
    import os

    code = main()
    if code in INTERRUPTED:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    entry()
