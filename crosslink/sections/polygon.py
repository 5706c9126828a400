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

Limits, checked before any work: at most :data:`MAX_VERTICES` vertices per ring,
:data:`MAX_HOLES` holes and :data:`MAX_TOTAL_VERTICES` vertices in all. The shape check
compares every pair of edges (vectorised, in blocks), so its cost is bounded by the square
of :data:`MAX_TOTAL_VERTICES`: about 0.1 s on the reference machine
(``benchmarks/bench_polygon.py``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar, cast

import numpy as np

from ..errors import InvalidParameterError
from .base import MAX_DIMENSION, MIN_DIMENSION, Section

__all__ = ["MAX_HOLES", "MAX_TOTAL_VERTICES", "MAX_VERTICES", "Polygon"]

#: Most vertices accepted per ring.
MAX_VERTICES = 500
#: Most holes accepted.
MAX_HOLES = 100
#: Most vertices accepted in all rings together (the shape check compares every pair of
#: edges: its cost grows with the square of this).
MAX_TOTAL_VERTICES = 2000
#: Rows of edge pairs compared at once in the shape check (bounds its memory).
_BLOCK = 256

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


def _inside_rings(points: np.ndarray, rings: list[np.ndarray]) -> np.ndarray:
    """Whether each point is inside each ring (ray casting), shape (points, rings).

    Points on a boundary are not asked about: the rings have been checked not to meet.
    """
    edges = np.concatenate(rings)
    ends = np.concatenate([np.roll(r, -1, axis=0) for r in rings])
    owner = np.repeat(np.arange(len(rings)), [len(r) for r in rings])
    w, v, w1, v1 = edges[:, 0], edges[:, 1], ends[:, 0], ends[:, 1]
    py, px = points[:, 1:2], points[:, 0:1]
    crosses = (v > py) != (v1 > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = w + (py - v) * (w1 - w) / (v1 - v)
    hits = (crosses & (px < at)).astype(np.int64)
    counts = np.zeros((len(points), len(rings)), dtype=np.int64)
    np.add.at(counts.T, owner, hits.T)
    return counts % 2 == 1


def _ring(name: str, raw: Any) -> np.ndarray:
    if isinstance(raw, list | tuple) and len(raw) > MAX_VERTICES:  # before any conversion
        raise InvalidParameterError(name, f"{len(raw)} vertices", f"3 to {MAX_VERTICES}")
    try:
        p = np.array(raw, dtype=float)
    except (TypeError, ValueError, OverflowError):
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
    """Raise if a ring crosses itself or another (neighbouring edges may share a vertex).

    Every pair of edges of all the rings is compared at once, :data:`_BLOCK` rows at a time
    (the upper triangle only): a few hundred thousand pairs per block, no Python loop over
    rings or holes.
    """
    points = [p for _, p in rings]
    a0 = np.concatenate(points)
    a1 = np.concatenate([np.roll(p, -1, axis=0) for p in points])
    sizes = np.array([len(p) for p in points])
    owner = np.repeat(np.arange(len(points)), sizes)
    index = np.arange(len(a0)) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    n_of = sizes[owner]
    for start in range(0, len(a0), _BLOCK):
        rows = slice(start, min(start + _BLOCK, len(a0)))
        meets = _crossings(a0[rows], a1[rows], a0[start:], a1[start:])
        i = np.arange(rows.start, rows.stop)[:, None]
        j = np.arange(start, len(a0))[None, :]
        same = owner[i] == owner[j]
        gap = (index[j] - index[i]) % n_of[i]
        # an edge meets itself and its two neighbours at their shared vertices
        meets &= j > i
        meets &= ~(same & ((gap == 1) | (gap == n_of[i] - 1)))
        if not np.any(meets):
            continue
        e, f = (int(x) for x in np.argwhere(meets)[0])
        e, f = e + start, f + start
        ring_e, ring_f = int(owner[e]), int(owner[f])
        if ring_e == ring_f:
            raise InvalidParameterError(
                rings[ring_e][0], f"edges {int(index[e])} and {int(index[f])} meet",
                "a simple polygon (no edge crossing another)",
                "List the vertices in order around the boundary.",
            )  # fmt: skip
        raise InvalidParameterError(
            rings[ring_f][0], f"it meets {rings[ring_e][0]}", "a hole strictly inside the "
            "outline, touching neither the outline nor another hole",
        )  # fmt: skip


def _check_nesting(outer: np.ndarray, holes: list[np.ndarray]) -> None:
    """Raise unless every hole is inside the outline and outside every other hole.

    The rings do not meet (:func:`_check_simple`), so one vertex of a hole tells.
    """
    if not holes:
        return
    firsts = np.array([h[0] for h in holes])
    inside = _inside_rings(firsts, [outer])[:, 0]
    if not np.all(inside):
        k = int(np.argmin(inside))
        raise InvalidParameterError(f"polygon.holes[{k}]", "outside the outline",
                                    "a hole strictly inside the outline")  # fmt: skip
    within = _inside_rings(firsts, holes)
    np.fill_diagonal(within, False)
    if np.any(within):
        k, j = (int(x) for x in np.argwhere(within)[0])
        raise InvalidParameterError(f"polygon.holes[{k}]", f"inside polygon.holes[{j}]",
                                    "holes apart from each other")  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Polygon(Section):
    """Any simple polygon with holes, by its vertices (w, v) [m].

    Parameters
    ----------
    outer : sequence of (w, v)
        The outline's vertices in order (either direction), 3 to :data:`MAX_VERTICES`.
    holes : sequence of sequences of (w, v)
        Each hole's vertices; each hole strictly inside the outline, apart from the others.
        At most :data:`MAX_HOLES` holes, and :data:`MAX_TOTAL_VERTICES` vertices in all.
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
        if len(self.holes) > MAX_HOLES:
            raise InvalidParameterError("polygon.holes", f"{len(self.holes)} holes",
                                        f"at most {MAX_HOLES}")  # fmt: skip
        holes = [_ring(f"polygon.holes[{k}]", h) for k, h in enumerate(self.holes)]
        total = len(outer) + sum(len(h) for h in holes)
        if total > MAX_TOTAL_VERTICES:
            raise InvalidParameterError("polygon", f"{total} vertices in all",
                                        f"at most {MAX_TOTAL_VERTICES} in the outline and "
                                        "the holes together")  # fmt: skip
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
        _check_nesting(outer, holes)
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
