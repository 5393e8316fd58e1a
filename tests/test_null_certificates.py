"""The null-space certificates of the closure kernel (``cablespan.cone.kernel._certify``), for a
null space of dimension 1 (m = n + 1) and 2 (m = n + 2), against HiGHS.

One null basis N of W decides a pose either way: a direction α with ``N α > 0`` gives a positive
null vector (closed), and positive weights s with ``Nᵀ s = 0`` give ``y`` with ``Wᵀ y < 0``
(open). Both are candidates checked against the rounding floor, so they can only leave a pose
undecided, never mislabel it; these tests hold the kernel to that with HiGHS (the tension factor
and the separation depth of ``lp_reference``), on poses drawn inside the frame and on poses
bisected to within 1e-3 of the boundary from either side, and check that the certificates do
decide the clear cases (zero iterations of the cone distance).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cablespan
from cablespan.model import structure_matrices
from lp_reference import separation_depth, tension_factor

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
CASES = [
    ("ipanema_1.toml", 2),  # 8 cables, n = 6: a 2-D null space
    ("ipanema_2.toml", 2),
    ("caspr_spatial_7cables.toml", 1),  # 7 cables, n = 6: a 1-D null space
    ("planar_basic.toml", 1),  # 4 cables, n = 3
    ("kntu_planar.toml", 1),
]


def _poses(robot, N, rng):
    lo, hi = robot.anchors.min(axis=0), robot.anchors.max(axis=0)
    d = 2 if robot.motion.startswith("planar") else 3
    X = rng.uniform(lo[:d], hi[:d], (N, d))
    if robot.motion == "spatial":
        rpy = rng.uniform(-np.radians(8), np.radians(8), (N, 3))
        R = np.array([cablespan.model.from_rpy(*v) for v in rpy])
        return X, R
    if robot.motion == "planar":
        return X, rng.uniform(-0.2, 0.2, N)
    return X, None


def _lp(W):
    """HiGHS: +s (tension factor) if closed, −δ (separation depth) if open."""
    s = tension_factor(W)
    return s if s > 0 else -separation_depth(W)


def _at(R, i):
    return None if R is None else R[i : i + 1]


def _boundary_pairs(robot, X, R, depth, rng, k):
    """Up to k poses on each side of the boundary, within 1e-3 of it (LP depth), by bisection
    between a clearly closed and a clearly open pose of the same orientation (pairs alternate
    between stopping on the closed side and on the open side)."""
    closed = rng.permutation(np.flatnonzero(depth > 0.02))
    opened = rng.permutation(np.flatnonzero(depth < -0.02))
    out = []
    for n_pair, (i, j) in enumerate(zip(closed, opened, strict=False)):
        side = 1.0 if n_pair % 2 == 0 else -1.0  # alternately a closed and an open pose
        a, b = X[i], X[j]
        Ri = _at(R, i)

        def lp_at(t, a=a, b=b, Ri=Ri):
            W, ok = structure_matrices(robot, (a + t * (b - a))[None], Ri)
            return _lp(W[0]) if ok[0] else None

        lo, hi = 0.0, 1.0  # closed at lo
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            v = lp_at(mid)
            if v is None:
                break
            if 1e-5 <= side * v <= 1e-3:
                out.append((a + mid * (b - a), Ri, v))
                break
            lo, hi = (mid, hi) if v > 0 else (lo, mid)
        if len(out) >= 2 * k:
            break
    return out


@pytest.mark.parametrize(("name", "k"), CASES, ids=[c[0].removesuffix(".toml") for c in CASES])
def test_null_space_certificates_agree_with_highs(name, k):
    robot = cablespan.load_robot(ROBOTS / name)
    assert robot.m - robot.n == k
    rng = np.random.default_rng(3)
    X, R = _poses(robot, 300, rng)
    W, valid = structure_matrices(robot, X, R)
    res = cablespan.wrench_closure(robot, X, R)
    depth = np.array([_lp(w) if ok else np.nan for w, ok in zip(W, valid, strict=True)])
    clear = valid & (np.abs(depth) >= 1e-6)
    assert np.array_equal(res.closure[clear], depth[clear] > 0)
    # the certificates decide the clear cases, both ways, before any cone distance
    deep = valid & (np.abs(depth) >= 1e-2)
    assert (depth[deep] > 0).sum() >= 10 and (depth[deep] < 0).sum() >= 10
    assert np.mean(res.iterations[deep] == 0) >= 0.95
    # within 1e-3 of the boundary, on both sides: the labels are HiGHS's
    near = _boundary_pairs(robot, X, R, depth, rng, 4)
    assert any(v > 0 for *_, v in near) and any(v < 0 for *_, v in near)
    for x, Ri, v in near:
        got = cablespan.wrench_closure(robot, x[None], Ri).closure[0]
        assert bool(got) == (v > 0), (x, v)


@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_null_space_certificates_hold_at_every_scale(scale):
    """The same labels for IPAnema 1 at 1 mm and 1 km (the certificates' floors are relative)."""
    robot = cablespan.load_robot(ROBOTS / "ipanema_1.toml")
    rng = np.random.default_rng(5)
    X, R = _poses(robot, 400, rng)
    base = cablespan.wrench_closure(robot, X, R)
    scaled = cablespan.CableRobot.from_arrays(
        "spatial", robot.anchors * scale, robot.attachments * scale
    )
    got = cablespan.wrench_closure(scaled, X * scale, R)
    assert np.array_equal(got.closure, base.closure)
    assert np.array_equal(got.iterations == 0, base.iterations == 0)
