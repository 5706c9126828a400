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


# -- links built from sections (issue 26, item 2) ----------------------------------------------
def _quadrature(section, start, end, density, roll, n=500):
    """The solid's mass, centre and inertia by a midpoint rule over the section's outline (a
    grid of n × n cells, each cell inside the outline or one of its holes counted or not) and
    a 4-point Gauss rule along the axis: independent of the section's formulas."""
    from matplotlib.path import Path

    outer, holes = section.boundary()
    lo, hi = outer.min(axis=0), outer.max(axis=0)
    w = np.linspace(lo[0], hi[0], n + 1)
    v = np.linspace(lo[1], hi[1], n + 1)
    wc, vc = np.meshgrid(0.5 * (w[1:] + w[:-1]), 0.5 * (v[1:] + v[:-1]))
    pts = np.column_stack([wc.ravel(), vc.ravel()])
    inside = Path(outer).contains_points(pts)
    for hole in holes:
        inside &= ~Path(hole).contains_points(pts)
    cell = (w[1] - w[0]) * (v[1] - v[0])
    pw, pv = pts[inside, 0], pts[inside, 1]
    pw, pv = pw - pw.mean(), pv - pv.mean()  # about the (grid's) centroid
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = np.linalg.norm(end - start)
    e = (end - start) / length
    ref = np.array([0.0, 0.0, 1.0]) if abs(e[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u0 = ref - (ref @ e) * e
    u0 /= np.linalg.norm(u0)
    u = math.cos(roll) * u0 + math.sin(roll) * np.cross(e, u0)
    t = np.cross(e, u)
    x, wx = np.polynomial.legendre.leggauss(4)
    mass, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for xi, wi in zip(x, wx, strict=True):
        along = start + (xi + 1) / 2 * (end - start)
        points = along + np.outer(pv, u) + np.outer(pw, t)
        dm = density * cell * wi * length / 2
        mass += dm * len(points)
        first += dm * points.sum(axis=0)
        second += dm * points.T @ points
    centre = first / mass
    cov = second / mass - np.outer(centre, centre)
    return mass, centre, mass * (np.trace(cov) * np.eye(3) - cov)


#: A midpoint grid is exact on a rectilinear outline up to its cell edges (measured 4e-8 and
#: 1e-7) and misses slivers along a slanted one (measured 7.5e-4 for the trapezoid).
@pytest.mark.parametrize(("name", "roll", "tolerance"), [
    ("angle", 0.3, 1e-6), ("i_beam", 0.0, 1e-6), ("hollow_trapezoid", -1.2, 2e-3)])  # fmt: skip
def test_a_beam_s_mass_properties_are_its_solid_s(name, roll, tolerance):
    """An oblique beam of an unsymmetric section (the angle's product moment ≠ 0), turned
    about its axis: mass, centre and tensor against a quadrature of the solid."""
    from crosslink.presets import example_section

    section = (crosslink.PAPER_SECTIONS[name] if name in crosslink.PAPER_SECTIONS
               else example_section(name))  # fmt: skip
    start, end = np.array([0.1, -0.2, 0.05]), np.array([-0.3, 0.25, 0.4])
    mass, centre, tensor = sp.beam_body(section, start, end, 2700.0, roll)
    q_mass, _, q_tensor = _quadrature(section, start, end, 2700.0, roll)  # centred by both
    assert mass == pytest.approx(2700.0 * section.area * np.linalg.norm(end - start), rel=1e-12)
    assert mass == pytest.approx(q_mass, rel=tolerance)
    np.testing.assert_allclose(centre, 0.5 * (start + end), rtol=0, atol=1e-15)
    np.testing.assert_allclose(tensor, q_tensor, rtol=0, atol=tolerance * np.abs(q_tensor).max())


def test_a_planar_arm_of_section_links_is_the_planar_arm():
    """Links built from sections along x, the section's height in the plane (roll π/2), the
    payload lumped at the last frame's origin: crosslink.planar's mass matrix and torques."""
    arm = PLANAR
    links = []
    for k, link in enumerate(arm.links, 1):
        lumped = [(arm.payload_mass, (0.0, 0.0, 0.0))] if k == arm.n else []
        links.append(sp.section_link(link.length, 0.0, 0.0, link.section,
                                     material_=link.material, roll=math.pi / 2,
                                     lumped=lumped))  # fmt: skip
    s = sp.SpatialArm(tuple(links), (0.0, -arm.gravity, 0.0)).parameters()
    p = arm.parameters()
    q, qd, qdd = np.random.default_rng(5).uniform(-2, 2, (3, 6, 3))
    m = planar.mass_matrix(p, q)
    np.testing.assert_allclose(sp.mass_matrix(s, q), m, rtol=0, atol=REL * np.abs(m).max())
    tau = planar.inverse_dynamics(p, q, qd, qdd)
    np.testing.assert_allclose(sp.inverse_dynamics(s, q, qd, qdd), tau, rtol=0,
                               atol=REL * np.abs(tau).max())  # fmt: skip


def test_lumped_masses_add_by_parallel_axes():
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    bare = sp.section_link(0.5, 0.4, 0.1, section)
    motor = (2.0, (0.05, -0.02, 0.1))
    link = sp.section_link(0.5, 0.4, 0.1, section, lumped=[motor])
    total = bare.mass + 2.0
    centre = (bare.mass * np.array(bare.com) + 2.0 * np.array(motor[1])) / total
    assert link.mass == pytest.approx(total, rel=1e-15)
    np.testing.assert_allclose(link.com, centre, rtol=1e-14)
    def shift(m, r):
        return m * (r @ r * np.eye(3) - np.outer(r, r))
    expected = (np.array(bare.inertia) + shift(bare.mass, np.array(bare.com) - centre)
                + shift(2.0, np.array(motor[1]) - centre))  # fmt: skip
    np.testing.assert_allclose(link.inertia, expected, rtol=1e-13, atol=1e-16)
    assert bare.mass == pytest.approx(7850.0 * section.area * math.hypot(0.5, 0.1), rel=1e-14)


@pytest.mark.parametrize(("make", "message"), [
    (lambda: sp.section_link(0.0, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"]),
     "link length = 0 is invalid: must be a beam of at least 1e-6 m"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, "round"), "section = 'round' is invalid"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             density=-5.0), "density = -5 is invalid: must be a finite number > 0"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             material_="cheese"), "material = 'cheese' is invalid"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             lumped=[(1.0, (0, 0))]), "lumped[0] position = (0, 0) is invalid"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             lumped=[(-1.0, (0, 0, 0))]), "lumped[0] mass = -1 is invalid"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             lumped=[5]), "lumped[0] = 5 is invalid: must be (mass [kg]"),
    (lambda: sp.section_link(0.5, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"],
                             roll=9.0), "roll = 9 is invalid"),
])  # fmt: skip
def test_a_bad_section_link_is_named_with_its_value_and_range(make, message):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        make()
    assert message in str(err.value)


@pytest.mark.parametrize("field", ["a", "alpha", "d", "offset", "mass", "armature", "com",
                                   "inertia"])  # fmt: skip
def test_one_parameter_batched_alone_is_each_run_alone(field):
    """Regression (review): a batch of only α (or a, d, the armature) with one pose raised
    'all input arrays must have the same shape'."""
    arm = random_arm(3, 8)
    p = arm.parameters()
    value = np.asarray(getattr(p, field))
    runs = np.stack([value * (1 + 0.1 * k) for k in range(4)])
    batch = dataclasses.replace(p, **{field: runs})
    q, qd, qdd = np.random.default_rng(4).normal(size=(3, 3))
    got = (sp.inverse_dynamics(batch, q, qd, qdd), sp.mass_matrix(batch, q),
           sp.link_frames(batch, q), sp.forward_dynamics(batch, q, qd, np.ones(3)))
    for k in range(4):
        alone = dataclasses.replace(p, **{field: runs[k]})
        want = (sp.inverse_dynamics(alone, q, qd, qdd), sp.mass_matrix(alone, q),
                sp.link_frames(alone, q), sp.forward_dynamics(alone, q, qd, np.ones(3)))
        for g, w in zip(got, want, strict=True):
            run = g[k] if g.ndim > w.ndim else g  # the frames do not see a mass property
            np.testing.assert_allclose(run, w, rtol=1e-13, atol=1e-13)
