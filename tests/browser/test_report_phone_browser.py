"""The HTML report on a 390 px phone and on a desktop (issue 23 item 5): nothing wider than
the screen (a table or the design file scrolls in a box of its own), small multiples
stacked one above the other on a phone and not squashed, no title over another.

Before the fix, at 390 px a report with its dashboard link was 1321 px wide (the address
does not break), the sections and the runs were three panels of about 45 px to a row with
their titles over each other, and the figures' titles ran past the screen's edge.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from playwright.sync_api import expect

from .conftest import ARTIFACTS, ROOT

#: An address as long as the dashboard's report button writes (every setting in it).
LINK = ("http://localhost:8501/stiffness?T=2.0&payload=5.0&g=9.81&theta=60&hc_t=8"
        "&sections=solid_circle,hollow_circle,solid_rectangle,hollow_rectangle"
        "&dim_tol=0.1&len_tol=0.1&torque_tol=0.2&links=1&material=steel")  # fmt: skip

#: The reports: name, `crosslink report` options, figures, small-multiples figures.
REPORTS = {
    "one-link": ([], 17, 5),  # the sections, then per case runs, close-up, MPD, area
    "arm": (["--design", "examples/two_link_arm.toml"], 4, 1),
}
PHONE = {"viewport": {"width": 390, "height": 844}, "device_scale_factor": 3,
         "is_mobile": True, "has_touch": True}  # fmt: skip
DESKTOP = {"viewport": {"width": 1440, "height": 900}}
#: A small multiple's panel narrower than this [px] is squashed (they were about 45 px).
NARROWEST_PANEL = 150

#: What sticks out: every element whose right edge passes the screen's (but those inside
#: a box that scrolls sideways and itself fits), each figure's width, each small multiple's
#: panels, and the titles that overlap in a figure.
MEASURE = """(width) => {
  const fits = (r) => r.right <= width + 0.5;
  const scrolls = new Map();
  const scroller = (el) => {
    if (!scrolls.has(el)) {
      const s = getComputedStyle(el), r = el.getBoundingClientRect();
      scrolls.set(el, (s.overflowX === "auto" || s.overflowX === "scroll")
                      && fits(r) && r.left >= -0.5);
    }
    return scrolls.get(el);
  };
  const name = (el) => el.tagName.toLowerCase() + (el.id ? "#" + el.id : "")
    + (typeof el.className === "string" && el.className ? "." + el.className : "")
    + " " + (el.textContent || "").trim().slice(0, 40);
  const past = [];
  for (const el of document.body.querySelectorAll("*")) {
    const r = el.getBoundingClientRect();
    if ((r.width === 0 && r.height === 0) || fits(r)) continue;
    let box = el.parentElement;
    while (box && box !== document.body && !scroller(box)) box = box.parentElement;
    if (box && box !== document.body) continue;  // it scrolls inside its own box
    past.push([name(el), Math.round(r.right)]);
  }
  const overlap = (a, b) => a.left < b.right - 1 && b.left < a.right - 1
    && a.top < b.bottom - 1 && b.top < a.bottom - 1;
  const figures = [...document.querySelectorAll(".js-plotly-plot")].map((fig) => {
    const titles = [...fig.querySelectorAll(".gtitle, .annotation-text-g text")]
      .filter((t) => t.textContent.trim())
      .map((t) => [t.textContent.trim().slice(0, 40), t.getBoundingClientRect()]);
    const overlapping = [];
    titles.forEach(([a, ra], i) => titles.slice(i + 1).forEach(([b, rb]) => {
      if (overlap(ra, rb)) overlapping.push([a, b]);
    }));
    const grid = fig.layout.meta && fig.layout.meta.grid;
    const panels = grid ? [...fig.querySelectorAll(".nsewdrag")]
      .map((d) => d.getBoundingClientRect()) : [];
    return {
      id: fig.id,
      width: fig.getBoundingClientRect().width,
      svg: Math.max(...[...fig.querySelectorAll(".main-svg")]
        .map((s) => s.getBoundingClientRect().width)),
      panels: panels.map((p) => Math.round(p.width)),
      columns: new Set(panels.map((p) => Math.round(p.left))).size,
      overlapping,
    };
  });
  return { innerWidth: window.innerWidth, scrollWidth: document.documentElement.scrollWidth,
           past, figures };
}"""


@pytest.fixture(scope="module")
def reports(tmp_path_factory) -> dict[str, str]:
    """The two reports, as `crosslink report` writes them with a dashboard link."""
    out = {}
    folder = tmp_path_factory.mktemp("reports")
    for name, (options, _, _) in REPORTS.items():
        path = folder / f"{name}.html"
        subprocess.run([sys.executable, "-m", "crosslink", "report", *options, "--link", LINK,
                        "--quiet", "--out", str(path)],
                       cwd=ROOT, check=True, capture_output=True)  # fmt: skip
        out[name] = path.as_uri()
    return out


def measure(browser, url: str, device: dict, figures: int, shot: str) -> dict:
    context = browser.new_context(offline=True, **device)  # it opens offline
    try:
        page = context.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(url)
        expect(page.locator(".js-plotly-plot .main-svg").first).to_be_attached(timeout=60_000)
        expect(page.locator(".js-plotly-plot")).to_have_count(figures)
        page.wait_for_timeout(500)  # a re-fit after the first draw, if any
        found = page.evaluate(MEASURE, device["viewport"]["width"])
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=ARTIFACTS / shot)  # the first screen (a whole page is 30-70k px)
        assert errors == []
        return found
    finally:
        context.close()


@pytest.mark.parametrize("name", list(REPORTS))
@pytest.mark.parametrize("device", [PHONE, DESKTOP], ids=["phone-390", "desktop-1440"])
def test_the_report_fits_the_screen_and_its_figures_stack_on_a_phone(
    browser, reports, name, device
):
    width = device["viewport"]["width"]
    _, figures, multiples = REPORTS[name]
    found = measure(browser, reports[name], device, figures, f"report-{name}-{width}.png")
    # a phone widens its layout viewport to the page's content: it must stay the screen's
    assert found["innerWidth"] == width, found["innerWidth"]
    assert found["scrollWidth"] <= width, found["scrollWidth"]
    assert found["past"] == []  # every table and the design file scroll in their own box
    for fig in found["figures"]:
        assert fig["width"] <= width and fig["svg"] <= width, fig
        assert fig["overlapping"] == [], fig
    grids = [f for f in found["figures"] if f["panels"]]
    assert len(grids) == multiples
    for fig in grids:
        assert min(fig["panels"]) >= NARROWEST_PANEL, fig  # no squashed drawing
        # one panel to a row on a phone; on a desktop as the figure was built (three)
        assert fig["columns"] == (1 if width < 600 else 3), fig
