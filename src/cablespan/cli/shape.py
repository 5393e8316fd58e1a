"""``cablespan shape STORE``: the workspace of a saved sweep as a shape, without recomputing it.

Refines the boundary of the store's workspace by bisection with the exact test, and reports the
grid and refined area (planar) or volume (spatial) and the connected components. It writes them
into the store (a ``component`` variable and the ``shape``, ``volume_grid``/``volume_refined``
or ``area_…`` and ``components`` attributes, which the results summary prints),
rewrites the store's recording beside it with the mesh (spatial) or the boundary line strips
(planar), and with ``--mesh`` writes the surface mesh (PLY, STL or OBJ). Examples::

    cablespan sweep robots/ipanema_1.toml --out out/ipanema_1.zarr
    cablespan shape out/ipanema_1.zarr --mesh out/ipanema_1.stl
    cablespan shape out/planar.zarr --tol 1e-8 --connectivity 8 --no-rrd

A separate subcommand rather than ``sweep --refine``: refinement reads a complete store (local,
resumed, or written on a cluster) and adds to it, so it can be rerun with another tolerance or
connectivity without recomputing the sweep. It costs seconds (about log2(step / tolerance)
exact tests per crossing edge; see the README), so it is not chunked: an interrupted run leaves
the store as it was, and the same command starts again.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import CablespanError
from .plot import load_store_robot, open_store, store_stem


def add_args(parser: argparse.ArgumentParser) -> None:
    from ..results.shape import DEFAULT_TOL

    parser.add_argument("store", metavar="STORE", help="results store written by cablespan sweep")
    parser.add_argument(
        "--tol",
        type=float,
        default=DEFAULT_TOL,
        metavar="TOL",
        help=f"bisection tolerance relative to the robot's scale (default {DEFAULT_TOL:g})",
    )
    parser.add_argument(
        "--connectivity",
        type=int,
        metavar="N",
        help="components: 4 or 8 (planar), 6 or 26 (spatial); default face-connected (4, 6)",
    )
    parser.add_argument(
        "--orientation",
        type=int,
        metavar="I",
        help="refine orientation I's constant-orientation workspace (default: the sweep's kind)",
    )
    parser.add_argument(
        "--mesh",
        action="append",
        metavar="FILE",
        help="write the surface mesh (spatial): .ply, .stl or .obj (repeatable)",
    )
    parser.add_argument(
        "--rrd",
        metavar="PATH",
        help="recording to write with the shape (default: NAME.rrd beside the store)",
    )
    parser.add_argument("--no-rrd", action="store_true", help="do not write the recording")
    parser.add_argument(
        "--robot", metavar="FILE", help="robot config (default: the store's robot_file)"
    )


def run(args: argparse.Namespace) -> int:
    from ..results.shape import store_shape, workspace_shape

    store = Path(args.store)
    if args.rrd and args.no_rrd:
        raise CablespanError("--rrd and --no-rrd: expected at most one of them")
    from ..outputs import MESH_FORMATS, write, write_mesh
    from ..outputs.shape_rrd import remember

    for m in args.mesh or []:
        if Path(m).suffix.lower() not in MESH_FORMATS:
            raise CablespanError(f"--mesh {m}: expected a {', '.join(MESH_FORMATS)} file")
    if not store.exists():
        raise CablespanError(f"{store}: no such results store")
    ds = open_store(store)
    robot = load_store_robot(ds, store, args.robot)
    shape = workspace_shape(
        ds, robot, tol=args.tol, connectivity=args.connectivity, orientation=args.orientation
    )
    if shape.mesh is None and args.mesh:
        raise CablespanError(f"--mesh: a {robot.motion} workspace has no surface mesh")
    store_shape(store, shape)
    print(shape)
    print(
        f"{'cost':<10} {shape.evaluations} exact tests, {shape.elapsed:.2f} s; "
        f"{len(shape.boundary_points)} boundary points"
        + ("" if shape.mesh is None else f", mesh {len(shape.mesh.faces)} triangles")
    )
    print(f"store      {store}  (variable component, attrs shape)")
    for m in args.mesh or []:
        print(f"mesh       {write_mesh(shape, m)}")
    if not args.no_rrd and shape.kind != "orientation":
        rrd = Path(args.rrd) if args.rrd else store.parent / f"{store_stem(store)}.rrd"
        remember(shape)  # the recording logs this shape instead of computing it again
        for path in write("rerun", robot, open_store(store), rrd):
            print(f"recording  {path}  (open: rerun FILE)")
    return 0
