"""The colour ramps shared by the rerun recordings and the matplotlib figures (no rerun, no
matplotlib here: both output modules import it, and neither imports the other).

Two ramps, chosen so that a closed pose never looks like an open one:

* :data:`METRIC_RAMP` colours how far an *open* pose is from closure (the criterion's metric,
  :func:`cablespan.results.views.distance_to_closure`): vivid orange just outside the workspace,
  through mauve, to a neutral grey far from it. No green (the closed label), no bright end that
  would outshine the workspace, mid-luminance so it reads on light and dark backgrounds.
* :data:`QUALITY_RAMP` colours how *robustly* a closed pose is closed (the quality metrics of
  :mod:`cablespan.criteria.metrics`: tension factor, closure margin): yellow-green where barely
  closed, through the closed label's green, to blue where deep inside. It shares no colour with
  :data:`METRIC_RAMP`.

Each ramp is a list of RGB anchors evenly spaced over its scale, interpolated linearly in sRGB
(:func:`cablespan.results.views.ramp_colors`, re-exported here); the figures build a matplotlib
colormap from the same anchors.
"""

from __future__ import annotations

import numpy as np

from ..criteria import METRICS
from ..results.views import ramp_colors

__all__ = [
    "METRIC_RAMP",
    "QUALITY_RAMP",
    "QUALITY_TITLES",
    "metric_colors",
    "quality_colors",
    "ramp_colors",
    "stored_metrics",
]

#: Distance to closure of open poses: RGB anchors at 0, 0.5, 1 of the scale.
METRIC_RAMP = np.array([[235, 90, 10], [196, 110, 150], [150, 150, 165]], dtype=float)

#: Quality of closed poses (tension factor, closure margin): RGB anchors at 0, 0.5, 1.
QUALITY_RAMP = np.array([[160, 190, 20], [44, 160, 44], [30, 100, 200]], dtype=float)


def metric_colors(values: np.ndarray, vmax: float) -> np.ndarray:
    """RGBA ``uint8`` colours of distances to closure on :data:`METRIC_RAMP` over ``[0, vmax]``."""
    return ramp_colors(values, 0.0, vmax, METRIC_RAMP)


def quality_colors(values: np.ndarray, vmax: float) -> np.ndarray:
    """RGBA ``uint8`` colours of quality metrics on :data:`QUALITY_RAMP` over ``[0, vmax]``."""
    return ramp_colors(values, 0.0, vmax, QUALITY_RAMP)


#: How the quality metrics are named in legends and colour bars.
QUALITY_TITLES = {"tension_factor": "tension factor", "closure_margin": "closure margin"}


def stored_metrics(ds) -> list[str]:
    """The quality metrics (:data:`cablespan.criteria.METRICS`) a sweep dataset stores, in store
    order: a sweep run with ``--metrics`` or ``--min-tension-factor``. Another criterion's
    variable of the same name is not one: its ``long_name`` differs."""
    return [
        n
        for n in METRICS
        if n in ds.data_vars and ds[n].attrs.get("long_name") == METRICS[n].attrs.get("long_name")
    ]
