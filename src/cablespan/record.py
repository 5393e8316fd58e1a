"""Old import path ``cablespan.record``: the rerun writer and the views it used to hold.

The recordings are :mod:`cablespan.outputs.rerun`; the backend-neutral views of a results dataset
(labels, reductions, :class:`SweepView`, the reference pose) are :mod:`cablespan.results.views`.
"""

from .outputs.rerun import (
    APPLICATION_ID,
    BATCH_POINTS,
    write_sweep_recording,
    write_trajectory_recording,
)
from .results.views import (
    LABEL_CLOSED,
    LABEL_COLORS,
    LABEL_INVALID,
    LABEL_NAMES,
    LABEL_OPEN,
    SweepView,
    distance_colors,
    distance_to_closure,
    label_colors,
    labels,
    platform_points,
    reduce_orientations,
    reduction_kind,
    reference_pose,
    rotation_of,
    sweep_positions,
    sweep_title,
    sweep_view,
)

__all__ = [
    "APPLICATION_ID",
    "BATCH_POINTS",
    "LABEL_CLOSED",
    "LABEL_COLORS",
    "LABEL_INVALID",
    "LABEL_NAMES",
    "LABEL_OPEN",
    "SweepView",
    "distance_colors",
    "distance_to_closure",
    "label_colors",
    "labels",
    "platform_points",
    "reduce_orientations",
    "reduction_kind",
    "reference_pose",
    "rotation_of",
    "sweep_positions",
    "sweep_title",
    "sweep_view",
    "write_sweep_recording",
    "write_trajectory_recording",
]
