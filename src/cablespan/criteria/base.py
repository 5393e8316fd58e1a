"""The criterion seam: everything the pipeline needs to know about a workspace criterion.

A workspace criterion (a *condition* in CASPR's words: yes or no at a pose, with an optional
metric) is one :class:`Criterion` object. It says

* what it needs from the robot (:attr:`Criterion.needs`: ``"geometry"``, ``"tension_limits"``,
  ``"mass"``);
* its per-pose entry point (:attr:`Criterion.evaluate`: positions and orientations in, one flat
  array per store variable out);
* the variables it writes to the results store (:class:`Variable`: name, dtype, attrs, fill
  value, and whether it is the optional per-pose metric);
* how it reduces over an orientation set (:attr:`Criterion.reductions`, ``total`` and
  ``maximal``);
* its label names and colours (:attr:`Criterion.labels`).

The sweep driver (:mod:`cablespan.sweeps`), the store layout, the summary and the views
(:mod:`cablespan.results`), and the outputs (:mod:`cablespan.outputs`) read this description and
hard-wire no criterion. A criterion is known by name through :func:`register` /
:func:`get`; a results dataset names its criterion in the ``criterion`` attribute, and one
without it (every store written before criteria existed) is :data:`DEFAULT` (wrench closure).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "DEFAULT",
    "LABEL_HOLDS",
    "LABEL_INVALID",
    "LABEL_NOT",
    "NEEDS",
    "Criterion",
    "Label",
    "Variable",
    "criterion_of",
    "get",
    "names",
    "provides",
    "register",
    "register_family",
]

#: What a criterion may need from the robot.
NEEDS = ("geometry", "tension_limits", "mass")

#: Label codes of a pose, the same for every criterion (their names and colours are the
#: criterion's): not evaluable (invalid pose), the condition fails, the condition holds.
LABEL_INVALID, LABEL_NOT, LABEL_HOLDS = 0, 1, 2

#: The criterion of a results dataset that names none.
DEFAULT = "wrench_closure"


@dataclass(frozen=True)
class Variable:
    """One variable a criterion writes per pose.

    Attributes
    ----------
    name : str
    dtype : str
        numpy dtype name (``"bool"``, ``"int32"``, ``"float64"``).
    attrs : mapping
        The variable's attributes in the store (``long_name``, ``units``...).
    extra_dim : str or None
        A trailing dimension (e.g. ``"target"``), with :attr:`Criterion.extra_size` entries.
    """

    name: str
    dtype: str
    attrs: Mapping[str, str] = field(default_factory=dict)
    extra_dim: str | None = None

    @property
    def fill(self) -> Any:
        """The value of a pose not computed yet: NaN for floats, else 0 (False)."""
        return np.nan if np.dtype(self.dtype).kind == "f" else 0


@dataclass(frozen=True)
class Label:
    """A label's name and RGBA colour (``uint8``)."""

    name: str
    color: tuple[int, int, int, int]


@dataclass(frozen=True)
class Criterion:
    """A workspace criterion, as the sweep, the store, the summary and the outputs see it.

    Attributes
    ----------
    name : str
        Registry name, recorded in the results (``criterion`` attribute).
    title : str
        What holds, in words: ``"wrench-closure"``.
    needs : tuple of str
        What the criterion needs from the robot, among :data:`NEEDS`.
    evaluate : callable
        ``evaluate(robot, positions, orientations, metric=False) -> dict`` of flat per-pose
        arrays, one per variable (``metric``: include :attr:`metric`). ``positions`` is (N, d);
        ``orientations`` is None (point masses), θ (N,) planar, or R (N, 3, 3) spatial.
    verdict : Variable
        Boolean, True where the condition holds (the workspace).
    valid : Variable
        Boolean, False where the pose cannot be evaluated.
    extras : tuple of Variable
        Further per-pose variables, always written (wrench closure: ``iterations``).
    metric : Variable or None
        The optional per-pose metric, written when a sweep asks for it (``distances=True``):
        0 where the condition holds, larger further from it.
    extra_size : callable
        ``extra_size(n)``: entries of the metric's trailing dim for wrench dimension n.
    metric_name : str
        The metric in words (axis and legend labels).
    labels : tuple of Label
        Names and colours of :data:`LABEL_INVALID`, :data:`LABEL_NOT`, :data:`LABEL_HOLDS`.
    reductions : mapping
        Reduction over orientations by workspace kind: ``"all"`` (held at every orientation) or
        ``"any"`` (held at one at least).
    """

    name: str
    title: str
    needs: tuple[str, ...]
    evaluate: Callable[..., Mapping[str, Any]]
    verdict: Variable
    valid: Variable
    extras: tuple[Variable, ...] = ()
    metric: Variable | None = None
    extra_size: Callable[[int], int] = lambda n: n + 1
    metric_name: str = "metric"
    labels: tuple[Label, Label, Label] = (
        Label("invalid", (214, 39, 40, 255)),
        Label("no", (205, 205, 205, 255)),
        Label("yes", (44, 160, 44, 255)),
    )
    reductions: Mapping[str, str] = field(
        default_factory=lambda: {"total": "all", "maximal": "any"}
    )

    def __post_init__(self):
        unknown = [w for w in self.needs if w not in NEEDS]
        if unknown:
            raise ValueError(f"needs: expected some of {', '.join(NEEDS)}, got {unknown}")
        if len(self.labels) != 3:
            raise ValueError(f"labels: expected 3 (invalid, not, holds), got {len(self.labels)}")

    def missing(self, robot: Any) -> tuple[str, ...]:
        """What the criterion needs and ``robot`` does not give (see :func:`provides`)."""
        have = provides(robot)
        return tuple(need for need in self.needs if need not in have)

    def variables(self, metric: bool) -> tuple[Variable, ...]:
        """The variables a sweep writes (with the metric when ``metric``)."""
        out = (self.verdict, self.valid, *self.extras)
        return (*out, self.metric) if metric and self.metric is not None else out

    @property
    def label_names(self) -> tuple[str, ...]:
        return tuple(label.name for label in self.labels)

    @property
    def label_colors(self) -> np.ndarray:
        """RGBA ``uint8`` colour per label code, shape (3, 4)."""
        return np.array([label.color for label in self.labels], dtype=np.uint8)

    def reduce(self, verdict: Any, kind: str, dim: str = "orientation") -> Any:
        """The verdict reduced over ``dim`` for workspace kind ``kind`` (an xarray reduction)."""
        how = self.reductions.get(kind)
        if how is None:
            raise ValueError(f"kind: expected one of {', '.join(self.reductions)}, got {kind!r}")
        return verdict.all(dim) if how == "all" else verdict.any(dim)

    def reduce_metric(self, metric: Any, kind: str, dim: str = "orientation") -> Any:
        """The metric reduced like the verdict: the largest (``all``) or smallest (``any``)."""
        return metric.max(dim) if self.reductions.get(kind) == "all" else metric.min(dim)


def provides(robot: Any) -> set[str]:
    """What a robot gives a criterion, among :data:`NEEDS`.

    Always its ``geometry`` (anchors and attachments); ``tension_limits`` when some cable has a
    finite upper limit; ``mass`` when the platform's mass is given.
    """
    out = {"geometry"}
    limits = getattr(robot, "tension_limits", None)
    if limits is not None and np.size(limits) and np.isfinite(np.asarray(limits)[..., -1]).any():
        out.add("tension_limits")
    if getattr(getattr(robot, "platform", None), "mass", None) is not None:
        out.add("mass")
    return out


_REGISTRY: dict[str, Criterion] = {}
#: Parsers of parameterised criterion names (``"tension_factor>=0.1"``): name -> Criterion or None.
_FAMILIES: list[Callable[[str], Criterion | None]] = []


def register(criterion: Criterion) -> Criterion:
    """Make ``criterion`` known by its name (replacing one of the same name)."""
    _REGISTRY[criterion.name] = criterion
    return criterion


def register_family(parse: Callable[[str], Criterion | None]) -> None:
    """Make a family of criteria known by name: :func:`get` asks ``parse(name)`` for a name not
    registered, and registers the criterion it returns (None: not one of the family)."""
    _FAMILIES.append(parse)


def names() -> tuple[str, ...]:
    """Names of the registered criteria."""
    return tuple(_REGISTRY)


def get(criterion: str | Criterion | None = None) -> Criterion:
    """A criterion by name (None: :data:`DEFAULT`); a :class:`Criterion` is returned as is."""
    if isinstance(criterion, Criterion):
        return criterion
    name = DEFAULT if criterion is None else str(criterion)
    try:
        return _REGISTRY[name]
    except KeyError:
        for parse in _FAMILIES:
            found = parse(name)
            if found is not None:
                return register(found)
        raise ValueError(
            f"criterion: expected one of {', '.join(sorted(_REGISTRY))}, got {name!r}"
        ) from None


def criterion_of(ds: Any) -> Criterion:
    """The criterion of a results dataset: its ``criterion`` attribute, else :data:`DEFAULT`."""
    return get(ds.attrs.get("criterion", DEFAULT))
