"""The Design page in a real Chromium: runs with progress, a stop, a click on the front,
and another session's sliders answering while a run is on (issue 14 item 6)."""

from __future__ import annotations

import json
import re
import time
from collections.abc import Iterator

import pytest
from playwright.sync_api import Page, expect

from .conftest import ARTIFACTS, free_port, start_server, stop, wait_healthy
from .test_browser import CHART, FIRST_CHART_X, no_error_elements, open_page, settle

PROGRESS = '[data-testid="stProgress"]'


def _design(page: Page, server: str, question: str, query: str = "") -> None:
    page.goto(f"{server}/design?question={question.replace(' ', '+')}{query}")
    expect(page.get_by_role("tab", name=question)).to_have_attribute("aria-selected", "true",
                                                                     timeout=60_000)  # fmt: skip
    settle(page)


def _set_number(page: Page, label: str, value: int) -> None:
    box = page.get_by_label(label, exact=True)
    box.fill(str(value))
    box.press("Tab")  # not Enter, which would submit the form


def test_an_optimisation_shows_progress_while_another_session_s_sliders_answer(
    browser, server, page
):
    _design(page, server, "Best dimensions")
    _set_number(page, "Generations", 60)  # long enough to be running while the other works
    page.get_by_role("button", name="Run the optimiser").click()
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    expect(page.get_by_text("Optimum I-beam for MPD")).to_be_visible()

    other = browser.new_context(viewport={"width": 1400, "height": 1600})
    try:
        explore = other.new_page()
        open_page(explore, f"{server}/explore", charts=4)
        explore.get_by_role("slider", name="Payload m_p [kg]").focus()
        times = []
        for _ in range(3):
            before = explore.evaluate(FIRST_CHART_X)
            pressed = time.perf_counter()
            explore.keyboard.press("ArrowLeft")
            explore.wait_for_function(f"b => ({FIRST_CHART_X})() !== b", arg=before,
                                      timeout=60_000)  # fmt: skip
            times.append(time.perf_counter() - pressed)
            settle(explore)
        # the run was still on while the other session's charts answered
        expect(page.locator(PROGRESS)).to_be_visible()
        no_error_elements(explore)
    finally:
        other.close()
    # measured, not asserted (benchmarks/bench_browser.py --during-design measures p95)
    (ARTIFACTS / "design-concurrent.json").write_text(json.dumps({"slider_seconds": times}))

    expect(page.get_by_text("The paper's best")).to_be_visible(timeout=180_000)
    expect(page.locator(PROGRESS)).to_have_count(0)
    expect(page.locator(CHART)).to_have_count(1)  # the optimum beside the paper's six
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "design-optimum.png", full_page=True)

    page.get_by_role("tab", name="Which tolerance matters").click()
    page.get_by_role("button", name="Run the Sobol' analysis").click()
    expect(page.get_by_text("drives the spread").first).to_be_visible(timeout=120_000)
    expect(page.locator(CHART)).to_have_count(1)
    no_error_elements(page)
    assert "question=" not in page.url  # the first tab is the default: not written


def test_a_run_can_be_stopped_and_the_page_says_so(page, server):
    _design(page, server, "Best dimensions")
    _set_number(page, "Generations", 200)
    page.get_by_role("button", name="Run the optimiser").click()
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    page.get_by_role("button", name="Stop").click()
    expect(page.get_by_text("stopped after")).to_be_visible(timeout=30_000)
    expect(page.locator(PROGRESS)).to_have_count(0)
    expect(page.get_by_role("button", name="Run the optimiser")).to_be_enabled()
    no_error_elements(page)


#: The page position of a front point of the Pareto chart (its first front trace's first).
FRONT_POINT = """() => {
  const el = document.querySelector('.stPlotlyChart .js-plotly-plot');
  const k = el._fullData.findIndex(t => t.name.endsWith('(front)'));
  const t = el._fullData[k], xa = el._fullLayout.xaxis, ya = el._fullLayout.yaxis;
  const box = el.getBoundingClientRect();
  return {x: box.left + xa._offset + xa.l2p(t.x[0]), y: box.top + ya._offset + ya.l2p(t.y[0])};
}"""


def test_a_click_on_the_pareto_front_adds_that_design_to_the_comparison(page, server):
    # the sweep draws at free area: your sections keep their own (the toggle's default
    # re-solves them to the paper's, and the toast says so: tests/test_custom.py)
    _design(page, server, "Pareto front", "&cs_equal=false")
    page.get_by_role("button", name="Run the sweep").click()
    chart = page.locator(".stPlotlyChart .js-plotly-plot")
    expect(chart).to_be_visible(timeout=120_000)
    settle(page)
    page.wait_for_timeout(500)
    point = page.evaluate(FRONT_POINT)
    page.mouse.click(point["x"], point["y"])
    toast = page.get_by_text("is among your sections now")
    expect(toast).to_be_visible(timeout=30_000)
    added = toast.inner_text().split(" is among")[0]
    settle(page)
    expect(page.get_by_text("Your sections (1 of 6)")).to_be_visible()
    assert "cs1=" in page.url
    # the design is now compared on Explore, beside the paper's six
    page.get_by_role("link", name="Explore").click()
    expect(page.locator(CHART)).to_have_count(4, timeout=60_000)
    settle(page)
    names = page.evaluate(f"""() => document.querySelector('{CHART}')._fullLayout.annotations
                                .map(a => a.text).join('|')""")  # fmt: skip
    assert added in names.split("|"), (added, names)
    no_error_elements(page)


#: Streamlit's own chart (the Pareto front's, for its selection events), not ours.
STREAMLIT_CHART = ".stPlotlyChart .js-plotly-plot"


def test_the_pareto_chart_fits_a_phone_a_laptop_and_a_projector(browser, server):
    """The front's chart is not one of ours, so it is checked here, at the three widths."""
    from .test_browser import LAYOUT_TROUBLE

    context = browser.new_context(viewport={"width": 1920, "height": 1000})
    try:
        page = context.new_page()
        _design(page, server, "Pareto front")
        page.get_by_role("button", name="Run the sweep").click()
        expect(page.locator(STREAMLIT_CHART)).to_be_visible(timeout=120_000)
        for width in (1920, 1024, 390):
            page.set_viewport_size({"width": width, "height": 1000})
            page.wait_for_timeout(800)  # the chart's relayout to its new width
            assert page.evaluate(LAYOUT_TROUBLE, STREAMLIT_CHART) == [], width
            page.locator(STREAMLIT_CHART).screenshot(path=ARTIFACTS / f"design-pareto-{width}.png")
        no_error_elements(page)
    finally:
        context.close()


def test_the_design_charts_fit_a_phone(browser, server):
    """The Sobol' bars and the allocation's on a 390 px phone: nothing cut off or overlapping."""
    from .test_browser import LAYOUT_TROUBLE

    context = browser.new_context(viewport={"width": 390, "height": 844}, color_scheme="dark")
    try:
        page = context.new_page()
        _design(page, server, "Which tolerance matters")
        page.get_by_role("button", name="Run the Sobol' analysis").click()
        expect(page.locator(CHART)).to_have_count(1, timeout=120_000)
        page.wait_for_timeout(800)  # the chart's fit after its first draw
        assert page.evaluate(LAYOUT_TROUBLE) == []
        page.get_by_role("tab", name="How loose").click()
        page.get_by_role("button", name="Allocate the tolerances").click()
        expect(page.get_by_text("Monte Carlo (").first).to_be_visible(timeout=120_000)
        expect(page.locator(CHART)).to_have_count(1)
        page.wait_for_timeout(800)
        assert page.evaluate(LAYOUT_TROUBLE) == []
        no_error_elements(page)
        page.screenshot(path=ARTIFACTS / "design-phone-dark.png")
        page.locator(CHART).screenshot(path=ARTIFACTS / "design-allocation-phone-dark.png")
    finally:
        context.close()


# -- one run per session, ended with its session (review findings: a double click started
# an untracked twin no Stop could reach; a reloaded tab's run held the only slot) ----------
@pytest.fixture(scope="module")
def one_slot() -> Iterator[str]:
    """A server of its own with one design slot, whatever this machine's cores."""
    port = free_port()
    proc = start_server(port, {"CROSSLINK_DESIGN_JOBS": "1"})
    try:
        wait_healthy(port, proc)
        yield f"http://127.0.0.1:{port}"
    finally:
        stop(proc)


def _running_text(page: Page) -> str:
    bar = page.locator(PROGRESS)
    expect(bar).to_be_visible(timeout=30_000)
    return bar.inner_text()


def test_a_double_click_starts_one_run_which_stop_ends(page, one_slot):
    _design(page, one_slot, "Best dimensions")
    _set_number(page, "Generations", 200)
    settle(page)
    for attempt in range(3):  # the twin came 2 times in 2 (a reviewer's count)
        run = page.get_by_role("button", name="Run the optimiser")
        box = run.bounding_box()
        assert box is not None
        page.mouse.dblclick(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        page.wait_for_timeout(3000)
        assert "waiting for a free slot" not in _running_text(page), attempt
        page.get_by_role("button", name="Stop").click()
        expect(page.get_by_text("stopped after")).to_be_visible(timeout=30_000)
        settle(page)
    # the slot is free: a new run starts at once, not behind a twin
    page.get_by_role("button", name="Run the optimiser").click()
    page.wait_for_timeout(3000)
    assert "waiting for a free slot" not in _running_text(page)
    page.get_by_role("button", name="Stop").click()
    expect(page.get_by_text("stopped after")).to_be_visible(timeout=30_000)
    no_error_elements(page)


def test_a_reloaded_tab_s_run_gives_up_its_slot(page, one_slot):
    _design(page, one_slot, "Best dimensions")
    _set_number(page, "Generations", 200)
    _set_number(page, "Population per dimension", 30)  # minutes: longer than the wait below
    page.get_by_role("button", name="Run the optimiser").click()
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    page.reload()  # a new session: the old one's run is nobody's now
    _design(page, one_slot, "Which tolerance matters")
    page.get_by_role("button", name="Run the Sobol' analysis").click()
    # it may wait while the server makes sure the old session is gone, then it runs
    waited = time.perf_counter()
    expect(page.get_by_text("drives the spread").first).to_be_visible(timeout=90_000)
    (ARTIFACTS / "design-orphan.json").write_text(json.dumps(
        {"seconds_to_result": time.perf_counter() - waited}))  # fmt: skip
    no_error_elements(page)


def test_a_run_stays_in_sight_while_an_input_is_being_fixed(page, one_slot):
    _design(page, one_slot, "Best dimensions")
    _set_number(page, "Generations", 200)
    page.get_by_role("button", name="Run the optimiser").click()
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    # the band made impossible in this session's sidebar: lower deviation above the upper
    page.get_by_text("Tolerances [% of nominal, or as drawn]", exact=True).click()
    page.get_by_role("slider", name="Dimensions: lower deviation [%]").focus()
    page.keyboard.press("End")  # +5 %, above the upper deviation's +0.1 %
    expect(page.get_by_text("Fix the setting").first).to_be_visible(timeout=30_000)
    expect(page.locator(PROGRESS)).to_be_visible(timeout=30_000)
    page.get_by_role("button", name="Stop").click()
    expect(page.locator(PROGRESS)).to_have_count(0, timeout=30_000)
    # fixed again, the page says where the run's result would be that it was stopped
    page.get_by_role("slider", name="Dimensions: lower deviation [%]").focus()
    page.keyboard.press("Home")  # −5 %: a valid band again
    expect(page.get_by_text("stopped after")).to_be_visible(timeout=30_000)
    no_error_elements(page)


def test_sobol_and_an_allocation_answer_for_a_two_link_pd_arm_set_in_the_sidebar(page, server):
    """Issue 21's done-when: the Design page's Sobol' analysis and allocation take the
    sidebar's arm, here two links under joint PD (not only the paper's one link)."""
    page.goto(f"{server}/design?links=2&control=pd")
    expect(page.get_by_text("The questions are asked of the 2-link arm under joint PD")
           ).to_be_visible(timeout=60_000)  # fmt: skip
    settle(page)
    page.get_by_role("slider", name="Base samples N").focus()
    page.keyboard.press("Home")  # N = 256: 2,816 runs
    page.get_by_role("button", name="Run the Sobol' analysis").click()
    # under PD the joints hold their angles: a link's length moves the tip, not the torque
    # (the page's plain text keeps a word joiner before each dot: no autolink)
    expect(page.get_by_text(re.compile(r"link1\W?\.length drives the spread")).first
           ).to_be_visible(timeout=180_000)  # fmt: skip
    expect(page.get_by_text("joint2.torque").first).to_be_visible()  # the indices' table
    expect(page.locator(CHART)).to_have_count(1)
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "design-arm-sobol.png", full_page=True)

    page.get_by_role("tab", name="How loose").click()
    box = page.get_by_label("ε: accuracy radius [mm]", exact=True)
    box.fill("0.5")
    box.press("Tab")
    page.get_by_role("slider", name="Confirming Monte Carlo samples").focus()
    page.keyboard.press("Home")  # 10,000 samples
    page.get_by_role("button", name="Allocate the tolerances").click()
    expect(page.get_by_text("meets the target").first).to_be_visible(timeout=240_000)
    expect(page.get_by_text("link2.length", exact=True).first).to_be_visible()  # the table
    expect(page.locator(CHART)).to_have_count(1)
    no_error_elements(page)
    page.screenshot(path=ARTIFACTS / "design-arm-allocation.png", full_page=True)
