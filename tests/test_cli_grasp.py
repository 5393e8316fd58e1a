"""``cablespan grasp FILE``, in-process through ``cablespan.cli.main``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cablespan.cli import main

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def test_grasp_a_verdict(capsys):
    assert main(["grasp", str(ROBOTS / "gold_ingot_a.toml"), "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "gold_ingot_a: NOT force-closure"
    assert out.count("d(w") == 7
    assert "time per force-closure test:" in out


def test_grasp_b_verdict_elliptic(capsys):
    args = ["grasp", str(ROBOTS / "gold_ingot_b.toml"), "--soft-model", "elliptic", "--repeat", "1"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "gold_ingot_b: force-closure"
    assert "C1 SFCe, C2 SFCe, C3 FPC, C4 FPC" in out


def test_json_parses(capsys):
    args = ["grasp", str(ROBOTS / "gold_ingot_b.toml"), "--json", "--targets", "seed"]
    assert main([*args, "--repeat", "2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["closed"] is True
    assert data["distances"] == [0.0] * 7
    assert len(data["iterations"]) == 7 and data["converged"] is True
    assert [c["kind"] for c in data["contacts"]] == ["SFCl", "SFCl", "FPC", "FPC"]
    assert data["time_ms_median"] > 0


def test_bad_file_is_one_line_and_exit_1(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text('[[contacts]]\nname = "C1"\nkind = "FPC"\nposition = [0, 0]\nnormal = [0, 0, 1]\n')
    assert main(["grasp", str(p)]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert lines == [
        f"cablespan grasp: error: {p}: contacts[0] (C1).position: expected 3 numbers, got 2"
    ]


def test_missing_file(tmp_path, capsys):
    p = tmp_path / "nope.toml"
    assert main(["grasp", str(p)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(p) in err[0]


def test_bad_repeat_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["grasp", str(ROBOTS / "gold_ingot_a.toml"), "--repeat", "0"])
    assert info.value.code == 2
    assert "expected an integer N ≥ 1, got '0'" in capsys.readouterr().err
