"""The performance against slip, in four panels (the curves of sections 4.5–4.8).

Tractive effort, motion resistance, drawbar pull and efficiency of a sweep,
and, shaded over every panel, the slips at which the belt slips on the drive
wheel (the sweep's ``belt_slip`` > 0: the friction drive limits and the soil
works at a lower slip, ``soil_slip``).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .style import SLIP_LABEL, legend_title, model_colours

__all__ = ["PERFORMANCE_QUANTITIES", "BELT_SLIP_LABEL", "performance_data", "belt_slip_runs",
           "shade_belt_slip", "plot_performance"]


#: The four panels of :func:`plot_performance`, in order: sweep column ->
#: (axis label, display unit, factor from SI to the display unit).
PERFORMANCE_QUANTITIES = {
    "tractive_effort_N": ("Tractive effort $F_t$", "kN", 1e-3),
    "motion_resistance_N": ("Motion resistance $R_e + R_i$", "kN", 1e-3),
    "drawbar_pull_N": ("Drawbar pull $F_h$", "kN", 1e-3),
    "tractive_efficiency": (r"Tractive efficiency $\eta$", "%", 1e2),
}


#: The legend entry of the shaded band where the belt slips on the drive wheel.
BELT_SLIP_LABEL = "belt slips on the drive wheel"


def performance_data(df, model: str, quantity: str):
    """Slip and one quantity of one model of a sweep, in the plotted units.

    Parameters
    ----------
    df : pandas.DataFrame
        result of :func:`trackcalc.sweep` [-]
    model : str
        a model name present in ``df["model"]`` [-]
    quantity : str
        a key of :data:`PERFORMANCE_QUANTITIES` [-]

    Returns
    -------
    slip, value : ndarray
        slip [%] and the quantity in its display unit [kN or %]

    Raises
    ------
    KeyError
        if the model is not in ``df`` or the quantity is not a panel.

    Examples
    --------
    >>> import trackcalc
    >>> df = trackcalc.sweep(trackcalc.default_case(), "uniform", [0.0, 0.2])
    >>> x, y = performance_data(df, "uniform", "drawbar_pull_N")
    >>> x.tolist(), y.round(3).tolist()
    ([0.0, 20.0], [-0.019, 15.122])
    """
    _, _, factor = PERFORMANCE_QUANTITIES[quantity]
    rows = df[df["model"] == model]
    if rows.empty:
        raise KeyError(f"model {model!r} is not in the sweep (models: "
                       f"{', '.join(map(str, df['model'].unique()))})")
    return (rows["slip"].to_numpy(dtype=float) * 100.0,
            rows[quantity].to_numpy(dtype=float) * factor)


def belt_slip_runs(df, model: str) -> list:
    """The runs of consecutive slips of a model at which the belt slips on the drive wheel.

    Parameters
    ----------
    df : pandas.DataFrame
        result of :func:`trackcalc.sweep`; without a ``belt_slip`` column
        there are no runs [-]
    model : str
        a model name of ``df["model"]`` [-]

    Returns
    -------
    list of (float, float)
        ``(first, last)`` slip [%] of each run of the sweep's rows, in the
        sweep's order, with ``belt_slip`` > 0 (the band spans exactly those
        slips: where the belt starts to slip between two rows is not
        interpolated) [-]

    Examples
    --------
    >>> import pandas as pd
    >>> df = pd.DataFrame({"model": "uniform", "slip": [0.0, 0.1, 0.2, 0.3],
    ...                    "belt_slip": [0.0, 0.0, 0.05, 0.12]})
    >>> belt_slip_runs(df, "uniform")
    [(20.0, 30.0)]
    """
    if "belt_slip" not in df:
        return []
    rows = df[df["model"] == model]
    x = rows["slip"].to_numpy(dtype=float) * 100.0
    on = rows["belt_slip"].to_numpy(dtype=float) > 0.0
    runs, start = [], None
    for k, flag in enumerate(on):
        if flag and start is None:
            start = k
        if start is not None and (not flag or k == len(on) - 1):
            end = k if flag else k - 1
            runs.append((float(x[start]), float(x[end])))
            start = None
    return runs


def shade_belt_slip(axes, df, colours=None, previous=()):
    """Shade, on every panel, the slips at which the belt slips on the drive wheel.

    Parameters
    ----------
    axes : array_like of Axes
        the panels to shade [-]
    df : pandas.DataFrame
        the sweep (its ``belt_slip`` column) [-]
    colours : dict, optional
        ``{model: colour}``; default :func:`~.style.model_colours` [-]
    previous : sequence of Patch, optional
        the bands of an earlier call, removed first (an explorer's update) [-]

    Returns
    -------
    list of Patch
        the bands drawn.  One model: a band over each of its
        :func:`belt_slip_runs`, in its colour, labelled :data:`BELT_SLIP_LABEL`.
        Several: a grey band over the slips at which any model's belt slips
        (so that overlapping bands do not darken), labelled so, and for each
        model a strip in its colour along the top of the panel over its own
        runs [-]
    """
    for patch in previous:
        patch.remove()
    models = list(dict.fromkeys(df["model"]))
    colours = model_colours(models) if colours is None else colours
    panels = list(np.asarray(axes, dtype=object).flat)
    out = []

    def band(runs, label, **style):
        for lo, hi in runs:
            for ax in panels:
                out.append(ax.axvspan(lo, hi, lw=0, zorder=0, label=label, **style))
                label = "_nolegend_"

    if len(models) == 1:
        band(belt_slip_runs(df, models[0]), BELT_SLIP_LABEL, color=colours[models[0]],
             alpha=0.13)
        return out
    if "belt_slip" not in df:
        return out
    anywhere = df.groupby("slip", sort=True)["belt_slip"].max().reset_index()
    band(belt_slip_runs(anywhere.assign(model="any"), "any"), BELT_SLIP_LABEL, color="0.5",
         alpha=0.13)
    height = 0.02
    for k, model in enumerate(models):
        band(belt_slip_runs(df, model), "_nolegend_", color=colours[model], alpha=0.6,
             ymin=1.0 - height * (k + 1), ymax=1.0 - height * k)
    return out


def plot_performance(df, axes=None, belt_slip=True):
    """Tractive effort, motion resistance, drawbar pull and efficiency against slip.

    Parameters
    ----------
    df : pandas.DataFrame
        result of :func:`trackcalc.sweep` with one or more models [-]
    axes : array_like of 4 matplotlib.axes.Axes, optional
        where to draw, in the order of :data:`PERFORMANCE_QUANTITIES` (a 2x2
        array reads row by row); default a new 2x2 figure [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of the axes [-]
    axes : ndarray of Axes, shape (2, 2)
        the four panels [-]
    lines : dict
        ``{(model, quantity): Line2D}``, quantity a key of
        :data:`PERFORMANCE_QUANTITIES`; x is slip [%], y the quantity in kN
        (forces) or % (efficiency) [-]

    The figure's ``belt_slip_bands`` are the shaded bands of
    :func:`shade_belt_slip` (where the belt slips on the drive wheel); none
    with ``belt_slip=False`` (an explorer that shades them itself).

    Raises
    ------
    ValueError
        if ``axes`` does not hold four axes.

    Notes
    -----
    Each model keeps its colour of :data:`~trackcalc.core.styles.MODEL_COLOURS`; any other label in
    ``df["model"]`` (such as ``"rigid (chapter)"`` for a renamed sweep) takes
    the next colour of the cycle.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> df = trackcalc.sweep(trackcalc.default_case(), ["uniform", "trapezoidal"])
    >>> fig, axes, lines = plot_performance(df)
    >>> sorted(lines)[0]
    ('trapezoidal', 'drawbar_pull_N')
    >>> plt.close(fig)
    """
    if axes is None:
        fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.5), sharex=True, layout="constrained")
    axes = np.asarray(axes, dtype=object)
    if axes.size != len(PERFORMANCE_QUANTITIES):
        raise ValueError(f"axes must hold {len(PERFORMANCE_QUANTITIES)} Axes, got {axes.size}")
    axes = axes.reshape(2, 2)
    fig = axes.flat[0].figure
    models = list(dict.fromkeys(df["model"]))
    colours = model_colours(models)
    lines = {}
    for ax, (quantity, (label, unit, _)) in zip(axes.flat, PERFORMANCE_QUANTITIES.items(),
                                                 strict=True):
        for model in models:
            x, y = performance_data(df, model, quantity)
            (lines[model, quantity],) = ax.plot(x, y, color=colours[model], label=model)
        ax.set_ylabel(f"{label} [{unit}]")
        ax.grid(True, alpha=0.3)
    for top, bottom in zip(axes[0], axes[1], strict=True):
        bottom.set_xlabel(SLIP_LABEL)
        if top.get_shared_x_axes().joined(top, bottom):  # label the bottom row only
            top.tick_params(labelbottom=False)
        else:
            top.set_xlabel(SLIP_LABEL)
    fig.belt_slip_bands = shade_belt_slip(axes, df, colours) if belt_slip else []
    axes.flat[0].legend(title=legend_title(models))
    return fig, axes, lines
