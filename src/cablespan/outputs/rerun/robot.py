"""The robot in a recording: anchors and their labels, the platform (attachments, outline, body),
the cables, the obstacles, box edges, and the planar y-up flip; and the triangle mesh that the
obstacles and the workspace surfaces are logged as (:func:`triangle_mesh`)."""

from __future__ import annotations

from typing import Any

import numpy as np
import rerun as rr

from ...results.views import (
    outline_order,
    platform_points,
)
from ..grouping import near_groups
from ..surface import vertex_normals
from .colors import ANCHOR_COLOR, CABLE_COLOR, OBSTACLE_FILL, PLATFORM_COLOR, PLATFORM_FILL

__all__ = [
    "LABEL_MERGE",
    "ROBOT_ENTITIES",
    "Y_UP_2D",
    "attachment_label_groups",
    "box_edges",
    "drawn_xy",
    "has_body",
    "label_groups",
    "log_anchors",
    "log_obstacles",
    "log_platform",
    "obstacle_meshes",
    "platform_shape",
    "points_archetype",
    "robot_span",
    "strips_archetype",
    "triangle_mesh",
    "y_up_2d",
]


#: The robot's entities, shown in every 3-D / 2-D view of a sweep or trajectory recording.
ROBOT_ENTITIES = (
    "/world/frame/anchors",
    "/world/frame/anchor_labels",
    "/world/platform/attachments",
    "/world/platform/origin",
    "/world/cables",
)


def points_archetype(planar: bool):
    return rr.Points2D if planar else rr.Points3D


def strips_archetype(planar: bool):
    return rr.LineStrips2D if planar else rr.LineStrips3D


def drawn_xy(a: np.ndarray, planar: bool) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return a[..., :2] if planar else a


def label_groups(points: np.ndarray, names: list[str], tol: float) -> list[tuple[np.ndarray, str]]:
    """Points closer than ``tol`` (single linkage, :func:`~cablespan.outputs.grouping.
    near_groups`), each group as (its centroid, its names joined by ", "), in the order of their
    first member."""
    pts = np.asarray(points, dtype=float)
    return [(pts[m].mean(axis=0), ", ".join(names[i] for i in m)) for m in near_groups(pts, tol)]


def robot_span(robot: Any, planar: bool) -> float:
    anchors = drawn_xy(np.asarray(robot.anchors, dtype=float).reshape(-1, 3), planar)
    return float(max(np.ptp(anchors, axis=0).max(), 1e-12))


#: Points closer than this share of the robot's size get one combined label.
LABEL_MERGE = 0.04


def log_anchors(rec: rr.RecordingStream, robot: Any, span: float, planar: bool) -> None:
    """Static: the anchors (labels on hover) and one readable label per group of them."""
    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    names = [str(s) for s in robot.cable_names]
    P = points_archetype(planar)
    order = {"draw_order": 45.0} if planar else {}
    rec.log(
        "world/frame/anchors",
        P(
            drawn_xy(anchors, planar),
            radii=0.012 * span,
            colors=ANCHOR_COLOR,
            labels=names,
            show_labels=False,
            **order,
        ),
        static=True,
    )
    groups = label_groups(anchors, names, LABEL_MERGE * robot_span(robot, planar))
    rec.log(
        "world/frame/anchor_labels",
        P(
            [drawn_xy(c, planar) for c, _ in groups],
            radii=0.004 * span,
            colors=ANCHOR_COLOR,
            labels=[n for _, n in groups],
            show_labels=True,
            **order,
        ),
        static=True,
    )


def attachment_label_groups(robot: Any, planar: bool) -> list[list[int]] | None:
    """Groups of attachments (indices) that share one label; None when all share one (the
    anchors' labels then name the cables and a label on the platform would only hide it)."""
    b = np.asarray(robot.attachments, dtype=float).reshape(-1, 3)
    names = [str(i) for i in range(len(b))]
    groups = label_groups(b, names, LABEL_MERGE * robot_span(robot, planar))
    if len(groups) <= 1:
        return None
    return [[int(i) for i in g.split(", ")] for _, g in groups]


def log_platform(
    rec: rr.RecordingStream,
    robot: Any,
    positions: np.ndarray,
    rotations: np.ndarray,
    planar: bool,
    span: float,
    colors: np.ndarray | None,
    timeline: list[Any] | None = None,
    origin_labels: list[str] | None = None,
) -> None:
    """The platform (attachments, body, origin) and the cables at T poses: static when there is
    no timeline (T == 1), else one row per pose in columns on ``timeline``.
    """
    anchors = np.asarray(robot.anchors, dtype=float).reshape(-1, 3)
    m = anchors.shape[0]
    names = [str(s) for s in robot.cable_names]
    T = positions.shape[0]
    att = np.stack([platform_points(robot, positions[t], rotations[t]) for t in range(T)])
    strips = np.stack([anchors[None].repeat(T, 0), att], axis=2)  # (T, m, 2, 3)
    if colors is None:
        cable_col = np.tile(np.array([CABLE_COLOR], np.uint8), (T, 1))
    else:
        cable_col = np.asarray(colors, np.uint8).reshape(T, 4)
    body = _platform_body(robot, att, rotations, planar)  # (T, S, K, 3) or None
    groups = attachment_label_groups(robot, planar)
    radius = 0.008 * span
    # widths: in 2-D the draw order keeps the robot above the workspace layers; in 3-D there is
    # none, so the robot is drawn in screen points (rerun: negative radii), legible at any zoom
    # and any robot size among the sweep's points
    w = (
        {"att": radius, "cable": 0.3 * radius, "origin": 0.5 * radius, "body": 0.4 * radius}
        if planar
        else {"att": -5.0, "cable": -2.0, "origin": -4.0, "body": -2.5}
    )
    P, L = points_archetype(planar), strips_archetype(planar)
    origin = np.zeros((T, 3))
    origin[:, : positions.shape[1]] = positions[:, :3]
    # entity: (archetype, fields of every row, per-row fields flattened over the rows, lengths)
    rows: dict[str, tuple[Any, dict, dict, list[int]]] = {
        "world/platform/attachments": (
            P,
            {"radii": w["att"], "colors": PLATFORM_COLOR, "labels": names, "show_labels": False},
            {"positions": drawn_xy(att.reshape(-1, 3), planar)},
            [m] * T,
        ),
        "world/cables": (
            L,
            {"radii": w["cable"], "labels": names, "show_labels": False},
            {
                "strips": [drawn_xy(s, planar) for s in strips.reshape(-1, 2, 3)],
                "colors": np.repeat(cable_col, m, axis=0),
            },
            [m] * T,
        ),
        "world/platform/origin": (
            P,
            {"radii": w["origin"], "colors": PLATFORM_COLOR, "show_labels": True},
            {
                "positions": drawn_xy(origin, planar),
                **({"labels": list(origin_labels)} if origin_labels else {}),
            },
            [1] * T,
        ),
    }
    if groups is not None:
        centres = np.stack([att[:, g].mean(axis=1) for g in groups], axis=1)  # (T, G, 3)
        rows["world/platform/attachment_labels"] = (
            P,
            {
                "radii": 0.3 * radius,
                "colors": PLATFORM_COLOR,
                "labels": [", ".join(names[i] for i in g) for g in groups],
                "show_labels": True,
            },
            {"positions": drawn_xy(centres.reshape(-1, 3), planar)},
            [len(groups)] * T,
        )
    shape = None if planar else platform_shape(robot)
    if shape is not None:  # the body itself, filled: distinct from the region's surface
        V, F = shape
        N = vertex_normals(V, F)
        world = origin[:, None] + np.einsum("tij,kj->tki", rotations, V)  # (T, V, 3)
        normals = np.einsum("tij,kj->tki", rotations, N)
        rows["world/platform/shape"] = (
            rr.Mesh3D,
            {"triangle_indices": F.astype(np.uint32), "albedo_factor": PLATFORM_FILL},
            {
                "vertex_positions": world.reshape(-1, 3).astype(np.float32),
                "vertex_normals": normals.reshape(-1, 3).astype(np.float32),
            },
            [len(V)] * T,
        )
    if body is not None:
        rows["world/platform/body"] = (
            L,
            {"radii": w["body"], "colors": PLATFORM_COLOR},
            {"strips": [drawn_xy(b, planar) for b in body.reshape(-1, *body.shape[2:])]},
            [body.shape[1]] * T,
        )
    for entity, (kind, fixed, per_row, lengths) in rows.items():
        if planar:  # above the workspace layers (draw orders 1-3)
            fixed["draw_order"] = 40.0 if kind is L else 50.0
        if not timeline:  # one pose, static
            rec.log(entity, kind.from_fields(**fixed, **per_row), static=True)
            continue
        rec.log(entity, kind.from_fields(**fixed), static=True)
        columns = kind.columns(**per_row).partition(lengths)
        rec.send_columns(entity, indexes=timeline, columns=columns)


def platform_shape(robot: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """The platform's body as a triangle mesh in the platform frame, ``(vertices, faces)``: the
    shape of its ``[geometry.platform]`` (what the interference criterion checks), else the
    convex hull of its attachments (a flat polygon when they are coplanar); None for a point
    platform (all attachments at one point, or on a line)."""
    geometry = getattr(robot, "geometry", None)
    body = getattr(geometry, "platform", None)
    if body is not None and len(body.triangles):
        tri = np.asarray(body.triangles, dtype=float)
        return tri.reshape(-1, 3), np.arange(3 * len(tri)).reshape(-1, 3)
    b = np.asarray(robot.attachments, dtype=float).reshape(-1, 3)
    b = b[np.unique(np.round(b, 12), axis=0, return_index=True)[1]]
    if len(b) < 3:
        return None
    centred = b - b.mean(axis=0)
    _, sv, vt = np.linalg.svd(centred, full_matrices=False)
    if sv[0] <= 1e-12 or sv[1] <= 1e-9 * sv[0]:
        return None
    if len(b) >= 4 and sv[2] > 1e-9 * sv[0]:
        from scipy.spatial import ConvexHull

        F = np.asarray(ConvexHull(b).simplices, dtype=np.int64)
        n = np.cross(b[F[:, 1]] - b[F[:, 0]], b[F[:, 2]] - b[F[:, 0]])
        inward = np.einsum("ij,ij->i", n, b[F].mean(axis=1) - b.mean(axis=0)) < 0
        F[inward] = F[inward][:, ::-1]  # every face's normal out of the hull
        return b, F
    order = outline_order(centred @ vt[:2].T)  # coplanar: a fan over the outline
    faces = [(order[0], order[k], order[k + 1]) for k in range(1, len(order) - 1)]
    return b, np.asarray(faces, dtype=np.int64)


def obstacle_meshes(robot: Any) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """The robot's static obstacles (``[[geometry.obstacles]]``, in W) as ``(name, vertices,
    faces)`` triangle meshes."""
    geometry = getattr(robot, "geometry", None)
    out = []
    for ob in getattr(geometry, "obstacles", ()) or ():
        tri = np.asarray(ob.triangles, dtype=float)
        if len(tri):
            out.append((str(ob.name), tri.reshape(-1, 3), np.arange(3 * len(tri)).reshape(-1, 3)))
    return out


def triangle_mesh(V: np.ndarray, F: np.ndarray, rgba: Any) -> rr.Mesh3D:
    """A triangle mesh of one colour (vertices ``V``, faces ``F``), with the per-vertex normals of
    :func:`cablespan.outputs.surface.vertex_normals` so that the viewer shades it smoothly."""
    return rr.Mesh3D(
        vertex_positions=V.astype(np.float32),
        triangle_indices=F.astype(np.uint32),
        vertex_normals=vertex_normals(V, F).astype(np.float32),
        albedo_factor=rgba,
    )


def log_obstacles(rec: rr.RecordingStream, robot: Any, planar: bool) -> list[str]:
    """Static: each obstacle as a mesh (3-D) or its outline in the plane (2-D), under
    ``world/obstacles/<name>``; the entities logged."""
    entities = []
    for name, V, F in obstacle_meshes(robot):
        entity = f"world/obstacles/{''.join(ch if ch.isalnum() else '_' for ch in name)}"
        if planar:
            from scipy.spatial import ConvexHull

            xy = V[:, :2]
            try:
                ring = xy[ConvexHull(xy).vertices]
            except Exception:  # a flat obstacle in the plane: its extent
                ring = xy[[np.argmin(xy[:, 0]), np.argmax(xy[:, 0])]]
            rec.log(
                entity,
                rr.LineStrips2D(
                    [np.vstack([ring, ring[:1]])],
                    colors=OBSTACLE_FILL[:3],
                    labels=[name],
                    draw_order=30.0,
                ),
                static=True,
            )
        else:
            rec.log(
                entity,
                triangle_mesh(V, F, OBSTACLE_FILL),
                static=True,
            )
        entities.append(f"/{entity}")
    return entities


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


def box_edges(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The 12 edges of the axis-aligned box ``[lo, hi]`` (3-D), shape (12, 2, 3)."""
    corners = np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
                        for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=float)  # fmt: skip
    edges = [(a, c) for a in range(8) for c in range(a + 1, 8) if bin(a ^ c).count("1") == 1]
    return np.stack([corners[[a, c]] for a, c in edges])


def has_body(robot: Any, planar: bool) -> bool:
    b = np.asarray(robot.attachments, dtype=float).reshape(1, -1, 3)
    return _platform_body(robot, b, np.eye(3)[None], planar) is not None


#: The static transform that shows planar data with +y up in rerun's 2-D views.
Y_UP_2D = rr.Transform3D(scale=[1.0, -1.0, 1.0])


def y_up_2d(rec: rr.RecordingStream, *entities: str) -> None:
    """Show planar data y-up: rerun 0.41's 2-D views draw +y downward (the image convention) and
    ignore ``ViewCoordinates`` (rerun-io/rerun#1387), so a static y-flip is logged on each
    top-level entity under the view's origin (a transform on the origin itself is not applied,
    rerun-io/rerun#8440). The logged data stay in the world frame, y up; only the drawing is
    flipped (the viewer's hover read-out shows −y).
    """
    for entity in entities:
        rec.log(entity, Y_UP_2D, static=True)
