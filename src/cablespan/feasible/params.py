"""The feasibility kernel's parameter array, and the files its compiled code spans.

The compiled functions of the wrench-feasibility kernel (:mod:`cablespan.feasible.kernel`) live
in one file per idea: :mod:`.facets` (the capacity margin by the zonotope's facets),
:mod:`.certificate` (tensions that prove feasibility), :mod:`.chunks` (one pose's decision and
the per-chunk loops), :mod:`.distances` (the distance to AWS), and they compile in the cable
geometry of :mod:`cablespan.cone.columns`. numba's on-disk cache checks only a function's own
file, so each of them is decorated with ``njit(..., sources=SOURCES)``
(:func:`cablespan.jit.njit`): an edit of any file of :data:`SOURCES` compiles the kernel anew.
"""

from __future__ import annotations

import math

import numpy as np

from ..cone import columns
from ..cone import tolerances as tol
from .zonotope import FACET_PIVOT, FLAT_SINE

__all__ = ["SOURCES", "feasible_params"]

#: The files whose compiled code the feasibility kernel's functions compile into each other.
SOURCES = (
    "cone/columns.py",
    "feasible/certificate.py",
    "feasible/chunks.py",
    "feasible/distances.py",
    "feasible/facets.py",
    "feasible/params.py",
)

# Indices into the parameters array: the facets' pivot and flatness, then the geometry at the
# indices of cablespan.cone.columns (shared with the closure kernel's array).
P_PIVOT, P_FLAT, P_ROUNDING, P_UNIT = range(4)
# 1: the required wrenches are mapped to the reference point per pose (wrenches_about_centroid);
# 0: they are given there already (c̄ = 0, or one orientation for every pose: mapped once before)
P_REMAP = 4
P_MINLEN, P_INVLEVER = 5, 6
# The moment reference point: the attachments' centroid c̄ (platform frame) and |c̄|
P_C0, P_C1, P_C2, P_CNORM = range(7, 11)
_GEOMETRY = (P_ROUNDING, P_UNIT, P_MINLEN, P_INVLEVER, P_C0, P_C1, P_C2, P_CNORM)
assert _GEOMETRY == (columns.P_ROUNDING, columns.P_UNIT, columns.P_MINLEN, columns.P_INVLEVER,
                     columns.P_C0, columns.P_C1, columns.P_C2, columns.P_CNORM)  # fmt: skip


def feasible_params(
    min_length: float = 0.0, moment_length: float = 1.0, centre=(0.0, 0.0, 0.0), remap=False
) -> np.ndarray:
    """The parameters array of the feasibility kernel (and of the tension kernel)."""
    c0, c1, c2 = (float(x) for x in centre)
    return np.array(
        [FACET_PIVOT, FLAT_SINE, tol.ROUNDING, tol.UNIT_ROUNDOFF, 1.0 if remap else 0.0,
         min_length, 1.0 / moment_length, c0, c1, c2, math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)]
    )  # fmt: skip
