"""The HTML report (issue 13 item 5): what it holds, its escaping, the CLI's file."""

from __future__ import annotations

import dataclasses
import datetime as dt
import html
import re

import pytest

import crosslink
from crosslink.cli import main
from crosslink.designfile import read_design
from crosslink.report import conventions_table, study_report

WHEN = dt.datetime(2026, 12, 17, 12, 0, tzinfo=dt.UTC)
#: The parts two reports of the same settings must share: the figures and the tables.
FIGURES = re.compile(r"^Plotly\.newPlot\(.*\);$", re.MULTILINE)
TABLES = re.compile(r"<table.*?</table>", re.DOTALL)


def contents(text: str) -> tuple[list[str], list[str]]:
    return FIGURES.findall(text), TABLES.findall(text)


@pytest.fixture(scope="module")
def report() -> str:
    return study_report(None, [1], generated=WHEN)


def test_a_report_holds_the_figures_tables_findings_and_design_file(report):
    figures, tables = contents(report)
    assert len(figures) == 1 + 4  # the sections, then per case: runs, close-up, MPD, area
    assert len(tables) == 6  # cases, conventions, bands, results, beam, findings
    assert "Every band in a drawing's terms" in report
    assert "Made 2026-12-17 12:00 UTC by crosslink" in report
    assert "The paper's findings, under these conventions" in report
    assert report.count("reproduced") >= 6
    from plotly.offline import get_plotlyjs

    assert get_plotlyjs()[:40] in report  # plotly.js itself, inside (its banner and version)
    assert '<script src="http' not in report  # nothing fetched; the browser test opens it offline


def test_the_design_file_in_a_report_computes_its_results_again(report):
    text = html.unescape(re.search(r"<pre>(.*?)</pre>", report, re.DOTALL).group(1))
    design = read_design(text)
    again = crosslink.run_study(design.sections, design.cases, design.options)
    assert again.to_dataframe().equals(crosslink.run_study(None, [1]).to_dataframe())


def test_a_changed_convention_is_marked_and_the_others_are_not():
    options = dataclasses.replace(crosslink.StudyOptions(), link_length=0.6)
    table = conventions_table(options)
    changed = table[table["changed"] == "changed"]["convention"].tolist()
    assert changed == ["link length l [m]"]


def test_a_section_name_cannot_inject_markup():
    name = "<script>alert(1)</script>"
    text = study_report({name: crosslink.PAPER_SECTIONS["solid_circle"]}, [1], generated=WHEN)
    assert "<script>alert(1)</script>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in text


def test_the_link_is_written_as_a_link():
    url = "http://localhost:8501/explore?T=2.0&payload=5.0"
    text = study_report(None, [2], link=url, generated=WHEN)
    assert f'<a href="{html.escape(url)}">' in text


@pytest.mark.parametrize("link", ["ftp://x", "javascript:alert(1)", "", 3])
def test_a_link_that_is_not_a_web_address_is_refused(link):
    with pytest.raises(crosslink.InvalidParameterError, match=r"link = .* http:// or https://"):
        study_report(None, [1], link=link)


def test_the_command_line_writes_the_same_figures_and_tables(tmp_path, report):
    out = tmp_path / "r.html"
    assert main(["report", "--cases", "1", "--out", str(out)]) == 0
    assert contents(out.read_text()) == contents(report)
    assert "crosslink report --cases 1 --out" in out.read_text()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["report", "--link", "ftp://x"], "--link = 'ftp://x' is invalid"),
        (["report", "--samples", "64"], "--samples = 64 is invalid: must be left out with report"),
        (["report", "--method", "monte-carlo"], "--method = ['monte-carlo'] is invalid"),
        (["report", "--seed", "3"], "--seed = 3 is invalid: must be left out with report"),
        (["report", "--seed", "0"], "--seed = 0 is invalid: must be left out with report"),
        (["report", "--out", "/no/such/folder/r.html"], "Its folder does not exist"),
        (
            ["report", "--design", "examples/two_link_arm.toml", "--link", "x"],
            "--link = 'x' is invalid: must be an http:// or https:// address",
        ),
    ],
)
def test_bad_report_arguments_are_one_line_and_status_2(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert err.count("\n") == 1


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"sections": 3}, "sections = 3 is invalid"),
        ({"how": 3}, "how = 3 is invalid: must be a text"),
        ({"generated": "x"}, "generated = 'x' is invalid: must be None or a datetime"),
    ],
)
def test_a_report_given_the_wrong_thing_says_what_it_wants(kwargs, needle):
    with pytest.raises(crosslink.InvalidParameterError, match=re.escape(needle)):
        study_report(**{"cases": [1], **kwargs})


@pytest.mark.slow
def test_an_arm_design_gets_its_report_from_the_command_line(tmp_path):
    out = tmp_path / "arm.html"
    argv = ["report", "--design", "examples/two_link_arm.toml", "--out", str(out)]
    assert main(argv) == 0
    text = out.read_text()
    figures, tables = contents(text)
    assert len(figures) == 4  # the tip's runs, the close-up, MPD and area bars
    assert len(tables) == 4  # the links, the conventions, the bands, the results
    assert "crosslink report: an arm of 2 links" in text
    design = read_design(html.unescape(re.search(r"<pre>(.*?)</pre>", text, re.DOTALL)[1]))
    assert design.arm is not None  # the file that computes it again


@pytest.mark.slow
def test_an_arm_report_of_the_api_and_of_the_cli_agree(tmp_path):
    from crosslink.designfile import load_design
    from crosslink.report import arm_report

    d = load_design("examples/two_link_arm.toml")
    assert d.arm is not None
    compare = None if d.arm.compare_link is None else d.arm.compare
    api = arm_report(d.arm.arm, d.arm.motion, d.options, d.arm.control, compare,
                     d.arm.compare_link or 1, generated=WHEN)  # fmt: skip
    out = tmp_path / "arm.html"
    assert main(["report", "--design", "examples/two_link_arm.toml", "--out", str(out)]) == 0
    assert contents(out.read_text()) == contents(api)
