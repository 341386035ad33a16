"""Uncertainty carried to the results: Monte Carlo bands and the delta method (issue 12)."""

from __future__ import annotations

import dataclasses
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
import pytest

from trackcalc import default_case, sweep
from trackcalc.analysis.sampling import sample_values
from trackcalc.analysis.uncertainty import (
    delta_method,
    monte_carlo,
    monte_carlo_chunks,
    monte_carlo_memory,
    running_statistics,
)
from trackcalc.core.errors import InputError
from trackcalc.models.case import Uncertainty

SLIPS = np.array([0.05, 0.1, 0.2, 0.4])


def uncertain(case=None, names=("soil.c_a", "soil.delta", "soil.K"), sd=(150.0, 1.0, 0.002),
              correlation=None):
    case = default_case() if case is None else case
    p = len(names)
    corr = np.eye(p) if correlation is None else np.asarray(correlation)
    return dataclasses.replace(case, uncertainty=Uncertainty(
        tuple(names), tuple(sd), tuple(map(tuple, corr))))


def test_uniform_pull_monte_carlo_agrees_with_the_delta_method():
    """Independent sds on c_a, delta and K: where the uniform model's pull is nearly
    linear in them, the Monte Carlo mean and sd agree with the delta method within
    4 Monte Carlo standard errors (mean: s/sqrt(N); sd: s/sqrt(2(N-1)))."""
    case = uncertain()
    n = 4000
    mc = monte_carlo(case, "uniform", n=n, seed=11, slip=SLIPS).table()
    dm = delta_method(case, "uniform", slip=SLIPS)
    for col in ("drawbar_pull_N", "tractive_effort_N", "traction_coefficient"):
        s = mc[f"{col}_sd"].to_numpy()
        se_mean, se_sd = s / math.sqrt(n), s / math.sqrt(2 * (n - 1))
        assert np.all(np.abs(mc[f"{col}_mean"] - dm[f"{col}_mean"]) < 4 * se_mean + 1e-9), col
        assert np.all(np.abs(s - dm[f"{col}_sd"]) < 4 * se_sd + 1e-9), col


def test_delta_method_is_the_closed_form_gradient():
    """The uniform model's thrust per track is (A c_a + W_t tan delta) g(iL/K) (Wong's
    closed form, drive limit not reached): with an sd on c_a alone the delta-method sd of
    the vehicle's drawbar pull is n_t A g (1 - f_i) sd(c_a)."""
    case = uncertain(names=("soil.c_a",), sd=(200.0,))
    d = delta_method(case, "uniform", slip=SLIPS)
    tr = case.track
    lam = SLIPS * tr.contact_length / case.soil.K
    g = 1 - (1 - np.exp(-lam)) / lam
    expected = 2 * tr.width * tr.contact_length * g * (1 - tr.internal_loss) * 200.0
    np.testing.assert_allclose(d["drawbar_pull_N_sd"], expected, rtol=1e-7)
    ref = sweep(case, "uniform", SLIPS)
    # the batch's vectorised node sums may differ from sweep's in the last bit
    np.testing.assert_allclose(d["drawbar_pull_N_mean"], ref["drawbar_pull_N"], rtol=1e-13)


def test_bands_are_percentiles_of_the_sampled_curves():
    case = uncertain()
    b = monte_carlo(case, ["uniform", "trapezoidal"], n=300, seed=2, slip=SLIPS)
    t = b.table()
    s = sample_values(case, 300, seed=2)
    # the same sampler with the same seed, as monte_carlo calls it: bit-identical
    np.testing.assert_array_equal(b.samples.values, s.values)
    # sample 17, solved on its own, is row 17 of the sampled values
    keys = {f"{n.replace('.', '__')}": float(v) for n, v in zip(s.names, s.values[17],
                                                                strict=True)}
    one = sweep(case.replace(**keys), "trapezoidal", SLIPS)
    np.testing.assert_allclose(b.values["trapezoidal"]["drawbar_pull_N"][17],
                               one["drawbar_pull_N"], rtol=1e-12)
    rows = t[t.model == "trapezoidal"]
    v = b.values["trapezoidal"]["drawbar_pull_N"]
    # the table's percentiles are np.percentile's, and its median the 50 % percentile, which
    # interpolates between the middle values otherwise than np.median averages them: the
    # same numbers to round-off (1e-12 relative; atol in N for a curve through zero)
    np.testing.assert_allclose(rows["drawbar_pull_N_q975"], np.percentile(v, 97.5, axis=0),
                               rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(rows["drawbar_pull_N_q500"], np.median(v, axis=0), rtol=1e-12,
                               atol=1e-9)
    assert (rows["drawbar_pull_N_q025"] < rows["drawbar_pull_N_q500"]).all()
    d = b.derived()
    assert set(d["result"]) == {"max_drawbar_pull_N", "slip_at_max_drawbar_pull",
                                "max_tractive_efficiency", "slip_at_max_tractive_efficiency"}
    mx = d[(d.model == "uniform") & (d.result == "max_drawbar_pull_N")]
    assert mx["mean"].item() == pytest.approx(
        b.values["uniform"]["drawbar_pull_N"].max(axis=1).mean(), rel=1e-12)


def test_the_same_seed_gives_the_same_bands_on_a_process_pool():
    case = uncertain()
    serial = monte_carlo(case, "trapezoidal", n=120, seed=5, slip=SLIPS).table()
    with ProcessPoolExecutor(max_workers=2) as ex:
        pooled = monte_carlo(case, "trapezoidal", n=120, seed=5, slip=SLIPS,
                             executor=ex).table()
    # serially monte_carlo hands batch_sweep chunks of 6 sets, on the pool one of all 120:
    # the blocks of the vectorised solve differ, so the node sums may round differently in
    # the last bit (on another processor): 1e-12 relative; atol for the columns that are 0
    pd.testing.assert_frame_equal(serial, pooled, check_exact=False, rtol=1e-12, atol=1e-9)
    other = monte_carlo(case, "trapezoidal", n=120, seed=6, slip=SLIPS).table()
    assert not serial.equals(other)


def test_refused_samples_are_counted_not_passed_on():
    """k_phi with an sd of 40 % of its value: about 1 draw in 200 gives k_c/b + k_phi <= 0,
    a soil with no pressure at all (seed 1: 2 of 400).  Those samples are left out and
    counted, with the model's reason; the rest give numbers."""
    case = uncertain(names=("soil.k_phi",), sd=(600e3,))
    b = monte_carlo(case, "uniform", n=400, seed=1, slip=SLIPS)
    refused = ~b.ok["uniform"]
    assert np.isfinite(b.values["uniform"]["drawbar_pull_N"][~refused]).all()
    assert np.isnan(b.values["uniform"]["drawbar_pull_N"][refused]).all()
    assert refused.sum() == 2
    assert "2 of 400 samples refused by the model" in b.describe()
    assert "k_c/width + k_phi" in b.describe()
    assert b.table()["n_ok"].iloc[0] == int((~refused).sum())


def test_running_statistics_and_refusals():
    rng = np.random.default_rng(0)
    v = rng.normal(3.0, 2.0, 5000)
    t = running_statistics(v)
    last = t.iloc[-1]
    assert last["n"] == 5000
    assert last["mean"] == pytest.approx(v.mean(), rel=1e-12)
    assert last["sd"] == pytest.approx(v.std(ddof=1), rel=1e-9)
    with pytest.raises(InputError, match="no uncertainty"):
        monte_carlo(default_case(), "uniform", n=10)
    with pytest.raises(InputError, match="no uncertainty"):
        delta_method(default_case(), "uniform")
    with pytest.raises(InputError, match="unknown model"):
        monte_carlo(uncertain(), "tank", n=10)


def test_progress_is_told_each_model_its_start_and_its_chunks():
    """Issue 17: ``progress(model, done, total)``, first ``done = 0`` as a model starts, so
    that the command line can time each model and estimate it from its first chunk."""
    case = uncertain()
    calls = []
    monte_carlo(case, ["uniform", "rigid"], n=300, seed=1, slip=[0.2],
                progress=lambda *a: calls.append(a))
    for m in ("uniform", "rigid"):
        mine = [done for model, done, total in calls if model == m]
        assert mine[0] == 0 and mine[-1] == 300 and mine == sorted(mine), (m, mine)
        assert all(total == 300 for model, _, total in calls if model == m)
        assert [d for d, _ in monte_carlo_chunks(m, 300)] == mine[:-1]
    assert [c[0] for c in calls] == sorted((c[0] for c in calls), key=["uniform",
                                                                      "rigid"].index)
    # the rigid model's first chunk is small (about 1 %: the estimate comes early), the
    # uniform model's the issue 12 chunk of a twentieth
    assert [d for m, d, _ in calls if m == "rigid"][1] == 3
    assert [d for m, d, _ in calls if m == "uniform"][1] == 15


def test_the_chunks_of_the_vectorised_models_are_those_of_issue_12():
    """So that their node sums round as before (the bands unchanged to the last bit on one
    machine): chunks of a twentieth, serially; on an executor at least 4 blocks of 512 sets
    a worker; the rigid and flexible models, solved set by set, start with a small one."""
    class Pool:
        _max_workers = 3

    for n in (1, 7, 20, 300, 2000, 10_001):
        step = max(1, n // 20)
        old = [(s, min(n, s + step)) for s in range(0, n, step)]
        assert monte_carlo_chunks("trapezoidal", n) == old
        assert monte_carlo_chunks("uniform", n, chunk_size=64) == [
            (s, min(n, s + 64)) for s in range(0, n, 64)]
        pooled = max(step, 4 * 512 * 3)
        assert monte_carlo_chunks("uniform", n, Pool()) == [
            (s, min(n, s + pooled)) for s in range(0, n, pooled)]
        wheeled = monte_carlo_chunks("flexible", n)
        assert wheeled[0] == (0, min(n, step, max(1, -(-n // 100))))
        assert [a for a, _ in wheeled[1:]] == [b for _, b in wheeled[:-1]] and \
            wheeled[-1][1] == n
        first = monte_carlo_chunks("rigid", n, Pool())[0]
        assert first[1] >= min(n, 3)  # a set for every worker


def test_the_wheeled_models_give_the_same_numbers_however_the_samples_are_cut():
    """The rigid model solves set by set (the serial loop of batch_sweep): the new small
    first chunk cannot change a number, bit for bit."""
    case = uncertain()
    a = monte_carlo(case, "rigid", n=40, seed=3, slip=[0.1, 0.3])
    b = monte_carlo(case, "rigid", n=40, seed=3, slip=[0.1, 0.3], chunk_size=40)
    for col in a.values["rigid"]:
        np.testing.assert_array_equal(a.values["rigid"][col], b.values["rigid"][col])


def test_the_memory_estimate_lies_above_the_measured_peak():
    """tracemalloc sees numpy's buffers: the peak of monte_carlo and its tables against
    monte_carlo_memory, which the command line checks before any work."""
    import tracemalloc

    case = uncertain()
    monte_carlo(case, ["uniform", "rigid"], n=8, slip=[0.1, 0.2])  # one-time caches
    for models, n, slips in ((["uniform", "trapezoidal"], 20_000, 25), (["uniform"], 3000, 61),
                             (["rigid"], 30, 25)):
        tracemalloc.start()
        try:
            b = monte_carlo(case, models, n=n, slip=np.linspace(0, 0.6, slips))
            b.table(), b.derived()
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        need = monte_carlo_memory(n, len(models), slips, 3)
        assert peak <= need, (models, peak, need)
        if n > 1000:  # where the counts, not the fixed working memory, make the peak
            assert peak > 0.5 * need, (models, peak, need)


def test_one_sample_says_why_it_has_no_spread_and_a_seed_is_from_zero():
    b = monte_carlo(uncertain(), "uniform", n=1, slip=SLIPS)
    assert np.isnan(b.table()["drawbar_pull_N_sd"]).all()
    assert ("uniform: 1 sample solved: one sample has no spread, so its sd is NaN and its "
            "percentiles are that sample's values") in b.describe()
    assert "no spread" not in monte_carlo(uncertain(), "uniform", n=2, slip=SLIPS).describe()
    with pytest.raises(InputError, match=r"seed = -1 must be a whole number >= 0"):
        monte_carlo(uncertain(), "uniform", n=4, seed=-1)
