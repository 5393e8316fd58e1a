"""Pose sets: position grids and lists, orientation sets, and the CSV reader they share.

:class:`PositionGrid` owns a grid's axes, count and spacing (the one place they are derived);
:class:`PositionList` is any list of positions; :class:`Orientations` an orientation set of a
planar (θ) or spatial (rotation matrices) robot. A new pose set is a new class here with the same
``dims``, ``shape``, ``size``, ``block(slices)`` and ``describe()``.
"""

from .sets import *  # noqa: F403 (the package exports its one module's names)
from .sets import __all__ as __all__
