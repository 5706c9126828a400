r"""The link as an elastic beam: stiffness, deflection, root moment, stress and frequency.

All quantities in SI: m, kg, s, N, N·m, Pa, Hz.

The model: an Euler--Bernoulli cantilever of length :math:`l`, clamped at the joint, of
uniform section (area :math:`A`, in-plane second moment :math:`I`) and material
(:math:`\rho`, :math:`E`, yield strength), with a point payload :math:`m_p` at the tip,
bending in the plane of motion; the link rotates rigidly along the planned quintic and the
loads on it are those of that rigid motion. Ignored, and stated: shear deformation and the
sections' rotary inertia in the vibration (Timoshenko effects; small for a slender link),
axial (centrifugal) stiffening, the payload's own rotary inertia, and the coupling of the
deflection back into the motion.

* Bending stiffness :math:`EI`, with :math:`I` the section's second moment in the plane of
  motion (``in_plane_axis``). A section with a product of inertia :math:`I_{yz}` (an
  angle), free to deflect out of the plane, bends in the plane as if
  :math:`I = (I_y I_z - I_{yz}^2)/I_z`.
* Static tip deflection at the pose :math:`\theta` (from the horizontal):
  :math:`\delta = \cos\theta\,\big(m_p g l^3/(3EI) + \rho A g l^4/(8EI)\big)`;
  the worst pose on the move from 0 to :math:`\theta_f` is the horizontal start.
* Root bending moment over the motion, from the distributed inertial and gravity loads of
  the rigid motion (integrated along the link, with the section's distributed rotary
  inertia :math:`\rho I_y\ddot\theta`), which equals at every instant the joint torque of
  inverse dynamics (a test checks it); its peak, the peak bending stress
  :math:`M c / I` (:math:`c` the extreme fibre; for the angle, whose neutral axis inclines,
  an estimate) and the safety factor yield / stress.
* First natural frequency with the tip mass: the first root :math:`\lambda` of
  :math:`1 + \cos\lambda\cosh\lambda + \mu\lambda(\cos\lambda\sinh\lambda
  - \sin\lambda\cosh\lambda) = 0`, :math:`\mu = m_p/(\rho A l)`, and
  :math:`f_1 = \lambda^2 \sqrt{EI/(\rho A l^4)}/(2\pi)` (Blevins, *Formulas for Natural
  Frequency and Mode Shape*, table 8-8; :math:`\lambda = 1.8751` without tip mass, and
  :math:`f_1 \to \sqrt{3EI/(m_p l^3)}/(2\pi)` for a heavy one).
  :math:`I` here is that of the lowest bending mode the in-plane motion excites: a section
  symmetric about the plane of motion (:math:`I_{yz} = 0`) vibrates in the plane with
  :math:`I_y`, uncoupled from its out-of-plane mode; an unsymmetric one (an angle) vibrates
  in its principal directions, each with an in-plane component, so the in-plane motion
  excites the weaker, :math:`I_{min} = (I_y + I_z)/2 - \sqrt{((I_y - I_z)/2)^2 + I_{yz}^2}`
  (:func:`vibration_moment`).
* Its ratio to the motion's frequency content, :math:`f_1 T` (natural periods per motion
  time). crosslink's stated criterion: the rigid-link (quasi-static) reading of the
  deflection is sound for :math:`f_1 T \ge 10`; below that the move excites the link's
  vibration and a flexible-link model is needed.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .arm import gravity_coefficient, joint_inertia
from .case import Case
from .errors import InvalidParameterError, check_number
from .materials import Material, material
from .roots import brentq
from .sections import IN_PLANE_AXES, Section, in_plane_moments

__all__ = [
    "QUASI_STATIC_RATIO",
    "UNCOUPLED",
    "BeamMeasures",
    "beam_measures",
    "bending_stiffness",
    "deflection_curve",
    "first_frequency",
    "gravity_sag",
    "measures_on_grid",
    "peak_of",
    "root_moment",
    "tip_deflection",
    "vibration_moment",
]

#: f₁ T at or above which the rigid-link (quasi-static) reading is taken as sound [–].
QUASI_STATIC_RATIO = 10.0
#: The first root of 1 + cos λ cosh λ = 0 (a cantilever without tip mass).
LAMBDA_1 = 1.8751040687119611


def _moments(section: Section, in_plane_axis: str) -> tuple[float, float, float]:
    """(I in plane, I out of plane, product) [m⁴]."""
    if not isinstance(section, Section):
        raise InvalidParameterError("section", section, "a Section")
    i_in, i_out = in_plane_moments(section.properties, in_plane_axis)
    return float(i_in), float(i_out), section.product_moment


def bending_stiffness(section: Section, modulus: float, in_plane_axis: str = "height") -> float:
    """E I of bending in the plane of motion [N·m²] (see the module's note on I_yz).

    Parameters
    ----------
    section : Section
    modulus : float
        Young's modulus E [Pa].
    in_plane_axis : {"height", "width"}
    """
    modulus = check_number("youngs_modulus", modulus, low=0.0, unit="Pa")
    i_in, i_out, i_yz = _moments(section, in_plane_axis)
    return modulus * (i_in * i_out - i_yz**2) / i_out


def tip_deflection(
    stiffness: float, length: float, line_mass: float, tip_mass: float, gravity: float,
    angle: float = 0.0,
) -> float:  # fmt: skip
    """Static tip deflection under the link's weight and the payload at ``angle`` [m].

    Parameters
    ----------
    stiffness : float
        EI [N·m²].
    length : float
        l [m].
    line_mass : float
        ρ A [kg/m].
    tip_mass : float
        m_p [kg].
    gravity : float
        g [m/s²].
    angle : float
        θ from the horizontal [rad]; the transverse part of gravity is g cos θ.
    """
    l = length
    return math.cos(angle) * gravity * (tip_mass * l**3 / 3 + line_mass * l**4 / 8) / stiffness


def deflection_curve(
    stiffness: float, length: float, line_mass: float, tip_mass: float, gravity: float,
    angle: float = 0.0, points: int = 101,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    r"""The static deflection along the link under its weight and the payload [m].

    The cantilever's elastic line,
    :math:`w(x) = \cos\theta\, g\,\big(m_p x^2 (3l - x)/6
    + \rho A\, x^2 (6l^2 - 4lx + x^2)/24\big)/EI`, whose end :math:`w(l)` is
    :func:`tip_deflection`.

    Parameters
    ----------
    stiffness, length, line_mass, tip_mass, gravity, angle
        As for :func:`tip_deflection` [N·m², m, kg/m, kg, m/s², rad].
    points : int
        Number of stations from the joint (x = 0) to the tip (x = l), at least 2.

    Returns
    -------
    (x, w) : tuple of arrays
        Stations along the link [m] and the deflection there, transverse to it [m].
    """
    if isinstance(points, bool) or not isinstance(points, int) or points < 2:
        raise InvalidParameterError("points", points, "a whole number >= 2")
    l = length
    x = np.linspace(0.0, l, points)
    w = tip_mass * x**2 * (3 * l - x) / 6 + line_mass * x**2 * (6 * l**2 - 4 * l * x + x**2) / 24
    return x, math.cos(angle) * gravity * w / stiffness


def gravity_sag(
    section: Section, dimensions: Any, length: Any, density: float, modulus: Any,
    payload_mass: float, gravity: float, in_plane_axis: str = "height",
) -> Any:  # fmt: skip
    """Tip deflection of links held horizontal under their weight and the payload [m].

    Vectorised over runs: ``dimensions`` holds the section's dimensions (one row per
    dimension, one column per run), ``length`` each run's l and ``modulus`` each run's E
    or one for all. At a pose θ the tip moves by this times cos θ, perpendicular to the
    link, towards the ground (the quasi-static deflection at the end of a rest-to-rest
    move, where only gravity loads the link).
    """
    props = section.formula(*dimensions)
    i_in, i_out = in_plane_moments(props, in_plane_axis)
    i_hw = section.offsets(*dimensions)[1]
    stiffness = modulus * (i_in * i_out - i_hw**2) / i_out
    l = length
    return gravity * (payload_mass * l**3 / 3 + density * props[0] * l**4 / 8) / stiffness


#: A product moment whose size is below this share of √(I_y I_z) counts as no coupling
#: (the rounding of a symmetric section's) [–].
UNCOUPLED = 1e-9


def vibration_moment(i_in: float, i_out: float, i_yz: float) -> float:
    """The second moment of the lowest bending mode the in-plane motion excites [m⁴].

    ``i_in`` and ``i_out`` are ∫y² dA and ∫z² dA (in and out of the plane of motion) and
    ``i_yz`` the product moment [m⁴]. Uncoupled (:data:`UNCOUPLED`): the in-plane moment;
    coupled: the smaller principal moment (module docstring).
    """
    if abs(i_yz) <= UNCOUPLED * math.sqrt(i_in * i_out):
        return float(i_in)
    mean, half = (i_in + i_out) / 2, (i_in - i_out) / 2
    return float(mean - math.hypot(half, i_yz))


def first_frequency(stiffness: float, line_mass: float, length: float, tip_mass: float) -> float:
    """First natural frequency of the cantilever with a tip mass [Hz].

    The first root of the frequency equation (module docstring), by Brent's method on
    (0, 1.8751]: the tip mass only lowers it.
    """
    mu = tip_mass / (line_mass * length)

    def equation(lam: float) -> float:
        c, ch, s, sh = math.cos(lam), math.cosh(lam), math.sin(lam), math.sinh(lam)
        return 1 + c * ch + mu * lam * (c * sh - s * ch)

    lam = LAMBDA_1 if mu == 0 else brentq(equation, 1e-9, LAMBDA_1 + 1e-12, xtol=1e-15,
                                           rtol=1e-15)  # fmt: skip
    return lam**2 * math.sqrt(stiffness / (line_mass * length**4)) / (2 * math.pi)


def root_moment(
    section: Section, case: Case, length: float, density: float, times: Any,
    in_plane_axis: str = "height",
) -> np.ndarray:  # fmt: skip
    """Bending moment at the root over the motion [N·m], from the loads along the link.

    At each instant the link carries, per unit length at distance x from the joint, the
    transverse inertial and gravity load ρA (x θ̈ + g cos θ) and the distributed moment
    ρ I_y θ̈ of its sections' rotation; the payload adds m_p (l θ̈ + g cos θ) at the tip.
    The moment about the root is their integral along the link (Gauss-Legendre, exact for
    these polynomial loads).
    """
    props = section.properties
    i_y, _ = in_plane_moments(props, in_plane_axis)
    traj = case.trajectory
    t = np.asarray(times, dtype=float)
    acc, cos = traj.acceleration(t), np.cos(traj.position(t))
    x, w = np.polynomial.legendre.leggauss(4)
    x, w = (x + 1) * length / 2, w * length / 2  # nodes and weights on [0, l]
    g = case.gravity
    line = density * props.area
    distributed = sum(wk * line * (xk * acc + g * cos) * xk for xk, wk in zip(x, w, strict=True))
    rotary = density * i_y * length * acc
    payload = case.payload_mass * (length * acc + g * cos) * length
    return distributed + rotary + payload


#: Points of the grid on which the peak root moment is sought (then refined).
PEAK_GRID = 1025


def motion_grid(case: Case) -> tuple[np.ndarray, np.ndarray]:
    """(θ̈, cos θ) of the case's motion on :data:`PEAK_GRID` points (shared by sections)."""
    traj = case.trajectory
    t = np.linspace(0.0, traj.motion_time, PEAK_GRID)
    return traj.acceleration(t), np.cos(traj.position(t))


def _peak_moment(grid: tuple[np.ndarray, np.ndarray], inertia: float, gravity: float) -> float:
    """The peak of |M11 θ̈ + G cos θ| over the motion [N·m].

    On the grid of :func:`motion_grid`, refined by the parabola through the largest value
    and its neighbours: within about 1e-9 of the true peak (checked against a grid of
    200,000 points), ample for a stress and far cheaper than a bounded search.
    """
    acc, cos = grid
    return peak_of(np.abs(inertia * acc + gravity * cos))


def peak_of(m: np.ndarray) -> float:
    """The peak of a smooth non-negative function sampled on an even grid.

    The largest sample, refined by the parabola through it and its neighbours (within
    about 1e-9 of the true peak of a root moment on :data:`PEAK_GRID` points).
    """
    k = int(np.argmax(m))
    if k in (0, len(m) - 1):
        return float(m[k])
    a, b, c = m[k - 1], m[k], m[k + 1]
    curvature = a - 2 * b + c
    return float(b - (a - c) ** 2 / (8 * curvature)) if curvature < 0 else float(b)


@dataclasses.dataclass(frozen=True)
class BeamMeasures:
    """What the section does as a beam, for one case.

    Attributes
    ----------
    mass : float
        The link's mass ρ A l [kg].
    bending_stiffness : float
        EI [N·m²].
    static_deflection : float
        Tip deflection under gravity and the payload at the final angle [m].
    worst_static_deflection : float
        The same at the worst pose of the move (the horizontal start) [m].
    peak_root_moment : float
        Peak over the motion of the root bending moment [N·m].
    peak_stress : float
        Peak bending stress at the root, M c / I [Pa].
    safety_factor : float
        Yield strength / peak stress [–] (inf without load).
    first_frequency : float
        First natural frequency with the payload [Hz], of the lowest bending mode the
        in-plane motion excites (:func:`vibration_moment`).
    frequency_ratio : float
        f₁ T, natural periods per motion time [–] (quasi-static if ≥ 10).
    """

    mass: float
    bending_stiffness: float
    static_deflection: float
    worst_static_deflection: float
    peak_root_moment: float
    peak_stress: float
    safety_factor: float
    first_frequency: float
    frequency_ratio: float

    @property
    def quasi_static(self) -> bool:
        """Whether f₁ T ≥ :data:`QUASI_STATIC_RATIO` (the rigid-link reading holds)."""
        return self.frequency_ratio >= QUASI_STATIC_RATIO


def beam_measures(
    section: Section,
    case: Case,
    length: float = 0.5,
    link_material: str | Material = "steel",
    density: float | None = None,
    in_plane_axis: str = "height",
) -> BeamMeasures:
    """The beam measures of one section in one case.

    Parameters
    ----------
    section : Section
    case : Case
    length : float
        Link length l [m] (default 0.5, crosslink's default).
    link_material : str or Material
        A name of :data:`crosslink.materials.NAMED_MATERIALS` or a :class:`Material`
        (default steel); gives E and the yield strength.
    density : float, optional
        ρ [kg/m³]; default the material's. A study passes its own density, so that the
        beam and the rigid-body dynamics weigh the same link.
    in_plane_axis : {"height", "width"}

    Returns
    -------
    BeamMeasures
    """
    if not isinstance(case, Case):
        raise InvalidParameterError("case", case, "a Case")
    if not isinstance(section, Section):
        raise InvalidParameterError("section", section, "a Section")
    mat = material(link_material)
    length = check_number("link_length", length, low=0.0, high=100.0, unit="m")
    rho = mat.density if density is None else check_number("density", density, low=0.0,
                                                           unit="kg/m³")  # fmt: skip
    if in_plane_axis not in IN_PLANE_AXES:
        raise InvalidParameterError("in_plane_axis", in_plane_axis, " or ".join(IN_PLANE_AXES))
    return measures_on_grid(section, case, motion_grid(case), length, rho, mat, in_plane_axis)


def measures_on_grid(
    section: Section, case: Case, grid: tuple[np.ndarray, np.ndarray], length: float,
    rho: float, mat: Material, in_plane_axis: str,
) -> BeamMeasures:  # fmt: skip
    """:func:`beam_measures` on validated arguments and a precomputed motion grid."""
    props = section.properties
    i_in, i_out = in_plane_moments(
        (props.area, props.centroid, props.second_moment_height, props.second_moment_width),
        in_plane_axis,
    )
    i_yz = section.product_moment
    ei = mat.youngs_modulus * (i_in * i_out - i_yz**2) / i_out
    line = rho * props.area
    g, m_p = case.gravity, case.payload_mass
    inertia = joint_inertia(props.area, i_in, length, rho, m_p)
    gravity = gravity_coefficient(props.area, length, rho, m_p, g)
    moment = _peak_moment(grid, inertia, gravity)
    stress = moment * section.extreme_fibre(in_plane_axis) / i_in
    f1 = first_frequency(mat.youngs_modulus * vibration_moment(i_in, i_out, i_yz), line,
                         length, m_p)  # fmt: skip
    return BeamMeasures(
        mass=line * length,
        bending_stiffness=ei,
        static_deflection=abs(tip_deflection(ei, length, line, m_p, g, case.theta_final)),
        worst_static_deflection=tip_deflection(ei, length, line, m_p, g, 0.0),
        peak_root_moment=moment,
        peak_stress=stress,
        safety_factor=mat.yield_strength / stress if stress > 0 else math.inf,
        first_frequency=f1,
        frequency_ratio=f1 * case.motion_time,
    )
