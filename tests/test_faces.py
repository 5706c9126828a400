"""Every face starts from the core's defaults (issue 21, item 4: "one test per face that its
defaults equal the core's"): the command line, the design file, the dashboard.

The command line and the design file restate no default of their own; the dashboard differs
in one stated place, the solver's time limit (the shared server's, params.TIME_LIMIT).
"""

from __future__ import annotations

import dataclasses

import crosslink
from crosslink import cli
from crosslink.designfile import read_design
from dashboard import params as P
from dashboard.sidebar import build

CORE = crosslink.StudyOptions()


def _differences(options: crosslink.StudyOptions) -> dict[str, tuple[object, object]]:
    return {f.name: (getattr(options, f.name), getattr(CORE, f.name))
            for f in dataclasses.fields(CORE) if getattr(options, f.name) != getattr(CORE, f.name)}


def test_the_command_line_s_defaults_are_the_core_s():
    args = cli.build_parser().parse_args(["study"])
    assert _differences(cli._study_options(args)) == {}
    assert cli._sections(args) == dict(crosslink.PAPER_SECTIONS)
    assert list(cli._cases(args).values()) == list(crosslink.PAPER_CASES.values())


def test_a_design_file_s_defaults_are_the_core_s():
    design = read_design("paper_sections = true\ncases = [1, 2, 3, 4]\n", "defaults.toml")
    assert _differences(design.options) == {}
    assert design.sections == dict(crosslink.PAPER_SECTIONS)
    assert list(design.cases.values()) == list(crosslink.PAPER_CASES.values())


def test_the_dashboard_s_defaults_are_the_core_s_but_its_time_limit():
    values, _, _ = P.settings_from_url({})
    inputs, _ = build(values)
    assert inputs.options is not None
    assert _differences(inputs.options) == {"solver": (
        dataclasses.replace(CORE.solver, time_limit=P.TIME_LIMIT), CORE.solver)}
    assert inputs.sections == dict(crosslink.PAPER_SECTIONS)
    assert inputs.case == crosslink.PAPER_CASES[1] and inputs.arm is None
