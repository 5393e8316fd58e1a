"""``cablespan.sweep``: the function :func:`cablespan.sweeps.sweep`, and its old module.

``cablespan.sweep(robot, ...)`` runs a sweep (as the README shows), and ``import cablespan.sweep
as m`` / ``from cablespan.sweep import make_spec`` still find the names this module held before
the sweep code moved to :mod:`cablespan.sweeps`: the module is callable (its class calls
:func:`cablespan.sweeps.sweep`), so the function and the module no longer shadow each other.
New code imports from :mod:`cablespan.sweeps`.
"""

import sys
import types

from .sweeps import (
    DEFAULT_CHUNK_SIZE,
    KINDS,
    SweepInterrupted,
    SweepOutcome,
    SweepSpec,
    SweepSummary,
    chunk_region,
    compute_chunk,
    constant_workspace,
    make_spec,
    maximal_workspace,
    orientation_workspace,
    orientations_from_set,
    run,
    summary,
    sweep,
    total_workspace,
)

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "KINDS",
    "SweepInterrupted",
    "SweepOutcome",
    "SweepSpec",
    "SweepSummary",
    "chunk_region",
    "compute_chunk",
    "constant_workspace",
    "make_spec",
    "maximal_workspace",
    "orientation_workspace",
    "orientations_from_set",
    "run",
    "summary",
    "sweep",
    "total_workspace",
]


class _CallableModule(types.ModuleType):
    """A module that is also :func:`cablespan.sweeps.sweep`."""

    def __call__(self, *args, **kwargs):
        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
