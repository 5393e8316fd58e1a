"""One writer per results store: an exclusive lock that dies with its process.

A local store holds a lock file, :data:`LOCK_NAME`, at its root. A writer (a sweep creating or
resuming the store; on a Dask cluster the *client*, whose workers write only the chunks it hands
out) takes ``fcntl.flock(LOCK_EX)`` on it for the whole run. The kernel drops the lock when the
process ends, however it ends (exit, Ctrl-C, SIGKILL), so a lock is never stale. A second writer
fails at once (non-blocking) with one line naming the holder: the lock file carries the holder's
pid, host and start time while it is held, and is emptied on release (so a finished store's bytes
do not depend on who wrote it).

A new store is built in a temporary directory beside the target that holds its own lock file,
taken before anything else is written there; the directory is then renamed into place, lock
included (a lock belongs to the file, not to its path). :func:`is_stale` tells a leftover
temporary directory of a killed creation (its lock is free) from one being built right now.

``flock`` works on local filesystems and on NFS (Linux ≥ 2.6.12 emulates it with POSIX locks).
Object stores (``s3://``…, issue 21) have no such lock: :func:`acquire` returns a lock that holds
nothing for a URL; an object-store variant goes behind the same function.
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import fcntl
import json
import os
import socket
import time
from pathlib import Path

from ..errors import OutputError

__all__ = ["LOCK_NAME", "StoreLock", "StoreLockedError", "acquire", "holder", "is_stale"]

#: The lock file at the root of a local store (and of a store being created).
LOCK_NAME = ".lock"

#: A leftover directory without a lock file is left alone for this long (s): its creator may be
#: between ``mkdir`` and creating the lock file.
_NO_LOCK_GRACE = 600.0


class StoreLockedError(OutputError):
    """Another process is writing the store (it holds the store's lock)."""


class StoreLock:
    """A held store lock (or, for a URL, a placeholder holding nothing); :meth:`release` drops it.

    Attributes
    ----------
    path : Path or str
        The directory (or URL) whose lock this is.
    """

    def __init__(self, path: Path | str, fd: int | None):
        self.path = path
        self._fd = fd

    @property
    def held(self) -> bool:
        return self._fd is not None

    def same_file(self, lock_file: Path) -> bool:
        """Whether ``lock_file`` is still the very file this lock holds (not replaced)."""
        if self._fd is None:
            return True
        try:
            a, b = os.fstat(self._fd), os.stat(lock_file)
        except OSError:
            return False
        return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)

    def release(self) -> None:
        """Empty the lock file and drop the lock (idempotent)."""
        fd, self._fd = self._fd, None
        if fd is None:
            return
        with contextlib.suppress(OSError):
            os.ftruncate(fd, 0)
        with contextlib.suppress(OSError):
            os.close(fd)  # closing the last descriptor drops the flock

    def __enter__(self) -> StoreLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    def __getstate__(self):  # a lock never travels (e.g. to a Dask worker)
        return {"path": self.path, "_fd": None}


def _info() -> str:
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "started": now})


def holder(lock_file: Path) -> str:
    """Who holds the lock, as written in the lock file ("pid 12 on host h since …")."""
    try:
        info = json.loads(Path(lock_file).read_text(encoding="utf-8"))
        return f"pid {int(info['pid'])} on {info['host']}, started {info['started']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "a process that has not said who it is yet"


def acquire(path: Path | str, *, create: bool = True) -> StoreLock:
    """Take the exclusive lock of the store directory ``path`` without waiting.

    Parameters
    ----------
    path : Path, or an fsspec URL (str with ``://``)
        A URL gets a :class:`StoreLock` that holds nothing (no locking for object stores yet).
    create : bool
        Create the lock file if it is missing (a store written before locks existed has none).

    Raises
    ------
    StoreLockedError
        Another process holds it: the message names that process.
    OutputError
        The lock file cannot be opened.
    """
    if isinstance(path, str) and "://" in path:
        # fsspec URLs: object stores have no flock; an object-store lease (issue 21) goes here.
        # file:// URLs are local too, but share this path for now: they are not locked.
        return StoreLock(path, None)
    path = Path(path)
    lock_file = path / LOCK_NAME
    flags = os.O_RDWR | (os.O_CREAT if create else 0)
    try:
        fd = os.open(lock_file, flags | getattr(os, "O_CLOEXEC", 0), 0o644)
    except OSError as exc:
        raise OutputError(
            f"{path}: cannot open its lock file ({exc.strerror or exc.__class__.__name__})"
        ) from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            raise StoreLockedError(
                f"{path}: is being written by another cablespan process ({holder(lock_file)}); "
                "wait for it to finish, or stop it and run the command again"
            ) from None
        raise OutputError(f"{path}: cannot lock ({exc.strerror or exc})") from None
    with contextlib.suppress(OSError):
        os.ftruncate(fd, 0)
        os.pwrite(fd, _info().encode(), 0)
    return StoreLock(path, fd)


def is_stale(directory: Path) -> bool:
    """Whether a leftover directory of a store creation (or replacement) is safe to delete.

    True when its lock file is free (its creator has died: a held lock dies with its process),
    or when it has no lock file and has not changed for a while (a creator killed between
    ``mkdir`` and the lock file). A directory being built right now is never stale.
    """
    lock_file = directory / LOCK_NAME
    try:
        fd = os.open(lock_file, os.O_RDWR | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        try:
            return time.time() - directory.stat().st_mtime > _NO_LOCK_GRACE
        except OSError:
            return False
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    finally:
        os.close(fd)
    return True
