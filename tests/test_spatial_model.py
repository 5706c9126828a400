"""The uncertain spatial arm: UncertainArm.spatial, its runs and its error ellipsoid.

A spatial arm is the one arm model with three-dimensional kinematics: its parameters, its
corners, its distribution and every propagation method are the planar arm's; only its
dynamics (:mod:`crosslink.spatial`) and its tip (a point in space) differ. So a planar arm
described as a spatial one must give the planar arm's tips, and every method the planar
arm's measures in the plane of motion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import planar
from crosslink import spatial as sp
from crosslink.control import Control, JointMotion
from crosslink.metrics import (
    EllipsoidMeasures,
    ellipse_measures,
    ellipsoid_from_moments,
    ellipsoid_measures,
    measure_columns,
)
from crosslink.model import SPATIAL_OUTPUTS, UncertainArm, link_sensitivity
from crosslink.propagation import propagate_model

#: Relative agreement of the spatial and the planar dynamics, integrated the same way.
REL = 1e-9

PLANAR = planar.PlanarArm((
    planar.Link(crosslink.PAPER_SECTIONS["hollow_rectangle"], 0.4),
    planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.3, "aluminium"),
), payload_mass=1.0, gravity=9.81)  # fmt: skip
MOTION = JointMotion((0.8, -0.5), motion_time=0.5)
ANGLE = crosslink.sections.Angle(0.06, 0.04, 0.006)


def as_section_arm(arm: planar.PlanarArm) -> sp.SectionArm:
    """The planar arm's links as spatial ones: every joint about z, each link along x of its
    frame (a = l, α = d = 0), its section's height in the plane (roll π/2), gravity along −y.
    """
    return sp.SectionArm(tuple(sp.SectionLink(link.length, 0.0, 0.0, link.section,
                                              material=link.material, roll=math.pi / 2)
                               for link in arm.links),
                         payload_mass=arm.payload_mass,
                         gravity=(0.0, -arm.gravity, 0.0))  # fmt: skip


@pytest.mark.parametrize("kind", ["open-loop", "pd"])
def test_a_planar_arm_described_as_spatial_gives_the_planar_arm_s_corners(kind):
    ctrl = Control(kind)
    flat = UncertainArm.planar(PLANAR, MOTION, control=ctrl)
    space = UncertainArm.spatial(as_section_arm(PLANAR), MOTION, control=ctrl)
    assert space.names == flat.names
    np.testing.assert_array_equal(space.nominal, flat.nominal)
    assert space.outputs == SPATIAL_OUTPUTS
    np.testing.assert_allclose(space.target, [*flat.target, 0.0], rtol=0, atol=1e-15)
    _, values = space.corners()
    np.testing.assert_array_equal(values, flat.corners()[1])
    tips, flat_tips = space.tips(values), flat.tips(values)
    scale = np.abs(flat_tips).max()
    np.testing.assert_allclose(tips[:, :2], flat_tips, rtol=0, atol=REL * scale)
    np.testing.assert_allclose(tips[:, 2], 0.0, rtol=0, atol=1e-15)
    # and so the measures: the ellipsoid is the ellipse, flat
    r_space = propagate_model(space, "worst-case")
    r_flat = propagate_model(flat, "worst-case")
    e, f = r_space.measures, r_flat.measures
    assert isinstance(e, EllipsoidMeasures)
    assert e.semi_axes[0] == pytest.approx(f.semi_major, rel=1e-7)
    assert e.semi_axes[1] == pytest.approx(f.semi_minor, rel=1e-7)
    assert e.semi_axes[2] <= 1e-12 * e.semi_axes[0]
    assert e.volume == pytest.approx(0.0, abs=1e-12 * e.semi_axes[0] ** 3)
    assert e.mpd == pytest.approx(f.mpd, rel=1e-7, abs=1e-9 * scale)
    np.testing.assert_allclose(e.axes[2], [0.0, 0.0, 1.0], atol=1e-9)  # normal to the plane


def test_a_spatial_arm_s_linear_method_is_the_derivative_of_its_tips():
    """The complex-step Jacobian (through the spatial dynamics and the integrator) against
    central differences of the tips, and the linear covariance J Σ Jᵀ it makes."""
    arm = sp.SectionArm((
        sp.SectionLink(0.0, math.pi / 2, 0.3, crosslink.PAPER_SECTIONS["hollow_circle"]),
        sp.SectionLink(0.4, 0.0, 0.05, ANGLE, roll=0.3,
                       lumped=((2.0, (0.0, 0.0, 0.05)),)),
    ), payload_mass=0.5)  # fmt: skip
    model = UncertainArm.spatial(arm, JointMotion((0.6, 0.9), motion_time=0.4),
                                 control=Control("pd"))  # fmt: skip
    mean, sigma = model.distribution()
    jac = model.jacobian(mean)
    assert jac.shape == (3, model.n_parameters)
    h = np.where(mean != 0, np.abs(mean), 1.0) * 1e-5
    steps = np.diag(h)
    diff = (model.tips(mean + steps) - model.tips(mean - steps)) / (2 * h[:, None])
    np.testing.assert_allclose(jac, diff.T, rtol=0, atol=1e-6 * np.abs(jac).max())
    result = propagate_model(model, "linear")
    cov = jac @ np.diag(sigma**2) @ jac.T
    np.testing.assert_allclose(result.measures.covariance, cov, rtol=1e-12,
                               atol=1e-15 * np.abs(cov).max())  # fmt: skip
    assert result.n_runs == model.n_parameters + 1


def _vertices(scales: np.ndarray, rotation: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """±s_k along each axis k of ``rotation``: population covariance R diag(s²/3) Rᵀ."""
    points = np.vstack([np.diag(scales), -np.diag(scales)]) @ rotation.T
    return points + centre


def _rotation(a: float, b: float, c: float) -> np.ndarray:
    ca, sa, cb, sb, cc, sc = (f(x) for x in (a, b, c) for f in (math.cos, math.sin))
    rz = np.array([[ca, -sa, 0], [sa, ca, 0], [0, 0, 1]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rx = np.array([[1, 0, 0], [0, cc, -sc], [0, sc, cc]])
    return rz @ ry @ rx


def test_the_ellipsoid_of_six_vertices_is_their_closed_form():
    scales = np.array([3e-3, 2e-3, 0.5e-3])
    rot = _rotation(0.3, -0.7, 1.1)
    centre = np.array([0.1, 0.2, 0.3])
    m = ellipsoid_measures(_vertices(scales, rot, centre), (0.1, 0.2, 0.2995), "population")
    sigma = scales / math.sqrt(3)  # the population variance of ±s is s²/3 over 6 points
    np.testing.assert_allclose(m.semi_axes, 3 * sigma, rtol=1e-12)
    assert m.volume == pytest.approx(4 / 3 * math.pi * np.prod(3 * sigma), rel=1e-12)
    for k in range(3):
        assert abs(np.dot(m.axes[k], rot[:, k])) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(m.mpp, centre, atol=1e-16)
    assert m.mpd == pytest.approx(5e-4, rel=1e-9)
    assert m.max_mahalanobis == pytest.approx(math.sqrt(3), rel=1e-12)
    assert m.encloses_all is True
    cols = measure_columns(m)
    assert cols["volume"] == m.volume and cols["semi_axis_3"] == m.semi_axes[2]
    assert cols["cov_xz"] == m.covariance[0][2] and cols["dz"] == m.offset[2]


@settings(max_examples=40, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3), st.integers(0, 2**32 - 1))
def test_the_ellipsoid_turns_with_its_points(a, b, c, seed):
    """Rotating the points (about the target) rotates the axes and keeps the semi-axes, the
    volume, the MPD and every point's Mahalanobis distance."""
    rng = np.random.default_rng(seed)
    points = rng.standard_normal((50, 3)) * [3e-3, 1e-3, 2e-4]
    target = np.array([1e-3, 0.0, 0.0])
    rot = _rotation(a, b, c)
    m1 = ellipsoid_measures(points, target)
    m2 = ellipsoid_measures(points @ rot.T, rot @ target)
    np.testing.assert_allclose(m2.semi_axes, m1.semi_axes, rtol=1e-9)
    assert m2.volume == pytest.approx(m1.volume, rel=1e-9)
    assert m2.mpd == pytest.approx(m1.mpd, rel=1e-9)
    assert m2.max_mahalanobis == pytest.approx(m1.max_mahalanobis, rel=1e-9)
    for k in range(3):
        assert abs(np.dot(m2.axes[k], rot @ m1.axes[k])) == pytest.approx(1.0, abs=1e-7)


def test_points_in_a_plane_give_that_plane_s_ellipse_and_no_volume():
    rng = np.random.default_rng(3)
    flat = rng.standard_normal((40, 2)) * [2e-3, 5e-4]
    m3 = ellipsoid_measures(np.column_stack([flat, np.zeros(40)]), (0.0, 0.0, 0.0))
    m2 = ellipse_measures(flat, (0.0, 0.0))
    assert m3.semi_axes[:2] == pytest.approx((m2.semi_major, m2.semi_minor), rel=1e-12)
    assert m3.semi_axes[2] == 0.0 and m3.volume == 0.0
    assert m3.max_mahalanobis == pytest.approx(m2.max_mahalanobis, rel=1e-12)
    lifted = np.column_stack([flat, np.zeros(40)])
    lifted[0, 2] = 1e-3  # one point off the plane: the cloud has a volume
    assert ellipsoid_measures(lifted, (0, 0, 0)).volume > 0.0
    assert ellipsoid_from_moments(m3.mpp, m3.covariance, m3.target).semi_axes == \
        pytest.approx(m3.semi_axes, rel=1e-12)


def test_a_spatial_arm_s_sensitivity_is_each_link_s_as_a_planar_link_s():
    flat = link_sensitivity(PLANAR)
    space = link_sensitivity(as_section_arm(PLANAR))
    for f, s in zip(flat, space, strict=True):
        assert s.total_inertia == pytest.approx(f.total_inertia, rel=1e-14)
        assert s.vector_length == pytest.approx(f.vector_length, rel=1e-14)


@pytest.mark.parametrize(("make", "message"), [
    (lambda: UncertainArm.spatial(PLANAR, MOTION),
     "a SectionArm (a PlanarArm is UncertainArm.planar's)"),
    (lambda: UncertainArm.planar(as_section_arm(PLANAR), MOTION),
     "a PlanarArm (a SectionArm is UncertainArm.spatial's)"),
    (lambda: UncertainArm.spatial(as_section_arm(PLANAR), JointMotion((0.1, 0.2, 0.3))),
     "motion = JointMotion"),
    (lambda: UncertainArm.spatial(as_section_arm(PLANAR), MOTION,
                                  crosslink.StudyOptions(elastic=True)),
     "elastic = True is invalid: must be False for a spatial arm"),
    (lambda: UncertainArm.spatial(as_section_arm(PLANAR), MOTION, compared_link=3),
     "compared_link = 3 is invalid: must be a link number from 1 to 2"),
    (lambda: sp.SectionArm(()), "links = () is invalid: must be 1 to 6 SectionLink objects"),
    (lambda: sp.SectionArm(sp.SectionLink(0.5, 0, 0, ANGLE)),
     "must be a sequence of SectionLink"),
    (lambda: sp.SectionArm((sp.SectionLink(0.5, 0, 0, ANGLE),), payload_mass=-1.0),
     "payload_mass = -1 is invalid: must be a finite number >= 0 kg and <= 100000 kg"),
    (lambda: sp.SectionArm((sp.SectionLink(0.5, 0, 0, ANGLE),),
                           gravity=(0, 0, 1e3)), "gravity = (0, 0, 1000.0) is invalid"),
    (lambda: sp.SectionLink(0.5, 0, 0, "angle"), "link.section = 'angle' is invalid"),
    (lambda: ellipsoid_measures(np.zeros((5, 2)), (0, 0, 0)),
     "must be a finite (N, 3) array of end positions [m] with N >= 2"),
    (lambda: ellipsoid_from_moments(np.zeros(3), np.eye(2), (0, 0, 0)),
     "must be a finite 3x3 matrix"),
    (lambda: ellipsoid_measures(np.zeros((5, 3)), (0, 0)),
     "target = (0, 0) is invalid: must be three finite coordinates (x, y, z) [m]"),
    (lambda: ellipsoid_measures(np.zeros((5, 3)), (0, 0, math.nan)), "target = (0, 0, nan)"),
    (lambda: ellipsoid_from_moments(np.zeros(2), np.eye(3), (0, 0, 0)),
     "mpp = array([0., 0.]) is invalid"),
])  # fmt: skip
def test_bad_spatial_input_is_named_with_its_value_and_range(make, message):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        make()
    assert message in str(err.value)


def test_the_share_of_points_inside_an_ellipsoid_counts_its_mahalanobis_distance():
    from crosslink.propagation import fraction_inside

    scales = np.array([3e-3, 2e-3, 0.5e-3])
    rot = _rotation(0.3, -0.7, 1.1)
    m = ellipsoid_measures(_vertices(scales, rot, np.zeros(3)), (0, 0, 0), "population")
    sigma = scales / math.sqrt(3)
    # along axis k at 2.9 σ_k and 3.1 σ_k (the ellipsoid spans 3σ): in, out; and the origin
    probe = np.array([2.9 * sigma[0] * rot[:, 0], 3.1 * sigma[1] * rot[:, 1],
                      -3.1 * sigma[2] * rot[:, 2], np.zeros(3)])  # fmt: skip
    assert fraction_inside(probe, m) == pytest.approx(0.5, abs=0)
    flat = ellipsoid_measures(np.column_stack([np.eye(3)[:, :2], np.zeros(3)]), (0, 0, 0))
    assert fraction_inside(probe, flat) is None  # no volume: no share


def test_a_spatial_convergence_point_has_the_volume_and_its_error():
    from crosslink.propagation import convergence_row

    arm = sp.SectionArm((
        sp.SectionLink(0.0, math.pi / 2, 0.2, crosslink.PAPER_SECTIONS["hollow_circle"]),
        sp.SectionLink(0.4, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"]),
    ), payload_mass=1.0)  # fmt: skip
    model = UncertainArm.spatial(arm, JointMotion((0.5, 0.7), motion_time=0.3))
    result = propagate_model(model, "monte-carlo", samples=16, seed=2)
    row = convergence_row(result)
    assert row["volume"] == result.measures.volume > 1e-18  # a real volume, not a flat 0
    assert row["volume_error"] == pytest.approx(result.measures.volume * math.sqrt(1.5 / 16),
                                                rel=1e-15)  # fmt: skip
    assert "area" not in row


def test_the_sobol_control_variate_of_a_spatial_arm_counts_the_error_in_z():
    """Regression (review): the tangent control's distance was the length of the error in x
    and y alone, so a spatial arm's control missed its z and the intervals widened."""
    from crosslink.gsa import _tangent  # the control variate itself

    arm = sp.SectionArm((
        sp.SectionLink(0.0, math.pi / 2, 0.2, crosslink.PAPER_SECTIONS["hollow_circle"]),
        sp.SectionLink(0.4, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"]),
    ), payload_mass=1.0)  # fmt: skip
    model = UncertainArm.spatial(arm, JointMotion((0.5, 0.7), motion_time=0.3))
    mean, sigma = model.distribution()
    tangent = _tangent(model.model(), mean, sigma, model.outputs)
    x = mean + sigma * np.random.default_rng(0).standard_normal((6, len(mean)))
    exact, linear = model.evaluate(x), tangent(x)
    np.testing.assert_allclose(linear[:, 0], np.linalg.norm(linear[:, 1:4], axis=1), rtol=1e-15)
    np.testing.assert_allclose(linear[:, 0], exact[:, 0], rtol=1e-3)  # the tangent is close


def _rodrigues(axis: np.ndarray, angle: float) -> np.ndarray:
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-4, 0.3, 2.0, math.pi - 0.1])
def test_the_rotation_vector_is_the_axis_times_the_angle(angle):
    rng = np.random.default_rng(int(angle * 1000))
    axis = rng.standard_normal(3)
    axis /= np.linalg.norm(axis)
    got = sp.rotation_vector(_rodrigues(axis, angle))
    np.testing.assert_allclose(got, angle * axis, rtol=0, atol=1e-15 + 1e-13 * angle)


def test_a_joint_s_offset_error_turns_the_tool_about_that_joint_s_axis():
    """An angle error δ of joint k alone turns the tool by δ about joint k's axis, z of
    frame k − 1 in the base frame at the end pose: the orientation outputs are δ z_{k−1}."""
    from crosslink.uncertainty import JointErrors

    arm = sp.SectionArm((
        sp.SectionLink(0.0, math.pi / 2, 0.2, crosslink.PAPER_SECTIONS["hollow_circle"]),
        sp.SectionLink(0.4, 0.0, 0.0, crosslink.PAPER_SECTIONS["solid_circle"]),
        sp.SectionLink(0.0, math.pi / 2, 0.1, crosslink.PAPER_SECTIONS["solid_circle"]),
    ), payload_mass=1.0)  # fmt: skip
    motion = JointMotion((0.5, 0.7, -0.4), motion_time=0.3)
    options = crosslink.StudyOptions(tolerances=crosslink.Tolerances(
        joints=(JointErrors(offset=1e-3),)))  # fmt: skip
    model = UncertainArm.spatial(arm, motion, options, Control("pd"))
    assert model.outputs[-3:] == ("rotation_x", "rotation_y", "rotation_z")
    values = np.tile(model.nominal, (4, 1))
    delta = 2e-3
    for k in (1, 2, 3):
        values[k, model.names.index(f"joint{k}.offset")] = delta
    out = model.evaluate(values)
    np.testing.assert_allclose(out[0, 4:], 0.0, atol=1e-10)  # the nominal run: no error
    frames = sp.link_frames(arm.parameters(), np.array(motion.targets))
    for k in (1, 2, 3):
        axis = np.array([0.0, 0.0, 1.0]) if k == 1 else frames[k - 2, :3, 2]
        np.testing.assert_allclose(out[k, 4:] - out[0, 4:], delta * axis, rtol=0,
                                   atol=1e-10)  # fmt: skip
