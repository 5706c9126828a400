"""Section geometry: closed forms, presets, the equal-area solver and validation."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import crosslink
from crosslink.sections import (
    MAX_DIMENSION,
    SECTION_TYPES,
    in_plane_moments,
    section_from_dimensions,
    solve_equal_area,
)

EQUAL_AREA_REL = 1e-3  # the paper's Table 2 sections agree in area to 0.1 % ...
# ... except the hollow trapezoid: with its Table 2 dimensions and a uniform (mitred) wall
# it is 0.1008 % below π·0.02². We keep the paper's rounded values and test what they give.
HOLLOW_TRAPEZOID_SHORTFALL = 1.008e-3


def test_paper_sections_have_equal_areas():
    for name, section in crosslink.PAPER_SECTIONS.items():
        if name == "hollow_trapezoid":
            continue
        assert section.area == pytest.approx(crosslink.PAPER_AREA, rel=EQUAL_AREA_REL), name
    ht = crosslink.PAPER_SECTIONS["hollow_trapezoid"].area
    assert 1 - ht / crosslink.PAPER_AREA == pytest.approx(HOLLOW_TRAPEZOID_SHORTFALL, abs=1e-6)


def test_hollow_sections_are_outer_minus_inner():
    hr = crosslink.HollowRectangle(0.04, 0.05, 0.006)
    outer, inner = crosslink.SolidRectangle(0.052, 0.062), crosslink.SolidRectangle(0.04, 0.05)
    po, pi, p = outer.properties, inner.properties, hr.properties
    assert p.area == pytest.approx(po.area - pi.area, rel=1e-14)
    assert p.second_moment_height == pytest.approx(
        po.second_moment_height - pi.second_moment_height, rel=1e-13
    )
    hc = crosslink.HollowCircle(0.015, 0.01)
    assert hc.area == pytest.approx(
        crosslink.SolidCircle(0.025).area - crosslink.SolidCircle(0.015).area, rel=1e-14
    )


def test_hollow_trapezoid_wall_is_uniform():
    """Each outer edge lies exactly t from the parallel inner edge."""
    sec = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    outer, inner = sec.outline()
    inner = inner[::-1]
    for k in range(4):
        p, q = inner[k], inner[(k + 1) % 4]
        normal = np.array([q[1] - p[1], p[0] - q[0]]) / np.hypot(*(q - p))
        distance = (outer[k] - p) @ normal
        assert distance == pytest.approx(sec.t, rel=1e-12)


def test_in_plane_axis_swaps_the_moments():
    p = crosslink.PAPER_SECTIONS["solid_rectangle"].properties
    assert in_plane_moments(p, "height") == (p.second_moment_height, p.second_moment_width)
    assert in_plane_moments(p, "width") == (p.second_moment_width, p.second_moment_height)
    with pytest.raises(crosslink.InvalidParameterError, match="in_plane_axis"):
        in_plane_moments(p, "depth")


def test_sections_are_frozen_and_hashable():
    a = crosslink.HollowCircle(0.015, 0.01)
    b = crosslink.HollowCircle(0.015, 0.01)
    assert a == b and hash(a) == hash(b)
    assert a != crosslink.HollowCircle(0.015, 0.011)
    assert crosslink.SolidRectangle(0.04, 0.03) != crosslink.SolidTrapezoid(0.04, 0.03, 0.01)
    with pytest.raises(AttributeError):
        a.r = 0.1  # type: ignore[misc]
    assert len({a, b, crosslink.SolidCircle(0.02)}) == 2


# -- equal-area solver -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "free"),
    [(n, d) for n, s in crosslink.PAPER_SECTIONS.items() for d in s.dimension_names()],
)
def test_equal_area_solver_recovers_each_paper_dimension(name, free):
    """Perturb one dimension, re-solve it for the paper's area: the others are kept."""
    section = crosslink.PAPER_SECTIONS[name]
    target = section.area
    nudged = section.replace(**{free: getattr(section, free) * 0.97})
    solved = solve_equal_area(nudged, target, free)
    assert solved.area == pytest.approx(target, rel=1e-12)
    assert getattr(solved, free) == pytest.approx(getattr(section, free), rel=1e-9)
    for other in section.dimension_names():
        if other != free:
            assert getattr(solved, other) == getattr(nudged, other)


def test_equal_area_has_no_solution_for_a_wall_too_thick():
    thick = crosslink.HollowRectangle(0.04, 0.0527, 0.03)
    with pytest.raises(crosslink.NoSolutionError, match=r"hollow_rectangle\.a .*reachable"):
        solve_equal_area(thick, crosslink.PAPER_AREA, "a")


def test_equal_area_trapezoid_short_side_stays_below_the_long_one():
    sec = crosslink.SolidTrapezoid(0.06, 0.03, 0.0279)
    with pytest.raises(crosslink.NoSolutionError, match=r"solid_trapezoid\.b in \(0, 0.06\)"):
        solve_equal_area(sec, 0.06 * 0.0279 * 1.01, "b")  # would need b > a


@pytest.mark.parametrize(
    ("free", "target", "match"),
    [("q", 1e-3, "free"), ("r", 0.0, "target_area"), ("r", np.nan, "target_area")],
)
def test_equal_area_rejects_bad_arguments(free, target, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        solve_equal_area(crosslink.SolidCircle(0.02), target, free)


# -- validation --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: crosslink.SolidCircle(-0.02), r"solid_circle\.r = -0.02 is invalid: must be"),
        (lambda: crosslink.SolidCircle(0.0), r"solid_circle\.r"),
        (lambda: crosslink.SolidCircle(1e-9), r">= 1e-06 m"),
        (lambda: crosslink.HollowTrapezoid(0.5, 0.01, 1e-4, 0.01), r"hollow_trapezoid\.t .*flat"),
        (lambda: crosslink.SolidCircle(math.nan), r"solid_circle\.r = nan"),
        (lambda: crosslink.SolidCircle(math.inf), r"solid_circle\.r = inf"),
        (lambda: crosslink.SolidCircle(1e6), r"<= 10 m"),
        (lambda: crosslink.SolidCircle("0.02"), r"solid_circle\.r = '0.02'"),
        (lambda: crosslink.SolidCircle(True), r"solid_circle\.r = True"),
        (lambda: crosslink.HollowCircle(0.015, -0.01), r"hollow_circle\.t"),
        (lambda: crosslink.SolidRectangle(0.04, 0.0), r"solid_rectangle\.b"),
        (lambda: crosslink.HollowRectangle(0.04, 0.05, np.nan), r"hollow_rectangle\.t"),
        (lambda: crosslink.SolidTrapezoid(0.03, 0.06, 0.02), r"solid_trapezoid\.b .*< the long"),
        (lambda: crosslink.SolidTrapezoid(0.03, 0.03, 0.02), r"solid_trapezoid\.b"),
        (lambda: crosslink.HollowTrapezoid(0.02, 0.05, 0.02, 0.01), r"hollow_trapezoid\.b"),
        (lambda: crosslink.HollowCircle.from_outer(0.02, 0.02), r"hollow_circle\.t .*outer"),
        (lambda: crosslink.HollowRectangle.from_outer(0.05, 0.04, 0.02), r"hollow_rectangle\.t"),
        (lambda: crosslink.HollowTrapezoid.from_outer(0.06, 0.03, 0.03, 0.015), r"hollow_trap"),
        (lambda: crosslink.SolidCircle(0.02).replace(t=0.01), r"solid_circle\.t"),
        (lambda: section_from_dimensions("ellipse", a=1.0), r"section = 'ellipse'"),
        (lambda: section_from_dimensions("solid_circle", d=1.0), r"solid_circle\.d"),
        (lambda: section_from_dimensions("hollow_circle", r=0.01), r"hollow_circle\.t = None"),
    ],
)
def test_invalid_geometry_raises_a_clear_error(factory, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        factory()


def test_from_outer_round_trips():
    hc = crosslink.HollowCircle.from_outer(0.025, 0.01)
    assert (hc.r, hc.t) == pytest.approx((0.015, 0.01))
    hr = crosslink.HollowRectangle.from_outer(0.052, 0.0647, 0.006)
    assert (hr.a, hr.b) == pytest.approx((0.04, 0.0527))
    ht = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    outer, _ = ht.outline()
    rebuilt = crosslink.HollowTrapezoid.from_outer(
        outer[1, 0] - outer[0, 0], outer[2, 0] - outer[3, 0], outer[2, 1] - outer[1, 1], ht.t
    )
    assert rebuilt.area == pytest.approx(ht.area, rel=1e-12)
    assert (rebuilt.a, rebuilt.b, rebuilt.h) == pytest.approx((ht.a, ht.b, ht.h), rel=1e-12)


# -- properties over random valid geometry -----------------------------------------------

dims = st.floats(1e-4, 0.5, allow_nan=False)


#: The families built from their dimensions alone (a polygon also needs its vertices).
FAMILIES = sorted(k for k in SECTION_TYPES if k != "polygon")


@st.composite
def sections(draw):
    kind = draw(st.sampled_from(FAMILIES))
    cls = SECTION_TYPES[kind]
    values = {n: draw(dims) for n in cls.dimension_names()}
    if kind.endswith("trapezoid"):  # b < a
        values["a"], values["b"] = max(values["a"], values["b"]), min(values["a"], values["b"])
        assume(values["b"] < values["a"] * (1 - 1e-9))
    try:
        return cls(**values)
    except crosslink.InvalidParameterError:  # e.g. a hollow trapezoid with flat legs
        assume(False)


@settings(max_examples=200, deadline=None)
@given(sections())
def test_properties_are_positive_and_finite(section):
    p = section.properties
    for v in (p.area, p.centroid, p.second_moment_height, p.second_moment_width):
        assert math.isfinite(v) and v > 0
    outer, _ = section.outline()
    assert 0 < p.centroid < outer[:, 1].max()
    # the polar moment is at least what a circle of the same area would have
    assert p.second_moment_height + p.second_moment_width >= p.area**2 / (2 * math.pi) * (1 - 1e-9)


@settings(max_examples=100, deadline=None)
@given(sections(), st.floats(0.1, 10))
def test_scaling_all_dimensions(section, k):
    """Area scales as k², centroid as k, second moments as k⁴."""
    assume(max(section.dimensions.values()) * k <= MAX_DIMENSION)
    try:
        scaled = type(section)(**{n: v * k for n, v in section.dimensions.items()})
    except crosslink.InvalidParameterError:
        assume(False)
    p, q = section.properties, scaled.properties
    assert q.area == pytest.approx(p.area * k**2, rel=1e-9)
    assert q.centroid == pytest.approx(p.centroid * k, rel=1e-9)
    assert q.second_moment_height == pytest.approx(p.second_moment_height * k**4, rel=1e-9)
    assert q.second_moment_width == pytest.approx(p.second_moment_width * k**4, rel=1e-9)


@settings(max_examples=100, deadline=None)
@given(sections(), st.floats(0.3, 3))
def test_equal_area_scaling_holds(section, factor):
    """Solving the first dimension for a new area reaches it (or says why it cannot)."""
    free = section.dimension_names()[0]
    try:
        solved = solve_equal_area(section, section.area * factor, free)
    except crosslink.NoSolutionError:
        return
    assert solved.area == pytest.approx(section.area * factor, rel=1e-9)


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from(FAMILIES),
    st.lists(
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), st.none()),
        min_size=4,
        max_size=4,
    ),
)
def test_any_input_is_a_valid_section_or_a_crosslink_error(kind, values):
    cls = SECTION_TYPES[kind]
    kwargs = dict(zip(cls.dimension_names(), values, strict=False))
    try:
        section = cls(**kwargs)
    except crosslink.CrosslinkError:
        return
    p = section.properties
    assert all(math.isfinite(v) and v > 0 for v in (p.area, p.second_moment_height))


def test_equal_area_rejects_a_root_that_makes_the_section_invalid():
    """Only a near-flat hollow trapezoid (outer side > 10 m) reaches this area."""
    sec = crosslink.HollowTrapezoid(0.5, 0.01, 0.1, 0.01)
    with pytest.raises(crosslink.NoSolutionError, match="makes the section invalid"):
        solve_equal_area(sec, 0.3, "h")
