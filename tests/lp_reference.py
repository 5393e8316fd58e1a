"""The LP truth of the tests: :mod:`cablespan.testing.lp` (shared with ``scripts/``)."""

from cablespan.testing.lp import lp_closed, lp_feasible, separation_depth, tension_factor

__all__ = ["lp_closed", "lp_feasible", "separation_depth", "tension_factor"]
