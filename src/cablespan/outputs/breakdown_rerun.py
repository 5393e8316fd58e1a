"""Where a combined workspace differs from its first criterion: a rerun recording (``.rrd``).

The same four codes as :mod:`cablespan.outputs.breakdown` (invalid, the first criterion fails,
the first holds but a later one fails, all hold), one point per position in the criterion's
breakdown colours, under ``workspace/breakdown/<code name>`` (one entity per code, so each can be
toggled in the viewer), with the counts as a markdown document ``breakdown``. Static: nothing
varies. The writer is ``breakdown_rerun``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr

from ..errors import OutputError
from ..results.views import grid_spacing
from .breakdown import breakdown_codes
from .registry import register_writer

__all__ = ["write_breakdown_recording"]


def _entity(name: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in name).strip("_")


def write_breakdown_recording(robot: Any, ds: Any, path: str | Path) -> list[Path]:
    """Write the breakdown of a combined criterion's dataset to ``path`` (``.rrd``)."""
    path = Path(path)
    P, codes, crit = breakdown_codes(ds)
    planar = P.shape[1] == 2
    radius = 0.3 * grid_spacing(ds, P)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        rec = rr.RecordingStream("cablespan", recording_id=None)
        rec.set_log_time_enabled(False)
        rec.set_log_tick_enabled(False)
        rec.save(path)
    except (OSError, RuntimeError) as exc:
        raise OutputError(f"{path}: cannot write the recording: {exc}") from None
    name = getattr(robot, "name", None) or ds.attrs.get("robot_name", "robot")
    rec.send_recording_name(f"{name}: {crit.title} (breakdown)")
    if not planar:
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    points = rr.Points2D if planar else rr.Points3D
    lines = [f"# {name}: {crit.title}", "", "| poses | label |", "|---:|---|"]
    for k, label in enumerate(crit.breakdown_labels):
        on = codes == k
        lines.append(f"| {int(on.sum())} | {label.name} |")
        if on.any():
            rec.log(
                f"workspace/breakdown/{_entity(label.name)}",
                points(P[on].astype(np.float32), colors=[label.color], radii=radius),
                static=True,
            )
    rec.log(
        "breakdown",
        rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN),
        static=True,
    )
    rec.flush()
    rec.disconnect()
    if not path.is_file():
        raise OutputError(f"{path}: the recording was not written")
    return [path]


register_writer(
    "breakdown_rerun",
    (),  # by name only: the figures and rerun writers own the extensions
    write_breakdown_recording,
    description="a combined criterion's breakdown: where the criteria differ (rerun)",
)
