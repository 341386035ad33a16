"""Synthetic traction records: a model's curve at chosen slips, plus seeded noise.

For planning a field test before it is run (would these slips and loads
separate c_a and δ?), for the tests of the calibration, and for the
benchmarks: :func:`synthetic_traction` returns a table in the records file
format (:func:`trackcalc.iotools.traction.read_traction_records`), so that
``synthetic_traction(...).to_csv(path, index=False)`` writes a file the
reader, ``trackcalc compare`` and ``trackcalc fit-traction`` take.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core.errors import InputError
from ..models.case import Case
from .evaluate import QUANTITIES, model_values

__all__ = ["synthetic_traction"]


def synthetic_traction(case: Case, model: str, slip, *, noise=None, seed=0, test="run1",
                       exact=None) -> pd.DataFrame:
    """A model's drawbar pull and tractive effort at ``slip``, plus Gaussian noise.

    Parameters
    ----------
    case : Case
        the "true" case the records are made from
    model : str
        the model [-]
    slip : array_like
        the slips, in [0, 1], any order, repeats allowed [-]
    noise : dict of str to float, optional
        standard deviation of the noise of each quantity (``"drawbar_pull"``,
        ``"tractive_effort"``); default 300 N and 200 N [N]
    seed : int, optional
        seed of ``numpy.random.default_rng`` [-]
    test : str, optional
        the run's name, the ``test`` column [-]
    exact : bool, optional
        as in :func:`~trackcalc.analysis.evaluate.model_values` [-]

    Returns
    -------
    pandas.DataFrame
        columns ``test``, ``slip``, ``weight_N``, ``drawbar_pull_N``,
        ``tractive_effort_N`` (vehicle totals), one row per slip

    Examples
    --------
    >>> from trackcalc import default_case
    >>> df = synthetic_traction(default_case(), "uniform", [0.1, 0.2], noise={
    ...     "drawbar_pull": 0.0, "tractive_effort": 0.0})
    >>> df.columns.tolist()
    ['test', 'slip', 'weight_N', 'drawbar_pull_N', 'tractive_effort_N']
    >>> df["drawbar_pull_N"].round(1).tolist()
    [13752.4, 15122.1]
    """
    noise = {"drawbar_pull": 300.0, "tractive_effort": 200.0} if noise is None else dict(noise)
    for q, sd in noise.items():
        if q not in QUANTITIES:
            raise InputError(f"noise: unknown quantity {q!r}; valid: {', '.join(QUANTITIES)}")
        if not (isinstance(sd, (int, float)) and np.isfinite(sd) and sd >= 0):
            raise InputError(f"noise[{q!r}] = {sd!r} N must be a number >= 0")
    i = np.atleast_1d(np.asarray(slip, dtype=float)).ravel()
    values = model_values(case, model, i, QUANTITIES, exact=exact, estimate_error=False).values
    rng = np.random.default_rng(seed)
    out = {"test": test, "slip": i, "weight_N": float(case.vehicle.weight)}
    for q in QUANTITIES:
        out[f"{q}_N"] = values[q] + rng.normal(size=i.size) * noise.get(q, 0.0)
    return pd.DataFrame(out)
