"""A spatial arm's runs, driven by crosslink's one integrator, against an independent one.

:func:`crosslink.control.integrate_arm` integrates every run of a spatial arm in one batch,
in normalised time, with crosslink's Newton–Euler and composite-rigid-body dynamics. The
reference integrates each run on its own, in physical time, with SciPy's ``solve_ivp`` over
Pinocchio's articulated-body algorithm (``pinocchio.aba``), the nominal torques from
Pinocchio's own RNEA, the gains from its CRBA and the quintic written out here: nothing of
crosslink's dynamics or trajectory. The issue asks 1e-8 rad; the ends agree to 2e-13 rad
(measured), and the test holds them to 1e-11. The PD runs' reference takes about 3,300
evaluations of each run's dynamics, and runs in the slow lane.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

from crosslink import spatial as sp
from crosslink.control import Control, JointMotion, integrate_arm, pd_gains
from crosslink.dynamics import SolverOptions

from .test_spatial_peers import pinocchio_model, puma_560, random_arm

#: The issue asks 1e-8 rad; the ends agree to 2e-13 (measured), so the test holds 1e-11.
ANGLE_TOL = 1e-11


def perturbed(arm: sp.SpatialArm, rng: np.random.Generator) -> sp.SpatialArm:
    """The arm with every length, mass and centre of mass off by up to 2 %."""
    links = []
    for k in arm.links:
        f = 1 + 0.02 * rng.uniform(-1, 1, 4)
        links.append(dataclasses.replace(k, a=k.a * f[0], d=k.d * f[1], mass=k.mass * f[2],
                                         com=tuple(c * f[3] for c in k.com)))  # fmt: skip
    return sp.SpatialArm(tuple(links), arm.gravity)


def stacked(arms: list[sp.SpatialArm]) -> sp.SpatialParameters:
    """The runs' parameters, one row per arm."""
    ps = [a.parameters() for a in arms]
    fields = {f.name: np.stack([getattr(p, f.name) for p in ps])
              for f in dataclasses.fields(sp.SpatialParameters) if f.name != "gravity"}  # fmt: skip
    return sp.SpatialParameters(**fields, gravity=ps[0].gravity)


def quintic(q0: np.ndarray, qf: np.ndarray, t: float, time: float) -> tuple[np.ndarray, ...]:
    """Rest-to-rest quintic: q, q̇, q̈ at t [s] of a move of ``time`` [s]."""
    s = t / time
    d = qf - q0
    return (q0 + d * (10 * s**3 - 15 * s**4 + 6 * s**5),
            d * (30 * s**2 - 60 * s**3 + 30 * s**4) / time,
            d * (60 * s - 180 * s**2 + 120 * s**3) / time**2)  # fmt: skip


def reference_end(nominal: sp.SpatialArm, run: sp.SpatialArm, q0: np.ndarray, qf: np.ndarray,
                  time: float, error: np.ndarray, ctrl: Control) -> np.ndarray:  # fmt: skip
    """q(T) of one run by solve_ivp over Pinocchio, τ = (1 + δ)(τ_nom + PD)."""
    m_nom, m_run = pinocchio_model(nominal), pinocchio_model(run)
    d_nom, d_run = m_nom.createData(), m_run.createData()
    n = len(q0)
    kp = kd = np.zeros((n, n))
    if ctrl.kind == "pd":
        inertia = pin.crba(m_nom, d_nom, q0)
        inertia = np.triu(inertia) + np.triu(inertia, 1).T
        kp = ctrl.bandwidth**2 * inertia
        kd = 2 * ctrl.damping * ctrl.bandwidth * inertia

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        q, qd = y[:n], y[n:]
        q_d, qd_d, qdd_d = quintic(q0, qf, t, time)
        command = pin.rnea(m_nom, d_nom, q_d, qd_d, qdd_d) + kp @ (q_d - q) + kd @ (qd_d - qd)
        return np.concatenate([qd, pin.aba(m_run, d_run, q, qd, (1 + error) * command)])

    sol = solve_ivp(rhs, (0.0, time), np.concatenate([q0, np.zeros(n)]), method="DOP853",
                    rtol=1e-12, atol=1e-13)  # fmt: skip
    assert sol.success
    return sol.y[:n, -1]


@pytest.mark.parametrize("kind", ["open-loop", pytest.param("pd", marks=pytest.mark.slow)])
@pytest.mark.parametrize("which", ["puma", "random6"])
def test_a_spatial_arm_s_runs_end_where_pinocchio_and_solve_ivp_put_them(which, kind):
    rng = np.random.default_rng(7)
    arm = puma_560()[0] if which == "puma" else random_arm(6, 3)
    q0 = rng.uniform(-0.5, 0.5, arm.n)
    qf = q0 + rng.uniform(-0.8, 0.8, arm.n)
    motion = JointMotion(tuple(qf), motion_time=0.8, start=tuple(q0))
    ctrl = Control(kind)
    runs = [perturbed(arm, rng) for _ in range(4)]
    errors = rng.uniform(-0.01, 0.01, (len(runs), arm.n))
    p_nom = arm.parameters()
    ends = integrate_arm(stacked(runs), p_nom, motion, errors, SolverOptions(), ctrl,
                         pd_gains(p_nom, motion, ctrl), None)  # fmt: skip
    for r, run in enumerate(runs):
        ref = reference_end(arm, run, q0, qf, 0.8, errors[r], ctrl)
        assert np.abs(ends[r] - ref).max() < ANGLE_TOL


def test_a_planar_arm_described_as_a_spatial_one_integrates_to_its_planar_ends():
    """The same integrator over the two dynamics: a two-link planar arm (α = 0, d = 0,
    gravity in its plane) described by DH rows ends where the planar closed forms put it."""
    from crosslink import planar
    from crosslink.sections import SolidRectangle

    section = SolidRectangle(0.02, 0.01)
    links = (planar.Link(section, 0.4), planar.Link(section, 0.3))
    arm = planar.PlanarArm(links, payload_mass=0.5, gravity=9.81)
    p = arm.parameters()
    masses = [float(link.density) * section.area * link.length for link in links]
    # link j's mass at the middle of its length, along x of its own frame, whose origin is
    # its tip: com = (−l/2, 0, 0), I_zz = I_c; the payload, a point at link 2's tip, joins it
    rows = []
    for j, link in enumerate(links):
        m, l, i_c = masses[j], link.length, float(p.inertia[j])
        com = -l / 2
        if j == 1:
            total = m + arm.payload_mass
            shift = com * m / total
            i_c = i_c + m * (com - shift) ** 2 + arm.payload_mass * shift**2
            m, com = total, shift
        rows.append(sp.DHLink(a=l, alpha=0.0, d=0.0, mass=m, com=(com, 0.0, 0.0),
                              inertia=((i_c, 0, 0), (0, i_c, 0), (0, 0, i_c))))  # fmt: skip
    spatial_arm = sp.SpatialArm(tuple(rows), gravity=(0.0, -9.81, 0.0))
    motion = JointMotion((0.9, -0.6), motion_time=0.5)
    errors = np.array([[0.01, -0.02], [-0.005, 0.003]])
    for kind in ("open-loop", "pd"):
        ctrl = Control(kind)
        ps = spatial_arm.parameters()
        runs = planar.ArmParameters.of(np.tile(masses, (2, 1)), np.tile(p.lengths, (2, 1)),
                                       np.tile(p.inertia, (2, 1)), arm.payload_mass,
                                       arm.gravity)  # fmt: skip
        planar_ends = integrate_arm(runs, p, motion, errors, SolverOptions(), ctrl,
                                    pd_gains(p, motion, ctrl), None)  # fmt: skip
        spatial_ends = integrate_arm(ps, ps, motion, errors, SolverOptions(), ctrl,
                                     pd_gains(ps, motion, ctrl), None)  # fmt: skip
        assert np.abs(spatial_ends - planar_ends).max() <= 1e-9 * np.abs(planar_ends).max()
