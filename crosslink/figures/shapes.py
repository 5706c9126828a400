"""The sections themselves, drawn to one scale."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..errors import InvalidParameterError
from ..sections import Section
from .common import MM, NEUTRAL, colour_of, grid_meta, section_label

__all__ = [
    "sections_figure",
]


def _winding(ring: np.ndarray) -> float:
    """Twice the signed area of a ring (> 0 counter-clockwise)."""
    w, v = ring[:, 0], ring[:, 1]
    return float(np.sum(w * np.roll(v, -1) - np.roll(w, -1) * v))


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
        titles.append(f"{section_label(name)}<br><sub>{dims} mm</sub><br>"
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
                fillcolor=colour_of(name, sections[name]),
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
