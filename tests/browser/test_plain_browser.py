"""In Chromium: hostile names are drawn as typed, and no page asks another host for anything.

Issue 24: ``/explore?cs1=tee;![](http://127.0.0.1:PORT/x);…`` made the browser fetch that
image, ``[a](https://…)`` rendered a live link in Explore's caption, and an
``<a href=…>`` name became a link inside every Plotly figure; every page load asked a font
host on the internet for its favicon. The markdown and Plotly rules are checked headless in
``tests/test_plain_text.py``; this is what the browser makes of them.
"""

from __future__ import annotations

import urllib.parse

from playwright.sync_api import Page, expect

from crosslink import plain
from tests.test_plain_text import HOSTILE

from .test_browser import CHART, open_page, settle

#: What only the hostile names point at (the server itself is on 127.0.0.1 too).
FOREIGN = ("invalid", "127.0.0.1:9/")
PAGES = ("", "explore", "sensitivity", "stiffness", "motion", "design", "methods")

#: Links, images and other fetching elements anywhere in the page (Plotly's SVG included).
FETCHING = """(foreign) => {
  const out = [];
  for (const el of document.querySelectorAll('a[href], img, image, [src], [href]')) {
    const target = el.getAttribute('href') || el.getAttribute('src')
      || el.getAttribute('xlink:href') || '';
    if (el.tagName.toLowerCase() === 'img' && !target.startsWith('data:')
        && !target.startsWith(location.origin) && !target.startsWith('/')) out.push(el.outerHTML);
    if (foreign.some((bad) => target.includes(bad))) out.push(el.outerHTML.slice(0, 200));
  }
  return out;
}"""


def hostile_query() -> str:
    sections = {f"cs{k}": f"tee;{name};b=60;h=60;tf=8;tw=8" for k, name in enumerate(HOSTILE, 1)}
    # and invalid settings, which the sidebar's notice quotes
    return urllib.parse.urlencode({**sections, "equal": "false", "E_tol": HOSTILE[0],
                                   "l": HOSTILE[1]})


def shown_text(page: Page) -> str:
    """Everything the page shows as text (SVG included), the invisible joiners dropped."""
    return page.evaluate("() => document.body.textContent").replace(plain.JOINER, "")


def test_hostile_names_on_explore_are_drawn_as_typed(page: Page, server: str):
    open_page(page, f"{server}/explore?{hostile_query()}", charts=4)
    assert page.evaluate(FETCHING, list(FOREIGN)) == []
    text = shown_text(page)
    for name in HOSTILE:
        assert name in text, name  # in the captions, the charts' ticks and legends
    # Plotly draws an <a href> of a text as an SVG <a>: none in any chart
    expect(page.locator(f"{CHART} a")).to_have_count(0)


def test_no_page_asks_another_host_for_anything(page: Page, server: str):
    origin = urllib.parse.urlsplit(server)
    requests: list[str] = []
    page.on("request", lambda request: requests.append(request.url))
    query = hostile_query()
    for path in PAGES:
        page.goto(f"{server}/{path}?{query}")
        expect(page.locator('[data-testid="stSidebar"]')).to_be_visible(timeout=60_000)
        settle(page)
        page.wait_for_timeout(500)  # the favicon and late fonts
    elsewhere = []
    for url in requests:
        parts = urllib.parse.urlsplit(url.removeprefix("blob:"))
        if (parts.scheme, parts.netloc) not in (("http", origin.netloc), ("data", "")):
            elsewhere.append(url)
    assert elsewhere == []
    assert any(url.endswith((".png", ".ico")) or "favicon" in url or "/media/" in url
               for url in requests)  # the icon, from this server  # fmt: skip
