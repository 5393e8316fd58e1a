"""What a results store's readers rely on, verified: chunk checksums, array metadata, markers.

Each completion marker ``_chunks_done/<index>`` holds, as JSON, the sha256 of every Zarr chunk
file its sweep chunk wrote (``{"sha256": {"closure": "…", "valid": null, …}}``; null: Zarr wrote
no file because the chunk is all fill value). The digest is of the file's bytes as stored
(compressed), so checking it reads the files but decodes nothing. A marker written before
checksums existed is empty; its chunk is then read back (decoded) instead.

:func:`chunk_digest` computes a marker's content, :func:`damaged_chunks` checks markers against
the files, :func:`check_arrays` checks the arrays' own metadata (shape, dtype, chunks) against
what the sweep expects, and :func:`verify_store` does it all for a reader (``cablespan plot``),
raising one :class:`~cablespan.errors.OutputError` line that says what is wrong and how to
recover.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
import zarr

from ..errors import OutputError

__all__ = [
    "DamagedStoreError",
    "check_arrays",
    "chunk_digest",
    "damaged_chunks",
    "decode_marker",
    "encode_marker",
    "verify_store",
]

#: How to recover, appended to every damaged-store message.
RECOVER = "run the sweep again with --force to replace it"


class DamagedStoreError(OutputError):
    """A results store that cannot be trusted (damaged metadata, chunks or markers)."""


def arrays(group) -> list[tuple[str, Any]]:
    """The group's arrays; the store's own non-Zarr entries (markers, lock) are not warned of."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Object at .* is not recognized")
        return list(group.arrays())


def _chunk_keys(group, names: Iterable[str], region: dict) -> dict[str, str]:
    """Per variable, the store key of the one Zarr chunk file holding ``region[name]``."""
    keys = {}
    for name in names:
        arr = group[name]
        starts = [s.start or 0 for s in region[name]]
        coords = tuple(int(a) // int(c) for a, c in zip(starts, arr.chunks, strict=True))
        keys[name] = f"{name}/{arr.metadata.encode_chunk_key(coords)}"
    return keys


def chunk_digest(group, names: Iterable[str], region: dict, read: Callable[[str], bytes | None]):
    """sha256 per variable of the chunk file of ``region`` (None where there is no file).

    ``read(key)`` returns the bytes stored under ``key`` (relative to the store root) or None.
    """
    out = {}
    for name, key in _chunk_keys(group, names, region).items():
        raw = read(key)
        out[name] = None if raw is None else hashlib.sha256(raw).hexdigest()
    return out


def encode_marker(digest: dict[str, str | None]) -> bytes:
    return json.dumps({"sha256": dict(sorted(digest.items()))}, separators=(",", ":")).encode()


def decode_marker(raw: bytes) -> dict[str, str | None] | None:
    """The digest of a marker; ``{}`` for a legacy empty marker; None for a garbled one."""
    if not raw.strip():
        return {}
    try:
        value = json.loads(raw)["sha256"]
    except (ValueError, KeyError, TypeError):
        return None
    if not isinstance(value, dict):
        return None
    return value


def damaged_chunks(
    group,
    markers: dict[int, bytes],
    region_of: Callable[[int], dict],
    read: Callable[[str], bytes | None],
) -> dict[int, str]:
    """Chunks whose marker does not match their data: ``{index: why}``.

    ``markers``: marker bytes per chunk index; ``region_of(i)``: the chunk's region per variable.
    """
    bad: dict[int, str] = {}
    names = [k for k, _ in arrays(group)]
    for i, raw in sorted(markers.items()):
        want = decode_marker(raw)
        if want is None:
            bad[i] = "its completion marker is garbled"
            continue
        region = region_of(i)
        if not want:  # legacy marker: read the chunk back
            try:
                for name in names:
                    if name in region:
                        np.asarray(group[name][region[name]])
            except Exception as exc:  # any decoding failure: a damaged chunk
                bad[i] = f"its data cannot be read ({exc.__class__.__name__})"
            continue
        missing = [n for n in want if n not in names]
        if missing:
            bad[i] = f"variable {missing[0]} is missing"
            continue
        have = chunk_digest(group, list(want), region, read)
        wrong = [n for n in want if have[n] != want[n]]
        if wrong:
            bad[i] = f"{wrong[0]} does not match its checksum"
    return bad


def check_arrays(group, expected: dict[str, tuple[tuple[int, ...], Any, tuple[int, ...]]]) -> None:
    """Each variable exists with the (shape, dtype, chunks) given; else a one-line error."""
    for name, (shape, dtype, chunks) in expected.items():
        try:
            arr = group[name]
        except KeyError:
            raise DamagedStoreError(f"variable {name} is missing") from None
        except Exception as exc:
            raise DamagedStoreError(f"{name}/zarr.json is unreadable ({_why(exc)})") from None
        if not isinstance(arr, zarr.Array):
            raise DamagedStoreError(f"{name} is not an array")
        if tuple(arr.shape) != tuple(shape):
            raise DamagedStoreError(f"{name} has shape {tuple(arr.shape)}, expected {tuple(shape)}")
        if np.dtype(arr.dtype) != np.dtype(dtype):
            raise DamagedStoreError(f"{name} has dtype {arr.dtype}, expected {np.dtype(dtype)}")
        if chunks is not None and tuple(arr.chunks) != tuple(chunks):
            raise DamagedStoreError(
                f"{name} has chunks {tuple(arr.chunks)}, expected {tuple(chunks)}"
            )


def _why(exc: BaseException) -> str:
    text = str(exc).splitlines()[0] if str(exc) else ""
    text = text[:120]
    return f"{exc.__class__.__name__}: {text}" if text else exc.__class__.__name__


def open_group(path) -> Any:
    """The store's root group from its own (not consolidated) metadata, or a one-line error."""
    from .store import zarr_store

    try:
        group = zarr.open_group(zarr_store(path), mode="r", use_consolidated=False)
    except Exception as exc:
        raise DamagedStoreError(f"zarr.json is unreadable ({_why(exc)})") from None
    return group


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
    from .store import ResultsStore

    try:
        group = open_group(path)
        attrs = group.attrs.asdict()
        try:
            sweep = json.loads(attrs["sweep"])
        except (KeyError, TypeError, ValueError):
            raise DamagedStoreError("its sweep attribute is unreadable") from None
        if not isinstance(sweep, dict) or "chunk_shape" not in sweep:
            # a dataset saved by xarray itself (no sweep chunks, no markers): its arrays only
            for name in variables:
                try:
                    group[name]
                except KeyError:
                    raise DamagedStoreError(f"variable {name} is missing") from None
                except Exception as exc:
                    raise DamagedStoreError(
                        f"{name}/zarr.json is unreadable ({_why(exc)})"
                    ) from None
            return
        try:
            dims = list(sweep["dims"])
            chunk_shape = [int(c) for c in sweep["chunk_shape"]]
        except (KeyError, TypeError, ValueError):
            raise DamagedStoreError("its sweep attribute is unreadable") from None
        sizes = {}
        for d in dims:
            try:
                coord = group[d]
            except KeyError:
                if d in ("pose",):
                    continue
                raise DamagedStoreError(f"coordinate {d} is missing") from None
            except Exception as exc:
                raise DamagedStoreError(f"{d}/zarr.json is unreadable ({_why(exc)})") from None
            sizes[d] = int(coord.shape[0])
        expected = {}
        for name in variables:
            try:
                arr = group[name]
            except KeyError:
                raise DamagedStoreError(f"variable {name} is missing") from None
            except Exception as exc:
                raise DamagedStoreError(f"{name}/zarr.json is unreadable ({_why(exc)})") from None
            names = list(arr.metadata.dimension_names or ())
            want = tuple(sizes.get(d, arr.shape[k]) for k, d in enumerate(names))
            expected[name] = (want, arr.dtype, None)
            if len(names) < len(dims) or names[: len(dims)] != dims:
                raise DamagedStoreError(f"{name} has dimensions {names}, expected {dims}…")
        check_arrays(group, expected)
        shape = [sizes.get(d) for d in dims]
        if "pose" in dims and shape[dims.index("pose")] is None:
            shape[dims.index("pose")] = int(group[next(iter(expected))].shape[dims.index("pose")])
        grid = [-(-int(s) // c) for s, c in zip(shape, chunk_shape, strict=True)]
        n_chunks = int(np.prod(grid))
        store = ResultsStore(path, n_chunks)
        markers = store.marker_bytes()
        stray = sorted(i for i in markers if i >= n_chunks)
        if stray:
            raise DamagedStoreError(
                f"completion marker {stray[0]} names no chunk of this sweep (0 … {n_chunks - 1})"
            )
        if attrs.get("complete") and len(markers) < n_chunks:
            raise DamagedStoreError(
                f"it says complete but {n_chunks - len(markers)} chunks have no completion marker"
            )
        region_of = store.region_function(dims, chunk_shape, group, shape)
        bad = damaged_chunks(group, markers, region_of, store.read_key)
        if bad:
            i, why = next(iter(bad.items()))
            raise DamagedStoreError(
                f"{len(bad)} chunk(s) damaged (chunk {i}: {why}); run the same cablespan sweep "
                "command to recompute them"
            )
    except DamagedStoreError as exc:
        msg = str(exc)
        if "recompute" not in msg:
            msg += f"; {RECOVER}"
        raise DamagedStoreError(f"{path}: damaged results store: {msg}") from None
