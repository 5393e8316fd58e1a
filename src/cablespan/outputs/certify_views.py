"""A certificate's outputs: a rerun recording (``.rrd``) and a matplotlib figure.

The recording (:func:`write_certificate_recording`): the cable anchors as in the sweep
recording (``world/frame/``), the inside boxes green under ``certify/inside``, the undetermined
layer amber under ``certify/undetermined`` and the outside boxes grey under ``certify/outside``,
hidden by default (one click on their eye in the blueprint tree shows them), and a markdown
document ``certify/summary`` with the bracket and the counts. ``Boxes2D`` for a planar robot
(y up); for a spatial one ``Boxes3D`` (inside solid, outside wire edges), and the undetermined
layer as one dot per box centre (a thin shell around the inside boxes: as faces or wire edges it
hid them in the viewer). Written through a temporary file and
renamed into place (:class:`cablespan.outputs.rerun.recording.RecordingFile`).

The figure (:func:`certificate_figure`): a planar robot's boxes; for a spatial robot, the boxes
met by a few horizontal slices z = const, one panel a slice.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "COLORS",
    "certificate_figure",
    "write_certificate_figure",
    "write_certificate_recording",
]

#: label -> RGBA
COLORS = {
    "inside": (44, 160, 44, 255),
    "undetermined": (255, 176, 0, 255),
    "outside": (160, 160, 160, 255),
}


def _groups(cert) -> dict[str, np.ndarray]:
    return {"inside": cert.inside, "undetermined": cert.undetermined, "outside": cert.outside}


def write_certificate_recording(robot: Any, cert: Any, path: str | Path) -> Path:
    """Write ``cert`` (a :class:`cablespan.certify.Certificate`) as a recording at ``path``."""
    import rerun as rr
    import rerun.blueprint as rrb

    from .rerun.blueprint import eye_on_robot
    from .rerun.recording import RecordingFile
    from .rerun.robot import log_anchors, robot_span, y_up_2d

    path = Path(path)
    out = RecordingFile(path)
    try:
        rec = out.rec
        planar = len(cert.axes) == 2
        rec.send_recording_name(f"{cert.robot}: certified {cert.criterion} workspace")
        if planar:
            y_up_2d(rec, "world", "certify")
        else:
            rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        log_anchors(rec, robot, robot_span(robot, planar), planar)
        entities = []
        for name, boxes in _groups(cert).items():
            if not len(boxes):
                continue
            centres = ((boxes[:, 0] + boxes[:, 1]) / 2).astype(np.float32)
            halves = ((boxes[:, 1] - boxes[:, 0]) / 2).astype(np.float32)
            entity = f"/certify/{name}"
            entities.append(entity)
            if planar:
                arch = rr.Boxes2D(centers=centres, half_sizes=halves, colors=[COLORS[name]])
            elif name == "undetermined":  # a thin shell around the inside boxes: as faces or
                # wire edges it hid them, so each box is a dot at its centre (1.5 px)
                arch = rr.Points3D(centres, radii=[-1.5], colors=[COLORS[name]])
            else:
                arch = rr.Boxes3D(
                    centers=centres,
                    half_sizes=halves,
                    colors=[COLORS[name]],
                    fill_mode="solid" if name == "inside" else "majorwireframe",
                )
            rec.log(entity, arch, static=True)
        lo, hi = cert.bracket
        text = "\n".join(
            [
                f"# {cert.robot}: certified {cert.criterion}",
                "",
                f"{'area' if planar else 'volume'} in [{lo:.6g}, {hi:.6g}] {cert.unit} (proven)",
                "",
                "| boxes | colour | label |",
                "|---:|---|---|",
                f"| {len(cert.inside)} | green | inside (proven) |",
                f"| {len(cert.undetermined)} | amber{'' if planar else ' dots'} | undetermined |",
                f"| {len(cert.outside)} | grey, hidden | outside (proven) |",
            ]
        )
        rec.log("certify/summary", rr.TextDocument(text, media_type=rr.MediaType.MARKDOWN),
                static=True)  # fmt: skip
        Space = rrb.Spatial2DView if planar else rrb.Spatial3DView
        contents = ["/world/frame/anchors", "/world/frame/anchor_labels", *entities]
        blueprint = rrb.Blueprint(
            rrb.Horizontal(
                Space(
                    name="certificate",
                    origin="/",
                    contents=[f"+ {e}" for e in contents],
                    overrides={"/certify/outside": rrb.EntityBehavior(visible=False)},
                    **({} if planar else {"eye_controls": eye_on_robot(robot)}),
                ),
                rrb.TextDocumentView(
                    name="summary", origin="/certify/summary", contents=["+ /certify/summary"]
                ),
                column_shares=[3, 1],
            ),
            rrb.TimePanel(state="hidden"),
            rrb.SelectionPanel(state="collapsed"),
            collapse_panels=False,
        )
    except BaseException as exc:
        out.abort(exc)
        raise
    return out.close(blueprint)


def certificate_figure(cert: Any, robot: Any = None, slices: int = 3, ax=None):
    """The boxes (planar) or horizontal slices of them (spatial); returns the figure."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    planar = len(cert.axes) == 2
    if planar:
        zs = [None]
    else:
        z0, z1 = cert.bounds[2]
        zs = list(z0 + (z1 - z0) * (np.arange(slices) + 0.5) / slices)
    spans = cert.bounds[:2, 1] - cert.bounds[:2, 0]
    ratio = float(spans[1] / spans[0]) if spans[0] > 0 else 1.0
    stretch = ratio < 0.25  # a sliver: drawn to scale it is a line; y stretched, and said so
    if ax is None:
        height = 5.0 * float(np.clip(ratio, 0.25, 1.2)) + 1.6
        fig, axes = plt.subplots(
            1, len(zs), figsize=(5 * len(zs) + 1, height), squeeze=False, layout="constrained"
        )
        axes = axes[0]
    else:
        fig, axes = ax.figure, [ax]
    for a, z in zip(axes, zs, strict=False):
        for name, boxes in _groups(cert).items():
            if name == "outside" or not len(boxes):
                continue
            if z is not None:
                boxes = boxes[(boxes[:, 0, 2] <= z) & (boxes[:, 1, 2] >= z)]
            rects = [
                Rectangle((b[0, 0], b[0, 1]), b[1, 0] - b[0, 0], b[1, 1] - b[0, 1]) for b in boxes
            ]
            color = np.array(COLORS[name]) / 255.0
            a.add_collection(
                PatchCollection(
                    rects,
                    facecolor=color,
                    edgecolor=color * 0.8,
                    linewidth=0.2,
                    label=f"{name} ({len(boxes)})",
                )
            )
        if robot is not None:
            A = np.asarray(robot.anchors)
            a.plot(A[:, 0], A[:, 1], "k^", ms=5, label="anchors")
        a.set_xlim(*cert.bounds[0])
        a.set_ylim(*cert.bounds[1])
        a.set_aspect("auto" if stretch else "equal")
        a.set_xlabel("x [m]")
        a.set_ylabel("y [m], stretched" if stretch else "y [m]")
        if z is not None:
            a.set_title(f"z = {z:.3g} m", fontsize=9)
    lo, hi = cert.bracket
    what = "area" if planar else "volume"
    unit = str(cert.unit)
    fig.suptitle(
        f"{cert.robot}: certified {cert.criterion}; {what} in [{lo:.5g}, {hi:.5g}] {unit} (proven)",
        fontsize=10,
    )
    handles, labels = axes[0].get_legend_handles_labels()
    if handles and ax is None:  # below the panels, never over the boxes
        fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), fontsize=8,
                   frameon=False)  # fmt: skip
    elif handles:  # a caller's axes: its own legend
        axes[0].legend(fontsize=7)
    return fig


def write_certificate_figure(cert: Any, path: str | Path, robot: Any = None) -> Path:
    """Save :func:`certificate_figure` to ``path`` (PNG, SVG, PDF by the suffix)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..errors import OutputError

    path = Path(path)
    fig = certificate_figure(cert, robot)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    try:
        fig.savefig(tmp, dpi=150)
        tmp.replace(path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{path}: cannot write the figure ({exc.strerror or exc})") from None
    finally:
        plt.close(fig)
    return path
