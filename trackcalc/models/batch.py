"""Many parameter sets at once: N sets of case values × M slips, arrays in and out.

A Monte Carlo study, a sensitivity analysis or a design grid solves one
model for thousands of variants of one case.  :func:`batch_sweep` takes the
variants as an array of values of some case keys, ``values[k, j]`` the value
of ``names[j]`` in set k (SI, degrees for angles), and returns every numeric
column of :func:`~trackcalc.models.sweep.sweep` as an ``(N, M)`` array,
without a DataFrame per set.  A set the model refuses (a soil that cannot
carry the track, a vehicle that would tip) is not an error of the batch: its
row is NaN, ``ok[k]`` is False and its message is kept.

The sets may be spread over a :class:`concurrent.futures.Executor` (a local
process pool, a dask.distributed client's executor): the batch is cut into
chunks of sets, each solved where the executor runs it; the results are the
same as the serial run's, bit for bit, whatever the executor.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError, SolverError
from .case import Case
from .results import check_slip
from .sweep import MODELS, result_columns, solve_model

__all__ = ["BatchResult", "batch_sweep", "case_keys", "NUMERIC_COLUMNS"]

#: The numeric result columns every model has (vehicle totals, SI).
NUMERIC_COLUMNS = ("tractive_effort_N", "external_resistance_N", "internal_resistance_N",
                   "motion_resistance_N", "drawbar_pull_N", "traction_coefficient",
                   "net_traction_ratio", "tractive_efficiency")


@dataclass(frozen=True, eq=False)
class BatchResult:
    """A model's results for N parameter sets at M slips.

    Attributes
    ----------
    model : str
        the model [-]
    names : tuple of str
        the case keys varied, ``table.key`` [-]
    values : ndarray, shape (N, p)
        their values in each set, SI (degrees for angles)
    slip : ndarray, shape (M,)
        the slips [-]
    columns : dict of str to ndarray, shape (N, M)
        every numeric column of the sweep; NaN in the rows of failed sets
    ok : ndarray of bool, shape (N,)
        the sets the model solved [-]
    errors : dict of int to str
        set index -> why the model refused it [-]
    """

    model: str
    names: tuple
    values: np.ndarray
    slip: np.ndarray
    columns: dict
    ok: np.ndarray
    errors: dict = field(default_factory=dict)


def case_keys(names):
    """``("soil.K", ...)`` -> ``["soil__K", ...]``, the keywords of :meth:`Case.replace`."""
    out = []
    for name in names:
        table, _, key = str(name).partition(".")
        if not key:
            raise InputError(f"case key {name!r} must be written table.key, e.g. soil.K")
        out.append(f"{table}__{key}")
    return out


def _solve_sets(case: Case, model: str, names, values, slip, sinkage):
    """The serial loop over sets: a case per set, the model solved at every slip."""
    keys = case_keys(names)
    n, m = values.shape[0], slip.size
    columns: dict = {}
    ok = np.zeros(n, dtype=bool)
    errors = {}
    for k in range(n):
        try:
            variant = case.replace(**dict(zip(keys, (float(v) for v in values[k]),
                                              strict=True)))
            cols = result_columns(variant, solve_model(variant, model, slip, sinkage), slip)
        except (InputError, SolverError) as exc:
            errors[k] = str(exc)
            continue
        for name, v in cols.items():
            v = np.asarray(v)
            if v.dtype == bool or name not in columns and not np.issubdtype(v.dtype, np.number):
                continue
            if name not in columns:
                columns[name] = np.full((n, m), np.nan)
            columns[name][k] = v
        ok[k] = True
    return columns, ok, errors


def batch_sweep(case: Case, model: str, names, values, slip, *, sinkage=None, executor=None,
                chunk_size=None) -> BatchResult:
    """Solve one model for N sets of case values at M slips.

    Parameters
    ----------
    case : Case
        the case the sets vary
    model : str
        a model name of :data:`~trackcalc.models.sweep.MODELS` [-]
    names : sequence of str
        the case keys varied, ``"soil.K"``, ``"track.internal_loss"`` [-]
    values : array_like, shape (N, p)
        the value of each key in each set, SI (degrees for angles)
    slip : array_like, shape (M,)
        the slips, in [0, 1] [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models [-]
    executor : concurrent.futures.Executor, optional
        where to solve the chunks of sets; default here, serially
    chunk_size : int, optional
        sets per chunk given to the executor; default N split evenly over
        about 4 chunks per worker [-]

    Returns
    -------
    BatchResult

    Examples
    --------
    >>> import numpy as np
    >>> from trackcalc import default_case
    >>> b = batch_sweep(default_case(), "uniform", ["soil.K"], [[0.025], [0.040]], [0.1, 0.2])
    >>> b.columns["drawbar_pull_N"].round(1).tolist()
    [[13752.4, 15122.1], [12197.4, 14297.4]]
    """
    if not isinstance(model, str) or model not in MODELS:
        raise InputError(f"unknown model {model!r}; valid models: {', '.join(MODELS)}")
    names = tuple(names)
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or values.shape[1] != len(names):
        raise InputError(f"values must have shape (sets, {len(names)}) for the keys "
                         f"{', '.join(names)}; got {values.shape}")
    i = np.atleast_1d(check_slip(slip)).ravel()
    n = values.shape[0]
    if executor is None or n == 0:
        columns, ok, errors = _solve_sets(case, model, names, values, i, sinkage)
    else:
        if chunk_size is None:
            workers = getattr(executor, "_max_workers", None) or 2
            chunk_size = max(1, -(-n // (4 * workers)))
        starts = list(range(0, n, int(chunk_size)))
        parts = list(executor.map(_solve_sets, *zip(*[
            (case, model, names, values[s:s + chunk_size], i, sinkage) for s in starts],
            strict=True)))
        columns, ok, errors = {}, np.zeros(n, dtype=bool), {}
        for s, (cols, ok_part, err_part) in zip(starts, parts, strict=True):
            stop = s + ok_part.size
            ok[s:stop] = ok_part
            errors.update({s + k: v for k, v in err_part.items()})
            for name, v in cols.items():
                if name not in columns:
                    columns[name] = np.full((n, i.size), np.nan)
                columns[name][s:stop] = v
    for name in NUMERIC_COLUMNS:
        columns.setdefault(name, np.full((n, i.size), np.nan))
    return BatchResult(model, names, values, i, columns, ok, errors)
