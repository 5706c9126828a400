"""Charts built in the workers: the same JSON as the validated figures, and sensible."""

from __future__ import annotations

import json

import pytest

import crosslink
from crosslink.figures import bar_figure, end_effector_figure, unvalidated
from crosslink.figures.common import new_figure
from dashboard import charts


@pytest.fixture(scope="module")
def result() -> crosslink.StudyResult:
    return crosslink.run_study(None, [1])


def _both(build):
    checked = json.loads(charts.figure_json(build()))
    with unvalidated():
        fast = json.loads(charts.figure_json(build()))
    return checked, fast


@pytest.mark.parametrize(("overlay", "equal_axes"), [(False, True), (True, False), (True, True)])
def test_unvalidated_end_effector_json_equals_the_validated(result, overlay, equal_axes):
    checked, fast = _both(lambda: end_effector_figure(result.results, overlay, equal_axes))
    assert fast == checked


@pytest.mark.parametrize("lower_is_better", [True, False])
def test_unvalidated_bars_equal_the_validated(result, lower_is_better):
    names = [r.section_name for r in result.results]
    values = [r.measures.mpd for r in result.results]
    checked, fast = _both(lambda: bar_figure(names, values, "t", "MPD [mm]", lower_is_better,
                                              scale=1e3))  # fmt: skip
    assert fast == checked
    [bar] = checked["data"]
    assert bar["text"][0].split("<br>")[0] == f"{values[0] * 1e3:.4g}"
    best = min(range(6), key=values.__getitem__) if lower_is_better else max(
        range(6), key=values.__getitem__)  # fmt: skip
    assert checked["layout"]["annotations"][0]["x"] == names[best].replace("_", " ")


def test_validation_is_back_on_after_the_block():
    with unvalidated():
        pass
    with pytest.raises(ValueError, match="Invalid property"):
        new_figure({"data": [{"type": "bar", "nonsense": 1}]})


def test_explore_charts_carry_the_template(result):
    panels, close_up, mpd, area = charts.explore_charts(result, overlay=False, equal_axes=True)
    for text in (panels, close_up, mpd, area):
        layout = json.loads(text)["layout"]
        assert layout["template"]["layout"]["paper_bgcolor"] == "rgba(0,0,0,0)"
    assert json.loads(mpd)["layout"]["yaxis"]["title"]["text"] == "MPD: above the best [%]"


def test_a_measure_without_a_better_direction_marks_no_bar(result):
    """Issue 13: the TI chart called the highest TI "best" with no reason."""
    names = [r.section_name for r in result.results]
    ti = [r.sensitivity.total_inertia for r in result.results]
    figure = json.loads(charts.bars_chart(names, ti, "TI", "TI [kg·m²]", mark_best=False))
    assert "annotations" not in figure["layout"]
    assert set(figure["data"][0]["marker"]["line"]["width"]) == {0}
