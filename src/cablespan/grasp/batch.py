"""The compiled force-closure test over many grasps at once, in parallel over the grasps (numba
``prange``): :func:`force_closure_batch`, each grasp as
:func:`cablespan.grasp.kernel.force_closure_compiled`.

(Compiled with :data:`cablespan.grasp.support.JIT`, whose ``sources`` key numba's cache on
every grasp kernel file: :mod:`~cablespan.grasp.support` says why.)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..deprecation import renamed_attribute
from ..jit import njit, prange
from .kernel import ITERATION_CAP, grasp_closure, prepare_targets
from .support import JIT, pack_contacts

__all__ = ["CompiledClosureBatch", "force_closure_batch"]


@njit(**JIT, parallel=True)
def _closure_batch(
    kinds, GT, mus, mss, counts, T, prm, cap, early_exit, use_query, closed, conv, D, It, S, Info
):
    for g in prange(kinds.shape[0]):
        m = counts[g]
        c, cv = grasp_closure(
            kinds[g, :m], GT[g, :m], mus[g, :m], mss[g, :m], T, prm, cap, early_exit, use_query,
            D[g], It[g], S[g], Info[g],
        )  # fmt: skip
        closed[g] = c
        conv[g] = cv


@dataclass(frozen=True)
class CompiledClosureBatch:
    """Outcome of :func:`force_closure_batch`: one row per grasp."""

    closed: np.ndarray
    distances: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    #: ρ, the inradius of the targets' simplex (``margin``: its deprecated alias)
    decision_margin: float = 0.0
    #: per grasp, "simplex" or "one-query" (as :attr:`CompiledClosure.decided_by`)
    decided_by: tuple[str, ...] = ()
    #: (B, 4): per grasp, :attr:`CompiledClosure.query`
    query: np.ndarray | None = None

    margin = renamed_attribute("decision_margin")


def force_closure_batch(
    grasps: Sequence[Any], targets: Any = None, distances: bool = True, one_query: bool = True
) -> CompiledClosureBatch:
    """:func:`force_closure_compiled` over many grasps, in parallel (numba ``prange``).

    Parameters
    ----------
    grasps : sequence of (sequence of Contact | Grasp)
        Grasps may have different numbers of contacts (padded internally).
    targets, distances, one_query
        As for :func:`force_closure_compiled`.

    Returns
    -------
    CompiledClosureBatch
        ``closed`` (B,), ``distances`` (B, k), ``iterations`` (B, k), ``converged`` (B,).
    """
    packed = [pack_contacts(g) for g in grasps]
    B = len(packed)
    mmax = max((p[0].shape[0] for p in packed), default=1)
    kinds = np.zeros((B, mmax), dtype=np.int64)
    GT = np.zeros((B, mmax, 4, 6))
    mus = np.zeros((B, mmax))
    mss = np.zeros((B, mmax))
    counts = np.zeros(B, dtype=np.int64)
    for g, (kd, gt, mu, ms) in enumerate(packed):
        m = kd.shape[0]
        counts[g] = m
        kinds[g, :m], GT[g, :m], mus[g, :m], mss[g, :m] = kd, gt, mu, ms
    T, rho, prm = prepare_targets(targets)
    k = T.shape[0]
    closed = np.zeros(B, dtype=np.bool_)
    conv = np.zeros(B, dtype=np.bool_)
    D = np.empty((B, k))
    iters = np.empty((B, k), dtype=np.int64)
    S = np.empty((B, k), dtype=np.int64)
    info = np.empty((B, 4))
    if B:
        _closure_batch(
            kinds, GT, mus, mss, counts, T, prm, ITERATION_CAP, not distances, one_query,
            closed, conv, D, iters, S, info,
        )  # fmt: skip
    return CompiledClosureBatch(
        closed=closed,
        distances=D,
        iterations=iters,
        converged=conv,
        decision_margin=rho,
        decided_by=tuple("one-query" if s0 < 0 else "simplex" for s0 in S[:, 0]),
        query=info,
    )
