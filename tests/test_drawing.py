"""Tolerances as a drawing gives them: the text, ISO 2768-1, and the bands they become."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

import crosslink
from crosslink import planar
from crosslink.cli import main
from crosslink.control import JointMotion
from crosslink.designfile import DesignFileError, read_design, write_design
from crosslink.drawing import (
    Spec,
    coarsest_class,
    format_spec,
    general_deviation,
    parse_spec,
)
from crosslink.errors import InvalidParameterError
from crosslink.model import arm_bands, arm_parameter_names
from crosslink.multilink import run_arm_study
from crosslink.presets import example_section
from crosslink.report import conventions_table

REL = 1e-12  # a band in mm that is 0.1 % of the size: the same fraction to round-off


@pytest.mark.parametrize(
    ("text", "spec"),
    [
        ("±0.05 mm", Spec("absolute", -5e-5, 5e-5)),
        ("0.05mm", Spec("absolute", -5e-5, 5e-5)),
        ("+-0.05 mm", Spec("absolute", -5e-5, 5e-5)),
        ("+0.05/-0.02 mm", Spec("absolute", -2e-5, 5e-5)),
        ("-0.02/+0.05mm", Spec("absolute", -2e-5, 5e-5)),
        ("+0.05 / 0 mm", Spec("absolute", 0.0, 5e-5)),
        ("±20 µm", Spec("absolute", -2e-5, 2e-5)),
        ("±20 um", Spec("absolute", -2e-5, 2e-5)),
        ("±0.1 %", Spec("fraction", -0.001, 0.001)),
        ("+0.2/−0.1 %", Spec("fraction", -0.001, 0.002)),
        ("IT7", Spec("grade", grade=7)),
        ("js7", Spec("grade", grade=7)),
        ("h9", Spec("grade", grade=9, position="h")),
        ("H11", Spec("grade", grade=11, position="H")),
        ("2768-m", Spec("general", general="m")),
        ("ISO 2768-f", Spec("general", general="f")),
        ("iso2768c", Spec("general", general="c")),
    ],
)
def test_a_drawing_s_text_is_read(text, spec):
    assert parse_spec(text) == spec
    assert parse_spec(format_spec(spec)) == spec


@pytest.mark.parametrize(
    ("text", "valid"),
    [
        ("0.05", "with its unit"),
        ("±0.05 in", "with its unit"),
        ("IT4", "IT5 to IT14"),
        ("IT15", "IT5 to IT14"),
        ("2768-x", "with its unit"),
        ("±-0.05 mm", "a width ≥ 0"),
        ("+0.05/-0.02 %mm", "with its unit"),
        ("+0.05 mm/-0.02 %", "one unit"),
        ("±150 %", "within ±100 %"),
        ("±1e999 mm", "a finite number"),
        ("x" * 65, "with its unit"),
        (0.001, "with its unit"),
    ],
)
def test_unreadable_text_names_the_parameter_and_the_forms(text, valid):
    with pytest.raises(InvalidParameterError, match=rf"^link1\.t = .* is invalid: .*{valid}"):
        parse_spec(text, "link1.t")


@given(st.floats(0.0, 50.0), st.floats(0.0, 50.0), st.sampled_from(["mm", "%", "µm"]))
def test_every_written_pair_reads_back(a, b, unit):
    spec = parse_spec(f"+{a}/-{b} {unit}")
    assert spec.lower <= 0 <= spec.upper
    again = parse_spec(format_spec(spec))
    assert again.kind == spec.kind
    assert again.lower == pytest.approx(spec.lower, rel=1e-5, abs=1e-15)
    assert again.upper == pytest.approx(spec.upper, rel=1e-5, abs=1e-15)


@pytest.mark.parametrize(
    ("size_mm", "klass", "deviation_mm"),
    # ISO 2768-1:1989 Table 1
    [(2, "f", 0.05), (20, "m", 0.2), (30, "m", 0.2), (31, "m", 0.3), (100, "f", 0.15),
     (300, "c", 1.2), (600, "v", 4.0), (1500, "m", 1.2), (3000, "c", 4.0), (0.5, "m", 0.1)],
)  # fmt: skip
def test_iso_2768_deviations(size_mm, klass, deviation_mm):
    assert general_deviation(size_mm * 1e-3, klass) == pytest.approx(deviation_mm * 1e-3)


@pytest.mark.parametrize(("size_mm", "klass", "match"), [
    (2, "v", "no v tolerance over 0.5 up to 3 mm"), (3000, "f", "no f tolerance"),
    (0.4, "m", "from 0.5 to 4000 mm"), (4001, "m", "from 0.5 to 4000 mm"), (20, "x", "f, m, c"),
])  # fmt: skip
def test_iso_2768_refuses_what_it_does_not_cover(size_mm, klass, match):
    with pytest.raises(InvalidParameterError, match=match):
        general_deviation(size_mm * 1e-3, klass)


def test_the_coarsest_class_is_the_last_that_fits():
    assert coarsest_class(0.02, 0.25e-3) == "m"  # m ±0.2, c ±0.5 at 20 mm
    assert coarsest_class(0.02, 0.01e-3) is None
    assert coarsest_class(0.002, 1.0) == "c"  # v is not given to 3 mm


def test_grades_and_classes_resolve_on_the_size():
    assert parse_spec("IT7").deviations(0.025) == pytest.approx((-10.5e-6, 10.5e-6))
    assert parse_spec("h7").deviations(0.025) == pytest.approx((-21e-6, 0.0))
    assert parse_spec("H7").deviations(0.025) == pytest.approx((0.0, 21e-6))
    assert parse_spec("2768-m").fractions(0.02) == pytest.approx((-0.01, 0.01))
    assert parse_spec("±0.05 mm").fractions(0.02) == pytest.approx((-0.0025, 0.0025))
    scaled = dataclasses.replace(parse_spec("IT7"), scale=2.0)
    assert scaled.deviations(0.025) == pytest.approx((-21e-6, 21e-6))
    assert format_spec(scaled) == "2 × IT7"


# --- Tolerances.drawing ---------------------------------------------------------------


def test_the_most_specific_key_wins():
    tol = crosslink.Tolerances(drawing={"dimension": "±0.1 mm", "t": "±0.01 mm",
                                        "link2.dimension": "±0.2 mm",
                                        "link2.t": "IT7"})  # fmt: skip
    assert tol.band_for("dimension", "t", 0.004, 2) == crosslink.Band(-6e-6 / 0.004,
                                                                       6e-6 / 0.004)  # fmt: skip
    assert tol.band_for("dimension", "b", 0.04, 2).upper == pytest.approx(0.2e-3 / 0.04)
    assert tol.band_for("dimension", "t", 0.004, 1).upper == pytest.approx(0.01e-3 / 0.004)
    assert tol.band_for("dimension", "b", 0.04, 1).upper == pytest.approx(0.1e-3 / 0.04)
    assert tol.band_for("length", "length", 0.5, 1) is tol.length  # not in the drawing
    assert tol.band_for("torque", "torque", 0.0, 1) is tol.torque


def test_a_drawing_is_sorted_and_hashes_alike():
    a = crosslink.Tolerances(drawing={"t": "IT7", "dimension": "±0.05 mm"})
    b = crosslink.Tolerances(drawing=[("dimension", parse_spec("±0.05mm")), ("t", "js7")])
    assert a == b
    assert hash(a) == hash(b)
    assert [k for k, _ in a.drawing] == ["dimension", "t"]


@pytest.mark.parametrize(("drawing", "match"), [
    ({"link1.t": "±0.05"}, r"tolerance link1\.t = '±0\.05' is invalid: must be a tolerance"),
    ({"link 1": "IT7"}, "tolerance key = 'link 1'"),
    ({"youngs_modulus": "±1 %"}, "tolerance key = 'youngs_modulus'"),
    ({"joint0.torque": "±1 %"}, "tolerance key"),
    ([("t", "IT7"), ("t", "IT8")], "given once"),
    ("IT7", "a mapping"),
    ([("t",)], r"\(key, tolerance\) pairs"),
    ({f"link1.d{k}": "IT7" for k in range(65)}, "at most 64"),
])  # fmt: skip
def test_bad_drawings_are_refused(drawing, match):
    with pytest.raises(InvalidParameterError, match=match):
        crosslink.Tolerances(drawing=drawing)


def test_a_torque_band_in_mm_is_refused():
    tol = crosslink.Tolerances(drawing={"torque": "±0.05 mm"})
    with pytest.raises(InvalidParameterError, match=r"torque = '±0\.05 mm'.*a fraction"):
        crosslink.run_study("solid_circle", 1, tolerances=tol)


def test_a_band_wider_than_the_size_is_refused_with_the_size():
    tol = crosslink.Tolerances(drawing={"t": "±12 mm"})
    with pytest.raises(InvalidParameterError, match=r"t \(a size of 10 mm\) = '±12 mm'"):
        crosslink.run_study("hollow_circle", 1, tolerances=tol)


def test_an_iso_grade_on_a_size_beyond_the_table_names_the_size():
    tol = crosslink.Tolerances(drawing={"length": "IT7"})
    with pytest.raises(InvalidParameterError, match=r"length \(a size of 600 mm\).*500\] mm"):
        crosslink.run_study("solid_circle", 1, tolerances=tol, link_length=0.6)


def test_a_key_that_names_no_parameter_is_refused():
    tol = crosslink.Tolerances(drawing={"link2.t": "IT7"})
    with pytest.raises(InvalidParameterError, match=r"tolerance link2\.t = 'IT7'.*one of "
                       r"link1\.r, link1\.dimension, r, dimension"):  # fmt: skip
        crosslink.run_study("solid_circle", 1, tolerances=tol)


# --- what the bands do to a study -----------------------------------------------------


def test_the_paper_s_bands_written_as_a_drawing_give_the_paper_s_numbers_to_the_bit():
    plain = crosslink.run_study(cases=[1, 2]).to_dataframe()
    drawn = crosslink.Tolerances(drawing={"dimension": "±0.1 %", "length": "±0.1 %",
                                          "torque": "±0.2 %"})  # fmt: skip
    again = crosslink.run_study(cases=[1, 2], tolerances=drawn).to_dataframe()
    assert again.drop(columns="warning").equals(plain.drop(columns="warning"))


def test_a_band_in_mm_of_0_1_percent_of_each_size_is_the_paper_s_band():
    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    dims = section.dimensions
    drawing = {k: f"±{v * 1e3 * 1e-3:.12g} mm" for k, v in dims.items()}
    drawing["length"] = "±0.5 mm"  # 0.1 % of the 0.5 m link
    plain = crosslink.run_study(section, 3).results[0]
    drawn = crosslink.run_study(section, 3, tolerances=crosslink.Tolerances(
        drawing=drawing)).results[0]  # fmt: skip
    np.testing.assert_allclose(drawn.parameter_values, plain.parameter_values, rtol=REL)
    assert drawn.measures.mpd == pytest.approx(plain.measures.mpd, rel=1e-9)
    assert drawn.measures.area == pytest.approx(plain.measures.area, rel=1e-9)


def test_one_absolute_band_is_a_different_fraction_of_each_size():
    # ±0.05 mm on the hollow circle: 0.05/15 of its radius, 0.05/10 of its wall.
    section = crosslink.PAPER_SECTIONS["hollow_circle"]
    tol = crosslink.Tolerances(drawing={"dimension": "±0.05 mm"})
    r = crosslink.run_study(section, 1, tolerances=tol).results[0]
    spread = r.parameter_values.max(axis=0) - r.parameter_values.min(axis=0)
    for k, name in enumerate(section.dimension_names()):
        assert spread[k] == pytest.approx(2 * 0.05e-3, rel=1e-9), name
    length = crosslink.StudyOptions().link_length
    assert spread[len(section.dimension_names())] == pytest.approx(2 * 0.001 * length, rel=1e-9)


def test_each_link_of_an_arm_takes_its_own_band():
    arm = planar.PlanarArm((planar.Link(example_section("solid_circle"), 0.5),
                            planar.Link(example_section("hollow_rectangle"), 0.4)))  # fmt: skip
    tol = crosslink.Tolerances(drawing={"link2.length": "±0.2 mm", "link1.r": "IT7",
                                        "joint2.torque": "±1 %"})  # fmt: skip
    opts = crosslink.StudyOptions(tolerances=tol)
    bands = dict(zip(arm_parameter_names(arm, opts), arm_bands(arm, opts), strict=True))
    assert bands["link2.length"].upper == pytest.approx(0.2e-3 / 0.4)
    assert bands["link1.length"] == tol.length
    assert bands["link1.r"].upper == pytest.approx(10.5e-6 / 0.02)  # IT7 at 20 mm: 21 µm
    assert bands["joint2.torque"] == crosslink.Band(-0.01, 0.01)
    assert bands["joint1.torque"] == tol.torque
    motion = JointMotion((1.0, 0.5), 1.0)
    result = run_arm_study(arm, motion, opts)
    spread = result.parameter_values.max(axis=0) - result.parameter_values.min(axis=0)
    k = result.parameter_names.index("link2.length")
    assert spread[k] == pytest.approx(0.4e-3, rel=1e-9)
    with pytest.raises(InvalidParameterError, match=r"tolerance link3\.length"):
        run_arm_study(arm, motion, crosslink.StudyOptions(
            tolerances=crosslink.Tolerances(drawing={"link3.length": "IT7"})))  # fmt: skip


def test_a_sweep_level_scales_a_drawing_s_bands_too():
    tol = crosslink.Tolerances(drawing={"dimension": "IT9"})
    twice = tol.scaled(2.0)
    assert twice.band_for("dimension", "r", 0.02, 1).upper == pytest.approx(
        2 * tol.band_for("dimension", "r", 0.02, 1).upper, rel=1e-12)  # fmt: skip
    assert twice.length == crosslink.Band(-0.002, 0.002)


# --- the faces: the command line, design files, the report ----------------------------


def test_the_command_line_takes_a_drawing_s_tolerances(tmp_path, capsys):
    out = tmp_path / "runs.csv"
    args = ["runs", "--sections", "hollow_rectangle", "--cases", "1", "--tol",
            "dimension=±0.05mm", "--tol", "link1.t=IT9", "--tol", "length=2768-m"]  # fmt: skip
    assert main([*args, "--out", str(out)]) == 0
    tol = crosslink.Tolerances(drawing={"dimension": "±0.05 mm", "link1.t": "IT9",
                                        "length": "ISO 2768-m"})  # fmt: skip
    expected = crosslink.run_study("hollow_rectangle", 1, tolerances=tol).runs_dataframe()
    got = pd.read_csv(out)
    for name in ("a", "b", "t", "link_length"):
        np.testing.assert_allclose(got[name], expected[name], rtol=1e-15)
    # 6 mm is in the step "over 3 up to 6 mm": IT9 = 30 µm
    assert got["t"].max() - got["t"].min() == pytest.approx(30e-6, rel=1e-9)
    assert got["a"].max() - got["a"].min() == pytest.approx(0.1e-3, rel=1e-9)
    assert got["link_length"].max() - got["link_length"].min() == pytest.approx(1.6e-3)


@pytest.mark.parametrize(("flag", "match"), [
    ("t", r"--tol = 't' is invalid: must be KEY=TOL"),
    ("=IT7", r"--tol = '=IT7' is invalid"),
    ("link1.t=±9mm", r"link1\.t \(a size of 6 mm\) = '±9 mm' is invalid: must be a band "
                     r"within ±100 % of the size \(it spans -150 % to \+150 %"),
    ("link4.t=IT7", r"tolerance link4\.t = 'IT7' is invalid: must be given for a parameter"),
    ("t=0.05", r"tolerance t = '0\.05' is invalid: must be a tolerance with its unit"),
    ("torque=±1mm", r"torque = '±0\.001 mm'|torque = '±1 mm'"),
])  # fmt: skip
def test_a_bad_tol_flag_exits_2_with_a_clear_message(flag, match, capsys):
    assert main(["study", "--sections", "hollow_rectangle", "--cases", "1", "--tol", flag]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert re.search(match, err), err


def test_a_design_file_s_drawing_reads_back_to_the_same_study():
    tol = crosslink.Tolerances(drawing={"dimension": "IT9", "link1.t": "+0.05/-0.02 mm",
                                        "length": "2768-m", "torque": "±0.5 %"})  # fmt: skip
    opts = crosslink.StudyOptions(tolerances=tol)
    sections = {"hr": crosslink.PAPER_SECTIONS["hollow_rectangle"]}
    cases = {"1": crosslink.PAPER_CASES[1]}
    text = write_design(sections, cases, opts)
    assert '"link1.t" = "+0.05/-0.02 mm"' in text
    design = read_design(text)
    assert design.options == opts
    bare = text.replace('"link1.t" = ', "link1.t = ")  # TOML: a nested table
    assert read_design(bare).options == opts


@pytest.mark.parametrize(("table", "match"), [
    ('[tolerances.drawing]\nt = 0.05', r"drawing = .* is invalid: must be a table of KEY"),
    ('[tolerances.drawing]\nt = "0.05"', r"tolerance t = '0\.05' is invalid"),
    ('[tolerances.drawing]\nlink9.t = "IT7"', r"tolerance link9\.t = 'IT7' is invalid: must "
                                              r"be given for a parameter"),
])  # fmt: skip
def test_a_bad_drawing_in_a_design_file_is_placed_in_the_file(table, match):
    text = 'paper_sections = true\ncases = [1]\n' + table
    with pytest.raises((DesignFileError, InvalidParameterError), match=match):
        crosslink.run_study(**_study_args(read_design(text)))


def _study_args(design):
    return {"sections": design.sections, "cases": design.cases, "options": design.options}


def test_the_report_lists_the_drawing_s_bands():
    tol = crosslink.Tolerances(drawing={"dimension": "IT9", "link1.t": "±0.05 mm"})
    table = conventions_table(crosslink.StudyOptions(tolerances=tol)).set_index("convention")
    row = table.loc["bands as a drawing gives them (in mm, IT grades, ISO 2768)"]
    assert (row["value"], row["default"], row["changed"]) == (
        "dimension IT9; link1.t ±0.05 mm", "none", "changed")  # fmt: skip
    young = table.loc["Young's modulus band [fraction]"]
    assert young["value"] == "none"


# --- an allocation in a drawing's terms -----------------------------------------------


def test_an_allocation_reads_in_mm_and_in_grades():
    from crosslink.allocate import allocate_tolerances
    from crosslink.drawing import GENERAL_CLASSES, IT_GRADES, general_deviation, it_tolerance

    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    a = allocate_tolerances(section, crosslink.PAPER_CASES[1], epsilon=0.006, samples=2000)
    drawn = a.drawn().set_index("parameter")
    nominal = {**section.dimensions, "link_length": 0.5}
    for name, x in nominal.items():
        k = a.names.index(name)
        allowed = a.tolerances[k] * x
        assert drawn.loc[name, "allowed"] == allowed
        grade = max(g for g in IT_GRADES if it_tolerance(x, g) / 2 <= allowed)
        assert drawn.loc[name, "it_grade"] == f"IT{grade}"
        fits = [c for c in GENERAL_CLASSES if general_deviation(x, c) <= allowed]
        assert drawn.loc[name, "iso2768"] == (fits[-1] if fits else "")
    assert np.isnan(drawn.loc["torque_error", "allowed"])
    assert drawn.loc["torque_error", "it_grade"] == ""
    frame = a.frame()
    assert list(frame["it_grade"]) == list(drawn["it_grade"])
    assert "IT" in a.summary() and " mm" in a.summary()


@pytest.mark.slow  # 10 s; the fast lane keeps the grade table's and the summary's tests
def test_a_grade_search_takes_each_size_to_an_iso_grade_that_still_meets_the_target():
    from crosslink.allocate import allocate_tolerances
    from crosslink.drawing import it_tolerance

    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    a = allocate_tolerances(section, crosslink.PAPER_CASES[1], epsilon=0.006, samples=20_000,
                            grades=True)  # fmt: skip
    g = a.graded
    assert g is not None
    drawn = a.drawn()
    nominal = {**section.dimensions, "link_length": 0.5}
    for k, name in enumerate(a.names):
        if name not in nominal:  # the torque error keeps its allocated band
            assert g.grades[k] == "" and g.tolerances[k] == a.tolerances[k]
            continue
        grade = int(g.grades[k].removeprefix("IT"))
        x = nominal[name]
        assert g.tolerances[k] == it_tolerance(x, grade) / 2 / x  # the grade's own band
        start = drawn["it_grade"][k]
        assert grade >= int(start.removeprefix("IT"))  # from the coarsest within, coarser
    assert g.p >= a.target  # confirmed on the allocation's own samples
    assert g.cost == pytest.approx(float(np.sum(a.weights / g.tolerances)), rel=1e-12)
    assert g.shares.sum() == pytest.approx(1.0, rel=1e-12)
    frame = a.frame()
    assert list(frame["grade"]) == list(g.grades)
    assert "On ISO 286-1 grades" in a.summary()


def test_the_command_line_searches_grades_and_refuses_them_with_an_mpd(tmp_path, capsys):
    out = tmp_path / "a.csv"
    args = ["allocate", "--sections", "solid_circle", "--cases", "1", "--epsilon", "0.006",
            "--confirm-samples", "5000", "--grades", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    frame = pd.read_csv(out, keep_default_na=False)
    assert {"grade", "grade_allowed", "grade_cost_share", "p_grades"} <= set(frame.columns)
    assert frame.set_index("parameter").loc["r", "grade"].startswith("IT")
    assert main(["allocate", "--cases", "1", "--max-mpd", "1e-4", "--grades"]) == 2
    assert "--grades = True is invalid: must be left out with --max-mpd" in capsys.readouterr().err


# --- regressions from the review of this change -------------------------------------------


@pytest.mark.parametrize("text", ["±1e9999999999 mm", "1e99999 mm", "+1e99999/-1 mm",
                                  "±1e999 mm"])  # fmt: skip
def test_a_huge_exponent_is_refused_not_a_traceback(text, capsys):
    with pytest.raises(InvalidParameterError, match=r"^t = .* is invalid"):
        parse_spec(text, "t")
    assert main(["study", "--cases", "1", "--tol", f"t={text}"]) == 2
    assert "Traceback" not in capsys.readouterr().err
    from dashboard import params as P

    values, [note], kept = P.settings_from_url({"drawing": [f"t={text}"]})
    assert "drawing" not in kept and values["drawing"] == "" and "is not valid here" in note


@pytest.mark.parametrize(("text", "band"), [("+0.05 mm", (0.0, 5e-5)),
                                            ("-0.02 mm", (-2e-5, 0.0)),
                                            ("0.05 mm", (-5e-5, 5e-5))])  # fmt: skip
def test_a_signed_single_deviation_is_one_sided_as_a_drawing_writes_it(text, band):
    spec = parse_spec(text)
    assert (spec.lower, spec.upper) == pytest.approx(band)
    assert parse_spec(format_spec(spec)) == spec


def test_keys_that_name_no_parameter_are_refused_by_every_command(capsys):
    for args in (["study", "--method", "linear", "--sections", "hollow_circle", "--cases", "1",
                  "--tol", "tt=IT7"],
                 ["allocate", "--cases", "1", "--epsilon", "0.006", "--tol", "link2.t=IT7"],
                 ["sobol", "--cases", "1", "--tol", "link2.t=IT7"]):  # fmt: skip
        assert main(args) == 2
        assert "must be given for a parameter of the study" in capsys.readouterr().err


def test_small_faults_the_review_found():
    with pytest.raises(InvalidParameterError, match=r"tolerance t = 'IT8' is invalid: must "
                       r"be given once"):  # fmt: skip
        crosslink.Tolerances(drawing=[("t", "IT7"), ("t", parse_spec("IT8"))])
    tol = crosslink.Tolerances(drawing={"torque": "±1 mm"})
    with pytest.raises(InvalidParameterError, match=r"^tolerance torque = '±1 mm'"):
        tol.band_for("torque", "torque", 0.0, 1)
    with pytest.raises(InvalidParameterError, match="IT5 to IT13 for a size up to 1 mm"):
        parse_spec("IT14").deviations(0.8e-3)
    from crosslink.drawing import coarsest_grade

    assert coarsest_grade(0.8e-3, 1.0) == 13
    assert parse_spec("2768-mK") == parse_spec("ISO 2768-m")
    with pytest.raises(InvalidParameterError, match="Write decimals with a point"):
        parse_spec("±0,05 mm")
    spec = parse_spec("±0.1234567 mm")
    assert parse_spec(format_spec(spec)) == spec  # 12 digits, not 6
    with pytest.raises(InvalidParameterError, match="grade"):
        Spec("grade", grade=7.0)
