"""Benchmark: a design sweep of at least 10⁴ designs, serial and on a Dask LocalCluster.

Five families (hollow circle, solid and hollow rectangle, rectangular tube, hollow
trapezoid), --designs points each (default 2048: 10,240 draws), free area so that nearly
every point is a design, case 1, one tolerance level; each design's worst-case study and
beam measures. Runs, in one process:

  1. crosslink.sweep.sweep_designs(scheduler="serial"): the chunks one after another;
  2. the same on a LocalCluster of --workers processes (default: this machine's cores),
     timed from the cluster's start (startup included) and again on a warm cluster;

and prints the times, the speed-ups and whether the two CSVs are identical.

    python benchmarks/bench_sweep.py [--designs 2048] [--chunk 256] [--workers N]

Prints figures only; asserts nothing about time (shared machines are noisy).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

from crosslink import sweep as sw
from crosslink.export import table_csv

FAMILIES = ["hollow_circle", "solid_rectangle", "hollow_rectangle", "rectangular_tube",
            "hollow_trapezoid"]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=2048)
    parser.add_argument("--chunk", type=int, default=256)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    from dask.distributed import Client

    common = dict(families=FAMILIES, designs=args.designs, cases=[1], area=None,
                  chunk=args.chunk)  # fmt: skip
    print(f"python {platform.python_version()}, {os.cpu_count()} cores, "
          f"{args.workers} workers, chunk {args.chunk}")  # fmt: skip
    t = time.perf_counter()
    serial = sw.sweep_designs(**common)
    t_serial = time.perf_counter() - t
    n = len(serial.frame)
    print(f"designs: {n:,} ({sum(serial.skipped.values())} drawn points formed none), "
          f"{serial.chunks} chunks")  # fmt: skip
    print(f"serial:            {t_serial:8.2f} s  ({t_serial / n * 1e3:.2f} ms per design)")
    t = time.perf_counter()
    with sw.local_cluster(args.workers) as cluster, Client(cluster) as client:
        cold = sw.sweep_designs(**common, scheduler=client)
        t_cold = time.perf_counter() - t
        t = time.perf_counter()
        warm = sw.sweep_designs(**common, scheduler=client)
        t_warm = time.perf_counter() - t
    print(f"dask, with startup: {t_cold:8.2f} s  speed-up {t_serial / t_cold:.2f}x")
    print(f"dask, warm cluster: {t_warm:8.2f} s  speed-up {t_serial / t_warm:.2f}x "
          f"(ideal {args.workers}x)")  # fmt: skip
    same = table_csv(serial.frame) == table_csv(cold.frame) == table_csv(warm.frame)
    print(f"identical CSVs: {same}")


if __name__ == "__main__":
    main()
