"""Validation of contacts (ValueError) and grasp files (ConfigError): one test per rule."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from cablespan.errors import ConfigError
from cablespan.grasp import Contact, force_closure, load_grasp

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
Q, N = [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]


# --------------------------------------------------------------------------------------------------
# Contact(...)
# --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            dict(kind="SFC", position=Q, normal=N),
            "kind: expected one of FPC, PCwF, SFCl, SFCe, got 'SFC'",
        ),
        (
            dict(kind="FPC", position=[0, 1], normal=N),
            "position: expected 3 finite numbers (shape (3,)), got shape (2,)",
        ),
        (
            dict(kind="FPC", position=[0, math.nan, 1], normal=N),
            "position: expected 3 finite numbers, got [0.0, nan, 1.0]",
        ),
        (
            dict(kind="FPC", position="abc", normal=N),
            "position: expected 3 finite numbers, got the string 'abc'",
        ),
        (
            dict(kind="FPC", position=Q, normal=[0, 0, math.inf]),
            "normal: expected 3 finite numbers, got [0.0, 0.0, inf]",
        ),
        (
            dict(kind="FPC", position=Q, normal=[0, 0, 2]),
            "normal: expected a unit vector (length within 1e-06 of 1), got length 2",
        ),
        (
            dict(kind="FPC", position=Q, normal=[0, 0, 0]),
            "normal: expected a unit vector (length within 1e-06 of 1), got length 0",
        ),
        (
            dict(kind="PCwF", position=Q, normal=N),
            "mu: expected a friction coefficient > 0 for PCwF, got none",
        ),
        (
            dict(kind="PCwF", position=Q, normal=N, mu=0.0),
            "mu: expected a finite number > 0 for PCwF, got 0.0",
        ),
        (
            dict(kind="SFCl", position=Q, normal=N, mu=-1, mu_spin=0.1),
            "mu: expected a finite number > 0 for SFCl, got -1.0",
        ),
        (
            dict(kind="PCwF", position=Q, normal=N, mu="0.5"),
            "mu: expected a number > 0 for PCwF, got '0.5'",
        ),
        (
            dict(kind="FPC", position=Q, normal=N, mu=0.5),
            "mu: expected none for a frictionless contact (FPC), got 0.5",
        ),
        (
            dict(kind="SFCe", position=Q, normal=N, mu=0.5),
            "mu_spin: expected a spin coefficient > 0 (a length) for SFCe, got none",
        ),
        (
            dict(kind="SFCe", position=Q, normal=N, mu=0.5, mu_spin=0.0),
            "mu_spin: expected a finite number > 0 for SFCe, got 0.0",
        ),
        (
            dict(kind="PCwF", position=Q, normal=N, mu=0.5, mu_spin=0.1),
            "mu_spin: expected none for PCwF (only soft fingers SFCl/SFCe resist spin), got 0.1",
        ),
    ],
)
def test_contact_validation(kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        Contact(**kwargs)


def test_normal_within_tolerance_is_renormalised():
    c = Contact("FPC", Q, [0.0, 0.0, -(1 + 5e-7)])
    assert np.linalg.norm(c.normal) == pytest.approx(1.0, abs=1e-15)
    with pytest.raises(ValueError, match=re.escape("got length 1.000002")):
        Contact("FPC", Q, [0.0, 0.0, 1 + 2e-6])


def test_force_closure_needs_contacts():
    with pytest.raises(ValueError, match="contacts: expected at least one Contact, got none"):
        force_closure([])
    with pytest.raises(ValueError, match=r"contacts\[0\]: expected a Contact, got str"):
        force_closure(["C1"])


# --------------------------------------------------------------------------------------------------
# load_grasp(path)
# --------------------------------------------------------------------------------------------------
GOOD = """\
mu = 0.5
mu_spin = 0.03

[[contacts]]
name = "C1"
kind = "PCwF"
position = [0.0, -1.0, 0.0]
normal = [0.0, 1.0, 0.0]

[[contacts]]
name = "C2"
kind = "SFC"
position = [0.0, 1.0, 0.0]
normal = [0.0, -1.0, 0.0]

[[contacts]]
name = "C3"
kind = "FPC"
position = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, -1.0]
"""


def write(tmp_path, text, name="g.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def expect(tmp_path, text, message):
    p = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        load_grasp(p)
    assert str(info.value) == f"{p}: {message}"
    assert "\n" not in str(info.value)


def test_good_file_loads(tmp_path):
    g = load_grasp(write(tmp_path, GOOD))
    assert [c.kind for c in g.contacts] == ["PCwF", "SFCl", "FPC"]
    assert g.contacts[1].mu_spin == 0.03 and g.contacts[0].mu == 0.5
    assert g.name == "g"
    g = load_grasp(write(tmp_path, GOOD), soft_finger_model="elliptic")
    assert g.contacts[1].kind == "SFCe"


def _edit(old, new):
    assert old in GOOD
    return GOOD.replace(old, new)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        pytest.param(
            _edit("normal = [0.0, 0.0, -1.0]", "normal = [0.0, -1.0]"),
            "contacts[2] (C3).normal: expected 3 numbers, got 2",
            id="wrong-length",
        ),
        pytest.param(
            _edit("position = [0.0, 1.0, 0.0]\n", ""),
            "contacts[1] (C2).position: missing key: expected 3 numbers",
            id="missing-key",
        ),
        pytest.param(
            _edit('kind = "FPC"\n', ""),
            "contacts[2] (C3).kind: missing key: expected one of FPC, PCwF, SFCl, SFCe, SFC",
            id="missing-kind",
        ),
        pytest.param(
            _edit('name = "C1"', 'name = "C1"\nfriction = 0.4'),
            "contacts[0] (C1).friction: unknown key: "
            "expected one of kind, mu, mu_spin, name, normal, position",
            id="unknown-contact-key",
        ),
        pytest.param(
            "colour = 3\n" + GOOD,
            "colour: unknown key: "
            "expected one of contacts, description, mu, mu_spin, name, soft_finger_model",
            id="unknown-top-key",
        ),
        pytest.param(
            _edit("position = [0.0, -1.0, 0.0]", "position = [0.0, nan, 0.0]"),
            "contacts[0] (C1).position[1]: expected a finite number, got nan",
            id="nan",
        ),
        pytest.param(
            _edit("position = [0.0, -1.0, 0.0]", 'position = [0.0, "-1", 0.0]'),
            "contacts[0] (C1).position[1]: expected a number, got the string '-1'",
            id="string-in-vector",
        ),
        pytest.param(
            _edit("position = [0.0, -1.0, 0.0]", 'position = "0 -1 0"'),
            "contacts[0] (C1).position: expected 3 numbers, got the string '0 -1 0'",
            id="string-vector",
        ),
        pytest.param(
            _edit('kind = "PCwF"', 'kind = "soft"'),
            "contacts[0] (C1).kind: expected one of FPC, PCwF, SFCl, SFCe, SFC, got 'soft'",
            id="bad-kind",
        ),
        pytest.param(
            _edit('kind = "PCwF"', 'kind = "PCwF"\nmu = 0'),
            "contacts[0] (C1).mu: expected a finite number > 0, got 0",
            id="contact-mu-not-positive",
        ),
        pytest.param(
            _edit("mu = 0.5", "mu = -0.5"),
            "mu: expected a finite number > 0, got -0.5",
            id="mu-not-positive",
        ),
        pytest.param(
            _edit("mu_spin = 0.03", "mu_spin = 0.0"),
            "mu_spin: expected a finite number > 0, got 0.0",
            id="mu-spin-not-positive",
        ),
        pytest.param(
            _edit("mu = 0.5", 'mu = "0.5"'),
            "mu: expected a number > 0, got the string '0.5'",
            id="mu-string",
        ),
        pytest.param(
            _edit('kind = "FPC"', 'kind = "FPC"\nmu = 0.3'),
            "contacts[2] (C3).mu: expected no mu for FPC, got 0.3",
            id="mu-on-fpc",
        ),
        pytest.param(
            _edit('kind = "PCwF"', 'kind = "PCwF"\nmu_spin = 0.1'),
            "contacts[0] (C1).mu_spin: expected no mu_spin for PCwF, got 0.1",
            id="mu-spin-on-pcwf",
        ),
        pytest.param(
            _edit("mu = 0.5\n", ""),
            "contacts[0] (C1).mu: missing key: PCwF needs mu (or a top-level mu)",
            id="missing-mu-without-default",
        ),
        pytest.param(
            _edit("mu_spin = 0.03\n", ""),
            "contacts[1] (C2).mu_spin: missing key: SFCl needs mu_spin (or a top-level mu_spin)",
            id="missing-mu-spin-without-default",
        ),
        pytest.param(
            _edit("normal = [0.0, 1.0, 0.0]", "normal = [0.0, 1.0, 1.0]"),
            "contacts[0] (C1).normal: "
            "expected a unit vector (length within 1e-06 of 1), got length 1.41421356",
            id="non-unit-normal",
        ),
        pytest.param(
            'soft_finger_model = "ellipse"\n' + GOOD,
            "soft_finger_model: expected 'linear' or 'elliptic', got 'ellipse'",
            id="bad-soft-finger-model",
        ),
        pytest.param(
            "mu = 0.5\n", "contacts: missing key: expected [[contacts]] tables", id="no-contacts"
        ),
        pytest.param(
            "contacts = []\n",
            "contacts: expected at least one contact, got none",
            id="empty-contacts",
        ),
        pytest.param(
            "contacts = 3\n",
            "contacts: expected an array of tables [[contacts]], got 3",
            id="contacts-not-tables",
        ),
        pytest.param(
            "  \n",
            "expected a grasp ([[contacts]] tables), got an empty file",
            id="empty-file",
        ),
    ],
)
def test_file_errors_name_the_file_and_the_field(tmp_path, text, message):
    expect(tmp_path, text, message)


def test_invalid_toml(tmp_path):
    p = write(tmp_path, "mu = = 1\n")
    with pytest.raises(ConfigError, match=re.escape(f"{p}: not valid TOML: ")):
        load_grasp(p)


def test_unreadable_file(tmp_path):
    p = tmp_path / "missing.toml"
    with pytest.raises(
        ConfigError, match=re.escape(f"{p}: cannot read the file: it does not exist")
    ):
        load_grasp(p)
    with pytest.raises(ConfigError, match=re.escape(f"{tmp_path}: cannot read the file: ")):
        load_grasp(tmp_path)  # a directory
    binary = tmp_path / "b.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ConfigError, match=re.escape(f"{binary}: cannot read the file: ")):
        load_grasp(binary)


@pytest.mark.parametrize("name", ["gold_ingot_a.toml", "gold_ingot_b.toml"])
def test_shipped_files_match_the_seed_exactly(name):
    """The stored floats are the seed's exact values (sqrt expressions) to the last bit or two."""
    g = load_grasp(ROBOTS / name)
    r3 = math.sqrt(3.0)
    if name == "gold_ingot_a.toml":
        q = [[0, -2, 3 * r3 / 4], [3 / 4, 0, r3 / 2], [0, 2, 3 * r3 / 4], [-3 / 4, 0, r3 / 2]]
        n = [[0, r3 / 2, 0.5], [-r3 / 2, 0, 0.5], [0, -r3 / 2, 0.5], [r3 / 2, 0, 0.5]]
    else:
        q = [
            [0, -1.5, r3 / 2],
            [0, 1.5, r3 / 2],
            [3 * r3 / 8, 0, 3 * r3 / 4],
            [-3 * r3 / 8, 0, 3 * r3 / 4],
        ]
        n = [[0, r3 / 2, 0.5], [0, -r3 / 2, 0.5], [-0.6, 0, -0.8], [0.6, 0, -0.8]]
    for c, qi, ni in zip(g.contacts, q, n, strict=True):
        assert np.allclose(c.position, qi, rtol=0, atol=1e-15)
        assert np.allclose(c.normal, ni, rtol=0, atol=1e-15)
