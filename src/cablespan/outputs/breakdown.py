"""Where a combined workspace differs from its first criterion: a figure (matplotlib).

For a dataset of a combined criterion (:class:`cablespan.criteria.Combined`, e.g.
``--criterion closure,interference``), :func:`breakdown_codes` gives each position one of four
codes (:meth:`~cablespan.criteria.Combined.breakdown`: invalid, the first criterion fails, the
first holds but a later one fails — "closed but colliding" —, all hold), reduced over an
orientation set like the verdict (``total``: the worst orientation, ``maximal``: the best).
:func:`plot_breakdown` draws them in the criterion's four colours: the planar workspace as one
image, a spatial one as up to :data:`PANELS` z slices, spread over the levels where the first
criterion holds somewhere; the legend counts each code. The writer
``breakdown`` (``write("breakdown", robot, ds, "out/run_breakdown.png")``) saves it;
:mod:`cablespan.outputs.breakdown_rerun` logs the same codes to a ``.rrd``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..criteria import criterion_of
from ..errors import OutputError
from ..results.views import flat, position_dims, reduction_kind, sweep_positions
from .registry import register_writer

__all__ = ["PANELS", "breakdown_codes", "plot_breakdown", "write_breakdown_figure"]

#: z slices drawn at most for a spatial sweep.
PANELS = 4


def breakdown_codes(ds: Any) -> tuple[np.ndarray, np.ndarray, Any]:
    """``(positions (N, d), codes (N,) uint8, criterion)`` of a combined criterion's dataset."""
    crit = criterion_of(ds)
    if not hasattr(crit, "breakdown"):
        raise ValueError(f"criterion: expected a combined criterion, got {crit.name!r}")
    codes = crit.breakdown(ds)
    dims = position_dims(codes)
    values = flat(codes, dims)
    if values.ndim == 2:  # over orientations: the worst (total) or the best (maximal)
        kind = reduction_kind(ds) or "total"
        values = values.min(axis=1) if crit.reductions.get(kind) == "all" else values.max(axis=1)
    return sweep_positions(ds), values.astype(np.uint8), crit


def _legend(ax: Any, crit: Any, codes: np.ndarray) -> None:
    handles = [
        Patch(
            color=np.array(label.color) / 255,
            label=f"{label.name}: {int(np.sum(codes == k))}",
        )
        for k, label in enumerate(crit.breakdown_labels)
    ]
    ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.8)


def plot_breakdown(robot: Any, ds: Any) -> Any:
    """The breakdown figure of a combined criterion's dataset; returns the figure."""
    P, codes, crit = breakdown_codes(ds)
    palette = np.array([label.color for label in crit.breakdown_labels], dtype=float) / 255
    name = getattr(robot, "name", None) or ds.attrs.get("robot_name", "robot")
    planar = P.shape[1] == 2
    if planar or "z" not in ds.dims:
        fig = Figure(figsize=(7, 6))
        ax = fig.subplots()
        ax.scatter(P[:, 0], P[:, 1], c=palette[codes], s=4, marker="s", linewidths=0)
        ax.set(xlabel="x (m)", ylabel="y (m)", aspect="equal")
        _legend(ax, crit, codes)
        axes = [ax]
    else:
        zs = np.asarray(ds["z"].values, dtype=float)
        level = np.searchsorted(zs, P[:, 2]).clip(0, len(zs) - 1)
        # the z levels where the first criterion holds somewhere (else every level)
        busy = np.unique(level[codes >= 2]) if np.any(codes >= 2) else np.arange(len(zs))
        spread = np.linspace(0, len(busy) - 1, min(PANELS, len(busy))).round().astype(int)
        pick = busy[np.unique(spread)]
        fig = Figure(figsize=(4.2 * len(pick), 4.4))
        axs = fig.subplots(1, len(pick), squeeze=False)
        axes = list(axs[0])
        for ax, k in zip(axes, pick, strict=True):
            on = np.isclose(P[:, 2], zs[k])
            ax.scatter(P[on, 0], P[on, 1], c=palette[codes[on]], s=4, marker="s", linewidths=0)
            ax.set(xlabel="x (m)", ylabel="y (m)", aspect="equal", title=f"z = {zs[k]:.4g} m")
        _legend(axes[-1], crit, codes)
    fig.suptitle(f"{name}: {crit.title} — where the criteria differ", fontsize=10)
    FigureCanvasAgg(fig)
    fig.tight_layout()
    return fig


def write_breakdown_figure(robot: Any, ds: Any, path: str | Path) -> list[Path]:
    """Save :func:`plot_breakdown` to ``path`` (png, svg or pdf)."""
    path = Path(path)
    fig = plot_breakdown(robot, ds)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write the figure: {exc}") from exc
    return [path]


register_writer(
    "breakdown",
    (),  # by name only: the figures and rerun writers own the extensions
    write_breakdown_figure,
    description="a combined criterion's breakdown: where the criteria differ (figure)",
)
