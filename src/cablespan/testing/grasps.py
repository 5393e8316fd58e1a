"""Random grasps: a few contacts of random kinds on the unit sphere, normals roughly inward."""

from __future__ import annotations

import numpy as np

from ..grasp import Contact
from ..grasp.contacts import moment_length

__all__ = ["linearised_wrench_points", "random_grasp"]


def random_grasp(rng: np.random.Generator) -> list[Contact]:
    """2 to 5 contacts of random kinds (FPC, PCwF, SFCl, SFCe) with random coefficients.

    Positions on the unit sphere, normals ``-q`` perturbed (roughly inward); ``mu`` in
    [0.1, 1), ``mu_spin`` in [0.01, 0.3) where the kind takes them.
    """
    m = int(rng.integers(2, 6))
    contacts = []
    for _ in range(m):
        q = rng.normal(size=3)
        q /= np.linalg.norm(q)
        n = -q + 0.6 * rng.normal(size=3)  # roughly inward
        n /= np.linalg.norm(n)
        kind = str(rng.choice(["FPC", "PCwF", "SFCl", "SFCe"]))
        mu = float(rng.uniform(0.1, 1.0)) if kind != "FPC" else None
        ms = float(rng.uniform(0.01, 0.3)) if kind in ("SFCl", "SFCe") else None
        contacts.append(Contact(kind, q, n, mu=mu, mu_spin=ms))
    return contacts


def linearised_wrench_points(contacts, k: int, outer: bool) -> np.ndarray:
    """The contact wrench sets (moments divided by the grasp's moment length) with each friction
    circle replaced by a k-gon, inscribed or circumscribed (radius μ / cos(π/k)), and the spin
    vertices of a linear soft finger kept: points whose convex hulls bracket the exact set's, the
    independent reference of the ε-quality (qhull on these points)."""
    L = moment_length([c.position for c in contacts], [c.mu_spin or 0.0 for c in contacts])
    ang = 2 * np.pi * np.arange(k) / k
    pts = []
    for c in contacts:
        G = c.grasp_matrix.copy()
        G[3:] /= L
        if c.kind == "FPC":
            pts.append(G.T)
            continue
        r = c.mu / (np.cos(np.pi / k) if outer else 1.0)
        U = np.stack([np.ones(k), r * np.cos(ang), r * np.sin(ang)], axis=1)
        if c.kind == "SFCl":
            U = np.column_stack([U, np.zeros(k)])
            U = np.vstack([U, [[1.0, 0.0, 0.0, c.mu_spin], [1.0, 0.0, 0.0, -c.mu_spin]]])
        pts.append(U @ G.T)
    return np.vstack(pts)
