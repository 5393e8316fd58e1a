"""Pose sets: position grids and lists, orientation sets, and the CSV reader they share.

:class:`PositionGrid` owns a grid's axes, count and spacing (the one place they are derived);
:class:`PositionList` is any list of positions; :class:`Orientations` an orientation set of a
planar (θ) or spatial (rotation matrices) robot. A new pose set is a new class here with the same
``dims``, ``shape``, ``size``, ``block(slices)`` and ``describe()``.
"""

from .sets import (
    MAX_GRID_POINTS,
    MAX_LENGTH,
    MOTIONS,
    Orientations,
    PositionGrid,
    PositionList,
    csv_numbers,
    grid_counts,
    position_dim,
    read_csv_lines,
)

__all__ = [
    "MAX_GRID_POINTS",
    "MAX_LENGTH",
    "MOTIONS",
    "Orientations",
    "PositionGrid",
    "PositionList",
    "csv_numbers",
    "grid_counts",
    "position_dim",
    "read_csv_lines",
]
