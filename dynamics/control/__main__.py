"""``python -m dynamics.control``: see ``dynamics.control.cli``."""

import sys

from .cli import main

sys.exit(main())
