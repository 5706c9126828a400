"""How the dashboard's charts look in the light and in the dark theme.

Every chart is drawn with ``theme=None``: Streamlit's own Plotly theme re-serialises and
re-styles each figure in the browser, which made every chart redraw about 90 ms slower
(measured, see benchmarks/bench_browser.py). Instead the figures carry a small template of
our own with transparent backgrounds and grey grid lines, and one style sheet makes their
text follow the theme's text colour (``currentColor``), so a chart reads on a light and on a
dark projector theme, and follows a theme switch at once, without a rerun.
"""

from __future__ import annotations

from typing import Any

import plotly.graph_objects as go
import streamlit as st

#: Transparent backgrounds, grid lines that read on both themes, the app's font size.
TEMPLATE = go.layout.Template(
    layout={
        "paper_bgcolor": "rgba(0,0,0,0)",
        "plot_bgcolor": "rgba(0,0,0,0)",
        "font": {"size": 13},
        "hovermode": "closest",
        "xaxis": {"gridcolor": "rgba(127,127,127,0.25)", "zerolinecolor": "rgba(127,127,127,0.6)",
                  "linecolor": "rgba(127,127,127,0.6)"},
        "yaxis": {"gridcolor": "rgba(127,127,127,0.25)", "zerolinecolor": "rgba(127,127,127,0.6)",
                  "linecolor": "rgba(127,127,127,0.6)"},
    }
)  # fmt: skip

#: Chart text in the theme's text colour (hover labels keep Plotly's own contrast).
CSS = """<style>
.stPlotlyChart :is(.gtitle, .legendtext, .legendtitletext, .annotation-text, .slider-label,
  .slider-group text, [class^="x"][class$="tick"] text, [class^="y"][class$="tick"] text,
  text[class^="x"][class$="title"], text[class^="y"][class$="title"]) {
  fill: currentColor !important;
}
.stPlotlyChart .annotation-arrow-g path { stroke: currentColor !important; }
</style>"""


def inject() -> None:
    """Add the chart style sheet to the page (drawn in no space)."""
    st.html(CSS)


def chart(container: Any, figure: go.Figure, key: str) -> None:
    """A Plotly chart with crosslink's template instead of Streamlit's theme."""
    figure.layout.template = TEMPLATE
    container.plotly_chart(figure, key=key, theme=None)
