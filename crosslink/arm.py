"""The one-link arm: pseudo-inertia matrix, joint inertia and gravity torque.

All quantities in SI: m, kg, s, rad, N·m.

One revolute joint with the DH row a = l, α = 0, d = 0, θ = θ1. Frame 1 sits at the
link's distal end on the section centroid; the link occupies -l <= x <= 0 and a point
payload m_p sits at the frame origin. The link mass is m = ρ A l. The pseudo-inertia
matrix of link and payload in frame 1 (paper Eq. 2-3) is::

    J = [[m l²/3,    0,          0,           -m l/2 ],
         [0,         ρ l ∫y²dA,  0,            0     ],
         [0,         0,          ρ l ∫z²dA,    0     ],
         [-m l/2,    0,          0,            m + m_p]]

(∫x dm = -m l/2 is not zero: frame 1 is at the far end of the link). The joint-space
inertia is M11 = Tr(U J Uᵀ) with U = ∂(⁰T₁)/∂θ1, which works out to
m l²/3 + ρ l ∫y²dA + m_p l², and with gravity g along -y0 (θ measured from the
horizontal in a vertical plane) the gravity torque is G1 = g l cos θ (m/2 + m_p), so
τ = M11 θ̈ + G1 (Eq. 4).

The functions take arrays as well as floats, one value per run of a study.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "MAX_LINK_LENGTH",
    "MIN_LINK_LENGTH",
    "dh_transform",
    "gravity_coefficient",
    "joint_inertia",
    "joint_inertia_from_pseudo_inertia",
    "pseudo_inertia",
]

#: Longest accepted link [m].
MAX_LINK_LENGTH = 100.0
#: Shortest accepted link [m] (as a section dimension, a micrometre): below it l⁴ in the
#: beam measures underflows to 0 (a fuzz test found l = 3e-257 m, a ZeroDivisionError).
MIN_LINK_LENGTH = 1e-6


def pseudo_inertia(
    area: float,
    i_y: float,
    i_z: float,
    link_length: float | complex,  # complex in a complex-step derivative (sensitivity)
    density: float,
    payload_mass: float,
) -> np.ndarray:
    """Pseudo-inertia matrix J of link and payload in frame 1 (Eq. 2-3).

    Parameters
    ----------
    area : float
        Section area A [m²].
    i_y, i_z : float
        ∫y² dA (in the plane of motion) and ∫z² dA (along the joint axis) [m⁴].
    link_length : float
        Link length l [m].
    density : float
        Density ρ [kg/m³].
    payload_mass : float
        Point payload m_p at the frame origin [kg].

    Returns
    -------
    numpy.ndarray
        The symmetric 4x4 matrix J [kg·m², kg·m, kg].
    """
    rho, l = density, link_length
    m = rho * area * l
    j = np.zeros((4, 4), dtype=np.result_type(area, i_y, i_z, l, rho, payload_mass, float))
    j[0, 0] = m * l**2 / 3
    j[1, 1] = rho * l * i_y
    j[2, 2] = rho * l * i_z
    j[0, 3] = j[3, 0] = -m * l / 2
    j[3, 3] = m + payload_mass
    return j


def dh_transform(theta: float, link_length: float) -> np.ndarray:
    """⁰T₁ for the DH row (a = l, α = 0, d = 0, θ) [m]."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array(
        [[c, -s, 0, link_length * c], [s, c, 0, link_length * s], [0, 0, 1, 0], [0, 0, 0, 1]]
    )


def joint_inertia_from_pseudo_inertia(j: np.ndarray, theta: float, link_length: float) -> float:
    """M11 = Tr(U J Uᵀ) with U = ∂(⁰T₁)/∂θ1 (the Lagrange-Euler form) [kg·m²]."""
    c, s = np.cos(theta), np.sin(theta)
    u = np.array(
        [[-s, -c, 0, -link_length * s], [c, -s, 0, link_length * c], [0, 0, 0, 0], [0, 0, 0, 0]]
    )
    return float(np.trace(u @ j @ u.T))


def joint_inertia(
    area: Any, i_y: Any, link_length: Any, density: float, payload_mass: float
) -> Any:
    """M11 = m l²/3 + ρ l ∫y²dA + m_p l² [kg·m²], with m = ρ A l."""
    l = link_length
    return density * l * (area * l**2 / 3 + i_y) + payload_mass * l**2


def gravity_coefficient(
    area: Any, link_length: Any, density: float, payload_mass: float, gravity: float
) -> Any:
    """G = g l (m/2 + m_p) [N·m], so that the gravity torque is G1 = G cos θ."""
    l = link_length
    return gravity * l * (density * area * l / 2 + payload_mass)
