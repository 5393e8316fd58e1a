"""The certified workspace (cablespan.certify, issue 35) against independent truth.

* point masses: closure is the interior of the anchors' convex hull (scipy's qhull): every inside
  box lies strictly in it, no outside box meets its interior (an LP per box, HiGHS);
* IPAnema 1 at identity: its closure region is the box |x| < 1.94, |y| < 1.44, 0 < z < 2;
* random poses in inside and outside boxes, several robots and criteria, an orientation box:
  the HiGHS LP of cablespan.testing.lp agrees with every label;
* the mutant: the bound halved makes the hull test fail (the bound is not loose by 2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from cablespan import load_robot
from cablespan.certify import certify, core
from cablespan.feasible import gravity_wrench
from cablespan.model.orientation import from_rpy, rotation_about_z
from cablespan.model.structure import structure_matrices
from cablespan.testing.lp import lp_closed, lp_feasible

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def _robot(name):
    return load_robot(ROBOTS / f"{name}.toml")


def _corners(boxes):
    d = boxes.shape[2]
    bits = (np.arange(2**d)[:, None] >> np.arange(d)[None, :]) & 1
    return np.where(bits[None] == 1, boxes[:, 1][:, None, :], boxes[:, 0][:, None, :])


def _hull_violations(cert, anchors):
    """(inside boxes not strictly inside the hull, outside boxes meeting its interior)."""
    d = cert.inside.shape[2]
    hull = ConvexHull(anchors[:, :d])
    E = hull.equations  # unit normals: E[:, :d] x + E[:, d] ≤ 0 inside
    C = _corners(cert.inside)  # (K, 2^d, d)
    depth = C @ E[:, :d].T + E[:, d]
    bad_in = int(np.sum(np.any(depth >= 0.0, axis=(1, 2))))
    # outside boxes nearest the hull (their centre's largest facet value smallest): an LP each,
    # max t with E x + t ≤ −e, x in the box; t > 0 means the box meets the open hull
    out = cert.outside
    centre = out.mean(axis=1)
    near = np.argsort(np.max(centre @ E[:, :d].T + E[:, d], axis=1))[:150]
    bad_out = 0
    for k in near:
        c = np.zeros(d + 1)
        c[-1] = -1.0
        A = np.hstack([E[:, :d], np.ones((len(E), 1))])
        bounds = [(out[k, 0, j], out[k, 1, j]) for j in range(d)] + [(None, None)]
        res = linprog(c, A_ub=A, b_ub=-E[:, d], bounds=bounds, method="highs")
        assert res.status == 0
        bad_out += int(-res.fun > 1e-12)
    return bad_in, bad_out


@pytest.mark.parametrize(
    ("name", "tol"), [("point_xz_4cables", 0.01), ("spatial_point_4cables", 0.05)]
)
def test_point_mass_closure_is_the_anchors_hull(name, tol):
    robot = _robot(name)
    cert = certify(robot, tol=tol)
    assert len(cert.inside) and len(cert.outside)
    assert _hull_violations(cert, robot.anchors) == (0, 0)
    d = cert.inside.shape[2]
    volume = ConvexHull(robot.anchors[:, :d]).volume
    lo, hi = cert.bracket
    assert lo <= volume <= hi
    assert hi - lo < 0.5 * volume  # not vacuous


def _shifted_violations(monkeypatch, factor):
    """Hull violations over sweep boxes shifted at random (the boxes then straddle the hull's
    edges in every way a bisection can), with the bound multiplied by ``factor``."""
    monkeypatch.setattr(core, "_BOUND_FACTOR", factor)
    robot = _robot("point_xz_4cables")
    offsets = np.random.default_rng(1).uniform(-0.1, 0.1, (4, 2, 2))
    total = 0
    for o in offsets:
        bounds = np.array([[-0.6, 0.6], [-0.6, 0.6]]) + o
        cert = certify(robot, bounds=bounds, tol=0.01, use_affine=False)  # the bound alone
        total += sum(_hull_violations(cert, robot.anchors))
    return total


def test_mutant_half_bound_is_caught(monkeypatch):
    """The proven bound makes no error on shifted boxes; the bound halved does: the proof is
    not loose by a factor of 2 (0.7 is caught too, measured)."""
    assert _shifted_violations(monkeypatch, 1.0) == 0
    assert _shifted_violations(monkeypatch, 0.5) > 0


def test_ipanema_1_inside_its_closure_box():
    robot = _robot("ipanema_1")
    cert = certify(robot, tol=0.15, max_boxes=40_000)
    C = _corners(cert.inside)
    assert np.all(np.abs(C[..., 0]) < 1.94)
    assert np.all(np.abs(C[..., 1]) < 1.44)
    assert np.all((C[..., 2] > 0.0) & (C[..., 2] < 2.0))
    assert cert.volume_inside > 0.1  # m³: not vacuous (the margin is thin here: docs/certify.md)
    # every outside box misses the open box
    out = cert.outside
    meets = np.all((out[:, 0] < [1.94, 1.44, 2.0]) & (out[:, 1] > [-1.94, -1.44, 0.0]), axis=1)
    assert not np.any(meets)


def _physical_wrench(robot, R, wrench=None):
    from cablespan.criteria.feasible import gravity_of

    mass, com, g = gravity_of(robot)
    motion = {"planar-point": "planar_point", "planar": "planar_rigid"}.get(
        robot.motion, "spatial_point" if robot.motion == "spatial-point" else "spatial_rigid"
    )
    we = gravity_wrench(mass, com, g, R, motion, 1.0)
    return we if wrench is None else we + wrench


def _lp_truth(robot, criterion, p, orient):
    R = np.eye(3)
    if robot.motion == "planar":
        R = rotation_about_z(float(orient))
    elif robot.motion == "spatial":
        R = orient
    W, valid = structure_matrices(robot, p[None], orient)
    if not valid[0]:
        return False
    if criterion == "closure":
        return lp_closed(W[0])
    lim = robot.tension_limits
    wrenches = [None] if criterion == "static" else list(robot.requirements.vertices(robot.motion))
    return all(
        lp_feasible(W[0], lim[:, 0], lim[:, 1], _physical_wrench(robot, R, w)) for w in wrenches
    )


CASES = [
    ("planar_basic", "closure", 0.0, None, 0.01),
    ("planar_basic", "closure", np.radians([-5.0, 5.0]), None, 0.02),  # an orientation box
    ("planar_basic", "static", 0.0, None, 0.01),
    ("point_xz_4cables", "static", None, None, 0.02),
    ("point_xz_4cables", "feasible", None, None, 0.02),
    ("ipanema_1", "closure", np.eye(3), None, 0.2),
    # a roll–pitch–yaw box (±1° roll and pitch), over a part of the frame and beyond its x face
    (
        "ipanema_1",
        "closure",
        np.radians([[-1, 1], [-1, 1], [0, 0]]),
        [[-1, 2.5], [-1, 1], [0.5, 1.5]],
        0.1,
    ),
]


@pytest.mark.parametrize(("name", "criterion", "orient", "bounds", "tol"), CASES)
def test_random_poses_agree_with_highs(name, criterion, orient, bounds, tol):
    robot = _robot(name)
    cert = certify(
        robot, bounds, criterion=criterion, orientations=orient, tol=tol, max_boxes=30_000
    )
    rng = np.random.default_rng(35)
    wrong = 0
    checked = 0
    assert len(cert.inside)
    for boxes, expect in ((cert.inside, True), (cert.outside, False)):
        if not len(boxes):
            continue
        pick = rng.choice(len(boxes), size=min(20, len(boxes)), replace=False)
        for b in boxes[pick]:
            p = rng.uniform(b[0], b[1])
            o = orient
            if robot.motion == "planar" and np.ndim(orient) == 1:
                o = rng.uniform(orient[0], orient[1])
            elif robot.motion == "spatial" and orient is not None and np.shape(orient) == (3, 2):
                a = rng.uniform(orient[:, 0], orient[:, 1])
                o = from_rpy(*a) if expect else from_rpy(*orient.mean(axis=1))
            elif o is None:
                o = 0.0 if robot.motion == "planar" else None
            if expect is False and np.ndim(orient) >= 1 and robot.motion != "spatial-point":
                continue  # outside the total workspace: some orientation fails, not a given one
            checked += 1
            wrong += int(_lp_truth(robot, criterion, p, o) != expect)
    assert checked >= 20
    assert wrong == 0


@pytest.mark.parametrize("name", ["planar_basic", "ipanema_1"])
def test_hull_margin_is_qhull_inradius_and_sign_is_highs(name):
    """The closure margin (cablespan.certify.hull) against qhull: inside, the smallest facet
    offset of conv{w_i} (scipy ConvexHull); outside, ≤ 0 with closure refuted by HiGHS."""
    from cablespan.certify.hull import hull_margin

    robot = _robot(name)
    rng = np.random.default_rng(7)
    d = 2 if robot.motion == "planar" else 3
    lo, hi = robot.anchors[:, :d].min(axis=0), robot.anchors[:, :d].max(axis=0)
    P = rng.uniform(lo - 0.1, hi + 0.1, (60, d))
    orient = 0.0 if robot.motion == "planar" else np.eye(3)
    W, valid = structure_matrices(robot, P, orient, normalized=True, centred=True)
    s = hull_margin(W.transpose(0, 2, 1))
    assert np.sum(s > 0) >= 10 and np.sum(s <= 0) >= 10
    for k in np.flatnonzero(valid):
        closed = lp_closed(W[k])
        assert (s[k] > 0) == closed
        if closed:
            inradius = float(np.min(-ConvexHull(W[k].T).equations[:, -1]))
            assert s[k] == pytest.approx(inradius, rel=1e-7, abs=3e-9)  # r − η, η = 1e-9 |w|


def test_cli_certify_writes_store_recording_figure(tmp_path, capsys):
    import xarray as xr

    from cablespan.cli import main
    from rrd_helpers import read_rrd

    out = tmp_path / "c.zarr"
    robot = str(ROBOTS / "point_xz_4cables.toml")
    assert main(["certify", robot, "--tol", "0.02", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "proven bracket" in text and "inside" in text
    ds = xr.open_zarr(out)
    label = ds["label"].values
    boxes = ds["boxes"].values
    vol = np.prod(boxes[:, 1] - boxes[:, 0], axis=1)
    assert float(vol[label == 2].sum()) == pytest.approx(ds.attrs["volume_inside"])
    assert float(vol.sum()) == pytest.approx(1.44)  # the boxes tile the sweep box
    assert ds.attrs["criterion"] == "closure" and "proof" in ds.attrs
    rrd = read_rrd(tmp_path / "c.rrd")
    assert {"/certify/inside", "/certify/undetermined", "/certify/outside"} <= set(rrd)
    assert (tmp_path / "c.png").stat().st_size > 1000
    # bad input: one line, exit 1, nothing written
    bad = tmp_path / "bad.zarr"
    assert main(["certify", robot, "--tol", "-1", "--out", str(bad)]) == 1
    assert "--tol" in capsys.readouterr().err
    assert not bad.exists() and not (tmp_path / "bad.rrd").exists()
    assert main(["certify", robot, "--out", robot]) == 1  # never overwrite the input
    assert "cablespan certify: error:" in capsys.readouterr().err


def test_spatial_recording_shows_inside_boxes_and_undetermined_dots(tmp_path):
    """In 3-D the undetermined layer wraps the inside boxes; drawn as faces or wire edges it hid
    them (looked at in the viewer), so it is one dot per box centre. Read back with rerun's
    reader: the dots are the centres, the inside boxes the certificate's."""
    from cablespan.certify import certify
    from cablespan.outputs.certify_views import write_certificate_recording
    from rrd_helpers import column, read_rrd

    robot = load_robot(ROBOTS / "spatial_point_4cables.toml")
    cert = certify(robot, tol=0.05, max_boxes=3000)
    assert len(cert.undetermined) and len(cert.inside)
    ents = read_rrd(write_certificate_recording(robot, cert, tmp_path / "c.rrd"))
    (dots,) = column(ents["/certify/undetermined"], "Points3D:positions", True)
    centres = (cert.undetermined[:, 0] + cert.undetermined[:, 1]) / 2
    assert np.allclose(np.asarray(dots, dtype=float), centres, atol=1e-6)
    (halves,) = column(ents["/certify/inside"], "Boxes3D:half_sizes", True)
    assert len(halves) == len(cert.inside)
