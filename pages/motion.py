"""Motion: the quintic trajectory, its torque, and the worst-case runs drifting open loop."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()

from typing import cast

import streamlit as st

import crosslink
from dashboard import armviews, compute, sidebar, style, views
from dashboard import params as P

with sidebar.settings() as inputs:
    st.title("Motion")
    st.caption(
        "Each joint follows a quintic from 0 to its final angle with zero velocity and "
        "acceleration at both ends. The nominal torque comes from inverse dynamics; each "
        "worst-case run applies its perturbed torque to its perturbed arm (**open loop**, unless "
        "PD control is chosen under *Arm*), so its angles drift from the plan."
    )

    if views.need_valid_inputs(inputs):
        if inputs.arm is not None:
            armviews.motion(inputs)
        else:
            names = list(inputs.sections)
            name = st.selectbox(
                "Section", names, key="motion_section", format_func=lambda n: n.replace("_", " ")
            )
            # valid (views.need_valid_inputs); cast, as no assert reaches the lambda below
            case = cast(crosslink.Case, inputs.case)
            options = cast(crosslink.StudyOptions, inputs.options)
            views.affordable_study({name: inputs.sections[name]}, case, options)
            deviation = P.page_number(st, P.DEVIATION)
            with st.spinner("Integrating the runs' time histories…"):
                motion, animation = views.computed(
                    lambda: compute.motion_charts(
                        name, inputs.sections[name], case, options, deviation
                    )
                )
            style.chart(st, motion, "fig_motion")
            st.subheader("Animation")
            style.chart(st, animation, "fig_animation")
