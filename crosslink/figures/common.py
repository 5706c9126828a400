"""What every figure shares: units, colours, legends, the small-multiples grid, input checks."""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import pandas as pd
import plotly.graph_objects as go

from .. import plain
from ..errors import InvalidParameterError
from ..multilink import ArmResult
from ..sections import SECTION_TYPES, Section
from ..study import CaseResult

__all__ = [
    "BEST",
    "BOTTOM_LEGEND",
    "COLOURS",
    "MM",
    "NEUTRAL",
    "TIP_RESULTS",
    "TIP_WANTED",
    "case_label",
    "colour_of",
    "family_label",
    "grid_meta",
    "new_figure",
    "section_label",
    "sequence_of",
    "table_with",
    "unvalidated",
]

#: Millimetres per metre: the figures show lengths in mm.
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


def new_figure(spec: dict[str, Any]) -> go.Figure:
    """A figure of ``spec``, validated by plotly.py unless inside :func:`unvalidated`."""
    return go.Figure(spec, _validate=_VALIDATE.get())


def colour_of(name: str, section: Section | None = None) -> str:
    """The colour of a section's kind (or of ``name``'s), grey for one not in :data:`COLOURS`."""
    kind = section.kind if section is not None else name
    return COLOURS.get(kind, COLOURS.get(name, "#7F7F7F"))


#: Results with a tip's runs and measures: a one-link study's, or an arm's.
TIP_RESULTS = (CaseResult, ArmResult)


TIP_WANTED = "a sequence of CaseResult or ArmResult objects"


def sequence_of(name: str, value: Any, kind: type | tuple[type, ...], what: str) -> list[Any]:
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


def table_with(name: str, table: Any, columns: Sequence[str]) -> pd.DataFrame:
    """``table`` if it is a DataFrame with ``columns``; else InvalidParameterError."""
    if not isinstance(table, pd.DataFrame):
        raise InvalidParameterError(name, type(table).__name__, "a pandas DataFrame with "
                                    "columns " + ", ".join(columns))  # fmt: skip
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InvalidParameterError(name, f"a table without {', '.join(missing)}",
                                    "a table with columns " + ", ".join(columns))  # fmt: skip
    return table


def section_label(name: str) -> str:
    """A section's name as Plotly draws it: spaced out, its markup shown as typed."""
    return plain.markup(name.replace("_", " "))


def case_label(name: object) -> str:
    """A case's name as Plotly draws it (a design file's ``[[case]] name`` is the user's)."""
    return plain.markup(name)


def family_label(family: str) -> str:
    """A family's own label ("I-beam"), or its name spaced out if it is not registered."""
    kind = SECTION_TYPES.get(family)
    return kind.label if kind is not None else section_label(family)
