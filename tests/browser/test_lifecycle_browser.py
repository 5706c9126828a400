"""A real server with its workers and a Design run: killed or stopped, it leaves nothing.

Issue 24: after SIGKILL of the server during a Design run, the forkserver, the resource
tracker and both workers were still alive 90 s later and the run went on; a clean SIGTERM
logged "Exception ignored … 'NoneType' object has no attribute 'util'" and left the runs
folder. The mechanism is unit-tested in ``tests/test_lifecycle.py``; this is the server.
"""

from __future__ import annotations

import os
import signal
import tempfile
from pathlib import Path

import pytest
from playwright.sync_api import expect

from dashboard import jobs
from tests.test_lifecycle import alive, children_of, wait_gone

from .conftest import ARTIFACTS, free_port, start_server, wait_healthy
from .test_browser import open_page, settle

PROGRESS = '[data-testid="stProgress"]'


def _server_with_a_run(browser):
    """A server whose pool has started (Explore) and whose Design page runs the optimiser."""
    port = free_port()
    proc = start_server(port, {"CROSSLINK_DESIGN_JOBS": "1"})
    wait_healthy(port, proc)
    context = browser.new_context(viewport={"width": 1400, "height": 1600})
    page = context.new_page()
    open_page(page, f"http://127.0.0.1:{port}/explore", charts=4)
    page.goto(f"http://127.0.0.1:{port}/design?question=Best+dimensions")
    expect(page.get_by_role("tab", name="Best dimensions")).to_have_attribute(
        "aria-selected", "true", timeout=60_000)  # fmt: skip
    settle(page)
    box = page.get_by_label("Generations", exact=True)
    box.fill("200")
    box.press("Tab")
    page.get_by_role("button", name="Run the optimiser").click()
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    return port, proc, context


def test_after_sigkill_mid_run_no_crosslink_process_is_alive_5_s_later(browser):
    _, proc, context = _server_with_a_run(browser)
    try:
        family = children_of(proc.pid)
        assert len(family) >= 4, family  # forkserver, tracker, workers, the run
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert wait_gone(family, 5.0) == set()
    finally:
        context.close()
        for pid in alive(children_of(proc.pid)):
            os.kill(pid, signal.SIGKILL)


@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGINT])
def test_a_clean_stop_mid_run_is_quiet_and_leaves_nothing(browser, how):
    port, proc, context = _server_with_a_run(browser)
    try:
        family = children_of(proc.pid)
        folders = list(Path(tempfile.gettempdir()).glob(f"{jobs.FOLDER_PREFIX}{proc.pid}-*"))
        assert len(folders) == 1
        os.kill(proc.pid, how)
        assert proc.wait(30) == 0
        assert wait_gone(family, 5.0) == set()
        assert not folders[0].exists()
        log = (ARTIFACTS / f"server-{port}.log").read_text()
        assert "Stopping..." in log
        assert "Exception ignored" not in log and "Traceback" not in log, log[-2000:]
    finally:
        context.close()
        if proc.poll() is None:
            proc.kill()
