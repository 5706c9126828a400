"""Benchmark: a Sobol' analysis and an optimisation, serial and on a warm Dask LocalCluster.

Issue 14 item 4: besides sweeps (``bench_sweep.py``), the Sobol' runs and the optimiser's
populations run on Dask. In one process:

  1. ``link_sobol`` of the hollow trapezoid, case 1, N = --samples (8 scramblings, one
     task each), serial and on the cluster;
  2. ``optimise_section`` of a rectangular tube for MPD at equal area, --generations
     generations, --chunk designs per task, serial and on the cluster;

each on a cluster of --workers processes already started and warmed (its start is paid once
per command; it is printed too), with whether the results are identical.

    python benchmarks/bench_dask.py [--samples 32768] [--generations 20] [--chunk 16]

Prints figures only; asserts nothing about time.
"""

from __future__ import annotations

import argparse
import os
import time

import crosslink
from crosslink import gsa, optimise
from crosslink.tasks import local_cluster


def timed(fn):
    start = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2**15)
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--chunk", type=int, default=16)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    from dask.distributed import Client

    section, case = crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1]
    opt = {"generations": args.generations, "chunk": args.chunk}
    # the plain estimates: the tangent control's own sample runs here either way, and would
    # blur what the cluster does with the arm's runs
    plain = {"control": "none"}
    sobol_serial, t_sobol = timed(lambda: gsa.link_sobol(section, case, args.samples, seed=1,
                                                         **plain))  # fmt: skip
    opt_serial, t_opt = timed(lambda: optimise.optimise_section("rectangular_tube", case, **opt))
    start = time.perf_counter()
    with local_cluster(args.workers) as cluster, Client(cluster) as client:
        t_start = time.perf_counter() - start
        # warm: every worker imports crosslink and SciPy once (about 1 s), as in a long session
        gsa.link_sobol(section, case, 64, seed=0, scheduler=client, **plain)
        sobol_dask, t_sobol_d = timed(lambda: gsa.link_sobol(
            section, case, args.samples, seed=1, scheduler=client, **plain))  # fmt: skip
        opt_dask, t_opt_d = timed(lambda: optimise.optimise_section(
            "rectangular_tube", case, scheduler=client, **opt))  # fmt: skip
    runs = sobol_serial.runs
    print(f"cores: {os.cpu_count()}, Dask workers: {args.workers}; cluster start {t_start:.1f} s")
    print(f"Sobol' N = {args.samples:,} ({runs:,} runs, 8 tasks): serial {t_sobol:.2f} s, "
          f"Dask {t_sobol_d:.2f} s, speed-up {t_sobol / t_sobol_d:.2f}x; identical: "
          f"{sobol_dask.frame().equals(sobol_serial.frame())}")  # fmt: skip
    same = opt_dask.section == opt_serial.section and opt_dask.value == opt_serial.value
    print(f"optimiser, {args.generations} generations, {opt_serial.evaluations:,} designs, "
          f"chunk {args.chunk}: serial {t_opt:.2f} s, Dask {t_opt_d:.2f} s, speed-up "
          f"{t_opt / t_opt_d:.2f}x; identical: {same}")  # fmt: skip


if __name__ == "__main__":
    main()
