r"""Quadrature rules of the contact integrals: graded Gauss–Legendre panels, end-singular weights.

Every track model integrates its contact stresses
(:func:`trackcalc.equations.contact.integrate_contact_stresses`) on nodes
and weights on [0, 1] from this module, mapped onto the loaded length: the
flat models on :func:`graded_nodes`, the rigid and flexible models on
:func:`graded_rule`, graded as deep as :func:`grading_levels` (and
:func:`profile_levels`) say.

The shear factor :math:`1 - e^{-j/K}` varies on the length scale ``K / i``,
which can be a thousandth of the contact length at high slip.  Nodes are
therefore Gauss–Legendre on panels graded geometrically (ratio 2) towards
the start of contact.  On a panel ``[x0, 2 x0]`` the exponential has either
decayed (``x0 >> K/i``) or is resolved (``x0 ~ K/i``), so a 16-point rule is
exact to round-off for every slip, and polynomial pressures are integrated
exactly.  The grading depth is set from the largest value of ``L/K`` the
profile must resolve.

Where the contact begins or ends at the soil surface (a wheel entering the
soil, a track end lifted out of it), the sinkage vanishes linearly and
Bekker's pressure ``k z^n`` behaves like ``s^n``: not smooth.  The panel that
touches such an end then carries a Gauss–Jacobi rule with the weight
``s^n`` for every term proportional to the pressure (``pressure_weights``),
so that ``p / s^n`` — smooth — is what the rule sees; the other terms use
interpolatory weights on the same nodes (:func:`graded_rule`).

Notes
-----
Range of validity: the rules are exact to round-off for integrands
polynomial along each panel (to degree 31) times the shear factor
:math:`1 - e^{-j/K}` of eq. 4.2, for every slip on lengths up to the
:math:`L/K` the grading depth was set for, and, with the end weights of
:func:`graded_rule`, for pressures that behave like :math:`s^n` at an end of
contact; other integrands are integrated to the accuracy of the 16-point
rule on each panel.  ``tests/equations/test_contact.py`` checks them against closed
forms [1]_.

References
----------
.. [1] Chapter IV of the thesis, sections 4.4.1–4.4.3, and docs/model.md,
   section 3.4 ("Quadrature"): why the graded rule is exact to round-off
   for the shear factor of eq. 4.2 at every slip.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError, check_range

__all__ = [
    "GAUSS_ORDER",
    "graded_nodes",
    "graded_rule",
    "grading_levels",
    "profile_levels",
]

#: Gauss–Legendre points per panel.
GAUSS_ORDER = 16

_GL_T, _GL_W = np.polynomial.legendre.leggauss(GAUSS_ORDER)


def grading_levels(length_over_K):
    """Number of geometric panels needed to resolve ``exp(-j/K)`` on a length.

    Parameters
    ----------
    length_over_K : float
        largest ratio of the length to grade (the contact, or the longest
        stretch over which j grows at the rate of the slip) to the
        deformation modulus [-]

    Returns
    -------
    levels : int
        panels so that the first one spans at most 8 K [-]

    Notes
    -----
    On a panel ``[x0, 2 x0]`` the 16-point rule integrates ``exp(-a x)`` with
    a relative error below 1e-20 for every ``a x0``; only the first panel
    ``[0, h]`` needs ``a h`` small, and ``a h <= 8`` keeps its error at
    round-off (``tests/equations/test_contact.py`` checks the closed forms).

    Examples
    --------
    >>> grading_levels(100.0), grading_levels(1500.0)
    (5, 9)
    """
    r = float(np.max(check_range("length / K", length_over_K, 0, lo_open=True)))
    return int(np.clip(np.ceil(np.log2(max(r, 1.0) / 8.0)) + 1, 2, 60))


def graded_nodes(levels, grade_start=True, grade_end=False, max_panel=None):
    """Gauss–Legendre nodes and weights on [0, 1], panels graded towards the ends.

    Parameters
    ----------
    levels : int
        number of geometric panels (ratio 2) towards each graded end [-]
    grade_start, grade_end : bool
        grade towards 0, towards 1, or both (then the halves are graded) [-]
    max_panel : float, optional
        widest panel, in (0, 1]: a graded panel wider than it is split into
        equal panels no wider (so that a pressure with a period of that
        length, Wong's multi-peak pressure under road wheels, has at most
        one period on a panel); default None: the graded panels alone [-]

    Returns
    -------
    t, w : ndarray
        nodes and weights, ``w.sum() == 1`` to round-off [-]

    Examples
    --------
    >>> t, w = graded_nodes(4)
    >>> t.size, round(float(w.sum()), 15), round(float(np.sum(w * t**3)), 15)
    (64, 1.0, 0.25)
    >>> graded_nodes(4, max_panel=0.25)[0].size  # [0.5, 1] split in two
    80
    """
    levels = int(levels)
    if levels < 1:
        raise InputError(f"levels = {levels} must be a whole number >= 1")
    if max_panel is not None:
        check_range("max_panel", max_panel, 0, 1, lo_open=True)
    if grade_start and grade_end:
        if max_panel is not None:  # the halves, each on [0, 1], take twice the width
            t1, w1 = graded_nodes(levels, True, False, min(1.0, 2.0 * max_panel))
        else:
            t1, w1 = graded_nodes(levels, True, False)
        t = np.concatenate([0.5 * t1, 1.0 - 0.5 * t1[::-1]])
        w = np.concatenate([0.5 * w1, 0.5 * w1[::-1]])
        return t, w
    if not (grade_start or grade_end):
        edges = np.array([0.0, 1.0])
    else:
        edges = np.concatenate([[0.0], 2.0 ** -np.arange(levels - 1, -1, -1.0)])
    if max_panel is not None:
        parts = np.ceil(np.diff(edges) / max_panel * (1.0 - 1e-12)).astype(int)
        if np.any(parts > 1):
            edges = np.concatenate([np.linspace(a, b, k + 1)[:-1] for a, b, k in
                                    zip(edges[:-1], edges[1:], parts, strict=True)]
                                   + [edges[-1:]])
    a, b = edges[:-1, None], edges[1:, None]
    t = (0.5 * (b - a) * _GL_T + 0.5 * (b + a)).ravel()
    w = (0.5 * (b - a) * _GL_W).ravel()
    if grade_end and not grade_start:
        t, w = 1.0 - t[::-1], w[::-1]
    return t, w


def _interpolatory_weights(x):
    """Weights on [-1, 1] exact for polynomials of degree < len(x) at nodes x."""
    V = np.polynomial.legendre.legvander(x, x.size - 1)
    rhs = np.zeros(x.size)
    rhs[0] = 2.0
    return np.linalg.solve(V.T, rhs)


def graded_rule(levels, power=0.0, both=False):
    """Nodes on [0, 1] graded towards 0, with weights for pressures that vanish at an end.

    The panels are those of :func:`graded_nodes` (ratio 2 towards 0).  The
    first panel carries Gauss–Jacobi nodes for the weight ``t^power`` and the
    last one nodes for ``(1 - t)^power``, so that a pressure behaving like
    ``distance^power`` at either end is integrated to round-off.

    Parameters
    ----------
    levels : int
        number of geometric panels, >= 2 [-]
    power : float
        exponent n of the pressure near an end where the sinkage vanishes
        linearly (Bekker's n) [-]
    both : bool
        grade towards both ends (each half graded towards its outer end) [-]

    Returns
    -------
    t : ndarray
        nodes [-]
    w : ndarray
        weights for smooth integrands (Gauss–Legendre inside, interpolatory
        on the two end panels) [-]
    w_start, w_end : ndarray
        weights for integrands that behave like ``t^power`` near 0, or like
        ``(1 - t)^power`` near 1, given by their values [-]

    Examples
    --------
    ``int_0^1 t^0.7 cos(t) dt`` to round-off:

    >>> t, w, w0, w1 = graded_rule(6, 0.7)
    >>> round(float(np.sum(w0 * t**0.7 * np.cos(t))), 14), round(float(w.sum()), 14)
    (0.46023225878567, 1.0)
    """
    from scipy.special import roots_jacobi

    if both:
        ta, wa, w0a, _ = graded_rule(levels, power)
        half = 0.5
        return (np.concatenate([half * ta, 1.0 - half * ta[::-1]]),
                np.concatenate([half * wa, half * wa[::-1]]),
                np.concatenate([half * w0a, half * wa[::-1]]),
                np.concatenate([half * wa, half * w0a[::-1]]))
    levels = max(int(levels), 2)
    t, w = graded_nodes(levels, True, False)
    t, w = t.copy(), w.copy()
    w0, w1 = w.copy(), w.copy()
    n = GAUSS_ORDER
    xa, wa = roots_jacobi(n, 0.0, float(power))  # weight (1 + x)^power: singular at -1
    xb, wb = roots_jacobi(n, float(power), 0.0)  # weight (1 - x)^power: singular at +1
    h = 2.0 ** -(levels - 1)
    # first panel [0, h]
    t[:n] = 0.5 * h * (1.0 + xa)
    w[:n] = 0.5 * h * _interpolatory_weights(xa)
    w1[:n] = w[:n]
    w0[:n] = (0.5 * h) ** (1.0 + power) * wa / t[:n] ** power
    # last panel [1/2, 1]
    t[-n:] = 0.75 + 0.25 * xb
    w[-n:] = 0.25 * _interpolatory_weights(xb)
    w0[-n:] = w[-n:]
    w1[-n:] = 0.25 ** (1.0 + power) * wb / (1.0 - t[-n:]) ** power
    return t, w, w0, w1


def profile_levels(length_over_K, both=False):
    """Grading depth of a contact's reference rule (:func:`graded_rule`) from its length over K.

    Parameters
    ----------
    length_over_K : float
        length over which the shear displacement grows at the slip's rate
        (the rigid contact length, the flexible track's front arc), over the
        deformation modulus K [-]
    both : bool, default False
        the rule grades both ends of each interval (the flexible track) [-]

    Returns
    -------
    int or tuple of int
        ``grading_levels(length_over_K)``; with ``both``, a pair: that depth,
        for the interval over which j grows at the slip's rate, and one level
        less, at least 2, for the other intervals (beyond it j is large or
        grows slowly) [-]

    Examples
    --------
    >>> profile_levels(60.0), profile_levels(60.0, both=True), profile_levels(1.0, both=True)
    (4, (4, 3), (2, 2))
    """
    levels = grading_levels(length_over_K)
    if not both:
        return levels
    return levels, max(2, levels - 1)
