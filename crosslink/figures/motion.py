"""The motion: angles and torques over time, animations, and the link as a bent beam."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from ..beam import deflection_curve
from ..errors import InvalidParameterError
from ..multilink import ArmHistory
from ..planar import tip_position as planar_tip
from ..study import CaseResult, RunHistory
from .common import (
    BOTTOM_LEGEND,
    MM,
    NEUTRAL,
    colour_of,
    grid_meta,
    new_figure,
    section_label,
    sequence_of,
)

__all__ = [
    "SLIDER_BELOW_TITLE",
    "arm_animation",
    "arm_motion_figure",
    "deflection_figure",
    "motion_figure",
    "planar_arm_animation",
]


#: The gap [px] between an animation's plot area and its time slider: room for the x axis's
#: tick labels and title (Plotly's default of 20 px put the slider over "x [m]").
SLIDER_BELOW_TITLE = 64


def motion_figure(history: RunHistory) -> go.Figure:
    """θ, θ̇, θ̈ and τ_nom of the quintic, with the worst-case runs' θ(t) as a band."""
    if not isinstance(history, RunHistory):
        raise InvalidParameterError("history", history, "a RunHistory (crosslink.run_history)")
    t = history.times
    fig = make_subplots(
        rows=2,
        cols=2,
        shared_xaxes=True,
        vertical_spacing=0.12,
        subplot_titles=[
            "joint angle θ [deg]",
            "velocity θ̇ [deg/s]",
            "acceleration θ̈ [deg/s²]",
            "nominal torque τ [N·m]",
        ],
    )
    deg = np.degrees
    lo, hi = deg(history.run_angles.min(axis=0)), deg(history.run_angles.max(axis=0))
    fig.add_trace(
        go.Scatter(
            x=np.concatenate([t, t[::-1]]),
            y=np.concatenate([hi, lo[::-1]]),
            fill="toself",
            fillcolor="rgba(213,94,0,0.45)",
            line={"width": 0},
            name="worst-case runs (band)",
            hoverinfo="skip",
        ),
        row=1,
        col=1,
    )
    fig.add_trace(
        go.Scatter(x=t, y=deg(history.position), name="nominal θ", line={"color": "#1F7FD0"}),
        row=1,
        col=1,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=deg(history.velocity), name="θ̇", showlegend=False, line={"color": "#1F7FD0"}
        ),
        row=1,
        col=2,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=deg(history.acceleration), name="θ̈", showlegend=False, line={"color": "#1F7FD0"}
        ),
        row=2,
        col=1,
    )
    fig.add_trace(
        go.Scatter(
            x=t, y=history.torque, name="τ_nom", showlegend=False, line={"color": "#009E73"}
        ),
        row=2,
        col=2,
    )
    fig.update_xaxes(title_text="time [s]")
    fig.update_layout(
        height=620,
        title=f"Motion of the {section_label(history.section_name)} link",
        legend=BOTTOM_LEGEND,
        margin={"t": 90, "b": 90},
        meta=grid_meta(4, 2, row_height=170, gap=110, min_width=320, h_space=0.1),
    )
    return fig


def arm_motion_figure(history: ArmHistory) -> go.Figure:
    """Each joint's planned angle with the worst-case runs' band, and the nominal torques."""
    if not isinstance(history, ArmHistory):
        raise InvalidParameterError("history", history,
                                    "an ArmHistory (crosslink.multilink.arm_history)")  # fmt: skip
    t, n = history.times, history.arm.n
    panels = n + 1
    columns = 2
    rows = -(-panels // columns)
    titles = [f"joint {j + 1} angle q{j + 1} [deg]" for j in range(n)] + ["nominal torques [N·m]"]
    fig = make_subplots(rows=rows, cols=columns, vertical_spacing=0.5 / rows,
                        horizontal_spacing=0.1, subplot_titles=titles)  # fmt: skip
    deg = np.degrees
    for j in range(n):
        row, col = j // columns + 1, j % columns + 1
        lo = deg(history.run_angles[:, j].min(axis=0))
        hi = deg(history.run_angles[:, j].max(axis=0))
        fig.add_trace(go.Scatter(
            x=np.concatenate([t, t[::-1]]), y=np.concatenate([hi, lo[::-1]]), fill="toself",
            fillcolor="rgba(213,94,0,0.45)", line={"width": 0}, name="worst-case runs (band)",
            legendgroup="runs", showlegend=j == 0, hoverinfo="skip",
        ), row=row, col=col)  # fmt: skip
        fig.add_trace(go.Scatter(
            x=t, y=deg(history.planned[:, j]), name="planned (nominal arm)", legendgroup="plan",
            showlegend=j == 0, line={"color": "#1F7FD0"},
        ), row=row, col=col)  # fmt: skip
    row, col = n // columns + 1, n % columns + 1
    for j, colour in zip(range(n), ("#009E73", "#CC79A7", "#E69F00"), strict=False):
        fig.add_trace(go.Scatter(x=t, y=history.torque[:, j], name=f"τ{j + 1}",
                                 line={"color": colour}), row=row, col=col)  # fmt: skip
    fig.update_xaxes(title_text="time [s]")
    ctrl = "open loop" if history.control.kind == "open-loop" else "under PD control"
    fig.update_layout(
        height=330 * rows,
        title=f"Motion of the {n}-link arm ({ctrl})",
        legend=BOTTOM_LEGEND,
        margin={"t": 90, "b": 90},
        meta=grid_meta(panels, columns, row_height=170, gap=110, min_width=320, h_space=0.1),
    )
    return fig


def _chain(lengths: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x, y [m] of base, joints and tip of arms (rows), NaN-separated for one trace."""
    angles = np.cumsum(q, axis=-1)
    x = np.cumsum(lengths * np.cos(angles), axis=-1)
    y = np.cumsum(lengths * np.sin(angles), axis=-1)
    zero, gap = np.zeros((len(x), 1)), np.full((len(x), 1), np.nan)
    return np.hstack([zero, x, gap]).ravel(), np.hstack([zero, y, gap]).ravel()


def planar_arm_animation(
    history: ArmHistory, frames: int = 40, exaggeration: float = 1.0
) -> go.Figure:
    """Plotly animation of the nominal arm and every worst-case arm, all links [m].

    ``exaggeration`` magnifies each run's joint angles from the plan, q_d + k (q − q_d), as
    :func:`arm_animation` does for one link; the title states it.
    """
    if not isinstance(history, ArmHistory):
        raise InvalidParameterError("history", history,
                                    "an ArmHistory (crosslink.multilink.arm_history)")  # fmt: skip
    if isinstance(exaggeration, bool) or not isinstance(exaggeration, int | float) or not (
        1 <= exaggeration <= 1e4
    ):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a number from 1 to 10,000")
    idx = np.linspace(0, len(history.times) - 1, frames).round().astype(int)
    nominal_lengths = np.array([[link.length for link in history.arm.links]])

    def arms(k: int) -> list[dict[str, Any]]:
        plan = history.planned[k]
        q = plan + exaggeration * (history.run_angles[:, :, k] - plan)
        xs, ys = _chain(history.run_lengths, q)
        nx, ny = _chain(nominal_lengths, plan[None, :])
        return [
            {"type": "scatter", "x": xs, "y": ys, "mode": "lines", "name": "worst-case runs",
             "line": {"color": "rgba(213,94,0,0.35)", "width": 2}},
            {"type": "scatter", "x": nx[:-1], "y": ny[:-1], "mode": "lines+markers",
             "name": "nominal arm", "line": {"color": "#1F7FD0", "width": 6},
             "marker": {"size": 10}},
        ]  # fmt: skip

    reach = 1.15 * float(nominal_lengths.sum())
    tip = planar_tip(nominal_lengths[0], np.array(history.motion.targets))
    target = {
        "type": "scatter",
        "x": [tip[0]],
        "y": [tip[1]],
        "mode": "markers",
        "name": "target",
        "marker": {"symbol": "star", "size": 16, "color": "#D62728"},
    }
    drawn = "" if exaggeration == 1 else f"; the runs' deviations drawn × {exaggeration:g}"
    ctrl = "open loop" if history.control.kind == "open-loop" else "under PD control"
    labels = [f"{history.times[k]:.3f}" for k in idx]
    layout = {
        "title": {"text": f"The {history.arm.n}-link arm moving to its target ({ctrl}{drawn})"},
        "height": 520,
        "xaxis": {"range": [-reach, reach], "title": {"text": "x [m]"}},
        "yaxis": {"range": [-reach, reach], "title": {"text": "y [m]"}, "scaleanchor": "x",
                  "scaleratio": 1},
        "updatemenus": [{
            "type": "buttons", "showactive": False, "x": 0.05, "y": 1.12,
            "buttons": [
                {"label": "play", "method": "animate",
                 "args": [None, {"frame": {"duration": 60, "redraw": False}, "fromcurrent": True,
                                 "transition": {"duration": 0}}]},
                {"label": "pause", "method": "animate",
                 "args": [[None], {"mode": "immediate", "frame": {"duration": 0}}]},
            ],
        }],
        "sliders": [{
            "currentvalue": {"prefix": "t = ", "suffix": " s"},
            "pad": {"t": SLIDER_BELOW_TITLE},  # under the x axis's title, not over it
            "steps": [{"label": f"{history.times[k]:.2f}", "method": "animate",
                       "args": [[label], {"mode": "immediate", "frame": {"duration": 0}}]}
                      for k, label in zip(idx, labels, strict=True)],
        }],
    }  # fmt: skip
    frames_ = [{"data": arms(k), "name": label, "traces": [0, 1]}
               for k, label in zip(idx, labels, strict=True)]  # fmt: skip
    return new_figure({"data": [*arms(idx[0]), target], "layout": layout, "frames": frames_})


def arm_animation(history: RunHistory, frames: int = 40, exaggeration: float = 1.0) -> go.Figure:
    """Plotly animation of the nominal arm and the worst-case arms moving to the target [m].

    ``exaggeration`` magnifies each run's angle from the nominal arm's, θ_nom + k (θ − θ_nom),
    so that runs a few milliradians apart (case 1) can be told from the nominal arm; the
    title states it.
    """
    if not isinstance(history, RunHistory):
        raise InvalidParameterError("history", history, "a RunHistory (crosslink.run_history)")
    if isinstance(exaggeration, bool) or not isinstance(exaggeration, int | float) or not (
        1 <= exaggeration <= 1e4
    ):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a number from 1 to 10,000")
    idx = np.linspace(0, len(history.times) - 1, frames).round().astype(int)
    l = history.link_length

    def arm(k: int) -> list[go.Scatter]:
        th = history.position[k]
        ends = th + exaggeration * (history.run_angles[:, k] - th)
        xs = np.column_stack([np.zeros_like(ends), l * np.cos(ends), np.full_like(ends, np.nan)])
        ys = np.column_stack([np.zeros_like(ends), l * np.sin(ends), np.full_like(ends, np.nan)])
        return [
            go.Scatter(
                x=xs.ravel(),
                y=ys.ravel(),
                mode="lines",
                name="worst-case runs",
                line={"color": "rgba(213,94,0,0.35)", "width": 2},
            ),
            go.Scatter(
                x=[0, l * np.cos(th)],
                y=[0, l * np.sin(th)],
                mode="lines+markers",
                name="nominal arm",
                line={"color": "#1F7FD0", "width": 6},
                marker={"size": [12, 9]},
            ),
        ]

    tx, ty = l * np.cos(history.theta_final), l * np.sin(history.theta_final)
    target = go.Scatter(
        x=[tx],
        y=[ty],
        mode="markers",
        name="target",
        marker={"symbol": "star", "size": 16, "color": "#D62728"},
    )
    fig = go.Figure(
        data=[*arm(idx[0]), target],
        frames=[go.Frame(data=arm(k), name=f"{history.times[k]:.3f}", traces=[0, 1]) for k in idx],
    )
    r = 1.15 * l
    drawn = "" if exaggeration == 1 else f"; the runs' deviations drawn × {exaggeration:g}"
    fig.update_layout(
        title=f"The arm moving to its target (open loop{drawn})",
        height=520,
        xaxis={"range": [-r, r], "title": "x [m]"},
        yaxis={"range": [-r, r], "title": "y [m]", "scaleanchor": "x", "scaleratio": 1},
        updatemenus=[
            {
                "type": "buttons",
                "showactive": False,
                "x": 0.05,
                "y": 1.12,
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": 60, "redraw": False},
                                "fromcurrent": True,
                                "transition": {"duration": 0},
                            },
                        ],
                    },
                    {
                        "label": "pause",
                        "method": "animate",
                        "args": [[None], {"mode": "immediate", "frame": {"duration": 0}}],
                    },
                ],
            }
        ],
        sliders=[
            {
                "currentvalue": {"prefix": "t = ", "suffix": " s"},
                "pad": {"t": SLIDER_BELOW_TITLE},  # under the x axis's title, not over it
                "steps": [
                    {
                        "label": f"{history.times[k]:.2f}",
                        "method": "animate",
                        "args": [
                            [f"{history.times[k]:.3f}"],
                            {"mode": "immediate", "frame": {"duration": 0}},
                        ],
                    }
                    for k in idx
                ],
            }
        ],
    )
    return fig


def _nice(value: float) -> float:
    """The 1-2-5 number at or below ``value`` (> 0)."""
    decade = 10 ** np.floor(np.log10(value))
    return float(max(m for m in (1, 2, 5, 10) if m * decade <= value * (1 + 1e-12)) * decade)


def deflection_figure(
    results: Sequence[CaseResult], length: float, pose: str = "worst",
    exaggeration: float | None = None,
) -> go.Figure:  # fmt: skip
    """Each link's static deflected shape beside the rigid link, to one exaggeration [mm].

    Parameters
    ----------
    results : sequence of CaseResult
        One per section, from one case (their ``beam`` measures and the case's payload
        and gravity give the loads).
    length : float
        The link length l [m] (the study's ``link_length``).
    pose : {"worst", "final"}
        The arm horizontal (the worst pose of the move) or at its final angle θf.
    exaggeration : float, optional
        How many times the deflection is drawn (default: the 1-2-5 factor that draws the
        largest at about a sixth of the link's length). The title states it.

    Raises
    ------
    InvalidParameterError
        For no results, an unknown pose, or an exaggeration that is not > 0, and when no
        link deflects (no gravity, or the arm vertical): there is nothing to draw.
    """
    results = sequence_of("results", results, CaseResult, "at least one CaseResult")
    if pose not in ("worst", "final"):
        raise InvalidParameterError("pose", pose, "'worst' or 'final'")
    curves = []
    for r in results:
        angle = 0.0 if pose == "worst" else r.case.theta_final
        x, w = deflection_curve(r.beam.bending_stiffness, length, r.beam.mass / length,
                                r.case.payload_mass, r.case.gravity, angle)  # fmt: skip
        curves.append((r, angle, x, w))
    largest = max(float(np.max(np.abs(w))) for *_, w in curves)
    if largest == 0:
        raise InvalidParameterError("results", "no static deflection",
                                    "a case with gravity and the arm not vertical")  # fmt: skip
    if exaggeration is None:
        exaggeration = _nice(length / 6 / largest)
    elif not (isinstance(exaggeration, int | float) and np.isfinite(exaggeration)
              and exaggeration > 0):  # fmt: skip
        raise InvalidParameterError("exaggeration", exaggeration, "a finite number > 0")
    data: list[dict[str, Any]] = []
    for k, (r, angle, x, w) in enumerate(curves):
        along, normal = (
            np.array([np.cos(angle), np.sin(angle)]),
            np.array([-np.sin(angle), np.cos(angle)]),
        )
        if k == 0 or angle != curves[k - 1][1]:
            rigid = np.outer([0.0, length], along) * MM
            data.append({"type": "scatter", "x": rigid[:, 0], "y": rigid[:, 1], "mode": "lines",
                         "name": "rigid link", "showlegend": k == 0,
                         "line": {"color": NEUTRAL, "width": 2, "dash": "dash"},
                         "hoverinfo": "skip"})  # fmt: skip
        shape = (np.outer(x, along) - np.outer(w * exaggeration, normal)) * MM
        tip = abs(w[-1]) * MM
        data.append({
            "type": "scatter", "x": shape[:, 0], "y": shape[:, 1], "mode": "lines",
            "name": f"{section_label(r.section_name)}: {tip:.3g} mm",
            "line": {"color": colour_of(r.section_name, r.section), "width": 3},
            "hovertemplate": f"{section_label(r.section_name)}<br>tip deflection {tip:.4g} mm "
                             f"(drawn × {exaggeration:g})<extra></extra>",
        })  # fmt: skip
    where = "arm horizontal (the worst pose)" if pose == "worst" else "at the final angle θf"
    layout = {
        "title": {"text": f"Static deflection, {where}: drawn × {exaggeration:g}"},
        "xaxis": {"title": {"text": "x [mm]"}},
        "yaxis": {"title": {"text": "y [mm]"}, "scaleanchor": "x", "scaleratio": 1},
        "height": 460,
        "margin": {"t": 60, "b": 40},
        "legend": BOTTOM_LEGEND,
    }
    return new_figure({"data": data, "layout": layout})
