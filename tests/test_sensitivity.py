"""TI, K and the normalised sensitivities c_i = a_i ∂K/∂a_i."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink.arm import pseudo_inertia
from crosslink.sections import in_plane_moments
from crosslink.sensitivity import inertia_sensitivity

RHO, L, MP = 7850.0, 0.5, 5.0
REL = 1e-12  # complex step vs a closed-form derivative: exact to round-off
FD_REL = 1e-7  # vs a 4th-order central difference (truncation + cancellation)


def trace_k(section, l=L):
    p = section.properties
    i_y, i_z = in_plane_moments(p)
    return np.trace(pseudo_inertia(p.area, i_y, i_z, l, RHO, MP))


def test_solid_circle_by_hand():
    r = 0.02
    s = inertia_sensitivity(crosslink.SolidCircle(r), L, RHO, MP)
    # K = ρ l π r² (l²/3 + 1) + ρ l π r⁴/2 + m_p  →  r dK/dr = 2 ρ l π r² (l²/3 + 1) + 2 ρ l π r⁴
    k = RHO * L * np.pi * r**2 * (L**2 / 3 + 1) + RHO * L * np.pi * r**4 / 2 + MP
    c = 2 * RHO * L * np.pi * r**2 * (L**2 / 3 + 1) + 2 * RHO * L * np.pi * r**4
    assert s.trace == pytest.approx(k, rel=REL)
    assert dict(s.coefficients)["r"] == pytest.approx(c, rel=REL)
    assert s.vector_length == pytest.approx(abs(c), rel=REL)
    assert s.total_inertia == pytest.approx(RHO * L * np.pi * r**4 / 2, rel=REL)


def test_solid_rectangle_by_hand():
    a, b = 0.04, 0.03142
    s = inertia_sensitivity(crosslink.SolidRectangle(a, b), L, RHO, MP)
    # K = ρ l a b (l²/3 + 1) + ρ l (a b³ + b a³)/12 + m_p
    ca = RHO * L * a * b * (L**2 / 3 + 1) + RHO * L * (a * b**3 + 3 * b * a**3) / 12
    cb = RHO * L * a * b * (L**2 / 3 + 1) + RHO * L * (3 * a * b**3 + b * a**3) / 12
    c = dict(s.coefficients)
    assert (c["a"], c["b"]) == pytest.approx((ca, cb), rel=REL)
    assert s.vector_length == pytest.approx(np.hypot(ca, cb), rel=REL)


@pytest.mark.parametrize("name", list(crosslink.PAPER_SECTIONS))
def test_complex_step_matches_central_differences(name):
    section = crosslink.PAPER_SECTIONS[name]
    s = inertia_sensitivity(section, L, RHO, MP, include_length=True)
    for dim, c in s.coefficients:
        if dim == "link_length":
            x0 = L

            def f(x):
                return trace_k(section, l=x)
        else:
            x0 = getattr(section, dim)

            def f(x, dim=dim):
                return trace_k(section.replace(**{dim: x}))

        h = x0 * 1e-3
        fd = (-f(x0 + 2 * h) + 8 * f(x0 + h) - 8 * f(x0 - h) + f(x0 - 2 * h)) / (12 * h)
        assert c == pytest.approx(x0 * fd, rel=FD_REL, abs=1e-9)
    assert s.coefficients[-1][0] == "link_length"


@pytest.mark.parametrize("name", list(crosslink.PAPER_SECTIONS))
def test_trace_equals_the_sum_of_eigenvalues(name):
    s = inertia_sensitivity(crosslink.PAPER_SECTIONS[name], L, RHO, MP)
    assert s.trace == pytest.approx(s.eigenvalue_sum, rel=1e-13)


def test_orientation_does_not_change_ti_or_k():
    sec = crosslink.PAPER_SECTIONS["hollow_rectangle"]
    h = inertia_sensitivity(sec, L, RHO, MP, "height")
    w = inertia_sensitivity(sec, L, RHO, MP, "width")
    assert (h.total_inertia, h.trace) == pytest.approx((w.total_inertia, w.trace), rel=1e-14)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.001, 0.1), st.floats(0.001, 0.1), st.floats(0.1, 3.0))
def test_coefficients_scale_like_the_section(a, b, l):
    """Euler's theorem: K's section part is a sum of terms homogeneous in the dimensions."""
    sec = crosslink.SolidRectangle(a, b)
    s = inertia_sensitivity(sec, l, RHO, 0.0)
    area_part = RHO * l * a * b * (l**2 / 3 + 1)  # degree 2
    inertia_part = s.total_inertia  # degree 4
    assert sum(c for _, c in s.coefficients) == pytest.approx(
        2 * area_part + 4 * inertia_part, rel=1e-10
    )
