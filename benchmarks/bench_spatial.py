"""Benchmark: a six-joint arm's dynamics over many runs, batched against Pinocchio per run.

Issue 26 item 3 asks to decide by a benchmark between our own batched dynamics and a
maintained library. For N runs of the Puma 560 (its published parameters, each run's link
lengths and masses perturbed by 0.1 %: a tolerance study's runs differ), in one process:

  1. crosslink.spatial: inverse dynamics, the mass matrix and forward dynamics of all N runs
     in one vectorised call each;
  2. Pinocchio (C++ through Python): rnea, crba and aba, one call per run, on a model per
     run built beforehand (building is not timed);

and prints both times per call, their ratio and the largest difference; then the compiled
kernels the integrator uses (crosslink.kernels: inverse and forward dynamics, one run after
another in Numba) against the same Pinocchio calls.

    python benchmarks/bench_spatial.py [--runs 10000] [--repeat 3]

Prints figures only; asserts nothing about time (shared machines are noisy).
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from crosslink import kernels
from crosslink import spatial as sp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from tests.validation.test_spatial_peers import pinocchio_model, puma_560  # noqa: E402


def _perturbed(arm: sp.SpatialArm, runs: int, rng: np.random.Generator
               ) -> tuple[list[sp.SpatialArm], sp.SpatialParameters]:  # fmt: skip
    arms = []
    for _ in range(runs):
        links = tuple(dataclasses.replace(k, a=k.a * (1 + 1e-3 * rng.standard_normal()),
                                          d=k.d * (1 + 1e-3 * rng.standard_normal()),
                                          mass=k.mass * (1 + 1e-3 * abs(rng.standard_normal())))
                      for k in arm.links)  # fmt: skip
        arms.append(sp.SpatialArm(links, arm.gravity))
    params = [a.parameters() for a in arms]
    batch = sp.SpatialParameters(**{
        f.name: np.stack([getattr(p, f.name) for p in params])
        for f in dataclasses.fields(sp.SpatialParameters) if f.name != "gravity"
    }, gravity=params[0].gravity)  # fmt: skip
    return arms, batch


def _best(fn, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rng = np.random.default_rng(26)
    puma, _ = puma_560()
    arms, batch = _perturbed(puma, args.runs, rng)
    q, qd, qdd = rng.uniform(-1, 1, (3, args.runs, 6))
    tau_ours = sp.inverse_dynamics(batch, q, qd, qdd)
    models = [pinocchio_model(a) for a in arms]
    datas = [m.createData() for m in models]
    print(f"{args.runs:,} runs of a perturbed Puma 560, Python {platform.python_version()}, "
          f"best of {args.repeat}")  # fmt: skip
    cases = {
        "inverse dynamics": (lambda: sp.inverse_dynamics(batch, q, qd, qdd),
                             lambda: np.array([pin.rnea(m, d, q[k], qd[k], qdd[k]) for k, (m, d)
                                               in enumerate(zip(models, datas, strict=True))])),
        "mass matrix": (lambda: sp.mass_matrix(batch, q),
                        lambda: np.array([np.triu(u) + np.triu(u, 1).T for u in (
                            pin.crba(m, d, q[k]) for k, (m, d)
                            in enumerate(zip(models, datas, strict=True)))])),
        "forward dynamics": (lambda: sp.forward_dynamics(batch, q, qd, tau_ours),
                             lambda: np.array([pin.aba(m, d, q[k], qd[k], tau_ours[k])
                                               for k, (m, d)
                                               in enumerate(zip(models, datas, strict=True))])),
    }  # fmt: skip
    one = puma.parameters()  # compile (or load) the kernels first, on one run
    kernels.forward_dynamics(one, q[:2], qd[:2], tau_ours[:2])
    kernels.inverse_dynamics(one, q[:2], qd[:2], qdd[:2])
    cases["inverse dynamics (compiled)"] = (lambda: kernels.inverse_dynamics(batch, q, qd, qdd),
                                            cases["inverse dynamics"][1])  # fmt: skip
    cases["forward dynamics (compiled)"] = (
        lambda: kernels.forward_dynamics(batch, q, qd, tau_ours), cases["forward dynamics"][1])
    for name, (ours, theirs) in cases.items():
        t_ours, a = _best(ours, args.repeat)
        t_pin, b = _best(theirs, args.repeat)
        diff = float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())
        print(f"{name:28}: crosslink {t_ours * 1e3:8.1f} ms, Pinocchio per run "
              f"{t_pin * 1e3:8.1f} ms ({t_pin / args.runs * 1e6:.1f} µs a call): ratio "
              f"{t_pin / t_ours:.2f}x; "
              f"largest relative difference {diff:.1e}")  # fmt: skip


if __name__ == "__main__":
    main()
