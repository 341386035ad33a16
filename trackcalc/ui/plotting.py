"""Plots of a slip sweep, of the stresses along the track and of its shape (user layer).

Not imported by ``import trackcalc``: ``from trackcalc.ui import plotting``
loads matplotlib.  Every function draws on the axes it is given (or on a new
figure) and returns the artists it made, keyed so that a caller, such as
:class:`trackcalc.ui.widgets.ModelExplorer`, can update them in place with
``set_ydata``/``set_data`` instead of redrawing.  Values are plotted in
display units (kN, kPa, mm, %); the data stay in SI.

The kinds of plot:

* the performance against slip (:func:`plot_performance`, the curves of
  sections 4.5–4.8);
* the contact pressure and shear stress along the track at one slip
  (:func:`plot_pressure_distribution`, :func:`plot_shear_distribution`,
  Figure 4.2 for the idealised models), from the nodes of
  :func:`trackcalc.models.contact_profile`;
* the deformed track over the soil, to scale (:func:`plot_track_shape`,
  Figures 4.3 and 4.4), with a second, vertically exaggerated view of the
  contact and :func:`update_track_shape` to move it in place;
* measured traction records against the models (:func:`plot_traction_comparison`,
  :func:`plot_traction_residuals`) and a calibration's before and after
  (:func:`plot_calibration`), from :mod:`trackcalc.analysis`;
* which input moves a result most: a tornado chart of one-at-a-time swings
  (:func:`plot_tornado`) and the Sobol indices with their intervals
  (:func:`plot_sobol`), from :mod:`trackcalc.analysis.sensitivity`.

(The bevameter records and their fits have plots of their own, too.)
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Polygon

from ..analysis.sensitivity import result_unit
from ..core.errors import InputError
from ..core.parameters import parameter
from ..core.styles import MODEL_COLOURS, MODEL_DASHES
from ..equations.geometry import entry_angle
from ..equations.soil import (
    bekker_pressure,
    mohr_coulomb_shear_strength,
    rubber_friction_limit,
    shear_stress_development,
)
from ..models import contact_profile, sweep

__all__ = [
    "MODEL_COLOURS",
    "model_colour",
    "PERFORMANCE_QUANTITIES",
    "performance_data",
    "plot_performance",
    "CONTACT_QUANTITIES",
    "contact_line_data",
    "pressure_line_data",
    "shear_line_data",
    "plot_contact_distribution",
    "plot_pressure_distribution",
    "plot_shear_distribution",
    "contact_title",
    "contact_xlabel",
    "pressure_title",
    "set_pressure_limits",
    "held_range",
    "follow_lines",
    "FastRedraw",
    "SHAPE_VIEWS",
    "TrackShapeArtists",
    "track_shape_data",
    "draw_track_shape",
    "plot_track_shape",
    "update_track_shape",
    "shape_view_height",
    "SHEAR_SURFACE_TITLES",
    "plot_sinkage_fit",
    "plot_shear_fits",
    "plot_coulomb_lines",
    "SCATTER_LIMIT",
    "TRACTION_QUANTITIES",
    "model_linestyle",
    "binned_medians",
    "plot_traction_comparison",
    "plot_traction_residuals",
    "plot_calibration",
    "SENSITIVITY_COLOURS",
    "plot_tornado",
    "plot_sobol",
]

# MODEL_COLOURS: one colour per model, the same on every plot of every notebook and in
# the workbook's charts (trackcalc.core.styles holds the table for both).

#: The four panels of :func:`plot_performance`, in order: sweep column ->
#: (axis label, display unit, factor from SI to the display unit).
PERFORMANCE_QUANTITIES = {
    "tractive_effort_N": ("Tractive effort $F_t$", "kN", 1e-3),
    "motion_resistance_N": ("Motion resistance $R_e + R_i$", "kN", 1e-3),
    "drawbar_pull_N": ("Drawbar pull $F_h$", "kN", 1e-3),
    "tractive_efficiency": (r"Tractive efficiency $\eta$", "%", 1e2),
}

#: The stresses along the track of :func:`contact_line_data`: key ->
#: (axis label, display unit, word used in titles).
CONTACT_QUANTITIES = {
    "pressure": ("Contact pressure $p$", "kPa", "Contact pressure"),
    "shear_stress": (r"Shear stress $\tau$", "kPa", "Shear stress"),
}

_SLIP_LABEL = "Slip $i$ [%]"
_FLAT_MODELS = ("uniform", "trapezoidal")
_WHEELED_MODELS = ("rigid", "flexible")


def _model_names(models) -> list[str]:
    return [models] if isinstance(models, str) else list(models)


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


def _legend_title(models) -> str:
    return "pressure model" if set(models) <= set(_FLAT_MODELS) else "model"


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


def plot_performance(df, axes=None):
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

    Raises
    ------
    ValueError
        if ``axes`` does not hold four axes.

    Notes
    -----
    Each model keeps its colour of :data:`MODEL_COLOURS`; any other label in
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
    colours = _colours(models)
    lines = {}
    for ax, (quantity, (label, unit, _)) in zip(axes.flat, PERFORMANCE_QUANTITIES.items(),
                                                 strict=True):
        for model in models:
            x, y = performance_data(df, model, quantity)
            (lines[model, quantity],) = ax.plot(x, y, color=colours[model], label=model)
        ax.set_ylabel(f"{label} [{unit}]")
        ax.grid(True, alpha=0.3)
    for top, bottom in zip(axes[0], axes[1], strict=True):
        bottom.set_xlabel(_SLIP_LABEL)
        if top.get_shared_x_axes().joined(top, bottom):  # label the bottom row only
            top.tick_params(labelbottom=False)
        else:
            top.set_xlabel(_SLIP_LABEL)
    axes.flat[0].legend(title=_legend_title(models))
    return fig, axes, lines


def _colours(models) -> dict:
    """Colours of a list of model labels: the model's own, else the colours no model has."""
    taken = set(MODEL_COLOURS.values())
    spare = (f"C{k}" for k in range(100) if f"C{k}" not in taken)
    return {m: MODEL_COLOURS[m] if m in MODEL_COLOURS else next(spare) for m in models}


# ---------------------------------------------------------------------------
# Stresses along the track
# ---------------------------------------------------------------------------

def _contact_runs(arc, weights):
    """Index ranges ``[(start, stop), ...]`` of the nodes of each stretch of contact.

    A stretch ends where the arc length jumps by more than the sum of the two
    nodes' weights (inside a stretch consecutive Gauss nodes are about half
    that apart): there the track is out of the soil.
    """
    gap = np.flatnonzero(np.diff(arc) > weights[:-1] + weights[1:])
    cuts = np.concatenate([[0], gap + 1, [arc.size]])
    return list(zip(cuts[:-1].tolist(), cuts[1:].tolist(), strict=True))


def _through(values, arc, at, i, j):
    """Straight line in arc length through nodes i, j, evaluated at arc ``at``."""
    if arc[j] == arc[i]:
        return values[i]
    return values[i] + (values[j] - values[i]) * (at - arc[i]) / (arc[j] - arc[i])


def _shear_kpa(case, pressure_kpa, displacement):
    """Shear stress [kPa] with the case's own shear law (rubber or soil, ``[track] shear``)."""
    limit = case.shear_law.strength(1e3 * np.asarray(pressure_kpa, dtype=float))
    return shear_stress_development(limit, np.maximum(displacement, 0.0), case.soil.K) / 1e3


def _flat_lines(case, prof):
    """Lines over the whole flat track, 0 to L, zero where it carries nothing."""
    L = case.track.contact_length
    ln = prof["l_m"].to_numpy(dtype=float)
    xn = prof["x_m"].to_numpy(dtype=float)
    jn = prof["shear_displacement_m"].to_numpy(dtype=float)
    pn = prof["pressure_Pa"].to_numpy(dtype=float) / 1e3
    tn = prof["shear_stress_Pa"].to_numpy(dtype=float) / 1e3
    loaded = float(prof["weight_m"].sum())  # arc length of the loaded part
    start, end = max(0.0, _through(xn, ln, 0.0, 0, 1)), _through(xn, ln, loaded, -1, -2)
    p_start = max(0.0, _through(pn, ln, 0.0, 0, 1))
    p_end = max(0.0, _through(pn, ln, loaded, -1, -2))
    t_start = float(_shear_kpa(case, p_start, _through(jn, ln, 0.0, 0, 1)))
    t_end = float(_shear_kpa(case, p_end, _through(jn, ln, loaded, -1, -2)))
    tol = 1e-9 * L
    front = p_start if start <= tol else 0.0
    rear = p_end if end >= L - tol else 0.0
    return {
        "x": np.concatenate([[0.0, start, start], xn, [end, end, max(L, end)]]),
        "pressure": np.concatenate([[front, front, p_start], pn, [p_end, rear, rear]]),
        "shear_stress": np.concatenate([[0.0, 0.0, t_start], tn, [t_end, 0.0, 0.0]]),
    }


def _wheeled_lines(case, model, prof):
    """Lines over the stretches of contact of the rigid or flexible track, zero between."""
    s, tr = case.soil, case.track
    ln = prof["l_m"].to_numpy(dtype=float)
    xn = prof["x_m"].to_numpy(dtype=float)
    zn = prof["z_m"].to_numpy(dtype=float)
    jn = prof["shear_displacement_m"].to_numpy(dtype=float)
    wn = prof["weight_m"].to_numpy(dtype=float)
    pn = prof["pressure_Pa"].to_numpy(dtype=float) / 1e3
    tn = prof["shear_stress_Pa"].to_numpy(dtype=float) / 1e3
    # the profile gives the nodes next to an end of contact at the surface, where the
    # pressure vanishes like z^n, their own pressure weights: that marks those ends
    wp = prof["pressure_weight_m"].to_numpy(dtype=float)
    at_surface = np.abs(wp - wn) > 1e-12 * np.abs(wn)
    xs, ps, ts = [], [], []
    previous_end = 0.0
    for k, (a, b) in enumerate(_contact_runs(ln, wn)):
        i0, i1 = a, min(a + 1, b - 1)
        if k == 0:
            l_start = 0.0  # the profile's arc length counts from the first contact
        else:  # the track re-enters the soil where its sinkage is zero
            dz = zn[i1] - zn[i0]
            l_start = ln[i0] - zn[i0] * (ln[i1] - ln[i0]) / dz if dz > 0 else ln[i0]
            l_start = min(max(l_start, previous_end), ln[i0])
        l_end = l_start + float(wn[a:b].sum())
        previous_end = l_end
        ends = []
        for at, i, j in ((l_start, i0, i1), (l_end, b - 1, max(b - 2, a))):
            x_e = _through(xn, ln, at, i, j)
            z_e = 0.0 if at_surface[i] else max(0.0, _through(zn, ln, at, i, j))
            p_e = float(bekker_pressure(z_e, s.k_c, s.k_phi, s.n, tr.width)) / 1e3
            t_e = float(_shear_kpa(case, p_e, _through(jn, ln, at, i, j)))
            ends.append((x_e, p_e, t_e))
        (xa, pa, ta), (xb, pb, tb) = ends
        if k == 0 and model == "rigid" and xa > 1e-12 * tr.contact_length:
            xs, ps, ts = [[0.0]], [[0.0]], [[0.0]]  # the lifted front of the plate
        xs.append(np.concatenate([[xa, xa], xn[a:b], [xb, xb]]))
        ps.append(np.concatenate([[0.0, pa], pn[a:b], [pb, 0.0]]))
        ts.append(np.concatenate([[0.0, ta], tn[a:b], [tb, 0.0]]))
    return {"x": np.concatenate(xs), "pressure": np.concatenate(ps),
            "shear_stress": np.concatenate(ts)}


def contact_line_data(case, model: str, slip: float, sinkage=None, profile=None) -> dict:
    """Contact pressure and shear stress of one model at one slip, as lines along the track.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    model : str
        a model name (see :data:`trackcalc.MODELS`) [-]
    slip : float
        one slip, in [0, 1] [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models; default the case's [-]
    profile : pandas.DataFrame, optional
        :func:`trackcalc.models.contact_profile` of the same arguments, if the
        caller has it already (saves a solve) [-]

    Returns
    -------
    dict
        ``"x"``: horizontal distance [m] — from the front of the track (flat
        models), from the front end of the plate (rigid) or from the front
        wheel centre (flexible, negative ahead of it); ``"pressure"`` and
        ``"shear_stress"`` at ``x`` [kPa]

    Raises
    ------
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Notes
    -----
    The points are the nodes of :func:`trackcalc.models.contact_profile`,
    each stretch of contact extended to its two ends (position, sinkage and
    shear displacement on a straight line in arc length through the two
    nearest nodes; the stresses at the ends from the soil laws, with zero
    sinkage where the profile marks an end at the surface, or for the flat
    models the pressure on the same straight line, exact there), and zero
    stress outside the contact.  The end of a stretch lies at its start
    plus the sum of its quadrature weights; a stretch after a gap (the
    flexible span lifted out of the soil) starts where the sinkage is zero.
    The flat models are drawn over the whole track, 0 to L, and their
    number of points depends on the case only; that of the rigid and
    flexible models may change with the state (the span lifting out).

    Examples
    --------
    >>> import trackcalc
    >>> d = contact_line_data(trackcalc.default_case(), "uniform", 0.2)
    >>> float(d["x"][-1]), round(float(d["pressure"].max()), 6)
    (1.5, 20.0)
    """
    if profile is None:
        profile = contact_profile(case, model, slip, sinkage=sinkage)
    if model in _WHEELED_MODELS:
        return _wheeled_lines(case, model, profile)
    return _flat_lines(case, profile)


def pressure_line_data(case, model: str, slip: float, sinkage=None):
    """The contact pressure of one model at one slip, as a line along the track.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    model : str
        a model name (see :data:`trackcalc.MODELS`) [-]
    slip : float
        one slip, in [0, 1] [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    x : ndarray
        horizontal distance, as in :func:`contact_line_data`; for the flat
        models from 0 to the contact length [m]
    pressure : ndarray
        contact pressure at ``x`` [kPa]

    Raises
    ------
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Notes
    -----
    See :func:`contact_line_data`.  For the flat models the pressure is
    zero over the unloaded part of the track: the trapezoidal model may load
    only a triangle at one end.

    Examples
    --------
    >>> import trackcalc
    >>> x, p = pressure_line_data(trackcalc.default_case(), "uniform", 0.2)
    >>> float(x[0]), float(x[-1]), round(float(p.min()), 6), round(float(p.max()), 6)
    (0.0, 1.5, 20.0, 20.0)
    """
    d = contact_line_data(case, model, slip, sinkage=sinkage)
    return d["x"], d["pressure"]


def shear_line_data(case, model: str, slip: float, sinkage=None):
    """The rubber–soil shear stress of one model at one slip, as a line along the track.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    model : str
        a model name (see :data:`trackcalc.MODELS`) [-]
    slip : float
        one slip, in [0, 1] [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    x : ndarray
        horizontal distance, as in :func:`contact_line_data` [m]
    shear_stress : ndarray
        shear stress (eqs. 4.1, 4.2) at ``x`` [kPa]

    Raises
    ------
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Examples
    --------
    >>> import trackcalc
    >>> x, tau = shear_line_data(trackcalc.default_case(), "uniform", 0.0)
    >>> float(tau.max())
    0.0
    """
    d = contact_line_data(case, model, slip, sinkage=sinkage)
    return d["x"], d["shear_stress"]


def contact_xlabel(models) -> str:
    """Label of the distance axis of a stress plot for the given models.

    Parameters
    ----------
    models : str or sequence of str
        the models plotted [-]

    Returns
    -------
    str
        the label, naming where x is measured from [-]
    """
    models = _model_names(models)
    if "flexible" in models:
        if set(models) == {"flexible"}:
            return "Distance behind the front wheel centre $x$ [m]"
        return "Distance $x$ [m] behind the front of the contact (flexible: front wheel centre)"
    if "rigid" in models:
        return "Horizontal distance from the front of the contact $x$ [m]"
    return "Distance from the front of the track $x$ [m]"


def plot_contact_distribution(case, models, slip, quantity="pressure", ax=None, sinkage=None):
    """Contact pressure or shear stress along the track for each model at one slip.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    models : str or sequence of str
        model names (see :data:`trackcalc.MODELS`) [-]
    slip : float
        one slip, in [0, 1] [-]
    quantity : {"pressure", "shear_stress"}
        a key of :data:`CONTACT_QUANTITIES` [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : dict
        ``{model: Line2D}``, x the distance [m], y the stress [kPa]
        (:func:`contact_line_data`) [-]

    Raises
    ------
    KeyError
        if ``quantity`` is not a key of :data:`CONTACT_QUANTITIES`.
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.
    """
    label, unit, _ = CONTACT_QUANTITIES[quantity]
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 3.5), layout="constrained")
    fig = ax.figure
    names = _model_names(models)
    colours = _colours(names)
    lines = {}
    for model in names:
        d = contact_line_data(case, model, slip, sinkage=sinkage)
        (lines[model],) = ax.plot(d["x"], d[quantity], color=colours[model], label=model)
    set_pressure_limits(ax, lines.values())
    ax.set_xlabel(contact_xlabel(names))
    ax.set_ylabel(f"{label} [{unit}]")
    ax.set_title(contact_title(quantity, slip))
    ax.grid(True, alpha=0.3)
    ax.legend(title=_legend_title(names))
    return fig, ax, lines


def plot_pressure_distribution(case, models, slip, ax=None, sinkage=None):
    """Contact pressure along the track for each model at one slip (Figure 4.2).

    Parameters
    ----------
    case : Case
        the calculation case [-]
    models : str or sequence of str
        model names (see :data:`trackcalc.MODELS`) [-]
    slip : float
        one slip, in [0, 1]; the weight transfer depends on it [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : dict
        ``{model: Line2D}``, x the distance [m], y the pressure [kPa]
        (:func:`pressure_line_data`); the x axis spans the track [-]

    Raises
    ------
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> fig, ax, lines = plot_pressure_distribution(
    ...     trackcalc.default_case(), ["uniform", "trapezoidal"], 0.2)
    >>> list(lines)
    ['uniform', 'trapezoidal']
    >>> plt.close(fig)
    """
    return plot_contact_distribution(case, models, slip, "pressure", ax=ax, sinkage=sinkage)


def plot_shear_distribution(case, models, slip, ax=None, sinkage=None):
    """Rubber–soil shear stress along the track for each model at one slip.

    Parameters and returns as :func:`plot_pressure_distribution`, the lines'
    y the shear stress of eqs. 4.1, 4.2 [kPa].

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> fig, ax, lines = plot_shear_distribution(trackcalc.default_case(), "flexible", 0.2)
    >>> ax.get_ylabel()
    'Shear stress $\\\\tau$ [kPa]'
    >>> plt.close(fig)
    """
    return plot_contact_distribution(case, models, slip, "shear_stress", ax=ax, sinkage=sinkage)


def contact_title(quantity: str, slip: float) -> str:
    """Title of a stress plot at one slip.

    Parameters
    ----------
    quantity : str
        a key of :data:`CONTACT_QUANTITIES` [-]
    slip : float
        slip, as a fraction [-]

    Returns
    -------
    str
        e.g. ``"Shear stress at 20.0 % slip"`` [-]
    """
    return f"{CONTACT_QUANTITIES[quantity][2]} at {100.0 * float(slip):.1f} % slip"


def pressure_title(slip: float) -> str:
    """Title of the pressure plot at one slip.

    Parameters
    ----------
    slip : float
        slip, as a fraction [-]

    Returns
    -------
    str
        e.g. ``"Contact pressure at 20.0 % slip"`` [-]
    """
    return contact_title("pressure", slip)


def set_pressure_limits(ax, lines, hold=False) -> None:
    """Set the limits of a stress plot: the whole contact, stress from 0.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        the pressure or shear-stress axes [-]
    lines : iterable of Line2D
        the lines of :func:`contact_line_data`: x in m, y in kPa [-]
    hold : bool, optional
        keep the present limits while they still show the lines well
        (:func:`held_range`), so that a small change redraws no axis [-]
    """
    lines = list(lines)
    left = min((float(np.min(line.get_xdata())) for line in lines), default=0.0)
    right = max((float(np.max(line.get_xdata())) for line in lines), default=1.0)
    top = max((float(np.max(line.get_ydata())) for line in lines), default=1.0)
    x = (min(0.0, left), right if right > min(0.0, left) else min(0.0, left) + 1.0)
    y = (0.0, 1.08 * top if top > 0 else 1.0)
    if hold:
        x = held_range(ax.get_xlim(), x, (left, right), fill=0.9)
        y = held_range(ax.get_ylim(), y, (0.0, top), fill=0.7)
    if tuple(ax.get_xlim()) != tuple(x):
        ax.set_xlim(*x)
    if tuple(ax.get_ylim()) != tuple(y):
        ax.set_ylim(*y)


def held_range(shown, wanted, data, fill=0.7) -> tuple:
    """The range to show on an axis: the present one while it still suits the data.

    Parameters
    ----------
    shown : (float, float)
        the range shown now [data unit]
    wanted : (float, float)
        the range the data alone would get (with its margins) [data unit]
    data : (float, float)
        the smallest and largest value to show [data unit]
    fill : float, optional
        keep ``shown`` only while ``wanted`` spans at least this fraction of
        it, so that shrunken data are not left in a corner [-]

    Returns
    -------
    tuple of float
        ``shown`` if it holds ``data`` (to round-off) and ``wanted`` fills
        ``fill`` of it, else ``wanted``

    Examples
    --------
    >>> held_range((0.0, 10.0), (0.0, 9.5), (0.0, 9.0))  # a small change: keep
    (0.0, 10.0)
    >>> held_range((0.0, 10.0), (0.0, 12.0), (0.0, 11.0))  # out of the range: follow
    (0.0, 12.0)
    >>> held_range((0.0, 10.0), (0.0, 3.0), (0.0, 2.8))  # much smaller: follow
    (0.0, 3.0)
    """
    s0, s1 = (float(v) for v in shown)
    w0, w1 = (float(v) for v in wanted)
    d0, d1 = (float(v) for v in data)
    tol = 1e-9 * (s1 - s0)  # round-off of data on an edge (a contact starting at -2e-19 m)
    if s0 - tol <= d0 and d1 <= s1 + tol and (w1 - w0) >= fill * (s1 - s0):
        return (s0, s1)
    return (w0, w1)


def follow_lines(ax, lines, fill=0.7) -> bool:
    """Fit the y range of an axes to its lines, keeping it while it still suits them.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : iterable of Line2D
        the lines to show [-]
    fill : float, optional
        as :func:`held_range` [-]

    Returns
    -------
    bool
        whether the limits changed [-]

    Notes
    -----
    The wanted range is the data's with the axes' y margin (as autoscaling
    would give); it replaces the present range only when the data leave it
    or fill less than ``fill`` of it, so that small changes leave the ticks
    where they are and a redraw can blit the lines alone.
    """
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in lines]
    ys = [y[np.isfinite(y)] for y in ys]
    ys = [y for y in ys if y.size]
    if not ys:
        return False
    d0 = min(float(y.min()) for y in ys)
    d1 = max(float(y.max()) for y in ys)
    pad = ax.margins()[1] * (d1 - d0)
    if pad <= 1e-12 * max(abs(d0), abs(d1), 1e-300):  # a flat line: a range around it
        pad = 0.05 * abs(d0) if d0 != 0.0 else 1.0
    w0, w1 = d0 - pad, d1 + pad
    new = held_range(ax.get_ylim(), (w0, w1), (d0, d1), fill)
    if new == tuple(ax.get_ylim()):
        return False
    ax.set_ylim(*new)
    return True


class FastRedraw:
    """Redraw a figure whose moving artists changed, rendering as little as it can.

    The moving artists are marked animated.  Every full draw of the canvas
    (the first, a resize, a browser's request) renders everything else
    once — axes, ticks, labels, legends: the background —, keeps a copy of
    it and draws the moving artists on top.  After a change, :meth:`redraw`
    restores that copy and draws only the moving artists (blitting) while
    the background is still right: the same size, limits, labels and
    titles on every axes; otherwise it draws the whole figure once.  A
    ``savefig`` draws everything as usual.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        the figure, on an Agg-based canvas (Agg, ipympl) [-]
    artists : iterable of matplotlib.artist.Artist
        the artists that move [-]

    Attributes
    ----------
    counts : dict
        how many redraws were ``"blit"`` and how many ``"full"`` [-]

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from matplotlib.backends.backend_agg import FigureCanvasAgg
    >>> fig = Figure()
    >>> canvas = FigureCanvasAgg(fig)
    >>> ax = fig.add_subplot()
    >>> (line,) = ax.plot([0, 1], [0, 1])
    >>> fast = FastRedraw(fig, [line])
    >>> fast.redraw(), fast.redraw()
    ('full', 'blit')
    >>> line.set_ydata([0, 0.9]); fast.redraw()
    'blit'
    >>> _ = ax.set_ylim(0, 2); fast.redraw()
    'full'
    """

    def __init__(self, figure, artists=()):
        self.figure = figure
        self.artists = []
        self.counts = {"blit": 0, "full": 0}
        self._background = None
        self._key = None
        self.add(*artists)
        self._cid = figure.canvas.mpl_connect("draw_event", self._on_draw)

    def add(self, *artists) -> None:
        """Mark more artists as moving."""
        for artist in artists:
            artist.set_animated(True)
            self.artists.append(artist)

    def background_key(self) -> tuple:
        """What the background shows: figure size, and per axes its box, limits and labels."""
        fig = self.figure
        key = [tuple(fig.get_size_inches()), float(fig.dpi)]
        for ax in fig.axes:
            titles = tuple(ax.get_title(loc) for loc in ("left", "right"))
            if not ax.title.get_animated():
                titles += (ax.get_title(),)
            key.append((tuple(ax.get_position().bounds), tuple(ax.get_xlim()),
                        tuple(ax.get_ylim()), ax.get_xlabel(), ax.get_ylabel(), titles,
                        ax.get_visible()))
        return tuple(key)

    def redraw(self) -> str:
        """Show the moved artists: ``"blit"`` if only they were drawn, else ``"full"``."""
        canvas = self.figure.canvas
        if self._background is None or self.background_key() != self._key:
            canvas.draw()  # calls _on_draw, which draws the moving artists
            return "full"
        canvas.restore_region(self._background)
        self._draw_artists()
        canvas.blit(self.figure.bbox)
        self.counts["blit"] += 1
        return "blit"

    def forget(self) -> None:
        """Drop the kept background: the next redraw draws everything."""
        self._background = None

    def _draw_artists(self) -> None:
        for artist in sorted(self.artists, key=lambda a: a.get_zorder()):
            if artist.get_visible() and artist.figure is not None:
                self.figure.draw_artist(artist)

    def _on_draw(self, event) -> None:
        canvas = self.figure.canvas
        if canvas.is_saving() or (event is not None and event.canvas is not canvas):
            return  # savefig draws the animated artists itself
        self._background = canvas.copy_from_bbox(self.figure.bbox)
        self._draw_artists()
        self._key = self.background_key()
        self.counts["full"] += 1


# ---------------------------------------------------------------------------
# The deformed track over the soil (Figures 4.3, 4.4)
# ---------------------------------------------------------------------------

#: Views of :func:`plot_track_shape`: at true scale (heights in m, equal
#: aspect), and the contact with heights in mm at a stated vertical exaggeration.
SHAPE_VIEWS = ("true", "exaggerated")

_SOIL_FILL = "#e6d6b3"
_SOIL_LINE = "#8a6d3b"


class TrackShapeArtists(dict):
    """The artists of :func:`draw_track_shape`, keyed ``(view, name)``.

    Names: ``"track"`` (the whole track path), ``"contact"`` (the profile
    nodes in the soil, broken where the track is out of it), ``"soil"`` (the
    deformed soil surface, ending in the rut), ``"soil_fill"`` (a
    :class:`~matplotlib.patches.Polygon`), ``"undisturbed"`` (the soil
    surface ahead of the track); for the flexible track ``"front_wheel"``,
    ``"rear_wheel"`` (:class:`~matplotlib.patches.Circle` in the true view,
    lines in the exaggerated one) and ``"hubs"``; in the exaggerated view
    ``"points"`` and one annotation per point of Figure 4.4 (``"A"``, ``"C"``,
    ``"F"``, ``"H"``) and ``"rut_label"``.  Attributes: ``views`` (the views
    drawn, in order), ``axes`` (``{view: Axes}``), ``exaggeration`` (the
    fixed vertical exaggeration of the exaggerated view, or None to choose
    one at each update), ``shown_exaggeration`` (the factor in use) and
    ``requested`` (``{view: (x0, x1, y0, y1)}``, the limits last set).
    """

    def __init__(self, views, axes, exaggeration=None):
        super().__init__()
        self.views = tuple(views)
        self.axes = dict(zip(self.views, axes, strict=True))
        self.exaggeration = exaggeration
        self.shown_exaggeration = None
        self.requested = {}  # view: the limits last set, (x0, x1, y0, y1)


def track_shape_data(case, slip: float, model: str = "flexible", sinkage=None, profile=None,
                     state=None) -> dict:
    """Geometry of the deformed track over the soil at one slip, for drawing.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    slip : float
        one slip, in [0, 1] [-]
    model : {"flexible", "rigid"}
        the track model [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode; default the case's ``[track] sinkage`` [-]
    profile : pandas.DataFrame, optional
        :func:`trackcalc.models.contact_profile` of the same arguments, if the
        caller has it (saves a solve) [-]
    state : mapping, optional
        the row of :func:`trackcalc.sweep` of the same arguments (sinkages,
        tilt, angles), if the caller has it [-]

    Returns
    -------
    dict
        ``model``, ``slip``, ``sinkage`` (the mode), ``state`` (the sweep
        row); ``(x, y)`` pairs of arrays in m, x horizontal (from the front
        wheel centre, or from the front end of the rigid plate), y the height
        above the undisturbed surface (negative in the soil): ``track`` (the
        flexible track's whole closed path round both wheels, or the rigid
        plate), ``contact`` (the profile nodes, NaN between stretches of
        contact), ``soil`` (the deformed surface: undisturbed ahead of the
        track, the track where it is below the surface, the undisturbed
        surface where the span is lifted out of it — the model's soil has no
        memory there — and the rut at the exit sinkage behind),
        ``undisturbed``; ``wheels`` (``{"front": (x, y), "rear": (x, y)}``
        centres, flexible only), ``radius`` [m], ``points`` (``{"A", "C",
        "F", "H"}``: entry, front exit, rear entry and exit of contact, as
        in Figure 4.4; flexible only), ``xlim`` [m], ``depth`` (the deepest
        sinkage of track and rut) [m] and ``lift`` (the highest point of the
        underside of the track between its entry and exit) [m]

    Raises
    ------
    InputError
        if ``model`` is not the rigid or the flexible track.
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Notes
    -----
    The flexible track is drawn from the solved sinkages, tilt and wheel
    angles (eqs. 4.13, 4.17, 4.18, 4.21) of :func:`trackcalc.sweep`: wheel
    centres at the wheel radius above their bottoms, the track round the
    front wheel from its top to C, along the arc C–F tangent to both wheels
    (whose chord is parallel to the line of centres, section 3.13 of
    ``docs/model.md``), round the rear wheel to its top and straight back.
    The nodes of the contact profile lie on this path (a test checks it).

    Examples
    --------
    >>> import trackcalc
    >>> d = track_shape_data(trackcalc.default_case(), 0.2)
    >>> sorted(d["points"])
    ['A', 'C', 'F', 'H']
    >>> round(float(d["points"]["A"][1]), 12)  # the entry point is on the surface
    0.0
    """
    if model not in _WHEELED_MODELS:
        raise InputError(f"model = {model!r}: the track shape is drawn for the rigid and "
                         "flexible models only")
    mode = sinkage or case.track.sinkage
    if state is None:
        state = sweep(case, model, [slip], sinkage=sinkage).iloc[0]
    if profile is None:
        profile = contact_profile(case, model, slip, sinkage=sinkage)
    tr = case.track
    zf, zr = float(state["front_sinkage_m"]), float(state["rear_sinkage_m"])
    beta = np.radians(float(state["tilt_deg"]))
    out = {"model": model, "slip": float(slip), "sinkage": mode, "state": state,
           "wheels": {}, "points": {}}
    if model == "flexible":
        r, lw = tr.wheel_radius, tr.wheel_spacing
        a1f, a2f, a1r, a2r = (np.radians(float(state[f"{k}_deg"])) for k in (
            "entry_angle_front", "exit_angle_front", "entry_angle_rear", "exit_angle_rear"))
        front = (0.0, r - zf)
        rear = (lw * np.cos(beta), r - zr)

        def rim(centre, psi):  # psi: wheel angle from the bottom, positive rearwards
            psi = np.asarray(psi, dtype=float)
            return centre[0] + r * np.sin(psi), centre[1] - r * np.cos(psi)

        C, F = rim(front, a2f), rim(rear, -a1r)
        half = 0.5 * (a2f + a1r)  # half the turn of the span's slope, C to F
        t = np.linspace(0.0, 1.0, 121)
        chord = np.hypot(F[0] - C[0], F[1] - C[1]) * t * np.sinc(half * t / np.pi) / np.sinc(
            half / np.pi)
        slope = -a2f + half * t  # direction of the chord from C, slope convention
        span = (C[0] + chord * np.cos(slope), C[1] - chord * np.sin(slope))
        # the rear wheel leaves the contact at its exit angle or, if it is the
        # shallower, where its rim meets the surface (eq. 4.13 at the rear sinkage)
        psi_h = min(a2r, float(np.radians(entry_angle(max(zr, 0.0), r))))
        around_front = rim(front, np.linspace(-np.pi - beta, a2f, 241))
        around_rear = rim(rear, np.linspace(-a1r, np.pi - beta, 241))
        out["track"] = tuple(np.concatenate([f[:], s[1:-1], b[:], f[:1]]) for f, s, b in zip(
            around_front, span, around_rear, strict=True))
        under_front = rim(front, np.linspace(-a1f, a2f, 121))
        under_rear = rim(rear, np.linspace(-a1r, psi_h, 121))
        under = tuple(np.concatenate([f, s[1:-1], b]) for f, s, b in zip(
            under_front, span, under_rear, strict=True))
        out["wheels"] = {"front": front, "rear": rear}
        out["radius"] = r
        out["points"] = {"A": rim(front, -a1f), "C": C, "F": F, "H": rim(rear, psi_h)}
        xlim = (-1.35 * r, rear[0] + 1.35 * r)
    else:
        L = tr.contact_length
        u = np.linspace(0.0, L, 201)
        under = (u * np.cos(beta), -zf - u * np.sin(beta))
        out["track"] = under
        out["radius"] = None
        xlim = (-0.12 * L, 1.12 * L)
    exit_depth = -float(under[1][-1])
    xs = np.concatenate([[xlim[0], under[0][0]], under[0], [xlim[1]]])
    ys = np.concatenate([[0.0, 0.0], np.minimum(under[1], 0.0), [-exit_depth]])
    out["soil"] = (xs, ys)
    out["undisturbed"] = (np.array(xlim), np.zeros(2))
    # the profile nodes, a NaN between stretches of contact
    xn = profile["x_m"].to_numpy(dtype=float)
    yn = -profile["z_m"].to_numpy(dtype=float)
    runs = _contact_runs(profile["l_m"].to_numpy(dtype=float),
                         profile["weight_m"].to_numpy(dtype=float))
    cut = [b for _, b in runs[:-1]]
    out["contact"] = (np.insert(xn, cut, np.nan), np.insert(yn, cut, np.nan))
    out["xlim"] = xlim
    out["depth"] = float(max(np.max(-under[1]), exit_depth, 0.0))
    out["lift"] = float(max(np.max(under[1]), 0.0))
    return out


def _holds(held, wanted, data) -> bool:
    """Whether the limits ``held`` (x0, x1, y0, y1) still suit ``wanted`` and the data's heights."""
    if held is None:
        return False
    hx0, hx1, hy0, hy1 = held
    x0, x1, y0, y1 = wanted
    tol = 0.01 * (hx1 - hx0)
    return (abs(x0 - hx0) <= tol and abs(x1 - hx1) <= tol
            and held_range((hy0, hy1), (y0, y1), data) == (hy0, hy1))


def _nice_at_most(value: float) -> float:
    """The largest of 1, 2, 5 times a power of ten not above ``value`` (at least 1)."""
    if not np.isfinite(value) or value <= 1.0:
        return 1.0
    e = 10.0 ** np.floor(np.log10(value))
    return float(max(m * e for m in (1.0, 2.0, 5.0) if m * e <= value))


def _aspect_limits(ax, x0, x1, y0, y1, aspect) -> None:
    """Fix x to [x0, x1] and show at least [y0, y1] at a fixed data aspect.

    An axes that shares its x axis keeps its box: matplotlib widens the y
    range about its centre to fill it (``adjustable="datalim"``); y stays
    autoscaled, on data limits set here, so that it does not warn about
    ignoring fixed limits.  An axes on its own keeps both ranges and shrinks
    its box instead (``adjustable="box"``).
    """
    ax.set_xlim(x0, x1)
    if len(ax.get_shared_x_axes().get_siblings(ax)) > 1:
        ax.set_aspect(aspect, adjustable="datalim")
        ax.dataLim.set_points(np.array([[x0, y0], [x1, y1]], dtype=float))
        ax.set_ymargin(0.0)
        ax.set_ylim(y0, y1, auto=True)
    else:
        ax.set_aspect(aspect, adjustable="box")
        ax.set_ylim(y0, y1)


def _box_ratio(ax) -> float:
    """Height over width of the axes box, in inches."""
    pos = ax.get_position()
    w, h = ax.figure.get_size_inches()
    return (pos.height * h) / max(pos.width * w, 1e-9)


def draw_track_shape(data: dict, axes, views=SHAPE_VIEWS, exaggeration=None):
    """Draw :func:`track_shape_data` on given axes, one per view.

    Parameters
    ----------
    data : dict
        result of :func:`track_shape_data` [-]
    axes : Axes or sequence of Axes
        one per view [-]
    views : sequence of str, optional
        names from :data:`SHAPE_VIEWS`, in the order of ``axes`` [-]
    exaggeration : float, optional
        vertical exaggeration of the ``"exaggerated"`` view; default the
        largest of 1, 2, 5 x 10^k that shows the contact [-]

    Returns
    -------
    TrackShapeArtists
        the artists, keyed ``(view, name)`` [-]

    Raises
    ------
    ValueError
        if a view is unknown or the number of axes differs from the views.
    """
    axes = [axes] if isinstance(axes, Axes) else list(axes)
    views = tuple(views)
    unknown = [v for v in views if v not in SHAPE_VIEWS]
    if unknown:
        raise ValueError(f"unknown view {unknown[0]!r}; views: {', '.join(SHAPE_VIEWS)}")
    if len(axes) != len(views):
        raise ValueError(f"got {len(axes)} Axes for {len(views)} views {views}")
    artists = TrackShapeArtists(views, axes, exaggeration)
    model = data["model"]
    colour = model_colour(model)
    for view, ax in zip(views, axes, strict=True):
        true = view == "true"
        art = {}
        art["soil_fill"] = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True,
                                                facecolor=_SOIL_FILL, edgecolor="none",
                                                zorder=0, label="soil"))
        (art["undisturbed"],) = ax.plot([], [], ls="--", lw=0.8, color="0.35", zorder=1,
                                        label="undisturbed surface")
        (art["soil"],) = ax.plot([], [], lw=1.2, color=_SOIL_LINE, zorder=1,
                                 label="soil surface and rut")
        if data["wheels"]:
            r = data["radius"]
            for name in ("front_wheel", "rear_wheel"):
                if true:
                    art[name] = ax.add_patch(Circle((0.0, 0.0), r, facecolor="0.9",
                                                    edgecolor="0.4", lw=1.0, zorder=2))
                else:
                    (art[name],) = ax.plot([], [], lw=0.8, color="0.6", zorder=2)
            (art["hubs"],) = ax.plot([], [], "+", ms=8, color="0.4", zorder=2)
        (art["track"],) = ax.plot([], [], lw=1.8 if true else 1.2, color="k", zorder=3,
                                  label="track" if model == "flexible" else "rigid contact")
        style = dict(lw=3.0) if true else dict(lw=1.5, marker=".", ms=3)
        (art["contact"],) = ax.plot([], [], color=colour, zorder=4,
                                    label="in the soil (profile nodes)", **style)
        if not true:
            (art["points"],) = ax.plot([], [], "o", ms=4, color="k", zorder=5)
            for name in data["points"]:
                art[name] = ax.annotate(name, xy=(0.0, 0.0), xytext=(0, 6),
                                        textcoords="offset points", ha="center",
                                        fontsize=9, zorder=6)
            art["rut_label"] = ax.annotate("rut", xy=(0.0, 0.0), xytext=(-4, -4),
                                           textcoords="offset points", ha="right", va="top",
                                           fontsize=9, color=_SOIL_LINE)
        if true:
            ax.set_ylabel("Height [m]")
            ax.text(0.01, 0.97, "← direction of travel", transform=ax.transAxes, va="top",
                    fontsize=9)
        ax.grid(True, alpha=0.25)
        for name, a in art.items():
            artists[view, name] = a
    for ax in axes[1:]:
        if not axes[0].get_shared_x_axes().joined(axes[0], ax):
            ax.sharex(axes[0])
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    where = "front wheel centre" if model == "flexible" else "front of the contact"
    axes[-1].set_xlabel(f"Horizontal distance behind the {where} [m]")
    legend_at = "center" if data["wheels"] and views[0] == "true" else "upper center"
    axes[0].legend(loc=legend_at, ncols=2, fontsize=8, framealpha=0.9)
    update_track_shape(artists, data)
    return artists


def update_track_shape(artists: TrackShapeArtists, data: dict, hold=False) -> None:
    """Move the artists of :func:`draw_track_shape` to a new state, in place.

    Parameters
    ----------
    artists : TrackShapeArtists
        from :func:`draw_track_shape` or :func:`plot_track_shape` [-]
    data : dict
        :func:`track_shape_data` of the same model [-]
    hold : bool, optional
        keep each view's limits (and the exaggeration) while they still
        show the new state well (:func:`held_range`; the horizontal range
        within 1 %), so that a small change redraws no axis [-]

    Notes
    -----
    Lines get ``set_data``, the wheel circles a new ``center``, the soil
    polygon new vertices; the limits follow the data, and the exaggerated
    view gets a new exaggeration (unless it was fixed), shown on its axis.
    Nothing is drawn: the caller redraws the canvas.
    """
    model = data["model"]
    x0, x1 = data["xlim"]
    depth = max(data["depth"], 1e-4)
    for view in artists.views:
        ax = artists.axes[view]
        f = 1.0 if view == "true" else 1e3  # heights in m or mm
        art = {name: a for (v, name), a in artists.items() if v == view}
        sx, sy = data["soil"]
        bottom = -10.0 * max(x1 - x0, 1.0)
        art["soil_fill"].set_xy(np.column_stack([np.concatenate([sx, [x1, x0]]),
                                                 f * np.concatenate([sy, [bottom, bottom]])]))
        art["soil"].set_data(sx, f * sy)
        art["undisturbed"].set_data(data["undisturbed"][0], f * data["undisturbed"][1])
        art["track"].set_data(data["track"][0], f * data["track"][1])
        art["contact"].set_data(data["contact"][0], f * data["contact"][1])
        if data["wheels"]:
            centres = [data["wheels"]["front"], data["wheels"]["rear"]]
            for name, c in zip(("front_wheel", "rear_wheel"), centres, strict=True):
                if view == "true":
                    art[name].center = c
                else:
                    psi = np.linspace(0.0, 2.0 * np.pi, 361)
                    r = data["radius"]
                    art[name].set_data(c[0] + r * np.sin(psi), f * (c[1] - r * np.cos(psi)))
            art["hubs"].set_data([c[0] for c in centres], [f * c[1] for c in centres])
        if view == "exaggerated":
            pts = data["points"]
            art["points"].set_data([p[0] for p in pts.values()],
                                   [f * p[1] for p in pts.values()])
            for name, p in pts.items():
                art[name].xy = (p[0], f * p[1])
            art["rut_label"].xy = (x1, f * sy[-1])
        if view == "true":
            if model == "flexible":
                r = data["radius"]
                lo, hi = -max(0.15 * r, 1.5 * depth), 2.1 * r
            else:
                lo, hi = -max(0.05 * (x1 - x0), 1.5 * depth), 0.05 * (x1 - x0)
        else:
            lo, hi = -1.45 * depth, max(0.55 * depth, 1.3 * data["lift"])
        wanted = (x0, x1, f * lo, f * hi)
        if hold and _holds(artists.requested.get(view), wanted,
                           (f * -depth, f * max(data["lift"], 0.0))):
            continue
        artists.requested[view] = wanted
        if view == "true":
            _aspect_limits(ax, x0, x1, lo, hi, 1.0)
        else:
            k = artists.exaggeration
            if k is None:
                k = _nice_at_most(1e3 * _box_ratio(ax) * (x1 - x0) / (f * (hi - lo)))
            artists.shown_exaggeration = float(k)
            _aspect_limits(ax, x0, x1, f * lo, f * hi, float(k) / f)
            ax.set_ylabel(f"Height [mm]\n(vertical scale ×{k:g})")
    first = artists.axes[artists.views[0]]
    first.set_title(f"{model.capitalize()} track at {100.0 * data['slip']:.1f} % slip, "
                    f"{data['sinkage']} sinkage"
                    + (" (true scale)" if artists.views[0] == "true" else ""))


def plot_track_shape(case, slip: float, ax=None, sinkage=None, model: str = "flexible",
                     views=SHAPE_VIEWS, exaggeration=None):
    """Draw the deformed track over the soil at one slip (Figures 4.3, 4.4).

    Parameters
    ----------
    case : Case
        the calculation case [-]
    slip : float
        one slip, in [0, 1] [-]
    ax : Axes or sequence of Axes, optional
        one axes per view; default a new figure with one panel per view,
        the views sharing the x axis [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode; default the case's [-]
    model : {"flexible", "rigid"}
        the track model [-]
    views : sequence of str, optional
        from :data:`SHAPE_VIEWS`: ``"true"`` draws the wheels, the track and
        the soil at true scale (equal aspect, heights in m); ``"exaggerated"``
        the same with heights in mm at a vertical exaggeration stated on its
        axis, with the points A, C, F, H of Figure 4.4 and the profile nodes [-]
    exaggeration : float, optional
        fixed vertical exaggeration of the exaggerated view; default chosen
        from the sinkage at each update [-]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure [-]
    axes : tuple of Axes
        the axes, one per view [-]
    artists : TrackShapeArtists
        the artists; :func:`update_track_shape` moves them in place [-]

    Raises
    ------
    InputError
        if ``model`` is not the rigid or flexible track.
    TrackcalcError
        as :func:`trackcalc.models.contact_profile`.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import trackcalc
    >>> case = trackcalc.default_case()
    >>> fig, axes, artists = plot_track_shape(case, 0.2)
    >>> artists["true", "front_wheel"].center[1] < case.track.wheel_radius
    True
    >>> update_track_shape(artists, track_shape_data(case, 0.4))
    >>> plt.close(fig)
    """
    data = track_shape_data(case, slip, model=model, sinkage=sinkage)
    views = tuple(views)
    if ax is None:
        heights = [shape_view_height(model, v) for v in views]
        fig, axes = _column_figure(heights, width=9.0)
    else:
        axes = [ax] if isinstance(ax, Axes) else list(ax)
        fig = axes[0].figure
    artists = draw_track_shape(data, axes, views, exaggeration)
    return fig, tuple(axes), artists


def shape_view_height(model: str, view: str) -> float:
    """Height to give a view of :func:`plot_track_shape` in a figure 8.5 to 9 in wide.

    Parameters
    ----------
    model : {"flexible", "rigid"}
        the track model [-]
    view : str
        a name from :data:`SHAPE_VIEWS` [-]

    Returns
    -------
    float
        the height; the true view of the flexible track fits both wheels [in]
    """
    if view == "true":
        return 3.0 if model == "flexible" else 1.3
    return 1.9


def _column_figure(heights, width=9.0, top=0.35, bottom=0.55, gap=0.3):
    """A figure with axes stacked at fixed heights [in] and fixed margins (no layout engine)."""
    total = top + bottom + sum(heights) + gap * (len(heights) - 1)
    fig = plt.figure(figsize=(width, total))
    gs = fig.add_gridspec(len(heights), 1, height_ratios=heights, left=0.1, right=0.98,
                          top=1.0 - top / total, bottom=bottom / total,
                          hspace=gap / (sum(heights) / len(heights)))
    axes = [fig.add_subplot(gs[k]) for k in range(len(heights))]
    return fig, axes


# ---------------------------------------------------------------------------
# bevameter records and their fits (sections 4.2, 4.3; notebook 01)


#: Panel title of each surface of :func:`plot_shear_fits`.
SHEAR_SURFACE_TITLES = {"rubber": "rubber plate (eqs. 4.1, 4.2)",
                        "steel": "steel grousers (eqs. 2.6, 2.11)"}


def plot_sinkage_fit(records, fit, ax=None, sinkage=None):
    """Plate pressure–sinkage records with the joint fit of eq. 2.1 and its 95 % band.

    Parameters
    ----------
    records : SinkageRecords
        the plate records (:func:`trackcalc.iotools.records.read_sinkage_csv`) [-]
    fit : SinkageFit or FitResult
        the records' fit (``records.fit()``) or its joint fit
        (:func:`trackcalc.fitting.fit_bekker`) [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    sinkage : array_like, optional
        sinkages to draw the curves at, > 0; default 100 points from 2.5 %
        to 106.25 % of the deepest record [m]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    artists : dict
        per plate label, ``{"points": Line2D, "fit": Line2D, "band":
        PolyCollection}``; x the sinkage [mm], y the pressure [kPa] [-]

    Raises
    ------
    InputError
        if ``fit`` has no joint fit (``records.fit(joint=False)``).

    Notes
    -----
    Each plate's curve is :meth:`FitResult.predict
    <trackcalc.fitting.FitResult.predict>` at its Bekker b, the band
    :meth:`FitResult.band <trackcalc.fitting.FitResult.band>`: the
    confidence band of the mean curve, not a band for single points.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.records import read_sinkage_csv
    >>> records = read_sinkage_csv(sample_records("sinkage"))
    >>> fig, ax, artists = plot_sinkage_fit(records, records.fit())
    >>> list(artists)
    ['A', 'B', 'C']
    >>> plt.close(fig)
    """
    joint = getattr(fit, "joint", fit)
    if joint is None:
        raise InputError("plot_sinkage_fit: the fit has no joint fit of k_c, k_phi, n "
                         "(fit the records with joint=True)")
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2), layout="constrained")
    z = (np.linspace(0.025, 1.0625, 100) * float(records.sinkage.max()) if sinkage is None
         else np.asarray(sinkage, dtype=float))
    artists = {}
    for plate in records.plates:
        sel = records.plate == plate
        b = float(records.width[sel][0])
        (points,) = ax.plot(1e3 * records.sinkage[sel], records.pressure[sel] / 1e3, "o",
                            ms=3.5, label=f"plate {plate}, b = {1e3 * b:.0f} mm")
        lo, hi = joint.band(z, b)
        (curve,) = ax.plot(1e3 * z, joint.predict(z, b) / 1e3, color=points.get_color())
        band = ax.fill_between(1e3 * z, lo / 1e3, hi / 1e3, color=points.get_color(),
                               alpha=0.25, lw=0)
        artists[plate] = {"points": points, "fit": curve, "band": band}
    pct = f"{100 * joint.confidence:g} %"
    ax.set(xlabel="sinkage z [mm]", ylabel="pressure p [kPa]",
           title=f"Pressure–sinkage records and the joint fit of eq. 2.1 (band: {pct})")
    ax.legend()
    return ax.figure, ax, artists


def plot_shear_fits(records, fits, axes=None, displacement=None):
    """Shear records against displacement with each record's fit of eqs. 2.6/4.2 (Figure 4.1).

    Parameters
    ----------
    records : ShearRecords or sequence of ShearRecords
        the records of each surface (:func:`trackcalc.iotools.records.read_shear_csv`) [-]
    fits : ShearFit or sequence of ShearFit
        their fits (``records.fit(surface=...)``), one per records [-]
    axes : sequence of matplotlib.axes.Axes, optional
        one panel per surface; default a new figure of side-by-side panels
        with a shared stress axis [-]
    displacement : array_like, optional
        displacements to draw the curves at; default 100 points from 0 to
        31/30 of the largest record [m]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of the axes [-]
    axes : tuple of Axes
        one per surface, titled from :data:`SHEAR_SURFACE_TITLES` [-]
    artists : dict
        per ``(surface, record label)``, ``{"points": Line2D, "fit": Line2D,
        "band": PolyCollection}``; x the displacement [mm], y the stress
        [kPa] [-]

    Raises
    ------
    InputError
        if ``records``, ``fits`` and ``axes`` differ in number.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.records import read_shear_csv
    >>> rubber = read_shear_csv(sample_records("shear-rubber"))
    >>> fig, axes, artists = plot_shear_fits(rubber, rubber.fit())
    >>> sorted(artists)[0]
    ('rubber', 'p10')
    >>> plt.close(fig)
    """
    records = list(records) if isinstance(records, (list, tuple)) else [records]
    fits = list(fits) if isinstance(fits, (list, tuple)) else [fits]
    if len(records) != len(fits):
        raise InputError(f"plot_shear_fits: {len(records)} sets of records but {len(fits)} fits")
    if axes is None:
        _, axes = plt.subplots(1, len(fits), figsize=(5.5 * len(fits), 4.0), sharey=True,
                               layout="constrained", squeeze=False)
        axes[0, 0].figure.suptitle(
            "Stress against displacement and the fit of each record (cf. Figure 4.1)")
    axes = list(np.asarray(axes, dtype=object).flat)
    if len(axes) != len(fits):
        raise InputError(f"plot_shear_fits: {len(fits)} fits need {len(fits)} axes, "
                         f"got {len(axes)}")
    j_max = max(float(r.displacement.max()) for r in records)
    j = (np.linspace(0.0, j_max * 31.0 / 30.0, 100) if displacement is None
         else np.asarray(displacement, dtype=float))
    artists = {}
    for ax, rec, fit in zip(axes, records, fits, strict=True):
        for label, rf in fit.records.items():
            sel = rec.record == label
            (points,) = ax.plot(1e3 * rec.displacement[sel], rec.shear_stress[sel] / 1e3, "o",
                                ms=3, label=f"p = {rf.normal_pressure / 1e3:.0f} kPa")
            lo, hi = rf.fit.band(j)
            (curve,) = ax.plot(1e3 * j, rf.fit.predict(j) / 1e3, color=points.get_color())
            band = ax.fill_between(1e3 * j, lo / 1e3, hi / 1e3, color=points.get_color(),
                                   alpha=0.25, lw=0)
            artists[fit.surface, label] = {"points": points, "fit": curve, "band": band}
        ax.set(xlabel="displacement j [mm]",
               title=SHEAR_SURFACE_TITLES.get(fit.surface, fit.surface))
        ax.legend(fontsize=8)
    axes[0].set_ylabel("shear stress τ [kPa]")
    return axes[0].figure, tuple(axes), artists


def plot_coulomb_lines(table, fits=(), ax=None, pressure=None):
    """Table 4.1's Coulomb lines, soil on soil (eq. 2.11) and rubber on soil (eq. 4.1), with fits.

    Parameters
    ----------
    table : dict
        :func:`trackcalc.iotools.terrain.table_4_1`: ``water_content`` [%],
        ``c`` [Pa], ``phi`` [deg], ``c_a`` [Pa], ``delta`` [deg] per row [-]
    fits : sequence of ShearFit, optional
        fitted records to add: the peaks of their records and the line
        fitted through them (solid for steel grousers, dashed for rubber) [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    pressure : array_like, optional
        normal pressures to draw the lines at; default 50 points from 0 to
        1.125 times the largest record's pressure (45 kPa without fits) [Pa]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : dict
        ``{(water content, "soil" | "rubber"): Line2D}`` for the table and
        ``{(surface, "peaks" | "line"): Line2D}`` for the fits; x the normal
        pressure [kPa], y the stress [kPa] [-]

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.terrain import table_4_1
    >>> fig, ax, lines = plot_coulomb_lines(table_4_1())
    >>> sorted(lines)[:2]
    [(10.9, 'rubber'), (10.9, 'soil')]
    >>> plt.close(fig)
    """
    fits = list(fits) if isinstance(fits, (list, tuple)) else [fits]
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2), layout="constrained")
    if pressure is None:
        p_max = max((rf.normal_pressure for f in fits for rf in f.records.values()),
                    default=40e3)
        pressure = np.linspace(0.0, 1.125 * p_max, 50)
    p = np.asarray(pressure, dtype=float)
    lines = {}
    for i, w in enumerate(np.asarray(table["water_content"], dtype=float).tolist()):
        tau_soil = mohr_coulomb_shear_strength(p, table["c"][i], table["phi"][i])
        tau_rubber = rubber_friction_limit(p, table["c_a"][i], table["delta"][i])
        (soil,) = ax.plot(p / 1e3, tau_soil / 1e3, label=f"{w:.1f} %: soil on soil (c, φ)")
        (rubber,) = ax.plot(p / 1e3, tau_rubber / 1e3, "--", color=soil.get_color(),
                            label=f"{w:.1f} %: rubber on soil (c_a, δ)")
        lines[w, "soil"], lines[w, "rubber"] = soil, rubber
    for fit in fits:
        marker, style = ("o", "--") if fit.surface == "rubber" else ("s", "-")
        pressures = np.array([rf.normal_pressure for rf in fit.records.values()])
        peaks = np.array([rf.fit["tau_max"] for rf in fit.records.values()])
        (lines[fit.surface, "peaks"],) = ax.plot(pressures / 1e3, peaks / 1e3, marker, color="k",
                                                 mfc="none",
                                                 label=f"peaks of the {fit.surface} records")
        (lines[fit.surface, "line"],) = ax.plot(p / 1e3, fit.line.predict(p) / 1e3, style,
                                                color="k", lw=0.8,
                                                label=f"line fitted to the {fit.surface} peaks")
    ax.set(xlabel="normal pressure p [kPa]", ylabel="peak stress [kPa]",
           title="Table 4.1: Coulomb lines of eqs. 2.11 (solid) and 4.1 (dashed)")
    ax.legend(fontsize=7, ncol=2)
    return ax.figure, ax, lines


# ---------------------------------------------------------------------------
# measured traction against the models, and their calibration (issue 11; notebook 05)


#: Up to this many measured points are drawn one by one; beyond, as a hexbin density [-].
SCATTER_LIMIT = 2000

#: Measured quantities of :func:`plot_traction_comparison`: name -> axis label.
TRACTION_QUANTITIES = {"drawbar_pull": "Drawbar pull $F_h$",
                       "tractive_effort": "Tractive effort $F_t$"}

#: matplotlib line style of each DrawingML dash of :data:`trackcalc.core.styles.MODEL_DASHES`.
_MPL_DASHES = {"solid": "-", "dash": "--", "lgDashDot": "-.", "sysDot": ":"}

_WEIGHT_MARKERS = ("o", "s", "^", "D", "v", "P")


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
    colour (:data:`MODEL_COLOURS`) and dash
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
    colours = _colours(comparison.models)
    art["curves"] = {}
    for model in comparison.models:
        for w, line in _draw_curves(ax, comparison.curves, model, quantity, weights,
                                    colours[model], model_linestyle(model), model).items():
            art["curves"][model, w] = line
    name = TRACTION_QUANTITIES[quantity]
    ax.set(xlabel=_SLIP_LABEL, ylabel=f"{name} [kN]",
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
    ax.set(xlabel=_SLIP_LABEL, ylabel=f"{TRACTION_QUANTITIES[quantity]}: measured − model [kN]",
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
    colours = _colours(comparison.models)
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
    colour = _colours([model])[model]
    art = {"records": _draw_records(ax_rec, points_cal, bins, scatter_limit)}
    weights = sorted(art["records"]["bins"])
    art["start"] = _draw_curves(ax_rec, start.curves, model, quantity, weights, "0.35", "--",
                                "start")
    art["calibrated"] = _draw_curves(ax_rec, calibrated.curves, model, quantity, weights,
                                     colour, "-", "calibrated")
    name = TRACTION_QUANTITIES[quantity]
    ax_rec.set(xlabel=_SLIP_LABEL, ylabel=f"{name} [kN]",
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


# ---------------------------------------------------------------------------
# Uncertainty: Monte Carlo bands and their convergence
# ---------------------------------------------------------------------------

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
    colours = _colours(bands.models)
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
    ax.set(xlabel=_SLIP_LABEL, ylabel=label,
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
    """A tornado chart: the result with each key at -1 and +1 sd, largest swing on top.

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
    A key's row label gives the values at -1 and +1 sd; a step that stopped at
    the valid range's edge is marked ``*`` (the study's notes say which).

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
    art = {
        "low": ax.barh(y, low, left=base, height=0.6, color=SENSITIVITY_COLOURS["low"],
                       label="key at −1 sd (left value)"),
        "high": ax.barh(y, high, left=base, height=0.6, color=SENSITIVITY_COLOURS["high"],
                        label="key at +1 sd (right value)"),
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
           title=f"{label.split(' $')[0]} at slip {100 * slip:.3g} %: one key at a time, ±1 sd"
                 f"\n({where}{base:.4g} {unit} at the case's values)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    if rows["low_edge"].any() or rows["high_edge"].any():
        ax.annotate("* stopped at the valid range's edge", (0.0, 0.0), xycoords="axes fraction",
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
    ax.set(xlabel="share of the variance [-]",
           title=f"{label.split(' $')[0]} at slip {100 * slip:.3g} %: Sobol indices, "
                 f"{pct} intervals\n({indices.model} model, {indices.n} × "
                 f"{len(indices.names) + 2} evaluations)" + caveat)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return ax.figure, ax, art
