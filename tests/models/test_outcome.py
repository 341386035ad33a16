"""Tests of trackcalc.models.outcome: a failing model stops nothing, what the sweep warns of.

Cases (issue 17):

- ``heavy_tractor``: 25 t on Hanamoto's sandy loam at 32 % water content
  (Wong's Table 2.3: n = 0.5, k_c = 0.77 kN/m^(n+1), k_phi = 51.91
  kN/m^(n+2)) on 0.9 m x 3 m tracks with 0.8 m wheels 3.2 m apart: the
  trapezoidal model has no weight-transfer equilibrium at any slip, the
  other three solve;
- the default case with the load 0.7 m ahead of the middle of the contact
  and a 1 m hitch: the trapezoidal model fails at 0 to 5 % slip and solves
  from 10 % on;
- ``deep_snow``: 25 t on Wong's U.S. snow (n = 1.6, k_c = 4.37, k_phi =
  196.72 kN) on 0.8 m x 3 m tracks, 0.7 m wheels 3 m apart: the flexible
  track's wheels sink 0.44/0.61 m and it reports its full thrust at zero
  slip.

Where the outcome's rows are compared with :func:`trackcalc.sweep`'s, both
come from the same calls of the same model on the same slips, so they are
equal bit for bit (``assert_frame_equal`` with ``check_exact``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc import InputError, SolverError, TrackcalcError, sweep
from trackcalc.iotools.load import load_case
from trackcalc.iotools.terrain import list_soils
from trackcalc.models import (
    RESULT_COLUMNS,
    ModelFailure,
    performance_summary,
    performance_text,
    sweep_models,
)
from trackcalc.models.outcome import (
    ZERO_SLIP_THRUST_FRACTION,
    model_rows,
    slip_ranges_text,
    zero_slip_thrust_warning,
)

MODELS = ["uniform", "trapezoidal", "rigid", "flexible"]
G = 9.80665  # standard gravity: 25 t is 245.166 kN


@pytest.fixture(scope="module")
def heavy_tractor(module_case):
    return module_case.replace(
        soil__n=0.5, soil__k_c=770.0, soil__k_phi=51910.0, vehicle__weight=25e3 * G,
        track__width=0.9, track__contact_length=3.0, track__wheel_radius=0.8,
        track__wheel_spacing=3.2)


@pytest.fixture(scope="module")
def deep_snow(module_case):
    return module_case.replace(
        soil__n=1.6, soil__k_c=4370.0, soil__k_phi=196720.0, vehicle__weight=25e3 * G,
        track__width=0.8, track__contact_length=3.0, track__wheel_radius=0.7,
        track__wheel_spacing=3.0, track__pretension=20e3)


# ------------------------------------------------------------------ failing models

def test_one_failing_model_stops_nothing(heavy_tractor):
    with pytest.raises(SolverError, match="no weight-transfer equilibrium at slip = 0"):
        sweep(heavy_tractor, MODELS)  # the API call raises as before
    out = sweep_models(heavy_tractor, MODELS)
    assert out.solved_models == ("uniform", "rigid", "flexible")
    assert out.failed_models == ("trapezoidal",) and not out.complete
    failure = out.failure("trapezoidal")
    assert failure.everywhere and failure.solves_from is None
    assert failure.failed_slips == tuple(heavy_tractor.run.slip.tolist())
    assert "no weight-transfer equilibrium at slip = 0: the centre of pressure would leave " \
           "the contact" in failure.reason
    assert failure.describe().startswith("trapezoidal model: no result at any of the 25 slips: "
                                         "no weight-transfer equilibrium at slip = 0")
    for model in out.solved_models:  # the same rows as the sweep of that model alone
        alone = sweep(heavy_tractor, model)
        rows = out.frame[out.frame["model"] == model].reset_index(drop=True)[alone.columns]
        pd.testing.assert_frame_equal(rows, alone, check_exact=True)
    assert list(pd.unique(out.frame["model"])) == ["uniform", "rigid", "flexible"]


def test_a_model_that_fails_at_low_slips_keeps_the_rows_it_solves(module_case):
    case = module_case.replace(vehicle__cg_ahead=0.7, vehicle__drawbar_height=1.0)
    slips = np.array([0.0, 0.025, 0.05, 0.1, 0.2, 0.4])
    out = sweep_models(case, ["uniform", "trapezoidal"], slips)
    failure = out.failure("trapezoidal")
    assert failure.failed_slips == (0.0, 0.025, 0.05)
    assert failure.solves_from == 0.1 and not failure.everywhere
    assert failure.describe().startswith("trapezoidal model: no result at 3 of 6 slips "
                                         "(0–5 %), solves from 10 % on: ")
    alone = sweep(case, "trapezoidal", slips[3:])
    rows = out.frame[out.frame["model"] == "trapezoidal"].reset_index(drop=True)[alone.columns]
    pd.testing.assert_frame_equal(rows, alone, check_exact=True)
    assert out.solved_models == ("uniform", "trapezoidal")
    assert len(out.frame) == 6 + 3


def test_a_wheeled_model_that_fails_at_high_slips(module_case):
    # Hanamoto's 32 % sandy loam under the default vehicle: the flexible track finds no
    # equilibrium beyond 7.5 % slip; its rows below stay, as the sweep of those slips gives
    case = module_case.replace(soil__n=0.5, soil__k_c=770.0, soil__k_phi=51910.0)
    rows, failure = model_rows(case, "flexible", case.run.slip)
    assert failure is not None and failure.solves_from is None
    assert min(failure.failed_slips) > max(rows["slip"])
    assert len(rows) + len(failure.failed_slips) == 25 and len(rows) >= 3
    pd.testing.assert_frame_equal(rows, sweep(case, "flexible", rows["slip"].to_numpy()),
                                  check_exact=True)


def test_a_failure_of_no_slip_in_particular_fails_every_slip(module_case):
    case = module_case.replace(track__wheel_spacing=1e308)
    out = sweep_models(case, ["rigid", "flexible"], [0.0, 0.2])
    assert out.solved_models == ("rigid",)
    assert out.failure("flexible").everywhere
    assert "not a finite number" in out.failure("flexible").reason


def test_what_no_model_can_take_is_an_error_of_the_case(module_case):
    with pytest.raises(InputError, match="the soil is too soft for the load"):
        sweep_models(module_case.replace(soil__k_c=5.27, soil__k_phi=1515.04))
    with pytest.raises(InputError, match="unknown model 'wheel'"):
        sweep_models(module_case, ["uniform", "wheel"])
    with pytest.raises(InputError, match="slip"):
        sweep_models(module_case, "uniform", [0.2, 1.5])


def test_the_default_case_is_complete_and_equal_to_the_sweep(module_case):
    out = sweep_models(module_case)
    assert out.complete and out.warnings == () and out.failures == ()
    pd.testing.assert_frame_equal(out.frame, sweep(module_case, MODELS), check_exact=True)


def test_slip_ranges_text():
    grid = [0.0, 0.025, 0.05, 0.075, 0.1, 0.4, 0.6]
    assert slip_ranges_text([0.0, 0.025, 0.05, 0.6], grid) == "0–5 %, 60 %"
    assert slip_ranges_text([0.4], grid) == "40 %"
    assert slip_ranges_text(grid[::2], grid, most=2) == "0 %, 5 %, and 2 more stretches"


def test_model_failure_text_of_a_failure_everywhere():
    f = ModelFailure("rigid", "rigid track (equilibrium sinkage): no equilibrium found at "
                     "slip = 0", (0.0, 0.5), None, 2, (0.0, 0.5))
    assert f.describe() == ("rigid model: no result at any of the 2 slips: rigid track "
                            "(equilibrium sinkage): no equilibrium found at slip = 0")


# ------------------------------------------------------------------ zero-slip thrust (D27, D34)

def test_a_deep_flexible_track_with_its_thrust_at_zero_slip_is_warned_of(deep_snow):
    out = sweep_models(deep_snow, MODELS)
    assert out.complete
    notes = [str(w) for w in out.warnings]
    assert len(notes) == 1 and notes[0].startswith("flexible model: at zero slip the soil "
                                                   "thrust is ")
    rows = out.frame[out.frame["model"] == "flexible"]
    share = float(rows["soil_thrust_N"].iloc[0] / rows["soil_thrust_N"].max())
    assert share > 0.95  # the case: 107 kN of drawbar pull at 0 % slip, a flat curve
    assert f"{100 * share:.0f} % of its largest" in notes[0]
    assert f"the drawbar pull {rows['drawbar_pull_N'].iloc[0] / 1e3:.4g} kN" in notes[0]
    for words in ("sunk 444/614 mm", "D27", "25 % (D34)"):
        assert words in notes[0], words
    # a sweep that does not hold slip 0 is warned of too: slip 0 is solved for it
    later = sweep_models(deep_snow, "flexible", [0.05, 0.2, 0.6])
    assert [str(w)[:40] for w in later.warnings] == [notes[0][:40]]


def test_the_default_flexible_track_is_below_the_warning(module_case):
    rows = sweep(module_case, "flexible")
    share = float(rows["soil_thrust_N"].iloc[0] / rows["soil_thrust_N"].max())
    assert 0.10 < share < ZERO_SLIP_THRUST_FRACTION  # 12 %: docs/model.md D34 quotes it
    assert zero_slip_thrust_warning(module_case, "flexible", rows) is None


def test_the_flat_models_have_no_thrust_at_zero_slip(deep_snow):
    rows = sweep(deep_snow, "uniform", [0.0, 0.2])
    assert rows["tractive_effort_N"].iloc[0] == 0.0  # 1 - exp(-0) is exactly 0
    assert zero_slip_thrust_warning(deep_snow, "uniform", rows) is None


# ------------------------------------------------------------------ the 23 named soils

@pytest.mark.parametrize("soil", list_soils())
def test_every_named_soil_with_the_default_vehicle_solves_or_says_why(case_file, soil):
    path = case_file(remove=["n =", "k_c =", "k_phi =", "c =", "phi ="],
                     replacements=[("[soil]", f'[soil]\nfrom_soil = "{soil}"')])
    case = load_case(path)
    try:
        out = sweep_models(case)
    except TrackcalcError as exc:  # a reasoned refusal of the case (a soil too soft)
        assert "\n" not in str(exc) and "too soft for the load" in str(exc)
        return
    for model in out.solved_models:  # no NaN passed on; a straight span's radius is inf
        rows = out.frame[out.frame["model"] == model].dropna(axis=1, how="all")
        assert np.isfinite(rows[RESULT_COLUMNS[2:]].to_numpy(dtype=float)).all(), model
        assert not rows.select_dtypes("number").isna().to_numpy().any(), model
    for failure in out.failures:
        assert "\n" not in failure.describe()
    if soil.startswith(("wong-heavy-clay-wes", "wong-lean-clay-wes-22")):
        # issue 17: refused before ("the load does not sink the track ... below 1e-06 m");
        # now every model solves, with one warning that the track barely sinks
        assert out.complete
        assert [str(w)[:32] for w in out.warnings] == ["the load barely sinks the track:"]
        at20 = out.frame[np.isclose(out.frame["slip"], 0.2)].set_index("model")
        s, tr, v = case.soil, case.track, case.vehicle
        limit = v.tracks * tr.width * tr.contact_length * s.c_a + v.weight * np.tan(
            np.radians(s.delta))
        for model in ("uniform", "trapezoidal", "rigid"):  # the shear law's thrust, no sinking
            assert 0.8 * limit < at20.loc[model, "drawbar_pull_N"] < limit, model
        # the flexible track carries its load on two wheel arcs and a span: less contact
        assert 0.3 * limit < at20.loc["flexible", "drawbar_pull_N"] < limit


# ------------------------------------------------------------------ the status line

def test_the_summary_gives_the_pull_at_20_percent_and_the_peak(module_case):
    df = sweep(module_case, ["uniform", "flexible"])
    s = performance_summary(df).set_index("model")
    for model in ("uniform", "flexible"):
        rows = df[df["model"] == model]
        at20 = rows[np.isclose(rows["slip"], 0.2)]["drawbar_pull_N"].iloc[0]
        assert s.loc[model, "drawbar_pull_N"] == at20  # a sweep point: its value, not a copy
        assert not s.loc[model, "pull_interpolated"]
        k = int(np.argmax(rows["tractive_efficiency"].to_numpy()))
        assert s.loc[model, "peak_efficiency"] == rows["tractive_efficiency"].iloc[k]
        assert s.loc[model, "peak_efficiency_slip"] == rows["slip"].iloc[k]
    text = performance_text(performance_summary(df))
    assert text.startswith("drawbar pull at 20 % slip: uniform 15.12 kN, flexible 10.43 kN; "
                           "best tractive efficiency: uniform ")
    assert "60.0 % slip" not in text  # the sweep's last point, which the old line named


def test_the_summary_interpolates_and_says_so(module_case):
    df = sweep(module_case, "uniform", [0.1, 0.15, 0.25, 0.3])
    s = performance_summary(df)
    expected = np.interp(0.2, [0.15, 0.25], df["drawbar_pull_N"].iloc[1:3])
    assert s["drawbar_pull_N"].iloc[0] == pytest.approx(expected, rel=1e-15)
    assert s["pull_interpolated"].iloc[0]
    assert "uniform 15.03 kN (interpolated)" in performance_text(s)
    # not across a slip the model failed at
    gap = ModelFailure("uniform", "x", (0.2,), 0.25, 5, ())
    s = performance_summary(df, failures=[gap])
    assert np.isnan(s["drawbar_pull_N"].iloc[0])
    short = performance_summary(sweep(module_case, "uniform", [0.0, 0.002, 0.004]))
    assert "uniform none (the sweep does not reach 20 %)" in performance_text(short)
    assert "at 0.4 % slip (the end of the sweep)" in performance_text(short)


def test_the_outcome_summary_is_the_summary_of_its_frame(module_case):
    out = sweep_models(module_case, ["uniform", "rigid"], [0.0, 0.2, 0.4])
    pd.testing.assert_frame_equal(out.summary(), performance_summary(out.frame))
    assert trackcalc.models.sweep_models is sweep_models
