"""A certificate holds in every frame and unit: IPAnema 1 at identity, moved far from its frame's
origin and scaled to kilometres and millimetres.

The truth is analytic: IPAnema 1's closure region at identity is the box |x| < 1.94,
|y| < 1.44, 0 < z < 2 (tests/test_certify.py), which moves and scales with the robot. In every
variant each inside box lies strictly within that box, each outside box misses its interior, and
the certificate is the unmoved one (the same boxes, measured; asserted to 0.1 % of the volume):
the proofs' rounding allowance (η = 1e-9 relative) covers a translation of 10⁴ robot sizes, and
the budget's cut among boxes of one size does not depend on the last bits of their corners
(before that fix, kilometres certified 1.4 % less at the same budget).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cablespan import load_robot
from cablespan.certify import certify
from cablespan.model.robot import CableRobot

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
LO, HI = np.array([-1.94, -1.44, 0.0]), np.array([1.94, 1.44, 2.0])
BOUNDS = np.array([[-2.5, 2.5], [-2.0, 2.0], [-0.5, 2.5]])


def _moved(robot, s, t):
    return CableRobot.from_arrays(
        robot.motion, s * robot.anchors + t, s * robot.attachments, name="moved",
        tension_limits=robot.tension_limits, gravity=None,
    )  # fmt: skip


@pytest.fixture(scope="module")
def base():
    robot = load_robot(ROBOTS / "ipanema_1.toml")
    return robot, certify(robot, BOUNDS, tol=0.01, max_boxes=15_000)


@pytest.mark.parametrize(
    ("s", "shift"),
    [(1.0, 1e4), (1e-3, 0.0), (1e3, 0.0), (1e-3, 1e4)],
    ids=["far-origin", "kilometres", "millimetres", "kilometres-far"],
)
def test_certificate_in_moved_and_scaled_frames(base, s, shift):
    robot, c0 = base
    t = shift * float(robot.scale) * s * np.array([1.0, -0.7, 0.3])
    moved = _moved(robot, s, t)
    c = certify(moved, s * BOUNDS + t[:, None], tol=0.01 * s, max_boxes=15_000)
    lo, hi = s * LO + t, s * HI + t
    ins, outs = c.inside, c.outside
    assert len(ins) > 100 and len(outs) > 100
    assert np.all(ins[:, 0] > lo) and np.all(ins[:, 1] < hi)  # strictly within
    meets = np.all(outs[:, 0] < hi, axis=1) & np.all(outs[:, 1] > lo, axis=1)
    assert not meets.any()
    # measured: the same boxes (2033 inside, 1369 outside) and volumes equal to 2e-12; the
    # margins leave room for a marginal box to fall the other way on another platform's BLAS
    assert c.volume_inside / s**3 == pytest.approx(c0.volume_inside, rel=1e-3)
    assert abs(len(ins) - len(c0.inside)) <= 0.005 * len(c0.inside)
    assert abs(len(outs) - len(c0.outside)) <= 0.005 * len(c0.outside)
    lo_v, hi_v = c.bracket
    assert lo_v < np.prod(hi - lo) < hi_v
