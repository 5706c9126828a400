"""A design run that only waits, for tests/test_lifecycle.py (importable by a run's process)."""

import time


def wait(seconds: float, progress=None) -> None:
    """Sleep ``seconds`` [s], as a long run would take."""
    time.sleep(seconds)
