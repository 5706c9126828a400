"""The link as a beam: closed forms, an independent finite-element beam, inverse dynamics."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import beam
from crosslink.arm import gravity_coefficient, joint_inertia
from crosslink.dynamics import nominal_torque
from crosslink.materials import NAMED_MATERIALS, Material, material
from crosslink.sections import Angle, IBeam, in_plane_moments

CLOSED = 1e-12  # a closed form against the same closed form written otherwise
FE_REL = 1e-7  # Hermite beams: exact at the nodes in statics (40 elements); in frequency
# 40 elements converge to ~4e-9 (the eigenvalue is taken in flexibility form, see fe_beam)
BLEVINS_REL = 2e-5  # Blevins's table gives λ to 5-6 figures

EI, LINE, L = 2.5e4, 9.87, 0.5  # a steel solid circle of r = 20 mm, 0.5 m long


def fe_beam(stiffness, line_mass, length, tip_mass, tip_force, line_load, elements=40):
    """(tip deflection, first frequency [Hz]) of a clamped-free Euler-Bernoulli beam by FE.

    Hermite cubic elements with consistent mass, a point mass and a point force at the tip,
    a uniform load per length: written here from the textbook element matrices, sharing no
    code with crosslink.beam.
    """
    h = length / elements
    hh = h * h
    k = stiffness / h**3 * np.array([
        [12, 6 * h, -12, 6 * h],
        [6 * h, 4 * hh, -6 * h, 2 * hh],
        [-12, -6 * h, 12, -6 * h],
        [6 * h, 2 * hh, -6 * h, 4 * hh],
    ])  # fmt: skip
    m = line_mass * h / 420 * np.array([
        [156, 22 * h, 54, -13 * h],
        [22 * h, 4 * hh, 13 * h, -3 * hh],
        [54, 13 * h, 156, -22 * h],
        [-13 * h, -3 * hh, -22 * h, 4 * hh],
    ])  # fmt: skip
    f = line_load * np.array([h / 2, h * h / 12, h / 2, -h * h / 12])
    n = 2 * (elements + 1)
    K, M, F = np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    for e in range(elements):
        idx = slice(2 * e, 2 * e + 4)
        K[idx, idx] += k
        M[idx, idx] += m
        F[idx] += f
    M[-2, -2] += tip_mass
    F[-2] += tip_force
    free = slice(2, n)  # clamped at the root: no deflection, no slope
    u = np.linalg.solve(K[free, free], F[free])
    # The first mode as the largest eigenvalue 1/ω² of M x = (1/ω²) K x: the smallest one of
    # K x = ω² M x lost up to 4e-7 to round-off with a 200 kg tip mass, by how the machine's
    # LAPACK rounds (it passed on one CPU, failed on another); the largest is well conditioned.
    size = n - 2
    flexibility = scipy.linalg.eigh(M[free, free], K[free, free], eigvals_only=True,
                                    subset_by_index=[size - 1, size - 1])[0]  # fmt: skip
    return u[-2], math.sqrt(1.0 / flexibility) / (2 * math.pi)


# -- deflection ---------------------------------------------------------------------------


def test_tip_deflection_closed_forms():
    p, w = 5.0 * 9.81, LINE * 9.81
    assert beam.tip_deflection(EI, L, 0.0, 5.0, 9.81) == pytest.approx(
        p * L**3 / (3 * EI), rel=CLOSED
    )
    assert beam.tip_deflection(EI, L, LINE, 0.0, 9.81) == pytest.approx(
        w * L**4 / (8 * EI), rel=CLOSED
    )
    both = beam.tip_deflection(EI, L, LINE, 5.0, 9.81)
    assert beam.tip_deflection(EI, L, LINE, 5.0, 9.81, math.pi / 3) == pytest.approx(
        both / 2, rel=CLOSED
    )
    assert beam.tip_deflection(EI, L, LINE, 5.0, 0.0) == 0.0


def test_tip_deflection_matches_a_finite_element_beam():
    ours = beam.tip_deflection(EI, L, LINE, 5.0, 9.81)
    fe, _ = fe_beam(EI, LINE, L, 5.0, 5.0 * 9.81, LINE * 9.81)
    assert fe == pytest.approx(ours, rel=FE_REL)


# -- frequency ----------------------------------------------------------------------------


def test_first_frequency_without_tip_mass_is_the_cantilever_root():
    f = beam.first_frequency(EI, LINE, L, 0.0)
    assert f == pytest.approx(
        1.8751040687**2 * math.sqrt(EI / (LINE * L**4)) / (2 * math.pi), rel=1e-10
    )
    # continuous as the tip mass vanishes (the root finder, not the shortcut)
    assert beam.first_frequency(EI, LINE, L, 1e-12) == pytest.approx(f, rel=1e-9)


def test_a_heavy_tip_gives_the_spring_mass_frequency():
    heavy = 1e4 * LINE * L
    spring = math.sqrt(3 * EI / (heavy * L**3)) / (2 * math.pi)
    assert beam.first_frequency(EI, LINE, L, heavy) == pytest.approx(spring, rel=1e-4)


@pytest.mark.parametrize(("mu", "lam"), [(1.0, 1.24792), (2.0, 1.07620)])
def test_frequency_equation_roots_match_blevins(mu, lam):
    """Blevins, Formulas for Natural Frequency and Mode Shape, table 8-8 (first mode)."""
    f = beam.first_frequency(EI, LINE, L, mu * LINE * L)
    assert f == pytest.approx(lam**2 * math.sqrt(EI / (LINE * L**4)) / (2 * math.pi),
                              rel=2 * BLEVINS_REL)  # fmt: skip


@pytest.mark.parametrize("tip_mass", [0.0, 0.3, 0.5 * LINE * L, 5.0, 200.0])
def test_first_frequency_matches_a_finite_element_beam(tip_mass):
    _, fe = fe_beam(EI, LINE, L, tip_mass, 0.0, 0.0)
    assert fe == pytest.approx(beam.first_frequency(EI, LINE, L, tip_mass), rel=FE_REL)


# -- the root moment is the joint torque ---------------------------------------------------


@pytest.mark.parametrize("case_id", [1, 2, 3, 4])
@pytest.mark.parametrize("axis", ["height", "width"])
def test_root_moment_equals_the_inverse_dynamics_torque_at_every_instant(case_id, axis):
    case = crosslink.PAPER_CASES[case_id]
    t = np.linspace(0, case.motion_time, 201)
    for name, section in crosslink.PAPER_SECTIONS.items():
        props = section.properties
        i_y, _ = in_plane_moments(props, axis)
        inertia = joint_inertia(props.area, i_y, 0.5, 7850.0, case.payload_mass)
        gravity = gravity_coefficient(props.area, 0.5, 7850.0, case.payload_mass, case.gravity)
        torque = nominal_torque(case.trajectory, inertia, gravity, t)
        moment = beam.root_moment(section, case, 0.5, 7850.0, t, axis)
        assert moment == pytest.approx(torque, rel=1e-12, abs=1e-12 * np.max(np.abs(torque))), name


# -- the measures --------------------------------------------------------------------------


def test_measures_of_the_paper_six_in_case_1():
    """Steel, l = 0.5 m, 5 kg payload: the figures issue 11 quoted, from our own formulas."""
    m = {
        n: beam.beam_measures(s, crosslink.PAPER_CASES[1])
        for n, s in crosslink.PAPER_SECTIONS.items()
    }
    worst = {n: v.worst_static_deflection for n, v in m.items()}
    assert min(worst, key=worst.get) == "hollow_rectangle"
    assert max(worst, key=worst.get) == "solid_trapezoid"
    assert worst["hollow_rectangle"] == pytest.approx(0.0204e-3, rel=5e-3)
    assert worst["solid_trapezoid"] == pytest.approx(0.1785e-3, rel=5e-3)
    freq = {n: v.first_frequency for n, v in m.items()}
    assert 39 < min(freq.values()) < 40 and 116 < max(freq.values()) < 117
    for v in m.values():
        assert v.mass == pytest.approx(7850 * crosslink.PAPER_AREA * 0.5, rel=2e-3)
        assert v.static_deflection == pytest.approx(v.worst_static_deflection / 2, rel=CLOSED)
        assert v.safety_factor == pytest.approx(250e6 / v.peak_stress, rel=CLOSED)
        assert v.quasi_static and v.frequency_ratio == pytest.approx(v.first_frequency * 0.5)


def test_peak_stress_is_the_flexure_formula():
    section = IBeam(0.05, 0.1, 0.008, 0.005)
    m = beam.beam_measures(section, crosslink.PAPER_CASES[1], 0.5, "aluminium")
    i = section.properties.second_moment_height
    assert m.peak_stress == pytest.approx(m.peak_root_moment * 0.05 / i, rel=CLOSED)
    t = np.linspace(0, 0.5, 4001)
    moments = beam.root_moment(section, crosslink.PAPER_CASES[1], 0.5, 2700.0, t)
    assert m.peak_root_moment == pytest.approx(np.max(np.abs(moments)), rel=1e-6)


def test_an_unsymmetric_section_bends_with_its_effective_moment():
    angle = Angle(0.05, 0.04, 0.005)
    p = angle.properties
    i_y, i_z, i_yz = p.second_moment_height, p.second_moment_width, angle.product_moment
    assert beam.bending_stiffness(angle, 2e11) == pytest.approx(
        2e11 * (i_y - i_yz**2 / i_z), rel=CLOSED)  # fmt: skip
    assert beam.bending_stiffness(angle, 2e11) < 2e11 * i_y
    circle = crosslink.SolidCircle(0.02)
    assert beam.bending_stiffness(circle, 2e11) == pytest.approx(
        2e11 * math.pi * 0.02**4 / 4, rel=CLOSED
    )


@settings(max_examples=50, deadline=None)
@given(st.floats(0.5, 4.0), st.floats(0.5, 4.0))
def test_deflection_and_frequency_scale_with_stiffness_and_length(k_e, k_l):
    base = beam.tip_deflection(EI, L, LINE, 5.0, 9.81)
    assert beam.tip_deflection(EI * k_e, L, LINE, 5.0, 9.81) == pytest.approx(base / k_e, rel=1e-12)
    f = beam.first_frequency(EI, LINE, L, 5.0)
    assert beam.first_frequency(EI * k_e, LINE, L, 5.0) == pytest.approx(
        f * math.sqrt(k_e), rel=1e-9
    )
    # a longer link is softer and slower
    assert beam.tip_deflection(EI, L * k_l, LINE, 5.0, 9.81) > base * (k_l >= 1) * 0.999
    assert (beam.first_frequency(EI, LINE, L * k_l, 5.0) < f) == (k_l > 1)


# -- materials and bad input ---------------------------------------------------------------


def test_named_materials_keep_the_densities_crosslink_always_used():
    assert {n: m.density for n, m in NAMED_MATERIALS.items()} == dict(crosslink.MATERIALS)
    assert material("steel").youngs_modulus == 200e9
    custom = Material("bronze", 8800.0, 110e9, 200e6)
    assert material(custom) is custom


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: material("unobtainium"), r"material = 'unobtainium' is invalid: must be one of"),
        (lambda: material(None), r"material = None"),
        (lambda: Material("x", -1.0, 1e9, 1e6), r"material\.density = -1"),
        (lambda: Material("x", 1000.0, 0.0, 1e6), r"material\.youngs_modulus = 0"),
        (lambda: Material("x", 1000.0, 1e9, float("nan")), r"material\.yield_strength = nan"),
        (lambda: Material("", 1000.0, 1e9, 1e6), r"material\.name"),
        (lambda: beam.beam_measures(None, crosslink.Case()), r"section = None"),
        (lambda: beam.beam_measures(crosslink.SolidCircle(0.02), 1), r"case = 1"),
        (lambda: beam.beam_measures(crosslink.SolidCircle(0.02), crosslink.Case(), -0.5),
         r"link_length = -0\.5"),
        (lambda: beam.beam_measures(crosslink.SolidCircle(0.02), crosslink.Case(),
                                    in_plane_axis="diagonal"), r"in_plane_axis = 'diagonal'"),
        (lambda: beam.beam_measures(crosslink.SolidCircle(0.02), crosslink.Case(), density=0),
         r"density = 0"),
        (lambda: beam.bending_stiffness(crosslink.SolidCircle(0.02), -2e11), r"youngs_modulus"),
    ],
)  # fmt: skip
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        call()


# -- in the study ------------------------------------------------------------------------

BEAM_COLUMNS = ["mass", "EI", "static_deflection", "worst_static_deflection",
                "peak_root_moment", "peak_stress", "safety_factor", "first_frequency",
                "section_area"]  # fmt: skip


#: The study CSV's columns before the beam measures (those of the paper's reference study).
TODAYS_COLUMNS = (
    "section,case,n_parameters,n_runs,target_x,target_y,mpp_x,mpp_y,dx,dy,mpd,cov_xx,cov_xy,"
    "cov_yy,lambda_1,lambda_2,semi_major,semi_minor,orientation,area,max_mahalanobis,"
    "encloses_all,end_angle_spread,nonlinearity,nominal_error,TI,K,L,warning"
).split(",")


def test_the_study_table_gains_the_beam_columns_after_todays(paper_study):
    frame = paper_study.to_dataframe()
    assert list(frame.columns) == [*TODAYS_COLUMNS, *BEAM_COLUMNS]
    for r in paper_study.results:
        alone = beam.beam_measures(r.section, r.case, 0.5, "steel", 7850.0)
        assert dataclasses.astuple(r.beam) == pytest.approx(dataclasses.astuple(alone), rel=1e-12)


def test_the_material_changes_the_beam_and_nothing_else():
    steel = crosslink.run_study(cases=[1]).to_dataframe()
    alu = crosslink.run_study(cases=[1], material="aluminium").to_dataframe()
    rigid = [c for c in steel.columns if c not in BEAM_COLUMNS]
    assert alu[rigid].equals(steel[rigid])
    assert (alu["EI"] / steel["EI"]).tolist() == pytest.approx([68.9 / 200] * 6, rel=1e-12)
    assert (alu["mass"] == steel["mass"]).all()  # the density is the study's own
    custom = Material("bronze", 8800.0, 110e9, 200e6)
    bronze = crosslink.run_study(cases=[1], material=custom).to_dataframe()
    assert bronze["safety_factor"].tolist() == pytest.approx(
        (steel["safety_factor"] * 200 / 250).tolist(), rel=1e-12)  # fmt: skip
    with pytest.raises(crosslink.InvalidParameterError, match="material = 'unobtainium'"):
        crosslink.StudyOptions(material="unobtainium")


def test_the_command_line_material_sets_density_and_stiffness(capsys):
    import io

    import pandas as pd

    from crosslink.cli import main

    assert main(["study", "--cases", "1", "--material", "aluminium", "--out", "-"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    expected = crosslink.run_study(cases=[1], density=2700.0, material="aluminium").to_dataframe()
    assert frame["EI"].tolist() == pytest.approx(expected["EI"].tolist(), rel=1e-12)
    assert frame["mass"].tolist() == pytest.approx(expected["mass"].tolist(), rel=1e-12)


# -- the elastic end position ----------------------------------------------------------------

ZERO = crosslink.Tolerances(crosslink.Band(0, 0), crosslink.Band(0, 0), crosslink.Band(0, 0))


@pytest.mark.parametrize("name", list(crosslink.PAPER_SECTIONS))
def test_with_no_tolerance_the_elastic_mpd_is_the_static_deflection(name):
    """Every run is the nominal link, so the MPP is its deflected tip (issue 11, item 4)."""
    case = crosslink.PAPER_CASES[1]
    r = crosslink.run_study([name], [case], tolerances=ZERO, elastic=True).results[0]
    section = crosslink.PAPER_SECTIONS[name]
    props = section.properties
    ei = 200e9 * props.second_moment_height
    closed = (
        math.cos(case.theta_final) * 9.81 * (5.0 * 0.5**3 / 3 + 7850 * props.area * 0.5**4 / 8) / ei
    )
    assert r.measures.mpd == pytest.approx(closed, rel=1e-6, abs=1e-12)  # + integration error
    # towards the ground, perpendicular to the link
    dx, dy = np.subtract(r.measures.mpp, r.target)
    tf = case.theta_final
    assert (dx, dy) == pytest.approx(
        (closed * math.sin(tf), -closed * math.cos(tf)), rel=1e-5, abs=1e-12
    )


def test_without_gravity_the_elastic_link_ends_where_the_rigid_one_does():
    rigid = crosslink.run_study(None, [3]).to_dataframe()
    elastic = crosslink.run_study(None, [3], elastic=True).to_dataframe()
    assert elastic["mpd"].tolist() == pytest.approx(rigid["mpd"].tolist(), rel=1e-12)


def test_the_elastic_option_moves_each_run_by_its_own_link():
    rigid = crosslink.run_study(["solid_trapezoid"], [1]).results[0]
    elastic = crosslink.run_study(["solid_trapezoid"], [1], elastic=True).results[0]
    shift = np.linalg.norm(elastic.end_positions - rigid.end_positions, axis=1)
    assert np.all(shift > 0) and np.ptp(shift) > 0  # each perturbed link sags its own amount
    assert shift.mean() == pytest.approx(rigid.beam.static_deflection, rel=0.05)
    with pytest.raises(crosslink.InvalidParameterError, match="elastic = 'yes'"):
        crosslink.StudyOptions(elastic="yes")


def test_the_command_line_and_design_files_take_elastic(capsys):
    import io

    import pandas as pd

    from crosslink.cli import main
    from crosslink.designfile import read_design

    assert main(["study", "--cases", "1", "--elastic", "--out", "-"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    expected = crosslink.run_study(cases=[1], elastic=True).to_dataframe()
    assert frame["mpd"].tolist() == pytest.approx(expected["mpd"].tolist(), rel=1e-15)
    design = read_design("paper_sections = true\ncases = [1]\n[options]\nelastic = true\n")
    assert design.options.elastic is True


@pytest.mark.parametrize("method", ["monte-carlo", "unscented", "linear"])
def test_every_propagation_method_sees_the_elastic_link(method):
    from crosslink.propagation import propagate

    section, case = crosslink.PAPER_SECTIONS["solid_trapezoid"], crosslink.PAPER_CASES[1]
    rigid = propagate(section, case, method, 2048, seed=3)
    elastic = propagate(section, case, method, 2048, seed=3, elastic=True)
    moved = np.subtract(elastic.measures.mpp, rigid.measures.mpp)
    sag = crosslink.beam_measures(section, case, 0.5, "steel", 7850.0).static_deflection
    tf = case.theta_final
    assert moved == pytest.approx((sag * math.sin(tf), -sag * math.cos(tf)), rel=0.02)


# -- the elastic line ----------------------------------------------------------------------
INTEGRATED_REL = 1e-6  # the elastic line integrated twice on 20 001 stations (trapezoids)


@given(tip=st.floats(0.0, 20.0), angle=st.floats(-1.5, 1.5))
def test_the_elastic_line_is_the_double_integral_of_the_moment(tip, angle):
    """w'' = M/EI with w(0) = w'(0) = 0, integrated numerically, gives the closed form."""
    from scipy.integrate import cumulative_trapezoid

    g = 9.81 * math.cos(angle)
    x = np.linspace(0.0, L, 20_001)
    moment = tip * g * (L - x) + LINE * g * (L - x) ** 2 / 2
    slope = cumulative_trapezoid(moment / EI, x, initial=0.0)
    w = cumulative_trapezoid(slope, x, initial=0.0)
    xs, ws = beam.deflection_curve(EI, L, LINE, tip, 9.81, angle, points=20_001)
    assert np.allclose(xs, x, rtol=0, atol=1e-15)
    assert np.allclose(ws, w, rtol=INTEGRATED_REL, atol=INTEGRATED_REL * abs(w[-1]))
    assert ws[-1] == pytest.approx(beam.tip_deflection(EI, L, LINE, tip, 9.81, angle),
                                   rel=CLOSED, abs=1e-300)  # fmt: skip


@pytest.mark.parametrize("points", [1, 0, 2.5, True, "10"])
def test_the_elastic_line_needs_two_stations(points):
    with pytest.raises(crosslink.InvalidParameterError, match=r"points = .* a whole number >= 2"):
        beam.deflection_curve(EI, L, LINE, 5.0, 9.81, points=points)


def test_the_deflection_figure_draws_every_link_to_one_stated_factor():
    from crosslink.figures import deflection_figure

    result = crosslink.run_study(None, [1])
    fig = deflection_figure(result.results, 0.5)
    worst = max(r.beam.worst_static_deflection for r in result.results)
    factor = 0.5 / 6 / worst  # the largest drawn at a sixth of the link, rounded down to 1-2-5
    assert f"drawn × {200:g}" in fig.layout.title.text and factor > 100 and 200 <= factor < 500
    lines = [d for d in fig.data if d.name != "rigid link"]
    for r, d in zip(result.results, lines, strict=True):
        tip = math.hypot(d.x[-1] - 500.0, d.y[-1])  # horizontal link: the tip drops by 200 w
        assert tip == pytest.approx(200 * r.beam.worst_static_deflection * 1e3, rel=1e-12)
        assert (
            d.name
            == f"{r.section_name.replace('_', ' ')}: {r.beam.worst_static_deflection * 1e3:.3g} mm"
        )
    final = deflection_figure(result.results, 0.5, pose="final", exaggeration=1000.0)
    assert "final angle" in final.layout.title.text and "× 1000" in final.layout.title.text


@pytest.mark.parametrize(
    ("kwargs", "expected"),
    [
        ({"pose": "upright"}, "pose = 'upright' is invalid"),
        ({"exaggeration": 0.0}, "exaggeration = 0 is invalid: must be a finite number > 0"),
        ({"exaggeration": math.inf}, "exaggeration = inf"),
    ],
)
def test_the_deflection_figure_refuses_bad_input(kwargs, expected):
    from crosslink.figures import deflection_figure

    result = crosslink.run_study(["solid_circle"], [1])
    with pytest.raises(crosslink.InvalidParameterError) as err:
        deflection_figure(result.results, 0.5, **kwargs)
    assert expected in str(err.value)


def test_nothing_to_draw_without_gravity():
    from crosslink.figures import deflection_figure

    result = crosslink.run_study(["solid_circle"], [3])
    with pytest.raises(crosslink.InvalidParameterError, match="no static deflection"):
        deflection_figure(result.results, 0.5)
    with pytest.raises(crosslink.InvalidParameterError, match="at least one CaseResult"):
        deflection_figure([], 0.5)


# -- Young's modulus as an uncertain parameter (issue 11, item 2) ------------------------------

E_BAND = crosslink.Band(-0.05, 0.05)
ONLY_E = dataclasses.replace(ZERO, youngs_modulus=E_BAND)


def _closed_sag(section, modulus, case=crosslink.PAPER_CASES[1]):
    """The circle's tip deflection under payload and self-weight, written out [m]."""
    props = section.properties
    w = 7850 * props.area * 9.81
    return (5.0 * 9.81 * 0.5**3 / 3 + w * 0.5**4 / 8) / (modulus * props.second_moment_height)


def test_by_default_e_is_certain_and_the_parameters_are_the_papers():
    assert crosslink.Tolerances().youngs_modulus is None
    r = crosslink.run_study(["hollow_trapezoid"], [1], elastic=True).results[0]
    assert r.parameter_names == ("a", "b", "h", "t", "link_length", "torque_error")


def test_an_e_band_adds_one_parameter_before_the_torque():
    r = crosslink.run_study(["solid_circle"], [1], elastic=True, tolerances=ONLY_E).results[0]
    assert r.parameter_names == ("r", "link_length", "youngs_modulus", "torque_error")
    assert r.n_runs == 16
    e = r.parameter_values[:, 2]
    assert sorted(set(e)) == pytest.approx([200e9 * 0.95, 200e9 * 1.05], rel=1e-15)
    assert r.runs_frame()["youngs_modulus"].tolist() == e.tolist()
    assert (
        "youngs_modulus"
        in crosslink.run_study(
            ["solid_circle", "hollow_trapezoid"], [1], elastic=True, tolerances=ONLY_E
        )
        .runs_dataframe()
        .columns
    )


def test_with_only_e_uncertain_each_run_sags_by_its_own_modulus():
    """Every other band is zero, so each run is the nominal rigid tip plus its own sag."""
    case = crosslink.PAPER_CASES[1]
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    r = crosslink.run_study([section], [case], elastic=True, tolerances=ONLY_E).results[0]
    tf = case.theta_final
    rigid_tip = np.array([0.5 * math.cos(tf), 0.5 * math.sin(tf)])
    normal_down = np.array([math.sin(tf), -math.cos(tf)])
    for modulus, end in zip(r.parameter_values[:, 2], r.end_positions, strict=True):
        sag = _closed_sag(section, modulus) * math.cos(tf)
        assert end == pytest.approx(rigid_tip + sag * normal_down, rel=1e-9, abs=1e-12)
    # the stiffer half ends nearer the target
    stiff = r.parameter_values[:, 2] > 200e9
    miss = np.linalg.norm(r.end_positions - rigid_tip, axis=1)
    assert np.all(miss[stiff] < miss[~stiff].min())


@pytest.mark.parametrize("method", ["monte-carlo", "sobol", "unscented", "linear"])
def test_every_propagation_method_spreads_the_tip_by_e(method):
    """With only E uncertain the tip spreads along the link's normal by σ_E ∂sag/∂E."""
    from crosslink.propagation import propagate

    case = crosslink.PAPER_CASES[1]
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    res = propagate(section, case, method, 4096, seed=5, elastic=True, tolerances=ONLY_E)
    assert res.n_parameters == 4
    sag = _closed_sag(section, 200e9) * math.cos(case.theta_final)
    sigma_e = 0.05 / 3  # the band is 3σ
    # sag ∝ 1/E: to first order σ_sag = sag σ_E/E; the second-order term is ~σ_E² ≈ 3e-4
    small, large = sorted(res.measures.eigenvalues)
    assert math.sqrt(large) == pytest.approx(sag * sigma_e, rel=0.03 if method == "monte-carlo"
                                             else 2e-3)  # fmt: skip
    assert small < 1e-6 * large


def test_an_e_band_needs_the_elastic_end_position():
    with pytest.raises(crosslink.InvalidParameterError, match=r"tolerances\.youngs_modulus") as err:
        crosslink.StudyOptions(tolerances=ONLY_E)
    assert "elastic" in str(err.value)
    with pytest.raises(crosslink.InvalidParameterError, match=r"tolerances\.youngs_modulus"):
        crosslink.Tolerances(youngs_modulus=0.05)
    with pytest.raises(crosslink.InvalidParameterError, match="worst_case_level"):
        crosslink.Tolerances(youngs_modulus=crosslink.Band(-0.5, 0.5), sigma_level=1.0)


def test_the_command_line_and_design_files_take_an_e_band(capsys, tmp_path):
    import io

    import pandas as pd

    from crosslink.cli import main
    from crosslink.designfile import DesignFileError, read_design, write_design

    args = ["study", "--sections", "solid_circle", "--cases", "1", "--out", "-"]
    assert main([*args, "--elastic", "--youngs-tol", "0.05"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert frame["n_parameters"].tolist() == [4] and frame["n_runs"].tolist() == [16]
    assert main([*args, "--elastic", "--youngs-band", "-0.02", "0.05"]) == 0
    capsys.readouterr()
    assert main([*args, "--youngs-tol", "0.05"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "tolerances.youngs_modulus" in err
    assert main([*args, "--elastic", "--youngs-tol", "0.05", "--youngs-band", "0", "0"]) == 2
    assert "--youngs-tol" in capsys.readouterr().err

    text = ("paper_sections = true\ncases = [1]\n[options]\nelastic = true\n"
            "[tolerances]\nyoungs_modulus = [-0.05, 0.05]\n")  # fmt: skip
    design = read_design(text)
    assert design.options.tolerances.youngs_modulus == E_BAND
    again = read_design(write_design(design.sections, design.cases, design.options))
    assert again.options == design.options
    plain = read_design("paper_sections = true\ncases = [1]\n")
    assert "youngs_modulus = [" not in write_design(plain.sections, plain.cases, plain.options)
    with pytest.raises(DesignFileError, match=r"\[tolerances\]: youngs_modulus = 0.05"):
        read_design("paper_sections = true\ncases = [1]\n[tolerances]\nyoungs_modulus = 0.05\n")


def test_an_arm_refuses_a_band_of_young_s_modulus():
    """An arm's links take their materials' E (its elastic end position is
    tests/test_linkbeams.py's); a band of E is the one-link study's."""
    from crosslink import multilink, planar

    link = planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.5)
    arm = planar.PlanarArm((link, link), payload_mass=5.0, gravity=9.81)
    motion = multilink.JointMotion((0.5, 0.5), 1.0)
    options = crosslink.StudyOptions(elastic=True, tolerances=ONLY_E)
    with pytest.raises(crosslink.InvalidParameterError,
                       match=r"tolerances.youngs_modulus = .* is invalid: must be None for an "
                             r"arm \(each link's E is its material's\)"):  # fmt: skip
        multilink.run_arm_study(arm, motion, options)


# -- an unsymmetric section vibrates in its principal directions ------------------------------
def fe_two_plane_frequency(modulus, moments, line_mass, length, tip_mass, elements=40):
    """The first frequency [Hz] of a clamped-free beam bending in two planes, by FE.

    The bending stiffness is the tensor E [[I_y, I_yz], [I_yz, I_z]] (y in the plane of
    motion, z out of it); each plane has the Hermite elements of :func:`fe_beam`, the tip
    mass acts in both. Written without principal axes: the eigenvalue problem finds them.
    """
    i_y, i_z, i_yz = moments
    h = length / elements
    hh = h * h
    k = 1.0 / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * hh, -6 * h, 2 * hh],
                               [-12, -6 * h, 12, -6 * h], [6 * h, 2 * hh, -6 * h, 4 * hh]])
    m = line_mass * h / 420 * np.array([
        [156, 22 * h, 54, -13 * h], [22 * h, 4 * hh, 13 * h, -3 * hh],
        [54, 13 * h, 156, -22 * h], [-13 * h, -3 * hh, -22 * h, 4 * hh]])  # fmt: skip
    n = 2 * (elements + 1)
    K1, M1 = np.zeros((n, n)), np.zeros((n, n))
    for e in range(elements):
        idx = slice(2 * e, 2 * e + 4)
        K1[idx, idx] += k
        M1[idx, idx] += m
    M1[-2, -2] += tip_mass
    free = np.arange(2, n)
    K1, M1 = K1[np.ix_(free, free)], M1[np.ix_(free, free)]
    K = np.kron(modulus * np.array([[i_y, i_yz], [i_yz, i_z]]), K1)
    M = np.kron(np.eye(2), M1)
    size = len(K)
    flexibility = scipy.linalg.eigh(M, K, eigvals_only=True,
                                    subset_by_index=[size - 1, size - 1])[0]  # fmt: skip
    return math.sqrt(1.0 / flexibility) / (2 * math.pi)


@pytest.mark.parametrize("axis", ["height", "width"])
def test_an_angle_vibrates_in_its_weaker_principal_direction(axis):
    """Regression (issue 21): the angle 60×40×6 reported 54.6 Hz in the plane, from its
    in-plane effective stiffness; the motion excites its weaker principal mode, 30.5 Hz,
    which a two-plane finite-element beam finds without being told the principal axes."""
    angle = Angle(0.06, 0.04, 0.006)
    case = crosslink.PAPER_CASES[1]
    m = beam.beam_measures(angle, case, 0.5, "steel", in_plane_axis=axis)
    i_in, i_out = in_plane_moments(angle.properties, axis)
    steel = material("steel")
    line = steel.density * angle.area
    fe = fe_two_plane_frequency(steel.youngs_modulus, (i_in, i_out, angle.product_moment),
                                line, 0.5, case.payload_mass)  # fmt: skip
    assert m.first_frequency == pytest.approx(fe, rel=1e-6)
    assert m.first_frequency == pytest.approx(30.47, abs=0.01)
    # and the static in-plane deflection keeps the effective in-plane stiffness
    assert m.bending_stiffness == pytest.approx(
        steel.youngs_modulus * (i_in - angle.product_moment**2 / i_out), rel=CLOSED)  # fmt: skip


def test_a_symmetric_section_keeps_its_in_plane_mode():
    """An I-beam with its web in the plane (I_yz = 0): the in-plane mode, uncoupled from the
    weaker out-of-plane one, as a two-plane FE beam shows when loaded in the plane only."""
    section = IBeam(0.05, 0.1, 0.008, 0.005)
    p = section.properties
    assert section.product_moment == 0.0
    assert beam.vibration_moment(p.second_moment_height, p.second_moment_width, 0.0) == (
        p.second_moment_height)  # fmt: skip
    m = beam.beam_measures(section, crosslink.PAPER_CASES[1], 0.5, "steel")
    steel = material("steel")
    _, fe = fe_beam(steel.youngs_modulus * p.second_moment_height, steel.density * p.area, 0.5,
                    5.0, 0.0, 0.0)  # fmt: skip
    assert m.first_frequency == pytest.approx(fe, rel=FE_REL)


@settings(max_examples=50, deadline=None)
@given(st.floats(1e-8, 1e-6), st.floats(1e-8, 1e-6), st.floats(-0.99, 0.99))
def test_the_vibration_moment_is_the_smaller_principal_moment(i_y, i_z, share):
    """Invariant: with coupling, the smallest eigenvalue of the moment tensor."""
    i_yz = share * math.sqrt(i_y * i_z)
    got = beam.vibration_moment(i_y, i_z, i_yz)
    if abs(share) <= beam.UNCOUPLED:
        assert got == i_y
    else:
        assert got == pytest.approx(np.linalg.eigvalsh([[i_y, i_yz], [i_yz, i_z]])[0],
                                    rel=1e-9, abs=1e-9 * (i_y + i_z))  # fmt: skip
