r"""The rigid-body dynamics of a spatial serial arm of revolute joints, batched over runs.

All quantities in SI: m, kg, s, rad, N·m.

An arm of n = 1 to :data:`MAX_JOINTS` revolute joints is described by a **standard
Denavit–Hartenberg table** (J. Denavit and R. S. Hartenberg, 1955; the convention of
P. Corke's Robotics Toolbox, ``DHRobot`` of ``RevoluteDH`` links): link j's frame follows
link j − 1's by

.. math:: A_j = R_z(q_j + \theta_j^0)\, T_z(d_j)\, T_x(a_j)\, R_x(\alpha_j),

joint j turning about link j − 1's z axis. Each link carries its mass m_j, its centre of
mass r_j and its inertia tensor I_j about the centre of mass, both in link j's frame, and
its joint's armature (the motor's rotor inertia reflected through its gear, G² J_m
[kg·m²], added to the joint's own inertia).

:func:`inverse_dynamics` is the recursive Newton–Euler algorithm (J. Y. S. Luh, M. W. Walker
and R. P. C. Paul, "On-line computational scheme for mechanical manipulators", J. Dyn. Sys.
Meas. Control 102, 1980), in each link's own frame, vectorised over any leading axes of runs:
every parameter of :class:`SpatialParameters` may differ from run to run (a tolerance study
perturbs every length and every link's mass properties). The joint-space mass matrix
(:func:`mass_matrix`) is the composite-rigid-body algorithm's (a test checks it against the
recursion's response to unit accelerations), and forward dynamics (:func:`forward_dynamics`)
solves M q̈ = τ − h(q, q̇). Tests check the three against roboticstoolbox-python and
Pinocchio on random arms of 2 to 6 joints and on the Puma 560's published dynamic
parameters.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any, cast

import numpy as np

from .errors import InvalidParameterError, check_number
from .materials import Material, material
from .sections import Section

__all__ = [
    "DH_KEYS",
    "MAX_JOINTS",
    "DHLink",
    "SectionArm",
    "SectionLink",
    "SpatialArm",
    "SpatialParameters",
    "beam_body",
    "forward_dynamics",
    "forward_kinematics",
    "gravity_torque",
    "inverse_dynamics",
    "link_frames",
    "mass_matrix",
    "normalised_acceleration",
    "rotation_vector",
    "section_link",
]

#: The most joints an arm may have.
MAX_JOINTS = 6
#: The keys of a link's DH row in a design file (and :class:`DHLink`'s first fields).
DH_KEYS = ("a", "alpha", "d")
#: The largest length (a, d, a centre of mass's coordinate) of a link [m].
MAX_LENGTH = 100.0
#: The largest mass of a link [kg].
MAX_MASS = 1e5


def _vector(name: str, value: Any, size: int) -> tuple[float, ...]:
    try:
        out = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameterError(name, value, f"{size} finite numbers") from None
    if out.shape != (size,) or not np.all(np.isfinite(out)):
        raise InvalidParameterError(name, value, f"{size} finite numbers")
    return tuple(float(x) for x in out)


@dataclasses.dataclass(frozen=True)
class DHLink:
    """One link of a spatial arm: its standard DH row and its mass properties.

    Parameters
    ----------
    a : float
        Link length, along x_j [m], within ± :data:`MAX_LENGTH`.
    alpha : float
        Link twist, about x_j [rad], within ±2π.
    d : float
        Link offset, along z_{j-1} [m], within ± :data:`MAX_LENGTH`.
    offset : float
        Joint angle offset θ⁰ [rad], within ±2π: the link's angle is q + θ⁰.
    mass : float
        m [kg], 0 to :data:`MAX_MASS`.
    com : sequence of 3 float
        Centre of mass in link j's frame [m].
    inertia : 3×3 array-like
        Inertia tensor about the centre of mass, in link j's frame [kg·m²]: symmetric and
        positive semi-definite. A real body's principal moments also obey the triangle
        inequality; published models need not (the Puma 560's link 1 carries only its
        inertia about joint 1, I_yy = 0.35 kg·m²), so it is not required.
    armature : float
        The joint's reflected rotor inertia G² J_m [kg·m²], ≥ 0.

    Raises
    ------
    InvalidParameterError
        For any value out of its range, named with its field.
    """

    a: float
    alpha: float
    d: float
    offset: float = 0.0
    mass: float = 0.0
    com: tuple[float, ...] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, ...], ...] = ((0.0, 0.0, 0.0),) * 3
    armature: float = 0.0

    def __post_init__(self) -> None:
        for name, limit in (("a", MAX_LENGTH), ("d", MAX_LENGTH), ("alpha", 2 * math.pi),
                            ("offset", 2 * math.pi)):  # fmt: skip
            object.__setattr__(self, name, check_number(f"link.{name}", getattr(self, name),
                                                        low=-limit, high=limit,
                                                        low_open=False))  # fmt: skip
        object.__setattr__(self, "mass", check_number("link.mass", self.mass, low=0.0,
                                                      high=MAX_MASS, low_open=False))  # fmt: skip
        object.__setattr__(self, "armature", check_number(
            "link.armature", self.armature, low=0.0, high=1e6, low_open=False))  # fmt: skip
        com = _vector("link.com", self.com, 3)
        if max(abs(c) for c in com) > MAX_LENGTH:
            raise InvalidParameterError("link.com", self.com,
                                        f"coordinates within ±{MAX_LENGTH:g} m")  # fmt: skip
        object.__setattr__(self, "com", com)
        try:
            tensor = np.asarray(self.inertia, dtype=float)
        except (TypeError, ValueError):
            tensor = np.full(1, np.nan)
        valid = "a symmetric positive semi-definite 3×3 tensor [kg·m²]"
        if tensor.shape != (3, 3) or not np.all(np.isfinite(tensor)) or not np.allclose(
                tensor, tensor.T, rtol=1e-12, atol=1e-15):  # fmt: skip
            raise InvalidParameterError("link.inertia", self.inertia, valid)
        moments = np.linalg.eigvalsh(tensor)
        scale = max(float(np.abs(moments).max()), 1e-300)
        if moments[0] < -1e-12 * scale:
            raise InvalidParameterError("link.inertia", self.inertia, valid)
        symmetric = 0.5 * (tensor + tensor.T)
        object.__setattr__(self, "inertia", tuple(tuple(float(x) for x in row)
                                                  for row in symmetric))  # fmt: skip


def _beam_basis(axis: np.ndarray, roll: float) -> np.ndarray:
    """[e u t] of a beam along ``axis`` (unit), its section turned by ``roll`` [rad]."""
    e = axis
    ref = np.array([0.0, 0.0, 1.0]) if abs(e[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u0 = ref - (ref @ e) * e
    u0 /= np.linalg.norm(u0)
    t0 = np.cross(e, u0)
    u = math.cos(roll) * u0 + math.sin(roll) * t0
    return np.column_stack([e, u, np.cross(e, u)])


def _beam_tensor(rho: float, length: Any, area: Any, i_vv: Any, i_ww: Any, i_vw: Any,
                 basis: np.ndarray) -> tuple[Any, np.ndarray]:  # fmt: skip
    """Mass [kg] and inertia tensor about the centre [kg·m²] of beams, batched over runs
    (every argument but ``basis`` may be an array of runs; complex values pass through).
    """  # noqa: D205
    mass = rho * area * length
    bend = mass * length**2 / 12
    r = rho * length
    zero = 0.0 * mass
    local = np.stack([
        np.stack(np.broadcast_arrays(r * (i_vv + i_ww), zero, zero), axis=-1),
        np.stack(np.broadcast_arrays(zero, bend + r * i_ww, -r * i_vw), axis=-1),
        np.stack(np.broadcast_arrays(zero, -r * i_vw, bend + r * i_vv), axis=-1),
    ], axis=-2)  # fmt: skip
    return mass, basis @ local @ basis.T


def beam_body(section: Section, start: Any, end: Any, density: float, roll: float = 0.0
              ) -> tuple[float, np.ndarray, np.ndarray]:  # fmt: skip
    r"""Mass [kg], centre of mass [m] and inertia tensor about it [kg·m²] of a beam.

    A straight prismatic beam of ``section`` from ``start`` to ``end`` (points in one
    frame [m]).

    The beam's axis e runs through the section's centroid. The section's height direction v
    (``second_moment_height``, :math:`I_{vv}`) lies along u: the frame's z axis made
    perpendicular to e (its x axis where e is along z), turned by ``roll`` [rad] about e;
    its width direction w along t = e × u (:math:`I_{ww}`, and the product moment
    :math:`I_{vw}`). With m = ρ A L, in the basis (e, u, t):

    .. math::

        J = \begin{pmatrix} ρL(I_{vv} + I_{ww}) & 0 & 0 \\
                             0 & mL^2/12 + ρL I_{ww} & -ρL I_{vw} \\
                             0 & -ρL I_{vw} & mL^2/12 + ρL I_{vv} \end{pmatrix},

    and the tensor is B J Bᵀ, B = [e u t]. Exact for the prismatic body (a test checks it
    against a quadrature of the solid).

    Raises
    ------
    InvalidParameterError
        For a beam shorter than 1e-6 m, a density outside (0, 50 000] kg/m³ or a roll
        outside ±2π.
    """
    if not isinstance(section, Section):
        raise InvalidParameterError("section", section, "a Section")
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    axis = end - start
    length = float(np.linalg.norm(axis))
    if not length >= 1e-6:
        raise InvalidParameterError("link length", length, "a beam of at least 1e-6 m: a "
                                    "link whose DH row has a = d = 0 has no beam")  # fmt: skip
    rho = check_number("density", density, low=0.0, high=50_000.0)
    roll = check_number("roll", roll, low=-2 * math.pi, high=2 * math.pi, low_open=False)
    props = section.properties
    mass, tensor = _beam_tensor(rho, length, props.area, props.second_moment_height,
                                props.second_moment_width, section.product_moment,
                                _beam_basis(axis / length, roll))  # fmt: skip
    return float(mass), 0.5 * (start + end), tensor


def _combine(bodies: Sequence[tuple[Any, Any, Any]]) -> tuple[Any, np.ndarray, np.ndarray]:
    """Total mass, centre of mass and inertia about it of bodies (mass, centre, tensor about
    its centre), by parallel axes; batched over leading axes of runs.
    """  # noqa: D205
    total = sum(np.asarray(b[0]) for b in bodies)
    centre = sum(np.asarray(b[0])[..., None] * np.asarray(b[1]) for b in bodies) \
        / np.asarray(total)[..., None]
    inertia: Any = 0.0
    for m_k, c_k, i_k in bodies:
        r = np.asarray(c_k) - centre
        m = np.asarray(m_k)[..., None, None]
        rr = np.sum(r * r, axis=-1)[..., None, None]
        inertia = inertia + i_k + m * (rr * np.eye(3) - r[..., :, None] * r[..., None, :])
    return total, np.asarray(centre), np.asarray(inertia)


@dataclasses.dataclass(frozen=True)
class SectionLink:
    """A link whose body is a beam of a section spanning its DH row, plus lumped masses.

    The beam runs from the joint's axis to the link's frame origin, O_{j−1} to O_j (in link
    j's frame, from −p* = −(a, d sin α, d cos α) to 0), so its length is √(a² + d²); its
    mass properties are :func:`beam_body`'s. What a tolerance study perturbs: the section's
    dimensions and the length (which scales a and d together, the beam keeping its
    direction).

    Parameters
    ----------
    a, alpha, d, offset : float
        The DH row [m, rad, m, rad], as :class:`DHLink`.
    section : Section
    material : str or Material
        Its density, unless ``density`` [kg/m³] is given (default steel).
    density : float, optional
    roll : float
        The section's turn about the beam's axis [rad] (:func:`beam_body`).
    lumped : sequence of (mass [kg], (x, y, z) [m])
        Point masses in link j's frame (motors, flanges).
    armature : float
        The joint's reflected rotor inertia [kg·m²].

    Raises
    ------
    InvalidParameterError
        As :class:`DHLink` and :func:`beam_body`, for an unknown material, or a lumped
        mass that is not (mass ≥ 0, three coordinates).
    """

    a: float
    alpha: float
    d: float
    section: Section
    offset: float = 0.0
    material: str | Material = "steel"
    density: float | None = None
    roll: float = 0.0
    lumped: tuple[tuple[float, tuple[float, float, float]], ...] = ()
    armature: float = 0.0

    def __post_init__(self) -> None:
        row = DHLink(self.a, self.alpha, self.d, self.offset, armature=self.armature)
        for name in ("a", "alpha", "d", "offset", "armature"):
            object.__setattr__(self, name, getattr(row, name))
        if not isinstance(self.section, Section):
            raise InvalidParameterError("link.section", self.section, "a Section")
        rho = material(self.material).density if self.density is None else self.density
        object.__setattr__(self, "density", check_number("link.density", rho, low=0.0,
                                                         high=50_000.0, unit="kg/m³"))  # fmt: skip
        object.__setattr__(self, "roll", check_number("link.roll", self.roll,
                                                      low=-2 * math.pi, high=2 * math.pi,
                                                      low_open=False, unit="rad"))  # fmt: skip
        items = []
        for k, item in enumerate(self.lumped):
            try:
                m_k, where = item
            except (TypeError, ValueError):
                raise InvalidParameterError(f"lumped[{k}]", item, "(mass [kg], (x, y, z) [m])"
                                            ) from None  # fmt: skip
            m_k = check_number(f"lumped[{k}] mass", m_k, low=0.0, high=MAX_MASS,
                               low_open=False, unit="kg")  # fmt: skip
            point = _vector(f"lumped[{k}] position", where, 3)
            items.append((m_k, point))
        object.__setattr__(self, "lumped", tuple(items))
        if not self.length >= 1e-6:
            raise InvalidParameterError(
                "link length", self.length,
                "a beam of at least 1e-6 m: a link whose DH row has a = d = 0 has no beam")

    @property
    def length(self) -> float:
        """The beam's length √(a² + d²) [m]."""
        return math.hypot(self.a, self.d)

    @property
    def pstar(self) -> np.ndarray:
        """O_{j−1} to O_j in link j's frame, (a, d sin α, d cos α) [m]."""
        return np.array([self.a, self.d * math.sin(self.alpha), self.d * math.cos(self.alpha)])

    def bodies(self, dimensions: Sequence[Any] | None = None, length: Any = None,
               extra: Sequence[tuple[float, Sequence[float]]] = ()
               ) -> tuple[Any, np.ndarray, np.ndarray, Any]:  # fmt: skip
        """Mass [kg], centre of mass [m], inertia about it [kg·m²] and the length scale s
        [–] of the link, batched over runs.

        ``dimensions`` (one array of runs per section dimension, default the section's) and
        ``length`` (the runs' beam lengths [m], default the nominal) may be complex (a
        complex step); ``extra`` adds point masses (a payload) to :attr:`lumped`.
        """  # noqa: D205
        sec = self.section
        dims = list(sec.dimensions.values()) if dimensions is None else list(dimensions)
        area, _, i_vv, i_ww = sec.formula(*dims)
        i_vw = sec.offsets(*dims)[1]
        length = self.length if length is None else length
        scale = np.asarray(length) / self.length
        pstar = self.pstar
        basis = _beam_basis(pstar / self.length, self.roll)  # from O_{j−1} towards O_j
        mass, tensor = _beam_tensor(cast(float, self.density), length, area, i_vv, i_ww, i_vw,
                                    basis)  # fmt: skip
        centre = -0.5 * np.asarray(scale)[..., None] * pstar
        bodies: list[tuple[Any, Any, Any]] = [(mass, centre, tensor)]
        bodies += [(m_k, np.array(where, dtype=float), np.zeros((3, 3)))
                   for m_k, where in (*self.lumped, *extra)]  # fmt: skip
        total, com, inertia = _combine(bodies)
        return total, com, inertia, scale

    def rigid(self, extra: Sequence[tuple[float, Sequence[float]]] = ()) -> DHLink:
        """The link's DH row and mass properties (``extra``: more point masses)."""
        mass, com, inertia, _ = self.bodies(extra=extra)
        return DHLink(self.a, self.alpha, self.d, self.offset, float(mass), tuple(com),
                      tuple(map(tuple, inertia)), self.armature)  # fmt: skip


def section_link(
    a: float, alpha: float, d: float, section: Section, offset: float = 0.0,
    material_: str | Material = "steel", density: float | None = None, roll: float = 0.0,
    lumped: Sequence[tuple[float, Sequence[float]]] = (), armature: float = 0.0,
) -> DHLink:  # fmt: skip
    """A link whose body is a beam of ``section`` spanning its DH row, plus lumped masses:
    :meth:`SectionLink.rigid` of those arguments.

    Raises
    ------
    InvalidParameterError
        As :class:`SectionLink`.
    """  # noqa: D205
    return SectionLink(a, alpha, d, section, offset, material_, density, roll,
                       tuple(lumped), armature).rigid()  # type: ignore[arg-type]  # checked there


@dataclasses.dataclass(frozen=True)
class SpatialArm:
    """A serial arm of 1 to :data:`MAX_JOINTS` revolute joints, base first.

    Parameters
    ----------
    links : sequence of DHLink
    gravity : sequence of 3 float
        The gravitational acceleration in the base frame [m/s²] (default (0, 0, −9.81):
        z up), each component within ±100.

    Raises
    ------
    InvalidParameterError
        For no link, more than :data:`MAX_JOINTS`, something that is not a DHLink, or a
        gravity that is not three finite numbers within ±100 m/s².
    """

    links: tuple[DHLink, ...]
    gravity: tuple[float, ...] = (0.0, 0.0, -9.81)

    def __post_init__(self) -> None:
        links = self.links
        if isinstance(links, DHLink) or not isinstance(links, Sequence):
            raise InvalidParameterError("links", links, "a sequence of DHLink")
        if not 1 <= len(links) <= MAX_JOINTS or not all(isinstance(k, DHLink) for k in links):
            raise InvalidParameterError("links", links,
                                        f"1 to {MAX_JOINTS} DHLink objects")  # fmt: skip
        object.__setattr__(self, "links", tuple(links))
        g = _vector("gravity", self.gravity, 3)
        if max(abs(x) for x in g) > 100:
            raise InvalidParameterError("gravity", self.gravity, "components within ±100 m/s²")
        object.__setattr__(self, "gravity", g)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.links)

    def parameters(self) -> SpatialParameters:
        """The arm's parameters as arrays (one run; :class:`SpatialParameters`)."""
        col = {f: np.array([getattr(k, f) for k in self.links], dtype=float)
               for f in ("a", "alpha", "d", "offset", "mass", "armature")}  # fmt: skip
        return SpatialParameters(
            **col,
            com=np.array([k.com for k in self.links], dtype=float),
            inertia=np.array([k.inertia for k in self.links], dtype=float),
            gravity=np.array(self.gravity, dtype=float),
        )


@dataclasses.dataclass(frozen=True)
class SectionArm:
    """A spatial arm of 1 to :data:`MAX_JOINTS` links, each a beam of its section.

    What a tolerance study of a spatial arm perturbs (:meth:`crosslink.model.UncertainArm.spatial`):
    each link's section dimensions and length; :meth:`run_parameters` gives every run's
    dynamics from them, in one batch.

    Parameters
    ----------
    links : sequence of SectionLink
        Base first.
    payload_mass : float
        A point mass at the last link's frame origin, the tool point [kg] (default 0),
        0 to :data:`MAX_MASS`.
    gravity : sequence of 3 float
        As :class:`SpatialArm` [m/s²] (default (0, 0, −9.81)).

    Raises
    ------
    InvalidParameterError
        For no link, more than :data:`MAX_JOINTS`, something that is not a SectionLink, a
        payload out of range, or a gravity that is not three numbers within ±100 m/s².
    """

    links: tuple[SectionLink, ...]
    payload_mass: float = 0.0
    gravity: tuple[float, ...] = (0.0, 0.0, -9.81)

    def __post_init__(self) -> None:
        links = self.links
        if isinstance(links, SectionLink) or not isinstance(links, Sequence):
            raise InvalidParameterError("links", links, "a sequence of SectionLink")
        if not 1 <= len(links) <= MAX_JOINTS or not all(isinstance(k, SectionLink)
                                                         for k in links):  # fmt: skip
            raise InvalidParameterError("links", links,
                                        f"1 to {MAX_JOINTS} SectionLink objects")  # fmt: skip
        object.__setattr__(self, "links", tuple(links))
        object.__setattr__(self, "payload_mass", check_number(
            "payload_mass", self.payload_mass, low=0.0, high=MAX_MASS, low_open=False,
            unit="kg"))  # fmt: skip
        object.__setattr__(self, "gravity", SpatialArm((DHLink(1.0, 0.0, 0.0),),
                                                       self.gravity).gravity)  # fmt: skip

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.links)

    def _extra(self, j: int) -> tuple[tuple[float, tuple[float, float, float]], ...]:
        """The payload, on the last link."""
        return ((self.payload_mass, (0.0, 0.0, 0.0)),) if j == self.n - 1 else ()

    def rigid(self) -> SpatialArm:
        """The nominal arm's DH rows and mass properties."""
        return SpatialArm(tuple(k.rigid(self._extra(j)) for j, k in enumerate(self.links)),
                          self.gravity)  # fmt: skip

    def parameters(self) -> SpatialParameters:
        """The nominal arm's parameters (one run)."""
        return self.rigid().parameters()

    def run_parameters(self, dimensions: Sequence[Sequence[Any]], lengths: Any
                       ) -> SpatialParameters:  # fmt: skip
        """Every run's parameters from its links' dimensions and lengths, in one batch.

        Parameters
        ----------
        dimensions : sequence of sequences of arrays
            Per link, one array of the runs' values [m] per section dimension.
        lengths : array_like, shape (N, n)
            The runs' beam lengths [m]: each scales its link's a and d.

        Complex values pass through (a complex-step derivative).
        """
        lengths = np.asarray(lengths)
        cols: dict[str, list[Any]] = {f: [] for f in ("a", "d", "mass", "com", "inertia")}
        for j, link in enumerate(self.links):
            mass, com, inertia, scale = link.bodies(dimensions[j], lengths[:, j],
                                                    self._extra(j))  # fmt: skip
            cols["a"].append(link.a * scale)
            cols["d"].append(link.d * scale)
            cols["mass"].append(np.broadcast_to(mass, scale.shape))
            cols["com"].append(np.broadcast_to(com, (*scale.shape, 3)))
            cols["inertia"].append(np.broadcast_to(inertia, (*scale.shape, 3, 3)))
        fixed = {f: np.array([getattr(k, f) for k in self.links], dtype=float)
                 for f in ("alpha", "offset", "armature")}  # fmt: skip
        return SpatialParameters(
            a=np.stack(cols["a"], axis=-1), d=np.stack(cols["d"], axis=-1),
            mass=np.stack(cols["mass"], axis=-1), com=np.stack(cols["com"], axis=-2),
            inertia=np.stack(cols["inertia"], axis=-3), **fixed,
            gravity=np.array(self.gravity, dtype=float),
        )  # fmt: skip


@dataclasses.dataclass(frozen=True)
class SpatialParameters:
    """An arm's DH rows and mass properties as arrays, batched over leading axes of runs.

    Attributes
    ----------
    a, alpha, d, offset : numpy.ndarray, shape (..., n)
        [m, rad, m, rad].
    mass : numpy.ndarray, shape (..., n)
        [kg].
    com : numpy.ndarray, shape (..., n, 3)
        Each link's centre of mass in its own frame [m].
    inertia : numpy.ndarray, shape (..., n, 3, 3)
        Each link's inertia tensor about its centre of mass, in its own frame [kg·m²].
    armature : numpy.ndarray, shape (..., n)
        Each joint's reflected rotor inertia [kg·m²].
    gravity : numpy.ndarray, shape (3,)
        [m/s²], in the base frame.
    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    offset: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    armature: np.ndarray
    gravity: np.ndarray

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(np.shape(self.a)[-1])


def _rotations(p: SpatialParameters, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R_j (frame j in frame j − 1) and p*_j (O_{j−1} to O_j in frame j), shape (..., n, 3, 3)
    and (..., n, 3).
    """  # noqa: D205
    theta = q + p.offset
    shape = np.broadcast_shapes(np.shape(theta), np.shape(p.alpha), np.shape(p.a),
                                np.shape(p.d))  # every run axis of the geometry and of q
    ct, st = (np.broadcast_to(f(theta), shape) for f in (np.cos, np.sin))
    ca, sa = (np.broadcast_to(f(p.alpha), shape) for f in (np.cos, np.sin))
    zero = np.zeros_like(ct)
    rot = np.stack([
        np.stack([ct, -st * ca, st * sa], axis=-1),
        np.stack([st, ct * ca, -ct * sa], axis=-1),
        np.stack([zero, sa, ca], axis=-1),
    ], axis=-2)  # fmt: skip
    a, d = np.broadcast_to(p.a, shape), np.broadcast_to(p.d, shape)
    pstar = np.stack([a, d * sa, d * ca], axis=-1)
    return rot, pstar


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The cross product u × v over the last axis (of 3), real or complex."""
    u0, u1, u2 = u[..., 0], u[..., 1], u[..., 2]
    v0, v1, v2 = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0], axis=-1)


def _apply(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """M v over the last axes."""
    return np.einsum("...ij,...j->...i", m, v)


def _apply_transposed(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Mᵀ v over the last axes."""
    return np.einsum("...ji,...j->...i", m, v)


def _arrays(p: SpatialParameters, *values: Any) -> list[np.ndarray]:
    if not isinstance(p, SpatialParameters):
        raise InvalidParameterError("p", p, "SpatialParameters (SpatialArm.parameters())")
    out = [np.asarray(v) for v in values]
    for name, v in zip(("q", "qd", "qdd", "tau"), out, strict=False):
        if v.shape[-1:] != (p.n,):
            raise InvalidParameterError(name, v.shape, f"an array whose last axis has the "
                                        f"arm's {p.n} joints")  # fmt: skip
    return out


def _rnea(p: SpatialParameters, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
          gravity: np.ndarray) -> np.ndarray:  # fmt: skip
    """τ of the recursive Newton–Euler algorithm, in each link's frame; shape (..., n)."""
    rot, pstar = _rotations(p, q)
    shape = np.broadcast_shapes(rot.shape[:-3], qd.shape[:-1], qdd.shape[:-1],
                                p.mass.shape[:-1], p.com.shape[:-2], p.inertia.shape[:-3],
                                np.shape(p.armature)[:-1])
    dtype = np.result_type(rot, pstar, qd, qdd, p.mass, p.com, p.inertia, float)
    n = p.n
    w = np.zeros((*shape, 3), dtype=dtype)
    wd = np.zeros_like(w)
    vd = np.broadcast_to(-gravity, (*shape, 3)).astype(dtype)  # the base accelerates up
    z0 = np.array([0.0, 0.0, 1.0])
    forces, moments = [], []
    for j in range(n):
        r_j, ps = rot[..., j, :, :], pstar[..., j, :]
        spin = z0 * qd[..., j, None]
        wd = _apply_transposed(r_j, wd + z0 * qdd[..., j, None] + _cross(w, spin))
        w = _apply_transposed(r_j, w + spin)
        vd = _cross(wd, ps) + _cross(w, _cross(w, ps)) + _apply_transposed(r_j, vd)
        c = p.com[..., j, :]
        vc = _cross(wd, c) + _cross(w, _cross(w, c)) + vd
        inertia = p.inertia[..., j, :, :]
        forces.append(p.mass[..., j, None] * vc)
        moments.append(_apply(inertia, wd) + _cross(w, _apply(inertia, w)))
    tau = []
    f = np.zeros((*shape, 3), dtype=dtype)
    nn = np.zeros_like(f)
    for j in range(n - 1, -1, -1):
        ps, c = pstar[..., j, :], p.com[..., j, :]
        if j < n - 1:
            r_next = rot[..., j + 1, :, :]
            nn = _apply(r_next, nn + _cross(_apply_transposed(r_next, ps), f))
            f = _apply(r_next, f)
        nn = nn + _cross(ps + c, forces[j]) + moments[j]
        f = f + forces[j]
        axis = rot[..., j, 2, :]  # Rᵀ z₀: joint j's axis in link j's frame
        tau.append(np.sum(nn * axis, axis=-1) + p.armature[..., j] * qdd[..., j])
    return np.stack(tau[::-1], axis=-1)


def inverse_dynamics(p: SpatialParameters, q: Any, qd: Any, qdd: Any,
                     gravity: bool = True) -> np.ndarray:  # fmt: skip
    """τ = M(q) q̈ + C(q, q̇) q̇ + G(q) [N·m], shape (..., n) (recursive Newton–Euler).

    ``q``, ``qd``, ``qdd`` [rad, rad/s, rad/s²] broadcast against each other and against
    the parameters' run axes; complex values pass through (a complex-step derivative).
    ``gravity`` False leaves G out.

    Raises
    ------
    InvalidParameterError
        For parameters that are not :class:`SpatialParameters`, or joint arrays whose last
        axis is not the arm's joints.
    """
    q, qd, qdd = _arrays(p, q, qd, qdd)
    g = p.gravity if gravity else np.zeros(3)
    return _rnea(p, q, qd, qdd, g)


def gravity_torque(p: SpatialParameters, q: Any) -> np.ndarray:
    """G(q) [N·m], shape (..., n): the torques that hold the arm still at ``q``."""
    (q,) = _arrays(p, q)
    zero = np.zeros(q.shape)
    return _rnea(p, q, zero, zero, p.gravity)


def _skew(v: np.ndarray) -> np.ndarray:
    """[v]ₓ, shape (..., 3, 3): [v]ₓ u = v × u."""
    zero = np.zeros_like(v[..., 0])
    return np.stack([
        np.stack([zero, -v[..., 2], v[..., 1]], axis=-1),
        np.stack([v[..., 2], zero, -v[..., 0]], axis=-1),
        np.stack([-v[..., 1], v[..., 0], zero], axis=-1),
    ], axis=-2)  # fmt: skip


def _blocks(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The 6×6 matrix [[a, b], [c, d]] of 3×3 blocks, over leading axes."""
    return np.concatenate([np.concatenate([a, b], axis=-1), np.concatenate([c, d], axis=-1)],
                          axis=-2)  # fmt: skip


def mass_matrix(p: SpatialParameters, q: Any) -> np.ndarray:
    """M(q) [kg·m²], shape (..., n, n), symmetric positive definite.

    The composite-rigid-body algorithm (R. Featherstone, *Rigid Body Dynamics Algorithms*,
    2008, §6.2) in spatial vectors [ω; v] about each link's own origin: each link's spatial
    inertia, the composite of it and every link beyond, and joint j's motion subspace
    S_j = [u_j; (−p*_j) × u_j] (its axis u_j through O_{j−1}), vectorised over the runs.
    """
    (q,) = _arrays(p, q)
    rot, pstar = _rotations(p, q)
    n = p.n
    com, mass = np.asarray(p.com), np.asarray(p.mass)
    shape = np.broadcast_shapes(rot.shape[:-3], mass.shape[:-1], com.shape[:-2],
                                np.shape(p.inertia)[:-3], np.shape(p.armature)[:-1])  # fmt: skip
    dtype = np.result_type(rot, pstar, mass, com, p.inertia, float)  # a, d complex too
    eye = np.eye(3)
    cx = _skew(np.broadcast_to(com, (*shape, n, 3)))
    m = np.broadcast_to(mass, (*shape, n))[..., None, None]
    inertia = np.broadcast_to(p.inertia, (*shape, n, 3, 3))
    composite = _blocks(inertia + m * cx @ np.swapaxes(cx, -1, -2), m * cx,
                        m * np.swapaxes(cx, -1, -2), m * eye).astype(dtype)  # fmt: skip
    rot = np.broadcast_to(rot, (*shape, n, 3, 3))
    pstar = np.broadcast_to(pstar, (*shape, n, 3))
    axis = rot[..., 2, :]  # u_j in link j's frame
    motion = np.concatenate([axis, _cross(-pstar, axis)], axis=-1)  # S_j, (..., n, 6)
    # force transforms from link j's frame to link j − 1's: [[E, [r]ₓ E], [0, E]], E = R_j,
    # r = O_{j−1} → O_j in frame j − 1
    zero = np.zeros((*shape, n, 3, 3), dtype=rot.dtype)
    to_parent = _blocks(rot, _skew(_apply(rot, pstar)) @ rot, zero, rot)
    composite = [composite[..., j, :, :] for j in range(n)]
    for j in range(n - 1, 0, -1):
        x = to_parent[..., j, :, :]
        composite[j - 1] = composite[j - 1] + x @ composite[j] @ np.swapaxes(x, -1, -2)
    out = np.zeros((*shape, n, n), dtype=dtype)
    for j in range(n):
        force = _apply(composite[j], motion[..., j, :])
        out[..., j, j] = np.sum(motion[..., j, :] * force, axis=-1)
        for i in range(j - 1, -1, -1):
            force = _apply(to_parent[..., i + 1, :, :], force)
            out[..., i, j] = out[..., j, i] = np.sum(motion[..., i, :] * force, axis=-1)
    diag = np.arange(n)
    out[..., diag, diag] += np.broadcast_to(p.armature, (*shape, n))
    return out


def forward_dynamics(p: SpatialParameters, q: Any, qd: Any, tau: Any) -> np.ndarray:
    """q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − G(q)) [rad/s²], shape (..., n)."""
    q, qd, tau = _arrays(p, q, qd, tau)
    h = _rnea(p, q, qd, np.zeros(np.broadcast_shapes(q.shape, qd.shape)), p.gravity)
    rhs = tau - h
    m = mass_matrix(p, q)
    m, rhs = np.broadcast_arrays(m, rhs[..., None])
    return np.linalg.solve(m, rhs)[..., 0]


def normalised_acceleration(p: SpatialParameters, q: Any, dq: Any, tau: Any,
                            motion_time: float) -> np.ndarray:  # fmt: skip
    """d²q/ds² in normalised time s = t/T [rad], shape (..., n): T² q̈ at q̇ = (dq/ds) / T.

    The same equations as :func:`crosslink.planar.normalised_acceleration`, so that
    :func:`crosslink.control.integrate_arm` drives a spatial arm's runs as it drives a
    planar one's.
    """
    return motion_time**2 * forward_dynamics(p, q, np.asarray(dq) / motion_time, tau)


def link_frames(p: SpatialParameters, q: Any) -> np.ndarray:
    """Every link's frame in the base frame, shape (..., n, 4, 4) (homogeneous)."""
    (q,) = _arrays(p, q)
    rot, pstar = _rotations(p, q)
    origin = _apply(rot, pstar)  # O_{j-1} → O_j in frame j − 1
    frames = []
    total = np.broadcast_to(np.eye(4), (*rot.shape[:-3], 4, 4)).astype(rot.dtype)
    for j in range(p.n):
        step = np.zeros((*rot.shape[:-3], 4, 4), dtype=rot.dtype)
        step[..., :3, :3] = rot[..., j, :, :]
        step[..., :3, 3] = origin[..., j, :]
        step[..., 3, 3] = 1.0
        total = total @ step
        frames.append(total)
    return np.stack(frames, axis=-3)


def forward_kinematics(p: SpatialParameters, q: Any) -> np.ndarray:
    """The last link's frame (the tool) in the base frame, shape (..., 4, 4)."""
    return link_frames(p, q)[..., -1, :, :]


def rotation_vector(rotation: Any) -> np.ndarray:
    """The rotation vector θ u of rotation matrices [rad], shape (..., 3) for (..., 3, 3).

    The axis u and angle θ in [0, π) of each rotation (the matrix logarithm's vector):
    θ = atan2(‖v‖, (tr R − 1)/2) with v = vee(R − Rᵀ)/2 = sin θ u, so that a small
    rotation's vector is exact to rounding, not to first order. A tool's orientation error
    is the rotation vector of R Rₜᵀ, R its frame and Rₜ the target's, in the base frame.
    """
    r = np.asarray(rotation, dtype=float)
    v = 0.5 * np.stack([r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0],
                        r[..., 1, 0] - r[..., 0, 1]], axis=-1)  # fmt: skip
    sin = np.sqrt(np.sum(v * v, axis=-1))
    cos = 0.5 * (r[..., 0, 0] + r[..., 1, 1] + r[..., 2, 2] - 1.0)
    angle = np.arctan2(sin, cos)
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(sin > 1e-300, angle / sin, 1.0)
    return v * factor[..., None]
