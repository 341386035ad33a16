"""Which input moves a result most: tornado charts and Sobol indices.

The one-at-a-time swings and the Sobol indices with their intervals, from
:mod:`trackcalc.analysis.sensitivity`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...analysis.sensitivity import DEFAULT_STEP, INTERVAL_Z, result_unit, step_text
from ...core.errors import InputError
from ...core.parameters import parameter
from .performance import PERFORMANCE_QUANTITIES

__all__ = ["SENSITIVITY_COLOURS", "plot_tornado", "plot_sobol"]


#: Colours of the one-at-a-time bars and the Sobol indices: cycle colours no model has
#: (C4, C5 are the force curves' of the workbook; C9 and C4 here), so that a bar is never
#: read as a model.
SENSITIVITY_COLOURS = {"low": "C9", "high": "C4", "S1": "C9", "ST": "C4"}


def _result_text(result: str) -> tuple[str, str, float]:
    """Label, display unit and SI per display unit of a result column."""
    unit, scale = result_unit(result)
    if result in PERFORMANCE_QUANTITIES:
        label = PERFORMANCE_QUANTITIES[result][0]
    else:
        label = result.removesuffix("_N").replace("_", " ").capitalize()
    return label, unit, scale


def _one_slip(table, slip, what):
    slips = sorted(set(table["slip"]))
    if slip is None:
        if len(slips) > 1:
            raise InputError(f"{what} holds the slips {', '.join(f'{s:g}' for s in slips)}: "
                             "give slip= to choose one")
        slip = slips[0]
    rows = table[np.isclose(table["slip"], float(slip), rtol=0.0, atol=1e-12)]
    if rows.empty:
        raise InputError(f"{what} has no slip {slip:g}; it holds "
                         f"{', '.join(f'{s:g}' for s in slips)}")
    return float(rows["slip"].iloc[0]), rows


def _value_text(value, p_scale, unit):
    shown = f"{value / p_scale:.4g}"
    return shown if unit in ("-", "") else f"{shown} {unit}"


def plot_tornado(oat, ax=None, slip=None):
    """A tornado chart: the result with each key at -1 and +1 sd (or ±10 %), largest swing on top.

    Parameters
    ----------
    oat : OneAtATime or pandas.DataFrame
        :func:`trackcalc.analysis.sensitivity.one_at_a_time`, or its
        ``table`` (which holds the base result and the result column's
        name is then taken as a drawbar pull in N unless ``oat`` is the
        result object) [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    slip : float, optional
        which slip, if the study holds several [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes; x the result in its display unit (kN for forces), one row
        per key [-]
    artists : dict
        ``"low"``, ``"high"``: the BarContainers of the -step and +step bars
        (from the base to the result at the step, display units); ``"base"``:
        the vertical line at the base result; ``"keys"``: the keys, top row
        first [-]

    Raises
    ------
    InputError
        for a study of several slips without ``slip``, or a slip it lacks.

    Notes
    -----
    A key's row label gives the values at the -step and the +step; a step
    that stopped at the valid range's edge is marked ``*`` (the study's notes
    say which).  The title, the legend and the x label say how the keys were
    moved: ``±1 sd`` (the case's), ``±10 %`` (of each value, where the case
    gives no sd) or both.  Where the friction drive limits the thrust at the
    case's values, a line on the chart says so: the soil's keys cannot move
    the thrust there.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> from trackcalc.analysis.sensitivity import one_at_a_time
    >>> oat = one_at_a_time(trackcalc.default_case(), "uniform", 0.2, names="K, c_a, delta")
    >>> fig, ax, artists = plot_tornado(oat)
    >>> artists["keys"]
    ['soil.delta', 'soil.c_a', 'soil.K']
    >>> plt.close(fig)
    """
    table = getattr(oat, "table", oat)
    result = getattr(oat, "result", "drawbar_pull_N")
    model = getattr(oat, "model", "")
    slip, rows = _one_slip(table, slip, "the one-at-a-time study")
    label, unit, scale = _result_text(result)
    n = len(rows)
    if ax is None:
        _, ax = plt.subplots(figsize=(9.0, 1.2 + 0.55 * n), layout="constrained")
    base = float(rows["base_result"].iloc[0]) / scale
    y = np.arange(n)[::-1]  # the largest swing on top
    low = rows["low_result"].to_numpy() / scale - base
    high = rows["high_result"].to_numpy() / scale - base
    names = []
    for r in rows.itertuples():  # a step at an open edge is shown as the edge itself
        p = parameter(*r.name.split("."))
        lo = (_value_text(p.lo, r.scale, r.unit) + "*") if r.low_edge else \
            _value_text(r.low_value, r.scale, r.unit)
        hi = (_value_text(p.hi, r.scale, r.unit) + "*") if r.high_edge else \
            _value_text(r.high_value, r.scale, r.unit)
        names.append(f"{r.label}\n{lo} | {hi}")
    sources = rows["source"] if "source" in rows else ["case sd"]
    step, minus, plus = (step_text(sources, sign) for sign in ("±", "−", "+"))
    art = {
        "low": ax.barh(y, low, left=base, height=0.6, color=SENSITIVITY_COLOURS["low"],
                       label=f"key at {minus} (left value)"),
        "high": ax.barh(y, high, left=base, height=0.6, color=SENSITIVITY_COLOURS["high"],
                        label=f"key at {plus} (right value)"),
        "base": ax.axvline(base, color="0.2", lw=1.0),
        "keys": rows["name"].tolist(),
    }
    ax.set_yticks(y, names, fontsize=8)
    span = float(np.nanmax(np.abs(np.concatenate([low, high])))) if n else 0.0
    span = span or max(abs(base) * 1e-3, 1e-12)
    ax.set_xlim(base - 1.35 * span, base + 1.35 * span)
    ax.set_ylim(-0.7, n - 0.3)
    where = f"{model} model, " if model else ""
    ax.set(xlabel=f"{label} [{unit}]",
           title=f"{label.split(' $')[0]} at slip {100 * slip:.3g} %: one key at a time, {step}"
                 f"\n({where}{base:.4g} {unit} at the case's values)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    marks = []
    if rows["low_edge"].any() or rows["high_edge"].any():
        marks.append("* stopped at the valid range's edge")
    if "drive_limited" in rows and rows["drive_limited"].any():
        marks.append("the drive limits the thrust at this slip: the soil's keys cannot move it")
    if marks:
        ax.annotate("\n".join(marks), (0.0, 0.0), xycoords="axes fraction",
                    xytext=(4, 4), textcoords="offset points", fontsize=7.5)
    return ax.figure, ax, art


def plot_sobol(indices, ax=None, slip=None):
    """Sobol indices as bars, first order and total per key, with their intervals as whiskers.

    Parameters
    ----------
    indices : SobolIndices
        :func:`trackcalc.analysis.sensitivity.sobol_indices` [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    slip : float, optional
        which slip, if the indices are of several [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes; x the index [-], one row per key, the largest total on top
    artists : dict
        ``"S1"``, ``"ST"``: the BarContainers; ``"S1_whiskers"``,
        ``"ST_whiskers"``: the ErrorbarContainers of the intervals;
        ``"keys"``: the keys, top row first [-]

    Raises
    ------
    InputError
        for indices of several slips without ``slip``, or a slip they lack.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> from trackcalc.analysis.sensitivity import sobol_indices
    >>> s = sobol_indices(trackcalc.default_case(), "uniform", 0.2, names="K, c_a", n=64)
    >>> fig, ax, artists = plot_sobol(s)
    >>> artists["keys"]
    ['soil.c_a', 'soil.K']
    >>> plt.close(fig)
    """
    slip, rows = _one_slip(indices.table, slip, "the Sobol indices")
    label, _, _ = _result_text(indices.result)
    n = len(rows)
    if ax is None:
        _, ax = plt.subplots(figsize=(9.0, 1.4 + 0.55 * n), layout="constrained")
    y = np.arange(n)[::-1].astype(float)
    h = 0.38
    art = {"keys": rows["name"].tolist()}
    pct = f"{100 * indices.confidence:g} %"
    for key, dy, text in (("ST", h / 2, "total $S_T$"), ("S1", -h / 2, "first order $S_1$")):
        est = rows[key].to_numpy()
        err = np.clip(np.vstack([est - rows[f"{key}_lo"].to_numpy(),
                                 rows[f"{key}_hi"].to_numpy() - est]), 0.0, None)
        art[key] = ax.barh(y + dy, est, height=h, color=SENSITIVITY_COLOURS[key],
                           label=text)
        art[f"{key}_whiskers"] = ax.errorbar(est, y + dy, xerr=err, fmt="none", ecolor="0.15",
                                             elinewidth=1.0, capsize=3)
    ax.set_yticks(y, rows["label"].tolist(), fontsize=8)
    ax.axvline(0.0, color="0.2", lw=0.8)
    hi = max(1.0, float(np.nanmax(rows[["S1_hi", "ST_hi"]].to_numpy())) + 0.02)
    lo = min(0.0, float(np.nanmin(rows[["S1_lo", "ST_lo"]].to_numpy())) - 0.02)
    ax.set_xlim(lo, hi)
    ax.set_ylim(-0.7, n - 0.3)
    caveat = "\nindependent marginals: the case's correlations are ignored" \
        if indices.correlated else ""
    if (rows["source"] != "case sd").any():
        ten = f"{100 * DEFAULT_STEP:g} %"
        which = "each key's" if (rows["source"] != "case sd").all() else \
            "without the case's sd, a key's"
        caveat += f"\n{which} sd = {ten} of its value / {INTERVAL_Z:g} (±{ten} as a 95 % interval)"
    ax.set(xlabel="share of the variance [-]",
           title=f"{label.split(' $')[0]} at slip {100 * slip:.3g} %: Sobol indices, "
                 f"{pct} intervals\n({indices.model} model, {indices.n} × "
                 f"{len(indices.names) + 2} evaluations)" + caveat)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return ax.figure, ax, art
