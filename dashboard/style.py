"""How the dashboard's charts look in the light and in the dark theme.

Every chart is drawn by :mod:`dashboard.livechart`, without Streamlit's Plotly theme, which
re-serialises and re-styles each figure in the browser (it made every chart redraw about
90 ms slower, measured with ``benchmarks/bench_browser.py``). Instead the figures carry a
small template of our own with transparent backgrounds and grey grid lines, and one style
sheet makes their text follow the theme's text colour (``currentColor``), so a chart reads
on a light and on a dark projector theme, and follows a theme switch at once, without a
rerun.
"""

from __future__ import annotations

from typing import Any

import plotly.graph_objects as go
import streamlit as st

from dashboard import livechart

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

#: Chart text in the theme's text colour (hover labels keep Plotly's own contrast).
CSS = """<style>
:is(.stPlotlyChart, .crosslink-chart) :is(.gtitle, .legendtext, .legendtitletext,
  .annotation-text, .slider-label, .slider-group text,
  [class^="x"][class$="tick"] text, [class^="y"][class$="tick"] text,
  text[class^="x"][class$="title"], text[class^="y"][class$="title"]) {
  fill: currentColor !important;
}
:is(.stPlotlyChart, .crosslink-chart) .annotation-arrow-g path { stroke: currentColor !important; }
</style>"""


def inject() -> None:
    """Add the chart style sheet to the page (drawn in no space)."""
    st.html(CSS)


def figure_json(figure: go.Figure) -> str:
    """``figure`` with crosslink's template, as the Plotly JSON the browser draws."""
    figure.layout.template = TEMPLATE
    return figure.to_json()


def chart(container: Any, figure: go.Figure | str, key: str) -> None:
    """A Plotly chart with crosslink's template instead of Streamlit's theme.

    ``figure`` is a figure, or the JSON text :func:`figure_json` made of one (which is
    what the cached figures of :mod:`dashboard.compute` are).
    """
    livechart.chart(container, figure if isinstance(figure, str) else figure_json(figure), key)
