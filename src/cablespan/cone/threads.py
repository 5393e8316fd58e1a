"""Run a compiled per-chunk function over a batch on a few threads (instead of numba's ``prange``).

The batch kernels are written as one compiled function per range of poses,
``kernel(lo, hi, chunk, *args)``, compiled with ``nogil=True``; :func:`run_chunks` hands out
ranges to plain Python threads, which run them in parallel because the compiled code holds no GIL.

Why not ``prange``: a ``parallel=True`` wrapper is a second compiled unit that re-optimises and
re-generates the machine code of its whole call tree (about 10 of the closure kernel's 40 s of
compile time from an empty cache, ``scripts/compile_time.py``), and its static schedule splits
the chunks evenly between threads however unequal their cost (closed poses cost twice as much as
open ones, and they come in regions). Here the threads take the next range as they finish one.

The results do not depend on the number of threads or the scheduling: a range always starts at
a multiple of ``chunk``, and the kernel restarts its warm state at every multiple of ``chunk``
(the warm starts run along consecutive poses of one chunk), so each pose sees the same history.
"""

from __future__ import annotations

import itertools
import threading

from ..jit import interpreted

__all__ = ["RANGES_PER_THREAD", "run_chunks", "thread_count"]

#: Ranges per thread, at least (while a range holds whole chunks): enough that the last ones even
#: out the threads' loads; each range is one call from Python (a few µs).
RANGES_PER_THREAD = 8
#: The most chunks in one range: beyond this the call overhead is already negligible.
_MAX_CHUNKS_PER_RANGE = 16


def thread_count() -> int:
    """The kernel's threads: numba's setting (``NUMBA_NUM_THREADS``, ``numba.set_num_threads``,
    which :func:`cablespan.sweeps.progress.kernel_threads` sets), read in the calling thread."""
    if interpreted():  # kernels run as Python (cablespan.jit): threads would only share the GIL
        return 1
    import numba

    return max(1, int(numba.get_num_threads()))


def run_chunks(kernel, total: int, chunk: int, args: tuple, threads: int | None = None) -> None:
    """Call ``kernel(lo, hi, chunk, *args)`` over ``[0, total)`` in ranges of whole chunks.

    The calling thread takes ranges too; an exception in any thread stops the others after their
    current range and is raised here.
    """
    if total <= 0:
        return
    chunk = max(1, int(chunk))
    nthreads = thread_count() if threads is None else max(1, int(threads))
    nchunks = -(-total // chunk)
    per = max(1, min(_MAX_CHUNKS_PER_RANGE, nchunks // (RANGES_PER_THREAD * nthreads)))
    step = per * chunk
    nranges = -(-total // step)
    if nthreads == 1 or nranges == 1:
        kernel(0, total, chunk, *args)
        return
    ranges = itertools.count()  # next() on a count is atomic under the GIL
    errors: list[BaseException] = []

    def work() -> None:
        try:
            while not errors:
                i = next(ranges)
                if i >= nranges:
                    return
                lo = i * step
                kernel(lo, min(total, lo + step), chunk, *args)
        except BaseException as exc:  # re-raised in the calling thread
            errors.append(exc)

    count = min(nthreads, nranges) - 1
    helpers = [threading.Thread(target=work, daemon=True) for _ in range(count)]
    started = []
    try:
        for t in helpers:
            t.start()
            started.append(t)
        work()
    except BaseException as exc:  # e.g. Ctrl-C between two ranges: the helpers stop too
        errors.append(exc)
        raise
    finally:
        for t in started:
            t.join()
    if errors:
        raise errors[0]
