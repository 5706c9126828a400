"""A Plotly chart that updates in place when its figure changes.

``st.plotly_chart`` gives a chart a new identity whenever its figure changes, so the browser
throws the old chart away and draws a new one from nothing: for Explore's six small
multiples that was about 250 ms of the browser's main thread on every slider move, four
times what ``Plotly.react`` needs to update a chart that is already drawn (measured, see
``benchmarks/bench_browser.py`` and the README).

This module mounts the figure in a small ``st.components.v2`` component that keeps its
``<div>`` across reruns and hands each new figure to ``Plotly.react``. It uses the
plotly.js that Streamlit itself ships (Streamlit's Plotly chunk defines ``window.Plotly``
when it loads), so nothing is downloaded and no second copy of plotly.js is sent. If that
chunk cannot be found (another Streamlit build), :func:`chart` falls back to
``st.plotly_chart``, which is slower but draws the same figure.
"""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import Any

import streamlit as st

#: Streamlit's own Plotly chunk (its name carries a content hash), or None if not found.
CHUNK: str | None = next(
    (p.name for p in (Path(st.__file__).parent / "static/static/js").glob("PlotlyChart.*.js")),
    None,
)

#: The component's browser side: load Streamlit's plotly.js once, then update in place.
JS = """
let plotly = null;
let queue = Promise.resolve();
const afterPaint = () => new Promise((done) => requestAnimationFrame(() => setTimeout(done, 0)));
function loadPlotly(chunk) {
  if (window.Plotly) return Promise.resolve(window.Plotly);
  if (!plotly) {
    const main = document.querySelector('script[type="module"][src*="static/js/index."]');
    const url = new URL("./" + chunk, main ? main.src : new URL("static/js/", document.baseURI));
    plotly = import(url.href).then(() => {
      if (!window.Plotly) throw new Error("Streamlit's Plotly chunk did not define Plotly");
      return window.Plotly;
    }).catch((err) => {
      plotly = null;  // the next chart tries again
      throw err;
    });
  }
  return plotly;
}

export default function ({ parentElement, data }) {
  let div = parentElement.querySelector(".crosslink-chart");
  if (!div) {
    div = document.createElement("div");
    div.className = "crosslink-chart";
    parentElement.appendChild(div);
  }
  const figure = JSON.parse(data.figure);
  div.latest = figure;
  div.style.minHeight = (figure.layout.height || 450) + "px";  // no jump while loading
  const title = figure.layout.title;
  div.setAttribute("role", "figure");
  div.setAttribute("aria-label", (title && (title.text || title)) || "chart");
  // Charts are drawn one at a time, in page order, each after the previous one has been
  // painted: the first chart on the page shows its new data without waiting for the rest.
  queue = queue
    .then(() => loadPlotly(data.chunk))
    .then((Plotly) => {
      // Only the newest figure is drawn if several arrived while the queue was busy, and
      // none once the chart has left the page.
      if (div.latest === figure && div.isConnected) {
        return Plotly.react(div, { ...figure, config: data.config });
      }
    })
    .catch((err) => {
      console.error("crosslink chart:", err);
      if (window.Plotly) window.Plotly.purge(div);  // so the next figure starts afresh
      div.textContent = "The chart could not be drawn: " + err;
      div.setAttribute("role", "alert");
    })
    .then(afterPaint);
  return () => {
    // Streamlit runs the latest cleanup when the chart leaves the page (or was torn down
    // before this module loaded): free Plotly's listeners once the <div> is gone.
    setTimeout(() => {
      if (!div.isConnected && window.Plotly) window.Plotly.purge(div);
    }, 0);
  };
}
"""

_COMPONENT = st.components.v2.component("crosslink_livechart", js=JS, isolate_styles=False)

#: Plotly's options for every chart: follows its column's width (a browser test checks it
#: when the sidebar closes), no Plotly logo.
CONFIG = {"responsive": True, "displaylogo": False}


def available() -> bool:
    """True when Streamlit's Plotly chunk was found and charts update in place."""
    return CHUNK is not None


def chart(container: Any, text: str, key: str) -> None:
    """Draw a figure's Plotly JSON ``text`` in ``container``, in place of the same ``key``."""
    if CHUNK is None:
        container.plotly_chart(json.loads(text), key=key, theme=None)
        return
    with container if container is not st else contextlib.nullcontext():
        _COMPONENT(
            key=key,
            data={
                "figure": text,
                "chunk": CHUNK,
                "config": CONFIG,
            },
        )
