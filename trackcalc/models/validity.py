"""Whether the soil can carry the track at all: the bounds every model checks first.

A case can be valid key by key and still describe no track on any soil:
bare numbers for ``k_c`` and ``k_phi`` in kN units (Wong's tables print
them so) make a soil a thousand times softer, and a 24 kN vehicle then
sinks 39 m; a weight of 1e-6 N sinks it a few attometres.  The models would
compute both and report nonsense.  :func:`check_load_bearing` refuses such a
case before any model runs, from the static sinkage of the track under its
mean pressure, and names the parameters that set it; :func:`check_sinkage`
refuses a solved state whose deepest point lies deeper than the track can
physically sink.

The bounds (docs/model.md, decision D30):

- the static sinkage :math:`z_0 = (\\bar p/k)^{1/n}` under the mean pressure
  :math:`\\bar p = W_t/(bL)` (eqs. 2.1, 4.3) must lie below the wheel radius
  :math:`r`: the track runs on its wheels, and deeper than their axles the
  hull or frame carries the load, which no model here describes;
- :math:`z_0` must be at least :data:`MIN_SINKAGE` (1 µm): below it the
  deformation is finer than soil grains, Bekker's law has no meaning, and the
  wheeled models' geometry solve loses its digits;
- every solved state's largest sinkage must stay below the wheel radius.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError, SolverError
from ..equations.pressure import uniform_pressure
from ..equations.soil import bekker_modulus, bekker_sinkage
from .case import Case

__all__ = ["MIN_SINKAGE", "static_sinkage", "check_load_bearing", "check_sinkage",
           "carries_load"]

#: Smallest static sinkage of a case that the models compute [m].
MIN_SINKAGE = 1e-6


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


def carries_load(case: Case):
    """Whether :func:`check_load_bearing` accepts the case, for cases whose values are arrays.

    A case may hold arrays for some values (one per parameter set); the
    result is then an array of bool [-]: the sets to pass on to the models.
    The refused ones get their message from :func:`check_load_bearing`.
    """
    z0 = _static_sinkage(case)
    return (z0 < case.track.wheel_radius) & (z0 >= MIN_SINKAGE)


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
    """Refuse a case whose soil cannot carry the track, or whose load does not sink it.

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
        of k_c and k_phi look like them), or below :data:`MIN_SINKAGE`.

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
    r = case.track.wheel_radius  # carries_load: the same two tests, for arrays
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
    if not z0 >= MIN_SINKAGE:
        raise InputError(
            f"the load does not sink the track: {z0:.6g} m under its mean pressure, below "
            f"{MIN_SINKAGE:g} m, where the soil laws have no meaning ({_soil_text(case)}); "
            "check the weight, the number of tracks and the soil's units")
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
        i = np.broadcast_to(np.asarray(slip, dtype=float), z.shape)[bad].flat[0]
        raise SolverError(
            f"{model} model: at slip = {i:.6g} the track would sink {z[bad].flat[0]:.6g} m, "
            f"deeper than the wheel radius {r:g} m: the soil cannot carry the load "
            f"({_soil_text(case)})")
