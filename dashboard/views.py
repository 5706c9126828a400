"""Tables and small page pieces shared by the pages (display units: mm, mm², deg)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

import pandas as pd
import streamlit as st

import crosslink
import crosslink.cost
from crosslink import plain
from crosslink.designfile import write_design
from crosslink.export import runs_csv, study_csv
from crosslink.model import UncertainArm, arm_parameter_names
from crosslink.propagation import MethodResult
from crosslink.study import combined_warning
from crosslink.verdict import Verdict, common_area, equal_area

from . import compute, custom, style
from . import params as P
from .sidebar import Inputs, open_group, stop_page

MM, MM2 = 1e3, 1e6

T = TypeVar("T")


#: What a table shows where a number does not apply to its row (Streamlit shows "None").
NOT_APPLICABLE = "–"


def numbers_table(table: pd.DataFrame, key: str) -> None:
    """A table whose columns with a unit (``[…]`` in the name) show four significant figures.

    A unit column with missing values (e.g. one family's dimension in a row of another) is
    shown as text, each number to four significant figures and each missing one as
    :data:`NOT_APPLICABLE` with the reason in the column's help, never as "None".
    """
    shown = table.copy()
    config: dict[str, Any] = {}
    for c in table.columns:
        if "[" not in c:
            continue
        numeric = pd.api.types.is_numeric_dtype(table[c])
        values = [float(v) for v in table[c]] if numeric else []
        if any(v != v for v in values):  # NaN
            shown[c] = [NOT_APPLICABLE if v != v else f"{v:.4g}" for v in values]
            config[c] = st.column_config.TextColumn(
                help=f"{NOT_APPLICABLE}: does not apply to this row")
        else:
            config[c] = st.column_config.NumberColumn(format="%.4g")
    st.dataframe(shown, hide_index=True, key=key, column_config=config)


def show_warnings(result: crosslink.StudyResult) -> None:
    """One st.warning for every section whose ellipse does not describe its runs.

    Issue 13: in case 2 six near-identical warnings (one per section) filled the first
    screen and pushed the chart below the fold.
    """
    text = combined_warning(result.results)
    if text:
        names = [style.name(r.section_name) for r in result.results if r.validity.warning]
        case = plain.markdown(result.results[0].case_name)
        st.warning(f"**{', '.join(names)}** (case {case}): {text}", icon=":material/warning:")


def show_verdict(box: object, found: Verdict, case: str = "") -> None:
    """The verdict, first on the page: which section and why (:mod:`crosslink.verdict`)."""
    where = f" (case {plain.markdown(case)})" if case else ""
    text = plain.markdown(found.text)
    label = "**Verdict**" + where
    show = getattr(box, "success" if found.chosen is not None else "info")
    show(f"{label}: {text}", icon=":material/verified:" if found.chosen is not None
         else ":material/balance:")  # fmt: skip


def least_metric(box: object, label: str, names: list[str], values: list[float],
                 areas: list[float], scale: float, unit: str) -> None:
    """The least of a measure as a metric, the section that has it named under it.

    Awarded only among the sections of equal area (the verdict's rule 1,
    :func:`crosslink.verdict.equal_area`): a section of another area is said to be left
    out, never crowned for being larger.
    """
    equal = equal_area(areas)
    among = [k for k in range(len(values)) if equal[k]]
    best = min(among, key=lambda k: values[k])
    name = style.name(names[best])
    box.metric(label, f"{values[best] * scale:.4g} {unit}", help=name)  # type: ignore[attr-defined]
    note = ""
    if len(among) < len(values):
        other = ", ".join(f"{style.name(names[k])} ({areas[k] * 1e6:.4g} mm²)"
                          for k in range(len(values)) if not equal[k])  # fmt: skip
        note = (f", among the {len(among)} of equal area ({common_area(areas) * 1e6:.4g} "
                f"mm²); left out: {other}")
    box.caption(f"best: **{name}**{note}")  # type: ignore[attr-defined]


def download_buttons(make: Callable[[], crosslink.StudyResult], stem: str) -> None:
    """Buttons for the study table and every run's end point (computed on click).

    A click does not rerun the page (``on_click="ignore"``). With the default rerun, which
    reached the server some 30 ms after the browser's request for the file, about one click
    in ten never downloaded and left the button disabled (measured in Chromium: 5 of 50
    clicks; none of 40 with this).
    """
    files = (
        ("Results table (CSV)", study_csv, "", "study"),
        ("Every run's end point (CSV)", runs_csv, "-runs", "runs"),
    )
    columns = st.columns(3)
    for column, (label, write, suffix, command) in zip(columns, files, strict=False):
        column.download_button(
            label, data=lambda write=write: write(make()), file_name=f"{stem}{suffix}.csv",
            mime="text/csv", key=f"dl_{stem}{suffix}", on_click="ignore",
            icon=":material/download:",
            help=f"The same file `crosslink {command} --design {stem}.toml` writes.",
        )  # fmt: skip
    columns[2].download_button(
        "Design file (TOML)", data=lambda: design_text(make()), file_name=f"{stem}.toml",
        icon=":material/download:",
        mime="application/toml", key=f"dl_{stem}_design", on_click="ignore",
        help="These sections, this case and every setting, in SI: `crosslink study --design "
        f"{stem}.toml` computes this page's results table byte for byte.",
    )  # fmt: skip


def design_text(result: crosslink.StudyResult) -> str:
    """The design file (TOML) that makes the command line compute ``result`` again."""
    sections = {r.section_name: r.section for r in result.results}
    cases = {r.case_name: r.case for r in result.results}
    return write_design(sections, cases, result.options)


def inertia_bars(
    names: Iterable[str], ti: Iterable[float], length: Iterable[float], key: str,
    kinds: Iterable[str] | None = None,
) -> None:  # fmt: skip
    """Side-by-side bars of the sum of inertias TI and the sensitivity vector length L.

    ``kinds``, the sections' families, colour the bars (default: by name, the paper's six).
    """
    left, right = st.columns(2)
    names = tuple(names)
    kinds = None if kinds is None else tuple(kinds)
    # TI has no better direction: the paper ranks it (finding f) but calls no value best.
    ti_bars = compute.bars(names, tuple(map(float, ti)), "Sum of inertias TI", "TI [kg·m²]",
                           mark_best=False, kinds=kinds)  # fmt: skip
    l_bars = compute.bars(names, tuple(map(float, length)),
                          "Vector length L (lower: less sensitive)", "L", kinds=kinds)  # fmt: skip
    style.chart(left, ti_bars, f"fig_{key}_ti")
    style.chart(right, l_bars, f"fig_{key}_l")


#: A core message's lengths in mm (:func:`dashboard.custom.lengths_in_mm`).
in_mm = custom.lengths_in_mm


def need_valid_inputs(inputs: Inputs) -> bool:
    """Say what to fix when the sidebar's case or options are invalid.

    A section left out for a bad input is said here too, above the results, so the page
    does not quietly draw one panel fewer (issue 13: the error sat below the fold of the
    sidebar, which a phone hides).
    """
    if inputs.left_out:
        lines = [f"**{plain.markdown(name)} left out**: {plain.markdown(reason)}"
                 for name, reason in inputs.left_out.items()]  # fmt: skip
        st.warning(
            "\n\n".join(lines) + "\n\nThe sidebar marks the input (on a phone, open it from "
            "the top left); every other section is shown.",
            icon=":material/warning:",
        )
        groups = dict.fromkeys(inputs.left_out_groups.get(n, "custom") for n in inputs.left_out)
        columns = st.columns(max(len(groups), 2))
        for column, group in zip(columns, groups, strict=False):
            names = [n for n in inputs.left_out if inputs.left_out_groups.get(n) == group]
            label = ", ".join(names) if group != "custom" else "your sections"
            column.button(f"Open the input of {label}", key=f"goto_{group}",
                          on_click=open_group, args=(group,), icon=":material/edit:",
                          help="Opens its group in the sidebar, where the input is "
                               "marked.")  # fmt: skip
    if inputs.ready:
        return True
    st.info(
        "Fix the setting marked in the sidebar to see results; the other pages and the "
        "Overview keep working.",
        icon=":material/info:",
    )
    return False


def affordable(
    cost: crosslink.cost.Cost,
    cost_with: Callable[[crosslink.Case, crosslink.StudyOptions], crosslink.cost.Cost],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
    first_fix: str = "",
) -> None:
    """Refuse, before it starts, a computation estimated to take more than the budget.

    The error stands where the results would be and says what would fit: ``first_fix``
    (the page's own, e.g. fewer samples), the longest motion time that fits, and any solver
    preset that fits. ``cost_with(case, options)`` estimates the same computation with
    another case or options. The page ends there; the sidebar is drawn.
    """
    if cost.seconds <= P.BUDGET:
        return
    fixes = [first_fix] if first_fix else []
    longest = crosslink.cost.longest_motion_time(lambda c: cost_with(c, options), case, P.BUDGET)
    if longest is not None:
        step = P.MOTION_TIME.step
        t_max = max(step, math.floor(longest / step) * step)
        fixes.append(f"a motion time of at most {t_max:g} s (Case)")
    for label, solver in P.SOLVERS.items():
        if solver != options.solver:
            other = cost_with(case, dataclasses.replace(options, solver=solver))
            if other.seconds <= P.BUDGET:
                fixes.append(f"the solver “{label}” (Conventions; about {other.seconds:.2g} s)")
                break
    fixes.append("a longer or heavier link (Conventions, payload), which lowers C")
    swings = math.sqrt(cost.stiffness) / (2 * math.pi)
    st.error(
        f"Not started: these settings would take up to about {cost.seconds:.0f} s to compute "
        f"({cost.runs:,} runs × ~{cost.evaluations:,} solver evaluations), more than the "
        f"{P.BUDGET:g} s this shared server gives one computation. The stiffest run has "
        f"C = T²·G/M = {cost.stiffness:.3g}: in its motion time the arm could swing "
        f"{swings:.0f} times as a pendulum, and the solver needs many small steps for each. "
        f"What would fit: {'; or '.join(fixes)}.",
        icon=":material/timer_off:",
    )
    stop_page()


def affordable_study(
    sections: dict[str, crosslink.Section], case: crosslink.Case, options: crosslink.StudyOptions
) -> None:
    """:func:`affordable` for the worst-case study of these sections in this case."""

    def cost_with(c: crosslink.Case, o: crosslink.StudyOptions) -> crosslink.cost.Cost:
        return compute.study_cost(sections, c, o)

    affordable(cost_with(case, options), cost_with, case, options)


def computed(make: Callable[[], T]) -> T:
    """Run a core computation; show a crosslink error where the results would be, and stop.

    The page ends there (:func:`~dashboard.sidebar.stop_page`) and the sidebar is drawn, so
    the user can change the input that caused it.
    """
    try:
        return make()
    except crosslink.CrosslinkError as err:
        st.error(str(err), icon=":material/warning:")
        stop_page()


# -- any arm: the paper's one link, or the sidebar's arm ------------------------------------
def corners(inputs: Inputs, section: crosslink.Section) -> int:
    """Runs of the worst-case design of the arm with ``section`` on link 1 (2^p)."""
    arm, case, options = inputs.arm, inputs.case, inputs.options
    assert arm is not None
    assert case is not None
    assert options is not None
    return 2 ** len(arm_parameter_names(arm.arm(section, case, options), options))


def affordable_arm(
    inputs: Inputs, runs: int, batches: int = 1, what: str = "",
    cost_of: Callable[[UncertainArm, int], crosslink.cost.Cost] | None = None,
    section: crosslink.Section | None = None, first_fix: str = "",
) -> None:  # fmt: skip
    """Refuse, before it starts, an arm's computation estimated past the budget.

    ``batches`` batches of ``runs`` runs of the arm (:func:`crosslink.cost.arm_batch_cost`),
    or ``cost_of(model, evaluations)`` of the arm with ``section`` on link 1 (default the
    first), from a probe of the arm with the first section on link 1 (cached per settings,
    itself stopped at ``params.PROBE_SHARE`` of the budget). The error stands where the
    results would be and says what would fit (``first_fix`` first); the page ends there,
    the sidebar drawn.
    """
    arm, case, options = inputs.arm, inputs.case, inputs.options
    assert arm is not None
    assert case is not None
    assert options is not None
    first = next(iter(inputs.sections.values()))
    limit = P.PROBE_SHARE * P.BUDGET
    evaluations = computed(lambda: compute.arm_probe(arm, first, case, options, limit))
    if evaluations is not None:
        model = arm.model(first if section is None else section, case, options)
        cost = (crosslink.cost.arm_batch_cost(model, runs, batches, evaluations=evaluations)
                if cost_of is None else cost_of(model, evaluations))  # fmt: skip
        if cost.seconds <= P.BUDGET:
            return
        head = (f"{what or 'these settings'} would take up to about {cost.seconds:.0f} s "
                f"({cost.runs:,} runs × ~{evaluations:,} solver evaluations) to compute, more "
                f"than the {P.BUDGET:g} s")  # fmt: skip
    else:
        head = (f"a probe of a few runs of {what or 'these settings'} alone took over {limit:g} "
                f"s, so all of them would take more than the {P.BUDGET:g} s")  # fmt: skip
    st.error(
        f"Not started: {head} this shared server gives one computation. What would fit: "
        f"{first_fix + ', ' if first_fix else ''}a shorter motion time (Case), a looser solver "
        "preset (Conventions), a lower PD bandwidth or fewer links (Arm), or fewer sections.",
        icon=":material/timer_off:",
    )
    stop_page()


def affordable_methods(inputs: Inputs, name: str, methods: Iterable[str], samples: int) -> None:
    """Refuse, before it starts, a propagation of the sidebar's arm past the budget.

    Every method is one computation, and so is each size of Methods' convergence study (a
    Monte Carlo of up to ``samples``): the dearest of them is what must fit. The paper's
    arm's cost in closed form, with its fixes (fewer samples, a shorter motion, a solver
    preset); an arm's from its probe (:func:`affordable_arm`).
    """
    case, options = inputs.case, inputs.options
    assert case is not None
    assert options is not None
    section = inputs.sections[name]
    checked = sorted({*methods, "monte-carlo"})
    if inputs.arm is not None:

        def dearest(model: UncertainArm, evaluations: int) -> crosslink.cost.Cost:
            return max((crosslink.cost.model_method_cost(model, m, samples, evaluations)
                        for m in checked), key=lambda cost: cost.seconds)  # fmt: skip

        affordable_arm(inputs, 0, what="these methods", cost_of=dearest, section=section,
                       first_fix="fewer samples (Samples)")
        return

    def costliest(c: crosslink.Case, o: crosslink.StudyOptions, n: int = samples
                  ) -> crosslink.cost.Cost:  # fmt: skip
        """The dearest of the page's computations with this case, options and N."""
        return max((crosslink.cost.method_cost(section, c, m, n, o) for m in checked),
                   key=lambda cost: cost.seconds)  # fmt: skip

    cost = costliest(case, options)
    if cost.seconds > P.BUDGET:
        fits = [int(n) for n in P.SAMPLES.options
                if costliest(case, options, int(n)).seconds <= P.BUDGET]  # fmt: skip
        affordable(cost, costliest, case, options,
                   f"at most {fits[-1]:,} samples (Samples)" if fits else "")  # fmt: skip


def method_result(inputs: Inputs, name: str, method: str, samples: int, seed: int
                  ) -> MethodResult:  # fmt: skip
    """One method's result for the sidebar's arm with section ``name`` (on link 1)."""
    case, options = inputs.case, inputs.options
    assert case is not None
    assert options is not None
    return computed(lambda: compute.method_result(inputs.arm, name, inputs.sections[name], case,
                                                  options, method, samples, seed))  # fmt: skip


def method_results(inputs: Inputs, name: str, methods: Sequence[str], samples: int, seed: int
                   ) -> list[MethodResult]:  # fmt: skip
    """Each method's result for the sidebar's arm with section ``name``, with progress."""
    results = []
    bar = st.progress(0.0, text="Propagating…")
    for k, method in enumerate(methods):
        results.append(method_result(inputs, name, method, samples, seed))
        bar.progress((k + 1) / max(1, len(methods)), text=f"{method} done")
    bar.empty()
    return results
