"""Tests of the rigid track with tilt and the flexible track on wheels (trackcalc.models).

The ``case`` fixture (tests/conftest.py) is the built-in default case: 24 kN
on two 0.4 m x 1.5 m tracks, 0.3 m wheels 1.2 m apart, Wong's sandy loam
(15 %) moduli with n = 0.7.

References written out here: Bekker's rigid-wheel sinkage (eqs. 4.19, 4.20)
and tilt (4.17), Wong's uniform-pressure thrust, Bekker's compaction
resistance (4.30, and b k z^(n+1)/(n+1) for any profile, MODEL-NOTES), the
weight transfer of MODEL-NOTES, and ``scipy.integrate.quad`` of eqs.
4.10-4.12 on the rigid track's solved state.  The models' geometry and
quadrature are checked against the chapter in test_profiles.py; here the
solved states are checked against the physics they must satisfy.

Tolerances.  The sinkage solver (batched Newton) stops at a relative
residual of 1e-12 and refuses above 1e-9, so equilibria are held to 1e-9
(forces relative to the track load, the centre of pressure relative to the
lever).  Identities evaluated on the model's own output (resistance against
the compaction to the exit depth, angles against 4.17) are round-off:
1e-12.  Differences between models that the physics allows are stated where
they are used.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

import trackcalc
import trackcalc.models
from trackcalc import InputError, SolverError, TrackcalcError, default_case, sweep
from trackcalc.equations.contact import integrate_contact_stresses
from trackcalc.equations.profiles import flexible_profile
from trackcalc.equations.quadrature import graded_rule, grading_levels
from trackcalc.models import flexible_track, rigid_track

# derandomized, and without shrinking: a failing example of these slow
# properties is reported as found (shrinking one can take minutes)
SETTINGS = settings(max_examples=8, deadline=None, derandomize=True,
                    phases=(Phase.explicit, Phase.generate))
MODELS = {"rigid": rigid_track, "flexible": flexible_track}
SLIPS = np.array([0.0, 0.02, 0.1, 0.3, 0.6, 1.0])

# Wong's sandy loam (LLL) at 22 % water content: n = 0.2, a very soft soil
LOOSE = {"soil__n": 0.2, "soil__k_c": 2.56e3, "soil__k_phi": 43.12e3}


# ------------------------------------------------------------------ references

def k_of(case):
    s = case.soil
    return s.k_c / case.track.width + s.k_phi


def eq_4_19(load, case):
    """Bekker's rigid-wheel sinkage, b the track width, D = 2r."""
    s, tr = case.soil, case.track
    b, n = tr.width, s.n
    return (3 * load / (b * (3 - n) * k_of(case) * math.sqrt(2 * tr.wheel_radius))) ** (
        2 / (2 * n + 1))


def wheel_loads(case, drawbar_pull_vehicle):
    """MODEL-NOTES: W_f = W_t (1/2 + e/l) - dW, W_r = W_t (1/2 - e/l) + dW, dW = F_h h/(l n_t)."""
    v, tr = case.vehicle, case.track
    lw, Wt = tr.wheel_spacing, case.track_load
    dW = drawbar_pull_vehicle * v.drawbar_height / (lw * v.tracks)
    return Wt * (0.5 + v.cg_ahead / lw) - dW, Wt * (0.5 - v.cg_ahead / lw) + dW


def compaction(z, case):
    """b k z^(n+1)/(n+1) per track."""
    n = case.soil.n
    return case.track.width * k_of(case) * np.maximum(z, 0.0) ** (n + 1) / (n + 1)


def wong_uniform(case, slip):
    """(b L c_a + W_t tan d)[1 - K/(i L)(1 - exp(-i L/K))], one track."""
    s, tr = case.soil, case.track
    L = tr.contact_length
    lam = slip * L / s.K
    return (tr.width * L * s.c_a + case.track_load * math.tan(math.radians(s.delta))) * (
        1 + math.expm1(-lam) / lam)


def friction_limit(case, r):
    """A c_a + W_t tan(delta), A = b x the length in contact."""
    s = case.soil
    return (case.track.width * r["loaded_length"] * s.c_a
            + case.track_load * math.tan(math.radians(s.delta)))


def rigid_quad(case, front_sinkage, tilt_deg, slip):
    """b int over the rigid contact of (p cos + tau sin) and of x times it (4.10)."""
    s, tr = case.soil, case.track
    b, L, n, k = tr.width, tr.contact_length, s.n, k_of(case)
    beta = math.radians(tilt_deg)
    sb, cb, tan_d = math.sin(beta), math.cos(beta), math.tan(math.radians(s.delta))
    u0 = -front_sinkage / sb if front_sinkage < 0 else 0.0

    def vertical(arc):
        p = k * max(front_sinkage + (u0 + arc) * sb, 0.0) ** n
        tau = (s.c_a + p * tan_d) * -math.expm1(-(arc - (1 - slip) * arc * cb) / s.K)
        return p * cb + tau * sb

    # the contact of the solved states starts at z_f of a fraction of a mm,
    # so z^n is nearly singular at the front: quad meets it to ~1e-12
    opts = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 400}
    W = b * quad(vertical, 0.0, L - u0, **opts)[0]
    M = b * quad(lambda a: (u0 + a) * cb * vertical(a), 0.0, L - u0, **opts)[0]
    return W, M / W


# ------------------------------------------------------------------ equilibrium mode

EQ_CASES = {
    "default": {},
    "centred, no hitch": {"vehicle__cg_ahead": 0.0, "vehicle__drawbar_height": 0.0},
    "rear-heavy": {"vehicle__cg_ahead": -0.1},
    "high hitch": {"vehicle__drawbar_height": 0.8},
    "karafiath": {"track__exit_rule": "karafiath"},
}


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("variant", list(EQ_CASES), ids=list(EQ_CASES))
def test_equilibrium_mode_balances(case, model, variant):
    c = case.replace(**EQ_CASES[variant])
    r = MODELS[model](c, SLIPS, sinkage="equilibrium")
    Wt, v = c.track_load, c.vehicle
    lever = c.track.contact_length if model == "rigid" else c.track.wheel_spacing
    # vertical: the soil carries the load
    np.testing.assert_allclose(r["vertical_force"] / Wt, 1.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(r["vertical_residual"] / Wt, 0.0, rtol=0, atol=1e-9)
    # weight transfer: the drawbar pull that set the load centre is the one computed
    assert np.all(np.abs(r["weight_transfer_residual"]) <= 1e-9 * Wt)
    # tilt never negative (the chapter's rule)
    assert np.all(r["tilt"] >= 0)
    # moment: the centre of the vertical soil force is at the load centre
    # (l/2 - e) cos(beta) + F_h h / W_t behind the front end (rigid) or the
    # front wheel centre (flexible), wherever the track is tilted; a level
    # track (tilt held at zero) balances the load only
    beta = np.radians(r["tilt"])
    x_load = (0.5 * lever - v.cg_ahead) * np.cos(beta) + r["drawbar_pull"] * v.drawbar_height / Wt
    tilted = r["tilt"] > 0
    np.testing.assert_allclose(r["centre_of_pressure"][tilted], x_load[tilted], rtol=0,
                               atol=1e-9 * lever)
    # where the tilt is held at zero, the free tilt would be negative: the load
    # centre is ahead of the centre of the level pressure
    level = ~tilted
    assert np.all(x_load[level] <= r["centre_of_pressure"][level] + 1e-9 * lever)
    # the wheel loads reported follow the weight transfer of MODEL-NOTES
    # (the same formula in another order: round-off of W_t, 1e-11 of the load)
    Wf, Wr = wheel_loads(c, v.tracks * r["drawbar_pull"])
    np.testing.assert_allclose(r["front_wheel_load"], Wf, rtol=0, atol=1e-11 * Wt)
    np.testing.assert_allclose(r["rear_wheel_load"], Wr, rtol=0, atol=1e-11 * Wt)
    assert np.all(np.isfinite(r["drawbar_pull"]))


@pytest.mark.parametrize("variant", ["default", "rear-heavy", "high hitch"])
def test_rigid_equilibrium_against_quad(case, variant):
    # re-integrate eq. 4.10 and the moment with quad on the solved state
    c = case.replace(**EQ_CASES[variant])
    slips = np.array([0.05, 0.3])
    r = rigid_track(c, slips)
    Wt, v, L = c.track_load, c.vehicle, c.track.contact_length
    for k, i in enumerate(slips):
        W, x_cp = rigid_quad(c, r["front_sinkage"][k], r["tilt"][k], i)
        # quad ~1e-12, solver 1e-9
        assert W == pytest.approx(Wt, rel=1e-9)
        beta = math.radians(r["tilt"][k])
        x_load = ((L / 2 - v.cg_ahead) * math.cos(beta)
                  + r["drawbar_pull"][k] * v.drawbar_height / Wt)
        assert x_cp == pytest.approx(x_load, abs=1e-9 * L)
        # the rear sinkage is the front one plus L sin(beta)
        assert r["rear_sinkage"][k] == pytest.approx(r["front_sinkage"][k] + L * math.sin(beta),
                                                     abs=1e-15)


@pytest.mark.parametrize("cg_ahead", [0.2, 0.3])
def test_front_heavy_rigid_track_stays_level(case, cg_ahead):
    # A front-heavy load would tilt the rigid track forward (rear higher);
    # the chapter keeps the tilt at zero "until the vertical load is
    # distributed equally between the front and the rear wheels", and
    # MODEL-NOTES: "keeping the chapter's rule that the tilt is never negative
    # (then only the level is solved)".  The level solution always exists:
    # uniform sinkage (W_t/(b L k))^(1/n).
    c = case.replace(vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=0.0)
    r = rigid_track(c, np.array([0.0, 0.1]))
    z0 = (c.track_load / (c.track.width * c.track.contact_length * k_of(c))) ** (1 / c.soil.n)
    np.testing.assert_allclose(r["tilt"], 0.0, atol=1e-9)
    np.testing.assert_allclose(r["front_sinkage"], z0, rtol=1e-9)
    np.testing.assert_allclose(r["vertical_residual"] / c.track_load, 0.0, atol=1e-9)


@SETTINGS
@given(cg_ahead=st.floats(-0.1, 0.1), height=st.floats(0.0, 0.4),
       model=st.sampled_from(["rigid", "flexible"]))
def test_tilt_never_negative_and_balanced(cg_ahead, height, model):
    # Loads and hitches around the default case.  Beyond them the model fails
    # where it should not (front-heavier: test_front_heavy_rigid_track_stays_level;
    # higher hitches: test_flexible_equilibrium_with_a_higher_hitch,
    # test_flexible_high_hitch_has_an_equilibrium) and, rear-heavier with a
    # high hitch, the flexible track may have no state with its front wheel in
    # the soil at all (a scan finds none for cg_ahead = -0.2 m, h = 0.4 m).
    c = default_case().replace(vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=height)
    r = MODELS[model](c, np.array([0.0, 0.05, 0.4]))
    assert np.all(r["tilt"] >= 0)
    assert np.all(np.abs(r["vertical_residual"]) <= 1e-9 * c.track_load)
    assert np.all(np.abs(r["weight_transfer_residual"]) <= 1e-9 * c.track_load)


# ------------------------------------------------------------------ chapter mode

@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("variant", ["default", "rear-heavy", "high hitch"])
def test_chapter_mode_is_eqs_4_17_4_19_4_20(case, model, variant):
    c = case.replace(**EQ_CASES[variant])
    r = MODELS[model](c, SLIPS, sinkage="chapter")
    tr = c.track
    Wf, Wr = wheel_loads(c, c.vehicle.tracks * r["drawbar_pull"])
    np.testing.assert_allclose(r["front_wheel_load"], Wf, rtol=0, atol=1e-11 * c.track_load)
    np.testing.assert_allclose(r["rear_wheel_load"], Wr, rtol=0, atol=1e-11 * c.track_load)
    # eq. 4.19 at the reported front load; eq. 4.20 at the rear load, which
    # sinks no less than the front until it is the larger (section 4.9)
    zf = np.array([eq_4_19(max(w, 0.0), c) for w in Wf])
    zr = np.array([eq_4_19(max(wr, wf), c) for wf, wr in zip(Wf, Wr, strict=True)])
    # the sinkages are Newton unknowns held to residual 1e-12 of the sinkage scale
    np.testing.assert_allclose(r["front_sinkage"], zf, rtol=1e-9)
    beta = np.degrees(np.arcsin((zr - zf) / tr.wheel_spacing))  # eq. 4.17
    np.testing.assert_allclose(r["tilt"], beta, rtol=1e-9, atol=1e-12)
    assert np.all(r["tilt"] >= 0)
    if model == "rigid":  # the flat contact tilts with the line of wheel centres
        np.testing.assert_allclose(r["rear_sinkage"], zf + tr.contact_length * np.sin(
            np.radians(beta)), rtol=1e-9)
    else:
        np.testing.assert_allclose(r["rear_sinkage"], zr, rtol=1e-9)
    # the residual is reported, not solved away
    np.testing.assert_allclose(r["vertical_residual"], r["vertical_force"] - c.track_load,
                               rtol=1e-12)
    assert np.all(np.abs(r["weight_transfer_residual"]) <= 1e-9 * c.track_load)


def test_chapter_numbers(case):
    # MODEL-NOTES: on a 12 kN track on Wong's sandy loam (15 %) the chapter's
    # sinkages give a vertical soil force about 7 times the load (rigid) and
    # about 2 times (flexible).  The default case is that track; measured:
    # rigid 7.2-7.9, flexible 2.07-2.12.  Checked to the order of magnitude.
    W = case.vehicle.weight
    flex = sweep(case, "flexible", sinkage="chapter")
    rigid = sweep(case, "rigid", sinkage="chapter")
    f_ratio = flex["vertical_force_N"] / W
    r_ratio = rigid["vertical_force_N"] / W
    assert np.all((f_ratio > 1.5) & (f_ratio < 3.0))
    assert np.all((r_ratio > 5.0) & (r_ratio < 10.0))
    np.testing.assert_allclose(flex["vertical_residual_N"], flex["vertical_force_N"] - W,
                               rtol=1e-12)
    # "the thrust follows it": the soil thrust passes the friction limit
    # A c_a + W tan(delta) and the drive limit caps the tractive effort
    s = case.soil
    lim = (case.track.width * rigid["contact_length_m"] * s.c_a
           + case.track_load * math.tan(math.radians(s.delta))) * case.vehicle.tracks
    assert np.any(rigid["soil_thrust_N"] > lim)
    assert np.any(rigid["drive_limited"]) and np.any(flex["drive_limited"])
    # the equilibrium mode, by contrast, carries exactly the load
    eq = sweep(case, ["rigid", "flexible"])
    np.testing.assert_allclose(eq["vertical_force_N"] / W, 1.0, atol=1e-9)


def test_chapter_mode_warns_beyond_a_quarter_diameter(case):
    # 6 kN per track on the loose soil sinks the wheels by 4.19 to between
    # D/4 and r: Bekker's small-sinkage assumption is poor, and says so
    c = case.replace(vehicle__weight="12 kN", **LOOSE)
    with pytest.warns(UserWarning, match="small-sinkage"):
        r = flexible_track(c, np.array([0.1]), sinkage="chapter")
    assert np.all(np.isfinite(r["drawbar_pull"]))
    # ... at the state it returns: the rear wheel, loaded by the weight
    # transfer, sinks past D/4 = 0.15 m but not past r
    assert c.track.wheel_radius / 2 < r["rear_sinkage"][0] < c.track.wheel_radius


def test_chapter_mode_tipping(case):
    # Chapter mode, T_0 = 9.2 kN: the chapter's sinkages give a soil thrust of
    # several times the friction limit, the drive passes 35 kN per track and
    # the drawbar pull would unload the front wheels (W_f < 0 beyond a pull of
    # W_t (1/2 + e/l) l/h = 21 kN per track): no state with both wheels on
    # the ground.  A clear error naming the slip (STYLE: "which slip and
    # why"), not NaN.
    c = case.replace(track__pretension=9219.0)
    with pytest.raises(SolverError, match="slip = "):
        rigid_track(c, np.array([0.0, 0.05]), sinkage="chapter")


# ------------------------------------------------------------------ fixed tilt

@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("mode", ["equilibrium", "chapter"])
def test_fixed_tilt_is_respected(case, model, mode):
    c = case.replace(track__tilt="2 deg")
    if model == "flexible" and mode == "equilibrium":
        # with the rear wheel 42 mm below the front one the flexible track of
        # the default case carries at least 22.9 kN per track with both wheels
        # in the soil (test_fixed_tilt_without_equilibrium): 30 kN per track
        c = c.replace(vehicle__weight="60 kN")
    r = MODELS[model](c, SLIPS, sinkage=mode)
    np.testing.assert_allclose(r["tilt"], 2.0, rtol=1e-9)
    lever = c.track.contact_length if model == "rigid" else c.track.wheel_spacing
    np.testing.assert_allclose(r["rear_sinkage"] - r["front_sinkage"],
                               lever * math.sin(math.radians(2.0)), rtol=1e-9)
    if mode == "equilibrium":  # only the level is solved
        np.testing.assert_allclose(r["vertical_residual"] / c.track_load, 0.0, atol=1e-9)
    else:  # the front sinkage is still eq. 4.19
        Wf, _ = wheel_loads(c, c.vehicle.tracks * r["drawbar_pull"])
        np.testing.assert_allclose(r["front_sinkage"], [eq_4_19(w, c) for w in Wf], rtol=1e-9)
    assert np.all(np.abs(r["weight_transfer_residual"]) <= 1e-9 * c.track_load)


def test_fixed_tilt_without_equilibrium(case):
    # default case, rear wheel held 2 deg (42 mm) below the front one: with
    # both wheels in the soil the flexible track carries no less than 22.9 kN
    # (its vertical force at z_f = 5 mm; 32.8 kN at z_f = 0.01 mm), so no
    # sinkage carries the 12 kN: a clear error naming the slip, not NaN
    c = case.replace(track__tilt="2 deg")
    with pytest.raises(SolverError, match="slip = 0"):
        flexible_track(c, np.array([0.0, 0.2]))


def test_flexible_max_sinkage_is_the_deepest_wheel(case):
    # both wheel bottoms are in contact (exit angles >= 0) and the span between
    # them bows upward, so the deepest point of the flexible profile is the
    # deeper wheel bottom.  (The Karafiath rule gives a zero rear exit angle
    # here: the bottom of the rear wheel is the end of contact.)
    for c in (case, case.replace(track__exit_rule="karafiath")):
        r = flexible_track(c, SLIPS)
        deepest = np.maximum(r["front_sinkage"], r["rear_sinkage"])
        np.testing.assert_allclose(r["max_sinkage"], deepest, rtol=1e-12)


# ------------------------------------------------------------------ closed forms

def test_rigid_level_uniform_is_wong(case):
    # centred load, no hitch height: no weight transfer, so the rigid track is
    # level with the uniform sinkage (W_t/(b L k))^(1/n), p = k z^n = W_t/(b L)
    c = case.replace(vehicle__cg_ahead=0.0, vehicle__drawbar_height=0.0)
    slips = np.array([0.01, 0.05, 0.2, 0.6, 1.0])
    r = rigid_track(c, slips)
    L, b, n = c.track.contact_length, c.track.width, c.soil.n
    z0 = (c.track_load / (b * L * k_of(c))) ** (1 / n)
    np.testing.assert_allclose(r["tilt"], 0.0, atol=1e-9)
    np.testing.assert_allclose(r["front_sinkage"], z0, rtol=1e-9)
    np.testing.assert_allclose(r["rear_sinkage"], z0, rtol=1e-9)
    # Wong's closed form; the sinkage is solved to 1e-12 of the load, and the
    # rule reaches ~2e-13 (test_profiles.py): 1e-9
    wong = np.array([wong_uniform(c, i) for i in slips])
    np.testing.assert_allclose(r["soil_thrust"], wong, rtol=1e-9)
    # eq. 4.30 written out (Bekker), per track
    re = b / ((n + 1) * k_of(c) ** (1 / n)) * (c.track_load / (b * L)) ** ((n + 1) / n)
    np.testing.assert_allclose(r["external_resistance"], re, rtol=1e-9)
    # and the uniform model of the package says the same
    u = trackcalc.models.uniform_track(c, slips)
    np.testing.assert_allclose(r["soil_thrust"], u["soil_thrust"], rtol=1e-9)


def test_rigid_n1_is_the_dynamic_trapezoid(case):
    # n = 1: Bekker's pressure is linear in sinkage, so the tilted rigid track
    # carries a straight-line pressure like the dynamic trapezoid.  k_c in
    # N/m^2 and k_phi in N/m^3 (bare SI for n = 1); k = 2.1e6 N/m^3 gives a
    # 9 mm sinkage.  A static load behind the middle (cg_ahead = -0.05 m)
    # keeps the tilt positive at every slip, so the moment is balanced (a
    # level track, which the chapter's rule imposes for a front-heavy load,
    # carries a uniform pressure instead of the trapezoid's).
    c = case.replace(soil__n=1.0, soil__k_c=5e4, soil__k_phi=2e6, vehicle__cg_ahead=-0.05)
    slips = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.6])
    df = sweep(c, ["rigid", "trapezoidal"], slips)
    rig, trap = df[df.model == "rigid"], df[df.model == "trapezoidal"]
    assert np.all(rig["tilt_deg"].to_numpy() > 0)
    # The rest is the tilt's cos and sin terms (MODEL-NOTES): the shear's
    # vertical component tau sin(beta), up to (c_a/p + tan(delta)) sin(beta)
    # ~ 1.1 % of the load at the 0.91 deg reached, is load the pressure no
    # longer carries.  Thrust and drawbar pull: within 1 % (measured 0.84 %,
    # 0.79 %).
    for col in ("tractive_effort_N", "drawbar_pull_N"):
        a, b = rig[col].to_numpy()[1:], trap[col].to_numpy()[1:]
        np.testing.assert_allclose(a, b, rtol=0.01, err_msg=col)
    # the compaction resistance goes with the square of the rear pressure,
    # which that shear (larger at the rear) lowers by about 1.4 %: measured
    # 2.9 %, bound 3.5 %.  At slip 0 both rest on static states 0.02 % apart.
    a, b = rig["external_resistance_N"].to_numpy(), trap["external_resistance_N"].to_numpy()
    np.testing.assert_allclose(a, b, rtol=0.035)
    assert a[0] == pytest.approx(b[0], rel=1e-3)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("mode", ["equilibrium", "chapter"])
@pytest.mark.parametrize("variant", ["default", "rear-heavy", "karafiath"])
def test_external_resistance_is_compaction_to_the_end_depth(case, model, mode, variant):
    # MODEL-NOTES: the net external resistance over any profile is
    # b k z_end^(n+1)/(n+1): the rear sinkage of the rigid track (eq. 4.12
    # plus the compaction to the front sinkage), the exit depth of the
    # flexible one (eq. 4.31).  Round-off of the largest term, the deepest point.
    c = case.replace(**EQ_CASES[variant])
    r = MODELS[model](c, SLIPS, sinkage=mode)
    z_end = r["rear_sinkage"] if model == "rigid" else r["exit_sinkage"]
    deepest = np.maximum(r["front_sinkage"], r["rear_sinkage"])
    if model == "flexible":
        assert np.all(z_end > 0) and np.all(z_end <= deepest + 1e-15)  # m, round-off
    scale = compaction(deepest, c)
    np.testing.assert_allclose(r["external_resistance"], compaction(z_end, c), rtol=0,
                               atol=1e-12 * np.max(scale))


# ------------------------------------------------------------------ properties

soil_and_load = {
    "K": st.floats(0.005, 0.1),
    "c_a": st.floats(0.0, 5e3),
    "delta": st.floats(15.0, 40.0),
    "cg_ahead": st.floats(-0.1, 0.1),  # (see test_tilt_never_negative_and_balanced)
    "height": st.floats(0.0, 0.4),
    "model": st.sampled_from(["rigid", "flexible"]),
}


@SETTINGS
@given(**soil_and_load)
def test_thrust_monotone_and_bounded(K, c_a, delta, cg_ahead, height, model):
    c = default_case().replace(soil__K=K, soil__c_a=c_a, soil__delta=delta,
                               vehicle__cg_ahead=cg_ahead, vehicle__drawbar_height=height)
    slips = np.array([0.0, 0.01, 0.05, 0.1, 0.25, 0.5, 1.0])
    r = MODELS[model](c, slips)
    F = r["soil_thrust"]
    assert np.all(F >= 0)
    assert np.all(np.diff(F) >= -1e-9 * c.track_load)
    # Equilibrium mode: W_t = b int (p cos + tau sin) dl, so the thrust
    # b int (c_a + p tan d)(1 - e^(-j/K)) cos dl is at most
    # A c_a + tan d (W_t - b int tau sin dl), which is A c_a + W_t tan d or
    # less while the shear's net vertical part is upward (as on these
    # profiles, where the descending entry arcs carry most of the shear).
    # Relative 1e-9: the solver's vertical residual.
    assert np.all(F <= friction_limit(c, r) * (1 + 1e-9))
    assert np.all(r["tractive_effort"] <= F + 1e-9)


@SETTINGS
@given(t_lo=st.floats(200.0, 1500.0), factor=st.floats(1.0, 3.5),
       model=st.sampled_from(["rigid", "flexible"]), mode=st.sampled_from(["equilibrium",
                                                                             "chapter"]))
def test_more_pretension_never_lowers_the_drawbar_pull(t_lo, factor, model, mode):
    # T_0 up to 5.25 kN: a drive limit T_0 (exp(mu pi) - 1) up to 20 kN per
    # track, below the pull of 21 kN that unloads the front wheels
    # (test_chapter_mode_tipping covers more)
    slips = np.array([0.0, 0.05, 0.3])
    lo = MODELS[model](default_case().replace(track__pretension=t_lo), slips, sinkage=mode)
    hi = MODELS[model](default_case().replace(track__pretension=t_lo * factor), slips,
                       sinkage=mode)
    # the solver's tolerance, relative to the load
    assert np.all(hi["drawbar_pull"] >= lo["drawbar_pull"] - 1e-9 * 12e3)
    assert np.all(hi["tractive_effort"] >= lo["tractive_effort"] - 1e-9 * 12e3)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("mode", ["equilibrium", "chapter"])
def test_refined_discretisation_changes_nothing(case, model, mode, monkeypatch):
    # four more geometric panels on every segment's rule
    slips = np.array([0.0, 0.01, 0.1, 0.5, 1.0])
    base = MODELS[model](case, slips, sinkage=mode)

    def finer(c, length, both=False):
        return graded_rule(grading_levels(length / c.soil.K) + 4, c.soil.n, both=both)

    monkeypatch.setattr(trackcalc.models.wheeled, "_profile_rule", finer)
    fine = MODELS[model](case, slips, sinkage=mode)
    # the brief's bound is 1e-6; measured: below 1e-9 (the profiles'
    # quadrature is at 1e-10 where z^n is nearly singular at the front end)
    for key in ("soil_thrust", "external_resistance", "drawbar_pull", "vertical_force",
                "front_sinkage", "rear_sinkage", "tilt"):
        scale = np.max(np.abs(base[key])) + 1e-300
        np.testing.assert_allclose(fine[key], base[key], rtol=1e-6, atol=1e-6 * scale,
                                   err_msg=key)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_batch_equals_single_slips(case, model):
    # the solver starts each slip from an interpolant of a few coarse ones;
    # the answer must not depend on the batch
    slips = np.array([0.0, 0.03, 0.1, 0.35, 0.8])
    batch = MODELS[model](case, slips)
    for k, i in enumerate(slips):
        one = MODELS[model](case, np.array([i]))
        for key in ("drawbar_pull", "front_sinkage", "rear_sinkage", "soil_thrust"):
            assert one[key][0] == pytest.approx(batch[key][k], rel=1e-9, abs=1e-12), key


def test_exit_rules_at_model_level(case):
    r = flexible_track(case.replace(track__exit_rule="okello", track__okello_C=0.5),
                       np.array([0.1, 0.4]))
    np.testing.assert_allclose(r["exit_angle_rear"], 0.5 * r["entry_angle_front"], rtol=1e-14)
    np.testing.assert_allclose(r["exit_angle_front"], r["entry_angle_front"] / 3, rtol=1e-14)
    # the front entry angle is eq. 4.13 at the solved front sinkage
    np.testing.assert_allclose(
        r["entry_angle_front"],
        np.degrees(np.arccos(1 - r["front_sinkage"] / case.track.wheel_radius)), rtol=1e-13)
    k = flexible_track(case.replace(track__exit_rule="karafiath"), np.array([0.1]))
    a1 = float(k["entry_angle_front"][0])
    assert float(k["exit_angle_front"][0]) == pytest.approx(
        10.0 if a1 >= 30 else max(0.0, 10 - (30 - a1) / 2), abs=1e-12)


def flexible_equilibrium(case, slip, zf_bracket):
    """The flexible track's equilibrium by nested bracketed roots (public functions only).

    For a front sinkage z_f, the rear sinkage that carries W_t (brentq);
    then the z_f at which the centre of the vertical force sits at the load
    centre (l/2 - e) cos(beta) + F_h h / W_t, F_h the drawbar pull of that
    very state (so the weight transfer is consistent by construction).
    """
    s, tr, v = case.soil, case.track, case.vehicle
    k, n, b, Wt = k_of(case), s.n, tr.width, case.track_load
    rule = graded_rule(grading_levels(0.5 * math.pi * tr.wheel_radius / s.K), n)
    limit = tr.pretension * math.expm1(tr.drive_friction * math.radians(tr.wrap_angle))

    def state(zf, zr):
        prof = flexible_profile(np.array([zf]), np.array([zr]), tr.wheel_radius,
                                tr.wheel_spacing, rule, tr.exit_rule, tr.exit_ratio, tr.okello_C)
        p = k * np.maximum(prof.z, 0.0) ** n
        f = integrate_contact_stresses(prof.l, prof.x, prof.theta, prof.w, p, slip, s.c_a,
                                       s.delta, s.K, b, pressure_weights=prof.wp)
        thrust = min(float(f.thrust[0]), limit)
        pull = thrust * (1 - tr.internal_loss) - float(f.resistance[0])
        x_cp = float(prof.x_origin[0]) + float(f.moment[0]) / float(f.vertical[0])
        return float(f.vertical[0]), x_cp, pull

    def rear(zf):
        return brentq(lambda zr: state(zf, zr)[0] - Wt, zf, 0.1, xtol=1e-14)

    def moment(zf):
        zr = rear(zf)
        _, x_cp, pull = state(zf, zr)
        beta = math.asin((zr - zf) / tr.wheel_spacing)
        return x_cp - ((0.5 * tr.wheel_spacing - v.cg_ahead) * math.cos(beta)
                       + pull * v.drawbar_height / Wt)

    zf = brentq(moment, *zf_bracket, xtol=1e-14)
    return zf, rear(zf), state(zf, rear(zf))[2]


@pytest.mark.parametrize("height", [0.45, 0.5])
@pytest.mark.parametrize("slip", [0.05, 0.4])
def test_flexible_equilibrium_with_a_higher_hitch(case, height, slip):
    # The default case with the hitch at 0.45 m (a control: the model and the
    # nested solve agree to 1e-9) and at 0.5 m.  For 0.5 m a scan of z_f from
    # 0.01 mm to 50 mm with the nested solve finds one equilibrium at each
    # slip (z_f = 13.61 mm, z_r = 22.38 mm at 5 % slip; 11.51 mm and 23.91 mm
    # at 40 %), continuing those of the 0.45 m hitch.  The model must find it.
    c = case.replace(vehicle__drawbar_height=height)
    zf, zr, pull = flexible_equilibrium(c, slip, (0.009, 0.016))
    r = flexible_track(c, np.array([slip]))
    # the nested solve is converged to ~1e-12 m; the model's Newton to 1e-9
    # of the load, i.e. ~1e-9 of the sinkage
    assert r["front_sinkage"][0] == pytest.approx(zf, rel=1e-6)
    assert r["rear_sinkage"][0] == pytest.approx(zr, rel=1e-6)
    assert r["drawbar_pull"][0] == pytest.approx(pull, rel=1e-6)


def test_flexible_high_hitch_has_an_equilibrium(case):
    # centred load, hitch at 0.75 m, 40 % slip: the nested solve finds an
    # equilibrium (z_f = 3.754 mm, z_r = 25.57 mm, drawbar pull 5999 N per
    # track); the model raises SolverError instead
    c = case.replace(vehicle__cg_ahead=0.0, vehicle__drawbar_height=0.75)
    zf, zr, _ = flexible_equilibrium(c, 0.4, (0.003, 0.01))
    assert zf == pytest.approx(3.754e-3, rel=1e-3) and zr == pytest.approx(25.57e-3, rel=1e-3)
    r = flexible_track(c, np.array([0.1, 0.4]))
    np.testing.assert_allclose(r["vertical_residual"] / c.track_load, 0.0, atol=1e-9)
    assert np.all(np.abs(r["weight_transfer_residual"]) <= 1e-9 * c.track_load)


def test_flexible_sweep_stays_on_one_equilibrium():
    # Found by test_thrust_monotone_and_bounded.  Here the flexible track has
    # two equilibria near 50 % slip (front sinkage about 1.1 mm and 2.8 mm);
    # the sweep jumps to the shallow one for slips 0.45-0.55 and back, so the
    # thrust rises 6 % and falls again.  Thrust must not decrease with slip.
    c = default_case().replace(soil__K=0.09375989532197987, soil__c_a=2513.0,
                               soil__delta=32.0, vehicle__cg_ahead=-0.125,
                               vehicle__drawbar_height=0.5)
    slips = np.linspace(0.0, 1.0, 21)
    r = flexible_track(c, slips)
    np.testing.assert_allclose(r["vertical_residual"] / c.track_load, 0.0, atol=1e-9)
    assert np.all(np.diff(r["soil_thrust"]) >= -1e-9 * c.track_load)


# ------------------------------------------------------------------ named failures

@pytest.mark.parametrize("mode", ["equilibrium", "chapter"])
@pytest.mark.parametrize("spacing", [0.05, 0.1])
def test_wheels_too_close_is_a_named_error(case, mode, spacing):
    # 0.3 m wheels with centres 0.05-0.1 m apart: the chord of eq. 4.15 is
    # negative at every sinkage; the error must say so, not just that the
    # solver found no state
    with pytest.raises(InputError, match=r"\[track\] wheel_spacing = .* too close"):
        case.replace(track__wheel_spacing=spacing)  # for every model: the wheels overlap
    c = dataclasses.replace(case, track=dataclasses.replace(case.track, wheel_spacing=spacing))
    with pytest.raises(TrackcalcError, match="too close"):  # a Case made without the check
        flexible_track(c, np.array([0.1]), sinkage=mode)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_sinkage_deeper_than_the_wheel_is_a_named_error(case, model):
    # chapter mode on the loose soil: eq. 4.19 sinks the 0.3 m wheels by
    # 0.36 m under 7 kN
    c = case.replace(**LOOSE)
    assert eq_4_19(7e3, c) > c.track.wheel_radius
    with pytest.raises(InputError, match="deeper than the wheel radius"):
        MODELS[model](c, np.array([0.1]), sinkage="chapter")
    with pytest.raises(InputError, match="deeper than the wheel radius"):
        sweep(c, model, [0.0, 0.1], sinkage="chapter")


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("weight", ["24 kN", "14 kN"])
def test_equilibrium_mode_does_not_need_eq_4_19(case, model, weight):
    # The equilibrium mode solves the sinkages from force and moment balance;
    # eq. 4.19 plays no part in it (MODEL-NOTES).  On the loose soil with the
    # default 24 kN the rigid track's uniform sinkage is (W_t/(b L k))^(1/n)
    # = 11 mm and the flexible track carries 12 kN at a sinkage below 0.1 m
    # < r (its vertical force at z_f = z_r = 0.1 m is 15.8 kN): both exist,
    # so the mode must solve, whatever 4.19 would have said (it sinks the
    # front wheel 0.36 m, deeper than r).  With 14 kN 4.19 gives 0.17 m, past
    # D/4: the equilibrium mode must not warn about it either (pytest turns
    # warnings into errors).
    c = case.replace(vehicle__weight=weight, **LOOSE)
    r = MODELS[model](c, np.array([0.1]), sinkage="equilibrium")
    np.testing.assert_allclose(r["vertical_residual"] / c.track_load, 0.0, atol=1e-9)
    assert np.all(r["max_sinkage"] < c.track.wheel_radius)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize("mode", ["equilibrium", "chapter"])
@pytest.mark.parametrize("n", [3.0, 3.5])
def test_n_at_least_3_is_a_named_error(case, model, mode, n):
    # the factor 3 - n of eq. 4.19; bare k_c, k_phi take the units of this n
    c = case.replace(soil__n=n, soil__k_c=5e3, soil__k_phi=1e9)
    with pytest.raises(InputError, match=rf"^\[soil\] n \(the {model} track, eq\. 4\.19\) = "
                       r"3(\.5)? is outside the valid range \(0, 3\)"):
        MODELS[model](c, np.array([0.1]), sinkage=mode)


def test_errors_are_trackcalc_errors():
    assert issubclass(InputError, TrackcalcError) and issubclass(SolverError, TrackcalcError)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_slips_in_any_order_and_repeated_give_the_sorted_results(model):
    """The wheeled solves interpolate their starts in slip (Pchip needs increasing
    slips): 50 slips in random order with repeats, as measured records give them,
    must give each slip's result as the sorted, distinct sweep does, bit for bit."""
    case = default_case()
    slip = np.random.default_rng(5).uniform(0.005, 0.6, 50)
    slip[3] = slip[7]
    slip[10] = slip[11] = 0.2
    mixed = sweep(case, model, slip)
    u = np.unique(slip)
    ref = sweep(case, model, u).set_index("slip")
    # solve_wheeled solves exactly np.unique(slip) and puts the rows back: the same code on
    # the same arrays, so bit for bit is what the code guarantees
    for col in ("drawbar_pull_N", "tractive_effort_N", "max_sinkage_m", "tilt_deg"):
        np.testing.assert_array_equal(mixed[col].to_numpy(), ref.loc[slip, col].to_numpy())


# ------------------------------------------------------------------ values the solve cannot take

@pytest.mark.parametrize("model, changes, words", [
    # issue 17: a singular Jacobian (numpy's LinAlgError) in the rigid Newton
    ("rigid", {"soil__c_a": 1e30}, "rigid track (equilibrium sinkage): no equilibrium found"),
    # a bracket without a change of sign (scipy's ValueError) in the flexible start
    ("flexible", {"soil__c_a": 1e30}, "no level sinkage of the wheels carries the load 12000 N"),
    # numpy's overflow RuntimeWarnings before the error (warnings are errors in this suite)
    ("flexible", {"track__wheel_spacing": 1e308}, "vertical force on the wheels is not a finite"),
])
def test_absurd_values_end_in_one_solver_error(case, model, changes, words):
    bad = case.replace(**changes)
    with pytest.raises(SolverError) as info:
        sweep(bad, model, [0.0, 0.1, 0.3])
    msg = str(info.value)
    assert words in msg and "\n" not in msg


def test_the_stiff_clays_solve_on_their_tiny_sinkages(case):
    # the sinkage scale of the residuals and difference steps is the start's own sinkage:
    # with the old floor of 1 um the rigid track on Wong's WES heavy clay (25 %, static
    # sinkage 2.4e-15 m) had difference steps 40 times its sinkage and did not converge
    clay = case.replace(soil__n=0.13, soil__k_c=12.7e3, soil__k_phi=1555.95e3)
    with pytest.warns(trackcalc.PlausibilityWarning, match="barely sinks"):
        df = sweep(clay, "rigid", [0.0, 0.1, 0.3, 0.6])
    assert (df["vertical_residual_N"].abs() <= 1e-9 * clay.track_load).all()
    assert (df["max_sinkage_m"] < 1e-13).all() and (df["max_sinkage_m"] > 0).all()
    # a level track at zero slip: the uniform pressure of the flat model, to round-off
    with pytest.warns(trackcalc.PlausibilityWarning, match="barely sinks"):
        flat = sweep(clay, "uniform", [0.0])
    assert df["front_sinkage_m"].iloc[0] == pytest.approx(flat["max_sinkage_m"].iloc[0],
                                                         rel=1e-9)
