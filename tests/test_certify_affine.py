"""The tension certificate over affine columns (cablespan.certify.affine) against independent truth.

* boxes it proves inside, at random over several robots and criteria: every corner and random
  poses of each are closed / feasible by the HiGHS LP (cablespan.testing.lp);
* point-mass closure: every box it proves lies strictly inside the anchors' convex hull (qhull);
* mutants: Δ_i loosened by 0.7 labels boxes that are not inside (both tests fail).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from cablespan import load_robot
from cablespan.certify import affine, core, margins, separate
from cablespan.certify.bounds import BoxGeometry
from cablespan.model.orientation import rotation_about_z
from cablespan.model.structure import CABLE_LENGTH_REL
from test_certify import _corners, _lp_truth

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def _proven(robot, criterion, centres, half, orient, which=0):
    crit = margins.get(criterion)
    _, code = margins.kernel_motion(robot)
    geo = BoxGeometry(robot, code)
    c3 = np.zeros((len(centres), 3))
    c3[:, : centres.shape[1]] = centres
    R = np.eye(3)
    if robot.motion == "planar":
        R = rotation_about_z(float(orient))
    elif robot.motion == "spatial":
        R = orient
    min_length = CABLE_LENGTH_REL * float(robot.scale)
    return core._affine_decide(robot, crit, geo, code, c3, half, R, orient, min_length)[which]


def _boxes(robot, rng, K, frac):
    b = np.asarray(robot.default_sweep.bounds, dtype=float)
    centres = rng.uniform(b[:, 0], b[:, 1], (K, len(b)))
    half = rng.uniform(0.05, 1.0, (K, len(b))) * frac * (b[:, 1] - b[:, 0])
    return centres, half


CASES = [
    ("ipanema_1", "closure", np.eye(3), 0.03),
    ("cogiro", "static", np.eye(3), 0.03),
    ("planar_basic", "closure", 0.3, 0.04),
    ("planar_basic", "static", 0.0, 0.04),
    ("point_xz_4cables", "feasible", None, 0.04),
    ("point_xz_4cables", "static", None, 0.06),
]


def _disagreements(name, criterion, orient, frac, K=400, picks=25, which=0):
    """(boxes proven, poses checked, poses where HiGHS disagrees); ``which`` 0: the inside
    proof (tension certificate), 1: the outside proof (separating direction)."""
    robot = load_robot(ROBOTS / f"{name}.toml")
    rng = np.random.default_rng(350)
    centres, half = _boxes(robot, rng, K, frac)
    ok = _proven(robot, criterion, centres, half, orient, which)
    boxes = np.stack([centres - half, centres + half], axis=1)[ok]
    wrong = checked = 0
    for box in boxes[rng.permutation(len(boxes))[:picks]]:
        points = np.concatenate(
            [_corners(box[None])[0], rng.uniform(box[0], box[1], (2, len(box[0])))]
        )
        for p in points:
            checked += 1
            wrong += int(_lp_truth(robot, criterion, p, orient) != (which == 0))
    return int(ok.sum()), checked, wrong


@pytest.mark.parametrize(("name", "criterion", "orient", "frac"), CASES)
def test_proven_boxes_agree_with_highs(name, criterion, orient, frac):
    proven, checked, wrong = _disagreements(name, criterion, orient, frac)
    assert proven >= 10 and checked >= 100
    assert wrong == 0


OUTSIDE_CASES = [
    ("ipanema_1", "closure", np.eye(3), 0.02),
    ("cogiro", "static", np.eye(3), 0.01),
    ("planar_basic", "static", 0.0, 0.02),
    ("point_xz_4cables", "feasible", None, 0.02),
]


@pytest.mark.parametrize(("name", "criterion", "orient", "frac"), OUTSIDE_CASES)
def test_separated_boxes_agree_with_highs(name, criterion, orient, frac):
    """Every corner and random poses of boxes proven outside by the separating direction are
    refuted by HiGHS."""
    proven, checked, wrong = _disagreements(name, criterion, orient, frac, which=1)
    assert proven >= 10 and checked >= 100
    assert wrong == 0


def test_mutant_separated_is_caught_by_highs(monkeypatch):
    """β_i loosened by 0.7: boxes proven outside hold feasible poses that HiGHS finds."""
    monkeypatch.setattr(separate, "_FACTOR", 0.7)
    args = ("point_xz_4cables", "feasible", None, 0.04)
    assert _disagreements(*args, K=800, picks=100, which=1)[2] > 0


def _hull_violations(factor, monkeypatch):
    monkeypatch.setattr(affine, "_FACTOR", factor)
    robot = load_robot(ROBOTS / "point_xz_4cables.toml")
    rng = np.random.default_rng(7)
    centres = rng.uniform(-0.6, 0.6, (3000, 2))
    half = rng.uniform(0.005, 0.08, (3000, 2))
    ok = _proven(robot, "closure", centres, half, None)
    E = ConvexHull(robot.anchors[:, :2]).equations
    C = _corners(np.stack([centres - half, centres + half], axis=1)[ok])
    depth = C @ E[:, :2].T + E[:, 2]
    return int(ok.sum()), int(np.sum(np.any(depth >= 0.0, axis=(1, 2))))


def test_point_mass_closure_boxes_inside_the_hull_and_mutant(monkeypatch):
    proven, bad = _hull_violations(1.0, monkeypatch)
    assert proven >= 200 and bad == 0
    assert _hull_violations(0.7, monkeypatch)[1] > 0  # Δ_i loosened by 0.7 is caught


def test_mutant_static_is_caught_by_highs(monkeypatch):
    """Δ_i loosened by 0.7 proves boxes with poses that HiGHS finds infeasible (21 of 480 poses
    measured; the proof itself: 0 of 480, test_proven_boxes_agree_with_highs)."""
    monkeypatch.setattr(affine, "_FACTOR", 0.7)
    assert _disagreements("point_xz_4cables", "static", None, 0.06, K=600, picks=80)[2] > 0


def test_dask_levels_equal_in_process(dask_cluster, monkeypatch):
    """A level cut into Dask tasks (a real LocalCluster, worker processes) labels every box as
    the in-process run does; the certificate is the same."""
    _, client = dask_cluster
    monkeypatch.setattr(core, "DASK_CHUNK", 300)  # several tasks a level
    robot = load_robot(ROBOTS / "planar_basic.toml")
    args = dict(criterion="static", orientations=0.0, tol=0.03, max_boxes=2500)
    here = core.certify(robot, **args)
    there = core.certify(robot, scheduler=client, **args)
    for a, b in ((here.inside, there.inside), (here.outside, there.outside),
                 (here.undetermined, there.undetermined)):  # fmt: skip
        assert np.array_equal(a, b)
    assert there.volume_inside == here.volume_inside > 0
    assert any(r["inside_affine"] for r in there.profile)  # the affine proof ran on the workers


def _near_faces(rng, K):
    """Boxes of IPAnema 1 near the faces of its closure box (|x| < 1.94, |y| < 1.44,
    0 < z < 2), on both sides, at distances 0.002–0.2 m, slab-shaped as the bisection makes
    them (thin along the face's normal)."""
    lo, hi = np.array([-1.94, -1.44, 0.0]), np.array([1.94, 1.44, 2.0])
    centres, halves = [], []
    for _ in range(K):
        axis, side = rng.integers(3), rng.integers(2)
        d = 10 ** rng.uniform(-2.7, -0.7) * rng.choice([-1.0, 1.0])  # < 0: outside
        c = rng.uniform(lo + 0.05, hi - 0.05)
        c[axis] = (hi[axis] - d) if side else (lo[axis] + d)
        h = np.abs(d) * rng.uniform(0.2, 1.0, 3)
        h[axis] = np.abs(d) * rng.uniform(0.05, 1.5)  # beyond 1: the box straddles the face
        centres.append(c)
        halves.append(h)
    return np.array(centres), np.array(halves), lo, hi


def _face_violations(monkeypatch, factor):
    monkeypatch.setattr(affine, "_FACTOR", factor)
    monkeypatch.setattr(separate, "_FACTOR", factor)
    robot = load_robot(ROBOTS / "ipanema_1.toml")
    centres, half, lo, hi = _near_faces(np.random.default_rng(35), 1500)
    ins = _proven(robot, "closure", centres, half, np.eye(3), 0)
    outs = _proven(robot, "closure", centres, half, np.eye(3), 1)
    blo, bhi = centres - half, centres + half
    bad_in = np.any(blo <= lo, axis=1) | np.any(bhi >= hi, axis=1)  # leaves the closure box
    bad_out = np.all(blo < hi, axis=1) & np.all(bhi > lo, axis=1)  # meets its interior
    return int(ins.sum()), int(outs.sum()), int((ins & bad_in).sum()), int((outs & bad_out).sum())


def test_near_face_boxes_respect_ipanema_closure_box(monkeypatch):
    """The analytic truth of IPAnema 1 at identity: boxes proven inside lie within its closure
    box, boxes proven outside do not meet it; near its faces, where both proofs are tightest
    (the positive arc of the null plane and the separating facet). Loosening both bounds by
    0.7 is caught (46 inside and 15 outside boxes then cross a face)."""
    n_in, n_out, wrong_in, wrong_out = _face_violations(monkeypatch, 1.0)
    assert n_in >= 150 and n_out >= 150  # measured 257 and 255 of 1500
    assert wrong_in == 0 and wrong_out == 0
    _, _, wrong_in, wrong_out = _face_violations(monkeypatch, 0.7)
    assert wrong_in > 0 and wrong_out > 0


def test_positive_arc_matches_dense_angles():
    """The arc of the null plane where every λ_i > 0, against 20 000 sampled angles."""
    rng = np.random.default_rng(3)
    N = rng.normal(size=(300, 2, 6))
    N[:150, 0] = np.abs(N[:150, 0]) + 0.3  # a positive direction exists for half of them
    lo, hi, arc = affine._positive_arc(N)
    a = np.linspace(-np.pi, np.pi, 20_000, endpoint=False)
    lam = np.cos(a)[None, :, None] * N[:, None, 0] + np.sin(a)[None, :, None] * N[:, None, 1]
    pos = np.all(lam > 0, axis=2)  # (K, angles)
    assert np.array_equal(arc, pos.any(axis=1)) and arc[:150].all()
    for k in np.flatnonzero(arc):
        inside = np.angle(np.exp(1j * (a - (lo[k] + hi[k]) / 2))) ** 2 < ((hi[k] - lo[k]) / 2) ** 2
        assert np.sum(pos[k] != inside) <= 2  # at most the samples on the arc's two ends


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"split": "longest"}, "split"),
        ({"tol": -1.0}, "tol"),
        ({"tol": float("nan")}, "tol"),
        ({"max_boxes": 0}, "max_boxes"),
        ({"bounds": [[0.0, 1.0]]}, "bounds"),
        ({"bounds": [[1.0, 0.0], [0.0, 1.0]]}, "bounds"),
    ],
)
def test_bad_arguments_name_their_field(kwargs, field):
    from cablespan.errors import ArgumentError

    robot = load_robot(ROBOTS / "point_xz_4cables.toml")
    with pytest.raises(ArgumentError, match=field):
        core.certify(robot, **kwargs)


def test_both_splits_are_sound_and_cost_split_makes_slabs():
    """The bisection rule only chooses cuts: both brackets hold the true area (1 m², the
    anchors' square); the cost rule leaves boxes with a long and a short edge along the
    square's sides, the widest rule only squares and 2:1 boxes."""
    robot = load_robot(ROBOTS / "point_xz_4cables.toml")
    for split in ("cost", "widest"):
        c = core.certify(robot, tol=2e-3, max_boxes=20_000, split=split)
        lo, hi = c.bracket
        assert lo < 1.0 < hi
        w = c.inside[:, 1] - c.inside[:, 0]
        ratio = np.max(w, axis=1) / np.min(w, axis=1)
        assert (ratio.max() > 2.5) == (split == "cost")  # measured: 128 and 2


def test_tension_centres_lie_inside_the_limits():
    """The certificate's start (cablespan.certify.centring) supplies the same wrench (it moves
    μ in the null space only) and lies within the limits; against a dense sample of the null
    plane, it is found wherever such tensions exist."""
    from cablespan.certify.centring import tension_centres

    rng = np.random.default_rng(11)
    K, m, n = 400, 8, 6
    W = rng.normal(size=(K, n, m))
    Q, _ = np.linalg.qr(W.transpose(0, 2, 1), mode="complete")
    N = Q[:, :, n:].transpose(0, 2, 1)
    lo, hi = np.full(m, 100.0), np.full(m, 5000.0)
    mu = rng.uniform(0.0, 5100.0, (K, m))  # some outside the limits: a particular solution
    c = tension_centres(mu, N, lo, hi)
    found = np.all(np.isfinite(c), axis=1)
    assert np.allclose(np.einsum("knm,km->kn", W[found], c[found] - mu[found]), 0.0, atol=1e-8)
    assert np.all(c[found] >= lo - 1e-6) and np.all(c[found] <= hi + 1e-6)
    g = np.linspace(-6000.0, 6000.0, 241)
    X, Y = np.meshgrid(g, g)
    grid = np.stack([X.ravel(), Y.ravel()])  # (2, P)
    t = mu[:, :, None] + np.einsum("kqm,qp->kmp", N, grid)
    exists = np.any(np.all((t >= lo[None, :, None]) & (t <= hi[None, :, None]), axis=1), axis=1)
    assert exists.sum() >= 50 and np.all(found[exists])


def _orientation_box_disagreements(criterion, theta, monkeypatch=None, factor=1.0, picks=120):
    """Planar_basic over an orientation box: inside boxes are held (HiGHS) at random poses and
    orientations of the box, cell edges included; outside boxes fail at some cell's orientation
    (every cell centre and edge is tried)."""
    from test_certify import _lp_truth

    if factor != 1.0:
        real = affine.rotation_motion
        monkeypatch.setattr(core, "rotation_motion", lambda *a: tuple(factor * x for x in real(*a)))
    robot = load_robot(ROBOTS / "planar_basic.toml")
    c = core.certify(robot, criterion=criterion, orientations=theta, max_boxes=40_000)
    assert any(r["inside_affine"] for r in c.profile)  # the affine proofs ran on the cells
    edges = np.linspace(
        theta[0], theta[1], 2 * max(1, round((theta[1] - theta[0]) / core.ORIENTATION_CELL)) + 1
    )
    rng = np.random.default_rng(5)
    wrong = checked = 0
    near = c.inside[np.argsort(np.prod(c.inside[:, 1] - c.inside[:, 0], axis=1))[:picks]]
    for b in near:  # the smallest inside boxes: the ones nearest the boundary
        for p in (b[0], b[1], [b[0, 0], b[1, 1]], [b[1, 0], b[0, 1]]):  # its corners
            for th in (rng.choice(edges), rng.uniform(*theta)):
                checked += 1
                wrong += int(not _lp_truth(robot, criterion, np.asarray(p), th))
    for b in c.outside[rng.permutation(len(c.outside))[: picks // 3]]:
        p = rng.uniform(b[0], b[1])
        checked += 1
        wrong += int(all(_lp_truth(robot, criterion, p, th) for th in edges))
    return len(c.inside), len(c.outside), checked, wrong


@pytest.mark.parametrize(
    ("criterion", "theta"),
    [("closure", np.radians([-5.0, 5.0])), ("static", np.radians([-2.0, 2.0]))],
)
def test_orientation_box_affine_proofs_agree_with_highs(criterion, theta):
    n_in, n_out, checked, wrong = _orientation_box_disagreements(criterion, theta)
    assert n_in >= 50 and n_out >= 20 and checked >= 300
    assert wrong == 0


def test_orientation_cell_mutant_is_caught(monkeypatch):
    """The columns' and lengths' motion over a cell × 0.2: inside boxes then hold poses that
    HiGHS finds open at an orientation of the cell (measured 7 of 1000 poses; × 0.5 is not
    caught: the motion bound of a 1° cell is some 2–5 times the true motion)."""
    args = ("closure", np.radians([-5.0, 5.0]))
    assert _orientation_box_disagreements(*args, monkeypatch=monkeypatch, factor=0.2)[3] > 0


def test_as_many_boxes_as_wrench_rows():
    """K = n boxes (6, CoGiRo static): the required point (n,) was taken for a per-box array
    and cut to the boxes whose first certificate failed: a crash, or with one such box a wrong
    required point. The labels of six boxes must not depend on the batch they come in."""
    robot = load_robot(ROBOTS / "cogiro.toml")
    rng = np.random.default_rng(8)
    centres = rng.uniform([-6.0, -4.0, 0.5], [6.0, 4.0, 4.5], (400, 3))
    half = np.full((400, 3), 0.05)
    alone = [_proven(robot, "static", centres[k : k + 6], half[:6], np.eye(3)) for k in (0, 6, 12)]
    batch = _proven(robot, "static", centres[:18], half[:18], np.eye(3))
    assert np.array_equal(np.concatenate(alone), batch)
    assert 0 < batch.sum() < 18


def _random_cell_cases(rng, count, phi):
    """Random robots (every motion code), a box and an orientation cell, and a required point
    b strictly inside the available wrench set at a near-corner pose and an orientation of the
    cell: no outside proof may hold (found by a review: the rotation's motion of the columns of
    one sign was missing from the tracking bound)."""
    from types import SimpleNamespace

    from scipy.optimize import lsq_linear

    def rz(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    for _ in range(count):
        code = int(rng.integers(4))
        n, d = (2, 3, 3, 6)[code], (2, 2, 3, 3)[code]
        m = n + int(rng.integers(0, 3))
        A = rng.normal(size=(m, 3)) * rng.uniform(2, 6)
        B = rng.normal(size=(m, 3)) * rng.uniform(0.2, 1.0) if code in (1, 3) else np.zeros((m, 3))
        if d == 2:
            A[:, 2] = B[:, 2] = 0.0
        Bc = B - B.mean(axis=0) if code in (1, 3) else B.copy()
        L = float(np.max(np.linalg.norm(Bc, axis=1))) if code in (1, 3) else 1.0
        geo = SimpleNamespace(A=A, B=B, Bc=Bc, L=L, bnorm=np.linalg.norm(B, axis=1),
                              bcnorm=np.linalg.norm(Bc, axis=1), rigid=code in (1, 3))  # fmt: skip
        if code == 3:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            Rj = q * np.sign(np.linalg.det(q))
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            ang = rng.uniform(0, phi)
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            Rp = Rj @ (np.eye(3) + np.sin(ang) * K + (1 - np.cos(ang)) * K @ K)
        elif code == 1:
            Rj = rz(rng.uniform(0, 6))
            Rp = Rj @ rz(rng.uniform(-phi, phi))
        else:
            Rj = Rp = np.eye(3)
        p0 = np.zeros((1, 3))
        p0[0, :d] = rng.normal(size=d) * 0.3
        half = np.full((1, d), 10 ** rng.uniform(-2.5, -0.7))
        C0, ell, G = affine.affine_columns(geo, code, p0, Rj)
        lo, hi = np.full(m, 1.0), np.full(m, 10.0)
        dp = np.zeros(3)
        dp[:d] = np.sign(rng.normal(size=d)) * half[0] * rng.uniform(0.8, 1.0, size=d)
        Cp, _, _ = affine.affine_columns(geo, code, p0 + dp, Rp)
        t = rng.uniform(1, 10, size=m)
        k = int(rng.integers(0, m + 1))
        idx = rng.permutation(m)[:k]
        t[idx] = np.where(rng.random(k) < 0.5, 1.0 + 1e-6, 10.0 - 1e-6)
        b = Cp[0] @ t  # held at (p0 + dp, Rp): strictly within the limits
        res = lsq_linear(C0[0], b, bounds=(lo, hi), tol=1e-12)
        r = b - C0[0] @ res.x
        if np.linalg.norm(r) < 1e-9:
            continue
        rot = None
        if code in (1, 3):
            eps, kappa = affine.rotation_motion(geo, ell, half, phi)
            rot = (eps, kappa, 0.0)
        yield C0, G, ell, half, (r / np.linalg.norm(r))[None], b, lo, hi, rot


def test_no_outside_proof_at_a_held_pose_of_an_orientation_cell():
    rng = np.random.default_rng(2)
    tested = wrong = 0
    for C0, G, ell, half, nu, b, lo, hi, rot in _random_cell_cases(rng, 1500, 0.1):
        tested += 1
        wrong += int(separate.separated(C0, G, ell, half, nu, b, lo, hi, rot=rot)[0])
    assert tested > 500
    assert wrong == 0  # before the fix: 4 of 654


def test_summary_names_the_orientation_box():
    """An orientation box certifies the total workspace, its budget shared by the cells: the
    summary says which box; one orientation adds no line."""
    robot = load_robot(ROBOTS / "planar_basic.toml")
    text = str(core.certify(robot, orientations=np.radians([-5.0, 5.0]), max_boxes=500))
    assert "every θ in [-5°, 5°] (total workspace; cells of at most 1°)" in text
    assert "orient." not in str(core.certify(robot, orientations=0.0, max_boxes=500))
