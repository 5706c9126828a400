"""The paper's stated findings, checked against a study run under chosen conventions.

Each finding is a claim of Naveen & Rout (2017) about their Table 3 study. We evaluate
each one on our own results and report, with the numbers, whether it holds. We do not
tune anything toward the paper: where our result differs, the finding reads "not
reproduced" and the evidence says by how much.
"""

from __future__ import annotations

import dataclasses
from collections.abc import ValuesView
from typing import cast

from .study import StudyResult

__all__ = ["Finding", "check_findings"]

SECTIONS = (
    "solid_circle",
    "hollow_circle",
    "solid_rectangle",
    "hollow_rectangle",
    "solid_trapezoid",
    "hollow_trapezoid",
)
CASES = ("1", "2", "3", "4")

#: "About 70 000 times": accepted within this factor either way.
AREA_RATIO_CLAIM, AREA_RATIO_FACTOR = 70_000.0, 2.0
#: "Hundreds of times": a ratio in [100, 1000).
MPD_RATIO_RANGE = (100.0, 1000.0)
#: "Barely change": a ratio within 10 % of 1.
BARELY = 0.10


@dataclasses.dataclass(frozen=True)
class Finding:
    """One stated finding of the paper and whether our study reproduces it.

    Attributes
    ----------
    key : str
        ``"a"`` to ``"f"``, as listed in the project's documentation.
    claim : str
        What the paper states.
    reproduced : bool or None
        True or False; None when the study lacks the sections or cases needed.
    evidence : str
        Our numbers behind the verdict.
    """

    key: str
    claim: str
    reproduced: bool | None
    evidence: str


def _metric(result: StudyResult, name: str) -> dict[str, dict[str, float]]:
    """{case: {section: value}} for a measure of the result table."""
    frame = result.to_dataframe()
    return {
        cast(str, c): dict(zip(g["section"], g[name], strict=True))
        for c, g in frame.groupby("case", sort=False)
    }


def _ranked(values: dict[str, float]) -> list[str]:
    return sorted(values, key=values.__getitem__)


def _margin(values: dict[str, float], first: str, second: str) -> str:
    a, b = values[first], values[second]
    return f"{first} {a:.4g} vs {second} {b:.4g}, {abs(a - b) / max(abs(b), 1e-300):.2%} apart"


def _extreme_by_case(
    values: dict[str, dict[str, float]], cases: tuple[str, ...], highest: bool
) -> tuple[list[str], list[str]]:
    """Winner per case and an evidence string per case."""
    winners, notes = [], []
    for c in cases:
        order = _ranked(values[c])
        if highest:
            order = order[::-1]
        winners.append(order[0])
        notes.append(f"case {c}: {_margin(values[c], order[0], order[1])}")
    return winners, notes


def _ratios(table: dict[str, dict[str, float]], top: str, bottom: str) -> dict[str, float] | None:
    """{section: table[top] / table[bottom]}, or None if any denominator is zero."""
    if any(table[bottom][s] == 0 for s in SECTIONS):
        return None
    return {s: table[top][s] / table[bottom][s] for s in SECTIONS}


def _growth_finding(
    claim: str, mpd: dict[str, dict[str, float]], area: dict[str, dict[str, float]]
) -> Finding:
    """Finding (e): how the MPD and the area grow from case 1 to 2 and from 3 to 4.

    A ratio to a zero MPD or area (no spread at all, e.g. when only one parameter is
    uncertain, every run ends on one arc and the ellipse has no area) is undefined; the
    finding is then not evaluated and the evidence says which measure was zero.
    """
    ratios = {
        "MPD case 2 / case 1": _ratios(mpd, "2", "1"),
        "area case 2 / case 1": _ratios(area, "2", "1"),
        "MPD case 4 / case 3": _ratios(mpd, "4", "3"),
        "area case 4 / case 3": _ratios(area, "4", "3"),
    }
    undefined = [name for name, r in ratios.items() if r is None]
    if undefined:
        return Finding(
            "e",
            claim,
            None,
            "undefined: the ratio " + ", ".join(undefined) + " divides by zero (the MPD or "
            "the ellipse area is 0 for at least one section in the lower case: the "
            "tolerances leave no spread to compare).",
        )
    r_mpd12, r_area12, r_mpd34, r_area34 = cast(ValuesView[dict[str, float]], ratios.values())
    lo, hi = MPD_RATIO_RANGE
    ok = (
        all(lo <= r < hi for r in r_mpd12.values())
        and all(
            AREA_RATIO_CLAIM / AREA_RATIO_FACTOR <= r <= AREA_RATIO_CLAIM * AREA_RATIO_FACTOR
            for r in r_area12.values()
        )
        and all(abs(r - 1) <= BARELY for r in (*r_mpd34.values(), *r_area34.values()))
    )

    def span(r: dict[str, float]) -> str:
        return f"{min(r.values()):.4g} to {max(r.values()):.4g}"

    return Finding(
        "e",
        claim,
        ok,
        f"case 2 / case 1: MPD x {span(r_mpd12)}, area x {span(r_area12)}; "
        f"case 4 / case 3: MPD x {span(r_mpd34)}, area x {span(r_area34)} (over the six "
        f"sections; accepted: MPD x [{lo:g}, {hi:g}), area within a factor "
        f"{AREA_RATIO_FACTOR:g} of {AREA_RATIO_CLAIM:g}, 'barely' within {BARELY:.0%}).",
    )


def check_findings(result: StudyResult) -> tuple[Finding, ...]:
    """Evaluate the paper's findings (a)-(f) on a study of its six sections and four cases.

    Parameters
    ----------
    result : StudyResult
        A study containing the six paper sections, by their names, in the cases
        named "1" to "4" (e.g. ``run_study()`` with any options).

    Returns
    -------
    tuple of Finding
    """
    claims = {
        "a": "The solid rectangle has the worst (highest) MPD and the solid circle the worst "
        "(largest) ellipse area in all four cases.",
        "b": "The hollow circle has the least MPD in at least 3 of the 4 cases.",
        "c": "The solid trapezoid has the least ellipse area in at least 3 of the 4 cases.",
        "d": "In cases 3 and 4 the two circular sections have the least MPDs and the solid "
        "rectangle the highest.",
        "e": "From case 1 to case 2 the MPD grows by hundreds of times and the area by about "
        "70,000 times, while from case 3 to case 4 both barely change.",
        "f": "The hollow rectangle has the highest and the solid circle the lowest sum of "
        "inertias TI; the solid trapezoid has the smallest and the solid circle the "
        "largest vector length L.",
    }
    missing = (set(SECTIONS) - set(result.section_names)) | (set(CASES) - set(result.case_names))
    if missing:
        why = "needs the six paper sections and cases 1-4; missing " + ", ".join(sorted(missing))
        return tuple(Finding(k, claim, None, why) for k, claim in claims.items())

    mpd, area = _metric(result, "mpd"), _metric(result, "area")
    for table in (mpd, area):
        for c in list(table):
            table[c] = {s: table[c][s] for s in SECTIONS}
    findings = []

    worst_mpd, n1 = _extreme_by_case(mpd, CASES, highest=True)
    worst_area, n2 = _extreme_by_case(area, CASES, highest=True)
    ok = all(w == "solid_rectangle" for w in worst_mpd) and all(
        w == "solid_circle" for w in worst_area
    )
    findings.append(
        Finding(
            "a",
            claims["a"],
            ok,
            "highest MPD -- " + "; ".join(n1) + ". Largest area -- " + "; ".join(n2) + ".",
        )
    )

    least_mpd, n = _extreme_by_case(mpd, CASES, highest=False)
    count = sum(w == "hollow_circle" for w in least_mpd)
    findings.append(
        Finding(
            "b",
            claims["b"],
            count >= 3,
            f"hollow circle least in {count} of 4. Least MPD -- " + "; ".join(n) + ".",
        )
    )

    least_area, n = _extreme_by_case(area, CASES, highest=False)
    count = sum(w == "solid_trapezoid" for w in least_area)
    findings.append(
        Finding(
            "c",
            claims["c"],
            count >= 3,
            f"solid trapezoid least in {count} of 4. Least area -- " + "; ".join(n) + ".",
        )
    )

    ok, notes = True, []
    for c in ("3", "4"):
        order = _ranked(mpd[c])
        circles_least = set(order[:2]) == {"solid_circle", "hollow_circle"}
        rect_highest = order[-1] == "solid_rectangle"
        ok &= circles_least and rect_highest
        notes.append(
            f"case {c}: MPD from least to highest "
            + ", ".join(f"{s} {mpd[c][s]:.4g}" for s in order)
        )
    findings.append(Finding("d", claims["d"], ok, "; ".join(notes) + " (m)."))

    findings.append(_growth_finding(claims["e"], mpd, area))

    first = result.results[0].case_name
    sens = {r.section_name: r.sensitivity for r in result.results if r.case_name == first}
    ti = {s: sens[s].total_inertia for s in SECTIONS}
    length = {s: sens[s].vector_length for s in SECTIONS}
    ti_order, l_order = _ranked(ti), _ranked(length)
    ok = (
        ti_order[-1] == "hollow_rectangle"
        and ti_order[0] == "solid_circle"
        and l_order[0] == "solid_trapezoid"
        and l_order[-1] == "solid_circle"
    )
    findings.append(
        Finding(
            "f",
            claims["f"],
            ok,
            "TI from lowest to highest: "
            + ", ".join(f"{s} {ti[s]:.4g}" for s in ti_order)
            + " kg·m²; L from smallest to largest: "
            + ", ".join(f"{s} {length[s]:.4g}" for s in l_order)
            + ".",
        )
    )
    return tuple(findings)
