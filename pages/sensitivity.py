"""Sensitivity: how strongly the inertia matrix reacts to each section dimension."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()

import dataclasses
from typing import cast

import pandas as pd
import streamlit as st

import crosslink
from crosslink.export import table_csv
from crosslink.figures import sensitivity_figure
from dashboard import arms, compute, sidebar, style, views
from dashboard import params as P

with sidebar.settings() as inputs:
    st.title("Sensitivity")
    st.markdown(
        "The paper measures how sensitive the link's **pseudo-inertia matrix J** is to its "
        "dimensions. **TI = J₂₂ + J₃₃** is the sum of the section's inertias; **K = trace J** the "
        "sum of J's eigenvalues. Each normalised sensitivity **cᵢ = aᵢ ∂K/∂aᵢ** says how much K "
        "changes for a given *relative* change of dimension aᵢ (a 1 % error in aᵢ changes K by "
        "about cᵢ/100). Their vector length **L = √Σcᵢ²** summarises them: **a smaller L means the "
        "section's inertia is less sensitive to manufacturing errors in its dimensions.** The "
        "derivatives are exact (complex step)."
    )

    if views.need_valid_inputs(inputs):
        # valid (views.need_valid_inputs); cast, as no assert reaches the lambda below
        case = cast(crosslink.Case, inputs.case)
        include = P.page_flag(st, P.SENS_LENGTH)
        options = dataclasses.replace(
            cast(crosslink.StudyOptions, inputs.options), include_length_sensitivity=include
        )
        table = views.computed(lambda: compute.sensitivity_table(inputs.sections, case, options))
        names_shown = {"TI": "TI [kg·m²]", "K": "K = trace J", "eigenvalue_sum": "Σ eigenvalues"}
        shown = (
            table.drop(columns=["payload_mass"])
            .assign(section=table["section"].str.replace("_", " "))
            .rename(columns=names_shown)
        )
        # A dimension a section does not have is blank, not "None": those columns as text.
        for c in shown.columns[1:]:
            if cast(pd.Series, shown[c]).isna().any():
                shown[c] = [f"{v:.5g}" if pd.notna(v) else "" for v in shown[c]]
        st.dataframe(
            shown,
            hide_index=True,
            key="sensitivity_table",
            column_config={c: st.column_config.NumberColumn(format="%.5g")
                           for c in shown.columns[1:] if shown[c].dtype.kind == "f"},
        )  # fmt: skip
        st.caption(
            "K = trace J adds the link's second moments of mass [kg·m²] and its mass [kg], as "
            "the paper defines it; c_i = a_i ∂K/∂a_i and L = √Σc_i² carry the same mixed unit. "
            "The CSV keeps the command line's column names (TI, K, eigenvalue_sum)."
        )
        names = list(table["section"])
        kinds = [inputs.sections[n].kind for n in names]
        views.inertia_bars(names, table["TI"], table["L"], key="sensitivity", kinds=kinds)
        style.chart(st, sensitivity_figure(table), "fig_coefficients")
        st.download_button(
            "Sensitivity table (CSV)",
            icon=":material/download:",
            data=table_csv(table),
            file_name="crosslink-sensitivity.csv",
            mime="text/csv",
            help="The same file `crosslink sensitivity` writes.",
        )
        if inputs.arm is not None:
            arm = inputs.arm
            st.subheader(f"Each link of the {arm.n}-link arm")
            st.caption(
                "The same measures for every link of the arm (*Arm* in the sidebar), with each "
                "section on link 1 in turn: each link's own J, with its own length and density; "
                "the payload counts in the last link's J₄₄ only."
            )
            links = arms.sensitivity_table(arm, inputs.sections, case, options)
            per_link = (
                links.drop(columns=["payload_mass"])
                .assign(
                    arm=links["arm"].str.replace("_", " "),
                    section=links["section"].str.replace("_", " "),
                )
                .rename(columns={"arm": "section on link 1", **names_shown})
            )
            for c in per_link.columns[3:]:
                if cast(pd.Series, per_link[c]).isna().any():
                    per_link[c] = [f"{v:.5g}" if pd.notna(v) else "" for v in per_link[c]]
            st.dataframe(per_link, hide_index=True, key="arm_sensitivity_table",
                         column_config={c: st.column_config.NumberColumn(format="%.5g")
                                        for c in per_link.columns[3:]
                                        if per_link[c].dtype.kind == "f"})  # fmt: skip
            st.download_button(
                "Per-link sensitivity (CSV)", icon=":material/download:",
                data=table_csv(links), file_name="crosslink-arm-sensitivity.csv",
                mime="text/csv", key="dl_arm_sensitivity",
                help="The same file `crosslink sensitivity --design` of the arm's design file "
                "(Explore) writes.",
            )  # fmt: skip
