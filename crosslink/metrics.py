"""Performance measures of a set of end positions (paper Eq. 9-15).

All quantities in SI: m, m², rad.

The Most Probable Point (MPP) is the mean end position, the Most Probable Distance
(MPD) its distance from the target; the 2x2 covariance of the end positions gives the
performance ellipse, whose semi-axes are ``scale`` times the square roots of its
eigenvalues and whose area is π times their product.

A spatial arm's tips have the same measures in three dimensions
(:func:`ellipsoid_measures`): the MPP and MPD in space, and the 3x3 covariance's error
ellipsoid, its three semi-axes ``scale`` √λ_k along the eigenvectors and its volume
4/3 π times their product.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .errors import InvalidParameterError, check_choice, check_number

__all__ = [
    "COVARIANCE_KINDS",
    "EllipseMeasures",
    "EllipsoidMeasures",
    "ellipse_from_moments",
    "ellipse_measures",
    "ellipse_outline",
    "ellipsoid_from_moments",
    "ellipsoid_measures",
    "measure_columns",
    "measures_of",
    "moments_measures",
]

#: ``"sample"`` divides by N - 1 (MATLAB's ``cov``), ``"population"`` by N.
COVARIANCE_KINDS = ("sample", "population")


@dataclasses.dataclass(frozen=True)
class EllipseMeasures:
    """MPP, MPD and the performance ellipse of a set of points.

    Attributes
    ----------
    mpp : tuple of float
        Most probable point, the mean (x, y) [m] (Eq. 9-10).
    target : tuple of float
        Target point (x, y) [m].
    dx, dy : float
        Signed components MPP - target [m].
    mpd : float
        Most probable distance ‖MPP − target‖ [m] (Eq. 11-12).
    covariance : tuple of tuple of float
        2x2 covariance matrix [m²] (Eq. 13).
    eigenvalues : tuple of float
        λ1 >= λ2 of the covariance [m²] (Eq. 14).
    semi_major, semi_minor : float
        ``scale`` √λ1 and ``scale`` √λ2 [m].
    orientation : float
        Angle of the major axis from the x axis, in (-π/2, π/2] [rad].
    area : float
        π · semi_major · semi_minor [m²] (Eq. 15).
    scale : float
        How many σ the ellipse spans.
    max_mahalanobis : float or None
        Largest Mahalanobis distance of any point from the MPP [σ]; ``inf`` if a
        point lies off the line of a degenerate (zero-area) ellipse; None without points.
    encloses_all : bool or None
        Whether every point lies inside or on the ellipse; None without points.
    n_points : int
        Number of points (0 for measures computed from moments).
    """

    mpp: tuple[float, float]
    target: tuple[float, float]
    dx: float
    dy: float
    mpd: float
    covariance: tuple[tuple[float, float], tuple[float, float]]
    eigenvalues: tuple[float, float]
    semi_major: float
    semi_minor: float
    orientation: float
    area: float
    scale: float
    max_mahalanobis: float | None
    encloses_all: bool | None
    n_points: int


def check_points(points: Any, minimum: int = 1, why: str = "", dims: int = 2) -> np.ndarray:
    """``points`` as a float array of shape (N, ``dims``), N >= ``minimum``, all finite.

    Parameters
    ----------
    points : array_like
        End positions [m].
    minimum : int
        Fewest points accepted.
    why : str
        Why that many are needed, appended to the message (e.g. " for the sample covariance").

    Raises
    ------
    InvalidParameterError
        If the points cannot be read as such an array, or any is not finite.
    """
    valid = f"a finite (N, {dims}) array of end positions [m] with N >= {minimum}{why}"
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError("points", points, valid) from None
    if array.ndim != 2 or array.shape[1] != dims or len(array) < minimum:
        raise InvalidParameterError("points", f"an array of shape {array.shape}", valid)
    bad = ~np.all(np.isfinite(array), axis=1)
    if bad.any():
        raise InvalidParameterError(
            "points", f"{int(bad.sum())} of {len(array)} points not finite", valid
        )
    return array


def ellipse_measures(
    points: np.ndarray,
    target: tuple[float, float] | np.ndarray,
    covariance: str = "sample",
    scale: float = 3.0,
) -> EllipseMeasures:
    """Compute MPP, MPD and the ``scale``-σ performance ellipse of ``points``.

    Parameters
    ----------
    points : array_like, shape (N, 2)
        End positions [m].
    target : array_like, shape (2,)
        Target position [m].
    covariance : {"sample", "population"}
        Divide by N - 1 (default, as MATLAB's ``cov``) or by N.
    scale : float
        Semi-axes are ``scale`` √λ (default 3).

    Returns
    -------
    EllipseMeasures

    Raises
    ------
    InvalidParameterError
        If the points are not a finite (N, 2) array with enough points for the
        covariance (N >= 2 for "sample"), or scale is not > 0.
    """
    mpp, cov, centred, scale = _moments(points, covariance, scale, 2)
    return _measures(mpp, cov, target, scale, centred)


def _moments(points: Any, covariance: str, scale: float, dims: int
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:  # fmt: skip
    """The checked points' mean, covariance, centred points and the checked scale."""
    check_choice("covariance", covariance, COVARIANCE_KINDS)
    scale = check_number("ellipse_scale", scale, low=0.0, high=100.0)
    need = 2 if covariance == "sample" else 1
    p = check_points(points, need, f" for the {covariance} covariance", dims=dims)
    n = p.shape[0]
    mpp = p.mean(axis=0)
    centred = p - mpp
    return mpp, centred.T @ centred / (n - 1 if covariance == "sample" else n), centred, scale


def ellipse_from_moments(
    mpp: np.ndarray, covariance: np.ndarray, target: Any, scale: float = 3.0
) -> EllipseMeasures:
    """The same measures from a mean [m] and a 2x2 covariance [m²] (no point cloud).

    Used by methods that propagate moments (unscented, first order); ``max_mahalanobis``
    and ``encloses_all`` are None and ``n_points`` is 0.
    """
    scale = check_number("ellipse_scale", scale, low=0.0, high=100.0)
    c = np.asarray(covariance, dtype=float)
    if c.shape != (2, 2) or not np.all(np.isfinite(c)):
        raise InvalidParameterError("covariance", c.shape, "a finite 2x2 matrix")
    return _measures(np.asarray(mpp, dtype=float), (c + c.T) / 2, target, scale, None)


def _measures(
    mpp: np.ndarray, cov: np.ndarray, target: Any, scale: float, centred: np.ndarray | None
) -> EllipseMeasures:
    goal = np.asarray(target, dtype=float).reshape(2)
    d = mpp - goal
    lam, vec = np.linalg.eigh(cov)  # ascending
    lam = np.clip(lam, 0.0, None)[::-1]
    major = vec[:, 1]
    orientation = float(np.arctan2(major[1], major[0]))
    if orientation <= -np.pi / 2:
        orientation += np.pi
    elif orientation > np.pi / 2:
        orientation -= np.pi
    semi = scale * np.sqrt(lam)
    maha = None if centred is None else _max_mahalanobis(centred, lam, vec[:, ::-1])
    return EllipseMeasures(
        mpp=(float(mpp[0]), float(mpp[1])),
        target=(float(goal[0]), float(goal[1])),
        dx=float(d[0]),
        dy=float(d[1]),
        mpd=float(np.hypot(d[0], d[1])),
        covariance=((float(cov[0, 0]), float(cov[0, 1])), (float(cov[1, 0]), float(cov[1, 1]))),
        eigenvalues=(float(lam[0]), float(lam[1])),
        semi_major=float(semi[0]),
        semi_minor=float(semi[1]),
        orientation=orientation,
        area=float(np.pi * semi[0] * semi[1]),
        scale=scale,
        max_mahalanobis=maha,
        encloses_all=None if maha is None else bool(maha <= scale * (1 + 1e-9)),
        n_points=0 if centred is None else len(centred),
    )


def _max_mahalanobis(centred: np.ndarray, lam: np.ndarray, axes: np.ndarray) -> float:
    """Largest √(dᵀ C⁻¹ d) over the points, in the eigenbasis (λ descending)."""
    coords = centred @ axes  # components along the principal axes, largest first
    if lam[0] == 0.0:
        return 0.0
    # An eigenvalue below round-off of the largest is a degenerate (flat) ellipse.
    tiny = lam[0] * 1e-24
    d2 = np.zeros(len(coords))
    for k in range(len(lam)):
        if lam[k] > tiny:
            d2 += coords[:, k] ** 2 / lam[k]
        elif np.any(np.abs(coords[:, k]) > 1e-12 * np.sqrt(lam[0])):
            return float("inf")
    return float(np.sqrt(d2.max()))


def measure_columns(m: EllipseMeasures | EllipsoidMeasures) -> dict[str, Any]:
    """The measures as the study table's columns (SI units), shared by every result table.

    A spatial arm's (:class:`EllipsoidMeasures`) have their own: x, y and z of the target,
    the MPP and its offset, the six entries of the covariance, its three eigenvalues, the
    three semi-axes and their directions, and the volume.
    """
    if isinstance(m, EllipsoidMeasures):
        return _ellipsoid_columns(m)
    return {
        "target_x": m.target[0],
        "target_y": m.target[1],
        "mpp_x": m.mpp[0],
        "mpp_y": m.mpp[1],
        "dx": m.dx,
        "dy": m.dy,
        "mpd": m.mpd,
        "cov_xx": m.covariance[0][0],
        "cov_xy": m.covariance[0][1],
        "cov_yy": m.covariance[1][1],
        "lambda_1": m.eigenvalues[0],
        "lambda_2": m.eigenvalues[1],
        "semi_major": m.semi_major,
        "semi_minor": m.semi_minor,
        "orientation": m.orientation,
        "area": m.area,
        "max_mahalanobis": m.max_mahalanobis,
        "encloses_all": m.encloses_all,
    }


def ellipse_outline(measures: EllipseMeasures, n: int = 181) -> np.ndarray:
    """Points on the performance ellipse around the MPP, shape ``(n, 2)`` [m]."""
    if not isinstance(measures, EllipseMeasures):
        raise InvalidParameterError("measures", measures, "an EllipseMeasures")
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= 100_000:
        raise InvalidParameterError("n", n, "an integer from 2 to 100,000")
    phi = np.linspace(0.0, 2 * np.pi, n)
    c, s = np.cos(measures.orientation), np.sin(measures.orientation)
    u = measures.semi_major * np.cos(phi)
    v = measures.semi_minor * np.sin(phi)
    return np.column_stack([measures.mpp[0] + c * u - s * v, measures.mpp[1] + s * u + c * v])


@dataclasses.dataclass(frozen=True)
class EllipsoidMeasures:
    """MPP, MPD and the error ellipsoid of a set of points in space (a spatial arm's tips).

    Attributes
    ----------
    mpp, target : tuple of 3 float
        The mean tip and the target (x, y, z) [m].
    offset : tuple of 3 float
        MPP − target [m].
    mpd : float
        ‖MPP − target‖ [m].
    covariance : tuple of 3 tuples of 3 float
        The 3x3 covariance [m²].
    eigenvalues : tuple of 3 float
        λ1 >= λ2 >= λ3 >= 0 [m²].
    semi_axes : tuple of 3 float
        ``scale`` √λ_k [m], largest first.
    axes : tuple of 3 tuples of 3 float
        The unit direction of each semi-axis, in the same order, each with its largest
        component positive.
    volume : float
        4/3 π times the product of the semi-axes [m³].
    scale : float
        How many σ the ellipsoid spans.
    max_mahalanobis : float or None
        Largest Mahalanobis distance of any point from the MPP [σ]; ``inf`` if a point lies
        off the subspace of a degenerate (flat) ellipsoid; None without points.
    encloses_all : bool or None
        Whether every point lies inside or on the ellipsoid; None without points.
    n_points : int
        Number of points (0 for measures from moments).
    """

    mpp: tuple[float, float, float]
    target: tuple[float, float, float]
    offset: tuple[float, float, float]
    mpd: float
    covariance: tuple[tuple[float, float, float], ...]
    eigenvalues: tuple[float, float, float]
    semi_axes: tuple[float, float, float]
    axes: tuple[tuple[float, float, float], ...]
    volume: float
    scale: float
    max_mahalanobis: float | None
    encloses_all: bool | None
    n_points: int

    @property
    def semi_major(self) -> float:
        """The largest semi-axis [m]."""
        return self.semi_axes[0]

    @property
    def semi_minor(self) -> float:
        """The smallest semi-axis [m]."""
        return self.semi_axes[2]


def ellipsoid_measures(
    points: np.ndarray,
    target: Any,
    covariance: str = "sample",
    scale: float = 3.0,
) -> EllipsoidMeasures:
    """MPP, MPD and the ``scale``-σ error ellipsoid of points in space.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Tip positions [m].
    target : array_like, shape (3,)
        Target position [m].
    covariance : {"sample", "population"}
        Divide by N − 1 (default) or by N.
    scale : float
        Semi-axes are ``scale`` √λ (default 3).

    Raises
    ------
    InvalidParameterError
        If the points are not a finite (N, 3) array with enough points for the covariance,
        or scale is not in (0, 100].
    """
    mpp, cov, centred, scale = _moments(points, covariance, scale, 3)
    return _ellipsoid(mpp, cov, target, scale, centred)


def ellipsoid_from_moments(
    mpp: np.ndarray, covariance: np.ndarray, target: Any, scale: float = 3.0
) -> EllipsoidMeasures:
    """The same measures from a mean [m] and a 3x3 covariance [m²] (no points)."""
    scale = check_number("ellipse_scale", scale, low=0.0, high=100.0)
    c = np.asarray(covariance, dtype=float)
    if c.shape != (3, 3) or not np.all(np.isfinite(c)):
        raise InvalidParameterError("covariance", c.shape, "a finite 3x3 matrix")
    return _ellipsoid(np.asarray(mpp, dtype=float), (c + c.T) / 2, target, scale, None)


def measures_of(
    points: np.ndarray, target: Any, covariance: str = "sample", scale: float = 3.0
) -> EllipseMeasures | EllipsoidMeasures:
    """:func:`ellipse_measures` of points in the plane, :func:`ellipsoid_measures` in space
    (by the target's length: 2 or 3).
    """  # noqa: D205
    if np.size(target) == 3:
        return ellipsoid_measures(points, target, covariance, scale)
    return ellipse_measures(points, target, covariance, scale)


def moments_measures(
    mpp: np.ndarray, covariance: np.ndarray, target: Any, scale: float = 3.0
) -> EllipseMeasures | EllipsoidMeasures:
    """:func:`ellipse_from_moments` or :func:`ellipsoid_from_moments`, by the target's length."""
    if np.size(target) == 3:
        return ellipsoid_from_moments(mpp, covariance, target, scale)
    return ellipse_from_moments(mpp, covariance, target, scale)


def _three(name: str, value: Any) -> np.ndarray:
    """``value`` as three finite coordinates [m], or an error naming it."""
    try:
        out = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        out = np.full(1, np.nan)
    if out.shape != (3,) or not np.all(np.isfinite(out)):
        raise InvalidParameterError(name, value, "three finite coordinates (x, y, z) [m]")
    return out


def _ellipsoid(mpp: np.ndarray, cov: np.ndarray, target: Any, scale: float,
               centred: np.ndarray | None) -> EllipsoidMeasures:  # fmt: skip
    goal = _three("target", target)
    mpp = _three("mpp", mpp)
    d = mpp - goal
    lam, vec = np.linalg.eigh(cov)  # ascending
    lam, vec = np.clip(lam, 0.0, None)[::-1], vec[:, ::-1]
    for k in range(3):  # a direction's sign is arbitrary: its largest component positive
        if vec[int(np.argmax(np.abs(vec[:, k]))), k] < 0:
            vec[:, k] = -vec[:, k]
    semi = scale * np.sqrt(lam)
    maha = None if centred is None else _max_mahalanobis(centred, lam, vec)

    def three(v: Any) -> tuple[float, float, float]:
        return (float(v[0]), float(v[1]), float(v[2]))

    return EllipsoidMeasures(
        mpp=three(mpp), target=three(goal), offset=three(d), mpd=float(np.linalg.norm(d)),
        covariance=tuple(three(row) for row in cov), eigenvalues=three(lam),
        semi_axes=three(semi), axes=tuple(three(vec[:, k]) for k in range(3)),
        volume=float(4 / 3 * np.pi * semi[0] * semi[1] * semi[2]), scale=scale,
        max_mahalanobis=maha,
        encloses_all=None if maha is None else bool(maha <= scale * (1 + 1e-9)),
        n_points=0 if centred is None else len(centred),
    )  # fmt: skip


def _ellipsoid_columns(m: EllipsoidMeasures) -> dict[str, Any]:
    xyz = "xyz"
    out: dict[str, Any] = {}
    out.update({f"target_{a}": v for a, v in zip(xyz, m.target, strict=True)})
    out.update({f"mpp_{a}": v for a, v in zip(xyz, m.mpp, strict=True)})
    out.update({f"d{a}": v for a, v in zip(xyz, m.offset, strict=True)})
    out["mpd"] = m.mpd
    out.update({f"cov_{xyz[i]}{xyz[j]}": m.covariance[i][j]
                for i in range(3) for j in range(i, 3)})  # fmt: skip
    out.update({f"lambda_{k}": v for k, v in enumerate(m.eigenvalues, 1)})
    out.update({f"semi_axis_{k}": v for k, v in enumerate(m.semi_axes, 1)})
    out.update({f"axis_{k}_{a}": m.axes[k - 1][i] for k in (1, 2, 3)
                for i, a in enumerate(xyz)})  # fmt: skip
    out["volume"] = m.volume
    out["max_mahalanobis"] = m.max_mahalanobis
    out["encloses_all"] = m.encloses_all
    return out
