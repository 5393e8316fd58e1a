"""What a running sweep shows and how it stops: progress, signals, the kernel's threads.

Shared by every executor (:mod:`cablespan.sweeps.executors`): a tqdm bar on a TTY or plain log
lines (:class:`Progress`); SIGINT/SIGTERM finish the current chunk, then stop
(:func:`graceful_signals`, :class:`SweepInterrupted`); and the compiled kernel's thread count
(:func:`kernel_threads`).
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import sys
import threading
import time

__all__ = ["Progress", "SweepInterrupted", "fmt_time", "graceful_signals", "kernel_threads"]


class Progress:
    """A tqdm bar on a TTY, plain log lines (at most one per ``interval`` s) otherwise."""

    def __init__(self, mode: str | None, total: int, initial: int, n_chunks: int, stream=None):
        self.stream = stream or sys.stderr
        if mode in (None, False, "none"):
            mode = "none"
        elif mode in (True, "auto"):
            mode = "bar" if getattr(self.stream, "isatty", lambda: False)() else "log"
        self.mode = mode
        self.total, self.done, self.n_chunks = total, initial, n_chunks
        self.start, self.last_log, self.interval = time.monotonic(), 0.0, 2.0
        self.computed = 0
        self.bar = None
        if mode == "bar":
            from tqdm import tqdm

            try:
                size = os.get_terminal_size(self.stream.fileno())
                width, height = size.columns, size.lines
            except (AttributeError, OSError, ValueError):
                width = height = 0
            self.bar = tqdm(
                total=total,
                initial=initial,
                unit="pose",
                unit_scale=True,
                file=self.stream,
                dynamic_ncols=width > 0,
                ncols=None if width > 0 else 100,  # a terminal reporting a 0 × 0 size:
                nrows=None if height > 0 else 24,  # tqdm would hide the bar
                smoothing=0.1,
                desc="sweep",
            )
        elif mode == "log" and initial:
            self._line(f"resuming: {initial} of {total} poses already in the store")

    def _line(self, text: str) -> None:
        print(f"sweep: {text}", file=self.stream, flush=True)

    def update(self, poses: int, chunks_done: int) -> None:
        self.done += poses
        self.computed += poses
        if self.bar is not None:
            self.bar.update(poses)
        elif self.mode == "log":
            now = time.monotonic()
            if now - self.last_log >= self.interval or self.done >= self.total:
                self.last_log = now
                el = now - self.start
                rate = self.computed / el if el > 0 else float("nan")
                eta = (self.total - self.done) / rate if rate > 0 else float("nan")
                self._line(
                    f"{self.done}/{self.total} poses ({100.0 * self.done / self.total:.1f} %), "
                    f"chunk {chunks_done}/{self.n_chunks}, {rate:.0f} poses/s, "
                    f"ETA {fmt_time(eta)}"
                )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def fmt_time(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = round(seconds)
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by SIGINT or SIGTERM; the chunks already written are kept."""

    def __init__(self, signum: int, done: int = 0, total: int = 0, path=None):
        super().__init__(signum)
        self.signum, self.done, self.total, self.path = signum, done, total, path


class _StopRequest:
    signum: int | None = None


@contextlib.contextmanager
def graceful_signals():
    """SIGINT/SIGTERM while a sweep runs: finish and write the current chunk, then stop.

    The first signal only records itself (the loop checks between chunks, so the chunk being
    computed is not lost, and no exception is raised asynchronously inside Zarr or a finaliser);
    a second one interrupts at once. Only in the main thread, where handlers can be installed.
    """
    stop = _StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def handler(signum, frame):
        if stop.signum is not None:
            raise SweepInterrupted(signum)
        stop.signum = signum

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        for sig, h in previous.items():
            signal.signal(sig, h)


@contextlib.contextmanager
def kernel_threads(workers: int | None):
    """Limit the compiled kernel's threads (numba) to ``workers`` for the duration."""
    if workers is None:
        yield
        return
    try:
        import numba
    except ImportError:  # pragma: no cover
        yield
        return
    previous = numba.get_num_threads()
    numba.set_num_threads(max(1, min(int(workers), numba.config.NUMBA_NUM_THREADS)))
    try:
        yield
    finally:
        numba.set_num_threads(previous)
