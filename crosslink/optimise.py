"""Design optimisation: the best dimensions of one section family, under constraints.

The designer's second question (issue 14): which dimensions of, say, an I-beam or a hollow
trapezoid minimise the miss, the deflection or the mass, at the paper's common area or
under a mass budget, while the link stays strong and stiff enough.

Method
------
SciPy's ``differential_evolution`` (a global, derivative-free search; R. Storn and
K. Price, J. Global Optim. 11 (1997) 341–359) over the family's dimensions, each within
its bounds, with the constraints as ``NonlinearConstraint`` (Lampinen's rule: a feasible
design beats an infeasible one, and of two infeasible ones the less violating wins). The
population is evaluated in one batched call per generation (``vectorized``), so an MPD
objective integrates every member's 2^n worst-case runs together. At **equal area** the
family's :attr:`~crosslink.sections.Section.equal_area_dimension` (a wall, a web, a side) is
solved from the others, as the paper's Step 3 does, so the area holds exactly and the
search runs over one dimension fewer. No gradient polish: the worst-case MPD and a
sampled miss probability are not smooth enough for one, and a dimension that no longer
forms its shape (a trapezoid's short side above its long one) makes the design infeasible,
not an error.

Objectives (:data:`OBJECTIVES`, all minimised, SI):

- ``mpd``: the worst-case study's MPD in the case [m];
- ``area`` [m²] (not with an equal-area constraint);
- ``deflection``: the static tip deflection at the worst pose (arm horizontal) [m];
- ``mass``: ρ A l [kg];
- ``miss``: 1 − P(‖e‖ ≤ ε), from a fixed scrambled Sobol' sample of the tolerances (the
  same points for every design, so the search compares designs, not samples) [–].

Any arm: with an :class:`ArmSlot` (a planar arm of one to three links, which link takes the
design, its motion and control: open loop or PD), each design goes on that link, the others
fixed, and the measures are the arm's: the MPD and miss of its tip, the **arm tip's static
deflection at the final pose** (every link's bending, :mod:`crosslink.linkbeams`), and the
mass, safety factor and first frequency of the designed link (the others' are fixed).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from typing import Any, cast

import numpy as np
import pandas as pd

from .beam import beam_measures
from .case import Case
from .control import Control, JointMotion
from .errors import (
    CrosslinkError,
    InvalidParameterError,
    NoSolutionError,
    check_choice,
    check_number,
    check_progress,
)
from .linkbeams import arm_beam_measures
from .planar import PlanarArm
from .presets import PAPER_AREA, PAPER_SECTIONS, example_section
from .propagation import probability_within, propagate
from .sections import SECTION_TYPES, Polygon, Section, solve_equal_area
from .sections.base import MAX_DIMENSION, MIN_DIMENSION
from .study import StudyOptions, options_from, resolve_cases, run_study
from .tasks import connected, one_blas_thread, run_tasks

__all__ = [
    "BOUND_FACTORS",
    "MEASURES",
    "OBJECTIVES",
    "OBJECTIVE_UNITS",
    "ArmSlot",
    "DesignConstraints",
    "OptimumResult",
    "check_slot",
    "evaluate_designs",
    "optimise_section",
]

#: What can be minimised.
OBJECTIVES = ("mpd", "area", "deflection", "mass", "miss")
#: Each objective's unit, as its value is given (SI; the miss is a probability).
OBJECTIVE_UNITS = {"mpd": "m", "area": "m²", "deflection": "m", "mass": "kg", "miss": "–"}
#: Every measure reported per design (the objectives and the constrained ones).
MEASURES = ("mpd", "area", "deflection", "mass", "miss", "safety_factor", "first_frequency")
#: Default bounds of each dimension: these factors times the family's example size.
BOUND_FACTORS = (0.5, 2.0)
#: A constraint or bound counts as active within this fraction of its limit.
ACTIVE_WITHIN = 1e-2
#: The paper's six count as equal-area within this fraction (its Table 2 rounds their sizes
#: to the millimetre; the trapezoids are 0.09–0.10 % below π·0.02²).
PAPER_AREA_TOLERANCE = 2e-3


@dataclasses.dataclass(frozen=True)
class DesignConstraints:
    """What a design must satisfy. Every limit is optional.

    Parameters
    ----------
    area : float or None
        Equal area [m²]: every design has exactly this area (default the paper's π·0.02²);
        None leaves the area free.
    max_mass : float or None
        The link's mass ρ A l at most this [kg].
    min_safety_factor : float or None
        Yield strength / peak root stress over the motion at least this [–].
    min_frequency : float or None
        First bending frequency with the payload at least this [Hz].
    bounds : mapping of str to (float, float)
        Per dimension, its lowest and highest value [m]; a dimension left out keeps
        :data:`BOUND_FACTORS` times the family's example size.
    """

    area: float | None = PAPER_AREA
    max_mass: float | None = None
    min_safety_factor: float | None = None
    min_frequency: float | None = None
    bounds: Mapping[str, tuple[float, float]] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        for name, unit in (("area", "m²"), ("max_mass", "kg"), ("min_safety_factor", "–"),
                           ("min_frequency", "Hz")):  # fmt: skip
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check_number(name, value, low=0.0, unit=unit))
        if not isinstance(self.bounds, Mapping):
            raise InvalidParameterError("bounds", self.bounds, "a mapping {dimension: (low, high)}")
        checked = {}
        for dim, pair in self.bounds.items():
            try:
                lo, hi = (float(v) for v in pair)
            except (TypeError, ValueError):
                raise InvalidParameterError(
                    f"bounds.{dim}", pair, "two numbers (low, high) [m]"
                ) from None
            lo = check_number(f"bounds.{dim}", lo, low=MIN_DIMENSION, low_open=False,
                              high=MAX_DIMENSION, unit="m")  # fmt: skip
            hi = check_number(f"bounds.{dim}", hi, low=lo, high=MAX_DIMENSION, unit="m")
            checked[str(dim)] = (lo, hi)
        object.__setattr__(self, "bounds", checked)

    def limits(self) -> dict[str, float]:
        """The set inequality limits, by the measure they bound."""
        out = {"mass": self.max_mass, "safety_factor": self.min_safety_factor,
               "first_frequency": self.min_frequency}  # fmt: skip
        return {k: v for k, v in out.items() if v is not None}


@dataclasses.dataclass(frozen=True, eq=False)
class OptimumResult:
    """The best design found, how it compares, and what limits it.

    Attributes
    ----------
    family, objective : str
    section : Section
        The optimum, with every dimension [m].
    value : float
        Its objective [unit of the objective].
    measures : dict
        Every one of :data:`MEASURES` at the optimum (``miss`` and ``mpd`` only where
        they were computed) [SI].
    active : tuple of str
        Constraints and bounds within :data:`ACTIVE_WITHIN` of their limit
        (``"mass"``, ``"safety_factor"``, ``"first_frequency"``, ``"h >= low"``, ...).
    paper : pandas.DataFrame
        The paper's six sections on the same objective and constraints: ``section,
        value, feasible`` and the measures.
    paper_best : str or None
        The best feasible of the six (None if none is feasible).
    improvement : float or None
        (paper best − optimum) / paper best [–]: how much the optimum beats it.
    evaluations : int
        Distinct designs evaluated (every member of every generation, repeats once).
    seconds : float
    message : str
        The optimiser's own word on how it stopped.
    """

    family: str
    objective: str
    section: Section
    value: float
    measures: dict[str, float]
    active: tuple[str, ...]
    paper: pd.DataFrame
    paper_best: str | None
    improvement: float | None
    evaluations: int
    seconds: float
    message: str

    def summary(self) -> str:
        """A paragraph: the optimum, its active constraints, and the paper's best."""
        dims = ", ".join(f"{n} = {v * 1e3:.3f} mm" for n, v in self.section.dimensions.items())
        unit = OBJECTIVE_UNITS[self.objective]
        text = (f"{self.section.label}: {dims}; {self.objective} = {self.value:.6g} {unit} "
                f"({self.evaluations:,} designs in {self.seconds:.1f} s).")  # fmt: skip
        text += (" Active: " + ", ".join(self.active) + "." if self.active
                 else " No constraint or bound is active.")  # fmt: skip
        if self.paper_best is None:
            text += " None of the paper's six meets the constraints."
        else:
            best = float(self.paper.set_index("section").loc[self.paper_best, "value"])
            assert self.improvement is not None
            if self.improvement >= 0:
                text += (f" The paper's best, {self.paper_best}, has {best:.6g} {unit}: the "
                         f"optimum is {self.improvement:.1%} lower.")  # fmt: skip
            else:
                text += (f" The paper's best, {self.paper_best}, has {best:.6g} {unit}: this "
                         f"family stays {-self.improvement:.1%} above it within its "
                         "bounds.")  # fmt: skip
        return text

    def row(self) -> dict[str, Any]:
        """One CSV row: family, objective, value, dimensions, measures, active, paper's."""
        out: dict[str, Any] = {"family": self.family, "objective": self.objective,
                               "value": self.value}  # fmt: skip
        out.update({f"dim_{n}": v for n, v in self.section.dimensions.items()})
        out.update(self.measures)
        if "area" in self.measures:  # "area" kept as it was: the section's
            out["section_area"] = self.measures["area"]
        out.update(active=";".join(self.active), paper_best=self.paper_best,
                   improvement=self.improvement, evaluations=self.evaluations,
                   seconds=self.seconds)  # fmt: skip
        return out


@dataclasses.dataclass(frozen=True)
class ArmSlot:
    """A link of an arm whose section is chosen: the arm, the link, its motion and control.

    Attributes
    ----------
    arm : PlanarArm
        The arm; ``link`` takes each design in turn, the other links as they are.
    link : int
        Which link (1-based).
    motion : JointMotion
        The arm's motion (its targets and motion time: the arm's "case").
    control : Control
        Open loop (the paper's) or joint PD.
    """

    arm: PlanarArm
    link: int
    motion: JointMotion
    control: Control = dataclasses.field(default_factory=Control)

    def __post_init__(self) -> None:
        from .model import check_planar

        check_planar(self.arm, self.motion, None, self.control)
        whole = isinstance(self.link, int) and not isinstance(self.link, bool)
        if not whole or not 1 <= self.link <= self.arm.n:
            raise InvalidParameterError("link", self.link, f"a link of the arm, 1 to {self.arm.n}")


def check_slot(slot: object, what: str, cases: object) -> None:
    """Refuse a slot that is not an :class:`ArmSlot`, or one given beside cases ``what``.

    Raises
    ------
    InvalidParameterError
        Naming ``slot``, or ``what`` (its motion is the arm's case).
    """
    if not isinstance(slot, ArmSlot):
        raise InvalidParameterError("slot", slot, "an ArmSlot (crosslink.optimise)")
    if cases is not None:
        raise InvalidParameterError(what, cases, "None with a slot (its motion is the arm's "
                                    "case)")  # fmt: skip


# -- evaluating designs ------------------------------------------------------------------------
def _evaluate_on_arm(
    sections: Mapping[str, Section], slot: ArmSlot, opts: StudyOptions, mpd: bool,
    epsilon: float | None, samples: int, seed: int,
) -> pd.DataFrame:  # fmt: skip
    """:func:`evaluate_designs` of designs on a link of an arm (:class:`ArmSlot`)."""
    from .multilink import compare_link_sections, compared_arms, propagate_arm

    rows = []
    arms = compared_arms(slot.arm, slot.link, dict(sections))
    for name, arm in arms.items():
        beams = arm_beam_measures(arm, slot.motion)
        own = beams.links[slot.link - 1]
        rows.append({"section": name, "area": sections[name].area,
                     "deflection": beams.static_deflection, "mass": own.mass,
                     "safety_factor": own.safety_factor,
                     "first_frequency": own.first_frequency})  # fmt: skip
    frame = pd.DataFrame(rows)
    if mpd and len(sections):
        results = compare_link_sections(slot.arm, slot.link, dict(sections), slot.motion, opts,
                                        slot.control)  # fmt: skip
        frame["mpd"] = [results[name].measures.mpd for name in arms]
    if epsilon is not None:
        misses = []
        for arm in arms.values():
            r = propagate_arm(arm, slot.motion, "sobol", samples, seed, opts, slot.control)
            assert r.points is not None
            misses.append(1.0 - probability_within(r.points, r.measures.target, epsilon)[0])
        frame["miss"] = misses
    return frame


def evaluate_designs(
    sections: Mapping[str, Section],
    case: Case | None,
    options: StudyOptions | None = None,
    *,
    mpd: bool = True,
    epsilon: float | None = None,
    samples: int = 1024,
    seed: int = 0,
    slot: ArmSlot | None = None,
) -> pd.DataFrame:
    """Every one of :data:`MEASURES` for each section in one case, batched.

    ``mpd`` runs the worst-case study (all sections' runs in one integration); ``epsilon``
    [m], if given, adds ``miss`` = 1 − P(‖e‖ ≤ ε) from ``samples`` scrambled Sobol'
    points of the tolerances drawn with ``seed`` (the same draw for every section). With
    ``slot``, each section goes on that link of that arm (``case`` is then not used: the
    slot's motion is the arm's case; the module docstring gives the measures).
    """
    opts = options_from(options, {})
    if slot is not None:
        return _evaluate_on_arm(sections, slot, opts, mpd, epsilon, samples, seed)
    if not isinstance(case, Case):
        raise InvalidParameterError("case", case, "a Case (or a slot, whose motion is its case)")
    rows = []
    for name, sec in sections.items():
        beam = beam_measures(sec, case, opts.link_length, opts.material, opts.density,
                             opts.in_plane_axis)  # fmt: skip
        rows.append({"section": name, "area": sec.area, "deflection":
                     beam.worst_static_deflection, "mass": beam.mass,
                     "safety_factor": beam.safety_factor,
                     "first_frequency": beam.first_frequency})  # fmt: skip
    frame = pd.DataFrame(rows)
    if mpd and len(sections):
        study = run_study(dict(sections), {"case": case}, opts)
        frame["mpd"] = [r.measures.mpd for r in study.results]
    if epsilon is not None:
        misses = []
        for name, sec in sections.items():
            r = propagate(sec, case, "sobol", samples, seed, opts, name=name)
            assert r.points is not None
            misses.append(1.0 - probability_within(r.points, r.measures.target, epsilon)[0])
        frame["miss"] = misses
    return frame


def _evaluate(
    sections: Mapping[str, Section], case: Case | None, options: StudyOptions, mpd: bool,
    epsilon: float | None, samples: int, seed: int, slot: ArmSlot | None = None,
) -> pd.DataFrame:  # fmt: skip
    """:func:`evaluate_designs` with positional arguments: one task of an optimisation."""
    return evaluate_designs(sections, case, options, mpd=mpd, epsilon=epsilon,
                            samples=samples, seed=seed, slot=slot)  # fmt: skip


class Designs:
    """The search space of one family: vector → section (or None when it is no shape)."""

    def __init__(self, family: str, constraints: DesignConstraints, objective: str) -> None:
        cls = SECTION_TYPES[family]
        self.family, self.cls = family, cls
        self.start = example_section(family)
        names = cls.dimension_names()
        for dim in constraints.bounds:
            if dim not in names:
                raise InvalidParameterError(f"bounds.{dim}", constraints.bounds[dim],
                                            f"a dimension of {family}: "
                                            + ", ".join(names))  # fmt: skip
        lo, hi = BOUND_FACTORS
        self.bounds = {n: constraints.bounds.get(n, (max(MIN_DIMENSION, lo * v),
                                                     min(MAX_DIMENSION, hi * v)))
                       for n, v in self.start.dimensions.items()}  # fmt: skip
        self.area = constraints.area
        self.solved = cls.equal_area_dimension if self.area is not None else None
        self.free = tuple(n for n in names if n != self.solved)
        if not self.free:
            raise InvalidParameterError(
                "section", family, "a family with a dimension to choose besides the one "
                "that keeps the equal area", f"{family} has only {self.solved}: at a given "
                "area it has a single design.")  # fmt: skip

    def section(self, x: np.ndarray) -> Section | None:
        dims = dict(zip(self.free, (float(v) for v in x), strict=True))
        try:
            if self.solved is None:
                return self.cls(**dims)
            guess = self.start.dimensions[self.solved]
            sec = self.cls(**dims, **{self.solved: guess}) if _valid(self.cls, dims, self.solved,
                                                                     guess) else None  # fmt: skip
            if sec is None:
                sec = _any_valid(self.cls, dims, self.solved, self.bounds[self.solved])
                if sec is None:
                    return None
            assert self.area is not None
            return solve_equal_area(sec, self.area, self.solved)
        except CrosslinkError:
            return None

    def out_of_bounds(self, sec: Section) -> float:
        """How far the solved dimension lies outside its bounds, relative (0 inside)."""
        if self.solved is None:
            return 0.0
        v = sec.dimensions[self.solved]
        lo, hi = self.bounds[self.solved]
        return max(0.0, (lo - v) / lo, (v - hi) / hi)


def _valid(cls: type[Section], dims: dict[str, float], name: str, value: float) -> bool:
    try:
        cls(**dims, **{name: value})
    except CrosslinkError:
        return False
    return True


def _any_valid(
    cls: type[Section], dims: dict[str, float], name: str, bounds: tuple[float, float]
) -> Section | None:
    """A valid section with ``name`` somewhere in its bounds (the solver's starting point)."""
    for value in np.geomspace(*bounds, 24):
        if _valid(cls, dims, name, float(value)):
            return cls(**dims, **{name: float(value)})
    return None


# -- the optimiser -----------------------------------------------------------------------------
def optimise_section(
    family: str,
    case: Case | int | None,
    objective: str = "mpd",
    constraints: DesignConstraints | None = None,
    options: StudyOptions | None = None,
    *,
    epsilon: float | None = None,
    samples: int = 1024,
    seed: int = 0,
    generations: int = 40,
    population: int = 12,
    progress: Callable[[int, int], None] | None = None,
    scheduler: Any = "serial",
    chunk: int | None = None,
    slot: ArmSlot | None = None,
) -> OptimumResult:
    """Minimise ``objective`` over the dimensions of ``family`` in ``case``.

    Parameters
    ----------
    family : str
        A family of :data:`crosslink.SECTION_TYPES` (not ``polygon``: its vertices are not
        dimensions).
    case : Case or int
        The case, or a paper case by its number (1 to 4).
    objective : str
        One of :data:`OBJECTIVES`.
    constraints : DesignConstraints, optional
        Default: the paper's equal area, no other limit, default bounds.
    options : StudyOptions, optional
        Conventions (link length, material, tolerances, ...).
    epsilon : float, optional
        The radius ε of the ``miss`` objective [m] (required for it).
    samples, seed : int
        The ``miss`` objective's Sobol' sample (a multiple of 8) and its seed (0 to
        2³² − 1); ``seed`` also seeds the search, so a result repeats.
    generations, population : int
        Differential evolution's ``maxiter`` (1 to 1000) and ``popsize`` (members per
        free dimension, 4 to 100).
    progress : callable, optional
        Called as ``progress(done, total)`` after each generation (``total`` =
        ``generations`` + 1, the last step being the paper's six); a search that converges
        early jumps to the end.
    scheduler : "serial", "local", an address, or a ``distributed.Client``
        Where each generation's designs are evaluated (:func:`crosslink.tasks.run_tasks`;
        a local cluster is started once for the whole search).
    chunk : int, optional
        Designs per task (1 to 65,536); default one task per generation. The same
        ``chunk`` gives the same optimum on every scheduler.
    slot : ArmSlot, optional
        A link of an arm to design (the module docstring): ``case`` is then None (the
        slot's motion is the arm's case), and the paper's six are compared on that link.

    Returns
    -------
    OptimumResult

    Raises
    ------
    InvalidParameterError
        For an unknown family or objective, bad limits or bounds, ``miss`` without
        ``epsilon``, ``area`` at equal area.
    NoSolutionError
        If no design in the bounds meets the constraints.
    """
    from scipy.optimize import NonlinearConstraint, differential_evolution

    started = time.perf_counter()
    check_choice("section", family, tuple(SECTION_TYPES))
    if SECTION_TYPES[family] is Polygon:
        raise InvalidParameterError("section", family, "a family with dimensions (a polygon's "
                                    "vertices are not optimised)")  # fmt: skip
    check_choice("objective", objective, OBJECTIVES)
    cons = DesignConstraints() if constraints is None else constraints
    if not isinstance(cons, DesignConstraints):
        raise InvalidParameterError("constraints", cons, "a DesignConstraints")
    if slot is not None:
        check_slot(slot, "case", case)
    elif not isinstance(case, Case):  # a paper case by its number, as link_sobol takes it
        if isinstance(case, Mapping | list | tuple):
            raise InvalidParameterError("case", case, "a Case or a paper case's number")
        [(_, case)] = resolve_cases([case])
    opts = options_from(options, {})
    if objective in ("area", "mass") and cons.area is not None:  # both fixed by the area
        raise InvalidParameterError(
            "objective", objective, f"not {objective} at equal area (every design has the "
            f"same {objective} there)", f"Leave the area free (area=None; --area free on the "
            f"command line) to minimise the {objective}.")  # fmt: skip
    if objective == "miss":
        if epsilon is None:
            raise InvalidParameterError("epsilon", epsilon, "a radius > 0 m for the miss "
                                        "objective")  # fmt: skip
        epsilon = check_number("epsilon", epsilon, low=0.0, unit="m")
    integers = (("generations", generations, 1, 1000), ("population", population, 4, 100),
                ("seed", seed, 0, 2**32 - 1), ("chunk", 1 if chunk is None else chunk, 1,
                                               65_536))  # fmt: skip
    for name, value, low, high in integers:
        whole = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
        if not whole or not low <= value <= high:
            raise InvalidParameterError(name, value, f"an integer from {low} to {high}")
    check_progress(progress)
    space = Designs(family, cons, objective)
    limits = cons.limits()
    steps = generations + 1  # each generation, then the paper's six
    done = [0]

    def generation(intermediate_result: Any) -> None:  # scipy's callback, by its name
        done[0] = min(done[0] + 1, generations)
        if progress is not None:
            progress(done[0], steps)

    cache: dict[bytes, dict[str, float] | None] = {}
    target: list[Any] = ["serial"]  # where designs are evaluated (a client, in the search)

    def measure(columns: np.ndarray) -> list[dict[str, float] | None]:
        """Measures of each column of ``columns`` (free dimensions × designs)."""
        columns = columns[:, None] if columns.ndim == 1 else columns
        keys = [np.ascontiguousarray(columns[:, k]).tobytes() for k in range(columns.shape[1])]
        todo = {}
        for k, key in enumerate(keys):
            if key not in cache and key not in todo:
                todo[key] = space.section(columns[:, k])
        valid = [(f"d{i}", s) for i, (key, s) in enumerate(todo.items()) if s is not None]
        size = chunk or max(1, len(valid))
        calls = [(_evaluate, dict(valid[i:i + size]), case, opts, objective == "mpd",
                  epsilon if objective == "miss" else None, samples, seed, slot)
                 for i in range(0, len(valid), size)]  # fmt: skip
        frames, _ = run_tasks(one_blas_thread, calls, target[0])
        rows = iter(r for f in frames for r in f.to_dict("records"))
        for key, s in todo.items():
            if s is None:
                cache[key] = None
            else:
                row = next(rows)
                row.pop("section")
                row["bounds"] = space.out_of_bounds(s)
                cache[key] = row
        return [cache[key] for key in keys]

    def cost(columns: np.ndarray) -> Any:
        values = np.array([math.inf if m is None else m[objective] for m in measure(columns)])
        return values if columns.ndim == 2 else float(values[0])

    def violations(columns: np.ndarray) -> np.ndarray:
        """≤ 0 where met: shape, solved dimension's bounds, mass, strength, frequency."""
        out = []
        for m in measure(columns):
            if m is None:
                out.append([1.0] * (2 + len(limits)))
                continue
            row = [0.0, m["bounds"]]
            for key, limit in limits.items():
                row.append(m[key] / limit - 1 if key == "mass" else 1 - m[key] / limit)
            out.append(row)
        return np.array(out).T if columns.ndim == 2 else np.array(out[0])

    bounds = [space.bounds[n] for n in space.free]
    with connected(scheduler) as client:
        target[0] = client
        # scipy >= 1.15 names `seed` `rng` and keeps it as an alias (read by pyright as absent)
        result = differential_evolution(
            cost, bounds, constraints=NonlinearConstraint(violations, -np.inf, 0.0),
            maxiter=generations, popsize=population, polish=False, tol=1e-6,
            seed=seed,  # pyright: ignore[reportCallIssue]
            vectorized=True, updating="deferred", init="sobol", callback=generation,
        )  # fmt: skip
        best_m = measure(result.x[:, None])[0]
    target[0] = "serial"
    best = space.section(result.x)
    if best is None or best_m is None or np.any(violations(result.x[:, None]) > 1e-9):
        raise NoSolutionError(
            f"no {family} in the bounds meets the constraints "
            f"({', '.join(f'{k} {v:g}' for k, v in limits.items()) or 'equal area'}); "
            "widen the bounds or relax a limit"
        )
    best_m = {k: float(v) for k, v in best_m.items() if k in MEASURES}
    active = _active(space, best, best_m, limits)
    paper = _paper(case, opts, objective, cons, epsilon, samples, seed, limits, slot)
    if progress is not None:
        progress(steps, steps)
    feasible = cast(pd.DataFrame, paper[paper["feasible"].to_numpy()])
    values = feasible["value"].to_numpy(dtype=float)
    paper_best = None if feasible.empty else str(feasible["section"].iloc[int(values.argmin())])
    improvement = None
    if paper_best is not None:
        ref = float(values.min())
        improvement = (ref - best_m[objective]) / ref if ref > 0 else 0.0
    return OptimumResult(family, objective, best, best_m[objective], best_m, active, paper,
                         paper_best, improvement, len(cache), time.perf_counter() - started,
                         str(result.message))  # fmt: skip


def _active(
    space: Designs, sec: Section, m: dict[str, float], limits: dict[str, float]
) -> tuple[str, ...]:
    out = []
    if space.area is not None:
        out.append(f"equal area (by {space.solved})")
    for key, limit in limits.items():
        if abs(m[key] / limit - 1) <= ACTIVE_WITHIN:
            out.append(key)
    for name, value in sec.dimensions.items():
        lo, hi = space.bounds[name]
        if value <= lo * (1 + ACTIVE_WITHIN):
            out.append(f"{name} at its lower bound {lo * 1e3:g} mm")
        elif value >= hi * (1 - ACTIVE_WITHIN):
            out.append(f"{name} at its upper bound {hi * 1e3:g} mm")
    return tuple(out)


def _paper(
    case: Any, opts: StudyOptions, objective: str, cons: DesignConstraints,
    epsilon: float | None, samples: int, seed: int, limits: dict[str, float],
    slot: ArmSlot | None = None,
) -> pd.DataFrame:  # fmt: skip
    """The paper's six (Table 2) on the same objective and constraints (on the slot)."""
    frame = evaluate_designs(dict(PAPER_SECTIONS), case, opts, mpd=objective == "mpd",
                             epsilon=epsilon if objective == "miss" else None, samples=samples,
                             seed=seed, slot=slot)  # fmt: skip
    frame["value"] = frame[objective]
    ok = np.ones(len(frame), dtype=bool)
    if cons.area is not None:  # Table 2's sizes are rounded: its areas are within 0.1 %
        ok &= np.isclose(frame["area"], cons.area, rtol=PAPER_AREA_TOLERANCE)
    for key, limit in limits.items():
        ok &= frame[key] <= limit if key == "mass" else frame[key] >= limit
    frame["feasible"] = ok
    return frame
