"""Benchmark: the dashboard in a real Chromium -- cold start and slider-to-chart latency.

Starts ``streamlit run app.py`` (the README's command) on a free port, opens Explore in
Debian's Chromium and measures:
  * cold: from launching the server process to the first chart drawn, in a browser that is
    already running (with an empty cache, as a new visitor's);
  * uncached: >= 20 slider moves to new values, each timed from the key release to the
    end-effector chart showing new data, and to the script run having finished;
  * cached: >= 20 moves back and forth between two values already computed.

    python benchmarks/bench_browser.py [--moves 20] [--query overlay=true]
    python benchmarks/bench_browser.py --floor [--moves 20]

``--floor`` measures, in one run and in turn: Streamlit's floor (``benchmarks/floor_app.py``,
one slider and one small Plotly chart, the same Streamlit and browser), the dashboard's
Explore with one link (the paper's arm), and Explore with two links (``links=2``), then
prints each figure's ratio to the floor's, and the two links' to one link's.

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


def measure(browser, app: str, view: str, moves: int) -> dict[str, float | list]:
    """Serve ``app`` on a free port; its cold start and its slider moves on ``view``."""
    port = free_port()
    page = browser.new_page(viewport={"width": 1400, "height": 1600})
    launched = time.perf_counter()
    server = start_server(port, app=app)
    try:
        wait_healthy(port, server)
        healthy = time.perf_counter() - launched
        page.goto(f"http://127.0.0.1:{port}/{view}")
        page.wait_for_function(f"() => ({SIGNATURE})() !== null", polling="raf",
                               timeout=120_000)  # fmt: skip
        cold = time.perf_counter() - launched
        slider = page.get_by_role("slider", name="Payload m_p [kg]")
        slider.focus()
        uncached = [move(page, "ArrowLeft") for _ in range(moves)]
        cached = [move(page, "ArrowRight" if k % 2 == 0 else "ArrowLeft")
                  for k in range(moves)]  # fmt: skip
    finally:
        page.close()
        stop(server)
    return {"healthy": healthy, "cold": cold, "uncached": uncached, "cached": cached}


def report(m: dict, view: str) -> None:
    """The figures of one :func:`measure`."""
    print(f"server healthy after      : {m['healthy']:6.2f} s")
    print(f"cold: launch → first chart: {m['cold']:6.2f} s  (view: /{view})")
    for label in ("uncached", "cached"):
        for i, what in enumerate(("chart drawn", "run finished")):
            times = [pair[i] for pair in m[label]]
            print(f"{label:8s} slider → {what:12s}: p50 {statistics.median(times) * 1e3:5.0f} ms,"
                  f" p95 {percentile(times, 0.95) * 1e3:5.0f} ms, max {max(times) * 1e3:5.0f} ms"
                  f" ({len(times)} moves)")  # fmt: skip


def p95(m: dict, label: str) -> float:
    """The p95 of a kind of move, to the chart drawn [s]."""
    return percentile([drawn for drawn, _ in m[label]], 0.95)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--query", default="", help="query string of Explore, e.g. overlay=true")
    parser.add_argument("--floor", action="store_true",
                        help="also Streamlit's floor app and two links, with the ratios")
    args = parser.parse_args()
    runs = [("app.py", f"explore?{args.query}")]
    if args.floor:
        two = "&".join(q for q in (args.query, "links=2") if q)
        runs = [("benchmarks/floor_app.py", ""), *runs, ("app.py", f"explore?{two}")]
    results = []
    with sync_playwright() as p:
        # The browser is already running, as a student's is; the cold time is the server's.
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            for app, view in runs:
                results.append(measure(browser, app, view, args.moves))
        finally:
            browser.close()
    for (app, view), m in zip(runs, results, strict=True):
        print(f"\n-- {app} /{view}")
        report(m, view)
    if args.floor:
        floor, one, two = results
        print("\n-- ratios (to the chart drawn)")
        print(f"cold start        : one link {one['cold'] / floor['cold']:.2f}x the floor "
              f"(goal <= 1.3x), two links {two['cold'] / floor['cold']:.2f}x")
        for label, goal in (("uncached", 1.5), ("cached", 1.2)):
            print(f"{label:8s} move p95: one link {p95(one, label) / p95(floor, label):.2f}x the "
                  f"floor (goal <= {goal}x), two links "
                  f"{p95(two, label) / p95(floor, label):.2f}x")  # fmt: skip
        print(f"two links / one link, uncached p95: "
              f"{p95(two, 'uncached') / p95(one, 'uncached'):.2f}x (goal <= 1.2x)")


if __name__ == "__main__":
    main()
