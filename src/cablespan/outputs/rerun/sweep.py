"""The sweep recording (:func:`write_sweep_recording`): the entity tree of
:mod:`cablespan.outputs.rerun`, one orientation step at a time, decimated beyond
:data:`BATCH_POINTS` positions; registered as the ``rerun`` writer."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ...criteria import criterion_of
from ...results.summary import summary as sweep_summary
from ...results.summary import verdict
from ...results.views import (
    LABEL_CLOSED,
    LABEL_INVALID,
    LABEL_OPEN,
    distance_to_closure,
    flat,
    grid_spacing,
    is_planar,
    label_colors,
    label_names,
    label_palette,
    labels,
    position_dims,
    reduce_orientations,
    reduction_kind,
    rotation_of,
    sweep_positions,
    sweep_title,
)
from ..palette import (
    metric_colors,
    quality_colors,
    stored_metrics,
)
from ..registry import register_writer
from ..shape_rrd import SURFACE_ALPHA, log_stored_shape
from ..surface import grid_surface
from .blueprint import eye_on_robot, sky_corner, sweep_blueprint
from .colors import BOX_COLOR, PLATFORM_COLOR, cable_palette
from .panels import legend_markdown, summary_markdown
from .recording import RecordingFile, properties
from .robot import (
    attachment_label_groups,
    box_edges,
    drawn_xy,
    has_body,
    log_anchors,
    log_obstacles,
    log_platform,
    platform_shape,
    points_archetype,
    robot_span,
    triangle_mesh,
    y_up_2d,
)
from .text import num, orientation_text, vector

__all__ = ["BATCH_POINTS", "decimate", "write_sweep_recording"]


#: Largest number of positions drawn per point layer and orientation step; a sweep with more is
#: drawn decimated (every s-th grid point along each axis), and its summary says so.
BATCH_POINTS = 1_000_000


def decimate(ds: Any, limit: int | None = None) -> tuple[Any, int]:
    """The dataset restricted to at most ``limit`` (default :data:`BATCH_POINTS`) positions:
    every s-th grid point along each position axis (or pose of a pose list), the smallest s.

    Returns ``(dataset, s)``; ``s == 1`` and the dataset itself when it fits.
    """
    limit = BATCH_POINTS if limit is None else int(limit)
    dims = position_dims(verdict(ds))
    sizes = [ds.sizes[d] for d in dims]
    if math.prod(sizes) <= limit:
        return ds, 1
    s = max(2, math.floor((math.prod(sizes) / limit) ** (1.0 / len(dims))))
    while math.prod(-(-n // s) for n in sizes) > limit:
        s += 1
    return ds.isel({d: slice(None, None, s) for d in dims}), s


def _orientation_series(ds: Any, n_or: int) -> dict[str, np.ndarray]:
    out = {}
    for name in ("theta", "roll", "pitch", "yaw"):
        if name in ds.coords and "orientation" in ds[name].dims:
            out[f"stats/{name}"] = np.asarray(ds[name].values, dtype=float).reshape(n_or)
    return out


def _label_radii(codes: np.ndarray, spacing: float, planar: bool) -> np.ndarray:
    if planar:
        return np.full(codes.shape, 0.5 * spacing, dtype=np.float32)
    r = np.where(codes == LABEL_CLOSED, 0.15 * spacing, 0.12 * spacing)  # room for the robot
    return r.astype(np.float32)


def write_sweep_recording(robot: Any, ds: Any, path: str | Path) -> Path:
    """Write the rerun recording of a sweep to ``path`` (``.rrd``) and return the path.

    Parameters
    ----------
    robot : CableRobot
        Uses ``name``, ``motion``, ``anchors`` (m, 3), ``attachments`` (m, 3), ``cable_names``.
    ds : xarray.Dataset
        A sweep result (in memory, or ``xarray.open_zarr(store)``: read one orientation step at a
        time), layout of :mod:`cablespan.sweeps.layout`, of any criterion (wrench closure:
        ``closure``, ``valid``, ``iterations`` and optionally ``distance``). The entity tree is
        the same for every criterion (``workspace/closure`` where it holds, ``workspace/open``
        where not, ``workspace/distance`` its metric); the label colours and names, the metric
        and the reduction are the criterion's.
    path : str or Path

    The entity tree is described in the module docstring. Raises
    :class:`~cablespan.errors.OutputError` (one line, no partial file) when the file cannot be
    written.
    """
    path = Path(path)
    out = RecordingFile(path)
    try:
        blueprint = _log_sweep(out.rec, robot, ds)
    except BaseException as exc:
        out.abort(exc)
        raise
    return out.close(blueprint)


def _log_sweep(rec: rr.RecordingStream, robot: Any, ds: Any) -> rrb.Blueprint:
    crit = criterion_of(ds)
    palette = label_palette(ds)  # the criterion's label colours
    names = label_names(ds)
    dims = position_dims(verdict(ds))
    motion = ds.attrs.get("motion", getattr(robot, "motion", "spatial" if "z" in dims else "p"))
    planar = is_planar(motion)
    if "orientation" not in verdict(ds).dims:
        ds = ds.expand_dims("orientation")
    n_or = ds.sizes["orientation"]
    n_pos = math.prod(ds.sizes[d] for d in dims)
    draw, stride = decimate(ds)
    pts = sweep_positions(draw)
    spacing = grid_spacing(draw, pts)  # the drawn grid's (coarser when decimated)
    pos = drawn_xy(pts, planar).astype(np.float32)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = float(max(np.max(hi - lo), robot_span(robot, planar), 1e-9))
    metric = crit.metric
    has_metric = metric is not None and metric.name in ds
    reduction = reduction_kind(ds)

    rec.send_recording_name(sweep_title(robot, ds))
    properties(
        rec,
        robot,
        ds,
        {"n_positions": n_pos, "n_orientations": n_or, "n_positions_drawn": len(pts)},
    )
    if not planar:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    else:
        y_up_2d(rec, "world", "workspace")
    log_anchors(rec, robot, span, planar)
    half = 0.5 * (hi - lo) + 0.5 * spacing
    centre = 0.5 * (hi + lo)
    if planar:  # a 2-D box is drawn as its outline
        box = rr.Boxes2D(centers=[centre], half_sizes=[half], colors=BOX_COLOR)
    else:  # its 12 edges, 1 screen point wide: a filled translucent box fogs the 3-D view, and
        # edges of a width in metres grow thick where they pass near the camera
        box = rr.LineStrips3D(box_edges(centre - half, centre + half), colors=BOX_COLOR,
                              radii=rr.components.Radius.ui_points(1.0))  # fmt: skip
    rec.log("workspace/box", box, static=True)

    # the steps of the ``orientation`` timeline are the set's own order (a plot against it is
    # no sawtooth); the reference orientation (the one nearest the identity) is labelled
    rotations = np.stack([rotation_of(ds, k) for k in range(n_or)])
    k_ref = int(np.argmax(np.trace(rotations, axis1=1, axis2=2)))
    steps = np.arange(n_or)  # step s shows orientation steps[s]
    index = [rr.TimeColumn("orientation", sequence=np.arange(n_or))]
    if n_or > 1:
        index.append(rr.TimeColumn("orientation_index", sequence=steps))
    timeline = index if n_or > 1 else None

    # the reduction first: the drawn pose is the closed position nearest the closed centroid
    red_codes = red_metric = None
    if reduction is not None:
        rl, rd = reduce_orientations(draw, reduction)
        red_codes = flat(rl, dims)
        red_metric = None if rd is None or not has_metric else flat(rd, dims).astype(float)
    vmax = 0.0
    if has_metric:
        for k in range(n_or):  # one step at a time: memory of one step
            step = draw.isel(orientation=k)
            far = float(distance_to_closure(step).where(labels(step) == LABEL_OPEN).max())
            vmax = max(vmax, far) if np.isfinite(far) else vmax
        vmax = vmax if vmax > 0 else 1.0
    # the quality metrics of the closed poses (``--metrics``), each on its own scale [0, max]
    # over every step, shared by the reduction's layer (whose values are some step's)
    quality = stored_metrics(ds)
    qmax: dict[str, float] = {}
    for name in quality:
        top = 0.0
        for k in range(n_or):
            v = float(draw[name].isel(orientation=k).max())
            top = max(top, v) if np.isfinite(v) else top
        qmax[name] = top if top > 0 else 1.0
    # a margin criterion (static, feasible): how far inside, on the quality ramp over
    # [0, largest margin of any step] (one scale for the steps and the reduction)
    margin_var = metric.name if has_metric and crit.metric_kind == "margin" else None
    inside_max = 0.0
    if margin_var is not None:
        for k in range(n_or):
            step = draw.isel(orientation=k)
            v = float(step[margin_var].where(labels(step) == LABEL_CLOSED).max())
            inside_max = max(inside_max, v) if np.isfinite(v) else inside_max
        inside_max = inside_max if inside_max > 0 else 1.0
    # the region as a surface (3-D grids): marching cubes on the held positions, per step
    grid_shape = [draw.sizes[d] for d in dims] if dims == ["x", "y", "z"] else None
    axes = tuple(np.asarray(draw[d].values, dtype=float) for d in dims) if grid_shape else ()
    surface_rgba = (*[int(v) for v in palette[LABEL_CLOSED][:3]], SURFACE_ALPHA)
    surfaces: set[str] = set()  # the bases that have a surface

    P = points_archetype(planar)
    order = {"closure": 3.0, "distance": 2.0, "open": 1.0}

    def log_layers(
        base: str,
        codes: np.ndarray,
        dist: np.ndarray | None,
        qual: dict[str, np.ndarray],
        static: bool,
        inside: np.ndarray | None = None,
    ) -> None:
        held = codes != LABEL_OPEN
        opened = ~held
        if grid_shape is not None:
            # a margin criterion: the margin's level 0 (smooth); else the boundary cells
            field = None if inside is None else inside.reshape(grid_shape)
            mesh = grid_surface((codes == LABEL_CLOSED).reshape(grid_shape), axes, field=field)
            if mesh is not None:
                V, F = mesh
                rec.log(
                    f"{base}/surface",
                    triangle_mesh(V, F, surface_rgba),
                    static=static,
                )
                surfaces.add(f"/{base}")
            elif f"/{base}" in surfaces:  # nothing holds at this step: no surface
                rec.log(f"{base}/surface", rr.Clear(recursive=False), static=static)
        if inside is not None:  # how far inside: the margin of the poses where it holds
            keep = (codes == LABEL_CLOSED) & np.isfinite(inside)
            kw = {"draw_order": 3.4} if planar else {}
            rec.log(
                f"{base}/inside",
                P(
                    pos[keep],
                    colors=quality_colors(np.clip(inside[keep], 0.0, None), inside_max),
                    radii=np.full(int(keep.sum()), (0.5 if planar else 0.24) * spacing, np.float32),
                    **kw,
                ),
                rr.AnyValues(capacity_margin=inside[keep]),
                static=static,
            )
        layers = {
            "closure": (
                pos[held],
                label_colors(codes[held], palette),
                _label_radii(codes[held], spacing, planar),
            ),
            "open": (
                pos[opened],
                label_colors(codes[opened], palette),
                _label_radii(codes[opened], spacing, planar),
            ),
        }
        if dist is not None:
            layers["distance"] = (
                pos[opened],
                metric_colors(dist[opened], vmax),
                np.full(int(opened.sum()), (0.5 if planar else 0.15) * spacing, np.float32),
            )
        for name, (p, c, r) in layers.items():
            kw = {"draw_order": order[name]} if planar else {}
            rec.log(f"{base}/{name}", P(p, colors=c, radii=r, **kw), static=static)
        for name, values in qual.items():  # above the labels; the values ride along
            keep = (codes == LABEL_CLOSED) & np.isfinite(values)
            kw = {"draw_order": 3.5} if planar else {}
            top = qmax[name]  # one metric, one colour scale in the whole recording
            rec.log(
                f"{base}/{name}",
                P(
                    pos[keep],
                    colors=quality_colors(values[keep], top),
                    radii=np.full(int(keep.sum()), (0.5 if planar else 0.24) * spacing, np.float32),
                    **kw,
                ),
                rr.AnyValues(**{name: values[keep]}),
                static=static,
            )

    for s, k in enumerate(steps):
        step = draw.isel(orientation=int(k))
        codes = flat(labels(step), dims)
        dist = None
        if has_metric:
            dist = flat(distance_to_closure(step), dims).astype(float)
        qual = {name: flat(step[name], dims).astype(float) for name in quality}
        inside = None if margin_var is None else flat(step[margin_var], dims).astype(float)
        if n_or > 1:
            rec.set_time("orientation", sequence=s)
            rec.set_time("orientation_index", sequence=int(k))
        log_layers("workspace", codes, dist, qual, static=n_or == 1, inside=inside)
        if k == k_ref:
            ref_step_codes = codes
        del codes, dist, qual
    if reduction is not None:
        red_qual = {}
        for name in quality:  # total: the worst over the orientations; maximal: the best
            q = draw[name]
            q = q.min("orientation") if reduction == "total" else q.max("orientation")
            red_qual[name] = flat(q, dims).astype(float)  # within [0, qmax[name]]
        red_inside = None
        if margin_var is not None:
            red_inside = flat(crit.reduce_metric(draw[margin_var], reduction), dims).astype(float)
        log_layers(
            f"workspace/{reduction}",
            red_codes,
            red_metric,
            red_qual,
            static=True,
            inside=red_inside,
        )
    rec.reset_time()

    # the platform: at the reference position, at every orientation of the set
    closed = (red_codes if red_codes is not None else ref_step_codes) == LABEL_CLOSED
    if closed.any():
        c = pts[closed].mean(axis=0)
        i_ref = int(np.flatnonzero(closed)[np.argmin(np.linalg.norm(pts[closed] - c, axis=1))])
    else:
        i_ref = int(np.argmin(np.linalg.norm(pts - 0.5 * (lo + hi), axis=1)))
    p_ref = np.zeros(3)
    p_ref[: pts.shape[1]] = pts[i_ref]
    if dims == ["pose"]:
        ref_index = {"pose": i_ref}
    else:
        where = np.unravel_index(i_ref, [draw.sizes[d] for d in dims])
        ref_index = dict(zip(dims, where, strict=True))
    ref_codes = np.asarray(labels(draw.isel({d: int(v) for d, v in ref_index.items()})).values)
    ref_codes = ref_codes.reshape(n_or)[steps]
    cable_colors = label_colors(ref_codes, cable_palette(palette))
    texts = [
        orientation_text(rotations[k], planar)
        + (f"{' (reference)' if k == k_ref else ''} · step {s}/{n_or}" if n_or > 1 else "")
        + f": {names[int(ref_codes[s])]}"
        for s, k in enumerate(steps)
    ]
    log_platform(
        rec,
        robot,
        np.repeat(p_ref[None], n_or, axis=0),
        rotations[steps],
        planar,
        span,
        colors=cable_colors,
        timeline=timeline,
    )
    # the orientation of the step, as a label centred above the drawing (a label is centred
    # on its point: at a corner, half of it would leave the view)
    if planar:
        a2 = drawn_xy(np.asarray(robot.anchors, dtype=float).reshape(-1, 3), True)
        # above the top row's points (drawn half a grid step wide) and the anchors
        top = max(hi[1] + 0.5 * spacing, a2[:, 1].max())
        spot = np.array([0.5 * (min(lo[0], a2[:, 0].min()) + max(hi[0], a2[:, 0].max())),
                         top + 0.08 * span])  # fmt: skip
    else:  # above the anchor farthest from the camera: the free sky of the 3-D view
        spot = sky_corner(robot).copy()
        spot[2] += 0.72 * robot_span(robot, False)
    style = {"draw_order": 50.0} if planar else {}
    rec.log(
        "workspace/orientation",
        P.from_fields(radii=0.002 * span, colors=PLATFORM_COLOR, show_labels=True, **style),
        static=True,
    )
    if timeline:
        rec.send_columns(
            "workspace/orientation",
            indexes=timeline,
            columns=P.columns(positions=np.repeat(spot[None], n_or, axis=0), labels=texts),
        )
    else:
        rec.log("workspace/orientation", P(spot[None], labels=texts), static=True)
    reference = f"p = {vector(pts[i_ref], 'm')}" + (
        f", reference orientation {orientation_text(rotations[k_ref], planar)} "
        f"(step {k_ref} of the `orientation` timeline)"
        if n_or > 1
        else f", {orientation_text(rotations[0], planar)}"
    )

    # the refined boundary, once `cablespan shape` stored one (of the sweep's kind)
    shape_entity = None
    if log_stored_shape(rec, robot, ds):
        shape_entity = "/world/workspace_shape/" + ("boundary" if planar else "mesh")
    extra_world = log_obstacles(rec, robot, planar)
    if not planar and platform_shape(robot) is not None:
        extra_world.append("/world/platform/shape")
    smallest = _log_smallest_clearance(rec, robot, draw, dims, pts, planar, span, rotations)
    if smallest:
        extra_world.append("/workspace/clearance_min")

    # legend: a markdown document beside the views (never labelled points in the scene)
    rec.log(
        "legend",
        rr.TextDocument(
            legend_markdown(
                palette,
                names,
                crit,
                vmax if has_metric else None,
                qmax,
                planar,
                () if reduction is None else (reduction,),
                surface=bool(surfaces) or shape_entity is not None,
                inside_max=inside_max if margin_var is not None else None,
                smallest=smallest,
            ),
            media_type="text/markdown",
        ),
        static=True,
    )

    # statistics over the whole sweep (lazily, a store is read chunk by chunk), in step order
    lab_all = labels(ds)
    counts = {name: int((lab_all == code).sum()) for code, name in enumerate(names)}
    series = {
        "stats/closed_fraction": np.asarray((lab_all == LABEL_CLOSED).mean(dims).values, float),
        "stats/invalid_fraction": np.asarray((lab_all == LABEL_INVALID).mean(dims).values, float),
    }
    if "iterations" in ds:
        series["stats/mean_iterations"] = np.asarray(ds["iterations"].mean(dims).values, float)
    orient = _orientation_series(ds, n_or)
    for entity, values in {**series, **orient}.items():
        rec.log(entity, rr.SeriesLines(names=entity.split("/")[-1]), static=True)
        rec.send_columns(
            entity,
            indexes=index,
            columns=rr.Scalars.columns(scalars=values.reshape(n_or)[steps]),
        )
    result = sweep_summary(ds)
    closed_all = lab_all == LABEL_CLOSED
    quality_ranges = {}
    for name in quality:
        values = ds[name].where(closed_all)
        lo_q, hi_q = float(values.min()), float(values.max())
        if np.isfinite(lo_q) and np.isfinite(hi_q):
            quality_ranges[name] = (lo_q, hi_q)
    rec.log(
        "summary",
        rr.TextDocument(
            summary_markdown(
                robot,
                ds,
                result,
                quality_ranges,
                counts,
                stride,
                len(pts),
                n_pos,
                reference,
                [orientation_text(rotations[k], planar) for k in steps],
            ),
            media_type="text/markdown",
        ),
        static=True,
    )
    return sweep_blueprint(
        planar,
        reduction,
        has_metric,
        [e for e in series if e.endswith("_fraction")] if n_or > 1 else [],
        list(orient) if n_or > 1 else [],
        attachment_label_groups(robot, planar) is not None,
        has_body(robot, planar),
        None if planar else eye_on_robot(robot),
        quality,
        surfaces=surfaces,
        shape_entity=shape_entity,
        extra_world=extra_world,
        inside=margin_var is not None,
    )


def _log_smallest_clearance(rec, robot, draw, dims, pts, planar, span, rotations) -> str:
    """Static: a labelled marker ``workspace/clearance_min`` at the drawn position and
    orientation where the interference criterion's clearance is smallest (among valid poses),
    naming the pair; what the label says ("" when the sweep stores no clearance)."""
    name = next((v for v in draw.data_vars if v == "clearance" or v.endswith("_clearance")), None)
    if name is None or "orientation" not in draw[name].dims:
        return ""
    c = flat(draw[name], dims).astype(float)  # (N, O)
    finite = np.isfinite(c)
    if not finite.any():
        return ""
    i, k = np.unravel_index(int(np.argmin(np.where(finite, c, np.inf))), c.shape)
    where = np.zeros(3)
    where[: pts.shape[1]] = pts[i]
    pair = ""
    a_name, b_name = name.replace("clearance", "closest_a"), name.replace("clearance", "closest_b")
    if a_name in draw and b_name in draw:
        from ...criteria.interference import element_names

        a = int(flat(draw[a_name], dims)[i, k])
        b = int(flat(draw[b_name], dims)[i, k])
        elements = element_names(robot)
        if 0 <= a < len(elements) and 0 <= b < len(elements):
            pair = f" between {elements[a]} and {elements[b]}"
    n_or = c.shape[1]
    v = float(c[i, k])  # a negative clearance is an overlap: said as one, no "−0.3 m" gap
    what = f"smallest clearance {num(v)} m" if v >= 0 else f"deepest overlap {num(-v)} m"
    text = f"{what}{pair}" + (
        f", at {orientation_text(rotations[k], planar)} (step {k})" if n_or > 1 else ""
    )
    P = points_archetype(planar)
    rec.log(
        "workspace/clearance_min",
        P(
            [drawn_xy(where, planar)],
            radii=0.01 * span if planar else -8.0,
            colors=[[200, 40, 140]],
            labels=[text],
            show_labels=True,
            **({"draw_order": 60.0} if planar else {}),
        ),
        static=True,
    )
    return f"{text}, p = {vector(pts[i], 'm')}"


def _write_sweep(robot: Any, ds: Any, path: str | Path) -> list[Path]:
    return [write_sweep_recording(robot, ds, path)]


register_writer(
    "rerun",
    (".rrd",),
    _write_sweep,
    description="rerun recording of the sweep (open: rerun FILE)",
)
