"""Wrench closure against analytic truths: convex hulls, too few cables, m = n + 1 null vectors."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import cablespan
from cablespan.model import orientation as ori
from cablespan.model import structure_matrices

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def hull_class(anchors: np.ndarray, X: np.ndarray, tol: float = 1e-12) -> np.ndarray:
    """+1 strictly inside the anchors' convex hull, 0 on its boundary, −1 outside (scipy truth)."""
    eq = ConvexHull(anchors).equations  # rows (normal, offset): normal·x + offset ≤ 0 inside
    s = (X @ eq[:, :-1].T + eq[:, -1]).max(axis=1)
    return np.where(s < -tol, 1, np.where(s > tol, -1, 0))


def dyadic_grid(lo, hi, step, d):
    axes = [np.arange(lo, hi + step / 2, step) for _ in range(d)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, d)


POINT_PLANAR = {
    "triangle": [[0, 0], [2, 0], [1, 2]],
    "square": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "pentagon+interior": [[0, 0], [2, 0], [2.5, 1.5], [1, 2.5], [-0.5, 1], [1, 1]],
}
POINT_SPATIAL = {
    "tetrahedron": [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 2]],
    "cube": [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)],
}


@pytest.mark.parametrize("name", POINT_PLANAR)
def test_planar_point_mass_is_closed_strictly_inside_the_hull(name):
    A = np.asarray(POINT_PLANAR[name], dtype=float)
    robot = cablespan.CableRobot.from_arrays("planar-point", A)
    X = dyadic_grid(-1.0, 3.0, 1 / 16, 2)  # hull edges pass through grid points exactly
    truth = hull_class(A, X)
    res = cablespan.wrench_closure(robot, X)
    assert (truth == 0).sum() > 20  # boundary points are in the test
    at_anchor = (X[:, None, :] == A[None]).all(axis=2).any(axis=1)  # zero-length cable: invalid
    np.testing.assert_array_equal(res.valid, ~at_anchor)
    np.testing.assert_array_equal(res.closure, (truth == 1) & ~at_anchor)
    rng = np.random.default_rng(0)
    Y = rng.uniform(-1, 3, (400, 2))
    np.testing.assert_array_equal(cablespan.wrench_closure(robot, Y).closure, hull_class(A, Y) == 1)


@pytest.mark.parametrize("name", POINT_SPATIAL)
def test_spatial_point_mass_is_closed_strictly_inside_the_hull(name):
    A = np.asarray(POINT_SPATIAL[name], dtype=float)
    robot = cablespan.CableRobot.from_arrays("spatial-point", A)
    X = dyadic_grid(-0.25, 2.25, 1 / 8, 3)
    truth = hull_class(A, X)
    assert (truth == 0).sum() > 50
    np.testing.assert_array_equal(cablespan.wrench_closure(robot, X).closure, truth == 1)
    rng = np.random.default_rng(1)
    Y = rng.uniform(-0.25, 2.25, (300, 3))
    np.testing.assert_array_equal(cablespan.wrench_closure(robot, Y).closure, hull_class(A, Y) == 1)


def test_shipped_spatial_point_robot_matches_its_hull():
    robot = cablespan.load_robot(ROBOTS / "spatial_point_4cables.toml")
    rng = np.random.default_rng(2)
    Y = rng.uniform([0, 0, 0], [2, 1.8, 2], (400, 3))
    truth = hull_class(robot.anchors, Y, tol=1e-9)
    assert not np.any(truth == 0)
    np.testing.assert_array_equal(cablespan.wrench_closure(robot, Y).closure, truth == 1)


def test_boundary_point_on_a_slanted_edge_is_not_closed():
    robot = cablespan.load_robot(ROBOTS / "point_xz_3cables.toml")  # (0,0), (1,2), (2,0)
    t = np.linspace(0.05, 0.95, 19)
    edge = np.stack([t, 2 * t], 1)  # on the edge between anchors (0, 0) and (1, 2), up to rounding
    assert not cablespan.wrench_closure(robot, edge).closure.any()
    inside = edge + np.array([1e-6, 0.0])
    assert cablespan.wrench_closure(robot, inside).closure.all()


@pytest.mark.parametrize(
    ("motion", "m", "d"),
    [("planar-point", 2, 2), ("planar", 3, 2), ("spatial-point", 3, 3), ("spatial", 6, 3)],
)
def test_fewer_than_n_plus_1_cables_nothing_is_closed(motion, m, d):
    rng = np.random.default_rng(3)
    A = rng.uniform(-1, 1, (m, d))
    B = None if motion.endswith("point") else rng.uniform(-0.1, 0.1, (m, d))
    with pytest.warns(UserWarning, match="no pose can be wrench-closure"):
        robot = cablespan.CableRobot.from_arrays(motion, A, B)
    X = rng.uniform(-0.5, 0.5, (200, d))
    res = cablespan.wrench_closure(robot, X, distances=True)
    assert not res.closure.any()
    assert np.all(res.distances.max(axis=1) >= 1 / robot.n - 1e-12)  # an open pose misses by ≥ ρ


def _null_vector_truth(W: np.ndarray) -> bool:
    """m = n + 1: closed iff W has rank n and its null vector has entries of one sign, none 0."""
    _, s, Vt = np.linalg.svd(W)
    if s[-1] < 1e-9 * s[0]:
        return False
    t = Vt[-1]
    t = t if t.sum() > 0 else -t
    return bool(np.all(t > 1e-9 * np.abs(t).max()))


@pytest.mark.parametrize(
    "name", ["point_xz_3cables", "planar_basic", "kntu_planar", "caspr_spatial_7cables"]
)
def test_m_equals_n_plus_1_null_vector(name):
    robot = cablespan.load_robot(ROBOTS / f"{name}.toml")
    assert robot.m == robot.n + 1
    rng = np.random.default_rng(4)
    s = robot.default_sweep
    lo, hi = np.array(s.bounds).T
    X = rng.uniform(lo, hi, (300, len(s.axes)))
    if robot.motion == "planar":
        Rs = rng.uniform(-0.5, 0.5, 300)
    elif robot.motion == "spatial":
        Rs = np.array([ori.from_rpy(*v) for v in rng.uniform(-0.2, 0.2, (300, 3))])
    else:
        Rs = None
    W, valid = structure_matrices(robot, X, Rs)
    assert valid.all()
    truth = np.array([_null_vector_truth(w) for w in W])
    assert 10 < truth.sum() < 290
    np.testing.assert_array_equal(cablespan.wrench_closure(robot, X, Rs).closure, truth)


def test_cogiro_wrench_closure_workspace_is_empty():
    robot = cablespan.load_robot(ROBOTS / "cogiro.toml")
    rng = np.random.default_rng(5)
    s = robot.default_sweep
    lo, hi = np.array(s.bounds).T
    X = rng.uniform(lo, [hi[0], hi[1], 4.0], (300, 3))
    Rs = np.array([ori.from_rpy(*v) for v in rng.uniform(-0.5, 0.5, (300, 3))])
    res = cablespan.wrench_closure(robot, X, Rs, distances=True)
    assert res.valid.all() and not res.closure.any()
    # why: every cable pulls upwards (all anchors above every attachment point), so the force
    # −e_z is not in the cone; the verdict is carried by a target at least ρ = 1/6 away
    W, _ = structure_matrices(robot, X, Rs)
    assert np.all(W[:, 2, :] > 0)
    assert np.all(res.distances.max(axis=1) >= 1 / 6 - 1e-12)


def test_default_sweep_sample_and_distances_shape():
    robot = cablespan.load_robot(ROBOTS / "planar_basic.toml")
    th = robot.default_sweep.orientations.thetas()
    assert len(th) == 7 and math.isclose(th[0], -math.pi / 6)
    X = robot.default_sweep.positions()[::997]
    res = cablespan.wrench_closure(robot, X, th[3], distances=True)
    assert res.distances.shape == (len(X), 4) and res.iterations.shape == (len(X),)
    np.testing.assert_array_equal(res.closure, np.all(res.distances == 0, axis=1) & res.valid)
    fast = cablespan.wrench_closure(robot, X, th[3])
    assert fast.distances is None
    np.testing.assert_array_equal(fast.closure, res.closure)


def test_input_validation_messages():
    spatial = cablespan.load_robot(ROBOTS / "ipanema_1.toml")
    planar = cablespan.load_robot(ROBOTS / "kntu_planar.toml")
    with pytest.raises(ValueError, match=r"positions: expected an array of shape \(N, 3\)"):
        cablespan.wrench_closure(spatial, np.zeros((4, 2)))
    with pytest.raises(
        ValueError, match=r"positions: expected finite numbers, got \[0.0, nan, 1.0\]"
    ):
        cablespan.wrench_closure(spatial, [[0, 0, 1], [0, np.nan, 1]])
    with pytest.raises(ValueError, match=r"orientations: expected a rotation matrix \(3, 3\)"):
        cablespan.wrench_closure(spatial, np.zeros((4, 3)), np.zeros((3, 3, 3)))
    with pytest.raises(ValueError, match="orthonormal"):
        cablespan.wrench_closure(spatial, np.zeros((2, 3)), 2 * np.eye(3))
    with pytest.raises(ValueError, match=r"θ as a number or an array of shape \(4,\)"):
        cablespan.wrench_closure(planar, np.zeros((4, 2)), np.zeros(3))
    with pytest.raises(ValueError, match="finite angles"):
        cablespan.wrench_closure(planar, np.zeros((1, 2)), np.nan)
    with pytest.raises(ValueError, match="nonzero z"):
        cablespan.wrench_closure(planar, [[0, 0, 1.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = cablespan.wrench_closure(planar, [0.0, 0.0], 0.1)  # a single pose is accepted
    assert res.closure.shape == (1,)
