"""``python -m cablespan``: the same as the ``cablespan`` command."""

import sys

from .cli import main

sys.exit(main())
