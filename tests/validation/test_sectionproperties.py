"""Closed-form section properties against the sectionproperties finite-element package.

Source: R. van Leeuwen, sectionproperties (https://github.com/robbievanleeuwen/section-properties),
version 3.10.2: area, centroid and centroidal second moments of a meshed shapely geometry.
For polygons its results are exact to round-off (about 1e-14 relative); circles are n-gons,
so they are compared against the polygon's own exact values and against the true circle with
a tolerance covering the polygon's shortfall (about α²/3 with α = 2π/n).

The hollow trapezoid is built independently of our formula: shapely's mitred buffer of the
inner trapezoid gives the outer boundary.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sectionproperties.analysis.section import Section as FESection
from sectionproperties.pre.geometry import Geometry
from shapely import Polygon

import crosslink
from crosslink.sections import Angle, Channel, IBeam, RectangularTube, Tee
from crosslink.sections import Polygon as CrosslinkPolygon

POLYGON_REL = 1e-9  # FE on polygons is exact to round-off; leave room for meshing order
N_GON = 2048
CIRCLE_REL = 2 * (2 * np.pi / N_GON) ** 2 / 3  # > the n-gon's α²/3 shortfall in I


def fe_all(shape) -> tuple[float, float, float, float, float, float]:
    """(area, w̄, v̄, I over height, I over width, product moment) by FE, in shape's frame."""
    geom = Geometry(shape)
    geom.create_mesh(mesh_sizes=[shape.area / 200])
    sec = FESection(geom)
    sec.calculate_geometric_properties()
    cx, cy = sec.get_c()
    ixx, iyy, ixy = sec.get_ic()
    return sec.get_area(), cx, cy, ixx, iyy, ixy


def fe_properties(shape) -> tuple[float, float, float, float]:
    """(area, centroid height above the base, I over height, I over width) by FE."""
    area, _, cy, ixx, iyy, _ = fe_all(shape)
    return area, cy - shape.bounds[1], ixx, iyy


def outline_polygon(section: crosslink.Section) -> Polygon:
    outer, inner = section.outline(n_arc=N_GON)
    return Polygon(outer, holes=None if inner is None else [inner])


@pytest.mark.parametrize(
    "name", ["solid_rectangle", "hollow_rectangle", "solid_trapezoid", "hollow_trapezoid"]
)
def test_polygonal_sections_match_finite_elements(name):
    section = crosslink.PAPER_SECTIONS[name]
    ours = section.properties
    fe = fe_properties(outline_polygon(section))
    assert fe == pytest.approx(
        (ours.area, ours.centroid, ours.second_moment_height, ours.second_moment_width),
        rel=POLYGON_REL,
    )


def test_hollow_trapezoid_matches_an_independent_mitred_offset():
    section = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    a, b, h, t = section.a, section.b, section.h, section.t
    inner = Polygon([(-a / 2, 0), (a / 2, 0), (b / 2, h), (-b / 2, h)])
    outer = inner.buffer(t, join_style="mitre", mitre_limit=100)
    assert outer.bounds[3] - outer.bounds[1] == pytest.approx(h + 2 * t, rel=1e-12)
    fe = fe_properties(outer.difference(inner))
    ours = section.properties
    assert fe == pytest.approx(
        (ours.area, ours.centroid, ours.second_moment_height, ours.second_moment_width),
        rel=POLYGON_REL,
    )


@pytest.mark.parametrize("name", ["solid_circle", "hollow_circle"])
def test_circles_match_finite_elements_within_the_polygon_shortfall(name):
    section = crosslink.PAPER_SECTIONS[name]
    ours = section.properties
    fe = fe_properties(outline_polygon(section))
    assert fe[0] == pytest.approx(ours.area, rel=CIRCLE_REL)
    assert fe[1] == pytest.approx(ours.centroid, rel=1e-9)
    assert fe[2] == pytest.approx(ours.second_moment_height, rel=CIRCLE_REL)
    assert fe[3] == pytest.approx(ours.second_moment_width, rel=CIRCLE_REL)
    # and the shortfall really is there: the FE polygon is slightly smaller
    assert fe[2] < ours.second_moment_height


@pytest.mark.parametrize(
    "section",
    [
        crosslink.SolidRectangle(0.013, 0.071),
        crosslink.HollowRectangle(0.02, 0.005, 0.011),
        crosslink.SolidTrapezoid(0.09, 0.001, 0.04),
        crosslink.HollowTrapezoid(0.03, 0.029, 0.002, 0.015),
        crosslink.HollowTrapezoid(0.2, 0.01, 0.05, 0.003),
    ],
    ids=repr,
)
def test_unusual_proportions_match_finite_elements(section):
    ours = section.properties
    fe = fe_properties(outline_polygon(section))
    assert fe == pytest.approx(
        (ours.area, ours.centroid, ours.second_moment_height, ours.second_moment_width),
        rel=POLYGON_REL,
    )


# -- the library and any polygon -----------------------------------------------------------


#: The product of inertia (zero for a symmetric shape, small for many) is compared on the
#: scale of the second moments: to POLYGON_REL of the larger of them.
PRODUCT_ABS = POLYGON_REL


def ours_all(section) -> tuple[float, float, float, float, float, float]:
    p = section.properties
    return (p.area, section.centroid_width, p.centroid, p.second_moment_height,
            p.second_moment_width, section.product_moment)  # fmt: skip


def boundary_polygon(section) -> Polygon:
    outer, holes = section.boundary()
    return Polygon(outer, holes=holes or None)


def assert_matches_fe(section) -> None:
    fe = fe_all(boundary_polygon(section))
    ours = ours_all(section)
    scale = max(ours[3], ours[4])
    assert fe[0] == pytest.approx(ours[0], rel=POLYGON_REL)
    size = np.sqrt(ours[0])  # centroids compared on the section's own scale
    assert fe[1] == pytest.approx(ours[1], abs=POLYGON_REL * size)
    assert fe[2] == pytest.approx(ours[2], rel=POLYGON_REL)
    assert fe[3:5] == pytest.approx(ours[3:5], rel=POLYGON_REL)
    assert fe[5] == pytest.approx(ours[5], rel=POLYGON_REL, abs=PRODUCT_ABS * scale)


@pytest.mark.parametrize(
    "section",
    [
        IBeam(0.1, 0.2, 0.012, 0.008),
        IBeam(0.02, 0.15, 0.002, 0.019),
        Channel(0.06, 0.12, 0.009, 0.006),
        Channel(0.1, 0.03, 0.014, 0.09),
        Tee(0.08, 0.06, 0.01, 0.007),
        Tee(0.03, 0.1, 0.09, 0.002),
        Angle(0.05, 0.05, 0.006),
        Angle(0.1, 0.03, 0.004),
        RectangularTube(0.05, 0.08, 0.004, 0.003),
        RectangularTube(0.2, 0.01, 0.09, 0.001),
    ],
    ids=repr,
)
def test_library_sections_match_finite_elements(section):
    assert_matches_fe(section)


def test_an_angle_has_the_product_of_inertia_of_finite_elements():
    """The one family whose principal axes are inclined: the sign is checked too."""
    section = Angle(0.08, 0.05, 0.006)
    fe = fe_all(boundary_polygon(section))
    assert section.product_moment < 0 and fe[5] == pytest.approx(section.product_moment,
                                                                 rel=POLYGON_REL)  # fmt: skip


@st.composite
def star_polygons(draw):
    """A random simple polygon (star-shaped about the origin) with 0 to 2 holes inside it."""
    n = draw(st.integers(6, 24))
    jitter = draw(st.lists(st.floats(-0.25, 0.25), min_size=n, max_size=n))
    angles = (np.arange(n) + np.array(jitter)) * 2 * np.pi / n
    radii = np.array(draw(st.lists(st.floats(0.5, 1.0), min_size=n, max_size=n)))
    size = draw(st.floats(0.005, 0.2))
    outer = size * np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
    holes = []
    inner_radius = size * 0.5 * np.cos(0.75 * np.pi / n * 2)  # inside every chord
    count = draw(st.integers(0, 2))
    for k in range(count):
        m = draw(st.integers(3, 8))
        r = inner_radius * np.array(draw(st.lists(st.floats(0.2, 0.45), min_size=m, max_size=m)))
        phi = np.arange(m) * 2 * np.pi / m
        centre = (0.0, 0.0) if count == 1 else ((-1) ** k * inner_radius * 0.5, 0.0)
        holes.append(np.column_stack([centre[0] + r * np.cos(phi), centre[1] + r * np.sin(phi)]))
    return outer, holes


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_polygons())
def test_random_polygons_with_holes_match_finite_elements(shape):
    outer, holes = shape
    assert_matches_fe(CrosslinkPolygon(outer.tolist(), [h.tolist() for h in holes]))
