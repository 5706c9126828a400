"""Explore, Motion and Methods for an arm of two or three links, or under feedback.

Link 1 takes each of the sidebar's sections in turn, the other links fixed
(:func:`crosslink.multilink.compare_link_sections`): what the paper's six-section comparison
means for a longer arm. The one-link arm in open loop keeps the pages as they are.
"""

from __future__ import annotations

import math

import pandas as pd
import streamlit as st

from crosslink import plain
from crosslink.designfile import write_arm_design
from crosslink.export import table_csv
from crosslink.multilink import arm_table
from crosslink.verdict import candidates_of_arms, verdict

from . import compute, style, views
from . import params as P
from .arms import ArmInputs
from .sidebar import Inputs

MM, MM2 = 1e3, 1e6


def describe(arm: ArmInputs) -> str:
    """One sentence on the arm: its links, targets and control."""
    others = "; ".join(
        f"link {k}: {plain.markdown(arm.name_of(k).replace('_', ' '))}, {link.length:g} m, "
        f"joint {k} to "
        f"{math.degrees(q):g}°"
        for k, (link, q) in enumerate(zip(arm.others, arm.targets[1:], strict=True), 2)
    )
    ctrl = arm.control
    feed = "with" if ctrl.feedforward else "without"
    drive = ("**open loop** (the paper's drive)" if ctrl.kind == "open-loop" else
             f"**PD control** at {ctrl.bandwidth / (2 * math.pi):g} Hz, ζ = {ctrl.damping:g}, "
             f"{feed} the nominal torque as feed-forward")  # fmt: skip
    links = f"A **{arm.n}-link arm**" if arm.n > 1 else "The **one-link arm**"
    return (f"{links}, driven {drive}. Link 1 takes each section in turn, joint 1 goes to "
            f"θf{'; ' + others if others else ''} (set under *Arm* in the sidebar).")  # fmt: skip


def _warnings(results: dict) -> None:
    """One notice for every section whose ellipse does not describe its runs."""
    warned = [name for name, r in results.items() if r.validity.warning]
    if warned:
        first = results[warned[0]].validity.warning
        names = ", ".join(style.name(n) for n in warned)
        st.warning(f"**{names}**: {first}", icon=":material/warning:")


def results_table(table: pd.DataFrame) -> pd.DataFrame:
    """The arm table in display units, one row per section on link 1."""
    return pd.DataFrame({
        "section on link 1": table["section"].str.replace("_", " "),
        "runs": table["n_runs"],
        "MPD [mm]": table["mpd"] * MM,
        "semi-major [mm]": table["semi_major"] * MM,
        "semi-minor [mm]": table["semi_minor"] * MM,
        "minor / major [–]": table["axis_ratio"],
        "area [mm²]": table["area"] * MM2,
        "ellipse holds all runs": table["encloses_all"],
        "warning": table["warning"].where(table["warning"] == "", "see warning above"),
    })  # fmt: skip


def explore(inputs: Inputs) -> None:
    """Explore for the arm: every section's tip runs, MPP and ellipse, bars and table."""
    arm, case, options = inputs.arm, inputs.case, inputs.options
    assert arm is not None
    assert case is not None
    assert options is not None
    st.markdown(describe(arm))
    views.affordable_arm(inputs, sum(views.corners(inputs, s) for s in inputs.sections.values()))
    with st.spinner("Integrating the arm's worst-case runs…"):
        results = views.computed(lambda: compute.arm_study(arm, inputs.sections, case, options))
    views.show_verdict(st, verdict(candidates_of_arms(results)))
    _warnings(results)
    left, right = st.columns(2)
    overlay = P.page_flag(left, P.OVERLAY)
    equal_axes = P.page_flag(right, P.EQUAL_AXES)
    end_effector, close_up, mpd_bars, area_bars = compute.arm_explore_charts(
        arm, tuple(inputs.sections.items()), case, options, overlay, equal_axes
    )
    style.chart(st, end_effector, "fig_end_effector")
    style.chart(st, close_up, "fig_mpp")
    names = list(results)
    mpd = [r.measures.mpd for r in results.values()]
    area = [r.measures.area for r in results.values()]
    sizes = [r.section.properties.area for r in results.values()]
    col1, col2 = st.columns(2)
    views.least_metric(col1, "Least MPD", names, mpd, sizes, MM, "mm")
    views.least_metric(col2, "Least ellipse area", names, area, sizes, MM2, "mm²")
    style.chart(col1, mpd_bars, "fig_mpd")
    style.chart(col2, area_bars, "fig_area")

    st.subheader("Results")
    table = arm_table(results)
    views.numbers_table(results_table(table), "results_table")
    st.caption(
        "minor / major: the ellipse's semi-minor over its semi-major axis (the paper expects "
        f"it to grow with more links). {sum(len(r.levels) for r in results.values()):,} runs; "
        "the CSV is `crosslink study --design` of the design file, byte for byte."
    )
    csv_col, toml_col, _ = st.columns(3)
    csv_col.download_button(
        "Results table (CSV)", data=table_csv(table), file_name="crosslink-arm.csv",
        mime="text/csv", key="dl_arm", on_click="ignore", icon=":material/download:",
        help="The same file `crosslink study --design crosslink-arm.toml --out FILE` writes.",
    )  # fmt: skip
    toml_col.download_button(
        "Design file (TOML)", data=lambda: design_text(inputs), file_name="crosslink-arm.toml",
        mime="application/toml", key="dl_arm_design", on_click="ignore",
        icon=":material/download:",
        help="This arm, its sections, motion, control and every setting, in SI.",
    )  # fmt: skip


def design_text(inputs: Inputs) -> str:
    """The design file (TOML) of the page's arm and sections: the command line's input."""
    arm, case, options = inputs.arm, inputs.case, inputs.options
    assert arm is not None
    assert case is not None
    assert options is not None
    first = next(iter(inputs.sections.values()))
    return write_arm_design(arm.arm(first, case, options), arm.motion(case), options,
                            arm.control, inputs.sections)  # fmt: skip


def _section_choice(inputs: Inputs, key: str) -> str:
    return st.selectbox("Section on link 1", list(inputs.sections), key=key,
                        format_func=lambda n: n.replace("_", " "))  # fmt: skip


def motion(inputs: Inputs) -> None:
    """Motion for the arm: each joint's angle with the runs' band, and the animation."""
    arm, case, options = inputs.arm, inputs.case, inputs.options
    assert arm is not None
    assert case is not None
    assert options is not None
    st.markdown(describe(arm))
    name = _section_choice(inputs, "motion_section")
    deviation = P.page_number(st, P.DEVIATION)
    views.affordable_arm(inputs, views.corners(inputs, inputs.sections[name]))
    with st.spinner("Integrating the runs' time histories…"):
        charts = views.computed(lambda: compute.arm_motion_charts(
            arm, inputs.sections[name], case, options, deviation))  # fmt: skip
    style.chart(st, charts[0], "fig_motion")
    st.subheader("Animation")
    style.chart(st, charts[1], "fig_animation")
