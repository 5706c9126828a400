"""Sections of one's own on the dashboard: their text, the form, the URL and the CLI."""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from streamlit.testing.v1 import AppTest

import crosslink
from crosslink.designfile import read_design
from crosslink.export import study_csv
from crosslink.presets import example_section
from crosslink.sections import SECTION_TYPES, Polygon
from dashboard import compute, custom, style, views
from dashboard import params as P
from dashboard.sidebar import build
from tests.test_app import ROOT, TIMEOUT, cli_csv

IBEAM = "i_beam;I 100;b=50;h=100;tf=8;tw=5"
TRIANGLE = "polygon;Tri;outer=0 0,70 0,35 60;hole=25 12,45 12,35 30"
FAMILIES = sorted(SECTION_TYPES)


# -- the text of a section ---------------------------------------------------------------
def test_a_text_gives_the_section_in_metres():
    name, section = custom.parse(IBEAM)
    assert name == "I 100" and section == crosslink.IBeam(b=0.05, h=0.1, tf=0.008, tw=0.005)
    name, poly = custom.parse(TRIANGLE)
    assert isinstance(poly, Polygon) and poly.area == pytest.approx(
        0.07 * 0.06 / 2 - 0.02 * 0.018 / 2
    )


@pytest.mark.parametrize("kind", FAMILIES)
def test_every_family_round_trips_through_its_text(kind):
    section = example_section(kind)
    name, again = custom.parse(custom.section_text(f"my {kind}", section))
    assert name == f"my {kind}"
    assert again.kind == kind
    assert again.area == pytest.approx(section.area, rel=1e-12)


@given(kind=st.sampled_from([k for k in FAMILIES if k != "polygon"]),
       factor=st.floats(0.5, 2.0))  # fmt: skip
def test_millimetres_become_metres_exactly_as_the_sliders_convert(kind, factor):
    dims = {k: round(v * 1e3 * factor, 3) for k, v in example_section(kind).dimensions.items()}
    try:
        _, section = custom.parse(custom.text_of(kind, "x", dims))
    except ValueError:
        return  # a scaled shape may break its own rule (e.g. a trapezoid's sides)
    assert section.dimensions == {k: P.to_si(v, 1000) for k, v in dims.items()}


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("x", "FAMILY;NAME;DIM=VALUE"),
        ("beam;I;b=1", "a family among i_beam, channel"),
        ("i_beam;;b=50;h=100;tf=8;tw=5", "a name of 1 to 30 printable characters"),
        ("i_beam;" + "n" * 31 + ";b=50;h=100;tf=8;tw=5", "a name of 1 to 30"),
        ("i_beam;I;b=50", "i_beam with each of b, h, tf, tw once, in mm"),
        ("i_beam;I;b=50;b=50;h=100;tf=8;tw=5", "each of b, h, tf, tw once"),
        ("i_beam;I;b=50;h=100;tf=8;tw", "DIM=VALUE items after the name, not 'tw'"),
        ("i_beam;I;b=50;h=100;tf=8;tw=abc", "a number in mm for tw, not 'abc'"),
        ("i_beam;I;b=50;h=100;tf=8;tw=inf", "a number in mm from -1000000 to 1000000 for tw"),
        ("i_beam;I;b=50;h=60;tf=49;tw=5", "a valid I-beam (i_beam.tf = 49 mm is invalid: must "
                                          "be < 0.5 × h = 30 mm. Make tf thinner or h larger)"),
        ("solid_circle;c;r=0", "solid_circle.r = 0 mm is invalid"),
        ("polygon;P;outer=0 0,10 0", "the outline with 3 to 500 vertices (it has 2)"),
        ("polygon;P;outer=0 0,10 0,5", "the outline as 'W V' pairs in mm"),
        ("polygon;P;hole=0 0,1 0,0 1", "one outer=W V,W V,… (mm)"),
        ("polygon;P;outer=0 0,10 0,5 8;height=3", "one outer=W V,W V,… (mm)"),
        ("polygon;P;outer=0 0,20 0,0 10,10 12", "a valid Polygon (polygon.outer = 'edges"),
        ("polygon;P;outer=0 0,10 0,5 8;hole=4 1,6 1,5 30", "a hole strictly inside the outline"),
        ("i_beam;I;" + "b=1;" * 4000, "at most 12000 characters"),
    ],
)  # fmt: skip
def test_a_bad_text_says_what_would_be_valid(text, expected):
    with pytest.raises(ValueError, match=r".") as err:
        custom.parse(text)
    assert expected in str(err.value)


def test_typed_and_uploaded_vertices():
    typed = "0, 0\n70 0\n35;60\n\n\n25,12\n45,12\n35,30\n"
    rings = [[(0.0, 0.0), (70.0, 0.0), (35.0, 60.0)], [(25.0, 12.0), (45.0, 12.0), (35.0, 30.0)]]
    assert custom.read_vertices(typed) == rings
    assert custom.read_vertices(custom.vertices_text(rings)) == rings
    assert (
        custom.read_csv(b"w,v,ring\n0,0,0\n70,0,0\n35,60,0\n25,12,1\n45,12,1\n35,30,1\n") == rings
    )
    assert custom.read_csv("\ufeff0,0\n70,0\n35,60\n".encode()) == rings[:1]  # a BOM, no rings


@pytest.mark.parametrize(
    ("read", "data", "expected"),
    [
        (custom.read_vertices, "", "no vertices"),
        (custom.read_vertices, "0, 0\n1, x\n", "line 2: '1, x' is not 'w, v' in mm"),
        (custom.read_vertices, "0 0 0\n", "line 1"),
        (custom.read_csv, b"\xff\xfe", "not UTF-8 text"),
        (custom.read_csv, b"w,v\n0,0\n1,a\n", "row 3: '1,a' is not numbers"),
        (custom.read_csv, b"0,0,0,0\n", "row 1: expected w, v [mm] and an optional ring number"),
        (custom.read_csv, b"0,0,0.5\n", "row 1: expected w, v"),
        (custom.read_csv, b"0,0,1\n1,0,1\n0,1,1\n", "no outline"),
    ],
)
def test_bad_vertices_name_the_line(read, data, expected):
    with pytest.raises(ValueError, match=r".") as err:
        read(data)
    assert expected in str(err.value)


# -- in the settings -----------------------------------------------------------------------
def test_a_link_adds_them_and_an_invalid_one_is_left_out_with_a_notice():
    raw = {"cs1": [IBEAM], "cs2": ["i_beam;bad;b=50;h=60;tf=49;tw=5"], "cs3": [TRIANGLE]}
    values, [note], kept = P.settings_from_url(raw)
    assert note.startswith("cs2='i_beam;bad;b=50;h=60;tf=49;tw=5' is not valid here (expected a "
                           "valid I-beam")  # fmt: skip
    assert note.endswith("; it is left out")
    assert kept == {"cs1": IBEAM, "cs3": TRIANGLE}
    inputs, _ = build(values)
    assert list(inputs.sections)[6:] == ["I 100", "Tri"] and not inputs.errors


def test_a_taken_name_leaves_the_section_out_and_says_so():
    values, _, _ = P.settings_from_url({"cs1": [IBEAM], "cs2": [IBEAM.replace("b=50", "b=60")],
                                        "cs3": ["solid_circle;solid_circle;r=20"]})  # fmt: skip
    inputs, _ = build(values)
    assert list(inputs.sections)[6:] == ["I 100"]
    assert "is left out: the name is taken" in inputs.errors["cs2"]
    assert "solid\\_circle" in inputs.errors["cs3"]  # escaped for markdown


def test_keep_equal_area_solves_ones_own_sections_too():
    values, _, _ = P.settings_from_url({"cs1": [IBEAM], "equal": ["true"]})
    inputs, solved = build(values)
    common = P.to_si(P.AREA.default, 10**6)  # the sidebar's common area, 1256.64 mm²
    assert inputs.sections["I 100"].area == pytest.approx(common, rel=1e-12)
    assert solved["cs1"].startswith("tw = ")
    values, _, _ = P.settings_from_url({"cs1": ["i_beam;I;b=10;h=20;tf=2;tw=1"],
                                        "equal": ["true"]})  # fmt: skip
    inputs, _ = build(values)
    assert "I" not in inputs.sections
    assert inputs.errors["cs1"].startswith(
        "**I** is left out: it cannot be re-solved to the common area (No i_beam.tw in (0, 10) "
        "mm gives the area 1257 mm²")
    assert inputs.errors["cs1"].endswith('turn off "Re-solve them to the common area" to keep '
                                         "its own area.")  # fmt: skip
    assert inputs.left_out["I"].startswith("No i_beam.tw")


def test_ones_own_sections_are_re_solved_to_the_papers_area_by_default():
    """Issue 23: a 672 mm² I-beam was crowned beside the paper's 1257 mm² sections."""
    values, _, _ = P.settings_from_url({"cs1": [IBEAM]})
    inputs, solved = build(values)
    own = custom.parse(IBEAM)[1]
    expected = crosslink.solve_equal_area(own, crosslink.PAPER_AREA, "tw")
    assert inputs.sections["I 100"] == expected  # the paper's own area, not the slider's
    assert solved["cs1"] == (f"tw = {expected.tw * 1e3:.3f} mm (re-solved to the common area, "
                             "1256.64 mm²)")  # fmt: skip
    # the paper's six are untouched: their Table 2 sizes
    assert {k: inputs.sections[k] for k in crosslink.PAPER_SECTIONS} == crosslink.PAPER_SECTIONS
    values, _, _ = P.settings_from_url({"cs1": [IBEAM], "cs_equal": ["false"]})
    inputs, solved = build(values)
    assert inputs.sections["I 100"] == own and "cs1" not in solved
    # off is off, also while the paper's six are kept at equal area (review finding)
    values, _, _ = P.settings_from_url({"cs1": [IBEAM], "cs_equal": ["false"],
                                        "equal": ["true"]})  # fmt: skip
    inputs, solved = build(values)
    assert inputs.sections["I 100"] == own and "cs1" not in solved
    assert "hollow_circle" in solved  # the six are re-solved


def test_a_free_area_design_added_from_the_design_page_says_it_will_be_re_solved():
    """Review finding: the toast said "every page compares it" while the sidebar re-solved it
    to the paper's area."""
    small = crosslink.IBeam(b=0.05, h=0.1, tf=0.006, tw=0.004)
    texts = {}
    for label, query in (("default", {}), ("off", {"cs_equal": "false"})):
        at = AppTest.from_string(
            "import crosslink\nimport streamlit as st\nfrom dashboard import design\n"
            "SECTION = crosslink.IBeam(b=0.05, h=0.1, tf=0.006, tw=0.004)\n"
            "st.session_state['toast'] = design._add_section('optimum I-beam', SECTION)\n",
            default_timeout=TIMEOUT)  # fmt: skip
        for k, v in query.items():
            at.query_params[k] = v
        at.run()
        assert not at.exception, [e.value for e in at.exception]
        texts[label] = at.session_state["toast"]
    assert texts["default"] == (
        f"optimum I\\-beam is among your sections, at {small.area * 1e6:.1f} mm²; but the "
        "sidebar's \"Re-solve them to the common area\" (under Your sections) re-solves it to "
        "1256.6 mm², which changes it (or leaves it out). Turn \"Re-solve them to the common "
        "area\" off to compare it as found.")  # fmt: skip
    assert texts["off"] == ("optimum I\\-beam is among your sections now: every page compares "
                            "it.")  # fmt: skip


# -- the form --------------------------------------------------------------------------------
def page(query: dict[str, str] | None = None, script: str = "pages/explore.py") -> AppTest:
    at = AppTest.from_file(str(ROOT / script), default_timeout=TIMEOUT)
    at.session_state["open_custom"] = True
    for k, v in (query or {}).items():
        at.query_params[k] = v
    return at.run()


def add(at: AppTest) -> AppTest:
    return next(b for b in at.sidebar.button if b.label == "Add section").click().run()


def shown(at: AppTest) -> list[str]:
    return at.dataframe[0].value["section"].tolist()[6:]


def test_the_form_adds_replaces_edits_and_removes():
    at = page()
    at.sidebar.text_input(key="new_name").input("My beam")
    at.sidebar.number_input(key="new_i_beam_tw").set_value(6.0)
    at = add(at)
    assert not at.exception and shown(at) == ["My beam"]
    assert at.query_params["cs1"] == "i_beam;My beam;b=50;h=100;tf=8;tw=6"
    at.sidebar.number_input(key="new_i_beam_tw").set_value(7.0)
    at = add(at)  # the same name: replaced, not added
    assert shown(at) == ["My beam"] and at.query_params["cs1"].endswith("tw=7")
    at.sidebar.selectbox(key="new_family").set_value("polygon").run()
    at.sidebar.text_input(key="new_name").input("")
    at = add(at)  # an empty name: the placeholder's
    assert shown(at) == ["My beam", "Polygon 1"]
    next(b for b in at.sidebar.button if b.key == "edit_cs1").click().run()
    assert at.sidebar.selectbox(key="new_family").value == "i_beam"
    assert at.sidebar.number_input(key="new_i_beam_tw").value == 7.0
    assert at.sidebar.text_input(key="new_name").value == "My beam"
    next(b for b in at.sidebar.button if b.key == "remove_cs1").click().run()
    assert shown(at) == ["Polygon 1"] and "cs1" not in at.query_params
    assert not at.exception


def test_the_form_refuses_a_bad_section_and_keeps_what_was_typed():
    at = page()
    at.sidebar.number_input(key="new_i_beam_h").set_value(60.0)
    at.sidebar.number_input(key="new_i_beam_tf").set_value(49.0)
    at = add(at)
    [error] = at.sidebar.error
    assert "not added: it must be a valid I-beam (i_beam.tf = 49 mm is invalid" in error.value
    assert at.sidebar.number_input(key="new_i_beam_tf").value == 49.0
    assert not shown(at) and "cs1" not in at.query_params
    assert len(at.get("bidi_component")) == 4  # the page's charts still drawn


@pytest.mark.parametrize(
    ("name", "expected"),
    [("solid_circle", "is the name of a paper section"), ("a;b", "the name must be a name of")],
)
def test_the_form_refuses_a_bad_name(name, expected):
    at = page()
    at.sidebar.text_input(key="new_name").input(name)
    at = add(at)
    assert expected in at.sidebar.error[0].value and not shown(at)


def test_the_form_refuses_bad_typed_vertices():
    at = page()
    at.sidebar.selectbox(key="new_family").set_value("polygon").run()
    at.sidebar.text_area(key="new_vertices").input("0, 0\n10, 0\n5, oops\n")
    at = add(at)
    assert "line 3: '5, oops' is not 'w, v' in mm" in at.sidebar.error[0].value


def test_at_most_six_of_ones_own():
    query = {key: f"solid_circle;c{k};r=20" for k, key in enumerate(custom.KEYS)}
    at = page(query)
    at.sidebar.text_input(key="new_name").input("seventh")
    at = add(at)
    assert "at most 6 sections of your own" in at.sidebar.error[0].value
    assert len(shown(at)) == 6


@pytest.mark.parametrize("script", ["pages/explore.py", "pages/stiffness.py",
                                    "pages/sensitivity.py", "pages/motion.py",
                                    "pages/methods.py"])  # fmt: skip
def test_every_page_compares_them(script):
    at = page({"cs1": IBEAM, "cs2": TRIANGLE}, script)
    assert not at.exception and not at.error, [e.value for e in (*at.exception, *at.error)]
    if script in ("pages/motion.py", "pages/methods.py"):
        assert {"I 100", "Tri"} <= set(at.selectbox[0].options)
    else:
        assert {"I 100", "Tri"} <= set(at.dataframe[0].value["section"])


# -- the design file and the command line ------------------------------------------------------
def test_the_page_csv_equals_the_cli_given_the_pages_design_file(capsys, tmp_path):
    link = {"cs1": [IBEAM], "cs2": [TRIANGLE], "payload": ["2.5"], "elastic": ["true"],
            "material": ["aluminium"]}  # fmt: skip
    values, _, _ = P.settings_from_url(link)
    inputs, _ = build(values)
    result = compute.study(inputs.sections, inputs.case, inputs.options)
    design = tmp_path / "design.toml"
    design.write_text(views.design_text(result), encoding="utf-8")
    assert read_design(design.read_text()).options == inputs.options
    assert study_csv(result) == cli_csv(capsys, "study", "--design", str(design))


@settings(max_examples=25, deadline=None)
@given(
    names=st.lists(st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), min_size=1,
                           max_size=12), min_size=1, max_size=3, unique=True),
    kinds=st.lists(st.sampled_from(FAMILIES), min_size=3, max_size=3),
    covariance=st.sampled_from(["sample", "population"]),
    modulus=st.floats(1e9, 1e12),
)  # fmt: skip
def test_a_design_file_reads_back_as_the_study_it_was_written_from(names, kinds, covariance,
                                                                      modulus):  # fmt: skip
    from crosslink.designfile import write_design

    sections = {n: example_section(k) for n, k in zip(names, kinds, strict=False)}
    cases = {"slow one": crosslink.Case(2.0, 1.0, 9.81, 0.3)}
    material = crosslink.Material("bronze", 8800.0, modulus, 2e8)
    solver = crosslink.SolverOptions("RK45", 1e-6, 1e-9, 20.0)
    options = crosslink.StudyOptions(covariance=covariance, material=material, elastic=True,
                                     solver=solver)  # fmt: skip
    design = read_design(write_design(sections, cases, options))
    assert design.sections == sections and list(design.sections) == list(sections)
    assert list(design.cases) == ["slow one"] and design.cases["slow one"] == cases["slow one"]
    assert design.options == options


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (({}, {"1": crosslink.PAPER_CASES[1]}, crosslink.StudyOptions()), "sections = {}"),
        (({"a": 1}, {"1": crosslink.PAPER_CASES[1]}, crosslink.StudyOptions()),
         "sections['a'] = 1 is invalid: must be a Section"),
        (({"a": crosslink.SolidCircle(0.02)}, {}, crosslink.StudyOptions()), "cases = {}"),
        (({"a": crosslink.SolidCircle(0.02)}, {"1": crosslink.PAPER_CASES[1]}, None),
         "options = None is invalid: must be a StudyOptions"),
    ],
)  # fmt: skip
def test_write_design_refuses_what_is_not_a_study(args, expected):
    from crosslink.designfile import write_design

    with pytest.raises(crosslink.InvalidParameterError) as err:
        write_design(*args)
    assert expected in str(err.value)


def test_every_study_option_has_a_key_in_the_design_file():
    from crosslink.designfile import SCHEMA

    fields = {f.name for f in dataclasses.fields(crosslink.StudyOptions)}
    assert fields - {"tolerances", "solver"} == set(SCHEMA["[options]"])


@pytest.mark.parametrize("name", ["\x7f", 'q"uote', "back\\slash", "tab\there", "é ü 中", "a\nb"])
def test_any_section_name_survives_a_design_file(name):
    """Regression (Hypothesis): a name with DEL (U+007F) wrote a file TOML cannot read."""
    from crosslink.designfile import write_design

    sections = {name: crosslink.SolidCircle(0.02)}
    design = read_design(write_design(sections, {"1": crosslink.PAPER_CASES[1]},
                                      crosslink.StudyOptions()))  # fmt: skip
    assert list(design.sections) == [name]


def test_a_section_of_another_area_is_never_crowned_on_explore():
    """Issue 23: with its own area kept (1220 mm²), the I-beam is not among the sections of
    equal area: "best" goes to one of the paper's six, and the I-beam is named with its
    area."""
    at = page({"cs1": IBEAM, "cs_equal": "false"})
    assert not at.exception and at.toggle(key="cs_equal").value is False
    table = at.dataframe[0].value
    paper = table[table["section"] != "I 100"]
    captions = [c.value for c in at.caption if c.value.startswith("best: ")]
    mpd_best = paper.loc[paper["MPD [mm]"].idxmin(), "section"]
    area_best = paper.loc[paper["area [mm²]"].idxmin(), "section"]
    own = custom.parse(IBEAM)[1].properties.area
    common = crosslink.verdict.common_area([s.properties.area
                                            for s in crosslink.PAPER_SECTIONS.values()])
    left = (f", among the 6 of equal area ({common * 1e6:.4g} mm²); left out: I 100 "
            f"({own * 1e6:.4g} mm²)")
    assert captions == [f"best: **{style.name(mpd_best)}**{left}",
                        f"best: **{style.name(area_best)}**{left}"]  # fmt: skip
    least = {m.label: m.value for m in at.metric}
    assert least["Least MPD"] == f"{paper['MPD [mm]'].min():.4g} mm"
    # by default it is re-solved to the paper's area and may be crowned
    at = page({"cs1": IBEAM})
    assert not any("left out" in c.value for c in at.caption if c.value.startswith("best: "))
