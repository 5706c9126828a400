"""In Chromium: a tolerance typed into the sidebar's table per link reaches the drawing,
the URL and the study; one the core cannot read is refused at the table.

The table is a canvas (glide-data-grid): a cell is edited by a double click at its place
and typing, as a user does; its hidden accessible copy says which cell a click selected.
"""

from __future__ import annotations

from urllib.parse import unquote_plus

from playwright.sync_api import Page, expect

from .test_browser import CHART, settle

ROW = 35  # [px]
TOLERANCES = "Tolerances [% of nominal, or as drawn]"
DRAWING = 'input[aria-label^="Bands as on the drawing"]'


def _edit(page: Page, name: str, text: str) -> None:
    """Type ``text`` into the tolerance (second) column of the first table's row ``name``.

    A click selects a cell near the row; the grid's accessible copy says which row it
    selected, and the next click corrects by as many rows; a double click opens its editor.
    """
    grid = page.get_by_test_id("stSidebar").locator('[data-testid="stDataFrame"]').first
    grid.scroll_into_view_if_needed()
    page.wait_for_timeout(500)  # the expander's opening and the scroll, both animated
    box = grid.bounding_box()
    assert box is not None
    x, y = box["x"] + box["width"] * 0.7, box["y"] + ROW + ROW / 2
    rows = grid.locator('[role="row"]:has([role="gridcell"])')
    order = [rows.nth(i).locator('[role="gridcell"]').first.inner_text().strip()
             for i in range(rows.count())]  # fmt: skip
    for _ in range(4):
        page.mouse.click(x, y)
        page.wait_for_timeout(400)  # the grid's accessible copy follows its canvas
        selected = grid.locator('[role="row"]:has([aria-selected="true"])')
        expect(selected).to_have_count(1)
        here = selected.locator('[role="gridcell"]').first.inner_text().strip()
        if here == name:
            break
        y += (order.index(name) - order.index(here)) * ROW
    else:
        raise AssertionError(f"row {name!r} was not reached")
    page.wait_for_timeout(600)  # not taken with the selecting click for a triple click
    page.mouse.dblclick(x, y)  # opens the cell's editor
    editor = page.locator("#portal textarea, #portal input")
    expect(editor).to_have_count(1)
    expect(editor).to_be_focused()
    editor.fill(text)
    expect(editor).to_have_value(text)
    editor.press("Enter")
    expect(editor).to_have_count(0)  # committed


def test_a_tolerance_typed_into_the_table_reaches_the_drawing_and_the_url(browser, server):
    ctx = browser.new_context(viewport={"width": 1400, "height": 1000})  # a laptop's screen
    try:
        _typed(ctx.new_page(), server)
    finally:
        ctx.close()


def _typed(page: Page, server: str) -> None:
    page.goto(f"{server}/explore")
    expect(page.locator(CHART).first).to_be_attached(timeout=60_000)
    settle(page)
    sidebar = page.get_by_test_id("stSidebar")
    sidebar.get_by_text(TOLERANCES).click()
    expect(sidebar.locator('[data-testid="stDataFrame"]')).to_have_count(1)
    expect(sidebar.locator('[data-testid="stDataFrame"]')).to_be_visible()
    settle(page)
    before = page.locator(CHART).first.evaluate("el => JSON.stringify(el.data[0].x)")
    _edit(page, "t", "±0.02 mm")
    expect(sidebar.locator(DRAWING)).to_have_value("link1.t=±0.02 mm", timeout=30_000)
    settle(page)
    assert "link1.t=±0.02 mm" in unquote_plus(page.url)
    after = page.locator(CHART).first.evaluate("el => JSON.stringify(el.data[0].x)")
    assert after != before  # the study follows the new band
    refused = sidebar.locator('[data-testid="stAlertContentError"]')
    # one that reads but cannot apply (a review: it reached the drawing and hid the tables)
    _edit(page, "t", "±50 mm")
    expect(refused).to_contain_text("100", timeout=30_000)
    expect(sidebar.locator(DRAWING)).to_have_value("link1.t=±0.02 mm")
    expect(sidebar.locator('[data-testid="stDataFrame"]')).to_have_count(1)
    # one the core cannot read: said at the table (the cell keeps what was typed, the
    # first refused cell is named first), the drawing kept
    _edit(page, "r", "±mm")
    expect(refused).to_contain_text("'±mm' is invalid", timeout=30_000)
    expect(sidebar.locator(DRAWING)).to_have_value("link1.t=±0.02 mm")
    expect(page.locator('[data-testid="stException"]')).to_have_count(0)
