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

from crosslink import plain
from dashboard import livechart
from dashboard.charts import TEMPLATE, figure_json

__all__ = ["CSS", "TEMPLATE", "chart", "figure_json", "inject", "name"]

#: Chart text in the theme's text colour (hover labels keep Plotly's own contrast, and a
#: bar's text inside it the bar's).
CSS = """<style>
:is(.stPlotlyChart, .crosslink-chart) :is(.gtitle, .legendtext, .legendtitletext,
  .annotation-text, .slider-label, .slider-group text,
  [class^="x"][class$="tick"] text, [class^="y"][class$="tick"] text,
  text[class^="x"][class$="title"], text[class^="y"][class$="title"], text.bartext-outside) {
  fill: currentColor !important;
}
:is(.stPlotlyChart, .crosslink-chart) .annotation-arrow-g path { stroke: currentColor !important; }
.st-key-crosslink_plotly_preload { display: none; }
</style>"""


def inject() -> None:
    """Add the chart style sheet to the page (drawn in no space)."""
    st.html(CSS)


def chart(container: Any, figure: go.Figure | str, key: str) -> None:
    """A Plotly chart with crosslink's template instead of Streamlit's theme.

    ``figure`` is a figure, or the JSON text :func:`figure_json` made of one (which is
    what the cached figures of :mod:`dashboard.compute` are).
    """
    livechart.chart(container, figure if isinstance(figure, str) else figure_json(figure), key)


def name(section_name: str) -> str:
    """A section's (or case's) name for Streamlit's markdown: spaced out, shown as typed.

    Names come from the user (the URL's sections of one's own, a design file), so every
    markup sign in them is escaped (:func:`crosslink.plain.markdown`).
    """
    return plain.markdown(section_name.replace("_", " "))
