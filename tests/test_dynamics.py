"""Trajectory, inverse dynamics and the batched forward dynamics, from first principles."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import crosslink
from crosslink.arm import (
    dh_transform,
    gravity_coefficient,
    joint_inertia,
    joint_inertia_from_pseudo_inertia,
    pseudo_inertia,
)
from crosslink.dynamics import nominal_torque, peak_torque
from crosslink.sections import in_plane_moments
from crosslink.trajectory import PEAK_NORMALISED_ACCELERATION, QuinticTrajectory

EXACT_ABS = 1e-12  # rad: batched integration vs the closed-form no-gravity solution
REFERENCE_ABS = 1e-8  # rad: batched vs a per-run solve_ivp at rtol 1e-10 (the bar)
NOMINAL_ABS = 1e-9  # m: the nominal run must land on the target


# -- trajectory -------------------------------------------------------------------------


def test_quintic_boundary_conditions():
    traj = QuinticTrajectory(np.pi / 3, 0.5)
    assert traj.position(0.0) == 0.0
    assert traj.position(0.5) == pytest.approx(np.pi / 3, rel=1e-15)
    for f in (traj.velocity, traj.acceleration):
        assert f(0.0) == 0.0
        assert f(0.5) == pytest.approx(0.0, abs=1e-12)


def test_quintic_derivatives_are_consistent():
    """Velocity and acceleration are the complex-step derivatives of position."""
    traj = QuinticTrajectory(1.1, 2.0)
    h = 1e-20
    for t in np.linspace(0.1, 1.9, 9):
        assert traj.velocity(t) == pytest.approx(traj.position(t + 1j * h).imag / h, rel=1e-13)
        assert traj.acceleration(t) == pytest.approx(traj.velocity(t + 1j * h).imag / h, rel=1e-13)


def test_peak_of_the_normalised_acceleration():
    traj = QuinticTrajectory(1.0, 1.0)
    s = np.linspace(0, 1, 100001)
    assert np.abs(traj.acceleration(s)).max() == pytest.approx(
        PEAK_NORMALISED_ACCELERATION, rel=1e-9
    )
    # without gravity, max|τ_nom| = M11 θf 10/√3 / T² exactly
    assert peak_torque(QuinticTrajectory(np.pi / 3, 0.5), 2.0, 0.0) == pytest.approx(
        2.0 * np.pi / 3 * PEAK_NORMALISED_ACCELERATION / 0.25, rel=1e-12
    )


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan, np.inf, 1e9])
def test_trajectory_rejects_bad_times(bad):
    with pytest.raises(crosslink.InvalidParameterError, match="motion_time"):
        QuinticTrajectory(1.0, bad)


# -- arm ---------------------------------------------------------------------------------


@pytest.mark.parametrize("theta", [0.0, 0.4, 2.5])
def test_joint_inertia_equals_the_trace_form_of_the_pseudo_inertia(theta):
    section = crosslink.PAPER_SECTIONS["solid_trapezoid"]
    props = section.properties
    i_y, i_z = in_plane_moments(props)
    j = pseudo_inertia(props.area, i_y, i_z, 0.5, 7850.0, 5.0)
    assert joint_inertia_from_pseudo_inertia(j, theta, 0.5) == pytest.approx(
        joint_inertia(props.area, i_y, 0.5, 7850.0, 5.0), rel=1e-14
    )
    assert j[0, 3] == pytest.approx(-7850.0 * props.area * 0.5**2 / 2)


def test_gravity_torque_is_minus_the_derivative_of_potential_energy():
    """G1 = dV/dθ with V = g (m y_com + m_p y_end), y from the DH transform."""
    props = crosslink.PAPER_SECTIONS["solid_circle"].properties
    m = 7850.0 * props.area * 0.5
    g = gravity_coefficient(props.area, 0.5, 7850.0, 5.0, 9.81)
    h = 1e-20
    for theta in (0.1, 0.7, 1.3):

        def potential(th):
            t = dh_transform(th, 0.5)
            com = t @ np.array([-0.25, 0, 0, 1])
            end = t @ np.array([0, 0, 0, 1])
            return 9.81 * (m * com[1] + 5.0 * end[1])

        # complex step through the DH matrix (np.array keeps complex entries)
        dv = potential(theta + 1j * h).imag / h
        assert g * np.cos(theta) == pytest.approx(dv, rel=1e-12)


# -- forward dynamics --------------------------------------------------------------------


def exact_no_gravity_angle(r: crosslink.CaseResult, model: str) -> np.ndarray:
    """θ(T) = θf M11/M11' (1 + δ) for relative errors; θf M11/M11' (1 + δ 10/√3/2) for peak."""
    names = r.parameter_names
    values = r.parameter_values
    dims = values[:, : len(names) - 2].T
    length, delta = values[:, -2], values[:, -1]
    props = r.section.formula(*dims)
    i_y, _ = in_plane_moments(props)
    run_m = joint_inertia(props[0], i_y, length, 7850.0, 0.0)
    nom_props = r.section.properties
    nom_m = joint_inertia(nom_props.area, in_plane_moments(nom_props)[0], 0.5, 7850.0, 0.0)
    factor = 1 + delta if model == "relative" else 1 + delta * PEAK_NORMALISED_ACCELERATION / 2
    return r.case.theta_final * nom_m / run_m * factor


@pytest.mark.parametrize("model", ["relative", "peak"])
def test_no_gravity_cases_match_the_exact_solution(model):
    result = crosslink.run_study(cases=[3, 4], torque_error=model)
    for r in result.results:
        np.testing.assert_allclose(
            r.end_angles, exact_no_gravity_angle(r, model), rtol=0, atol=EXACT_ABS
        )


def test_run_counts_are_two_to_the_n(paper_study):
    expected = {
        "solid_circle": 8,
        "hollow_circle": 16,
        "solid_rectangle": 16,
        "hollow_rectangle": 32,
        "solid_trapezoid": 32,
        "hollow_trapezoid": 64,
    }
    for r in paper_study.results:
        assert r.n_runs == expected[r.section_name] == 2**r.n_parameters
        assert len(np.unique(r.levels, axis=0)) == r.n_runs


def test_nominal_run_lands_on_the_target(paper_study):
    for r in paper_study.results:
        assert r.nominal_error < NOMINAL_ABS, (r.section_name, r.case_name)


def per_run_reference(r: crosslink.CaseResult, run: int) -> float:
    """θ(T) of one run from physical-time dynamics, one solve_ivp call at rtol 1e-10."""
    values = dict(zip(r.parameter_names, r.parameter_values[run], strict=True))
    case, traj = r.case, r.case.trajectory
    nom = r.section.properties
    m_nom = joint_inertia(nom.area, in_plane_moments(nom)[0], 0.5, 7850.0, case.payload_mass)
    g_nom = gravity_coefficient(nom.area, 0.5, 7850.0, case.payload_mass, case.gravity)
    sec = r.section.replace(**{k: values[k] for k in r.section.dimension_names()})
    p = sec.properties
    l = values["link_length"]
    m_run = joint_inertia(p.area, in_plane_moments(p)[0], l, 7850.0, case.payload_mass)
    g_run = gravity_coefficient(p.area, l, 7850.0, case.payload_mass, case.gravity)

    def rhs(t, y):
        tau = (1 + values["torque_error"]) * nominal_torque(traj, m_nom, g_nom, t)
        return [y[1], (tau - g_run * np.cos(y[0])) / m_run]

    sol = solve_ivp(rhs, (0, case.motion_time), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12)
    return sol.y[0, -1]


@pytest.mark.parametrize("case_id", ["1", "2", "3", "4"])
def test_batched_integration_matches_a_per_run_reference(paper_study, case_id):
    worst = 0.0
    for r in paper_study.results:
        if r.case_name != case_id:
            continue
        for run in range(r.n_runs):
            worst = max(worst, abs(per_run_reference(r, run) - r.end_angles[run]))
    assert worst < REFERENCE_ABS


def test_a_loose_tolerance_inflates_the_mpd():
    """MATLAB ode45's default (RK45, RelTol 1e-3) is far too loose for an MPD of 1e-5 m."""
    tight = crosslink.run_study(sections=["solid_circle"], cases=[1])
    loose = crosslink.run_study(
        sections=["solid_circle"], cases=[1], solver=crosslink.SolverOptions("RK45", 1e-3, 1e-6)
    )
    t, lo = tight.results[0], loose.results[0]
    assert lo.nominal_error > 1e3 * t.nominal_error
    assert abs(lo.measures.mpd - t.measures.mpd) > 0.1 * t.measures.mpd


def _solver_patched(monkeypatch, step):
    """Replace DOP853 in crosslink's solver table by a subclass whose step() is ``step``."""
    import crosslink.dynamics as dyn

    real = dyn._solver_class("DOP853")
    patched = type("Patched", (real,), {"step": lambda self: step(self, real)})
    own = dyn._solver_class
    monkeypatch.setattr(dyn, "_solver_class",
                        lambda method: patched if method == "DOP853" else own(method))  # fmt: skip


def test_integration_failure_names_the_section_and_case(monkeypatch):
    def failing(self, real):
        if len(self.y) >= 2 * 17:  # the whole batch, or hollow_circle's 16 runs + nominal
            self.status = "failed"
            return "step size fell below the limit"
        return real.step(self)

    _solver_patched(monkeypatch, failing)
    with pytest.raises(crosslink.IntegrationError, match=r"hollow_circle in case 2: .*step size"):
        crosslink.run_study(sections=["solid_circle", "hollow_circle"], cases=[2])


def test_non_finite_angles_are_an_error_not_a_nan(monkeypatch):
    def poisoned(self, real):
        message = real.step(self)
        if self.status == "finished":
            self.y[0] = np.nan
        return message

    _solver_patched(monkeypatch, poisoned)
    with pytest.raises(crosslink.IntegrationError, match=r"solid_circle in case 1: .*non-finite"):
        crosslink.run_study(sections=["solid_circle"], cases=[1])


def test_history_is_available_for_plots():
    from crosslink.dynamics import integrate_batch, run_coefficients

    case = crosslink.PAPER_CASES[3]
    traj = case.trajectory
    coeffs = run_coefficients(traj, 1.0, 0.0, np.array([1.0, 2.0]), np.zeros(2), np.zeros(2))
    s = np.linspace(0, 1, 11)
    end, hist = integrate_batch(coeffs, s_eval=s)
    np.testing.assert_allclose(hist[0], traj.position(s * case.motion_time), atol=1e-13)
    np.testing.assert_allclose(hist[1], traj.position(s * case.motion_time) / 2, atol=1e-13)
    assert end[1] == pytest.approx(np.pi / 6, abs=1e-13)
    with pytest.raises(crosslink.InvalidParameterError, match="s_eval"):
        integrate_batch(coeffs, s_eval=[0.0, 2.0])


# -- bounded resources (issue 10, item 1) ----------------------------------------------------
#: The worst memory case of the issue: RK23 at its tightest tolerances over a 100 s motion,
#: stopped by the time limit. It peaked at 3.1 GB with solve_ivp keeping every step.
WORST_MEMORY = ["study", "--solver", "RK23", "--rtol", "1e-13", "--atol", "1e-300",
                "--motion-time", "100", "--time-limit", "8"]  # fmt: skip
#: The stated bound of one command's peak resident memory [bytes]; imports alone take ~190 MB.
PEAK_RSS_BOUND = 500e6


@pytest.mark.slow
def test_the_worst_memory_case_stays_bounded_and_stops_with_a_clear_error():
    import subprocess
    import sys

    # The peak of this process's own memory: VmHWM, the high-water mark of its address
    # space. Not getrusage's ru_maxrss, which Linux carries over from before execve, so it
    # counted the forking pytest process (620 MB late in a full run, 144 MB alone).
    code = (
        "import re, sys\n"
        "from crosslink.cli import main\n"
        f"status = main({WORST_MEMORY!r})\n"
        "status_text = open('/proc/self/status').read()\n"
        "kb = int(re.search(r'VmHWM:\\s*(\\d+) kB', status_text).group(1))\n"
        "print(kb * 1024, file=sys.stderr)\n"
        "sys.exit(status)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    *lines, peak = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, proc.stderr
    assert lines == [
        "crosslink study: error: The forward dynamics of 696 runs took longer than the time "
        "limit of 8 s (solver.time_limit) and was stopped. Shorten the motion time, loosen "
        "the solver tolerances, or raise the limit."
    ]
    assert float(peak) < PEAK_RSS_BOUND, f"peak RSS {float(peak) / 1e6:.0f} MB"


def test_the_step_cap_stops_an_integration_with_a_clear_error():
    solver = crosslink.SolverOptions(max_steps=10)
    with pytest.raises(crosslink.ComputationTimeout, match=r"more than 10 solver steps .*steps"):
        crosslink.run_study(["solid_circle"], [1], solver=solver)
    # the default study needs 39 steps, far from the default cap
    assert crosslink.run_study(["solid_circle"], [1], solver=crosslink.SolverOptions(max_steps=60))


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"time_limit": 601.0}, r"solver\.time_limit = 601 .*<= 600 s"),
        ({"max_steps": 0}, r"solver\.max_steps = 0 .*1 to 10,000,000"),
        ({"max_steps": 2.5}, r"solver\.max_steps = 2\.5"),
        ({"max_steps": True}, r"solver\.max_steps = True"),
    ],
)
def test_solver_caps_are_bounded(kwargs, needle):
    with pytest.raises(crosslink.InvalidParameterError, match=needle):
        crosslink.SolverOptions(**kwargs)


@pytest.mark.parametrize("method", ["DOP853", "RK45", "RK23"])
def test_stepping_gives_solve_ivps_end_state_to_the_last_bit(method):
    """The stepper is driven as solve_ivp drives it, so its end state is the same floats."""
    from scipy.integrate import solve_ivp

    from crosslink.dynamics import integrate_batch, run_coefficients
    from crosslink.trajectory import normalised_acceleration, normalised_position

    case = crosslink.PAPER_CASES[1]
    runs = np.array([0.9, 1.0, 1.1])
    delta = np.array([0, 1e-3, -1e-3])
    coeffs = run_coefficients(case.trajectory, 1.0, 2.0, runs, 2.0 * runs, delta)
    solver = crosslink.SolverOptions(method, 1e-9, 1e-12)
    end, _ = integrate_batch(coeffs, solver)

    def rhs(s, y):
        n = len(runs)
        q, qdd = normalised_position(s), normalised_acceleration(s)
        acc = (coeffs.A * qdd + coeffs.B * np.cos(coeffs.theta_final * q) - coeffs.C * np.cos(y[:n])
               + coeffs.D)  # fmt: skip
        return np.concatenate([y[n:], acc])

    ref = solve_ivp(rhs, (0, 1), np.zeros(6), method=method, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(end, ref.y[:3, -1], rtol=1e-15, atol=0)
