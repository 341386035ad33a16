"""Geometry of the flexible track on its wheels (section 4.4.3, eqs. 4.13–4.18, 4.21).

The deformed track (Figure 4.4) wraps the front wheel from its entry point A
to its exit point C, spans the wheels on an arc CDEF of radius R tangent to
both, and wraps the rear wheel from F to its exit H.  Every angle here is in
degrees, measured at the wheel from the vertical through its centre.

Notes
-----
Range of validity: rigid wheels (the chapter: the driving and tension wheels
are inflated hard enough to behave as rigid) and a span CDEF that is one
circular arc tangent to both wheels [1]_.  The functions need a sinkage
0 <= z < r (eq. 4.13), ``|z_r - z_f| <= L`` with L the distance between the
wheel centres (eq. 4.17), and a positive chord X between the wheels
(eq. 4.15): closer wheels leave no room for the arc.  A negative rear entry
angle (eq. 4.18) has no geometry; the profile builder rejects it.  The
exit-angle rules: the ratio rule with a ratio in [0, 1] (the chapter takes
1/3); Okello's C in [0, 1], for which no method of determination was given
[2]_; Karafiath and Nowatzki's rule, stated for entry angles up to 60° [3]_
and kept at 10° above.  How entry and exit angles are related depends on
the terrain's response to repeated loading [4]_, which none of the rules
represents.

References
----------
.. [1] Chapter IV of the thesis, section 4.4.3: eqs. 4.13–4.18, 4.21 and
   Figure 4.4; eq. 4.16 with its sign corrected (docs/model.md, D4).
.. [2] Okello et al. (1998). A theoretical and experimental investigation of
   rubber track performance models. *Journal of Agricultural Engineering
   Research*.  The chapter's eq. 4.21.
.. [3] Karafiath, L. L. and Nowatzki, E. A. (1978). *Soil Mechanics for
   Off-Road Vehicle Engineering*. Trans Tech Publications, pp. 386–387.
.. [4] Wong, J. Y. (1989). *Terramechanics and Off-Road Vehicles*. Elsevier.
   Cited by the chapter: the entrance and exit angles of a pneumatic tyre are
   interrelated through the terrain's response to repetitive loading.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError, check_range
from ..core.parameters import EXIT_RULES

__all__ = [
    "entry_angle",
    "tilt_angle",
    "tilt_angle_rad",
    "rear_entry_angle",
    "mid_arc_chord",
    "mid_arc_radius",
    "exit_angle_ratio",
    "exit_angle_okello",
    "exit_angle_karafiath",
    "EXIT_RULES",
]


def entry_angle(sinkage, radius):
    r"""Entry angle of a rigid wheel at a sinkage (eq. 4.13).

    Parameters
    ----------
    sinkage : array_like
        sinkage z of the wheel bottom, in [0, r) [m]
    radius : array_like
        wheel radius r [m]

    Returns
    -------
    alpha_1 : ndarray
        angle from the vertical at which the wheel meets the soil surface [deg]

    Raises
    ------
    InputError
        for a negative sinkage or one at least as deep as the wheel radius.

    Notes
    -----
    .. math:: \alpha_{1f} = \cos^{-1}\left(1 - \frac{z_f}{r}\right)

    Examples
    --------
    >>> round(float(entry_angle(0.03, 0.3)), 6)
    25.841933
    """
    r = check_range("wheel_radius", radius, 0, lo_open=True, unit="m")
    z = check_range("sinkage", sinkage, 0, unit="m")
    if np.any(z >= r):
        raise InputError(
            f"sinkage = {float(np.max(z)):.6g} m is as deep as or deeper than the wheel radius "
            f"{float(np.min(r)):.6g} m (eq. 4.13 needs 0 <= z < r)")
    return np.degrees(np.arccos(1.0 - z / r))


def tilt_angle(front_sinkage, rear_sinkage, wheel_spacing, *, check=True, radians=False):
    r"""Tilt of the line of wheel centres from the wheel sinkages (eq. 4.17).

    Parameters
    ----------
    front_sinkage, rear_sinkage : array_like
        sinkages z_f and z_r of the front and rear wheels (of the front and
        rear ends of the rigid track's contact) [m]
    wheel_spacing : array_like
        distance L between the wheel centres (the rigid contact length) [m]
    check : bool, optional
        check the arguments (default); ``False`` skips the checks, for a
        solver's inner loop on sinkages whose geometry it has checked: then
        :math:`|z_r - z_f| > L` gives NaN, with NumPy's invalid-value
        warning [-]
    radians : bool, optional
        the angle in radians, as the rigid track's profile
        (:func:`trackcalc.equations.profiles.rigid_profile`) takes it [-]

    Returns
    -------
    beta : ndarray
        tilt angle, positive with the rear lower [deg; rad with ``radians``]

    Raises
    ------
    InputError
        (with ``check``) for a spacing that is not positive or
        :math:`|z_r - z_f| > L`.

    Notes
    -----
    .. math:: \beta = \sin^{-1}\left(\frac{z_r - z_f}{L}\right)

    Examples
    --------
    >>> round(float(tilt_angle(0.02, 0.04, 1.2)), 6)
    0.954974
    >>> round(float(tilt_angle(0.02, 0.04, 1.2, check=False, radians=True)), 9)
    0.016667438
    """
    if check:
        L = check_range("wheel_spacing", wheel_spacing, 0, lo_open=True, unit="m")
    else:
        L = np.asarray(wheel_spacing, dtype=float)
    s = (np.asarray(rear_sinkage, float) - np.asarray(front_sinkage, float)) / L
    if check:
        check_range("(z_r - z_f) / wheel_spacing", s, -1, 1)
    beta = np.arcsin(s)
    return beta if radians else np.degrees(beta)


def rear_entry_angle(front_exit_angle, tilt):
    r"""Entry angle of the rear wheel (eq. 4.18).

    Parameters
    ----------
    front_exit_angle : array_like
        exit angle alpha_2f of the front wheel [deg]
    tilt : array_like
        tilt angle beta [deg]

    Returns
    -------
    alpha_1r : ndarray
        rear-wheel entry angle [deg]

    Notes
    -----
    .. math:: \alpha_{1r} = \alpha_{2f} + 2\beta

    With it the arc CDEF, tangent to both wheels, has its chord parallel to
    the line of wheel centres.

    Examples
    --------
    >>> float(rear_entry_angle(8.0, 1.5))
    11.0
    """
    return np.asarray(front_exit_angle, dtype=float) + 2.0 * np.asarray(tilt, dtype=float)


def mid_arc_chord(wheel_spacing, tilt, radius, rear_entry, front_exit):
    r"""Horizontal and vertical extent of the chord C–F (eqs. 4.15, 4.16 corrected).

    Parameters
    ----------
    wheel_spacing : array_like
        distance L between the wheel centres [m]
    tilt : array_like
        tilt angle beta [deg]
    radius : array_like
        wheel radius r [m]
    rear_entry, front_exit : array_like
        angles alpha_1r and alpha_2f [deg]

    Returns
    -------
    X, Z : ndarray
        horizontal distance and vertical drop from C to F [m]

    Notes
    -----
    .. math::

        X = L\cos\beta - r(\sin\alpha_{1r} + \sin\alpha_{2f}) \quad (4.15)

        Z = L\sin\beta - r(\cos\alpha_{2f} - \cos\alpha_{1r}) \quad (4.16)

    The chapter prints the second bracket of 4.16 with the opposite sign;
    the sign here is the one for which C–F is inclined at beta when 4.18
    holds (MODEL-NOTES, erratum of 4.16).

    Examples
    --------
    >>> X, Z = mid_arc_chord(1.2, 1.0, 0.3, 10.0, 8.0)
    >>> round(float(np.degrees(np.arctan2(Z, X))), 12)
    1.0
    """
    b = np.radians(np.asarray(tilt, dtype=float))
    a1r = np.radians(np.asarray(rear_entry, dtype=float))
    a2f = np.radians(np.asarray(front_exit, dtype=float))
    L = np.asarray(wheel_spacing, dtype=float)
    r = np.asarray(radius, dtype=float)
    X = L * np.cos(b) - r * (np.sin(a1r) + np.sin(a2f))
    Z = L * np.sin(b) - r * (np.cos(a2f) - np.cos(a1r))
    return X, Z


def mid_arc_radius(X, Z, rear_entry, front_exit):
    r"""Radius R of the track arc between the wheels (eq. 4.14).

    Parameters
    ----------
    X, Z : array_like
        chord components from :func:`mid_arc_chord` [m]
    rear_entry, front_exit : array_like
        angles alpha_1r and alpha_2f [deg]

    Returns
    -------
    R : ndarray
        arc radius, ``inf`` for a straight span (both angles zero) [m]

    Raises
    ------
    InputError
        if the chord is not positive: the wheels are too close for the arc.

    Notes
    -----
    .. math:: R = \frac{\sqrt{X^2 + Z^2}}{2\sin[(\alpha_{1r} + \alpha_{2f})/2]}

    Examples
    --------
    >>> round(float(mid_arc_radius(1.11, 0.0, 9.0, 9.0)), 6)
    3.547812
    """
    X = np.asarray(X, dtype=float)
    if np.any(X <= 0):
        raise InputError(
            f"the track span between the wheels has a chord X = {float(np.min(X)):.6g} m <= 0: "
            "the wheels are too close for the arc (eq. 4.15); increase wheel_spacing or reduce "
            "the sinkage")
    half = np.radians(0.5 * (np.asarray(rear_entry, float) + np.asarray(front_exit, float)))
    chord = np.hypot(X, Z)
    with np.errstate(divide="ignore"):
        return np.where(half > 0, chord / (2.0 * np.sin(np.where(half > 0, half, 1.0))), np.inf)


def exit_angle_ratio(entry, ratio=1.0 / 3.0):
    r"""Exit angle as a fixed fraction of the entry angle (the chapter's rule).

    Parameters
    ----------
    entry : array_like
        entry angle of the wheel [deg]
    ratio : float, optional
        exit / entry, in [0, 1]; the chapter takes 1/3 [-]

    Returns
    -------
    alpha_2 : ndarray
        exit angle [deg]

    Notes
    -----
    "By considering the effect of the track tension on soft terrain ... the
    exit angle was determined as one third of the entry angle" (section 4.4.3).

    Examples
    --------
    >>> float(exit_angle_ratio(24.0))
    8.0
    """
    q = check_range("exit_ratio", ratio, 0, 1)
    return q * np.asarray(entry, dtype=float)


def exit_angle_okello(front_entry, C):
    r"""Rear exit angle from the front entry angle (Okello et al. 1998, eq. 4.21).

    Parameters
    ----------
    front_entry : array_like
        entry angle alpha_1f of the front wheel [deg]
    C : float
        Okello's constant, in [0, 1] [-]

    Returns
    -------
    alpha_2r : ndarray
        exit angle of the rear wheel [deg]

    Notes
    -----
    .. math:: \alpha_{2r} = C\,\alpha_{1f}

    The chapter notes that no method to determine C was given.

    Examples
    --------
    >>> float(exit_angle_okello(24.0, 0.5))
    12.0
    """
    c = check_range("okello_C", C, 0, 1)
    return c * np.asarray(front_entry, dtype=float)


def exit_angle_karafiath(entry):
    r"""Exit angle by Karafiath and Nowatzki's rule (1978, pp. 386–387).

    Parameters
    ----------
    entry : array_like
        entry angle [deg]

    Returns
    -------
    alpha_2 : ndarray
        exit angle [deg]

    Notes
    -----
    10° for entry angles from 30° to 60° (and, by extension, above); below
    30° reduced by half the difference between the entry angle and 30°, so
    that it vanishes for entry angles of 10° and less:

    .. math:: \alpha_2 = \max\left(0, 10° - \tfrac12 \max(0, 30° - \alpha_1)\right)

    Examples
    --------
    >>> exit_angle_karafiath([5.0, 20.0, 45.0]).tolist()
    [0.0, 5.0, 10.0]
    """
    a = np.asarray(entry, dtype=float)
    return np.maximum(0.0, 10.0 - 0.5 * np.maximum(0.0, 30.0 - a))


def tilt_angle_rad(front_sinkage, rear_sinkage, length):
    r"""Tilt from the sinkages of two points a length apart, in radians, unchecked (eq. 4.17).

    :func:`tilt_angle` with ``check=False, radians=True``, the spelling the
    rigid track's solver (section 4.4.2) uses: its profile
    (:func:`trackcalc.equations.profiles.rigid_profile`) takes the tilt in
    radians, the two points are the ends of its contact, and their geometry
    was checked before the solver's loop.

    Parameters
    ----------
    front_sinkage, rear_sinkage : array_like
        sinkages z_f and z_r of the front and rear points [m]
    length : array_like
        distance L between the two points: the rigid contact length, or the
        wheel spacing [m]

    Returns
    -------
    beta : ndarray
        tilt angle, positive with the rear lower [rad]; NaN (with NumPy's
        invalid-value warning) where :math:`|z_r - z_f| > L`

    Notes
    -----
    .. math:: \beta = \sin^{-1}\left(\frac{z_r - z_f}{L}\right)

    Examples
    --------
    >>> round(float(tilt_angle_rad(0.02, 0.04, 1.2)), 9)
    0.016667438
    >>> bool(np.isclose(np.degrees(tilt_angle_rad(0.02, 0.04, 1.2)), tilt_angle(0.02, 0.04, 1.2)))
    True
    """
    return tilt_angle(front_sinkage, rear_sinkage, length, check=False, radians=True)
