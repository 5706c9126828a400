"""Planar arms of one to three links: the worst-case study, open loop and under PD."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import crosslink
from crosslink import multilink as ml
from crosslink import planar
from crosslink.presets import example_section

ANGLE_ABS = 1e-8  # rad: the batch against a tight per-run solve_ivp (the bound)
SIX = dict(crosslink.PAPER_SECTIONS)


def arm_of(*kinds: str, payload: float = 5.0, gravity: float = 9.81, length: float = 0.5):
    return planar.PlanarArm(tuple(planar.Link(example_section(k), length) for k in kinds),
                            payload, gravity)  # fmt: skip


def test_one_link_is_the_one_link_study_to_the_last_bit():
    arm = arm_of("hollow_trapezoid")
    r = ml.run_arm_study(arm, ml.JointMotion((math.pi / 3,), 0.5))
    paper = crosslink.run_study(["hollow_trapezoid"], [1]).results[0]
    assert r.measures == paper.measures
    assert np.array_equal(r.end_positions, paper.end_positions)
    assert r.parameter_names == ("link1.a", "link1.b", "link1.h", "link1.t", "link1.length",
                                 "joint1.torque")  # fmt: skip


def test_the_batch_integrator_for_one_link_agrees_with_the_one_link_dynamics():
    """The general path (PD switched off by zero gains would not do: call it directly)."""
    arm = arm_of("solid_rectangle")
    motion = ml.JointMotion((math.pi / 3,), 0.5)
    paper = crosslink.run_study(["solid_rectangle"], [1]).results[0]
    values = np.vstack([paper.parameter_values, paper.nominal_values])
    runs = ml._run_parameters(arm, values)
    end = ml._integrate(runs, arm.parameters(), motion, values[:, -1:], crosslink.StudyOptions(),
                        ml.Control(), None, None)  # fmt: skip
    assert np.max(np.abs(end[:-1, 0] - paper.end_angles)) <= ANGLE_ABS


ARMS = [(("hollow_trapezoid", "i_beam"), (1.0, -0.5)),
        (("tee", "solid_circle", "angle"), (0.8, 0.4, -0.3))]  # fmt: skip


@pytest.mark.parametrize(("kinds", "targets"), ARMS)
@pytest.mark.parametrize("control", [ml.Control(), ml.Control("pd", bandwidth=20.0)])
def test_the_batch_agrees_with_a_per_run_solve_ivp(kinds, targets, control):
    arm = arm_of(*kinds)
    motion = ml.JointMotion(targets, 0.6)
    r = ml.run_arm_study(arm, motion, control=control)
    n = arm.n
    p_nom = arm.parameters()
    kp, kd = r.gains if r.gains is not None else (None, None)
    picked = np.linspace(0, len(r.levels) - 1, 6).astype(int)
    for k in picked:
        one = ml._run_parameters(arm, r.parameter_values[k : k + 1])
        delta = r.parameter_values[k, -n:]

        def rhs(t, y, one=one, delta=delta):
            q_d, qd_d, qdd_d = motion.at(t / motion.motion_time)
            u = planar.inverse_dynamics(p_nom, q_d, qd_d, qdd_d)
            if kp is not None:
                u = u + kp @ (q_d - y[:n]) + kd @ (qd_d - y[n:])
            tau = (1 + delta) * u
            qdd = planar.forward_dynamics(one, y[None, :n], y[None, n:], tau[None])
            return np.concatenate([y[n:], qdd[0]])

        sol = solve_ivp(rhs, (0, motion.motion_time), np.zeros(2 * n), method="DOP853",
                        rtol=1e-12, atol=1e-14)  # fmt: skip
        assert np.max(np.abs(sol.y[:n, -1] - r.end_joint_angles[k])) <= ANGLE_ABS


def test_pd_makes_case_2_meaningful():
    """Open loop, the paper's case 2 arm falls over; under PD it reaches its target."""
    arm = arm_of("hollow_circle")
    motion = ml.JointMotion((math.pi / 3,), 2.0)
    open_loop = ml.run_arm_study(arm, motion)
    closed = ml.run_arm_study(arm, motion, control=ml.Control("pd"))
    assert "gravity makes it unstable" in open_loop.validity.warning
    assert closed.validity.warning == ""
    assert closed.measures.mpd < 1e-3 * open_loop.measures.mpd
    assert np.max(np.abs(closed.end_joint_angles - math.pi / 3)) < 1e-4  # stable: it arrives
    kp, kd = closed.gains
    inertia = planar.mass_matrix(arm.parameters(), [0.0])
    assert np.allclose(kp, (2 * math.pi * 5) ** 2 * inertia, rtol=1e-14)
    assert np.allclose(kd, 2 * 2 * math.pi * 5 * inertia, rtol=1e-14)


def test_the_minor_axis_grows_with_a_second_link():
    """The paper's expectation: with several links the ellipse broadens along its minor axis."""
    motion1, motion2 = ml.JointMotion((math.pi / 3,), 0.5), ml.JointMotion((math.pi / 3, 0.0), 0.5)
    one = ml.arm_table(ml.compare_link_sections(arm_of("solid_circle"), 1, SIX, motion1))
    two = ml.arm_table(ml.compare_link_sections(arm_of("solid_circle", "solid_circle"), 1, SIX,
                                                motion2))  # fmt: skip
    assert list(one["arm"]) == list(SIX) and set(two["n_links"]) == {2}
    assert list(two["link1_section"]) == list(SIX) and set(two["link2_section"]) == {"solid_circle"}
    assert np.all(two["axis_ratio"].to_numpy() > 1.3 * one["axis_ratio"].to_numpy())


def test_the_peak_torque_model_offsets_by_a_fraction_of_each_joints_peak():
    arm = arm_of("i_beam", "i_beam")
    motion = ml.JointMotion((0.9, -0.4), 0.5)
    peaks = ml._peak_torques(arm.parameters(), motion)
    s = np.linspace(0, 1, 20_001)
    dense = np.abs(planar.inverse_dynamics(arm.parameters(), *motion.at(s))).max(axis=0)
    assert np.all(peaks >= dense * (1 - 1e-9)) and np.allclose(peaks, dense, rtol=1e-6)
    r = ml.run_arm_study(arm, motion, crosslink.StudyOptions(torque_error="peak"))
    assert r.measures.mpd > 0 and len(r.levels) == 2**12


def test_elbow_angles_put_the_tip_on_the_point():
    for elbow in ("up", "down"):
        q = ml.elbow_angles((0.5, 0.3), 0.4, 0.5, elbow)
        assert np.allclose(planar.tip_position([0.5, 0.3], q), [0.4, 0.5], atol=1e-15)
        assert (q[1] < 0) == (elbow == "up")


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (lambda: ml.elbow_angles((0.5, 0.3), 2.0, 0.0), "tip target = (2.0, 0.0) is invalid"),
        (lambda: ml.elbow_angles((0.5, 0.3), 0.1, 0.0), "a point from 0.2 to 0.8 m"),
        (lambda: ml.elbow_angles((0.5, 0.3), 0.4, 0.5, "left"), "elbow = 'left'"),
        (lambda: ml.JointMotion(()), "motion.targets = () is invalid: must be 1 to 3 angles"),
        (lambda: ml.JointMotion((1.0, 7.0)), "motion.targets[2] = 7"),
        (lambda: ml.JointMotion((1.0,), 0.0), "motion.motion_time = 0"),
        (lambda: ml.JointMotion((1.0,), start=(0.0, 0.0)), "1 angles, one per target"),
        (lambda: ml.Control("lqr"), "control.kind = 'lqr'"),
        (lambda: ml.Control("pd", bandwidth=-1), "control.bandwidth = -1"),
        (lambda: ml.Control("pd", feedforward=1), "control.feedforward = 1"),
        (lambda: ml.run_arm_study(arm_of("tee"), ml.JointMotion((1.0, 0.0))),
         "must be a JointMotion with 1 targets"),
        (lambda: ml.run_arm_study("arm", ml.JointMotion((1.0,))), "arm = 'arm'"),
        (lambda: ml.run_arm_study(arm_of("hollow_trapezoid", "hollow_trapezoid",
                                         "hollow_trapezoid"), ml.JointMotion((1.0, 0.0, 0.0))),
         "n_parameters = 18 is invalid: must be an integer from 1 to 16"),
        (lambda: ml.compare_link_sections(arm_of("tee"), 2, SIX, ml.JointMotion((1.0,))),
         "link = 2 is invalid: must be a link number from 1 to 1"),
    ],
)  # fmt: skip
def test_bad_input_is_named(call, expected):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        call()
    assert expected in str(err.value)


# -- the other propagation methods ---------------------------------------------------------
TWO = arm_of("hollow_rectangle", "i_beam")
MOTION = ml.JointMotion((1.0, 0.5), 0.5)


def test_the_methods_agree_on_a_nearly_linear_arm():
    """Statistical methods estimate J Σ Jᵀ; the worst case k² J Σ Jᵀ (k = 3), see propagation."""
    got = {m: ml.propagate_arm(TWO, MOTION, m, 2048, 7) for m in ml.METHODS}
    linear = np.array(got["linear"].measures.covariance)
    for m in ("monte-carlo", "sobol", "unscented"):
        cov = np.array(got[m].measures.covariance)
        tolerance = 0.1 if m == "monte-carlo" else 0.02  # MC: 2048 samples, ~3 % per entry
        assert np.allclose(cov, linear, rtol=tolerance, atol=tolerance * np.abs(linear).max()), m
    worst = np.array(got["worst-case"].measures.covariance)
    n = got["worst-case"].n_runs
    scale = 0.05 * 9 * np.abs(linear).max()
    assert np.allclose(worst, 9 * linear * n / (n - 1), rtol=0.05, atol=scale)
    p = len(ml.parameter_names(TWO))  # 3 + 4 dimensions, 2 lengths, 2 torques
    assert p == 11 and got["linear"].n_runs == p + 1 and got["unscented"].n_runs == 2 * p + 1


def test_the_sobol_error_is_the_spread_of_its_scramblings():
    """Randomised QMC: over independent seeds, the MPP scatters as the reported error says."""
    results = [ml.propagate_arm(TWO, MOTION, "sobol", 512, seed) for seed in range(12)]
    mpps = np.array([r.measures.mpp for r in results])
    observed = math.sqrt(np.sum(np.var(mpps, axis=0, ddof=1)))
    reported = float(np.mean([r.mpp_std_error for r in results]))
    assert 0.4 < observed / reported < 2.5
    mc = ml.propagate_arm(TWO, MOTION, "monte-carlo", 512, 0)
    assert mc.mpp_std_error > 5 * reported  # the plain bound overstates a QMC error by far


@pytest.mark.parametrize(
    ("kwargs", "expected"),
    [
        ({"method": "kriging"}, "method = 'kriging' is invalid"),
        ({"method": "monte-carlo", "samples": 1}, "samples = 1 is invalid: must be an integer"),
        ({"method": "sobol", "samples": 100}, "samples = 100 is invalid: must be a multiple of 8"),
        ({"method": "monte-carlo", "seed": -1}, "seed = -1 is invalid"),
        ({"method": "monte-carlo", "options": crosslink.StudyOptions(
            tolerances=crosslink.Tolerances(length=crosslink.Band(-0.9, 0.9), sigma_level=0.5,
                                            worst_case_level=0.5))},
         "samples' is invalid: must be narrow enough that every sampled dimension"),
    ],
)  # fmt: skip
def test_propagate_arm_refuses_bad_input(kwargs, expected):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        ml.propagate_arm(TWO, MOTION, **kwargs)
    assert expected in str(err.value)
