"""Many parameter sets at once: N sets of case values × M slips, arrays in and out.

A Monte Carlo study, a sensitivity analysis or a design grid solves one
model for thousands of variants of one case.  :func:`batch_sweep` takes the
variants as an array of values of some case keys, ``values[k, j]`` the value
of ``names[j]`` in set k (SI, degrees for angles), and returns every numeric
column of :func:`~trackcalc.models.sweep.sweep` as an ``(N, M)`` array,
without a DataFrame per set.  A set the model refuses (a soil that cannot
carry the track, a vehicle that would tip) is not an error of the batch: its
row is NaN, ``ok[k]`` is False and its message is kept.  A set's plausibility
warnings are not passed on (the case's own sweep gives them once).

The uniform, trapezoidal and multi-peak models are vectorised over sets: blocks of
sets are solved at every (set, slip) point at once, the case values of the
block as arrays (:func:`~trackcalc.models.flat.flat_points`).  The rigid and
flexible models solve one set after another.

The sets may be spread over a :class:`concurrent.futures.Executor` (a local
process pool, a dask.distributed client's executor): the batch is cut into
chunks of sets, each solved where the executor runs it; the results are the
same as the serial run's, bit for bit, whatever the executor.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError, PlausibilityWarning, SolverError
from ..core.parameters import FLAT_MODELS, spec
from ..equations.quadrature import graded_nodes, grading_levels
from .case import Case, passes_cross_checks
from .flat import flat_nodes, flat_points_belt_slip
from .results import check_slip
from .sweep import MODELS, result_columns, solve_model
from .validity import carries_load, check_load_bearing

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


#: Sets solved together by the vectorised flat models (about 31,000 points at 61 slips).
FLAT_CHUNK = 512


def _variant(case: Case, keys, row):
    return case.replace(**dict(zip(keys, (float(v) for v in row), strict=True)))


def _numeric(cols, columns):
    """The numeric columns of ``cols`` (flags and text left out), as arrays."""
    for name, v in cols.items():
        v = np.asarray(v)
        if v.dtype == bool or name not in columns and not np.issubdtype(v.dtype, np.number):
            continue
        yield name, v


def _store(columns, cols, rows, n, m):
    """Put a set's (or a block of sets') numeric columns into the ``(n, m)`` arrays."""
    for name, v in _numeric(cols, columns):
        if name not in columns:
            columns[name] = np.full((n, m), np.nan)
        columns[name][rows] = v


def _solve_sets(case: Case, model: str, names, values, slip, sinkage):
    """The serial loop over sets: a case per set, the model solved at every slip.

    This is the reference: every other path gives its results to round-off.
    """
    keys = case_keys(names)
    n, m = values.shape[0], slip.size
    columns: dict = {}
    ok = np.zeros(n, dtype=bool)
    errors = {}
    for k in range(n):
        try:
            variant = _variant(case, keys, values[k])
            cols = result_columns(variant, solve_model(variant, model, slip, sinkage), slip)
        except (InputError, SolverError) as exc:
            errors[k] = str(exc)
            continue
        _store(columns, cols, k, n, m)
        ok[k] = True
    return columns, ok, errors


def _stacked(case: Case, arrays, rows, m):
    """One case whose varied values are arrays, one value per (set, slip) point.

    ``arrays`` maps ``(table, key)`` to one value per set; ``rows`` picks
    the sets, each repeated for its ``m`` slips.
    """
    changes: dict = {}
    for (table, key), col in arrays.items():
        changes.setdefault(table, {})[key] = np.repeat(col[rows], m)
    return dataclasses.replace(case, **{table: dataclasses.replace(getattr(case, table), **kv)
                                        for table, kv in changes.items()})


def _array_fields(case: Case, names):
    """The varied keys as ``(table, key, Parameter)``, if the sets can be checked as arrays.

    That is, every key a number of the soil, vehicle or track table (not a
    whole number, a choice, a text or the tilt), each once.  Else None: the
    sets go through :meth:`Case.replace` one by one.
    """
    out = []
    for name in names:
        table, _, key = name.partition(".")
        if table not in ("soil", "vehicle", "track") or key not in spec(table) \
                or key not in vars(getattr(case, table)) or (table, key) in [f[:2] for f in out]:
            return None
        p = spec(table)[key]
        if p.kind in ("int", "str", "choice", "tilt"):
            return None
        out.append((table, key, p))
    return out


def _checked_sets(case: Case, names, values):
    """The sets' values as arrays, the sets :meth:`Case.replace` accepts, and why the others not.

    Returns ``(arrays, fine, errors)``: ``arrays`` maps ``(table, key)`` to
    the value of each set (SI, as :meth:`Case.replace` stores it), ``fine``
    the sets that pass, ``errors`` set index -> :meth:`Case.replace`'s
    message.  Where the keys allow it (:func:`_array_fields`), the values
    are checked as arrays, against the registry's ranges
    (:meth:`Parameter.within <trackcalc.core.parameters.Parameter.within>`)
    and :func:`~trackcalc.models.case.check_case`'s cross-checks
    (:func:`~trackcalc.models.case.passes_cross_checks`); only a set that
    fails them goes through :meth:`Case.replace`, which gives its message.
    Else every set goes through :meth:`Case.replace`.
    """
    keys = case_keys(names)
    n = values.shape[0]
    errors = {}
    fields = _array_fields(case, names)
    if fields is None:
        variants = {}
        for k in range(n):
            try:
                variants[k] = _variant(case, keys, values[k])
            except InputError as exc:
                errors[k] = str(exc)
        fine = np.zeros(n, dtype=bool)
        fine[list(variants)] = True
        wanted: dict = {}
        for name in names:
            table, _, key = name.partition(".")
            if table in ("soil", "vehicle", "track") and key in vars(getattr(case, table)):
                wanted[table, key] = None
        first = next(iter(variants.values()), case)
        arrays = {(t, key): np.array([getattr(getattr(variants.get(k, first), t), key)
                                      for k in range(n)]) for t, key in wanted}
        return arrays, fine, errors
    arrays = {(t, key): values[:, j] for j, (t, key, _) in enumerate(fields)}
    fine = np.ones(n, dtype=bool)
    for j, (_, _, p) in enumerate(fields):
        fine &= np.isfinite(values[:, j]) & p.within(values[:, j])
    try:
        stack = _stacked(case, arrays, slice(None), 1)
        fine &= passes_cross_checks(stack.soil, stack.vehicle, stack.track)
    except InputError:  # a check that does not depend on the numbers: every set says why
        fine[:] = False
    for k in np.flatnonzero(~fine).tolist():
        try:
            _variant(case, keys, values[k])
        except InputError as exc:
            errors[k] = str(exc)
        else:  # the arrays' checks are never looser than Case.replace's, at most stricter
            fine[k] = True
    return arrays, fine, errors


def _store_block(columns, cols, rows, good, n, m):
    """Put a block's numeric columns, ``(len(rows) * m,)`` each, into the ``(n, m)`` arrays."""
    every = bool(good.all())
    block = {}
    for name, v in _numeric(cols, columns):
        v = v.reshape(rows.size, m)
        block[name] = v if every else v[good]
    _store(columns, block, rows if every else rows[good], n, m)


def _solve_flat(case: Case, model: str, names, values, slip, sinkage):
    """The uniform and trapezoidal models for many sets at once, vectorised over sets.

    Each set is checked as the serial loop checks it, with its messages
    (:func:`_checked_sets`: the registry's ranges and
    :func:`~trackcalc.models.case.check_case`'s cross-checks as arrays,
    :meth:`Case.replace` for a set that fails them;
    :func:`~trackcalc.models.validity.check_load_bearing`);
    the sets that pass are grouped by the grading level of their nodes
    (which depends on L/K) and solved in blocks of :data:`FLAT_CHUNK` sets
    by :func:`~trackcalc.models.flat.flat_points`, every (set, slip) point
    at once.  A set with a point the block cannot solve, or that sinks
    deeper than the wheel radius, is solved again by the serial loop, which
    gives its error message (or its result).  The belt's slip is found for every
    point of a block at once (:func:`~trackcalc.models.flat.flat_points_belt_slip`).
    """
    keys = case_keys(names)
    n, m = values.shape[0], slip.size
    columns: dict = {}
    ok = np.zeros(n, dtype=bool)
    arrays, fine, errors = _checked_sets(case, names, values)
    built = np.flatnonzero(fine)
    if built.size:  # the load bearing of every set at once; the refused ones say why
        stack = _stacked(case, arrays, built, 1)
        carried = np.broadcast_to(carries_load(stack), built.shape)
        for k in built[~carried].tolist():
            try:
                check_load_bearing(_variant(case, keys, values[k]))
            except InputError as exc:
                errors[k] = str(exc)
                fine[k] = False
        ratio = np.broadcast_to(np.asarray(stack.track.contact_length / stack.soil.K,
                                           dtype=float), built.shape)[fine[built]]
    else:
        ratio = np.zeros(0)
    members = np.flatnonzero(fine)
    # blocks of FLAT_CHUNK consecutive sets, then one group per grading level in each:
    # the same groups however an executor cuts the batch into chunks (bit for bit)
    groups: dict = {}
    for k, level in zip(members.tolist(), _grading_levels(ratio), strict=True):
        groups.setdefault((k // FLAT_CHUNK, level), []).append(k)
    nodes: dict = {}
    redo = []
    for (_, level), block in sorted(groups.items()):
        if level not in nodes:  # the multi-peak panels follow the case's road wheels too
            # (a whole number: a batch cannot vary it, as it cannot vary tracks)
            nodes[level] = (graded_nodes(level) if model != "multipeak"
                            else flat_nodes(case, model, level))
        t, w = nodes[level]
        rows = np.array(block)
        stack = _stacked(case, arrays, rows, m)
        ip = np.tile(slip, rows.size)
        try:  # with the belt's slip, every point's soil slip at once
            out, failed = flat_points_belt_slip(stack, model, ip, t, w)
        except (InputError, SolverError):
            redo.extend(block)
            continue
        r = np.asarray(stack.track.wheel_radius)
        bad = (failed | ~(out["max_sinkage"] < r)).reshape(rows.size, m).any(axis=1)
        good = ~bad
        _store_block(columns, result_columns(stack, out, ip), rows, good, n, m)
        ok[rows[good]] = True
        redo.extend(rows[bad].tolist())
    for k in sorted(redo):  # the serial loop says why (or solves it after all)
        cols, ok_k, err_k = _solve_sets(case, model, names, values[k:k + 1], slip, sinkage)
        if err_k:
            errors[k] = err_k[0]
            continue
        _store(columns, {c: v[0] for c, v in cols.items()}, k, n, m)
        ok[k] = True
    return columns, ok, dict(sorted(errors.items()))


def _grading_levels(ratio):
    """:func:`~trackcalc.equations.quadrature.grading_levels` of each L/K in ``ratio``.

    The levels rise with L/K: the function is called at the ends of ever
    smaller runs of the sorted ratios until a run has one level, a few
    dozen calls for thousands of sets.
    """
    out = np.zeros(ratio.size, dtype=int)
    if not ratio.size:
        return out.tolist()
    order = np.argsort(ratio, kind="stable")
    r = ratio[order]
    todo = [(0, r.size - 1, grading_levels(r[0]), grading_levels(r[-1]))]
    while todo:
        a, b, la, lb = todo.pop()
        if la == lb:
            out[order[a:b + 1]] = la
        elif b - a <= 1:
            out[order[a]], out[order[b]] = la, lb
        else:
            mid = (a + b) // 2
            lm = grading_levels(r[mid])
            todo += [(a, mid, la, lm), (mid, b, lm, lb)]
    return out.tolist()


def _solve_chunk(case: Case, model: str, names, values, slip, sinkage):
    """One chunk of sets: vectorised over sets for the flat models, else the serial loop.

    The sets' plausibility warnings (a soil that barely sinks, D30) are not
    passed on: a thousand variants of one case would repeat the warning the
    case's own sweep gives once, each with its own numbers.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        if model in FLAT_MODELS:
            return _solve_flat(case, model, names, values, slip, sinkage)
        return _solve_sets(case, model, names, values, slip, sinkage)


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
        about 4 chunks per worker; for the uniform and trapezoidal models
        rounded up to a multiple of :data:`FLAT_CHUNK`, so that the chunks
        hold the serial run's blocks of sets [-]

    Notes
    -----
    The uniform and trapezoidal models are solved for blocks of
    :data:`FLAT_CHUNK` sets at once, every (set, slip) point in one
    vectorised solve (:func:`_solve_flat`); their results agree with the
    serial loop over sets (:func:`_solve_sets`: :meth:`Case.replace` and the
    model, set by set) to 1e-9 relative (``tests/models/test_batch.py``).  The
    rigid and flexible models run the serial loop, in parallel over the
    executor's workers.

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
        columns, ok, errors = _solve_chunk(case, model, names, values, i, sinkage)
    else:
        if chunk_size is None:
            workers = getattr(executor, "_max_workers", None) or 2
            chunk_size = max(1, -(-n // (4 * workers)))
        if model in FLAT_MODELS:  # whole blocks: the serial run's groups
            chunk_size = -(-int(chunk_size) // FLAT_CHUNK) * FLAT_CHUNK
        starts = list(range(0, n, int(chunk_size)))
        parts = list(executor.map(_solve_chunk, *zip(*[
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
