"""In Chromium: the verdict is inside the first viewport on Explore and Overview.

Issue 23: the answer sat below the fold ("Least MPD / best" at y = 1676 px at 1440×900).
"""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from .test_browser import CHART, settle

VIEWPORTS = [(1440, 900), (1280, 720), (390, 844)]
VERDICT = '[data-testid="stAlertContentSuccess"]'


@pytest.mark.parametrize(("width", "height"), VIEWPORTS)
@pytest.mark.parametrize("path", ["explore", ""])
def test_the_verdict_is_in_the_first_viewport(browser, server, path, width, height):
    ctx = browser.new_context(viewport={"width": width, "height": height})
    page = ctx.new_page()
    try:
        page.goto(f"{server}/{path}")
        expect(page.locator(CHART).first).to_be_attached(timeout=60_000)
        settle(page)
        box = page.locator(VERDICT)
        expect(box).to_have_count(1)
        expect(box).to_contain_text("Verdict")
        expect(box).to_contain_text("Hollow rectangle")
        top = box.evaluate("el => el.getBoundingClientRect().top")
        assert 0 <= top < height, f"the verdict starts at y = {top} px, below {height}"
    finally:
        ctx.close()
