"""Design files: a study's sections, cases, materials, tolerances and conventions in TOML.

Every quantity in SI (m, kg, s, rad, kg/m³, Pa). Every table is optional except at least
one section (``paper_sections = true`` or a ``[sections.NAME]`` table) and one case
(``cases = [...]`` or a ``[[case]]`` table). The schema, by example (``examples/*.toml``)::

    paper_sections = true          # the paper's six (Table 2), besides your own
    cases = [1, 3]                 # the paper's cases by number (Table 3)

    [[case]]                       # and cases of your own (repeat the table)
    name = "slow"                  # optional
    motion_time = 2.0              # [s]
    payload_mass = 5.0             # [kg]
    gravity = 9.81                 # [m/s²]
    theta_final = 1.0471975511965976   # [rad]

    [sections.ibeam]               # one table per section; NAME is what tables call it
    family = "i_beam"              # `crosslink sections` lists the families
    b = 0.05                       # the family's dimensions [m]
    h = 0.1
    tf = 0.008
    tw = 0.005
    equal_area = "tw"              # optional: re-solve this dimension so that the area is
    area = 0.0012566370614359172   # `area` [m²] (default the paper's π·0.02² m²)

    [sections.triangle]
    family = "polygon"
    outer = [[0.0, 0.0], [0.06, 0.0], [0.03, 0.05]]   # vertices (w, v) [m]
    holes = [[[0.025, 0.01], [0.035, 0.01], [0.03, 0.02]]]
    height = 0.05                  # optional: scale the shape to this height [m]

    [options]                      # fields of StudyOptions
    link_length = 0.5              # [m]
    material = "aluminium"         # a named material (sets the density unless it is given)
    in_plane_axis = "height"
    torque_error = "relative"
    covariance = "sample"
    ellipse_scale = 3.0
    include_length_sensitivity = false
    nonlinearity_limit = 0.01
    elastic = false                # true: end positions include the link's static deflection

    [material]                     # or a material of your own (instead of options.material)
    name = "bronze"
    density = 8800.0               # [kg/m³]
    youngs_modulus = 110e9         # [Pa]
    yield_strength = 200e6         # [Pa]

    [tolerances]                   # bands as [lower, upper] fractions of nominal
    dimension = [-0.001, 0.001]
    length = [-0.001, 0.001]
    torque = [-0.002, 0.002]
    # youngs_modulus = [-0.05, 0.05]  E uncertain (default certain; needs options.elastic; one link)
    sigma_level = 3.0
    worst_case_level = 3.0
    # worst_case = ["link2.*", "joint*.torque"]  the worst case of these alone (default all)

    [tolerances.drawing]           # bands as a drawing gives them (override the fractions)
    dimension = "IT9"              # ISO 286-1 IT5–IT14 (IT9: ±IT/2; h9: -IT/0; H9: 0/+IT)
    length = "ISO 2768-m"          # ISO 2768-1 general class f, m, c or v
    link1.t = "+0.05/-0.02 mm"     # per link and dimension; also ±0.05 mm, ±20 µm, ±0.1 %

    [[tolerances.joints]]          # a joint's own angle errors (one table: every joint; or
    offset = 4.85e-5               # one per joint): zero offset ± [rad] (here 10 arcsec),
    counts = 4096                  # encoder counts per turn (0: perfect; ±½ count, uniform),
    backlash = 2.91e-4             # backlash dead band [rad] (here 1 arcmin; ±½, uniform)

    [solver]
    method = "DOP853"
    rtol = 1e-12
    atol = 1e-14
    time_limit = 60.0              # [s]
    max_steps = 200000

An arm of one to three links (:mod:`crosslink.multilink`) replaces the cases with an
``[arm]`` table; its links name sections of the file (or the paper's), and the study's
tolerances, solver and conventions come from ``[options]``, ``[tolerances]`` and
``[solver]`` as above (link length, density, material and orientation are per link)::

    [arm]
    payload_mass = 5.0             # [kg], at the last link's tip
    gravity = 9.81                 # [m/s²], along -y of the plane
    compare_link = 1               # optional: each [sections.NAME] (and the paper's six
                                   # with paper_sections = true) on link 1 in turn

    [[arm.links]]                  # base first, one table per link
    section = "hollow_trapezoid"   # a [sections.NAME] or a paper section
    length = 0.5                   # [m]
    material = "steel"             # optional, as options.material; density optional
    in_plane_axis = "height"       # optional

    [[arm.links]]
    section = "tube"
    length = 0.4

    [arm.motion]
    targets = [1.0471975511965976, 0.5235987755982988]   # final joint angles [rad]
    motion_time = 0.5              # [s]
    start = [0.0, 0.0]             # optional [rad]
    # tip = [0.6, 0.5]             # two links: a tip target [m] instead of targets,
    # elbow = "up"                 #   with the elbow up (q2 < 0) or down

    [arm.control]                  # optional; default open loop (the paper)
    kind = "pd"
    bandwidth = 31.41592653589793  # ω [rad/s]: K_p = ω² M(q0), K_d = 2ζω M(q0)
    # bandwidth_hz = 5.0           # or ω/2π [Hz], the sidebar's unit (one of the two)
    damping = 1.0                  # ζ
    feedforward = true             # add the nominal torque to the PD command

A spatial arm of one to six joints has links of standard DH rows instead of lengths, and a
gravity vector (``examples/six_axis_arm.toml``; :class:`crosslink.spatial.SectionLink`)::

    [arm]
    payload_mass = 2.0             # [kg], at the tool point (the last frame's origin)
    gravity = [0.0, 0.0, -9.81]    # [m/s²], in the base frame: a spatial arm

    [[arm.links]]
    section = "tube"
    a = 0.0                        # the DH row: a [m], alpha [rad], d [m]
    alpha = 1.5707963267948966
    d = 0.089159
    offset = 0.0                   # optional [rad]
    material = "aluminium"         # optional; density optional
    roll = 0.0                     # optional: the section's turn about the beam [rad]
    lumped = [[3.0, 0.0, 0.0, 0.0]]  # optional point masses [mass kg, x, y, z m]
    armature = 0.6                 # optional rotor inertia G² J_m [kg·m²]

Every key's kind (a number, a text, a list of numbers, a table, ...) is declared once, in
:data:`SCHEMA` (from the fields of the dataclasses each table builds: :class:`Case`,
:class:`StudyOptions`, :class:`~crosslink.materials.Material`, ...) and
:func:`section_schema` (from the section registry), and checked before any value is used.
A file is read only if it is a regular file of at most :data:`MAX_BYTES` whose arrays and
inline tables nest at most :data:`MAX_DEPTH` deep. A mistake is a :class:`DesignFileError`
naming the file, the table, the key, the value and what is valid.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import stat
import tomllib
import typing
from collections.abc import Callable, Mapping
from typing import Any, cast

from .allocate import CostModel
from .case import Case
from .control import Control, JointMotion, elbow_angles
from .drawing import format_spec
from .dynamics import SolverOptions
from .errors import CrosslinkError, InvalidParameterError
from .materials import NAMED_MATERIALS, Material
from .planar import Link, PlanarArm
from .presets import PAPER_AREA, PAPER_CASES, PAPER_SECTIONS
from .sections import SECTION_TYPES, Polygon, Section, solve_equal_area
from .spatial import DH_KEYS, SectionArm, SectionLink
from .study import StudyOptions
from .uncertainty import Band, JointErrors, Tolerances

__all__ = [
    "MAX_BYTES",
    "MAX_DEPTH",
    "REQUIRED",
    "SCHEMA",
    "ArmDesign",
    "Design",
    "DesignFileError",
    "Kind",
    "load_design",
    "read_design",
    "section_schema",
    "write_arm_design",
    "write_design",
]

#: A design file's largest size [bytes] (the examples are under 3 kB; a 500-vertex polygon
#: is about 20 kB). Larger files, and anything but a regular file, are refused unread.
MAX_BYTES = 1_000_000
#: Deepest nesting of arrays and inline tables (a polygon's holes take three levels).
MAX_DEPTH = 16


class DesignFileError(CrosslinkError):
    """A design file that cannot be read or describes an invalid study."""


# -- the schema: every key of every table, its kind, checked before any value is used ---------


@dataclasses.dataclass(frozen=True)
class Kind:
    """What a design file's value must be: its description and its check."""

    words: str
    accepts: Callable[[Any], bool]


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _is_integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _numbers(value: Any, size: int | None = None) -> bool:
    return (isinstance(value, list) and (size is None or len(value) == size)
            and all(_is_number(v) for v in value))  # fmt: skip


NUMBER = Kind("a number", _is_number)
INTEGER = Kind("an integer", _is_integer)
FLAG = Kind("true or false", lambda v: isinstance(v, bool))
TEXT = Kind("a text (in quotes)", lambda v: isinstance(v, str))
NUMBERS = Kind("a list of numbers, e.g. [1.0, 0.5]", _numbers)
TEXTS = Kind('a list of texts, e.g. ["link2.*", "joint*.torque"]',
             lambda v: isinstance(v, list) and all(isinstance(t, str) for t in v))
BAND = Kind("[lower, upper] fractions, e.g. [-0.001, 0.001]", lambda v: _numbers(v, 2))
POINT = Kind("[x, y] [m]", lambda v: _numbers(v, 2))
VECTOR = Kind("[x, y, z] [m/s²]", lambda v: _numbers(v, 3))
LUMPED = Kind("point masses [[mass, x, y, z], ...] [kg, m]",
              lambda v: isinstance(v, list) and all(_numbers(p, 4) for p in v))
VERTICES = Kind("vertices [[w, v], ...] [m]",
                lambda v: isinstance(v, list) and all(_numbers(p, 2) for p in v))
HOLES = Kind("holes [[[w, v], ...], ...] [m]",
             lambda v: isinstance(v, list) and all(VERTICES.accepts(h) for h in v))
TABLE = Kind("a table", lambda v: isinstance(v, dict))
TABLES = Kind("an array of tables [[...]]",
              lambda v: isinstance(v, list) and all(isinstance(t, dict) for t in v))
CASE_NUMBERS = Kind(f"a list of the paper's case numbers {sorted(PAPER_CASES)}",
                    lambda v: isinstance(v, list) and all(_is_integer(n) and n in PAPER_CASES
                                                          for n in v))  # fmt: skip


def _drawing_entries(v: Any) -> list[tuple[str, Any]] | None:
    """A [tolerances.drawing] table as (key, text) pairs, ``link1.t`` written bare or quoted
    (TOML reads a bare dotted key as a nested table), or None if it is not one.
    """  # noqa: D205
    if not isinstance(v, dict):
        return None
    out: list[tuple[str, Any]] = []
    for key, value in v.items():
        if isinstance(value, dict):
            out += [(f"{key}.{k}", x) for k, x in value.items()]
        else:
            out.append((key, value))
    return out if all(isinstance(x, str) for _, x in out) else None


DRAWING = Kind('a table of KEY = "TOL" (e.g. dimension = "IT9", link1.t = "±0.05 mm")',
               lambda v: _drawing_entries(v) is not None)
#: The kind of a dataclass field of each type, as a design file writes it.
_KIND_OF_TYPE: dict[Any, Kind] = {
    float: NUMBER, float | None: NUMBER, int: INTEGER, bool: FLAG, str: TEXT,
    Band: BAND, Band | None: BAND, tuple[float, ...]: NUMBERS, tuple[float, ...] | None: NUMBERS,
    tuple[str, ...] | None: TEXTS,
}  # fmt: skip


def _schema(cls: type, **given: Kind | None) -> dict[str, Kind]:
    """Each init field of a dataclass → its kind (``given`` overrides; None: not a key).

    A field of a type the table above does not know fails here, at import: a new option
    needs its design-file form decided.
    """
    hints = typing.get_type_hints(cls)
    out: dict[str, Kind] = {}
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        kind = given[f.name] if f.name in given else _KIND_OF_TYPE[hints[f.name]]
        if kind is not None:
            out[f.name] = kind
    return out


#: The largest ``bandwidth_hz`` [Hz]: Control's ω limit, 10⁴ rad/s, over 2π.
MAX_BANDWIDTH_HZ = 1e4 / (2 * math.pi)
#: StudyOptions fields that an arm gives per link, not in [options].
_PER_LINK = {"link_length", "density", "material", "in_plane_axis"}
SCHEMA: dict[str, dict[str, Kind]] = {
    "the top level": {"paper_sections": FLAG, "cases": CASE_NUMBERS, "case": TABLES,
                      "sections": TABLE, "options": TABLE, "material": TABLE,
                      "tolerances": TABLE, "solver": TABLE, "arm": TABLE, "cost": TABLE},
    "[[case]]": _schema(Case),
    "[options]": _schema(StudyOptions, tolerances=None, solver=None, material=TEXT),
    "[material]": _schema(Material),
    "[tolerances]": _schema(Tolerances, drawing=DRAWING, joints=TABLES),
    "[[tolerances.joints]]": _schema(JointErrors),
    "[solver]": _schema(SolverOptions),
    "[arm]": {**_schema(PlanarArm, links=TABLES), "compare_link": INTEGER, "motion": TABLE,
              "control": TABLE},
    "[[arm.links]]": _schema(Link, section=TEXT, material=TEXT),
    "[arm] (spatial)": {**_schema(SectionArm, links=TABLES, gravity=VECTOR),
                        "compare_link": INTEGER, "motion": TABLE, "control": TABLE},
    "[[arm.links]] (spatial)": _schema(SectionLink, section=TEXT, material=TEXT,
                                       lumped=LUMPED),
    "[arm.motion]": {**_schema(JointMotion), "tip": POINT, "elbow": TEXT},
    "[arm.control]": {**_schema(Control), "bandwidth_hz": NUMBER},
    "[cost]": {"model": TEXT, "rate": NUMBER, "grades": TABLE},
}  # fmt: skip
"""Every table's keys and their kinds; a section's table is :func:`section_schema`'s."""
#: The keys a table must give (fields without a default); the others have defaults.
REQUIRED: dict[str, tuple[str, ...]] = {
    "[material]": tuple(f.name for f in dataclasses.fields(Material)
                        if f.default is dataclasses.MISSING),
}  # fmt: skip


def section_schema(family: str) -> dict[str, Kind]:
    """The keys of a ``[sections.NAME]`` table of ``family`` and their kinds."""
    cls = SECTION_TYPES[family]
    dims = (_schema(cls, outer=VERTICES, holes=HOLES) if cls is Polygon
            else {name: NUMBER for name in cls.dimension_names()})  # fmt: skip
    return {"family": TEXT, **dims, "equal_area": TEXT, "area": NUMBER}


def _shown(value: Any, limit: int = 60) -> str:
    """A value for a message: its repr, cut at ``limit`` characters."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _fail(where: str, table: str, detail: str) -> DesignFileError:
    return DesignFileError(f"{where}: {table}: {detail}")


def _checked(where: str, table: str, data: Any, schema: Mapping[str, Kind]) -> dict[str, Any]:
    """``data`` checked against ``schema``: a table, no unknown key, every value its kind,
    every key of :data:`REQUIRED` given.
    """  # noqa: D205
    if not isinstance(data, dict):
        raise _fail(where, table, f"must be a table, not {_shown(data)}")
    unknown = sorted(set(data) - set(schema))
    if unknown:
        raise _fail(where, table, f"unknown key {_shown(unknown[0])}; valid keys: "
                    + ", ".join(sorted(schema)))  # fmt: skip
    for key, value in data.items():
        if not schema[key].accepts(value):
            raise _fail(where, table, f"{key} = {_shown(value)} is invalid: must be "
                        f"{schema[key].words}")  # fmt: skip
    missing = [key for key in REQUIRED.get(table.split(" #")[0], ()) if key not in data]
    if missing:
        raise _fail(where, table, f"{missing[0]} is missing: {table} needs "
                    + ", ".join(REQUIRED[table.split(' #')[0]]))  # fmt: skip
    return data


def _build(where: str, table: str, make: Any, *args: Any, **kwargs: Any) -> Any:
    """``make(*args, **kwargs)``, with its error placed in the file."""
    try:
        return make(*args, **kwargs)
    except CrosslinkError as err:
        raise _fail(where, table, str(err)) from None


@dataclasses.dataclass(frozen=True)
class ArmDesign:
    """An ``[arm]`` table: arguments for :func:`crosslink.multilink.run_arm_study`, or a
    spatial arm's for :meth:`crosslink.model.UncertainArm.spatial`.

    ``compare`` holds the sections that link ``compare_link`` takes in turn (every named
    section of the file), or is empty for one study of the arm as given.
    """  # noqa: D205

    arm: PlanarArm | SectionArm
    motion: JointMotion
    control: Control
    compare_link: int | None
    compare: dict[str, Section]


@dataclasses.dataclass(frozen=True)
class Design:
    """What a design file describes: arguments for :func:`crosslink.run_study`, or an arm."""

    sections: dict[str, Section]
    cases: dict[str, Case]
    options: StudyOptions
    arm: ArmDesign | None = None
    cost: CostModel | None = None
    """The ``[cost]`` table: the allocation's cost model (``allocate``, ``answer``)."""


# -- reading --------------------------------------------------------------------------------


def _depth(text: str) -> int:
    """The deepest nesting of ``[`` and ``{`` in TOML text, strings and comments skipped.

    One pass, no recursion: Python's TOML reader recurses once per level and a file of
    ``[[[[…`` about 500 deep ended it with a RecursionError.
    """
    depth = deepest = i = 0
    n = len(text)
    while i < n:
        c = text[i]
        if c == "#":
            end = text.find("\n", i)
            i = n if end < 0 else end
        elif c in "\"'":
            quote = c * 3 if text.startswith(c * 3, i) else c
            i += len(quote)
            while i < n and not text.startswith(quote, i):
                i += 2 if c == '"' and text[i] == "\\" else 1  # a basic string's escape
                if len(quote) == 1 and i < n and text[i] == "\n":
                    break  # an unclosed one-line string: the TOML reader will say so
            i += len(quote)
            while len(quote) == 3 and i < n and text[i] == c:  # up to two more quotes
                i += 1
        else:
            if c in "[{":
                depth += 1
                deepest = max(deepest, depth)
            elif c in "]}":
                depth -= 1
            i += 1
    return deepest


def load_design(path: str | os.PathLike[str]) -> Design:
    """Read and check a design file.

    Only a regular file of at most :data:`MAX_BYTES` is read: a device, a pipe or a
    directory is refused without reading it (``/dev/zero`` grew the process to 6 GB and a
    FIFO blocked for ever before).

    Raises
    ------
    DesignFileError
        If ``path`` is not a path, the file cannot be read, is not a regular file, is
        larger than :data:`MAX_BYTES`, is not TOML, or describes an invalid study; the
        message names the file, the table and the key.
    """
    if not isinstance(path, str | os.PathLike):
        raise DesignFileError(f"design file = {_shown(path)} is invalid: must be a path "
                              "(str or os.PathLike)")  # fmt: skip
    where = os.fsdecode(path)
    try:
        # non-blocking: opening a FIFO with no writer waits for one otherwise
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as err:
        raise DesignFileError(f"{where}: cannot be read ({err.strerror})") from None
    info = os.fstat(fd)
    if not stat.S_ISREG(info.st_mode) or info.st_size > MAX_BYTES:
        os.close(fd)
        if not stat.S_ISREG(info.st_mode):
            raise DesignFileError(f"{where}: cannot be read: not a regular file (a design "
                                  "file is a TOML text file)")  # fmt: skip
        raise DesignFileError(f"{where}: cannot be read: {info.st_size:,} bytes, more than a "
                              f"design file's {MAX_BYTES:,}")  # fmt: skip
    with os.fdopen(fd, "rb") as f:
        try:
            data = f.read(MAX_BYTES + 1)
        except OSError as err:
            raise DesignFileError(f"{where}: cannot be read ({err.strerror})") from None
    if len(data) > MAX_BYTES:  # it grew while we read it
        raise DesignFileError(f"{where}: cannot be read: more than {MAX_BYTES:,} bytes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise DesignFileError(f"{where}: cannot be read: not UTF-8 text ({err.reason} at "
                              f"byte {err.start})") from None  # fmt: skip
    return read_design(text, where)


def read_design(text: str, where: str = "<design>") -> Design:
    """:func:`load_design` on the text of a file; ``where`` names it in errors.

    Raises
    ------
    DesignFileError
        If ``text`` is not a text, is longer than :data:`MAX_BYTES` characters, nests
        deeper than :data:`MAX_DEPTH`, is not TOML, or describes an invalid study.
    """
    if not isinstance(where, str):
        where = _shown(where)
    if not isinstance(text, str):
        raise DesignFileError(f"{where}: the design = {_shown(text)} is invalid: must be "
                              "the text of a TOML file (str)")  # fmt: skip
    if len(text) > MAX_BYTES:
        raise DesignFileError(f"{where}: {len(text):,} characters, more than a design file's "
                              f"{MAX_BYTES:,}")  # fmt: skip
    depth = _depth(text)
    if depth > MAX_DEPTH:
        raise DesignFileError(f"{where}: arrays or tables nested {depth} deep, more than a "
                              f"design file's {MAX_DEPTH}")  # fmt: skip
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise DesignFileError(f"{where}: not valid TOML: {err}") from None
    except RecursionError:  # pragma: no cover - MAX_DEPTH is far below the reader's limit
        raise DesignFileError(f"{where}: nested too deeply to read") from None
    _checked(where, "the top level", data, SCHEMA["the top level"])
    cost = _read_cost(where, data)
    if "arm" in data:
        return dataclasses.replace(_read_arm_design(where, data), cost=cost)
    return Design(_read_sections(where, data), _read_cases(where, data),
                  _read_options(where, data), cost=cost)  # fmt: skip


def _read_cost(where: str, data: dict[str, Any]) -> CostModel | None:
    """The ``[cost]`` table: ``model`` (reciprocal or exponential), ``rate`` and a
    ``[cost.grades]`` table of a cost per ISO 286-1 grade (``IT7 = 5.0``).
    """  # noqa: D205
    if "cost" not in data:
        return None
    spec = _checked(where, "[cost]", data["cost"], SCHEMA["[cost]"])
    return _build(where, "[cost]", CostModel, spec.get("model", "reciprocal"),
                  spec.get("rate", 1.0), spec.get("grades"))  # fmt: skip


def _is_spatial(arm: dict[str, Any]) -> bool:
    """Whether an ``[arm]`` table is a spatial arm's: gravity a vector, or links of DH rows."""
    links = arm.get("links")
    rows = isinstance(links, list) and any(isinstance(k, dict) and set(DH_KEYS) & set(k)
                                           for k in links)  # fmt: skip
    return isinstance(arm.get("gravity"), list) or rows


def _read_arm_design(where: str, data: dict[str, Any]) -> Design:
    """A design whose ``[arm]`` table describes a planar arm of one to three links, or a
    spatial one of one to six (its links' DH rows, its gravity a vector).
    """  # noqa: D205
    for key in ("cases", "case"):
        if key in data:
            raise _fail(where, key, "is left out with [arm]: the arm's [arm.motion] is its case")
    raw = data["arm"]
    spec = _checked(where, "[arm]", raw, SCHEMA["[arm] (spatial)" if isinstance(raw, dict)
                                             and _is_spatial(raw) else "[arm]"])  # fmt: skip
    for key in sorted(_PER_LINK & set(_checked(where, "[options]", data.get("options", {}),
                                             SCHEMA["[options]"]))):  # fmt: skip
        raise _fail(where, "[options]", f"{key} is given per link in [[arm.links]], not here")
    sections = _read_sections(where, data) if (data.get("sections") or
                                               data.get("paper_sections")) else {}  # fmt: skip
    known = {**PAPER_SECTIONS, **sections}
    links = spec.get("links")
    spatial = _is_spatial(spec)
    if not links:
        raise _fail(where, "[[arm.links]]", "none given: add one [[arm.links]] table per link, "
                    f"base first (1 to {6 if spatial else 3})")  # fmt: skip
    built: list[Any] = []
    for k, link in enumerate(links, start=1):
        table = f"[[arm.links]] #{k}"
        _checked(where, table, link, SCHEMA["[[arm.links]] (spatial)" if spatial
                                             else "[[arm.links]]"])  # fmt: skip
        name = link.get("section")
        if name not in known:
            raise _fail(where, table, f"section = {_shown(name)} is invalid: must be a "
                        "[sections.NAME] of this file or a paper section: "
                        + ", ".join(known))  # fmt: skip
        args = {key: v for key, v in link.items() if key != "section"}
        if spatial:
            missing = [key for key in DH_KEYS if key not in args]
            if missing:
                raise _fail(where, table, f"{missing[0]} is missing: a spatial arm's link "
                            "gives its DH row a [m], alpha [rad] and d [m]")  # fmt: skip
            args["lumped"] = tuple((m, (x, y, z)) for m, x, y, z in args.get("lumped", ()))
            built.append(_build(where, table, SectionLink, section=known[name], **args))
        else:
            built.append(_build(where, table, Link, known[name], **args))
    arm_args = {key: spec[key] for key in ("payload_mass", "gravity") if key in spec}
    arm: PlanarArm | SectionArm = _build(where, "[arm]", SectionArm if spatial else PlanarArm,
                                         tuple(built), **arm_args)  # fmt: skip
    motion_spec = dict(_checked(where, "[arm.motion]", spec.get("motion", {}),
                              SCHEMA["[arm.motion]"]))  # fmt: skip
    if "tip" in motion_spec:
        if "targets" in motion_spec or not isinstance(arm, PlanarArm) or arm.n != 2:
            raise _fail(where, "[arm.motion]", "tip = [x, y] is for a two-link arm, instead of "
                        "targets")  # fmt: skip
        tip = motion_spec.pop("tip")
        elbow = motion_spec.pop("elbow", "up")
        lengths = (arm.links[0].length, arm.links[1].length)
        motion_spec["targets"] = _build(where, "[arm.motion]", elbow_angles, lengths, *tip, elbow)
    elif "elbow" in motion_spec:
        raise _fail(where, "[arm.motion]", "elbow is given without tip")
    if "targets" not in motion_spec:
        raise _fail(where, "[arm.motion]", f"targets is missing: give {arm.n} joint angles "
                    "[rad] (or, for two links, tip = [x, y] [m])")  # fmt: skip
    motion = _build(where, "[arm.motion]", JointMotion, **motion_spec)
    if motion.n != arm.n:
        raise _fail(where, "[arm.motion]", f"targets has {motion.n} angles for {arm.n} links")
    control_spec = dict(_checked(where, "[arm.control]", spec.get("control", {}),
                               SCHEMA["[arm.control]"]))  # fmt: skip
    if "bandwidth_hz" in control_spec:
        if "bandwidth" in control_spec:
            raise _fail(where, "[arm.control]", "give bandwidth [rad/s] or bandwidth_hz [Hz], "
                        "not both")  # fmt: skip
        hz = control_spec.pop("bandwidth_hz")
        if not (math.isfinite(hz) and 0 < hz <= MAX_BANDWIDTH_HZ):
            raise _fail(where, "[arm.control]", f"bandwidth_hz = {_shown(hz)} is invalid: must "
                        f"be in (0, {MAX_BANDWIDTH_HZ!r}] Hz, ω/2π")  # fmt: skip
        control_spec["bandwidth"] = 2 * math.pi * hz
    control = _build(where, "[arm.control]", Control, **control_spec)
    compare_link = spec.get("compare_link")
    if compare_link is not None:
        if compare_link not in range(1, arm.n + 1):
            raise _fail(where, "[arm]", f"compare_link = {compare_link!r} is invalid: must be a "
                        f"link number from 1 to {arm.n}")  # fmt: skip
        if not sections:
            raise _fail(where, "[arm]", "compare_link needs sections to compare: set "
                        "paper_sections = true or add [sections.NAME] tables")  # fmt: skip
    options = _read_options(where, {k: v for k, v in data.items() if k != "arm"})
    compare = sections if compare_link is not None else {}
    return Design(sections, {}, options, ArmDesign(arm, motion, control, compare_link, compare))


def _read_sections(where: str, data: dict[str, Any]) -> dict[str, Section]:
    sections: dict[str, Section] = {}
    if data.get("paper_sections", False):
        sections.update(PAPER_SECTIONS)
    for name, spec in data.get("sections", {}).items():
        table = f"[sections.{name}]"
        if name in sections:
            raise _fail(where, table, f"the name {_shown(name)} is taken by a paper section")
        if not isinstance(spec, dict):
            raise _fail(where, table, f"must be a table, not {_shown(spec)}")
        family = spec.get("family")
        if not isinstance(family, str) or family not in SECTION_TYPES:
            raise _fail(where, table, f"family = {_shown(family)} is invalid: must be one of "
                        + ", ".join(SECTION_TYPES))  # fmt: skip
        cls = SECTION_TYPES[family]
        _checked(where, table, spec, section_schema(family))
        if cls is Polygon:
            args = {k: spec[k] for k in ("outer", "holes", "height") if k in spec}
            if "outer" not in args:
                raise _fail(where, table, "outer is missing: give the vertices [[w, v], ...]")
        else:
            missing = [d for d in cls.dimension_names() if d not in spec]
            if missing:
                raise _fail(where, table, f"{missing[0]} is missing: {family} needs "
                            + ", ".join(cls.dimension_names()) + " [m]")  # fmt: skip
            args = {k: spec[k] for k in cls.dimension_names()}
        section = _build(where, table, cls, **args)
        if "equal_area" in spec:
            free = spec["equal_area"]
            if free not in cls.dimension_names():
                raise _fail(where, table, f"equal_area = {_shown(free)} is invalid: must be "
                            "the dimension to re-solve, one of "
                            + ", ".join(cls.dimension_names()))  # fmt: skip
            section = _build(where, table, solve_equal_area, section,
                             spec.get("area", PAPER_AREA), free)  # fmt: skip
        elif "area" in spec:
            raise _fail(where, table, "area is given without equal_area (the dimension to solve)")
        sections[name] = section
    if not sections:
        raise _fail(where, "sections", "none given: set paper_sections = true or add "
                    "[sections.NAME] tables")  # fmt: skip
    return sections


def _read_cases(where: str, data: dict[str, Any]) -> dict[str, Case]:
    from .presets import case_label

    cases: dict[str, Case] = {}
    for n in data.get("cases", []):
        if str(n) in cases:
            raise _fail(where, "cases", f"case {n} is listed twice")
        cases[str(n)] = PAPER_CASES[n]
    for k, spec in enumerate(data.get("case", []), start=1):
        table = f"[[case]] #{k}"
        _checked(where, table, spec, SCHEMA["[[case]]"])
        case = _build(where, table, Case, **spec)
        label = case_label(case)
        if label in cases:
            raise _fail(where, table, f"it is the same case as {label!r}; give it a name")
        cases[label] = case
    if not cases:
        raise _fail(where, "cases", "none given: set cases = [1, ...] or add [[case]] tables")
    return cases


def _read_options(where: str, data: dict[str, Any]) -> StudyOptions:
    options = dict(_checked(where, "[options]", data.get("options", {}), SCHEMA["[options]"]))
    if "material" in data:
        if "material" in options:
            raise _fail(where, "[material]", "give either [material] or options.material")
        spec = _checked(where, "[material]", data["material"], SCHEMA["[material]"])
        options["material"] = _build(where, "[material]", Material, **spec)
    chosen = options.get("material", "steel")
    if isinstance(chosen, str) and chosen not in NAMED_MATERIALS:
        raise _fail(where, "[options]", f"material = {_shown(chosen)} is invalid: must be one "
                    "of " + ", ".join(NAMED_MATERIALS) + " (or a [material] table)")  # fmt: skip
    if "density" not in options:
        mat = chosen if isinstance(chosen, Material) else NAMED_MATERIALS[chosen]
        options["density"] = mat.density
    if "tolerances" in data:
        spec = dict(_checked(where, "[tolerances]", data["tolerances"], SCHEMA["[tolerances]"]))
        for key, value in spec.items():
            if BAND is SCHEMA["[tolerances]"][key]:
                spec[key] = _build(where, "[tolerances]", Band, *value)
        if "drawing" in spec:
            spec["drawing"] = _drawing_entries(spec["drawing"])
        if "joints" in spec:
            table = "[[tolerances.joints]]"
            spec["joints"] = tuple(
                _build(where, f"{table} #{k}", JointErrors,
                       **_checked(where, f"{table} #{k}", j, SCHEMA[table]))
                for k, j in enumerate(spec["joints"], 1))  # fmt: skip
        options["tolerances"] = _build(where, "[tolerances]", Tolerances, **spec)
    if "solver" in data:
        spec = _checked(where, "[solver]", data["solver"], SCHEMA["[solver]"])
        options["solver"] = _build(where, "[solver]", SolverOptions, **spec)
    return _build(where, "[options]", StudyOptions, **options)


def _toml(value: Any) -> str:
    """One TOML value: floats exactly (``repr`` reads back bit for bit), strings quoted."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InvalidParameterError("design value", value, "a finite number")
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        # A JSON string is a TOML basic string, except that TOML also forbids a raw DEL
        # (U+007F), which JSON leaves as it is (a fuzzed section name found it).
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise TypeError(f"no TOML for {value!r}")  # pragma: no cover - only our own types


def _table(header: str, fields: Mapping[str, Any]) -> list[str]:
    return ["", header, *(f"{key} = {_toml(value)}" for key, value in fields.items())]


def write_design(
    sections: Mapping[str, Section], cases: Mapping[str, Case], options: StudyOptions
) -> str:
    """The design file (TOML) of a study: :func:`read_design` gives the same study back.

    Every section is written with its family and its dimensions (a polygon with its
    vertices), every case as a ``[[case]]`` table named as tables name it, and every
    option, so ``crosslink study --design FILE`` computes exactly what
    ``run_study(sections, cases, options)`` does: floats are written by ``repr``, which
    reads back bit for bit.

    Parameters
    ----------
    sections : mapping
        Name → :class:`~crosslink.Section`.
    cases : mapping
        Name → :class:`~crosslink.Case` (the name is what the CSV's ``case`` column says).
    options : StudyOptions

    Raises
    ------
    InvalidParameterError
        For an empty ``sections`` or ``cases``, or something that is not a section, case
        or StudyOptions.
    """
    if not isinstance(options, StudyOptions):
        raise InvalidParameterError("options", options, "a StudyOptions")
    for what, items, cls in (("sections", sections, Section), ("cases", cases, Case)):
        if not isinstance(items, Mapping) or not items:
            raise InvalidParameterError(
                what, items, f"a non-empty mapping of names to {cls.__name__}"
            )
        for name, item in items.items():
            if not isinstance(item, cls):
                raise InvalidParameterError(f"{what}[{name!r}]", item, f"a {cls.__name__}")
    lines = ["# A crosslink design (SI units): crosslink study --design THIS_FILE"]
    lines += _section_tables(sections)
    for name, case in cases.items():
        fields = {"name": name, **{f.name: getattr(case, f.name) for f in dataclasses.fields(case)
                                   if f.name != "name"}}  # fmt: skip
        lines += _table("[[case]]", fields)
    return "\n".join(lines + _option_tables(options)) + "\n"


def _section_tables(sections: Mapping[str, Section]) -> list[str]:
    lines: list[str] = []
    for name, section in sections.items():
        if isinstance(section, Polygon):
            fields: dict[str, Any] = {"family": section.kind, "outer": section.outer}
            if section.holes:
                fields["holes"] = section.holes
            fields["height"] = section.height
        else:
            fields = {"family": section.kind, **section.dimensions}
        lines += _table(f"[sections.{_toml(name)}]", fields)
    return lines


def _option_tables(options: StudyOptions, per_link: bool = False) -> list[str]:
    """[options], [material], [tolerances] and [solver]; an arm's without the per-link ones."""
    lines: list[str] = []
    chosen = options.material
    skip = {"tolerances", "solver", "material", *(_PER_LINK if per_link else ())}
    plain = {f.name: getattr(options, f.name) for f in dataclasses.fields(options)
             if f.name not in skip}  # fmt: skip
    if isinstance(chosen, str) and not per_link:
        plain["material"] = chosen
    lines += _table("[options]", plain)
    if isinstance(chosen, Material) and not per_link:
        lines += _table("[material]", dataclasses.asdict(chosen))
    tol = options.tolerances
    bands = {f.name: getattr(tol, f.name) for f in dataclasses.fields(tol)}
    drawing = bands.pop("drawing")
    joints = bands.pop("joints")
    lines += _table("[tolerances]", {key: [v.lower, v.upper] if isinstance(v, Band) else v
                                     for key, v in bands.items() if v is not None})  # fmt: skip
    if drawing:
        lines += ["", "[tolerances.drawing]",
                  *(f"{_toml(key)} = {_toml(format_spec(spec))}" for key, spec in drawing)]
    for joint in joints:
        lines += _table("[[tolerances.joints]]", dataclasses.asdict(joint))
    lines += _table("[solver]", dataclasses.asdict(options.solver))
    return lines


def write_arm_design(
    arm: PlanarArm,
    motion: JointMotion,
    options: StudyOptions,
    control: Control | None = None,
    compare: Mapping[str, Section] | None = None,
    compare_link: int = 1,
) -> str:
    """The design file (TOML) of an arm's study: :func:`read_design` gives it back.

    With ``compare`` (name → section), each of them on link ``compare_link`` in turn
    (:func:`crosslink.multilink.compare_link_sections`); without, the one arm. Every
    link's section is written as a ``[sections.NAME]`` table (the compared one's name
    where it is one of them, else ``linkK``), so ``crosslink study --design FILE``
    computes what the API does, bit for bit.

    Raises
    ------
    InvalidParameterError
        For something that is not an arm, motion, options or control, a link whose
        material is not a named one, a ``compare_link`` not in 1 to n, or (with
        ``compare``) another link whose section is not one of the compared.
    """
    ctrl = Control() if control is None else control
    for name, value, cls in (
        ("arm", arm, PlanarArm),
        ("motion", motion, JointMotion),
        ("options", options, StudyOptions),
        ("control", ctrl, Control),
    ):
        if not isinstance(value, cls):
            raise InvalidParameterError(name, value, f"a {cls.__name__}")  # fmt: skip
    compare = dict(compare or {})
    if compare and (isinstance(compare_link, bool) or compare_link not in range(1, arm.n + 1)):
        raise InvalidParameterError("compare_link", compare_link, f"a link from 1 to {arm.n}")
    sections = dict(compare)
    link_names = []
    for k, link in enumerate(arm.links, 1):
        if not isinstance(link.material, str):
            raise InvalidParameterError(
                f"link {k}: material",
                link.material,
                "a named material (" + ", ".join(NAMED_MATERIALS) + ")",
            )
        name = next((n for n, sec in sections.items() if sec == link.section), None)
        if compare and k == compare_link:
            name = name or next(iter(compare))  # its section is replaced in turn anyway
        elif compare and name is None:
            # the file's sections are what link `compare_link` takes in turn: one more
            # would be compared too
            raise InvalidParameterError(
                f"link {k}: section", link.section.kind,
                "one of the compared sections (a file's [sections.NAME] are all compared)",
            )  # fmt: skip
        name = name or f"link{k}"
        sections.setdefault(name, link.section)
        link_names.append(name)
    lines = ["# A crosslink arm design (SI units): crosslink study --design THIS_FILE"]
    lines += _section_tables(sections)
    head: dict[str, Any] = {"payload_mass": arm.payload_mass, "gravity": arm.gravity}
    if compare:
        head["compare_link"] = compare_link
    lines += _table("[arm]", head)
    for name, link in zip(link_names, arm.links, strict=True):
        lines += _table("[[arm.links]]", {"section": name, "length": link.length,
                                          "material": link.material, "density": link.density,
                                          "in_plane_axis": link.in_plane_axis})  # fmt: skip
    start = cast("tuple[float, ...]", motion.start)  # never None after JointMotion's checks
    lines += _table("[arm.motion]", {"targets": list(motion.targets),
                                     "motion_time": motion.motion_time,
                                     "start": list(start)})  # fmt: skip
    lines += _table("[arm.control]", dataclasses.asdict(ctrl))
    return "\n".join(lines + _option_tables(options, per_link=True)) + "\n"
