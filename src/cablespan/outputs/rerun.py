"""Rerun recordings (``.rrd``) of workspace sweeps and trajectories, written offline to a file.

No viewer is spawned and no display is needed: an explicit :class:`rerun.RecordingStream` (never the
global one) saves to a file sink, and is disconnected at the end so the file footer is written and
the ``.rrd`` is complete when the function returns. Open it with ``rerun NAME.rrd``.

Entity tree of a sweep recording (:func:`write_sweep_recording`); ``2D`` archetypes for planar
robots (the viewer opens a 2-D view), ``3D`` for spatial ones::

    world/frame/anchors            static  Points   the cable anchors a_i, labelled by cable name
    world/platform/attachments     static  Points   the attachments at the reference pose, in W
    world/platform/body            static  Lines    the platform outline (planar) / bounding box
    world/cables                   static  Lines    one strip a_i -> p + R b_i per cable
    workspace/box                  static  Boxes    the swept box
    workspace/closure              [o]     Points   every position, coloured by its label
    workspace/distance             [o]     Points   the open (valid, not closed) positions, coloured
                                                    by the distance to closure (with distances only)
    workspace/<reduction>/closure  static  Points   the reduction over orientations, ``total`` or
    workspace/<reduction>/distance static  Points   ``maximal`` (orientation sets only)
    stats/closed_fraction          [o]     Scalars  closed share of the positions
    stats/invalid_fraction         [o]     Scalars
    stats/mean_iterations          [o]     Scalars
    stats/theta | roll,pitch,yaw   [o]     Scalars  the orientation parameters of each step (rad)
    summary                        static  TextDocument  robot, sweep parameters, counts

``[o]``: on the ``orientation`` sequence timeline (one step per orientation of the set); a sweep at
a single orientation has its workspace layers logged static. Positions of ``workspace/closure`` are
logged once (static) and only the colours and radii are logged per step, in columns
(:meth:`rerun.RecordingStream.send_columns`) and in batches of at most :data:`BATCH_POINTS` points.

The labels and their colours are the criterion's (:func:`cablespan.results.views.label_palette`;
wrench closure: :data:`~cablespan.results.views.LABEL_COLORS`); distances use a
viridis ramp, normalised by the largest distance of the open poses in the sweep. The sweep layout
read here is the one of :mod:`cablespan.sweeps.layout` (dims ``x, y[, z], orientation`` or ``pose,
orientation``, a trailing ``target`` dim on ``distance``).

A trajectory recording (:func:`write_trajectory_recording`, ``cablespan record``) has the same
``world/...`` entities on the ``step`` sequence timeline (and a ``time`` duration timeline when the
poses give one), plus ``trajectory/path`` (static), ``trajectory/closure`` (0/1 scalar),
``trajectory/distance`` and ``trajectory/verdict`` (a text log).

Planar recordings also carry a static ``Transform3D(scale=[1, −1, 1])`` on ``world``,
``workspace`` and ``trajectory/path`` (:data:`Y_UP_2D`): rerun's 2-D views draw +y downward, and
the flip shows the y-up data as the matplotlib figures do. Spatial recordings log
``ViewCoordinates.RIGHT_HAND_Z_UP`` on ``/`` instead.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..errors import OutputError
from ..results.views import (
    LABEL_CLOSED,
    LABEL_INVALID,
    LABEL_NAMES,
    LABEL_OPEN,
    SweepView,
    distance_colors,
    is_planar,
    label_colors,
    label_names,
    label_palette,
    outline_order,
    platform_points,
    reference_pose,
    sweep_title,
    sweep_view,
)
from .registry import register_writer
from .shape_rrd import log_stored_shape

__all__ = ["APPLICATION_ID", "BATCH_POINTS", "write_sweep_recording", "write_trajectory_recording"]

#: Largest number of points sent in one ``send_columns`` call.
BATCH_POINTS = 4_000_000
APPLICATION_ID = "cablespan"


# ---------------------------------------------------------------------------------------------
# Logging


def _new_stream(path: Path, blueprint: rrb.Blueprint, recording_id: str | None = None):
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{path}: cannot create the directory: {exc}") from exc
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    try:
        rec.save(path, default_blueprint=blueprint)
    except RuntimeError as exc:  # rerun reports an unwritable sink as a RuntimeError
        raise OutputError(f"{path}: cannot write the recording: {exc}") from None
    return rec


def _close(rec: rr.RecordingStream, path: Path) -> Path:
    rec.flush()
    rec.disconnect()  # finalises the file sink: footer written, the .rrd is complete
    if not path.is_file():
        raise OutputError(f"{path}: the recording was not written")
    return path


def _points(planar: bool):
    return rr.Points2D if planar else rr.Points3D


def _strips(planar: bool):
    return rr.LineStrips2D if planar else rr.LineStrips3D


def _xy(a: np.ndarray, planar: bool) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return a[..., :2] if planar else a


def _log_robot(
    rec: rr.RecordingStream,
    robot: Any,
    position: np.ndarray,
    rotation: np.ndarray,
    span: float,
    planar: bool,
) -> None:
    """Static: the anchors, the platform at one pose and the cables."""
    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    names = [str(s) for s in robot.cable_names]
    radius = 0.012 * span
    rec.log(
        "world/frame/anchors",
        _points(planar)(
            _xy(anchors, planar),
            radii=radius,
            colors=[30, 30, 30],
            labels=names,
            show_labels=False,
        ),
        static=True,
    )
    _log_platform(rec, robot, position[None, :], rotation[None], planar, span, colors=None)


def _log_platform(
    rec: rr.RecordingStream,
    robot: Any,
    positions: np.ndarray,
    rotations: np.ndarray,
    planar: bool,
    span: float,
    colors: np.ndarray | None,
    timeline: list[Any] | None = None,
) -> None:
    """The platform (attachments, body) and the cables at T poses: static when T == 1 and no
    timeline, else one row per pose in columns.
    """
    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    m = anchors.shape[0]
    names = [str(s) for s in robot.cable_names]
    T = positions.shape[0]
    att = np.stack([platform_points(robot, positions[t], rotations[t]) for t in range(T)])
    strips = np.stack([anchors[None].repeat(T, 0), att], axis=2)  # (T, m, 2, 3)
    if colors is None:
        cable_col = np.tile(np.array([[70, 110, 200, 255]], np.uint8), (T, 1))
    else:
        cable_col = np.asarray(colors, np.uint8).reshape(T, 4)
    body = _platform_body(robot, att, rotations, planar)  # (T, S, K, 3) or None
    radius = 0.008 * span
    P, L = _points(planar), _strips(planar)
    if timeline is None:
        rec.log(
            "world/platform/attachments",
            P(_xy(att[0], planar), radii=radius, colors=[230, 120, 20], labels=names),
            static=True,
        )
        rec.log(
            "world/cables",
            L(
                [_xy(s, planar) for s in strips[0]],
                radii=0.3 * radius,
                colors=cable_col[0],
                labels=names,
            ),
            static=True,
        )
        if body is not None:
            rec.log(
                "world/platform/body",
                L([_xy(b, planar) for b in body[0]], radii=0.4 * radius, colors=[230, 120, 20]),
                static=True,
            )
        return
    rec.log("world/platform/attachments", P.from_fields(radii=radius, labels=names), static=True)
    rec.send_columns(
        "world/platform/attachments",
        indexes=timeline,
        columns=P.columns(
            positions=_xy(att.reshape(-1, 3), planar),
            colors=np.repeat(cable_col, m, axis=0),
        ).partition([m] * T),
    )
    rec.log("world/cables", L.from_fields(radii=0.3 * radius, labels=names), static=True)
    rec.send_columns(
        "world/cables",
        indexes=timeline,
        columns=L.columns(
            strips=[_xy(s, planar) for s in strips.reshape(-1, 2, 3)],
            colors=np.repeat(cable_col, m, axis=0),
        ).partition([m] * T),
    )
    if body is not None:
        rec.log(
            "world/platform/body",
            L.from_fields(radii=0.4 * radius, colors=[230, 120, 20]),
            static=True,
        )
        rec.send_columns(
            "world/platform/body",
            indexes=timeline,
            columns=L.columns(
                strips=[_xy(b, planar) for b in body.reshape(-1, *body.shape[2:])]
            ).partition([body.shape[1]] * T),
        )


def _platform_body(robot: Any, att: np.ndarray, rotations: np.ndarray, planar: bool):
    """Outline strips of the platform per pose, shape (T, S, K, 3); None for a point platform.

    Planar: one closed strip through the attachments in angular order. Spatial: the 12 edges of
    the attachments' bounding box in the platform frame, carried to W.
    """
    b = np.asarray(robot.attachments, dtype=float).reshape(-1, 3)
    if b.shape[0] < 2 or np.ptp(b, axis=0).max() <= 1e-12:
        return None
    if planar:
        order = outline_order(b[:, :2])
        loop = np.concatenate([att[:, order], att[:, order[:1]]], axis=1)
        return loop[:, None]
    lo, hi = b.min(axis=0), b.max(axis=0)
    corners = np.array(
        [
            [(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
            for i in (0, 1)
            for j in (0, 1)
            for k in (0, 1)
        ]
    )
    edges = [(a, c) for a in range(8) for c in range(a + 1, 8) if bin(a ^ c).count("1") == 1]
    origin = att[:, 0] - np.einsum("tij,j->ti", rotations, b[0])  # p = a_0 - R b_0
    world = origin[:, None] + np.einsum("tij,kj->tki", rotations, corners)  # (T, 8, 3)
    return np.stack([world[:, [a, c]] for a, c in edges], axis=1)


def _properties(rec: rr.RecordingStream, robot: Any, ds: Any | None, extra: dict) -> None:
    from ..version import __version__

    attrs = dict(ds.attrs) if ds is not None else {}
    info: dict[str, Any] = {
        "robot_name": str(getattr(robot, "name", None) or attrs.get("robot_name", "robot")),
        "motion": str(getattr(robot, "motion", attrs.get("motion", ""))),
        "n": int(getattr(robot, "n", attrs.get("n", 0)) or 0),
        "m": int(np.asarray(robot.anchors).reshape(-1, 3).shape[0]),
        "cablespan_version": __version__,
        "rerun_version": rr.__version__,
    }
    for key in ("robot_file", "robot_hash", "kind", "complete"):
        if key in attrs:
            info[key] = (
                attrs[key] if isinstance(attrs[key], bool | int | float) else str(attrs[key])
            )
    info.update(extra)
    rec.send_property("cablespan", rr.AnyValues(**info))
    sweep = _json_attr(attrs.get("sweep"))
    if sweep:
        # a component name keeps its first type for the whole process: prefix the names and
        # log every sweep parameter as a string (JSON for non-strings)
        flat = {
            f"sweep_{k}": (v if isinstance(v, str) else json.dumps(v)) for k, v in sweep.items()
        }
        rec.send_property("sweep", rr.AnyValues(**flat))
    versions = _json_attr(attrs.get("versions"))
    if versions:
        rec.send_property(
            "versions", rr.AnyValues(**{f"version_{k}": str(v) for k, v in versions.items()})
        )


def _json_attr(value: Any) -> dict:
    if value is None:
        return {}
    if isinstance(value, dict):
        return value
    try:
        out = json.loads(value)
    except (TypeError, ValueError):
        return {"value": str(value)}
    return out if isinstance(out, dict) else {"value": out}


def _summary_markdown(robot: Any, ds: Any, view: SweepView) -> str:
    n_pos, n_or = view.labels.shape
    names = label_names(ds)
    counts = {name: int((view.labels == code).sum()) for code, name in enumerate(names)}
    lines = [
        f"# {sweep_title(robot, ds)}",
        "",
        f"- motion: `{ds.attrs.get('motion', getattr(robot, 'motion', '?'))}`, "
        f"n = {ds.attrs.get('n', getattr(robot, 'n', '?'))}, "
        f"m = {np.asarray(robot.anchors).reshape(-1, 3).shape[0]} cables",
        f"- robot file: `{ds.attrs.get('robot_file', '?')}` "
        f"(hash `{ds.attrs.get('robot_hash', '?')}`)",
        f"- {n_pos} positions × {n_or} orientations = {n_pos * n_or} poses",
        "- poses: " + ", ".join(f"{v} {k}" for k, v in counts.items()),
    ]
    if view.reduced_labels is not None:
        share = float(np.mean(view.reduced_labels == LABEL_CLOSED))
        lines.append(f"- {view.reduction} workspace: {share:.1%} of the positions")
    if "complete" in ds.attrs:
        lines.append(f"- complete: {ds.attrs['complete']}")
    sweep = _json_attr(ds.attrs.get("sweep"))
    if sweep:
        lines += ["", "## Sweep parameters", "", "```json", json.dumps(sweep, indent=2), "```"]
    return "\n".join(lines)


#: The static transform that shows planar data with +y up in rerun's 2-D views.
Y_UP_2D = rr.Transform3D(scale=[1.0, -1.0, 1.0])


def _y_up_2d(rec: rr.RecordingStream, *entities: str) -> None:
    """Show planar data y-up: rerun 0.41's 2-D views draw +y downward (the image convention) and
    ignore ``ViewCoordinates`` (rerun-io/rerun#1387), so a static y-flip is logged on each
    top-level entity under the view's origin (a transform on the origin itself is not applied,
    rerun-io/rerun#8440). The logged data stay in the world frame, y up; only the drawing is
    flipped (the viewer's hover read-out shows −y).
    """
    for entity in entities:
        rec.log(entity, Y_UP_2D, static=True)


def _sweep_blueprint(view: SweepView, has_distance: bool) -> rrb.Blueprint:
    Space = rrb.Spatial2DView if view.planar else rrb.Spatial3DView
    per = ["+ /world/**", "+ /workspace/box", "+ /workspace/closure"]
    if has_distance:
        per.append("+ /workspace/distance")
    views: list[Any] = [
        Space(
            name="workspace (per orientation)" if view.reduction else "workspace",
            origin="/",
            contents=per,
        )
    ]
    if view.reduction:
        views.append(
            Space(
                name=f"{view.reduction} workspace",
                origin="/",
                contents=["+ /world/**", "+ /workspace/box", f"+ /workspace/{view.reduction}/**"],
            )
        )
    side = rrb.Vertical(
        rrb.TimeSeriesView(name="closed fraction", origin="/stats", contents="+ /stats/*_fraction"),
        rrb.TextDocumentView(name="summary", origin="/summary"),
        row_shares=[1, 2],
    )
    return rrb.Blueprint(
        rrb.Horizontal(*views, side, column_shares=[3] * len(views) + [2]),
        rrb.TimePanel(timeline="orientation", state="expanded" if view.reduction else "collapsed"),
        collapse_panels=False,
    )


def _send_point_steps(
    rec: rr.RecordingStream,
    entity: str,
    planar: bool,
    steps: list[tuple[np.ndarray | None, np.ndarray, np.ndarray]],
    step_ids: np.ndarray,
) -> None:
    """Send per-step point layers (positions or None, colors, radii) in batches of columns."""
    P = _points(planar)
    start = 0
    while start < len(steps):
        stop, total = start, 0
        while stop < len(steps) and (stop == start or total + len(steps[stop][1]) <= BATCH_POINTS):
            total += len(steps[stop][1])
            stop += 1
        chunk = steps[start:stop]
        lengths = [len(c[1]) for c in chunk]
        fields: dict[str, Any] = {
            "colors": np.concatenate([c[1] for c in chunk]),
            "radii": np.concatenate([c[2] for c in chunk]),
        }
        if chunk[0][0] is not None:
            fields["positions"] = np.concatenate([c[0] for c in chunk]).reshape(
                -1, 2 if planar else 3
            )
        rec.send_columns(
            entity,
            indexes=[rr.TimeColumn("orientation", sequence=step_ids[start:stop])],
            columns=P.columns(**fields).partition(lengths),
        )
        start = stop


def _label_radii(codes: np.ndarray, spacing: float, planar: bool) -> np.ndarray:
    if planar:
        return np.full(codes.shape, 0.5 * spacing, dtype=np.float32)
    r = np.where(codes == LABEL_CLOSED, 0.4 * spacing, 0.12 * spacing)
    return r.astype(np.float32)


def write_sweep_recording(robot: Any, ds: Any, path: str | Path) -> Path:
    """Write the rerun recording of a sweep to ``path`` (``.rrd``) and return the path.

    Parameters
    ----------
    robot : CableRobot
        Uses ``name``, ``motion``, ``anchors`` (m, 3), ``attachments`` (m, 3), ``cable_names``.
    ds : xarray.Dataset
        A sweep result (in memory, or ``xarray.open_zarr(store)``), layout of
        :mod:`cablespan.sweeps.layout`, of any criterion (wrench closure: ``closure``, ``valid``,
        ``iterations`` and optionally ``distance``). The entity tree is the same for every
        criterion (``workspace/closure`` is the label layer, ``workspace/distance`` the metric);
        the label colours and names are the criterion's.
    path : str or Path

    The entity tree is described in the module docstring.
    """
    path = Path(path)
    view = sweep_view(ds)
    palette = label_palette(ds)  # the criterion's label colours
    planar = view.planar
    pts = view.positions
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(max(np.max(hi - lo), 1e-9))
    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    span = float(max(span, np.ptp(_xy(anchors, planar), axis=0).max()))
    has_distance = view.distance is not None
    rec = _new_stream(path, _sweep_blueprint(view, has_distance))
    rec.send_recording_name(sweep_title(robot, ds))
    _properties(rec, robot, ds, {"n_positions": len(pts), "n_orientations": view.n_orientations})
    if not planar:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    else:
        _y_up_2d(rec, "world", "workspace")

    p_ref, R_ref, _ = reference_pose(ds, view)
    _log_robot(rec, robot, p_ref, R_ref, span, planar)
    half = 0.5 * (hi - lo) + 0.5 * view.spacing
    centre = 0.5 * (hi + lo)
    if planar:
        box = rr.Boxes2D(centers=[centre], half_sizes=[half], colors=[120, 120, 120])
    else:
        box = rr.Boxes3D(centers=[centre], half_sizes=[half], colors=[120, 120, 120])
    rec.log("workspace/box", box, static=True)

    P = _points(planar)
    pos = _xy(pts, planar).astype(np.float32)
    draw = {"draw_order": 1.0} if planar else {}
    vmax = 0.0
    if has_distance:
        open_any = view.labels == LABEL_OPEN
        vmax = float(view.distance[open_any].max()) if open_any.any() else 1.0
    n_or = view.n_orientations
    dist_radius = (0.5 if planar else 0.3) * view.spacing

    def open_layer(codes: np.ndarray, dist: np.ndarray):
        sel = codes == LABEL_OPEN
        return (
            pos[sel],
            distance_colors(dist[sel], vmax),
            np.full(int(sel.sum()), dist_radius, np.float32),
        )

    if n_or == 1:
        codes = view.labels[:, 0]
        rec.log(
            "workspace/closure",
            P(
                pos,
                colors=label_colors(codes, palette),
                radii=_label_radii(codes, view.spacing, planar),
                **draw,
            ),
            static=True,
        )
        if has_distance:
            p_o, c_o, r_o = open_layer(codes, view.distance[:, 0])
            rec.log(
                "workspace/distance",
                P(p_o, colors=c_o, radii=r_o, **({"draw_order": 2.0} if planar else {})),
                static=True,
            )
    else:
        rec.log("workspace/closure", P.from_fields(positions=pos, **draw), static=True)
        steps = [
            (
                None,
                label_colors(view.labels[:, k], palette),
                _label_radii(view.labels[:, k], view.spacing, planar),
            )
            for k in range(n_or)
        ]
        _send_point_steps(rec, "workspace/closure", planar, steps, np.arange(n_or))
        if has_distance:
            if planar:
                rec.log("workspace/distance", P.from_fields(draw_order=2.0), static=True)
            steps = [open_layer(view.labels[:, k], view.distance[:, k]) for k in range(n_or)]
            _send_point_steps(rec, "workspace/distance", planar, steps, np.arange(n_or))
    if view.reduction is not None:
        base = f"workspace/{view.reduction}"
        codes = view.reduced_labels
        rec.log(
            f"{base}/closure",
            P(
                pos,
                colors=label_colors(codes, palette),
                radii=_label_radii(codes, view.spacing, planar),
                **draw,
            ),
            static=True,
        )
        if view.reduced_distance is not None:
            p_o, c_o, r_o = open_layer(codes, view.reduced_distance)
            rec.log(
                f"{base}/distance",
                P(p_o, colors=c_o, radii=r_o, **({"draw_order": 2.0} if planar else {})),
                static=True,
            )

    log_stored_shape(rec, robot, ds)  # the refined boundary, once `cablespan shape` stored one
    _log_stats(rec, ds, view)
    rec.log(
        "summary",
        rr.TextDocument(_summary_markdown(robot, ds, view), media_type="text/markdown"),
        static=True,
    )
    return _close(rec, path)


def _log_stats(rec: rr.RecordingStream, ds: Any, view: SweepView) -> None:
    n_or = view.n_orientations
    index = [rr.TimeColumn("orientation", sequence=np.arange(n_or))]
    series = {
        "stats/closed_fraction": np.mean(view.labels == LABEL_CLOSED, axis=0),
        "stats/invalid_fraction": np.mean(view.labels == LABEL_INVALID, axis=0),
    }
    if view.iterations is not None:
        series["stats/mean_iterations"] = np.mean(view.iterations, axis=0, dtype=float)
    for name in ("theta", "roll", "pitch", "yaw"):
        if name in ds.coords and "orientation" in ds[name].dims:
            series[f"stats/{name}"] = np.asarray(ds[name].values, dtype=float).reshape(n_or)
    for entity, values in series.items():
        rec.log(entity, rr.SeriesLines(names=entity.split("/")[-1]), static=True)
        rec.send_columns(entity, indexes=index, columns=rr.Scalars.columns(scalars=values))


# ---------------------------------------------------------------------------------------------
# Trajectories


def write_trajectory_recording(
    robot: Any,
    positions: np.ndarray,
    rotations: np.ndarray,
    closure: np.ndarray,
    valid: np.ndarray | None,
    path: str | Path,
    *,
    distance: np.ndarray | None = None,
    times: np.ndarray | None = None,
    source: str | None = None,
) -> Path:
    """Write a trajectory with its closure verdict at each step to ``path`` (``.rrd``).

    Parameters
    ----------
    robot : CableRobot
    positions : array_like, shape (T, 2) or (T, 3)
    rotations : array_like, shape (T, 3, 3)
        ``world_R_platform`` per step.
    closure, valid : array_like of bool, shape (T,)
    path : str or Path
    distance : array_like, shape (T,) or (T, k), optional
        Distance to closure per step (the largest over the targets when (T, k)).
    times : array_like, shape (T,), optional
        Seconds; adds a ``time`` duration timeline beside ``step``.
    source : str, optional
        The poses file, recorded as a property.
    """
    path = Path(path)
    planar = is_planar(robot.motion)
    P = np.asarray(positions, dtype=float)
    T = P.shape[0]
    P3 = np.zeros((T, 3))
    P3[:, : P.shape[1]] = P
    R = np.asarray(rotations, dtype=float).reshape(T, 3, 3)
    closure = np.asarray(closure, dtype=bool).reshape(T)
    valid = np.ones(T, bool) if valid is None else np.asarray(valid, dtype=bool).reshape(T)
    codes = np.where(closure, LABEL_CLOSED, np.where(valid, LABEL_OPEN, LABEL_INVALID))
    if distance is not None:
        distance = np.asarray(distance, dtype=float).reshape(T, -1).max(axis=1)

    Space = rrb.Spatial2DView if planar else rrb.Spatial3DView
    blueprint = rrb.Blueprint(
        rrb.Horizontal(
            Space(name="trajectory", origin="/", contents=["+ /world/**", "+ /trajectory/path"]),
            rrb.Vertical(
                rrb.TimeSeriesView(
                    name="closure", origin="/trajectory", contents="+ /trajectory/closure"
                ),
                rrb.TimeSeriesView(
                    name="distance", origin="/trajectory", contents="+ /trajectory/distance"
                ),
                rrb.TextLogView(name="verdict", origin="/trajectory/verdict"),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline="step", state="expanded"),
        collapse_panels=False,
    )
    rec = _new_stream(path, blueprint)
    name = getattr(robot, "name", "robot")
    rec.send_recording_name(f"{name}: trajectory of {T} poses")
    extra: dict[str, Any] = {"n_steps": T, "n_closed_steps": int(closure.sum())}
    if source:
        extra["poses_file"] = str(source)
    _properties(rec, robot, None, extra)
    if not planar:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    else:
        _y_up_2d(rec, "world", "trajectory/path")

    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    span = float(max(np.ptp(_xy(anchors, planar), axis=0).max(), np.ptp(P, axis=0).max(), 1e-9))
    rec.log(
        "world/frame/anchors",
        _points(planar)(
            _xy(anchors, planar),
            radii=0.012 * span,
            colors=[30, 30, 30],
            labels=[str(s) for s in robot.cable_names],
            show_labels=False,
        ),
        static=True,
    )
    rec.log(
        "trajectory/path",
        _strips(planar)([_xy(P3, planar)], radii=0.002 * span, colors=[150, 150, 150]),
        static=True,
    )
    timeline = [rr.TimeColumn("step", sequence=np.arange(T))]
    if times is not None:
        timeline.append(rr.TimeColumn("time", duration=np.asarray(times, dtype=float)))
    colors = label_colors(codes)
    _log_platform(rec, robot, P3, R, planar, span, colors=colors, timeline=timeline)
    Pts = _points(planar)
    rec.log("world/platform/origin", Pts.from_fields(radii=0.01 * span), static=True)
    rec.send_columns(
        "world/platform/origin",
        indexes=timeline,
        columns=Pts.columns(positions=_xy(P3, planar), colors=colors),
    )
    rec.log("trajectory/closure", rr.SeriesLines(names="closed (1) / not (0)"), static=True)
    rec.send_columns(
        "trajectory/closure",
        indexes=timeline,
        columns=rr.Scalars.columns(scalars=closure.astype(float)),
    )
    if distance is not None:
        rec.log("trajectory/distance", rr.SeriesLines(names="distance to closure"), static=True)
        rec.send_columns(
            "trajectory/distance", indexes=timeline, columns=rr.Scalars.columns(scalars=distance)
        )
    texts = [
        f"step {t}: {LABEL_NAMES[c]} at p = {np.array2string(P[t], precision=4)}"
        for t, c in enumerate(codes)
    ]
    levels = ["INFO" if c == LABEL_CLOSED else "WARN" for c in codes]
    rec.send_columns(
        "trajectory/verdict",
        indexes=timeline,
        columns=rr.TextLog.columns(text=texts, level=levels),
    )
    return _close(rec, path)


def _write_sweep(robot: Any, ds: Any, path: str | Path) -> list[Path]:
    return [write_sweep_recording(robot, ds, path)]


register_writer(
    "rerun",
    (".rrd",),
    _write_sweep,
    description="rerun recording of the sweep (open: rerun FILE)",
)
