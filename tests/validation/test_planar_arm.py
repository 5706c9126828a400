"""Planar arms of two and three links against roboticstoolbox-python's Newton–Euler.

Each ``DHRobot`` is built from the same links, written out here: a ``RevoluteDH(a=l)`` per
link, frame i at the link's distal end (so its centre of mass at x = −l/2), the payload
lumped into the last link (composite centre of mass, parallel axes), since the toolbox's
``payload()`` is reported to misplace it (its issues #134, #638).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from roboticstoolbox import DHRobot, RevoluteDH
from scipy.integrate import solve_ivp

import crosslink
from crosslink import planar
from crosslink.arm import gravity_coefficient, joint_inertia
from crosslink.presets import example_section
from crosslink.sections import SECTION_TYPES, in_plane_moments

RNE_REL = 1e-10  # the bound: two exact formulations, to round-off
ENERGY_REL = 1e-9  # drift of ½q̇ᵀMq̇ + V over a tight DOP853 integration (rtol 1e-12)
FAMILIES = sorted(k for k in SECTION_TYPES if k != "polygon")


def toolbox_robot(arm: planar.PlanarArm) -> DHRobot:
    links = []
    for k, link in enumerate(arm.links):
        m, l, i_c = link.mass, link.length, link.rotary_inertia
        m_p = arm.payload_mass if k == arm.n - 1 else 0.0
        total = m + m_p
        c = -m * l / 2 / total  # composite centre of mass on the link's axis
        izz = i_c + m * (-l / 2 - c) ** 2 + m_p * c**2
        links.append(RevoluteDH(a=l, m=total, r=[c, 0, 0], I=[izz, izz, izz, 0, 0, 0]))
    return DHRobot(links, gravity=[0, -arm.gravity, 0])


def random_arm(draw, n: int) -> planar.PlanarArm:
    links = []
    for _ in range(n):
        kind = draw(st.sampled_from(FAMILIES))
        links.append(planar.Link(example_section(kind), draw(st.floats(0.1, 1.0)),
                                 draw(st.sampled_from(list(crosslink.MATERIALS)))))  # fmt: skip
    payload, gravity = draw(st.floats(0.0, 10.0)), draw(st.sampled_from([0.0, 9.81]))
    return planar.PlanarArm(tuple(links), payload, gravity)


@st.composite
def arms_and_states(draw):
    n = draw(st.sampled_from([2, 3]))
    arm = random_arm(draw, n)
    state = [np.array(draw(st.lists(st.floats(-3.0, 3.0), min_size=n, max_size=n)))
             for _ in range(3)]  # fmt: skip
    return arm, *state


def close(a, b, rel=RNE_REL, floor=0.0):
    """|a − b| <= rel × the larger of max|b| and ``floor`` (the quantity's own scale, for
    entries that are zero in exact arithmetic and round-off in one of the two)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.max(np.abs(b)), floor, 1e-300)
    return np.max(np.abs(a - b)) <= rel * scale


@settings(max_examples=60, deadline=None)
@given(arms_and_states())
def test_m_c_g_and_inverse_dynamics_agree_with_newton_euler(data):
    arm, q, qd, qdd = data
    robot, p = toolbox_robot(arm), arm.parameters()
    inertia, speed = p.mu.max(), np.abs(qd).max()
    weight = 9.81 * p.nu.max()
    assert close(planar.mass_matrix(p, q), robot.inertia(q), floor=inertia)
    assert close(planar.gravity_torque(p, q), robot.gravload(q), floor=weight)
    assert close(planar.coriolis_matrix(p, q, qd), robot.coriolis(q, qd), floor=inertia * speed)
    assert close(planar.velocity_torque(p, q, qd), robot.coriolis(q, qd) @ qd,
                 floor=inertia * speed**2)  # fmt: skip
    floor = inertia * (np.abs(qdd).max() + speed**2) + weight
    assert close(planar.inverse_dynamics(p, q, qd, qdd), robot.rne(q, qd, qdd), floor=floor)


@settings(max_examples=30, deadline=None)
@given(arms_and_states())
def test_tip_and_jacobian_agree_with_the_toolbox(data):
    arm, q, _, _ = data
    robot, p = toolbox_robot(arm), arm.parameters()
    reach = p.lengths.sum()
    assert close(planar.tip_position(p.lengths, q), robot.fkine(q).t[:2], 1e-12, reach)
    assert close(planar.jacobian(p.lengths, q), robot.jacob0(q)[:2], 1e-12, reach)


def test_one_link_is_the_papers_arm():
    section = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    arm = planar.PlanarArm((planar.Link(section, 0.5),), 5.0, 9.81)
    p = arm.parameters()
    i_y, _ = in_plane_moments(section.properties)
    m11 = joint_inertia(section.area, i_y, 0.5, 7850.0, 5.0)
    g = gravity_coefficient(section.area, 0.5, 7850.0, 5.0, 9.81)
    assert planar.mass_matrix(p, [0.3])[0, 0] == pytest.approx(m11, rel=1e-14)
    assert planar.gravity_torque(p, [0.3])[0] == pytest.approx(g * np.cos(0.3), rel=1e-14)
    assert planar.velocity_torque(p, [0.3], [2.0])[0] == 0.0


def test_batches_broadcast_over_runs():
    """One arm per run (perturbed lengths), one state per run: as the runs one by one."""
    arm = planar.PlanarArm((planar.Link(example_section("i_beam"), 0.4),
                            planar.Link(example_section("hollow_circle"), 0.3)), 2.0)  # fmt: skip
    rng = np.random.default_rng(3)
    lengths = np.array([0.4, 0.3]) * (1 + rng.uniform(-0.01, 0.01, (5, 2)))
    masses = np.array([l.mass for l in arm.links]) * lengths / np.array([0.4, 0.3])
    inertias = np.array([l.rotary_inertia for l in arm.links])[None].repeat(5, 0)
    batch = planar.ArmParameters.of(masses, lengths, inertias, 2.0, 9.81)
    q, qd, tau = rng.normal(size=(3, 5, 2))
    qdd = planar.forward_dynamics(batch, q, qd, tau)
    for k in range(5):
        one = planar.ArmParameters.of(masses[k], lengths[k], inertias[k], 2.0, 9.81)
        assert close(planar.forward_dynamics(one, q[k], qd[k], tau[k]), qdd[k], rel=1e-13)
        assert close(planar.inverse_dynamics(one, q[k], qd[k], qdd[k]), tau[k], rel=1e-11)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("gravity", [0.0, 9.81])
def test_energy_is_conserved_without_torque_and_damping(n, gravity):
    kinds = ["hollow_rectangle", "i_beam", "polygon"][:n]
    arm = planar.PlanarArm(tuple(planar.Link(example_section(k), 0.3 + 0.1 * j)
                                 for j, k in enumerate(kinds)), 1.5, gravity)  # fmt: skip
    p = arm.parameters()

    def rhs(_, y):
        return np.concatenate([y[n:], planar.forward_dynamics(p, y[:n], y[n:], np.zeros(n))])

    y0 = np.concatenate([np.linspace(0.3, -0.5, n), np.linspace(1.0, -2.0, n)])
    sol = solve_ivp(rhs, (0, 2.0), y0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    energy = [planar.kinetic_energy(p, y[:n], y[n:]) + planar.potential_energy(p, y[:n])
              for y in sol.sol(np.linspace(0, 2.0, 50)).T]  # fmt: skip
    scale = max(abs(energy[0]), planar.kinetic_energy(p, y0[:n], y0[n:]))
    assert np.ptp(energy) <= ENERGY_REL * scale


@pytest.mark.parametrize("n", [2, 3])
def test_forward_dynamics_agree_with_an_rne_integration(n):
    """The toolbox's rne as the model of a per-run solve_ivp: the same end angles to 1e-8 rad."""
    kinds = ["solid_circle", "tee", "hollow_trapezoid"][:n]
    arm = planar.PlanarArm(tuple(planar.Link(example_section(k), 0.35) for k in kinds), 3.0)
    robot, p = toolbox_robot(arm), arm.parameters()
    tau = np.linspace(40.0, 5.0, n)

    def ours(_, y):
        return np.concatenate([y[n:], planar.forward_dynamics(p, y[:n], y[n:], tau)])

    def theirs(_, y):
        m = robot.inertia(y[:n])
        bias = robot.rne(y[:n], y[n:], np.zeros(n))
        return np.concatenate([y[n:], np.linalg.solve(m, tau - bias)])

    y0 = np.zeros(2 * n)
    a = solve_ivp(ours, (0, 0.5), y0, method="DOP853", rtol=1e-12, atol=1e-14)
    b = solve_ivp(theirs, (0, 0.5), y0, method="DOP853", rtol=1e-12, atol=1e-14)
    assert np.max(np.abs(a.y[:n, -1] - b.y[:n, -1])) <= 1e-8


def test_a_bad_arm_is_named():
    link = planar.Link(example_section("i_beam"))
    cases = [
        (lambda: planar.PlanarArm(()), "arm.links = () is invalid: must be 1 to 3 Link"),
        (lambda: planar.PlanarArm((link,) * 4), "1 to 3 Link objects"),
        (lambda: planar.PlanarArm((link, "x")), "arm.links[2] = 'x' is invalid: must be a Link"),
        (lambda: planar.PlanarArm((link,), payload_mass=-1), "arm.payload_mass = -1"),
        (lambda: planar.Link("x"), "link.section = 'x' is invalid: must be a Section"),
        (lambda: planar.Link(example_section("tee"), 0.0), "link.length = 0"),
        (lambda: planar.Link(example_section("tee"), material="wood"), "material = 'wood'"),
        (lambda: planar.Link(example_section("tee"), in_plane_axis="z"), "link.in_plane_axis"),
    ]
    for make, expected in cases:
        with pytest.raises(crosslink.InvalidParameterError) as err:
            make()
        assert expected in str(err.value)


@pytest.mark.parametrize("batch", [(), (4,), (2, 3)])
@pytest.mark.parametrize("n", [1, 2, 3])
def test_every_function_keeps_the_batch_shape(batch, n):
    """Regression: one arm's inverse dynamics came back as (1, n), not (n,)."""
    kinds = ["i_beam", "tee", "polygon"][:n]
    arm = planar.PlanarArm(tuple(planar.Link(example_section(k)) for k in kinds), 1.0)
    p = arm.parameters()
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.normal(size=(3, *batch, n))
    for f, args, shape in [
        (planar.mass_matrix, (q,), (*batch, n, n)),
        (planar.coriolis_matrix, (q, qd), (*batch, n, n)),
        (planar.velocity_torque, (q, qd), (*batch, n)),
        (planar.gravity_torque, (q,), (*batch, n)),
        (planar.inverse_dynamics, (q, qd, qdd), (*batch, n)),
        (planar.forward_dynamics, (q, qd, qdd), (*batch, n)),
        (planar.kinetic_energy, (q, qd), batch),
        (planar.potential_energy, (q,), batch),
    ]:
        assert np.shape(f(p, *args)) == shape, f.__name__
    assert planar.normalised_acceleration(p, q, qd, qdd, 0.5).shape == (*batch, n)
    assert planar.tip_position(p.lengths, q).shape == (*batch, 2)
    assert planar.jacobian(p.lengths, q).shape == (*batch, 2, n)
