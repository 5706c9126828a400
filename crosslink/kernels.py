"""Compiled kernels of a spatial arm's dynamics: the integrator's hot path.

All quantities in SI: m, kg, s, rad, N·m.

:mod:`crosslink.spatial` states the dynamics once, in NumPy, vectorised over the runs and
checked against Pinocchio and roboticstoolbox-python. Under joint PD an integration takes
thousands of evaluations of the forward dynamics of every run, and NumPy's cost per call
over small 3-vectors dominates them; these kernels run the same recursions compiled by
Numba (a maintained JIT, `numba.pydata.org <https://numba.pydata.org>`_), one run after
another, with no array temporaries; a batch of thousands of runs is split across the
process's cores, each thread its own runs (the kernels release the GIL), so the numbers do
not depend on the split. They compute the same numbers (a test holds each to
1e-13 of its NumPy twin, and a complex step's derivative to 1e-12):

* :func:`inverse_dynamics` — the recursive Newton–Euler algorithm, as
  :func:`crosslink.spatial.inverse_dynamics`;
* :func:`forward_dynamics` — q̈ = M⁻¹(τ − h), with h from the same recursion at q̈ = 0 and
  each column of M from it at a unit acceleration, at rest and without gravity (n + 1
  recursions, the n columns' without the velocity terms, which vanish, and without the
  links before the joint, which do not move), solved by a Cholesky factorisation without
  conjugation, so that a complex step passes through it analytically.

Both take a :class:`~crosslink.spatial.SpatialParameters` whose leading axes are either
none (one arm for every run) or the runs' one axis, and joint arrays of shape (N, n); any
other shape is left to :mod:`crosslink.spatial` (:func:`supports`), and either function
raises :class:`~crosslink.InvalidParameterError` for one. The first call of each number
type compiles its kernel (a few seconds), cached on disk beside the package. The packed
parameters are kept with the :class:`~crosslink.spatial.SpatialParameters` they come from
(per number type): its arrays are not to be changed in place after a kernel has read them
(make a new one with :func:`dataclasses.replace`).
"""

from __future__ import annotations

import concurrent.futures
import functools
import itertools
import os
from typing import Any

import numba
import numpy as np

from .errors import InvalidParameterError
from .spatial import SpatialParameters

__all__ = ["forward_dynamics", "inverse_dynamics", "supports"]

_FIELDS = ("a", "alpha", "d", "offset", "mass", "armature", "com", "inertia")
_TAILS = {"a": 1, "alpha": 1, "d": 1, "offset": 1, "mass": 1, "armature": 1, "com": 2,
          "inertia": 3}  # fmt: skip


def _batch(p: SpatialParameters) -> tuple[int, ...] | None:
    """The parameters' one run shape (() or (P,)), or None if their fields differ in it."""
    shapes = {np.shape(getattr(p, f))[: np.ndim(getattr(p, f)) - _TAILS[f]] for f in _FIELDS}
    batched = {s for s in shapes if s != ()}
    if len(batched) > 1:
        return None
    (shape,) = batched or {()}
    return shape if len(shape) <= 1 else None


def supports(p: SpatialParameters, *joints: np.ndarray) -> bool:
    """Whether the kernels take these parameters and joint arrays (else use NumPy's)."""
    batch = _batch(p)
    if batch is None or any(np.ndim(x) != 2 for x in joints):
        return False
    runs, n = joints[0].shape
    return (n == p.n and all(x.shape == joints[0].shape for x in joints)
            and batch in ((), (runs,)))  # fmt: skip


def _packed(p: SpatialParameters, dtype: np.dtype[Any]) -> tuple[np.ndarray, ...]:
    """The fields as contiguous arrays with a leading axis of 1 or P runs, of ``dtype``."""
    cache = p.__dict__.setdefault("_kernel_arrays", {})
    if dtype.str not in cache:
        batch = _batch(p)
        assert batch is not None  # callers check supports() first
        out = []
        for f in _FIELDS:
            value = np.asarray(getattr(p, f))
            if value.ndim == _TAILS[f]:  # this field is every run's: one row
                value = value[None]
            if batch and value.shape[0] != batch[0]:  # one row of a field, the others P
                value = np.broadcast_to(value, (batch[0], *value.shape[1:]))
            out.append(np.ascontiguousarray(value, dtype=dtype))
        cache[dtype.str] = tuple(out)
    return cache[dtype.str]


@numba.njit(cache=True)
def _frames(a, alpha, d, offset, q, rot, pstar):
    """R_j and p*_j of one run into ``rot`` (n, 3, 3) and ``pstar`` (n, 3)."""
    for j in range(q.shape[0]):
        theta = q[j] + offset[j]
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(alpha[j]), np.sin(alpha[j])
        rot[j, 0, 0], rot[j, 0, 1], rot[j, 0, 2] = ct, -st * ca, st * sa
        rot[j, 1, 0], rot[j, 1, 1], rot[j, 1, 2] = st, ct * ca, -ct * sa
        rot[j, 2, 0], rot[j, 2, 1], rot[j, 2, 2] = 0.0 * ct, sa + 0.0 * ct, ca + 0.0 * ct
        pstar[j, 0], pstar[j, 1], pstar[j, 2] = a[j], d[j] * sa, d[j] * ca


@numba.njit(cache=True)
def _cross(u0, u1, u2, v0, v1, v2):
    return u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0


@numba.njit(cache=True)
def _mul(m, x0, x1, x2):
    """M x of a 3×3 matrix."""
    return (m[0, 0] * x0 + m[0, 1] * x1 + m[0, 2] * x2,
            m[1, 0] * x0 + m[1, 1] * x1 + m[1, 2] * x2,
            m[2, 0] * x0 + m[2, 1] * x1 + m[2, 2] * x2)  # fmt: skip


@numba.njit(cache=True)
def _tmul(m, x0, x1, x2):
    """Mᵀ x of a 3×3 matrix."""
    return (m[0, 0] * x0 + m[1, 0] * x1 + m[2, 0] * x2,
            m[0, 1] * x0 + m[1, 1] * x1 + m[2, 1] * x2,
            m[0, 2] * x0 + m[1, 2] * x1 + m[2, 2] * x2)  # fmt: skip


@numba.njit(cache=True)
def _rnea(rot, pstar, mass, com, inertia, armature, gravity, qd, qdd, tau, force, moment):
    """τ of one run into ``tau`` (the recursion of :func:`crosslink.spatial._rnea`)."""
    n = qd.shape[0]
    w0 = w1 = w2 = 0.0 * qd[0]
    e0 = e1 = e2 = 0.0 * qd[0]  # ω̇
    v0, v1, v2 = -gravity[0] + 0.0 * qd[0], -gravity[1] + 0.0 * qd[0], -gravity[2] + 0.0 * qd[0]
    for j in range(n):
        r = rot[j]
        s = qd[j]
        # ω̇ ← Rᵀ(ω̇ + z q̈ + ω × z q̇);  ω ← Rᵀ(ω + z q̇)
        c0, c1, c2 = _cross(w0, w1, w2, 0.0, 0.0, s)
        b0, b1, b2 = e0 + c0, e1 + c1, e2 + c2 + qdd[j]
        e0, e1, e2 = _tmul(r, b0, b1, b2)
        b0, b1, b2 = w0, w1, w2 + s
        w0, w1, w2 = _tmul(r, b0, b1, b2)
        # v̇ ← ω̇ × p + ω × (ω × p) + Rᵀ v̇
        p0, p1, p2 = pstar[j, 0], pstar[j, 1], pstar[j, 2]
        b0, b1, b2 = _tmul(r, v0, v1, v2)
        c0, c1, c2 = _cross(e0, e1, e2, p0, p1, p2)
        x0, x1, x2 = _cross(w0, w1, w2, p0, p1, p2)
        y0, y1, y2 = _cross(w0, w1, w2, x0, x1, x2)
        v0, v1, v2 = c0 + y0 + b0, c1 + y1 + b1, c2 + y2 + b2
        # the centre's acceleration, the link's force and moment
        s0, s1, s2 = com[j, 0], com[j, 1], com[j, 2]
        c0, c1, c2 = _cross(e0, e1, e2, s0, s1, s2)
        x0, x1, x2 = _cross(w0, w1, w2, s0, s1, s2)
        y0, y1, y2 = _cross(w0, w1, w2, x0, x1, x2)
        m = mass[j]
        force[j, 0], force[j, 1], force[j, 2] = (m * (c0 + y0 + v0), m * (c1 + y1 + v1),
                                                 m * (c2 + y2 + v2))  # fmt: skip
        i = inertia[j]
        a0, a1, a2 = _mul(i, w0, w1, w2)
        c0, c1, c2 = _cross(w0, w1, w2, a0, a1, a2)
        a0, a1, a2 = _mul(i, e0, e1, e2)
        moment[j, 0], moment[j, 1], moment[j, 2] = a0 + c0, a1 + c1, a2 + c2
    _backward(rot, pstar, com, force, moment, tau)
    for j in range(n):
        tau[j] += armature[j] * qdd[j]


@numba.njit(cache=True)
def _column(rot, pstar, mass, com, inertia, armature, c, out, force, moment):
    """Column ``c`` of M of one run into ``out``: :func:`_rnea` at rest, without gravity,
    at the unit acceleration of joint c (every ω and every velocity term is 0).
    """  # noqa: D205
    n = out.shape[0]
    zero = 0.0 * pstar[0, 0]
    e0 = e1 = e2 = zero  # ω̇
    v0 = v1 = v2 = zero  # v̇
    for j in range(n):
        r = rot[j]
        if j < c:  # links before joint c do not move
            force[j, 0] = force[j, 1] = force[j, 2] = zero
            moment[j, 0] = moment[j, 1] = moment[j, 2] = zero
            continue
        b2 = e2 + (1.0 if j == c else 0.0)
        b0, b1 = e0, e1
        e0, e1, e2 = _tmul(r, b0, b1, b2)
        p0, p1, p2 = pstar[j, 0], pstar[j, 1], pstar[j, 2]
        b0, b1, b2 = _tmul(r, v0, v1, v2)
        c0, c1, c2 = _cross(e0, e1, e2, p0, p1, p2)
        v0, v1, v2 = c0 + b0, c1 + b1, c2 + b2
        c0, c1, c2 = _cross(e0, e1, e2, com[j, 0], com[j, 1], com[j, 2])
        m = mass[j]
        force[j, 0], force[j, 1], force[j, 2] = m * (c0 + v0), m * (c1 + v1), m * (c2 + v2)
        i = inertia[j]
        moment[j, 0], moment[j, 1], moment[j, 2] = _mul(i, e0, e1, e2)
    _backward(rot, pstar, com, force, moment, out)
    out[c] += armature[c]


@numba.njit(cache=True)
def _backward(rot, pstar, com, force, moment, tau):
    """The recursion's backward pass: each joint's torque from the links' forces and moments."""
    n = tau.shape[0]
    zero = 0.0 * pstar[0, 0]
    f0 = f1 = f2 = zero
    n0 = n1 = n2 = zero
    for j in range(n - 1, -1, -1):
        p0, p1, p2 = pstar[j, 0], pstar[j, 1], pstar[j, 2]
        if j < n - 1:
            r = rot[j + 1]
            # p in frame j + 1 (Rᵀ p), crossed with f, added to n, all turned by R
            t0, t1, t2 = _tmul(r, p0, p1, p2)
            c0, c1, c2 = _cross(t0, t1, t2, f0, f1, f2)
            b0, b1, b2 = n0 + c0, n1 + c1, n2 + c2
            n0, n1, n2 = _mul(r, b0, b1, b2)
            b0, b1, b2 = f0, f1, f2
            f0, f1, f2 = _mul(r, b0, b1, b2)
        c0, c1, c2 = _cross(p0 + com[j, 0], p1 + com[j, 1], p2 + com[j, 2],
                            force[j, 0], force[j, 1], force[j, 2])  # fmt: skip
        n0, n1, n2 = n0 + c0 + moment[j, 0], n1 + c1 + moment[j, 1], n2 + c2 + moment[j, 2]
        f0, f1, f2 = f0 + force[j, 0], f1 + force[j, 1], f2 + force[j, 2]
        r = rot[j]
        tau[j] = n0 * r[2, 0] + n1 * r[2, 1] + n2 * r[2, 2]


@numba.njit(cache=True, nogil=True)
def _inverse_all(a, alpha, d, offset, mass, armature, com, inertia, gravity, q, qd, qdd, out):
    runs, n = q.shape
    rot = np.empty((n, 3, 3), dtype=out.dtype)
    pstar = np.empty((n, 3), dtype=out.dtype)
    force = np.empty((n, 3), dtype=out.dtype)
    moment = np.empty((n, 3), dtype=out.dtype)
    shared = a.shape[0] == 1
    for r in range(runs):
        k = 0 if shared else r
        _frames(a[k], alpha[k], d[k], offset[k], q[r], rot, pstar)
        _rnea(rot, pstar, mass[k], com[k], inertia[k], armature[k], gravity, qd[r], qdd[r],
              out[r], force, moment)  # fmt: skip


@numba.njit(cache=True, nogil=True)
def _forward_all(a, alpha, d, offset, mass, armature, com, inertia, gravity, q, qd, tau, out):
    runs, n = q.shape
    dtype = out.dtype
    rot = np.empty((n, 3, 3), dtype=dtype)
    pstar = np.empty((n, 3), dtype=dtype)
    force = np.empty((n, 3), dtype=dtype)
    moment = np.empty((n, 3), dtype=dtype)
    m = np.empty((n, n), dtype=dtype)
    h = np.empty(n, dtype=dtype)
    column = np.empty(n, dtype=dtype)
    still = np.zeros(n, dtype=dtype)
    shared = a.shape[0] == 1
    for r in range(runs):
        k = 0 if shared else r
        _frames(a[k], alpha[k], d[k], offset[k], q[r], rot, pstar)
        _rnea(rot, pstar, mass[k], com[k], inertia[k], armature[k], gravity, qd[r], still, h,
              force, moment)  # fmt: skip
        for c in range(n):  # M's columns: unit accelerations, at rest, without gravity
            _column(rot, pstar, mass[k], com[k], inertia[k], armature[k], c, column, force,
                    moment)  # fmt: skip
            for i in range(n):
                m[i, c] = column[i]
        # Cholesky M = L Lᵀ (no conjugation: analytic in a complex step), in place
        for j in range(n):
            s = m[j, j]
            for p in range(j):
                s -= m[j, p] * m[j, p]
            m[j, j] = np.sqrt(s)
            for i in range(j + 1, n):
                s = m[i, j]
                for p in range(j):
                    s -= m[i, p] * m[j, p]
                m[i, j] = s / m[j, j]
        x = out[r]
        for i in range(n):  # L y = τ − h
            s = tau[r, i] - h[i]
            for p in range(i):
                s -= m[i, p] * x[p]
            x[i] = s / m[i, i]
        for i in range(n - 1, -1, -1):  # Lᵀ x = y
            s = x[i]
            for p in range(i + 1, n):
                s -= m[p, i] * x[p]
            x[i] = s / m[i, i]


def _call(kernel: Any, p: SpatialParameters, q: np.ndarray, qd: np.ndarray, last: np.ndarray
          ) -> np.ndarray:  # fmt: skip
    if not isinstance(p, SpatialParameters):
        raise InvalidParameterError("p", p, "SpatialParameters (SpatialArm.parameters())")
    q, qd, last = np.asarray(q), np.asarray(qd), np.asarray(last)
    if not supports(p, q, qd, last) or q.shape[1] != p.n:
        raise InvalidParameterError(
            "joint arrays", f"shapes {q.shape}, {qd.shape}, {last.shape}",
            f"three arrays of shape (N, {p.n}) for parameters of one run or of N runs "
            "(crosslink.spatial takes any other shape)")  # fmt: skip
    dtype = np.result_type(q, qd, last, *(getattr(p, f) for f in _FIELDS), float)
    arrays = _packed(p, dtype)
    q, qd, last = (np.ascontiguousarray(x, dtype=dtype) for x in (q, qd, last))
    out = np.empty(q.shape, dtype=dtype)
    gravity = np.ascontiguousarray(p.gravity, dtype=float)
    runs = len(q)
    chunks = _chunks(runs)
    if len(chunks) == 1:
        kernel(*arrays, gravity, q, qd, last, out)
        return out

    def part(rows: slice) -> None:  # one thread's runs: views of every array's rows
        kernel(*(a if a.shape[0] == 1 else a[rows] for a in arrays), gravity, q[rows],
               qd[rows], last[rows], out[rows])  # fmt: skip

    list(_pool().map(part, chunks))  # the kernels release the GIL; every run is its own
    return out


#: The fewest runs worth a thread of their own.
MIN_RUNS_PER_THREAD = 1000


def _cores() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _chunks(runs: int) -> list[slice]:
    """The runs split into contiguous slices, one per thread: as many threads as cores,
    at least :data:`MIN_RUNS_PER_THREAD` runs each (one slice for a small batch).
    """  # noqa: D205
    k = max(1, min(_cores(), runs // MIN_RUNS_PER_THREAD))
    edges = np.linspace(0, runs, k + 1).astype(int)
    return [slice(int(a), int(b)) for a, b in itertools.pairwise(edges)]


@functools.cache
def _pool() -> concurrent.futures.ThreadPoolExecutor:
    """One pool of threads for the kernels' slices, made on first use (and anew in a forked
    child, whose copy of the parent's pool has no threads).
    """  # noqa: D205
    return concurrent.futures.ThreadPoolExecutor(max_workers=_cores(),
                                                 thread_name_prefix="crosslink-kernel")


os.register_at_fork(after_in_child=_pool.cache_clear)


def inverse_dynamics(p: SpatialParameters, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
                     ) -> np.ndarray:  # fmt: skip
    """τ [N·m], shape (N, n), of :func:`crosslink.spatial.inverse_dynamics` (with gravity)."""
    return _call(_inverse_all, p, q, qd, qdd)


def forward_dynamics(p: SpatialParameters, q: np.ndarray, qd: np.ndarray, tau: np.ndarray
                     ) -> np.ndarray:  # fmt: skip
    """q̈ [rad/s²], shape (N, n), of :func:`crosslink.spatial.forward_dynamics`."""
    return _call(_forward_all, p, q, qd, tau)
