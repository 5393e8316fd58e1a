"""The workspace figures of a planar sweep, a pose list and an orientation workspace."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...criteria import WRENCH_CLOSURE, criterion_of
from ...results.views import (
    LABEL_CLOSED,
    label_names,
    reduction_kind,
    reference_pose,
    rotation_of,
    sweep_view,
)
from .boundary import draw_boundary, refined_polygons
from .canvas import axis_or_new, cell_field
from .labels import label_image, legend_handles, metric_name, palette, select
from .robot import fit_limits, plot_robot
from .titles import figure_title, title_number

__all__ = ["plot_orientation_workspace", "plot_poses", "plot_workspace"]


def plot_workspace(
    robot: Any,
    ds: Any,
    *,
    orientation: int | None = None,
    reduction: str | None = None,
    ax: Any = None,
    show_robot: bool = True,
    legend: bool = True,
    title: bool = True,
    refine: bool = True,
    names: bool = True,
) -> Any:
    """The workspace map of a planar grid sweep: cells coloured by label, the boundary, the
    anchors, the platform at the reference pose and its cables.

    The boundary is the refined one (``refine``, :func:`cablespan.results.shape.workspace_shape`)
    where it can be computed, else the contour of the grid's labels. ``names``: label the
    anchors (:func:`plot_robot`).

    Parameters
    ----------
    orientation : int, optional
        Draw this orientation of the set; default the reduction (orientation sets) or the only one.
    reduction : {"total", "maximal"}, optional
        Draw this reduction over the orientations (default: the sweep's kind).
    """
    own = ax is None
    ax = axis_or_new(ax, figsize=(8.5, 6.0))
    codes, what = select(ds, orientation, reduction)
    xv, yv = np.asarray(ds["x"].values), np.asarray(ds["y"].values)
    c = np.asarray(codes.transpose("x", "y").values)
    cell_field(ax, xv, yv, label_image(c, ds), zorder=1)
    polygons = None
    if refine and (orientation is not None or reduction in (None, reduction_kind(ds))):
        polygons = refined_polygons(robot, ds, orientation)
    drawn = draw_boundary(ax, xv, yv, c == LABEL_CLOSED, polygons=polygons)
    anchors2 = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)[:, :2]
    if show_robot:
        p, R, _ = reference_pose(ds)
        if orientation is not None:
            R = rotation_of(ds, int(orientation))
        plot_robot(robot, p, R, ax=ax, names=names)
    fit_limits(ax, xv, yv, anchors2 if show_robot else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if legend:
        _legend(ax, own, robot, ds, c, drawn, show_robot)
    if title:
        ax.set_title(figure_title(robot, ds, what), fontsize=10)
    return ax


def _legend(ax: Any, own: bool, robot: Any, ds: Any, codes: Any, drawn: Any, show_robot: bool):
    """The labels' legend: outside the axes on a figure of its own, inside them otherwise."""
    point_mass = not np.any(np.asarray(robot.attachments))
    handles = legend_handles(codes, drawn, show_robot, point_mass, ds)
    if own:
        ax.figure.legend(handles=handles, loc="outside right upper", fontsize=8, frameon=False)
    else:
        ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)


def plot_poses(robot: Any, ds: Any, *, ax: Any = None) -> Any:
    """A pose-list sweep: the positions as points coloured by label (reduced over orientations)."""
    view = sweep_view(ds)
    codes = view.reduced_labels if view.reduced_labels is not None else view.labels[:, 0]
    pts = view.positions
    own = ax is None
    if view.planar:
        ax = axis_or_new(ax, figsize=(8.5, 6.0))
        ax.scatter(
            pts[:, 0], pts[:, 1], c=palette(ds)[codes], s=12, edgecolors="0.3", linewidths=0.3
        )
        p, R, _ = reference_pose(ds, view)
        plot_robot(robot, p, R, ax=ax)
        ax.set_aspect("equal", adjustable="datalim")  # keep the box: labels stay on the canvas
    else:
        ax = axis_or_new(ax, projection="3d")
        ax.scatter(*pts.T, c=palette(ds)[codes], s=10, depthshade=False)
        p, R, _ = reference_pose(ds, view)
        plot_robot(robot, p, R, ax=ax)
        ax.set_zlabel("z [m]")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    _legend(ax, own, robot, ds, codes, False, True)
    ax.set_title(figure_title(robot, ds), fontsize=10)
    return ax


def plot_orientation_workspace(robot: Any, ds: Any, *, ax: Any = None) -> Any:
    """An orientation-workspace sweep (one position, an orientation set): the label of each
    orientation. Planar: a strip over θ with the distance to closure (when present) on top;
    spatial: the orientations as points in (roll, pitch), coloured by label."""
    view = sweep_view(ds)
    codes = view.labels[0]
    where = ", ".join(title_number(v) for v in view.positions[0])
    if "theta" in ds.coords:
        ax = axis_or_new(ax, figsize=(8.5, 4.0))
        th = np.degrees(np.asarray(ds["theta"].values, dtype=float))
        order = np.argsort(th)
        th, codes_s = th[order], codes[order]
        edges = np.concatenate(
            [
                [th[0] - 0.5 * (th[1] - th[0]) if len(th) > 1 else th[0] - 0.5],
                0.5 * (th[1:] + th[:-1]),
                [th[-1] + 0.5 * (th[-1] - th[-2]) if len(th) > 1 else th[-1] + 0.5],
            ]
        )
        for lo, hi, c in zip(edges[:-1], edges[1:], codes_s, strict=True):
            ax.axvspan(lo, hi, color=palette(ds)[c], lw=0)
        if view.distance is not None:
            metric = metric_name(ds)
            ax.plot(th, view.distance[0][order], color="k", lw=1.5, label=metric)
            ax.set_ylabel(
                "distance to closure (unit wrenches)"
                if criterion_of(ds) is WRENCH_CLOSURE
                else metric
            )
        else:
            ax.set_yticks([])
        ax.set_xlim(edges[0], edges[-1])
        ax.set_xlabel("θ [deg]")
    else:
        ax = axis_or_new(ax, figsize=(7.5, 6.0))
        rp = np.degrees(np.column_stack([ds["roll"].values, ds["pitch"].values]))
        ax.scatter(rp[:, 0], rp[:, 1], c=palette(ds)[codes], s=30, edgecolors="0.3", linewidths=0.4)
        ax.set_xlabel("roll [deg]")
        ax.set_ylabel("pitch [deg]")
        ax.set_aspect("equal", adjustable="datalim")
    handles = legend_handles(codes, False, False, True, ds)
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.85)
    share = float(np.mean(codes == LABEL_CLOSED))
    held = label_names(ds)[LABEL_CLOSED]
    ax.set_title(
        figure_title(robot, ds, f"at p = ({where}) m: {share:.0%} of the orientations {held}")
    )
    ax.title.set_fontsize(10)
    return ax
