"""The spatial arm's dynamics (crosslink.spatial): a planar arm's numbers, batches, the complex
step, and every error. The peers (roboticstoolbox-python, Pinocchio): tests/validation/.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import planar
from crosslink import spatial as sp
from tests.validation.test_spatial_peers import random_arm

#: Two exact formulations of the same equations (the planar arm's Lagrange form in closed
#: form, the spatial arm's Newton–Euler recursion) agree to round-off; issue 26 asks 1e-9.
REL = 1e-12


def as_spatial(arm: planar.PlanarArm) -> sp.SpatialArm:
    """A planar arm as a spatial one: every joint about z, links along x (a = l, α = d = 0),
    gravity along −y; each link's body about its centre (l/2 behind its frame, which is at
    its tip), the payload lumped into the last link (composite centre, parallel axes)."""
    links = []
    for k, link in enumerate(arm.links, 1):
        m, c, izz = link.mass, -link.length / 2, link.rotary_inertia
        if k == arm.n and arm.payload_mass > 0:  # the payload at the last frame's origin
            total = m + arm.payload_mass
            centre = m * c / total
            izz = izz + m * (c - centre) ** 2 + arm.payload_mass * centre**2
            m, c = total, centre
        links.append(sp.DHLink(a=link.length, alpha=0.0, d=0.0, mass=m, com=(c, 0.0, 0.0),
                               inertia=((izz, 0.0, 0.0), (0.0, izz, 0.0), (0.0, 0.0, izz))))
    return sp.SpatialArm(tuple(links), (0.0, -arm.gravity, 0.0))


PLANAR = planar.PlanarArm((
    planar.Link(crosslink.PAPER_SECTIONS["hollow_trapezoid"], 0.5),
    planar.Link(crosslink.PAPER_SECTIONS["hollow_rectangle"], 0.4, "aluminium"),
    planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.3),
), payload_mass=5.0, gravity=9.81)  # fmt: skip


@pytest.mark.parametrize("n", [1, 2, 3])
def test_a_planar_arm_described_as_a_spatial_one_has_its_planar_dynamics(n):
    arm = dataclasses.replace(PLANAR, links=PLANAR.links[:n])
    p, s = arm.parameters(), as_spatial(arm).parameters()
    rng = np.random.default_rng(n)
    q, qd, qdd = rng.uniform(-2, 2, (3, 8, n))  # eight poses in one batch
    np.testing.assert_allclose(sp.mass_matrix(s, q), planar.mass_matrix(p, q), rtol=REL,
                               atol=REL * np.abs(planar.mass_matrix(p, q)).max())  # fmt: skip
    tau = planar.inverse_dynamics(p, q, qd, qdd)
    np.testing.assert_allclose(sp.inverse_dynamics(s, q, qd, qdd), tau, rtol=0,
                               atol=REL * np.abs(tau).max())  # fmt: skip
    g = planar.gravity_torque(p, q)
    np.testing.assert_allclose(sp.gravity_torque(s, q), g, rtol=0, atol=REL * np.abs(g).max())
    tip = sp.forward_kinematics(s, q)[..., :2, 3]
    np.testing.assert_allclose(tip, planar.tip_position(p.lengths, q), rtol=0, atol=1e-15)


def test_a_batch_of_different_arms_is_each_arm_alone():
    """Every parameter may differ by run: a tolerance study perturbs lengths and masses."""
    arms = [random_arm(4, seed) for seed in range(5)]
    params = [a.parameters() for a in arms]
    batch = sp.SpatialParameters(**{
        f.name: (np.stack([getattr(p, f.name) for p in params]) if f.name != "gravity"
                 else params[0].gravity)
        for f in dataclasses.fields(sp.SpatialParameters)
    })  # fmt: skip
    batch = dataclasses.replace(batch, gravity=np.array(arms[0].gravity))
    rng = np.random.default_rng(7)
    q, qd, qdd = rng.normal(size=(3, 5, 4))
    together = sp.inverse_dynamics(batch, q, qd, qdd)
    m_together = sp.mass_matrix(batch, q)
    for k, p in enumerate(params):
        alone = dataclasses.replace(p, gravity=batch.gravity)
        np.testing.assert_allclose(together[k], sp.inverse_dynamics(alone, q[k], qd[k], qdd[k]),
                                   rtol=1e-14, atol=1e-13)  # fmt: skip
        np.testing.assert_allclose(m_together[k], sp.mass_matrix(alone, q[k]), rtol=1e-14,
                                   atol=1e-14)  # fmt: skip


def test_a_complex_step_passes_through_the_dynamics():
    """∂τ/∂a₂ by the complex step (exact) against a central difference."""
    arm = random_arm(3, 4)
    p = arm.parameters()
    q, qd, qdd = np.random.default_rng(2).normal(size=(3, 3))
    h = 1e-20
    a = p.a.astype(complex)
    a[1] += 1j * h
    exact = sp.inverse_dynamics(dataclasses.replace(p, a=a), q, qd, qdd).imag / h
    step = 1e-6
    hi = sp.inverse_dynamics(dataclasses.replace(p, a=p.a + [0, step, 0]), q, qd, qdd)
    lo = sp.inverse_dynamics(dataclasses.replace(p, a=p.a - [0, step, 0]), q, qd, qdd)
    np.testing.assert_allclose(exact, (hi - lo) / (2 * step), rtol=1e-7, atol=1e-8)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 6), st.integers(0, 10_000), st.floats(-math.pi, math.pi))
def test_the_mass_matrix_is_symmetric_positive_definite_and_forward_dynamics_inverts(
        n, seed, turn):  # fmt: skip
    arm = random_arm(n, seed)
    p = arm.parameters()
    rng = np.random.default_rng(seed)
    q = rng.normal(size=n) + turn
    qd, qdd = rng.normal(size=(2, n))
    m = sp.mass_matrix(p, q)
    np.testing.assert_array_equal(m, m.T)
    assert np.linalg.eigvalsh(m).min() > 0
    tau = sp.inverse_dynamics(p, q, qd, qdd)
    np.testing.assert_allclose(sp.forward_dynamics(p, q, qd, tau), qdd, rtol=1e-9, atol=1e-9)
    # the power balance: q̇ᵀ(τ − G) = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇, here with q̈ = 0 and Ṁ by differences
    still = sp.inverse_dynamics(p, q, qd, np.zeros(n), gravity=False)
    dt = 1e-6
    m_dot = (sp.mass_matrix(p, q + dt * qd) - sp.mass_matrix(p, q - dt * qd)) / (2 * dt)
    assert qd @ still == pytest.approx(0.5 * qd @ m_dot @ qd, rel=1e-5, abs=1e-7)


@pytest.mark.parametrize(("make", "message"), [
    (lambda: sp.DHLink(a=1e3, alpha=0, d=0),
     "link.a = 1000 is invalid: must be a finite number >= -100 and <= 100"),
    (lambda: sp.DHLink(a=0.1, alpha=7.0, d=0), "link.alpha = 7 is invalid"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, mass=-1), "link.mass = -1 is invalid"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, com=(0, 0)), "link.com = (0, 0) is invalid: must "
     "be 3 finite numbers"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, com=(0, 0, 500)), "link.com = (0, 0, 500) is "
     "invalid: must be coordinates within ±100 m"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, inertia=((1, 0.5, 0), (0, 1, 0), (0, 0, 1))),
     "link.inertia = ((1, 0.5, 0), (0, 1, 0), (0, 0, 1)) is invalid: must be a symmetric "
     "positive semi-definite 3×3 tensor"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, inertia=((-1, 0, 0), (0, 1, 0), (0, 0, 1))),
     "link.inertia = ((-1, 0, 0), (0, 1, 0), (0, 0, 1)) is invalid"),
    (lambda: sp.DHLink(a=0.1, alpha=0, d=0, inertia="heavy"), "link.inertia = 'heavy' is "
     "invalid"),
    (lambda: sp.SpatialArm(()), "links = () is invalid: must be 1 to 6 DHLink objects"),
    (lambda: sp.SpatialArm((sp.DHLink(0.1, 0, 0),) * 7), "must be 1 to 6 DHLink objects"),
    (lambda: sp.SpatialArm(sp.DHLink(0.1, 0, 0)), "must be a sequence of DHLink"),
    (lambda: sp.SpatialArm((sp.DHLink(0.1, 0, 0),), (0, 0, -900)), "gravity = (0, 0, -900) "
     "is invalid: must be components within ±100 m/s²"),
    (lambda: sp.inverse_dynamics(random_arm(2, 0).parameters(), [0.0] * 3, [0.0] * 2,
                                 [0.0] * 2), "q = (3,) is invalid: must be an array whose "
     "last axis has the arm's 2 joints"),
    (lambda: sp.mass_matrix(planar.PlanarArm((planar.Link(
        crosslink.PAPER_SECTIONS["solid_circle"], 0.5),)).parameters(), [0.0]),
     "must be SpatialParameters"),
])  # fmt: skip
def test_every_bad_input_is_named_with_its_value_and_range(make, message):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        make()
    assert message in str(err.value)


def test_the_composite_rigid_body_mass_matrix_is_newton_euler_s_response_to_unit_accelerations():
    """Two algorithms inside crosslink: M's column k is τ(q, 0, e_k) without gravity."""
    arm = random_arm(6, 11)
    p = arm.parameters()
    q = np.random.default_rng(3).normal(size=(4, 6))
    m = sp.mass_matrix(p, q)
    for k in range(6):
        unit = np.zeros(6)
        unit[k] = 1.0
        np.testing.assert_allclose(m[..., :, k], sp.inverse_dynamics(p, q, np.zeros(6), unit,
                                                                     gravity=False),
                                   rtol=1e-13, atol=1e-13)  # fmt: skip
