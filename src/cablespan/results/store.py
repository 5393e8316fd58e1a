"""The results store: a Zarr v3 group holding one sweep, written chunk by chunk, resumable.

Layout (a contract: plots and rerun recordings read it). ``xarray.open_zarr(path)`` gives the same
:class:`xarray.Dataset` as an in-memory sweep (:func:`cablespan.sweep`):

* dims: ``("x", "y", "orientation")`` planar / ``("x", "y", "z", "orientation")`` spatial grids,
  ``("pose", "orientation")`` pose lists; ``distance`` adds a trailing ``"target"`` (n + 1).
* coords: ``x``, ``y`` (``z``) in metres (1-D on grids, along ``pose`` for lists); ``orientation``
  (int index); planar ``theta``; spatial ``roll``, ``pitch``, ``yaw`` (rad, pinocchio rpy) and
  ``quaternion`` (dims ``("orientation", "quat")``, order x y z w); each says so in its attrs
  (``units``, ``long_name``, the quaternion's ``order``).
* variables: ``closure`` (bool), ``valid`` (bool), ``iterations`` (int32), ``distance``
  (float64, only when distances were asked).
* attrs: ``robot_name``, ``robot_file``, ``robot_hash``, ``moment_length`` (m: the closure test
  divides the moment rows by it, and ``distance`` is measured in that normalised wrench space, see
  :mod:`cablespan.model.structure`), ``motion``, ``n``, ``kind``, ``sweep`` (JSON of the sweep
  parameters, with the ``wrench_space``), ``versions`` (JSON), ``complete`` (bool).

Durability and resume
---------------------
The data variables are Zarr arrays whose chunks are exactly the sweep's chunks, so every sweep
chunk writes whole Zarr chunks of its own (no two writers ever touch one file: a distributed
backend may write chunks in parallel). After a chunk's data is written — Zarr's local store writes
each file to a temporary name and renames it into place — an empty marker file
``_chunks_done/<index>`` is created. A chunk counts as done iff its marker exists, so a process
killed at any instant (Ctrl-C, SIGTERM, SIGKILL) leaves at worst one chunk whose data is partial
and whose marker is absent; the next run recomputes it. The directory ``_chunks_done`` holds no
``zarr.json`` and is invisible to Zarr and xarray. When every marker exists ``complete`` is set
and the metadata is consolidated again.

A new store is built in a temporary directory beside the target and renamed into place, so a
failure before the store exists leaves nothing behind; the rename never replaces a directory that
is not empty (one that appeared meanwhile is someone else's: the run then starts over and finds it).

One writer at a time, checked data
----------------------------------
A local store has one writer at a time: :mod:`cablespan.results.lock` (``flock`` on the store's
``.lock`` file, held from before the store is created or resumed until the run ends, dropped by
the kernel when its process dies). A second writer fails with one line naming the first. Leftover
temporary directories of killed creations (``.NAME.zarr.tmp-*``, ``.NAME.zarr.old-*``) are removed
once their lock is free.

Each marker holds the sha256 of the chunk files it vouches for
(:mod:`cablespan.results.integrity`); resume checks them and recomputes a chunk whose files do
not match, and refuses, in one line naming the fault and ``--force``, a store whose metadata,
arrays or markers do not fit the sweep.

fsspec URLs
-----------
``path`` may also be an fsspec URL (``s3://bucket/run.zarr``, ``gs://…``, ``file:///abs/run.zarr``;
anything with ``://``), for stores that the workers of a cluster reach over the network. The data
and the markers then go through fsspec (Zarr's ``FsspecStore``; markers are empty objects
``_chunks_done/<index>``, listed afresh each time) with the same rule: a chunk is done iff its
marker exists, and the marker is written only after all of the chunk's data. Object stores have
no rename, so a URL store is created *in place*: the root's identity attributes (``robot_hash``,
``sweep``) are written last, after every array exists, and a store interrupted while being created
has none of them — it is then refused as "not a cablespan results store" (delete it by hand).
``force`` deletes the old store and then writes the new one (not atomic, unlike a local path).
The protocol's fsspec implementation must be installed wherever the store is written (``s3fs``
for ``s3://``, ``gcsfs`` for ``gs://``); credentials come from that library's usual environment
or config files. ``file://`` URLs create missing parent directories (``auto_mkdir``).
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import uuid
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
import zarr

from ..criteria import DEFAULT
from ..errors import OutputError
from . import integrity
from .lock import LOCK_NAME, StoreLock, is_stale
from .lock import acquire as acquire_lock

__all__ = [
    "DONE_DIR",
    "IDENTITY_ATTRS",
    "ResultsStore",
    "is_url",
    "open_results",
    "url_filesystem",
    "verify_store",
    "zarr_store",
]

#: Directory of per-chunk completion markers inside the store.
DONE_DIR = "_chunks_done"

#: Attributes that must match for a store to be reused (resumed) by a sweep.
IDENTITY_ATTRS = ("robot_hash", "sweep")


def is_url(path: str | Path) -> bool:
    """Whether ``path`` is an fsspec URL (``protocol://…``) rather than a local path."""
    return isinstance(path, str) and "://" in path


def _storage_options(url: str) -> dict[str, Any]:
    protocol = url.split("://", 1)[0]
    return {"auto_mkdir": True} if protocol in ("file", "local") else {}


def url_filesystem(url: str):
    """(fsspec filesystem, root path inside it) of a store URL."""
    import fsspec

    return fsspec.core.url_to_fs(url, **_storage_options(url))


def zarr_store(path: str | Path):
    """What to hand Zarr or xarray for ``path``: a local path string, or an ``FsspecStore``."""
    if is_url(path):
        from zarr.storage import FsspecStore

        return FsspecStore.from_url(str(path), storage_options=_storage_options(str(path)))
    return str(path)


def _consolidate(path: str | Path) -> None:
    with warnings.catch_warnings():
        # zarr warns that consolidated metadata is not (yet) part of the v3 spec; xarray reads it
        warnings.simplefilter("ignore", category=UserWarning)
        zarr.consolidate_metadata(zarr_store(path))


def open_results(path: str | Path) -> xr.Dataset:
    """Open a results store lazily (``xarray.open_zarr``), checking it is one."""
    if is_url(path):
        fs, root = url_filesystem(str(path))
        if not fs.isfile(f"{root}/zarr.json"):
            raise OutputError(f"{path}: not a results store (no zarr.json)")
        return xr.open_zarr(zarr_store(path))
    path = Path(path)
    if not (path / "zarr.json").is_file():
        raise OutputError(f"{path}: not a results store (no zarr.json)")
    return xr.open_zarr(path)


class ResultsStore:
    """An open results store: completion markers, chunk writes, finalisation.

    Build one with :meth:`create_or_resume`. Writing goes through :meth:`write_chunk`, which is
    safe to call from several processes at once for different chunks.
    """

    def __init__(
        self,
        path: str | Path,
        n_chunks: int,
        created_parents: tuple[Path, ...] = (),
        lock: StoreLock | None = None,
    ):
        #: a local :class:`~pathlib.Path`, or the fsspec URL (str) of a remote store
        self.path: Path | str = str(path).rstrip("/") if is_url(path) else Path(path)
        self.n_chunks = int(n_chunks)
        #: parent directories this run created for a new store (removed with it by remove())
        self.created_parents = tuple(created_parents)
        #: the writer's lock (None on a worker, or when opened only to read)
        self.lock = lock
        #: chunks found damaged when the store was resumed (their markers were dropped)
        self.damaged: dict[int, str] = {}
        self._fs = None

    @property
    def url(self) -> bool:
        """Whether the store is reached through fsspec (an URL)."""
        return isinstance(self.path, str)

    def _remote(self):
        if self._fs is None:
            self._fs = url_filesystem(self.path)
        return self._fs

    def __getstate__(self):  # the fsspec filesystem is rebuilt where the store is unpickled
        state = dict(self.__dict__)
        state["_fs"] = None
        state["lock"] = None  # the lock stays with the writer (a Dask client), never travels
        return state

    def release(self) -> None:
        """Drop the writer's lock (the end of a run)."""
        if self.lock is not None:
            self.lock.release()

    # ---- opening ----
    @classmethod
    def create_or_resume(
        cls,
        path: str | Path,
        template: xr.Dataset,
        chunk_shapes: dict[str, tuple[int, ...]],
        n_chunks: int,
        force: bool = False,
    ) -> tuple[ResultsStore, bool]:
        """Open ``path`` for this sweep: resume a matching store, or create a new one.

        Parameters
        ----------
        path : path of the store directory
        template : xarray.Dataset
            Coordinates and attributes of the result; its data variables may be any arrays of the
            right shape and dtype (their values are not written: only their metadata).
        chunk_shapes : dict
            Zarr chunk shape per data variable (the sweep's chunks).
        n_chunks : int
            Number of sweep chunks (markers expected when complete).
        force : bool
            Replace an existing store whose robot or parameters differ.

        Returns
        -------
        (ResultsStore, resumed) : resumed is True when an existing store is reused.

        Raises
        ------
        OutputError
            The path cannot be written, holds something else, or holds a store of another sweep
            (without ``force``).
        """
        if is_url(path):
            return cls._create_or_resume_url(str(path), template, chunk_shapes, n_chunks, force)
        path = Path(path)
        for _attempt in range(5):  # another process may create or replace the store meanwhile
            opened = cls._open_local(path, template, chunk_shapes, n_chunks, force)
            if opened is not None:
                return opened
        raise OutputError(f"{path}: keeps changing while being opened; is another sweep using it?")

    @classmethod
    def _open_local(cls, path: Path, template, chunk_shapes, n_chunks, force):
        """One attempt of :meth:`create_or_resume` on a local path (None: start over)."""
        old_lock = None
        if path.exists() or path.is_symlink():
            if not path.is_dir():
                raise OutputError(f"{path}: exists and is not a directory; choose another --out")
            existing = _read_root_attrs(path)
            if existing is None:
                if _is_cablespan_dir(path):
                    old_lock = acquire_lock(path)  # a writer at work: say who, even with force
                    if not force:
                        old_lock.release()
                        raise integrity.DamagedStoreError(
                            f"{path}: damaged results store: its zarr.json is missing or "
                            f"unreadable; {integrity.RECOVER}"
                        )
                elif any(path.iterdir()):
                    raise OutputError(
                        f"{path}: exists and is not a cablespan results store; "
                        "choose another --out (it is never overwritten)"
                    )
            else:
                lock = acquire_lock(path)
                try:
                    if not lock.same_file(path / LOCK_NAME):
                        lock.release()  # replaced between the check and the lock
                        return None
                    existing = _read_root_attrs(path)  # again, now that nobody else writes
                    mismatch = "unreadable metadata" if existing is None else None
                    mismatch = mismatch or _mismatch(existing, template.attrs)
                    if not mismatch:
                        store = cls(path, n_chunks, lock=lock)
                        store._check_resumable(template, chunk_shapes, force)
                        if store.lock is lock:  # not replaced by force
                            store._cleanup_partials()
                            return store, True
                        return store, False
                    if not force:
                        raise OutputError(
                            f"{path}: holds a sweep of {mismatch}; "
                            "use --force to replace it, or choose another --out"
                        )
                    old_lock = lock
                except BaseException:
                    lock.release()
                    raise
        try:
            made = cls._create(path, template, chunk_shapes, replace=old_lock is not None)
        finally:
            if old_lock is not None:
                old_lock.release()
        if made is None:
            return None
        created, lock = made
        return cls(path, n_chunks, created, lock=lock), False

    def _check_resumable(self, template, chunk_shapes, force: bool) -> None:
        """Under the lock, before resuming: arrays, markers and checksums fit the sweep.

        A damaged chunk loses its marker (it is recomputed; :attr:`damaged` says which); damaged
        metadata or a stray marker is refused in one line (``--force`` replaces the store).
        """
        try:
            group = integrity.open_group(zarr_store(self.path))
            integrity.check_arrays(
                group,
                {
                    name: (var.shape, var.dtype, chunk_shapes[name])
                    for name, var in template.data_vars.items()
                },
            )
            markers = self.marker_bytes()
            stray = sorted(i for i in markers if not 0 <= i < self.n_chunks)
            if stray:
                raise integrity.DamagedStoreError(
                    f"completion marker {stray[0]} names no chunk of this sweep "
                    f"(0 … {self.n_chunks - 1})"
                )
        except integrity.DamagedStoreError as exc:
            if force:
                made = self._create(self.path, template, chunk_shapes, replace=True)
                old, (self.created_parents, self.lock) = self.lock, made
                old.release()
                return
            raise integrity.DamagedStoreError(
                f"{self.path}: damaged results store: {exc}; {integrity.RECOVER}"
            ) from None
        first = next(iter(template.data_vars.values()))
        shape, chunks = first.shape, chunk_shapes[first.name]
        region_of = self.region_function(first.dims, chunks[: len(first.dims)], group, shape)
        self.damaged = integrity.damaged_chunks(group, markers, region_of, self.read_key)
        if self.damaged:
            for i in self.damaged:
                with contextlib.suppress(FileNotFoundError):
                    (Path(self.path) / DONE_DIR / str(i)).unlink()
            group = zarr.open_group(zarr_store(self.path), mode="r+", use_consolidated=False)
            group.attrs["complete"] = False
            _consolidate(self.path)

    @classmethod
    def _create_or_resume_url(
        cls, url: str, template: xr.Dataset, chunk_shapes: dict, n_chunks: int, force: bool
    ) -> tuple[ResultsStore, bool]:
        url = url.rstrip("/")
        fs = root = existing = None
        try:
            fs, root = url_filesystem(url)
        except (ImportError, ValueError) as exc:  # unknown protocol, or its library missing
            raise OutputError(f"{url}: cannot be opened ({exc})") from None
        try:
            if fs.isfile(root):
                raise OutputError(f"{url}: exists and is not a directory; choose another --out")
            existing = None
            try:
                existing = _parse_root_attrs(fs.cat_file(f"{root}/zarr.json"))
            except FileNotFoundError:
                pass
            if existing is None:
                if fs.isdir(root) and fs.ls(root, detail=False):
                    raise OutputError(
                        f"{url}: exists and is not a cablespan results store; "
                        "choose another --out (it is never overwritten)"
                    )
            else:
                mismatch = _mismatch(existing, template.attrs)
                if not mismatch:
                    return cls(url, n_chunks), True
                if not force:
                    raise OutputError(
                        f"{url}: holds a sweep of {mismatch}; "
                        "use --force to replace it, or choose another --out"
                    )
                fs.rm(root, recursive=True)
            bare = template.copy()
            bare.attrs = {k: v for k, v in template.attrs.items() if k not in IDENTITY_ATTRS}
            _write_template(url, bare, chunk_shapes)
            # the identity last: a store cut short while being created is never resumed
            group = zarr.open_group(zarr_store(url), mode="r+", use_consolidated=False)
            attrs = dict(template.attrs)  # in the template's order: the bytes of a local store
            attrs.update({k: v for k, v in group.attrs.asdict().items() if k not in attrs})
            group.attrs.put(attrs)
            _consolidate(url)
        except OSError as exc:
            if isinstance(exc, OutputError):
                raise
            with contextlib.suppress(Exception):
                if existing is None or force:
                    fs.rm(root, recursive=True)
            raise OutputError(f"{url}: cannot be written ({_reason(exc)})") from None
        return cls(url, n_chunks), False

    @classmethod
    def _create(cls, path: Path, template: xr.Dataset, chunk_shapes: dict, *, replace: bool):
        """Build the store in a locked temporary directory and rename it into place.

        ``replace``: the caller holds the lock of the store at ``path`` and it is swapped out.
        Returns ``(created parents, lock)``, or None when ``path`` was taken meanwhile.
        """
        parent = path.absolute().parent
        created: list[Path] = []
        try:
            missing = []
            p = parent
            while not p.exists():
                missing.append(p)
                p = p.parent
            for d in reversed(missing):
                d.mkdir()
                created.append(d)
            _remove_stale(parent, path.name)
            tmp = parent / f".{path.name}.tmp-{uuid.uuid4().hex[:8]}"
            tmp.mkdir()
        except OSError as exc:
            for d in reversed(created):
                with contextlib.suppress(OSError):
                    d.rmdir()
            raise OutputError(f"{path}: cannot be written ({_reason(exc)})") from None
        lock = None
        try:
            lock = acquire_lock(tmp)  # taken before anything is written: is_stale() sees it
            _write_template(tmp, template, chunk_shapes)
            if replace:  # the old store (locked by the caller) is swapped out, then deleted
                old = parent / f".{path.name}.old-{uuid.uuid4().hex[:8]}"
                path.rename(old)
                try:
                    tmp.rename(path)
                except OSError:
                    with contextlib.suppress(OSError):
                        old.rename(path)
                    raise
                shutil.rmtree(old, ignore_errors=True)
            else:
                try:
                    os.rename(tmp, path)  # replaces an empty directory, never a full one
                except OSError as exc:
                    if exc.errno in (errno.ENOTEMPTY, errno.EEXIST, errno.ENOTDIR, errno.EISDIR):
                        lock.release()
                        shutil.rmtree(tmp, ignore_errors=True)
                        return None  # taken meanwhile: the caller looks again
                    raise
            lock.path = path
            return tuple(created), lock
        except BaseException as exc:
            if lock is not None:
                lock.release()
            shutil.rmtree(tmp, ignore_errors=True)
            for d in reversed(created):
                with contextlib.suppress(OSError):
                    d.rmdir()
            if isinstance(exc, OSError) and not isinstance(exc, OutputError):
                raise OutputError(f"{path}: cannot be written ({_reason(exc)})") from None
            raise

    def remove(self) -> None:
        """Delete the store (used when a new store fails before its first chunk), and the parent
        directories created for it."""
        if self.url:
            fs, root = self._remote()
            with contextlib.suppress(OSError):
                fs.rm(root, recursive=True)
            return
        shutil.rmtree(self.path, ignore_errors=True)
        self.release()
        for d in reversed(self.created_parents):
            with contextlib.suppress(OSError):
                d.rmdir()

    # ---- chunks ----
    def done(self) -> set[int]:
        """Indices of the chunks whose data is durable."""
        if self.url:
            fs, root = self._remote()
            fs.invalidate_cache()
            try:
                names = fs.ls(f"{root}/{DONE_DIR}", detail=False, refresh=True)
            except FileNotFoundError:
                return set()
            return {
                int(b) for b in (n.rstrip("/").rsplit("/", 1)[-1] for n in names) if b.isdigit()
            }
        d = self.path / DONE_DIR
        if not d.is_dir():
            return set()
        return {int(name) for name in os.listdir(d) if name.isdigit()}

    def is_done(self, index: int) -> bool:
        """Whether chunk ``index`` has its marker (one stat, not a listing)."""
        if self.url:
            fs, root = self._remote()
            fs.invalidate_cache()
            return bool(fs.exists(f"{root}/{DONE_DIR}/{int(index)}"))
        return (self.path / DONE_DIR / str(int(index))).exists()

    def write_chunk(self, index: int, region: dict[str, tuple[slice, ...]], arrays: dict) -> None:
        """Write one chunk's arrays, then its completion marker (with their checksums).

        Parameters
        ----------
        index : int
            Flat chunk index (the marker's name).
        region : dict
            Per variable, the slices of the chunk in that variable's array.
        arrays : dict of ndarray
            Per variable, the chunk's values (the shape of the region).

        Idempotent: writing a chunk again (a retried task, a resumed sweep) writes the same bytes
        into the same files. The marker holds the sha256 of the chunk files as written
        (:mod:`cablespan.results.integrity`), and appears whole (written aside, then renamed).
        """
        try:
            group = zarr.open_group(zarr_store(self.path), mode="r+", use_consolidated=False)
            for name, values in arrays.items():
                group[name][region[name]] = np.asarray(values)
            digest = integrity.chunk_digest(group, list(arrays), region, self.read_key)
            marker = integrity.encode_marker(digest)
            if self.url:
                fs, root = self._remote()
                fs.pipe_file(f"{root}/{DONE_DIR}/{int(index)}", marker)
                return
            marks = self.path / DONE_DIR
            marks.mkdir(exist_ok=True)
            tmp = marks / f".{int(index)}.{uuid.uuid4().hex[:8]}"
            tmp.write_bytes(marker)
            os.replace(tmp, marks / str(int(index)))
        except OSError as exc:
            raise OutputError(f"{self.path}: cannot write chunk {index} ({_reason(exc)})") from None

    def read_key(self, key: str) -> bytes | None:
        """The bytes stored under ``key`` (relative to the root), or None if there are none."""
        try:
            if self.url:
                fs, root = self._remote()
                return fs.cat_file(f"{root}/{key}")
            return (self.path / key).read_bytes()
        except FileNotFoundError:
            return None

    def marker_bytes(self) -> dict[int, bytes]:
        """Every completion marker's content, by chunk index."""
        out = {}
        for i in self.done():
            raw = self.read_key(f"{DONE_DIR}/{i}")
            if raw is not None:
                out[i] = raw
        return out

    @staticmethod
    def region_function(dims, chunk_shape, group, shape=None):
        """``index -> {variable: slices}`` of the chunks of a store (C order over the grid)."""
        dims, chunk_shape = list(dims), [int(c) for c in chunk_shape]
        if shape is None:
            first = integrity.arrays(group)[0][1]
            shape = first.shape
        shape = [int(s) for s in shape[: len(dims)]]
        grid = [-(-s // c) for s, c in zip(shape, chunk_shape, strict=True)]
        ndims = {  # the data variables: their dims start with the sweep's
            name: len(arr.shape)
            for name, arr in integrity.arrays(group)
            if list(arr.metadata.dimension_names or ())[: len(dims)] == dims
        }

        def region_of(index: int) -> dict[str, tuple[slice, ...]]:
            multi = np.unravel_index(int(index), grid)
            base = tuple(
                slice(int(i) * c, min((int(i) + 1) * c, s))
                for i, c, s in zip(multi, chunk_shape, shape, strict=True)
            )
            return {n: base + (slice(None),) * (k - len(dims)) for n, k in ndims.items()}

        return region_of

    def is_complete(self) -> bool:
        return len(self.done()) >= self.n_chunks

    def finalize(self) -> bool:
        """Mark the store complete if every chunk is done; returns whether it is."""
        complete = self.is_complete()
        group = zarr.open_group(zarr_store(self.path), mode="r+", use_consolidated=False)
        if bool(group.attrs.get("complete", False)) != complete:
            group.attrs["complete"] = complete
        _consolidate(self.path)
        return complete

    def open(self) -> xr.Dataset:
        return xr.open_zarr(zarr_store(self.path))

    def _cleanup_partials(self) -> None:
        # a process killed inside a Zarr write leaves "<key>.<uuid>.partial" files, one killed
        # inside a marker write ".<index>.<uuid>" in the markers' directory: drop them
        for root, _dirs, files in os.walk(self.path):
            for f in files:
                aside = f.startswith(".") and Path(root).name == DONE_DIR
                if f.endswith(".partial") or aside:
                    with contextlib.suppress(OSError):
                        os.unlink(os.path.join(root, f))


def verify_store(path, variables: Iterable[str]) -> None:
    """Check a finished store before reading it: metadata, arrays, markers and checksums.

    Parameters
    ----------
    path : the store (local path or URL)
    variables : names of the data variables the reader needs

    Raises
    ------
    DamagedStoreError
        One line: ``path: damaged results store: what; how to recover``.
    """
    try:
        group = integrity.open_group(zarr_store(path))
        attrs = group.attrs.asdict()
        try:
            sweep = json.loads(attrs["sweep"])
        except (KeyError, TypeError, ValueError):
            raise integrity.DamagedStoreError("its sweep attribute is unreadable") from None
        if not isinstance(sweep, dict) or "chunk_shape" not in sweep:
            # a dataset saved by xarray itself (no sweep chunks, no markers): its arrays only
            for name in variables:
                try:
                    group[name]
                except KeyError:
                    raise integrity.DamagedStoreError(f"variable {name} is missing") from None
                except Exception as exc:
                    raise integrity.DamagedStoreError(
                        f"{name}/zarr.json is unreadable ({integrity.describe_error(exc)})"
                    ) from None
            return
        try:
            dims = list(sweep["dims"])
            chunk_shape = [int(c) for c in sweep["chunk_shape"]]
        except (KeyError, TypeError, ValueError):
            raise integrity.DamagedStoreError("its sweep attribute is unreadable") from None
        sizes = {}
        for d in dims:
            try:
                coord = group[d]
            except KeyError:
                if d in ("pose",):
                    continue
                raise integrity.DamagedStoreError(f"coordinate {d} is missing") from None
            except Exception as exc:
                raise integrity.DamagedStoreError(
                    f"{d}/zarr.json is unreadable ({integrity.describe_error(exc)})"
                ) from None
            sizes[d] = int(coord.shape[0])
        expected = {}
        for name in variables:
            try:
                arr = group[name]
            except KeyError:
                raise integrity.DamagedStoreError(f"variable {name} is missing") from None
            except Exception as exc:
                raise integrity.DamagedStoreError(
                    f"{name}/zarr.json is unreadable ({integrity.describe_error(exc)})"
                ) from None
            names = list(arr.metadata.dimension_names or ())
            want = tuple(sizes.get(d, arr.shape[k]) for k, d in enumerate(names))
            expected[name] = (want, arr.dtype, None)
            if len(names) < len(dims) or names[: len(dims)] != dims:
                raise integrity.DamagedStoreError(
                    f"{name} has dimensions {names}, expected {dims}…"
                )
        integrity.check_arrays(group, expected)
        shape = [sizes.get(d) for d in dims]
        if "pose" in dims and shape[dims.index("pose")] is None:
            shape[dims.index("pose")] = int(group[next(iter(expected))].shape[dims.index("pose")])
        grid = [-(-int(s) // c) for s, c in zip(shape, chunk_shape, strict=True)]
        n_chunks = int(np.prod(grid))
        store = ResultsStore(path, n_chunks)
        markers = store.marker_bytes()
        stray = sorted(i for i in markers if i >= n_chunks)
        if stray:
            raise integrity.DamagedStoreError(
                f"completion marker {stray[0]} names no chunk of this sweep (0 … {n_chunks - 1})"
            )
        if attrs.get("complete") and len(markers) < n_chunks:
            raise integrity.DamagedStoreError(
                f"it says complete but {n_chunks - len(markers)} chunks have no completion marker"
            )
        region_of = store.region_function(dims, chunk_shape, group, shape)
        bad = integrity.damaged_chunks(group, markers, region_of, store.read_key)
        if bad:
            i, why = next(iter(bad.items()))
            raise integrity.DamagedStoreError(
                f"{len(bad)} chunk(s) damaged (chunk {i}: {why}); run the same cablespan sweep "
                "command to recompute them"
            )
    except integrity.DamagedStoreError as exc:
        msg = str(exc)
        if "recompute" not in msg:
            msg += f"; {integrity.RECOVER}"
        raise integrity.DamagedStoreError(f"{path}: damaged results store: {msg}") from None


def _is_cablespan_dir(path: Path) -> bool:
    """A directory that a cablespan store left (its markers or lock), whatever its metadata."""
    return (path / DONE_DIR).is_dir() or (path / LOCK_NAME).is_file()


def _remove_stale(parent: Path, name: str) -> None:
    """Delete leftovers of killed creations of the store ``name`` whose creator is dead."""
    try:
        entries = list(parent.iterdir())
    except OSError:
        return
    for entry in entries:
        leftover = entry.name.startswith((f".{name}.tmp-", f".{name}.old-"))
        if leftover and entry.is_dir() and not entry.is_symlink() and is_stale(entry):
            shutil.rmtree(entry, ignore_errors=True)


def _write_template(path: str | Path, template: xr.Dataset, chunk_shapes: dict) -> None:
    """Coordinates via xarray, data variables as empty chunked Zarr arrays, then consolidate."""
    coords = xr.Dataset(coords=template.coords, attrs=dict(template.attrs))
    target = zarr_store(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=UserWarning)
        coords.to_zarr(target, mode="a", zarr_format=3, consolidated=False, compute=True)
    group = zarr.open_group(target, mode="r+", use_consolidated=False)
    for name, var in template.data_vars.items():
        dtype = np.dtype(var.dtype)
        fill: Any = np.nan if dtype.kind == "f" else dtype.type(0)
        group.create_array(
            name,
            shape=var.shape,
            chunks=chunk_shapes[name],
            dtype=dtype,
            fill_value=fill,
            dimension_names=var.dims,
            attributes=dict(var.attrs),
        )
    _consolidate(path)


def _read_root_attrs(path: Path) -> dict | None:
    meta = path / "zarr.json"
    if not meta.is_file():
        return None
    try:
        return _parse_root_attrs(meta.read_bytes())
    except OSError:
        return None


def _parse_root_attrs(raw: bytes) -> dict | None:
    try:
        attrs = json.loads(raw).get("attributes", {})
    except (ValueError, AttributeError):
        return None
    # a cablespan store is a Zarr group carrying the identity attributes
    return attrs if isinstance(attrs, dict) and all(k in attrs for k in IDENTITY_ATTRS) else None


def _mismatch(existing: dict, wanted: dict) -> str | None:
    if existing.get("robot_hash") != wanted.get("robot_hash"):
        a, b = str(existing.get("robot_hash", ""))[:12], str(wanted.get("robot_hash", ""))[:12]
        return f"another robot (file hash {a}… in the store, {b}… now)"
    # a store without the attribute was written for wrench closure (before criteria existed)
    crit_old, crit_new = existing.get("criterion", DEFAULT), wanted.get("criterion", DEFAULT)
    if crit_old != crit_new:
        return f"another criterion ({crit_old} in the store, {crit_new} now)"
    try:
        old, new = json.loads(existing.get("sweep", "")), json.loads(wanted["sweep"])
    except (TypeError, ValueError):
        return "unreadable parameters"
    if old != new:
        keys = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        return f"other parameters (differing: {', '.join(keys)})"
    return None


def _reason(exc: OSError) -> str:
    return exc.strerror or exc.__class__.__name__
