"""Tolerances as a drawing states them: in mm, as ISO 286-1 grades or ISO 2768-1 classes.

All quantities in SI: m. Millimetres and micrometres appear only in the text a user writes
(``"±0.05 mm"``) and in what :func:`format_spec` returns.

A :class:`Spec` is one tolerance of one size as a drawing gives it:

* a fraction of the nominal size, ``"±0.1 %"`` or ``"+0.2/-0.1 %"`` (crosslink's
  historical bands, :class:`crosslink.Band`);
* an absolute deviation, ``"±0.05 mm"``, ``"+0.05/-0.02 mm"`` or ``"±20 µm"``;
* an ISO 286-1 standard tolerance grade IT5–IT14 with its position: ``"IT7"`` or ``"js7"``
  (symmetric, ±IT/2), ``"h7"`` (a shaft's, −IT/0) or ``"H7"`` (a hole's, 0/+IT);
* an ISO 2768-1 general tolerance class for linear sizes: ``"2768-f"``, ``"-m"``, ``"-c"`` or
  ``"-v"`` (symmetric ± the class's permissible deviation for the size).

:meth:`Spec.fractions` turns it into signed fractions of the nominal size, which is what the
studies' bands are (:class:`crosslink.Band`); :func:`coarsest_grade` and
:func:`coarsest_class` go the other way, from an allowed deviation to the coarsest grade or
class that keeps within it.

References
----------
ISO 286-1:2010, Geometrical product specifications (GPS) — ISO code system for tolerances on
linear sizes — Part 1: Basis of tolerances, deviations and fits, Table 1 (standard
tolerance grades for nominal sizes up to 500 mm).

ISO 2768-1:1989, General tolerances — Part 1: Tolerances for linear and angular dimensions
without individual tolerance indications, Table 1 (linear dimensions).
"""

from __future__ import annotations

import dataclasses
import math
import re
from decimal import Decimal, DecimalException

from .errors import InvalidParameterError, check_number

__all__ = [
    "GENERAL_CLASSES",
    "IT_GRADES",
    "KINDS",
    "Spec",
    "coarsest_class",
    "coarsest_grade",
    "format_spec",
    "general_deviation",
    "it_tolerance",
    "parse_spec",
    "tolerance_factor",
]

#: The kinds of :class:`Spec`.
KINDS = ("fraction", "absolute", "grade", "general", "torque")
#: The ISO 286-1 grades crosslink takes.
IT_GRADES = tuple(range(5, 15))
#: The ISO 2768-1 classes, finest first.
GENERAL_CLASSES = ("f", "m", "c", "v")

#: ISO 286-1 nominal size steps to 500 mm: the upper limit of each [mm] (each step is
#: "over the previous limit, up to and including this one"; the first from 0).
IT_STEPS_MM = (3, 6, 10, 18, 30, 50, 80, 120, 180, 250, 315, 400, 500)
#: ISO 286-1 Table 1: the standard tolerance [µm] of grades IT5–IT14 in each size step.
_IT_TABLE_UM = {
    5: (4, 5, 6, 8, 9, 11, 13, 15, 18, 20, 23, 25, 27),
    6: (6, 8, 9, 11, 13, 16, 19, 22, 25, 29, 32, 36, 40),
    7: (10, 12, 15, 18, 21, 25, 30, 35, 40, 46, 52, 57, 63),
    8: (14, 18, 22, 27, 33, 39, 46, 54, 63, 72, 81, 89, 97),
    9: (25, 30, 36, 43, 52, 62, 74, 87, 100, 115, 130, 140, 155),
    10: (40, 48, 58, 70, 84, 100, 120, 140, 160, 185, 210, 230, 250),
    11: (60, 75, 90, 110, 130, 160, 190, 220, 250, 290, 320, 360, 400),
    12: (100, 120, 150, 180, 210, 250, 300, 350, 400, 460, 520, 570, 630),
    13: (140, 180, 220, 270, 330, 390, 460, 540, 630, 720, 810, 890, 970),
    14: (250, 300, 360, 430, 520, 620, 740, 870, 1000, 1150, 1300, 1400, 1550),
}
#: Multiples of the tolerance factor i of each grade (ISO 286-1, sizes to 500 mm).
IT_MULTIPLES = {5: 7, 6: 10, 7: 16, 8: 25, 9: 40, 10: 64, 11: 100, 12: 160, 13: 250, 14: 400}

#: ISO 2768-1 Table 1, linear dimensions: the upper limit of each size range [mm] (from
#: 0.5 mm; each range "over the previous limit, up to and including this one").
GENERAL_STEPS_MM = (3, 6, 30, 120, 400, 1000, 2000, 4000)
#: The permissible deviations ± [mm] of each class in each range (None: not specified).
_GENERAL_TABLE_MM: dict[str, tuple[float | None, ...]] = {
    "f": (0.05, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, None),
    "m": (0.1, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2, 2.0),
    "c": (0.2, 0.3, 0.5, 0.8, 1.2, 2.0, 3.0, 4.0),
    "v": (None, 0.5, 1.0, 1.5, 2.5, 4.0, 6.0, 8.0),
}
#: The smallest size ISO 2768-1 gives general tolerances for [m].
GENERAL_MIN_SIZE = 0.5e-3
_CLASS_NAMES = {"f": "fine", "m": "medium", "c": "coarse", "v": "very coarse"}


def tolerance_factor(size: float) -> float:
    """ISO 286-1's standard tolerance factor i = 0.45·∛D + 0.001·D [m] of a size [m].

    D [mm] is the geometric mean of the limits of the size's step (the first step, to
    3 mm, from 1 mm); i comes out in µm and is returned in m. IT5–IT14 are 7, 10, 16, 25,
    40, 64, 100, 160, 250 and 400 times i before the standard rounds them
    (:data:`IT_MULTIPLES`; :func:`it_tolerance` gives the rounded values).
    """
    k = _it_step(size, "size")
    low = IT_STEPS_MM[k - 1] if k else 1
    d = math.sqrt(low * IT_STEPS_MM[k])
    return (0.45 * d ** (1 / 3) + 0.001 * d) * 1e-6


def _it_step(size: float, what: str) -> int:
    if not (math.isfinite(size) and 0 < size <= IT_STEPS_MM[-1] * 1e-3):
        raise InvalidParameterError(
            what, size, f"a size in (0, {IT_STEPS_MM[-1]}] mm for an ISO 286-1 grade "
            "(crosslink has the standard's table to 500 mm)",
            "Give this size its tolerance in mm (e.g. ±0.1 mm) or as an ISO 2768-1 class.",
        )  # fmt: skip
    size_mm = size * 1e3
    return next(k for k, top in enumerate(IT_STEPS_MM) if size_mm <= top * (1 + 1e-12))


def it_tolerance(size: float, grade: int) -> float:
    """The ISO 286-1 standard tolerance IT``grade`` of a nominal size [m], in m.

    Parameters
    ----------
    size : float
        Nominal size [m], in (0, 0.5].
    grade : int
        5 to 14.

    Returns
    -------
    float
        The tolerance (upper minus lower deviation) [m], as ISO 286-1 Table 1 gives it.

    Raises
    ------
    InvalidParameterError
        For a grade outside IT5–IT14 or a size outside the table.
    """
    if isinstance(grade, bool) or grade not in IT_GRADES:
        raise InvalidParameterError("grade", grade, f"an ISO 286-1 grade IT{IT_GRADES[0]} to "
                                    f"IT{IT_GRADES[-1]}")  # fmt: skip
    k = _it_step(size, "size")
    if grade >= 14 and size <= 1e-3:
        raise InvalidParameterError("grade", f"IT{grade}", "IT5 to IT13 for a size up to 1 mm "
                                    "(ISO 286-1 does not use IT14–IT18 there)")  # fmt: skip
    return _IT_TABLE_UM[grade][k] * 1e-6


def general_deviation(size: float, klass: str) -> float:
    """The ISO 2768-1 permissible deviation ± of a linear size [m] in a class, in m.

    Raises
    ------
    InvalidParameterError
        For an unknown class, a size outside 0.5–4000 mm, or a size the class does not
        cover (v below 3 mm, f above 2000 mm).
    """
    if klass not in GENERAL_CLASSES:
        raise InvalidParameterError("class", klass, "an ISO 2768-1 class: f, m, c or v")
    if not (math.isfinite(size) and GENERAL_MIN_SIZE <= size <= GENERAL_STEPS_MM[-1] * 1e-3):
        raise InvalidParameterError(
            "size", size, f"a size from 0.5 to {GENERAL_STEPS_MM[-1]} mm for ISO 2768-1 "
            "general tolerances", "Give this size its tolerance in mm or as an IT grade.",
        )  # fmt: skip
    size_mm = size * 1e3
    k = next(k for k, top in enumerate(GENERAL_STEPS_MM) if size_mm <= top * (1 + 1e-12))
    dev = _GENERAL_TABLE_MM[klass][k]
    if dev is None:
        low = 0.5 if k == 0 else GENERAL_STEPS_MM[k - 1]
        raise InvalidParameterError(
            "size", size, f"a size class {klass} ({_CLASS_NAMES[klass]}) covers: ISO 2768-1 "
            f"gives no {klass} tolerance over {low:g} up to {GENERAL_STEPS_MM[k]:g} mm",
            "Choose another class.",
        )  # fmt: skip
    return dev * 1e-3


@dataclasses.dataclass(frozen=True)
class Spec:
    """One size's tolerance as a drawing gives it (:func:`parse_spec` reads the text).

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    lower, upper : float
        For ``"fraction"``: the signed deviations as fractions of nominal [–]; for
        ``"absolute"``: the signed deviations [m]; for ``"torque"`` (an actuator's error
        as ± N·m): the signed deviations [N·m]; unused otherwise.
    grade : int
        For ``"grade"``: the ISO 286-1 grade, 5 to 14.
    position : str
        For ``"grade"``: ``"js"`` (±IT/2), ``"h"`` (−IT/0) or ``"H"`` (0/+IT).
    general : str
        For ``"general"``: the ISO 2768-1 class, f, m, c or v.
    scale : float
        The band times this [–] (default 1; a sweep's tolerance level), in (0, 100].
    """

    kind: str
    lower: float = 0.0
    upper: float = 0.0
    grade: int = 0
    position: str = "js"
    general: str = ""
    scale: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidParameterError("kind", self.kind, "one of " + ", ".join(KINDS))
        if self.kind in ("fraction", "absolute", "torque"):
            for name in ("lower", "upper"):
                v = getattr(self, name)
                if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                    raise InvalidParameterError(name, v, "a finite number")
            if self.upper < self.lower:
                raise InvalidParameterError("upper", self.upper,
                                            f">= the lower deviation {self.lower:g}")  # fmt: skip
            if self.kind == "fraction" and not -1 < self.lower <= self.upper < 1:
                raise InvalidParameterError("fraction", (self.lower, self.upper),
                                            "deviations within ±100 % of nominal")  # fmt: skip
        if self.kind == "grade":
            if isinstance(self.grade, bool) or not isinstance(self.grade, int) or (
                    self.grade not in IT_GRADES):  # fmt: skip
                raise InvalidParameterError("grade", self.grade, "an ISO 286-1 grade IT5 to IT14")
            if self.position not in ("js", "h", "H"):
                raise InvalidParameterError("position", self.position,
                                            "js (±IT/2), h (−IT/0) or H (0/+IT)")  # fmt: skip
        if self.kind == "general" and self.general not in GENERAL_CLASSES:
            raise InvalidParameterError("general", self.general,
                                        "an ISO 2768-1 class: f, m, c or v")  # fmt: skip
        check_number("scale", self.scale, low=0.0, high=100.0)

    @property
    def relative(self) -> bool:
        """Whether the spec is a fraction of nominal (needs no size to resolve)."""
        return self.kind == "fraction"

    @property
    def is_length(self) -> bool:
        """Whether the spec states a length's band (mm, a grade, a class), not a torque's."""
        return self.kind in ("absolute", "grade", "general")

    def deviations(self, nominal: float) -> tuple[float, float]:
        """The signed lower and upper deviations [m; N·m for a torque] of ``nominal``."""
        low, high = self._deviations(nominal)
        return low * self.scale, high * self.scale

    def _deviations(self, nominal: float) -> tuple[float, float]:
        if self.kind == "fraction":
            return self.lower * nominal, self.upper * nominal
        if self.kind in ("absolute", "torque"):
            return self.lower, self.upper
        if self.kind == "grade":
            it = it_tolerance(nominal, self.grade)
            return {"js": (-it / 2, it / 2), "h": (-it, 0.0), "H": (0.0, it)}[self.position]
        dev = general_deviation(nominal, self.general)
        return -dev, dev

    def fractions(self, nominal: float) -> tuple[float, float]:
        """The signed lower and upper deviations as fractions of ``nominal`` [–]."""
        if self.kind == "fraction":
            return self.lower * self.scale, self.upper * self.scale
        if not nominal > 0:
            unit = "N·m" if self.kind == "torque" else "m"
            raise InvalidParameterError("nominal", nominal, f"a size > 0 {unit} for a "
                                        f"tolerance given as {format_spec(self)}")  # fmt: skip
        low, high = self.deviations(nominal)
        return low / nominal, high / nominal


_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d{1,3})?"
#: Each unit in m (or, for %, in fractions), exact, so "0.1 %" reads as the double nearest
#: 0.001, as Band(-0.001, 0.001) does.
_UNITS = {"%": Decimal("1e-2"), "mm": Decimal("1e-3"), "um": Decimal("1e-6"),
          "µm": Decimal("1e-6"), "μm": Decimal("1e-6"), "N·m": Decimal(1), "N⋅m": Decimal(1),
          "N*m": Decimal(1), "N.m": Decimal(1), "Nm": Decimal(1), "N m": Decimal(1)}  # fmt: skip
_UNIT = r"(%|mm|um|µm|μm|N·m|N⋅m|N\*m|N\.m|Nm|N m)"
_AMOUNT = re.compile(rf"^(±|\+-|\+/-)?\s*({_NUMBER})\s*{_UNIT}$")
_PAIR = re.compile(rf"^({_NUMBER})\s*{_UNIT}?\s*/\s*({_NUMBER})\s*{_UNIT}$")
_GRADE = re.compile(r"^(IT|it|js|JS|h|H)\s*(\d{1,2})$")
#: ISO 2768-1's class, with ISO 2768-2's geometric class after it if given ("2768-mK"): the
#: geometric tolerances (straightness, flatness, ...) are not modelled, so that is ignored.
_GENERAL = re.compile(r"^(?:ISO\s*)?2768\s*-?\s*([fmcvFMCV])\s*[HKLhkl]?$", re.IGNORECASE)
#: What :func:`parse_spec` accepts, in words (for error messages and help texts).
SPEC_FORMS = ("a tolerance with its unit — ±0.1 %, +0.2/-0.1 %, ±0.05 mm, +0.05/-0.02 mm, "
              "+0.05 mm (one-sided: +0.05/0), ±20 µm — an ISO 286-1 grade IT5–IT14 (IT7 or "
              "js7: ±IT/2; h7: −IT/0; H7: 0/+IT), an ISO 2768-1 class (2768-f, 2768-m, "
              "2768-c, 2768-v), or for a torque ±0.5 N·m")  # fmt: skip


def _kind_of(unit: str) -> str:
    return "fraction" if unit == "%" else "torque" if unit.startswith("N") else "absolute"


def parse_spec(text: object, parameter: str = "tolerance") -> Spec:
    """Read a tolerance as a drawing writes it (:class:`Spec`; the forms: :data:`SPEC_FORMS`).

    Raises
    ------
    InvalidParameterError
        Naming ``parameter``, for text that is none of the forms.
    """
    if not isinstance(text, str) or len(text) > 64:
        raise InvalidParameterError(parameter, text, SPEC_FORMS)
    s = text.strip().replace("−", "-").replace("–", "-")
    try:
        if m := _AMOUNT.match(s):
            value = float(Decimal(m[2]) * _UNITS[m[3]])
            kind = _kind_of(m[3])
            if m[1] is None and m[2][0] in "+-":  # one deviation as a drawing writes it
                return Spec(kind, min(value, 0.0), max(value, 0.0))
            if value < 0:
                raise InvalidParameterError(parameter, text, "a width ≥ 0 (the sign goes in "
                                            "front of each deviation: +0.05/-0.02 mm)")  # fmt: skip
            return Spec(kind, -value, value)
        if m := _PAIR.match(s):
            unit_a, unit_b = m[2] or m[4], m[4]
            if unit_a != unit_b:
                raise InvalidParameterError(parameter, text, "both deviations in one unit")
            a, b = (float(Decimal(x) * _UNITS[unit_b]) for x in (m[1], m[3]))
            kind = _kind_of(unit_b)
            return Spec(kind, min(a, b), max(a, b))
        if m := _GRADE.match(s):
            position = {"it": "js", "js": "js", "h": "h"}.get(m[1].lower(), "js")
            position = "H" if m[1] == "H" else position
            return Spec("grade", grade=int(m[2]), position=position)
        if m := _GENERAL.match(s):
            return Spec("general", general=m[1].lower())
    except InvalidParameterError as err:
        if err.parameter == parameter:
            raise
        raise InvalidParameterError(parameter, text, err.valid) from None
    except DecimalException:  # an exponent too large even for Decimal
        raise InvalidParameterError(parameter, text, "a finite deviation") from None
    hint = "Write decimals with a point: 0.05, not 0,05." if re.search(r"\d,\d", s) else ""
    raise InvalidParameterError(parameter, text, SPEC_FORMS, hint)


def _number(x: float) -> str:
    return f"{x:.12g}"  # a design file reads it back to the band, not to 6 digits of it


def format_spec(spec: Spec) -> str:
    """The spec as a drawing writes it: ``"±0.05 mm"``, ``"+0.2/-0.1 %"``, ``"h7"``.

    :func:`parse_spec` reads it back to an equal :class:`Spec` (up to float round-off in
    the unit's scaling); a scaled spec reads ``"2 × IT7"``.
    """
    text = _format(dataclasses.replace(spec, scale=1.0))
    return text if spec.scale == 1 else f"{spec.scale:g} × {text}"


def _format(spec: Spec) -> str:
    if spec.kind == "grade":
        return f"IT{spec.grade}" if spec.position == "js" else f"{spec.position}{spec.grade}"
    if spec.kind == "general":
        return f"ISO 2768-{spec.general}"
    scale, unit = {"fraction": (100.0, "%"), "torque": (1.0, "N·m")}.get(spec.kind,
                                                                        (1e3, "mm"))  # fmt: skip
    low, high = spec.lower * scale, spec.upper * scale
    if math.isclose(-low, high, rel_tol=1e-12, abs_tol=0.0) or low == high == 0:
        return f"±{_number(high)} {unit}"
    return f"{high:+.12g}/{low:+.12g} {unit}"


def coarsest_grade(size: float, deviation: float) -> int | None:
    """The coarsest ISO 286-1 grade whose symmetric band ±IT/2 stays within ±``deviation``.

    Parameters
    ----------
    size : float
        Nominal size [m], in (0, 0.5].
    deviation : float
        The allowed deviation ± [m].

    Returns
    -------
    int or None
        5 to 14, or None when even IT5 is wider than allowed.
    """
    usable = [g for g in IT_GRADES if g < 14 or size > 1e-3]
    fits = [g for g in usable if it_tolerance(size, g) / 2 <= deviation * (1 + 1e-12)]
    return max(fits) if fits else None


def coarsest_class(size: float, deviation: float) -> str | None:
    """The coarsest ISO 2768-1 class whose deviation stays within ±``deviation`` [m].

    Returns None when no class covers the size or even f is wider than allowed.
    """
    best = None
    for klass in GENERAL_CLASSES:
        try:
            if general_deviation(size, klass) <= deviation * (1 + 1e-12):
                best = klass
        except InvalidParameterError:
            continue
    return best
