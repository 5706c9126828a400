"""Figure builders given the wrong object say what they want (issue 13: notebook use)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink import figures

STUDY = crosslink.run_study(["solid_circle"], [1])


@pytest.mark.parametrize(
    ("call", "expected"),
    [
        (lambda: figures.end_effector_figure(STUDY),
         "results = 'a StudyResult' is invalid: must be a sequence of CaseResult or ArmResult "
         "objects. Pass result.results"),
        (lambda: figures.end_effector_figure([]), "results = 'an empty list' is invalid"),
        (lambda: figures.end_effector_figure([1]), "'a list holding a int' is invalid"),
        (lambda: figures.deflection_figure(STUDY, 0.5), "Pass result.results"),
        (lambda: figures.sections_figure(crosslink.PAPER_SECTIONS["solid_circle"]),
         "must be a non-empty mapping of names to Sections"),
        (lambda: figures.sections_figure({"a": 1}), "mapping of names to Sections"),
        (lambda: figures.bar_figure(["a", "b"], [1.0], "t", "y"),
         "values = '1 values for 2 names' is invalid: must be one value"),
        (lambda: figures.bar_figure(["a"], ["x"], "t", "y"), "values = ['x'] is invalid"),
        (lambda: figures.case_bars_figure(STUDY.to_dataframe(), "wobble", "y"),
         "table = 'a table without wobble' is invalid"),
        (lambda: figures.case_bars_figure(STUDY, "mpd", "y"),
         "table = 'StudyResult' is invalid: must be a pandas DataFrame"),
        (lambda: figures.sensitivity_figure(pd.DataFrame({"x": [1]})),
         "a table without section, L"),
        (lambda: figures.motion_figure(STUDY), "history = "),
        (lambda: figures.arm_animation("run"), "must be a RunHistory"),
        (lambda: figures.methods_figure(STUDY.results), "must be a sequence of MethodResult"),
        (lambda: figures.convergence_figure(pd.DataFrame()), "a table without samples, mpd"),
    ],
)  # fmt: skip
def test_a_wrong_object_is_named_with_what_is_wanted(call, expected):
    with pytest.raises(crosslink.InvalidParameterError) as err:
        call()
    assert expected in str(err.value)
    assert len(str(err.value)) < 400  # one readable line, not the object's repr


def test_propagation_comes_with_import_crosslink():
    assert crosslink.propagation.propagate is not None


def test_the_convergence_axis_is_labelled_at_the_sample_counts():
    """Issue 13: Plotly's log ticks read '3 4 5 6 7 8 9 1000 2 3 4'."""
    table = pd.DataFrame({"samples": [256, 1024, 4096], "mpd": [1e-5] * 3, "mpd_error": [1e-6] * 3,
                          "area": [1e-5] * 3, "area_error": [1e-6] * 3})  # fmt: skip
    fig = figures.convergence_figure(table)
    assert list(fig.layout.xaxis.tickvals) == [256, 1024, 4096]
    assert list(fig.layout.xaxis2.ticktext) == ["256", "1,024", "4,096"]


def test_the_animation_magnifies_each_runs_deviation_by_a_stated_factor():
    """Issue 13: in case 1 the worst-case arms could not be told from the nominal one."""
    import numpy as np

    history = crosslink.run_history(crosslink.PAPER_SECTIONS["solid_circle"],
                                    crosslink.PAPER_CASES[1], n_points=41)  # fmt: skip
    plain = figures.arm_animation(history, frames=5)
    big = figures.arm_animation(history, frames=5, exaggeration=50)
    assert "× 50" in big.layout.title.text and "×" not in plain.layout.title.text
    k = len(history.times) - 1
    nominal, run = history.position[k], history.run_angles[0, k]
    drawn = np.arctan2(big.frames[-1].data[0].y[1], big.frames[-1].data[0].x[1])
    assert drawn == pytest.approx(nominal + 50 * (run - nominal), abs=1e-12)
    with pytest.raises(crosslink.InvalidParameterError, match=r"exaggeration = 0\.5"):
        figures.arm_animation(history, exaggeration=0.5)


def test_the_close_up_draws_every_mpd_at_its_own_scale():
    """Issue 13: on Explore the MPP hid under the target's marker (MPD ≈ ellipse / 500)."""
    result = crosslink.run_study(None, [1])
    fig = figures.mpp_figure(result.results)
    lines = [d for d in fig.data if d.name != "target"]
    assert len(lines) == 6
    for r, d in zip(result.results, lines, strict=True):
        assert d.x[1] == pytest.approx(r.measures.dx * 1e6, rel=1e-12)
        assert d.y[1] == pytest.approx(r.measures.dy * 1e6, rel=1e-12)
        assert f"MPD {r.measures.mpd * 1e6:.4g} µm" in d.name
    reach = max(max(abs(r.measures.dx), abs(r.measures.dy)) for r in result.results) * 1e6
    assert fig.layout.xaxis.range[1] == pytest.approx(1.15 * reach)  # µm, not the ellipse's mm


def test_bars_of_near_equal_values_are_drawn_relative_to_the_best():
    """Issue 13: MPDs 0.2-3 % apart showed as six equal bars from zero."""
    close = figures.bar_figure(["a", "b", "c"], [2.0, 2.004, 2.06], "MPD", "MPD [mm]")
    bar = close.data[0]
    assert list(bar.y) == pytest.approx([0.0, 0.2, 3.0], abs=1e-12)
    assert list(bar.customdata) == [2.0, 2.004, 2.06]
    assert bar.text[1] == "2.004<br>+0.2 %"
    assert close.layout.yaxis.title.text == "MPD: above the best [%]"
    assert "relative to the best: 3 % apart" in close.layout.title.text
    higher = figures.bar_figure(["a", "b"], [50.0, 49.0], "f", "f₁ [Hz]", lower_is_better=False)
    assert list(higher.data[0].y) == pytest.approx([0.0, 2.0])
    assert higher.layout.yaxis.title.text == "f₁: below the best [%]"
    # far apart, or forced off, or without a best: from zero, as before
    for fig in (
        figures.bar_figure(["a", "b"], [1.0, 2.0], "t", "d [mm]"),
        figures.bar_figure(["a", "b"], [1.0, 1.01], "t", "d [mm]", relative=False),
        figures.bar_figure(["a", "b"], [1.0, 1.01], "t", "TI", mark_best=False),
    ):
        assert list(fig.data[0].y) == list(fig.data[0].customdata)
    with pytest.raises(crosslink.InvalidParameterError, match="relative = True is invalid"):
        figures.bar_figure(["a", "b"], [1.0, -1.0], "t", "y", relative=True)


def test_best_is_awarded_only_among_sections_of_equal_area():
    """Issue 23: a 672 mm² I-beam was crowned "best" beside the paper's 1257 mm² six."""
    areas = [1.2566e-3, 1.2570e-3, 0.672e-3]  # the third is lighter, so it deflects less
    fig = figures.bar_figure(["a", "b", "I 100"], [2.0, 2.004, 1.9], "MPD", "MPD [mm]",
                             areas=areas)  # fmt: skip
    bar = fig.data[0]
    assert list(bar.marker.line.width) == [4, 0, 0]  # a, not the smaller I-beam
    assert list(bar.marker.pattern.shape) == ["", "", "/"]
    assert bar.x[2] == "I 100<br>(672 mm², not 1257)" and bar.x[:2] == ("a", "b")
    assert fig.layout.annotations[0].text == "best of equal area"
    assert fig.layout.annotations[0].x == "a"
    # relative to a: the I-beam's is 5 % below it, signed, not "+5 %"
    assert list(bar.y) == pytest.approx([0.0, 0.2, -5.0], abs=1e-12)
    assert bar.text[2] == "1.9<br>-5 %"
    # all of one area: as without areas
    same = figures.bar_figure(["a", "b"], [2.0, 2.004], "MPD", "MPD [mm]", areas=[1e-3, 1e-3])
    plain = figures.bar_figure(["a", "b"], [2.0, 2.004], "MPD", "MPD [mm]")
    assert list(same.data[0].x) == list(plain.data[0].x) == ["a", "b"]
    assert same.layout.annotations[0].text == "best"
    with pytest.raises(crosslink.InvalidParameterError, match="areas = '1 areas for 2 names'"):
        figures.bar_figure(["a", "b"], [1.0, 2.0], "t", "y", areas=[1e-3])


def _contrast(colour: str, background: str) -> float:
    """WCAG 2 contrast ratio of two sRGB colours."""

    def luminance(hex_colour: str) -> float:
        rgb = [int(hex_colour.lstrip("#")[i : i + 2], 16) / 255 for i in (0, 2, 4)]
        lin = [c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
        return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]

    high, low = sorted((luminance(colour), luminance(background)), reverse=True)
    return (high + 0.05) / (low + 0.05)


#: The page backgrounds of Streamlit's light and dark themes.
BACKGROUNDS = ("#FFFFFF", "#0E1117")


def test_the_blue_lines_read_on_both_themes():
    """Issue 13: the dark-blue trace (nominal arm, planned motion) was dim on the dark theme."""
    history = crosslink.run_history(crosslink.PAPER_SECTIONS["solid_circle"],
                                    crosslink.PAPER_CASES[1], n_points=5)  # fmt: skip
    nominal = figures.motion_figure(history).data[1].line.color
    arm = figures.arm_animation(history, frames=2).data[1].line.color
    for colour in {nominal, arm, figures.COLOURS["solid_circle"]}:
        for background in BACKGROUNDS:
            assert _contrast(colour, background) >= 4.0, (colour, background)


@pytest.mark.parametrize("overlay", [False, True])
def test_every_ellipse_and_run_sits_inside_its_panel_with_a_margin(overlay):
    """Issue 23: autorange pads markers, not lines, so the ellipses' tips touched the frame."""
    from crosslink.metrics import ellipse_outline

    result = crosslink.run_study(None, [1])
    fig = figures.end_effector_figure(result.results, overlay=overlay)
    for k, r in enumerate(result.results):
        suffix = "" if overlay or k == 0 else str(k + 1)
        (x0, x1), (y0, y1) = fig.layout[f"xaxis{suffix}"].range, fig.layout[f"yaxis{suffix}"].range
        ell = (ellipse_outline(r.measures) - r.target) * 1e3
        pts = (r.end_positions - r.target) * 1e3
        both = np.vstack([ell, pts, [[0.0, 0.0]]])
        for axis, low, high in ((0, x0, x1), (1, y0, y1)):
            gap = figures.PANEL_MARGIN / (1 + 2 * figures.PANEL_MARGIN) * (high - low)
            assert both[:, axis].min() - low >= gap * (1 - 1e-9) or overlay
            assert high - both[:, axis].max() >= gap * (1 - 1e-9) or overlay
            assert both[:, axis].min() > low and both[:, axis].max() < high
        if not overlay:  # its own panel: the margin is exactly PANEL_MARGIN of its span
            span = both[:, 0].max() - both[:, 0].min()
            assert x1 - both[:, 0].max() == pytest.approx(figures.PANEL_MARGIN * span, rel=1e-9)
