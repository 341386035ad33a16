"""Monte Carlo bands of a result against slip, and their convergence.

From :mod:`trackcalc.analysis.uncertainty` (notebook 06): the median and 95 %
band per model, and the running mean and sd against the number of samples.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from ...core.errors import InputError
from .style import SLIP_LABEL, model_colours, model_linestyle

__all__ = ["BAND_QUANTITIES", "plot_bands", "plot_convergence"]


#: Band columns that :func:`plot_bands` draws: column -> (label, scale to the unit shown).
BAND_QUANTITIES = {"drawbar_pull_N": ("Drawbar pull $F_h$ [kN]", 1e-3),
                   "tractive_effort_N": ("Tractive effort $F_t$ [kN]", 1e-3),
                   "tractive_efficiency": ("Tractive efficiency $\\eta$ [%]", 100.0),
                   "motion_resistance_N": ("Motion resistance $R$ [kN]", 1e-3)}


def plot_bands(bands, column="drawbar_pull_N", ax=None, first_order=None):
    """A result against slip with its Monte Carlo 95 % band, per model.

    Parameters
    ----------
    bands : Bands
        :func:`trackcalc.analysis.uncertainty.monte_carlo` of a case
    column : str, optional
        a key of :data:`BAND_QUANTITIES` [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure
    first_order : pandas.DataFrame, optional
        :func:`trackcalc.analysis.uncertainty.delta_method` of the same case:
        its mean ± 1.96 sd is drawn as thin dotted lines, a check of the band [-]

    Returns
    -------
    fig, ax, artists
        ``artists[model]`` is ``{"band": PolyCollection, "median": Line2D,
        "mean": Line2D}``; x is slip [%], y in the unit of :data:`BAND_QUANTITIES`

    Examples
    --------
    >>> import dataclasses, matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc import default_case
    >>> from trackcalc.analysis.uncertainty import monte_carlo
    >>> from trackcalc.models.case import Uncertainty
    >>> case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
    ...     ("soil.c_a",), (200.0,), ((1.0,),)))
    >>> fig, ax, art = plot_bands(monte_carlo(case, "uniform", n=50, slip=[0.1, 0.2]))
    >>> [round(float(v), 3) for v in art["uniform"]["median"].get_ydata()]
    [13.772, 15.143]
    """
    if column not in BAND_QUANTITIES:
        raise InputError(f"column = {column!r}: plot_bands draws "
                         f"{', '.join(BAND_QUANTITIES)}")
    label, scale = BAND_QUANTITIES[column]
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.4), layout="constrained")
    fig = ax.figure
    t = bands.table()
    colours = model_colours(bands.models)
    artists = {}
    for m in bands.models:
        rows = t[t["model"] == m]
        x = rows["slip"].to_numpy() * 100.0
        lo, med, hi, mean = (rows[f"{column}_{s}"].to_numpy() * scale for s in
                             ("q025", "q500", "q975", "mean"))
        c = colours[m]
        band = ax.fill_between(x, lo, hi, color=c, alpha=0.2, lw=0,
                               label=f"{m}: 95 % of {int(rows['n_ok'].iloc[0])} samples")
        (line_med,) = ax.plot(x, med, color=c, lw=1.8, ls=model_linestyle(m),
                              label=f"{m}: median")
        (line_mean,) = ax.plot(x, mean, color=c, lw=0.9, ls=":", label=f"{m}: mean")
        artists[m] = {"band": band, "median": line_med, "mean": line_mean}
        if first_order is not None:
            fo = first_order[first_order["model"] == m]
            mu, sd = (fo[f"{column}_{s}"].to_numpy() * scale for s in ("mean", "sd"))
            for sign in (-1, 1):
                ax.plot(fo["slip"].to_numpy() * 100.0, mu + sign * 1.96 * sd, color="k",
                        lw=0.8, ls=(0, (1, 2)),
                        label="first order, mean ± 1.96 sd" if sign < 0 and m ==
                        bands.models[0] else None)
    ax.set(xlabel=SLIP_LABEL, ylabel=label,
           title=f"{label.split(' [')[0]}: Monte Carlo median and 95 % band")
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0.0)
    ax.legend(fontsize=8, loc="lower right")
    return fig, ax, artists


def plot_convergence(running, ax=None, label="drawbar pull [kN]", scale=1e-3, exact=None):
    """The Monte Carlo mean and sd of one result against the number of samples.

    Parameters
    ----------
    running : pandas.DataFrame
        :func:`trackcalc.analysis.uncertainty.running_statistics` of the result
    ax : matplotlib.axes.Axes, optional
    label : str, optional
        what the result is, with its unit after the scale [-]
    scale : float, optional
        factor to the unit of ``label`` [-]
    exact : tuple of float, optional
        ``(mean, sd)`` to draw as references, e.g. the delta method's, SI

    Returns
    -------
    fig, ax, artists
        ``artists`` has ``"mean"``, ``"band"`` (mean ± 1.96 standard errors)
        and ``"sd"`` (the sd on the right axis)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
    fig = ax.figure
    n = running["n"].to_numpy()
    mean = running["mean"].to_numpy() * scale
    se = running["se_mean"].to_numpy() * scale
    (line_mean,) = ax.plot(n, mean, "o-", ms=3, color="C0", label="mean")
    band = ax.fill_between(n, mean - 1.96 * se, mean + 1.96 * se, color="C0", alpha=0.2,
                           lw=0, label="mean ± 1.96 standard errors")
    ax.set_xscale("log")
    ax.set(xlabel="samples n", ylabel=f"mean {label}",
           title="Convergence of the Monte Carlo estimates")
    ax2 = ax.twinx()
    (line_sd,) = ax2.plot(n, running["sd"].to_numpy() * scale, "s-", ms=3, color="C1",
                          label="sd (right axis)")
    ax2.set_ylabel(f"sd {label}", color="C1")
    if exact is not None:
        ax.axhline(exact[0] * scale, color="C0", lw=0.8, ls="--", label="first-order mean")
        ax2.axhline(exact[1] * scale, color="C1", lw=0.8, ls="--", label="first-order sd")
    handles = ax.get_legend_handles_labels()
    h2 = ax2.get_legend_handles_labels()
    # below the axes: the curves fill the plot at either end
    ax.legend(handles[0] + h2[0], handles[1] + h2[1], fontsize=8, loc="upper center",
              bbox_to_anchor=(0.5, -0.16), ncol=3)
    ax.grid(True, alpha=0.3)
    return fig, ax, {"mean": line_mean, "band": band, "sd": line_sd}
