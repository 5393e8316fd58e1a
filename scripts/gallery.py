"""Regenerate the gallery: one screenshot per kind of recording and one of each figure.

    python scripts/gallery.py [--out docs/gallery] [--work DIR] [--wait 900] [--only PICTURE...]

Runs the commands of :data:`SWEEPS` and :data:`COMMANDS` (small grids, a motion, a certificate,
a design: a few minutes; a ``--work`` directory of an earlier run is resumed), takes a screenshot
of each
recording in the real rerun web viewer (``scripts/screenshot_recording.py``: headless Chromium,
polled until the viewer has drawn it), downscales every picture to at most :data:`WIDTH` pixels
wide as a palette PNG (about 150 KB at most), and writes them to ``--out`` with ``docs/gallery.md``
listing each with what it shows and the command that made it (``--only``: retake those pictures,
keep the others). A tool to look at the outputs after
a change, not a test; needs Playwright and Chromium (see screenshot_recording.py), and
scikit-image (the ``shape`` extra).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
WIDTH = 1000

#: (stem, robot file, extra sweep arguments)
SWEEPS = (
    ("ipanema_1", "ipanema_1.toml", ["--resolution", "0.25"]),
    ("planar_basic", "planar_basic.toml", ["--distances"]),
    ("cogiro", "cogiro.toml", ["--resolution", "0.5"]),
    ("ipanema_1_platform", "ipanema_1_platform.toml",
     ["--criterion", "closure,interference", "--resolution", "0.25"]),
    ("planar_crossing", "planar_crossing.toml", ["--criterion", "closure,interference"]),
    ("ipanema_2_dynamic", "ipanema_2_dynamic.toml", ["--resolution", "0.5"]),
)  # fmt: skip

#: the other commands, after the sweeps: argument lists of ``cablespan``, W the work directory
COMMANDS = (
    ["shape", "W/ipanema_1.zarr"],  # rewrites ipanema_1.rrd with the refined mesh
    ["record", "robots/ipanema_2.toml", "--poses", "robots/examples/ipanema_2_motion.csv",
     "--criterion", "dynamic", "--out", "W/ipanema_2_motion.rrd"],
    ["certify", "docs/examples/sliver.toml", "--tol", "0.0005",
     "--out", "W/sliver_certified.zarr"],
    ["certify", "robots/ipanema_1.toml", "--tol", "0.001", "--max-boxes", "300000",
     "--out", "W/ipanema_1_certified.zarr"],
    ["design", "robots/examples/point_xz_3_design.toml", "--out", "W/design",
     "--budget", "90", "--seed", "0"],
)  # fmt: skip

#: what those commands write and would refuse to overwrite: removed first (a rerun of --work)
FRESH = ("ipanema_2_motion.rrd", "ipanema_2_motion_tensions.csv", "ipanema_2_motion_tensions.png",
         "sliver_certified.zarr", "sliver_certified.rrd", "sliver_certified.png",
         "ipanema_1_certified.zarr", "ipanema_1_certified.rrd",
         "ipanema_1_certified.png")  # fmt: skip

#: (picture, source file in the work directory, screenshot step or None for a figure, what it
#: shows, the command that made the source)
ITEMS = (
    ("rrd_spatial_shape.png", "ipanema_1.rrd", 0,
     "IPAnema 1's closed region as the refined translucent mesh of `cablespan shape`, "
     "the cables blue, the platform at the centre",
     "cablespan sweep robots/ipanema_1.toml --out W/ipanema_1.zarr --resolution 0.25 && "
     "cablespan shape W/ipanema_1.zarr"),
    ("rrd_planar_set.png", "planar_basic.rrd", 0,
     "a planar sweep over 7 orientations: the per-orientation and total views, the closed "
     "fraction and θ per step, the legend and the summary",
     "cablespan sweep robots/planar_basic.toml --out W/planar_basic.zarr --distances"),
    ("rrd_static.png", "cogiro.rrd", 0,
     "CoGiRo's statically feasible region as the grid's surface (workspace/surface)",
     "cablespan sweep robots/cogiro.toml --out W/cogiro.zarr --resolution 0.5"),
    ("rrd_interference.png", "ipanema_1_platform.rrd", 0,
     "closure and interference: the table (an obstacle), the plate platform and the marker "
     "where the clearance is smallest",
     "cablespan sweep robots/ipanema_1_platform.toml --criterion closure,interference "
     "--out W/ipanema_1_platform.zarr --resolution 0.25"),
    ("rrd_breakdown.png", "ipanema_1_platform_breakdown.rrd", 0,
     "the breakdown recording: where closure holds but a cable collides",
     "(written by the interference sweep above)"),
    ("rrd_trajectory_step6.png", "crossing.rrd", 6,
     "a trajectory whose cables cross: step 6 reads \"closed but colliding\", not \"open\"",
     "cablespan record robots/planar_crossing.toml --poses W/path.csv "
     "--criterion closure,interference --out W/crossing.rrd; "
     "screenshot_recording.py --step 6"),
    ("rrd_breakdown_planar.png", "planar_crossing_breakdown.rrd", 0,
     "the planar breakdown: where closure holds but the cables cross, outlined, as cells",
     "cablespan sweep robots/planar_crossing.toml --criterion closure,interference "
     "--out W/planar_crossing.zarr"),
    ("rrd_dynamic.png", "ipanema_2_dynamic.rrd", 0,
     "IPAnema 2's dynamic-feasible region; the summary names the required acceleration box "
     "and twist",
     "cablespan sweep robots/ipanema_2_dynamic.toml --resolution 0.5 "
     "--out W/ipanema_2_dynamic.zarr"),
    ("rrd_motion.png", "ipanema_2_motion.rrd", 0,
     "a timed motion of IPAnema 2 (641 steps at 100 Hz): the robot at the first step, the "
     "tensions and the capacity margin against time, the fast segment failing",
     "cablespan record robots/ipanema_2.toml --poses robots/examples/ipanema_2_motion.csv "
     "--criterion dynamic --out W/ipanema_2_motion.rrd"),
    ("rrd_certify.png", "sliver_certified.rrd", 0,
     "a certificate: boxes proven inside (green), undetermined (amber)",
     "cablespan certify docs/examples/sliver.toml --tol 0.0005 --out W/sliver_certified.zarr"),
    ("rrd_certify_spatial.png", "ipanema_1_certified.rrd", 0,
     "IPAnema 1's certified closure workspace: the inside boxes green, the undetermined layer "
     "a few millimetres thick as amber dots (one per box), the outside hidden",
     "cablespan certify robots/ipanema_1.toml --tol 0.001 --max-boxes 300000 "
     "--out W/ipanema_1_certified.zarr"),
    ("rrd_design.png", "design/design.rrd", 0,
     "a design run: the candidate frames of each generation, the best one orange",
     "cablespan design robots/examples/point_xz_3_design.toml --out W/design --budget 90 "
     "--seed 0"),
    ("fig_slices_spatial.png", "ipanema_1_slices.png", None,
     "orthogonal slices through the closed region and its 3-D surface",
     "(written by the IPAnema 1 sweep)"),
    ("fig_slices_static.png", "cogiro_slices.png", None,
     "CoGiRo's feasible region: slices and 3-D surface", "(written by the CoGiRo sweep)"),
    ("fig_capacity_margin.png", "cogiro_capacity_margin.png", None,
     "the capacity margin map, with the anchors and the boundary",
     "(written by the CoGiRo sweep)"),
    ("fig_workspace_planar.png", "planar_basic_workspace.png", None,
     "the planar total workspace with its refined boundary", "(written by the planar sweep)"),
    ("fig_orientations.png", "planar_basic_orientations.png", None,
     "the workspace at each orientation of the set", "(written by the planar sweep)"),
    ("fig_distance.png", "planar_basic_distance.png", None,
     "the distance to closure outside the workspace", "(written by the planar sweep)"),
    ("fig_breakdown.png", "ipanema_1_platform_breakdown.png", None,
     "where closure holds but the cables collide", "(written by the interference sweep)"),
    ("fig_interference_slices.png", "ipanema_1_platform_slices.png", None,
     "the closure-and-interference-free region: slices and 3-D surface",
     "(written by the interference sweep)"),
    ("fig_breakdown_planar.png", "planar_crossing_breakdown.png", None,
     "the planar breakdown map", "(written by the planar interference sweep)"),
    ("fig_dynamic_slices.png", "ipanema_2_dynamic_slices.png", None,
     "the dynamic-feasible region; the title names the acceleration box and the twist",
     "(written by the dynamic sweep)"),
    ("fig_motion_tensions.png", "ipanema_2_motion_tensions.png", None,
     "the motion's cable tensions and capacity margin; the failing steps shaded",
     "(written by the motion recording)"),
    ("fig_certify.png", "sliver_certified.png", None,
     "the certificate's boxes", "(written by cablespan certify)"),
    ("fig_certify_spatial.png", "ipanema_1_certified.png", None,
     "a spatial certificate's boxes met by three slices z = const",
     "(written by cablespan certify of IPAnema 1)"),
    ("fig_design_convergence.png", "design/convergence.png", None,
     "the design run's convergence: every evaluation and the best so far",
     "(written by cablespan design)"),
)  # fmt: skip


def run(cmd: list[str]) -> None:
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def shrink(src: Path, dst: Path) -> None:
    """Downscale to at most :data:`WIDTH` px wide, as a 256-colour PNG."""
    from PIL import Image

    with Image.open(src) as im:
        im = im.convert("RGB")
        if im.width > WIDTH:
            im = im.resize((WIDTH, round(im.height * WIDTH / im.width)), Image.LANCZOS)
        im.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(dst, optimize=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "gallery")
    parser.add_argument("--work", type=Path, help="work directory (default: a temporary one)")
    parser.add_argument("--wait", type=float, default=900.0, help="longest wait per screenshot")
    parser.add_argument("--chromium", help="Chromium executable (default: found on PATH)")
    parser.add_argument(
        "--only", nargs="+", metavar="PICTURE",
        help="retake only these pictures (e.g. rrd_breakdown.png); the others are kept",
    )  # fmt: skip
    args = parser.parse_args(argv)
    work = args.work or Path(tempfile.mkdtemp(prefix="cablespan-gallery-"))
    work.mkdir(parents=True, exist_ok=True)
    cli = [sys.executable, "-m", "cablespan"]
    for stem, robot, extra in SWEEPS:
        store = work / f"{stem}.zarr"
        run([*cli, "sweep", str(ROOT / "robots" / robot), "--out", str(store), "--force", *extra])
    for stale in FRESH:  # outputs the commands refuse to overwrite, from an earlier run
        path = work / stale
        shutil.rmtree(path) if path.is_dir() else path.unlink(missing_ok=True)
    for args_ in COMMANDS:
        argv_ = [str(work / a[2:]) if a.startswith("W/") else a for a in args_]
        argv_ = [str(ROOT / a) if a.startswith(("robots/", "docs/")) else a for a in argv_]
        run([*cli, *argv_])
    poses = work / "path.csv"
    poses.write_text("x,y,theta_deg\n" + "".join(f"0.5,{0.2 + 0.1 * k:.1f},0\n" for k in range(8)))
    (work / "crossing.rrd").unlink(missing_ok=True)
    run([*cli, "record", str(ROOT / "robots" / "planar_crossing.toml"), "--poses", str(poses),
         "--criterion", "closure,interference", "--out", str(work / "crossing.rrd")])  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Gallery",
        "",
        "What the recordings (in rerun's web viewer) and the figures look like, regenerated by",
        "`python scripts/gallery.py` (W is its work directory; pictures downscaled). Open a",
        "recording yourself with `rerun W/NAME.rrd`.",
        "",
    ]
    for picture, source, step, what, command in ITEMS:
        src = work / source
        if args.only and picture not in args.only:  # kept as it is, still listed
            lines += [f"## {picture}", "", f"![{what}](gallery/{picture})", "",
                      f"{what[0].upper()}{what[1:]}. `{command}`", ""]  # fmt: skip
            continue
        if step is not None:
            shot = work / f"shot_{picture}"
            cmd = [sys.executable, str(HERE / "screenshot_recording.py"), str(src), "--out",
                   str(shot), "--wait", str(args.wait), "--step", str(step)]  # fmt: skip
            if args.chromium:
                cmd += ["--chromium", args.chromium]
            run(cmd)
            src = shot
        if not src.is_file():
            print(f"gallery: {src} was not written; skipped", file=sys.stderr)
            continue
        shrink(src, args.out / picture)
        lines += [f"## {picture}", "", f"![{what}](gallery/{picture})", "",
                  f"{what[0].upper()}{what[1:]}. `{command}`", ""]  # fmt: skip
    (args.out.parent / "gallery.md").write_text("\n".join(lines))
    if args.work is None:
        shutil.rmtree(work, ignore_errors=True)
    print(f"gallery: {args.out}, {args.out.parent / 'gallery.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
