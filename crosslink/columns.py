"""The unit and meaning of every column of every CSV the command line writes.

All quantities in the CSVs are SI (m, m², kg, s, rad, N·m, Pa, Hz); :func:`describe` says
which, column by column, and ``crosslink columns`` prints the whole table. A name may mean
different things in different files: ``area`` is the 3σ ellipse's area in a study's CSV but
the cross section's in ``optimise`` and ``sweep``; ``section_area`` is the cross section's
everywhere.
"""

from __future__ import annotations

import re

from .errors import InvalidParameterError
from .sections import SECTION_TYPES

#: Every section family's dimension names (a runs CSV's columns).
_DIMENSIONS = frozenset(d for cls in SECTION_TYPES.values() for d in cls.dimension_names())

__all__ = ["COLUMNS", "FILES", "PATTERNS", "describe", "table"]

#: The CSVs, by the command that writes them.
FILES = ("study", "runs", "sensitivity", "methods", "sobol", "morris", "allocate", "answer",
         "optimise", "sweep", "arm", "arm-runs")  # fmt: skip

#: Column → (unit, meaning), wherever it appears (see :data:`BY_FILE` for the exceptions).
COLUMNS: dict[str, tuple[str, str]] = {
    "section": ("", "the section's name (an arm's: the compared section's, or its links')"),
    "case": ("", "the case's name (the paper's: 1–4; an arm's: its motion's, or move)"),
    "run": ("", "the worst-case run's number"),
    "arm": ("", "the arm's name"),
    "method": ("", "the propagation method"),
    "family": ("", "the section family"),
    "design": ("", "the drawn design's number"),
    "output": ("", "the output the indices are of (distance, error_x, error_y, deflection; "
               "a spatial arm's error_z and rotation_x, _y, _z [rad], the tool's orientation "
               "error)"),
    "parameter": ("", "the uncertain parameter"),
    "n_parameters": ("", "how many uncertain parameters"),
    "n_runs": ("", "how many runs"),
    "n_links": ("", "how many links"),
    "target_x": ("m", "the target's x"), "target_y": ("m", "the target's y"),
    "mpp_x": ("m", "the most probable point's x (the runs' mean end point)"),
    "mpp_y": ("m", "the most probable point's y"),
    "dx": ("m", "MPP x − target x"), "dy": ("m", "MPP y − target y"),
    "mpd": ("m", "most probable distance, |MPP − target|"),
    "cov_xx": ("m²", "covariance of the end points, xx"),
    "cov_xy": ("m²", "covariance of the end points, xy"),
    "cov_yy": ("m²", "covariance of the end points, yy"),
    "lambda_1": ("m²", "the covariance's larger eigenvalue"),
    "lambda_2": ("m²", "the covariance's smaller eigenvalue"),
    "semi_major": ("m", "the performance ellipse's semi-major axis (s σ)"),
    "semi_minor": ("m", "the performance ellipse's semi-minor axis"),
    "orientation": ("rad", "the major axis's angle from x"),
    "area": ("m²", "the performance ellipse's area (not the section's: section_area)"),
    "max_mahalanobis": ("–", "the farthest run from the MPP, in σ"),
    "encloses_all": ("", "whether the ellipse holds every run"),
    "end_angle_spread": ("rad", "max − min of the runs' end angles"),
    "nonlinearity": ("–", "the share of the end points' variance a linear model leaves"),
    "nominal_error": ("m", "the nominal run's end point from the target (integration error)"),
    "TI": ("kg·m²", "total inertia, the trace of the link's inertia matrix"),
    "K": ("kg·m²", "the sum of the inertia matrix's eigenvalues"),
    "eigenvalue_sum": ("kg·m²", "the sum of the inertia matrix's eigenvalues"),
    "L": ("–", "length of the normalised sensitivity vector"),
    "warning": ("", "why the ellipse describes the runs poorly (empty: it does not)"),
    "mass": ("kg", "the link's mass"),
    "EI": ("N·m²", "the link's bending stiffness in the plane of motion"),
    "static_deflection": ("m", "the tip's static deflection under weight and payload"),
    "worst_static_deflection": ("m", "the same over the runs' worst corner"),
    "peak_root_moment": ("N·m", "the peak bending moment at the link's root over the motion"),
    "peak_stress": ("Pa", "the peak bending stress there"),
    "safety_factor": ("–", "yield strength over the peak stress"),
    "first_frequency": ("Hz", "the first bending frequency"),
    "section_area": ("m²", "the cross section's area"),
    "payload_mass": ("kg", "the payload"), "gravity": ("m/s²", "gravity"),
    "motion_time": ("s", "the motion time T"),
    "link_length": ("m", "the link's length"),
    "torque_error": ("–", "the torque error, a fraction of the command (of the peak torque "
                     "for a band in N·m)"),
    "youngs_modulus": ("Pa", "the link's Young's modulus"),
    "end_angle": ("rad", "the joint's angle at T"),
    "end_x": ("m", "the tip's x at T"), "end_y": ("m", "the tip's y at T"),
    "mpp_std_error": ("m", "the MPP's standard error"),
    "seconds": ("s", "wall time"),
    "inside_worst_case": ("–", "the share of the samples inside the worst-case ellipse"),
    "S1": ("–", "first-order Sobol' index"), "S1_conf": ("–", "its 95 % half-width"),
    "ST": ("–", "total Sobol' index"), "ST_conf": ("–", "its 95 % half-width"),
    "N": ("", "Sobol' base samples"), "control_N": ("", "the control variate's samples"),
    "runs": ("", "runs of the dynamics"),
    "mu_star": ("as the output", "Morris μ*, the mean absolute elementary effect"),
    "mu_star_conf": ("as the output", "its 95 % half-width"),
    "sigma": ("as the output", "the elementary effects' standard deviation"),
    "tolerance": ("– (rad for a joint's angle error)", "the allocated half-width"),
    "reference": ("– (rad)", "the reference half-width (the options' band)"),
    "widening": ("–", "tolerance / reference"),
    "weight": ("–", "the cost weight c_i"),
    "nominal": ("SI", "the parameter's nominal value"),
    "allowed": ("m (rad; N·m)", "the allowed ± of a size (of a joint's angle error; of a "
                "torque error given in N·m)"),
    "it_grade": ("", "the coarsest ISO 286-1 grade within the allowed band"),
    "iso2768": ("", "the coarsest ISO 2768-1 class within it"),
    "epsilon": ("m", "the accuracy radius ε"),
    "target": ("–", "the probability to meet"),
    "p": ("–", "the confirming Monte Carlo's P(|e| ≤ ε)"),
    "p_low": ("–", "its 95 % interval's low end"), "p_high": ("–", "its high end"),
    "p_reference": ("–", "P with the reference bands"),
    "p_linear": ("–", "the linear model's P"),
    "cost": ("as the weights", "the cost model's Σ of the allocation (cost_model)"),
    "reference_cost": ("as the weights", "the cost model's Σ of the reference bands"),
    "cost_model": ("", "the cost model: reciprocal Σ c_i/t_i, exponential, a grade table"),
    "cost_share": ("–", "the parameter's share of the allocation's cost"),
    "samples": ("", "the confirming Monte Carlo's samples"),
    "scale": ("–", "the common factor the confirmation applied"),
    "converged": ("", "whether the optimiser converged"),
    "grade": ("", "the ISO 286-1 grade the grade search chose"),
    "grade_allowed": ("m (rad; N·m)", "± of that grade (IT/2); the others' allocated ±"),
    "grade_cost_share": ("–", "the parameter's share of the graded cost"),
    "p_grades": ("–", "P with the grades, on the same samples"),
    "p_grades_low": ("–", "its 95 % interval's low end"),
    "p_grades_high": ("–", "its high end"),
    "max_mpd": ("m", "the worst-case MPD allowed"),
    "rank": ("", "the parameter's rank by total index of the tip's distance (1: first)"),
    "kind": ("", "size, angle (a joint's), torque or modulus"),
    "reference_allowed": ("m (rad; N·m)", "today's ± of a size (of a joint's angle error; of "
                          "a torque error given in N·m)"),
    "mpd_reference": ("m", "the worst-case MPD with the reference bands"),
    "objective": ("", "what the optimiser minimised"),
    "value": ("as the objective", "its value at the optimum"),
    "deflection": ("m", "the static tip deflection"),
    "active": ("", "the constraints at their bound"),
    "paper_best": ("as the objective", "the paper's best section's value"),
    "improvement": ("–", "1 − value / paper_best"),
    "evaluations": ("", "designs evaluated"),
    "level": ("–", "the tolerance level (every band times it)"),
    "pareto": ("", "whether the design is on the Pareto front"),
    "control": ("", "open-loop or pd"),
    "feedforward": ("", "whether PD feeds the nominal torque forward"),
    "bandwidth": ("rad/s", "PD bandwidth ω"),
    "damping": ("–", "PD damping ratio ζ"),
    "axis_ratio": ("–", "semi-minor over semi-major axis"),
    "target_z": ("m", "the target's z (a spatial arm)"),
    "mpp_z": ("m", "the most probable point's z"), "dz": ("m", "MPP z − target z"),
    "cov_xz": ("m²", "covariance of the tips, xz"),
    "cov_yz": ("m²", "covariance of the tips, yz"),
    "cov_zz": ("m²", "covariance of the tips, zz"),
    "lambda_3": ("m²", "the 3×3 covariance's smallest eigenvalue (λ1 ≥ λ2 ≥ λ3)"),
    "volume": ("m³", "the error ellipsoid's volume, 4/3 π a1 a2 a3"),
}  # fmt: skip

#: Columns that mean something else in one file: file → column → (unit, meaning).
BY_FILE: dict[str, dict[str, tuple[str, str]]] = {
    "optimise": {"area": ("m²", "the cross section's area (also section_area)"),
                 "mass": ("kg", "the link's mass")},
    "sweep": {"area": ("m²", "the cross section's area (also section_area)")},
    "sensitivity": {"payload_mass": ("kg", "the payload, which enters K")},
    "arm": {"section": ("", "the arm's name (the compared section's, on its link)"),
            "case": ("", "the motion's name (move if it has none)"),
            "static_deflection": ("m", "the arm's static tip deflection at its final pose"),
            "first_frequency": ("Hz", "the arm's first in-plane frequency at its final pose")},
    "arm-runs": {"section": ("", "the arm's name (the compared section's, on its link)"),
                 "case": ("", "the motion's name (move if it has none)")},
    "morris": {"r": ("", "Morris trajectories")},
}  # fmt: skip

#: Families of columns: (pattern, unit, meaning); ``{}`` in the meaning is the match's group.
PATTERNS: tuple[tuple[str, str, str], ...] = (
    (r"dim_(\w+)", "m", "the optimum's dimension {}"),
    (r"c_(\w+)", "–", "normalised sensitivity of the inertia to dimension {}"),
    (r"link(\d)_section", "", "link {}'s section"),
    (r"link(\d)_length", "m", "link {}'s length"),
    (r"link(\d)_section_area", "m²", "link {}'s cross-section area"),
    (r"link(\d)_(TI|K)", "kg·m²", "link {}'s inertia measure"),
    (r"link(\d)_L", "–", "link {}'s sensitivity length"),
    (r"link(\d)_mass", "kg", "link {}'s mass"),
    (r"link(\d)_bending_stiffness", "N·m²", "link {}'s EI"),
    (r"link(\d)_peak_root_moment", "N·m", "link {}'s peak root moment"),
    (r"link(\d)_peak_stress", "Pa", "link {}'s peak stress"),
    (r"link(\d)_safety_factor", "–", "link {}'s safety factor"),
    (r"link(\d)_first_frequency", "Hz", "link {}'s first frequency, as a cantilever"),
    (r"link(\d)\.length", "m", "link {}'s length (a parameter)"),
    (r"link(\d)\.\w+", "m", "a dimension of link {} (a parameter)"),
    (r"joint(\d)\.torque", "–", "joint {}'s torque error, a fraction of the command (of its "
     "peak torque for a band in N·m)"),
    (r"joint(\d)\.(offset|encoder|backlash)", "rad", "joint {}'s angle error"),
    (r"joint(\d)_target", "rad", "joint {}'s target angle"),
    (r"q(\d)", "rad", "joint {}'s angle at T"),
    (r"semi_axis_(\d)", "m", "the error ellipsoid's semi-axis {} (s σ, the largest first)"),
    (r"axis_(\d)_[xyz]", "–", "the direction of the ellipsoid's semi-axis {}, a unit vector"),
    (r"joint(\d)_kp\d", "N·m/rad", "PD proportional gain: row {} of K_p, by joint"),
    (r"joint(\d)_kd\d", "N·m·s/rad", "PD derivative gain: row {} of K_d, by joint"),
)


def describe(column: str, file: str | None = None) -> tuple[str, str]:
    """The unit and meaning of ``column`` (in ``file``, one of :data:`FILES`).

    Raises
    ------
    InvalidParameterError
        For a column the table does not know.
    """
    if file is not None and column in BY_FILE.get(file, {}):
        return BY_FILE[file][column]
    if column in COLUMNS:
        return COLUMNS[column]
    if column in _DIMENSIONS:
        return "m", f"the section's dimension {column} (a parameter)"
    for pattern, unit, meaning in PATTERNS:
        if m := re.fullmatch(pattern, column):
            return unit, meaning.format(m.group(1) if m.groups() else column)
    raise InvalidParameterError("column", column, "a column of crosslink's CSVs "
                                "(crosslink columns lists them)")  # fmt: skip


def table() -> list[tuple[str, str, str]]:
    """Every named column and family of columns: (column, unit, meaning)."""
    rows = [(name, unit, meaning) for name, (unit, meaning) in COLUMNS.items()]
    rows += [(f"{name} ({file})", unit, meaning) for file, cols in BY_FILE.items()
             for name, (unit, meaning) in cols.items()]  # fmt: skip
    rows += [(pattern, unit, meaning.replace("{}", "…")) for pattern, unit, meaning in PATTERNS]
    rows.append((", ".join(sorted(_DIMENSIONS)), "m", "a section's dimensions (parameters)"))
    return rows
