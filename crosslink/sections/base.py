r"""The cross-section base: properties, the registry of families, equal-area solving.

All quantities in SI: m, m², m⁴.

Each section is drawn in its own plane with the *width* ``w`` horizontal and the *height*
``v`` vertical, its lowest point on the line ``v = 0``. Its properties are

* ``area`` -- :math:`A` [m²];
* ``centroid`` -- height of the centroid above the base, :math:`\bar v` [m];
* ``second_moment_height`` -- :math:`\int (v - \bar v)^2\,dA` [m⁴], the second moment
  over the height direction (about the horizontal centroidal axis);
* ``second_moment_width`` -- :math:`\int (w - \bar w)^2\,dA` [m⁴], over the width
  direction (about the vertical centroidal axis; :math:`\bar w = 0` for a shape symmetric
  about ``w = 0``, as the paper's six are);

and, for stress and unsymmetric shapes, :attr:`Section.centroid_width` (:math:`\bar w`),
:attr:`Section.product_moment` (:math:`\int (w-\bar w)(v-\bar v)\,dA`) and
:meth:`Section.extreme_fibre`.

Which of the two directions lies in the arm's plane of motion is the
``in_plane_axis`` option of :func:`in_plane_moments` (default ``"height"``).

A family is a frozen dataclass subclass of :class:`Section` with its dimensions as float
fields [m], a closed form, an outline and its own validation; defining it registers it in
:data:`SECTION_TYPES` under its ``kind``, which is all the command line, the CSV and the
figures need. The formulas are written with arithmetic and ``sqrt`` only, so they accept
numpy arrays (one value per run of a study) and complex numbers (for exact complex-step
derivatives in :mod:`crosslink.sensitivity`). Validation lives in the classes, not in the
formulas.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any, ClassVar, Protocol

import numpy as np

from ..errors import InvalidParameterError, NoSolutionError, check_choice, check_number
from ..roots import brentq

__all__ = [
    "IN_PLANE_AXES",
    "MAX_DIMENSION",
    "MIN_DIMENSION",
    "SECTION_TYPES",
    "Section",
    "SectionProperties",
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


#: Every registered section family, by its ``kind`` (filled as families are defined).
SECTION_TYPES: dict[str, type[Section]] = {}


@dataclasses.dataclass(frozen=True)
class Section:
    """Base class of every cross-section family; frozen and hashable.

    Subclasses declare their dimensions as float fields [m], a closed form ``_formula``
    (dimensions → area, centroid, I_height, I_width), an :meth:`outline`, and, where the
    shape is not symmetric about ``w = 0``, ``_offset_formula`` (dimensions → w̄, product
    moment). A subclass with its own ``kind`` is registered in :data:`SECTION_TYPES`.
    """

    kind: ClassVar[str]
    label: ClassVar[str]
    descriptions: ClassVar[Mapping[str, str]]
    _formula: ClassVar[Callable[..., tuple[Any, Any, Any, Any]]]
    _offset_formula: ClassVar[Callable[..., tuple[Any, Any]] | None] = None
    #: The dimension that keeps a common area by default (a wall, a web, a side) when
    #: the dashboard's "keep equal area" or a design file's ``equal_area`` re-solves one.
    equal_area_dimension: ClassVar[str]
    #: Dimensions to start from [m]: a catalogue-like size near the paper's area (the
    #: paper's own six start from its Table 2, :func:`crosslink.presets.example_section`).
    example: ClassVar[Mapping[str, float]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "kind" in cls.__dict__:
            if cls.kind in SECTION_TYPES:
                raise TypeError(f"a section family {cls.kind!r} is already registered")
            SECTION_TYPES[cls.kind] = cls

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
        (A polygon with several holes gives them all in :meth:`boundary`.)
        """
        raise NotImplementedError  # pragma: no cover - every subclass defines it

    def boundary(self, n_arc: int = 96) -> tuple[np.ndarray, list[np.ndarray]]:
        """The outer boundary and every hole, as ``(k, 2)`` arrays of (w, v) points [m]."""
        outer, inner = self.outline(n_arc)
        return outer, [] if inner is None else [inner]

    def offsets(self, *dimensions: Any) -> tuple[Any, Any]:
        """(w̄ [m], product moment [m⁴]) of raw dimensions (arrays welcome), like formula."""
        if self._offset_formula is None:
            zero = 0.0 * dimensions[0]
            return zero, zero
        return self._offset_formula(*dimensions)

    @property
    def centroid_width(self) -> float:
        """Width coordinate of the centroid, w̄ [m] (0 for a shape symmetric about w = 0)."""
        return float(self.offsets(*self.dimensions.values())[0])

    @property
    def product_moment(self) -> float:
        """Product of inertia ∫(w − w̄)(v − v̄) dA [m⁴] (0 for a symmetric shape)."""
        return float(self.offsets(*self.dimensions.values())[1])

    def extreme_fibre(self, in_plane_axis: str = "height") -> float:
        """Distance from the centroidal axis to the farthest fibre in the plane [m].

        The bending stress at the root is M c / I with this ``c``, in the direction that
        ``in_plane_axis`` puts in the plane of motion (the height ``v`` or the width ``w``).
        """
        check_choice("in_plane_axis", in_plane_axis, IN_PLANE_AXES)
        # Circles are drawn as n-gons from the angle 0: any n divisible by 4 has their
        # extreme points at 90° steps, so 4 is exact and cheapest.
        outer, _ = self.boundary(n_arc=4)
        if in_plane_axis == "height":
            return float(np.max(np.abs(outer[:, 1] - self.properties.centroid)))
        return float(np.max(np.abs(outer[:, 0] - self.centroid_width)))

    def free_interval(self, name: str) -> tuple[float, float]:
        """Open interval of valid values of dimension ``name``, the others held [m].

        The equal-area solver searches it; a family with coupled limits (a trapezoid's
        short side below its long one, a wall below half a side) narrows it.
        """
        return 0.0, MAX_DIMENSION


class _Hollow(Protocol):
    """A hollow family (its wall thickness ``t``), as :func:`check_outer` reads it."""

    kind: ClassVar[str]

    @property
    def t(self) -> float: ...


def check_outer(section: _Hollow, sizes: dict[str, float]) -> None:
    """Raise if an outer size of a hollow section exceeds MAX_DIMENSION."""
    for what, size in sizes.items():
        if size > MAX_DIMENSION:
            raise InvalidParameterError(
                f"{section.kind}.t",
                section.t,
                f"small enough that the {what} stays <= {MAX_DIMENSION:g} m (it is {size:.4g} m)",
                "Make the section or its wall smaller.",
            )


def circle_points(radius: float, centre: float, n: int) -> np.ndarray:
    phi = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([radius * np.cos(phi), centre + radius * np.sin(phi)])


def trapezoid_points(a: float, b: float, h: float, base: float = 0.0) -> np.ndarray:
    return np.array([[-a / 2, base], [a / 2, base], [b / 2, base + h], [-b / 2, base + h]])


def rectangle_points(a: float, b: float, base: float = 0.0) -> np.ndarray:
    return trapezoid_points(a, a, b, base)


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
    low, high = section.free_interval(free)

    def area(x: float) -> float:
        values = [x if n == free else dims[n] for n in names]
        return float(section.formula(*values)[0])

    def residual(x: float) -> float:
        return area(x) - target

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
        # from the areas themselves: residual + target loses them to rounding when the
        # target is far larger (review finding: "0 to 0 m²" for a target of 1e300 m²)
        areas = np.array([area(x) for x in grid])
        reach_lo, reach_hi = float(areas.min()), float(areas.max())
        others = ", ".join(f"{n} = {dims[n]:g} m" for n in names if n != free)
        raise NoSolutionError(
            f"No {section.kind}.{free} in ({low:g}, {high:g}) m gives the area {target:.6g} m²"
            + (f" with {others}" if others else "")
            + f": the reachable areas are {reach_lo:.6g} to {reach_hi:.6g} m². Change "
            + ("the other dimensions (a thinner wall or smaller sides) or " if others else "")
            + "the target."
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
