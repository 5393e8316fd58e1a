"""One sweep chunk: a pure function ``(robot, spec, index) -> arrays``, and the region it fills.

Positions are generated per chunk, so memory does not grow with the sweep; writing is separate
(:class:`cablespan.results.ResultsStore`), so any executor (:mod:`cablespan.sweeps.executors`) may
run chunks anywhere and write them into the same store. The criterion's entry point
(:attr:`cablespan.criteria.Criterion.evaluate`) is called with the chunk's poses, flattened.
"""

from __future__ import annotations

import numpy as np

from .spec import SweepSpec

__all__ = ["chunk_region", "compute_chunk"]


def _orientation_argument(spec: SweepSpec, s: slice, repeat: int):
    if spec.motion == "planar":
        return np.tile(spec.orientations.thetas[s], repeat)
    if spec.motion == "spatial":
        return np.tile(spec.orientations.matrices[s], (repeat, 1, 1))
    return None


def compute_chunk(robot, spec: SweepSpec, index: int) -> dict[str, np.ndarray]:
    """The results of chunk ``index``: a pure function of its arguments.

    Returns
    -------
    dict of ndarray
        One array per variable of the criterion (:meth:`~cablespan.criteria.Criterion.variables`),
        of its dtype, in the chunk's block shape over ``spec.dims`` (plus the criterion's
        trailing dim, e.g. n + 1 targets of wrench closure's ``distance``). Wrench closure:
        ``closure`` (bool), ``valid`` (bool), ``iterations`` (int32), and ``distance`` (float64)
        when ``spec.distances``.
    """
    crit = spec.criterion_spec
    slices = spec.chunk_slices(index)
    block = tuple(s.stop - s.start for s in slices)
    P = spec.positions.block(slices[:-1])
    k_o = block[-1]
    positions = np.repeat(P, k_o, axis=0)
    orientations = _orientation_argument(spec, slices[-1], len(P))
    res = crit.evaluate(robot, positions, orientations, metric=spec.distances)
    out = {}
    for var in crit.variables(spec.distances):
        shape = block if var.extra_dim is None else (*block, crit.extra_size(spec.n))
        out[var.name] = np.asarray(res[var.name]).astype(var.dtype).reshape(shape)
    return out


def chunk_region(spec: SweepSpec, index: int) -> dict[str, tuple[slice, ...]]:
    """Per data variable, the slices that chunk ``index`` covers."""
    slices = spec.chunk_slices(index)
    return {
        var.name: slices if var.extra_dim is None else (*slices, slice(None))
        for var in spec.criterion_spec.variables(spec.distances)
    }
