"""Benchmark: a session's sliders while four others build reports and run Design runs.

Issue 24: four sessions asking for "Report of these settings" at settings Explore refuses
ran them in the worker pool the sliders use, and a fifth session's Explore slider move took
17.3 s (0.26-0.36 s alone). Reports and Design runs now go through their cost estimate and
run in the lane of the long runs (:mod:`dashboard.jobs`: a niced process each, at most
CPU cores − 1 at a time, one per session).

In one run, in Debian's Chromium against ``streamlit run app.py`` on a free port:

* baseline: one session on Explore, ``--moves`` uncached moves of the payload slider, each
  timed from the key release to the chart showing new data (as ``bench_browser.py``);
* under load: two sessions click the report button at the slowest settings it admits (the
  longest motion time whose report fits the budget) and two start the optimiser at its
  most generations (200); while they work, the same moves in a fifth session, from another
  starting payload so that no move hits the cache.

Prints both p50/p95, their ratio, the budget they are held to (p95 under 1 s), and what the
four batch sessions were doing. Asserts nothing about time.

    python benchmarks/bench_batch.py [--moves 20]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from playwright.sync_api import expect, sync_playwright

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import crosslink  # noqa: E402
import crosslink.cost  # noqa: E402
from benchmarks.bench_browser import SIGNATURE, move, percentile  # noqa: E402
from dashboard import params as P  # noqa: E402
from tests.browser.conftest import (  # noqa: E402
    CHROMIUM,
    CHROMIUM_ARGS,
    free_port,
    start_server,
    stop,
    wait_healthy,
)

PROGRESS = '[data-testid="stProgress"]'


def slowest_report_time() -> float:
    """The longest motion time (on the slider's step) whose report of case 1 is admitted."""
    sections = dict(crosslink.PAPER_SECTIONS)
    options = crosslink.StudyOptions()

    def cost(case: crosslink.Case) -> crosslink.cost.Cost:
        return crosslink.cost.report_cost(sections, {"c": case}, options)

    longest = crosslink.cost.longest_motion_time(
        cost, crosslink.Case(motion_time=P.MOTION_TIME.high), P.BUDGET
    )
    assert longest is not None
    step = P.MOTION_TIME.step
    return max(step, int(longest / step) * step)


def explore_moves(context, server: str, payload: float, moves: int) -> list[float]:
    page = context.new_page()
    page.goto(f"{server}/explore?payload={payload:g}")
    page.wait_for_function(f"() => ({SIGNATURE})() !== null", polling="raf", timeout=120_000)
    page.get_by_role("slider", name="Payload m_p [kg]").focus()
    times = [move(page, "ArrowLeft")[0] for _ in range(moves)]
    page.close()
    return times


def start_report(context, server: str, motion_time: float) -> object:
    page = context.new_page()
    page.goto(f"{server}/explore?T={motion_time:g}")
    button = page.get_by_role("button", name="Report of these settings (HTML)")
    expect(button).to_be_enabled(timeout=120_000)
    # the download is built while the browser waits for it; nobody waits for it here
    page.on("download", lambda download: None)
    button.click()
    return page


def start_optimiser(context, server: str) -> object:
    page = context.new_page()
    page.goto(f"{server}/design?question=Best+dimensions")
    expect(page.get_by_role("tab", name="Best dimensions")).to_have_attribute(
        "aria-selected", "true", timeout=120_000)  # fmt: skip
    page.wait_for_timeout(1000)
    box = page.get_by_label("Generations", exact=True)
    box.fill("200")
    box.press("Tab")
    page.get_by_role("button", name="Run the optimiser").click()
    return page


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=20)
    args = parser.parse_args()
    motion_time = slowest_report_time()
    port = free_port()
    proc = start_server(port)
    server = f"http://127.0.0.1:{port}"
    try:
        wait_healthy(port, proc)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            contexts = [browser.new_context(viewport={"width": 1400, "height": 1600},
                                            accept_downloads=True) for _ in range(5)]  # fmt: skip
            explore_moves(contexts[0], server, 10.0, 2)  # warm the server's caches and pool
            alone = explore_moves(contexts[0], server, 12.0, args.moves)
            started = time.perf_counter()
            batch = [start_report(contexts[1], server, motion_time),
                     start_report(contexts[2], server, motion_time),
                     start_optimiser(contexts[3], server),
                     start_optimiser(contexts[4], server)]  # fmt: skip
            time.sleep(3.0)  # the runs under way
            loaded = explore_moves(contexts[0], server, 18.0, args.moves)
            busy_for = time.perf_counter() - started
            running = sum(page.locator(PROGRESS).count() > 0 for page in batch[2:])
            browser.close()
    finally:
        stop(proc)

    def line(label: str, times: list[float]) -> str:
        return (f"{label:32s}: p50 {statistics.median(times) * 1e3:5.0f} ms, p95 "
                f"{percentile(times, 0.95) * 1e3:5.0f} ms, max {max(times) * 1e3:5.0f} ms "
                f"({len(times)} moves)")  # fmt: skip

    print(f"reports at T = {motion_time:g} s (the longest admitted), optimiser at 200 "
          "generations")
    print(line("alone: slider → chart", alone))
    print(line("with 4 batch sessions: slider → chart", loaded))
    print(f"ratio p95 loaded / alone: {percentile(loaded, 0.95) / percentile(alone, 0.95):.2f}"
          f"; the goal: loaded p95 < 1000 ms")
    print(f"batch sessions: 2 reports, 2 optimiser runs ({running} still showing progress "
          f"after the {busy_for:.0f} s of the loaded moves)")


if __name__ == "__main__":
    main()
