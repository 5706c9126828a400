"""The cost model against the clock: the slowest corner of every page's ranges.

For each page's computation at the corners of the dashboard's ranges (and at the paper's
defaults), prints the estimate of :mod:`crosslink.cost` (solver evaluations and seconds),
whether the dashboard admits it (estimate ≤ ``dashboard.params.BUDGET``), and, for the
admitted ones, the measured evaluations and seconds and their ratios to the estimate. A
refused corner is not run; the advised motion time is run instead. Prints figures;
asserts nothing.

It also re-measures the two timing constants on this machine (seconds per evaluation of a
1-run and of a 100,000-run batch), to compare with ``EVAL_SECONDS`` and
``RUN_EVAL_SECONDS``; and, for planar arms of one to three links in open loop and under
PD, the estimate of :func:`crosslink.cost.arm_batch_cost` (from its probe's evaluations)
against batches of 1, 1,000 and 20,000 runs, with their ratio (``ARM_EVAL_SECONDS`` and
``ARM_RUN_EVAL_SECONDS``).

    python benchmarks/bench_cost.py
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import crosslink  # noqa: E402
import crosslink.dynamics as dynamics  # noqa: E402
from crosslink import cost  # noqa: E402
from crosslink.propagation import propagate  # noqa: E402
from dashboard import params as P  # noqa: E402


def measured(run) -> tuple[int, float]:
    """Right-hand-side evaluations and wall time of ``run()``."""
    with dynamics.count_evaluations() as counts:
        start = time.perf_counter()
        run()
        return sum(counts), time.perf_counter() - start


def corners():
    """(page, label, estimate(case, options), run(case, options), case, options)."""
    default = P.SOLVERS[next(iter(P.SOLVERS))]
    slow = dataclasses.replace(default, time_limit=P.TIME_LIMIT)
    tiny = crosslink.StudyOptions(link_length=0.01, density=500.0, solver=slow)
    wide = crosslink.StudyOptions(
        solver=slow,
        tolerances=crosslink.Tolerances(crosslink.Band(-0.05, 0.05), crosslink.Band(-0.05, 0.05),
                                        crosslink.Band(-0.1, 0.1), 3.0, 6.0),
    )  # fmt: skip
    paper = crosslink.StudyOptions(solver=slow)
    sections = dict(crosslink.PAPER_SECTIONS)
    hollow = sections["hollow_trapezoid"]

    def explore(c, o):
        return cost.study_cost(sections, [c], o), lambda: crosslink.run_study(sections, [c], o)

    def motion(c, o):
        return cost.history_cost(hollow, c, o), lambda: crosslink.run_history(hollow, c, o, 241)

    def methods(n):
        def make(c, o):
            return (cost.method_cost(hollow, c, "sobol", n, o),
                    lambda: propagate(hollow, c, "sobol", n, 1, o))  # fmt: skip

        return make

    def overview(c, o):
        return cost.study_cost(None, None, o), lambda: crosslink.run_study(None, None, o)

    fast = crosslink.Case(0.5, 5.0, 9.81, math.radians(60))
    slow_case = crosslink.Case(10.0, 0.0, 20.0, math.radians(60))
    heavy = crosslink.Case(10.0, 20.0, 20.0, math.radians(180))
    yield "Explore", "paper defaults", explore, fast, paper
    yield "Explore", "T=10 payload 0 g=20", explore, slow_case, paper
    yield "Explore", "T=10 payload 20 θf=180°", explore, heavy, paper
    yield "Explore", "widest bands, T=10", explore, slow_case, wide
    yield "Explore", "tiny light link, T=10", explore, slow_case, tiny
    yield "Motion", "tiny light link, T=10", motion, slow_case, tiny
    yield "Motion", "T=10 payload 0 g=20", motion, slow_case, paper
    yield "Methods", "Sobol' 100,000, T=0.5", methods(100_000), fast, paper
    yield "Methods", "Sobol' 100,000, T=10", methods(100_000), slow_case, paper
    yield "Methods", "Sobol' 4,096, T=10", methods(4096), slow_case, paper
    yield "Overview", "paper cases, defaults", overview, fast, paper
    yield "Overview", "paper cases, tiny light link", overview, fast, tiny


def constants() -> None:
    print("timing constants (seconds per right-hand-side evaluation):")
    for n in (1, 100_000):
        c = dynamics.RunCoefficients(*(np.full(n, v) for v in (1.0, 30.0, 30.0, 0.0, 1.0)))
        evaluations, seconds = measured(lambda c=c: dynamics.integrate_batch(c))
        per = seconds / evaluations
        model = cost.EVAL_SECONDS + n * cost.RUN_EVAL_SECONDS
        print(f"  {n:>7,} runs: measured {per * 1e6:8.1f} µs, model {model * 1e6:8.1f} µs "
              f"(ratio {per / model:.2f})")  # fmt: skip


def main() -> None:
    constants()
    print(f"\nbudget {P.BUDGET:g} s (time limit {P.TIME_LIMIT:g} s)")
    head = (f"{'page':9} {'corner':30} {'runs':>7} {'est. evals':>11} {'est. s':>7} "
            f"{'admit':>5} {'evals':>9} {'s':>7} {'evals/est':>9} {'s/est':>6}")  # fmt: skip
    print(head)
    for page, label, make, case, options in corners():
        estimate, run = make(case, options)
        admit = estimate.seconds <= P.BUDGET
        line = (f"{page:9} {label:30} {estimate.runs:>7,} {estimate.evaluations:>11,} "
                f"{estimate.seconds:>7.2f} {'yes' if admit else 'no':>5}")  # fmt: skip
        if not admit:
            t = cost.longest_motion_time(lambda c, make=make, o=options: make(c, o)[0], case,
                                         P.BUDGET)  # fmt: skip
            print(line + f"   refused; advised T ≤ {t:.2f} s" if t else line + "   refused")
            if t is None:
                continue
            case = dataclasses.replace(case, motion_time=t)
            estimate, run = make(case, options)
            label = f"  at the advised T = {t:.2f} s"
            line = (f"{page:9} {label:30} {estimate.runs:>7,} {estimate.evaluations:>11,} "
                    f"{estimate.seconds:>7.2f} {'yes':>5}")  # fmt: skip
        evaluations, seconds = measured(run)
        print(line + f" {evaluations:>9,} {seconds:>7.2f} "
                     f"{evaluations / estimate.evaluations:>9.2f} "
                     f"{seconds / estimate.seconds:>6.2f}")  # fmt: skip


def arms() -> None:
    from crosslink import planar
    from crosslink.control import Control, JointMotion
    from crosslink.model import UncertainArm

    print("\nplanar arms: the estimate (from the probe's evaluations) against the clock")
    print(f"{'links':>5} {'control':9} {'runs':>6} {'evals':>6} {'probe':>6} {'est. s':>7} "
          f"{'s':>7} {'est./s':>6}")  # fmt: skip
    sec = crosslink.PAPER_SECTIONS["solid_circle"]
    opts = crosslink.StudyOptions()
    for n in (1, 2, 3):
        for kind in ("open-loop", "pd"):
            links = tuple(planar.Link(sec, 0.5 - 0.1 * k, "steel", 7850.0) for k in range(n))
            model = UncertainArm.planar(planar.PlanarArm(links, 5.0, 9.81),
                                        JointMotion((1.0,) * n, 0.5), opts,
                                        Control(kind, 10 * math.pi))  # fmt: skip
            mu, sd = model.distribution()
            probe = cost.probe_evaluations(model)
            for runs in (1, 1000, 20_000):
                x = mu + sd * np.random.default_rng(0).standard_normal((runs, len(mu)))
                evals, seconds = measured(lambda x=x, model=model: model.tips(x))
                est = cost.arm_batch_cost(model, runs, evaluations=probe).seconds
                print(f"{n:>5} {kind:9} {runs:>6} {evals:>6} {probe:>6} {est:>7.3f} "
                      f"{seconds:>7.3f} {est / seconds:>6.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
    arms()
