"""Tests of trackcalc.analysis.sensitivity: closed forms of the uniform model's thrust.

The uniform model's tractive effort (vehicle total, below the drive's limit)
is, by eq. 4.9 on a flat contact of uniform pressure,

    F_t = (A c_a + W tan(delta)) g(lambda),  g = 1 - (1 - e^-lambda) / lambda,
    lambda = i L / K,  A = n_t b L,

linear in c_a and, for a small sd, nearly linear in delta.  For a linear
function of independent normals the Sobol indices are S_i = ST_i =
a_i^2 sigma_i^2 / sum_j a_j^2 sigma_j^2, and a one-at-a-time swing is
2 a_i sigma_i exactly.
"""

import concurrent.futures
import dataclasses
import warnings

import numpy as np
import pytest

import trackcalc
from trackcalc.analysis.sensitivity import (
    DEFAULT_STEP,
    DRIVE_KEYS,
    INTERVAL_Z,
    SensitivityWarning,
    interaction_notes,
    one_at_a_time,
    result_unit,
    sensitivity_inputs,
    sobol_indices,
    step_text,
    study_notes,
)
from trackcalc.core.errors import InputError
from trackcalc.models.case import Uncertainty

SLIP = 0.5


def with_uncertainty(case, sds, correlation=None):
    names = tuple(sds)
    rho = np.eye(len(names)) if correlation is None else np.asarray(correlation)
    return dataclasses.replace(case, uncertainty=Uncertainty(
        names, tuple(float(v) for v in sds.values()), tuple(map(tuple, rho.tolist()))))


def thrust_coefficients(case, slip):
    """dF_t/dc_a [N/Pa] and dF_t/ddelta [N/deg] of the closed form, and g(lambda)."""
    length, k = case.track.contact_length, case.soil.K
    lam = slip * length / k
    g = 1.0 - (1.0 - np.exp(-lam)) / lam
    area = case.vehicle.tracks * case.track.width * length
    sec2 = 1.0 / np.cos(np.radians(case.soil.delta)) ** 2
    return area * g, case.vehicle.weight * g * sec2 * np.pi / 180.0, g


def direct(case, name, value, slip, result):
    table, _, key = name.partition(".")
    variant = case.replace(**{f"{table}__{key}": value})
    return trackcalc.sweep(variant, "uniform", np.atleast_1d(slip))[result].to_numpy()


# --- one at a time ---------------------------------------------------------------------------

def test_oat_swings_equal_direct_evaluations_exactly(module_case):
    """To round-off (1e-13 relative): batch_sweep solves the flat models vectorised over
    the sets, whose node sums are contractions, so the last bit may differ from sweep's."""
    c = with_uncertainty(module_case, {"soil.c_a": 150.0, "soil.K": 0.004, "soil.delta": 0.5})
    slips = [0.1, 0.3]
    oat = one_at_a_time(c, "uniform", slips)
    assert len(oat.table) == 6
    for r in oat.table.itertuples():
        m = slips.index(r.slip)
        lo = direct(c, r.name, r.low_value, slips, "drawbar_pull_N")[m]
        hi = direct(c, r.name, r.high_value, slips, "drawbar_pull_N")[m]
        assert r.low_result == pytest.approx(lo, rel=1e-13)
        assert r.high_result == pytest.approx(hi, rel=1e-13)
        assert r.swing == pytest.approx(abs(hi - lo), rel=1e-9)
        assert r.base_result == pytest.approx(
            trackcalc.sweep(c, "uniform", slips)["drawbar_pull_N"][m], rel=1e-13)
        assert r.source == "case sd"


def test_oat_sorted_by_swing_per_slip(module_case):
    oat = one_at_a_time(module_case, "uniform", [0.1, 0.4])
    for s in (0.1, 0.4):
        swings = oat.table[oat.table["slip"] == s]["swing"].to_numpy()
        assert np.all(np.diff(swings) <= 0)
    assert oat.table["slip"].tolist() == sorted(oat.table["slip"])


def test_oat_linear_swing_is_closed_form(module_case):
    sd = 150.0
    c = with_uncertainty(module_case, {"soil.c_a": sd})
    a_ca, _, _ = thrust_coefficients(c, SLIP)
    oat = one_at_a_time(c, "uniform", SLIP, result="tractive_effort_N")
    # F_t is linear in c_a: the swing is 2 a sd to round-off
    assert oat.table["swing"].iloc[0] == pytest.approx(2 * a_ca * sd, rel=1e-12)


def test_oat_unused_key_has_zero_swing(module_case):
    oat = one_at_a_time(module_case, "uniform", SLIP, names=["K", "internal_loss"],
                        result="tractive_effort_N")
    row = oat.table.set_index("name").loc["track.internal_loss"]
    # the loss does not enter the tractive effort: both ends are the same computation on the
    # same numbers, so their difference is an exact zero
    assert row["swing"] == 0.0
    assert oat.table["name"].iloc[0] == "soil.K"


def test_oat_ten_percent_without_sd(module_case):
    oat = one_at_a_time(module_case, "uniform", SLIP, names="c_a")
    r = oat.table.iloc[0]
    assert r["source"] == "10 % of value"
    assert r["low_value"] == pytest.approx(module_case.soil.c_a * (1 - DEFAULT_STEP), rel=1e-15)
    assert r["high_value"] == pytest.approx(module_case.soil.c_a * (1 + DEFAULT_STEP), rel=1e-15)


def test_oat_step_stops_at_the_range_edge_and_says_so(module_case):
    # K has the open range (0, inf): -1 sd = -5 mm stops just inside 0; internal_loss [0, 1)
    c = with_uncertainty(module_case, {"soil.K": 0.030, "track.internal_loss": 0.05})
    oat = one_at_a_time(c, "uniform", SLIP)
    t = oat.table.set_index("name")
    assert t.loc["soil.K", "low_edge"] and not t.loc["soil.K", "high_edge"]
    assert 0.0 < t.loc["soil.K", "low_value"] < 1e-9
    assert t.loc["track.internal_loss", "low_edge"]
    assert t.loc["track.internal_loss", "low_value"] == 0.0  # a closed edge: the edge itself
    assert any("soil.K: the -step leaves the valid range" in n for n in oat.notes)
    assert "at the range's edge" in oat.summary()


def test_oat_summary_in_display_units(module_case):
    text = one_at_a_time(module_case, "uniform", 0.2, names="K").summary()
    assert "results in kN" in text and "mm" in text and "15.12 kN" in text


# --- inputs ----------------------------------------------------------------------------------

def test_inputs_mix_case_sd_and_ten_percent(module_case):
    c = with_uncertainty(module_case, {"soil.K": 0.002})
    ins = sensitivity_inputs(c, ["soil.K", "c_a"])
    assert [(i.name, i.source) for i in ins] == [("soil.K", "case sd"),
                                                ("soil.c_a", "10 % of value")]
    assert ins[0].step == ins[0].sd == 0.002
    assert ins[1].sd == pytest.approx(DEFAULT_STEP * module_case.soil.c_a / INTERVAL_Z, rel=1e-15)


def test_inputs_default_to_the_soil_and_drive_keys(module_case):
    names = [i.name for i in sensitivity_inputs(module_case)]
    assert names == ["soil.c_a", "soil.delta", "soil.K", "soil.n", "soil.k_c", "soil.k_phi",
                     *DRIVE_KEYS]
    assert DRIVE_KEYS == ("track.pretension", "track.drive_friction", "track.wrap_angle")
    soil_law = dataclasses.replace(module_case,
                                   track=dataclasses.replace(module_case.track, shear="soil"))
    assert [i.name for i in sensitivity_inputs(soil_law)][:2] == ["soil.c", "soil.phi"]
    # no pretension has no 10 % step: left out of the defaults, not refused
    slack = module_case.replace(track__pretension=0.0)
    assert "track.pretension" not in [i.name for i in sensitivity_inputs(slack)]
    # a case with uncertainty: its own keys, as before
    c = with_uncertainty(module_case, {"soil.K": 0.002})
    assert [i.name for i in sensitivity_inputs(c)] == ["soil.K"]


@pytest.mark.parametrize("names, match", [
    ("K, soil.K", "given twice"),
    ("track.internal_loss", "10 % of it is no step"),
    ("tracks", "not a number"),
    ("nonsense", "not a case key"),
])
def test_inputs_refused(module_case, names, match):
    case = module_case.replace(track__internal_loss=0.0)
    with pytest.raises(InputError, match=match):
        sensitivity_inputs(case, names)


def test_unknown_model_and_result(module_case):
    with pytest.raises(InputError, match="unknown model"):
        one_at_a_time(module_case, "tank", 0.2)
    with pytest.raises(InputError, match="unknown result"):
        sobol_indices(module_case, "uniform", 0.2, result="speed", n=8)


# --- Sobol indices ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def linear(module_case):
    """c_a and delta with small sds: F_t nearly linear, shares known in closed form."""
    sds = {"soil.c_a": 150.0, "soil.delta": 0.3}
    c = with_uncertainty(module_case, sds)
    a_ca, a_delta, _ = thrust_coefficients(c, SLIP)
    v = np.array([a_ca * sds["soil.c_a"], a_delta * sds["soil.delta"]]) ** 2
    return c, v / v.sum(), sobol_indices(c, "uniform", SLIP, result="tractive_effort_N",
                                         n=512, seed=3)


def test_sobol_linear_shares(linear):
    _, shares, s = linear
    # the analytic shares (0.46 and 0.54 here, not lopsided) lie within the bootstrap
    # intervals; widened by 0.01 for the curvature of tan(delta) over +-3 sd of 0.3 deg
    # (second-order term / first ~ 3 x 0.3 deg x tan(delta) x pi/90 ~ 0.01)
    assert 0.3 < shares[0] < 0.7
    for est, iv in ((s.first_order[0], s.first_interval[0]),
                    (s.total_order[0], s.total_interval[0])):
        assert np.all(iv[:, 0] - 0.01 <= shares) and np.all(shares <= iv[:, 1] + 0.01)
        assert est == pytest.approx(shares, abs=0.05)
    # additive: the total and first-order indices agree, and sum to about one
    assert s.total_order[0].sum() == pytest.approx(1.0, abs=0.02)
    assert s.evaluations == 512 * 4 and s.n == 512


def test_sobol_mean_and_sd_of_the_result(linear):
    c, _, s = linear
    a_ca, a_delta, _ = thrust_coefficients(c, SLIP)
    sd = np.hypot(a_ca * 150.0, a_delta * 0.3)
    # Sobol' points: the sample sd is within a few per cent of the linear one
    assert s.sd[0] == pytest.approx(sd, rel=0.03)
    base = trackcalc.sweep(c, "uniform", [SLIP])["tractive_effort_N"].iloc[0]
    assert s.mean[0] == pytest.approx(base, rel=1e-3)


def test_sobol_unused_key_is_zero(module_case):
    c = with_uncertainty(module_case, {"soil.K": 0.003, "track.internal_loss": 0.01})
    s = sobol_indices(c, "uniform", SLIP, result="tractive_effort_N", n=64)
    t = s.table.set_index("name")
    for col in ("S1", "ST", "ST_lo", "ST_hi"):  # differences of identical results: exact 0
        assert t.loc["track.internal_loss", col] == 0.0
    # the only key that acts: its indices are one, within the estimator's interval
    assert t.loc["soil.K", "ST_lo"] <= 1.0 <= t.loc["soil.K", "ST_hi"]
    assert t.loc["soil.K", "S1_lo"] <= 1.0 <= t.loc["soil.K", "S1_hi"]


def test_sobol_is_reproducible(module_case):
    a = sobol_indices(module_case, "uniform", 0.2, names="K, c_a, delta", n=64, seed=5)
    b = sobol_indices(module_case, "uniform", 0.2, names="K, c_a, delta", n=64, seed=5)
    c = sobol_indices(module_case, "uniform", 0.2, names="K, c_a, delta", n=64, seed=6)
    # the same seed, the same code on the same points in one process: bit-identical
    for name in ("first_order", "total_order", "first_interval", "total_interval"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.first_order, c.first_order)


def test_sobol_executor_gives_the_serial_result(module_case):
    serial = sobol_indices(module_case, "uniform", [0.1, 0.3], names="K, c_a", n=32)
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        pooled = sobol_indices(module_case, "uniform", [0.1, 0.3], names="K, c_a", n=32,
                               executor=pool)
    # batch_sweep solves the same blocks of sets whatever the executor (models/batch.py):
    # the same code on the same arrays, bit-identical by construction
    np.testing.assert_array_equal(serial.total_order, pooled.total_order)
    assert serial.first_order.shape == (2, 2)


def test_sobol_correlations_are_ignored_with_a_warning(module_case):
    c = with_uncertainty(module_case, {"soil.c_a": 150.0, "soil.delta": 0.5},
                         [[1.0, -0.9], [-0.9, 1.0]])
    with pytest.warns(SensitivityWarning, match="assume independent inputs"):
        s = sobol_indices(c, "uniform", SLIP, n=32)
    assert s.correlated == ("soil.c_a, soil.delta = -0.9",)
    assert any("independent marginals" in n for n in s.notes)
    assert "independent marginals" in s.summary()
    with warnings.catch_warnings():  # one key alone has no correlation to ignore
        warnings.simplefilter("error")
        sobol_indices(c, "uniform", SLIP, names="c_a", n=8)


def test_sobol_truncation_is_stated(module_case):
    # 25 mm +- 20 mm: 11 % of the normal below 0
    c = with_uncertainty(module_case, {"soil.K": 0.02})
    s = sobol_indices(c, "uniform", SLIP, n=16)
    assert any("soil.K: the valid range (0, inf) cuts 10.6 % of its normal off" in n
               for n in s.notes)


@pytest.mark.parametrize("n", [0, 1, 100, 3.0, True])
def test_sobol_needs_a_power_of_two(module_case, n):
    with pytest.raises(InputError, match="power of 2"):
        sobol_indices(module_case, "uniform", SLIP, n=n)


def test_sobol_failed_sets_are_an_error(module_case):
    # a weight the soil cannot carry for part of the samples: named, not NaN passed on
    heavy = module_case.replace(vehicle__weight=4.0e5)
    with pytest.raises(InputError, match="refused"):
        sobol_indices(with_uncertainty(heavy, {"soil.k_phi": 1.0e6}), "trapezoidal", SLIP,
                      n=8)


def test_result_unit():
    assert result_unit("tractive_effort_N") == ("kN", 1e3)
    assert result_unit("net_traction_ratio") == ("-", 1.0)


# --- the drive's limit, the step's label, interactions (issue 17) ----------------------------

def drive_limit(case):
    """The friction drive's limit of the vehicle, T_0 (e^(mu theta) - 1) n_t (eq. 4.32) [N]."""
    t = case.track
    return case.vehicle.tracks * t.pretension * np.expm1(t.drive_friction * np.radians(
        t.wrap_angle))


@pytest.fixture(scope="module")
def at_the_limit(module_case):
    """The uniform model at slip 0.2 with the drive's limit 2 % below the soil's thrust, c_a
    and the pretension uncertain by about 1.5 % of the thrust each: one sd of c_a leaves the
    thrust above the limit (no swing), while over the samples the limit rises above the soil's
    thrust often enough for c_a to count (an interaction)."""
    soil = float(trackcalc.sweep(module_case, "uniform", [0.2])["soil_thrust_N"].iloc[0])
    per_newton = drive_limit(module_case) / module_case.track.pretension
    case = module_case.replace(track__pretension=soil / 1.02 / per_newton)
    length, k = case.track.contact_length, case.soil.K
    lam = 0.2 * length / k
    area_g = case.vehicle.tracks * case.track.width * length * (1 - (1 - np.exp(-lam)) / lam)
    return with_uncertainty(case, {"soil.c_a": 0.015 * soil / area_g,
                                   "track.pretension": 0.015 * case.track.pretension})


def test_oat_says_where_the_drive_limits_the_thrust(module_case):
    case = module_case.replace(track__pretension="1.8 kN")
    oat = one_at_a_time(case, "uniform", [0.02, 0.2])
    # at 2 % slip the soil gives less than the drive's limit, at 20 % more
    assert oat.drive_limited.tolist() == [False, True]
    np.testing.assert_allclose(oat.tractive_effort[1], drive_limit(case), rtol=1e-12)
    assert oat.soil_thrust[1] > oat.tractive_effort[1]
    t = oat.table[oat.table["slip"] == 0.2].set_index("name")
    assert t["drive_limited"].all()
    # both steps of the shear keys leave the soil's thrust above the limit: min() returns the
    # same limit on both sides, the resistances do not depend on them: an exact zero
    for key in ("soil.c_a", "soil.delta", "soil.K"):
        assert t.loc[key, "swing"] == 0.0, key
    assert t.loc["track.pretension", "swing"] > 1e3  # the drive's keys move it
    notes = [n for n in oat.notes if "drive limits the thrust" in n]
    assert len(notes) == 1 and notes[0].startswith("at slip 0.2 the drive limits the thrust")
    assert "the soil's keys cannot move it" in notes[0]
    assert "soil.c_a, soil.delta, soil.K swing 0 for that reason" in notes[0]
    assert "drive limits the thrust" in oat.summary()


def test_drive_note_without_the_drive_keys_says_how_to_see_them(module_case):
    case = module_case.replace(track__pretension="1.8 kN")
    oat = one_at_a_time(case, "uniform", 0.2, names="c_a, K")
    (note,) = [n for n in oat.notes if "drive limits" in n]
    assert "study track.pretension, track.drive_friction, track.wrap_angle" in note
    assert not any("drive limits" in n for n in
                   one_at_a_time(module_case, "uniform", 0.2, names="c_a").notes)


def test_ten_percent_is_said_with_the_keys_moved(module_case):
    oat = one_at_a_time(module_case, "uniform", 0.2)
    assert oat.step == "±10 %"
    assert oat.notes[0].startswith("the case gives no sd: each key moved by -10 % and +10 %")
    assert oat.notes[0].endswith("keys moved: " + ", ".join(i.name for i in
                                                           sensitivity_inputs(module_case)))
    mixed = one_at_a_time(with_uncertainty(module_case, {"soil.K": 0.002}), "uniform", 0.2,
                          names="K, c_a")
    assert mixed.step == "±1 sd or ±10 %"
    assert mixed.notes[0].endswith("(+-10 %: soil.c_a)")
    s = sobol_indices(module_case, "uniform", 0.2, names="K, c_a", n=8)
    assert s.notes[0].startswith("the case gives no sd: each key normal with sd = 10 %")
    assert step_text(["case sd"]) == "±1 sd" and step_text(["10 % of value"], "+") == "+10 %"


def test_a_zero_swing_with_a_large_total_index_is_explained(at_the_limit):
    oat = one_at_a_time(at_the_limit, "uniform", 0.2)
    s = sobol_indices(at_the_limit, "uniform", 0.2, n=256)
    t = oat.table.set_index("name")
    assert oat.drive_limited[0] and t.loc["soil.c_a", "swing"] == 0.0  # see test above
    st = s.table.set_index("name")
    # n = 256: ST of c_a near 0.13, its bootstrap interval [0.08, 0.19] clear of 0
    assert st.loc["soil.c_a", "ST"] > 0.05 and st.loc["soil.c_a", "ST_lo"] > 0.0
    (note,) = interaction_notes(oat, s)
    assert note.startswith("soil.c_a at slip 0.2: a swing of 0 kN one at a time but a total "
                           "Sobol index of 0.1")
    assert "interaction: here the drive's limit decides" in note and "nonlinearity" in note
    assert study_notes(oat, s)[-1] == note


def test_no_interaction_note_where_the_swings_show_the_keys(linear):
    c, _, s = linear
    oat = one_at_a_time(c, "uniform", SLIP, result="tractive_effort_N")
    assert interaction_notes(oat, s) == []
    assert study_notes(oat, s) == list(oat.notes) + list(s.notes)
