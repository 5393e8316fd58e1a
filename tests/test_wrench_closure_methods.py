"""wrench_closure's compiled kernel (the default) against its reference path, on every robot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cablespan import load_robot, wrench_closure
from cablespan.model.orientation import from_rpy

ROBOTS = sorted(
    p for p in (Path(__file__).parents[1] / "robots").glob("*.toml") if "gold" not in p.name
)


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: p.stem)
def test_kernel_matches_reference(path):
    robot = load_robot(path)
    rng = np.random.default_rng(len(path.stem))
    lo, hi = np.array(robot.default_sweep.bounds).T
    N = 400
    P = lo + (hi - lo) * rng.random((N, lo.size))
    P[:3] = robot.anchors[:3, : lo.size]  # at an anchor: a zero-length cable for point masses
    if robot.motion == "spatial":
        ori = np.array([from_rpy(*a) for a in rng.uniform(-0.3, 0.3, (N, 3))])
    elif robot.motion == "planar":
        ori = rng.uniform(-0.5, 0.5, N)
    else:
        ori = None
    for distances in (False, True):
        k = wrench_closure(robot, P, ori, distances=distances)
        r = wrench_closure(robot, P, ori, distances=distances, method="reference")
        np.testing.assert_array_equal(k.valid, r.valid)
        np.testing.assert_array_equal(k.closure, r.closure)
        if distances:
            np.testing.assert_allclose(k.distances, r.distances, rtol=0, atol=1e-9)
            assert np.all(np.isfinite(k.distances))


def test_unknown_method():
    robot = load_robot(ROBOTS[0])
    with pytest.raises(ValueError, match="method: expected one of kernel, reference, got 'lp'"):
        wrench_closure(robot, np.zeros((1, 2 if "planar" in robot.motion else 3)), method="lp")
