r"""Global sensitivity: which tolerance drives the tip's spread (Sobol' indices, Morris).

All quantities in SI: m, kg, s, rad.

The worst-case study says how far the arm misses; this module says *which* tolerance makes
it miss. Each uncertain parameter is distributed as the propagation methods distribute it
(:mod:`crosslink.propagation`: normal, centred in its band, σ = half-width / σ-level), and
the model is the same batched forward dynamics. Through SALib
(J. Herman and W. Usher, "SALib: an open-source Python library for sensitivity analysis",
JOSS 2 (2017) 97, doi:10.21105/joss.00097; T. Iwanaga, W. Usher and J. Herman, SESMO 4
(2022) 18155):

* **Sobol' indices** (I. M. Sobol', Math. Comput. Simul. 55 (2001) 271-280): the first-order
  index S_i is the share of the output's variance that X_i explains alone, the total index
  ST_i the share it takes part in, interactions included. Saltelli's scheme on a scrambled
  Sobol' sequence (``SALib.sample.sobol``) takes N (D + 2) runs for D parameters and N base
  samples, a power of two; ``SALib.analyze.sobol`` estimates S_i and ST_i (A. Saltelli et
  al., Comput. Phys. Commun. 181 (2010) 259-270) on all of them. The N base samples come as
  :data:`REPLICATES` independent scramblings of N / R each (one batch of runs), and the 95 %
  interval of each index is the spread of its R replicate estimates, t₀.₉₇₅,R−1 s / √R
  (randomised quasi-Monte Carlo: A. B. Owen, J. Complexity 14 (1998) 466-489; as the Methods
  page's Sobol' error). SALib's own bootstrap intervals resample the points as if they were
  independent, which they are not: for the one-link study they came out 4-5 times the
  indices' actual scatter over seeds (measured: ±0.024 against a standard deviation of 0.005
  for the torque's first-order index of the distance at N = 4096).
* **A control variate** (optional; the one-link study's default): a cheap model of the
  same outputs, run on the same points and on a sample of its own M ≫ N. The indices are
  the control's, from its large sample, plus the model's difference from the control on
  the shared points (E. Qian, B. Peherstorfer, D. O'Malley, V. V. Vesselinov and K. Willcox,
  "Multifidelity Monte Carlo estimation of variance and sensitivity indices", SIAM/ASA J.
  Uncertain. Quantif. 6 (2018) 683-706, with weight 1). Whatever the control, the estimate
  is the same, up to the ratio estimators' bias of order 1/N (which differs at N and at M);
  the closer the control follows the model, the narrower the interval, which is the
  replicates' spread of the difference plus the control's own interval at M (added, not in
  quadrature: conservative). For the one-link study the control
  is the tangent model (the tip error linear in the parameters, by central differences over
  ±1σ; 2D + 1 more runs of the full model). Over ±3σ bands the arm is so nearly linear that
  the difference's spread is tiny: for the hollow trapezoid in case 1 at N = 2¹², the
  distance's widest half-width is 0.006-0.013 over 20 seeds, nearly all of it the control's
  own at M = 8 N, against 0.017-0.034 for the plain estimates.
* **Morris screening** (M. D. Morris, Technometrics 33 (1991) 161-174), a cheap first look:
  r one-at-a-time trajectories over each parameter's band (uniform between its edges, since
  the Morris grid's end levels would be ±∞ under a normal), μ* (mean absolute elementary effect)
  ranking the parameters at r (D + 1) runs.

The outputs of the one-link study are the tip's error from the target, as its distance
``distance`` [m] and its components ``error_x``, ``error_y`` [m], and the link's static tip
deflection ``deflection`` [m] (arm horizontal, under its weight and the payload; its own
dimensions, length and E), which the torque cannot move.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from .case import Case
from .errors import InvalidParameterError, check_choice, check_progress
from .model import LINK_OUTPUTS, UncertainArm
from .propagation import normalise_seed
from .sections import Section
from .study import StudyOptions, options_from
from .tasks import one_blas_thread, run_tasks

__all__ = [
    "CONTROLS",
    "CONTROL_FACTOR",
    "DISTRIBUTIONS",
    "MAX_BASE_SAMPLES",
    "MAX_CONTROL_SAMPLES",
    "OUTPUTS",
    "MorrisResult",
    "SobolIndices",
    "SobolStudy",
    "check_base_samples",
    "check_control_samples",
    "check_trajectories",
    "link_morris",
    "link_sobol",
    "morris",
    "morris_screening",
    "sobol",
    "sobol_indices",
]

#: The outputs of the one-link model, in their order (an arm of several links has no
#: deflection: :data:`crosslink.model.PLANAR_OUTPUTS`).
OUTPUTS = LINK_OUTPUTS
#: The distributions a parameter may have: ("norm", mean, σ) or ("unif", low, high).
DISTRIBUTIONS = ("norm", "unif")
#: Most base samples N of a Sobol' analysis (N (D + 2) runs).
MAX_BASE_SAMPLES = 2**16
#: Confidence level of the bootstrap intervals.
CONFIDENCE = 0.95
#: Bootstrap resamples of SALib's Morris intervals (its Sobol' ones are not used: see above).
RESAMPLES = 200
#: Independent scramblings of a Sobol' analysis, whose spread gives the intervals.
REPLICATES = 8
#: Base samples of a control variate's own sample, per base sample of the model (M = 8 N).
CONTROL_FACTOR = 8
#: Most base samples M of a control variate's own sample (M (D + 2) runs of the control).
MAX_CONTROL_SAMPLES = 2**19
#: The controls :func:`link_sobol` knows: the tangent model, or none (plain estimates).
CONTROLS = ("tangent", "none")


@dataclasses.dataclass(frozen=True, eq=False)
class SobolIndices:
    """First-order and total Sobol' indices of one output, with their intervals.

    Attributes
    ----------
    output : str
    names : tuple of str
        The parameters, in the model's order.
    first, first_ci : numpy.ndarray
        S_i and the half-width of its 95 % interval, from :data:`REPLICATES` scramblings [–].
    total, total_ci : numpy.ndarray
        ST_i and the half-width of its 95 % interval [–].
    base_samples : int
        N; the analysis took N (D + 2) model runs.
    variance : float
        The output's variance over the sample [unit of the output, squared].
    control_samples : int
        M, the base samples of the control variate's own sample; 0 without a control.
    """

    output: str
    names: tuple[str, ...]
    first: np.ndarray
    first_ci: np.ndarray
    total: np.ndarray
    total_ci: np.ndarray
    base_samples: int
    variance: float
    control_samples: int = 0

    @property
    def order(self) -> tuple[str, ...]:
        """The parameters from the largest total index to the smallest."""
        return tuple(self.names[k] for k in np.argsort(-self.total, kind="stable"))

    def unranked(self) -> list[tuple[str, str]]:
        """Neighbours in :attr:`order` whose total-index intervals overlap.

        Their order is not known at this N: more base samples would be needed to rank them.
        """
        idx = np.argsort(-self.total, kind="stable")
        out = []
        for a, b in itertools.pairwise(idx):
            if self.total[a] - self.total_ci[a] <= self.total[b] + self.total_ci[b]:
                out.append((self.names[a], self.names[b]))
        return out

    def summary(self) -> str:
        """One paragraph: what drives the output, and which ranks the intervals leave open."""
        if not self.variance > 0:
            return f"{self.output}: constant over the sample; no parameter moves it."
        top = int(np.argmax(self.total))
        text = (f"{self.output}: {self.names[top]} drives the spread (total index "
                f"{self.total[top]:.3f} ± {self.total_ci[top]:.3f}, first-order "
                f"{self.first[top]:.3f} ± {self.first_ci[top]:.3f}).")  # fmt: skip
        ties = self.unranked()
        at = f"N = {self.base_samples:,}"
        if self.control_samples:
            at += f" (with a control variate, M = {self.control_samples:,})"
        if ties:
            pairs = "; ".join(f"{a} and {b}" for a, b in ties)
            text += (f" The intervals are too wide to rank {pairs} at {at}:"
                     " raise N to tell them apart.")  # fmt: skip
        else:
            text += f" Every parameter is ranked at {at}."
        return text

    def frame(self) -> pd.DataFrame:
        """One row per parameter: output, parameter, S1, S1_conf, ST, ST_conf, N, control_N."""
        return pd.DataFrame({
            "output": self.output, "parameter": list(self.names), "S1": self.first,
            "S1_conf": self.first_ci, "ST": self.total, "ST_conf": self.total_ci,
            "N": self.base_samples, "control_N": self.control_samples,
        })  # fmt: skip


def _check_outputs(outputs: Any) -> tuple[str, ...]:
    sequence = not isinstance(outputs, str) and isinstance(outputs, Sequence)
    if (not sequence or not outputs or not all(isinstance(o, str) for o in outputs)
            or len(set(outputs)) != len(outputs)):  # fmt: skip
        raise InvalidParameterError("outputs", outputs, "distinct output names, at least one")
    return tuple(outputs)


def _problem(names: Sequence[str], dists: Sequence[Any]) -> dict[str, Any]:
    if isinstance(names, str) or not isinstance(names, Sequence):
        raise InvalidParameterError("names", names, "a list of parameter names")
    if isinstance(dists, str) or not isinstance(dists, Sequence):
        raise InvalidParameterError("dists", dists, "a list of distributions, one per name")
    names = tuple(names)
    if not names or len(set(names)) != len(names) or not all(isinstance(n, str) for n in names):
        raise InvalidParameterError("names", names, "distinct parameter names, at least one")
    if len(dists) != len(names):
        raise InvalidParameterError("dists", f"{len(dists)} for {len(names)} names",
                                    "one distribution per name")  # fmt: skip
    kinds, bounds = [], []
    for name, d in zip(names, dists, strict=True):
        try:
            kind, a, b = d
            a, b = float(a), float(b)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"dists[{name!r}]", d, "(kind, a, b): ('norm', mean, "
                                        "σ) or ('unif', low, high)") from None  # fmt: skip
        check_choice(f"dists[{name!r}] kind", kind, DISTRIBUTIONS)
        if not (math.isfinite(a) and math.isfinite(b)) or (b <= 0 if kind == "norm" else b <= a):
            raise InvalidParameterError(f"dists[{name!r}]", d, "finite, with σ > 0 (norm) or "
                                        "low < high (unif)")  # fmt: skip
        kinds.append(kind)
        bounds.append([a, b])
    return {"num_vars": len(names), "names": list(names), "bounds": bounds, "dists": kinds}


def check_base_samples(n: Any) -> int:
    """N, checked: a power of two from 16 to :data:`MAX_BASE_SAMPLES`; else raise."""
    low = 2 * REPLICATES
    if (isinstance(n, bool) or not isinstance(n, int | np.integer)
            or not low <= n <= MAX_BASE_SAMPLES or n & (n - 1)):  # fmt: skip
        raise InvalidParameterError(
            "samples", n, f"a power of two from {low} to {MAX_BASE_SAMPLES:,} (the base samples "
            f"N of Saltelli's scheme, as {REPLICATES} scramblings of N/{REPLICATES})")  # fmt: skip
    return int(n)


def _outputs(
    model: Callable[[np.ndarray], Any],
    x: np.ndarray,
    k: int | None,
    batch: str = "",
    name: str = "model",
) -> np.ndarray:
    """The model's outputs for the runs ``x``, checked.

    ``batch`` says which call it was, ``name`` which argument the model was (``model`` or
    ``control``).
    """
    if not callable(model):
        raise InvalidParameterError(name, model, "a callable: X (runs × parameters) → Y")
    try:
        y = np.asarray(model(x), dtype=float)
    except (TypeError, ValueError) as err:
        raise InvalidParameterError(name, f"outputs that are not numbers ({err})",
                                    "numeric outputs, one row per run") from None  # fmt: skip
    y = y[:, None] if y.ndim == 1 else y
    if y.ndim != 2 or len(y) != len(x) or (k is not None and y.shape[1] != k):
        raise InvalidParameterError(
            name,
            f"outputs of shape {y.shape} for {len(x)} runs{batch}",
            f"one row per run{'' if k is None else f', {k} outputs'}",
        )
    if not np.all(np.isfinite(y)):
        raise InvalidParameterError(name, f"{int((~np.isfinite(y)).any(axis=1).sum())} "
                                    f"runs with non-finite outputs{batch}",
                                    "finite outputs")  # fmt: skip
    return y


def check_control_samples(m: Any, n: int) -> int:
    """M, checked: a power of two from N to :data:`MAX_CONTROL_SAMPLES`; else raise."""
    if (isinstance(m, bool) or not isinstance(m, int | np.integer)
            or not n <= m <= MAX_CONTROL_SAMPLES or m & (m - 1)):  # fmt: skip
        raise InvalidParameterError(
            "control_samples", m, f"a power of two from N = {n:,} to {MAX_CONTROL_SAMPLES:,} "
            "(the base samples of the control variate's own sample)")  # fmt: skip
    return int(m)


def sobol_indices(
    model: Callable[[np.ndarray], Any],
    names: Sequence[str],
    dists: Sequence[Any],
    samples: int = 1024,
    seed: int | np.random.Generator | None = None,
    outputs: Sequence[str] = ("y",),
    progress: Callable[[int, int], None] | None = None,
    scheduler: Any = "serial",
    control: Callable[[np.ndarray], Any] | None = None,
    control_samples: int | None = None,
) -> dict[str, SobolIndices]:
    """First-order and total Sobol' indices of any vectorised model, through SALib.

    Parameters
    ----------
    model : callable
        ``model(X)``: X has one row per run and one column per parameter; returns the
        outputs, shape (runs,) or (runs, len(outputs)).
    names : sequence of str
    dists : sequence
        Per parameter ``("norm", mean, σ)`` or ``("unif", low, high)``.
    samples : int
        N, a power of two (16 to :data:`MAX_BASE_SAMPLES`): N (D + 2) runs.
    seed : int or numpy.random.Generator, optional
        Seeds the scrambling and the bootstrap.
    outputs : sequence of str
        The outputs' names.
    progress : callable, optional
        Called as ``progress(done, total)`` after each of the :data:`REPLICATES`
        scramblings has been run through the model (each is one call of ``model``), and
        with a control after each of the control's own R scramblings too (total 2R).
    scheduler : "serial", "local", an address, or a ``distributed.Client``
        Where the scramblings' model calls run (:func:`crosslink.tasks.run_tasks`): each
        is one task, with one BLAS thread, so every scheduler gives the same indices.
    control : callable, optional
        A cheap model of the same outputs, called as ``model`` is, here in this process: a
        control variate (see the module's notes). The indices are the control's from its
        own sample of M base samples, plus the model's difference from the control on the
        model's points; their intervals add the spread of that difference to the
        control's own. ``None``: plain estimates.
    control_samples : int, optional
        M, a power of two from N to :data:`MAX_CONTROL_SAMPLES`; by default
        :data:`CONTROL_FACTOR` N (at most the maximum). Only with ``control``.

    Returns
    -------
    dict
        Output name → :class:`SobolIndices`.

    Raises
    ------
    InvalidParameterError
        For a bad N, M, names, distribution, seed or progress, or a model or control that
        returns the wrong shape or non-finite values.

    Examples
    --------
    A linear response y = a + 2 b of two standard normals: its indices are 1/5 and 4/5.

    >>> import numpy as np
    >>> from crosslink import gsa
    >>> r = gsa.sobol_indices(lambda x: x[:, 0] + 2 * x[:, 1], ["a", "b"],
    ...                       [("norm", 0, 1), ("norm", 0, 1)], 1024, seed=0)["y"]
    >>> np.round(r.total, 2)
    array([0.2, 0.8])
    >>> r.order
    ('b', 'a')
    """
    from SALib.analyze import sobol as sobol_analyze  # ~0.5 s to import: only when used
    from SALib.sample import sobol as sobol_sample
    from scipy.stats import t as student

    problem = _problem(names, dists)
    outputs = _check_outputs(outputs)
    n = check_base_samples(samples)
    check_progress(progress)
    if control is not None and not callable(control):
        raise InvalidParameterError("control", control, "a callable like model, or None")
    if control is None and control_samples is not None:
        raise InvalidParameterError(
            "control_samples", control_samples, "None without a control (M is its sample)"
        )
    m = 0
    if control is not None:
        m = (min(CONTROL_FACTOR * n, MAX_CONTROL_SAMPLES) if control_samples is None
             else check_control_samples(control_samples, n))  # fmt: skip
    rng = normalise_seed(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy's power-of-two notice
        parts_x = [sobol_sample.sample(problem, n // REPLICATES, calc_second_order=False,
                                       seed=rng) for _ in range(REPLICATES)]  # fmt: skip
    # one model call per scrambling, one task each: a run's batch-mates are the same
    # whatever reports progress and wherever the tasks run, so the indices are too
    if not callable(model):
        raise InvalidParameterError("model", model, "a callable: X (runs × parameters) → Y")
    calls = [(_outputs, model, part, len(outputs),
              f" (scrambling {k + 1} of {REPLICATES}, {len(part)} runs each)")
             for k, part in enumerate(parts_x)]  # fmt: skip
    shared = own_y = None
    if control is not None:
        # the control on the model's points first, so that a control of the wrong shape is
        # said before the model's runs (which may be on a cluster); it draws nothing
        shared = np.vstack([_outputs(control, part, len(outputs), f" (scrambling {k + 1} of "
                                     f"{REPLICATES})", "control")
                            for k, part in enumerate(parts_x)])  # fmt: skip
    steps = REPLICATES * (1 if control is None else 2)  # and the control's own scramblings

    def report(done: int, total: int) -> None:
        if progress is not None:
            progress(done, steps)

    parts_y, _ = run_tasks(one_blas_thread, calls, scheduler, report)
    y = np.vstack(parts_y)
    d = problem["num_vars"]
    spread = student.ppf(0.5 + CONFIDENCE / 2, REPLICATES - 1) / math.sqrt(REPLICATES)
    if control is not None:
        # the control's own M base samples, drawn after the model's, so that the model's
        # points are those of a plain analysis
        own = []
        for k in range(REPLICATES):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                x_k = sobol_sample.sample(problem, m // REPLICATES, calc_second_order=False,
                                          seed=rng)  # fmt: skip
            own.append(_outputs(control, x_k, len(outputs), f" (its own sample, scrambling "
                                f"{k + 1} of {REPLICATES})", "control"))  # fmt: skip
            report(REPLICATES + k + 1, steps)
        own_y = np.vstack(own)

    def indices(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not np.var(values) > 0:  # a constant replicate (or control): nothing moves it
            return np.zeros(d), np.zeros(d)
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # SALib warns of a constant replicate
            s = sobol_analyze.analyze(
                problem, values, calc_second_order=False, num_resamples=2, seed=0
            )  # its bootstrap is unused
        return np.nan_to_num(np.asarray(s["S1"])), np.nan_to_num(np.asarray(s["ST"]))

    def estimate(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pooled (S1, ST) of all base samples, and each replicate's, stacked (R, 2, D)."""
        pooled = np.array(indices(values))
        return pooled, np.array([indices(part) for part in np.split(values, REPLICATES)])

    result = {}
    for j, out in enumerate(outputs):
        variance = float(np.var(y[:, j]))
        if variance > 0:
            (first, total), reps = estimate(y[:, j])  # all N base samples at once
            half = spread * np.std(reps, axis=0, ddof=1)
            if shared is not None and own_y is not None:
                near, near_reps = estimate(shared[:, j])
                far, far_reps = estimate(own_y[:, j])
                first, total = far + np.array([first, total]) - near
                half = (spread * np.std(reps - near_reps, axis=0, ddof=1)
                        + spread * np.std(far_reps, axis=0, ddof=1))  # fmt: skip
            first_ci, total_ci = half
        else:  # a constant output: no parameter moves it
            first = first_ci = total = total_ci = np.zeros(d)
        result[out] = SobolIndices(out, tuple(problem["names"]), first, first_ci, total,
                                   total_ci, n, variance, m)  # fmt: skip
    return result


@dataclasses.dataclass(frozen=True, eq=False)
class MorrisResult:
    """Morris screening of one output: μ* (mean absolute elementary effect), its interval, σ.

    Attributes
    ----------
    output : str
    names : tuple of str
    mu_star, mu_star_ci, sigma : numpy.ndarray
        [unit of the output]: μ*, the half-width of its 95 % interval, and the spread of
        the elementary effects (large σ: non-linear or interacting). An elementary effect is
        SALib's Δy / Δ with Δ a fraction of the parameter's range, so for a linear response
        μ* is the change of the output across the whole range.
    trajectories : int
    """

    output: str
    names: tuple[str, ...]
    mu_star: np.ndarray
    mu_star_ci: np.ndarray
    sigma: np.ndarray
    trajectories: int

    @property
    def order(self) -> tuple[str, ...]:
        """The parameters from the largest μ* to the smallest."""
        return tuple(self.names[k] for k in np.argsort(-self.mu_star, kind="stable"))

    def frame(self) -> pd.DataFrame:
        """One row per parameter: output, parameter, mu_star, mu_star_conf, sigma, r."""
        return pd.DataFrame({
            "output": self.output, "parameter": list(self.names), "mu_star": self.mu_star,
            "mu_star_conf": self.mu_star_ci, "sigma": self.sigma, "r": self.trajectories,
        })  # fmt: skip


def check_trajectories(r: Any) -> int:
    """Morris's r, checked: an integer from 2 to 1000; else raise."""
    if isinstance(r, bool) or not isinstance(r, int | np.integer) or not 2 <= r <= 1000:
        raise InvalidParameterError("trajectories", r, "an integer from 2 to 1000")
    return int(r)


def morris_screening(
    model: Callable[[np.ndarray], Any],
    names: Sequence[str],
    bounds: Sequence[tuple[float, float]],
    trajectories: int = 20,
    seed: int | np.random.Generator | None = None,
    outputs: Sequence[str] = ("y",),
    levels: int = 4,
) -> dict[str, MorrisResult]:
    """Morris screening of any vectorised model over uniform ``bounds``, through SALib.

    ``trajectories`` r (2 to 1000): r (D + 1) runs. Raises as :func:`sobol_indices`.
    """
    from SALib.analyze import morris as morris_analyze
    from SALib.sample import morris as morris_sample

    if isinstance(bounds, str) or not isinstance(bounds, Sequence) or not all(
            isinstance(b, Sequence) and len(b) == 2 for b in bounds):  # fmt: skip
        raise InvalidParameterError("bounds", bounds, "a (low, high) pair per parameter")
    problem = _problem(names, [("unif", lo, hi) for lo, hi in bounds])
    outputs = _check_outputs(outputs)
    if (isinstance(levels, bool) or not isinstance(levels, int | np.integer) or levels % 2
            or not 2 <= levels <= 100):  # fmt: skip
        raise InvalidParameterError("levels", levels, "an even integer from 2 to 100")
    check_trajectories(trajectories)
    rng = normalise_seed(seed)
    x = morris_sample.sample(problem, int(trajectories), num_levels=levels,
                             seed=int(rng.integers(2**31)))  # fmt: skip
    y = _outputs(model, x, len(outputs))
    result = {}
    for j, out in enumerate(outputs):
        m = morris_analyze.analyze(problem, x, y[:, j], num_resamples=RESAMPLES,
                                   conf_level=CONFIDENCE, num_levels=levels,
                                   seed=int(rng.integers(2**31)))  # fmt: skip
        result[out] = MorrisResult(out, tuple(problem["names"]), np.asarray(m["mu_star"]),
                                   np.asarray(m["mu_star_conf"]), np.asarray(m["sigma"]),
                                   int(trajectories))  # fmt: skip
    return result


# -- the one-link study's model ----------------------------------------------------------------
def _tangent(
    model: Callable[[np.ndarray], np.ndarray], mean: np.ndarray, sigma: np.ndarray,
    outputs: tuple[str, ...] = ("distance", "error_x", "error_y"),
) -> Callable[[np.ndarray], np.ndarray]:
    """The tangent model of an arm's outputs, a control variate for their indices.

    The tip error (in x and y, and z for a spatial arm: every ``error_*`` of ``outputs``)
    and the deflection linear in the parameters, their slopes by central differences over
    ±1σ (2D + 1 runs of ``model``, here); the distance is the linear error's length, so the
    tangent keeps the distance's kink where the error crosses zero.
    """
    errors = [k for k, name in enumerate(outputs) if name.startswith("error_")]
    steps = np.diag(sigma)
    y = model(np.vstack([mean, mean + steps, mean - steps]))
    d = len(mean)
    slope = (y[1 : d + 1] - y[d + 1 :]) / (2 * sigma[:, None])  # parameters × outputs

    def tangent(x: np.ndarray) -> np.ndarray:
        out = y[0] + (x - mean) @ slope
        out[:, 0] = np.sqrt(np.sum(out[:, errors] ** 2, axis=1))
        return out

    return tangent


@dataclasses.dataclass(frozen=True, eq=False)
class SobolStudy:
    """Sobol' indices of an arm's outputs (:attr:`crosslink.model.UncertainArm.outputs`).

    Attributes
    ----------
    section_name, case_name : str
    indices : dict
        Output name → :class:`SobolIndices`.
    runs : int
        Runs of the arm's model: N (D + 2), and 2D + 1 more for the tangent control.
    seconds : float
    """

    section_name: str
    case_name: str
    indices: dict[str, SobolIndices]
    runs: int
    seconds: float

    def frame(self) -> pd.DataFrame:
        """One row per output and parameter (the CSV of ``crosslink sobol``)."""
        frames = [s.frame() for s in self.indices.values()]
        out = pd.concat(frames, ignore_index=True)
        out.insert(0, "case", self.case_name)
        out.insert(0, "section", self.section_name)
        out["runs"] = self.runs
        return out

    def summary(self) -> str:
        """What drives each output, and what the intervals leave unranked."""
        return "\n".join(s.summary() for s in self.indices.values())


def link_sobol(
    section: Section,
    case: Case,
    samples: int = 1024,
    seed: int | np.random.Generator | None = None,
    options: StudyOptions | None = None,
    name: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    scheduler: Any = "serial",
    control: str = "tangent",
    control_samples: int | None = None,
    **overrides: Any,
) -> SobolStudy:
    """Sobol' indices of the tip error and the deflection of one section in one case.

    :func:`sobol` of the paper's arm (:meth:`crosslink.model.UncertainArm.link`): the
    parameters are the worst-case study's (dimensions, link length, E if it has a band,
    torque error), the outputs :data:`OUTPUTS`.

    Raises
    ------
    InvalidParameterError
        As :func:`sobol` and :func:`crosslink.run_study`.
    ComputationTimeout, IntegrationError
        As :func:`crosslink.run_study`.
    """
    arm = UncertainArm.link(section, case, options_from(options, overrides), name)
    return sobol(arm, samples, seed, progress, scheduler, control, control_samples)


def sobol(
    arm: UncertainArm,
    samples: int = 1024,
    seed: int | np.random.Generator | None = None,
    progress: Callable[[int, int], None] | None = None,
    scheduler: Any = "serial",
    control: str = "tangent",
    control_samples: int | None = None,
) -> SobolStudy:
    """Sobol' indices of every output of an arm, over all its uncertain parameters.

    Any arm (:class:`~crosslink.model.UncertainArm`: the paper's, a planar arm of up to
    three links or a spatial one of up to six, open loop or under PD). The parameters are
    distributed as in :func:`crosslink.propagation.propagate` (normal; a joint's encoder
    and backlash errors uniform on their bands). ``samples`` is N, a power of two: N (D + 2)
    runs of the batched forward dynamics, in :data:`REPLICATES` batches, each one task on
    ``scheduler`` (as :func:`sobol_indices`); ``progress(done, total)`` is called after
    each.

    ``control`` (one of :data:`CONTROLS`) is the control variate: ``"tangent"`` (the
    default) is the arm's tangent model at the nominal parameters, run on M =
    ``control_samples`` base samples of its own (default 8 N); ``"none"`` gives the plain
    estimates. Both estimate the same indices; the tangent's intervals are far narrower
    while the arm is nearly linear over its bands, and widen, honestly, where it is not.

    Raises
    ------
    InvalidParameterError
        As :func:`sobol_indices`, and for a zero-width band (a certain parameter has no
        index).
    ComputationTimeout, IntegrationError
        As :func:`crosslink.run_study`.
    """
    start = time.perf_counter()
    if not isinstance(arm, UncertainArm):
        raise InvalidParameterError("arm", arm, "an UncertainArm (crosslink.model)")
    mean, sigma = arm.distribution()
    if np.any(sigma <= 0):
        zero = [n for n, s in zip(arm.names, sigma, strict=True) if s <= 0]
        raise InvalidParameterError("tolerances", f"zero-width bands for {', '.join(zero)}",
                                    "a band of some width for every parameter (a certain "
                                    "parameter has no index)")  # fmt: skip
    check_choice("control", control, CONTROLS)
    if control == "none" and control_samples is not None:
        raise InvalidParameterError("control_samples", control_samples,
                                    "None with control = 'none'")  # fmt: skip
    n = check_base_samples(samples)
    if control_samples is not None:
        check_control_samples(control_samples, n)
    # normal, or uniform on its band (a joint's encoder and backlash errors: h = √3 σ)
    dists = [("unif", m - math.sqrt(3) * s, m + math.sqrt(3) * s) if u else ("norm", m, s)
             for m, s, u in zip(mean, sigma, arm.uniforms, strict=True)]  # fmt: skip
    model = arm.model()
    tangent = _tangent(model, mean, sigma, arm.outputs) if control == "tangent" else None
    indices = sobol_indices(model, arm.names, dists, samples, seed, arm.outputs, progress,
                            scheduler, tangent, control_samples)  # fmt: skip
    runs = n * (len(arm.names) + 2) + (2 * len(arm.names) + 1) * (tangent is not None)
    return SobolStudy(arm.name, arm.case_name, indices, runs, time.perf_counter() - start)


def link_morris(
    section: Section,
    case: Case,
    trajectories: int = 20,
    seed: int | np.random.Generator | None = None,
    options: StudyOptions | None = None,
    name: str | None = None,
    **overrides: Any,
) -> dict[str, MorrisResult]:
    """:func:`morris` of the paper's arm: one section in one case."""
    return morris(UncertainArm.link(section, case, options_from(options, overrides), name),
                  trajectories, seed)


def morris(
    arm: UncertainArm, trajectories: int = 20, seed: int | np.random.Generator | None = None
) -> dict[str, MorrisResult]:
    """Morris screening of an arm's outputs over each parameter's band (uniform).

    From the band's lower to its upper edge, not to the worst-case corners (which
    ``worst_case_level`` moves). Any arm (:class:`~crosslink.model.UncertainArm`).

    Raises
    ------
    InvalidParameterError
        As :func:`morris_screening`.
    """
    if not isinstance(arm, UncertainArm):
        raise InvalidParameterError("arm", arm, "an UncertainArm (crosslink.model)")
    scale = np.where(arm.fraction, 1.0, arm.nominal)  # a torque error is a fraction itself
    bounds = [(b0 + s * band.lower, b0 + s * band.upper)
              for b0, s, band in zip(arm.nominal, scale, arm.bands, strict=True)]  # fmt: skip
    return morris_screening(arm.model(), arm.names, bounds, trajectories, seed, arm.outputs)
