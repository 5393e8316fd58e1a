"""Random grasps: a few contacts of random kinds on the unit sphere, normals roughly inward."""

from __future__ import annotations

import numpy as np

from ..grasp import Contact

__all__ = ["random_grasp"]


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
