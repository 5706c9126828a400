"""One uncertain arm behind every question: its parameters, their distribution, its tip.

All quantities in SI: m, kg, s, rad, N·m.

An :class:`UncertainArm` is what every propagation method and every design question
(Sobol' indices, tolerance allocation) needs of an arm, whatever its links and its
control: its uncertain parameters by name, their nominal values and tolerance bands,
their distribution (each normal, centred in its band, σ = half-width / σ-level; a joint's
encoder and backlash errors uniform on theirs), the worst-case design (every corner at
μ ± kσ, a uniform one's at its band's edges), and the tip at the end of the motion for any
parameter values, through the batched forward dynamics, beside the target it aims at.

Two doors lead to it:

* :meth:`UncertainArm.link` — the paper's arm: one link of a section, driven open loop
  from rest at 0, in a case, under the study's conventions. Its runs are the one-link
  study's own (:func:`crosslink.study.prepare_runs`, the closed form of M11 and G1), so its
  numbers are :func:`crosslink.run_study`'s to the last bit, and its outputs include the
  link's static deflection. Its parameters keep the one-link study's names (the section's
  dimensions, ``link_length``, ``youngs_modulus`` with a band, ``torque_error``).
* :meth:`UncertainArm.planar` — any planar arm of one to three links
  (:class:`~crosslink.planar.PlanarArm`), its motion (:class:`~crosslink.control.JointMotion`)
  and its control (open loop or joint PD, :class:`~crosslink.control.Control`); parameters
  ``link1.<dimension>``, …, ``link1.length``, …, ``joint1.torque``, … (a torque error is
  itself a fraction of the command; every other parameter is a length [m]).
* :meth:`UncertainArm.spatial` — a spatial arm of one to six revolute joints whose links are
  beams of their sections (:class:`~crosslink.spatial.SectionArm`), with the same
  parameters, motion and control; its tip is a point in space, and every method's measures
  are the error ellipsoid's (:class:`~crosslink.metrics.EllipsoidMeasures`). The same
  integrator drives it (:func:`crosslink.control.integrate_arm`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Sequence
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from . import planar, spatial
from .beam import gravity_sag
from .case import Case
from .control import Control, JointMotion, Parameters, integrate_arm, pd_gains, peak_torques
from .drawing import Spec, format_spec
from .dynamics import integrate_batch
from .errors import InvalidParameterError
from .linkbeams import static_tip_shift
from .materials import material
from .sections import Section, in_plane_moments
from .sensitivity import Sensitivity, inertia_sensitivity
from .study import (
    LENGTH,
    TORQUE,
    YOUNGS,
    LinkRuns,
    StudyOptions,
    Validity,
    elastic_shift,
    options_from,
    prepare_runs,
    resolve_cases,
    resolve_sections,
    validity_of,
)
from .uncertainty import JOINT_ERRORS, Band, worst_case_design

__all__ = [
    "LINK_OUTPUTS",
    "PLANAR_OUTPUTS",
    "SPATIAL_OUTPUTS",
    "UncertainArm",
    "arm_bands",
    "arm_corners",
    "arm_nominal",
    "arm_parameter_names",
    "band_rows",
    "check_bands",
    "check_planar",
    "joint_errors",
    "link_sensitivity",
    "run_parameters",
    "run_tips",
    "torque_actuation",
    "torque_columns",
]

#: The outputs of the paper's arm: the tip's distance from the target [m], its error in x
#: and y [m], and the link's static deflection under its weight and the payload [m].
LINK_OUTPUTS = ("distance", "error_x", "error_y", "deflection")
#: The outputs of a planar arm of several links, or under PD.
PLANAR_OUTPUTS = ("distance", "error_x", "error_y")
#: The outputs of a spatial arm: the tip's distance from the target and its error in x, y
#: and z [m], and the tool's orientation error, the rotation vector of R Rₜᵀ in the base
#: frame [rad] (:func:`crosslink.spatial.rotation_vector`).
SPATIAL_OUTPUTS = ("distance", "error_x", "error_y", "error_z", "rotation_x", "rotation_y",
                   "rotation_z")  # fmt: skip
#: An arm whose links are sections: planar or spatial.
Arm = planar.PlanarArm | spatial.SectionArm
#: Step of the complex-step derivative, relative to each parameter [–].
_STEP = 1e-20


def arm_parameter_names(arm: Arm, options: StudyOptions) -> tuple[str, ...]:
    """The uncertain parameters of a planar arm, by name.

    Each link's dimensions, the lengths, the joints' torque errors, then the joints' own
    angle errors that ``options`` gives them (:class:`~crosslink.JointErrors`): ``link1.r``,
    …, ``link1.length``, …, ``joint1.torque``, …, ``joint1.offset``, ….
    """
    joint = [name for name, _, _ in options.tolerances.joint_bands(arm.n)]
    return (*_link_names(arm), *joint)


def _link_names(arm: Arm) -> tuple[str, ...]:
    """:func:`arm_parameter_names` before the joints' angle errors."""
    names = [f"link{k}.{d}" for k, link in enumerate(arm.links, 1)
             for d in link.section.dimension_names()]  # fmt: skip
    names += [f"link{k}.length" for k in range(1, arm.n + 1)]
    names += [f"joint{k}.torque" for k in range(1, arm.n + 1)]
    return tuple(names)


def arm_nominal(arm: Arm, options: StudyOptions) -> np.ndarray:
    """The nominal values of :func:`arm_parameter_names` [m; the torque and joint errors 0]."""
    dims = [v for link in arm.links for v in link.section.dimensions.values()]
    joint = options.tolerances.joint_bands(arm.n)
    return np.array([*dims, *(link.length for link in arm.links),
                     *([0.0] * (arm.n + len(joint)))])  # fmt: skip


def arm_bands(arm: Arm, options: StudyOptions,
              motion: JointMotion | None = None) -> list[Band]:  # fmt: skip
    """Each parameter's band, in the order of :func:`arm_parameter_names`.

    A joint's torque band in N·m becomes a fraction of its peak nominal torque over
    ``motion`` (:meth:`crosslink.Tolerances.torque_offset`), which it then needs.
    """
    tol = options.tolerances
    links = list(enumerate(arm.links, 1))
    peaks = np.zeros(arm.n)
    if any(tol.torque_offset(k) for k, _ in links):
        if motion is None:
            raise InvalidParameterError("motion", None, "the arm's motion, to read a torque "
                                        "band in N·m against its peak nominal torque")  # fmt: skip
        peaks = peak_torques(arm.parameters(), motion)
    return [*(tol.band_for("dimension", d, v, k) for k, link in links
              for d, v in link.section.dimensions.items()),
            *(tol.band_for("length", "length", link.length, k) for k, link in links),
            *(tol.band_for("torque", "torque", float(peaks[k - 1]), k) for k, _ in links),
            *(band for _, band, _ in tol.joint_bands(arm.n))]  # fmt: skip


def torque_actuation(p_nom: Parameters, motion: JointMotion, options: StudyOptions,
                     joints: int) -> tuple[np.ndarray | None, np.ndarray | None]:  # fmt: skip
    """How each joint's torque error acts, as :func:`crosslink.control.integrate_arm` takes
    it: ``(peaks, relative)``.

    ``(None, None)`` where every error scales its command (``torque_error="relative"``,
    none in N·m); else each joint's peak nominal torque [N·m] (its error an offset δ peak),
    and which joints still scale theirs (None: none does).
    """  # noqa: D205
    tol = options.tolerances
    offset = np.array([tol.torque_offset(k) for k in range(1, joints + 1)])
    if options.torque_error != "peak" and not offset.any():
        return None, None
    relative = None if options.torque_error == "peak" else ~offset
    return peak_torques(p_nom, motion), relative


def _absolute(names: Sequence[str]) -> np.ndarray:
    """Which parameters are not fractions of a nominal size: the joints' (torque errors as
    fractions of the command, angle errors in rad).
    """  # noqa: D205
    return np.array([n.startswith("joint") for n in names])


def _uniform(arm: Arm, options: StudyOptions) -> np.ndarray:
    """Which of :func:`arm_parameter_names` are uniform (encoder and backlash errors)."""
    joint = options.tolerances.joint_bands(arm.n)
    n = len(_link_names(arm))
    return np.array([False] * n + [u for _, _, u in joint], dtype=bool)


def torque_columns(names: Sequence[str], joints: int) -> list[int]:
    """The columns of ``joint1.torque``, … among the parameters."""
    return [list(names).index(f"joint{k}.torque") for k in range(1, joints + 1)]


def joint_errors(names: Sequence[str], values: np.ndarray, joints: int) -> np.ndarray:
    """Each run's angle error of each joint [rad], shape (runs, joints): the sum of its
    offset, encoder and backlash errors (0 where it has none).
    """  # noqa: D205
    out = np.zeros((len(values), joints), dtype=values.dtype)
    for c, name in enumerate(names):
        head, _, tail = name.partition(".")
        if head.startswith("joint") and tail in JOINT_ERRORS:
            out[:, int(head[5:]) - 1] += values[:, c]
    return out


def check_bands(
    options: StudyOptions, links: Sequence[tuple[int, str, Section, float]], joints: int
) -> None:
    """Raise if a key of the options' drawing names no parameter of these links (and
    joints), or a band cannot apply to its size (:func:`band_rows`' links).

    Raises
    ------
    InvalidParameterError
        As :meth:`crosslink.Tolerances.check_drawing` and
        :meth:`crosslink.Tolerances.band_for`.
    """  # noqa: D205
    options.tolerances.check_drawing([
        *(("dimension", d, k) for k, _, s, _ in links for d in s.dimension_names()),
        *(("length", "length", k) for k in {k for k, *_ in links}),
        *(("torque", "torque", k) for k in range(1, joints + 1)),
    ])  # fmt: skip
    band_rows(options, links, joints)


def band_rows(
    options: StudyOptions, links: Sequence[tuple[int, str, Section, float]], joints: int
) -> list[dict[str, object]]:
    """Each uncertain parameter's band as it is given and as it resolves, one row each.

    Parameters
    ----------
    options : StudyOptions
    links : sequence of (link, label, Section, length [m])
        The links (1-based) and the sections they take; one link may take several
        sections in turn (the paper's comparison), each its own rows.
    joints : int
        How many joints have a torque error.

    Returns
    -------
    list of dict
        ``link``, ``section`` (the label; "" for a joint), ``parameter`` (``link1.t``,
        ``link1.length``, ``joint1.torque``), ``nominal`` [m; NaN for a torque],
        ``given`` (the drawing's text and key, or the band in %), ``lower``, ``upper``
        [m; NaN for a torque as a fraction, N·m for one in N·m] and ``lower_fraction``,
        ``upper_fraction`` [–; NaN for a torque in N·m, whose fraction is of the peak
        torque, which takes the motion].

    Raises
    ------
    InvalidParameterError
        As :meth:`crosslink.Tolerances.band_for`, for a band that cannot apply to its size.
    """
    tol = options.tolerances
    rows: list[dict[str, object]] = []

    def row(kind: str, name: str, link: int, label: str, nominal: float) -> None:
        entry = tol.drawing_for(kind, name, link)
        if kind == "torque" and tol.torque_offset(link):  # ± N·m: an offset of the command
            assert entry is not None
            spec = entry[1]
            rows.append({"link": link, "section": label, "parameter": f"joint{link}.torque",
                         "nominal": math.nan, "given": f"{format_spec(spec)} ({entry[0]})",
                         "lower": spec.lower, "upper": spec.upper,
                         "lower_fraction": math.nan, "upper_fraction": math.nan})  # fmt: skip
            return
        band = tol.band_for(kind, name, nominal, link)
        given = (f"{format_spec(entry[1])} ({entry[0]})" if entry is not None else
                 format_spec(Spec("fraction", band.lower, band.upper)))  # fmt: skip
        size = math.nan if kind == "torque" else nominal
        parameter = f"joint{link}.torque" if kind == "torque" else f"link{link}.{name}"
        rows.append({"link": link, "section": label, "parameter": parameter, "nominal": size,
                     "given": given, "lower": band.lower * size, "upper": band.upper * size,
                     "lower_fraction": band.lower, "upper_fraction": band.upper})  # fmt: skip

    for k, label, section, length in links:
        for d, v in section.dimensions.items():
            row("dimension", d, k, label, v)
        row("length", "length", k, label, length)
    for k in range(1, joints + 1):
        row("torque", "torque", k, "", 0.0)
    return rows


def _values(names: Sequence[str], nominal: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Runs' parameter values from fractions of nominal (the joints' errors as they are)."""
    values = nominal * (1 + fractions)
    absolute = _absolute(names)
    values[:, absolute] = fractions[:, absolute]
    return values


def arm_corners(arm: Arm, options: StudyOptions,
                motion: JointMotion | None = None) -> tuple[np.ndarray, ...]:  # fmt: skip
    """The worst-case design: coded levels, nominal values and every run's values.

    Each normal parameter at μ ± kσ (``worst_case_level``), each uniform one (a joint's
    encoder and backlash errors) at its band's edges.
    """
    names = arm_parameter_names(arm, options)
    tol = options.tolerances
    uniform = _uniform(arm, options)
    corners = [tol.corners_of(b, u)
               for b, u in zip(arm_bands(arm, options, motion), uniform,
                               strict=True)]  # fmt: skip
    low, high = (np.array(x) for x in zip(*corners, strict=True))
    levels, fractions = worst_case_design(names, low, high, tol.worst_case)
    nominal = arm_nominal(arm, options)
    return levels, nominal, _values(names, nominal, fractions)


_LinkColumns = tuple[Any, np.ndarray, tuple[Any, ...], np.ndarray]


def _link_columns(arm: Arm, values: np.ndarray) -> Iterator[_LinkColumns]:
    """Each link, its runs' dimensions (one row per dimension), section properties
    (:meth:`~crosslink.sections.Section.formula`'s) and lengths [m], from the runs' values.
    """  # noqa: D205
    col = 0
    n_dims = [len(link.section.dimension_names()) for link in arm.links]
    length_col = sum(n_dims)
    for k, link in enumerate(arm.links):
        dims = values[:, col : col + n_dims[k]].T
        col += n_dims[k]
        yield link, dims, link.section.formula(*dims), values[:, length_col + k]


def run_parameters(arm: planar.PlanarArm, values: np.ndarray) -> planar.ArmParameters:
    """Each run's dynamic parameters from its values (rows: runs)."""
    masses, lengths, inertias = [], [], []
    for link, _, props, l in _link_columns(arm, values):
        i_y, _ = in_plane_moments(props, link.in_plane_axis)
        m = link.density * props[0] * l
        masses.append(m)
        lengths.append(l)
        inertias.append(m * l**2 / 12 + link.density * l * i_y)
    columns = (np.column_stack(x) for x in (masses, lengths, inertias))
    # three columns (masses, lengths, inertias): pyright cannot count a generator's items
    return planar.ArmParameters.of(*columns, arm.payload_mass, arm.gravity)  # pyright: ignore[reportCallIssue]


def spatial_run_parameters(arm: spatial.SectionArm, values: np.ndarray
                           ) -> spatial.SpatialParameters:  # fmt: skip
    """Each run's dynamic parameters of a spatial arm from its values (rows: runs)."""
    dims, lengths = [], []
    for _, d, _, l in _link_columns(arm, values):
        dims.append(list(d))
        lengths.append(l)
    return arm.run_parameters(dims, np.column_stack(lengths))


def run_tips(arm: planar.PlanarArm, values: np.ndarray, lengths: np.ndarray, q_end: np.ndarray,
             options: StudyOptions) -> np.ndarray:  # fmt: skip
    """Each run's tip at its end angles ``q_end`` [rad], shape (N, 2) [m].

    Rigid links, or, with :attr:`StudyOptions.elastic`, each run's links bent by gravity at
    that pose (:func:`crosslink.linkbeams.static_tip_shift`), from its own dimensions and
    lengths (``values``, ``lengths`` [m]) and each link's material's E.
    """
    tips = planar.tip_position(lengths, q_end)
    if not options.elastic:
        return tips
    line, stiffness = [], []
    for link, dims, props, _ in _link_columns(arm, values):
        i_in, i_out = in_plane_moments(props, link.in_plane_axis)
        i_hw = link.section.offsets(*dims)[1]
        line.append(link.density * props[0])
        stiffness.append(material(link.material).youngs_modulus * (i_in * i_out - i_hw**2) / i_out)
    shift, _, _ = static_tip_shift(lengths, q_end, np.column_stack(line),
                                   np.column_stack(stiffness), arm.payload_mass,
                                   arm.gravity)  # fmt: skip
    return tips + shift


def check_planar(arm: object, motion: object, options: object, control: object
                 ) -> tuple[StudyOptions, Control]:  # fmt: skip
    """The options and the control of an arm's study (defaults for None), checked: a planar
    arm's or a spatial one's (:class:`~crosslink.spatial.SectionArm`).

    Raises
    ------
    InvalidParameterError
        For something that is not an arm, a motion, options or a control, a motion whose
        joints do not match the arm's, or a band of Young's modulus (an arm's links have
        their materials' E).
    """  # noqa: D205
    opts = StudyOptions() if options is None else options
    ctrl = Control() if control is None else control
    if not isinstance(arm, planar.PlanarArm | spatial.SectionArm):
        raise InvalidParameterError("arm", arm, "a PlanarArm or a SectionArm")
    if not isinstance(motion, JointMotion) or motion.n != arm.n:
        raise InvalidParameterError("motion", motion, f"a JointMotion with {arm.n} targets")
    if not isinstance(opts, StudyOptions):
        raise InvalidParameterError("options", opts, "a StudyOptions")
    if not isinstance(ctrl, Control):
        raise InvalidParameterError("control", ctrl, "a Control")
    if opts.tolerances.youngs_modulus is not None:
        raise InvalidParameterError(
            "tolerances.youngs_modulus", opts.tolerances.youngs_modulus,
            "None for an arm (each link's E is its material's)",
            "A band of E is the one-link study's: run_study, or crosslink study without [arm].",
        )  # fmt: skip
    links = list(enumerate(arm.links, 1))
    opts.tolerances.check_drawing([
        *(("dimension", d, k) for k, link in links for d in link.section.dimension_names()),
        *(("length", "length", k) for k, _ in links), *(("torque", "torque", k) for k, _ in links),
    ])  # fmt: skip
    return opts, ctrl


def _check_physical(values: npt.NDArray[np.inexact], fraction: np.ndarray, what: str) -> None:
    """Raise if a run has a size <= 0 or a torque error <= -100 % (not a physical arm)."""
    sizes, errors = values[:, ~fraction].real, values[:, fraction].real
    bad = np.any(sizes <= 0, axis=1) | np.any(errors <= -1, axis=1)
    if np.any(bad):
        raise InvalidParameterError(
            "tolerances", f"{int(bad.sum())} of {len(values)} {what}",
            "narrow enough that every sampled dimension and length stays > 0 and each torque "
            "error > -100 % (a normal model of such a wide band is not physical)",
            "Narrow the bands or raise sigma_level.",
        )  # fmt: skip


def _check_compared(link: object, n: int) -> None:
    if isinstance(link, bool) or not isinstance(link, int) or not 1 <= link <= n:
        raise InvalidParameterError("compared_link", link, f"a link number from 1 to {n}")


@dataclasses.dataclass(frozen=True, eq=False)
class UncertainArm:
    """An arm, its motion, its control and its conventions, with its uncertain parameters.

    Made by :meth:`link` (the paper's one-link arm) or :meth:`planar` (any planar arm).

    Attributes
    ----------
    name, case_name : str
        What tables call the arm and its motion.
    names : tuple of str
        The uncertain parameters, in the order of every values array's columns.
    nominal : numpy.ndarray, shape (p,)
        Their nominal values [m; a torque error's is 0].
    bands : tuple of Band
        Their tolerance bands [fractions of nominal; a torque error's of the command].
    fraction : numpy.ndarray of bool, shape (p,)
        Which parameters are not fractions of a nominal size — the torque errors (fractions
        of the command) and the joints' angle errors [rad]: their spread is not scaled by
        a nominal value.
    uniform : numpy.ndarray of bool, shape (p,)
        Which parameters are uniform on their band (a joint's encoder and backlash
        errors); the others are normal (default: none).
    target : numpy.ndarray, shape (2,)
        Where the nominal arm's tip aims at the end of the motion [m] (a spatial arm's:
        shape (3,)).
    options : StudyOptions
        The study's conventions (tolerances, torque-error model, solver, ...).
    outputs : tuple of str
        What :meth:`evaluate` returns, in its columns' order (:data:`LINK_OUTPUTS`,
        :data:`PLANAR_OUTPUTS` or :data:`SPATIAL_OUTPUTS`).
    reach : float
        The links' nominal total length [m] (the scale of the validity test's noise).
    unstable : bool
        Whether the arm is driven open loop under gravity (which amplifies small errors).
    compared_link : int
        The link whose section a comparison varies, 1-based (what a result is coloured
        and named by; default 1).
    """

    name: str
    case_name: str
    names: tuple[str, ...]
    nominal: np.ndarray
    bands: tuple[Band, ...]
    fraction: np.ndarray
    target: np.ndarray
    options: StudyOptions
    outputs: tuple[str, ...]
    reach: float
    unstable: bool
    runs: LinkRuns | None = dataclasses.field(default=None, repr=False)
    uniform: np.ndarray | None = dataclasses.field(default=None, repr=False)
    arm: Arm | None = dataclasses.field(default=None, repr=False)
    motion: JointMotion | None = dataclasses.field(default=None, repr=False)
    control: Control | None = dataclasses.field(default=None, repr=False)
    compared_link: int = 1

    # -- the two doors ------------------------------------------------------------------------
    @classmethod
    def link(
        cls,
        section: Section,
        case: Case | int,
        options: StudyOptions | None = None,
        name: str | None = None,
        case_name: str | None = None,
    ) -> UncertainArm:
        """The paper's arm: ``section`` on one link, open loop from 0, in ``case``.

        Parameters
        ----------
        section : Section
        case : Case or int
            A case, or the number of one of the paper's.
        options : StudyOptions, optional
            Default :class:`~crosslink.StudyOptions`.
        name, case_name : str, optional
            Identifiers in tables (default the section's kind and the case's label).

        Raises
        ------
        InvalidParameterError
            As :func:`crosslink.run_study`.
        """
        opts = options_from(options, {})
        [(label, sec)] = resolve_sections({name or getattr(section, "kind", "section"): section})
        if case_name is None:
            [(case_label, cas)] = resolve_cases([case])
        else:
            [(case_label, cas)] = resolve_cases({case_name: case})
        runs = prepare_runs(label, sec, case_label, cas, opts)
        l0, tf = opts.link_length, cas.theta_final
        return cls(
            name=label, case_name=case_label, names=runs.names, nominal=runs.nominal,
            bands=runs.bands, fraction=runs.absolute, uniform=runs.uniform,
            target=np.array([l0 * math.cos(tf), l0 * math.sin(tf)]), options=opts,
            outputs=LINK_OUTPUTS, reach=l0, unstable=cas.gravity > 0, runs=runs,
        )  # fmt: skip

    @classmethod
    def planar(
        cls,
        arm: planar.PlanarArm,
        motion: JointMotion,
        options: StudyOptions | None = None,
        control: Control | None = None,
        name: str = "",
        case_name: str = "",
        compared_link: int = 1,
    ) -> UncertainArm:
        """Any planar arm of one to three links, open loop or under joint PD.

        Parameters
        ----------
        arm : PlanarArm
        motion : JointMotion
            One target per joint.
        options : StudyOptions, optional
            Its tolerances, torque-error model, covariance, ellipse size and solver apply;
            link length, density, material and orientation are each link's own.
        control : Control, optional
            Default open loop (the paper's drive).
        name, case_name : str
            Identifiers in tables (default the links' families joined by "+", and the
            motion's name, or "move").
        compared_link : int
            The link whose section names and colours the arm in a comparison (1-based,
            default 1).

        Raises
        ------
        InvalidParameterError
            For something that is not an arm, a motion, options or a control, a motion
            whose joints do not match the arm's, a band of Young's modulus (the links of
            an arm have their materials' E), or a compared link not in 1 to n.
        """
        opts, ctrl = check_planar(arm, motion, options, control)
        if not isinstance(arm, planar.PlanarArm):
            raise InvalidParameterError("arm", arm, "a PlanarArm (a SectionArm is "
                                        "UncertainArm.spatial's)")  # fmt: skip
        target = planar.tip_position(arm.parameters().lengths, np.array(motion.targets))
        return cls._of_arm(arm, motion, opts, ctrl, (name, case_name), compared_link, target,
                           PLANAR_OUTPUTS, arm.gravity > 0)  # fmt: skip

    @classmethod
    def spatial(
        cls,
        arm: spatial.SectionArm,
        motion: JointMotion,
        options: StudyOptions | None = None,
        control: Control | None = None,
        name: str = "",
        case_name: str = "",
        compared_link: int = 1,
    ) -> UncertainArm:
        """A spatial arm of one to six joints whose links are sections, open loop or PD.

        Its parameters are named as a planar arm's (each link's dimensions and length,
        each joint's torque and angle errors); a link's length scales its DH row's a and d
        together. Its tip is the last link's frame origin, a point in space: its outputs
        are :data:`SPATIAL_OUTPUTS`, and a method's measures the error ellipsoid's.

        Parameters
        ----------
        arm : SectionArm
        motion : JointMotion
            One target per joint.
        options : StudyOptions, optional
            As :meth:`planar`; ``elastic`` is not available (a spatial arm's links bend in
            two planes and twist: their compliance is not modelled yet).
        control : Control, optional
            Default open loop.
        name, case_name : str
            Identifiers in tables (default the links' families joined by "+", and the
            motion's name, or "move").
        compared_link : int
            The link whose section names the arm in a comparison (1-based, default 1).

        Raises
        ------
        InvalidParameterError
            As :meth:`planar`, and for ``elastic`` options.
        """
        opts, ctrl = check_planar(arm, motion, options, control)
        if not isinstance(arm, spatial.SectionArm):
            raise InvalidParameterError("arm", arm, "a SectionArm (a PlanarArm is "
                                        "UncertainArm.planar's)")  # fmt: skip
        if opts.elastic:
            raise InvalidParameterError(
                "elastic", True, "False for a spatial arm (its links' bending in two planes "
                "and torsion are not modelled yet)")  # fmt: skip
        target = spatial.forward_kinematics(arm.parameters(), np.array(motion.targets))[:3, 3]
        return cls._of_arm(arm, motion, opts, ctrl, (name, case_name), compared_link, target,
                           SPATIAL_OUTPUTS, any(g != 0 for g in arm.gravity))  # fmt: skip

    @classmethod
    def _of_arm(cls, arm: Arm, motion: JointMotion, opts: StudyOptions, ctrl: Control,
                names: tuple[str, str], compared_link: int, target: np.ndarray,
                outputs: tuple[str, ...], gravity: bool) -> UncertainArm:  # fmt: skip
        """What :meth:`planar` and :meth:`spatial` share: the parameters of an arm of
        sections, its target and its outputs.
        """  # noqa: D205
        _check_compared(compared_link, arm.n)
        params = arm_parameter_names(arm, opts)
        return cls(
            name=names[0] or "+".join(link.section.kind for link in arm.links),
            case_name=names[1] or motion.name or "move",
            names=params, nominal=arm_nominal(arm, opts),
            bands=tuple(arm_bands(arm, opts, motion)),
            fraction=_absolute(params), uniform=_uniform(arm, opts),
            target=np.asarray(target, dtype=float), options=opts, outputs=outputs,
            reach=float(sum(link.length for link in arm.links)),
            unstable=ctrl.kind == "open-loop" and gravity,
            arm=arm, motion=motion, control=ctrl, compared_link=compared_link,
        )  # fmt: skip

    # -- what every method asks of it ----------------------------------------------------------
    @property
    def section(self) -> Section:
        """The compared link's section (the paper's arm's one section)."""
        if self.runs is not None:
            return self.runs.section
        return self._planar()[0].links[self.compared_link - 1].section

    @property
    def n_links(self) -> int:
        """How many links the arm has."""
        return 1 if self.runs is not None else self._planar()[0].n

    def sensitivities(self) -> tuple[Sensitivity, ...]:
        """The paper's inertia sensitivity (TI, K, c_i, L) of each link, base first.

        The paper's arm's under the study's conventions (link length, density, orientation,
        the payload); an arm's by :func:`link_sensitivity`. With the length's coefficient
        where the options include it (``include_length_sensitivity``).
        """
        o = self.options
        if self.runs is not None:
            return (inertia_sensitivity(self.runs.section, o.link_length, o.density,
                                        self.runs.case.payload_mass, o.in_plane_axis,
                                        o.include_length_sensitivity),)  # fmt: skip
        return link_sensitivity(self._planar()[0], o.include_length_sensitivity)

    @property
    def uniforms(self) -> np.ndarray:
        """:attr:`uniform`, all False when not given."""
        if self.uniform is None:
            return np.zeros(len(self.names), dtype=bool)
        return np.asarray(self.uniform, dtype=bool)

    def distribution(self) -> tuple[np.ndarray, np.ndarray]:
        """Mean and σ of each parameter [m; a torque error as a fraction; rad].

        Centred in its band, both scaled by the nominal value (a joint's errors by 1: they
        are not fractions of a size). A normal parameter's σ is half-width / σ-level; a
        uniform one's (:attr:`uniform`) half-width / √3.
        """
        tol = self.options.tolerances
        centre = np.array([b.centre for b in self.bands])
        sigma = np.array([b.half_width / math.sqrt(3) if u else tol.sigma(b)
                          for b, u in zip(self.bands, self.uniforms, strict=True)])  # fmt: skip
        scale = np.where(self.fraction, 1.0, self.nominal)
        return self.nominal + scale * centre, scale * sigma

    def values_at(self, z: np.ndarray, widen: np.ndarray | float = 1.0) -> np.ndarray:
        """Parameter values from standard normal draws ``z`` (rows: runs; columns: names).

        A normal parameter at μ + σ z; a uniform one at μ + h (2 Φ(z) − 1), h its
        half-width, so that Φ maps a normal draw (or a Sobol' point through the normal
        quantile) to the uniform. ``widen`` multiplies every spread (σ and h) [–].
        """
        mean, sigma = self.distribution()
        return mean + sigma * widen * self.standardised(z)

    def standardised(self, z: np.ndarray) -> np.ndarray:
        """Standard normal draws as each parameter's deviation in σ: z itself for a normal
        parameter, √3 (2 Φ(z) − 1) for a uniform one (linear in its value, as the validity
        test's levels must be).
        """  # noqa: D205
        uniform = self.uniforms
        if not uniform.any():
            return z
        from scipy.special import ndtr

        return np.where(uniform, math.sqrt(3) * (2 * ndtr(z) - 1), z)  # h = √3 σ

    def corners(self) -> tuple[np.ndarray, np.ndarray]:
        """The worst-case design: every run's coded levels (±1) and values."""
        if self.runs is not None:
            return self.runs.levels, self.runs.values
        arm, motion, _ = self._planar()
        levels, _, values = arm_corners(arm, self.options, motion)
        return levels, values

    def tips(self, values: np.ndarray, what: str = "runs") -> np.ndarray:
        """The tip at the end of the motion of runs with these values [m], shape (N, 2).

        A spatial arm's has shape (N, 3).

        ``values`` (rows: runs; columns: :attr:`names`) may be complex: a complex step
        passes through the dynamics. ``what`` names the runs in an error.

        Raises
        ------
        InvalidParameterError
            If a run has a size <= 0 or a torque error <= -100 %.
        ComputationTimeout, IntegrationError
            As :func:`crosslink.run_study`.
        """
        return self.ends(values, what)[0]

    def ends(self, values: np.ndarray, what: str = "runs") -> tuple[np.ndarray, np.ndarray]:
        """:meth:`tips` and each run's end joint angles [rad], shape (N, joints)."""
        _check_physical(values, self.fraction, what)
        opts = self.options
        if self.runs is not None:
            runs = self.runs
            angles, _ = integrate_batch(runs.coefficients(values, opts), opts.solver)
            angles = angles + runs.joint_error(values)  # the joint's true angle
            length = values[:, runs.names.index(LENGTH)]
            ends = np.column_stack([length * np.cos(angles), length * np.sin(angles)])
            if opts.elastic:
                ends = ends + elastic_shift(runs.section, runs.case, values, angles, opts)
            return ends, angles[:, None]
        arm, motion, ctrl = self._planar()
        if isinstance(arm, spatial.SectionArm):
            return self._spatial_ends(arm, motion, ctrl, values)
        params = run_parameters(arm, values)
        p_nom = arm.parameters()
        peaks, relative = torque_actuation(p_nom, motion, opts, arm.n)
        torques = values[:, torque_columns(self.names, arm.n)]
        q_end = integrate_arm(params, p_nom, motion, torques, opts.solver, ctrl,
                              pd_gains(p_nom, motion, ctrl), peaks,
                              relative=relative)  # fmt: skip
        q_end = q_end + joint_errors(self.names, values, arm.n)  # the joints' true angles
        return run_tips(arm, values, params.lengths, q_end, opts), q_end

    def _spatial_ends(self, arm: spatial.SectionArm, motion: JointMotion, ctrl: Control,
                      values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """:meth:`ends` of a spatial arm: its tips in space, shape (N, 3) [m]."""
        frames, q_end = self._spatial_frames(arm, motion, ctrl, values)
        return frames[..., :3, 3], q_end

    def _spatial_frames(self, arm: spatial.SectionArm, motion: JointMotion, ctrl: Control,
                        values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """Each run's tool frame at the end of the motion, shape (N, 4, 4), and its end joint
        angles [rad].
        """  # noqa: D205
        opts = self.options
        params = spatial_run_parameters(arm, values)
        p_nom = arm.parameters()
        peaks, relative = torque_actuation(p_nom, motion, opts, arm.n)
        torques = values[:, torque_columns(self.names, arm.n)]
        q_end = integrate_arm(params, p_nom, motion, torques, opts.solver, ctrl,
                              pd_gains(p_nom, motion, ctrl), peaks,
                              relative=relative)  # fmt: skip
        q_end = q_end + joint_errors(self.names, values, arm.n)  # the joints' true angles
        return spatial.forward_kinematics(params, q_end), q_end

    def evaluate(self, values: np.ndarray) -> np.ndarray:
        """Every output (:attr:`outputs`) of runs with these values, shape (N, outputs).

        The distance of the tip from the target and its error in x and y [m]; a spatial
        arm's in z too, and its tool's orientation error, the rotation vector of R Rₜᵀ
        [rad]; the paper's arm's also the link's static deflection under its weight and the
        payload at the end of the motion [m] (:func:`crosslink.beam.gravity_sag`), E each
        run's own where it has a band.
        """
        arm = self.arm
        if isinstance(arm, spatial.SectionArm):
            _, motion, ctrl = self._planar()
            _check_physical(values, self.fraction, "model runs")
            frames, _ = self._spatial_frames(arm, motion, ctrl, values)
            goal = spatial.forward_kinematics(arm.parameters(), np.array(motion.targets))
            error = frames[:, :3, 3] - self.target
            turn = spatial.rotation_vector(frames[:, :3, :3] @ goal[:3, :3].T)
            return np.column_stack([np.sqrt(np.sum(error**2, axis=1)), error, turn])
        error = self.tips(values, "model runs") - self.target
        out = [np.sqrt(np.sum(error**2, axis=1)), *error.T]
        if self.runs is not None:
            runs, opts = self.runs, self.options
            n_dim = len(runs.section.dimension_names())
            young = runs.names.index(YOUNGS) if YOUNGS in runs.names else None
            modulus = (values[:, young] if young is not None
                       else material(opts.material).youngs_modulus)  # fmt: skip
            length = values[:, runs.names.index(LENGTH)]
            case = runs.case
            sag = gravity_sag(runs.section, values[:, :n_dim].T, length, opts.density, modulus,
                              case.payload_mass, case.gravity, opts.in_plane_axis)  # fmt: skip
            out.append(np.broadcast_to(sag, (len(values),)))
        return np.column_stack(out)

    def model(self) -> Callable[[np.ndarray], np.ndarray]:
        """:meth:`evaluate` as a function of the values alone (for a sampling method)."""
        return self.evaluate

    def jacobian(self, at: np.ndarray) -> np.ndarray:
        """∂(tip)/∂(parameters) at ``at`` [m per unit], exact by the complex step.

        Shape (2, p); a spatial arm's (3, p), with ∂(tip z). One complex run per parameter,
        in one batch.
        """
        n = len(at)
        values = np.tile(np.asarray(at).astype(complex), (n, 1))
        h = np.where(at != 0, np.abs(at), 1.0) * _STEP
        values[np.arange(n), np.arange(n)] += 1j * h
        ends: npt.NDArray[np.inexact] = self.tips(values, "complex-step runs")
        return (ends.imag / h[:, None]).T

    def validity(self, levels: np.ndarray, tips: np.ndarray, joint_angles: np.ndarray
                 ) -> Validity:  # fmt: skip
        """Whether the runs' tips [m] spread like an ellipse (:func:`crosslink.study.validity_of`).

        ``levels`` are the runs' coded or standardised deviations; the spread of the end
        angles is the joint's for the paper's arm, the tip's direction for an arm.
        """
        angles = (joint_angles[:, 0] if self.runs is not None
                  else np.arctan2(tips[:, 1], tips[:, 0]))  # fmt: skip
        return validity_of(levels, tips, angles, self.options.nonlinearity_limit, self.reach,
                           self.unstable)  # fmt: skip

    def torque_units(self) -> np.ndarray:
        """N·m per unit of each parameter that is a torque error given in N·m (the joint's
        peak nominal torque, :meth:`crosslink.Tolerances.torque_offset`); NaN elsewhere.
        """  # noqa: D205
        out = np.full(len(self.names), np.nan)
        tol = self.options.tolerances
        if self.runs is not None:
            if tol.torque_offset(1) and self.runs.torque_peak is not None:
                out[list(self.names).index(TORQUE)] = self.runs.torque_peak
            return out
        arm, motion, _ = self._planar()
        joints = [k for k in range(1, arm.n + 1) if tol.torque_offset(k)]
        if joints:
            peaks = peak_torques(arm.parameters(), motion)
            for k in joints:
                out[list(self.names).index(f"joint{k}.torque")] = peaks[k - 1]
        return out

    def _planar(self) -> tuple[Arm, JointMotion, Control]:
        arm, motion, ctrl = self.arm, self.motion, self.control
        assert arm is not None  # made by planar()
        assert motion is not None
        assert ctrl is not None
        return arm, motion, ctrl

    @property
    def n_parameters(self) -> int:
        """How many uncertain parameters p."""
        return len(self.names)

    @property
    def corner_count(self) -> int:
        """Runs of the worst-case design (2^p)."""
        return 2 ** len(self.names)


def link_sensitivity(
    arm: planar.PlanarArm | spatial.SectionArm, include_length: bool = False
) -> tuple[Sensitivity, ...]:
    """The paper's inertia sensitivity (TI, K, c_i, L) of each link, base first.

    Each link's own pseudo-inertia matrix (the paper's Eq. 2-3, with its own length, density
    and orientation); the payload, a point mass at the last link's tip, counts in the last
    link's J₄₄, as the one-link study counts it, and in no other link's. A spatial arm's
    link (:class:`~crosslink.spatial.SectionLink`) takes its section's height as the
    paper's in-plane direction (its bending about the section's width), whatever its roll,
    and leaves its lumped masses out, as the paper's link has none.

    Raises
    ------
    InvalidParameterError
        For something that is not a :class:`~crosslink.planar.PlanarArm` or a
        :class:`~crosslink.spatial.SectionArm`.
    """
    if not isinstance(arm, planar.PlanarArm | spatial.SectionArm):
        raise InvalidParameterError("arm", arm, "a PlanarArm or a SectionArm")
    last = arm.n
    return tuple(
        inertia_sensitivity(
            link.section,
            link.length,
            cast(float, link.density),  # a link resolves its material's density
            arm.payload_mass if k == last else 0.0,
            link.in_plane_axis if isinstance(link, planar.Link) else "height",
            include_length,
        )
        for k, link in enumerate(arm.links, 1)
    )
