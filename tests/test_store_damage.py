"""Damaged stores (issue 14, item 3): resume recomputes a chunk that does not match its marker's
checksum; damaged metadata, arrays or markers are refused in one line naming ``--force``, by
``sweep`` (resume) and by ``plot``; ``--force`` recovers."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from cablespan.results import DONE_DIR
from store_helpers import run_cli, tree

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
KNTU = str(ROBOTS / "kntu_planar.toml")
ARGS = ["sweep", KNTU, "--count", "8", "--chunk-size", "16", "--progress", "none",
        "--no-rrd", "--no-plots"]  # fmt: skip


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A complete store (64 poses, 4 chunks), written once for the module."""
    d = tmp_path_factory.mktemp("good")
    code, err = run_cli([*ARGS, "--out", str(d / "s.zarr")], d)
    assert code == 0, err
    return d / "s.zarr"


@pytest.fixture
def store(good, tmp_path):
    out = tmp_path / "s.zarr"
    shutil.copytree(good, out)
    return out


def _chunk_file(store: Path, var: str = "closure") -> Path:
    """A chunk file that exists (Zarr writes none for an all-fill chunk)."""
    files = sorted(p for p in (store / var / "c").rglob("*") if p.is_file())
    assert files
    return files[0]


def _one_line(err: str) -> str:
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    return lines[-1]


def test_each_marker_holds_its_chunks_checksums(store):
    import hashlib

    seen = 0
    for i in range(4):  # chunks of (2, 8, 1) poses over the (8, 8, 1) grid: key i/0/0
        marker = json.loads((store / DONE_DIR / str(i)).read_bytes())
        assert set(marker["sha256"]) == {"closure", "valid", "iterations"}
        for var, digest in marker["sha256"].items():
            f = store / var / "c" / str(i) / "0" / "0"
            if digest is None:  # Zarr writes no file for a chunk of fill values only
                assert not f.exists()
            else:
                assert digest == hashlib.sha256(f.read_bytes()).hexdigest()
                seen += 1
    assert seen


@pytest.mark.parametrize("damage", ["truncate", "garbage"])
def test_resume_recomputes_a_damaged_chunk(store, good, tmp_path, damage):
    f = _chunk_file(store)
    raw = f.read_bytes()
    f.write_bytes(raw[: len(raw) // 2] if damage == "truncate" else b"\x00garbage" * 9)
    code, err = run_cli([*ARGS, "--out", str(store)], tmp_path)
    assert code == 0, err
    assert "was damaged (closure does not match its checksum); recomputed" in err
    assert "3 chunks were already in the store, 1 computed now" in err
    assert tree(store) == tree(good)  # repaired byte for byte
    xr.testing.assert_identical(xr.open_zarr(store).load(), xr.open_zarr(good).load())


def test_plot_reports_a_damaged_chunk_in_one_line(store, tmp_path):
    f = _chunk_file(store)
    f.write_bytes(f.read_bytes()[:5])
    code, err = run_cli(["plot", str(store), "--out", str(tmp_path / "figs")], tmp_path)
    assert code == 1
    line = _one_line(err)
    assert f"{store}: damaged results store: 1 chunk(s) damaged (chunk " in line
    assert "closure does not match its checksum" in line and "recompute" in line
    assert not (tmp_path / "figs").exists()  # nothing drawn


def _garbage_root(s: Path) -> None:
    (s / "zarr.json").write_text("{ not json")


def _garbage_closure_meta(s: Path) -> None:
    (s / "closure" / "zarr.json").write_text("garbage")


def _edited_shape(s: Path) -> None:
    meta = json.loads((s / "closure" / "zarr.json").read_text())
    meta["shape"] = [3, 3, 1]
    (s / "closure" / "zarr.json").write_text(json.dumps(meta))


def _deleted_variable(s: Path) -> None:
    shutil.rmtree(s / "valid")


def _stray_marker(s: Path) -> None:
    (s / DONE_DIR / "999").write_bytes(b"")


DAMAGES = {
    "garbage root zarr.json": (_garbage_root, "zarr.json"),
    "garbage closure/zarr.json": (_garbage_closure_meta, "closure/zarr.json is unreadable"),
    "edited shape": (_edited_shape, "closure has shape (3, 3, 1), expected (8, 8, 1)"),
    "deleted variable": (_deleted_variable, "variable valid is missing"),
    "stray marker": (_stray_marker, "completion marker 999 names no chunk of this sweep"),
}


@pytest.mark.parametrize("name", DAMAGES)
def test_damaged_store_is_refused_in_one_line_and_force_recovers(store, good, tmp_path, name):
    damage, what = DAMAGES[name]
    damage(store)
    code, err = run_cli([*ARGS, "--out", str(store)], tmp_path)
    assert code == 1
    line = _one_line(err)
    assert f"{store}: damaged results store" in line or "not a cablespan" in line, line
    assert what in line and "--force" in line, line
    code, err = run_cli(["plot", str(store), "--out", str(tmp_path / "figs")], tmp_path)
    assert code == 1
    line = _one_line(err)
    assert str(store) in line and "damaged" in line and "--force" in line, line
    assert not (tmp_path / "figs").exists()
    code, err = run_cli([*ARGS, "--out", str(store), "--force"], tmp_path)
    assert code == 0, err
    assert tree(store) == tree(good)


def test_complete_store_missing_a_marker_is_not_plotted(store, tmp_path):
    (store / DONE_DIR / "2").unlink()
    code, err = run_cli(["plot", str(store), "--out", str(tmp_path / "figs")], tmp_path)
    assert code == 1 and "1 chunks have no completion marker" in _one_line(err)


def test_legacy_empty_markers_are_checked_by_reading_back(store, good, tmp_path):
    for m in (store / DONE_DIR).iterdir():
        m.write_bytes(b"")  # a store written before markers held checksums
    f = _chunk_file(store)
    f.write_bytes(b"\x01" * 7)
    code, err = run_cli([*ARGS, "--out", str(store)], tmp_path)
    assert code == 0, err
    assert "its data cannot be read" in err and "recomputed" in err
    assert np.array_equal(xr.open_zarr(store).closure.values, xr.open_zarr(good).closure.values)
