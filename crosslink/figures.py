"""Plotly figure builders for the dashboard and for notebooks.

The core computes in SI; these builders convert to the units people read -- millimetres,
degrees -- and say so in every axis title. They import Plotly (the ``app`` extra) but not
Streamlit, so a notebook can use them as they are.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
from collections.abc import Iterator, Mapping, Sequence
from typing import Any, cast

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from . import plain, verdict
from .beam import deflection_curve
from .errors import InvalidParameterError
from .metrics import ellipse_outline
from .multilink import ArmHistory, ArmMethodResult, ArmResult
from .planar import tip_position as planar_tip
from .sections import SECTION_TYPES, Section
from .study import CaseResult, RunHistory
from .uncertainty import JOINT_ERRORS

__all__ = [
    "COLOURS",
    "DESIGN_AXES",
    "SOBOL_TITLES",
    "allocation_figure",
    "arm_animation",
    "arm_motion_figure",
    "bar_figure",
    "case_bars_figure",
    "convergence_figure",
    "deflection_figure",
    "end_effector_figure",
    "methods_figure",
    "motion_figure",
    "mpp_figure",
    "pareto_figure",
    "planar_arm_animation",
    "sections_figure",
    "sensitivity_figure",
    "sobol_figure",
    "unvalidated",
]

MM = 1e3
#: A horizontal legend at the bottom of the figure, below the x-axis titles (placed in the
#: figure's own frame, not the plot's, so it cannot print over them).
BOTTOM_LEGEND = {"orientation": "h", "yref": "container", "y": 0.0, "yanchor": "bottom",
                 "x": 0.0, "xanchor": "left"}  # fmt: skip


def grid_meta(n: int, columns: int, row_height: int, gap: int, min_width: int = 300,
              h_space: float = 0.06) -> dict[str, Any]:  # fmt: skip
    """``layout.meta`` that lets the dashboard re-grid small multiples to their column.

    The dashboard's chart (``dashboard/livechart.py``) gives the figure as many columns as
    fit at ``min_width`` px each (at most ``columns``), rows of ``row_height`` px of plot
    with ``gap`` px between them, and re-places the first ``n`` annotations (the panels'
    titles) on their panels. Elsewhere (a notebook) the figure is drawn as built.
    """
    return {"grid": {"n": n, "columns": columns, "row_height": row_height, "gap": gap,
                     "min_width": min_width, "h_space": h_space}}  # fmt: skip


#: One colour per section kind (colour-blind-safe Okabe-Ito palette).
COLOURS = {
    # Okabe-Ito's blue #0072B2 made lighter: 3.6:1 on the dark theme's #0E1117 was too dim
    # for the lines drawn in it (issue 13); #1F7FD0 reads at 4.2:1 on white, 4.5:1 on dark
    "solid_circle": "#1F7FD0",
    "hollow_circle": "#56B4E9",
    "solid_rectangle": "#D55E00",
    "hollow_rectangle": "#E69F00",
    "solid_trapezoid": "#009E73",
    "hollow_trapezoid": "#CC79A7",
    # the library's families (Paul Tol's "muted" colours that read on light and dark)
    "i_beam": "#AA4499",
    "channel": "#999933",
    "tee": "#CC6677",
    "angle": "#44AA99",
    "rectangular_tube": "#DDCC77",
    "polygon": "#88CCEE",
}
BEST = "#F0E442"
#: Outlines and markers that must read on a light and on a dark background.
NEUTRAL = "#7F7F7F"


#: Whether figures built here are validated by plotly.py (see :func:`unvalidated`).
_VALIDATE: contextvars.ContextVar[bool] = contextvars.ContextVar("validate", default=True)


@contextlib.contextmanager
def unvalidated() -> Iterator[None]:
    """Build figures without plotly.py's property validation, inside this block.

    It applies to :func:`end_effector_figure` and :func:`bar_figure`, where validation is
    most of the cost (~20 of 30 ms for six panels). Their figures and JSON are the same (a
    test compares them); what is lost is only the check of our own, tested, code. The
    dashboard's workers use it.
    """
    token = _VALIDATE.set(False)
    try:
        yield
    finally:
        _VALIDATE.reset(token)


def _figure(spec: dict[str, Any]) -> go.Figure:
    return go.Figure(spec, _validate=_VALIDATE.get())


def _colour(name: str, section: Section | None = None) -> str:
    kind = section.kind if section is not None else name
    return COLOURS.get(kind, COLOURS.get(name, "#7F7F7F"))


#: Results with a tip's runs and measures: a one-link study's, or an arm's.
TIP_RESULTS = (CaseResult, ArmResult)
_TIP_WANTED = "a sequence of CaseResult or ArmResult objects"


def _sequence_of(name: str, value: Any, kind: type | tuple[type, ...], what: str) -> list[Any]:
    """``value`` as a non-empty list of ``kind``; InvalidParameterError saying what is wanted.

    Figure builders are called from notebooks with whatever is at hand: a StudyResult where
    its ``results`` belong, a section where a mapping of them does.
    """
    hint = ""
    if hasattr(value, "results") and kind in (CaseResult, TIP_RESULTS):
        hint = "Pass result.results (the CaseResult objects of a StudyResult)."
    elif isinstance(value, Mapping) and kind is TIP_RESULTS:
        hint = "Pass list(results.values()) (the ArmResult objects of compare_link_sections)."
    shown = f"a {type(value).__name__}"  # not its repr: a StudyResult's runs fill a screen
    if isinstance(value, str | bytes | Mapping) or not isinstance(value, Sequence | tuple):
        raise InvalidParameterError(name, shown, what, hint)
    items = list(value)
    if not items:
        raise InvalidParameterError(name, f"an empty {type(value).__name__}", what)
    wrong = next((v for v in items if not isinstance(v, kind)), None)
    if wrong is not None:
        raise InvalidParameterError(name, f"{shown} holding a {type(wrong).__name__}", what)
    return items


def _table_with(name: str, table: Any, columns: Sequence[str]) -> pd.DataFrame:
    """``table`` if it is a DataFrame with ``columns``; else InvalidParameterError."""
    if not isinstance(table, pd.DataFrame):
        raise InvalidParameterError(name, type(table).__name__, "a pandas DataFrame with "
                                    "columns " + ", ".join(columns))  # fmt: skip
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InvalidParameterError(name, f"a table without {', '.join(missing)}",
                                    "a table with columns " + ", ".join(columns))  # fmt: skip
    return table


def _winding(ring: np.ndarray) -> float:
    """Twice the signed area of a ring (> 0 counter-clockwise)."""
    w, v = ring[:, 0], ring[:, 1]
    return float(np.sum(w * np.roll(v, -1) - np.roll(w, -1) * v))


def _label(name: str) -> str:
    """A section's name as Plotly draws it: spaced out, its markup shown as typed."""
    return plain.markup(name.replace("_", " "))


def _case(name: object) -> str:
    """A case's name as Plotly draws it (a design file's ``[[case]] name`` is the user's)."""
    return plain.markup(name)


def _family_label(family: str) -> str:
    """A family's own label ("I-beam"), or its name spaced out if it is not registered."""
    kind = SECTION_TYPES.get(family)
    return kind.label if kind is not None else _label(family)


def sections_figure(sections: Mapping[str, Section], columns: int = 3) -> go.Figure:
    """The sections drawn to one scale [mm], each titled with its dimensions and area."""
    if (
        not isinstance(sections, Mapping)
        or not sections
        or not all(isinstance(v, Section) for v in sections.values())
    ):
        raise InvalidParameterError("sections", sections, "a non-empty mapping of names to "
                                    "Sections, e.g. crosslink.PAPER_SECTIONS")  # fmt: skip
    names = list(sections)
    rows = -(-len(names) // columns)
    titles = []
    for name in names:
        s = sections[name]
        dims = ", ".join(f"{k} = {v * MM:.3g}" for k, v in s.dimensions.items())
        titles.append(f"{_label(name)}<br><sub>{dims} mm</sub><br>"
                      f"<sub>A = {s.area * MM**2:.1f} mm²</sub>")  # fmt: skip
    fig = make_subplots(
        rows=rows,
        cols=columns,
        subplot_titles=titles,
        horizontal_spacing=0.05,
        vertical_spacing=0.22,
    )
    extent = 0.0
    for k, name in enumerate(names):
        outer, holes = sections[name].boundary()
        centre = (sections[name].centroid_width, sections[name].properties.centroid)
        row, col = divmod(k, columns)
        # One path: the outline, then each hole wound the other way round, so that the
        # fill (SVG's nonzero rule) leaves the holes open and the page shows through them,
        # in the dark theme too (they were painted white).
        parts = [outer if _winding(outer) > 0 else outer[::-1]]
        parts += [h if _winding(h) < 0 else h[::-1] for h in holes]
        gap = np.array([[np.nan, np.nan]])
        pts = np.vstack([np.vstack([(np.vstack([r, r[:1]]) - centre) * MM, gap])
                         for r in parts])[:-1]  # fmt: skip
        extent = max(extent, float(np.nanmax(np.abs(pts))))
        fig.add_trace(
            go.Scatter(
                x=pts[:, 0],
                y=pts[:, 1],
                fill="toself",
                fillcolor=_colour(name, sections[name]),
                line={"color": NEUTRAL, "width": 1},
                mode="lines",
                hoverinfo="skip",
                showlegend=False,
            ),
            row=row + 1,
            col=col + 1,
        )
        fig.add_trace(
            go.Scatter(
                x=[0],
                y=[0],
                mode="markers",
                marker={"symbol": "cross", "color": NEUTRAL},
                name="centroid",
                showlegend=k == 0,
                hovertemplate="centroid",
            ),
            row=row + 1,
            col=col + 1,
        )
    lim = extent * 1.1
    for k in range(len(names)):
        row, col = divmod(k, columns)
        fig.update_xaxes(
            range=[-lim, lim], title_text="width [mm]", row=row + 1, col=col + 1, constrain="domain"
        )
        fig.update_yaxes(
            range=[-lim, lim],
            title_text="height [mm]",
            row=row + 1,
            col=col + 1,
            scaleanchor=f"x{k + 1 if k else ''}",
            scaleratio=1,
        )
    fig.update_layout(
        height=380 * rows,
        margin={"t": 160, "b": 60},
        title="The cross sections, to scale (centroid at the origin)",
        meta=grid_meta(len(names), columns, row_height=240, gap=140, min_width=260),
    )
    return fig


#: The share of a panel's data span left free on each side of the end-point panels [–].
PANEL_MARGIN = 0.08
#: The gap [px] between an animation's plot area and its time slider: room for the x axis's
#: tick labels and title (Plotly's default of 20 px put the slider over "x [m]").
SLIDER_BELOW_TITLE = 64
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
    colours = [_colour(n) for n in (names if kinds is None else kinds)]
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
    xs = [_label(n) for n in names]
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
    return _figure({"data": [bar], "layout": layout})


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
    _table_with("table", table, ["section", "case", measure])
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
        subplot_titles=[f"case {_case(c)}" for c in cases],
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
            hover = "%{x}: %{customdata:.6g}, +%{y:.3g} %<extra>case " + _case(c) + "</extra>"
        else:
            heights, text = vals, None
            hover = "%{x}: %{y:.6g}<extra>case " + _case(c) + "</extra>"
        fig.add_trace(
            go.Bar(
                x=[_label(n) for n in sub["section"]],
                y=heights,
                customdata=vals,
                text=text,
                textposition="outside" if relative else None,
                cliponaxis=False,
                marker_color=[_colour(n) for n in sub["section"]],
                marker_line_width=[4 if i == best else 0 for i in range(len(vals))],
                marker_line_color=NEUTRAL,
                showlegend=False,
                name=f"case {_case(c)}",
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


def _unit(v: float) -> float:
    """Clip a domain end to [0, 1] (the grid arithmetic leaves round-off at the edges)."""
    return min(1.0, max(0.0, v))


def _grid(n: int, columns: int, h_space: float, v_space: float) -> list[dict]:
    """Axis domains of an n-panel grid, row by row from the top (as make_subplots)."""
    rows = max(1, -(-n // columns))
    width = (1 - (columns - 1) * h_space) / columns
    height = (1 - (rows - 1) * v_space) / rows
    cells = []
    for k in range(n):
        row, col = divmod(k, columns)
        x0 = col * (width + h_space)
        y1 = 1 - row * (height + v_space)
        cells.append({"x": [_unit(x0), _unit(x0 + width)], "y": [_unit(y1 - height), _unit(y1)]})
    return cells


def end_effector_figure(
    results: Sequence[CaseResult | ArmResult],
    overlay: bool = False,
    equal_axes: bool = True,
    columns: int = 3,
) -> go.Figure:
    """Every run's end point, the MPP, the target and the performance ellipse [mm].

    Coordinates are relative to the target. With ``overlay`` all sections share one panel;
    otherwise each has its own (small multiples). ``equal_axes`` keeps 1 mm = 1 mm on both
    axes, so the ellipse's true shape shows; turn it off to magnify the tiny minor axis.

    The figure is built as one dictionary (the dashboard redraws it on every change, and
    Plotly's incremental ``add_trace``/``update_layout`` cost ~50 ms for six panels).
    """
    results = _sequence_of("results", results, TIP_RESULTS, _TIP_WANTED)
    n_panels = 1 if overlay else len(results)
    cells = _grid(n_panels, 1 if overlay else columns, 0.06, 0.2)
    layout: dict[str, Any] = {
        "title": {"text": "End points of the worst-case runs, MPP and performance ellipse"},
        "height": 560 if overlay else 400 * max(1, -(-len(results) // columns)),
        "margin": {"t": 70, "b": 20},
        "legend": BOTTOM_LEGEND,
        "annotations": [],
    }
    for k, cell in enumerate(cells):
        suffix = "" if k == 0 else str(k + 1)
        layout[f"xaxis{suffix}"] = {"domain": cell["x"], "anchor": f"y{suffix}",
                                    "title": {"text": "x − target [mm]"}}  # fmt: skip
        layout[f"yaxis{suffix}"] = {"domain": cell["y"], "anchor": f"x{suffix}",
                                    "title": {"text": "y − target [mm]"}}  # fmt: skip
        if equal_axes:
            layout[f"yaxis{suffix}"].update(scaleanchor=f"x{suffix}", scaleratio=1)
        if not overlay:
            layout["annotations"].append({
                "text": _label(results[k].section_name), "showarrow": False,
                "x": sum(cell["x"]) / 2, "y": cell["y"][1], "xref": "paper", "yref": "paper",
                "xanchor": "center", "yanchor": "bottom", "font": {"size": 16},
            })  # fmt: skip
    data: list[dict[str, Any]] = []
    for k, r in enumerate(results):
        suffix = "" if overlay or k == 0 else str(k + 1)
        axes = {"xaxis": f"x{suffix}", "yaxis": f"y{suffix}"}
        colour = _colour(r.section_name, r.section)
        tx, ty = r.target
        pts = (r.end_positions - (tx, ty)) * MM
        ell = (ellipse_outline(r.measures) - (tx, ty)) * MM
        mpp = (np.array(r.measures.mpp) - (tx, ty)) * MM
        label = _label(r.section_name)
        shown = overlay or k == 0
        data.append({
            "type": "scatter", "x": pts[:, 0], "y": pts[:, 1], "mode": "markers",
            # small multiples: one legend for every panel (each titled by its section)
            "name": label if overlay else "worst-case runs", "legendgroup": label,
            "showlegend": shown,
            "marker": {"color": colour, "size": 6, "opacity": 0.75},
            "customdata": np.arange(1, len(pts) + 1),
            "hovertemplate": "run %{customdata}<br>x %{x:.4g} mm<br>y %{y:.4g} mm<extra>"
                             + label + "</extra>", **axes,
        })  # fmt: skip
        data.append({
            "type": "scatter", "x": ell[:, 0], "y": ell[:, 1], "mode": "lines",
            "name": f"{r.measures.scale:g}σ ellipse", "legendgroup": label,
            "showlegend": not overlay and shown, "line": {"color": colour, "width": 2},
            "hoverinfo": "skip",
            **axes,
        })  # fmt: skip
        data.append({
            "type": "scatter", "x": [mpp[0]], "y": [mpp[1]], "mode": "markers",
            "name": "MPP (mean end point)", "legendgroup": label,
            "showlegend": not overlay and shown,
            # in the overlay each section's MPP in its own colour, outlined to stand out
            "marker": {"symbol": "x", "size": 11, "color": colour if overlay else NEUTRAL,
                       "line": {"width": 1, "color": NEUTRAL}},
            "hovertemplate": f"MPP<br>MPD {r.measures.mpd * MM:.4g} mm<extra>{label}</extra>",
            **axes,
        })  # fmt: skip
        if not overlay or k == 0:
            data.append({
                "type": "scatter", "x": [0], "y": [0], "mode": "markers", "name": "target",
                "legendgroup": "target", "showlegend": k == 0,
                "marker": {"symbol": "star", "size": 13, "color": "#D62728"},
                "hovertemplate": "target<extra></extra>", **axes,
            })  # fmt: skip
    # each panel's range: its runs, ellipse, MPP and target with a margin on every side
    # (autorange pads markers but not lines, so an ellipse's tips touched the frame)
    for k in range(n_panels):
        suffix = "" if k == 0 else str(k + 1)
        mine = [d for d in data if d["xaxis"] == f"x{suffix}"]
        for axis, key in (("xaxis", "x"), ("yaxis", "y")):
            values = np.concatenate([np.asarray(d[key], dtype=float) for d in mine])
            low, high = float(np.min(values)), float(np.max(values))
            pad = PANEL_MARGIN * max(high - low, 1e-9)
            layout[f"{axis}{suffix}"]["range"] = [low - pad, high + pad]
    if not layout["annotations"]:
        del layout["annotations"]  # as plotly.py's validation would drop it
    if not overlay:
        layout["meta"] = grid_meta(n_panels, columns, row_height=300, gap=120)
    return _figure({"data": data, "layout": layout})


def sensitivity_figure(table: pd.DataFrame) -> go.Figure:
    """Grouped bars of the normalised sensitivities c_i, one group per section."""
    _table_with("table", table, ["section", "L"])
    coeffs = [c for c in table.columns if c.startswith("c_")]
    fig = go.Figure()
    for c in coeffs:
        fig.add_trace(
            go.Bar(
                x=[_label(s) for s in table["section"]],
                y=table[c],
                name=c[2:],
                hovertemplate="%{x}: " + c + " = %{y:.5g}<extra></extra>",
            )
        )
    fig.add_trace(
        go.Scatter(
            x=[_label(s) for s in table["section"]],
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


def motion_figure(history: RunHistory) -> go.Figure:
    """θ, θ̇, θ̈ and τ_nom of the quintic, with the worst-case runs' θ(t) as a band."""
    if not isinstance(history, RunHistory):
        raise InvalidParameterError("history", history, "a RunHistory (crosslink.run_history)")
    t = history.times
    fig = make_subplots(
        rows=2,
        cols=2,
        shared_xaxes=True,
        vertical_spacing=0.12,
        subplot_titles=[
            "joint angle θ [deg]",
            "velocity θ̇ [deg/s]",
            "acceleration θ̈ [deg/s²]",
            "nominal torque τ [N·m]",
        ],
    )
    deg = np.degrees
    lo, hi = deg(history.run_angles.min(axis=0)), deg(history.run_angles.max(axis=0))
    fig.add_trace(
        go.Scatter(
            x=np.concatenate([t, t[::-1]]),
            y=np.concatenate([hi, lo[::-1]]),
            fill="toself",
            fillcolor="rgba(213,94,0,0.45)",
            line={"width": 0},
            name="worst-case runs (band)",
            hoverinfo="skip",
        ),
        row=1,
        col=1,
    )
    fig.add_trace(
        go.Scatter(x=t, y=deg(history.position), name="nominal θ", line={"color": "#1F7FD0"}),
        row=1,
        col=1,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=deg(history.velocity), name="θ̇", showlegend=False, line={"color": "#1F7FD0"}
        ),
        row=1,
        col=2,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=deg(history.acceleration), name="θ̈", showlegend=False, line={"color": "#1F7FD0"}
        ),
        row=2,
        col=1,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=history.torque, name="τ_nom", showlegend=False, line={"color": "#009E73"}
        ),
        row=2,
        col=2,
    )
    fig.update_xaxes(title_text="time [s]")
    fig.update_layout(
        height=620,
        title=f"Motion of the {_label(history.section_name)} link",
        legend=BOTTOM_LEGEND,
        margin={"t": 90, "b": 90},
        meta=grid_meta(4, 2, row_height=170, gap=110, min_width=320, h_space=0.1),
    )
    return fig


def arm_motion_figure(history: ArmHistory) -> go.Figure:
    """Each joint's planned angle with the worst-case runs' band, and the nominal torques."""
    if not isinstance(history, ArmHistory):
        raise InvalidParameterError("history", history,
                                    "an ArmHistory (crosslink.multilink.arm_history)")  # fmt: skip
    t, n = history.times, history.arm.n
    panels = n + 1
    columns = 2
    rows = -(-panels // columns)
    titles = [f"joint {j + 1} angle q{j + 1} [deg]" for j in range(n)] + ["nominal torques [N·m]"]
    fig = make_subplots(rows=rows, cols=columns, vertical_spacing=0.5 / rows,
                        horizontal_spacing=0.1, subplot_titles=titles)  # fmt: skip
    deg = np.degrees
    for j in range(n):
        row, col = j // columns + 1, j % columns + 1
        lo = deg(history.run_angles[:, j].min(axis=0))
        hi = deg(history.run_angles[:, j].max(axis=0))
        fig.add_trace(go.Scatter(
            x=np.concatenate([t, t[::-1]]), y=np.concatenate([hi, lo[::-1]]), fill="toself",
            fillcolor="rgba(213,94,0,0.45)", line={"width": 0}, name="worst-case runs (band)",
            legendgroup="runs", showlegend=j == 0, hoverinfo="skip",
        ), row=row, col=col)  # fmt: skip
        fig.add_trace(go.Scatter(
            x=t, y=deg(history.planned[:, j]), name="planned (nominal arm)", legendgroup="plan",
            showlegend=j == 0, line={"color": "#1F7FD0"},
        ), row=row, col=col)  # fmt: skip
    row, col = n // columns + 1, n % columns + 1
    for j, colour in zip(range(n), ("#009E73", "#CC79A7", "#E69F00"), strict=False):
        fig.add_trace(go.Scatter(x=t, y=history.torque[:, j], name=f"τ{j + 1}",
                                 line={"color": colour}), row=row, col=col)  # fmt: skip
    fig.update_xaxes(title_text="time [s]")
    ctrl = "open loop" if history.control.kind == "open-loop" else "under PD control"
    fig.update_layout(
        height=330 * rows,
        title=f"Motion of the {n}-link arm ({ctrl})",
        legend=BOTTOM_LEGEND,
        margin={"t": 90, "b": 90},
        meta=grid_meta(panels, columns, row_height=170, gap=110, min_width=320, h_space=0.1),
    )
    return fig


def _chain(lengths: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x, y [m] of base, joints and tip of arms (rows), NaN-separated for one trace."""
    angles = np.cumsum(q, axis=-1)
    x = np.cumsum(lengths * np.cos(angles), axis=-1)
    y = np.cumsum(lengths * np.sin(angles), axis=-1)
    zero, gap = np.zeros((len(x), 1)), np.full((len(x), 1), np.nan)
    return np.hstack([zero, x, gap]).ravel(), np.hstack([zero, y, gap]).ravel()


def planar_arm_animation(
    history: ArmHistory, frames: int = 40, exaggeration: float = 1.0
) -> go.Figure:
    """Plotly animation of the nominal arm and every worst-case arm, all links [m].

    ``exaggeration`` magnifies each run's joint angles from the plan, q_d + k (q − q_d), as
    :func:`arm_animation` does for one link; the title states it.
    """
    if not isinstance(history, ArmHistory):
        raise InvalidParameterError("history", history,
                                    "an ArmHistory (crosslink.multilink.arm_history)")  # fmt: skip
    if isinstance(exaggeration, bool) or not isinstance(exaggeration, int | float) or not (
        1 <= exaggeration <= 1e4
    ):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a number from 1 to 10,000")
    idx = np.linspace(0, len(history.times) - 1, frames).round().astype(int)
    nominal_lengths = np.array([[link.length for link in history.arm.links]])

    def arms(k: int) -> list[dict[str, Any]]:
        plan = history.planned[k]
        q = plan + exaggeration * (history.run_angles[:, :, k] - plan)
        xs, ys = _chain(history.run_lengths, q)
        nx, ny = _chain(nominal_lengths, plan[None, :])
        return [
            {"type": "scatter", "x": xs, "y": ys, "mode": "lines", "name": "worst-case runs",
             "line": {"color": "rgba(213,94,0,0.35)", "width": 2}},
            {"type": "scatter", "x": nx[:-1], "y": ny[:-1], "mode": "lines+markers",
             "name": "nominal arm", "line": {"color": "#1F7FD0", "width": 6},
             "marker": {"size": 10}},
        ]  # fmt: skip

    reach = 1.15 * float(nominal_lengths.sum())
    tip = planar_tip(nominal_lengths[0], np.array(history.motion.targets))
    target = {
        "type": "scatter",
        "x": [tip[0]],
        "y": [tip[1]],
        "mode": "markers",
        "name": "target",
        "marker": {"symbol": "star", "size": 16, "color": "#D62728"},
    }
    drawn = "" if exaggeration == 1 else f"; the runs' deviations drawn × {exaggeration:g}"
    ctrl = "open loop" if history.control.kind == "open-loop" else "under PD control"
    labels = [f"{history.times[k]:.3f}" for k in idx]
    layout = {
        "title": {"text": f"The {history.arm.n}-link arm moving to its target ({ctrl}{drawn})"},
        "height": 520,
        "xaxis": {"range": [-reach, reach], "title": {"text": "x [m]"}},
        "yaxis": {"range": [-reach, reach], "title": {"text": "y [m]"}, "scaleanchor": "x",
                  "scaleratio": 1},
        "updatemenus": [{
            "type": "buttons", "showactive": False, "x": 0.05, "y": 1.12,
            "buttons": [
                {"label": "play", "method": "animate",
                 "args": [None, {"frame": {"duration": 60, "redraw": False}, "fromcurrent": True,
                                 "transition": {"duration": 0}}]},
                {"label": "pause", "method": "animate",
                 "args": [[None], {"mode": "immediate", "frame": {"duration": 0}}]},
            ],
        }],
        "sliders": [{
            "currentvalue": {"prefix": "t = ", "suffix": " s"},
            "pad": {"t": SLIDER_BELOW_TITLE},  # under the x axis's title, not over it
            "steps": [{"label": f"{history.times[k]:.2f}", "method": "animate",
                       "args": [[label], {"mode": "immediate", "frame": {"duration": 0}}]}
                      for k, label in zip(idx, labels, strict=True)],
        }],
    }  # fmt: skip
    frames_ = [{"data": arms(k), "name": label, "traces": [0, 1]}
               for k, label in zip(idx, labels, strict=True)]  # fmt: skip
    return _figure({"data": [*arms(idx[0]), target], "layout": layout, "frames": frames_})


def arm_animation(history: RunHistory, frames: int = 40, exaggeration: float = 1.0) -> go.Figure:
    """Plotly animation of the nominal arm and the worst-case arms moving to the target [m].

    ``exaggeration`` magnifies each run's angle from the nominal arm's, θ_nom + k (θ − θ_nom),
    so that runs a few milliradians apart (case 1) can be told from the nominal arm; the
    title states it.
    """
    if not isinstance(history, RunHistory):
        raise InvalidParameterError("history", history, "a RunHistory (crosslink.run_history)")
    if isinstance(exaggeration, bool) or not isinstance(exaggeration, int | float) or not (
        1 <= exaggeration <= 1e4
    ):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a number from 1 to 10,000")
    idx = np.linspace(0, len(history.times) - 1, frames).round().astype(int)
    l = history.link_length

    def arm(k: int) -> list[go.Scatter]:
        th = history.position[k]
        ends = th + exaggeration * (history.run_angles[:, k] - th)
        xs = np.column_stack([np.zeros_like(ends), l * np.cos(ends), np.full_like(ends, np.nan)])
        ys = np.column_stack([np.zeros_like(ends), l * np.sin(ends), np.full_like(ends, np.nan)])
        return [
            go.Scatter(
                x=xs.ravel(),
                y=ys.ravel(),
                mode="lines",
                name="worst-case runs",
                line={"color": "rgba(213,94,0,0.35)", "width": 2},
            ),
            go.Scatter(
                x=[0, l * np.cos(th)],
                y=[0, l * np.sin(th)],
                mode="lines+markers",
                name="nominal arm",
                line={"color": "#1F7FD0", "width": 6},
                marker={"size": [12, 9]},
            ),
        ]

    tx, ty = l * np.cos(history.theta_final), l * np.sin(history.theta_final)
    target = go.Scatter(
        x=[tx],
        y=[ty],
        mode="markers",
        name="target",
        marker={"symbol": "star", "size": 16, "color": "#D62728"},
    )
    fig = go.Figure(
        data=[*arm(idx[0]), target],
        frames=[go.Frame(data=arm(k), name=f"{history.times[k]:.3f}", traces=[0, 1]) for k in idx],
    )
    r = 1.15 * l
    drawn = "" if exaggeration == 1 else f"; the runs' deviations drawn × {exaggeration:g}"
    fig.update_layout(
        title=f"The arm moving to its target (open loop{drawn})",
        height=520,
        xaxis={"range": [-r, r], "title": "x [m]"},
        yaxis={"range": [-r, r], "title": "y [m]", "scaleanchor": "x", "scaleratio": 1},
        updatemenus=[
            {
                "type": "buttons",
                "showactive": False,
                "x": 0.05,
                "y": 1.12,
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": 60, "redraw": False},
                                "fromcurrent": True,
                                "transition": {"duration": 0},
                            },
                        ],
                    },
                    {
                        "label": "pause",
                        "method": "animate",
                        "args": [[None], {"mode": "immediate", "frame": {"duration": 0}}],
                    },
                ],
            }
        ],
        sliders=[
            {
                "currentvalue": {"prefix": "t = ", "suffix": " s"},
                "pad": {"t": SLIDER_BELOW_TITLE},  # under the x axis's title, not over it
                "steps": [
                    {
                        "label": f"{history.times[k]:.2f}",
                        "method": "animate",
                        "args": [
                            [f"{history.times[k]:.3f}"],
                            {"mode": "immediate", "frame": {"duration": 0}},
                        ],
                    }
                    for k in idx
                ],
            }
        ],
    )
    return fig


def methods_figure(results: Sequence[object], max_points: int = 4000) -> go.Figure:
    """Each method's ellipse over the Monte Carlo cloud, relative to the target [mm].

    ``results`` are :class:`crosslink.propagation.MethodResult` objects of one section and
    case. Sample clouds are downsampled to ``max_points`` and drawn with WebGL.
    """
    from .propagation import MethodResult

    wanted = "a sequence of MethodResult (or ArmMethodResult) objects"
    results = _sequence_of("results", results, (MethodResult, ArmMethodResult), wanted)
    colours = {"worst-case": "#D55E00", "monte-carlo": "#1F7FD0", "sobol": "#56B4E9",
               "unscented": "#009E73", "linear": "#CC79A7"}  # fmt: skip
    data: list[dict[str, Any]] = []
    target = np.array(results[0].measures.target) if results else np.zeros(2)
    for r in results:
        if r.method in ("monte-carlo", "sobol") and r.points is not None:
            pts = r.points[:: max(1, len(r.points) // max_points)]
            d = (pts - target) * MM
            data.append({"type": "scattergl", "x": d[:, 0], "y": d[:, 1], "mode": "markers",
                         "name": f"{r.method} samples ({len(pts):,} of {len(r.points):,})",
                         "marker": {"size": 3, "opacity": 0.35,
                                    "color": colours[r.method]}, "hoverinfo": "skip"})  # fmt: skip
    for r in results:
        ell = (ellipse_outline(r.measures) - target) * MM
        mpp = (np.array(r.measures.mpp) - target) * MM
        colour = colours.get(r.method, "#7F7F7F")
        data.append({"type": "scatter", "x": ell[:, 0], "y": ell[:, 1], "mode": "lines",
                     "name": f"{r.method}: {r.measures.scale:g}σ ellipse",
                     "line": {"color": colour, "width": 2.5}, "hoverinfo": "skip"})  # fmt: skip
        data.append({"type": "scatter", "x": [mpp[0]], "y": [mpp[1]], "mode": "markers",
                     "name": f"{r.method}: MPP", "showlegend": False,
                     "marker": {"symbol": "x", "size": 10, "color": colour},
                     "hovertemplate": f"{r.method} MPP<br>MPD {r.measures.mpd * MM:.4g} mm"
                                      "<extra></extra>"})  # fmt: skip
    data.append({"type": "scatter", "x": [0], "y": [0], "mode": "markers", "name": "target",
                 "marker": {"symbol": "star", "size": 14, "color": "#D62728"}})  # fmt: skip
    layout = {
        "title": {"text": "Each method's performance ellipse over the Monte Carlo cloud"},
        "xaxis": {"title": {"text": "x − target [mm]"}},
        "yaxis": {"title": {"text": "y − target [mm]"}, "scaleanchor": "x", "scaleratio": 1},
        "height": 560,
        "legend": BOTTOM_LEGEND,
    }
    return go.Figure({"data": data, "layout": layout})


def convergence_figure(table: pd.DataFrame) -> go.Figure:
    """Monte Carlo MPD and area against the sample count N, with ±1 standard error bars.

    ``table`` has columns ``samples``, ``mpd``, ``mpd_error``, ``area``, ``area_error``.
    """
    _table_with("table", table, ["samples", "mpd", "mpd_error", "area", "area_error"])
    fig = make_subplots(rows=1, cols=2, subplot_titles=["MPD [mm]", "ellipse area [mm²]"])
    fig.add_trace(go.Scatter(x=table["samples"], y=table["mpd"] * MM, mode="lines+markers",
                             error_y={"type": "data", "array": table["mpd_error"] * MM},
                             name="MPD ± SE"), row=1, col=1)  # fmt: skip
    fig.add_trace(go.Scatter(x=table["samples"], y=table["area"] * MM**2, mode="lines+markers",
                             error_y={"type": "data", "array": table["area_error"] * MM**2},
                             name="area ± SE"), row=1, col=2)  # fmt: skip
    # Ticks at the sample counts themselves: Plotly's own log ticks label every digit
    # ("3 4 5 6 7 8 9 1000 2 3 4"; issue 13).
    counts = [int(n) for n in table["samples"]]
    fig.update_xaxes(type="log", title_text="samples N", tickmode="array", tickvals=counts,
                     ticktext=[f"{n:,}" for n in counts])  # fmt: skip
    fig.update_layout(title="Monte Carlo estimates as N grows", height=400,
                      margin={"t": 90, "b": 60},
                      meta=grid_meta(2, 2, row_height=250, gap=110, min_width=320,
                                     h_space=0.12))  # fmt: skip
    return fig


def _nice(value: float) -> float:
    """The 1-2-5 number at or below ``value`` (> 0)."""
    decade = 10 ** np.floor(np.log10(value))
    return float(max(m for m in (1, 2, 5, 10) if m * decade <= value * (1 + 1e-12)) * decade)


def deflection_figure(
    results: Sequence[CaseResult], length: float, pose: str = "worst",
    exaggeration: float | None = None,
) -> go.Figure:  # fmt: skip
    """Each link's static deflected shape beside the rigid link, to one exaggeration [mm].

    Parameters
    ----------
    results : sequence of CaseResult
        One per section, from one case (their ``beam`` measures and the case's payload
        and gravity give the loads).
    length : float
        The link length l [m] (the study's ``link_length``).
    pose : {"worst", "final"}
        The arm horizontal (the worst pose of the move) or at its final angle θf.
    exaggeration : float, optional
        How many times the deflection is drawn (default: the 1-2-5 factor that draws the
        largest at about a sixth of the link's length). The title states it.

    Raises
    ------
    InvalidParameterError
        For no results, an unknown pose, or an exaggeration that is not > 0, and when no
        link deflects (no gravity, or the arm vertical): there is nothing to draw.
    """
    results = _sequence_of("results", results, CaseResult, "at least one CaseResult")
    if pose not in ("worst", "final"):
        raise InvalidParameterError("pose", pose, "'worst' or 'final'")
    curves = []
    for r in results:
        angle = 0.0 if pose == "worst" else r.case.theta_final
        x, w = deflection_curve(r.beam.bending_stiffness, length, r.beam.mass / length,
                                r.case.payload_mass, r.case.gravity, angle)  # fmt: skip
        curves.append((r, angle, x, w))
    largest = max(float(np.max(np.abs(w))) for *_, w in curves)
    if largest == 0:
        raise InvalidParameterError("results", "no static deflection",
                                    "a case with gravity and the arm not vertical")  # fmt: skip
    if exaggeration is None:
        exaggeration = _nice(length / 6 / largest)
    elif not (isinstance(exaggeration, int | float) and np.isfinite(exaggeration)
              and exaggeration > 0):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a finite number > 0")
    data: list[dict[str, Any]] = []
    for k, (r, angle, x, w) in enumerate(curves):
        along, normal = (
            np.array([np.cos(angle), np.sin(angle)]),
            np.array([-np.sin(angle), np.cos(angle)]),
        )
        if k == 0 or angle != curves[k - 1][1]:
            rigid = np.outer([0.0, length], along) * MM
            data.append({"type": "scatter", "x": rigid[:, 0], "y": rigid[:, 1], "mode": "lines",
                         "name": "rigid link", "showlegend": k == 0,
                         "line": {"color": NEUTRAL, "width": 2, "dash": "dash"},
                         "hoverinfo": "skip"})  # fmt: skip
        shape = (np.outer(x, along) - np.outer(w * exaggeration, normal)) * MM
        tip = abs(w[-1]) * MM
        data.append({
            "type": "scatter", "x": shape[:, 0], "y": shape[:, 1], "mode": "lines",
            "name": f"{_label(r.section_name)}: {tip:.3g} mm",
            "line": {"color": _colour(r.section_name, r.section), "width": 3},
            "hovertemplate": f"{_label(r.section_name)}<br>tip deflection {tip:.4g} mm "
                             f"(drawn × {exaggeration:g})<extra></extra>",
        })  # fmt: skip
    where = "arm horizontal (the worst pose)" if pose == "worst" else "at the final angle θf"
    layout = {
        "title": {"text": f"Static deflection, {where}: drawn × {exaggeration:g}"},
        "xaxis": {"title": {"text": "x [mm]"}},
        "yaxis": {"title": {"text": "y [mm]"}, "scaleanchor": "x", "scaleratio": 1},
        "height": 460,
        "margin": {"t": 60, "b": 40},
        "legend": BOTTOM_LEGEND,
    }
    return _figure({"data": data, "layout": layout})


def mpp_figure(results: Sequence[CaseResult | ArmResult]) -> go.Figure:
    """A close-up of the target: every section's MPP and its MPD, at their own scale [µm].

    On the end-point panels the MPD (tens of µm) hides under the target's marker, the
    ellipses being about 500 times larger; here each MPP is drawn relative to the target
    with a line of length MPD from the target, labelled with it, one colour per section.
    """
    results = _sequence_of("results", results, TIP_RESULTS, _TIP_WANTED)
    um = 1e6
    data: list[dict[str, Any]] = []
    reach = 0.0
    for r in results:
        label, colour = _label(r.section_name), _colour(r.section_name, r.section)
        dx, dy = r.measures.dx * um, r.measures.dy * um
        reach = max(reach, abs(dx), abs(dy))
        data.append({
            "type": "scatter", "x": [0.0, dx], "y": [0.0, dy], "mode": "lines+markers",
            "name": f"{label}: MPD {r.measures.mpd * um:.4g} µm", "legendgroup": label,
            "line": {"color": colour, "width": 2},
            "marker": {"symbol": ["circle-open", "x"], "size": [1, 12], "color": colour,
                       "line": {"width": 1, "color": NEUTRAL}},
            "hovertemplate": f"{label}<br>MPP − target: (%{{x:.4g}}, %{{y:.4g}}) µm<br>MPD "
                             f"{r.measures.mpd * um:.4g} µm<extra></extra>",
        })  # fmt: skip
    data.append({"type": "scatter", "x": [0], "y": [0], "mode": "markers", "name": "target",
                 "marker": {"symbol": "star", "size": 14, "color": "#D62728"},
                 "hovertemplate": "target<extra></extra>"})  # fmt: skip
    lim = 1.15 * reach if reach > 0 else 1.0
    layout = {
        "title": {"text": "Close-up of the target: each section's MPP and its MPD"},
        "xaxis": {"title": {"text": "MPP x − target [µm]"}, "range": [-lim, lim]},
        "yaxis": {"title": {"text": "MPP y − target [µm]"}, "range": [-lim, lim],
                  "scaleanchor": "x", "scaleratio": 1},
        "height": 480,
        "margin": {"t": 70, "b": 40},
        "legend": BOTTOM_LEGEND,
    }  # fmt: skip
    return _figure({"data": data, "layout": layout})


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
    from .gsa import SobolStudy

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
        title=f"Sobol' indices, {_label(study.section_name)}, case {_case(study.case_name)} "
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
    from .allocate import Allocation, MpdAllocation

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
        title=f"Tolerances for {requirement}: {_label(allocation.section_name)}, case "
              f"{_case(allocation.case_name)}",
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
    table = _table_with("frame", frame, ["family", "design", x, y])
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
                name=f"{_family_label(family)}{' (front)' if on_front else ''}",
                legendgroup=family, showlegend=on_front or not (mine & keep).any(),
                marker={"color": _colour(family), "size": 11 if on_front else 6,
                        "opacity": 1.0 if on_front else 0.35,
                        "line": {"width": 1.5 if on_front else 0, "color": NEUTRAL}},
                hovertemplate=f"{_family_label(family)} #%{{customdata}}<br>%{{text}}<br>"
                              f"{x_title}: %{{x:.4g}}<br>{y_title}: %{{y:.4g}}<extra></extra>",
            ))  # fmt: skip
    if reference is not None:
        ref = _table_with("reference", reference, ["section", x, y])
        fig.add_trace(go.Scatter(
            # named on hover, not in text: at equal mass their labels would print over
            # each other
            x=ref[x] * x_scale, y=ref[y] * y_scale, mode="markers",
            text=[_label(s) for s in ref["section"]],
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
