r"""The friction drive of a track: its limit for the case's tensioner, and the belt's slip.

The one place the models ask what the drive passes (docs/model.md, section
3.8).  :func:`drive_tight_share` says which share of the loop the tensioner
puts at the tight side's tension (0 for a constant-force tensioner, the
case's ``[track] tight_share`` for locked wheel centres), :func:`drive_limit`
the largest effort the drive passes (eq. 4.32 and its locked form),
:func:`drive_columns` the sweep's columns of the drive at each slip.

:func:`with_belt_slip` is the belt's slip.  Below the limit the soil takes
the whole slip of the drive wheel, :math:`i_s = i`, and the belt none.
Above it the drive passes no more than its limit: the track slips on the
drive wheel, and the soil works at the slip :math:`i_s < i` at which its
thrust equals the limit (the kinetic limit with ``drive_friction_kinetic``);
every model's state (shear displacement, weight transfer, the trapezoidal
model's centre of pressure, the wheeled models' sinkages and tilt) is that at
:math:`i_s`, and the belt slips by :math:`s_b` with
:math:`1 - i = (1 - i_s)(1 - s_b)`
(:func:`~trackcalc.equations.drive.belt_slip`).  A model's state depends on
the soil's slip alone, so :math:`i_s` is one number for the case (one
bracketed scalar root, ``scipy.optimize.brentq``, whatever the number of
slips above the limit), and every slip above the limit has the same state.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from ..core.errors import StickSlipWarning, TrackcalcError
from ..equations.drive import (
    belt_slip,
    friction_drive_limit,
    required_pretension,
    tight_share_estimate,
)
from .case import Case, Track

__all__ = ["drive_tight_share", "drive_limit", "drive_columns", "with_belt_slip",
           "soil_slip_at_force", "drive_onsets", "drive_text", "DRIVE_KEYS"]

#: The per-track results the drive adds to a model's (the sweep's columns
#: ``drive_limit_N``, ``drive_utilisation``, ``required_pretension_N``, ``soil_slip``,
#: ``belt_slip``): those of the wheel's slip, kept where the soil works at another.
DRIVE_KEYS = ("soil_thrust", "drive_limited", "drive_limit", "drive_utilisation",
              "required_pretension")


def drive_tight_share(track: Track):
    """The share a of the loop at the tight side's tension, for the track's tensioner [-].

    0 for ``tensioner = "constant"`` (the slack side held at the pretension:
    eq. 4.32 as it was), ``track.tight_share`` for ``"locked"``.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> case = default_case()
    >>> drive_tight_share(case.track)
    0.0
    >>> drive_tight_share(case.replace(track__tensioner="locked").track)
    0.5
    """
    return track.tight_share if track.tensioner == "locked" else 0.0


def drive_limit(track: Track, friction=None):
    """The largest effort one track's friction drive passes [N] (eq. 4.32, its tensioner).

    ``friction``: the coefficient to use, the track's ``drive_friction`` if
    None (the kinetic one once the belt slips).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> case = default_case()
    >>> round(float(drive_limit(case.track)), 3)
    9526.193
    >>> round(float(drive_limit(case.replace(track__tensioner="locked").track)), 3)
    3278.971
    """
    mu = track.drive_friction if friction is None else friction
    return friction_drive_limit(track.pretension, mu, track.wrap_angle, drive_tight_share(track))


def drive_columns(case: Case, soil_thrust) -> dict:
    """The drive's results of one track at the soil thrust demanded at each slip.

    Returns ``drive_limit`` (the limit with the static friction [N], of the
    shape of ``soil_thrust``), ``drive_utilisation`` (the thrust over the
    limit [-]: above 1 the belt slips; 0 where nothing is demanded of a
    drive without limit, inf where a thrust is demanded of a drive that
    passes none) and ``required_pretension`` (the pretension at which this
    tensioner's limit equals the thrust [N],
    :func:`~trackcalc.equations.drive.required_pretension`).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> d = drive_columns(default_case(), np.array([0.0, 9526.193]))
    >>> [round(float(v), 6) for v in d["drive_utilisation"]]
    [0.0, 1.0]
    >>> [round(float(v), 3) for v in d["required_pretension"]]
    [0.0, 2500.0]
    """
    tr = case.track
    F = np.asarray(soil_thrust, dtype=float)
    limit = np.broadcast_to(np.asarray(drive_limit(tr), dtype=float), F.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        use = np.where(limit > 0, F / np.where(limit > 0, limit, 1.0),
                       np.where(F > 0, np.inf, 0.0))
    finite = np.isfinite(F)  # a solve that failed (NaN, inf) keeps its value here
    need = required_pretension(np.where(finite, np.maximum(F, 0.0), 0.0), tr.drive_friction,
                               tr.wrap_angle, drive_tight_share(tr))
    need = np.where(finite, need, np.abs(F))
    return {"drive_limit": np.array(limit), "drive_utilisation": use,
            "required_pretension": np.broadcast_to(need, F.shape).copy()}


def soil_slip_at_force(case: Case, solve, force, lo, hi, thrust_lo=None):
    r"""The soil's slip at which a model's soil thrust equals a force: a bracketed root.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    solve : callable
        ``solve(case, slips)``: the model's per-track results at an array of
        slips (``"soil_thrust"`` among them) [-]
    force : float
        the thrust wanted, one track [N]
    lo, hi : float
        a bracket: a slip whose thrust is below ``force`` (or 0) and one whose
        thrust is above it [-]
    thrust_lo : float, optional
        the thrust at ``lo`` if known [N]

    Returns
    -------
    float
        the slip in [lo, hi] (Brent's method, to 1e-14 in slip, on the side
        where the thrust is not below ``force``); ``lo`` if
        the thrust there already reaches ``force`` (a drive without
        pretension passes no thrust: the soil's slip is 0) [-]

    Notes
    -----
    The soil thrust of the exponential shear law (eq. 4.2) rises with the
    slip: the shear displacement :math:`j = i x` grows at every point, and
    :math:`1 - e^{-j/K}` with it; for the uniform pressure the thrust is
    :math:`F_{lim}[1 - K(1 - e^{-iL/K})/(iL)]`, increasing since
    :math:`(1 - e^{-u})/u` falls for :math:`u > 0`.  Where a model's thrust
    is not monotone (its weight transfer or sinkages shift the pressure) the
    bracket from the sweep's own slips picks the first crossing as the slip
    rises.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> from trackcalc.models.flat import uniform_track
    >>> case = default_case()
    >>> i_s = soil_slip_at_force(case, uniform_track, 3278.971, 0.0, 0.2)
    >>> round(i_s, 6), round(float(uniform_track(case, [i_s])["soil_thrust"][0]), 3)
    (0.017776, 3278.971)
    """
    from scipy.optimize import brentq

    def excess(s):
        return float(np.asarray(solve(case, np.array([s]))["soil_thrust"]).ravel()[0]) - force

    below = excess(lo) if thrust_lo is None else thrust_lo - force
    if below >= 0.0 and lo > 0.0:  # round-off at a bracket from another solve: from 0
        lo, below = 0.0, excess(0.0)
    if below >= 0.0:
        return float(lo)
    x = float(brentq(excess, lo, hi, xtol=1e-14, rtol=4.0 * np.finfo(float).eps, maxiter=200))
    # on the side of the bracket where the thrust reaches the force: there the drive passes
    # exactly its limit (min(F_s, F_max) = F_max), as it did before the belt's slip
    step = 1e-14
    while x < hi and excess(x) < 0.0:
        x, step = min(x + step, hi), 2.0 * step
    return x


def _unlimited(case: Case) -> Case:
    """The case with a drive that passes any thrust: its limit is inf.

    A constant tensioner, a pretension of 1 N and a friction of 1000, whose
    e^(mu theta) overflows: :func:`~trackcalc.equations.drive.friction_drive_limit`
    gives inf.  Built without the case's checks (it is no case a user gives).
    """
    track = dataclasses.replace(case.track, tensioner="constant", pretension=1.0,
                                drive_friction=1e3, drive_friction_kinetic=None)
    return dataclasses.replace(case, track=track)


def with_belt_slip(case: Case, r: dict, slip, solve=None) -> dict:
    """A model's results with the belt's slip: the state at the soil's slip above the limit.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    r : dict of ndarray
        the model's per-track results at the wheel's slips (its
        ``soil_thrust`` the thrust demanded there, ``drive_limited`` where it
        exceeds the drive's limit) [-]
    slip : ndarray
        the wheel's slips, of the shape of ``r``'s arrays [-]
    solve : callable, optional
        ``solve(case, slips)``: the model at other slips (and for another
        case: the demand is the model's without a drive limit); None: no slip
        is above the limit (the caller has checked), only the columns are
        added [-]

    Returns
    -------
    dict of ndarray
        ``r`` with ``soil_slip`` and ``belt_slip`` [-]; where the belt slips,
        those of :data:`DRIVE_KEYS` are the demand at the wheel's slip (the
        model's soil thrust there without a drive limit, so that with the
        largest ``required_pretension`` the drive never limits), every other
        result the model's at the soil's slip.

    Warns
    -----
    StickSlipWarning
        where the belt slips and ``drive_friction_kinetic`` is below
        ``drive_friction``.
    """
    i = np.asarray(slip, dtype=float)
    out = dict(r)
    shape = np.shape(r["soil_thrust"])
    out["soil_slip"] = np.broadcast_to(i, shape).copy()
    out["belt_slip"] = np.zeros(shape)
    limited = np.asarray(r["drive_limited"], dtype=bool)
    if not limited.any():
        return out
    if solve is None:
        raise ValueError("with_belt_slip: slips above the drive limit need the model (solve)")
    tr = case.track
    static = float(drive_limit(tr))
    mu_k = tr.drive_friction_kinetic
    force = static if mu_k is None or mu_k >= tr.drive_friction else float(drive_limit(tr, mu_k))
    if force < static:
        warnings.warn(
            f"[track] drive_friction_kinetic = {mu_k:g} is below drive_friction = "
            f"{tr.drive_friction:g}: once the track slips on the drive wheel (from slip "
            f"{float(i[limited].min()):g}) it passes {force:.6g} N, not the {static:.6g} N that "
            "held it, so the drive will stick and slip; the results are the kinetic limit's",
            StickSlipWarning, stacklevel=3)
    # the demand: what the soil would develop at the wheel's slip if the drive passed it
    # all (the weight transfer of the capped solve is that of the limit's pull; not below
    # it, so that the demand exceeds the limit wherever the capped solve says so);
    # where that pull has no equilibrium (the chapter's sinkages give thrusts several
    # times the load) the capped solve's thrust stands for it
    F = np.array(r["soil_thrust"], dtype=float)
    try:
        demand = solve(_unlimited(case), np.broadcast_to(i, shape)[limited])
    except TrackcalcError:
        pass
    else:
        F[limited] = np.maximum(np.asarray(demand["soil_thrust"], dtype=float), F[limited])
    out["soil_thrust"] = F
    for key, value in drive_columns(case, F).items():
        out[key] = value
    out["drive_limited"] = limited
    hi = float(i[limited].min())
    below = (F < force) & (i < hi)
    if below.any():
        k = np.flatnonzero(below.ravel())[np.argmax(i.ravel()[below.ravel()])]
        lo, thrust_lo = float(i.ravel()[k]), float(F.ravel()[k])
    else:
        lo, thrust_lo = 0.0, None
    i_s = soil_slip_at_force(case, solve, force, lo, hi, thrust_lo)
    state = solve(case, np.array([i_s]))
    for key, value in state.items():
        if key in DRIVE_KEYS or key not in out:
            continue
        one = np.asarray(value).ravel()[0]
        out[key] = np.where(limited, one, np.asarray(out[key]))
    out["soil_slip"] = np.where(limited, i_s, out["soil_slip"])
    out["belt_slip"] = np.where(limited, belt_slip(np.broadcast_to(i, shape), np.minimum(
        out["soil_slip"], np.broadcast_to(i, shape))), 0.0)
    return out


def drive_onsets(frame, case: Case | None = None):
    """Per model of a sweep: the pretension the drive needs and the slip from which it limits.

    Parameters
    ----------
    frame : pandas.DataFrame
        a sweep (:func:`trackcalc.sweep`) of one or several models, with its
        ``required_pretension_N``, ``drive_limited`` and ``soil_slip`` [-]

    Returns
    -------
    pandas.DataFrame
        one row per model, in the frame's order: ``model``,
        ``required_pretension_N`` (the largest over the slips: the pretension,
        per track, at which the case's tensioner passes every thrust demanded,
        so that the drive never limits over these slips) [N] and
        ``limited_from_slip`` (the wheel slip from which the track slips on
        its drive wheel: the soil's slip where its thrust reaches the limit;
        NaN where the drive never limits over the slips) [-]

    With ``case``'s ``drive_friction_kinetic`` below ``drive_friction`` the
    soil's slip above the limit is that of the kinetic limit, below the
    onset: the onset given is then the first slip of the sweep that limits.

    Examples
    --------
    >>> from trackcalc import default_case, sweep
    >>> case = default_case().replace(track__tensioner="locked")
    >>> on = drive_onsets(sweep(case, ["uniform", "trapezoidal"]))
    >>> [(m, round(p), round(s, 4)) for m, p, s in on.itertuples(index=False)]
    [('uniform', 6311, 0.0178), ('trapezoidal', 6405, 0.0176)]
    """
    import pandas as pd

    rows = []
    for model, g in frame.groupby("model", sort=False):
        limited = g["drive_limited"].to_numpy(dtype=bool)
        need = g["required_pretension_N"].to_numpy(dtype=float)
        kinetic = case is not None and case.track.drive_friction_kinetic is not None and (
            case.track.drive_friction_kinetic < case.track.drive_friction)
        at = g["slip" if kinetic else "soil_slip"].to_numpy(dtype=float)
        start = float(at[limited].min()) if limited.any() else float("nan")
        rows.append((model, float(np.nanmax(need)) if np.isfinite(need).any()
                     else float("nan"), start))
    return pd.DataFrame(rows, columns=["model", "required_pretension_N", "limited_from_slip"])


def drive_text(case: Case, onsets) -> list[str]:
    """What :func:`drive_onsets` says, as lines for the command line under its table.

    For a locked tensioner the first line gives the case's tight share beside the
    layout's estimates for a rear and a front drive
    (:func:`~trackcalc.equations.drive.tight_share_estimate`).

    Examples
    --------
    >>> from trackcalc import default_case, sweep
    >>> case = default_case().replace(track__tensioner="locked")
    >>> lines = drive_text(case, drive_onsets(sweep(case, "uniform"), case))
    >>> print(lines[0].replace(" (", "\\n("))
    drive: locked tensioner, a = 0.5
    (the layout's estimate: 0.26 rear drive, 0.76 front drive); pretension 2.5 kN per track
    >>> print(*lines[1:], sep="\\n")
    drive: it never limits over these slips from a pretension of: uniform 6.31 kN
    drive: the track slips on its drive wheel from slip 0.0178 (uniform)
    """
    tr = case.track
    if tr.tensioner == "locked":  # the case's share beside the layout's estimates
        rear, front = (float(tight_share_estimate(d, tr.wheel_spacing, tr.wheel_radius,
                                                  tr.contact_length, tr.drive_friction,
                                                  tr.wrap_angle)) for d in ("rear", "front"))
        which = (f"locked tensioner, a = {tr.tight_share:g} (the layout's estimate: "
                 f"{rear:.2f} rear drive, {front:.2f} front drive)")
    else:
        which = "constant tensioner"
    need = ", ".join(f"{m} {p / 1e3:.3g} kN" for m, p in zip(
        onsets["model"], onsets["required_pretension_N"], strict=True) if np.isfinite(p))
    lines = [f"drive: {which}; pretension {tr.pretension / 1e3:.3g} kN per track",
             f"drive: it never limits over these slips from a pretension of: "
             f"{need or 'none computed'}"]
    slips = [f"{s:.3g} ({m})" for m, s in zip(onsets["model"], onsets["limited_from_slip"],
                                               strict=True) if np.isfinite(s)]
    if slips:
        lines.append(f"drive: the track slips on its drive wheel from slip {', '.join(slips)}")
    return lines
