"""The Streamlit dashboard's shared code: inputs, cached computations, tables.

Pages import from here; nothing in :mod:`crosslink` imports Streamlit.
"""
