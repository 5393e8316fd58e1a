"""Grasp files: the TOML format of a grasp, read and validated into a
:class:`~cablespan.grasp.contacts.Grasp` (:func:`load_grasp`, :func:`parse_grasp`).

Every error is one :class:`~cablespan.errors.ConfigError` line naming the file, the contact and
the field. The contacts themselves, their kinds and the force-closure test:
:mod:`cablespan.grasp.contacts`.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from pathlib import Path

from ..errors import ConfigError
from ..model.schema import describe
from ..poses import MAX_LENGTH
from .contacts import (
    CONTACT_KINDS,
    MAX_COEFFICIENT,
    SOFT_FINGER_MODELS,
    USES_MU,
    USES_MU_SPIN,
    Contact,
    Grasp,
)

__all__ = ["load_grasp", "parse_grasp"]

_TOP_KEYS = {"name", "description", "mu", "mu_spin", "soft_finger_model", "contacts"}
_CONTACT_KEYS = {"name", "kind", "position", "normal", "mu", "mu_spin"}
_FILE_KINDS = (*CONTACT_KINDS, "SFC")


def load_grasp(path: str | Path, *, soft_finger_model: str | None = None) -> Grasp:
    """Read and validate a grasp TOML file.

    Parameters
    ----------
    path : str or Path
    soft_finger_model : {"linear", "elliptic"}, optional
        Overrides the file's ``soft_finger_model`` and the model of *every* soft finger in it
        (including contacts written as "SFCl"/"SFCe").

    Returns
    -------
    Grasp

    Raises
    ------
    ConfigError
        ``file: location: message`` naming the contact and field, e.g.
        ``grasp.toml: contacts[2] (C3).normal: expected 3 numbers, got 2``.

    Notes
    -----
    File format::

        name = "gold_ingot_b"             # optional
        description = "..."               # optional
        mu = 0.5                          # optional default μ for contacts with friction
        mu_spin = 0.03                    # optional default μ_s (m) for soft fingers
        soft_finger_model = "linear"      # optional, "linear" (SFCl) or "elliptic" (SFCe)

        [[contacts]]
        name = "C1"                       # optional, default "C<k>"
        kind = "SFC"                      # FPC, PCwF, SFCl, SFCe, or SFC (use soft_finger_model)
        position = [0.0, -1.5, 0.8660254037844386]
        normal = [0.0, 0.8660254037844386, 0.5]
        mu = 0.5                          # optional, overrides the default
        mu_spin = 0.03                    # optional, overrides the default

    Defaults ``mu``/``mu_spin`` apply only to the kinds that use them; a per-contact ``mu`` on an
    FPC (or ``mu_spin`` on an FPC/PCwF) is an error.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(path, None, "cannot read the file: it does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(path, None, f"cannot read the file: {exc}") from None
    return parse_grasp(text, path=path, soft_finger_model=soft_finger_model)


def parse_grasp(
    text: str, *, path: str | Path | None = None, soft_finger_model: str | None = None
) -> Grasp:
    """Parse grasp TOML ``text`` (see :func:`load_grasp`); ``path`` only names it in errors."""
    if not text.strip():
        raise ConfigError(path, None, "expected a grasp ([[contacts]] tables), got an empty file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, None, f"not valid TOML: {exc}") from None
    except RecursionError:  # arrays or tables nested thousands deep
        raise ConfigError(path, None, "not valid TOML: values nested too deeply") from None
    except ValueError:  # tomllib's int() of an integer past Python's 4300 digits
        raise ConfigError(
            path, None, "expected numbers of at most 4300 digits, got a longer integer"
        ) from None

    _reject_unknown(data, _TOP_KEYS, path, None)
    name = _get_str(data, "name", path, None, default=path.stem if path else "grasp")
    description = _get_str(data, "description", path, None, default="")
    mu_default = _get_coefficient(data, "mu", path, None)
    spin_default = _get_coefficient(data, "mu_spin", path, None)
    file_model = _get_str(data, "soft_finger_model", path, None, default="linear")
    if file_model not in SOFT_FINGER_MODELS:
        raise ConfigError(
            path, "soft_finger_model", f"expected 'linear' or 'elliptic', got {file_model!r}"
        )
    if soft_finger_model is not None and soft_finger_model not in SOFT_FINGER_MODELS:
        raise ConfigError(
            path,
            "soft_finger_model",
            f"expected 'linear' or 'elliptic' (override), got {soft_finger_model!r}",
        )
    model = soft_finger_model or file_model

    if "contacts" not in data:
        raise ConfigError(path, "contacts", "missing key: expected [[contacts]] tables")
    raw = data["contacts"]
    if not isinstance(raw, list) or not all(isinstance(c, Mapping) for c in raw):
        raise ConfigError(
            path, "contacts", f"expected an array of tables [[contacts]], got {describe(raw)}"
        )
    if not raw:
        raise ConfigError(path, "contacts", "expected at least one contact, got none")

    contacts, names = [], []
    for i, entry in enumerate(raw):
        cname = entry.get("name", f"C{i + 1}")
        where = f"contacts[{i}] ({cname})" if isinstance(cname, str) else f"contacts[{i}]"
        _reject_unknown(entry, _CONTACT_KEYS, path, where)
        cname = _get_str(entry, "name", path, where, default=f"C{i + 1}")
        if cname in names:
            j = names.index(cname)
            raise ConfigError(
                path, f"{where}.name", f"duplicate contact name {cname!r} (also contacts[{j}])"
            )
        if "kind" not in entry:
            raise ConfigError(
                path, f"{where}.kind", f"missing key: expected one of {', '.join(_FILE_KINDS)}"
            )
        kind = entry["kind"]
        if not isinstance(kind, str) or kind not in _FILE_KINDS:
            raise ConfigError(
                path, f"{where}.kind", f"expected one of {', '.join(_FILE_KINDS)}, got {kind!r}"
            )
        soft = kind in ("SFC", "SFCl", "SFCe")
        if kind == "SFC" or (soft and soft_finger_model is not None):
            kind = SOFT_FINGER_MODELS[model]
        position = _get_vector3(entry, "position", path, where)
        normal = _get_vector3(entry, "normal", path, where)
        mu = _get_coefficient(entry, "mu", path, where)
        mu_spin = _get_coefficient(entry, "mu_spin", path, where)
        if mu is not None and kind not in USES_MU:
            raise ConfigError(path, f"{where}.mu", f"expected no mu for {kind}, got {mu!r}")
        if mu_spin is not None and kind not in USES_MU_SPIN:
            raise ConfigError(
                path, f"{where}.mu_spin", f"expected no mu_spin for {kind}, got {mu_spin!r}"
            )
        if kind in USES_MU and mu is None:
            mu = mu_default
            if mu is None:
                raise ConfigError(
                    path, f"{where}.mu", f"missing key: {kind} needs mu (or a top-level mu)"
                )
        if kind in USES_MU_SPIN and mu_spin is None:
            mu_spin = spin_default
            if mu_spin is None:
                raise ConfigError(
                    path,
                    f"{where}.mu_spin",
                    f"missing key: {kind} needs mu_spin (or a top-level mu_spin)",
                )
        try:
            contact = Contact(kind, position, normal, mu=mu, mu_spin=mu_spin)
        except ValueError as exc:
            field, _, message = str(exc).partition(": ")
            raise ConfigError(path, f"{where}.{field}", message) from None
        contacts.append(contact)
        names.append(cname)
    return Grasp(
        name=name,
        contacts=tuple(contacts),
        contact_names=tuple(names),
        description=description,
        soft_finger_model=model,
        path=None if path is None else Path(path),
    )


def _reject_unknown(table: Mapping, allowed: set[str], path, where: str | None) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        loc = unknown[0] if where is None else f"{where}.{unknown[0]}"
        raise ConfigError(path, loc, f"unknown key: expected one of {', '.join(sorted(allowed))}")


def _get_str(table: Mapping, key: str, path, where: str | None, *, default: str) -> str:
    if key not in table:
        return default
    value = table[key]
    if not isinstance(value, str):
        loc = key if where is None else f"{where}.{key}"
        raise ConfigError(path, loc, f"expected a string, got {describe(value)}")
    return value


def _get_coefficient(table: Mapping, key: str, path, where: str | None) -> float | None:
    if key not in table:
        return None
    value = table[key]
    loc = key if where is None else f"{where}.{key}"
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(path, loc, f"expected a number > 0, got {describe(value)}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not (math.isfinite(x) and x > 0.0):
        raise ConfigError(path, loc, f"expected a finite number > 0, got {_shown(value)}")
    if x > MAX_COEFFICIENT:
        raise ConfigError(
            path, loc, f"expected a friction coefficient ≤ {MAX_COEFFICIENT:g}, got {x!r}"
        )
    return x


def _shown(x: int | float) -> str:
    """A number as a message shows it: an integer too large for a float (or for ``repr``,
    past Python's 4300 digits) by its size."""
    if isinstance(x, int) and abs(x) >= 2**1024:
        digits = int(x.bit_length() * math.log10(2)) + 1
        return f"{'-' if x < 0 else ''}an integer of about {digits} digits"
    return repr(x)


def _get_vector3(table: Mapping, key: str, path, where: str) -> list[float]:
    loc = f"{where}.{key}"
    if key not in table:
        raise ConfigError(path, loc, "missing key: expected 3 numbers")
    value = table[key]
    if not isinstance(value, list):
        raise ConfigError(path, loc, f"expected 3 numbers, got {describe(value)}")
    if len(value) != 3:
        raise ConfigError(path, loc, f"expected 3 numbers, got {len(value)}")
    for j, x in enumerate(value):
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ConfigError(path, f"{loc}[{j}]", f"expected a number, got {describe(x)}")
        if isinstance(x, int) and abs(x) >= 2**1024:  # beyond the floats: not converted
            raise ConfigError(
                path, f"{loc}[{j}]", f"expected a number within ±{MAX_LENGTH:g}, got {_shown(x)}"
            )
        if not math.isfinite(x):
            raise ConfigError(path, f"{loc}[{j}]", f"expected a finite number, got {x!r}")
    return [float(x) for x in value]
