"""Global sensitivity (Sobol' indices, Morris screening) against closed forms (issue 14)."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import gsa

PI = math.pi
# The Ishigami function, a = 7, b = 0.1, x_i ~ U(-π, π): T. Ishigami and T. Homma (1990);
# its indices in closed form (e.g. A. Saltelli et al., Global Sensitivity Analysis: The
# Primer, Wiley 2008, section 4.6): V = a²/8 + b π⁴/5 + b² π⁸/18 + 1/2.
A, B = 7.0, 0.1
V = A**2 / 8 + B * PI**4 / 5 + B**2 * PI**8 / 18 + 0.5
V1 = 0.5 * (1 + B * PI**4 / 5) ** 2
V2 = A**2 / 8
V13 = B**2 * PI**8 * (1 / 18 - 1 / 50)
ISHIGAMI_S1 = np.array([V1, V2, 0.0]) / V
ISHIGAMI_ST = np.array([V1 + V13, V2, V13]) / V


def ishigami(x: np.ndarray) -> np.ndarray:
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_the_closed_form_of_ishigami():
    assert list(ISHIGAMI_S1) == pytest.approx([0.3139, 0.4424, 0.0], abs=1e-4)
    assert list(ISHIGAMI_ST) == pytest.approx([0.5576, 0.4424, 0.2437], abs=1e-4)


def test_ishigami_matches_its_closed_form_to_the_interval():
    """Through the same code path as the arm: within its 95 % interval, as often as that says."""
    held, results = 0, []
    for seed in range(8):
        r = gsa.sobol_indices(ishigami, ["x1", "x2", "x3"], [("unif", -PI, PI)] * 3, 2**12,
                              seed=seed)["y"]  # fmt: skip
        results.append(r)
        held += int(np.sum(np.abs(r.first - ISHIGAMI_S1) <= r.first_ci))
        held += int(np.sum(np.abs(r.total - ISHIGAMI_ST) <= r.total_ci))
        # every one within two half-widths (each ~99.8 % for t with 7 degrees of freedom)
        assert np.all(np.abs(r.first - ISHIGAMI_S1) <= 2 * r.first_ci), seed
        assert np.all(np.abs(r.total - ISHIGAMI_ST) <= 2 * r.total_ci), seed
    assert held / (8 * 6) >= 0.8
    assert all(r.order == ("x1", "x2", "x3") for r in results)


# A linear response to independent normals: S_i = ST_i = a_i² σ_i² / Σ a_j² σ_j².
COEFFS = np.array([3.0, -1.0, 0.5, 0.0])
SIGMAS = np.array([1.0, 2.0, 3.0, 1.0])
LINEAR = COEFFS**2 * SIGMAS**2 / np.sum(COEFFS**2 * SIGMAS**2)


def linear(x: np.ndarray) -> np.ndarray:
    return x @ COEFFS + 10.0


NAMES = ["a", "b", "c", "d"]
NORMALS = [("norm", 1.0, s) for s in SIGMAS]


def test_a_linear_response_has_its_closed_form_indices():
    r = gsa.sobol_indices(linear, NAMES, NORMALS, 2**12, seed=3)["y"]
    assert r.first == pytest.approx(LINEAR, abs=0.01)
    assert r.total == pytest.approx(LINEAR, abs=0.01)
    assert np.all(np.abs(r.total - LINEAR) <= r.total_ci + 1e-12)
    assert r.first[3] == pytest.approx(0, abs=1e-12) and r.total[3] == 0  # d does nothing
    assert r.order[0] == "a"
    assert r.variance == pytest.approx(np.sum(COEFFS**2 * SIGMAS**2), rel=0.05)


def test_the_intervals_cover_the_truth_as_often_as_they_say():
    """95 % intervals from 8 scramblings: over seeds, most of them hold the exact index."""
    held, total = 0, 0
    for seed in range(16):
        r = gsa.sobol_indices(linear, NAMES, NORMALS, 2**8, seed=seed)["y"]
        held += int(np.sum(np.abs(r.total[:3] - LINEAR[:3]) <= r.total_ci[:3]))
        total += 3
    assert held / total >= 0.8


def test_the_summary_says_what_drives_the_output_and_what_it_cannot_rank():
    r = gsa.sobol_indices(linear, NAMES, NORMALS, 2**12, seed=3)["y"]
    assert r.summary().startswith("y: a drives the spread (total index 0.")
    close = gsa.sobol_indices(lambda x: x[:, 0] + x[:, 1], ["p", "q"],
                              [("norm", 0, 1), ("norm", 0, 1)], 2**6, seed=1)["y"]  # fmt: skip
    assert close.unranked() == [close.order]
    assert "too wide to rank" in close.summary()
    frame = r.frame()
    assert frame.columns.tolist() == ["output", "parameter", "S1", "S1_conf", "ST", "ST_conf",
                                      "N", "control_N"]  # fmt: skip
    assert set(frame["control_N"]) == {0}  # no control
    assert frame["parameter"].tolist() == NAMES


def test_the_tip_distance_of_the_hollow_trapezoid_in_case_1():
    """Issue 14: the indices converge (every half-width ≤ 0.02) at N = 2¹², with the tangent
    control (the plain estimates need 2¹⁴), and the torque drives it."""
    for seed in (2, 7):
        study = gsa.link_sobol(crosslink.PAPER_SECTIONS["hollow_trapezoid"],
                               crosslink.PAPER_CASES[1], 2**12, seed=seed)  # fmt: skip
        distance = study.indices["distance"]
        assert distance.names == ("a", "b", "h", "t", "link_length", "torque_error")
        assert max(distance.first_ci.max(), distance.total_ci.max()) <= 0.02, seed
        assert distance.order[:2] == ("torque_error", "link_length")
        assert distance.control_samples == 8 * 2**12
        assert study.runs == 2**12 * 8 + 2 * 6 + 1
    # the components are nearly linear in the parameters: S_i ≈ ST_i, Σ S_i ≈ 1
    for component in ("error_x", "error_y"):
        s = study.indices[component]
        assert s.first.sum() == pytest.approx(1.0, abs=0.05)
        assert s.first == pytest.approx(s.total, abs=0.03)
    # the torque cannot bend the link: exactly 0 on the deflection
    deflection = study.indices["deflection"]
    assert deflection.first[-1] == 0 and deflection.total[-1] == 0
    assert deflection.order[0] == "link_length"
    frame = study.frame()
    assert len(frame) == 4 * 6 and set(frame["output"]) == set(gsa.OUTPUTS)


def test_the_plain_estimates_converge_at_2_to_the_14():
    study = gsa.link_sobol(crosslink.PAPER_SECTIONS["hollow_trapezoid"],
                           crosslink.PAPER_CASES[1], 2**14, seed=2, control="none")  # fmt: skip
    distance = study.indices["distance"]
    assert max(distance.first_ci.max(), distance.total_ci.max()) <= 0.02
    assert distance.control_samples == 0 and study.runs == 2**14 * 8


@pytest.mark.slow
def test_the_tangent_control_estimates_the_plain_indices():
    """The control moves no index, only its interval: against plain estimates at 16 times N
    (independent points), every index agrees within twice the two intervals added (each is
    itself an estimate, from 8 replicates; those of the indices near 10⁻⁶ most of all)."""
    sec, case = crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1]
    tangent = gsa.link_sobol(sec, case, 2**12, seed=11)
    plain = gsa.link_sobol(sec, case, 2**16, seed=12, control="none")
    same = gsa.link_sobol(sec, case, 2**12, seed=11, control="none")  # the tangent's points
    for out in gsa.OUTPUTS:
        t, p = tangent.indices[out], plain.indices[out]
        assert np.all(np.abs(t.first - p.first) <= 2 * (t.first_ci + p.first_ci) + 1e-9), out
        assert np.all(np.abs(t.total - p.total) <= 2 * (t.total_ci + p.total_ci) + 1e-9), out
        # and narrower than the plain estimate on the same runs of the arm
        s = same.indices[out]
        assert t.first_ci.max() < s.first_ci.max() and t.total_ci.max() < s.total_ci.max(), out
    d, s = tangent.indices["distance"], same.indices["distance"]
    assert d.total_ci.max() < s.total_ci.max() / 2  # the kinked output too


def _ishigami_additive(x: np.ndarray) -> np.ndarray:
    """Ishigami without its interaction term: a control that follows it only in part."""
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2


def test_a_control_variate_keeps_ishigami_on_its_closed_form():
    """A control that misses the x1·x3 interaction (a quarter of the variance): the indices
    are still the closed form's, within their intervals, as often as those say."""
    held, total = 0, 0
    for seed in range(8):
        r = gsa.sobol_indices(ishigami, ["x1", "x2", "x3"], [("unif", -PI, PI)] * 3, 2**10,
                              seed=seed, control=_ishigami_additive)["y"]  # fmt: skip
        assert r.control_samples == 2**13
        for got, half, truth in ((r.first, r.first_ci, ISHIGAMI_S1),
                                 (r.total, r.total_ci, ISHIGAMI_ST)):  # fmt: skip
            held += int(np.sum(np.abs(got - truth) <= half))
            total += 3
            assert np.all(np.abs(got - truth) <= 2 * half + 1e-12), seed
    assert held / total >= 0.8


def test_a_useless_control_widens_the_interval_but_moves_no_index():
    """Noise unrelated to the model as the control: still the linear response's indices."""
    noise = lambda x: np.sin(37.0 * x[:, 0] * x[:, 3])  # noqa: E731
    held = 0
    for seed in range(8):
        r = gsa.sobol_indices(linear, NAMES, NORMALS, 2**8, seed=seed, control=noise)["y"]
        held += int(np.sum(np.abs(r.total[:3] - LINEAR[:3]) <= r.total_ci[:3]))
    assert held / 24 >= 0.8


@settings(max_examples=20, deadline=None)
@given(scale=st.floats(-1e3, 1e3).filter(lambda v: abs(v) > 1e-3), shift=st.floats(-1e6, 1e6))
def test_indices_do_not_see_an_affine_change_of_the_control(scale, shift):
    """S_i of a·y + b are those of y: a control c and a·c + b give the same indices."""
    one = gsa.sobol_indices(ishigami, ["x1", "x2", "x3"], [("unif", -PI, PI)] * 3, 2**6,
                            seed=3, control=_ishigami_additive)["y"]  # fmt: skip
    other = gsa.sobol_indices(ishigami, ["x1", "x2", "x3"], [("unif", -PI, PI)] * 3, 2**6,
                              seed=3, control=lambda x: scale * _ishigami_additive(x) + shift
                              )["y"]  # fmt: skip
    assert other.first == pytest.approx(one.first, abs=1e-6)
    assert other.total == pytest.approx(one.total, abs=1e-6)


def test_the_model_as_its_own_control_leaves_only_the_control_s_interval():
    """The difference is then exactly zero: the indices and intervals are the control's own
    sample's, a plain analysis at M, whose points are drawn after the model's."""
    r = gsa.sobol_indices(linear, NAMES, NORMALS, 2**6, seed=9, control=linear,
                          control_samples=2**12)["y"]  # fmt: skip
    assert r.total == pytest.approx(LINEAR, abs=0.01)  # M = 4096's accuracy, not N = 64's
    plain = gsa.sobol_indices(linear, NAMES, NORMALS, 2**6, seed=9)["y"]
    assert r.total_ci.max() < plain.total_ci.max() / 4


def test_without_gravity_nothing_bends_the_link():
    study = gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[3],
                           2**6, seed=1)  # fmt: skip
    deflection = study.indices["deflection"]
    assert deflection.variance == 0 and not np.any(deflection.total)
    assert "constant over the sample" in study.summary()


def test_an_e_band_makes_e_a_parameter_of_the_deflection():
    tolerances = crosslink.Tolerances(youngs_modulus=crosslink.Band(-0.05, 0.05))
    study = gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[1],
                           2**10, seed=4, elastic=True, tolerances=tolerances)  # fmt: skip
    deflection = study.indices["deflection"]
    assert "youngs_modulus" in deflection.names
    assert deflection.order[0] == "youngs_modulus"  # ±5 % E against ±0.1 % dimensions


def test_morris_ranks_a_linear_response_by_its_effects():
    bounds = [(0.0, 1.0), (0.0, 2.0), (0.0, 3.0), (0.0, 1.0)]
    m = gsa.morris_screening(linear, NAMES, bounds, trajectories=10, seed=5)["y"]
    # each elementary effect of a linear response is a_i (high − low), exactly
    widths = np.array([hi - lo for lo, hi in bounds])
    assert m.mu_star == pytest.approx(np.abs(COEFFS) * widths, rel=1e-9, abs=1e-12)
    assert m.sigma == pytest.approx(0.0, abs=1e-9)
    assert m.order[0] == "a"
    screened = gsa.link_morris(crosslink.PAPER_SECTIONS["hollow_trapezoid"],
                               crosslink.PAPER_CASES[1], trajectories=10, seed=6)  # fmt: skip
    assert set(screened["error_x"].order[:2]) == {"torque_error", "link_length"}
    assert screened["distance"].frame()["r"].tolist() == [10] * 6


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 100), "samples = 100 is invalid: "
         "must be a power of two from 16"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 8), "samples = 8 is invalid"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, True), "samples = True is invalid"),
        (lambda: gsa.sobol_indices(linear, ["a", "a"], NORMALS[:2], 64), "names = ('a', 'a')"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS[:3], 64), "dists = '3 for 4 names'"),
        (lambda: gsa.sobol_indices(linear, NAMES, [("beta", 1, 2)] * 4, 64), "kind = 'beta'"),
        (lambda: gsa.sobol_indices(linear, NAMES, [("norm", 1, 0)] * 4, 64),
         "dists['a'] = ('norm', 1, 0) is invalid: must be finite, with σ > 0"),
        (lambda: gsa.sobol_indices(linear, NAMES, [("unif", 1)] * 4, 64), "dists['a'] = "),
        (lambda: gsa.sobol_indices(lambda x: x[:5], NAMES, NORMALS, 64),
         "model = 'outputs of shape (5, 4) for 48 runs (scrambling 1 of 8, 48 runs each)'"),
        (lambda: gsa.sobol_indices(lambda x: np.full(len(x), np.nan), NAMES, NORMALS, 64),
         "model = '48 runs with non-finite outputs (scrambling 1 of 8, 48 runs each)'"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, seed=-1), "seed = -1"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control=3), "control = 3 is "
         "invalid: must be a callable like model, or None"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control_samples=512),
         "control_samples = 512 is invalid: must be None without a control"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control=linear,
                                   control_samples=32),
         "control_samples = 32 is invalid: must be a power of two from N = 64 to 524,288"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control=linear,
                                   control_samples=100), "control_samples = 100 is invalid"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control=linear,
                                   control_samples=2**20), "control_samples = 1048576"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64, control=lambda x: x[:5]),
         "control = 'outputs of shape (5, 4) for 48 runs (scrambling 1 of 8)'"),
        (lambda: gsa.sobol_indices(linear, NAMES, NORMALS, 64,
                                   control=lambda x: np.where(len(x) > 48, np.nan, x[:, 0])),
         "control = '384 runs with non-finite outputs (its own sample, scrambling 1 of 8)'"),
        (lambda: gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"],
                                crosslink.PAPER_CASES[1], 64, control="linear"),
         "control = 'linear' is invalid: must be one of tangent, none"),
        (lambda: gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"],
                                crosslink.PAPER_CASES[1], 64, control="none",
                                control_samples=512),
         "control_samples = 512 is invalid: must be None with control = 'none'"),
        (lambda: gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"],
                                crosslink.PAPER_CASES[1], 64, control_samples=48),
         "control_samples = 48 is invalid: must be a power of two from N = 64"),
        (lambda: gsa.morris_screening(linear, NAMES, [(0, 1)] * 4, trajectories=1),
         "trajectories = 1 is invalid"),
        (lambda: gsa.link_sobol(crosslink.PAPER_SECTIONS["solid_circle"],
                                crosslink.PAPER_CASES[1], 64,
                                tolerances=crosslink.Tolerances(crosslink.Band(0, 0))),
         "zero-width bands for r"),
    ],
)  # fmt: skip
def test_bad_input_is_named(call, expected):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        call()
    assert expected in str(err.value)


# -- crosslink sobol ------------------------------------------------------------------------
def test_the_sobol_command_writes_the_api_s_indices(tmp_path, capsys):
    """One row per section × case × output × parameter, the numbers link_sobol gives."""
    from crosslink.cli import _row_seed, main
    from crosslink.presets import example_section

    out = tmp_path / "sobol.csv"
    args = ["sobol", "--sections", "hollow_trapezoid", "solid_circle", "--cases", "1", "3",
            "--samples", "64", "--seed", "5", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    said = capsys.readouterr().out
    assert "torque_error drives the spread" in said and "wrote 72 rows" in said
    frame = pd.read_csv(out, dtype={"case": str})
    assert list(frame.columns) == ["section", "case", "output", "parameter", "S1", "S1_conf",
                                   "ST", "ST_conf", "N", "control_N", "runs"]  # fmt: skip
    assert set(frame["control_N"]) == {8 * 64}  # the tangent control by default, M = 8 N
    # hollow trapezoid: a, b, h, t, length, torque (6); solid circle: r, length, torque (3)
    assert len(frame) == 2 * 4 * (6 + 3)
    for (name, case), rows in frame.groupby(["section", "case"], sort=False):
        section, paper_case = example_section(name), crosslink.PAPER_CASES[int(case)]
        rng = _row_seed(5, name, case, "sobol")
        expected = gsa.link_sobol(section, paper_case, 64, rng, name=name).frame()
        assert rows["ST"].to_numpy() == pytest.approx(expected["ST"].to_numpy(), rel=1e-12)
        assert rows["S1"].to_numpy() == pytest.approx(expected["S1"].to_numpy(), rel=1e-12)
        d = rows["parameter"].nunique()
        assert set(rows["runs"]) == {64 * (d + 2) + 2 * d + 1}  # and the tangent's slopes
    # a row's numbers do not depend on which other sections are on the command line
    alone = tmp_path / "alone.csv"
    assert main(["sobol", "--sections", "solid_circle", "--cases", "3", "--samples", "64",
                 "--seed", "5", "--out", str(alone)]) == 0  # fmt: skip
    mine = frame[(frame["section"] == "solid_circle") & (frame["case"] == "3")]
    assert pd.read_csv(alone)["ST"].to_numpy() == pytest.approx(mine["ST"].to_numpy(), rel=1e-15)


def test_the_sobol_command_screens_with_morris(capsys):
    from crosslink.cli import main

    assert main(["sobol", "--sections", "solid_circle", "--cases", "1", "--morris", "4",
                 "--seed", "1", "--out", "-"]) == 0  # fmt: skip
    text = capsys.readouterr().out
    frame = pd.read_csv(io.StringIO(text))
    assert list(frame.columns) == ["section", "case", "output", "parameter", "mu_star",
                                   "mu_star_conf", "sigma", "r"]  # fmt: skip
    assert len(frame) == 4 * 3 and set(frame["r"]) == {4}
    assert not text.startswith("solid_circle, case")  # only the CSV on stdout with --out -


def test_the_sobol_command_runs_a_design_file(tmp_path):
    from crosslink.cli import main

    out = tmp_path / "d.csv"
    design = str(Path(__file__).parents[1] / "examples" / "aluminium_arm.toml")
    assert main(["sobol", "--design", design, "--samples", "16", "--seed", "0",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert set(frame["section"]) == {"tube_60x40", "round_tube"} and set(frame["case"]) == {"pick"}


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--samples", "1000"], "--samples = 1000 is invalid: must be a power of two from 16"),
        (["--samples", "8"], "--samples = 8 is invalid"),
        (["--morris", "1"], "--morris = 1 is invalid: must be an integer from 2 to 1000"),
        (["--morris", "4", "--samples", "64"], "--samples = 64 is invalid: must be left out "
                                                "with --morris"),
        (["--method", "sobol"], "must be used with `study` only"),
        (["--dim-tol", "0"], "zero-width bands for r"),
        (["--seed", "-1"], "seed = -1 is invalid"),
        (["--control-samples", "100"], "--control-samples = 100 is invalid: must be a power of "
                                       "two from N = 4,096 to 524,288"),
        (["--control", "none", "--control-samples", "8192"], "--control-samples = 8192 is "
         "invalid: must be left out with --control none"),
        (["--morris", "4", "--control", "none"], "--control = 'none' is invalid: must be left "
                                                 "out with --morris"),
        (["--morris", "4", "--control-samples", "8192"], "--control-samples = 8192 is invalid: "
                                                         "must be left out with --morris"),
        (["--design", "examples/two_link_arm.toml", "--sections", "solid_circle"],
         "must be left out with --design"),
    ],
)  # fmt: skip
def test_bad_sobol_input_exits_2_with_one_line(args, needle, capsys):
    from crosslink.cli import main

    assert main(["sobol", "--sections", "solid_circle", "--cases", "1", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_morris_screens_the_band_not_the_worst_case_corners():
    """Regression: the screening's ranges followed --worst-case-level (μ ± kσ), not the band."""
    sec, case = crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[1]
    wide = gsa.link_morris(sec, case, 4, seed=1)["distance"].mu_star
    narrow = gsa.link_morris(sec, case, 4, seed=1, tolerances=crosslink.Tolerances(
        worst_case_level=1.0))["distance"].mu_star  # fmt: skip
    assert narrow == pytest.approx(wide, rel=1e-12)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["sobol", "--epsilon", "0.1"], "--epsilon = 0.1 is invalid: must be left out with sobol"),
        (["sobol", "--design", "examples/aluminium_arm.toml", "--youngs-tol", "0.05"],
         "--youngs-tol = 0.05 is invalid: must be left out with --design"),
    ],
)  # fmt: skip
def test_options_sobol_would_ignore_are_refused(args, needle, capsys):
    from crosslink.cli import main

    assert main(args) == 2
    assert needle in capsys.readouterr().err


def _linear(x):
    return x[:, 0] + x[:, 1]


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: gsa.sobol_indices(_linear, "ab", [("norm", 0, 1)] * 2, 64), "names = 'ab'"),
        (lambda: gsa.sobol_indices(_linear, ["a", "b"], None, 64), "dists = None"),
        (lambda: gsa.sobol_indices(42, ["a", "b"], [("norm", 0, 1)] * 2, 64), "model = 42"),
        (lambda: gsa.sobol_indices(lambda x: np.full(len(x), "x"), ["a", "b"],
                                   [("norm", 0, 1)] * 2, 64), "outputs that are not numbers"),
        (lambda: gsa.sobol_indices(_linear, ["a", "b"], [("norm", 0, 1)] * 2, 64,
                                   outputs=["y", "y"]), "outputs = ['y', 'y']"),
        (lambda: gsa.morris_screening(_linear, ["a", "b"], [(0, 1, 2), (0, 1)]), "bounds = "),
        (lambda: gsa.morris_screening(_linear, ["a", "b"], None), "bounds = None"),
        (lambda: gsa.morris_screening(_linear, ["a", "b"], [(0, 1)] * 2, levels=1),
         "levels = 1 is invalid: must be an even integer"),
        (lambda: gsa.morris_screening(_linear, ["a", "b"], [(0, 1)] * 2, levels="a"),
         "levels = 'a'"),
    ],
)  # fmt: skip
def test_malformed_api_arguments_are_named(call, needle):
    """Regression: these raised numpy's or Python's own TypeError/ValueError."""
    with pytest.raises(crosslink.InvalidParameterError) as info:
        call()
    assert needle in str(info.value)


def test_a_control_of_the_wrong_shape_is_said_before_the_model_runs():
    """Review finding: a bad control was found only after all the model's runs (which may
    be on a cluster)."""
    calls = []

    def model(x):
        calls.append(len(x))
        return linear(x)

    with pytest.raises(crosslink.InvalidParameterError, match="control = 'outputs of shape"):
        gsa.sobol_indices(model, NAMES, NORMALS, 64, seed=1, control=lambda x: x[:3])
    assert calls == []
