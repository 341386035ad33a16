"""A sweep over several models that reports a failing model instead of stopping at it.

:func:`~trackcalc.models.sweep.sweep` raises at the first model that
fails, as an API should: a caller that asked for four models and gets three
has to know.  A user who asked for four wants the three that solve, and to
be told why the fourth did not.  :func:`sweep_models` gives both: a
:class:`SweepOutcome` whose ``frame`` holds the rows of every model at the
slips it solves (the same rows, bit for bit, as :func:`~trackcalc.models.sweep.sweep` gives for a
model that solves everywhere) and whose ``failures`` say, per model that
failed, why, at which slips, and from which slip on it solves
(:class:`ModelFailure`).  It also returns the warnings a user should see
once: the case's plausibility warnings that the models raise (a soil that
barely sinks, D30) and the zero-slip thrust of a curved contact that is a
large share of the largest (:func:`zero_slip_thrust_warning`, D27).

:func:`model_rows` is the part for one model: its rows where it solves, its
failure where not.  :func:`performance_summary` and :func:`performance_text`
say per model what a status line should: the drawbar pull at a reference
slip (20 %, interpolated between the sweep's points where it is none of
them) and where the tractive efficiency peaks.

Decisions D33 and D34 of docs/model.md.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..core.errors import PlausibilityWarning, StickSlipWarning, TrackcalcError
from ..core.parameters import FLAT_MODELS
from .case import Case
from .results import RESULT_COLUMNS
from .sweep import result_columns, solve_model, sweep_arguments
from .validity import check_load_bearing

__all__ = ["ModelFailure", "SweepOutcome", "sweep_models", "model_rows",
           "zero_slip_thrust_warning", "ZERO_SLIP_THRUST_FRACTION", "REFERENCE_SLIP",
           "performance_summary", "performance_text", "slip_ranges_text"]

#: A curved contact whose soil thrust at zero slip exceeds this fraction of its largest
#: over the sweep is warned of (D34) [-].
ZERO_SLIP_THRUST_FRACTION = 0.25

#: The slip at which a status line gives the drawbar pull [-].
REFERENCE_SLIP = 0.2


def slip_ranges_text(slips, of=None, most=6) -> str:
    """Slips as percentages, runs of consecutive sweep points joined: ``"0–12.5 %, 40 %"``.

    Parameters
    ----------
    slips : sequence of float
        the slips to name [-]
    of : sequence of float, optional
        the sweep they belong to: a run is a stretch of consecutive points of
        it; default ``slips`` itself (every slip its own run unless equally
        spaced neighbours) [-]
    most : int, optional
        runs named at most; the rest are counted [-]

    Examples
    --------
    >>> slip_ranges_text([0.0, 0.025, 0.05, 0.4], of=[0.0, 0.025, 0.05, 0.075, 0.4])
    '0–5 %, 40 %'
    """
    s = np.unique(np.asarray(slips, dtype=float))
    if s.size == 0:
        return "no slip"
    grid = np.unique(np.asarray(of if of is not None and len(of) else s, dtype=float))
    pos = np.searchsorted(grid, s)
    runs, start = [], 0
    for k in range(1, s.size + 1):
        if k == s.size or pos[k] != pos[k - 1] + 1:
            runs.append((s[start], s[k - 1]))
            start = k
    words = [f"{100 * a:.4g} %" if a == b else f"{100 * a:.4g}–{100 * b:.4g} %"
             for a, b in runs[:most]]
    if len(runs) > most:
        words.append(f"and {len(runs) - most} more stretches")
    return ", ".join(words)


@dataclass(frozen=True)
class ModelFailure:
    """A model that has no result at some (or all) of the slips asked for.

    Attributes
    ----------
    model : str
        the model [-]
    reason : str
        the model's own message at the first slip it failed at [-]
    failed_slips : tuple of float
        the slips without a result, ascending [-]
    solves_from : float or None
        the smallest slip of the sweep above every failed one, where the
        model solves from that slip on to the end of the sweep; None where
        it fails at the sweep's largest slip [-]
    n_slips : int
        the slips asked for [-]
    """

    model: str
    reason: str
    failed_slips: tuple
    solves_from: float | None
    n_slips: int
    slips: tuple = field(default=(), repr=False)  # the sweep's slips, for the text

    @property
    def everywhere(self) -> bool:
        """Whether the model has no result at any slip."""
        return len(self.failed_slips) == self.n_slips

    def describe(self) -> str:
        """One line: the model, where it has no result, from where it solves, and why.

        Examples
        --------
        >>> f = ModelFailure("trapezoidal", "trapezoidal model: no equilibrium at slip = 0",
        ...                  (0.0, 0.1), 0.2, 4, (0.0, 0.1, 0.2, 0.3))
        >>> print(f.describe())  # doctest: +NORMALIZE_WHITESPACE
        trapezoidal model: no result at 2 of 4 slips (0–10 %), solves from 20 % on: no
        equilibrium at slip = 0
        """
        if self.everywhere:
            text = f"{self.model} model: no result at any of the {self.n_slips} slips"
        else:
            text = (f"{self.model} model: no result at {len(self.failed_slips)} of "
                    f"{self.n_slips} slips ({slip_ranges_text(self.failed_slips, self.slips)})")
        if self.solves_from is not None:
            text += f", solves from {100 * self.solves_from:.4g} % on"
        reason = self.reason
        for prefix in (f"{self.model} model: ", f"{self.model}: "):
            if reason.startswith(prefix):
                reason = reason[len(prefix):]
        return f"{text}: {reason}"


@dataclass(frozen=True, eq=False)
class SweepOutcome:
    """What :func:`sweep_models` found: the rows computed, the models that failed, the warnings.

    Attributes
    ----------
    frame : pandas.DataFrame
        the columns of :func:`~trackcalc.models.sweep.sweep`, one row per
        model and slip it solved, the models in the order asked, each at its
        slips in the order asked; a slip a model failed at has no row [-]
    failures : tuple of ModelFailure
        one per model that failed at some slip, in the order asked [-]
    warnings : tuple of PlausibilityWarning
        each once: the case's (a soil that barely sinks) and the results'
        (:func:`zero_slip_thrust_warning`) [-]
    models : tuple of str
        the models asked for [-]
    slip : ndarray
        the slips asked for [-]
    """

    frame: pd.DataFrame
    failures: tuple = ()
    warnings: tuple = ()
    models: tuple = ()
    slip: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def failed_models(self) -> tuple:
        """The models that failed at some slip, in the order asked."""
        return tuple(f.model for f in self.failures)

    @property
    def solved_models(self) -> tuple:
        """The models with a result at one slip at least, in the order asked."""
        everywhere = {f.model for f in self.failures if f.everywhere}
        return tuple(m for m in self.models if m not in everywhere)

    @property
    def complete(self) -> bool:
        """Whether every model solved at every slip."""
        return not self.failures

    def failure(self, model: str) -> ModelFailure | None:
        """The failure of ``model``, or None where it solved at every slip."""
        return next((f for f in self.failures if f.model == model), None)

    def summary(self, reference_slip: float = REFERENCE_SLIP) -> pd.DataFrame:
        """:func:`performance_summary` of :attr:`frame`, with the failures."""
        return performance_summary(self.frame, reference_slip, self.failures)


def model_rows(case: Case, model: str, slip, sinkage=None, *, error=None):
    """One model's sweep rows at the slips it solves, and its failure at the others.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    model : str
        a model name [-]
    slip : array_like
        slips in [0, 1], one-dimensional [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]
    error : TrackcalcError, optional
        what solving all of ``slip`` at once already raised (saves a solve) [-]

    Returns
    -------
    frame : pandas.DataFrame
        the rows of :func:`~trackcalc.models.sweep.sweep` at the slips solved,
        in the order of ``slip`` [-]
    failure : ModelFailure or None
        None where every slip solved [-]

    Notes
    -----
    All slips are solved at once; where that fails, the error names the
    slips it failed at (``SolverError.slips``), those are set aside with its
    message and the rest solved at once again, until they solve or an
    error names none of them, or all (then the rest fail with it).  A slip
    set aside would perhaps solve alone (the wheeled models start each slip
    from its neighbours'); it is reported as failed: no result there.
    """
    i = np.atleast_1d(np.asarray(slip, dtype=float))
    remaining = np.arange(i.size)
    parts, reasons = [], {}
    for _ in range(i.size + 1):  # each failure sets one slip aside at least
        if error is None:
            try:
                parts.append((remaining, solve_model(case, model, i[remaining], sinkage)))
                break
            except TrackcalcError as exc:
                error = exc
        named = np.asarray(getattr(error, "slips", ()), dtype=float)
        hit = np.isin(i[remaining], named)
        if not hit.any() or hit.all():  # no slip of its own: the rest fail with it
            hit[:] = True
        for k in remaining[hit].tolist():
            reasons[k] = str(error)
        remaining = remaining[~hit]
        error = None
        if remaining.size == 0:
            break
    frames = [pd.DataFrame({"model": model, "slip": i[idx], "_at": idx,
                            **result_columns(case, r, i[idx])}) for idx, r in parts]
    if frames:
        frame = pd.concat(frames, ignore_index=True) if len(frames) > 1 else frames[0]
        frame = frame.sort_values("_at", kind="stable").drop(columns="_at")
        frame = frame.reset_index(drop=True)
    else:
        frame = pd.DataFrame(columns=RESULT_COLUMNS)
    if not reasons:
        return frame, None
    failed = np.array(sorted(reasons), dtype=int)
    first = failed[np.argmin(i[failed])]
    top = float(np.max(i[failed]))
    above = i[i > top]
    solves_from = float(np.min(above)) if above.size else None
    grid = tuple(np.unique(i).tolist())
    return frame, ModelFailure(model, reasons[int(first)], tuple(np.unique(i[failed]).tolist()),
                               solves_from, int(np.unique(i).size), grid)


def zero_slip_thrust_warning(case: Case, model: str, rows: pd.DataFrame, sinkage=None):
    """A warning where a curved contact's thrust at zero slip is a large share of its largest.

    Parameters
    ----------
    case : Case
        the calculation case [-]
    model : str
        the model of ``rows`` [-]
    rows : pandas.DataFrame
        the model's rows of a sweep (:func:`~trackcalc.models.sweep.sweep`) [-]
    sinkage : {"equilibrium", "chapter"}, optional
        the sinkage mode the rows were solved in [-]

    Returns
    -------
    PlausibilityWarning or None
        where the soil thrust at slip 0 exceeds
        :data:`ZERO_SLIP_THRUST_FRACTION` of the largest over the sweep and
        slip 0: the message gives both, their ratio, the drawbar pull at
        slip 0 and the sinkages; None otherwise, for the flat models (their
        thrust is zero at zero slip) and where slip 0 does not solve [-]

    Notes
    -----
    On a curved contact the shear displacement :math:`j = \\ell - (1-i)x`
    (eq. 4.25) is positive at zero slip, because the arc length exceeds its
    horizontal run; the deeper the wheels sink, the longer the arcs and the
    more of the thrust develops without slip (D27).  Slip 0 is solved
    where the sweep does not hold it.

    Examples
    --------
    >>> from trackcalc import default_case, sweep
    >>> case = default_case()
    >>> zero_slip_thrust_warning(case, "flexible", sweep(case, "flexible")) is None
    True
    """
    if model in FLAT_MODELS or rows.empty or "soil_thrust_N" not in rows:
        return None
    at_zero = rows[rows["slip"] == 0.0]
    if at_zero.empty:
        try:
            with warnings.catch_warnings():  # the sweep has said what the case warns of
                warnings.simplefilter("ignore", PlausibilityWarning)
                r = solve_model(case, model, np.zeros(1), sinkage)
        except TrackcalcError:
            return None
        at_zero = pd.DataFrame({"model": model, "slip": np.zeros(1),
                                **result_columns(case, r, np.zeros(1))})
    zero = at_zero.iloc[0]
    thrust = np.concatenate([rows["soil_thrust_N"].to_numpy(dtype=float),
                             [float(zero["soil_thrust_N"])]])
    largest = float(np.max(thrust))
    f0 = float(zero["soil_thrust_N"])
    if not (largest > 0 and f0 > ZERO_SLIP_THRUST_FRACTION * largest):
        return None
    top = rows.iloc[int(np.argmax(rows["soil_thrust_N"].to_numpy(dtype=float)))]
    return PlausibilityWarning(
        f"{model} model: at zero slip the soil thrust is {f0 / 1e3:.4g} kN, "
        f"{100 * f0 / largest:.0f} % of its largest ({largest / 1e3:.4g} kN, at "
        f"{100 * float(top['slip']):.4g} % slip), and "
        f"the drawbar pull {float(zero['drawbar_pull_N']) / 1e3:.4g} kN: with the track sunk "
        f"{1e3 * float(zero['front_sinkage_m']):.0f}/{1e3 * float(zero['rear_sinkage_m']):.0f} mm "
        "(front/rear) its curved contact shears the soil without slip (docs/model.md D27), so "
        "the curve shows the contact's shape more than the slip; the warning is given above "
        f"{100 * ZERO_SLIP_THRUST_FRACTION:.0f} % (D34)")


def sweep_models(case: Case, models=None, slip=None, sinkage=None) -> SweepOutcome:
    """Every model that solves, and for each that fails, why and where.

    Parameters
    ----------
    case : Case
        the calculation case
    models : str or sequence of str, optional
        model names; default the case's ``[run] models`` [-]
    slip : array_like, optional
        slips in [0, 1]; default the case's ``[run] slip`` [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]

    Returns
    -------
    SweepOutcome
        ``frame``: the rows of :func:`~trackcalc.models.sweep.sweep` of every
        model at the slips it solves (the same values, for a model that
        solves everywhere); ``failures``: a :class:`ModelFailure` per model
        that failed somewhere; ``warnings``: each once, the case's
        :class:`~trackcalc.core.errors.PlausibilityWarning` and
        :func:`zero_slip_thrust_warning` of each model [-]

    Raises
    ------
    InputError
        for what no model can take: an unknown model, bad slips, a soil
        that cannot carry the track or a load that does not press on it
        (:func:`~trackcalc.models.validity.check_load_bearing`).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> out = sweep_models(default_case(), ["uniform", "flexible"], [0.0, 0.2])
    >>> out.complete, len(out.frame), out.failures
    (True, 4, ())
    >>> ahead = default_case().replace(vehicle__cg_ahead=0.6)  # the load near the front end
    >>> out = sweep_models(ahead, ["uniform", "trapezoidal"], [0.0, 0.05, 0.1])
    >>> out.failed_models, out.failures[0].failed_slips, out.failures[0].solves_from
    (('trapezoidal',), (0.0,), 0.05)
    >>> out.frame.groupby("model", sort=False).size().to_dict()
    {'uniform': 3, 'trapezoidal': 2}
    """
    if models is None:
        models = case.run.models
    names, i = sweep_arguments(case, models, slip)
    frames, failures = [], []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        warnings.simplefilter("always", StickSlipWarning)
        check_load_bearing(case)  # what no model can take is an error of the case
        for name in names:
            try:
                r = solve_model(case, name, i, sinkage)
            except TrackcalcError as exc:
                rows, failure = model_rows(case, name, i, sinkage, error=exc)
                failures.append(failure)
            else:
                rows = pd.DataFrame({"model": name, "slip": i, **result_columns(case, r, i)})
            frames.append(rows)
    found = []
    for w in caught:
        if issubclass(w.category, (PlausibilityWarning, StickSlipWarning)):
            found.append(str(w.message))  # the drive's stick-slip said once, as these are
        else:  # not this function's to keep: passed on as it came
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)
    for name, rows in zip(names, frames, strict=True):
        note = zero_slip_thrust_warning(case, name, rows, sinkage)
        if note is not None:
            found.append(str(note))
    solved = [f for f in frames if not f.empty]
    frame = (pd.concat(solved, ignore_index=True) if solved
             else pd.DataFrame(columns=RESULT_COLUMNS))
    return SweepOutcome(frame, tuple(failures),
                        tuple(PlausibilityWarning(m) for m in dict.fromkeys(found)),
                        tuple(names), i)


def performance_summary(frame: pd.DataFrame, reference_slip: float = REFERENCE_SLIP,
                        failures=()) -> pd.DataFrame:
    """Per model: the drawbar pull at a reference slip and where the efficiency peaks.

    Parameters
    ----------
    frame : pandas.DataFrame
        a sweep (:func:`~trackcalc.models.sweep.sweep`, or the ``frame`` of
        :func:`sweep_models`) [-]
    reference_slip : float, optional
        the slip of the drawbar pull [-]
    failures : sequence of ModelFailure, optional
        the failures of the sweep: the pull is not interpolated across a slip
        a model failed at [-]

    Returns
    -------
    pandas.DataFrame
        one row per model with a result, in the frame's order: ``model``,
        ``reference_slip`` [-], ``drawbar_pull_N`` at it (NaN where the
        sweep does not reach it) [N], ``pull_interpolated`` (True where the
        reference slip lies between two sweep points, the pull linear between
        them) [-], ``peak_efficiency`` [-], ``peak_efficiency_slip`` [-],
        ``peak_at_end`` (the peak at the sweep's largest slip: it may lie
        beyond) [-]

    Examples
    --------
    >>> from trackcalc import default_case, sweep
    >>> df = sweep(default_case(), "uniform", [0.1, 0.15, 0.25])
    >>> s = performance_summary(df)  # linear between 15 and 25 % (solved at 20 %: 15122.1 N)
    >>> round(float(s.drawbar_pull_N.iloc[0]), 1), bool(s.pull_interpolated.iloc[0])
    (15030.4, True)
    """
    failed = {f.model: np.asarray(f.failed_slips, dtype=float) for f in failures}
    rows = []
    for model in pd.unique(frame["model"]):
        part = frame[frame["model"] == model].sort_values("slip", kind="stable")
        s = part["slip"].to_numpy(dtype=float)
        fh = part["drawbar_pull_N"].to_numpy(dtype=float)
        eta = part["tractive_efficiency"].to_numpy(dtype=float)
        pull, interpolated = np.nan, False
        exact = np.flatnonzero(np.isclose(s, reference_slip, rtol=0.0, atol=1e-12))
        if exact.size:
            pull = float(fh[exact[0]])
        elif s.size > 1 and s[0] < reference_slip < s[-1]:
            k = int(np.searchsorted(s, reference_slip))
            gap = failed.get(model, np.zeros(0))
            if not np.any((gap > s[k - 1]) & (gap < s[k])):  # no failed slip between them
                pull = float(np.interp(reference_slip, s[k - 1:k + 1], fh[k - 1:k + 1]))
                interpolated = True
        k = int(np.argmax(eta))
        rows.append({"model": model, "reference_slip": float(reference_slip),
                     "drawbar_pull_N": pull, "pull_interpolated": interpolated,
                     "peak_efficiency": float(eta[k]), "peak_efficiency_slip": float(s[k]),
                     "peak_at_end": bool(k == s.size - 1 and s.size > 1)})
    return pd.DataFrame(rows, columns=["model", "reference_slip", "drawbar_pull_N",
                                       "pull_interpolated", "peak_efficiency",
                                       "peak_efficiency_slip", "peak_at_end"])


def performance_text(summary: pd.DataFrame) -> str:
    """:func:`performance_summary` as a status line: the pull at the reference slip, the peak.

    Examples
    --------
    >>> from trackcalc import default_case, sweep
    >>> print(performance_text(performance_summary(sweep(default_case(), "uniform"))))
    ... # doctest: +NORMALIZE_WHITESPACE
    drawbar pull at 20 % slip: uniform 15.12 kN; best tractive efficiency: uniform 94.3 %
    at 2.5 % slip
    """
    if summary.empty:
        return "no model has a result"
    ref = 100 * float(summary["reference_slip"].iloc[0])
    pulls, peaks = [], []
    for row in summary.itertuples(index=False):
        if np.isfinite(row.drawbar_pull_N):
            pulls.append(f"{row.model} {row.drawbar_pull_N / 1e3:.2f} kN"
                         + (" (interpolated)" if row.pull_interpolated else ""))
        else:
            pulls.append(f"{row.model} none (the sweep does not reach {ref:.4g} %)")
        peaks.append(f"{row.model} {100 * row.peak_efficiency:.1f} % at "
                     f"{100 * row.peak_efficiency_slip:.1f} % slip"
                     + (" (the end of the sweep)" if row.peak_at_end else ""))
    return (f"drawbar pull at {ref:.4g} % slip: " + ", ".join(pulls)
            + "; best tractive efficiency: " + ", ".join(peaks))
