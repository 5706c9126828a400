"""Benchmark: Monte Carlo of a six-axis arm under PD, crosslink against a per-run loop.

Issue 26 asks, in one run: 10⁴ Monte Carlo runs of a six-axis arm (quintic moves, PD), the
time of crosslink, of a per-run loop over Pinocchio's forward dynamics with ``solve_ivp``,
and the ratio (the goal: at least 10 times the loop, and under 10 s on two cores).

* **crosslink**: ``propagate_model(UncertainArm.spatial(six_axis_arm(), ...), "monte-carlo",
  N)`` — every run in one batch through the one integrator and the compiled dynamics
  (:mod:`crosslink.kernels`), from drawing the parameters to the ellipsoid;
* **the loop**: the same runs (the same parameter values, drawn from the same seed), each
  built into its own Pinocchio model beforehand (not timed) and integrated on its own by
  ``scipy.integrate.solve_ivp`` (DOP853, the same tolerances) over ``pinocchio.aba``, the
  nominal torque from ``pinocchio.rnea`` and the same PD law. The loop runs ``--loop`` of
  the N runs and its time is scaled to N (it is linear in N: every run is the same work);
  its ends are compared with crosslink's for those runs.

    python benchmarks/bench_spatial_mc.py [--runs 10000] [--loop 100] [--rtol 1e-8]

Prints figures only; asserts nothing about time (shared machines are noisy).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

import crosslink
from crosslink import spatial as sp
from crosslink.control import Control
from crosslink.dynamics import SolverOptions, count_evaluations
from crosslink.model import UncertainArm, spatial_run_parameters, torque_columns
from crosslink.presets import six_axis_arm, six_axis_motion
from crosslink.propagation import normalise_seed, propagate_model, standard_draws

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from tests.validation.test_spatial_peers import pinocchio_model  # noqa: E402


def _arm_of_run(p: sp.SpatialParameters, r: int) -> sp.SpatialArm:
    links = tuple(sp.DHLink(float(p.a[r, j]), float(p.alpha[j]), float(p.d[r, j]),
                            float(p.offset[j]), float(p.mass[r, j]), tuple(p.com[r, j]),
                            tuple(map(tuple, p.inertia[r, j])), float(p.armature[j]))
                  for j in range(p.n))  # fmt: skip
    return sp.SpatialArm(links, tuple(p.gravity))


def _loop(model: UncertainArm, values: np.ndarray, runs: int, solver: SolverOptions
          ) -> tuple[float, np.ndarray]:  # fmt: skip
    """The per-run loop over the first ``runs`` runs: its wall time [s] and their tips."""
    arm, motion, ctrl = model.arm, model.motion, model.control
    assert isinstance(arm, sp.SectionArm)
    assert motion is not None
    assert ctrl is not None
    params = spatial_run_parameters(arm, values[:runs])
    errors = values[:runs, torque_columns(model.names, arm.n)]
    nominal = pinocchio_model(arm.rigid())
    d_nom = nominal.createData()
    models = [pinocchio_model(_arm_of_run(params, r)) for r in range(runs)]
    datas = [m.createData() for m in models]
    q0, qf, t_end = np.array(motion.start), np.array(motion.targets), motion.motion_time
    inertia = pin.crba(nominal, d_nom, q0)
    inertia = np.triu(inertia) + np.triu(inertia, 1).T
    kp = ctrl.bandwidth**2 * inertia
    kd = 2 * ctrl.damping * ctrl.bandwidth * inertia
    n = arm.n
    ends = np.empty((runs, n))
    start = time.perf_counter()
    for r in range(runs):
        m_run, d_run, scale = models[r], datas[r], 1 + errors[r]

        def rhs(t: float, y: np.ndarray, m_run=m_run, d_run=d_run, scale=scale) -> np.ndarray:
            q, qd = y[:n], y[n:]
            s = t / t_end
            delta = qf - q0
            q_d = q0 + delta * (10 * s**3 - 15 * s**4 + 6 * s**5)
            qd_d = delta * (30 * s**2 - 60 * s**3 + 30 * s**4) / t_end
            qdd_d = delta * (60 * s - 180 * s**2 + 120 * s**3) / t_end**2
            command = (pin.rnea(nominal, d_nom, q_d, qd_d, qdd_d) + kp @ (q_d - q)
                       + kd @ (qd_d - qd))  # fmt: skip
            return np.concatenate([qd, pin.aba(m_run, d_run, q, qd, scale * command)])

        sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([q0, np.zeros(n)]),
                        method=solver.method, rtol=solver.rtol, atol=solver.atol)  # fmt: skip
        ends[r] = sol.y[:n, -1]
    seconds = time.perf_counter() - start
    return seconds, sp.forward_kinematics(params, ends)[..., :3, 3]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--loop", type=int, default=100, help="runs the loop integrates")
    parser.add_argument("--rtol", type=float, default=1e-8)
    args = parser.parse_args()
    solver = SolverOptions(rtol=args.rtol, atol=args.rtol * 1e-2, time_limit=600)
    options = crosslink.StudyOptions(solver=solver)
    model = UncertainArm.spatial(six_axis_arm(), six_axis_motion(), options, Control("pd"))
    print(f"six-axis arm (crosslink.presets.six_axis_arm), {model.n_parameters} uncertain "
          f"parameters, PD at 5 Hz, {args.runs:,} Monte Carlo runs, DOP853 rtol {args.rtol:g} "
          f"atol {solver.atol:g}; Python {platform.python_version()}, {os.cpu_count()} cores")
    propagate_model(model, "monte-carlo", 8, seed=1)  # compile (or load) the kernels
    with count_evaluations() as counts:
        start = time.perf_counter()
        result = propagate_model(model, "monte-carlo", args.runs, seed=1)
        ours = time.perf_counter() - start
    z = standard_draws("monte-carlo", args.runs, model.n_parameters, normalise_seed(1))
    values = model.values_at(z)
    loop, tips = _loop(model, values, args.loop, solver)
    assert result.points is not None
    diff = float(np.abs(tips - result.points[: args.loop]).max())
    scaled = loop / args.loop * args.runs
    m = result.measures
    print(f"crosslink : {ours:8.2f} s for {args.runs:,} runs ({counts[0]:,} evaluations of "
          f"the batch), MPD {m.mpd * 1e3:.4f} mm, semi-axes "
          + ", ".join(f"{a * 1e3:.4f}" for a in m.semi_axes) + " mm")
    print(f"loop      : {loop:8.2f} s for {args.loop:,} runs -> {scaled:8.1f} s for "
          f"{args.runs:,} ({loop / args.loop * 1e3:.1f} ms a run)")
    print(f"ratio     : {scaled / ours:8.1f}x the loop; tips of the looped runs agree to "
          f"{diff:.1e} m")


if __name__ == "__main__":
    main()
