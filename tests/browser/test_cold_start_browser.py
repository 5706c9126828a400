"""A fresh page's first chart does not wait for plotly.js (issue 25's cold start).

``app.py`` mounts :func:`dashboard.livechart.preload` before it imports the core, so the
browser fetches and runs Streamlit's Plotly chunk while the server imports and computes;
without it the chunk was fetched only once the first chart's element arrived (measured:
3.1 s after the page opened, 1 s before that chart was drawn).
"""

from __future__ import annotations

from playwright.sync_api import expect

from dashboard.livechart import CHUNK, PRELOAD_KEY

#: Records when the first chart's <div> is added to the page [ms, performance.now()].
FIRST_CHART = """
new MutationObserver((_, observer) => {
  if (document.querySelector(".crosslink-chart")) {
    window.firstChartAt = performance.now();
    observer.disconnect();
  }
}).observe(document, { childList: true, subtree: true });
"""


def test_plotly_js_is_fetched_before_the_first_chart_arrives_and_takes_no_space(browser, server):
    assert CHUNK is not None
    context = browser.new_context(viewport={"width": 1400, "height": 1000})  # an empty cache
    try:
        page = context.new_page()
        page.add_init_script(FIRST_CHART)
        page.goto(f"{server}/explore")
        expect(page.locator(".crosslink-chart .main-svg").first).to_be_attached(timeout=60_000)
        chart_at = page.evaluate("window.firstChartAt")
        fetched_at = page.evaluate(
            "chunk => performance.getEntriesByType('resource')"
            ".filter(e => e.name.endsWith('/' + chunk)).map(e => e.startTime)",
            CHUNK,
        )
        assert len(fetched_at) == 1  # once: the chart's own load finds it loaded or loading
        assert fetched_at[0] < chart_at
        box = page.locator(f".st-key-{PRELOAD_KEY}")
        expect(box).to_have_count(1)
        expect(box).to_be_hidden()  # display: none; its own script and the style sheet
        assert page.evaluate("() => typeof window.Plotly") == "object"
    finally:
        context.close()
