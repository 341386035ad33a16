r"""Pressure–sinkage fits: Bekker's moduli and exponent from plate records (section 4.3).

Plate sinkage tests give Bekker's moduli :math:`k_c`, :math:`k_\phi` and
the exponent :math:`n` (eq. 2.1): :func:`fit_pressure_sinkage` fits
:math:`p = k z^n` to one plate (nonlinear least squares, or Wong's
weighted log-linear fit), :func:`fit_bekker` fits :math:`k_c`,
:math:`k_\phi` and one n jointly over plates of several sizes,
:func:`bekker_two_plate` is the closed form for two sizes, and
:func:`fit_sinkage` does all of it for a set of plate records
(:class:`SinkageFit` of :class:`PlateFit`).  Every fit returns a
:class:`~trackcalc.fitting.statistics.FitResult`; the Jacobians are the
derivatives of the law, :func:`trackcalc.equations.soil.bekker_pressure_gradient`.

Notes
-----
Range of validity: the fitted parameters describe the soil over the plate
sizes and sinkages of the records, and nothing beyond them; the plates
should be of the size of the loaded area they stand for (the track width)
[1]_ [2]_ [4]_.  In Bekker's law b is the smaller side of a rectangular
plate and the radius of a circular one.  :math:`k_c` and :math:`k_\phi`
need plates of two or more sizes, and are the better determined the wider
the spread of 1/b.  Sinkage must be positive (and the pressure too, for the
log-linear fit).  An exponent outside 0.11–1.6, the range of Wong's
Table 2.3 [2]_, is warned of.  Wong's log-linear fit weights the logarithms
to match the least squares of the pressure [3]_.

References
----------
.. [1] Bekker, M. G. (1956). *Theory of Land Locomotion*. University of
   Michigan Press.
.. [2] Wong, J. Y. (2008). *Theory of Ground Vehicles*, 4th ed. Wiley,
   chapter 2: the bevameter technique, section 2.4 (the two-plate method),
   Table 2.3 (the range of n).
.. [3] Wong, J. Y. (1980). Data processing methodology in the
   characterization of the mechanical properties of terrain.
   *J. Terramechanics* 17(1), 13–41: the weighted least squares of the
   pressure–sinkage parameters.
.. [4] Chapter IV of the thesis, section 4.3: eq. 2.1; its procedure is
   that of Wong (1989, 1993) and Upadhyaya (1994; "Upadayaya" in the
   chapter), as cited there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError, check_finite, check_range
from ..equations.soil import bekker_pressure, bekker_pressure_gradient
from .statistics import (
    FitResult,
    check_confidence,
    fit_statistics,
    label_prefix,
    solve_least_squares,
    warn_implausible,
)

__all__ = [
    "PlateFit",
    "SinkageFit",
    "SOIL_N_RANGE",
    "fit_pressure_sinkage",
    "fit_bekker",
    "bekker_two_plate",
    "fit_sinkage",
]

#: Range of the exponent n in Wong (2008) Table 2.3 (heavy clay 0.11 ... snow 1.6);
#: a fitted n outside it gets a warning [-].
SOIL_N_RANGE = (0.11, 1.6)


def _plate_curve(params, sinkage):
    # Bekker's law (eq. 2.1) for one plate, whose combined modulus k = k_c/b + k_phi
    # is the fitted constant: written as k_c = 0, k_phi = k, b = 1 m.
    k, n = params
    return bekker_pressure(sinkage, 0.0, k, n, 1.0)


def _plate_gradient(params, sinkage):
    # d p / d (k, n): the law's k_phi and n derivatives with k_c = 0, k_phi = k, b = 1 m
    k, n = params
    _, d_k, d_n = bekker_pressure_gradient(sinkage, 0.0, k, n, 1.0, check=False)
    return np.stack([d_k, d_n], axis=-1)


def _check_n(n, label, messages):
    lo, hi = SOIL_N_RANGE
    if not lo * (1 - 1e-6) <= n <= hi * (1 + 1e-6):  # a table's edge value fits to round-off
        messages.append(f"{label_prefix(label)}n = {n:.4g} is outside the range seen in soils, "
                        f"{lo:g} to {hi:g} (Wong 2008, Table 2.3)")


def _sinkage_data(sinkage, pressure, positive_pressure):
    z = check_range("sinkage", sinkage, 0, lo_open=True, unit="m").ravel()
    if positive_pressure:
        p = check_range("pressure", pressure, 0, lo_open=True, unit="Pa").ravel()
    else:
        p = check_finite("pressure", pressure).ravel()
    if z.shape != p.shape:
        raise InputError(f"sinkage ({z.size} values) and pressure ({p.size} values) must have "
                         "the same length")
    return z, p


def _log_linear(z, p, groups=None):
    """Wong's weighted log-linear fit: minimise sum p^2 (ln p - ln k_g - n ln z)^2.

    ``groups`` (integer codes) gives each point its own ln k; returns the
    coefficients (ln k per group, then n), the weighted design and the
    weighted response.
    """
    groups = np.zeros(z.size, dtype=int) if groups is None else groups
    n_groups = int(groups.max()) + 1
    design = np.zeros((z.size, n_groups + 1))
    design[np.arange(z.size), groups] = 1.0
    design[:, -1] = np.log(z)
    w = p  # square root of the weight p^2
    a = design * w[:, None]
    b = np.log(p) * w
    coef, *_ = np.linalg.lstsq(a, b, rcond=None)
    return coef, a, b


def fit_pressure_sinkage(sinkage, pressure, method="nls", n=None, confidence=0.95, label=""):
    r"""Fit :math:`p = k z^n` to one plate's pressure–sinkage record (eq. 2.1).

    Parameters
    ----------
    sinkage : array_like
        plate sinkage z > 0 [m]
    pressure : array_like
        plate pressure p at each sinkage; > 0 for ``method="log"`` [Pa]
    method : {"nls", "log"}, optional
        ``"nls"``: nonlinear least squares on the pressure; ``"log"``:
        Wong's weighted log-linear fit [-]
    n : float, optional
        a known exponent: fit k alone (``"nls"`` only) [-]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    label : str, optional
        name of the plate, for messages [-]

    Returns
    -------
    FitResult
        parameters ``k`` [N/m^(n+2)] (the plate's combined modulus
        :math:`k_c/b + k_\phi`) and ``n`` [-] (``k`` alone when ``n`` is
        given); statistics on the pressure [Pa]; ``soil`` is empty

    Raises
    ------
    InputError
        for a non-positive sinkage (or pressure, with ``"log"``), arrays of
        different lengths, or fewer points than parameters.

    Warns
    -----
    FitWarning
        no degree of freedom; n outside :data:`SOIL_N_RANGE`.

    Notes
    -----
    Bekker's law for one plate of width b (eq. 2.1):

    .. math:: p = k z^n, \qquad k = \frac{k_c}{b} + k_\phi

    ``"nls"`` minimises :math:`\sum (p_i - k z_i^n)^2` (Levenberg–Marquardt,
    started from the ``"log"`` solution).  ``"log"`` is the weighted
    least-squares method of Wong (2008, after Wong 1980): it fits the straight
    line :math:`\ln p = \ln k + n \ln z` with weights :math:`p_i^2`, which
    makes each term :math:`p_i^2 (\ln p_i - \ln k - n\ln z_i)^2 \approx
    (p_i - k z_i^n)^2` near the solution, so that the points of large
    pressure are not discounted as in an unweighted log fit.  Its standard
    errors are those of the weighted linear problem (for ``k`` by the delta
    method, with the interval :math:`\exp(\ln k \pm t\,s_{\ln k})`); R² and
    RMSE are on the pressure for both methods.  With ``n`` given, k is the
    linear least-squares :math:`\sum p_i z_i^n / \sum z_i^{2n}`.

    Examples
    --------
    A noise-free record of k = 1.6 MN/m^(n+2), n = 0.7:

    >>> import numpy as np
    >>> z = np.array([0.01, 0.02, 0.04, 0.06, 0.08])
    >>> fit = fit_pressure_sinkage(z, 1.6e6 * z**0.7)
    >>> round(fit["k"]), round(fit["n"], 9), round(fit.r_squared, 9)
    (1600000, 0.7, 1.0)
    >>> round(fit_pressure_sinkage(z, 1.6e6 * z**0.7, method="log")["n"], 9)
    0.7
    """
    confidence = check_confidence(confidence)
    if method not in ("nls", "log"):
        raise InputError(f"method = {method!r} is not one of 'nls', 'log'")
    z, p = _sinkage_data(sinkage, pressure, positive_pressure=(method == "log"))
    messages = []
    if n is not None:
        if method != "nls":
            raise InputError("a fixed n needs method = 'nls'")
        n = float(check_range("n", n, 0, lo_open=True))
        if z.size < 1:
            raise InputError(f"{label_prefix(label)}no points to fit")
        zn = z**n
        k = float(zn @ p / (zn @ zn))
        fitted = _plate_curve((k, n), z)

        def gradient(x, s):  # d p / d k alone
            return _plate_gradient((x[0], n), s)[..., :1]

        return fit_statistics(
            f"p = k z^n with n = {n:.6g} fixed (eq. 2.1)", ("k",), ("N/m^(n+2)",), [k],
            gradient([k], z), p, fitted, confidence, label, messages, "Pa",
            predict=lambda x, s: _plate_curve((x[0], n), s), gradient=gradient)
    if z.size < 2:
        raise InputError(f"{label_prefix(label)}{z.size} point(s) cannot determine k and n: "
                         "a plate record needs two or more")
    if np.unique(z).size < 2:
        raise InputError(f"{label_prefix(label)}all points have the same sinkage: k and n "
                         "need two or more sinkages")
    if np.any(p <= 0):
        # the log fit that starts the iteration needs positive pressure
        good = p > 0
        if np.unique(z[good]).size < 2:
            raise InputError(f"{label_prefix(label)}fewer than two positive pressures")
        coef, _, _ = _log_linear(z[good], p[good])
    else:
        coef, a, b = _log_linear(z, p)
    k0, n0 = float(np.exp(coef[0])), float(coef[1])
    if method == "log":
        fitted = _plate_curve((k0, n0), z) if n0 > 0 else k0 * z**n0
        ssr_w = float(np.sum((b - a @ coef) ** 2))
        _check_n(n0, label, messages)
        # covariance of (ln k, n), carried to (k, n) by the delta method
        jac = a * np.array([1.0 / k0, 1.0])  # d/dk of ln k is 1/k
        return fit_statistics(
            "p = k z^n, Wong's weighted log-linear fit (eq. 2.1)", ("k", "n"),
            ("N/m^(n+2)", "-"), [k0, n0], jac, p, fitted, confidence, label, messages, "Pa",
            ssr_weighted=ssr_w, predict=_plate_curve, gradient=_plate_gradient,
            log_interval=("k",))
    if n0 <= 0:
        n0 = 0.5
    x = solve_least_squares(lambda x: _plate_curve(x, z), lambda x: _plate_gradient(x, z),
                            [k0, n0], [True, True], p, f"{label_prefix(label)}p = k z^n")
    _check_n(x[1], label, messages)
    return fit_statistics(
        "p = k z^n, nonlinear least squares (eq. 2.1)", ("k", "n"), ("N/m^(n+2)", "-"), x,
        _plate_gradient(x, z), p, _plate_curve(x, z), confidence, label, messages, "Pa",
        predict=_plate_curve, gradient=_plate_gradient)


def _bekker_curve(params, sinkage, width):
    k_c, k_phi, n = params
    return bekker_pressure(sinkage, k_c, k_phi, n, width)


def _bekker_gradient(params, sinkage, width):
    k_c, k_phi, n = params
    return np.stack(bekker_pressure_gradient(sinkage, k_c, k_phi, n, width, check=False),
                    axis=-1)


def bekker_two_plate(width_1, k_1, width_2, k_2):
    r"""Bekker's moduli from the combined moduli of two plate sizes (eq. 2.1).

    Parameters
    ----------
    width_1, width_2 : array_like
        smaller side (rectangle) or radius (circle) of the two plates,
        different [m]
    k_1, k_2 : array_like
        combined moduli :math:`k_i = k_c/b_i + k_\phi` fitted to each plate
        with one common exponent n [N/m^(n+2)]

    Returns
    -------
    k_c : ndarray
        cohesive modulus [N/m^(n+1)]
    k_phi : ndarray
        frictional modulus [N/m^(n+2)]

    Raises
    ------
    InputError
        for a non-positive or equal pair of widths.

    Notes
    -----
    Solving :math:`k_i = k_c/b_i + k_\phi` for the two plates:

    .. math::

        k_c = \frac{(k_1 - k_2)\, b_1 b_2}{b_2 - b_1}, \qquad
        k_\phi = \frac{k_2 b_2 - k_1 b_1}{b_2 - b_1}

    (Bekker 1956; Wong 2008, section 2.4).  The closed form assumes one n
    for both plates; :func:`fit_bekker` fits the three parameters jointly
    over any number of plates, which on two plates gives the same k_c and
    k_phi as this formula applied to fits of each plate at the joint n.  A
    near-zero or negative k_c can come out of real data; it is returned as
    it is.

    Examples
    --------
    Plates of 50 and 100 mm on Wong's sandy loam (LLL, 15 %), k_c = 5.27,
    k_phi = 1515.04 (kN units):

    >>> k1, k2 = 5.27e3 / 0.05 + 1515.04e3, 5.27e3 / 0.1 + 1515.04e3
    >>> k_c, k_phi = bekker_two_plate(0.05, k1, 0.1, k2)
    >>> round(float(k_c), 6), round(float(k_phi), 6)
    (5270.0, 1515040.0)
    """
    b1 = check_range("width_1", width_1, 0, lo_open=True, unit="m")
    b2 = check_range("width_2", width_2, 0, lo_open=True, unit="m")
    if np.any(b1 == b2):
        raise InputError(f"width_1 = width_2 = {np.ravel(b1)[0]:.6g} m: the two plates must "
                         "differ in size")
    k1 = check_finite("k_1", k_1)
    k2 = check_finite("k_2", k_2)
    k_c = (k1 - k2) * b1 * b2 / (b2 - b1)
    k_phi = (k2 * b2 - k1 * b1) / (b2 - b1)
    return k_c, k_phi


def fit_bekker(sinkage, pressure, width, confidence=0.95, label=""):
    r"""Fit :math:`k_c`, :math:`k_\phi` and one common n jointly over plates of several sizes.

    Parameters
    ----------
    sinkage : array_like
        sinkage of each point, > 0 [m]
    pressure : array_like
        pressure of each point [Pa]
    width : array_like
        Bekker's b of the plate of each point: the smaller side of a
        rectangular plate, the radius of a circular one; two or more
        different values [m]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    label : str, optional
        name of the data set, for messages [-]

    Returns
    -------
    FitResult
        parameters ``k_c`` [N/m^(n+1)], ``k_phi`` [N/m^(n+2)], ``n`` [-];
        ``soil`` holds all three; :meth:`FitResult.predict` takes
        ``(sinkage, width)``

    Raises
    ------
    InputError
        for fewer than two plate sizes, a non-positive sinkage or width, or
        fewer points than parameters.

    Warns
    -----
    FitWarning
        a negative k_c or k_phi (reported, never clipped); n outside
        :data:`SOIL_N_RANGE`; no degree of freedom.

    Notes
    -----
    Nonlinear least squares on the pressure of all plates at once, with
    Bekker's law (eq. 2.1, :func:`trackcalc.equations.soil.bekker_pressure`):

    .. math:: \min_{k_c, k_\phi, n} \sum_{i}
              \left(p_i - \left(\frac{k_c}{b_i} + k_\phi\right) z_i^n\right)^2

    started from Wong's weighted log-linear fit with one n and one ln k per
    plate size, and the least-squares line of those k against 1/b.
    Standard errors from the Jacobian J at the solution,
    :math:`C = s^2 (J^T J)^{-1}`, :math:`s^2 = SS_{res}/(N-3)`; intervals
    :math:`\hat\theta \pm t_{N-3}\,\sigma_\theta`.  On two plate sizes the
    result equals :func:`bekker_two_plate` of the plates' moduli at the
    joint n (a reparametrisation of the same least-squares problem).

    Examples
    --------
    >>> import numpy as np
    >>> z = np.tile([0.01, 0.02, 0.04, 0.08], 2)
    >>> b = np.repeat([0.05, 0.1], 4)
    >>> p = (5.27e3 / b + 1515.04e3) * z**0.7
    >>> fit = fit_bekker(z, p, b)
    >>> round(fit["k_c"], 4), round(fit["k_phi"], 2), round(fit["n"], 9)
    (5270.0, 1515040.0, 0.7)
    """
    confidence = check_confidence(confidence)
    z, p = _sinkage_data(sinkage, pressure, positive_pressure=False)
    b = check_range("width", width, 0, lo_open=True, unit="m")
    b = np.broadcast_to(b, z.shape).astype(float)
    sizes, groups = np.unique(b, return_inverse=True)
    if sizes.size < 2:
        raise InputError(f"{label_prefix(label)}only one plate size (b = {sizes[0]:.6g} m): "
                         "k_c and k_phi need plates of two or more sizes")
    if z.size < 3:
        raise InputError(f"{label_prefix(label)}{z.size} points cannot determine k_c, k_phi and n")
    good = p > 0
    coef, _, _ = _log_linear(z[good], p[good], np.unique(groups[good], return_inverse=True)[1])
    if np.unique(groups[good]).size == sizes.size:
        k_i, n0 = np.exp(coef[:-1]), float(coef[-1])
        slope, intercept = np.polyfit(1.0 / sizes, k_i, 1)
    else:  # a plate without positive pressure: start from a plain guess
        n0, slope, intercept = 1.0, 0.0, float(np.median(p / z))
    if n0 <= 0:
        n0 = 0.5
    if slope == 0.0:
        slope = 1e-3 * max(abs(intercept), 1.0)
    if intercept == 0.0:
        intercept = 1e-3 * max(abs(slope), 1.0)

    def model(x):
        try:
            return _bekker_curve(x, z, b)
        except InputError:  # k_c/b + k_phi <= 0 on a trial step: no pressure at all
            return np.zeros_like(z)

    x = solve_least_squares(model, lambda x: _bekker_gradient(x, z, b), [slope, intercept, n0],
                            [False, False, True], p,
                            f"{label_prefix(label)}p = (k_c/b + k_phi) z^n")
    messages = []
    if x[0] < 0:
        messages.append(f"{label_prefix(label)}k_c = {x[0]:.6g} N/m^(n+1) is negative (reported as "
                        "fitted, not clipped): the plates barely differ, or k_c is near zero")
    if x[1] < 0:
        messages.append(f"{label_prefix(label)}k_phi = {x[1]:.6g} N/m^(n+2) is negative (reported "
                        "as fitted, not clipped)")
    _check_n(x[2], label, messages)
    soil = {"k_c": float(x[0]), "k_phi": float(x[1]), "n": float(x[2])}
    return fit_statistics(
        "p = (k_c/b + k_phi) z^n, joint nonlinear least squares (eq. 2.1)",
        ("k_c", "k_phi", "n"), ("N/m^(n+1)", "N/m^(n+2)", "-"), x, _bekker_gradient(x, z, b),
        p, _bekker_curve(x, z, b), confidence, label, messages, "Pa", soil=soil,
        predict=_bekker_curve, gradient=_bekker_gradient)


@dataclass(frozen=True, eq=False)
class PlateFit:
    """Fits of one plate: nonlinear least squares and Wong's weighted log-linear fit.

    Attributes: ``label`` of the plate, its Bekker ``width`` b [m], ``nls``
    and ``log`` (:class:`FitResult` with ``k``, ``n``).
    """

    label: str
    width: float
    nls: FitResult
    log: FitResult


@dataclass(frozen=True, eq=False)
class SinkageFit:
    """Pressure–sinkage fits of a set of plates.

    Attributes
    ----------
    plates : dict of str to PlateFit
        each plate's own fits, in the order the plates first appear
    joint : FitResult or None
        :func:`fit_bekker` over all plates (None when not asked for)
    two_plate : dict or None
        with exactly two plate sizes: ``k_c``, ``k_phi`` of
        :func:`bekker_two_plate` applied to each size's k fitted at the joint
        n (the check of MODEL-NOTES); None otherwise
    soil : dict
        ``k_c``, ``k_phi``, ``n`` of the joint fit, SI (empty without it)
    """

    plates: dict
    joint: FitResult | None
    two_plate: dict | None
    soil: dict


def fit_sinkage(plate, sinkage, pressure, width, joint=True, confidence=0.95, hint=None):
    """Fit every plate of a bevameter data set, then k_c, k_phi, n jointly (eq. 2.1).

    Parameters
    ----------
    plate : array_like of str
        plate label of each point [-]
    sinkage : array_like
        sinkage of each point, > 0 [m]
    pressure : array_like
        pressure of each point, > 0 [Pa]
    width : array_like
        Bekker's b of each point's plate (smaller side, or radius) [m]
    joint : bool, optional
        also fit k_c, k_phi, n jointly (needs two or more plate sizes) [-]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    hint : callable, optional
        ``hint(key, value)``: a sentence for the warning of an implausible
        fitted value (:func:`~trackcalc.fitting.statistics.warn_implausible`),
        or None; the record readers name the column unit that would make it
        real [-]

    Returns
    -------
    SinkageFit

    Warns
    -----
    PlausibilityWarning
        for a fitted k_phi or n far outside real soils (the registry's typical
        span): pressures in kPa in a ``pressure_Pa`` column give a k_phi a
        thousand times too small, with a fine R².
    FitWarning
        as the fits of each plate and :func:`fit_bekker`.

    Raises
    ------
    InputError
        for a plate whose points do not share one width, or (with
        ``joint``) fewer than two plate sizes.

    Notes
    -----
    Each plate gets :func:`fit_pressure_sinkage` by both methods (eq. 2.1
    per plate, :math:`p = k z^n`); then :func:`fit_bekker` fits
    :math:`p = (k_c/b + k_\\phi) z^n` over all points.  With exactly two
    plate sizes, :attr:`SinkageFit.two_plate` applies the closed form of
    :func:`bekker_two_plate` to each size's k fitted at the joint n, which
    reproduces the joint k_c and k_phi (MODEL-NOTES, "Bevameter plates").

    Examples
    --------
    >>> import numpy as np
    >>> z = np.tile([0.01, 0.02, 0.04, 0.08], 2)
    >>> b = np.repeat([0.05, 0.1], 4)
    >>> fits = fit_sinkage(np.repeat(["A", "B"], 4), z, (5.27e3 / b + 1515.04e3) * z**0.7, b)
    >>> list(fits.plates), round(fits.soil["n"], 9), round(fits.two_plate["k_c"], 4)
    (['A', 'B'], 0.7, 5270.0)
    """
    labels = np.asarray(plate).astype(str).ravel()
    z, p = _sinkage_data(sinkage, pressure, positive_pressure=True)
    b = np.broadcast_to(check_range("width", width, 0, lo_open=True, unit="m"), z.shape)
    if labels.shape != z.shape:
        raise InputError(f"plate ({labels.size} labels) and sinkage ({z.size} values) must "
                         "have the same length")
    order = list(dict.fromkeys(labels.tolist()))
    plates = {}
    for name in order:
        sel = labels == name
        widths = np.unique(b[sel])
        if widths.size != 1:
            raise InputError(f"plate {name!r} has points of {widths.size} different widths")
        lab = f"plate {name!r} (b = {1e3 * widths[0]:.6g} mm)"
        plates[name] = PlateFit(name, float(widths[0]),
                                fit_pressure_sinkage(z[sel], p[sel], "nls", None, confidence, lab),
                                fit_pressure_sinkage(z[sel], p[sel], "log", None, confidence, lab))
    if not joint:
        return SinkageFit(plates, None, None, {})
    result = fit_bekker(z, p, b, confidence, label="all plates")
    two = None
    sizes = np.unique(b)
    if sizes.size == 2:
        n = result["n"]
        ks = []
        for size in sizes:
            sel = b == size
            zn = z[sel] ** n
            ks.append(float(zn @ p[sel] / (zn @ zn)))  # fit_pressure_sinkage(..., n=n)
        k_c, k_phi = bekker_two_plate(sizes[0], ks[0], sizes[1], ks[1])
        two = {"k_c": float(k_c), "k_phi": float(k_phi), "n": float(n)}
    warn_implausible(result.soil, hint=hint)
    return SinkageFit(plates, result, two, dict(result.soil))
