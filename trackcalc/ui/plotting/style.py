"""The look every plot shares: each model's colour and dash, the slip axis, legend titles.

A model keeps its colour (:data:`MODEL_COLOURS`) and its dash (from
:data:`trackcalc.core.styles.MODEL_DASHES`) on every plot of every notebook and in
the workbook's charts; :mod:`trackcalc.core.styles` holds the tables for both.
"""

from __future__ import annotations

from ...core.parameters import FLAT_MODELS, WHEELED_MODELS
from ...core.styles import MODEL_COLOURS, MODEL_DASHES

__all__ = ["MODEL_COLOURS", "model_colour", "model_colours", "model_linestyle", "legend_title",
           "SLIP_LABEL", "FLAT_MODELS", "WHEELED_MODELS"]

#: The label of a slip axis in percent.
SLIP_LABEL = "Slip $i$ [%]"

#: matplotlib line style of each DrawingML dash of :data:`trackcalc.core.styles.MODEL_DASHES`.
_MPL_DASHES = {"solid": "-", "dash": "--", "lgDashDot": "-.", "sysDot": ":",
               "sysDash": (0, (3, 1))}


def model_colour(model: str, index: int = 0) -> str:
    """The colour of a model's lines.

    Parameters
    ----------
    model : str
        a model name [-]
    index : int, optional
        position of the model in the caller's list, for names not in
        :data:`MODEL_COLOURS` [-]

    Returns
    -------
    str
        a matplotlib colour [-]

    Examples
    --------
    >>> model_colour("flexible")
    'C3'
    """
    return MODEL_COLOURS.get(model, f"C{index}")


def model_colours(models) -> dict:
    """Colours of a list of model labels: the model's own, else the colours no model has.

    Examples
    --------
    >>> model_colours(["flexible", "rigid (chapter)"])
    {'flexible': 'C3', 'rigid (chapter)': 'C4'}
    """
    taken = set(MODEL_COLOURS.values())
    spare = (f"C{k}" for k in range(100) if f"C{k}" not in taken)
    return {m: MODEL_COLOURS[m] if m in MODEL_COLOURS else next(spare) for m in models}


def legend_title(models) -> str:
    """The title of a legend of model lines: "pressure model" for the flat models alone."""
    return "pressure model" if set(models) <= set(FLAT_MODELS) else "model"


def model_linestyle(model: str) -> str:
    """The matplotlib line style of a model, from its dash in the workbook charts.

    Parameters
    ----------
    model : str
        a model name; any other name is drawn solid [-]

    Returns
    -------
    str
        a matplotlib line style [-]

    Examples
    --------
    >>> model_linestyle("trapezoidal"), model_linestyle("flexible"), model_linestyle("x")
    ('--', ':', '-')
    """
    return _MPL_DASHES.get(MODEL_DASHES.get(model, "solid"), "-")
