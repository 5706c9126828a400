"""Beyond the worst case: Monte Carlo, Sobol', unscented and first-order propagation.

All quantities in SI: m, kg, s, rad.

Every method works on the same model, tolerance bands and options as the worst-case study.
Each uncertain parameter (every section dimension, the link length, the torque error, a
joint's zero offset) is normal with its mean at the centre of its band and σ = half-width /
``sigma_level``; a joint's encoder and backlash errors are uniform on their bands (σ =
half-width / √3), a standard normal draw z mapped to them through Φ(z)
(:meth:`crosslink.model.UncertainArm.values_at`); the unscented and linear methods use their
σ, the worst case their band's edges:

* ``"worst-case"`` -- the paper's 2^n corners at μ ± ``worst_case_level`` σ;
* ``"monte-carlo"`` -- N pseudo-random normal samples (``numpy.random.Generator``);
* ``"sobol"`` -- N scrambled Sobol' points (:class:`scipy.stats.qmc.Sobol`) mapped through
  the normal quantile, as :data:`SOBOL_REPLICATES` independent scramblings of N/8 points
  whose spread gives the error (randomised QMC); N a multiple of 8, a power of two best;
* ``"unscented"`` -- the 2n + 1 sigma points of the scaled unscented transform
  (E. A. Wan and R. van der Merwe, "The unscented Kalman filter for nonlinear estimation",
  IEEE AS-SPCC 2000, doi:10.1109/ASSPCC.2000.882463) with α = 1, β = 2, κ = 0 by default:
  points at μ ± √(n + λ) σ_i, λ = α²(n + κ) − n;
* ``"linear"`` -- first-order propagation: MPP = f(μ), covariance J Σ Jᵀ with the exact
  Jacobian J of the end position, by the complex step through the batched integrator.

Why the worst case's covariance is about (worst-case level)² times the others': for a
response that is linear in the parameters, p = p0 + J δ, the 2^n corners put every δ_i at
±k σ_i independently and evenly, so their population covariance is exactly
k² J Σ Jᵀ (sample covariance: × N/(N−1)), while the statistical methods estimate J Σ Jᵀ
itself. With the default k = 3 the worst-case ellipse is three times as long and wide.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from typing import Any, Protocol, cast

import numpy as np
import pandas as pd

from .case import Case
from .errors import InvalidParameterError, check_choice, check_number
from .metrics import (
    EllipseMeasures,
    EllipsoidMeasures,
    check_points,
    measure_columns,
    measures_of,
    moments_measures,
)
from .model import UncertainArm
from .sections import Section
from .study import StudyOptions, Validity, options_from


class Sampled(Protocol):
    """What a convergence plot reads of a method's result (:func:`convergence_row`).

    A :class:`MethodResult` of any arm.
    """

    @property
    def method(self) -> str: ...  # noqa: D102
    @property
    def measures(self) -> EllipseMeasures | EllipsoidMeasures: ...  # noqa: D102
    @property
    def mpp_std_error(self) -> float | None: ...  # noqa: D102
    @property
    def n_runs(self) -> int: ...  # noqa: D102

__all__ = [
    "MAX_SAMPLES",
    "METHODS",
    "SOBOL_REPLICATES",
    "MethodResult",
    "Sampled",
    "UnscentedParameters",
    "check_propagation",
    "check_samples",
    "compare_methods",
    "convergence_row",
    "fraction_inside",
    "normalise_seed",
    "probability_within",
    "propagate",
    "propagate_model",
    "sample_error",
    "standard_draws",
    "unscented_design",
    "weighted_moments",
]

#: The propagation methods, by name.
METHODS = ("worst-case", "monte-carlo", "sobol", "unscented", "linear")
#: Largest accepted sample count of a Monte Carlo or Sobol' study.
MAX_SAMPLES = 1_000_000



def normalise_seed(seed: int | np.random.Generator | None) -> np.random.Generator:
    """One ``numpy.random.Generator`` from ``None``, an int, or a Generator (used as is).

    Raises
    ------
    InvalidParameterError
        For anything else, or a negative int.
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None:
        return np.random.default_rng()
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InvalidParameterError("seed", seed, "None, an integer >= 0 or a numpy Generator")
    return np.random.default_rng(int(seed))


@dataclasses.dataclass(frozen=True)
class UnscentedParameters:
    """Scaling of the unscented transform (Wan & van der Merwe 2000).

    Parameters
    ----------
    alpha : float
        Spread of the sigma points, in (0, 10] (default 1).
    beta : float
        Prior knowledge of the distribution, >= 0 (default 2, optimal for a normal).
    kappa : float
        Secondary scaling, >= 0 (default 0).
    """

    alpha: float = 1.0
    beta: float = 2.0
    kappa: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", check_number("unscented.alpha", self.alpha,
                                                       low=0.0, high=10.0))  # fmt: skip
        object.__setattr__(self, "beta", check_number("unscented.beta", self.beta, low=0.0,
                                                      high=100.0, low_open=False))  # fmt: skip
        object.__setattr__(self, "kappa", check_number("unscented.kappa", self.kappa, low=0.0,
                                                       high=100.0, low_open=False))  # fmt: skip


@dataclasses.dataclass(frozen=True, eq=False)
class MethodResult:
    """What one propagation method says about one uncertain arm (:func:`propagate_model`).

    The paper's one-link arm (:func:`propagate`) and any planar arm
    (:func:`crosslink.multilink.propagate_arm`) alike.

    Attributes
    ----------
    method : str
    model : UncertainArm
        The arm, its motion, control, conventions and uncertain parameters.
    measures : EllipseMeasures or EllipsoidMeasures
        MPP, MPD, covariance and ellipse — a spatial arm's error ellipsoid — (for
        "unscented" and "linear" computed from the propagated moments; their Mahalanobis
        fields are None).
    mpp_std_error : float or None
        Standard error of the MPP [m]: √(trace C / N) for "monte-carlo"; for "sobol", from
        the spread of :data:`SOBOL_REPLICATES` independently scrambled replicates of N/8
        points (randomised QMC), which the plain bound overstates by far.
    n_runs : int
        Model runs (forward-dynamics integrations).
    seconds : float
        Wall time [s].
    points : numpy.ndarray or None
        End positions of the runs, shape (n_runs, 2) — a spatial arm's (n_runs, 3) — [m]
        (None for "linear").
    validity : Validity or None
        Nonlinearity of the runs' response (a linear fit in the parameters' standardised
        deviations) and end-angle spread; None for "linear", which has no spread to judge.
    warning : str
        Plain-language warnings: the validity warning, and for sampling methods whether
        the MPD is within the MPP's sampling noise ("" if none).
    """

    method: str
    model: UncertainArm
    measures: EllipseMeasures | EllipsoidMeasures
    mpp_std_error: float | None
    n_runs: int
    seconds: float
    points: np.ndarray | None
    validity: Validity | None
    warning: str

    @property
    def section_name(self) -> str:
        """What tables call the arm (the paper's arm: its section)."""
        return self.model.name

    @property
    def case_name(self) -> str:
        """What tables call its motion (the paper's arm: its case)."""
        return self.model.case_name

    @property
    def n_parameters(self) -> int:
        """Number of uncertain parameters n."""
        return self.model.n_parameters

    @property
    def section(self) -> Section:
        """The compared link's section (the paper's arm's one section)."""
        return self.model.section

    @property
    def options(self) -> StudyOptions:
        """The conventions the arm was propagated under."""
        return self.model.options

    def row(self) -> dict[str, Any]:
        """One table row: the study table's columns plus method, mpp_std_error, seconds.

        The inertia sensitivity is the paper's ``TI``, ``K``, ``L`` for the paper's arm,
        and ``link{k}_TI``, ``link{k}_K``, ``link{k}_L`` per link for an arm. None (an
        empty CSV cell) where a method has no value.
        """
        m, v = self.measures, self.validity
        sens = self.model.sensitivities()
        if self.model.runs is not None:  # the paper's arm: the one-link study's columns
            inertia = {"TI": sens[0].total_inertia, "K": sens[0].trace, "L": sens[0].vector_length}
        else:
            inertia = {f"link{k}_{key}": value for k, s in enumerate(sens, 1)
                       for key, value in (("TI", s.total_inertia), ("K", s.trace),
                                          ("L", s.vector_length))}  # fmt: skip
        return {
            "method": self.method,
            "section": self.section_name,
            "case": self.case_name,
            "n_parameters": self.n_parameters,
            "n_runs": self.n_runs,
            **measure_columns(m),
            "mpp_std_error": self.mpp_std_error,
            "end_angle_spread": None if v is None else v.end_angle_spread,
            "nonlinearity": None if v is None else v.nonlinearity,
            **inertia,
            "seconds": self.seconds,
            "warning": self.warning,
        }


def noise_warning(m: EllipseMeasures | EllipsoidMeasures, std_error: float, samples: int) -> str:
    """A warning when the MPD is within two standard errors of the MPP."""
    if m.mpd < 2 * std_error:
        return (f"The MPD ({m.mpd:.3g} m) is smaller than twice the standard error of the MPP "
                f"({std_error:.3g} m): at {samples:,} samples it cannot be told from sampling "
                "noise. The unscented transform, which does not sample, estimates it without "
                "that noise.")  # fmt: skip
    return ""


#: Independent scramblings of a Sobol' sample, whose spread gives its error (randomised
#: quasi-Monte Carlo; A. B. Owen, "Scrambling Sobol' and Niederreiter-Xing points",
#: J. Complexity 14 (1998) 466-489).
SOBOL_REPLICATES = 8


def _replicate_error(points: np.ndarray, replicates: int) -> float:
    """Standard error of the mean of ``points`` [m] from the spread of its replicates."""
    means = points.reshape(replicates, -1, points.shape[1]).mean(axis=1)
    spread = float(np.sum((means - means.mean(axis=0)) ** 2))
    return math.sqrt(spread / (replicates * (replicates - 1)))


def check_samples(method: str, samples: Any) -> None:
    """Raise unless ``samples`` is a valid sample count for ``method`` (sampling ones only).

    Raises
    ------
    InvalidParameterError
        For a count outside 2 to :data:`MAX_SAMPLES`, or a Sobol' count that is not a
        multiple of :data:`SOBOL_REPLICATES`.
    """
    if method in ("monte-carlo", "sobol") and (
        isinstance(samples, bool) or not isinstance(samples, int | np.integer)
        or not 2 <= samples <= MAX_SAMPLES
        or (method == "sobol" and samples % SOBOL_REPLICATES)
    ):  # fmt: skip
        valid = f"an integer from 2 to {MAX_SAMPLES:,}"
        if method == "sobol":
            valid = (f"a multiple of {SOBOL_REPLICATES} up to {MAX_SAMPLES:,} (its independent "
                     "scramblings; a power of two best)")  # fmt: skip
        raise InvalidParameterError("samples", samples, valid)


def standard_draws(method: str, samples: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """Standard normal draws z, shape (samples, n), of "monte-carlo" or "sobol".

    Sobol' points come as :data:`SOBOL_REPLICATES` independently scrambled replicates of
    ``samples / SOBOL_REPLICATES`` points each, one after the other (their spread is the
    error, :func:`sample_error`). Shared by every model (one link and arms).
    """
    from scipy.stats import norm, qmc  # ~0.4 s to import: only when sampling

    if method == "monte-carlo":
        return rng.standard_normal((samples, n))
    per = samples // SOBOL_REPLICATES
    with warnings.catch_warnings():  # scipy warns when N is not a power of two
        warnings.simplefilter("ignore", UserWarning)
        # scipy >= 1.15 names Sobol's `seed` `rng`, and keeps `seed` as an alias: the
        # signature pyright reads has only `rng`.
        return np.vstack([norm.ppf(qmc.Sobol(d=n, scramble=True, seed=rng).random(per))  # pyright: ignore[reportCallIssue]
                          for _ in range(SOBOL_REPLICATES)])  # fmt: skip


def sample_error(method: str, points: np.ndarray,
                 measures: EllipseMeasures | EllipsoidMeasures) -> float:  # fmt: skip
    """Standard error of the MPP [m] of :func:`standard_draws`' points."""
    if method == "monte-carlo":
        c = measures.covariance
        return float(math.sqrt(sum(c[k][k] for k in range(len(c))) / len(points)))
    return _replicate_error(points, SOBOL_REPLICATES)


def unscented_design(
    mean: np.ndarray, sigma: np.ndarray, unscented: UnscentedParameters
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sigma points (values), their coded levels z, and the mean and covariance weights."""
    n = len(mean)
    a, b, k = unscented.alpha, unscented.beta, unscented.kappa
    lam = a * a * (n + k) - n
    offsets = math.sqrt(n + lam) * np.diag(sigma)
    values = np.vstack([mean, mean + offsets, mean - offsets])
    z = np.vstack([np.zeros(n), np.eye(n), -np.eye(n)])
    wm = np.full(2 * n + 1, 1 / (2 * (n + lam)))
    wc = wm.copy()
    wm[0] = lam / (n + lam)
    wc[0] = wm[0] + 1 - a * a + b
    return values, z, wm, wc


def weighted_moments(
    points: np.ndarray, wm: np.ndarray, wc: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The unscented transform's mean and covariance of ``points`` [m, m²]."""
    mpp = wm @ points
    d = points - mpp
    return mpp, (wc[:, None] * d).T @ d


def propagate(
    section: Section,
    case: Case,
    method: str = "monte-carlo",
    samples: int = 4096,
    seed: int | np.random.Generator | None = None,
    options: StudyOptions | None = None,
    unscented: UnscentedParameters = UnscentedParameters(),
    name: str | None = None,
    case_name: str | None = None,
    **overrides: Any,
) -> MethodResult:
    """Propagate the tolerances of one section in one case with one method.

    Parameters
    ----------
    section : Section
    case : Case
    method : {"worst-case", "monte-carlo", "sobol", "unscented", "linear"}
    samples : int
        Sample count for "monte-carlo" and "sobol", 2 to :data:`MAX_SAMPLES`.
    seed : None, int or numpy.random.Generator
        Randomness of "monte-carlo" and of Sobol's scrambling (see :func:`normalise_seed`).
    options : StudyOptions, optional
    unscented : UnscentedParameters
    name, case_name : str, optional
        Identifiers used in tables (default: the section's kind, and the case's label,
        :func:`crosslink.presets.case_label`).
    **overrides
        Fields of :class:`StudyOptions` to replace.

    Returns
    -------
    MethodResult
    """
    rng = check_propagation(method, samples, unscented, seed)
    opts = options_from(options, overrides)
    model = UncertainArm.link(section, case, opts, name, case_name)
    return propagate_model(model, method, samples, rng, unscented)


def check_propagation(method: str, samples: Any, unscented: Any, seed: Any) -> np.random.Generator:
    """Check a propagation's method, sample count, unscented parameters and seed; the seed's
    generator (:func:`normalise_seed`).

    Raises
    ------
    InvalidParameterError
        For an unknown method, a bad sample count, unscented parameters or seed.
    """  # noqa: D205
    check_choice("method", method, METHODS)
    check_samples(method, samples)
    if not isinstance(unscented, UnscentedParameters):
        raise InvalidParameterError("unscented", unscented, "an UnscentedParameters")
    return normalise_seed(seed)


def propagate_model(
    model: UncertainArm,
    method: str = "monte-carlo",
    samples: int = 4096,
    seed: int | np.random.Generator | None = None,
    unscented: UnscentedParameters = UnscentedParameters(),
) -> MethodResult:
    """Propagate an uncertain arm's tolerances with one method: every arm's one path.

    Parameters
    ----------
    model : UncertainArm
        The paper's arm (:meth:`UncertainArm.link <crosslink.model.UncertainArm.link>`) or
        any planar arm (:meth:`UncertainArm.planar <crosslink.model.UncertainArm.planar>`).
    method : {"worst-case", "monte-carlo", "sobol", "unscented", "linear"}
        The worst case runs the model's corners (:meth:`~crosslink.model.UncertainArm.corners`).
    samples : int
        Sample count for "monte-carlo" and "sobol", 2 to :data:`MAX_SAMPLES`.
    seed : None, int or numpy.random.Generator
        Randomness of "monte-carlo" and of Sobol's scrambling (see :func:`normalise_seed`).
    unscented : UnscentedParameters

    Returns
    -------
    MethodResult

    Raises
    ------
    InvalidParameterError
        For something that is not an UncertainArm, an unknown method, a bad sample count,
        seed or unscented parameters, or bands so wide that a sample is not physical.
    ComputationTimeout, IntegrationError
        As :func:`crosslink.run_study`.
    """
    if not isinstance(model, UncertainArm):
        raise InvalidParameterError("model", model, "an UncertainArm (crosslink.model)")
    rng = check_propagation(method, samples, unscented, seed)
    start = time.perf_counter()
    opts, target = model.options, model.target
    mean, sigma = model.distribution()
    n = len(mean)
    std_error, points, z, angles = None, None, None, None

    if method == "worst-case":
        z, values = model.corners()
        points, angles = model.ends(values, "model samples")
        measures = measures_of(points, target, opts.covariance, opts.ellipse_scale)
    elif method in ("monte-carlo", "sobol"):
        z = standard_draws(method, samples, n, rng)
        points, angles = model.ends(model.values_at(z), "model samples")
        measures = measures_of(points, target, opts.covariance, opts.ellipse_scale)
        std_error = sample_error(method, points, measures)
    elif method == "unscented":
        values, z, wm, wc = unscented_design(mean, sigma, unscented)
        points, angles = model.ends(values, "model samples")
        mpp, cov = weighted_moments(points, wm, wc)
        measures = moments_measures(mpp, cov, target, opts.ellipse_scale)
    else:  # linear
        jac = model.jacobian(mean)
        f0 = model.tips(mean[None, :], "model samples")[0]
        cov = jac @ np.diag(sigma**2) @ jac.T
        measures = moments_measures(f0, cov, target, opts.ellipse_scale)
    validity = None
    if points is not None:
        assert z is not None  # every method with points has their draws and end angles
        assert angles is not None
        levels = model.standardised(z) if method in ("monte-carlo", "sobol") else z
        validity = model.validity(levels, points, angles)
    warnings_ = [] if validity is None or not validity.warning else [validity.warning]
    if std_error is not None:  # a sampling method's: it has points
        warnings_.append(noise_warning(measures, std_error, len(cast(np.ndarray, points))))
    n_runs = n + 1 if method == "linear" else len(cast(np.ndarray, points))
    return MethodResult(
        method=method,
        model=model,
        measures=measures,
        mpp_std_error=std_error,
        n_runs=n_runs,
        seconds=time.perf_counter() - start,
        points=points,
        validity=validity,
        warning=" ".join(w for w in warnings_ if w),
    )


def compare_methods(
    section: Section,
    case: Case,
    methods: tuple[str, ...] = METHODS,
    samples: int = 4096,
    seed: int | np.random.Generator | None = None,
    options: StudyOptions | None = None,
    name: str | None = None,
    case_name: str | None = None,
    **overrides: Any,
) -> pd.DataFrame:
    """One row per method for one section and case (see :meth:`MethodResult.row`)."""
    rng = normalise_seed(seed)
    rows = [propagate(section, case, m, samples, rng, options, name=name, case_name=case_name,
                      **overrides).row() for m in methods]  # fmt: skip
    return pd.DataFrame(rows)


def fraction_inside(points: np.ndarray,
                    measures: EllipseMeasures | EllipsoidMeasures) -> float | None:  # fmt: skip
    """Fraction of ``points`` [m] inside or on the ellipse (a spatial arm's ellipsoid) of
    ``measures``.

    For example, the Monte Carlo points inside the worst-case ellipse. None when the
    ellipse has no area (e.g. no tolerances, or θf = 0 without gravity), or the ellipsoid no
    volume: a share of a region of no size says nothing.
    """  # noqa: D205
    if not isinstance(measures, EllipseMeasures | EllipsoidMeasures):
        raise InvalidParameterError("measures", measures, "an EllipseMeasures or an "
                                    "EllipsoidMeasures")  # fmt: skip
    c = np.array(measures.covariance)
    d = check_points(points, dims=len(c)) - measures.mpp
    lam, vec = np.linalg.eigh(c)  # ascending
    if lam[-1] <= 0 or lam[0] <= lam[-1] * 1e-20:
        return None
    coords = d @ vec
    inside = (coords**2 / lam).sum(axis=1) <= measures.scale**2
    return float(inside.mean())


def probability_within(
    points: np.ndarray, target: Any, epsilon: float, confidence: float = 0.95
) -> tuple[float, float, float]:
    """P(‖end − target‖ ≤ ε) estimated from sample points, with its Wilson interval.

    Parameters
    ----------
    points : numpy.ndarray, shape (N, 2)
        Sampled end positions [m] (Monte Carlo; the corners of a worst-case design are not
        a sample and give no probability); a spatial arm's (N, 3).
    target : array_like, shape (2,)
        Target [m] (a spatial arm's (3,)).
    epsilon : float
        Allowed distance [m], > 0.
    confidence : float
        Level of the interval, in (0, 1) (default 0.95).

    Returns
    -------
    (p, low, high) : tuple of float
        The estimate and the Wilson score interval (E. B. Wilson, JASA 22 (1927) 209-212).
    """
    from scipy.stats import norm

    epsilon = check_number("epsilon", epsilon, low=0.0, unit="m")
    confidence = check_number("confidence", confidence, low=0.0, high=1.0, high_open=True)
    try:
        centre_xy = np.asarray(target, dtype=float)
    except (TypeError, ValueError):
        centre_xy = np.full(4, np.nan)
    if centre_xy.shape not in ((2,), (3,)) or not np.all(np.isfinite(centre_xy)):
        raise InvalidParameterError("target", target, "two finite coordinates (x, y) [m], "
                                    "or three (x, y, z) of a spatial arm")  # fmt: skip
    p_points = check_points(points, dims=len(centre_xy))
    n = len(p_points)
    hits = int((np.sqrt(np.sum((p_points - centre_xy) ** 2, axis=1)) <= epsilon).sum())
    z = cast(float, norm.ppf(0.5 + confidence / 2))
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return p, max(0.0, centre - half), min(1.0, centre + half)


def convergence_row(result: Sampled) -> dict[str, float]:
    """One point of a convergence plot: N, the MPD and the area with their standard errors.

    The MPD's error bar is the MPP's standard error; the area's is area/√N, the first-order
    standard error of π s² √(λ1 λ2) estimated from N normal samples (each eigenvalue has a
    relative standard error of about √(2/N)). A spatial arm's has the ellipsoid's volume
    instead, with volume·√(3/(2N)) (three semi-axes).

    Raises
    ------
    InvalidParameterError
        If the result is not from "monte-carlo" or "sobol".
    """
    if not all(hasattr(result, a) for a in ("method", "measures", "mpp_std_error", "n_runs")):
        raise InvalidParameterError(
            "result", result, "a MethodResult of propagate_model()"
        )
    if result.mpp_std_error is None:
        raise InvalidParameterError("result.method", result.method, "monte-carlo or sobol")
    n, m = result.n_runs, result.measures
    if isinstance(m, EllipsoidMeasures):  # three semi-axes, each √(1/(2N)) relative
        return {"samples": n, "mpd": m.mpd, "mpd_error": result.mpp_std_error,
                "volume": m.volume, "volume_error": m.volume * math.sqrt(1.5 / n)}  # fmt: skip
    return {
        "samples": n,
        "mpd": m.mpd,
        "mpd_error": result.mpp_std_error,
        "area": m.area,
        "area_error": m.area / math.sqrt(n),
    }
