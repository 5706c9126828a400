"""Leave Streamlit's legacy multipage mode on the first run of a server process.

A ``pages/`` folder beside ``app.py`` makes Streamlit (1.68) run the process's first script
run in its legacy (v1) multipage mode, which routes a deep link such as ``/explore`` straight
to ``pages/explore.py`` and never runs ``app.py``'s ``st.navigation``. The first visitor would
then keep the legacy sidebar (or see "page not found"). Each page calls :func:`leave` first:
it switches the process to ``st.navigation`` mode and reruns, so ``app.py`` takes over.

Why a private attribute: Streamlit's documented rule is that the ``pages/`` folder is
ignored "as soon as any session of your app executes the st.navigation command" (the
``st.navigation`` reference), and its docs say ``st.navigation`` must be called from the
entrypoint, once per run. A fresh server's first visitor arriving by a deep link never runs
the entrypoint, so no documented call applies; the documented way out is to name the folder
otherwise (Streamlit's own advice is ``app_pages/``), which the project's layout rules out.
So this one write stays, here only, and ``tests/browser/test_legacy.py`` fails if an
upgrade removes the attribute or a fresh server's first deep link stops landing on the
app's navigation (it fails with this function disabled).
"""

from __future__ import annotations

import streamlit as st
from streamlit.runtime.pages_manager import PagesManager


def leave() -> None:
    """Rerun in st.navigation mode if this run is still in legacy mode."""
    if PagesManager.uses_pages_directory:
        PagesManager.uses_pages_directory = False
        st.rerun()
