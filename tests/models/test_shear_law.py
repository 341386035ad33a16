"""Tests of the track's shear law (``[track] shear``) and of Wong's internal resistance.

``shear = "soil"`` puts the soil's own Mohr–Coulomb line c + p tan(phi) in
place of the rubber friction c_a + p tan(delta) (docs/model.md, D31);
``internal_resistance_rule = "wong"`` replaces the chapter's fraction by Wong's
``R_in [N] = W [t] (222 + 3 V [km/h])`` for the vehicle (D32).  The
references are written out here from those formulas, not taken from trackcalc.
"""

import math
import tomllib

import numpy as np
import pytest

from trackcalc import InputError, contact_profile, default_case, sweep
from trackcalc.core.errors import CaseFileError
from trackcalc.equations.drive import wong_running_gear_resistance
from trackcalc.iotools.casefile import parse_case
from trackcalc.models import MODELS
from trackcalc.models.case import track_shear

MODEL_NAMES = ["uniform", "trapezoidal", "rigid", "flexible"]


def soil_case(**changes):
    """The default case with the soil's shear law, no drive limit, no internal loss."""
    return default_case().replace(track__shear="soil", track__pretension="1e9 N",
                                  track__internal_loss=0.0, **changes)


def wong_closed_form(b, L, c, phi_deg, Wt, K, i):
    """Wong's uniform thrust of one track: (b L c + W_t tan phi)[1 - K/(iL)(1 - e^(-iL/K))]."""
    lam = i * L / K
    return (b * L * c + Wt * math.tan(math.radians(phi_deg))) * (
        1.0 - (-math.expm1(-lam)) / lam)


# --------------------------------------------------------------------------- shear = "soil"


@pytest.mark.parametrize("slip", [0.01, 0.05, 0.2, 0.6, 1.0])
def test_soil_shear_reproduces_wongs_uniform_closed_form(slip):
    case = soil_case()
    s, tr = case.soil, case.track
    got = MODELS["uniform"](case, [slip])["tractive_effort"][0]
    want = wong_closed_form(tr.width, tr.contact_length, s.c, s.phi, case.track_load, s.K, slip)
    # Gauss-Legendre panels are exact to round-off on this integrand (docs/model.md, D20);
    # expm1 keeps the closed form free of cancellation at these iL/K (0.6 to 60)
    assert got == pytest.approx(want, rel=1e-12)
    # and the drawbar pull is F - R_e exactly (no drive limit, no internal loss)
    r = MODELS["uniform"](case, [slip])
    assert r["drawbar_pull"][0] == pytest.approx(got - r["external_resistance"][0], rel=1e-15)


def test_soil_shear_from_a_case_file_is_the_same_case(case_file):
    path = case_file(replacements=[('sinkage = "equilibrium"',
                                    'sinkage = "equilibrium"\nshear = "soil"')])
    case = parse_case(tomllib.loads(path.read_text("utf-8")), origin=str(path))
    assert case.track.shear == "soil"
    # the case file's own numbers, parsed and passed on without arithmetic: exact
    assert case.shear_law == (case.shear_law.law, 2590.0, 31.1, ("c", "phi"))
    assert case.shear_law.law == "soil"


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_soil_shear_acts_in_every_model(model):
    rubber, soil = default_case(), default_case().replace(track__shear="soil")
    i = np.array([0.05, 0.3])
    a = MODELS[model](rubber, i)["soil_thrust"]
    b = MODELS[model](soil, i)["soil_thrust"]
    assert np.all(np.isfinite(b)) and not np.allclose(a, b)
    # the limit at full slip is the friction limit of the line in use (flat contact)
    if model == "uniform":
        s, tr = soil.soil, soil.track
        full = MODELS[model](soil, [1.0])["soil_thrust"][0]
        limit = tr.width * tr.contact_length * s.c + soil.track_load * math.tan(
            math.radians(s.phi))
        assert full < limit and full == pytest.approx(limit, rel=0.02)


def test_soil_shear_changes_with_c_and_phi_and_not_with_c_a():
    case = default_case().replace(track__shear="soil")
    i = np.array([0.2])
    base = MODELS["trapezoidal"](case, i)["tractive_effort"][0]
    # exact: with shear = "soil" c_a enters no operation, so the same code runs on the same
    # numbers in this process, and bit equality is what shows that c_a is not used
    assert MODELS["trapezoidal"](case.replace(soil__c_a="9 kPa"), i)["tractive_effort"][0] == base
    assert MODELS["trapezoidal"](case.replace(soil__c="5 kPa"), i)["tractive_effort"][0] > base
    assert MODELS["trapezoidal"](case.replace(soil__phi=20.0), i)["tractive_effort"][0] < base


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_contact_profile_uses_the_soil_line(model):
    case = default_case().replace(track__shear="soil")
    s = case.soil
    prof = contact_profile(case, model, 0.2)
    p, j = prof["pressure_Pa"].to_numpy(), prof["shear_displacement_m"].to_numpy()
    want = (s.c + p * math.tan(math.radians(s.phi))) * -np.expm1(-j / s.K)
    np.testing.assert_allclose(prof["shear_stress_Pa"].to_numpy(), want, rtol=1e-14, atol=0)


@pytest.mark.parametrize("remove, missing", [(["c ="], "[soil] c."), (["phi ="], "[soil] phi."),
                                             (["c =", "phi ="], "[soil] c and [soil] phi.")])
def test_soil_shear_without_c_or_phi_is_an_input_error_naming_both(case_file, remove, missing):
    path = case_file(replacements=[('sinkage = "equilibrium"',
                                    'sinkage = "equilibrium"\nshear = "soil"')], remove=remove)
    with pytest.raises(CaseFileError) as err:
        parse_case(tomllib.loads(path.read_text("utf-8")), origin="case.toml")
    msg = str(err.value)
    assert msg.startswith("case.toml: [track] shear = 'soil' needs [soil] c and [soil] phi")
    assert f"missing: {missing}" in msg and "Table 4.1" in msg


def test_shear_choice_outside_its_list_names_the_choices():
    with pytest.raises(InputError, match=r"\[track\] shear = 'steel' is not one of rubber, soil"):
        default_case().replace(track__shear="steel")


def test_rubber_is_the_default_and_the_shear_law_is_c_a_delta():
    case = default_case()
    assert case.track.shear == "rubber"
    # the default case's c_a and delta, passed on without arithmetic: exact
    assert track_shear(case.soil, case.track) == ("rubber", 2690.0, 29.9, ("c_a", "delta"))
    assert "shear" not in case.summary()
    assert "shear = soil" in case.replace(track__shear="soil").summary()


# Values of the default case's sweep computed by the code before the shear law and the
# internal-resistance rule existed (commit 4c69cb7): (model, slip, tractive effort [N],
# drawbar pull [N], tractive efficiency [-]).  The choices must leave them unchanged: to
# 1e-12 relative, since another processor (AVX2 against AVX-512) rounds numpy's exp, pow and
# sums differently in the last bits (15914.723369354735 against ...731 for rigid at 0.15).
BEFORE = [
    ('uniform', 0.025, 8209.26865847007, 7943.784002747825, 0.9434688673135191),
    ('uniform', 0.15, 15136.7775796907, 14663.467656331837, 0.8234214608930486),
    ('uniform', 0.6, 16555.595087443417, 16039.720638851972, 0.3875359491249527),
    ('trapezoidal', 0.025, 8459.617162570688, 8179.128281830937, 0.9426726909190115),
    ('trapezoidal', 0.15, 15879.621350726233, 15340.995453327636, 0.8211685812478224),
    ('trapezoidal', 0.6, 16802.528493651836, 16230.546692648746, 0.3863834350593319),
    ('rigid', 0.025, 8458.72944045415, 8178.452534577597, 0.942693731646893),
    ('rigid', 0.15, 15914.723369354731, 15379.540230594606, 0.8214160493155621),
    ('rigid', 0.6, 16811.87206704737, 16245.415870703484, 0.3865224718797573),
    ('flexible', 0.025, 6742.706536579229, 5551.884329348464, 0.8028062902854689),
    ('flexible', 0.15, 11352.1577515911, 9901.766912494586, 0.7414010675143019),
    ('flexible', 0.6, 13668.021605135576, 12083.149967321777, 0.3536181114253345),
]


@pytest.mark.parametrize("explicit", [False, True])
def test_rubber_and_fraction_results_are_unchanged(explicit):
    case = default_case()
    if explicit:
        case = case.replace(track__shear="rubber", track__internal_resistance_rule="fraction")
    df = sweep(case, MODEL_NAMES)
    for model, slip, Ft, Fh, eta in BEFORE:
        row = df[(df["model"] == model) & np.isclose(df["slip"], slip, rtol=1e-12, atol=0)]
        assert len(row) == 1, (model, slip)
        got = row.iloc[0][["tractive_effort_N", "drawbar_pull_N", "tractive_efficiency"]]
        assert got.tolist() == pytest.approx([Ft, Fh, eta], rel=1e-12), (model, slip)


# --------------------------------------------------------------------------- Wong's R_in


def test_wong_running_gear_resistance_is_the_formula():
    W, V = 24e3, 12 / 3.6  # 24 kN (2.447 t) at 12 km/h
    want = (24e3 / 9.80665 / 1000) * (222 + 3 * 12)
    assert float(wong_running_gear_resistance(W, V)) == pytest.approx(want, rel=1e-15)
    # vectorised, and zero speed leaves the 222 N per tonne
    got = wong_running_gear_resistance(np.array([9.80665e3, 2 * 9.80665e3]), 0.0)
    np.testing.assert_allclose(got, [222.0, 444.0], rtol=1e-15)
    with pytest.raises(InputError, match="speed = -1 m/s is outside"):
        wong_running_gear_resistance(W, -1.0)


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_wong_internal_resistance_in_every_model(model):
    case = default_case().replace(track__internal_resistance_rule="wong", vehicle__speed="12 km/h")
    assert case.vehicle.speed == pytest.approx(12 / 3.6, rel=1e-15)
    df = sweep(case, [model], [0.0, 0.1, 0.3])
    R_in = (24e3 / 9.80665 / 1000) * (222 + 3 * 12)  # vehicle, both tracks [N]
    np.testing.assert_allclose(df["internal_resistance_N"], R_in, rtol=1e-14)
    Ft, Re = df["tractive_effort_N"], df["external_resistance_N"]
    np.testing.assert_allclose(df["drawbar_pull_N"], Ft - Re - R_in, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(df["motion_resistance_N"], Re + R_in, rtol=1e-14)
    eta = np.where(df["drawbar_pull_N"] > 0, df["drawbar_pull_N"] / Ft * (1 - df["slip"]), 0.0)
    np.testing.assert_allclose(df["tractive_efficiency"], eta, rtol=1e-13, atol=0)
    if model == "trapezoidal":  # the weight transfer is solved with the fixed R_i
        assert np.max(np.abs(df["weight_transfer_residual_N"])) < 1e-6


def test_wong_needs_a_speed(case_file):
    path = case_file(replacements=[('sinkage = "equilibrium"',
                                    'sinkage = "equilibrium"\ninternal_resistance_rule = "wong"')])
    with pytest.raises(CaseFileError, match=r"internal_resistance_rule = 'wong' needs \[vehicle\] "
                                            r"speed .*valid range \[0, inf\) m/s"):
        parse_case(tomllib.loads(path.read_text("utf-8")), origin="case.toml")
    with pytest.raises(InputError, match=r"needs \[vehicle\] speed"):
        default_case().replace(track__internal_resistance_rule="wong")
    with pytest.raises(InputError, match=r"\[vehicle\] speed = -3 is outside the valid range"):
        default_case().replace(vehicle__speed=-3)


def test_speed_in_km_h_from_a_case_file(case_file):
    path = case_file(replacements=[
        ('sinkage = "equilibrium"', 'sinkage = "equilibrium"\ninternal_resistance_rule = "wong"'),
        ("[vehicle]", '[vehicle]\nspeed = "7.2 km/h"')])
    case = parse_case(tomllib.loads(path.read_text("utf-8")), origin="case.toml")
    assert case.vehicle.speed == pytest.approx(2.0, rel=1e-15)
    assert "V = 7.2 km/h" in case.summary() and "internal_resistance_rule = wong" in case.summary()


def test_the_new_keys_round_trip_through_the_case_tables():
    """Case.to_dict (what the TOML writers start from) gives back the same case."""
    case = default_case().replace(track__shear="soil", track__internal_resistance_rule="wong",
                                  vehicle__speed="12 km/h")
    back = parse_case(case.to_dict())
    # to_dict hands over the floats themselves and parse_case keeps them: exact
    assert (back.soil, back.vehicle, back.track) == (case.soil, case.vehicle, case.track)
    assert "speed" not in default_case().to_dict()["vehicle"]  # optional, left out when unset


def test_the_stress_plot_lines_use_the_cases_shear_law():
    """contact_line_data extends the node values to the ends of the contact with the
    case's own law: with shear = "soil" the end stress is (c + p tan phi)(1 - e^(-j/K))
    at the end's pressure and displacement, not the rubber's."""
    from trackcalc.ui.plotting import contact_line_data

    case = default_case().replace(track__shear="soil")
    d = contact_line_data(case, "trapezoidal", 0.2)
    prof = contact_profile(case, "trapezoidal", 0.2)
    s = case.soil
    # the rear end of the loaded contact: the last node's neighbourhood, extrapolated
    p_end, t_end = d["pressure"][-3], d["shear_stress"][-3]
    j_end = 0.2 * float(prof["weight_m"].sum())  # flat contact: j = i x at its rear end
    expected = (s.c + 1e3 * p_end * math.tan(math.radians(s.phi))) * (
        1 - math.exp(-j_end / s.K)) / 1e3
    assert t_end == pytest.approx(expected, rel=1e-9)
    rubber = (s.c_a + 1e3 * p_end * math.tan(math.radians(s.delta))) * (
        1 - math.exp(-j_end / s.K)) / 1e3
    assert abs(t_end - rubber) > 1e-3
