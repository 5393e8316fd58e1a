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

Stores at fsspec URLs: a lease object
-------------------------------------
An object store has no ``flock`` and nothing dies with a process, so a store at a URL
(``s3://…``, ``file://…``) is locked by a *lease*: the object ``<store>/.lock``, holding JSON
``{"token", "pid", "host", "started", "renewed"}`` (:class:`LeaseLock`, :func:`acquire_lease`).

* Taking it is one conditional put that succeeds only if no such object exists (S3's
  ``If-None-Match: *``, which AWS S3 and moto honour; ``O_EXCL`` for ``file://``). Of two
  writers racing, exactly one gets it; the other reads who holds it and fails in one line.
* The holder renews it (rewrites ``renewed``) every :data:`LEASE_SECONDS` / 4 from a daemon
  thread, and deletes it when the run ends (if it still holds its own token).
* A lease is *stale*, and is taken over, when its ``renewed`` time is older than
  :data:`LEASE_SECONDS`, or at once when its holder ran on this host (same host name) and that
  pid is gone (a client killed with SIGKILL, resumed on the same machine). On S3 the takeover is
  a compare-and-swap on the stale lease's ETag (``If-Match``), so of two writers taking over the
  same dead lease only one succeeds.

Limits (why this is weaker than ``flock``):

* A writer killed on another host blocks the store for up to :data:`LEASE_SECONDS` (its
  lease has to expire first); the error line says so.
* Expiry compares the holder's clock (``renewed``) with the reader's: clocks must agree to well
  within :data:`LEASE_SECONDS` (NTP does).
* A holder that cannot renew for :data:`LEASE_SECONDS` (a process stopped, a network cut) may
  have its lease taken over while it still runs; it notices at its next renewal
  (:attr:`LeaseLock.lost`) and the run fails at its end instead of marking the store complete.
  Its workers meanwhile write the same bytes into the same chunks (chunks are idempotent).
* Protocols other than S3 and ``file://`` get fsspec's generic "create" (a check, then a write),
  which does not exclude a writer racing in the same instant; takeover on them is a delete, then
  a create.
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import fcntl
import json
import os
import socket
import threading
import time
import uuid
from pathlib import Path

from ..errors import OutputError

__all__ = [
    "LEASE_SECONDS",
    "LOCK_NAME",
    "LeaseLock",
    "StoreLock",
    "StoreLockedError",
    "acquire",
    "acquire_lease",
    "holder",
    "is_stale",
]

#: The lock file at the root of a local store (and of a store being created).
LOCK_NAME = ".lock"

#: A leftover directory without a lock file is left alone for this long (s): its creator may be
#: between ``mkdir`` and creating the lock file.
_NO_LOCK_GRACE = 600.0

#: A lease (the lock of a store at a URL) not renewed for this long (s) is expired; its holder
#: renews it every quarter of this.
LEASE_SECONDS = 60.0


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
        A URL gets a :class:`StoreLock` that holds nothing: the lock of a store at a URL is
        its lease, taken with :func:`acquire_lease` by :mod:`cablespan.results.store`.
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
        return StoreLock(path, None)  # a URL store's lock is its lease (acquire_lease)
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


# ---- stores at fsspec URLs: a lease object ----
def _utc_now() -> str:
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")


class _S3Objects:
    """The lease's four operations on S3: conditional create, read with ETag, compare-and-swap."""

    def __init__(self, fs):
        self.fs = fs

    def create(self, key: str, data: bytes) -> bool:
        try:
            self.fs.pipe_file(key, data, mode="create")  # If-None-Match: *
        except FileExistsError:  # 412 Precondition Failed: someone holds it
            return False
        return True

    def read(self, key: str) -> tuple[bytes, str | None] | None:
        try:
            etag = self.fs.info(key, refresh=True).get("ETag")
            return self.fs.cat_file(key), etag
        except FileNotFoundError:
            return None

    def swap(self, key: str, data: bytes, etag: str | None) -> bool:
        try:
            self.fs.pipe_file(key, data, IfMatch=etag)  # replaced only if still that version
        except (FileNotFoundError, FileExistsError):
            return False
        except OSError as exc:
            if exc.errno == errno.EINVAL:  # s3fs' mapping of 412 Precondition Failed
                return False
            raise
        return True

    def delete(self, key: str) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.fs.rm_file(key)


class _LocalObjects:
    """``file://``: an exclusive create is a hard link of a complete file (fails if one exists)."""

    def __init__(self, fs):
        self.fs = fs

    def _aside(self, key: str, data: bytes) -> str:
        Path(key).parent.mkdir(parents=True, exist_ok=True)
        tmp = f"{key}.{uuid.uuid4().hex[:8]}"
        Path(tmp).write_bytes(data)
        return tmp

    def create(self, key: str, data: bytes) -> bool:
        tmp = self._aside(key, data)
        try:
            os.link(tmp, key)
        except FileExistsError:
            return False
        finally:
            os.unlink(tmp)
        return True

    def read(self, key: str) -> tuple[bytes, str | None] | None:
        try:
            st = os.stat(key)
            return Path(key).read_bytes(), f"{st.st_ino}:{st.st_mtime_ns}"
        except FileNotFoundError:
            return None

    def swap(self, key: str, data: bytes, etag: str | None) -> bool:
        got = self.read(key)
        if got is None or got[1] != etag:
            return False
        os.replace(self._aside(key, data), key)
        return True

    def delete(self, key: str) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(key)


class _GenericObjects(_S3Objects):
    """Other protocols: fsspec's "create" (check, then write); a swap is a delete and a create."""

    def read(self, key: str) -> tuple[bytes, str | None] | None:
        try:
            return self.fs.cat_file(key), None
        except FileNotFoundError:
            return None

    def swap(self, key: str, data: bytes, etag: str | None) -> bool:
        self.delete(key)
        return self.create(key, data)


def _objects(fs):
    protocols = fs.protocol if isinstance(fs.protocol, tuple | list) else (fs.protocol,)
    if "s3" in protocols:
        return _S3Objects(fs)
    if "file" in protocols or "local" in protocols:
        return _LocalObjects(fs)
    return _GenericObjects(fs)


def _parse_lease(raw: bytes) -> dict | None:
    try:
        info = json.loads(raw)
        int(info["pid"]), str(info["host"]), float(info["renewed"]), str(info["token"])
    except (ValueError, KeyError, TypeError):
        return None
    return info


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # EPERM: it exists, owned by someone else
        return True
    return True


def _lease_stale(info: dict | None) -> bool:
    """Whether a lease may be taken over: expired, or its holder is a dead process on this host."""
    if info is None:  # not a lease cablespan wrote whole (leases are written in one put)
        return True
    if info["host"] == socket.gethostname() and not _pid_alive(int(info["pid"])):
        return True
    return time.time() - float(info["renewed"]) > LEASE_SECONDS


def _lease_holder(info: dict) -> str:
    age = max(0.0, time.time() - float(info["renewed"]))
    return (
        f"pid {int(info['pid'])} on {info['host']}, started {info.get('started', '?')}, "
        f"lease renewed {age:.0f} s ago"
    )


class LeaseLock(StoreLock):
    """The held lease of a store at a URL: renewed from a daemon thread until :meth:`release`.

    Attributes
    ----------
    path : str
        The store's URL.
    token : str
        This writer's unique run token (in the lease object, and in the root attributes of a
        store this writer is creating, see :mod:`cablespan.results.store`).
    lost : bool
        The lease was found taken over by another writer at a renewal.
    """

    def __init__(self, path: str, key: str, token: str, started: str, objects):
        super().__init__(path, None)
        self.key, self.token, self.started = key, token, started
        self.lost = False
        self._objects = objects
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def body(self) -> bytes:
        info = {"token": self.token, "pid": os.getpid(), "host": socket.gethostname()}
        info.update(started=self.started, renewed=time.time())
        return json.dumps(info).encode()

    @property
    def held(self) -> bool:
        return self._thread is not None and not self.lost

    def same_file(self, lock_file: Path) -> bool:
        return True

    def _start(self) -> None:
        self._thread = threading.Thread(target=self._renew_loop, name="cablespan-lease")
        self._thread.daemon = True
        self._thread.start()

    def renew(self) -> bool:
        """Rewrite the lease's ``renewed`` time if it is still this writer's; False if lost."""
        got = self._objects.read(self.key)
        info = None if got is None else _parse_lease(got[0])
        if info is None or info["token"] != self.token:
            self.lost = True
            return False
        if not self._objects.swap(self.key, self.body(), got[1]):
            self.lost = True
            return False
        return True

    def _renew_loop(self) -> None:
        while not self._stop.wait(LEASE_SECONDS / 4):
            try:
                if not self.renew():
                    return
            except Exception:  # a network blip: the next renewal tries again
                continue

    def release(self) -> None:
        """Stop renewing, and delete the lease object if it is still this writer's."""
        thread, self._thread = self._thread, None
        if thread is None:
            return
        self._stop.set()
        thread.join(timeout=5)
        with contextlib.suppress(Exception):
            got = self._objects.read(self.key)
            info = None if got is None else _parse_lease(got[0])
            if info is not None and info["token"] == self.token:
                self._objects.delete(self.key)

    def __reduce__(self):  # never travels: a worker gets a lock that holds nothing
        return (StoreLock, (self.path, None))


def acquire_lease(fs, root: str, url: str) -> LeaseLock:
    """Take the lease ``<root>/.lock`` of the store at ``url`` (``fs``: its fsspec filesystem).

    Raises
    ------
    StoreLockedError
        Another writer holds a lease that is not stale: the message names it.
    """
    key = f"{root}/{LOCK_NAME}"
    objects = _objects(fs)
    lock = LeaseLock(url, key, uuid.uuid4().hex, _utc_now(), objects)
    for _attempt in range(5):
        if objects.create(key, lock.body()):
            break
        got = objects.read(key)
        if got is None:
            continue  # released meanwhile: create again
        info = _parse_lease(got[0])
        if not _lease_stale(info):
            raise StoreLockedError(
                f"{url}: is being written by another cablespan process ({_lease_holder(info)}); "
                "wait for it to finish, or stop it and run the command again (a stopped "
                f"writer's lease expires {LEASE_SECONDS:.0f} s after its last renewal)"
            )
        if objects.swap(key, lock.body(), got[1]):
            break  # the stale lease taken over
    else:
        raise StoreLockedError(f"{url}: its lock keeps changing hands; is another sweep using it?")
    lock._start()
    return lock
