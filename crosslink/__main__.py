"""Run the ``crosslink`` command: ``python -m crosslink``."""

import sys

from .cli import main

sys.exit(main())
