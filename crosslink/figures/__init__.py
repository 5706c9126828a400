"""Plotly figure builders for the dashboard and for notebooks.

The core computes in SI; these builders convert to the units people read -- millimetres,
degrees -- and say so in every axis title. They import Plotly (the ``app`` extra) but not
Streamlit, so a notebook can use them as they are.

They are grouped by subject, each group a module of this package, and all are importable
from here: :mod:`~crosslink.figures.shapes` (the sections drawn),
:mod:`~crosslink.figures.bars` (a measure per section and per case, the sensitivity),
:mod:`~crosslink.figures.tip` (the end points, MPP and ellipses, the methods),
:mod:`~crosslink.figures.motion` (time histories, animations, the bent link),
:mod:`~crosslink.figures.design` (Sobol' indices, allocations, the Pareto front), and
:mod:`~crosslink.figures.common` (units, colours, legends, input checks).
"""

from __future__ import annotations

from .bars import RELATIVE_BELOW, bar_figure, case_bars_figure, sensitivity_figure
from .common import (
    BEST,
    BOTTOM_LEGEND,
    COLOURS,
    MM,
    NEUTRAL,
    TIP_RESULTS,
    grid_meta,
    unvalidated,
)
from .design import (
    DESIGN_AXES,
    LOG_SPAN,
    SOBOL_TITLES,
    allocation_figure,
    pareto_figure,
    sobol_figure,
)
from .motion import (
    SLIDER_BELOW_TITLE,
    arm_animation,
    arm_motion_figure,
    deflection_figure,
    motion_figure,
    planar_arm_animation,
)
from .shapes import sections_figure
from .tip import PANEL_MARGIN, convergence_figure, end_effector_figure, methods_figure, mpp_figure

__all__ = [
    "BEST",
    "BOTTOM_LEGEND",
    "COLOURS",
    "DESIGN_AXES",
    "LOG_SPAN",
    "MM",
    "NEUTRAL",
    "PANEL_MARGIN",
    "RELATIVE_BELOW",
    "SLIDER_BELOW_TITLE",
    "SOBOL_TITLES",
    "TIP_RESULTS",
    "allocation_figure",
    "arm_animation",
    "arm_motion_figure",
    "bar_figure",
    "case_bars_figure",
    "convergence_figure",
    "deflection_figure",
    "end_effector_figure",
    "grid_meta",
    "methods_figure",
    "motion_figure",
    "mpp_figure",
    "pareto_figure",
    "planar_arm_animation",
    "sections_figure",
    "sensitivity_figure",
    "sobol_figure",
    "unvalidated",
]
