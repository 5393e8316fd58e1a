"""Heat maps of the quality metrics a sweep stored (issue 18): ``NAME_tension_factor.png``...

For each metric variable of :data:`cablespan.criteria.METRICS` in the dataset (a sweep run with
``--metrics`` or ``--min-tension-factor``), one figure over the sweep's x–y plane. Other
dimensions (z, orientation) are reduced by the best value (``nanmax``): the figure shows, at each
(x, y), the largest tension factor (or margin) reached over z and the orientations; positions
where no pose is closed are blank (NaN). The colours are the recording's quality ramp
(:data:`cablespan.outputs.palette.QUALITY_RAMP`, over [0, the largest value]). The margin is
in the normalised wrench space (moment rows divided by the store's ``moment_length``), as the
store's attrs say. Registered as the writer ``"metric_maps"`` (a directory).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..errors import OutputError
from .palette import QUALITY_RAMP, stored_metrics
from .registry import atomic_output, register_writer

__all__ = ["plot_metric_map", "write_metric_maps"]

_TITLES = {"tension_factor": "tension factor", "margin": "closure margin (normalised wrenches)"}


def plot_metric_map(ds: Any, name: str, ax=None):
    """Heat map of metric ``name`` over x–y (best over the other dims); returns the axis."""
    da = ds[name]
    if "x" not in da.dims or "y" not in da.dims:
        raise ValueError(f"{name}: expected a variable over x and y, got dims {da.dims}")
    other = [d for d in da.dims if d not in ("x", "y")]
    values = da.values
    if other:
        axes = tuple(da.dims.index(d) for d in other)
        with np.errstate(all="ignore"):
            finite = np.isfinite(values).any(axis=axes)
            values = np.where(finite, np.nanmax(np.where(np.isfinite(values), values, -np.inf),
                                                 axis=axes), np.nan)  # fmt: skip
        keep = [d for d in da.dims if d in ("x", "y")]
    else:
        keep = list(da.dims)
    grid = values if keep == ["x", "y"] else values.T  # (x, y)
    if ax is None:
        fig = Figure(figsize=(7.0, 6.0), dpi=120)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
    x, y = ds["x"].values, ds["y"].values
    from matplotlib.colors import LinearSegmentedColormap

    cmap = LinearSegmentedColormap.from_list(name, QUALITY_RAMP / 255.0)  # the recording's
    top = float(np.nanmax(grid)) if np.isfinite(grid).any() else 1.0
    mesh = ax.pcolormesh(x, y, grid.T, shading="nearest", cmap=cmap, vmin=0.0, vmax=top)
    ax.figure.colorbar(mesh, ax=ax, label=_TITLES.get(name, name))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    reduced = f" (best over {', '.join(other)})" if other else ""
    ax.set_title(f"{ds.attrs.get('robot', '')} {_TITLES.get(name, name)}{reduced}".strip())
    return ax


def write_metric_maps(robot, ds, directory, *, fmt: str = "png", prefix: str | None = None):
    """One heat map per stored metric into ``directory``; the paths written."""
    directory = Path(directory)
    # the quality metrics only: another criterion's variable of the same name (wrench
    # feasibility's capacity margin, drawn by the figures writer) is not one
    names = stored_metrics(ds)
    if not names:
        return []
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{directory}: cannot create the directory ({exc.strerror})") from None
    stem = prefix or getattr(robot, "name", "sweep")
    out = []
    for name in names:
        ax = plot_metric_map(ds, name)
        path = directory / f"{stem}_{name}.{fmt}"
        with atomic_output(path, "figure") as tmp:  # no partial figure on a full disk or Ctrl-C
            ax.figure.savefig(tmp, format=fmt)
        out.append(path)
    return out


register_writer(
    "metric_maps",
    (".png", ".svg", ".pdf"),
    write_metric_maps,
    target="directory",
    description="heat maps of the stored quality metrics (tension factor, closure margin)",
)
