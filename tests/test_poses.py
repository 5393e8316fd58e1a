"""Pose sets: grids, pose lists, orientation sets (checked against pinocchio and geometry)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cablespan.errors import ConfigError
from cablespan.poses import Orientations, PositionGrid, PositionList


def test_grid_by_step_includes_endpoints_and_blocks_tile_the_grid():
    g = PositionGrid.from_step([(-1.0, 1.0), (0.0, 0.5), (0.0, 0.3)], 0.1)
    assert g.shape == (21, 6, 4)
    assert g.axes[0][0] == -1.0 and math.isclose(g.axes[0][-1], 1.0)
    assert math.isclose(g.cell_measure, 1e-3)
    full = np.stack(np.meshgrid(*g.axes, indexing="ij"), axis=-1)
    block = g.block((slice(3, 7), slice(0, 6), slice(1, 3)))
    np.testing.assert_array_equal(block, full[3:7, 0:6, 1:3].reshape(-1, 3))


def test_grid_by_count_and_errors():
    g = PositionGrid.from_count([(0.0, 1.0), (2.0, 4.0)], [11, 3])
    np.testing.assert_allclose(g.axes[1], [2.0, 3.0, 4.0])
    assert g.size == 33
    assert PositionGrid.from_count([(0.0, 1.0), (0.0, 1.0)], 1).cell_measure is None
    with pytest.raises(ConfigError, match="step > 0"):
        PositionGrid.from_step([(0, 1), (0, 1)], 0.0)
    with pytest.raises(ConfigError, match="min ≤ max"):
        PositionGrid.from_step([(1, 0), (0, 1)], 0.1)


def test_pose_list_csv_npy(tmp_path):
    csv = tmp_path / "traj.csv"
    csv.write_text("# a trajectory\nx,y,z\n0,0,1\n0.5, 0.25, 1.5\n\n1,1,2\n")
    pl = PositionList.load(csv)
    np.testing.assert_allclose(pl.positions, [[0, 0, 1], [0.5, 0.25, 1.5], [1, 1, 2]])
    npy = tmp_path / "traj.npy"
    np.save(npy, pl.positions)
    assert PositionList.load(npy).digest == pl.digest
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n1,a\n")
    with pytest.raises(ConfigError, match=r"bad.csv: line 2"):
        PositionList.load(bad)
    with pytest.raises(ConfigError, match="cannot read"):
        PositionList.load(tmp_path / "missing.csv")


@pytest.mark.parametrize(
    ("text", "where", "what"),
    [
        ("x,y\n0,0\n1,nan\n", "line 3", "expected finite numbers"),
        ("x,y\n0,0\n1,2,3\n", "line 3", "expected 2 values, got 3"),
        ("x,y\n", None, "no data lines"),
        (b"\xff\xfe0,0\n", None, "expected a UTF-8 text CSV"),
    ],
)
def test_trajectory_csv_errors_are_one_line(tmp_path, text, where, what):
    """One CSV reader (poses.read_csv_lines / csv_numbers) for trajectories and recorded poses:
    every error names the file, the line and what was expected."""
    from cablespan.cli.record import read_poses

    path = tmp_path / "traj.csv"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    for load in (PositionList.load, lambda p: read_poses(p, "planar-point")):
        with pytest.raises(ConfigError) as err:
            load(path)
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(str(path)) and what in msg, msg
        if where is not None:
            assert f": {where}: " in msg, msg


def test_trajectory_csv_with_a_byte_order_mark(tmp_path):
    path = tmp_path / "excel.csv"
    path.write_bytes("\ufeffx,y\n0.5,0.25\n".encode())
    np.testing.assert_allclose(PositionList.load(path).positions, [[0.5, 0.25]])


def test_rpy_grid_matches_pinocchio_and_round_trips():
    o = Orientations.rpy_grid((-0.2, 0.2, 3), (-0.1, 0.1, 2), (0.0, 0.5, 2))
    assert len(o) == 12
    roll, pitch, yaw = np.meshgrid(
        np.linspace(-0.2, 0.2, 3), np.linspace(-0.1, 0.1, 2), [0.0, 0.5], indexing="ij"
    )
    for k, (r, p, y) in enumerate(zip(roll.ravel(), pitch.ravel(), yaw.ravel(), strict=True)):
        np.testing.assert_allclose(o.matrices[k], pin.rpy.rpyToMatrix(r, p, y), atol=1e-15)
        np.testing.assert_allclose(o.rpys[k], [r, p, y], atol=1e-12)
        x, yq, z, w = o.quaternions[k]
        np.testing.assert_allclose(
            pin.Quaternion(w, x, yq, z).toRotationMatrix(), o.matrices[k], atol=1e-12
        )


def test_theta_grid():
    o = Orientations.theta_grid(-0.5, 0.5, 5)
    np.testing.assert_allclose(o.thetas, np.linspace(-0.5, 0.5, 5), atol=1e-15)
    assert o.motion == "planar"


def test_so3_is_deterministic_and_spread():
    a, b = Orientations.so3(200), Orientations.so3(200)
    np.testing.assert_array_equal(a.matrices, b.matrices)
    R = a.matrices
    np.testing.assert_allclose(
        np.einsum("kji,kjl->kil", R, R), np.tile(np.eye(3), (200, 1, 1)), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    # Haar measure: E[R] = 0; a spread set has a small mean and no near duplicates
    assert np.abs(R.mean(axis=0)).max() < 0.05
    q = a.quaternions
    dots = np.abs(q @ q.T) - 2 * np.eye(200)
    angle_min = 2 * np.arccos(np.clip(dots.max(), -1, 1))
    assert angle_min > math.radians(5)  # 200 points: mean spacing ≈ 40°, none collapsed


def test_tilt_cone_within_cap_and_starts_at_nominal():
    nominal = (0.1, -0.2, 0.3)
    o = Orientations.tilt_cone(math.radians(20), 40, nominal)
    R0 = pin.rpy.rpyToMatrix(*nominal)
    np.testing.assert_allclose(o.matrices[0], R0, atol=1e-14)
    z0 = R0[:, 2]
    tilts = np.degrees(np.arccos(np.clip(o.matrices[:, :, 2] @ z0, -1, 1)))
    assert tilts.max() == pytest.approx(20.0, abs=1e-9)
    assert np.all(tilts <= 20.0 + 1e-9)
    assert len(np.unique(np.round(o.matrices.reshape(40, -1), 9), axis=0)) == 40


def test_csv_comments_and_line_numbers_are_physical(tmp_path):
    """A comment is a physical line starting with # (quotes in it do not open a field); line
    numbers in errors are the physical lines where the record starts."""
    from cablespan.poses import read_csv_lines

    path = tmp_path / "c.csv"
    path.write_text('# a note, "unbalanced\nx,y\n\n0,"1\n"\n  # indented\n2,3\n')
    assert read_csv_lines(path) == [(2, ["x", "y"]), (4, ["0", "1"]), (7, ["2", "3"])]
    np.testing.assert_allclose(PositionList.load(path).positions, [[0, 1], [2, 3]])
    path.write_text('x,y\n0,"a\nb"\n1,nan\n')
    with pytest.raises(ConfigError, match=r"c.csv: line 2: expected numbers x, y\[, z\]"):
        PositionList.load(path)  # the record "0,\"a\nb\"" starts on line 2, ends on line 3
