"""Fitting soil parameters to bevameter records (trackcalc.fitting), and the soil sliders.

Noise-free records must give their parameters back to 1e-8; noisy ones
(seeded) must fall inside the reported 95 % intervals at the stated rate;
the two-plate closed form must agree with the joint fit; and the warnings
must fire where the data cannot support a result.  The slider explorer of
trackcalc.ui.soil_widgets, which draws these curves, is tested at the end.
"""

import inspect
import re
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from trackcalc import fitting
from trackcalc.core.errors import InputError
from trackcalc.equations.soil import (
    bekker_pressure,
    mohr_coulomb_shear_strength,
    rubber_friction_limit,
    shear_stress_development,
)
from trackcalc.fitting import (
    FitWarning,
    bekker_two_plate,
    coulomb_line,
    fit_bekker,
    fit_coulomb_line,
    fit_pressure_sinkage,
    fit_shear,
    fit_shear_curve,
    fit_shear_joint,
    fit_sinkage,
)
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.terrain import terrain_values

RTOL = 1e-8  # the issue's recovery tolerance for noise-free records
SINKAGES = np.linspace(0.004, 0.08, 20)
WIDTHS = np.array([0.05, 0.1, 0.15])
DISPLACEMENTS = np.linspace(0.0, 0.15, 31)
PRESSURES = np.array([10e3, 20e3, 30e3, 40e3])


def plates(k_c, k_phi, n, widths=WIDTHS, z=SINKAGES):
    """Noise-free plate records: labels, sinkage, pressure, width per point."""
    zz = np.tile(z, len(widths))
    b = np.repeat(widths, len(z))
    labels = np.repeat([f"P{i}" for i in range(len(widths))], len(z))
    return labels, zz, bekker_pressure(zz, k_c, k_phi, n, b), b


def shear_records(c, angle, K, surface="rubber", pressures=PRESSURES, j=DISPLACEMENTS):
    law = rubber_friction_limit if surface == "rubber" else mohr_coulomb_shear_strength
    p = np.repeat(pressures, len(j))
    jj = np.tile(j, len(pressures))
    labels = np.repeat([f"p{v / 1e3:g}" for v in pressures], len(j))
    return labels, p, jj, shear_stress_development(law(p, c, angle), jj, K)


def bekker_sets():
    """Every Bekker set of trackcalc/data/terrain_values.csv."""
    return [(t["id"], t["k_c"], t["k_phi"], t["n"]) for t in terrain_values()]


# ---------------------------------------------------------------------------
# noise-free records give their parameters back


@pytest.mark.parametrize("method", ["nls", "log"])
@pytest.mark.parametrize("k, n", [(1.6e6, 0.7), (5.0e4, 0.2), (2.5e5, 1.6), (8.0e5, 1.0)])
def test_plate_fit_recovers_noise_free_parameters(method, k, n):
    fit = fit_pressure_sinkage(SINKAGES, k * SINKAGES**n, method=method)
    np.testing.assert_allclose([fit["k"], fit["n"]], [k, n], rtol=RTOL)
    assert fit.r_squared == pytest.approx(1.0, abs=1e-12)
    assert fit.dof == SINKAGES.size - 2 and fit.soil == {}
    assert np.all(fit.standard_errors < 1e-6 * np.abs(fit.estimates))


def test_plate_fit_with_a_known_exponent():
    fit = fit_pressure_sinkage(SINKAGES, 1.6e6 * SINKAGES**0.7, n=0.7)
    assert fit.names == ("k",)
    assert fit["k"] == pytest.approx(1.6e6, rel=1e-13)  # linear: round-off only
    with pytest.raises(InputError, match="needs method = 'nls'"):
        fit_pressure_sinkage(SINKAGES, SINKAGES, method="log", n=0.7)


@pytest.mark.parametrize("soil_id, k_c, k_phi, n", bekker_sets(), ids=[s[0] for s in bekker_sets()])
def test_joint_fit_recovers_every_published_set(soil_id, k_c, k_phi, n):
    _, z, p, b = plates(k_c, k_phi, n)
    fit = fit_bekker(z, p, b)
    # k_c is the small difference between plates: recover it relative to k_phi * b
    assert fit["k_c"] == pytest.approx(k_c, rel=RTOL, abs=RTOL * k_phi * WIDTHS.min())
    assert fit["k_phi"] == pytest.approx(k_phi, rel=RTOL)
    assert fit["n"] == pytest.approx(n, rel=RTOL)
    assert fit.soil == fit.params
    assert fit.units == ("N/m^(n+1)", "N/m^(n+2)", "-")


def test_shear_curve_recovers_noise_free_parameters():
    for tau_max, K in [(14.19e3, 0.025), (500.0, 0.002), (60e3, 0.04)]:
        fit = fit_shear_curve(DISPLACEMENTS, shear_stress_development(tau_max, DISPLACEMENTS, K))
        np.testing.assert_allclose([fit["tau_max"], fit["K"]], [tau_max, K], rtol=RTOL)


@pytest.mark.parametrize("surface, c, angle", [("rubber", 2.69e3, 29.9), ("steel", 2.59e3, 31.1),
                                               ("steel", 68.95e3, 6.0)])
def test_line_joint_and_combined_shear_fits_recover_parameters(surface, c, angle):
    K = 0.02
    labels, p, j, tau = shear_records(c, angle, K, surface)
    names = fitting.SURFACES[surface]
    line = fit_coulomb_line(PRESSURES, coulomb_line(PRESSURES, c, angle), surface)
    joint = fit_shear_joint(p, j, tau, surface)
    np.testing.assert_allclose([line[names[0]], line[names[1]]], [c, angle], rtol=RTOL)
    np.testing.assert_allclose([joint[names[0]], joint[names[1]], joint["K"]], [c, angle, K],
                               rtol=RTOL)
    for method in ("peaks", "joint"):
        fits = fit_shear(labels, p, j, tau, surface, method)
        expected = dict(zip(names, (c, angle), strict=True))
        if surface == "rubber":
            expected["K"] = K  # the case's K is the rubber's (eq. 4.2)
        assert set(fits.soil) == set(expected)
        for key, value in expected.items():
            assert fits.soil[key] == pytest.approx(value, rel=RTOL)
        assert [r.normal_pressure for r in fits.records.values()] == PRESSURES.tolist()


def test_fit_sinkage_gives_per_plate_and_joint_fits():
    labels, z, p, b = plates(5.27e3, 1515.04e3, 0.7)
    fits = fit_sinkage(labels, z, p, b)
    assert list(fits.plates) == ["P0", "P1", "P2"]
    for pf, width in zip(fits.plates.values(), WIDTHS, strict=True):
        assert pf.width == width
        k = 5.27e3 / width + 1515.04e3
        assert pf.nls["k"] == pytest.approx(k, rel=RTOL)
        assert pf.log["k"] == pytest.approx(k, rel=RTOL)
    assert fits.soil == fits.joint.soil
    assert fits.two_plate is None  # three sizes: no closed form
    per_plate = fit_sinkage(labels, z, p, b, joint=False)
    assert per_plate.joint is None and per_plate.soil == {}


# ---------------------------------------------------------------------------
# the two-plate closed form


def test_two_plate_closed_form_is_exact_on_noise_free_plates():
    k_c, k_phi, n = 52.53e3, 1127.97e3, 0.9  # Wong's Michigan sandy loam, 11 %
    k1 = fit_pressure_sinkage(SINKAGES, bekker_pressure(SINKAGES, k_c, k_phi, n, 0.05))["k"]
    k2 = fit_pressure_sinkage(SINKAGES, bekker_pressure(SINKAGES, k_c, k_phi, n, 0.2))["k"]
    np.testing.assert_allclose(bekker_two_plate(0.05, k1, 0.2, k2), [k_c, k_phi], rtol=RTOL)


def test_two_plate_closed_form_agrees_with_the_joint_fit_on_noisy_plates():
    """On two plate sizes the joint fit is a reparametrisation of the fit of
    each plate's k at one common n, so the closed form of those k gives the
    joint k_c and k_phi: equal to the optimiser's tolerance."""
    rng = np.random.default_rng(11)
    labels, z, p, b = plates(5.27e3, 1515.04e3, 0.7, widths=np.array([0.05, 0.15]))
    p = p + rng.normal(0.0, 2e3, p.size)
    fits = fit_sinkage(labels, z, p, b)
    n = fits.joint["n"]
    ks = [fit_pressure_sinkage(z[b == w], p[b == w], n=n)["k"] for w in (0.05, 0.15)]
    k_c, k_phi = bekker_two_plate(0.05, ks[0], 0.15, ks[1])
    assert k_c == pytest.approx(fits.joint["k_c"], rel=1e-8)
    assert k_phi == pytest.approx(fits.joint["k_phi"], rel=1e-8)
    assert fits.two_plate["k_c"] == pytest.approx(k_c, rel=1e-12)
    assert fits.two_plate["n"] == n


def test_two_plate_formula_algebra_and_shapes():
    b1, b2 = 0.05, np.array([0.1, 0.2, 0.4])
    k_c, k_phi = bekker_two_plate(b1, 2e6, b2, 1.5e6)
    np.testing.assert_allclose(k_c / b1 + k_phi, 2e6, rtol=1e-14)
    np.testing.assert_allclose(k_c / b2 + k_phi, 1.5e6, rtol=1e-14)
    assert k_c.shape == (3,)
    # swapping the plates changes nothing
    np.testing.assert_allclose(bekker_two_plate(b2, 1.5e6, b1, 2e6), (k_c, k_phi), rtol=1e-14)
    with pytest.raises(InputError, match="must differ"):
        bekker_two_plate(0.1, 1e6, 0.1, 2e6)
    with pytest.raises(InputError, match="width_1"):
        bekker_two_plate(0.0, 1e6, 0.1, 2e6)


# ---------------------------------------------------------------------------
# noisy records: the 95 % intervals cover the truth at the stated rate

REPS = 200
# With 200 seeded repetitions the count inside a true 95 % interval is
# binomial(200, 0.95): 190 +- 3.1; the band [0.90, 0.99] is about 3 standard
# deviations either side.  The intervals of nonlinear fits are asymptotic, so
# this also checks that the linearisation holds at this noise.
RATE = (0.90, 0.99)


def _coverage(make_fit, truth, seed):
    rng = np.random.default_rng(seed)
    inside = np.zeros(len(truth))
    for _ in range(REPS):
        fit = make_fit(rng)
        lo, hi = fit.intervals.T
        inside += (lo <= truth) & (truth <= hi)
        assert fit.confidence == 0.95
    return inside / REPS


def test_coverage_of_the_plate_fits():
    k, n, sd = 1.6e6, 0.7, 3e3
    p0 = k * SINKAGES**n
    for method, seed in (("nls", 1), ("log", 2)):
        rate = _coverage(lambda rng, m=method: fit_pressure_sinkage(
            SINKAGES, p0 + rng.normal(0, sd, p0.size), method=m), np.array([k, n]), seed)
        assert np.all((RATE[0] <= rate) & (rate <= RATE[1])), (method, rate)


def test_coverage_of_the_joint_bekker_fit():
    truth = np.array([52.53e3, 1127.97e3, 0.9])
    _, z, p0, b = plates(*truth)
    rate = _coverage(lambda rng: fit_bekker(z, p0 + rng.normal(0, 3e3, p0.size), b), truth, 3)
    assert np.all((RATE[0] <= rate) & (rate <= RATE[1])), rate


def test_coverage_of_the_shear_curve_fit():
    truth = np.array([14e3, 0.025])
    t0 = shear_stress_development(truth[0], DISPLACEMENTS, truth[1])
    rate = _coverage(lambda rng: fit_shear_curve(DISPLACEMENTS, t0 + rng.normal(0, 300, t0.size)),
                     truth, 4)
    assert np.all((RATE[0] <= rate) & (rate <= RATE[1])), rate


def test_coverage_of_the_line_and_joint_shear_fits():
    truth = np.array([2.69e3, 29.9, 0.025])
    _, p, j, t0 = shear_records(*truth)
    rate = _coverage(lambda rng: fit_shear_joint(p, j, t0 + rng.normal(0, 300, t0.size)),
                     truth, 5)
    assert np.all((RATE[0] <= rate) & (rate <= RATE[1])), rate
    peaks = coulomb_line(PRESSURES, truth[0], truth[1])
    rate = _coverage(lambda rng: fit_coulomb_line(PRESSURES, peaks + rng.normal(0, 300, 4)),
                     truth[:2], 6)
    assert np.all((RATE[0] <= rate) & (rate <= RATE[1])), rate


# ---------------------------------------------------------------------------
# statistics against an independent implementation


def test_line_statistics_match_scipy_linregress():
    rng = np.random.default_rng(8)
    p = np.linspace(5e3, 60e3, 9)
    tau = 2e3 + 0.6 * p + rng.normal(0, 400, p.size)
    fit = fit_coulomb_line(p, tau, surface="steel")
    ref = stats.linregress(p, tau)
    assert fit["c"] == pytest.approx(ref.intercept, rel=1e-10)
    assert fit["phi"] == pytest.approx(np.degrees(np.arctan(ref.slope)), rel=1e-12)
    assert fit.standard_error("c") == pytest.approx(ref.intercept_stderr, rel=1e-9)
    # delta method: d(phi)/d(slope) = 1/(1 + slope^2) [rad]
    se_phi = np.degrees(ref.stderr / (1 + ref.slope**2))
    assert fit.standard_error("phi") == pytest.approx(se_phi, rel=1e-9)
    assert fit.r_squared == pytest.approx(ref.rvalue**2, rel=1e-12)
    t = stats.t.ppf(0.975, p.size - 2)
    assert fit.interval("c") == pytest.approx(
        (ref.intercept - t * ref.intercept_stderr, ref.intercept + t * ref.intercept_stderr),
        rel=1e-9)
    assert fit.rmse == pytest.approx(np.sqrt(np.mean(fit.residuals**2)), rel=1e-14)
    np.testing.assert_allclose(fit.residuals, tau - fit.fitted, rtol=0, atol=1e-9)


def test_mean_K_is_the_mean_with_its_standard_error():
    rng = np.random.default_rng(9)
    labels, p, j, tau = shear_records(2.69e3, 29.9, 0.025)
    fits = fit_shear(labels, p, j, tau + rng.normal(0, 200, tau.size))
    Ks = np.array([r.fit["K"] for r in fits.records.values()])
    assert fits.K["K"] == pytest.approx(Ks.mean(), rel=1e-14)
    assert fits.K.standard_error("K") == pytest.approx(Ks.std(ddof=1) / 2.0, rel=1e-12)
    assert np.isnan(fits.K.r_squared)
    assert fits.soil["K"] == fits.K["K"]
    assert fits.soil["c_a"] == fits.line["c_a"]
    joint = fit_shear(labels, p, j, tau, method="joint")
    assert joint.soil == joint.joint.soil


def test_wong_log_fit_is_close_to_the_nonlinear_fit():
    """Weights p^2 make the log residuals first-order equal to the pressure
    residuals: at 1 % noise the two fits agree well inside their errors."""
    rng = np.random.default_rng(10)
    p = 1.6e6 * SINKAGES**0.7 * (1 + 0.01 * rng.normal(size=SINKAGES.size))
    nls, log = fit_pressure_sinkage(SINKAGES, p), fit_pressure_sinkage(SINKAGES, p, "log")
    assert abs(nls["n"] - log["n"]) < 0.2 * nls.standard_error("n")
    assert abs(nls["k"] - log["k"]) < 0.2 * nls.standard_error("k")
    lo, hi = log.interval("k")  # exp(ln k +- t se): around, not centred on, k
    assert lo < log["k"] < hi and not np.isclose(log["k"] - lo, hi - log["k"])


# ---------------------------------------------------------------------------
# warnings where the data cannot support the result


def test_negative_k_c_is_reported_not_clipped():
    _, z, p, b = plates(-2e3, 1.0e6, 0.8)
    with pytest.warns(FitWarning, match=r"k_c = -2000 N/m\^\(n\+1\) is negative"):
        fit = fit_bekker(z, p, b)
    assert fit["k_c"] == pytest.approx(-2e3, rel=RTOL)
    assert any("negative" in w for w in fit.warnings)


@pytest.mark.parametrize("n", [0.05, 2.0])
def test_exponent_outside_the_range_of_soils_warns(n):
    with pytest.warns(FitWarning, match=rf"n = {n:g} is outside the range seen in soils, "
                                         r"0.11 to 1.6"):
        fit_pressure_sinkage(SINKAGES, 1e6 * SINKAGES**n)
    _, z, p, b = plates(1e3, 1e6, n)
    with pytest.warns(FitWarning, match="outside the range seen in soils"):
        fit_bekker(z, p, b)


def test_too_few_points_warn_or_raise():
    z = np.array([0.01, 0.02])
    with pytest.warns(FitWarning, match="too few points"):
        fit = fit_pressure_sinkage(z, 1e6 * z**0.7, label="plate X")
    assert np.all(np.isnan(fit.standard_errors)) and fit.dof == 0
    assert np.all(np.isnan(fit.intervals))
    assert fit["n"] == pytest.approx(0.7, rel=RTOL)  # still the curve through the points
    with pytest.raises(InputError, match="two or more"):
        fit_pressure_sinkage([0.01], [1e4])
    with pytest.warns(FitWarning, match="no degree of freedom"):
        fit_coulomb_line([10e3, 20e3], [8e3, 14e3])
    with pytest.raises(InputError, match="two or more different normal pressures"):
        fit_coulomb_line([10e3, 10e3], [8e3, 9e3])


def test_K_poorly_determined_warns():
    j = np.linspace(0, 0.02, 9)  # the record ends before 3 K
    with pytest.warns(FitWarning, match="K = 25 mm is poorly determined: the record ends"):
        fit_shear_curve(j, shear_stress_development(14e3, j, 0.025))
    rng = np.random.default_rng(3)
    j = np.linspace(0, 0.15, 6)  # few points, heavy noise
    tau = shear_stress_development(14e3, j, 0.03) + rng.normal(0, 1.5e3, j.size)
    with pytest.warns(FitWarning, match=r"poorly determined: standard error 49 %"):
        fit_shear_curve(j, tau)
    j = np.array([0.0, 0.05, 0.1, 0.15])  # the stress has risen before the first point
    with pytest.warns(FitWarning, match="the first displacement, j = 50 mm, is beyond 3 K"):
        fit_shear_curve(j, shear_stress_development(14e3, j, 0.003))
    with pytest.warns(FitWarning) as caught:
        fit_shear_curve([0.0, 0.01], [0.0, 10.0])  # two points: no degree of freedom
    messages = [str(w.message) for w in caught]
    assert any("too few points" in m for m in messages)
    assert any("poorly determined: the data give it no standard error" in m for m in messages)


def test_negative_intercept_and_angle_are_reported():
    p = np.array([10e3, 20e3, 30e3])
    with pytest.warns(FitWarning, match="c_a = -500 Pa is negative"):
        fit = fit_coulomb_line(p, -500.0 + 0.5 * p)
    assert fit["c_a"] == pytest.approx(-500.0, rel=1e-9)
    with pytest.warns(FitWarning, match=r"phi = -5.711 deg is outside \[0, 90\)"):
        fit_coulomb_line(p, 20e3 - 0.1 * p, surface="steel")


def test_clean_fits_issue_no_warning():
    labels, z, p, b = plates(5.27e3, 1515.04e3, 0.7)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fits = fit_sinkage(labels, z, p, b)
        fit_shear(*shear_records(2.69e3, 29.9, 0.025))
    assert fits.joint.warnings == ()


# ---------------------------------------------------------------------------
# bad arguments


@pytest.mark.parametrize("call, match", [
    (lambda: fit_pressure_sinkage([0.0, 0.01], [1.0, 2.0]), r"sinkage = 0 m .* \(0, inf\) m"),
    (lambda: fit_pressure_sinkage([0.01, 0.02], [1.0, -2.0], "log"), "pressure = -2 Pa"),
    (lambda: fit_pressure_sinkage([0.01, 0.02], [1.0]), "same length"),
    (lambda: fit_pressure_sinkage([0.01, 0.01], [1.0, 2.0]), "same sinkage"),
    (lambda: fit_pressure_sinkage([0.01, 0.02], [1.0, 2.0], "ols"), "method = 'ols'"),
    (lambda: fit_bekker(SINKAGES, SINKAGES, 0.1), r"only one plate size \(b = 0.1 m\)"),
    (lambda: fit_bekker(SINKAGES, SINKAGES, -0.1), "width = -0.1 m"),
    (lambda: fit_shear_curve([0.0, -0.01], [0.0, 1.0]), "displacement = -0.01 m"),
    (lambda: fit_shear_curve([0.01], [1.0]), "two or more different displacements"),
    (lambda: fit_coulomb_line([1.0, 2.0], [1.0, 2.0], "wood"), "surface = 'wood'"),
    (lambda: fit_shear(["a"], [1.0], [0.0], [0.0], method="mean"), "method = 'mean'"),
    (lambda: fit_shear(["a", "a"], [1.0, 2.0], [0.0, 0.1], [0.0, 1.0]),
     "record 'a' has 2 different normal pressures"),
    (lambda: fit_pressure_sinkage(SINKAGES, SINKAGES, confidence=1.0), "confidence = 1"),
    (lambda: fit_sinkage(["a", "a"], [0.01, 0.02], [1.0, 2.0], [0.1, 0.2]),
     "plate 'a' has points of 2 different widths"),
])
def test_bad_arguments_raise_input_error(call, match):
    with pytest.raises(InputError, match=match):
        call()


# ---------------------------------------------------------------------------
# the result object


def test_fit_result_access_predict_and_band():
    rng = np.random.default_rng(13)
    labels, z, p, b = plates(5.27e3, 1515.04e3, 0.7)
    fit = fit_bekker(z, p + rng.normal(0, 2e3, p.size), b)
    assert fit["n"] == fit.params["n"] == fit.estimates[2]
    with pytest.raises(KeyError, match="'c_a' is not a parameter of this fit"):
        fit["c_a"]
    zz = np.linspace(0.01, 0.08, 5)
    # predict calls bekker_pressure with the estimates on the same arrays: exact
    np.testing.assert_array_equal(
        fit.predict(zz, 0.1), bekker_pressure(zz, fit["k_c"], fit["k_phi"], fit["n"], 0.1))
    lo, hi = fit.band(zz, 0.1)
    assert np.all(lo < fit.predict(zz, 0.1)) and np.all(fit.predict(zz, 0.1) < hi)
    # the band narrows with more confidence in the estimates: it is t * sqrt(g C g)
    g = fitting.sinkage._bekker_gradient(fit.estimates, zz, 0.1)
    half = stats.t.ppf(0.975, fit.dof) * np.sqrt(np.einsum("ki,ij,kj->k", g, fit.covariance, g))
    np.testing.assert_allclose(hi - lo, 2 * half, rtol=1e-12)
    text = fit.summary()
    for word in ("k_c", "k_phi", "kN/m^(n+1)", "95 % interval", "R² =", "57 degrees of freedom"):
        assert word in text, word
    rows = fit.rows()
    assert rows[0][0] == "k_c" and rows[0][1] == pytest.approx(fit["k_c"] / 1e3)
    curve = fit_shear_curve(DISPLACEMENTS, shear_stress_development(1e4, DISPLACEMENTS, 0.02))
    assert curve.rows()[1][-1] == "mm"
    with pytest.raises(TypeError, match="no curve"):
        fit_shear(*shear_records(2.69e3, 29.9, 0.025)).K.predict()


def test_shapes_and_scalars():
    fit = fit_pressure_sinkage(SINKAGES.reshape(4, 5), (1e6 * SINKAGES**0.7).reshape(4, 5))
    assert fit.observed.shape == (20,)
    assert np.ndim(fit.predict(0.05)) == 0
    assert fit.predict(np.ones((2, 3)) * 0.05).shape == (2, 3)
    assert fit.band(np.ones((2, 3)) * 0.05)[0].shape == (2, 3)
    assert np.ndim(coulomb_line(1e4, 1e3, 30.0)) == 0
    assert coulomb_line([1e4, 2e4], [1e3], 30.0).shape == (2,)


@settings(max_examples=50, deadline=None)
@given(p=st.floats(0, 1e6), c=st.floats(0, 1e5), angle=st.floats(0, 89.9))
def test_coulomb_line_is_the_soil_laws_in_their_range(p, c, angle):
    # the fits evaluate the line themselves only so that they can report a
    # negative intercept; inside the physical range it is the soil.py law: the same
    # c + p tan(phi) written twice, so equal to round-off (0 stays an exact 0)
    line = coulomb_line(p, c, angle)
    assert line == pytest.approx(float(mohr_coulomb_shear_strength(p, c, angle)), rel=1e-12)
    assert line == pytest.approx(float(rubber_friction_limit(p, c, angle)), rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(k=st.floats(1e4, 1e7), n=st.floats(0.2, 1.5), scale=st.floats(0.5, 2.0))
def test_plate_fit_is_equivariant_in_the_pressure_unit(k, n, scale):
    """Scaling every pressure scales k and leaves n: the fit has no hidden unit."""
    p = k * SINKAGES**n
    a, b = fit_pressure_sinkage(SINKAGES, p), fit_pressure_sinkage(SINKAGES, scale * p)
    assert b["k"] == pytest.approx(scale * a["k"], rel=1e-8)
    assert b["n"] == pytest.approx(a["n"], rel=1e-8)


# ---------------------------------------------------------------------------
# documentation (the layering, no matplotlib or ipywidgets in fitting and the
# record readers, is checked by tests/cli/test_cli_fit.py in the subprocess it runs)


PUBLIC = [fitting.fit_pressure_sinkage, fitting.fit_bekker, fitting.bekker_two_plate,
          fitting.fit_sinkage, fitting.fit_shear_curve, fitting.fit_coulomb_line,
          fitting.fit_shear_joint, fitting.fit_shear, fitting.coulomb_line]


@pytest.mark.parametrize("func", PUBLIC, ids=[f.__name__ for f in PUBLIC])
def test_every_parameter_has_a_unit_in_brackets(func):
    doc = inspect.getdoc(func)
    section = doc.split("Parameters\n----------\n")[1].split("\n\n")[0]
    entries = re.split(r"\n(?=\S)", section)
    documented = set()
    for entry in entries:
        names = [n.strip() for n in entry.split(":")[0].split(",")]
        documented.update(names)
        assert re.search(r"\[[^\]]*\]\s*$", entry), (func.__name__, entry)
    assert set(inspect.signature(func).parameters) <= documented
    for word in ("Returns", "Notes", "Examples"):
        assert word in doc, (func.__name__, word)
    assert re.search(r"eqs?\. \d\.\d|Wong", doc), func.__name__


# ---------------------------------------------------------------------------
# the slider explorer (trackcalc.ui.soil_widgets, user layer)


@pytest.fixture
def explorer_soil():
    return {"k_c": 5.27e3, "k_phi": 1515.04e3, "n": 0.7, "c_a": 2.69e3, "delta": 29.9,
            "K": 0.025}


def test_explorer_sliders_move_the_curves(explorer_soil):
    pytest.importorskip("ipywidgets")
    from trackcalc.ui.soil_widgets import SoilCurveExplorer

    ex = SoilCurveExplorer(explorer_soil)
    try:
        assert ex.values == explorer_soil
        ex.sliders["n"].value = 0.9
        ex.sliders["delta"].value = 35.0
        assert ex.values["n"] == 0.9 and ex.values["k_phi"] == 1515.04e3
        for b, line in ex.sinkage_lines.items():
            np.testing.assert_allclose(line.get_ydata(),
                                       bekker_pressure(ex.z, 5.27e3, 1515.04e3, 0.9, b) / 1e3)
        for p, line in ex.shear_lines.items():
            expected = shear_stress_development(rubber_friction_limit(p, 2.69e3, 35.0), ex.j,
                                                0.025)
            np.testing.assert_allclose(line.get_ydata(), expected / 1e3)
        ex.reset()
        assert ex.values == explorer_soil
    finally:
        ex.close()


def test_explorer_keeps_the_last_valid_curves_on_a_bad_setting(explorer_soil):
    pytest.importorskip("ipywidgets")
    from trackcalc.ui.soil_widgets import SoilCurveExplorer

    ex = SoilCurveExplorer(explorer_soil)
    try:
        ex.sliders["k_phi"].value = 0.0  # k = k_c/b alone: still valid
        assert ex.values["k_phi"] == 0.0
        before = {b: line.get_ydata().copy() for b, line in ex.sinkage_lines.items()}
        ex.sliders["k_c"].value = 0.0  # k_c/b + k_phi = 0: Bekker's law rejects it
        assert "Not updated" in ex.status.value and "must be &gt; 0" in ex.status.value
        for b, line in ex.sinkage_lines.items():  # not redrawn: the very same numbers
            np.testing.assert_array_equal(line.get_ydata(), before[b])
        assert ex.values["k_c"] == 5.27e3
    finally:
        ex.close()


def test_explorer_with_records_and_steel():
    pytest.importorskip("ipywidgets")
    from trackcalc.ui.soil_widgets import SoilCurveExplorer

    sink = read_sinkage_csv(sample_records("sinkage"))
    steel = read_shear_csv(sample_records("shear-steel"))
    fit_s, fit_t = sink.fit(), steel.fit(surface="steel")
    soil = {**fit_s.soil, **fit_t.soil, "K": fit_t.K["K"]}
    ex = SoilCurveExplorer(soil, sinkage=sink, shear=steel, surface="steel")
    try:
        assert set(ex.sinkage_lines) == {0.05, 0.1, 0.15}
        assert set(ex.shear_lines) == set(PRESSURES.tolist())
        rmse_s, rmse_t = ex.rmse()
        # at the fitted values the curves are as close as the fits say
        assert rmse_s == pytest.approx(fit_s.joint.rmse, rel=1e-9)
        assert rmse_t < 1.1 * fit_t.joint.rmse
        assert "RMSE of the curves" in ex.status.value
        ex.sliders["phi"].value = 20.0
        assert ex.rmse()[1] > 3 * rmse_t
    finally:
        ex.close()
    with pytest.raises(InputError, match="soil needs c, phi"):
        SoilCurveExplorer({"k_c": 1.0, "k_phi": 1.0, "n": 1.0, "K": 1.0}, surface="steel")
