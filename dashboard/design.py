"""The Design page's pieces: its four questions, each a form, a run and its result.

Which tolerance matters (Sobol' indices), which dimensions are best (the optimiser), what
each family trades (a sweep's Pareto front) and how loose each tolerance may be (the
allocation). Each run goes to :mod:`dashboard.jobs` (a process of its own, at a lower
priority), so a long run never holds up the session's own page or any other session; a
fragment polls its progress twice a second and offers to stop it. A session runs one at a
time; its last result of each kind stays on the page.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import operator
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
import streamlit as st

import crosslink
import crosslink.cost
from crosslink import allocate, answer, gsa, optimise, plain, sweep
from crosslink.export import table_csv
from crosslink.figures import (
    DESIGN_AXES,
    allocation_figure,
    pareto_figure,
    sections_figure,
    sobol_figure,
)
from crosslink.model import UncertainArm
from crosslink.presets import example_section
from crosslink.sections import SECTION_TYPES, Polygon
from crosslink.study import resolve_cases
from crosslink.uncertainty import is_joint_angle

from . import custom, jobs, sessions, style, views
from . import params as P
from .arms import ArmInputs
from .sidebar import Inputs

MM = 1e3
#: Session keys: the run in progress, and the last finished run of each kind.
JOB, RESULTS = "design_job", "design_results"
#: How often the progress line is refreshed while a run is on [s].
POLL = 0.5
#: Families the optimiser and the sweep can take (a polygon's vertices are no dimensions).
FAMILIES = tuple(f for f, cls in SECTION_TYPES.items() if cls is not Polygon)
#: The measures a Pareto front can be drawn on (all minimised).
FRONT_MEASURES = ("deflection", "mpd", "mass", "area")  # default: mass across, deflection up
#: Objectives, in words.
OBJECTIVE_LABELS = {
    "mpd": "MPD (worst-case study)",
    "deflection": "static deflection, arm horizontal",
    "mass": "mass (free area only)",
    "area": "area (free area only)",
    "miss": "miss probability 1 − P(|e| ≤ ε)",
}
#: What the deflection objective means on a link of an arm (crosslink.optimise's module).
ARM_DEFLECTION = "the arm tip's static deflection, final pose"
#: The allocation's requirements, in words → kind.
REQUIREMENTS = {"P(|e| ≤ ε) ≥ target": "probability", "worst-case MPD ≤ X": "mpd"}
#: Sobol' base samples offered (powers of two; N (D + 2) runs).
SOBOL_SAMPLES = tuple(2**k for k in range(8, 17))
#: Designs per batched chunk of the page's sweeps.
SWEEP_CHUNK = 128
#: The allocation's choices of confirming Monte Carlo samples.
CONFIRM_SAMPLES = (10_000, 30_000, 100_000)
#: Sobol' base samples of the whole answer's ranking (the How loose tab's "Rank them too").
ANSWER_SOBOL = 512
#: Designs per family offered to the sweep.
SWEEP_DESIGNS = (32, 64, 128, 256, 512, 1024, 2048)


def _family_label(family: str) -> str:
    return f"{SECTION_TYPES[family].label} ({family})"


@dataclasses.dataclass(frozen=True)
class Context:
    """What every run of the page takes from the sidebar, and a key to tell it changed."""

    sections: dict[str, crosslink.Section]
    case: crosslink.Case
    options: crosslink.StudyOptions
    area: float
    arm: ArmInputs | None = None

    def key(self, section: str | None = None) -> str:
        """What a run depends on, as text: a run made with another key is out of date.

        The case, the options, the common area and the arm; and for a run of one section
        (Sobol', the allocation) that section. Not the other sections: adding the optimum
        or a Pareto design to them does not make the run that found it stale.
        """
        own = None if section is None else (section, self.sections.get(section))
        return repr((self.case, self.options, self.area, self.arm, own))

    def model(self, section: str) -> UncertainArm:
        """The sidebar's arm with ``section`` on link 1, as every question takes it.

        The paper's one-link arm in open loop, or the sidebar's arm of several links or
        under PD (:class:`crosslink.model.UncertainArm`).
        """
        sec = self.sections[section]
        if self.arm is None:
            return UncertainArm.link(sec, self.case, self.options, section)
        [(case_name, _)] = resolve_cases([self.case])  # as the one-link arm names it
        return UncertainArm.planar(self.arm.arm(sec, self.case, self.options),
                                   self.arm.motion(self.case), self.options, self.arm.control,
                                   section, case_name)  # fmt: skip

    def slot(self) -> optimise.ArmSlot | None:
        """Link 1 of the sidebar's arm, for the optimiser and the sweep.

        None for the paper's one-link arm, which they take by its case.
        """
        if self.arm is None:
            return None
        first = next(iter(self.sections.values()), crosslink.PAPER_SECTIONS["solid_circle"])
        return optimise.ArmSlot(self.arm.arm(first, self.case, self.options), 1,
                                self.arm.motion(self.case), self.arm.control)  # fmt: skip

    def designs_cost(self, section: crosslink.Section, designs: int, batches: int,
                     evaluations: int | None = None) -> crosslink.cost.Cost:  # fmt: skip
        """The cost of ``batches`` batches of ``designs`` designs like ``section``."""
        if self.arm is None:
            return crosslink.cost.designs_cost(section, self.case, designs, batches,
                                               self.options)  # fmt: skip
        model = self.model_of(section)
        return crosslink.cost.arm_designs_cost(model, designs, batches, evaluations)

    def model_of(self, section: crosslink.Section, name: str = "design") -> UncertainArm:
        """:meth:`model` of a section not (yet) among the sidebar's."""
        return dataclasses.replace(self, sections={**self.sections, name: section}).model(name)

    def arm_words(self) -> str:
        """The arm the questions are asked of, in words (for the page's headings)."""
        if self.arm is None:
            return "the one-link arm in open loop"
        control = "under joint PD" if self.arm.control.kind == "pd" else "in open loop"
        return (f"the {self.arm.n}-link arm {control} (link 1 takes the section, or the "
                "optimiser's and the sweep's designs)")


def context(inputs: Inputs) -> Context:
    """The sidebar's case, options, sections, arm and (if kept equal) common area [m²]."""
    assert inputs.case is not None  # valid: views.need_valid_inputs
    assert inputs.options is not None
    values = P.store()
    area = (
        P.to_si(values[P.AREA.key], 1_000_000) if values[P.EQUAL_AREA.key] else crosslink.PAPER_AREA
    )
    return Context(dict(inputs.sections), inputs.case, inputs.options, area, inputs.arm)


# -- the run in progress ---------------------------------------------------------------------
def _current() -> jobs.Job | None:
    """The session's long run (a Design run, or the sidebar's report), as the server has it.

    The server's record is the truth: a run submitted by a script run that a second click
    interrupted before it kept the run in the session (a double click) is found here, and
    kept, so the page shows it with its progress and its Stop.
    """
    job = st.session_state.get(JOB)
    if job is None:
        job = jobs.owned(sessions.session_id())
        if job is not None:
            st.session_state[JOB] = job
    return job


def _busy() -> bool:
    """Whether this session has a long run going (a Design run, or the sidebar's report)."""
    return _current() is not None


def _advice(what: str, values: Any, cost_of: Callable[[Any], crosslink.cost.Cost]
            ) -> Callable[[float], str]:  # fmt: skip
    """What would fit a limit: the largest of ``values`` whose cost does, or the sidebar's."""

    def fits(limit: float) -> str:
        fitting = [v for v in values if cost_of(v).seconds <= limit]
        if fitting:
            return f"at most {fitting[-1]:,} {what}"
        return "a shorter motion time or a looser solver preset (the sidebar)"

    return fits


def _start(job: jobs.Job, cost: crosslink.cost.Cost, fits: Callable[[float], str]) -> None:
    """Queue the run (from a form's submit): the page's panel then shows its progress.

    Admitted first by its cost estimate: a run estimated to take longer than a design run
    may (:func:`dashboard.jobs.time_limit`) is not started, and its outcome says so and
    what would fit (``fits(limit)``, the page's own advice). The run carries this
    session's id, so a second submission racing the first (a double click) gets the same
    run back, and a run whose tab was closed is stopped.
    """
    if _busy():
        return
    limit = jobs.time_limit()
    if cost.seconds > limit:
        st.session_state.setdefault(RESULTS, {})[job.kind] = dataclasses.replace(
            job, state=jobs.FAILED, error=f"not started: it would take up to about "
            f"{cost.seconds:.0f} s ({cost.runs:,} runs), more than the {limit:g} s a design "
            f"run may take on this server. What would fit: {fits(limit)}.")  # fmt: skip
        return
    jobs.watch_sessions(sessions.alive)
    try:
        st.session_state[JOB] = jobs.submit(dataclasses.replace(job, owner=sessions.session_id()))
    except jobs.JobRefused as err:
        st.session_state.setdefault(RESULTS, {})[job.kind] = dataclasses.replace(
            job, state=jobs.FAILED, error=str(err)
        )


def _stop() -> None:
    job = _current()
    if job is not None:
        job.stop()


def _progress() -> None:
    """The run in progress: a bar, the time, a stop button; at its end, the whole page."""
    job = _current()
    if job is None:
        return
    state = job.poll()
    if state in jobs.ENDED:
        st.session_state.pop(JOB, None)
        st.session_state.setdefault(RESULTS, {})[job.kind] = job
        st.rerun(scope="app")
    if state == jobs.QUEUED:
        ahead = job.ahead()
        text = (f"{job.label}: waiting for a free slot on the server ({jobs.running()} "
                f"running, {ahead} waiting before this one)")  # fmt: skip
    else:
        text = f"{job.label}: {job.fraction:.0%} after {job.seconds:.0f} s"
    left, right = st.columns([5, 1], vertical_alignment="bottom")
    left.progress(job.fraction, text=text)
    right.button("Stop", key="design_stop", on_click=_stop, icon=":material/stop_circle:",
                 help="Stop this run now; the page keeps the results of the others.")  # fmt: skip


def progress_panel() -> None:
    """The progress of this session's run, refreshed every :data:`POLL` s while it lasts.

    Always one container, empty when nothing runs: the elements after it keep their place.
    """
    with st.container():
        if _busy():
            st.fragment(_progress, run_every=POLL)()


def _outcome(kind: str, ctx: Context) -> Any:
    """The last finished run of ``kind``: its result, or None after saying why there is none."""
    job: jobs.Job | None = st.session_state.get(RESULTS, {}).get(kind)
    if job is None:
        return None
    if job.state == jobs.STOPPED:
        st.info(f"{job.label}: stopped after {job.seconds:.0f} s, before it finished.",
                icon=":material/stop_circle:")  # fmt: skip
        return None
    if job.state == jobs.FAILED:
        st.error(f"{job.label}: {views.in_mm(job.error)}", icon=":material/warning:")
        return None
    run_key, label, section = job.inputs
    note = f"{label}; computed in {job.seconds:.1f} s."
    if run_key != ctx.key(section):
        note += " The sidebar's settings have changed since: run it again to follow them."
    st.caption(note)
    return job.result


def _add_section(name: str, section: crosslink.Section) -> str:
    """Put a section among the user's own (sidebar, every page); the toast's text."""
    values = P.store()
    text = custom.section_text(name, section)
    same = [k for k in custom.KEYS if values[k] and custom.parse(values[k])[0] == name]
    free = [k for k in custom.KEYS if not values[k]]
    if not same and not free:
        return (f"Not added: you already have {custom.MAX_CUSTOM} sections of your own; "
                "remove one in the sidebar first.")  # fmt: skip
    values[(same or free)[0]] = text
    if values[P.CUSTOM_EQUAL.key]:
        # the area the sidebar re-solves your sections to (dashboard.sidebar._sections)
        common = (P.to_si(values[P.AREA.key], 1_000_000) if values[P.EQUAL_AREA.key]
                  else crosslink.PAPER_AREA)  # fmt: skip
        if not math.isclose(section.area, common, rel_tol=1e-6):
            # review finding: a free-area design was said to be compared, then re-solved to
            # the common area (or left out) by the sidebar without a word here
            return (f"{style.name(name)} is among your sections, at {section.area * 1e6:.1f} "
                    f"mm²; but the sidebar's \"{P.CUSTOM_EQUAL.label}\" (under Your sections) "
                    f"re-solves it to {common * 1e6:.1f} mm², which changes it (or leaves it "
                    f"out). Turn \"{P.CUSTOM_EQUAL.label}\" off to compare it as "
                    "found.")  # fmt: skip
    return f"{style.name(name)} is among your sections now: every page compares it."


def _section_choice(box: Any, names: list[str], key: str) -> str:
    """A choice of the sidebar's sections, the hollow trapezoid (the paper's example) first."""
    first = names.index("hollow_trapezoid") if "hollow_trapezoid" in names else 0
    return box.selectbox("Section", names, index=first, key=key,
                         format_func=lambda n: n.replace("_", " "))  # fmt: skip


def _short(text: str) -> str:
    return text if len(text) <= custom.MAX_NAME else text[: custom.MAX_NAME]


# -- which tolerance matters: Sobol' --------------------------------------------------------
def sobol_tab(ctx: Context) -> None:
    """Sobol' indices of one section's tip error: the form, the run, the bars."""
    st.markdown(
        "**Which tolerance drives the miss?** Sobol' indices split the variance of the tip's "
        "error among the uncertain parameters, each normal, centred in its band, with σ = "
        "half-width / σ-level (a joint's encoder and backlash errors uniform on theirs), as "
        "the propagation methods take them. First-order S₁: the "
        "share a parameter causes alone; total S_T: with all its interactions. The 95 % "
        "intervals come from 8 independent scramblings of the sample (SALib), narrowed by a "
        "control variate: the arm's tangent model."
    )
    names = list(ctx.sections)
    with st.form("design_sobol_form", border=True):
        c1, c2, c3 = st.columns(3)
        name = _section_choice(c1, names, "design_sobol_section")
        n = c2.select_slider("Base samples N", SOBOL_SAMPLES, value=4096,
                             key="design_sobol_samples",
                             help="A power of two; the analysis takes N (D + 2) runs "
                                  "(D parameters).")  # fmt: skip
        seed = c3.number_input("Seed", 0, 2**32 - 1, 0, key="design_sobol_seed")
        tangent = st.checkbox(
            "The arm's tangent model as a control variate (narrower intervals)", value=True,
            key="design_sobol_control",
            help="The tangent model (the tip error linear in the parameters) runs on a "
                 "sample of its own, 8 N, and on the arm's points; the indices are its own "
                 "plus the arm's difference from it. Off: the plain estimates. Both estimate "
                 "the same indices; the intervals say how close.",
        )  # fmt: skip
        go = st.form_submit_button("Run the Sobol' analysis", disabled=_busy(),
                                   icon=":material/play_arrow:")  # fmt: skip
    if go and name in ctx.sections:
        control = "tangent" if tangent else "none"
        label = (f"Sobol' indices of {style.name(name)}, N = {n:,}"
                 + (", tangent control" if tangent else ", plain"))  # fmt: skip
        model = ctx.model(name)
        try:
            evaluations = _probe(model)
        except crosslink.CrosslinkError as err:
            st.error(views.in_mm(str(err)), icon=":material/warning:")
            return

        def sobol_cost(samples: int) -> crosslink.cost.Cost:
            return crosslink.cost.arm_sobol_cost(model, samples, control, evaluations)

        _start(jobs.Job("sobol", label, gsa.sobol, (model, int(n), int(seed)),
                        inputs=(ctx.key(name), label, name), kwargs={"control": control}),
               sobol_cost(int(n)),
               _advice("base samples N", SOBOL_SAMPLES, sobol_cost))  # fmt: skip
        st.rerun()
    study = _outcome("sobol", ctx)
    if study is None:
        return
    for s in study.indices.values():
        st.markdown(f"- {plain.markdown(s.summary())}")
    style.chart(st, sobol_figure(study), "fig_design_sobol")
    views.numbers_table(_sobol_table(study), "design_sobol_table")
    st.download_button("Download the indices (CSV)", table_csv(study.frame()),
                       file_name="crosslink-sobol.csv", mime="text/csv",
                       key="dl_design_sobol", icon=":material/download:",
                       help="The file `crosslink sobol` writes for these settings.")  # fmt: skip


def _probe(model: UncertainArm) -> int | None:
    """A planar arm's evaluations per batch, measured once for every cost of a form.

    None for the paper's arm, whose cost is in closed form.
    """
    return None if model.runs is not None else crosslink.cost.probe_evaluations(model)


def _sobol_table(study: gsa.SobolStudy) -> pd.DataFrame:
    frame = study.frame()
    return pd.DataFrame({
        "output": frame["output"], "parameter": frame["parameter"],
        "S₁ [–]": frame["S1"], "± S₁ [–]": frame["S1_conf"],
        "S_T [–]": frame["ST"], "± S_T [–]": frame["ST_conf"],
    })  # fmt: skip


# -- which dimensions are best: the optimiser ------------------------------------------------
def optimise_tab(ctx: Context) -> None:
    """The optimiser: the form, the run, the optimum beside the paper's six."""
    st.markdown(
        "**Which dimensions are best?** Differential evolution over one family's dimensions "
        "(bounds: half to twice its example size), at the common area (one dimension "
        "re-solved to keep it) or with the area free, under the limits you set. It reports "
        "the active constraints and how far the optimum beats the best of the paper's six on "
        "the same objective. No local buckling is checked: thin walls are within the bounds."
    )
    with st.form("design_opt_form", border=True):
        c1, c2 = st.columns(2)
        family = c1.selectbox("Family", FAMILIES, index=FAMILIES.index("i_beam"),
                              format_func=_family_label, key="design_opt_family")  # fmt: skip
        labels = (OBJECTIVE_LABELS if ctx.arm is None
                  else {**OBJECTIVE_LABELS, "deflection": ARM_DEFLECTION})  # fmt: skip
        objective = c2.selectbox("Objective (minimised)", tuple(labels),
                                 format_func=lambda o: labels[o],
                                 key="design_opt_objective")  # fmt: skip
        equal = st.checkbox(f"Equal area: A = {ctx.area * 1e6:.2f} mm² (the sidebar's "
                            "common area)", value=True, key="design_opt_equal")  # fmt: skip
        c1, c2, c3 = st.columns(3)
        mass = c1.number_input("Mass at most [kg] (0: no limit)", 0.0, 1000.0, 0.0, 0.1,
                               key="design_opt_mass")  # fmt: skip
        safety = c2.number_input("Safety factor at least [–] (0: none)", 0.0, 1e4, 0.0, 1.0,
                                 key="design_opt_sf")  # fmt: skip
        freq = c3.number_input("First frequency at least [Hz] (0: none)", 0.0, 1e5, 0.0, 1.0,
                               key="design_opt_f1")  # fmt: skip
        c1, c2, c3 = st.columns(3)
        eps = c1.number_input("ε of the miss objective [mm]", 0.001, 1000.0, 6.0, 0.5,
                              key="design_opt_eps")  # fmt: skip
        generations = c2.number_input("Generations", 1, 200, 20, key="design_opt_gen")
        population = c3.number_input("Population per dimension", 4, 30, 8,
                                     key="design_opt_pop")  # fmt: skip
        go = st.form_submit_button("Run the optimiser", disabled=_busy(),
                                   icon=":material/play_arrow:")  # fmt: skip
    if go and equal and objective in ("mass", "area"):  # fixed by the area: refused here,
        # in the page's words, before a process is started for it
        st.error(f"The {objective} is the same for every design at equal area: untick "
                 f"\"Equal area\" to minimise it, or choose another objective.",
                 icon=":material/warning:")  # fmt: skip
    elif go:
        try:
            cons = optimise.DesignConstraints(
                area=ctx.area if equal else None, max_mass=mass or None,
                min_safety_factor=safety or None, min_frequency=freq or None,
            )  # fmt: skip
        except crosslink.CrosslinkError as err:
            st.error(views.in_mm(str(err)), icon=":material/warning:")
        else:
            label = (f"Optimum {SECTION_TYPES[family].label} for "
                     f"{labels[objective]}")  # fmt: skip
            start = example_section(family)
            members = int(population) * len(start.dimension_names())
            slot = ctx.slot()
            evaluations = None if slot is None else _probe(ctx.model_of(start))

            def optimise_cost(g: int) -> crosslink.cost.Cost:  # a generation is one batch
                return ctx.designs_cost(start, members, g + 1, evaluations)

            _start(jobs.Job(
                "optimise", label, optimise.optimise_section,
                (family, None if slot else ctx.case, objective, cons, ctx.options),
                {"epsilon": eps / MM if objective == "miss" else None,
                 "generations": int(generations), "population": int(population),
                 "slot": slot},
                inputs=(ctx.key(), label, None),
            ), optimise_cost(int(generations)),
                _advice("generations", range(1, int(generations)), optimise_cost))  # fmt: skip
            st.rerun()
    result = _outcome("optimise", ctx)
    if result is None:
        return
    st.markdown(plain.markdown(views.in_mm(result.summary())))
    name = _short(f"optimum {result.section.label}")
    shown = {**dict(crosslink.PAPER_SECTIONS), name: result.section}
    style.chart(st, sections_figure(shown, columns=4), "fig_design_optimum")
    st.caption("The optimum (last) beside the paper's six, all to one scale.")
    views.numbers_table(_optimum_table(result, name), "design_opt_table")
    left, right = st.columns(2)
    if left.button("Add the optimum to your sections", key="design_opt_add",
                   icon=":material/add:", help="It joins the sidebar's \"Your sections\" "
                   "and is compared on every page."):  # fmt: skip
        st.toast(_add_section(name, result.section))
    right.download_button("Download the optimum (CSV)",
                          table_csv(pd.DataFrame([{"case": ctx.case, **result.row()}])),
                          file_name="crosslink-optimum.csv", mime="text/csv",
                          key="dl_design_opt", icon=":material/download:")  # fmt: skip


def _optimum_table(result: optimise.OptimumResult, name: str) -> pd.DataFrame:
    """The optimum and the paper's six on the objective and every measure, display units."""
    rows = [{"section": name, "feasible": True, **result.measures}]
    for rec in result.paper.to_dict("records"):
        rows.append({"section": str(rec["section"]).replace("_", " "),
                     "feasible": bool(rec["feasible"]), **rec})  # fmt: skip
    frame = pd.DataFrame(rows)
    out = pd.DataFrame({"section": frame["section"], "meets the limits": frame["feasible"]})
    for key in optimise.MEASURES:
        if key in frame.columns and bool(frame[key].notna().any()):
            title, factor = DESIGN_AXES[key]
            out[title] = frame[key].astype(float) * factor
    return out


# -- what each family trades: a sweep's Pareto front -----------------------------------------
def pareto_study(
    families: list[str], designs: int, case: crosslink.Case, options: crosslink.StudyOptions,
    area: float | None, progress: Callable[[int, int], None] | None = None,
    slot: optimise.ArmSlot | None = None,
) -> tuple[sweep.SweepResult, pd.DataFrame]:  # fmt: skip
    """A one-case sweep and the paper's six on the same measures (a design run's task).

    With ``slot``, the designs (and the six) on that link of the sidebar's arm.
    """
    result = sweep.sweep_designs(families, designs, None if slot else {"case": case},
                                 options=options, area=area, chunk=SWEEP_CHUNK,
                                 progress=progress, slot=slot)  # fmt: skip
    paper = optimise.evaluate_designs(dict(crosslink.PAPER_SECTIONS), case, options, slot=slot)
    return result, paper


def pareto_tab(ctx: Context) -> None:
    """A sweep across families: the form, the run, the front (a click adds a design)."""
    st.markdown(
        "**What does each family trade?** A sweep draws designs of each family (a scrambled "
        "Sobol' sample of its dimensions, in the optimiser's bounds) and evaluates them all: "
        "the worst-case MPD, the mass and the static deflection. The **Pareto front** holds "
        "the designs no other design beats on both measures shown. Click a point to add it "
        "to your sections, compared on every page."
    )
    with st.form("design_sweep_form", border=True):
        families = st.multiselect(
            "Families", FAMILIES, default=["i_beam", "rectangular_tube", "hollow_circle",
                                           "hollow_rectangle"],
            format_func=_family_label, key="design_sweep_families",
        )  # fmt: skip
        c1, c2, c3 = st.columns(3)
        designs = c1.select_slider("Designs per family", SWEEP_DESIGNS, value=256,
                                   key="design_sweep_designs")  # fmt: skip
        x = c2.selectbox("Across (x)", FRONT_MEASURES, index=2, key="design_sweep_x",
                         format_func=lambda m: DESIGN_AXES[m][0])  # fmt: skip
        y = c3.selectbox("Up (y)", FRONT_MEASURES, index=0, key="design_sweep_y",
                         format_func=lambda m: DESIGN_AXES[m][0])  # fmt: skip
        equal = st.checkbox(f"Equal area: A = {ctx.area * 1e6:.2f} mm²", value=False,
                            key="design_sweep_equal",
                            help="Off: the dimensions are drawn freely, so mass and area "
                                 "vary too. On, every design has the same mass: the front "
                                 "is then on deflection and MPD alone.")  # fmt: skip
        go = st.form_submit_button("Run the sweep", disabled=_busy(),
                                   icon=":material/play_arrow:")  # fmt: skip
    if go:
        if not families:
            st.error("Families: choose at least one family to sweep.", icon=":material/warning:")
        elif x == y:
            st.error(f"Across and up are both {x}: choose two different measures.",
                     icon=":material/warning:")  # fmt: skip
        else:
            label = f"Sweep of {len(families)} families × {designs} designs"

            slot = ctx.slot()
            probes = {f: None if slot is None else _probe(ctx.model_of(example_section(f)))
                      for f in families}  # fmt: skip

            def sweep_cost(n: int) -> crosslink.cost.Cost:  # chunks of SWEEP_CHUNK designs
                chunks = [ctx.designs_cost(example_section(f), min(n, SWEEP_CHUNK),
                                           -(-n // SWEEP_CHUNK), probes[f])
                          for f in families]  # fmt: skip
                return functools.reduce(operator.add, chunks)

            _start(jobs.Job("sweep", label, pareto_study,
                            (list(families), int(designs), ctx.case, ctx.options,
                             ctx.area if equal else None),
                            inputs=(ctx.key(), label, None), kwargs={"slot": slot}),
                   sweep_cost(int(designs)),
                   _advice("designs per family", SWEEP_DESIGNS, sweep_cost))  # fmt: skip
            st.session_state["design_sweep_axes"] = (x, y)
            st.rerun()
    outcome = _outcome("sweep", ctx)
    if outcome is None:
        return
    result, paper = outcome
    frame = result.frame
    x, y = st.session_state.get("design_sweep_axes", ("mass", "deflection"))
    front = sweep.pareto_front(frame, (x, y))
    st.session_state["design_sweep_frame"] = frame
    st.markdown(
        f"**{len(frame):,} designs**; outlined, the Pareto front on "
        f"{DESIGN_AXES[x][0].split(' [')[0]} and "
        f"{DESIGN_AXES[y][0].split(' [')[0]}. Click a point to compare it."
    )
    fig = pareto_figure(frame, front, x, y, reference=paper)
    fig.update_layout(template=style.TEMPLATE)
    st.plotly_chart(fig, theme=None, key="design_pareto", on_select=_picked,
                    selection_mode="points", config={"displaylogo": False})  # fmt: skip
    skipped = {f: k for f, k in result.skipped.items() if k}
    note = f"{len(frame):,} designs, {int(front.sum())} on the front."
    if skipped:
        note += " Drawn points that made no valid design at this area: " + ", ".join(
            f"{f.replace('_', ' ')} {k}" for f, k in skipped.items()) + "."  # fmt: skip
    st.caption(note)
    table = frame[front].sort_values(x)
    shown = pd.DataFrame({"family": table["family"], "design": table["design"]})
    for key in ("mass", "deflection", "mpd", "safety_factor", "first_frequency"):
        title, factor = DESIGN_AXES[key]
        shown[title] = table[key] * factor
    for c in (c for c in table.columns if c.startswith("dim_")):
        shown[f"{c[4:]} [mm]"] = table[c] * MM
    views.numbers_table(shown, "design_front_table")
    frame_out = frame.copy()
    frame_out["pareto"] = front
    st.download_button("Download every design (CSV)", table_csv(frame_out),
                       file_name="crosslink-sweep.csv", mime="text/csv",
                       key="dl_design_sweep", icon=":material/download:")  # fmt: skip


def _picked() -> None:
    """A click on the front's chart: the point's design joins the user's sections."""
    event = st.session_state.get("design_pareto")
    frame = st.session_state.get("design_sweep_frame")
    points = (event or {}).get("selection", {}).get("points", [])
    if frame is None or not points:
        return
    messages = []
    for point in points[:1]:
        index = point.get("customdata")
        if isinstance(index, list):
            index = index[0] if index else None
        if not isinstance(index, int | float) or not 0 <= int(index) < len(frame):
            continue  # the paper's six carry no design
        row = frame.iloc[int(index)]
        dims = {c[4:]: float(row[c]) for c in frame.columns
                if c.startswith("dim_") and math.isfinite(row[c])}  # fmt: skip
        section = SECTION_TYPES[row["family"]](**dims)
        messages.append(_add_section(_short(f"{section.label} #{int(row['design'])}"), section))
    if messages:
        st.toast(" ".join(messages))


# -- how loose may each tolerance be: allocation ----------------------------------------------
def allocate_tab(ctx: Context) -> None:
    """Tolerance allocation: the form, the run, the bands beside the reference."""
    st.markdown(
        "**How loose may each tolerance be?** The widest symmetric tolerances under the "
        "cost model (the reciprocal Σ cᵢ/tᵢ unless you choose another) such that the tip "
        "lands within ε of the target with "
        "probability at least the target, allocated on the linearised tip and **confirmed by "
        "a Monte Carlo** of the full model (with its 95 % interval), or such that the "
        "worst-case MPD stays at most X (computed with the full model at every step), beside "
        "the sidebar's bands (the paper's ±0.1 %, ±0.2 %)."
    )
    names = list(ctx.sections)
    with st.form("design_alloc_form", border=True):
        c1, c2, c3 = st.columns(3)
        name = _section_choice(c1, names, "design_alloc_section")
        eps = c2.number_input("ε: accuracy radius [mm]", 0.001, 1000.0, 6.0, 0.5,
                              key="design_alloc_eps")  # fmt: skip
        target = c3.number_input("Target P(|e| ≤ ε) [–]", 0.5, 0.999999, 0.9973, 0.001,
                                 format="%.4f", key="design_alloc_target")  # fmt: skip
        c1, c2, c3 = st.columns(3)
        t_min = c1.number_input("Narrowest tolerance [%]", 0.0001, 1.0, 0.001, 0.001,
                                format="%.4f", key="design_alloc_min")  # fmt: skip
        t_max = c2.number_input("Widest tolerance [%]", 0.001, 50.0, 5.0, 0.5,
                                key="design_alloc_max")  # fmt: skip
        samples = c3.select_slider("Confirming Monte Carlo samples", CONFIRM_SAMPLES,
                                   value=100_000, key="design_alloc_samples")  # fmt: skip
        c1, c2 = st.columns([2, 1])
        requirement = c1.radio("Requirement", tuple(REQUIREMENTS), horizontal=True,
                               key="design_alloc_requirement",
                               help="The probability of landing within ε (allocated on the "
                                    "linearised tip, confirmed by Monte Carlo), or the "
                                    "worst-case MPD itself (the full model at every "
                                    "step).")  # fmt: skip
        max_mpd = c2.number_input("MPD at most [mm]", 1e-6, 1000.0, 0.1, 0.01, format="%.4f",
                                  key="design_alloc_mpd")  # fmt: skip
        weights_text = st.text_input(
            "Cost weights cᵢ (NAME=C, comma separated; others 1)", "",
            key="design_alloc_weights",
            placeholder=("e.g. link_length=5, torque_error=2" if ctx.arm is None
                         else "e.g. link1.length=5, joint1.torque=2"),
        )  # fmt: skip
        c1, c2, c3 = st.columns([1, 1, 2])
        cost_kind = c1.selectbox("Cost model", allocate.COST_MODELS, key="design_alloc_cost",
                                 help="Reciprocal: cᵢ/tᵢ, a band twice as tight costs twice "
                                      "as much. Exponential: cᵢ·exp(−k·tᵢ/rᵢ), rᵢ the "
                                      "sidebar's band: the cost falls e-fold (k = 1) with "
                                      "each widening by it.")  # fmt: skip
        rate = c2.number_input("Rate k (exponential) [–]", 0.01, allocate.MAX_RATE, 1.0, 0.5,
                               key="design_alloc_rate")  # fmt: skip
        grade_text = c3.text_input(
            "Cost per IT grade (the grade search; empty: by the model)", "",
            key="design_alloc_grade_costs", placeholder="e.g. IT6=8, IT7=5, IT9=2.5, IT11=1.6",
            help="A size's cost at each ISO 286-1 grade (times its weight): the grade search "
                 "then coarsens where this table saves most and offers only these "
                 "grades.")  # fmt: skip
        grades = st.checkbox(
            "Search the ISO 286-1 grades too (by probability)", False,
            key="design_alloc_grades",
            help="The coarsest IT grade of each size that still meets the target, from the "
                 "allocation; confirmed by Monte Carlo on the same samples (one more "
                 "run).")  # fmt: skip
        rank = st.checkbox(
            f"Rank them too: the whole answer (Sobol' total indices, N = {ANSWER_SOBOL:,}, "
            "and the grades)", False, key="design_alloc_rank",
            help="Which tolerance matters and how loose each may be, in one table: the "
                 "parameters ranked by their total index of the tip's distance, each with "
                 "today's band, the allowed one in mm (arcsec for a joint's angle) and its "
                 "grade, MC-confirmed (by probability). `crosslink answer` gives the "
                 "same.")  # fmt: skip
        go = st.form_submit_button("Allocate the tolerances", disabled=_busy(),
                                   icon=":material/play_arrow:")  # fmt: skip
    def submit() -> None:  # a bad input says so here and keeps the last result below
        try:
            weights = parse_weights(weights_text)
        except ValueError as err:  # the user's own text, shown as text
            st.error(f"Cost weights: {plain.markdown(str(err))}", icon=":material/warning:")
            return
        try:
            cost = allocate.CostModel(cost_kind, rate if cost_kind == "exponential" else 1.0,
                                      parse_weights(grade_text) or None)  # fmt: skip
        except (ValueError, crosslink.CrosslinkError) as err:
            st.error(f"Cost per IT grade: {plain.markdown(str(err))}",
                     icon=":material/warning:")  # fmt: skip
            return
        if rank and REQUIREMENTS[requirement] == "mpd":
            st.error("Rank them too: the whole answer is by probability (P(|e| ≤ ε)); choose "
                     "that requirement, or untick it for an MPD allocation.",
                     icon=":material/warning:")  # fmt: skip
            return
        if cost.grades and not (grades or rank):
            st.error("Cost per IT grade: it prices the grade search; tick \"Search the ISO "
                     "286-1 grades too\" (or \"Rank them too\"), or leave it empty.",
                     icon=":material/warning:")  # fmt: skip
            return
        if cost.grades and REQUIREMENTS[requirement] == "mpd":
            st.error("Cost per IT grade: an MPD requirement has no grade search; leave it "
                     "empty.", icon=":material/warning:")  # fmt: skip
            return
        if t_max < t_min:
            st.error(f"Widest tolerance = {t_max:g} % is invalid: must be at least the "
                     f"narrowest, {t_min:g} %.", icon=":material/warning:")  # fmt: skip
            return
        common = {"weights": weights or None, "min_tolerance": t_min / 100,
                  "max_tolerance": t_max / 100, "cost": cost}  # fmt: skip
        shown = style.name(name)
        mpd = REQUIREMENTS[requirement] == "mpd"
        graded = grades or rank  # the whole answer searches the grades
        model = ctx.model(name)
        if mpd:
            label = f"Tolerances of {shown} for a worst-case MPD ≤ {max_mpd:g} mm"
            job = jobs.Job("allocate", label, allocate.allocate_mpd, (model, max_mpd / MM),
                           common, inputs=(ctx.key(name), label, name))  # fmt: skip
        elif rank:
            label = (f"Ranked tolerances of {shown} for P(|e| ≤ {eps:g} mm) ≥ "
                     f"{target:g}")  # fmt: skip
            job = jobs.Job("allocate", label, answer.answer, (model, eps / MM, float(target)),
                           {**common, "confirm_samples": int(samples),
                            "samples": ANSWER_SOBOL},
                           inputs=(ctx.key(name), label, name))  # fmt: skip
        else:
            label = f"Tolerances of {shown} for P(|e| ≤ {eps:g} mm) ≥ {target:g}"
            job = jobs.Job("allocate", label, allocate.allocate,
                           (model, eps / MM, float(target)),
                           {**common, "samples": int(samples), "grades": bool(grades)},
                           inputs=(ctx.key(name), label, name))  # fmt: skip
        try:
            evaluations = _probe(model)
        except crosslink.CrosslinkError as err:
            st.error(views.in_mm(str(err)), icon=":material/warning:")
            return

        def allocation_cost(n: int | None) -> crosslink.cost.Cost:
            estimate = crosslink.cost.arm_allocation_cost(model, n, evaluations,
                                                          graded and not mpd)  # fmt: skip
            if rank and not mpd:
                estimate = estimate + crosslink.cost.arm_sobol_cost(
                    model, ANSWER_SOBOL, evaluations=evaluations)  # fmt: skip
            return estimate

        _start(job, allocation_cost(None if mpd else int(samples)),
               _advice("confirming samples", () if mpd else CONFIRM_SAMPLES,
                       allocation_cost))  # fmt: skip
        st.rerun()

    if go and name in ctx.sections:
        submit()
    result = _outcome("allocate", ctx)
    if result is None:
        return
    if isinstance(result, answer.ToleranceAnswer):
        _answer_table(result)
        result = result.allocation
    st.markdown(plain.markdown(views.in_mm(result.summary())))
    style.chart(st, allocation_figure(result), "fig_design_allocation")
    drawn = result.drawn()
    angle = np.array([is_joint_angle(n) for n in result.names])
    newton = np.isfinite(result.newton)  # a torque error given in N·m: read in N·m
    table = pd.DataFrame({
        "parameter": list(result.names),
        "allocated ± [%]": np.where(angle | newton, np.nan, result.tolerances * 100),
        "reference ± [%]": np.where(angle | newton, np.nan, result.reference * 100),
        "allocated ± [arcsec]": np.where(angle, np.degrees(result.tolerances) * 3600, np.nan),
        "times wider [–]": result.widening,
        "nominal [mm]": np.where(result.sizes, result.nominal * 1e3, np.nan),
        "allowed ± [mm]": np.where(result.sizes, drawn["allowed"] * 1e3, np.nan),
        "coarsest IT grade": drawn["it_grade"], "ISO 2768 class": drawn["iso2768"],
        "cost weight cᵢ [–]": result.weights,
        "share of the cost [%]": result.cost_shares * 100,
    })  # fmt: skip
    if newton.any():
        table.insert(4, "allowed ± [N·m]", np.where(newton, drawn["allowed"], np.nan))
        table.insert(5, "reference ± [N·m]", np.where(newton, result.reference * result.newton,
                                                      np.nan))  # fmt: skip
    graded = getattr(result, "graded", None)
    if graded is not None:
        table["searched grade"] = list(graded.grades)
        table["grade's ± [mm]"] = np.where(result.sizes, graded.tolerances * result.nominal
                                           * 1e3, np.nan)  # fmt: skip
        table["share of the grades' cost [%]"] = graded.shares * 100
    views.numbers_table(table, "design_alloc_table")
    st.caption("The grade and the class are the coarsest whose band (±IT/2; ± the class's "
               "deviation) stays within the allowed ±, read off this allocation; its "
               "confirmation above is for the allowed bands, which are at least as "
               "wide.")  # fmt: skip
    st.download_button("Download the allocation (CSV)", table_csv(result.frame()),
                       file_name="crosslink-allocation.csv", mime="text/csv",
                       key="dl_design_alloc", icon=":material/download:",
                       help="The file `crosslink allocate` writes for these settings.")  # fmt: skip


def _answer_table(found: answer.ToleranceAnswer) -> None:
    """The whole answer first: the parameters ranked, each with its band and its grade."""
    r = found.ranking
    st.markdown(f"**Ranked by their total index of the tip's distance** (N = "
                f"{r.base_samples:,}; the interval is 95 %), with today's band and the "
                "allowed one:")  # fmt: skip
    table = found.table()
    shown = pd.DataFrame({
        "rank": table["rank"], "parameter": table["parameter"],
        "total index S_T": table["total index"], "unit": table["unit"],
        "today ±": table["today ±"], "allowed ±": table["allowed ±"],
        "coarsest IT grade": table["coarsest IT"], "searched grade": table["searched grade"],
        "grade's ±": table["grade's ±"], "share of the cost [%]": table["share of the cost [%]"],
    })  # fmt: skip
    views.numbers_table(shown, "design_answer_table")
    ties = r.unranked()
    if ties:
        st.caption("Not ranked at this N (their intervals overlap): "
                   + "; ".join(f"{a} and {b}" for a, b in ties) + ".")  # fmt: skip
    st.download_button("Download the whole answer (CSV)", table_csv(found.frame()),
                       file_name="crosslink-answer.csv", mime="text/csv",
                       key="dl_design_answer", icon=":material/download:",
                       help="The file `crosslink answer` writes for these settings.")  # fmt: skip


def parse_weights(text: str) -> dict[str, float]:
    """``"a=2, link_length=5"`` → ``{"a": 2.0, "link_length": 5.0}``; ValueError saying why."""
    out: dict[str, float] = {}
    for item in (p.strip() for p in text.split(",")):
        if not item:
            continue
        name, sep, value = item.partition("=")
        name = name.strip()
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        heaviest = allocate.MAX_WEIGHT
        if not sep or not name or not (math.isfinite(number) and 0 < number <= heaviest):
            raise ValueError(f"{item!r} must be NAME=C with a number C > 0 and <= {heaviest:g}")
        out[name] = number
    return out


#: The page's tabs' contents, in the order of :data:`dashboard.params.DESIGN_TAB`.
TABS = (sobol_tab, optimise_tab, pareto_tab, allocate_tab)
