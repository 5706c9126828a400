r"""Planar serial arms of one to three revolute links: M(q), C(q, q̇), G(q), tip and Jacobian.

All quantities in SI: m, kg, s, rad, N·m.

Each link i is a uniform beam of length :math:`l_i` along its own x axis, of section area
:math:`A_i` and in-plane second moment :math:`I_{y,i} = \int y^2 dA` (the paper's Eq. 2-3
term), density :math:`\rho_i`: mass :math:`m_i = \rho_i A_i l_i`, centre of mass at
:math:`l_i/2` on its axis and rotary inertia about it
:math:`I_{c,i} = m_i l_i^2/12 + \rho_i l_i I_{y,i}`. A point payload :math:`m_p` sits at
the last link's tip. Joint angles :math:`q_i` are relative (DH: a = l_i, α = 0, d = 0),
:math:`q_1` from the horizontal in a vertical plane with gravity g along −y.

The equations are Lagrange's, written in the absolute link angles
:math:`\varphi_j = q_1 + \dots + q_j` (:math:`\varphi = T q`, T lower-triangular ones),
where a planar chain's kinetic energy is :math:`\tfrac12 \dot\varphi^T D \dot\varphi` with

.. math::

    D_{jk} = \mu_{jk} \cos(\varphi_j - \varphi_k) + \delta_{jk} I_{c,j},\qquad
    \mu_{jk} = \sum_b m_b a_{bj} a_{bk},\qquad \nu_j = \sum_b m_b a_{bj},

summed over the bodies b (every link and the payload), :math:`a_{bj}` the lever of body b on
link j: :math:`l_j` for a link before b's own, the distance to b's centre of mass on its own
link (:math:`l_i/2`; :math:`l_n` for the payload), 0 beyond. :math:`\mu` and :math:`\nu` are
constant for a given arm, so every run of a study is a few numbers. Then

.. math::

    M(q) = T^T D T,\qquad
    C(q,\dot q)\dot q = T^T s,\ s_j = \sum_k \mu_{jk} \sin(\varphi_j - \varphi_k)\dot\varphi_k^2,
    \qquad G(q)_i = \sum_{j \ge i} g\,\nu_j \cos\varphi_j,

and :math:`\tau = M\ddot q + C\dot q + G`. :func:`coriolis_matrix` gives the Christoffel form
of C (the one for which :math:`\dot M - 2C` is skew). For one link this is
:func:`crosslink.arm.joint_inertia` and :func:`crosslink.arm.gravity_coefficient` (tested),
and for two and three links it agrees with the recursive Newton-Euler of
roboticstoolbox-python (``tests/validation``).

Every function takes batches: leading axes of the parameters (one arm per run) and of the
state broadcast together.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from typing import Any, cast

import numpy as np

from .arm import MAX_LINK_LENGTH, MIN_LINK_LENGTH
from .errors import InvalidParameterError, check_choice, check_number
from .materials import MAX_DENSITY, MIN_DENSITY, Material, material
from .sections import IN_PLANE_AXES, Section, in_plane_moments

__all__ = [
    "MAX_LINKS",
    "ArmParameters",
    "Link",
    "PlanarArm",
    "coriolis_matrix",
    "forward_dynamics",
    "gravity_torque",
    "inverse_dynamics",
    "jacobian",
    "kinetic_energy",
    "mass_matrix",
    "normalised_acceleration",
    "potential_energy",
    "tip_position",
    "velocity_torque",
]

#: Most links of a planar arm.
MAX_LINKS = 3


@dataclasses.dataclass(frozen=True)
class Link:
    """One link of a planar arm.

    Parameters
    ----------
    section : Section
        Its cross section (any family of :mod:`crosslink.sections`).
    length : float
        l [m], in (0, 100].
    material : str or Material
        A named material or a :class:`~crosslink.materials.Material` (default steel).
    density : float, optional
        ρ [kg/m³]; default the material's.
    in_plane_axis : {"height", "width"}
        Which section direction lies in the plane of motion.
    """

    section: Section
    length: float = 0.5
    material: str | Material = "steel"
    density: float | None = None
    in_plane_axis: str = "height"

    def __post_init__(self) -> None:
        if not isinstance(self.section, Section):
            raise InvalidParameterError("link.section", self.section, "a Section")
        object.__setattr__(self, "length", check_number(
            "link.length", self.length, low=MIN_LINK_LENGTH, low_open=False,
            high=MAX_LINK_LENGTH, unit="m"))  # fmt: skip
        mat = material(self.material)
        rho = mat.density if self.density is None else self.density
        object.__setattr__(self, "density", check_number(
            "link.density", rho, low=MIN_DENSITY, low_open=False, high=MAX_DENSITY,
            unit="kg/m³"))  # fmt: skip
        check_choice("link.in_plane_axis", self.in_plane_axis, IN_PLANE_AXES)

    @property
    def mass(self) -> float:
        """The link's mass m = ρ A l [kg]."""
        return float(cast(float, self.density) * self.section.area * self.length)

    @property
    def rotary_inertia(self) -> float:
        """I_c = m l²/12 + ρ l ∫y²dA, about its centre of mass and the joint axis [kg·m²]."""
        i_y, _ = in_plane_moments(self.section.properties, self.in_plane_axis)
        return float(
            self.mass * self.length**2 / 12 + cast(float, self.density) * self.length * i_y
        )


@dataclasses.dataclass(frozen=True)
class PlanarArm:
    """A planar serial arm of 1 to :data:`MAX_LINKS` revolute links, a payload at its tip.

    Parameters
    ----------
    links : sequence of Link
        From the base to the tip.
    payload_mass : float
        m_p at the last link's tip [kg], >= 0.
    gravity : float
        g along −y of the plane [m/s²], >= 0 (0: a horizontal plane).
    """

    links: tuple[Link, ...]
    payload_mass: float = 0.0
    gravity: float = 9.81

    def __post_init__(self) -> None:
        links = tuple(self.links) if isinstance(self.links, Sequence) else self.links
        if not isinstance(links, tuple) or not 1 <= len(links) <= MAX_LINKS:
            raise InvalidParameterError("arm.links", self.links,
                                        f"1 to {MAX_LINKS} Link objects")  # fmt: skip
        for k, link in enumerate(links, start=1):
            if not isinstance(link, Link):
                raise InvalidParameterError(f"arm.links[{k}]", link, "a Link")
        object.__setattr__(self, "links", links)
        for name in ("payload_mass", "gravity"):
            unit = "kg" if name == "payload_mass" else "m/s²"
            value = check_number(f"arm.{name}", getattr(self, name), low=0.0, low_open=False,
                                 high=1e4, unit=unit)  # fmt: skip
            object.__setattr__(self, name, value)

    @property
    def n(self) -> int:
        """Number of links (and joints)."""
        return len(self.links)

    def parameters(self) -> ArmParameters:
        """The arm's dynamic parameters (:class:`ArmParameters`)."""
        return ArmParameters.of(
            [link.mass for link in self.links],
            [link.length for link in self.links],
            [link.rotary_inertia for link in self.links],
            self.payload_mass,
            self.gravity,
        )


@dataclasses.dataclass(frozen=True)
class ArmParameters:
    """What the dynamics need of an arm, batched: one arm per leading index.

    Attributes
    ----------
    mu : numpy.ndarray, shape (..., n, n)
        μ_jk = Σ_b m_b a_bj a_bk [kg·m²].
    nu : numpy.ndarray, shape (..., n)
        ν_j = Σ_b m_b a_bj [kg·m].
    inertia : numpy.ndarray, shape (..., n)
        I_c,j of each link about its centre of mass [kg·m²].
    lengths : numpy.ndarray, shape (..., n)
        l_j [m].
    gravity : float
        g [m/s²].
    """

    mu: np.ndarray
    nu: np.ndarray
    inertia: np.ndarray
    lengths: np.ndarray
    gravity: float

    @classmethod
    def of(
        cls, masses: Any, lengths: Any, inertias: Any, payload_mass: Any, gravity: float
    ) -> ArmParameters:
        """From each link's mass [kg], length [m] and I_c [kg·m²] (last axis: the links).

        Leading axes (runs) broadcast; ``payload_mass`` [kg] broadcasts against them.
        """
        m, l, i_c = _arr(masses), _arr(lengths), _arr(inertias)
        m, l, i_c = np.broadcast_arrays(m, l, i_c)
        n = m.shape[-1]
        m_p = np.asarray(payload_mass, dtype=float)[..., None]
        # a[..., b, j]: the lever of body b (links 0..n-1, then the payload) on link j.
        j = np.arange(n)
        before = (j[None, :] < j[:, None]).astype(float)  # link j before body b's link
        own = np.eye(n)
        a_links = before * l[..., None, :] + own * (l / 2)[..., None, :]
        a_payload = l[..., None, :]
        mu = np.einsum("...b,...bj,...bk->...jk", m, a_links, a_links) + (
            m_p[..., None] * a_payload * np.swapaxes(a_payload, -1, -2)
        )
        nu = np.einsum("...b,...bj->...j", m, a_links) + m_p * l
        return cls(mu=mu, nu=nu, inertia=i_c, lengths=l, gravity=float(gravity))

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.lengths.shape[-1])

    @functools.cached_property
    def components(self) -> tuple[list[list[np.ndarray]], list[np.ndarray], list[np.ndarray]]:
        """μ_jk, ν_j and I_c,j as contiguous arrays over the runs (for the hot path)."""
        n = self.n
        mu = [[np.array(self.mu[..., j, k]) for k in range(n)] for j in range(n)]
        return (mu, [np.array(self.nu[..., j]) for j in range(n)],
                [np.array(self.inertia[..., j]) for j in range(n)])  # fmt: skip


def _arr(x: Any) -> np.ndarray:
    """``x`` as a float array, or a complex one (complex steps pass through the dynamics)."""
    a = np.asarray(x)
    return a if a.dtype.kind in "fc" else a.astype(float)


def _absolute(q: Any) -> np.ndarray:
    """φ = T q, the absolute link angles [rad]."""
    return np.cumsum(_arr(q), axis=-1)


def _reverse_cumsum(x: np.ndarray) -> np.ndarray:
    """Tᵀ x: (Tᵀ x)_i = Σ_{j ≥ i} x_j."""
    return np.flip(np.cumsum(np.flip(x, axis=-1), axis=-1), axis=-1)


def _pairs(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """cos(φ_j − φ_k) and sin(φ_j − φ_k), shape (..., n, n), from one cos and sin per link."""
    c, s = np.cos(phi), np.sin(phi)
    cj, sj, ck, sk = c[..., :, None], s[..., :, None], c[..., None, :], s[..., None, :]
    return cj * ck + sj * sk, sj * ck - cj * sk


def _t_matrix(n: int) -> np.ndarray:
    return np.tril(np.ones((n, n)))


def _mass_from(p: ArmParameters, cos_d: np.ndarray) -> np.ndarray:
    d = p.mu * cos_d + np.eye(p.n) * p.inertia[..., None, :]
    # Tᵀ D T: sums over j ≥ a and k ≥ b, i.e. reverse cumulative sums along both axes.
    return _reverse_cumsum(np.swapaxes(_reverse_cumsum(np.swapaxes(d, -1, -2)), -1, -2))


def mass_matrix(p: ArmParameters, q: Any) -> np.ndarray:
    """M(q) = Tᵀ D(φ) T [kg·m²], shape (..., n, n)."""
    return _mass_from(p, _pairs(_absolute(q))[0])


def _velocity_from(p: ArmParameters, sin_d: np.ndarray, qd: Any) -> np.ndarray:
    phid = _absolute(qd)
    return _reverse_cumsum(np.sum(p.mu * sin_d * (phid**2)[..., None, :], axis=-1))


def velocity_torque(p: ArmParameters, q: Any, qd: Any) -> np.ndarray:
    """C(q, q̇) q̇, the Coriolis and centrifugal torques [N·m], shape (..., n)."""
    return _velocity_from(p, _pairs(_absolute(q))[1], qd)


def _solve(m: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Solve m x = b for a batch of symmetric 1×1, 2×2 or 3×3 systems (Cramer's rule)."""
    n = m.shape[-1]
    if n == 1:
        return b / m[..., 0]
    if n == 2:
        a, c, d = m[..., 0, 0], m[..., 0, 1], m[..., 1, 1]
        det = a * d - c * c
        return (
            np.stack([d * b[..., 0] - c * b[..., 1], a * b[..., 1] - c * b[..., 0]], -1)
            / (det[..., None])
        )
    if n == 3:
        cof = np.stack([np.cross(m[..., 1, :], m[..., 2, :]), np.cross(m[..., 2, :], m[..., 0, :]),
                        np.cross(m[..., 0, :], m[..., 1, :])], -2)  # fmt: skip
        det = np.sum(m[..., 0, :] * cof[..., 0, :], axis=-1)
        return np.einsum("...ij,...j->...i", cof, b) / det[..., None]
    return np.linalg.solve(m, b[..., None])[..., 0]  # pragma: no cover - n <= 3


def coriolis_matrix(p: ArmParameters, q: Any, qd: Any) -> np.ndarray:
    r"""C(q, q̇) in its Christoffel form [kg·m²/s], shape (..., n, n).

    :math:`C_{kj} = \sum_i \Gamma_{kij}\dot q_i`, :math:`\Gamma_{kij} = \tfrac12(\partial_i
    M_{kj} + \partial_j M_{ki} - \partial_k M_{ij})`, so that :math:`\dot M - 2C` is skew
    and :math:`C\dot q` is :func:`velocity_torque`.
    """
    n = p.n
    t = _t_matrix(n)
    phi = _absolute(q)
    diff = phi[..., :, None] - phi[..., None, :]
    sin = p.mu * np.sin(diff)  # (..., j, k)
    eye = np.eye(n)
    # ∂D_jk/∂φ_i = −μ_jk sin(φ_j − φ_k) (δ_ij − δ_ik)
    dd = -sin[..., None, :, :] * (eye[:, :, None] - eye[:, None, :])  # (..., i, j, k)
    # ∂M/∂q_m = Tᵀ (Σ_i ∂D/∂φ_i T_im) T
    dd_q = np.einsum("...ijk,im->...mjk", dd, t)
    dm = t.T @ dd_q @ t  # (..., m, a, b): ∂M_ab/∂q_m
    # Γ_kij = ½ (∂_i M_kj + ∂_j M_ki − ∂_k M_ij), with dm[m, a, b] = ∂_m M_ab:
    d_i_mkj = np.einsum("...ikj->...kij", dm)
    d_j_mki = np.einsum("...jki->...kij", dm)
    d_k_mij = dm
    gamma = 0.5 * (d_i_mkj + d_j_mki - d_k_mij)
    return np.einsum("...kij,...i->...kj", gamma, np.asarray(qd, dtype=float))


def gravity_torque(p: ArmParameters, q: Any) -> np.ndarray:
    """G(q) [N·m], shape (..., n): G_i = Σ_{j ≥ i} g ν_j cos φ_j."""
    return _reverse_cumsum(p.gravity * p.nu * np.cos(_absolute(q)))


def inverse_dynamics(p: ArmParameters, q: Any, qd: Any, qdd: Any) -> np.ndarray:
    """τ = M q̈ + C q̇ + G [N·m], shape (..., n)."""
    m, h = _joint_terms(p, _arr(q), _arr(qd), p.gravity)
    qdd = _arr(qdd)
    return _stack([sum(m[a][b] * qdd[..., b] for b in range(p.n)) - h[a] for a in range(p.n)])


def forward_dynamics(p: ArmParameters, q: Any, qd: Any, tau: Any) -> np.ndarray:
    """q̈ = M⁻¹ (τ − C q̇ − G) [rad/s²], shape (..., n) (one solve per run)."""
    phi = _absolute(q)
    cos_d, sin_d = _pairs(phi)
    rhs = (np.asarray(tau, dtype=float) - _velocity_from(p, sin_d, qd)
           - _reverse_cumsum(p.gravity * p.nu * np.cos(phi)))  # fmt: skip
    m = _mass_from(p, cos_d)
    shape = np.broadcast_shapes(m.shape[:-2], rhs.shape[:-1])
    return _solve(np.broadcast_to(m, (*shape, p.n, p.n)), np.broadcast_to(rhs, (*shape, p.n)))


def _joint_terms(
    p: ArmParameters, q: np.ndarray, qd: np.ndarray, gravity: float
) -> tuple[list[list[Any]], list[Any]]:
    """M(q) and h = −(C q̇ + G) entry by entry, on contiguous arrays over the runs.

    ``gravity`` scales G (T² g in normalised time). A study evaluates this hundreds of times
    on thousands of runs, where (runs, n, n) arrays with n ≤ 3 spend their time striding.
    """
    n = p.n
    mu, nu, inertia = p.components
    phi, w = [q[..., 0]], [qd[..., 0]]
    for j in range(1, n):
        phi.append(phi[-1] + q[..., j])
        w.append(w[-1] + qd[..., j])
    c, s = [np.cos(x) for x in phi], [np.sin(x) for x in phi]
    d: list[list[Any]] = [
        [mu[j][j] + inertia[j] if j == k else None for k in range(n)] for j in range(n)
    ]
    # f_j, the generalised force on φ_j: −Σ_k μ_jk sin(φ_j − φ_k) φ̇_k² − g ν_j cos φ_j
    f = [-gravity * nu[j] * c[j] for j in range(n)]
    for j in range(n):
        for k in range(j + 1, n):
            cd = c[j] * c[k] + s[j] * s[k]
            sd = s[j] * c[k] - c[j] * s[k]  # sin(φ_j − φ_k)
            d[j][k] = d[k][j] = mu[j][k] * cd
            f[j] = f[j] - mu[j][k] * sd * w[k] ** 2
            f[k] = f[k] + mu[j][k] * sd * w[j] ** 2
    # joint space: M = Tᵀ D T (sums over j ≥ a, k ≥ b), h = Tᵀ f
    row = [[sum(d[j][k] for k in range(b, n)) for b in range(n)] for j in range(n)]
    m = [[sum(row[j][b] for j in range(a, n)) for b in range(n)] for a in range(n)]
    return m, [sum(f[j] for j in range(a, n)) for a in range(n)]


def _solve_entries(m: list[list[Any]], b: list[Any]) -> list[Any]:
    """Solve M x = b, M symmetric 1×1, 2×2 or 3×3 given entry by entry (Cramer's rule)."""
    if len(b) == 1:
        return [b[0] / m[0][0]]
    if len(b) == 2:
        det = m[0][0] * m[1][1] - m[0][1] ** 2
        return [(m[1][1] * b[0] - m[0][1] * b[1]) / det, (m[0][0] * b[1] - m[0][1] * b[0]) / det]
    c00 = m[1][1] * m[2][2] - m[1][2] ** 2
    c01 = m[0][2] * m[1][2] - m[0][1] * m[2][2]
    c02 = m[0][1] * m[1][2] - m[0][2] * m[1][1]
    c11 = m[0][0] * m[2][2] - m[0][2] ** 2
    c12 = m[0][1] * m[0][2] - m[0][0] * m[1][2]
    c22 = m[0][0] * m[1][1] - m[0][1] ** 2
    det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02
    return [(c00 * b[0] + c01 * b[1] + c02 * b[2]) / det,
            (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det,
            (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det]  # fmt: skip


def _stack(entries: list[Any]) -> np.ndarray:
    return np.stack(np.broadcast_arrays(*entries), axis=-1)


def normalised_acceleration(
    p: ArmParameters, q: Any, dq: Any, tau: Any, motion_time: float
) -> np.ndarray:
    """d²q/ds² in normalised time s = t/T [rad], shape (..., n).

    ``dq`` is dq/ds; the equations become q'' = M⁻¹(T²(τ − G) − C(q, q')q') (a test checks
    that q'' = T² q̈ of :func:`forward_dynamics`).
    """
    t2 = motion_time**2
    tau = _arr(tau)
    m, h = _joint_terms(p, _arr(q), _arr(dq), t2 * p.gravity)
    return _stack(_solve_entries(m, [h[a] + t2 * tau[..., a] for a in range(p.n)]))


def kinetic_energy(p: ArmParameters, q: Any, qd: Any) -> np.ndarray:
    """½ q̇ᵀ M q̇ [J]."""
    qd = np.asarray(qd, dtype=float)
    return 0.5 * np.einsum("...j,...jk,...k->...", qd, mass_matrix(p, q), qd)


def potential_energy(p: ArmParameters, q: Any) -> np.ndarray:
    """The potential energy g Σ_j ν_j sin φ_j [J] (zero with every link horizontal)."""
    return p.gravity * np.sum(p.nu * np.sin(_absolute(q)), axis=-1)


def tip_position(lengths: Any, q: Any) -> np.ndarray:
    """The tip (x, y) [m], shape (..., 2)."""
    phi = _absolute(q)
    l = _arr(lengths)
    return np.stack([np.sum(l * np.cos(phi), axis=-1), np.sum(l * np.sin(phi), axis=-1)], -1)


def jacobian(lengths: Any, q: Any) -> np.ndarray:
    """∂(tip)/∂q [m/rad], shape (..., 2, n)."""
    phi = _absolute(q)
    l = _arr(lengths)
    return np.stack([_reverse_cumsum(-l * np.sin(phi)), _reverse_cumsum(l * np.cos(phi))], -2)
