"""The dashboard's inputs: one declaration each, in the units people read.

Every numeric input is a slider (bound to a URL query parameter, so a link reproduces the
settings) with a number box beside it for exact values; the two stay in sync through
callbacks. Values are converted to SI only in :mod:`dashboard.sidebar`, exactly (through
``decimal``), so 31.42 mm becomes the same float as 0.03142 m typed at the command line.
"""

from __future__ import annotations

import dataclasses
import math
from decimal import Decimal
from typing import Any

import streamlit as st

import crosslink


@dataclasses.dataclass(frozen=True)
class Param:
    """A numeric input: URL key, label with its unit, range, default and step."""

    key: str
    label: str
    low: float
    high: float
    default: float
    step: float
    fmt: str = "%.2f"
    help: str | None = None


def to_si(value: float, factor: int) -> float:
    """``value / factor`` rounded as the decimal it shows (mm → m: factor 1000)."""
    return float(Decimal(repr(float(value))) / factor)


def _sync(source: str, target: str) -> None:
    st.session_state[target] = st.session_state[source]


def number(container: Any, p: Param, disabled: bool = False) -> float:
    """A slider bound to the URL plus an exact number box; returns the value."""
    exact = f"{p.key}__exact"
    left, right = container.columns([5, 3], vertical_alignment="bottom")
    value = left.slider(
        p.label,
        p.low,
        p.high,
        p.default,
        p.step,
        format=p.fmt,
        key=p.key,
        help=p.help,
        on_change=_sync,
        args=(p.key, exact),
        bind="query-params",
        disabled=disabled,
    )
    # Set every run: on a page switch Streamlit re-creates the (unbound) box, which would
    # otherwise show its minimum instead of the slider's value.
    st.session_state[exact] = value
    right.number_input(
        f"{p.label} (exact)",
        p.low,
        p.high,
        step=p.step,
        format=p.fmt,
        key=exact,
        label_visibility="collapsed",
        on_change=_sync,
        args=(exact, p.key),
        disabled=disabled,
    )
    return float(value)


def set_value(p: Param, value: float) -> None:
    """Set an input (both widgets) from a callback."""
    st.session_state[p.key] = value
    st.session_state[f"{p.key}__exact"] = value


# -- the case ----------------------------------------------------------------------------
MOTION_TIME = Param(
    "T",
    "Motion time T [s]",
    0.0,
    10.0,
    0.5,
    0.05,
    help="Time of the quintic move from 0 to θf. 0 is not a valid time.",
)
PAYLOAD = Param("payload", "Payload m_p [kg]", 0.0, 20.0, 5.0, 0.1)
GRAVITY = Param("g", "Gravity g [m/s²]", 0.0, 20.0, 9.81, 0.01)
THETA = Param("theta", "Final angle θf [deg]", -180.0, 180.0, 60.0, 1.0, "%.0f")

# -- tolerances (% of nominal) -----------------------------------------------------------
TOLERANCES = {
    "dimension": (
        Param("dim_lo", "Dimensions: lower deviation [%]", -5.0, 5.0, -0.1, 0.01),
        Param("dim_hi", "Dimensions: upper deviation [%]", -5.0, 5.0, 0.1, 0.01),
    ),
    "length": (
        Param("len_lo", "Link length: lower deviation [%]", -5.0, 5.0, -0.1, 0.01),
        Param("len_hi", "Link length: upper deviation [%]", -5.0, 5.0, 0.1, 0.01),
    ),
    "torque": (
        Param("tq_lo", "Torque: lower deviation [%]", -10.0, 10.0, -0.2, 0.01),
        Param("tq_hi", "Torque: upper deviation [%]", -10.0, 10.0, 0.2, 0.01),
    ),
}
SIGMA_LEVEL = Param(
    "sigma",
    "Band half-width = K σ, K [–]",
    0.5,
    6.0,
    3.0,
    0.1,
    "%.1f",
    help="How many standard deviations the tolerance band spans (paper: 3).",
)
WORST_CASE_LEVEL = Param("wc", "Worst-case corners at μ ± K σ, K [–]", 0.5, 6.0, 3.0, 0.1, "%.1f")

# -- conventions ---------------------------------------------------------------------------
LINK_LENGTH = Param(
    "l",
    "Link length l [m]",
    0.0,
    3.0,
    0.5,
    0.01,
    help="The paper does not state one; 0.5 m is crosslink's default.",
)
DENSITY = Param("rho", "Density ρ [kg/m³]", 500.0, 25000.0, 7850.0, 10.0, "%.0f")
ELLIPSE_SCALE = Param("s", "Ellipse size s [σ]", 1.0, 5.0, 3.0, 0.5, "%.1f")
AREA = Param(
    "area", "Common area [mm²]", 200.0, 5000.0, round(crosslink.PAPER_AREA * 1e6, 2), 0.01, "%.2f"
)

#: Wall-time limit of one computation on the shared server [s].
TIME_LIMIT = 20.0
#: Solver presets (label → SolverOptions).
SOLVERS = {
    "DOP853, rtol 1e-12 (default)": crosslink.SolverOptions(time_limit=TIME_LIMIT),
    "RK45, rtol 1e-6": crosslink.SolverOptions("RK45", 1e-6, 1e-9, TIME_LIMIT),
    "RK45, rtol 1e-3 (MATLAB ode45 default)": crosslink.SolverOptions(
        "RK45", 1e-3, 1e-6, TIME_LIMIT
    ),
}

# -- sections (mm) -------------------------------------------------------------------------
PREFIX = {
    "solid_circle": "sc",
    "hollow_circle": "hc",
    "solid_rectangle": "sr",
    "hollow_rectangle": "hr",
    "solid_trapezoid": "st",
    "hollow_trapezoid": "ht",
}
#: The dimension "keep equal area" solves for, per section.
FREE = {
    "solid_circle": "r",
    "hollow_circle": "t",
    "solid_rectangle": "b",
    "hollow_rectangle": "t",
    "solid_trapezoid": "h",
    "hollow_trapezoid": "t",
}
_RANGES = {
    "r": (1.0, 100.0),
    "t": (0.1, 50.0),
    "a": (1.0, 200.0),
    "b": (1.0, 200.0),
    "h": (1.0, 200.0),
}


def dimension_params(name: str) -> dict[str, Param]:
    """The inputs of one section's dimensions [mm], defaults from the paper's Table 2."""
    section = crosslink.PAPER_SECTIONS[name]
    params = {}
    for dim, value in section.dimensions.items():
        low, high = _RANGES[dim]
        text = section.descriptions[dim]
        params[dim] = Param(
            f"{PREFIX[name]}_{dim}", f"{dim}: {text} [mm]", low, high, round(value * 1e3, 2), 0.01
        )
    return params


def degrees_to_radians(value: float) -> float:
    """θ [deg] → [rad] (60° gives exactly math.pi / 3)."""
    return math.radians(value)
