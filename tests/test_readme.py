"""The README's examples stay true: its Python block runs and its commands parse."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from cablespan.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_python_example_runs(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    blocks = re.findall(r"```python\n(.*?)```", README, re.S)
    assert blocks
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "True" in out


def cli_lines():
    for block in re.findall(r"```sh\n(.*?)```", README, re.S):
        for line in block.splitlines():
            line = line.split("#", 1)[0].strip()
            if line.startswith("cablespan "):
                yield line


@pytest.mark.parametrize("line", list(cli_lines()))
def test_cli_examples_parse(line):
    # Parsing checks subcommands, flags and argument counts against the real parser.
    args = build_parser().parse_args(shlex.split(line)[1:])
    assert args.command == shlex.split(line)[1]


def test_quick_start_commands_exist():
    assert "make demo" in README and "make test" in README
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^demo:", makefile, re.M) and re.search(r"^test:", makefile, re.M)
    assert "make test" in (ROOT / ".ci" / "run").read_text()


def test_files_the_readme_names_exist():
    """Every repository path the README points a reader to (src/…, scripts/…, robots/…) exists."""
    named = set(
        re.findall(r"`((?:src|scripts|robots|tests)/[\w./-]+\.(?:py|toml|md|json))`", README)
    )
    assert named
    missing = sorted(p for p in named if not (ROOT / p).exists())
    assert not missing, f"README names files that do not exist: {missing}"
