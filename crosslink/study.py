"""One call that runs the paper's worst-case study and returns a result object.

All quantities in SI: m, kg, s, rad, N·m.

:func:`run_study` takes sections, cases and :class:`StudyOptions` (every convention the
paper leaves open, each with a stated default), builds the 2^n worst-case runs of every
section in every case, integrates them all in one batched solve and returns a
:class:`StudyResult` with the measures of each section × case, every run's parameters
and end position, and the sensitivity of each section.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, cast

import numpy as np
import pandas as pd

from .arm import MAX_LINK_LENGTH, MIN_LINK_LENGTH, gravity_coefficient, joint_inertia
from .beam import BeamMeasures, gravity_sag, measures_on_grid, motion_grid
from .case import Case
from .dynamics import (
    TORQUE_ERROR_MODELS,
    RunCoefficients,
    SolverOptions,
    integrate_batch,
    peak_torque,
    run_coefficients,
)
from .errors import (
    CrosslinkError,
    IntegrationError,
    InvalidParameterError,
    check_choice,
    check_number,
)
from .materials import MAX_DENSITY, MIN_DENSITY, Material, material
from .metrics import COVARIANCE_KINDS, EllipseMeasures, ellipse_measures, measure_columns
from .sections import IN_PLANE_AXES, Section, in_plane_moments
from .sensitivity import Sensitivity, inertia_sensitivity
from .uncertainty import Band, Tolerances, worst_case_design

__all__ = [
    "MAX_DENSITY",
    "MAX_LINK_LENGTH",
    "CaseResult",
    "LinkRuns",
    "RunHistory",
    "StudyOptions",
    "StudyResult",
    "Validity",
    "check_drawing",
    "combined_warning",
    "options_from",
    "parameter_names",
    "prepare_runs",
    "resolve_cases",
    "resolve_sections",
    "run_history",
    "run_study",
    "sensitivity_table",
    "torque_model",
    "validity_of",
]


LENGTH = "link_length"
TORQUE = "torque_error"
#: The prefix of the joint's own angle errors among the parameters (``joint1.offset``).
JOINT = "joint1."
#: The name of the link's Young's modulus E [Pa] among the uncertain parameters, when
#: :attr:`Tolerances.youngs_modulus <crosslink.Tolerances>` gives it a band.
YOUNGS = "youngs_modulus"


@dataclasses.dataclass(frozen=True)
class StudyOptions:
    """Every convention of a study, each with its default. Frozen and hashable.

    Parameters
    ----------
    link_length : float
        Link length l [m] (default 0.5; the paper does not state one).
    density : float
        Link density ρ [kg/m³] (default 7850, steel; see :data:`crosslink.MATERIALS`).
    in_plane_axis : {"height", "width"}
        Which section direction lies in the plane of motion (default "height":
        b of a rectangle, h of a trapezoid).
    tolerances : Tolerances
        Bands of dimensions, length and torque, σ level and worst-case level.
    torque_error : {"relative", "peak"}
        The torque error is a fraction of the instantaneous nominal torque (default)
        or of its peak magnitude max abs(τ_nom) over the motion (the paper's "pull-out torque").
    covariance : {"sample", "population"}
        Covariance of the end positions divided by N - 1 (default, MATLAB's ``cov``)
        or by N.
    ellipse_scale : float
        Semi-axes of the performance ellipse are ``ellipse_scale`` √λ (default 3).
    include_length_sensitivity : bool
        Add c_l = l ∂K/∂l to the sensitivities and to L (default False).
    solver : SolverOptions
        Integration method and tolerances (default DOP853, rtol 1e-12, atol 1e-14).
    nonlinearity_limit : float
        Warn when more than this fraction of the end positions' variance is not
        explained by a linear model in the parameters (default 0.01).
    elastic : bool
        Add to every run's end position the quasi-static tip deflection of its own
        (perturbed) link under gravity and the payload at the end of the motion, where the
        arm is at rest (default False: the paper's rigid link). See
        :func:`crosslink.beam.gravity_sag`; E is the material's. For a planar arm, every
        link's (:func:`crosslink.linkbeams.static_tip_shift`), E each link's material's.
    material : str or Material
        The link's material for its beam measures: Young's modulus and yield strength
        (default "steel"; see :mod:`crosslink.materials`). The density of the study is
        ``density``, so the beam and the rigid-body dynamics weigh the same link; the
        command line's ``--material`` sets both.
    """

    link_length: float = 0.5
    density: float = 7850.0
    in_plane_axis: str = "height"
    tolerances: Tolerances = Tolerances()
    torque_error: str = "relative"
    covariance: str = "sample"
    ellipse_scale: float = 3.0
    include_length_sensitivity: bool = False
    solver: SolverOptions = SolverOptions()
    nonlinearity_limit: float = 0.01
    material: str | Material = "steel"
    elastic: bool = False

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        material(self.material)  # a known name or a Material
        if not isinstance(self.elastic, bool):
            raise InvalidParameterError("elastic", self.elastic, "True or False")
        set_(
            self,
            "link_length",
            check_number(
                "link_length",
                self.link_length,
                low=MIN_LINK_LENGTH,
                low_open=False,
                high=MAX_LINK_LENGTH,
                unit="m",
            ),
        )
        set_(
            self,
            "density",
            check_number(
                "density",
                self.density,
                low=MIN_DENSITY,
                low_open=False,
                high=MAX_DENSITY,
                unit="kg/m³",
            ),
        )
        check_choice("in_plane_axis", self.in_plane_axis, IN_PLANE_AXES)
        check_choice("torque_error", self.torque_error, TORQUE_ERROR_MODELS)
        check_choice("covariance", self.covariance, COVARIANCE_KINDS)
        set_(
            self,
            "ellipse_scale",
            check_number("ellipse_scale", self.ellipse_scale, low=0.0, high=100.0),
        )
        set_(
            self,
            "nonlinearity_limit",
            check_number("nonlinearity_limit", self.nonlinearity_limit, low=0.0, high=1.0),
        )
        if not isinstance(self.include_length_sensitivity, bool):
            raise InvalidParameterError(
                "include_length_sensitivity", self.include_length_sensitivity, "True or False"
            )
        for name, cls in (("tolerances", Tolerances), ("solver", SolverOptions)):
            if not isinstance(getattr(self, name), cls):
                raise InvalidParameterError(name, getattr(self, name), f"a {cls.__name__}")
        if self.tolerances.youngs_modulus is not None and not self.elastic:
            raise InvalidParameterError(
                "tolerances.youngs_modulus",
                self.tolerances.youngs_modulus,
                "None unless elastic is on",
                "E moves the tip only through the link's deflection: turn on the elastic "
                "end position (elastic=True, --elastic) or leave E certain.",
            )


@dataclasses.dataclass(frozen=True)
class Validity:
    """Whether the performance ellipse describes the spread of the end positions.

    Attributes
    ----------
    end_angle_spread : float
        max - min of the runs' end angles [rad].
    nonlinearity : float
        Fraction of the end positions' variance that a linear model in the
        parameters' coded levels does not explain (0 for a linear response).
    warning : str
        Plain-language warning, or ``""`` when the ellipse is a fair description.
    """

    end_angle_spread: float
    nonlinearity: float
    warning: str


@dataclasses.dataclass(frozen=True, eq=False)
class CaseResult:
    """Worst-case study of one section in one case.

    Attributes
    ----------
    section_name, case_name : str
        Identifiers used in tables.
    section : Section
    case : Case
    parameter_names : tuple of str
        The uncertain parameters: the section's dimensions, ``"link_length"`` and
        ``"torque_error"``.
    nominal_values : numpy.ndarray, shape (n,)
        Nominal values [m for dimensions and length; the torque error's is 0].
    levels : numpy.ndarray, shape (N, n)
        Coded level (-1 or +1) of each parameter in each run.
    parameter_values : numpy.ndarray, shape (N, n)
        Actual values [m; the torque error as a fraction].
    end_angles : numpy.ndarray, shape (N,)
        θ(T) of each run [rad]: the joint's true angle, with its own angle errors when it
        has them (:class:`~crosslink.JointErrors`).
    end_positions : numpy.ndarray, shape (N, 2)
        l' (cos θ(T), sin θ(T)) of each run [m].
    target : tuple of float
        l (cos θf, sin θf) [m].
    nominal_end_position : tuple of float
        End position of the run with every parameter at its nominal value [m].
    torque_peak : float or None
        max abs(τ_nom) over the motion [N·m] for the "peak" torque-error model (None for
        "relative", which does not need it; see :func:`crosslink.dynamics.peak_torque`).
    measures : EllipseMeasures
    sensitivity : Sensitivity
    validity : Validity
    beam : BeamMeasures
        The link as a beam in this case (:mod:`crosslink.beam`).
    """

    section_name: str
    case_name: str
    section: Section
    case: Case
    parameter_names: tuple[str, ...]
    nominal_values: np.ndarray
    levels: np.ndarray
    parameter_values: np.ndarray
    end_angles: np.ndarray
    end_positions: np.ndarray
    target: tuple[float, float]
    nominal_end_position: tuple[float, float]
    torque_peak: float | None
    measures: EllipseMeasures
    sensitivity: Sensitivity
    validity: Validity
    beam: BeamMeasures

    @property
    def n_parameters(self) -> int:
        """Number of uncertain parameters n."""
        return len(self.parameter_names)

    @property
    def n_runs(self) -> int:
        """Number of worst-case runs, 2^n."""
        return len(self.end_angles)

    @property
    def nominal_error(self) -> float:
        """Distance of the nominal run's end from the target [m] (integration error)."""
        return float(np.hypot(*np.subtract(self.nominal_end_position, self.target)))

    def row(self) -> dict[str, Any]:
        """The result as one table row (SI units)."""
        m, s, v = self.measures, self.sensitivity, self.validity
        return {
            "section": self.section_name,
            "case": self.case_name,
            "n_parameters": self.n_parameters,
            "n_runs": self.n_runs,
            **measure_columns(m),
            "end_angle_spread": v.end_angle_spread,
            "nonlinearity": v.nonlinearity,
            "nominal_error": self.nominal_error,
            "TI": s.total_inertia,
            "K": s.trace,
            "L": s.vector_length,
            "warning": v.warning,
            "mass": self.beam.mass,
            "EI": self.beam.bending_stiffness,
            "static_deflection": self.beam.static_deflection,
            "worst_static_deflection": self.beam.worst_static_deflection,
            "peak_root_moment": self.beam.peak_root_moment,
            "peak_stress": self.beam.peak_stress,
            "safety_factor": self.beam.safety_factor,
            "first_frequency": self.beam.first_frequency,
            "section_area": self.section.properties.area,  # "area" is the ellipse's
        }

    def runs_frame(self) -> pd.DataFrame:
        """Every run's parameters and end position, one row per run (SI units)."""
        frame = pd.DataFrame(self.parameter_values, columns=list(self.parameter_names))
        frame.insert(0, "run", np.arange(1, self.n_runs + 1))
        frame.insert(0, "case", self.case_name)
        frame.insert(0, "section", self.section_name)
        frame["end_angle"] = self.end_angles
        frame["end_x"] = self.end_positions[:, 0]
        frame["end_y"] = self.end_positions[:, 1]
        return frame


@dataclasses.dataclass(frozen=True, eq=False)
class StudyResult:
    """Results of :func:`run_study`: one :class:`CaseResult` per section × case.

    Attributes
    ----------
    options : StudyOptions
    results : tuple of CaseResult
        Ordered case by case, sections in the order given.
    seconds : float
        Wall time of the study [s].
    """

    options: StudyOptions
    results: tuple[CaseResult, ...]
    seconds: float

    @property
    def section_names(self) -> tuple[str, ...]:
        """Section identifiers, in order."""
        return tuple(dict.fromkeys(r.section_name for r in self.results))

    @property
    def case_names(self) -> tuple[str, ...]:
        """Case identifiers, in order."""
        return tuple(dict.fromkeys(r.case_name for r in self.results))

    def get(self, section: str, case: str | int) -> CaseResult:
        """The result of one section in one case.

        Raises
        ------
        InvalidParameterError
            If that pair is not in the study.
        """
        for r in self.results:
            if r.section_name == section and r.case_name == str(case):
                return r
        raise InvalidParameterError(
            "section, case",
            (section, case),
            f"a pair from sections {', '.join(self.section_names)} and cases "
            f"{', '.join(self.case_names)}",
        )

    def to_dataframe(self) -> pd.DataFrame:
        """One row per section × case: MPP, MPD, covariance, ellipse, TI, K, L, warning."""
        return pd.DataFrame([r.row() for r in self.results])

    def runs_dataframe(self) -> pd.DataFrame:
        """Every run of every section × case (parameters and end position)."""
        frames = [r.runs_frame() for r in self.results]
        dims: list[str] = []
        joint: list[str] = []
        for r in self.results:
            joint += [n for n in r.parameter_names if n.startswith(JOINT) and n not in joint]
            dims += [n for n in r.parameter_names
                     if n not in (*dims, *joint, LENGTH, YOUNGS, TORQUE)]  # fmt: skip
        young = [YOUNGS] if any(YOUNGS in r.parameter_names for r in self.results) else []
        order = ["section", "case", "run", *dims, LENGTH, *young, TORQUE, *joint, "end_angle",
                 "end_x", "end_y"]  # fmt: skip
        return pd.concat(frames, ignore_index=True).reindex(columns=order)

    def sensitivity_dataframe(self) -> pd.DataFrame:
        """TI, K, each c_i and L per section (and payload, which enters K)."""
        return _sensitivity_frame((r.section_name, r.case.payload_mass, r.sensitivity)
                                  for r in self.results)  # fmt: skip


def _sensitivity_frame(entries: Any) -> pd.DataFrame:
    """The sensitivity table from (section name, payload mass, InertiaSensitivity) rows."""
    rows, seen = [], set()
    for section_name, payload_mass, s in entries:
        key = (section_name, payload_mass)
        if key in seen:
            continue
        seen.add(key)
        row = {
            "section": section_name,
            "payload_mass": payload_mass,
            "TI": s.total_inertia,
            "K": s.trace,
            "eigenvalue_sum": s.eigenvalue_sum,
        }
        row.update({f"c_{name}": c for name, c in s.coefficients})
        row["L"] = s.vector_length
        rows.append(row)
    frame = pd.DataFrame(rows)
    coeffs = [c for c in frame.columns if c.startswith("c_")]
    ordered = sorted(coeffs, key=lambda c: (c == "c_link_length", coeffs.index(c)))
    head = ["section", "payload_mass", "TI", "K", "eigenvalue_sum"]
    return cast(pd.DataFrame, frame[[*head, *ordered, "L"]])


def sensitivity_table(
    sections: Any = None, cases: Any = None, options: StudyOptions | None = None, **overrides: Any
) -> pd.DataFrame:
    """The table of :meth:`StudyResult.sensitivity_dataframe`, without integrating anything.

    The sensitivity of the inertia matrix depends on the section, the link length, the
    density and the payload, not on the motion, so no run is needed. Arguments as for
    :func:`run_study`.
    """
    opts = options_from(options, overrides)
    return _sensitivity_frame(
        (name, case.payload_mass,
         inertia_sensitivity(section, opts.link_length, opts.density, case.payload_mass,
                             opts.in_plane_axis, opts.include_length_sensitivity))
        for _, case in resolve_cases(cases) for name, section in resolve_sections(sections)
    )  # fmt: skip


# --------------------------------------------------------------------------------------


def resolve_sections(sections: Any) -> list[tuple[str, Section]]:
    """(name, section) pairs from what :func:`run_study` takes as ``sections``.

    Raises
    ------
    InvalidParameterError
        For an unknown paper section, something that is not a section, a name given twice,
        or no section.
    """
    from .presets import PAPER_SECTIONS

    if sections is None:
        return list(PAPER_SECTIONS.items())
    if isinstance(sections, Section | str):
        sections = [sections]
    items: list[tuple[str, Any]]
    if isinstance(sections, Mapping):
        items = [(str(k), v) for k, v in sections.items()]
    elif isinstance(sections, Iterable):
        items = []
        for s in sections:
            if isinstance(s, str):
                check_choice("section", s, tuple(PAPER_SECTIONS))
                items.append((s, PAPER_SECTIONS[s]))
            else:
                items.append((getattr(s, "kind", repr(s)), s))
    else:
        raise InvalidParameterError("sections", sections, "section names or Section objects")
    names = [n for n, _ in items]
    for name, s in items:
        if not isinstance(s, Section):
            raise InvalidParameterError(f"sections[{name!r}]", s, "a Section")
        if names.count(name) > 1:
            raise InvalidParameterError(
                "sections",
                name,
                "listed once",
                "To compare two sections of one kind, pass a mapping {name: section}.",
            )
    if not items:
        raise InvalidParameterError("sections", sections, "at least one section")
    return items


def resolve_cases(cases: Any) -> list[tuple[str, Case]]:
    """(name, case) pairs from what :func:`run_study` takes as ``cases``.

    Raises
    ------
    InvalidParameterError
        For an unknown paper case, something that is not a case, a case given twice, or no
        case.
    """
    from .presets import PAPER_CASES, case_label

    if cases is None:
        return [(str(k), v) for k, v in PAPER_CASES.items()]
    if isinstance(cases, Case | int | str):
        cases = [cases]
    items: list[tuple[str, Any]] = []
    if isinstance(cases, Mapping):
        items = [(str(k), v) for k, v in cases.items()]
    elif isinstance(cases, Iterable) and not isinstance(cases, bytes):
        for c in cases:
            if isinstance(c, Case):
                items.append((case_label(c), c))
                continue
            key = c
            if isinstance(c, str) and c.strip().isdigit():
                key = int(c)
            try:
                known = not isinstance(key, bool) and key in PAPER_CASES
            except TypeError:  # unhashable, e.g. a list
                known = False
            if not known:
                raise InvalidParameterError("case", c, "one of the paper's cases 1, 2, 3, 4")
            items.append((str(key), PAPER_CASES[key]))
    else:
        raise InvalidParameterError("cases", cases, "case numbers or Case objects")
    for name, c in items:
        if not isinstance(c, Case):
            raise InvalidParameterError(f"cases[{name!r}]", c, "a Case")
    names = [n for n, _ in items]
    if not items:
        raise InvalidParameterError("cases", cases, "at least one case")
    repeated = next((n for n in names if names.count(n) > 1), None)
    if repeated is not None:
        raise InvalidParameterError(
            "cases",
            names,
            "each case listed once",
            f"Case {repeated!r} is listed {names.count(repeated)} times (a Case equal to one "
            "of the paper's takes its number). To run one case twice under two names, give "
            "each a name: Case(..., name='...') or a mapping {name: case}.",
        )
    return items


def options_from(options: StudyOptions | None, overrides: Mapping[str, Any]) -> StudyOptions:
    """``options`` (default :class:`StudyOptions`) with ``overrides`` of its fields.

    Raises
    ------
    InvalidParameterError
        For options that are not a StudyOptions, or an override that is not one of its fields.
    """
    opts = StudyOptions() if options is None else options
    if not isinstance(opts, StudyOptions):
        raise InvalidParameterError("options", opts, "a StudyOptions")
    fields = {f.name for f in dataclasses.fields(StudyOptions)}
    for name in overrides:
        if name not in fields:
            raise InvalidParameterError(
                name, overrides[name], "one of the options " + ", ".join(sorted(fields))
            )
    return dataclasses.replace(opts, **overrides) if overrides else opts


@dataclasses.dataclass(frozen=True)
class LinkRuns:
    """The worst-case runs of one section in one case, before integration (:func:`prepare_runs`).

    The one-link arm's own closed form: its parameters, nominal values and bands, the coded
    levels and values of every run, the nominal arm's M11 [kg·m²] and G [N·m] (and its peak
    torque [N·m] for the "peak" torque-error model), and the runs' coefficients of the
    normalised forward dynamics, the nominal run last.
    """

    section_name: str
    case_name: str
    section: Section
    case: Case
    names: tuple[str, ...]
    bands: tuple[Band, ...]
    nominal: np.ndarray
    levels: np.ndarray
    values: np.ndarray
    inertia: float
    gravity: float
    torque_peak: float | None
    coeffs: RunCoefficients
    uniform: np.ndarray

    @property
    def absolute(self) -> np.ndarray:
        """Which parameters are not scaled by a nominal size: the torque error (a fraction
        of the command) and the joint's angle errors [rad].
        """  # noqa: D205
        return np.array([n == TORQUE or n.startswith(JOINT) for n in self.names])

    def joint_error(self, values: np.ndarray) -> np.ndarray:
        """Each run's joint angle error [rad] (:class:`~crosslink.JointErrors`; 0 if none)."""
        columns = [k for k, n in enumerate(self.names) if n.startswith(JOINT)]
        return values[:, columns].sum(axis=1) if columns else np.zeros(len(values))

    def coefficients(self, values: np.ndarray, opts: StudyOptions) -> RunCoefficients:
        """Forward-dynamics coefficients of runs with any parameter values (rows)."""
        return _coefficients(self.section, self.case, opts, values, self.inertia, self.gravity,
                             self.torque_peak, self.names.index(TORQUE))  # fmt: skip


def _coefficients(
    section: Section,
    case: Case,
    opts: StudyOptions,
    values: np.ndarray,
    inertia: float,
    gravity: float,
    torque_peak: float | None,
    torque: int,
) -> RunCoefficients:
    """Coefficients of runs (rows of ``values``; the torque error in column ``torque``)
    driven by the nominal arm's torque.
    """  # noqa: D205
    run_inertia, run_gravity = _arm_terms(section, case, opts, values)
    return run_coefficients(case.trajectory, inertia, gravity, run_inertia, run_gravity,
                            values[:, torque], torque_model(opts), torque_peak)  # fmt: skip


def torque_model(opts: StudyOptions, joint: int = 1) -> str:
    """How joint ``joint``'s torque error acts: ``opts.torque_error``, or ``"peak"`` (an
    offset δ max|τ_nom| [N·m]) where its band is in N·m
    (:meth:`crosslink.Tolerances.torque_offset`).
    """  # noqa: D205
    return "peak" if opts.tolerances.torque_offset(joint) else opts.torque_error


def _arm_terms(
    section: Section, case: Case, opts: StudyOptions, values: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """M11' [kg·m²] and G' [N·m] of runs with these parameter values (rows: dims, l, δ)."""
    n_dim = len(section.dimension_names())
    props = section.formula(*values[:, :n_dim].T)
    i_y, _ = in_plane_moments(props, opts.in_plane_axis)
    l_run = values[:, n_dim]
    rho, m_p, g = opts.density, case.payload_mass, case.gravity
    return (joint_inertia(props[0], i_y, l_run, rho, m_p),
            gravity_coefficient(props[0], l_run, rho, m_p, g))  # fmt: skip


def parameter_names(section: Section, tolerances: Tolerances) -> tuple[str, ...]:
    """The uncertain parameters of a one-link study, in the order of its runs' columns.

    The section's dimensions, :data:`LENGTH`, :data:`YOUNGS` when E has a band,
    :data:`TORQUE`, then the joint's angle errors it has (``joint1.offset``,
    ``joint1.encoder``, ``joint1.backlash``; :class:`~crosslink.JointErrors`).
    """
    young = (YOUNGS,) if tolerances.youngs_modulus is not None else ()
    joint = tuple(name for name, _, _ in tolerances.joint_bands(1))
    return (*section.dimension_names(), LENGTH, *young, TORQUE, *joint)


def check_drawing(opts: StudyOptions, sections: Iterable[Section]) -> None:
    """Raise if a key of the tolerances' drawing names no parameter of one link of these
    sections (:meth:`crosslink.Tolerances.check_drawing`).
    """  # noqa: D205
    opts.tolerances.check_drawing([
        *(("dimension", d, 1) for s in sections for d in s.dimension_names()),
        ("length", LENGTH, 1), ("torque", TORQUE, 1),
    ])  # fmt: skip


def _layout(
    section: Section, opts: StudyOptions, torque_peak: float = 0.0
) -> tuple[tuple[str, ...], np.ndarray, tuple[Band, ...]]:
    """Names, nominal values [SI; the torque and joint errors 0] and bands of the uncertain
    parameters (``torque_peak`` [N·m] reads a torque band in N·m).
    """  # noqa: D205
    tol = opts.tolerances
    names = parameter_names(section, tol)
    nominal = [*section.dimensions.values(), opts.link_length]
    bands = [tol.band_for("dimension", d, v) for d, v in section.dimensions.items()]
    bands.append(tol.band_for("length", LENGTH, opts.link_length))
    if tol.youngs_modulus is not None:
        nominal.append(material(opts.material).youngs_modulus)
        bands.append(tol.youngs_modulus)
    joint = [band for _, band, _ in tol.joint_bands(1)]
    return (names, np.array([*nominal, 0.0, *([0.0] * len(joint))]),
            (*bands, tol.band_for("torque", TORQUE, torque_peak), *joint))  # fmt: skip


def prepare_runs(
    name: str, section: Section, case_name: str, case: Case, opts: StudyOptions
) -> LinkRuns:
    """The worst-case runs of ``section`` in ``case`` under ``opts`` (:class:`LinkRuns`)."""
    tol = opts.tolerances
    # the nominal arm's M11 and G [N·m] (of the dimensions and length alone), and
    # max|τ_nom| where the torque error is a fraction of it or a torque in N·m
    shape = np.array([[*section.dimensions.values(), opts.link_length]])
    inertia, gravity = (float(x[0]) for x in _arm_terms(section, case, opts, shape))
    torque_peak = (peak_torque(case.trajectory, inertia, gravity)
                   if torque_model(opts) == "peak" else None)  # fmt: skip
    names, nominal, bands = _layout(section, opts, torque_peak or 0.0)
    joint = tol.joint_bands(1)  # last, after the torque error
    uniform = np.array([False] * (len(names) - len(joint)) + [u for _, _, u in joint])
    corners = [tol.corners_of(b, u) for b, u in zip(bands, uniform, strict=True)]
    low = np.array([c[0] for c in corners])
    high = np.array([c[1] for c in corners])
    levels, fractions = worst_case_design(names, low, high, tol.worst_case)
    fractions = np.vstack([fractions, np.zeros(len(names))])  # the nominal run, last
    values = nominal * (1 + fractions)
    absolute = np.array([n == TORQUE or n.startswith(JOINT) for n in names])
    # the torque error is itself a fraction, a joint's angle errors are in rad
    values[:, absolute] = fractions[:, absolute]

    coeffs = _coefficients(section, case, opts, values, inertia, gravity, torque_peak,
                           names.index(TORQUE))  # fmt: skip
    for arr in (uniform,):
        arr.setflags(write=False)
    return LinkRuns(name, case_name, section, case, names, bands, nominal, levels, values[:-1],
                    inertia, gravity, torque_peak, coeffs, uniform)  # fmt: skip


def _integrate(groups: list[LinkRuns], solver: SolverOptions) -> list[np.ndarray]:
    """Integrate all groups in one batch; name the failing group if it fails."""
    sizes = [len(g.coeffs.A) for g in groups]
    try:
        end, _ = integrate_batch(RunCoefficients.concatenate([g.coeffs for g in groups]), solver)
    except IntegrationError:
        for g in groups:
            try:
                integrate_batch(g.coeffs, solver)
            except IntegrationError as err:
                raise IntegrationError(
                    f"{g.section_name} in case {g.case_name}: {err}. Check the dimensions, "
                    "tolerances and case; a looser solver tolerance may also help."
                ) from err
        raise
    return np.split(end, np.cumsum(sizes)[:-1])


#: A spread (RMS distance from the MPP) below this fraction of the link length is at the
#: level of integration and round-off error; its shape is not judged.
SPREAD_NOISE_FLOOR = 1e-10


def validity_of(
    levels: np.ndarray,
    positions: np.ndarray,
    angles: np.ndarray,
    limit: float,
    length: float,
    gravity: bool = True,
) -> Validity:
    """Whether the runs' end positions [m] spread like an ellipse (:class:`Validity`).

    ``levels`` are the runs' coded (or standardised) parameter deviations, ``angles`` their
    end angles [rad]; the non-linearity is the share of the positions' variance a linear
    model in the levels leaves, warned of above ``limit``; ``length`` [m] sets the noise
    floor; ``gravity`` words the warning for an unstable open-loop arm.
    """
    design = np.column_stack([np.ones(len(levels)), levels])
    beta, *_ = np.linalg.lstsq(design, positions, rcond=None)
    residual = positions - design @ beta
    total = float(np.sum((positions - positions.mean(axis=0)) ** 2))
    noise = len(positions) * (SPREAD_NOISE_FLOOR * length) ** 2
    nonlinearity = float(np.sum(residual**2) / total) if total > noise else 0.0
    spread = float(angles.max() - angles.min())
    warning = ""
    if nonlinearity > limit:
        warning = _warning_text(f"{nonlinearity:.1%}", f"{spread:.3g}", gravity)
    return Validity(spread, nonlinearity, warning)


def _warning_text(nonlinearity: str, spread: str, gravity: bool, subject: str = "") -> str:
    return (
        f"The end positions{subject} do not spread like an ellipse: {nonlinearity} of their "
        f"variance is not explained by a linear response to the parameters, and the end "
        f"angles span {spread} rad. "
        + (
            "The open-loop arm amplifies small errors here (gravity makes it unstable), "
            if gravity
            else "The tolerances are too wide for a linear response, "
        )
        + "so the 3σ ellipse, its area and the MPD describe the spread poorly; read them "
        "as indicative only."
    )


def combined_warning(results: Sequence[CaseResult]) -> str:
    """One validity warning for every result that has one ("" if none does).

    For a page that shows several sections in one case: their non-linearity as a range and
    the largest end-angle spread, instead of one near-identical warning per section.
    """
    warned = [r for r in results if r.validity.warning]
    if not warned:
        return ""
    if len(warned) == 1:
        return warned[0].validity.warning
    low = min(r.validity.nonlinearity for r in warned)
    high = max(r.validity.nonlinearity for r in warned)
    spread = max(r.validity.end_angle_spread for r in warned)
    share = f"{low:.1%}" if f"{low:.1%}" == f"{high:.1%}" else f"{low:.1%} to {high:.1%}"
    return _warning_text(share, f"up to {spread:.3g}", any(r.case.gravity > 0 for r in warned),
                         f" of each of these {len(warned)} sections")  # fmt: skip


def elastic_shift(
    section: Section, case: Case, values: np.ndarray, angles: np.ndarray, opts: StudyOptions
) -> np.ndarray:
    """How far each run's tip moves when its link bends under its weight and the payload
    at the end of the motion [m], shape (runs, 2) (:attr:`StudyOptions.elastic`).

    ``values`` are the runs' parameters (rows; columns as :func:`parameter_names`): E is
    each run's own where it has a band, else the material's. At θ the tip moves by
    sag·cos θ along -n, n = (-sin θ, cos θ) the link's normal: towards the ground,
    perpendicular to the link.
    """  # noqa: D205
    n_dim = len(section.dimension_names())
    modulus = (values[:, n_dim + 1] if opts.tolerances.youngs_modulus is not None
               else material(opts.material).youngs_modulus)  # fmt: skip
    sag = gravity_sag(section, values[:, :n_dim].T, values[:, n_dim], opts.density, modulus,
                      case.payload_mass, case.gravity, opts.in_plane_axis)  # fmt: skip
    return (sag * np.cos(angles))[:, None] * np.column_stack([np.sin(angles), -np.cos(angles)])


def _finish(
    g: LinkRuns, end_angles: np.ndarray, opts: StudyOptions, grids: dict[Case, Any] | None = None
) -> CaseResult:
    """The result of one group; ``grids`` shares each case's motion grid between sections."""
    l_run = g.values[:, g.names.index(LENGTH)]
    # the joint's true angle: the dynamics' plus its own angle errors (JointErrors)
    angles, nominal_angle = end_angles[:-1] + g.joint_error(g.values), end_angles[-1]
    positions = np.column_stack([l_run * np.cos(angles), l_run * np.sin(angles)])
    l, tf = opts.link_length, g.case.theta_final
    nominal_end = np.array([l * np.cos(nominal_angle), l * np.sin(nominal_angle)])
    if opts.elastic:
        positions = positions + elastic_shift(g.section, g.case, g.values, angles, opts)
        nominal_end = (
            nominal_end
            + elastic_shift(g.section, g.case, g.nominal[None, :], np.array([nominal_angle]), opts)[
                0
            ]
        )
    target = (l * np.cos(tf), l * np.sin(tf))
    measures = ellipse_measures(positions, target, opts.covariance, opts.ellipse_scale)
    sens = inertia_sensitivity(
        g.section,
        l,
        opts.density,
        g.case.payload_mass,
        opts.in_plane_axis,
        opts.include_length_sensitivity,
    )
    grids = {} if grids is None else grids
    if g.case not in grids:
        grids[g.case] = motion_grid(g.case)
    beam = measures_on_grid(g.section, g.case, grids[g.case], l, opts.density,
                            material(opts.material), opts.in_plane_axis)  # fmt: skip
    for arr in (g.nominal, g.levels, g.values, angles, positions):
        arr.setflags(write=False)
    return CaseResult(
        section_name=g.section_name,
        case_name=g.case_name,
        section=g.section,
        case=g.case,
        parameter_names=g.names,
        nominal_values=g.nominal,
        levels=g.levels,
        parameter_values=g.values,
        end_angles=angles,
        end_positions=positions,
        target=(float(target[0]), float(target[1])),
        nominal_end_position=(float(nominal_end[0]), float(nominal_end[1])),
        torque_peak=g.torque_peak,
        measures=measures,
        sensitivity=sens,
        validity=validity_of(
            g.levels, positions, angles, opts.nonlinearity_limit, l, g.case.gravity > 0
        ),
        beam=beam,
    )


def run_study(
    sections: Any = None,
    cases: Any = None,
    options: StudyOptions | None = None,
    **overrides: Any,
) -> StudyResult:
    """Run the worst-case study of the given sections in the given cases.

    Parameters
    ----------
    sections : None, str, Section, sequence of those, or mapping {name: Section}
        Default: the paper's six sections (Table 2). Names refer to
        :data:`crosslink.PAPER_SECTIONS`.
    cases : None, int, Case, sequence of those, or mapping {name: Case}
        Default: the paper's four cases (Table 3). Integers refer to
        :data:`crosslink.PAPER_CASES`.
    options : StudyOptions, optional
        Conventions (defaults: :class:`StudyOptions`).
    **overrides
        Fields of :class:`StudyOptions` to replace, e.g. ``link_length=0.6``.

    Returns
    -------
    StudyResult

    Raises
    ------
    CrosslinkError
        For invalid input (an :class:`InvalidParameterError`) or a failed integration
        (an :class:`IntegrationError` naming the section and case).

    Examples
    --------
    >>> import crosslink
    >>> result = crosslink.run_study(cases=[1, 3])
    >>> result.to_dataframe()[["section", "case", "n_runs"]].head(2)
             section case  n_runs
    0   solid_circle    1       8
    1  hollow_circle    1      16
    """
    start = time.perf_counter()
    opts = options_from(options, overrides)
    section_items = resolve_sections(sections)
    case_items = resolve_cases(cases)
    check_drawing(opts, [section for _, section in section_items])
    groups = [
        prepare_runs(name, section, case_name, case, opts)
        for case_name, case in case_items
        for name, section in section_items
    ]
    ends = _integrate(groups, opts.solver)
    grids: dict[Case, Any] = {}
    results = tuple(_finish(g, end, opts, grids) for g, end in zip(groups, ends, strict=True))
    for r in results:
        row = r.row()
        row.pop("max_mahalanobis")  # inf is a legitimate answer for a degenerate ellipse
        row.pop("safety_factor")  # and so is an unloaded link's
        if not all(np.isfinite(v) for v in row.values() if isinstance(v, float)):
            raise CrosslinkError(  # pragma: no cover - guarded by the checks above
                f"{r.section_name} in case {r.case_name} produced a non-finite measure"
            )
    return StudyResult(opts, results, time.perf_counter() - start)


@dataclasses.dataclass(frozen=True, eq=False)
class RunHistory:
    """Time histories of one section in one case: the nominal motion and every run's θ(t).

    Attributes
    ----------
    section_name : str
    case : Case
    link_length : float
        Nominal link length [m].
    theta_final : float
        Target angle θf [rad].
    times : numpy.ndarray, shape (k,)
        Sample times [s].
    position, velocity, acceleration : numpy.ndarray, shape (k,)
        Nominal θ [rad], θ̇ [rad/s], θ̈ [rad/s²] of the quintic.
    torque : numpy.ndarray, shape (k,)
        Nominal torque τ_nom [N·m].
    run_angles : numpy.ndarray, shape (N, k)
        θ(t) of each worst-case run, open loop [rad].
    """

    section_name: str
    case: Case
    link_length: float
    theta_final: float
    times: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    torque: np.ndarray
    run_angles: np.ndarray


def run_history(
    section: Section,
    case: Case,
    options: StudyOptions | None = None,
    n_points: int = 201,
    name: str | None = None,
    **overrides: Any,
) -> RunHistory:
    """Integrate one section's worst-case runs and return θ(t) of each, for plots.

    Parameters
    ----------
    section : Section
    case : Case
    options : StudyOptions, optional
    n_points : int
        Number of sample times on [0, T] (2 to 5000).
    name : str, optional
        Name used in titles (default: the section's kind).
    **overrides
        Fields of :class:`StudyOptions` to replace.

    Returns
    -------
    RunHistory
    """
    from .arm import gravity_coefficient, joint_inertia
    from .dynamics import nominal_torque

    if isinstance(n_points, bool) or not isinstance(n_points, int) or not 2 <= n_points <= 5000:
        raise InvalidParameterError("n_points", n_points, "an integer from 2 to 5000")
    [(label, sec)] = resolve_sections({name or getattr(section, "kind", "section"): section})
    [(case_name, case)] = resolve_cases({"1": case})
    opts = options_from(options, overrides)
    group = prepare_runs(label, sec, case_name, case, opts)
    s = np.linspace(0.0, 1.0, n_points)
    _, history = integrate_batch(group.coeffs, opts.solver, s_eval=s)
    assert history is not None  # asked for with s_eval
    traj = case.trajectory
    t = s * case.motion_time
    props = sec.properties
    i_y, _ = in_plane_moments(props, opts.in_plane_axis)
    m11 = joint_inertia(props.area, i_y, opts.link_length, opts.density, case.payload_mass)
    g = gravity_coefficient(props.area, opts.link_length, opts.density, case.payload_mass,
                            case.gravity)  # fmt: skip
    return RunHistory(
        section_name=label,
        case=case,
        link_length=opts.link_length,
        theta_final=case.theta_final,
        times=t,
        position=traj.position(t),
        velocity=traj.velocity(t),
        acceleration=traj.acceleration(t),
        torque=nominal_torque(traj, m11, g, t),
        run_angles=history[:-1] + group.joint_error(group.values)[:, None],
    )
