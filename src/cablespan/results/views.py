"""Backend-neutral views of a results dataset: labels, reductions, positions, reference pose.

What the outputs (:mod:`cablespan.outputs`: rerun recordings, matplotlib figures) draw, computed
from a sweep's Dataset (in memory or ``xarray.open_zarr``) with numpy and xarray only. Every view
reads the dataset's criterion (:func:`cablespan.criteria.criterion_of`): its verdict and validity
variables, its metric, its reductions over orientations, its label names and colours. The labels
of a pose are :data:`LABEL_CLOSED` (the criterion holds), :data:`LABEL_OPEN` (it does not) and
:data:`LABEL_INVALID` (the pose cannot be evaluated).

The grid spacing is the grid's own (:attr:`cablespan.poses.PositionGrid.spacing`, rebuilt from
the dataset by :func:`cablespan.results.summary.grid_of`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from ..criteria import LABEL_HOLDS, LABEL_INVALID, LABEL_NOT, WRENCH_CLOSURE, criterion_of
from .summary import grid_of, verdict

__all__ = [
    "LABEL_CLOSED",
    "LABEL_COLORS",
    "LABEL_INVALID",
    "LABEL_NAMES",
    "LABEL_OPEN",
    "SweepView",
    "distance_colors",
    "distance_to_closure",
    "flat",
    "grid_spacing",
    "is_planar",
    "label_colors",
    "label_names",
    "label_palette",
    "labels",
    "outline_order",
    "platform_points",
    "position_dims",
    "ramp_colors",
    "reduce_orientations",
    "reduction_kind",
    "reference_pose",
    "rotation_of",
    "sweep_positions",
    "sweep_title",
    "sweep_view",
]

#: Label codes of a pose (the same for every criterion: :data:`cablespan.criteria.LABEL_HOLDS`...).
LABEL_INVALID, LABEL_OPEN, LABEL_CLOSED = LABEL_INVALID, LABEL_NOT, LABEL_HOLDS
#: Wrench closure's label names and RGBA colours (invalid: red, open: light grey, closed: green);
#: another criterion's are :func:`label_names` and :func:`label_palette` of its dataset.
LABEL_NAMES = WRENCH_CLOSURE.label_names
LABEL_COLORS = WRENCH_CLOSURE.label_colors

#: viridis anchors (0, 0.25, 0.5, 0.75, 1), for the distance ramp without importing matplotlib.
_VIRIDIS = np.array(
    [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], dtype=float
)


def is_planar(motion: str) -> bool:
    return str(motion).startswith("planar")


def position_dims(da: Any) -> list[str]:
    return [d for d in da.dims if d not in ("orientation", "target")]


def label_names(ds: Any) -> tuple[str, ...]:
    """Names of the label codes of the dataset's criterion (wrench closure: :data:`LABEL_NAMES`)."""
    return criterion_of(ds).label_names


def label_palette(ds: Any) -> np.ndarray:
    """RGBA ``uint8`` colour per label code of the dataset's criterion, shape (3, 4)."""
    return criterion_of(ds).label_colors


def _verdict_and_valid(ds: Any) -> tuple[Any, Any]:
    crit = criterion_of(ds)
    closure = ds[crit.verdict.name].astype(bool)
    valid = ds[crit.valid.name].astype(bool) if crit.valid.name in ds else closure | True
    return closure, valid


def labels(ds: Any) -> Any:
    """Label code per pose: :data:`LABEL_CLOSED`, :data:`LABEL_OPEN` or :data:`LABEL_INVALID`.

    Returns a ``uint8`` DataArray with the dims of the criterion's verdict (``ds.closure``).
    """
    closure, valid = _verdict_and_valid(ds)
    out = closure.astype(np.uint8) * LABEL_CLOSED
    out = out.where(closure, LABEL_OPEN).where(valid | closure, LABEL_INVALID)
    return out.astype(np.uint8)


def distance_to_closure(ds: Any) -> Any | None:
    """The distance of a pose to closure: the largest of its target distances (0 when closed).

    A pose is wrench-closure when every regular-simplex target is in the cone, so the largest
    target distance is the natural scalar. For a criterion whose metric is a signed margin
    (wrench feasibility: ≥ 0 where it holds), it is how far the margin falls short, ``max(0, −s)``
    (0 where the criterion holds; an invalid pose or a flat wrench set, ``s = −inf``, gets 0 like
    a NaN, its label says what it is). ``None`` when the sweep holds no metric.
    """
    crit = criterion_of(ds)
    metric = crit.metric
    if metric is None or metric.name not in ds:
        return None
    d = ds[metric.name]
    if metric.extra_dim is not None and metric.extra_dim in d.dims:
        d = d.max(metric.extra_dim)
    if crit.metric_kind == "margin":
        short = (-d).clip(min=0.0)
        return short.where(np.isfinite(short), 0.0)
    return d.fillna(0.0)


def reduction_kind(ds: Any) -> str | None:
    """``"total"`` or ``"maximal"`` for a sweep over several orientations, else ``None``.

    The sweep's ``kind`` attribute decides; an orientation set of any other kind is reduced as
    ``total``.
    """
    if "orientation" not in verdict(ds).dims or ds.sizes["orientation"] <= 1:
        return None
    kind = str(ds.attrs.get("kind", "total"))
    return kind if kind in ("total", "maximal") else "total"


def reduce_orientations(ds: Any, kind: str) -> tuple[Any, Any | None]:
    """Labels and distances of the reduction over orientations.

    ``total`` = closed at every orientation (``closure.all("orientation")``), its distance the
    largest over the orientations; ``maximal`` = closed at some orientation
    (``closure.any("orientation")``), its distance the smallest. A position is invalid when it is
    invalid at every orientation.
    """
    if kind not in ("total", "maximal"):
        raise ValueError(f"kind: expected 'total' or 'maximal', got {kind!r}")
    crit = criterion_of(ds)
    closure, valid = _verdict_and_valid(ds)
    red = crit.reduce(closure, kind)
    any_valid = valid.any("orientation")
    lab = (red.astype(np.uint8) * LABEL_CLOSED).where(red, LABEL_OPEN)
    lab = lab.where(any_valid | red, LABEL_INVALID).astype(np.uint8)
    d = distance_to_closure(ds)
    if d is not None:
        d = crit.reduce_metric(d, kind)
    return lab, d


def sweep_positions(ds: Any) -> np.ndarray:
    """Positions of a sweep, shape (N, 2) planar or (N, 3) spatial, in the order of ``_flat``.

    Grid sweeps give the ``ij``-ordered grid of their ``x, y[, z]`` coords; pose-list sweeps the
    ``x, y[, z]`` coords along ``pose``.
    """
    dims = position_dims(verdict(ds))
    planar = is_planar(ds.attrs.get("motion", "planar" if "z" not in dims else "spatial"))
    if dims == ["pose"]:
        names = ["x", "y"] if planar else ["x", "y", "z"]
        cols = [np.asarray(ds[c].values, dtype=float) for c in names]
        return np.column_stack(cols)
    grids = np.meshgrid(*[np.asarray(ds[d].values, dtype=float) for d in dims], indexing="ij")
    return np.column_stack([g.reshape(-1) for g in grids])


def flat(da: Any, dims: list[str]) -> np.ndarray:
    """(N,) or (N, O) values in the position order of :func:`sweep_positions`."""
    extra = [d for d in ("orientation",) if d in da.dims]
    values = np.asarray(da.transpose(*dims, *extra).values)
    n = int(np.prod([da.sizes[d] for d in dims])) if dims else 1
    return values.reshape(n, -1) if extra else values.reshape(n)


def grid_spacing(ds: Any, positions: np.ndarray) -> float:
    """Smallest grid step (:attr:`PositionGrid.spacing`), or a mean spacing for pose lists."""
    grid = grid_of(ds)
    steps = [] if grid is None else [h for h in grid.spacing if h is not None]
    if steps:
        return min(steps)
    if len(positions) < 2:
        return 0.05
    span = np.ptp(positions, axis=0)
    span = span[span > 0]
    if span.size == 0:
        return 0.05
    return float(np.prod(span) / len(positions)) ** (1.0 / span.size)


@dataclass(frozen=True)
class SweepView:
    """A sweep flattened for drawing: N positions × O orientations.

    Attributes
    ----------
    positions : ndarray, shape (N, 2) or (N, 3)
    labels : ndarray of uint8, shape (N, O)
    distance : ndarray, shape (N, O), or None
    iterations : ndarray, shape (N, O), or None
    reduction : str or None
        ``"total"`` / ``"maximal"`` for an orientation set.
    reduced_labels : ndarray of uint8, shape (N,), or None
    reduced_distance : ndarray, shape (N,), or None
    spacing : float
        Grid step (m), for point radii.
    planar : bool
    """

    positions: np.ndarray
    labels: np.ndarray
    distance: np.ndarray | None
    iterations: np.ndarray | None
    reduction: str | None
    reduced_labels: np.ndarray | None
    reduced_distance: np.ndarray | None
    spacing: float
    planar: bool

    @property
    def n_orientations(self) -> int:
        return self.labels.shape[1]


def sweep_view(ds: Any) -> SweepView:
    """Flatten a sweep Dataset (in memory or ``xarray.open_zarr``) into a :class:`SweepView`."""
    dims = position_dims(verdict(ds))
    motion = ds.attrs.get("motion", "spatial" if "z" in dims else "planar")
    if "orientation" not in verdict(ds).dims:
        ds = ds.expand_dims("orientation")
    positions = sweep_positions(ds)
    lab = flat(labels(ds), dims)
    d = distance_to_closure(ds)
    dist = None if d is None else flat(d, dims).astype(float)
    its = flat(ds["iterations"], dims) if "iterations" in ds else None
    kind = reduction_kind(ds)
    red_lab = red_dist = None
    if kind is not None:
        rl, rd = reduce_orientations(ds, kind)
        red_lab = flat(rl, dims)
        red_dist = None if rd is None else flat(rd, dims).astype(float)
    return SweepView(
        positions=positions,
        labels=lab,
        distance=dist,
        iterations=its,
        reduction=kind,
        reduced_labels=red_lab,
        reduced_distance=red_dist,
        spacing=grid_spacing(ds, positions),
        planar=is_planar(motion),
    )


def label_colors(codes: np.ndarray, palette: np.ndarray | None = None) -> np.ndarray:
    """RGBA ``uint8`` colours, shape (..., 4), of label codes (``palette``: default
    :data:`LABEL_COLORS`, or :func:`label_palette` of a dataset)."""
    palette = LABEL_COLORS if palette is None else palette
    return palette[np.asarray(codes, dtype=np.intp)]


def ramp_colors(values: np.ndarray, lo: float, hi: float, ramp: np.ndarray) -> np.ndarray:
    """RGBA ``uint8`` colours, shape (..., 4), of ``values`` on ``ramp`` (RGB anchors, evenly
    spaced) over ``[lo, hi]``.

    Values outside the scale take its end colours; NaN takes the low end.
    """
    width = hi - lo if hi > lo else 1.0
    t = np.clip((np.asarray(values, dtype=float) - lo) / width, 0.0, 1.0)
    t = np.nan_to_num(t) * (len(ramp) - 1)
    i = np.minimum(t.astype(np.intp), len(ramp) - 2)
    f = (t - i)[..., None]
    rgb = ramp[i] * (1 - f) + ramp[i + 1] * f
    out = np.empty((*rgb.shape[:-1], 4), dtype=np.uint8)
    out[..., :3] = np.rint(rgb).astype(np.uint8)
    out[..., 3] = 255
    return out


def distance_colors(d: np.ndarray, vmax: float) -> np.ndarray:
    """RGBA ``uint8`` colours of distances on a viridis ramp over ``[0, vmax]``."""
    return ramp_colors(d, 0.0, vmax, _VIRIDIS)


# ---------------------------------------------------------------------------------------------
# Platform geometry


def rotation_of(ds: Any, index: int) -> np.ndarray:
    """``world_R_platform`` (3, 3) of orientation ``index`` of a sweep (identity when none)."""
    if "quaternion" in ds:
        q = np.asarray(ds["quaternion"].isel(orientation=index).values, dtype=float)
        return np.array(pin.Quaternion(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix())
    if all(c in ds.coords for c in ("roll", "pitch", "yaw")):
        r, p, y = (float(ds[c].isel(orientation=index)) for c in ("roll", "pitch", "yaw"))
        return np.array(pin.rpy.rpyToMatrix(r, p, y))
    if "theta" in ds.coords:
        return np.array(pin.rpy.rpyToMatrix(0.0, 0.0, float(ds["theta"].isel(orientation=index))))
    return np.eye(3)


def platform_points(robot: Any, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Attachment points in W, ``p + R b_i``, shape (m, 3)."""
    p = np.zeros(3)
    pos = np.asarray(position, dtype=float).reshape(-1)
    p[: pos.size] = pos
    b = np.asarray(robot.attachments, dtype=float).reshape(-1, 3)
    return p + b @ np.asarray(rotation, dtype=float).T


def _orientation_index_nearest_identity(ds: Any) -> int:
    if "orientation" not in ds.dims or ds.sizes["orientation"] <= 1:
        return 0
    traces = [np.trace(rotation_of(ds, i)) for i in range(ds.sizes["orientation"])]
    return int(np.argmax(traces))


def reference_pose(ds: Any, view: SweepView | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """The pose at which the platform is drawn: ``(position (3,), R (3, 3), orientation index)``.

    The closed position nearest to the centroid of the closed region (of the reduction for an
    orientation set), else the centre of the swept box; the orientation nearest to the identity.
    """
    view = view or sweep_view(ds)
    closed = (
        view.reduced_labels if view.reduced_labels is not None else view.labels[:, 0]
    ) == LABEL_CLOSED
    pts = view.positions
    if closed.any():
        c = pts[closed].mean(axis=0)
        pick = pts[closed][np.argmin(np.linalg.norm(pts[closed] - c, axis=1))]
    else:
        pick = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    p = np.zeros(3)
    p[: pick.size] = pick
    k = _orientation_index_nearest_identity(ds)
    return p, rotation_of(ds, k), k


def outline_order(points2d: np.ndarray) -> np.ndarray:
    """Indices ordering planar points by angle about their centroid (a closed outline)."""
    c = points2d.mean(axis=0)
    return np.argsort(np.arctan2(points2d[:, 1] - c[1], points2d[:, 0] - c[0]))


def sweep_title(robot: Any, ds: Any) -> str:
    """One line: robot name, kind and the sweep parameters (for titles and recording names)."""
    name = getattr(robot, "name", None) or ds.attrs.get("robot_name", "robot")
    kind = ds.attrs.get("kind", "constant")
    dims = position_dims(verdict(ds))
    if dims == ["pose"]:
        grid = f"{ds.sizes['pose']} poses"
    else:
        grid = " × ".join(str(ds.sizes[d]) for d in dims) + " grid"
    n_or = ds.sizes.get("orientation", 1)
    orient = f", {n_or} orientations" if n_or > 1 else ""
    return f"{name}: {kind} workspace, {grid}{orient}"
