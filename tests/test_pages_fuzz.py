"""Every page, over the whole input space of its settings: no exception escapes.

The settings are drawn from their declarations in :mod:`dashboard.params` (each slider's
range, each choice's options), with the corners that break things drawn often: zero
tolerance bands in every combination, zero payload with zero gravity, the ends of every
range. A page may refuse a setting (an error where the input is, or a result it cannot
compute within its limit, said on the page); it may not raise. Two zero bands on the
Overview raised ZeroDivisionError before (issue 10, item 2).
"""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from streamlit.testing.v1 import AppTest

from crosslink.presets import example_section
from crosslink.sections import SECTION_TYPES
from dashboard import custom
from dashboard import params as P

ROOT = Path(__file__).resolve().parent.parent
PAGES = ["app.py", "pages/explore.py", "pages/sensitivity.py", "pages/stiffness.py",
         "pages/motion.py", "pages/methods.py", "pages/design.py"]  # fmt: skip
TIMEOUT = 120  # s: a slow corner may run up to the dashboard's time limit, per section

BAND_KEYS = [(lo.key, hi.key) for lo, hi in P.TOLERANCES.values()]
#: A section of one's own of every family, as a link carries it.
CUSTOM_TEXTS = [custom.section_text(f"my {kind}", example_section(kind)) for kind in SECTION_TYPES]


def _value(setting: P.Setting) -> st.SearchStrategy:
    if isinstance(setting, P.Param):
        return st.one_of(
            st.sampled_from([setting.low, setting.high, setting.default]),
            st.floats(setting.low, setting.high),
        )
    if isinstance(setting, P.Choice):
        return st.sampled_from(setting.options)
    if isinstance(setting, P.Custom):
        return st.sampled_from(["", *CUSTOM_TEXTS])
    if isinstance(setting, P.Text):  # bands as drawn: valid text, some that cannot apply
        return st.sampled_from(["", "dimension=IT9", "link1.t=±0.05mm; length=2768-m",
                                "link2.length=±0.2mm", "t=±30mm", "torque=±1%"])  # fmt: skip
    return st.booleans()


@st.composite
def links(draw) -> dict[str, str]:
    """A link that sets a random subset of the sidebar's settings to values in range."""
    keys = draw(st.lists(st.sampled_from(sorted(P.SETTINGS)), max_size=8, unique=True))
    query = {k: P.url_text(draw(_value(P.SETTINGS[k]))) for k in keys}
    for lo, hi in BAND_KEYS:  # a zero band, often
        if draw(st.integers(0, 2)) == 0:
            query[lo] = query[hi] = "0"
    if draw(st.booleans()):
        query["samples"] = draw(st.sampled_from(["256", "1024"]))  # Methods' slow end aside
    return query


def _run(page: str, query: dict[str, str]) -> AppTest:
    at = AppTest.from_file(str(ROOT / page), default_timeout=TIMEOUT)
    for k, v in query.items():
        at.query_params[k] = v
    return at.run()


@pytest.mark.parametrize("page", PAGES)
@settings(
    max_examples=6,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(query=links())
def test_no_setting_in_range_makes_a_page_raise(page, query):  # fmt: skip
    at = _run(page, query)
    assert not at.exception, (query, [e.value for e in at.exception])


@pytest.mark.parametrize("page", PAGES)
@pytest.mark.parametrize(
    "zero",
    [("dim",), ("len",), ("tq",), ("dim", "len"), ("dim", "tq"), ("len", "tq"),
     ("dim", "len", "tq")],
)  # fmt: skip
def test_every_combination_of_zero_bands_on_every_page(page, zero):
    query = {f"{k}_{end}": "0" for k in zero for end in ("lo", "hi")}
    at = _run(page, query)
    assert not at.exception, [e.value for e in at.exception]
    assert not at.error, [e.value for e in at.error]  # zero bands are valid input


@pytest.mark.parametrize("page", PAGES)
def test_zero_payload_without_gravity_on_every_page(page):
    at = _run(page, {"payload": "0", "gravity_on": "false"})
    assert not at.exception and not at.error, [e.value for e in (*at.exception, *at.error)]
