"""Make the README's and the documentation's screenshots from the running dashboard.

Usage: .venv/bin/python scripts/screenshots.py [--out DIR] [--chromium PATH]

Starts the dashboard (`streamlit run app.py`, as the browser tests do) on a free loopback
port, opens each page in Debian's Chromium through Playwright (``playwright install`` cannot
work on these machines), waits until the script has finished and every chart is drawn, checks
that the page shows no exception or error box, and writes one PNG per image into DIR
(default: docs/_static, where README.md and docs/ take them from). Fixed viewports, the light
theme and no animations, so two runs give the same pictures up to font rendering.
``tests/browser/test_screenshots_browser.py`` runs :func:`main` into a temporary folder.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "_static"
CHROMIUM = os.environ.get("CROSSLINK_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run",
                 "--hide-scrollbars", "--font-render-hinting=none"]  # fmt: skip
TIMEOUT_MS = 60_000
#: Every Plotly chart: ours (dashboard.livechart) and Streamlit's (the Pareto front's).
PLOT = ".js-plotly-plot"
APP = '[data-testid="stApp"]'
ERRORS = '[data-testid="stException"], [data-testid="stAlertContentError"]'


@dataclass(frozen=True)
class Shot:
    """One image: a page of the dashboard at one viewport, after an optional action."""

    name: str  #: the PNG's file name
    path: str  #: the page's URL path ("" is Overview)
    width: int  #: viewport [CSS px]
    height: int  #: viewport [CSS px]
    charts: int  #: how many Plotly charts the page draws once it is complete
    phone: bool = False  #: a touch phone at device scale factor 2 (the PNG is 2× the viewport)
    action: Callable[[Any], None] | None = None  #: what to do on the page before the shot

    @property
    def pixels(self) -> tuple[int, int]:
        """The PNG's width and height [px]."""
        scale = 2 if self.phone else 1
        return self.width * scale, self.height * scale


def _pareto(page: Any) -> None:
    """The Design page's Pareto front tab, its sweep run, the tabs and the chart in view."""
    page.get_by_role("tab", name="Pareto front").click()
    _settle(page)
    page.get_by_role("button", name="Run the sweep").click()
    page.locator(".stPlotlyChart .js-plotly-plot").wait_for(state="visible", timeout=120_000)
    page.locator('[data-testid="stProgress"]').first.wait_for(state="detached")
    tabs = page.get_by_role("tablist").first
    tabs.evaluate("el => { el.style.scrollMarginTop = '8px'; el.scrollIntoView(); }")


SHOTS: tuple[Shot, ...] = (
    Shot("explore.png", "explore", 1440, 900, charts=4),
    Shot("explore-phone.png", "explore", 390, 844, charts=4, phone=True),
    Shot("overview.png", "", 1440, 900, charts=5),
    Shot("design-pareto.png", "design", 1440, 1100, charts=1, action=_pareto),
)


# -- the server (what tests/browser/conftest.py does, without pytest) ------------------------
def free_port() -> int:
    """A free TCP port on the loopback interface."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port: int, log: Any) -> subprocess.Popen:
    """The README's run command (`streamlit run app.py`), headless on a loopback port."""
    return subprocess.Popen(
        [sys.executable, "-m", "streamlit", "run", "app.py", "--server.headless", "true",
         "--server.address", "127.0.0.1", "--server.port", str(port),
         "--browser.gatherUsageStats", "false", "--server.fileWatcherType", "none"],
        cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
    )  # fmt: skip


def wait_healthy(port: int, proc: subprocess.Popen, limit: float = 60.0) -> None:
    """Poll /_stcore/health until it answers ``ok`` [limit: s]."""
    start = time.monotonic()
    while time.monotonic() - start < limit:
        if proc.poll() is not None:
            raise RuntimeError(f"streamlit exited with {proc.returncode}")
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/_stcore/health", timeout=2) as r:
                if r.read().decode() == "ok":
                    return
        except OSError:
            time.sleep(0.2)
    raise RuntimeError(f"streamlit not healthy after {limit} s")


def stop(proc: subprocess.Popen) -> None:
    """SIGTERM (Streamlit stops in under a second), then SIGKILL after 10 s."""
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


# -- the pages ---------------------------------------------------------------------------------
def _settle(page: Any) -> None:
    """Until the script has finished its run, twice 300 ms apart (quick reruns end between)."""
    done = f'{APP}[data-test-connection-state="CONNECTED"][data-test-script-state="notRunning"]'
    for _ in range(2):
        page.wait_for_selector(done, state="attached")
        page.wait_for_timeout(300)
    page.wait_for_selector(done, state="attached")


#: The script's state, how many charts there are and how many SVG layers and traces they
#: have drawn: unchanged for a second once the page is complete.
DRAWN = f"""() => [document.querySelector('{APP}')?.dataset.testScriptState,
                  document.querySelectorAll('{PLOT}').length,
                  document.querySelectorAll('{PLOT} .main-svg').length,
                  document.querySelectorAll('{PLOT} .point, {PLOT} .trace').length]"""
#: Whether at least ``n`` charts have drawn their SVG.
DRAWN_COUNT = f"""n => [...document.querySelectorAll('{PLOT}')]
                       .filter(el => el.querySelector('.main-svg')).length >= n"""


def _charts_drawn(page: Any, charts: int, limit: float = TIMEOUT_MS / 1000) -> None:
    """Until at least ``charts`` charts are drawn and nothing has changed for 1 s."""
    page.wait_for_function(DRAWN_COUNT, arg=charts, timeout=TIMEOUT_MS)
    start, last, same = time.monotonic(), None, 0
    while same < 4:  # five equal readings 250 ms apart, the script not running
        if time.monotonic() - start > limit:
            raise RuntimeError(f"the charts did not settle in {limit} s: {last}")
        page.wait_for_timeout(250)
        now = page.evaluate(DRAWN)
        same = same + 1 if now == last and now[0] == "notRunning" else 0
        last = now
    _settle(page)


def shoot(page: Any, server: str, shot: Shot, out: Path) -> Path:
    """Open ``shot``'s page, wait until it is complete, check it, write its PNG."""
    page.goto(f"{server}/{shot.path}")
    _charts_drawn(page, 0 if shot.action else shot.charts)
    if shot.action:
        shot.action(page)
        _charts_drawn(page, shot.charts)
    # off every chart (no hover label, no mode bar) and off the sidebar (no collapse button)
    page.mouse.move(shot.width - 1, shot.height - 1)
    page.wait_for_timeout(500)  # a last relayout (a chart's fit to its column)
    errors = page.locator(ERRORS)
    if errors.count():
        raise RuntimeError(f"{shot.name}: the page shows an error: {errors.first.inner_text()}")
    path = out / shot.name
    page.screenshot(path=path, animations="disabled", caret="hide", scale="device")
    return path


@contextlib.contextmanager
def running_server() -> Iterator[str]:
    """A dashboard server for the duration (its URL); its log printed if something fails."""
    port = free_port()
    with tempfile.TemporaryFile("w+") as log:
        proc = start_server(port, log)
        try:
            wait_healthy(port, proc)
            yield f"http://127.0.0.1:{port}"
        except BaseException:
            log.seek(0)
            print("streamlit's log (its end):\n" + log.read()[-4000:], file=sys.stderr)
            raise
        finally:
            stop(proc)


def _context(browser: Any, shot: Shot) -> Any:
    """A browser context for ``shot``'s device: light, no motion, fixed locale and zone."""
    ctx = browser.new_context(
        viewport={"width": shot.width, "height": shot.height},
        device_scale_factor=2 if shot.phone else 1, is_mobile=shot.phone, has_touch=shot.phone,
        color_scheme="light", reduced_motion="reduce", locale="en-GB", timezone_id="UTC",
    )  # fmt: skip
    ctx.set_default_timeout(TIMEOUT_MS)
    return ctx


def take(out: Path, shots: Sequence[Shot] = SHOTS, chromium: str = CHROMIUM) -> list[Path]:
    """Start a server and Chromium, write every shot's PNG into ``out``; their paths."""
    from playwright.sync_api import sync_playwright

    if not Path(chromium).exists():
        raise SystemExit(f"Chromium not found at {chromium}: apt-get install -y "
                         "--no-install-recommends chromium fonts-liberation")  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    written = []
    with running_server() as server, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        contexts: dict[bool, Any] = {}  # one a device (desktop, phone): its cache serves all
        try:
            for shot in shots:
                ctx = contexts.setdefault(shot.phone, None) or _context(browser, shot)
                contexts[shot.phone] = ctx
                page = ctx.new_page()
                page.set_viewport_size({"width": shot.width, "height": shot.height})
                started = time.monotonic()
                try:
                    written.append(shoot(page, server, shot, out))
                finally:
                    page.close()
                print(f"{written[-1]}: {shot.pixels[0]}×{shot.pixels[1]} px, "
                      f"{time.monotonic() - started:.1f} s", flush=True)  # fmt: skip
        finally:
            browser.close()
    return written


def main(argv: Sequence[str] | None = None) -> list[Path]:
    """The command line: every screenshot into ``--out``; the paths written."""
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=OUT, help=f"folder of the PNGs ({OUT})")
    parser.add_argument("--chromium", default=CHROMIUM, help=f"the browser ({CHROMIUM})")
    args = parser.parse_args(argv)
    return take(args.out, chromium=args.chromium)


if __name__ == "__main__":
    main()
