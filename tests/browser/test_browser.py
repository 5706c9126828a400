"""What a person does with the dashboard, in a real Chromium."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from playwright.sync_api import Page, expect

import crosslink

from .conftest import ARTIFACTS, ROOT

#: A chart drawn by dashboard.livechart (the <div> Plotly draws into).
CHART = ".crosslink-chart.js-plotly-plot"
METRIC = '[data-testid="stMetricValue"]'


def settle(page: Page) -> None:
    """Wait until the script has finished its run (connected, not running)."""
    app = page.locator('[data-testid="stApp"]')
    expect(app).to_have_attribute("data-test-connection-state", "CONNECTED")
    expect(app).to_have_attribute("data-test-script-state", "notRunning")
    page.wait_for_timeout(300)
    expect(app).to_have_attribute("data-test-script-state", "notRunning")


def open_page(page: Page, url: str, charts: int) -> None:
    page.goto(url)
    expect(page.locator(CHART)).to_have_count(charts, timeout=60_000)
    settle(page)


def no_error_elements(page: Page) -> None:
    expect(page.locator('[data-testid="stException"]')).to_have_count(0)
    expect(page.locator('[data-testid="stAlertContentError"]')).to_have_count(0)


FIRST_CHART_X = """() => {
  const el = document.querySelector('.crosslink-chart.js-plotly-plot');
  return JSON.stringify(Array.from(el._fullData[0].x).slice(0, 4));
}"""


#: Tick labels and axis titles that stick out of their chart (and would be cut off).
CLIPPED_TEXT = """() => {
  const out = [];
  for (const chart of document.querySelectorAll('.crosslink-chart.js-plotly-plot')) {
    const box = chart.querySelector('svg.main-svg').getBoundingClientRect();
    for (const t of chart.querySelectorAll('.xtick text, .ytick text, .xtitle, .ytitle')) {
      const r = t.getBoundingClientRect();
      if (r.width && (r.bottom > box.bottom + 1 || r.top < box.top - 1
                      || r.left < box.left - 1 || r.right > box.right + 1)) out.push(t.textContent);
    }
  }
  return out;
}"""


def chart_signature(page: Page) -> str:
    return page.evaluate(FIRST_CHART_X)


def test_overview_draws_its_charts(page, server):
    open_page(page, server, charts=5)
    titles = page.locator(f"{CHART} .gtitle").all_text_contents()
    labels = [page.locator(CHART).nth(k).get_attribute("aria-label") for k in range(5)]
    assert labels[0] == "The cross sections, to scale (centroid at the origin)"
    assert all(label and label != "chart" for label in labels)  # every chart is named
    assert any("to scale" in t for t in titles)
    assert any("Most Probable Distance" in t for t in titles)
    assert any("Sum of inertias" in t for t in titles)
    no_error_elements(page)
    expect(page.get_by_text("findings reproduced")).to_be_visible()
    page.screenshot(path=ARTIFACTS / "overview.png")


def test_moving_a_slider_updates_the_chart_and_the_mpd(page, server):
    open_page(page, f"{server}/explore", charts=4)
    mpd_before = page.locator(METRIC).first.inner_text()
    chart_before = chart_signature(page)
    slider = page.get_by_role("slider", name="Payload m_p [kg]")
    slider.focus()
    for _ in range(5):
        page.keyboard.press("ArrowLeft")
    settle(page)
    expect(page.locator(METRIC).first).not_to_have_text(mpd_before)
    page.wait_for_function(f"before => ({FIRST_CHART_X})() !== before", arg=chart_before)
    assert "payload=4.5" in page.url
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "explore.png")


def test_a_chart_is_updated_in_place_not_drawn_again(page, server):
    """The speed of a rerun rests on this: the same <div> gets the new data (Plotly.react)."""
    open_page(page, f"{server}/explore", charts=4)
    page.evaluate(f"() => {{ document.querySelector('{CHART}').dataset.mark = 'kept'; }}")
    before = chart_signature(page)
    page.get_by_role("slider", name="Payload m_p [kg]").focus()
    page.keyboard.press("ArrowLeft")
    page.wait_for_function(f"before => ({FIRST_CHART_X})() !== before", arg=before)
    settle(page)
    assert page.evaluate(f"() => document.querySelector('{CHART}').dataset.mark") == "kept"
    no_error_elements(page)


def test_a_chart_follows_its_column_when_the_sidebar_closes(browser, server):
    # Its own context: a closed sidebar is remembered, and the other tests need it open.
    context = browser.new_context(viewport={"width": 1400, "height": 1600})
    try:
        page = context.new_page()
        open_page(page, f"{server}/explore", charts=4)
        width = f"() => document.querySelector('{CHART}')._fullLayout.width"
        before = page.evaluate(width)
        page.get_by_test_id("stSidebar").hover()
        page.get_by_test_id("stSidebarCollapseButton").get_by_role("button").click()
        page.wait_for_function(f"before => ({width})() > before + 100", arg=before)
    finally:
        context.close()


def test_the_motion_animation_plays(page, server):
    open_page(page, f"{server}/motion", charts=2)
    arm = f"() => document.querySelectorAll('{CHART}')[1]._fullData[1].x[1]"  # nominal arm tip
    start = page.evaluate(arm)
    page.locator(f"{CHART} .updatemenu-button").filter(has_text="play").click()
    page.wait_for_function(f"start => Math.abs(({arm})() - start) > 1e-3", arg=start)
    no_error_elements(page)


def test_downloaded_csv_equals_the_cli(page, server, tmp_path):
    open_page(page, f"{server}/explore?payload=2.5&l=0.6&hc_t=8", charts=4)
    button = page.get_by_test_id("stDownloadButton").get_by_role(
        "button", name="Results table (CSV)"
    )
    with page.expect_download() as download:  # one click (see dashboard.views.download_buttons)
        button.click()
    path = tmp_path / "dashboard.csv"
    download.value.save_as(path)
    cli = subprocess.run(
        [sys.executable, "-m", "crosslink", "study", "--cases", "1", "--payload", "2.5",
         "--link-length", "0.6", "--dim", "hollow_circle.t=0.008", "--out", "-"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert path.read_text() == cli.stdout


def test_every_page_opens_from_the_sidebar(page, server):
    open_page(page, server, charts=5)
    pages = (("Explore", 4), ("Sensitivity", 3), ("Stiffness", 7), ("Motion", 2), ("Methods", 2),
             ("Overview", 5))  # fmt: skip
    for title, charts in pages:
        page.locator('[data-testid="stSidebarNavLink"]').filter(has_text=title).click()
        expect(page.locator(CHART)).to_have_count(charts, timeout=60_000)
        settle(page)
        expect(page.get_by_role("heading", level=1).first).to_be_visible()
        no_error_elements(page)
        assert page.evaluate(CLIPPED_TEXT) == [], title
        page.screenshot(path=ARTIFACTS / f"page-{title.lower()}.png")


def test_a_link_with_query_parameters_restores_the_settings(page, server):
    url = f"{server}/explore?payload=2.5&theta=45&T=1&equal_axes=false"
    open_page(page, url, charts=4)
    expect(page.get_by_role("slider", name="Payload m_p [kg]")).to_have_value("2.5")
    expect(page.get_by_role("slider", name="Final angle θf [deg]")).to_have_value("45")
    expect(page.get_by_role("slider", name="Motion time T [s]")).to_have_value("1")
    mpd_shared = page.locator(METRIC).first.inner_text()
    page.reload()
    expect(page.locator(CHART)).to_have_count(4, timeout=60_000)
    settle(page)
    expect(page.locator(METRIC).first).to_have_text(mpd_shared)
    assert re.search(r"payload=2\.5", page.url)


def test_an_invalid_input_shows_an_error_and_the_page_keeps_working(page, server):
    open_page(page, f"{server}/explore?st_b=70", charts=4)
    error = page.locator('[data-testid="stSidebar"] [data-testid="stAlertContentError"]')
    expect(error).to_have_count(1)
    expect(error).to_contain_text("solid_trapezoid.b = 70 mm is invalid")  # the form's unit
    # and above the results, with its reason (issue 13, item 3)
    notice = page.locator('[data-testid="stMain"] [data-testid="stAlertContentWarning"]')
    expect(notice.first).to_contain_text("solid trapezoid left out")
    expect(notice.first).to_contain_text("must be < the long side a = 60 mm")
    expect(page.locator('[data-testid="stException"]')).to_have_count(0)


def test_settings_in_collapsed_groups_stay_in_the_url_across_pages(page, server):
    open_page(page, f"{server}/explore?l=0.6&sc_r=21", charts=4)
    expect(page.get_by_role("slider", name="Link length l [m]")).to_have_count(0)  # collapsed
    page.locator('[data-testid="stSidebarNavLink"]').filter(has_text="Sensitivity").click()
    expect(page.locator(CHART)).to_have_count(3, timeout=60_000)
    settle(page)
    assert "l=0.6" in page.url and "sc_r=21" in page.url
    page.get_by_text("Conventions the paper leaves open").click()
    expect(page.get_by_role("slider", name="Link length l [m]")).to_have_value("0.6")


def test_chart_text_follows_the_dark_theme(browser, server):
    context = browser.new_context(viewport={"width": 1400, "height": 1600}, color_scheme="dark")
    try:
        page = context.new_page()
        open_page(page, f"{server}/explore", charts=4)
        fill = page.evaluate("""() => getComputedStyle(
            document.querySelector('.crosslink-chart .gtitle')).fill""")
        assert fill == "rgb(245, 245, 245)"  # textColor of [theme.dark]
        page.screenshot(path=ARTIFACTS / "explore-dark.png")
    finally:
        context.close()


def _download(page: Page, name: str, path) -> None:
    button = page.get_by_test_id("stDownloadButton").get_by_role("button", name=name)
    with page.expect_download() as download:
        button.click()
    download.value.save_as(path)


def test_a_section_added_in_the_sidebar_is_compared_everywhere(page, server, tmp_path):
    """Add an I-beam in the form: Explore and Stiffness show it; the CSV is the CLI's."""
    open_page(page, f"{server}/explore?payload=2.5", charts=4)
    sidebar = page.get_by_test_id("stSidebar")
    sidebar.get_by_text("Your sections (0 of 6)").click()
    settle(page)
    sidebar.get_by_label("Name").fill("My I-beam")
    box = sidebar.get_by_label("b: flange width [mm]")  # tw is re-solved to the equal area
    box.fill("60")
    box.press("Tab")
    sidebar.get_by_role("button", name="Add section").click()
    expect(sidebar.get_by_text("Your sections (1 of 6)")).to_be_visible(timeout=30_000)
    settle(page)
    assert "cs1=i_beam" in page.url  # a teacher's link keeps it
    table = page.get_by_test_id("stDataFrame")
    expect(page.locator(CHART)).to_have_count(4)
    panels = "() => document.querySelector('.crosslink-chart.js-plotly-plot')._fullLayout" \
             ".annotations.map(a => a.text)"  # fmt: skip
    assert "My I-beam" in page.evaluate(panels)
    expect(table).to_be_visible()
    no_error_elements(page)
    _download(page, "Design file (TOML)", tmp_path / "design.toml")
    _download(page, "Results table (CSV)", tmp_path / "dashboard.csv")
    cli = subprocess.run(
        [sys.executable, "-m", "crosslink", "study", "--design", str(tmp_path / "design.toml"),
         "--out", "-"], cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert path_text(tmp_path / "dashboard.csv") == cli.stdout
    design = path_text(tmp_path / "design.toml")
    assert "My I-beam" in cli.stdout and "b = 0.06\n" in design
    solved = crosslink.solve_equal_area(crosslink.IBeam(b=0.06, h=0.1, tf=0.008, tw=0.005),
                                        crosslink.PAPER_AREA, "tw")  # fmt: skip
    assert f"tw = {solved.tw!r}\n" in design

    page.locator('[data-testid="stSidebarNavLink"]').filter(has_text="Stiffness").click()
    expect(page.locator(CHART)).to_have_count(7, timeout=60_000)
    settle(page)
    names = "() => document.querySelectorAll('.crosslink-chart.js-plotly-plot')[1]._fullData[0].x"
    assert "My I-beam" in page.evaluate(names)  # the deflection bars
    legend = "() => document.querySelector('.crosslink-chart.js-plotly-plot')._fullData" \
             ".map(d => d.name)"  # fmt: skip
    assert any(n.startswith("My I-beam: ") for n in page.evaluate(legend))  # the drawn shape
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "stiffness-custom.png", full_page=True)


def path_text(path) -> str:
    return path.read_text(encoding="utf-8")


def test_an_invalid_section_in_the_form_is_refused_and_the_form_keeps_it(page, server):
    open_page(page, f"{server}/explore", charts=4)
    sidebar = page.get_by_test_id("stSidebar")
    sidebar.get_by_text("Your sections (0 of 6)").click()
    settle(page)
    for label, value in (("h: overall height [mm]", "60"), ("tf: flange thickness [mm]", "49")):
        box = sidebar.get_by_label(label)
        box.fill(value)
        box.press("Tab")
    sidebar.get_by_role("button", name="Add section").click()
    settle(page)
    expect(sidebar.get_by_test_id("stAlertContentError")).to_contain_text(
        "i_beam.tf = 49 mm is invalid: must be < 0.5 × h = 30 mm"
    )
    expect(box).to_have_value("49.000")  # nothing typed is lost
    expect(page.locator(CHART)).to_have_count(4)  # the page keeps working
    assert "cs1" not in page.url


#: Text of a chart that is cut off by its figure or prints over another text of it, and
#: charts wider than their column (issue 13: figures squeezed on a phone).
LAYOUT_TROUBLE = """(charts = '.crosslink-chart.js-plotly-plot') => {
  const out = [];
  const sel = '.gtitle, .annotation-text, [class^="x"][class$="title"], '
            + '[class^="y"][class$="title"], .legendtext, .slider-label, '
            + '[class^="y"][class$="tick"] text, text.bartext-outside';
  Array.from(document.querySelectorAll(charts)).forEach((chart, k) => {
    const svg = chart.querySelector('svg.main-svg').getBoundingClientRect();
    const host = chart.parentElement.getBoundingClientRect();
    if (svg.right > host.right + 1 || svg.left < host.left - 1) {
      const wide = Math.round(svg.width), room = Math.round(host.width);
      out.push(`chart ${k}: ${wide} px wide in a ${room} px column`);
    }
    const items = Array.from(chart.querySelectorAll(sel))
      .filter((t) => t.getBoundingClientRect().width > 0);
    for (const t of items) {
      const r = t.getBoundingClientRect();
      if (r.left < svg.left - 1 || r.right > svg.right + 1 || r.top < svg.top - 1
          || r.bottom > svg.bottom + 1) out.push(`chart ${k}: '${t.textContent}' cut off`);
    }
    for (let i = 0; i < items.length; i++) {
      for (let j = i + 1; j < items.length; j++) {
        const a = items[i].getBoundingClientRect(), b = items[j].getBoundingClientRect();
        const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
        const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
        if (w > 2 && h > 2) {
          out.push(`chart ${k}: '${items[i].textContent}' over '${items[j].textContent}'`);
        }
      }
    }
  });
  return out;
}"""

#: Every page, with what makes its charts busiest (a custom section, the overlay, PD-less
#: case 2's warnings, many samples, arms of two and three links).
LAYOUT_PAGES = [
    ("", 5), ("explore?cs1=i_beam%3BI%3Bb%3D50%3Bh%3D100%3Btf%3D8%3Btw%3D5", 4),
    ("explore?overlay=true&T=2", 4), ("sensitivity", 3), ("stiffness", 7), ("motion", 2),
    ("methods?samples=1024", 2), ("explore?links=2", 4), ("motion?links=3", 2),
    ("methods?links=2&samples=1024", 2),
]  # fmt: skip


@pytest.mark.parametrize("width", [390, 1024, 1920])
def test_every_chart_fits_its_column_at_every_width(browser, server, width):
    """A phone, a laptop and a projector: no chart text cut off or printed over another."""
    context = browser.new_context(viewport={"width": width, "height": 1000})
    try:
        page = context.new_page()
        for path, charts in LAYOUT_PAGES:
            open_page(page, f"{server}/{path}", charts=charts)
            page.wait_for_timeout(500)  # the last chart's fit after its first draw
            assert page.evaluate(LAYOUT_TROUBLE) == [], (width, path)
        page.screenshot(path=ARTIFACTS / f"layout-{width}.png")
    finally:
        context.close()


def test_the_holes_of_hollow_sections_show_the_page_in_the_dark_theme(browser, server):
    """Issue 13: the holes were painted white, a white disc on a dark projector."""
    context = browser.new_context(viewport={"width": 1440, "height": 1000}, color_scheme="dark")
    try:
        page = context.new_page()
        open_page(page, server, charts=5)
        chart = page.locator(CHART).first
        # the hollow circle's centre (its hole, at the centroid), in the second panel
        centre = chart.evaluate("""(el) => {
          const xa = el._fullLayout.xaxis2, ya = el._fullLayout.yaxis2;
          const box = el.getBoundingClientRect();
          return [box.left + xa._offset + xa.l2p(0) + 8, box.top + ya._offset + ya.l2p(0) + 8];
        }""")
        shot = page.screenshot(clip={"x": centre[0], "y": centre[1], "width": 2, "height": 2})
        from io import BytesIO

        from PIL import Image

        red, green, blue, *_ = Image.open(BytesIO(shot)).convert("RGB").getpixel((0, 0))
        assert red + green + blue < 150, (red, green, blue)  # the dark page, not white
    finally:
        context.close()


def test_two_links_chosen_in_the_sidebar_draw_the_two_link_pages(page, server, tmp_path):
    """Issue 12, item 7: the arm group's 'Number of links', then Explore, a slider, Motion."""
    open_page(page, f"{server}/explore", charts=4)
    sidebar = page.get_by_test_id("stSidebar")
    sidebar.get_by_text("Arm: links and control").click()
    settle(page)
    sidebar.get_by_role("radiogroup", name="Number of links").get_by_text("2").click()
    expect(page.get_by_text("2-link arm", exact=False).first).to_be_visible(timeout=60_000)
    expect(page.locator(CHART)).to_have_count(4, timeout=60_000)
    settle(page)
    assert "links=2" in page.url
    table = page.get_by_test_id("stDataFrame")
    expect(table).to_be_visible()
    no_error_elements(page)
    before = chart_signature(page)
    slider = sidebar.get_by_role("slider", name="Link 2: length [m]")
    slider.focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"before => ({FIRST_CHART_X})() !== before", arg=before,
                           timeout=60_000)  # fmt: skip
    settle(page)
    assert "l2_len=0.41" in page.url
    _download(page, "Design file (TOML)", tmp_path / "arm.toml")
    _download(page, "Results table (CSV)", tmp_path / "arm.csv")
    cli = subprocess.run(
        [sys.executable, "-m", "crosslink", "study", "--design", str(tmp_path / "arm.toml"),
         "--out", "-"], cwd=ROOT, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert path_text(tmp_path / "arm.csv") == cli.stdout
    page.screenshot(path=ARTIFACTS / "explore-two-links.png", full_page=True)

    page.locator('[data-testid="stSidebarNavLink"]').filter(has_text="Motion").click()
    expect(page.locator(CHART)).to_have_count(2, timeout=60_000)
    settle(page)
    title = "() => document.querySelectorAll('.crosslink-chart.js-plotly-plot')[1]._fullLayout" \
            ".title.text"  # fmt: skip
    assert "2-link arm" in page.evaluate(title)
    nominal = "() => document.querySelectorAll('.crosslink-chart.js-plotly-plot')[1]._fullData[1]"
    assert page.evaluate(f"() => ({nominal})().x.length") == 3  # base, elbow, tip
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "motion-two-links.png", full_page=True)
