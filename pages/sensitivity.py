"""Sensitivity: how strongly the inertia matrix reacts to each section dimension."""

import dataclasses

import streamlit as st

from crosslink.export import table_csv
from crosslink.figures import sensitivity_figure
from dashboard import compute, legacy, sidebar, style, views
from dashboard import params as P

legacy.leave()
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
        include = P.page_flag(st, P.SENS_LENGTH)
        options = dataclasses.replace(inputs.options, include_length_sensitivity=include)
        table = views.computed(
            lambda: compute.sensitivity_table(inputs.sections, inputs.case, options)
        )
        shown = table.drop(columns=["payload_mass"]).assign(
            section=table["section"].str.replace("_", " ")
        )
        st.dataframe(
            shown,
            hide_index=True,
            key="sensitivity_table",
            column_config={
                "TI": st.column_config.NumberColumn("TI [kg·m²]", format="%.5g"),
                "K": st.column_config.NumberColumn("K [kg·m² + kg]", format="%.5g"),
            },
        )
        names = list(table["section"])
        views.inertia_bars(names, table["TI"], table["L"], key="sensitivity")
        style.chart(st, sensitivity_figure(table), "fig_coefficients")
        st.download_button(
            "⬇ Sensitivity table (CSV)",
            data=table_csv(table),
            file_name="crosslink-sensitivity.csv",
            mime="text/csv",
            help="The same file `crosslink sensitivity` writes.",
        )
