"""The quickstart's words hold: docs/examples/plot_quickstart.py against the code.

The example itself runs in the documentation build (``scripts/test.sh`` builds the site
with warnings as errors and ``abort_on_example_error``), which is where the numbers on its
page come from; it runs ``crosslink answer`` and :func:`crosslink.answer.answer` in full,
too long for the fast lane. These tests hold what its text says without printing it: the
commands it runs parse, the dashboard address it gives opens the design file's study, the
verdict chooses as the text says, the allowance at 2 mm takes no grade and at 20 mm does,
and the dashboard's labels it names exist.
"""

import ast
import dataclasses
import re
import urllib.parse
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink.allocate import allocate
from crosslink.cli import build_parser
from crosslink.designfile import load_design
from crosslink.drawing import coarsest_grade
from crosslink.model import UncertainArm
from crosslink.verdict import candidates_of_study, verdict

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "docs" / "examples" / "plot_quickstart.py"
DESIGN = ROOT / "examples" / "drawing.toml"


@pytest.fixture(scope="module")
def text() -> str:
    return EXAMPLE.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def design():
    return load_design(DESIGN)


@pytest.fixture(scope="module")
def study(design):
    return crosslink.run_study(design.sections, design.cases, design.options)


def commands(source: str) -> list[list[str]]:
    """The arguments of every ``crosslink_command(...)`` call in the example."""
    calls = [node for node in ast.walk(ast.parse(source)) if isinstance(node, ast.Call)]
    return [[ast.literal_eval(a) for a in node.args] for node in calls
            if getattr(node.func, "id", "") == "crosslink_command"]  # fmt: skip


def test_the_quickstarts_commands_are_the_clis(text):
    found = commands(text)
    assert [c[0] for c in found] == ["study", "answer"]
    for args in found:
        parsed = build_parser().parse_args(args)
        assert parsed.design == "examples/drawing.toml"
        assert (ROOT / parsed.design).is_file()
    answer = build_parser().parse_args(found[1])
    assert answer.epsilon == 0.002
    assert answer.samples & (answer.samples - 1) == 0  # a power of two, as Sobol' needs


def test_the_quickstarts_address_opens_the_design_files_study(text, design, study):
    from dashboard import params as P
    from dashboard.sidebar import build

    [url] = re.findall(r"http://localhost:8501/explore\?\S+", text)
    raw = urllib.parse.parse_qs(urllib.parse.urlsplit(url).query, keep_blank_values=True)
    values, notes, _ = P.settings_from_url(raw)  # as Streamlit reads a query string
    assert notes == []
    inputs, _ = build(values)
    assert not inputs.errors
    [(case_name, case)] = design.cases.items()
    assert dataclasses.replace(inputs.case, name=case_name) == case
    # the dashboard stops a batch sooner (the server's limit); nothing else differs
    solver = dataclasses.replace(inputs.options.solver, time_limit=design.options.solver.time_limit)
    assert dataclasses.replace(inputs.options, solver=solver) == design.options
    assert inputs.sections == design.sections
    ours = crosslink.run_study(inputs.sections, {case_name: inputs.case}, inputs.options)
    pd.testing.assert_frame_equal(ours.to_dataframe(), study.to_dataframe())
    assert (verdict(candidates_of_study(ours.results)).text
            == verdict(candidates_of_study(study.results)).text)  # fmt: skip


def test_the_verdict_chooses_by_stiffness_as_the_text_says(study):
    found = verdict(candidates_of_study(study.results))
    mpd = {r.section_name: r.measures.mpd for r in study.results}
    spread = {r.section_name: r.measures.semi_major for r in study.results}
    assert found.chosen == "hollow_circle"
    assert found.chosen != min(mpd, key=mpd.get)  # not the least MPD
    assert len(found.tied) == 4  # "four sections' MPDs differ by less than 1 % of a spread"
    assert 0.01 < min(spread.values()) < 0.1  # "a spread of tens of millimetres"
    assert max(mpd.values()) - min(mpd.values()) < 1e-3  # "by a millimetre at most"


def test_the_allowance_takes_no_grade_at_2_mm_and_grades_at_20_mm(design, study):
    chosen = verdict(candidates_of_study(study.results)).chosen
    [(case_name, case)] = design.cases.items()
    arm = UncertainArm.link(design.sections[chosen], case, design.options, chosen, case_name)
    a = allocate(arm, 0.002, samples=1000)  # the bands are the linear model's
    drawn = a.drawn()
    assert not drawn["it_grade"].any()  # "finer than IT5, so no size takes a grade"
    sizes = drawn[a.sizes]
    # the allowed bands scale with ε (the linear model's P depends on t / ε only)
    at_20 = [coarsest_grade(x, 10 * allowed) for x, allowed in
             zip(sizes["nominal"], sizes["allowed"], strict=True) if x <= 0.5]  # fmt: skip
    assert all(g is not None for g in at_20)
    # the figure: the joint's errors widen most, the parameters that drive the miss tighten
    joints = np.array([n.startswith("joint") for n in a.names])
    assert a.widening[joints].min() > a.widening[~joints].max()
    assert (a.widening[[a.names.index(n) for n in ("r", "t", "torque_error")]] < 1).all()


def test_the_dashboard_labels_the_quickstart_names_exist(text):
    from dashboard import design, sidebar
    from dashboard import params as P

    flat = " ".join(line.lstrip("# ") for line in text.splitlines())
    source = (ROOT / "dashboard" / "sidebar.py").read_text(encoding="utf-8")
    for label in ("Case: motion, payload, gravity", "Conventions the paper leaves open"):
        assert label in source and label in flat
    assert sidebar.TOLERANCES_LABEL in flat
    drawing = "Bands as on the drawing"
    assert P.DRAWING.label.startswith(drawing) and drawing in flat
    assert "How loose" in P.DESIGN_TAB.options and "question=How+loose" in flat
    assert design.ANSWER_SOBOL == 512 and "N = 512" in flat
    page = (ROOT / "dashboard" / "design.py").read_text(encoding="utf-8")
    for label in ("Rank them too", "Allocate the tolerances", "Download the whole answer (CSV)"):
        assert label in page and label in flat
