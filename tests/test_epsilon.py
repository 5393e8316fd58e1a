"""The grasp ε-quality (issue 18) against qhull: exactly on polytopes (frictionless contacts),
and inside the bracket of inscribed / circumscribed linearised cones for friction cones."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from cablespan.grasp import Contact, epsilon_quality, load_grasp
from cablespan.grasp.contacts import moment_length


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


def _qhull_eps(points):
    return float(np.min(-ConvexHull(points).equations[:, -1]))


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
    einf = epsilon_quality(contacts, "Linf", max_steps=3)
    assert einf.closed and einf.lower <= einf.value
    assert einf.lower >= e1.value * (1 - 1e-9)  # the Minkowski sum contains the hull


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

    rng = np.random.default_rng(11)
    contacts = _random_pcwf(rng)
    while not force_closure(contacts).closed:
        contacts = _random_pcwf(rng)
    L = moment_length([c.position for c in contacts])
    k = 48
    ang = 2 * np.pi * np.arange(k) / k

    def linearised(outer):
        pts = []
        for c in contacts:
            G = c.grasp_matrix.copy()
            G[3:] /= L
            r = c.mu / (np.cos(np.pi / k) if outer else 1.0)
            U = np.stack([np.ones(k), r * np.cos(ang), r * np.sin(ang)], axis=1)
            pts.append(U @ G.T)
        return np.vstack(pts)

    lo, hi = _qhull_eps(linearised(False)), _qhull_eps(linearised(True))
    e = epsilon_quality(contacts, "L1")
    assert e.closed and 0 < lo < hi
    assert lo <= e.value * (1 + 1e-9) and e.value <= hi * (1 + 1e-9)
    assert e.lower <= e.value
