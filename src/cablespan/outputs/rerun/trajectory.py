"""The trajectory recording (:func:`write_trajectory_recording`, ``cablespan record``): the robot on
the ``step`` timeline, the verdict of each step, its distance, its text log."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ...criteria.combined import BREAK_LATER_FAILS
from ...results.views import (
    LABEL_CLOSED,
    LABEL_INVALID,
    LABEL_NAMES,
    LABEL_OPEN,
    is_planar,
    label_colors,
)
from .blueprint import eye_on_robot, world_view
from .colors import readable_label_colors
from .recording import RecordingFile, properties
from .robot import (
    ROBOT_ENTITIES,
    attachment_label_groups,
    drawn_xy,
    has_body,
    log_anchors,
    log_platform,
    robot_span,
    strips_archetype,
    y_up_2d,
)
from .text import orientation_text, vector

__all__ = ["FAILS_LATER_COLOR", "write_trajectory_recording"]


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
    step_labels: tuple[np.ndarray, Any] | None = None,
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
    step_labels : (codes (T,), labels), optional
        A finer verdict per step: a code into ``labels`` (each with ``name`` and ``color``), a
        combined criterion's breakdown (:meth:`cablespan.criteria.Combined.breakdown`:
        invalid, open, "closed but colliding", all hold). A step where the first criterion
        holds and a later one fails is then named so (and coloured :data:`FAILS_LATER_COLOR`)
        instead of "open".

    The cables and the platform origin are coloured by the verdict with
    :func:`readable_label_colors` (closed green, open orange, invalid red). Raises
    :class:`~cablespan.errors.OutputError` (one line, no partial file) when the file cannot be
    written.
    """
    path = Path(path)
    out = RecordingFile(path)
    try:
        blueprint = _log_trajectory(
            out.rec,
            robot,
            positions,
            rotations,
            closure,
            valid,
            distance,
            times,
            source,
            step_labels,
        )
    except BaseException as exc:
        out.abort(exc)
        raise
    return out.close(blueprint)


#: The colour of a trajectory step where the first criterion holds and a later one fails
#: ("closed but colliding"): magenta, apart from closed green, open orange and invalid red.
FAILS_LATER_COLOR = (200, 40, 140, 255)


def _step_names_colors(codes, step_labels):
    """Per step: its verdict's name and its RGBA colour (the breakdown's when given)."""
    pal = readable_label_colors()
    names = [LABEL_NAMES[c] for c in codes]
    colors = label_colors(codes, pal)
    if step_labels is None:
        return names, colors
    fine, labels_ = step_labels
    fine = np.asarray(fine).reshape(len(codes))
    for t, f in enumerate(fine):
        if int(f) == BREAK_LATER_FAILS and codes[t] != LABEL_CLOSED:
            names[t] = str(labels_[int(f)].name)  # the first holds, a later one fails
            colors[t] = FAILS_LATER_COLOR
    return names, colors


def _log_trajectory(
    rec, robot, positions, rotations, closure, valid, distance, times, source, step_labels=None
):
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

    name = getattr(robot, "name", "robot")
    rec.send_recording_name(f"{name}: trajectory of {T} poses")
    extra: dict[str, Any] = {"n_steps": T, "n_closed_steps": int(closure.sum())}
    if source:
        extra["poses_file"] = str(source)
    properties(rec, robot, None, extra)
    if not planar:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    else:
        y_up_2d(rec, "world", "trajectory/path")

    span = float(max(robot_span(robot, planar), np.ptp(P, axis=0).max(), 1e-9))
    log_anchors(rec, robot, span, planar)
    rec.log(
        "trajectory/path",
        strips_archetype(planar)(
            [drawn_xy(P3, planar)], radii=0.002 * span, colors=[150, 150, 150]
        ),
        static=True,
    )
    timeline = [rr.TimeColumn("step", sequence=np.arange(T))]
    if times is not None:
        timeline.append(rr.TimeColumn("time", duration=np.asarray(times, dtype=float)))
    step_names, colors = _step_names_colors(codes, step_labels)
    where = [f"p = {vector(P[t], 'm')}, {orientation_text(R[t], planar)}" for t in range(T)]
    log_platform(
        rec,
        robot,
        P3,
        R,
        planar,
        span,
        colors=colors,
        timeline=timeline,
        origin_labels=[f"{step_names[t]}: {orientation_text(R[t], planar)}" for t in range(T)],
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
    texts = [f"step {t}: {step_names[t]} at {where[t]}" for t in range(T)]
    levels = ["INFO" if c == LABEL_CLOSED else "WARN" for c in codes]
    rec.send_columns(
        "trajectory/verdict",
        indexes=timeline,
        columns=rr.TextLog.columns(text=texts, level=levels),
    )
    world = [*ROBOT_ENTITIES, "/trajectory/path"]
    if attachment_label_groups(robot, planar) is not None:
        world.append("/world/platform/attachment_labels")
    if has_body(robot, planar):
        world.append("/world/platform/body")
    side = [
        rrb.TimeSeriesView(name="closure", origin="/trajectory", contents="+ /trajectory/closure")
    ]
    if distance is not None:
        side.append(
            rrb.TimeSeriesView(
                name="distance", origin="/trajectory", contents="+ /trajectory/distance"
            )
        )
    side.append(
        rrb.TextLogView(
            name="verdict", origin="/trajectory/verdict", contents="+ /trajectory/verdict"
        )
    )
    hidden = [e for e in world if e == "/world/platform/attachment_labels"]
    eye = None if planar else eye_on_robot(robot)
    return rrb.Blueprint(
        rrb.Horizontal(
            world_view(planar, "trajectory", world, hidden, eye),
            rrb.Vertical(*side),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline="step", state="expanded", play_state="paused"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )
