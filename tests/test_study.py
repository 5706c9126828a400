"""The public study API: options, bands, results, tables and validity warnings."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink.uncertainty import worst_case_levels

STUDY_COLUMNS = [
    "section", "case", "n_parameters", "n_runs", "mpp_x", "mpp_y", "dx", "dy", "mpd",
    "cov_xx", "cov_xy", "cov_yy", "semi_major", "semi_minor", "area", "TI", "K", "L", "warning",
]  # fmt: skip


def test_table_has_one_row_per_section_and_case(paper_study):
    df = paper_study.to_dataframe()
    assert len(df) == 24
    assert set(STUDY_COLUMNS) <= set(df.columns)
    assert df[STUDY_COLUMNS[:-1]].notna().all().all()
    assert list(df["section"].unique()) == list(crosslink.PAPER_SECTIONS)
    assert list(df["case"].unique()) == ["1", "2", "3", "4"]


def test_runs_table_holds_every_run(paper_study):
    runs = paper_study.runs_dataframe()
    assert len(runs) == 4 * (8 + 16 + 16 + 32 + 32 + 64)
    r = paper_study.get("hollow_trapezoid", 1)
    sub = runs[(runs["section"] == "hollow_trapezoid") & (runs["case"] == "1")]
    np.testing.assert_array_equal(sub[["end_x", "end_y"]].to_numpy(), r.end_positions)
    np.testing.assert_array_equal(sub[["a", "b", "h", "t"]].to_numpy(), r.parameter_values[:, :4])
    assert sub["run"].tolist() == list(range(1, 65))
    circle = runs[runs["section"] == "solid_circle"]
    assert circle["a"].isna().all() and circle["r"].notna().all()


def test_mpp_and_positions_are_consistent(paper_study):
    for r in paper_study.results:
        assert r.measures.mpp == pytest.approx(tuple(r.end_positions.mean(axis=0)), rel=1e-14)
        lengths = r.parameter_values[:, r.parameter_names.index("link_length")]
        np.testing.assert_allclose(np.hypot(*r.end_positions.T), lengths, rtol=1e-14)


def test_sensitivity_table(paper_study):
    sens = paper_study.sensitivity_dataframe()
    assert len(sens) == 12  # six sections x two payloads (5 kg, 0 kg)
    assert list(sens.columns[:5]) == ["section", "payload_mass", "TI", "K", "eigenvalue_sum"]
    assert sens.columns[-1] == "L"
    row = sens[(sens["section"] == "hollow_circle") & (sens["payload_mass"] == 5.0)].iloc[0]
    assert math.isnan(row["c_a"]) and row["c_t"] > 0


def test_results_are_read_only(paper_study):
    r = paper_study.results[0]
    with pytest.raises(ValueError, match="read-only"):
        r.end_positions[0, 0] = 0.0


def test_options_cases_and_tolerances_hash_as_values():
    a = crosslink.StudyOptions(link_length=0.6)
    b = crosslink.StudyOptions(link_length=0.6)
    assert a == b and hash(a) == hash(b)
    assert a != crosslink.StudyOptions(link_length=0.6, covariance="population")
    assert hash(crosslink.Case(0.5, 5, 9.81)) == hash(crosslink.Case(0.5, 5.0, 9.81))
    t = crosslink.Tolerances(torque=crosslink.Band(0, 0.002))
    assert {t, crosslink.Tolerances(torque=crosslink.Band(0.0, 0.002))} == {t}
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.link_length = 1.0  # type: ignore[misc]


def test_overrides_replace_options():
    r = crosslink.run_study(["solid_circle"], [3], link_length=0.8, density=2700.0)
    assert r.options.link_length == 0.8 and r.options.density == 2700.0
    assert r.results[0].target == pytest.approx((0.8 * 0.5, 0.8 * math.sqrt(3) / 2))


def test_sections_and_cases_in_every_accepted_form():
    custom = {"thin tube": crosslink.HollowCircle(0.018, 0.002)}
    r = crosslink.run_study(custom, crosslink.Case(1.0, 1.0, 0.0))
    assert r.section_names == ("thin tube",) and r.case_names == ("T=1 m_p=1 g=0 θf=60°",)
    r = crosslink.run_study(crosslink.SolidCircle(0.02), {"slow": crosslink.Case(3.0, 0, 0)})
    assert r.section_names == ("solid_circle",) and r.case_names == ("slow",)
    r = crosslink.run_study("solid_circle", "2")
    assert r.get("solid_circle", 2).case == crosslink.PAPER_CASES[2]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"sections": ["ellipse"]}, r"section = 'ellipse'"),
        ({"sections": []}, "at least one section"),
        ({"sections": ["solid_circle", "solid_circle"]}, "listed once"),
        ({"sections": [42]}, "a Section"),
        ({"sections": 42}, "section names"),
        ({"cases": [5]}, "case = 5"),
        ({"cases": [True]}, "case = True"),
        ({"cases": [1, 1]}, "each case listed once. Case '1' is listed 2 times"),
        ({"cases": 1.5}, "case numbers"),
        ({"link_length": 0}, "link_length = 0"),
        ({"link_length": -0.5}, "link_length"),
        ({"link_length": math.nan}, "link_length = nan"),
        ({"link_length": 1e6}, "<= 100 m"),
        ({"density": math.inf}, "density = inf"),
        ({"torque_error": "absolute"}, "relative, peak"),
        ({"covariance": "unbiased"}, "sample, population"),
        ({"in_plane_axis": "diagonal"}, "height, width"),
        ({"ellipse_scale": -3}, "ellipse_scale"),
        ({"include_length_sensitivity": "yes"}, "True or False"),
        ({"tolerances": 0.001}, "a Tolerances"),
        ({"solver": "DOP853"}, "a SolverOptions"),
        ({"colour": "red"}, "colour = 'red' is invalid: must be one of the options"),
        ({"options": {"link_length": 1}}, "a StudyOptions"),
    ],
)
def test_bad_study_input_raises_a_clear_error(kwargs, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        crosslink.run_study(**kwargs)


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: crosslink.Band(-1.0, 0.001), r"band\.lower = -1"),
        (lambda: crosslink.Band(-0.001, 1.5), r"band\.upper = 1\.5"),
        (lambda: crosslink.Band(0.002, 0.001), r">= the lower deviation"),
        (lambda: crosslink.Band.symmetric(1.0), r"tolerance = 1 is invalid"),
        (lambda: crosslink.Band.symmetric(-0.01), r"tolerance"),
        (lambda: crosslink.Tolerances(sigma_level=0), r"sigma_level = 0"),
        (lambda: crosslink.Tolerances(dimension=(0.1, 0.1)), r"tolerances\.dimension"),
        (
            lambda: crosslink.Tolerances(dimension=crosslink.Band(-0.5, 0.5), worst_case_level=9),
            r"worst_case_level = 9 .*corners stay within",
        ),
        (lambda: crosslink.Case(motion_time=0), r"motion_time = 0"),
        (lambda: crosslink.Case(motion_time=-1), r"motion_time = -1"),
        (lambda: crosslink.Case(payload_mass=-1), r"payload_mass"),
        (lambda: crosslink.Case(gravity=math.nan), r"gravity = nan"),
        (lambda: crosslink.Case(theta_final=10.0), r"theta_final"),
        (lambda: crosslink.SolverOptions(method="Euler"), r"solver\.method"),
        (lambda: crosslink.SolverOptions(rtol=0), r"solver\.rtol"),
        (lambda: worst_case_levels(0), r"n_parameters = 0"),
        (lambda: worst_case_levels(17), r"n_parameters = 17"),
    ],
)
def test_bad_parameters_raise_a_clear_error(factory, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        factory()


def test_get_unknown_pair(paper_study):
    with pytest.raises(crosslink.InvalidParameterError, match="a pair from sections"):
        paper_study.get("solid_circle", 7)


# -- tolerance conventions ---------------------------------------------------------------


def test_corners_sit_at_the_band_edges_by_default():
    r = crosslink.run_study(["solid_circle"], [3]).results[0]
    radius = r.parameter_values[:, 0]
    assert set(np.round(radius / 0.02 - 1, 12)) == {-0.001, 0.001}
    assert set(np.round(r.parameter_values[:, 2], 12)) == {-0.002, 0.002}


def test_asymmetric_bands_shift_the_corners():
    tol = crosslink.Tolerances(torque=crosslink.Band(0.0, 0.002))
    r = crosslink.run_study(["solid_circle"], [3], tolerances=tol).results[0]
    assert set(np.round(r.parameter_values[:, 2], 12)) == {0.0, 0.002}


def test_sigma_level_and_worst_case_level():
    """Tolerance = 2σ with corners at 3σ: corners at 1.5 x the band's half-width."""
    tol = crosslink.Tolerances(sigma_level=2.0)
    assert tol.sigma(crosslink.Band(-0.001, 0.001)) == pytest.approx(0.0005)
    assert tol.corner_fractions(crosslink.Band(-0.001, 0.001)) == pytest.approx((-0.0015, 0.0015))
    r = crosslink.run_study(["solid_circle"], [3], tolerances=tol).results[0]
    assert set(np.round(r.parameter_values[:, 2], 12)) == {-0.003, 0.003}


def test_worst_case_levels_enumerate_every_corner():
    levels = worst_case_levels(3)
    assert levels.shape == (8, 3)
    assert {tuple(row) for row in levels} == {
        (a, b, c) for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)
    }


def test_zero_tolerances_give_a_point():
    zero = crosslink.Band(0.0, 0.0)
    tol = crosslink.Tolerances(dimension=zero, length=zero, torque=zero)
    r = crosslink.run_study(["solid_rectangle"], [1], tolerances=tol).results[0]
    # identical runs differ only by round-off (numpy's SIMD cos is not bitwise uniform)
    assert r.measures.area < 1e-25 and r.measures.mpd < 1e-9
    assert r.validity.nonlinearity == 0.0 and r.validity.warning == ""


def test_population_covariance_is_n_minus_1_over_n_of_the_sample_one():
    s = crosslink.run_study(["hollow_circle"], [1]).results[0].measures
    p = crosslink.run_study(["hollow_circle"], [1], covariance="population").results[0].measures
    n = s.n_points
    assert np.array(p.covariance) == pytest.approx(np.array(s.covariance) * (n - 1) / n)
    assert p.area == pytest.approx(s.area * (n - 1) / n)


def test_peak_torque_model_differs_from_the_relative_one():
    rel = crosslink.run_study(["solid_circle"], [1]).results[0]
    peak = crosslink.run_study(["solid_circle"], [1], torque_error="peak").results[0]
    assert peak.torque_peak > 0
    assert rel.torque_peak is None  # not needed by the relative model
    assert peak.measures.semi_major != pytest.approx(rel.measures.semi_major, rel=1e-3)


def test_in_plane_axis_matters_only_for_non_circular_sections():
    h = crosslink.run_study(["solid_circle", "hollow_rectangle"], [3])
    w = crosslink.run_study(["solid_circle", "hollow_rectangle"], [3], in_plane_axis="width")
    assert w.get("solid_circle", 3).measures.mpd == h.get("solid_circle", 3).measures.mpd
    assert w.get("hollow_rectangle", 3).measures.mpd != h.get("hollow_rectangle", 3).measures.mpd


# -- validity ----------------------------------------------------------------------------


def test_case_two_carries_the_validity_warning(paper_study):
    for r in paper_study.results:
        if r.case_name == "2":
            assert "ellipse" in r.validity.warning and r.validity.nonlinearity > 0.1
            assert r.validity.end_angle_spread > 1.0  # radians
        else:
            assert r.validity.warning == "" and r.validity.nonlinearity < 1e-3


def test_worst_case_ellipse_encloses_its_runs(paper_study):
    for r in paper_study.results:
        if r.case_name != "2":
            assert r.measures.encloses_all
            assert r.measures.max_mahalanobis < r.measures.scale


# -- properties --------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.1, 2.0),
    st.floats(0.2, 5.0),
    st.floats(0.0, 20.0),
    st.floats(1e-4, 0.01),
    st.floats(1e-4, 0.01),
    st.booleans(),
)
def test_no_gravity_studies_are_symmetric_and_finite(length, time_, payload, dim_tol, tq, peak):
    """Without gravity the response is smooth: finite measures, no warning, tiny nominal error."""
    tol = crosslink.Tolerances(
        dimension=crosslink.Band.symmetric(dim_tol), torque=crosslink.Band.symmetric(tq)
    )
    case = crosslink.Case(time_, payload, 0.0)
    r = crosslink.run_study(
        ["solid_trapezoid"], case, link_length=length, tolerances=tol,
        torque_error="peak" if peak else "relative",
    ).results[0]  # fmt: skip
    row = r.row()
    assert all(math.isfinite(v) for k, v in row.items() if isinstance(v, float))
    assert r.nominal_error < 1e-11
    assert r.validity.warning == ""


@pytest.mark.parametrize("case_id", [1, 3])
def test_mpd_is_second_order_in_the_tolerances(case_id):
    """Halving every band quarters the MPD (first-order terms cancel over the corners)."""

    def mpd(k):
        tol = crosslink.Tolerances(
            dimension=crosslink.Band.symmetric(0.001 * k),
            length=crosslink.Band.symmetric(0.001 * k),
            torque=crosslink.Band.symmetric(0.002 * k),
        )
        return crosslink.run_study(["hollow_rectangle"], [case_id], tolerances=tol).results[0]

    full, half = mpd(1.0), mpd(0.5)
    assert half.measures.mpd / full.measures.mpd == pytest.approx(0.25, rel=0.01)
    # ... while the ellipse's semi-axes are first order
    assert half.measures.semi_major / full.measures.semi_major == pytest.approx(0.5, rel=0.01)


def test_more_bad_parameters():
    with pytest.raises(crosslink.InvalidParameterError, match=r"cases\['x'\] = 3"):
        crosslink.run_study(cases={"x": 3})
    with pytest.raises(crosslink.InvalidParameterError, match="nonlinearity_limit"):
        crosslink.StudyOptions(nonlinearity_limit=2.0)
    with pytest.raises(crosslink.InvalidParameterError, match=r"solver\.atol"):
        crosslink.SolverOptions(atol=-1.0)
    with pytest.raises(crosslink.InvalidParameterError, match=r"solver\.time_limit"):
        crosslink.SolverOptions(time_limit=0.0)
    with pytest.raises(crosslink.InvalidParameterError, match="n_points"):
        crosslink.run_history(crosslink.SolidCircle(0.02), crosslink.PAPER_CASES[1], n_points=1)


def test_a_computation_past_its_time_limit_is_stopped_with_a_clear_error():
    solver = crosslink.SolverOptions(time_limit=1e-6)
    with pytest.raises(crosslink.ComputationTimeout, match=r"time limit of 1e-06 s"):
        crosslink.run_study(["solid_circle"], [2], solver=solver)


def test_run_history_matches_the_study_end_angles():
    case = crosslink.PAPER_CASES[1]
    section = crosslink.PAPER_SECTIONS["hollow_circle"]
    history = crosslink.run_history(section, case, n_points=11)
    r = crosslink.run_study({"hollow_circle": section}, [1]).results[0]
    np.testing.assert_allclose(history.run_angles[:, -1], r.end_angles, atol=1e-9)
    np.testing.assert_allclose(history.position[-1], case.theta_final, rtol=1e-14)
    assert history.times[-1] == pytest.approx(case.motion_time)


# -- API hygiene (issue 10, item 7) ----------------------------------------------------------
def test_a_custom_case_never_takes_a_paper_case_number():
    """`cases=[1, Case(motion_time=3)]` labelled the custom case "2", the paper's T = 2 s."""
    r = crosslink.run_study(["solid_circle"], [1, crosslink.Case(motion_time=3.0)])
    assert r.case_names == ("1", "T=3 m_p=5 g=9.81 θf=60°")
    named = crosslink.run_study(["solid_circle"], [crosslink.Case(name="fast"), 1])
    assert named.case_names == ("fast", "1")


def test_a_case_equal_to_a_paper_case_takes_its_number_and_is_not_listed_twice():
    r = crosslink.run_study(["solid_circle"], [crosslink.Case(), 3])
    assert r.case_names == ("1", "3")
    with pytest.raises(crosslink.InvalidParameterError, match="Case '1' is listed 2 times"):
        crosslink.run_study(["solid_circle"], [crosslink.Case(), 1])


def test_a_case_name_is_not_part_of_its_identity():
    assert crosslink.Case(name="fast") == crosslink.PAPER_CASES[1]
    assert hash(crosslink.Case(name="fast")) == hash(crosslink.PAPER_CASES[1])
    with pytest.raises(crosslink.InvalidParameterError, match="name = 3"):
        crosslink.Case(name=3)
    with pytest.raises(crosslink.InvalidParameterError, match="at most 100 characters"):
        crosslink.Case(name="x" * 101)


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: crosslink.solve_equal_area(None, 1e-3, "r"), "section = None"),
        (lambda: crosslink.solve_equal_area(crosslink.SolidCircle(0.02), 1e-3, ["r"]), "free"),
        (lambda: crosslink.inertia_sensitivity(None, 0.5, 7850, 5), "section = None"),
        (lambda: crosslink.inertia_sensitivity(crosslink.SolidCircle(0.02), {}, 7850, 5),
         "link_length"),
        (lambda: crosslink.inertia_sensitivity(crosslink.SolidCircle(0.02), 0.5, 7850, -1),
         "payload_mass"),
        (lambda: crosslink.ellipse_measures("x", (0, 0)), "points"),
        (lambda: crosslink.ellipse_outline(None), "measures = None"),
    ],
)  # fmt: skip
def test_public_functions_raise_crosslink_errors_for_bad_arguments(call, needle):
    with pytest.raises(crosslink.CrosslinkError, match=needle):
        call()


def test_one_warning_for_several_sections():
    from crosslink.study import combined_warning

    assert combined_warning(crosslink.run_study(None, [1]).results) == ""
    [one] = crosslink.run_study(["hollow_circle"], [2]).results
    assert combined_warning([one]) == one.validity.warning != ""
    both = crosslink.run_study(["hollow_circle", "solid_circle"], [2]).results
    text = combined_warning(both)
    assert text.startswith("The end positions of each of these 2 sections do not spread")
    assert "gravity makes it unstable" in text


def test_a_vanishing_motion_time_is_refused_not_divided_by():
    """Regression (a fuzz test): T = 6e-242 s passed the check, T² was 0 and the beam
    measures divided 0 by 0 (ZeroDivisionError, a traceback)."""
    with pytest.raises(
        crosslink.InvalidParameterError, match=r"motion_time = 6\.18471e-242 .*>= 1e-06 s"
    ):
        crosslink.Case(motion_time=6.1847067586715225e-242, payload_mass=0.0, gravity=0.0,
                       theta_final=0.0)  # fmt: skip
    assert crosslink.run_study(["solid_circle"], {"short": crosslink.Case(motion_time=1e-6)})


@pytest.mark.parametrize(("field", "value"), [("link_length", 2.9716848835969812e-257),
                                              ("density", 1e-300)])  # fmt: skip
def test_a_vanishing_link_or_density_is_refused_not_divided_by(field, value):
    """Regression (a fuzz test): l = 3e-257 m passed, l⁴ was 0 in the beam measures."""
    with pytest.raises(crosslink.InvalidParameterError, match=rf"{field} = .* is invalid: must"):
        crosslink.StudyOptions(**{field: value})
    smallest = {"link_length": 1e-6, "density": 1e-3}[field]
    assert crosslink.run_study(["solid_circle"], [3], **{field: smallest})
