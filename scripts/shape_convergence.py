"""Convergence of the workspace measure: grid estimate vs refined (cablespan.workspace_shape).

IPAnema 1 at identity orientation, whose wrench-closure region is the open box bounded by the
anchor planes shifted by the attachments (derived here from the robot's anchors and
attachments), swept at several resolutions; and a planar point mass, whose region is the open
convex hull of its anchors (area from qhull). Each row: the grid step, the grid estimate
(closed points × cell measure) and the refined measure with their relative errors, the time of
the sweep and of the refinement measured in the same run, and the exact tests refinement spent.

    .venv/bin/python scripts/shape_convergence.py
    .venv/bin/python scripts/shape_convergence.py --steps 0.5 0.25 0.125 0.0625
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

import cablespan
from cablespan.poses import PositionGrid

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def box_volume(robot) -> float:
    """The analytic box: per axis, the anchor planes shifted by the attachments."""
    a, b = robot.anchors, robot.attachments
    vol = 1.0
    for j in range(3):
        upper = a[:, j] > a[:, j].mean()
        vol *= np.min(a[upper, j] - b[upper, j]) - np.max(a[~upper, j] - b[~upper, j])
    return float(vol)


def row(step, grid, refined, truth, t_sweep, t_shape, tests) -> str:
    return (
        f"{step:>8.4g} {grid:>12.6f} {(grid - truth) / truth:>+11.2e} {refined:>12.6f} "
        f"{(refined - truth) / truth:>+11.2e} {t_sweep:>8.2f} {t_shape:>8.2f} {tests:>9d}"
    )


HEADER = (
    f"{'step':>8} {'grid':>12} {'grid err':>11} {'refined':>12} {'ref. err':>11} "
    f"{'sweep s':>8} {'shape s':>8} {'tests':>9}"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", nargs="+", type=float, default=[0.5, 0.25, 0.125])
    parser.add_argument("--counts", nargs="+", type=int, default=[11, 21, 41, 81])
    args = parser.parse_args()

    robot = cablespan.load_robot(ROBOTS / "ipanema_1.toml")
    truth = box_volume(robot)
    bounds = robot.default_sweep.bounds
    print(f"IPAnema 1 at identity: analytic box volume {truth:.6f} m³ (default step 0.125 m)")
    print(HEADER)
    for step in args.steps:
        grid = PositionGrid.from_step(bounds, step)
        t0 = time.perf_counter()
        ds = cablespan.sweep(robot, grid)
        t1 = time.perf_counter()
        shape = cablespan.workspace_shape(ds, robot)
        t2 = time.perf_counter()
        print(
            row(step, shape.measure_grid, shape.measure, truth, t1 - t0, t2 - t1, shape.evaluations)
        )

    anchors = np.array([[-1.0, -0.8], [0.9, -1.0], [1.0, 0.7], [-0.2, 1.0], [-1.0, 0.3]])
    point = cablespan.CableRobot.from_arrays("planar-point", anchors)
    truth = float(ConvexHull(anchors).volume)
    print(f"\nplanar point mass, 5 anchors: hull area {truth:.6f} m²")
    print(HEADER)
    for count in args.counts:
        grid = PositionGrid.from_count([(-1.1, 1.1)] * 2, count)
        t0 = time.perf_counter()
        ds = cablespan.sweep(point, grid)
        t1 = time.perf_counter()
        shape = cablespan.workspace_shape(ds, point)
        t2 = time.perf_counter()
        step = 2.2 / (count - 1)
        print(
            row(step, shape.measure_grid, shape.measure, truth, t1 - t0, t2 - t1, shape.evaluations)
        )


if __name__ == "__main__":
    main()
