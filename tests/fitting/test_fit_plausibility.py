"""Fits that look good and are wrong: implausible fitted values, repeated rows (issue 17).

A fit with R² 0.99 can still be nonsense: plate pressures in kPa under a
``pressure_Pa`` header give a k_phi a thousand times too small, displacements in mm
under ``displacement_m`` a K of metres.  The fits warn of a fitted value outside the
registry's typical span (a PlausibilityWarning, as case files get), and a fit whose
points are one row repeated claims no standard error.
"""

import warnings

import numpy as np
import pytest

from trackcalc import PlausibilityWarning
from trackcalc.core.parameters import parameter
from trackcalc.fitting import FitWarning, fit_shear, fit_sinkage, fit_statistics
from trackcalc.fitting.statistics import warn_implausible
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv


def plausibility_messages(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [str(w.message) for w in caught if w.category is PlausibilityWarning]


def test_sample_fits_are_plausible():
    # the shipped records are real-looking soils: no plausibility warning (pytest makes any
    # warning an error, so this also holds under the project's filterwarnings = error)
    sink = read_sinkage_csv(sample_records("sinkage")).fit()
    shear = read_shear_csv(sample_records("shear-rubber")).fit()
    for key, value in {**sink.soil, **shear.soil}.items():
        p = parameter("soil", key)
        assert p.typical is None or p.typical[0] <= value <= p.typical[1], key


def test_pressures_a_thousand_times_too_small_warn_of_k_phi():
    rec = read_sinkage_csv(sample_records("sinkage"))
    fit, msgs = plausibility_messages(
        lambda: fit_sinkage(rec.plate, rec.sinkage, rec.pressure / 1e3, rec.width))
    assert fit.joint.r_squared > 0.99  # the fit itself looks fine
    assert len(msgs) == 1, msgs
    assert msgs[0].startswith("fitted [soil] k_phi = ") and "far outside real soils" in msgs[0]
    assert "10-100000 kN/m^(n+2)" in msgs[0]  # the registry's span, in display units


def test_displacements_a_thousand_times_too_large_warn_of_K():
    rec = read_shear_csv(sample_records("shear-rubber"))
    fit, msgs = plausibility_messages(
        lambda: fit_shear(rec.record, rec.normal_pressure, rec.displacement * 1e3,
                          rec.shear_stress))
    assert fit.soil["K"] == pytest.approx(25.0, rel=0.05)  # metres: the data's own K x 1000
    assert len(msgs) == 1 and msgs[0].startswith("fitted [soil] K = "), msgs
    assert "(0.2-200 mm)" in msgs[0]


def test_a_hint_names_what_would_make_the_value_real():
    rec = read_shear_csv(sample_records("shear-rubber"))
    _, msgs = plausibility_messages(
        lambda: fit_shear(rec.record, rec.normal_pressure, rec.displacement * 1e3,
                          rec.shear_stress, hint=lambda key, v: f"{key} hint {v:.3g}"))
    assert msgs[0].endswith("; K hint 25")


def test_values_outside_the_valid_range_are_left_to_the_fits_own_warning():
    # a negative delta is a FitWarning of the line ("outside [0, 90) deg"), not also a
    # plausibility warning; a value without a typical span (k_c) is never judged
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert warn_implausible({"delta": -25.98, "k_c": -1e9, "K": 0.025}) == []
    assert caught == []
    with pytest.warns(PlausibilityWarning, match=r"fitted \[soil\] c_a = 1e\+07 Pa is far"):
        msgs = warn_implausible({"soil.c_a": 1e7, "track.internal_loss": 0.5})
    assert len(msgs) == 1  # internal_loss has no typical span


def test_repeated_rows_claim_no_standard_error():
    # fifty copies of one point and one parameter: the fit passes through it whatever the
    # value; the residuals are 0, and s^2 (J^T J)^-1 would give a standard error of 0
    x = np.array([2.0])
    observed = np.full(50, 6.0)
    jac = np.full((50, 1), 3.0)
    with pytest.warns(FitWarning, match=r"only 1 distinct point .* cannot identify a"):
        fit = fit_statistics("y = a x", ("a",), ("-",), x, jac, observed, observed, 0.95,
                             "", [], "-", distinct=1)
    assert np.isnan(fit.standard_errors).all() and np.isnan(fit.intervals).all()
    assert fit.dof == 0
    # the same points counted as distinct (as before issue 17) claimed 0
    fit = fit_statistics("y = a x", ("a",), ("-",), x, jac, observed, observed, 0.95, "", [],
                         "-")
    assert fit.standard_errors[0] == 0.0  # exact: s = sqrt(0 / 49) = 0


def test_replicates_at_enough_distinct_points_keep_their_standard_errors():
    # two distinct points for one parameter, each repeated: the scatter of the repeats is
    # the fit's scatter, as before
    x = np.array([1.0])
    xs = np.repeat([1.0, 2.0], 5)
    observed = xs + np.tile([-0.1, 0.0, 0.1, 0.05, -0.05], 2)
    fit = fit_statistics("y = a x", ("a",), ("-",), x, xs[:, None], observed, xs, 0.95, "",
                         [], "-", distinct=2)
    assert np.isfinite(fit.standard_errors).all() and fit.dof == 9
