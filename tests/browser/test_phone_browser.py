"""In Chromium on a 390 px phone: no Plotly mode bar over a chart's title, no chart text
under 11 px (issue 23 item 5); on a desktop the mode bar is there on hover.
"""

from __future__ import annotations

from playwright.sync_api import expect

from .test_browser import CHART, LAYOUT_PAGES, open_page

#: Chart text smaller than this is unreadable on a phone or a projector [px].
SMALLEST = 11
SMALL_TEXT = """(smallest) => {
  const out = [];
  for (const chart of document.querySelectorAll('.crosslink-chart')) {
    for (const t of chart.querySelectorAll('text')) {
      if (!t.textContent.trim() || t.getBoundingClientRect().width === 0) continue;
      const size = parseFloat(getComputedStyle(t).fontSize);
      if (size < smallest) out.push([size, t.textContent.slice(0, 40)]);
    }
  }
  return out;
}"""


def test_a_phone_has_no_mode_bar_and_no_chart_text_under_11_px(browser, server):
    context = browser.new_context(viewport={"width": 390, "height": 844}, has_touch=True,
                                  is_mobile=True)  # fmt: skip
    try:
        page = context.new_page()
        for path, charts in LAYOUT_PAGES:
            open_page(page, f"{server}/{path}", charts=charts)
            page.wait_for_timeout(500)  # the last chart's fit after its first draw
            page.locator(CHART).first.tap()
            assert page.locator(f"{CHART} .modebar-btn").count() == 0, path
            assert page.evaluate(SMALL_TEXT, SMALLEST) == [], path
    finally:
        context.close()


def test_a_desktop_shows_the_mode_bar_on_hover(browser, server):
    context = browser.new_context(viewport={"width": 1440, "height": 900})
    try:
        page = context.new_page()
        open_page(page, f"{server}/explore", charts=4)
        page.locator(CHART).first.hover()
        expect(page.locator(CHART).first.locator(".modebar-btn").first).to_be_visible()
    finally:
        context.close()
