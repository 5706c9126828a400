"""Catalogue sections: I-beam, channel, tee, angle and rectangular tube, in closed form.

All quantities in SI: m, m², m⁴. Unlike the paper's hollow sections, these take their
OUTER sizes, as catalogues give them: overall width ``b`` (horizontal, ``w``) and overall
height ``h`` (vertical, ``v``), and wall or plate thicknesses. Each shape sits with its
lowest point on ``v = 0`` and its bounding box centred on ``w = 0``.

Every property is a sum over the shape's rectangles (a tube's hole counted negative),
moved to the centroid by the parallel-axis theorem: arithmetic only, so the formulas take
arrays and complex numbers like the paper's. The channel and the angle are not symmetric
about ``w = 0``: their centroid's width coordinate and, for the angle, the product of
inertia are given too (``centroid_width``, ``product_moment``). Checked against the
``sectionproperties`` finite-element package (``tests/validation``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np

from ..errors import InvalidParameterError
from .base import MAX_DIMENSION, Section

__all__ = ["Angle", "Channel", "IBeam", "RectangularTube", "Tee"]

#: A rectangle of a composite shape: (width, height, centre w, centre v, sign).
Rect = tuple[Any, Any, Any, Any, int]


def _composite(rects: Sequence[Rect]) -> tuple[Any, Any, Any, Any, Any, Any]:
    """(area, v̄, I_height, I_width, w̄, product moment) of a sum of rectangles."""
    area = sum(s * b * h for b, h, _, _, s in rects)
    w_bar = sum(s * b * h * wc for b, h, wc, _, s in rects) / area
    v_bar = sum(s * b * h * vc for b, h, _, vc, s in rects) / area
    i_h = sum(s * (b * h**3 / 12 + b * h * (vc - v_bar) ** 2) for b, h, _, vc, s in rects)
    i_w = sum(s * (h * b**3 / 12 + b * h * (wc - w_bar) ** 2) for b, h, wc, _, s in rects)
    i_hw = sum(s * b * h * (wc - w_bar) * (vc - v_bar) for b, h, wc, vc, s in rects)
    return area, v_bar, i_h, i_w, w_bar, i_hw


def _ibeam(b: Any, h: Any, tf: Any, tw: Any) -> list[Rect]:
    return [(b, tf, 0 * b, tf / 2, 1), (b, tf, 0 * b, h - tf / 2, 1),
            (tw, h - 2 * tf, 0 * b, h / 2, 1)]  # fmt: skip


def _channel(b: Any, h: Any, tf: Any, tw: Any) -> list[Rect]:
    # The web on the left (w = -b/2), the flanges reaching right.
    return [(tw, h, -b / 2 + tw / 2, h / 2, 1), (b - tw, tf, tw / 2, tf / 2, 1),
            (b - tw, tf, tw / 2, h - tf / 2, 1)]  # fmt: skip


def _tee(b: Any, h: Any, tf: Any, tw: Any) -> list[Rect]:
    # The flange on top, the stem below it.
    return [(b, tf, 0 * b, h - tf / 2, 1), (tw, h - tf, 0 * b, (h - tf) / 2, 1)]


def _angle(b: Any, h: Any, t: Any) -> list[Rect]:
    # The vertical leg on the left, the horizontal leg along the base.
    return [(t, h, -b / 2 + t / 2, h / 2, 1), (b - t, t, t / 2, t / 2, 1)]


def _tube(b: Any, h: Any, tw: Any, tf: Any) -> list[Rect]:
    return [(b, h, 0 * b, h / 2, 1), (b - 2 * tw, h - 2 * tf, 0 * b, h / 2, -1)]


def _properties(shape: Any) -> Any:
    def formula(*dims: Any) -> tuple[Any, Any, Any, Any]:
        return _composite(shape(*dims))[:4]

    return staticmethod(formula)


def _offsets(shape: Any) -> Any:
    def formula(*dims: Any) -> tuple[Any, Any]:
        return _composite(shape(*dims))[4:]

    return staticmethod(formula)


def _points(rects: list[Rect]) -> list[np.ndarray]:
    return [np.array([[wc - b / 2, vc - h / 2], [wc + b / 2, vc - h / 2],
                      [wc + b / 2, vc + h / 2], [wc - b / 2, vc + h / 2]])
            for b, h, wc, vc, _ in rects]  # fmt: skip


class _Plates(Section):
    """Shared validation: each thickness below its limit (a fraction of a size)."""

    #: thickness name → (size name, fraction): thickness < fraction × size.
    _limits: ClassVar[Mapping[str, tuple[str, float]]]

    def _check_shape(self) -> None:
        for thick, (size, fraction) in self._limits.items():
            limit = fraction * getattr(self, size)
            if getattr(self, thick) >= limit:
                share = "" if fraction == 1 else f"{fraction:g} × "
                raise InvalidParameterError(
                    f"{self.kind}.{thick}",
                    getattr(self, thick),
                    f"< {share}{size} = {limit:g} m",
                    f"Make {thick} thinner or {size} larger.",
                )

    def free_interval(self, name: str) -> tuple[float, float]:
        low, high = 0.0, MAX_DIMENSION
        for thick, (size, fraction) in self._limits.items():
            if name == thick:
                high = min(high, fraction * getattr(self, size))
            elif name == size:
                low = max(low, getattr(self, thick) / fraction)
        return low, high


@dataclasses.dataclass(frozen=True)
class _Flanged(_Plates):
    """The four dimensions of the I-beam, the channel and the tee [m]."""

    b: float
    h: float
    tf: float
    tw: float


@dataclasses.dataclass(frozen=True)
class IBeam(_Flanged):
    """I-beam (H-section), symmetric about both axes.

    Flange width ``b``, overall height ``h``, flange thickness ``tf`` and web thickness
    ``tw`` [m].
    """

    kind: ClassVar[str] = "i_beam"
    label: ClassVar[str] = "I-beam"
    equal_area_dimension: ClassVar[str] = "tw"
    example: ClassVar[Mapping[str, float]] = {"b": 0.05, "h": 0.1, "tf": 0.008, "tw": 0.005}
    descriptions: ClassVar[Mapping[str, str]] = {
        "b": "flange width", "h": "overall height", "tf": "flange thickness",
        "tw": "web thickness",
    }  # fmt: skip
    _limits: ClassVar[Mapping[str, tuple[str, float]]] = {"tf": ("h", 0.5), "tw": ("b", 1.0)}
    _formula = _properties(_ibeam)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        b, h, tf, tw = self.b, self.h, self.tf, self.tw
        return np.array([[-b / 2, 0], [b / 2, 0], [b / 2, tf], [tw / 2, tf], [tw / 2, h - tf],
                         [b / 2, h - tf], [b / 2, h], [-b / 2, h], [-b / 2, h - tf],
                         [-tw / 2, h - tf], [-tw / 2, tf], [-b / 2, tf]]), None  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Channel(_Flanged):
    """Channel (C-section), the web on the left, open to the right.

    Overall flange width ``b``, overall height ``h``, flange thickness ``tf`` and web
    thickness ``tw`` [m].
    """

    kind: ClassVar[str] = "channel"
    label: ClassVar[str] = "Channel"
    equal_area_dimension: ClassVar[str] = "tw"
    example: ClassVar[Mapping[str, float]] = {"b": 0.04, "h": 0.08, "tf": 0.007, "tw": 0.006}
    descriptions: ClassVar[Mapping[str, str]] = {
        "b": "flange width (overall)", "h": "overall height", "tf": "flange thickness",
        "tw": "web thickness",
    }  # fmt: skip
    _limits: ClassVar[Mapping[str, tuple[str, float]]] = {"tf": ("h", 0.5), "tw": ("b", 1.0)}
    _formula = _properties(_channel)
    _offset_formula = _offsets(_channel)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        b, h, tf, tw = self.b, self.h, self.tf, self.tw
        x0 = -b / 2
        return np.array([[x0, 0], [b / 2, 0], [b / 2, tf], [x0 + tw, tf], [x0 + tw, h - tf],
                         [b / 2, h - tf], [b / 2, h], [x0, h]]), None  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Tee(_Flanged):
    """Tee (T-section), the flange on top.

    Flange width ``b``, overall height ``h``, flange thickness ``tf`` and stem thickness
    ``tw`` [m].
    """

    kind: ClassVar[str] = "tee"
    label: ClassVar[str] = "Tee"
    equal_area_dimension: ClassVar[str] = "tw"
    example: ClassVar[Mapping[str, float]] = {"b": 0.06, "h": 0.06, "tf": 0.008, "tw": 0.008}
    descriptions: ClassVar[Mapping[str, str]] = {
        "b": "flange width", "h": "overall height", "tf": "flange thickness",
        "tw": "stem thickness",
    }  # fmt: skip
    _limits: ClassVar[Mapping[str, tuple[str, float]]] = {"tf": ("h", 1.0), "tw": ("b", 1.0)}
    _formula = _properties(_tee)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        b, h, tf, tw = self.b, self.h, self.tf, self.tw
        return np.array([[-tw / 2, 0], [tw / 2, 0], [tw / 2, h - tf], [b / 2, h - tf],
                         [b / 2, h], [-b / 2, h], [-b / 2, h - tf],
                         [-tw / 2, h - tf]]), None  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Angle(_Plates):
    """Angle (L-section), not symmetric: its principal axes are inclined.

    Horizontal leg ``b``, vertical leg ``h`` (both overall) and thickness ``t`` [m];
    ``product_moment`` ≠ 0.
    """

    b: float
    h: float
    t: float
    kind: ClassVar[str] = "angle"
    label: ClassVar[str] = "Angle"
    equal_area_dimension: ClassVar[str] = "t"
    example: ClassVar[Mapping[str, float]] = {"b": 0.05, "h": 0.05, "t": 0.0135}
    descriptions: ClassVar[Mapping[str, str]] = {
        "b": "horizontal leg", "h": "vertical leg", "t": "thickness",
    }  # fmt: skip
    _limits: ClassVar[Mapping[str, tuple[str, float]]] = {"t": ("b", 1.0)}
    _formula = _properties(_angle)
    _offset_formula = _offsets(_angle)

    def _check_shape(self) -> None:
        super()._check_shape()
        if self.t >= self.h:
            raise InvalidParameterError(f"{self.kind}.t", self.t, f"< h = {self.h:g} m",
                                        "Make t thinner or h larger.")  # fmt: skip

    def free_interval(self, name: str) -> tuple[float, float]:  # noqa: D102
        low, high = super().free_interval(name)
        if name == "t":
            high = min(high, self.h)
        elif name == "h":
            low = max(low, self.t)
        return low, high

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        b, h, t = self.b, self.h, self.t
        x0 = -b / 2
        return np.array([[x0, 0], [b / 2, 0], [b / 2, t], [x0 + t, t], [x0 + t, h],
                         [x0, h]]), None  # fmt: skip


@dataclasses.dataclass(frozen=True)
class RectangularTube(_Plates):
    """Rectangular hollow section, in catalogue terms, with walls of their own.

    OUTER width ``b`` and height ``h``, side walls ``tw`` and top and bottom walls ``tf``
    [m] (the paper's hollow rectangle has inner sizes and one wall).
    """

    b: float
    h: float
    tw: float
    tf: float
    kind: ClassVar[str] = "rectangular_tube"
    label: ClassVar[str] = "Rectangular tube"
    equal_area_dimension: ClassVar[str] = "tf"
    example: ClassVar[Mapping[str, float]] = {"b": 0.04, "h": 0.07, "tw": 0.004, "tf": 0.006}
    descriptions: ClassVar[Mapping[str, str]] = {
        "b": "outer width", "h": "outer height", "tw": "side wall thickness",
        "tf": "top and bottom wall thickness",
    }  # fmt: skip
    _limits: ClassVar[Mapping[str, tuple[str, float]]] = {"tw": ("b", 0.5), "tf": ("h", 0.5)}
    _formula = _properties(_tube)

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:  # noqa: D102
        outer, inner = _points(_tube(self.b, self.h, self.tw, self.tf))
        return outer, inner[::-1]
