"""Tolerance bands and the worst-case design of the paper.

A tolerance band is given as two signed fractions of a parameter's nominal value,
``lower <= upper`` (e.g. ``Band(-0.001, 0.001)`` for ±0.1 %, ``Band(0, 0.002)`` for
+0.2 % / -0 %). Its centre is the mean μ of the parameter and its half-width spans
``sigma_level`` standard deviations (default 3: "tolerance = 3σ"). The worst-case
technique puts each parameter at μ ± ``worst_case_level`` σ (default 3, so with the
defaults the corners are the band's edges) and runs every one of the 2^n combinations.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from .errors import InvalidParameterError, check_number

__all__ = ["MAX_WORST_CASE_PARAMETERS", "Band", "Tolerances", "worst_case_levels"]

#: Most parameters a worst-case design accepts (2^n runs).
MAX_WORST_CASE_PARAMETERS = 16


@dataclasses.dataclass(frozen=True)
class Band:
    """A tolerance band as signed fractions of the nominal value.

    Parameters
    ----------
    lower : float
        Lower deviation [fraction of nominal], in (-1, 1).
    upper : float
        Upper deviation [fraction of nominal], in [lower, 1).
    """

    lower: float = -0.001
    upper: float = 0.001

    def __post_init__(self) -> None:
        lower = check_number("band.lower", self.lower, low=-1.0, high=1.0, high_open=True)
        upper = check_number("band.upper", self.upper, low=-1.0, high=1.0, high_open=True)
        if upper < lower:
            raise InvalidParameterError(
                "band.upper",
                upper,
                f">= the lower deviation {lower:g}",
                "Give the band as LOWER UPPER, e.g. -0.001 0.001.",
            )
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @classmethod
    def symmetric(cls, tolerance: float) -> Band:
        """±``tolerance`` [fraction], in [0, 1)."""
        tol = check_number(
            "tolerance", tolerance, low=0.0, high=1.0, low_open=False, high_open=True
        )
        return cls(-tol, tol)

    @property
    def centre(self) -> float:
        """Centre of the band, the parameter's mean offset [fraction]."""
        return (self.lower + self.upper) / 2

    @property
    def half_width(self) -> float:
        """Half-width of the band [fraction]."""
        return (self.upper - self.lower) / 2


@dataclasses.dataclass(frozen=True)
class Tolerances:
    """Tolerance bands of the uncertain parameters and how to read them.

    Parameters
    ----------
    dimension : Band
        Band of every section dimension (default ±0.1 %).
    length : Band
        Band of the link length (default ±0.1 %).
    torque : Band
        Band of the joint torque error (default ±0.2 %); see ``torque_error`` in
        :class:`crosslink.StudyOptions` for what it is a fraction of.
    youngs_modulus : Band or None
        Band of the link's Young's modulus E (default None: E is certain, the paper's
        parameters and runs). E moves the tip only through the link's deflection, so a band
        needs ``elastic=True`` in :class:`crosslink.StudyOptions`; it then adds one uncertain
        parameter, ``youngs_modulus``, and doubles the worst-case runs.
    sigma_level : float
        How many standard deviations the band's half-width spans (default 3).
    worst_case_level : float
        The worst-case corners sit at μ ± ``worst_case_level`` σ (default 3).
    """

    dimension: Band = Band(-0.001, 0.001)
    length: Band = Band(-0.001, 0.001)
    torque: Band = Band(-0.002, 0.002)
    sigma_level: float = 3.0
    worst_case_level: float = 3.0
    youngs_modulus: Band | None = None

    def __post_init__(self) -> None:
        for name in ("dimension", "length", "torque"):
            if not isinstance(getattr(self, name), Band):
                raise InvalidParameterError(f"tolerances.{name}", getattr(self, name), "a Band")
        if self.youngs_modulus is not None and not isinstance(self.youngs_modulus, Band):
            raise InvalidParameterError(
                "tolerances.youngs_modulus", self.youngs_modulus, "a Band or None (E certain)"
            )
        for name in ("sigma_level", "worst_case_level"):
            value = check_number(name, getattr(self, name), low=0.0, high=10.0)
            object.__setattr__(self, name, value)
        for name in ("dimension", "length", "torque", "youngs_modulus"):
            if getattr(self, name) is None:
                continue
            low, high = self.corner_fractions(getattr(self, name))
            if low <= -1 or high >= 1:
                raise InvalidParameterError(
                    "worst_case_level",
                    self.worst_case_level,
                    f"small enough that the {name} corners stay within ±100 % "
                    f"(they reach {low:+.3g} and {high:+.3g})",
                    "Lower worst_case_level, raise sigma_level or narrow the band.",
                )

    def sigma(self, band: Band) -> float:
        """Standard deviation of a parameter with this band [fraction of nominal]."""
        return band.half_width / self.sigma_level

    def corner_fractions(self, band: Band) -> tuple[float, float]:
        """The worst-case levels μ ∓ k σ of a band [fractions of nominal]."""
        spread = self.worst_case_level * self.sigma(band)
        return band.centre - spread, band.centre + spread


def worst_case_levels(n_parameters: int) -> np.ndarray:
    """All 2^n combinations of the coded levels -1 and +1, shape ``(2**n, n)``.

    The first parameter varies slowest, as in ``itertools.product``.

    Raises
    ------
    InvalidParameterError
        If ``n_parameters`` is not an integer in [1, MAX_WORST_CASE_PARAMETERS].
    """
    if (
        isinstance(n_parameters, bool)
        or not isinstance(n_parameters, int)
        or not 1 <= n_parameters <= MAX_WORST_CASE_PARAMETERS
    ):
        raise InvalidParameterError(
            "n_parameters",
            n_parameters,
            f"an integer from 1 to {MAX_WORST_CASE_PARAMETERS} (2^n runs)",
        )
    return np.array(list(itertools.product((-1.0, 1.0), repeat=n_parameters)))
