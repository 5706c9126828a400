"""The server's worker processes: same answers, errors intact, limits that measure the work."""

from __future__ import annotations

import os
import pickle
import sys
import threading
import time
import types
from pathlib import Path

import pytest

import crosslink
from crosslink.errors import _show
from dashboard import workers


@pytest.fixture
def pool(monkeypatch):
    """A fresh two-worker pool, stopped afterwards."""
    monkeypatch.setenv(workers.WORKERS_ENV, "2")
    workers.shutdown()
    yield
    workers.shutdown()


def _die_once(flag: str) -> int:
    """Kill this worker the first time (as the out-of-memory killer would), then answer."""
    if not Path(flag).exists():
        Path(flag).touch()
        os._exit(9)
    return 42


def _die() -> None:
    os._exit(9)


def test_the_computation_runs_in_another_process(pool):
    assert workers.run(os.getpid) != os.getpid()


def test_a_worker_gives_the_same_numbers_as_the_script_thread(pool):
    here = crosslink.run_study(None, [2]).to_dataframe()
    there = workers.run(crosslink.run_study, None, [2]).to_dataframe()
    assert there.equals(here)


def test_no_workers_means_the_calling_thread(monkeypatch):
    monkeypatch.setenv(workers.WORKERS_ENV, "0")
    assert workers.run(os.getpid) == os.getpid()


@pytest.mark.parametrize("raw", ["-1", "two", "65", "1.5"])
def test_a_bad_worker_count_is_refused_with_its_name(monkeypatch, raw):
    monkeypatch.setenv(workers.WORKERS_ENV, raw)
    with pytest.raises(ValueError, match=f"{workers.WORKERS_ENV} = '{raw}' is invalid"):
        workers.worker_count()


def test_the_default_is_one_worker_per_core(monkeypatch):
    monkeypatch.delenv(workers.WORKERS_ENV, raising=False)
    assert workers.worker_count() == len(os.sched_getaffinity(0))


def test_crosslink_errors_cross_the_process_boundary_intact(pool):
    with pytest.raises(crosslink.InvalidParameterError) as info:
        workers.run(crosslink.run_study, None, None, link_length=-1.0)
    assert info.value.parameter == "link_length" and info.value.value == -1.0
    slow = crosslink.SolverOptions(time_limit=1e-6)
    with pytest.raises(crosslink.ComputationTimeout, match="time limit"):
        workers.run(crosslink.run_study, ["solid_circle"], [2], solver=slow)


@pytest.mark.parametrize(
    "error",
    [
        crosslink.InvalidParameterError("section.t", 0.5, "a number < 0.4 m", "Try 0.2."),
        crosslink.InvalidParameterError("x", float("nan"), "finite"),
        crosslink.NoSolutionError("no equal-area solution"),
        crosslink.IntegrationError("non-finite angles"),
        crosslink.ComputationTimeout("too long"),
        crosslink.CrosslinkError("any"),
    ],
)
def test_every_error_pickles_to_itself(error):
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error)
    assert vars(back).keys() == vars(error).keys()
    assert getattr(back, "parameter", None) == getattr(error, "parameter", None)


def test_an_unpicklable_value_travels_as_its_text():
    error = crosslink.InvalidParameterError("callback", lambda: 0, "a number")
    back = pickle.loads(pickle.dumps(error))
    assert str(back) == str(error)
    assert repr(back.value) == _show(error.value)


def test_a_dead_worker_is_replaced_and_the_call_retried(pool, tmp_path):
    assert workers.run(_die_once, str(tmp_path / "flag")) == 42
    assert workers.run(os.getpid) != os.getpid()  # the new pool works


def test_a_worker_dying_twice_is_a_clear_error(pool):
    with pytest.raises(RuntimeError, match="stopped twice"):
        workers.run(_die)
    assert workers.run(abs, -3) == 3


def test_the_time_limit_counts_the_computation_not_the_queue(pool):
    """Three sessions at once: the third waits for a worker, and its limit still holds.

    Before the workers (issue 10, item 5), three scripts shared one interpreter lock, so
    each computation took three times as long and ran into the limit.
    """
    busy = [threading.Thread(target=workers.run, args=(time.sleep, 3.0)) for _ in range(2)]
    for t in busy:
        t.start()
    time.sleep(0.5)  # both workers asleep
    start = time.perf_counter()
    solver = crosslink.SolverOptions(time_limit=2.0)  # the study itself takes ~0.05 s
    result = workers.run(crosslink.run_study, ["solid_circle"], [1], solver=solver)
    waited = time.perf_counter() - start
    for t in busy:
        t.join()
    assert result.results[0].measures.mpd > 0
    assert waited > 2.0  # it did wait longer than its limit, and was not stopped


def _main_file() -> str | None:
    return getattr(sys.modules["__main__"], "__file__", None)


@pytest.fixture
def page_script(monkeypatch, tmp_path):
    """A page script as Streamlit's ``__main__`` (two workers, none running yet); the file
    that exists once the page has run."""
    script = tmp_path / "page.py"
    marker = tmp_path / "ran"
    script.write_text(f"open({str(marker)!r}, 'w').close()\n")
    page = types.ModuleType("__main__")
    page.__file__ = str(script)
    monkeypatch.setenv(workers.WORKERS_ENV, "2")
    workers.shutdown()
    monkeypatch.setitem(sys.modules, "__main__", page)
    yield marker
    workers.shutdown()


def test_workers_do_not_run_the_page_script(page_script):
    """While a page runs, Streamlit's ``__main__`` is the page; a worker must not import it."""
    assert workers.run(_main_file) is None
    assert not page_script.exists()


def _started_pool(limit: float = 60.0):
    """The pool once :func:`workers.warm`'s thread has started it."""
    deadline = time.monotonic() + limit
    while workers._pool is None and time.monotonic() < deadline:
        time.sleep(0.02)
    return workers._pool


def test_warm_starts_every_worker_in_the_background(page_script):
    """The first page calls warm() before its imports: it returns at once, the pool starts
    with all its workers (none lazily later, which would import the page script), and a
    run then uses them."""
    workers.warm()
    pool = _started_pool()
    assert pool is not None and len(pool._processes) == 2
    pids = {workers.run(os.getpid) for _ in range(8)}
    assert pids <= set(pool._processes) and os.getpid() not in pids
    workers.warm()  # a running pool is left as it is
    assert workers._pool is pool
    assert not page_script.exists()


def test_warm_without_workers_or_with_a_bad_count_starts_nothing(monkeypatch):
    workers.shutdown()
    started, real = [], threading.Thread
    monkeypatch.setattr(workers.threading, "Thread",
                        lambda *a, **k: started.append(k) or real(*a, **k))  # fmt: skip
    for raw in ("0", "many"):
        monkeypatch.setenv(workers.WORKERS_ENV, raw)
        workers.warm()  # a bad count is said where the page first computes, not here
        assert started == [] and workers._pool is None
    with pytest.raises(ValueError, match=f"{workers.WORKERS_ENV} = 'many' is invalid"):
        workers.run(os.getpid)
    monkeypatch.setenv(workers.WORKERS_ENV, "1")
    monkeypatch.setattr(workers, "_get_pool", lambda: None)
    workers.warm()  # the check can fail: with a worker, warm() starts its thread
    assert [k["name"] for k in started] == ["crosslink-warm-workers"]


def test_warm_returns_while_the_pool_is_still_starting(monkeypatch):
    release, entered = threading.Event(), threading.Event()
    real = workers._start

    def slow_start(n: int):
        entered.set()
        release.wait(60)
        return real(n)

    monkeypatch.setenv(workers.WORKERS_ENV, "1")
    monkeypatch.setattr(workers, "_start", slow_start)
    workers.shutdown()
    try:
        workers.warm()  # returns although the pool cannot start until released
        assert entered.wait(60) and workers._pool is None
        release.set()
        assert workers.run(os.getpid) != os.getpid()  # waits for the start, then uses it
    finally:
        release.set()
        workers.shutdown()
