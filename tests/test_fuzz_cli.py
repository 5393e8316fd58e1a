"""Fuzzing the command line with hostile files and arguments (issue 14, "Done when").

Hypothesis builds robot files, grasp files, pose files (CSV and .npy) and sweep arguments, each
with at least one value that must be refused, and runs the CLI in-process through
``cablespan.cli.main``. Every case must end in exit status 1 with exactly one line on stderr
(the error; sweep's progress header aside), no traceback (an exception escaping ``main`` fails
the test, and so does a RuntimeWarning: see pyproject's filterwarnings), its input files unchanged
byte for byte, and nothing else left in its directory (no partial store, recording or figure).

Cases tried (``derandomize=True``: the same cases every run; counted in ``TRIED``): 242 — robot
files 60, grasp files 32, pose CSV 60, pose .npy 30, sweep arguments 60 (at most ``EXAMPLES`` per
test; hypothesis stops early once a strategy's distinct inputs are exhausted).
"""

from __future__ import annotations

import contextlib
import io
import math
import shutil
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cablespan.cli import main

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
KNTU = ROBOTS / "kntu_planar.toml"

EXAMPLES = 60
FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
#: how many cases ran, per test (printed with -s; see the module docstring for the total)
TRIED: dict[str, int] = {}


def _run_case(name: str, files: dict[str, bytes], argv_of) -> None:
    """Write ``files`` in a fresh directory, run ``main(argv_of(dir))`` there, check the rules."""
    TRIED[name] = TRIED.get(name, 0) + 1
    d = Path(tempfile.mkdtemp(prefix="cablespan-fuzz-"))
    try:
        for fname, data in files.items():
            (d / fname).write_bytes(data)
        argv = [str(a) for a in argv_of(d)]
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(argv)
        lines = [ln for ln in err.getvalue().splitlines() if not ln.startswith("sweep ")]
        assert code == 1, (argv, files, err.getvalue())
        assert len(lines) == 1 and ": error: " in lines[0], (argv, err.getvalue())
        assert "Traceback" not in err.getvalue()
        for fname, data in files.items():
            assert (d / fname).read_bytes() == data, f"{fname} changed"
        assert sorted(p.name for p in d.iterdir()) == sorted(files), "partial output left"
    finally:
        shutil.rmtree(d, ignore_errors=True)


# ---- hostile values, as TOML text -------------------------------------------------------------
BAD_NUMBERS = ["nan", "inf", "-inf", "1e300", "-1e300", "1e200", '"1.0"', "true", "[]", "{}",
               "[1.0]", "[[1.0, 2.0]]", "[" * 300 + "]" * 300]  # fmt: skip
BAD_COUNTS = ["0", "-1", "-9223372036854775808", "1.5", '"3"', "nan", "[]", "true"]
BAD_POSITIVE = ["0.0", "-1.0", "nan", "inf", "5e-324", "1e-320", '"0.1"']

ROBOT = """name = "fz"
motion = "planar"
[[cables]]
name = "c1"
anchor = {a1}
attachment = [-0.1, 0.0]
tension = {tension}
[[cables]]
name = "{name2}"
anchor = [1.0, 0.0]
attachment = [0.1, 0.0]
[[cables]]
name = "c3"
anchor = [1.0, 1.0]
attachment = [0.1, 0.0]
[[cables]]
name = "c4"
anchor = [0.0, 1.0]
attachment = [-0.1, 0.0]
[sweep]
x = {x}
y = [0.0, 1.0]
resolution = {resolution}
[sweep.orientations]
kind = "theta_range"
theta_deg = [-10.0, 10.0]
count = {count}
"""
GOOD = {"a1": "[0.0, 0.0]", "tension": "[0.0, 100.0]", "name2": "c2", "x": "[0.0, 1.0]",
        "resolution": "0.25", "count": "3"}  # fmt: skip


@st.composite
def robot_texts(draw) -> str:
    fields = dict(GOOD)
    field = draw(st.sampled_from(sorted(GOOD)))
    bad = draw(
        st.sampled_from(
            {
                "a1": [f"[{v}, 0.0]" for v in BAD_NUMBERS] + ["[0.0]", "[0.0, 0.0, 0.0]"],
                "tension": [f"[{v}, 100.0]" for v in BAD_NUMBERS] + ["[5.0, 1.0]", "[-1.0, 1.0]"],
                "name2": ["c1"],  # a duplicate cable name
                "x": [f"[0.0, {v}]" for v in BAD_NUMBERS] + ["[1.0, 0.0]"],
                "resolution": BAD_POSITIVE,
                "count": BAD_COUNTS,
            }[field]
        )
    )
    fields[field] = bad
    text = ROBOT.format(**fields)
    if draw(st.booleans()):  # and sometimes garbage bytes or a cut appended
        text = draw(st.sampled_from([text + "\x00\xff", text[: len(text) // 2] + "= [", text]))
    return text


@FUZZ
@given(text=robot_texts(), command=st.sampled_from(["info", "check", "sweep"]))
def test_fuzz_robot_files(text, command):
    def argv(d):
        rest = {"info": [], "check": ["--position", "0.5", "0.5"]}.get(
            command, ["--out", d / "s.zarr", "--progress", "none"]
        )
        return [command, d / "r.toml", *rest]

    _run_case("robot files", {"r.toml": text.encode("utf-8", "surrogateescape")}, argv)


GRASP = """name = "g"
mu = {mu}
[[contacts]]
name = "C1"
kind = "{kind}"
position = {position}
normal = [0.0, 0.0, 1.0]
[[contacts]]
name = "{name2}"
kind = "PCwF"
position = [1.0, 0.0, 0.0]
normal = {normal}
"""
GRASP_GOOD = {"mu": "0.5", "kind": "PCwF", "position": "[0.0, 0.0, 0.0]", "name2": "C2",
              "normal": "[0.0, 1.0, 0.0]"}  # fmt: skip


@FUZZ
@given(data=st.data())
def test_fuzz_grasp_files(data):
    fields = dict(GRASP_GOOD)
    field = data.draw(st.sampled_from(sorted(GRASP_GOOD)))
    fields[field] = data.draw(
        st.sampled_from(
            {
                "mu": ["0.0", "-1.0", "nan", "inf", '"0.5"', "1e300", "1e7", "true", "[0.5]"],
                "kind": ["XYZ", "", "pcwf", "FPC\u0000"],
                "position": [f"[{v}, 0.0, 0.0]" for v in BAD_NUMBERS] + ["[0.0, 0.0]"],
                "name2": ["C1"],  # a duplicate contact name
                "normal": ["[0.0, 0.0, 0.0]", "[nan, 0.0, 1.0]", "[1e300, 0.0, 0.0]", "[]"],
            }[field]
        )
    )
    text = GRASP.format(**fields)
    _run_case("grasp files", {"g.toml": text.encode()}, lambda d: ["grasp", d / "g.toml"])


# ---- pose files -------------------------------------------------------------------------------
BAD_CELLS = ["nan", "inf", "-inf", "1_0", "0x10", "", "abc", "1e400", "1,5", '"', "--1", "1e"]
GOOD_CELLS = ["0.1", "0.5", "-0.25", "1e-3", "0"]


@st.composite
def csv_texts(draw) -> str:
    header = draw(st.sampled_from(["x,y", "x,y,theta", "x,y,t", "x,x,y", "x,y,q", ""]))
    width = max(len(header.split(",")) if header else 2, 1)
    rows = draw(
        st.lists(
            st.lists(st.sampled_from(GOOD_CELLS), min_size=width, max_size=width),
            min_size=1,
            max_size=4,
        )
    )
    i = draw(st.integers(0, len(rows) - 1))
    j = draw(st.integers(0, width - 1))
    cell = draw(st.sampled_from([*BAD_CELLS, "EXTRA", "DROP"]))
    row = list(rows[i])
    if cell == "EXTRA":
        row.append("0.1")
    elif cell == "DROP":
        row.pop()
    else:
        row[j] = cell
    rows[i] = row
    lines = ([header] if header else []) + [",".join(r) for r in rows]
    text = "\n".join(lines) + "\n"
    return text


@FUZZ
@given(text=csv_texts(), command=st.sampled_from(["sweep", "record"]))
def test_fuzz_pose_csv(text, command):
    def argv(d):
        if command == "record":
            return ["record", KNTU, "--poses", d / "p.csv", "--out", d / "p.rrd"]
        return ["sweep", KNTU, "--poses", d / "p.csv", "--out", d / "s.zarr",
                "--progress", "none"]  # fmt: skip

    _run_case("pose files", {"p.csv": text.encode()}, argv)


NPY_BAD = [
    np.ones((2, 2), complex),
    np.array([["1", "2"]]),
    np.array([[True, False]]),
    np.zeros((3,)),
    np.zeros((2, 4)),
    np.zeros((0, 2)),
    np.zeros((1, 2, 2)),
    np.array([[np.nan, 0.0]]),
    np.array([[1e300, 0.0]]),
    np.array([[0.0, np.inf]]),
]


@settings(FUZZ, max_examples=40)
@given(k=st.integers(0, len(NPY_BAD) - 1), garble=st.sampled_from([None, "cut", "object"]))
def test_fuzz_pose_npy(k, garble):
    buf = io.BytesIO()
    arr = NPY_BAD[k]
    if garble == "object":
        np.save(buf, np.array([[1.0, None]], dtype=object), allow_pickle=True)
    else:
        np.save(buf, arr)
    raw = buf.getvalue()
    if garble == "cut":
        raw = raw[: len(raw) - 3]
    _run_case(
        "pose npy",
        {"p.npy": raw},
        lambda d: ["sweep", KNTU, "--poses", d / "p.npy", "--out", d / "s.zarr"],
    )


# ---- sweep arguments --------------------------------------------------------------------------
FLOAT_FLAGS = {
    "--theta-deg": 1,
    "--theta-range-deg": 3,
    "--resolution": 1,
    "--x": 2,
    "--y": 2,
    "--at": 2,
}
#: argparse reads "-inf" and "-1e+300" as options (a usage error, exit 2, before cablespan sees
#: them), so the negative values are the ones it reads as numbers
BAD_FLOATS = [math.nan, math.inf, 1e300, 0.0, -1.0, -0.5, 1e-300, 5e-324]


@FUZZ
@given(data=st.data())
def test_fuzz_sweep_arguments(data):
    flag = data.draw(st.sampled_from(sorted(FLOAT_FLAGS)))
    values = [0.5] * FLOAT_FLAGS[flag]
    k = data.draw(st.integers(0, len(values) - 1))
    bad = data.draw(st.sampled_from(BAD_FLOATS))
    if flag == "--theta-deg" and math.isfinite(bad):
        bad = math.nan  # any finite angle is a valid sweep
    if flag == "--at" and math.isfinite(bad) and abs(bad) < 1e10:
        bad = math.nan  # an in-range position is a valid sweep
    if flag == "--resolution" and math.isfinite(bad) and bad > 1.0:
        bad = 0.0  # a step wider than the box is a valid one-point grid
    if flag == "--theta-range-deg" and k < 2 and math.isfinite(bad):
        k = 2  # a finite range is valid: spoil the count instead
    if flag in ("--x", "--y") and math.isfinite(bad) and abs(bad) < 1e10:
        values, k = [1.0, 0.0], 0  # min > max
        bad = 1.0
    values[k] = bad
    extra = ["--kind", "orientation", "--theta-range-deg", "0", "10", "3"] if flag == "--at" else []
    _run_case(
        "sweep arguments",
        {},
        lambda d: [
            "sweep",
            KNTU,
            flag,
            *map(repr, values),
            *extra,
            "--out",
            d / "s.zarr",
            "--progress",
            "none",
        ],
    )
