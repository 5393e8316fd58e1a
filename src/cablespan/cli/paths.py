"""Outputs never overwrite inputs or each other: the one check every subcommand makes first.

Each subcommand names its inputs (robot file, poses file, the store being plotted…) and its
outputs (results store, ``.rrd``, figure files…) and calls :func:`check_outputs` before any
work. Two paths are the same file when they resolve to the same path (symbolic links followed)
or, where both exist, when :func:`os.path.samefile` says so (hard links, bind mounts). An output
*directory* that is created or replaced whole (a results store) must also not contain an input or
another output. fsspec URLs other than ``file://`` are not compared (they name no local file).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ..errors import ArgumentError

__all__ = ["FIGURE_KINDS", "Output", "check_outputs", "figure_files"]

#: The figures a sweep may write, ``<prefix>_<kind>.<fmt>`` (:mod:`cablespan.outputs.figures`,
#: the metric maps of :mod:`cablespan.outputs.metric_maps`, a combination's breakdown).
FIGURE_KINDS = (
    "workspace",
    "slices",
    "orientations",
    "distance",
    "margin",
    "poses",
    "orientation_workspace",
    "tension_factor",
    "breakdown",
)


@dataclass(frozen=True)
class Output:
    """An output path: ``label`` (the flag, e.g. ``--rrd``), the path, and whether it is a
    directory replaced or written into as a whole (a results store)."""

    label: str
    path: str | os.PathLike | None
    tree: bool = False


def figure_files(directory, prefix: str, fmt: str) -> list[Path]:
    """The figure files a sweep can write into ``directory``."""
    return [Path(directory) / f"{prefix}_{kind}.{fmt}" for kind in FIGURE_KINDS]


def _local(path) -> Path | None:
    if path is None:
        return None
    text = os.fspath(path)
    if "://" in text:
        if not text.startswith("file://"):
            return None  # an object store: no local file to collide with
        text = text[len("file://") :]
    return Path(text).expanduser().absolute()


def _same(a: Path, b: Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return False


def _inside(path: Path, tree: Path) -> bool:
    """Whether ``path`` lies inside the directory ``tree`` (after resolving both)."""
    p, t = path.resolve(), tree.resolve()
    if p == t or t not in p.parents:
        # a hard-linked or bind-mounted copy of the tree is not looked for: samefile on the
        # ancestors of an existing path covers the bind mount
        if path.exists() and tree.exists():
            return any(_same(a, tree) for a in path.resolve().parents)
        return False
    return True


def check_outputs(inputs: dict[str, object], outputs: Iterable[Output]) -> None:
    """Refuse, in one line, an output path that is an input, another output, or inside either.

    Parameters
    ----------
    inputs : dict
        Label (``"robot file"``, ``"--poses"``, ``"STORE"``) -> path, or None (not given).
    outputs : iterable of Output
        The paths this command writes; None paths are skipped.

    Raises
    ------
    ArgumentError
        ``--rrd robots/x.toml: is the robot file; an output never overwrites an input …``.
    """
    ins = [(label, _local(p), p) for label, p in inputs.items() if _local(p) is not None]
    outs = [(o, _local(o.path)) for o in outputs if _local(o.path) is not None]
    hint = "choose another path"
    for o, op in outs:
        for label, ip, raw in ins:
            if _same(op, ip):
                raise ArgumentError(
                    o.label,
                    f"{o.path} is the {label} ({raw}); an output never overwrites an input: {hint}",
                )
            if o.tree and _inside(ip, op):
                raise ArgumentError(
                    o.label,
                    f"{o.path} contains the {label} ({raw}), which writing it could destroy: "
                    f"{hint}",
                )
            if _inside(op, ip):
                raise ArgumentError(o.label, f"{o.path} lies inside the {label} ({raw}): {hint}")
    for k, (a, ap) in enumerate(outs):
        for b, bp in outs[k + 1 :]:
            if _same(ap, bp):
                raise ArgumentError(
                    b.label,
                    f"{b.path} is also the {a.label} output; each output needs its own path",
                )
            for x, xp, y, yp in ((a, ap, b, bp), (b, bp, a, ap)):
                if x.tree and _inside(yp, xp):
                    raise ArgumentError(
                        y.label, f"{y.path} lies inside the {x.label} output ({x.path}): {hint}"
                    )
