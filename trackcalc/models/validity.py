"""Whether the soil can carry the track at all: the bounds every model checks first.

A case can be valid key by key and still describe no track on any soil:
bare numbers for ``k_c`` and ``k_phi`` in kN units (Wong's tables print
them so) make a soil a thousand times softer, and a 24 kN vehicle then
sinks 39 m; a weight of 1e-6 N presses on the soil with a micropascal.  The
models would compute both and report nonsense.  :func:`check_load_bearing`
refuses such a case before any model runs, from the static sinkage of the
track under its mean pressure and from that pressure, and names the
parameters that set them; :func:`check_sinkage` refuses a solved state whose
deepest point lies deeper than the model's geometry reaches.

The bounds (docs/model.md, decision D30):

- the static sinkage :math:`z_0 = (\\bar p/k)^{1/n}` under the mean pressure
  :math:`\\bar p = W_t/(bL)` (eqs. 2.1, 4.3) must lie below the wheel radius
  :math:`r`: the track runs on its wheels, and deeper than their axles the
  hull or frame carries the load, which no model here describes;
- the mean pressure must be at least :data:`MIN_PRESSURE` (100 Pa): real
  tracked vehicles press 2 kPa (a snowmobile) to 200 kPa, and a pressure
  below it is a weight, a number of tracks or a track size off by orders of
  magnitude;
- a static sinkage below :data:`MIN_SINKAGE` (1 µm) is computed with a
  :class:`~trackcalc.core.errors.PlausibilityWarning`: a stiff clay barely
  sinks, and Bekker's law, fitted to plate sinkages of millimetres, is then
  extrapolated far below them (the sinkage and the compaction resistance are
  negligible; the thrust is the shear law's).  Only a sinkage that
  floating point cannot hold (below :data:`TINY_SINKAGE`) is refused;
- every solved state's largest sinkage must stay below the wheel radius.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..core.errors import InputError, PlausibilityWarning, SolverError
from ..equations.pressure import uniform_pressure
from ..equations.soil import bekker_modulus, bekker_sinkage
from .case import Case

__all__ = ["MIN_SINKAGE", "MIN_PRESSURE", "TINY_SINKAGE", "static_sinkage", "mean_pressure",
           "check_load_bearing", "check_sinkage", "carries_load"]

#: Static sinkages below this are computed with a PlausibilityWarning [m].
MIN_SINKAGE = 1e-6

#: Smallest mean pressure of a track that the models compute [Pa].
MIN_PRESSURE = 100.0

#: Smallest static sinkage that the models compute: the smallest normal double [m].
TINY_SINKAGE = float(np.finfo(float).tiny)


def static_sinkage(case: Case) -> float:
    """Sinkage of the level track under its mean pressure (eqs. 2.1, 4.3) [m].

    Overflow gives ``inf`` and underflow 0, without a warning: the caller
    compares the result with its bounds.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> round(static_sinkage(default_case()), 6)
    0.002041
    """
    return float(_static_sinkage(case))


def _static_sinkage(case: Case):
    s, tr = case.soil, case.track
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        p = uniform_pressure(case.track_load, tr.width, tr.contact_length)
        return bekker_sinkage(p, s.k_c, s.k_phi, s.n, tr.width, check=False)


def mean_pressure(case: Case) -> float:
    """Mean pressure of one track on its contact, :math:`W_t/(bL)` (eq. 4.3) [Pa].

    Examples
    --------
    >>> from trackcalc import default_case
    >>> mean_pressure(default_case())
    20000.0
    """
    return float(_mean_pressure(case))


def _mean_pressure(case: Case):
    tr = case.track
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        return uniform_pressure(case.track_load, tr.width, tr.contact_length)


def carries_load(case: Case):
    """Whether :func:`check_load_bearing` accepts the case, for cases whose values are arrays.

    A case may hold arrays for some values (one per parameter set); the
    result is then an array of bool [-]: the sets to pass on to the models.
    The refused ones get their message from :func:`check_load_bearing`.
    """
    z0 = _static_sinkage(case)
    return ((z0 < case.track.wheel_radius) & (z0 >= TINY_SINKAGE)
            & (_mean_pressure(case) >= MIN_PRESSURE))


def _soil_text(case: Case) -> str:
    s, tr, v = case.soil, case.track, case.vehicle
    with np.errstate(over="ignore", invalid="ignore"):
        k = float(bekker_modulus(s.k_c, s.k_phi, tr.width, check=False))
        p = float(uniform_pressure(case.track_load, tr.width, tr.contact_length))
    return (f"weight = {v.weight:.6g} N on tracks = {v.tracks}, width = {tr.width:g} m, "
            f"contact_length = {tr.contact_length:g} m: mean pressure {p:.6g} Pa; "
            f"k_c = {s.k_c:.6g} N/m^(n+1), k_phi = {s.k_phi:.6g} N/m^(n+2), n = {s.n:g}: "
            f"k_c/width + k_phi = {k:.6g} N/m^(n+2)")


def check_load_bearing(case: Case) -> float:
    """Refuse a case whose soil cannot carry the track, or whose load does not press on it.

    Parameters
    ----------
    case : Case
        the calculation case

    Returns
    -------
    float
        the static sinkage :func:`static_sinkage` [m]

    Raises
    ------
    InputError
        where the static sinkage is not below the wheel radius (the soil is
        too soft for the load: the message names weight, width, contact
        length, k_c, k_phi and n, and suggests kN units where bare numbers
        of k_c and k_phi look like them), where the mean pressure is below
        :data:`MIN_PRESSURE`, or where the static sinkage is below
        :data:`TINY_SINKAGE` (it underflows).

    Warns
    -----
    PlausibilityWarning
        where the static sinkage is below :data:`MIN_SINKAGE`: computed, but
        Bekker's law is extrapolated far below the sinkages it is fitted to.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> check_load_bearing(default_case().replace(soil__k_c=5.27, soil__k_phi=1515.04))
    ... # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    trackcalc.core.errors.InputError: the soil is too soft for the load: ...
    """
    z0 = static_sinkage(case)
    r = case.track.wheel_radius  # carries_load: the same tests, for arrays
    if not z0 < r:  # also NaN and inf
        s = case.soil
        hint = ""
        if 0 < abs(s.k_phi) < 1e5 and abs(s.k_c) < 1e4:
            hint = (f" k_c = {s.k_c:g} and k_phi = {s.k_phi:g} look like kN units (as Wong's "
                    "tables print them): a bare number is in N/m^(n+1), N/m^(n+2); write "
                    f'"{s.k_c:g} kN/m^(n+1)" and "{s.k_phi:g} kN/m^(n+2)".')
        shown = "without bound" if not np.isfinite(z0) else f"{z0:.6g} m"
        raise InputError(
            f"the soil is too soft for the load: the track would sink {shown} under its "
            f"mean pressure, deeper than the wheel radius {r:g} m ({_soil_text(case)}).{hint}")
    p = mean_pressure(case)
    if not p >= MIN_PRESSURE:
        raise InputError(
            f"the load does not sink the track: its mean pressure {p:.6g} Pa is below "
            f"{MIN_PRESSURE:g} Pa, where no tracked vehicle runs (they press 2 to 200 kPa): "
            f"a value off by orders of magnitude ({_soil_text(case)}); check the weight "
            '(a bare number is in N: "24 kN", not 24), the number of tracks and the units of '
            "width and contact_length")
    if not z0 >= TINY_SINKAGE:
        raise InputError(
            f"the load does not sink the track: its static sinkage (p/k)^(1/n) = {z0:.6g} m "
            f"underflows, below {TINY_SINKAGE:.3g} m, the smallest number the models compute "
            f"with ({_soil_text(case)}); check the soil's n and its units of k_c and k_phi")
    if z0 < MIN_SINKAGE:
        warnings.warn(PlausibilityWarning(
            f"the load barely sinks the track: {z0:.3g} m under its mean pressure {p:.6g} Pa, "
            f"below {MIN_SINKAGE * 1e6:g} µm (k_c = {case.soil.k_c:.6g} N/m^(n+1), k_phi = "
            f"{case.soil.k_phi:.6g} N/m^(n+2), n = {case.soil.n:g}): computed, but Bekker's law "
            "is extrapolated far below the plate sinkages it is fitted to; the sinkage and the "
            "compaction resistance are negligible and the thrust is the shear law's (D30)"),
            stacklevel=2)
    return z0


def check_sinkage(case: Case, model: str, slip, sinkage) -> None:
    """Refuse solved states that sink deeper than the wheel radius.

    Parameters
    ----------
    case : Case
        the calculation case
    model : str
        the model's name, for the message [-]
    slip, sinkage : array_like
        slips [-] and the largest sinkage of each solved state [m]

    Raises
    ------
    SolverError
        naming the first slip whose sinkage is not below the wheel radius.
    """
    z = np.asarray(sinkage, dtype=float)
    r = case.track.wheel_radius
    bad = ~(z < r)
    if np.any(bad):
        at = np.broadcast_to(np.asarray(slip, dtype=float), z.shape)[bad]
        i = at.flat[0]
        depth = z[bad].flat[0]
        where = ("its wheel bottoms" if model == "flexible" else
                 "the rear of its contact" if model in ("trapezoidal", "rigid")
                 else "its contact")
        change = ("a lower load per track, a wider or longer track, or the real wheel "
                  "radius if it is larger")
        if model in ("trapezoidal", "rigid", "flexible"):
            change += ("; the weight transfer sinks the rear deepest: a lower hitch "
                       "(drawbar_height) or a centre of gravity further forward (cg_ahead) "
                       "lessens it")
        raise SolverError(
            f"{model} model: at slip = {i:.6g} {where} would sink {depth:.6g} m, deeper than "
            f"the wheel radius {r:g} m: the wheel axles would be below the soil surface, "
            "where the frame or hull meets the soil and carries part of the load, which the "
            f"model's geometry does not represent (the soil does carry the load; the model "
            f"ends). To compute this case: {change} ({_soil_text(case)})",
            slips=np.unique(at))
