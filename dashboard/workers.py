"""A pool of worker processes shared by every session of the server.

Streamlit runs each session's script in a thread of one process, so while one script
integrates, it holds the interpreter lock and every other session waits, and a second core
idles. The dashboard's computations therefore run here, in ``CROSSLINK_WORKERS`` processes
(default: one per CPU core), and the script thread only waits for the answer, which lets go
of the lock. The caches in :mod:`dashboard.compute` stay in the server process, shared by
all sessions as before; a worker only ever sees one computation at a time, so the core's
time limit measures the computation itself, not the queue in front of it.

``CROSSLINK_WORKERS=0`` computes in the script thread instead (one process, as before).

Every child process of the server (these workers, the Design page's runs) ends when the
server does, however it ends: :func:`lifeline` waits in each child on the sentinel of the
process that started it and exits the moment it closes (a SIGKILLed server left its workers
and a run's process going for minutes before). A clean exit shuts the pool down first
(:func:`shutdown`, registered with ``atexit``), so nothing is left to the interpreter's
teardown ("Exception ignored … 'NoneType' object has no attribute 'util'").
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import contextlib
import multiprocessing
import multiprocessing.connection
import multiprocessing.forkserver
import os
import sys
import threading
import time
import types
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")

#: Environment variable: number of worker processes (0: compute in the calling thread).
WORKERS_ENV = "CROSSLINK_WORKERS"
#: Modules a new worker imports before its first task (the forkserver preloads them once):
#: the core, and the SciPy it imports only when it first integrates or solves. Not
#: scipy.stats (0.3 s more, on the first page's critical path: the forkserver imports while
#: the page does, on two cores): a worker imports it at its first sampling method.
PRELOAD = ["crosslink", "crosslink.propagation", "scipy.integrate", "scipy.optimize"]

_lock = threading.Lock()
_pool: cf.ProcessPoolExecutor | None = None
#: How long each worker's first task keeps it busy [s], per worker of the pool, so that each
#: submit at the pool's start finds no idle worker and starts one (a fork from the running
#: forkserver takes milliseconds); checked, and tried once more ten times longer.
_BARRIER = 0.05


def cpu_count() -> int:
    """The CPU cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


_main_lock = threading.Lock()


@contextlib.contextmanager
def stand_in_main() -> Iterator[None]:
    """Start child processes inside this block: they see a ``__main__`` with no file.

    A forkserver (or spawned) child first imports the parent's ``__main__`` from its file,
    and while a page runs, Streamlit's ``__main__`` *is* the page script: the child would
    run the page. Inside this block ``sys.modules["__main__"]`` is a stand-in (one thread
    at a time).
    """
    with _main_lock:
        main = sys.modules["__main__"]
        stand_in = sys.modules["__main__"] = types.ModuleType("__main__")
        try:
            yield
        finally:
            if sys.modules["__main__"] is stand_in:  # not a newer run's, set meanwhile
                sys.modules["__main__"] = main


def worker_count() -> int:
    """How many worker processes to use (``CROSSLINK_WORKERS``, default the CPU count).

    Raises
    ------
    ValueError
        If the variable is set to anything but an integer from 0 to 64.
    """
    return env_integer(WORKERS_ENV, 0, 64, cpu_count())


def env_integer(name: str, low: int, high: int, default: int) -> int:
    """The integer in environment variable ``name`` (``default`` when unset or blank).

    Raises
    ------
    ValueError
        Naming the variable, its text and the valid range, for anything but an integer
        from ``low`` to ``high``.
    """
    raw = os.environ.get(name, "").strip()
    if not raw:
        return default
    if not raw.isdigit() or not low <= int(raw) <= high:
        raise ValueError(f"{name} = {raw!r} is invalid: must be an integer from {low} to {high}")
    return int(raw)


def lifeline() -> None:
    """In a child process: exit as soon as the process that started it is gone.

    A daemon thread waits on the parent's sentinel (for a forkserver child, the pipe its
    parent wrote the task to, which closes with the parent, even when it is SIGKILLed),
    then ends this process at once. Outside a child it does nothing.
    """
    parent = multiprocessing.parent_process()
    if parent is None or parent.sentinel is None:
        return

    def watch(sentinel: int) -> None:
        multiprocessing.connection.wait([sentinel])
        os._exit(1)  # the server is gone: nobody waits for this process's work

    threading.Thread(target=watch, args=(parent.sentinel,), name="crosslink-lifeline",
                     daemon=True).start()  # fmt: skip


def _start(n: int) -> cf.ProcessPoolExecutor:
    """A pool with all ``n`` workers started, none of which imports the page script.

    forkserver, not fork: the server has threads (Tornado, the scripts), and a forked child
    of a threaded process may inherit a held lock. But a forkserver (or spawned) child
    first imports the parent's ``__main__`` from its file, and while a page runs,
    Streamlit's ``__main__`` *is* the page script: each worker would run the page. So the
    workers are started with a stand-in ``__main__`` that has no file, all at once here
    (each submit below finds no idle worker and starts one: the first task of each keeps
    it busy for :data:`_BARRIER`), never lazily later.
    """
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(PRELOAD)
    # the forkserver's imports (about a second) before the stand-in, so that only the forks
    # themselves (milliseconds) happen while __main__ is swapped; it never imports __main__
    multiprocessing.forkserver.ensure_running()
    for barrier in (_BARRIER * n, 10 * _BARRIER * n):
        pool = cf.ProcessPoolExecutor(max_workers=n, mp_context=context, initializer=lifeline)
        with stand_in_main():
            started = [pool.submit(time.sleep, barrier) for _ in range(n)]
        cf.wait(started)
        if len(pool._processes) == n:  # every worker started here, none left to start later
            return pool
        pool.shutdown(wait=True)  # a worker was idle before the last submit: a longer barrier
    raise RuntimeError(f"the server could not start its {n} worker processes")


def _get_pool() -> cf.ProcessPoolExecutor:
    global _pool
    with _lock:
        if _pool is None:
            _pool = _start(worker_count())
            atexit.register(shutdown)  # before the interpreter's teardown (once per pool)
        return _pool


def warm() -> None:
    """Start the pool in the background, if it is not running, and return at once.

    The server's first page calls this before it imports the core, so the forkserver
    imports :data:`PRELOAD` on the other core while the page's own imports run, instead of
    after them, when the page asks for its first computation. :func:`run` then waits for
    the pool only as long as it is still starting. Nothing to do without workers.
    """
    try:
        if worker_count() == 0 or _pool is not None:
            return
    except ValueError:  # a bad CROSSLINK_WORKERS: said where the page first computes
        return
    threading.Thread(target=_get_pool, name="crosslink-warm-workers", daemon=True).start()


def _discard(broken: cf.ProcessPoolExecutor) -> None:
    global _pool
    with _lock:
        if _pool is broken:
            _pool = None
    broken.shutdown(wait=False, cancel_futures=True)


def run(fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)`` in a worker process; its exceptions are raised here.

    ``fn`` and its arguments must be picklable (module-level functions, crosslink's frozen
    parameter objects). If a worker dies (killed, out of memory), the pool is rebuilt and
    the call tried once more; a second death raises :class:`RuntimeError`.
    """
    if worker_count() == 0:
        return fn(*args, **kwargs)
    for attempt in (1, 2):
        pool = _get_pool()
        try:
            return pool.submit(fn, *args, **kwargs).result()
        except cf.process.BrokenProcessPool:
            _discard(pool)
            if attempt == 2:
                raise RuntimeError(
                    "a worker process of the server stopped twice while computing this "
                    "request; the server may be short of memory"
                ) from None
    raise AssertionError("unreachable")


def shutdown() -> None:
    """Stop the workers (at exit, and in tests; the pool is rebuilt on the next :func:`run`)."""
    global _pool
    with _lock:
        pool, _pool = _pool, None
    atexit.unregister(shutdown)
    if pool is not None:
        pool.shutdown(wait=True, cancel_futures=True)
