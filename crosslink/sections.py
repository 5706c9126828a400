r"""Link cross sections: geometry, area, centroid and second moments in closed form.

All quantities in SI: m, m², m⁴.

Each section is drawn in its own plane with the *width* horizontal and the *height*
vertical, the base (the long side ``a`` of a trapezoid) on the line ``v = 0`` and
the shape symmetric about ``w = 0``. Its properties are

* ``area`` -- :math:`A` [m²];
* ``centroid`` -- height of the centroid above the base, :math:`\\bar v` [m];
* ``second_moment_height`` -- :math:`\\int (v - \\bar v)^2\\,dA` [m⁴], the second moment
  over the height direction (about the horizontal centroidal axis);
* ``second_moment_width`` -- :math:`\\int w^2\\,dA` [m⁴], over the width direction.

Which of the two directions lies in the arm's plane of motion is the
``in_plane_axis`` option of :func:`in_plane_moments` (default ``"height"``: the
height -- ``b`` of a rectangle, ``h`` of a trapezoid -- lies in the plane of motion).

The formulas are written with arithmetic and ``sqrt`` only, so they accept numpy
arrays (one value per run of a study) and complex numbers (for exact complex-step
derivatives in :mod:`crosslink.sensitivity`). Validation lives in the classes, not in
the formulas.

References
----------
B. Naveen and B. K. Rout, "Performance Evaluation of Manipulators with Links of
Different Cross Sections", Materials Today: Proceedings 4 (2017) 1778-1787,
doi:10.1016/j.matpr.2017.02.020 (Table 2: the six sections).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from typing import Any, ClassVar

import numpy as np
from scipy.optimize import brentq

from .errors import InvalidParameterError, NoSolutionError, check_choice, check_number

__all__ = [
    "IN_PLANE_AXES",
    "MAX_DIMENSION",
    "MIN_DIMENSION",
    "SECTION_TYPES",
    "HollowCircle",
    "HollowRectangle",
    "HollowTrapezoid",
    "Section",
    "SectionProperties",
    "SolidCircle",
    "SolidRectangle",
    "SolidTrapezoid",
    "in_plane_moments",
    "section_from_dimensions",
    "solve_equal_area",
]

#: Largest accepted section dimension [m]; beyond it the "link" is no longer a beam.
MAX_DIMENSION = 10.0
#: Smallest accepted section dimension [m] (a micrometre; below it fourth powers underflow).
MIN_DIMENSION = 1e-6

#: Choices of which section axis lies in the plane of motion.
IN_PLANE_AXES = ("height", "width")


@dataclasses.dataclass(frozen=True)
class SectionProperties:
    r"""Closed-form properties of a cross section.

    Attributes
    ----------
    area : float
        Area :math:`A` [m²].
    centroid : float
        Height of the centroid above the base [m].
    second_moment_height : float
        :math:`\\int (v-\\bar v)^2 dA` over the height direction [m⁴].
    second_moment_width : float
        :math:`\\int w^2 dA` over the width direction [m⁴].
    """

    area: float
    centroid: float
    second_moment_height: float
    second_moment_width: float


def in_plane_moments(props: Any, in_plane_axis: str = "height") -> tuple[Any, Any]:
    """Return (∫y² dA, ∫z² dA) for the chosen orientation of the section.

    Parameters
    ----------
    props : tuple or SectionProperties
        ``(area, centroid, second_moment_height, second_moment_width)``.
    in_plane_axis : {"height", "width"}
        Which section direction lies in the plane of motion (the link's ``y`` axis);
        the other lies along the joint axis ``z``.

    Returns
    -------
    (I_y, I_z) : tuple
        ∫y² dA and ∫z² dA [m⁴].
    """
    check_choice("in_plane_axis", in_plane_axis, IN_PLANE_AXES)
    if isinstance(props, SectionProperties):
        props = dataclasses.astuple(props)
    _, _, i_height, i_width = props
    return (i_height, i_width) if in_plane_axis == "height" else (i_width, i_height)


# --------------------------------------------------------------------------------------
# Closed forms. Each takes the dimensions (floats, arrays or complex) and returns
# (area, centroid, I_height, I_width).


def _trapezoid(a: Any, b: Any, h: Any) -> tuple[Any, Any, Any, Any]:
    """Isosceles trapezoid, long side ``a`` on the base, short side ``b`` at height ``h``."""
    area = (a + b) * h / 2
    centroid = h * (a + 2 * b) / (3 * (a + b))
    i_height = h**3 * (a * a + 4 * a * b + b * b) / (36 * (a + b))
    i_width = h * (a + b) * (a * a + b * b) / 48
    return area, centroid, i_height, i_width


def _solid_circle(r: Any) -> tuple[Any, Any, Any, Any]:
    i = np.pi * r**4 / 4
    return np.pi * r * r, r, i, i


def _hollow_circle(r: Any, t: Any) -> tuple[Any, Any, Any, Any]:
    outer = r + t
    i = np.pi * (outer**4 - r**4) / 4
    return np.pi * (outer * outer - r * r), outer, i, i


def _solid_rectangle(a: Any, b: Any) -> tuple[Any, Any, Any, Any]:
    return a * b, b / 2, a * b**3 / 12, b * a**3 / 12


def _hollow_rectangle(a: Any, b: Any, t: Any) -> tuple[Any, Any, Any, Any]:
    wa, hb = a + 2 * t, b + 2 * t
    i_height = (wa * hb**3 - a * b**3) / 12
    i_width = (hb * wa**3 - b * a**3) / 12
    return wa * hb - a * b, hb / 2, i_height, i_width


def _trapezoid_offset(a: Any, b: Any, h: Any, t: Any) -> tuple[Any, Any, Any]:
    """Sides of the mitred outward offset, by ``t``, of the trapezoid (a, b, h).

    Each edge moves out by ``t`` along its normal. With the leg's slope
    ``tan φ = (a - b) / (2 h)`` from the vertical, the legs move sideways by
    ``t / cos φ`` and the base and top by ``t``, so the outer long side is
    ``a + 2 t (1/cos φ + tan φ)``, the short one ``b + 2 t (1/cos φ - tan φ)`` and the
    height ``h + 2 t``.
    """
    tan_phi = (a - b) / (2 * h)
    sec_phi = np.sqrt(1 + tan_phi * tan_phi)
    return a + 2 * t * (sec_phi + tan_phi), b + 2 * t * (sec_phi - tan_phi), h + 2 * t


def _hollow_trapezoid(a: Any, b: Any, h: Any, t: Any) -> tuple[Any, Any, Any, Any]:
    ao, bo, ho = _trapezoid_offset(a, b, h, t)
    area_o, cen_o, ih_o, iw_o = _trapezoid(ao, bo, ho)
    area_i, cen_i, ih_i, iw_i = _trapezoid(a, b, h)
    cen_i = cen_i + t  # the inner base sits a wall thickness above the outer one
    area = area_o - area_i
    centroid = (area_o * cen_o - area_i * cen_i) / area
    # Parallel-axis theorem about the composite centroid.
    i_height = ih_o + area_o * (cen_o - centroid) ** 2 - ih_i - area_i * (cen_i - centroid) ** 2
    return area, centroid, i_height, iw_o - iw_i


# --------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Section:
    """Base class of the six cross sections; frozen and hashable.

    Subclasses declare their dimensions as float fields [m] and a closed form.
    """

    kind: ClassVar[str]
    label: ClassVar[str]
    descriptions: ClassVar[Mapping[str, str]]
    _formula: ClassVar[Callable[..., tuple[Any, Any, Any, Any]]]

    def __post_init__(self) -> None:
        for name in self.dimension_names():
            value = check_number(
                f"{self.kind}.{name}",
                getattr(self, name),
                low=MIN_DIMENSION,
                high=MAX_DIMENSION,
                low_open=False,
                unit="m",
            )
            object.__setattr__(self, name, value)
        self._check_shape()

    def _check_shape(self) -> None:
        """Raise if the dimensions are individually valid but do not form the shape."""

    # -- dimensions ---------------------------------------------------------------------
    @classmethod
    def dimension_names(cls) -> tuple[str, ...]:
        """Names of the section's dimensions, in order (e.g. ``("r", "t")``)."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @property
    def dimensions(self) -> dict[str, float]:
        """The dimensions as a ``{name: value [m]}`` dictionary."""
        return {name: getattr(self, name) for name in self.dimension_names()}

    def replace(self, **dimensions: float) -> Section:
        """Return a copy with some dimensions changed (validated) [m]."""
        unknown = set(dimensions) - set(self.dimension_names())
        if unknown:
            name = sorted(unknown)[0]
            raise InvalidParameterError(
                f"{self.kind}.{name}",
                dimensions[name],
                "one of the dimensions " + ", ".join(self.dimension_names()),
            )
        return dataclasses.replace(self, **dimensions)

    # -- properties ---------------------------------------------------------------------
    @classmethod
    def formula(cls, *dimensions: Any) -> tuple[Any, Any, Any, Any]:
        """Closed form ``(area, centroid, I_height, I_width)`` of raw dimensions.

        Accepts floats, numpy arrays or complex numbers and does no validation.
        """
        return cls._formula(*dimensions)

    @property
    def properties(self) -> SectionProperties:
        """Area, centroid and second moments (:class:`SectionProperties`)."""
        values = self.formula(*self.dimensions.values())
        return SectionProperties(*(float(v) for v in values))

    @property
    def area(self) -> float:
        """Area [m²]."""
        return self.properties.area

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:
        """Outer and inner boundary as ``(k, 2)`` arrays of (w, v) points [m].

        The inner boundary is ``None`` for a solid section. Circles are drawn as
        ``n_arc``-gons. Points run counter-clockwise and do not repeat the first one.
        """
        raise NotImplementedError  # pragma: no cover - every subclass defines it


def _check_outer(section: Section, sizes: dict[str, float]) -> None:
    """Raise if an outer size of a hollow section exceeds MAX_DIMENSION."""
    for what, size in sizes.items():
        if size > MAX_DIMENSION:
            raise InvalidParameterError(
                f"{section.kind}.t",
                section.t,
                f"small enough that the {what} stays <= {MAX_DIMENSION:g} m (it is {size:.4g} m)",
                "Make the section or its wall smaller.",
            )


def _circle(radius: float, centre: float, n: int) -> np.ndarray:
    phi = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(phi), centre + radius * np.sin(phi)])


def _trapezoid_points(a: float, b: float, h: float, base: float = 0.0) -> np.ndarray:
    return np.array([[-a / 2, base], [a / 2, base], [b / 2, base + h], [-b / 2, base + h]])


def _rectangle_points(a: float, b: float, base: float = 0.0) -> np.ndarray:
    return _trapezoid_points(a, a, b, base)


@dataclasses.dataclass(frozen=True)
class SolidCircle(Section):
    """Solid circle of radius ``r`` [m]."""

    r: float
    kind: ClassVar[str] = "solid_circle"
    label: ClassVar[str] = "Solid circle"
    descriptions: ClassVar[Mapping[str, str]] = {"r": "radius"}
    _formula = staticmethod(_solid_circle)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return _circle(self.r, self.r, n_arc), None


@dataclasses.dataclass(frozen=True)
class HollowCircle(Section):
    """Hollow circle (tube): INNER radius ``r`` and wall ``t`` [m]; outer radius ``r + t``."""

    r: float
    t: float
    kind: ClassVar[str] = "hollow_circle"
    label: ClassVar[str] = "Hollow circle"
    descriptions: ClassVar[Mapping[str, str]] = {"r": "inner radius", "t": "wall thickness"}
    _formula = staticmethod(_hollow_circle)

    def _check_shape(self) -> None:
        _check_outer(self, {"outer radius": self.r + self.t})

    @classmethod
    def from_outer(cls, outer_radius: float, t: float) -> HollowCircle:
        """Build from the OUTER radius and the wall [m]; the wall must be thinner than it.

        Raises
        ------
        InvalidParameterError
            If ``t >= outer_radius``.
        """
        outer = check_number("hollow_circle.outer_radius", outer_radius, low=0.0, unit="m")
        t = check_number("hollow_circle.t", t, low=0.0, unit="m")
        if t >= outer:
            raise InvalidParameterError(
                "hollow_circle.t", t, f"< the outer radius {outer:g} m", "Make the wall thinner."
            )
        return cls(outer - t, t)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        outer = self.r + self.t
        return _circle(outer, outer, n_arc), _circle(self.r, outer, n_arc)[::-1]


@dataclasses.dataclass(frozen=True)
class SolidRectangle(Section):
    """Solid rectangle: width ``a`` and height ``b`` [m]."""

    a: float
    b: float
    kind: ClassVar[str] = "solid_rectangle"
    label: ClassVar[str] = "Solid rectangle"
    descriptions: ClassVar[Mapping[str, str]] = {"a": "width", "b": "height"}
    _formula = staticmethod(_solid_rectangle)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return _rectangle_points(self.a, self.b), None


@dataclasses.dataclass(frozen=True)
class HollowRectangle(Section):
    """Hollow rectangle: INNER width ``a``, INNER height ``b`` and wall ``t`` [m].

    The outer boundary is ``(a + 2t) x (b + 2t)``.
    """

    a: float
    b: float
    t: float
    kind: ClassVar[str] = "hollow_rectangle"
    label: ClassVar[str] = "Hollow rectangle"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "inner width",
        "b": "inner height",
        "t": "wall thickness",
    }
    _formula = staticmethod(_hollow_rectangle)

    def _check_shape(self) -> None:
        t = self.t
        _check_outer(self, {"outer width": self.a + 2 * t, "outer height": self.b + 2 * t})

    @classmethod
    def from_outer(cls, outer_width: float, outer_height: float, t: float) -> HollowRectangle:
        """Build from the OUTER sides and the wall [m].

        Raises
        ------
        InvalidParameterError
            If ``2 t`` is not less than both outer sides.
        """
        wo = check_number("hollow_rectangle.outer_width", outer_width, low=0.0, unit="m")
        ho = check_number("hollow_rectangle.outer_height", outer_height, low=0.0, unit="m")
        t = check_number("hollow_rectangle.t", t, low=0.0, unit="m")
        limit = min(wo, ho) / 2
        if t >= limit:
            raise InvalidParameterError(
                "hollow_rectangle.t",
                t,
                f"< half the shorter outer side, {limit:g} m",
                "Make the wall thinner.",
            )
        return cls(wo - 2 * t, ho - 2 * t, t)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        t = self.t
        outer = _rectangle_points(self.a + 2 * t, self.b + 2 * t)
        return outer, _rectangle_points(self.a, self.b, base=t)[::-1]


def _check_trapezoid(kind: str, a: float, b: float) -> None:
    if b >= a:
        raise InvalidParameterError(
            f"{kind}.b",
            b,
            f"< the long side a = {a:g} m",
            "b is the short parallel side; swap a and b, or use a rectangle for a = b.",
        )


@dataclasses.dataclass(frozen=True)
class SolidTrapezoid(Section):
    """Solid isosceles trapezoid: long parallel side ``a``, short ``b``, height ``h`` [m]."""

    a: float
    b: float
    h: float
    kind: ClassVar[str] = "solid_trapezoid"
    label: ClassVar[str] = "Solid trapezoid"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "long parallel side",
        "b": "short parallel side",
        "h": "height",
    }
    _formula = staticmethod(_trapezoid)

    def _check_shape(self) -> None:
        _check_trapezoid(self.kind, self.a, self.b)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return _trapezoid_points(self.a, self.b, self.h), None


@dataclasses.dataclass(frozen=True)
class HollowTrapezoid(Section):
    """Hollow isosceles trapezoid with a wall of uniform thickness.

    ``a``, ``b``, ``h`` are the INNER trapezoid's long side, short side and height,
    ``t`` the wall [m]; the outer boundary is the mitred outward offset of the inner
    one by ``t`` (outer height ``h + 2t``).
    """

    a: float
    b: float
    h: float
    t: float
    kind: ClassVar[str] = "hollow_trapezoid"
    label: ClassVar[str] = "Hollow trapezoid"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "inner long parallel side",
        "b": "inner short parallel side",
        "h": "inner height",
        "t": "wall thickness",
    }
    _formula = staticmethod(_hollow_trapezoid)

    def _check_shape(self) -> None:
        _check_trapezoid(self.kind, self.a, self.b)
        outer_long, _, outer_height = _trapezoid_offset(self.a, self.b, self.h, self.t)
        if outer_long > MAX_DIMENSION:
            raise InvalidParameterError(
                f"{self.kind}.t",
                self.t,
                f"small enough that the outer long side stays <= {MAX_DIMENSION:g} m "
                f"(it is {outer_long:.4g} m)",
                "The legs are nearly flat: make h larger relative to a - b, or t smaller.",
            )
        _check_outer(self, {"outer height": outer_height})

    @classmethod
    def from_outer(
        cls, outer_long: float, outer_short: float, outer_height: float, t: float
    ) -> HollowTrapezoid:
        """Build from the OUTER trapezoid and the wall [m] (inward mitred offset).

        Raises
        ------
        InvalidParameterError
            If the wall leaves no inner trapezoid (inner short side or height <= 0),
            or the outer trapezoid itself is invalid.
        """
        outer = SolidTrapezoid(outer_long, outer_short, outer_height)
        t = check_number("hollow_trapezoid.t", t, low=0.0, unit="m")
        # The inward offset keeps the leg angle; invert the outward one of _trapezoid_offset.
        tan_phi = (outer.a - outer.b) / (2 * outer.h)
        sec_phi = math.sqrt(1 + tan_phi**2)
        a = outer.a - 2 * t * (sec_phi + tan_phi)
        b = outer.b - 2 * t * (sec_phi - tan_phi)
        h = outer.h - 2 * t
        # The wall fits while the inner short side and the inner height stay positive.
        limit = min(outer.h / 2, outer.b / (2 * (sec_phi - tan_phi)))
        if t >= limit or b <= 0 or h <= 0:
            raise InvalidParameterError(
                "hollow_trapezoid.t",
                t,
                f"< {limit:g} m for this outer trapezoid",
                "Make the wall thinner.",
            )
        return cls(a, b, h, t)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        ao, bo, ho = _trapezoid_offset(self.a, self.b, self.h, self.t)
        inner = _trapezoid_points(self.a, self.b, self.h, base=self.t)[::-1]
        return _trapezoid_points(ao, bo, ho), inner


#: The six section types, by their ``kind``.
SECTION_TYPES: dict[str, type[Section]] = {
    cls.kind: cls
    for cls in (
        SolidCircle,
        HollowCircle,
        SolidRectangle,
        HollowRectangle,
        SolidTrapezoid,
        HollowTrapezoid,
    )
}


def section_from_dimensions(kind: str, **dimensions: float) -> Section:
    """Build a section from its kind name and dimensions [m].

    Raises
    ------
    InvalidParameterError
        For an unknown kind, a missing or unknown dimension, or invalid values.
    """
    check_choice("section", kind, tuple(SECTION_TYPES))
    cls = SECTION_TYPES[kind]
    names = cls.dimension_names()
    for name in dimensions:
        if name not in names:
            raise InvalidParameterError(
                f"{kind}.{name}", dimensions[name], "one of the dimensions " + ", ".join(names)
            )
    for name in names:
        if name not in dimensions:
            raise InvalidParameterError(f"{kind}.{name}", None, "given (a finite number > 0 m)")
    return cls(**dimensions)


def _free_interval(section: Section, free: str) -> tuple[float, float]:
    """Valid open interval of one dimension with the others held [m]."""
    dims = section.dimensions
    low, high = 0.0, MAX_DIMENSION
    if isinstance(section, SolidTrapezoid | HollowTrapezoid):
        if free == "b":
            high = dims["a"]
        elif free == "a":
            low = dims["b"]
    return low, high


def solve_equal_area(section: Section, target_area: float, free: str) -> Section:
    """Solve one dimension so that the section has ``target_area`` (the paper's Step 3).

    Parameters
    ----------
    section : Section
        The section; every dimension except ``free`` is kept.
    target_area : float
        Area to reach [m²].
    free : str
        Name of the dimension to solve for (e.g. ``"t"``).

    Returns
    -------
    Section
        A copy with ``free`` solved. Where several values reach the area (possible for
        the hollow trapezoid), the one nearest the current value is returned.

    Raises
    ------
    InvalidParameterError
        If ``free`` is not a dimension of the section or ``target_area`` is not > 0.
    NoSolutionError
        If no valid value of ``free`` gives the target area.
    """
    if not isinstance(section, Section):
        raise InvalidParameterError("section", section, "a Section")
    names = section.dimension_names()
    if not isinstance(free, str) or free not in names:
        raise InvalidParameterError(
            "free", free, f"a dimension of {section.kind}: " + ", ".join(names)
        )
    target = check_number("target_area", target_area, low=0.0, unit="m²")
    dims = section.dimensions
    low, high = _free_interval(section, free)

    def residual(x: float) -> float:
        values = [x if n == free else dims[n] for n in names]
        return float(section.formula(*values)[0]) - target

    # The area is monotonic in every dimension except the hollow trapezoid's b and h,
    # so scan a log-spaced grid over the open interval for sign changes.
    lo = MIN_DIMENSION if low == 0 else low * (1 + 1e-12)
    hi = high * (1 - 1e-12)
    grid = np.geomspace(lo, hi, 400) if low == 0 else np.linspace(lo, hi, 400)
    values = np.array([residual(x) for x in grid])
    roots = []
    for k in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:])):
        roots.append(brentq(residual, grid[k], grid[k + 1], xtol=1e-15, rtol=1e-14))
    roots += [float(x) for x in grid[values == 0]]
    if not roots:
        reach_lo, reach_hi = float(values.min()) + target, float(values.max()) + target
        others = ", ".join(f"{n} = {dims[n]:g} m" for n in names if n != free)
        raise NoSolutionError(
            f"No {section.kind}.{free} in ({low:g}, {high:g}) m gives the area {target:.6g} m²"
            f" with {others}: the reachable areas are {reach_lo:.6g} to {reach_hi:.6g} m²."
            f" Change the other dimensions (a thinner wall or smaller sides) or the target."
        )
    valid = []
    for x in sorted(roots, key=lambda x: abs(x - dims[free])):
        try:
            valid.append(section.replace(**{free: x}))
        except InvalidParameterError:
            continue
    if not valid:
        raise NoSolutionError(
            f"The {section.kind}.{free} that gives the area {target:.6g} m² makes the section "
            f"invalid (e.g. a wall too large for the shape). Change the other dimensions."
        )
    return valid[0]
