"""Every column of every CSV the command line writes has a unit and a meaning.

Issue 23: CSV headers carried no units (``peak_stress`` = 12209607) and "area" meant the
ellipse's in one file and the section's in another. ``crosslink.columns`` is the table; this
test writes each CSV with small settings and fails on a column the table does not know.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from crosslink.cli import main
from crosslink.columns import FILES, describe
from crosslink.errors import InvalidParameterError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
ARM = str(EXAMPLES / "two_link_arm.toml")
SMALL = ["--sections", "solid_circle", "hollow_rectangle", "--cases", "3"]
WRITERS = {
    "study": ["study", "--cases", "1"],
    "runs": ["runs", "--cases", "1"],
    "sensitivity": ["sensitivity"],
    "methods": ["study", *SMALL, "--method", "monte-carlo", "--samples", "256"],
    "sobol": ["sobol", *SMALL, "--samples", "64"],
    "morris": ["sobol", *SMALL, "--morris", "4"],
    "allocate": ["allocate", *SMALL, "--epsilon", "0.006", "--confirm-samples", "1000",
                 "--grades"],
    "allocate-mpd": ["allocate", *SMALL, "--max-mpd", "0.001"],
    "answer": ["answer", *SMALL, "--epsilon", "0.006", "--confirm-samples", "1000",
               "--samples", "64"],
    "optimise": ["optimise", "--family", "hollow_circle", "--cases", "3", "--generations",
                 "2", "--population", "4"],
    "sweep": ["sweep", "--family", "hollow_circle", "--designs", "16", "--cases", "3"],
    "arm": ["study", "--design", ARM],
    "arm-runs": ["runs", "--design", ARM],
}  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize("name", list(WRITERS))
def test_every_column_has_a_unit_and_a_meaning(name, tmp_path, capsys):
    out = tmp_path / f"{name}.csv"
    assert main([*WRITERS[name], "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    kind = name.removesuffix("-mpd")
    assert kind in FILES
    for column in pd.read_csv(out, nrows=1).columns:
        _, meaning = describe(column, kind)
        assert meaning, column


def test_area_is_told_apart_by_file():
    assert describe("area", "study") == ("m²", "the performance ellipse's area (not the "
                                         "section's: section_area)")  # fmt: skip
    assert describe("area", "optimise")[1].startswith("the cross section's area")
    assert describe("section_area")[1] == "the cross section's area"
    assert describe("link2_section_area") == ("m²", "link 2's cross-section area")
    assert describe("joint1.encoder") == ("rad", "joint 1's angle error")
    assert describe("tw")[0] == "m"
    with pytest.raises(InvalidParameterError, match="column = 'nonsense'"):
        describe("nonsense")


def test_the_study_csv_has_the_section_s_area(capsys):
    import crosslink

    frame = crosslink.run_study(cases=[1]).to_dataframe()
    assert (frame["section_area"] == [s.properties.area for s in
                                      crosslink.PAPER_SECTIONS.values()]).all()  # fmt: skip
    assert main(["columns"]) == 0
    assert "section_area" in capsys.readouterr().out


def test_methods_says_why_a_method_has_no_standard_error_instead_of_none():
    from streamlit.testing.v1 import AppTest

    from tests.test_app import ROOT, TIMEOUT

    at = AppTest.from_file(str(ROOT / "pages" / "methods.py"), default_timeout=TIMEOUT)
    at.query_params["samples"] = "256"
    at.run()
    assert not at.exception
    table = next(d.value for d in at.dataframe if "± SE of MPP [mm]" in d.value.columns)
    shown = dict(zip(table["method"], table["± SE of MPP [mm]"], strict=True))
    assert shown["worst-case"] == shown["linear"] == "— (not sampled)"
    assert float(shown["monte-carlo"]) > 0
    assert "None" not in table.to_string()
