"""The sidebar: every setting of a study, shown on every page, turned into core objects.

:func:`settings` first builds the sections, the case and the :class:`crosslink.StudyOptions`
from the session's stored settings (:func:`dashboard.params.store`, in display units,
converted to SI here), so every :class:`crosslink.CrosslinkError` is known before anything
is drawn. It then draws the settings in groups; only an open group draws its inputs, which
keeps each rerun small (a collapsed group costs one element, not a dozen). An error is shown
right under the input that caused it when its group is open, and right under the group's
header when it is collapsed. A bad section only removes that section; a bad case or option
stops the study until it is fixed, and says so.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import urllib.parse
from collections.abc import Callable, Iterator
from typing import Any, NoReturn, cast

import streamlit as st

import crosslink
from crosslink import plain, planar
from crosslink.control import Control
from crosslink.model import arm_parameter_names, band_rows, check_bands
from crosslink.presets import case_label
from crosslink.report import arm_report, study_report
from crosslink.sections import SECTION_TYPES
from crosslink.study import parameter_names
from crosslink.uncertainty import check_worst_case, drawing_from_text

from . import bandtable, custom, style
from . import params as P
from .arms import ArmInputs


@dataclasses.dataclass(frozen=True)
class Inputs:
    """What the sidebar produced.

    Attributes
    ----------
    sections : dict
        Valid sections by name (invalid ones are left out and reported in ``errors``).
    case : crosslink.Case or None
        The case, or None if one of its inputs is invalid.
    options : crosslink.StudyOptions or None
        The options, or None if one of them is invalid.
    errors : dict
        Setting key (or section name) → message, for every input that is invalid.
    custom : dict
        URL key → text of every section of one's own in the settings (valid or not).
    arm : ArmInputs or None
        The arm when it is not the paper's (more links, or feedback); None for the paper's.
    left_out : dict
        Section name → why it is left out (sizes in mm), for the notice above the results.
    left_out_groups : dict
        Section name → the sidebar group that holds its input (for the notice's button).
    """

    sections: dict[str, crosslink.Section]
    case: crosslink.Case | None
    options: crosslink.StudyOptions | None
    errors: dict[str, str]
    custom: dict[str, str] = dataclasses.field(default_factory=dict)
    arm: ArmInputs | None = None
    left_out: dict[str, str] = dataclasses.field(default_factory=dict)
    left_out_groups: dict[str, str] = dataclasses.field(default_factory=dict)

    @property
    def ready(self) -> bool:
        """Whether a study can run (valid case, options and arm, at least one section)."""
        return (self.case is not None and self.options is not None and bool(self.sections)
                and not any(key in self.errors for key in P.ARM_KEYS))  # fmt: skip


def _message(p: P.Param, value: float, err: object) -> str:
    return f"**{p.label} = {value:g}** — {err}"


def _case(v: dict[str, Any], errors: dict[str, str]) -> crosslink.Case | None:
    try:
        return crosslink.Case(
            motion_time=v["T"],
            payload_mass=v["payload"],
            gravity=v["g"] if v["gravity_on"] else 0.0,
            theta_final=P.degrees_to_radians(v["theta"]),
        )
    except crosslink.InvalidParameterError as err:
        where = {
            "motion_time": P.MOTION_TIME,
            "payload_mass": P.PAYLOAD,
            "gravity": P.GRAVITY,
            "theta_final": P.THETA,
        }.get(err.parameter, P.MOTION_TIME)
        errors[where.key] = _message(where, v[where.key], err)
        return None


def _options(v: dict[str, Any], errors: dict[str, str]) -> crosslink.StudyOptions | None:
    bands = {}
    for name, (lo, hi) in P.TOLERANCES.items():
        try:
            bands[name] = crosslink.Band(P.to_si(v[lo.key], 100), P.to_si(v[hi.key], 100))
        except crosslink.InvalidParameterError as err:
            what = lo.label.split(":")[0]
            if err.parameter == "band.upper":  # in the sliders' own words and unit
                errors[hi.key] = (f"{what} band: the upper deviation ({v[hi.key]:g} %) must be "
                                  f"at least the lower one ({v[lo.key]:g} %); move one of the "
                                  "two.")  # fmt: skip
            else:
                errors[hi.key] = f"{what} band: {err}"
    if len(bands) < len(P.TOLERANCES):
        return None
    if v[P.YOUNGS_TOL.key] > 0:
        bands["youngs_modulus"] = crosslink.Band.symmetric(P.to_si(v[P.YOUNGS_TOL.key], 100))
    try:
        drawing = drawing_from_text(v[P.DRAWING.key])
    except crosslink.InvalidParameterError as err:
        errors[P.DRAWING.key] = f"**Bands as on the drawing** — {plain.markdown(str(err))}"
        return None
    arcsec = math.pi / 180 / 3600
    joint = crosslink.JointErrors(offset=v[P.JOINT_OFFSET.key] * arcsec,
                                  counts=int(v[P.ENCODER.key]),
                                  backlash=v[P.BACKLASH.key] * 60 * arcsec)  # fmt: skip
    joints = (joint,) if joint != crosslink.JointErrors() else ()
    try:
        tolerances = crosslink.Tolerances(**bands, sigma_level=v["sigma"], worst_case_level=v["wc"],
                                          drawing=drawing, joints=joints)  # fmt: skip
        return crosslink.StudyOptions(
            link_length=v["l"],
            density=v["rho"],
            in_plane_axis=v["axis"],
            tolerances=tolerances,
            torque_error=v["torque"],
            covariance=v["cov"],
            ellipse_scale=v["s"],
            solver=P.SOLVERS[v["solver"]],
            # E and yield strength of the beam measures: the named material's, else steel's
            material=v["material"] if v["material"] in crosslink.MATERIALS else "steel",
            elastic=v["elastic"],
        )
    except crosslink.InvalidParameterError as err:
        where = {"link_length": P.LINK_LENGTH, "tolerances.youngs_modulus": P.YOUNGS_TOL}.get(
            err.parameter, P.WORST_CASE_LEVEL
        )
        arm = int(v[P.LINKS.key]) > 1 or v[P.CONTROL.key] != "open-loop"
        errors[where.key] = (
            (f"**{where.label} = {v[where.key]:g}** — an arm's links take their materials' E:"
             " set 0, or go back to one link in open loop." if arm else
             f"**{where.label} = {v[where.key]:g}** — E moves the end point only through the "
             "link's deflection: turn on the elastic link under Conventions, or set 0.")
            if where is P.YOUNGS_TOL
            else _message(where, v[where.key], err)
        )  # fmt: skip
        return None


def _sections(
    v: dict[str, Any], errors: dict[str, str], solved: dict[str, str],
    left_out: dict[str, str], slots: dict[str, str],
) -> dict[str, crosslink.Section]:  # fmt: skip
    """The sections compared; ``slots`` gets the name of each of one's own that is among
    them, by its slot's key.
    """  # noqa: D205
    sections = {}
    area = P.to_si(v["area"], 10**6)
    for name, paper in crosslink.PAPER_SECTIONS.items():
        dims = P.dimension_params(name)
        free = paper.equal_area_dimension if v["equal"] else None
        given = {d: P.to_si(v[p.key], 1000) for d, p in dims.items() if d != free}
        try:
            section = paper.replace(**given)
            if free is not None:
                section = crosslink.solve_equal_area(section, area, free)
                solved[name] = (
                    f"{free} = {getattr(section, free) * 1e3:.3f} mm (solved for equal area)"
                )
            sections[name] = section
        except crosslink.CrosslinkError as err:
            reason = custom.in_mm(err)  # the form's unit, not the core's metres
            left_out[name.replace("_", " ")] = reason
            dim = getattr(err, "parameter", "").removeprefix(f"{name}.")
            if dim in dims and dim != free:
                errors[dims[dim].key] = _message(dims[dim], v[dims[dim].key], reason)
            else:
                errors[name] = reason
    for key in custom.KEYS:
        if not v[key]:
            continue
        name, section = custom.parse(v[key])  # the store holds only valid texts
        if name in crosslink.PAPER_SECTIONS or name in sections:
            errors[key] = (f"**{plain.markdown(name)}** is left out: the name is taken by "
                           "another section. Remove it and add it under another name.")  # fmt: skip
            left_out[name] = "its name is taken by another section"
            continue
        if v["cs_equal"]:  # off: its own area, whatever the paper's six do
            # the common area of the six when they are kept equal, else the paper's own
            common = area if v["equal"] else crosslink.PAPER_AREA
            free = section.equal_area_dimension
            try:
                section = crosslink.solve_equal_area(section, common, free)
            except crosslink.CrosslinkError as err:
                reason = custom.in_mm(err)
                errors[key] = (f"**{plain.markdown(name)}** is left out: it cannot be "
                               f"re-solved to the common area ({reason}). Change it, or turn "
                               f"off \"{P.CUSTOM_EQUAL.label}\" to keep its own area.")  # fmt: skip
                left_out[name] = reason
                continue
            solved[key] = (
                f"{free} = {section.dimensions[free] * 1e3:.3f} mm (re-solved to the common "
                f"area, {common * 1e6:.6g} mm²)"
            )
        sections[name] = section
        slots[key] = name
    return sections


def _arm_report_refusal(arm: ArmInputs, sections: dict[str, crosslink.Section],
                        case: crosslink.Case | None, options: crosslink.StudyOptions | None
                        ) -> str:  # fmt: skip
    """Why an arm's report cannot start ("" if it can): its runs past the budget.

    The report integrates what Explore does (every section on link 1, one batch): estimated
    from the probe the arm pages share (:func:`dashboard.compute.arm_probe`, cached).
    """
    from . import compute

    assert case is not None  # ready
    assert options is not None
    first = next(iter(sections.values()))
    limit = P.PROBE_SHARE * P.BUDGET  # as the pages' probe
    try:
        evaluations = compute.arm_probe(arm, first, case, options, limit)
    except crosslink.CrosslinkError:
        return ""  # the page says why the arm cannot run
    runs = sum(2 ** len(arm_parameter_names(arm.arm(s, case, options), options))
               for s in sections.values())  # fmt: skip
    if evaluations is not None:
        cost = crosslink.cost.arm_batch_cost(arm.model(first, case, options), runs,
                                             evaluations=evaluations)  # fmt: skip
        if cost.seconds <= P.BUDGET:
            return ""
    return (f"Not available: the report would take more than the {P.BUDGET:g} s this shared "
            "server gives one computation; the page says what would fit.")


def _arm(
    v: dict[str, Any],
    errors: dict[str, str],
    sections: dict[str, crosslink.Section],
    options: crosslink.StudyOptions | None,
    slots: dict[str, str],
) -> ArmInputs | None:
    """The arm, or None for the paper's (one link, open loop); errors at their inputs.

    Links 2 and 3 take a paper section by its name or one's own by its slot (``slots``:
    the names of those among ``sections``).
    """
    n = int(v[P.LINKS.key])
    if n == 1 and v[P.CONTROL.key] == "open-loop":
        return None
    if options is not None and options.tolerances.youngs_modulus is not None:
        errors[P.YOUNGS_TOL.key] = (f"**{P.YOUNGS_TOL.label} = {v[P.YOUNGS_TOL.key]:g}** — an "
                                    "arm's links take their materials' E: set 0, or go back "
                                    "to one link in open loop.")  # fmt: skip
        return None
    others, names = [], []
    for k in range(2, n + 1):
        key = P.LINK_SECTIONS[k].key
        chosen = v[key]
        if chosen in custom.KEYS and not v[chosen]:
            errors[key] = (f"**Link {k}: your section {custom.KEYS.index(chosen) + 1}** is not "
                           "there: add it under Your sections, or choose another.")  # fmt: skip
            continue
        name = slots.get(chosen) if chosen in custom.KEYS else chosen
        if name is None or name not in sections:
            shown = custom.parse(v[chosen])[0] if name is None else name  # valid texts only
            where = "under Your sections" if chosen in custom.KEYS else "under its section"
            errors[key] = (
                f"**Link {k}: {plain.markdown(shown.replace('_', ' '))}** is left out (an "
                f"input of it is invalid): fix it {where}, or choose another.")  # fmt: skip
            continue
        names.append(name)
        if options is not None:  # else the sidebar says what to fix in the options
            others.append(planar.Link(sections[name], v[P.LINK_LENGTHS[k].key],
                                      options.material, options.density,
                                      options.in_plane_axis))  # fmt: skip
    targets = (
        P.degrees_to_radians(v[P.THETA.key]),
        *(P.degrees_to_radians(v[P.JOINT_TARGETS[k].key]) for k in range(2, n + 1)),
    )
    control = Control(v[P.CONTROL.key], 2 * math.pi * v[P.BANDWIDTH.key],
                                feedforward=v[P.FEEDFORWARD.key])  # fmt: skip
    if len(others) < n - 1:
        return None
    return ArmInputs(tuple(others), targets, control, tuple(names))


def _band_links(
    options: crosslink.StudyOptions, sections: dict[str, crosslink.Section],
    arm: ArmInputs | None, v: dict[str, Any],
) -> list[tuple[int, str, crosslink.Section, float]]:  # fmt: skip
    """(link, label, section, length [m]) of every link the study gives a band to."""
    links = [(1, name, section, options.link_length) for name, section in sections.items()]
    if arm is not None:
        links += [(k, arm.name_of(k), link.section, link.length)
                  for k, link in enumerate(arm.others, 2)]  # fmt: skip
    return links


def _drawing_fits(
    options: crosslink.StudyOptions, sections: dict[str, crosslink.Section],
    arm: ArmInputs | None, v: dict[str, Any], errors: dict[str, str],
) -> bool:  # fmt: skip
    """Whether every drawing entry names a parameter and fits its size; else say why."""
    links = _band_links(options, sections, arm, v)
    joints = 1 if arm is None else len(arm.others) + 1
    try:
        check_bands(options, links, joints)
    except crosslink.InvalidParameterError as err:
        errors[P.DRAWING.key] = f"**Bands as on the drawing** — {plain.markdown(str(err))}"
        return False
    return True


def _joint_count(
    options: crosslink.StudyOptions, case: crosslink.Case,
    sections: dict[str, crosslink.Section], arm: ArmInputs | None, errors: dict[str, str],
) -> None:  # fmt: skip
    """Say at the joints' inputs when their errors take the worst case over its cap."""
    for section in sections.values():
        names = (parameter_names(section, options.tolerances) if arm is None
                 else arm_parameter_names(arm.arm(section, case, options), options))  # fmt: skip
        try:
            check_worst_case(names)
        except crosslink.InvalidParameterError as err:
            errors[P.JOINT_OFFSET.key] = f"**Joint errors** — {plain.markdown(str(err))}"
            return


def build(values: dict[str, Any]) -> tuple[Inputs, dict[str, str]]:
    """The core objects the settings describe, and the text of each solved dimension."""
    errors: dict[str, str] = {}
    solved: dict[str, str] = {}
    case = _case(values, errors)
    options = _options(values, errors)
    left_out: dict[str, str] = {}
    slots: dict[str, str] = {}
    sections = _sections(values, errors, solved, left_out, slots)
    arm = _arm(values, errors, sections, options, slots)
    if P.YOUNGS_TOL.key in errors:  # a band of E that an arm cannot take (_arm): no study
        options = None
    if options is not None and options.tolerances.drawing and not _drawing_fits(
            options, sections, arm, values, errors):  # fmt: skip
        options = None
    if options is not None and case is not None and options.tolerances.joints:
        _joint_count(options, case, sections, arm, errors)
    mine = {key: values[key] for key in custom.KEYS if values[key]}
    paper_groups = {n.replace("_", " "): f"sec_{P.prefix(n)}" for n in crosslink.PAPER_SECTIONS}
    groups = {name: paper_groups.get(name, "custom") for name in left_out}
    return Inputs(sections, case, options, errors, mine, arm, left_out, groups), solved


def open_group(group: str) -> None:
    """Open a sidebar group (a callback: the notice's button that leads to the input)."""
    st.session_state[f"open_{group}"] = True


# -- drawing -----------------------------------------------------------------------------
def _show_error(box: Any, errors: dict[str, str], key: str) -> None:
    if key in errors:
        box.error(errors[key], icon=":material/warning:")


def _load_case(number: int) -> None:
    case = crosslink.PAPER_CASES[number]
    P.set_value("T", case.motion_time)
    P.set_value("payload", case.payload_mass)
    P.set_value("gravity_on", case.gravity > 0)
    if case.gravity > 0:
        P.set_value("g", case.gravity)
    P.set_value("theta", round(math.degrees(case.theta_final), 6))


def _set_density(material: str) -> None:
    if material in crosslink.MATERIALS:
        P.set_value("rho", crosslink.MATERIALS[material])


def _case_inputs(box: Any, errors: dict[str, str]) -> None:
    box.caption("Load one of the paper's cases (Table 3):")
    for k, col in enumerate(box.columns(4), start=1):
        col.button(
            str(k),
            key=f"load_case_{k}",
            on_click=_load_case,
            args=(k,),
            width="stretch",
            help=f"Load the paper's case {k}",
        )
    for p in (P.MOTION_TIME, P.PAYLOAD):
        P.number(box, p)
        _show_error(box, errors, p.key)
    gravity_on = P.flag(box, P.GRAVITY_ON)
    P.number(box, P.GRAVITY, disabled=not gravity_on)
    _show_error(box, errors, P.GRAVITY.key)
    P.number(box, P.THETA)
    _show_error(box, errors, P.THETA.key)


def _arm_inputs(box: Any, errors: dict[str, str]) -> None:
    n = int(P.choice(box, P.LINKS))
    _show_error(box, errors, P.LINKS.key)
    if n > 1:
        box.caption("Link 1 takes each section in turn, with the Conventions' length; joint 1 "
                    "goes to the Case's final angle θf.")  # fmt: skip
    v = P.store()
    mine = {key: custom.parse(v[key])[0] for key in custom.KEYS if v[key]}
    shown = (*crosslink.PAPER_SECTIONS, *mine)
    labels = {key: f"{name} (your section {custom.KEYS.index(key) + 1})"
              for key, name in mine.items()}  # fmt: skip
    for k in range(2, n + 1):
        P.choice(box, P.LINK_SECTIONS[k], shown=shown, labels=labels)
        _show_error(box, errors, P.LINK_SECTIONS[k].key)
        P.number(box, P.LINK_LENGTHS[k])
        P.number(box, P.JOINT_TARGETS[k])
    control = P.choice(box, P.CONTROL)
    if control == "pd":
        P.number(box, P.BANDWIDTH)
        P.flag(box, P.FEEDFORWARD)


def _band_table(box: Any, inputs: Inputs, v: dict[str, Any]) -> None:
    """What every band becomes for its size, per link and section: nominal, band, ± in mm."""
    options = inputs.options
    if options is None or not options.tolerances.drawing:
        return
    links = _band_links(options, inputs.sections, inputs.arm, v)
    joints = 1 if inputs.arm is None else inputs.arm.n
    groups: dict[str, list[str]] = {}
    for r in band_rows(options, links, joints):
        low, high = cast(float, r["lower_fraction"]), cast(float, r["upper_fraction"])
        share = f"±{high:.3%}" if low == -high else f"{high:+.3%}/{low:+.3%}"
        name = str(r["parameter"]).split(".", 1)[1]
        if r["section"]:
            lo_mm, hi_mm = cast(float, r["lower"]) * 1e3, cast(float, r["upper"]) * 1e3
            mm = f"±{hi_mm:.4g} mm" if low == -high else f"{hi_mm:+.4g}/{lo_mm:+.4g} mm"
            text = (f"{name} {cast(float, r['nominal']) * 1e3:.4g} mm: {r['given']} = {mm} "
                    f"({share})")  # fmt: skip
        elif math.isnan(high):  # a torque in N·m: an offset of the command
            text = f"{name}: {r['given']}, an offset of the command"
        else:
            text = f"{name}: {share} of the command"
        head = (f"{str(r['section']).replace('_', ' ')} (link {r['link']})" if r["section"]
                else f"joint {r['link']}")  # fmt: skip
        groups.setdefault(head, []).append(text)
    box.caption("What each band becomes for its size (link 1 takes each section in turn):")
    box.markdown("\n".join(f"- **{plain.markdown(head)}**: {plain.markdown('; '.join(texts))}"
                            for head, texts in groups.items()))  # fmt: skip


def _tolerance_inputs(box: Any, errors: dict[str, str]) -> None:
    for lo, hi in P.TOLERANCES.values():
        P.number(box, lo)
        P.number(box, hi)
        _show_error(box, errors, hi.key)
    P.number(box, P.YOUNGS_TOL)
    _show_error(box, errors, P.YOUNGS_TOL.key)
    P.number(box, P.SIGMA_LEVEL)
    P.number(box, P.WORST_CASE_LEVEL)
    _show_error(box, errors, P.WORST_CASE_LEVEL.key)
    P.text(box, P.DRAWING)
    _show_error(box, errors, P.DRAWING.key)
    P.number(box, P.JOINT_OFFSET)
    P.choice(box, P.ENCODER)
    P.number(box, P.BACKLASH)
    _show_error(box, errors, P.JOINT_OFFSET.key)


def _convention_inputs(box: Any, errors: dict[str, str]) -> None:
    P.number(box, P.LINK_LENGTH)
    _show_error(box, errors, P.LINK_LENGTH.key)
    P.choice(box, P.MATERIAL, on_change=_set_density)
    P.number(box, P.DENSITY)
    for c in (P.TORQUE, P.COVARIANCE, P.AXIS):
        P.choice(box, c)
    P.number(box, P.ELLIPSE_SCALE)
    P.choice(box, P.SOLVER)
    P.flag(box, P.ELASTIC)


def _section_inputs(name: str, solved: dict[str, str]) -> Callable[[Any, dict[str, str]], None]:
    def draw(box: Any, errors: dict[str, str]) -> None:
        for dim, p in P.dimension_params(name).items():
            if name in solved and dim == crosslink.PAPER_SECTIONS[name].equal_area_dimension:
                box.info(solved[name])
                continue
            P.number(box, p)
            _show_error(box, errors, p.key)
        _show_error(box, errors, name)

    return draw


# -- sections of one's own ----------------------------------------------------------------
#: Session-state keys of the "add a section" form and of its last refusal.
_FAMILY, _NAME, _VERTICES, _UPLOAD = "new_family", "new_name", "new_vertices", "new_upload"
_FORM_ERROR = "crosslink_custom_error"


def _dim_key(family: str, dim: str) -> str:
    return f"new_{family}_{dim}"


def _default_name(label: str, values: dict[str, Any]) -> str:
    taken = {custom.parse(values[k])[0] for k in custom.KEYS if values[k]}
    return next(f"{label} {n}" for n in range(1, custom.MAX_CUSTOM + 2)
                if f"{label} {n}" not in taken)  # fmt: skip


def _add() -> None:
    """The form's submit: add the section (or replace the one of the same name)."""
    state, values = st.session_state, P.store()
    state.pop(_FORM_ERROR, None)
    family = state[_FAMILY]
    cls = SECTION_TYPES[family]
    typed = state.get(_NAME) or _default_name(cls.label, values)
    try:
        name = custom.check_name(typed)
    except ValueError as err:
        state[_FORM_ERROR] = f"Not added: the name must be {err}."
        return
    shown = plain.markdown(name)
    if name in crosslink.PAPER_SECTIONS:
        state[_FORM_ERROR] = f"Not added: **{shown}** is the name of a paper section."
        return
    try:
        if cls is crosslink.Polygon:
            upload = state.get(_UPLOAD)
            rings = (custom.read_csv(upload.getvalue()) if upload is not None
                     else custom.read_vertices(state.get(_VERTICES) or ""))  # fmt: skip
            text = custom.polygon_text(name, rings)
        else:
            dims = {d: state[_dim_key(family, d)] for d in cls.dimension_names()}
            text = custom.text_of(family, name, dims)
        custom.parse(text)
    except ValueError as err:
        state[_FORM_ERROR] = f"**{shown}** not added: it must be {err}."
        return
    same = [k for k in custom.KEYS if values[k] and custom.parse(values[k])[0] == name]
    free = [k for k in custom.KEYS if not values[k]]
    if not same and not free:
        state[_FORM_ERROR] = (f"Not added: at most {custom.MAX_CUSTOM} sections of your own; "
                              "remove one first.")  # fmt: skip
        return
    values[(same or free)[0]] = text


def _remove(key: str) -> None:
    P.store()[key] = ""
    st.session_state.pop(_FORM_ERROR, None)


def _edit(key: str) -> None:
    """Load a section of one's own into the form (adding it again under its name replaces it)."""
    state = st.session_state
    name, _ = custom.parse(P.store()[key])
    family, dims_mm = custom.form_values(P.store()[key])
    state[_FAMILY], state[_NAME] = family, name
    if isinstance(dims_mm, list):
        state[_VERTICES] = custom.vertices_text(dims_mm)
    else:
        for dim, value in dims_mm.items():
            state[_dim_key(family, dim)] = value
    state.pop(_FORM_ERROR, None)


def _summary(name: str, section: crosslink.Section) -> str:
    if isinstance(section, crosslink.Polygon):
        outer, holes = section.boundary()
        dims = (f"{len(outer)} vertices, {len(holes)} hole{'s' * (len(holes) != 1)}, "
                f"height {cast(float, section.height) * 1e3:.4g} mm")  # fmt: skip
    else:
        dims = ", ".join(f"{k} = {v * 1e3:.4g}" for k, v in section.dimensions.items()) + " mm"
    return (f"**{plain.markdown(name)}** · {section.label}  \n{plain.markdown(dims)} · "
            f"A = {section.area * 1e6:.1f} mm²")  # fmt: skip


def _custom_inputs(
    values: dict[str, Any], solved: dict[str, str]
) -> Callable[[Any, dict[str, str]], None]:
    def draw(box: Any, errors: dict[str, str]) -> None:
        box.caption(
            "Sections of any family of crosslink's library, or a polygon of your own, compared "
            "with the paper's six on every page but the Overview (the paper's own study). "
            "Adding a name again replaces that section."
        )
        P.flag(box, P.CUSTOM_EQUAL)
        for key in custom.KEYS:
            if not values[key]:
                continue
            name, section = custom.parse(values[key])
            box.markdown(_summary(name, section))
            edit, remove = box.columns(2)
            edit.button("Edit", key=f"edit_{key}", on_click=_edit, args=(key,),
                        icon=":material/edit:", width="stretch",
                        help="Load it into the form below")  # fmt: skip
            remove.button("Remove", key=f"remove_{key}", on_click=_remove, args=(key,),
                          icon=":material/delete:", width="stretch")  # fmt: skip
            if key in solved:
                box.info(solved[key])
            _show_error(box, errors, key)
        family = box.selectbox("Family of a new section", P.FAMILIES, key=_FAMILY,
                               format_func=lambda k: SECTION_TYPES[k].label)  # fmt: skip
        cls = SECTION_TYPES[family]
        example = crosslink.presets.example_section(family)
        with box.form("add_section", border=False, enter_to_submit=False):
            st.text_input("Name", key=_NAME, max_chars=custom.MAX_NAME,
                          placeholder=_default_name(cls.label, values))  # fmt: skip
            if cls is crosslink.Polygon:
                outer, holes = example.boundary()
                st.text_area(
                    "Vertices w, v [mm]: one per line, in order around the outline; a blank "
                    "line, then each hole's", value=custom.vertices_text(
                        [outer * 1e3, *(h * 1e3 for h in holes)]), key=_VERTICES, height=180,
                )  # fmt: skip
                st.file_uploader(
                    "…or a CSV of w, v [mm] rows (optional third column: 0 outline, 1, 2, … "
                    "holes)", type=["csv", "txt"], key=_UPLOAD,
                    help="Used instead of the typed vertices while a file is attached.",
                )  # fmt: skip
            else:
                for dim, value in example.dimensions.items():
                    low, high = P.dimension_range(cls, dim)
                    st.number_input(f"{dim}: {cls.descriptions[dim]} [mm]", low, high,
                                    round(value * 1e3, 3), step=0.1, format="%.3f",
                                    key=_dim_key(family, dim))  # fmt: skip
            st.form_submit_button("Add section", on_click=_add, icon=":material/add:")
        if _FORM_ERROR in st.session_state:
            box.error(st.session_state[_FORM_ERROR], icon=":material/warning:")

    return draw


#: The case group's keys (the other groups' keys follow from their parameters).
_CASE_KEYS = tuple(p.key for p in (P.MOTION_TIME, P.PAYLOAD, P.GRAVITY, P.THETA))


def _group(
    sb: Any,
    key: str,
    label: str,
    expanded: bool,
    owns: tuple[str, ...],
    errors: dict[str, str],
    draw: Callable[[Any, dict[str, str]], None],
) -> None:
    """An expander that draws its inputs only while it is open."""
    bad = [k for k in owns if k in errors]
    box = sb.expander(label, expanded=expanded, key=f"open_{key}", on_change="rerun")
    if box.open:
        draw(box, errors)
    else:
        for k in bad:
            sb.error(f"{errors[k]} (open “{label}” to change it)", icon=":material/warning:")


class StopPage(Exception):
    """Raised inside :func:`settings` to end the page early; the sidebar is still drawn."""


#: Whether this script run is inside :func:`settings` (each run has its own thread).
_IN_SETTINGS: contextvars.ContextVar[bool] = contextvars.ContextVar("settings", default=False)


def stop_page() -> NoReturn:
    """End the page here: inside :func:`settings` the sidebar is drawn first."""
    if _IN_SETTINGS.get():
        raise StopPage
    st.stop()


@contextlib.contextmanager
def settings() -> Iterator[Inputs]:
    """The sidebar's inputs, for a page drawn inside the ``with`` block; then the sidebar.

    The sidebar keeps its place at the top of the sidebar, but its elements are sent after
    the page's, so a rerun's charts reach the browser before the ~40 unchanged settings
    (measured: cached p95 256–268 ms this way, 288–318 ms with the sidebar first). The
    sidebar is drawn when the page ends early (:class:`StopPage`, then the run stops) or
    fails; it is not when Streamlit itself ends the run (``st.stop()`` or a newer rerun,
    which are not an ``Exception``), since a stopped run sends nothing more.
    """
    values = P.store()
    inputs, solved = build(values)
    style.inject()
    box = st.sidebar.container()
    token = _IN_SETTINGS.set(True)
    try:
        yield inputs
    except StopPage:
        _draw(box, values, inputs, solved)
        st.stop()
    except Exception:
        _draw(box, values, inputs, solved)
        raise
    else:
        _draw(box, values, inputs, solved)
    finally:
        _IN_SETTINGS.reset(token)


#: The tolerances group's label (fixed: Streamlit closes an expander whose label changes).
TOLERANCES_LABEL = "Tolerances [% of nominal, or as drawn]"


def _draw(sb: Any, values: dict[str, Any], inputs: Inputs, solved: dict[str, str]) -> None:
    errors = inputs.errors
    sb.header("Settings")
    sb.caption("Every setting is kept in the page's address: copy it to share these settings.")
    report_slot = sb.container()  # filled last, when the address holds every setting
    P.flag(sb, P.EXACT)
    notes = st.session_state.pop(P.NOTICES, None)
    if notes:  # the link's own text goes to a text-only element, never into markdown
        sb.warning("Some settings in this link were not taken; they keep their defaults:",
                   icon=":material/link:")  # fmt: skip
        sb.text("\n".join(f"• {note}" for note in notes))
    tolerance_keys = (*(p.key for pair in P.TOLERANCES.values() for p in pair), P.YOUNGS_TOL.key,
                      "sigma", "wc", P.DRAWING.key, P.JOINT_OFFSET.key, P.ENCODER.key,
                      P.BACKLASH.key)  # fmt: skip
    _group(sb, "case", "Case: motion, payload, gravity", True, _CASE_KEYS, errors, _case_inputs)
    # a fixed label: Streamlit closes an expander whose label changes
    _group(sb, "arm", "Arm: links and control", False, P.ARM_KEYS, errors, _arm_inputs)

    def tolerances(box: Any, errors: dict[str, str]) -> None:
        _tolerance_inputs(box, errors)
        _band_table(box, inputs, values)
        if inputs.options is not None:
            joints = 1 if inputs.arm is None else inputs.arm.n
            bandtable.draw(box, inputs.options,
                           _band_links(inputs.options, inputs.sections, inputs.arm, values),
                           joints)  # fmt: skip

    _group(sb, "tolerances", TOLERANCES_LABEL, False, tolerance_keys, errors, tolerances)
    _group(sb, "conventions", "Conventions the paper leaves open", False, ("l",), errors,
           _convention_inputs)  # fmt: skip
    sb.subheader("Sections")
    if P.flag(sb, P.EQUAL_AREA):
        P.number(sb, P.AREA)
    for name in crosslink.PAPER_SECTIONS:
        owns = (*(p.key for p in P.dimension_params(name).values()), name)
        _group(sb, f"sec_{P.prefix(name)}", f"{name.replace('_', ' ')} [mm]", False, owns,
               errors, _section_inputs(name, solved))  # fmt: skip
    mine = sum(bool(values[key]) for key in custom.KEYS)
    _group(sb, "custom", f"Your sections ({mine} of {custom.MAX_CUSTOM})", False,
           (*custom.KEYS, P.CUSTOM_EQUAL.key, _FORM_ERROR), errors,
           _custom_inputs(values, solved))  # fmt: skip
    P.sync_url(values)
    _report_button(report_slot, inputs)


def _report_button(box: Any, inputs: Inputs) -> None:
    """One click: the HTML report of these settings, built as a long run of this session.

    The report is :func:`crosslink.report.study_report`'s, as ``crosslink report`` makes it,
    with the address that reopens these settings. Like every computation a page starts, it
    is admitted by its cost estimate first (the page's own refusal, said under the button);
    it runs in the lane of the long runs (:mod:`dashboard.jobs`: a process of its own, at a
    lower priority, so that no session's sliders wait behind it), one per session at a time.
    """
    from dashboard import jobs, sessions

    link = None
    base = st.context.url
    if base:
        query = urllib.parse.urlencode(st.query_params.to_dict())
        link = base + ("?" + query if query else "")
    sections, case, options, arm = dict(inputs.sections), inputs.case, inputs.options, inputs.arm
    why = "" if inputs.ready else "Fix the setting marked below first."
    owner = sessions.session_id()
    busy = jobs.owned(owner)
    if not why and busy is not None:
        why = (f"Your run ({busy.label}) is still going: one long computation per session at "
               "a time.")  # fmt: skip
    if not why and arm is None:
        assert case is not None  # ready
        assert options is not None
        from . import compute

        try:
            cost = compute.report_cost(sections, case, options)  # cached: asked every rerun
        except crosslink.CrosslinkError:
            cost = None  # the page says why the study cannot run
        if cost is not None and cost.seconds > P.BUDGET:
            why = (f"Not available: the report would take up to about {cost.seconds:.0f} s "
                   f"({cost.runs:,} runs, its study and the paper's), more than the "
                   f"{P.BUDGET:g} s this shared server gives one computation; the page says "
                   "what would fit.")  # fmt: skip
    if not why and arm is not None:
        why = _arm_report_refusal(arm, sections, case, options)

    def build() -> str:
        assert case is not None  # ready
        assert options is not None
        how = "the crosslink dashboard"
        jobs.watch_sessions(sessions.alive)
        if arm is not None:  # link 1 takes each section, as Explore compares them
            first = next(iter(sections.values()))
            job = jobs.Job("report", "the report", arm_report,
                           (arm.arm(first, case, options), arm.motion(case), options,
                            arm.control, sections, 1),
                           {"link": link, "how": how}, owner=owner)  # fmt: skip
        else:
            job = jobs.Job("report", "the report", study_report,
                           (sections, {case_label(case): case}, options),
                           {"link": link, "how": how}, owner=owner)  # fmt: skip
        return jobs.run_and_wait(job)

    box.download_button(
        "Report of these settings (HTML)", data=build, file_name="crosslink-report.html",
        mime="text/html", key="dl_report", on_click="ignore", disabled=bool(why),
        icon=":material/description:", width="stretch",
        help=why or "A self-contained HTML file (about 5 MB) that opens offline: the sections, "
        "the case, every convention, the figures (interactive) and tables, the paper's findings, "
        "the design file and the link that reopens these settings. `crosslink report` makes the "
        "same from the command line.",
    )  # fmt: skip
    if why and inputs.ready and busy is None:  # the run's own progress says why it waits
        box.caption(why)
