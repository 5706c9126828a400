"""Design: which tolerance matters, which dimensions are best, how loose each may be."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()

import streamlit as st

from dashboard import design, sidebar, views
from dashboard import params as P

with sidebar.settings() as inputs:
    st.title("Design: which tolerance, which dimensions, how loose")
    st.markdown(
        "The designer's next questions, for the arm in the sidebar (its links, control, "
        "case and conventions). Each run takes seconds to a minute in a process of its own, "
        "so the other pages (and everyone else on this server) keep answering while it runs; "
        "its progress shows above the tabs, where it can be stopped."
    )
    # before the inputs' check: a run already on stays in sight, and stoppable, while an
    # input is being fixed (it computes from the settings it was started with)
    design.progress_panel()
    if views.need_valid_inputs(inputs):
        ctx = design.context(inputs)
        st.caption(f"The questions are asked of {ctx.arm_words()}.")
        # bound to the URL: the open tab survives the reruns a run's end causes, and only
        # the open one is drawn
        tab = P.DESIGN_TAB
        tabs = st.tabs(tab.options, default=tab.default, key=tab.key, bind="query-params")
        for container, draw in zip(tabs, design.TABS, strict=True):
            if container.open:
                with container:
                    draw(ctx)
