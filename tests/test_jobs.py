"""The Design page's runs: each in its own process, with progress, a stop, a queue, a limit."""

from __future__ import annotations

import os
import time

import pytest

import crosslink
from crosslink import gsa
from dashboard import jobs

#: Longest a test waits for a run to end [s] (two shared cores).
WAIT = 120.0


@pytest.fixture(autouse=True)
def clean(monkeypatch):
    """One slot, the default limit; every run stopped afterwards."""
    monkeypatch.setenv(jobs.JOBS_ENV, "1")
    monkeypatch.delenv(jobs.LIMIT_ENV, raising=False)
    yield
    jobs.stop_all()


def finish(job: jobs.Job) -> str:
    deadline = time.monotonic() + WAIT
    while job.poll() not in jobs.ENDED:
        assert time.monotonic() < deadline, f"{job.label} still {job.state}"
        time.sleep(0.05)
    return job.state


def _steps(seconds: float, progress=None) -> str:
    """Four steps of ``seconds / 4`` each, reporting each."""
    for k in range(4):
        time.sleep(seconds / 4)
        if progress is not None:
            progress(k + 1, 4)
    return "finished"


def _niceness(progress=None) -> int:
    return os.nice(0)


def _refuse(progress=None) -> None:
    raise crosslink.InvalidParameterError("samples", 3, "a power of two")


def _defect(progress=None) -> None:
    raise KeyError("oops")


def _die(progress=None) -> None:
    os._exit(9)


def _pid(progress=None) -> int:
    return os.getpid()


def test_a_run_gives_what_the_direct_call_gives():
    args = (crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1], 256, 0)
    job = jobs.submit(jobs.Job("sobol", "Sobol'", gsa.link_sobol, args))
    assert finish(job) == jobs.DONE, job.error
    here = gsa.link_sobol(*args)
    assert job.result.frame().equals(here.frame())
    assert job.fraction == 1.0


def test_a_run_has_a_process_of_its_own_at_a_lower_priority():
    here = os.nice(0)
    job = jobs.submit(jobs.Job("t", "niceness", _niceness))
    assert finish(job) == jobs.DONE
    assert job.result == min(19, here + jobs.NICENESS)
    other = jobs.submit(jobs.Job("t", "pid", _pid))
    assert finish(other) == jobs.DONE
    assert other.result != os.getpid()


def test_progress_is_reported_while_it_runs():
    job = jobs.submit(jobs.Job("t", "steps", _steps, (4.0,)))
    seen = set()
    while job.poll() not in jobs.ENDED:
        seen.add(job.fraction)
        time.sleep(0.05)
    assert job.state == jobs.DONE
    assert {0.25, 0.5, 0.75} & seen, seen  # part-way values, not only 0 and 1
    assert job.result == "finished"


def test_a_stopped_run_ends_at_once_and_frees_its_slot():
    job = jobs.submit(jobs.Job("t", "long", _steps, (60.0,)))
    assert job.poll() == jobs.RUNNING
    pid = job._process.pid
    started = time.monotonic()
    job.stop()
    assert job.state == jobs.STOPPED
    assert time.monotonic() - started < 10  # the process is terminated, not waited for
    with pytest.raises(ProcessLookupError):  # gone (and reaped), not left running
        os.kill(pid, 0)
    assert jobs.running() == 0
    job.stop()  # stopping twice is harmless
    assert job.state == jobs.STOPPED


def test_runs_beyond_the_slots_wait_in_order_and_then_run():
    first = jobs.submit(jobs.Job("t", "first", _steps, (1.0,)))
    second = jobs.submit(jobs.Job("t", "second", _steps, (0.2,)))
    third = jobs.submit(jobs.Job("t", "third", _steps, (0.2,)))
    assert first.state == jobs.RUNNING
    assert (second.state, second.ahead()) == (jobs.QUEUED, 0)
    assert (third.state, third.ahead()) == (jobs.QUEUED, 1)
    third.stop()  # a queued run leaves the queue
    assert third.state == jobs.STOPPED
    assert finish(second) == jobs.DONE
    assert first.state == jobs.DONE
    assert first.ended <= second.started


def test_a_full_queue_refuses_a_run_with_a_message(monkeypatch):
    monkeypatch.setattr(jobs, "MAX_QUEUE", 1)
    jobs.submit(jobs.Job("t", "running", _steps, (30.0,)))
    jobs.submit(jobs.Job("t", "waiting", _steps, (0.1,)))
    with pytest.raises(jobs.JobRefused, match="already has 1 design runs waiting"):
        jobs.submit(jobs.Job("t", "refused", _steps, (0.1,)))


def test_a_crosslink_error_comes_back_as_its_message():
    job = jobs.submit(jobs.Job("t", "bad", _refuse))
    assert finish(job) == jobs.FAILED
    assert job.error == "samples = 3 is invalid: must be a power of two."


def test_an_unexpected_error_is_named_not_hidden():
    job = jobs.submit(jobs.Job("t", "defect", _defect))
    assert finish(job) == jobs.FAILED
    assert "unexpectedly (KeyError: 'oops')" in job.error


def test_a_process_that_dies_is_reported():
    job = jobs.submit(jobs.Job("t", "dies", _die))
    assert finish(job) == jobs.FAILED
    assert "its process stopped (exit code 9)" in job.error


def test_arguments_that_cannot_be_sent_fail_the_run_with_a_message():
    job = jobs.submit(jobs.Job("t", "unpicklable", _steps, (lambda: 0,)))
    assert job.state == jobs.FAILED
    assert "could not start" in job.error
    assert jobs.running() == 0


def test_the_server_stops_a_run_past_its_limit(monkeypatch):
    monkeypatch.setenv(jobs.LIMIT_ENV, "1")
    job = jobs.submit(jobs.Job("t", "too long", _steps, (60.0,)))
    assert finish(job) == jobs.FAILED
    assert f"after 1 s, its limit for one design run ({jobs.LIMIT_ENV})" in job.error
    assert job.seconds < 30


def test_a_run_nobody_polls_still_stops_at_its_limit(monkeypatch):
    """Review finding: the limit was only applied when some session polled."""
    monkeypatch.setenv(jobs.LIMIT_ENV, "1")
    monkeypatch.setattr(jobs, "_keep_up", lambda: None)  # nor the server's thread
    job = jobs.submit(jobs.Job("t", "abandoned", _steps, (30.0,)))
    process = job._process
    pid = process.pid
    deadline = time.monotonic() + 20
    while True:  # no poll(): the run's own alarm must end it
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        if process.exitcode is not None:
            break
        assert time.monotonic() < deadline, "the run outlived its limit unpolled"
        time.sleep(0.2)
    assert job.poll() == jobs.FAILED
    assert f"its limit for one design run ({jobs.LIMIT_ENV})" in job.error


def test_a_bad_setting_refuses_the_run_before_it_is_queued(monkeypatch):
    """Review finding: a failed submit left a run queued, to start later for no one."""
    monkeypatch.setenv(jobs.LIMIT_ENV, "abc")
    with pytest.raises(ValueError, match=jobs.LIMIT_ENV):
        jobs.submit(jobs.Job("t", "never", _steps, (0.1,)))
    monkeypatch.delenv(jobs.LIMIT_ENV)
    assert jobs.running() == 0
    assert jobs._queue == []


def test_outcomes_go_to_a_private_folder():
    """Review finding: a guessable file in the shared /tmp could be planted and unpickled."""
    job = jobs.submit(jobs.Job("t", "pid", _pid))
    folder = os.path.dirname(job._path)
    assert finish(job) == jobs.DONE
    assert os.stat(folder).st_mode & 0o077 == 0  # no one else may read or write it
    assert folder != os.path.dirname(os.path.join(os.sep, "tmp", "x"))


@pytest.mark.parametrize("raw", ["0", "-1", "two", "65", "1.5"])
def test_a_bad_slot_count_is_refused_with_its_name(monkeypatch, raw):
    monkeypatch.setenv(jobs.JOBS_ENV, raw)
    with pytest.raises(ValueError, match=f"{jobs.JOBS_ENV} = '{raw}' is invalid"):
        jobs.slots()


@pytest.mark.parametrize("raw", ["0", "abc", "nan", "1e6"])
def test_a_bad_limit_is_refused_with_its_name(monkeypatch, raw):
    monkeypatch.setenv(jobs.LIMIT_ENV, raw)
    with pytest.raises(ValueError, match=f"{jobs.LIMIT_ENV} = '{raw}' is invalid"):
        jobs.time_limit()


def test_the_default_slots_leave_a_core_to_the_sliders(monkeypatch):
    monkeypatch.delenv(jobs.JOBS_ENV)
    monkeypatch.setattr(jobs.workers, "cpu_count", lambda: 2)
    assert jobs.slots() == 1
    monkeypatch.setattr(jobs.workers, "cpu_count", lambda: 1)
    assert jobs.slots() == 1
    monkeypatch.setattr(jobs.workers, "cpu_count", lambda: 8)
    assert jobs.slots() == 7


# -- one run per session; a session's end ends its run (issue 14 review: a double click
# started a twin that no Stop could reach, and a reloaded tab's run held the slot) ---------
def test_a_second_submission_of_a_session_gets_its_first_run_back():
    first = jobs.submit(jobs.Job("t", "first", _steps, (30.0,), owner="session-a"))
    twin = jobs.submit(jobs.Job("t", "twin", _steps, (30.0,), owner="session-a"))
    assert twin is first
    assert jobs.running() == 1 and jobs._queue == []
    first.stop()
    assert jobs.running() == 0  # nothing else holds the slot
    other = jobs.submit(jobs.Job("t", "other", _steps, (0.2,), owner="session-b"))
    assert other.state == jobs.RUNNING
    assert finish(other) == jobs.DONE


def test_runs_of_different_sessions_queue_as_before():
    a = jobs.submit(jobs.Job("t", "a", _steps, (1.0,), owner="session-a"))
    b = jobs.submit(jobs.Job("t", "b", _steps, (0.2,), owner="session-b"))
    assert (a.state, b.state) == (jobs.RUNNING, jobs.QUEUED)
    assert finish(b) == jobs.DONE and a.state == jobs.DONE


def test_the_run_of_a_session_that_has_gone_is_stopped(monkeypatch):
    here = {"session-a": True, "session-b": True}
    monkeypatch.setattr(jobs, "_sessions", [lambda owner: here.get(owner, False)])
    monkeypatch.setattr(jobs, "GRACE", 0.5)
    monkeypatch.setattr(jobs, "TICK", 0.1)
    job = jobs.submit(jobs.Job("t", "abandoned", _steps, (60.0,), owner="session-a"))
    waiting = jobs.submit(jobs.Job("t", "next", _steps, (0.2,), owner="session-b"))
    time.sleep(1.0)
    assert job.state == jobs.RUNNING  # its session is still there
    here["session-a"] = False  # the tab closes; nobody polls: the server's thread acts
    deadline = time.monotonic() + 20
    while job.state != jobs.STOPPED:
        assert time.monotonic() < deadline, "the orphaned run kept its slot"
        time.sleep(0.05)
    assert "closed or reloaded" in job.error
    # the run that waited behind it (its session still there) starts and ends unpolled
    while waiting.state not in jobs.ENDED:
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert waiting.state == jobs.DONE


def test_a_session_back_within_the_grace_keeps_its_run(monkeypatch):
    """A reconnect (a network blip) must not cost the user the run."""
    here = {"session-a": True}
    monkeypatch.setattr(jobs, "_sessions", [lambda owner: here["session-a"]])
    monkeypatch.setattr(jobs, "GRACE", 2.0)
    monkeypatch.setattr(jobs, "TICK", 0.1)
    job = jobs.submit(jobs.Job("t", "blip", _steps, (1.5,), owner="session-a"))
    here["session-a"] = False
    time.sleep(0.5)
    here["session-a"] = True
    assert finish(job) == jobs.DONE


def test_a_failing_session_check_stops_no_run(monkeypatch):
    def broken(owner):
        raise RuntimeError("no runtime")

    monkeypatch.setattr(jobs, "_sessions", [broken])
    monkeypatch.setattr(jobs, "GRACE", 0.0)
    job = jobs.submit(jobs.Job("t", "kept", _steps, (0.4,), owner="session-a"))
    assert finish(job) == jobs.DONE


def test_with_no_run_waiting_a_gone_session_has_streamlit_s_reconnect_window(monkeypatch):
    """Review finding: a phone that locked for more than GRACE lost its run, though
    Streamlit keeps the session for it to reconnect. With nobody waiting for the slot the
    run is kept for RECONNECT, then stopped."""
    monkeypatch.setattr(jobs, "_sessions", [lambda owner: False])
    monkeypatch.setattr(jobs, "GRACE", 0.2)
    monkeypatch.setattr(jobs, "RECONNECT", 2.0)
    monkeypatch.setattr(jobs, "TICK", 0.1)
    job = jobs.submit(jobs.Job("t", "locked phone", _steps, (60.0,), owner="session-a"))
    time.sleep(1.0)
    assert job.state == jobs.RUNNING  # past GRACE, nobody waiting: kept
    deadline = time.monotonic() + 20
    while job.state != jobs.STOPPED:
        assert time.monotonic() < deadline, "the orphan outlived the reconnect window"
        time.sleep(0.05)
    assert "closed or reloaded" in job.error


def test_an_outcome_this_process_cannot_read_fails_the_run_not_the_server(monkeypatch):
    """Review finding: an unpickling error other than the three caught (an AttributeError
    for a name this process lacks) escaped _tick and ended the server's thread."""
    import pickle

    def unreadable(*args, **kwargs):
        raise AttributeError("Can't get attribute 'Gone' on <module>")

    monkeypatch.setattr(pickle, "load", unreadable)
    job = jobs.submit(jobs.Job("t", "unreadable", _steps, (0.1,)))
    assert finish(job) == jobs.FAILED
    assert "its process stopped" in job.error
