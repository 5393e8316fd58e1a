"""Where a sweep's chunks run: the executor interface, and the in-process executor.

An executor computes the chunks it is given and reports each as it finishes; the one driver
(:func:`cablespan.sweeps.driver.execute`) opens the store, follows the progress, handles signals
and failures, and writes what comes back. Two executors:

* :class:`LocalExecutor` — in this process, chunk after chunk, the compiled kernel on all cores
  (or ``workers`` threads);
* :class:`~cablespan.sweeps.dask_executor.DaskExecutor` — one task per chunk on a Dask cluster,
  each written into the store by its worker.

A new backend implements :class:`Executor` (four methods) and nothing else changes.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Iterator
from typing import Any, Protocol

from .chunks import compute_chunk
from .progress import kernel_threads
from .spec import SweepSpec

__all__ = ["Executor", "LocalExecutor"]


class Executor(Protocol):
    """Runs a sweep's chunks somewhere.

    :meth:`session` wraps the whole run (a cluster connection); :meth:`prepare` checks what must
    hold before any work (it raises to stop the run); :meth:`chunks` computes the chunks of
    ``todo`` and yields ``(index, arrays)`` in the order they finish, ``arrays`` None when the
    executor has written the chunk into ``store`` itself; :meth:`cancel` drops what is still
    running after a failure or an interrupt.
    """

    cluster: bool

    def session(self) -> contextlib.AbstractContextManager[Any]: ...

    def prepare(self, robot: Any, spec: SweepSpec, store: Any) -> None: ...

    def chunks(
        self, robot: Any, spec: SweepSpec, store: Any, todo: Iterable[int]
    ) -> Iterator[tuple[int, dict | None]]: ...

    def cancel(self) -> None: ...


class LocalExecutor:
    """The chunks in this process, in order (``workers``: threads of the compiled kernel)."""

    cluster = False

    def __init__(self, workers: int | None = None):
        self.workers = workers

    def session(self) -> contextlib.AbstractContextManager[Any]:
        return contextlib.nullcontext()

    def prepare(self, robot: Any, spec: SweepSpec, store: Any) -> None:
        return None

    def chunks(
        self, robot: Any, spec: SweepSpec, store: Any, todo: Iterable[int]
    ) -> Iterator[tuple[int, dict | None]]:
        with kernel_threads(self.workers):
            for i in todo:
                yield i, compute_chunk(robot, spec, i)

    def cancel(self) -> None:
        return None
