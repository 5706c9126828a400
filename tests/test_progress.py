"""Long commands show progress on standard error when it is a terminal, and only then.

Issue 23: ``crosslink allocate --cases 1 --epsilon 0.006`` ran 153 s printing nothing.
Each command here runs under a pseudo-terminal (its standard error a terminal, as a person
sees it), then again with its CSV piped to standard output: the CSV must hold no progress.
"""

from __future__ import annotations

import io
import os
import pty
import subprocess
import sys

import pandas as pd
import pytest

COMMANDS = {
    "allocate": ["allocate", "--sections", "solid_circle", "--cases", "3", "--epsilon",
                 "0.006", "--confirm-samples", "1000"],
    "sobol": ["sobol", "--sections", "solid_circle", "--cases", "3", "--samples", "64"],
    "optimise": ["optimise", "--family", "hollow_circle", "--cases", "3", "--objective",
                 "deflection", "--generations", "2", "--population", "4"],
}  # fmt: skip
TIMEOUT = 300  # s


def run_on_a_terminal(args: list[str]) -> tuple[int, str]:
    """Run ``crosslink ARGS`` with its standard error on a pseudo-terminal; what it wrote."""
    master, slave = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "crosslink", *args],
                            stdout=subprocess.DEVNULL, stderr=slave)  # fmt: skip
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # the child closed its end
            break
        if not data:
            break
        chunks.append(data)
    os.close(master)
    return proc.wait(timeout=TIMEOUT), b"".join(chunks).decode(errors="replace")


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_long_command_shows_its_progress_on_a_terminal(name):
    code, err = run_on_a_terminal([*COMMANDS[name], "--out", os.devnull])
    assert code == 0, err
    assert f"\r{name} " in err and "] " in err and "#" in err  # the bar, redrawn in place
    quiet, err = run_on_a_terminal([*COMMANDS[name], "--out", os.devnull, "--quiet"])
    assert quiet == 0 and "#" not in err


@pytest.mark.parametrize("name", list(COMMANDS))
def test_a_piped_csv_holds_no_progress(name):
    proc = subprocess.run([sys.executable, "-m", "crosslink", *COMMANDS[name], "--out", "-"],
                          capture_output=True, text=True, timeout=TIMEOUT)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "#" not in proc.stdout and "\r" not in proc.stdout and "#" not in proc.stderr
    frame = pd.read_csv(io.StringIO(proc.stdout))
    assert len(frame) > 0
