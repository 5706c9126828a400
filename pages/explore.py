"""Explore: move the sliders, see every worst-case run, the MPP and the ellipses."""

import streamlit as st

from dashboard import compute, legacy, sidebar, style, views
from dashboard import params as P

legacy.leave()
with sidebar.settings() as inputs:
    st.title("Explore")
    st.caption(
        "Every worst-case run of each section (all 2ⁿ combinations of its parameters at μ ± Kσ), "
        "the Most Probable Point (MPP, their mean), the target and the performance ellipse. "
        "Coordinates are relative to the target, in millimetres."
    )

    if views.need_valid_inputs(inputs):
        with st.spinner("Integrating the worst-case runs…"):
            result = views.computed(
                lambda: compute.study(inputs.sections, inputs.case, inputs.options)
            )
        views.show_warnings(result)
        left, right = st.columns(2)
        overlay = P.page_flag(left, P.OVERLAY)
        equal_axes = P.page_flag(right, P.EQUAL_AXES)
        style.chart(
            st,
            compute.end_effector(
                tuple(inputs.sections.items()), inputs.case, inputs.options, overlay, equal_axes
            ),
            "fig_end_effector",
        )

        names = [r.section_name for r in result.results]
        mpd = [r.measures.mpd for r in result.results]
        area = [r.measures.area for r in result.results]
        best_mpd = names[mpd.index(min(mpd))].replace("_", " ")
        col1, col2 = st.columns(2)
        col1.metric("Least MPD", f"{min(mpd) * 1e3:.4g} mm", help=f"{best_mpd}")
        col1.caption(f"best: **{best_mpd}**")
        col2.metric("Least ellipse area", f"{min(area) * 1e6:.4g} mm²")
        col2.caption(f"best: **{names[area.index(min(area))].replace('_', ' ')}**")
        names = tuple(names)
        style.chart(
            col1, compute.bars(names, tuple(mpd), "Most Probable Distance", "MPD [mm]", scale=1e3),
            "fig_mpd",
        )  # fmt: skip
        style.chart(
            col2,
            compute.bars(names, tuple(area), "Performance-ellipse area", "area [mm²]", scale=1e6),
            "fig_area",
        )

        st.subheader("Results")
        table = views.results_table(result)
        st.dataframe(
            table,
            hide_index=True,
            key="results_table",
            column_config={
                c: st.column_config.NumberColumn(format="%.4g") for c in table.columns if "[" in c
            },
        )
        st.caption(
            f"{sum(r.n_runs for r in result.results)} runs. The CSV files are computed in one "
            "batch exactly as the command line does, so they match `crosslink study` / "
            "`crosslink runs` byte for byte; the numbers on screen agree with them to about "
            "1e-12."
        )
        sections, case, options = inputs.sections, inputs.case, inputs.options
        views.download_buttons(
            lambda: views.export_study(sections, case, options), "crosslink-explore"
        )
