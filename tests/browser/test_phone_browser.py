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


SLIDER_UNDER_TITLES = """() => {
  const out = [];
  for (const chart of document.querySelectorAll('.crosslink-chart')) {
    const slider = chart.querySelector('.slider-container');
    if (!slider) continue;
    const top = slider.getBoundingClientRect().top;
    for (const t of chart.querySelectorAll('.xtitle, .x2title, .x3title')) {
      const box = t.getBoundingClientRect();
      if (box.height > 0) out.push([t.textContent, box.bottom, top]);
    }
  }
  return out;
}"""


def test_no_axis_title_sits_under_an_animations_time_slider(browser, server):
    """Issue 23: Motion's "x [m]" title was printed over by the time slider."""
    for width in (390, 1440):
        context = browser.new_context(viewport={"width": width, "height": 900})
        try:
            page = context.new_page()
            for path in ("motion", "motion?links=2"):
                open_page(page, f"{server}/{path}", charts=2)
                page.wait_for_timeout(500)
                found = page.evaluate(SLIDER_UNDER_TITLES)
                assert found, (path, width)  # the animation has its slider and x title
                for title, bottom, top in found:
                    assert bottom <= top, (path, width, title, bottom, top)
        finally:
            context.close()
