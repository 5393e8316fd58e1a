"""The Dask backend of :mod:`cablespan.sweep`: chunks as tasks on a ``distributed`` cluster.

Each sweep chunk is one task, ``compute_chunk`` followed by ``ResultsStore.write_chunk`` *on the
worker*, so the chunk's data never travels back to the client: the workers must all reach the
store (``out``): a path on a filesystem they share (made absolute here, so it must be the same
path on every machine), or an fsspec URL (``s3://bucket/run.zarr``, ``file:///shared/run.zarr``;
see :mod:`cablespan.store`). Without ``out`` the chunks' arrays are sent back and assembled in the
client's memory (small sweeps only).

The client only submits, and follows completions with ``distributed.as_completed``: the same
progress bar or log lines, the same summary, the same store layout as the in-process backend —
the store's bytes are those of a local run with the same ``chunk_size``.

Faults
------
* A worker that dies (killed, out of memory, node lost): the scheduler reruns its tasks on other
  workers (up to ``distributed.scheduler.allowed-failures`` deaths per task, Dask's default 3).
  A task that raises is retried ``retries`` times (default :data:`DEFAULT_RETRIES`).
* A rerun never duplicates or corrupts a chunk: a chunk's marker is written after all its data;
  a task whose chunk already has its marker (an earlier attempt finished writing just before its
  worker died) returns at once; and writing a chunk again writes the same bytes into the same
  files (each chunk owns whole Zarr chunks, no two chunks share a file).
* The client dies: the scheduler drops its tasks. Running the same sweep again resumes like a
  local one: only chunks without markers are computed.

Install with ``pip install 'cablespan[distributed]'``; without it, asking for a scheduler is one
clear error (:class:`~cablespan.errors.CablespanError`).
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import time
import uuid
from pathlib import Path

from .errors import CablespanError
from .store import ResultsStore, is_url
from .sweep import (
    SweepInterrupted,
    SweepOutcome,
    SweepSpec,
    _fill,
    _graceful_signals,
    _open_target,
    _outcome,
    _Progress,
    _threads,
    chunk_region,
    compute_chunk,
)

__all__ = ["DEFAULT_CHUNK_SIZE", "DEFAULT_RETRIES", "connect", "import_distributed", "run"]

#: Poses per chunk on a cluster by default: 2¹⁸ = 262144. From ``scripts/bench_dask.py --kernel
#: compiled`` (2-core machine shared with other jobs, LocalCluster of 1-thread worker processes,
#: kntu_planar): the fixed cost of a chunk task (scheduling, unpickling robot and spec, opening
#: the Zarr group, three array writes, the marker) is ≈ 45–60 ms per chunk, against ≈ 12 ms for a
#: chunk in process; the compiled kernel computes ≈ 2.6·10⁵ poses/s per worker thread. So a 2¹⁷
#: chunk (the in-process default) spends ≈ 10 % in that fixed cost, 2¹⁸ ≈ 5 %, and 2¹⁸ gave the
#: best 2-worker throughput of the table (4.6·10⁵ poses/s, 1.6× one worker; 2¹² chunks: 1.0·10⁵).
#: Larger chunks would cut the fixed cost further but balance worse over many workers and lose
#: more to a killed worker; a spatial 2¹⁸ chunk holds ≈ 100 MB of structure matrices. A store's
#: chunk size is part of its identity: resume a sweep with the chunk size it was started with
#: (``--chunk-size``), on a cluster or locally.
DEFAULT_CHUNK_SIZE = 1 << 18

#: Retries of a chunk task that raised (a worker's death is handled by Dask separately).
DEFAULT_RETRIES = 3

#: Robot and spec pickled larger than this (e.g. a long pose list) are sent to the workers once
#: (``Client.scatter``, to every worker) instead of inside every task.
_SCATTER_BYTES = 1 << 20

MISSING = (
    "--scheduler needs Dask distributed, which is not installed: "
    "pip install 'cablespan[distributed]'"
)


def import_distributed():
    """The ``distributed`` package, or a one-line :class:`CablespanError` saying how to get it."""
    try:
        import distributed
    except ImportError:
        raise CablespanError(MISSING) from None
    return distributed


@contextlib.contextmanager
def connect(scheduler, timeout: float = 20.0):
    """A ``distributed.Client`` for ``scheduler``: an address (closed afterwards) or a client."""
    distributed = import_distributed()
    if isinstance(scheduler, distributed.Client):
        yield scheduler
        return
    if not isinstance(scheduler, str) or not scheduler:
        raise CablespanError(
            f"--scheduler: expected an address like tcp://HOST:8786 or a distributed.Client, "
            f"got {scheduler!r}"
        )
    try:
        client = distributed.Client(scheduler, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__
        raise CablespanError(f"--scheduler {scheduler}: cannot connect ({reason})") from None
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close()


# --------------------------------------------------------------------------------------------------
# on the workers


def _chunk_task(payload, target, n_chunks: int, index: int, workers: int | None):
    """One chunk on a worker: compute it and write it into the store (or return its arrays).

    Returns ``(index, arrays or None)``; arrays only without a store.
    """
    robot, spec = payload
    store = None
    if target is not None:
        store = ResultsStore(target, n_chunks)
        if store.is_done(index):  # an earlier attempt wrote it all, then its worker died
            return index, None
    with _threads(1 if workers is None else workers):
        arrays = compute_chunk(robot, spec, index)
    if store is None:
        return index, arrays
    store.write_chunk(index, chunk_region(spec, index), arrays)
    return index, None


def _reaches(target: str) -> str | None:
    """On a worker: None if the store's root is visible here, else why not."""
    try:
        if is_url(target):
            from .store import _url_fs

            fs, root = _url_fs(target)
            ok = fs.isfile(f"{root}/zarr.json")
        else:
            ok = (Path(target) / "zarr.json").is_file()
    except Exception as exc:  # any failure is reported, with the worker's address, by the client
        return f"{exc.__class__.__name__}: {exc}"
    return None if ok else "not found"


# --------------------------------------------------------------------------------------------------
# on the client


def _target(store) -> str | None:
    if store is None:
        return None
    return store.path if store.url else str(Path(store.path).absolute())


def _check_workers(client, target: str | None) -> None:
    """Every connected worker runs cablespan and sees the store (else one clear error)."""
    if target is None:
        return
    try:
        answers = client.run(_reaches, target)
    except Exception as exc:
        raise CablespanError(
            f"--scheduler: the workers cannot run cablespan ({exc.__class__.__name__}: {exc}); "
            "install the same cablespan on every worker"
        ) from None
    bad = {w: why for w, why in answers.items() if why is not None}
    if bad:
        w, why = next(iter(sorted(bad.items())))
        raise CablespanError(
            f"{target}: not reachable from {len(bad)} of {len(answers)} workers (e.g. {w}: {why}); "
            "--out must be on a filesystem every worker shares, or an fsspec URL"
        )


def run(
    robot,
    spec: SweepSpec,
    scheduler,
    *,
    out: str | Path | None = None,
    force: bool = False,
    workers: int | None = None,
    progress: str | bool | None = None,
    retries: int | None = None,
) -> SweepOutcome:
    """Run a sweep's chunks as tasks on a Dask cluster; the same outcome as :func:`sweep.run`.

    Parameters
    ----------
    robot : CableRobot
    spec : SweepSpec
    scheduler : str or distributed.Client
        The scheduler's address (``tcp://host:8786``), or a connected client (left open).
    out : path or fsspec URL, optional
        The store, reachable by every worker. Without it the results come back to the client.
    force, progress
        As for :func:`cablespan.sweep.run`.
    workers : int, optional
        Threads of the compiled kernel in each task (default 1: Dask's worker threads and
        processes are the parallelism on a cluster).
    retries : int, optional
        Retries of a chunk task that raised (default :data:`DEFAULT_RETRIES`).

    Raises
    ------
    CablespanError
        ``distributed`` is not installed, the scheduler cannot be reached, or a worker cannot
        reach the store.
    SweepInterrupted
        On SIGINT/SIGTERM (the tasks are cancelled; chunks already written stay, marked done).
    """
    distributed = import_distributed()
    retries = DEFAULT_RETRIES if retries is None else int(retries)
    if retries < 0:
        raise CablespanError(f"--retries: expected N ≥ 0, got {retries}")
    t0 = time.monotonic()
    with connect(scheduler) as client:
        store, done, fresh, result = _open_target(robot, spec, out, force)
        todo = [i for i in range(spec.n_chunks) if i not in done]
        target = _target(store)
        futures = []
        computed = 0
        bar = None
        try:
            _check_workers(client, target)
            payload = (robot, spec)
            if len(pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)) > _SCATTER_BYTES:
                payload = client.scatter(payload, broadcast=True, hash=False)
            name = f"cablespan-chunk-{uuid.uuid4().hex[:8]}"
            initial = sum(spec.chunk_poses(i) for i in done)
            bar = _Progress(progress, spec.size, initial, spec.n_chunks)
            with _graceful_signals() as stop:
                futures = [
                    client.submit(
                        _chunk_task,
                        payload,
                        target,
                        spec.n_chunks,
                        i,
                        workers,
                        key=(name, i),
                        retries=retries,
                        pure=False,
                    )
                    for i in todo
                ]
                for future in distributed.as_completed(futures, loop=client.loop):
                    if stop.signum is not None:
                        raise SweepInterrupted(stop.signum)
                    i, arrays = future.result()
                    future.release()
                    if arrays is not None:
                        _fill(result, spec, i, arrays)
                    computed += 1
                    fresh = False
                    bar.update(spec.chunk_poses(i), len(done) + computed)
        except KeyboardInterrupt as exc:
            _stop(client, futures, bar)
            if store is not None and fresh:
                store.remove()
            signum = exc.signum if isinstance(exc, SweepInterrupted) else signal.SIGINT
            raise SweepInterrupted(signum, len(done) + computed, spec.n_chunks, out) from None
        except BaseException:
            _stop(client, futures, bar)
            if store is not None and fresh:
                store.remove()
            raise
        bar.close()
        if store is not None:
            # the markers are the truth: a chunk is done iff its marker exists
            missing = spec.n_chunks - len(store.done())
            if missing:  # pragma: no cover - every task returned only after its marker
                raise CablespanError(f"{target}: {missing} chunks have no marker after the run")
    return _outcome(spec, store, result, done, todo, computed, t0)


def _stop(client, futures, bar) -> None:
    if bar is not None:
        bar.close()
    if futures:
        with contextlib.suppress(Exception):
            client.cancel(futures)


def worker_pids(client) -> dict[str, int]:
    """Process id of each worker (for tests and diagnostics)."""
    return client.run(os.getpid)
