"""Tests of trackcalc.analysis.compare with a model that cannot be solved (issue 17).

The records are the shipped synthetic sample (data/sample_traction.csv: 1 to
40 % slip at 24 and 30 kN).  With the load 0.7 m ahead of the middle of the
contact and a 1 m hitch, the trapezoidal model has no weight-transfer
equilibrium at 1 to 7 % slip (the centre of pressure would leave the front
of the contact) at either weight; the uniform model, which has no weight
transfer, solves everywhere.  The uniform model's numbers in the comparison
are those of a comparison of it alone: the same calls on the same points, so
equal bit for bit.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from trackcalc import SolverError
from trackcalc.analysis import calibrate_traction, compare_traction
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.traction import read_traction_records


@pytest.fixture(scope="module")
def records():
    return read_traction_records(sample_records("traction"))


@pytest.fixture(scope="module")
def ahead(module_case):
    return module_case.replace(vehicle__cg_ahead=0.7, vehicle__drawbar_height=1.0)


def test_a_model_that_fails_at_measured_slips_is_left_out_and_said_why(ahead, records):
    cmp = compare_traction(ahead, records, ["uniform", "trapezoidal"])
    assert cmp.models == ("uniform",)
    (failure,) = cmp.failures
    assert failure.model == "trapezoidal"
    assert failure.failed_slips == pytest.approx([0.01 * k for k in range(1, 8)], rel=1e-12)
    assert failure.describe().startswith("trapezoidal model: no result at 7 of 40 slips "
                                         "(1–7 %): no weight-transfer equilibrium at slip = "
                                         "0.01")
    assert cmp.evaluation["trapezoidal"].startswith("not compared: trapezoidal model: no result")
    assert "trapezoidal: not compared" in cmp.summary()
    assert set(cmp.metrics["model"]) == {"uniform"}
    assert "trapezoidal_N" not in cmp.points and set(cmp.curves["model"]) == {"uniform"}
    alone = compare_traction(ahead, records, ["uniform"])
    pd.testing.assert_frame_equal(cmp.metrics, alone.metrics, check_exact=True)
    pd.testing.assert_frame_equal(cmp.points, alone.points, check_exact=True)


def test_no_model_to_compare_is_an_error_with_each_reason(ahead, records):
    with pytest.raises(SolverError, match=r"^trapezoidal model: no result at 7 of 40 slips "
                       r"\(1–7 %\): no weight-transfer equilibrium"):
        compare_traction(ahead, records, ["trapezoidal"])


def test_calibrating_a_model_that_fails_says_where_and_why(ahead, records):
    with pytest.raises(Exception, match=r"the trapezoidal model cannot be solved for the "
                       r"starting case: trapezoidal model: no result at 7 of 40 slips") as info:
        calibrate_traction(ahead, records, "trapezoidal", "K")
    assert "\n" not in str(info.value)


def test_a_curve_point_a_model_cannot_solve_is_left_out_of_the_curve(module_case, records):
    # the curves start at slip 0, below the records (1 % and up): with the load 0.57 m ahead
    # the trapezoidal model fails below 1 % slip at the records' 30 kN, so it is compared,
    # its 30 kN curve starting where it solves
    case = module_case.replace(vehicle__cg_ahead=0.57)
    cmp = compare_traction(case, records, ["trapezoidal"])
    assert cmp.models == ("trapezoidal",) and cmp.failures == ()
    at = {w: c for w, c in cmp.curves.groupby("weight_N")}
    assert at[24e3]["slip"].min() == 0.0 and len(at[24e3]) == 121
    assert at[30e3]["slip"].min() == pytest.approx(0.0105, rel=1e-12)  # 0.35 % steps
    assert len(at[30e3]) == 118  # 0, 0.35 and 0.7 % have no point
    assert np.isfinite(cmp.curves["drawbar_pull_N"]).all()
