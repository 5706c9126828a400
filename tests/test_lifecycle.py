"""Nothing left running, nothing left behind: the server's children end with it (issue 24).

Reproductions: SIGKILL of the server during a Design run left the forkserver, the resource
tracker and both pool workers alive (still there after 90 s), the run went on to its end and
left its pickle in a runs folder that was never removed, not even after a clean SIGTERM; a
clean SIGTERM or SIGINT logged "Exception ignored … 'NoneType' object has no attribute
'util'".
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import pytest

from dashboard import jobs

ROOT = Path(__file__).resolve().parent.parent


def children_of(pid: int) -> set[int]:
    """Every living descendant of ``pid`` (from /proc)."""
    parents: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = Path(f"/proc/{entry}/stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if fields[0] != "Z":
                parents[int(entry)] = int(fields[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {p for p, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def alive(pids: set[int]) -> set[int]:
    out = set()
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            out.add(pid)
    return out


def wait_gone(pids: set[int], seconds: float) -> set[int]:
    deadline = time.monotonic() + seconds
    while alive(pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return alive(pids)


SERVER = textwrap.dedent("""
    import signal, sys, time
    from dashboard import jobs, workers

    # as Streamlit's server does: SIGTERM ends it like Ctrl-C (SystemExit, atexit runs)
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(0))
    from tests.lifecycle_task import wait

    workers.run(sum, [1, 2])  # the pool's workers
    job = jobs.submit(jobs.Job("wait", "a long run", wait, (600.0,)))  # a run's own process
    while job.poll() != jobs.RUNNING:
        time.sleep(0.05)
    print("ready", flush=True)
    if sys.argv[1] == "run":
        time.sleep(600)
""")


def _server(how: str) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", SERVER, how], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env={**os.environ, "CROSSLINK_WORKERS": "2",
                                 "CROSSLINK_DESIGN_JOBS": "1"})  # fmt: skip
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "ready", proc.stderr.read() if proc.stderr else ""
    return proc


def test_a_killed_server_s_workers_and_runs_are_gone_within_5_s():
    proc = _server("run")
    try:
        family = children_of(proc.pid)
        # the forkserver, the resource tracker, two workers and the run's process
        assert len(family) >= 4, family
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert wait_gone(family, 5.0) == set()
    finally:
        for pid in alive(children_of(proc.pid)):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.slow
@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGINT])
def test_a_clean_stop_ends_everything_quietly_and_removes_the_runs_folder(how):
    proc = _server("run")
    family = children_of(proc.pid)
    folders = set(Path(tempfile.gettempdir()).glob(f"{jobs.FOLDER_PREFIX}{proc.pid}-*"))
    assert len(folders) == 1
    os.kill(proc.pid, how)
    _, err = proc.communicate(timeout=30)
    assert "Exception ignored" not in err and "Error:" not in err.replace("KeyboardInterrupt",
                                                                           ""), err  # fmt: skip
    assert wait_gone(family, 5.0) == set()
    assert not any(f.exists() for f in folders)


@pytest.mark.slow
def test_a_script_that_ends_leaves_nothing_behind():
    proc = _server("end")
    family = children_of(proc.pid)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0 and "Exception ignored" not in err, err
    assert wait_gone(family, 5.0) == set()


def test_the_folders_of_servers_that_are_gone_are_removed(tmp_path):
    gone = multiprocessing.get_context("spawn").Process(target=int)
    gone.start()
    gone.join()
    dead = tmp_path / f"{jobs.FOLDER_PREFIX}{gone.pid}-abc"
    live = tmp_path / f"{jobs.FOLDER_PREFIX}{os.getpid()}-def"
    other = tmp_path / f"{jobs.FOLDER_PREFIX}xyz"  # not ours to judge (an older server's)
    for folder in (dead, live, other):
        folder.mkdir()
        (folder / "run-1.pickle").write_bytes(b"x")
    assert jobs.remove_stale_folders(str(tmp_path)) == [str(dead)]
    assert not dead.exists() and live.exists() and other.exists()


@pytest.mark.slow
def test_ctrl_c_during_a_dask_sweep_is_one_line_and_status_130(tmp_path):
    """Issue 24: Ctrl-C (SIGINT to the process group) printed four workers' tracebacks and
    Dask's warnings; the main process did exit 130 with the CSV untouched."""
    out = tmp_path / "sweep.csv"
    out.write_text("kept\n")
    proc = subprocess.Popen(
        [sys.executable, "-m", "crosslink", "sweep", "--family", "i_beam", "--designs",
         "4096", "--cases", "1", "--scheduler", "local", "--out", str(out)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,  # a process group of its own, as a terminal's job
    )  # fmt: skip
    assert proc.stderr is not None
    seen = ""
    while "1/" not in seen:  # the workers are running chunks
        char = proc.stderr.read(1)
        assert char, "the sweep ended before its first chunk"
        seen += char
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in a terminal sends
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130
    lines = [line for line in err.splitlines() if line.strip() and "chunks" not in line]
    assert lines == ["crosslink: interrupted (Ctrl-C); nothing more was written"], err
    assert out.read_text() == "kept\n"
