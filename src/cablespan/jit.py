"""The kernels' compiler: numba, or plain Python for a process that computes a handful of poses.

Every compiled kernel of cablespan is decorated with this module's :func:`njit` (and the one
kernel that still loops with ``prange``, the grasp batch, takes it from here). By default they
are numba's. A process may instead run the very same functions
as Python, by calling :func:`interpret` before the first kernel module is imported (or with
``CABLESPAN_JIT=0`` in its environment); numba is then not imported at all.

``cablespan check`` does this (:func:`cablespan.cli.entry`): it computes one pose, which takes
milliseconds as Python, while starting numba takes about a second even with a warm cache (its
import 0.25 s, its target context, which imports scipy's BLAS, 0.4 s, then each cached kernel).

The two modes compute the same numbers: the kernels are written for numba's
``error_model="numpy"`` (a division by zero gives inf or NaN, no exception) and the interpreter
is set to match (:func:`interpret` silences numpy's floating-point warnings, which numba never
gives). ``tests/test_interpreted.py`` compares both modes pose by pose: labels, iteration counts,
distances, metrics and clearances.
"""

from __future__ import annotations

import os

__all__ = ["interpret", "interpreted", "njit"]

_state = {"interpret": os.environ.get("CABLESPAN_JIT", "").strip() == "0", "decorated": 0}


def interpreted() -> bool:
    """Whether kernels decorated from now on run as Python."""
    return _state["interpret"]


def interpret() -> bool:
    """Run the kernels as Python in this process, if no kernel has been compiled yet (mixing
    the modes is not possible: compiled code cannot call a Python function). Returns whether the
    kernels run as Python."""
    if _state["decorated"] == 0 or _state["interpret"]:
        _state["interpret"] = True
    if _state["interpret"]:
        import numpy

        numpy.seterr(all="ignore")  # numba's error_model="numpy": inf and NaN, never a warning
    return _state["interpret"]


def njit(*args, **options):
    """``numba.njit`` (same arguments), or in interpreted mode the function itself."""
    if _state["interpret"]:
        if len(args) == 1 and callable(args[0]) and not options:
            return args[0]
        return lambda func: func
    _state["decorated"] += 1
    import numba

    return numba.njit(*args, **options)


def __getattr__(name: str):
    if name == "prange":  # numba recognises its own prange object in compiled code
        if _state["interpret"]:
            return range
        import numba

        return numba.prange
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
