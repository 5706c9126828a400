r"""The worst-case study of a planar arm of one to three links, open loop or under PD control.

All quantities in SI: m, kg, s, rad, N·m.

Every joint follows its own quintic from rest to rest (:class:`JointMotion`), all finishing
at T. Inverse dynamics of the nominal arm (:mod:`crosslink.planar`) gives the nominal joint
torques τ_nom(t). Each run perturbs every link's dimensions and length and every joint's
torque to a corner of its tolerance band (all 2^n combinations, as the paper's worst-case
technique does for one link) and drives the perturbed arm:

open loop (the paper's drive) or under joint PD, with the actuator's error on the command
as :mod:`crosslink.control` states it (the gains K_p = ω² M(q₀), K_d = 2 ζ ω M(q₀)).

The uncertain parameters are named, never positional: ``link1.r``, ``link1.length``,
``joint1.torque``, … Every run of a study is integrated in one batch, in normalised time
s = t/T (q'' = M⁻¹(T²(τ − G) − C(q, q')q'), one linear solve per run and step), with the same
Runge–Kutta stepping and limits as the one-link study. A one-link arm starting at 0 in open
loop is the paper's arm, and is computed by :func:`crosslink.run_study` itself, so its
numbers are the one-link study's to the last bit.
"""

from __future__ import annotations

import dataclasses
import math
import time
import typing
from typing import Any, cast

import numpy as np
import pandas as pd

from . import planar
from .case import Case
from .control import (
    CONTROL_KINDS,
    Control,
    JointMotion,
    elbow_angles,
    integrate_arm,
    pd_gains,
)
from .errors import InvalidParameterError
from .linkbeams import arm_beam_measures
from .metrics import EllipseMeasures, ellipse_measures, measure_columns
from .model import (
    UncertainArm,
    arm_corners,
    arm_parameter_names,
    check_planar,
    joint_errors,
    link_sensitivity,
    run_parameters,
    run_tips,
    torque_actuation,
    torque_columns,
)
from .propagation import (
    METHODS,
    MethodResult,
    UnscentedParameters,
    check_propagation,
    propagate_model,
)
from .sections import Section
from .spatial import SectionArm
from .study import StudyOptions, Validity, run_study

__all__ = [
    "CONTROL_KINDS",
    "METHODS",
    "ArmHistory",
    "ArmResult",
    "Control",
    "JointMotion",
    "arm_history",
    "arm_parameter_names",
    "arm_sensitivity_table",
    "arm_table",
    "compare_link_sections",
    "compared_arms",
    "elbow_angles",
    "link_sensitivity",
    "propagate_arm",
    "run_arm_study",
]

@dataclasses.dataclass(frozen=True, eq=False)
class ArmResult:
    """A worst-case study of one arm and motion.

    Attributes
    ----------
    arm : PlanarArm
    motion : JointMotion
    control : Control
    parameter_names : tuple of str
        ``link1.<dimension>``, …, ``link1.length``, … then ``joint1.torque``, …
    nominal_values : numpy.ndarray, shape (p,)
        [m for dimensions and lengths; 0 for the torque errors].
    levels : numpy.ndarray, shape (N, p)
        Coded levels ±1 of each run.
    parameter_values : numpy.ndarray, shape (N, p)
        Each run's values [m; the torque errors as fractions].
    end_joint_angles : numpy.ndarray, shape (N, n)
        q(T) of each run [rad].
    end_positions : numpy.ndarray, shape (N, 2)
        Each run's tip at T [m].
    target : (float, float)
        The nominal arm's tip at the targets [m].
    measures : EllipseMeasures
        MPP, MPD, covariance, ellipse and area of the tip.
    validity : Validity
        Whether the ellipse describes the spread.
    gains : (numpy.ndarray, numpy.ndarray) or None
        K_p [N·m/rad] and K_d [N·m·s/rad], n×n, under PD; None in open loop.
    seconds : float
        Wall time of the study [s]; in a comparison (:func:`compare_link_sections`), of the
        one batch that computed every section's (so the results share it: do not add them).
    label : str
        What tables and figures call it (:func:`compare_link_sections` sets the section's
        name; default the links' families joined by "+").
    compared_link : int
        The link whose section is compared (1-based; default 1).
    """

    arm: planar.PlanarArm
    motion: JointMotion
    control: Control
    parameter_names: tuple[str, ...]
    nominal_values: np.ndarray
    levels: np.ndarray
    parameter_values: np.ndarray
    end_joint_angles: np.ndarray
    end_positions: np.ndarray
    target: tuple[float, float]
    measures: EllipseMeasures
    validity: Validity
    gains: tuple[np.ndarray, np.ndarray] | None
    seconds: float
    label: str = ""
    compared_link: int = 1

    @property
    def section_name(self) -> str:
        """:attr:`label`, or the links' section families joined by "+"."""
        return self.label or "+".join(link.section.kind for link in self.arm.links)

    @property
    def section(self) -> Section:
        """The compared link's section (what a figure colours the result by)."""
        return self.arm.links[self.compared_link - 1].section

    @property
    def axis_ratio(self) -> float:
        """Minor over major semi-axis of the ellipse [–] (0: a line, 1: a circle)."""
        m = self.measures
        return m.semi_minor / m.semi_major if m.semi_major > 0 else math.nan

    @property
    def case_name(self) -> str:
        """What tables call the motion: its name, or "move"."""
        return self.motion.name or "move"

    def row(self, name: str = "") -> dict[str, Any]:
        """One row of :func:`arm_table` (SI units), in the one schema of a study's rows.

        First the columns every arm's study has, as the paper's arm's
        (:meth:`crosslink.study.CaseResult.row`): ``section`` (``name``, default
        :attr:`section_name`), ``case`` (:attr:`case_name`), the runs, the ellipse's
        measures, the validity and the warning; then the arm's static tip deflection and
        first frequency (:func:`crosslink.linkbeams.arm_beam_measures`), its payload,
        gravity, motion time and control; then ``link{k}_…`` (each link's section, length,
        area, inertia sensitivity and beam measures) and ``joint{k}_…`` (each joint's
        target, its row of the PD gains).
        """
        n = self.arm.n
        ctrl = self.control
        v = self.validity
        beams = arm_beam_measures(self.arm, self.motion).columns()
        out: dict[str, Any] = {
            "section": name or self.section_name, "case": self.case_name,
            "n_parameters": len(self.parameter_names), "n_runs": len(self.levels),
            **measure_columns(self.measures),
            "end_angle_spread": v.end_angle_spread, "nonlinearity": v.nonlinearity,
            "axis_ratio": self.axis_ratio, "warning": v.warning,
            "static_deflection": beams.pop("static_deflection"),
            "first_frequency": beams.pop("first_frequency"),
            "n_links": n, "payload_mass": self.arm.payload_mass, "gravity": self.arm.gravity,
            "motion_time": self.motion.motion_time, "control": ctrl.kind,
            "feedforward": ctrl.kind == "open-loop" or ctrl.feedforward,
        }  # fmt: skip
        pd_on = self.gains is not None
        out.update({"bandwidth": ctrl.bandwidth if pd_on else math.nan,
                    "damping": ctrl.damping if pd_on else math.nan})  # fmt: skip
        for k, (link, sens) in enumerate(zip(self.arm.links, link_sensitivity(self.arm),
                                             strict=True), 1):  # fmt: skip
            out.update({f"link{k}_section": link.section.kind, f"link{k}_length": link.length,
                        f"link{k}_section_area": link.section.properties.area,
                        f"link{k}_TI": sens.total_inertia, f"link{k}_K": sens.trace,
                        f"link{k}_L": sens.vector_length})  # fmt: skip
            out.update({key: value for key, value in beams.items()
                        if key.startswith(f"link{k}_")})  # fmt: skip
        for i in range(n):
            out[f"joint{i + 1}_target"] = self.motion.targets[i]
            for label, k_matrix in zip(("kp", "kd"), self.gains or (None, None), strict=True):
                for j in range(n):
                    out[f"joint{i + 1}_{label}{j + 1}"] = (
                        math.nan if k_matrix is None else k_matrix[i, j]
                    )
        return out

    def runs_dataframe(self, name: str = "") -> pd.DataFrame:
        """Every run: its parameters by name, its end joint angles [rad] and tip [m].

        The columns of the paper's runs (:meth:`crosslink.StudyResult.runs_dataframe`):
        ``section``, ``case``, ``run``, the parameters, then ``q1`` … (each joint's angle
        at T, where the paper's arm has ``end_angle``), ``end_x``, ``end_y``.
        """
        frame = pd.DataFrame(self.parameter_values, columns=list(self.parameter_names))
        for k in range(self.arm.n):
            frame[f"q{k + 1}"] = self.end_joint_angles[:, k]
        frame["end_x"], frame["end_y"] = self.end_positions[:, 0], self.end_positions[:, 1]
        frame.insert(0, "run", np.arange(1, len(frame) + 1))
        frame.insert(0, "case", self.case_name)
        frame.insert(0, "section", name or self.section_name)
        return frame


def run_arm_study(
    arm: planar.PlanarArm,
    motion: JointMotion,
    options: StudyOptions | None = None,
    control: Control | None = None,
) -> ArmResult:
    """The worst-case study of one arm and motion.

    Parameters
    ----------
    arm : PlanarArm
    motion : JointMotion
        One target per joint.
    options : StudyOptions, optional
        Its tolerances, torque-error model, covariance, ellipse size, solver and
        non-linearity limit apply; its link length, density, material and in-plane axis
        are each :class:`~crosslink.planar.Link`'s own.
    control : Control, optional
        Default open loop (the paper).

    Returns
    -------
    ArmResult

    Raises
    ------
    InvalidParameterError
        For a motion whose joints do not match the arm's, or more than
        :data:`~crosslink.uncertainty.MAX_WORST_CASE_PARAMETERS` parameters.
    ComputationTimeout, IntegrationError
        As for :func:`crosslink.run_study`.
    """
    started = time.perf_counter()
    opts, ctrl = check_planar(arm, motion, options, control)
    if _is_papers(arm, motion, ctrl):
        return _one_link(arm, motion, opts, ctrl, arm_parameter_names(arm, opts), started)
    return _studies([arm], motion, opts, ctrl, started)[0]


def _is_papers(arm: planar.PlanarArm, motion: JointMotion, ctrl: Control) -> bool:
    """One link from 0 in open loop: computed by :func:`crosslink.run_study` itself."""
    return arm.n == 1 and ctrl.kind == "open-loop" and motion.start == (0.0,)


_FIELDS = ("mu", "nu", "inertia", "lengths")


def _concat(parts: list[planar.ArmParameters]) -> planar.ArmParameters:
    """Batches of arm parameters (leading axis: runs) as one batch."""
    return planar.ArmParameters(**{f: np.concatenate([getattr(p, f) for p in parts])
                                   for f in _FIELDS}, gravity=parts[0].gravity)  # fmt: skip


def _repeat(p: planar.ArmParameters, k: int) -> planar.ArmParameters:
    """One arm's parameters as a batch of ``k`` identical runs."""
    return planar.ArmParameters(**{f: np.broadcast_to(getattr(p, f), (k, *getattr(p, f).shape))
                                   for f in _FIELDS}, gravity=p.gravity)  # fmt: skip


def _studies(
    arms: list[planar.PlanarArm], motion: JointMotion, opts: StudyOptions, ctrl: Control,
    started: float,
) -> list[ArmResult]:  # fmt: skip
    """The worst-case studies of arms of the same case, integrated in one batch.

    Each run is driven by its own arm's nominal torque (and gains), so a run's motion is
    what it is in a study of its arm alone; the batch shares only the solver's steps.
    """
    designs = [arm_corners(a, opts, motion) for a in arms]
    run_params = [run_parameters(a, d[2]) for a, d in zip(arms, designs, strict=True)]
    sizes = [len(d[2]) for d in designs]
    nominals = [a.parameters() for a in arms]
    n = arms[0].n
    names = [arm_parameter_names(a, opts) for a in arms]
    errors = np.vstack([d[2][:, torque_columns(k, n)] for d, k in zip(designs, names,
                                                                       strict=True)])  # fmt: skip
    gains = [pd_gains(p, motion, ctrl) for p in nominals]
    actuation = [torque_actuation(p, motion, opts, n) for p in nominals]
    relative = actuation[0][1]  # the options' own, the same for every arm
    peaks = None if actuation[0][0] is None else [a[0] for a in actuation]
    if len(arms) == 1:
        runs, p_nom = run_params[0], nominals[0]
        gain, peak = gains[0], None if peaks is None else peaks[0]
    else:
        runs = _concat(run_params)
        p_nom = _concat([_repeat(p, k) for p, k in zip(nominals, sizes, strict=True)])
        own = cast("list[tuple[np.ndarray, np.ndarray]]", gains)  # one control: all or none
        gain = None if gains[0] is None else cast("tuple[np.ndarray, np.ndarray]", tuple(
            np.concatenate([np.broadcast_to(g[i], (k, n, n)) for g, k in zip(own, sizes,
                                                                              strict=True)])
            for i in (0, 1)))  # fmt: skip
        peak = None if peaks is None else np.repeat(np.array(peaks), sizes, axis=0)
    q_all = integrate_arm(runs, p_nom, motion, errors, opts.solver, ctrl, gain, peak,
                          relative=relative)  # fmt: skip
    results = []
    for arm, arm_names, (levels, nominal, values), params, q_end, own_gains in zip(
        arms, names, designs, run_params, np.split(q_all, np.cumsum(sizes)[:-1]), gains,
        strict=True,
    ):  # fmt: skip
        q_end = q_end + joint_errors(arm_names, values, n)  # the joints' true angles
        positions = run_tips(arm, values, params.lengths, q_end, opts)
        target = planar.tip_position(arm.parameters().lengths, np.array(motion.targets))
        measures = ellipse_measures(positions, target, opts.covariance, opts.ellipse_scale)
        validity = UncertainArm.planar(arm, motion, opts, ctrl).validity(levels, positions, q_end)
        for arr in (nominal, levels, values, q_end, positions):
            arr.setflags(write=False)
        results.append(ArmResult(
            arm=arm, motion=motion, control=ctrl, parameter_names=arm_names,
            nominal_values=nominal, levels=levels, parameter_values=values,
            end_joint_angles=q_end, end_positions=positions,
            target=(float(target[0]), float(target[1])), measures=measures, validity=validity,
            gains=own_gains, seconds=time.perf_counter() - started,
        ))  # fmt: skip
    return results


@dataclasses.dataclass(frozen=True, eq=False)
class ArmHistory:
    """Time histories of an arm's worst-case runs, for plots and animations.

    Attributes
    ----------
    arm : PlanarArm
    motion : JointMotion
    control : Control
    times : numpy.ndarray, shape (k,)
        Sample times [s].
    planned : numpy.ndarray, shape (k, n)
        The planned joint angles q_d(t) [rad] (the nominal arm follows them exactly).
    torque : numpy.ndarray, shape (k, n)
        The nominal joint torques τ_nom(t) [N·m].
    run_angles : numpy.ndarray, shape (N, n, k)
        Each run's q(t) [rad].
    run_lengths : numpy.ndarray, shape (N, n)
        Each run's link lengths [m].
    """

    arm: planar.PlanarArm
    motion: JointMotion
    control: Control
    times: np.ndarray
    planned: np.ndarray
    torque: np.ndarray
    run_angles: np.ndarray
    run_lengths: np.ndarray


def arm_history(
    arm: planar.PlanarArm,
    motion: JointMotion,
    options: StudyOptions | None = None,
    control: Control | None = None,
    n_points: int = 201,
) -> ArmHistory:
    """Integrate an arm's worst-case runs and return q(t) of each (:class:`ArmHistory`).

    The runs are :func:`run_arm_study`'s, in its order, integrated in one batch with the
    same stepping, so q(T) is its ``end_joint_angles`` (a test); for the paper's arm (one
    link from 0, open loop), which the study computes with :func:`crosslink.run_study`'s
    own equation, to the solver's tolerance.

    Raises
    ------
    InvalidParameterError
        For ``n_points`` outside 2 to 5000, and as :func:`run_arm_study`.
    """
    if isinstance(n_points, bool) or not isinstance(n_points, int) or not 2 <= n_points <= 5000:
        raise InvalidParameterError("n_points", n_points, "an integer from 2 to 5000")
    opts, ctrl = check_planar(arm, motion, options, control)
    _, _, values = arm_corners(arm, opts, motion)
    runs = run_parameters(arm, values)
    p_nom = arm.parameters()
    peaks, relative = torque_actuation(p_nom, motion, opts, arm.n)
    s = np.linspace(0.0, 1.0, n_points)
    names = arm_parameter_names(arm, opts)
    _, history = integrate_arm(runs, p_nom, motion, values[:, torque_columns(names, arm.n)],
                               opts.solver, ctrl, pd_gains(p_nom, motion, ctrl), peaks,
                               grid=s, relative=relative)  # fmt: skip
    history = history + joint_errors(names, values, arm.n)[:, :, None]  # the true angles
    q_d, qd_d, qdd_d = motion.at(s)
    return ArmHistory(arm=arm, motion=motion, control=ctrl, times=s * motion.motion_time,
                      planned=q_d, torque=planar.inverse_dynamics(p_nom, q_d, qd_d, qdd_d),
                      run_angles=history, run_lengths=np.asarray(runs.lengths))  # fmt: skip


def _one_link(
    arm: planar.PlanarArm, motion: JointMotion, opts: StudyOptions, ctrl: Control,
    names: tuple[str, ...], started: float,
) -> ArmResult:  # fmt: skip
    """The paper's arm: computed by :func:`run_study`, its parameters renamed."""
    link = arm.links[0]
    case = Case(motion_time=motion.motion_time, payload_mass=arm.payload_mass,
                gravity=arm.gravity, theta_final=motion.targets[0])  # fmt: skip
    one = dataclasses.replace(opts, link_length=link.length, density=link.density,
                              in_plane_axis=link.in_plane_axis, material=link.material)  # fmt: skip
    r = run_study({"link1": link.section}, {"1": case}, one).results[0]
    return ArmResult(
        arm=arm, motion=motion, control=ctrl, parameter_names=names,
        nominal_values=r.nominal_values, levels=r.levels, parameter_values=r.parameter_values,
        end_joint_angles=r.end_angles[:, None], end_positions=r.end_positions,
        target=r.target, measures=r.measures, validity=r.validity, gains=None,
        seconds=time.perf_counter() - started,
    )  # fmt: skip


def compare_link_sections(
    arm: planar.PlanarArm,
    link: int,
    sections: dict[str, Section],
    motion: JointMotion,
    options: StudyOptions | None = None,
    control: Control | None = None,
) -> dict[str, ArmResult]:
    """The worst-case study with each of ``sections`` on link ``link``, the others fixed.

    What the paper's six-section comparison means for an arm of several links.

    Parameters
    ----------
    arm : PlanarArm
        The arm; link ``link`` (1-based) takes each section in turn.
    link : int
        Which link, 1 to n.
    sections : dict
        Name → Section.
    motion, options, control
        As for :func:`run_arm_study`.

    Returns
    -------
    dict
        Section name → :class:`ArmResult` (:func:`arm_table` makes them a table).
    """
    started = time.perf_counter()
    opts, ctrl = check_planar(arm, motion, options, control)
    arms = list(compared_arms(arm, link, sections).values())
    if _is_papers(arm, motion, ctrl):  # each as the one-link study computes it
        studies = [run_arm_study(a, motion, opts, ctrl) for a in arms]
    else:
        studies = _studies(arms, motion, opts, ctrl, started)
    return {name: dataclasses.replace(r, label=name, compared_link=link)
            for name, r in zip(sections, studies, strict=True)}  # fmt: skip


def arm_sensitivity_table(arms: dict[str, planar.PlanarArm], include_length: bool = False
                          ) -> pd.DataFrame:  # fmt: skip
    """One row per arm and link: TI, K, Σ eigenvalues, each c_i and L (:func:`link_sensitivity`).

    ``arms`` is name → arm (:func:`compared_arms` gives a comparison's); a dimension a
    link's family does not have is empty (NaN). No integration: milliseconds.
    """
    if not isinstance(arms, dict) or not arms:
        raise InvalidParameterError("arms", arms, "a non-empty dict of names to PlanarArms")
    rows = []
    for name, arm in arms.items():
        for k, (link, sens) in enumerate(zip(arm.links, link_sensitivity(arm, include_length),
                                             strict=True), 1):  # fmt: skip
            rows.append({"arm": name, "link": k, "section": link.section.kind,
                         "payload_mass": arm.payload_mass if k == arm.n else 0.0,
                         "TI": sens.total_inertia, "K": sens.trace,
                         "eigenvalue_sum": sens.eigenvalue_sum,
                         **{f"c_{d}": c for d, c in sens.coefficients},
                         "L": sens.vector_length})  # fmt: skip
    frame = pd.DataFrame(rows)
    coeffs = [c for c in frame.columns if c.startswith("c_")]
    coeffs = sorted(coeffs, key=lambda c: (c == "c_link_length", coeffs.index(c)))
    head = ["arm", "link", "section", "payload_mass", "TI", "K", "eigenvalue_sum"]
    return cast(pd.DataFrame, frame[[*head, *coeffs, "L"]])


@typing.overload
def compared_arms(arm: planar.PlanarArm, link: int, sections: dict[str, Section]
                  ) -> dict[str, planar.PlanarArm]: ...  # fmt: skip
@typing.overload
def compared_arms(arm: SectionArm, link: int, sections: dict[str, Section]
                  ) -> dict[str, SectionArm]: ...  # fmt: skip
def compared_arms(arm: planar.PlanarArm | SectionArm, link: int, sections: dict[str, Section]
                  ) -> dict[str, planar.PlanarArm] | dict[str, SectionArm]:  # fmt: skip
    """The arm with each of ``sections`` on link ``link`` (1-based), the others as they are.

    A planar arm or a spatial one (:class:`~crosslink.spatial.SectionArm`).

    Raises
    ------
    InvalidParameterError
        For a link not in 1 to n, or ``sections`` not a non-empty dict of Sections.
    """
    if not isinstance(arm, planar.PlanarArm | SectionArm):
        raise InvalidParameterError("arm", arm, "a PlanarArm or a SectionArm")
    if isinstance(link, bool) or not isinstance(link, int) or not 1 <= link <= arm.n:
        raise InvalidParameterError("link", link, f"a link number from 1 to {arm.n}")
    if not isinstance(sections, dict) or not sections:
        raise InvalidParameterError("sections", sections, "a non-empty dict of names to Sections")
    arms = {}
    for name, section in sections.items():
        if not isinstance(section, Section):
            raise InvalidParameterError(f"sections[{name!r}]", section, "a Section")
        links = list(arm.links)
        links[link - 1] = dataclasses.replace(links[link - 1], section=section)
        arms[name] = dataclasses.replace(arm, links=tuple(links))
    return arms


def arm_table(results: dict[str, ArmResult]) -> pd.DataFrame:
    """One row per named result (:meth:`ArmResult.row`)."""
    return pd.DataFrame([r.row(name) for name, r in results.items()])




def propagate_arm(
    arm: planar.PlanarArm,
    motion: JointMotion,
    method: str = "monte-carlo",
    samples: int = 4096,
    seed: int | np.random.Generator | None = None,
    options: StudyOptions | None = None,
    control: Control | None = None,
) -> MethodResult:
    """Propagate an arm's tolerances with one method (:mod:`crosslink.propagation`'s).

    Every parameter is normal, its mean at the centre of its band and σ = half-width /
    ``sigma_level`` (a joint's encoder and backlash errors uniform on their bands, as
    :mod:`crosslink.propagation` states), through
    :func:`~crosslink.propagation.propagate_model`, every arm's one path. "worst-case" runs
    :func:`run_arm_study`'s corners;
    "monte-carlo" N normal samples;
    "sobol" N scrambled Sobol' points through the normal quantile, as
    :data:`~crosslink.propagation.SOBOL_REPLICATES` scramblings (N a multiple of it, a power of two
    best); "unscented" the 2p + 1 sigma points (α = 1, β = 2, κ = 0); "linear" f(μ) and
    J Σ Jᵀ with J exact by the complex step through the batched dynamics.

    Raises
    ------
    InvalidParameterError
        For an unknown method, a bad sample count or seed, or bands so wide that a sample
        is not physical; and as :func:`run_arm_study`.
    """
    rng = check_propagation(method, samples, UnscentedParameters(), seed)
    opts, ctrl = check_planar(arm, motion, options, control)
    return propagate_model(UncertainArm.planar(arm, motion, opts, ctrl), method, samples, rng)
