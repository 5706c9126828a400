"""The paper's findings are evaluated from our numbers, not asserted."""

import pytest

import crosslink
from crosslink.paper import check_findings


def test_every_finding_is_evaluated(paper_study):
    findings = check_findings(paper_study)
    assert [f.key for f in findings] == list("abcdef")
    for f in findings:
        assert isinstance(f.reproduced, bool)
        assert any(ch.isdigit() for ch in f.evidence)


def test_findings_we_know_hold_and_fail_with_the_defaults(paper_study):
    """With crosslink's defaults (l = 0.5 m, steel, tolerance = 3σ, relative torque error).

    These verdicts are what our model gives; the README discusses why (a), (b), (d) and (e)
    differ from the paper. If a change of the model flips one, this test says so.
    """
    verdict = {f.key: f.reproduced for f in check_findings(paper_study)}
    assert verdict == {"a": False, "b": False, "c": True, "d": False, "e": False, "f": True}


def test_sum_of_inertias_ranking_matches_the_closed_forms(paper_study):
    """(f) from first principles: TI = ρ l (I_h + I_w), no dynamics involved."""
    ti = {
        name: 7850 * 0.5 * (s.properties.second_moment_height + s.properties.second_moment_width)
        for name, s in crosslink.PAPER_SECTIONS.items()
    }
    assert max(ti, key=ti.get) == "hollow_rectangle"
    assert min(ti, key=ti.get) == "solid_circle"
    f = next(f for f in check_findings(paper_study) if f.key == "f")
    assert f.reproduced


def test_partial_study_is_not_evaluated():
    findings = check_findings(crosslink.run_study(["solid_circle"], [1]))
    assert all(f.reproduced is None and "missing" in f.evidence for f in findings)


# -- degenerate but valid tolerances (issue 10, item 2) --------------------------------------
ZERO_BAND_COMBINATIONS = [
    ("dimension",), ("length",), ("torque",), ("dimension", "length"), ("dimension", "torque"),
    ("length", "torque"), ("dimension", "length", "torque"),
]  # fmt: skip


@pytest.mark.parametrize("zero", ZERO_BAND_COMBINATIONS)
def test_any_combination_of_zero_bands_is_evaluated_without_a_crash(zero):
    """Two zero bands made ZeroDivisionError: every run then ends on one arc, area 0."""
    bands = {name: crosslink.Band(0.0, 0.0) for name in zero}
    result = crosslink.run_study(tolerances=crosslink.Tolerances(**bands))
    findings = check_findings(result)
    assert [f.key for f in findings] == list("abcdef")
    e = findings[4]
    if e.reproduced is None:
        assert "undefined" in e.evidence and "/ case" in e.evidence


def test_paper_command_with_two_zero_bands_prints_its_findings(capsys):
    from crosslink.cli import main

    assert main(["paper", "--dim-tol", "0", "--length-tol", "0"]) == 0
    out = capsys.readouterr().out
    assert "(e) NOT EVALUATED" in out and "area case 2 / case 1" in out
