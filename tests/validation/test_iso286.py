"""ISO 286-1 standard tolerance grades against the standard's own formula and examples.

The table in :mod:`crosslink.drawing` is ISO 286-1:2010 Table 1. Its independent check is
the formula the standard derives it from, for nominal sizes to 500 mm: the tolerance factor
i = 0.45·∛D + 0.001·D [µm], D the geometric mean of the size step's limits [mm], and
IT5…IT14 = 7, 10, 16, 25, 40, 64, 100, 160, 250, 400 · i, which the standard then rounds
to its preferred values. Known differences, stated rather than tuned away:

* the first step (to 3 mm) is not from the formula (the standard's values there are
  set by hand: IT9 = 25 µm where 40 i = 21.7 µm), so it is checked only for its order;
* the rounding steps are up to 5 µm from 100 µm and 10 µm from 200 µm, and the standard
  mostly keeps a grade at ten times the one five below it, which moves a few values by up
  to 4.4 % of the formula (IT12 at 6–10 mm: 150 µm = 10·IT7 where 160 i = 143.7 µm).
  ``FORMULA_REL`` bounds that. The ten-times rule holds for IT12–IT14 in every step and
  for IT11 in every step but 3–6 mm (75 µm, from 100 i = 73.3 µm, not 10·IT6 = 80 µm).

The three values the issue quotes for 18–30 mm are held exactly.
"""

from __future__ import annotations

import math

import pytest

from crosslink.drawing import (
    IT_GRADES,
    IT_MULTIPLES,
    IT_STEPS_MM,
    coarsest_grade,
    it_tolerance,
    tolerance_factor,
)
from crosslink.errors import InvalidParameterError

#: The standard's rounding and its ×10 rule against the unrounded formula [–].
FORMULA_REL = 0.05
#: Plus the rounding unit at the smallest values [m] (1 µm).
FORMULA_ABS = 1e-6
#: The middle of each size step [m].
MIDDLES = [((IT_STEPS_MM[k - 1] if k else 0) + top) / 2 * 1e-3 for k, top in
           enumerate(IT_STEPS_MM)]  # fmt: skip


@pytest.mark.parametrize(("grade", "microns"), [(7, 21), (9, 52), (11, 130)])
def test_the_issue_s_examples_for_18_to_30_mm(grade, microns):
    assert it_tolerance(0.025, grade) == pytest.approx(microns * 1e-6, rel=1e-12)


def test_the_tolerance_factor_is_the_standard_s_formula():
    d = math.sqrt(18 * 30)  # the 18–30 mm step
    assert tolerance_factor(0.025) == pytest.approx((0.45 * d ** (1 / 3) + 0.001 * d) * 1e-6,
                                                    rel=1e-12)  # fmt: skip
    assert tolerance_factor(0.002) == pytest.approx(
        (0.45 * math.sqrt(3) ** (1 / 3) + 0.001 * math.sqrt(3)) * 1e-6, rel=1e-12)  # fmt: skip


@pytest.mark.parametrize("size", MIDDLES[1:])
@pytest.mark.parametrize("grade", IT_GRADES)
def test_every_tabled_value_above_3_mm_follows_the_formula(size, grade):
    formula = IT_MULTIPLES[grade] * tolerance_factor(size)
    assert abs(it_tolerance(size, grade) - formula) <= FORMULA_REL * formula + FORMULA_ABS


@pytest.mark.parametrize("size", MIDDLES)
def test_grades_grow_and_every_fifth_is_ten_times(size):
    values = [it_tolerance(size, g) for g in IT_GRADES]
    assert values == sorted(values)
    assert len(set(values)) == len(values)
    for g in range(6 if size != MIDDLES[1] else 7, 10):
        assert it_tolerance(size, g + 5) == pytest.approx(10 * it_tolerance(size, g), rel=1e-12)


def test_step_limits_belong_to_the_lower_step():
    # "over 18 up to and including 30": 30 mm is in 18–30, 30.001 mm in 30–50.
    assert it_tolerance(0.030, 7) == pytest.approx(21e-6)
    assert it_tolerance(0.030001, 7) == pytest.approx(25e-6)
    assert it_tolerance(0.5, 7) == pytest.approx(63e-6)


@pytest.mark.parametrize("size", [0.0, -0.01, 0.5001, math.inf, math.nan])
def test_sizes_outside_the_table_are_refused(size):
    with pytest.raises(InvalidParameterError, match=r"size = .* 500\] mm"):
        it_tolerance(size, 7)


@pytest.mark.parametrize("grade", [4, 15, True, 7.5])
def test_grades_outside_5_to_14_are_refused(grade):
    with pytest.raises(InvalidParameterError, match="IT5 to IT14"):
        it_tolerance(0.02, grade)


def test_the_coarsest_grade_is_the_last_that_fits():
    # 20 mm: IT9 = 52 µm (±26), IT10 = 84 µm (±42).
    assert coarsest_grade(0.02, 30e-6) == 9
    assert coarsest_grade(0.02, 42e-6) == 10
    assert coarsest_grade(0.02, 1.0) == 14
    assert coarsest_grade(0.02, 1e-6) is None
