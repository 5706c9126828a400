"""Inverse dynamics of the nominal arm and batched open-loop forward dynamics.

All quantities in SI: m, kg, s, rad, N·m.

The nominal torque is τ_nom(t) = M11 θ̈(t) + G cos θ(t) along the quintic (Eq. 4).
Each run of a study drives a perturbed arm (M11', G') open loop with a perturbed
torque τ_in(t) from rest at θ = 0:

    θ̈ = (τ_in(t) - G' cos θ) / M11'

where τ_in = (1 + δ) τ_nom for the ``"relative"`` torque-error model, or
τ_in = τ_nom + δ max abs(τ_nom) for the ``"peak"`` (pull-out torque) model.

In normalised time s = t / T both models take one form,

    d²θ/ds² = A q''(s) + B cos(θf q(s)) - C cos θ + D,

with per-run coefficients A, B, C, D (see :func:`run_coefficients`). Every run of a
study, across sections and cases, is integrated in one call of
:func:`scipy.integrate.solve_ivp` on the stacked system (shared steps, error norm over
the whole batch), which is what makes a study take milliseconds.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from .errors import (
    ComputationTimeout,
    IntegrationError,
    InvalidParameterError,
    check_choice,
    check_number,
)
from .trajectory import QuinticTrajectory, normalised_acceleration, normalised_position

__all__ = [
    "SOLVER_METHODS",
    "TORQUE_ERROR_MODELS",
    "OutOfTime",
    "RunCoefficients",
    "SolverOptions",
    "count_evaluations",
    "integrate_batch",
    "nominal_torque",
    "peak_torque",
    "run_coefficients",
    "step_through",
]

#: Explicit Runge-Kutta pairs of :func:`scipy.integrate.solve_ivp`; ``"RK45"`` is
#: Dormand-Prince 5(4), the pair of MATLAB's ``ode45``.
SOLVER_METHODS = ("DOP853", "RK45", "RK23")



def _solver_class(method: str) -> Any:
    """SciPy's stepper of that name (imported at the first integration: SciPy's integrate
    and optimize take 0.4 s to import, which a command's --help or a page's first draw in
    the server, whose workers integrate, need not wait for).
    """  # noqa: D205
    from scipy.integrate import DOP853, RK23, RK45

    return {"DOP853": DOP853, "RK45": RK45, "RK23": RK23}[method]

#: Highest accepted time limit [s]: a shared server should not hold a core longer.
MAX_TIME_LIMIT = 600.0
#: Most accepted solver steps (the default cap is :attr:`SolverOptions.max_steps`).
MAX_STEPS = 10_000_000

#: What the torque tolerance is a fraction of.
TORQUE_ERROR_MODELS = ("relative", "peak")


@dataclasses.dataclass(frozen=True)
class SolverOptions:
    """Tolerances of the forward-dynamics integration.

    Parameters
    ----------
    method : {"DOP853", "RK45", "RK23"}
        Runge-Kutta pair (default DOP853, 8th order).
    rtol : float
        Relative tolerance, in [1e-13, 0.1] (default 1e-12; MATLAB's ode45 default is 1e-3,
        which inflates the MPD by orders of magnitude -- try it).
    atol : float
        Absolute tolerance on θ [rad] and dθ/ds [rad] (default 1e-14).
    time_limit : float
        Wall time after which an integration is stopped with a
        :class:`crosslink.ComputationTimeout` [s] (default 60; at most
        :data:`MAX_TIME_LIMIT`, 600), so that one huge request cannot hold a shared server.
    max_steps : int
        Most solver steps one integration may take before it is stopped with a
        :class:`crosslink.ComputationTimeout` (default 200 000; 1 to :data:`MAX_STEPS`).
        The default study takes 39; only a stiff or extreme request reaches it.
        Memory does not grow with the steps (only the current step is kept), so this
        bounds the work, not the memory.
    """

    method: str = "DOP853"
    rtol: float = 1e-12
    atol: float = 1e-14
    time_limit: float = 60.0
    max_steps: int = 200_000

    def __post_init__(self) -> None:
        check_choice("solver.method", self.method, SOLVER_METHODS)
        # SciPy raises an rtol below 100 machine epsilons to that value, with a warning.
        for name, low in (("rtol", 1e-13), ("atol", 1e-300)):
            value = check_number(
                f"solver.{name}", getattr(self, name), low=low, high=0.1, low_open=False
            )
            object.__setattr__(self, name, value)
        limit = check_number(
            "solver.time_limit", self.time_limit, low=0.0, high=MAX_TIME_LIMIT, unit="s"
        )
        object.__setattr__(self, "time_limit", limit)
        steps = self.max_steps
        if (
            isinstance(steps, bool)
            or not isinstance(steps, int | np.integer)
            or not (1 <= steps <= MAX_STEPS)
        ):
            raise InvalidParameterError(
                "solver.max_steps", steps, f"an integer from 1 to {MAX_STEPS:,}"
            )
        object.__setattr__(self, "max_steps", int(steps))


class OutOfTime(Exception):
    """Raised inside a right-hand side to stop :func:`step_through` at the time limit."""


def nominal_torque(
    trajectory: QuinticTrajectory, inertia: float, gravity_coeff: float, t: Any
) -> Any:
    """τ_nom(t) = M11 θ̈(t) + G cos θ(t) [N·m] (Eq. 4).

    Parameters
    ----------
    trajectory : QuinticTrajectory
        The joint trajectory.
    inertia : float
        M11 [kg·m²].
    gravity_coeff : float
        G = g l (m/2 + m_p) [N·m].
    t : array_like
        Times [s].
    """
    return inertia * trajectory.acceleration(t) + gravity_coeff * np.cos(trajectory.position(t))


def peak_torque(trajectory: QuinticTrajectory, inertia: float, gravity_coeff: float) -> float:
    """Peak over the motion of abs(τ_nom(t)) [N·m], the paper's "pull-out torque"."""
    T = trajectory.motion_time
    s = np.linspace(0.0, 1.0, 2049)
    mag = np.abs(nominal_torque(trajectory, inertia, gravity_coeff, s * T))
    k = int(np.argmax(mag))
    lo, hi = s[max(k - 1, 0)], s[min(k + 1, len(s) - 1)]
    from scipy.optimize import minimize_scalar

    res = minimize_scalar(
        lambda x: -abs(float(nominal_torque(trajectory, inertia, gravity_coeff, x * T))),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return float(max(mag[k], -res.fun))


@dataclasses.dataclass(frozen=True)
class RunCoefficients:
    """Per-run coefficients of d²θ/ds² = A q'' + B cos(θf q) - C cos θ + D (arrays)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    theta_final: np.ndarray

    @staticmethod
    def concatenate(parts: list[RunCoefficients]) -> RunCoefficients:
        """Stack several batches into one."""
        return RunCoefficients(
            *(
                np.concatenate([getattr(p, f.name) for p in parts])
                for f in dataclasses.fields(RunCoefficients)
            )
        )


def run_coefficients(
    trajectory: QuinticTrajectory,
    inertia: float,
    gravity_coeff: float,
    run_inertia: np.ndarray,
    run_gravity_coeff: np.ndarray,
    torque_error: np.ndarray,
    model: str = "relative",
    torque_peak: float | None = None,
) -> RunCoefficients:
    """Coefficients of the normalised forward dynamics of each run.

    Parameters
    ----------
    trajectory : QuinticTrajectory
        Nominal trajectory (θf, T).
    inertia, gravity_coeff : float
        Nominal M11 [kg·m²] and G [N·m], which define τ_nom.
    run_inertia, run_gravity_coeff : numpy.ndarray
        Each run's M11' [kg·m²] and G' [N·m].
    torque_error : numpy.ndarray
        Each run's torque error δ [fraction].
    model : {"relative", "peak"}
        δ is a fraction of τ_nom(t) or of max abs(τ_nom) (``torque_peak``).
    torque_peak : float, optional
        max abs(τ_nom) [N·m]; computed if not given and needed.

    Returns
    -------
    RunCoefficients
    """
    check_choice("torque_error", model, TORQUE_ERROR_MODELS)
    T2 = trajectory.motion_time**2
    ratio = inertia / run_inertia
    delta = np.asarray(torque_error)
    delta = delta.astype(np.result_type(delta, float))  # complex for the complex step
    C = T2 * run_gravity_coeff / run_inertia
    theta_f = np.full(np.shape(ratio), trajectory.theta_final)
    if model == "relative":
        A = (1 + delta) * ratio * trajectory.theta_final
        B = (1 + delta) * T2 * gravity_coeff / run_inertia
        D = np.zeros_like(ratio)
    else:
        if torque_peak is None:
            torque_peak = peak_torque(trajectory, inertia, gravity_coeff)
        A = ratio * trajectory.theta_final
        B = T2 * gravity_coeff / run_inertia
        D = T2 * delta * torque_peak / run_inertia
    return RunCoefficients(A, B, C, D, theta_f)


def integrate_batch(
    coeffs: RunCoefficients, solver: SolverOptions = SolverOptions(), s_eval: Any = None
) -> tuple[np.ndarray, np.ndarray | None]:
    """Integrate every run from rest at θ = 0 over s ∈ [0, 1] in one solver call.

    Parameters
    ----------
    coeffs : RunCoefficients
        One entry per run.
    solver : SolverOptions
        Method and tolerances.
    s_eval : array_like, optional
        Normalised times at which to also return θ.

    Returns
    -------
    end_angles : numpy.ndarray
        θ(T) of each run [rad].
    history : numpy.ndarray or None
        θ at ``s_eval``, shape ``(n_runs, len(s_eval))`` [rad].

    Raises
    ------
    IntegrationError
        If the solver fails or any run's angle is not finite.
    """
    A, B, C, D, tf = coeffs.A, coeffs.B, coeffs.C, coeffs.D, coeffs.theta_final
    n = len(A)

    # One θf for the whole batch (the usual case) needs one cosine, not one per run.
    single_tf = float(tf[0]) if n and np.all(tf == tf[0]) else None
    # Complex coefficients carry a complex-step derivative through the integration.
    dtype = np.result_type(A, B, C, D, float)
    work = np.empty(n, dtype=dtype)

    deadline = time.perf_counter() + solver.time_limit

    def rhs(s: float, y: np.ndarray) -> np.ndarray:
        if time.perf_counter() > deadline:
            raise OutOfTime
        q, qdd = normalised_position(s), normalised_acceleration(s)
        out = np.empty_like(y)
        out[:n] = y[n:]
        acc = out[n:]
        if single_tf is None:
            np.multiply(tf, q, out=work)
            np.cos(work, out=work)
            np.multiply(B, work, out=acc)
        else:
            np.multiply(B, np.cos(single_tf * q), out=acc)
        acc += D
        np.multiply(A, qdd, out=work)
        acc += work
        np.cos(y[:n], out=work)
        np.multiply(work, C, out=work)
        acc -= work
        return out

    grid = None
    if s_eval is not None:
        s_eval = np.asarray(s_eval, dtype=float)
        if (
            s_eval.ndim != 1
            or np.any((s_eval < 0) | (s_eval > 1))
            or not np.all(np.isfinite(s_eval))
        ):
            raise InvalidParameterError("s_eval", s_eval, "a 1-D array of times in [0, 1]")
        grid = np.union1d(s_eval, [1.0])
    with np.errstate(all="ignore"):
        end, history = step_through(rhs, np.zeros(2 * n, dtype=dtype), solver, grid, n)
    if history is not None:
        assert grid is not None  # a history is kept only on a grid: s_eval was given
        assert s_eval is not None
        history = history[:, np.searchsorted(grid, s_eval)]
    bad = ~np.isfinite(end)
    if history is not None:
        bad |= ~np.all(np.isfinite(history), axis=1)
    if np.any(bad):
        raise IntegrationError(
            f"forward dynamics produced non-finite angles in {int(bad.sum())} of {n} runs"
        )
    return end, history


_EVALUATIONS: contextvars.ContextVar[list[int] | None] = contextvars.ContextVar(
    "evaluations", default=None
)


@contextlib.contextmanager
def count_evaluations() -> Iterator[list[int]]:
    """Count the right-hand-side evaluations of every integration inside the block.

    Yields a list; each :func:`integrate_batch` call in the block (finished or stopped)
    appends its count (the solver's own ``nfev``). What :mod:`crosslink.cost` estimates, so
    its estimates can be checked::

        with count_evaluations() as counts:
            run_study(cases=[1])
        sum(counts)
    """
    counts: list[int] = []
    token = _EVALUATIONS.set(counts)
    try:
        yield counts
    finally:
        _EVALUATIONS.reset(token)


def step_through(
    rhs: Any, y0: np.ndarray, solver: SolverOptions, grid: np.ndarray | None, n: int,
    runs: int | None = None,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Step a Runge-Kutta solver over s ∈ [0, 1], keeping only what is asked for.

    The steps are those of :func:`scipy.integrate.solve_ivp` with the same method and
    tolerances (the same solver class, driven the same way), so the end state is the same
    to the last bit; but no step's state is kept beyond the current one, so memory is
    O(runs) however many steps the tolerances need. On ``grid`` (sorted, ending at 1) θ
    is taken from each step's dense output, as ``solve_ivp(t_eval=grid)`` does. ``n`` is
    how many leading states are positions (kept and returned); ``runs``, how many runs
    they are, for the messages (``n`` if not given: one position per run).

    Raises
    ------
    ComputationTimeout
        Past the time limit or the step cap.
    IntegrationError
        If the solver fails.
    """
    stepper = None
    runs = n if runs is None else runs
    try:
        stepper = _solver_class(solver.method)(
            rhs, 0.0, y0, 1.0, rtol=solver.rtol, atol=solver.atol
        )
        history = None if grid is None else np.empty((n, len(grid)), dtype=y0.dtype)
        done, steps = 0, 0
        while stepper.status == "running":
            if steps >= solver.max_steps:
                raise ComputationTimeout(
                    f"The forward dynamics of {runs} runs needed more than {solver.max_steps:,} "
                    f"solver steps (solver.max_steps) and was stopped at s = {stepper.t:.3g} "
                    "of 1. Loosen the solver tolerances (rtol, atol), shorten the motion "
                    "time, or raise the cap."
                )
            message = stepper.step()
            steps += 1
            if stepper.status == "failed":
                raise IntegrationError(f"forward dynamics failed: {message}")
            if history is not None:
                assert grid is not None  # a history is kept only on a grid
                upto = int(np.searchsorted(grid, stepper.t, side="right"))
                if upto > done:
                    history[:, done:upto] = stepper.dense_output()(grid[done:upto])[:n]
                    done = upto
    except OutOfTime:
        raise ComputationTimeout(
            f"The forward dynamics of {runs} runs took longer than the time limit of "
            f"{solver.time_limit:g} s (solver.time_limit) and was stopped. Shorten the motion "
            "time, loosen the solver tolerances, or raise the limit."
        ) from None
    finally:
        counts = _EVALUATIONS.get()
        if counts is not None and stepper is not None:
            counts.append(stepper.nfev)
    assert stepper is not None  # made in the try, or it raised
    return stepper.y[:n].copy(), history
