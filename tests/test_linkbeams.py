"""Every link of an arm as a beam (issue 21 item 2): closed forms, one link, and a planar
frame finite-element model of the whole arm written here."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

import crosslink
from crosslink import beam, planar
from crosslink.control import JointMotion
from crosslink.errors import InvalidParameterError
from crosslink.linkbeams import arm_beam_measures, cantilever_frequency
from crosslink.materials import material
from crosslink.sections import in_plane_moments

CLOSED = 1e-12  # the same closed form by two routes
FE_FREQUENCY = 1e-6  # 40 Hermite elements per link converge to ~1e-8 in frequency
# Hermite elements are exact at the nodes under uniform and point loads; what is left is the
# frame's axial flexibility (E A × AXIAL; the model's links are axially rigid)
FE_STATIC = 1e-6
EI, LINE, L = 2.5e4, 9.87, 0.5
STEEL = material("steel")
#: How much stiffer axially than its E A (the model's links are axially rigid): enough to
#: leave the axial share of a deflection below 1e-7, not so much that the solve loses digits
AXIAL = 1e4


def _element(ei, ea, line, h):
    """Local stiffness and consistent mass of a planar frame element (u, w, θ at each end)."""
    hh = h * h
    k = np.zeros((6, 6))
    m = np.zeros((6, 6))
    axial = [0, 3]
    k[np.ix_(axial, axial)] = ea / h * np.array([[1, -1], [-1, 1]])
    m[np.ix_(axial, axial)] = line * h / 6 * np.array([[2, 1], [1, 2]])
    bend = [1, 2, 4, 5]
    k[np.ix_(bend, bend)] = ei / h**3 * np.array([
        [12, 6 * h, -12, 6 * h], [6 * h, 4 * hh, -6 * h, 2 * hh],
        [-12, -6 * h, 12, -6 * h], [6 * h, 2 * hh, -6 * h, 4 * hh]])  # fmt: skip
    m[np.ix_(bend, bend)] = line * h / 420 * np.array([
        [156, 22 * h, 54, -13 * h], [22 * h, 4 * hh, 13 * h, -3 * hh],
        [54, 13 * h, 156, -22 * h], [-13 * h, -3 * hh, -22 * h, 4 * hh]])  # fmt: skip
    return k, m


def frame_model(links, angles, payload, gravity, rotary=(), elements=40):
    """(K, M, F, tip dofs) of the arm as a planar frame clamped at the base, joints locked.

    ``links``: (EI, EA, ρA, length) each; ``angles``: the joints' angles [rad]; ``rotary``:
    per link, a section rotary inertia ρ I per length to lump at its nodes (0 if left
    out). Axially and in bending, consistent matrices; gravity (0, −g) as consistent loads.
    """
    nodes = 1 + elements * len(links)
    size = 3 * nodes
    K, M, F = np.zeros((size, size)), np.zeros((size, size)), np.zeros(size)
    phi = 0.0
    for j, ((ei, ea, line, length), q) in enumerate(zip(links, angles, strict=True)):
        phi += q
        c, s = math.cos(phi), math.sin(phi)
        t3 = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
        t = scipy.linalg.block_diag(t3, t3)
        h = length / elements
        k, m = _element(ei, ea, line, h)
        kg, mg = t.T @ k @ t, t.T @ m @ t
        qa, qt = -line * gravity * s, -line * gravity * c  # the weight along and across
        f_local = np.array([qa * h / 2, qt * h / 2, qt * h * h / 12,
                            qa * h / 2, qt * h / 2, -qt * h * h / 12])  # fmt: skip
        fg = t.T @ f_local
        for e in range(elements):
            first = j * elements + e
            idx = np.r_[3 * first:3 * first + 6]
            K[np.ix_(idx, idx)] += kg
            M[np.ix_(idx, idx)] += mg
            F[idx] += fg
            if j < len(rotary) and rotary[j]:
                M[3 * first + 2, 3 * first + 2] += rotary[j] * h / 2
                M[3 * first + 5, 3 * first + 5] += rotary[j] * h / 2
    tip = 3 * (nodes - 1)
    M[tip, tip] += payload
    M[tip + 1, tip + 1] += payload
    F[tip + 1] -= payload * gravity
    return K, M, F, tip


def _first_frequency(K, M):
    free = np.arange(3, len(K))
    size = len(free)
    flexibility = scipy.linalg.eigh(M[np.ix_(free, free)], K[np.ix_(free, free)],
                                    eigvals_only=True, subset_by_index=[size - 1, size - 1])[0]
    return math.sqrt(1.0 / flexibility) / (2 * math.pi)


def _static_tip(K, F, tip):
    free = np.arange(3, len(K))
    u = np.zeros(len(K))
    u[free] = np.linalg.solve(K[np.ix_(free, free)], F[free])
    return u[tip:tip + 2]


def _frame_links(arm):
    out = []
    for link in arm.links:
        mat = material(link.material)
        ei = beam.bending_stiffness(link.section, mat.youngs_modulus, link.in_plane_axis)
        # axially rigid, as the model states
        out.append((ei, mat.youngs_modulus * link.section.area * AXIAL,
                    link.density * link.section.area, link.length))  # fmt: skip
    return out


def _two_links(second_material="steel", payload=5.0, second=None):
    sec = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    other = second or crosslink.RectangularTube(0.04, 0.07, 0.004, 0.006)
    return planar.PlanarArm((planar.Link(sec, 0.5, "steel", 7850.0),
                             planar.Link(other, 0.4, second_material, 7850.0)),
                            payload, 9.81)  # fmt: skip


MOTION = JointMotion((math.pi / 3, math.pi / 6), 0.5)


# -- the frequency of a cantilever carrying a body ---------------------------------------------
@pytest.mark.parametrize("tip_mass", [0.0, 0.3, 5.0, 200.0])
def test_with_a_point_mass_it_is_the_one_link_frequency_equation(tip_mass):
    assert cantilever_frequency(EI, LINE, L, tip_mass) == pytest.approx(
        beam.first_frequency(EI, LINE, L, tip_mass), rel=CLOSED)  # fmt: skip


@pytest.mark.parametrize(("mass", "offset", "own"), [(5.0, 0.0, 0.02), (3.0, 0.2, 0.0),
                                                     (8.0, 0.35, 0.1), (0.5, -0.05, 0.001)])
def test_a_body_at_the_tip_matches_a_finite_element_beam(mass, offset, own):
    """The body as a tip mass matrix [[M, S], [S, J]] on the last node of a Hermite beam."""
    moment, inertia = mass * offset, own + mass * offset**2
    K, M, _, tip = frame_model([(EI, EI * 1e4 / 1e-4, LINE, L)], [0.0], 0.0, 0.0)
    w, th = tip + 1, tip + 2
    M[w, w] += mass
    M[w, th] += moment
    M[th, w] += moment
    M[th, th] += inertia
    assert cantilever_frequency(EI, LINE, L, mass, moment, inertia) == pytest.approx(
        _first_frequency(K, M), rel=FE_FREQUENCY)  # fmt: skip


def test_a_body_with_negative_own_inertia_is_refused():
    with pytest.raises(InvalidParameterError, match=r"J >= S²/M"):
        cantilever_frequency(EI, LINE, L, 1.0, 0.5, 0.1)
    with pytest.raises(InvalidParameterError, match="a mass and inertia >= 0"):
        cantilever_frequency(EI, LINE, L, -1.0)


# -- one link is the paper's beam ------------------------------------------------------------
@pytest.mark.parametrize("name", list(crosslink.PAPER_SECTIONS))
def test_a_one_link_arm_is_the_one_link_beam(name):
    sec = crosslink.PAPER_SECTIONS[name]
    case = crosslink.PAPER_CASES[1]
    arm = planar.PlanarArm((planar.Link(sec, 0.5, "steel", 7850.0),), 5.0, 9.81)
    [got] = arm_beam_measures(arm, JointMotion((case.theta_final,), case.motion_time)).links
    want = beam.beam_measures(sec, case, 0.5, "steel", 7850.0)
    for field in ("mass", "bending_stiffness", "peak_root_moment", "peak_stress",
                  "safety_factor", "first_frequency"):  # fmt: skip
        assert getattr(got, field) == pytest.approx(getattr(want, field), rel=1e-10), field
    assert abs(got.tip_deflection) == pytest.approx(want.static_deflection, rel=CLOSED)


# -- two links: the frame model --------------------------------------------------------------
def test_link_1_carrying_a_rigid_link_2_vibrates_as_the_frame_model_does():
    """The model takes what is beyond a link as rigid: in the frame model, link 2 and the
    payload are a rigid body on link 1's tip node, in global (X, Y, θ) coordinates, with
    link 1 free axially (E A × AXIAL). (A link 2 made 10⁸ times stiffer instead leaves the
    eigenproblem too ill-conditioned: it moved the frequency by 30 %.)"""
    arm = _two_links("steel")
    got = arm_beam_measures(arm, MOTION).links[0].first_frequency
    q1, q2 = MOTION.targets
    K, M, _, tip = frame_model(_frame_links(arm)[:1], [q1], 0.0, 0.0)
    link2 = arm.links[1]
    e2 = np.array([math.cos(q1 + q2), math.sin(q1 + q2)])
    for m, r, own in ((link2.mass, e2 * link2.length / 2, link2.rotary_inertia),
                      (arm.payload_mass, e2 * link2.length, 0.0)):  # fmt: skip
        M[tip:tip + 3, tip:tip + 3] += np.array([[m, 0, -m * r[1]], [0, m, m * r[0]],
                                                 [-m * r[1], m * r[0], own + m * r @ r]])
    assert got == pytest.approx(_first_frequency(K, M), rel=FE_FREQUENCY)


def test_link_2_vibrates_as_a_cantilever_carrying_the_payload():
    arm = _two_links("steel")
    got = arm_beam_measures(arm, MOTION).links[1]
    link = arm.links[1]
    want = beam.first_frequency(
        STEEL.youngs_modulus * beam.vibration_moment(
            *in_plane_moments(link.section.properties, link.in_plane_axis),
            link.section.product_moment),
        link.density * link.section.area, link.length, arm.payload_mass)  # fmt: skip
    assert got.first_frequency == pytest.approx(want, rel=CLOSED)


@pytest.mark.parametrize("targets", [(math.pi / 3, math.pi / 6), (0.0, 0.0), (-0.4, 1.9),
                                     (math.pi / 2, -math.pi / 2)])
def test_the_arm_s_static_tip_deflection_is_the_frame_model_s(targets):
    arm = _two_links("steel")
    motion = JointMotion(targets, 0.5)
    got = arm_beam_measures(arm, motion).displacement
    K, _, F, tip = frame_model(_frame_links(arm), targets, arm.payload_mass, arm.gravity)
    want = _static_tip(K, F, tip)
    assert got == pytest.approx(want, rel=FE_STATIC, abs=FE_STATIC * np.hypot(*want))


def test_three_links_deflect_as_the_frame_model_does():
    sec = crosslink.PAPER_SECTIONS["solid_circle"]
    arm = planar.PlanarArm(tuple(planar.Link(sec, length, "aluminium", 2700.0)
                                 for length in (0.5, 0.4, 0.3)), 2.0, 9.81)  # fmt: skip
    targets = (0.3, 0.5, -0.8)
    got = arm_beam_measures(arm, JointMotion(targets, 1.0)).displacement
    K, _, F, tip = frame_model(_frame_links(arm), targets, arm.payload_mass, arm.gravity)
    want = _static_tip(K, F, tip)
    assert got == pytest.approx(want, rel=FE_STATIC, abs=FE_STATIC * np.hypot(*want))


def test_each_link_s_root_moment_is_its_joint_s_peak_torque():
    """Against a grid of 200,001 points of the nominal inverse dynamics."""
    arm = _two_links("steel")
    got = arm_beam_measures(arm, MOTION).links
    q, qd, qdd = MOTION.at(np.linspace(0, 1, 200_001))
    tau = np.abs(planar.inverse_dynamics(arm.parameters(), q, qd, qdd))
    for k, b in enumerate(got):
        assert b.peak_root_moment == pytest.approx(tau[:, k].max(), rel=1e-8)
        link = arm.links[k]
        i_y, _ = in_plane_moments(link.section.properties, link.in_plane_axis)
        assert b.peak_stress == pytest.approx(
            b.peak_root_moment * link.section.extreme_fibre(link.in_plane_axis) / i_y,
            rel=CLOSED)  # fmt: skip
        assert b.safety_factor == pytest.approx(STEEL.yield_strength / b.peak_stress,
                                                rel=CLOSED)  # fmt: skip


def test_the_columns_name_each_link():
    cols = arm_beam_measures(_two_links(), MOTION).columns()
    assert list(cols)[:3] == ["static_deflection", "first_frequency", "link1_mass"]
    assert {"link2_first_frequency", "link2_safety_factor"} <= set(cols)


def test_bad_arguments_are_named():
    with pytest.raises(InvalidParameterError, match="a PlanarArm"):
        arm_beam_measures("arm", MOTION)  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="a JointMotion of 2 joints"):
        arm_beam_measures(_two_links(), JointMotion((1.0,), 0.5))


def test_the_arm_study_s_row_carries_every_link_s_beam_measures():
    """The arm CSV: the columns every arm has, then link{k}_… (issue 21 item 1's schema)."""
    from crosslink.multilink import run_arm_study

    arm = _two_links()
    row = run_arm_study(arm, MOTION).row("x")
    beams = arm_beam_measures(arm, MOTION).columns()
    assert {k: row[k] for k in beams} == beams
    # the columns every arm has, as the paper's arm's row, then the arm's, links', joints'
    from crosslink.study import run_study

    paper = list(run_study("solid_circle", 1).results[0].row())
    shared = paper[:paper.index("nonlinearity") + 1]
    assert list(row)[:len(shared)] == shared
    tail = [c for c in row if c.startswith(("link", "joint"))]
    assert list(row)[-len(tail):] == tail and tail[0] == "link1_section"
    assert tail[-10:] == [f"joint{i}_{c}" for i in (1, 2)
                          for c in ("target", "kp1", "kp2", "kd1", "kd2")]  # fmt: skip
    assert row["joint2_target"] == MOTION.targets[1]
    assert row["link2_first_frequency"] == arm_beam_measures(arm, MOTION).links[1].first_frequency


# -- the arm's own first frequency -------------------------------------------------------------
@pytest.mark.parametrize("tip_mass", [0.0, 5.0])
def test_a_one_link_arm_s_frequency_is_the_cantilever_s(tip_mass):
    """The core's frame model (8 elements) against the closed form: rel 1e-3 asked, 1e-5 held
    (measured 2e-6 without a tip mass)."""
    from crosslink.linkbeams import arm_frequency

    sec = crosslink.PAPER_SECTIONS["solid_circle"]
    arm = planar.PlanarArm((planar.Link(sec, 0.5, "steel", 7850.0),), tip_mass, 9.81)
    want = beam.beam_measures(sec, dataclasses.replace(crosslink.PAPER_CASES[1],
                                                       payload_mass=tip_mass),
                              0.5, "steel", 7850.0).first_frequency  # fmt: skip
    assert arm_frequency(arm, (0.7,)) == pytest.approx(want, rel=1e-5)


@pytest.mark.parametrize("targets", [(math.pi / 3, math.pi / 6), (0.0, 0.0), (-0.4, 1.9)])
def test_the_arm_s_frequency_is_the_fine_frame_model_s(targets):
    """Against this file's frame model at 40 elements a link, axially as the links are."""
    from crosslink.linkbeams import arm_frequency

    arm = _two_links()
    links = []
    for link in arm.links:
        mat = material(link.material)
        i_in, i_out = in_plane_moments(link.section.properties, link.in_plane_axis)
        links.append((mat.youngs_modulus * beam.vibration_moment(i_in, i_out,
                                                                  link.section.product_moment),
                      mat.youngs_modulus * link.section.area, link.density * link.section.area,
                      link.length))  # fmt: skip
    K, M, _, _ = frame_model(links, targets, arm.payload_mass, 0.0)
    want = _first_frequency(K, M)
    got = arm_frequency(arm, targets)
    assert got == pytest.approx(want, rel=1e-3)  # the tolerance; measured 3e-9-5e-8
    assert arm_beam_measures(arm, JointMotion(targets, 0.5)).first_frequency == got
    # the arm is softer than its first link alone carrying the rest as rigid
    assert got < arm_beam_measures(arm, JointMotion(targets, 0.5)).links[0].first_frequency


def test_the_arm_s_frequency_takes_only_its_angles():
    from crosslink.linkbeams import arm_frequency

    with pytest.raises(InvalidParameterError, match=r"2 finite joint angles"):
        arm_frequency(_two_links(), (1.0,))
    with pytest.raises(InvalidParameterError, match="a PlanarArm"):
        arm_frequency("arm", (1.0,))  # type: ignore[arg-type]


# -- the elastic end position of an arm's runs ----------------------------------------------
def _run_arm(arm, names, row):
    """The arm one run's values describe: its links' dimensions and lengths."""
    values = dict(zip(names, row, strict=True))
    links = []
    for k, link in enumerate(arm.links, 1):
        dims = {d: float(values[f"link{k}.{d}"]) for d in link.section.dimension_names()}
        links.append(dataclasses.replace(link, section=link.section.replace(**dims),
                                         length=float(values[f"link{k}.length"])))  # fmt: skip
    return dataclasses.replace(arm, links=tuple(links))


def test_each_run_s_elastic_tip_moves_as_the_frame_model_of_its_own_arm_at_its_own_pose():
    """With StudyOptions.elastic an arm's run ends where its rigid tip is, moved by its links'
    static deflection at its own end angles, from its own sizes: the frame FE model of that
    run's arm, to FE_STATIC (corners at ±3σ of 1 % bands, so each run differs)."""
    from crosslink.control import Control
    from crosslink.model import UncertainArm, run_tips

    arm = _two_links("aluminium", payload=8.0)
    wide = crosslink.Tolerances(dimension=crosslink.Band.symmetric(0.01),
                                length=crosslink.Band.symmetric(0.01))  # fmt: skip
    options = crosslink.StudyOptions(elastic=True, tolerances=wide)
    model = UncertainArm.planar(arm, MOTION, options, Control("pd"))
    _, values = model.corners()
    rng = np.random.default_rng(7)
    rows = values[rng.choice(len(values), 4, replace=False)]
    q = rng.uniform(-1.5, 1.5, (4, 2))  # any poses: the shift takes the run's end angles
    lengths = rows[:, [model.names.index("link1.length"), model.names.index("link2.length")]]
    shift = run_tips(arm, rows, lengths, q, options) - planar.tip_position(lengths, q)
    rigid = run_tips(arm, rows, lengths, q, dataclasses.replace(options, elastic=False))
    assert np.array_equal(rigid, planar.tip_position(lengths, q))
    for row, pose, got in zip(rows, q, shift, strict=True):
        own = _run_arm(arm, model.names, row)
        K, _, F, tip = frame_model(_frame_links(own), pose, own.payload_mass, own.gravity)
        want = _static_tip(K, F, tip)
        assert got == pytest.approx(want, rel=FE_STATIC, abs=FE_STATIC * np.hypot(*want))


def test_a_one_link_arm_s_elastic_shift_is_the_paper_arm_s():
    """The same link through the two doors (the arm's statics, the one-link closed form
    :func:`crosslink.study.elastic_shift`), at the same runs and angles."""
    from crosslink.model import run_tips
    from crosslink.study import elastic_shift, parameter_names

    sec = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    case = crosslink.PAPER_CASES[3]
    options = crosslink.StudyOptions(elastic=True, material="aluminium", density=2700.0,
                                     link_length=0.8)  # fmt: skip
    arm = planar.PlanarArm((planar.Link(sec, 0.8, "aluminium", 2700.0),), case.payload_mass,
                           case.gravity)  # fmt: skip
    rng = np.random.default_rng(3)
    dims = np.array(list(sec.dimensions.values()))
    runs = np.column_stack([dims * (1 + 0.02 * rng.standard_normal((6, len(dims)))),
                            0.8 * (1 + 0.02 * rng.standard_normal(6))])  # fmt: skip
    angles = rng.uniform(-1.5, 1.5, 6)
    got = (run_tips(arm, runs, runs[:, -1:], angles[:, None], options)
           - planar.tip_position(runs[:, -1:], angles[:, None]))  # fmt: skip
    paper = np.column_stack([runs, np.zeros(6)])  # the torque error's column
    assert len(parameter_names(sec, options.tolerances)) == paper.shape[1]
    want = elastic_shift(sec, case, paper, angles, options)
    assert got == pytest.approx(want, rel=CLOSED, abs=CLOSED * np.abs(want).max())


def test_an_elastic_arm_study_ends_where_its_model_says_and_bends_with_gravity():
    from crosslink.model import UncertainArm
    from crosslink.multilink import run_arm_study

    arm = _two_links("steel")
    options = crosslink.StudyOptions(elastic=True)
    study = run_arm_study(arm, MOTION, options)
    model = UncertainArm.planar(arm, MOTION, options)
    assert np.allclose(study.end_positions, model.tips(study.parameter_values), rtol=0,
                       atol=1e-12)  # the study's batch and the model's: one solver's rounding
    rigid = run_arm_study(arm, MOTION, crosslink.StudyOptions())
    sag = (study.end_positions - rigid.end_positions).mean(axis=0)
    nominal = arm_beam_measures(arm, MOTION).displacement
    assert sag == pytest.approx(nominal, rel=0.05)  # the runs' mean shift: the nominal's
    assert nominal[1] < 0  # towards the ground
    weightless = dataclasses.replace(arm, gravity=0.0)
    values = study.parameter_values[:8]
    flat = UncertainArm.planar(weightless, MOTION, options).tips(values)
    assert np.array_equal(flat, UncertainArm.planar(weightless, MOTION).tips(values))


def test_an_elastic_arm_s_complex_step_jacobian_is_its_central_difference():
    """The allocation's linear model takes the tip's Jacobian by the complex step, which must
    pass through the links' bending too."""
    from crosslink.model import UncertainArm

    arm = UncertainArm.planar(_two_links("aluminium"), MOTION, crosslink.StudyOptions(elastic=True))
    mean, sigma = arm.distribution()
    jac = arm.jacobian(mean)
    rigid = UncertainArm.planar(_two_links("aluminium"), MOTION).jacobian(mean)
    assert not np.allclose(jac, rigid, rtol=1e-3)  # the bending is in it
    for i in (0, 4, 5):  # a dimension of each link and a length
        h = np.zeros_like(mean)
        h[i] = 1e-4 * sigma[i] * 1e3
        central = (arm.tips((mean + h)[None, :]) - arm.tips((mean - h)[None, :]))[0] / (2 * h[i])
        assert jac[:, i] == pytest.approx(central, rel=1e-5, abs=1e-9 * np.abs(jac).max())
