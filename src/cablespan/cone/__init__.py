"""The seed paper's algorithm: the §III cone distance and the §IV closure test.

* :mod:`cablespan.cone.distance` — support-mapping sets and the cone distance (Theorems 1–3,
  equations (5)–(22));
* :mod:`cablespan.cone.closure` — the force-closure test by regular-simplex targets
  (Proposition 2);
* :mod:`cablespan.cone.tolerances` — every tolerance, relative to the data's scale, in one place;
* :mod:`cablespan.cone.basis`, :mod:`cablespan.cone.batch`, :mod:`cablespan.cone.kernel` — the
  pivoted basis, the batched reference and the compiled (numba) closure kernels.
"""

from . import tolerances
from .closure import ClosureResult, closure_test, regular_simplex, seed_simplex, simplex_inradius
from .distance import ConeDistance, FiniteSet, LinearImage, SupportSet, Union, cone_distance

__all__ = [
    "ClosureResult",
    "ConeDistance",
    "FiniteSet",
    "LinearImage",
    "SupportSet",
    "Union",
    "closure_test",
    "cone_distance",
    "regular_simplex",
    "seed_simplex",
    "simplex_inradius",
    "tolerances",
]
