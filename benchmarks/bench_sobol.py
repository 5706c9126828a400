"""Benchmark: Sobol' indices of the one-link arm, plain and with the tangent control variate.

Issue 14's criterion: every 95 % half-width of the tip distance's indices (hollow trapezoid,
case 1) at most 0.02 with N ≤ 2¹². For each setting, over --seeds seeds: the widest
half-width (its range), the median time of one analysis, and the runs of the arm. The
baseline, measured in the same run, is the plain estimate at N = 2¹⁴, the smallest N at
which the plain estimates meet the criterion; the ratios are against it.

    python benchmarks/bench_sobol.py [--seeds 6]

Prints figures only; asserts nothing about time.
"""

from __future__ import annotations

import argparse
import statistics
import time

import crosslink
from crosslink import gsa

SETTINGS = [(2**14, "none"), (2**12, "none"), (2**10, "tangent"), (2**11, "tangent"),
            (2**12, "tangent")]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=6)
    args = parser.parse_args()
    section, case = crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1]
    gsa.link_sobol(section, case, 64, seed=0)  # warm: imports, the first integration
    rows = []
    for n, control in SETTINGS:
        widest, seconds = [], []
        for seed in range(args.seeds):
            start = time.perf_counter()
            study = gsa.link_sobol(section, case, n, seed=seed, control=control)
            seconds.append(time.perf_counter() - start)
            d = study.indices["distance"]
            widest.append(max(d.first_ci.max(), d.total_ci.max()))
        rows.append((n, control, min(widest), max(widest), statistics.median(seconds),
                     study.runs))  # fmt: skip
    base_time, base_runs = rows[0][4], rows[0][5]
    print(
        f"hollow trapezoid, case 1, tip distance; {args.seeds} seeds; baseline: plain, "
        f"N = 2^14 ({base_time:.2f} s, {base_runs:,} runs of the arm)"
    )
    print(
        f"{'N':>7} {'control':>8} {'widest half-width':>19} {'time':>8} {'× base':>7} "
        f"{'arm runs':>9} {'× base':>7}  <= 0.02"
    )
    for n, control, low, high, sec, runs in rows:
        print(
            f"{n:>7,} {control:>8} {low:>9.4f}-{high:<9.4f} {sec:>7.2f}s {sec / base_time:>7.2f} "
            f"{runs:>9,} {runs / base_runs:>7.3f}  {'all' if high <= 0.02 else 'not all'}"
        )


if __name__ == "__main__":
    main()
