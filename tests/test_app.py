"""The dashboard, run headless with Streamlit's AppTest (no browser)."""

import base64
import io
import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import streamlit as st
from streamlit.testing.v1 import AppTest

import crosslink
from crosslink import plain
from crosslink.cli import main as cli_main
from crosslink.export import runs_csv, study_csv
from crosslink.paper import check_findings
from dashboard import compute, livechart, views
from dashboard.params import prefix, settings_from_url

ROOT = Path(__file__).resolve().parent.parent
PAGES = ["pages/explore.py", "pages/sensitivity.py", "pages/stiffness.py", "pages/motion.py",
         "pages/methods.py"]  # fmt: skip
TIMEOUT = 90  # s; the 3 s default flakes on two shared cores


def charts(at: AppTest) -> list[dict]:
    """The Plotly figures on the page, as the browser receives them, in page order."""
    return [
        json.loads(json.loads(e.proto.json)["figure"])
        for e in at.get("bidi_component")
        if e.proto.component_name == "crosslink_livechart"
    ]


def fresh(query: dict[str, str] | None = None) -> AppTest:
    at = AppTest.from_file(str(ROOT / "app.py"), default_timeout=TIMEOUT)
    for k, v in (query or {}).items():
        at.query_params[k] = v
    return at.run()


#: Every sidebar group (only the case group is open by default).
GROUPS = (
    "case", "tolerances", "conventions", *(f"sec_{prefix(k)}" for k in crosslink.PAPER_SECTIONS),
    "custom",
)  # fmt: skip


def explore(query: dict[str, str] | None = None, open_groups: tuple[str, ...] = ()) -> AppTest:
    """The Explore page on its own (AppTest's switch_page drops URL-bound values).

    ``open_groups`` are sidebar groups to open first (a closed group draws no inputs).
    """
    at = AppTest.from_file(str(ROOT / "pages" / "explore.py"), default_timeout=TIMEOUT)
    for k, v in (query or {}).items():
        at.query_params[k] = v
    for group in open_groups:
        at.session_state[f"open_{group}"] = True
    return at.run()


def test_switching_pages_keeps_the_app_running():
    at = fresh()
    for page in [*PAGES, PAGES[0]]:
        at.switch_page(page).run()
        no_trouble(at)
        assert charts(at)


def no_trouble(at: AppTest) -> None:
    assert not at.exception, [e.value for e in at.exception]


def test_overview_runs_with_defaults():
    at = fresh()
    no_trouble(at)
    assert not at.error
    assert len(charts(at)) == 5  # sections, MPD, area, TI, L
    # one block per finding, its whole text (a table cut it to a line; issue 23)
    found = [m.value for m in at.markdown if m.value.startswith("**(")]
    expected = check_findings(crosslink.run_study())
    words = {True: "reproduced", False: "not reproduced", None: "not evaluated"}
    assert found == [f"**({f.key}) {words[f.reproduced]}.** The paper states: "
                     f"{plain.markdown(f.claim)}" for f in expected]  # fmt: skip
    evidence = [c.value for c in at.caption if c.value.startswith("Our numbers: ")]
    assert evidence == [f"Our numbers: {plain.markdown(f.evidence)}" for f in expected]
    assert [f.key for f in expected] == list("abcdef")
    assert any("Case 2" in w.value for w in at.warning)  # the validity warning


@pytest.mark.parametrize("page", PAGES)
def test_every_page_runs_with_defaults(page):
    at = fresh().switch_page(page).run()
    no_trouble(at)
    assert not at.error
    assert charts(at)


def test_moving_a_slider_changes_the_numbers_shown():
    at = explore()
    before = [m.value for m in at.metric]
    at.slider(key="payload").set_value(2.0).run()
    no_trouble(at)
    after = [m.value for m in at.metric]
    assert after != before
    table = at.dataframe[0].value
    assert len(table) == 6


def test_exact_values_switch_swaps_sliders_for_number_boxes_keeping_the_values():
    at = explore()
    at.slider(key="T").set_value(0.75).run()
    at.toggle(key="exact").set_value(True).run()
    assert "T" not in {s.key for s in at.slider}
    assert at.number_input(key="T__exact").value == pytest.approx(0.75)
    at.number_input(key="T__exact").set_value(1.25).run()
    at.toggle(key="exact").set_value(False).run()
    assert at.slider(key="T").value == pytest.approx(1.25)
    assert at.query_params["T"] == "1.25"


def test_an_invalid_section_shows_an_error_at_its_input_and_the_rest_works():
    at = explore(open_groups=("sec_st",))
    at.slider(key="st_b").set_value(70.0).run()  # short side longer than the long side
    no_trouble(at)
    errors = [e.value for e in at.sidebar.error]
    assert len(errors) == 1
    assert "short parallel side [mm] = 70" in errors[0]
    assert "< the long side a = 60 mm" in errors[0]  # the form's unit, not the core's m
    table = at.dataframe[0].value
    assert len(table) == 5 and "solid trapezoid" not in set(table["section"])
    assert charts(at)


def test_an_invalid_option_stops_the_study_with_a_clear_message():
    at = explore(open_groups=GROUPS)
    at.slider(key="dim_lo").set_value(0.5).run()
    no_trouble(at)
    assert any("Dimensions band" in e.value for e in at.sidebar.error)
    # in the sliders' unit and words (review finding: fractions and the CLI's LOWER UPPER)
    assert any("the upper deviation (0.1 %) must be at least the lower one (0.5 %)" in e.value
               for e in at.sidebar.error), [e.value for e in at.sidebar.error]  # fmt: skip
    assert not any("LOWER UPPER" in e.value for e in at.sidebar.error)
    assert any("Fix the setting" in i.value for i in at.info)
    # the Overview says the same and stops its study too (it uses the tolerances)
    overview = fresh({"dim_lo": "0.5"})
    no_trouble(overview)
    assert any("Dimensions band" in e.value for e in overview.sidebar.error)


@pytest.mark.parametrize(("key", "low"), [("T", 0.05), ("l", 0.01)])
def test_the_sliders_offer_no_zero_motion_time_or_link_length(key, low):
    """Issue 13: Motion time and Link length started at 0, which is always an error."""
    at = explore(open_groups=GROUPS)
    assert at.slider(key=key).min == low
    at.slider(key=key).set_value(low).run()
    no_trouble(at)
    assert not at.sidebar.error and charts(at)
    _, [note], _ = settings_from_url({key: ["0"]})
    assert f"{key}='0' is not valid here (expected a number from {low:g} to" in note


def test_keep_equal_area_solves_one_dimension_per_section():
    at = explore(open_groups=("sec_sr",))
    at.toggle(key="equal").set_value(True).run()
    at.slider(key="sr_a").set_value(50.0).run()
    no_trouble(at)
    solved = [i.value for i in at.sidebar.info]
    assert any(s.startswith("b = 25.133 mm") for s in solved)  # 1256.64 / 50


def test_url_parameters_set_the_inputs():
    at = explore({"payload": "2.5", "theta": "45", "equal_axes": "false", "axis": "width"},
                 open_groups=("conventions",))  # fmt: skip
    no_trouble(at)
    assert at.slider(key="payload").value == pytest.approx(2.5)
    assert at.slider(key="theta").value == pytest.approx(45.0)
    assert at.toggle(key="equal_axes").value is False
    assert at.radio(key="axis").value == "width"
    default = explore()
    assert [m.value for m in at.metric] != [m.value for m in default.metric]


@pytest.mark.parametrize("bad", ["abc", "1e9", "nan", "-inf", ""])
def test_malformed_url_parameters_fall_back_to_defaults(bad):
    at = explore({"payload": bad, "T": bad})
    no_trouble(at)
    assert at.slider(key="payload").value == pytest.approx(5.0)
    assert at.slider(key="T").value == pytest.approx(0.5)


def test_motion_page_section_choice():
    at = fresh().switch_page("pages/motion.py").run()
    at.selectbox(key="motion_section").set_value("hollow_trapezoid").run()
    no_trouble(at)
    assert "hollow trapezoid" in str(charts(at)[0])


def test_sensitivity_page_table():
    at = fresh().switch_page("pages/sensitivity.py").run()
    table = at.dataframe[0].value
    assert len(table) == 6
    at.toggle(key="sens_length").set_value(True).run()
    assert "c_link_length" in at.dataframe[0].value.columns


def test_sensitivity_table_has_no_none_cells_and_units_in_its_names():
    """Issue 13: a dimension a section lacks printed "None"; names mixed styles."""
    at = fresh().switch_page("pages/sensitivity.py").run()
    table = at.dataframe[0].value
    assert not table.isna().any().any()
    assert table.loc[table["section"] == "solid circle", "c_t"].item() == ""
    assert {"TI [kg·m²]", "K = trace J", "Σ eigenvalues"} <= set(table.columns)


# -- the CSV files equal the command line's ------------------------------------------------


def cli_csv(capsys, *args: str) -> str:
    assert cli_main([*args, "--out", "-"]) == 0
    return capsys.readouterr().out


def test_explore_csv_equals_the_cli(capsys):
    sections = dict(crosslink.PAPER_SECTIONS)
    case = crosslink.PAPER_CASES[1]
    result = compute.study(sections, case, crosslink.StudyOptions())
    assert study_csv(result) == cli_csv(capsys, "study", "--cases", "1")
    assert runs_csv(result) == cli_csv(capsys, "runs", "--cases", "1")


def test_explore_numbers_on_screen_are_the_command_lines(capsys):
    """Explore integrates its sections in one batch, as `crosslink study` does."""
    sections = dict(crosslink.PAPER_SECTIONS)
    shown = compute.study(sections, crosslink.PAPER_CASES[3], crosslink.StudyOptions())
    assert study_csv(shown) == cli_csv(capsys, "study", "--cases", "3")


def test_explore_csv_with_changed_settings_equals_the_cli(capsys):
    sections = dict(crosslink.PAPER_SECTIONS)
    sections["hollow_circle"] = crosslink.HollowCircle(0.015, 0.008)
    case = crosslink.Case(0.5, 2.5, 9.81)
    opts = crosslink.StudyOptions(link_length=0.6)
    text = study_csv(compute.study(sections, case, opts))
    assert text == cli_csv(
        capsys,
        "study",
        "--cases",
        "1",
        "--payload",
        "2.5",
        "--link-length",
        "0.6",
        "--dim",
        "hollow_circle.t=0.008",
    )
    assert pd.read_csv(io.StringIO(text))["case"].unique().tolist() == [
        "T=0.5 m_p=2.5 g=9.81 θf=60°"
    ]


def test_loading_a_paper_case_sets_the_case_inputs():
    at = explore()
    at.button(key="load_case_4").click().run()
    no_trouble(at)
    assert at.slider(key="T").value == pytest.approx(2.0)
    assert at.slider(key="payload").value == pytest.approx(0.0)
    assert at.toggle(key="gravity_on").value is False
    assert at.dataframe[0].value["case"].unique().tolist() == ["4"]


def test_a_failing_computation_shows_an_error_not_a_traceback():
    def script():
        import streamlit as st

        import crosslink
        from dashboard import views

        slow = crosslink.SolverOptions(time_limit=1e-6)
        views.computed(lambda: crosslink.run_study(["solid_circle"], [2], solver=slow))
        st.write("not reached")

    at = AppTest.from_function(script, default_timeout=TIMEOUT).run()
    no_trouble(at)
    assert "time limit" in at.error[0].value
    assert not at.markdown


def test_malformed_url_parameters_are_reported_once_and_dropped():
    at = explore({"payload": "abc", "axis": "diagonal", "junk": "1", "sc_r": "500", "T": "2"})
    no_trouble(at)
    [_] = at.sidebar.warning
    notice = "\n".join(t.value for t in at.sidebar.text)
    for part in ("payload='abc'", "axis='diagonal'", "1 key is not a setting of this app: junk",
                 "sc_r='500'"):  # fmt: skip
        assert part in notice
    assert "T=" not in notice  # a valid value is taken silently
    assert at.slider(key="T").value == pytest.approx(2.0)
    at.slider(key="payload").set_value(3.0).run()
    assert not at.sidebar.warning


@pytest.mark.parametrize(
    ("query", "key", "default"),
    [
        ({"payload": "-1"}, "payload", 5.0),
        ({"payload": "0"}, "payload", 0.0),  # zero payload is valid
        ({"T": "nan"}, "T", 0.5),
        ({"T": "inf"}, "T", 0.5),
        ({"l": "1e308"}, "l", 0.5),
        ({"dim_hi": "150"}, "dim_hi", 0.1),  # a tolerance of 150 %
        ({"ht_t": "-8"}, "ht_t", 8.0),
        ({"theta": "9999"}, "theta", 60.0),
    ],
)
def test_bad_values_in_the_url_never_reach_the_core(query, key, default):
    at = explore(query, open_groups=GROUPS)
    no_trouble(at)
    assert at.slider(key=key).value == pytest.approx(default)
    assert charts(at)


def test_methods_page_compares_the_methods_and_explains_case_two():
    at = AppTest.from_file(str(ROOT / "pages" / "methods.py"), default_timeout=TIMEOUT)
    at.run()
    no_trouble(at)
    table = at.dataframe[0].value
    assert list(table["method"]) == ["worst-case", "monte-carlo", "sobol", "unscented", "linear"]
    assert len(charts(at)) == 2  # ellipses over the cloud, convergence
    assert any("sampling noise" in w.value for w in at.warning)
    # in mm, as the table beside it (issue 13: the warnings were in m)
    noise = next(w.value for w in at.warning if "sampling noise" in w.value)
    assert re.search(r"The MPD \(\d[\d.e-]* mm\)", noise) and " m)" not in noise
    metrics = {m.label: m.value for m in at.metric}
    assert float(metrics["monte-carlo points inside the worst-case ellipse"].rstrip("%")) > 99
    at.number_input(key="epsilon").set_value(5.0).run()
    assert any(label.startswith("P(|end − target| ≤ 5 mm)") for label in
               (m.label for m in at.metric))  # fmt: skip
    at.button(key="load_case_2").click().run()
    no_trouble(at)
    assert sum("do not spread like an ellipse" in w.value for w in at.warning) >= 3
    at.multiselect(key="methods").set_value(["linear"]).run()
    assert list(at.dataframe[0].value["method"]) == ["linear"]


def _values(array: object) -> np.ndarray:
    """A Plotly JSON array: a list, or plotly.py's typed-array form ``{dtype, bdata}``."""
    if isinstance(array, dict):
        return np.frombuffer(base64.b64decode(array["bdata"]), dtype=array["dtype"])
    return np.asarray(array, dtype=float)


def test_the_bars_show_the_numbers_of_the_results_table():
    at = explore()
    at.slider(key="payload").set_value(2.0).run()
    no_trouble(at)
    table = at.dataframe[0].value
    _, _, mpd, area = charts(at)  # end effector, close-up, MPD bars, area bars (page order)
    assert mpd["data"][0]["x"] == list(table["section"])
    # MPDs within 10 % of the best: bars relative to it, and said so; areas 19 % apart here
    # (payload 2 kg): from zero, as before
    shown = table["MPD [mm]"].to_numpy()
    np.testing.assert_allclose(_values(mpd["data"][0]["customdata"]), shown, rtol=1e-12)
    np.testing.assert_allclose(_values(mpd["data"][0]["y"]), (shown / shown.min() - 1) * 100,
                               rtol=1e-9, atol=1e-12)  # fmt: skip
    assert "relative to the best" in mpd["layout"]["title"]["text"]
    assert mpd["layout"]["yaxis"]["title"]["text"] == "MPD: above the best [%]"
    np.testing.assert_allclose(_values(area["data"][0]["y"]), table["area [mm²]"], rtol=1e-12)
    assert "relative" not in area["layout"]["title"]["text"]


def test_charts_update_in_place_with_the_pinned_streamlit():
    # Explore's speed rests on reusing the plotly.js Streamlit ships (dashboard/livechart.py):
    # if a Streamlit upgrade renames its chunk or stops it defining window.Plotly, say so here
    # rather than let every chart fall back to the slower st.plotly_chart unnoticed.
    assert livechart.available()
    chunk = Path(st.__file__).parent / "static" / "static" / "js" / livechart.CHUNK
    assert "window.Plotly=" in chunk.read_text(encoding="utf-8")


def test_without_the_plotly_chunk_the_charts_fall_back_to_st_plotly_chart(monkeypatch):
    live = [[t.get("name") for t in f["data"]] for f in charts(explore())]
    monkeypatch.setattr(livechart, "CHUNK", None)
    at = explore()
    no_trouble(at)
    assert not charts(at)
    fallback = [[t.get("name") for t in json.loads(e.proto.spec)["data"]]
                for e in at.get("plotly_chart")]  # fmt: skip
    assert fallback == live and len(live) == 4


def test_a_core_error_in_a_page_shows_at_the_results_and_keeps_the_sidebar(monkeypatch):
    def failing(*args, **kwargs):
        raise crosslink.CrosslinkError("the solver gave up (a test)")

    monkeypatch.setattr(compute, "study", failing)
    at = explore()
    assert not at.exception
    assert any("the solver gave up" in e.value for e in at.main.error)
    assert at.slider(key="payload").value == pytest.approx(5.0)  # the settings still work
    assert not charts(at)


def test_the_sidebar_is_drawn_even_when_the_page_fails(monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("a bug in the page")

    monkeypatch.setattr(compute, "study", broken)
    at = explore()
    assert len(at.exception) == 1
    assert "a bug in the page" not in at.exception[0].message  # redacted: no traceback shown
    assert at.slider(key="payload").value == pytest.approx(5.0)  # the settings still work


#: Characters that need an emoji font (which a classroom's machines may lack: they print as
#: empty boxes): pictographs, dingbats such as ✅ ❌ ⚠, arrows such as ⬇.
EMOJI = re.compile("[\U0001f000-\U0001faff\u2600-\u27bf\u2b00-\u2bff\ufe0f]")


@pytest.mark.parametrize(
    ("page", "query"),
    [("app.py", {}), ("pages/explore.py", {"T": "2"}), ("pages/stiffness.py", {"l": "0.6"}),
     ("pages/sensitivity.py", {}), ("pages/methods.py", {"T": "2", "samples": "256"}),
     ("pages/motion.py", {}), ("pages/explore.py", {"payload": "abc", "hc_t": "12"})],
)  # fmt: skip
def test_no_page_needs_an_emoji_font(page, query):
    """Issue 13: ✅/❌ and other emoji showed as empty boxes where no emoji font is installed."""
    at = AppTest.from_file(str(ROOT / page), default_timeout=TIMEOUT)
    for k, v in query.items():
        at.query_params[k] = v
    at.run()
    no_trouble(at)
    texts = []
    for kind in ("markdown", "caption", "title", "header", "subheader", "warning", "error",
                 "info", "button", "metric", "text", "toggle", "radio", "selectbox"):  # fmt: skip
        for element in at.get(kind):
            texts.append(str(element.proto))
    for frame in at.dataframe:
        texts.append(frame.value.to_string())
    texts += [json.dumps(figure, ensure_ascii=False) for figure in charts(at)]  # ▶ ❚❚ once
    found = {c for t in texts for c in EMOJI.findall(t)}
    assert not found, found


def test_case_2_on_explore_is_one_warning_not_six():
    """Issue 13: six near-identical validity warnings pushed the chart below the fold."""
    at = explore({"T": "2"})
    no_trouble(at)
    [warning] = at.warning
    assert warning.value.startswith("**solid circle, hollow circle, solid rectangle, hollow "
                                    "rectangle, solid trapezoid, hollow trapezoid** (case 2): "
                                    "The end positions of each of these 6 sections")  # fmt: skip
    result = compute.study(dict(crosslink.PAPER_SECTIONS), crosslink.PAPER_CASES[2],
                           crosslink.StudyOptions())  # fmt: skip
    shares = [r.validity.nonlinearity for r in result.results]
    assert f"{min(shares):.1%} to {max(shares):.1%} of their variance" in warning.value
    spread = max(r.validity.end_angle_spread for r in result.results)
    assert f"span up to {spread:.3g} rad" in warning.value


def test_a_left_out_section_is_said_above_the_results():
    """Issue 13: with a bad input the main area quietly drew five panels."""
    at = explore({"st_b": "70", "cs1": "i_beam;I;b=50;h=100;tf=8;tw=5",
                  "cs2": "solid_circle;solid_circle;r=20"})  # fmt: skip
    no_trouble(at)
    [warning] = [w.value for w in at.warning if "left out" in w.value]
    # each named with its reason, in mm, above the results (issue 13, item 3)
    first, second, tail = warning.split("\n\n")
    assert first.startswith("**solid trapezoid left out**: " + plain.markdown(
        "solid_trapezoid.b = 70 mm is invalid: must be < the long side a = 60 mm"))
    assert second == (f"**{plain.markdown('solid_circle')} left out**: "
                      + plain.markdown("its name is taken by another section"))
    assert tail.startswith("The sidebar marks the input")
    assert len(at.dataframe[0].value) == 6  # five of the paper's and the I-beam


def test_the_notice_s_button_opens_the_group_that_holds_the_bad_input():
    """Issue 13 item 3: a link from the notice to the input."""
    at = explore({"st_b": "70", "cs2": "solid_circle;solid_circle;r=20"})
    no_trouble(at)
    assert "st_b" not in {s.key for s in at.sidebar.slider}  # its group is closed
    labels = [b.label for b in at.button if b.key and b.key.startswith("goto_")]
    assert labels == ["Open the input of solid trapezoid", "Open the input of your sections"]
    at.button(key="goto_sec_st").click().run()
    no_trouble(at)
    assert at.session_state["open_sec_st"] is True
    assert "st_b" in {s.key for s in at.sidebar.slider}  # now drawn, with its error under it
    assert any("70 mm" in e.value for e in at.sidebar.error)


def test_an_e_band_needs_the_elastic_link_and_then_adds_a_parameter():
    """Issue 11, item 2: E uncertain from the sidebar, with its error at its own input."""
    at = explore({"E_tol": "5"}, open_groups=("tolerances",))
    no_trouble(at)
    errors = [e.value for e in at.sidebar.error]
    assert len(errors) == 1 and "Young's modulus E" in errors[0] and "elastic" in errors[0]
    at = explore({"E_tol": "5", "elastic": "true"})
    no_trouble(at)
    assert not at.sidebar.error
    table = at.dataframe[0].value
    plain = explore({"elastic": "true"}).dataframe[0].value
    assert (table["runs"] == 2 * plain["runs"]).all()


# -- arms of two and three links, or under feedback (issue 12, item 7) -------------------------
def page(name: str, query: dict[str, str], open_groups: tuple[str, ...] = ()) -> AppTest:
    at = AppTest.from_file(str(ROOT / "pages" / f"{name}.py"), default_timeout=TIMEOUT)
    for k, v in query.items():
        at.query_params[k] = v
    for group in open_groups:
        at.session_state[f"open_{group}"] = True
    return at.run()


@pytest.mark.parametrize(("name", "n_charts"), [("explore", 4), ("motion", 2), ("methods", 2)])
def test_two_links_draw_explore_motion_and_methods(name, n_charts):
    query = {"links": "2", "samples": "1024"} if name == "methods" else {"links": "2"}
    at = page(name, query)
    no_trouble(at)
    assert len(charts(at)) == n_charts
    assert any("**2-link arm**" in m.value for m in at.markdown)
    if name == "explore":
        table = at.dataframe[0].value
        assert table["section on link 1"].tolist() == [
            n.replace("_", " ") for n in crosslink.PAPER_SECTIONS]  # fmt: skip
        assert (table["minor / major [–]"] > 0).all()
    if name == "motion":
        assert "2-link arm" in charts(at)[1]["layout"]["title"]["text"]


def test_the_one_link_arm_looks_as_it_does_today():
    at = explore()
    assert not any("-link arm**" in m.value or "one-link arm**" in m.value for m in at.markdown)
    assert "section" in at.dataframe[0].value.columns


@pytest.mark.slow
def test_three_links_and_pd_from_the_url():
    query = {"links": "3", "l2_sec": "hollow_circle", "l3_len": "0.25", "q3": "-20",
             "control": "pd", "bw": "8"}  # fmt: skip
    at = page("explore", query, open_groups=("arm",))
    no_trouble(at)
    text = next(m.value for m in at.markdown if "-link arm**" in m.value)
    assert "**3-link arm**" in text and "link 2: hollow circle, 0.4 m" in text
    assert "link 3: solid circle, 0.25 m, joint 3 to -20°" in text and "8 Hz" in text
    assert at.sidebar.selectbox(key="l2_sec").value == "hollow_circle"
    for k, v in query.items():
        assert at.query_params[k] == v
    one_pd = page("explore", {"control": "pd"})
    assert any("one-link arm**, driven **PD control**" in m.value for m in one_pd.markdown)


def test_an_arm_with_elastic_links_is_drawn_and_refuses_a_band_of_e_at_its_input():
    """An arm's links bend too (each run's static deflection at its end pose); a band of E is
    the one-link study's, said at the E input."""
    at = page("explore", {"links": "2", "elastic": "true"})
    no_trouble(at)
    assert not at.sidebar.error and charts(at)
    rigid = page("explore", {"links": "2"})
    mpd = at.dataframe[0].value["MPD [mm]"].tolist()
    assert mpd != rigid.dataframe[0].value["MPD [mm]"].tolist()
    at = page("explore", {"links": "2", "elastic": "true", "E_tol": "5"},
              open_groups=("tolerances",))  # fmt: skip
    no_trouble(at)
    errors = [e.value for e in at.sidebar.error]
    assert len(errors) == 1 and "take their materials' E" in errors[0]
    assert any("Fix the setting" in i.value for i in at.info)
    assert not charts(at)


def test_a_left_out_section_on_link_two_is_said_at_its_input():
    at = page("explore", {"links": "2", "l2_sec": "solid_trapezoid", "st_b": "70"},
              open_groups=("arm",))  # fmt: skip
    no_trouble(at)
    errors = [e.value for e in at.sidebar.error]
    assert any("Link 2: solid trapezoid** is left out" in e for e in errors)
    assert not charts(at)


def test_link_two_takes_a_section_of_one_s_own_of_any_family():
    """Issue 21: links 2 and 3 took only the paper's six; now one's own sections too."""
    tube = "rectangular_tube;my tube;b=40;h=70;tw=4;tf=6"
    at = page("explore", {"links": "2", "cs2": tube, "l2_sec": "cs2"}, open_groups=("arm",))
    no_trouble(at)
    assert not at.sidebar.error
    box = at.sidebar.selectbox(key="l2_sec")
    assert box.value == "cs2" and "my tube (your section 2)" in box.options
    assert "your section 1" not in " ".join(box.options)  # an empty slot is not offered
    text = next(m.value for m in at.markdown if "-link arm**" in m.value)
    assert "link 2: my tube, 0.4 m" in text
    table = at.dataframe[0].value
    assert "my tube" in table["section on link 1"].tolist()  # it is compared on link 1 too
    # the arm's link 2 is that section, re-solved to the common area as the six are
    from dashboard import sidebar
    from dashboard.params import SETTINGS

    values = {key: s.default for key, s in SETTINGS.items()}
    values.update({"links": "2", "cs2": tube, "l2_sec": "cs2"})
    inputs, _ = sidebar.build(values)
    assert inputs.arm is not None
    link2 = inputs.arm.others[0].section
    assert link2 is inputs.sections["my tube"] and link2.kind == "rectangular_tube"
    assert link2.area == pytest.approx(crosslink.PAPER_AREA, rel=1e-12)


@pytest.mark.parametrize(("query", "said"), [
    ({"l2_sec": "cs3"}, "Link 2: your section 3** is not there: add it under Your sections"),
    ({"l2_sec": "cs1", "cs1": "rectangular_tube;solid_circle;b=40;h=70;tw=4;tf=6"},
     "Link 2: solid circle** is left out (an input of it is invalid): fix it under Your "
     "sections"),
])  # fmt: skip
def test_a_missing_or_left_out_section_of_one_s_own_on_link_two_is_said_at_its_input(query,
                                                                                     said):
    at = page("explore", {"links": "2", **query}, open_groups=("arm",))
    no_trouble(at)
    assert any(said in e.value for e in at.sidebar.error)
    assert not charts(at)


@pytest.mark.slow  # 10-14 s; the browser test downloads the same CSV and design file
def test_the_arms_csv_equals_the_command_line_on_its_design_file(capsys, tmp_path):
    from crosslink.export import table_csv
    from crosslink.multilink import arm_table
    from dashboard import armviews, sidebar
    from dashboard.params import SETTINGS

    values = {key: s.default for key, s in SETTINGS.items()}
    values.update({"links": "2", "l2_sec": "hollow_rectangle", "control": "pd", "T": 0.6,
                   "payload": 2.5})  # fmt: skip
    inputs, _ = sidebar.build(values)
    assert inputs.ready and inputs.arm is not None
    results = compute.arm_study(inputs.arm, inputs.sections, inputs.case, inputs.options)
    path = tmp_path / "crosslink-arm.toml"
    path.write_text(armviews.design_text(inputs))
    assert table_csv(arm_table(results)) == cli_csv(capsys, "study", "--design", str(path))


def test_the_sensitivity_page_gives_each_link_of_the_arm():
    at = page("sensitivity", {"links": "2", "l2_sec": "hollow_circle"})
    no_trouble(at)
    tables = [d.value for d in at.dataframe]
    assert len(tables) == 2
    per_link = tables[1]
    assert len(per_link) == 2 * 6 and per_link["link"].tolist() == [1, 2] * 6
    assert set(per_link[per_link["link"] == 2]["section"]) == {"hollow circle"}
    assert "" in per_link["c_t"].tolist()  # a solid circle on link 1 has no wall


def test_a_number_that_does_not_apply_is_a_dash_not_none():
    """Issue 23: the Pareto table showed "None" where a dimension is another family's."""

    def script():
        import math

        import pandas as pd

        from dashboard import views

        views.numbers_table(pd.DataFrame({
            "family": ["hollow_circle", "i_beam"], "t [mm]": [2.0, math.nan],
            "tw [mm]": [math.nan, 5.4361], "mass [kg]": [1.0, 2.0],
            "label [mm]": ["a", "b"]}), "t")  # fmt: skip

    at = AppTest.from_function(script, default_timeout=TIMEOUT).run()
    no_trouble(at)
    shown = at.dataframe[0].value
    assert shown["t [mm]"].tolist() == ["2", views.NOT_APPLICABLE]
    assert shown["tw [mm]"].tolist() == [views.NOT_APPLICABLE, "5.436"]
    assert shown["mass [kg]"].tolist() == [1.0, 2.0]  # numbers stay numbers
    assert shown["label [mm]"].tolist() == ["a", "b"]  # text stays text


def test_the_overview_with_no_bands_draws_its_bars_from_zero():
    """Review finding: with every band 0 the ellipses' areas are 0, and the Overview's bars,
    forced relative to the least, raised a traceback."""
    zero = {k: "0" for k in ("dim_lo", "dim_hi", "len_lo", "len_hi", "tq_lo", "tq_hi")}
    at = fresh(zero)
    no_trouble(at)
    assert not at.error
    assert len(charts(at)) == 5
