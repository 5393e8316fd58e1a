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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
