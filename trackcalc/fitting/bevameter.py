r"""Fitting soil parameters to bevameter records (sections 4.2, 4.3 of the chapter).

The traction model takes its soil parameters from bevameter tests: plate
sinkage tests give Bekker's moduli :math:`k_c`, :math:`k_\phi` and the
exponent :math:`n` (eq. 2.1); shear tests at several normal pressures give
the deformation modulus :math:`K` and the peak stress of each record (eqs. 2.6,
4.2) and, through the peaks, the Coulomb line: :math:`c, \phi` for soil on soil
(steel grousers, eq. 2.11) or :math:`c_a, \delta` for rubber on soil (eq. 4.1).

Every fit is a least-squares fit that returns a :class:`FitResult`: the
estimates with standard errors from the Jacobian at the solution, intervals
from Student's t, R², RMSE, residuals, and the ``[soil]`` keys of a case file
that it determines.  Where the data cannot support a result (no degrees of
freedom, a negative :math:`k_c`, an exponent outside the range seen in soils,
a poorly determined :math:`K`) the fit warns with :class:`FitWarning`; it
never clips an estimate.

Only numpy and scipy are imported: reading records from files is
:mod:`trackcalc.iotools.records`'s job.

Notes
-----
Range of validity:

- The fitted parameters describe the soil over the plate sizes, sinkages,
  normal pressures and displacements of the records, and nothing beyond
  them; the plates should be of the size of the loaded area they stand for
  (the track width) [1]_ [3]_ [5]_.  In Bekker's law b is the smaller side of
  a rectangular plate and the radius of a circular one.  :math:`k_c` and
  :math:`k_\phi` need plates of two or more sizes, and are the better
  determined the wider the spread of 1/b.  Sinkage must be positive (and the
  pressure too, for the log-linear fit).  An exponent outside 0.11–1.6, the
  range of Wong's Table 2.3 [3]_, is warned of.
- The shear fits assume the exponential curve of eqs. 2.6 and 4.2, a stress
  that rises to a plateau without a peak [2]_; a record that ends before 3K,
  or starts beyond it, determines K poorly and is warned of.  The Coulomb
  line needs records at two or more normal pressures.  The K of steel
  grousers (soil on soil, eq. 2.6) is not the K of rubber on soil (eq. 4.2).
- Standard errors and intervals are those of the fit linearised at the
  solution: asymptotic, for independent errors of one variance in the
  measured pressure or stress (Wong's log-linear fit weights the logarithms
  to match [4]_), and only with more points than parameters.

References
----------
.. [1] Bekker, M. G. (1956). *Theory of Land Locomotion*. University of
   Michigan Press.
.. [2] Janosi, Z. and Hanamoto, B. (1961). The analytical determination of
   drawbar pull as a function of slip for tracked vehicles in deformable
   soils. *Proc. 1st Int. Conf. on the Mechanics of Soil-Vehicle Systems*,
   Turin.
.. [3] Wong, J. Y. (2008). *Theory of Ground Vehicles*, 4th ed. Wiley,
   chapter 2: the bevameter technique, section 2.4 (the two-plate method),
   Table 2.3 (the range of n).
.. [4] Wong, J. Y. (1980). Data processing methodology in the
   characterization of the mechanical properties of terrain.
   *J. Terramechanics* 17(1), 13–41: the weighted least squares of the
   pressure–sinkage parameters.
.. [5] Chapter IV of the thesis, sections 4.2 and 4.3: eqs. 2.1, 2.6, 2.11,
   4.1, 4.2 and Table 4.1; its procedure is that of Wong (1989, 1993) and
   Upadhyaya (1994; "Upadayaya" in the chapter), as cited there.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from ..core.errors import InputError, SolverError, check_finite, check_range
from ..core.parameters import by_key
from ..equations.soil import bekker_pressure, shear_stress_development

__all__ = [
    "FitWarning",
    "FitResult",
    "PlateFit",
    "SinkageFit",
    "RecordFit",
    "ShearFit",
    "SOIL_N_RANGE",
    "SURFACES",
    "coulomb_line",
    "fit_pressure_sinkage",
    "fit_bekker",
    "bekker_two_plate",
    "fit_sinkage",
    "fit_shear_curve",
    "fit_coulomb_line",
    "fit_shear_joint",
    "fit_shear",
    "fit_statistics",
]

#: Range of the exponent n in Wong (2008) Table 2.3 (heavy clay 0.11 ... snow 1.6);
#: a fitted n outside it gets a warning [-].
SOIL_N_RANGE = (0.11, 1.6)

#: Names of the Coulomb line's parameters for each test surface: steel
#: grousers shear soil on soil (eq. 2.11), a rubber plate slides (eq. 4.1).
SURFACES = {"steel": ("c", "phi"), "rubber": ("c_a", "delta")}

#: A K is "poorly determined" above this relative standard error [-].
K_RELATIVE_SE_LIMIT = 0.25

#: A record should run to at least this many K for its peak to be measured,
#: not extrapolated: 1 - exp(-3) = 95 % of the peak [-].
K_RECORD_LENGTH = 3.0

#: Registry key of the quantity a fit observes, by its SI unit: the pressure on a
#: plate or the shear stress of a record (``"p"`` and ``"tau"`` share their display
#: unit), or the records' K (:func:`fit_shear`'s mean K).
_OBSERVED = {"Pa": "p", "m": "K"}


def _display(name, unit):
    """Display unit and SI value of one display unit of a fitted quantity, from the registry.

    Parameters
    ----------
    name : str or None
        the quantity's registry key (:func:`trackcalc.core.parameters.by_key`),
        e.g. a fit parameter ``"k_c"`` [-]
    unit : str
        its SI unit, shown unscaled if the registry does not know ``name`` [-]

    Returns
    -------
    shown : str
        the display unit [-]
    scale : float
        SI value of one display unit [SI unit]

    Examples
    --------
    >>> _display("K", "m"), _display("tau_max", "Pa"), _display("x", "s")
    (('mm', 0.001), ('kPa', 1000.0), ('s', 1.0))
    """
    try:
        q = by_key(name)
    except KeyError:
        return unit, 1.0
    return q.display_unit, q.scale


class FitWarning(UserWarning):
    """The data cannot fully support a fitted result (see the message)."""


# ---------------------------------------------------------------------------
# the result object


@dataclass(frozen=True, eq=False)
class FitResult:
    """Estimates of one least-squares fit, their uncertainty and the fit's statistics.

    Attributes
    ----------
    model : str
        what was fitted, with its equation number [-]
    names, units : tuple of str
        parameter names (the literature's symbols) and their SI units [-]
    estimates, standard_errors : ndarray
        estimates and standard errors, in the units of ``units``
    intervals : ndarray, shape (m, 2)
        lower and upper bound of each parameter's ``confidence`` interval
    covariance : ndarray, shape (m, m)
        covariance of the estimates, :math:`s^2 (J^T J)^{-1}`
    confidence : float
        level of the intervals, e.g. 0.95 [-]
    n_points, dof : int
        number of points and degrees of freedom (points - parameters) [-]
    r_squared : float
        :math:`1 - SS_{res}/SS_{tot}` of the observed quantity [-]
    rmse : float
        root-mean-square residual :math:`\\sqrt{SS_{res}/N}`, unit of ``observed_unit``
    residual_std : float
        residual standard error :math:`s = \\sqrt{SS_{res}/dof}` of the
        least-squares problem that was solved (weighted for ``"log"`` fits)
    observed, fitted, residuals : ndarray
        data, fitted values and ``observed - fitted``, unit of ``observed_unit``
    observed_unit : str
        SI unit of the observed quantity [-]
    label : str
        what the data are (plate, record), used in messages [-]
    warnings : tuple of str
        the :class:`FitWarning` messages this fit issued [-]
    soil : dict
        the case-file ``[soil]`` keys this fit determines, SI (degrees for
        angles); empty for a single plate or record [-]
    """

    model: str
    names: tuple[str, ...]
    units: tuple[str, ...]
    estimates: np.ndarray
    standard_errors: np.ndarray
    intervals: np.ndarray
    covariance: np.ndarray
    confidence: float
    n_points: int
    dof: int
    r_squared: float
    rmse: float
    residual_std: float
    observed: np.ndarray
    fitted: np.ndarray
    residuals: np.ndarray
    observed_unit: str
    label: str = ""
    warnings: tuple[str, ...] = ()
    soil: dict = field(default_factory=dict)
    _predict: Callable | None = field(default=None, repr=False)
    _gradient: Callable | None = field(default=None, repr=False)

    def __getitem__(self, name: str) -> float:
        """The estimate of one parameter, ``fit["k_c"]``."""
        return float(self.estimates[self._index(name)])

    def _index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"{name!r} is not a parameter of this fit; parameters: "
                           f"{', '.join(self.names)}") from None

    @property
    def params(self) -> dict[str, float]:
        """Estimates by name, SI units."""
        return {n: float(v) for n, v in zip(self.names, self.estimates, strict=True)}

    @property
    def correlation(self) -> np.ndarray:
        """Correlation matrix of the estimates, C_ij / sqrt(C_ii C_jj) [-].

        NaN where the fit has no standard errors.
        """
        se = self.standard_errors
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.covariance / np.outer(se, se)

    def standard_error(self, name: str) -> float:
        """Standard error of one parameter, SI units."""
        return float(self.standard_errors[self._index(name)])

    def interval(self, name: str) -> tuple[float, float]:
        """The ``confidence`` interval of one parameter, SI units."""
        lo, hi = self.intervals[self._index(name)]
        return float(lo), float(hi)

    def predict(self, *x):
        """The fitted curve at other values of the independent variables.

        Parameters
        ----------
        *x : array_like
            the independent variables in the order the fit function takes
            them (e.g. ``sinkage`` for a plate, ``sinkage, width`` for
            :func:`fit_bekker`), SI units

        Returns
        -------
        ndarray
            the fitted quantity, unit of :attr:`observed_unit`
        """
        if self._predict is None:
            raise TypeError(f"{self.model}: this fit has no curve to evaluate")
        return self._predict(self.estimates, *x)

    def band(self, *x):
        """Confidence band of the fitted curve (delta method), at ``confidence``.

        Parameters
        ----------
        *x : array_like
            as in :meth:`predict`

        Returns
        -------
        lower, upper : ndarray
            the band of the fitted mean curve, :math:`\\hat f \\pm t\\,
            \\sqrt{g^T C g}`, g the gradient of the curve with respect to
            the parameters, C the covariance; unit of :attr:`observed_unit`
        """
        if self._gradient is None:
            raise TypeError(f"{self.model}: this fit has no curve to evaluate")
        f = self.predict(*x)
        g = self._gradient(self.estimates, *x)  # (..., m)
        var = np.einsum("...i,ij,...j->...", g, self.covariance, g)
        half = _t_quantile(self.confidence, self.dof) * np.sqrt(np.maximum(var, 0.0))
        return f - half, f + half

    def rows(self):
        """One tuple ``(name, estimate, standard error, lower, upper, unit)`` per
        parameter, in display units (kPa, kN/m^(n+1), mm, deg)."""
        out = []
        for i, (name, unit) in enumerate(zip(self.names, self.units, strict=True)):
            shown, scale = _display(name, unit)
            lo, hi = self.intervals[i]
            out.append((name, self.estimates[i] / scale, self.standard_errors[i] / scale,
                        lo / scale, hi / scale, shown))
        return out

    def summary(self) -> str:
        """The fit as a readable table (display units), one parameter a line."""
        head = f"{self.model}"
        if self.label:
            head += f", {self.label}"
        head += f": {self.n_points} points, {self.dof} degrees of freedom"
        pct = f"{100 * self.confidence:g} % interval"
        wn = max([10] + [len(n) + 1 for n in self.names])
        lines = [head, f"  {'parameter':<{wn}}{'estimate':>14}{'std. error':>13}  {pct:<29}unit"]
        for name, est, se, lo, hi, unit in self.rows():
            lines.append(f"  {name:<{wn}}{est:>14.6g}{se:>13.4g}  "
                         f"{'[' + format(lo, '.6g') + ', ' + format(hi, '.6g') + ']':<29}{unit}")
        shown, scale = _display(_OBSERVED.get(self.observed_unit), self.observed_unit)
        r2 = f"R² = {self.r_squared:.6f}, " if np.isfinite(self.r_squared) else ""
        lines.append(f"  {r2}RMSE = {self.rmse / scale:.4g} {shown}")
        return "\n".join(lines)


def _t_quantile(confidence, dof):
    if dof < 1:
        return np.nan
    return float(stats.t.ppf(0.5 + 0.5 * confidence, dof))


def _check_confidence(confidence):
    return float(check_range("confidence", confidence, 0, 1, lo_open=True, hi_open=True))


def _prefix(label):
    return f"{label}: " if label else ""


def fit_statistics(model, names, units, x, jac_nat, observed, fitted, confidence, label,
                   messages, observed_unit, ssr_weighted=None, soil=None, predict=None,
                   gradient=None, log_interval=(), post=None):
    """Assemble a FitResult from a solution and the Jacobian of the model there.

    Every least-squares fit of trackcalc reports through this one function
    (the bevameter fits here, the traction calibration of
    :mod:`trackcalc.analysis.calibrate`): standard errors
    sqrt(diag(s^2 (J^T J)^-1)) with
    s^2 = SS_res/(N - m), Student-t intervals with N - m degrees of
    freedom, R² and RMSE of ``observed`` against ``fitted``.

    ``jac_nat`` is the Jacobian of the (weighted) residual problem with
    respect to the natural parameters ``x``; ``ssr_weighted`` the sum of
    squares of that problem (default: of ``observed - fitted``).  Parameters
    listed in ``log_interval`` get the interval ``exp(ln x ± t se/x)``.
    ``post(x, se)`` returns further warning messages that need the standard
    errors.  Every message is issued as a :class:`FitWarning`.
    """
    x = np.asarray(x, dtype=float)
    m = x.size
    n_points = observed.size
    dof = n_points - m
    residuals = observed - fitted
    ssr = float(residuals @ residuals)
    ssr_w = ssr if ssr_weighted is None else float(ssr_weighted)
    mean = observed.mean()
    sst = float((observed - mean) @ (observed - mean))
    r2 = 1.0 - ssr / sst if sst > 0 else np.nan
    rmse = float(np.sqrt(ssr / n_points))
    cov = np.full((m, m), np.nan)
    s = np.nan
    if dof < 1:
        messages.append(f"{_prefix(label)}{n_points} points for {m} parameters leave no degree "
                        "of freedom: the fit passes through the points and has no standard "
                        "errors or intervals (too few points)")
    else:
        s = float(np.sqrt(ssr_w / dof))
        scale = np.linalg.norm(jac_nat, axis=0)
        scale[scale == 0] = 1.0
        _, sv, vt = np.linalg.svd(jac_nat / scale, full_matrices=False)
        if sv[-1] <= 1e-12 * sv[0]:
            messages.append(f"{_prefix(label)}the data do not determine {', '.join(names)} "
                            "separately (singular Jacobian): no standard errors")
        else:
            inv = (vt.T / sv**2) @ vt
            cov = s**2 * inv / np.outer(scale, scale)
    se = np.sqrt(np.maximum(np.diag(cov), 0.0)) if np.all(np.isfinite(cov)) else np.full(m, np.nan)
    t = _t_quantile(confidence, dof)
    intervals = np.column_stack([x - t * se, x + t * se])
    for name in log_interval:
        i = names.index(name)
        if x[i] > 0:
            intervals[i] = x[i] * np.exp(np.array([-1.0, 1.0]) * t * se[i] / x[i])
    if post is not None:
        messages = messages + list(post(x, se))
    for msg in messages:
        warnings.warn(msg, FitWarning, stacklevel=3)
    return FitResult(model=model, names=tuple(names), units=tuple(units), estimates=x,
                     standard_errors=se, intervals=intervals, covariance=cov,
                     confidence=confidence, n_points=n_points, dof=dof, r_squared=r2,
                     rmse=rmse, residual_std=s, observed=observed, fitted=fitted,
                     residuals=residuals, observed_unit=observed_unit, label=label,
                     warnings=tuple(messages), soil=dict(soil or {}), _predict=predict,
                     _gradient=gradient)


_HUGE = 1e100  # residual that stands for "no solution here" on a trial step


def _least_squares(model, jacobian, x0, positive, observed, what):
    """Minimise ``sum((model(x) - observed)**2)`` from ``x0``.

    Parameters flagged ``positive`` are solved for as ``ln x`` (so they stay
    positive); the others are scaled by their starting value.  Returns the
    solution in natural parameters.
    """
    x0 = np.asarray(x0, dtype=float)
    positive = np.asarray(positive, dtype=bool)
    scale = np.where(positive, 1.0, np.maximum(np.abs(x0), 1e-300))
    y_scale = max(float(np.max(np.abs(observed))), 1e-300)

    def natural(theta):
        return np.where(positive, np.exp(np.where(positive, theta, 0.0)), theta * scale)

    def residual(theta):
        with np.errstate(all="ignore"):
            try:
                r = (model(natural(theta)) - observed) / y_scale
            except InputError:  # a trial step outside the law's domain (e.g. n = inf)
                r = np.full(observed.shape, _HUGE)
            return np.nan_to_num(r, nan=_HUGE, posinf=_HUGE, neginf=-_HUGE)

    def jac(theta):
        with np.errstate(all="ignore"):
            x = natural(theta)
            out = jacobian(x) * np.where(positive, x, scale) / y_scale
            return np.nan_to_num(out, nan=0.0, posinf=_HUGE, neginf=-_HUGE)

    theta0 = np.where(positive, np.log(np.where(positive, x0, 1.0)), x0 / scale)
    res = optimize.least_squares(residual, theta0, jac=jac, method="lm", xtol=1e-15,
                                 ftol=1e-15, gtol=1e-15, max_nfev=2000)
    x = natural(res.x)
    if res.status <= 0 or not np.all(np.isfinite(x)):
        raise SolverError(f"{what}: the least-squares fit did not converge ({res.message})")
    return x


# ---------------------------------------------------------------------------
# pressure-sinkage


def _plate_curve(params, sinkage):
    # Bekker's law (eq. 2.1) for one plate, whose combined modulus k = k_c/b + k_phi
    # is the fitted constant: written as k_c = 0, k_phi = k, b = 1 m.
    k, n = params
    return bekker_pressure(sinkage, 0.0, k, n, 1.0)


def _plate_gradient(params, sinkage):
    k, n = params
    z = np.asarray(sinkage, dtype=float)
    zn = z**n
    return np.stack([zn, k * zn * np.log(z)], axis=-1)


def _check_n(n, label, messages):
    lo, hi = SOIL_N_RANGE
    if not lo * (1 - 1e-6) <= n <= hi * (1 + 1e-6):  # a table's edge value fits to round-off
        messages.append(f"{_prefix(label)}n = {n:.4g} is outside the range seen in soils, "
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
    confidence = _check_confidence(confidence)
    if method not in ("nls", "log"):
        raise InputError(f"method = {method!r} is not one of 'nls', 'log'")
    z, p = _sinkage_data(sinkage, pressure, positive_pressure=(method == "log"))
    messages = []
    if n is not None:
        if method != "nls":
            raise InputError("a fixed n needs method = 'nls'")
        n = float(check_range("n", n, 0, lo_open=True))
        if z.size < 1:
            raise InputError(f"{_prefix(label)}no points to fit")
        zn = z**n
        k = float(zn @ p / (zn @ zn))
        fitted = _plate_curve((k, n), z)
        return fit_statistics(
            f"p = k z^n with n = {n:.6g} fixed (eq. 2.1)", ("k",), ("N/m^(n+2)",), [k],
            zn[:, None], p, fitted, confidence, label, messages, "Pa",
            predict=lambda x, s: _plate_curve((x[0], n), s),
            gradient=lambda x, s: np.asarray(s, dtype=float)[..., None] ** n)
    if z.size < 2:
        raise InputError(f"{_prefix(label)}{z.size} point(s) cannot determine k and n: "
                         "a plate record needs two or more")
    if np.unique(z).size < 2:
        raise InputError(f"{_prefix(label)}all points have the same sinkage: k and n "
                         "need two or more sinkages")
    if np.any(p <= 0):
        # the log fit that starts the iteration needs positive pressure
        good = p > 0
        if np.unique(z[good]).size < 2:
            raise InputError(f"{_prefix(label)}fewer than two positive pressures")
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
    x = _least_squares(lambda x: _plate_curve(x, z), lambda x: _plate_gradient(x, z),
                       [k0, n0], [True, True], p, f"{_prefix(label)}p = k z^n")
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
    z, b = np.broadcast_arrays(np.asarray(sinkage, dtype=float), np.asarray(width, dtype=float))
    zn = z**n
    return np.stack([zn / b, zn, (k_c / b + k_phi) * zn * np.log(z)], axis=-1)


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
    confidence = _check_confidence(confidence)
    z, p = _sinkage_data(sinkage, pressure, positive_pressure=False)
    b = check_range("width", width, 0, lo_open=True, unit="m")
    b = np.broadcast_to(b, z.shape).astype(float)
    sizes, groups = np.unique(b, return_inverse=True)
    if sizes.size < 2:
        raise InputError(f"{_prefix(label)}only one plate size (b = {sizes[0]:.6g} m): k_c and "
                         "k_phi need plates of two or more sizes")
    if z.size < 3:
        raise InputError(f"{_prefix(label)}{z.size} points cannot determine k_c, k_phi and n")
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

    x = _least_squares(model, lambda x: _bekker_gradient(x, z, b), [slope, intercept, n0],
                       [False, False, True], p,
                       f"{_prefix(label)}p = (k_c/b + k_phi) z^n")
    messages = []
    if x[0] < 0:
        messages.append(f"{_prefix(label)}k_c = {x[0]:.6g} N/m^(n+1) is negative (reported as "
                        "fitted, not clipped): the plates barely differ, or k_c is near zero")
    if x[1] < 0:
        messages.append(f"{_prefix(label)}k_phi = {x[1]:.6g} N/m^(n+2) is negative (reported "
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


def fit_sinkage(plate, sinkage, pressure, width, joint=True, confidence=0.95):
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

    Returns
    -------
    SinkageFit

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
    return SinkageFit(plates, result, two, dict(result.soil))


# ---------------------------------------------------------------------------
# shear and friction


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
    return check_finite("intercept", intercept) + (
        check_finite("normal_pressure", normal_pressure) * np.tan(np.radians(a)))


def _curve(params, displacement):
    tau_max, K = params
    return shear_stress_development(tau_max, displacement, K)


def _curve_gradient(params, displacement):
    tau_max, K = params
    j = np.asarray(displacement, dtype=float)
    return np.stack([-np.expm1(-j / K), -tau_max * np.exp(-j / K) * j / K**2], axis=-1)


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
        messages.append(f"{_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the data "
                        "give it no standard error")
    elif rel > K_RELATIVE_SE_LIMIT:
        messages.append(f"{_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: standard "
                        f"error {100 * rel:.0f} % of it")
    if j.max() < K_RECORD_LENGTH * K:
        messages.append(f"{_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the record "
                        f"ends at j = {1e3 * j.max():.4g} mm, before 3 K, so the peak stress is "
                        "extrapolated")
    first = j[j > 0].min() if np.any(j > 0) else np.inf
    if first > K_RECORD_LENGTH * K:
        messages.append(f"{_prefix(label)}K = {1e3 * K:.4g} mm is poorly determined: the first "
                        f"displacement, j = {1e3 * first:.4g} mm, is beyond 3 K, so the rise of "
                        "the stress is not resolved")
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
    confidence = _check_confidence(confidence)
    j = check_range("displacement", displacement, 0, unit="m").ravel()
    tau = check_finite("shear_stress", shear_stress).ravel()
    if j.shape != tau.shape:
        raise InputError(f"displacement ({j.size} values) and shear_stress ({tau.size} values) "
                         "must have the same length")
    if j.size < 2 or np.unique(j).size < 2:
        raise InputError(f"{_prefix(label)}tau_max and K need two or more different "
                         "displacements")
    grid = _k_grid(j)
    g = -np.expm1(-j[None, :] / grid[:, None])
    t = (g @ tau) / np.einsum("ij,ij->i", g, g)
    ssr = np.sum((tau[None, :] - t[:, None] * g) ** 2, axis=1)
    best = int(np.argmin(ssr))
    x0 = [t[best] if t[best] != 0 else max(abs(tau).max(), 1.0), grid[best]]
    x = _least_squares(lambda x: _curve(x, j), lambda x: _curve_gradient(x, j), x0,
                       [False, True], tau, f"{_prefix(label)}tau = tau_max (1 - exp(-j/K))")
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
    p = np.asarray(normal_pressure, dtype=float)
    sec2 = 1.0 / np.cos(np.radians(params[1])) ** 2
    return np.stack([np.ones_like(p), p * sec2 * np.pi / 180.0], axis=-1)


def _check_line(names, x, label, messages):
    c, angle = x
    if c < 0:
        messages.append(f"{_prefix(label)}{names[0]} = {c:.6g} Pa is negative (reported as "
                        "fitted, not clipped)")
    if not 0 <= angle < 90:
        messages.append(f"{_prefix(label)}{names[1]} = {angle:.4g} deg is outside [0, 90) deg "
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
    confidence = _check_confidence(confidence)
    names = _surface_names(surface)
    p = check_finite("normal_pressure", normal_pressure).ravel()
    tau = check_finite("peak_stress", peak_stress).ravel()
    if p.shape != tau.shape:
        raise InputError(f"normal_pressure ({p.size} values) and peak_stress ({tau.size} "
                         "values) must have the same length")
    if np.unique(p).size < 2:
        raise InputError(f"{_prefix(label)}{names[0]} and {names[1]} need records at two or "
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
    g = -np.expm1(-j / K)
    limit = coulomb_line(p, c, angle)
    sec2 = 1.0 / np.cos(np.radians(angle)) ** 2
    return np.stack([g, p * sec2 * np.pi / 180.0 * g, -limit * np.exp(-j / K) * j / K**2],
                    axis=-1)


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
    confidence = _check_confidence(confidence)
    names = _surface_names(surface)
    p = check_finite("normal_pressure", normal_pressure).ravel()
    j = check_range("displacement", displacement, 0, unit="m").ravel()
    tau = check_finite("shear_stress", shear_stress).ravel()
    if not p.shape == j.shape == tau.shape:
        raise InputError("normal_pressure, displacement and shear_stress must have the same "
                         "length")
    if np.unique(p).size < 2:
        raise InputError(f"{_prefix(label)}{names[0]} and {names[1]} need records at two or "
                         "more different normal pressures")
    # start: for each K of a grid, c and tan(angle) by linear least squares
    grid = _k_grid(j)
    g = -np.expm1(-j[None, :] / grid[:, None])  # (grid, points)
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
    x = _least_squares(lambda x: _joint(x, p, j), lambda x: _joint_gradient(x, p, j), x0,
                       [False, False, True], tau,
                       f"{_prefix(label)}tau = ({names[0]} + p tan {names[1]})(1 - exp(-j/K))")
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
        messages.append(f"{_prefix(label)}one record: the mean K has no standard error")
    mean = float(v.mean())
    ones = np.ones((v.size, 1))
    result = fit_statistics("K, mean of the records (eqs. 2.6, 4.2)", ("K",), ("m",), [mean], ones,
                         v, np.full(v.size, mean), confidence, label, messages, "m")
    return dataclasses.replace(result, r_squared=np.nan)  # a mean explains no variance


def fit_shear(record, normal_pressure, displacement, shear_stress, surface="rubber",
              method="peaks", confidence=0.95):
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

    Returns
    -------
    ShearFit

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
    confidence = _check_confidence(confidence)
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
    return ShearFit(surface, records, line, k_mean, joint, method, soil)
