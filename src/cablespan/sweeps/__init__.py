"""Sweeps: the spec, the chunks, the one driver, and the executors (in process, Dask).

* :mod:`cablespan.sweeps.spec` — :class:`SweepSpec`, :func:`make_spec`, the chunk-size default;
* :mod:`cablespan.sweeps.chunks` — one chunk, a pure function (:func:`compute_chunk`);
* :mod:`cablespan.sweeps.layout` — the results Dataset's variables, coordinates and attributes;
* :mod:`cablespan.sweeps.driver` — :func:`execute`, :func:`run`, :func:`sweep`;
* :mod:`cablespan.sweeps.executors` — the :class:`Executor` interface, :class:`LocalExecutor`;
* :mod:`cablespan.sweeps.dask_executor` — :class:`DaskExecutor`, chunks as tasks on a cluster;
* :mod:`cablespan.sweeps.progress` — the progress bar or log, signals, the kernel's threads.

The reductions and the summary are :mod:`cablespan.results`' (re-exported here).
"""

from ..results.summary import (
    SweepSummary,
    constant_workspace,
    maximal_workspace,
    orientation_workspace,
    summary,
    total_workspace,
)
from .chunks import chunk_region, compute_chunk
from .dask_executor import DEFAULT_RETRIES, DaskExecutor, connect, import_distributed
from .driver import SweepOutcome, execute, executor_for, run, sweep
from .executors import Executor, LocalExecutor
from .progress import SweepInterrupted
from .spec import (
    CLUSTER_CHUNK_SIZE,
    DEFAULT_CHUNK_SIZE,
    KINDS,
    SweepSpec,
    default_chunk_size,
    make_spec,
    orientations_from_set,
)

__all__ = [
    "CLUSTER_CHUNK_SIZE",
    "DEFAULT_CHUNK_SIZE",
    "DEFAULT_RETRIES",
    "KINDS",
    "DaskExecutor",
    "Executor",
    "LocalExecutor",
    "SweepInterrupted",
    "SweepOutcome",
    "SweepSpec",
    "SweepSummary",
    "chunk_region",
    "compute_chunk",
    "connect",
    "constant_workspace",
    "default_chunk_size",
    "execute",
    "executor_for",
    "import_distributed",
    "make_spec",
    "maximal_workspace",
    "orientation_workspace",
    "orientations_from_set",
    "run",
    "summary",
    "sweep",
    "total_workspace",
]
