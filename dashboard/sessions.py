"""Which session runs the page, and whether a session is still there (Streamlit's runtime).

The long runs of :mod:`dashboard.jobs` carry their session's id, so that a session has one
at a time and a run whose tab was closed is stopped.
"""

from __future__ import annotations

from streamlit import runtime
from streamlit.runtime.scriptrunner import get_script_run_ctx


def session_id() -> str:
    """The id of the session running the page ("" outside a running server)."""
    ctx = get_script_run_ctx()
    return ctx.session_id if ctx is not None else ""


def alive(session: str) -> bool:
    """Whether the server still has that session (a closed or reloaded tab's is gone)."""
    return not runtime.exists() or runtime.get_instance().is_active_session(session)
