"""Benchmark: the full paper study (6 sections x 4 cases, worst case), batched vs per run.

Runs, in one process:
  1. crosslink.run_study() -- every run of every section and case in one solve_ivp call;
  2. a loop of one solve_ivp call per run, on the same physical-time dynamics, at the same
     method and tolerances (DOP853, rtol 1e-12, atol 1e-14);
and prints both times, their ratio and the largest end-angle difference, and the share of
the study's time its beam measures (crosslink.beam) take. Also shows how a loose tolerance
(MATLAB ode45's defaults: RK45, RelTol 1e-3, AbsTol 1e-6) inflates the MPD.

    python benchmarks/bench_study.py [--repeat 20]

Prints figures only; asserts nothing about time (shared machines are noisy).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

import crosslink
from crosslink.arm import gravity_coefficient, joint_inertia
from crosslink.beam import _measures as beam_measures_of
from crosslink.beam import motion_grid
from crosslink.dynamics import nominal_torque
from crosslink.materials import material
from crosslink.sections import in_plane_moments
from crosslink.sensitivity import _inertia_sensitivity


def per_run_loop(result: crosslink.StudyResult, rtol: float, atol: float) -> np.ndarray:
    """End angles of every run, one solve_ivp call each, in physical time."""
    opts = result.options
    rho, l0 = opts.density, opts.link_length
    angles = []
    for r in result.results:
        case, traj = r.case, r.case.trajectory
        nom = r.section.properties
        m_nom = joint_inertia(nom.area, in_plane_moments(nom)[0], l0, rho, case.payload_mass)
        g_nom = gravity_coefficient(nom.area, l0, rho, case.payload_mass, case.gravity)
        n_dim = len(r.section.dimension_names())
        for values in r.parameter_values:
            props = r.section.formula(*values[:n_dim])
            l, delta = values[n_dim], values[n_dim + 1]
            m_run = joint_inertia(props[0], props[2], l, rho, case.payload_mass)
            g_run = gravity_coefficient(props[0], l, rho, case.payload_mass, case.gravity)

            def rhs(
                t, y, m_run=m_run, g_run=g_run, delta=delta, traj=traj, m_nom=m_nom, g_nom=g_nom
            ):
                tau = (1 + delta) * nominal_torque(traj, m_nom, g_nom, t)
                return [y[1], (tau - g_run * np.cos(y[0])) / m_run]

            sol = solve_ivp(rhs, (0, case.motion_time), [0.0, 0.0], method="DOP853",
                            rtol=rtol, atol=atol)  # fmt: skip
            angles.append(sol.y[0, -1])
    return np.array(angles)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20, help="timed repeats of the study")
    args = parser.parse_args()

    crosslink.run_study()  # warm up imports and caches
    times = []
    for _ in range(args.repeat):
        _inertia_sensitivity.cache_clear()  # time the whole study, not a warm cache
        start = time.perf_counter()
        result = crosslink.run_study()
        times.append(time.perf_counter() - start)
    n_runs = sum(r.n_runs for r in result.results)
    batched = statistics.median(times)

    solver = result.options.solver
    start = time.perf_counter()
    loop_angles = per_run_loop(result, solver.rtol, solver.atol)
    loop = time.perf_counter() - start
    ours = np.concatenate([r.end_angles for r in result.results])
    diff = float(np.max(np.abs(ours - loop_angles)))

    print(
        f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}"
    )
    print(f"full paper study: {len(result.results)} section-cases, {n_runs} worst-case runs")
    print(
        f"batched run_study    : median {batched * 1e3:8.1f} ms  (min {min(times) * 1e3:.1f} ms,"
        f" {args.repeat} repeats)"
    )
    print(f"per-run solve_ivp    : {loop * 1e3:8.1f} ms  (one call per run, same method/tolerance)")
    print(f"speed-up             : {loop / batched:8.1f} x")
    print(f"max |Δ end angle|    : {diff:.3e} rad")

    # The beam measures' share of the study: the same measures alone, timed in this run.
    grid_times = []
    opts = result.options
    steel = material(opts.material)
    for _ in range(args.repeat):
        start = time.perf_counter()
        grids: dict = {}
        for r in result.results:
            if r.case not in grids:
                grids[r.case] = motion_grid(r.case)
            beam_measures_of(r.section, r.case, grids[r.case], opts.link_length, opts.density,
                             steel, opts.in_plane_axis)  # fmt: skip
        grid_times.append(time.perf_counter() - start)
    structural = statistics.median(grid_times)
    print(f"of which beam measures: median {structural * 1e3:8.2f} ms  "
          f"({structural / batched:.1%} of the study)")  # fmt: skip

    print("\nsolver tolerance and the MPD (solid circle, case 1):")
    for label, opts in (
        ("DOP853 rtol 1e-12 (default)", crosslink.SolverOptions()),
        ("RK45 rtol 1e-6", crosslink.SolverOptions("RK45", 1e-6, 1e-9)),
        ("RK45 rtol 1e-3 (ode45 default)", crosslink.SolverOptions("RK45", 1e-3, 1e-6)),
    ):
        r = crosslink.run_study(["solid_circle"], [1], solver=opts).results[0]
        print(
            f"  {label:32s} MPD {r.measures.mpd:.4e} m   nominal run misses the target by "
            f"{r.nominal_error:.2e} m"
        )


if __name__ == "__main__":
    main()
