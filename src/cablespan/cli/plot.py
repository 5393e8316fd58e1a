"""``cablespan plot STORE [--out DIR] [--format png|svg|pdf]``: redraw a sweep's figures.

The figures are drawn from the saved results store (``xarray.open_zarr``) without recomputing
anything; the robot is loaded from the file the store names (``robot_file``), or from ``--robot``.
A robot file whose hash differs from the store's ``robot_hash`` is reported, and drawn anyway.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import CablespanError
from ..plot import FORMATS, write_sweep_figures
from .info import load_quietly

HELP = "Redraw the figures of a saved sweep (results store) without recomputing."


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("store", metavar="STORE", help="results store written by cablespan sweep")
    parser.add_argument("--out", metavar="DIR", help="output directory (default: beside STORE)")
    parser.add_argument("--format", choices=FORMATS, default="png", help="file format (png)")
    parser.add_argument(
        "--robot", metavar="FILE", help="robot config (default: the store's robot_file)"
    )


def open_store(path: str | Path):
    """The sweep Dataset of a results store (lazy, ``xarray.open_zarr``)."""
    path = Path(path)
    try:
        from ..store import open_results
    except ImportError:  # pragma: no cover - the store module is optional here
        open_results = None
    if open_results is not None:
        return open_results(path)
    import xarray as xr

    if not path.exists():
        raise CablespanError(f"{path}: no such results store")
    return xr.open_zarr(path)


def run(args: argparse.Namespace) -> int:
    store = Path(args.store)
    if not store.exists():
        raise CablespanError(f"{store}: no such results store")
    ds = open_store(store)
    robot_file = args.robot or ds.attrs.get("robot_file")
    if not robot_file:
        raise CablespanError(f"{store}: the store names no robot_file; pass --robot FILE")
    if not Path(robot_file).is_file():
        raise CablespanError(f"{store}: robot file {robot_file} not found; pass --robot FILE")
    robot, _ = load_quietly(robot_file)
    want = ds.attrs.get("robot_hash")
    if want and getattr(robot, "source_hash", want) != want:
        print(f"note: {robot_file} has changed since the sweep (hash differs); drawing anyway")
    out = Path(args.out) if args.out else store.parent
    paths = write_sweep_figures(robot, ds, out, fmt=args.format)
    for p in paths:
        print(p)
    return 0
