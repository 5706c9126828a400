"""Batched tasks here or on Dask: what sweeps, Sobol' analyses and the optimiser share.

:func:`run_tasks` calls one function on a list of argument tuples, in this process
(``"serial"``) or as tasks on a Dask cluster (``"local"``: a :func:`local_cluster` of this
machine's cores; an address; or a ``distributed.Client``), and returns the results in
order. Each task is one batched call (a chunk of designs, one scrambling of a Sobol'
sample, a slice of an optimiser's population), so the same calls give the same numbers on
either scheduler.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
import threading
import types
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar, cast

from .errors import InvalidParameterError, check_progress

__all__ = ["SCHEDULER_HELP", "connected", "local_cluster", "one_blas_thread", "run_tasks"]

T = TypeVar("T")

#: What a scheduler may be, in words (for messages and help texts).
SCHEDULER_HELP = ("'serial', 'local', a scheduler address such as tcp://host:8786, or a "
                  "distributed.Client")  # fmt: skip
#: Longest wait for a scheduler at an address to answer [s].
CONNECT_TIMEOUT = 10.0


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """Ignore SIGINT in this block (main thread only), so that processes started here do.

    A spawned child inherits an ignored SIGINT and Python then installs no KeyboardInterrupt
    for it: Ctrl-C in a terminal, which reaches the whole process group, stops only this
    process, which closes the cluster, instead of printing a traceback from every worker.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _quiet_dask() -> None:
    """Silence Dask's loggers: a cluster closed mid-task (Ctrl-C) warns of every task."""
    for name in ("distributed", "dask"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


@contextlib.contextmanager
def local_cluster(workers: int | None = None) -> Iterator[Any]:
    """A Dask ``LocalCluster`` of worker processes, one thread each, no dashboard.

    Its workers start from a stand-in ``__main__`` with no file: a spawned child imports its
    parent's ``__main__`` again, and in a Streamlit server or after Streamlit's AppTest that
    is a page script, which the worker would then run (as :mod:`dashboard.workers` does for
    its own pool). They ignore SIGINT: Ctrl-C stops this process, which closes them.
    """
    from dask.distributed import LocalCluster

    main = sys.modules["__main__"]
    sys.modules["__main__"] = types.ModuleType("__main__")
    try:
        # no dashboard: nothing listens on a port the user did not ask for
        with _sigint_ignored():
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True,
                dashboard_address=None,  # pyright: ignore[reportArgumentType]
            )  # fmt: skip
    finally:
        sys.modules["__main__"] = main
    try:
        yield cluster
    except KeyboardInterrupt:
        # stopped mid-task: end the workers at once, so that none of them logs its cancelled
        # tasks while the cluster closes (their logs are their own, not this process's)
        _quiet_dask()
        for nanny in list(getattr(cluster, "workers", {}).values()):
            pid = getattr(nanny, "pid", None)
            if isinstance(pid, int):
                with contextlib.suppress(OSError):
                    os.kill(pid, signal.SIGKILL)
        raise
    finally:
        cluster.close()


@contextlib.contextmanager
def connected(scheduler: Any) -> Iterator[Any]:
    """``"serial"``, or a ``distributed.Client`` of ``scheduler``, open for the block.

    A ``"local"`` cluster or an address's client made here is closed at the block's end;
    a client passed in is left open. Open it once around many :func:`run_tasks` calls (an
    optimiser's generations) so that a cluster is not started for each.

    Raises
    ------
    InvalidParameterError
        For an unknown scheduler, an address nothing answers at, or Dask missing.
    """
    if isinstance(scheduler, str) and scheduler == "serial":
        yield "serial"
        return
    try:
        from dask.distributed import Client
    except ImportError:
        raise InvalidParameterError(
            "scheduler",
            scheduler,
            "'serial' without Dask installed",
            "pip install 'crosslink[dask]' for the others.",
        ) from None
    with contextlib.ExitStack() as own:
        if isinstance(scheduler, Client):
            client = scheduler
        elif scheduler == "local":
            client = own.enter_context(Client(own.enter_context(local_cluster())))
        elif isinstance(scheduler, str) and "://" in scheduler:
            if not scheduler.startswith("tcp://"):
                raise InvalidParameterError(
                    "scheduler", scheduler, "a tcp:// address of a running Dask scheduler",
                    "Other protocols (tls://, ucx://) need settings of their own: connect a "
                    "distributed.Client yourself and pass it.")  # fmt: skip
            client = own.enter_context(_client(Client, scheduler))
        else:
            raise InvalidParameterError("scheduler", scheduler, SCHEDULER_HELP)
        try:
            yield client
        except KeyboardInterrupt:
            _quiet_dask()  # the cluster is closed next, mid-task: no warning per task
            raise


def _client(client_type: Any, address: str) -> Any:
    """A client of the scheduler at ``address``, or a named error within a bounded time.

    Dask's own ``timeout`` does not bound a listener that is not a Dask scheduler (an HTTP
    server, a silent port): its handshake then waits for ever. So the connection is made
    in a thread of its own, given :data:`CONNECT_TIMEOUT` and a little more; a connection
    still hanging then is left to its (daemon) thread.
    """
    box: dict[str, Any] = {}
    lock = threading.Lock()

    def connect() -> None:
        try:
            client = client_type(address, timeout=CONNECT_TIMEOUT)
        except Exception as err:  # any failure to connect is the address's
            box["error"] = err
            return
        with lock:
            late = box.setdefault("late", False)
            if not late:
                box["client"] = client
        if late:  # nobody waits for it any more: it must not linger as the default client
            with contextlib.suppress(Exception):
                client.close()

    thread = threading.Thread(target=connect, name="crosslink-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_TIMEOUT + 5)
    with lock:
        box.setdefault("late", "client" not in box and "error" not in box)
    valid = "the address of a running Dask scheduler"
    if box["late"]:
        raise InvalidParameterError("scheduler", address, f"{valid} (nothing answered as one "
                                    f"within {CONNECT_TIMEOUT + 5:.0f} s)")  # fmt: skip
    if "error" in box:
        err = box["error"]
        raise InvalidParameterError("scheduler", address, f"{valid} ({type(err).__name__}: "
                                    f"{err})") from None  # fmt: skip
    return box["client"]


def run_tasks(
    fn: Callable[..., T],
    calls: Sequence[tuple[Any, ...]],
    scheduler: Any = "serial",
    progress: Callable[[int, int], None] | None = None,
) -> tuple[list[T], str]:
    """``[fn(*args) for args in calls]``, here or as tasks on Dask, and where they ran.

    ``scheduler`` is ``"serial"`` (this process, in order), ``"local"`` (a new
    :func:`local_cluster` for these tasks), the address of a running scheduler
    (``"tcp://host:8786"``) or a ``distributed.Client`` (see :func:`connected`). The
    results come back in the order of ``calls``; ``progress(done, total)`` is called as
    tasks finish. ``fn`` and its arguments must pickle (cloudpickle: closures do) for Dask.

    Raises
    ------
    InvalidParameterError
        As :func:`connected`.
    """
    if not callable(fn):
        raise InvalidParameterError("fn", fn, "a function to call on each tuple of arguments")
    if isinstance(calls, str) or not isinstance(calls, Sequence) or not all(
            isinstance(c, tuple) for c in calls):  # fmt: skip
        raise InvalidParameterError("calls", calls, "a sequence of argument tuples")
    check_progress(progress)
    total = len(calls)
    with connected(scheduler) as target:
        if isinstance(target, str):
            out = []
            for k, args in enumerate(calls):
                out.append(fn(*args))
                if progress is not None:
                    progress(k + 1, total)
            return out, "serial"
        from dask.distributed import as_completed

        futures = [target.submit(fn, *args, pure=False) for args in calls]
        for done, _ in enumerate(as_completed(futures), start=1):
            if progress is not None:
                progress(done, total)
        results = cast("list[T]", target.gather(futures))
        address = str(target.scheduler.address) if target.scheduler else "dask"
    return list(results), address


def one_blas_thread(fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)`` with one BLAS thread, as every task runs.

    The integrator's steps go through OpenBLAS matrix–vector products, whose thread count
    changed the last digits of some batches of a few thousand runs (up to 1.5e-11
    relative, measured): pinned, a task gives the same numbers in any process.
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        return fn(*args, **kwargs)
