"""crosslink's dashboard: the Overview page and the navigation (run: streamlit run app.py)."""

# First, out of Streamlit's legacy mode (a fresh server's first run reruns here, before the
# pool starts: see dashboard/legacy.py); then the worker pool starts in the background
# (dashboard.workers imports only the standard library): its processes import the core on the
# other core while this script imports the rest; and the browser starts loading plotly.js
# (dashboard.livechart imports only Streamlit).
from dashboard import legacy, livechart, workers

legacy.leave()
workers.warm()
livechart.preload()

import math
from pathlib import Path
from typing import Any, cast

import pandas as pd
import streamlit as st

import crosslink
from crosslink import plain
from crosslink.export import study_csv
from crosslink.figures import case_bars_figure, sections_figure
from crosslink.paper import check_findings
from crosslink.verdict import candidates_of_study, verdict
from dashboard import compute, sidebar, style, views

# The icon is a file served by this server: a ":material/…:" icon would make every browser
# fetch it from fonts.gstatic.com (a request off the machine, and none on a closed network).
st.set_page_config(
    page_title="crosslink", page_icon=str(Path(__file__).parent / "dashboard" / "favicon.png"),
    layout="wide",
)


def first_verdict(box: Any, result: crosslink.StudyResult) -> None:
    """The verdict of the first case in full, then the other cases' choices in a line."""
    verdicts = {case: verdict(candidates_of_study([r for r in result.results
                                                   if r.case_name == case]))
                for case in result.case_names}  # fmt: skip
    first, *others = result.case_names
    views.show_verdict(box, verdicts[first], first)
    if others:
        chosen = {c: verdicts[c].chosen for c in others}
        box.caption("The other cases: " + "; ".join(
            f"case {c}: {style.name(name) if name else 'none stands out'}"
            for c, name in chosen.items()) + ". Explore gives each case's reasons.")  # fmt: skip


def overview() -> None:
    """The paper's study at a glance, under the conventions set in the sidebar."""
    with sidebar.settings() as inputs:
        st.title("crosslink: which cross section reaches its target best?")
        verdict_box = st.container()  # the answer first, once the study below has run
        st.markdown(
            "A one-link arm moves from 0 to θf along a quintic, driven **open loop** by the torque "
            "that inverse dynamics computes for the nominal arm. Its link's dimensions, its length "
            "and the motor torque are only known within tolerances, so the arm misses. The "
            "**worst-case technique** of Naveen & Rout (2017) runs every combination of the "
            "parameters at μ ± 3σ and measures how far the mean end point (**MPP**) lands from the "
            "target (**MPD**) and how wide the runs scatter (**3σ performance ellipse**). This "
            "page shows the paper's study — its six sections (Table 2) in its four cases (Table 3) "
            "— under the tolerances and conventions set in the sidebar. **Explore** lets you "
            "change the sections and the case."
        )
        sections = dict(crosslink.PAPER_SECTIONS)
        style.chart(st, sections_figure(sections), "fig_sections")
        st.caption(
            f"All six have (nearly) the same area, π·(20 mm)² = {crosslink.PAPER_AREA * 1e6:.1f}"
            " mm²; the hollow trapezoid's Table 2 values give 0.1 % less."
        )

        st.subheader("The four cases (Table 3)")
        st.dataframe(
            pd.DataFrame(
                [
                    {
                        "case": k,
                        "motion time T [s]": c.motion_time,
                        "payload [kg]": c.payload_mass,
                        "gravity [m/s²]": c.gravity,
                        "θ: 0 → θf [deg]": round(math.degrees(c.theta_final), 3),
                    }
                    for k, c in crosslink.PAPER_CASES.items()
                ]
            ),
            hide_index=True,
            key="cases_table",
        )

        if inputs.options is None:
            st.info("Fix the tolerance or convention marked in the sidebar to see the study.")
            return
        views.affordable(
            crosslink.cost.study_cost(None, None, inputs.options),
            lambda _, o: crosslink.cost.study_cost(None, None, o),
            crosslink.PAPER_CASES[1],
            inputs.options,
        )
        with st.spinner("Running the paper's study (672 runs)…"):
            # not None (returned above), which pyright does not carry into a lambda
            result = views.computed(
                lambda: compute.paper_study(cast(crosslink.StudyOptions, inputs.options))
            )
        first_verdict(verdict_box, result)
        table = result.to_dataframe()
        warned = sorted({r.case_name for r in result.results if r.validity.warning})
        for case in warned:
            example = next(r for r in result.results if r.case_name == case)
            st.warning(f"**Case {case}:** {example.validity.warning}", icon=":material/warning:")

        style.chart(
            st,
            case_bars_figure(
                table,
                "mpd",
                "MPD [mm]",
                scale=1e3,
                # the paper's 1-33 % differences, readable; from zero if one is 0 (no bands)
                relative=bool((table["mpd"] > 0).all()),
                title="Most Probable Distance per section (outlined: least)",
            ),
            "fig_mpd_cases",
        )
        style.chart(
            st,
            case_bars_figure(
                table,
                "area",
                "area [mm²]",
                scale=1e6,
                relative=bool((table["area"] > 0).all()),
                title="Ellipse area per section (outlined: least)",
            ),
            "fig_area_cases",
        )
        first = table[table["case"] == table["case"].iloc[0]]
        views.inertia_bars(first["section"], first["TI"], first["L"], key="overview")

        st.subheader("The paper's findings, under the current conventions")
        findings = check_findings(result)
        # Words, not ✅/❌: those print as empty boxes where no emoji font is installed.
        verdict = {True: "reproduced", False: "not reproduced", None: "not evaluated"}
        # One block per finding, its text wrapped (a table cut each claim to a line, and at
        # 390 px showed one column of it): the claim, our verdict, then our numbers.
        for f in findings:
            with st.container(border=True, key=f"finding_{f.key}"):
                st.markdown(f"**({f.key}) {verdict[f.reproduced]}.** The paper states: "
                            f"{plain.markdown(f.claim)}")  # fmt: skip
                st.caption(f"Our numbers: {plain.markdown(f.evidence)}")
        held = sum(f.reproduced is True for f in findings)
        st.caption(
            f"{held} of {len(findings)} findings reproduced. We report what our model gives "
            "and do not tune toward the paper; change the conventions in the sidebar to see "
            "which verdicts depend on them."
        )
        st.download_button(
            "Download the whole study (CSV)",
            data=study_csv(result),
            file_name="crosslink-paper-study.csv",
            mime="text/csv",
            key="dl_overview",
            icon=":material/download:",
            help="One row per section × case: MPP, MPD, covariance, ellipse, TI, K, L, warning — "
            "the same file `crosslink study` writes with these conventions.",
        )


pages = [
    st.Page(overview, title="Overview", icon=":material/home:", default=True),
    st.Page(
        "pages/explore.py", title="Explore", icon=":material/scatter_plot:", url_path="explore"
    ),
    st.Page(
        "pages/sensitivity.py",
        title="Sensitivity",
        icon=":material/straighten:",
        url_path="sensitivity",
    ),
    st.Page(
        "pages/stiffness.py",
        title="Stiffness",
        icon=":material/architecture:",
        url_path="stiffness",
    ),
    st.Page("pages/motion.py", title="Motion", icon=":material/animation:", url_path="motion"),
    st.Page("pages/design.py", title="Design", icon=":material/tune:", url_path="design"),
    st.Page(
        "pages/methods.py",
        title="Methods",
        icon=":material/stacked_line_chart:",
        url_path="methods",
    ),
]
st.navigation(pages).run()
