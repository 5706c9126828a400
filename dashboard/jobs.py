"""Long design runs (Sobol', optimisation, sweeps, allocation), each in a process of its own.

A design run takes seconds to minutes. Run in a session's script thread it would hold the
interpreter lock; run in :mod:`dashboard.workers`' pool it would take a worker from the
sliders of every other session. So each run gets a process of its own:

* at a lower CPU priority (``nice`` +:data:`NICENESS`) and with one BLAS thread, so the
  interactive work of every session (the worker pool, the server's own thread) comes first
  on a shared machine;
* at most :func:`slots` at a time (``CROSSLINK_DESIGN_JOBS``, default one fewer than the
  CPU cores, at least one); the others wait in a first-come queue of at most
  :data:`MAX_QUEUE` and are told how many runs are ahead of them;
* reporting its progress through a shared number, which the page polls;
* stopped at once by its session (the process is terminated), and after :func:`time_limit`
  seconds (``CROSSLINK_DESIGN_LIMIT``, default 600) by its own alarm, whether or not a
  session still polls it;
* one at a time per session: a run carries its session's id (its ``owner``), and a second
  submission from the same session (a double click on Run) returns the run it already has;
* stopped when its session has ended (a reload, a closed tab): :data:`GRACE` seconds after
  the check :func:`watch_sessions` installs first says so if another run waits for its
  slot, else after :data:`RECONNECT` seconds (a session that reconnects keeps its run); a
  thread of the server's keeps the runs up to date while any is queued or running, whether
  or not a page polls.

A run's outcome (its result, or the message of a :class:`crosslink.CrosslinkError`) comes
back as a pickle in a file of the server's own temporary folder (mode 0700, so no other
user can plant one, named ``crosslink-runs-<pid>-…``), read once and removed. The folder is
removed when the server exits; a server that was killed leaves its folder, which the next
server's first run removes (a folder whose server's process is gone). A run's process ends
as soon as its server does (:func:`dashboard.workers.lifeline`). No Streamlit here: the
Design page (``pages/design.py``) draws the progress and the results.
"""

from __future__ import annotations

import atexit
import contextlib
import dataclasses
import glob
import itertools
import multiprocessing
import os
import pickle
import shutil
import tempfile
import threading
import time
from collections.abc import Callable
from typing import Any

from crosslink.errors import CrosslinkError
from dashboard import workers

#: Environment variable: design runs at a time (default: CPU cores − 1, at least 1).
JOBS_ENV = "CROSSLINK_DESIGN_JOBS"
#: Environment variable: seconds after which the server stops a design run.
LIMIT_ENV = "CROSSLINK_DESIGN_LIMIT"
#: Default of :data:`LIMIT_ENV` [s].
DEFAULT_LIMIT = 600.0
#: How much lower a design run's CPU priority is than the server's (``nice`` increment).
NICENESS = 10
#: Most runs waiting for a slot; beyond, a new run is refused (:class:`JobRefused`).
MAX_QUEUE = 64
#: Seconds a run's session may be gone before the run is stopped, if another run waits
#: for its slot [s].
GRACE = 15.0
#: Seconds it may be gone if no run waits: Streamlit keeps a disconnected session this
#: long for it to reconnect (``server.disconnectedSessionTTL``'s default), so a phone
#: that locked for a minute comes back to its run [s].
RECONNECT = 120.0
#: Seconds between the server thread's updates of the runs while any is queued or running.
TICK = 1.0

#: The states of a run: waiting for a slot, running, and the three ends.
QUEUED, RUNNING, DONE, FAILED, STOPPED = "queued", "running", "done", "failed", "stopped"
ENDED = (DONE, FAILED, STOPPED)


class JobRefused(RuntimeError):
    """The server's queue of design runs is full: the message says so and what to do."""


def slots() -> int:
    """How many design runs may run at once (:data:`JOBS_ENV`).

    Raises
    ------
    ValueError
        If the variable is set to anything but an integer from 1 to 64.
    """
    return workers.env_integer(JOBS_ENV, 1, 64, max(1, workers.cpu_count() - 1))


def time_limit() -> float:
    """Seconds a design run may take before the server stops it (:data:`LIMIT_ENV`) [s].

    Raises
    ------
    ValueError
        If the variable is set to anything but a number of seconds from 1 to 86,400.
    """
    raw = os.environ.get(LIMIT_ENV, "").strip()
    if not raw:
        return DEFAULT_LIMIT
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not 1 <= value <= 86_400:
        raise ValueError(f"{LIMIT_ENV} = {raw!r} is invalid: must be a number of seconds "
                         "from 1 to 86400")  # fmt: skip
    return value


class _OutOfTime(Exception):
    """Raised in a run's process when its own alarm rings (:func:`time_limit`)."""


def _limit_message(limit: float) -> str:
    return (f"stopped by the server after {limit:g} s, its limit for one design run "
            f"({LIMIT_ENV}); ask for fewer samples or generations")  # fmt: skip


def _child(
    fn: Callable[..., Any], args: tuple, kwargs: dict, share: Any, path: str, limit: float
) -> None:
    """A run's process: ``fn(*args, progress=..., **kwargs)``, its outcome pickled to ``path``.

    It keeps its own time limit (an alarm), so a run whose session no longer polls it still
    ends at the limit and frees its slot.
    """
    import signal

    from threadpoolctl import threadpool_limits

    workers.lifeline()  # this process ends with the server

    def ring(signum: int, frame: Any) -> None:
        raise _OutOfTime

    signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, limit)
    os.nice(NICENESS)

    def progress(done: int, total: int) -> None:
        share.value = done / total if total > 0 else 0.0

    try:
        with threadpool_limits(limits=1, user_api="blas"):
            outcome: tuple[str, Any] = (DONE, fn(*args, progress=progress, **kwargs))
    except _OutOfTime:
        outcome = (FAILED, _limit_message(limit))
    except CrosslinkError as err:  # the user's input or its limits: a message for them
        outcome = (FAILED, str(err))
    except Exception as err:  # a defect of ours: the page names it rather than hiding it
        outcome = (FAILED, f"the run failed unexpectedly ({type(err).__name__}: {err})")
    signal.setitimer(signal.ITIMER_REAL, 0)  # done: the alarm must not ring while writing
    part = path + ".part"
    with open(part, "wb") as f:
        try:
            pickle.dump(outcome, f)
        except Exception as err:
            f.seek(0)
            f.truncate()
            pickle.dump((FAILED, f"its result could not be sent back ({err})"), f)
    os.replace(part, path)


@dataclasses.dataclass(eq=False)
class Job:
    """One design run of one session.

    Attributes
    ----------
    kind : str
        Which of the page's runs it is (``"sobol"``, ``"optimise"``, ...).
    label : str
        What it computes, in words, for the progress line.
    fn, args, kwargs
        The computation: ``fn(*args, progress=callback, **kwargs)``, all picklable.
    inputs : Any
        What the page needs to show the result beside the settings it came from.
    owner : str
        The id of the session that submitted it ("" for none): one run per owner.
    state : str
        One of :data:`QUEUED`, :data:`RUNNING`, :data:`DONE`, :data:`FAILED`,
        :data:`STOPPED`.
    result : Any
        ``fn``'s return value, once :data:`DONE`.
    error : str
        Why it failed or stopped, once :data:`FAILED` or :data:`STOPPED`.
    """

    kind: str
    label: str
    fn: Callable[..., Any]
    args: tuple = ()
    kwargs: dict = dataclasses.field(default_factory=dict)
    inputs: Any = None
    owner: str = ""
    state: str = QUEUED
    result: Any = None
    error: str = ""
    submitted: float = dataclasses.field(default_factory=time.monotonic)
    started: float | None = None
    ended: float | None = None
    _process: Any = dataclasses.field(default=None, repr=False)
    _share: Any = dataclasses.field(default=None, repr=False)
    _path: str = dataclasses.field(default="", repr=False)
    _gone: float | None = dataclasses.field(default=None, repr=False)

    @property
    def fraction(self) -> float:
        """How much of the run is done, as its computation last reported [0 to 1]."""
        if self.state == DONE:
            return 1.0
        return float(self._share.value) if self._share is not None else 0.0

    @property
    def seconds(self) -> float:
        """How long it has run (or ran) [s]; 0 while queued."""
        if self.started is None:
            return 0.0
        return (self.ended or time.monotonic()) - self.started

    def ahead(self) -> int:
        """How many runs are queued before this one (0 unless it is queued)."""
        with _lock:
            return _queue.index(self) if self in _queue else 0

    def poll(self) -> str:
        """Bring the server's runs up to date and return this run's state."""
        _tick()
        return self.state

    def stop(self) -> None:
        """Stop the run now (a queued run leaves the queue); its state becomes stopped."""
        with _lock:
            if self in _queue:
                _queue.remove(self)
            if self.state in ENDED:
                return
            self._end(STOPPED, "stopped before it finished")
            if self in _running:
                _running.remove(self)
        _tick()

    # -- under the module's lock ---------------------------------------------------------
    def _start(self) -> None:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(workers.PRELOAD)
        self._share = context.Value("d", 0.0, lock=False)
        # in this server's own folder (mode 0700): no other user can plant a file to unpickle
        self._path = os.path.join(_folder(), f"run-{next(_numbers)}.pickle")
        self._process = context.Process(
            target=_child, name=f"crosslink-{self.kind}", daemon=True,
            args=(self.fn, self.args, self.kwargs, self._share, self._path, time_limit()),
        )  # fmt: skip
        try:
            with workers.stand_in_main():
                self._process.start()
        except Exception as err:  # e.g. an argument that cannot be pickled
            self._process = None
            self._end(FAILED, f"the run could not start ({type(err).__name__}: {err})")
            return
        self.state, self.started = RUNNING, time.monotonic()

    def _check(self, limit: float) -> None:
        """A running job: take its outcome if its process ended; stop it past the limit."""
        process = self._process
        if process.exitcode is None:
            if self.seconds > limit + 5:  # its own alarm missed (a run stuck in C code)
                self._end(FAILED, _limit_message(limit))
            return
        try:
            with open(self._path, "rb") as f:
                state, value = pickle.load(f)
        except Exception:  # missing, cut short, or naming what this process cannot import
            self._end(FAILED, f"its process stopped (exit code {process.exitcode}) before it "
                      "finished; the server may be short of memory")  # fmt: skip
            return
        if state == DONE:
            self.result = value
            self._end(DONE, "")
        else:
            self._end(FAILED, value)

    def _end(self, state: str, error: str) -> None:
        process = self._process
        if process is not None:
            if process.exitcode is None:
                process.terminate()
                process.join(5)
                if process.exitcode is None:
                    process.kill()
            process.join(5)
            with contextlib.suppress(ValueError):
                process.close()
            self._process = None
        if self._path:
            for path in (self._path, self._path + ".part"):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(path)
        self.state, self.error = state, error
        self.ended = time.monotonic()


_lock = threading.Lock()
_queue: list[Job] = []
_running: list[Job] = []
_numbers = itertools.count(1)
_private: list[str] = []


#: The runs folders' names: the server's process id, then mkdtemp's random part.
FOLDER_PREFIX = "crosslink-runs-"


def _folder() -> str:
    """The server's private folder for the runs' outcomes (made once, mode 0700).

    Made at the first run, when the folders of servers that are gone are removed; removed
    itself when this server exits.
    """
    if not _private:
        remove_stale_folders()
        _private.append(tempfile.mkdtemp(prefix=f"{FOLDER_PREFIX}{os.getpid()}-"))
        atexit.register(_remove_folder)
    return _private[0]


def _remove_folder() -> None:
    """Stop every run and remove this server's runs folder (at exit)."""
    stop_all()
    for folder in _private:
        shutil.rmtree(folder, ignore_errors=True)
    _private.clear()


def _alive(pid: int) -> bool:
    """Whether a process with this id exists (and is not a zombie, on Linux)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive, and not ours anyway
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as f:
            return f.read().rsplit(")", 1)[-1].split()[0] != "Z"
    except OSError:
        return True  # no /proc: kill(pid, 0) is all we know


def remove_stale_folders(folder: str | None = None) -> list[str]:
    """Remove the runs folders, of this user, whose server process is gone; the removed.

    Parameters
    ----------
    folder : str, optional
        Where to look (default: the temporary folder).
    """
    removed = []
    for path in glob.glob(os.path.join(folder or tempfile.gettempdir(), f"{FOLDER_PREFIX}*-*")):
        pid_text = os.path.basename(path)[len(FOLDER_PREFIX):].split("-", 1)[0]
        try:
            info = os.lstat(path)
        except OSError:
            continue
        if (not pid_text.isdigit() or not os.path.isdir(path) or os.path.islink(path)
                or info.st_uid != os.getuid() or _alive(int(pid_text))):  # fmt: skip
            continue
        shutil.rmtree(path, ignore_errors=True)
        removed.append(path)
    return removed


_sessions: list[Callable[[str], bool]] = []
_ticker: list[threading.Thread] = []


def watch_sessions(alive: Callable[[str], bool]) -> None:
    """Install ``alive(owner)``, true while that session lasts (the first call wins).

    The Design page installs Streamlit's; without one, no run is stopped for its session.
    """
    with _lock:
        if not _sessions:
            _sessions.append(alive)


def submit(job: Job) -> Job:
    """Queue a run (it starts at once if a slot is free) and return it.

    If ``job.owner`` already has a run queued or running, that run is returned instead
    and ``job`` is not queued: one run at a time per session.

    Raises
    ------
    JobRefused
        If :data:`MAX_QUEUE` runs are already waiting.
    """
    slots()  # a bad setting is said here, before the run is queued
    time_limit()
    with _lock:
        if job.owner:
            for other in (*_running, *_queue):
                if other.owner == job.owner:
                    return other
        if len(_queue) >= MAX_QUEUE:
            raise JobRefused(f"the server already has {len(_queue)} design runs waiting (at "
                             f"most {MAX_QUEUE}); try again in a minute")  # fmt: skip
        _queue.append(job)
        if not any(t.is_alive() for t in _ticker):
            _ticker[:] = [threading.Thread(target=_keep_up, name="crosslink-design-runs",
                                           daemon=True)]  # fmt: skip
            _ticker[0].start()
    _tick()
    return job


def _keep_up() -> None:
    """The server's thread: :func:`_tick` every :data:`TICK` s while any run is left."""
    while True:
        time.sleep(TICK)
        # a bad setting is said at the next submission; nothing else may end the thread
        # that keeps the runs, or a run would stay "running" for ever
        with contextlib.suppress(Exception):
            _tick()
        with _lock:
            if not _queue and not _running:
                _ticker.clear()
                return


def _orphans() -> list[Job]:
    """Runs whose session has been gone too long (under the lock).

    :data:`GRACE` while another run waits for a slot, :data:`RECONNECT` while none does.
    """
    if not _sessions:
        return []
    alive, now, out = _sessions[0], time.monotonic(), []
    wait = GRACE if _queue else RECONNECT
    for job in (*_running, *_queue):
        if not job.owner:
            continue
        try:
            here = bool(alive(job.owner))
        except Exception:  # a check that fails must not stop anyone's run
            here = True
        if here:
            job._gone = None
        elif job._gone is None:
            job._gone = now
        elif now - job._gone >= wait:
            out.append(job)
    return out


def _tick() -> None:
    """Reap the runs that ended, stop the late and the orphaned, start queued ones.

    Late: past the time limit; orphaned: their session gone for :data:`GRACE` s; started:
    as many as there are free slots.
    """
    limit, free = time_limit(), slots()
    with _lock:
        for job in _orphans():
            if job in _queue:
                _queue.remove(job)
            job._end(STOPPED, "stopped: its page was closed or reloaded")
            if job in _running:
                _running.remove(job)
        for job in list(_running):
            job._check(limit)
            if job.state != RUNNING:
                _running.remove(job)
        while _queue and len(_running) < free:
            job = _queue.pop(0)
            job._start()
            if job.state == RUNNING:
                _running.append(job)


def owned(owner: str) -> Job | None:
    """The run ``owner`` has queued or running, if any (one run at a time per session)."""
    if not owner:
        return None
    with _lock:
        return next((job for job in (*_running, *_queue) if job.owner == owner), None)


def run_and_wait(job: Job, poll: float = 0.2) -> Any:
    """Submit ``job``, wait for its end and return its result (for a download's builder).

    Raises
    ------
    JobRefused
        If the queue is full, or ``job.owner`` already has a run queued or running (one
        long computation per session at a time).
    RuntimeError
        If the run fails or is stopped, with its reason.
    """
    got = submit(job)
    if got is not job:
        raise JobRefused(f"this session already has a run going ({got.label}); one at a time")
    while job.poll() not in ENDED:
        time.sleep(poll)
    if job.state != DONE:
        raise RuntimeError(f"{job.label}: {job.error}")
    return job.result


def running() -> int:
    """How many design runs are running now (for the page and the tests)."""
    with _lock:
        return len(_running)


def stop_all() -> None:
    """Stop every queued and running run (tests; a server that exits ends its runs, daemons)."""
    with _lock:
        jobs = [*_queue, *_running]
    for job in jobs:
        job.stop()
