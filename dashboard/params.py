"""The dashboard's settings: one declaration each, in the units people read.

A session keeps every setting's value in one dictionary (:func:`store`), read from the URL's
query parameters on its first run and written back to them (:func:`sync_url`) on every run,
so a link reproduces the settings. The widgets only show and change those values: a numeric
setting is a slider, or a number box to type an exact value. Because the values do not
live in the widgets, the sidebar draws only the groups that are open, which keeps a rerun
(and the browser's work for it) small. Values are converted to SI only in
:mod:`dashboard.sidebar`, exactly (through ``decimal``), so 31.42 mm becomes the same float
as 0.03142 m typed at the command line.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from decimal import Decimal
from typing import Any

import streamlit as st

import crosslink
from crosslink.presets import example_section
from crosslink.sections import SECTION_TYPES
from crosslink.uncertainty import drawing_from_text

from . import custom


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
    integer: bool = False


def to_si(value: float, factor: int) -> float:
    """``value / factor`` rounded as the decimal it shows (mm → m: factor 1000)."""
    return float(Decimal(repr(float(value))) / factor)


@dataclasses.dataclass(frozen=True)
class Choice:
    """A choice among named options (a radio or a select box), kept in the URL by name."""

    key: str
    label: str
    options: tuple[str, ...]
    default: str
    labels: dict[str, str] | None = None
    widget: str = "radio"
    horizontal: bool = False
    help: str | None = None


@dataclasses.dataclass(frozen=True)
class Flag:
    """An on/off switch, kept in the URL as ``true`` / ``false``."""

    key: str
    label: str
    default: bool
    help: str | None = None


@dataclasses.dataclass(frozen=True)
class Custom:
    """A section of one's own, kept in the URL as its text (:mod:`dashboard.custom`)."""

    key: str
    label: str
    default: str = ""


@dataclasses.dataclass(frozen=True)
class Text:
    """A line of text a core reader checks (:func:`parse`), kept in the URL as it is."""

    key: str
    label: str
    read: Callable[[str], object]
    default: str = ""
    max_chars: int = 400
    placeholder: str = ""
    help: str | None = None


Setting = Param | Choice | Flag | Custom | Text

#: Where a session keeps its settings (URL key → value, in display units).
STORE = "crosslink_settings"
#: The first run's notices about a link's settings that were not taken.
NOTICES = "crosslink_url_notices"
#: Longest piece of a link's text quoted in a notice [characters].
QUOTE_LIMIT = 40
#: Most notice lines about single keys; the rest are counted.
MAX_NOTICES = 12
#: Most unknown keys named in the notice; the rest are counted.
MAX_UNKNOWN_NAMED = 5


def parse(setting: Setting, text: str) -> float | str | bool:
    """A setting's value from its URL text; ValueError naming the valid values if invalid."""
    if isinstance(setting, Param):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not setting.low <= value <= setting.high:  # also rejects nan and ±inf
            raise ValueError(f"a number from {setting.low:g} to {setting.high:g}")
        if setting.integer and not value.is_integer():
            raise ValueError(f"a whole number from {setting.low:g} to {setting.high:g}")
        return value
    if isinstance(setting, Choice):
        if text not in setting.options:
            raise ValueError("one of " + ", ".join(setting.options))
        return text
    if isinstance(setting, Custom):
        if text:
            custom.parse(text)  # a ValueError says what is valid
        return text
    if isinstance(setting, Text):
        if len(text) > setting.max_chars:
            raise ValueError(f"text of at most {setting.max_chars} characters")
        try:
            setting.read(text)
        except crosslink.InvalidParameterError as err:
            raise ValueError(str(err)) from None
        return text
    if text.lower() not in ("true", "false"):
        raise ValueError("true or false")
    return text.lower() == "true"


def url_text(value: float | str | bool) -> str:
    """How a value reads in the URL (``2.5``, ``45``, ``true``, ``aluminium``)."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        text = repr(value)
        return text[:-2] if text.endswith(".0") else text
    return str(value)


def quote(text: str, limit: int = QUOTE_LIMIT) -> str:
    """A link's text as one short line for a text-only notice.

    Control characters (newlines among them) show as escapes, so one value cannot start
    a new line of the notice, and anything longer than ``limit`` characters is cut.
    """
    shown = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return shown if len(shown) <= limit else shown[: limit - 1] + "…"


def settings_from_url(
    raw: dict[str, list[str]],
) -> tuple[dict[str, Any], list[str], dict[str, str]]:
    """Read a link: every setting's value, notices for what was not taken, what to keep.

    Parameters
    ----------
    raw : dict
        URL key → every value the link gives it (a key may be repeated).

    Returns
    -------
    values : dict
        Every sidebar setting (its default where the link has none or an invalid one).
    notes : list of str
        Plain-text lines: one per key whose text is not valid (naming the key, the text
        and what would be valid) or that is repeated, at most :data:`MAX_NOTICES`, then
        one line counting the unknown keys. Text from the link is quoted by :func:`quote`;
        it is for a text-only element, never for markdown.
    kept : dict
        URL key → text for the keys the link should keep (valid, one value each): the
        sidebar's settings and the pages' own widget keys (:data:`PAGE_SETTINGS`).
    """
    values: dict[str, Any] = {key: s.default for key, s in SETTINGS.items()}
    notes: list[str] = []
    unknown: list[str] = []
    kept: dict[str, str] = {}
    for key, texts in raw.items():
        setting = SETTINGS.get(key) or PAGE_SETTINGS.get(key)
        if setting is None:
            unknown.append(key)
            continue
        text = texts[-1] if texts else ""
        if len(texts) > 1:
            notes.append(f"{key} is given {len(texts)} times; only the last, "
                         f"{quote(text)!r}, is read")  # fmt: skip
        try:
            value = parse(setting, text)
        except ValueError as err:
            instead = ("it is left out" if isinstance(setting, Custom | Text)
                       else f"using {url_text(setting.default)}")  # fmt: skip
            notes.append(f"{key}={quote(text)!r} is not valid here (expected {err}); {instead}")
            continue
        kept[key] = text
        if key in SETTINGS:
            values[key] = value
    if len(notes) > MAX_NOTICES:
        notes = [*notes[:MAX_NOTICES], f"and {len(notes) - MAX_NOTICES} more such keys"]
    if unknown:
        named = ", ".join(quote(k, 20) for k in unknown[:MAX_UNKNOWN_NAMED])
        more = len(unknown) - MAX_UNKNOWN_NAMED
        notes.append(
            (
                f"{len(unknown)} keys are not settings"
                if len(unknown) > 1
                else "1 key is not a setting"
            )
            + f" of this app: {named}"
            + (f" and {more} more" if more > 0 else "")
        )
    return values, notes, kept


def store() -> dict[str, Any]:
    """Return the session's settings, read from the URL on the session's first run.

    The settings live here, not in the widgets: a widget that is not drawn (its group is
    collapsed) loses its own state, but its value stays here and in the URL. On that first
    run the link is rewritten, in one message to the browser, to hold only what was taken:
    unknown keys, invalid values and repeats are dropped, so each notice is shown once.
    """
    state = st.session_state
    if STORE not in state:
        params = st.query_params
        raw = {key: params.get_all(key) for key in params}
        state[STORE], state[NOTICES], kept = settings_from_url(raw)
        if kept != {key: texts[-1] for key, texts in raw.items() if len(texts) == 1}:
            params.from_dict(kept)
    return state[STORE]


def sync_url(values: dict[str, Any]) -> None:
    """Write every setting that differs from its default into the URL; drop the others."""
    params = st.query_params
    for key, setting in SETTINGS.items():
        if values[key] == setting.default:
            if key in params:
                del params[key]
        elif params.get(key) != (text := url_text(values[key])):
            params[key] = text


def set_value(key: str, value: float | str | bool) -> None:
    """Set a setting (from a callback); its widgets follow on the next draw."""
    store()[key] = value


def _commit(widget_key: str, key: str) -> None:
    store()[key] = st.session_state[widget_key]


def _prime(widget_key: str, value: Any) -> None:
    """Give a widget the stored value before it is drawn (only when they differ)."""
    if widget_key not in st.session_state or st.session_state[widget_key] != value:
        st.session_state[widget_key] = value


def number(container: Any, p: Param, disabled: bool = False) -> float:
    """A slider, or a number box for an exact value (see :data:`EXACT`); returns the value.

    One widget per setting at a time: two synced widgets race (a click that reaches the
    server before the other widget's update came back would send its stale value).
    """
    values = store()
    value = values[p.key]
    if values[EXACT.key]:
        key = f"{p.key}__exact"
        _prime(key, value)
        container.number_input(
            p.label, p.low, p.high, step=p.step, format=p.fmt, key=key, help=p.help,
            on_change=_commit, args=(key, p.key), disabled=disabled,
        )  # fmt: skip
    else:
        _prime(p.key, value)
        container.slider(
            p.label, p.low, p.high, step=p.step, format=p.fmt, key=p.key, help=p.help,
            on_change=_commit, args=(p.key, p.key), disabled=disabled,
        )  # fmt: skip
    return float(value)


def choice(
    container: Any, c: Choice, on_change: Any = None, shown: Sequence[str] | None = None,
    labels: Mapping[str, str] | None = None,
) -> str:  # fmt: skip
    """A radio or select box showing the stored choice; returns it.

    ``shown`` narrows the options drawn (the stored choice is always among them);
    ``labels`` overrides some of their labels.
    """
    value = store()[c.key]
    _prime(c.key, value)

    def commit() -> None:
        _commit(c.key, c.key)
        if on_change is not None:
            on_change(st.session_state[c.key])

    kwargs = {"key": c.key, "on_change": commit, "help": c.help}
    names = {**(c.labels or {}), **(labels or {})}
    if names:
        kwargs["format_func"] = lambda option: names.get(option, option)
    options = c.options if shown is None else tuple(
        o for o in c.options if o in shown or o == value)  # fmt: skip
    if c.widget == "selectbox":
        container.selectbox(c.label, options, **kwargs)
    else:
        container.radio(c.label, options, horizontal=c.horizontal, **kwargs)
    return value


def text(container: Any, t: Text) -> str:
    """A text box showing the stored text; returns it."""
    value = store()[t.key]
    _prime(t.key, value)
    container.text_input(t.label, key=t.key, max_chars=t.max_chars, placeholder=t.placeholder,
                         help=t.help, on_change=_commit, args=(t.key, t.key))  # fmt: skip
    return str(value)


def flag(container: Any, f: Flag) -> bool:
    """A toggle showing the stored switch; returns it."""
    value = store()[f.key]
    _prime(f.key, value)
    container.toggle(f.label, key=f.key, help=f.help, on_change=_commit, args=(f.key, f.key))
    return bool(value)


# -- the case ----------------------------------------------------------------------------
#: Shortest motion time and link length the sliders offer (0 is never valid) [s, m].
MIN_MOTION_TIME, MIN_LINK_LENGTH = 0.05, 0.01
MOTION_TIME = Param(
    "T",
    "Motion time T [s]",
    MIN_MOTION_TIME,
    10.0,
    0.5,
    0.05,
    help="Time of the quintic move from 0 to θf.",
)
PAYLOAD = Param("payload", "Payload m_p [kg]", 0.0, 20.0, 5.0, 0.1)
GRAVITY = Param("g", "Gravity g [m/s²]", 0.0, 20.0, 9.81, 0.01)
THETA = Param("theta", "Final angle θf [deg]", -180.0, 180.0, 60.0, 1.0, "%.0f")

# -- the arm: links beyond the first, and control ------------------------------------------
LINKS = Choice(
    "links",
    "Number of links",
    ("1", "2", "3"),
    "1",
    horizontal=True,
    help="1: the paper's arm. With 2 or 3, link 1 takes each section in turn (the others "
    "fixed, as set below): what the six-section comparison means for a longer arm.",
)
#: The links after the first: section (one of the paper's six, with its sidebar
#: dimensions), length and the joint's final angle relative to the link before it.
#: Links 2 and 3 take one of the paper's six (as sized under its section) or a section of
#: one's own (by its slot's URL key, ``cs1`` …: :mod:`dashboard.custom`), of any family.
LINK_SECTIONS = {
    k: Choice(f"l{k}_sec", f"Link {k}: section", (*crosslink.PAPER_SECTIONS, *custom.KEYS),
              "solid_circle",
              labels={**{n: n.replace("_", " ") for n in crosslink.PAPER_SECTIONS},
                      **{key: f"your section {j}" for j, key in enumerate(custom.KEYS, 1)}},
              widget="selectbox",
              help="One of the paper's six, as sized under its section, or one of your own "
                   "sections (added under Your sections), of any family.")
    for k in (2, 3)
}  # fmt: skip
LINK_LENGTHS = {
    k: Param(f"l{k}_len", f"Link {k}: length [m]", MIN_LINK_LENGTH, 2.0, default, 0.01)
    for k, default in ((2, 0.4), (3, 0.3))
}
JOINT_TARGETS = {
    k: Param(f"q{k}", f"Joint {k}: final angle [deg] (from link {k - 1})", -180.0, 180.0,
             30.0, 1.0, "%.0f")
    for k in (2, 3)
}  # fmt: skip
CONTROL = Choice(
    "control",
    "Control",
    ("open-loop", "pd"),
    "open-loop",
    labels={"open-loop": "open loop (the paper)", "pd": "PD on the planned motion"},
    help="PD: u = τ_ff + Kp (q_d − q) + Kd (q̇_d − q̇), Kp = ω² M(q₀), Kd = 2ζω M(q₀), ζ = 1.",
)
BANDWIDTH = Param("bw", "PD bandwidth ω/2π [Hz]", 0.5, 20.0, 5.0, 0.1, "%.1f")
FEEDFORWARD = Flag("ff", "PD: feed-forward the nominal torque", True)
#: Every key of the arm group.
ARM_KEYS = ("links", *(s.key for d in (LINK_SECTIONS, LINK_LENGTHS, JOINT_TARGETS)
                       for s in d.values()), "control", "bw", "ff")  # fmt: skip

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
YOUNGS_TOL = Param(
    "E_tol",
    "Young's modulus E: ± [%] (0: certain)",
    0.0,
    20.0,
    0.0,
    0.1,
    help="A band on the link's E makes it an uncertain parameter (it doubles the runs). "
    "E moves the end point only through the link's deflection, so it needs the elastic "
    "link (Conventions). Default 0: E is certain, as in the paper.",
)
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
JOINT_OFFSET = Param(
    "j_off", "Joints: zero offset ± [arcsec]", 0.0, 3600.0, 0.0, 1.0, "%.0f",
    help="Every joint's calibration error: a normal band (its half-width is K σ, as every "
    "band's). Under PD a sensed angle error passes straight to the tip. 0: calibrated.",
)
#: Encoder resolutions offered [counts per turn] (0: a perfect encoder).
ENCODER_COUNTS = (0, 1024, 4096, 16384, 65536, 131072, 1048576, 8388608)
ENCODER = Choice(
    "enc", "Joints: encoder counts per turn", tuple(str(n) for n in ENCODER_COUNTS), "0",
    labels={str(n): (f"{n:,} (±{180 * 3600 / n:.3g} arcsec)" if n else "perfect")
            for n in ENCODER_COUNTS},
    widget="selectbox",
    help="Quantisation: the sensed angle is off by a uniform error within ±½ count.",
)  # fmt: skip
BACKLASH = Param(
    "backlash", "Joints: backlash dead band [arcmin]", 0.0, 60.0, 0.0, 0.1, "%.1f",
    help="The output rests anywhere within the gear's dead band: a uniform error within "
    "±½ of it (which flank the load presses against is not modelled). 0: none.",
)
DRAWING = Text(
    "drawing",
    "Bands as on the drawing (override the % above)",
    drawing_from_text,
    placeholder="dimension=IT9; link1.t=±0.05mm",
    help="KEY=TOL entries, separated by ; — KEY: dimension, length, torque, a dimension's "
    "name (t), link1.t, link1.dimension, link2.length, joint1.torque (the most specific "
    "wins); TOL: ±0.05mm, +0.05/-0.02mm, ±20um, ±0.1%, an ISO 286-1 grade IT5–IT14 (IT7: "
    "±IT/2; h7: −IT/0; H7: 0/+IT) or an ISO 2768-1 class (2768-f, -m, -c, -v). A torque "
    "band is a % of the command.",
)

# -- conventions ---------------------------------------------------------------------------
LINK_LENGTH = Param(
    "l",
    "Link length l [m]",
    MIN_LINK_LENGTH,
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
#: Estimated seconds (:mod:`crosslink.cost`) of one computation the server starts [s]:
#: half the limit, so that a computation admitted on a conservative estimate still
#: finishes within the limit on a busy machine.
BUDGET = TIME_LIMIT / 2
#: Share of the budget the probe of an arm's cost may take. A batch costs more than its
#: probe, so a probe stopped at the budget means the batch is past it. Not less: a probe's
#: wall time follows the machine's load, and at a quarter of the budget a two-link PD arm in
#: case 2 (T = 2 s, estimated 8 s, admissible) was refused on a busy machine.
PROBE_SHARE = 1.0
#: Solver presets (label → SolverOptions).
SOLVERS = {
    "DOP853, rtol 1e-12 (default)": crosslink.SolverOptions(time_limit=TIME_LIMIT),
    "RK45, rtol 1e-6": crosslink.SolverOptions("RK45", 1e-6, 1e-9, TIME_LIMIT),
    "RK45, rtol 1e-3 (MATLAB ode45 default)": crosslink.SolverOptions(
        "RK45", 1e-3, 1e-6, TIME_LIMIT
    ),
}


# -- sections (mm) -------------------------------------------------------------------------
def prefix(kind: str) -> str:
    """A family's URL prefix: the initials of its name (``hollow_circle`` → ``hc``)."""
    return "".join(word[0] for word in kind.split("_"))


def dimension_range(cls: type[crosslink.Section], dim: str) -> tuple[float, float]:
    """An input's range [mm], from what the family calls the dimension.

    A thickness 0.1–50 mm, a radius 1–100 mm, any other size 1–200 mm.
    """
    text = cls.descriptions[dim]
    if "thickness" in text:
        return 0.1, 50.0
    if "radius" in text:
        return 1.0, 100.0
    return 1.0, 200.0


def dimension_params(name: str) -> dict[str, Param]:
    """The inputs of one paper section's dimensions [mm], defaults from its Table 2."""
    section = example_section(name)
    params = {}
    for dim, value in section.dimensions.items():
        low, high = dimension_range(type(section), dim)
        text = section.descriptions[dim]
        params[dim] = Param(
            f"{prefix(name)}_{dim}", f"{dim}: {text} [mm]", low, high, round(value * 1e3, 2), 0.01
        )
    return params


#: The families one may add, in the order the form lists them (catalogue ones first).
FAMILIES = tuple(SECTION_TYPES)
#: Sections of one's own, by URL key (:mod:`dashboard.custom`).
CUSTOM = tuple(Custom(key, f"Your section {k}") for k, key in enumerate(custom.KEYS, 1))


def degrees_to_radians(value: float) -> float:
    """θ [deg] → [rad] (60° gives exactly math.pi / 3)."""
    return math.radians(value)


# -- choices and switches ------------------------------------------------------------------
EXACT = Flag(
    "exact",
    "Type exact values",
    False,
    help="Show number boxes instead of sliders, to type a value to its last digit.",
)
GRAVITY_ON = Flag("gravity_on", "Gravity on (vertical plane of motion)", True)
EQUAL_AREA = Flag(
    "equal",
    "Keep equal area",
    False,
    help="Re-solve one dimension of each section so that all six keep the common area as "
    "you move a slider.",
)
CUSTOM_EQUAL = Flag(
    "cs_equal",
    "Re-solve them to the common area",
    True,
    help="On (the default), each of your sections is compared at the paper's area (or the "
    "common area above): one dimension of it, the one its family names, is re-solved. Off, "
    "each keeps its own area; the verdict then compares only the sections of equal area and "
    "names the others with their areas.",
)
MATERIAL = Choice(
    "material",
    "Material (sets the density)",
    ("custom", *crosslink.MATERIALS),
    next(iter(crosslink.MATERIALS)),
    widget="selectbox",
)
TORQUE = Choice(
    "torque",
    "Torque error is a fraction of",
    ("relative", "peak"),
    "relative",
    labels={
        "relative": "the instantaneous torque τ_nom(t)",
        "peak": "the peak torque max|τ_nom| (pull-out)",
    },
)
COVARIANCE = Choice(
    "cov",
    "Covariance",
    ("sample", "population"),
    "sample",
    labels={"sample": "sample (N − 1)", "population": "population (N)"},
    horizontal=True,
)
AXIS = Choice(
    "axis",
    "Section direction in the plane of motion",
    ("height", "width"),
    "height",
    horizontal=True,
    help="Default: the height (b of a rectangle, h of a trapezoid) bends in the plane.",
)
SOLVER = Choice("solver", "Solver", tuple(SOLVERS), next(iter(SOLVERS)), widget="selectbox")
ELASTIC = Flag(
    "elastic",
    "Elastic link: end points include its static deflection",
    False,
    help="Off (the paper): a rigid link. On: every run's end point also sags by its own "
    "link's (an arm's: every link's) quasi-static deflection under gravity and the payload "
    "(Euler–Bernoulli).",
)

#: Every setting by its URL key, in the order the sidebar shows them.
SETTINGS: dict[str, Setting] = {
    s.key: s
    for s in (
        EXACT, MOTION_TIME, PAYLOAD, GRAVITY_ON, GRAVITY, THETA, LINKS,
        *(d[k] for k in (2, 3) for d in (LINK_SECTIONS, LINK_LENGTHS, JOINT_TARGETS)),
        CONTROL, BANDWIDTH, FEEDFORWARD,
        *(p for pair in TOLERANCES.values() for p in pair), YOUNGS_TOL, SIGMA_LEVEL,
        WORST_CASE_LEVEL, DRAWING, JOINT_OFFSET, ENCODER, BACKLASH,
        LINK_LENGTH, MATERIAL, DENSITY, TORQUE, COVARIANCE, AXIS, ELLIPSE_SCALE, SOLVER,
        ELASTIC, EQUAL_AREA, AREA, CUSTOM_EQUAL,
        *(p for name in crosslink.PAPER_SECTIONS for p in dimension_params(name).values()),
        *CUSTOM,
    )
}  # fmt: skip


# -- the pages' own widgets (kept in the URL by Streamlit: ``bind="query-params"``) -------
OVERLAY = Flag("overlay", "Overlay all sections in one plot", False)
EQUAL_AXES = Flag(
    "equal_axes",
    "Equal axis scaling (1 mm = 1 mm)",
    True,
    help="Turn off to stretch the tiny minor axis of the ellipse across the plot.",
)
SENS_LENGTH = Flag("sens_length", "Include the link length as a parameter", False)
#: Most samples one request may ask for on the shared server.
MAX_UI_SAMPLES = 100_000
SAMPLES = Choice(
    "samples",
    "Monte Carlo / Sobol' samples N",
    (*(str(2**k) for k in range(8, 17)), str(MAX_UI_SAMPLES)),
    "4096",
)
SEED = Param("seed", "Seed", 0, 2**31 - 1, 1, 1, "%d", integer=True)
EPSILON = Param("epsilon", "Distance ε from the target [mm]", 0.001, 1000.0, 1.0, 0.001, "%.3f")

POSE = Choice(
    "pose",
    "Deflection drawn",
    ("worst", "final"),
    "worst",
    labels={"worst": "arm horizontal (worst pose)", "final": "at the final angle θf"},
    horizontal=True,
)
EXAGGERATION = Param(
    "exag",
    "Deflection drawn × [–] (0: automatic)",
    0.0,
    1e6,
    0.0,
    10.0,
    "%g",
    help="How many times every deflection is magnified in the drawing; 0 picks the 1-2-5 "
    "factor that draws the largest at about a sixth of the link's length.",
)

DEVIATION = Param(
    "dev",
    "Runs' deviation drawn × [–]",
    1.0,
    1e4,
    1.0,
    1.0,
    "%g",
    help="Magnifies each worst-case run's angle from the nominal arm's in the animation, so "
    "runs a few milliradians apart can be told apart; 1 draws them as they are.",
)

#: The Design page's tabs, one per question (the open one is kept in the URL).
DESIGN_TAB = Choice(
    "question",
    "Design question",
    ("Which tolerance matters", "Best dimensions", "Pareto front", "How loose"),
    "Which tolerance matters",
)

#: The pages' widget keys that a link may carry, by URL key. Only checked here (for the
#: notices); Streamlit reads and writes them.
PAGE_SETTINGS: dict[str, Setting] = {
    s.key: s
    for s in (
        OVERLAY,
        EQUAL_AXES,
        SENS_LENGTH,
        SAMPLES,
        SEED,
        EPSILON,
        POSE,
        EXAGGERATION,
        DESIGN_TAB,
    )
}


def page_flag(container: Any, f: Flag) -> bool:
    """A page's own toggle, kept in the URL by Streamlit (``bind="query-params"``)."""
    return bool(
        container.toggle(f.label, value=f.default, key=f.key, help=f.help, bind="query-params")
    )


def page_choice(container: Any, c: Choice) -> str:
    """A page's own radio, kept in the URL by Streamlit (``bind="query-params"``)."""
    kwargs = {} if c.labels is None else {"format_func": c.labels.get}
    return str(
        container.radio(c.label, c.options, index=c.options.index(c.default), key=c.key,
                        horizontal=c.horizontal, help=c.help, bind="query-params", **kwargs)
    )  # fmt: skip


def page_number(container: Any, p: Param) -> float:
    """A page's own number box, kept in the URL by Streamlit (``bind="query-params"``)."""
    return float(
        container.number_input(p.label, p.low, p.high, p.default, step=p.step, format=p.fmt,
                               key=p.key, help=p.help, bind="query-params")
    )  # fmt: skip
