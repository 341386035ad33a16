"""Samples of the uncertain case values: a correlated normal, truncated to the valid ranges.

A case's :attr:`~trackcalc.models.case.Case.uncertainty` gives standard
deviations and correlations of some values, whose means are the case's own
values.  :func:`sample_values` draws from that multivariate normal
(``numpy.random.default_rng(seed)``, Cholesky factor of the covariance) and
keeps only the draws where every value lies in its key's valid range (the
parameter registry's): the truncated distribution, by rejection, never a
value clipped or passed on outside its range.  How many draws were rejected
is reported with the samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError
from ..core.parameters import parameter
from ..models.case import Case

__all__ = ["Samples", "sample_values", "case_uncertainty", "MAX_REJECTED_FRACTION"]

#: More rejected draws than this fraction means the ranges cut the
#: distribution so much that it is no longer the one the case describes [-].
MAX_REJECTED_FRACTION = 0.5


@dataclass(frozen=True, eq=False)
class Samples:
    """Draws of the uncertain case values.

    Attributes
    ----------
    names : tuple of str
        the keys, ``table.key`` [-]
    values : ndarray, shape (n, p)
        one row a draw, SI (degrees for angles)
    seed : int
        the generator's seed [-]
    drawn : int
        draws made, accepted or not [-]
    rejected : dict of str to int
        key -> draws rejected for a value of it outside its valid range [-]
    """

    names: tuple
    values: np.ndarray
    seed: int
    drawn: int
    rejected: dict

    def describe(self) -> str:
        """One line: how many draws, how many rejected and for which keys."""
        n = self.values.shape[0]
        lost = self.drawn - n
        if not lost:
            return f"{n} samples (seed {self.seed}), none outside a valid range"
        why = ", ".join(f"{k} {v}" for k, v in self.rejected.items() if v)
        return (f"{n} samples (seed {self.seed}) of a normal truncated to the valid ranges: "
                f"{lost} of {self.drawn} draws rejected ({why})")


def _in_range(p, v):
    ok = np.isfinite(v)
    if p.lo is not None:
        ok &= v > p.lo if p.lo_open else v >= p.lo
    if p.hi is not None:
        ok &= v < p.hi if p.hi_open else v <= p.hi
    return ok


def case_uncertainty(case: Case):
    """The case's :class:`~trackcalc.models.case.Uncertainty`; an InputError if it has none."""
    if not case.uncertainty:
        raise InputError("the case gives no uncertainty: write a value as "
                         "{ value = ..., sd = ... } in the case file (docs/case-file.md)")
    return case.uncertainty


def sample_values(case: Case, n: int, seed: int = 0) -> Samples:
    """``n`` draws of the case's uncertain values, truncated to their valid ranges.

    Parameters
    ----------
    case : Case
        a case with :attr:`~trackcalc.models.case.Case.uncertainty`
    n : int
        number of samples, >= 1 [-]
    seed : int, optional
        seed of ``numpy.random.default_rng``: the same seed gives the same
        samples [-]

    Returns
    -------
    Samples

    Raises
    ------
    InputError
        for a case without uncertainty, a covariance that is not positive
        semi-definite, or ranges that reject more than
        :data:`MAX_REJECTED_FRACTION` of the draws.

    Examples
    --------
    >>> import dataclasses
    >>> from trackcalc import default_case
    >>> from trackcalc.models.case import Uncertainty
    >>> case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
    ...     ("soil.K", "soil.c_a"), (0.002, 200.0), ((1.0, 0.0), (0.0, 1.0))))
    >>> s = sample_values(case, 4000, seed=1)
    >>> s.values.shape, [round(float(v), 1) for v in s.values.std(axis=0) * (1e3, 1)]
    ((4000, 2), [2.0, 199.1])
    """
    unc = case_uncertainty(case)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError(f"samples = {n!r} must be a whole number >= 1")
    names = tuple(unc.names)
    params, mean = [], []
    for name in names:
        table, _, key = name.partition(".")
        params.append(parameter(table, key))
        value = getattr(getattr(case, table), key)
        if value is None:
            raise InputError(f"{name} has an uncertainty but no value in the case")
        mean.append(float(value))
    mean = np.array(mean)
    cov = unc.covariance()
    # the Cholesky factor of a semi-definite matrix: from its eigen decomposition, so that a
    # correlation of exactly +-1 (a parameter fixed by another) is allowed
    w, v = np.linalg.eigh(cov)
    if w.min() < -1e-10 * max(w.max(), 1e-300):
        raise InputError("the correlations of the uncertain values are not possible together "
                         "(their matrix is not positive semi-definite): check [correlation]")
    factor = v * np.sqrt(np.clip(w, 0.0, None))
    rng = np.random.default_rng(seed)
    kept, drawn, have = [], 0, 0
    rejected = {name: 0 for name in names}  # by the first key out of its range
    while have < n and drawn <= 20 * n + 1000:
        draw = mean + rng.standard_normal((2 * max(n - have, 64), len(names))) @ factor.T
        inside = np.column_stack([_in_range(p, draw[:, j]) for j, p in enumerate(params)])
        ok = inside.all(axis=1)
        accepted = np.flatnonzero(ok)
        if accepted.size >= n - have:  # the draws after the last one needed are not used
            cut = accepted[n - have - 1] + 1
            draw, inside, ok = draw[:cut], inside[:cut], ok[:cut]
        drawn += draw.shape[0]
        first_out = np.argmin(inside[~ok], axis=1)
        for j, name in enumerate(names):
            rejected[name] += int(np.sum(first_out == j))
        kept.append(draw[ok])
        have += int(ok.sum())
    values = np.concatenate(kept) if kept else np.empty((0, len(names)))
    if values.shape[0] < n or drawn - n > MAX_REJECTED_FRACTION * drawn:
        worst = max(rejected, key=rejected.get)
        raise InputError(f"the valid ranges reject {drawn - values.shape[0]} of {drawn} draws "
                         f"(most for {worst}): the uncertainty is too wide for the valid range "
                         "of its parameter; give a smaller sd")
    return Samples(names, values, int(seed), int(drawn), rejected)
