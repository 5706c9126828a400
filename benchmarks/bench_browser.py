"""Benchmark: the dashboard in a real Chromium -- cold start and slider-to-chart latency.

Starts ``streamlit run app.py`` (the README's command) on a free port, opens Explore in
Debian's Chromium and measures:
  * cold: from launching the server process to the first chart drawn, in a browser that is
    already running (with an empty cache, as a new visitor's);
  * uncached: >= 20 slider moves to new values, each timed from the key release to the
    end-effector chart showing new data, and to the script run having finished;
  * cached: >= 20 moves back and forth between two values already computed.

    python benchmarks/bench_browser.py [--moves 20] [--query overlay=true]

Prints figures (p50, p95) and asserts nothing about time.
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
from tests.browser.conftest import (  # noqa: E402
    CHROMIUM,
    CHROMIUM_ARGS,
    free_port,
    start_server,
    stop,
    wait_healthy,
)

#: The end-effector chart's first data (it is the page's first chart), or null while it is
#: not drawn.
SIGNATURE = """() => {
  const el = document.querySelector(".js-plotly-plot");
  if (!el || !el._fullData) return null;
  return JSON.stringify(Array.from(el._fullData[0].x).slice(0, 4));
}"""
IDLE = """() => document.querySelector('[data-testid="stApp"]')
  .getAttribute('data-test-script-state') === 'notRunning'"""


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    k = (len(ordered) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def move(page, key: str) -> tuple[float, float]:
    """Press a key on the focused slider; seconds to the new chart and to the run's end."""
    page.wait_for_function(IDLE, polling="raf", timeout=60_000)
    page.wait_for_timeout(200)
    before = page.evaluate(SIGNATURE)
    page.keyboard.down(key)
    page.keyboard.up(key)
    released = time.perf_counter()
    page.wait_for_function(f"b => {{ const s = ({SIGNATURE})(); return s !== null && s !== b; }}",
                           arg=before, polling="raf", timeout=60_000)  # fmt: skip
    drawn = time.perf_counter() - released
    page.wait_for_function(IDLE, polling="raf", timeout=60_000)
    return drawn, time.perf_counter() - released


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--query", default="", help="query string of Explore, e.g. overlay=true")
    args = parser.parse_args()
    port = free_port()
    with sync_playwright() as p:
        # The browser is already running, as a student's is; the cold time is the server's.
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1400, "height": 1600})
        launched = time.perf_counter()
        server = start_server(port)
        try:
            wait_healthy(port, server)
            healthy = time.perf_counter() - launched
            page.goto(f"http://127.0.0.1:{port}/explore?{args.query}")
            page.wait_for_function(f"() => ({SIGNATURE})() !== null", polling="raf",
                                   timeout=120_000)  # fmt: skip
            cold = time.perf_counter() - launched
            slider = page.get_by_role("slider", name="Payload m_p [kg]")
            slider.focus()
            uncached = [move(page, "ArrowLeft") for _ in range(args.moves)]
            cached = [move(page, "ArrowRight" if k % 2 == 0 else "ArrowLeft")
                      for k in range(args.moves)]  # fmt: skip
        finally:
            browser.close()
            stop(server)

    print(f"server healthy after      : {healthy:6.2f} s")
    print(f"cold: launch → first chart: {cold:6.2f} s  (view: /explore?{args.query})")
    for label, pairs in (("uncached", uncached), ("cached", cached)):
        for what, times in (("chart drawn", [d for d, _ in pairs]),
                            ("run finished", [f for _, f in pairs])):  # fmt: skip
            print(f"{label:8s} slider → {what:12s}: p50 {statistics.median(times) * 1e3:5.0f} ms,"
                  f" p95 {percentile(times, 0.95) * 1e3:5.0f} ms, max {max(times) * 1e3:5.0f} ms"
                  f" ({len(times)} moves)")  # fmt: skip


if __name__ == "__main__":
    main()
