r"""A user's text shown as plain text, whatever renders it: one rule per kind of renderer.

Names of sections and cases, and any other text that comes from a URL, a design file or an
upload, are shown by renderers that read markup: Streamlit's markdown (captions, help texts,
labels, progress texts, toasts) reads CommonMark, GitHub's autolinks and Streamlit's own
``:color[…]`` and ``:icon:`` directives; Plotly's text (trace names, titles, hover texts,
tick labels, annotations) reads ``<a>``, ``<b>``, ``<br>``, ``<sup>`` and a few more tags;
an HTML page reads HTML; a spreadsheet reads a CSV cell that starts with ``=`` as a formula.
Each renderer has its function here, applied where the text is put into it:

* :func:`markdown` — every ASCII punctuation mark backslash-escaped (CommonMark makes any
  escaped punctuation literal), so no link, image, emphasis, heading, list, table, code,
  directive or math forms; and an invisible WORD JOINER (U+2060) after every ``:`` and
  ``@`` and before every ``.``, because GitHub's bare autolinks (``www.``, ``https://``,
  ``a@b.c``) and emoji short codes (``:rocket:``) are found *after* the escapes are
  resolved, in the text itself (remark-gfm's second pass: Streamlit's bundle matches
  ``(https?://|www(?=\.))…`` and ``…@[-\w]+(\.[-\w]+)+`` on text nodes). Line breaks and
  other control characters become spaces.
* :func:`markup` — ``&``, ``<`` and ``>`` as HTML entities, for Plotly and HTML. Plotly.js
  splits a text at its tags first and decodes the entities of the text between them, so
  ``&lt;a href=…&gt;`` is drawn as typed and is no link; an HTML page shows it as typed.
* :func:`csv_cell` — a leading ``'`` before a cell a spreadsheet would run (OWASP's advice
  against CSV injection).

Our own text keeps its formatting: only what came from a user passes through these.
"""

from __future__ import annotations

import re

__all__ = ["FORMULA_STARTS", "JOINER", "csv_cell", "markdown", "markup"]

#: Every ASCII punctuation character: CommonMark lets a backslash make any of them literal.
_PUNCTUATION = re.compile(r"([!-/:-@\[-`{-~])")
#: Line breaks and the other control characters (C0, DEL, C1).
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")
#: WORD JOINER: no width, no line break; it parts what autolinking and short codes join.
JOINER = "\u2060"
#: Where the joiner goes, in the escaped text: after ``:`` and ``@``, before ``.``.
_PARTED = re.compile(r"(\\[:@])|(\\\.)")

#: A text cell starting with one of these is a formula to a spreadsheet (CSV injection).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def markdown(text: object) -> str:
    r"""``text`` as markdown that renders as these characters, on one line.

    What is rendered is ``text`` with its control characters as spaces, without leading or
    trailing spaces (four would start a code block; markdown drops them anyway), and with
    the invisible :data:`JOINER` beside every ``:``, ``@`` and ``.``.

    >>> print(markdown("[a](x) **b**"))
    \[a\]\(x\) \*\*b\*\*
    >>> markdown("www.a@b:c") == "www\u2060\\.a\\@\u2060b\\:\u2060c"
    True
    """
    escaped = _PUNCTUATION.sub(r"\\\1", _CONTROL.sub(" ", str(text)).strip(" "))
    return _PARTED.sub(lambda m: m[1] + JOINER if m[1] else JOINER + m[2], escaped)


def markup(text: object) -> str:
    """``text`` for Plotly or HTML, drawn as typed: ``&``, ``<``, ``>`` as entities.

    >>> markup("<a href='x'>L</a> & b")
    "&lt;a href='x'&gt;L&lt;/a&gt; &amp; b"
    """
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def csv_cell(value: object) -> object:
    """A CSV cell that a spreadsheet shows, not runs: ``'`` before a formula's start.

    Numbers and other text pass as they are.

    >>> csv_cell("=HYPERLINK(1)"), csv_cell("I-beam"), csv_cell(2.5)
    ("'=HYPERLINK(1)", 'I-beam', 2.5)
    """
    if isinstance(value, str) and value.startswith(FORMULA_STARTS):
        return "'" + value
    return value
