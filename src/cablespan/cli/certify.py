"""``cablespan certify FILE``: a certified workspace — boxes proven inside / outside, a bracket.

Branch and bound over the robot's sweep box on a criterion's margin with a proven bound on how
far it moves over a box (:mod:`cablespan.certify`). Prints the volume (area) bracket, the box
counts and the time. With ``--out STORE`` it writes the boxes and their labels as a Zarr store
(attrs: what was proven), the recording ``NAME.rrd`` (inside green, undetermined amber,
outside hidden) and the figure ``NAME.png`` beside it (``--no-rrd`` / ``--no-figure`` to skip).
Examples::

    cablespan certify robots/planar_basic.toml --theta 0
    cablespan certify robots/ipanema_1.toml --tol 0.02 --out out/ipanema_1_certified.zarr
    cablespan certify robots/cogiro.toml --criterion static --out out/cogiro_static.zarr
    cablespan certify robots/ipanema_1.toml --scheduler tcp://head:8786

No output may be an input or another output (checked before any work); the recording and the
figure are written first, the store last, each whole or not at all.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..errors import CablespanError
from .info import load_quietly
from .paths import Output, check_outputs, robot_files


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="robot config, e.g. robots/ipanema_1.toml")
    parser.add_argument(
        "--criterion",
        default="closure",
        choices=("closure", "static", "feasible"),
        help="the workspace to certify (default closure)",
    )
    parser.add_argument(
        "--tol",
        type=float,
        metavar="L",
        help="undetermined boxes are not cut below this edge, in m "
        "(default 0.002 × the robot's size)",
    )
    parser.add_argument(
        "--max-boxes", type=int, metavar="N", help="budget of box margins (default 4,000,000)"
    )
    parser.add_argument(
        "--split",
        choices=("cost", "widest"),
        default="cost",
        help="bisect an undetermined box along the edge that costs its proof most (default; "
        "boxes near a flat face become slabs) or along its widest edge",
    )
    parser.add_argument(
        "--theta",
        type=float,
        nargs="+",
        metavar="DEG",
        help="planar: one orientation θ, or θ_min θ_max (a box: the total workspace), degrees "
        "(default: the sweep's)",
    )
    parser.add_argument(
        "--rpy",
        type=float,
        nargs="+",
        metavar="DEG",
        help="spatial: roll pitch yaw (one orientation) or r_min r_max p_min p_max y_min y_max "
        "(a box: the total workspace), degrees (default: the sweep's)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="decide each level's boxes as tasks on this Dask scheduler, e.g. tcp://HOST:8786 "
        "(the same labels as in this process)",
    )
    parser.add_argument("--out", metavar="STORE", help="write the certificate (Zarr store)")
    parser.add_argument("--no-rrd", action="store_true", help="with --out: no recording")
    parser.add_argument("--no-figure", action="store_true", help="with --out: no figure")


def _orientations(args, robot):
    import numpy as np

    from ..model.orientation import from_rpy

    if args.theta is not None and args.rpy is not None:
        raise CablespanError("--theta and --rpy: expected at most one of them")
    if args.theta is not None:
        if robot.motion != "planar":
            raise CablespanError(f"--theta: a {robot.motion} robot has no θ (planar only)")
        if len(args.theta) not in (1, 2) or not all(math.isfinite(v) for v in args.theta):
            raise CablespanError("--theta: expected one or two finite angles (degrees)")
        t = np.radians(args.theta)
        return float(t[0]) if len(t) == 1 else t
    if args.rpy is not None:
        if robot.motion != "spatial":
            raise CablespanError(f"--rpy: a {robot.motion} robot has no roll/pitch/yaw")
        if len(args.rpy) not in (3, 6) or not all(math.isfinite(v) for v in args.rpy):
            raise CablespanError("--rpy: expected 3 or 6 finite angles (degrees)")
        a = np.radians(args.rpy)
        return from_rpy(*a) if len(a) == 3 else a.reshape(3, 2)
    return None


def run(args: argparse.Namespace) -> int:
    robot, notes = load_quietly(args.file)
    for note in notes:
        print(f"warning: {note}")
    store = Path(args.out) if args.out else None
    rrd = png = None
    if store is not None:
        stem = store.name[: -len(".zarr")] if store.name.endswith(".zarr") else store.name
        rrd = None if args.no_rrd else store.parent / f"{stem}.rrd"
        png = None if args.no_figure else store.parent / f"{stem}.png"
        outputs = [Output("--out", store, tree=True), Output("--rrd", rrd), Output("figure", png)]
        check_outputs(robot_files(args.file), outputs)
    if args.tol is not None and not (math.isfinite(args.tol) and args.tol > 0):
        raise CablespanError(f"--tol: expected a length > 0 (m), got {args.tol:g}")
    if args.max_boxes is not None and args.max_boxes < 1:
        raise CablespanError(f"--max-boxes: expected a whole number ≥ 1, got {args.max_boxes}")
    from ..certify import certify

    cert = certify(
        robot,
        criterion=args.criterion,
        orientations=_orientations(args, robot),
        tol=args.tol,
        max_boxes=args.max_boxes,
        scheduler=args.scheduler,
        split=args.split,
    )
    print(cert)
    if store is None:
        return 0
    from ..certify.store import write_store

    if rrd is not None:
        from ..outputs.certify_views import write_certificate_recording

        print(f"recording  {write_certificate_recording(robot, cert, rrd)}  (open: rerun FILE)")
    if png is not None:
        from ..outputs.certify_views import write_certificate_figure

        print(f"figure     {write_certificate_figure(cert, png, robot)}")
    print(f"store      {write_store(cert, store, robot)}  (variables boxes, label)")
    return 0
