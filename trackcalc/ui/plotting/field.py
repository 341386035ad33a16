"""Measured traction against the models, and a calibration's before and after.

The records (scatter or hexbin density) with binned medians and every model's
curve, the residuals, and a calibration's starting and calibrated curves, from
:mod:`trackcalc.analysis` (notebook 05).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...core.errors import InputError
from .style import SLIP_LABEL, model_colours, model_linestyle

__all__ = ["SCATTER_LIMIT", "TRACTION_QUANTITIES", "binned_medians", "plot_traction_comparison",
           "plot_traction_residuals", "plot_calibration"]


#: Up to this many measured points are drawn one by one; beyond, as a hexbin density [-].
SCATTER_LIMIT = 2000

#: Measured quantities of :func:`plot_traction_comparison`: name -> axis label.
TRACTION_QUANTITIES = {"drawbar_pull": "Drawbar pull $F_h$",
                       "tractive_effort": "Tractive effort $F_t$"}

_WEIGHT_MARKERS = ("o", "s", "^", "D", "v", "P")


def binned_medians(x, y, bins=20):
    """Median and quartiles of ``y`` in equal bins of ``x``: a curve through scattered records.

    Parameters
    ----------
    x, y : array_like
        the points, one-dimensional, the same length [any unit]
    bins : int, optional
        equal bins from the smallest to the largest ``x``; each holds
        ``[edge_k, edge_k+1)``, the last also its upper edge [-]

    Returns
    -------
    dict of ndarray
        per bin that holds a point: ``"x"`` the median ``x`` of its points,
        ``"median"``, ``"q25"``, ``"q75"`` of its ``y`` (numpy's default,
        linear, quantiles), ``"count"`` its points; and ``"edges"``, the
        ``bins + 1`` edges [units of x and y]

    Raises
    ------
    InputError
        if ``x`` and ``y`` differ in length, hold no point, or ``bins`` is
        not a whole number >= 1.

    Examples
    --------
    >>> b = binned_medians([0.0, 1.0, 2.0, 9.0, 10.0], [1.0, 3.0, 2.0, 5.0, 7.0], bins=2)
    >>> b["x"].tolist(), b["median"].tolist(), b["count"].tolist()
    ([1.0, 9.5], [2.0, 6.0], [3, 2])
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if isinstance(bins, bool) or not isinstance(bins, (int, np.integer)) or bins < 1:
        raise InputError(f"bins = {bins!r} must be a whole number >= 1")
    if x.size != y.size or x.size == 0:
        raise InputError(f"binned_medians: x and y must hold the same number of points, at "
                         f"least one (got {x.size} and {y.size})")
    edges = np.linspace(x.min(), x.max(), int(bins) + 1)
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, int(bins) - 1)
    out = {"x": [], "median": [], "q25": [], "q75": [], "count": []}
    for b in np.unique(k):
        sel = k == b
        q25, q50, q75 = np.percentile(y[sel], [25.0, 50.0, 75.0])
        out["x"].append(float(np.median(x[sel])))
        out["median"].append(float(q50))
        out["q25"].append(float(q25))
        out["q75"].append(float(q75))
        out["count"].append(int(sel.sum()))
    result = {key: np.array(v, dtype=int if key == "count" else float) for key, v in out.items()}
    result["edges"] = edges
    return result


def _check_quantity(comparison, quantity):
    if quantity not in TRACTION_QUANTITIES:
        raise InputError(f"unknown quantity {quantity!r}; valid quantities: "
                         f"{', '.join(TRACTION_QUANTITIES)}")
    if quantity not in comparison.quantities:
        raise InputError(f"the records hold no {quantity.replace('_', ' ')}; they hold: "
                         f"{', '.join(q.replace('_', ' ') for q in comparison.quantities)}")
    return comparison.points[comparison.points["quantity"] == quantity]


def _weight_text(w):
    return f"W = {w / 1e3:.4g} kN"


def _shade(colour, k, n):
    """The colour darkened toward black for the k-th of n weights (the lightest load first)."""
    from matplotlib.colors import to_rgb

    if n <= 1:
        return colour
    f = 0.45 * k / (n - 1)
    return tuple((1.0 - f) * c for c in to_rgb(colour))


def _density_cmap():
    """Light greys: a cell of one point still shows, and the curves stand out of the densest."""
    from matplotlib.colors import ListedColormap

    return ListedColormap(plt.get_cmap("Greys")(np.linspace(0.12, 0.6, 200)))


def _draw_records(ax, points, bins, scatter_limit):
    """The measured points (scatter or hexbin) and their binned medians per weight [%, kN]."""
    weights = sorted(set(points["weight_N"].tolist()))
    several = len(weights) > 1
    art = {"points": {}, "density": None, "colorbar": None, "medians": {}, "bins": {}}
    slip = points["slip"].to_numpy(dtype=float) * 100.0
    force = points["measured_N"].to_numpy(dtype=float) / 1e3
    w_all = points["weight_N"].to_numpy(dtype=float)
    if len(points) > scatter_limit:
        hb = ax.hexbin(slip, force, gridsize=60, mincnt=1, bins="log", cmap=_density_cmap(),
                       linewidths=0.2, zorder=1)
        art["density"] = hb
        art["colorbar"] = ax.figure.colorbar(hb, ax=ax, location="bottom", pad=0.02,
                                             fraction=0.05, aspect=40)
        art["colorbar"].set_label(f"measured points per cell ({len(points)} points)")
    for k, w in enumerate(weights):
        sel = w_all == w
        marker = _WEIGHT_MARKERS[k % len(_WEIGHT_MARKERS)]
        suffix = f", {_weight_text(w)}" if several else ""
        if art["density"] is None:
            art["points"][w] = ax.scatter(slip[sel], force[sel], s=12, marker=marker,
                                          color="0.6", alpha=0.6, lw=0, zorder=1,
                                          label=f"measured{suffix}")
        b = binned_medians(slip[sel], force[sel], bins)
        art["bins"][w] = b
        art["medians"][w] = ax.errorbar(
            b["x"], b["median"], yerr=[b["median"] - b["q25"], b["q75"] - b["median"]],
            fmt=marker, ms=4.5, color="k", mfc="white", ecolor="k", elinewidth=0.9, capsize=2,
            zorder=4, label=f"binned median, 25–75 %{suffix}")
    return art


def _draw_curves(ax, curves, model, quantity, weights, colour, linestyle, label, zorder=3):
    """One model's curve per weight [%, kN]; ``label`` gets the weight when there are several."""
    lines = {}
    column = f"{quantity}_N"
    for k, w in enumerate(weights):
        rows = curves[(curves["model"] == model) & (curves["weight_N"] == w)]
        text = label + (f", {_weight_text(w)}" if len(weights) > 1 else "")
        (lines[w],) = ax.plot(rows["slip"].to_numpy(dtype=float) * 100.0,
                              rows[column].to_numpy(dtype=float) / 1e3,
                              color=_shade(colour, k, len(weights)), ls=linestyle, lw=1.6,
                              label=text, zorder=zorder)
    return lines


def plot_traction_comparison(comparison, quantity="drawbar_pull", ax=None, bins=20,
                             scatter_limit=SCATTER_LIMIT):
    """Measured traction against slip with every model's curve over it.

    Parameters
    ----------
    comparison : Comparison
        :func:`trackcalc.analysis.compare_traction` of the records [-]
    quantity : {"drawbar_pull", "tractive_effort"}, optional
        the measured force to show, vehicle totals [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    bins : int, optional
        equal slip bins of the medians, per weight (:func:`binned_medians`) [-]
    scatter_limit : int, optional
        up to this many points are drawn one by one, beyond it as a hexbin
        density with a colour bar of points per cell [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes; x the slip [%], y the force [kN] [-]
    artists : dict
        ``"points"``: ``{weight [N]: PathCollection}`` (empty for a
        density), ``"density"``: the hexbin's PolyCollection or None,
        ``"colorbar"``: its Colorbar or None, ``"medians"``: ``{weight:
        ErrorbarContainer}``, ``"bins"``: ``{weight: binned_medians(...)}``
        in [%] and [kN], ``"curves"``: ``{(model, weight): Line2D}`` [-]

    Raises
    ------
    InputError
        for an unknown quantity or one the records do not hold.

    Notes
    -----
    The medians are binned per weight, since each weight has its own model
    curve; a heavier load's curve is drawn darker.  Each model has its
    colour (:data:`~trackcalc.core.styles.MODEL_COLOURS`) and dash
    (:data:`trackcalc.core.styles.MODEL_DASHES`) of every other plot.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> from trackcalc.analysis import compare_traction
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.traction import read_traction_records
    >>> rec = read_traction_records(sample_records("traction"))
    >>> cmp = compare_traction(trackcalc.default_case(), rec, ["uniform", "trapezoidal"])
    >>> fig, ax, artists = plot_traction_comparison(cmp)
    >>> sorted(artists["curves"])[0], artists["density"] is None
    (('trapezoidal', 24000.0), True)
    >>> plt.close(fig)
    """
    points = _check_quantity(comparison, quantity)
    if ax is None:
        _, ax = plt.subplots(figsize=(10.0, 5.0), layout="constrained")
    art = _draw_records(ax, points, bins, scatter_limit)
    weights = sorted(art["bins"])
    colours = model_colours(comparison.models)
    art["curves"] = {}
    for model in comparison.models:
        for w, line in _draw_curves(ax, comparison.curves, model, quantity, weights,
                                    colours[model], model_linestyle(model), model).items():
            art["curves"][model, w] = line
    name = TRACTION_QUANTITIES[quantity]
    ax.set(xlabel=SLIP_LABEL, ylabel=f"{name} [kN]",
           title=f"{name.split(' $')[0]}: measured (vehicle total) and the models")
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0.0)
    _outside_legend(ax)
    return ax.figure, ax, art


def _outside_legend(ax, **kw):
    """The legend to the right of the axes, where it covers no data."""
    return ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                     borderaxespad=0.0, title_fontsize=8, **kw)


def _draw_residuals(ax, points, column, colour, label, bins, raw, marker="o", linestyle="-",
                    band_alpha=0.18):
    """Binned medians of one model's residuals with their 25–75 % band; raw points if asked."""
    slip = points["slip"].to_numpy(dtype=float) * 100.0
    resid = points[column].to_numpy(dtype=float) / 1e3
    art = {"points": None}
    if raw:
        art["points"] = ax.scatter(slip, resid, s=8, color=colour, alpha=0.25, lw=0, zorder=1)
    b = binned_medians(slip, resid, bins)
    art["bins"] = b
    art["band"] = ax.fill_between(b["x"], b["q25"], b["q75"], color=colour, alpha=band_alpha,
                                  lw=0, zorder=2)
    (art["median"],) = ax.plot(b["x"], b["median"], marker=marker, ms=4, color=colour,
                               ls=linestyle, lw=1.4, label=label, zorder=3)
    return art


def _residual_axes(ax, quantity, title):
    zero = ax.axhline(0.0, color="k", lw=0.9, zorder=2.5)
    ax.set(xlabel=SLIP_LABEL, ylabel=f"{TRACTION_QUANTITIES[quantity]}: measured − model [kN]",
           title=title)
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0.0)
    return zero


def plot_traction_residuals(comparison, quantity="drawbar_pull", ax=None, bins=20,
                            scatter_limit=SCATTER_LIMIT):
    """Residuals (measured minus model) against slip: binned medians and spread per model.

    Parameters
    ----------
    comparison : Comparison
        :func:`trackcalc.analysis.compare_traction` of the records [-]
    quantity : {"drawbar_pull", "tractive_effort"}, optional
        the measured force [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    bins : int, optional
        equal slip bins of the medians (all weights together: the residuals
        are each point's own model's) [-]
    scatter_limit : int, optional
        up to this many points the raw residuals are drawn too, faint [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes; x the slip [%], y the residual [kN] [-]
    artists : dict
        ``"zero"``: the zero line; per model ``{"median": Line2D, "band":
        PolyCollection, "points": PathCollection or None, "bins":
        binned_medians(...)}`` in [%] and [kN] [-]

    Raises
    ------
    InputError
        for an unknown quantity or one the records do not hold.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> from trackcalc.analysis import compare_traction
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.traction import read_traction_records
    >>> rec = read_traction_records(sample_records("traction"))
    >>> cmp = compare_traction(trackcalc.default_case(), rec, ["uniform", "trapezoidal"])
    >>> fig, ax, artists = plot_traction_residuals(cmp)
    >>> artists["zero"].get_ydata()
    [0.0, 0.0]
    >>> plt.close(fig)
    """
    points = _check_quantity(comparison, quantity)
    if ax is None:
        _, ax = plt.subplots(figsize=(10.0, 4.2), layout="constrained")
    colours = model_colours(comparison.models)
    raw = len(points) <= scatter_limit
    art = {}
    for k, model in enumerate(comparison.models):
        art[model] = _draw_residuals(ax, points, f"{model}_residual_N", colours[model], model,
                                     bins, raw, marker=_WEIGHT_MARKERS[k % 6],
                                     linestyle=model_linestyle(model))
    name = TRACTION_QUANTITIES[quantity].split(" $")[0]
    art["zero"] = _residual_axes(
        ax, quantity, f"{name}: residuals, binned median and 25–75 % band"
        + ("" if raw else f" ({len(points)} points)"))
    _outside_legend(ax, title="model")
    return ax.figure, ax, art


def _fit_label(traction_fit):
    parts = []
    for name, est, _, _, _, unit in traction_fit.fit.rows():
        parts.append(f"{name} = {est:.4g}" + ("" if unit == "-" else f" {unit}"))
    return ", ".join(parts)


def _start_label(traction_fit):
    """The starting values of the freed keys, in the fit's display units."""
    case = traction_fit.start.case
    parts = []
    for (name, est, _, _, _, unit), free in zip(traction_fit.fit.rows(), traction_fit.free,
                                                strict=True):
        table, _, key = free.rpartition(".")
        si = float(traction_fit.fit[name])
        per_si = est / si if si else 1.0  # display units per SI unit
        shown = float(getattr(getattr(case, table), key)) * per_si
        parts.append(f"{name} = {shown:.4g}" + ("" if unit == "-" else f" {unit}"))
    return ", ".join(parts)


def plot_calibration(traction_fit, quantity="drawbar_pull", axes=None, bins=20,
                     scatter_limit=SCATTER_LIMIT):
    """A calibration in two panels: records with the starting and calibrated curves; residuals.

    Parameters
    ----------
    traction_fit : TractionFit
        :func:`trackcalc.analysis.calibrate_traction` [-]
    quantity : {"drawbar_pull", "tractive_effort"}, optional
        the measured force [-]
    axes : sequence of 2 matplotlib.axes.Axes, optional
        where to draw the records and the residuals; default a new figure
        of two panels side by side [-]
    bins : int, optional
        equal slip bins of the medians [-]
    scatter_limit : int, optional
        as in :func:`plot_traction_comparison` [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of the axes [-]
    axes : tuple of 2 Axes
        the records (x slip [%], y force [kN]) and the residuals (x slip
        [%], y measured minus model [kN]) [-]
    artists : dict
        ``"records"``: as ``artists`` of :func:`plot_traction_comparison`
        without ``"curves"``; ``"start"``, ``"calibrated"``: ``{weight [N]:
        Line2D}`` the model's curves, dashed with the starting parameters and
        solid with the calibrated ones; ``"residuals"``: ``{"start": ...,
        "calibrated": ...}`` as one model's entry of
        :func:`plot_traction_residuals`; ``"zero"``: the zero line [-]

    Raises
    ------
    InputError
        for an unknown quantity, one the records do not hold, or ``axes``
        that are not two.

    Examples
    --------
    >>> import warnings
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> from trackcalc.analysis import calibrate_traction
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.traction import read_traction_records
    >>> rec = read_traction_records(sample_records("traction"))
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     cal = calibrate_traction(trackcalc.default_case(), rec, "trapezoidal", "K")
    >>> fig, axes, artists = plot_calibration(cal)
    >>> sorted(artists["calibrated"])
    [24000.0, 30000.0]
    >>> plt.close(fig)
    """
    start, calibrated = traction_fit.start, traction_fit.calibrated
    points_start = _check_quantity(start, quantity)
    points_cal = _check_quantity(calibrated, quantity)
    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(12.0, 4.8), layout="constrained")
        fig.suptitle(f"Calibration of the {traction_fit.model} model to the records "
                     f"({', '.join(f.rpartition('.')[2] for f in traction_fit.free)} free, "
                     f"loss {traction_fit.loss})")
    axes = list(np.asarray(axes, dtype=object).flat)
    if len(axes) != 2:
        raise InputError(f"plot_calibration needs 2 axes, got {len(axes)}")
    ax_rec, ax_res = axes
    model = traction_fit.model
    colour = model_colours([model])[model]
    art = {"records": _draw_records(ax_rec, points_cal, bins, scatter_limit)}
    weights = sorted(art["records"]["bins"])
    art["start"] = _draw_curves(ax_rec, start.curves, model, quantity, weights, "0.35", "--",
                                "start")
    art["calibrated"] = _draw_curves(ax_rec, calibrated.curves, model, quantity, weights,
                                     colour, "-", "calibrated")
    name = TRACTION_QUANTITIES[quantity]
    ax_rec.set(xlabel=SLIP_LABEL, ylabel=f"{name} [kN]",
               title=f"{name.split(' $')[0]}: records, starting and calibrated curves")
    ax_rec.grid(True, alpha=0.3)
    ax_rec.set_xlim(left=0.0)
    ax_rec.legend(fontsize=7.5, loc="lower right")
    raw = len(points_cal) <= scatter_limit
    column = f"{model}_residual_N"
    art["residuals"] = {
        "start": _draw_residuals(ax_res, points_start, column, "0.35",
                                 f"start: {_start_label(traction_fit)}", bins, raw,
                                 marker="s", linestyle="--"),
        "calibrated": _draw_residuals(ax_res, points_cal, column, colour,
                                      f"calibrated: {_fit_label(traction_fit)}", bins, raw)}
    art["zero"] = _residual_axes(ax_res, quantity,
                                 "Residuals before and after: binned median, 25–75 % band")
    ax_res.legend(fontsize=8, loc="upper right")
    return ax_rec.figure, (ax_rec, ax_res), art
