"""The drive's columns and the belt's slip on the drive wheel (issue 18; docs/model.md 3.8).

Tolerances: the soil's slip is a Brent root to 1e-14 in slip, so the soil thrust there
equals the limit to 1e-9 relative (far tighter in practice); identities that are one
formula of floats (1 - i = (1 - i_s)(1 - s_b), the limit from the required pretension) to
1e-12; the state at the soil's slip against a solve of the same model at that slip, to
1e-9.  Below the limit nothing is solved again: the sweep equals the model functions bit
for bit, as it did before the belt's slip (i18-base).
"""

import math
import warnings

import numpy as np
import pytest
from closed_forms import uniform_thrust  # tests/closed_forms.py
from scipy.optimize import brentq

from trackcalc import default_case, sweep
from trackcalc.core.errors import StickSlipWarning
from trackcalc.equations.drive import friction_drive_limit, tight_share_estimate
from trackcalc.models.batch import batch_sweep
from trackcalc.models.drive import drive_onsets, drive_text
from trackcalc.models.sweep import MODELS, contact_profile, solve_model

ALL = ["uniform", "trapezoidal", "rigid", "flexible"]
SLIPS = np.linspace(0.0, 0.6, 13)


@pytest.fixture(scope="module")
def locked():
    """The default case with its wheel centres locked, a = 1/2: the drive limits from ~2 %."""
    return default_case().replace(track__tensioner="locked")


@pytest.fixture(scope="module")
def locked_sweep(locked):
    return sweep(locked, ALL, SLIPS)


def _raw(case, model, slip):
    """The model function itself at some slips: its state at exactly those slips."""
    if model in ("uniform", "trapezoidal"):
        return MODELS[model](case, np.asarray(slip, dtype=float))
    return MODELS[model](case, np.asarray(slip, dtype=float), sinkage=None)


@pytest.mark.parametrize("model", ALL)
def test_constant_tensioner_below_the_limit_is_the_model_itself(model):
    # the default case never reaches its limit: every column is the model function's
    # (what the sweep was at i18-base), the soil takes the whole slip, the belt none
    case = default_case()
    df = sweep(case, model, SLIPS)
    r = _raw(case, model, SLIPS)
    nt = case.vehicle.tracks
    assert not df["drive_limited"].any()
    np.testing.assert_array_equal(df["tractive_effort_N"], nt * r["tractive_effort"])
    np.testing.assert_array_equal(df["drawbar_pull_N"], nt * r["drawbar_pull"])
    np.testing.assert_array_equal(df["soil_slip"], SLIPS)
    np.testing.assert_array_equal(df["belt_slip"], 0.0)
    # the limit is eq. 4.32 corrected, T0 (e^(mu theta) - 1), vehicle total
    tr = case.track
    limit = tr.pretension * math.expm1(tr.drive_friction * math.radians(tr.wrap_angle))
    np.testing.assert_allclose(df["drive_limit_N"], nt * limit, rtol=1e-14)
    np.testing.assert_allclose(df["drive_utilisation"], r["soil_thrust"] / limit, rtol=1e-14)


@pytest.mark.parametrize("model", ["uniform", "rigid"])
def test_the_tensioner_only_moves_the_limit(model):
    # with a pretension no thrust reaches, locked and constant give the same state
    big = default_case().replace(track__pretension="50 kN")
    a = sweep(big, model, SLIPS)
    b = sweep(big.replace(track__tensioner="locked"), model, SLIPS)
    for col in ("tractive_effort_N", "drawbar_pull_N", "tractive_efficiency", "soil_slip"):
        np.testing.assert_array_equal(a[col], b[col])
    assert (b["drive_limit_N"] < a["drive_limit_N"]).all()


def test_locked_limit_is_below_the_constant_one_and_the_issues_number(locked):
    tr = locked.track
    con = friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle)
    loc = friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle, 0.5)
    assert loc < con
    assert float(con) == pytest.approx(9526.19, abs=0.01)
    assert float(loc) == pytest.approx(2 * 2500 * math.tanh(0.5 * math.pi / 2), rel=1e-12)
    # the layout's estimate lies either side of 1/2: rear drive 0.26, front 0.76
    rear = tight_share_estimate("rear", tr.wheel_spacing, tr.wheel_radius, tr.contact_length,
                                tr.drive_friction)
    front = tight_share_estimate("front", tr.wheel_spacing, tr.wheel_radius,
                                 tr.contact_length, tr.drive_friction)
    assert rear < 0.5 < front


@pytest.mark.parametrize("model", ALL)
def test_soil_thrust_at_the_soil_slip_is_the_limit(locked, locked_sweep, model):
    g = locked_sweep[locked_sweep.model == model]
    lim = g["drive_limited"].to_numpy()
    assert lim.any() and not lim.all()
    limit = float(g["drive_limit_N"].iloc[0]) / locked.vehicle.tracks
    i_s = g["soil_slip"].to_numpy()[lim]
    assert np.ptp(i_s) == 0.0  # one soil slip for every slip above the limit
    thrust = float(_raw(locked, model, i_s[:1])["soil_thrust"][0])
    assert thrust == pytest.approx(limit, rel=1e-9)
    # the tractive effort there is the limit
    np.testing.assert_allclose(g["tractive_effort_N"].to_numpy()[lim],
                               locked.vehicle.tracks * limit, rtol=1e-9)
    # the drive limits from about 2 % slip (the issue): the soil slip of the onset
    assert 0.015 < i_s[0] < 0.025


@pytest.mark.parametrize("model", ALL)
def test_slips_share_as_the_belt_equation_says(locked_sweep, model):
    g = locked_sweep[locked_sweep.model == model]
    i, i_s, s_b = (g[c].to_numpy() for c in ("slip", "soil_slip", "belt_slip"))
    np.testing.assert_allclose(1 - i, (1 - i_s) * (1 - s_b), rtol=1e-12, atol=1e-15)
    lim = g["drive_limited"].to_numpy()
    assert (s_b[~lim] == 0.0).all() and (i_s[~lim] == i[~lim]).all()
    assert (np.diff(s_b[lim]) > 0).all()  # increasing in the wheel's slip
    assert (i_s[lim] < i[lim]).all()


@pytest.mark.parametrize("model", ALL)
def test_utilisation_above_one_exactly_where_drive_limited(locked_sweep, model):
    g = locked_sweep[locked_sweep.model == model]
    assert ((g["drive_utilisation"] > 1.0) == g["drive_limited"]).all()
    np.testing.assert_allclose(g["drive_utilisation"],
                               g["soil_thrust_N"] / g["drive_limit_N"], rtol=1e-14)


@pytest.mark.parametrize("model", ["uniform", "flexible"])
def test_required_pretension_reproduces_the_limit(locked, locked_sweep, model):
    g = locked_sweep[locked_sweep.model == model]
    tr, nt = locked.track, locked.vehicle.tracks
    T0 = g["required_pretension_N"].to_numpy()
    again = friction_drive_limit(T0, tr.drive_friction, tr.wrap_angle, tr.tight_share)
    np.testing.assert_allclose(again, g["soil_thrust_N"].to_numpy() / nt, rtol=1e-12)
    # with the largest of them the drive never limits over these slips
    enough = sweep(locked.replace(track__pretension=float(T0.max()) * (1 + 1e-9)), model,
                   SLIPS)
    assert not enough["drive_limited"].any()


def test_uniform_soil_slip_against_the_closed_form(locked, locked_sweep):
    # an independent root of Wong's closed-form uniform thrust at the limit
    s, tr = locked.soil, locked.track
    Wt = locked.track_load
    limit = float(friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle, 0.5))

    def excess(i):
        return uniform_thrust(tr.contact_length, s.K, i, Wt, s.c_a,
                              math.tan(math.radians(s.delta)), tr.width) - limit

    # the closed form rises with slip (so one root): check on a fine grid
    grid = np.linspace(1e-6, 1.0, 2001)
    assert (np.diff([excess(i) for i in grid]) > 0).all()
    expected = brentq(excess, 1e-9, 0.6, xtol=1e-15)
    g = locked_sweep[(locked_sweep.model == "uniform") & locked_sweep.drive_limited]
    assert float(g["soil_slip"].iloc[0]) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("model", ["trapezoidal", "rigid", "flexible"])
def test_state_above_the_limit_is_the_state_at_the_soil_slip(locked, locked_sweep, model):
    # an unlimited run (a pretension no thrust reaches) at slip = soil_slip: the same
    # sinkages, tilt, centre of pressure and pull, to 1e-9
    g = locked_sweep[(locked_sweep.model == model) & locked_sweep.drive_limited]
    i_s = float(g["soil_slip"].iloc[0])
    free = sweep(locked.replace(track__pretension="50 kN"), model, [i_s]).iloc[0]
    cols = ["drawbar_pull_N", "tractive_effort_N", "external_resistance_N",
            "centre_of_pressure_m", "max_sinkage_m"]
    if model != "trapezoidal":
        cols += ["front_sinkage_m", "rear_sinkage_m", "tilt_deg"]
    for col in cols:
        np.testing.assert_allclose(g[col].to_numpy(), float(free[col]), rtol=1e-9, atol=1e-12,
                                   err_msg=col)
    # the efficiency keeps the wheel's slip: (F_h/F_t)(1 - i) = (1 - s_b)(F_h/F_t)(1 - i_s)
    eta = g["drawbar_pull_N"] / g["tractive_effort_N"] * (1 - g["slip"])
    np.testing.assert_allclose(g["tractive_efficiency"], eta, rtol=1e-12)
    np.testing.assert_allclose(
        g["tractive_efficiency"],
        (1 - g["belt_slip"]) * g["drawbar_pull_N"] / g["tractive_effort_N"] * (1 - i_s),
        rtol=1e-12)


@pytest.mark.parametrize("model", ["uniform", "flexible"])
def test_contact_profile_is_at_the_soil_slip(locked, locked_sweep, model):
    g = locked_sweep[(locked_sweep.model == model) & locked_sweep.drive_limited]
    i_s = float(g["soil_slip"].iloc[0])
    at_wheel = contact_profile(locked, model, 0.3)
    free = contact_profile(locked.replace(track__pretension="50 kN"), model, i_s)
    for col in ("shear_displacement_m", "pressure_Pa", "shear_stress_Pa"):
        np.testing.assert_allclose(at_wheel[col], free[col], rtol=1e-9, atol=1e-9 * float(
            np.abs(free[col]).max()), err_msg=col)


def test_kinetic_friction_drops_to_the_kinetic_limit_with_a_warning(locked):
    case = locked.replace(track__drive_friction_kinetic=0.4)
    tr = case.track
    with pytest.warns(StickSlipWarning, match="stick and slip"):
        r = solve_model(case, "uniform", SLIPS)
    kinetic = float(friction_drive_limit(tr.pretension, 0.4, tr.wrap_angle, tr.tight_share))
    lim = r["drive_limited"]
    np.testing.assert_allclose(r["tractive_effort"][lim], kinetic, rtol=1e-9)
    static = solve_model(locked, "uniform", SLIPS)
    assert (r["soil_slip"][lim] < static["soil_slip"][lim]).all()
    # below the static limit the drive sticks: nothing changes there
    np.testing.assert_array_equal(r["tractive_effort"][~lim], static["tractive_effort"][~lim])
    # mu_k = mu: no warning, the static results
    with warnings.catch_warnings():
        warnings.simplefilter("error", StickSlipWarning)
        same = solve_model(locked.replace(track__drive_friction_kinetic=0.5), "uniform", SLIPS)
    np.testing.assert_array_equal(same["tractive_effort"], static["tractive_effort"])


def test_drive_onsets_and_their_text(locked, locked_sweep):
    on = drive_onsets(locked_sweep, locked)
    assert on["model"].tolist() == ALL
    for m, need, start in on.itertuples(index=False):
        g = locked_sweep[locked_sweep.model == m]
        assert need == g["required_pretension_N"].max()
        assert start == g.loc[g.drive_limited, "soil_slip"].min()
        assert start < g.loc[g.drive_limited, "slip"].min()
    lines = drive_text(locked, on)
    assert lines[0] == ("drive: locked tensioner, a = 0.5 (the layout's estimate: 0.26 rear "
                        "drive, 0.76 front drive); pretension 2.5 kN per track")
    assert lines[1].startswith("drive: it never limits over these slips from a pretension of: "
                               "uniform 6.31 kN")
    assert lines[2].startswith("drive: the track slips on its drive wheel from slip 0.0178 "
                               "(uniform)")
    # a drive that never limits: no slip line, NaN onset
    case = default_case()
    quiet = drive_onsets(sweep(case, "uniform", SLIPS), case)
    assert math.isnan(quiet["limited_from_slip"].iloc[0])
    assert len(drive_text(case, quiet)) == 2


@pytest.mark.parametrize("model", ["uniform", "trapezoidal"])
def test_batch_sets_whose_belt_slips_match_their_sweeps(locked, model):
    values = np.array([[1000.0], [2500.0], [50e3]])
    b = batch_sweep(locked, model, ["track.pretension"], values, SLIPS)
    for k, T0 in enumerate(values[:, 0]):
        one = sweep(locked.replace(track__pretension=T0), model, SLIPS)
        for col in ("drawbar_pull_N", "soil_slip", "belt_slip", "drive_utilisation",
                    "required_pretension_N"):
            np.testing.assert_allclose(b.columns[col][k], one[col], rtol=1e-12, atol=1e-12,
                                       err_msg=f"{col} set {k}")
