"""The slip sweep and the node-by-node contact profile, over every model."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core.errors import InputError, check_range
from ..equations.contact import (
    shear_displacement,
)
from ..equations.performance import (
    net_traction_ratio,
    traction_coefficient,
    tractive_efficiency,
)
from ..equations.soil import (
    bekker_sinkage,
    shear_stress_development,
)
from .case import MAX_SLIPS, Case
from .flat import flat_nodes, linear_nodes, trapezoidal_track, uniform_track
from .results import DIAGNOSTIC_COLUMNS, check_slip
from .wheeled import flexible_track, rigid_track, solve_wheeled

__all__ = ["sweep", "contact_profile", "MODELS", "solve_model", "result_columns"]


#: Model name -> function(case, slip) -> dict of per-track arrays.
MODELS = {"uniform": uniform_track, "trapezoidal": trapezoidal_track, "rigid": rigid_track,
          "flexible": flexible_track}


def sweep(case: Case, model="uniform", slip=None, sinkage=None) -> pd.DataFrame:
    """Vehicle performance against slip, one row per model and slip.

    Parameters
    ----------
    case : Case
        the calculation case
    model : str or sequence of str
        ``"uniform"``, ``"trapezoidal"`` or several of them
    slip : array_like, optional
        slips in [0, 1]; default the case's ``[run] slip`` [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models; default the case's
        ``[track] sinkage`` [-]

    Returns
    -------
    pandas.DataFrame
        the columns of :data:`RESULT_COLUMNS` (vehicle totals, SI: forces in
        N, ratios as fractions) followed by the model diagnostics of
        :data:`DIAGNOSTIC_COLUMNS`: forces summed over the tracks
        (``soil_thrust_N``, ``vertical_force_N``, ``vertical_residual_N``,
        ``weight_transfer_residual_N``), the rest per track or per wheel
        (pressures, sinkages, tilt, centre of pressure from the front of the
        contact, contact length, wheel loads and angles, span radius).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> df = sweep(default_case(), "uniform", [0.0, 0.1, 0.2])
    >>> df["drawbar_pull_N"].round(1).tolist()
    [-19.2, 13752.4, 15122.1]
    """
    try:
        names = [model] if isinstance(model, str) else list(model)
    except TypeError:
        names = [model]  # not a sequence: reported below as an unknown model
    if not names:
        raise InputError(f"model = {model!r} names no model; valid models: {', '.join(MODELS)}")
    if slip is None:
        slip = case.run.slip
    i = np.atleast_1d(check_slip(slip))
    if i.ndim != 1:
        raise InputError(f"slip must be one-dimensional, got shape {i.shape}")
    if i.size > MAX_SLIPS:
        raise InputError(f"slip has {i.size} values, more than a sweep takes: at most "
                         f"{MAX_SLIPS} (split a longer study into several sweeps)")
    frames = []
    for name in names:
        if not isinstance(name, str) or name not in MODELS:
            raise InputError(f"unknown model {name!r}; valid models: {', '.join(MODELS)}")
        r = solve_model(case, name, i, sinkage)
        frames.append(pd.DataFrame({"model": name, "slip": i, **result_columns(case, r, i)}))
    return pd.concat(frames, ignore_index=True)


def solve_model(case: Case, model: str, slip, sinkage=None) -> dict:
    """One model's per-track results at the slips: the dict of :data:`MODELS`' functions."""
    if model in ("uniform", "trapezoidal"):
        return MODELS[model](case, slip)
    return MODELS[model](case, slip, sinkage=sinkage)


def result_columns(case: Case, r: dict, slip) -> dict:
    """The sweep's numeric columns from one model's per-track results ``r``.

    The columns of :data:`~trackcalc.models.results.RESULT_COLUMNS` after
    ``model`` and ``slip`` (vehicle totals: forces times the number of
    tracks; eqs. 4.33–4.35), then the model's diagnostics of
    :data:`~trackcalc.models.results.DIAGNOSTIC_COLUMNS`.  Arrays keep the
    shape of ``r``'s, so that a batch of parameter sets ``(N, M)`` gets
    columns of that shape.
    """
    nt, W = case.vehicle.tracks, case.vehicle.weight
    Ft, Re, Ri = nt * r["tractive_effort"], nt * r["external_resistance"], nt * r[
        "internal_resistance"]
    Fh = nt * r["drawbar_pull"]
    cols = {
        "tractive_effort_N": Ft,
        "external_resistance_N": Re,
        "internal_resistance_N": Ri,
        "motion_resistance_N": Re + Ri,
        "drawbar_pull_N": Fh,
        "traction_coefficient": traction_coefficient(Ft, W),
        "net_traction_ratio": net_traction_ratio(Fh, W),
        "tractive_efficiency": tractive_efficiency(Fh, Ft, slip),
    }
    for key, column, vehicle_total in DIAGNOSTIC_COLUMNS:
        if key in r:
            cols[column] = nt * r[key] if vehicle_total else r[key]
    return cols


def contact_profile(case: Case, model: str, slip: float, sinkage=None) -> pd.DataFrame:
    """Stresses node by node along one track at one slip.

    Parameters
    ----------
    case : Case
        the calculation case
    model : str
        a model name (see :data:`MODELS`)
    slip : float
        one slip, in [0, 1] [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    pandas.DataFrame
        one row per quadrature node, front to rear: ``x_m`` (horizontal
        position from the front of the contact, or from the front wheel
        centre for the flexible track), ``l_m`` (arc length from first
        contact), ``z_m`` (sinkage), ``theta_rad`` (slope), ``weight_m`` and
        ``pressure_weight_m`` (quadrature weights in arc length for smooth
        terms and for terms proportional to the pressure), ``pressure_Pa``,
        ``shear_displacement_m`` (eq. 4.25), ``shear_stress_Pa`` (eq. 4.2).
        The weight transfer and sinkage are solved as in :func:`sweep`.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> prof = contact_profile(default_case(), "uniform", 0.2)
    >>> round(float((0.4 * prof.weight_m * prof.shear_stress_Pa).sum()), 3)
    7804.785
    """
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {model!r}; valid models: {', '.join(MODELS)}")
    i = check_range("slip", slip, 0, 1)
    if i.size != 1:
        raise InputError(f"slip has {i.size} values: a contact profile is at one slip")
    i = float(i.reshape(()))
    s, tr = case.soil, case.track
    if model in ("uniform", "trapezoidal"):
        state = MODELS[model](case, np.array([i]))
        t, w = flat_nodes(case)
        lc, arc, wl, p = linear_nodes(case, state["centre_of_pressure"], t, w)
        arc, wl, p = arc[0], wl[0], p[0]
        x, horiz, theta, wp = lc.start[0] + arc, arc, np.zeros_like(arc), wl
        z = bekker_sinkage(p, s.k_c, s.k_phi, s.n, tr.width)
    else:
        _, prof, p = solve_wheeled(case, np.array([i]), model, sinkage)
        arc, horiz, z, theta = prof.l[0], prof.x[0], prof.z[0], prof.theta[0]
        wl, wp, p = prof.w[0], prof.wp[0], p[0]
        x = prof.x_origin[0] + horiz
    j = shear_displacement(arc, horiz, i)
    tau = shear_stress_development(case.shear_law.strength(p), j, s.K)
    return pd.DataFrame({
        "x_m": x, "l_m": arc, "z_m": z, "theta_rad": np.asarray(theta, dtype=float),
        "weight_m": wl, "pressure_weight_m": wp, "pressure_Pa": p,
        "shear_displacement_m": j, "shear_stress_Pa": tau,
    })


