"""The quintic joint trajectory of the paper (Eq. 5-8).

All quantities in SI: s, rad, rad/s, rad/s².

θ(t) = θf (10 s³ - 15 s⁴ + 6 s⁵) with s = t/T: zero velocity and
acceleration at both ends.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .errors import check_number

__all__ = ["MAX_MOTION_TIME", "MIN_MOTION_TIME", "QuinticTrajectory"]

#: Longest accepted motion time [s].
MAX_MOTION_TIME = 100.0
#: Shortest accepted motion time [s]: below it θf / T² overflows or, with θf = 0, is 0/0
#: (a fuzz test found T = 6e-242 s, whose T² is 0).
MIN_MOTION_TIME = 1e-6

#: Peak of |q''(s)| = |60 s - 180 s² + 120 s³| on [0, 1], at s = (3 ± √3)/6.
PEAK_NORMALISED_ACCELERATION = 10 / math.sqrt(3)


def normalised_position(s: Any) -> Any:
    """q(s) = 10 s³ - 15 s⁴ + 6 s⁵ on s ∈ [0, 1] (dimensionless)."""
    return s**3 * (10 + s * (-15 + 6 * s))


def normalised_velocity(s: Any) -> Any:
    """q'(s) = 30 s² - 60 s³ + 30 s⁴."""
    return 30 * s**2 * (1 + s * (-2 + s))


def normalised_acceleration(s: Any) -> Any:
    """q''(s) = 60 s - 180 s² + 120 s³."""
    return s * (60 + s * (-180 + 120 * s))


@dataclasses.dataclass(frozen=True)
class QuinticTrajectory:
    """Rest-to-rest quintic from 0 to ``theta_final`` in ``motion_time``.

    Parameters
    ----------
    theta_final : float
        Final joint angle θf [rad].
    motion_time : float
        Motion time T [s], in (0, 100].

    The motion starts at rest at θ = 0.
    """

    theta_final: float
    motion_time: float

    def __post_init__(self) -> None:
        theta = check_number(
            "theta_final",
            self.theta_final,
            low=-2 * np.pi,
            high=2 * np.pi,
            low_open=False,
            unit="rad",
        )
        time = check_number(
            "motion_time",
            self.motion_time,
            low=MIN_MOTION_TIME,
            high=MAX_MOTION_TIME,
            low_open=False,
            unit="s",
        )
        object.__setattr__(self, "theta_final", theta)
        object.__setattr__(self, "motion_time", time)

    def position(self, t: Any) -> Any:
        """θ(t) [rad] (Eq. 5)."""
        s = np.asarray(t) / self.motion_time
        return self.theta_final * normalised_position(s)

    def velocity(self, t: Any) -> Any:
        """θ̇(t) [rad/s] (Eq. 6)."""
        s = np.asarray(t) / self.motion_time
        return self.theta_final / self.motion_time * normalised_velocity(s)

    def acceleration(self, t: Any) -> Any:
        """θ̈(t) [rad/s²] (Eq. 7)."""
        s = np.asarray(t) / self.motion_time
        return self.theta_final / self.motion_time**2 * normalised_acceleration(s)
