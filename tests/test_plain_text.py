"""A user's text is shown as typed: no link, image, heading or emphasis comes from it.

Issue 24: a section named ``[a](https://example.invalid/1)`` in the URL rendered a live link
in Explore's "best:" caption, ``![](http://127.0.0.1:PORT/x)`` made the browser fetch an
image, and ``<a href=…>L</a>`` became a link in every Plotly figure and in the report. Here
hostile names go through every page (Streamlit's AppTest), every figure builder and the
report, and what each renderer would make of them is read by a parser none of us wrote:
markdown by markdown-it-py (CommonMark, with linkify-it's autolinks), HTML by the standard
library's parser, and Plotly's text by Plotly.js's own rule for tags (a ``<…>`` run; the
text between is shown with its entities decoded). The browser's own rendering is checked in
``tests/browser/test_plain_browser.py``.
"""

from __future__ import annotations

import html
import html.parser
import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from google.protobuf.json_format import MessageToDict
from hypothesis import given
from hypothesis import strategies as st
from markdown_it import MarkdownIt
from streamlit.testing.v1 import AppTest

import crosslink
from crosslink import figures, plain
from crosslink.report import study_report
from dashboard import custom, style

ROOT = Path(__file__).resolve().parent.parent
PAGES = ["app.py", "pages/explore.py", "pages/sensitivity.py", "pages/stiffness.py",
         "pages/motion.py", "pages/methods.py", "pages/design.py"]  # fmt: skip
TIMEOUT = 120

#: Names that markdown, Streamlit's directives, Plotly or HTML would read as markup; each at
#: most custom.MAX_NAME characters, so the URL's sections of one's own can carry them.
HOSTILE = (
    "[a](https://example.invalid/1)",
    "![](http://127.0.0.1:9/x.png)",
    "<a href='//e.invalid'>L</a>",
    "**b** *c* :red[x] # h ~~d~~",
    "www.e.invalid a@b.invalid $x$",
    "<img src=//e.invalid/x> `c`",
)
#: What only a hostile name brings: a tag or a link target with any of these is from it.
FOREIGN = ("invalid", "127.0.0.1")

#: CommonMark plus linkify-it's autolinks (bare www., https:, e-mail addresses) and
#: strikethrough: the parse-time part of GitHub's markdown, which Streamlit renders.
MARKDOWN = MarkdownIt("commonmark", {"linkify": True}).enable(["linkify", "strikethrough"])
#: GitHub's second pass, which runs on the text *after* escapes are resolved (remark-gfm's
#: mdast-util-gfm-autolink-literal; these are the patterns in Streamlit 1.68's bundle,
#: static/js/StreamlitMarkdown.*.js, the e-mail one without its look-behind, so stricter),
#: and emoji short codes (``:rocket:``), also found in the text.
TEXT_LINKS = (
    re.compile(r"(https?://|www(?=\.))([-.\w]+)([^ \t\r\n]*)", re.IGNORECASE | re.ASCII),
    re.compile(r"([-.\w+]+)@([-\w]+(?:\.[-\w]+)+)", re.ASCII),
    re.compile(r":[\w/+-]+:", re.ASCII),
)


class _Tags(html.parser.HTMLParser):
    """Every start tag (name, attributes) and the text of an HTML fragment."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse_html(fragment: str) -> _Tags:
    parser = _Tags()
    parser.feed(fragment)
    parser.close()
    return parser


def shown_forms(name: str) -> tuple[str, ...]:
    """How a page may show a name: as given, or spaced out (``_`` as a space)."""
    return (name, name.replace("_", " "))


def check_markdown(source: str) -> None:
    """Markdown ``source`` renders every hostile name in it as typed, and links nothing.

    Our own text may have emphasis and code; a hostile name's own markup would drop signs
    from the name as shown (``**``, brackets, backticks), so the name must be in the text
    whole, and no tag may carry a target it named.
    """
    rendered = parse_html(MARKDOWN.render(source))
    shown = "".join(rendered.text)
    for tag, attrs in rendered.tags:
        assert tag != "img", (attrs, source)
        assert not any(bad in str(attrs) for bad in FOREIGN), (tag, attrs, source)
    for pattern in TEXT_LINKS:
        for found in pattern.finditer(shown):
            assert not any(bad in found[0] for bad in FOREIGN), (found[0], source)
    text = shown.replace(plain.JOINER, "")
    for name in HOSTILE:
        given_here = any(form in source or plain.markdown(form) in source
                         for form in shown_forms(name))  # fmt: skip
        if given_here:
            assert any(form in text for form in shown_forms(name)), (name, source, text)


def strings(value: Any) -> Iterator[str]:
    """Every string inside a JSON value."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from strings(v)


#: Plotly.js splits a text at this pattern and reads each match as a tag (svg_text_utils).
PLOTLY_TAG = re.compile(r"<[^<>]*>")


def check_plotly(figure: dict[str, Any]) -> None:
    """No tag in a figure's texts comes from a hostile name (or links anywhere)."""
    for text in strings(figure):
        for tag in PLOTLY_TAG.findall(text):
            assert not any(bad in tag for bad in FOREIGN), (tag, text)
            assert not re.match(r"<\s*(a|img)\b", tag, re.IGNORECASE), (tag, text)


# -- the rules themselves ---------------------------------------------------------------------


@given(st.text(max_size=60) | st.sampled_from(HOSTILE))
def test_escaped_markdown_renders_as_exactly_the_text(text):
    rendered = parse_html(MARKDOWN.render(plain.markdown(text)))
    assert [tag for tag, _ in rendered.tags] in ([], ["p"])
    shown = "".join(rendered.text)
    assert not any(pattern.search(shown) for pattern in TEXT_LINKS), shown
    # CommonMark drops a paragraph's leading and trailing spaces; NUL becomes U+FFFD
    expected = re.sub(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]", " ", text).strip(" ")
    shown = shown.replace(plain.JOINER, "").strip("\n").strip(" ")
    assert shown == expected.replace("\x00", "\ufffd")


@given(st.text(max_size=60))
def test_escaped_markup_has_no_tag_and_decodes_to_the_text(text):
    escaped = plain.markup(text)
    assert not PLOTLY_TAG.search(escaped)
    assert html.unescape(escaped) == text


@pytest.mark.parametrize(("cell", "safe"), [("=1+1", "'=1+1"), ("@A1", "'@A1"),
                                            ("I-beam", "I-beam"), (3.0, 3.0)])  # fmt: skip
def test_a_csv_cell_that_a_spreadsheet_would_run_is_defused(cell, safe):
    assert plain.csv_cell(cell) == safe


def test_a_name_for_the_page_is_spaced_and_escaped():
    assert style.name("my_[x]") == plain.markdown("my [x]")


# -- every figure builder ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def hostile_study() -> crosslink.StudyResult:
    """Every hostile name as a section, in a case named by a hostile name too."""
    base = crosslink.PAPER_SECTIONS["solid_circle"]
    sections = {name: base for name in HOSTILE}
    case = crosslink.Case(motion_time=0.5, payload_mass=1.0, gravity=9.81, theta_final=1.0)
    return crosslink.run_study(sections, {HOSTILE[2]: case})


def test_every_figure_of_a_study_draws_the_names_as_typed(hostile_study):
    results = list(hostile_study.results)
    names = [r.section_name for r in results]
    table = hostile_study.to_dataframe()
    history = crosslink.run_history(results[0].section, results[0].case, name=HOSTILE[2])
    built = [
        figures.sections_figure({name: r.section for name, r in zip(names, results,
                                                                    strict=True)}),
        figures.bar_figure(names, [r.measures.mpd for r in results], "MPD", "MPD [mm]"),
        figures.case_bars_figure(table, "mpd", "MPD [mm]"),
        figures.end_effector_figure(results),
        figures.mpp_figure(results),
        figures.deflection_figure(results, 0.5),
        figures.sensitivity_figure(hostile_study.sensitivity_dataframe()),
        figures.motion_figure(history),
        figures.arm_animation(history, frames=3),
    ]
    for fig in built:
        check_plotly(json.loads(fig.to_json()))
    shown = json.dumps([json.loads(f.to_json()) for f in built])
    assert plain.markup(HOSTILE[2]) in shown  # the name is there, escaped


def test_the_sobol_and_allocation_figures_draw_the_names_as_typed():
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    case = crosslink.PAPER_CASES[3]
    from crosslink import allocate, gsa

    study = gsa.link_sobol(section, case, 64, seed=1, name=HOSTILE[2], control="none")
    check_plotly(json.loads(figures.sobol_figure(study).to_json()))
    allocation = allocate.allocate_for_mpd(section, case, 1e-4, name=HOSTILE[2])
    check_plotly(json.loads(figures.allocation_figure(allocation).to_json()))


def test_the_report_shows_the_names_as_typed(hostile_study):
    sections = {r.section_name: r.section for r in hostile_study.results}
    cases = {r.case_name: r.case for r in hostile_study.results}
    report = study_report(sections, cases)
    body, _, scripts = report.rpartition("<script>\n")
    parsed = parse_html(body.split("</head>", 1)[1])
    for tag, attrs in parsed.tags:
        assert tag not in ("a", "img"), (tag, attrs)
        assert not any(bad in str(attrs) for bad in FOREIGN), (tag, attrs)
    assert all(name in "".join(parsed.text) for name in HOSTILE)
    assert "</" not in scripts.removesuffix("\n</script>\n</body></html>\n")
    for call in re.findall(r"Plotly\.newPlot\((\"[^\"]+\"), (.*), (\{[^{}]*\})\);", scripts):
        check_plotly(json.loads(call[1]))


# -- every page -------------------------------------------------------------------------------


#: Fields of Streamlit's element messages that the browser renders as markdown.
MARKDOWN_FIELDS = {"body", "label", "help", "text", "caption", "labels", "placeholder"}


def markdown_fields(message: Any) -> Iterator[str]:
    """The markdown-rendered strings of an element message (as a dict), recursively."""
    if isinstance(message, dict):
        for key, value in message.items():
            if key in MARKDOWN_FIELDS:
                yield from strings(value)
            elif isinstance(value, dict | list):
                yield from markdown_fields(value)
    elif isinstance(message, list):
        for value in message:
            yield from markdown_fields(value)


def elements(node: Any) -> Iterator[Any]:
    """Every element of an AppTest page, sidebar included."""
    yield node
    children = getattr(node, "children", None)
    if isinstance(children, dict):
        for child in children.values():
            yield from elements(child)


def check_page(at: AppTest) -> int:
    """Check every element's markdown and every chart; the number of texts with a name."""
    assert not at.exception, [e.value for e in at.exception]
    seen = 0
    for element in elements(at._tree):
        proto = getattr(element, "proto", None)
        if proto is None or type(element).__name__ == "Text":  # st.text: no markup at all
            continue
        message = MessageToDict(proto)
        if message.get("componentName") == "crosslink_livechart":
            check_plotly(json.loads(json.loads(message["json"])["figure"]))
            continue
        for text in markdown_fields(message):
            if any(bad in text for bad in FOREIGN) or "red" in text:
                seen += 1
            check_markdown(text)
    return seen


def hostile_page(page: str, **state: Any) -> AppTest:
    at = AppTest.from_file(str(ROOT / page), default_timeout=TIMEOUT)
    for k, name in enumerate(HOSTILE, 1):
        at.query_params[f"cs{k}"] = f"tee;{name};b=60;h=60;tf=8;tw=8"
    at.query_params["equal"] = "false"
    for key, value in state.items():
        at.session_state[key] = value
    return at.run()


@pytest.mark.parametrize("page", PAGES)
def test_every_page_shows_hostile_names_as_typed(page):
    at = hostile_page(page, open_custom=True)
    check_page(at)


@pytest.mark.parametrize("page", ["pages/explore.py", "pages/motion.py", "pages/methods.py",
                                  "pages/sensitivity.py"])  # fmt: skip
def test_the_two_link_pages_show_hostile_names_as_typed(page):
    at = AppTest.from_file(str(ROOT / page), default_timeout=TIMEOUT)
    at.query_params.update({f"cs{k}": f"tee;{n};b=60;h=60;tf=8;tw=8"
                            for k, n in enumerate(HOSTILE, 1)} | {"links": "2", "samples": "256"})
    at.run()
    check_page(at)


def test_the_names_reach_the_explore_page_s_verdict_escaped():
    at = hostile_page("pages/explore.py")
    assert check_page(at) >= 2  # the "best:" captions (a hostile tee is the best here)


def test_a_left_out_hostile_section_is_named_as_typed():
    at = AppTest.from_file(str(ROOT / "pages/explore.py"), default_timeout=TIMEOUT)
    # its flange alone is more than the common area: the page names it in its notice
    at.query_params["cs1"] = custom.text_of("tee", HOSTILE[0], {"b": 200, "h": 200, "tf": 8,
                                                                "tw": 8})  # fmt: skip
    at.query_params["equal"] = "true"
    at.run()
    assert check_page(at) >= 1


def test_a_design_run_s_progress_and_caption_show_the_name_as_typed(monkeypatch):
    import time

    from dashboard import design, jobs

    monkeypatch.setenv(jobs.JOBS_ENV, "1")
    at = hostile_page("pages/design.py")
    at.selectbox(key="design_sobol_section").set_value(HOSTILE[0])
    at.select_slider(key="design_sobol_samples").set_value(256)
    at.button(key="FormSubmitter:design_sobol_form-Run the Sobol' analysis").click().run()
    try:
        assert check_page(at) >= 1  # the progress bar's text names the section
        deadline = time.monotonic() + 120
        while design.JOB in at.session_state:
            assert time.monotonic() < deadline
            time.sleep(0.3)
            at.run()
        assert at.session_state[design.RESULTS]["sobol"].state == jobs.DONE
        assert check_page(at) >= 1  # "… computed in … s." names it too
    finally:
        jobs.stop_all()
