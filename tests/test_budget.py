"""Only settings that can finish: refused before they start, with advice that fits the page.

Issue 10, item 5: Methods at 100,000 samples with T = 10 s always hit the time limit, and a
tiny light link (``?l=0.01&rho=500&payload=0&g=20&T=10``) took Explore 20 s, to end in a
time-out whose advice the page could not follow.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from streamlit.testing.v1 import AppTest

from dashboard import params as P

ROOT = Path(__file__).resolve().parent.parent
TIMEOUT = 120
TINY_LIGHT_LINK = {"l": "0.01", "rho": "500", "payload": "0", "g": "20", "T": "10"}


def page(path: str, query: dict[str, str]) -> AppTest:
    at = AppTest.from_file(str(ROOT / path), default_timeout=TIMEOUT)
    for k, v in query.items():
        at.query_params[k] = v
    return at.run()


def refusal(at: AppTest) -> str:
    assert not at.exception, [e.value for e in at.exception]
    [error] = [e.value for e in at.error if e.value.startswith("Not started")]
    return error


@pytest.mark.parametrize("path", ["pages/explore.py", "pages/motion.py"])
def test_a_tiny_light_link_is_refused_and_the_advised_time_runs(path):
    at = page(path, TINY_LIGHT_LINK)
    error = refusal(at)
    assert "time limit" not in error  # refused, not stopped
    assert f"more than the {P.BUDGET:g} s" in error
    assert at.sidebar.slider(key="T").value == 10.0  # the sidebar is there, settings kept
    t_max = float(re.search(r"motion time of at most ([\d.]+) s", error).group(1))
    assert 0 < t_max < 10
    assert "RK45" in error  # a looser preset that fits is named

    advised = page(path, {**TINY_LIGHT_LINK, "T": f"{t_max:g}"})
    assert not advised.exception
    assert not advised.error, [e.value for e in advised.error]


def test_methods_names_the_samples_that_fit_and_they_run():
    at = page("pages/methods.py", {"T": "10", P.SAMPLES.key: str(P.MAX_UI_SAMPLES)})
    error = refusal(at)
    n = int(re.search(r"at most ([\d,]+) samples", error).group(1).replace(",", ""))
    assert str(n) in P.SAMPLES.options and n < P.MAX_UI_SAMPLES

    fits = page("pages/methods.py", {"T": "10", P.SAMPLES.key: str(n)})
    assert not fits.exception
    assert not fits.error, [e.value for e in fits.error]
    assert len(fits.dataframe) == 1  # the methods table


def test_methods_at_the_default_time_keeps_the_largest_sample():
    at = page("pages/methods.py", {P.SAMPLES.key: str(P.MAX_UI_SAMPLES)})
    assert not at.exception
    assert not [e for e in at.error if e.value.startswith("Not started")]


def test_the_overview_at_its_slowest_conventions_runs():
    """The Overview's cases are the paper's (T ≤ 2 s): even the tiny light link fits."""
    at = page("app.py", {"l": "0.01", "rho": "500"})
    assert not at.exception
    assert not at.error, [e.value for e in at.error]


def test_sensitivity_needs_no_integration_at_any_motion_time():
    at = page("pages/sensitivity.py", TINY_LIGHT_LINK)
    assert not at.exception
    assert not at.error, [e.value for e in at.error]
    assert len(at.dataframe) == 1


def _report_button(at: AppTest):
    [button] = [b for b in at.sidebar.get("download_button") if b.proto.label.startswith("Report")]
    return button.proto


@pytest.mark.parametrize("path", ["pages/explore.py", "pages/sensitivity.py", "app.py"])
def test_the_report_of_settings_a_page_refuses_is_refused_too(path):
    """Issue 24: Explore refused these settings, but "Report of these settings" ran them with
    no budget check in the two-process pool (four sessions doing so made a fifth session's
    slider move take 17 s)."""
    at = page(path, TINY_LIGHT_LINK)
    assert not at.exception
    button = _report_button(at)
    assert button.disabled
    assert button.help.startswith("Not available: the report would take up to about")
    assert any(c.value.startswith("Not available: the report") for c in at.sidebar.caption)


def test_the_report_of_settings_that_fit_is_offered():
    at = page("pages/explore.py", {})
    button = _report_button(at)
    assert not button.disabled and "self-contained HTML" in button.help


def test_a_session_with_a_run_going_is_offered_no_second_one(monkeypatch):
    from dashboard import jobs

    monkeypatch.setattr(jobs, "owned", lambda owner: jobs.Job("sobol", "Sobol' indices", int))
    at = page("pages/explore.py", {})
    button = _report_button(at)
    assert button.disabled and "one long computation per session at a time" in button.help


# -- an arm of several links: the same admission (issue 24 item 4) -----------------------------
#: Three links under stiff PD over a long motion: about 90,000 solver evaluations a batch
HEAVY_ARM = {"links": "3", "control": "pd", "bw": "20", "T": "10"}


@pytest.mark.parametrize("path", ["pages/explore.py", "pages/motion.py", "pages/methods.py"])
def test_a_heavy_arm_is_refused_before_it_starts_and_the_page_says_what_fits(path):
    """Regression: an arm's first draw went straight to the integration, stopped only by
    the solver's time limit (20 s of a worker per settings)."""
    at = page(path, HEAVY_ARM)
    error = refusal(at)
    assert f"more than the {P.BUDGET:g} s this shared server gives" in error
    assert "shorter motion time" in error
    assert at.sidebar.slider(key="T").value == 10.0  # the sidebar is there, settings kept


@pytest.mark.parametrize("motion_time", ["0.5", "2"])
def test_an_arm_within_the_budget_runs(motion_time):
    """Regression: in case 2 (T = 2 s) a two-link PD arm, estimated within the budget, was
    refused on a busy machine because its probe had to finish in a quarter of it."""
    at = page("pages/explore.py", {"links": "2", "control": "pd", "T": motion_time})
    assert not at.exception
    assert not [e.value for e in at.error if e.value.startswith("Not started")]


def test_the_arm_s_estimate_is_its_batch_cost_from_the_probe():
    import crosslink
    import crosslink.cost
    from dashboard import arms, views
    from dashboard.sidebar import build

    values = {key: s.default for key, s in P.SETTINGS.items()}
    inputs, _ = build({**values, "links": "2", "control": "pd"})
    assert inputs.arm is not None and inputs.case is not None and inputs.options is not None
    first = next(iter(inputs.sections.values()))
    e = arms.probe(inputs.arm, first, inputs.case, inputs.options, 60.0)
    model = inputs.arm.model(first, inputs.case, inputs.options)
    assert e == crosslink.cost.probe_evaluations(model)
    assert views.corners(inputs, first) == 2 ** len(model.names)
    assert arms.probe(inputs.arm, first, crosslink.Case(10.0, 5.0, 9.81), inputs.options,
                      1e-3) is None  # a probe stopped at its limit says so


@pytest.mark.parametrize("path", ["pages/explore.py", "pages/sensitivity.py"])
def test_the_report_of_a_heavy_arm_is_refused_too(path):
    """Regression: the report of an arm was offered with no estimate at all."""
    at = page(path, HEAVY_ARM)
    assert not at.exception
    button = _report_button(at)
    assert button.disabled
    assert button.help.startswith("Not available: the report would take more than")


def test_the_report_of_an_arm_that_fits_is_offered():
    at = page("pages/sensitivity.py", {"links": "2", "control": "pd"})
    button = _report_button(at)
    assert not button.disabled and "self-contained HTML" in button.help


def test_an_arm_s_methods_are_costed_with_the_section_chosen(monkeypatch):
    """Regression (review): the Methods page costed an arm's methods with the first section
    on link 1 (a solid circle, 2⁶ corners) whatever the section chosen (a hollow trapezoid,
    2⁹): a run eight times dearer was admitted."""
    import crosslink
    from dashboard import views
    from dashboard.sidebar import build

    values = {key: s.default for key, s in P.SETTINGS.items()}
    inputs, _ = build({**values, "links": "2", "control": "pd"})
    seen = {}

    def record(inputs_, runs, batches=1, what="", cost_of=None, section=None, first_fix=""):
        seen.update(section=section, cost_of=cost_of, first_fix=first_fix)

    monkeypatch.setattr(views, "affordable_arm", record)
    views.affordable_methods(inputs, "hollow_trapezoid", ["worst-case"], 256)
    chosen = inputs.sections["hollow_trapezoid"]
    assert seen["section"] is chosen and seen["first_fix"] == "fewer samples (Samples)"
    model = inputs.arm.model(chosen, inputs.case, inputs.options)
    dearest = seen["cost_of"](model, 1000)
    assert dearest == max((crosslink.cost.model_method_cost(model, m, 256, 1000)
                           for m in ("monte-carlo", "worst-case")), key=lambda c: c.seconds)
    assert dearest.runs == 2**model.n_parameters == 2**9  # the first section's: 256 samples


def test_the_report_s_estimate_is_the_core_s_and_its_paper_part_is_asked_once(monkeypatch):
    """A lecture's profile: the report button's estimate (its study and the paper's 24
    studies, every rerun) was a fifth of the server's time; now each part once per settings."""
    import crosslink
    import crosslink.cost
    from dashboard import compute

    compute._study_cost.clear()
    calls = []
    real = crosslink.cost.study_cost
    monkeypatch.setattr(crosslink.cost, "study_cost",
                        lambda *a, **k: calls.append(a) or real(*a, **k))  # fmt: skip
    sections, options = dict(crosslink.PAPER_SECTIONS), crosslink.StudyOptions()
    for theta in (0.9, 1.0, 0.9):
        case = crosslink.Case(0.5, 5.0, 9.81, theta)
        assert compute.report_cost(sections, case, options) == real(
            sections, [case], options) + real(None, None, options)
    assert len(calls) == 3  # two cases' studies, the paper's once
