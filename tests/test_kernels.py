"""The compiled kernels compute what crosslink.spatial's NumPy recursions compute.

:mod:`crosslink.spatial` is the statement of the dynamics (checked against Pinocchio and
roboticstoolbox-python in ``tests/validation``); :mod:`crosslink.kernels` is its compiled
twin for the integrator. Each kernel is held to its twin on random arms of 1 to 6 joints,
one arm for every run or one per run, in real numbers and through a complex step.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crosslink import kernels
from crosslink import spatial as sp
from crosslink.control import Control, JointMotion, integrate_arm, pd_gains
from crosslink.dynamics import SolverOptions

from .validation.test_spatial_peers import random_arm

#: Relative agreement of a kernel and its NumPy twin (the same sums, in another order).
REL = 1e-13


def batch(arm: sp.SpatialArm, runs: int, seed: int) -> sp.SpatialParameters:
    """``runs`` perturbed copies of the arm's parameters, one per run."""
    rng = np.random.default_rng(seed)
    p = arm.parameters()

    def vary(x: np.ndarray) -> np.ndarray:
        return x * (1 + 0.05 * rng.uniform(-1, 1, (runs, *np.shape(x))))

    fields = {f: vary(getattr(p, f))
              for f in ("a", "alpha", "d", "offset", "mass", "com", "armature")}  # fmt: skip
    inertia = p.inertia * (1 + 0.05 * rng.uniform(0, 1, (runs, 1, 1, 1)))  # stays PSD
    return dataclasses.replace(p, **fields, inertia=inertia)


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("n", range(1, 7))
@pytest.mark.parametrize("shared", [True, False])
def test_each_kernel_is_its_numpy_twin(n, shared):
    arm = random_arm(n, 40 + n)
    p = arm.parameters() if shared else batch(arm, 5, n)
    rng = np.random.default_rng(n)
    q, qd, qdd = rng.uniform(-2, 2, (3, 5, n))
    assert kernels.supports(p, q, qd, qdd)
    assert rel(kernels.inverse_dynamics(p, q, qd, qdd), sp.inverse_dynamics(p, q, qd, qdd)) < REL
    assert rel(kernels.forward_dynamics(p, q, qd, qdd), sp.forward_dynamics(p, q, qd, qdd)) < REL


def test_a_complex_step_passes_through_the_kernels_as_through_numpy():
    arm = random_arm(6, 3)
    p = batch(arm, 4, 9)
    rng = np.random.default_rng(2)
    q, qd, tau = rng.uniform(-1, 1, (3, 4, 6))
    h = 1e-20
    step = dataclasses.replace(p, mass=p.mass + 1j * h * np.eye(6)[:4])  # ∂/∂m_j, run j
    fast = kernels.forward_dynamics(step, q, qd, tau)
    slow = sp.forward_dynamics(step, q, qd, tau)
    assert rel(fast.real, slow.real) < REL
    assert rel(fast.imag / h, slow.imag / h) < 1e-12
    # and it is the derivative: central differences of the real kernel
    for j in range(4):
        e = 1e-6 * p.mass[j, j]
        bump = e * np.eye(6)[:4] * (np.arange(4) == j)[:, None]  # m_j of run j only
        up = kernels.forward_dynamics(dataclasses.replace(p, mass=p.mass + bump), q, qd, tau)
        down = kernels.forward_dynamics(dataclasses.replace(p, mass=p.mass - bump), q, qd, tau)
        diff = (up - down) / (2 * e)
        np.testing.assert_allclose(fast.imag[j] / h, diff[j], rtol=1e-6,
                                   atol=1e-6 * np.abs(diff[j]).max())  # fmt: skip


def test_shapes_the_kernels_do_not_take_go_to_numpy():
    arm = random_arm(3, 1)
    p = arm.parameters()
    grid = np.zeros((2, 4, 3))  # two axes of runs
    assert not kernels.supports(p, grid, grid, grid)
    assert not kernels.supports(batch(arm, 5, 0), np.zeros((4, 3)), np.zeros((4, 3)))
    mixed = dataclasses.replace(p, a=np.ones((5, 3)), mass=np.ones((4, 3)))
    assert not kernels.supports(mixed, np.zeros((5, 3)))


def test_the_integrator_ends_the_same_with_and_without_the_kernels(monkeypatch):
    """The kernels only speed the integration: their ends are NumPy's to 1e-12 rad."""
    arm = random_arm(4, 5)
    p_nom = arm.parameters()
    runs = batch(arm, 3, 4)
    motion = JointMotion((0.4, -0.3, 0.6, 0.2), motion_time=0.4)
    ctrl = Control("pd")
    errors = np.array([[0.01, 0.0, -0.01, 0.02], [0.0] * 4, [-0.02, 0.01, 0.0, 0.0]])
    args = (runs, p_nom, motion, errors, SolverOptions(rtol=1e-10, atol=1e-12), ctrl,
            pd_gains(p_nom, motion, ctrl), None)  # fmt: skip
    fast = integrate_arm(*args)
    monkeypatch.setattr(kernels, "supports", lambda *_: False)
    slow = integrate_arm(*args)
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-12)


def test_fields_of_one_run_beside_fields_of_every_run():
    """Regression: a spatial study's runs vary a, d, the masses and the inertias, and share
    α, the offsets and the armatures (shape (n,)); the kernels broadcast the shared fields
    (they raised 'operands could not be broadcast')."""
    arm = random_arm(3, 2)
    p = arm.parameters()
    scale = np.array([[1.0], [1.01], [0.99], [1.02]])
    mixed = dataclasses.replace(p, a=p.a * scale, mass=p.mass * scale[::-1])
    q, qd, tau = np.random.default_rng(0).uniform(-1, 1, (3, 4, 3))
    assert kernels.supports(mixed, q, qd, tau)
    assert rel(kernels.forward_dynamics(mixed, q, qd, tau),
               sp.forward_dynamics(mixed, q, qd, tau)) < REL  # fmt: skip


def test_a_complex_step_in_the_geometry_passes_through_both_kernels():
    """∂/∂a_j and ∂/∂d_j by the complex step, inverse and forward dynamics, against NumPy.

    Regression: NumPy's mass matrix took its number type from the rotations alone, so a
    complex a or d was cast to real (a ComplexWarning, and no derivative)."""
    arm = random_arm(5, 6)
    p = batch(arm, 5, 1)
    rng = np.random.default_rng(4)
    q, qd, qdd = rng.uniform(-1, 1, (3, 5, 5))
    h = 1e-20
    step = dataclasses.replace(p, a=p.a + 1j * h * np.eye(5), d=p.d - 1j * h * np.eye(5)[::-1])
    for fast, slow in ((kernels.inverse_dynamics, sp.inverse_dynamics),
                       (kernels.forward_dynamics, sp.forward_dynamics)):  # fmt: skip
        a, b = fast(step, q, qd, qdd), slow(step, q, qd, qdd)
        assert rel(a.real, b.real) < REL
        assert rel(a.imag, b.imag) < 1e-12


@pytest.mark.parametrize(("shape", "runs"), [((5, 6), 2), ((2, 3), 2), ((1, 7), 1)])
def test_joint_arrays_that_do_not_fit_the_arm_are_refused(shape, runs):
    """Regression (review): a q of the wrong shape read past the arrays' ends (NaN, or a
    shorter arm's torques) instead of an error."""
    from crosslink import InvalidParameterError

    arm = random_arm(6, 0)
    p = batch(arm, runs, 0) if runs > 1 else arm.parameters()
    q = np.zeros(shape)
    with pytest.raises(InvalidParameterError, match=r"must be three arrays of shape \(N, 6\)"):
        kernels.forward_dynamics(p, q, q, q)
    with pytest.raises(InvalidParameterError, match="SpatialParameters"):
        kernels.inverse_dynamics("arm", q, q, q)  # type: ignore[arg-type]


def test_a_batch_split_across_threads_is_the_batch_in_one_thread(monkeypatch):
    """The threads each take their own runs: the same numbers to the last bit."""
    arm = random_arm(6, 7)
    p = batch(arm, 2500, 3)
    q, qd, tau = np.random.default_rng(8).uniform(-1, 1, (3, 2500, 6))
    monkeypatch.setattr(kernels, "MIN_RUNS_PER_THREAD", 10**9)
    one = kernels.forward_dynamics(p, q, qd, tau)
    monkeypatch.setattr(kernels, "MIN_RUNS_PER_THREAD", 500)
    monkeypatch.setattr(kernels, "_cores", lambda: 3)
    assert len(kernels._chunks(2500)) == 3
    np.testing.assert_array_equal(kernels.forward_dynamics(p, q, qd, tau), one)
    shared = arm.parameters()  # one arm for every run: its one row goes to every thread
    threaded = kernels.inverse_dynamics(shared, q, qd, tau)
    monkeypatch.setattr(kernels, "MIN_RUNS_PER_THREAD", 10**9)
    np.testing.assert_array_equal(threaded, kernels.inverse_dynamics(shared, q, qd, tau))


def test_a_forked_child_makes_its_own_thread_pool():
    """A child forked after the parent's threads ran gets a pool of its own (a copy of the
    parent's has no threads, and would wait forever)."""
    import multiprocessing

    arm = random_arm(3, 1)
    p = batch(arm, 2000, 2)
    q = np.zeros((2000, 3))
    parent = kernels.forward_dynamics(p, q, q, q)  # the parent's pool, with threads
    with multiprocessing.get_context("fork").Pool(1) as pool:
        child = pool.apply_async(kernels.forward_dynamics, (p, q, q, q)).get(timeout=120)
    np.testing.assert_array_equal(child, parent)
