r"""The friction drive between wheel and track, and internal track losses (4.6).

The track is driven by friction on its inner surface, like a belt on a
pulley: the most the drive transmits is the belt-friction limit of eq. 4.32,
corrected; the internal losses are a fixed fraction of the tractive effort
(the chapter), or Wong's empirical rule in the vehicle's weight and speed.

Notes
-----
Range of validity: the Euler–Eytelwein (capstan) law
:math:`T_t = T_0 e^{\mu\theta}` [1]_ [2]_ is that of a flexible belt, without
bending stiffness or centrifugal tension, on the point of sliding over the
whole wrap angle, with one Coulomb friction coefficient :math:`\mu > 0`.
Below the limit the drive transmits the effort with a small creep that is not
modelled; above it the track slips on the drive wheel, which is not modelled
either (docs/model.md, D8).  It needs :math:`T_0 \ge 0` and a wrap angle in
(0°, 360°] (the chapter: 180°).  The internal loss is a fraction in [0, 1)
of the tractive effort, independent of speed: the chapter's 3 %, after the
3–5 % of the power that a rubber belt conveyor loses [2]_ [3]_.

References
----------
.. [1] The Euler–Eytelwein belt-friction (capstan) equation, after L. Euler
   and J. A. Eytelwein.
.. [2] Green (1955), as cited in the chapter, section 4.6: the belt-friction
   relation and the 3–5 % loss of rubber belt conveyors.
.. [3] Chapter IV of the thesis, section 4.6: eq. 4.32 (corrected:
   docs/model.md, D3) and Figure 4.5.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import check_range
from ..core.units import STANDARD_GRAVITY

__all__ = ["friction_drive_limit", "internal_resistance", "wong_running_gear_resistance"]


def friction_drive_limit(pretension, friction_coefficient, wrap_angle=180.0):
    r"""Largest tractive effort the friction drive transmits (eq. 4.32, corrected).

    Parameters
    ----------
    pretension : array_like
        track pre-tension T_0, >= 0 [N]
    friction_coefficient : array_like
        friction coefficient mu between drive wheel and track, > 0 [-]
    wrap_angle : array_like, optional
        wrap angle of the track on the drive wheel, in (0, 360] [deg]

    Returns
    -------
    F_max : ndarray
        largest effort before the track slips on the drive wheel [N]

    Notes
    -----
    Euler–Eytelwein belt friction (Green 1955): :math:`T_t = T_0 e^{\mu\theta}`, so

    .. math:: F_t = T_t - T_0 = T_0\left(e^{\mu\theta} - 1\right)

    The chapter prints :math:`T_0 e^{(\pi'\mu_\phi - 1)}`, an erratum
    (MODEL-NOTES, eq. 4.32).

    Examples
    --------
    >>> round(float(friction_drive_limit(2500.0, 0.5)), 3)
    9526.193
    >>> float(friction_drive_limit(2500.0, 400.0))  # e^(400 pi) overflows: no limit
    inf
    """
    T0 = check_range("pretension", pretension, 0, unit="N")
    mu = check_range("drive_friction", friction_coefficient, 0, lo_open=True)
    theta = np.radians(check_range("wrap_angle", wrap_angle, 0, 360, lo_open=True, unit="deg"))
    # e^(mu theta) beyond 1e308: the drive holds any force (inf); with no pretension
    # it holds none, also then (0 * inf is 0 here, not NaN)
    with np.errstate(over="ignore", invalid="ignore"):
        limit = T0 * np.expm1(mu * theta)
    return np.where(np.isnan(limit), 0.0, limit)[()]


def internal_resistance(tractive_effort, loss_fraction=0.03):
    r"""Internal track resistance as a fraction of the tractive effort (section 4.6).

    Parameters
    ----------
    tractive_effort : array_like
        tractive effort F_t [N]
    loss_fraction : array_like, optional
        fraction lost to internal bending and slip on the drive, in [0, 1) [-]

    Returns
    -------
    R_i : ndarray
        internal resistance [N]

    Notes
    -----
    .. math:: R_i = f F_t, \qquad f = 0.03

    The chapter accepts "a decrease of 3 % of the total tractive effort ...
    regardless of the speed", following the 3–5 % of belt conveyors (Green 1955).

    Examples
    --------
    >>> float(internal_resistance(10e3))
    300.0
    """
    f = check_range("internal_loss", loss_fraction, 0, 1, hi_open=True)
    return f * np.asarray(tractive_effort, dtype=float)


def wong_running_gear_resistance(vehicle_weight, speed):
    r"""Internal resistance of a tracked vehicle's running gear, Wong's empirical rule.

    Parameters
    ----------
    vehicle_weight : array_like
        weight of the whole vehicle W, > 0 [N]
    speed : array_like
        travel speed V, >= 0 [m/s]

    Returns
    -------
    R_in : ndarray
        internal resistance of the vehicle's running gear, all tracks together [N]

    Notes
    -----
    With the mass :math:`m = W/(1000\,g_n)` in metric tonnes and the speed
    :math:`V_{km/h} = 3.6\,V` in km/h:

    .. math:: R_{in}\,[\mathrm{N}] = m\,[\mathrm{t}]\,\left(222 + 3\,V\,[\mathrm{km/h}]\right)

    An empirical line for the internal resistance of track systems, as
    MODEL-NOTES reports it from Wong's *Theory of Ground Vehicles*; the
    source's page, its fitting range of speeds and whether it was stated
    for steel-link or rubber tracks could not be checked here
    (docs/model.md, D-internal).  It does not depend on the tractive
    effort: at zero thrust the vehicle still has this resistance.  For one
    track divide by the number of tracks.

    References
    ----------
    .. [1] J. Y. Wong, Theory of Ground Vehicles (Wiley), as reported in the
       project's MODEL-NOTES.

    Examples
    --------
    A 24 kN vehicle (2.4473 t) at 12 km/h: 2.4473 x (222 + 36) N.

    >>> round(float(wong_running_gear_resistance(24e3, 12 / 3.6)), 3)
    631.408
    """
    W = check_range("weight", vehicle_weight, 0, lo_open=True, unit="N")
    V = check_range("speed", speed, 0, unit="m/s")
    return (W / STANDARD_GRAVITY / 1000.0) * (222.0 + 3.0 * (V * 3.6))
