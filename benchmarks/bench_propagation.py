"""Benchmark: Monte Carlo propagation, vectorised across samples, against a per-sample loop.

  1. 100,000 Monte Carlo samples of one section (hollow rectangle) in case 1;
  2. 100,000 samples of each of the six sections in case 1;
  3. a loop of one solve_ivp call per sample (same method and tolerance) on a measured subset,
     extrapolated per sample; the ratio is per sample.

    python benchmarks/bench_propagation.py [--samples 100000] [--subset 300]

Prints figures; asserts nothing about time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

import crosslink
from crosslink.model import UncertainArm
from crosslink.propagation import propagate
from crosslink.study import StudyOptions
from crosslink.trajectory import normalised_acceleration, normalised_position


def per_sample_loop(section, case, n: int) -> float:
    """Seconds per sample of one solve_ivp call per Monte Carlo sample."""
    opts = StudyOptions()
    arm = UncertainArm.link(section, case, opts)
    group = arm.runs
    assert group is not None  # the paper's arm
    mean, sigma = arm.distribution()
    values = mean + sigma * np.random.default_rng(0).standard_normal((n, len(mean)))
    c = group.coefficients(values, opts)
    solver = opts.solver
    start = time.perf_counter()
    for i in range(n):
        a, b, cc, d, tf = c.A[i], c.B[i], c.C[i], c.D[i], c.theta_final[i]

        def rhs(s, y, a=a, b=b, cc=cc, d=d, tf=tf):
            acc = a * normalised_acceleration(s) + b * np.cos(tf * normalised_position(s))
            return [y[1], acc - cc * np.cos(y[0]) + d]

        solve_ivp(rhs, (0, 1), [0.0, 0.0], method=solver.method, rtol=solver.rtol,
                  atol=solver.atol)  # fmt: skip
    return (time.perf_counter() - start) / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100_000)
    parser.add_argument("--subset", type=int, default=300)
    args = parser.parse_args()
    case = crosslink.PAPER_CASES[1]
    section = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    propagate(section, case, "monte-carlo", 1000, seed=0)  # warm up

    start = time.perf_counter()
    one = propagate(section, case, "monte-carlo", args.samples, seed=1)
    t_one = time.perf_counter() - start
    start = time.perf_counter()
    for sec in crosslink.PAPER_SECTIONS.values():
        propagate(sec, case, "monte-carlo", args.samples, seed=1)
    t_six = time.perf_counter() - start
    loop = per_sample_loop(section, case, args.subset)
    vectorised = t_one / args.samples

    print(f"Monte Carlo, {args.samples:,} samples, hollow rectangle, case 1: {t_one:.2f} s"
          f"  (MPD {one.measures.mpd:.4e} m ± {one.mpp_std_error:.1e} m)")  # fmt: skip
    print(f"Monte Carlo, {args.samples:,} samples x 6 sections, case 1    : {t_six:.2f} s")
    print(
        f"per-sample solve_ivp loop ({args.subset} samples measured)     : "
        f"{loop * 1e3:.2f} ms per sample → {loop * args.samples:.0f} s for {args.samples:,}"
    )
    print(
        f"vectorised                                              : "
        f"{vectorised * 1e6:.1f} µs per sample, {loop / vectorised:.0f} x faster"
    )


if __name__ == "__main__":
    main()
