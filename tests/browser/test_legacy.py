"""The first visitor of a fresh server may arrive by a deep link (dashboard/legacy.py).

With a ``pages/`` folder beside ``app.py``, Streamlit 1.68 runs a process's first script run
in its legacy multipage mode, which would route ``/design`` straight to the page script,
never run ``app.py``'s ``st.navigation``, and keep the legacy page list. Streamlit's docs
say the ``pages/`` folder is ignored "as soon as any session of your app executes the
st.navigation command", which the first session of a deep link never does; the documented
way out is to rename the folder, which the project's layout (``pages/``) rules out. So
``dashboard/legacy.py`` writes one private class attribute, and these tests fail if an
upgrade moves it or if the first deep link stops landing on the app's own navigation.
"""

from __future__ import annotations

from playwright.sync_api import expect
from streamlit.runtime.pages_manager import PagesManager

from .conftest import free_port, start_server, stop, wait_healthy


def test_the_private_flag_legacy_py_writes_still_exists():
    assert "uses_pages_directory" in vars(PagesManager)


def test_a_fresh_server_s_first_visitor_by_a_deep_link_gets_the_app_s_pages(browser):
    port = free_port()
    proc = start_server(port)
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    try:
        wait_healthy(port, proc)
        page = context.new_page()
        page.goto(f"http://127.0.0.1:{port}/design?question=How+loose")  # the very first run
        expect(page.get_by_role("heading", name="Design: which tolerance")).to_be_visible(
            timeout=60_000
        )
        nav = page.get_by_test_id("stSidebarNav")
        for title in ("Overview", "Explore", "Stiffness", "Design", "Methods"):
            expect(nav.get_by_role("link", name=title, exact=True)).to_be_visible()
        expect(nav.get_by_role("link", name="app", exact=True)).to_have_count(0)  # legacy's
        expect(page.get_by_role("tab", name="How loose")).to_have_attribute("aria-selected", "true")
    finally:
        context.close()
        stop(proc)
