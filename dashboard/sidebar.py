"""The sidebar: every setting of a study, shown on every page, turned into core objects.

:func:`render` draws the inputs (grouped in expanders), converts them to SI, builds the
sections, the case and the :class:`crosslink.StudyOptions`, and shows any
:class:`crosslink.CrosslinkError` right under the input that caused it. A bad section only
removes that section; a bad case or option stops the study until it is fixed, and says so.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import streamlit as st

import crosslink

from . import params as P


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
        Input key → message, for every input that is invalid.
    """

    sections: dict[str, crosslink.Section]
    case: crosslink.Case | None
    options: crosslink.StudyOptions | None
    errors: dict[str, str]

    @property
    def ready(self) -> bool:
        """Whether a study can run (valid case and options, at least one section)."""
        return self.case is not None and self.options is not None and bool(self.sections)


def _load_case(number: int) -> None:
    case = crosslink.PAPER_CASES[number]
    P.set_value(P.MOTION_TIME, case.motion_time)
    P.set_value(P.PAYLOAD, case.payload_mass)
    st.session_state["gravity_on"] = case.gravity > 0
    if case.gravity > 0:
        P.set_value(P.GRAVITY, case.gravity)
    P.set_value(P.THETA, round(math.degrees(case.theta_final), 6))


def _set_density() -> None:
    material = st.session_state["material"]
    if material in crosslink.MATERIALS:
        P.set_value(P.DENSITY, crosslink.MATERIALS[material])


def _case_inputs(box: Any, slots: dict[str, Any]) -> dict[str, Any]:
    box.caption("Load one of the paper's cases (Table 3):")
    cols = box.columns(4)
    for k, col in enumerate(cols, start=1):
        col.button(
            str(k),
            key=f"load_case_{k}",
            on_click=_load_case,
            args=(k,),
            width="stretch",
            help=f"Load the paper's case {k}",
        )
    values = {"T": P.number(box, P.MOTION_TIME)}
    slots["T"] = box.empty()
    values["payload"] = P.number(box, P.PAYLOAD)
    slots["payload"] = box.empty()
    values["gravity_on"] = box.toggle(
        "Gravity on (vertical plane of motion)", value=True, key="gravity_on", bind="query-params"
    )
    values["g"] = P.number(box, P.GRAVITY, disabled=not values["gravity_on"])
    slots["g"] = box.empty()
    values["theta"] = P.number(box, P.THETA)
    slots["theta"] = box.empty()
    return values


def _tolerance_inputs(box: Any, slots: dict[str, Any]) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for lo, hi in P.TOLERANCES.values():
        values[lo.key] = P.number(box, lo)
        values[hi.key] = P.number(box, hi)
        slots[hi.key] = box.empty()
    values["sigma"] = P.number(box, P.SIGMA_LEVEL)
    values["wc"] = P.number(box, P.WORST_CASE_LEVEL)
    slots["wc"] = box.empty()
    return values


def _convention_inputs(box: Any, slots: dict[str, Any]) -> dict[str, Any]:
    values: dict[str, Any] = {"l": P.number(box, P.LINK_LENGTH)}
    slots["l"] = box.empty()
    box.selectbox(
        "Material (sets the density)",
        ["custom", *crosslink.MATERIALS],
        index=1,
        key="material",
        on_change=_set_density,
        bind="query-params",
    )
    values["rho"] = P.number(box, P.DENSITY)
    values["torque"] = box.radio(
        "Torque error is a fraction of",
        ["relative", "peak"],
        key="torque",
        format_func={
            "relative": "the instantaneous torque τ_nom(t)",
            "peak": "the peak torque max|τ_nom| (pull-out)",
        }.get,
        bind="query-params",
    )
    values["cov"] = box.radio(
        "Covariance",
        ["sample", "population"],
        key="cov",
        horizontal=True,
        format_func={"sample": "sample (N − 1)", "population": "population (N)"}.get,
        bind="query-params",
    )
    values["axis"] = box.radio(
        "Section direction in the plane of motion",
        ["height", "width"],
        key="axis",
        horizontal=True,
        bind="query-params",
        help="Default: the height (b of a rectangle, h of a trapezoid) bends in the plane.",
    )
    values["s"] = P.number(box, P.ELLIPSE_SCALE)
    values["solver"] = box.selectbox("Solver", list(P.SOLVERS), key="solver", bind="query-params")
    return values


def _section_inputs(container: Any, slots: dict[str, Any]) -> tuple[dict[str, Any], bool, float]:
    equal = container.toggle(
        "Keep equal area",
        value=False,
        key="equal",
        bind="query-params",
        help="Re-solve one dimension of each section so that all six keep "
        "the common area as you move a slider.",
    )
    area = P.number(container, P.AREA) if equal else P.AREA.default
    values: dict[str, Any] = {}
    for name in crosslink.PAPER_SECTIONS:
        label = name.replace("_", " ")
        box = container.expander(f"{label} [mm]")
        for dim, p in P.dimension_params(name).items():
            if equal and dim == P.FREE[name]:
                slots[p.key] = box.empty()  # the solved value is shown here
                continue
            values[p.key] = P.number(box, p)
            slots[p.key] = box.empty()
        slots[name] = box.empty()
    return values, equal, area


def _build_sections(
    values: dict[str, Any],
    equal: bool,
    area_mm2: float,
    errors: dict[str, str],
    slots: dict[str, Any],
) -> dict[str, crosslink.Section]:
    sections = {}
    for name, paper in crosslink.PAPER_SECTIONS.items():
        dims = P.dimension_params(name)
        given = {d: P.to_si(values[p.key], 1000) for d, p in dims.items() if p.key in values}
        try:
            if equal:
                free = P.FREE[name]
                start = paper.replace(**given)
                section = crosslink.solve_equal_area(start, P.to_si(area_mm2, 10**6), free)
                slots[dims[free].key].info(
                    f"{free} = {getattr(section, free) * 1e3:.3f} mm (solved for equal area)"
                )
            else:
                section = paper.replace(**given)
            sections[name] = section
        except crosslink.CrosslinkError as err:
            bad = next(
                (
                    p
                    for d, p in dims.items()
                    if getattr(err, "parameter", "") == f"{name}.{d}" and p.key in values
                ),
                None,
            )
            if bad is None:
                errors[name] = str(err)
            else:
                errors[bad.key] = f"**{bad.label} = {values[bad.key]:g}** — {err}"
    return sections


#: URL keys bound by widgets outside the sidebar (on the pages).
PAGE_KEYS = {"overlay", "equal_axes", "sens_length", "samples", "seed", "epsilon"}


def _matches(text: str, value: Any) -> bool:
    """Whether a widget took the URL's text as its value."""
    if isinstance(value, bool):
        return text.lower() == str(value).lower()
    if isinstance(value, float):
        try:
            x = float(text)
        except ValueError:
            return False
        return abs(x - value) <= 1e-9 * max(1.0, abs(value))
    return text == str(value)


def url_notices(raw: dict[str, str], accepted: dict[str, Any]) -> list[str]:
    """Describe the link's settings that the inputs did not take (they keep defaults)."""
    notes = []
    for key, text in raw.items():
        if key in PAGE_KEYS:
            continue
        if key not in accepted:
            notes.append(f"`{key}` is not a setting of this app")
        elif accepted[key] is not None and not _matches(text, accepted[key]):
            notes.append(f"`{key}={text}` is not a valid value here; using {accepted[key]}")
    return notes


def render() -> Inputs:
    """Draw the sidebar and return the sections, case and options it describes."""
    raw = st.query_params.to_dict()  # before the widgets drop invalid values from the URL
    sb = st.sidebar
    slots: dict[str, Any] = {}
    sb.header("Settings")
    sb.caption("Every setting is kept in the page's address: copy it to share these settings.")
    notice = sb.empty()
    case_values = _case_inputs(sb.expander("Case: motion, payload, gravity", expanded=True), slots)
    tol_values = _tolerance_inputs(sb.expander("Tolerances [% of nominal]"), slots)
    conv_values = _convention_inputs(sb.expander("Conventions the paper leaves open"), slots)
    sb.subheader("Sections")
    dim_values, equal, area = _section_inputs(sb, slots)

    errors: dict[str, str] = {}
    case = None
    try:
        gravity = case_values["g"] if case_values["gravity_on"] else 0.0
        case = crosslink.Case(
            motion_time=case_values["T"],
            payload_mass=case_values["payload"],
            gravity=gravity,
            theta_final=P.degrees_to_radians(case_values["theta"]),
        )
    except crosslink.InvalidParameterError as err:
        where = {
            "motion_time": P.MOTION_TIME,
            "payload_mass": P.PAYLOAD,
            "gravity": P.GRAVITY,
            "theta_final": P.THETA,
        }.get(err.parameter, P.MOTION_TIME)
        errors[where.key] = f"**{where.label} = {case_values[where.key]:g}** — {err}"

    options = None
    bands = {}
    for name, (lo, hi) in P.TOLERANCES.items():
        try:
            bands[name] = crosslink.Band(
                P.to_si(tol_values[lo.key], 100), P.to_si(tol_values[hi.key], 100)
            )
        except crosslink.InvalidParameterError as err:
            errors[hi.key] = f"{lo.label.split(':')[0]} band: {err}"
    if len(bands) == len(P.TOLERANCES):
        try:
            tolerances = crosslink.Tolerances(
                **bands, sigma_level=tol_values["sigma"], worst_case_level=tol_values["wc"]
            )
            options = crosslink.StudyOptions(
                link_length=conv_values["l"],
                density=conv_values["rho"],
                in_plane_axis=conv_values["axis"],
                tolerances=tolerances,
                torque_error=conv_values["torque"],
                covariance=conv_values["cov"],
                ellipse_scale=conv_values["s"],
                solver=P.SOLVERS[conv_values["solver"]],
            )
        except crosslink.InvalidParameterError as err:
            where = P.LINK_LENGTH if err.parameter == "link_length" else P.WORST_CASE_LEVEL
            value = conv_values["l"] if where is P.LINK_LENGTH else tol_values["wc"]
            errors[where.key] = f"**{where.label} = {value:g}** — {err}"

    sections = _build_sections(dim_values, equal, area, errors, slots)
    for key, message in errors.items():
        slots[key].error(message, icon="⚠️")

    accepted: dict[str, Any] = {**case_values, **tol_values, **conv_values, **dim_values}
    accepted.update(equal=equal, material=st.session_state.get("material"))
    if equal:
        accepted["area"] = area
    for name in crosslink.PAPER_SECTIONS:  # a solved dimension has no input to take a value
        accepted.setdefault(P.dimension_params(name)[P.FREE[name]].key, None)
    notes = url_notices(raw, accepted)
    for key in raw:
        if key not in accepted and key not in PAGE_KEYS:
            del st.query_params[key]  # unknown: drop it so the notice is shown once
    if notes:
        notice.warning("Some settings in this link were ignored and keep their defaults: "
                       + "; ".join(notes) + ".", icon="🔗")  # fmt: skip
    return Inputs(sections, case, options, errors)
