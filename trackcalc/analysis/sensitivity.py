r"""Which input moves the answer most: one-at-a-time swings and Sobol variance shares.

Two studies of one result column (the drawbar pull by default) at one slip,
or a few, over the uncertain keys of a case:

* :func:`one_at_a_time`: each key moved by -1 and +1 standard deviation
  from the case's value, the others held; the result at each, the swing
  between them, sorted largest first (the data of a tornado chart,
  :func:`trackcalc.ui.plotting.plot_tornado`);
* :func:`sobol_indices`: the first-order and total Sobol indices, the
  share of the result's variance that each key explains alone and with its
  interactions, with bootstrap intervals
  (:func:`trackcalc.ui.plotting.plot_sobol`).

Both evaluate the model through :func:`~trackcalc.models.batch.batch_sweep`,
in one batch, on any executor.

The inputs
----------
The uncertain keys are the case's :attr:`~trackcalc.models.case.Case.uncertainty`
(its names, or those given).  A key named without a standard deviation, or
any key of a case that gives none, is moved by :data:`DEFAULT_STEP` (10 %)
of its value; for the Sobol indices that step is read as a 95 % normal
interval, a standard deviation of ``0.1 |value| / 1.96``.  Each row of the
results says which it used.  A case without uncertainty and no names given
studies the soil and the drive: the two keys of its shear law (``c_a``,
``delta`` or ``c``, ``phi``), ``K``, ``n``, ``k_c``, ``k_phi``, and the
friction drive's ``pretension``, ``drive_friction`` and ``wrap_angle``
(:data:`DRIVE_KEYS`), which alone move the thrust where the drive limits it
(eq. 4.32): there a soil key's swing is zero, and the study says why.

The distributions are normal, truncated to each key's valid range (the
parameter registry's), as :mod:`trackcalc.analysis.sampling` truncates;
a one-at-a-time step that leaves the range stops at its edge (just inside an
open edge), and the row says so.

Sobol indices
-------------
For a result :math:`Y = f(X_1, \dots, X_p)` of independent inputs,

.. math::

    S_i = \frac{V[E(Y \mid X_i)]}{V(Y)}, \qquad
    S_{Ti} = \frac{E[V(Y \mid X_{\sim i})]}{V(Y)}

(Sobol' 1993; Homma and Saltelli 1996).  They are estimated from two
matrices A and B of N sets (the halves of one scrambled Sobol' sequence of
dimension 2p, mapped through each key's inverse CDF: Saltelli et al. 2010,
section 5) and the p matrices :math:`A_B^{(i)}` (A with column i from B),
N (p + 2) evaluations, by :func:`scipy.stats.sobol_indices`: the
first-order estimator of Saltelli et al. (2010), Table 2 (b),
:math:`V_i \approx \frac1N \sum f(B)(f(A_B^{(i)}) - f(A))`, and the total of
Jansen (1999), Table 2 (f), :math:`V_{Ti} \approx \frac1{2N} \sum
(f(A) - f(A_B^{(i)}))^2`, each over the variance of f(A) and f(B) together.
The same two estimators are SALib's ``sobol.analyze``; scipy, already a
dependency, needs no second package.  Intervals are the percentiles of a
seeded bootstrap over the N rows (:func:`scipy.stats.bootstrap`).

The indices assume independent inputs.  A case whose uncertain keys are
correlated (the fitted ``c_a`` and ``delta`` usually are, strongly) gets
indices of the independent marginals, with a :class:`SensitivityWarning` and
a note in the result: they say how much each key would matter if the keys
varied independently, not how the correlated case's variance divides.

References
----------
Sobol', I. M. (1993). Sensitivity estimates for nonlinear mathematical
models. Mathematical Modelling and Computational Experiments 1, 407–414.

Homma, T. and Saltelli, A. (1996). Importance measures in global sensitivity
analysis of nonlinear models. Reliability Engineering & System Safety 52,
1–17.

Jansen, M. J. W. (1999). Analysis of variance designs for model output.
Computer Physics Communications 117, 35–43.

Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M. and
Tarantola, S. (2010). Variance based sensitivity analysis of model output.
Design and estimator for the total sensitivity index. Computer Physics
Communications 181, 259–270.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd
from scipy import stats

from ..core.errors import InputError
from ..core.parameters import Parameter, parameter
from ..models.batch import NUMERIC_COLUMNS, batch_sweep
from ..models.case import Case
from ..models.results import check_slip
from ..models.sweep import MODELS
from .calibrate import free_parameter

__all__ = ["SensitivityWarning", "SensitivityInput", "OneAtATime", "SobolIndices",
           "sensitivity_inputs", "one_at_a_time", "sobol_indices", "sensitivity_table",
           "result_unit", "step_text", "study_notes", "interaction_notes",
           "DEFAULT_STEP", "INTERVAL_Z", "CONFIDENCE", "BOOTSTRAP_RESAMPLES", "DRIVE_KEYS",
           "CASE_SD", "TEN_PERCENT"]

#: The step of a key without a standard deviation, a fraction of its value [-].
DEFAULT_STEP = 0.10

#: A step without a standard deviation is read as a 95 % normal interval: sd = step / 1.96 [-].
INTERVAL_Z = 1.96

#: Level of the Sobol indices' bootstrap intervals [-].
CONFIDENCE = 0.95

#: Bootstrap resamples of the Sobol intervals [-].
BOOTSTRAP_RESAMPLES = 999

#: The friction drive's keys (eq. 4.32), studied with the soil's when the case gives no
#: uncertainty: where the drive limits the thrust, only they (and the resistances) move it.
DRIVE_KEYS = ("track.pretension", "track.drive_friction", "track.wrap_angle")

#: The ``source`` of a key's step: the case's sd, or :data:`DEFAULT_STEP` of its value.
CASE_SD = "case sd"
#: The ``source`` of a key moved by :data:`DEFAULT_STEP` of its value (no sd in the case).
TEN_PERCENT = f"{100 * DEFAULT_STEP:g} % of value"

#: A swing below this share of the largest at its slip counts as none (the notes) [-].
_NO_SWING = 1e-3

#: A total Sobol index this large (its interval clear of 0) is a large one (the notes) [-].
_LARGE_ST = 0.05


class SensitivityWarning(UserWarning):
    """A sensitivity study that answers a narrower question than asked (correlations ignored)."""


class SensitivityInput(NamedTuple):
    """One key of a sensitivity study.

    Attributes: ``name`` (``"soil.K"``), ``parameter`` (the registry entry),
    ``value`` (the case's, SI, degrees for angles), ``step`` (the
    one-at-a-time step, SI), ``sd`` (the Sobol standard deviation, SI),
    ``source`` (``"case sd"`` or ``"10 % of value"``).
    """

    name: str
    parameter: Parameter
    value: float
    step: float
    sd: float
    source: str


def result_unit(result: str) -> tuple[str, float]:
    """The display unit of a result column and its SI value: forces in kN, ratios as they are.

    Examples
    --------
    >>> result_unit("drawbar_pull_N"), result_unit("tractive_efficiency")
    (('kN', 1000.0), ('%', 0.01))
    """
    if result.endswith("_N"):
        return "kN", 1e3
    if result == "tractive_efficiency":
        return "%", 1e-2
    return "-", 1.0


def _default_names(case: Case) -> list[str]:
    shear = case.shear_law.keys
    soil = [f"soil.{k}" for k in (*shear, "K", "n", "k_c", "k_phi")]
    # a drive key of value 0 (no pretension: no thrust at all) has no 10 % step
    drive = [k for k in DRIVE_KEYS if getattr(case.track, k.split(".")[1]) not in (None, 0.0)]
    return soil + drive


def step_text(sources, sign="±") -> str:
    """How the keys were moved, from their ``source`` values: ``"±1 sd"``, ``"±10 %"`` or both.

    Parameters
    ----------
    sources : iterable of str
        each key's :attr:`SensitivityInput.source` (:data:`CASE_SD` or :data:`TEN_PERCENT`) [-]
    sign : str, optional
        the sign written before the step, ``"±"``, ``"+-"``, ``"−"`` or ``"+"`` [-]

    Examples
    --------
    >>> step_text(["case sd"]), step_text(["10 % of value"]), step_text(["case sd",
    ...     "10 % of value"], "−")
    ('±1 sd', '±10 %', '−1 sd or −10 %')
    """
    kinds = set(sources)
    parts = []
    if CASE_SD in kinds:
        parts.append(f"{sign}1 sd")
    if kinds - {CASE_SD}:
        parts.append(f"{sign}{100 * DEFAULT_STEP:g} %")
    return " or ".join(parts)


def sensitivity_inputs(case: Case, names=None) -> list[SensitivityInput]:
    """The keys a sensitivity study moves, with their values, steps and standard deviations.

    Parameters
    ----------
    case : Case
        the case; its :attr:`~trackcalc.models.case.Case.uncertainty` gives
        the standard deviations
    names : sequence of str or str, optional
        the keys, ``"soil.K"`` or ``"K"`` (a comma-separated string too);
        default the case's uncertain keys, or, without any, the soil keys
        (the shear law's two, K, n, k_c, k_phi) and the drive's
        (:data:`DRIVE_KEYS`, those not zero) [-]

    Returns
    -------
    list of SensitivityInput

    Raises
    ------
    InputError
        for an unknown or non-numeric key, one given twice, one without a
        value in the case, or one of value zero without a standard deviation
        (10 % of zero is no step).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> [(i.name, i.step, i.source) for i in sensitivity_inputs(default_case(), "K, c_a")]
    [('soil.K', 0.0025, '10 % of value'), ('soil.c_a', 269.0, '10 % of value')]
    """
    unc = case.uncertainty
    given = dict(zip(unc.names, unc.sd, strict=True)) if unc else {}
    if names is None:
        names = list(given) if given else _default_names(case)
    elif isinstance(names, str):
        names = [n for n in names.split(",") if n.strip()]
    out, seen = [], set()
    for raw in names:
        table, p = free_parameter(raw)
        name = f"{table}.{p.key}"
        if name in seen:
            raise InputError(f"sensitivity key {name} is given twice")
        seen.add(name)
        value = getattr(getattr(case, table), p.key)
        if value is None:
            raise InputError(f"{name} has no value in the case: give one to study it")
        value = float(value)
        if name in given:
            sd = float(given[name])
            step, source = sd, CASE_SD
        else:
            if value == 0.0:
                raise InputError(f"{name} = 0 in the case: {100 * DEFAULT_STEP:g} % of it is no "
                                 "step; give it an sd ({ value = ..., sd = ... })")
            step = DEFAULT_STEP * abs(value)
            sd, source = step / INTERVAL_Z, TEN_PERCENT
        if not sd > 0.0:
            raise InputError(f"{name}: its sd = {sd:g} must be > 0 for a sensitivity study")
        out.append(SensitivityInput(name, p, value, step, sd, source))
    if not out:
        raise InputError("a sensitivity study needs at least one key")
    return out


def _edges(p: Parameter, scale: float) -> tuple[float, float]:
    """The valid range's ends, just inside an open end (by 1e-9 of the key's scale) [SI]."""
    room = 1e-9 * scale
    lo = -np.inf if p.lo is None else float(p.lo) + (room if p.lo_open else 0.0)
    hi = np.inf if p.hi is None else float(p.hi) - (room if p.hi_open else 0.0)
    return lo, hi


def _check(model: str, result: str) -> None:
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {model!r}; valid models: {', '.join(MODELS)}")
    if result not in NUMERIC_COLUMNS:
        raise InputError(f"unknown result {result!r}; valid results: "
                         f"{', '.join(NUMERIC_COLUMNS)}")


def _solve(case, model, names, values, slip, result, executor, what, every=False):
    batch = batch_sweep(case, model, names, values, slip, executor=executor)
    if not batch.ok.all():
        bad = np.flatnonzero(~batch.ok)
        first = int(bad[0])
        row = ", ".join(f"{n} = {v:.6g}" for n, v in zip(names, values[first], strict=True))
        raise InputError(f"the {model} model refused {bad.size} of {len(values)} {what} "
                         f"(first: {row}: {batch.errors[first]}); narrow the sd of the key "
                         "that causes it, or leave it out")
    return batch.columns if every else batch.columns[result]


@dataclass(frozen=True, eq=False)
class OneAtATime:
    """One-at-a-time swings of a result: each key at -1 and +1 sd, the others at the case's value.

    Attributes
    ----------
    model, result : str
        the model and the result column [-]
    slip : ndarray
        the slips [-]
    base : ndarray
        the result at the case's values, one per slip [SI unit of the result]
    table : pandas.DataFrame
        one row per slip and key, sorted by slip, then by swing, largest
        first: ``slip``, ``name``, ``label``, ``unit`` (display unit of the
        key), ``scale`` (SI per display unit), ``value``, ``step``,
        ``source``, ``low_value``, ``high_value`` (SI; degrees), ``low_edge``,
        ``high_edge`` (True where the step stopped at the valid range's
        edge), ``base_result``, ``low_result``, ``high_result``, ``swing``
        (``|high - low|``, in the result's SI unit), ``drive_limited`` (True
        where the friction drive limits the thrust at the case's values, at
        that slip)
    notes : tuple of str
        how the steps were chosen, where the drive limits the thrust and
        which swings are zero for that reason, as sentences [-]
    drive_limited : ndarray of bool, shape (M,)
        whether the friction drive (eq. 4.32) limits the thrust at the
        case's values, per slip [-]
    soil_thrust, tractive_effort : ndarray, shape (M,)
        the soil's thrust and the tractive effort the drive transmits at the
        case's values (vehicle totals; they differ where the drive limits) [N]
    names : tuple of str
        the keys moved, in the order they were given [-]
    """

    model: str
    result: str
    slip: np.ndarray
    base: np.ndarray
    table: pd.DataFrame
    notes: tuple = ()
    drive_limited: np.ndarray | None = None
    soil_thrust: np.ndarray | None = None
    tractive_effort: np.ndarray | None = None
    names: tuple = ()

    @property
    def step(self) -> str:
        """How the keys were moved: ``"±1 sd"``, ``"±10 %"`` or ``"±1 sd or ±10 %"``."""
        return step_text(self.table["source"])

    def summary(self) -> str:
        """The table in display units, one block per slip, and the notes."""
        unit, scale = result_unit(self.result)
        lines = []
        w = max([16] + [len(n) + 2 for n in self.table["name"]])  # the key column
        for i, base in zip(self.slip, self.base, strict=True):
            rows = self.table[self.table["slip"] == i]
            lines.append(f"one at a time, {self.model} model, {self.result} at slip {i:g}: "
                         f"{base / scale:.4g} {unit} at the case's values")
            head = (f"  {'key':<{w}}{'value':>10}{'-step':>10}{'+step':>10}{'unit':>12}"
                    f"{'at -step':>11}{'at +step':>11}{'swing':>10}  step"
                    + ("" if unit == "-" else f" (results in {unit})"))
            lines += [head, "  " + "-" * (len(head) + 10)]
            for r in rows.itertuples():
                edge = [s for s, e in (("-", r.low_edge), ("+", r.high_edge)) if e]
                lines.append(
                    f"  {r.name:<{w}}{r.value / r.scale:>10.4g}{r.low_value / r.scale:>10.4g}"
                    f"{r.high_value / r.scale:>10.4g}{r.unit:>12}"
                    f"{r.low_result / scale:>11.4g}{r.high_result / scale:>11.4g}"
                    f"{r.swing / scale:>10.4g}  {r.source}"
                    + (f", {' and '.join(edge)} at the range's edge" if edge else ""))
        lines += [f"  {n}" for n in self.notes]
        return "\n".join(lines)


def one_at_a_time(case: Case, model: str, slip, names=None, result: str = "drawbar_pull_N",
                  executor=None) -> OneAtATime:
    """The result with each uncertain key at -1 and +1 standard deviation: a tornado chart's data.

    Parameters
    ----------
    case : Case
        the case; its uncertainty gives the standard deviations
    model : str
        a model name [-]
    slip : float or array_like
        the slip, or a few, in [0, 1] [-]
    names : sequence of str or str, optional
        the keys (:func:`sensitivity_inputs`) [-]
    result : str, optional
        a numeric result column (:data:`~trackcalc.models.batch.NUMERIC_COLUMNS`) [-]
    executor : concurrent.futures.Executor, optional
        where to solve the 2p + 1 sets (:func:`~trackcalc.models.batch.batch_sweep`)

    Returns
    -------
    OneAtATime

    Raises
    ------
    InputError
        for an unknown model, result or key, or a set the model refuses.

    Notes
    -----
    A step that would leave the key's valid range stops at its edge (just
    inside an open edge: 1e-9 of the key's value or step); the row's
    ``low_edge``/``high_edge`` says so.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> oat = one_at_a_time(default_case(), "uniform", 0.2, names="K, internal_loss")
    >>> oat.table[["name", "swing"]].round(1).values.tolist()
    [['soil.K', 275.3], ['track.internal_loss', 93.7]]
    """
    _check(model, result)
    i = np.atleast_1d(check_slip(slip)).ravel()
    inputs = sensitivity_inputs(case, names)
    p = len(inputs)
    names = [x.name for x in inputs]
    base_row = np.array([x.value for x in inputs])
    values = np.tile(base_row, (2 * p + 1, 1))
    low_edge, high_edge = [], []
    for j, x in enumerate(inputs):
        lo, hi = _edges(x.parameter, max(abs(x.value), x.step))
        low, high = x.value - x.step, x.value + x.step
        low_edge.append(low < lo)
        high_edge.append(high > hi)
        values[1 + j, j] = max(low, lo)
        values[1 + p + j, j] = min(high, hi)
    columns = _solve(case, model, names, values, i, result, executor, "one-at-a-time sets",
                     every=True)
    out = columns[result]
    thrust, effort = columns["soil_thrust_N"], columns["tractive_effort_N"]
    # the drive's limit caps the thrust (models.results.track_result): min(soil, limit)
    limited = thrust[0] > effort[0]
    rows = []
    for m, s in enumerate(i):
        for j, x in enumerate(inputs):
            lo_r, hi_r = float(out[1 + j, m]), float(out[1 + p + j, m])
            rows.append(dict(
                slip=float(s), name=x.name, label=x.parameter.label,
                unit=x.parameter.display_unit, scale=x.parameter.scale, value=x.value,
                step=x.step, source=x.source, low_value=float(values[1 + j, j]),
                high_value=float(values[1 + p + j, j]), low_edge=bool(low_edge[j]),
                high_edge=bool(high_edge[j]), base_result=float(out[0, m]), low_result=lo_r,
                high_result=hi_r, swing=abs(hi_r - lo_r), drive_limited=bool(limited[m])))
    table = pd.DataFrame(rows)
    table["_order"] = np.tile(np.arange(p), i.size)
    table = (table.sort_values(["slip", "swing", "_order"], ascending=[True, False, True],
                               kind="stable").drop(columns="_order").reset_index(drop=True))
    notes = [_moved_note(inputs)]
    notes += _drive_notes(table, i, limited, thrust[0], effort[0], names)
    for j, x in enumerate(inputs):
        for side, hit in (("-", low_edge[j]), ("+", high_edge[j])):
            if hit:
                notes.append(f"{x.name}: the {side}step leaves the valid range "
                             f"{x.parameter.range_text()} {x.parameter.unit}; it stops at the "
                             "range's edge".replace(" ;", ";"))
    return OneAtATime(model, result, i, out[0].astype(float), table, tuple(notes),
                      np.asarray(limited, dtype=bool), thrust[0].astype(float),
                      effort[0].astype(float), tuple(names))


def _moved_note(inputs) -> str:
    """How the keys were moved, and which: the first note of a one-at-a-time study."""
    pct = f"{100 * DEFAULT_STEP:g} %"
    ten = [x.name for x in inputs if x.source != CASE_SD]
    if len(ten) == len(inputs):
        return (f"the case gives no sd: each key moved by -{pct} and +{pct} of its value, one "
                f"at a time, the others at the case's values; keys moved: {', '.join(ten)}")
    text = (f"each key moved by -1 and +1 sd (the case's), or by +-{pct} of its value where "
            "the case gives no sd; the others at the case's values")
    return text + (f" (+-{pct}: {', '.join(ten)})" if ten else "")


def _drive_notes(table, slips, limited, thrust, effort, names) -> list[str]:
    """Where the drive limits the thrust: say so, and which swings are zero because of it."""
    notes = []
    for m, s in enumerate(slips):
        if not limited[m]:
            continue
        rows = table[table["slip"] == float(s)]
        tol = 1e-9 * max(abs(float(thrust[m])), abs(float(rows["base_result"].iloc[0])))
        zero = [r.name for r in rows.itertuples() if r.swing <= tol]
        text = (f"at slip {float(s):g} the drive limits the thrust: the soil would give "
                f"{thrust[m] / 1e3:.4g} kN, the drive transmits {effort[m] / 1e3:.4g} kN "
                "(eq. 4.32), so the soil's keys cannot move it")
        if zero:
            text += f"; {', '.join(zero)} swing 0 for that reason"
        if not set(DRIVE_KEYS) & set(names):
            text += (f"; study {', '.join(DRIVE_KEYS)} (the drive's keys) to see what moves it")
        notes.append(text)
    return notes


@dataclass(frozen=True, eq=False)
class SobolIndices:
    """First-order and total Sobol indices of a result, with bootstrap intervals.

    Attributes
    ----------
    model, result : str
        the model and the result column [-]
    slip : ndarray, shape (M,)
        the slips [-]
    names : tuple of str
        the keys, ``table.key`` [-]
    inputs : tuple of SensitivityInput
        their values and standard deviations [-]
    first_order, total_order : ndarray, shape (M, p)
        the indices at each slip [-]
    first_interval, total_interval : ndarray, shape (M, p, 2)
        their bootstrap intervals at :attr:`confidence` [-]
    mean, sd : ndarray, shape (M,)
        mean and standard deviation of the result over f(A) and f(B)
        [SI unit of the result]
    n, seed, evaluations : int
        the base sample size (a power of 2), the seed, the model
        evaluations, ``n (p + 2)`` [-]
    confidence : float
        level of the intervals [-]
    correlated : tuple of str
        the correlations of the case between the keys that the indices
        ignore, ``"soil.c_a, soil.delta = -0.93"``; empty if none [-]
    notes : tuple of str
        the distributions, the estimators, the correlation caveat [-]
    """

    model: str
    result: str
    slip: np.ndarray
    names: tuple
    inputs: tuple
    first_order: np.ndarray
    total_order: np.ndarray
    first_interval: np.ndarray
    total_interval: np.ndarray
    mean: np.ndarray
    sd: np.ndarray
    n: int
    seed: int
    evaluations: int
    confidence: float = CONFIDENCE
    correlated: tuple = ()
    notes: tuple = ()

    @property
    def table(self) -> pd.DataFrame:
        """One row per slip and key: ``slip``, ``name``, ``label``, ``S1``, ``S1_lo``,
        ``S1_hi``, ``ST``, ``ST_lo``, ``ST_hi``, ``sd`` (SI), ``source``; sorted by slip,
        then by ST, largest first."""
        rows = []
        for m, s in enumerate(self.slip):
            for j, x in enumerate(self.inputs):
                rows.append(dict(
                    slip=float(s), name=x.name, label=x.parameter.label,
                    S1=float(self.first_order[m, j]), S1_lo=float(self.first_interval[m, j, 0]),
                    S1_hi=float(self.first_interval[m, j, 1]),
                    ST=float(self.total_order[m, j]), ST_lo=float(self.total_interval[m, j, 0]),
                    ST_hi=float(self.total_interval[m, j, 1]), sd=x.sd, source=x.source,
                    _order=j))
        table = pd.DataFrame(rows)
        return (table.sort_values(["slip", "ST", "_order"], ascending=[True, False, True],
                                  kind="stable").drop(columns="_order").reset_index(drop=True))

    def summary(self) -> str:
        """The indices with their intervals, one block per slip, and the notes."""
        unit, scale = result_unit(self.result)
        pct = f"{100 * self.confidence:g} %"
        lines = []
        table = self.table
        w = max([16] + [len(n) + 2 for n in self.names])  # the key column
        for m, s in enumerate(self.slip):
            lines.append(f"Sobol indices, {self.model} model, {self.result} at slip {s:g}: "
                         f"mean {self.mean[m] / scale:.4g} {unit}, sd {self.sd[m] / scale:.3g} "
                         f"{unit} ({self.n} x {len(self.names) + 2} = {self.evaluations} "
                         f"evaluations, seed {self.seed}; {pct} intervals)")
            head = (f"  {'key':<{w}}{'sd':>10}{'unit':>12}{'S1':>8}{'[' + pct + ']':>19}"
                    f"{'ST':>8}{'[' + pct + ']':>19}  sd from")
            lines += [head, "  " + "-" * (len(head) + 8)]
            for r in table[table["slip"] == s].itertuples():
                p = parameter(*r.name.split("."))
                lines.append(
                    f"  {r.name:<{w}}{r.sd / p.scale:>10.4g}{p.display_unit:>12}{r.S1:>8.3f}"
                    f"{f'[{r.S1_lo:.3f}, {r.S1_hi:.3f}]':>19}{r.ST:>8.3f}"
                    f"{f'[{r.ST_lo:.3f}, {r.ST_hi:.3f}]':>19}  {r.source}")
        lines += [f"  {n}" for n in self.notes]
        return "\n".join(lines)


def _is_power_of_two(n) -> bool:
    return (not isinstance(n, bool) and isinstance(n, (int, np.integer)) and n >= 2
            and not n & (n - 1))


def _distribution(x: SensitivityInput):
    """The normal of a key, truncated to its valid range, and the mass the range cuts off."""
    lo, hi = _edges(x.parameter, max(abs(x.value), x.sd))
    a, b = (lo - x.value) / x.sd, (hi - x.value) / x.sd
    cut = float(stats.norm.cdf(a) + stats.norm.sf(b))
    return stats.truncnorm(a, b, loc=x.value, scale=x.sd), cut


def _correlations(case: Case, names) -> list[str]:
    unc = case.uncertainty
    if not unc:
        return []
    index = {n: k for k, n in enumerate(unc.names)}
    rho = np.asarray(unc.correlation, dtype=float)
    out = []
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            if names[a] in index and names[b] in index:
                r = rho[index[names[a]], index[names[b]]]
                if r != 0.0:
                    out.append(f"{names[a]}, {names[b]} = {r:.3g}")
    return out


def _indices(f_a, f_b, f_ab):
    """scipy's Saltelli 2010 / Jansen 1999 estimates from the evaluations: (2, M, p)."""
    m, n = f_a.shape
    if m == 1 and f_ab.shape[0] == 1:  # scipy squeezes one key at one slip to a scalar and
        f_a, f_b, f_ab = (np.concatenate([f, f], axis=-2) for f in (f_a, f_b, f_ab))  # fails
    res = stats.sobol_indices(func={"f_A": f_a, "f_B": f_b, "f_AB": f_ab}, n=n)
    first = np.asarray(res.first_order, dtype=float).reshape(f_a.shape[0], -1)[:m]
    total = np.asarray(res.total_order, dtype=float).reshape(f_a.shape[0], -1)[:m]
    return np.stack([first, total])


def sobol_indices(case: Case, model: str, slip, names=None, result: str = "drawbar_pull_N",
                  n: int = 1024, seed: int = 0, executor=None) -> SobolIndices:
    """First-order and total Sobol indices of a result over the case's uncertain keys.

    Parameters
    ----------
    case : Case
        the case; its uncertainty gives the standard deviations
    model : str
        a model name [-]
    slip : float or array_like
        the slip, or a few, in [0, 1] [-]
    names : sequence of str or str, optional
        the keys (:func:`sensitivity_inputs`) [-]
    result : str, optional
        a numeric result column [-]
    n : int, optional
        base sample size, a power of 2 (the balance of Sobol' points);
        the model is solved ``n (p + 2)`` times [-]
    seed : int, optional
        seed of the scrambled Sobol' sequence and of the bootstrap: the same
        seed gives the same indices and intervals [-]
    executor : concurrent.futures.Executor, optional
        where to solve the sets (:func:`~trackcalc.models.batch.batch_sweep`)

    Returns
    -------
    SobolIndices

    Raises
    ------
    InputError
        for an unknown model, result or key, ``n`` not a power of 2, or a
        set the model refuses.

    Warns
    -----
    SensitivityWarning
        if the case correlates some of the keys: the indices are those of
        the independent marginals.

    Notes
    -----
    Each key is normal with the case's mean and sd, truncated to its valid
    range; the keys are independent.  Estimators: Saltelli et al. (2010)
    for the first order, Jansen (1999) for the total, through
    :func:`scipy.stats.sobol_indices`; intervals from a percentile bootstrap
    of the n rows, seeded.  See the module's docstring.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> s = sobol_indices(default_case(), "uniform", 0.2, names="K, c_a", n=64)
    >>> s.first_order.round(2).tolist(), s.evaluations
    ([[0.19, 0.8]], 256)
    """
    _check(model, result)
    if not _is_power_of_two(n):
        good = 2 ** max(1, int(np.round(np.log2(max(float(n), 2.0)))))
        raise InputError(f"samples = {n!r} must be a power of 2 (the balance of Sobol' "
                         f"points), e.g. {good}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed = {seed!r} must be a whole number >= 0")
    i = np.atleast_1d(check_slip(slip)).ravel()
    inputs = sensitivity_inputs(case, names)
    p = len(inputs)
    names = tuple(x.name for x in inputs)
    notes = []
    correlated = _correlations(case, names)
    if correlated:
        text = ("Sobol indices assume independent inputs; the case correlates "
                + "; ".join(correlated) + ": these indices are those of the independent "
                "marginals (each key's own distribution, the correlations ignored), not the "
                "variance shares of the correlated case")
        warnings.warn(text, SensitivityWarning, stacklevel=2)
        notes.append(text)
    dists, cuts = zip(*(_distribution(x) for x in inputs), strict=True)
    rng = np.random.default_rng(seed)
    # one scrambled Sobol' sequence of dimension 2p, its halves A and B (Saltelli 2010, sec. 5)
    u = stats.qmc.Sobol(d=2 * p, scramble=True, rng=rng).random(n)
    a = np.column_stack([d.ppf(u[:, j]) for j, d in enumerate(dists)])
    b = np.column_stack([d.ppf(u[:, p + j]) for j, d in enumerate(dists)])
    ab = np.tile(a, (p, 1, 1))  # (p, n, p): A with column j taken from B
    for j in range(p):
        ab[j, :, j] = b[:, j]
    values = np.concatenate([a, b, ab.reshape(p * n, p)])
    out = _solve(case, model, names, values, i, result, executor, "sampled sets").T  # (M, .)
    f_a, f_b = out[:, :n], out[:, n:2 * n]
    f_ab = out[:, 2 * n:].reshape(i.size, p, n).transpose(1, 0, 2)  # (p, M, n)
    est = _indices(f_a, f_b, f_ab)
    boot = stats.bootstrap(
        (np.arange(n),), lambda k: _indices(f_a[:, k], f_b[:, k], f_ab[..., k]).ravel(),
        n_resamples=BOOTSTRAP_RESAMPLES, confidence_level=CONFIDENCE, method="percentile",
        vectorized=False, rng=np.random.default_rng([seed, 1]))
    with np.errstate(invalid="ignore"):  # a constant result: the bootstrap's interval is NaN
        low = np.where(np.isfinite(boot.confidence_interval.low),
                       boot.confidence_interval.low, est.ravel()).reshape(est.shape)
        high = np.where(np.isfinite(boot.confidence_interval.high),
                        boot.confidence_interval.high, est.ravel()).reshape(est.shape)
    both = np.concatenate([f_a, f_b], axis=1)
    pct = f"{100 * DEFAULT_STEP:g} %"
    if all(x.source != CASE_SD for x in inputs):
        notes.append(f"the case gives no sd: each key normal with sd = {pct} of its value / "
                     f"{INTERVAL_Z:g} (+-{pct} as a 95 % interval), truncated to its valid "
                     f"range; the keys independent; keys: {', '.join(names)}")
    else:
        notes.append("each key normal with the case's sd (or, without one, sd = "
                     f"{pct} of its value / {INTERVAL_Z:g}: +-{pct} as a 95 % interval), "
                     "truncated to its valid range; the keys independent")
    for x, cut in zip(inputs, cuts, strict=True):
        if cut > 1e-6:
            notes.append(f"{x.name}: the valid range {x.parameter.range_text()} cuts "
                         f"{100 * cut:.3g} % of its normal off (truncated)")
    notes.append("estimators: Saltelli et al. (2010) first order, Jansen (1999) total "
                 f"(scipy.stats.sobol_indices); {100 * CONFIDENCE:g} % percentile bootstrap "
                 f"intervals of {BOOTSTRAP_RESAMPLES} resamples")
    return SobolIndices(
        model, result, i, names, tuple(inputs), est[0], est[1],
        np.stack([low[0], high[0]], axis=-1), np.stack([low[1], high[1]], axis=-1),
        both.mean(axis=1), both.std(axis=1), int(n), int(seed), int(values.shape[0]),
        CONFIDENCE, tuple(correlated), tuple(notes))


def study_notes(oat: OneAtATime, indices: SobolIndices | None = None) -> list[str]:
    """The notes of both studies, and why a key with no swing can have a large Sobol index.

    The one-at-a-time notes, then the Sobol notes, then, for each key whose
    swing is none (below 1e-3 of the largest at its slip) while its total
    Sobol index is large (at least 0.05, its interval clear of 0), one
    sentence: a step of one key from the case's values cannot show an effect
    that needs other keys moved too (an interaction, such as the drive's
    limit deciding whether the soil's thrust counts) or a larger move (a
    nonlinearity); the total index counts both.

    Parameters
    ----------
    oat : OneAtATime
        the one-at-a-time study [-]
    indices : SobolIndices, optional
        the Sobol indices at the same slips [-]

    Returns
    -------
    list of str
        the sentences [-]
    """
    notes = list(oat.notes)
    if indices is None:
        return notes
    return notes + [n for n in indices.notes if n not in notes] + interaction_notes(oat, indices)


def interaction_notes(oat: OneAtATime, indices: SobolIndices) -> list[str]:
    """Why a key has no one-at-a-time swing but a large total Sobol index, where one has.

    The sentences :func:`study_notes` ends with (see there); none where no key is so.

    Parameters
    ----------
    oat : OneAtATime
        the one-at-a-time study [-]
    indices : SobolIndices
        the Sobol indices at the same slips [-]

    Returns
    -------
    list of str
        one sentence per such key and slip [-]
    """
    notes = []
    unit, scale = result_unit(oat.result)
    st = indices.table
    for m, s in enumerate(oat.slip):
        rows = oat.table[oat.table["slip"] == float(s)]
        largest = float(rows["swing"].max())
        here = st[np.isclose(st["slip"], float(s), rtol=0.0, atol=1e-12)].set_index("name")
        limited = oat.drive_limited is not None and bool(oat.drive_limited[m])
        for r in rows.itertuples():
            if r.name not in here.index:
                continue
            total, low = float(here.at[r.name, "ST"]), float(here.at[r.name, "ST_lo"])
            if r.swing <= _NO_SWING * largest and total >= _LARGE_ST and low > 0.0:
                why = ("an interaction: here the drive's limit decides whether the soil's "
                       "thrust counts" if limited and r.name not in DRIVE_KEYS
                       else "an interaction")
                notes.append(
                    f"{r.name} at slip {float(s):g}: a swing of {r.swing / scale:.3g} {unit} one "
                    f"at a time but a total Sobol index of {total:.2f}: it moves the result "
                    f"only together with other keys ({why}) or over a wider range than its "
                    "step (a nonlinearity), which one key stepped from the case's values "
                    "cannot show; the total index counts both".replace(" - one", " one"))
    return notes


def sensitivity_table(oat: OneAtATime, indices: SobolIndices | None = None) -> pd.DataFrame:
    """Both studies in one table, one row per slip and key, in the one-at-a-time order.

    Columns: ``slip``, ``name``, ``label``, ``unit``, ``value``, ``step``,
    ``source``, ``low_value``, ``high_value`` (SI; the key's display unit is
    ``unit``, its SI value ``scale``), ``low_edge``, ``high_edge``,
    ``base_result``, ``low_result``, ``high_result``, ``swing`` (the result's
    SI unit), ``drive_limited`` and, with ``indices`` at the same slips, ``sobol_sd`` (SI),
    ``S1``, ``S1_lo``, ``S1_hi``, ``ST``, ``ST_lo``, ``ST_hi``.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> case = default_case()
    >>> t = sensitivity_table(one_at_a_time(case, "uniform", 0.2, names="K"),
    ...                       sobol_indices(case, "uniform", 0.2, names="K", n=8))
    >>> t[["name", "swing", "ST"]].round(1).values.tolist()  # n = 8: a rough ST
    [['soil.K', 275.3, 1.2]]
    """
    table = oat.table.drop(columns="scale").copy()
    if indices is None:
        return table
    s = indices.table.drop(columns=["label", "source"]).rename(columns={"sd": "sobol_sd"})
    return table.merge(s, on=["slip", "name"], how="left", validate="one_to_one")
