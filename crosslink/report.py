"""A self-contained HTML report of a study: to hand out, to open offline, to print.

:func:`study_report` runs the worst-case study of some sections in some cases (and the
paper's own study under the same conventions, for its findings) and writes one HTML file:
the settings and every convention (with its default, so a changed one stands out), the
sections to scale, per case the worst-case runs with the MPP and ellipses, the MPP close-up
and the MPD and area bars as interactive Plotly figures, the results table in display
units, the paper's findings with our verdicts, the design file that makes
``crosslink study --design`` compute the same table, and the dashboard link that reopens
the settings when one is given. plotly.js is embedded, so the file needs no network: it
opens in a browser offline (a test checks that it makes no request).

The dashboard's report button and ``crosslink report`` both call this function, so they
give the same figures and tables for the same settings.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import html
import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, cast

import pandas as pd

from . import __version__
from .case import Case
from .designfile import write_design
from .drawing import IT_STEPS_MM, Spec, coarsest_class, coarsest_grade, format_spec
from .errors import CrosslinkError, InvalidParameterError, check_progress
from .model import band_rows
from .paper import check_findings
from .sections import Section
from .study import StudyOptions, StudyResult, options_from, run_study
from .uncertainty import JointErrors
from .verdict import candidates_of_arms, candidates_of_study, verdict

__all__ = ["CONVENTIONS", "REPORT_STEPS", "arm_report", "bands_table", "conventions_table",
           "results_table", "study_report"]

MM, MM2 = 1e3, 1e6

#: The conventions the paper leaves open, by StudyOptions field, in words.
CONVENTIONS = {
    "link_length": "link length l [m]",
    "density": "density ρ [kg/m³]",
    "material": "material (E, yield strength)",
    "in_plane_axis": "section axis in the plane of motion",
    "tolerances.dimension": "dimension band [fraction of nominal]",
    "tolerances.length": "link-length band [fraction]",
    "tolerances.torque": "torque band [fraction]",
    "tolerances.youngs_modulus": "Young's modulus band [fraction]",
    "tolerances.sigma_level": "a band's half-width is this many σ",
    "tolerances.worst_case_level": "worst-case corners at μ ± this many σ",
    "tolerances.drawing": "bands as a drawing gives them (in mm, IT grades, ISO 2768)",
    "tolerances.joints": "the joints' own angle errors (offset, encoder, backlash)",
    "torque_error": "how the torque error is applied",
    "covariance": "covariance of the runs (sample or population)",
    "ellipse_scale": "ellipse size [σ]",
    "include_length_sensitivity": "L includes the link length's sensitivity",
    "elastic": "end point includes the link's static deflection",
    "nonlinearity_limit": "validity limit of the linear reading [–]",
    "solver.method": "ODE solver",
    "solver.rtol": "solver relative tolerance",
    "solver.atol": "solver absolute tolerance [rad]",
}


def _field(options: Any, path: str) -> Any:
    value = options
    for part in path.split("."):
        value = getattr(value, part)
    return value


def _joint_text(joint: JointErrors) -> str:
    """A joint's angle errors in the units people give them (arcsec, counts, arcmin)."""
    arcsec = 180 / math.pi * 3600
    parts = [f"offset ±{joint.offset * arcsec:.4g} arcsec" if joint.offset else "",
             f"encoder {joint.counts} counts/turn" if joint.counts else "",
             f"backlash {joint.backlash * arcsec / 60:.4g} arcmin" if joint.backlash else ""]
    return ", ".join(p for p in parts if p) or "none"


def _text(value: Any) -> str:
    if value is None:
        return "none"
    if isinstance(value, tuple) and all(isinstance(v, tuple) and len(v) == 2 and
                                        isinstance(v[1], Spec) for v in value):  # fmt: skip
        return "; ".join(f"{key} {format_spec(spec)}" for key, spec in value) or "none"
    if isinstance(value, tuple) and all(isinstance(v, JointErrors) for v in value):
        return "; ".join(_joint_text(v) for v in value) or "none"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = dataclasses.fields(value)
        return ", ".join(f"{f.name} {getattr(value, f.name)!r}" for f in fields)
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def conventions_table(options: StudyOptions) -> pd.DataFrame:
    """Every convention the paper leaves open: its value, crosslink's default, whether changed."""
    default = StudyOptions()
    rows = []
    for path, words in CONVENTIONS.items():
        value, base = _text(_field(options, path)), _text(_field(default, path))
        rows.append({"convention": words, "value": value, "default": base,
                     "changed": "changed" if value != base else ""})  # fmt: skip
    return pd.DataFrame(rows)


def results_table(result: StudyResult) -> pd.DataFrame:
    """The study's table in display units (mm, mm²), one row per section × case."""
    df = result.to_dataframe()
    return pd.DataFrame({
        "section": df["section"].str.replace("_", " "),
        "case": df["case"],
        "runs": df["n_runs"],
        "MPP x − target [mm]": df["dx"] * MM,
        "MPP y − target [mm]": df["dy"] * MM,
        "MPD [mm]": df["mpd"] * MM,
        "semi-major [mm]": df["semi_major"] * MM,
        "semi-minor [mm]": df["semi_minor"] * MM,
        "area [mm²]": df["area"] * MM2,
        "max Mahalanobis [σ]": df["max_mahalanobis"],
        "ellipse holds all runs": df["encloses_all"],
        "warning": df["warning"].where(df["warning"] == "", "see warning above"),
    })  # fmt: skip


def _beam_table(result: StudyResult) -> pd.DataFrame:
    return pd.DataFrame({
        "section": [r.section_name.replace("_", " ") for r in result.results],
        "case": [r.case_name for r in result.results],
        "mass [kg]": [r.beam.mass for r in result.results],
        "EI [N·m²]": [r.beam.bending_stiffness for r in result.results],
        "deflection, horizontal [mm]": [r.beam.worst_static_deflection * MM
                                        for r in result.results],
        "peak stress [MPa]": [r.beam.peak_stress / 1e6 for r in result.results],
        "safety factor [–]": [r.beam.safety_factor for r in result.results],
        "f₁ [Hz]": [r.beam.first_frequency for r in result.results],
        "TI [kg·m²]": [r.sensitivity.total_inertia for r in result.results],
        "L [–]": [r.sensitivity.vector_length for r in result.results],
    })  # fmt: skip


def bands_table(options: StudyOptions, links: Sequence[tuple[int, str, Section, float]],
                joints: int) -> pd.DataFrame:  # fmt: skip
    """Every band in a drawing's terms, one row per parameter of each link and section.

    ``links`` as :func:`crosslink.model.band_rows` takes them. Columns: link, section,
    parameter, nominal [mm], the band as given, ± in % and in mm [mm], the coarsest ISO
    286-1 grade and ISO 2768-1 class whose band stays within it ("" where none does, or
    for a size over 500 mm); a torque's band in % of the command or in N·m.
    """
    out = []
    for r in band_rows(options, links, joints):
        low_f, high_f = cast(float, r["lower_fraction"]), cast(float, r["upper_fraction"])
        size = cast(float, r["nominal"])
        sized = not math.isnan(size)
        grade = klass = ""
        if sized:
            half = min(-cast(float, r["lower"]), cast(float, r["upper"]))
            g = coarsest_grade(size, half) if 0 < size <= IT_STEPS_MM[-1] * 1e-3 else None
            grade = "" if g is None else f"IT{g}"
            klass = coarsest_class(size, half) or ""
        pct = ("" if math.isnan(high_f) else f"±{high_f * 100:.4g}" if low_f == -high_f
               else f"{high_f * 100:+.4g}/{low_f * 100:+.4g}")  # fmt: skip
        lo_mm, hi_mm = cast(float, r["lower"]) * 1e3, cast(float, r["upper"]) * 1e3
        mm = ("" if not sized else f"±{hi_mm:.4g}" if lo_mm == -hi_mm
              else f"{hi_mm:+.4g}/{lo_mm:+.4g}")  # fmt: skip
        out.append({"link": r["link"], "section": str(r["section"]).replace("_", " "),
                    "parameter": r["parameter"],
                    "nominal [mm]": round(size * 1e3, 6) if sized else "",
                    "given": r["given"], "band [%]": pct, "band [mm]": mm,
                    "coarsest IT grade": grade, "ISO 2768 class": klass})  # fmt: skip
    return pd.DataFrame(out)


def _bands_html(frame: pd.DataFrame) -> str:
    return ("<h2>Every band in a drawing's terms</h2><p>Each parameter's band as given, in % "
            "and in mm, with the coarsest ISO 286-1 grade and ISO 2768-1 class whose band "
            "stays within it; a torque's in % of the command or in N·m.</p>"
            + _table_html(frame))  # fmt: skip


def _table_html(frame: pd.DataFrame) -> str:
    def number(x: float) -> str:
        return f"{x:.4g}"

    # in a box of its own that scrolls sideways when the table is wider than the screen
    # (focusable, so a keyboard scrolls it too), never the page
    table = frame.to_html(index=False, escape=True, border=0, float_format=number,
                          classes="table", na_rep="")  # fmt: skip
    return f'<div class="table-box" tabindex="0">{table}</div>'


#: The page's style: one column of text, figures and tables that fits any screen (issue 23
#: item 5: at 390 px a long address widened the page, tables and figures were cut): long
#: words and addresses break, a table or the design file scrolls sideways in a box of its
#: own, and figures side by side stack when there is no room for two.
_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto;
       max-width: 1200px; padding: 1rem 1.5rem; color: #1b1b1b; line-height: 1.45;
       overflow-wrap: anywhere; -webkit-text-size-adjust: 100%; text-size-adjust: 100%; }
h1 { font-size: 1.8rem; } h2 { margin-top: 2.2rem; border-bottom: 1px solid #ccc; }
.table-box { max-width: 100%; overflow-x: auto; margin: 0.5rem 0; }
.table { border-collapse: collapse; font-size: 0.9rem; }
.table th, .table td { border-bottom: 1px solid #ddd; padding: 0.25rem 0.6rem;
                       text-align: left; vertical-align: top; overflow-wrap: normal; }
.warning { background: #fff4e5; border-left: 4px solid #e69f00; padding: 0.5rem 0.8rem; }
.verdict { background: #e8f5ee; border-left: 4px solid #009e73; padding: 0.5rem 0.8rem; }
pre { background: #f4f4f4; padding: 0.8rem; overflow-x: auto; font-size: 0.85rem;
      max-width: 100%; overflow-wrap: normal; }
.figure { margin: 1rem 0; min-width: 0; max-width: 100%; }
.figures { display: grid; gap: 0 1.5rem;
           grid-template-columns: repeat(auto-fit, minmax(min(100%, 480px), 1fr)); }
@media (max-width: 600px) {
  body { padding: 0.75rem; } h1 { font-size: 1.45rem; } h2 { font-size: 1.25rem; }
}
@media print { .figure { break-inside: avoid; } }
"""


def study_report(
    sections: Mapping[str, Section] | None = None,
    cases: Any = None,
    options: StudyOptions | None = None,
    *,
    link: str | None = None,
    generated: dt.datetime | None = None,
    how: str = "",
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """The HTML report of the worst-case study of ``sections`` in ``cases``.

    Parameters
    ----------
    sections, cases, options
        As :func:`crosslink.run_study` (default: the paper's six, its four cases, the
        default conventions).
    link : str, optional
        The dashboard address that reopens these settings (written as a link).
    generated : datetime, optional
        When it was made (default now, UTC); a test fixes it to compare two reports.
    how : str
        How it was made, in words (e.g. the command line), shown under the title.
    progress : callable, optional
        ``progress(done, total)`` after each of its :data:`REPORT_STEPS` steps (the study,
        its figures, the paper's study for its findings, the file).

    Returns
    -------
    str
        The whole HTML document, plotly.js included (about 5 MB).

    Raises
    ------
    InvalidParameterError, ComputationTimeout, IntegrationError
        As :func:`crosslink.run_study`.
    """
    from .figures import bar_figure, end_effector_figure, mpp_figure, sections_figure

    _check_common(link, generated, how)
    check_progress(progress)
    step = _steps(progress)
    if sections is not None and not isinstance(sections, Mapping):
        raise InvalidParameterError("sections", sections, "None (the paper's six) or a "
                                    "mapping of names to Sections")  # fmt: skip
    opts = options_from(options, {})
    result = run_study(None if sections is None else dict(sections), cases, opts)
    step()
    study_sections = {r.section_name: r.section for r in result.results}
    study_cases: dict[str, Case] = {r.case_name: r.case for r in result.results}
    doc = _Document(f"{len(study_sections)} sections, {len(study_cases)} "
                    f"case{'s' if len(study_cases) > 1 else ''}", generated, how, link)  # fmt: skip
    e, parts, figure = html.escape, doc.parts, doc.figure
    parts.append("<h2>Verdict</h2>")  # the answer first
    for case_name in study_cases:
        found = verdict(candidates_of_study([r for r in result.results
                                             if r.case_name == case_name]))  # fmt: skip
        parts.append(f'<p class="verdict"><b>Case {e(case_name)}:</b> {e(found.text)}</p>')
    parts.append("<h2>Cases</h2>")
    parts.append(_table_html(pd.DataFrame([{
        "case": name, "motion time T [s]": c.motion_time, "payload [kg]": c.payload_mass,
        "gravity [m/s²]": c.gravity, "θf [deg]": round(math.degrees(c.theta_final), 6),
    } for name, c in study_cases.items()])))  # fmt: skip
    parts.append("<h2>Conventions</h2><p>What the paper leaves open, as this report takes "
                 "it; <i>changed</i> marks a value that differs from crosslink's "
                 "default.</p>")  # fmt: skip
    parts.append(_table_html(conventions_table(opts)))
    parts.append(_bands_html(bands_table(opts, [(1, name, section, opts.link_length)
                                                for name, section in study_sections.items()],
                                         1)))  # fmt: skip
    parts.append("<h2>The sections</h2>")
    parts.append(figure(sections_figure(study_sections)))

    for case_name in study_cases:
        rows = [r for r in result.results if r.case_name == case_name]
        parts.append(f"<h2>Case {e(case_name)}</h2>")
        warned = next((r.validity.warning for r in rows if r.validity.warning), "")
        if warned:
            parts.append(f'<p class="warning">{e(warned)}</p>')
        names = [r.section_name for r in rows]
        kinds = [r.section.kind for r in rows]
        sizes = [r.section.properties.area for r in rows]  # "best" among equal area only
        parts.append(figure(end_effector_figure(rows)))
        parts.append(figure(mpp_figure(rows)))
        parts.append(_side_by_side(
            figure(bar_figure(names, [r.measures.mpd for r in rows], "Most Probable Distance",
                              "MPD [mm]", scale=MM, kinds=kinds, areas=sizes)),
            figure(bar_figure(names, [r.measures.area for r in rows], "Ellipse area",
                              "area [mm²]", scale=MM2, kinds=kinds, areas=sizes))))  # fmt: skip

    parts.append("<h2>Results</h2>")
    parts.append(_table_html(results_table(result)))
    parts.append("<h2>The link as a beam, and its inertia</h2>")
    parts.append(_table_html(_beam_table(result)))
    step()

    parts.append("<h2>The paper's findings, under these conventions</h2>")
    try:
        findings = check_findings(run_study(None, None, opts))
    except CrosslinkError as err:
        parts.append(f"<p>Not evaluated: the paper's own study did not run under these "
                     f"conventions ({e(str(err))}).</p>")  # fmt: skip
    else:
        held = {True: "reproduced", False: "not reproduced", None: "not evaluated"}
        parts.append(_table_html(pd.DataFrame([
            {"": f.key, "the paper states": f.claim, "our result": held[f.reproduced],
             "our numbers": f.evidence} for f in findings])))  # fmt: skip
        parts.append("<p>We report what our model gives and do not tune toward the paper.</p>")
    step()

    parts.append("<h2>To compute it again</h2><p>This design file makes <code>crosslink "
                 "study --design FILE</code> compute the results table above (SI "
                 "units).</p>")  # fmt: skip
    parts.append(f"<pre>{e(write_design(study_sections, study_cases, opts))}</pre>")
    text = doc.html()
    step()
    return text


def arm_report(
    arm: Any,
    motion: Any,
    options: StudyOptions | None = None,
    control: Any = None,
    compare: Mapping[str, Section] | None = None,
    compare_link: int = 1,
    *,
    link: str | None = None,
    generated: dt.datetime | None = None,
    how: str = "",
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """The HTML report of a planar arm's worst-case study (:mod:`crosslink.multilink`).

    The arm as given, or (with ``compare``) each section on link ``compare_link`` in turn,
    the others fixed: the links, the motion and the control, every convention, the tip's
    runs with MPP and ellipse, the MPP close-up and the MPD and area bars, the results
    table, and the design file (:func:`crosslink.designfile.write_arm_design`) that makes
    ``crosslink study --design`` compute it again. The paper's findings concern its
    one-link arm: :func:`study_report` has them. ``progress(done, total)`` is called as for
    :func:`study_report`.

    Raises
    ------
    InvalidParameterError, ComputationTimeout, IntegrationError
        As :func:`crosslink.multilink.run_arm_study` and the design-file writer.
    """
    from .control import Control
    from .designfile import write_arm_design
    from .figures import bar_figure, end_effector_figure, mpp_figure
    from .multilink import compare_link_sections, run_arm_study

    _check_common(link, generated, how)
    check_progress(progress)
    step = _steps(progress)
    opts = options_from(options, {})
    ctrl = Control() if control is None else control
    design = write_arm_design(arm, motion, opts, ctrl, compare, compare_link)  # checks them
    if compare is None:
        name = "+".join(lk.section.kind for lk in arm.links)
        results = {name: run_arm_study(arm, motion, opts, ctrl)}
    else:
        results = compare_link_sections(arm, compare_link, dict(compare), motion, opts, ctrl)
    step()
    n = len(arm.links)
    doc = _Document(f"an arm of {n} link{'s' if n > 1 else ''}, {len(results)} "
                    f"design{'s' if len(results) > 1 else ''}", generated, how, link)  # fmt: skip
    e = html.escape
    if len(results) > 1:  # the answer first: which section on the compared link
        found = verdict(candidates_of_arms(results))
        doc.parts.append(f'<h2>Verdict</h2><p class="verdict">{html.escape(found.text)}</p>')
    doc.parts.append("<h2>The arm, its motion and its control</h2>")
    doc.parts.append(_table_html(pd.DataFrame([{
        "link": k, "section": ("each compared section" if compare is not None
                               and k == compare_link else lk.section.kind.replace("_", " ")),
        "length [m]": lk.length, "target angle [deg]": round(math.degrees(q), 6),
    } for k, (lk, q) in enumerate(zip(arm.links, motion.targets, strict=True), 1)])))  # fmt: skip
    doc.parts.append(f"<p>Motion time {motion.motion_time:g} s, payload {arm.payload_mass:g} kg, "
                     f"gravity {arm.gravity:g} m/s², control {e(ctrl.kind)}"
                     + (f" (bandwidth {ctrl.bandwidth:.4g} rad/s, damping {ctrl.damping:g}, "
                        f"feed-forward {'on' if ctrl.feedforward else 'off'})"
                        if ctrl.kind == "pd" else "") + ".</p>")  # fmt: skip
    doc.parts.append("<h2>Conventions</h2><p><i>changed</i> marks a value that differs from "
                     "crosslink's default.</p>")  # fmt: skip
    doc.parts.append(_table_html(conventions_table(opts)))
    links = [(k, name, sec, lk.length) for k, lk in enumerate(arm.links, 1)
             for name, sec in ((compare or {}).items() if compare and k == compare_link
                               else [(lk.section.kind, lk.section)])]  # fmt: skip
    doc.parts.append(_bands_html(bands_table(opts, links, len(arm.links))))
    rows = list(results.values())
    warned = next((r.validity.warning for r in rows if r.validity.warning), "")
    if warned:
        doc.parts.append(f'<p class="warning">{e(warned)}</p>')
    names = list(results)
    kinds = [r.arm.links[compare_link - 1].section.kind for r in rows]
    sizes = [r.arm.links[compare_link - 1].section.properties.area for r in rows]
    doc.parts.append("<h2>The tip's worst-case runs</h2>")
    doc.parts.append(doc.figure(end_effector_figure(rows)))
    doc.parts.append(doc.figure(mpp_figure(rows)))
    doc.parts.append(_side_by_side(
        doc.figure(bar_figure(names, [r.measures.mpd for r in rows],
                              "Most Probable Distance of the tip", "MPD [mm]", scale=MM,
                              kinds=kinds, areas=sizes)),
        doc.figure(bar_figure(names, [r.measures.area for r in rows],
                              "Ellipse area of the tip", "area [mm²]", scale=MM2,
                              kinds=kinds, areas=sizes))))  # fmt: skip
    doc.parts.append("<h2>Results</h2>")
    doc.parts.append(_table_html(pd.DataFrame({
        "design": [k.replace("_", " ") for k in names],
        "runs": [len(r.levels) for r in rows],
        "MPD [mm]": [r.measures.mpd * MM for r in rows],
        "semi-major [mm]": [r.measures.semi_major * MM for r in rows],
        "semi-minor [mm]": [r.measures.semi_minor * MM for r in rows],
        "area [mm²]": [r.measures.area * MM2 for r in rows],
        "minor/major [–]": [r.axis_ratio for r in rows],
        "warning": ["see warning above" if r.validity.warning else "" for r in rows],
    })))  # fmt: skip
    doc.parts.append("<p>The paper's findings concern its one-link arm: a report of one link "
                     "has them.</p>")  # fmt: skip
    step()
    step()  # no paper's study to run for an arm
    doc.parts.append("<h2>To compute it again</h2><p>This design file makes <code>crosslink "
                     "study --design FILE</code> compute the results above (SI "
                     "units).</p>")  # fmt: skip
    doc.parts.append(f"<pre>{e(design)}</pre>")
    text = doc.html()
    step()
    return text


#: The steps a report's ``progress`` counts.
REPORT_STEPS = 4


def _steps(progress: Callable[[int, int], None] | None) -> Callable[[], None]:
    """A function that reports one more of the :data:`REPORT_STEPS` steps done."""
    done = [0]

    def step() -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], REPORT_STEPS)

    return step


def _check_common(link: Any, generated: Any, how: Any) -> None:
    web = ("http://", "https://")
    if link is not None and (not isinstance(link, str) or not link.startswith(web)):
        raise InvalidParameterError("link", link, "an http:// or https:// address")
    if not isinstance(how, str):
        raise InvalidParameterError("how", how, "a text")
    if generated is not None and not isinstance(generated, dt.datetime):
        raise InvalidParameterError("generated", generated, "None or a datetime")


def _side_by_side(*figures: str) -> str:
    """Figures side by side where two fit (at least 480 px each), one above the other else."""
    return '<div class="figures">' + "".join(figures) + "</div>"


#: The script that draws the figures, before its ``Plotly.newPlot(id, figure, config);``
#: lines: there ``Plotly`` is :data:`_FIT`'s, which fits each figure to its box before
#: drawing it, and again when the box changes width (a rotated phone, a resized window).
#: Plotly neither wraps titles nor re-grids small multiples: at 390 px the sections and the
#: runs were three panels to a row of 100 px, their titles over each other, and the
#: figures' titles ran off the screen. As the dashboard's charts (``dashboard/livechart.py``
#: does the same): a figure whose ``layout.meta.grid`` is ``{n, columns, min_width,
#: row_height, gap, h_space}`` gets as many columns as fit at ``min_width`` px each; every
#: title wider than its room is broken at spaces into lines; no mode bar on a narrow box
#: or a touch screen (it covered the title), on hover elsewhere. Written without a closing
#: tag's ``<`` and ``/`` side by side, so that no text can end the script early.
_FIT = """
const CHAR = 0.56;  // average glyph width in em of the sans-serif font Plotly uses
const NARROW = 640;  // [px] narrower than this: no mode bar
function wrap(text, room, size) {
  if (typeof text !== "string" || text.includes("<")) return text;
  const fit = Math.max(8, Math.floor(room / (CHAR * size)));
  if (text.length <= fit) return text;
  const lines = [];
  let line = "";
  for (const word of text.split(" ")) {
    if (line && (line + " " + word).length > fit) { lines.push(line); line = word; }
    else line = line ? line + " " + word : word;
  }
  lines.push(line);
  return lines.join("<br>");
}
function regrid(layout, g, width) {
  const columns = Math.max(1, Math.min(g.columns, Math.floor(width / g.min_width)));
  const rows = Math.ceil(g.n / columns);
  const margin = layout.margin || {};
  const top = margin.t === undefined ? 80 : margin.t;
  const bottom = margin.b === undefined ? 80 : margin.b;
  const plot = rows * g.row_height + (rows - 1) * g.gap;
  layout.height = plot + top + bottom;
  const hs = columns > 1 ? g.h_space : 0;
  const w = (1 - (columns - 1) * hs) / columns;
  const cells = [];
  for (let k = 0; k < g.n; k++) {
    const row = Math.floor(k / columns), col = k % columns;
    const x0 = col * (w + hs), y1 = 1 - row * (g.row_height + g.gap) / plot;
    const cell = { x: [Math.max(0, x0), Math.min(1, x0 + w)],
                   y: [Math.max(0, y1 - g.row_height / plot), Math.min(1, y1)] };
    cells.push(cell);
    const s = k === 0 ? "" : String(k + 1);
    if (layout["xaxis" + s]) layout["xaxis" + s].domain = cell.x;
    if (layout["yaxis" + s]) layout["yaxis" + s].domain = cell.y;
  }
  (layout.annotations || []).slice(0, g.n).forEach((a, k) => {
    a.x = (cells[k].x[0] + cells[k].x[1]) / 2;
    a.y = cells[k].y[1];
    a.xref = "paper"; a.yref = "paper"; a.xanchor = "center"; a.yanchor = "bottom";
  });
  return columns;
}
function fitted(figure, width) {
  const layout = JSON.parse(JSON.stringify(figure.layout || {}));
  delete layout.width;  // the box's width, whatever it is
  layout.autosize = true;
  const title = layout.title;
  if (title && title.text) {
    const size = (title.font && title.font.size) || 17;
    title.text = wrap(title.text, width - 40, size);
    const extra = (title.text.split("<br>").length - 1) * Math.ceil(1.3 * size);
    if (extra) {  // room for the title's further lines, above the plot
      layout.margin = { ...(layout.margin || {}) };
      layout.margin.t = (layout.margin.t === undefined ? 80 : layout.margin.t) + extra;
      layout.height = (layout.height || 450) + extra;
    }
  }
  const g = layout.meta && layout.meta.grid;
  const columns = g ? regrid(layout, g, width) : 1;
  if (g) {
    const room = width / columns - 20;
    (layout.annotations || []).slice(0, g.n).forEach((a) => {
      a.text = wrap(a.text, room, (a.font && a.font.size) || 14);
    });
  }
  return { ...figure, layout };
}
function configFor(config, width) {
  const touch = window.matchMedia && window.matchMedia("(hover: none)").matches;
  return { ...config, displayModeBar: width < NARROW || touch ? false : "hover" };
}
function draw(div) {
  div.fitWidth = div.clientWidth;
  return window.Plotly.react(div, { ...fitted(div.figure, div.fitWidth),
                                   config: configFor(div.config, div.fitWidth) });
}
const resized = window.ResizeObserver && new ResizeObserver((entries) => {
  for (const { target } of entries) {
    if (Math.abs(target.clientWidth - target.fitWidth) > 40) draw(target);
  }
});
const Plotly = {
  newPlot(id, figure, config) {
    const div = document.getElementById(id);
    div.figure = figure;
    div.config = config;
    draw(div);
    if (resized) resized.observe(div);
  },
};
"""


def _script_json(fig: Any) -> str:
    r"""A figure's JSON for an inline script: ``</`` written ``<\/``, which JSON reads alike."""
    return fig.to_json().replace("</", "<\\/")


class _Document:
    """A report being written: its parts (HTML) and its figures, then the whole file."""

    def __init__(self, title: str, generated: dt.datetime | None, how: str,
                 link: str | None) -> None:  # fmt: skip
        e = html.escape
        when = (generated or dt.datetime.now(dt.UTC)).strftime("%Y-%m-%d %H:%M UTC")
        self.figures: list[tuple[str, Any]] = []
        self.parts = [
            f"<h1>crosslink report: {e(title)}</h1>",
            f"<p>Made {e(when)} by crosslink {e(__version__)}{e(', ' + how) if how else ''}. "
            "The worst-case technique of B. Naveen and B. K. Rout, <i>Performance Evaluation "
            "of Manipulators with Links of Different Cross Sections</i>, Materials Today: "
            "Proceedings 4 (2017) 1778–1787: every combination of the uncertain parameters at "
            "μ ± kσ, open loop, their mean end point (MPP), its distance from the target (MPD)"
            " and the performance ellipse.</p>",
        ]  # fmt: skip
        if link:
            self.parts.append(f'<p>Reopen these settings in the dashboard: <a href="{e(link)}">'
                              f"{e(link)}</a></p>")  # fmt: skip

    def figure(self, fig: Any) -> str:
        """A placeholder for ``fig``, drawn by plotly.js when the file opens."""
        self.figures.append((f"figure-{len(self.figures) + 1}", fig))
        return f'<div class="figure" id="{self.figures[-1][0]}"></div>'

    def html(self) -> str:
        """The whole file: the parts, plotly.js, and one script drawing every figure.

        Each figure is fitted to its box before it is drawn (see :data:`_FIT`).
        """
        from plotly.offline import get_plotlyjs

        config = {"displaylogo": False, "responsive": True}
        # "</" as "<\\/" (the same JSON string), so that no text can end the script early
        scripts = [f"Plotly.newPlot({json.dumps(div)}, {_script_json(fig)}, "
                   f"{json.dumps(config)});" for div, fig in self.figures]  # fmt: skip
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>crosslink report</title><style>{_STYLE}</style>"
            f"<script>{get_plotlyjs()}</script></head><body>\n"
            + "\n".join(self.parts)
            # the drawing in a function of its own, where Plotly is _FIT's
            + '\n<script>\n(() => {\n"use strict";' + _FIT + "\n".join(scripts)
            + "\n})();\n</script>\n</body></html>\n"
        )  # fmt: skip
