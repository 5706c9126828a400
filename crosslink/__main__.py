"""Run the ``crosslink`` command: ``python -m crosslink``."""

import sys

from .cli import main

if __name__ == "__main__":  # not when a doctest run imports it
    sys.exit(main())
