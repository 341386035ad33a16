"""Idealised contact-pressure distributions and weight transfer (4.4.1).

The uniform distribution (eq. 4.3) and the trapezoid of eqs. 4.4–4.6 whose
centre of pressure follows the weight transfer of the drawbar pull.  When
the centre of pressure leaves the middle third of the contact the trapezoid
would need a negative end pressure; the distribution then becomes a triangle
over part of the contact (:func:`linear_contact`), continuous with the
trapezoid at the third points.

Notes
-----
Range of validity: a flat, horizontal contact of length L that does not tilt
(the assumption of eq. 4.4), with the pressure uniform across the width b.
The trapezoid of eqs. 4.4–4.6 holds only while the centre of pressure lies
in the middle third of the contact, L/3 <= x_cp <= 2L/3
(:func:`trapezoid_end_pressures` raises outside it); :func:`linear_contact`
takes any x_cp in (0, L), with the partial triangle beyond the third points
(docs/model.md, D7).  The weight transfer of :func:`centre_of_pressure` is
that of a vehicle in steady motion on level ground, pulling horizontally,
with the soil forces acting on the contact surface and no inertia force
(docs/model.md, D6); the chapter states it in words only [1]_.  These are the
idealised shapes of the chapter's Figure 4.2; pressures measured under
tracks, the prototype's included, are far from uniform [2]_ [3]_ [4]_.

References
----------
.. [1] Chapter IV of the thesis, section 4.4.1: eqs. 4.3–4.6, Figure 4.2,
   and the weight transfer described in its text.
.. [2] Wills (1963), as cited in the chapter: the distribution of the contact
   pressure influences the tractive effort.
.. [3] Wong, J. Y. (1989). *Terramechanics and Off-Road Vehicles*. Elsevier.
   Cited by the chapter for the non-uniform pressure under steel tracks.
.. [4] Yu and du Plessis (1997), as cited in the chapter: the prototype's
   contact pressure was not as uniform as designed.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..core.errors import InputError, check_range

__all__ = [
    "uniform_pressure",
    "multipeak_pressure",
    "centre_of_pressure",
    "trapezoid_end_pressures",
    "trapezoid_end_pressures_derivative",
    "trapezoid_pressure",
    "LinearContact",
    "linear_contact",
]


def uniform_pressure(weight, width, length):
    r"""Uniform ground pressure of a track (eq. 4.3).

    Parameters
    ----------
    weight : array_like
        vertical load W on one track, track weight included [N]
    width : array_like
        track width b [m]
    length : array_like
        contact length L [m]

    Returns
    -------
    p : ndarray
        ground pressure [Pa]

    Notes
    -----
    .. math:: p = \frac{W}{A} = \frac{W}{bL}

    Examples
    --------
    >>> float(uniform_pressure(12e3, 0.4, 1.5))
    20000.0
    """
    W = check_range("weight", weight, 0, unit="N")
    b = check_range("width", width, 0, lo_open=True, unit="m")
    L = check_range("contact_length", length, 0, lo_open=True, unit="m")
    return W / (b * L)


def multipeak_pressure(x, mean_pressure, length, spacings):
    r"""Wong's multi-peak pressure under a track on road wheels.

    Parameters
    ----------
    x : array_like
        distance from the front of the contact, in [0, L] [m]
    mean_pressure : array_like
        mean ground pressure :math:`\bar p = W_t/(bL)`, >= 0 [Pa]
    length : array_like
        contact length L, > 0 [m]
    spacings : array_like
        N, the number of road-wheel spacings (road wheels − 1), >= 1 [-]

    Returns
    -------
    p : ndarray
        ground pressure at x [Pa]

    Notes
    -----
    .. math:: p(x) = \bar p\left[1 + \cos\frac{2N\pi x}{L}\right]

    A peak of :math:`2\bar p` under each of the N + 1 road wheels, at both
    ends of the contact and every :math:`L/N` between, and zero pressure
    half-way between two wheels: the pressure of a track with road wheels
    and little tension, after Wong (*Theory of Ground Vehicles*, the
    multi-peak distribution of tracks). It integrates to :math:`\bar p L`
    over whole periods, so the track carries its load :math:`W_t`. With
    ``spacings = 1`` (front and rear wheels only) the pressure peaks at the
    two ends and vanishes in the middle.

    Examples
    --------
    >>> [round(float(v), 6) for v in multipeak_pressure([0.0, 0.375, 0.75, 1.5], 20e3, 1.5, 1)]
    [40000.0, 20000.0, 0.0, 40000.0]
    """
    L = check_range("contact_length", length, 0, lo_open=True, unit="m")
    N = check_range("spacings", spacings, 1)
    pbar = check_range("mean_pressure", mean_pressure, 0, unit="Pa")
    return pbar * (1.0 + np.cos(2.0 * np.pi * N * np.asarray(x, dtype=float) / L))


def centre_of_pressure(length, cg_ahead, drawbar_pull, drawbar_height, weight):
    r"""Centre of the normal load, from the front of the contact, with weight transfer.

    Parameters
    ----------
    length : array_like
        contact length L [m]
    cg_ahead : array_like
        distance e of the centre of gravity ahead of the middle of the contact [m]
    drawbar_pull : array_like
        drawbar pull F_h of the vehicle (negative when the vehicle is pushed) [N]
    drawbar_height : array_like
        height h of the hitch above the contact surface [m]
    weight : array_like
        vehicle weight W, > 0 [N]

    Returns
    -------
    x_cp : ndarray
        centre of pressure measured rearwards from the front of the contact [m]

    Notes
    -----
    Moments about the centre of pressure for the vehicle in steady motion:
    the weight acts a distance e ahead of the middle, the drawbar pull at a
    height h above the ground, where the thrust acts, so

    .. math:: x_{cp} = \frac{L}{2} - e + \frac{F_h h}{W}

    The chapter gives this weight transfer in words only (section 4.4.1);
    ``docs/model.md`` derives it (decision D6).

    Examples
    --------
    >>> round(float(centre_of_pressure(1.5, 0.1, 6e3, 0.4, 24e3)), 12)
    0.75
    """
    W = check_range("weight", weight, 0, lo_open=True, unit="N")
    L = np.asarray(length, dtype=float)
    return 0.5 * L - np.asarray(cg_ahead, float) + np.asarray(drawbar_pull, float) * (
        np.asarray(drawbar_height, float) / W)


def trapezoid_end_pressures(mean_pressure, centre_of_pressure, length, *, check=True):
    r"""Front and rear pressure of a trapezoid with a given centre (eqs. 4.4–4.6).

    Parameters
    ----------
    mean_pressure : array_like
        mean pressure :math:`\bar p = W/(bL)` (eq. 4.4) [Pa]
    centre_of_pressure : array_like
        centre of pressure x_cp from the front, in [L/3, 2L/3] [m]
    length : array_like
        contact length L [m]
    check : bool, optional
        check the arguments (default); ``False`` skips the checks, for a
        solver's inner loop that keeps the centre in the middle third itself [-]

    Returns
    -------
    p1, p2 : ndarray
        pressure at the front (x = 0) and at the rear (x = L) [Pa]

    Raises
    ------
    InputError
        if the centre of pressure lies outside the middle third, where one
        end pressure would be negative (use :func:`linear_contact`).

    Notes
    -----
    Load and moment of the straight line from p1 to p2:

    .. math:: \frac{p_1 + p_2}{2} = \bar p, \qquad
              p_1 = 2\bar p\left(2 - 3\frac{x_{cp}}{L}\right), \quad
              p_2 = 2\bar p\left(3\frac{x_{cp}}{L} - 1\right)

    Examples
    --------
    >>> [float(v) for v in trapezoid_end_pressures(20e3, 0.6, 1.5)]
    [32000.0, 8000.0]
    """
    L = (check_range("contact_length", length, 0, lo_open=True, unit="m") if check
         else np.asarray(length, dtype=float))
    u = np.asarray(centre_of_pressure, dtype=float) / L
    if check and np.any((u < 1 / 3 - 1e-12) | (u > 2 / 3 + 1e-12)):
        bad = float(np.asarray(centre_of_pressure, float).ravel()[
            np.argmax(np.abs(np.ravel(u) - 0.5))])
        raise InputError(
            f"centre_of_pressure = {bad:.6g} m is outside the middle third "
            f"[{float(np.min(L)) / 3:.6g}, {2 * float(np.max(L)) / 3:.6g}] m of the contact: "
            "a trapezoid would need a negative end pressure"
        )
    p = np.asarray(mean_pressure, dtype=float)
    return 2.0 * p * (2.0 - 3.0 * u), 2.0 * p * (3.0 * u - 1.0)


def trapezoid_end_pressures_derivative(mean_pressure, length):
    r"""Rate of change of the trapezoid's end pressures with its centre of pressure.

    Parameters
    ----------
    mean_pressure : array_like
        mean pressure :math:`\bar p = W/(bL)` (eq. 4.4) [Pa]
    length : array_like
        contact length L [m]

    Returns
    -------
    dp1, dp2 : ndarray
        :math:`dp_1/dx_{cp}` and :math:`dp_2/dx_{cp}` of
        :func:`trapezoid_end_pressures` [Pa/m]

    Notes
    -----
    The end pressures are linear in the centre of pressure, so

    .. math:: \frac{dp_1}{dx_{cp}} = -\frac{6\bar p}{L}, \qquad
              \frac{dp_2}{dx_{cp}} = \frac{6\bar p}{L}

    the same at every centre in the middle third (eqs. 4.4–4.6), the
    companion of :func:`trapezoid_end_pressures` for Newton steps.

    Examples
    --------
    >>> [float(v) for v in trapezoid_end_pressures_derivative(20e3, 1.5)]
    [-80000.0, 80000.0]
    """
    L = check_range("contact_length", length, 0, lo_open=True, unit="m")
    slope = 6.0 * np.asarray(mean_pressure, dtype=float) / L
    return -slope, slope


def trapezoid_pressure(x, p1, p2, length):
    r"""Pressure along a trapezoidal distribution (eqs. 4.5, 4.6).

    Parameters
    ----------
    x : array_like
        distance from the front of the contact, in [0, L] [m]
    p1, p2 : array_like
        pressure at the front and at the rear [Pa]
    length : array_like
        contact length L [m]

    Returns
    -------
    p : ndarray
        pressure at x [Pa]

    Notes
    -----
    .. math:: p(x) = p_1 + (p_2 - p_1)\frac{x}{L}

    Eq. 4.5 (front-heavy) and eq. 4.6 (rear-heavy) are this one line.

    Examples
    --------
    >>> float(trapezoid_pressure(0.75, 32e3, 8e3, 1.5))
    20000.0
    """
    L = np.asarray(length, dtype=float)
    p1 = np.asarray(p1, dtype=float)
    return p1 + (np.asarray(p2, dtype=float) - p1) * (np.asarray(x, dtype=float) / L)


class LinearContact(NamedTuple):
    """A straight-line pressure over the loaded part of a flat contact.

    Attributes: ``start`` and ``length`` of the loaded part, measured from the
    front of the track [m]; ``p_start`` and ``p_end`` the pressure at its two
    ends [Pa].
    """

    start: np.ndarray
    length: np.ndarray
    p_start: np.ndarray
    p_end: np.ndarray


def linear_contact(weight, width, length, centre_of_pressure):
    r"""Straight-line pressure with a given resultant and centre, partial contact allowed.

    Parameters
    ----------
    weight : array_like
        vertical load W on the track [N]
    width : array_like
        track width b [m]
    length : array_like
        contact length L [m]
    centre_of_pressure : array_like
        centre of pressure x_cp from the front, strictly inside (0, L) [m]

    Returns
    -------
    LinearContact
        loaded part and its end pressures [m, m, Pa, Pa]

    Raises
    ------
    InputError
        if the centre of pressure is not strictly inside the contact.

    Notes
    -----
    For :math:`L/3 \le x_{cp} \le 2L/3` this is the trapezoid of
    :func:`trapezoid_end_pressures`.  Beyond the rear third point the rear
    end carries a triangle of base :math:`c = 3(L - x_{cp})` and peak
    :math:`2W/(bc)`, the front of the track unloaded; beyond the front third
    point the mirror image, base :math:`c = 3 x_{cp}`.  Both are continuous
    with the trapezoid at the third points.

    Examples
    --------
    >>> lc = linear_contact(12e3, 0.4, 1.5, 1.25)
    >>> [round(float(v), 9) for v in lc]
    [0.75, 0.75, 0.0, 80000.0]
    """
    W = check_range("weight", weight, 0, unit="N")
    b = check_range("width", width, 0, lo_open=True, unit="m")
    L = check_range("contact_length", length, 0, lo_open=True, unit="m")
    xcp = np.asarray(centre_of_pressure, dtype=float)
    u = xcp / L
    if np.any(~np.isfinite(u) | (u <= 0) | (u >= 1)):
        bad = float(np.ravel(xcp)[np.argmax(np.abs(np.ravel(u) - 0.5))])
        raise InputError(
            f"centre_of_pressure = {bad:.6g} m is outside the contact (0, {float(np.max(L)):.6g}) m"
        )
    pbar = uniform_pressure(W, b, L)
    # the trapezoid where the centre is in the middle third (its other values unused)
    trap1, trap2 = trapezoid_end_pressures(pbar, xcp, L, check=False)
    u, pbar, L = np.broadcast_arrays(u, pbar, L)
    rear_tri = u > 2 / 3
    front_tri = u < 1 / 3
    c = np.where(rear_tri, 3.0 * (1.0 - u), np.where(front_tri, 3.0 * u, 1.0)) * L
    start = np.where(rear_tri, L - c, 0.0)
    peak = 2.0 * pbar * L / c
    p1 = np.where(rear_tri, 0.0, np.where(front_tri, peak, trap1))
    p2 = np.where(rear_tri, peak, np.where(front_tri, 0.0, trap2))
    return LinearContact(start=start, length=c, p_start=p1, p_end=p2)
