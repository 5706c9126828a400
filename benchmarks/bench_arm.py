"""Benchmark: a two-link arm's worst-case study, batched vs one solve_ivp per run.

The issue-12 case: two hollow trapezoids (the paper's Table 2 size), l = 0.5 m each, a 5 kg
payload, gravity, q: (0, 0) → (π/3, π/6) in 0.5 s, open loop; 12 uncertain parameters,
4096 worst-case runs. Runs, in one process:

  1. crosslink.multilink.run_arm_study(): every run in one batch (DOP853, rtol 1e-12);
  2. a loop of one solve_ivp call per run on the same model in physical time (M, C, G
     written for one run in plain floats, the same method and tolerances), timed on
     --sample runs spread over the design and scaled to all 4096;

and prints both times, their ratio and the largest end-angle difference on the sampled
runs. The same for PD control and for three links (18 parameters exceed the 2^16 cap, so
three solid circles: 9 parameters, 512 runs). Last, the six-section comparison on link 1
(link 2 a solid circle): compare_link_sections' one batch against one study per section.

    python benchmarks/bench_arm.py [--repeat 5] [--sample 64]

Prints figures only; asserts nothing about time (shared machines are noisy).
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

import crosslink
from crosslink import multilink as ml
from crosslink import planar


def _terms(mu, nu, ic, g, q, qd):
    """M and h = −(C q̇ + G) in plain floats (math, lists): a lean per-run model."""
    n = len(q)
    phi, w, acc, accw = [], [], 0.0, 0.0
    for j in range(n):
        acc += q[j]
        accw += qd[j]
        phi.append(acc)
        w.append(accw)
    c, s = [math.cos(x) for x in phi], [math.sin(x) for x in phi]
    d = [[0.0] * n for _ in range(n)]
    f = [-g * nu[j] * c[j] for j in range(n)]
    for j in range(n):
        d[j][j] = mu[j][j] + ic[j]
        for k in range(j + 1, n):
            sd = s[j] * c[k] - c[j] * s[k]
            d[j][k] = d[k][j] = mu[j][k] * (c[j] * c[k] + s[j] * s[k])
            f[j] -= mu[j][k] * sd * w[k] ** 2
            f[k] += mu[j][k] * sd * w[j] ** 2
    m = [[sum(d[j][k] for j in range(a, n) for k in range(b, n)) for b in range(n)]
         for a in range(n)]  # fmt: skip
    return m, [sum(f[a:]) for a in range(n)]


def loop(result: ml.ArmResult, picked: np.ndarray) -> tuple[float, float]:
    """Seconds per run of a per-run solve_ivp, and the largest end-angle difference [rad].

    Each run's right-hand side is written for one run in plain floats (math and lists, a
    2×2 or 3×3 solve by numpy), the lean loop one would write without batching.
    """
    arm, motion, n = result.arm, result.motion, result.arm.n
    nom = arm.parameters()
    nom_p = (nom.mu.tolist(), nom.nu.tolist(), nom.inertia.tolist(), nom.gravity)
    kp, kd = result.gains if result.gains is not None else (None, None)
    started = time.perf_counter()
    worst = 0.0
    for k in picked:
        one = ml._run_parameters(arm, result.parameter_values[k : k + 1])
        run_p = (one.mu[0].tolist(), one.nu[0].tolist(), one.inertia[0].tolist(), one.gravity)
        scale = 1 + result.parameter_values[k, -n:]

        def rhs(t, y, run_p=run_p, scale=scale):
            q_d, qd_d, qdd_d = motion.at(t / motion.motion_time)
            m, h = _terms(*nom_p, q_d.tolist(), qd_d.tolist())
            u = np.array(m) @ qdd_d - np.array(h)
            if kp is not None:
                u = u + kp @ (q_d - y[:n]) + kd @ (qd_d - y[n:])
            m, h = _terms(*run_p, y[:n].tolist(), y[n:].tolist())
            return np.concatenate([y[n:], np.linalg.solve(m, scale * u + np.array(h))])

        sol = solve_ivp(rhs, (0, motion.motion_time), np.zeros(2 * n), method="DOP853",
                        rtol=1e-12, atol=1e-14)  # fmt: skip
        worst = max(worst, float(np.max(np.abs(sol.y[:n, -1] - result.end_joint_angles[k]))))
    return (time.perf_counter() - started) / len(picked), worst


def bench(label: str, arm: planar.PlanarArm, motion: ml.JointMotion, control: ml.Control,
          repeat: int, sample: int) -> None:  # fmt: skip
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        result = ml.run_arm_study(arm, motion, control=control)
        times.append(time.perf_counter() - started)
    batch = statistics.median(times)
    runs = len(result.levels)
    picked = np.linspace(0, runs - 1, min(sample, runs)).astype(int)
    per_run, worst = loop(result, picked)
    print(f"{label}: {len(result.parameter_names)} parameters, {runs} runs")
    print(f"  batched study      {batch:8.3f} s   (median of {repeat}; min {min(times):.3f} s)")
    print(f"  per-run solve_ivp  {per_run * runs:8.3f} s   ({per_run * 1e3:.1f} ms/run x {runs},"
          f" timed on {len(picked)} runs)")  # fmt: skip
    print(f"  ratio              {per_run * runs / batch:8.0f} x")
    print(f"  largest end-angle difference {worst:.2e} rad;  MPD {result.measures.mpd:.4g} m,"
          f" minor/major axis {result.axis_ratio:.4f}")  # fmt: skip


def bench_compare(arm: planar.PlanarArm, motion: ml.JointMotion, control: ml.Control,
                  repeat: int) -> None:  # fmt: skip
    """The paper's six on link 1: one batch against one run_arm_study per section."""
    six = dict(crosslink.PAPER_SECTIONS)

    def separately() -> dict[str, ml.ArmResult]:
        out = {}
        for name, section in six.items():
            own = planar.PlanarArm((planar.Link(section, 0.5), *arm.links[1:]), arm.payload_mass,
                                   arm.gravity)  # fmt: skip
            out[name] = ml.run_arm_study(own, motion, control=control)
        return out

    timed = {}
    for label, make in (("one batch", lambda: ml.compare_link_sections(arm, 1, six, motion,
                                                                        control=control)),
                        ("one study per section", separately)):  # fmt: skip
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            result = make()
            times.append(time.perf_counter() - start)
        timed[label] = (statistics.median(times), result)
    (batch, together), (alone, apart) = timed["one batch"], timed["one study per section"]
    worst = max(float(np.max(np.abs(together[n].end_positions - apart[n].end_positions)))
                for n in six)  # fmt: skip
    runs = sum(len(r.levels) for r in together.values())
    print(f"six sections on link 1 ({control.kind}): {runs} runs")
    print(f"  one batch          {batch:8.3f} s   (median of {repeat})")
    print(f"  one study each     {alone:8.3f} s")
    print(f"  ratio              {alone / batch:8.1f} x;  largest tip difference {worst:.2e} m")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sample", type=int, default=64)
    args = parser.parse_args()
    print(f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"{platform.machine()}")  # fmt: skip
    ht = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    two = planar.PlanarArm((planar.Link(ht, 0.5), planar.Link(ht, 0.5)), 5.0, 9.81)
    motion = ml.JointMotion((math.pi / 3, math.pi / 6), 0.5)
    bench("two hollow trapezoids, open loop", two, motion, ml.Control(), args.repeat,
          args.sample)  # fmt: skip
    bench("two hollow trapezoids, PD (5 Hz, ζ = 1, feed-forward)", two, motion,
          ml.Control("pd"), args.repeat, args.sample)  # fmt: skip
    sc = crosslink.PAPER_SECTIONS["solid_circle"]
    three = planar.PlanarArm(tuple(planar.Link(sc, 0.4) for _ in range(3)), 2.0, 9.81)
    bench("three solid circles, open loop", three, ml.JointMotion((0.8, 0.4, -0.3), 0.5),
          ml.Control(), args.repeat, args.sample)  # fmt: skip
    pair = planar.PlanarArm((planar.Link(ht, 0.5), planar.Link(sc, 0.4)), 5.0, 9.81)
    for control in (ml.Control(), ml.Control("pd")):
        bench_compare(pair, ml.JointMotion((math.pi / 3, math.pi / 6), 0.5), control,
                      args.repeat)  # fmt: skip


if __name__ == "__main__":
    main()
