"""Hypothesis fuzzing of the core's validation.

Whatever a user passes, the core either runs and returns finite results, or raises
crosslink's own error (never a TypeError, a ZeroDivisionError, a NaN in a table, ...).
"""

import math

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import crosslink

anything = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-3, 3),
    st.integers(-10, 10),
    st.booleans(),
    st.none(),
    st.text(max_size=4),
)


@st.composite
def inputs(draw):
    """Raw keyword arguments for a Case, Tolerances and StudyOptions: valid values, with
    (most of the time) one of them replaced by anything at all."""
    case = {
        "motion_time": draw(st.floats(0.05, 5.0)),
        "payload_mass": draw(st.floats(0, 20)),
        "gravity": draw(st.sampled_from([0.0, 9.81, draw(st.floats(0, 30))])),
        "theta_final": draw(st.floats(-3, 3)),
    }
    bands = {k: sorted([draw(st.floats(-0.02, 0.02)), draw(st.floats(-0.02, 0.02))])
             for k in ("dimension", "length", "torque")}  # fmt: skip
    levels = {"sigma_level": draw(st.floats(0.5, 6)), "worst_case_level": draw(st.floats(0.5, 6))}
    options = {
        "link_length": draw(st.floats(0.05, 3.0)),
        "density": draw(st.floats(100, 20000)),
        "in_plane_axis": draw(st.sampled_from(["height", "width"])),
        "torque_error": draw(st.sampled_from(["relative", "peak"])),
        "covariance": draw(st.sampled_from(["sample", "population"])),
        "ellipse_scale": draw(st.floats(0.5, 5)),
    }
    groups = [case, levels, options, bands]
    poisoned = draw(st.integers(0, 9)) < 7
    if poisoned:  # poison one input
        group = draw(st.sampled_from(groups))
        key = draw(st.sampled_from(sorted(group)))
        bad = draw(anything)
        if group is bands:
            group[key] = [bad, group[key][1]] if draw(st.booleans()) else [group[key][0], bad]
        else:
            group[key] = bad
    return case, bands, levels, options, poisoned


#: A peak stress below which yield / stress may overflow to inf [Pa] (yield ≤ 1e9 Pa).
OVERFLOWING_STRESS = 1e9 / 1e308


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(inputs(), st.sampled_from(list(crosslink.PAPER_SECTIONS)))
def test_any_input_runs_finite_or_raises_a_crosslink_error(raw, section):
    case_kw, bands_kw, levels_kw, options_kw, poisoned = raw
    try:
        case = crosslink.Case(**case_kw)
        bands = {k: crosslink.Band(*v) for k, v in bands_kw.items()}
        tolerances = crosslink.Tolerances(**bands, **levels_kw)
        options = crosslink.StudyOptions(
            tolerances=tolerances, solver=crosslink.SolverOptions(time_limit=30.0), **options_kw
        )
        result = crosslink.run_study([section], {"fuzz": case}, options)
    except crosslink.CrosslinkError as err:
        refused = err
    else:
        refused = None
    if refused is not None:
        # Only a poisoned input may be refused: every input drawn from the valid ranges
        # must run (a check that raised for everything would otherwise pass).
        assert poisoned, f"a valid input was refused: {refused}"
        event(f"rejected: {type(refused).__name__}")
        return
    event("ran")
    row = result.to_dataframe().iloc[0]
    for name, value in row.items():
        if isinstance(value, float) and name != "max_mahalanobis":
            if name == "safety_factor" and row["peak_stress"] < OVERFLOWING_STRESS:
                # an unloaded link (no motion, no gravity), or one so lightly loaded
                # (θf = 7e-307 rad, no gravity: a find of this test) that yield / stress
                # overflows
                assert value == math.inf or math.isfinite(value)
                continue
            assert math.isfinite(value), (name, value)
    assert result.runs_dataframe()[["end_x", "end_y"]].notna().all().all()
