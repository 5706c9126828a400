"""Planar arms of one to three links: the worst-case study, open loop and under PD."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import crosslink
from crosslink import control, planar
from crosslink import multilink as ml
from crosslink.dynamics import SolverOptions
from crosslink.model import UncertainArm, arm_parameter_names, run_parameters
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
    runs = run_parameters(arm, values)
    end = control.integrate_arm(runs, arm.parameters(), motion, values[:, -1:], SolverOptions(),
                        ml.Control(), None, None)  # fmt: skip
    assert np.max(np.abs(end[:-1, 0] - paper.end_angles)) <= ANGLE_ABS


ARMS = [(("hollow_trapezoid", "i_beam"), (1.0, -0.5)),
        (("tee", "solid_circle", "angle"), (0.8, 0.4, -0.3))]  # fmt: skip


@pytest.mark.slow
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
        one = run_parameters(arm, r.parameter_values[k : k + 1])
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
    assert list(one["section"]) == list(SIX) and set(two["n_links"]) == {2}
    assert list(two["link1_section"]) == list(SIX) and set(two["link2_section"]) == {"solid_circle"}
    assert np.all(two["axis_ratio"].to_numpy() > 1.3 * one["axis_ratio"].to_numpy())


def test_the_peak_torque_model_offsets_by_a_fraction_of_each_joints_peak():
    arm = arm_of("i_beam", "i_beam")
    motion = ml.JointMotion((0.9, -0.4), 0.5)
    peaks = control.peak_torques(arm.parameters(), motion)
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
        (lambda: ml.JointMotion(()), "motion.targets = () is invalid: must be 1 to 6 angles"),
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
         "uncertain parameters = '18 (2^18 worst-case runs)' is invalid: must be at most 16 "
         "for the worst case. Fewer links or dimensions, or use a sampling method"),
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
#: A band of Young's modulus: the one-link study's (an arm's links have their materials' E).
E_BAND = crosslink.StudyOptions(
    elastic=True, tolerances=crosslink.Tolerances(youngs_modulus=crosslink.Band.symmetric(0.05)))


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
    p = len(arm_parameter_names(TWO, crosslink.StudyOptions()))  # 3 + 4 dims, 2 lengths, 2 torques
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
        ({"method": "unscented", "options": E_BAND}, "tolerances.youngs_modulus = "),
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


# -- a comparison in one batch, time histories, figures and design files ----------------------
COMPARED = {k: SIX[k] for k in ("solid_circle", "hollow_rectangle", "hollow_trapezoid")}
BATCH_ABS = 1e-9  # m: the same runs, with the solver's steps shared by the whole batch


@pytest.mark.parametrize(
    ("control", "torque_error"),
    [(ml.Control(), "relative"), (ml.Control("pd", bandwidth=20.0), "relative"),
     (ml.Control(), "peak")],
)  # fmt: skip
def test_a_comparison_is_each_arm_alone_in_one_batch(control, torque_error):
    """Each run is driven by its own arm's nominal torque and gains, not the first arm's."""
    arm = arm_of("solid_circle", "i_beam")
    opts = crosslink.StudyOptions(torque_error=torque_error)
    together = ml.compare_link_sections(arm, 1, COMPARED, MOTION, opts, control)
    assert list(together) == list(COMPARED)
    for name, section in COMPARED.items():
        own = planar.PlanarArm((planar.Link(section, 0.5), arm.links[1]), 5.0, 9.81)
        alone = ml.run_arm_study(own, MOTION, opts, control)
        got = together[name]
        assert got.section_name == name and got.section == section and got.compared_link == 1
        assert np.max(np.abs(got.end_positions - alone.end_positions)) <= BATCH_ABS
        assert got.parameter_names == alone.parameter_names
        if control.kind == "pd":
            assert np.array_equal(got.gains[0], alone.gains[0])
    # the sections differ, so a run driven by another arm's torque would show
    mpd = [r.measures.mpd for r in together.values()]
    assert len(set(mpd)) == len(mpd)


def test_a_comparison_names_a_bad_section():
    with pytest.raises(crosslink.InvalidParameterError, match=r"sections\['x'\]"):
        ml.compare_link_sections(TWO, 1, {"x": 3}, MOTION)
    with pytest.raises(crosslink.InvalidParameterError, match=r"tolerances\.youngs_modulus"):
        ml.compare_link_sections(TWO, 1, COMPARED, MOTION, E_BAND)


@pytest.mark.parametrize(
    ("arm", "motion", "control"),
    [(TWO, MOTION, ml.Control()), (arm_of("tee"), ml.JointMotion((1.0,), 0.5), ml.Control("pd"))],
)  # fmt: skip
def test_a_history_ends_where_the_study_does(arm, motion, control):
    study = ml.run_arm_study(arm, motion, control=control)
    history = ml.arm_history(arm, motion, control=control, n_points=31)
    assert history.run_angles.shape == (len(study.levels), arm.n, 31)
    assert np.array_equal(history.run_angles[:, :, -1], study.end_joint_angles)
    assert history.times[-1] == motion.motion_time
    assert history.planned[-1] == pytest.approx(motion.targets, abs=1e-15)
    tip = planar.tip_position(history.run_lengths, history.run_angles[:, :, -1])
    assert np.array_equal(tip, study.end_positions)


def test_the_papers_arm_has_a_history_too():
    """One link from 0 in open loop: the study is run_study's, the history the batch's."""
    arm, motion = arm_of("hollow_trapezoid"), ml.JointMotion((math.pi / 3,), 0.5)
    study = ml.run_arm_study(arm, motion)
    history = ml.arm_history(arm, motion, n_points=11)
    assert np.max(np.abs(history.run_angles[:, 0, -1] - study.end_joint_angles[:, 0])) <= ANGLE_ABS


@pytest.mark.parametrize(
    ("kwargs", "expected"),
    [({"n_points": 1}, "n_points = 1 is invalid"), ({"n_points": True}, "n_points = True"),
     ({"motion": ml.JointMotion((1.0,), 0.5)}, "motion = "),
     ({"options": E_BAND}, "tolerances.youngs_modulus = ")],
)  # fmt: skip
def test_a_history_refuses_bad_input(kwargs, expected):
    args = {"arm": TWO, "motion": MOTION, **kwargs}
    with pytest.raises(crosslink.InvalidParameterError) as err:
        ml.arm_history(**args)
    assert expected in str(err.value)


@pytest.mark.slow
def test_the_animation_draws_every_link_of_every_run():
    from crosslink.figures import arm_motion_figure, planar_arm_animation

    arm = arm_of("solid_circle", "i_beam", "tee", length=0.3)
    motion = ml.JointMotion((0.8, 0.4, -0.3), 0.5)
    history = ml.arm_history(arm, motion, n_points=21)
    study = ml.run_arm_study(arm, motion)
    fig = planar_arm_animation(history, frames=5)
    last = fig.frames[-1].data
    xs, ys = np.array(last[0].x, dtype=float), np.array(last[0].y, dtype=float)
    runs = len(study.levels)
    chains = np.column_stack([xs, ys]).reshape(runs, arm.n + 2, 2)  # base, joints, tip, gap
    assert np.allclose(chains[:, 0], 0.0) and np.all(np.isnan(chains[:, -1]))
    assert np.allclose(chains[:, -2], study.end_positions, atol=1e-15, rtol=0)
    nominal = np.column_stack([last[1].x, last[1].y])
    assert nominal[-1] == pytest.approx(study.target, abs=1e-15)  # the plan ends on the target
    assert "3-link arm" in fig.layout.title.text
    magnified = planar_arm_animation(history, frames=5, exaggeration=100)
    assert "× 100" in magnified.layout.title.text
    panels = arm_motion_figure(history)
    assert [a.text for a in panels.layout.annotations][:3] == [
        f"joint {j} angle q{j} [deg]" for j in (1, 2, 3)]  # fmt: skip
    with pytest.raises(crosslink.InvalidParameterError, match=r"exaggeration = 0\.5"):
        planar_arm_animation(history, exaggeration=0.5)
    with pytest.raises(crosslink.InvalidParameterError, match="an ArmHistory"):
        arm_motion_figure(study)


def test_the_tip_figures_take_an_arms_results():
    from crosslink.figures import end_effector_figure, mpp_figure

    results = ml.compare_link_sections(TWO, 1, COMPARED, MOTION)
    panels = end_effector_figure(list(results.values()))
    assert [a.text for a in panels.layout.annotations] == [
        n.replace("_", " ") for n in COMPARED]  # fmt: skip
    assert len(mpp_figure(list(results.values())).data) == len(COMPARED) + 1
    with pytest.raises(crosslink.InvalidParameterError, match=r"list\(results.values\(\)\)"):
        end_effector_figure(results)


def test_an_arms_method_result_reads_as_a_table_row():
    from crosslink.figures import methods_figure
    from crosslink.propagation import convergence_row

    mc = ml.propagate_arm(TWO, MOTION, "monte-carlo", 256, 3)
    row = mc.row()
    assert row["method"] == "monte-carlo" and row["n_runs"] == 256
    assert row["mpd"] == mc.measures.mpd and row["mpp_std_error"] == mc.mpp_std_error
    assert convergence_row(mc)["samples"] == 256
    linear = ml.propagate_arm(TWO, MOTION, "linear")
    assert linear.row()["nonlinearity"] is None
    assert len(methods_figure([mc, linear]).data) == 1 + 2 * 2 + 1
    with pytest.raises(crosslink.InvalidParameterError, match=r"result\.method"):
        convergence_row(linear)


def test_an_arm_design_file_gives_the_same_study_on_the_command_line(tmp_path, capsys):
    from crosslink.cli import main
    from crosslink.designfile import read_design, write_arm_design
    from crosslink.export import table_csv

    arm = arm_of("solid_circle", "solid_rectangle")
    arm = planar.PlanarArm((arm.links[0], planar.Link(SIX["solid_rectangle"], 0.4, "aluminium")),
                           5.0, 9.81)  # fmt: skip
    control = ml.Control("pd", bandwidth=25.0, feedforward=False)
    opts = crosslink.StudyOptions(
        covariance="population", tolerances=crosslink.Tolerances(torque=crosslink.Band(0, 0.004))
    )
    text = write_arm_design(arm, MOTION, opts, control, SIX)
    design = read_design(text)
    assert design.arm.arm == arm and design.arm.motion == MOTION and design.arm.control == control
    assert design.arm.compare_link == 1 and list(design.arm.compare) == list(SIX)
    assert design.options == opts
    path = tmp_path / "arm.toml"
    path.write_text(text)
    assert main(["study", "--design", str(path), "--out", "-"]) == 0
    expected = table_csv(ml.arm_table(ml.compare_link_sections(arm, 1, SIX, MOTION, opts, control)))
    assert capsys.readouterr().out == expected
    # one arm, no comparison: its sections are named by the links
    alone = read_design(write_arm_design(arm, MOTION, opts))
    assert alone.arm.arm == arm and alone.arm.compare_link is None


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (lambda w: w(TWO, MOTION, crosslink.StudyOptions(), compare=SIX, compare_link=3),
         "compare_link = 3 is invalid"),
        (lambda w: w(TWO, MOTION, crosslink.StudyOptions(), compare=COMPARED),
         "link 2: section = 'i_beam' is invalid: must be one of the compared sections"),
        (lambda w: w(planar.PlanarArm((planar.Link(SIX["solid_circle"], 0.5,
                                                   crosslink.Material("x", 1e3, 1e9, 1e6)),)),
                     ml.JointMotion((1.0,), 0.5), crosslink.StudyOptions()),
         "link 1: material = "),
        (lambda w: w(TWO, (1.0, 0.5), crosslink.StudyOptions()), "motion = (1.0, 0.5)"),
    ],
)  # fmt: skip
def test_an_arm_design_file_refuses_what_it_cannot_write(call, expected):
    from crosslink.designfile import write_arm_design

    with pytest.raises(crosslink.InvalidParameterError) as err:
        call(write_arm_design)
    assert expected in str(err.value)


# -- the inertia sensitivity per link (issue 12, item 5) ---------------------------------------
def test_each_links_sensitivity_is_the_one_link_measure_of_that_link():
    """Link k's own J; the payload counts in the last link's only, as the one-link study."""
    arm = planar.PlanarArm((planar.Link(SIX["hollow_trapezoid"], 0.5),
                            planar.Link(example_section("i_beam"), 0.4, "aluminium")),
                           5.0, 9.81)  # fmt: skip
    first, second = ml.link_sensitivity(arm)
    alone = crosslink.inertia_sensitivity(SIX["hollow_trapezoid"], 0.5, 7850.0, 0.0)
    assert first == alone
    loaded = crosslink.inertia_sensitivity(arm.links[1].section, 0.4, 2700.0, 5.0)
    assert second == loaded
    # the paper's arm: its study's own sensitivity
    one = planar.PlanarArm((planar.Link(SIX["solid_rectangle"], 0.5),), 5.0, 9.81)
    paper = crosslink.run_study(["solid_rectangle"], [1]).results[0].sensitivity
    assert ml.link_sensitivity(one) == (paper,)
    row = ml.run_arm_study(arm, MOTION).row("x")
    assert (row["link1_TI"], row["link2_L"]) == (first.total_inertia, second.vector_length)
    assert list(row)[-1] == "joint2_kd2"  # the joints' columns last


def test_the_sensitivity_command_takes_an_arm_design(capsys):
    import io

    import pandas as pd

    from crosslink.cli import main

    assert main(["sensitivity", "--design", "examples/two_link_arm.toml", "--out", "-"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert len(frame) == 7 * 2 and frame["link"].tolist() == [1, 2] * 7
    assert frame.columns[:7].tolist() == ["arm", "link", "section", "payload_mass", "TI", "K",
                                          "eigenvalue_sum"]  # fmt: skip
    assert frame.columns[-1] == "L"
    circle = frame[(frame["arm"] == "solid_circle") & (frame["link"] == 1)].iloc[0]
    assert np.isnan(circle["c_t"]) and circle["c_r"] > 0 and circle["payload_mass"] == 0
    assert (frame[frame["link"] == 2]["payload_mass"] == 5.0).all()
    tube = frame[frame["link"] == 2].drop_duplicates("TI")
    assert len(tube) == 1  # link 2 is the same tube in every arm


def test_the_sensitivity_table_refuses_bad_input():
    with pytest.raises(crosslink.InvalidParameterError, match=r"arms = \{\} is invalid"):
        ml.arm_sensitivity_table({})
    with pytest.raises(crosslink.InvalidParameterError, match="arm = 3 is invalid"):
        ml.link_sensitivity(3)
    with pytest.raises(crosslink.InvalidParameterError, match="link = 3 is invalid"):
        ml.compared_arms(TWO, 3, COMPARED)


# -- one propagation path for every arm (issue 21) ------------------------------------------
def test_an_arms_worst_case_method_is_its_study_s_corners():
    """propagate_model runs the model's corners; run_arm_study integrates them on its own path
    (multilink._studies). The same runs, integrated alone in both: equal to round-off."""
    from crosslink.propagation import propagate_model

    model = UncertainArm.planar(TWO, MOTION, control=ml.Control("pd", 2 * math.pi * 5))
    got = propagate_model(model, "worst-case")
    study = ml.run_arm_study(TWO, MOTION, control=ml.Control("pd", 2 * math.pi * 5))
    np.testing.assert_allclose(got.points, study.end_positions, rtol=0, atol=1e-15)
    assert got.measures.mpd == pytest.approx(study.measures.mpd, rel=1e-9)
    assert got.n_runs == len(study.levels) == 2**got.n_parameters


def test_an_arms_method_row_has_the_study_s_columns_then_each_link_s():
    """One schema: the columns every arm has (as the paper's arm's row), then link{k}_…; each
    link's inertia sensitivity is link_sensitivity's (the paper's Eq. 2-3 per link)."""
    from crosslink.propagation import propagate

    arm_row = ml.propagate_arm(TWO, MOTION, "unscented").row()
    paper_row = propagate(SIX["solid_circle"], crosslink.PAPER_CASES[1], "unscented").row()
    shared = [c for c in paper_row if c not in ("TI", "K", "L")]
    assert [c for c in arm_row if not c.startswith("link")] == shared
    assert arm_row["section"] == "hollow_rectangle+i_beam" and arm_row["n_parameters"] == 11
    for k, sens in enumerate(ml.link_sensitivity(TWO), 1):
        assert arm_row[f"link{k}_TI"] == sens.total_inertia
        assert arm_row[f"link{k}_K"] == sens.trace and arm_row[f"link{k}_L"] == sens.vector_length
    assert not any(c.startswith("link3") for c in arm_row)


def test_the_compared_link_names_the_section_a_result_is_coloured_by():
    from crosslink.propagation import propagate_model

    model = UncertainArm.planar(TWO, MOTION, compared_link=2)
    assert model.section is TWO.links[1].section and model.n_links == 2
    assert propagate_model(model, "linear").section is TWO.links[1].section
    for bad in (0, 3, 1.0, True):
        with pytest.raises(crosslink.InvalidParameterError, match=r"compared_link = .* is invalid: "
                           "must be a link number from 1 to 2"):  # fmt: skip
            UncertainArm.planar(TWO, MOTION, compared_link=bad)


def test_propagate_model_refuses_what_is_not_a_model():
    from crosslink.propagation import propagate_model

    with pytest.raises(crosslink.InvalidParameterError, match=r"model = .* is invalid: must be "
                       "an UncertainArm"):  # fmt: skip
        propagate_model(TWO, "linear")


def test_an_arm_s_gains_are_its_joints_rows_of_k():
    """joint{i}_kp{j} is K_p[i, j] (and K_d), the study's own gains; NaN in open loop."""
    pd_ctrl = ml.Control("pd", 2 * math.pi * 5)
    r = ml.run_arm_study(TWO, MOTION, control=pd_ctrl)
    row = r.row()
    kp, kd = r.gains
    for i in range(2):
        for j in range(2):
            assert row[f"joint{i + 1}_kp{j + 1}"] == kp[i, j]
            assert row[f"joint{i + 1}_kd{j + 1}"] == kd[i, j]
    assert row["section"] == "hollow_rectangle+i_beam" and row["case"] == "move"
    open_loop = ml.run_arm_study(TWO, MOTION).row("mine")
    assert open_loop["section"] == "mine" and math.isnan(open_loop["joint2_kp1"])
    runs = r.runs_dataframe()
    assert list(runs.columns[:3]) == ["section", "case", "run"]
    np.testing.assert_array_equal(runs[["end_x", "end_y"]].to_numpy(), r.end_positions)
