"""Methods: what the worst case, Monte Carlo, Sobol', unscented and first order each say."""

# Out of Streamlit's legacy mode before anything heavy is imported: on a fresh server's
# first run this page runs alone and reruns at once (dashboard/legacy.py).
from dashboard import legacy

legacy.leave()


from typing import cast

import numpy as np
import pandas as pd
import streamlit as st

from crosslink.export import table_csv
from crosslink.figures import convergence_figure, methods_figure
from crosslink.propagation import METHODS, convergence_row, fraction_inside, probability_within
from dashboard import armviews, sidebar, style, views
from dashboard import params as P

with sidebar.settings() as inputs:
    st.title("Methods")
    st.markdown(
        "The paper runs the 2ⁿ worst-case corners because it calls Monte Carlo *computationally "
        "intensive*. Here every method works on the same arm, bands and conventions. Each "
        "parameter is normal, centred in its band, with σ = half-width / σ-level. For a response "
        "that is linear in the parameters the worst-case corners at ±3σ give **3² = 9 times** the "
        "covariance of the statistical methods (3 times the ellipse's axes, 9 times its area), and "
        "their MPD — a second-order effect — is about 9 times the statistical mean shift."
    )

    if views.need_valid_inputs(inputs):
        arm = inputs.arm
        if arm is not None:
            st.markdown(armviews.describe(arm))
        names = list(inputs.sections)
        left, mid, right = st.columns(3)
        name = left.selectbox("Section" if arm is None else "Section on link 1", names,
                              key="methods_section",
                              format_func=lambda n: n.replace("_", " "))  # fmt: skip
        samples = int(mid.select_slider(P.SAMPLES.label, options=P.SAMPLES.options,
                                        value=P.SAMPLES.default, key=P.SAMPLES.key,
                                        bind="query-params"))  # fmt: skip
        seed = right.number_input(P.SEED.label, int(P.SEED.low), int(P.SEED.high),
                                  int(P.SEED.default), key=P.SEED.key,
                                  bind="query-params")  # fmt: skip
        methods = st.multiselect("Methods", list(METHODS), default=list(METHODS), key="methods")
        views.affordable_methods(inputs, name, methods, samples)
        results = views.method_results(inputs, name, methods, samples, int(seed))
        if results:
            for r in results:
                if r.warning:
                    st.warning(f"**{r.method}:** {views.in_mm(r.warning)}",
                               icon=":material/warning:")  # fmt: skip
            style.chart(st, methods_figure(results), "fig_methods")
            table = pd.DataFrame([r.row() for r in results])
            shown = pd.DataFrame({
                "method": table["method"], "runs": table["n_runs"],
                "MPD [mm]": table["mpd"] * 1e3,
                # a dash and the reason, not "None": only sampling has a standard error
                "± SE of MPP [mm]": [f"{v * 1e3:.4g}" if v is not None and v == v else
                                     "— (not sampled)" for v in table["mpp_std_error"]],
                "semi-major [mm]": table["semi_major"] * 1e3,
                "semi-minor [mm]": table["semi_minor"] * 1e3, "area [mm²]": table["area"] * 1e6,
                "time [s]": table["seconds"],
            })  # fmt: skip
            st.dataframe(shown, hide_index=True, key="methods_table",
                         column_config={c: st.column_config.NumberColumn(format="%.4g")
                                        for c in shown.columns
                                        if "[" in c and not c.startswith("±")})  # fmt: skip
            by_method = {r.method: r for r in results}
            sample = by_method.get("monte-carlo") or by_method.get("sobol")
            if sample is not None:
                points = cast(np.ndarray, sample.points)  # a sampling method's: never None
                st.subheader("What the samples say")
                col1, col2 = st.columns(2)
                if "worst-case" in by_method:
                    inside = fraction_inside(points, by_method["worst-case"].measures)
                    col1.metric(f"{sample.method} points inside the worst-case ellipse",
                                "–" if inside is None else f"{inside:.2%}")  # fmt: skip
                eps_mm = col2.number_input(P.EPSILON.label, P.EPSILON.low, P.EPSILON.high,
                                           P.EPSILON.default, key=P.EPSILON.key,
                                           bind="query-params")  # fmt: skip
                p, lo, hi = probability_within(points, sample.measures.target, eps_mm / 1e3)
                col2.metric(f"P(|end − target| ≤ {eps_mm:g} mm)", f"{p:.2%}",
                            help=f"95 % Wilson interval {lo:.2%} – {hi:.2%}, "
                                 f"from {sample.n_runs:,} {sample.method} samples")  # fmt: skip
                col2.caption(f"95 % confidence interval: {lo:.2%} – {hi:.2%}")
            st.download_button(
                "Methods table (CSV)", icon=":material/download:", data=table_csv(table),
                file_name="crosslink-methods.csv",
                mime="text/csv", help="The same columns as `crosslink study --method ...`.",
            )  # fmt: skip

        st.subheader("Monte Carlo convergence")
        st.caption("The MPD and the ellipse area estimated from N samples, with ±1 standard error. "
                   "An MPD inside its error bar is noise.")  # fmt: skip
        sizes = [2**k for k in range(8, 17) if 2**k <= samples]
        rows = []
        bar = st.progress(0.0, text="Sampling…")
        for k, n in enumerate(sizes):
            rows.append(convergence_row(views.method_result(inputs, name, "monte-carlo", n,
                                                            int(seed))))  # fmt: skip
            bar.progress((k + 1) / len(sizes), text=f"N = {n:,}")
        bar.empty()
        if rows:
            conv = pd.DataFrame(rows)
            style.chart(st, convergence_figure(conv), "fig_convergence")
            st.download_button("Convergence (CSV)", icon=":material/download:",
                               data=table_csv(conv), file_name="crosslink-convergence.csv",
                               mime="text/csv")  # fmt: skip
