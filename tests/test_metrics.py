"""MPP, MPD, covariance and the performance ellipse on hand-made point sets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink.metrics import ellipse_measures, ellipse_outline

REL = 1e-12


def test_square_corners():
    pts = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]]) + [2.0, 3.0]
    m = ellipse_measures(pts, target=(2.0, 2.0))
    assert m.mpp == pytest.approx((2.0, 3.0))
    assert (m.dx, m.dy, m.mpd) == pytest.approx((0.0, 1.0, 1.0))
    # sample covariance: sum of squares 4 over N - 1 = 3
    assert np.array(m.covariance) == pytest.approx(np.eye(2) * 4 / 3, rel=REL)
    assert m.semi_major == pytest.approx(3 * np.sqrt(4 / 3), rel=REL)
    assert m.area == pytest.approx(np.pi * 9 * 4 / 3, rel=REL)
    # every corner is √(1/(4/3) + 1/(4/3)) = √1.5 σ from the centre
    assert m.max_mahalanobis == pytest.approx(np.sqrt(1.5), rel=REL)
    assert m.encloses_all
    pop = ellipse_measures(pts, target=(2.0, 2.0), covariance="population")
    assert np.array(pop.covariance) == pytest.approx(np.eye(2), rel=REL)
    assert pop.area == pytest.approx(9 * np.pi, rel=REL)


def test_rotated_ellipse_orientation_and_axes():
    rng = np.random.default_rng(7)
    z = rng.standard_normal((5000, 2)) * [3.0, 0.5]
    angle = 0.6
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    pts = z @ rot.T
    m = ellipse_measures(pts, target=(0, 0), scale=2.0)
    cov = np.cov(pts.T)  # numpy's sample covariance, an independent computation
    assert np.array(m.covariance) == pytest.approx(cov, rel=REL)
    lam = np.linalg.eigvalsh(cov)[::-1]
    assert m.eigenvalues == pytest.approx(tuple(lam), rel=REL)
    assert m.semi_major == pytest.approx(2 * np.sqrt(lam[0]), rel=REL)
    assert m.orientation == pytest.approx(angle, abs=0.02)
    assert not m.encloses_all  # 5000 normal points reach beyond 2σ


def test_outline_lies_on_the_ellipse():
    pts = np.array([[0.0, 0.0], [2.0, 1.0], [1.0, 3.0], [4.0, 2.0], [3.0, 0.5]])
    m = ellipse_measures(pts, target=(0, 0))
    cinv = np.linalg.inv(np.array(m.covariance))
    d = ellipse_outline(m) - m.mpp
    np.testing.assert_allclose(np.einsum("ij,jk,ik->i", d, cinv, d), m.scale**2, rtol=1e-10)


def test_points_on_a_line_give_a_degenerate_ellipse():
    pts = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]])
    m = ellipse_measures(pts, target=(1, 1))
    assert m.semi_minor == pytest.approx(0.0, abs=1e-12)
    assert m.area == pytest.approx(0.0, abs=1e-12)
    assert m.orientation == pytest.approx(np.pi / 4)
    # (2, 2) is √2 from the mean along the major axis, where λ1 = 2: one σ
    assert m.max_mahalanobis == pytest.approx(1.0, rel=1e-9)
    same = ellipse_measures(np.ones((3, 2)), target=(0, 0))
    assert (same.area, same.max_mahalanobis, same.encloses_all) == (0.0, 0.0, True)


@pytest.mark.parametrize(
    ("points", "kwargs", "match"),
    [
        (np.ones((1, 2)), {}, "N >= 2"),
        (np.ones((3, 3)), {}, "points"),
        (np.array([[0.0, np.nan], [1.0, 1.0]]), {}, "finite"),
        (np.ones((3, 2)), {"covariance": "unbiased"}, "covariance"),
        (np.ones((3, 2)), {"scale": 0.0}, "ellipse_scale"),
        (np.ones((3, 2)), {"scale": np.inf}, "ellipse_scale"),
    ],
)
def test_bad_input_is_rejected(points, kwargs, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        ellipse_measures(points, (0, 0), **kwargs)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=40, unique=True
    ),
    st.floats(0.5, 5),
)
def test_ellipse_invariants(points, scale):
    pts = np.array(points)
    m = ellipse_measures(pts, (0.0, 0.0), scale=scale)
    assert m.eigenvalues[0] >= m.eigenvalues[1] >= 0
    assert m.semi_major >= m.semi_minor >= 0
    assert -np.pi / 2 < m.orientation <= np.pi / 2
    assert m.area == pytest.approx(np.pi * m.semi_major * m.semi_minor)
    assert m.mpd == pytest.approx(np.hypot(*pts.mean(axis=0)))
    # the trace of the covariance is the sum of its eigenvalues
    assert m.covariance[0][0] + m.covariance[1][1] == pytest.approx(sum(m.eigenvalues), abs=1e-9)
