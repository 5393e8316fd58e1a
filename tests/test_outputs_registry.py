"""The writer registry: the outputs are found by name or extension, and a new one plugs in."""

from __future__ import annotations

from pathlib import Path

import pytest

from cablespan import outputs
from cablespan.outputs import register_writer, write, writer, writer_for, writers


def test_the_shipped_writers_are_registered():
    assert {"rerun", "figures"} <= set(writers())
    assert writer_for("out/run.rrd").name == "rerun"
    assert writer("figures").target == "directory" and ".svg" in writer("figures").extensions
    with pytest.raises(ValueError, match=r"no writer for extension '\.xyz'"):
        writer_for("run.xyz")
    with pytest.raises(ValueError, match="writer: expected one of"):
        writer("nope")


def test_a_new_writer_plugs_in_without_the_core_knowing_it(tmp_path):
    def write_text(robot, ds, path, *, note=""):
        path = Path(path)
        path.write_text(f"{robot} {ds} {note}")
        return [path]

    register_writer("text", (".txt",), write_text, description="a test writer")
    try:
        (path,) = write("text", "robot", "ds", tmp_path / "a.txt", note="hi")
        assert path.read_text() == "robot ds hi"
        assert writer_for(tmp_path / "b.TXT").name == "text"
    finally:
        outputs.registry._WRITERS.pop("text")
