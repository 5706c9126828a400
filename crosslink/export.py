"""CSV text of study tables, shared by the command line and the dashboard.

One function per table, so that a file downloaded from the dashboard is byte for byte what
``crosslink study|runs|sensitivity --out FILE.csv`` writes for the same settings.
"""

from __future__ import annotations

import pandas as pd

from .plain import csv_cell
from .study import StudyResult

__all__ = ["runs_csv", "sensitivity_csv", "study_csv", "table_csv"]


def table_csv(frame: pd.DataFrame) -> str:
    """A table as CSV text: no index, full float precision, empty cells for missing values.

    Numbers are written as numbers; a text cell that a spreadsheet would read as a formula
    (starting with ``=``, ``+``, ``-``, ``@``, tab or carriage return -- possible only for
    names a user gave through the Python API) is prefixed with ``'``.
    """
    safe = frame.copy()
    for column in safe.columns:
        if not pd.api.types.is_numeric_dtype(safe[column]):
            safe[column] = safe[column].map(csv_cell)
    return safe.to_csv(index=False, lineterminator="\n")


def study_csv(result: StudyResult) -> str:
    """One row per section × case (``crosslink study``)."""
    return table_csv(result.to_dataframe())


def runs_csv(result: StudyResult) -> str:
    """Every run's parameters and end position (``crosslink runs``)."""
    return table_csv(result.runs_dataframe())


def sensitivity_csv(result: StudyResult) -> str:
    """TI, K, c_i and L per section (``crosslink sensitivity``)."""
    return table_csv(result.sensitivity_dataframe())
