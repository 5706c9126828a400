"""Explore: move the sliders, see every worst-case run, the MPP and the ellipses."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()

import streamlit as st

from crosslink.verdict import candidates_of_study, verdict
from dashboard import armviews, compute, sidebar, style, views
from dashboard import params as P


def one_link(inputs: sidebar.Inputs) -> None:
    """The paper's one-link arm: every section in one batch, as `crosslink study`."""
    sections, case, options = inputs.sections, inputs.case, inputs.options
    assert case is not None  # valid: views.need_valid_inputs
    assert options is not None
    views.affordable_study(sections, case, options)
    with st.spinner("Integrating the worst-case runs…"):
        result = views.computed(lambda: compute.study(sections, case, options))
    views.show_verdict(st, verdict(candidates_of_study(result.results)))
    views.show_warnings(result)
    left, right = st.columns(2)
    overlay = P.page_flag(left, P.OVERLAY)
    equal_axes = P.page_flag(right, P.EQUAL_AXES)
    end_effector, close_up, mpd_bars, area_bars = compute.explore_charts(
        tuple(sections.items()), case, options, overlay, equal_axes
    )
    style.chart(st, end_effector, "fig_end_effector")
    st.caption(
        "The MPD is tens of micrometres and the ellipses tens of millimetres: on the panels "
        "above, each MPP (×) sits under the target's star. The close-up below draws them at "
        "their own scale."
    )
    style.chart(st, close_up, "fig_mpp")

    names = [r.section_name for r in result.results]
    mpd = [r.measures.mpd for r in result.results]
    area = [r.measures.area for r in result.results]
    sizes = [r.section.properties.area for r in result.results]
    col1, col2 = st.columns(2)
    views.least_metric(col1, "Least MPD", names, mpd, sizes, 1e3, "mm")
    views.least_metric(col2, "Least ellipse area", names, area, sizes, 1e6, "mm²")
    style.chart(col1, mpd_bars, "fig_mpd")
    style.chart(col2, area_bars, "fig_area")

    st.subheader("Results")
    table = compute.results_table(sections, case, options)
    views.numbers_table(table, "results_table")
    st.caption(
        f"{sum(r.n_runs for r in result.results)} runs, integrated in one batch exactly as "
        "the command line does: the numbers and the CSV files match `crosslink study` / "
        "`crosslink runs` for these settings byte for byte."
    )
    views.download_buttons(lambda: compute.study(sections, case, options), "crosslink-explore")


with sidebar.settings() as inputs:
    st.title("Explore")
    st.caption(
        "Every worst-case run of each section (all 2ⁿ combinations of its parameters at μ ± Kσ), "
        "the Most Probable Point (MPP, their mean), the target and the performance ellipse. "
        "Coordinates are relative to the target, in millimetres."
    )

    if views.need_valid_inputs(inputs):
        if inputs.arm is not None:
            armviews.explore(inputs)
        else:
            one_link(inputs)
