"""The designer's runs (issue 14 item 6): progress reports, figures, and the Design page."""

from __future__ import annotations

import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from streamlit.testing.v1 import AppTest

import crosslink
import crosslink.cost
from crosslink import allocate, figures, gsa, optimise, plain, sweep
from crosslink.errors import InvalidParameterError
from dashboard import custom, design, jobs, views

ROOT = Path(__file__).resolve().parent.parent
SECTION = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
CASE = crosslink.PAPER_CASES[1]
TIMEOUT = 90


class Recorder:
    def __init__(self) -> None:
        self.calls: list[tuple[int, int]] = []

    def __call__(self, done: int, total: int) -> None:
        self.calls.append((done, total))

    def check(self) -> None:
        """At least one report, done rising to total, the total fixed."""
        assert self.calls
        done = [d for d, _ in self.calls]
        assert done == sorted(done)
        assert len({t for _, t in self.calls}) == 1
        assert self.calls[-1][0] == self.calls[-1][1]


# -- the core's progress reports ---------------------------------------------------------------
def test_sobol_reports_each_scrambling_and_gives_the_same_indices():
    rec = Recorder()
    with_report = gsa.link_sobol(SECTION, CASE, 256, seed=1, progress=rec)
    rec.check()
    # each scrambling, then each of the tangent control's own (review finding: the bar
    # stood at 100 % for most of a run at large N while the control's sample was drawn)
    steps = 2 * gsa.REPLICATES
    assert rec.calls == [(k, steps) for k in range(1, steps + 1)]
    assert with_report.frame().equals(gsa.link_sobol(SECTION, CASE, 256, seed=1).frame())
    plain = Recorder()
    gsa.link_sobol(SECTION, CASE, 256, seed=1, progress=plain, control="none")
    assert plain.calls == [(k, gsa.REPLICATES) for k in range(1, gsa.REPLICATES + 1)]


def test_the_optimiser_reports_each_generation_and_gives_the_same_optimum():
    rec = Recorder()
    r = optimise.optimise_section("hollow_circle", CASE, "deflection", generations=4,
                                  progress=rec)  # fmt: skip
    rec.check()
    assert rec.calls[-1] == (5, 5)
    again = optimise.optimise_section("hollow_circle", CASE, "deflection", generations=4)
    assert again.section == r.section


def test_the_allocation_reports_its_four_stages():
    rec = Recorder()
    allocate.allocate_tolerances(SECTION, CASE, 0.006, samples=2000, progress=rec)
    assert rec.calls == [(1, 4), (2, 4), (3, 4), (4, 4)]


@pytest.mark.parametrize(
    "call",
    [
        lambda: gsa.link_sobol(SECTION, CASE, 256, progress=3),
        lambda: gsa.sobol_indices(lambda x: x[:, 0], ["a"], [("norm", 0, 1)], 64, progress="x"),
        lambda: optimise.optimise_section("hollow_circle", CASE, progress=[]),
        lambda: allocate.allocate_tolerances(SECTION, CASE, 0.006, progress=1.0),
        lambda: sweep.sweep_designs(["i_beam"], 4, progress=object()),
    ],
)
def test_a_progress_that_is_not_callable_is_named(call):
    with pytest.raises(InvalidParameterError, match=r"progress = .* must be None or a callable"):
        call()


# -- the figures -------------------------------------------------------------------------------
def test_the_sobol_figure_has_bars_with_their_intervals():
    study = gsa.link_sobol(SECTION, CASE, 256, seed=0)
    fig = figures.sobol_figure(study)
    bars = [t for t in fig.data if t.type == "bar"]
    assert len(bars) == 2 * len(gsa.OUTPUTS)  # S1 and ST per output
    first = study.indices["distance"]
    assert np.allclose(bars[1].y, first.total)
    assert np.allclose(bars[1].error_y.array, first.total_ci)
    assert list(bars[0].x) == list(first.names)


def test_an_output_no_parameter_moves_is_titled_so():
    # case 3: no gravity, so the static sag is 0 whatever the dimensions
    study = gsa.link_sobol(SECTION, crosslink.PAPER_CASES[3], 256, seed=0)
    fig = figures.sobol_figure(study)
    titles = [a.text for a in fig.layout.annotations]
    assert any("constant, no index" in t for t in titles), titles


def test_the_allocation_figure_goes_logarithmic_only_for_a_wide_span():
    narrow = allocate.allocate_tolerances(SECTION, CASE, 0.006, samples=2000)
    fig = figures.allocation_figure(narrow)
    wide = narrow.tolerances.max() / narrow.reference.min() > figures.LOG_SPAN
    assert (fig.layout.yaxis.type == "log") == wide
    assert fig.data[1].text == tuple(f"×{w:.3g}" for w in narrow.widening)


def test_the_pareto_figure_marks_the_front_and_names_each_point_by_its_row():
    result = sweep.sweep_designs(["hollow_circle", "i_beam"], 16, {"1": CASE}, area=None)
    frame = result.frame
    front = sweep.pareto_front(frame, ("mass", "deflection"))
    fig = figures.pareto_figure(frame, front, "mass", "deflection")
    rows = np.concatenate([t.customdata for t in fig.data])
    assert sorted(rows) == list(range(len(frame)))  # every design once, by its position
    on_front = np.concatenate([t.customdata for t in fig.data if "(front)" in t.name])
    assert sorted(on_front) == list(np.flatnonzero(front))
    # each family by its own label; no title, which a phone would cut off (the page says it)
    assert {t.name.removesuffix(" (front)") for t in fig.data} == {"Hollow circle", "I-beam"}
    assert fig.layout.title.text is None
    for t in fig.data:  # each point where its row's measures put it
        k = t.customdata
        assert np.allclose(t.x, frame["mass"].to_numpy()[k])
        assert np.allclose(t.y, frame["deflection"].to_numpy()[k] * 1e3)


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: figures.sobol_figure({}), "study = 'dict' is invalid: must be a SobolStudy"),
        (lambda: figures.allocation_figure(None), "allocation = 'NoneType' is invalid"),
        (lambda: figures.pareto_figure(pd.DataFrame(), [], "mass", "mpd"),
         "frame = 'a table without"),
        (lambda: figures.pareto_figure(pd.DataFrame(), [], "weight", "mpd"),
         "x = 'weight' is invalid: must be one of"),
        (lambda: figures.pareto_figure(
            pd.DataFrame({"family": ["i_beam"], "design": [0], "mass": [1.0], "mpd": [1.0]}),
            [True, False], "mass", "mpd"), "front = '2 flags for 1 rows' is invalid"),
    ],
)  # fmt: skip
def test_a_design_figure_given_the_wrong_thing_says_what_it_wants(call, needle):
    with pytest.raises(InvalidParameterError, match=needle.replace("(", r"\(")):
        call()


# -- the page's own parsing ----------------------------------------------------------------------
def test_cost_weights_are_read_from_their_text():
    assert design.parse_weights("") == {}
    assert design.parse_weights(" a=2, link_length = 5 ,") == {"a": 2.0, "link_length": 5.0}


@pytest.mark.parametrize("text", ["a", "a=", "=2", "a=0", "a=-1", "a=x", "a=inf", "a=nan"])
def test_a_bad_cost_weight_says_what_a_weight_is(text):
    with pytest.raises(ValueError, match="must be NAME=C with a number C > 0"):
        design.parse_weights(text)


# -- the page, headless ------------------------------------------------------------------------
def _design(query: dict[str, str] | None = None) -> AppTest:
    at = AppTest.from_file(str(ROOT / "pages" / "design.py"), default_timeout=TIMEOUT)
    for k, v in (query or {}).items():
        at.query_params[k] = v
    return at.run()


def _wait(at: AppTest, kind: str) -> AppTest:
    """Rerun (as the page's progress fragment does) until the run of ``kind`` has ended."""
    deadline = time.monotonic() + 600  # a safety net, not a speed test: the slow lane shares cores
    while design.JOB in at.session_state:
        assert time.monotonic() < deadline
        time.sleep(0.3)
        at.run()
    assert kind in at.session_state[design.RESULTS]
    return at


def test_the_design_page_opens_on_its_first_question_with_nothing_run():
    at = _design()
    assert not at.exception
    assert not at.error
    assert [t.label for t in at.tabs] == list(design.P.DESIGN_TAB.options)
    assert any(b.label == "Run the Sobol' analysis" for b in at.button)


def _sobol_from_page(at: AppTest, samples: int = 256) -> tuple[AppTest, jobs.Job]:
    """Run the Sobol' tab's form at ``samples`` base samples; the page and its finished run."""
    at.select_slider(key="design_sobol_samples").set_value(samples)
    at.button[0].click().run()
    at = _wait(at, "sobol")
    assert not at.exception and not at.error
    job = at.session_state[design.RESULTS]["sobol"]
    assert job.state == jobs.DONE
    return at, job


def test_a_sobol_run_from_the_page_shows_its_indices_and_its_csv(one_slot):
    at, job = _sobol_from_page(_design())
    assert any("drives the spread" in m.value for m in at.markdown)
    expected = gsa.link_sobol(SECTION, CASE, 256, 0, crosslink.StudyOptions(),
                              "hollow_trapezoid")  # fmt: skip
    assert job.result.frame().equals(expected.frame())  # the same as the API (and the CLI)
    assert set(job.result.frame()["control_N"]) == {8 * 256}  # the tangent control


def test_the_plain_sobol_estimates_are_one_box_away(one_slot):
    at = _design()
    at.select_slider(key="design_sobol_samples").set_value(256)
    at.checkbox(key="design_sobol_control").uncheck()
    at.button[0].click().run()
    at = _wait(at, "sobol")
    assert not at.exception and not at.error
    job = at.session_state[design.RESULTS]["sobol"]
    expected = gsa.link_sobol(SECTION, CASE, 256, 0, crosslink.StudyOptions(),
                              "hollow_trapezoid", control="none")  # fmt: skip
    assert job.result.frame().equals(expected.frame())
    assert job.label.endswith(", plain")


def test_an_optimum_from_the_page_can_join_the_user_s_sections(one_slot):
    at = _design({"question": "Best dimensions"})
    at.selectbox(key="design_opt_family").set_value("hollow_circle")
    at.selectbox(key="design_opt_objective").set_value("deflection")
    at.number_input(key="design_opt_gen").set_value(3)
    at.button(key="FormSubmitter:design_opt_form-Run the optimiser").click().run()
    at = _wait(at, "optimise")
    assert not at.exception and not at.error, [e.value for e in at.error]
    assert any(plain.markdown("The paper's best") in m.value for m in at.markdown)
    at.button(key="design_opt_add").click().run()
    texts = [v for k, v in at.session_state[design.P.STORE].items() if k in custom.KEYS and v]
    assert len(texts) == 1
    name, section = custom.parse(texts[0])
    assert name == "optimum Hollow circle"
    result = at.session_state[design.RESULTS]["optimise"].result
    assert section.area == pytest.approx(result.section.area, rel=1e-9)
    # adding it changed the sidebar's sections, not what the run depends on (review finding)
    assert not any("have changed since" in c.value for c in at.caption)


def test_a_free_area_optimum_added_under_equal_area_says_what_the_sidebar_does(one_slot):
    """Review finding: the toast said the design was compared; the sidebar then re-solved it
    to the common area and left it out."""
    at = _design({"question": "Best dimensions", "equal": "true", "area": "3000"})
    at.selectbox(key="design_opt_family").set_value("i_beam")
    at.checkbox(key="design_opt_equal").uncheck()
    at.number_input(key="design_opt_gen").set_value(2)
    at.button(key="FormSubmitter:design_opt_form-Run the optimiser").click().run()
    at = _wait(at, "optimise")
    assert not at.exception and not at.error, [e.value for e in at.error]
    at.button(key="design_opt_add").click().run()
    [toast] = [t.value for t in at.toast]
    # your sections follow the common area of Keep equal area, 3000 mm² here
    assert "re-solves it to 3000.0 mm²" in toast and "Re-solve them to the common area" in toast
    assert "every page compares it" not in toast


def test_an_error_of_a_run_is_shown_where_its_result_would_be(one_slot):
    at = _design({"question": "How loose"})
    at.number_input(key="design_alloc_eps").set_value(0.001)  # 1 µm: no tolerance can meet it
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception
    assert any("widen epsilon" in e.value for e in at.error), [e.value for e in at.error]


def test_bad_cost_weights_are_refused_at_the_form_and_nothing_runs(one_slot):
    at = _design({"question": "How loose"})
    at.text_input(key="design_alloc_weights").set_value("torque_error=-1")
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    shown = [e.value.replace("\\", "").replace("\u2060", "") for e in at.error]  # escapes
    assert any("Cost weights: 'torque_error=-1' must be NAME=C" in e for e in shown), shown
    assert design.JOB not in at.session_state


def test_an_optimum_for_link_1_of_a_two_link_pd_arm_from_the_page_is_the_api_s(one_slot):
    """Issue 21 item 3: the optimiser designs link 1 of the sidebar's arm."""
    at = _design({"links": "2", "control": "pd", "question": "Best dimensions"})
    assert any("2-link arm under joint PD" in c.value for c in at.caption)
    at.selectbox(key="design_opt_family").set_value("hollow_circle")
    at.selectbox(key="design_opt_objective").set_value("deflection")
    at.number_input(key="design_opt_gen").set_value(2)
    at.number_input(key="design_opt_pop").set_value(4)
    at.button(key="FormSubmitter:design_opt_form-Run the optimiser").click().run()
    at = _wait(at, "optimise")
    assert not at.exception and not at.error, [e.value for e in at.error]
    got = at.session_state[design.RESULTS]["optimise"].result
    model = _sidebar_two_link_pd_arm()
    slot = optimise.ArmSlot(model.arm, 1, model.motion, model.control)
    want = optimise.optimise_section("hollow_circle", None, "deflection",
                                     optimise.DesignConstraints(), crosslink.StudyOptions(),
                                     generations=2, population=4, slot=slot)  # fmt: skip
    assert got.section == want.section and got.value == pytest.approx(want.value, rel=1e-12)
    assert got.paper_best == want.paper_best


def _sidebar_two_link_pd_arm(name: str = "hollow_trapezoid"):
    """The arm the sidebar's defaults give with two links under PD, ``name`` on link 1."""
    from crosslink import planar
    from crosslink.control import Control, JointMotion
    from crosslink.model import UncertainArm

    opts = crosslink.StudyOptions()
    link = planar.Link(SECTION if name == "hollow_trapezoid" else crosslink.PAPER_SECTIONS[name],
                       opts.link_length, opts.material, opts.density)  # fmt: skip
    second = planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.4, opts.material,
                         opts.density)  # fmt: skip
    arm = planar.PlanarArm((link, second), CASE.payload_mass, CASE.gravity)
    motion = JointMotion((CASE.theta_final, math.radians(30.0)), CASE.motion_time)
    return UncertainArm.planar(arm, motion, opts, Control("pd", 2 * math.pi * 5.0), name, "1")


@pytest.mark.slow  # two Sobol' analyses of a PD arm, the page's and the API's: 35-75 s
def test_a_sobol_run_of_a_two_link_pd_arm_from_the_page_is_the_api_s(one_slot):
    """Issue 21 item 3: the Design page asks its questions of the sidebar's arm."""
    at = _design({"links": "2", "control": "pd"})
    assert any("2-link arm under joint PD" in c.value for c in at.caption)
    at, job = _sobol_from_page(at)
    expected = gsa.sobol(_sidebar_two_link_pd_arm(), 256, 0)
    assert job.result.frame().equals(expected.frame())
    assert "joint2.torque" in set(job.result.frame()["parameter"])


@pytest.mark.slow  # the confirmation scales the linear allocation down: 50 s
def test_an_allocation_of_a_two_link_pd_arm_from_the_page_is_the_api_s(one_slot):
    at = _design({"links": "2", "control": "pd", "question": "How loose"})
    at.number_input(key="design_alloc_eps").set_value(0.5)
    at.select_slider(key="design_alloc_samples").set_value(10_000)
    at.number_input(key="design_alloc_target").set_value(0.99)
    at.text_input(key="design_alloc_weights").set_value("link1.length=3")
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception and not at.error
    job = at.session_state[design.RESULTS]["allocate"]
    expected = allocate.allocate(_sidebar_two_link_pd_arm(), 5e-4, 0.99,
                                 weights={"link1.length": 3.0}, min_tolerance=1e-5,
                                 max_tolerance=0.05, samples=10_000)  # fmt: skip
    # the page's run is in a worker with one BLAS thread: its Jacobian differs by rounding,
    # which SLSQP carries into the allocated bands at a few parts in a million (measured
    # 3e-6), and into P, which is counted on the same samples
    pd.testing.assert_frame_equal(job.result.frame(), expected.frame(), rtol=1e-4)


@pytest.mark.slow  # the page's answer and the API's, each a Sobol' analysis, an allocation
# and a confirming Monte Carlo: 25-45 s (the one-link Sobol' and allocation from the page
# stay in the fast lane)
def test_the_whole_answer_from_the_page_is_the_api_s(one_slot):
    """Issue 22: on one page, the parameters ranked and each allowed band in mm and grade,
    MC-confirmed; the numbers are :func:`crosslink.answer.answer`'s for the sidebar's arm.
    """
    from crosslink import answer
    from crosslink.model import UncertainArm

    at = _design({"question": "How loose"})
    at.select_slider(key="design_alloc_samples").set_value(10_000)
    at.checkbox(key="design_alloc_rank").check()
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception and not at.error, [e.value for e in at.error]
    got = at.session_state[design.RESULTS]["allocate"].result
    assert isinstance(got, answer.ToleranceAnswer)
    arm = UncertainArm.link(SECTION, CASE, crosslink.StudyOptions(), "hollow_trapezoid", "1")
    expected = answer.answer(arm, 6e-3, 0.9973, samples=design.ANSWER_SOBOL,
                             confirm_samples=10_000)  # fmt: skip
    # a worker's one BLAS thread moves the Jacobian by rounding (as the allocation's test)
    pd.testing.assert_frame_equal(got.frame(), expected.frame(), rtol=1e-4)
    shown = [d for d in at.dataframe if "total index S_T" in d.value.columns]
    assert len(shown) == 1 and list(shown[0].value["rank"]) == list(range(1, 7))
    assert any(b.label == "Download the whole answer (CSV)" for b in at.get("download_button"))


def test_a_two_link_run_estimated_past_the_limit_is_not_started(monkeypatch):
    monkeypatch.setenv(jobs.LIMIT_ENV, "1")
    at = _design({"links": "2", "control": "pd"})
    at.select_slider(key="design_sobol_samples").set_value(65536)
    at.button[0].click().run()
    assert design.JOB not in at.session_state and jobs.running() == 0
    [error] = [e.value for e in at.error]
    assert "not started: it would take up to about" in error


def test_the_pareto_chart_is_a_selectable_plotly_chart(one_slot):
    at = _design({"question": "Pareto front"})
    at.select_slider(key="design_sweep_designs").set_value(32)
    at.multiselect(key="design_sweep_families").set_value(["hollow_circle"])
    at.button(key="FormSubmitter:design_sweep_form-Run the sweep").click().run()
    at = _wait(at, "sweep")
    assert not at.exception and not at.error
    [chart] = [e for e in at.get("plotly_chart")]
    spec = json.loads(chart.proto.spec)
    assert spec["layout"]["clickmode"] == "event+select"
    assert "on the front" in " ".join(c.value for c in at.caption)


def test_an_mpd_requirement_from_the_page_allocates_under_the_worst_case_mpd(one_slot):
    at = _design({"question": "How loose"})
    at.radio(key="design_alloc_requirement").set_value("worst-case MPD ≤ X")
    at.number_input(key="design_alloc_mpd").set_value(0.1)
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception and not at.error, [e.value for e in at.error]
    result = at.session_state[design.RESULTS]["allocate"].result
    assert isinstance(result, allocate.MpdAllocation)
    assert result.mpd <= 1e-4 * (1 + 1e-6)
    assert any(plain.markdown("Worst-case MPD") in m.value and "64 corners" in m.value
               for m in at.markdown)  # fmt: skip


def test_a_widest_tolerance_below_the_narrowest_is_refused_in_percent(one_slot):
    at = _design({"question": "How loose"})
    at.number_input(key="design_alloc_min").set_value(0.5)
    at.number_input(key="design_alloc_max").set_value(0.1)
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    assert any("Widest tolerance = 0.1 % is invalid: must be at least the narrowest, 0.5 %"
               in e.value for e in at.error), [e.value for e in at.error]  # fmt: skip
    assert design.JOB not in at.session_state


@pytest.mark.parametrize(
    ("text", "shown"),
    [("the MPD (2.32e-05 m)", "the MPD (0.0232 mm)"),
     ("mpd = 3.96943e-05 m (991 designs)", "mpd = 0.0397 mm (991 designs)"),
     ("the area 0.003 m² with b = 0.028467 m", "the area 3000 mm² with b = 28.5 mm"),
     ("No i_beam.tw in (0, 0.028467) m gives", "No i_beam.tw in (0, 28.5) mm gives"),
     ("the reachable areas are 0.000259858 to 0.00281635 m².",
      "the reachable areas are 259.9 to 2816 mm²."),
     ("E = 7e+10 Pa, 5 kg, 10 ms", "E = 7e+10 Pa, 5 kg, 10 ms")],
)  # fmt: skip
def test_core_messages_reach_the_page_in_mm(text, shown):
    """Review finding: a left-out section's message gave its range and areas in m and m²."""
    assert views.in_mm(text) == shown


def test_the_optimiser_says_its_objective_s_unit():
    """Review finding: 'mpd = 3.96943e-05' (metres, unsaid) beside a table in mm."""
    r = optimise.optimise_section("hollow_circle", CASE, "mpd", generations=1, population=4)
    assert f"mpd = {r.value:.6g} m (" in r.summary()
    assert " m: th" in r.summary()  # the paper's best, with its unit too
    assert "mm (" in views.in_mm(r.summary())


@pytest.mark.parametrize("objective", ["mass", "area"])
def test_an_objective_the_equal_area_fixes_is_refused_at_the_form(one_slot, objective):
    """Review finding: mass was offered at equal area and failed in its process, in the
    command line's words."""
    at = _design({"question": "Best dimensions"})
    at.selectbox(key="design_opt_objective").set_value(objective)
    at.button(key="FormSubmitter:design_opt_form-Run the optimiser").click().run()
    assert not at.exception
    assert any(f"The {objective} is the same for every design at equal area" in e.value
               for e in at.error), [e.value for e in at.error]  # fmt: skip
    assert design.JOB not in at.session_state  # no run was started


def test_a_run_estimated_past_the_limit_is_not_started_and_says_what_fits(monkeypatch):
    """Issue 24 item 4: every run a page can start goes through the cost estimate first."""
    monkeypatch.setenv(jobs.LIMIT_ENV, "1")
    at = _design()
    at.select_slider(key="design_sobol_samples").set_value(65536)
    at.button[0].click().run()
    assert design.JOB not in at.session_state  # nothing was started
    job = at.session_state[design.RESULTS]["sobol"]
    assert job.state == jobs.FAILED and jobs.running() == 0
    [error] = [e.value for e in at.error]
    assert "not started: it would take up to about" in error
    assert "more than the 1 s a design run may take" in error
    n = int(re.search(r"at most ([\d,]+) base samples N", error).group(1).replace(",", ""))
    assert crosslink.cost.sobol_cost(SECTION, CASE, n).seconds <= 1.0
    assert crosslink.cost.sobol_cost(SECTION, CASE, 2 * n).seconds > 1.0


@pytest.mark.parametrize(("question", "button", "field", "value"), [
    ("Best dimensions", "Run the optimiser", "design_opt_gen", 200),
    ("Pareto front", "Run the sweep", "design_sweep_designs", 4096),
    ("How loose", "Allocate the tolerances", None, None),
])  # fmt: skip
@pytest.mark.parametrize("arm", [{}, {"links": "2", "control": "pd"}], ids=["one", "two"])
def test_every_design_run_is_admitted_by_its_estimate(monkeypatch, question, button, field,
                                                      value, arm):  # fmt: skip
    monkeypatch.setenv(jobs.LIMIT_ENV, "1")
    at = _design({"question": question, **arm})
    if field == "design_opt_gen":
        at.number_input(key=field).set_value(value)
    elif field is not None:
        at.select_slider(key=field).set_value(value)
    form = {"Run the optimiser": "design_opt_form", "Run the sweep": "design_sweep_form",
            "Allocate the tolerances": "design_alloc_form"}[button]  # fmt: skip
    at.button(key=f"FormSubmitter:{form}-{button}").click().run()
    assert design.JOB not in at.session_state and jobs.running() == 0
    assert any("not started: it would take up to about" in e.value for e in at.error)
