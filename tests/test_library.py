"""The section library and polygons: closed forms, validation, the registry, studies.

The finite-element comparisons are in tests/validation/test_sectionproperties.py; here are
the textbook formulas, every error path and the behaviour shared with the paper's six.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink.sections import (
    SECTION_TYPES,
    Angle,
    Channel,
    IBeam,
    Polygon,
    RectangularTube,
    Section,
    Tee,
    section_from_dimensions,
    solve_equal_area,
)
from crosslink.sensitivity import inertia_sensitivity

REL = 1e-12  # closed form against closed form: round-off only

SAMPLES = {
    "i_beam": IBeam(0.05, 0.1, 0.008, 0.005),
    "channel": Channel(0.05, 0.1, 0.008, 0.005),
    "tee": Tee(0.06, 0.05, 0.008, 0.006),
    "angle": Angle(0.05, 0.04, 0.005),
    "rectangular_tube": RectangularTube(0.05, 0.08, 0.004, 0.003),
}
SQUARE = [(0, 0), (0.04, 0), (0.04, 0.03), (0, 0.03)]


def props(section: Section) -> tuple[float, ...]:
    return dataclasses.astuple(section.properties)


def test_every_family_is_registered_with_its_dimensions_described():
    assert set(SAMPLES) | {"polygon"} | set(crosslink.PAPER_SECTIONS) == set(SECTION_TYPES)
    for kind, cls in SECTION_TYPES.items():
        assert set(cls.descriptions) == set(cls.dimension_names()), kind
    for kind, section in SAMPLES.items():
        assert section_from_dimensions(kind, **section.dimensions) == section


def test_a_family_cannot_be_registered_twice():
    with pytest.raises(TypeError, match="already registered"):

        class Again(Section):
            kind = "i_beam"


def test_textbook_formulas():
    b, h, tf, tw = 0.05, 0.1, 0.008, 0.005
    ib = IBeam(b, h, tf, tw).properties
    assert ib.area == pytest.approx(2 * b * tf + (h - 2 * tf) * tw, rel=REL)
    assert ib.second_moment_height == pytest.approx(
        (b * h**3 - (b - tw) * (h - 2 * tf) ** 3) / 12, rel=REL)  # fmt: skip
    assert ib.second_moment_width == pytest.approx(
        (2 * tf * b**3 + (h - 2 * tf) * tw**3) / 12, rel=REL)  # fmt: skip
    tube = RectangularTube(b, h, tw, tf).properties
    assert tube.second_moment_height == pytest.approx(
        (b * h**3 - (b - 2 * tw) * (h - 2 * tf) ** 3) / 12, rel=REL)  # fmt: skip
    # A tube with equal walls is the paper's hollow rectangle given by its outer sides.
    same = props(crosslink.HollowRectangle.from_outer(b, h, tw))
    assert props(RectangularTube(b, h, tw, tw)) == pytest.approx(same, rel=REL)
    # A channel has the I-beam's moment over the height (same plates, web moved).
    assert Channel(b, h, tf, tw).properties.second_moment_height == pytest.approx(
        ib.second_moment_height, rel=REL)  # fmt: skip


def test_offsets_of_the_unsymmetric_shapes():
    b, h, t = 0.05, 0.04, 0.005
    angle = Angle(b, h, t)
    area = (b + h - t) * t
    w_bar = (t * h * (-b / 2 + t / 2) + (b - t) * t * (t / 2)) / area
    assert angle.centroid_width == pytest.approx(w_bar, rel=REL)
    assert angle.product_moment < 0  # the legs reach up-left and right-down of the centroid
    assert Channel(0.05, 0.1, 0.008, 0.005).product_moment == pytest.approx(0, abs=1e-20)
    for kind in ("i_beam", "tee", "rectangular_tube"):
        assert SAMPLES[kind].centroid_width == 0 and SAMPLES[kind].product_moment == 0


def test_extreme_fibres():
    ib, tee, ch = SAMPLES["i_beam"], SAMPLES["tee"], SAMPLES["channel"]
    assert ib.extreme_fibre() == pytest.approx(ib.h / 2, rel=REL)
    assert ib.extreme_fibre("width") == pytest.approx(ib.b / 2, rel=REL)
    v_bar = tee.properties.centroid
    assert tee.extreme_fibre() == pytest.approx(max(v_bar, tee.h - v_bar), rel=REL)
    assert ch.extreme_fibre("width") == pytest.approx(ch.b / 2 - ch.centroid_width, rel=REL)
    r = 0.02
    assert crosslink.SolidCircle(r).extreme_fibre() == pytest.approx(r, rel=REL)
    with pytest.raises(crosslink.InvalidParameterError, match="in_plane_axis"):
        ib.extreme_fibre("diagonal")


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: IBeam(0.05, 0.1, 0.05, 0.005), r"i_beam\.tf = 0\.05 .* < 0\.5 × h = 0\.05 m"),
        (lambda: IBeam(0.05, 0.1, 0.008, 0.05), r"i_beam\.tw = 0\.05 .* < b = 0\.05 m"),
        (lambda: Channel(0.05, 0.1, 0.06, 0.005), r"channel\.tf .* < 0\.5 × h"),
        (lambda: Tee(0.06, 0.05, 0.05, 0.006), r"tee\.tf = 0\.05 .* < h = 0\.05 m"),
        (lambda: Tee(0.06, 0.05, 0.008, 0.07), r"tee\.tw .* < b = 0\.06 m"),
        (lambda: Angle(0.05, 0.04, 0.05), r"angle\.t .* < b = 0\.05 m"),
        (lambda: Angle(0.05, 0.004, 0.005), r"angle\.t .* < h = 0\.004 m"),
        (lambda: RectangularTube(0.05, 0.08, 0.03, 0.003), r"rectangular_tube\.tw .* < 0\.5 × b"),
        (lambda: RectangularTube(0.05, 0.08, 0.004, 0.04), r"rectangular_tube\.tf .* < 0\.5 × h"),
        (lambda: IBeam(-0.05, 0.1, 0.008, 0.005), r"i_beam\.b = -0\.05 is invalid"),
        (lambda: IBeam(0.05, 11.0, 0.008, 0.005), r"i_beam\.h = 11 is invalid"),
        (lambda: Angle(0.05, float("nan"), 0.005), r"angle\.h = nan"),
    ],
)
def test_invalid_library_shapes_name_the_parameter_value_and_range(factory, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        factory()


@pytest.mark.parametrize(
    ("kind", "free"), [(k, n) for k, s in SAMPLES.items() for n in s.dimension_names()]
)
def test_equal_area_solves_every_library_dimension(kind, free):
    section = SAMPLES[kind]
    target = section.area * 1.1
    try:
        solved = solve_equal_area(section, target, free)
    except crosslink.NoSolutionError as err:
        message = str(err)
        solved = None
    if solved is None:
        assert f"{kind}.{free}" in message
        return
    assert solved.area == pytest.approx(target, rel=1e-9)
    low, high = section.free_interval(free)
    assert low < solved.dimensions[free] < high


@pytest.mark.parametrize("kind", sorted(SAMPLES))
def test_formulas_take_arrays_and_complex_numbers(kind):
    section = SAMPLES[kind]
    dims = np.array(list(section.dimensions.values()))
    grid = dims[:, None] * np.linspace(0.99, 1.01, 5)
    batch = section.formula(*grid)
    for k in range(5):
        one = section.formula(*grid[:, k])
        assert [float(b[k]) for b in batch] == pytest.approx([float(x) for x in one], rel=REL)
    sens = inertia_sensitivity(section, 0.5, 7850.0, 5.0)
    assert all(math.isfinite(c) for _, c in sens.coefficients)


# -- polygons -----------------------------------------------------------------------------


def test_a_rectangle_polygon_is_the_closed_form_rectangle():
    poly = Polygon(SQUARE)
    rect = crosslink.SolidRectangle(0.04, 0.03)
    assert props(poly) == pytest.approx(props(rect), rel=REL)
    assert poly.centroid_width == pytest.approx(0.02, rel=REL)  # the vertices keep their w
    assert poly.product_moment == pytest.approx(0, abs=1e-22)
    hole = [(0.01, 0.01), (0.03, 0.01), (0.03, 0.02), (0.01, 0.02)]
    holed = Polygon(SQUARE, [hole]).properties
    inner = crosslink.SolidRectangle(0.02, 0.01).properties
    assert holed.area == pytest.approx(rect.area - inner.area, rel=REL)
    assert holed.second_moment_height == pytest.approx(
        rect.properties.second_moment_height - inner.second_moment_height, rel=REL)  # fmt: skip


def test_polygon_orientation_closing_vertex_and_position_do_not_matter():
    base = props(Polygon(SQUARE))
    assert props(Polygon(SQUARE[::-1])) == pytest.approx(base, rel=REL)
    assert props(Polygon([*SQUARE, SQUARE[0]])) == pytest.approx(base, rel=REL)
    moved = [(w + 1.0, v - 2.0) for w, v in SQUARE]
    assert props(Polygon(moved)) == pytest.approx(base, rel=1e-9)
    hole = [(0.01, 0.01), (0.01, 0.02), (0.03, 0.02), (0.03, 0.01)]  # clockwise or not
    assert Polygon(SQUARE, [hole]).area == pytest.approx(Polygon(SQUARE, [hole[::-1]]).area)


def test_the_polygon_height_is_its_one_dimension():
    poly = Polygon(SQUARE)
    assert poly.dimension_names() == ("height",) and poly.height == pytest.approx(0.03)
    doubled = Polygon(SQUARE, height=0.06)
    assert doubled.area == pytest.approx(4 * poly.area, rel=REL)
    assert poly.replace(height=0.06) == doubled
    ih = poly.formula(np.array([0.03, 0.06]))[2]
    assert ih[1] == pytest.approx(16 * ih[0], rel=REL)
    solved = solve_equal_area(poly, crosslink.PAPER_AREA, "height")
    assert solved.area == pytest.approx(crosslink.PAPER_AREA, rel=1e-9)
    assert hash(Polygon(SQUARE)) == hash(poly) and Polygon(SQUARE) == poly


@pytest.mark.parametrize(
    ("outer", "holes", "match"),
    [
        ([(0, 0), (1, 0)], (), r"polygon\.outer .* 3 to 500 \(w, v\) vertices"),
        ([(0, 0), (0.1, 0), (float("nan"), 0.1)], (), r"polygon\.outer .* finite coordinates"),
        ([(0, 0), (0.1, 0), (0.2, 0)], (), r"polygon\.outer .* non-zero area"),
        ([(0, 0), (0.2, 0), (0, 0.1), (0.1, 0.15)], (), r"polygon\.outer = 'edges 1 and 3 meet'"),
        ("abc", (), r"polygon\.outer"),
        ([(0, 0), (0.1, 0), (0.1, 0.1)] * 200, (), r"3 to 500"),
        (SQUARE, [[(0.05, 0.01), (0.06, 0.01), (0.06, 0.02)]], r"holes\[0\] .* inside the outline"),
        (SQUARE, [[(0.03, 0.01), (0.05, 0.01), (0.05, 0.02)]], r"holes\[0\] = 'it meets"),
        (
            SQUARE,
            [
                [(0.005, 0.005), (0.035, 0.005), (0.035, 0.025), (0.005, 0.025)],
                [(0.01, 0.01), (0.02, 0.01), (0.02, 0.02)],
            ],
            r"holes\[1\] = 'inside polygon",
        ),
        (SQUARE, "not rings", r"polygon\.holes"),
        ([(0, 0), (20, 0), (20, 0.1)], (), r"polygon\.outer = 'width 20 m'"),
    ],
)
def test_invalid_polygons_name_the_ring_and_what_is_wrong(outer, holes, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        Polygon(outer, holes)


def test_a_polygon_with_several_holes_draws_them_all():
    holes = [[(0.005, 0.01), (0.015, 0.01), (0.015, 0.02)],
             [(0.025, 0.01), (0.035, 0.01), (0.035, 0.02)]]  # fmt: skip
    poly = Polygon(SQUARE, holes)
    outer, drawn = poly.boundary()
    assert len(drawn) == 2 and outer.shape == (4, 2)
    with pytest.raises(crosslink.InvalidParameterError, match="boundary"):
        poly.outline()


def test_a_study_compares_library_sections_and_a_polygon_with_the_paper():
    sections = {**crosslink.PAPER_SECTIONS, "ibeam": solve_equal_area(
        SAMPLES["i_beam"], crosslink.PAPER_AREA, "tw"),
        "tube": solve_equal_area(SAMPLES["rectangular_tube"], crosslink.PAPER_AREA, "tf"),
        "triangle": solve_equal_area(Polygon([(0, 0), (0.06, 0), (0.03, 0.05)]),
                                     crosslink.PAPER_AREA, "height")}  # fmt: skip
    result = crosslink.run_study(sections, [1])
    runs = {r.section_name: r.n_runs for r in result.results}
    assert runs["ibeam"] == 2**6 and runs["tube"] == 2**6 and runs["triangle"] == 2**3
    assert all(r.measures.mpd > 0 for r in result.results)
    # The paper's six are unchanged by their new neighbours (one batch, shared steps aside).
    alone = crosslink.run_study(None, [1]).to_dataframe().set_index("section")
    together = result.to_dataframe().set_index("section").loc[alone.index]
    assert together["area"].tolist() == pytest.approx(alone["area"].tolist(), rel=1e-9)


def test_the_sections_figure_draws_every_hole_about_the_centroid():
    from crosslink.figures import sections_figure

    holes = [[(0.005, 0.01), (0.015, 0.01), (0.015, 0.02)],
             [(0.025, 0.01), (0.035, 0.01), (0.035, 0.02)]]  # fmt: skip
    angle = Angle(0.05, 0.04, 0.005)
    fig = sections_figure({"poly": Polygon(SQUARE, holes), "angle": angle}, columns=2)
    shapes = [t for t in fig.data if t.fill == "toself"]
    assert len(shapes) == 2  # one path per section: its outline and its holes
    x, y = (np.asarray(shapes[0][c], dtype=float) for c in "xy")
    breaks = np.flatnonzero(np.isnan(x))
    assert len(breaks) == 2  # the polygon's outline, then both holes
    rings = [np.column_stack([a, b]) for a, b in zip(np.split(x, breaks), np.split(y, breaks),
                                                     strict=True)]  # fmt: skip
    rings = [r[~np.isnan(r[:, 0])] for r in rings]
    signs = [np.sign(np.sum(r[:, 0] * np.roll(r[:, 1], -1) - np.roll(r[:, 0], -1) * r[:, 1]))
             for r in rings]  # fmt: skip
    assert signs == [1, -1, -1]  # holes wound against the outline: the fill leaves them open
    assert "white" not in {t.fillcolor for t in shapes}  # (they were painted white)
    w = np.asarray(shapes[1].x) / 1e3
    assert w.min() == pytest.approx(-angle.b / 2 - angle.centroid_width, rel=1e-12)


@pytest.mark.parametrize("kind", sorted(SECTION_TYPES))
def test_every_family_has_a_start_and_a_dimension_for_equal_area(kind):
    from crosslink.presets import example_section

    section = example_section(kind)
    assert section.kind == kind and section.equal_area_dimension in section.dimension_names()
    solved = crosslink.solve_equal_area(section, crosslink.PAPER_AREA, section.equal_area_dimension)
    assert solved.area == pytest.approx(crosslink.PAPER_AREA, rel=1e-12)
    if kind in crosslink.PAPER_SECTIONS:
        assert section == crosslink.PAPER_SECTIONS[kind]  # the paper's own Table 2


def test_example_section_names_a_bad_family():
    from crosslink.presets import example_section

    with pytest.raises(crosslink.InvalidParameterError, match="section = 'beam' is invalid"):
        example_section("beam")


@settings(max_examples=200, deadline=None)
@given(
    angles=st.lists(st.floats(0.0, 6.28), min_size=3, max_size=8, unique=True),
    radii=st.lists(st.floats(0.01, 0.05), min_size=8, max_size=8),
    height=st.one_of(st.none(), st.floats(0.005, 0.2)),
)
def test_a_polygon_rebuilt_from_its_own_vertices_and_height_is_the_same(angles, radii, height):
    """Regression: rebuilding scaled the vertices again by 1 ± 1 ulp, so a design file
    written from a polygon read back as a different polygon."""
    phi = np.sort(angles)
    outer = np.column_stack([radii[: len(phi)] * np.cos(phi), radii[: len(phi)] * np.sin(phi)])
    try:
        first = Polygon(outer=outer.tolist(), height=height)
    except crosslink.InvalidParameterError:
        return
    assert Polygon(outer=first.outer, holes=first.holes, height=first.height) == first
