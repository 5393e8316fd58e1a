"""Cross-check the grasp ε-quality of issue 18 (:func:`cablespan.grasp.epsilon_quality`) against
independent solvers on many random grasps.

* **Frictionless grasps** (FPC, 7–10 random contacts on a box): K₁ is the polytope co{wᵢ} and
  K∞ the zonotope Σ [0, wᵢ], so ε is exact from independent code: qhull's facets of the wᵢ (L1)
  and the zonotope's facets by hyperplane shifting (:func:`cablespan.feasible.zonotope.
  capacity_margin` with tensions in [0, 1], L∞). Agreement is required to 1e-9 relative, and the
  verdict (closed or not) must match.
* **Curved cones** (PCwF and SFCl contacts, 3–5, random μ and μ_s): qhull over the inscribed and
  the circumscribed k-gon linearisation of every friction circle (the soft finger's spin
  vertices kept) brackets the exact L1 value: the proven bracket of :func:`epsilon_quality`
  must overlap [lo, hi], and be within ``rtol``.

Prints the counts and the worst deviations; exits 1 on any disagreement.

    PYTHONPATH=src .venv/bin/python scripts/epsilon_crosscheck.py --fpc 10000 --curved 200
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from cablespan.feasible.zonotope import capacity_margin
from cablespan.grasp import Contact, epsilon_quality
from cablespan.grasp.contacts import moment_length
from cablespan.testing.grasps import linearised_wrench_points


def _box_contacts(rng, kinds):
    """Contacts on the faces of a 1 × 0.8 × 0.6 box, inward normals tilted a little."""
    half = np.array([0.5, 0.4, 0.3])
    out = []
    for kind in kinds:
        axis, sign = int(rng.integers(3)), float(rng.choice([-1.0, 1.0]))
        q = rng.uniform(-1.0, 1.0, size=3) * half
        q[axis] = sign * half[axis]
        n = np.zeros(3)
        n[axis] = -sign
        n = n + 0.3 * rng.normal(size=3) * (np.arange(3) != axis)
        n /= np.linalg.norm(n)
        mu = float(rng.uniform(0.2, 1.0)) if kind != "FPC" else None
        ms = float(rng.uniform(0.01, 0.2)) if kind == "SFCl" else None
        out.append(Contact(kind, q, n, mu=mu, mu_spin=ms))
    return out


def _qhull_eps(points):
    """ε of co(points) about the origin: the smallest facet offset (≤ 0: not inside)."""
    try:
        return float(np.min(-ConvexHull(points).equations[:, -1]))
    except QhullError:  # the k-gon points of one circle are coplanar: qhull needs a joggle,
        # which moves them by ~1e-11, far below the bracket's width (~1e-5 of ε at 256 sides)
        return float(np.min(-ConvexHull(points, qhull_options="QJ").equations[:, -1]))


def check_fpc(rng, count, every=1000):
    worst = {"L1": 0.0, "Linf": 0.0}
    closed = 0
    t0 = time.perf_counter()
    for i in range(count):
        if i and i % every == 0:
            print(
                f"  ... {i} FPC grasps, {closed} closed, max rel dev L1 {worst['L1']:.2e} "
                f"Linf {worst['Linf']:.2e} ({time.perf_counter() - t0:.0f} s)",
                flush=True,
            )
        contacts = _box_contacts(rng, ["FPC"] * int(rng.integers(7, 11)))
        L = moment_length([c.position for c in contacts])
        W = np.array([c.grasp_matrix[:, 0] for c in contacts])
        W[:, 3:] /= L
        m = len(contacts)
        refs = {
            "L1": max(_qhull_eps(W), 0.0),
            "Linf": max(capacity_margin(W.T, np.zeros(m), np.ones(m), np.zeros((1, 6))), 0.0),
        }
        closed += refs["L1"] > 0.0
        for norm, ref in refs.items():
            e = epsilon_quality(contacts, norm)
            if (ref > 1e-9) != e.closed or not e.lower <= e.value or not e.converged:
                raise SystemExit(f"FPC {norm}: verdict differs: ε = {e.value!r}, reference {ref!r}")
            if ref > 1e-9:
                worst[norm] = max(worst[norm], abs(e.value - ref) / ref)
    return closed, worst


def check_curved(rng, count, k, rtol):
    inside = closed = 0
    worst_gap = 0.0
    widest = 0.0
    for _ in range(count):
        kinds = [str(rng.choice(["PCwF", "SFCl"])) for _ in range(int(rng.integers(3, 6)))]
        contacts = _box_contacts(rng, kinds)
        e = epsilon_quality(contacts, "L1", rtol=rtol)
        lo = max(_qhull_eps(linearised_wrench_points(contacts, k, False)), 0.0)
        hi = max(_qhull_eps(linearised_wrench_points(contacts, k, True)), 0.0)
        # both are proven brackets of the same ε: they must overlap (at rtol 1e-9 the proven
        # one is a point at that scale)
        if not (e.value >= lo * (1 - 1e-12) and e.lower <= hi * (1 + 1e-12)):
            raise SystemExit(
                f"curved: ε ∈ [{e.lower!r}, {e.value!r}] misses the linearised [{lo!r}, {hi!r}]"
            )
        if lo > 0.0 and not e.closed:
            raise SystemExit("curved: the inscribed linearisation is closed, ε calls it open")
        if e.closed:
            closed += 1
            worst_gap = max(worst_gap, (e.value - e.lower) / e.value)
            widest = max(widest, (hi - lo) / e.value)
        inside += 1
    return inside, closed, worst_gap, widest


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fpc", type=int, default=10000, help="frictionless grasps (L1 and Linf)")
    parser.add_argument("--curved", type=int, default=200, help="PCwF/SFCl grasps (L1)")
    parser.add_argument("--k", type=int, default=256, help="polygon sides of the linearisation")
    parser.add_argument("--rtol", type=float, default=1e-9, help="rtol of the curved ε")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    closed, worst = check_fpc(rng, args.fpc)
    t1 = time.perf_counter()
    print(
        f"FPC grasps {args.fpc:6d}  closed {closed:6d}  max rel dev: L1 vs qhull "
        f"{worst['L1']:.2e}  Linf vs zonotope facets {worst['Linf']:.2e}  ({t1 - t0:.0f} s)"
    )
    inside, n_closed, gap, widest = check_curved(rng, args.curved, args.k, args.rtol)
    t2 = time.perf_counter()
    print(
        f"curved     {args.curved:6d}  closed {n_closed:6d}  inside the {args.k}-gon bracket "
        f"{inside}/{args.curved}  (bracket width ≤ {widest:.1e} of ε; proven gap of ε ≤ "
        f"{gap:.1e})  ({t2 - t1:.0f} s)"
    )
    ok = max(worst.values()) <= 1e-9 and gap <= args.rtol * (1 + 1e-6) + 1e-9
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
