"""Colours and line styles of the plotted series, the same in every plot and workbook.

The plots (:mod:`trackcalc.ui.plotting`) and the workbook's native charts
(:mod:`trackcalc.reports.workbook`) both read this table, so that a model
has one colour wherever it is drawn.  The plots name matplotlib's colour
cycle (``"C0"``, ...); a workbook needs the colour itself, which
:data:`CYCLE_HEX` gives for matplotlib's default cycle ("tab10").  Charts
that may be printed in black and white also tell the series apart by their
dash (:data:`MODEL_DASHES`, :data:`QUANTITY_STYLES`, DrawingML preset dash
names as Excel knows them).
"""

from __future__ import annotations

__all__ = ["MODEL_COLOURS", "CYCLE_HEX", "MODEL_DASHES", "QUANTITY_STYLES", "model_hex"]

#: One colour per model, the same on every plot of every notebook and in the workbook.
MODEL_COLOURS = {"uniform": "C0", "trapezoidal": "C1", "rigid": "C2", "flexible": "C3",
                 "multipeak": "C9"}

#: matplotlib's default colour cycle (``tab10``) as RGB hex, without ``#``.
CYCLE_HEX = {"C0": "1F77B4", "C1": "FF7F0E", "C2": "2CA02C", "C3": "D62728", "C4": "9467BD",
             "C5": "8C564B", "C6": "E377C2", "C7": "7F7F7F", "C8": "BCBD22", "C9": "17BECF"}

#: Dash of each model's line in the workbook charts (DrawingML ``prstDash``).
MODEL_DASHES = {"uniform": "solid", "trapezoidal": "dash", "rigid": "lgDashDot",
                "flexible": "sysDot", "multipeak": "sysDash"}

#: RGB hex and dash of the three forces on one model's chart: colours that no model
#: has (cycle C4, C5 and black), so that a force curve is never mistaken for a model.
QUANTITY_STYLES = {"tractive_effort_N": (CYCLE_HEX["C4"], "dash"),
                   "motion_resistance_N": (CYCLE_HEX["C5"], "lgDashDot"),
                   "drawbar_pull_N": ("000000", "solid")}


def model_hex(model: str, index: int = 0) -> str:
    """RGB hex of a model's colour; for another name, the ``index``-th cycle colour.

    Examples
    --------
    >>> model_hex("rigid")
    '2CA02C'
    """
    return CYCLE_HEX[MODEL_COLOURS.get(model, f"C{index % 10}")]
