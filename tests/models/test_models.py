"""Tests of trackcalc.models: the uniform and trapezoidal tracks and the slip sweep.

The ``case`` fixture (tests/conftest.py) is the built-in default case.

The model results are checked against the closed forms of MODEL-NOTES,
written out in 50-digit ``decimal`` arithmetic (as in test_contact.py, so
that the references have no cancellation at small slip), evaluated at the
pressures the model reports, and against the physics the model must obey:
vertical and moment equilibrium of the contact pressure, the weight transfer
``x_cp = L/2 - e + F_h h / W``, the drive limit.
"""

import math

import numpy as np
import pandas as pd
import pytest
from closed_forms import linear_thrust  # tests/closed_forms.py, on sys.path (tests/conftest.py)
from closed_forms import uniform_thrust as wong_uniform
from hypothesis import given, settings
from hypothesis import strategies as st

import trackcalc
from trackcalc import RESULT_COLUMNS, InputError, SolverError, default_case, sweep
from trackcalc.models import MODELS, contact_profile, trapezoidal_track, uniform_track

EPS = np.finfo(float).eps
SETTINGS = settings(max_examples=25, deadline=None)


def params(case):
    s, tr = case.soil, case.track
    return {"L": tr.contact_length, "K": s.K, "b": tr.width, "c_a": s.c_a,
            "tan_d": math.tan(math.radians(s.delta)), "Wt": case.track_load,
            "k": s.k_c / tr.width + s.k_phi, "n": s.n}


def compaction_at_peak(p_max, b, k, n):
    """b k z^(n+1)/(n+1) with z = (p_max/k)^(1/n) (MODEL-NOTES, non-uniform pressure)."""
    return b * math.pow(p_max, (n + 1) / n) / ((n + 1) * math.pow(k, 1 / n))


def slip_rtol(i):
    # round-off at every slip, 1e-6 included (test_contact.py, module docstring)
    return 64 * EPS if np.ndim(i) == 0 else np.full(np.shape(i), 64 * EPS)


# ----------------------------------------------------------------------- uniform

def test_uniform_sweep_is_wong(case):
    df = sweep(case, "uniform")
    q = params(case)
    nt = case.vehicle.tracks
    ref = np.array([wong_uniform(q["L"], q["K"], i, q["Wt"], q["c_a"], q["tan_d"], q["b"])
                    for i in df["slip"]])
    per_track = df["tractive_effort_N"].to_numpy() / nt
    assert per_track[0] == 0.0 and df["slip"].iloc[0] == 0.0
    np.testing.assert_allclose(per_track[1:], ref[1:], rtol=1e-12, atol=0)
    # eq. 4.30 written out, per track, constant in slip
    re = (q["b"] / ((q["n"] + 1) * q["k"] ** (1 / q["n"]))
          * (q["Wt"] / (q["b"] * q["L"])) ** ((q["n"] + 1) / q["n"]))
    np.testing.assert_allclose(df["external_resistance_N"] / nt, re, rtol=1e-13)
    np.testing.assert_allclose(df["vertical_force_N"], case.vehicle.weight, rtol=1e-14)


@pytest.mark.parametrize("K", [0.001, 0.025, 1.5])
def test_uniform_extreme_L_over_K(case, K):
    c = case.replace(soil__K=K)  # L/K = 1500, 60, 1
    i = np.array([1e-6, 1e-3, 0.05, 0.5, 1.0])
    r = uniform_track(c, i)
    q = params(c)
    ref = np.array([wong_uniform(q["L"], K, s, q["Wt"], q["c_a"], q["tan_d"], q["b"])
                    for s in i])
    assert np.all(np.abs(r["soil_thrust"] / ref - 1) <= slip_rtol(i))


# ------------------------------------------------------------------- trapezoidal

def _loaded_line(r):
    """Start, length and end pressures of the loaded part from a model's result."""
    # The reported front/rear pressures are those at the two ends of the
    # track, zero where the loaded part does not reach that end.  A partial
    # contact is a triangle whose pressure vanishes at its free end, so they
    # are also the pressures at the two ends of the loaded part.
    return (r["contact_start"], r["loaded_length"], r["front_pressure"], r["rear_pressure"])


@pytest.mark.parametrize("height", [0.0, 0.4, 1.0])
def test_trapezoid_thrust_is_linear_closed_form(case, height):
    # drawbar_height 1.0 m drives the centre past the rear third point at high
    # slip: the contact becomes a partial triangle (loaded_length < L)
    c = case.replace(vehicle__drawbar_height=height)
    i = np.concatenate([[0.0, 1e-4, 0.01], c.run.slip[1:], [0.8, 1.0]])
    r = trapezoidal_track(c, i)
    q = params(c)
    start, length, p1, p2 = _loaded_line(r)
    if height == 1.0:
        assert np.any(length < q["L"] - 1e-9)
    for k, s in enumerate(i):
        ref = linear_thrust(length[k], q["K"], s, p1[k], p2[k], q["c_a"], q["tan_d"], q["b"])
        if s == 0:
            assert r["soil_thrust"][k] == 0.0
        else:
            assert r["soil_thrust"][k] == pytest.approx(ref, rel=max(1e-12, slip_rtol(s)))
        # the compaction of the largest pressure (MODEL-NOTES)
        assert r["external_resistance"][k] == pytest.approx(
            compaction_at_peak(max(p1[k], p2[k]), q["b"], q["k"], q["n"]), rel=1e-13)


@pytest.mark.parametrize("cg_ahead", [-0.2, 0.0, 0.1, 0.25])
def test_trapezoid_without_hitch_height_keeps_static_centre(case, cg_ahead):
    c = case.replace(vehicle__drawbar_height=0.0, vehicle__cg_ahead=cg_ahead)
    i = c.run.slip
    r = trapezoidal_track(c, i)
    q = params(c)
    x_cp = q["L"] / 2 - cg_ahead
    np.testing.assert_allclose(r["centre_of_pressure"], x_cp, rtol=4 * EPS)
    # eqs. 4.4-4.6 written out
    pbar, u = q["Wt"] / (q["b"] * q["L"]), x_cp / q["L"]
    np.testing.assert_allclose(r["front_pressure"], 2 * pbar * (2 - 3 * u), rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(r["rear_pressure"], 2 * pbar * (3 * u - 1), rtol=1e-13, atol=1e-9)
    if cg_ahead == 0.0:  # a centred static load is the uniform model
        u_df = sweep(c, "uniform").drop(columns="model")
        t_df = sweep(c, "trapezoidal").drop(columns="model")
        num = [col for col in u_df.columns if col != "drive_limited"]
        np.testing.assert_allclose(t_df[num].to_numpy(float), u_df[num].to_numpy(float),
                                   rtol=1e-12, atol=1e-9)


def _check_equilibrium(c, r):
    """Weight transfer and the pressure's own load and centre, per slip."""
    L, e, h = c.track.contact_length, c.vehicle.cg_ahead, c.vehicle.drawbar_height
    W, nt, b = c.vehicle.weight, c.vehicle.tracks, c.track.width
    Fh = nt * r["drawbar_pull"]  # vehicle drawbar pull
    x_cp = r["centre_of_pressure"]
    np.testing.assert_allclose(x_cp, L / 2 - e + Fh * h / W, rtol=0, atol=1e-9)
    # the loaded line itself carries W_t with its centroid at x_cp
    start, length, p1, p2 = _loaded_line(r)
    assert np.all(start >= 0) and np.all(start + length <= L * (1 + 1e-15))
    assert np.all(p1 >= 0) and np.all(p2 >= 0)
    np.testing.assert_allclose(b * length * (p1 + p2) / 2, c.track_load, rtol=1e-12)
    centroid = start + length * (p1 + 2 * p2) / (3 * (p1 + p2))
    np.testing.assert_allclose(centroid, x_cp, rtol=0, atol=1e-9)


@SETTINGS
@given(cg_ahead=st.floats(-0.3, 0.3), height=st.floats(0.0, 1.0),
       slips=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_weight_transfer_equilibrium(cg_ahead, height, slips):
    c = default_case().replace(vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=height)
    r = trapezoidal_track(c, np.array(slips))
    _check_equilibrium(c, r)


@pytest.mark.parametrize("cg_ahead, height, slip", [
    (0.7, 0.4, 0.1),    # centre of gravity 0.05 m behind the front end of the contact
    (0.68, 0.05, 0.3),
    (0.62, 0.2, 0.0),
    (0.0, 5.0, 0.05),   # a very high hitch
])
def test_weight_transfer_extreme_cases_solve_or_raise(cg_ahead, height, slip):
    # Where no equilibrium exists the model must say so (SolverError); what it
    # returns must be an equilibrium, never a state with the centre of
    # pressure clipped to the end of the contact.
    c = default_case().replace(vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=height)
    try:
        r = trapezoidal_track(c, np.array([slip]))
    except SolverError as exc:
        assert "slip" in str(exc)
        return
    _check_equilibrium(c, r)


# ------------------------------------------------------------------ the sweep frame

def test_result_columns(case):
    df = sweep(case, ["uniform", "trapezoidal"])
    assert list(df.columns[: len(RESULT_COLUMNS)]) == list(RESULT_COLUMNS)
    assert RESULT_COLUMNS[:2] == ["model", "slip"]
    n = case.run.slip_num
    assert len(df) == 2 * n
    assert df["model"].tolist() == ["uniform"] * n + ["trapezoidal"] * n
    np.testing.assert_array_equal(df["slip"].to_numpy()[:n], case.run.slip)
    assert {"uniform", "trapezoidal"} <= set(MODELS)
    assert trackcalc.RESULT_COLUMNS is RESULT_COLUMNS


@pytest.mark.parametrize("tracks", [1, 2, 4])
@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_vehicle_totals(case, tracks, model):
    c = case.replace(vehicle__tracks=tracks)
    i = np.linspace(0.0, 1.0, 9)
    df = sweep(c, model, i)
    r = MODELS[model](c, i)
    W = c.vehicle.weight
    for col, key in [("tractive_effort_N", "tractive_effort"),
                     ("external_resistance_N", "external_resistance"),
                     ("internal_resistance_N", "internal_resistance"),
                     ("drawbar_pull_N", "drawbar_pull")]:
        np.testing.assert_allclose(df[col], tracks * r[key], rtol=4 * EPS, atol=0)
    Ft, Fh = df["tractive_effort_N"].to_numpy(), df["drawbar_pull_N"].to_numpy()
    np.testing.assert_allclose(df["internal_resistance_N"], 0.03 * Ft, rtol=4 * EPS)
    np.testing.assert_allclose(df["motion_resistance_N"],
                               df["external_resistance_N"] + df["internal_resistance_N"],
                               rtol=4 * EPS)
    np.testing.assert_allclose(Fh, Ft - df["motion_resistance_N"], rtol=1e-15, atol=1e-10)
    np.testing.assert_allclose(df["traction_coefficient"], Ft / W, rtol=4 * EPS)
    np.testing.assert_allclose(df["net_traction_ratio"], Fh / W, rtol=4 * EPS)
    eta = np.where(Fh > 0, Fh / np.where(Ft > 0, Ft, 1.0) * (1 - i), 0.0)
    np.testing.assert_allclose(df["tractive_efficiency"], eta, rtol=4 * EPS, atol=0)
    np.testing.assert_allclose(df["vertical_force_N"], W, rtol=1e-13)


@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_zero_slip(case, model):
    # slip 0 is valid: no thrust, no efficiency, no warning (warnings are errors)
    df = sweep(case, model, [0.0])
    assert df["tractive_effort_N"].iloc[0] == 0.0
    assert df["tractive_efficiency"].iloc[0] == 0.0
    # F_t = 0 and R_i = 0.03 x 0 = 0, so F_h = 0 - (R_e + 0) = -R_e exactly
    assert df["drawbar_pull_N"].iloc[0] == -df["external_resistance_N"].iloc[0] < 0


@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_order_and_batch_independence(case, model):
    i = np.concatenate([[0.0, 1e-6, 1e-3], np.linspace(0.01, 1.0, 40)])
    rng = np.random.default_rng(20240611)
    perm = rng.permutation(i.size)
    base = sweep(case, model, i)
    shuffled = sweep(case, model, i[perm])
    unshuffled = shuffled.iloc[np.argsort(perm)].reset_index(drop=True)
    singles = pd.concat([sweep(case, model, [s]) for s in i], ignore_index=True)
    num = [col for col in base.columns if col not in ("model", "drive_limited")]
    for other in (unshuffled, singles):
        np.testing.assert_allclose(other[num].to_numpy(float), base[num].to_numpy(float),
                                   rtol=1e-10, atol=1e-10)
        assert other["drive_limited"].tolist() == base["drive_limited"].tolist()


@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_drive_limit_caps_thrust(case, model):
    c = case.replace(track__pretension=500.0)
    limit = 500.0 * (math.exp(c.track.drive_friction * math.pi) - 1)  # eq. 4.32 corrected
    i = np.linspace(0.0, 1.0, 21)
    df = sweep(c, model, i)
    nt = c.vehicle.tracks
    per_track = df["tractive_effort_N"].to_numpy() / nt
    # per track: the thrust demanded, the model's without a drive limit (issue 18: the
    # trapezoidal model's weight transfer is that of the pull the soil would give)
    soil = MODELS[model](c.replace(track__pretension="1000 kN"), i)["soil_thrust"]
    np.testing.assert_allclose(df["soil_thrust_N"], nt * soil, rtol=4 * EPS)  # a vehicle total
    np.testing.assert_allclose(per_track, np.minimum(soil, limit), rtol=4 * EPS)
    assert df["drive_limited"].tolist() == list(soil > limit)
    assert df["drive_limited"].any() and not df["drive_limited"].iloc[0]
    assert per_track.max() == pytest.approx(limit, rel=4 * EPS)
    # the internal loss is taken on what the drive transmits
    np.testing.assert_allclose(df["internal_resistance_N"], 0.03 * df["tractive_effort_N"],
                               rtol=4 * EPS)


# ---------------------------------------------------------------------- properties

@SETTINGS
@given(K=st.floats(1e-3, 0.3), c_a=st.floats(0.0, 1e4), delta=st.floats(1.0, 45.0),
       cg_ahead=st.floats(-0.2, 0.2), height=st.floats(0.0, 0.8),
       model=st.sampled_from(["uniform", "trapezoidal"]))
def test_thrust_monotone_and_bounded(K, c_a, delta, cg_ahead, height, model):
    c = default_case().replace(soil__K=K, soil__c_a=c_a, soil__delta=delta,
                               vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=height,
                               track__pretension=1e6)
    i = np.concatenate([[0.0, 1e-5], np.linspace(0.01, 1.0, 12)])
    r = MODELS[model](c, i)
    q = params(c)
    limit = q["b"] * q["L"] * c_a + q["Wt"] * q["tan_d"]  # A c_a + W tan(delta)
    thrust = r["soil_thrust"]
    assert thrust[0] == 0.0
    if model == "uniform":  # the trapezoid's loaded length changes with slip
        assert np.all(np.diff(thrust) > 0)
    assert np.all(thrust <= limit * (1 + 64 * EPS)) and np.all(thrust >= 0)


@SETTINGS
@given(offset=st.floats(0.01, 0.25), slip=st.floats(1e-3, 1.0), K=st.floats(2e-3, 0.2))
def test_rear_heavy_beats_uniform_beats_front_heavy(offset, slip, K):
    # the same vehicle weight, no weight transfer; the centre of gravity behind
    # the middle (cg_ahead < 0) makes the pressure rear-heavy
    base = default_case().replace(vehicle__drawbar_height=0.0, soil__K=K)
    rear = trapezoidal_track(base.replace(vehicle__cg_ahead=-offset), [slip])["soil_thrust"]
    uniform = uniform_track(base, [slip])["soil_thrust"]
    front = trapezoidal_track(base.replace(vehicle__cg_ahead=offset), [slip])["soil_thrust"]
    assert rear[0] > uniform[0] > front[0]


# ----------------------------------------------------------------- contact profile

@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
@pytest.mark.parametrize("slip", [0.0, 0.05, 0.6])
def test_contact_profile_reproduces_sweep(case, model, slip):
    prof = contact_profile(case, model, slip)
    soil = float(MODELS[model](case, [slip])["soil_thrust"][0])  # per track
    b = case.track.width
    thrust = b * np.sum(prof.weight_m * prof.shear_stress_Pa * np.cos(prof.theta_rad))
    assert thrust == pytest.approx(soil, rel=1e-13, abs=1e-12)
    assert b * np.sum(prof.weight_m * prof.pressure_Pa) == pytest.approx(case.track_load,
                                                                         rel=1e-13)
    assert np.all(np.diff(prof.x_m) > 0) and prof.x_m.min() >= 0
    assert prof.x_m.max() <= case.track.contact_length
    np.testing.assert_allclose(prof.shear_displacement_m, slip * prof.l_m, rtol=1e-15,
                               atol=1e-16)
    s = case.soil
    k = s.k_c / b + s.k_phi
    np.testing.assert_allclose(prof.z_m, (prof.pressure_Pa / k) ** (1 / s.n), rtol=1e-13)


# ---------------------------------------------------------------------- bad inputs

@pytest.mark.parametrize("slip", [[-0.1, 0.2], [0.5, 1.5], [float("nan")]])
@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_bad_slip(case, slip, model):
    with pytest.raises(InputError, match=r"^slip = "):
        sweep(case, model, slip)
    with pytest.raises(InputError, match=r"^slip = "):
        MODELS[model](case, slip)


def test_bad_model_and_shape(case):
    with pytest.raises(InputError, match="unknown model 'hovercraft'"):
        sweep(case, "hovercraft")
    with pytest.raises(InputError, match="unknown model"):
        sweep(case, ["uniform", "hovercraft"])
    with pytest.raises(InputError, match="unknown model"):
        contact_profile(case, "hovercraft", 0.1)
    with pytest.raises(InputError, match="one-dimensional"):
        sweep(case, "uniform", [[0.1, 0.2]])


def test_model_shapes(case):
    for model in (uniform_track, trapezoidal_track):
        r = model(case, 0.2)
        assert all(np.ndim(v) == 0 for v in r.values())
        r = model(case, np.array([[0.1, 0.2], [0.3, 0.4]]))
        assert all(np.shape(v) == (2, 2) for v in r.values())
        flat = model(case, np.array([0.1, 0.2, 0.3, 0.4]))
        np.testing.assert_allclose(r["drawbar_pull"].ravel(), flat["drawbar_pull"], rtol=1e-12)


def test_every_sweep_column_is_in_the_nomenclature():
    # docs/nomenclature.md is the glossary: one name, one meaning, one unit
    from pathlib import Path

    from trackcalc.models import DIAGNOSTIC_COLUMNS

    text = (Path(__file__).resolve().parents[2] / "docs" / "nomenclature.md").read_text()
    columns = list(trackcalc.RESULT_COLUMNS) + [c for _, c, _ in DIAGNOSTIC_COLUMNS]
    assert [c for c in columns if f"`{c}`" not in text] == []
