"""Where a combined workspace differs from its first criterion: a rerun recording (``.rrd``).

The same four codes as :mod:`cablespan.outputs.breakdown` (invalid, the first criterion fails,
the first holds but a later one fails, all hold), each class in its colour of the criterion's
breakdown, one entity per class so that each can be toggled in the viewer:

    workspace/surface/<class>      Mesh3D   3-D grids: the class as a translucent surface of its
                                            grid cells (marching cubes,
                                            :func:`cablespan.outputs.surface.grid_surface`),
                                            every class but "the first criterion fails"
    workspace/outline/<class>      Lines2D  2-D grids: the class's outline (marching squares,
                                            :func:`cablespan.outputs.surface.grid_outline`)
    workspace/breakdown/<class>    Points   every position of the class (2-D: cells of the grid,
                                            no gaps; 3-D: hidden where the class has a surface,
                                            one click on its eye shows them)
    workspace/box                  Lines    the swept box, wire edges (2-D: its outline)
    world/frame/anchors, anchor_labels      the cable anchors, as in the sweep recording
    world/obstacles/<name>         Mesh3D   the robot's obstacles (2-D: outlines)
    breakdown                      TextDocument  the legend: each class's count, colour in
                                            words, share and layers, in a panel

In 3-D the positions where the first criterion fails (the bulk of a sweep, a wall of grey
points) have no surface and their points are hidden too. Static: nothing varies. The writer is
``breakdown_rerun``.

The recording carries its blueprint: a spatial view ``breakdown`` (2-D for a planar robot, y up
as in the sweep recording; 3-D framed on the robot otherwise) beside a text view ``counts`` (the
legend), and no time panel (there is no timeline). The file is written through a temporary file
and renamed into place, as the sweep recording is (:mod:`cablespan.outputs.rerun`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..results.views import LABEL_OPEN, grid_spacing
from .breakdown import breakdown_codes, breakdown_grid
from .registry import register_writer
from .rerun.blueprint import eye_on_robot, world_view
from .rerun.panels import color_name
from .rerun.recording import RecordingFile
from .rerun.robot import (
    box_edges,
    log_anchors,
    log_obstacles,
    robot_span,
    triangle_mesh,
    y_up_2d,
)
from .shape_rrd import SURFACE_ALPHA
from .surface import grid_outline, grid_surface

__all__ = ["write_breakdown_recording"]

_BOX_COLOR = [150, 150, 150]


def _entity(name: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in name).strip("_")


def write_breakdown_recording(robot: Any, ds: Any, path: str | Path) -> list[Path]:
    """Write the breakdown of a combined criterion's dataset to ``path`` (``.rrd``)."""
    path = Path(path)
    P, codes, crit = breakdown_codes(ds)
    out = RecordingFile(path)
    try:
        blueprint = _log_breakdown(out.rec, robot, ds, P, codes, crit)
    except BaseException as exc:
        out.abort(exc)
        raise
    return [out.close(blueprint)]


def _log_shape(rec, planar, cells, axes, k, color) -> str | None:
    """Class ``k``'s surface (3-D) or outline (2-D) on the grid ``cells``; its entity or None."""
    name = None
    if planar:
        strips = grid_outline(cells == k, axes)
        if strips:
            name = f"/workspace/outline/{_entity(color[0])}"
            dark = [int(0.65 * c) for c in color[1][:3]]
            rec.log(
                name,
                rr.LineStrips2D(strips, colors=dark, radii=rr.components.Radius.ui_points(1.5),
                                draw_order=20.0),
                static=True,
            )  # fmt: skip
    else:
        mesh = grid_surface(cells == k, axes)
        if mesh is not None:
            V, F = mesh
            name = f"/workspace/surface/{_entity(color[0])}"
            rec.log(
                name,
                triangle_mesh(V, F, (*[int(c) for c in color[1][:3]], SURFACE_ALPHA)),
                static=True,
            )
    return name


def _log_breakdown(rec, robot, ds, P, codes, crit) -> rrb.Blueprint:
    planar = P.shape[1] == 2
    spacing = grid_spacing(ds, P)
    name = getattr(robot, "name", None) or ds.attrs.get("robot_name", "robot")
    rec.send_recording_name(f"{name}: {crit.title} (breakdown)")
    if planar:
        y_up_2d(rec, "world", "workspace")
    else:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    span = float(max(np.ptp(P, axis=0).max(), robot_span(robot, planar), 1e-9))
    log_anchors(rec, robot, span, planar)
    world = ["/world/frame/anchors", "/world/frame/anchor_labels"]
    obstacles = log_obstacles(rec, robot, planar)
    world += obstacles
    lo, hi = P.min(axis=0) - 0.5 * spacing, P.max(axis=0) + 0.5 * spacing
    if planar:
        box = rr.Boxes2D(centers=[0.5 * (lo + hi)], half_sizes=[0.5 * (hi - lo)],
                         colors=_BOX_COLOR, draw_order=1.0)  # fmt: skip
    else:
        box = rr.LineStrips3D(box_edges(lo, hi), colors=_BOX_COLOR,
                              radii=rr.components.Radius.ui_points(1.0))  # fmt: skip
    rec.log("/workspace/box", box, static=True)
    world.append("/workspace/box")
    gridded = breakdown_grid(ds, codes)
    want = ["x", "y"] if planar else ["x", "y", "z"]
    cells = gridded[0] if gridded is not None and gridded[1] == want else None
    axes = tuple(np.asarray(ds[d].values, dtype=float) for d in want) if cells is not None else ()
    points = rr.Points2D if planar else rr.Points3D
    lines = [f"# {name}: {crit.title}", "", "| colour | poses | share | class |",
             "|---|---:|---:|---|"]  # fmt: skip
    layers_text = []  # below the table: a column of entity paths would run off the panel
    shapes, shown, hidden = [], [], []
    for k, label in enumerate(crit.breakdown_labels):
        on = codes == k
        count = int(on.sum())
        if count:
            entity = f"/workspace/breakdown/{_entity(label.name)}"
            shape = None
            if cells is not None and k != LABEL_OPEN:
                shape = _log_shape(rec, planar, cells, axes, k, (label.name, label.color))
            if shape:
                shapes.append(shape)
            (hidden if not planar and (shape or k == LABEL_OPEN) else shown).append(entity)
            kw = {"draw_order": 2.0 + k} if planar else {}
            rec.log(
                entity,
                points(P[on].astype(np.float32), colors=[label.color],
                       radii=(0.5 if planar else 0.3) * spacing, **kw),
                static=True,
            )  # fmt: skip
            layers = [f"`{s[1:]}`" for s in (shape,) if s] + [
                f"`{entity[1:]}`" + (" (hidden: its eye shows it)" if entity in hidden else "")
            ]
            layers_text.append(f"- {label.name}: " + ", ".join(layers))
        share = f"{count / max(len(codes), 1):.1%}"
        lines.append(f"| {color_name(label.color)} | {count} | {share} | {label.name} |")
    what = "an outline" if planar else "a translucent surface of its grid cells"
    lines += ["", "**Layers**", "", *layers_text]
    lines += [
        "",
        f"Each class is drawn as {what} (half a grid step outside its points) and as points"
        f" ({'cells' if planar else 'one click away'}); "
        f"where the first criterion fails, points only"
        f"{'' if planar else ', hidden'}.",
        "",
        "**Robot**: anchors grey"
        + ("; obstacles slate grey (`world/obstacles`)" if obstacles else "")
        + "; the swept box's edges grey.",
    ]
    rec.log(
        "breakdown",
        rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN),
        static=True,
    )
    contents = [*world, *shapes, *shown, *hidden]
    eye = None if planar else eye_on_robot(robot)
    return rrb.Blueprint(
        rrb.Horizontal(
            world_view(planar, "breakdown", contents, hidden, eye),
            rrb.TextDocumentView(name="counts", origin="/breakdown", contents=["+ /breakdown"]),
            column_shares=[3, 1],
        ),
        rrb.TimePanel(state="hidden"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )


register_writer(
    "breakdown_rerun",
    (),  # by name only: the figures and rerun writers own the extensions
    write_breakdown_recording,
    description="a combined criterion's breakdown: where the criteria differ (rerun)",
)
