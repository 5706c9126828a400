"""The allocation's inner probability against its baseline, and one whole allocation.

:func:`crosslink.allocate.probability_linear` is called hundreds of times by one
allocation (each step of SLSQP and each of its finite differences). Its Gauss–Legendre
nodes are now computed once (``allocate._legendre_nodes``); the baseline, measured in the
same run, computes them on every call as before (``numpy.polynomial.legendre.leggauss``).
Then one allocation of the paper's hollow trapezoid in case 1 (ε = 6 mm, P ≥ 0.9973,
10,000 confirming samples), with the number of probability calls it made. Prints figures
and ratios; asserts nothing.

    python benchmarks/bench_allocate.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path
from unittest import mock

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import crosslink  # noqa: E402
from crosslink import allocate as al  # noqa: E402
from crosslink.model import UncertainArm  # noqa: E402

COV = np.array([[1.0e-6, 2.0e-7], [2.0e-7, 4.0e-7]])  # [m²]
EPSILON = 2e-3  # [m]


def per_call(fn, repeats: int = 7, number: int = 200) -> float:
    """The median over ``repeats`` of the mean time of ``number`` calls [s]."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - start) / number)
    return statistics.median(times)


def baseline_nodes():
    """The nodes as every call computed them before (no cache)."""
    return np.polynomial.legendre.leggauss(al._NODES)


def main() -> None:
    cached = per_call(lambda: al.probability_linear(COV, EPSILON))
    with mock.patch.object(al, "_legendre_nodes", baseline_nodes):
        before = per_call(lambda: al.probability_linear(COV, EPSILON))
        old_value = al.probability_linear(COV, EPSILON)
    same = old_value == al.probability_linear(COV, EPSILON)
    print(f"probability_linear: {cached * 1e3:.3f} ms a call, baseline (nodes every call) "
          f"{before * 1e3:.3f} ms: {before / cached:.1f}x faster; same value: {same}")

    arm = UncertainArm.link(crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1],
                            crosslink.StudyOptions(), "hollow_trapezoid", "1")
    calls = 0
    inner = al.probability_linear

    def counted(*args, **kwargs):
        nonlocal calls
        calls += 1
        return inner(*args, **kwargs)

    al.allocate(arm, 6e-3, 0.9973, samples=10_000)  # warm: imports, caches, first solves
    timings: dict[str, float] = {}
    for label, patch in (("cached nodes", None), ("baseline", baseline_nodes)):
        calls = 0
        with mock.patch.object(al, "probability_linear", counted):
            if patch is None:
                start = time.perf_counter()
                result = al.allocate(arm, 6e-3, 0.9973, samples=10_000)
            else:
                with mock.patch.object(al, "_legendre_nodes", patch):
                    start = time.perf_counter()
                    again = al.allocate(arm, 6e-3, 0.9973, samples=10_000)
            seconds = time.perf_counter() - start
        timings[label] = seconds
        print(f"allocate (paper case 1, hollow trapezoid), {label}: {seconds:.2f} s, "
              f"{calls} probability calls")
    print(f"allocate: {timings['baseline'] / timings['cached nodes']:.1f}x faster")
    print("same tolerances:", bool(np.array_equal(result.tolerances, again.tolerances)))


if __name__ == "__main__":
    main()
