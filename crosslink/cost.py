"""What a computation will cost before it runs: runs × solver evaluations → seconds.

A shared server (the dashboard) uses this to refuse, before it starts, a request that
could not finish within its time limit, and to say what would fit instead.

The model
---------
One batched integration (:func:`crosslink.dynamics.integrate_batch`) of ``n`` runs that
takes ``E`` evaluations of the right-hand side costs about

    seconds ≈ E × (EVAL_SECONDS + n × RUN_EVAL_SECONDS)

(the first term is the interpreter's overhead per evaluation, which dominates below a few
hundred runs; the second the array work). ``E`` is set by how stiff the runs are: in
normalised time s = t/T each run obeys d²θ/ds² = … − C cos θ with C = T² G'/M', so
√C is the arm's pendulum frequency times T, and the solver needs ever smaller steps as C
grows. :func:`evaluations` is an **upper envelope** of E against the largest C of the batch,
fitted per solver preset to 184 random Explore batches drawn from the whole of the
dashboard's ranges (motion time 0.05-10 s, payload 0-20 kg, gravity 0-20 m/s², link
0.01-3 m, density 500-25 000 kg/m³, every tolerance band and σ-level), with a margin of
about 1.2 over the largest ratio seen; see ``benchmarks/bench_cost.py``, which prints the
estimate against the measured evaluations and seconds for the slowest corners of every
page. It is deliberately conservative: it may refuse a request that would just have fitted,
but one it admits finishes well inside the limit.

Only DOP853 at rtol 1e-12 and RK45 at rtol 1e-6 and 1e-3 (the dashboard's presets) are
calibrated; other tolerances scale from the nearest calibrated one as rtol^(-1/(order+1)),
and RK23 from RK45's with its lower order, which is a rough guide only. The seconds are
those of the machine the constants were measured on (2 shared cores, Python 3.11); they
are a budget, not a promise, which is why the dashboard keeps its time limit as well.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any, cast

import numpy as np

from .case import Case
from .dynamics import SolverOptions
from .errors import InvalidParameterError, check_choice
from .sections import Section

__all__ = [
    "ARM_EVAL_SECONDS",
    "ARM_RUN_EVAL_SECONDS",
    "DESIGN_SECONDS",
    "EVAL_SECONDS",
    "MPD_ALLOCATION_ITERATIONS",
    "RUN_EVAL_SECONDS",
    "Cost",
    "allocation_cost",
    "arm_allocation_cost",
    "arm_batch_cost",
    "arm_designs_cost",
    "arm_sobol_cost",
    "designs_cost",
    "evaluations",
    "history_cost",
    "longest_motion_time",
    "method_cost",
    "model_method_cost",
    "probe_evaluations",
    "report_cost",
    "sobol_cost",
    "study_cost",
]

#: Interpreter overhead of one right-hand-side evaluation of a batch [s] (measured 25-37 µs).
EVAL_SECONDS = 35e-6
#: Array work of one run in one evaluation [s] (measured 20-60 ns; 60 ns at 10⁵ runs).
RUN_EVAL_SECONDS = 60e-9
#: A complex-step run (the "linear" method's Jacobian) costs about this many real runs.
COMPLEX_RUN_WEIGHT = 4
#: A design's own work besides its runs (its equal-area solve, beam measures, constraints)
#: [s] (measured 3-6 ms in an optimiser's generations and a sweep's chunks).
DESIGN_SECONDS = 6e-3

#: Envelope E ≤ base + k C^p per calibrated (method, rtol): (base, k, p). Largest ratios
#: E / C^p seen in the calibration: 25.5 (DOP853), 16.4 (RK45 1e-6), 6.9 (RK45 1e-3).
_ENVELOPES: dict[tuple[str, float], tuple[float, float, float]] = {
    ("DOP853", 1e-12): (600.0, 30.0, 0.9),
    ("RK45", 1e-6): (200.0, 20.0, 0.7),
    ("RK45", 1e-3): (100.0, 8.0, 0.6),
}
#: Order of each pair's propagated solution (the rtol scaling uses order + 1).
_ORDERS = {"DOP853": 8, "RK45": 5, "RK23": 3}
#: Interpreter overhead of one right-hand-side evaluation of a planar arm's batch, per
#: joint [s] (measured 58-119 µs per joint on one to three links, open loop and PD).
ARM_EVAL_SECONDS = 120e-6
#: Array work of one run in one evaluation of a planar arm, per joint [s] (measured
#: 38-87 ns per joint on one to three links at 2·10⁴ runs).
ARM_RUN_EVAL_SECONDS = 100e-9


@dataclasses.dataclass(frozen=True)
class Cost:
    """The estimated cost of one computation (one or more batched integrations).

    Attributes
    ----------
    runs : int
        Trajectories integrated.
    evaluations : int
        Estimated right-hand-side evaluations, summed over the batches (an upper estimate).
    seconds : float
        Estimated wall time on the reference machine [s].
    stiffness : float
        The largest C = T² G'/M' of any run [–]; √C / 2π is the number of pendulum
        oscillations the motion spans.
    """

    runs: int
    evaluations: int
    seconds: float
    stiffness: float

    def __add__(self, other: Cost) -> Cost:
        return Cost(self.runs + other.runs, self.evaluations + other.evaluations,
                    self.seconds + other.seconds, max(self.stiffness, other.stiffness))  # fmt: skip

    @staticmethod
    def of_batch(runs: int, stiffness: float, solver: SolverOptions, weight: float = 1) -> Cost:
        """The cost of integrating ``runs`` runs whose largest C is ``stiffness``."""
        e = evaluations(stiffness, solver)
        seconds = e * (EVAL_SECONDS + weight * runs * RUN_EVAL_SECONDS)
        return Cost(int(runs), e, seconds, float(stiffness))


def evaluations(stiffness: float, solver: SolverOptions | None = None) -> int:
    """Upper estimate of the right-hand-side evaluations of one batched integration.

    Parameters
    ----------
    stiffness : float
        The batch's largest C = T² G'/M' [–] (≥ 0).
    solver : SolverOptions, optional
        Default: ``SolverOptions()``.

    Returns
    -------
    int
    """
    solver = SolverOptions() if solver is None else solver
    if not isinstance(solver, SolverOptions):
        raise InvalidParameterError("solver", solver, "a SolverOptions")
    c = float(stiffness)
    if not (math.isfinite(c) and c >= 0):
        raise InvalidParameterError("stiffness", stiffness, "a finite number >= 0")
    method = "RK45" if solver.method == "RK23" else solver.method
    ref = min((key for key in _ENVELOPES if key[0] == method),
              key=lambda key: abs(math.log(key[1] / solver.rtol)))  # fmt: skip
    base, k, p = _ENVELOPES[ref]
    scale = (ref[1] / solver.rtol) ** (1 / (_ORDERS[solver.method] + 1))
    return math.ceil((base + k * c**p) * scale)


def _stiffness(coeffs: Any) -> float:
    return float(np.max(np.abs(coeffs.C))) if len(coeffs.C) else 0.0


def study_cost(sections: Any = None, cases: Any = None, options: Any = None,
               **overrides: Any) -> Cost:  # fmt: skip
    """The cost of :func:`crosslink.run_study` with the same arguments (one batch).

    Builds the runs' coefficients (milliseconds) but integrates nothing.
    """
    from .study import options_from, prepare_runs, resolve_cases, resolve_sections

    opts = options_from(options, overrides)
    groups = [prepare_runs(name, s, case_name, case, opts)
              for case_name, case in resolve_cases(cases)
              for name, s in resolve_sections(sections)]  # fmt: skip
    runs = sum(len(g.coeffs.C) for g in groups)
    return Cost.of_batch(runs, max(_stiffness(g.coeffs) for g in groups), opts.solver)


def report_cost(sections: Any = None, cases: Any = None, options: Any = None) -> Cost:
    """The cost of :func:`crosslink.report.study_report`: its study and the paper's.

    The report runs the paper's own study under the same conventions for its findings.
    """
    return study_cost(sections, cases, options) + study_cost(None, None, options)


def _times(cost: Cost, k: int) -> Cost:
    """``k`` batches like ``cost``."""
    return Cost(cost.runs * k, cost.evaluations * k, cost.seconds * k, cost.stiffness)


def _parameters(section: Section, case: Case, options: Any) -> int:
    """How many uncertain parameters the section's study has in this case."""
    from .study import options_from, prepare_runs

    return len(prepare_runs("s", section, "c", case, options_from(options, {})).names)


def sobol_cost(section: Section, case: Case, samples: int, options: Any = None,
               control: str = "tangent") -> Cost:  # fmt: skip
    """The cost of :func:`crosslink.gsa.link_sobol`: N (D + 2) sampled runs in its batches.

    The runs are cut into :data:`crosslink.gsa.REPLICATES` batches; the tangent control adds
    2D + 1 runs. The stiffness is that of the extreme samples (:func:`method_cost`).
    """
    from .gsa import REPLICATES

    d = _parameters(section, case, options)
    runs = int(samples) * (d + 2)
    sampled = method_cost(section, case, "monte-carlo", runs, options)
    solver = _solver(options)
    cost = _times(Cost.of_batch(-(-runs // REPLICATES), sampled.stiffness, solver), REPLICATES)
    if control == "tangent":
        cost = cost + Cost.of_batch(2 * d + 1, sampled.stiffness, solver)
    return cost


def designs_cost(section: Section, case: Case, designs: int, batches: int = 1,
                 options: Any = None) -> Cost:  # fmt: skip
    """The cost of ``batches`` batches of ``designs`` worst-case studies like ``section``'s.

    What an optimiser's generations (a batch each) and a sweep's chunks integrate; every
    design is taken as stiff as ``section`` (the family's starting design), so this is an
    estimate, not an envelope.
    """
    one = study_cost([section], [case], options)
    batch = Cost.of_batch(one.runs * int(designs), one.stiffness, _solver(options))
    work = dataclasses.replace(batch, seconds=batch.seconds + int(designs) * DESIGN_SECONDS)
    return _times(work, int(batches))


#: SLSQP iterations an allocation under an MPD requirement typically takes (each a
#: worst-case study per parameter, by finite differences); its own limit is 300.
MPD_ALLOCATION_ITERATIONS = 30


def allocation_cost(section: Section, case: Case, samples: int | None = None,
                    options: Any = None, grades: bool = False) -> Cost:  # fmt: skip
    """The cost of an allocation: by probability with ``samples``, else by the MPD.

    By probability (:func:`crosslink.allocate.allocate_tolerances`): the linear model's
    Jacobian and the confirming Monte Carlo, counted twice (a scaled-down confirmation),
    and once more with ``grades`` (the grade search's confirmation).
    By the MPD (:func:`~crosslink.allocate.allocate_for_mpd`): a worst-case study per
    parameter and iteration, :data:`MPD_ALLOCATION_ITERATIONS` iterations.
    """
    d = _parameters(section, case, options)
    if samples is None:
        return designs_cost(section, case, 1, MPD_ALLOCATION_ITERATIONS * (d + 1), options)
    confirm = method_cost(section, case, "monte-carlo", int(samples), options)
    return method_cost(section, case, "linear", 2, options) + _times(confirm, 2 + grades)


def _solver(options: Any) -> SolverOptions:
    from .study import options_from

    return options_from(options, {}).solver


def history_cost(section: Section, case: Case, options: Any = None, **overrides: Any) -> Cost:
    """The cost of :func:`crosslink.run_history` (one section, one case)."""
    return study_cost([section], [case], options, **overrides)


def method_cost(section: Section, case: Case, method: str = "monte-carlo",
                samples: int = 4096, options: Any = None, **overrides: Any) -> Cost:  # fmt: skip
    """The cost of :func:`crosslink.propagation.propagate` with these arguments.

    Sampled parameters reach beyond the worst-case corners: the stiffness is taken at the
    corners at ±z σ, z the larger of the worst-case level and the expected extreme of
    ``samples`` normal draws, Φ⁻¹(1 − 1/(2N)).
    """
    from scipy.stats import norm

    from .model import UncertainArm
    from .propagation import METHODS
    from .study import LinkRuns, options_from

    check_choice("method", method, METHODS)
    opts = options_from(options, overrides)
    arm = UncertainArm.link(section, case, opts)
    group = cast(LinkRuns, arm.runs)
    n = len(group.names)
    if method == "worst-case":
        return Cost.of_batch(2**n, _stiffness(group.coeffs), opts.solver)
    if method in ("monte-carlo", "sobol"):
        runs = int(samples)
        z = max(opts.tolerances.worst_case_level, float(norm.isf(0.5 / max(runs, 2))))
    else:  # unscented (2n + 1 sigma points) and linear (n complex runs and one real)
        runs = 2 * n + 1 if method == "unscented" else n + 1
        z = max(opts.tolerances.worst_case_level, math.sqrt(n))
    mean, sigma = arm.distribution()
    values = mean + sigma * z * group.levels
    sizes = ~group.absolute
    values[:, sizes] = np.maximum(values[:, sizes], 1e-3 * np.abs(mean[sizes]))  # physical
    stiffness = max(_stiffness(group.coefficients(values, opts)), _stiffness(group.coeffs))
    if method == "linear":
        return Cost.of_batch(n, stiffness, opts.solver, COMPLEX_RUN_WEIGHT) + Cost.of_batch(
            1, stiffness, opts.solver
        )
    return Cost.of_batch(runs, stiffness, opts.solver)


def longest_motion_time(cost_of: Callable[[Case], Cost], case: Case, budget: float) -> float | None:
    """The longest motion time up to ``case``'s own for which ``cost_of`` fits ``budget``.

    Parameters
    ----------
    cost_of : callable
        Case → Cost (e.g. ``lambda c: study_cost(sections, [c], options)``).
    case : Case
        The other case parameters are kept.
    budget : float
        Seconds allowed [s].

    Returns
    -------
    float or None
        The motion time [s] (to 1 %), or None if not even a 1 % of it fits.
    """

    def fits(t: float) -> bool:
        return cost_of(dataclasses.replace(case, motion_time=t)).seconds <= budget

    hi = case.motion_time
    if fits(hi):
        return hi
    lo = hi * 0.01
    if not fits(lo):
        return None
    while hi - lo > 0.01 * lo:  # the cost grows with T: bisect
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if fits(mid) else (lo, mid)
    return lo


# -- any arm (crosslink.model.UncertainArm) ---------------------------------------------------
def probe_evaluations(arm: Any) -> int:
    """The evaluations one batch of ``arm``'s runs takes, measured on a probe batch.

    The step size of a batch follows its stiffest run, so the probe holds the extremes a
    sampling method reaches: the nominal run and each parameter alone at ±z σ, z the
    larger of the worst-case level and √p (2p + 1 runs, as the unscented method's points).
    A planar arm under PD has no one stiffness constant to read off, so it is measured;
    the probe costs one batch of 2p + 1 runs (a fraction of a second).
    """
    from .dynamics import count_evaluations

    mean, sigma = arm.distribution()
    p = len(mean)
    z = max(arm.options.tolerances.worst_case_level, math.sqrt(p))
    steps = np.vstack([np.zeros(p), np.diag(sigma * z), -np.diag(sigma * z)])
    values = mean + steps
    values[:, ~arm.fraction] = np.maximum(values[:, ~arm.fraction],
                                          1e-3 * np.abs(mean[~arm.fraction]))  # fmt: skip
    with count_evaluations() as counts:
        arm.tips(values, "the cost's probe runs")
    return int(sum(counts))


def arm_batch_cost(arm: Any, runs: int, batches: int = 1, weight: float = 1,
                   evaluations: int | None = None) -> Cost:  # fmt: skip
    """The cost of ``batches`` batches of ``runs`` runs of a planar arm [s].

    ``evaluations`` per batch as :func:`probe_evaluations` measures them (measured here if
    not given); each costs :data:`ARM_EVAL_SECONDS` × joints + runs × weight ×
    :data:`ARM_RUN_EVAL_SECONDS` × joints² (``weight`` 4 for complex-step runs).
    """
    e = probe_evaluations(arm) if evaluations is None else int(evaluations)
    assert arm.arm is not None  # a planar arm (the paper's has its own closed-form model)
    n = arm.arm.n
    seconds = e * (ARM_EVAL_SECONDS * n + weight * int(runs) * ARM_RUN_EVAL_SECONDS * n)
    return _times(Cost(int(runs), e, seconds, math.nan), int(batches))


def arm_sobol_cost(arm: Any, samples: int, control: str = "tangent",
                   evaluations: int | None = None) -> Cost:  # fmt: skip
    """The cost of :func:`crosslink.gsa.sobol` of any arm (as :func:`sobol_cost`).

    The paper's arm by :func:`sobol_cost` (its stiffness in closed form); a planar arm by
    its evaluations per batch (:func:`probe_evaluations`, measured if not given).
    """
    from .gsa import REPLICATES

    if arm.runs is not None:
        return sobol_cost(arm.runs.section, arm.runs.case, samples, arm.options, control)
    d = len(arm.names)
    runs = int(samples) * (d + 2)
    e = probe_evaluations(arm) if evaluations is None else evaluations
    cost = arm_batch_cost(arm, -(-runs // REPLICATES), REPLICATES, evaluations=e)
    if control == "tangent":
        cost = cost + arm_batch_cost(arm, d, 1, COMPLEX_RUN_WEIGHT, e)
    return cost


def arm_allocation_cost(arm: Any, samples: int | None = None,
                        evaluations: int | None = None, grades: bool = False) -> Cost:  # fmt: skip
    """The cost of an allocation of any arm (as :func:`allocation_cost`, ``grades`` too).

    By probability (:func:`crosslink.allocate.allocate`) with ``samples``, else by the MPD
    (:func:`~crosslink.allocate.allocate_mpd`); ``evaluations`` as :func:`arm_sobol_cost`.
    """
    if arm.runs is not None:
        return allocation_cost(arm.runs.section, arm.runs.case, samples, arm.options, grades)
    d = len(arm.names)
    e = probe_evaluations(arm) if evaluations is None else evaluations
    if samples is None:  # a worst-case study per parameter and iteration
        return arm_batch_cost(arm, 2**d, MPD_ALLOCATION_ITERATIONS * (d + 1), evaluations=e)
    jacobian = arm_batch_cost(arm, d, 1, COMPLEX_RUN_WEIGHT, e)
    return jacobian + arm_batch_cost(arm, int(samples), 2 + grades, evaluations=e)


def arm_designs_cost(arm: Any, designs: int, batches: int = 1,
                     evaluations: int | None = None) -> Cost:  # fmt: skip
    """The cost of ``batches`` batches of ``designs`` worst-case studies like ``arm``'s.

    As :func:`designs_cost` for an optimiser's generations or a sweep's chunks on a link of
    an arm (:class:`crosslink.optimise.ArmSlot`): each design 2^p corner runs, every design
    taken as stiff as ``arm`` (the family's starting design on the link); ``evaluations`` as
    :func:`arm_sobol_cost`.
    """
    if arm.runs is not None:
        return designs_cost(arm.runs.section, arm.runs.case, designs, batches, arm.options)
    e = probe_evaluations(arm) if evaluations is None else evaluations
    batch = arm_batch_cost(arm, 2 ** len(arm.names) * int(designs), 1, evaluations=e)
    work = dataclasses.replace(batch, seconds=batch.seconds + int(designs) * DESIGN_SECONDS)
    return _times(work, int(batches))


def model_method_cost(arm: Any, method: str = "monte-carlo", samples: int = 4096,
                      evaluations: int | None = None) -> Cost:  # fmt: skip
    """The cost of :func:`crosslink.propagation.propagate_model` of any arm.

    The paper's arm by :func:`method_cost` (its stiffness in closed form); a planar arm by
    its evaluations per batch (:func:`probe_evaluations`, measured if not given): the
    worst case 2^p runs, Monte Carlo and Sobol' ``samples``, the unscented transform 2p + 1,
    the first order p complex-step runs and one real.

    Raises
    ------
    InvalidParameterError
        For an unknown method.
    """
    from .propagation import METHODS

    check_choice("method", method, METHODS)
    if arm.runs is not None:
        return method_cost(arm.runs.section, arm.runs.case, method, samples, arm.options)
    p = len(arm.names)
    e = probe_evaluations(arm) if evaluations is None else evaluations
    if method == "linear":
        return arm_batch_cost(arm, p, 1, COMPLEX_RUN_WEIGHT, e) + arm_batch_cost(arm, 1, 1,
                                                                               evaluations=e)
    runs = {"worst-case": 2**p, "unscented": 2 * p + 1}.get(method, int(samples))
    return arm_batch_cost(arm, runs, evaluations=e)
