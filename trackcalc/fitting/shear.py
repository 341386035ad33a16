r"""Shear and friction fits: K, the peak stresses and the Coulomb line (section 4.2).

Shear tests at several normal pressures give the deformation modulus
:math:`K` and the peak stress of each record (eqs. 2.6, 4.2,
:func:`fit_shear_curve`) and, through the peaks, the Coulomb line
(:func:`fit_coulomb_line`): :math:`c, \phi` for soil on soil (steel
grousers, eq. 2.11) or :math:`c_a, \delta` for rubber on soil (eq. 4.1).
:func:`fit_shear_joint` fits the line and one K over all points at once;
:func:`fit_shear` does all of it for a set of records (:class:`ShearFit` of
:class:`RecordFit`).  Every fit returns a
:class:`~trackcalc.fitting.statistics.FitResult`; the Jacobians are the
derivatives of the laws,
:func:`trackcalc.equations.soil.shear_stress_development_gradient` and
:func:`trackcalc.equations.soil.coulomb_line_gradient`.

Notes
-----
Range of validity: the fitted parameters describe the soil over the normal
pressures and displacements of the records, and nothing beyond them
[2]_ [3]_.  The fits assume the exponential curve of eqs. 2.6 and 4.2, a
stress that rises to a plateau without a peak [1]_; a record that ends
before 3K, or starts beyond it, determines K poorly and is warned of.  The
Coulomb line needs records at two or more normal pressures.  The K of steel
grousers (soil on soil, eq. 2.6) is not the K of rubber on soil (eq. 4.2).

References
----------
.. [1] Janosi, Z. and Hanamoto, B. (1961). The analytical determination of
   drawbar pull as a function of slip for tracked vehicles in deformable
   soils. *Proc. 1st Int. Conf. on the Mechanics of Soil-Vehicle Systems*,
   Turin.
.. [2] Wong, J. Y. (2008). *Theory of Ground Vehicles*, 4th ed. Wiley,
   chapter 2: the bevameter technique.
.. [3] Chapter IV of the thesis, section 4.2: eqs. 2.6, 2.11, 4.1, 4.2 and
   Table 4.1; its procedure is that of Wong (1989, 1993) and Upadhyaya
   (1994; "Upadayaya" in the chapter), as cited there.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError, check_finite, check_range
from ..equations.soil import (
    coulomb_line_gradient,
    coulomb_line_stress,
    shear_stress_development,
    shear_stress_development_gradient,
)
from .statistics import (
    FitResult,
    check_confidence,
    fit_statistics,
    label_prefix,
    solve_least_squares,
    warn_implausible,
)

__all__ = [
    "RecordFit",
    "ShearFit",
    "SURFACES",
    "coulomb_line",
    "fit_shear_curve",
    "fit_coulomb_line",
    "fit_shear_joint",
    "fit_shear",
]

#: Names of the Coulomb line's parameters for each test surface: steel
#: grousers shear soil on soil (eq. 2.11), a rubber plate slides (eq. 4.1).
SURFACES = {"steel": ("c", "phi"), "rubber": ("c_a", "delta")}

#: A K is "poorly determined" above this relative standard error [-].
K_RELATIVE_SE_LIMIT = 0.25

#: A record should run to at least this many K for its peak to be measured,
#: not extrapolated: 1 - exp(-3) = 95 % of the peak [-].
K_RECORD_LENGTH = 3.0


def coulomb_line(normal_pressure, intercept, angle):
    r"""The Coulomb line :math:`\tau = c + p \tan\phi` of a fit (eqs. 2.11, 4.1).

    Parameters
    ----------
    normal_pressure : array_like
        normal pressure p [Pa]
    intercept : array_like
        c (soil–soil) or :math:`c_a` (rubber–soil); any sign [Pa]
    angle : array_like
        :math:`\phi` or :math:`\delta`; any value in (-90, 90) [deg]

    Returns
    -------
    ndarray
        the peak stress on the line [Pa]

    Notes
    -----
    The same line as :func:`trackcalc.equations.soil.mohr_coulomb_shear_strength`
    (eq. 2.11) and :func:`trackcalc.equations.soil.rubber_friction_limit` (eq. 4.1),
    which reject a negative intercept or angle as physically meaningless.  A
    fitted line must be able to take such values (they are reported with a
    warning, never clipped), so the fits evaluate it here; within the
    physical range the three agree to round-off (tested).

    Examples
    --------
    >>> round(float(coulomb_line(20e3, 2.69e3, 29.9)), 1)
    14190.5
    """
    a = check_range("angle", angle, -90, 90, lo_open=True, hi_open=True, unit="deg")
    return coulomb_line_stress(check_finite("normal_pressure", normal_pressure),
                               check_finite("intercept", intercept), a)


def _curve(params, displacement):
    tau_max, K = params
    return shear_stress_development(tau_max, displacement, K)


def _curve_gradient(params, displacement):
    tau_max, K = params
    return np.stack(shear_stress_development_gradient(tau_max, displacement, K, check=False),
                    axis=-1)


def _k_grid(j):
    pos = j[j > 0]
    lo = pos.min() / 10.0 if pos.size else 1e-6
    hi = 10.0 * j.max() if j.max() > 0 else 1.0
    return np.geomspace(lo, hi, 81)


def _check_K(K, se, j, label):
    """Messages where the records cannot determine K."""
    messages = []
    rel = se / K
    if not np.isfinite(rel):
        messages.append(f"{label_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the data "
                        "give it no standard error")
    elif rel > K_RELATIVE_SE_LIMIT:
        messages.append(f"{label_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: standard "
                        f"error {100 * rel:.0f} % of it")
    if j.max() < K_RECORD_LENGTH * K:
        messages.append(f"{label_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the "
                        f"record ends at j = {1e3 * j.max():.4g} mm, before 3 K, so the peak "
                        "stress is extrapolated")
    first = j[j > 0].min() if np.any(j > 0) else np.inf
    if first > K_RECORD_LENGTH * K:
        messages.append(f"{label_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the "
                        f"first displacement, j = {1e3 * first:.4g} mm, is beyond 3 K, so the "
                        "rise of the stress is not resolved")
    return messages


def fit_shear_curve(displacement, shear_stress, confidence=0.95, label=""):
    r"""Fit the peak stress and K of one shear or friction record (eqs. 2.6, 4.2).

    Parameters
    ----------
    displacement : array_like
        shear (friction) displacement j >= 0 [m]
    shear_stress : array_like
        measured shear or frictional stress at each displacement [Pa]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    label : str, optional
        name of the record, for messages [-]

    Returns
    -------
    FitResult
        parameters ``tau_max`` [Pa] and ``K`` [m]; ``soil`` is empty

    Raises
    ------
    InputError
        for a negative displacement, fewer than two points or fewer than
        two different displacements.

    Warns
    -----
    FitWarning
        K poorly determined: no standard error, a relative standard error
        above :data:`K_RELATIVE_SE_LIMIT`, a record that ends before 3 K or
        starts beyond it; no degree of freedom.

    Notes
    -----
    Janosi and Hanamoto's curve (eq. 2.6), in the chapter's rubber–soil
    reading (eq. 4.2), :func:`trackcalc.equations.soil.shear_stress_development`:

    .. math:: \tau = \tau_{max}\left(1 - e^{-j/K}\right)

    fitted by nonlinear least squares on the stress.  For a fixed K the
    peak is linear, :math:`\tau_{max} = \sum g_i\tau_i / \sum g_i^2` with
    :math:`g_i = 1 - e^{-j_i/K}`; the iteration starts from the best K of a
    logarithmic grid from a tenth of the first displacement step to ten
    times the record.  K is solved for as ln K so that it stays positive.

    Examples
    --------
    >>> import numpy as np
    >>> j = np.linspace(0, 0.15, 16)
    >>> fit = fit_shear_curve(j, 14.19e3 * -np.expm1(-j / 0.025))
    >>> round(fit["tau_max"], 6), round(fit["K"], 12)
    (14190.0, 0.025)
    """
    confidence = check_confidence(confidence)
    j = check_range("displacement", displacement, 0, unit="m").ravel()
    tau = check_finite("shear_stress", shear_stress).ravel()
    if j.shape != tau.shape:
        raise InputError(f"displacement ({j.size} values) and shear_stress ({tau.size} values) "
                         "must have the same length")
    if j.size < 2 or np.unique(j).size < 2:
        raise InputError(f"{label_prefix(label)}tau_max and K need two or more different "
                         "displacements")
    grid = _k_grid(j)
    # for a fixed K the stress is linear in tau_max, with the basis d tau / d tau_max
    g, _ = shear_stress_development_gradient(1.0, j[None, :], grid[:, None], check=False)
    t = (g @ tau) / np.einsum("ij,ij->i", g, g)
    ssr = np.sum((tau[None, :] - t[:, None] * g) ** 2, axis=1)
    best = int(np.argmin(ssr))
    x0 = [t[best] if t[best] != 0 else max(abs(tau).max(), 1.0), grid[best]]
    x = solve_least_squares(lambda x: _curve(x, j), lambda x: _curve_gradient(x, j), x0,
                            [False, True], tau,
                            f"{label_prefix(label)}tau = tau_max (1 - exp(-j/K))")
    return fit_statistics(
        "tau = tau_max (1 - exp(-j/K)) (eqs. 2.6, 4.2)", ("tau_max", "K"), ("Pa", "m"), x,
        _curve_gradient(x, j), tau, _curve(x, j), confidence, label, [], "Pa",
        predict=_curve, gradient=_curve_gradient,
        post=lambda x, se: _check_K(x[1], se[1], j, label))


def _surface_names(surface):
    if surface not in SURFACES:
        raise InputError(f"surface = {surface!r} is not one of {', '.join(map(repr, SURFACES))}")
    return SURFACES[surface]


def _line(params, normal_pressure):
    return coulomb_line(normal_pressure, params[0], params[1])


def _line_gradient(params, normal_pressure):
    return np.stack(coulomb_line_gradient(normal_pressure, params[1], check=False), axis=-1)


def _check_line(names, x, label, messages):
    c, angle = x
    if c < 0:
        messages.append(f"{label_prefix(label)}{names[0]} = {c:.6g} Pa is negative (reported as "
                        "fitted, not clipped)")
    if not 0 <= angle < 90:
        messages.append(f"{label_prefix(label)}{names[1]} = {angle:.4g} deg is outside [0, 90) deg "
                        "(reported as fitted, not clipped)")


def fit_coulomb_line(normal_pressure, peak_stress, surface="rubber", confidence=0.95,
                     label=""):
    r"""Fit the Coulomb line through the peak stresses of several records (eqs. 2.11, 4.1).

    Parameters
    ----------
    normal_pressure : array_like
        normal pressure of each record [Pa]
    peak_stress : array_like
        peak (maximum) shear stress of each record, e.g. the ``tau_max`` of
        :func:`fit_shear_curve` [Pa]
    surface : {"rubber", "steel"}, optional
        ``"rubber"``: a rubber plate sliding on the soil, parameters
        ``c_a``, ``delta`` (eq. 4.1); ``"steel"``: steel grousers shearing
        soil on soil, parameters ``c``, ``phi`` (eq. 2.11) [-]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    label : str, optional
        name of the data set, for messages [-]

    Returns
    -------
    FitResult
        the intercept [Pa] and the angle [deg]; ``soil`` holds both

    Raises
    ------
    InputError
        for fewer than two different normal pressures or an unknown surface.

    Warns
    -----
    FitWarning
        a negative intercept or an angle outside [0, 90) deg (reported,
        never clipped); only two records (no degree of freedom).

    Notes
    -----
    .. math:: \tau_{max} = c + p\tan\phi \quad (2.11), \qquad
              \tau_{f\,max} = c_a + p\tan\delta \quad (4.1)

    Linear least squares of the peaks on the pressure, intercept a and
    slope m; the angle is :math:`\arctan m`, the same minimum.  The standard
    errors are those of :math:`(c, \phi)` from the Jacobian
    :math:`[1,\ p\sec^2\phi]` (the delta method for the angle); intervals
    :math:`\pm t_{N-2}\sigma`.

    Examples
    --------
    The lines of Table 4.1 at 21.6 % water content:

    >>> import numpy as np
    >>> p = np.array([10e3, 20e3, 30e3, 40e3])
    >>> fit = fit_coulomb_line(p, 2.69e3 + p * np.tan(np.radians(29.9)))
    >>> round(fit["c_a"], 6), round(fit["delta"], 9), fit.soil == fit.params
    (2690.0, 29.9, True)
    """
    confidence = check_confidence(confidence)
    names = _surface_names(surface)
    p = check_finite("normal_pressure", normal_pressure).ravel()
    tau = check_finite("peak_stress", peak_stress).ravel()
    if p.shape != tau.shape:
        raise InputError(f"normal_pressure ({p.size} values) and peak_stress ({tau.size} "
                         "values) must have the same length")
    if np.unique(p).size < 2:
        raise InputError(f"{label_prefix(label)}{names[0]} and {names[1]} need records at two or "
                         "more different normal pressures")
    slope, intercept = np.polyfit(p, tau, 1)
    x = np.array([intercept, np.degrees(np.arctan(slope))])
    messages = []
    _check_line(names, x, label, messages)
    what = "soil on soil" if surface == "steel" else "rubber on soil"
    eq = "eq. 2.11" if surface == "steel" else "eq. 4.1"
    return fit_statistics(
        f"{names[0]} + p tan {names[1]} through the peaks, {what} ({eq})", names, ("Pa", "deg"),
        x, _line_gradient(x, p), tau, _line(x, p), confidence, label, messages, "Pa",
        soil=dict(zip(names, map(float, x), strict=True)), predict=_line,
        gradient=_line_gradient)


def _joint(params, normal_pressure, displacement):
    c, angle, K = params
    return shear_stress_development(coulomb_line(normal_pressure, c, angle), displacement, K)


def _joint_gradient(params, normal_pressure, displacement):
    c, angle, K = params
    p, j = np.broadcast_arrays(np.asarray(normal_pressure, dtype=float),
                               np.asarray(displacement, dtype=float))
    d_c, d_angle = coulomb_line_gradient(p, angle, check=False)
    d_limit, d_K = shear_stress_development_gradient(coulomb_line(p, c, angle), j, K,
                                                     check=False)
    return np.stack([d_c * d_limit, d_angle * d_limit, d_K], axis=-1)  # the chain rule


def fit_shear_joint(normal_pressure, displacement, shear_stress, surface="rubber",
                    confidence=0.95, label=""):
    r"""Fit the Coulomb line and one K jointly over all shear records (eqs. 2.6, 2.11, 4.1, 4.2).

    Parameters
    ----------
    normal_pressure : array_like
        normal pressure of each point's record [Pa]
    displacement : array_like
        displacement of each point, >= 0 [m]
    shear_stress : array_like
        measured stress of each point [Pa]
    surface : {"rubber", "steel"}, optional
        names of the line's parameters, as in :func:`fit_coulomb_line` [-]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    label : str, optional
        name of the data set, for messages [-]

    Returns
    -------
    FitResult
        ``c_a`` [Pa], ``delta`` [deg], ``K`` [m] (``c``, ``phi``, ``K`` for
        steel); ``soil`` holds the line's parameters, and K for rubber (the
        case's K is the rubber's, eq. 4.2); :meth:`FitResult.predict` takes
        ``(normal_pressure, displacement)``

    Raises
    ------
    InputError
        for fewer than two different normal pressures.

    Warns
    -----
    FitWarning
        as :func:`fit_coulomb_line`, and K poorly determined.

    Notes
    -----
    .. math:: \tau_f = (c_a + p\tan\delta)\left(1 - e^{-j/K}\right) \quad (4.2)

    (eq. 2.6 with eq. 2.11 for steel) by nonlinear least squares over every
    point of every record; for a fixed K the model is linear in
    :math:`c_a` and :math:`\tan\delta`, which gives the start from a
    logarithmic grid of K.

    Examples
    --------
    >>> import numpy as np
    >>> j = np.tile(np.linspace(0, 0.15, 16), 3)
    >>> p = np.repeat([10e3, 20e3, 30e3], 16)
    >>> tau = (2.69e3 + p * np.tan(np.radians(29.9))) * -np.expm1(-j / 0.025)
    >>> fit = fit_shear_joint(p, j, tau)
    >>> round(fit["c_a"], 6), round(fit["delta"], 9), round(fit["K"], 12)
    (2690.0, 29.9, 0.025)
    """
    confidence = check_confidence(confidence)
    names = _surface_names(surface)
    p = check_finite("normal_pressure", normal_pressure).ravel()
    j = check_range("displacement", displacement, 0, unit="m").ravel()
    tau = check_finite("shear_stress", shear_stress).ravel()
    if not p.shape == j.shape == tau.shape:
        raise InputError("normal_pressure, displacement and shear_stress must have the same "
                         "length")
    if np.unique(p).size < 2:
        raise InputError(f"{label_prefix(label)}{names[0]} and {names[1]} need records at two or "
                         "more different normal pressures")
    # start: for each K of a grid, c and tan(angle) by linear least squares
    grid = _k_grid(j)
    g, _ = shear_stress_development_gradient(1.0, j[None, :], grid[:, None],
                                             check=False)  # d tau / d limit, (grid, points)
    a = np.stack([g, p * g], axis=-1)  # (grid, points, 2)
    ata = np.einsum("kia,kib->kab", a, a)
    atb = np.einsum("kia,i->ka", a, tau)
    det = ata[:, 0, 0] * ata[:, 1, 1] - ata[:, 0, 1] ** 2
    ok = det > 1e-12 * ata[:, 0, 0] * ata[:, 1, 1]
    with np.errstate(all="ignore"):
        c0 = (ata[:, 1, 1] * atb[:, 0] - ata[:, 0, 1] * atb[:, 1]) / det
        m0 = (ata[:, 0, 0] * atb[:, 1] - ata[:, 0, 1] * atb[:, 0]) / det
        ssr = np.sum((tau[None, :] - c0[:, None] * g - m0[:, None] * p * g) ** 2, axis=1)
    ssr = np.where(ok & np.isfinite(ssr), ssr, np.inf)
    best = int(np.argmin(ssr))
    x0 = np.array([c0[best], np.degrees(np.arctan(m0[best])), grid[best]])
    if x0[0] == 0.0:
        x0[0] = 1e-3 * max(abs(tau).max(), 1.0)
    if x0[1] == 0.0:
        x0[1] = 1.0
    x = solve_least_squares(lambda x: _joint(x, p, j), lambda x: _joint_gradient(x, p, j),
                            x0, [False, False, True], tau,
                            f"{label_prefix(label)}tau = ({names[0]} + p tan {names[1]})"
                            "(1 - exp(-j/K))")
    messages = []
    _check_line(names, x[:2], label, messages)
    soil = dict(zip(names, map(float, x[:2]), strict=True))
    if surface == "rubber":
        soil["K"] = float(x[2])
    what = "soil on soil (eqs. 2.6, 2.11)" if surface == "steel" else "rubber on soil (eq. 4.2)"
    return fit_statistics(
        f"tau = ({names[0]} + p tan {names[1]})(1 - exp(-j/K)), joint, {what}", names + ("K",),
        ("Pa", "deg", "m"), x, _joint_gradient(x, p, j), tau, _joint(x, p, j), confidence,
        label, messages, "Pa", soil=soil, predict=_joint, gradient=_joint_gradient,
        post=lambda x, se: _check_K(x[2], se[2], j, label))


@dataclass(frozen=True, eq=False)
class RecordFit:
    """Fit of one shear record: its ``label``, ``normal_pressure`` [Pa] and
    ``fit`` (:class:`FitResult` with ``tau_max`` [Pa], ``K`` [m])."""

    label: str
    normal_pressure: float
    fit: FitResult


@dataclass(frozen=True, eq=False)
class ShearFit:
    """Shear or friction fits of a set of records at several normal pressures.

    Attributes
    ----------
    surface : str
        ``"rubber"`` or ``"steel"``
    records : dict of str to RecordFit
        each record's ``tau_max`` and ``K`` (eqs. 2.6, 4.2)
    line : FitResult
        the Coulomb line through the peaks (eq. 2.11 or 4.1)
    K : FitResult
        the mean of the records' K, with its standard error over the records
        (``t`` with records - 1 degrees of freedom)
    joint : FitResult
        :func:`fit_shear_joint` over all points
    method : str
        ``"peaks"`` (line through the peaks and mean K) or ``"joint"``: which
        fit fills :attr:`soil`
    soil : dict
        ``c_a``, ``delta``, ``K`` (rubber) or ``c``, ``phi`` (steel), SI
    """

    surface: str
    records: dict
    line: FitResult
    K: FitResult
    joint: FitResult
    method: str
    soil: dict


def _mean_K(values, confidence, label):
    v = np.asarray(values, dtype=float)
    messages = []
    if v.size < 2:
        messages.append(f"{label_prefix(label)}one record: the mean K has no standard error")
    mean = float(v.mean())
    ones = np.ones((v.size, 1))
    result = fit_statistics("K, mean of the records (eqs. 2.6, 4.2)", ("K",), ("m",), [mean], ones,
                         v, np.full(v.size, mean), confidence, label, messages, "m")
    return dataclasses.replace(result, r_squared=np.nan)  # a mean explains no variance


def fit_shear(record, normal_pressure, displacement, shear_stress, surface="rubber",
              method="peaks", confidence=0.95, hint=None):
    r"""Fit shear records: K and the peak of each, then the Coulomb line (eqs. 2.6, 2.11, 4.1, 4.2).

    Parameters
    ----------
    record : array_like of str
        record label of each point (one record: one test at one normal
        pressure) [-]
    normal_pressure : array_like
        normal pressure of each point, constant within a record [Pa]
    displacement : array_like
        displacement of each point, >= 0 [m]
    shear_stress : array_like
        measured stress of each point [Pa]
    surface : {"rubber", "steel"}, optional
        rubber plate (``c_a``, ``delta``, eq. 4.1) or steel grousers
        (``c``, ``phi``, eq. 2.11) [-]
    method : {"peaks", "joint"}, optional
        which fit gives :attr:`ShearFit.soil`: the line through the records'
        peaks with the mean of their K (the bevameter procedure the chapter
        follows, after Wong), or the joint fit [-]
    confidence : float, optional
        level of the intervals, in (0, 1) [-]
    hint : callable, optional
        ``hint(key, value)``: a sentence for the warning of an implausible
        fitted value (:func:`~trackcalc.fitting.statistics.warn_implausible`),
        or None; the record readers name the column unit that would make it
        real [-]

    Returns
    -------
    ShearFit

    Warns
    -----
    PlausibilityWarning
        for a value of :attr:`ShearFit.soil` far outside real soils (the
        registry's typical span): displacements in mm in a
        ``displacement_m`` column give a K of metres, with a fine R².
    FitWarning
        as the fits of each record, the line and the joint fit.

    Raises
    ------
    InputError
        for a record whose normal pressure varies, fewer than two different
        normal pressures, or an unknown surface or method.

    Notes
    -----
    The procedure of section 4.2 (after Wong): each record gets
    :func:`fit_shear_curve`, :math:`\tau = \tau_{max}(1 - e^{-j/K})`
    (eqs. 2.6, 4.2); :func:`fit_coulomb_line` puts the line
    :math:`\tau_{max} = c_a + p\tan\delta` (eq. 4.1; eq. 2.11 for steel)
    through the records' peaks; K is the mean of the records' K, with the
    standard error of a mean, :math:`s_K/\sqrt{m}`, over m records.
    :func:`fit_shear_joint` fits all points at once for comparison.

    Examples
    --------
    >>> import numpy as np
    >>> j = np.tile(np.linspace(0, 0.15, 16), 3)
    >>> p = np.repeat([10e3, 20e3, 30e3], 16)
    >>> tau = (2.69e3 + p * np.tan(np.radians(29.9))) * -np.expm1(-j / 0.025)
    >>> fits = fit_shear(np.repeat(["a", "b", "c"], 16), p, j, tau)
    >>> {k: round(v, 9) for k, v in fits.soil.items()}
    {'c_a': 2690.0, 'delta': 29.9, 'K': 0.025}
    """
    confidence = check_confidence(confidence)
    _surface_names(surface)
    if method not in ("peaks", "joint"):
        raise InputError(f"method = {method!r} is not one of 'peaks', 'joint'")
    labels = np.asarray(record).astype(str).ravel()
    p = check_finite("normal_pressure", normal_pressure).ravel()
    j = check_range("displacement", displacement, 0, unit="m").ravel()
    tau = check_finite("shear_stress", shear_stress).ravel()
    if not labels.shape == p.shape == j.shape == tau.shape:
        raise InputError("record, normal_pressure, displacement and shear_stress must have the "
                         "same length")
    records = {}
    for name in dict.fromkeys(labels.tolist()):
        sel = labels == name
        pressures = np.unique(p[sel])
        if pressures.size != 1:
            raise InputError(f"record {name!r} has {pressures.size} different normal pressures")
        lab = f"record {name!r} (p = {pressures[0] / 1e3:.6g} kPa)"
        records[name] = RecordFit(name, float(pressures[0]),
                                  fit_shear_curve(j[sel], tau[sel], confidence, lab))
    rec_p = np.array([r.normal_pressure for r in records.values()])
    peaks = np.array([r.fit["tau_max"] for r in records.values()])
    line = fit_coulomb_line(rec_p, peaks, surface, confidence, label="peaks of the records")
    k_mean = _mean_K([r.fit["K"] for r in records.values()], confidence, "K of the records")
    joint = fit_shear_joint(p, j, tau, surface, confidence, label="all records")
    if method == "joint":
        soil = dict(joint.soil)
    else:
        soil = dict(line.soil)
        if surface == "rubber":
            soil["K"] = k_mean["K"]
    warn_implausible(soil, hint=hint)
    return ShearFit(surface, records, line, k_mean, joint, method, soil)
