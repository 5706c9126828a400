"""CSV text: what the CLI and the dashboard write, safe to open in a spreadsheet."""

import csv
import io

import pandas as pd

import crosslink
from crosslink.export import runs_csv, sensitivity_csv, study_csv, table_csv

FIXED = set(crosslink.PAPER_SECTIONS) | {"1", "2", "3", "4", "True", "False", ""}


def cells(text: str) -> list[str]:
    return [c for row in csv.reader(io.StringIO(text)) for c in row]


def is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def test_exports_hold_only_numbers_identifiers_and_plain_text(paper_study):
    for text in (study_csv(paper_study), runs_csv(paper_study), sensitivity_csv(paper_study)):
        rows = list(csv.reader(io.StringIO(text)))
        cells = [c for row in rows[1:] for c in row]
        for cell in cells:  # a number, an identifier, or text that starts with a letter
            assert is_number(cell) or cell in FIXED or cell[0].isalpha(), cell
        assert any(is_number(c) for c in cells) and any(c in FIXED for c in cells)


def test_a_formula_like_name_is_defused():
    evil = {"=HYPERLINK(\"http://x\")": crosslink.SolidCircle(0.02),
            "@SUM(A1)": crosslink.HollowCircle(0.015, 0.01),
            "-2+3": crosslink.SolidRectangle(0.04, 0.03142)}  # fmt: skip
    text = study_csv(crosslink.run_study(evil, [3]))
    names = [row["section"] for row in csv.DictReader(io.StringIO(text))]
    assert names == ['\'=HYPERLINK("http://x")', "'@SUM(A1)", "'-2+3"]
    # negative numbers stay numbers
    assert any(c.startswith("-") and is_number(c) for c in cells(text))


def test_table_csv_writes_missing_values_as_empty_cells():
    text = table_csv(pd.DataFrame({"a": [1.0, float("nan")], "b": ["x", None]}))
    assert text == "a,b\n1.0,x\n,\n"
