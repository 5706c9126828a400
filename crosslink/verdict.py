"""Which section to choose, in words and numbers, from stated rules.

All quantities in SI: m, Hz. The text a :class:`Verdict` carries gives lengths in mm.

The rules, applied to the sections of one case (one study's results, or one arm's with each
section on the compared link):

1. **Equal area.** Only sections whose area is within :data:`AREA_TOLERANCE` of the most
   common area among them are compared (the paper's sections share π·(20 mm)²); any other is
   named with its area and left out of the choice, since a larger section is stiffer and a
   smaller one lighter for that reason alone.
2. **Strength.** A section whose safety factor against yield is below 1 is left out.
3. **Accuracy.** The least MPD is the best. Another section's MPD separates from it only when
   it is more than :data:`ACCURACY_SHARE` of the spread away, the spread being the 3σ
   ellipse's semi-major axis of the best (where the runs land, against which a smaller
   difference is immaterial), and more than :data:`ACCURACY_NOISE` times the nominal run's
   end-point error (the integration's own noise).
4. **Stiffness.** Among the sections that accuracy does not separate, the one whose link
   deflects least under its weight and the payload at rest is chosen; without gravity (no
   section deflects), the one with the highest first bending frequency. If the next is
   within :data:`STIFFNESS_MARGIN` of it, the higher first bending frequency decides.
5. **None stands out** when accuracy does not separate them and every one is within
   :data:`STIFFNESS_MARGIN` of the stiffest: the verdict says so and chooses none.
6. **Validity.** Where the runs do not spread like an ellipse (the study's warning), the
   verdict says that its MPD and spread are indicative only.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from .errors import InvalidParameterError

__all__ = [
    "ACCURACY_NOISE",
    "ACCURACY_SHARE",
    "AREA_TOLERANCE",
    "STIFFNESS_MARGIN",
    "Candidate",
    "Verdict",
    "candidates_of_arms",
    "candidates_of_study",
    "common_area",
    "equal_area",
    "verdict",
]

#: MPD differences below this share of the spread (the best's 3σ semi-major axis) are
#: immaterial [–].
ACCURACY_SHARE = 0.01
#: MPD differences below this many times the nominal run's end-point error are noise [–].
ACCURACY_NOISE = 10.0
#: Deflections within this share of the least one are alike [–].
STIFFNESS_MARGIN = 0.10
#: Areas within this share of the most common one count as equal [–].
AREA_TOLERANCE = 0.01


@dataclasses.dataclass(frozen=True)
class Candidate:
    """One section's numbers in one case, as the rules read them.

    Parameters
    ----------
    name : str
    mpd : float
        Most probable distance [m].
    spread : float
        Semi-major axis of its 3σ ellipse [m].
    noise : float
        The nominal run's end-point error [m] (0 where unknown).
    deflection : float
        Static tip deflection of its link (or of the arm) [m].
    safety_factor : float
        Against yield, at the peak bending moment [–].
    frequency : float
        First bending frequency [Hz].
    area : float
        Cross-section area [m²].
    warned : bool
        Whether its runs do not spread like an ellipse (the study's validity warning).
    """

    name: str
    mpd: float
    spread: float
    noise: float
    deflection: float
    safety_factor: float
    frequency: float
    area: float
    warned: bool = False


@dataclasses.dataclass(frozen=True)
class Verdict:
    """Which section to choose and why (:func:`verdict`).

    Attributes
    ----------
    chosen : str or None
        The section's name; None when none stands out.
    headline : str
        One sentence: the choice and its numbers (mm, Hz), or that none stands out.
    reasons : tuple of str
        The rules as they applied, one sentence each (what was left out and why).
    tied : tuple of str
        The sections that accuracy does not separate from the best, best MPD first.
    """

    chosen: str | None
    headline: str
    reasons: tuple[str, ...]
    tied: tuple[str, ...]

    @property
    def text(self) -> str:
        """The headline and the reasons, as one paragraph."""
        return " ".join((self.headline, *self.reasons))


def _shown(name: str) -> str:
    return name.replace("_", " ")


def _mm(x: float) -> str:
    if x >= 1:
        return f"{x:.3g} m"
    return f"{x * 1e3:.3g} mm" if x >= 1e-6 else f"{x * 1e6:.3g} µm"


def _of_spread(part: float, spread: float) -> str:
    """``part`` [m] as a share of the spread, with the spread [m]; the words for none."""
    if not spread > 0:  # no tolerance: every run ends where the nominal one does
        return "and the runs do not spread at all"
    return f"{_share(part / spread)} of the spread ({_mm(spread)})"


def _share(x: float) -> str:
    """A small share as 1/N (``1/1,500``), a larger one as a number."""
    return f"1/{1 / x:,.0f}" if 0 < x < 0.1 else f"{x:.2g}"


def candidates_of_study(results: Sequence[Any]) -> list[Candidate]:
    """The :class:`Candidate` of each :class:`~crosslink.study.CaseResult` (one case)."""
    return [Candidate(r.section_name, r.measures.mpd, r.measures.semi_major, r.nominal_error,
                      r.beam.static_deflection, r.beam.safety_factor, r.beam.first_frequency,
                      r.section.properties.area, bool(r.validity.warning))
            for r in results]  # fmt: skip


def candidates_of_arms(results: dict[str, Any]) -> list[Candidate]:
    """The :class:`Candidate` of each :class:`~crosslink.multilink.ArmResult` by name.

    The deflection is the arm's static tip deflection and the frequency the arm's first; the
    safety factor is the least of its links'.
    """
    out = []
    for name, r in results.items():
        row = r.row(name)
        factors = [v for k, v in row.items() if k.endswith("_safety_factor")]
        out.append(Candidate(name, r.measures.mpd, r.measures.semi_major, 0.0,
                             row["static_deflection"], min(factors), row["first_frequency"],
                             r.section.properties.area,
                             bool(r.validity.warning)))  # fmt: skip
    return out


def common_area(areas: Sequence[float]) -> float:
    """The most common area among ``areas`` [m²] (rule 1).

    The one the most others are within :data:`AREA_TOLERANCE` of, the first such on a tie.

    Raises
    ------
    InvalidParameterError
        For no areas.
    """
    areas = [float(a) for a in areas]
    if not areas:
        raise InvalidParameterError("areas", areas, "at least one area")
    return max(areas, key=lambda a: sum(_alike(b, a) for b in areas))


def equal_area(areas: Sequence[float]) -> tuple[bool, ...]:
    """Which of ``areas`` [m²] count as equal to their :func:`common_area` (rule 1).

    Only these are compared for "best".
    """
    common = common_area(areas)
    return tuple(_alike(float(a), common) for a in areas)


def _alike(area: float, common: float) -> bool:
    return abs(area - common) <= AREA_TOLERANCE * common


def verdict(candidates: Sequence[Candidate]) -> Verdict:
    """Apply the module's rules to the sections of one case.

    Raises
    ------
    InvalidParameterError
        For no candidates.
    """
    if not candidates:
        raise InvalidParameterError("candidates", candidates, "at least one section")
    reasons: list[str] = []
    common = common_area([c.area for c in candidates])
    equal = [c for c in candidates if _alike(c.area, common)]
    other = [c for c in candidates if c not in equal]
    if other:
        reasons.append(
            "Left out of the choice for an area unlike the others' "
            f"({common * 1e6:.4g} mm²): " + ", ".join(
                f"{_shown(c.name)} ({c.area * 1e6:.4g} mm²)" for c in other) + ".")  # fmt: skip
    strong = [c for c in equal if not c.safety_factor < 1]
    weak = [c for c in equal if c.safety_factor < 1]
    if weak:
        reasons.append("Left out as it would yield (safety factor below 1): " + ", ".join(
            f"{_shown(c.name)} (SF {c.safety_factor:.2g})" for c in weak) + ".")  # fmt: skip
    if not strong:
        return Verdict(None, "No section qualifies: every one of equal area would yield.",
                       tuple(reasons), ())  # fmt: skip
    if any(c.warned for c in strong):
        reasons.append("The runs do not spread like an ellipse here (see the warning): the "
                       "MPDs and the spread are indicative only.")  # fmt: skip
    by_mpd = sorted(strong, key=lambda c: c.mpd)
    best = by_mpd[0]
    limit = max(ACCURACY_SHARE * best.spread, ACCURACY_NOISE * max(c.noise for c in strong))
    tied = [c for c in by_mpd if c.mpd - best.mpd <= limit]
    if len(tied) == 1:
        runner = by_mpd[1] if len(by_mpd) > 1 else None
        headline = f"{_shown(best.name).capitalize()}: the least MPD, {_mm(best.mpd)}"
        if runner is not None:
            headline += (f"; the next, {_shown(runner.name)}, lands "
                         f"{_mm(runner.mpd - best.mpd)} farther, "
                         f"{_of_spread(runner.mpd - best.mpd, best.spread)}")  # fmt: skip
        headline += (f". It deflects {_mm(best.deflection)} (SF {best.safety_factor:.3g}, "
                     f"{best.frequency:.3g} Hz).")  # fmt: skip
        return Verdict(best.name, headline, tuple(reasons), (best.name,))
    # stiffness: the static deflection under gravity; without gravity (none deflects), the
    # first bending frequency, higher being stiffer
    static = any(c.deflection > 0 for c in tied)

    def softness(c: Candidate) -> float:
        return c.deflection if static else 1 / c.frequency

    by_stiffness = sorted(tied, key=softness)
    stiff, next_, worst = by_stiffness[0], by_stiffness[1], by_stiffness[-1]
    gap = max(c.mpd for c in tied) - best.mpd
    among = (f"accuracy barely separates these {len(tied)} sections: their MPDs lie within "
             f"{_mm(gap)}, {_of_spread(gap, best.spread)}" if gap > 0 else
             f"accuracy does not separate these {len(tied)} sections: their MPDs are "
             f"equal")  # fmt: skip
    if all(softness(c) <= softness(stiff) * (1 + STIFFNESS_MARGIN) for c in tied):
        alike = (f"deflect alike ({_mm(stiff.deflection)} to {_mm(worst.deflection)})"
                 if static else
                 f"vibrate alike ({worst.frequency:.3g} to {stiff.frequency:.3g} Hz)")  # fmt: skip
        return Verdict(None, f"No section stands out: {among}, and they {alike}.",
                       tuple(reasons), tuple(c.name for c in tied))  # fmt: skip
    chosen = stiff
    if softness(next_) <= softness(stiff) * (1 + STIFFNESS_MARGIN):
        chosen = max((stiff, next_), key=lambda c: c.frequency)
        reasons.append(f"{_shown(stiff.name).capitalize()} and {_shown(next_.name)} are "
                       f"within {STIFFNESS_MARGIN:.0%} of each other in stiffness; the higher "
                       f"first frequency decides.")  # fmt: skip
    if chosen is best:
        accuracy = f"the least MPD ({_mm(best.mpd)}), though {among}"
    else:
        d = chosen.mpd - best.mpd
        within = f"within {d / best.mpd:.2%} of" if best.mpd > 0 else "next to"
        accuracy = (f"its MPD is {within} the best ({_shown(best.name)}'s {_mm(best.mpd)}), "
                    f"a difference {_of_spread(d, best.spread)}")  # fmt: skip
    if static:
        stiffness = (f"it deflects least, {_mm(chosen.deflection)}, "
                     f"{worst.deflection / chosen.deflection:.3g}× less than the "
                     f"{_shown(worst.name)} ({_mm(worst.deflection)})")  # fmt: skip
    else:
        stiffness = (f"without gravity none deflects, and it is the stiffest in bending: "
                     f"{chosen.frequency:.3g} Hz, {chosen.frequency / worst.frequency:.3g}× the "
                     f"{_shown(worst.name)}'s {worst.frequency:.3g} Hz")  # fmt: skip
    headline = (f"{_shown(chosen.name).capitalize()}: {accuracy}; {stiffness}; safety "
                f"factor {chosen.safety_factor:.3g}, first frequency "
                f"{chosen.frequency:.3g} Hz.")  # fmt: skip
    return Verdict(chosen.name, headline, tuple(reasons), tuple(c.name for c in tied))
