r"""How sure is the drawbar pull: the case's uncertainty carried to bands on every curve.

A case may give some of its values with a standard deviation and
correlations (:attr:`~trackcalc.models.case.Case.uncertainty`; the fits
write them so).  Two ways carry them to the results:

Monte Carlo (:func:`monte_carlo`)
    N samples of the uncertain values (:func:`~trackcalc.analysis.sampling.sample_values`:
    correlated normal, truncated to the valid ranges, seeded), each solved
    at every slip (:func:`~trackcalc.models.batch.batch_sweep`, N sets at
    once, optionally on an executor).  Per result column R and slip: mean,
    standard deviation, and the 2.5, 50 and 97.5 % percentiles; and the
    spread of derived results of each sample's curve: the largest drawbar
    pull and its slip, the best tractive efficiency and its slip.

First order (:func:`delta_method`)
    :math:`\mathrm{E}[R] \approx R(\mu)`, :math:`\mathrm{Var}[R] \approx g^T C g`,
    g the gradient of R in the uncertain values (central differences of
    step 10^-3 sd), C their covariance: 2p + 1 solves instead of N, a fast
    preview and a check where the response is nearly linear.

The Monte Carlo error of a mean is :math:`s/\sqrt{N}`; of a standard
deviation about :math:`s/\sqrt{2(N-1)}` (normal responses).  A sample the
model refuses (a soil that cannot carry the track at that draw) is left out
and counted, never passed on as a number.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..core.errors import InputError
from ..core.parameters import FLAT_MODELS
from ..models.batch import FLAT_CHUNK, NUMERIC_COLUMNS, batch_sweep
from ..models.case import Case
from ..models.results import check_slip
from ..models.sweep import MODELS
from .sampling import Samples, case_uncertainty, sample_values

__all__ = ["Bands", "monte_carlo", "monte_carlo_chunks", "monte_carlo_memory", "delta_method",
           "running_statistics", "STATISTICS", "DERIVED", "WORKING_MEMORY"]

#: The statistics of each result column in a band table, as column suffixes.
STATISTICS = ("mean", "sd", "q025", "q500", "q975")

#: Derived results of one curve: name -> (column, what of it, unit).
DERIVED = {
    "max_drawbar_pull_N": ("drawbar_pull_N", "max", "N"),
    "slip_at_max_drawbar_pull": ("drawbar_pull_N", "argmax", "-"),
    "max_tractive_efficiency": ("tractive_efficiency", "max", "-"),
    "slip_at_max_tractive_efficiency": ("tractive_efficiency", "argmax", "-"),
}

_DELTA_STEP = 1e-3  # central-difference step, in standard deviations

#: The memory a model's solve works in beside the results, about (caches, a wheeled
#: model's Newton arrays), in :func:`monte_carlo_memory` [bytes].
WORKING_MEMORY = 16_000_000


@dataclass(frozen=True, eq=False)
class Bands:
    """Monte Carlo bands of every result column against slip, per model.

    Attributes
    ----------
    case : Case
        the case (its values are the means)
    models : tuple of str
        the models [-]
    slip : ndarray, shape (M,)
        the slips [-]
    samples : Samples
        the draws of the uncertain values
    values : dict of str to dict of str to ndarray
        model -> column -> the sampled results ``(N, M)``, NaN in the rows of
        samples the model refused
    ok : dict of str to ndarray
        model -> which samples the model solved ``(N,)`` [-]
    errors : dict of str to dict
        model -> sample index -> why the model refused it [-]
    """

    case: Case
    models: tuple
    slip: np.ndarray
    samples: Samples
    values: dict
    ok: dict
    errors: dict = field(default_factory=dict)

    def table(self, columns=NUMERIC_COLUMNS) -> pd.DataFrame:
        """The bands: per model and slip, ``R_mean, R_sd, R_q025, R_q500, R_q975`` for each R.

        Statistics over the samples the model solved (``n_ok`` column).
        """
        frames = []
        for m in self.models:
            ok = self.ok[m]
            out = {"model": m, "slip": self.slip, "n_ok": int(ok.sum())}
            for col in columns:
                v = self.values[m][col][ok]
                out.update(_statistics(col, v))
            frames.append(pd.DataFrame(out))
        return pd.concat(frames, ignore_index=True)

    def derived(self) -> pd.DataFrame:
        """The spread of each sample curve's derived results (:data:`DERIVED`), per model.

        The slip of a maximum is the sweep's slip where it occurs, so its
        resolution is the sweep's step.
        """
        rows = []
        for m in self.models:
            ok = self.ok[m]
            for name, (col, what, unit) in DERIVED.items():
                v = self.values[m][col][ok]
                x = v.max(axis=1) if what == "max" else self.slip[np.argmax(v, axis=1)]
                row = {"model": m, "result": name, "unit": unit, "n_ok": int(ok.sum())}
                row.update({k.split("_", 1)[1]: float(s[0]) for k, s in
                            _statistics("x", x[:, None]).items()})
                rows.append(row)
        return pd.DataFrame(rows)

    def describe(self) -> str:
        """One line a model: samples, how many the model refused and the first reason."""
        lines = [self.samples.describe()]
        for m in self.models:
            n_bad = int((~self.ok[m]).sum())
            if n_bad:
                first = next(iter(self.errors[m].values()))
                lines.append(f"{m}: {n_bad} of {self.ok[m].size} samples refused by the model "
                             f"and left out (first: {first})")
            n_ok = int(self.ok[m].sum())
            if n_ok == 1:  # the sd columns are NaN: say why
                lines.append(f"{m}: 1 sample solved: one sample has no spread, so its sd is "
                             "NaN and its percentiles are that sample's values")
            elif n_ok == 0:
                lines.append(f"{m}: no sample solved: its bands are NaN")
        return "\n".join(lines)


def _statistics(column, v):
    """``{column_mean: (M,), column_sd: ..., column_q025: ...}`` over the rows of ``v``."""
    n = v.shape[0]
    if n == 0:
        nan = np.full(v.shape[1], np.nan)
        return {f"{column}_{s}": nan for s in STATISTICS}
    q = np.percentile(v, [2.5, 50.0, 97.5], axis=0)
    return {f"{column}_mean": v.mean(axis=0),
            f"{column}_sd": v.std(axis=0, ddof=1) if n > 1 else np.full(v.shape[1], np.nan),
            f"{column}_q025": q[0], f"{column}_q500": q[1], f"{column}_q975": q[2]}


def _models(case, models):
    models = case.run.models if models is None else models
    models = [models] if isinstance(models, str) else list(models)
    for m in models:
        if not isinstance(m, str) or m not in MODELS:
            raise InputError(f"unknown model {m!r}; valid models: {', '.join(MODELS)}")
    if not models:
        raise InputError("models = [] names no model; valid models: " + ", ".join(MODELS))
    return models


def _workers(executor) -> int:
    """The workers an executor offers (a process pool's ``max_workers``; else 2)."""
    return 1 if executor is None else getattr(executor, "_max_workers", None) or 2


def monte_carlo_chunks(model: str, n: int, executor=None, chunk_size=None) -> list:
    """Where :func:`monte_carlo` cuts a model's ``n`` samples: ``(start, stop)`` pairs.

    About 20 chunks, so that a progress display moves; on an executor, the
    uniform and trapezoidal models' chunks hold at least 4 blocks of
    :data:`~trackcalc.models.batch.FLAT_CHUNK` sets a worker (the chunks of these
    vectorised models are those of issue 12, so that their sums round as they
    did), the rigid and flexible models' at least 4 sets a worker.  The rigid
    and flexible models, solved set by set (the same numbers however the sets
    are cut), start with a small chunk, about 1 % of the samples and at least
    one set a worker: the time it takes, extrapolated, is the estimate a
    progress display gives before the long part starts.

    Examples
    --------
    >>> monte_carlo_chunks("flexible", 2000)[:3]
    [(0, 20), (20, 100), (100, 200)]
    >>> monte_carlo_chunks("trapezoidal", 2000)[:2]
    [(0, 100), (100, 200)]
    """
    n = int(n)
    workers = _workers(executor)
    if chunk_size:
        step = first = int(chunk_size)
    elif model in FLAT_MODELS:
        step = max(1, n // 20)
        if executor is not None:
            step = max(step, 4 * FLAT_CHUNK * workers)
        first = step
    else:
        step = max(1, n // 20, 4 * workers if executor is not None else 1)
        first = min(step, max(workers, -(-n // 100)))
    bounds = sorted({0, min(first, n), n, *range(step, n, step)})
    return list(zip(bounds[:-1], bounds[1:], strict=True))


def monte_carlo_memory(n: int, models: int, slips: int, keys: int) -> int:
    """About the most memory :func:`monte_carlo` holds at once for these counts [bytes].

    ``n`` samples of ``keys`` uncertain values, each solved by ``models``
    models at ``slips`` slips.  What is kept: the 8 numeric columns
    (:data:`~trackcalc.models.batch.NUMERIC_COLUMNS`) of every model, sample
    and slip, 8 bytes each, and while a model's chunks are joined a second
    copy of that model's; the chunk being solved with every column of the
    sweep (about 30) for a twentieth of the samples; the percentiles' copy of
    one column; the draws of the sampler (twice the samples, a few
    temporaries); and 16 MB for the solvers' working arrays, whatever the
    counts.  Measured peaks lie below it, at 0.8-0.9 of it for large counts
    (``tests/analysis/test_uncertainty.py``).

    Examples
    --------
    >>> round(monte_carlo_memory(2000, 4, 25, 4) / 1e6, 1)   # the README's line, MB
    33.9
    """
    column = 8 * int(n) * int(slips)  # one result column of one model
    kept = len(NUMERIC_COLUMNS) * column * (int(models) + 1)
    solving = 30 * column // 20 + 2 * column
    sampling = 8 * 2 * int(n) * int(keys) * 4
    return int(kept + solving + sampling + WORKING_MEMORY)


def monte_carlo(case: Case, models=None, n=1000, seed=0, slip=None, *, executor=None,
                progress=None, chunk_size=None) -> Bands:
    """Monte Carlo bands of the results: ``n`` samples of the case's uncertain values.

    Parameters
    ----------
    case : Case
        a case with :attr:`~trackcalc.models.case.Case.uncertainty`
    models : str or sequence of str, optional
        default the case's ``[run] models`` [-]
    n : int, optional
        number of samples [-]
    seed : int, optional
        the sampler's seed, >= 0: the same seed gives the same bands, on any
        executor [-]
    slip : array_like, optional
        default the case's ``[run] slip`` [-]
    executor : concurrent.futures.Executor, optional
        where to solve the samples (a process pool, a dask client's
        executor); default here
    progress : callable, optional
        ``progress(model, done, total)``: once with ``done = 0`` as a model
        starts, then after each of its chunks (:func:`monte_carlo_chunks`),
        ``done`` of its ``total`` samples solved [-]
    chunk_size : int, optional
        samples per chunk (progress and executor granularity) [-]

    Returns
    -------
    Bands

    Examples
    --------
    >>> import dataclasses
    >>> from trackcalc import default_case
    >>> from trackcalc.models.case import Uncertainty
    >>> case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
    ...     ("soil.c_a",), (200.0,), ((1.0,),)))
    >>> b = monte_carlo(case, "uniform", n=200, seed=3, slip=[0.2])
    >>> t = b.table()
    >>> round(float(t["drawbar_pull_N_mean"][0])), round(float(t["drawbar_pull_N_sd"][0]))
    (15132, 220)
    """
    models = _models(case, models)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed = {seed!r} must be a whole number >= 0")
    i = np.atleast_1d(check_slip(case.run.slip if slip is None else slip)).ravel()
    samples = sample_values(case, n, seed)
    count = samples.values.shape[0]
    values, ok, errors = {}, {}, {}
    for m in models:
        if progress is not None:
            progress(m, 0, count)
        parts = []
        for a, b in monte_carlo_chunks(m, count, executor, chunk_size):
            part = batch_sweep(case, m, samples.names, samples.values[a:b], i,
                               executor=executor)
            # only the columns the bands need are kept: a third of the memory of them all
            parts.append((part.ok, part.errors, {c: part.columns[c] for c in NUMERIC_COLUMNS}))
            if progress is not None:
                progress(m, b, count)
        values[m] = {c: np.concatenate([p[2][c] for p in parts]) for c in NUMERIC_COLUMNS}
        ok[m] = np.concatenate([p[0] for p in parts])
        errors[m] = {}
        offset = 0
        for part_ok, part_errors, _ in parts:
            errors[m].update({offset + k: v for k, v in part_errors.items()})
            offset += part_ok.size
    return Bands(case, tuple(models), i, samples, values, ok, errors)


def delta_method(case: Case, models=None, slip=None, *, executor=None) -> pd.DataFrame:
    """First-order (delta-method) mean and standard deviation of every result column.

    Parameters
    ----------
    case : Case
        a case with :attr:`~trackcalc.models.case.Case.uncertainty`
    models : str or sequence of str, optional
        default the case's ``[run] models`` [-]
    slip : array_like, optional
        default the case's ``[run] slip`` [-]
    executor : concurrent.futures.Executor, optional

    Returns
    -------
    pandas.DataFrame
        per model and slip, ``R_mean`` (the result at the means) and
        ``R_sd`` (:math:`\\sqrt{g^T C g}`) for each numeric column R

    Notes
    -----
    The gradient is by central differences, steps of :math:`10^{-3}` of each
    value's standard deviation (2p + 1 solves); a key with zero sd does not
    contribute.  The steps stay well inside the valid ranges for any sd a
    sampler would accept.

    Examples
    --------
    >>> import dataclasses
    >>> from trackcalc import default_case
    >>> from trackcalc.models.case import Uncertainty
    >>> case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
    ...     ("soil.c_a",), (200.0,), ((1.0,),)))
    >>> d = delta_method(case, "uniform", slip=[0.2])
    >>> round(float(d["drawbar_pull_N_mean"][0])), round(float(d["drawbar_pull_N_sd"][0]))
    (15122, 213)
    """
    models = _models(case, models)
    unc = case_uncertainty(case)
    i = np.atleast_1d(check_slip(case.run.slip if slip is None else slip)).ravel()
    names = tuple(unc.names)
    mean = np.array([float(getattr(getattr(case, n.partition(".")[0]), n.partition(".")[2]))
                     for n in names])
    sd = np.asarray(unc.sd, dtype=float)
    h = _DELTA_STEP * np.where(sd > 0, sd, 1.0)
    p = len(names)
    sets = np.repeat(mean[None, :], 2 * p + 1, axis=0)
    for j in range(p):
        sets[1 + 2 * j, j] += h[j]
        sets[2 + 2 * j, j] -= h[j]
    cov = unc.covariance()
    frames = []
    for m in models:
        b = batch_sweep(case, m, names, sets, i, executor=executor)
        if not b.ok.all():
            k = int(np.flatnonzero(~b.ok)[0])
            raise InputError(f"{m} model: the delta method's step of {names[(k - 1) // 2]} "
                             f"cannot be solved: {b.errors[k]}")
        out = {"model": m, "slip": i}
        for col in NUMERIC_COLUMNS:
            v = b.columns[col]
            g = np.stack([(v[1 + 2 * j] - v[2 + 2 * j]) / (2 * h[j]) for j in range(p)],
                         axis=-1)  # (M, p)
            var = np.einsum("mi,ij,mj->m", g, cov, g)
            out[f"{col}_mean"] = v[0]
            out[f"{col}_sd"] = np.sqrt(np.maximum(var, 0.0))
        frames.append(pd.DataFrame(out))
    return pd.concat(frames, ignore_index=True)


def running_statistics(values, counts=None) -> pd.DataFrame:
    """Mean and standard deviation of the first n samples, for growing n: convergence.

    Parameters
    ----------
    values : array_like, shape (N,)
        one result of each sample, in sample order (NaN for refused samples
        is left out)
    counts : array_like of int, optional
        the n to report; default about 30 steps from 10 to N, geometric

    Returns
    -------
    pandas.DataFrame
        ``n``, ``mean``, ``sd`` and ``se_mean`` (:math:`s/\\sqrt{n}`)

    Examples
    --------
    >>> t = running_statistics([1.0, 2.0, 3.0, 4.0], counts=[2, 4])
    >>> t["mean"].tolist(), [round(v, 4) for v in t["sd"]]
    ([1.5, 2.5], [0.7071, 1.291])
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if counts is None:
        counts = np.unique(np.geomspace(min(10, v.size), v.size, 30).astype(int))
    counts = np.asarray(counts, dtype=int)
    if counts.size and (counts.min() < 1 or counts.max() > v.size):
        raise InputError(f"counts must lie in [1, {v.size}]")
    c1 = np.cumsum(v)
    c2 = np.cumsum((v - v[0]) ** 2) if v.size else v
    d1 = np.cumsum(v - v[0]) if v.size else v
    mean = c1[counts - 1] / counts
    with np.errstate(invalid="ignore", divide="ignore"):
        var = (c2[counts - 1] - d1[counts - 1] ** 2 / counts) / (counts - 1)
    sd = np.sqrt(np.maximum(var, 0.0))
    sd = np.where(counts > 1, sd, np.nan)
    return pd.DataFrame({"n": counts, "mean": mean, "sd": sd, "se_mean": sd / np.sqrt(counts)})
