"""Bar charts: a measure per section, per case, and the inertia sensitivity."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, cast

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from .. import verdict
from ..errors import InvalidParameterError
from .common import NEUTRAL, case_label, colour_of, grid_meta, new_figure, section_label, table_with

__all__ = [
    "RELATIVE_BELOW",
    "bar_figure",
    "case_bars_figure",
    "sensitivity_figure",
]


#: Bars whose values all lie within this fraction of the best are drawn relative to it.
RELATIVE_BELOW = 0.10


def _best(values: np.ndarray, lower_is_better: bool) -> int:
    return int(np.argmin(values) if lower_is_better else np.argmax(values))


def bar_figure(
    names: Sequence[str],
    values: Sequence[float],
    title: str,
    axis_title: str,
    lower_is_better: bool = True,
    scale: float = 1.0,
    mark_best: bool = True,
    kinds: Sequence[str] | None = None,
    relative: bool | None = None,
    areas: Sequence[float] | None = None,
) -> go.Figure:
    """Bars of one measure across sections, the best one outlined and labelled.

    ``areas``: the sections' cross-section areas [m²]. "Best" is then awarded only among
    those of equal area (:func:`crosslink.verdict.equal_area`, the verdict's rule 1); each
    other bar is hatched and labelled with its area beside the common one.

    ``mark_best=False`` for a measure with no better direction (e.g. the sum of inertias
    TI, which the paper only ranks): then no bar is outlined. ``kinds`` are the sections'
    families, which give the colours (default: the names, for the paper's six).

    ``relative``: draw each bar as how much worse than the best it is [%], so differences
    of a fraction of a percent can be read (the MPDs of the paper's six differ by 0.2-3 %,
    which bars from zero cannot show); each bar's label keeps its value, and the title and
    axis say so. Default (None): relative when every value is positive and all lie within
    :data:`RELATIVE_BELOW` of the best.
    """
    names = list(names)
    try:
        vals = np.asarray(values, dtype=float).reshape(-1) * scale
    except (TypeError, ValueError):
        raise InvalidParameterError("values", values, "numbers, one per name") from None
    if len(vals) != len(names) or (kinds is not None and len(kinds) != len(names)):
        raise InvalidParameterError("values", f"{len(vals)} values for {len(names)} names",
                                    "one value (and kind) per name")  # fmt: skip
    if areas is not None and len(areas) != len(names):
        raise InvalidParameterError("areas", f"{len(areas)} areas for {len(names)} names",
                                    "one area per name")  # fmt: skip
    equal = (verdict.equal_area(areas) if areas is not None and len(names)
             else (True,) * len(names))  # fmt: skip
    best = -1
    if len(vals) and mark_best and any(equal):
        among = np.where(equal, vals, np.inf if lower_is_better else -np.inf)
        best = _best(among, lower_is_better)
    if relative is None:
        spread = float(np.max(np.abs(vals - vals[best]))) if best >= 0 else math.inf
        relative = (best >= 0 and len(vals) > 1 and bool(np.all(vals > 0))
                    and spread < RELATIVE_BELOW * vals[best])  # fmt: skip
    elif relative and (best < 0 or not np.all(vals > 0)):
        raise InvalidParameterError("relative", relative, "False unless there is a best bar "
                                    "(mark_best) and every value is positive")  # fmt: skip
    colours = [colour_of(n) for n in (names if kinds is None else kinds)]
    if relative:
        # how much worse than the best [%]; one of unequal area may be better (negative)
        worse = (vals / vals[best] - 1) * 100 * (1 if lower_is_better else -1)
        heights = worse
        labels = [f"{v:.4g}" if i == best else f"{v:.4g}<br>{w:+.2g} %"
                  for i, (v, w) in enumerate(zip(vals, worse, strict=True))]  # fmt: skip
        name = axis_title.split(" [")[0]
        y_title = f"{name}: {'above' if lower_is_better else 'below'} the best [%]"
        title = f"{title} (relative to the best: {np.abs(worse).max():.2g} % apart)"
        hover = "%{x}: %{customdata:.6g}, %{y:.3g} % from the best<extra></extra>"
    else:
        heights, labels = vals, [f"{v:.4g}" for v in vals]
        y_title, hover = axis_title, "%{x}: %{y:.6g}<extra></extra>"
    xs = [section_label(n) for n in names]
    if not all(equal):
        assert areas is not None
        common = verdict.common_area(areas)
        xs = [x if same else f"{x}<br>({a * 1e6:.4g} mm², not {common * 1e6:.4g})"
              for x, same, a in zip(xs, equal, areas, strict=True)]  # fmt: skip
    bar = {
        "type": "bar",
        "x": xs,
        "y": heights,
        "customdata": vals,
        "marker": {
            "color": colours,
            "line": {"width": [4 if i == best else 0 for i in range(len(vals))],
                     "color": NEUTRAL},
            "pattern": {"shape": ["" if same else "/" for same in equal]},
        },
        "text": labels,
        "textposition": "outside",
        "hovertemplate": hover,
    }  # fmt: skip
    layout: dict[str, Any] = {
        "title": {"text": title},
        "yaxis": {"title": {"text": y_title}, "rangemode": "tozero"},
        "height": 380,
        "margin": {"t": 60, "b": 40},
    }
    if best >= 0:
        layout["annotations"] = [{
            "x": xs[best], "y": heights[best],
            "text": "best" if all(equal) else "best of equal area", "showarrow": True,
            "arrowhead": 2, "ay": -40, "yshift": 14 if not relative else 30,
            "arrowcolor": NEUTRAL,
        }]  # fmt: skip
    return new_figure({"data": [bar], "layout": layout})


def case_bars_figure(
    table: pd.DataFrame, measure: str, axis_title: str, scale: float = 1.0, title: str = "",
    relative: bool | None = None,
) -> go.Figure:
    """One panel per case of a measure across sections (each panel its own y scale).

    ``table`` is a study table (``StudyResult.to_dataframe()``) with columns ``section``,
    ``case`` and ``measure``; the best (lowest) section of each case is outlined.

    ``relative``, as in :func:`bar_figure`: each bar drawn as how much above its case's
    lowest it is [%] (labelled so; the lowest labelled with its value, every value on
    hover), so that the paper's 0.2-3 % differences show. Default (None): relative when in
    every case every value is positive and within :data:`RELATIVE_BELOW` of the lowest.
    """
    table_with("table", table, ["section", "case", measure])
    cases = list(dict.fromkeys(table["case"]))
    panels = [cast(pd.DataFrame, table[table["case"] == c])[measure].to_numpy(dtype=float)
              * scale for c in cases]  # fmt: skip
    if relative is None:
        relative = all(len(v) > 1 and bool(np.all(v > 0))
                       and np.max(v) < (1 + RELATIVE_BELOW) * np.min(v)
                       for v in panels)  # fmt: skip
    elif relative and not all(len(v) and bool(np.all(v > 0)) for v in panels):
        raise InvalidParameterError("relative", relative, "False unless every value is "
                                    "positive")  # fmt: skip
    fig = make_subplots(
        rows=1,
        cols=len(cases),
        subplot_titles=[f"case {case_label(c)}" for c in cases],
        horizontal_spacing=0.06,
    )
    name = axis_title.split(" [")[0]
    y_title = f"{name}: above the least [%]" if relative else axis_title
    for k, (c, vals) in enumerate(zip(cases, panels, strict=True)):
        sub = cast(pd.DataFrame, table[table["case"] == c])
        best = _best(vals, True)
        if relative:
            heights = (vals / vals[best] - 1) * 100
            text = [f"{v:.4g}" if i == best else f"+{h:.2g} %" for i, (v, h) in
                    enumerate(zip(vals, heights, strict=True))]  # fmt: skip
            hover = "%{x}: %{customdata:.6g}, +%{y:.3g} %<extra>case " + case_label(c) + "</extra>"
        else:
            heights, text = vals, None
            hover = "%{x}: %{y:.6g}<extra>case " + case_label(c) + "</extra>"
        fig.add_trace(
            go.Bar(
                x=[section_label(n) for n in sub["section"]],
                y=heights,
                customdata=vals,
                text=text,
                textposition="outside" if relative else None,
                cliponaxis=False,
                marker_color=[colour_of(n) for n in sub["section"]],
                marker_line_width=[4 if i == best else 0 for i in range(len(vals))],
                marker_line_color=NEUTRAL,
                showlegend=False,
                name=f"case {case_label(c)}",
                hovertemplate=hover,
            ),
            row=1,
            col=k + 1,
        )
        fig.update_yaxes(
            rangemode="tozero", row=1, col=k + 1, title_text=y_title if k == 0 else None
        )
    fig.update_xaxes(tickangle=-45)
    if relative:
        title = (title or f"{axis_title} per section (outlined: lowest)") + (
            ", as % above each case's least")
    fig.update_layout(
        title=title or f"{axis_title} per section (outlined: lowest)",
        height=420,
        margin={"t": 90, "b": 20},
        meta=grid_meta(len(cases), len(cases), row_height=210, gap=190, min_width=230),
    )
    return fig


def sensitivity_figure(table: pd.DataFrame) -> go.Figure:
    """Grouped bars of the normalised sensitivities c_i, one group per section."""
    table_with("table", table, ["section", "L"])
    coeffs = [c for c in table.columns if c.startswith("c_")]
    fig = go.Figure()
    for c in coeffs:
        fig.add_trace(
            go.Bar(
                x=[section_label(s) for s in table["section"]],
                y=table[c],
                name=c[2:],
                hovertemplate="%{x}: " + c + " = %{y:.5g}<extra></extra>",
            )
        )
    fig.add_trace(
        go.Scatter(
            x=[section_label(s) for s in table["section"]],
            y=table["L"],
            name="L",
            mode="markers",
            marker={"symbol": "diamond", "size": 12, "color": NEUTRAL},
        )
    )
    fig.update_layout(
        barmode="group",
        title="Normalised sensitivities c_i = a_i ∂K/∂a_i and L",
        yaxis_title="c_i, L [kg·m² + kg, as K]",
        height=420,
    )
    return fig
