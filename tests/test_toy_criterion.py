"""The criterion seam, end to end, with a criterion that exists only in this file.

"Every cable shorter than L" (``short_cables``) is described by a
:class:`cablespan.criteria.Criterion` and registered here; nothing in ``src/`` knows it. It runs
through the sweep driver, the results store (written, resumed, refused for another criterion),
the summary, the ``.rrd`` recording (read back with rerun's reader) and the figures, the same
code paths as wrench closure. The truth it is checked against is numpy on the robot's anchors
and attachments, independent of the pipeline.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.image import imread

from cablespan.cli import main
from cablespan.criteria import (
    LABEL_HOLDS,
    LABEL_INVALID,
    LABEL_NOT,
    Criterion,
    Label,
    Variable,
    criterion_of,
    provides,
    register,
)
from cablespan.errors import OutputError
from cablespan.model import CableRobot, cable_vectors, load_robot
from cablespan.outputs import write_sweep_figures, write_sweep_recording
from cablespan.poses import Orientations, PositionGrid
from cablespan.results import labels, open_results, summary, total_workspace
from cablespan.sweeps import make_spec, run, sweep
from rrd_helpers import column, read_rrd, unpack_rgba

ROBOTS = Path(__file__).resolve().parents[1] / "robots"

#: The length limit, metres.
LIMIT = 1.0


def _longest(robot, positions, orientations):
    vectors, _ = cable_vectors(robot, positions, orientations)
    return np.linalg.norm(vectors, axis=2).max(axis=1)


def evaluate(robot, positions, orientations, metric=False):
    longest = _longest(robot, positions, orientations)
    out = {"short": longest < LIMIT, "valid": longest > 0.0, "longest": longest}
    if metric:
        out["excess"] = np.maximum(longest - LIMIT, 0.0)
    return out


SHORT_CABLES = register(
    Criterion(
        name="short_cables",
        title=f"every cable shorter than {LIMIT} m",
        needs=("geometry",),
        evaluate=evaluate,
        verdict=Variable("short", "bool", {"long_name": f"every cable shorter than {LIMIT} m"}),
        valid=Variable("valid", "bool", {"long_name": "some cable has a length"}),
        extras=(Variable("longest", "float64", {"long_name": "longest cable", "units": "m"}),),
        metric=Variable("excess", "float64", {"long_name": "excess over the limit", "units": "m"}),
        metric_name="excess length over the limit (m)",
        labels=(
            Label("degenerate", (0, 0, 0, 255)),
            Label("too long", (250, 200, 40, 255)),
            Label("short", (30, 90, 220, 255)),
        ),
    )
)


@pytest.fixture(scope="module")
def robot():
    return load_robot(ROBOTS / "planar_basic.toml")


def truth(robot, ds):
    """The verdict per (x, y, orientation), from numpy alone."""
    x, y, theta = ds["x"].values, ds["y"].values, ds["theta"].values
    X, Y, T = np.meshgrid(x, y, theta, indexing="ij")
    P = np.column_stack([X.ravel(), Y.ravel()])
    c, s = np.cos(T.ravel()), np.sin(T.ravel())
    b = np.asarray(robot.attachments)[:, :2]
    rb = np.stack(
        [c[:, None] * b[:, 0] - s[:, None] * b[:, 1], s[:, None] * b[:, 0] + c[:, None] * b[:, 1]],
        axis=2,
    )
    a = np.asarray(robot.anchors)[:, :2]
    lengths = np.linalg.norm(a[None] - P[:, None, :] - rb, axis=2)
    return (lengths.max(axis=1) < LIMIT).reshape(X.shape)


def test_sweep_store_summary_and_resume(robot, tmp_path):
    grid = PositionGrid.from_count([(0.0, 1.0), (0.0, 1.0)], 9)
    orientations = Orientations.theta_grid(-0.4, 0.4, 3)
    out = tmp_path / "short.zarr"
    ds = sweep(
        robot, grid, orientations, criterion="short_cables", out=out, distances=True, chunk_size=20
    )
    assert sorted(ds.data_vars) == ["excess", "longest", "short", "valid"]
    assert ds.attrs["criterion"] == "short_cables" and criterion_of(ds) is SHORT_CABLES
    assert json.loads(ds.attrs["sweep"])["criterion"] == "short_cables"
    assert ds["short"].dtype == bool and ds["longest"].attrs["units"] == "m"
    assert ds["excess"].dims == ("x", "y", "orientation")
    expected = truth(robot, ds)
    assert 0 < expected.sum() < expected.size  # the limit cuts the box
    np.testing.assert_array_equal(ds["short"].values, expected)
    np.testing.assert_array_equal(labels(ds).values, np.where(expected, LABEL_HOLDS, LABEL_NOT))
    np.testing.assert_array_equal(total_workspace(ds).values, expected.all(axis=2))
    s = summary(ds)
    assert s.kind == "total" and s.closed == int(expected.all(axis=2).sum())
    assert s.measure == pytest.approx(s.closed * grid.cell_measure)
    # resumed: same criterion and parameters, nothing computed again
    spec = make_spec(
        robot, grid, orientations, distances=True, chunk_size=20, criterion="short_cables"
    )
    again = run(robot, spec, out=out)
    assert again.computed_chunks == 0 and again.reused_chunks == spec.n_chunks
    # the store's identity names the criterion: wrench closure may not resume it
    closure = make_spec(robot, grid, orientations, distances=True, chunk_size=20)
    with pytest.raises(OutputError, match="another criterion"):
        run(robot, closure, out=out)
    xr.testing.assert_identical(open_results(out).compute(), ds.compute())


def test_unknown_criterion_and_missing_needs_are_refused(robot):
    grid = PositionGrid.from_count([(0, 1), (0, 1)], 3)
    with pytest.raises(ValueError, match=r"criterion: expected one of .*short_cables"):
        make_spec(robot, grid, criterion="nope")
    heavy = dataclasses.replace(SHORT_CABLES, name="heavy_short", needs=("geometry", "mass"))
    assert "mass" in provides(robot) and heavy.missing(robot) == ()
    massless = CableRobot.from_arrays(robot.motion, robot.anchors, robot.attachments)
    assert "mass" not in provides(massless) and heavy.missing(massless) == ("mass",)
    with pytest.raises(ValueError, match="criterion: heavy_short needs the robot's mass"):
        make_spec(massless, grid, criterion=heavy)


def test_recording_and_figures(robot, tmp_path):
    grid = PositionGrid.from_count([(0.0, 1.0), (0.0, 1.0)], 11)
    out = tmp_path / "short.zarr"
    ds = sweep(
        robot, grid, Orientations.theta(0.2), criterion="short_cables", out=out, distances=True
    )
    path = write_sweep_recording(robot, ds, tmp_path / "short.rrd")
    ents = read_rrd(path)
    (colors,) = column(ents["/workspace/closure"], "Points2D:colors", True)
    colors = unpack_rgba(colors)
    codes = np.where(ds["short"].values[..., 0], LABEL_HOLDS, LABEL_NOT).ravel()
    # workspace/closure holds where the criterion holds; workspace/open the rest
    np.testing.assert_array_equal(colors, SHORT_CABLES.label_colors[codes[codes != LABEL_NOT]])
    (opened,) = column(ents["/workspace/open"], "Points2D:colors", True)
    np.testing.assert_array_equal(
        unpack_rgba(opened), SHORT_CABLES.label_colors[codes[codes == LABEL_NOT]]
    )
    assert "/workspace/distance" in ents  # the metric layer
    (summary_text,) = column(ents["/summary"], "TextDocument:text", True)
    assert "short" in str(summary_text) and "too long" in str(summary_text)
    figures = write_sweep_figures(robot, ds, tmp_path / "figs")
    assert sorted(p.name for p in figures) == [
        "planar_basic_distance.png",
        "planar_basic_workspace.png",
    ]
    for p in figures:
        assert float(imread(p)[..., :3].var()) > 1e-3
    # the CLI redraws the store of a criterion it does not know by name
    assert main(["plot", str(out), "--out", str(tmp_path / "again")]) == 0
    assert len(list((tmp_path / "again").glob("*.png"))) == 2


def test_a_closure_store_names_no_criterion(robot):
    """Wrench closure keeps the store layout of the stores written before criteria existed."""
    ds = sweep(robot, PositionGrid.from_count([(0, 1), (0, 1)], 3), Orientations.theta(0.0))
    assert "criterion" not in ds.attrs and "criterion" not in json.loads(ds.attrs["sweep"])
    assert sorted(ds.data_vars) == ["closure", "iterations", "valid"]
    assert criterion_of(ds).name == "wrench_closure"
    assert LABEL_INVALID == 0
