"""The designer's question in one call: which tolerance matters, and how loose may each be.

For one arm (:class:`~crosslink.model.UncertainArm`: the paper's one link, or a planar arm
of up to three links, open loop or under PD), :func:`answer` runs two analyses over the same
uncertain parameters — the section's dimensions, the lengths, the torque errors and the
joints' own angle errors together — and joins them, one row per parameter:

1. **The ranking.** Sobol' total indices of the tip's distance from the target
   (:func:`crosslink.gsa.sobol`, with its tangent control variate), each with its 95 %
   interval; neighbours whose intervals overlap are named as not ranked at this N.
2. **The allowance.** :func:`crosslink.allocate.allocate` with its grade search: the widest
   bands, by the cost model, such that P(‖e‖ ≤ ε) ≥ p; each size's allowed ± [m], the
   coarsest ISO 286-1 grade and ISO 2768-1 class within it, and the coarsest grades that
   still meet the requirement together, confirmed by a Monte Carlo of the full model (10⁵
   samples by default) with its Wilson interval.

Nothing is new in the numbers: each is the function's it comes from, on the same arm.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from .allocate import Allocation, CostModel, allocate
from .errors import InvalidParameterError
from .gsa import REPLICATES, SobolIndices, SobolStudy, check_base_samples, sobol
from .model import UncertainArm
from .propagation import normalise_seed
from .uncertainty import is_joint_angle

__all__ = ["RANKED_OUTPUT", "ToleranceAnswer", "answer"]

#: The output the parameters are ranked by: the tip's distance from the target [m].
RANKED_OUTPUT = "distance"


def _kind(name: str, size: bool) -> str:
    if is_joint_angle(name):
        return "angle"
    if size:
        return "size"
    return "torque" if name.endswith("torque") or name == "torque_error" else "modulus"


@dataclasses.dataclass(frozen=True, eq=False)
class ToleranceAnswer:
    """Which tolerance matters and how loose may each be, for one arm.

    Attributes
    ----------
    sobol : SobolStudy
        Every output's Sobol' indices (:func:`crosslink.gsa.sobol`).
    allocation : Allocation
        The allocation with its grade search (:attr:`Allocation.graded` is set).
    """

    sobol: SobolStudy
    allocation: Allocation

    @property
    def ranking(self) -> SobolIndices:
        """The indices of :data:`RANKED_OUTPUT`, by which the parameters are ranked."""
        return self.sobol.indices[RANKED_OUTPUT]

    def frame(self) -> pd.DataFrame:
        """One row per parameter, the most important first (the CSV of ``crosslink answer``).

        ``rank`` (1 for the largest total index), ``kind`` (size, angle, torque or
        modulus), ``ST``, ``ST_conf``, ``S1``, ``S1_conf`` (of the tip's distance from
        the target [–]), then the allocation's own columns
        (:meth:`crosslink.allocate.Allocation.frame`: ``nominal``, ``reference`` and
        ``tolerance`` [fractions; rad], ``allowed`` [m; rad], ``it_grade``, ``iso2768``,
        ``grade``, ``grade_allowed``, ``grade_cost_share``, ``p`` … ``p_grades_high``),
        and ``reference_allowed``, the band of today [m; rad; N·m for a torque error given
        in N·m; NaN for the others].
        """
        a = self.allocation
        r = self.ranking
        alloc = a.frame()
        order = np.argsort(-r.total, kind="stable")
        rank = np.empty(len(order), dtype=int)
        rank[order] = np.arange(1, len(order) + 1)
        index = [r.names.index(n) for n in a.names]
        angles = np.array([is_joint_angle(n) for n in a.names], dtype=bool)
        drawn = a.sizes | angles | np.isfinite(a.newton)
        today = np.where(drawn, a.reference * a.units, np.nan)
        ranked = pd.DataFrame({
            "rank": rank[index],
            "kind": [_kind(n, bool(s)) for n, s in zip(a.names, a.sizes, strict=True)],
            "ST": r.total[index], "ST_conf": r.total_ci[index],
            "S1": r.first[index], "S1_conf": r.first_ci[index],
            "reference_allowed": today,
        })  # fmt: skip
        out = pd.concat([alloc.iloc[:, :3], ranked, alloc.iloc[:, 3:]], axis=1)
        out["N"] = r.base_samples
        return out.sort_values("rank", kind="stable").reset_index(drop=True)

    def table(self) -> pd.DataFrame:
        """:meth:`frame` in a reader's units: ± in mm, arcsec or N·m, a fraction's in %,
        shares in %, one row each.
        """  # noqa: D205
        f = self.frame()
        to_arcsec = math.degrees(1) * 3600
        rows = []
        for row in f.to_dict("records"):
            kind = row["kind"]
            newton = kind == "torque" and not math.isnan(row["reference_allowed"])
            if kind in ("size", "angle") or newton:  # mm, arcsec, or a torque's N·m
                unit, factor = {"size": ("mm", 1e3), "angle": ("arcsec", to_arcsec)}.get(
                    kind, ("N·m", 1.0))  # fmt: skip
                today, allowed = row["reference_allowed"], row["allowed"]
            else:  # a fraction (of the command, of E): in %
                unit, factor, today, allowed = "%", 100.0, row["reference"], row["tolerance"]
            rows.append({
                "rank": row["rank"], "parameter": row["parameter"],
                "total index": f"{row['ST']:.3f} ± {row['ST_conf']:.3f}",
                "unit": unit, "today ±": today * factor, "allowed ±": allowed * factor,
                "coarsest IT": row["it_grade"], "ISO 2768": row["iso2768"],
                "searched grade": row["grade"], "grade's ±": row["grade_allowed"] * factor,
                "share of the cost [%]": row["grade_cost_share"] * 100,
            })  # fmt: skip
        return pd.DataFrame(rows)

    def summary(self) -> str:
        """A paragraph: what drives the error, how loose each may be, and the confirmation."""
        a = self.allocation
        g = a.graded
        assert g is not None  # answer() always searches the grades
        r = self.ranking
        order = r.order
        top = ", ".join(f"{n} ({r.total[r.names.index(n)]:.2f})" for n in order[:3])
        text = (f"{a.section_name}, case {a.case_name}: the tip's distance from the target "
                f"is driven most by {top} (Sobol' total indices, N = {r.base_samples:,}).")
        ties = r.unranked()
        if ties:
            text += (" Not ranked at this N: "
                     + "; ".join(f"{x} and {y}" for x, y in ties) + ".")  # fmt: skip
        return text + " " + a.summary()


def answer(
    arm: UncertainArm,
    epsilon: float,
    target: float = 0.9973,
    *,
    samples: int = 1024,
    confirm_samples: int = 100_000,
    weights: Mapping[str, float] | None = None,
    min_tolerance: float = 1e-5,
    max_tolerance: float = 0.05,
    seed: int | np.random.Generator | None = 0,
    progress: Callable[[int, int], None] | None = None,
    cost: CostModel | None = None,
) -> ToleranceAnswer:
    """Rank an arm's tolerances and allocate them on ISO grades, for P(‖e‖ ≤ ε) ≥ target.

    Parameters
    ----------
    arm : UncertainArm
        The arm, its motion, control and conventions; its bands are today's.
    epsilon : float
        The accuracy radius ε [m].
    target : float
        The probability to meet (default 0.9973).
    samples : int
        Sobol' base samples N, a power of two (default 1024: N (D + 2) runs).
    confirm_samples : int
        Samples of the confirming Monte Carlo (default 100,000).
    weights, min_tolerance, max_tolerance, cost
        As :func:`crosslink.allocate.allocate` (a cost model's grade table prices the
        grade search).
    seed : int, Generator or None
        Of both samplings (default 0: the answer repeats). The confirmation and the
        ranking draw from two independent streams spawned from it.
    progress : callable, optional
        ``progress(done, total)``: the allocation's four stages, then the Sobol' batches.

    Raises
    ------
    InvalidParameterError, NoSolutionError
        As :func:`crosslink.allocate.allocate`; and for Sobol' base samples that are not a
        power of two in range, before anything is computed.
    """
    if not isinstance(arm, UncertainArm):
        raise InvalidParameterError("arm", arm, "an UncertainArm (crosslink.model)")
    check_base_samples(samples)  # at once, not after the allocation's minute
    rng = normalise_seed(seed)
    confirm_rng, ranking_rng = rng.spawn(2)
    total = 4 + 2 * REPLICATES  # the allocation's stages, then the Sobol' batches

    def first(done: int, _: int) -> None:
        if progress is not None:
            progress(done, total)

    def second(done: int, _: int) -> None:
        if progress is not None:
            progress(4 + done, total)

    alloc = allocate(arm, epsilon, target, weights=weights, min_tolerance=min_tolerance,
                     max_tolerance=max_tolerance, samples=confirm_samples, seed=confirm_rng,
                     progress=first, grades=True, cost=cost)  # fmt: skip
    study = sobol(arm, samples, ranking_rng, progress=second)
    return ToleranceAnswer(study, alloc)
