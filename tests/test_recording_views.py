"""What the viewer is told to show: the saved blueprint, read back with rerun's own reader.

Every view's contents must name entities the recording has (a filter that matches nothing leaves a
view empty, as ``/stats/*_fraction`` once did); the 3-D views hide the open poses and open on the
robot; labels of coincident points are combined; the colours read on both viewer themes. And a
recording is written whole or not at all (a full disk, an interrupt).
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

import numpy as np
import pytest

from cablespan.errors import OutputError
from cablespan.model import load_robot
from cablespan.outputs import rerun as record
from cablespan.outputs.rerun import (
    contrast,
    label_groups,
    readable_label_colors,
    write_sweep_recording,
    write_trajectory_recording,
)
from cablespan.results.views import LABEL_COLORS, LABEL_OPEN
from rrd_helpers import column, rc, read_rrd

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def saved_views(path):
    """View name -> (class, content expressions, {entity: visible override}) of the saved
    blueprint, from the ``.rrd`` itself."""
    reader = rc.RrdReader(path)
    (bp,) = reader.blueprints()
    views: dict[str, dict] = {}
    for chunk in reader.stream(store=bp):
        rb = chunk.to_record_batch()
        parts = chunk.entity_path.strip("/").split("/")
        if parts[0] != "view":
            continue
        v = views.setdefault(parts[1], {"exprs": [], "hidden": set(), "eye": None})
        names = rb.schema.names
        if "ViewBlueprint:display_name" in names:
            v["name"] = rb.column("ViewBlueprint:display_name").to_pylist()[-1][0]
            v["class"] = rb.column("ViewBlueprint:class_identifier").to_pylist()[-1][0]
            v["origin"] = rb.column("ViewBlueprint:space_origin").to_pylist()[-1][0]
        if "ViewContents:query" in names:
            v["exprs"] = rb.column("ViewContents:query").to_pylist()[-1]
        if (
            "EntityBehavior:visible" in names
            and not rb.column("EntityBehavior:visible").to_pylist()[-1][0]
        ):
            sub = parts[parts.index("overrides") + 1 : -1]
            v["hidden"].add("/" + "/".join(sub))
        if "EyeControls3D:look_target" in names:
            v["eye"] = (
                np.ravel(rb.column("EyeControls3D:position").to_pylist()[-1]),
                np.ravel(rb.column("EyeControls3D:look_target").to_pylist()[-1]),
            )
    return {v["name"]: v for v in views.values()}


def matches(expr_path: str, origin: str, entity: str) -> bool:
    """rerun's entity path filter: an exact path, or ``/**`` as the whole last segment."""
    p = expr_path.replace("$origin", origin.rstrip("/"))
    p = "/" + p.strip("/")
    if p.endswith("/**"):
        base = p[: -len("/**")] or "/"
        return entity == base or entity.startswith(base.rstrip("/") + "/")
    if "*" in p:  # rerun takes no other wildcard: such a filter matches nothing
        return False
    return entity == p


def assert_contents_match(path):
    entities = [e for e in read_rrd(path) if not e.startswith("/__")]
    views = saved_views(path)
    assert views
    for name, v in views.items():
        assert v["exprs"], f"view {name!r} has no contents"
        for expr in v["exprs"]:
            op, target = expr.split(" ", 1)
            if op != "+":
                continue
            hit = [e for e in entities if matches(target, v["origin"], e)]
            assert hit, f"view {name!r}: {expr!r} matches no entity of {sorted(entities)}"
    return views


@pytest.fixture(scope="module")
def planar_rrd(make_sweep, tmp_path_factory):
    robot = load_robot(ROBOTS / "planar_basic.toml")
    ds = make_sweep(
        robot, [np.linspace(0, 1, 11), np.linspace(0, 1, 9)], np.radians([-20.0, 0.0, 20.0])
    )
    return robot, write_sweep_recording(robot, ds, tmp_path_factory.mktemp("bp") / "p.rrd")


@pytest.fixture(scope="module")
def spatial_rrd(make_sweep, tmp_path_factory):
    robot = load_robot(ROBOTS / "ipanema_1.toml")
    axes = [np.linspace(-4.5, 4.5, 10), np.linspace(-3.5, 3.5, 8), np.linspace(0, 3.5, 5)]
    ds = make_sweep(robot, axes, distances=True)
    return robot, write_sweep_recording(robot, ds, tmp_path_factory.mktemp("bp") / "s.rrd")


def test_every_view_shows_entities_of_the_recording(planar_rrd, spatial_rrd, tmp_path):
    views = assert_contents_match(planar_rrd[1])
    assert {"closed fraction", "orientation (rad)", "summary", "total workspace"} <= set(views)
    assert_contents_match(spatial_rrd[1])
    robot = load_robot(ROBOTS / "planar_basic.toml")
    T = 4
    path = write_trajectory_recording(
        robot,
        np.column_stack([np.linspace(0.2, 0.8, T), np.full(T, 0.5)]),
        np.broadcast_to(np.eye(3), (T, 3, 3)),
        np.array([True, True, False, False]),
        None,
        tmp_path / "t.rrd",
        distance=np.zeros(T),
    )
    assert {"trajectory", "closure", "distance", "verdict"} <= set(assert_contents_match(path))


def test_the_filter_check_can_fail():
    assert not matches("/stats/*_fraction", "/stats", "/stats/closed_fraction")
    assert matches("/world/**", "/", "/world/frame/anchors")
    assert not matches("/workspace/box", "/", "/workspace/boxes")


def test_3d_view_hides_open_poses_and_frames_the_robot(spatial_rrd):
    robot, path = spatial_rrd
    (view,) = [v for v in saved_views(path).values() if v["class"] == "3D"]
    assert view["hidden"] == {"/workspace/open", "/workspace/distance"}
    assert "+ /workspace/open" in view["exprs"]  # in the view: one click on its eye shows it
    position, target = view["eye"]
    lo, hi = robot.anchors.min(axis=0), robot.anchors.max(axis=0)
    np.testing.assert_allclose(target, 0.5 * (lo + hi), atol=1e-6)
    # the camera is at a robot's size from it, not at the (much larger) sweep box's
    assert np.linalg.norm(position - target) < 2.0 * np.linalg.norm(hi - lo)
    ents = read_rrd(path)
    (closed,) = column(ents["/workspace/closure"], "Points3D:positions", True)
    (opened,) = column(ents["/workspace/open"], "Points3D:positions", True)
    assert len(closed) + len(opened) == 10 * 8 * 5


def test_coincident_labels_are_combined(planar_rrd, spatial_rrd):
    robot, path = planar_rrd  # c1/c4 and c2/c3 share their attachments
    ents = read_rrd(path)
    (labels,) = column(ents["/world/platform/attachment_labels"], "Points2D:labels", True)
    assert sorted(labels) == ["c1, c4", "c2, c3"]
    (anchor_labels,) = column(ents["/world/frame/anchor_labels"], "Points2D:labels", True)
    assert sorted(anchor_labels) == ["c1", "c2", "c3", "c4"]
    # IPAnema's eight attachments lie within 0.12 m: no pile of labels on the platform; its
    # anchors (two per corner post, 2 m apart) keep their own
    robot, path = spatial_rrd
    ents = read_rrd(path)
    assert "/world/platform/attachment_labels" not in ents
    (anchor_labels,) = column(ents["/world/frame/anchor_labels"], "Points3D:labels", True)
    assert sorted(n for label in anchor_labels for n in label.split(", ")) == sorted(
        robot.cable_names
    )
    # the grouping itself, at two scales: the same labels at 1 mm and at 1 km
    pts = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1e-3]])
    for scale in (1e-3, 1e3):
        groups = label_groups(pts * scale, ["a", "b", "c", "d"], 0.04 * scale)
        assert [n for _, n in groups] == ["a, b", "c, d"]


def test_orientation_of_each_step_is_shown(planar_rrd):
    _, path = planar_rrd
    ents = read_rrd(path)
    labels = column(ents["/workspace/orientation"], "Points2D:labels", False)
    assert [lab[0].split(":")[0] for lab in labels] == ["θ = -20.0°", "θ = 0.0°", "θ = 20.0°"]
    (text,) = column(ents["/summary"], "TextDocument:text", True)
    assert "reference orientation θ = 0.0° (step 1)" in str(np.ravel(text)[0])


def test_colours_read_on_light_and_dark_themes():
    readable = readable_label_colors(LABEL_COLORS)
    assert (
        min(contrast(LABEL_COLORS[LABEL_OPEN], 1.0), contrast(LABEL_COLORS[LABEL_OPEN], 0.006)) < 2
    )
    for code in range(3):
        assert contrast(readable[code], 1.0) >= 2.0  # white
        assert contrast(readable[code], 0.006) >= 2.0  # rerun's dark grey
    np.testing.assert_array_equal(readable[[0, 2]], LABEL_COLORS[[0, 2]])  # readable ones kept
    # the metric ramp has no green and no colour near the closed label's
    ramp = record.metric_colors(np.linspace(0, 1, 11), 1.0)[:, :3].astype(float)
    closed = LABEL_COLORS[2, :3].astype(float)
    assert np.min(np.linalg.norm(ramp - closed, axis=1)) > 100
    assert np.all(ramp[:, 1] <= np.maximum(ramp[:, 0], ramp[:, 2]))  # green never dominates


def test_disk_full_leaves_no_partial_recording(planar_rrd, tmp_path, monkeypatch, make_sweep):
    """A real ENOSPC from the kernel: rerun's file writer writes through a link to /dev/full."""
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    import cablespan.outputs.registry as registry

    real = registry.tempfile.mkstemp

    def full_disk(*args, **kwargs):
        fd, name = real(*args, **kwargs)
        os.close(fd)
        os.unlink(name)
        os.symlink("/dev/full", name)
        return os.open(name, os.O_WRONLY), name

    monkeypatch.setattr(registry.tempfile, "mkstemp", full_disk)
    monkeypatch.setattr(registry.os, "chmod", lambda *a: None)  # not /dev/full's mode
    robot = load_robot(ROBOTS / "planar_basic.toml")
    ds = make_sweep(robot, [np.linspace(0, 1, 5), np.linspace(0, 1, 4)])
    target = tmp_path / "x.rrd"
    with pytest.raises(OutputError) as err:
        write_sweep_recording(robot, ds, target)
    message = str(err.value)
    assert "\n" not in message and str(target) in message
    assert errno.errorcode[errno.ENOSPC] in message or "No space left" in message
    assert sorted(os.listdir(tmp_path)) == []  # no partial file, no temporary left


def test_interrupt_leaves_no_partial_recording(tmp_path, monkeypatch, make_sweep):
    robot = load_robot(ROBOTS / "planar_basic.toml")
    ds = make_sweep(robot, [np.linspace(0, 1, 5), np.linspace(0, 1, 4)])
    target = tmp_path / "x.rrd"
    target.write_bytes(b"the previous recording")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(record, "_log_anchors", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_sweep_recording(robot, ds, target)
    assert sorted(os.listdir(tmp_path)) == ["x.rrd"]
    assert target.read_bytes() == b"the previous recording"  # untouched, not half-replaced
