"""Design optimisation (issue 14 item 2): closed-form optima, constraints that hold, errors."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink import optimise as opt
from crosslink.beam import beam_measures
from crosslink.cli import main
from crosslink.errors import InvalidParameterError, NoSolutionError
from crosslink.sections import SECTION_TYPES

CASE = crosslink.PAPER_CASES[1]
AREA = crosslink.PAPER_AREA
# DE stops within its own tolerance of a bound it pushes against, not on it
AT_BOUND = 2e-3


def test_a_solid_rectangle_at_equal_area_is_as_tall_as_its_bounds_allow():
    """Closed form: at a fixed area A, I = A b²/12 grows with the height b, so the least
    deflection has b at its upper bound and the width a = A / b."""
    cons = opt.DesignConstraints(area=AREA, bounds={"a": (0.015, 0.08), "b": (0.01, 0.05)})
    r = opt.optimise_section("solid_rectangle", CASE, "deflection", cons, seed=3)
    assert r.section.b == pytest.approx(0.05, rel=AT_BOUND)
    assert r.section.a == pytest.approx(AREA / r.section.b, rel=1e-9)
    assert r.section.area == pytest.approx(AREA, rel=1e-9)
    exact = crosslink.sections.SolidRectangle(a=AREA / 0.05, b=0.05)
    best = beam_measures(exact, CASE).worst_static_deflection
    assert r.value == pytest.approx(best, rel=3 * AT_BOUND) and r.value >= best * (1 - 1e-12)
    assert "equal area (by b)" in r.active and "b at its upper bound 50 mm" in r.active


def test_a_mass_budget_binds_when_the_area_is_free():
    """Closed form: with m ≤ M and the height capped, the stiffest rectangle spends the whole
    budget on the width: b = b_max, a = M / (ρ l b_max)."""
    budget = 3.0
    cons = opt.DesignConstraints(area=None, max_mass=budget,
                                 bounds={"a": (0.01, 0.08), "b": (0.01, 0.05)})  # fmt: skip
    r = opt.optimise_section("solid_rectangle", CASE, "deflection", cons, seed=1,
                             generations=60)  # fmt: skip
    assert r.measures["mass"] <= budget * (1 + 1e-12)
    assert r.measures["mass"] == pytest.approx(budget, rel=AT_BOUND)
    assert r.section.b == pytest.approx(0.05, rel=AT_BOUND)
    assert r.section.a == pytest.approx(budget / (7850 * 0.5 * 0.05), rel=2 * AT_BOUND)
    assert "mass" in r.active
    # at a free area, none of the paper's six (all heavier than 3 kg) is feasible
    assert r.paper_best is None and r.improvement is None
    assert "None of the paper's six meets the constraints" in r.summary()


def test_every_constraint_holds_at_the_optimum():
    cons = opt.DesignConstraints(area=None, min_safety_factor=40.0, min_frequency=60.0)
    r = opt.optimise_section("hollow_circle", CASE, "mass", cons, seed=2)
    m = r.measures
    assert m["safety_factor"] >= 40.0 and m["first_frequency"] >= 60.0
    # the check is independent of the optimiser's own bookkeeping
    beam = beam_measures(r.section, CASE)
    assert beam.safety_factor >= 40.0 and beam.first_frequency >= 60.0
    assert beam.mass == pytest.approx(r.value, rel=1e-12)
    for name, value in r.section.dimensions.items():
        ex = crosslink.presets.example_section("hollow_circle").dimensions[name]
        assert opt.BOUND_FACTORS[0] * ex <= value <= opt.BOUND_FACTORS[1] * ex
    assert set(r.active) & {"first_frequency", "safety_factor"}  # a lighter tube would fail one


def test_at_equal_area_an_optimum_beats_the_paper_s_best():
    """Issue 14: at equal area some family does at least as well as the best of the six."""
    r = opt.optimise_section("rectangular_tube", CASE, "deflection", seed=0, generations=15)
    assert r.paper_best == "hollow_rectangle"
    paper = r.paper.set_index("section")
    assert paper["feasible"].all()  # the six are the paper's equal-area set
    assert r.value <= paper.loc["hollow_rectangle", "value"]
    assert r.improvement is not None and r.improvement > 0
    assert r.section.area == pytest.approx(AREA, rel=1e-9)


def test_the_mpd_optimum_of_a_hollow_circle_is_the_best_of_a_fine_scan():
    """One free dimension (the inner radius; the wall keeps the area): an independent scan."""
    r = opt.optimise_section("hollow_circle", CASE, "mpd", seed=0, generations=20)
    lo, hi = (f * 0.015 for f in opt.BOUND_FACTORS)
    scan = {f"r{k}": crosslink.sections.solve_equal_area(
        crosslink.sections.HollowCircle(r=float(x), t=0.005), AREA, "t")
        for k, x in enumerate(np.linspace(lo, hi, 41))}  # fmt: skip
    best = opt.evaluate_designs(scan, CASE)["mpd"].min()
    assert r.value <= best * (1 + 1e-6)
    study = crosslink.run_study({"x": r.section}, [CASE])
    assert study.results[0].measures.mpd == pytest.approx(r.value, rel=1e-12)


def test_a_seed_repeats_the_search():
    a = opt.optimise_section("hollow_trapezoid", CASE, "deflection", seed=4, generations=3)
    b = opt.optimise_section("hollow_trapezoid", CASE, "deflection", seed=4, generations=3)
    assert a.section == b.section and a.value == b.value


def test_the_miss_objective_is_a_probability():
    r = opt.optimise_section("hollow_circle", CASE, "miss", epsilon=2e-3, samples=64,
                             generations=2, population=4)  # fmt: skip
    assert 0.0 <= r.value <= 1.0
    assert {"miss", "mpd"} - set(r.measures) == {"mpd"}


def test_infeasible_limits_are_a_clear_error():
    cons = opt.DesignConstraints(area=None, max_mass=0.01, min_frequency=500.0)
    with pytest.raises(NoSolutionError, match="no hollow_circle in the bounds meets"):
        opt.optimise_section("hollow_circle", CASE, "deflection", cons, generations=3)


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: opt.optimise_section("blob", CASE), "section = 'blob'"),
        (lambda: opt.optimise_section("polygon", CASE), "a polygon's vertices are not"),
        (lambda: opt.optimise_section("solid_circle", CASE), "has only r"),
        (lambda: opt.optimise_section("hollow_circle", CASE, "size"), "objective = 'size'"),
        (lambda: opt.optimise_section("hollow_circle", CASE, "area"), "not area at equal area"),
        (lambda: opt.optimise_section("hollow_circle", CASE, "miss"), "epsilon = None"),
        (lambda: opt.optimise_section("hollow_circle", CASE, generations=0), "generations = 0"),
        (lambda: opt.optimise_section("hollow_circle", CASE, population=2), "population = 2"),
        (lambda: opt.optimise_section("hollow_circle", 5), "case = 5 is invalid"),
        (lambda: opt.DesignConstraints(max_mass=-1), "max_mass = -1"),
        (lambda: opt.DesignConstraints(bounds={"t": (0.01, 0.001)}), "bounds.t = 0.001"),
        (lambda: opt.DesignConstraints(bounds={"t": "thin"}), "bounds.t = 'thin'"),
        (
            lambda: opt.optimise_section(
                "hollow_circle", CASE, constraints=opt.DesignConstraints(bounds={"q": (0.01, 0.02)})
            ),
            "bounds.q",
        ),
    ],
)
def test_bad_input_names_the_parameter(call, needle):
    with pytest.raises(InvalidParameterError) as info:
        call()
    assert needle in str(info.value)


def test_every_family_but_the_polygon_can_be_optimised_by_the_command_line():
    parser = crosslink.cli.build_parser()
    action = next(a for a in parser._subparsers._group_actions[0].choices["optimise"]._actions
                  if a.dest == "family")  # fmt: skip
    assert set(action.choices) == set(SECTION_TYPES) - {"polygon"}


# -- crosslink optimise ---------------------------------------------------------------------
def test_the_optimise_command_writes_one_row_per_family_and_case(tmp_path, capsys):
    out = tmp_path / "opt.csv"
    args = ["optimise", "--family", "hollow_circle", "solid_rectangle", "--cases", "1", "3",
            "--objective", "deflection", "--generations", "3",
            "--bound", "solid_rectangle.a=0.02,0.06", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    said = capsys.readouterr().out
    assert "case 1, Hollow circle:" in said and "The paper's best" in said
    frame = pd.read_csv(out, dtype={"case": str})
    assert list(frame[["case", "family"]].itertuples(index=False, name=None)) == [
        ("1", "hollow_circle"), ("1", "solid_rectangle"), ("3", "hollow_circle"),
        ("3", "solid_rectangle")]  # fmt: skip
    assert frame.columns[-1].startswith("dim_") and "improvement" in frame.columns
    assert frame["area"].to_numpy() == pytest.approx(AREA, rel=1e-9)
    assert (frame.loc[frame["family"] == "solid_rectangle", "dim_a"] >= 0.02).all()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--area", "big"], "--area = 'big' is invalid: must be an area > 0 m² or 'free'"),
        (["--area", "-1"], "--area = -1 is invalid"),
        (["--max-mass", "0"], "--max-mass = 0 is invalid: must be a finite number > 0 kg"),
        (["--bound", "t"], "--bound = 't' is invalid: must be FAMILY.NAME=LOW,HIGH"),
        (["--bound", "hollow_circle.t=0.01,0.001"], "--bound = 0.001 is invalid"),
        (["--bound", "hollow_circle.q=0.01,0.02"], "must be a dimension of hollow_circle: r, t"),
        (["--bound", "i_beam.h=0.01,0.02"], "must be for a family of --family: hollow_circle"),
        (["--objective", "miss"], "--epsilon is missing: it must be a radius > 0 m"),
        (["--generations", "0"], "generations = 0"),
        (["--sections", "solid_circle"], "--sections = ['solid_circle'] is invalid: must be "
                                          "left out with optimise"),
        (["--method", "sobol"], "--method"),
        # a design file gives the optimiser its cases and conventions: not beside --cases
        (["--design", "examples/catalogue.toml"], "--cases = [1] is invalid: must be left out "
                                                  "with --design"),
        (["--max-mass", "0.01", "--area", "free", "--generations", "2"], "meets the constraints"),
    ],
)  # fmt: skip
def test_bad_optimise_input_exits_2_with_one_line(args, needle, capsys):
    assert main(["optimise", "--family", "hollow_circle", "--cases", "1", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_optimise_needs_a_family(capsys):
    with pytest.raises(SystemExit) as info:
        main(["optimise", "--cases", "1"])
    assert info.value.code == 2
    assert "--family" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--seed", "4294967296"], "--seed = 4294967296 is invalid: must be an integer from 0"),
        (["--epsilon", "0.01"], "--epsilon = 0.01 is invalid: must be left out with optimise"),
        (["--samples", "64"], "--samples = 64 is invalid: must be left out with optimise"),
        # review findings: the mass is fixed at equal area; a bound given twice kept the
        # last silently; errors named the API's parameters, not the flags
        (["--objective", "mass"], "--objective = 'mass' is invalid: must be not mass at equal "
                                  "area (every design has the same mass there). Leave the "
                                  "area free (area=None; --area free"),
        (["--objective", "area"], "--objective = 'area' is invalid"),
        (["--bound", "hollow_circle.t=0.002,0.01", "--bound", "hollow_circle.t=0.003,0.01"],
         "--bound = 'hollow_circle.t=0.003,0.01' is invalid: must be one --bound per "
         "dimension (hollow_circle.t is given twice)"),
        (["--seed", "-1"], "--seed = -1 is invalid"),
    ],
)  # fmt: skip
def test_more_bad_optimise_input(args, needle, capsys):
    """Regression: a seed numpy refuses gave a traceback; options only miss uses are refused."""
    assert main(["optimise", "--family", "hollow_circle", "--cases", "1", "--generations", "1",
                 *args]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err


def test_a_paper_case_may_be_given_by_its_number_as_elsewhere():
    """Review finding: optimise_section(case=1) was refused ('must be a Case'), while
    link_sobol and the allocations take a paper case's number."""
    by_number = opt.optimise_section("hollow_circle", 1, "deflection", generations=1,
                                          population=4)  # fmt: skip
    by_case = opt.optimise_section("hollow_circle", crosslink.PAPER_CASES[1], "deflection",
                                        generations=1, population=4)  # fmt: skip
    assert by_number.value == by_case.value
    for bad in (9, "x", [1]):
        with pytest.raises(InvalidParameterError, match="case = "):
            opt.optimise_section("hollow_circle", bad, "deflection", generations=1)
