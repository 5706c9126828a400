"""Design sweeps: thousands of designs × cases × tolerance levels, serial or on Dask.

A sweep draws ``designs`` points of each family's dimensions (a scrambled Sobol' sequence
in the same bounds as :mod:`crosslink.optimise`, at the paper's equal area by default,
which re-solves the family's wall, web or side), and evaluates every design in every case
at every tolerance level (each band times the level): the worst-case study's MPD, and the
beam's mass, deflection, safety factor and first frequency.

The work is cut into chunks of ``chunk`` designs; each chunk is one batched call
(:func:`evaluate_chunk`: all its designs' worst-case runs in one integration, with one BLAS
thread). The chunks run in this process (``scheduler="serial"``) or as tasks on Dask
(``dask.distributed``: a ``LocalCluster`` of this machine's cores by default, or an
existing cluster's scheduler address), and come back in the same order. The same chunks give
the same numbers either way: the CSVs are identical (a test, and the benchmark's 10⁴ designs).

:func:`pareto_front` marks the designs that no other design beats on every one of the
chosen measures (e.g. mass, deflection and MPD), per case and level.
"""

from __future__ import annotations

import dataclasses
import sys
import time
import warnings
import zlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any, cast

import numpy as np
import pandas as pd

from .case import Case
from .errors import InvalidParameterError, check_choice, check_number, check_progress
from .optimise import ArmSlot, Designs, check_slot, evaluate_designs
from .presets import PAPER_AREA
from .sections import SECTION_TYPES, Polygon
from .study import StudyOptions, options_from, resolve_cases
from .tasks import local_cluster, run_tasks

__all__ = [
    "MAX_DESIGNS",
    "SweepResult",
    "evaluate_chunk",
    "local_cluster",
    "pareto_front",
    "sweep_designs",
]

#: Most designs per family.
MAX_DESIGNS = 2**20
#: The Pareto front compares measures to this many significant digits.
PARETO_DIGITS = 9
#: The measures of a sweep row, after the design's identity.
_MEASURES = ("area", "mass", "deflection", "safety_factor", "first_frequency", "mpd")


@dataclasses.dataclass(frozen=True, eq=False)
class SweepResult:
    """A sweep's table and how it ran.

    Attributes
    ----------
    frame : pandas.DataFrame
        One row per design × case × level: ``family, design, case, level``, the measures
        (``area`` [m²], ``mass`` [kg], ``deflection`` [m], ``safety_factor`` [–],
        ``first_frequency`` [Hz], ``mpd`` [m]) and ``dim_*`` [m].
    skipped : dict
        Per family, the drawn points that formed no valid design (or no equal-area one).
    chunks : int
    scheduler : str
        ``"serial"``, or the Dask scheduler's address.
    seconds : float
    """

    frame: pd.DataFrame
    skipped: dict[str, int]
    chunks: int
    scheduler: str
    seconds: float


def _draw(
    family: str, designs: int, area: float | None, seed: int | np.random.Generator
) -> tuple[list[dict], int]:
    """The valid designs among ``designs`` Sobol' points of the family's bounds."""
    from scipy.stats import qmc

    from .optimise import DesignConstraints

    space = Designs(family, DesignConstraints(area=area), "mass")
    lo = np.array([space.bounds[n][0] for n in space.free])
    hi = np.array([space.bounds[n][1] for n in space.free])
    # scipy >= 1.15 names Sobol's `seed` `rng` (read by pyright as absent)
    sobol = qmc.Sobol(len(space.free), scramble=True, seed=seed)  # pyright: ignore[reportCallIssue]
    with warnings.catch_warnings():  # any N is allowed; a power of two balances best
        warnings.simplefilter("ignore", UserWarning)
        points = sobol.random(designs)
    out, skipped = [], 0
    for k, x in enumerate(qmc.scale(points, lo, hi)):
        sec = space.section(x)
        if sec is None or space.out_of_bounds(sec) > 0:
            skipped += 1
            continue
        out.append({"family": family, "design": k, **sec.dimensions})
    return out, skipped


def _scaled(options: StudyOptions, level: float) -> StudyOptions:
    """The options with every band times ``level``."""
    return dataclasses.replace(options, tolerances=options.tolerances.scaled(level))


def evaluate_chunk(
    designs: Sequence[Mapping[str, Any]], case_name: str, case: Case | None, level: float,
    options: StudyOptions, slot: ArmSlot | None = None,
) -> pd.DataFrame:  # fmt: skip
    """One task of a sweep: the rows of these designs in one case at one tolerance level.

    With ``slot``, on that link of that arm (:func:`crosslink.optimise.evaluate_designs`).

    ``designs`` are ``{"family", "design", <dimensions>}`` mappings [m]; one batched
    worst-case study for all of them, with one BLAS thread: the integrator's steps go
    through OpenBLAS matrix–vector products, whose thread count changed the last digits of
    some batches of a few thousand runs (up to 1.5e-11 relative, measured), so a chunk pins
    it to give the same numbers in any process.
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        return _evaluate_chunk(designs, case_name, case, level, options, slot)


def _evaluate_chunk(
    designs: Sequence[Mapping[str, Any]], case_name: str, case: Case | None, level: float,
    options: StudyOptions, slot: ArmSlot | None,
) -> pd.DataFrame:  # fmt: skip
    sections = {}
    for d in designs:
        dims = {k: v for k, v in d.items() if k not in ("family", "design")}
        sections[f"{d['family']}#{d['design']}"] = SECTION_TYPES[d["family"]](**dims)
    frame = evaluate_designs(sections, case, _scaled(options, level), slot=slot)
    frame.insert(0, "level", level)
    frame.insert(0, "case", case_name)
    ident = frame.pop("section").str.split("#", n=1, expand=True)
    frame.insert(0, "design", ident[1].astype(int))
    frame.insert(0, "family", ident[0])
    for name in sorted({k for d in designs for k in d} - {"family", "design"}):
        frame[f"dim_{name}"] = [d.get(name, np.nan) for d in designs]
    frame["section_area"] = frame["area"]  # "area" kept as it was: the section's
    columns = ["family", "design", "case", "level", *_MEASURES, "section_area",
               *[c for c in frame.columns if c.startswith("dim_")]]  # fmt: skip
    return cast(pd.DataFrame, frame[columns])


def sweep_designs(
    families: Sequence[str],
    designs: int,
    cases: Any = None,
    levels: Sequence[float] = (1.0,),
    options: StudyOptions | None = None,
    *,
    area: float | None = PAPER_AREA,
    seed: int = 0,
    chunk: int = 256,
    scheduler: Any = "serial",
    progress: Callable[[int, int], None] | None = None,
    slot: ArmSlot | None = None,
) -> SweepResult:
    """Evaluate ``designs`` drawn designs of each family in every case at every level.

    Parameters
    ----------
    families : sequence of str
        Families of :data:`crosslink.SECTION_TYPES` (not ``polygon``).
    designs : int
        Points drawn per family (1 to :data:`MAX_DESIGNS`; a power of two keeps the Sobol'
        sequence balanced).
    cases : as :func:`crosslink.run_study` (default the paper's four)
    levels : sequence of float
        Tolerance levels: every band times each (e.g. 0.5, 1, 2) [–].
    options : StudyOptions, optional
    area : float or None
        Equal area [m²] (default the paper's); None draws the dimensions freely.
    seed : int
        Of the Sobol' draw: each family its own stream, from the seed and the family's name.
        A design's numbers also depend on its chunk-mates (they are integrated in one batch,
        to about 1e-9 relative): the same families, ``designs`` and ``chunk`` repeat a sweep
        to the last digit.
    chunk : int
        Designs per task (1 to 65,536).
    scheduler : "serial", "local", an address, or a ``distributed.Client``
        Where the chunks run: this process; a new ``LocalCluster`` of this machine's cores;
        an existing cluster's scheduler (``"tcp://host:8786"``); a client of your own.
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk.
    slot : ArmSlot, optional
        Sweep the designs on this link of this arm (:func:`crosslink.optimise.evaluate_designs`):
        ``cases`` must then be None, and the rows' case is the arm's motion.

    Returns
    -------
    SweepResult
    """
    started = time.perf_counter()
    if isinstance(families, str) or not isinstance(families, Sequence) or not families:
        raise InvalidParameterError("families", families, "a non-empty list of families")
    for f in families:
        check_choice("family", f, tuple(SECTION_TYPES))
        if SECTION_TYPES[f] is Polygon:
            raise InvalidParameterError("family", f, "a family with dimensions (not polygon)")
    for name, value, high in (("designs", designs, MAX_DESIGNS), ("chunk", chunk, 65_536)):
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= high:
            raise InvalidParameterError(name, value, f"an integer from 1 to {high:,}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidParameterError("seed", seed, "an integer >= 0")
    check_progress(progress)
    if isinstance(levels, str) or not isinstance(levels, Sequence) or not levels:
        raise InvalidParameterError("levels", levels, "a non-empty list of numbers > 0")
    levels = [check_number("levels", v, low=0.0, high=100.0) for v in levels]
    if area is not None:
        area = check_number("area", area, low=0.0, unit="m²")
    opts = options_from(options, {})
    if slot is not None:
        check_slot(slot, "cases", cases)
        case_items: list[tuple[str, Case | None]] = [(slot.motion.name or "move", None)]
    else:
        case_items = list(resolve_cases(cases))
    drawn, skipped = [], {}
    for family in dict.fromkeys(families):
        # each family its own stream, from the seed and its name: the same designs whatever
        # other families are swept beside it
        stream = np.random.SeedSequence(seed, spawn_key=(zlib.crc32(family.encode()),))
        rows, skipped[family] = _draw(family, designs, area, np.random.default_rng(stream))
        drawn += rows
    tasks = [(drawn[i:i + chunk], name, case, level)
             for name, case in case_items for level in levels
             for i in range(0, len(drawn), chunk)]  # fmt: skip
    frames, address = _run(tasks, opts, scheduler, progress, slot)
    empty = pd.DataFrame(columns=["family", "design", "case", "level", *_MEASURES,
                                  "section_area"])
    frame = pd.concat(frames, ignore_index=True) if frames else empty
    return SweepResult(frame, skipped, len(tasks), address, time.perf_counter() - started)


def _run(
    tasks: list[tuple[Any, str, Case | None, float]], opts: StudyOptions, scheduler: Any,
    progress: Callable[[int, int], None] | None, slot: ArmSlot | None = None,
) -> tuple[list[pd.DataFrame], str]:  # fmt: skip
    """The chunks' frames, in the order of ``tasks``, and where they ran."""
    calls = [(c, n, case, lv, opts, slot) for c, n, case, lv in tasks]
    return run_tasks(evaluate_chunk, calls, scheduler, progress)


def pareto_front(
    frame: pd.DataFrame, measures: Sequence[str] = ("mass", "deflection", "mpd")
) -> np.ndarray:
    """Which rows no other row of the same case and level beats on every measure.

    All measures are minimised, compared to :data:`PARETO_DIGITS` significant digits. A row
    is dominated when another is no worse on every one and better on at least one. Returns
    a boolean array in the frame's order.
    """
    if not isinstance(frame, pd.DataFrame) or not {"case", "level"} <= set(frame.columns):
        raise InvalidParameterError("frame", type(frame).__name__, "a sweep's table (with "
                                    "case and level columns)")  # fmt: skip
    if isinstance(measures, str) or not isinstance(measures, Sequence) or not measures:
        raise InvalidParameterError("measures", measures, "a non-empty list of column names")
    for m in measures:
        if m not in frame.columns:
            raise InvalidParameterError("measures", m, "columns of the frame: "
                                        + ", ".join(map(str, frame.columns)))  # fmt: skip
    keep = np.zeros(len(frame), dtype=bool)
    if not len(frame):
        return keep
    groups = frame.groupby(["case", "level"], sort=False).indices
    for idx in groups.values():
        values = _significant(frame.iloc[idx][list(measures)].to_numpy(dtype=float))
        order = np.lexsort(values.T[::-1])  # by the first measure, then the next
        front: list[int] = []
        for k in order:
            v = values[k]
            if not any(np.all(values[j] <= v) and np.any(values[j] < v) for j in front):
                front.append(k)
        keep[idx[front]] = True
    return keep


def _significant(values: np.ndarray) -> np.ndarray:
    """Values rounded to :data:`PARETO_DIGITS` significant digits.

    At equal area every design's mass is the same but for rounding (1e-13 relative), which
    must not decide the front: compared after this rounding, such values are equal.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        exponent = np.where(values != 0, np.floor(np.log10(np.abs(values))), 0.0)
    scale = 10.0 ** (PARETO_DIGITS - 1 - exponent)
    return np.where(np.isfinite(values), np.round(values * scale) / scale, values)


_bar_open: list[bool] = [False]


def print_progress(done: int, total: int) -> None:
    """A one-line progress bar on standard error (the command line's)."""
    width = 30
    filled = int(width * done / total) if total else width
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} chunks")
    _bar_open[0] = done != total
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def end_progress() -> None:
    """End the line of a progress bar a run left part way, so what follows has its own."""
    if _bar_open[0]:
        _bar_open[0] = False
        sys.stderr.write("\n")
        sys.stderr.flush()
