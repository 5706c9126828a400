"""Stiffness and strength: the link as an elastic beam, beside its rigid-body accuracy."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()

import math
from typing import cast

import pandas as pd
import streamlit as st

import crosslink
from dashboard import compute, sidebar, style, views
from dashboard import params as P

with sidebar.settings() as inputs:
    st.title("Stiffness and strength")
    st.markdown(
        "What a link's cross section is chosen for in practice. Each link is an "
        "**Euler–Bernoulli cantilever**, clamped at the joint, with the payload at its tip, "
        "bending in the plane of motion (its material's E and yield strength: Conventions). "
        "Its **static deflection** under its weight and the payload, its **peak root bending "
        "moment** over the motion (gravity and the inertial load of the trajectory) with the "
        "peak stress and the **safety factor** to yield, and its **first natural frequency** "
        "with the payload — beside the rigid-body MPD and ellipse area of the worst-case study. "
        "Ignored: shear deformation, rotary inertia in the vibration, the deflection's effect "
        "on the motion (see the model guide's *The link as a beam*, `docs/guide/model.md`)."
    )

    if views.need_valid_inputs(inputs):
        # valid (views.need_valid_inputs); cast, as no assert reaches the lambdas below
        sections = inputs.sections
        case = cast(crosslink.Case, inputs.case)
        options = cast(crosslink.StudyOptions, inputs.options)
        views.affordable_study(sections, case, options)
        with st.spinner("Integrating the worst-case runs…"):
            result = views.computed(lambda: compute.study(sections, case, options))
        views.show_warnings(result)
        left, right = st.columns(2)
        pose = P.page_choice(left, P.POSE)
        factor = P.page_number(right, P.EXAGGERATION)
        bars, shape = compute.stiffness_charts(
            tuple(sections.items()), case, options, pose, factor or None
        )
        if shape is None:
            st.info(
                "No static deflection to draw: without gravity (or with the arm vertical) "
                "nothing loads the link at rest. The inertial loads of the motion are in the "
                "peak root moment and the safety factor below.",
                icon=":material/info:",
            )
        else:
            style.chart(st, shape, "fig_deflection")
            st.caption(
                "Dashed: the rigid link. The legend gives each link's true tip deflection; the "
                "drawing magnifies every deflection by the same factor (0 above: the factor "
                "that draws the largest at about a sixth of the link)."
            )
        if options.elastic:
            st.caption(
                "Elastic link is on (Conventions): every run's end point on the other pages "
                "includes its own link's static deflection at the end of the motion."
            )
        for k in range(0, len(bars), 2):
            col1, col2 = st.columns(2)
            style.chart(col1, bars[k], f"fig_beam_{k}")
            style.chart(col2, bars[k + 1], f"fig_beam_{k + 1}")

        st.subheader("Beam measures")
        table = pd.DataFrame(
            {
                "section": [r.section_name.replace("_", " ") for r in result.results],
                "family": [r.section.label for r in result.results],
                "mass [kg]": [r.beam.mass for r in result.results],
                "EI [N·m²]": [r.beam.bending_stiffness for r in result.results],
                "deflection at θf [mm]": [r.beam.static_deflection * 1e3 for r in result.results],
                "deflection, horizontal [mm]": [
                    r.beam.worst_static_deflection * 1e3 for r in result.results
                ],
                "peak root moment [N·m]": [r.beam.peak_root_moment for r in result.results],
                "peak stress [MPa]": [r.beam.peak_stress / 1e6 for r in result.results],
                "safety factor [–]": [r.beam.safety_factor for r in result.results],
                "f₁ [Hz]": [r.beam.first_frequency for r in result.results],
                "f₁·T [–]": [r.beam.frequency_ratio for r in result.results],
                "MPD [mm]": [r.measures.mpd * 1e3 for r in result.results],
            }
        )
        views.numbers_table(table, "beam_table")
        slow = [style.name(r.section_name) for r in result.results if not r.beam.quasi_static]
        ratio = min(r.beam.frequency_ratio for r in result.results)
        if slow:
            st.warning(
                f"**{', '.join(slow)}**: f₁·T below 10 (lowest {ratio:.3g}), so the move excites "
                "the link's vibration and the static reading of its deflection understates it; "
                "a flexible-link model is needed there.",
                icon=":material/warning:",
            )
        else:
            st.caption(
                f"f₁·T ≥ 10 for every link (lowest {ratio:.3g} natural periods per motion time): "
                "the move is slow against the links' vibration, so their quasi-static deflection "
                "is a sound reading (crosslink's stated criterion)."
            )
        if any(not math.isfinite(r.beam.safety_factor) for r in result.results):
            st.caption("A safety factor of inf: nothing loads that link (no motion, no gravity).")
        views.download_buttons(
            lambda: compute.study(sections, case, options), "crosslink-stiffness"
        )
