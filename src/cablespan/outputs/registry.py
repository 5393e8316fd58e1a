"""The writer registry: output formats plug in by name, as meshio's formats do.

Each output module registers its sweep writer when it is imported
(:func:`register_writer`); the command line and any caller write by name (:func:`write`) or by
file extension (:func:`writer_for`) without knowing the module. A new output format is a new
module in :mod:`cablespan.outputs` that calls :func:`register_writer`, plus one import line in
``outputs/__init__.py``.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import OutputError

__all__ = [
    "SweepWriter",
    "atomic_output",
    "register_writer",
    "write",
    "writer",
    "writer_for",
    "writers",
]


@dataclass(frozen=True)
class SweepWriter:
    """One output format of a sweep.

    Attributes
    ----------
    name : str
        Registry name (``"rerun"``, ``"figures"``).
    extensions : tuple of str
        File extensions it writes (``(".rrd",)``).
    write : callable
        ``write(robot, ds, path, **options) -> list of Path``.
    target : {"file", "directory"}
        What ``path`` names.
    description : str
    """

    name: str
    extensions: tuple[str, ...]
    write: Callable[..., list[Path]]
    target: str = "file"
    description: str = ""


_WRITERS: dict[str, SweepWriter] = {}


def register_writer(
    name: str,
    extensions: tuple[str, ...],
    write: Callable[..., list[Path]],
    *,
    target: str = "file",
    description: str = "",
) -> SweepWriter:
    """Register (or replace) the sweep writer ``name``."""
    if target not in ("file", "directory"):
        raise ValueError(f"target: expected 'file' or 'directory', got {target!r}")
    entry = SweepWriter(name, tuple(extensions), write, target, description)
    _WRITERS[name] = entry
    return entry


def writers() -> tuple[str, ...]:
    """Names of the registered writers."""
    return tuple(_WRITERS)


def writer(name: str) -> SweepWriter:
    """The writer registered as ``name``."""
    try:
        return _WRITERS[name]
    except KeyError:
        raise ValueError(
            f"writer: expected one of {', '.join(sorted(_WRITERS))}, got {name!r}"
        ) from None


def writer_for(path: str | Path) -> SweepWriter:
    """The file writer whose extensions include ``path``'s."""
    ext = Path(path).suffix.lower()
    for entry in _WRITERS.values():
        if entry.target == "file" and ext in entry.extensions:
            return entry
    raise ValueError(f"{path}: no writer for extension {ext!r}")


def write(name: str, robot: Any, ds: Any, path: str | Path, **options: Any) -> list[Path]:
    """Write a sweep with the writer ``name``; the paths written."""
    return list(writer(name).write(robot, ds, path, **options))


@contextlib.contextmanager
def atomic_output(path: str | Path, what: str = "output") -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` when the block ends.

    The temporary file (``.NAME.tmp-XXXXXXXX.EXT`` in ``path``'s directory, so the rename is
    atomic on one filesystem) is removed when the block raises anything, a ``KeyboardInterrupt``
    included: ``path`` is either the complete new file or what it was before, never a part. An
    ``OSError`` (disk full, permissions...) becomes one :class:`~cablespan.errors.OutputError`
    line naming ``path``; ``what`` says what was being written (``"recording"``, ``"figure"``).
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        prefix = f".{path.stem}.tmp-"
        fd, name = tempfile.mkstemp(prefix=prefix, suffix=path.suffix, dir=path.parent)
        os.close(fd)
        umask = os.umask(0o022)
        os.umask(umask)
        os.chmod(name, 0o666 & ~umask)  # mkstemp's 0600 is for secrets; outputs are shared
    except OSError as exc:
        raise OutputError(f"{path}: cannot write the {what}: {exc.strerror or exc}") from None
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        _unlink(tmp)
        raise OutputError(f"{path}: cannot write the {what}: {exc.strerror or exc}") from None
    except BaseException:
        _unlink(tmp)
        raise


def _unlink(path: Path) -> None:
    with contextlib.suppress(OSError):
        path.unlink()
