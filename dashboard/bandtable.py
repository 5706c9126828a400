"""The sidebar's table of bands per link: each dimension, its nominal in mm, the kind of its
tolerance and its value, as a drawing gives them (issue 22 item 1).

Each link's table is a ``st.data_editor`` over the same drawing the "Bands as on the
drawing" box holds: a row's tolerance is the spec that applies to it (its own key, or the
less specific one it inherits, or the percentage above); an edit writes that row's own key
(``link1.t``, ``joint1.torque``) into the drawing, and emptying it removes the key, so the
text box, the URL and every page follow. A tolerance the core cannot read is refused at the
table, with the core's message, and the drawing is left as it was.
"""  # noqa: D205

from __future__ import annotations

import dataclasses
import zlib
from collections.abc import Sequence
from typing import Any

import pandas as pd
import streamlit as st

import crosslink
from crosslink import plain
from crosslink.drawing import IT_STEPS_MM, Spec, coarsest_grade, format_spec, parse_spec
from crosslink.model import check_bands
from crosslink.uncertainty import drawing_from_text

from . import params as P

#: Session key of the last edit's error, shown at the table it came from.
ERROR = "crosslink_band_table_error"
#: The kinds of tolerance a row shows, by :class:`crosslink.drawing.Spec` kind.
KIND_WORDS = {"fraction": "± % of nominal", "absolute": "± mm", "grade": "ISO 286-1 grade",
              "general": "ISO 2768-1 class", "torque": "± N·m"}  # fmt: skip
#: The kind of a row that has no drawing entry.
DEFAULT_KIND = "the % above"
COLUMNS = ("dimension", "tolerance", "kind", "becomes", "nominal [mm]", "given by")


def rows_of(links: Sequence[tuple[int, str, crosslink.Section, float]], joints: int
            ) -> dict[int, list[tuple[str, str, str]]]:  # fmt: skip
    """Each link's rows: (kind, name, nominal text) — its dimensions (over every section it
    takes, each nominal in mm by section), its length, and its joint's torque.
    """  # noqa: D205
    return {k: [(kind, name, ", ".join(f"{x * 1e3:.6g}" + (f" ({label})" if label else "")
                                       for label, x in sizes) or "—")
                for kind, name, sizes in rows]
            for k, rows in _sized_rows(links, joints).items()}  # fmt: skip


def _sized_rows(links: Sequence[tuple[int, str, crosslink.Section, float]], joints: int
                ) -> dict[int, list[tuple[str, str, list[tuple[str, float]]]]]:  # fmt: skip
    """Each link's rows: (kind, name, [(section label or "", nominal [m])])."""
    out: dict[int, list[tuple[str, str, list[tuple[str, float]]]]] = {}
    sizes: dict[tuple[int, str], list[tuple[str, float]]] = {}
    lengths: dict[int, float] = {}
    many = {k: sum(1 for j, *_ in links if j == k) > 1 for k, *_ in links}
    for k, label, section, length in links:
        lengths[k] = length
        for d, x in section.dimensions.items():
            sizes.setdefault((k, d), []).append((label.replace("_", " ") if many[k] else "", x))
    for (k, d), shown in sizes.items():
        out.setdefault(k, []).append(("dimension", d, shown))
    for k, length in lengths.items():
        out.setdefault(k, []).append(("length", "length", [("", length)]))
    for k in range(1, joints + 1):
        out.setdefault(k, []).append(("torque", "torque", []))
    return out


def _becomes(tolerances: crosslink.Tolerances, kind: str, name: str, link: int,
             sizes: Sequence[tuple[str, float]]) -> str:  # fmt: skip
    """What the row's band is for each size: ± mm and the coarsest IT grade within it."""
    parts = []
    for label, x in sizes:
        band = tolerances.band_for(kind, name, x, link)
        low, high = band.lower * x * 1e3, band.upper * x * 1e3
        mm = f"±{high:.3g} mm" if low == -high else f"{high:+.3g}/{low:+.3g} mm"
        half = min(-low, high) * 1e-3  # the symmetric band a grade must stay within [m]
        grade = coarsest_grade(x, half) if 0 < x <= IT_STEPS_MM[-1] * 1e-3 else None
        shown = mm + (f", IT{grade}" if grade is not None else "")
        parts.append(f"{shown} ({label})" if label else shown)
    return "; ".join(parts)


def frame_of(tolerances: crosslink.Tolerances, link: int,
             rows: Sequence[tuple[str, str, str]],
             sized: Sequence[tuple[str, str, list[tuple[str, float]]]] | None = None,
             ) -> pd.DataFrame:  # fmt: skip
    """A link's table as the editor shows it (:data:`COLUMNS`); ``sized`` (the rows with
    their sizes) fills ``becomes``: each size's band in mm and its coarsest IT grade.
    """  # noqa: D205
    records = []
    for i, (kind, name, nominal) in enumerate(rows):
        entry = tolerances.drawing_for(kind, name, link)
        spec_text, source, what = "", "", DEFAULT_KIND
        if entry is not None:
            source, spec = entry
            spec_text, what = format_spec(spec), KIND_WORDS[spec.kind]
        else:
            band = getattr(tolerances, kind)
            spec_text = format_spec(Spec("fraction", band.lower, band.upper))
        shown = f"torque (joint {link})" if kind == "torque" else name
        becomes = ("" if sized is None or kind == "torque" else
                   _becomes(tolerances, kind, name, link, sized[i][2]))  # fmt: skip
        records.append({"dimension": shown, "nominal [mm]": nominal, "kind": what,
                        "tolerance": spec_text, "becomes": becomes,
                        "given by": source or "the % above"})  # fmt: skip
    return pd.DataFrame(records, columns=list(COLUMNS))


def edited_text(text: str, link: int, rows: Sequence[tuple[str, str, str]],
                edited: dict[Any, dict[str, Any]]) -> str:  # fmt: skip
    """The drawing's text after a table's edits (``edited_rows`` of ``st.data_editor``).

    A row's new tolerance becomes its own key's entry (``link1.t``, ``joint1.torque``);
    an empty one removes that key. Raises InvalidParameterError for a tolerance the core
    cannot read, naming the key.
    """
    entries = dict(drawing_from_text(text))
    for index, change in edited.items():
        if "tolerance" not in change:
            continue
        kind, name, _ = rows[int(index)]
        key = f"joint{link}.torque" if kind == "torque" else f"link{link}.{name}"
        given = str(change["tolerance"] or "").strip()
        if not given:
            entries.pop(key, None)
            continue
        entries[key] = parse_spec(given, f"tolerance {key}")
    return "; ".join(f"{k}={format_spec(s)}" for k, s in sorted(entries.items()))


def _apply(editor: str, link: int, rows: list[tuple[str, str, str]], stamp: int,
           options: crosslink.StudyOptions, links: list[tuple[int, str, crosslink.Section, float]],
           joints: int) -> None:  # fmt: skip
    """The editor's callback: write its edits into the drawing, or keep the error.

    The new drawing is checked as the sidebar checks it — every key names a parameter,
    every band fits its size — so a tolerance that reads but cannot apply (N·m on a wall,
    ±50 mm on a 10 mm one) is refused here, at the table, and the drawing is kept.
    """
    state = st.session_state.get(editor) or {}
    text = str(P.store()[P.DRAWING.key])  # now: a text-box edit of this same rerun stays
    try:
        new = edited_text(text, link, rows, state.get("edited_rows", {}))
        tolerances = dataclasses.replace(options.tolerances, drawing=drawing_from_text(new))
        check_bands(dataclasses.replace(options, tolerances=tolerances), links, joints)
    except crosslink.InvalidParameterError as err:
        st.session_state[ERROR] = (link, stamp, str(err))
        return
    st.session_state.pop(ERROR, None)
    P.store()[P.DRAWING.key] = new


def draw(box: Any, options: crosslink.StudyOptions,
         links: Sequence[tuple[int, str, crosslink.Section, float]],
         joints: int) -> None:  # fmt: skip
    """Every link's table, under the drawing's text box."""
    text = str(P.store()[P.DRAWING.key])
    sized = _sized_rows(links, joints)
    # a fresh editor when the drawing or the rows change elsewhere (the text box, the
    # sections, the links): its edits are by row number
    stamp = zlib.crc32(repr((text, sorted(sized.items()))).encode())
    box.caption("Or per link: type a tolerance as a drawing gives it (±0.05 mm, IT7, 2768-m, "
                "±0.1 %; a torque ±0.2 % or ±0.5 N·m); empty it to take the % above.")  # fmt: skip
    for old in [k for k in st.session_state if str(k).startswith("band_table_")
                and not str(k).endswith(f"_{stamp}")]:  # fmt: skip
        del st.session_state[old]  # an editor of an earlier drawing
    error = st.session_state.get(ERROR)
    if error is not None and error[1] != stamp:  # about a drawing or rows no longer shown
        st.session_state.pop(ERROR, None)
        error = None
    for link, rows in rows_of(links, joints).items():
        editor = f"band_table_{link}_{stamp}"
        box.data_editor(
            frame_of(options.tolerances, link, rows, sized[link]), key=editor, hide_index=True,
            width="stretch", disabled=[c for c in COLUMNS if c != "tolerance"],
            column_config={"tolerance": st.column_config.TextColumn(
                f"tolerance (link {link})", max_chars=64,
                help="As a drawing writes it; empty: the % above.")},
            on_change=_apply,
            args=(editor, link, list(rows), stamp, options, list(links), joints),
        )  # fmt: skip
        if error is not None and error[0] == link:
            box.error(f"**Link {link}'s table** — {plain.markdown(error[2])}",
                      icon=":material/warning:")  # fmt: skip
