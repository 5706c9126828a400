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
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import InvalidParameterError, check_choice, check_number
from .materials import Material, material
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
    "potential_energy",
    "tip_position",
    "velocity_torque",
]

#: Most links of a planar arm.
MAX_LINKS = 3
#: Longest accepted link [m].
MAX_LINK_LENGTH = 100.0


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
            "link.length", self.length, low=0.0, high=MAX_LINK_LENGTH, unit="m"))  # fmt: skip
        mat = material(self.material)
        rho = mat.density if self.density is None else self.density
        object.__setattr__(self, "density", check_number("link.density", rho, low=0.0,
                                                         unit="kg/m³"))  # fmt: skip
        check_choice("link.in_plane_axis", self.in_plane_axis, IN_PLANE_AXES)

    @property
    def mass(self) -> float:
        """The link's mass m = ρ A l [kg]."""
        return float(self.density * self.section.area * self.length)

    @property
    def rotary_inertia(self) -> float:
        """I_c = m l²/12 + ρ l ∫y²dA, about its centre of mass and the joint axis [kg·m²]."""
        i_y, _ = in_plane_moments(self.section.properties, self.in_plane_axis)
        return float(self.mass * self.length**2 / 12 + self.density * self.length * i_y)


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
        m = np.asarray(masses, dtype=float)
        l = np.asarray(lengths, dtype=float)
        i_c = np.asarray(inertias, dtype=float)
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


def _absolute(q: Any) -> np.ndarray:
    """φ = T q, the absolute link angles [rad]."""
    return np.cumsum(np.asarray(q, dtype=float), axis=-1)


def _reverse_cumsum(x: np.ndarray) -> np.ndarray:
    """Tᵀ x: (Tᵀ x)_i = Σ_{j ≥ i} x_j."""
    return np.flip(np.cumsum(np.flip(x, axis=-1), axis=-1), axis=-1)


def _d_matrix(p: ArmParameters, phi: np.ndarray) -> np.ndarray:
    diff = phi[..., :, None] - phi[..., None, :]
    return p.mu * np.cos(diff) + np.eye(p.n) * p.inertia[..., None, :]


def _t_matrix(n: int) -> np.ndarray:
    return np.tril(np.ones((n, n)))


def mass_matrix(p: ArmParameters, q: Any) -> np.ndarray:
    """M(q) = Tᵀ D(φ) T [kg·m²], shape (..., n, n)."""
    t = _t_matrix(p.n)
    return t.T @ _d_matrix(p, _absolute(q)) @ t


def velocity_torque(p: ArmParameters, q: Any, qd: Any) -> np.ndarray:
    """C(q, q̇) q̇, the Coriolis and centrifugal torques [N·m], shape (..., n)."""
    phi, phid = _absolute(q), _absolute(qd)
    diff = phi[..., :, None] - phi[..., None, :]
    s = np.einsum("...jk,...k->...j", p.mu * np.sin(diff), phid**2)
    return _reverse_cumsum(s)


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
    m = mass_matrix(p, q)
    return (np.einsum("...jk,...k->...j", m, np.asarray(qdd, dtype=float))
            + velocity_torque(p, q, qd) + gravity_torque(p, q))  # fmt: skip


def forward_dynamics(p: ArmParameters, q: Any, qd: Any, tau: Any) -> np.ndarray:
    """q̈ = M⁻¹ (τ − C q̇ − G) [rad/s²], shape (..., n) (one solve per run)."""
    rhs = np.asarray(tau, dtype=float) - velocity_torque(p, q, qd) - gravity_torque(p, q)
    m = mass_matrix(p, q)
    m, rhs = np.broadcast_arrays(m, rhs[..., None])
    return np.linalg.solve(m, rhs)[..., 0]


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
    l = np.asarray(lengths, dtype=float)
    return np.stack([np.sum(l * np.cos(phi), axis=-1), np.sum(l * np.sin(phi), axis=-1)], -1)


def jacobian(lengths: Any, q: Any) -> np.ndarray:
    """∂(tip)/∂q [m/rad], shape (..., 2, n)."""
    phi = _absolute(q)
    l = np.asarray(lengths, dtype=float)
    return np.stack([_reverse_cumsum(-l * np.sin(phi)), _reverse_cumsum(l * np.cos(phi))], -2)
