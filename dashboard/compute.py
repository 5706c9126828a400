"""Cached wrappers around the core: every argument is a frozen, hashable crosslink object.

Each section is computed on its own, so moving one section's slider recomputes only that
section; revisiting a setting is served from the cache. The caches are bounded.

Cache keys use ``repr`` of the frozen parameter objects: it is exact (floats print so that
they read back bit for bit) and several times cheaper than Streamlit's default hashing,
which showed up in the load benchmark.
"""

from __future__ import annotations

import streamlit as st

import crosslink
from crosslink.figures import bar_figure, end_effector_figure
from crosslink.presets import case_label
from crosslink.propagation import MethodResult, propagate
from crosslink.sections import SECTION_TYPES
from dashboard import style

#: Hash crosslink's frozen parameter objects by their exact repr.
HASH = {cls: repr for cls in (*SECTION_TYPES.values(), crosslink.Case, crosslink.StudyOptions)}


@st.cache_data(max_entries=600, show_spinner=False, hash_funcs=HASH)
def section_result(
    name: str, section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions
) -> crosslink.StudyResult:
    """The worst-case study of one section in one case."""
    return crosslink.run_study({name: section}, {case_label(case): case}, options)


def study(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> crosslink.StudyResult:
    """All sections in one case, assembled from the per-section cache."""
    parts = [section_result(name, s, case, options) for name, s in sections.items()]
    results = tuple(r for part in parts for r in part.results)
    return crosslink.StudyResult(options, results, sum(p.seconds for p in parts))


@st.cache_data(max_entries=64, show_spinner=False, hash_funcs=HASH)
def paper_study(options: crosslink.StudyOptions) -> crosslink.StudyResult:
    """The paper's six sections in its four cases, under the given conventions."""
    return crosslink.run_study(options=options)


@st.cache_data(max_entries=64, show_spinner=False, hash_funcs=HASH)
def history(
    name: str, section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions
) -> crosslink.RunHistory:
    """θ(t) of the nominal motion and of every worst-case run."""
    return crosslink.run_history(section, case, options, n_points=241, name=name)


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def end_effector(
    sections: tuple[tuple[str, crosslink.Section], ...],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    overlay: bool,
    equal_axes: bool,
) -> str:
    """The end-effector figure of Explore as Plotly JSON.

    Building the six subplots costs ~50 ms, so it is cached; as JSON text, because a cached
    ``go.Figure`` costs ~9 ms a rerun to unpickle (validating every object again) and turn
    into JSON, and its JSON is what the browser needs anyway.
    """
    result = study(dict(sections), case, options)
    return style.figure_json(
        end_effector_figure(result.results, overlay=overlay, equal_axes=equal_axes)
    )


@st.cache_data(max_entries=256, show_spinner=False)
def bars(
    names: tuple[str, ...],
    values: tuple[float, ...],
    title: str,
    axis_title: str,
    lower_is_better: bool = True,
    scale: float = 1.0,
) -> str:
    """:func:`crosslink.figures.bar_figure` as Plotly JSON, cached (~5 ms to build)."""
    return style.figure_json(
        bar_figure(names, values, title, axis_title, lower_is_better=lower_is_better, scale=scale)
    )


@st.cache_data(max_entries=128, show_spinner=False, hash_funcs=HASH)
def method_result(
    name: str,
    section: crosslink.Section,
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    method: str,
    samples: int,
    seed: int,
) -> MethodResult:
    """One propagation method for one section and case (seeded, so cacheable)."""
    return propagate(section, case, method, samples, seed, options, name=name,
                     case_name=case_label(case))  # fmt: skip
