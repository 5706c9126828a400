"""Hostile links: any text in any of the URL's keys leaves every page working, as plain text.

A link is read once, by :func:`dashboard.params.settings_from_url`, before any page sees a
value; a key with a text that is not valid keeps its default and is named in a plain-text
notice. Here every key of every page gets hostile texts: markup, huge and non-finite
numbers, control characters, long texts, sections of one's own that are not sections.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from streamlit.testing.v1 import AppTest

from dashboard import custom
from dashboard import params as P
from tests.test_plain_text import HOSTILE, check_page

ROOT = Path(__file__).resolve().parent.parent
PAGES = ["app.py", "pages/explore.py", "pages/sensitivity.py", "pages/stiffness.py",
         "pages/motion.py", "pages/methods.py", "pages/design.py"]  # fmt: skip
KEYS = sorted({*P.SETTINGS, *P.PAGE_SETTINGS})

hostile_text = st.one_of(
    st.sampled_from([*HOSTILE, "1e999999999", "-1e999999999", "nan", "inf", "-0", "1e-320",
                     "0x10", "1_000", " 5 ", "true", "TRUE", "", "\x00", "\n\r", "\u202e5",
                     "９", "5" * 5000, "solid_circle;a;r=1e999999999",
                     "polygon;p;outer=0 0,1e9 0,0 1", "tee;;b=1", ";;;;", "=" * 100]),
    st.text(max_size=40),
    st.floats().map(repr),
)  # fmt: skip
links = st.dictionaries(st.sampled_from([*KEYS, "x", "cs9", "", "\u0000"]),
                        st.lists(hostile_text, min_size=1, max_size=3), max_size=10)  # fmt: skip


def check_link(raw: dict[str, list[str]]) -> None:
    values, notes, kept = P.settings_from_url(raw)
    assert set(values) == set(P.SETTINGS)
    for key, value in values.items():  # every value valid for its setting
        setting = P.SETTINGS[key]
        if isinstance(setting, P.Param):
            assert setting.low <= value <= setting.high and math.isfinite(value)
        elif isinstance(setting, P.Choice):
            assert value in setting.options
        elif isinstance(setting, P.Custom):
            assert value == "" or custom.parse(value)
        elif isinstance(setting, P.Text):
            assert isinstance(value, str) and len(value) <= setting.max_chars
            setting.read(value)  # raises if the link's text were taken unchecked
        else:
            assert isinstance(value, bool)
    for key, text in kept.items():
        assert P.parse(P.SETTINGS.get(key) or P.PAGE_SETTINGS[key], text) is not None
    assert len(notes) <= P.MAX_NOTICES + 2
    for note in notes:
        assert note.isprintable() and len(note) < 400, note


@settings(max_examples=300, deadline=None)
@given(links)
def test_any_link_gives_valid_settings_and_plain_notices(raw):
    check_link(raw)


@pytest.mark.slow
@settings(max_examples=5000, deadline=None)
@given(links)
def test_thousands_of_hostile_links_give_valid_settings(raw):
    check_link(raw)


def _page(page: str, query: dict[str, str]) -> AppTest:
    at = AppTest.from_file(str(ROOT / page), default_timeout=120)
    for key, value in query.items():
        at.query_params[key] = value
    return at.run()


page_links = st.dictionaries(st.sampled_from(KEYS), hostile_text, max_size=12)


@pytest.mark.parametrize("page", PAGES)
@settings(max_examples=3, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(query=page_links)
def test_a_hostile_link_leaves_every_page_working_and_plain(page, query):  # fmt: skip
    check_page(_page(page, query))


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES)
@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(query=page_links)
def test_many_hostile_links_leave_every_page_working_and_plain(page, query):  # fmt: skip
    check_page(_page(page, query))
