"""Exceptions. Every message names the file (when there is one), the field and what was expected."""

from __future__ import annotations

from pathlib import Path


class CablespanError(Exception):
    """Base class for errors the command line reports as one line and exit status 1."""


class ConfigError(CablespanError, ValueError):
    """A robot or grasp config file is malformed: ``file: location: message``."""

    def __init__(self, path: str | Path | None, location: str | None, message: str):
        self.path = None if path is None else Path(path)
        self.location = location
        self.message = message
        parts = [str(self.path) if self.path is not None else "<config>"]
        if location:
            parts.append(location)
        parts.append(message)
        super().__init__(": ".join(parts))


class ArgumentError(ConfigError):
    """A value passed as an argument (no file involved) is invalid: ``location: message``.

    ``location`` names the parameter (``bounds.x``, ``count``, ``kind``); the message says what was
    expected and what came. A :class:`ConfigError` (with ``path`` None) and so a ``ValueError``.
    """

    def __init__(self, location: str | None, message: str):
        self.path = None
        self.location = location
        self.message = message
        CablespanError.__init__(self, f"{location}: {message}" if location else message)


class OutputError(CablespanError, OSError):
    """An output path cannot be written."""
