"""``python -m trackcalc.cli``: the ``trackcalc`` command, as the console script runs it."""

import sys

from . import main

sys.exit(main())
