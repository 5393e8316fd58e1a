"""``python -m cablespan``: the same as the ``cablespan`` command."""

from .cli import entry

entry()
