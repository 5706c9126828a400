"""The allocation's cost models, stated and selectable (issue 22 item 3).

Reciprocal Σ c_i/t_i (the default, bit for bit as before), exponential Σ c_i e^(−k t_i/r_i),
and a cost per ISO 286-1 grade for the grade search; from the API, the CLI and design files.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import crosslink
from crosslink import allocate as al
from crosslink.cli import main
from crosslink.designfile import DesignFileError, read_design
from crosslink.errors import InvalidParameterError
from crosslink.model import UncertainArm

SECTION = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
CASE = crosslink.PAPER_CASES[1]
ARM = UncertainArm.link(SECTION, CASE)
#: SLSQP stops within ftol 1e-12 of a stationary point; the multipliers from finite
#: differences of the linear model agree to this, relative
LAGRANGE = 1e-3


def test_the_models_cost_what_their_formulas_say():
    t, c, r = np.array([0.002, 0.001]), np.array([1.0, 3.0]), np.array([0.001, 0.002])
    assert np.array_equal(al.CostModel().costs(t, c, r), c / t)
    exp = al.CostModel("exponential", 2.0).costs(t, c, r)
    assert exp == pytest.approx([math.exp(-4.0), 3 * math.exp(-1.0)], rel=1e-15)
    assert al.CostModel("exponential", 2.0).words == "exponential Σ cᵢ·exp(−2·tᵢ/rᵢ)"
    assert al.CostModel().words == "reciprocal Σ cᵢ/tᵢ"


#: The allocation of the hollow trapezoid in case 1 (ε = 6 mm, 2000 samples, seed 0) as
#: crosslink gave it before the cost models (commit 91da70c), to the bit.
BEFORE = [0.0038105493717234405, 0.03579385589959268, 0.015175221566254806,
          0.002547076770900164, 0.0009623880319393245, 0.001336903199051085]


def test_the_default_is_the_reciprocal_model_bit_for_bit():
    a = al.allocate(ARM, 6e-3, samples=2000)
    assert a.tolerances.tolist() == BEFORE and a.p == 0.999
    assert a.cost == 2535.950164899603
    b = al.allocate(ARM, 6e-3, samples=2000, cost=al.CostModel())
    assert np.array_equal(a.tolerances, b.tolerances)
    assert a.cost == float(np.sum(1 / a.tolerances))
    assert a.cost_shares == pytest.approx((1 / a.tolerances) / a.cost, rel=1e-15)
    assert set(a.frame()["cost_model"]) == {"reciprocal Σ cᵢ/tᵢ"}


def _multipliers(a: al.Allocation, model: al.CostModel) -> np.ndarray:
    """∂cost/∂x_i over ∂margin/∂x_i (x = log t) at the allocation, for the interior t_i.

    At a constrained optimum with one active constraint the two gradients are parallel
    (Lagrange): every interior parameter gives the same ratio.
    """
    mean, sigma = ARM.distribution()
    reference = np.array([(b.upper - b.lower) / 2 for b in ARM.bands])
    unit = sigma / reference
    jac = ARM.jacobian(mean)

    def margin(x: np.ndarray) -> float:
        s = unit * np.exp(x)
        p = al.probability_linear(jac @ np.diag(s**2) @ jac.T, a.epsilon)
        return math.log(p / (1 - p))

    def cost(x: np.ndarray) -> float:
        return float(np.sum(model.costs(np.exp(x), a.weights, reference)))

    x = np.log(a.tolerances)
    # interior, and carrying a share of the cost that SLSQP's ftol can see (a widened band
    # of the exponential model costs e^(−5·10) of its weight, which no stopping rule sees)
    interior = ((a.tolerances > 1.0001e-5) & (a.tolerances < 0.05 * 0.9999)
                & (a.cost_shares > 0.01))  # fmt: skip
    out = []
    for i in np.flatnonzero(interior):
        h = np.zeros_like(x)
        h[i] = 1e-5
        dc = (cost(x + h) - cost(x - h)) / 2e-5
        dm = (margin(x + h) - margin(x - h)) / 2e-5
        out.append(dc / dm)
    return np.array(out)


@pytest.mark.parametrize("model", [al.CostModel(), al.CostModel("exponential", 1.0),
                                   al.CostModel("exponential", 5.0),
                                   al.CostModel("exponential", 50.0)])  # fmt: skip
def test_each_model_s_allocation_is_its_own_constrained_optimum(model):
    """The KKT condition of min cost s.t. P_linear ≥ p, checked from outside the optimiser."""
    a = al.allocate(ARM, 6e-3, samples=20_000, cost=model)
    assert a.scale == 1.0  # the linear allocation itself, not scaled by the confirmation
    # the requirement is active: a review found that at a rate of 50 the cost fell below
    # SLSQP's ftol and it stopped at P = 0.99999967, far tighter than needed
    assert a.p_linear == pytest.approx(a.target, abs=1e-9)
    assert not a.optimiser
    ratios = _multipliers(a, model)
    assert len(ratios) >= 3
    assert ratios == pytest.approx(np.full(len(ratios), ratios.mean()), rel=LAGRANGE)


def test_the_exponential_model_allocates_differently_from_the_reciprocal():
    recip = al.allocate(ARM, 6e-3, samples=20_000)
    exp = al.allocate(ARM, 6e-3, samples=20_000, cost=al.CostModel("exponential", 1.0))
    assert not np.allclose(recip.tolerances, exp.tolerances, rtol=1e-3)
    # each the cheaper under its own model
    reference = recip.reference
    m = al.CostModel("exponential", 1.0)
    assert exp.cost == pytest.approx(float(np.sum(m.costs(exp.tolerances, exp.weights,
                                                          reference))), rel=1e-15)  # fmt: skip
    assert exp.cost <= float(np.sum(m.costs(recip.tolerances, recip.weights, reference)))
    assert recip.cost <= float(np.sum(1 / exp.tolerances))


def test_a_grade_table_prices_the_grade_search_and_offers_only_its_grades():
    table = {"IT7": 5.0, "IT9": 3.0, "IT11": 2.0}
    a = al.allocate(ARM, 6e-3, samples=20_000, grades=True, cost=al.CostModel(grades=table))
    g = a.graded
    assert g is not None
    chosen = [x for x in g.grades if x]
    assert chosen and set(chosen) <= {"IT7", "IT9", "IT11"}
    costs = {"IT7": 5.0, "IT9": 3.0, "IT11": 2.0}
    assert g.cost == sum(costs[x] for x in chosen)  # weights 1: the table's own unit
    for grade, share in zip(g.grades, g.shares, strict=True):
        if grade:
            assert share == pytest.approx(costs[grade] / g.cost, rel=1e-15)
        else:
            assert math.isnan(share)
    # each graded size's band is its grade's ±IT/2
    for k, grade in enumerate(g.grades):
        if grade:
            x = a.nominal[k]
            it = crosslink.drawing.it_tolerance(float(x), int(grade[2:]))
            assert g.tolerances[k] * x == pytest.approx(it / 2, rel=1e-12)
    assert g.p >= a.target


def test_a_flat_table_makes_no_coarsening():
    """Where every grade costs the same, no coarsening saves anything: none is made."""
    table = {g: 1.0 for g in range(5, 15)}
    a = al.allocate(ARM, 6e-3, samples=20_000, grades=True, cost=al.CostModel(grades=table))
    assert a.graded is not None and a.graded.steps == 0


@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"kind": "cubic"}, "cost.model = 'cubic'"),
    ({"kind": "exponential", "rate": -1.0}, "cost.rate = -1"),
    ({"kind": "exponential", "rate": 1e9}, r"cost.rate = 1e\+09"),
    ({"kind": "exponential", "rate": 1e-300}, "a number from 0.001 to 100"),
    ({"grades": {"IT²": 1.0}}, "cost.grades = 'IT²'"),
    ({"grades": {"IT٧": 1.0}}, "cost.grades = 'IT٧'"),
    ({"rate": 2.0}, "left at 1 with the reciprocal"),
    ({"grades": {}}, "a table {grade: cost}"),
    ({"grades": [5, 1.0]}, "a table {grade: cost}"),
    ({"grades": {"IT99": 1.0}}, "cost.grades = 'IT99'"),
    ({"grades": {True: 1.0}}, "cost.grades = True"),
    ({"grades": {"IT7": 1.0, 7: 2.0}}, "each grade once"),
    ({"grades": {"IT7": -1.0}}, "cost.grades.IT7 = -1"),
    ({"grades": {"IT7": 1.0, "IT9": 2.0}}, "cost.grades.IT9 = 2"),
])  # fmt: skip
def test_a_bad_cost_model_names_its_parameter(kwargs, needle):
    with pytest.raises(InvalidParameterError, match=needle.replace("{", r"\{")
                       .replace("}", r"\}")):  # fmt: skip
        al.CostModel(**kwargs)


def test_a_grade_table_needs_a_grade_search_and_an_mpd_takes_none():
    table = al.CostModel(grades={"IT7": 2.0})
    with pytest.raises(InvalidParameterError, match="given with grades=True"):
        al.allocate(ARM, 6e-3, samples=2000, cost=table)
    with pytest.raises(InvalidParameterError, match="left out with an MPD"):
        al.allocate_mpd(ARM, 1e-4, cost=table)
    with pytest.raises(InvalidParameterError, match="a CostModel"):
        al.allocate(ARM, 6e-3, samples=2000, cost="exponential")  # type: ignore[arg-type]


@pytest.mark.slow  # 6-10 s; the fast lane keeps the probability allocation's exponential model
def test_an_mpd_allocation_takes_the_exponential_model():
    a = al.allocate_mpd(ARM, 1e-4, cost=al.CostModel("exponential", 1.0))
    assert a.mpd <= 1e-4 * (1 + 1e-6)
    assert "exponential" in a.summary()


SMALL = ["--sections", "hollow_trapezoid", "--cases", "1", "--epsilon", "0.006",
         "--confirm-samples", "2000", "--quiet"]  # fmt: skip


def test_the_cli_and_a_design_file_give_the_same_cost_model(tmp_path):
    table = tmp_path / "grades.csv"
    table.write_text("grade,cost\nIT7,5\nIT9,3\nIT11,2\n")
    cli = tmp_path / "cli.csv"
    assert main(["allocate", *SMALL, "--grades", "--cost", "exponential", "--cost-rate", "2",
                 "--grade-costs", str(table), "--out", str(cli)]) == 0
    design = tmp_path / "d.toml"
    design.write_text('cases = [1]\n[sections.hollow_trapezoid]\nfamily = "hollow_trapezoid"\n'
                      + "".join(f"{k} = {v!r}\n" for k, v in SECTION.dimensions.items())
                      + '[cost]\nmodel = "exponential"\nrate = 2.0\n'
                      '[cost.grades]\nIT7 = 5\nIT9 = 3\nIT11 = 2\n')  # fmt: skip
    filed = tmp_path / "file.csv"
    assert main(["allocate", "--design", str(design), "--epsilon", "0.006",
                 "--confirm-samples", "2000", "--grades", "--quiet", "--out",
                 str(filed)]) == 0  # fmt: skip
    import pandas as pd

    a, b = pd.read_csv(cli), pd.read_csv(filed)
    pd.testing.assert_frame_equal(a, b)
    assert set(a["cost_model"]) == {"exponential Σ cᵢ·exp(−2·tᵢ/rᵢ); grades by the table "
                                    "IT7 5, IT9 3, IT11 2"}  # fmt: skip


@pytest.mark.parametrize(("extra", "needle"), [
    (["--cost-rate", "3"], "--cost-rate = 3 is invalid: must be left at 1"),
    (["--cost", "exponential", "--cost-rate", "-1"], "--cost-rate = -1"),
    (["--grade-costs", "/nonexistent.csv", "--grades"], "It is not a file"),
    (["--grade-costs", "GRADES", "--grades"], "--grade-costs"),
    (["--grade-costs", "GOOD"], "used with --grades"),
])  # fmt: skip
def test_bad_cost_input_on_the_cli_is_one_line_and_exit_2(extra, needle, tmp_path, capsys):
    grades = tmp_path / "g.csv"
    grades.write_text("grade,cost\nIT7,1\nIT9,2\n")  # coarser costs more: refused
    good = tmp_path / "good.csv"
    good.write_text("grade,cost\nIT7,2\nIT9,1\n")
    extra = [{"GRADES": str(grades), "GOOD": str(good)}.get(e, e) for e in extra]
    assert main(["allocate", *SMALL, *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[-1], err


def test_a_grade_table_with_an_mpd_requirement_names_the_conflict(tmp_path, capsys):
    good = tmp_path / "good.csv"
    good.write_text("grade,cost\nIT7,2\nIT9,1\n")
    assert main(["allocate", "--sections", "solid_circle", "--cases", "3", "--max-mpd", "0.01",
                 "--grade-costs", str(good)]) == 2  # fmt: skip
    assert "left out with --max-mpd" in capsys.readouterr().err


def test_an_unknown_cost_model_is_refused_by_the_parser():
    with pytest.raises(SystemExit) as stop:
        main(["allocate", *SMALL, "--cost", "cubic"])
    assert stop.value.code == 2


@pytest.mark.parametrize(("text", "needle"), [
    ("grade;cost\nIT7;1\n", "Its first line must be grade,cost"),
    ("grade,cost\nIT7\n", "Line 2 is 'IT7'"),
    ("grade,cost\nIT7,x\n", "Line 2 is 'IT7,x'"),
    ("grade,cost\nIT7,1\nIT7,1\n", "Line 3 gives IT7 a second time"),
    ("grade,cost\nIT4,1\n", "IT5 to IT14"),
    ("grade,cost\n\n\nIT7,x\n", "Line 4 is 'IT7,x'"),  # blank lines counted
    ("grade,cost\nIT7,1_000\n", "Line 2 is 'IT7,1_000'"),
    ("grade,cost\nIT7,nan\n", "Line 2 is 'IT7,nan'"),
    ("grade,cost\nIT²,5\n", "IT5 to IT14"),  # a review's traceback: int('²')
])  # fmt: skip
def test_a_bad_grade_costs_file_says_what_is_wrong(text, needle, tmp_path, capsys):
    grades = tmp_path / "g.csv"
    grades.write_text(text)
    assert main(["allocate", *SMALL, "--grades", "--grade-costs", str(grades)]) == 2
    err = capsys.readouterr().err
    assert needle in err and "--grade-costs" in err, err


def test_a_design_file_s_cost_table_is_checked_where_it_is(tmp_path, capsys):
    with pytest.raises(DesignFileError, match=r"\[cost\]: cost.model = 'cubic'"):
        read_design('[cost]\nmodel = "cubic"\n')
    with pytest.raises(DesignFileError, match=r"\[cost\]: unknown key 'slope'"):
        read_design("[cost]\nslope = 1\n")
    design = tmp_path / "d.toml"
    design.write_text("cases = [1]\npaper_sections = true\n[cost]\nmodel = \"exponential\"\n")
    assert main(["allocate", "--design", str(design), "--epsilon", "0.006", "--cost",
                 "exponential"]) == 2  # fmt: skip
    assert "left out with a design file's [cost] table" in capsys.readouterr().err


# -- the Design page's How loose tab ----------------------------------------------------------
def test_the_page_s_exponential_model_is_the_api_s(one_slot):
    from dashboard import design
    from tests.test_design import _design, _wait

    at = _design({"question": "How loose"})
    at.select_slider(key="design_alloc_samples").set_value(10_000)
    at.selectbox(key="design_alloc_cost").set_value("exponential")
    at.number_input(key="design_alloc_rate").set_value(2.0)
    at.checkbox(key="design_alloc_grades").check()
    at.text_input(key="design_alloc_grade_costs").set_value("IT7=5, IT9=3, IT11=2")
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception and not at.error, [e.value for e in at.error]
    got = at.session_state[design.RESULTS]["allocate"].result
    model = al.CostModel("exponential", 2.0, {"IT7": 5.0, "IT9": 3.0, "IT11": 2.0})
    expected = al.allocate(UncertainArm.link(SECTION, CASE, crosslink.StudyOptions(),
                                             "hollow_trapezoid", "1"), 6e-3, 0.9973,
                           samples=10_000, grades=True, cost=model)  # fmt: skip
    import pandas as pd

    pd.testing.assert_frame_equal(got.frame(), expected.frame(), rtol=1e-4)


@pytest.mark.parametrize(("text", "grades", "needle"), [
    ("IT7=1, IT9=2", True, "Cost per IT grade: cost.grades.IT9 = 2"),
    ("IT99=1", True, "Cost per IT grade: cost.grades = 'IT99'"),
    ("IT7", True, "Cost per IT grade: 'IT7' must be NAME=C"),
    ("IT7=5", False, "it prices the grade search"),
    ("[click me](https://evil.example)=5", True, "Cost per IT grade: cost.grades = "
     "'[click me](https://evil.example)' is invalid"),
])  # fmt: skip
def test_a_bad_grade_cost_on_the_page_is_said_at_the_form_and_nothing_runs(text, grades, needle):
    from dashboard import design
    from tests.test_design import _design

    at = _design({"question": "How loose"})
    if grades:
        at.checkbox(key="design_alloc_grades").check()
    at.text_input(key="design_alloc_grade_costs").set_value(text)
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    assert not at.exception
    shown = [e.value.replace("\\", "").replace("\u2060", "") for e in at.error]  # escapes
    assert any(needle in e for e in shown), shown
    # the user's text is escaped: no markdown link can be made of it
    assert not any("](https" in e.value for e in at.error)
    assert design.JOB not in at.session_state


def test_the_whole_answer_with_an_mpd_requirement_is_refused_at_the_form():
    from dashboard import design
    from tests.test_design import _design

    at = _design({"question": "How loose"})
    at.radio(key="design_alloc_requirement").set_value("worst-case MPD ≤ X")
    at.checkbox(key="design_alloc_rank").check()
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    assert any("Rank them too: the whole answer is by probability" in e.value for e in at.error)
    assert design.JOB not in at.session_state
