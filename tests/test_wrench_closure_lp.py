"""Cross-check of wrench closure against an independent HiGHS LP, on every shipped robot.

LP truth. W (n × m) is wrench-closure iff rank W = n and ``W t = 0`` has a solution ``t > 0``
(equivalently ``t ≥ 1`` after scaling). Two LPs measure how far a pose is from the boundary:

* the **tension factor** ``s* = max { s : W t = 0, s ≤ t_i ≤ 1 }`` (the max-min tension ratio):
  ``s* > 0`` with full rank means closed, and ``s*`` is the depth inside;
* the **separation depth** ``δ* = max { δ : Wᵀ c ≥ δ, |c|_∞ ≤ 1 }``: ``δ* > 0`` means a direction
  ``c`` that every cable has a positive component along, i.e. strictly open.

A pose is compared when the LP's verdict is clear at the HiGHS feasibility tolerance (1e-7) with a
factor 10: closed if ``s* ≥ 1e-6`` (and σ_min/σ_max ≥ 1e-9), open if ``δ* ≥ 1e-6`` or
σ_min/σ_max < 1e-12. Poses in neither class lie within the band ``s*, δ* < 1e-6`` of the boundary
and are left out, and counted. Besides, closed poses *close* to the boundary (tension factor between
1e-5 and 1e-3, found by bisection along a ray from a deep interior pose) must be labelled closed.

Run ``.venv/bin/python tests/test_wrench_closure_lp.py [N]`` for the figures on N poses per robot.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import cablespan
from cablespan.model import orientation as ori
from cablespan.model import structure_matrices
from lp_reference import separation_depth, tension_factor

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
SHIPPED = sorted(p for p in ROBOTS.glob("*.toml") if not p.name.startswith("gold_ingot"))
BAND = 1e-6


def lp_verdict(W: np.ndarray) -> tuple[bool | None, float]:
    """(True closed / False open / None within the boundary band, tension factor)."""
    sv = np.linalg.svd(W, compute_uv=False)
    ratio = sv[-1] / sv[0] if sv.size >= W.shape[0] else 0.0
    if W.shape[1] < W.shape[0] or ratio < 1e-12:
        return False, 0.0
    s = tension_factor(W)
    if s >= BAND and ratio >= 1e-9:
        return True, s
    if separation_depth(W) >= BAND:
        return False, s
    return None, s


def sample_poses(robot, N, rng):
    """Random poses of the default sweep: uniform positions in its bounds, orientations drawn from
    its orientation set and perturbed by up to 2° (so that they are not grid values)."""
    s = robot.default_sweep
    lo, hi = np.array(s.bounds).T
    X = rng.uniform(lo, hi, (N, len(s.axes)))
    wiggle = np.radians(2.0)
    if robot.motion == "planar":
        th = rng.choice(s.orientations.thetas(), N)
        return X, th + rng.uniform(-wiggle, wiggle, N)
    if robot.motion == "spatial":
        base = s.orientations.matrices()[rng.integers(0, len(s.orientations), N)]
        tweak = np.array([ori.from_rpy(*v) for v in rng.uniform(-wiggle, wiggle, (N, 3))])
        return X, base @ tweak
    return X, None


def near_boundary_poses(robot, X, Rs, factors, rng, k):
    """Up to k closed poses with tension factor in [1e-5, 1e-3], by bisection along rays."""
    out = []
    deep = np.flatnonzero(factors > 0.02)
    scale = robot.scale
    for i in rng.permutation(deep)[: 3 * k]:
        R = None if Rs is None else Rs[i]
        d = rng.standard_normal(X.shape[1])
        d /= np.linalg.norm(d)

        def factor(t, i=i, d=d, R=R):
            W, valid = structure_matrices(robot, X[i] + t * d, R)
            return tension_factor(W[0]) if valid[0] else 0.0

        lo, hi = 0.0, scale
        if factor(hi) > 1e-5:
            continue
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            f = factor(mid)
            if 1e-5 <= f <= 1e-3:
                out.append((X[i] + mid * d, R, f))
                break
            lo, hi = (mid, hi) if f > 1e-3 else (lo, mid)
        if len(out) == k:
            break
    return out


def crosscheck(robot, N, seed=0, k_near=3):
    rng = np.random.default_rng(seed)
    X, Rs = sample_poses(robot, N, rng)
    W, valid = structure_matrices(robot, X, Rs)
    res = cablespan.wrench_closure(robot, X, Rs)
    verdicts, factors = zip(*(lp_verdict(w) for w in W), strict=True)
    factors = np.array(factors)
    compared = disagree = left_out = closed = 0
    for v, ok, got in zip(verdicts, valid, res.closure, strict=True):
        if not ok:
            continue
        if v is None:
            left_out += 1
            continue
        compared += 1
        closed += bool(v)
        disagree += bool(v) != bool(got)
    near = near_boundary_poses(robot, X, Rs, factors, rng, k_near)
    near_wrong = 0
    for x, R, _ in near:
        near_wrong += not bool(cablespan.wrench_closure(robot, x[None], R).closure[0])
    return {
        "robot": robot.name,
        "compared": compared,
        "closed": closed,
        "disagreements": disagree,
        "left_out": left_out,
        "invalid": int((~valid).sum()),
        "near_boundary": len(near),
        "near_boundary_min_factor": min((f for *_, f in near), default=None),
        "near_boundary_not_closed": near_wrong,
    }


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_lp_crosscheck(path):
    robot = cablespan.load_robot(path)
    r = crosscheck(robot, 120, seed=7, k_near=2)
    assert r["disagreements"] == 0, r
    assert r["near_boundary_not_closed"] == 0, r
    assert r["left_out"] <= 2, r  # random poses essentially never land in the 1e-6 band
    assert r["compared"] >= 118 - r["invalid"], r
    if robot.name != "cogiro":  # CoGiRo: (nearly) empty, see test_wrench_closure.py
        assert r["closed"] > 0 and r["near_boundary"] > 0, r


if __name__ == "__main__":  # pragma: no cover
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    total = {"compared": 0, "disagreements": 0, "left_out": 0, "near": 0, "near_wrong": 0}
    for path in SHIPPED:
        r = crosscheck(cablespan.load_robot(path), N, seed=11, k_near=5)
        print(r)
        total["compared"] += r["compared"]
        total["disagreements"] += r["disagreements"]
        total["left_out"] += r["left_out"]
        total["near"] += r["near_boundary"]
        total["near_wrong"] += r["near_boundary_not_closed"]
    print(total)
