"""The ``crosslink`` command: run studies and export CSV.

All quantities in SI: m, kg, s, rad, N·m; tolerances as fractions (0.001 = 0.1 %).

Subcommands: ``study`` (one row per section × case), ``runs`` (every run),
``sensitivity`` (TI, K, c_i, L), ``paper`` (the paper's findings, checked), ``sobol``
(which tolerance matters: Sobol' indices or Morris screening), ``optimise`` (which
dimensions are best), ``allocate`` (how loose may each tolerance be) and ``sweep`` (many
designs, serial or on Dask, with their Pareto front).
Bad input prints one line naming the parameter, its value and the valid range, and
exits with status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import functools
import math
import os
import re
import shlex
import shutil
import sys
import tempfile
import time
import zlib
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, cast, overload

import numpy as np
import pandas as pd

from .allocate import (
    COST_MODELS,
    MAX_WEIGHT,
    CostModel,
    allocate,
    allocate_mpd,
    check_allocation,
)
from .answer import answer
from .case import Case
from .designfile import Design, load_design
from .drawing import Spec, parse_spec
from .dynamics import MAX_TIME_LIMIT, SOLVER_METHODS, TORQUE_ERROR_MODELS, SolverOptions
from .errors import CrosslinkError, InvalidParameterError, NoSolutionError
from .export import table_csv
from .gsa import (
    CONTROLS,
    MAX_BASE_SAMPLES,
    MAX_CONTROL_SAMPLES,
    check_base_samples,
    check_control_samples,
    check_trajectories,
    morris,
    sobol,
)
from .metrics import COVARIANCE_KINDS
from .model import UncertainArm
from .multilink import (
    arm_sensitivity_table,
    arm_table,
    compare_link_sections,
    compared_arms,
    run_arm_study,
)
from .optimise import BOUND_FACTORS, OBJECTIVES, ArmSlot, DesignConstraints, optimise_section
from .paper import check_findings
from .planar import PlanarArm
from .presets import (
    MATERIALS,
    PAPER_AREA,
    PAPER_CASES,
    PAPER_SECTIONS,
    case_label,
    example_section,
)
from .propagation import (
    MAX_SAMPLES,
    METHODS,
    fraction_inside,
    normalise_seed,
    probability_within,
    propagate_model,
)
from .sections import IN_PLANE_AXES, SECTION_TYPES, Polygon, Section, solve_equal_area
from .spatial import SectionArm
from .study import StudyOptions, StudyResult, check_drawing, run_study
from .sweep import end_progress, pareto_front, print_progress, sweep_designs
from .tasks import connected
from .uncertainty import Band, JointErrors, Tolerances
from .verdict import Verdict, candidates_of_arms, candidates_of_study, verdict

__all__ = ["build_parser", "main"]

_TABLE_COLUMNS = {
    "section": "section",
    "case": "case",
    "n_runs": "runs",
    "mpd": "MPD [m]",
    "semi_major": "semi-major [m]",
    "semi_minor": "semi-minor [m]",
    "area": "area [m²]",
    "TI": "TI [kg·m²]",
    "L": "L",
    "worst_static_deflection": "deflection [m]",
    "safety_factor": "SF",
    "first_frequency": "f1 [Hz]",
}


def _finite(text: str) -> float:
    """A float option's value: a finite number (``inf``, ``nan`` and ``1e999`` are refused)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, not {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, not {text!r}")
    return value


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (no usage dump), exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _options_parser() -> _Parser:
    p = _Parser(add_help=False)
    g = p.add_argument_group("what to run")
    g.add_argument(
        "--design",
        metavar="FILE.toml",
        help="a design file: sections (any family or polygon), cases, material, tolerances and "
        "conventions (see examples/); replaces the options below",
    )
    g.add_argument(
        "--sections",
        nargs="+",
        metavar="NAME",
        choices=list(SECTION_TYPES),
        default=list(PAPER_SECTIONS),
        help="section families (default: the paper's six, at its Table 2 sizes; the others "
        "start from a catalogue-like size and are re-solved to the equal area, see --area: "
        "`crosslink sections` lists them and --dim changes them)",
    )
    g.add_argument(
        "--cases",
        nargs="+",
        type=int,
        metavar="N",
        choices=sorted(PAPER_CASES),
        default=sorted(PAPER_CASES),
        help="cases of the paper's Table 3 (default: 1 2 3 4)",
    )
    g.add_argument(
        "--dim",
        action="append",
        default=[],
        metavar="SECTION.NAME=VALUE",
        help="set a section dimension [m], e.g. hollow_circle.t=0.008 (repeatable)",
    )
    g.add_argument(
        "--equal-area",
        action="append",
        default=[],
        metavar="SECTION.NAME",
        help="after --dim, re-solve this dimension (instead of the family's own, see "
        "`crosslink sections`) so the section keeps the equal area of --area (repeatable)",
    )
    g.add_argument(
        "--area",
        metavar="M2",
        help="the equal area [m²] of the sections compared: by default the paper's "
        "π·0.02² (the paper's six as --dim leaves them, at their Table 2 sizes its own "
        "rounding of it; every other family, after --dim, re-solved to it through the "
        "dimension `crosslink sections` names or the one --equal-area names); a number "
        "re-solves every section to it; 'free' keeps every size as given (the verdict then "
        "compares only the sections of equal area); optimise and sweep hold it exactly",
    )
    g.add_argument("--motion-time", type=_finite, metavar="S", help="override T in every case [s]")
    g.add_argument("--payload", type=_finite, metavar="KG", help="override the payload [kg]")
    g.add_argument("--gravity", type=_finite, metavar="M_S2", help="override g [m/s²]")
    g.add_argument("--theta-final", type=_finite, metavar="RAD", help="override θf [rad]")

    g = p.add_argument_group("arm and material")
    g.add_argument(
        "--link-length", type=_finite, default=0.5, metavar="M",
        help="link length [m] (default 0.5)",
    )
    g.add_argument(
        "--density", type=_finite, metavar="KG_M3", help="density [kg/m³] (default 7850, steel)"
    )
    g.add_argument("--material", choices=list(MATERIALS),
                   help="named material: sets the density, and E and the yield strength of the "
                        "beam measures (default steel)")  # fmt: skip
    g.add_argument(
        "--in-plane",
        choices=IN_PLANE_AXES,
        default="height",
        help="section direction in the plane of motion (default height)",
    )

    g = p.add_argument_group("tolerances (fractions of nominal: 0.001 = 0.1 %)")
    for name, default in (("dim", 0.001), ("length", 0.001), ("torque", 0.002)):
        g.add_argument(
            f"--{name}-tol",
            type=_finite,
            metavar="FRAC",
            help=f"symmetric band ±FRAC (default {default:g})",
        )
        g.add_argument(
            f"--{name}-band",
            type=_finite,
            nargs=2,
            metavar=("LOWER", "UPPER"),
            help="asymmetric band as two signed fractions, e.g. -0.001 0.002",
        )
    g.add_argument(
        "--youngs-tol",
        type=_finite,
        metavar="FRAC",
        help="Young's modulus E: symmetric band ±FRAC (default none: E certain; needs --elastic; "
        "one link only: an arm's links take their materials' E)",
    )
    g.add_argument(
        "--youngs-band",
        type=_finite,
        nargs=2,
        metavar=("LOWER", "UPPER"),
        help="Young's modulus E: asymmetric band as two signed fractions (needs --elastic; one "
        "link only)",
    )
    g.add_argument(
        "--tol",
        action="append",
        default=None,
        metavar="KEY=TOL",
        help="a band as a drawing gives it, repeatable; KEY is dimension, length, torque, a "
        "dimension's name (t), link1.t, link1.dimension, link1.length or joint1.torque (the "
        "most specific wins) and TOL ±0.05mm, +0.05/-0.02mm, ±20um, ±0.1%%, IT7 (±IT/2), "
        "h7 (-IT/0), H7 (0/+IT) or 2768-m; e.g. --tol dimension=IT9 --tol link1.t=±0.05mm",
    )
    g.add_argument("--joint-offset", type=_finite, default=0.0, metavar="RAD",
                   help="every joint's zero offset: a band ±RAD, normal (default 0: "
                   "calibrated; 1 arcsec = 4.848e-6 rad)")  # fmt: skip
    g.add_argument("--encoder-counts", type=int, default=0, metavar="N",
                   help="every joint's encoder counts per turn: a uniform error within ±½ "
                   "count, ±pi/N rad (default 0: a perfect encoder)")  # fmt: skip
    g.add_argument("--backlash", type=_finite, default=0.0, metavar="RAD",
                   help="every joint's backlash dead band [rad]: a uniform error within "
                   "±RAD/2 (default 0: none; 1 arcmin = 2.909e-4 rad)")  # fmt: skip
    g.add_argument(
        "--sigma-level",
        type=_finite,
        default=3.0,
        metavar="K",
        help="the band's half-width is K σ (default 3)",
    )
    g.add_argument(
        "--worst-case-level",
        type=_finite,
        default=3.0,
        metavar="K",
        help="worst-case corners at μ ± K σ (default 3)",
    )
    g.add_argument(
        "--torque-error",
        choices=TORQUE_ERROR_MODELS,
        default="relative",
        help="torque error as a fraction of τ_nom(t) (relative, default) or of max|τ_nom| (peak)",
    )

    g = p.add_argument_group("measures and solver")
    g.add_argument(
        "--covariance",
        choices=COVARIANCE_KINDS,
        default="sample",
        help="divide by N-1 (sample, default) or N (population)",
    )
    g.add_argument(
        "--ellipse-scale",
        type=_finite,
        default=3.0,
        metavar="S",
        help="ellipse semi-axes S·√λ (default 3)",
    )
    g.add_argument(
        "--elastic",
        action="store_true",
        help="add each run's static tip deflection (its own link's, or an arm's every link's, "
        "under gravity and the payload at rest at the end) to its end position (default: "
        "rigid, as the paper)",
    )
    g.add_argument(
        "--include-length",
        action="store_true",
        help="include the link length in the sensitivities and L",
    )
    g.add_argument(
        "--solver",
        choices=SOLVER_METHODS,
        default="DOP853",
        help="Runge-Kutta pair (default DOP853)",
    )
    g.add_argument("--rtol", type=_finite, default=1e-12, help="relative tolerance (default 1e-12)")
    g.add_argument("--atol", type=_finite, default=1e-14, help="absolute tolerance (default 1e-14)")
    g.add_argument(
        "--time-limit",
        type=_finite,
        default=60.0,
        metavar="S",
        help="stop a batch of integrations (one solver call over many runs) after S seconds "
        f"(default 60, at most {MAX_TIME_LIMIT:g}); a bound on each batch, not on the whole "
        "command",
    )
    g.add_argument(
        "--max-steps",
        type=int,
        default=SolverOptions.max_steps,
        metavar="N",
        help=f"stop an integration after N solver steps (default {SolverOptions.max_steps:,})",
    )
    g = p.add_argument_group("propagation methods (study only)")
    g.add_argument(
        "--method",
        action="append",
        choices=METHODS,
        metavar="METHOD",
        help="worst-case (default), monte-carlo, sobol, unscented or linear; "
        "repeat to compare several in one file",
    )
    g.add_argument(
        "--samples",
        type=int,
        default=4096,
        metavar="N",
        help=f"Monte Carlo / Sobol' samples (default 4096, at most {MAX_SAMPLES:,})",
    )
    g.add_argument("--seed", type=int, metavar="S", help="seed of the random sampling")
    g.add_argument(
        "--epsilon",
        type=_finite,
        metavar="M",
        help="with monte-carlo/sobol: also estimate P(|end - target| <= M) [m] "
        "and its 95 %% Wilson interval",
    )
    p.add_argument("--out", metavar="FILE",
                   help="write the output here: the CSV (report: the HTML file); '-' for "
                        "standard output")  # fmt: skip
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar on standard error (it shows only on a terminal, "
                        "never in a file or a pipe)")  # fmt: skip
    return p


def _allocation_arguments(g: Any) -> None:
    """The options `allocate` and `answer` share: the requirement, the weights, the bounds."""
    g.add_argument("--target", type=_finite, default=0.9973, metavar="P",
                   help="the probability to meet (default 0.9973)")  # fmt: skip
    g.add_argument("--weight", action="append", default=[], metavar="[SECTION.]PARAMETER=C",
                   help="cost weight c_i of a parameter, e.g. torque_error=4, in every "
                        "section that has it, or hollow_circle.t=2 in one (repeatable; "
                        "default 1 each)")  # fmt: skip
    g.add_argument("--min-tol", type=_finite, default=1e-5, metavar="FRAC",
                   help="narrowest allocated half-width (default 1e-5)")  # fmt: skip
    g.add_argument("--max-tol", type=_finite, default=0.05, metavar="FRAC",
                   help="widest allocated half-width (default 0.05)")  # fmt: skip
    g.add_argument("--confirm-samples", type=int, default=100_000, metavar="N",
                   help="samples of the confirming Monte Carlo (default 100,000)")  # fmt: skip
    g.add_argument("--cost", choices=COST_MODELS, default="reciprocal",
                   help="the cost model: reciprocal (default), Σ c_i/t_i; exponential, "
                        "Σ c_i exp(-K t_i/r_i) with r_i today's band and K --cost-rate "
                        "(a design file's [cost] table instead)")  # fmt: skip
    g.add_argument("--cost-rate", type=_finite, default=1.0, metavar="K",
                   help="the exponential model's rate per today's band (default 1)")
    g.add_argument("--grade-costs", metavar="FILE",
                   help="a CSV of a cost per ISO 286-1 grade (columns grade,cost; rows such "
                        "as IT7,5), times each size's weight: the grade search coarsens "
                        "where it saves most and offers only its grades (allocate: with "
                        "--grades)")  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``crosslink`` command."""
    common = _options_parser()
    parser = _Parser(
        prog="crosslink",
        description="Worst-case study of a one-link arm with six cross sections "
        "(Naveen & Rout, 2017). SI units; tolerances as fractions.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, text in (
        ("study", "one row per section × case: MPP, MPD, ellipse, TI, K, L, beam measures"),
        ("runs", "every worst-case run's parameters and end position"),
        ("sensitivity", "TI, K, each normalised sensitivity c_i and L per section"),
        ("paper", "run Table 3 and check each of the paper's stated findings"),
    ):
        sub.add_parser(name, parents=[common], help=text, description=text)
    text = ("which tolerance matters: Sobol' first-order and total indices (SALib) of the tip's "
            "distance from the target, its x and y errors and the static deflection, one row "
            "per section × case × output × parameter")  # fmt: skip
    sobol = sub.add_parser("sobol", parents=[common], help=text, description=text
                           + "; --samples is the base sample size N, a power of two from 16 to "
                           f"{MAX_BASE_SAMPLES:,}: N (D + 2) runs for D parameters")  # fmt: skip
    sobol.add_argument(
        "--morris",
        type=int,
        metavar="R",
        help="Morris screening instead (μ* over each tolerance band, R trajectories from 2 to "
        "1000: R (D + 1) runs), the cheap first look",
    )
    sobol.add_argument("--control", choices=CONTROLS, default="tangent",
                       help="the control variate: tangent (default), the arm's tangent model "
                            "at the nominal parameters, whose own sample (--control-samples) "
                            "narrows the intervals while the arm is nearly linear over its "
                            "bands; none, the plain estimates. Both estimate the same "
                            "indices")  # fmt: skip
    sobol.add_argument("--control-samples", type=int, metavar="M",
                       help="base samples of the tangent's own sample, a power of two from N "
                            f"to {MAX_CONTROL_SAMPLES:,} (default 8 N; M (D + 2) runs of the "
                            "tangent, which are cheap)")  # fmt: skip
    sobol.add_argument("--scheduler", default="serial", metavar="WHERE",
                       help="where the 8 scramblings' batches run: serial (default), local (a "
                            "Dask LocalCluster of this machine's cores) or a Dask scheduler's "
                            "address; the indices are the same")  # fmt: skip
    text = ("which dimensions are best: minimise an objective over one family's dimensions "
            "(differential evolution) at the paper's equal area or under a mass budget, with "
            "strength and stiffness limits; one row per family × case, beside the paper's "
            "six")  # fmt: skip
    opt = sub.add_parser("optimise", parents=[common], help=text, description=text)
    g = opt.add_argument_group("design optimisation")
    g.add_argument("--family", nargs="+", required=True, metavar="FAMILY",
                   choices=[k for k, c in SECTION_TYPES.items() if c is not Polygon],
                   help="section families to optimise (any of `crosslink sections` but "
                        "polygon)")  # fmt: skip
    g.add_argument("--objective", choices=OBJECTIVES, default="mpd",
                   help="minimise the worst-case MPD (default), the area, the worst static "
                        "deflection, the mass or the miss 1 - P(|e| <= --epsilon)")  # fmt: skip
    g.add_argument("--max-mass", type=_finite, metavar="KG", help="the link's mass at most [kg]")
    g.add_argument("--min-safety-factor", type=_finite, metavar="S",
                   help="yield / peak root stress at least S")  # fmt: skip
    g.add_argument("--min-frequency", type=_finite, metavar="HZ",
                   help="first bending frequency with the payload at least [Hz]")  # fmt: skip
    g.add_argument("--bound", action="append", default=[], metavar="FAMILY.NAME=LOW,HIGH",
                   help="a dimension's bounds [m], e.g. hollow_circle.t=0.002,0.01 "
                        f"(repeatable; default {BOUND_FACTORS[0]:g}-{BOUND_FACTORS[1]:g}x the "
                        "family's start size)")  # fmt: skip
    g.add_argument("--generations", type=int, default=40, metavar="G",
                   help="differential evolution's generations (default 40)")  # fmt: skip
    g.add_argument("--population", type=int, default=12, metavar="P",
                   help="members per free dimension (default 12)")  # fmt: skip
    g.add_argument("--scheduler", default="serial", metavar="WHERE",
                   help="where each generation's designs are evaluated: serial (default), "
                        "local (a Dask LocalCluster) or a Dask scheduler's address")  # fmt: skip
    g.add_argument("--chunk", type=int, metavar="C",
                   help="designs per task (default: one task per generation); the same C "
                        "gives the same optimum on every scheduler")  # fmt: skip
    text = ("how loose may each tolerance be: the widest bands, by the cost model (--cost; "
            "the reciprocal Σ c_i/t_i by default), with P(|end - target| <= --epsilon) >= "
            "--target, confirmed by a Monte Carlo; one row per section × case × parameter, "
            "beside the options' own bands")  # fmt: skip
    alloc = sub.add_parser("allocate", parents=[common], help=text, description=text)
    g = alloc.add_argument_group("tolerance allocation")
    _allocation_arguments(g)
    g.add_argument("--max-mpd", type=_finite, metavar="M",
                   help="the other requirement, instead of --epsilon: the worst-case MPD at "
                        "most M [m], computed with the full model at every step")  # fmt: skip
    g.add_argument("--grades", action="store_true",
                   help="also search the ISO 286-1 grades: the coarsest IT grade of each "
                        "size that still meets the target, confirmed on the same samples "
                        "(columns grade, grade_allowed, grade_cost_share, p_grades)")  # fmt: skip
    text = ("the designer's question in one command: which section (the verdict), which "
            "tolerance matters (Sobol' total indices of the tip's distance, --samples N) and "
            "how loose each may be for P(|end - target| <= --epsilon) >= --target, in mm and "
            "ISO 286-1 grades, confirmed by a Monte Carlo; one row per parameter of the chosen "
            "section (or arm) in each case, the most important first")  # fmt: skip
    ans = sub.add_parser("answer", parents=[common], help=text, description=text)
    _allocation_arguments(ans.add_argument_group("tolerance allocation"))
    text = ("a design sweep: many drawn designs of each family × cases × tolerance levels, "
            "serial or on Dask, with the Pareto front; one row per design × case × "
            "level")  # fmt: skip
    sw = sub.add_parser("sweep", parents=[common], help=text, description=text)
    g = sw.add_argument_group("design sweep")
    g.add_argument("--family", nargs="+", required=True, metavar="FAMILY",
                   choices=[k for k, c in SECTION_TYPES.items() if c is not Polygon],
                   help="section families to sweep (any but polygon)")  # fmt: skip
    g.add_argument("--designs", type=int, default=1024, metavar="N",
                   help="designs drawn per family (scrambled Sobol' points in the bounds of "
                        "optimise; default 1024)")  # fmt: skip
    g.add_argument("--levels", type=_finite, nargs="+", default=[1.0], metavar="K",
                   help="tolerance levels: every band times K (default 1)")  # fmt: skip
    g.add_argument("--chunk", type=int, default=256, metavar="C",
                   help="designs per task, each one batched call (default 256)")  # fmt: skip
    g.add_argument("--scheduler", default="serial", metavar="WHERE",
                   help="serial (default), local (a Dask LocalCluster of this machine's "
                        "cores) or a Dask scheduler's address, e.g. tcp://host:8786")  # fmt: skip
    g.add_argument("--pareto", nargs="+", default=["mass", "deflection", "mpd"],
                   choices=["area", "mass", "deflection", "mpd"], metavar="MEASURE",
                   help="measures of the Pareto front (default mass deflection mpd)")  # fmt: skip
    text = ("a self-contained HTML report of the study (interactive figures, tables, every "
            "convention, the paper's findings, the design file), which opens offline")  # fmt: skip
    rep = sub.add_parser("report", parents=[common], help=text, description=text
                         + "; --out is the HTML file (default crosslink-report.html, '-' for "
                         "standard output)")  # fmt: skip
    rep.add_argument("--link", metavar="URL",
                     help="the dashboard address that reopens these settings, written into "
                          "the report as a link")  # fmt: skip
    text = "list the section families, their dimensions and units (for design files)"
    sub.add_parser("sections", help=text, description=text)
    text = "list every column of the CSVs crosslink writes, with its unit and meaning"
    sub.add_parser("columns", help=text, description=text)
    return parser


#: Options a design file replaces (their destinations in the parsed arguments).
_DESIGNED = ("sections", "cases", "dim", "equal_area", "motion_time", "payload", "gravity",
             "theta_final", "link_length", "density", "material", "in_plane", "dim_tol",
             "dim_band", "length_tol", "length_band", "torque_tol", "torque_band",
             "sigma_level", "worst_case_level", "torque_error", "covariance", "ellipse_scale",
             "include_length", "elastic", "solver", "rtol", "atol", "time_limit", "max_steps",
             "youngs_tol", "youngs_band", "tol", "joint_offset", "encoder_counts",
             "backlash")  # fmt: skip


def _check_design_alone(args: argparse.Namespace) -> None:
    """Refuse options that a design file replaces: the file says it all."""
    defaults = _options_parser()
    for dest in _DESIGNED:
        if getattr(args, dest) != defaults.get_default(dest):
            flag = "--" + dest.replace("_", "-")
            raise InvalidParameterError(
                flag, getattr(args, dest), "left out with --design",
                "The design file describes the sections, cases and conventions: put it there "
                "(see examples/).",
            )  # fmt: skip
    if args.command == "paper":
        raise InvalidParameterError("--design", args.design, "used with study, runs, "
                                    "sensitivity, sobol or allocate (paper runs the paper's "
                                    "own Table 3)")  # fmt: skip


def _families() -> str:
    """The section families and their dimensions, one per line."""
    lines = []
    for kind, cls in SECTION_TYPES.items():
        dims = ", ".join(f"{n} ({cls.descriptions[n]}) [m]" for n in cls.dimension_names())
        extra = "; outer = [[w, v], ...], holes = [[[w, v], ...], ...] [m]"
        extra = extra if cls is Polygon else ""
        example = example_section(kind)
        start = ", ".join(f"{n}={v:g}" for n, v in example.dimensions.items())
        free = cls.equal_area_dimension
        if kind not in PAPER_SECTIONS:
            solved = solve_equal_area(example, PAPER_AREA, free).dimensions[free]
            start += f" with {free}={solved:.6g} for the equal area"
        lines.append(f"{kind:18} {cls.label}: {dims}{extra}; --sections starts at {start} "
                     f"(--area re-solves {free})")
    return "\n".join(lines)


def _joints(args: argparse.Namespace) -> tuple[JointErrors, ...]:
    """``--joint-offset``, ``--encoder-counts``, ``--backlash``: every joint's, or none."""
    flags = {"offset": "--joint-offset", "counts": "--encoder-counts", "backlash": "--backlash"}
    given = {"offset": args.joint_offset, "counts": args.encoder_counts,
             "backlash": args.backlash}  # fmt: skip
    if not any(given.values()):
        return ()
    try:
        return (JointErrors(**given),)
    except InvalidParameterError as err:
        name = err.parameter.removeprefix("joint.")
        raise InvalidParameterError(flags[name], err.value, err.valid, err.hint) from None


def _drawing(given: list[str] | None) -> tuple[tuple[str, Spec], ...]:
    """``--tol KEY=TOL`` flags as (key, spec) pairs for :attr:`Tolerances.drawing`."""
    pairs = []
    for item in given or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise InvalidParameterError("--tol", item, "KEY=TOL, e.g. link1.t=±0.05mm or "
                                        "dimension=IT9")  # fmt: skip
        pairs.append((key.strip(), parse_spec(text.strip(), f"tolerance {key.strip()}")))
    return tuple(pairs)


@overload
def _band(args: argparse.Namespace, name: str, default: float) -> Band: ...
@overload
def _band(args: argparse.Namespace, name: str, default: None) -> Band | None: ...
def _band(args: argparse.Namespace, name: str, default: float | None) -> Band | None:
    tol, band = getattr(args, f"{name}_tol"), getattr(args, f"{name}_band")
    if tol is not None and band is not None:
        raise InvalidParameterError(f"--{name}-tol", tol, f"given alone (not with --{name}-band)")
    if band is not None:
        try:
            return Band(*band)
        except InvalidParameterError as err:
            raise InvalidParameterError(f"--{name}-band", tuple(band), err.valid) from err
    if tol is None and default is None:
        return None
    try:
        return Band.symmetric(cast(float, default if tol is None else tol))  # not both None
    except InvalidParameterError as err:
        raise InvalidParameterError(f"--{name}-tol", tol, err.valid) from err


def _once(option: str, values: list) -> None:
    repeated = sorted({v for v in values if values.count(v) > 1}, key=str)
    if repeated:
        raise InvalidParameterError(option, repeated[0], "listed once")


def _sections(args: argparse.Namespace) -> dict[str, Section]:
    """The ``--sections`` at equal area unless said (``--area``, ``--dim``, ``--equal-area``).

    By default the sections are compared at the paper's area: the paper's six as ``--dim``
    leaves them (at their Table 2 sizes, its own rounding of π·(20 mm)²; changed, as a
    slider changes them), every other family, after ``--dim``, re-solved to it through the
    family's equal-area dimension (as the dashboard's "Your sections"); ``--equal-area
    SECTION.NAME`` re-solves any section through the dimension it names. A number for
    ``--area`` re-solves every section to that area; ``free`` keeps every size as given.
    A dimension both given by ``--dim`` and re-solved is refused. Each re-solved dimension
    is said on standard error once every section is solved (not with ``--quiet``).
    """
    _once("--sections", args.sections)
    area = _area(args.area)
    sections = {name: example_section(name) for name in args.sections}
    given: dict[str, dict[str, str]] = {name: {} for name in args.sections}
    for item in args.dim:
        target, sep, raw = item.partition("=")
        kind, dot, dim = target.partition(".")
        if not sep or not dot:
            raise InvalidParameterError(
                "--dim", item, "SECTION.NAME=VALUE, e.g. hollow_circle.t=0.008"
            )
        if kind not in sections:
            raise InvalidParameterError(
                "--dim", item, "a section among --sections: " + ", ".join(sections)
            )
        try:
            value = float(raw)
        except ValueError:
            raise InvalidParameterError(f"{kind}.{dim}", raw, "a number [m]") from None
        sections[kind] = sections[kind].replace(**{dim: value})
        given[kind][dim] = item
    chosen: dict[str, str] = {}
    for item in args.equal_area:
        kind, dot, dim = item.partition(".")
        if not dot or kind not in sections:
            raise InvalidParameterError(
                "--equal-area",
                item,
                "SECTION.NAME for a section among --sections: " + ", ".join(sections),
            )
        if area is None:
            raise InvalidParameterError("--equal-area", item, "left out with --area free "
                                        "(which keeps every section's own area)")  # fmt: skip
        if kind in chosen:
            raise InvalidParameterError("--equal-area", item, f"one dimension per section "
                                        f"({kind}.{chosen[kind]} is given already)")  # fmt: skip
        if dim in given[kind]:
            raise InvalidParameterError("--equal-area", item, f"a dimension that --dim does "
                                        f"not set ({given[kind][dim]})")  # fmt: skip
        chosen[kind] = dim
    if area is None:
        return sections
    notes = []
    for kind, section in sections.items():
        if kind not in chosen and args.area is None and kind in PAPER_SECTIONS:
            continue  # the paper's own: its Table 2 size, or what --dim made of it
        free = chosen[kind] if kind in chosen else str(section.equal_area_dimension)
        if free in given[kind]:
            raise InvalidParameterError(
                "--dim", given[kind][free],
                f"a dimension other than {kind}.{free}, which is re-solved for the equal "
                f"area {area * 1e6:.5g} mm²: name another with --equal-area {kind}.NAME, or "
                "keep the section's own area with --area free",
            )  # fmt: skip
        try:
            sections[kind] = solved = solve_equal_area(section, area, free)
        except CrosslinkError as err:
            flag = "--area" if args.area is not None else "the equal area (--area)"
            raise NoSolutionError(
                f"{kind} cannot be re-solved to {flag} {area * 1e6:.5g} mm² through {free}: "
                f"{err} Or name another dimension with --equal-area {kind}.NAME, or keep "
                "its own area with --area free.") from None  # fmt: skip
        notes.append(f"{kind}: {free} = {solved.dimensions[free] * 1e3:.4g} mm, re-solved to "
                     f"the equal area {solved.properties.area * 1e6:.5g} mm² (--area free "
                     "keeps its own)")  # fmt: skip
    if not args.quiet:  # standard error: a CSV on standard output stays clean
        for note in notes:
            _complain(note)
    return sections


#: The API's names of the options the command line sets, and their flags: an error in a
#: value given by flag names the flag (a design file's errors keep the file's names).
_FLAGS = {
    "motion_time": "--motion-time", "payload_mass": "--payload", "gravity": "--gravity",
    "theta_final": "--theta-final", "link_length": "--link-length", "density": "--density",
    "ellipse_scale": "--ellipse-scale", "sigma_level": "--sigma-level",
    "worst_case_level": "--worst-case-level", "solver.method": "--solver",
    "solver.rtol": "--rtol", "solver.atol": "--atol", "solver.time_limit": "--time-limit",
    "solver.max_steps": "--max-steps",
}  # fmt: skip


def _flagged(build: Callable[[argparse.Namespace], Any]) -> Callable[[argparse.Namespace], Any]:
    """``build(args)``, its bad-value errors named by the flags that gave the values."""

    @functools.wraps(build)
    def named(args: argparse.Namespace) -> Any:
        try:
            return build(args)
        except InvalidParameterError as err:
            if err.parameter in _FLAGS:
                raise InvalidParameterError(_FLAGS[err.parameter], err.value, err.valid,
                                            err.hint) from None  # fmt: skip
            raise

    return named


@_flagged
def _cases(args: argparse.Namespace) -> dict[str, Case]:
    """The selected cases with any overrides, named as the dashboard names them."""
    _once("--cases", args.cases)
    changes = {
        k: v
        for k, v in (
            ("motion_time", args.motion_time),
            ("payload_mass", args.payload),
            ("gravity", args.gravity),
            ("theta_final", args.theta_final),
        )
        if v is not None
    }
    cases = [dataclasses.replace(PAPER_CASES[n], **changes) for n in args.cases]
    labels = [case_label(c) for c in cases]
    if len(set(labels)) < len(labels):  # overrides made two cases alike: keep them apart
        labels = [f"{label}-{n}" for label, n in zip(labels, args.cases, strict=True)]
    return dict(zip(labels, cases, strict=True))


@_flagged
def _study_options(args: argparse.Namespace) -> StudyOptions:
    if args.density is not None and args.material is not None:
        raise InvalidParameterError("--density", args.density, "given alone (not with --material)")
    density = (
        MATERIALS[args.material]
        if args.material
        else (7850.0 if args.density is None else args.density)
    )
    tolerances = Tolerances(
        dimension=_band(args, "dim", 0.001),
        length=_band(args, "length", 0.001),
        torque=_band(args, "torque", 0.002),
        youngs_modulus=_band(args, "youngs", None),
        sigma_level=args.sigma_level,
        worst_case_level=args.worst_case_level,
        drawing=_drawing(args.tol),
        joints=_joints(args),
    )
    return StudyOptions(
        link_length=args.link_length,
        density=density,
        in_plane_axis=args.in_plane,
        tolerances=tolerances,
        torque_error=args.torque_error,
        covariance=args.covariance,
        ellipse_scale=args.ellipse_scale,
        include_length_sensitivity=args.include_length,
        solver=SolverOptions(args.solver, args.rtol, args.atol, args.time_limit, args.max_steps),
        material=args.material or "steel",
        elastic=args.elastic,
    )


class _OutputError(Exception):
    """Standard output cannot be written (closed, or its device is full)."""


class _Bar:
    """A progress bar on standard error, for a terminal only (never in a file or a pipe).

    Called as ``bar(done, total)`` (the core's progress callbacks); :meth:`end` closes a
    line left part way, so an error or the summary starts on its own.
    """

    def __init__(self, what: str) -> None:
        self.what = what
        self.open = False

    def __call__(self, done: int, total: int) -> None:
        width = 30
        filled = int(width * done / total) if total else width
        sys.stderr.write(f"\r{self.what} [{'#' * filled}{'.' * (width - filled)}] "
                         f"{done}/{total}")  # fmt: skip
        self.open = done != total
        if not self.open:
            sys.stderr.write("\n")
        sys.stderr.flush()

    def end(self) -> None:
        if self.open:
            self.open = False
            sys.stderr.write("\n")
            sys.stderr.flush()


def _bar(args: argparse.Namespace, what: str) -> _Bar | None:
    """A :class:`_Bar` when standard error is a terminal and ``--quiet`` is not given."""
    stream = sys.stderr
    if getattr(args, "quiet", False) or stream is None or not stream.isatty():
        return None
    return _Bar(what)


def _ended(bar: _Bar | None) -> None:
    if bar is not None:
        bar.end()


def _say(text: str) -> None:
    """Print a line to standard output, or raise :class:`_OutputError` if it cannot be."""
    if sys.stdout is None:  # started with its descriptor closed (`crosslink ... >&-`)
        raise _OutputError("standard output is closed")
    try:
        print(text)
    except BrokenPipeError:
        raise
    except OSError as err:
        raise _OutputError(f"cannot write to standard output ({err.strerror})") from None


def write_atomically(path: str, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename.

    A failed write (a full disk, a size limit, an interrupt) leaves an existing file at
    ``path`` as it was and no partial file behind. A symbolic link is followed (the file it
    points at is replaced, the link kept); a path that exists and is not a regular file (a
    device such as /dev/null, a named pipe) is written through, never renamed over.

    Raises
    ------
    OSError
        If the folder cannot be written or the write fails.
    """
    if _written_through(path):
        with open(path, "a", encoding="utf-8", newline="") as stream:
            stream.write(text)
        return
    path = os.path.realpath(path)  # a symbolic link: the file it points at is written
    folder = os.path.dirname(path)
    handle, tmp = tempfile.mkstemp(prefix=".crosslink-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        if os.path.exists(path):  # keep the permissions of the file being replaced
            shutil.copymode(path, tmp)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _written_through(path: str) -> bool:
    """Whether ``path`` is written through (appended to) rather than replaced.

    So are a device, a named pipe and a descriptor's name (/dev/stdout, /dev/fd/N,
    /proc/PID/fd/N), whatever it leads to. A descriptor's name leads to what the shell
    opened (a pipe, a terminal, a file opened to append to), so it is decided on the name
    as given, before any link is followed.
    """
    if re.match(r"/dev/(stdout|stderr|stdin|fd/)|/proc/[^/]+/fd/", path):
        return True
    # a device or a pipe (a regular file under /dev, as in /dev/shm, is replaced as any)
    return os.path.exists(path) and not os.path.isfile(path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _check_out(out: str | None, design: str | None = None) -> None:
    """Refuse an --out that cannot be written before any work is done.

    A regular file's folder is tried with a temporary file (what :func:`write_atomically`
    will make), so a folder that cannot be written (/sys, /proc, a read-only mount) is
    refused now, not after the computation. ``design``: the design file, never overwritten.
    """
    if out is None or out == "-":
        return
    valid = "a file path in an existing folder, or '-' for standard output"
    if not out.strip() or os.path.isdir(out) or "\0" in out or out.endswith(os.sep):
        raise InvalidParameterError("--out", out, valid)
    if _written_through(out):  # a device, a pipe, a descriptor's name
        if not os.path.exists(out) or not os.access(out, os.W_OK):
            raise InvalidParameterError("--out", out, "a writable file path (it is not)")
        return
    target = os.path.realpath(out)
    if not os.path.isdir(os.path.dirname(target)):
        raise InvalidParameterError("--out", out, valid, "Its folder does not exist.")
    same = design is not None and os.path.exists(target) and os.path.exists(design)
    if same and os.path.samefile(target, str(design)):
        raise InvalidParameterError("--out", out, "another file than --design",
                                        "It would overwrite the design file.")  # fmt: skip
    try:
        handle, probe = tempfile.mkstemp(prefix=".crosslink-", suffix=".tmp",
                                         dir=os.path.dirname(target))  # fmt: skip
    except OSError as err:
        raise InvalidParameterError(
            "--out",
            out,
            f"a writable file path (no file can be made in "
            f"{os.path.dirname(target)}: {err.strerror or err}); nothing was computed",
        ) from None
    os.close(handle)
    os.unlink(probe)


def _write(frame: pd.DataFrame, out: str | None) -> None:
    _write_text(table_csv(frame), out, f"{len(frame)} rows")


def _write_text(text: str, out: str | None, what: str) -> None:
    """``text`` to standard output (``-``) or the file ``out``, saying ``what`` was written."""
    if out == "-":
        _say(text.removesuffix("\n"))
    elif out is not None:
        _check_out(out)
        try:
            write_atomically(out, text)
        except OSError as err:
            raise InvalidParameterError(
                "--out",
                out,
                f"a writable file path ({err.strerror or err}); the file was not changed",
            ) from None
        _say(f"wrote {what} to {out}")


def _print_study(result: StudyResult) -> None:
    frame = result.to_dataframe()
    table = cast(pd.DataFrame, frame[list(_TABLE_COLUMNS)]).rename(columns=_TABLE_COLUMNS)
    _say(table.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    for _, row in frame[frame["warning"] != ""].iterrows():
        _say(f"warning: {row['section']}, case {row['case']}: {row['warning']}")
    _say(f"({sum(r.n_runs for r in result.results)} runs in {result.seconds * 1e3:.1f} ms)")
    for case in result.case_names:  # the answer, as the dashboard gives it first
        found = [r for r in result.results if r.case_name == case]
        if len(found) > 1:
            _say(f"verdict, case {case}: {verdict(candidates_of_study(found)).text}")


def _print_paper(result: StudyResult) -> None:
    findings = check_findings(result)
    for f in findings:
        verdict = {True: "REPRODUCED", False: "NOT REPRODUCED", None: "NOT EVALUATED"}
        _say(f"({f.key}) {verdict[f.reproduced]}: {f.claim}\n    ours: {f.evidence}\n")
    held = sum(f.reproduced is True for f in findings)
    _say(f"{held} of {len(findings)} findings reproduced under these conventions.")


def _row_seed(seed: int | None, *names: str) -> np.random.Generator | None:
    """A generator for one row, from --seed and the row's names.

    A row's numbers then do not depend on which other rows are on the command line.
    """
    if seed is None:
        return None
    key = zlib.crc32("|".join(names).encode())
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(key,)))


def _methods_table(args: argparse.Namespace, models: Sequence[UncertainArm]) -> pd.DataFrame:
    """One row per arm (a section × case for the paper's) × method (``study --method ...``)."""
    _named(normalise_seed, {"seed": "--seed"}, args.seed)  # validate it once
    rows = []
    for model in models:
        results = [_named(propagate_model, {"samples": "--samples"}, model, method,
                          args.samples, _row_seed(args.seed, model.name, model.case_name, method))
                   for method in args.method]  # fmt: skip
        worst = next((r for r in results if r.method == "worst-case"), None)
        for r in results:
            row = r.row()
            sampled = r.mpp_std_error is not None
            points = cast(np.ndarray, r.points)  # not None when sampled (None: "linear")
            row["inside_worst_case"] = (fraction_inside(points, worst.measures)
                                        if sampled and worst is not None else None)  # fmt: skip
            if args.epsilon is not None:
                p, lo, hi = (probability_within(points, r.measures.target, args.epsilon)
                             if sampled else (None, None, None))  # fmt: skip
                row.update(p_within=p, p_within_low=lo, p_within_high=hi)
            rows.append(row)
    return pd.DataFrame(rows)


def _report_methods(args: argparse.Namespace, models: Sequence[UncertainArm]) -> int:
    """``study --method ...``: the methods table of these arms, printed and written."""
    frame = _methods_table(args, models)
    if args.out != "-":
        _print_methods(frame)
    _write(frame, args.out)
    return _flushed(args)


def _print_methods(frame: pd.DataFrame) -> None:
    columns = {"method": "method", "section": "section", "case": "case", "n_runs": "runs",
               "mpd": "MPD [m]", "mpp_std_error": "± SE [m]", "semi_major": "semi-major [m]",
               "area": "area [m²]", "seconds": "time [s]"}  # fmt: skip
    if "volume" in frame:  # a spatial arm's: the ellipsoid's three semi-axes and volume
        columns = {**{k: v for k, v in columns.items() if k not in ("semi_major", "area")},
                   "semi_axis_1": "a1 [m]", "semi_axis_2": "a2 [m]", "semi_axis_3": "a3 [m]",
                   "volume": "volume [m³]"}  # fmt: skip
        columns["seconds"] = columns.pop("seconds")
    table = cast(pd.DataFrame, frame[list(columns)]).copy()
    for name in list(columns)[3:]:  # a method without a value (None) shows blank, not "None"
        table[name] = pd.to_numeric(table[name], errors="coerce")
    table = table.rename(columns=columns)
    _say(table.to_string(index=False, na_rep="", float_format=lambda x: f"{x:.4g}"))
    for _, row in frame[frame["warning"] != ""].iterrows():
        _say(f"warning: {row['section']}, case {row['case']}, {row['method']}: {row['warning']}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``crosslink`` command; return its exit status.

    0 on success; 2 for bad input (one line naming the parameter, its value and the valid
    range); 1 when standard output cannot be written or is closed early (``| head``, which
    ends quietly); 130 on Ctrl-C. Every failure is one line on standard error, never a
    traceback.
    """
    try:
        return _main(argv)
    except KeyboardInterrupt:
        _complain("crosslink: interrupted (Ctrl-C); nothing more was written")
        return 130


def _complain(line: str) -> None:
    """One line on standard error, if it can be written at all."""
    with contextlib.suppress(OSError, AttributeError, ValueError):
        print(line, file=sys.stderr)


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if args.command == "sections":
            _say(_families())
            return _flushed(args)
        if args.command == "columns":
            from .columns import table

            _say("\n".join(f"{name:32} {unit:20} {meaning}" for name, unit, meaning
                            in [("column", "unit", "meaning"), *table()]))  # fmt: skip
            return _flushed(args)
        _check_out(args.out, getattr(args, "design", None))
        if args.command == "optimise":  # these two read their design file themselves
            return _report_optimise(args)
        if args.command == "sweep":
            return _report_sweep(args)
        if args.design is not None:
            _check_design_alone(args)
            if args.area is not None:  # optimise and sweep, above, take it for their family
                raise InvalidParameterError(
                    "--area", args.area, "left out with --design",
                    "A [sections.NAME] table gives its own equal_area and area (see "
                    "examples/).")  # fmt: skip
            if args.method and args.command != "study":
                raise InvalidParameterError("--method", args.method, "used with `study` only")
            design = load_design(args.design)
            if design.arm is not None:
                return _report_arm(args, design)
            models = _link_models(design.sections, design.cases, design.options)
            if args.method:
                return _report_methods(args, models)
            if args.command == "sobol":
                return _report_sobol(args, models)
            if args.command == "allocate":
                return _report_allocate(args, models, design.cost)
            if args.command == "answer":
                return _report_answer(args, models, lambda: _link_verdicts(
                    design.sections, design.cases, design.options), design.cost)  # fmt: skip
            if args.command == "report":
                return _report_html(args, design.sections, design.cases, design.options)
            result = run_study(design.sections, design.cases, design.options)
            return _report(args, result)
        if args.command == "allocate":
            return _report_allocate(args, _link_models(_sections(args), _cases(args),
                                                       _study_options(args)))  # fmt: skip
        if args.command == "answer":
            sections, cases, opts = _sections(args), _cases(args), _study_options(args)
            return _report_answer(args, _link_models(sections, cases, opts),
                                  lambda: _link_verdicts(sections, cases, opts))  # fmt: skip
        if args.command == "report":
            return _report_html(args, _sections(args), _cases(args), _study_options(args))
        if args.command == "sobol":
            if args.method:
                raise InvalidParameterError("--method", args.method, "used with `study` only")
            return _report_sobol(args, _link_models(_sections(args), _cases(args),
                                                    _study_options(args)))  # fmt: skip
        if args.method:
            if args.command != "study":
                raise InvalidParameterError("--method", args.method, "used with `study` only")
            return _report_methods(args, _link_models(_sections(args), _cases(args),
                                                      _study_options(args)))  # fmt: skip
        result = run_study(_sections(args), _cases(args), _study_options(args))
        return _report(args, result)
    except CrosslinkError as err:
        _complain(f"crosslink {args.command}: error: {err}")
        return 2
    except _OutputError as err:
        _complain(f"crosslink {args.command}: error: {err}")
        _silence_stdout()
        return 1
    except BrokenPipeError:  # e.g. `crosslink runs | head`: stop quietly, as Unix tools do
        _silence_stdout()
        return 1


def _report(args: argparse.Namespace, result: StudyResult) -> int:
    """Print and write what the command asks for; the exit status."""
    if args.command == "study":
        if args.out != "-":
            _print_study(result)
        _write(result.to_dataframe(), args.out)
    elif args.command == "runs":
        _write(result.runs_dataframe(), args.out or "-")
    elif args.command == "sensitivity":
        frame = result.sensitivity_dataframe()
        if args.out != "-":
            _say(frame.to_string(index=False, na_rep="", float_format=lambda x: f"{x:.6g}"))
        _write(frame, args.out)
    else:
        _print_paper(result)
        _write(result.to_dataframe(), args.out)
    return _flushed(args)


def _report_spatial(args: argparse.Namespace, design: Design) -> int:
    """`study`, `sobol` and `allocate` of a spatial arm's design: through its one model.

    ``study`` without ``--method`` is the worst case (the paper's technique) through the
    methods' path, which names the 2¹⁶ cap when the arm has more than 16 parameters.
    """
    models = _arm_models(design)
    if args.command == "sobol":
        return _report_sobol(args, models)
    if args.command == "allocate":
        return _report_allocate(args, models, design.cost)
    if args.command != "study":
        raise InvalidParameterError(
            "--design", args.design, "used with study, sobol or allocate for a spatial arm "
            "(its links' DH rows): the other subcommands take a planar arm so far",
        )  # fmt: skip
    if not args.method:
        args.method = ["worst-case"]
    return _report_methods(args, models)


def _report_arm(args: argparse.Namespace, design: Design) -> int:
    """`study`, `runs` and `sensitivity` of an arm design (:mod:`crosslink.multilink`)."""
    spec = design.arm
    assert spec is not None
    if isinstance(spec.arm, SectionArm):
        return _report_spatial(args, design)
    arm = spec.arm
    if args.command == "sobol":
        return _report_sobol(args, _arm_models(design))
    if args.command == "allocate":
        return _report_allocate(args, _arm_models(design), design.cost)
    if args.method:  # `study` alone takes --method (checked above)
        return _report_methods(args, _arm_models(design))
    if args.command == "answer":
        models = _arm_models(design)

        def compared() -> dict[str, Verdict]:
            if spec.compare_link is None:
                return {}
            results = compare_link_sections(arm, spec.compare_link, spec.compare,
                                            spec.motion, design.options, spec.control)  # fmt: skip
            return {models[0].case_name: verdict(candidates_of_arms(results))}

        return _report_answer(args, models, compared, design.cost)
    if args.command not in ("study", "runs", "sensitivity", "report"):
        raise InvalidParameterError(
            "--design", args.design, "used with study, runs, sensitivity, sobol, allocate or "
            "report for an [arm] design", "`crosslink paper` runs the paper's own one-link "
            "study.",
        )  # fmt: skip
    if args.command == "report":
        from .report import arm_report

        _refuse_report_options(args)
        how = "crosslink " + " ".join(map(shlex.quote, args.argv))
        compare = None if spec.compare_link is None else spec.compare
        bar = _bar(args, "report")
        try:
            text = _named(arm_report, {"link": "--link"}, arm, spec.motion,
                          design.options, spec.control, compare, spec.compare_link or 1,
                          link=args.link, how=how, progress=bar)  # fmt: skip
        finally:
            _ended(bar)
        out = "crosslink-report.html" if args.out is None else args.out
        _write_text(text, out, f"the report ({len(text) / 1e6:.1f} MB, opens offline)")
        return _flushed(args)
    if args.command == "sensitivity":  # per link; no integration
        name = "+".join(link.section.kind for link in arm.links)
        arms = ({name: arm} if spec.compare_link is None
                else compared_arms(arm, spec.compare_link, spec.compare))  # fmt: skip
        frame = arm_sensitivity_table(arms, design.options.include_length_sensitivity)
        if args.out != "-":
            _say(frame.to_string(index=False, na_rep="", float_format=lambda x: f"{x:.6g}"))
        _write(frame, args.out)
        return _flushed(args)
    started = time.perf_counter()
    if spec.compare_link is None:
        name = "+".join(link.section.kind for link in arm.links)
        results = {name: run_arm_study(arm, spec.motion, design.options, spec.control)}
    else:
        results = compare_link_sections(arm, spec.compare_link, spec.compare, spec.motion,
                                        design.options, spec.control)  # fmt: skip
    if args.command == "runs":
        _write(pd.concat([r.runs_dataframe(n) for n, r in results.items()], ignore_index=True),
               args.out or "-")  # fmt: skip
        return _flushed(args)
    table = arm_table(results)
    if args.out != "-":
        shown = cast(pd.DataFrame, table[["section", "n_runs", "mpd", "semi_major", "semi_minor",
                                          "axis_ratio", "area"]])  # fmt: skip
        _say(shown.rename(columns={"mpd": "MPD [m]", "semi_major": "a [m]", "semi_minor": "b [m]",
                                   "axis_ratio": "b/a", "area": "area [m²]"})
             .to_string(index=False, float_format=lambda x: f"{x:.4g}"))  # fmt: skip
        for name, r in results.items():
            if r.validity.warning:
                _say(f"warning: {name}: {r.validity.warning}")
        seconds = time.perf_counter() - started  # one batch: its results share its time
        runs = sum(len(r.levels) for r in results.values())
        _say(f"({runs} runs of a {arm.n}-link arm, {spec.control.kind}, in {seconds:.2f} s)")
        if len(results) > 1:  # sections compared on a link: the answer, as on the dashboard
            _say(f"verdict, link {spec.compare_link}: "
                 f"{verdict(candidates_of_arms(results)).text}")
    _write(table, args.out)
    return _flushed(args)


def _report_optimise(args: argparse.Namespace) -> int:
    """`crosslink optimise`: the best dimensions per family × case (or on a link of an arm)."""
    for flag, value in (
        ("--method", args.method),
        ("--sections", args.sections != list(PAPER_SECTIONS) or None),
        ("--dim", args.dim),
        ("--equal-area", args.equal_area),
    ):
        if value:  # fmt: skip
            raise InvalidParameterError(flag, getattr(args, flag[2:].replace("-", "_")),
                                        "left out with optimise (--family names the "
                                        "families)")  # fmt: skip
    area = _area(args.area)
    families = list(dict.fromkeys(args.family))
    bounds: dict[str, dict[str, tuple[float, float]]] = {f: {} for f in families}
    for item in args.bound:
        key, sep, pair = item.partition("=")
        family, dot, name = key.strip().partition(".")
        low, comma, high = pair.partition(",")
        try:
            if not (sep and comma and dot):
                raise ValueError
            values = (float(low), float(high))
        except ValueError:
            raise InvalidParameterError("--bound", item, "FAMILY.NAME=LOW,HIGH in metres, e.g. "
                                        "hollow_circle.t=0.002,0.01") from None  # fmt: skip
        if family not in bounds:
            raise InvalidParameterError("--bound", item, "for a family of --family: "
                                        + ", ".join(families))  # fmt: skip
        if name not in SECTION_TYPES[family].dimension_names():
            names = SECTION_TYPES[family].dimension_names()
            raise InvalidParameterError("--bound", item, f"a dimension of {family}: "
                                        + ", ".join(names))  # fmt: skip
        if name in bounds[family]:
            raise InvalidParameterError("--bound", item, f"one --bound per dimension ({key} is "
                                        "given twice)")  # fmt: skip
        bounds[family][name] = values
    constraints = {}
    for family in families:
        try:
            constraints[family] = DesignConstraints(area, args.max_mass, args.min_safety_factor,
                                                    args.min_frequency, bounds[family])  # fmt: skip
        except InvalidParameterError as err:
            flag = err.parameter.split(".")[0]
            flag = "--bound" if flag == "bounds" else "--" + flag.replace("_", "-")
            raise InvalidParameterError(flag, err.value, err.valid, err.hint) from None
    if args.objective != "miss":
        _refuse_unused(args, "epsilon", "samples", why="only the miss objective samples")
    options, cases, slot = _optimised_where(args)
    seed = 0 if args.seed is None else args.seed
    _named(normalise_seed, {"seed": "--seed"}, seed)
    rows, lines = [], []
    for case_name, case in cases.items():
        for family in families:
            flags = {
                "generations": "--generations",
                "population": "--population",
                "epsilon": "--epsilon",
                "samples": "--samples",
                "seed": "--seed",
                "scheduler": "--scheduler",
                "chunk": "--chunk",
                "objective": "--objective",
                "section": "--family",
            }
            bar = _bar(args, f"optimise {family}, case {case_name}")
            try:
                r = _named(optimise_section, flags, family, case, args.objective,
                           constraints[family], options, epsilon=args.epsilon,
                           samples=args.samples, seed=seed, generations=args.generations,
                           population=args.population, scheduler=args.scheduler,
                           chunk=args.chunk, slot=slot, progress=bar)  # fmt: skip
            finally:
                _ended(bar)
            rows.append({"case": case_name, **r.row()})
            lines.append(f"case {case_name}, {r.summary()}")
    frame = pd.DataFrame(rows)
    dims = [c for c in frame.columns if c.startswith("dim_")]
    frame = cast(pd.DataFrame, frame[[c for c in frame.columns if c not in dims] + dims])
    if args.out != "-":
        _say("\n".join(lines))
    _write(frame, args.out)
    return _flushed(args)


def _optimised_where(
    args: argparse.Namespace,
) -> tuple[StudyOptions, dict[str, Case | None], ArmSlot | None]:
    """The options, the cases and (for an ``[arm]`` design) the arm's link to design.

    From the options on the command line, or from ``--design``: a one-link file's cases and
    conventions, or an arm's motion (its case) with its ``compare_link`` (default link 1)
    taking each design, the other links as the file gives them.
    """
    if args.design is None:
        return _study_options(args), dict(_cases(args)), None
    _check_design_alone(args)
    design = load_design(args.design)
    if design.arm is None:
        return design.options, dict(design.cases), None
    spec = design.arm
    if isinstance(spec.arm, SectionArm):
        raise InvalidParameterError(
            "--design", args.design, "a planar arm's or a one-link design for "
            f"{args.command}: a spatial arm answers study, sobol and allocate so far")  # fmt: skip
    slot = ArmSlot(spec.arm, spec.compare_link or 1, spec.motion, spec.control)
    return design.options, {spec.motion.name or "move": None}, slot


def _named(fn: Any, flags: dict[str, str], *pos: Any, **kw: Any) -> Any:
    """``fn(*pos, **kw)``, its bad-argument errors named by their command-line flags."""
    try:
        return fn(*pos, **kw)
    except InvalidParameterError as err:
        if err.parameter in flags:
            raise InvalidParameterError(flags[err.parameter], err.value, err.valid,
                                        err.hint) from None  # fmt: skip
        raise


def _report_html(
    args: argparse.Namespace, sections: Mapping[str, Section], cases: Mapping[str, Case],
    options: StudyOptions,
) -> int:  # fmt: skip
    """`crosslink report`: the study as one self-contained HTML file."""
    from .report import study_report

    _refuse_report_options(args)
    how = "crosslink " + " ".join(map(shlex.quote, args.argv))
    bar = _bar(args, "report")
    try:
        text = _named(study_report, {"link": "--link"}, sections, cases, options,
                      link=args.link, how=how, progress=bar)  # fmt: skip
    finally:
        _ended(bar)
    out = "crosslink-report.html" if args.out is None else args.out
    _write_text(text, out, f"the report ({len(text) / 1e6:.1f} MB, opens offline)")
    return _flushed(args)


def _refuse_report_options(args: argparse.Namespace) -> None:
    """`report` reports the worst-case study: the other methods' options are refused."""
    for flag, value in (("--method", args.method or None), ("--seed", args.seed)):
        if value is not None:
            raise InvalidParameterError(flag, value, "left out with report (it reports the "
                                        "worst-case study)")  # fmt: skip
    _refuse_unused(args, "epsilon", "samples", why="it reports the worst-case study")


def _refuse_unused(args: argparse.Namespace, *dests: str, why: str) -> None:
    """Refuse common options this subcommand does not use (they would be ignored)."""
    defaults = _options_parser()
    for dest in dests:
        if getattr(args, dest) != defaults.get_default(dest):
            raise InvalidParameterError("--" + dest.replace("_", "-"), getattr(args, dest),
                                        f"left out with {args.command} ({why})")  # fmt: skip


def _area(value: str | None) -> float | None:
    """--area: the paper's by default, a number [m²], or 'free'."""
    if value is None:
        return PAPER_AREA
    if value == "free":
        return None
    try:
        area = float(value)
    except ValueError:
        raise InvalidParameterError("--area", value, "an area > 0 m² or 'free'") from None
    if not (math.isfinite(area) and area > 0):
        raise InvalidParameterError("--area", area, "a finite area > 0 m² or 'free'")
    return area


def _report_sweep(args: argparse.Namespace) -> int:
    """`crosslink sweep`: designs × cases × levels (or on a link of an arm), with the front."""
    for flag, value in (("--method", args.method),
                        ("--dim", args.dim), ("--equal-area", args.equal_area)):  # fmt: skip
        if value:
            raise InvalidParameterError(flag, value, "left out with sweep (--family names the "
                                        "families; --area the equal area)")  # fmt: skip
    if args.sections != list(PAPER_SECTIONS):
        raise InvalidParameterError("--sections", args.sections, "left out with sweep "
                                    "(--family names the families)")  # fmt: skip
    _refuse_unused(args, "epsilon", "samples", why="a sweep runs the worst-case study")
    seed = 0 if args.seed is None else args.seed
    if len(set(args.levels)) != len(args.levels):
        raise InvalidParameterError("--levels", args.levels, "distinct tolerance levels (a "
                                    "repeated one would sweep every design twice)")  # fmt: skip
    flags = {"designs": "--designs", "chunk": "--chunk", "levels": "--levels",
             "area": "--area", "scheduler": "--scheduler", "seed": "--seed",
             "section": "--family"}  # fmt: skip
    options, cases, slot = _optimised_where(args)
    try:
        result = sweep_designs(args.family, args.designs, None if slot else cases, args.levels,
                               options, area=_area(args.area), seed=seed, chunk=args.chunk,
                               scheduler=args.scheduler,
                               progress=None if args.quiet else print_progress,
                               slot=slot)  # fmt: skip
    except InvalidParameterError as err:
        end_progress()  # the error on a line of its own, not after the bar
        if err.parameter in flags:
            flag = flags[err.parameter]
            raise InvalidParameterError(flag, err.value, err.valid, err.hint) from None
        if err.parameter.startswith("band."):  # a band times a level left (-1, 1)
            raise InvalidParameterError("--levels", args.levels, "levels that keep every "
                                        f"band inside (-1, 1) ({err})") from None  # fmt: skip
        raise
    except (CrosslinkError, KeyboardInterrupt):
        end_progress()
        raise
    frame = result.frame
    if frame.empty:  # nothing to write or to put on a front: say why, as optimise does
        raise NoSolutionError(
            "no drawn design formed a section ("
            + ", ".join(f"{f}: {k} drawn" for f, k in result.skipped.items())
            + (f") at the area {_area(args.area):g} m²: choose an area the families can reach"
               ", or --area free" if _area(args.area) is not None else
               "): none of the drawn dimensions made a valid section") )  # fmt: skip
    frame.insert(4, "pareto", pareto_front(frame, args.pareto))
    if args.out != "-":
        skipped = ", ".join(f"{f}: {k}" for f, k in result.skipped.items() if k)
        _say(f"{len(frame):,} rows ({frame['family'].nunique()} families, "
             f"{frame.groupby('family')['design'].nunique().sum():,} designs) in "
             f"{result.chunks} chunks on {result.scheduler}, {result.seconds:.1f} s; "
             f"{int(np.count_nonzero(frame['pareto'].to_numpy())):,} on the Pareto front of "
             f"{', '.join(args.pareto)}"
             + (f"; drawn points that formed no design: {skipped}" if skipped else ""))  # fmt: skip
    _write(frame, args.out)
    return _flushed(args)


def _link_models(sections: Mapping[str, Section], cases: Mapping[str, Case],
                 options: StudyOptions) -> list[UncertainArm]:  # fmt: skip
    """The paper's arm of every section × case, case by case (as the study's rows)."""
    check_drawing(options, sections.values())  # each key names a parameter of some section
    return [UncertainArm.link(section, case, options, name, case_name)
            for case_name, case in cases.items() for name, section in sections.items()]  # fmt: skip


def _arm_models(design: Design) -> list[UncertainArm]:
    """An arm design's arm, or each compared section on its link in turn (``[arm]``)."""
    spec = design.arm
    assert spec is not None  # an [arm] design
    move = spec.motion.name or "move"

    def model(arm: PlanarArm | SectionArm, name: str = "", link: int = 1
              ) -> UncertainArm:  # fmt: skip
        if isinstance(arm, SectionArm):
            return UncertainArm.spatial(arm, spec.motion, design.options, spec.control, name,
                                        move, link)  # fmt: skip
        return UncertainArm.planar(arm, spec.motion, design.options, spec.control, name, move,
                                   link)  # fmt: skip

    if spec.compare_link is None:
        return [model(spec.arm)]
    link = spec.compare_link
    arms = compared_arms(spec.arm, link, spec.compare)
    return [model(arm, name, link) for name, arm in arms.items()]


def _allocation_weights(items: Sequence[str], models: Sequence[UncertainArm]
                        ) -> dict[str, dict[str, float]]:  # fmt: skip
    """Each arm's cost weights from ``--weight [SECTION.]PARAMETER=C`` items.

    A plain PARAMETER=C weighs that parameter in every arm that has it (and must name a
    parameter of at least one); SECTION.PARAMETER=C in that arm only (SECTION is the name
    the tables give it; an arm's parameters have dots of their own, ``link1.t``). Later
    items win.
    """
    names = {arm.name: set(arm.names) for arm in models}
    by_length = sorted(names, key=len, reverse=True)
    out: dict[str, dict[str, float]] = {name: {} for name in names}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        try:
            if not sep:
                raise ValueError
            weight = float(value)
        except ValueError:
            raise InvalidParameterError(
                "--weight", item, "[SECTION.]PARAMETER=C, e.g. torque_error=4 or hollow_circle.t=2"
            ) from None
        if not (math.isfinite(weight) and 0 < weight <= MAX_WEIGHT):
            raise InvalidParameterError("--weight", item, "a weight C that is a number > 0 "
                                        f"and <= {MAX_WEIGHT:g}")  # fmt: skip
        prefixed = [n for n in by_length if key.startswith(n + ".")]
        section = next((n for n in prefixed if key[len(n) + 1:] in names[n]), None)
        if section is None and not any(key in names[n] for n in names) and prefixed:
            section = prefixed[0]  # SECTION.PARAMETER, of a parameter that section lacks
        parameter = key if section is None else key[len(section) + 1:]
        targets = [section] if section is not None else [n for n in names if parameter in names[n]]
        if section is not None and parameter not in names[section]:
            raise InvalidParameterError("--weight", item, f"a weight of a parameter of {section}: "
                                        + ", ".join(sorted(names[section])))  # fmt: skip
        if not targets:
            head = key.partition(".")[0]
            if "." in key and not any(p.startswith(head + ".") for n in names for p in names[n]):
                raise InvalidParameterError("--weight", item, "SECTION.PARAMETER=C with one of "
                                            "the sections " + ", ".join(names))  # fmt: skip
            known = sorted(set().union(*names.values()))
            raise InvalidParameterError("--weight", item, "a weight of a parameter of "
                                        "a section: " + ", ".join(known))  # fmt: skip
        for target in targets:
            out[target][parameter] = weight
    return out


def _report_allocate(args: argparse.Namespace, models: Sequence[UncertainArm],
                     designed: CostModel | None = None) -> int:  # fmt: skip
    """`crosslink allocate`: the widest tolerances of every arm (section × case, or an arm);
    ``designed``: the design file's cost model.
    """  # noqa: D205
    if args.method:
        raise InvalidParameterError("--method", args.method, "used with `study` only")
    if (args.epsilon is None) == (args.max_mpd is None):
        raise InvalidParameterError("--epsilon", args.epsilon, "an accuracy radius > 0 m for "
                                    "allocate, or --max-mpd M instead (one of the "
                                    "two)")  # fmt: skip
    if args.max_mpd is not None:
        defaults = build_parser().parse_args(["allocate", "--max-mpd", "1"])
        for dest, flag in (("target", "--target"), ("confirm_samples", "--confirm-samples"),
                           ("seed", "--seed"), ("grades", "--grades")):  # fmt: skip
            if getattr(args, dest) != getattr(defaults, dest):
                raise InvalidParameterError(flag, getattr(args, dest), "left out with --max-mpd "
                                            "(the MPD is computed, not sampled)")  # fmt: skip
    _refuse_unused(args, "samples", why="--confirm-samples sets the confirming Monte Carlo")
    cost = _cost_model(args, designed)
    if cost.grades and args.max_mpd is not None:
        raise InvalidParameterError("--grade-costs", args.grade_costs or "[cost.grades]",
                                    "left out with --max-mpd (an MPD requirement has no "
                                    "grade search)")  # fmt: skip
    if cost.grades and not args.grades:
        raise InvalidParameterError("--grade-costs", args.grade_costs or "[cost.grades]",
                                    "used with --grades (a cost per grade prices the grade "
                                    "search)")  # fmt: skip
    weights = _allocation_weights(args.weight, models)
    seed = 0 if args.seed is None else args.seed
    normalise_seed(seed)
    flags = {"epsilon": "--epsilon", "target": "--target", "min_tolerance": "--min-tol",
             "max_tolerance": "--max-tol", "samples": "--confirm-samples",
             "max_mpd": "--max-mpd"}  # fmt: skip
    frames, lines = [], []
    for arm in models:
        bar = _bar(args, f"allocate {arm.name}, case {arm.case_name}")
        try:
            a: Any
            mine = weights[arm.name]
            if args.max_mpd is not None:
                a = allocate_mpd(arm, args.max_mpd, weights=mine, min_tolerance=args.min_tol,
                                 max_tolerance=args.max_tol, progress=bar, cost=cost)  # fmt: skip
            else:
                a = allocate(arm, args.epsilon, args.target, weights=mine,
                             min_tolerance=args.min_tol, max_tolerance=args.max_tol,
                             samples=args.confirm_samples,
                             seed=_row_seed(seed, arm.name, arm.case_name, "allocate"),
                             grades=args.grades, progress=bar, cost=cost)
        except InvalidParameterError as err:
            head, _, key = err.parameter.partition(".")
            if head == "weights":
                item = next(
                    (
                        i
                        for i in reversed(args.weight)
                        if i.partition("=")[0].strip().endswith(key)
                    ),
                    f"{key}={err.value}",
                )  # as the user wrote it
                raise InvalidParameterError("--weight", item, err.valid,
                                            err.hint) from None  # fmt: skip
            if head in flags:
                raise InvalidParameterError(flags[head], err.value, err.valid,
                                            err.hint) from None  # fmt: skip
            raise
        finally:
            _ended(bar)  # an error, or the summary, on a line of its own
        frames.append(a.frame())
        lines.append(a.summary())
    frame = pd.concat(frames, ignore_index=True)
    if args.out != "-":
        _say("\n".join(lines))
    _write(frame, args.out)
    return _flushed(args)


#: Largest --grade-costs file read [bytes]: ten grades need a few hundred.
MAX_GRADE_COSTS_BYTES = 65_536
#: A cost as a person writes it: 5, 2.5, 1e3 (not 1_000, nan or inf).
_PLAIN_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]{1,3})?")


def _read_grade_costs(path: str) -> dict[str, float]:
    """A --grade-costs CSV (header ``grade,cost``; a row per grade, ``IT7,5``) → a table."""
    import csv
    import io

    valid = ("a CSV file of a cost per ISO 286-1 grade: the header grade,cost, then a row "
             "per grade such as IT7,5")  # fmt: skip

    def bad(why: str) -> InvalidParameterError:
        return InvalidParameterError("--grade-costs", path, valid, why)

    if not os.path.isfile(path):  # before opening: a FIFO would block, a device never end
        raise bad("It is not a file (or does not exist).")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_GRADE_COSTS_BYTES + 1)
    except OSError as err:
        raise bad(f"It cannot be read ({err.strerror}).") from None
    if len(data) > MAX_GRADE_COSTS_BYTES:
        raise bad(f"It is larger than {MAX_GRADE_COSTS_BYTES:,} bytes.")
    try:
        rows = list(csv.reader(io.StringIO(data.decode("utf-8-sig"))))
    except (UnicodeDecodeError, csv.Error):
        raise bad("It is not UTF-8 CSV text.") from None
    numbered = [(k, r) for k, r in enumerate(rows, start=1) if any(c.strip() for c in r)]
    if not numbered or [c.strip().lower() for c in numbered[0][1]] != ["grade", "cost"]:
        raise bad("Its first line must be grade,cost.")
    out: dict[str, float] = {}
    for number, row in numbered[1:]:
        try:
            grade, value = (c.strip() for c in row)
            if not _PLAIN_NUMBER.fullmatch(value):
                raise ValueError(value)
            cost = float(value)
        except ValueError:
            raise bad(f"Line {number} is {','.join(row)!r}.") from None
        if grade in out:
            raise bad(f"Line {number} gives {grade} a second time.")
        out[grade] = cost
    return out


def _cost_model(args: argparse.Namespace, designed: CostModel | None) -> CostModel:
    """The cost model from --cost, --cost-rate and --grade-costs, or the design file's."""
    given = [flag for flag, value, default in (
        ("--cost", args.cost, "reciprocal"), ("--cost-rate", args.cost_rate, 1.0),
        ("--grade-costs", args.grade_costs, None)) if value != default]  # fmt: skip
    if designed is not None:
        if given:
            raise InvalidParameterError(given[0], getattr(args, given[0][2:].replace("-", "_")),
                                        "left out with a design file's [cost] table (it "
                                        "states the cost model)")  # fmt: skip
        return designed
    table = None if args.grade_costs is None else _read_grade_costs(args.grade_costs)
    try:
        return CostModel(args.cost, args.cost_rate, table)
    except InvalidParameterError as err:
        flag = {"cost.model": "--cost", "cost.rate": "--cost-rate"}.get(err.parameter)
        if flag is None:  # a grade or its cost, as the file writes it
            where = f"{err.parameter} = {err.value!r} in it."
            raise InvalidParameterError("--grade-costs", args.grade_costs, err.valid,
                                        where) from None  # fmt: skip
        raise InvalidParameterError(flag, err.value, err.valid, err.hint) from None


def _link_verdicts(sections: Mapping[str, Section], cases: Mapping[str, Case],
                   options: StudyOptions) -> dict[str, Verdict]:  # fmt: skip
    """The verdict of every case of the paper's arm (:mod:`crosslink.verdict`)."""
    result = run_study(sections, cases, options)
    return {case: verdict(candidates_of_study([r for r in result.results
                                               if r.case_name == case]))
            for case in cases}  # fmt: skip


def _answered(models: Sequence[UncertainArm], verdicts: Mapping[str, Verdict]
              ) -> list[tuple[UncertainArm, str]]:  # fmt: skip
    """The arm to answer for in each case, and why: the verdict's choice; where none
    stands out, the least MPD among those it does not separate; a lone arm as it is.
    """  # noqa: D205
    out = []
    for case in dict.fromkeys(m.case_name for m in models):
        arms = [m for m in models if m.case_name == case]
        found = verdicts.get(case)
        if found is None or len(arms) == 1:
            out.append((arms[0], "" if found is None else found.text))
            continue
        name = found.chosen or (found.tied[0] if found.tied else None)
        why = found.text
        if found.chosen is None:
            pick = next((m for m in arms if m.name == name), None)
            if pick is None:  # none qualifies: answer for the first, and say so
                pick = arms[0]
            why += (f" The answer below is for {pick.name.replace('_', ' ')}"
                    + (", the least MPD." if pick.name == name else "."))  # fmt: skip
            out.append((pick, why))
            continue
        out.append((next(m for m in arms if m.name == name), why))
    return out


def _report_answer(args: argparse.Namespace, models: Sequence[UncertainArm],
                   verdicts_of: Callable[[], Mapping[str, Verdict]],
                   designed: CostModel | None = None) -> int:  # fmt: skip
    """`crosslink answer`: the verdict, the ranking and the allowance, case by case (the
    verdicts are computed once the arguments have been checked).
    """  # noqa: D205
    if args.method:
        raise InvalidParameterError("--method", args.method, "used with `study` only")
    if args.epsilon is None:
        raise InvalidParameterError("--epsilon", None, "an accuracy radius > 0 m for answer")
    try:
        check_base_samples(args.samples)
    except InvalidParameterError as err:
        raise InvalidParameterError("--samples", args.samples, err.valid, err.hint) from None
    cost = _cost_model(args, designed)
    weights = _allocation_weights(args.weight, models)
    seed = 0 if args.seed is None else args.seed
    normalise_seed(seed)
    flags = {"epsilon": "--epsilon", "target": "--target", "min_tolerance": "--min-tol",
             "max_tolerance": "--max-tol", "samples": "--confirm-samples"}  # fmt: skip
    for arm in models:  # the allocation's own checks, before the study and its minute
        try:
            check_allocation(arm, args.epsilon, args.target, min_tolerance=args.min_tol,
                             max_tolerance=args.max_tol, samples=args.confirm_samples)
        except InvalidParameterError as err:
            raise InvalidParameterError(flags.get(err.parameter, err.parameter), err.value,
                                        err.valid, err.hint) from None  # fmt: skip
    frames, lines = [], []
    for arm, why in _answered(models, verdicts_of()):
        bar = _bar(args, f"answer {arm.name}, case {arm.case_name}")
        try:
            found = answer(arm, args.epsilon, args.target, samples=args.samples,
                           confirm_samples=args.confirm_samples, weights=weights[arm.name],
                           min_tolerance=args.min_tol, max_tolerance=args.max_tol,
                           seed=_row_seed(seed, arm.name, arm.case_name, "answer"),
                           progress=bar, cost=cost)  # fmt: skip
        except InvalidParameterError as err:
            head = err.parameter.partition(".")[0]
            if head in flags:
                raise InvalidParameterError(flags[head], err.value, err.valid,
                                            err.hint) from None  # fmt: skip
            raise
        finally:
            _ended(bar)
        frames.append(found.frame())
        if why:
            lines.append(f"Case {arm.case_name}: {why}")
        lines.append(found.summary())
        table = found.table()
        lines.append(table.to_string(index=False, na_rep="", float_format=lambda x: f"{x:.4g}"))
        lines.append("")
    frame = pd.concat(frames, ignore_index=True)
    if args.out != "-":
        _say("\n".join(lines).rstrip())
    _write(frame, args.out)
    return _flushed(args)


def _report_sobol(args: argparse.Namespace, models: Sequence[UncertainArm]) -> int:
    """`crosslink sobol`: Sobol' indices (or Morris screening) of every arm."""
    _named(normalise_seed, {"seed": "--seed"}, args.seed)  # validate it once
    _refuse_unused(args, "epsilon", why="the indices are of the error itself, not of a "
                   "probability")  # fmt: skip
    if args.morris is not None and args.samples != _options_parser().get_default("samples"):
        raise InvalidParameterError("--samples", args.samples, "left out with --morris",
                                    "R trajectories set the runs of a screening.")  # fmt: skip
    for flag, value, check in (("--samples", args.samples, check_base_samples),
                               ("--morris", args.morris, check_trajectories)):  # fmt: skip
        if value is not None and not (flag == "--samples" and args.morris is not None):
            try:
                check(value)
            except InvalidParameterError as err:
                raise InvalidParameterError(flag, value, err.valid, err.hint) from None
    frames, lines = [], []
    if args.morris is not None and args.scheduler != "serial":
        raise InvalidParameterError("--scheduler", args.scheduler, "left out with --morris "
                                    "(a screening is one small batch)")  # fmt: skip
    if args.morris is not None and args.control != "tangent":
        raise InvalidParameterError("--control", args.control, "left out with --morris "
                                    "(a screening has no control variate)")  # fmt: skip
    if args.control_samples is not None:
        if args.morris is not None or args.control == "none":
            why = "--morris" if args.morris is not None else "--control none"
            raise InvalidParameterError("--control-samples", args.control_samples,
                                        f"left out with {why}")  # fmt: skip
        try:
            check_control_samples(args.control_samples, check_base_samples(args.samples))
        except InvalidParameterError as err:
            raise InvalidParameterError("--control-samples", args.control_samples,
                                        err.valid, err.hint) from None  # fmt: skip
    with _named_scheduler(args.scheduler) as client:
        for arm in models:
            name, case_name = arm.name, arm.case_name
            rng = _row_seed(args.seed, name, case_name, "sobol")
            if args.morris is not None:
                screened = morris(arm, args.morris, rng)
                frame = pd.concat([m.frame() for m in screened.values()], ignore_index=True)
                frame.insert(0, "case", case_name)
                frame.insert(0, "section", name)
                frames.append(frame)
                lines += [f"{name}, case {case_name}, {out}: by μ* "
                          + " > ".join(m.order) for out, m in screened.items()]  # fmt: skip
                continue
            bar = _bar(args, f"sobol {name}, case {case_name}")
            try:
                study = sobol(arm, args.samples, rng, progress=bar, scheduler=client,
                              control=args.control,
                              control_samples=args.control_samples)  # fmt: skip
            finally:
                _ended(bar)
            frames.append(study.frame())
            lines.append(f"{name}, case {case_name} ({study.runs:,} runs in "
                         f"{study.seconds:.2f} s):")  # fmt: skip
            lines += ["  " + s.summary() for s in study.indices.values()]
    frame = pd.concat(frames, ignore_index=True)
    if args.out != "-":
        _say("\n".join(lines))
    _write(frame, args.out)
    return _flushed(args)


@contextlib.contextmanager
def _named_scheduler(scheduler: str) -> Iterator[Any]:
    """:func:`crosslink.tasks.connected`, its errors named by the --scheduler flag."""
    try:
        with connected(scheduler) as client:
            yield client
    except InvalidParameterError as err:
        if err.parameter == "scheduler":
            raise InvalidParameterError("--scheduler", err.value, err.valid, err.hint) from None
        raise


def _flushed(args: argparse.Namespace) -> int:
    """0, once what is still buffered is written (it fails here, not at shutdown)."""
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        return 1
    except OSError as err:
        _complain(f"crosslink {args.command}: error: cannot write to standard output "
                  f"({err.strerror})")  # fmt: skip
        _silence_stdout()
        return 1
    return 0


def _silence_stdout() -> None:
    """Point standard output at /dev/null, so the interpreter's last flush cannot fail."""
    with contextlib.suppress(OSError, AttributeError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
