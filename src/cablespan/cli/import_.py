"""``cablespan import caspr BODIES.xml CABLES.xml``: a robot file from another tool's model.

Also the pieces ``import`` and ``export`` share: one sub-subcommand per format (``caspr``), and
the hint that ``--force`` overwrites an existing output.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ..errors import OutputError
from .paths import Output, check_inputs, check_outputs, check_readable

#: The file formats of ``cablespan import`` and ``export``: name -> one line of help.
FORMATS = {"caspr": "CASPR's bodies and cables XML (darwinlau/CASPR)"}


def format_parser(
    parser: argparse.ArgumentParser,
    name: str,
    run: Callable[[argparse.Namespace], int],
    *,
    description: str,
) -> argparse.ArgumentParser:
    """Add the sub-subcommand ``name`` (a file format) to ``parser``; it runs ``run(args)``. Its
    one-line help is the format's, in :data:`FORMATS` (the same for import and export)."""
    sub = getattr(parser, "_formats", None)
    if sub is None:
        sub = parser.add_subparsers(dest="format", metavar="FORMAT", required=True)
        parser._formats = sub
    p = sub.add_parser(name, help=FORMATS[name], description=description)
    p.set_defaults(_format_run=run)
    return p


def run_format(args: argparse.Namespace) -> int:
    """Run the sub-subcommand chosen on the command line."""
    return args._format_run(args)


@contextmanager
def force_hint() -> Iterator[None]:
    """Turn "exists; not overwritten" into the same error saying what overwrites it."""
    from ..interop.caspr import OutputExistsError  # the model's imports: not for --help

    try:
        yield
    except OutputExistsError as exc:
        raise OutputError(f"{exc} (--force overwrites it)") from None


def add_args(parser: argparse.ArgumentParser) -> None:
    p = format_parser(
        parser,
        "caspr",
        _run_caspr,
        description="Import a single-link CASPR model (its *_bodies.xml and *_cables.xml) as a "
        "validated cablespan robot file: motion, cables (anchors, attachments, tension limits), "
        "platform mass, com and inertia, a default sweep from the joint range, and [source].",
    )
    p.add_argument("bodies", metavar="BODIES.xml", help="CASPR bodies file (links, joint, mass)")
    p.add_argument("cables", metavar="CABLES.xml", help="CASPR cables file (cable sets)")
    p.add_argument(
        "--cable-set",
        metavar="NAME",
        default=None,
        help="cable set to import (default: the file's default_cable_set; the sets are listed)",
    )
    p.add_argument(
        "--out",
        metavar="FILE.toml",
        default=None,
        help="write the robot file here (default: print it); the robot is named after it",
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing --out file")


def _run_caspr(args: argparse.Namespace) -> int:
    inputs = {"BODIES.xml": args.bodies, "CABLES.xml": args.cables}
    check_inputs(inputs)
    check_readable(inputs)  # before the importer's imports (the model: numpy, pydantic)
    out = None if args.out is None else Path(args.out)
    check_outputs({}, [Output("--out", out)])  # not a device or FIFO (inputs: write_text_atomic)
    name = None if out is None else out.stem
    from ..interop.caspr import import_caspr, write_text_atomic

    result = import_caspr(args.bodies, args.cables, cable_set=args.cable_set, name=name)
    if args.cable_set is None:
        print(
            f"cable sets in {args.cables}: {result.model.describe_sets()}; "
            f"importing {result.cable_set!r}",
            file=sys.stderr,
        )
    # the output file, or (printed) the cable set the robot comes from
    where = out if out is not None else f"{args.cables} (cable set {result.cable_set!r})"
    for w in result.warnings:
        print(f"cablespan import: warning: {where}: {w}", file=sys.stderr)
    if out is None:
        sys.stdout.write(result.text)
        return 0
    with force_hint():
        write_text_atomic(out, result.text, force=args.force, inputs=(args.bodies, args.cables))
    r = result.robot
    print(f"wrote {out}: {r.name}, {r.motion}, {r.m} cables (cable set {result.cable_set!r})")
    return 0


run = run_format
