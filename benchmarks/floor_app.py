"""Streamlit's floor on this machine: one slider and one small Plotly chart, nothing else.

:mod:`benchmarks.bench_browser` (``--floor``) serves it with the same Streamlit, the same
``.streamlit/config.toml`` and the same browser as the dashboard, and times it the same
way: whatever the dashboard takes beyond this app's times is the dashboard's own.

    streamlit run benchmarks/floor_app.py
"""

import plotly.graph_objects as go
import streamlit as st

payload = st.slider("Payload m_p [kg]", 0.0, 10.0, 5.0, 0.1)  # the label the benchmark moves
x = [payload * k for k in range(1, 21)]
# as a minimal app writes it: Streamlit's defaults (its Plotly theme included)
st.plotly_chart(go.Figure(go.Scatter(x=x, y=[v * v for v in x], mode="lines+markers")))
