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

#: Loading Streamlit's plotly.js once (shared by both components' browser sides).
LOADER = """
let plotly = null;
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
"""

#: The chart's browser side: load plotly.js once, then update in place.
JS = LOADER + """
let queue = Promise.resolve();
const afterPaint = () => new Promise((done) => requestAnimationFrame(() => setTimeout(done, 0)));
// -- fitting a figure to its column (issue 13: titles cut, panels squeezed on a phone) ----
// Plotly neither wraps titles nor re-grids small multiples. A figure whose layout.meta has
// a `grid` ({n, columns, min_width, row_height, gap, h_space}) gets as many columns as fit
// (min_width px each) and as many rows as that needs; every title wider than its room is
// broken at spaces into lines.
const CHAR = 0.56;  // average glyph width in em of the sans-serif font Plotly uses
function wrap(text, room, size) {
  if (typeof text !== "string" || text.includes("<")) return text;
  const fit = Math.max(8, Math.floor(room / (CHAR * size)));
  if (text.length <= fit) return text;
  const lines = [];
  let line = "";
  for (const word of text.split(" ")) {
    if (line && (line + " " + word).length > fit) { lines.push(line); line = word; }
    else line = line ? line + " " + word : word;
  }
  lines.push(line);
  return lines.join("<br>");
}
function regrid(layout, g, width) {
  const columns = Math.max(1, Math.min(g.columns, Math.floor(width / g.min_width)));
  const rows = Math.ceil(g.n / columns);
  const margin = layout.margin || {};
  const top = margin.t === undefined ? 80 : margin.t;
  const bottom = margin.b === undefined ? 80 : margin.b;
  const plot = rows * g.row_height + (rows - 1) * g.gap;
  layout.height = plot + top + bottom;
  const hs = columns > 1 ? g.h_space : 0;
  const w = (1 - (columns - 1) * hs) / columns;
  const cells = [];
  for (let k = 0; k < g.n; k++) {
    const row = Math.floor(k / columns), col = k % columns;
    const x0 = col * (w + hs), y1 = 1 - row * (g.row_height + g.gap) / plot;
    const cell = { x: [Math.max(0, x0), Math.min(1, x0 + w)],
                   y: [Math.max(0, y1 - g.row_height / plot), Math.min(1, y1)] };
    cells.push(cell);
    const s = k === 0 ? "" : String(k + 1);
    if (layout["xaxis" + s]) layout["xaxis" + s].domain = cell.x;
    if (layout["yaxis" + s]) layout["yaxis" + s].domain = cell.y;
  }
  (layout.annotations || []).slice(0, g.n).forEach((a, k) => {
    a.x = (cells[k].x[0] + cells[k].x[1]) / 2;
    a.y = cells[k].y[1];
    a.xref = "paper"; a.yref = "paper"; a.xanchor = "center"; a.yanchor = "bottom";
  });
  return columns;
}
function fitted(figure, width) {
  if (!width) return figure;
  const layout = JSON.parse(JSON.stringify(figure.layout));
  const title = layout.title;
  if (title && title.text) {
    const size = (title.font && title.font.size) || 17;
    title.text = wrap(title.text, width - 40, size);
    const extra = (title.text.split("<br>").length - 1) * Math.ceil(1.3 * size);
    if (extra) {  // room for the title's further lines, above the plot
      layout.margin = { ...(layout.margin || {}) };
      layout.margin.t = (layout.margin.t === undefined ? 80 : layout.margin.t) + extra;
      layout.height = (layout.height || 450) + extra;
    }
  }
  const g = layout.meta && layout.meta.grid;
  const columns = g ? regrid(layout, g, width) : 1;
  if (g) {
    const room = width / columns - 20;
    (layout.annotations || []).slice(0, g.n).forEach((a) => {
      a.text = wrap(a.text, room, (a.font && a.font.size) || 14);
    });
  }
  return { ...figure, layout };
}

// Plotly's mode bar sits over the chart's title on a phone: none on a narrow column or a
// touch screen (no hover to call it), on hover elsewhere.
const NARROW = 640;  // [px]

function configFor(config, width) {
  const touch = window.matchMedia && window.matchMedia("(hover: none)").matches;
  return { ...config, displayModeBar: width < NARROW || touch ? false : "hover" };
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
        div.fitWidth = parentElement.clientWidth;
        return Plotly.react(div, { ...fitted(figure, div.fitWidth),
                                   config: configFor(data.config, div.fitWidth) });
      }
    })
    .catch((err) => {
      console.error("crosslink chart:", err);
      if (window.Plotly) window.Plotly.purge(div);  // so the next figure starts afresh
      div.textContent = "The chart could not be drawn: " + err;
      div.setAttribute("role", "alert");
    })
    .then(afterPaint);
  if (!div.resizer && window.ResizeObserver) {
    // Re-fit when the column changes width enough (a rotated phone, a closed sidebar);
    // Plotly's own `responsive` keeps following the width in between.
    div.resizer = new ResizeObserver(() => {
      const width = parentElement.clientWidth;
      if (window.Plotly && div.latest && Math.abs(width - (div.fitWidth || 0)) > 40) {
        div.fitWidth = width;
        window.Plotly.react(div, { ...fitted(div.latest, width),
                                   config: configFor(data.config, width) });
      }
    });
    div.resizer.observe(parentElement);
  }
  return () => {
    // Streamlit runs the latest cleanup when the chart leaves the page (or was torn down
    // before this module loaded): free Plotly's listeners once the <div> is gone.
    setTimeout(() => {
      if (!div.isConnected) {
        if (div.resizer) div.resizer.disconnect();
        if (window.Plotly) window.Plotly.purge(div);
      }
    }, 0);
  };
}
"""

#: :func:`preload`'s browser side: load plotly.js now, draw nothing, take no space.
PRELOAD_JS = LOADER + """
export default function ({ parentElement, data }) {
  const box = parentElement.closest('[data-testid="stElementContainer"]');
  if (box) box.style.display = "none";
  loadPlotly(data.chunk).catch((err) => console.error("crosslink chart:", err));
}
"""

# streamlit imports components.v2 itself; pyright knows only the submodules imported here
_COMPONENT = st.components.v2.component("crosslink_livechart", js=JS, isolate_styles=False)  # pyright: ignore[reportAttributeAccessIssue]
_PRELOAD = st.components.v2.component("crosslink_plotly_preload", js=PRELOAD_JS,  # pyright: ignore[reportAttributeAccessIssue]
                                      isolate_styles=False)  # fmt: skip

#: Plotly's options for every chart: follows its column's width (a browser test checks it
#: when the sidebar closes), no Plotly logo.
CONFIG = {"responsive": True, "displaylogo": False}


def available() -> bool:
    """True when Streamlit's Plotly chunk was found and charts update in place."""
    return CHUNK is not None


#: The key of :func:`preload`'s element (``st-key-…`` is its container's class).
PRELOAD_KEY = "crosslink_plotly_preload"


def preload() -> None:
    """Have the browser load Streamlit's plotly.js now, before any chart arrives.

    On a fresh page the chunk (4.7 MB) is fetched and run only once the first chart's
    element arrives, which is after the server's imports and the page's first computation;
    called first thing in ``app.py``, the browser loads it meanwhile, and the first chart
    is only drawn. The element draws nothing and hides its container.
    """
    if CHUNK is not None:
        _PRELOAD(key=PRELOAD_KEY, data={"chunk": CHUNK})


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
