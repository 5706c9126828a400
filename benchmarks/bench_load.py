"""Load benchmark: a classroom of 30 sessions on one crosslink server.

Starts ``streamlit run app.py`` on a free loopback port and drives N concurrent sessions
(default 30) that speak Streamlit's own WebSocket protocol -- the protobuf ``BackMsg`` and
``ForwardMsg`` messages the ``streamlit`` package ships -- so each session makes the server
run the Explore page script for real, exactly as a browser tab would, without 30 browsers
competing with the server for two cores.

Three profiles:

``gentle`` (the default): each session opens Explore with its own payload
(``?payload=...``), then makes 10 changes of the final-angle slider at random intervals over
about two minutes.

``random``: each session opens Explore and, every 1-3 s, moves a random slider of the case
group (motion time, payload, gravity, final angle) to a random value on its step within the
slider's range, for ``--spread`` seconds. Nearly every change misses the cache.

``lecture`` (issue 25: 60 sessions on two cores): each session opens Explore, then makes
``--changes`` changes (default 10), each a second's thought (0.5-1.5 s) after the page
answered the last: a random case slider to a random value, or the "Overlay" switch (a
change that re-draws the figures of a cached computation).

Every run's "Least MPD" metric is compared with the value the core computes for that
session's own settings (for ``random``, on a sample of the changes, after the load): a
mismatch would mean a session saw another's state.

Reports: sessions completed, errors, p50/p95 time from a change to the script finishing, the
server's peak memory (VmHWM; and summed over its worker processes), the CPU use in cores
(user + system time over the wall time, from /proc) of the server, of its workers and of this
client (which shares the machine), and state leaks. Prints figures; asserts nothing about
time.

    python benchmarks/bench_load.py [--profile gentle|random] [--sessions 30] [--changes 10]
                                    [--spread 120]
"""

from __future__ import annotations

import argparse
import asyncio
import math
import random
import statistics
import sys
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from pathlib import Path

import websockets
from streamlit.proto.BackMsg_pb2 import BackMsg
from streamlit.proto.Common_pb2 import DoubleArray
from streamlit.proto.WidgetStates_pb2 import WidgetState

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import crosslink  # noqa: E402
from dashboard import params as P  # noqa: E402
from dashboard.params import SOLVERS  # noqa: E402
from tests.browser.conftest import free_port, start_server, stop, wait_healthy  # noqa: E402
from tests.wsclient import run_script  # noqa: E402

THETA_LABEL = "Final angle θf [deg]"
MPD_LABEL = "Least MPD"


@dataclass
class Session:
    """What one simulated student saw."""

    index: int
    payload: float
    run_times: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    leaks: int = 0
    completed: bool = False
    shown: list[tuple[dict[str, float], object]] = field(default_factory=list)


#: The case group's sliders the ``random`` profile moves.
CASE_SLIDERS = (P.MOTION_TIME, P.PAYLOAD, P.GRAVITY, P.THETA)


def expected_mpd(payload: float, theta_deg: float, motion_time: float = 0.5,
                 gravity: float = 9.81) -> str:  # fmt: skip
    """The "Least MPD" metric the page must show for these settings."""
    case = crosslink.Case(motion_time, payload, gravity, math.radians(theta_deg))
    options = crosslink.StudyOptions(solver=next(iter(SOLVERS.values())))
    result = crosslink.run_study(None, {"custom": case}, options)
    return f"{min(r.measures.mpd for r in result.results) * 1e3:.4g} mm"


async def student(s: Session, port: int, changes: int, spread: float, rng: random.Random,
                  expected: dict) -> None:  # fmt: skip
    await asyncio.sleep(rng.uniform(0, 10))  # students arrive over ten seconds
    try:
        async with websockets.connect(f"ws://127.0.0.1:{port}/_stcore/stream",
                                      subprotocols=["streamlit"], max_size=None) as ws:  # fmt: skip
            state = BackMsg().rerun_script
            state.query_string = f"payload={s.payload}"
            state.page_name = "explore"
            _, found, errors = await run_script(ws, state)
            s.errors += errors
            theta_id = found[THETA_LABEL].id
            for k in range(1, changes + 1):
                await asyncio.sleep(rng.uniform(0.5, 1.5) * spread / changes)
                theta = 60.0 + k
                widget = WidgetState(id=theta_id, double_array_value=DoubleArray(data=[theta]))
                state.widget_states.widgets.clear()
                state.widget_states.widgets.append(widget)
                seconds, found, errors = await run_script(ws, state)
                s.run_times.append(seconds)
                s.errors += errors
                if found.get(MPD_LABEL) != expected[(s.payload, theta)]:
                    s.leaks += 1
            s.completed = True
    except Exception as exc:  # a benchmark reports failures instead of stopping
        s.errors.append(f"{type(exc).__name__}: {exc}")


def move_a_case_slider(values: dict[str, float], rng: random.Random) -> None:
    """A random case slider to a random value on its step (T = 0 is not a valid motion)."""
    p = rng.choice(CASE_SLIDERS)
    first = 1 if p is P.MOTION_TIME else 0
    k = rng.randint(first, round((p.high - p.low) / p.step))
    values[p.key] = round(p.low + p.step * k, 6)


async def changing_student(
    s: Session, port: int, rng: random.Random, think: Callable[[], Awaitable[bool]],
    switch: float = 0.0,
) -> None:  # fmt: skip
    """Open Explore, then while ``think()`` (which waits) says so, make a change: a case
    slider, or with probability ``switch`` the Overlay switch (``random`` and ``lecture``).
    """  # noqa: D205
    await asyncio.sleep(rng.uniform(0, 10))  # students arrive over ten seconds
    try:
        async with websockets.connect(f"ws://127.0.0.1:{port}/_stcore/stream",
                                      subprotocols=["streamlit"], max_size=None) as ws:  # fmt: skip
            state = BackMsg().rerun_script
            state.page_name = "explore"
            _, found, errors = await run_script(ws, state)
            s.errors += errors
            ids = {p.key: found[p.label].id for p in CASE_SLIDERS}
            values = {p.key: p.default for p in CASE_SLIDERS}
            overlay_id, overlay = found[P.OVERLAY.label].id, P.OVERLAY.default
            while await think():
                if switch and rng.random() < switch:  # the same computation, other figures
                    overlay = not overlay
                else:
                    move_a_case_slider(values, rng)
                state.widget_states.widgets.clear()
                for key, value in values.items():
                    state.widget_states.widgets.append(
                        WidgetState(id=ids[key], double_array_value=DoubleArray(data=[value]))
                    )
                if switch:
                    state.widget_states.widgets.append(WidgetState(id=overlay_id,
                                                                   bool_value=overlay))
                seconds, found, errors = await run_script(ws, state)
                s.run_times.append(seconds)
                s.errors += errors
                s.shown.append((dict(values), found.get(MPD_LABEL)))
            s.completed = True
    except Exception as exc:  # a benchmark reports failures instead of stopping
        s.errors.append(f"{type(exc).__name__}: {exc}")


async def random_student(s: Session, port: int, spread: float, rng: random.Random) -> None:
    """Every 1-3 s, a random case slider to a random value on its step, for ``spread`` s."""
    end: list[float] = []  # ``spread`` seconds from the page's first answer

    async def think() -> bool:
        if not end:
            end.append(time.perf_counter() + spread)
        await asyncio.sleep(rng.uniform(1.0, 3.0))
        return time.perf_counter() < end[0]

    await changing_student(s, port, rng, think)


async def lecturer_student(s: Session, port: int, changes: int, rng: random.Random) -> None:
    """``changes`` changes, each a second's thought after the last answer (``lecture``)."""
    left = [changes]

    async def think() -> bool:
        if left[0] == 0:
            return False
        left[0] -= 1
        await asyncio.sleep(rng.uniform(0.5, 1.5))
        return True

    await changing_student(s, port, rng, think, switch=0.2)


def _stat(pid: int) -> list[str]:
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far [s] (/proc/PID/stat, fields 14 and 15)."""
    import os

    fields = _stat(pid)
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def process_tree(pid: int) -> list[int]:
    """``pid`` and all its live descendants (the server's forkserver and workers)."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parents[int(entry.name)] = int(_stat(int(entry.name))[1])
            except (OSError, IndexError, ValueError):
                continue
    tree, grew = {pid}, True
    while grew:
        new = {p for p, parent in parents.items() if parent in tree} - tree
        tree |= new
        grew = bool(new)
    return sorted(tree)


def tree_cpu_seconds(pid: int) -> dict[int, float]:
    """CPU seconds so far of every process in the tree of ``pid``."""
    out = {}
    for p in process_tree(pid):
        try:
            out[p] = cpu_seconds(p)
        except OSError:
            continue
    return out


def peak_memory_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    k = (len(ordered) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


async def drive(port: int, sessions: list[Session], changes: int, spread: float,
                expected: dict, profile: str) -> None:  # fmt: skip
    rng = random.Random(2026)
    if profile == "random":
        await asyncio.gather(*(random_student(s, port, spread, random.Random(rng.random()))
                               for s in sessions))  # fmt: skip
    elif profile == "lecture":
        await asyncio.gather(*(lecturer_student(s, port, changes, random.Random(rng.random()))
                               for s in sessions))  # fmt: skip
    else:
        await asyncio.gather(*(student(s, port, changes, spread, random.Random(rng.random()),
                                       expected) for s in sessions))  # fmt: skip


def random_leaks(sessions: list[Session], sample: int, rng: random.Random) -> tuple[int, int]:
    """Of a sample of the ``random`` profile's changes, how many showed another's MPD."""
    shown = [item for s in sessions for item in s.shown]
    checked = rng.sample(shown, min(sample, len(shown)))
    leaks = 0
    for values, metric in checked:
        if metric is None:  # an error was shown instead (counted among the errors)
            continue
        want = expected_mpd(values["payload"], values["theta"], values["T"], values["g"])
        leaks += metric != want
    return leaks, len(checked)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sessions", type=int, default=None,
                        help="default 30 (60 for the lecture)")
    parser.add_argument("--changes", type=int, default=10)
    parser.add_argument("--spread", type=float, default=120.0, help="seconds of activity")
    parser.add_argument("--profile", choices=["gentle", "random", "lecture"], default="gentle")
    parser.add_argument(
        "--check",
        type=int,
        default=150,
        help="random profile: changes checked for leaks after the load",
    )
    args = parser.parse_args()
    if args.sessions is None:
        args.sessions = 60 if args.profile == "lecture" else 30

    sessions = [Session(i, round(0.5 * i, 1)) for i in range(args.sessions)]
    expected = {}
    if args.profile == "gentle":
        expected = {(s.payload, 60.0 + k): expected_mpd(s.payload, 60.0 + k)
                    for s in sessions for k in range(1, args.changes + 1)}  # fmt: skip
    port = free_port()
    server = start_server(port)
    try:
        wait_healthy(port, server)
        start, cpu0 = time.perf_counter(), tree_cpu_seconds(server.pid)
        client0 = time.process_time()
        asyncio.run(drive(port, sessions, args.changes, args.spread, expected, args.profile))
        wall = time.perf_counter() - start
        client = (time.process_time() - client0) / wall
        cpu1 = tree_cpu_seconds(server.pid)
        used = {p: cpu1[p] - cpu0.get(p, 0.0) for p in cpu1}
        cores = used.get(server.pid, 0.0) / wall
        worker_cores = sum(v for p, v in used.items() if p != server.pid) / wall
        peak = peak_memory_mb(server.pid)
        tree_peak = sum(peak_memory_mb(p) for p in process_tree(server.pid))
    finally:
        stop(server)
    if args.profile in ("random", "lecture"):
        leaks, checked = random_leaks(sessions, args.check, random.Random(7))

    times = [t for s in sessions for t in s.run_times]
    errors = [e for s in sessions for e in s.errors]
    print(f"profile                   : {args.profile}")
    print(f"sessions completed        : {sum(s.completed for s in sessions)} of {len(sessions)}"
          f" in {wall:.0f} s")  # fmt: skip
    print(f"widget changes            : {len(times)}")
    print(f"errors                    : {len(errors)}")
    for e in errors[:5]:
        print(f"  {e}")
    if times:
        print(
            f"change → script finished  : p50 {statistics.median(times) * 1e3:.0f} ms, "
            f"p95 {percentile(times, 0.95) * 1e3:.0f} ms, max {max(times) * 1e3:.0f} ms"
        )
    print(f"server peak memory (VmHWM): {peak:.0f} MB; with its workers {tree_peak:.0f} MB")
    print(
        f"CPU use, cores on average : server {cores:.2f}, its workers {worker_cores:.2f}, "
        f"total {cores + worker_cores:.2f}; this benchmark's client {client:.2f}"
    )
    if times:
        per = wall / len(times)
        total = (cores + worker_cores) * per
        print(f"CPU per change            : server {cores * per * 1e3:.0f} ms, its workers "
              f"{worker_cores * per * 1e3:.0f} ms, total {total * 1e3:.0f} ms")
    if args.profile in ("random", "lecture"):
        print(f"runs showing another session's state: {leaks} of {checked} checked")
    else:
        print(f"runs showing another session's state: {sum(s.leaks for s in sessions)}")


if __name__ == "__main__":
    main()
