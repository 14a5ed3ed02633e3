"""``python -m dynamics.control``: the control lab's command line, ``dynamics.lab.cli``.

The one import of this package from above it: the command keeps its name while the lab it runs sits
over control and identification (pyproject.toml's import contracts name this launcher as their exception).
"""

import sys

from ..lab.cli import main

sys.exit(main())
