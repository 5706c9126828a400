"""Input is bounded before it costs: a number's range, a polygon's size, a parse kept (issue 24).

Reproductions: ``/?cs1=solid_circle;a;r=1e999999999`` raised an uncaught
``decimal.Overflow`` on every page; a polygon of 512 small triangular holes (an
11,983-character URL) took 18 s per parse in the server's process, parsed again on every
rerun, and a design file had no cap on holes (40 × 500 vertices: 13.4 s). The polygon's
shape check is also held to an oracle none of us wrote: shapely's validity.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from streamlit.testing.v1 import AppTest

import crosslink
from crosslink.sections import MAX_HOLES, MAX_TOTAL_VERTICES, MAX_VERTICES, Polygon
from crosslink.sections import polygon as polygon_module
from dashboard import custom

ROOT = Path(__file__).resolve().parent.parent
PAGES = ["app.py", "pages/explore.py", "pages/sensitivity.py", "pages/stiffness.py",
         "pages/motion.py", "pages/methods.py", "pages/design.py"]  # fmt: skip

HUGE = ["1e999999999", "-1e999999999", "9" * 400, "1e1000001"]


@pytest.mark.parametrize("value", HUGE)
@pytest.mark.parametrize("template", [
    "solid_circle;a;r={}",
    "i_beam;I;b=50;h={};tf=8;tw=5",
    "polygon;p;outer=0 0,{} 0,0 10",
])  # fmt: skip
def test_a_huge_number_in_a_section_s_text_is_a_clear_error(template, value):
    with pytest.raises(ValueError, match=r"a number in mm from -1000000 to 1000000 for "):
        custom.parse(template.format(value))


def test_a_tiny_number_is_a_size_too_small_not_a_trap():
    with pytest.raises(ValueError, match=r"solid_circle\.r = 0 mm is invalid"):
        custom.parse("solid_circle;a;r=1e-999999999")


@pytest.mark.parametrize("page", PAGES)
def test_a_huge_number_in_the_url_leaves_every_page_working(page):
    at = AppTest.from_file(str(ROOT / page), default_timeout=120)
    at.query_params["cs1"] = "solid_circle;a;r=1e999999999"
    at.run()
    assert not at.exception, [e.value for e in at.exception]


def test_a_text_is_parsed_once_per_server_process(monkeypatch):
    calls = []
    real = custom._parse
    monkeypatch.setattr(custom, "_parse", lambda text: calls.append(text) or real(text))
    custom._parsed.cache_clear()
    text = "polygon;p;outer=0 0,60 0,30 50;hole=25 10,35 10,30 20"
    first = custom.parse(text)
    assert custom.parse(text) == first
    with pytest.raises(ValueError, match="a name of 1 to"):
        custom.parse("tee;;b=1")
    with pytest.raises(ValueError, match="a name of 1 to"):
        custom.parse("tee;;b=1")  # an error is kept too
    assert calls == [text, "tee;;b=1"]


def _triangle(cx: float, cy: float, r: float) -> tuple[tuple[float, float], ...]:
    return tuple((cx + r * math.cos(a), cy + r * math.sin(a))
                 for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3))  # fmt: skip


def _square(side: float) -> tuple[tuple[float, float], ...]:
    return ((0.0, 0.0), (side, 0.0), (side, side), (0.0, side))


def _lattice(n: int) -> tuple[tuple[tuple[float, float], ...], ...]:
    side = math.ceil(math.sqrt(n))
    pitch = 0.1 / side
    return tuple(_triangle(pitch * (i + 0.5), pitch * (j + 0.5), pitch / 5)
                 for i in range(side) for j in range(side))[:n]  # fmt: skip


def test_too_many_holes_are_refused_before_the_shape_check(monkeypatch):
    def never(*args):
        raise AssertionError("the shape check ran")

    monkeypatch.setattr(polygon_module, "_check_simple", never)
    with pytest.raises(crosslink.InvalidParameterError,
                       match=rf"polygon\.holes = '512 holes' .* at most {MAX_HOLES}"):
        Polygon(outer=_square(0.1), holes=_lattice(512))


def test_too_many_vertices_in_all_are_refused_before_the_shape_check(monkeypatch):
    def never(*args):
        raise AssertionError("the shape check ran")

    monkeypatch.setattr(polygon_module, "_check_simple", never)
    big = tuple((0.05 + 0.01 * math.cos(2 * math.pi * k / MAX_VERTICES),
                 0.05 + 0.01 * math.sin(2 * math.pi * k / MAX_VERTICES))
                for k in range(MAX_VERTICES))  # fmt: skip
    outer = tuple((0.05 + 0.04 * math.cos(2 * math.pi * k / 400),
                   0.05 + 0.04 * math.sin(2 * math.pi * k / 400)) for k in range(400))  # fmt: skip
    holes = tuple(tuple((x + dx, y) for x, y in big) for dx in (-0.02, 0.0, 0.02, 0.04))
    with pytest.raises(crosslink.InvalidParameterError,
                       match=rf"'2400 vertices in all' .* at most {MAX_TOTAL_VERTICES}"):
        Polygon(outer=outer, holes=holes)


def test_a_ring_past_its_limit_is_refused_before_it_is_converted():
    with pytest.raises(crosslink.InvalidParameterError, match=r"'100000 vertices'"):
        Polygon(outer=[(0.0, 0.0)] * 100_000)


def test_the_url_s_512_hole_polygon_is_refused_in_words():
    holes = ";".join("hole=" + ",".join(f"{x * 1e3:.4f} {y * 1e3:.4f}" for x, y in t)
                     for t in _lattice(512))  # fmt: skip
    text = f"polygon;lattice;outer=0 0,100 0,100 100,0 100;{holes}"
    with pytest.raises(ValueError, match=f"at most {MAX_HOLES} holes"):
        custom.parse(text[: custom.MAX_TEXT])
    at = AppTest.from_file(str(ROOT / "pages/explore.py"), default_timeout=120)
    at.query_params["cs1"] = text[: custom.MAX_TEXT]
    at.run()
    assert not at.exception


def test_the_limits_hold_a_polygon_at_them():
    """The largest admitted: MAX_HOLES holes, MAX_TOTAL_VERTICES in all (built and checked)."""
    per_hole = (MAX_TOTAL_VERTICES - MAX_VERTICES) // MAX_HOLES
    outer = tuple((0.05 + 0.05 * math.cos(2 * math.pi * k / MAX_VERTICES),
                   0.05 + 0.05 * math.sin(2 * math.pi * k / MAX_VERTICES))
                  for k in range(MAX_VERTICES))  # fmt: skip
    side = math.ceil(math.sqrt(MAX_HOLES))
    holes = tuple(tuple((0.02 + 0.006 * i + 0.001 * math.cos(2 * math.pi * k / per_hole),
                         0.02 + 0.006 * j + 0.001 * math.sin(2 * math.pi * k / per_hole))
                        for k in range(per_hole))
                  for i in range(side) for j in range(side))[:MAX_HOLES]  # fmt: skip
    shape = Polygon(outer=outer, holes=holes)
    assert len(shape.holes) == MAX_HOLES
    assert shape.area == pytest.approx(shapely.Polygon(outer, holes).area, rel=1e-12)


# -- the shape check against shapely's validity -----------------------------------------------

@st.composite
def rings(draw) -> tuple[list[tuple[float, float]], list[list[tuple[float, float]]]]:
    """A star-shaped outline (shuffled at times, so it crosses itself) and small triangles.

    The triangles lie near the centre, some inside the outline and apart, some overlapping
    each other or reaching past the outline, so that both verdicts are drawn often.
    """
    n = draw(st.integers(3, 9))
    angles = sorted(draw(st.lists(st.floats(0.0, 2 * math.pi), min_size=n, max_size=n)))
    radii = draw(st.lists(st.floats(0.02, 0.05), min_size=n, max_size=n))
    outer = [(0.05 + r * math.cos(a), 0.05 + r * math.sin(a))
             for a, r in zip(angles, radii, strict=True)]  # fmt: skip
    if draw(st.integers(0, 3)) == 0:
        outer = draw(st.permutations(outer))
    holes = []
    for _ in range(draw(st.integers(0, 5))):
        cx, cy = (draw(st.floats(0.035, 0.065)) for _ in range(2))
        r = draw(st.floats(0.001, 0.01))
        turn = draw(st.floats(0.0, 2.0))
        holes.append([(cx + r * math.cos(turn + a), cy + r * math.sin(turn + a))
                      for a in (0.0, 2.1, 4.2)])  # fmt: skip
    return list(outer), holes


@settings(max_examples=400, deadline=None)
@given(rings())
def test_a_polygon_is_accepted_exactly_when_shapely_finds_it_valid(shape):
    outer, holes = shape
    reference = shapely.Polygon(outer, holes)
    area = abs(shapely.Polygon(outer).area)
    # our own rules beyond shapely's: a non-zero area per ring, sizes within range
    if area <= 1e-10 or any(shapely.Polygon(h).area <= 1e-10 for h in holes):
        return
    height = max(y for _, y in outer) - min(y for _, y in outer)
    width = max(x for x, _ in outer) - min(x for x, _ in outer)
    if min(height, width) < 1e-5:
        return
    # shapely allows a hole touching the outline at one point; we do not, and random
    # floats touch with probability 0 — except by repeating a vertex, which we skip
    if len(set(outer)) != len(outer):
        return
    try:
        Polygon(outer=outer, holes=holes)
        accepted = True
    except crosslink.InvalidParameterError:
        accepted = False
    assert accepted == reference.is_valid, (shapely.validation.explain_validity(reference))


# -- the command line's numbers -----------------------------------------------------------------


def _float_options() -> list[tuple[str, str, int]]:
    """(subcommand, flag, values it takes) of every option that takes a float."""
    import argparse

    from crosslink import cli

    parser = cli.build_parser()
    [sub] = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    found = []
    for command, subparser in sub.choices.items():
        for action in subparser._actions:
            if action.type is cli._finite:
                count = action.nargs if isinstance(action.nargs, int) else 1
                found.append((command, action.option_strings[-1], count))
    return found


FLOAT_OPTIONS = _float_options()


def test_every_float_option_is_checked_as_finite():
    commands = {command for command, *_ in FLOAT_OPTIONS}
    assert {"study", "sobol", "optimise", "allocate", "sweep"} <= commands
    flags = {(command, flag) for command, flag, _ in FLOAT_OPTIONS}
    assert ("allocate", "--target") in flags and ("sweep", "--levels") in flags


#: A negative number after an option of several values reads as another option to argparse,
#: so those take the positive texts only.
NOT_FINITE = ["inf", "-inf", "nan", "1e999", "-1e309"]


@pytest.mark.parametrize(("command", "flag", "count", "text"), [
    (command, flag, count, text) for command, flag, count in FLOAT_OPTIONS
    for text in NOT_FINITE if count == 1 or not text.startswith("-")])  # fmt: skip
def test_a_non_finite_number_is_one_line_and_status_2(command, flag, count, text, capsys):
    from crosslink.cli import main

    extra = ["--family", "i_beam"] if command in ("optimise", "sweep") else []
    given = [f"{flag}={text}"] if count == 1 else [flag, *[text] * count]
    with pytest.raises(SystemExit) as info:  # argparse's own error, as the shell sees it
        main([command, *extra, *given])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"argument {flag}" in err and f"must be a finite number, not {text!r}" in err


@pytest.mark.parametrize("weight", ["1e308", "1e13", "0", "-1", "inf"])
def test_a_weight_past_its_range_is_refused_before_any_work(weight, capsys):
    """Issue 24: --weight torque_error=1e308 exited 0 with "Cost inf vs inf" unconverged."""
    from crosslink.allocate import MAX_WEIGHT
    from crosslink.cli import main

    args = ["allocate", "--cases", "1", "--epsilon", "0.006", "--weight",
            f"torque_error={weight}"]  # fmt: skip
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"a number > 0 and <= {MAX_WEIGHT:g}" in err and "inf vs inf" not in err


def test_the_api_refuses_a_weight_past_its_range_too():
    from crosslink.allocate import MAX_WEIGHT, allocate_for_mpd

    with pytest.raises(crosslink.InvalidParameterError, match=r"weights\.torque_error = 1e\+308"):
        allocate_for_mpd(crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[1],
                         1e-4, weights={"torque_error": 1e308})  # fmt: skip
    assert MAX_WEIGHT == 1e12
