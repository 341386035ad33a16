"""Models against measured traction, and the calibration of case keys to it (issue 11).

Records are made here from stated parameters ("the truth") with the models
themselves plus seeded Gaussian noise, so that what a calibration should
find is known: the truth with noise-free records (to the solver's
tolerance), intervals that cover it at their stated rate over many seeds,
warnings where the records cannot tell parameters apart.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from scipy import stats

from trackcalc import default_case
from trackcalc.analysis import calibrate_traction, compare_traction, free_parameter, model_values
from trackcalc.analysis.compare import fit_metrics
from trackcalc.analysis.evaluate import model_totals
from trackcalc.core.errors import InputError
from trackcalc.fitting import FitWarning
from trackcalc.iotools.traction import TractionRecords
from trackcalc.models.sweep import sweep

TRUTH = {"soil__K": 0.040, "track__internal_loss": 0.05}
SLIPS = np.arange(1, 41) * 0.01


def make_records(case, model="uniform", slips=SLIPS, noise=(300.0, 200.0), seed=0,
                 weights=(None,), quantities=("drawbar_pull", "tractive_effort"),
                 outliers=0.0, per_track=False):
    """Synthetic records: ``case``'s model at ``slips`` (one run per weight) plus noise [N]."""
    rng = np.random.default_rng(seed)
    tests, slip, weight, forces = [], [], [], {q: [] for q in quantities}
    for k, w in enumerate(weights):
        cw = case if w is None else case.replace(vehicle__weight=w)
        df = sweep(cw, model, slips)
        for q, sd in zip(quantities, noise, strict=False):
            f = df[f"{q}_N"].to_numpy() + rng.normal(size=slips.size) * sd
            if outliers and q == "drawbar_pull":
                hit = rng.random(slips.size) < outliers
                f[hit] += 5000.0
            forces[q].append(f / (case.vehicle.tracks if per_track else 1))
        tests += [f"run{k}"] * slips.size
        slip.append(slips)
        weight.append(np.full(slips.size, cw.vehicle.weight))
    n = sum(len(s) for s in slip)
    return TractionRecords("synthetic.csv", (), np.array(tests), np.concatenate(slip),
                           {q: np.concatenate(v) for q, v in forces.items()},
                           {q: per_track for q in quantities}, np.arange(2, 2 + n),
                           weight=np.concatenate(weight), n_rows=n)


def quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        return fn(*args, **kwargs)


def with_warnings(fn, *args, **kwargs):
    """``fn``'s result and the messages of the FitWarnings it issued."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FitWarning)
        out = fn(*args, **kwargs)
    return out, [str(w.message) for w in caught if issubclass(w.category, FitWarning)]


# ---------------------------------------------------------------------------
# model values at measured slips


@pytest.mark.parametrize("model", ["uniform", "trapezoidal", "rigid", "flexible"])
def test_exact_values_are_the_sweep_at_each_slip(model):
    case = default_case()
    slip = np.array([0.3, 0.05, 0.3, 0.12, 0.05])
    v = model_values(case, model, slip)
    df = sweep(case, model, slip)
    assert v.method == "exact" and v.n_solved == 3
    for q in ("drawbar_pull", "tractive_effort"):
        np.testing.assert_allclose(v.values[q], df[f"{q}_N"], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("model", ["trapezoidal", "flexible"])
def test_grid_values_are_within_their_stated_error(model):
    """On the grid, the spline's error at 3,000 random slips is no more than about the
    estimate at the grid's midpoints (the estimate may be exceeded by a little between
    them: at most twice), and the estimate itself is small (< 2 N on ~15 kN)."""
    case = default_case()
    rng = np.random.default_rng(5)
    slip = rng.uniform(0.005, 0.6, 3000)
    v = model_values(case, model, slip, exact=False)
    exact = model_totals(case, model, slip)
    assert v.method == "grid"
    for q in ("drawbar_pull", "tractive_effort"):
        actual = np.max(np.abs(v.values[q] - exact[q]))
        assert 0 < v.interpolation_error[q] < 2.0
        assert actual <= 2.0 * v.interpolation_error[q], (q, actual, v.interpolation_error)
    assert "interpolation error" in v.describe()


def test_metrics_are_the_textbook_formulas():
    y = np.array([1.0, 4.0, 2.0, 8.0])
    m = np.array([1.5, 3.0, 2.0, 7.0])
    r = y - m
    got = fit_metrics(y, m)
    assert got["rmse_N"] == pytest.approx(np.sqrt(np.mean(r**2)), rel=1e-15)
    assert got["bias_N"] == pytest.approx(np.mean(r), rel=1e-15)
    assert got["mae_N"] == pytest.approx(np.mean(np.abs(r)), rel=1e-15)
    assert got["r_squared"] == pytest.approx(1 - np.sum(r**2) / np.sum((y - y.mean())**2),
                                             rel=1e-15)


def test_comparison_points_residuals_and_per_track_records():
    case = default_case()
    rec = make_records(case, "uniform", noise=(0.0, 0.0), per_track=True,
                       weights=(24e3, 30e3))
    cmp = compare_traction(case, rec, ["uniform", "trapezoidal"])
    pts = cmp.points
    # per-track records are vehicle totals in the comparison: the uniform model
    # reproduces its own noise-free records
    np.testing.assert_allclose(pts["uniform_residual_N"], 0.0, atol=1e-6)
    # the residual is this very subtraction of the two columns: exact
    np.testing.assert_array_equal(pts["trapezoidal_residual_N"],
                                  pts["measured_N"] - pts["trapezoidal_N"])
    assert set(pts["weight_N"]) == {24e3, 30e3}
    m = cmp.metrics
    assert set(m["test"]) == {"(all)", "run0", "run1"}
    row = m[(m.model == "trapezoidal") & (m.quantity == "drawbar_pull") & (m.test == "(all)")]
    sel = pts[pts.quantity == "drawbar_pull"]
    assert row["n"].item() == len(sel) == 80
    assert row["rmse_N"].item() == pytest.approx(
        np.sqrt(np.mean(sel["trapezoidal_residual_N"] ** 2)), rel=1e-12)
    # the heavier run's curve is the case at 30 kN
    c30 = cmp.curves[(cmp.curves.model == "uniform") & (cmp.curves.weight_N == 30e3)]
    ref = sweep(case.replace(vehicle__weight=30e3), "uniform", c30["slip"].to_numpy())
    np.testing.assert_allclose(c30["drawbar_pull_N"], ref["drawbar_pull_N"], rtol=1e-13)


# ---------------------------------------------------------------------------
# calibration


@pytest.mark.parametrize("model", ["uniform", "trapezoidal", "rigid"])
def test_noise_free_records_give_back_the_truth(model):
    truth = default_case().replace(**TRUTH)
    rec = make_records(truth, model, noise=(0.0, 0.0), weights=(24e3, 30e3))
    fit = quiet(calibrate_traction, default_case(), rec, model, "K, internal_loss")
    assert fit.fit["K"] == pytest.approx(0.040, rel=1e-6)
    assert fit.fit["internal_loss"] == pytest.approx(0.05, rel=1e-6)
    assert fit.fit.rmse < 1e-3  # N, on forces of ~15 kN
    assert fit.case.soil.K == fit.fit["K"]  # the estimate itself, copied into the case
    assert fit.estimates() == {"soil.K": fit.fit["K"], "track.internal_loss":
                               fit.fit["internal_loss"]}


def test_intervals_cover_the_truth_at_their_rate_over_many_seeds():
    """40 seeds of records from a known truth: the 95 % intervals of K and of the
    internal loss must cover it in at least 34 of 40.  With a true rate of 95 %,
    fewer than 34 happens with probability stats.binom.cdf(33, 40, 0.95) = 0.34 %
    per parameter.  And the standard errors must be honest, not merely wide: their
    mean is within 35 % of the scatter of the estimates over the seeds."""
    truth = default_case().replace(**TRUTH)
    seeds = range(40)
    covered = {"K": 0, "internal_loss": 0}
    est = {"K": [], "internal_loss": []}
    se = {"K": [], "internal_loss": []}
    for seed in seeds:
        rec = make_records(truth, "uniform", seed=seed, noise=(300.0,),
                           quantities=("drawbar_pull",))
        fit = quiet(calibrate_traction, default_case(), rec, "uniform", ["K", "internal_loss"])
        for name, true in (("K", 0.040), ("internal_loss", 0.05)):
            lo, hi = fit.fit.interval(name)
            covered[name] += lo <= true <= hi
            est[name].append(fit.fit[name])
            se[name].append(fit.fit.standard_error(name))
    assert stats.binom.cdf(33, 40, 0.95) == pytest.approx(0.0034, abs=0.0001)
    for name in covered:
        assert covered[name] >= 34, (name, covered[name])
        spread = np.std(est[name], ddof=1)
        assert np.mean(se[name]) == pytest.approx(spread, rel=0.35), name
        assert np.mean(est[name]) == pytest.approx({"K": 0.040, "internal_loss": 0.05}[name],
                                                   abs=2 * spread / np.sqrt(40) + 1e-12)


def test_at_one_load_cohesion_and_angle_are_flagged_as_inseparable():
    """Uniform pressure at one load: the thrust is (A c_a + W tan delta) g(K), so c_a
    and delta enter only through one sum; two loads separate them."""
    truth = default_case().replace(**TRUTH)
    one = make_records(truth, "uniform", seed=1)
    fit, msgs = with_warnings(calibrate_traction, default_case(), one, "uniform",
                              "c_a,delta,K")
    assert any("soil.c_a and soil.delta are determined only together" in m
               and "runs at different loads separate them" in m for m in msgs) or any(
        "singular Jacobian" in m for m in msgs), msgs
    two = make_records(truth, "uniform", seed=1, weights=(18e3, 36e3))
    fit2, msgs2 = with_warnings(calibrate_traction, default_case(), two, "uniform",
                                "c_a,delta,K")
    assert not any("different loads" in m or "singular" in m for m in msgs2), msgs2
    for name, true in (("c_a", 2690.0), ("delta", 29.9), ("K", 0.040)):
        lo, hi = fit2.fit.interval(name)
        assert lo <= true <= hi, (name, lo, hi)


def test_records_below_the_knee_are_flagged():
    truth = default_case().replace(**TRUTH)
    low = make_records(truth, "uniform", slips=np.linspace(0.002, 0.02, 10), seed=2)
    _, msgs = with_warnings(calibrate_traction, default_case(), low, "uniform", "K,c_a")
    assert any("below the knee of the curve" in m and "(c_a) is extrapolated" in m
               for m in msgs), msgs
    _, msgs = with_warnings(calibrate_traction, default_case(), make_records(
        truth, "uniform", seed=2), "uniform", "K,c_a")
    assert not any("knee" in m for m in msgs), msgs


def test_a_key_the_records_do_not_see_is_flagged():
    """The tractive effort is the thrust before the internal losses: it does not
    depend on internal_loss at all."""
    truth = default_case().replace(**TRUTH)
    rec = make_records(truth, "uniform", quantities=("tractive_effort",), noise=(200.0,))
    fit, msgs = with_warnings(calibrate_traction, default_case(), rec, "uniform",
                              "K,internal_loss")
    assert any("do not depend on track.internal_loss" in m for m in msgs), msgs
    # the start value, left as it was (no step is taken along it): exact
    assert fit.fit["internal_loss"] == default_case().track.internal_loss


def test_an_estimate_on_its_bound_is_flagged():
    """Records with more pull than even a loss-free track gives push the internal loss
    to its lower bound, 0."""
    truth = default_case().replace(track__internal_loss=0.0)
    rec = make_records(truth, "uniform", noise=(0.0,), quantities=("drawbar_pull",))
    rec.forces["drawbar_pull"][:] += 800.0
    fit, msgs = with_warnings(calibrate_traction, default_case(), rec, "uniform",
                              "internal_loss")
    assert fit.fit["internal_loss"] == pytest.approx(0.0, abs=1e-12)
    assert any("track.internal_loss = 0 reached the bound 0" in m for m in msgs), msgs
    assert not any("poorly determined" in m for m in msgs), msgs


def test_a_robust_loss_resists_outliers():
    truth = default_case().replace(**TRUTH)
    rec = make_records(truth, "uniform", seed=3, outliers=0.1, quantities=("drawbar_pull",),
                       weights=(24e3, 24e3, 30e3))
    plain = quiet(calibrate_traction, default_case(), rec, "uniform", "K,internal_loss")
    robust = quiet(calibrate_traction, default_case(), rec, "uniform", "K,internal_loss",
                   loss="soft_l1")
    err_plain = abs(plain.fit["internal_loss"] - 0.05)
    err_robust = abs(robust.fit["internal_loss"] - 0.05)
    assert err_robust < 0.5 * err_plain
    lo, hi = robust.fit.interval("internal_loss")
    assert lo <= 0.05 <= hi
    assert any("soft_l1" in n and "f_scale" in n for n in robust.notes)
    assert robust.f_scale == pytest.approx(300.0, rel=0.5)  # the noise's sd, robustly


def test_binning_is_stated_and_close_to_the_full_fit():
    truth = default_case().replace(**TRUTH)
    rec = make_records(truth, "uniform", seed=4, slips=np.linspace(0.01, 0.4, 400))
    full = quiet(calibrate_traction, default_case(), rec, "uniform", "K,internal_loss")
    binned = quiet(calibrate_traction, default_case(), rec, "uniform", "K,internal_loss",
                   bins=20)
    assert binned.binning.startswith("800 points binned into 40 bin means")
    for name in ("K", "internal_loss"):
        assert abs(binned.fit[name] - full.fit[name]) < full.fit.standard_error(name)


def test_free_parameter_names_and_refusals():
    assert free_parameter("soil.K")[0] == "soil"
    assert free_parameter(" delta ")[1].key == "delta"
    for bad, match in (("sinkage", "not a number a fit can vary"),
                       ("tracks", "not a number a fit can vary"),
                       ("Kc", "is not a case key"), ("road.K", "unknown table"),
                       ("", "is not a case key")):
        with pytest.raises(InputError, match=match):
            free_parameter(bad)
    rec = make_records(default_case(), "uniform", seed=0)
    for kwargs, match in ((dict(free="K,soil.K"), "given twice"),
                          (dict(free=""), "no free parameter"),
                          (dict(free="K", loss="l2"), "loss = 'l2'"),
                          (dict(free="K", f_scale=100.0), "give a loss"),
                          (dict(free="K", loss="huber", f_scale=-1.0), "must be a number > 0"),
                          (dict(free="K", bins=0), "bins = 0")):
        with pytest.raises(InputError, match=match):
            calibrate_traction(default_case(), rec, "uniform", **kwargs)
    case = default_case()
    no_c = dataclasses.replace(case, soil=dataclasses.replace(case.soil, c=None))
    with pytest.raises(InputError, match="soil.c has no starting value"):
        calibrate_traction(no_c, rec, "uniform", "c")
    with pytest.raises(InputError, match="unknown model"):
        calibrate_traction(default_case(), rec, "tank", "K")
