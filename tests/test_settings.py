"""The dashboard's settings store: URL parsing and writing, and groups that draw lazily."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dashboard import params as P
from dashboard.sidebar import build
from tests.test_app import explore


def keys(widgets) -> set:
    return {w.key for w in widgets}


# -- pure functions ------------------------------------------------------------------------
def test_defaults_come_from_the_declarations_and_build_the_paper_study():
    values, notes = P.settings_from_url({})
    assert notes == []
    assert values["payload"] == 5.0 and values["axis"] == "height" and values["gravity_on"]
    inputs, solved = build(values)
    assert inputs.ready and not inputs.errors and not solved
    assert len(inputs.sections) == 6


@pytest.mark.parametrize(
    ("key", "text", "expected"),
    [
        ("payload", "abc", "a number from 0 to 20"),
        ("payload", "nan", "a number from 0 to 20"),
        ("T", "-inf", "a number from 0 to 10"),
        ("theta", "181", "a number from -180 to 180"),
        ("axis", "diagonal", "one of height, width"),
        ("gravity_on", "yes", "true or false"),
    ],
)
def test_an_invalid_url_value_is_named_with_what_would_be_valid(key, text, expected):
    values, [note] = P.settings_from_url({key: text})
    assert f"`{key}={text}`" in note and expected in note
    assert values[key] == P.SETTINGS[key].default


def test_unknown_and_page_keys():
    values, notes = P.settings_from_url({"junk": "1", "overlay": "true"})
    assert notes == ["`junk` is not a setting of this app"]  # page keys are not ours to judge
    assert "overlay" not in values


@given(st.sampled_from(sorted(P.SETTINGS)), st.data())
def test_every_valid_value_round_trips_through_its_url_text(key, data):
    setting = P.SETTINGS[key]
    if isinstance(setting, P.Param):
        value = data.draw(st.floats(setting.low, setting.high))
    elif isinstance(setting, P.Choice):
        value = data.draw(st.sampled_from(setting.options))
    else:
        value = data.draw(st.booleans())
    assert P.parse(setting, P.url_text(value)) == value


def test_url_text_is_short():
    assert [P.url_text(v) for v in (45.0, 2.5, True, "width")] == ["45", "2.5", "true", "width"]


# -- in the app ---------------------------------------------------------------------------
def test_a_collapsed_group_draws_no_inputs_but_its_url_value_is_used_and_kept():
    default = explore()
    at = explore({"l": "0.6", "sc_r": "21"})
    assert not at.exception
    assert {"l", "sc_r"}.isdisjoint(keys(at.slider))  # their groups are collapsed
    assert "payload" in keys(at.slider)  # the case group is open
    assert [m.value for m in at.metric] != [m.value for m in default.metric]
    assert at.query_params["l"] == "0.6" and at.query_params["sc_r"] == "21"


def test_a_value_set_in_a_group_survives_closing_it():
    at = explore(open_groups=("sec_hc",))
    at.slider(key="hc_t").set_value(6.0).run()
    at.session_state["open_sec_hc"] = False
    at.run()
    assert "hc_t" not in keys(at.slider)
    assert at.query_params["hc_t"] == "6"
    assert at.dataframe[0].value is not None
    at.session_state["open_sec_hc"] = True
    at.run()
    assert at.slider(key="hc_t").value == pytest.approx(6.0)


def test_back_to_the_default_removes_the_value_from_the_url():
    at = explore({"payload": "2.5"})
    assert at.query_params["payload"] == "2.5"
    at.slider(key="payload").set_value(5.0).run()
    assert "payload" not in at.query_params


def test_an_error_in_a_collapsed_group_is_shown_under_its_header():
    at = explore({"st_b": "70"})
    [error] = [e.value for e in at.sidebar.error]
    assert "short parallel side [mm] = 70" in error
    assert "open “solid trapezoid [mm]” to change it" in error
    assert len(at.dataframe[0].value) == 5


def test_choosing_a_material_sets_the_density():
    at = explore(open_groups=("conventions",))
    at.selectbox(key="material").set_value("aluminium").run()
    assert at.slider(key="rho").value == pytest.approx(2700.0)
    assert at.query_params["material"] == "aluminium"
    assert at.query_params["rho"] == "2700"


def test_no_widget_warns_about_values_set_through_session_state():
    at = explore(open_groups=("case", "tolerances", "conventions", "sec_sc"))
    assert not at.exception
    assert not [w.value for w in at.warning if "Session State" in w.value]
