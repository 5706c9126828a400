"""An operating case: motion time, payload, gravity and final angle.

All quantities in SI: s, kg, m/s², rad.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from .errors import InvalidParameterError, check_number
from .trajectory import MAX_MOTION_TIME, MIN_MOTION_TIME, QuinticTrajectory

__all__ = ["MAX_GRAVITY", "MAX_NAME_LENGTH", "MAX_PAYLOAD", "Case"]

#: Largest accepted payload [kg].
MAX_PAYLOAD = 10_000.0
#: Largest accepted gravitational acceleration [m/s²].
MAX_GRAVITY = 100.0
#: Longest accepted case name [characters].
MAX_NAME_LENGTH = 100


@dataclasses.dataclass(frozen=True)
class Case:
    """One operating case of the arm (a row of the paper's Table 3).

    Parameters
    ----------
    motion_time : float
        Motion time T [s], in (0, 100].
    payload_mass : float
        Point payload at the link's end m_p [kg], in [0, 10000].
    gravity : float
        Gravitational acceleration g along -y0 [m/s²], in [0, 100]; 0 for a
        horizontal plane of motion.
    theta_final : float
        Final joint angle θf [rad], in [-2π, 2π] (the motion starts at 0).
    name : str, optional
        What tables call this case (at most :data:`MAX_NAME_LENGTH` characters). It is
        not part of the case's identity: two cases that differ only in name are equal.
        Default: the paper's case number if the case is one of Table 3, else a label
        made of its parameters (see :func:`crosslink.presets.case_label`).
    """

    motion_time: float = 0.5
    payload_mass: float = 5.0
    gravity: float = 9.81
    theta_final: float = math.pi / 3
    name: str = dataclasses.field(default="", compare=False)

    def __post_init__(self) -> None:
        checks: dict[str, dict[str, Any]] = {
            "motion_time": dict(
                low=MIN_MOTION_TIME, low_open=False, high=MAX_MOTION_TIME, unit="s"
            ),
            "payload_mass": dict(low=0.0, high=MAX_PAYLOAD, low_open=False, unit="kg"),
            "gravity": dict(low=0.0, high=MAX_GRAVITY, low_open=False, unit="m/s²"),
            "theta_final": dict(low=-2 * math.pi, high=2 * math.pi, low_open=False, unit="rad"),
        }
        for name, bounds in checks.items():
            object.__setattr__(self, name, check_number(name, getattr(self, name), **bounds))
        if not isinstance(self.name, str) or len(self.name) > MAX_NAME_LENGTH:
            raise InvalidParameterError(
                "name", self.name, f"a string of at most {MAX_NAME_LENGTH} characters"
            )

    @property
    def trajectory(self) -> QuinticTrajectory:
        """The case's quintic trajectory from 0 to θf in T."""
        return QuinticTrajectory(self.theta_final, self.motion_time)
