"""Comparisons and calibrations on garbled records (issue 17, fuzz findings).

Every force at 1e300 kN gave a table of inf and 300-digit numbers with exit 0; fifty
copies of one row gave a K with a standard error of 0.  Records that no vehicle can
have produced are refused in one line; repeated rows are no information.
"""

import warnings

import numpy as np
import pytest

import trackcalc
from trackcalc import InputError, PlausibilityWarning
from trackcalc.analysis import calibrate_traction, compare_traction
from trackcalc.analysis.compare import FORCE_WEIGHT_LIMIT, fit_metrics
from trackcalc.fitting import FitWarning
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.traction import TractionRecords, read_traction_records


def records(slip, pull, path="r.csv", weight=None):
    slip = np.asarray(slip, dtype=float)
    return TractionRecords(path, (), np.array(["run"] * slip.size), slip,
                           {"drawbar_pull": np.asarray(pull, dtype=float)},
                           {"drawbar_pull": False}, np.arange(2, slip.size + 2),
                           weight=None if weight is None else np.asarray(weight, dtype=float))


def test_forces_no_vehicle_measures_are_refused_in_one_line(module_case):
    w = module_case.vehicle.weight
    rec = records([0.1, 0.2, 0.3], [12e3, 1e303, 14e3], path="field.csv")
    with pytest.raises(InputError) as err:
        compare_traction(module_case, rec, ["uniform"])
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith("field.csv: line 3: drawbar_pull = 1e+300 kN is more than 1000 "
                          f"times the vehicle weight ({w / 1e3:g} kN)")
    with pytest.raises(InputError, match="line 3: drawbar_pull"):
        calibrate_traction(module_case, rec, "uniform", "K")


def test_the_limit_is_the_weight_of_each_point(module_case):
    # a run at its own weight is judged by that weight; up to the limit is accepted
    w = 100e3
    ok = records([0.1, 0.2], [0.5 * FORCE_WEIGHT_LIMIT * w, 1e3], weight=[w, w])
    compare_traction(module_case, ok, ["uniform"])
    bad = records([0.1, 0.2], [2 * FORCE_WEIGHT_LIMIT * w, 1e3], weight=[w, 2 * w])
    with pytest.raises(InputError, match=r"line 2: .* \(100 kN\)"):
        compare_traction(module_case, bad, ["uniform"])


def test_metrics_of_huge_values_do_not_overflow():
    # the sums of squares of forces near 1e200 N overflowed to inf (a RuntimeWarning, then
    # an RMSE of inf): they are taken of the values scaled by the largest
    y = np.array([1e200, 2e200, 3e200])
    m = fit_metrics(y, y * 1.1)  # any RuntimeWarning is an error here
    ref = fit_metrics(y / 1e200, y / 1e200 * 1.1)
    assert m["rmse_N"] == pytest.approx(ref["rmse_N"] * 1e200, rel=1e-12)
    assert m["r_squared"] == pytest.approx(ref["r_squared"], rel=1e-12)
    assert fit_metrics([1.0, 2.0], [1.0, 2.0])["rmse_N"] == 0.0  # exact: no residual


def test_one_row_fifty_times_claims_no_standard_error(tmp_path, module_case):
    path = tmp_path / "same.csv"
    path.write_text("slip_pct,drawbar_pull_kN\n" + "20,12.5\n" * 50, encoding="utf-8")
    rec = read_traction_records(path)
    with pytest.warns(FitWarning, match=r"50 points hold only 1 distinct point .* cannot "
                                        r"identify K; no standard errors"):
        cal = calibrate_traction(module_case, rec, "uniform", "K")
    assert np.isnan(cal.fit.standard_errors).all() and cal.fit.dof == 0
    assert np.isfinite(cal.fit.estimates).all()  # the estimate itself is reported


def test_distinct_slips_of_a_real_file_keep_their_standard_errors(module_case):
    rec = read_traction_records(sample_records("traction"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        cal = calibrate_traction(module_case, rec, "uniform", "K")
    assert np.isfinite(cal.fit.standard_errors).all() and cal.fit.dof == 240


def test_an_implausible_calibrated_value_is_warned_of(module_case):
    # the drawbar pull of the sample a thousand times smaller (kN values in an N column
    # would be the opposite): K goes far beyond real soils, and the calibration says so
    rec = read_traction_records(sample_records("traction"))
    case = trackcalc.default_case()
    small = TractionRecords(rec.path, (), rec.test, rec.slip,
                            {"drawbar_pull": rec.drawbar_pull / 1e3},
                            {"drawbar_pull": False}, rec.line)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cal = calibrate_traction(case, small, "uniform", "K")
    msgs = [str(w.message) for w in caught if w.category is PlausibilityWarning]
    assert len(msgs) == 1 and msgs[0].startswith("fitted [soil] K = "), msgs
    assert "far outside real soils (0.2-200 mm)" in msgs[0]
    assert msgs[0] in cal.fit.warnings  # and the fit's summary lists it


@pytest.mark.parametrize("confidence", [1.5, 0.0, 1.0, float("nan"), -0.5])
def test_a_confidence_outside_0_1_is_refused(module_case, confidence):
    # fit-traction --confidence 1.5 gave intervals of NaN and exit 0 (found by the fuzzer)
    rec = records([0.1, 0.2, 0.3], [12e3, 14e3, 15e3])
    with pytest.raises(InputError, match="confidence"):
        calibrate_traction(module_case, rec, "uniform", "K", confidence=confidence)
