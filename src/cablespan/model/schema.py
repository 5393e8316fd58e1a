"""The config files' schema pieces: one-line messages for pydantic validation errors (robot,
geometry, design table), and the types and tables the schemas share (:data:`Num`, :data:`Int`,
:data:`STRICT`, :class:`GridBox`).

Both schemas (:mod:`cablespan.model.config`, :mod:`cablespan.model.shapes`) are strict pydantic
models; their first validation error becomes ``(location, message)`` here, worded the same way
for every file: ``missing required key 'z'``, ``expected a number, got the string 'x'``. The
grasp files (:mod:`cablespan.grasp.files`, read by hand) name a wrong value with the same
:func:`describe`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["STRICT", "GridBox", "Int", "Num", "describe", "pydantic_message"]

#: The schemas' number: a float (TOML's integers too), finite.
Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
#: The schemas' integer (no float, no string).
Int = Annotated[int, Field(strict=True)]
#: Every table of every schema: no unknown key, no coercion.
STRICT = ConfigDict(extra="forbid", strict=True)


class GridBox(BaseModel):
    """A box of positions on a grid: x, y (and z) as [min, max] (m) and the grid's resolution
    (m). A robot file's ``[sweep]`` starts with it, a design table's ``[design.task]`` is it."""

    model_config = STRICT
    x: list[Num]
    y: list[Num]
    z: list[Num] | None = None
    resolution: Num


def describe(value: Any) -> str:
    """A value as a message names it: ``the string 'x'``, ``a list of 3``, ``a table``."""
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return repr(value)


def pydantic_message(err: dict, tag: str, tags: Sequence[str]) -> tuple[tuple, str]:
    """``(location, message)`` of one pydantic error dict (``ValidationError.errors()[i]``).

    ``tag`` and ``tags`` name the discriminator of the schema's tagged union and its values
    (``kind`` of an orientation set, ``shape`` of a geometry); other error kinds keep
    pydantic's own message.
    """
    kind, loc, value = err["type"], tuple(err["loc"]), err.get("input")
    if kind == "missing":
        return loc[:-1], f"missing required key {loc[-1]!r}"
    if kind == "extra_forbidden":
        return loc[:-1], f"unknown key {loc[-1]!r}"
    if kind == "finite_number":
        return loc, f"expected a finite number, got {value!r}"
    if kind in ("float_type", "float_parsing"):
        return loc, f"expected a number, got {describe(value)}"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        return loc, f"expected an integer, got {describe(value)}"
    if kind == "string_type":
        return loc, f"expected a string, got {describe(value)}"
    if kind == "list_type":
        return loc, f"expected a list, got {describe(value)}"
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return loc, f"expected a table, got {describe(value)}"
    if kind == "literal_error":
        expected = err.get("ctx", {}).get("expected", "")
        return loc, f"expected one of {expected}, got {describe(value)}"
    if kind == "union_tag_invalid":
        return (*loc, tag), (
            f"expected {tag} one of {', '.join(map(repr, tags))}, "
            f"got {describe(err.get('ctx', {}).get('tag'))}"
        )
    if kind == "union_tag_not_found":
        return loc, f"missing required key {tag!r} (one of {', '.join(map(repr, tags))})"
    return loc, err["msg"]
