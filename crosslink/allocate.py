"""Tolerance allocation: the widest tolerances that still meet an accuracy requirement.

The designer's third question (issue 14; the paper's references Rout & Mittal and Wu & Rao
pose it): how loose may each tolerance be while the arm still reaches its target?

Method
------
Each uncertain parameter i (every section dimension on its own, the link length, E where
it has a band, the torque error) gets a symmetric half-width t_i, a fraction of its
nominal value, read as the study reads a band (normal, σ_i = t_i x_i / σ-level). The cost
is stated and selectable (:class:`CostModel`): the reciprocal Σ c_i / t_i by default (Chase &
Greenwood; weights c_i as inputs, default 1: a tolerance twice as tight costs twice as much),
the exponential Σ c_i e^(−k t_i / r_i) (Speckhart; r_i today's band), and for the grade
search a cost per ISO 286-1 grade as a table. The requirement is
P(‖e‖ ≤ ε) ≥ p (e: the tip's miss of the target, ε a radius, p e.g. 0.9973).

1. Linearise the tip at the nominal design (the complex-step Jacobian J of the first-order
   method), so that e ~ N(0, J diag(σ²) Jᵀ) and P(‖e‖ ≤ ε) is a one-dimensional integral
   over the ellipse's two principal variances, evaluated by Gauss–Legendre quadrature.
2. Minimise the cost over log t_i within [``min_tolerance``, ``max_tolerance``] under that
   requirement (SciPy's SLSQP).
3. **Confirm** with a Monte Carlo of the full non-linear model at the allocated bands
   (10⁵ samples by default) and its Wilson interval. If the estimate falls below p, scale
   every t_i down together (bisection on the same samples) until it meets p, and say so.

The paper's bands (or the ``options``' own) are the reference: the result states how many
times wider each tolerance may be, and the probability those bands give on the same samples.

The other requirement the issue names, a worst-case MPD of at most X, is
:func:`allocate_for_mpd`: there the requirement is computed with the full model at every
step (the 2ⁿ corners), so it needs no linearisation and no confirming sample.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
import re
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pandas as pd

from .case import Case
from .drawing import IT_GRADES, IT_STEPS_MM, coarsest_class, coarsest_grade, it_tolerance
from .errors import InvalidParameterError, NoSolutionError, check_number, check_progress
from .model import UncertainArm
from .propagation import normalise_seed, probability_within
from .sections import Section
from .study import YOUNGS, StudyOptions, options_from
from .uncertainty import is_joint_angle

#: The largest size crosslink has ISO 286-1 grades for [m].
IT_MAX_SIZE = IT_STEPS_MM[-1] * 1e-3

__all__ = [
    "COST_MODELS",
    "MAX_CONFIRM_SAMPLES",
    "MAX_WEIGHT",
    "Allocation",
    "CostModel",
    "MpdAllocation",
    "allocate",
    "allocate_for_mpd",
    "allocate_mpd",
    "allocate_tolerances",
    "check_allocation",
    "probability_linear",
]

#: Most samples of the confirming Monte Carlo.
MAX_CONFIRM_SAMPLES = 1_000_000
#: Misses the confirming Monte Carlo must expect at the target, at least: the target is
#: at most 1 − MIN_MISSES / samples.
MIN_MISSES = 1
#: Gauss–Legendre nodes of the linear model's probability.
_NODES = 96
#: The largest accuracy radius ε [m].
MAX_EPSILON = 1e3
#: Beyond this many standard deviations φ(z) < 1e-17: the quadrature stops there.
_TAIL = 9.0
#: An MPD within this fraction above its limit meets it (SLSQP stops within about 1e-7).
_MET = 1e-6
#: Bisection steps of the confirming scale-down.
_SCALE_STEPS = 8
#: The forward-difference step of an MPD allocation's gradient, in log t: SLSQP's default.
_FD_STEP = float(np.sqrt(np.finfo(float).eps))
#: The most runs of one batched gradient (the point and its neighbours): the largest single
#: evaluation's, 2^16 corners, so its time limit and memory stay what they were.
_GRADIENT_RUNS = 2**16


def probability_linear(cov: Any, epsilon: float, mean: Any = None) -> float:
    """P(‖e‖ ≤ ε) for e ~ N(mean, cov) in the plane, or in space [–].

    ``cov`` [m²] is 2 × 2 (a spatial arm's 3 × 3), symmetric and positive semi-definite;
    ``epsilon`` [m] > 0; ``mean`` [m] the error's mean (the tip's miss at the nominal
    design; default none). In the principal axes (variances λ₁ ≥ λ₂, the mean at (m₁, m₂)),
    P = ∫ φ((x₁ − m₁)/√λ₁)/√λ₁ [Φ((c − m₂)/√λ₂) − Φ((−c − m₂)/√λ₂)] dx₁ with
    c = √(ε² − x₁²), over abs(x₁) ≤ ε within 9 √λ₁ of m₁, written with x₁ = ε sin u so that
    the integrand stays smooth at the circle's edge, by Gauss–Legendre quadrature. In
    space the same quadrature over x₁ integrates the plane's probability of the disc of
    radius c in the plane of the two larger axes, integrated across the smallest one
    (x₃ = ε sin u, the same nodes).

    Examples
    --------
    An isotropic error is Rayleigh: P = 1 − exp(−ε² / 2λ) = 1 − e⁻² here.

    >>> import numpy as np
    >>> round(probability_linear(np.diag([1e-6, 1e-6]), 2e-3), 6)
    0.864665
    """
    try:
        c_mat = np.asarray(cov, dtype=float)
        centre = np.zeros(len(c_mat)) if mean is None else np.asarray(mean, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError("cov", cov, "a 2 x 2 (or 3 x 3) covariance matrix [m²]"
                                    ) from None  # fmt: skip
    if c_mat.shape not in ((2, 2), (3, 3)) or not np.all(np.isfinite(c_mat)):
        raise InvalidParameterError("cov", cov, "a finite 2 x 2 (or 3 x 3) covariance "
                                    "matrix [m²]")  # fmt: skip
    dims = len(c_mat)
    if centre.shape != (dims,) or not np.all(np.isfinite(centre)):
        raise InvalidParameterError("mean", mean, f"{dims} finite coordinates [m]")
    eps = check_number("epsilon", epsilon, low=0.0, high=MAX_EPSILON, unit="m")
    lam, vec = np.linalg.eigh((c_mat + c_mat.T) / 2)
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    if lam[0] < -1e-9 * scale:
        raise InvalidParameterError("cov", cov, "positive semi-definite (no negative variance)")
    lam, vec = np.clip(lam[::-1], 0.0, None), vec[:, ::-1]
    m = vec.T @ centre
    if dims == 2:
        return float(_disc(np.array([eps]), lam, m)[0])
    if lam[2] <= lam[0] * 1e-14:  # flat: the plane of the two larger axes, offset m₃ across
        if abs(m[2]) > eps:
            return 0.0
        return float(_disc(np.array([math.sqrt(eps**2 - m[2] ** 2)]), lam[:2], m[:2])[0])
    # across the smallest axis: each slice at x₃ is a disc of radius √(ε² − x₃²) in the
    # plane of the two larger axes
    s3 = math.sqrt(lam[2])
    lo, hi = max(-eps, m[2] - _TAIL * s3), min(eps, m[2] + _TAIL * s3)
    if lo >= hi:
        return 0.0
    u_lo, u_hi = math.asin(lo / eps), math.asin(hi / eps)
    x, w = _legendre_nodes()
    u = (u_hi - u_lo) / 2 * x + (u_hi + u_lo) / 2
    weight = w * (u_hi - u_lo) / 2 * eps * np.cos(u)
    x3, radius = eps * np.sin(u), eps * np.cos(u)
    density = np.exp(-0.5 * ((x3 - m[2]) / s3) ** 2) / (math.sqrt(2 * math.pi) * s3)
    return float(np.clip(np.sum(weight * density * _disc(radius, lam[:2], m[:2])), 0.0, 1.0))


def _disc(eps: np.ndarray, lam: np.ndarray, m: np.ndarray) -> np.ndarray:
    """P(‖e‖ ≤ ε) in the plane for each radius ``eps`` [m], the error's variances λ₁ ≥ λ₂
    [m²] along its principal axes and its mean ``m`` [m] in them.
    """  # noqa: D205
    from scipy.special import ndtr

    m1, m2 = float(m[0]), float(m[1])
    if lam[0] <= 0:  # no spread: inside or not
        return (math.hypot(m1, m2) <= eps).astype(float)
    s1, s2 = math.sqrt(lam[0]), math.sqrt(lam[1])
    out = np.zeros(len(eps))
    for k, e in enumerate(eps):
        if e <= 0:
            continue
        if lam[1] <= lam[0] * 1e-14:  # a line along the major axis, offset m₂ across it
            if abs(m2) <= e:
                c = math.sqrt(e**2 - m2**2)
                out[k] = ndtr((c - m1) / s1) - ndtr((-c - m1) / s1)
            continue
        lo, hi = max(-e, m1 - _TAIL * s1), min(e, m1 + _TAIL * s1)
        if lo >= hi:
            continue
        u_lo, u_hi = math.asin(lo / e), math.asin(hi / e)
        x, w = _legendre_nodes()
        u = (u_hi - u_lo) / 2 * x + (u_hi + u_lo) / 2
        weight = w * (u_hi - u_lo) / 2 * e * np.cos(u)
        x1, half = e * np.sin(u), e * np.cos(u)
        density = np.exp(-0.5 * ((x1 - m1) / s1) ** 2) / (math.sqrt(2 * math.pi) * s1)
        inner = ndtr((half - m2) / s2) - ndtr((-half - m2) / s2)
        out[k] = np.sum(weight * density * inner)
    return np.clip(out, 0.0, 1.0)


@functools.cache
def _legendre_nodes() -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights of :data:`_NODES` points on [-1, 1], computed once.

    ``leggauss(96)`` took 2.5 ms, all but nothing of a :func:`probability_linear` call,
    and an allocation makes hundreds of calls (409 in one, 5.1 s of its 11.1 s).
    """
    x, w = np.polynomial.legendre.leggauss(_NODES)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


#: The continuous cost models of an allocation (:class:`CostModel`).
COST_MODELS = ("reciprocal", "exponential")
#: Largest rate of the exponential cost model [–]: e^(−100) is 4e-44 of the weight.
MAX_RATE = 100.0
#: Smallest rate [–]: below, widening a band by today's changes its cost by under 0.1 %.
MIN_RATE = 1e-3


@dataclasses.dataclass(frozen=True, eq=False)
class CostModel:
    """What a tolerance costs, as a function of its half-width: stated and selectable.

    Parameters
    ----------
    kind : {"reciprocal", "exponential"}
        The continuous model of every parameter's cost (:data:`COST_MODELS`):
        ``"reciprocal"`` (default; Chase & Greenwood), c_i / t_i, a tolerance twice as
        tight costs twice as much; ``"exponential"`` (Speckhart), c_i e^(−k_i t_i) with
        k_i = ``rate`` / r_i, r_i today's half-width: the cost falls e-fold (at the default
        rate 1) each time the band widens by today's band.
    rate : float
        The exponential model's rate per today's band [–] (default 1; ``kind``
        "exponential" only).
    grades : mapping, optional
        A cost per ISO 286-1 grade for the sizes, ``{7: 5.0, 9: 3.0, 11: 2.0}`` (or
        ``"IT7"`` keys), times each size's weight c_i: the grade search then coarsens where
        this table saves most, offers only the grades it lists, and states its cost in the
        table's own unit (the sizes' shares of it; a parameter that takes no grade has
        none). A finer grade may not cost less than a coarser one. The continuous
        allocation it starts from uses ``kind``.

    Raises
    ------
    InvalidParameterError
        For an unknown kind, a rate out of range, or a grade table that is not one.
    """

    kind: str = "reciprocal"
    rate: float = 1.0
    grades: Mapping[Any, float] | None = None

    def __post_init__(self) -> None:
        from .errors import check_choice

        check_choice("cost.model", self.kind, COST_MODELS)
        rate = check_number("cost.rate", self.rate, low=0.0, high=MAX_RATE)
        if rate < MIN_RATE:
            raise InvalidParameterError("cost.rate", self.rate, f"a number from {MIN_RATE:g} "
                                        f"to {MAX_RATE:g} (below, the cost hardly changes "
                                        "with the band: every band would do)")  # fmt: skip
        if self.kind != "exponential" and rate != 1.0:
            raise InvalidParameterError("cost.rate", self.rate, "left at 1 with the "
                                        f"{self.kind} cost model (a rate is the exponential "
                                        "model's)")  # fmt: skip
        object.__setattr__(self, "rate", rate)
        if self.grades is not None:
            object.__setattr__(self, "grades", _grade_table(self.grades))

    @property
    def words(self) -> str:
        """The model as a formula, for tables and summaries."""
        if self.kind == "exponential":
            text = f"exponential Σ cᵢ·exp(−{self.rate:g}·tᵢ/rᵢ)"
        else:
            text = "reciprocal Σ cᵢ/tᵢ"
        if self.grades:
            text += "; grades by the table " + ", ".join(
                f"IT{g} {v:g}" for g, v in self.grades.items())  # fmt: skip
        return text

    def costs(self, t: np.ndarray, c: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """Each parameter's cost at half-widths ``t`` (weights ``c``, today's ``reference``)."""
        if self.kind == "exponential":
            return c * np.exp(-self.rate * t / reference)
        return c / t


def _grade_table(table: Any) -> dict[int, float]:
    """``{"IT7": 5, 9: 3}`` → ``{7: 5.0, 9: 3.0}``, checked (grades IT5–IT14, costs > 0 that
    do not fall towards finer grades).
    """  # noqa: D205
    if not isinstance(table, Mapping) or not table:
        raise InvalidParameterError("cost.grades", table, "a table {grade: cost} of one or "
                                    "more ISO 286-1 grades, e.g. {'IT7': 5, 'IT9': 3}")  # fmt: skip
    out: dict[int, float] = {}
    for key, value in table.items():
        text = str(key).strip().upper().removeprefix("IT")
        grade = int(text) if re.fullmatch(r"[0-9]{1,2}", text) else None
        if isinstance(key, bool) or grade not in IT_GRADES:
            raise InvalidParameterError("cost.grades", key, f"an ISO 286-1 grade from "
                                        f"IT{IT_GRADES[0]} to IT{IT_GRADES[-1]}")  # fmt: skip
        if grade in out:
            raise InvalidParameterError("cost.grades", key, "each grade once")
        out[grade] = check_number(f"cost.grades.IT{grade}", value, low=0.0, high=MAX_WEIGHT)
    ordered = dict(sorted(out.items()))
    for (g1, v1), (g2, v2) in itertools.pairwise(ordered.items()):
        if v2 > v1:
            raise InvalidParameterError(f"cost.grades.IT{g2}", v2, f"at most IT{g1}'s cost, "
                                        f"{v1:g} (a coarser grade may not cost more)")  # fmt: skip
    return ordered


@dataclasses.dataclass(frozen=True, eq=False)
class _Bands:
    """What every allocation gives: the bands, the reference, the weights and the costs.

    Attributes
    ----------
    section_name, case_name : str
    names : tuple of str
        The parameters, in the study's order.
    tolerances : numpy.ndarray
        Allocated half-widths t_i [fractions of nominal; the torque's of the torque].
    reference : numpy.ndarray
        The reference half-widths (the options' bands: the paper's ±0.1 %, ±0.2 %) [–].
    weights : numpy.ndarray
        The cost weights c_i [–].
    cost, reference_cost : float
        The cost model's Σ of the allocation and of the reference [as the weights].
    nominal : numpy.ndarray
        Each parameter's nominal value [m; Pa for E; 0 for a torque error].
    sizes : numpy.ndarray of bool
        Which parameters are lengths, whose bands a drawing states in mm and grades.
    newton : numpy.ndarray
        The N·m per unit of each torque error given in N·m (its joint's peak nominal
        torque); NaN for the others.
    cost_model : CostModel
        What the cost is (:class:`CostModel`).
    """

    section_name: str
    case_name: str
    names: tuple[str, ...]
    tolerances: np.ndarray
    reference: np.ndarray
    weights: np.ndarray
    cost: float
    reference_cost: float
    nominal: np.ndarray
    sizes: np.ndarray
    newton: np.ndarray
    cost_model: CostModel

    @property
    def units(self) -> np.ndarray:
        """What one unit of each half-width is in a drawing's terms: the nominal size [m]
        for a length, the peak torque [N·m] for a torque in N·m, 1 otherwise (a joint's
        angle in rad, a fraction).
        """  # noqa: D205
        return np.where(self.sizes, np.abs(self.nominal),
                        np.where(np.isfinite(self.newton), self.newton, 1.0))  # fmt: skip

    @property
    def cost_shares(self) -> np.ndarray:
        """Each parameter's share of the allocation's cost [–], summing to 1."""
        costs = self.cost_model.costs(self.tolerances, self.weights, self.reference)
        return costs / costs.sum()

    def drawn(self) -> pd.DataFrame:
        """Each allocated band in a drawing's terms, one row per parameter.

        ``nominal`` [SI], ``allowed`` (± t_i x_i [m] for a length, ± t_i [rad] for a
        joint's angle error, ± [N·m] for a torque error given in N·m; NaN for the
        others), ``it_grade`` (the coarsest ISO 286-1 grade whose ±IT/2 stays within it:
        ``"IT9"``; "" beyond IT5–IT14 or for a size over 500 mm) and ``iso2768`` (the
        coarsest ISO 2768-1 class within it, ``"m"``; "" if none is). Grades and classes
        are read off the continuous allocation; each is at most as wide as allowed.
        """
        angles = np.array([is_joint_angle(n) for n in self.names], dtype=bool)
        drawn = self.sizes | angles | np.isfinite(self.newton)
        allowed = np.where(drawn, self.tolerances * self.units, np.nan)
        grades, classes = [], []
        for size, x, a in zip(self.sizes, self.nominal, allowed, strict=True):
            grade = (coarsest_grade(float(x), float(a)) if size and 0 < x <= IT_MAX_SIZE
                     else None)  # fmt: skip
            klass = coarsest_class(float(x), float(a)) if size else None
            grades.append("" if grade is None else f"IT{grade}")
            classes.append(klass or "")
        return pd.DataFrame({"parameter": list(self.names), "nominal": self.nominal,
                             "allowed": allowed, "it_grade": grades,
                             "iso2768": classes})  # fmt: skip

    @property
    def widening(self) -> np.ndarray:
        """t_i / reference_i: how many times wider each tolerance may be [–]."""
        return self.tolerances / self.reference

    def _columns(self) -> dict[str, Any]:
        drawn = self.drawn()
        return {"section": self.section_name, "case": self.case_name,
                "parameter": list(self.names), "tolerance": self.tolerances,
                "reference": self.reference, "widening": self.widening,
                "weight": self.weights, "cost_share": self.cost_shares,
                "cost_model": self.cost_model.words, "nominal": self.nominal,
                **{k: drawn[k].to_numpy() for k in ("allowed", "it_grade",
                                                    "iso2768")}}  # fmt: skip

    def _bands_text(self) -> str:
        drawn = self.drawn()
        grades = drawn["it_grade"].tolist()
        allowed = drawn["allowed"].to_numpy()
        parts = []
        for k, (n, t, w) in enumerate(zip(self.names, self.tolerances, self.widening,
                                          strict=True)):  # fmt: skip
            if is_joint_angle(n):  # a joint's angle error [rad], read in arcseconds
                what = (f"; at least {math.ceil(math.pi / t):,} counts per turn"
                        if n.endswith(".encoder") else
                        f"; a dead band of at most {math.degrees(2 * t) * 60:.4g} arcmin"
                        if n.endswith(".backlash") else "")  # fmt: skip
                parts.append(f"{n} ±{math.degrees(t) * 3600:.4g} arcsec ({w:.3g}x{what})")
                continue
            if np.isfinite(self.newton[k]):  # a torque error given in N·m, read in N·m
                parts.append(f"{n} ±{allowed[k]:.4g} N·m ({w:.3g}x)")
                continue
            part = f"{n} ±{t:.3%} ({w:.3g}x"
            if self.sizes[k]:
                part += f"; ±{allowed[k] * 1e3:.4g} mm" + (f", {grades[k]}" if grades[k] else "")
            parts.append(part + ")")
        return ", ".join(parts)


def _sizes(arm: UncertainArm) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The arm's nominal values, which of its parameters are lengths [m], and the N·m per
    unit of each torque error given in N·m (NaN for the others).
    """  # noqa: D205
    sizes = ~np.asarray(arm.fraction, dtype=bool) & np.array(
        [not n.endswith(YOUNGS) for n in arm.names])  # fmt: skip
    nominal = np.array(arm.nominal, dtype=float)
    newton = arm.torque_units()
    for arr in (nominal, sizes, newton):
        arr.setflags(write=False)
    return nominal, sizes, newton


def _stopped_short(message: str) -> str:
    if not message:
        return ""
    return (f" The optimiser did not converge (SLSQP: {message}): these bands meet the "
            "requirement but may not be the widest; other cost weights may help.")  # fmt: skip


@dataclasses.dataclass(frozen=True, eq=False)
class Allocation(_Bands):
    """Allocated tolerances, their cost and their confirmation.

    Attributes
    ----------
    section_name, case_name, names, tolerances, reference, weights, cost, reference_cost
        As every allocation's (the bands, the reference, the weights, the costs).
    epsilon, target : float
        The requirement: P(‖e‖ ≤ ε [m]) ≥ target.
    p_linear : float
        The linear model's P at the allocation [–].
    p, p_low, p_high : float
        The confirming Monte Carlo's P and its 95 % Wilson interval [–].
    p_reference : float
        The same samples' P with the reference bands [–].
    samples : int
    scale : float
        The common factor the confirmation applied to the linear allocation (1: none).
    seconds : float
    optimiser : str
        Why SLSQP stopped, if it did not converge ("" when it did): the bands then meet the
        requirement but may not be the widest.
    """

    epsilon: float
    target: float
    p_linear: float
    p: float
    p_low: float
    p_high: float
    p_reference: float
    samples: int
    scale: float
    seconds: float
    optimiser: str = ""
    graded: GradeSearch | None = None

    def frame(self) -> pd.DataFrame:
        """One row per parameter (the CSV of ``crosslink allocate``).

        With a grade search (:attr:`graded`), also ``grade`` (the ISO 286-1 grade chosen
        for each size; "" for the others and for a size finer than IT5), ``grade_allowed``
        (± [m] of the chosen grade, IT/2; the continuous allocation's for the others),
        ``grade_cost_share`` and ``p_grades``, ``p_grades_low``, ``p_grades_high``.
        """
        out = pd.DataFrame({
            **self._columns(), "epsilon": self.epsilon,
            "target": self.target, "p": self.p, "p_low": self.p_low, "p_high": self.p_high,
            "p_reference": self.p_reference, "p_linear": self.p_linear,
            "cost": self.cost, "reference_cost": self.reference_cost,
            "samples": self.samples, "scale": self.scale, "converged": not self.optimiser,
        })  # fmt: skip
        g = self.graded
        if g is not None:
            out["grade"] = list(g.grades)
            out["grade_allowed"] = g.tolerances * self.units
            out["grade_cost_share"] = g.shares
            out["p_grades"], out["p_grades_low"], out["p_grades_high"] = g.p, g.p_low, g.p_high
        return out

    def summary(self) -> str:
        """A paragraph: the bands, the confirmation, and what each widening buys."""
        bands = self._bands_text()
        met = "meets" if self.p >= self.target else "does NOT meet"
        text = (f"{self.section_name}, case {self.case_name}: {bands}. Monte Carlo "
                f"({self.samples:,} samples): P(|e| <= {self.epsilon * 1e3:g} mm) = "
                f"{self.p:.5f} [{self.p_low:.5f}, {self.p_high:.5f}], {met} the target "
                f"{self.target:g} (the reference bands: {self.p_reference:.5f}). Cost "
                f"({self.cost_model.words}) {self.cost:.4g} vs "
                f"{self.reference_cost:.4g}.")  # fmt: skip
        if self.p >= self.target > self.p_low:
            text += (" Its estimate meets the target; the 95 % interval reaches below it, so "
                     "more samples would tell whether the truth does.")  # fmt: skip
        if self.scale < 1:
            text += (f" The linear model's allocation was scaled by {self.scale:.4f} to meet "
                     "the target in the full model.")  # fmt: skip
        g = self.graded
        if g is not None:
            pairs = zip(self.names, g.grades, strict=True)
            chosen = ", ".join(f"{n} {grade}" for n, grade in pairs if grade)
            met = "meets" if g.p >= self.target else "does NOT meet"
            text += (f" On ISO 286-1 grades (a discrete search, the others as allocated): "
                     f"{chosen or 'no size takes a grade from IT5 to IT14'}; the same samples "
                     f"give P = {g.p:.5f} [{g.p_low:.5f}, {g.p_high:.5f}], {met} the target; "
                     f"cost {g.cost:.4g}.")  # fmt: skip
        return text + _stopped_short(self.optimiser)


@dataclasses.dataclass(frozen=True, eq=False)
class GradeSearch:
    """The allocation on ISO 286-1 grades: the coarsest grades that still meet the target.

    Attributes
    ----------
    grades : tuple of str
        The grade of each size parameter (``"IT9"``); "" for a parameter that is not a
        size, a size over 500 mm, or one whose allowed band is finer than IT5 (those keep
        the continuous allocation's band).
    tolerances : numpy.ndarray
        Each parameter's half-width [fractions of nominal; a joint's own unit]: IT/2 over
        the size for a graded one.
    cost : float
        The cost model's Σ of these bands [as the weights]; with a grade table, the graded
        sizes' table costs alone (in the table's unit).
    shares : numpy.ndarray
        Each parameter's share of that cost [–], summing to 1 (NaN, with a grade table, for
        a parameter that takes no grade).
    p, p_low, p_high : float
        The confirming Monte Carlo's P (the allocation's own samples) and its 95 % interval.
    steps : int
        How many single-grade moves the search made (coarser, then back finer if the
        confirmation asked).
    """

    grades: tuple[str, ...]
    tolerances: np.ndarray
    cost: float
    shares: np.ndarray
    p: float
    p_low: float
    p_high: float
    steps: int


def _grade_search(
    names: tuple[str, ...], nominal: np.ndarray, sizes: np.ndarray, t: np.ndarray,
    c: np.ndarray, reference: np.ndarray, model: CostModel, target: float,
    p_lin: Callable[[np.ndarray], float],
    p_mc: Callable[[np.ndarray], tuple[float, float, float]],
) -> GradeSearch:  # fmt: skip
    """The coarsest ISO grades that keep P ≥ ``target``: from the continuous allocation
    ``t``, every size at the coarsest grade within its band (of those the model's grade
    table offers, if it has one); then, greedily, the one-grade coarsening that saves the
    most cost while the linear model still meets the target, until none does; then the
    Monte Carlo confirms, undoing the last moves while it misses.
    """  # noqa: D205
    offered = tuple(int(g) for g in model.grades) if model.grades else IT_GRADES
    step: dict[int, int] = {}  # parameter → index into its grades
    g_of: dict[int, list[int]] = {}  # parameter → the grades it may take
    t_of: dict[int, list[float]] = {}  # parameter → half-width of each grade [fraction]
    for k, (x, is_size) in enumerate(zip(nominal, sizes, strict=True)):
        if not is_size or not 0 < x <= IT_MAX_SIZE:
            continue
        size = float(x)
        g_of[k] = [g for g in offered if g < 14 or size > 1e-3]  # no IT14 at 1 mm or under
        it = [it_tolerance(size, g) / 2 for g in g_of[k]]
        t_of[k] = [h / size for h in it]
        within = [i for i, h in enumerate(it) if h <= t[k] * size * (1 + 1e-12)]
        if within:  # the coarsest within the continuous band (drawing.coarsest_grade's test)
            step[k] = within[-1]
    t = t.copy()

    def bands(grades: dict[int, int]) -> np.ndarray:
        out = t.copy()
        for k, i in grades.items():
            out[k] = t_of[k][i]
        return out

    def cost_of(k: int, i: int, band: float) -> float:
        if model.grades:
            return float(c[k] * model.grades[g_of[k][i]])
        return float(model.costs(np.array([band]), c[k:k + 1], reference[k:k + 1])[0])

    history: list[dict[int, int]] = [dict(step)]
    while True:
        current = bands(step)
        best, saving = None, 0.0
        for k, i in step.items():
            if i == len(g_of[k]) - 1:
                continue
            wider = t_of[k][i + 1]
            trial = current.copy()
            trial[k] = wider
            gain = cost_of(k, i, current[k]) - cost_of(k, i + 1, wider)
            if gain > saving and p_lin(trial) >= target:
                best, saving = k, gain
        if best is None:
            break
        step = {**step, best: step[best] + 1}
        history.append(dict(step))
    moves = len(history) - 1
    p, lo, hi = p_mc(bands(history[-1]))
    while p < target and len(history) > 1:  # the full model asks for finer: undo moves
        history.pop()
        moves += 1
        p, lo, hi = p_mc(bands(history[-1]))
    final = bands(history[-1])
    chosen = history[-1]
    if model.grades:  # the table's own unit: the graded sizes' costs alone
        costs = np.array([cost_of(k, chosen[k], final[k]) if k in chosen else np.nan
                          for k in range(len(names))])  # fmt: skip
    else:
        costs = model.costs(final, c, reference)
    total = float(np.nansum(costs))
    shares = costs / total if total > 0 else np.full(len(names), np.nan)
    grades = tuple(f"IT{g_of[k][chosen[k]]}" if k in chosen else "" for k in range(len(names)))
    return GradeSearch(grades, final, total, shares, p, lo, hi, moves)


#: Heaviest cost weight accepted [–]: with tolerances down to 1e-5, c/t stays far from
#: overflow (a weight of 1e308 made the cost inf and the optimiser stop unconverged).
MAX_WEIGHT = 1e12


def _check_weights(weights: Mapping[str, float] | None, names: tuple[str, ...]) -> np.ndarray:
    out = np.ones(len(names))
    if weights is None:
        return out
    if not isinstance(weights, Mapping):
        raise InvalidParameterError("weights", weights, "a mapping {parameter: weight}")
    for key, value in weights.items():
        if key not in names:
            raise InvalidParameterError(f"weights.{key}", value, "a weight of one of the "
                                        "parameters " + ", ".join(names))  # fmt: skip
        out[names.index(key)] = check_number(f"weights.{key}", value, low=0.0,
                                             high=MAX_WEIGHT)  # fmt: skip
    return out


def _check_cost(cost: Any) -> CostModel:
    if cost is None:
        return CostModel()
    if not isinstance(cost, CostModel):
        raise InvalidParameterError("cost", cost, "a CostModel (crosslink.allocate)")
    return cost


def _minimise_cost(model: CostModel, c: np.ndarray, reference: np.ndarray, x0: np.ndarray,
                   bounds: list[tuple[float, float]], margin: Callable[[np.ndarray], float],
                   margin_gradient: Callable[[np.ndarray], np.ndarray] | None = None
                   ) -> Any:  # fmt: skip
    """SLSQP over x = log t: the model's cost, as a share of the reference's (O(1), which
    SLSQP's tolerances expect), under ``margin(x) >= 0``.

    ``margin_gradient(x)`` is the margin's gradient; without it SLSQP takes forward
    differences, one call of ``margin`` per parameter.
    """  # noqa: D205
    from scipy.optimize import minimize

    if model.kind == "reciprocal":  # c e^(−x), as it always was: the same bits
        scale = float(np.sum(c / reference))

        def objective(x: np.ndarray) -> float:
            return float(np.sum(c * np.exp(-x))) / scale
    else:
        # the log of the cost (log-sum-exp of log c − k t / r), less the reference's: the
        # cost itself falls by e^(−k·widening), below SLSQP's ftol long before the optimum
        from scipy.special import logsumexp

        log_c = np.log(np.where(c > 0, c, 1.0))
        live = c > 0  # a weight of 0 costs nothing

        def log_cost(t: np.ndarray) -> float:
            if not live.any():
                return 0.0
            terms = np.asarray((log_c - model.rate * t / reference)[live], dtype=float)
            return float(np.asarray(logsumexp(terms)))

        base = log_cost(reference)
        per = model.rate  # O(1) slopes for SLSQP at any rate: d(log cost)/d(t/r) is ~ −rate

        def objective(x: np.ndarray) -> float:
            return (log_cost(np.exp(x)) - base) / per
    return minimize(objective, x0, method="SLSQP", bounds=bounds,
                    constraints=[{"type": "ineq", "fun": margin, "jac": margin_gradient}],
                    options={"maxiter": 300, "ftol": 1e-12})  # fmt: skip


def allocate_tolerances(
    section: Section,
    case: Case,
    epsilon: float,
    target: float = 0.9973,
    options: StudyOptions | None = None,
    *,
    weights: Mapping[str, float] | None = None,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    samples: int = 100_000,
    seed: int | np.random.Generator | None = 0,
    name: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    grades: bool = False,
    cost: CostModel | None = None,
) -> Allocation:
    """:func:`allocate` for the paper's arm: one section in one case (``name`` in tables).

    Raises
    ------
    InvalidParameterError, NoSolutionError
        As :func:`allocate` and :func:`crosslink.run_study`.
    """
    arm = UncertainArm.link(section, case, options_from(options, {}), name)
    return allocate(arm, epsilon, target, weights=weights, min_tolerance=min_tolerance,
                    max_tolerance=max_tolerance, samples=samples, seed=seed,
                    progress=progress, grades=grades, cost=cost)  # fmt: skip


def check_allocation(
    arm: UncertainArm,
    epsilon: float,
    target: float = 0.9973,
    *,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    samples: int = 100_000,
) -> tuple[float, float, float, float]:
    """Check :func:`allocate`'s requirement and bounds; return ε [m], the target, t_min, t_max.

    Raises
    ------
    InvalidParameterError
        For a bad argument (named, with its valid range).
    """
    eps = check_number("epsilon", epsilon, low=0.0, high=MAX_EPSILON, unit="m")
    t_min = check_number("min_tolerance", min_tolerance, low=0.0, high=0.5)
    t_max = check_number("max_tolerance", max_tolerance, low=t_min, high=0.5)
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or not (
            1000 <= samples <= MAX_CONFIRM_SAMPLES):  # fmt: skip
        raise InvalidParameterError("samples", samples,
                                    f"an integer from 1000 to {MAX_CONFIRM_SAMPLES:,}")  # fmt: skip
    # below one half, the "requirement" is that most arms miss; above 1 − 1/samples, the
    # confirmation expects no miss at all and cannot tell the target from 1
    highest = 1 - MIN_MISSES / int(samples)
    p_target = check_number("target", target, low=0.0, high=1.0, high_open=True)
    if not 0.5 <= p_target <= highest:
        shown = math.floor(highest * 1e6) / 1e6  # rounded down: a limit the check accepts
        hint = ("" if p_target < 0.5 else
                f"A confirmation of {int(samples):,} samples could not tell a higher target "
                f"from 1 (it would expect fewer than {MIN_MISSES} miss): raise the samples "
                "for one.")  # fmt: skip
        raise InvalidParameterError("target", target, f"a probability from 0.5 to {shown:g}",
                                    hint)  # fmt: skip
    if not isinstance(arm, UncertainArm):
        raise InvalidParameterError("arm", arm, "an UncertainArm (crosslink.model)")
    return eps, p_target, t_min, t_max


def allocate(
    arm: UncertainArm,
    epsilon: float,
    target: float = 0.9973,
    *,
    weights: Mapping[str, float] | None = None,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    samples: int = 100_000,
    seed: int | np.random.Generator | None = 0,
    progress: Callable[[int, int], None] | None = None,
    grades: bool = False,
    cost: CostModel | None = None,
) -> Allocation:
    """The widest tolerances, by the cost model, such that P(‖e‖ ≤ ε) ≥ ``target``.

    Parameters
    ----------
    arm : UncertainArm
        The arm, its motion, control and conventions (:mod:`crosslink.model`); its bands
        are the reference and its σ-level reads every band.
    epsilon : float
        The accuracy radius ε [m].
    target : float
        The probability to meet, from 0.5 to 1 − 1/samples (default 0.9973, a "3σ" share).
    weights : mapping, optional
        c_i by parameter name (default 1 each).
    min_tolerance, max_tolerance : float
        Bounds of every allocated half-width [fractions; a joint's angle errors in rad]
        (default 1e-5 and 0.05).
    samples : int
        The confirming Monte Carlo's samples (1000 to :data:`MAX_CONFIRM_SAMPLES`).
    seed : int, Generator or None
        Of the confirming samples (default 0: the result repeats).
    progress : callable, optional
        Called as ``progress(done, total)`` after each of the four stages: the linear
        allocation, the confirming Monte Carlo (with the scaling it may need), its final
        run, and the reference bands' run.
    grades : bool
        Also search the ISO 286-1 grades (:class:`GradeSearch`, in
        :attr:`Allocation.graded`): the coarsest grade of each size, confirmed on the same
        samples (default False).
    cost : CostModel, optional
        What a tolerance costs (default :class:`CostModel`: the reciprocal Σ c_i / t_i).
        A grade table in it needs ``grades``.

    Raises
    ------
    InvalidParameterError
        For a bad argument (named, with its valid range).
    NoSolutionError
        If even ``min_tolerance`` everywhere cannot meet the target.
    """
    if not isinstance(grades, bool):
        raise InvalidParameterError("grades", grades, "True or False")

    started = time.perf_counter()
    eps, p_target, t_min, t_max = check_allocation(
        arm, epsilon, target, min_tolerance=min_tolerance, max_tolerance=max_tolerance,
        samples=samples)  # fmt: skip
    check_progress(progress)
    rng = normalise_seed(seed)
    model = _check_cost(cost)
    if model.grades and not grades:
        raise InvalidParameterError("cost.grades", dict(model.grades), "given with grades="
                                    "True (a cost per grade prices the grade search)")  # fmt: skip

    def report(done: int) -> None:
        if progress is not None:
            progress(done, 4)

    names = tuple(arm.names)
    c = _check_weights(weights, names)
    mean, sigma_ref = arm.distribution()
    reference = np.array([(b.upper - b.lower) / 2 for b in arm.bands])
    if np.any(reference <= 0):
        raise InvalidParameterError("tolerances", "a zero-width band", "a band of some width "
                                    "for every parameter (the reference to compare "
                                    "with)")  # fmt: skip
    unit = np.where(reference > 0, sigma_ref / reference, 0.0)  # σ_i per unit of t_i
    jac = arm.jacobian(mean)
    # the tip's miss at the mean design: the static sag with an elastic link, the shift of
    # an asymmetric band; 0 (to rounding) for the paper's rigid, centred runs
    dims = len(arm.target)  # the plane's 2, or a spatial arm's 3
    bias = arm.evaluate(mean[None, :])[0, 1 : 1 + dims]

    def p_lin(t: np.ndarray) -> float:
        s = unit * t
        return probability_linear(jac @ np.diag(s**2) @ jac.T, eps, bias)

    if p_lin(np.full(len(names), t_min)) < p_target:
        raise NoSolutionError(
            f"even ±{t_min:g} ({t_min * 100:g} %) on every parameter gives P(|e| <= {eps:g} "
            f"m) = "
            f"{p_lin(np.full(len(names), t_min)):.4f} < {p_target:g} (linear model): "
            "widen epsilon, lower the target or the minimum tolerance"
        )
    x0 = np.log(np.clip(reference, t_min, t_max))
    bounds = [(math.log(t_min), math.log(t_max))] * len(names)
    # the requirement in log-odds, so that SLSQP sees a well-scaled, smooth function
    goal = math.log(p_target / (1 - p_target))

    def margin(x: np.ndarray) -> float:
        p = min(max(p_lin(np.exp(x)), 1e-300), 1 - 1e-16)
        return math.log(p / (1 - p)) - goal

    res = _minimise_cost(model, c, reference, x0, bounds, margin)
    t = np.exp(np.clip(res.x, *bounds[0]))
    if margin(np.log(t)) < -1e-6:  # SLSQP stopped short: scale down onto the requirement
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if p_lin(np.maximum(t * mid, t_min)) >= p_target else (lo, mid)
        t = np.maximum(t * lo, t_min)

    report(1)
    z = rng.standard_normal((int(samples), len(names)))

    def p_mc(tol: np.ndarray) -> tuple[float, float, float]:
        x = arm.values_at(z, tol / reference)  # a uniform parameter stays uniform
        out = arm.evaluate(x)
        return probability_within(out[:, 1 : 1 + dims], np.zeros(dims), eps)

    p, lo_p, hi_p = p_mc(t)
    report(2)
    scale = 1.0
    if p < p_target:  # the full model misses more than the linear one: scale down together
        floor = p_mc(np.full(len(names), t_min))[0]
        if floor < p_target:
            raise NoSolutionError(
                f"the full model gives P(|e| <= {eps:g} m) = {floor:.4f} < {p_target:g} even "
                f"at ±{t_min:g} ({t_min * 100:g} %) on every parameter (Monte Carlo, "
                f"{int(samples):,} samples; "
                f"the mean design misses by {math.hypot(*bias):.3g} m): widen epsilon, "
                "lower the target or the minimum tolerance"
            )
        lo, hi = (0.8, 1.0) if p_mc(np.maximum(t * 0.8, t_min))[0] >= p_target else (0.0, 0.8)
        for _ in range(_SCALE_STEPS):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if p_mc(np.maximum(t * mid, t_min))[0] >= p_target else (lo, mid)
        scale = lo
        t = np.maximum(t * scale, t_min)
        p, lo_p, hi_p = p_mc(t)
    report(3)
    p_ref = p_mc(reference)[0]
    report(4)
    nominal, sizes, newton = _sizes(arm)
    graded = (_grade_search(names, nominal, sizes, t, c, reference, model, p_target, p_lin,
                            p_mc) if grades else None)  # fmt: skip
    return Allocation(arm.name, arm.case_name, names, t, reference, c,
                      float(np.sum(model.costs(t, c, reference))),
                      float(np.sum(model.costs(reference, c, reference))), nominal, sizes,
                      newton, model, eps, p_target,
                      p_lin(t), p, lo_p, hi_p, p_ref, int(samples), scale,
                      time.perf_counter() - started,
                      "" if res.success else str(res.message), graded)  # fmt: skip


# -- the other requirement: the worst-case MPD ------------------------------------------------
@dataclasses.dataclass(frozen=True, eq=False)
class MpdAllocation(_Bands):
    """Tolerances allocated under an MPD requirement, their cost and the MPDs.

    Attributes
    ----------
    section_name, case_name, names, tolerances, reference, weights, cost, reference_cost
        As every allocation's (see :class:`Allocation`).
    max_mpd : float
        The requirement: the worst-case MPD at most this [m].
    mpd, mpd_reference : float
        The worst-case MPD (all 2ⁿ corners, the full model) with the allocated and with the
        reference bands [m].
    runs : int
        Corners per evaluation (2ⁿ).
    scale : float
        The common factor applied after the optimiser to meet the requirement (1: none).
    seconds : float
    optimiser : str
        Why SLSQP stopped, if it did not converge ("" when it did): the bands then meet the
        requirement but may not be the widest.
    """

    max_mpd: float
    mpd: float
    mpd_reference: float
    runs: int
    scale: float
    seconds: float
    optimiser: str = ""

    def frame(self) -> pd.DataFrame:
        """One row per parameter (the CSV of ``crosslink allocate --max-mpd``)."""
        return pd.DataFrame({
            **self._columns(), "max_mpd": self.max_mpd,
            "mpd": self.mpd, "mpd_reference": self.mpd_reference, "cost": self.cost,
            "reference_cost": self.reference_cost, "runs": self.runs, "scale": self.scale,
            "converged": not self.optimiser,
        })  # fmt: skip

    def summary(self) -> str:
        """A paragraph: the bands and the MPDs they give."""
        bands = self._bands_text()
        met = "meets" if self.mpd <= self.max_mpd * (1 + _MET) else "does NOT meet"
        text = (f"{self.section_name}, case {self.case_name}: {bands}. Worst-case MPD "
                f"({self.runs} corners, the full model) {self.mpd:.4g} m, {met} MPD <= "
                f"{self.max_mpd:.4g} m (the reference bands: {self.mpd_reference:.4g} m). Cost "
                f"({self.cost_model.words}) {self.cost:.4g} vs "
                f"{self.reference_cost:.4g}.")  # fmt: skip
        if self.scale < 1:
            text += (f" The optimiser's allocation was scaled by {self.scale:.6g} to meet the "
                     "requirement.")  # fmt: skip
        return text + _stopped_short(self.optimiser)


def allocate_for_mpd(
    section: Section,
    case: Case,
    max_mpd: float,
    options: StudyOptions | None = None,
    *,
    weights: Mapping[str, float] | None = None,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    name: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    cost: CostModel | None = None,
) -> MpdAllocation:
    """:func:`allocate_mpd` for the paper's arm: one section in one case (``name`` in tables).

    Raises
    ------
    InvalidParameterError, NoSolutionError
        As :func:`allocate_mpd` and :func:`crosslink.run_study`.
    """
    arm = UncertainArm.link(section, case, options_from(options, {}), name)
    return allocate_mpd(arm, max_mpd, weights=weights, min_tolerance=min_tolerance,
                        max_tolerance=max_tolerance, progress=progress, cost=cost)  # fmt: skip


def allocate_mpd(
    arm: UncertainArm,
    max_mpd: float,
    *,
    weights: Mapping[str, float] | None = None,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    progress: Callable[[int, int], None] | None = None,
    cost: CostModel | None = None,
) -> MpdAllocation:
    """The widest tolerances, by the cost model, whose worst-case MPD is at most ``max_mpd``.

    "At most" to :data:`_MET` (1e-6) relative: the optimiser's own precision.

    The MPD is the worst-case technique's (the paper's): the distance from the target of the
    mean end point of all 2ⁿ corners at μ ± kσ (k the options' worst-case level), with each
    parameter's σ_i = t_i x_i / σ-level. It is computed with the full model at every step
    (2ⁿ runs an evaluation: no linearisation, so nothing to confirm by sampling); SLSQP
    minimises the cost over log t_i under it, and a bisection scales every t_i down
    together if it stopped short.

    Parameters
    ----------
    arm : UncertainArm
        The arm, its motion, control and conventions (:mod:`crosslink.model`); its bands
        are the reference.
    max_mpd : float
        The largest accepted MPD [m].
    weights, min_tolerance, max_tolerance
        As :func:`allocate`.
    progress : callable, optional
        ``progress(done, 3)`` after the optimiser, the check, and the reference's MPD.
    cost : CostModel, optional
        As :func:`allocate`, without a grade table (there is no grade search here).

    Raises
    ------
    InvalidParameterError
        For a bad argument (named, with its valid range).
    NoSolutionError
        If even ``min_tolerance`` everywhere gives an MPD above ``max_mpd`` (the nominal
        arm's own miss, an elastic link's sag, decides that floor).
    """
    started = time.perf_counter()
    limit = check_number("max_mpd", max_mpd, low=0.0, high=MAX_EPSILON, unit="m")
    t_min = check_number("min_tolerance", min_tolerance, low=0.0, high=0.5)
    t_max = check_number("max_tolerance", max_tolerance, low=t_min, high=0.5)
    check_progress(progress)
    if not isinstance(arm, UncertainArm):
        raise InvalidParameterError("arm", arm, "an UncertainArm (crosslink.model)")
    model = _check_cost(cost)
    if model.grades:
        raise InvalidParameterError("cost.grades", dict(model.grades), "left out with an MPD "
                                    "requirement (it has no grade search)")  # fmt: skip
    names = tuple(arm.names)
    c = _check_weights(weights, names)
    mean, sigma_ref = arm.distribution()
    reference = np.array([(b.upper - b.lower) / 2 for b in arm.bands])
    if np.any(reference <= 0):
        raise InvalidParameterError("tolerances", "a zero-width band", "a band of some width "
                                    "for every parameter (the reference to compare "
                                    "with)")  # fmt: skip
    unit = sigma_ref / reference  # σ_i per unit of t_i
    # the corners: μ ± kσ, a uniform parameter's at its band's edges (h = √3 σ)
    k = np.where(arm.uniforms, math.sqrt(3), arm.options.tolerances.worst_case_level)
    levels, _ = arm.corners()

    def mpds(ts: np.ndarray) -> np.ndarray:
        """The MPD of each row of bands ``ts``, every row's corners in one batch."""
        values = mean + (levels * (k * unit))[None, :, :] * ts[:, None, :]
        ends = arm.tips(values.reshape(-1, len(names)), "model samples")
        miss = ends.reshape(len(ts), len(levels), len(arm.target)).mean(axis=1) - arm.target
        return np.sqrt(np.sum(miss**2, axis=1))

    def mpd(t: np.ndarray) -> float:
        return float(mpds(t[None, :])[0])

    def report(done: int) -> None:
        if progress is not None:
            progress(done, 3)

    floor = mpd(np.full(len(names), t_min))
    if floor > limit:
        raise NoSolutionError(
            f"even ±{t_min:g} ({t_min * 100:g} %) on every parameter gives a worst-case MPD of "
            f"{floor:.4g} m > "
            f"{limit:g} m: allow a larger MPD or a narrower smallest tolerance"
        )
    bounds = [(math.log(t_min), math.log(t_max))] * len(names)
    x0 = np.log(np.clip(reference, t_min, t_max))

    def margins(ts: np.ndarray) -> np.ndarray:  # ≥ 0 where met, in log terms: well scaled
        return math.log(limit) - np.log(np.maximum(mpds(ts), 1e-300))

    def margin(x: np.ndarray) -> float:
        return float(margins(np.exp(x)[None, :])[0])

    def margin_gradient(x: np.ndarray) -> np.ndarray:
        # SLSQP's own forward differences (its step, turned back at an upper bound), with the
        # point and its p neighbours in one batch: one integration instead of p + 1, and the
        # differences taken on one solver's steps
        step = np.where(x + _FD_STEP <= bounds[0][1], _FD_STEP, -_FD_STEP)
        points = np.vstack([x, x + np.diag(step)])
        at = margins(np.exp(points))
        return (at[1:] - at[0]) / step

    # one batch a gradient while it is no larger than the largest single evaluation (2^16
    # corners at the worst-case cap); beyond, SLSQP's own differences, one batch each
    batched = (len(names) + 1) * len(levels) <= _GRADIENT_RUNS
    res = _minimise_cost(model, c, reference, x0, bounds, margin,
                         margin_gradient if batched else None)  # fmt: skip
    t = np.exp(np.clip(res.x, *bounds[0]))
    report(1)
    scale = 1.0
    if mpd(t) > limit * (1 + _MET):  # SLSQP stopped short: scale down onto the requirement
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if mpd(np.maximum(t * mid, t_min)) <= limit else (lo, mid)
        scale = lo
        t = np.maximum(t * lo, t_min)
    final = mpd(t)
    report(2)
    ref = mpd(reference)
    report(3)
    return MpdAllocation(arm.name, arm.case_name, names, t, reference, c,
                         float(np.sum(model.costs(t, c, reference))),
                         float(np.sum(model.costs(reference, c, reference))), *_sizes(arm),
                         model, limit, final, ref,
                         len(levels), scale, time.perf_counter() - started,
                         "" if res.success else str(res.message))  # fmt: skip
