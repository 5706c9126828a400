"""Cached wrappers around the core: every argument is a frozen, hashable crosslink object.

The computations run in the server's worker processes (:mod:`dashboard.workers`), so that
sessions do not wait for each other's scripts and every core is used; the caches live here,
in the server process, shared by all sessions and bounded.

A page's sections are integrated in one batch, exactly as ``crosslink study`` does for one
case: the numbers on screen are the command line's, bit for bit, and six sections cost
little more than one (the solver's per-step overhead dominates below a few hundred runs).

Cache keys use ``repr`` of the frozen parameter objects: it is exact (floats print so that
they read back bit for bit) and several times cheaper than Streamlit's default hashing,
which showed up in the load benchmark.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pandas as pd
import streamlit as st

import crosslink
from crosslink import multilink
from crosslink.presets import case_label
from crosslink.propagation import MethodResult
from crosslink.report import results_table as report_results_table
from crosslink.sections import SECTION_TYPES
from dashboard import arms, charts, workers

#: Hash crosslink's frozen parameter objects by their exact repr.
HASH: dict[str | type[Any], Callable[[Any], Any]] = {  # as st.cache_data's hash_funcs
    cls: repr for cls in (*SECTION_TYPES.values(), crosslink.Case, crosslink.StudyOptions,
                          arms.ArmInputs)}  # fmt: skip


@st.cache_data(max_entries=600, show_spinner=False, hash_funcs=HASH)
def _study(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> crosslink.StudyResult:
    return workers.run(crosslink.run_study, dict(sections), {case_label(case): case}, options)


def study(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> crosslink.StudyResult:
    """The worst-case study of these sections in one case, in one batch."""
    return _study(tuple(sections.items()), case, options)


@st.cache_data(max_entries=600, show_spinner=False, hash_funcs=HASH)
def _results_table(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> pd.DataFrame:
    return report_results_table(_study(sections, case, options))


def results_table(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> pd.DataFrame:
    """:func:`crosslink.report.results_table` of :func:`study`, once per settings.

    In a lecture's profile the table's pandas work was a tenth of the server's time.
    """
    return _results_table(tuple(sections.items()), case, options)


@st.cache_data(max_entries=256, show_spinner=False, hash_funcs=HASH)
def _study_cost(
    sections: tuple[tuple[str, crosslink.Section], ...] | None,
    case: crosslink.Case | None,
    options: crosslink.StudyOptions,
) -> crosslink.cost.Cost:
    return crosslink.cost.study_cost(None if sections is None else dict(sections),
                                     None if case is None else [case], options)  # fmt: skip


def study_cost(
    sections: dict[str, crosslink.Section] | None,
    case: crosslink.Case | None,
    options: crosslink.StudyOptions,
) -> crosslink.cost.Cost:
    """:func:`crosslink.cost.study_cost` of these sections in this case (None: the paper's
    six, its four cases), once per settings: every rerun's admission and the report button
    ask it, and the paper's part does not change while the sliders move.
    """  # noqa: D205
    return _study_cost(None if sections is None else tuple(sections.items()), case, options)


def report_cost(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> crosslink.cost.Cost:
    """:func:`crosslink.cost.report_cost` of one case: its study and the paper's, each cached."""
    return study_cost(sections, case, options) + study_cost(None, None, options)


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def _sensitivity_table(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> pd.DataFrame:
    return crosslink.sensitivity_table(dict(sections), [case], options)


def sensitivity_table(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> pd.DataFrame:
    """:func:`crosslink.sensitivity_table` (no integration: milliseconds, in this thread)."""
    return _sensitivity_table(tuple(sections.items()), case, options)


@st.cache_data(max_entries=64, show_spinner=False, hash_funcs=HASH)
def paper_study(options: crosslink.StudyOptions) -> crosslink.StudyResult:
    """The paper's six sections in its four cases, under the given conventions."""
    return workers.run(crosslink.run_study, None, None, options)


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def explore_charts(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    overlay: bool,
    equal_axes: bool,
) -> tuple[str, str, str, str]:
    """Explore's end-effector figure, its MPP close-up and its MPD and area bars (JSON).

    Built in a worker (:func:`dashboard.charts.explore_charts`, ~90 ms of plotly.py that
    would otherwise hold the server's interpreter lock); as JSON text, because a cached
    ``go.Figure`` costs ~9 ms a rerun to unpickle and turn into JSON, and its JSON is what
    the browser needs anyway.
    """
    result = study(dict(sections), case, options)
    return workers.run(charts.explore_charts, result, overlay, equal_axes)


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def stiffness_charts(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    pose: str,
    exaggeration: float | None,
) -> tuple[tuple[str, ...], str | None]:
    """The stiffness view's bars and deflected shapes, as Plotly JSON (worker-built)."""
    result = study(dict(sections), case, options)
    return workers.run(charts.stiffness_charts, result, pose, exaggeration)


@st.cache_data(max_entries=64, show_spinner=False, hash_funcs=HASH)
def motion_charts(
    name: str, section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions,
    exaggeration: float = 1.0,
) -> tuple[str, str]:  # fmt: skip
    """Motion's θ(t) and torque figure and its animation, as Plotly JSON (worker-built)."""
    return workers.run(charts.motion_charts, section, case, options, name, exaggeration)


@st.cache_data(max_entries=256, show_spinner=False)
def bars(
    names: tuple[str, ...],
    values: tuple[float, ...],
    title: str,
    axis_title: str,
    lower_is_better: bool = True,
    scale: float = 1.0,
    mark_best: bool = True,
    kinds: tuple[str, ...] | None = None,
) -> str:
    """:func:`crosslink.figures.bar_figure` as Plotly JSON, cached, built in a worker."""
    return workers.run(charts.bars_chart, names, values, title, axis_title,
                       lower_is_better=lower_is_better, scale=scale,
                       mark_best=mark_best, kinds=kinds)  # fmt: skip


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def method_result(
    arm: arms.ArmInputs | None,
    name: str,
    section: crosslink.Section,
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    method: str,
    samples: int,
    seed: int,
) -> MethodResult:
    """One propagation method for the sidebar's arm with section ``name`` on link 1 (the
    paper's arm when ``arm`` is None), seeded, so cacheable.
    """  # noqa: D205
    return workers.run(arms.propagate, arm, name, section, case, options, method, samples, seed)


# -- an arm of several links, or under feedback (:mod:`dashboard.arms`) ------------------
@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def _arm_study(
    arm: arms.ArmInputs,
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> dict[str, multilink.ArmResult]:
    return workers.run(arms.compare, arm, dict(sections), case, options)


@st.cache_data(max_entries=256, show_spinner=False, hash_funcs=HASH)
def arm_probe(
    arm: arms.ArmInputs, section: crosslink.Section, case: crosslink.Case,
    options: crosslink.StudyOptions, limit: float,
) -> int | None:  # fmt: skip
    """:func:`dashboard.arms.probe`, in a worker, once per settings."""
    return workers.run(arms.probe, arm, section, case, options, limit)


def arm_study(
    arm: arms.ArmInputs,
    sections: dict[str, crosslink.Section],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> dict[str, multilink.ArmResult]:
    """The arm with each section on link 1, the others fixed (section name → result)."""
    return _arm_study(arm, tuple(sections.items()), case, options)


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def arm_explore_charts(
    arm: arms.ArmInputs,
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    overlay: bool,
    equal_axes: bool,
) -> tuple[str, str, str, str]:
    """:func:`explore_charts` of the arm's comparison (JSON, built in a worker)."""
    results = arm_study(arm, dict(sections), case, options)
    return workers.run(charts.tip_charts, list(results.values()), overlay, equal_axes)


@st.cache_data(max_entries=64, show_spinner=False, hash_funcs=HASH)
def arm_motion_charts(
    arm: arms.ArmInputs, section: crosslink.Section, case: crosslink.Case,
    options: crosslink.StudyOptions, exaggeration: float = 1.0,
) -> tuple[str, str]:  # fmt: skip
    """Motion's charts for the arm with ``section`` on link 1 (JSON, worker-built)."""
    return workers.run(charts.arm_motion_charts, arm, section, case, options, exaggeration)

