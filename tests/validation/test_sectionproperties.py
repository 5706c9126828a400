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
from sectionproperties.analysis.section import Section as FESection
from sectionproperties.pre.geometry import Geometry
from shapely import Polygon

import crosslink

POLYGON_REL = 1e-9  # FE on polygons is exact to round-off; leave room for meshing order
N_GON = 2048
CIRCLE_REL = 2 * (2 * np.pi / N_GON) ** 2 / 3  # > the n-gon's α²/3 shortfall in I


def fe_properties(shape) -> tuple[float, float, float, float]:
    """(area, centroid height above the base, I over height, I over width) by FE."""
    geom = Geometry(shape)
    geom.create_mesh(mesh_sizes=[shape.area / 200])
    sec = FESection(geom)
    sec.calculate_geometric_properties()
    _, cy = sec.get_c()
    ixx, iyy, _ = sec.get_ic()
    return sec.get_area(), cy - shape.bounds[1], ixx, iyy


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
