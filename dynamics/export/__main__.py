"""``python -m dynamics.export``: see ``dynamics.export.cli``."""

import sys

from .cli import main

sys.exit(main())
