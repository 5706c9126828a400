"""Sections of your own on the dashboard: one line of text each, kept in the page's address.

A section of any registered family (:data:`crosslink.sections.SECTION_TYPES`) is written
``FAMILY;NAME;DIM=VALUE;...`` with its dimensions in millimetres, e.g.
``i_beam;I 100;b=50;h=100;tf=8;tw=5``; a polygon as
``polygon;NAME;outer=W V,W V,...;hole=W V,...`` with its vertices (w, v) in millimetres and
one ``hole=`` per hole. The text is what the URL keeps (:data:`KEYS`) and the section is
built from it alone, so a link rebuilds exactly the section that was on screen. Millimetres
become metres through ``decimal`` (:func:`dashboard.params.to_si`), as the sliders do.

Limits, checked before any work: :data:`MAX_TEXT` characters, numbers within
±:data:`MAX_MM` mm, and a polygon's own limits (:data:`crosslink.sections.MAX_HOLES` holes,
:data:`~crosslink.sections.MAX_TOTAL_VERTICES` vertices in all). A text is parsed once per
server process (:func:`parse` keeps the last :data:`CACHED` texts' sections or errors), not
on every rerun.

No Streamlit here: the sidebar (:mod:`dashboard.sidebar`) draws the form.
"""

from __future__ import annotations

import csv
import decimal
import functools
import io
import re
from collections.abc import Iterable, Mapping, Sequence
from decimal import Decimal, InvalidOperation
from typing import cast

import crosslink
from crosslink.sections import MAX_HOLES, MAX_VERTICES, SECTION_TYPES, Polygon, Section

#: Most sections of one's own at a time (each adds its runs to every page's study).
MAX_CUSTOM = 6
#: The URL keys that hold them, in the order they are shown.
KEYS = tuple(f"cs{k}" for k in range(1, MAX_CUSTOM + 1))
#: Longest accepted name [characters].
MAX_NAME = 30
#: Longest accepted text of one section [characters] (a 500-vertex polygon fits).
MAX_TEXT = 12_000
#: How one section's text reads, for messages.
FORMAT = "FAMILY;NAME;DIM=VALUE;… in mm (e.g. i_beam;I 100;b=50;h=100;tf=8;tw=5)"
#: Largest size or coordinate accepted [mm] (a kilometre; a section's own limits are tighter).
MAX_MM = Decimal(10**6)
#: Texts whose parsed section (or error) a server process keeps.
CACHED = 256


def _q(text: str, limit: int = 30) -> str:
    """A piece of the user's text for a message: quoted, cut at ``limit`` characters."""
    text = text.strip()
    return repr(text if len(text) <= limit else text[: limit - 1] + "…")


def _mm(text: str, what: str) -> float:
    """A millimetre value's text → metres, exactly as the sliders convert.

    The value's range is checked before any arithmetic: ``1e999999999`` overflowed the
    division by 1000 (an uncaught ``decimal.Overflow``, found by a fuzzed link).
    """
    try:
        value = Decimal(text.strip())
    except InvalidOperation:
        raise ValueError(f"a number in mm for {what}, not {_q(text)}") from None
    if not value.is_finite() or value.copy_abs() > MAX_MM:  # copy_abs: no rounding
        raise ValueError(f"a number in mm from {-MAX_MM} to {MAX_MM} for {what}, "
                         f"not {_q(text)}")  # fmt: skip
    with decimal.localcontext() as exact:  # a tiny value may round to 0, never trap
        exact.traps[decimal.Underflow] = exact.traps[decimal.Subnormal] = False
        return float(value / 1000)


def check_name(name: str) -> str:
    """The stripped name; ValueError saying what a valid name is."""
    name = name.strip() if isinstance(name, str) else ""
    if not name or len(name) > MAX_NAME or not name.isprintable() or ";" in name:
        raise ValueError(f"a name of 1 to {MAX_NAME} printable characters without ';'")
    return name


def _ring(text: str, what: str) -> tuple[tuple[float, float], ...]:
    points = []
    for pair in text.split(","):
        parts = pair.split()
        if len(parts) != 2:
            raise ValueError(f"{what} as 'W V' pairs in mm separated by commas, not {_q(pair)}")
        points.append((_mm(parts[0], what), _mm(parts[1], what)))
    if not 3 <= len(points) <= MAX_VERTICES:
        raise ValueError(f"{what} with 3 to {MAX_VERTICES} vertices (it has {len(points)})")
    return tuple(points)


def parse(text: str) -> tuple[str, Section]:
    """The name and section a text describes (kept for the next call with the same text).

    Raises
    ------
    ValueError
        Saying what would be valid: the format, the family, a dimension or the section's
        own rule (e.g. a flange thicker than half the height), in mm where it is a size.
    """
    if not isinstance(text, str) or len(text) > MAX_TEXT:
        raise ValueError(f"at most {MAX_TEXT} characters: {FORMAT}")
    outcome = _parsed(text)
    if isinstance(outcome, str):
        raise ValueError(outcome)
    return outcome


@functools.lru_cache(maxsize=CACHED)
def _parsed(text: str) -> tuple[str, Section] | str:
    """:func:`parse`'s answer for one text: (name, section), or the error's message."""
    try:
        return _parse(text)
    except ValueError as err:
        return str(err)


def _parse(text: str) -> tuple[str, Section]:
    fields = text.split(";")
    if len(fields) < 3:
        raise ValueError(FORMAT)
    family, name, items = fields[0].strip(), check_name(fields[1]), fields[2:]
    if family not in SECTION_TYPES:
        raise ValueError("a family among " + ", ".join(SECTION_TYPES))
    cls = SECTION_TYPES[family]
    pairs = []
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"DIM=VALUE items after the name, not {_q(item)}")
        pairs.append((key.strip(), value))
    try:
        if cls is Polygon:
            if sum(k == "hole" for k, _ in pairs) > MAX_HOLES:
                raise ValueError(f"a polygon with at most {MAX_HOLES} holes")
            outer = [v for k, v in pairs if k == "outer"]
            holes = [_ring(v, f"hole {n}") for n, v in enumerate((v for k, v in pairs
                                                                  if k == "hole"), 1)]  # fmt: skip
            other = [k for k, _ in pairs if k not in ("outer", "hole")]
            if len(outer) != 1 or other:
                raise ValueError("one outer=W V,W V,… (mm) and any number of hole=… items")
            section: Section = Polygon(outer=_ring(outer[0], "the outline"), holes=tuple(holes))
        else:
            names = cls.dimension_names()
            given = dict(pairs)
            if sorted(given) != sorted(names) or len(pairs) != len(names):
                raise ValueError(f"{family} with each of {', '.join(names)} once, in mm")
            section = cls(**{k: _mm(given[k], k) for k in names})
    except crosslink.CrosslinkError as err:
        raise ValueError(f"a valid {cls.label} ({in_mm(err).rstrip('.')})") from None
    return name, section


_NUMBER = r"(-?\d+(?:\.\d*)?(?:[eE][+-]?\d+)?)"
_METRES = re.compile(rf"(?<![\w.]){_NUMBER} m(²?)(?![³\w])")
#: "(0, 0.028) m" and "0.00026 to 0.0028 m²": both ends take the unit.
_RANGES = re.compile(rf"(?<![\w.])(\(?){_NUMBER}(, | to ){_NUMBER}(\)?) m(²?)(?![³\w])")


def lengths_in_mm(text: str) -> str:
    """A core message's lengths in mm and areas in mm², as the page's tables give them.

    The core speaks SI ("the MPD (2.32e-05 m)", "the area 0.003 m²"); the dashboard,
    millimetres ("0.0232 mm", "3e+03 mm²"). Other units are left as they are.
    """

    def shown(value: str, square: str) -> str:
        return f"{float(value) * 1e6:.4g}" if square else f"{float(value) * 1e3:.3g}"

    def one(m: re.Match[str]) -> str:
        return f"{shown(m.group(1), m.group(2))} mm{m.group(2)}"

    def pair(m: re.Match[str]) -> str:
        opening, low, between, high, closing, square = m.groups()
        if bool(opening) != bool(closing):  # not a bracketed pair: leave it to one()
            return m.group(0)
        return (f"{opening}{shown(low, square)}{between}{shown(high, square)}{closing} "
                f"mm{square}")  # fmt: skip

    return _METRES.sub(one, _RANGES.sub(pair, text))


def in_mm(err: crosslink.CrosslinkError) -> str:
    """A core error about a size, with its value in mm as the form shows it."""
    parameter = getattr(err, "parameter", None)
    value = getattr(err, "value", None)
    if isinstance(value, float) and parameter is not None and not parameter.startswith("polygon"):
        bad = cast(crosslink.InvalidParameterError, err)  # the one error with a parameter
        hint = f" {bad.hint}" if bad.hint else ""
        return f"{parameter} = {value * 1e3:g} mm is invalid: must be {_valid_mm(bad.valid)}.{hint}"
    return lengths_in_mm(str(err))  # e.g. the equal-area solver's reachable areas


def _valid_mm(valid: str) -> str:
    """'< h = 0.05 m' → '< h = 50 mm': the sizes in a range, in mm."""
    return re.sub(r"(-?\d+(?:\.\d+)?(?:e-?\d+)?) m\b", lambda m: f"{float(m[1]) * 1e3:g} mm",
                  valid)  # fmt: skip


def _number(value: float) -> str:
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def text_of(family: str, name: str, dimensions_mm: Mapping[str, float]) -> str:
    """The text of a section of a closed-form family, its dimensions in mm."""
    items = ";".join(f"{k}={_number(v)}" for k, v in dimensions_mm.items())
    return f"{family};{name};{items}"


def polygon_text(name: str, rings_mm: Sequence[Iterable[tuple[float, float]]]) -> str:
    """The text of a polygon: the first ring is the outline, the others holes [mm]."""

    def ring(points: Iterable[tuple[float, float]]) -> str:
        return ",".join(f"{_number(w)} {_number(v)}" for w, v in points)

    holes = "".join(f";hole={ring(r)}" for r in rings_mm[1:])
    return f"polygon;{name};outer={ring(rings_mm[0])}{holes}"


def section_text(name: str, section: Section) -> str:
    """The text of a section as it is (a solved dimension or a scaled polygon included)."""
    if isinstance(section, Polygon):
        outer, holes = section.boundary()
        return polygon_text(name, [outer * 1e3, *(h * 1e3 for h in holes)])
    return text_of(section.kind, name, {k: v * 1e3 for k, v in section.dimensions.items()})


def read_vertices(text: str) -> list[list[tuple[float, float]]]:
    """Rings from typed text: one 'w, v' (or 'w v') per line in mm, a blank line between rings.

    Raises
    ------
    ValueError
        Naming the line that is not a pair of numbers.
    """
    rings: list[list[tuple[float, float]]] = [[]]
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            if rings[-1]:
                rings.append([])
            continue
        parts = line.replace(",", " ").replace(";", " ").split()
        try:
            if len(parts) != 2:
                raise ValueError
            rings[-1].append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise ValueError(f"line {number}: {_q(line)} is not 'w, v' in mm") from None
    rings = [r for r in rings if r]
    if not rings:
        raise ValueError("no vertices: give one 'w, v' pair in mm per line")
    return rings


def read_csv(data: bytes) -> list[list[tuple[float, float]]]:
    """Rings from an uploaded CSV: columns w, v [mm] and an optional ring number.

    Ring 0 (or no ring column) is the outline, 1, 2, … are holes. A header row is optional.

    Raises
    ------
    ValueError
        For a file that is not UTF-8 text or a row that is not two or three numbers.
    """
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValueError("the file is not UTF-8 text (a CSV of w, v [mm] rows)") from None
    rings: dict[int, list[tuple[float, float]]] = {}
    for number, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row if c.strip()]
        if not cells:
            continue
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if number == 1:
                continue  # a header
            raise ValueError(f"row {number}: {_q(','.join(cells))} is not numbers") from None
        if len(values) not in (2, 3) or (len(values) == 3 and not values[2].is_integer()):
            raise ValueError(f"row {number}: expected w, v [mm] and an optional ring number")
        ring = int(values[2]) if len(values) == 3 else 0
        rings.setdefault(ring, []).append((values[0], values[1]))
    if 0 not in rings:
        raise ValueError("no outline: ring 0 (or rows without a ring number) is the outline")
    return [rings[k] for k in sorted(rings)]


def vertices_text(rings_mm: Iterable[Iterable[tuple[float, float]]]) -> str:
    """Rings as the form's text (the inverse of :func:`read_vertices`)."""
    return "\n\n".join("\n".join(f"{_number(w)}, {_number(v)}" for w, v in ring)
                       for ring in rings_mm)  # fmt: skip


def form_values(text: str) -> tuple[str, dict[str, float] | list[list[tuple[float, float]]]]:
    """(family, dimensions [mm] or rings [mm]) of a valid text, as the form shows them."""
    fields = text.split(";")
    family, items = fields[0].strip(), [f.partition("=") for f in fields[2:]]
    if family == Polygon.kind:
        rings = [[tuple(float(x) for x in pair.split()) for pair in value.split(",")]
                 for key, _, value in items if key.strip() in ("outer", "hole")]  # fmt: skip
        return family, rings  # type: ignore[return-value]
    return family, {key.strip(): float(value) for key, _, value in items}
