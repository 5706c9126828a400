"""The designer's question in one call and one command (issue 22's "Done when").

``crosslink.answer`` joins the Sobol' ranking and the graded allocation of one arm; these
tests hold each of its numbers to the function it comes from, on the same arm and streams,
and its conversions to their factors.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import crosslink
from crosslink import answer as an
from crosslink.allocate import allocate
from crosslink.cli import _answered, main
from crosslink.errors import InvalidParameterError
from crosslink.gsa import sobol
from crosslink.model import UncertainArm
from crosslink.uncertainty import JointErrors, Tolerances
from crosslink.verdict import Verdict

ARCSEC = 180 / math.pi * 3600  # [arcsec/rad]
OPTS = crosslink.StudyOptions(tolerances=Tolerances(
    drawing={"dimension": "±0.05 mm", "length": "±0.1 mm"},
    joints=(JointErrors(offset=4.84813681109536e-05, counts=2**17),)))  # fmt: skip
ARM = UncertainArm.link(crosslink.PAPER_SECTIONS["hollow_circle"], crosslink.PAPER_CASES[3],
                        OPTS, "hollow_circle", "3")  # fmt: skip
EPS = 2e-3  # [m]


@pytest.fixture(scope="module")
def found():
    return an.answer(ARM, EPS, samples=64, confirm_samples=2000, seed=5)


def test_every_number_is_that_of_the_function_it_comes_from(found):
    confirm, ranking = np.random.default_rng(5).spawn(2)
    alloc = allocate(ARM, EPS, samples=2000, seed=confirm, grades=True)
    idx = sobol(ARM, 64, ranking).indices["distance"]
    f = found.frame().set_index("parameter")
    for k, name in enumerate(ARM.names):
        assert f.loc[name, "ST"] == idx.total[k]
        assert f.loc[name, "S1"] == idx.first[k]
        assert f.loc[name, "tolerance"] == alloc.tolerances[k]
    assert found.allocation.graded is not None
    assert found.allocation.p == alloc.p and found.allocation.graded.p == alloc.graded.p


def test_the_rows_are_ranked_by_total_index(found):
    f = found.frame()
    assert list(f["rank"]) == list(range(1, len(ARM.names) + 1))
    assert list(f["parameter"]) == list(found.ranking.order)
    assert np.all(np.diff(f["ST"].to_numpy()) <= 0)
    assert set(f["kind"]) == {"size", "torque", "angle"}


def test_today_s_band_and_the_allowance_are_in_a_drawing_s_units(found):
    f = found.frame().set_index("parameter")
    t = found.table().set_index("parameter")
    # a size: ±0.05 mm today (the drawing's), the allowance t·x in mm
    assert f.loc["t", "reference_allowed"] == pytest.approx(5e-5, rel=1e-12)
    assert t.loc["t", "today ±"] == pytest.approx(0.05, rel=1e-12)
    assert t.loc["t", "allowed ±"] == pytest.approx(
        f.loc["t", "tolerance"] * f.loc["t", "nominal"] * 1e3, rel=1e-12)
    assert t.loc["t", "unit"] == "mm"
    # a joint's angle: rad to arcsec; the encoder's ±½ count is π/N rad
    assert t.loc["joint1.encoder", "today ±"] == pytest.approx(math.pi / 2**17 * ARCSEC,
                                                              rel=1e-12)  # fmt: skip
    assert t.loc["joint1.offset", "today ±"] == pytest.approx(10.0, rel=1e-9)
    assert t.loc["joint1.offset", "unit"] == "arcsec"
    # the torque error stays a share of the command, in %
    assert t.loc["torque_error", "today ±"] == pytest.approx(0.2, rel=1e-12)
    assert t.loc["torque_error", "unit"] == "%"
    shares = found.frame()["grade_cost_share"].sum()
    assert shares == pytest.approx(1.0, rel=1e-12)


def test_the_summary_names_the_drivers_and_the_confirmation(found):
    text = found.summary()
    top = found.ranking.order[0]
    assert f"driven most by {top}" in text
    assert "Monte Carlo (2,000 samples)" in text and "ISO 286-1 grades" in text


@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"samples": 100}, "samples = 100"),
    ({"epsilon": -1.0}, "epsilon = -1 "),
    ({"target": 1.5}, "target = 1.5 "),
    ({"seed": -3}, "seed = -3"),
])  # fmt: skip
def test_bad_input_names_the_parameter(kwargs, needle):
    args = {"epsilon": EPS, **kwargs}
    with pytest.raises(InvalidParameterError, match=needle):
        an.answer(ARM, **args)


def test_an_answer_is_of_an_arm():
    with pytest.raises(InvalidParameterError, match="an UncertainArm"):
        an.answer("hollow_circle", EPS)  # type: ignore[arg-type]


def _verdict(chosen, tied):
    return Verdict(chosen, "Headline.", (), tuple(tied))


def test_the_answer_is_for_the_verdict_s_choice_or_says_which_it_took():
    arms = [UncertainArm.link(crosslink.PAPER_SECTIONS[n], crosslink.PAPER_CASES[3], OPTS, n,
                              "3") for n in ("solid_circle", "hollow_circle")]  # fmt: skip
    (arm, why), = _answered(arms, {"3": _verdict("hollow_circle", ["hollow_circle"])})
    assert arm.name == "hollow_circle" and why == "Headline."
    (arm, why), = _answered(arms, {"3": _verdict(None, ["solid_circle", "hollow_circle"])})
    assert arm.name == "solid_circle" and why.endswith("for solid circle, the least MPD.")
    (arm, why), = _answered(arms, {"3": _verdict(None, [])})  # none qualifies
    assert arm.name == "solid_circle" and why.endswith("for solid circle.")
    (arm, why), = _answered(arms[:1], {})
    assert why == ""


def test_the_answer_command_gives_the_verdict_the_ranking_and_the_grades(tmp_path, capsys):
    out = tmp_path / "answer.csv"
    assert main(["answer", "--sections", "solid_circle", "hollow_circle", "--cases", "3",
                 "--tol", "dimension=±0.05mm", "--epsilon", "0.006", "--samples", "64",
                 "--confirm-samples", "2000", "--out", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("Case 3: ")
    assert "total index" in text and "coarsest IT" in text and "Monte Carlo" in text
    import pandas as pd

    frame = pd.read_csv(out)
    assert frame["section"].nunique() == 1  # the chosen section's parameters, ranked
    assert list(frame["rank"]) == list(range(1, len(frame) + 1))


@pytest.mark.parametrize(("args", "needle"), [
    (["--samples", "64"], "--epsilon is missing"),
    (["--epsilon", "0.006", "--samples", "100"], "--samples = 100"),
    (["--epsilon", "0.006", "--samples", "64", "--target", "2"], "--target = 2 "),
    (["--epsilon", "0.006", "--samples", "64", "--weight", "nope=2"], "--weight = 'nope=2'"),
    (["--epsilon", "0.006", "--samples", "64", "--method", "sobol"], "--method"),
])  # fmt: skip
def test_bad_answer_input_exits_2_with_one_line(args, needle, capsys):
    assert main(["answer", "--sections", "solid_circle", "--cases", "3", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err


@pytest.mark.slow  # a two-link arm under PD: its confirming runs take the time
def test_the_answer_command_answers_for_a_two_link_arm_under_pd(tmp_path, capsys):
    """Issue 22's designer's question again for the arm that gets built: the joints' and
    the machining's errors ranked together, each allowed band in mm or arcsec.
    """
    import pandas as pd

    out = tmp_path / "answer.csv"
    assert main(["answer", "--design", "examples/drawing_two_link.toml", "--epsilon", "0.0002",
                 "--samples", "64", "--confirm-samples", "1000", "--out", str(out),
                 "--quiet"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    assert "Monte Carlo (1,000 samples)" in text and "arcsec" in text and "mm" in text
    frame = pd.read_csv(out)
    kinds = set(frame["kind"])
    assert {"size", "angle", "torque"} <= kinds  # machining and joints in one ranking
    assert list(frame["rank"]) == list(range(1, len(frame) + 1))
    assert (frame["ST"].diff().dropna() <= 0).all()
    sizes = frame[frame["kind"] == "size"]
    assert (sizes["allowed"] > 0).all() and sizes["it_grade"].notna().any()
