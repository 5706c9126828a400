"""The verdict: which section, by the rules of crosslink.verdict, with the study's numbers."""

from __future__ import annotations

import dataclasses

import pytest
from streamlit.testing.v1 import AppTest

import crosslink
from crosslink.errors import InvalidParameterError
from crosslink.verdict import (
    ACCURACY_SHARE,
    STIFFNESS_MARGIN,
    Candidate,
    candidates_of_study,
    verdict,
)
from tests.test_app import ROOT, TIMEOUT

A = 1.2566e-3  # m², the paper's area
BASE = Candidate("a", mpd=1e-4, spread=0.02, noise=0.0, deflection=1e-5, safety_factor=50.0,
                 frequency=100.0, area=A)  # fmt: skip


def c(name: str, **changes: float) -> Candidate:
    return dataclasses.replace(BASE, name=name, **changes)


def test_a_clear_accuracy_winner_is_chosen_for_it():
    gap = 2 * ACCURACY_SHARE * BASE.spread  # twice what separates
    v = verdict([c("a"), c("b", mpd=BASE.mpd + gap, deflection=1e-7)])
    assert v.chosen == "a" and v.tied == ("a",)
    assert "the least MPD, 0.1 mm; the next, b, lands 0.4 mm farther" in v.headline


def test_when_accuracy_does_not_separate_the_stiffest_is_chosen_with_its_numbers():
    v = verdict([c("solid_x", deflection=8.7e-5), c("hollow_y", mpd=BASE.mpd * 1.009,
                                                      deflection=1e-5, safety_factor=102.0)])
    assert v.chosen == "hollow_y"
    assert "its MPD is within 0.90% of the best (solid x's 0.1 mm)" in v.headline
    assert "a difference 1/22,222 of the spread (20 mm)" in v.headline
    assert "it deflects least, 0.01 mm, 8.7× less than the solid x (0.087 mm)" in v.headline
    assert "safety factor 102" in v.headline


def test_without_gravity_the_first_frequency_tells_stiffness():
    v = verdict([c("a", deflection=0.0, frequency=90.0), c("b", deflection=0.0,
                                                            frequency=260.0)])  # fmt: skip
    assert v.chosen == "b"
    assert "without gravity none deflects" in v.headline and "2.89× the a's 90 Hz" in v.headline


def test_within_the_stiffness_margin_the_higher_frequency_decides():
    near = 1e-5 * (1 + STIFFNESS_MARGIN / 2)
    v = verdict([c("a", frequency=100.0), c("b", deflection=near, frequency=150.0),
                 c("c", deflection=5e-5)])  # fmt: skip
    assert v.chosen == "b"
    assert any("the higher first frequency decides" in r for r in v.reasons)


def test_it_says_so_when_none_stands_out():
    v = verdict([c("a"), c("b", deflection=1.05e-5)])
    assert v.chosen is None
    assert v.headline.startswith("No section stands out:")
    assert "deflect alike (0.01 mm to 0.0105 mm)" in v.headline


def test_unequal_areas_and_weak_sections_are_left_out_with_the_reason():
    v = verdict([c("a"), c("b"), c("big", area=2 * A, deflection=1e-9, mpd=1e-6),
                 c("weak", safety_factor=0.5, deflection=1e-8)])  # fmt: skip
    assert v.chosen not in ("big", "weak")
    assert any("(1257 mm²): big (2513 mm²)" in r for r in v.reasons)  # its area and theirs
    assert any("weak (SF 0.5)" in r for r in v.reasons)


def test_an_unreliable_ellipse_is_said():
    v = verdict([c("a", warned=True), c("b", deflection=5e-5)])
    assert any("indicative only" in r for r in v.reasons)


def test_no_candidates_is_an_error():
    with pytest.raises(InvalidParameterError, match="candidates"):
        verdict([])


def test_the_paper_s_case_1_verdict_gives_the_study_s_numbers():
    result = crosslink.run_study(cases=[1])
    v = verdict(candidates_of_study(result.results))
    chosen = next(r for r in result.results if r.section_name == v.chosen)
    softest = max(result.results, key=lambda r: r.beam.static_deflection)
    assert v.chosen == min(result.results, key=lambda r: r.beam.static_deflection).section_name
    ratio = softest.beam.static_deflection / chosen.beam.static_deflection
    assert f"{chosen.beam.static_deflection * 1e3:.3g} mm, {ratio:.3g}× less" in v.headline
    assert f"safety factor {chosen.beam.safety_factor:.3g}" in v.headline
    assert f"first frequency {chosen.beam.first_frequency:.3g} Hz" in v.headline


@pytest.mark.parametrize("page", ["pages/explore.py", "app.py"])
def test_the_pages_put_the_verdict_first(page):
    at = AppTest.from_file(str(ROOT / page), default_timeout=TIMEOUT).run()
    assert not at.exception
    [box] = at.success
    assert box.value.startswith("**Verdict**")
    assert "Hollow rectangle" in box.value


def test_the_report_opens_with_the_verdict():
    from crosslink.report import study_report

    text = study_report(None, [1])
    assert text.index("<h2>Verdict</h2>") < text.index("<h2>Cases</h2>")
    assert '<p class="verdict"><b>Case 1:</b> Hollow rectangle:' in text


def test_equal_area_is_the_verdicts_rule_one():
    from crosslink.verdict import AREA_TOLERANCE, common_area, equal_area

    areas = [1.0e-3, 1.0e-3 * (1 + 0.9 * AREA_TOLERANCE), 0.5e-3, 0.5e-3]
    assert common_area(areas) == 1.0e-3  # a tie of two and two: the first such
    assert equal_area(areas) == (True, True, False, False)
    assert equal_area([1.0e-3, 1.0e-3 * (1 + 1.1 * AREA_TOLERANCE)]) == (True, False)
    with pytest.raises(crosslink.InvalidParameterError, match="areas = \\[\\] is invalid"):
        common_area([])


@pytest.mark.parametrize("mpds", [(1e-4, 2e-4), (1e-4, 1e-4 + 1e-12), (0.0, 1e-9)])
def test_runs_that_do_not_spread_get_a_verdict_not_a_division_by_zero(mpds):
    """Regression (review): with every tolerance 0 the ellipse has no size, and the verdict
    divided by it (ZeroDivisionError; `crosslink study` then wrote no CSV)."""
    found = verdict([dataclasses.replace(BASE, name=n, mpd=m, spread=0.0, deflection=d)
                     for n, m, d in (("a", mpds[0], 2e-5), ("b", mpds[1], 1e-5))])  # fmt: skip
    assert "the runs do not spread at all" in found.text
    assert found.chosen in ("a", "b")


def test_the_command_line_writes_the_csv_and_a_verdict_with_no_tolerance(tmp_path, capsys):
    from crosslink.cli import main

    out = tmp_path / "study.csv"
    assert main(["study", "--sections", "solid_circle", "hollow_circle", "--cases", "1",
                 "--dim-tol", "0", "--length-tol", "0", "--torque-tol", "0",
                 "--out", str(out)]) == 0  # fmt: skip
    assert "the runs do not spread at all" in capsys.readouterr().out and out.exists()
