"""Interoperability: robot models to and from other tools.

Only :mod:`cablespan.interop.caspr` for now (CASPR's bodies and cables XML, darwinlau/CASPR).
"""

from __future__ import annotations

from .caspr import (
    CasprCable,
    CasprModel,
    ImportedRobot,
    OutputExistsError,
    export_caspr,
    import_caspr,
    read_caspr,
    robot_to_caspr,
    write_text_atomic,
)

__all__ = [
    "CasprCable",
    "CasprModel",
    "ImportedRobot",
    "OutputExistsError",
    "export_caspr",
    "import_caspr",
    "read_caspr",
    "robot_to_caspr",
    "write_text_atomic",
]
