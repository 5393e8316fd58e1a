"""Reading ``.rrd`` recordings back with rerun's own reader (shared by the recording tests)."""

from __future__ import annotations

import numpy as np
import rerun.chunk as rc


def read_rrd(path):
    """entity path -> list of (is_static, record batch) from rerun's RRD reader."""
    out: dict[str, list] = {}
    for chunk in rc.RrdReader(path).stream():
        out.setdefault(chunk.entity_path, []).append((chunk.is_static, chunk.to_record_batch()))
    return out


def column(entries, name, static):
    """All rows of component column ``name`` of an entity's static or temporal chunks."""
    rows = []
    for is_static, rb in entries:
        if is_static == static and name in rb.schema.names:
            rows.extend(rb.column(name).to_pylist())
    return rows


def unpack_rgba(values):
    v = np.asarray(values, dtype=np.uint32)
    return np.stack([(v >> 24) & 255, (v >> 16) & 255, (v >> 8) & 255, v & 255], axis=-1)
