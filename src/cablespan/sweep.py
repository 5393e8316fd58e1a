"""Workspace sweeps: chunking, progress, resume, and the reductions over orientations.

A sweep evaluates :func:`cablespan.workspace.wrench_closure` at every pose of a position set
(:class:`~cablespan.poses.PositionGrid` or :class:`~cablespan.poses.PositionList`) times an
orientation set (:class:`~cablespan.poses.Orientations`), and keeps the per-pose results: label
(``closure``), ``valid``, ``iterations`` and, when asked, the n + 1 cone distances (``distance``).
The result is an :class:`xarray.Dataset` of the layout documented in :mod:`cablespan.store`, the
same in memory (``out=None``) and on disk (``xarray.open_zarr(out)``).

Workspace kinds (``kind``; the per-pose data is the same, the kind says which reduction is meant):

``constant``     one orientation: the constant-orientation workspace.
``total``        positions closed for *every* orientation: ``closure.all("orientation")``.
``maximal``      positions closed for *at least one*: ``closure.any("orientation")``.
``orientation``  one position: which orientations of the set are closed.

The reductions are derived, never stored: :func:`total_workspace`, :func:`maximal_workspace`,
:func:`orientation_workspace`, and :func:`summary` (counts, fraction, area or volume, speed).

Chunks
------
The pose space (position dims × orientation) is cut into blocks of at most ``chunk_size`` poses,
filled from the trailing dim (all orientations of a position first, then z, y, x).
:func:`compute_chunk` is a pure function ``(robot, spec, index) -> arrays`` — positions are
generated per chunk, so memory does not grow with the sweep — and writing is separate
(:class:`cablespan.store.ResultsStore`), so another backend may run chunks elsewhere and write them
into the same store. :func:`run` drives the in-process backend: it computes the chunks not yet
marked done, in order, writing each one as it finishes. With ``scheduler=`` it hands the chunks
to the Dask backend (:mod:`cablespan.distributed`): one task per chunk, written by the workers.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .errors import ConfigError
from .poses import Orientations, PositionGrid, PositionList, position_dim
from .store import ResultsStore

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "KINDS",
    "SweepInterrupted",
    "SweepOutcome",
    "SweepSpec",
    "SweepSummary",
    "compute_chunk",
    "default_spec",
    "make_spec",
    "maximal_workspace",
    "orientation_workspace",
    "orientations_from_set",
    "run",
    "summary",
    "sweep",
    "total_workspace",
]

#: Poses per chunk by default (2¹⁷ ≈ 1.3·10⁵): a spatial chunk's structure matrices take
#: 2¹⁷ × 6 × 8 × 8 B = 50 MB, and a chunk takes seconds, so an interrupt loses little.
DEFAULT_CHUNK_SIZE = 1 << 17

KINDS = ("constant", "total", "maximal", "orientation")

VARIABLES = ("closure", "valid", "iterations")


# --------------------------------------------------------------------------------------------------
# the sweep specification


@dataclass(frozen=True)
class SweepSpec:
    """Everything that defines a sweep's result (the robot aside).

    Attributes
    ----------
    motion : str
        The robot's motion type.
    n : int
        Wrench dimension (``distance`` has n + 1 targets).
    positions : PositionGrid or PositionList
    orientations : Orientations
    kind : str
        One of :data:`KINDS`.
    distances : bool
        Keep the n + 1 distances per pose.
    chunk_size : int
        Upper bound on the poses of a chunk.
    chunk_shape : tuple of int
        Block shape over ``dims`` (derived).
    """

    motion: str
    n: int
    positions: PositionGrid | PositionList
    orientations: Orientations
    kind: str = "constant"
    distances: bool = False
    chunk_size: int = DEFAULT_CHUNK_SIZE
    chunk_shape: tuple[int, ...] = field(init=False)

    def __post_init__(self):
        shape = self.shape
        block = []
        room = max(1, int(self.chunk_size))
        for size in reversed(shape):
            b = max(1, min(size, room))
            block.append(b)
            room = max(1, room // b)
        object.__setattr__(self, "chunk_shape", tuple(reversed(block)))

    @property
    def dims(self) -> tuple[str, ...]:
        return (*self.positions.dims, "orientation")

    @property
    def shape(self) -> tuple[int, ...]:
        return (*self.positions.shape, len(self.orientations))

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def chunk_grid(self) -> tuple[int, ...]:
        return tuple(-(-s // c) for s, c in zip(self.shape, self.chunk_shape, strict=True))

    @property
    def n_chunks(self) -> int:
        return math.prod(self.chunk_grid)

    def chunk_slices(self, index: int) -> tuple[slice, ...]:
        """Slices over :attr:`dims` of chunk ``index`` (C order over :attr:`chunk_grid`)."""
        if not 0 <= index < self.n_chunks:
            raise IndexError(f"chunk index {index} outside 0 … {self.n_chunks - 1}")
        multi = np.unravel_index(int(index), self.chunk_grid)
        return tuple(
            slice(int(i) * c, min((int(i) + 1) * c, s))
            for i, c, s in zip(multi, self.chunk_shape, self.shape, strict=True)
        )

    def chunk_poses(self, index: int) -> int:
        return math.prod(s.stop - s.start for s in self.chunk_slices(index))

    def describe(self) -> dict[str, Any]:
        """The parameters as JSON-ready data (stored as the ``sweep`` attribute)."""
        return {
            "positions": self.positions.describe(),
            "orientations": self.orientations.describe(),
            "n_orientations": len(self.orientations),
            "kind": self.kind,
            "distances": bool(self.distances),
            "chunk_size": int(self.chunk_size),
            "chunk_shape": list(self.chunk_shape),
            "dims": list(self.dims),
            # what the labels and distances are computed on; a store made before the moment
            # rows were normalised (no such key) is another sweep, not resumed without --force
            "wrench_space": WRENCH_SPACE,
        }


#: The wrench space the closure test works in (:mod:`cablespan.structure`): the moment rows divided
#: by the robot's moment length. Recorded in every store's ``sweep`` parameters.
WRENCH_SPACE = "force, moment / moment_length"


def orientations_from_set(motion: str, oset) -> Orientations:
    """Materialise a config :class:`cablespan.orientation.OrientationSet` for ``motion``."""
    if motion in ("planar-point", "spatial-point"):
        return Orientations.identity(motion)
    spec = {"type": f"config:{oset.kind}"}
    for key in ("rpy", "theta", "ranges", "counts", "count", "max_tilt", "seed"):
        value = getattr(oset, key, None)
        if value is not None:
            spec[key] = json.loads(json.dumps(value))
    if motion == "planar":
        return Orientations.from_angles(oset.thetas(), spec)
    return Orientations.from_matrices("spatial", np.asarray(oset.matrices()), spec)


def make_spec(
    robot,
    positions=None,
    orientations: Orientations | None = None,
    *,
    kind: str | None = None,
    distances: bool = False,
    chunk_size: int | None = None,
) -> SweepSpec:
    """Validate and assemble a :class:`SweepSpec`, filling gaps from the robot's default sweep.

    Parameters
    ----------
    robot : CableRobot
    positions : PositionGrid, PositionList, array_like (N, d), or None (the default grid)
    orientations : Orientations or None (the default orientation set)
    kind : str, optional
        Default ``"constant"`` for one orientation, else ``"total"``.
    distances : bool
    chunk_size : int, optional
    """
    motion = robot.motion
    d = position_dim(motion)
    default = getattr(robot, "default_sweep", None)
    where = None  # errors below are about the arguments, not the robot file
    if positions is None:
        if default is None:
            raise ConfigError(
                getattr(robot, "path", None), "sweep", "no [sweep] table: give the grid explicitly"
            )
        positions = PositionGrid.from_step(default.bounds, default.resolution)
    elif not isinstance(positions, PositionGrid | PositionList):
        positions = PositionList(np.asarray(positions, dtype=float).reshape(-1, d))
    if positions.dim != d:
        raise ConfigError(
            where,
            "positions",
            f"expected {d} coordinates per position for motion {motion!r}, got {positions.dim}",
        )
    rigid = motion in ("planar", "spatial")
    if orientations is None:
        if default is not None and rigid:
            orientations = orientations_from_set(motion, default.orientations)
        else:
            orientations = Orientations.identity(motion)
    if not rigid and (len(orientations) != 1 or orientations.spec.get("type") != "identity"):
        raise ConfigError(
            where, "orientations", f"a point-mass robot (motion {motion!r}) has no orientation"
        )
    if rigid:
        want = "planar" if motion == "planar" else "spatial"
        if orientations.motion != want:
            raise ConfigError(
                where,
                "orientations",
                f"expected {want} orientations for motion {motion!r}, got {orientations.motion}",
            )
    if kind is None:
        kind = "constant" if len(orientations) == 1 else "total"
    if kind not in KINDS:
        raise ConfigError(where, "kind", f"expected one of {', '.join(KINDS)}, got {kind!r}")
    if kind == "constant" and len(orientations) != 1:
        raise ConfigError(
            where,
            "kind",
            f"a constant-orientation workspace needs one orientation, got {len(orientations)}; "
            "use kind total or maximal for an orientation set",
        )
    if kind == "orientation" and positions.size != 1:
        raise ConfigError(
            where,
            "kind",
            f"an orientation workspace is taken at one position, got {positions.size}",
        )
    chunk_size = DEFAULT_CHUNK_SIZE if chunk_size is None else int(chunk_size)
    if chunk_size < 1:
        raise ConfigError(where, "chunk_size", f"expected ≥ 1 pose per chunk, got {chunk_size}")
    return SweepSpec(
        motion=motion,
        n=int(robot.n),
        positions=positions,
        orientations=orientations,
        kind=kind,
        distances=bool(distances),
        chunk_size=chunk_size,
    )


def default_spec(robot, **kwargs) -> SweepSpec:
    """The robot's default sweep (its ``[sweep]`` table) as a :class:`SweepSpec`."""
    return make_spec(robot, **kwargs)


# --------------------------------------------------------------------------------------------------
# one chunk: a pure function


def _orientation_argument(spec: SweepSpec, s: slice, repeat: int):
    if spec.motion == "planar":
        return np.tile(spec.orientations.thetas[s], repeat)
    if spec.motion == "spatial":
        return np.tile(spec.orientations.matrices[s], (repeat, 1, 1))
    return None


def compute_chunk(robot, spec: SweepSpec, index: int) -> dict[str, np.ndarray]:
    """The results of chunk ``index``: a pure function of its arguments.

    Returns
    -------
    dict of ndarray
        ``closure`` (bool), ``valid`` (bool), ``iterations`` (int32), each of the chunk's block
        shape over ``spec.dims``, and ``distance`` (float64, block shape + (n + 1,)) when
        ``spec.distances``.
    """
    from .workspace import wrench_closure

    slices = spec.chunk_slices(index)
    block = tuple(s.stop - s.start for s in slices)
    P = spec.positions.block(slices[:-1])
    k_o = block[-1]
    positions = np.repeat(P, k_o, axis=0)
    orientations = _orientation_argument(spec, slices[-1], len(P))
    res = wrench_closure(robot, positions, orientations, distances=spec.distances)
    out = {
        "closure": np.asarray(res.closure, dtype=bool).reshape(block),
        "valid": np.asarray(res.valid, dtype=bool).reshape(block),
        "iterations": np.asarray(res.iterations).astype(np.int32).reshape(block),
    }
    if spec.distances:
        out["distance"] = np.asarray(res.distances, dtype=np.float64).reshape(*block, spec.n + 1)
    return out


def chunk_region(spec: SweepSpec, index: int) -> dict[str, tuple[slice, ...]]:
    """Per data variable, the slices that chunk ``index`` covers."""
    slices = spec.chunk_slices(index)
    region = dict.fromkeys(VARIABLES, slices)
    if spec.distances:
        region["distance"] = (*slices, slice(None))
    return region


# --------------------------------------------------------------------------------------------------
# the dataset


def _versions() -> str:
    names = {
        "cablespan": "cablespan",
        "numpy": "numpy",
        "pinocchio": "pin",
        "numba": "numba",
        "zarr": "zarr",
        "xarray": "xarray",
        "rerun-sdk": "rerun-sdk",
        "matplotlib": "matplotlib",
    }
    found = {}
    for key, dist in names.items():
        try:
            found[key] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            found[key] = None
    return json.dumps(found, sort_keys=True)


def _attrs(robot, spec: SweepSpec) -> dict[str, Any]:
    path = getattr(robot, "path", None)
    return {
        "robot_name": str(robot.name),
        "robot_file": "" if path is None else str(Path(path).resolve()),
        "robot_hash": str(robot.source_hash),
        "moment_length": float(robot.moment_length),
        "motion": spec.motion,
        "n": int(spec.n),
        "kind": spec.kind,
        "sweep": json.dumps(spec.describe(), sort_keys=True),
        "versions": _versions(),
        "complete": False,
    }


_METRE = {"units": "m"}
_RPY = "pinocchio rpy: R = Rz(yaw) Ry(pitch) Rx(roll), platform frame P in world frame W"


def _coords(spec: SweepSpec) -> dict[str, Any]:
    """The coordinates, each with CF-style attrs (units, and what an angle means)."""
    coords: dict[str, Any] = {}
    pos = spec.positions
    if isinstance(pos, PositionGrid):
        for name, axis in zip(pos.dims, pos.axes, strict=True):
            coords[name] = (name, np.asarray(axis, dtype=np.float64), _METRE)
    else:
        for j, name in enumerate(("x", "y", "z")[: pos.dim]):
            coords[name] = ("pose", pos.positions[:, j].copy(), _METRE)
    ori = spec.orientations
    coords["orientation"] = ("orientation", np.arange(len(ori), dtype=np.int64))
    if spec.motion.startswith("planar"):
        theta = {"units": "rad", "long_name": "platform rotation about z"}
        coords["theta"] = ("orientation", ori.thetas.astype(np.float64), theta)
    else:
        rpy = ori.rpys
        for j, name in enumerate(("roll", "pitch", "yaw")):
            attrs = {"units": "rad", "long_name": f"{name} ({_RPY})"}
            coords[name] = ("orientation", rpy[:, j].copy(), attrs)
        quat = {"order": "x y z w", "long_name": f"unit quaternion of the same rotation ({_RPY})"}
        coords["quaternion"] = (("orientation", "quat"), ori.quaternions, quat)
    if spec.distances:
        coords["target"] = ("target", np.arange(spec.n + 1, dtype=np.int64))
    return coords


def _variable_dims(spec: SweepSpec) -> dict[str, tuple[str, ...]]:
    dims = dict.fromkeys(VARIABLES, spec.dims)
    if spec.distances:
        dims["distance"] = (*spec.dims, "target")
    return dims


_DTYPES = {"closure": np.bool_, "valid": np.bool_, "iterations": np.int32, "distance": np.float64}
_VAR_ATTRS = {
    "closure": {"long_name": "wrench-closure (interior of the workspace)"},
    "valid": {"long_name": "pose valid (no zero-length cable)"},
    "iterations": {
        "long_name": "cone-distance outer iterations, summed over the targets computed "
        "(0: decided without one: a certificate, rank W < n, a polar target, an invalid pose)"
    },
    "distance": {
        "long_name": "cone distance of each regular-simplex target (0 = inside), in the "
        "normalised wrench space: force rows per unit tension, moment rows divided by the "
        "store's moment_length attribute",
        "units": "1",
    },
}


def _dataset(robot, spec: SweepSpec, lazy: bool) -> xr.Dataset:
    """The result's Dataset: numpy zeros (``lazy=False``) or zero-strided views (metadata only)."""
    shape = spec.shape
    data_vars = {}
    for name, dims in sorted(_variable_dims(spec).items()):  # sorted: the order Zarr lists them
        full = shape if name != "distance" else (*shape, spec.n + 1)
        dtype = np.dtype(_DTYPES[name])
        fill = np.nan if dtype.kind == "f" else 0
        arr = (
            np.broadcast_to(np.array(fill, dtype=dtype), full)
            if lazy
            else np.full(full, fill, dtype)
        )
        data_vars[name] = (dims, arr, dict(_VAR_ATTRS[name]))
    return xr.Dataset(data_vars, coords=_coords(spec), attrs=_attrs(robot, spec))


# --------------------------------------------------------------------------------------------------
# progress


class _Progress:
    """A tqdm bar on a TTY, plain log lines (at most one per ``interval`` s) otherwise."""

    def __init__(self, mode: str | None, total: int, initial: int, n_chunks: int, stream=None):
        self.stream = stream or sys.stderr
        if mode in (None, False, "none"):
            mode = "none"
        elif mode in (True, "auto"):
            mode = "bar" if getattr(self.stream, "isatty", lambda: False)() else "log"
        self.mode = mode
        self.total, self.done, self.n_chunks = total, initial, n_chunks
        self.start, self.last_log, self.interval = time.monotonic(), 0.0, 2.0
        self.computed = 0
        self.bar = None
        if mode == "bar":
            from tqdm import tqdm

            try:
                size = os.get_terminal_size(self.stream.fileno())
                width, height = size.columns, size.lines
            except (AttributeError, OSError, ValueError):
                width = height = 0
            self.bar = tqdm(
                total=total,
                initial=initial,
                unit="pose",
                unit_scale=True,
                file=self.stream,
                dynamic_ncols=width > 0,
                ncols=None if width > 0 else 100,  # a terminal reporting a 0 × 0 size:
                nrows=None if height > 0 else 24,  # tqdm would hide the bar
                smoothing=0.1,
                desc="sweep",
            )
        elif mode == "log" and initial:
            self._line(f"resuming: {initial} of {total} poses already in the store")

    def _line(self, text: str) -> None:
        print(f"sweep: {text}", file=self.stream, flush=True)

    def update(self, poses: int, chunks_done: int) -> None:
        self.done += poses
        self.computed += poses
        if self.bar is not None:
            self.bar.update(poses)
        elif self.mode == "log":
            now = time.monotonic()
            if now - self.last_log >= self.interval or self.done >= self.total:
                self.last_log = now
                el = now - self.start
                rate = self.computed / el if el > 0 else float("nan")
                eta = (self.total - self.done) / rate if rate > 0 else float("nan")
                self._line(
                    f"{self.done}/{self.total} poses ({100.0 * self.done / self.total:.1f} %), "
                    f"chunk {chunks_done}/{self.n_chunks}, {rate:.0f} poses/s, "
                    f"ETA {_fmt_time(eta)}"
                )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _fmt_time(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = round(seconds)
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


# --------------------------------------------------------------------------------------------------
# running


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by SIGINT or SIGTERM; the chunks already written are kept."""

    def __init__(self, signum: int, done: int = 0, total: int = 0, path=None):
        super().__init__(signum)
        self.signum, self.done, self.total, self.path = signum, done, total, path


class _StopRequest:
    signum: int | None = None


@contextlib.contextmanager
def _graceful_signals():
    """SIGINT/SIGTERM while a sweep runs: finish and write the current chunk, then stop.

    The first signal only records itself (the loop checks between chunks, so the chunk being
    computed is not lost, and no exception is raised asynchronously inside Zarr or a finaliser);
    a second one interrupts at once. Only in the main thread, where handlers can be installed.
    """
    stop = _StopRequest()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def handler(signum, frame):
        if stop.signum is not None:
            raise SweepInterrupted(signum)
        stop.signum = signum

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        for sig, h in previous.items():
            signal.signal(sig, h)


@contextlib.contextmanager
def _threads(workers: int | None):
    """Limit the compiled kernel's threads (numba) to ``workers`` for the duration."""
    if workers is None:
        yield
        return
    try:
        import numba
    except ImportError:  # pragma: no cover
        yield
        return
    previous = numba.get_num_threads()
    numba.set_num_threads(max(1, min(int(workers), numba.config.NUMBA_NUM_THREADS)))
    try:
        yield
    finally:
        numba.set_num_threads(previous)


@dataclass(frozen=True)
class SweepOutcome:
    """What :func:`run` returns: the dataset, its summary, and what this run did."""

    dataset: xr.Dataset
    summary: SweepSummary
    computed_chunks: int
    reused_chunks: int
    path: Path | str | None  # a local path, or the store's fsspec URL


def _open_target(robot, spec: SweepSpec, out, force: bool):
    """The store (created or resumed) or the in-memory result: ``(store, done, fresh, result)``.

    ``fresh``: the store was created by this run (removed again if the run fails before its first
    chunk). ``result``: the in-memory Dataset when ``out`` is None, else None.
    """
    if out is None:
        return None, set(), False, _dataset(robot, spec, lazy=False)
    template = _dataset(robot, spec, lazy=True)
    chunks = {name: spec.chunk_shape for name in VARIABLES}
    if spec.distances:
        chunks["distance"] = (*spec.chunk_shape, spec.n + 1)
    store, resumed = ResultsStore.create_or_resume(
        out, template, chunks, spec.n_chunks, force=force
    )
    return store, store.done(), not resumed, None


def _fill(result: xr.Dataset, spec: SweepSpec, index: int, arrays: dict) -> None:
    region = chunk_region(spec, index)
    for name, values in arrays.items():
        result[name].values[region[name]] = values


def _outcome(spec, store, result, done, todo, computed, t0) -> SweepOutcome:
    elapsed = time.monotonic() - t0
    computed_poses = sum(spec.chunk_poses(i) for i in todo)
    if store is not None:
        store.finalize()
        ds = store.open()
    else:
        result.attrs["complete"] = True
        ds = result
    summ = summary(ds, elapsed=elapsed, computed_poses=computed_poses)
    return SweepOutcome(
        dataset=ds,
        summary=summ,
        computed_chunks=computed,
        reused_chunks=len(done),
        path=None if store is None else store.path,
    )


def run(
    robot,
    spec: SweepSpec,
    *,
    out: str | Path | None = None,
    force: bool = False,
    workers: int | None = None,
    progress: str | bool | None = None,
    scheduler=None,
    retries: int | None = None,
) -> SweepOutcome:
    """Run a sweep in this process, in memory (``out=None``) or into a results store.

    Parameters
    ----------
    robot : CableRobot
    spec : SweepSpec
    out : path or fsspec URL, optional
        The store directory (a URL such as ``s3://bucket/run.zarr`` goes through fsspec, see
        :mod:`cablespan.store`). A store of the same robot (hash) and parameters is resumed: only
        chunks without a completion marker are computed. One of a different sweep is refused
        (:class:`~cablespan.errors.OutputError`) unless ``force``.
    force : bool
        Replace a store of a different sweep.
    workers : int, optional
        Threads of the compiled kernel (default: all cores; on a cluster, per task, default 1).
    progress : {"auto", "bar", "log", "none"} or bool, optional
        ``"auto"``: a tqdm bar on a TTY, log lines otherwise. Default: none.
    scheduler : str or distributed.Client, optional
        Run the chunks as tasks on a Dask cluster instead (``"tcp://host:8786"`` or a connected
        client; needs the ``distributed`` extra): see :func:`cablespan.distributed.run`.
    retries : int, optional
        With ``scheduler``: how often a chunk whose task raised is retried.

    Raises
    ------
    SweepInterrupted
        On SIGINT/SIGTERM; every chunk written so far stays, marked done.
    """
    if scheduler is not None:
        from .distributed import run as run_on_cluster

        return run_on_cluster(
            robot,
            spec,
            scheduler,
            out=out,
            force=force,
            workers=workers,
            progress=progress,
            retries=retries,
        )
    t0 = time.monotonic()
    store, done, fresh, result = _open_target(robot, spec, out, force)
    todo = [i for i in range(spec.n_chunks) if i not in done]
    initial = sum(spec.chunk_poses(i) for i in done)
    bar = _Progress(progress, spec.size, initial, spec.n_chunks)
    computed = 0
    try:
        with _graceful_signals() as stop, _threads(workers):
            for i in todo:
                if stop.signum is not None:
                    raise SweepInterrupted(stop.signum)
                arrays = compute_chunk(robot, spec, i)
                if store is not None:
                    store.write_chunk(i, chunk_region(spec, i), arrays)
                else:
                    _fill(result, spec, i, arrays)
                computed += 1
                fresh = False
                bar.update(spec.chunk_poses(i), len(done) + computed)
    except KeyboardInterrupt as exc:
        bar.close()
        if store is not None and fresh:
            store.remove()  # nothing computed yet: leave nothing behind
        signum = exc.signum if isinstance(exc, SweepInterrupted) else signal.SIGINT
        raise SweepInterrupted(signum, len(done) + computed, spec.n_chunks, out) from None
    except BaseException:
        bar.close()
        if store is not None and fresh:
            store.remove()
        raise
    bar.close()
    return _outcome(spec, store, result, done, todo, computed, t0)


def sweep(
    robot,
    positions=None,
    orientations: Orientations | None = None,
    *,
    kind: str | None = None,
    distances: bool = False,
    out: str | Path | None = None,
    force: bool = False,
    chunk_size: int | None = None,
    workers: int | None = None,
    progress: str | bool | None = None,
    scheduler=None,
    retries: int | None = None,
) -> xr.Dataset:
    """Sweep a robot's workspace; the per-pose results as an :class:`xarray.Dataset`.

    Parameters
    ----------
    robot : CableRobot or path of a robot file
    positions : PositionGrid, PositionList, array_like (N, d), or None
        None: the grid of the robot's default sweep.
    orientations : Orientations, optional
        None: the default sweep's orientation(s) (identity for point masses).
    kind : {"constant", "total", "maximal", "orientation"}, optional
    distances : bool
        Keep the n + 1 cone distances per pose (variable ``distance``).
    out : path or fsspec URL, optional
        Write (or resume) a Zarr results store there and return it opened lazily; without it the
        sweep runs in memory (for small sweeps).
    scheduler : str or distributed.Client, optional
        Run on a Dask cluster (``"tcp://host:8786"``, or a client): each chunk is a task, and the
        workers write into ``out``, which they must all reach (a shared filesystem path or an
        fsspec URL). The default ``chunk_size`` is then
        :data:`cablespan.distributed.DEFAULT_CHUNK_SIZE`.
    force, chunk_size, workers, progress, retries
        See :func:`run` and :class:`SweepSpec`.

    Examples
    --------
    >>> ds = cablespan.sweep("robots/kntu_planar.toml", PositionGrid.from_count(
    ...     [(-1, 1), (-1, 1)], 41))                                     # doctest: +SKIP
    >>> summary(ds).fraction                                             # doctest: +SKIP
    """
    if isinstance(robot, str | os.PathLike):
        from .robot import load_robot

        robot = load_robot(robot)
    if scheduler is not None and chunk_size is None:
        from .distributed import DEFAULT_CHUNK_SIZE as chunk_size
    spec = make_spec(
        robot, positions, orientations, kind=kind, distances=distances, chunk_size=chunk_size
    )
    return run(
        robot,
        spec,
        out=out,
        force=force,
        workers=workers,
        progress=progress,
        scheduler=scheduler,
        retries=retries,
    ).dataset


# --------------------------------------------------------------------------------------------------
# reductions and summary


def total_workspace(ds: xr.Dataset) -> xr.DataArray:
    """Positions closed for every orientation of the set: ``closure.all("orientation")``."""
    return ds["closure"].all("orientation")


def maximal_workspace(ds: xr.Dataset) -> xr.DataArray:
    """Positions closed for at least one orientation: ``closure.any("orientation")``."""
    return ds["closure"].any("orientation")


def constant_workspace(ds: xr.Dataset, orientation: int = 0) -> xr.DataArray:
    """The constant-orientation workspace of orientation index ``orientation``."""
    return ds["closure"].isel(orientation=orientation)


def orientation_workspace(ds: xr.Dataset, position=None) -> xr.DataArray:
    """Which orientations are closed at ``position`` (the nearest swept one), along "orientation".

    Parameters
    ----------
    ds : Dataset of a sweep
    position : array_like, shape (2,) or (3,), optional
        Default: the only position of an orientation-workspace sweep.
    """
    pos_dims = [d for d in ds["closure"].dims if d != "orientation"]
    if position is None:
        if math.prod(ds.sizes[d] for d in pos_dims) != 1:
            raise ValueError("orientation_workspace: give a position (the sweep has several)")
        return ds["closure"].isel(dict.fromkeys(pos_dims, 0))
    p = np.asarray(position, dtype=float).reshape(-1)
    axes = [a for a in ("x", "y", "z") if a in ds.coords]
    if len(p) != len(axes):
        raise ValueError(f"orientation_workspace: expected {len(axes)} coordinates, got {len(p)}")
    if "pose" in ds.dims:
        pts = np.stack([ds[a].values for a in axes], axis=1)
        i = int(np.argmin(np.sum((pts - p) ** 2, axis=1)))
        return ds["closure"].isel(pose=i)
    return ds["closure"].sel(dict(zip(axes, p, strict=True)), method="nearest")


@dataclass(frozen=True)
class SweepSummary:
    """Counts of a sweep for its kind (see :func:`summary`)."""

    robot: str
    motion: str
    kind: str
    positions: int
    orientations: int
    poses: int
    closed: int
    of: int
    closed_poses: int
    invalid_poses: int
    measure: float | None
    measure_unit: str
    elapsed: float | None
    computed_poses: int | None
    complete: bool

    @property
    def fraction(self) -> float:
        return self.closed / self.of if self.of else 0.0

    @property
    def poses_per_s(self) -> float | None:
        if not self.elapsed or self.computed_poses is None:
            return None
        return self.computed_poses / self.elapsed

    def __str__(self) -> str:
        what = "orientations" if self.kind == "orientation" else "positions"
        lines = [
            f"robot      {self.robot} ({self.motion}), {self.kind} workspace"
            + ("" if self.complete else " (INCOMPLETE store)"),
            f"poses      {self.poses} = {self.positions} positions × {self.orientations} "
            f"orientation{'s' if self.orientations != 1 else ''}",
            f"closed     {self.closed} of {self.of} {what} ({100.0 * self.fraction:.2f} %); "
            f"closed poses {self.closed_poses}, invalid poses {self.invalid_poses}",
        ]
        if self.measure is not None:
            lines.append(f"{self.measure_unit:<10} {self.measure:.6g}")
        if self.elapsed is not None:
            rate = self.poses_per_s
            rate_text = f"{rate:.0f} poses/s" if rate else "nothing computed"
            lines.append(
                f"time       {self.elapsed:.2f} s, {rate_text} "
                f"({self.computed_poses} poses computed this run)"
            )
        return "\n".join(lines)


def summary(ds: xr.Dataset, elapsed: float | None = None, computed_poses: int | None = None):
    """Poses, closed count and fraction for the sweep's kind, area/volume, time and speed.

    The closed count is taken over positions for ``constant`` (orientation 0), ``total`` and
    ``maximal``, and over orientations for ``orientation``. The area (planar) or volume (spatial)
    is the closed positions times the grid's cell area/volume (grids only).
    """
    kind = str(ds.attrs.get("kind", "constant"))
    closure = ds["closure"]
    n_orient = int(ds.sizes["orientation"])
    n_pos = int(closure.size // max(n_orient, 1))
    if kind == "orientation":
        reduced = closure.any([d for d in closure.dims if d != "orientation"])
        of = n_orient
    elif kind == "maximal":
        reduced, of = maximal_workspace(ds), n_pos
    elif kind == "total":
        reduced, of = total_workspace(ds), n_pos
    else:
        reduced, of = constant_workspace(ds, 0), n_pos
    closed = int(reduced.sum())
    motion = str(ds.attrs.get("motion", ""))
    measure = None
    unit = "area m²" if motion.startswith("planar") else "volume m³"
    if "pose" not in ds.dims and kind != "orientation":
        axes = [a for a in ("x", "y", "z") if a in ds.dims]
        spacing = []
        for a in axes:
            v = ds[a].values
            spacing.append(float(v[1] - v[0]) if len(v) > 1 else float("nan"))
        cell = math.prod(spacing)
        measure = closed * cell if math.isfinite(cell) else None
    return SweepSummary(
        robot=str(ds.attrs.get("robot_name", "")),
        motion=motion,
        kind=kind,
        positions=n_pos,
        orientations=n_orient,
        poses=int(closure.size),
        closed=closed,
        of=of,
        closed_poses=int(closure.sum()),
        invalid_poses=int((~ds["valid"]).sum()),
        measure=measure,
        measure_unit=unit,
        elapsed=elapsed,
        computed_poses=computed_poses,
        complete=bool(ds.attrs.get("complete", False)),
    )
