"""How the joints move and how they are driven: rest-to-rest quintics, open loop or joint PD.

All quantities in SI: m, kg, s, rad, N·m.

Every joint follows its own quintic from rest to rest (:class:`JointMotion`), all finishing
at T. Each run of a study drives its own (perturbed) arm with the nominal arm's torques
τ_nom(t) from inverse dynamics (:mod:`crosslink.planar`):

* ``open-loop`` (the paper): τ_j = (1 + δ_j) τ_nom,j(t) (``torque_error="relative"``) or
  τ_nom,j + δ_j max|τ_nom,j| (``"peak"``);
* ``pd``: the actuator delivers the same error on the command
  u = τ_ff + K_p (q_d − q) + K_d (q̇_d − q̇), with τ_ff = τ_nom (feed-forward, the default) or
  0, and gains from a stated closed-loop bandwidth ω and damping ζ, shaped by the nominal
  arm's mass matrix at the start: K_p = ω² M(q₀), K_d = 2 ζ ω M(q₀) (so that every mode of
  the linearised loop at q₀ has ω and ζ; diagonal gains ω² M_jj would leave a stretched arm,
  whose M is nearly singular, a mode many times faster than ω).

:func:`integrate_arm` integrates every run in one batch, in normalised time s = t/T
(q'' = M⁻¹(T²(τ − G) − C(q, q')q'), one linear solve per run and step), with the same
Runge–Kutta stepping and limits as the one-link study (:func:`crosslink.dynamics.step_through`).
It drives a planar arm's runs (:class:`crosslink.planar.ArmParameters`, closed forms) and a
spatial arm's (:class:`crosslink.spatial.SpatialParameters`, Newton–Euler compiled in
:mod:`crosslink.kernels`) alike: one integrator for every arm.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, cast, overload

import numpy as np

from . import planar, spatial
from .dynamics import OutOfTime, SolverOptions, step_through
from .errors import IntegrationError, InvalidParameterError, check_choice, check_number
from .trajectory import (
    MAX_MOTION_TIME,
    MIN_MOTION_TIME,
    normalised_acceleration,
    normalised_position,
    normalised_velocity,
)

__all__ = [
    "CONTROL_KINDS",
    "PEAK_GRID",
    "Control",
    "JointMotion",
    "elbow_angles",
    "integrate_arm",
    "pd_gains",
    "peak_torques",
]

#: How the joints are driven.
CONTROL_KINDS = ("open-loop", "pd")
#: Grid of the peak-torque search over s ∈ [0, 1] (then refined by a parabola).
PEAK_GRID = 2049


@dataclasses.dataclass(frozen=True)
class JointMotion:
    """Rest-to-rest quintics of every joint, all finishing at ``motion_time``.

    Parameters
    ----------
    targets : sequence of float
        Final joint angles q_f [rad], one per joint (1 to
        :data:`crosslink.spatial.MAX_JOINTS`), each in [−2π, 2π].
    motion_time : float
        T [s], in (0, 100].
    start : sequence of float, optional
        Initial joint angles [rad] (default all 0, the paper's start).
    name : str
        What tables call it.
    """

    targets: tuple[float, ...]
    motion_time: float = 0.5
    start: tuple[float, ...] | None = None
    name: str = ""

    def __post_init__(self) -> None:
        targets = _angles("motion.targets", self.targets)
        start = (0.0,) * len(targets) if self.start is None else _angles("motion.start",
                                                                          self.start)  # fmt: skip
        if len(start) != len(targets):
            raise InvalidParameterError("motion.start", self.start,
                                        f"{len(targets)} angles, one per target")  # fmt: skip
        object.__setattr__(self, "targets", targets)
        object.__setattr__(self, "start", start)
        time_ = check_number("motion.motion_time", self.motion_time, low=MIN_MOTION_TIME,
                             low_open=False, high=MAX_MOTION_TIME, unit="s")  # fmt: skip
        object.__setattr__(self, "motion_time", time_)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.targets)

    def at(self, s: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇, q̈) of the planned motion at normalised times s = t/T [rad, rad/s, rad/s²].

        Shapes (..., n) for s of shape (...).
        """
        s = np.asarray(s, dtype=float)[..., None]
        start = cast("tuple[float, ...]", self.start)  # never None after __post_init__
        q0, delta, t = np.array(start), np.subtract(self.targets, start), self.motion_time
        return (q0 + delta * normalised_position(s), delta * normalised_velocity(s) / t,
                delta * normalised_acceleration(s) / t**2)  # fmt: skip


def _angles(name: str, values: Any) -> tuple[float, ...]:
    try:
        items = tuple(values)
    except TypeError:
        raise InvalidParameterError(name, values, "a sequence of angles [rad]") from None
    if not 1 <= len(items) <= spatial.MAX_JOINTS:
        raise InvalidParameterError(name, values, f"1 to {spatial.MAX_JOINTS} angles [rad]")
    return tuple(
        check_number(f"{name}[{k}]", v, low=-2 * math.pi, high=2 * math.pi, low_open=False,
                     unit="rad")
        for k, v in enumerate(items, 1)
    )  # fmt: skip


def elbow_angles(
    lengths: tuple[float, float], x: float, y: float, elbow: str = "up"
) -> tuple[float, float]:
    """Joint angles (q1, q2) [rad] that put a two-link arm's tip at (x, y) [m].

    Parameters
    ----------
    lengths : (l1, l2)
        Link lengths [m].
    x, y : float
        Tip target [m].
    elbow : {"up", "down"}
        "up": q2 < 0 (the elbow above the line from the base to the tip for a target to
        the right); "down": q2 > 0.

    Raises
    ------
    InvalidParameterError
        If the point is out of reach (or at the base with unequal links).
    """
    check_choice("elbow", elbow, ("up", "down"))
    l1, l2 = (check_number(f"lengths[{k}]", v, low=0.0, unit="m") for k, v in
              enumerate(lengths, 1))  # fmt: skip
    x, y = check_number("x", x, unit="m"), check_number("y", y, unit="m")
    r2 = x * x + y * y
    c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1.0 <= c2 <= 1.0 or r2 == 0.0:
        reach = f"from {abs(l1 - l2):g} to {l1 + l2:g} m from the base (not at it)"
        raise InvalidParameterError("tip target", (x, y), f"a point {reach}")
    q2 = math.acos(c2) * (1 if elbow == "down" else -1)
    q1 = math.atan2(y, x) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    return q1, q2


@dataclasses.dataclass(frozen=True)
class Control:
    """How the joints are driven.

    Parameters
    ----------
    kind : {"open-loop", "pd"}
        "open-loop" (the paper, default) or "pd": joint PD on the planned motion.
    bandwidth : float
        ω of the PD loop [rad/s], in (0, 10⁴] (default 2π·5 Hz).
    damping : float
        ζ [–], in (0, 10] (default 1, critically damped).
    feedforward : bool
        Add the nominal torque to the PD command (default True).
    """

    kind: str = "open-loop"
    bandwidth: float = 2 * math.pi * 5
    damping: float = 1.0
    feedforward: bool = True

    def __post_init__(self) -> None:
        check_choice("control.kind", self.kind, CONTROL_KINDS)
        object.__setattr__(self, "bandwidth", check_number(
            "control.bandwidth", self.bandwidth, low=0.0, high=1e4, unit="rad/s"))  # fmt: skip
        object.__setattr__(self, "damping", check_number("control.damping", self.damping,
                                                         low=0.0, high=10.0))  # fmt: skip
        if not isinstance(self.feedforward, bool):
            raise InvalidParameterError("control.feedforward", self.feedforward, "True or False")


#: The parameters of an arm whose runs :func:`integrate_arm` drives: planar or spatial.
Parameters = planar.ArmParameters | spatial.SpatialParameters


def _inverse(p: Parameters, q: Any, qd: Any, qdd: Any) -> np.ndarray:
    """τ(q, q̇, q̈) [N·m] of a planar or a spatial arm's parameters."""
    if isinstance(p, spatial.SpatialParameters):
        return spatial.inverse_dynamics(p, q, qd, qdd)
    return planar.inverse_dynamics(p, q, qd, qdd)


def _planned_torque(p: Parameters, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
                    ) -> np.ndarray:  # fmt: skip
    """τ_nom [N·m] of the nominal arm at one point of the plan (joint vectors of shape (n,)):
    a spatial arm's by the compiled recursion (:mod:`crosslink.kernels`).
    """  # noqa: D205
    if isinstance(p, spatial.SpatialParameters):
        from . import kernels  # Numba: only for a spatial arm

        if kernels.supports(p, q[None], qd[None], qdd[None]):
            return kernels.inverse_dynamics(p, q[None], qd[None], qdd[None])[0]
    return _inverse(p, q, qd, qdd)


def _mass(p: Parameters, q: Any) -> np.ndarray:
    """M(q) [kg·m²] of a planar or a spatial arm's parameters."""
    if isinstance(p, spatial.SpatialParameters):
        return spatial.mass_matrix(p, q)
    return planar.mass_matrix(p, q)


def _acceleration(p: Parameters, q: np.ndarray, dq: np.ndarray, tau: np.ndarray,
                  motion_time: float) -> np.ndarray:  # fmt: skip
    """d²q/ds² in normalised time s = t/T [rad] of a planar or a spatial arm's runs (a
    spatial arm's by the compiled recursions of :mod:`crosslink.kernels` where they apply).
    """  # noqa: D205
    if isinstance(p, spatial.SpatialParameters):
        from . import kernels  # Numba: only for a spatial arm

        if kernels.supports(p, q, dq, tau):
            return motion_time**2 * kernels.forward_dynamics(p, q, dq / motion_time, tau)
        return spatial.normalised_acceleration(p, q, dq, tau, motion_time)
    return planar.normalised_acceleration(p, q, dq, tau, motion_time)


def _dtype(p: Parameters) -> np.dtype[Any]:
    """The runs' number type: complex for a complex-step derivative."""
    if isinstance(p, spatial.SpatialParameters):
        return np.result_type(p.a, p.d, p.alpha, p.offset, p.mass, p.com, p.inertia,
                              p.armature, float)  # fmt: skip
    return np.result_type(p.mu, float)


def peak_torques(p: Parameters, motion: JointMotion) -> np.ndarray:
    """The peak over the motion of abs(τ_nom,j) per joint [N·m] (a grid and a parabola)."""
    s = np.linspace(0.0, 1.0, PEAK_GRID)
    tau = np.abs(_inverse(p, *motion.at(s)))
    peaks = []
    for j in range(tau.shape[1]):
        k = int(np.argmax(tau[:, j]))
        if 0 < k < len(s) - 1:
            a, b, c = tau[k - 1, j], tau[k, j], tau[k + 1, j]
            curvature = a - 2 * b + c
            peaks.append(b - (a - c) ** 2 / (8 * curvature) if curvature < 0 else b)
        else:
            peaks.append(tau[k, j])
    return np.array(peaks)


def pd_gains(
    p: Parameters, motion: JointMotion, ctrl: Control
) -> tuple[np.ndarray, np.ndarray] | None:
    """K_p = ω² M(q₀) [N·m/rad] and K_d = 2ζω M(q₀) [N·m·s/rad] under PD; None in open loop."""
    if ctrl.kind == "open-loop":
        return None
    inertia = _mass(p, np.array(motion.start))
    return ctrl.bandwidth**2 * inertia, 2 * ctrl.damping * ctrl.bandwidth * inertia


@overload
def integrate_arm(
    runs: Parameters, p_nom: Parameters, motion: JointMotion,
    errors: np.ndarray, solver: SolverOptions, ctrl: Control,
    gains: tuple[np.ndarray, np.ndarray] | None, peaks: np.ndarray | None, grid: None = None,
    relative: np.ndarray | None = None,
) -> np.ndarray: ...  # fmt: skip
@overload
def integrate_arm(
    runs: Parameters, p_nom: Parameters, motion: JointMotion,
    errors: np.ndarray, solver: SolverOptions, ctrl: Control,
    gains: tuple[np.ndarray, np.ndarray] | None, peaks: np.ndarray | None, grid: np.ndarray,
    relative: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]: ...  # fmt: skip
def integrate_arm(
    runs: Parameters,
    p_nom: Parameters,
    motion: JointMotion,
    errors: np.ndarray,
    solver: SolverOptions,
    ctrl: Control,
    gains: tuple[np.ndarray, np.ndarray] | None,
    peaks: np.ndarray | None,
    grid: np.ndarray | None = None,
    relative: np.ndarray | None = None,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """q(T) of every run, integrated in one batch in normalised time [rad], shape (N, n).

    With ``grid`` (sorted normalised times ending at 1), also q at those times, shape
    (N, n, len(grid)). ``peaks`` None: every joint's error δ scales its command,
    (1 + δ) τ; else each joint's max|τ_nom| [N·m] and its error an offset, τ + δ peak —
    except the joints ``relative`` marks (bool per joint), which scale theirs.
    """
    n_runs, n = errors.shape
    t_motion = motion.motion_time
    deadline = time.perf_counter() + solver.time_limit
    start = np.array(motion.start)
    if peaks is not None and relative is not None and np.any(relative):
        # some joints scale their command, the others (a torque error in N·m) offset it
        mask = np.asarray(relative, dtype=bool)
        scale = 1.0 + errors * mask
        offset = errors * np.where(mask, 0.0, peaks)

        def actuator(command: np.ndarray) -> np.ndarray:
            return command * scale + offset
    else:
        scale = 1.0 + errors if peaks is None else None
        offset = None if peaks is None else errors * peaks

        def actuator(command: np.ndarray) -> np.ndarray:
            return command * scale if offset is None else command + offset

    def feedback(error: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """K_p e + K_d ė, with one gain matrix for all runs or one per run."""
        kp, kd = cast("tuple[np.ndarray, np.ndarray]", gains)  # called only with gains
        if kp.ndim == 2:
            return error @ kp.T + rate @ kd.T
        return np.einsum("rjk,rk->rj", kp, error) + np.einsum("rjk,rk->rj", kd, rate)

    def rhs(s: float, y: np.ndarray) -> np.ndarray:
        if time.perf_counter() > deadline:
            raise OutOfTime
        q = y[: n_runs * n].reshape(n_runs, n)
        dq = y[n_runs * n :].reshape(n_runs, n)  # d/ds
        q_d, qd_d, qdd_d = motion.at(s)
        tau_nom = _planned_torque(p_nom, q_d, qd_d, qdd_d)
        if gains is None:
            command = np.broadcast_to(tau_nom, (n_runs, n))
        else:
            error, rate = q_d - q, qd_d - dq / t_motion
            command = (tau_nom if ctrl.feedforward else 0.0) + feedback(error, rate)
        ddq = _acceleration(runs, q, dq, actuator(command), t_motion)
        return np.concatenate([dq.ravel(), ddq.ravel()])

    dtype = np.result_type(_dtype(runs), errors)  # complex for a complex-step derivative
    y0 = np.concatenate([np.tile(start, n_runs), np.zeros(n_runs * n)]).astype(dtype)
    with np.errstate(all="ignore"):
        end, history = step_through(rhs, y0, solver, grid, n_runs * n, n_runs)
    end = end.reshape(n_runs, n)
    bad = ~np.all(np.isfinite(end), axis=1)
    if history is not None:
        history = history.reshape(n_runs, n, -1)
        bad |= ~np.all(np.isfinite(history), axis=(1, 2))
    if np.any(bad):
        raise IntegrationError(
            f"forward dynamics produced non-finite angles in {int(bad.sum())} of {n_runs} runs"
        )
    return end if history is None else (end, history)


