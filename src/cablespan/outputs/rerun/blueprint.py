"""The sweep recording's blueprint (the viewer's layout, every view's contents entity by entity)
and the 3-D camera framed on the robot."""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun.blueprint as rrb

from .robot import ROBOT_ENTITIES

__all__ = ["eye_on_robot", "sky_corner", "sweep_blueprint", "world_view"]


def sweep_blueprint(
    planar: bool,
    reduction: str | None,
    has_metric: bool,
    series: list[str],
    orient_series: list[str],
    has_attachment_labels: bool,
    has_body: bool,
    eye: rrb.EyeControls3D | None,
    quality: list[str] = (),
    *,
    surfaces: set[str] = frozenset(),
    shape_entity: str | None = None,
    extra_world: list[str] = (),
    inside: bool = False,
) -> rrb.Blueprint:
    """The layout, with every view's contents listed entity by entity.

    3-D: the workspace is shown as a shape, the refined one (``shape_entity``, in the view of
    the sweep's kind) or the grid's surface (``<base>/surface``, the bases in ``surfaces``),
    and every point layer is in the view but hidden (one click on its eye). 2-D: the label
    cells, above them the margin inside (``inside``) or the first quality metric; the other
    layers one click away."""
    world = [*ROBOT_ENTITIES, "/workspace/orientation", *extra_world]
    if has_attachment_labels:
        world.append("/world/platform/attachment_labels")
    if has_body:
        world.append("/world/platform/body")
    layers = ["/workspace/closure", "/workspace/open"]
    if has_metric:
        layers.append("/workspace/distance")

    def space(name: str, base: str, refined: str | None) -> Any:
        ents = [f"{base}/{e.rsplit('/', 1)[1]}" for e in layers]
        metrics = [f"{base}/inside"] if inside else []
        metrics += [f"{base}/{q}" for q in quality]
        surface = [f"{base}/surface"] if base in surfaces else []
        shapes = [refined] if refined else []
        as_shape = not planar and bool(surface or shapes)
        hidden = list(ents[1:]) if not planar else []
        hidden += metrics if as_shape else metrics[1:]
        if as_shape:  # the shape shown; the points one click away
            hidden.append(ents[0])
            if shapes:  # the refined shape, over the grid's
                hidden += surface
        if has_attachment_labels:  # the platform's attachments unlabelled: one click away
            hidden.append("/world/platform/attachment_labels")
        contents = (*world, "/workspace/box", *shapes, *surface, *ents, *metrics)
        return world_view(planar, name, contents, hidden, eye)

    views: list[Any] = [
        space(
            "workspace (per orientation)" if reduction else "workspace",
            "/workspace",
            None if reduction else shape_entity,
        )
    ]
    if reduction:
        views.append(space(f"{reduction} workspace", f"/workspace/{reduction}", shape_entity))
    side: list[Any] = []
    if series:
        side.append(
            rrb.TimeSeriesView(
                name="closed fraction", origin="/stats", contents=[f"+ /{e}" for e in series]
            )
        )
    if orient_series:
        side.append(
            rrb.TimeSeriesView(
                name="orientation (rad)",
                origin="/stats",
                contents=[f"+ /{e}" for e in orient_series],
            )
        )
    side.append(rrb.TextDocumentView(name="legend", origin="/legend", contents=["+ /legend"]))
    side.append(rrb.TextDocumentView(name="summary", origin="/summary", contents=["+ /summary"]))
    shares = [1] * (len(side) - 1) + [2]
    return rrb.Blueprint(
        rrb.Horizontal(
            *views, rrb.Vertical(*side, row_shares=shares), column_shares=[3] * len(views) + [2]
        ),
        rrb.TimePanel(
            timeline="orientation",
            state="expanded" if reduction else "collapsed",
            play_state="paused",
        ),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )


def world_view(
    planar: bool, name: str, entities: Any, hidden: Any = (), eye: rrb.EyeControls3D | None = None
) -> Any:
    """A 2-D or 3-D view of the world from its root: ``entities`` listed one by one, the
    ``hidden`` ones one click away (their eye), the 3-D camera at ``eye``."""
    Space = rrb.Spatial2DView if planar else rrb.Spatial3DView
    return Space(
        name=name,
        origin="/",
        contents=[f"+ {e}" for e in entities],
        overrides={e: rrb.EntityBehavior(visible=False) for e in hidden},
        **({} if planar else {"eye_controls": eye}),
    )


#: Where the 3-D camera sits, seen from the robot's centre.
_EYE_DIRECTION = np.array([0.9, -1.6, 0.8])


def sky_corner(robot: Any) -> np.ndarray:
    """The anchor farthest from the camera of :func:`eye_on_robot` (x-y), at the anchors' top:
    above it the 3-D view has room for the orientation label."""
    a = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    corner = a[np.argmin(a[:, :2] @ _EYE_DIRECTION[:2])].copy()
    corner[2] = a[:, 2].max()
    return corner


def eye_on_robot(robot: Any) -> rrb.EyeControls3D:
    """A 3-D camera framed on the robot (its anchors), looking down at it from a front corner."""
    a = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    lo, hi = a.min(axis=0), a.max(axis=0)
    centre = 0.5 * (lo + hi)
    size = float(max(np.linalg.norm(hi - lo), 1e-9))
    direction = _EYE_DIRECTION / np.linalg.norm(_EYE_DIRECTION)
    return rrb.EyeControls3D(
        position=centre + 1.6 * size * direction, look_target=centre, eye_up=[0.0, 0.0, 1.0]
    )
