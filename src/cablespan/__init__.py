"""cablespan: where a cable-driven parallel robot can hold any wrench.

The closure test is the cone-distance algorithm of the seed paper ("A New Distance
Algorithm and Its Application to General Force-Closure Test"): see :mod:`cablespan.cone`.

The pipeline, one subpackage a stage: :mod:`~cablespan.model` (robot file → :class:`CableRobot`)
→ :mod:`~cablespan.poses` (pose sets) → :mod:`~cablespan.cone` and :mod:`~cablespan.criteria`
(the per-pose kernels) → :mod:`~cablespan.sweeps` (chunks, driver, executors) →
:mod:`~cablespan.results` (store, views, summary) → :mod:`~cablespan.outputs` (rerun, figures)
→ :mod:`~cablespan.cli`. ``cablespan.sweep(...)`` runs a sweep.
"""

from . import compat, sweep  # sweep: a callable module, cablespan.sweep(...) runs a sweep
from .cone import (
    ClosureResult,
    ConeDistance,
    FiniteSet,
    LinearImage,
    SupportSet,
    Union,
    closure_test,
    cone_distance,
    regular_simplex,
    seed_simplex,
)
from .criteria import (
    ClosureMetrics,
    WrenchClosure,
    WrenchFeasible,
    closure_metrics,
    wrench_closure,
    wrench_feasible,
)
from .errors import ArgumentError, CablespanError, ConfigError, OutputError
from .model import CableRobot, load_robot
from .poses import Orientations, PositionGrid, PositionList
from .results import open_results
from .results.shape import workspace_shape
from .version import __version__

compat.install()  # the old module paths (cablespan.kernel, cablespan.robot, ...) as aliases

__all__ = [
    "ArgumentError",
    "CableRobot",
    "CablespanError",
    "ClosureMetrics",
    "ClosureResult",
    "ConeDistance",
    "ConfigError",
    "FiniteSet",
    "LinearImage",
    "Orientations",
    "OutputError",
    "PositionGrid",
    "PositionList",
    "SupportSet",
    "Union",
    "WrenchClosure",
    "WrenchFeasible",
    "__version__",
    "closure_metrics",
    "closure_test",
    "cone_distance",
    "load_robot",
    "open_results",
    "regular_simplex",
    "seed_simplex",
    "sweep",
    "workspace_shape",
    "wrench_closure",
    "wrench_feasible",
]


def __getattr__(name: str):
    """``cablespan.orientation``, ``cablespan.kernel``...: the old module names, imported on use."""
    if name in compat.MOVED:
        return compat.moved(name)
    raise AttributeError(f"module 'cablespan' has no attribute {name!r}")
