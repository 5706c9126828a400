r"""Any polygon with holes: area, centroid and second moments by Green's theorem.

All quantities in SI: m, m², m⁴. For a ring of vertices :math:`(w_i, v_i)` run
counter-clockwise, with :math:`c_i = w_i v_{i+1} - w_{i+1} v_i`,

.. math::

    A = \tfrac12 \sum c_i,\quad
    \int v\,dA = \tfrac16 \sum (v_i + v_{i+1}) c_i,\quad
    \int v^2 dA = \tfrac1{12} \sum (v_i^2 + v_i v_{i+1} + v_{i+1}^2) c_i,

    \int w v\,dA = \tfrac1{24} \sum (w_i v_{i+1} + 2 w_i v_i + 2 w_{i+1} v_{i+1}
    + w_{i+1} v_i) c_i

(and the same with ``w`` for ``v``); a hole is a ring run clockwise, so it subtracts.
Moved to the centroid by the parallel-axis theorem. Exact for polygons (checked against the
``sectionproperties`` finite-element package for random polygons).

A polygon's single dimension, for tolerances and the equal-area solver, is its overall
``height`` [m]: a dimension error of δ scales the whole shape by 1 + δ.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar, cast

import numpy as np

from ..errors import InvalidParameterError
from .base import MAX_DIMENSION, MIN_DIMENSION, Section

__all__ = ["MAX_VERTICES", "Polygon"]

#: Most vertices accepted per ring (the shape checks compare every pair of edges).
MAX_VERTICES = 500

Ring = tuple[tuple[float, float], ...]


def _ring_integrals(p: np.ndarray) -> np.ndarray:
    """[A, ∫w, ∫v, ∫w², ∫v², ∫wv] of one ring (signed by its orientation)."""
    w, v = p[:, 0], p[:, 1]
    w1, v1 = np.roll(w, -1), np.roll(v, -1)
    c = w * v1 - w1 * v
    return np.array([
        c.sum() / 2,
        ((w + w1) * c).sum() / 6,
        ((v + v1) * c).sum() / 6,
        ((w * w + w * w1 + w1 * w1) * c).sum() / 12,
        ((v * v + v * v1 + v1 * v1) * c).sum() / 12,
        ((w * v1 + 2 * w * v + 2 * w1 * v1 + w1 * v) * c).sum() / 24,
    ])  # fmt: skip


def _signed_area(p: np.ndarray) -> float:
    return float(_ring_integrals(p)[0])


def _edges(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return p, np.roll(p, -1, axis=0)


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (
        b[..., 0] - o[..., 0]
    )


def _crossings(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Whether each edge a (rows) meets each edge b (columns), touching included."""
    a0, a1 = a0[:, None, :], a1[:, None, :]
    b0, b1 = b0[None, :, :], b1[None, :, :]
    d1, d2 = _cross(b0, b1, a0), _cross(b0, b1, a1)
    d3, d4 = _cross(a0, a1, b0), _cross(a0, a1, b1)
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)

    def on(p, q, r, d):  # r on segment p-q, collinear
        return (d == 0) & (np.minimum(p[..., 0], q[..., 0]) <= r[..., 0]) & (
            r[..., 0] <= np.maximum(p[..., 0], q[..., 0])) & (
            np.minimum(p[..., 1], q[..., 1]) <= r[..., 1]) & (
            r[..., 1] <= np.maximum(p[..., 1], q[..., 1]))  # fmt: skip

    return (
        proper | on(b0, b1, a0, d1) | on(b0, b1, a1, d2) | on(a0, a1, b0, d3) | on(a0, a1, b1, d4)
    )


def _inside(point: np.ndarray, ring: np.ndarray) -> bool:
    """Whether ``point`` is inside ``ring`` (ray casting; not on its boundary)."""
    w, v = ring[:, 0], ring[:, 1]
    w1, v1 = np.roll(w, -1), np.roll(v, -1)
    crosses = (v > point[1]) != (v1 > point[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        at = w + (point[1] - v) * (w1 - w) / (v1 - v)
    return bool(np.count_nonzero(crosses & (point[0] < at)) % 2)


def _ring(name: str, raw: Any) -> np.ndarray:
    try:
        p = np.array(raw, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError(name, raw, "a sequence of (w, v) vertices [m]") from None
    if p.ndim != 2 or p.shape[1] != 2 or not 3 <= len(p) <= MAX_VERTICES:
        raise InvalidParameterError(
            name, raw, f"3 to {MAX_VERTICES} (w, v) vertices [m]", "Give each vertex as (w, v)."
        )
    if not np.all(np.isfinite(p)):
        raise InvalidParameterError(name, raw, "finite coordinates [m]")
    if len(p) > 3 and np.allclose(p[0], p[-1]):
        p = p[:-1]  # a closing vertex repeating the first
    if abs(_signed_area(p)) <= (MIN_DIMENSION**2):
        raise InvalidParameterError(name, raw, "vertices enclosing a non-zero area")
    return p


def _check_simple(rings: list[tuple[str, np.ndarray]]) -> None:
    """Raise if a ring crosses itself or another (neighbouring edges may share a vertex)."""
    for i, (name_i, p) in enumerate(rings):
        a0, a1 = _edges(p)
        meets = _crossings(a0, a1, a0, a1)
        n = len(p)
        k = np.arange(n)
        meets[k, k] = meets[k, (k + 1) % n] = meets[(k + 1) % n, k] = False
        if np.any(meets):
            e, f = (int(x) for x in np.argwhere(meets)[0])
            raise InvalidParameterError(
                name_i, f"edges {e} and {f} meet", "a simple polygon (no edge crossing another)",
                "List the vertices in order around the boundary.",
            )  # fmt: skip
        for name_j, q in rings[i + 1 :]:
            if np.any(_crossings(a0, a1, *_edges(q))):
                raise InvalidParameterError(
                    name_j, f"it meets {name_i}", "a hole strictly inside the outline, "
                    "touching neither the outline nor another hole",
                )  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Polygon(Section):
    """Any simple polygon with holes, by its vertices (w, v) [m].

    Parameters
    ----------
    outer : sequence of (w, v)
        The outline's vertices in order (either direction), 3 to :data:`MAX_VERTICES`.
    holes : sequence of sequences of (w, v)
        Each hole's vertices; each hole strictly inside the outline, apart from the others.
    height : float, optional
        The overall height the shape is scaled to [m] (default: that of the vertices as
        given). It is the polygon's one dimension: its tolerance scales the whole shape.

    The vertices are stored counter-clockwise (holes clockwise), moved so that the lowest
    point is at ``v = 0``, and scaled to ``height``.
    """

    outer: Ring
    holes: tuple[Ring, ...] = ()
    height: float | None = None
    kind: ClassVar[str] = "polygon"
    label: ClassVar[str] = "Polygon"
    equal_area_dimension: ClassVar[str] = "height"
    descriptions: ClassVar[Mapping[str, str]] = {"height": "overall height (scales the shape)"}
    _integrals: np.ndarray = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        outer = _ring("polygon.outer", self.outer)
        if not isinstance(self.holes, list | tuple):
            raise InvalidParameterError("polygon.holes", self.holes, "a sequence of rings")
        holes = [_ring(f"polygon.holes[{k}]", h) for k, h in enumerate(self.holes)]
        natural = float(outer[:, 1].max() - outer[:, 1].min())
        height = natural if self.height is None else self.height
        object.__setattr__(self, "height", height)
        super().__post_init__()  # validates height as a dimension
        scale, base = cast(float, self.height) / natural, outer[:, 1].min()
        if abs(scale - 1.0) <= 8 * np.finfo(float).eps:
            # Already at its height (up to rounding): keep the vertices as they are, so
            # that a polygon rebuilt from its own vertices and height is the same polygon.
            scale = 1.0
        outer = (outer - (0.0, base)) * scale
        holes = [(h - (0.0, base)) * scale for h in holes]
        if _signed_area(outer) < 0:
            outer = outer[::-1]
        holes = [h[::-1] if _signed_area(h) > 0 else h for h in holes]
        width = float(outer[:, 0].max() - outer[:, 0].min())
        if width > MAX_DIMENSION or width < MIN_DIMENSION:
            valid = f"a width from {MIN_DIMENSION:g} to {MAX_DIMENSION:g} m"
            raise InvalidParameterError("polygon.outer", f"width {width:g} m", valid)
        _check_simple([("polygon.outer", outer)]
                      + [(f"polygon.holes[{k}]", h) for k, h in enumerate(holes)])  # fmt: skip
        for k, h in enumerate(holes):
            if not _inside(h[0], outer):
                raise InvalidParameterError(f"polygon.holes[{k}]", "outside the outline",
                                            "a hole strictly inside the outline")  # fmt: skip
            for j, other in enumerate(holes):
                if j != k and _inside(h[0], other):
                    raise InvalidParameterError(
                        f"polygon.holes[{k}]", f"inside polygon.holes[{j}]",
                        "holes apart from each other")  # fmt: skip
        object.__setattr__(self, "outer", tuple(map(tuple, outer.tolist())))
        object.__setattr__(self, "holes", tuple(tuple(map(tuple, h.tolist())) for h in holes))
        total = _ring_integrals(outer) + sum((_ring_integrals(h) for h in holes), np.zeros(6))
        if total[0] <= MIN_DIMENSION**2:
            raise InvalidParameterError("polygon.holes", "they leave no area", "holes smaller "
                                        "than the outline")  # fmt: skip
        object.__setattr__(self, "_integrals", total)

    @classmethod
    def dimension_names(cls) -> tuple[str, ...]:  # noqa: D102
        return ("height",)

    def _centroidal(self) -> tuple[float, float, float, float, float, float]:
        a, sw, sv, sww, svv, swv = self._integrals
        w_bar, v_bar = sw / a, sv / a
        return (a, v_bar, svv - a * v_bar**2, sww - a * w_bar**2, w_bar,
                swv - a * w_bar * v_bar)  # fmt: skip

    def formula(self, height: Any) -> tuple[Any, Any, Any, Any]:  # type: ignore[override]
        """Area, centroid and second moments of the shape scaled to ``height``.

        Takes floats, arrays and complex numbers, like the closed forms.
        """
        a, v_bar, i_h, i_w, _, _ = self._centroidal()
        s = height / self.height
        return a * s * s, v_bar * s, i_h * s**4, i_w * s**4

    def offsets(self, height: Any) -> tuple[Any, Any]:  # type: ignore[override]  # noqa: D102
        _, _, _, _, w_bar, i_hw = self._centroidal()
        s = height / self.height
        return w_bar * s, i_hw * s**4

    def boundary(self, n_arc: int = 96) -> tuple[np.ndarray, list[np.ndarray]]:  # noqa: D102
        return np.array(self.outer), [np.array(h) for h in self.holes]

    def outline(self, n_arc: int = 96) -> tuple[np.ndarray, np.ndarray | None]:
        """Outer boundary and the only hole; with several holes, see :meth:`boundary`.

        Raises
        ------
        InvalidParameterError
            If the polygon has more than one hole.
        """
        if len(self.holes) > 1:
            raise InvalidParameterError("polygon.holes", f"{len(self.holes)} holes",
                                        "at most one for outline(); use boundary()")  # fmt: skip
        return np.array(self.outer), np.array(self.holes[0]) if self.holes else None
