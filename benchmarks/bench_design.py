"""Benchmark: a second session's slider moves while a Design run is on (issue 14 item 6).

Starts ``streamlit run app.py`` and opens two sessions in Debian's Chromium: A on Explore,
B on Design. It times A's slider moves to new (uncached) values, each from the key
release to the end-effector chart showing new data, first with the server idle (the
baseline, measured in the same run), then while B's optimisation runs in its own process
(it is checked to be still running after the last move). Prints p50, p95 and the ratio.

    python benchmarks/bench_design.py [--moves 20] [--generations 200]

Asserts nothing about time.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from benchmarks.bench_browser import SIGNATURE, move, percentile  # noqa: E402
from tests.browser.conftest import (  # noqa: E402
    CHROMIUM,
    CHROMIUM_ARGS,
    free_port,
    start_server,
    stop,
    wait_healthy,
)

PROGRESS = '[data-testid="stProgress"]'


def figures(label: str, times: list[float]) -> float:
    p95 = percentile(times, 0.95)
    print(f"{label:28s}: p50 {statistics.median(times) * 1e3:5.0f} ms, p95 {p95 * 1e3:5.0f} ms,"
          f" max {max(times) * 1e3:5.0f} ms ({len(times)} moves)")  # fmt: skip
    return p95


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--generations", type=int, default=200)
    args = parser.parse_args()
    port = free_port()
    server = start_server(port)
    try:
        wait_healthy(port, server)
        url = f"http://127.0.0.1:{port}"
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            a = browser.new_context(viewport={"width": 1400, "height": 1600}).new_page()
            b = browser.new_context(viewport={"width": 1400, "height": 1600}).new_page()
            a.goto(f"{url}/explore")
            a.wait_for_function(f"() => ({SIGNATURE})() !== null", polling="raf",
                                timeout=120_000)  # fmt: skip
            a.get_by_role("slider", name="Payload m_p [kg]").focus()
            move(a, "ArrowLeft")  # the first move warms the workers
            idle = [move(a, "ArrowLeft")[0] for _ in range(args.moves)]

            b.goto(f"{url}/design?question=Best+dimensions")
            box = b.get_by_label("Generations", exact=True)
            box.fill(str(args.generations))
            box.press("Tab")
            b.get_by_role("button", name="Run the optimiser").click()
            b.locator(PROGRESS).wait_for(timeout=60_000)
            time.sleep(2.0)  # the run's process is computing
            a.get_by_role("slider", name="Payload m_p [kg]").focus()
            busy = [move(a, "ArrowLeft")[0] for _ in range(args.moves)]
            still = b.locator(PROGRESS).count() == 1
            text = b.locator(PROGRESS).inner_text() if still else "(ended)"
            if still:
                b.get_by_role("button", name="Stop").click()
            browser.close()
    finally:
        stop(server)
    base = figures("idle server", idle)
    during = figures("during a Design optimisation", busy)
    print(f"p95 during / idle           : {during / base:5.2f}")
    print(
        f"the run was {'still running' if still else 'NOT running'} after the last move: "
        f"{text.strip()}"
    )


if __name__ == "__main__":
    main()
