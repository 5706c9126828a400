"""The allocation's inner probability against its baseline, and one whole allocation.

:func:`crosslink.allocate.probability_linear` is called hundreds of times by one
allocation (each step of SLSQP and each of its finite differences). Its Gauss–Legendre
nodes are now computed once (``allocate._legendre_nodes``); the baseline, measured in the
same run, computes them on every call as before (``numpy.polynomial.legendre.leggauss``).
Then one allocation of the paper's hollow trapezoid in case 1 (ε = 6 mm, P ≥ 0.9973,
10,000 confirming samples), with the number of probability calls it made.

Then the worst-case MPD allocation (:func:`crosslink.allocate.allocate_mpd`), whose
constraint is 2ⁿ integrated corners an evaluation: its gradient is now one batch of the
point and its n neighbours; the baseline, in the same run, leaves the differences to SLSQP
(n + 1 integrations a gradient, as before). On the paper's hollow trapezoid in case 1
(MPD ≤ 50 µm) and, with ``--arm``, on a two-link arm under joint PD (the example's, a solid
circle on link 1, MPD ≤ 0.6 mm: about 2.5 minutes). Prints figures and ratios; asserts
nothing.

    python benchmarks/bench_allocate.py [--arm]
"""

from __future__ import annotations

import argparse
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


def slsqp_differences(*args):
    """The MPD allocation's optimiser as before: SLSQP's own differences of the margin."""
    return _minimise_cost(*args[:6])


_minimise_cost = al._minimise_cost


def mpd_allocation(arm: UncertainArm, limit: float, label: str) -> None:
    """One MPD allocation, batched and baseline: time, integrations, cost, MPD."""
    inner = UncertainArm.tips
    batches: list[int] = []

    def counted(self, values, *args, **kwargs):
        batches.append(len(values))
        return inner(self, values, *args, **kwargs)

    out = {}
    for what, patch in (("batched gradient", None), ("baseline", slsqp_differences)):
        batches.clear()
        with mock.patch.object(UncertainArm, "tips", counted):
            if patch is None:
                start = time.perf_counter()
                a = al.allocate_mpd(arm, limit)
            else:
                with mock.patch.object(al, "_minimise_cost", patch):
                    start = time.perf_counter()
                    a = al.allocate_mpd(arm, limit)
            seconds = time.perf_counter() - start
        out[what] = (seconds, a)
        print(f"allocate_mpd ({label}), {what}: {seconds:.2f} s, {len(batches)} integrations "
              f"of {sum(batches):,} runs; cost {a.cost:.6g}, MPD {a.mpd:.6g} m, "
              f"{'converged' if not a.optimiser else a.optimiser}")
    (fast, a), (slow, b) = out["batched gradient"], out["baseline"]
    print(f"allocate_mpd ({label}): {slow / fast:.1f}x faster; cost {a.cost / b.cost:.6f} of "
          f"the baseline's; largest band change "
          f"{np.max(np.abs(a.tolerances / b.tolerances - 1)):.2e} (relative)")


def mpd_main(with_arm: bool) -> None:
    one = UncertainArm.link(crosslink.PAPER_SECTIONS["hollow_trapezoid"],
                            crosslink.PAPER_CASES[1], crosslink.StudyOptions(),
                            "hollow_trapezoid", "1")  # fmt: skip
    al.allocate_mpd(one, 5e-5)  # warm
    mpd_allocation(one, 5e-5, "paper case 1, hollow trapezoid, MPD <= 50 um")
    if with_arm:
        from crosslink.cli import _arm_models
        from crosslink.designfile import load_design

        arm = _arm_models(load_design(str(ROOT / "examples" / "two_link_arm.toml")))[0]
        mpd_allocation(arm, 6e-4, "two-link PD arm, solid circle on link 1, MPD <= 0.6 mm")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arm", action="store_true", help="also the two-link PD arm (~2.5 min)")
    args = parser.parse_args()
    main()
    mpd_main(args.arm)
