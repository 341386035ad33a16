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

from ..core.errors import InputError, check_range
from ..core.units import STANDARD_GRAVITY

__all__ = ["friction_drive_limit", "required_pretension", "tight_share_estimate", "belt_slip",
           "internal_resistance", "wong_running_gear_resistance"]


def friction_drive_limit(pretension, friction_coefficient, wrap_angle=180.0, tight_share=0.0):
    r"""Largest tractive effort the friction drive transmits (eq. 4.32, corrected).

    Parameters
    ----------
    pretension : array_like
        track pre-tension T_0, >= 0 [N]
    friction_coefficient : array_like
        friction coefficient mu between drive wheel and track, > 0 [-]
    wrap_angle : array_like, optional
        wrap angle of the track on the drive wheel, in (0, 360] [deg]
    tight_share : array_like, optional
        a, the length-weighted share of the track loop at the tight side's
        tension, in [0, 1): 0 for a tensioner that holds the slack side at
        T_0 (a cylinder at constant pressure: the chapter's eq. 4.32), the
        layout's share for locked wheel centres (:func:`tight_share_estimate`;
        1/2 for the classic two-span belt) [-]

    Returns
    -------
    F_max : ndarray
        largest effort before the track slips on the drive wheel [N]

    Notes
    -----
    Euler–Eytelwein belt friction (Green 1955): on the point of sliding over
    the wrap angle :math:`\theta`, the tight side's tension is
    :math:`T_1 = T_2 E`, :math:`E = e^{\mu\theta}`, and the drive passes
    :math:`F = T_1 - T_2 = T_2 (E - 1)`.  What holds :math:`T_2` is the
    tensioner:

    - a constant-force tensioner keeps the slack side at the pretension,
      :math:`T_2 = T_0`: :math:`F = T_0 (E - 1)`, eq. 4.32 as corrected (the
      chapter prints :math:`T_0 e^{(\pi'\mu_\phi - 1)}`, an erratum:
      MODEL-NOTES, eq. 4.32);
    - with the wheel centres locked (the prototype's threaded rod and lock
      nuts, section 4.6) the loop's length is fixed, so its length-weighted
      mean tension stays :math:`T_0` (an elastic belt stretches in proportion
      to its tension).  A share a of the loop at :math:`T_1` and the rest at
      :math:`T_2` give :math:`a T_1 + (1 - a) T_2 = T_0`, so
      :math:`T_2 = T_0/(1 + a(E - 1))` and

      .. math:: F_{max} = \frac{T_0 (E - 1)}{1 + a (E - 1)}

      which is the constant tensioner's limit at a = 0 and
      :math:`2 T_0 \tanh(\mu\theta/2)` at a = 1/2 (docs/model.md,
      section 3.8).  As :math:`E \to \infty` the locked limit tends to
      :math:`T_0/a`: the slack side can fall to zero and no lower.

    Examples
    --------
    >>> round(float(friction_drive_limit(2500.0, 0.5)), 3)
    9526.193
    >>> round(float(friction_drive_limit(2500.0, 0.5, tight_share=0.5)), 3)  # locked
    3278.971
    >>> float(friction_drive_limit(2500.0, 400.0))  # e^(400 pi) overflows: no limit
    inf
    >>> float(friction_drive_limit(2500.0, 400.0, tight_share=0.5))  # T_0 / a
    5000.0
    """
    T0 = check_range("pretension", pretension, 0, unit="N")
    mu = check_range("drive_friction", friction_coefficient, 0, lo_open=True)
    theta = np.radians(check_range("wrap_angle", wrap_angle, 0, 360, lo_open=True, unit="deg"))
    a = check_range("tight_share", tight_share, 0, 1, hi_open=True)
    # e^(mu theta) beyond 1e308: the constant tensioner holds any force (inf); with no
    # pretension it holds none, also then (0 * inf is 0 here, not NaN)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        em1 = np.expm1(mu * theta)
        constant = T0 * em1
        locked = T0 / (1.0 / em1 + a)  # = T0 (E - 1)/(1 + a (E - 1)); T0 / a as E -> inf
        limit = np.where(a == 0, constant, locked)
    return np.where(np.isnan(limit), 0.0, limit)[()]


def required_pretension(drive_force, friction_coefficient, wrap_angle=180.0, tight_share=0.0):
    r"""The pretension at which the friction drive just passes a force (eq. 4.32 inverted).

    Parameters
    ----------
    drive_force : array_like
        the force the drive must pass to the track, >= 0 [N]
    friction_coefficient : array_like
        friction coefficient mu between drive wheel and track, > 0 [-]
    wrap_angle : array_like, optional
        wrap angle on the drive wheel, in (0, 360] [deg]
    tight_share : array_like, optional
        a, as in :func:`friction_drive_limit`: 0 for a constant-force
        tensioner, the loop's tight share for locked wheel centres [-]

    Returns
    -------
    T_0 : ndarray
        the smallest pretension whose drive limit is ``drive_force`` [N]

    Notes
    -----
    :func:`friction_drive_limit` solved for :math:`T_0`:

    .. math:: T_0 = F\left(\frac{1}{E - 1} + a\right), \qquad E = e^{\mu\theta}

    With locked wheel centres at least :math:`aF` is needed however good
    the friction: the tight side gains what the slack side loses.

    Examples
    --------
    >>> round(float(required_pretension(9526.193, 0.5)), 3)
    2500.0
    >>> round(float(required_pretension(3278.971, 0.5, tight_share=0.5)), 3)
    2500.0
    """
    F = check_range("drive_force", drive_force, 0, unit="N")
    mu = check_range("drive_friction", friction_coefficient, 0, lo_open=True)
    theta = np.radians(check_range("wrap_angle", wrap_angle, 0, 360, lo_open=True, unit="deg"))
    a = check_range("tight_share", tight_share, 0, 1, hi_open=True)
    with np.errstate(over="ignore"):
        return F * (1.0 / np.expm1(mu * theta) + a)


def tight_share_estimate(drive, wheel_spacing, wheel_radius, contact_length,
                         friction_coefficient, wrap_angle=180.0):
    r"""The share of a two-wheel track loop at the tight side's tension, from its layout.

    Parameters
    ----------
    drive : {"rear", "front"}
        which wheel drives: the rear (the prototype's layout) or the front [-]
    wheel_spacing : array_like
        distance l between the wheel centres, > 0 [m]
    wheel_radius : array_like
        radius r of both wheels, > 0 [m]
    contact_length : array_like
        length of the loop on the ground, in (0, l + 2 r] [m]
    friction_coefficient : array_like
        friction coefficient mu between drive wheel and track, > 0 [-]
    wrap_angle : array_like, optional
        wrap angle on the drive wheel, in (0, 360] [deg]

    Returns
    -------
    a : ndarray
        the length-weighted tight share of :func:`friction_drive_limit` [-]

    Notes
    -----
    The loop round two wheels of radius r a distance l apart is
    :math:`L = 2l + 2\pi r`.  On the point of sliding, the tension is
    :math:`T_2` on the slack runs, :math:`T_1 = E T_2` on the tight ones,
    rises as :math:`T_2 e^{\mu\varphi}` over the wrap on the drive wheel,
    and rises linearly along the ground contact as the soil's shear is
    gathered (the chapter's Figure 4.5).  With the mean tension held at
    :math:`T_0` (locked wheel centres), the share a with
    :math:`T_0 = T_2 (1 + a(E - 1))` is

    .. math::

        a = \frac{1}{L}\left[L_t + \frac{L_c}{2}
            + r\left(\frac{1}{\mu} - \frac{\theta}{E - 1}\right)\right]

    :math:`L_c` the contact, :math:`L_t` the runs at :math:`T_1`: none for a
    rear drive (the contact ends at the drive wheel, and the top run returns
    at :math:`T_2`), the top run and the idler's half turn, :math:`l + \pi r`,
    for a front drive (the drive wheel pulls the top run). The wrap's term
    lies between 0 and :math:`r\theta/2`. A front drive puts more of the loop
    at the high tension and so has the lower limit. Derived here from the
    belt's mean tension (docs/model.md, section 3.8); a = 1/2 is the classic
    two-span belt.

    Examples
    --------
    The default case (l = 1.2 m, r = 0.3 m, on the ground over 1.5 m, mu = 0.5):

    >>> round(float(tight_share_estimate("rear", 1.2, 0.3, 1.5, 0.5)), 4)
    0.2573
    >>> round(float(tight_share_estimate("front", 1.2, 0.3, 1.5, 0.5)), 4)
    0.7573
    """
    if drive not in ("rear", "front"):
        raise InputError(f"drive = {drive!r} is not one of rear, front")
    l = check_range("wheel_spacing", wheel_spacing, 0, lo_open=True, unit="m")  # noqa: E741
    r = check_range("wheel_radius", wheel_radius, 0, lo_open=True, unit="m")
    Lc = check_range("contact_length", contact_length, 0, lo_open=True, unit="m")
    mu = check_range("drive_friction", friction_coefficient, 0, lo_open=True)
    theta = np.radians(check_range("wrap_angle", wrap_angle, 0, 360, lo_open=True, unit="deg"))
    loop = 2.0 * l + 2.0 * np.pi * r
    tight = l + np.pi * r if drive == "front" else 0.0
    wrap = r * (1.0 / mu - theta / np.expm1(mu * theta))
    return (tight + 0.5 * Lc + wrap) / loop


def belt_slip(wheel_slip, soil_slip):
    r"""Slip of the belt on the drive wheel, from the wheel's and the soil's slips.

    Parameters
    ----------
    wheel_slip : array_like
        slip of the drive wheel :math:`i = 1 - V/(r\omega)`, in [0, 1] [-]
    soil_slip : array_like
        slip of the track on the soil :math:`i_s`, in [0, i] [-]

    Returns
    -------
    s_b : ndarray
        the belt's slip on the drive wheel, in [0, 1] [-]

    Notes
    -----
    The belt moves at :math:`v_b = (1 - s_b)\,r\omega` and the vehicle at
    :math:`V = (1 - i_s)\,v_b`, so :math:`1 - i = (1 - i_s)(1 - s_b)` and

    .. math:: s_b = 1 - \frac{1 - i}{1 - i_s} = \frac{i - i_s}{1 - i_s}

    0 where the soil takes the whole slip (below the drive's limit); at
    :math:`i_s = 1` (the track does not move over the ground) the belt has no
    slip of its own to take, and :math:`s_b = 0`.

    Examples
    --------
    >>> float(belt_slip(0.3, 0.3)), round(float(belt_slip(0.3, 0.05)), 12)
    (0.0, 0.263157894737)
    """
    i = check_range("wheel_slip", wheel_slip, 0, 1)
    i_s = check_range("soil_slip", soil_slip, 0, 1)
    if np.any(i_s > i):
        raise InputError("soil_slip must not exceed wheel_slip: the belt cannot run ahead of "
                         "its wheel")
    with np.errstate(divide="ignore", invalid="ignore"):
        s_b = np.where(i_s < 1.0, (i - i_s) / (1.0 - i_s), 0.0)
    return s_b[()]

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
