r"""Every link of a planar arm as a beam: its mass, stiffness, root moment, stress and frequency.

All quantities in SI: m, kg, s, N, N·m, Pa, Hz.

The one-link model of :mod:`crosslink.beam`, link by link. Each link is an Euler--Bernoulli
cantilever clamped at its joint, which holds (the joints are taken as far stiffer than the
links: a servo holding its angle, or a brake), bending in the plane of motion; what lies
beyond it (the later links and the payload) is a rigid body at its tip, in the pose of the
moment. Stated, as for one link: no shear deformation or rotary inertia of the section in
the vibration, no axial stiffening, no coupling of the deflection back into the motion,
axially rigid links, the payload a point mass.

* **Mass** ρ A l and **stiffness** E I of each link (:func:`crosslink.beam.bending_stiffness`:
  an unsymmetric section, free to deflect out of the plane, bends in it with
  (I_y I_z − I_yz²)/I_z).
* **Peak root bending moment** of link k over the motion: the joint torque τ_k of the
  nominal inverse dynamics (the moment joint k passes to link k and everything beyond, about
  the joint axis), on :data:`crosslink.beam.PEAK_GRID` points refined by a parabola; the
  **peak stress** M c / I_y and the **safety factor** yield / stress.
* **First bending frequency of each link**, as a cantilever carrying the body beyond it at
  the final pose: mass M, first moment S = M a and inertia J = Σ (J_c + m (a² + b²)) about
  the tip, a and b the offsets of each part's centre along and across the link. The first
  root λ of the 2 × 2 determinant of the clamped beam's free-end conditions
  l² W'' = λ⁴ (σ W + j l W′), l³ W''' = −λ⁴ (μ W + σ l W′), with μ = M/ρAl, σ = S/ρAl²,
  j = J/ρAl³, and f = λ² √(EI/ρAl⁴)/2π (:func:`cantilever_frequency`; with S = J = 0 it is
  :func:`crosslink.beam.first_frequency`'s equation). Of the lowest mode the in-plane motion
  excites: an unsymmetric section's weaker principal moment
  (:func:`crosslink.beam.vibration_moment`).
* **The arm's first in-plane frequency** at the final pose, the joints held: the arm as a
  planar frame of Euler--Bernoulli elements (:data:`FRAME_ELEMENTS` Hermite bending and
  linear axial elements per link, consistent masses, the payload a point mass at the tip),
  clamped at the base, its lowest eigenfrequency (:func:`arm_frequency`). One link is the
  cantilever's closed form to 2e-6 at 8 elements; 40 elements agree to 1e-7 (tests).
* **Static tip deflection of the arm** at the final pose, under gravity: each link bent by
  its own weight (uniform load ρ A g cos φ_k across it), the weight of the body beyond (a tip
  force M g cos φ_k and a tip moment −M g x̄, x̄ the body's horizontal lever), giving a tip
  deflection w_k and slope ψ_k; each carried to the arm's tip, w_k n_k + ψ_k ẑ × (p_tip −
  p_k). For one link, :func:`crosslink.beam.tip_deflection`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import cast

import numpy as np

from . import planar
from .beam import PEAK_GRID, bending_stiffness, peak_of, vibration_moment
from .control import JointMotion
from .errors import InvalidParameterError
from .materials import material
from .roots import brentq
from .sections import in_plane_moments

__all__ = [
    "FRAME_ELEMENTS",
    "ArmBeam",
    "LinkBeam",
    "arm_beam_measures",
    "arm_frequency",
    "cantilever_frequency",
    "static_tip_shift",
]

#: Points of the scan for the frequency determinant's first sign change, on (0, λ₁].
_SCAN = 4000
#: Elements per link of the frame model of :func:`arm_frequency`.
FRAME_ELEMENTS = 8


@dataclasses.dataclass(frozen=True)
class LinkBeam:
    """One link of an arm as a beam.

    Attributes
    ----------
    link : int
        Its number, from 1 at the base.
    mass : float
        ρ A l [kg].
    bending_stiffness : float
        E I in the plane of motion [N·m²].
    peak_root_moment : float
        Peak over the motion of the root bending moment: the joint torque's size [N·m].
    peak_stress : float
        M c / I_y at the root [Pa].
    safety_factor : float
        Yield strength / peak stress [–] (inf without load).
    first_frequency : float
        Its first bending frequency with the body beyond it at the final pose [Hz].
    tip_deflection, tip_slope : float
        Its own tip deflection across it [m] and slope [rad] under gravity at the final pose
        (positive to the left of the link's direction, and anticlockwise).
    """

    link: int
    mass: float
    bending_stiffness: float
    peak_root_moment: float
    peak_stress: float
    safety_factor: float
    first_frequency: float
    tip_deflection: float
    tip_slope: float


@dataclasses.dataclass(frozen=True)
class ArmBeam:
    """Every link of an arm as a beam, and the arm's static tip deflection.

    Attributes
    ----------
    links : tuple of LinkBeam
    displacement : numpy.ndarray
        The arm tip's static displacement under gravity at the final pose, (x, y) [m].
    first_frequency : float
        The arm's first in-plane frequency at the final pose, the joints held [Hz].
    """

    links: tuple[LinkBeam, ...]
    displacement: np.ndarray
    first_frequency: float

    @property
    def static_deflection(self) -> float:
        """The size of :attr:`displacement` [m]."""
        return float(np.hypot(*self.displacement))

    def columns(self) -> dict[str, float]:
        """The measures as one row.

        ``static_deflection``, ``first_frequency`` (the arm's), then ``link{k}_<measure>``.
        """
        out = {"static_deflection": self.static_deflection,
               "first_frequency": self.first_frequency}
        for b in self.links:
            for field in ("mass", "bending_stiffness", "peak_root_moment", "peak_stress",
                          "safety_factor", "first_frequency"):  # fmt: skip
                out[f"link{b.link}_{field}"] = float(getattr(b, field))
        return out


def _determinant(x: np.ndarray, mu: float, sigma: float, j: float) -> np.ndarray:
    """The free-end conditions' determinant on (A, B) at λ = x, over λ⁵ (module docstring).

    Vectorised over ``x``; the division by λ⁵ removes the root at λ = 0.
    """
    c, s, ch, sh = np.cos(x), np.sin(x), np.cosh(x), np.sinh(x)
    w = (ch - c, sh - s)
    w1 = (x * (sh + s), x * (ch - c))
    w2 = (x**2 * (ch + c), x**2 * (sh + s))
    w3 = (x**3 * (sh - s), x**3 * (ch + c))
    x4 = x**4
    top = [w2[i] - x4 * (sigma * w[i] + j * w1[i]) for i in (0, 1)]
    bottom = [w3[i] + x4 * (mu * w[i] + sigma * w1[i]) for i in (0, 1)]
    return (top[0] * bottom[1] - top[1] * bottom[0]) / x**5


def cantilever_frequency(stiffness: float, line_mass: float, length: float, mass: float = 0.0,
                         moment: float = 0.0, inertia: float = 0.0) -> float:  # fmt: skip
    """First frequency of a clamped-free beam carrying a rigid body at its free end [Hz].

    Parameters
    ----------
    stiffness : float
        E I [N·m²].
    line_mass : float
        ρ A [kg/m].
    length : float
        l [m].
    mass, moment, inertia : float
        The body's mass M [kg], first moment S = M a about the tip along the beam [kg·m]
        and moment of inertia J about the tip [kg·m²] (J ≥ S²/M: a body's own inertia is
        not negative).

    Raises
    ------
    InvalidParameterError
        For a body with J < S²/M, or a negative mass or inertia.
    """
    if mass < 0 or inertia < 0:
        raise InvalidParameterError("tip body", (mass, inertia), "a mass and inertia >= 0")
    if moment**2 > inertia * mass * (1 + 1e-12) + 1e-300:
        raise InvalidParameterError("tip body", (mass, moment, inertia),
                                    "J >= S²/M (a rigid body's own inertia is >= 0)")  # fmt: skip
    base = line_mass * length
    mu, sigma, j = mass / base, moment / (base * length), inertia / (base * length**2)

    def det(x: float) -> float:
        return float(_determinant(np.array(x), mu, sigma, j))

    # the body only lowers the frequency (Rayleigh): the first root lies in (0, λ₁]
    grid = np.linspace(1e-3, 1.8751040687119611 + 1e-9, _SCAN)
    values = _determinant(grid, mu, sigma, j)
    change = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if len(change) == 0:  # a root at the grid's end: no body at all
        lam = 1.8751040687119611
    else:
        k = int(change[0])
        lam = brentq(det, float(grid[k]), float(grid[k + 1]), xtol=1e-15, rtol=1e-15)
    return float(lam**2 * math.sqrt(stiffness / (line_mass * length**4)) / (2 * math.pi))


def _frame_element(ei: float, ea: float, line: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Local stiffness and consistent mass of a planar frame element (u, w, θ at each end)."""
    hh = h * h
    k, m = np.zeros((6, 6)), np.zeros((6, 6))
    axial, bend = np.ix_([0, 3], [0, 3]), np.ix_([1, 2, 4, 5], [1, 2, 4, 5])
    k[axial] = ea / h * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m[axial] = line * h / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
    k[bend] = ei / h**3 * np.array([
        [12, 6 * h, -12, 6 * h], [6 * h, 4 * hh, -6 * h, 2 * hh],
        [-12, -6 * h, 12, -6 * h], [6 * h, 2 * hh, -6 * h, 4 * hh]])  # fmt: skip
    m[bend] = line * h / 420 * np.array([
        [156, 22 * h, 54, -13 * h], [22 * h, 4 * hh, 13 * h, -3 * hh],
        [54, 13 * h, 156, -22 * h], [-13 * h, -3 * hh, -22 * h, 4 * hh]])  # fmt: skip
    return k, m


def arm_frequency(arm: planar.PlanarArm, q: tuple[float, ...] | np.ndarray) -> float:
    """The arm's first in-plane bending frequency at joint angles ``q`` [rad], joints held [Hz].

    The frame model of the module docstring; each link's E I that of its lowest mode the
    in-plane motion excites (:func:`crosslink.beam.vibration_moment`) and E A its own.
    """
    from scipy.linalg import eigh

    if not isinstance(arm, planar.PlanarArm):
        raise InvalidParameterError("arm", arm, "a PlanarArm (crosslink.planar)")
    angles = np.asarray(q, dtype=float)
    if angles.shape != (arm.n,) or not np.all(np.isfinite(angles)):
        raise InvalidParameterError("q", q, f"{arm.n} finite joint angles [rad]")
    e = FRAME_ELEMENTS
    size = 3 * (1 + e * arm.n)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    phi = 0.0
    for j, link in enumerate(arm.links):
        phi += float(angles[j])
        mat = material(link.material)
        sec = link.section
        i_in, i_out = in_plane_moments(sec.properties, link.in_plane_axis)
        ei = mat.youngs_modulus * vibration_moment(i_in, i_out, sec.product_moment)
        line = cast(float, link.density) * sec.area
        k, m = _frame_element(ei, mat.youngs_modulus * sec.area, line, link.length / e)
        c, s = math.cos(phi), math.sin(phi)
        r3 = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        t = np.zeros((6, 6))
        t[:3, :3], t[3:, 3:] = r3, r3
        kg, mg = t.T @ k @ t, t.T @ m @ t
        for el in range(e):
            idx = np.arange(3 * (j * e + el), 3 * (j * e + el) + 6)
            K[np.ix_(idx, idx)] += kg
            M[np.ix_(idx, idx)] += mg
    M[size - 3, size - 3] += arm.payload_mass
    M[size - 2, size - 2] += arm.payload_mass
    free = np.arange(3, size)
    # the first mode as the largest 1/ω² of M x = (1/ω²) K x: well conditioned (see the
    # tests' finite-element beam)
    flexibility = eigh(M[np.ix_(free, free)], K[np.ix_(free, free)], eigvals_only=True,
                       subset_by_index=[len(free) - 1, len(free) - 1])[0]  # fmt: skip
    return float(math.sqrt(1.0 / flexibility) / (2 * math.pi))


def _poses(lengths: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Absolute link angles φ [rad] and joint positions p_0 … p_n [m] at joint angles q."""
    phi = np.cumsum(q)
    steps = lengths[:, None] * np.column_stack([np.cos(phi), np.sin(phi)])
    return phi, np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])


def static_tip_shift(lengths: np.ndarray, q: np.ndarray, line_mass: np.ndarray,
                     stiffness: np.ndarray, payload_mass: float, gravity: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The tip's static displacement of arms held at poses ``q``, under gravity (0, −g).

    Each link k is a cantilever from its joint bent by its own weight (ρA g cos φ_k across
    it) and by the weight of what lies beyond it (a tip force M g cos φ_k and a tip moment
    −g Σ m x̄, x̄ each part's horizontal lever from the link's tip): its tip deflection
    w_k and slope ψ_k, carried to the arm's tip as w_k n_k + ψ_k ẑ × (p_tip − p_k+1). The
    links are axially rigid, the payload a point mass at the tip.

    Parameters
    ----------
    lengths, q, line_mass, stiffness : numpy.ndarray, shape (N, n)
        Each arm's link lengths [m], joint angles [rad], ρA [kg/m] and E I in the plane of
        motion [N·m²], one row per arm (run).
    payload_mass : float
        [kg].
    gravity : float
        g [m/s²].

    Returns
    -------
    displacement : numpy.ndarray, shape (N, 2)
        The tip's (x, y) displacement [m].
    deflection, slope : numpy.ndarray, shape (N, n)
        Each link's own tip deflection across it [m] (positive to its left) and slope
        [rad] (anticlockwise).
    """
    phi = np.cumsum(q, axis=1)
    e = np.stack([np.cos(phi), np.sin(phi)], axis=-1)  # (N, n, 2): along each link
    normal = np.stack([-e[..., 1], e[..., 0]], axis=-1)
    steps = lengths[..., None] * e
    joints = np.concatenate([np.zeros_like(steps[:, :1]), np.cumsum(steps, axis=1)], axis=1)
    tip = joints[:, -1]
    masses = line_mass * lengths
    centres = joints[:, :-1] + steps / 2
    n = lengths.shape[1]
    kind = np.result_type(lengths, q, line_mass, stiffness)  # complex under a complex step
    displacement = np.zeros(tip.shape, dtype=kind)
    deflection, slope = np.empty(lengths.shape, dtype=kind), np.empty(lengths.shape, dtype=kind)
    for k in range(n):
        end = joints[:, k + 1]
        beyond = masses[:, k + 1:].sum(axis=1) + payload_mass
        # Σ m x̄ about the link's tip: the later links' centres and the payload at the tip
        lever = ((masses[:, k + 1:] * (centres[:, k + 1:, 0] - end[:, None, 0])).sum(axis=1)
                 + payload_mass * (tip[:, 0] - end[:, 0]))  # fmt: skip
        across = -gravity * normal[:, k, 1]  # gravity's component along n, per unit mass
        force, tip_moment, q_line = beyond * across, -gravity * lever, line_mass[:, k] * across
        l, ei = lengths[:, k], stiffness[:, k]
        w = force * l**3 / (3 * ei) + tip_moment * l**2 / (2 * ei) + q_line * l**4 / (8 * ei)
        psi = force * l**2 / (2 * ei) + tip_moment * l / ei + q_line * l**3 / (6 * ei)
        r = tip - end
        displacement = (displacement + w[:, None] * normal[:, k]
                        + psi[:, None] * np.column_stack([-r[:, 1], r[:, 0]]))  # fmt: skip
        deflection[:, k], slope[:, k] = w, psi
    return displacement, deflection, slope


def arm_beam_measures(arm: planar.PlanarArm, motion: JointMotion) -> ArmBeam:
    """Every link of ``arm`` as a beam over ``motion``, and the static tip deflection.

    Raises
    ------
    InvalidParameterError
        If ``arm`` is not a PlanarArm, ``motion`` not a JointMotion of its joints.
    """
    if not isinstance(arm, planar.PlanarArm):
        raise InvalidParameterError("arm", arm, "a PlanarArm (crosslink.planar)")
    if not isinstance(motion, JointMotion) or len(motion.targets) != arm.n:
        raise InvalidParameterError("motion", motion, f"a JointMotion of {arm.n} joints")
    p = arm.parameters()
    s = np.linspace(0.0, 1.0, PEAK_GRID)
    q, qd, qdd = motion.at(s)
    torques = np.abs(planar.inverse_dynamics(p, q, qd, qdd))  # (grid, n)
    lengths = np.array([link.length for link in arm.links])
    phi, joints = _poses(lengths, np.array(motion.targets, dtype=float))
    tip = joints[-1]
    g = arm.gravity
    # each part's mass, centre and own inertia about its centre, at the final pose
    parts: list[tuple[int, float, np.ndarray, float]] = []  # (link, mass, centre, J_c)
    for k, link in enumerate(arm.links):
        centre = joints[k] + lengths[k] / 2 * np.array([math.cos(phi[k]), math.sin(phi[k])])
        parts.append((k, link.mass, centre, link.rotary_inertia))
    parts.append((arm.n, arm.payload_mass, tip, 0.0))
    stiffness = np.array([bending_stiffness(link.section, material(link.material).youngs_modulus,
                                            link.in_plane_axis) for link in arm.links])  # fmt: skip
    line_mass = np.array([cast(float, link.density) * link.section.area for link in arm.links])
    shift, deflection, slope = static_tip_shift(
        lengths[None, :], np.array(motion.targets, dtype=float)[None, :], line_mass[None, :],
        stiffness[None, :], arm.payload_mass, g)  # fmt: skip
    beams = []
    for k, link in enumerate(arm.links):
        mat = material(link.material)
        sec, axis = link.section, link.in_plane_axis
        ei = float(stiffness[k])
        i_in, i_out = in_plane_moments(sec.properties, axis)
        ei_vib = mat.youngs_modulus * vibration_moment(i_in, i_out, sec.product_moment)
        line = cast(float, link.density) * sec.area
        l = lengths[k]
        e = np.array([math.cos(phi[k]), math.sin(phi[k])])
        beyond = [(m, c, jc) for i, m, c, jc in parts if i > k]
        mass = sum(m for m, _, _ in beyond)
        offsets = [(m, c - joints[k + 1], jc) for m, c, jc in beyond]
        moment = sum(m * float(r @ e) for m, r, _ in offsets)
        inertia = sum(jc + m * float(r @ r) for m, r, jc in offsets)
        f1 = cantilever_frequency(ei_vib, line, l, mass, moment, inertia)
        peak = peak_of(torques[:, k])
        stress = peak * sec.extreme_fibre(axis) / i_in
        beams.append(LinkBeam(k + 1, link.mass, ei, peak, stress,
                              mat.yield_strength / stress if stress > 0 else math.inf,
                              f1, float(deflection[0, k]), float(slope[0, k])))  # fmt: skip
    return ArmBeam(tuple(beams), shift[0], arm_frequency(arm, motion.targets))
