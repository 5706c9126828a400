"""Monte Carlo, Sobol', unscented and first-order propagation, side by side.

Statistical tests use fixed seeds and tolerances derived from the estimators' own sampling
error (the relative standard error of a variance estimated from N normal samples is
about √(2/N)).
"""

import math

import numpy as np
import pytest

import crosslink
from crosslink.propagation import (
    MAX_SAMPLES,
    UnscentedParameters,
    compare_methods,
    convergence_row,
    fraction_inside,
    normalise_seed,
    probability_within,
    propagate,
)

SECTION = crosslink.PAPER_SECTIONS["hollow_rectangle"]


def cov(result) -> np.ndarray:
    return np.array(result.measures.covariance)


def rel_error(a: np.ndarray, b: np.ndarray) -> float:
    """Largest entry error relative to the larger eigenvalue (the off-diagonal can be ~0)."""
    return float(np.abs(a - b).max() / np.linalg.eigvalsh(b).max())


# -- seeds ---------------------------------------------------------------------------------


def test_normalise_seed():
    g = np.random.default_rng(1)
    assert normalise_seed(g) is g
    assert isinstance(normalise_seed(None), np.random.Generator)
    assert normalise_seed(5).random() == np.random.default_rng(5).random()
    for bad in (-1, 1.5, "7", True):
        with pytest.raises(crosslink.InvalidParameterError, match="seed"):
            normalise_seed(bad)


def test_same_seed_same_result_different_seeds_differ():
    case = crosslink.PAPER_CASES[1]
    for method in ("monte-carlo", "sobol"):
        a = propagate(SECTION, case, method, 256, seed=11)
        b = propagate(SECTION, case, method, 256, seed=11)
        c = propagate(SECTION, case, method, 256, seed=12)
        np.testing.assert_array_equal(a.points, b.points)
        assert a.measures.mpp == b.measures.mpp
        assert a.measures.mpp != c.measures.mpp


# -- agreement where the model is nearly linear ----------------------------------------------


@pytest.mark.parametrize("case_id", [1, 3, 4])
def test_methods_agree_on_the_covariance_where_the_model_is_nearly_linear(case_id):
    case = crosslink.PAPER_CASES[case_id]
    n = 16384
    linear = propagate(SECTION, case, "linear")
    unscented = propagate(SECTION, case, "unscented")
    mc = propagate(SECTION, case, "monte-carlo", n, seed=3)
    sobol = propagate(SECTION, case, "sobol", n, seed=3)
    statistical = 4 * math.sqrt(2 / n)  # four standard errors of a variance estimate
    assert rel_error(cov(unscented), cov(linear)) < 1e-3  # both exact for a linear model
    assert rel_error(cov(mc), cov(linear)) < statistical
    assert rel_error(cov(sobol), cov(linear)) < statistical
    for r in (linear, unscented, mc, sobol):
        assert r.warning == "" or "sampling noise" in r.warning


@pytest.mark.parametrize("case_id", [1, 3])
def test_worst_case_covariance_is_k_squared_times_the_linear_one(case_id):
    """Corners at ±kσ: population covariance k² J Σ Jᵀ; sample covariance × N/(N−1)."""
    case = crosslink.PAPER_CASES[case_id]
    linear = propagate(SECTION, case, "linear")
    worst = propagate(SECTION, case, "worst-case")
    n = worst.n_runs
    k = crosslink.Tolerances().worst_case_level
    expected = k * k * cov(linear) * n / (n - 1)
    assert rel_error(cov(worst), expected) < 2e-3
    pop = propagate(SECTION, case, "worst-case", covariance="population")
    assert rel_error(cov(pop), k * k * cov(linear)) < 2e-3
    # and with tolerance = 2σ, corners still at 3σ: k = 3 over σ = half-width / 2
    tol = crosslink.Tolerances(sigma_level=2.0)
    lin2 = propagate(SECTION, case, "linear", tolerances=tol)
    assert rel_error(cov(lin2), cov(linear) * (3 / 2) ** 2) < 1e-6


def test_unscented_and_linear_agree_with_the_worst_case_mpd_direction():
    """The unscented MPP carries the second-order mean shift; the linear one does not."""
    case = crosslink.PAPER_CASES[3]
    linear = propagate(SECTION, case, "linear")
    unscented = propagate(SECTION, case, "unscented")
    assert linear.measures.mpd < 1e-9  # f(μ) with symmetric bands: the nominal end point
    assert unscented.measures.mpd > 1e-8
    mc = propagate(SECTION, case, "sobol", 65536, seed=1)
    assert unscented.measures.mpd == pytest.approx(mc.measures.mpd, rel=0.05)


# -- convergence ------------------------------------------------------------------------------


def test_monte_carlo_error_shrinks_like_one_over_root_n():
    case = crosslink.PAPER_CASES[3]
    spread = {}
    for n in (256, 4096):
        mpps = np.array([propagate(SECTION, case, "monte-carlo", n, seed=s).measures.mpp
                         for s in range(16)])  # fmt: skip
        spread[n] = np.linalg.norm(mpps.std(axis=0))
    ratio = spread[256] / spread[4096]
    assert 2.5 < ratio < 6.4  # √16 = 4, with the sampling error of 16 repeats


def test_standard_error_matches_the_spread_of_repeated_estimates():
    case = crosslink.PAPER_CASES[3]
    runs = [propagate(SECTION, case, "monte-carlo", 1024, seed=s) for s in range(24)]
    mpps = np.array([r.measures.mpp for r in runs])
    observed = math.sqrt((mpps.var(axis=0, ddof=1)).sum())
    predicted = np.mean([r.mpp_std_error for r in runs])
    assert observed == pytest.approx(predicted, rel=0.35)


def test_sobol_beats_plain_sampling_on_the_covariance_error():
    case = crosslink.PAPER_CASES[3]
    reference = cov(propagate(SECTION, case, "linear"))
    n = 1024
    errors = {m: [rel_error(cov(propagate(SECTION, case, m, n, seed=s)), reference)
                  for s in range(8)] for m in ("monte-carlo", "sobol")}  # fmt: skip
    assert np.sqrt(np.mean(np.square(errors["sobol"]))) < 0.5 * np.sqrt(
        np.mean(np.square(errors["monte-carlo"]))
    )


# -- case 2, noise and probabilities -----------------------------------------------------------


def test_in_case_two_the_methods_disagree_and_say_why():
    case = crosslink.PAPER_CASES[2]
    frame = compare_methods(SECTION, case, samples=2048, seed=5)
    assert list(frame["method"]) == ["worst-case", "monte-carlo", "sobol", "unscented", "linear"]
    by = frame.set_index("method")
    for m in ("worst-case", "monte-carlo", "sobol"):
        assert "ellipse" in by.loc[m, "warning"]
        assert by.loc[m, "nonlinearity"] > 0.01
    k2 = crosslink.Tolerances().worst_case_level ** 2
    # a linear response would give area ratio k² between worst case and first order
    assert by.loc["worst-case", "area"] / by.loc["linear", "area"] > 3 * k2


def test_an_mpd_within_the_sampling_noise_is_called_noise():
    r = propagate(SECTION, crosslink.PAPER_CASES[3], "monte-carlo", 64, seed=2)
    assert r.measures.mpd < 2 * r.mpp_std_error
    assert "sampling noise" in r.warning


def test_fraction_inside_and_probability_within():
    case = crosslink.PAPER_CASES[1]
    worst = propagate(SECTION, case, "worst-case")
    mc = propagate(SECTION, case, "monte-carlo", 20000, seed=9)
    inside = fraction_inside(mc.points, worst.measures)
    assert inside > 0.999  # the worst-case ellipse is 3 times the 3σ one of the samples
    assert fraction_inside(mc.points, mc.measures) == pytest.approx(1 - math.exp(-9 / 2),
                                                                     abs=0.01)  # fmt: skip
    target = mc.measures.target
    p, lo, hi = probability_within(mc.points, target, 0.005)
    assert lo <= p <= hi
    assert lo > 0
    assert hi < 1
    p, lo, hi = probability_within(mc.points, target, 10.0)
    assert (p, hi) == (1.0, pytest.approx(1.0))
    assert lo == pytest.approx(1 - 1.96**2 / 20000, abs=2e-5)  # Wilson, no hits missed


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"method": "bootstrap"}, "method = 'bootstrap'"),
        ({"method": "monte-carlo", "samples": 1}, "samples = 1"),
        ({"method": "sobol", "samples": MAX_SAMPLES + 1}, "samples"),
        ({"method": "monte-carlo", "samples": 100.5}, "samples = 100.5"),
        ({"method": "monte-carlo", "samples": True}, "samples = True"),
        ({"method": "monte-carlo", "seed": -3}, "seed = -3"),
        ({"method": "unscented", "unscented": (1, 2, 0)}, "unscented"),
        ({"method": "linear", "link_length": 0}, "link_length = 0"),
    ],
)
def test_bad_arguments_raise_clear_errors(kwargs, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        propagate(SECTION, crosslink.PAPER_CASES[1], **kwargs)


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: UnscentedParameters(alpha=0), r"unscented\.alpha"),
        (lambda: UnscentedParameters(beta=-1), r"unscented\.beta"),
        (lambda: UnscentedParameters(kappa=math.nan), r"unscented\.kappa"),
        (lambda: probability_within(np.zeros((3, 2)), (0, 0), 0.0), "epsilon"),
        (lambda: probability_within(np.zeros((3, 2)), (0, 0), 1.0, 1.0), "confidence"),
        (lambda: probability_within(np.zeros((0, 2)), (0, 0), 1.0), "points"),
    ],
)
def test_bad_parameters_raise_clear_errors(factory, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        factory()


def test_linear_jacobian_matches_central_differences():
    """The complex-step Jacobian against a central difference of the end position."""
    from crosslink.model import UncertainArm

    arm = UncertainArm.link(SECTION, crosslink.PAPER_CASES[1])
    mean, sigma = arm.distribution()
    jac = arm.jacobian(mean)
    for k in range(len(mean)):
        h = sigma[k] * 1e-3
        plus, minus = mean.copy(), mean.copy()
        plus[k] += h
        minus[k] -= h
        fd = (arm.tips(plus[None])[0] - arm.tips(minus[None])[0]) / (2 * h)
        np.testing.assert_allclose(jac[:, k], fd, rtol=1e-5, atol=1e-9)


# -- API hygiene (issue 10, item 7) ----------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: probability_within(np.ones((3, 3)), (0, 0), 1e-3), r"shape \(3, 3\)"),
        (lambda: probability_within([[np.nan, 0.0], [0, 0]], (0, 0), 1e-3), "1 of 2 points not"),
        (lambda: probability_within(None, (0, 0), 1e-3), "points"),
        (lambda: probability_within([[0.0, 0.0]], (0, 0, 0, 0), 1e-3), "target"),
        (lambda: probability_within([[0.0, 0.0]], (0, 0, 0), 1e-3),
         r"must be a finite \(N, 3\) array"),  # a spatial target, points in the plane
        (lambda: probability_within([[0.0, 0.0]], (np.nan, 0), 1e-3), "target"),
        (lambda: fraction_inside(None, None), "measures = None"),
        (lambda: convergence_row(None), "result = None"),
    ],
)
def test_sample_helpers_raise_crosslink_errors(call, needle):
    """AttributeError, ValueError, AxisError or a silent p = 0 (NaN points) before."""
    with pytest.raises(crosslink.CrosslinkError, match=needle):
        call()


def test_fraction_inside_refuses_bad_points():
    r = propagate(SECTION, crosslink.PAPER_CASES[3], "worst-case")
    with pytest.raises(crosslink.InvalidParameterError, match="points"):
        fraction_inside(None, r.measures)
    assert fraction_inside(r.points, r.measures) == 1.0


def test_propagate_names_a_custom_case_by_its_parameters():
    r = propagate(SECTION, crosslink.Case(motion_time=3.0), "linear")
    assert r.case_name == "T=3 m_p=5 g=9.81 θf=60°"
    assert propagate(SECTION, crosslink.PAPER_CASES[2], "linear").case_name == "2"


def test_sobol_error_comes_from_independent_scramblings():
    """Issue 13: the plain bound √(trace C / N) called Sobol's MPD (4.8e-6 m at N = 4096)
    sampling noise, while 7 unscented runs give the same MPD. Its error now comes from the
    spread of 8 independently scrambled replicates (randomised QMC)."""
    section, case = crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[1]
    sobol = propagate(section, case, "sobol", 4096, seed=1)
    unscented = propagate(section, case, "unscented")
    mc = propagate(section, case, "monte-carlo", 4096, seed=1)
    assert sobol.warning == ""  # no longer called noise
    assert sobol.measures.mpd == pytest.approx(unscented.measures.mpd, rel=0.02)
    assert sobol.mpp_std_error < mc.mpp_std_error / 20
    mpps = np.array([propagate(section, case, "sobol", 512, seed=k).measures.mpp
                     for k in range(12)])  # fmt: skip
    observed = float(np.sqrt(np.sum(np.var(mpps, axis=0, ddof=1))))
    reported = propagate(section, case, "sobol", 512, seed=0).mpp_std_error
    assert 0.3 < observed / reported < 3.0


def test_sobol_needs_a_multiple_of_its_replicates():
    with pytest.raises(crosslink.InvalidParameterError, match=r"samples = 100 .*multiple of 8"):
        propagate(SECTION, crosslink.PAPER_CASES[1], "sobol", 100)
