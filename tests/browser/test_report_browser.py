"""The report button: the same figures and tables as `crosslink report`, opened offline."""

from __future__ import annotations

import subprocess
import sys

from playwright.sync_api import expect

from tests.test_report import contents

from .conftest import ARTIFACTS, ROOT
from .test_browser import _download, open_page


def test_the_report_button_gives_the_cli_s_report_which_opens_offline(
    browser, page, server, tmp_path
):
    # case 2 (the hook's case): T = 2 s, payload 5 kg, gravity, θf = 60°; wall t of 8 mm
    query = "T=2.0&payload=5.0&g=9.81&theta=60&hc_t=8"
    open_page(page, f"{server}/stiffness?{query}", charts=7)
    path = tmp_path / "dashboard.html"
    _download(page, "Report of these settings (HTML)", path)
    text = path.read_text()
    cli = subprocess.run(
        [sys.executable, "-m", "crosslink", "report", "--cases", "2",
         "--dim", "hollow_circle.t=0.008", "--out", "-"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert contents(text) == contents(cli.stdout)  # every figure and table alike
    assert f"{server}/stiffness?" in text and "hc_t=8" in text  # the link back
    assert "the crosslink dashboard" in text

    context = browser.new_context(offline=True, viewport={"width": 1200, "height": 900})
    try:
        requests: list[str] = []
        context.on("request", lambda r: requests.append(r.url))
        report = context.new_page()
        errors: list[str] = []
        report.on("pageerror", lambda e: errors.append(str(e)))
        report.goto(path.as_uri())
        expect(report.locator(".js-plotly-plot")).to_have_count(5, timeout=60_000)
        expect(report.locator("table")).to_have_count(6)  # and every band in mm and grade
        assert [u for u in requests if not u.startswith("file:")] == []
        assert errors == []
        report.screenshot(path=ARTIFACTS / "report.png")
    finally:
        context.close()


def test_the_report_button_reports_an_arm_of_two_links(page, server, tmp_path):
    open_page(page, f"{server}/explore?links=2", charts=4)
    path = tmp_path / "arm.html"
    _download(page, "Report of these settings (HTML)", path)
    text = path.read_text()
    figures, tables = contents(text)
    assert "crosslink report: an arm of 2 links, 6 designs" in text
    assert (len(figures), len(tables)) == (4, 4)  # the links, conventions, bands, results
    assert "links=2" in text  # the link back
