"""The designer's questions: Sobol' indices, tolerance allocation, the Pareto front."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..errors import InvalidParameterError
from ..uncertainty import JOINT_ERRORS
from .common import (
    BOTTOM_LEGEND,
    MM,
    NEUTRAL,
    case_label,
    colour_of,
    family_label,
    grid_meta,
    section_label,
    table_with,
)

__all__ = [
    "DESIGN_AXES",
    "LOG_SPAN",
    "SOBOL_TITLES",
    "allocation_figure",
    "pareto_figure",
    "sobol_figure",
]


# -- the designer's questions (crosslink.gsa, crosslink.optimise, crosslink.sweep, ...) ------
#: What each output of :func:`crosslink.gsa.link_sobol` is, for the panels' titles.
SOBOL_TITLES = {
    "distance": "tip's distance from the target |e|",
    "error_x": "tip error along x",
    "error_y": "tip error along y",
    "deflection": "static deflection (sag)",
}


#: Axis title and factor (SI → shown) of each measure of a design.
DESIGN_AXES = {
    "mpd": ("MPD [mm]", MM),
    "deflection": ("static deflection, horizontal [mm]", MM),
    "mass": ("mass [kg]", 1.0),
    "area": ("area [mm²]", MM**2),
    "miss": ("1 − P(|e| ≤ ε) [–]", 1.0),
    "safety_factor": ("safety factor [–]", 1.0),
    "first_frequency": ("first frequency f₁ [Hz]", 1.0),
}


def sobol_figure(study: Any) -> go.Figure:
    """Sobol' first-order and total indices of each output, with their 95 % intervals.

    ``study`` is a :class:`crosslink.gsa.SobolStudy`; one panel per output, one pair of
    bars per parameter. An output that no parameter moves is titled so, with no bars.
    """
    from ..gsa import SobolStudy

    if not isinstance(study, SobolStudy):
        raise InvalidParameterError("study", type(study).__name__,
                                    "a SobolStudy (crosslink.gsa.link_sobol)")  # fmt: skip
    outputs = list(study.indices)
    columns = 2
    rows = -(-len(outputs) // columns)
    titles = []
    for out in outputs:
        s = study.indices[out]
        title = SOBOL_TITLES.get(out, out)
        titles.append(title if s.variance > 0 else f"{title}: constant, no index")
    fig = make_subplots(rows=rows, cols=columns, subplot_titles=titles,
                        horizontal_spacing=0.08, vertical_spacing=0.25)  # fmt: skip
    for k, out in enumerate(outputs):
        s = study.indices[out]
        row, col = divmod(k, columns)
        if not s.variance > 0:
            continue
        bars = (("first-order S₁", s.first, s.first_ci, "#56B4E9"),
                ("total S_T", s.total, s.total_ci, "#D55E00"))  # fmt: skip
        for label, values, ci, colour in bars:
            fig.add_trace(go.Bar(
                x=list(s.names), y=values, name=label, marker={"color": colour},
                error_y={"type": "data", "array": ci, "color": NEUTRAL, "thickness": 1.5},
                legendgroup=label, showlegend=k == 0,
                hovertemplate="%{x}: " + label + " = %{y:.3f} ± %{error_y.array:.3f}"
                              "<extra></extra>",
            ), row=row + 1, col=col + 1)  # fmt: skip
        fig.update_yaxes(title_text="index [–]", rangemode="tozero", row=row + 1, col=col + 1)
    fig.update_layout(
        barmode="group", height=330 * rows + 120, legend=BOTTOM_LEGEND,
        margin={"t": 110, "b": 90},
        title=f"Sobol' indices, {section_label(study.section_name)}, "
              f"case {case_label(study.case_name)} "
              f"(N = {next(iter(study.indices.values())).base_samples:,}; bars: 95 % intervals)",
        meta=grid_meta(len(outputs), columns, row_height=220, gap=130, min_width=320,
                       h_space=0.08),
    )  # fmt: skip
    return fig


#: The allocation's bars go on a logarithmic axis when they span more than this ratio.
LOG_SPAN = 20.0


def allocation_figure(allocation: Any) -> go.Figure:
    """The allocated tolerances beside today's bands (the options' own), per parameter [%].

    ``allocation`` is a :class:`crosslink.allocate.Allocation` or
    :class:`~crosslink.allocate.MpdAllocation`. The axis is logarithmic
    when the bands span more than :data:`LOG_SPAN` (widenings can run over orders of
    magnitude), linear from zero otherwise; each allocated bar is labelled with its factor.
    """
    from ..allocate import Allocation, MpdAllocation

    if not isinstance(allocation, Allocation | MpdAllocation):
        raise InvalidParameterError("allocation", type(allocation).__name__, "an Allocation "
                                    "or MpdAllocation (crosslink.allocate)")  # fmt: skip
    if isinstance(allocation, MpdAllocation):
        requirement = f"worst-case MPD ≤ {allocation.max_mpd * MM:.4g} mm"
    else:
        requirement = f"P(‖e‖ ≤ {allocation.epsilon * MM:g} mm) ≥ {allocation.target:g}"
    # a joint's angle errors are in rad, not fractions of a size: the table has them (arcsec)
    keep = np.array([n.partition(".")[2] not in JOINT_ERRORS for n in allocation.names])
    names = [n for n, k in zip(allocation.names, keep, strict=True) if k]
    reference, tolerances = allocation.reference[keep], allocation.tolerances[keep]
    every = np.concatenate([reference, tolerances])
    log = bool(every.min() > 0 and every.max() / every.min() > LOG_SPAN)
    fig = go.Figure([
        go.Bar(x=names, y=reference * 100, name="today's bands (the settings' own)",
               marker={"color": NEUTRAL},
               hovertemplate="%{x}: ±%{y:.4g} % (today)<extra></extra>"),
        go.Bar(x=names, y=tolerances * 100, name="allocated",
               marker={"color": "#009E73"},
               text=[f"×{w:.3g}" for w in allocation.widening[keep]], textposition="outside",
               # a readable size, not shrunk to the bar's width (a phone's bars are narrow)
               constraintext="none", cliponaxis=False, textfont={"size": 11},
               hovertemplate="%{x}: ±%{y:.4g} % (allocated, %{text})<extra></extra>"),
    ])  # fmt: skip
    fig.update_layout(
        barmode="group", height=420, legend=BOTTOM_LEGEND, margin={"t": 80, "b": 90},
        title=f"Tolerances for {requirement}: {section_label(allocation.section_name)}, case "
              f"{case_label(allocation.case_name)}",
        yaxis={"title": {"text": "half-width ± [% of nominal]" + (", log scale" if log else "")},
               "type": "log" if log else "linear", "rangemode": "tozero",
               # a log axis labels its decades only: the 2s and 5s between crowd a phone
               **({"dtick": 1} if log else {})},
    )  # fmt: skip
    return fig


def pareto_figure(
    frame: pd.DataFrame,
    front: Any,
    x: str = "deflection",
    y: str = "mpd",
    reference: pd.DataFrame | None = None,
) -> go.Figure:
    """Designs of a sweep on two measures, the Pareto front drawn over them.

    ``frame`` is a :func:`crosslink.sweep.sweep_designs` table (one case and level),
    ``front`` a boolean per row (:func:`crosslink.sweep.pareto_front`). Each point's
    ``customdata`` is its row's position in ``frame``, so a selection can name the design.
    ``reference`` (optional) has a ``section`` column and the two measures: the paper's six,
    drawn as diamonds named on hover. The figure has no title: the page above it says what
    it shows, in text that wraps on a phone as a chart's title cannot.
    """
    for name, value in (("x", x), ("y", y)):
        if value not in DESIGN_AXES:
            raise InvalidParameterError(name, value, "one of " + ", ".join(DESIGN_AXES))
    table = table_with("frame", frame, ["family", "design", x, y])
    keep = np.asarray(front, dtype=bool).reshape(-1)
    if len(keep) != len(table):
        raise InvalidParameterError("front", f"{len(keep)} flags for {len(table)} rows",
                                    "one flag per row of the frame")  # fmt: skip
    (x_title, x_scale), (y_title, y_scale) = DESIGN_AXES[x], DESIGN_AXES[y]
    dims = [c for c in table.columns if c.startswith("dim_")]
    text = []
    for row in table[dims].itertuples(index=False):
        text.append(", ".join(f"{c[4:]} = {v * MM:.4g}" for c, v in zip(dims, row, strict=True)
                              if np.isfinite(v)) + " mm")  # fmt: skip
    text_arr = np.array(text, dtype=object)
    fig = go.Figure()
    positions = np.arange(len(table))
    for family in dict.fromkeys(table["family"]):
        mine = (table["family"] == family).to_numpy()
        for on_front in (False, True):
            idx = positions[mine & (keep == on_front)]
            if not len(idx):
                continue
            fig.add_trace(go.Scatter(
                x=table[x].to_numpy()[idx] * x_scale, y=table[y].to_numpy()[idx] * y_scale,
                mode="markers", customdata=idx, text=text_arr[idx],
                name=f"{family_label(family)}{' (front)' if on_front else ''}",
                legendgroup=family, showlegend=on_front or not (mine & keep).any(),
                marker={"color": colour_of(family), "size": 11 if on_front else 6,
                        "opacity": 1.0 if on_front else 0.35,
                        "line": {"width": 1.5 if on_front else 0, "color": NEUTRAL}},
                hovertemplate=f"{family_label(family)} #%{{customdata}}<br>%{{text}}<br>"
                              f"{x_title}: %{{x:.4g}}<br>{y_title}: %{{y:.4g}}<extra></extra>",
            ))  # fmt: skip
    if reference is not None:
        ref = table_with("reference", reference, ["section", x, y])
        fig.add_trace(go.Scatter(
            # named on hover, not in text: at equal mass their labels would print over
            # each other
            x=ref[x] * x_scale, y=ref[y] * y_scale, mode="markers",
            text=[section_label(s) for s in ref["section"]],
            marker={"symbol": "diamond-open", "size": 12, "color": NEUTRAL,
                    "line": {"width": 2}},
            name="the paper's six", hovertemplate="%{text}<br>%{x:.4g}, %{y:.4g}<extra></extra>",
        ))  # fmt: skip
    fig.update_layout(
        xaxis={"title": {"text": x_title}}, yaxis={"title": {"text": y_title}},
        height=520, legend=BOTTOM_LEGEND, margin={"t": 30, "b": 110},
        clickmode="event+select",
    )  # fmt: skip
    return fig
