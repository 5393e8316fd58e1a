"""Workspace criteria: one module a criterion, each described by a :class:`Criterion`.

* :mod:`cablespan.criteria.base` — the seam (:class:`Criterion`, :class:`Variable`,
  :class:`Label`) and the registry (:func:`get`, :func:`register`);
* :mod:`cablespan.criteria.workspace` — wrench closure at many poses (:func:`wrench_closure`);
* :mod:`cablespan.criteria.closure` — its description, :data:`WRENCH_CLOSURE`;
* :mod:`cablespan.criteria.tension` — the tension factor, exact and compiled;
* :mod:`cablespan.criteria.metrics` — quality metrics of closed poses (:func:`closure_metrics`)
  and the criteria that store or threshold them (``tension_factor>=0.1``).

A new criterion is a new module here that builds a :class:`Criterion` and registers it.
"""

from .base import (
    DEFAULT,
    LABEL_HOLDS,
    LABEL_INVALID,
    LABEL_NOT,
    NEEDS,
    Criterion,
    Label,
    Variable,
    criterion_of,
    get,
    names,
    provides,
    register,
    register_family,
)
from .closure import WRENCH_CLOSURE
from .metrics import METRICS, ClosureMetrics, closure_metrics, criterion_name
from .tension import tension_factor, tension_factor_batch
from .workspace import METHODS, WrenchClosure, wrench_closure

__all__ = [
    "DEFAULT",
    "LABEL_HOLDS",
    "LABEL_INVALID",
    "LABEL_NOT",
    "METHODS",
    "METRICS",
    "NEEDS",
    "WRENCH_CLOSURE",
    "ClosureMetrics",
    "Criterion",
    "Label",
    "Variable",
    "WrenchClosure",
    "closure_metrics",
    "criterion_name",
    "criterion_of",
    "get",
    "names",
    "provides",
    "register",
    "register_family",
    "tension_factor",
    "tension_factor_batch",
    "wrench_closure",
]
