"""The cost model: an upper envelope of the solver's work, known before anything runs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import crosslink
import crosslink.dynamics as dynamics
from crosslink import cost
from crosslink.propagation import propagate
from dashboard.params import SOLVERS

PRESETS = list(SOLVERS.values())
SOLID = crosslink.PAPER_SECTIONS["solid_circle"]


@pytest.fixture
def count_evaluations():
    """The right-hand-side evaluations of every integration in the test (a list)."""
    with dynamics.count_evaluations() as counts:
        yield counts


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    motion_time=st.floats(0.05, 3.0),
    payload=st.sampled_from([0.0, 1.0, 5.0, 20.0]),
    gravity=st.sampled_from([0.0, 9.81, 20.0]),
    theta_deg=st.floats(-180, 180),
    length=st.sampled_from([0.05, 0.2, 0.5, 3.0]),
    density=st.sampled_from([500.0, 2700.0, 7850.0, 25000.0]),
    band=st.sampled_from([0.001, 0.01, 0.05]),
    solver=st.sampled_from(PRESETS),
)
def test_the_envelope_never_underestimates_the_work(
    count_evaluations, motion_time, payload, gravity, theta_deg, length, density, band, solver
):
    """Across the dashboard's ranges (motion time capped to keep the test short)."""
    tol = crosslink.Tolerances(crosslink.Band(-band, band), crosslink.Band(-band, band),
                               crosslink.Band(-2 * band, 2 * band))  # fmt: skip
    opts = crosslink.StudyOptions(link_length=length, density=density, tolerances=tol,
                                  solver=dataclasses.replace(solver, time_limit=120))  # fmt: skip
    case = crosslink.Case(motion_time, payload, gravity, math.radians(theta_deg))
    estimate = cost.study_cost(None, [case], opts)
    count_evaluations.clear()
    result = crosslink.run_study(None, [case], opts)
    [actual] = count_evaluations
    assert estimate.evaluations >= actual
    assert estimate.runs == sum(r.n_runs + 1 for r in result.results)  # + the nominal runs


@pytest.mark.parametrize("method", ["worst-case", "monte-carlo", "sobol", "unscented", "linear"])
def test_method_cost_bounds_each_method(count_evaluations, method):
    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    case = crosslink.Case(2.0, 1.0, 9.81, 1.0)
    estimate = cost.method_cost(section, case, method, 512)
    count_evaluations.clear()
    result = propagate(section, case, method, 512, seed=1)
    assert estimate.evaluations >= sum(count_evaluations)
    n = 5  # a, b, t, the length and the torque
    runs = {"worst-case": 2**n, "monte-carlo": 512, "sobol": 512, "unscented": 2 * n + 1,
            "linear": n + 1}[method]  # fmt: skip
    assert estimate.runs == result.n_runs == runs


def test_cost_grows_with_the_motion_time_and_the_runs():
    case = crosslink.Case(0.5, 5.0, 9.81, 1.0)
    times = [cost.study_cost(None, [dataclasses.replace(case, motion_time=t)]).seconds
             for t in (0.5, 1, 2, 4, 8)]  # fmt: skip
    assert times == sorted(times) and times[0] < times[-1]
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    sizes = [cost.method_cost(section, case, "monte-carlo", n).seconds for n in (256, 4096, 65536)]
    assert sizes == sorted(sizes) and sizes[0] < sizes[-1]


def test_the_estimate_in_seconds_follows_the_stated_model():
    c = cost.Cost.of_batch(1000, 100.0, crosslink.SolverOptions())
    assert c.evaluations == cost.evaluations(100.0)
    assert c.seconds == pytest.approx(
        c.evaluations * (cost.EVAL_SECONDS + 1000 * cost.RUN_EVAL_SECONDS)
    )
    total = c + cost.Cost.of_batch(10, 5.0, crosslink.SolverOptions())
    assert total.runs == 1010 and total.stiffness == 100.0


def test_looser_tolerances_cost_less():
    tight, loose = cost.evaluations(1e4, PRESETS[0]), cost.evaluations(1e4, PRESETS[2])
    assert loose < tight
    # Uncalibrated tolerances scale from the nearest calibrated one.
    assert cost.evaluations(1e4, crosslink.SolverOptions(rtol=1e-10)) < tight
    assert cost.evaluations(1e4, crosslink.SolverOptions("RK23", 1e-6, 1e-9)) > 0


def test_the_longest_motion_time_fits_and_a_little_more_does_not():
    opts = crosslink.StudyOptions(link_length=0.01, density=500.0)
    case = crosslink.Case(10.0, 0.0, 20.0, 1.0)

    def cost_of(c):
        return cost.study_cost(None, [c], opts)

    assert cost_of(case).seconds > 10
    t = cost.longest_motion_time(cost_of, case, 10.0)
    assert 0 < t < 10
    assert cost_of(dataclasses.replace(case, motion_time=t)).seconds <= 10
    assert cost_of(dataclasses.replace(case, motion_time=t * 1.02)).seconds > 10
    assert cost.longest_motion_time(cost_of, case, 1e9) == 10.0
    assert cost.longest_motion_time(cost_of, case, 1e-9) is None


@pytest.mark.parametrize(
    ("call", "parameter"),
    [
        (lambda: cost.evaluations(-1.0), "stiffness"),
        (lambda: cost.evaluations(float("nan")), "stiffness"),
        (lambda: cost.evaluations(1.0, "DOP853"), "solver"),
        (lambda: cost.method_cost(SOLID, crosslink.Case(), "bootstrap"), "method"),
        (lambda: cost.study_cost(["no_such_section"]), "section"),
        (lambda: cost.study_cost(None, [0]), "case"),
    ],
)
def test_bad_arguments_are_crosslink_errors(call, parameter):
    with pytest.raises(crosslink.CrosslinkError, match=parameter):
        call()


def test_a_batch_of_no_runs_costs_only_the_base():
    assert cost.Cost.of_batch(0, 0.0, crosslink.SolverOptions()).runs == 0
    assert np.isfinite(cost.Cost.of_batch(0, 0.0, crosslink.SolverOptions()).seconds)


def test_count_evaluations_counts_what_the_solver_calls(monkeypatch):
    calls = []
    step_through = dynamics.step_through

    def counting(rhs, *args):
        def wrapped(s, y):
            calls.append(s)
            return rhs(s, y)

        return step_through(wrapped, *args)

    monkeypatch.setattr(dynamics, "step_through", counting)
    with dynamics.count_evaluations() as counts:
        crosslink.run_study(["solid_circle"], [1, 3])
        with pytest.raises(crosslink.ComputationTimeout):  # a stopped run is counted too
            crosslink.run_study(["solid_circle"], [1], solver=crosslink.SolverOptions(max_steps=2))
    assert len(counts) == 2 and sum(counts) == len(calls)
    with dynamics.count_evaluations() as outside:
        pass
    assert outside == []


# -- the long runs' costs (issue 24: every computation a page can start is admitted) ----------

HT = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
CASE1 = crosslink.PAPER_CASES[1]


def test_a_report_costs_its_study_and_the_paper_s():
    both = cost.report_cost({"a": HT}, [CASE1])
    own, paper = cost.study_cost({"a": HT}, [CASE1]), cost.study_cost(None, None)
    # 2^6 corners and the nominal run; the paper's 672 runs and its 24 nominal ones
    assert both.runs == own.runs + paper.runs == 65 + 696
    assert both.seconds == pytest.approx(own.seconds + paper.seconds, rel=1e-12)


@pytest.mark.parametrize("control", ["tangent", "none"])
def test_a_sobol_analysis_costs_its_runs_in_its_batches(control, count_evaluations):
    from crosslink import gsa

    d = 6  # a, b, h, t, the link length, the torque error
    estimate = cost.sobol_cost(HT, CASE1, 256, control=control)
    assert estimate.runs == 256 * (d + 2) + (2 * d + 1) * (control == "tangent")
    study = gsa.link_sobol(HT, CASE1, 256, 0, control=control)
    assert study.runs == estimate.runs  # the model's runs, as the study counts them
    # an upper estimate of the solver's work: the tangent's own sample costs no run
    assert sum(count_evaluations) <= estimate.evaluations


def test_an_optimiser_s_generations_and_a_sweep_s_chunks_cost_their_designs():
    one = cost.study_cost([HT], [CASE1])
    batch = cost.designs_cost(HT, CASE1, 40, 3)
    single = cost.Cost.of_batch(40 * one.runs, one.stiffness, crosslink.StudyOptions().solver)
    assert batch.runs == 3 * 40 * 65  # 2^6 corners and the nominal run per design
    assert batch.seconds == pytest.approx(3 * (single.seconds + 40 * cost.DESIGN_SECONDS),
                                          rel=1e-12)  # fmt: skip


def test_an_allocation_costs_its_confirmation_or_its_worst_case_iterations():
    d = 6
    by_mpd = cost.allocation_cost(HT, CASE1)
    assert by_mpd.runs == cost.MPD_ALLOCATION_ITERATIONS * (d + 1) * (2**d + 1)
    by_probability = cost.allocation_cost(HT, CASE1, 10_000)
    confirm = cost.method_cost(HT, CASE1, "monte-carlo", 10_000)
    assert by_probability.runs == 2 * confirm.runs + (d + 1)


# -- any arm: a planar arm's cost from its probe's evaluations --------------------------------
def _two_link(kind: str = "pd"):
    from crosslink import planar
    from crosslink.control import Control, JointMotion
    from crosslink.model import UncertainArm

    links = (planar.Link(SOLID, 0.5, "steel", 7850.0), planar.Link(SOLID, 0.4, "steel", 7850.0))
    return UncertainArm.planar(planar.PlanarArm(links, 5.0, 9.81), JointMotion((1.0, 0.5), 0.5),
                               crosslink.StudyOptions(), Control(kind, 10 * math.pi))  # fmt: skip


def test_an_arm_batch_costs_its_evaluations_times_the_per_joint_constants():
    arm = _two_link()
    got = cost.arm_batch_cost(arm, 1000, 3, 4.0, evaluations=2000)
    per = cost.ARM_EVAL_SECONDS * 2 + 4.0 * 1000 * cost.ARM_RUN_EVAL_SECONDS * 2
    assert got.seconds == pytest.approx(3 * 2000 * per, rel=1e-12)
    assert (got.runs, got.evaluations) == (3000, 6000)


@pytest.mark.parametrize("kind", ["open-loop", "pd"])
def test_the_probe_sees_the_steps_a_sampled_batch_takes(kind):
    """A batch's steps follow its stiffest run: the probe (2p + 1 runs at the extremes)
    takes within 10 % of the evaluations of 2,000 sampled runs (measured: 1-6 %)."""
    arm = _two_link(kind)
    mean, sigma = arm.distribution()
    values = mean + sigma * np.random.default_rng(1).standard_normal((2000, len(mean)))
    with dynamics.count_evaluations() as counts:
        arm.tips(values)
    assert cost.probe_evaluations(arm) == pytest.approx(sum(counts), rel=0.1)


def test_the_paper_s_arm_keeps_its_closed_form_cost():
    from crosslink.model import UncertainArm

    case = crosslink.PAPER_CASES[1]
    arm = UncertainArm.link(SOLID, case, crosslink.StudyOptions())
    assert cost.arm_sobol_cost(arm, 512) == cost.sobol_cost(SOLID, case, 512)
    assert cost.arm_allocation_cost(arm, 10_000) == cost.allocation_cost(SOLID, case, 10_000)
    assert cost.arm_allocation_cost(arm) == cost.allocation_cost(SOLID, case)


def test_an_arm_s_question_costs_are_their_batches():
    arm = _two_link()
    d, e = len(arm.names), 2000
    sobol = cost.arm_sobol_cost(arm, 256, "tangent", e)
    batches = (cost.arm_batch_cost(arm, -(-256 * (d + 2) // 8), 8, evaluations=e)
               + cost.arm_batch_cost(arm, d, 1, cost.COMPLEX_RUN_WEIGHT, e))  # fmt: skip
    assert sobol == batches
    mpd = cost.arm_allocation_cost(arm, None, e)
    assert mpd.runs == 2**d * cost.MPD_ALLOCATION_ITERATIONS * (d + 1)


def test_an_arm_s_designs_cost_their_corners_and_their_own_work():
    arm = _two_link()
    d, e = len(arm.names), 2000
    got = cost.arm_designs_cost(arm, 16, 3, e)
    one = cost.arm_batch_cost(arm, 2**d * 16, 1, evaluations=e)
    assert got.seconds == pytest.approx(3 * (one.seconds + 16 * cost.DESIGN_SECONDS), rel=1e-12)
    assert got.runs == 3 * 16 * 2**d


def test_a_method_of_any_arm_costs_its_one_batch():
    """model_method_cost: the paper's arm's closed form; a planar arm's batch of the method's
    runs (2^p corners, N samples, 2p + 1 sigma points, p complex-step runs and one)."""
    from crosslink.model import UncertainArm

    case = crosslink.PAPER_CASES[1]
    paper = UncertainArm.link(SOLID, case, crosslink.StudyOptions())
    for method in ("worst-case", "sobol", "linear"):
        assert cost.model_method_cost(paper, method, 1024) == cost.method_cost(SOLID, case,
                                                                               method, 1024)
    arm = _two_link("pd")
    p, e = len(arm.names), 1500
    batch = {"worst-case": 2**p, "monte-carlo": 777, "sobol": 777, "unscented": 2 * p + 1}
    for method, runs in batch.items():
        assert cost.model_method_cost(arm, method, 777, e) == cost.arm_batch_cost(
            arm, runs, evaluations=e)
    assert cost.model_method_cost(arm, "linear", 777, e) == (
        cost.arm_batch_cost(arm, p, 1, cost.COMPLEX_RUN_WEIGHT, e)
        + cost.arm_batch_cost(arm, 1, 1, evaluations=e))
    with pytest.raises(crosslink.InvalidParameterError, match="method = 'kriging' is invalid"):
        cost.model_method_cost(arm, "kriging")
