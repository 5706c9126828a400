"""Performance measures of a set of end positions (paper Eq. 9-15).

All quantities in SI: m, m², rad.

The Most Probable Point (MPP) is the mean end position, the Most Probable Distance
(MPD) its distance from the target; the 2x2 covariance of the end positions gives the
performance ellipse, whose semi-axes are ``scale`` times the square roots of its
eigenvalues and whose area is π times their product.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .errors import InvalidParameterError, check_choice, check_number

__all__ = [
    "COVARIANCE_KINDS",
    "EllipseMeasures",
    "ellipse_from_moments",
    "ellipse_measures",
    "ellipse_outline",
    "measure_columns",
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


def check_points(points: Any, minimum: int = 1, why: str = "") -> np.ndarray:
    """``points`` as a float array of shape (N, 2), N >= ``minimum``, all finite.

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
    valid = f"a finite (N, 2) array of end positions [m] with N >= {minimum}{why}"
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError("points", points, valid) from None
    if array.ndim != 2 or array.shape[1] != 2 or len(array) < minimum:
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
    check_choice("covariance", covariance, COVARIANCE_KINDS)
    scale = check_number("ellipse_scale", scale, low=0.0, high=100.0)
    need = 2 if covariance == "sample" else 1
    p = check_points(points, need, f" for the {covariance} covariance")
    n = p.shape[0]
    mpp = p.mean(axis=0)
    centred = p - mpp
    cov = centred.T @ centred / (n - 1 if covariance == "sample" else n)
    return _measures(mpp, cov, target, scale, centred)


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
    coords = centred @ axes  # components along the major and minor axes
    if lam[0] == 0.0:
        return 0.0
    # An eigenvalue below round-off of the larger one is a degenerate (line) ellipse.
    tiny = lam[0] * 1e-24
    d2 = np.zeros(len(coords))
    for k in range(2):
        if lam[k] > tiny:
            d2 += coords[:, k] ** 2 / lam[k]
        elif np.any(np.abs(coords[:, k]) > 1e-12 * np.sqrt(lam[0])):
            return float("inf")
    return float(np.sqrt(d2.max()))


def measure_columns(m: EllipseMeasures) -> dict[str, Any]:
    """The measures as the study table's columns (SI units), shared by every result table."""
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
