"""cablespan: where a cable-driven parallel robot can hold any wrench.

The closure test is the cone-distance algorithm of the seed paper ("A New Distance
Algorithm and Its Application to General Force-Closure Test"): see :mod:`cablespan.cone`.
"""

from .closure import ClosureResult, closure_test, regular_simplex, seed_simplex
from .cone import ConeDistance, FiniteSet, LinearImage, SupportSet, Union, cone_distance
from .robot import CableRobot, load_robot
from .sweep import sweep  # cablespan.sweep is this function; import from the module by name
from .workspace import WrenchClosure, wrench_closure

__version__ = "0.1.0"

__all__ = [
    "CableRobot",
    "ClosureResult",
    "ConeDistance",
    "FiniteSet",
    "LinearImage",
    "SupportSet",
    "Union",
    "WrenchClosure",
    "__version__",
    "closure_test",
    "cone_distance",
    "load_robot",
    "regular_simplex",
    "seed_simplex",
    "sweep",
    "wrench_closure",
]
