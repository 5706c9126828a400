"""Tolerance allocation (issue 14 item 3): the probability model, the allocation, errors."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import allocate as al
from crosslink.cli import main
from crosslink.errors import InvalidParameterError, NoSolutionError
from crosslink.gsa import link_sobol

SECTION = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
CASE = crosslink.PAPER_CASES[1]
# the quadrature against closed forms: 96 Gauss–Legendre nodes of a smooth integrand
QUADRATURE = 1e-12


def test_the_probability_of_an_isotropic_error_is_rayleigh_s():
    """Closed form: |e| of N(0, λ I) is Rayleigh, P(|e| ≤ ε) = 1 − exp(−ε² / 2λ)."""
    for lam, eps in ((2e-6, 3e-3), (1e-6, 1e-4), (1.0, 8.0), (1e-8, 1e-2)):
        expected = 1 - math.exp(-(eps**2) / (2 * lam))
        assert al.probability_linear(np.diag([lam, lam]), eps) == pytest.approx(
            expected, abs=QUADRATURE
        )


def test_a_degenerate_error_is_one_dimensional():
    """A line: P(|√λ z| ≤ ε) = erf(ε / √(2λ)); and no spread at all is always inside."""
    assert al.probability_linear(np.diag([1e-6, 0.0]), 1e-3) == pytest.approx(
        math.erf(1 / math.sqrt(2)), abs=QUADRATURE
    )
    assert al.probability_linear(np.zeros((2, 2)), 1e-9) == 1.0


def test_the_probability_of_a_correlated_error_matches_sampling():
    rng = np.random.default_rng(0)
    cov = np.array([[4e-6, 1.5e-6], [1.5e-6, 1e-6]])
    points = rng.multivariate_normal([0, 0], cov, size=1_000_000)
    for eps in (5e-4, 2e-3, 5e-3):
        p = (np.hypot(*points.T) <= eps).mean()
        se = math.sqrt(p * (1 - p) / len(points))
        assert al.probability_linear(cov, eps) == pytest.approx(p, abs=4 * se + 1e-12)


@settings(max_examples=60, deadline=None)
@given(st.floats(1e-8, 1e-2), st.floats(0.0, 1.0), st.floats(-0.99, 0.99), st.floats(1e-5, 1.0))
def test_the_probability_is_a_probability_and_grows_with_epsilon(lam1, ratio, rho, eps):
    lam2 = lam1 * ratio
    off = rho * math.sqrt(lam1 * lam2)
    cov = np.array([[lam1, off], [off, lam2]])
    p = al.probability_linear(cov, eps)
    assert 0.0 <= p <= 1.0
    assert al.probability_linear(cov, eps * 1.5) >= p - 1e-12
    assert al.probability_linear(cov * 2, eps) <= p + 1e-12


def test_the_quadrature_has_no_seam_where_it_changes_form():
    """Either side of ε / √λ₁ = 9, the two forms of the integral agree."""
    cov = np.diag([1.0, 0.3])
    below, above = al.probability_linear(cov, 9.0 - 1e-9), al.probability_linear(cov, 9.0 + 1e-9)
    assert below == pytest.approx(above, abs=1e-12)


@pytest.mark.slow  # 12-23 s; the fast lane keeps the MPD allocation's and the linear model's tests
def test_an_allocation_meets_its_target_and_widens_what_does_not_matter():
    """Issue 14: the confirming Monte Carlo meets P ≥ target (its interval reported), and a
    parameter of small total index is widened beyond the paper's ±0.1 %."""
    a = al.allocate_tolerances(SECTION, CASE, epsilon=6e-3, target=0.9973, samples=40_000,
                               seed=1)  # fmt: skip
    assert a.p >= a.target and a.p_low <= a.p <= a.p_high
    assert a.p_high - a.p_low < 2e-3
    total = link_sobol(SECTION, CASE, 1024, seed=0).indices["distance"].total
    small = [n for n, s in zip(a.names, total, strict=True) if s < 0.01]
    assert small  # b and h hardly move the tip
    for name in small:
        assert a.tolerances[a.names.index(name)] > 0.001
    # wider where it is cheap, and cheaper overall than the paper's uniform bands
    assert a.cost < a.reference_cost
    # an independent reading of the bands (σ = t x / 3, torque t / 3) and a fresh draw of
    # the full model agree with the confirmation
    from crosslink.model import UncertainArm

    nominal = np.array([*SECTION.dimensions.values(), 0.5, 0.0])
    scale = np.where(nominal > 0, nominal, 1.0)
    model = UncertainArm.link(SECTION, CASE).evaluate
    z = np.random.default_rng(99).standard_normal((40_000, len(nominal)))
    miss = model(nominal + z * a.tolerances * scale / 3)[:, 0]
    p = (miss <= 6e-3).mean()
    assert p == pytest.approx(a.p, abs=4 * math.sqrt(2 * p * (1 - p) / len(miss)))


def test_a_heavier_weight_widens_its_tolerance():
    base = al.allocate_tolerances(SECTION, CASE, 6e-3, samples=5000)
    dear = al.allocate_tolerances(SECTION, CASE, 6e-3, samples=5000, weights={"torque_error": 8})
    k = base.names.index("torque_error")
    assert dear.tolerances[k] > base.tolerances[k]
    assert list(dear.weights) == [1, 1, 1, 1, 1, 8]


def test_a_requirement_no_tolerance_can_meet_is_a_clear_error():
    with pytest.raises(NoSolutionError, match=r"even ±1e-05 \(0\.001 %\) on every parameter"):
        al.allocate_tolerances(SECTION, CASE, epsilon=1e-9, samples=5000)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"epsilon": 0}, "epsilon = 0 is invalid"),
        (
            {"epsilon": 1e-3, "target": 1.0},
            "target = 1 is invalid: must be a finite number > 0 and < 1",
        ),
        ({"epsilon": 1e-3, "samples": 10}, "samples = 10 is invalid"),
        ({"epsilon": 1e-3, "max_tolerance": 0.9}, "max_tolerance = 0.9"),
        ({"epsilon": 1e-3, "min_tolerance": 0.1, "max_tolerance": 0.05}, "max_tolerance = 0.05"),
        ({"epsilon": 1e-3, "weights": {"q": 1}}, "weights.q = 1 is invalid"),
        ({"epsilon": 1e-3, "weights": {"t": -1}}, "weights.t = -1 is invalid"),
        ({"epsilon": 1e-3, "weights": [1, 2]}, "weights = [1, 2] is invalid"),
        ({"epsilon": 1e-3, "seed": -3}, "seed = -3 is invalid"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, needle):
    with pytest.raises(InvalidParameterError) as info:
        al.allocate_tolerances(SECTION, CASE, **kwargs)
    assert needle in str(info.value)


def test_a_zero_width_reference_band_is_refused():
    opts = crosslink.StudyOptions(tolerances=crosslink.Tolerances(dimension=crosslink.Band(0, 0)))
    with pytest.raises(InvalidParameterError, match="a band of some width"):
        al.allocate_tolerances(SECTION, CASE, 1e-2, options=opts, samples=5000)


# -- crosslink allocate ---------------------------------------------------------------------
def test_the_allocate_command_writes_one_row_per_parameter(tmp_path, capsys):
    out = tmp_path / "alloc.csv"
    assert main(["allocate", "--sections", "hollow_trapezoid", "solid_circle", "--cases", "1",
                 "--epsilon", "0.006", "--confirm-samples", "5000", "--weight",
                 "torque_error=2", "--out", str(out)]) == 0  # fmt: skip
    said = capsys.readouterr().out
    assert "meets the target 0.9973" in said or "does NOT meet" not in said
    frame = pd.read_csv(out)
    assert len(frame) == 6 + 3
    assert list(frame.columns[:6]) == ["section", "case", "parameter", "tolerance", "reference",
                                       "widening"]  # fmt: skip
    assert (frame["p"] >= frame["target"]).all()
    assert set(frame.loc[frame["parameter"] == "torque_error", "weight"]) == {2.0}


def test_the_allocate_command_runs_a_one_link_design_file(tmp_path):
    from pathlib import Path

    design = str(Path(__file__).parents[1] / "examples" / "aluminium_arm.toml")
    out = tmp_path / "a.csv"
    assert main(["allocate", "--design", design, "--epsilon", "0.02", "--confirm-samples",
                 "2000", "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert set(frame["section"]) == {"tube_60x40", "round_tube"} and set(frame["case"]) == {"pick"}
    # the design's own bands are the reference: ±0.2 % dimensions, ±0.05 % length, ±0.5 % torque
    ref = frame.set_index(["section", "parameter"])["reference"]
    assert ref["round_tube", "t"] == pytest.approx(0.002)
    assert ref["round_tube", "torque_error"] == pytest.approx(0.005)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        ([], "--epsilon is missing: it must be an accuracy radius > 0 m"),
        (["--epsilon", "-1"], "--epsilon = -1"),
        (["--epsilon", "0.006", "--target", "2"], "--target = 2"),
        (["--epsilon", "0.006", "--weight", "t"], "--weight = 't' is invalid: must be "
                                                  "[SECTION.]PARAMETER=C"),
        (["--epsilon", "0.006", "--weight", "q=1"], "--weight = 'q=1' is invalid: must be "
                                                    "a weight of a parameter of a section"),
        (["--epsilon", "0.006", "--confirm-samples", "5"], "--confirm-samples = 5"),
        (["--epsilon", "0.006", "--max-tol", "0.7"], "--max-tol = 0.7"),
        (["--epsilon", "1e-9", "--confirm-samples", "5000"],
         "even ±1e-05 (0.001 %) on every parameter"),
        (["--epsilon", "0.006", "--method", "sobol"], "--method"),
        (["--epsilon", "0.006", "--design", "examples/two_link_arm.toml"], "--sections"),
    ],
)  # fmt: skip
def test_bad_allocate_input_exits_2_with_one_line(args, needle, capsys):
    assert main(["allocate", "--sections", "hollow_trapezoid", "--cases", "1", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_the_probability_of_an_offset_error_matches_sampling():
    """A mean miss (an elastic link's sag, an asymmetric band) moves the ellipse off centre."""
    rng = np.random.default_rng(1)
    cov = np.array([[4e-6, 1.5e-6], [1.5e-6, 1e-6]])
    for mean in ((1e-3, 0.0), (0.0, -2.5e-3), (3e-3, 3e-3)):
        points = rng.multivariate_normal(mean, cov, size=400_000)
        for eps in (1e-3, 3e-3, 6e-3):
            p = (np.hypot(*points.T) <= eps).mean()
            se = math.sqrt(max(p * (1 - p), 1e-12) / len(points))
            assert al.probability_linear(cov, eps, mean) == pytest.approx(p, abs=4 * se + 1e-9)
    # no spread: inside or not; a line offset across itself
    assert al.probability_linear(np.zeros((2, 2)), 1e-3, (5e-4, 0)) == 1.0
    assert al.probability_linear(np.zeros((2, 2)), 1e-3, (2e-3, 0)) == 0.0
    assert al.probability_linear(np.diag([1e-6, 0.0]), 1e-3, (0, 2e-3)) == 0.0


def test_the_probability_in_space_is_maxwell_s_for_an_isotropic_error():
    """P(‖e‖ ≤ ε), e ~ N(0, σ² I₃): the Maxwell distribution's CDF,
    erf(x/√2) − √(2/π) x e^(−x²/2) with x = ε/σ."""
    from scipy.special import erf

    sigma = 1e-3
    for eps in (0.5e-3, 1e-3, 2e-3, 4e-3):
        x = eps / sigma
        exact = erf(x / math.sqrt(2)) - math.sqrt(2 / math.pi) * x * math.exp(-x * x / 2)
        assert al.probability_linear(np.eye(3) * sigma**2, eps) == pytest.approx(exact,
                                                                              abs=1e-12)


def test_the_probability_in_space_of_a_tilted_offset_error_is_its_sample_s():
    """An anisotropic, rotated, offset error against two million draws (4 standard errors),
    and a flat one (no spread along one axis) against the plane's with its offset across."""
    rng = np.random.default_rng(11)
    a = rng.standard_normal((3, 3)) * 1e-3
    cov, mean, eps = a @ a.T, np.array([4e-4, -2e-4, 1e-4]), 2.5e-3
    draws = rng.multivariate_normal(mean, cov, 2_000_000)
    p_mc = float(np.mean(np.sqrt(np.sum(draws**2, axis=1)) <= eps))
    p = al.probability_linear(cov, eps, mean)
    assert p == pytest.approx(p_mc, abs=4 * math.sqrt(p_mc * (1 - p_mc) / len(draws)))
    flat = np.diag([4e-6, 1e-6, 0.0])
    plane = al.probability_linear(flat[:2, :2], math.sqrt(eps**2 - 1e-3**2), (3e-4, 0.0))
    assert al.probability_linear(flat, eps, (3e-4, 0.0, 1e-3)) == pytest.approx(plane,
                                                                                rel=1e-14)
    assert al.probability_linear(flat, eps, (3e-4, 0.0, 3e-3)) == 0.0  # off the ball


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        ((np.eye(4), 1e-3), "cov = "),
        ((np.eye(3), 1e-3, (0.0, 0.0)), "mean = (0.0, 0.0) is invalid: must be 3 finite"),
        (("x", 1e-3), "cov = 'x' is invalid"),
        ((np.diag([1.0, np.nan]), 1e-3), "a finite 2 x 2 (or 3 x 3)"),
        ((np.diag([1.0, -1.0]), 1e-3), "positive semi-definite"),
        ((np.eye(2), -1.0), "epsilon = -1"),
        ((np.eye(2), 1e300), "epsilon = 1e+300"),
        ((np.eye(2), 1e-3, (np.inf, 0)), "mean = "),
    ],
)
def test_bad_probability_input_is_named(args, needle):
    with pytest.raises(InvalidParameterError) as info:
        al.probability_linear(*args)
    assert needle in str(info.value)


def test_an_elastic_link_s_sag_is_in_the_allocation():
    """Regression: the linear model took the tip error as centred, so with an elastic link
    (a mean sag) the confirmation scaled every band down to nothing and still missed."""
    opts = crosslink.StudyOptions(elastic=True)
    a = al.allocate_tolerances(SECTION, CASE, 1e-3, options=opts, samples=20_000)
    assert a.p >= a.target and a.scale > 0.8
    assert a.p_linear == pytest.approx(a.p, abs=0.003)
    sagging = crosslink.StudyOptions(elastic=True, link_length=1.5, material="aluminium",
                                     density=2700.0)  # fmt: skip
    with pytest.raises(NoSolutionError, match=r"even ±1e-05 \(0\.001 %\) on every parameter"):
        al.allocate_tolerances(crosslink.PAPER_SECTIONS["hollow_circle"], CASE, 1e-3,
                               options=sagging, samples=2000)  # fmt: skip


def test_options_allocate_would_ignore_are_refused(capsys):
    assert main(["allocate", "--sections", "hollow_circle", "--cases", "1", "--epsilon",
                 "0.006", "--samples", "64"]) == 2  # fmt: skip
    assert "--samples = 64 is invalid: must be left out with allocate" in capsys.readouterr().err


# -- the MPD requirement -------------------------------------------------------------------------
@pytest.mark.slow
def test_the_mpd_of_the_reference_bands_is_the_study_s():
    a = al.allocate_for_mpd(SECTION, CASE, 1e-4)
    study = crosslink.run_study({"hollow_trapezoid": SECTION}, [1]).results[0]
    assert a.mpd_reference == pytest.approx(study.measures.mpd, rel=1e-9)
    assert a.runs == study.n_runs == 64


def test_an_mpd_allocation_meets_its_requirement_in_the_worst_case_study():
    """A solid circle's three parameters each have a band of their own in Tolerances, so the
    allocation can be run back through the study itself (no code of the allocation)."""
    circle = crosslink.PAPER_SECTIONS["solid_circle"]
    limit = 6e-5
    a = al.allocate_for_mpd(circle, CASE, limit, name="solid_circle")
    assert a.names == ("r", "link_length", "torque_error")
    t = dict(zip(a.names, a.tolerances, strict=True))
    bands = crosslink.Tolerances(
        dimension=crosslink.Band(-t["r"], t["r"]),
        length=crosslink.Band(-t["link_length"], t["link_length"]),
        torque=crosslink.Band(-t["torque_error"], t["torque_error"]),
    )
    options = crosslink.StudyOptions(tolerances=bands)
    study = crosslink.run_study({"solid_circle": circle}, [1], options).results[0]
    assert study.measures.mpd == pytest.approx(a.mpd, rel=1e-8)
    assert study.measures.mpd <= limit * (1 + 1e-6)
    assert a.mpd == pytest.approx(limit, rel=1e-3)  # the widest: on the requirement
    assert a.cost < a.reference_cost
    assert np.any(a.widening > 1)


def test_an_mpd_allocation_is_an_optimum_of_its_cost_on_the_requirement():
    """At the optimum every band inside its bounds trades cost for MPD at one rate (the
    Lagrange condition): ∂cost/∂log t_i = λ ∂MPD/∂log t_i, the MPD's derivatives taken by
    central differences of the worst-case study itself. Regression: with SLSQP's own
    differences, one integration each, the rates differed by 2.1 % (cost 1913.2, not
    1912.3); the gradient is now one batch of the point and its neighbours, each an
    integration of (n + 1)·2ⁿ runs."""
    from unittest import mock

    from crosslink.model import UncertainArm

    circle = crosslink.PAPER_SECTIONS["solid_circle"]
    batches: list[int] = []
    tips = UncertainArm.tips

    def counted(self, values, *args, **kwargs):
        batches.append(len(values))
        return tips(self, values, *args, **kwargs)

    with mock.patch.object(UncertainArm, "tips", counted):
        a = al.allocate_for_mpd(circle, CASE, 6e-5, name="solid_circle")
    assert (3 + 1) * 2**3 in batches  # the gradients: the point and its 3 neighbours' corners
    assert set(batches) == {2**3, 4 * 2**3}

    def mpd(t: np.ndarray) -> float:
        bands = crosslink.Tolerances(dimension=crosslink.Band(-t[0], t[0]),
                                     length=crosslink.Band(-t[1], t[1]),
                                     torque=crosslink.Band(-t[2], t[2]))  # fmt: skip
        options = crosslink.StudyOptions(tolerances=bands)
        return crosslink.run_study({"solid_circle": circle}, [1], options).results[0].measures.mpd

    t, h = a.tolerances, 1e-4
    assert np.all((t > 1e-5) & (t < 0.05))  # every band inside its bounds
    slopes = np.array([(mpd(t * np.exp(h * e)) - mpd(t * np.exp(-h * e))) / (2 * h)
                       for e in np.eye(3)])  # fmt: skip
    rates = a.cost_model.costs(t, a.weights, a.reference) / slopes  # reciprocal: -∂cost/∂log t
    assert np.ptp(rates) / np.mean(rates) <= 1e-3  # measured 8e-5


def test_an_mpd_below_the_narrowest_bands_floor_is_no_solution():
    with pytest.raises(NoSolutionError, match=r"worst-case MPD of .* > 1e-09 m"):
        al.allocate_for_mpd(SECTION, CASE, 1e-9)


@pytest.mark.parametrize("value", [-1.0, 0.0, float("nan"), "x", 1e6])
def test_a_bad_max_mpd_is_named(value):
    with pytest.raises(InvalidParameterError, match="max_mpd = "):
        al.allocate_for_mpd(SECTION, CASE, value)


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["allocate", "--cases", "1"], "--epsilon is missing"),
        (["allocate", "--cases", "1", "--epsilon", "0.006", "--max-mpd", "1e-4"],
         "--max-mpd M instead (one of the two)"),
        (["allocate", "--cases", "1", "--max-mpd", "1e-4", "--target", "0.9"],
         "--target = 0.9 is invalid: must be left out with --max-mpd"),
        (["allocate", "--cases", "1", "--max-mpd", "-1"], "--max-mpd = -1"),
        (["allocate", "--cases", "1", "--max-mpd", "1e-4", "--seed", "3"],
         "--seed = 3 is invalid: must be left out with --max-mpd"),
    ],
)  # fmt: skip
def test_the_mpd_requirement_s_bad_input_on_the_command_line(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert err.count("\n") == 1


def test_the_command_line_writes_the_mpd_allocation(tmp_path):
    out = tmp_path / "a.csv"
    argv = ["allocate", "--sections", "solid_circle", "--cases", "1", "--max-mpd", "6e-5",
            "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    frame = pd.read_csv(out)
    assert list(frame["parameter"]) == ["r", "link_length", "torque_error"]
    assert (frame["mpd"] <= 6e-5 * (1 + 1e-6)).all()


def test_an_mpd_allocation_takes_a_paper_case_by_its_number():
    """Review finding: a case number crashed with AttributeError."""
    circle = crosslink.PAPER_SECTIONS["solid_circle"]
    by_number = al.allocate_for_mpd(circle, 3, 1e-4)
    by_object = al.allocate_for_mpd(circle, crosslink.PAPER_CASES[3], 1e-4)
    assert np.array_equal(by_number.tolerances, by_object.tolerances)
    assert by_number.case_name == "3"


@pytest.mark.slow
def test_a_heavy_weight_is_allocated_not_ignored():
    """Review finding: with r weighted 10⁴ SLSQP stopped at its start (the objective was of
    order 10⁷) and the reference bands came back as the allocation, at the reference cost."""
    sec = crosslink.PAPER_SECTIONS["solid_circle"]
    mpd = al.allocate_for_mpd(sec, 1, 1e-4, weights={"r": 1e4})
    assert mpd.optimiser == "" and mpd.frame()["converged"].all()
    assert mpd.cost < 0.5 * mpd.reference_cost  # the expensive r widened
    assert mpd.widening[0] > 2 and mpd.mpd <= 1e-4 * (1 + 1e-6)
    p = al.allocate_tolerances(sec, 1, 1e-3, weights={"r": 1e4}, seed=1)
    assert p.optimiser == "" and p.p >= p.target
    assert p.widening[0] > 3 * max(p.widening[1:])  # r, the expensive one, kept widest


def test_an_optimiser_that_stopped_short_is_said():
    sec = crosslink.PAPER_SECTIONS["solid_circle"]
    mpd = al.allocate_for_mpd(sec, 1, 1e-4)
    short = dataclasses.replace(mpd, optimiser="Iteration limit reached")
    assert "did not converge (SLSQP: Iteration limit reached)" in short.summary()
    assert not short.frame()["converged"].any()
    assert "did not converge" not in mpd.summary()


@pytest.mark.parametrize(
    ("target", "samples", "needle"),
    [(0.4, 100_000, "target = 0.4 is invalid: must be a probability from 0.5 to 0.99999"),
     (1e-300, 1000, "target = 1e-300 is invalid: must be a probability from 0.5 to 0.999."),
     (0.9999999999, 100_000, "target = 0.9999999999 is invalid"),
     (0.99995, 10_000, "from 0.5 to 0.9999. A confirmation of 10,000 samples")],
)  # fmt: skip
def test_a_target_the_confirmation_cannot_resolve_is_refused(target, samples, needle):
    """Review finding: a target of 1e-300 collapsed every band to the minimum, and one of
    0.9999999999 was refused as "P = 1.0000 < 1"."""
    with pytest.raises(InvalidParameterError) as err:
        al.allocate_tolerances(crosslink.PAPER_SECTIONS["solid_circle"], 1, 1e-3, target,
                               samples=samples)  # fmt: skip
    assert needle in str(err.value)


def test_a_bad_target_on_the_command_line_is_one_line(capsys):
    assert main(["allocate", "--sections", "solid_circle", "--cases", "1", "--epsilon", "1e-3",
                 "--target", "1e-300"]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert "--target = 1e-300 is invalid: must be a probability from 0.5 to 0.99999" in err
    assert err.count("\n") == 1


@pytest.mark.slow
def test_a_dimension_s_weight_applies_to_the_sections_that_have_it(tmp_path):
    """Review finding: --weight t=2 failed for a second section without a t, after the
    first had run, and there was no way to weigh one section's t."""
    out = tmp_path / "a.csv"
    base = ["allocate", "--sections", "hollow_circle", "solid_circle", "--cases", "1",
            "--max-mpd", "1e-4", "--out", str(out)]  # fmt: skip
    assert main([*base, "--weight", "t=2"]) == 0
    frame = pd.read_csv(out)
    weight = frame.set_index(["section", "parameter"])["weight"]
    assert weight["hollow_circle", "t"] == 2 and set(frame["weight"]) == {1, 2}
    assert main([*base, "--weight", "solid_circle.r=3", "--weight", "r=5"]) == 0
    weight = pd.read_csv(out).set_index(["section", "parameter"])["weight"]
    assert weight["solid_circle", "r"] == 5 and weight["hollow_circle", "r"] == 5  # later wins
    assert main([*base, "--weight", "r=5", "--weight", "solid_circle.r=3"]) == 0
    weight = pd.read_csv(out).set_index(["section", "parameter"])["weight"]
    assert weight["solid_circle", "r"] == 3 and weight["hollow_circle", "r"] == 5


@pytest.mark.parametrize(
    ("item", "needle"),
    [("solid_circle.t=2", "'solid_circle.t=2' is invalid: must be a weight of a parameter of "
                          "solid_circle: link_length, r, torque_error"),
     ("nowhere.t=2", "must be SECTION.PARAMETER=C with one of the sections hollow_circle, "
                     "solid_circle"),
     ("bogus=1", "'bogus=1' is invalid: must be a weight of a parameter of a section"),
     ("r=0", "--weight = 'r=0' is invalid: must be a weight C that is a number > 0 and <= 1e+12")],
)  # fmt: skip
def test_a_weight_no_section_can_take_is_refused_before_any_work(item, needle, capsys):
    assert main(["allocate", "--sections", "hollow_circle", "solid_circle", "--cases", "1",
                 "--max-mpd", "1e-4", "--weight", item]) == 2  # fmt: skip
    captured = capsys.readouterr()
    assert needle in captured.err and captured.err.count("\n") == 1
    assert captured.out == ""  # nothing ran first


def test_the_bad_weight_is_the_one_named_and_no_section_runs_first(capsys):
    """Review finding: the valid 'hollow_circle.t=2' was blamed for 'hollow_trapezoid.t=-1',
    and a bad weight of a later section let the earlier ones run first."""
    assert main(["allocate", "--sections", "hollow_circle", "hollow_trapezoid", "--cases", "1",
                 "--max-mpd", "1e-4", "--weight", "hollow_circle.t=2",
                 "--weight", "hollow_trapezoid.t=-1"]) == 2  # fmt: skip
    captured = capsys.readouterr()
    assert "--weight = 'hollow_trapezoid.t=-1' is invalid" in captured.err
    assert captured.out == ""
