"""Where the tip ends: the runs, the MPP and the 3σ ellipses, by method and convergence."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..metrics import ellipse_outline
from ..multilink import ArmResult
from ..study import CaseResult
from .common import (
    BOTTOM_LEGEND,
    MM,
    NEUTRAL,
    TIP_RESULTS,
    TIP_WANTED,
    colour_of,
    grid_meta,
    new_figure,
    section_label,
    sequence_of,
    table_with,
)

__all__ = [
    "PANEL_MARGIN",
    "convergence_figure",
    "end_effector_figure",
    "methods_figure",
    "mpp_figure",
]


#: The share of a panel's data span left free on each side of the end-point panels [–].
PANEL_MARGIN = 0.08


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
    results = sequence_of("results", results, TIP_RESULTS, TIP_WANTED)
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
                "text": section_label(results[k].section_name), "showarrow": False,
                "x": sum(cell["x"]) / 2, "y": cell["y"][1], "xref": "paper", "yref": "paper",
                "xanchor": "center", "yanchor": "bottom", "font": {"size": 16},
            })  # fmt: skip
    data: list[dict[str, Any]] = []
    for k, r in enumerate(results):
        suffix = "" if overlay or k == 0 else str(k + 1)
        axes = {"xaxis": f"x{suffix}", "yaxis": f"y{suffix}"}
        colour = colour_of(r.section_name, r.section)
        tx, ty = r.target
        pts = (r.end_positions - (tx, ty)) * MM
        ell = (ellipse_outline(r.measures) - (tx, ty)) * MM
        mpp = (np.array(r.measures.mpp) - (tx, ty)) * MM
        label = section_label(r.section_name)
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
    return new_figure({"data": data, "layout": layout})


def mpp_figure(results: Sequence[CaseResult | ArmResult]) -> go.Figure:
    """A close-up of the target: every section's MPP and its MPD, at their own scale [µm].

    On the end-point panels the MPD (tens of µm) hides under the target's marker, the
    ellipses being about 500 times larger; here each MPP is drawn relative to the target
    with a line of length MPD from the target, labelled with it, one colour per section.
    """
    results = sequence_of("results", results, TIP_RESULTS, TIP_WANTED)
    um = 1e6
    data: list[dict[str, Any]] = []
    reach = 0.0
    for r in results:
        label, colour = section_label(r.section_name), colour_of(r.section_name, r.section)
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
    return new_figure({"data": data, "layout": layout})


def methods_figure(results: Sequence[object], max_points: int = 4000) -> go.Figure:
    """Each method's ellipse over the Monte Carlo cloud, relative to the target [mm].

    ``results`` are :class:`crosslink.propagation.MethodResult` objects of one arm (one
    section and case for the paper's). Sample clouds are downsampled to ``max_points``
    and drawn with WebGL.
    """
    from ..propagation import MethodResult

    wanted = "a sequence of MethodResult objects"
    results = sequence_of("results", results, (MethodResult,), wanted)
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
    table_with("table", table, ["samples", "mpd", "mpd_error", "area", "area_error"])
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
