"""The grasp ε-quality (issue 18) against independent solvers: qhull (L1) and the zonotope's
facets by hyperplane shifting (Linf) exactly on polytopes (frictionless contacts), and the
bracket of qhull on inscribed / circumscribed linearised cones for friction cones and soft
fingers. The 10^4-grasp run is scripts/epsilon_crosscheck.py."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from cablespan.feasible.zonotope import capacity_margin
from cablespan.grasp import Contact, epsilon_quality, load_grasp
from cablespan.grasp.contacts import moment_length
from cablespan.testing.grasps import linearised_wrench_points


def _box_fpc(rng):
    """Frictionless contacts on the faces of a box, two per face, jittered: force-closure."""
    contacts = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            for _ in range(2):
                q = rng.uniform(-0.4, 0.4, size=3) * np.array([1.0, 0.8, 0.6])
                q[axis] = sign * (0.5, 0.4, 0.3)[axis]
                n = np.zeros(3)
                n[axis] = -sign
                contacts.append(Contact("FPC", q, n))
    return contacts


def _wrenches(contacts):
    L = moment_length([c.position for c in contacts])
    G = np.array([c.grasp_matrix[:, 0] for c in contacts])
    G[:, 3:] /= L
    return G


def _qhull_eps(points, joggle=False):
    # joggle: for the symmetric linearisations of the seed's grasp, whose exactly coplanar
    # points qhull cannot triangulate otherwise; it moves them by ~1e-11, far below the
    # bracket's width (~1e-3 of ε at 64 sides)
    hull = ConvexHull(points, qhull_options="QJ" if joggle else None)
    return float(np.min(-hull.equations[:, -1]))


@pytest.mark.parametrize("seed", [0])
def test_epsilon_of_frictionless_grasp_is_qhulls(seed):
    contacts = _box_fpc(np.random.default_rng(seed))
    W = _wrenches(contacts)
    e1 = epsilon_quality(contacts, "L1")
    assert e1.closed and e1.converged
    assert e1.value == pytest.approx(_qhull_eps(W), rel=1e-9)
    assert e1.lower <= e1.value
    # the direction attains the value: h(u) = max_i u·w_i
    assert np.max(W @ e1.direction) == pytest.approx(e1.value, rel=1e-12)
    assert e1.value - e1.lower <= 1e-9 * e1.value
    # Linf: the zonotope Σ [0, w_i], its inradius by hyperplane shifting (tensions in [0, 1])
    m = len(W)
    ref = capacity_margin(W.T, np.zeros(m), np.ones(m), np.zeros((1, 6)))
    einf = epsilon_quality(contacts, "Linf")
    assert einf.closed and einf.converged
    assert einf.value == pytest.approx(ref, rel=1e-9)
    assert einf.lower <= einf.value <= einf.lower * (1 + 1e-9) + 1e-10
    assert einf.value >= e1.value  # the Minkowski sum contains the hull


def test_not_force_closure_is_zero_with_a_separating_direction():
    g = load_grasp("robots/gold_ingot_a.toml")  # μ = 0.5 < 1/√3: not force-closure
    for norm in ("L1", "Linf"):
        e = epsilon_quality(g, norm)
        assert e.value == 0.0 and not e.closed
        # every contact wrench has u·w ≤ 0: the proof that the origin is not interior
        L = e.moment_length
        for c in g.contacts:
            assert c.scaled_wrench_set(L).support(e.direction)[0] <= 1e-12


def _random_pcwf(rng):
    """Four point contacts with friction on the unit sphere, normals roughly inward (generic)."""
    contacts = []
    for _ in range(4):
        q = rng.normal(size=3)
        q /= np.linalg.norm(q)
        n = -q + 0.3 * rng.normal(size=3)
        contacts.append(Contact("PCwF", q, n / np.linalg.norm(n), mu=0.8))
    return contacts


def test_friction_cone_inside_the_linearised_bracket():
    """ε of exact friction cones between those of the inscribed and circumscribed 48-gon
    linearisations (qhull)."""
    from cablespan.grasp import force_closure

    rng = np.random.default_rng(1)
    contacts = _random_pcwf(rng)
    while not force_closure(contacts).closed:
        contacts = _random_pcwf(rng)
    lo = _qhull_eps(linearised_wrench_points(contacts, 48, False))
    hi = _qhull_eps(linearised_wrench_points(contacts, 48, True))
    e = epsilon_quality(contacts, "L1", rtol=1e-6)
    assert e.closed and e.converged and 0 < lo < hi
    assert lo <= e.lower <= e.value <= hi  # the proven bracket inside the linearised one
    assert e.value - e.lower <= 1e-6 * e.value


def test_gold_ingot_b_inside_the_linearised_bracket():
    """The seed's grasp (b), two linear soft fingers and two frictionless contacts: the proven
    bracket lies inside qhull's on 64-gon linearisations from both sides."""
    g = load_grasp("robots/gold_ingot_b.toml")
    lo = _qhull_eps(linearised_wrench_points(g.contacts, 64, False), joggle=True)
    hi = _qhull_eps(linearised_wrench_points(g.contacts, 64, True), joggle=True)
    e = epsilon_quality(g, "L1", rtol=1e-6)
    assert e.closed and e.converged and 0 < lo < hi
    assert lo <= e.lower <= e.value <= hi
    assert e.value - e.lower <= 1e-6 * e.value
    # the direction attains the value: h(u) = max_i h_i(u)
    hs = [c.scaled_wrench_set(e.moment_length).support(e.direction)[0] for c in g.contacts]
    assert max(hs) == pytest.approx(e.value, rel=1e-12)


def test_bad_norm_is_refused():
    with pytest.raises(ValueError, match="norm: expected one of L1, Linf"):
        epsilon_quality(load_grasp("robots/gold_ingot_a.toml"), "L2")


def _random_curved(rng):
    """Four contacts on the unit sphere, friction cones and linear soft fingers, force-closure."""
    from cablespan.grasp import force_closure

    while True:
        contacts = []
        for kind in ("PCwF", "SFCl", "PCwF", "SFCl"):
            q = rng.normal(size=3)
            q /= np.linalg.norm(q)
            n = -q + 0.3 * rng.normal(size=3)
            mu = float(rng.uniform(0.4, 0.9))
            ms = 0.05 if kind == "SFCl" else None
            contacts.append(Contact(kind, q, n / np.linalg.norm(n), mu=mu, mu_spin=ms))
        if force_closure(contacts).closed:
            return contacts


def _count_add_points(monkeypatch):
    from scipy.spatial import ConvexHull

    calls = []
    original = ConvexHull.add_points

    def counted(self, points, restart=False):
        calls.append(len(points))
        return original(self, points, restart)

    monkeypatch.setattr(ConvexHull, "add_points", counted)
    return calls


def _polygon_support(contacts, L, k, outer, u, linf):
    """h at u of the grasp's wrench sets with k-gon friction circles (inscribed / circumscribed):
    an independent support value (a max over polygon vertices, not the closed form)."""
    hs = []
    for c in contacts:
        G = c.grasp_matrix.copy()
        G[3:] /= L
        ang = 2 * np.pi * np.arange(k) / k
        r = c.mu / (np.cos(np.pi / k) if outer else 1.0)
        F = np.stack([np.ones(k), r * np.cos(ang), r * np.sin(ang)], axis=1)
        if c.kind == "SFCl":
            F = np.column_stack([F, np.zeros(k)])
            F = np.vstack([F, [[1.0, 0.0, 0.0, c.mu_spin], [1.0, 0.0, 0.0, -c.mu_spin]]])
        hs.append(float(np.max(F @ (G.T @ u))))
    hs = np.array(hs)
    return float(np.sum(np.maximum(hs, 0.0))) if linf else float(np.max(hs))


def test_curved_grasp_to_1e9_on_the_incremental_hull(monkeypatch):
    """A random friction-cone / soft-finger grasp to the default rtol 1e-9, through qhull's
    incremental updates: the proven L1 bracket inside qhull's on 32-gon linearisations from both
    sides; both norms' values attained (between the inscribed and circumscribed polygons' support
    values at the direction); ε₁ ≤ ε∞."""
    contacts = _random_curved(np.random.default_rng(3))
    calls = _count_add_points(monkeypatch)
    e1 = epsilon_quality(contacts, "L1")
    einf = epsilon_quality(contacts, "Linf")
    assert calls, "the inner polytope was not updated incrementally"
    lo = _qhull_eps(linearised_wrench_points(contacts, 32, False), joggle=True)
    hi = _qhull_eps(linearised_wrench_points(contacts, 32, True), joggle=True)
    assert 0 < lo <= e1.lower <= e1.value <= hi
    L = e1.moment_length
    for e, linf in ((e1, False), (einf, True)):
        assert e.closed and e.converged
        assert e.value - e.lower <= 1e-9 * e.value + 1e-12
        h_in = _polygon_support(contacts, L, 512, False, e.direction, linf)
        h_out = _polygon_support(contacts, L, 512, True, e.direction, linf)
        assert h_in * (1 - 1e-12) <= e.value <= h_out * (1 + 1e-12)
    assert e1.value <= einf.lower * (1 + 1e-9)


def test_linf_ball_inside_the_circumscribed_sum():
    """The proven Linf ball lies inside the Minkowski sum of the circumscribed 64-gon sets along
    the direction and near it: HiGHS's largest t with t·u in the sum is at least ``lower``."""
    from scipy.optimize import linprog

    contacts = _random_curved(np.random.default_rng(4))
    e = epsilon_quality(contacts, "Linf")
    assert e.closed and e.converged
    k = 64
    sizes = [k + (2 if c.kind == "SFCl" else 0) for c in contacts]
    pts = linearised_wrench_points(contacts, k, True)
    blocks = np.split(pts, np.cumsum(sizes)[:-1])
    V = np.vstack(blocks)
    owner = np.repeat(np.arange(len(blocks)), [len(b) for b in blocks])
    n = len(V)
    A_ub = np.zeros((len(blocks), n + 1))
    A_ub[owner, np.arange(n)] = 1.0
    rng = np.random.default_rng(0)
    for v in [e.direction] + [e.direction + 0.05 * rng.normal(size=6) for _ in range(4)]:
        v = v / np.linalg.norm(v)
        cost = np.zeros(n + 1)
        cost[-1] = -1.0
        res = linprog(
            cost,
            A_ub=A_ub,
            b_ub=np.ones(len(blocks)),
            A_eq=np.hstack([V.T, -v[:, None]]),
            b_eq=np.zeros(6),
            method="highs",
        )
        assert res.status == 0
        assert e.lower <= res.x[-1] * (1 + 1e-9)


def test_failed_incremental_update_rebuilds_with_the_same_bracket(monkeypatch):
    """If qhull cannot add points incrementally, the hull is rebuilt from scratch (merging
    allowed) for the rest of the run; the proven bracket is that of the incremental run."""
    from scipy.spatial import ConvexHull, QhullError

    contacts = _random_curved(np.random.default_rng(3))
    ref = epsilon_quality(contacts, "L1")

    def refuse(self, points, restart=False):
        raise QhullError("refused by the test")

    monkeypatch.setattr(ConvexHull, "add_points", refuse)
    e = epsilon_quality(contacts, "L1")
    assert e.closed and e.converged
    assert e.lower <= ref.value * (1 + 1e-12) and ref.lower <= e.value * (1 + 1e-12)
    assert e.value == pytest.approx(ref.value, rel=2e-9)
