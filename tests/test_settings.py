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
    values, notes, kept = P.settings_from_url({})
    assert notes == [] and kept == {}
    assert values["payload"] == 5.0 and values["axis"] == "height" and values["gravity_on"]
    inputs, solved = build(values)
    assert inputs.ready and not inputs.errors and not solved
    assert len(inputs.sections) == 6


@pytest.mark.parametrize(
    ("key", "text", "expected"),
    [
        ("payload", "abc", "a number from 0 to 20"),
        ("payload", "nan", "a number from 0 to 20"),
        ("T", "-inf", "a number from 0.05 to 10"),
        ("theta", "181", "a number from -180 to 180"),
        ("axis", "diagonal", "one of height, width"),
        ("gravity_on", "yes", "true or false"),
        ("drawing", "t=0.05", "tolerance t = '0.05' is invalid: must be a tolerance with its"),
        ("drawing", "t", "tolerance entry = 't' is invalid: must be KEY=TOL"),
        ("drawing", "x" * 401, "text of at most 400 characters"),
    ],
)
def test_an_invalid_url_value_is_named_with_what_would_be_valid(key, text, expected):
    values, [note], kept = P.settings_from_url({key: [text]})
    assert f"{key}={P.quote(text)!r} is not valid here" in note and expected in note
    assert values[key] == P.SETTINGS[key].default and key not in kept


def test_unknown_and_page_keys():
    values, notes, kept = P.settings_from_url({"junk": ["1"], "overlay": ["true"]})
    assert notes == ["1 key is not a setting of this app: junk"]
    assert "overlay" not in values and kept == {"overlay": "true"}  # Streamlit reads it


@given(st.sampled_from(sorted(P.SETTINGS)), st.data())
def test_every_valid_value_round_trips_through_its_url_text(key, data):
    setting = P.SETTINGS[key]
    if isinstance(setting, P.Param):
        value = data.draw(st.floats(setting.low, setting.high))
    elif isinstance(setting, P.Choice):
        value = data.draw(st.sampled_from(setting.options))
    elif isinstance(setting, P.Custom):
        value = data.draw(st.sampled_from(["", "i_beam;I;b=50;h=100;tf=8;tw=5"]))
    elif isinstance(setting, P.Text):
        value = data.draw(st.sampled_from(["", "dimension=IT9; link1.t=±0.05mm"]))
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


# -- a link's text is never markup, and notices are bounded (issue 10, items 3 and 8) --------
HOSTILE = [
    "`**bold**`",
    "x`\n\n[click here](https://evil.example/login)",
    "![t](https://evil.example/track.png)",
    "<img src=https://evil.example/t.png><script>alert(1)</script>",
    "a\r\nb\tc\x00d",
    "[[x]]",
    "y" * 100_000,
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_text_in_a_value_or_a_key_gives_one_bounded_plain_line(text):
    values, notes, kept = P.settings_from_url({"payload": [text], text: ["1"]})
    assert len(notes) == 2 and kept == {}
    for note in notes:
        assert "\n" not in note and "\r" not in note and "\x00" not in note
        assert len(note) < 200
    assert values["payload"] == P.PAYLOAD.default


def test_unknown_keys_are_counted_not_all_echoed():
    raw = {f"junk{i}": ["1"] for i in range(1000)}
    _, notes, kept = P.settings_from_url(raw)
    assert notes == [
        "1000 keys are not settings of this app: junk0, junk1, junk2, junk3, junk4 and 995 more"
    ]
    assert kept == {}


def test_many_bad_values_are_listed_up_to_a_bound():
    raw = {p.key: ["bad"] for p in P.SETTINGS.values()}
    _, notes, _ = P.settings_from_url(raw)
    assert len(notes) == P.MAX_NOTICES + 1 and notes[-1].startswith("and ")
    assert sum(len(n) for n in notes) < 2000


def test_a_repeated_key_is_noticed_and_its_last_value_read():
    values, notes, kept = P.settings_from_url({"T": ["abc", "2"]})
    assert notes == ["T is given 2 times; only the last, '2', is read"]
    assert values["T"] == 2.0 and kept == {"T": "2"}
    values, notes, kept = P.settings_from_url({"T": ["2", "abc"]})
    assert "T is given 2 times" in notes[0] and "T='abc' is not valid here" in notes[1]
    assert values["T"] == P.MOTION_TIME.default and kept == {}


@pytest.mark.parametrize(
    ("key", "text", "expected"),
    [
        ("samples", "7", "one of 256, 512"),
        ("samples", "1e9", "one of 256"),
        ("seed", "-1", "a number from 0 to 2.14748e+09"),
        ("seed", "1.5", "a whole number"),
        ("epsilon", "x", "a number from 0.001 to 1000"),
        ("overlay", "maybe", "true or false"),
        ("equal_axes", "2", "true or false"),
        ("sens_length", "", "true or false"),
    ],
)
def test_the_pages_widget_keys_get_notices_too(key, text, expected):
    """They were dropped by Streamlit with no word."""
    _, [note], kept = P.settings_from_url({key: [text]})
    assert note.startswith(f"{key}={text!r} is not valid here") and expected in note
    assert kept == {}


def test_valid_page_keys_are_kept_for_streamlit():
    raw = {"samples": ["1024"], "seed": ["7"], "epsilon": ["0.5"], "overlay": ["true"]}
    _, notes, kept = P.settings_from_url(raw)
    assert notes == [] and kept == {k: v[0] for k, v in raw.items()}


def _markdown_text(at) -> str:
    """Everything the page renders as markdown (where a link's text must never go)."""
    kinds = ("markdown", "warning", "error", "info", "caption", "title", "subheader", "success")
    return "\n".join(str(e.value) for kind in kinds for e in getattr(at, kind))


def test_a_crafted_link_puts_no_markup_into_the_apps_notice():
    evil = "x`\n\n**bold** [click](https://evil.example/login) ![t](https://evil.example/t.png)"
    at = explore({"payload": evil, evil: "1"})
    assert not at.exception
    assert "click" not in _markdown_text(at) and "evil" not in _markdown_text(at)
    [plain] = [t.value for t in at.sidebar.text]
    assert "[click](https://evil" in plain and "\\n" in plain  # plain text, newline escaped


def test_a_link_with_a_thousand_unknown_keys_opens_with_a_short_notice():
    at = explore({f"k{i}": "1" for i in range(999)} | {"T": "2"})  # Streamlit reads <= 1000
    assert not at.exception
    [plain] = [t.value for t in at.sidebar.text]
    assert "999 keys are not settings of this app" in plain and len(plain) < 300
    assert at.slider(key="T").value == 2.0


# -- bands as on the drawing ---------------------------------------------------------------
def test_bands_as_drawn_reach_the_study_and_their_sizes_are_shown():
    at = explore({"drawing": "dimension=±0.05mm; link1.t=IT9"}, open_groups=("tolerances",))
    assert not at.exception and not at.sidebar.error
    inputs, _ = build(P.settings_from_url({"drawing": ["dimension=±0.05mm; link1.t=IT9"]})[0])
    assert inputs.options is not None
    import crosslink

    # the same tolerances as the API's, the CLI's --tol and a design file's (test_drawing.py)
    assert inputs.options.tolerances == crosslink.Tolerances(
        drawing={"dimension": "±0.05 mm", "link1.t": "IT9"})
    shown = " ".join(m.value for m in at.sidebar.markdown).replace("\\", "").replace(
        "\u2060", "")  # markdown's escapes
    # IT9 at 6 mm: 30 µm, ±IT/2; ±0.05 mm on the solid circle's 20 mm radius: 0.25 %
    assert "t 6 mm: IT9 (link1.t) = ±0.015 mm (±0.250%)" in shown
    assert "solid circle (link 1)**: r 20 mm: ±0.05 mm (dimension) = ±0.05 mm (±0.250%)" in shown
    assert "joint 1**: torque: ±0.200% of the command" in shown
    assert at.query_params["drawing"] == "dimension=±0.05mm; link1.t=IT9"
    default = explore()
    assert [m.value for m in at.metric] != [m.value for m in default.metric]


@pytest.mark.parametrize(("text", "shown"), [
    ("link2.t=IT7", "tolerance link2.t = 'IT7' is invalid: must be given for a parameter"),
    ("t=±12mm", "t (a size of 10 mm) = '±12 mm' is invalid: must be a band within ±100 %"),
    ("length=IT7", "length (a size of 600 mm) = 'IT7' is invalid: must be a size in (0, 500] mm"),
])  # fmt: skip
def test_a_drawing_that_cannot_apply_is_shown_at_its_input_and_the_page_waits(text, shown):
    at = explore({"drawing": text, "l": "0.6"})
    assert not at.exception
    [error] = [e.value for e in at.sidebar.error]
    assert shown in error.replace("\\", "").replace("\u2060", "")  # markdown's escapes
    assert "open “Tolerances [% of nominal, or as drawn]” to change it" in error
    assert not at.metric  # nothing computed from bands that cannot apply


def test_the_joints_errors_reach_the_study_in_the_units_people_give():
    import math

    import crosslink

    query = {"j_off": "10", "enc": "4096", "backlash": "1"}
    inputs, _ = build(P.settings_from_url({k: [v] for k, v in query.items()})[0])
    assert inputs.options is not None
    [joint] = inputs.options.tolerances.joints
    arcsec = math.pi / 180 / 3600
    assert joint == crosslink.JointErrors(offset=10 * arcsec, counts=4096, backlash=60 * arcsec)
    at = explore(query)
    assert not at.exception and not at.sidebar.error
    default = explore()
    assert [m.value for m in at.metric] != [m.value for m in default.metric]


def test_too_many_joint_errors_for_the_worst_case_are_said_on_the_page():
    at = explore({"links": "3", "j_off": "10", "enc": "4096", "backlash": "1"})
    assert not at.exception
    shown = " ".join(e.value for e in at.error)  # refused before it starts (2^18 runs)
    assert "Not started: these settings would take" in shown
    [at_input] = [e.value.replace("\\", "") for e in at.sidebar.error]  # and at the joints
    assert "Joint errors" in at_input and "open “Tolerances" in at_input
    assert "must be at most 16 for the worst case" in at_input.replace("\u2060", "")
