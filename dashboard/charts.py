"""The dashboard's charts as Plotly JSON, built where the computation runs.

Building a Plotly figure is slow in Python (plotly.py validates every property: ~50 ms for
Explore's six panels, ~20 ms a bar chart), and in the server process it holds the
interpreter lock every session's script needs. So the charts are built by the functions
here, which run in the worker processes (:mod:`dashboard.workers`) next to the study, and
the server receives the JSON text the browser draws. No Streamlit here: a worker does not
import it.
"""

from __future__ import annotations

from typing import Any, cast

import plotly.graph_objects as go

import crosslink
from crosslink import multilink
from crosslink.figures import (
    arm_animation,
    arm_motion_figure,
    bar_figure,
    deflection_figure,
    end_effector_figure,
    motion_figure,
    mpp_figure,
    planar_arm_animation,
    unvalidated,
)

__all__ = [
    "BEAM_BARS",
    "TEMPLATE",
    "arm_motion_charts",
    "explore_charts",
    "figure_json",
    "motion_charts",
    "stiffness_charts",
    "tip_charts",
]

#: Transparent backgrounds, grid lines that read on both themes, the app's font size. It
#: replaces plotly.py's default template, so what that one gave and we want is set here.
TEMPLATE = go.layout.Template(
    layout={
        "paper_bgcolor": "rgba(0,0,0,0)",
        "plot_bgcolor": "rgba(0,0,0,0)",
        "font": {"size": 13},
        "hovermode": "closest",
        "modebar": {"bgcolor": "rgba(0,0,0,0)", "color": "rgba(127,127,127,0.7)",
                    "activecolor": "rgba(127,127,127,1)"},
        # automargin (as in plotly.py's own template): room for long or rotated tick labels.
        "xaxis": {"gridcolor": "rgba(127,127,127,0.25)", "zerolinecolor": "rgba(127,127,127,0.6)",
                  "linecolor": "rgba(127,127,127,0.6)", "automargin": True},
        "yaxis": {"gridcolor": "rgba(127,127,127,0.25)", "zerolinecolor": "rgba(127,127,127,0.6)",
                  "linecolor": "rgba(127,127,127,0.6)", "automargin": True},
    }
)  # fmt: skip


def figure_json(figure: go.Figure) -> str:
    """``figure`` with crosslink's template, as the Plotly JSON the browser draws."""
    figure.layout.template = TEMPLATE
    return cast(str, figure.to_json())  # a str without a file to write


def explore_charts(
    result: crosslink.StudyResult, overlay: bool, equal_axes: bool
) -> tuple[str, str, str, str]:
    """Explore's end-effector panels, its MPP close-up and its MPD and area bars (JSON)."""
    return tip_charts(result.results, overlay, equal_axes)


def tip_charts(results: Any, overlay: bool, equal_axes: bool) -> tuple[str, str, str, str]:
    """:func:`explore_charts` of any tip results (one link's CaseResults or ArmResults)."""
    results = list(results)
    names = tuple(r.section_name for r in results)
    kinds = tuple(r.section.kind for r in results)
    mpd = tuple(r.measures.mpd for r in results)
    area = tuple(r.measures.area for r in results)
    sizes = tuple(r.section.properties.area for r in results)  # best among equal area only
    return (
        figure_json(end_effector_figure(results, overlay=overlay, equal_axes=equal_axes)),
        figure_json(mpp_figure(results)),
        figure_json(bar_figure(names, mpd, "Most Probable Distance", "MPD [mm]", scale=1e3,
                               kinds=kinds, areas=sizes)),
        figure_json(bar_figure(names, area, "Performance-ellipse area", "area [mm²]", scale=1e6,
                               kinds=kinds, areas=sizes)),
    )  # fmt: skip


#: The stiffness view's bars: (attribute of BeamMeasures or EllipseMeasures, title, axis
#: title, scale to display units, lower is better).
BEAM_BARS = (
    ("worst_static_deflection", "Static tip deflection, arm horizontal (lower: stiffer)",
     "deflection [mm]", 1e3, True),
    ("safety_factor", "Safety factor to yield (higher: stronger)", "yield / peak stress [–]",
     1.0, False),
    ("first_frequency", "First natural frequency (higher: stiffer)", "f₁ [Hz]", 1.0, False),
    ("mass", "Link mass (lower: lighter)", "mass [kg]", 1.0, True),
    ("mpd", "Most Probable Distance (rigid-body accuracy)", "MPD [mm]", 1e3, True),
    ("area", "Performance-ellipse area (rigid-body precision)", "area [mm²]", 1e6, True),
)  # fmt: skip


def stiffness_charts(
    result: crosslink.StudyResult, pose: str, exaggeration: float | None
) -> tuple[tuple[str, ...], str | None]:
    """The stiffness view's bars (:data:`BEAM_BARS`) and its deflected shapes, as JSON.

    The deflection figure is None where no link deflects statically (no gravity).
    """
    names = tuple(r.section_name for r in result.results)
    kinds = tuple(r.section.kind for r in result.results)
    sizes = tuple(r.section.properties.area for r in result.results)
    bars = []
    with unvalidated():
        for attr, title, axis, scale, lower in BEAM_BARS:
            values = [getattr(r.beam if hasattr(r.beam, attr) else r.measures, attr)
                      for r in result.results]  # fmt: skip
            bars.append(figure_json(bar_figure(names, values, title, axis, lower_is_better=lower,
                                               scale=scale, kinds=kinds,
                                               areas=sizes)))  # fmt: skip
    try:
        shape = figure_json(deflection_figure(result.results, result.options.link_length, pose,
                                              exaggeration))  # fmt: skip
    except crosslink.InvalidParameterError:
        shape = None
    return tuple(bars), shape


def motion_charts(
    section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions, name: str,
    exaggeration: float = 1.0,
) -> tuple[str, str]:  # fmt: skip
    """Motion's time histories and its animation, as Plotly JSON (computed here too)."""
    history = crosslink.run_history(section, case, options, n_points=241, name=name)
    return (figure_json(motion_figure(history)),
            figure_json(arm_animation(history, exaggeration=exaggeration)))  # fmt: skip


def arm_motion_charts(
    arm: Any, section: crosslink.Section, case: crosslink.Case,
    options: crosslink.StudyOptions, exaggeration: float = 1.0,
) -> tuple[str, str]:  # fmt: skip
    """Motion's charts for an arm (:class:`dashboard.arms.ArmInputs`) with ``section`` on
    link 1: each joint's angle and the torques, and the animation of all its links.
    """  # noqa: D205
    history = multilink.arm_history(arm.arm(section, case, options), arm.motion(case), options,
                                    arm.control, n_points=241)  # fmt: skip
    return (figure_json(arm_motion_figure(history)),
            figure_json(planar_arm_animation(history, exaggeration=exaggeration)))  # fmt: skip


def bars_chart(*args: Any, **kwargs: Any) -> str:
    """:func:`crosslink.figures.bar_figure` as Plotly JSON (unvalidated, as above)."""
    with unvalidated():
        return figure_json(bar_figure(*args, **kwargs))
