"""Arm dynamics against Peter Corke's Robotics Toolbox for Python (roboticstoolbox-python 1.5).

Source: P. Corke and J. Haviland, "Not your grandmother's toolbox -- the Robotics Toolbox
reinvented for Python", ICRA 2021, doi:10.1109/ICRA48506.2021.9561366. ``DHRobot.rne`` is a
recursive Newton-Euler implementation (in C) written independently of our Lagrange-Euler
pseudo-inertia form, and ``DHRobot.inertia`` its joint-space inertia.

The link and the payload are lumped into one rigid body (composite centre of mass and
parallel-axis inertia), because the toolbox's ``payload()`` replaces the last link's mass
instead of adding to it. ``accel``/``fdyn`` fail for one-joint robots under numpy 2, so the
forward dynamics is checked with our own tight solve_ivp loop built on the toolbox's ``rne``.
"""

import numpy as np
import pytest
from roboticstoolbox import DHRobot, RevoluteDH
from scipy.integrate import solve_ivp

import crosslink
from crosslink.arm import gravity_coefficient, joint_inertia
from crosslink.dynamics import nominal_torque
from crosslink.sections import in_plane_moments

REL = 1e-12  # two exact formulations agree to round-off
ANGLE_ABS = 1e-8  # rad: end angles of two tight integrations of two dynamics models


def lumped_robot(section, link_length, density, payload_mass, gravity, in_plane="height"):
    """One-link DHRobot with link and payload as one rigid body."""
    props = section.properties
    i_y, i_z = in_plane_moments(props, in_plane)
    l = link_length
    m = density * props.area * l
    total = m + payload_mass
    c = -m * l / 2 / total  # composite COM on the link's x axis, frame 1 at the distal end
    # Inertia of the rod about its own COM (x along the link), then parallel axes to c.
    ixx = density * l * (i_y + i_z)
    iyy = m * l**2 / 12 + density * l * i_z + m * (-l / 2 - c) ** 2 + payload_mass * c**2
    izz = m * l**2 / 12 + density * l * i_y + m * (-l / 2 - c) ** 2 + payload_mass * c**2
    link = RevoluteDH(a=l, m=total, r=[c, 0, 0], I=[ixx, iyy, izz, 0, 0, 0])
    return DHRobot([link], gravity=[0, -gravity, 0])


@pytest.mark.parametrize("name", list(crosslink.PAPER_SECTIONS))
@pytest.mark.parametrize("case_id", [1, 3])
def test_inverse_dynamics_matches_newton_euler(name, case_id):
    section = crosslink.PAPER_SECTIONS[name]
    case = crosslink.PAPER_CASES[case_id]
    l, rho = 0.5, 7850.0
    robot = lumped_robot(section, l, rho, case.payload_mass, case.gravity)
    props = section.properties
    i_y, _ = in_plane_moments(props)
    m11 = joint_inertia(props.area, i_y, l, rho, case.payload_mass)
    g = gravity_coefficient(props.area, l, rho, case.payload_mass, case.gravity)
    traj = case.trajectory
    for t in np.linspace(0, case.motion_time, 7):
        q, qd, qdd = traj.position(t), traj.velocity(t), traj.acceleration(t)
        tau_rne = robot.rne([q], [qd], [qdd])[0]
        assert nominal_torque(traj, m11, g, t) == pytest.approx(tau_rne, rel=REL, abs=1e-12)
        assert robot.inertia([q])[0, 0] == pytest.approx(m11, rel=REL)


def test_in_plane_axis_changes_which_moment_the_toolbox_sees():
    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    props = section.properties
    for axis in ("height", "width"):
        robot = lumped_robot(section, 0.5, 7850.0, 0.0, 0.0, axis)
        i_y, _ = in_plane_moments(props, axis)
        assert robot.inertia([0.2])[0, 0] == pytest.approx(
            joint_inertia(props.area, i_y, 0.5, 7850.0, 0.0), rel=REL
        )


@pytest.mark.parametrize("case_id", [1, 2, 3])
def test_forward_dynamics_matches_an_rne_based_integration(case_id):
    """Pick worst-case runs; re-simulate each with the toolbox's rne as the model."""
    name = "hollow_rectangle"
    result = crosslink.run_study(sections=[name], cases=[case_id])
    r = result.get(name, case_id)
    case = r.case
    nominal = lumped_robot(r.section, 0.5, 7850.0, case.payload_mass, case.gravity)
    traj = case.trajectory

    def tau_nom(t):
        return nominal.rne([traj.position(t)], [traj.velocity(t)], [traj.acceleration(t)])[0]

    for run in (0, 13, r.n_runs - 1):
        values = dict(zip(r.parameter_names, r.parameter_values[run], strict=True))
        section = r.section.replace(**{k: values[k] for k in r.section.dimension_names()})
        robot = lumped_robot(
            section, values["link_length"], 7850.0, case.payload_mass, case.gravity
        )
        delta = values["torque_error"]

        def rhs(t, y, robot=robot, delta=delta):
            tau = (1 + delta) * tau_nom(t)
            bias = robot.rne([y[0]], [y[1]], [0.0])[0]
            return [y[1], (tau - bias) / robot.inertia([y[0]])[0, 0]]

        sol = solve_ivp(
            rhs, (0, case.motion_time), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-14
        )
        assert sol.y[0, -1] == pytest.approx(r.end_angles[run], abs=ANGLE_ABS)
