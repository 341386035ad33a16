"""The stresses along the track at one slip: contact pressure and shear stress.

Figure 4.2 for the idealised models; every model's lines are drawn from
:func:`trackcalc.models.contact_solution`: the profile's nodes and the ends of
each stretch of contact, where the models give the position and the stresses.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...models import contact_ends, contact_solution
from ..canvas import held_range
from .style import WHEELED_MODELS, legend_title, model_colours

__all__ = ["CONTACT_QUANTITIES", "contact_line_data", "pressure_line_data", "shear_line_data",
           "plot_contact_distribution", "plot_pressure_distribution", "plot_shear_distribution",
           "contact_title", "contact_xlabel", "pressure_title", "set_pressure_limits"]


#: The stresses along the track of :func:`contact_line_data`: key ->
#: (axis label, display unit, word used in titles).
CONTACT_QUANTITIES = {
    "pressure": ("Contact pressure $p$", "kPa", "Contact pressure"),
    "shear_stress": (r"Shear stress $\tau$", "kPa", "Shear stress"),
}


def _model_names(models) -> list[str]:
    return [models] if isinstance(models, str) else list(models)


def _flat_lines(case, prof, ends):
    """Lines over the whole flat track, 0 to L, zero where it carries nothing."""
    L = case.track.contact_length
    xn = prof["x_m"].to_numpy(dtype=float)
    pn = prof["pressure_Pa"].to_numpy(dtype=float) / 1e3
    tn = prof["shear_stress_Pa"].to_numpy(dtype=float) / 1e3
    e = ends.iloc[0]
    start, end = float(e["start_x_m"]), float(e["end_x_m"])
    p_start, p_end = float(e["start_pressure_Pa"]) / 1e3, float(e["end_pressure_Pa"]) / 1e3
    t_start = float(e["start_shear_stress_Pa"]) / 1e3
    t_end = float(e["end_shear_stress_Pa"]) / 1e3
    tol = 1e-9 * L
    front = p_start if start <= tol else 0.0
    rear = p_end if end >= L - tol else 0.0
    return {
        "x": np.concatenate([[0.0, start, start], xn, [end, end, max(L, end)]]),
        "pressure": np.concatenate([[front, front, p_start], pn, [p_end, rear, rear]]),
        "shear_stress": np.concatenate([[0.0, 0.0, t_start], tn, [t_end, 0.0, 0.0]]),
    }


def _wheeled_lines(case, model, prof, ends):
    """Lines over the stretches of contact of the rigid or flexible track, zero between."""
    xn = prof["x_m"].to_numpy(dtype=float)
    pn = prof["pressure_Pa"].to_numpy(dtype=float) / 1e3
    tn = prof["shear_stress_Pa"].to_numpy(dtype=float) / 1e3
    first, stop = ends["first_node"].to_numpy(), ends["stop_node"].to_numpy()
    xa, xb = ends["start_x_m"].to_numpy(dtype=float), ends["end_x_m"].to_numpy(dtype=float)
    pa, pb = (ends[f"{e}_pressure_Pa"].to_numpy(dtype=float) / 1e3 for e in ("start", "end"))
    ta, tb = (ends[f"{e}_shear_stress_Pa"].to_numpy(dtype=float) / 1e3
              for e in ("start", "end"))
    xs, ps, ts = [], [], []
    if model == "rigid" and xa[0] > 1e-12 * case.track.contact_length:
        xs, ps, ts = [[0.0]], [[0.0]], [[0.0]]  # the lifted front of the plate
    for k, (a, b) in enumerate(zip(first.tolist(), stop.tolist(), strict=True)):
        xs.append(np.concatenate([[xa[k], xa[k]], xn[a:b], [xb[k], xb[k]]]))
        ps.append(np.concatenate([[0.0, pa[k]], pn[a:b], [pb[k], 0.0]]))
        ts.append(np.concatenate([[0.0, ta[k]], tn[a:b], [tb[k], 0.0]]))
    return {"x": np.concatenate(xs), "pressure": np.concatenate(ps),
            "shear_stress": np.concatenate(ts)}


def contact_line_data(case, model: str, slip: float, sinkage=None, profile=None,
                      solution=None) -> dict:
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
    solution : ContactSolution, optional
        :func:`trackcalc.models.contact_solution` of the same arguments, if
        the caller has it (its profile and ends are drawn; saves a solve) [-]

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
    each stretch of contact extended to its two ends, where the models give
    the position and the stresses (:func:`trackcalc.models.contact_ends`),
    and zero stress outside the contact.  The flat models are drawn over the
    whole track, 0 to L, and their number of points depends on the case
    only; that of the rigid and flexible models may change with the state
    (the span lifting out).

    Examples
    --------
    >>> import trackcalc
    >>> d = contact_line_data(trackcalc.default_case(), "uniform", 0.2)
    >>> float(d["x"][-1]), round(float(d["pressure"].max()), 6)
    (1.5, 20.0)
    """
    if solution is not None:
        profile, ends = solution.profile, solution.ends
    elif profile is not None:
        ends = contact_ends(case, model, profile)
    else:
        solution = contact_solution(case, model, slip, sinkage=sinkage)
        profile, ends = solution.profile, solution.ends
    if model in WHEELED_MODELS:
        return _wheeled_lines(case, model, profile, ends)
    return _flat_lines(case, profile, ends)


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


def plot_contact_distribution(case, models, slip, quantity="pressure", ax=None, sinkage=None,
                              data=None):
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
    data : dict, optional
        ``{model: contact_line_data(case, model, slip, sinkage)}`` if the
        caller has them (saves the solves) [-]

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
    colours = model_colours(names)
    lines = {}
    for model in names:
        d = (data[model] if data is not None else
             contact_line_data(case, model, slip, sinkage=sinkage))
        (lines[model],) = ax.plot(d["x"], d[quantity], color=colours[model], label=model)
    set_pressure_limits(ax, lines.values())
    ax.set_xlabel(contact_xlabel(names))
    ax.set_ylabel(f"{label} [{unit}]")
    ax.set_title(contact_title(quantity, slip))
    ax.grid(True, alpha=0.3)
    ax.legend(title=legend_title(names))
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
