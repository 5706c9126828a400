r"""The paper's six cross sections: closed forms, outlines and validation.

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
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import InvalidParameterError, check_number
from .base import (
    MAX_DIMENSION,
    Section,
    check_outer,
    circle_points,
    rectangle_points,
    trapezoid_points,
)

__all__ = [
    "HollowCircle",
    "HollowRectangle",
    "HollowTrapezoid",
    "SolidCircle",
    "SolidRectangle",
    "SolidTrapezoid",
]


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
class SolidCircle(Section):
    """Solid circle of radius ``r`` [m]."""

    r: float
    kind: ClassVar[str] = "solid_circle"
    label: ClassVar[str] = "Solid circle"
    equal_area_dimension: ClassVar[str] = "r"
    descriptions: ClassVar[Mapping[str, str]] = {"r": "radius"}
    _formula = staticmethod(_solid_circle)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return circle_points(self.r, self.r, n_arc), None


@dataclasses.dataclass(frozen=True)
class HollowCircle(Section):
    """Hollow circle (tube): INNER radius ``r`` and wall ``t`` [m]; outer radius ``r + t``."""

    r: float
    t: float
    kind: ClassVar[str] = "hollow_circle"
    label: ClassVar[str] = "Hollow circle"
    equal_area_dimension: ClassVar[str] = "t"
    descriptions: ClassVar[Mapping[str, str]] = {"r": "inner radius", "t": "wall thickness"}
    _formula = staticmethod(_hollow_circle)

    def _check_shape(self) -> None:
        check_outer(self, {"outer radius": self.r + self.t})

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
        return circle_points(outer, outer, n_arc), circle_points(self.r, outer, n_arc)[::-1]


@dataclasses.dataclass(frozen=True)
class SolidRectangle(Section):
    """Solid rectangle: width ``a`` and height ``b`` [m]."""

    a: float
    b: float
    kind: ClassVar[str] = "solid_rectangle"
    label: ClassVar[str] = "Solid rectangle"
    equal_area_dimension: ClassVar[str] = "b"
    descriptions: ClassVar[Mapping[str, str]] = {"a": "width", "b": "height"}
    _formula = staticmethod(_solid_rectangle)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return rectangle_points(self.a, self.b), None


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
    equal_area_dimension: ClassVar[str] = "t"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "inner width",
        "b": "inner height",
        "t": "wall thickness",
    }
    _formula = staticmethod(_hollow_rectangle)

    def _check_shape(self) -> None:
        t = self.t
        check_outer(self, {"outer width": self.a + 2 * t, "outer height": self.b + 2 * t})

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
        outer = rectangle_points(self.a + 2 * t, self.b + 2 * t)
        return outer, rectangle_points(self.a, self.b, base=t)[::-1]


def _trapezoid_interval(
    section: SolidTrapezoid | HollowTrapezoid, name: str
) -> tuple[float, float]:
    """The short side stays below the long one (for the equal-area solver)."""
    if name == "b":
        return 0.0, section.a
    if name == "a":
        return section.b, MAX_DIMENSION
    return 0.0, MAX_DIMENSION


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
    equal_area_dimension: ClassVar[str] = "h"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "long parallel side",
        "b": "short parallel side",
        "h": "height",
    }
    _formula = staticmethod(_trapezoid)

    def _check_shape(self) -> None:
        _check_trapezoid(self.kind, self.a, self.b)

    def free_interval(self, name: str) -> tuple[float, float]:  # noqa: D102
        return _trapezoid_interval(self, name)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        return trapezoid_points(self.a, self.b, self.h), None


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
    equal_area_dimension: ClassVar[str] = "t"
    descriptions: ClassVar[Mapping[str, str]] = {
        "a": "inner long parallel side",
        "b": "inner short parallel side",
        "h": "inner height",
        "t": "wall thickness",
    }
    _formula = staticmethod(_hollow_trapezoid)

    def free_interval(self, name: str) -> tuple[float, float]:  # noqa: D102
        return _trapezoid_interval(self, name)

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
        check_outer(self, {"outer height": outer_height})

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
        inner = trapezoid_points(self.a, self.b, self.h, base=self.t)[::-1]
        return trapezoid_points(ao, bo, ho), inner
