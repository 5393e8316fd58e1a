"""``cablespan export caspr FILE.toml DIR``: a robot file as another tool's model."""

from __future__ import annotations

import argparse

from .import_ import force_hint, format_parser, run_format
from .paths import check_inputs, check_readable, robot_files


def add_args(parser: argparse.ArgumentParser) -> None:
    p = format_parser(
        parser,
        "caspr",
        _run_caspr,
        description="Write FILE.toml as CASPR's <stem>_bodies.xml and <stem>_cables.xml in DIR "
        "(created if needed; the stem is [source].file's, else the robot's name). Attachments "
        "are written relative to the joint frame; the joint range is the default sweep's.",
    )
    p.add_argument("file", metavar="FILE.toml", help="robot file, e.g. robots/ipanema_1.toml")
    p.add_argument("dir", metavar="DIR", help="output folder")
    p.add_argument("--force", action="store_true", help="overwrite existing files in DIR")


def _run_caspr(args: argparse.Namespace) -> int:
    check_inputs(robot_files(args.file))
    check_readable({"robot file": args.file})
    from ..interop.caspr import export_caspr  # the model's imports: after the file check

    with force_hint():
        bodies, cables = export_caspr(args.file, args.dir, force=args.force)
    print(f"wrote {bodies} and {cables}")
    return 0


run = run_format
