"""Leave Streamlit's legacy multipage mode on the first run of a server process.

A ``pages/`` folder beside ``app.py`` makes Streamlit (1.68) run the process's first script
run in its legacy (v1) multipage mode, which routes a deep link such as ``/explore`` straight
to ``pages/explore.py`` and never runs ``app.py``'s ``st.navigation``. The first visitor would
then keep the legacy sidebar (or see "page not found"). Each page calls :func:`leave` first:
it switches the process to ``st.navigation`` mode and reruns, so ``app.py`` takes over.
"""

from __future__ import annotations

import streamlit as st
from streamlit.runtime.pages_manager import PagesManager


def leave() -> None:
    """Rerun in st.navigation mode if this run is still in legacy mode."""
    if PagesManager.uses_pages_directory:
        PagesManager.uses_pages_directory = False
        st.rerun()
