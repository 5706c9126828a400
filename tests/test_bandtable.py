"""The sidebar's table of bands per link (issue 22 item 1): rows, values and edits."""

from __future__ import annotations

import pytest

import crosslink
from crosslink.errors import InvalidParameterError
from crosslink.uncertainty import Tolerances, drawing_from_text
from dashboard import bandtable as B

LINKS = [(1, "hollow_circle", crosslink.PAPER_SECTIONS["hollow_circle"], 0.5),
         (1, "hollow_rectangle", crosslink.PAPER_SECTIONS["hollow_rectangle"], 0.5),
         (2, "solid_circle", crosslink.PAPER_SECTIONS["solid_circle"], 0.4)]  # fmt: skip


def test_each_link_has_a_row_per_dimension_its_length_and_its_joint():
    rows = B.rows_of(LINKS, 2)
    expected = [("dimension", "r"), ("dimension", "t"), ("dimension", "a"),
                ("dimension", "b"), ("length", "length"), ("torque", "torque")]
    assert [(k, n) for k, n, _ in rows[1]] == expected
    t = next(nominal for _, n, nominal in rows[1] if n == "t")
    assert t == "10 (hollow circle), 6 (hollow rectangle)"  # each section's, in mm
    assert [(n, nominal) for _, n, nominal in rows[2]] == [("r", "20"), ("length", "400"),
                                                          ("torque", "—")]  # fmt: skip


def test_a_row_shows_the_tolerance_that_applies_and_where_it_comes_from():
    tol = Tolerances(drawing={"dimension": "±0.05 mm", "link1.t": "IT9",
                              "joint1.torque": "±0.5 N·m"})  # fmt: skip
    frame = B.frame_of(tol, 1, B.rows_of(LINKS, 2)[1]).set_index("dimension")
    assert frame.loc["t", ["tolerance", "kind", "given by"]].tolist() == [
        "IT9", "ISO 286-1 grade", "link1.t"]
    assert frame.loc["r", ["tolerance", "kind", "given by"]].tolist() == [
        "±0.05 mm", "± mm", "dimension"]
    assert frame.loc["length", ["tolerance", "kind"]].tolist() == ["±0.1 %", "the % above"]
    assert frame.loc["torque (joint 1)", ["tolerance", "kind"]].tolist() == ["±0.5 N·m",
                                                                             "± N·m"]  # fmt: skip


def test_a_row_says_what_its_band_becomes_for_each_size_in_mm_and_grade():
    """ISO 286-1: IT10 of 18–30 mm is 84 µm (±0.042 mm within ±0.05), IT11 130 µm is not;
    IT9 of 6–10 mm is 36 µm; IT13 of 400–500 mm is 970 µm (±0.485 within ±0.5 mm).
    """
    tol = Tolerances(drawing={"dimension": "±0.05 mm", "link1.t": "IT9"})
    sized = B._sized_rows(LINKS, 2)
    frame = B.frame_of(tol, 1, B.rows_of(LINKS, 2)[1], sized[1]).set_index("dimension")
    assert frame.loc["r", "becomes"] == "±0.05 mm, IT10 (hollow circle)"
    assert frame.loc["t", "becomes"] == ("±0.018 mm, IT9 (hollow circle); ±0.015 mm, IT9 "
                                         "(hollow rectangle)")  # fmt: skip
    assert frame.loc["length", "becomes"] == "±0.5 mm, IT13"
    assert frame.loc["torque (joint 1)", "becomes"] == ""


def test_an_edit_writes_the_row_s_own_key_and_an_empty_one_removes_it():
    rows = B.rows_of(LINKS, 2)[1]
    text = "dimension=±0.05 mm; link1.t=IT9"
    t, length = (next(i for i, r in enumerate(rows) if r[1] == n) for n in ("t", "length"))
    torque = len(rows) - 1
    new = B.edited_text(text, 1, rows, {str(length): {"tolerance": "±0.2mm"},
                                        torque: {"tolerance": "±1 Nm"},
                                        t: {"tolerance": ""}})  # fmt: skip
    assert dict(drawing_from_text(new)) == dict(drawing_from_text(
        "dimension=±0.05 mm; link1.length=±0.2 mm; joint1.torque=±1 N·m"))
    # the same study as the text box's, the CLI's --tol and a design file's
    assert Tolerances(drawing=drawing_from_text(new)) == Tolerances(drawing={
        "dimension": "±0.05 mm", "link1.length": "±0.2 mm", "joint1.torque": "±1 N·m"})
    # the other columns are not edits
    assert B.edited_text(text, 1, rows, {0: {"kind": "x"}}) == "dimension=±0.05 mm; link1.t=IT9"


@pytest.mark.parametrize(("value", "needle"), [
    ("±mm", "tolerance link1.r = '±mm' is invalid"),
    ("IT99", "tolerance link1.r = 'IT99' is invalid"),
    ("-0.05 mm/x", "tolerance link1.r"),
])  # fmt: skip
def test_a_tolerance_the_core_cannot_read_is_refused_by_name(value, needle):
    rows = B.rows_of(LINKS, 2)[1]
    with pytest.raises(InvalidParameterError, match=needle):
        B.edited_text("", 1, rows, {0: {"tolerance": value}})


def test_the_sidebar_draws_one_table_per_link():
    from tests.test_app import explore

    at = explore({"drawing": "dimension=±0.05mm; link1.t=IT9"}, open_groups=("tolerances",))
    assert not at.exception and not at.sidebar.error
    [table] = [d.value for d in at.sidebar.dataframe]
    assert list(table.columns) == list(B.COLUMNS)
    assert table.set_index("dimension").loc["t", "tolerance"] == "IT9"
    two = explore({"links": "2"}, open_groups=("tolerances",))
    assert not two.exception
    assert len(two.sidebar.dataframe) == 2  # link 1 and link 2 with their joints


def test_the_report_s_band_table_gives_each_band_in_mm_and_its_grade():
    """ISO 286-1: at 10 mm IT7 is 15 µm (±0.0075 within ±0.01 mm), IT8 22 µm is not; at
    15 mm IT8 is 27 µm (±0.0135 within ±0.015); at 500 mm IT13 is 970 µm. ISO 2768-1 f over
    400 up to 1000 mm is ±0.3 mm, m ±0.8 mm.
    """
    from crosslink.report import bands_table

    section = crosslink.PAPER_SECTIONS["hollow_circle"]
    frame = bands_table(crosslink.StudyOptions(), [(1, "hollow_circle", section, 0.5)], 1)
    rows = frame.set_index("parameter")
    assert rows.loc["link1.t", ["band [%]", "band [mm]", "coarsest IT grade"]].tolist() == [
        "±0.1", "±0.01", "IT7"]
    assert rows.loc["link1.r", ["band [mm]", "coarsest IT grade"]].tolist() == ["±0.015", "IT8"]
    assert rows.loc["link1.length", ["band [mm]", "coarsest IT grade", "ISO 2768 class"]
                    ].tolist() == ["±0.5", "IT13", "f"]  # fmt: skip
    assert rows.loc["joint1.torque", ["band [%]", "band [mm]"]].tolist() == ["±0.2", ""]
    newton = crosslink.StudyOptions(tolerances=Tolerances(drawing={"torque": "±0.5 N·m"}))
    torque = bands_table(newton, [(1, "s", section, 0.5)], 1).set_index("parameter")
    assert torque.loc["joint1.torque", "given"] == "±0.5 N·m (torque)"
