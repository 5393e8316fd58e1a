"""``cablespan sweep`` in-process through main(): options, summary, one-line errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from cablespan.cli import main

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def _sweep(capsys, *args):
    code = main(["sweep", *map(str, args), "--progress", "log"])
    out, err = capsys.readouterr()
    return code, out, err


def test_grid_and_rpy_grid_options_reach_the_store(tmp_path, capsys):
    out = tmp_path / "s.zarr"
    code, text, err = _sweep(
        capsys, ROBOTS / "ipanema_1.toml", "--x", -1, 1, "--y", -1, 1, "--z", 1, 2,
        "--count", 3, "--roll-deg-range", -5, 5, 2, "--yaw-deg-range", 0, 10, 2,
        "--kind", "maximal", "--workers", 1, "--chunk-size", 7, "--out", out,
    )  # fmt: skip
    assert code == 0, err
    assert "maximal workspace" in text and "volume m³" in text and "poses/s" in text
    assert "sweep: 108/108 poses (100.0 %)" in err  # log lines when not on a terminal
    ds = xr.open_zarr(out)
    assert dict(ds.sizes) == {"x": 3, "y": 3, "z": 3, "orientation": 4, "quat": 4}
    np.testing.assert_allclose(np.degrees(ds["roll"].values), [-5, -5, 5, 5], atol=1e-9)
    np.testing.assert_allclose(np.degrees(ds["yaw"].values), [0, 10, 0, 10], atol=1e-9)
    params = json.loads(ds.attrs["sweep"])
    assert params["chunk_size"] == 7 and params["kind"] == "maximal"


def test_pose_file_and_orientation_kind(tmp_path, capsys):
    csv = tmp_path / "p.csv"
    csv.write_text("x,y\n0.1,0.2\n0.3,0.4\n")
    code, text, err = _sweep(
        capsys, ROBOTS / "kntu_planar.toml", "--poses", csv, "--theta-range-deg", -10, 10, 3,
        "--kind", "total", "--distances",
    )  # fmt: skip
    assert code == 0, err
    assert "6 = 2 positions × 3 orientations" in text
    code, text, err = _sweep(
        capsys, ROBOTS / "ipanema_1.toml", "--at", 0, 0, 1.5, "--kind", "orientation",
        "--tilt-deg", 20, "--tilt-count", 5,
    )  # fmt: skip
    assert code == 0, err
    assert "of 5 orientations" in text


def test_so3_count(tmp_path, capsys):
    code, _, err = _sweep(
        capsys, ROBOTS / "ipanema_1.toml", "--count", 2, "--so3", 6, "--kind", "total",
        "--out", tmp_path / "o.zarr",
    )  # fmt: skip
    assert code == 0, err
    q = xr.open_zarr(tmp_path / "o.zarr")["quaternion"].values
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0)
    assert len(np.unique(np.round(q, 9), axis=0)) == 6
    assert math.isclose(float(q[:, 3].min()), float(np.abs(q[:, 3]).min()))  # w ≥ 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["ipanema_1.toml", "--theta-deg", "5"], "--theta-deg: only for planar robots"),
        (["kntu_planar.toml", "--z", "0", "1"], "--z: a planar robot"),
        (["kntu_planar.toml", "--so3", "4"], "--so3: only for spatial robots"),
        (["planar_basic.toml", "--kind", "constant"], "needs one orientation"),
        (["kntu_planar.toml", "--count", "3", "--resolution", "0.1"], "--count: cannot be"),
        (["kntu_planar.toml", "--kind", "orientation"], "one position"),
        (["kntu_planar.toml", "--at", "0", "0", "--count", "3"], "--at: cannot be combined"),
        (["ipanema_1.toml", "--so3", "3", "--tilt-deg", "5"], "cannot be combined"),
        (["ipanema_1.toml", "--tilt-count", "3"], "needs --tilt-deg"),
        (["point_xz_3cables.toml", "--theta-deg", "3"], "only for planar robots"),
        (["kntu_planar.toml", "--resolution", "-1"], "step > 0"),
        (["kntu_planar.toml", "--workers", "0"], "--workers"),
        (["kntu_planar.toml", "--poses", "missing.csv"], "cannot read"),
        (["missing.toml"], "missing.toml"),
    ],
)
def test_bad_options_are_one_line(capsys, args, message):
    code, _, err = _sweep(capsys, ROBOTS / args[0], *args[1:])
    assert code == 1
    lines = err.strip().splitlines()
    assert lines[-1].startswith("cablespan sweep: error: ") and message in lines[-1], err
    assert "Traceback" not in err


def test_sweep_writes_recording_and_figures_beside_the_store(tmp_path, capsys):
    import rerun.chunk as rc
    from PIL import Image

    store = tmp_path / "run" / "point.zarr"
    code, out, err = _sweep(
        capsys, ROBOTS / "point_xz_4cables.toml", "--out", store, "--resolution", "0.05"
    )
    assert code == 0, err
    rrd = tmp_path / "run" / "point.rrd"  # named after the store
    fig = tmp_path / "run" / "point_workspace.png"
    assert f"recording  {rrd}" in out and f"figure     {fig}" in out
    ds = xr.open_zarr(store)
    # The recording holds one workspace point per swept position, read with rerun's reader.
    counts = {}
    for chunk in rc.RrdReader(rrd).stream():
        counts[chunk.entity_path] = counts.get(chunk.entity_path, 0) + chunk.num_rows
    assert "/workspace/closure" in counts and "/world/frame/anchors" in counts
    with Image.open(fig) as im:
        assert im.size[0] > 400 and im.size[1] > 300
    assert ds.closure.size == ds.x.size * ds.y.size


def test_sweep_refuses_unwritable_recording_before_work(tmp_path, capsys):
    blocker = tmp_path / "afile"
    blocker.write_text("not a directory")
    code, out, err = _sweep(
        capsys, ROBOTS / "point_xz_4cables.toml", "--rrd", blocker / "x.rrd", "--resolution", "0.1"
    )
    assert code == 1
    assert err.strip().splitlines()[-1] == (
        f"cablespan sweep: error: {blocker / 'x.rrd'}: expected a writable file path, "
        f"found {blocker} in the way"
    )
    assert "robot " not in out  # refused before the sweep ran


def test_sweep_without_out_writes_no_artefacts(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _out, err = _sweep(capsys, ROBOTS / "point_xz_4cables.toml", "--resolution", "0.1")
    assert code == 0, err
    assert list(tmp_path.iterdir()) == []


def test_resume_adopts_the_stores_chunk_size(tmp_path, capsys):
    store = tmp_path / "s.zarr"
    robot = ROBOTS / "point_xz_4cables.toml"
    code, _, err = _sweep(capsys, robot, "--out", store, "--resolution", "0.05", "--chunk-size", 97)
    assert code == 0, err
    # The same sweep without --chunk-size (as after a cluster run) resumes instead of refusing.
    code, _, err = _sweep(capsys, robot, "--out", store, "--resolution", "0.05", "--no-plots")
    assert code == 0, err
    assert "resumed:" in err
    assert json.loads(xr.open_zarr(store).attrs["sweep"])["chunk_size"] == 97


def test_two_stores_in_one_directory_keep_their_own_outputs(tmp_path, capsys):
    robot = ROBOTS / "point_xz_4cables.toml"
    assert _sweep(capsys, robot, "--out", tmp_path / "a.zarr", "--resolution", "0.1")[0] == 0
    before = (tmp_path / "a.rrd").read_bytes()
    assert _sweep(capsys, robot, "--out", tmp_path / "b.zarr", "--resolution", "0.05")[0] == 0
    assert (tmp_path / "a.rrd").read_bytes() == before
    assert {p.name for p in tmp_path.glob("*.png")} == {"a_workspace.png", "b_workspace.png"}


@pytest.mark.parametrize(
    ("flag", "where", "message"),
    [
        ("--plots", "/proc/plots", "/proc/plots: cannot write here (/proc: "),
        ("--rrd", "/proc/x.rrd", "/proc/x.rrd: cannot write here (/proc: "),
        ("--rrd", "DIR", "expected a file path, found an existing directory"),
    ],
)
def test_artefact_paths_are_probed_before_any_work(tmp_path, capsys, flag, where, message):
    where = str(tmp_path) if where == "DIR" else where
    store = tmp_path / "s.zarr"
    args = [ROBOTS / "point_xz_4cables.toml", "--out", store, flag, where, "--resolution", "0.1"]
    code, out, err = _sweep(capsys, *args)
    assert code == 1
    assert message in err.strip().splitlines()[-1]
    assert not store.exists() and "robot " not in out


@pytest.mark.parametrize(("on", "off"), [("--rrd", "--no-rrd"), ("--plots", "--no-plots")])
def test_artefact_flag_and_its_negation_conflict(tmp_path, capsys, on, off):
    args = [ROBOTS / "point_xz_4cables.toml", on, tmp_path / "x", off, "--resolution", "0.1"]
    code, _, err = _sweep(capsys, *args)
    assert code == 1
    assert err.strip().splitlines()[-1].endswith(f"{on} and {off}: expected at most one of them")
