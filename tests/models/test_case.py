"""Case files: reading, unit conversion, and every bad input named clearly."""

import subprocess
import sys
import tomllib

import numpy as np
import pytest
from isolation import loaded_modules  # tests/isolation.py

from trackcalc import CaseFileError, InputError, default_case_text, load_case, parse_case
from trackcalc.core.parameters import MODEL_NAMES, PARAMETERS
from trackcalc.core.units import to_si
from trackcalc.models.case import Case, Soil, Track, Vehicle


def test_default_case_values_are_si(case):
    # Table 4.1 at 21.6 % water content and Wong's sandy loam (LLL, 15 %).  Values given
    # with a unit are converted (a multiplication): to round-off; degrees pass as given
    assert case.soil.c_a == pytest.approx(2690.0, rel=1e-14)
    assert case.soil.delta == 29.9
    assert case.soil.k_c == pytest.approx(5270.0, rel=1e-14)
    assert case.soil.k_phi == pytest.approx(1515040.0, rel=1e-14)
    assert case.soil.K == pytest.approx(0.025, rel=1e-14)
    assert case.vehicle.weight == pytest.approx(24000.0, rel=1e-14)
    assert case.track.width == pytest.approx(0.4, rel=1e-14)
    assert case.track_load == pytest.approx(12000.0, rel=1e-14)
    np.testing.assert_allclose(case.run.slip, np.linspace(0, 0.6, 25))


def test_load_case_equals_default(case, case_file):
    # the same text through the same parser: the same floats, exactly
    assert load_case(case_file()) == Case(
        **{**case.__dict__, "origin": str(case_file())})


@pytest.mark.parametrize(
    "text, kind, n, expected",
    [
        ("2.69 kPa", "pressure", None, 2690.0),
        ("635 mm", "length", None, 0.635),
        ("28 deg", "angle", None, 28.0),
        ("0.5 rad", "angle", None, np.degrees(0.5)),
        ("12 kN", "force", None, 12000.0),
        ("3 %", "dimensionless", None, 0.03),
        ("5.27 kN/m^1.7", "bekker_kc", 0.7, 5270.0),
        ("5.27 kN/m^(n+1)", "bekker_kc", 0.7, 5270.0),
        ("1515.04 kN/m^(n+2)", "bekker_kphi", 0.7, 1515040.0),
        # 1 lbf/in^2 = 6894.757293168 Pa (exact by definition of the pound and inch)
        ("1 psi", "pressure", None, 6894.757293168361),
        (2.5, "length", None, 2.5),
        ("2.5", "length", None, 2.5),
    ],
)
def test_unit_strings(text, kind, n, expected):
    assert to_si(text, kind, "x", n=n) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "text, kind, n, match",
    [
        ("2.69 blargs", "pressure", None, "not a number with a known unit"),
        ("2.69 m", "pressure", None, "expected Pa"),
        ("5.27 kN/m^2", "bekker_kc", 0.7, "expected N/m\\^1.7"),
        ("abc", "length", None, "not a number"),
    ],
)
def test_bad_unit_strings(text, kind, n, match):
    with pytest.raises(InputError, match=match):
        to_si(text, kind, "[soil] x", n=n)


BAD_VALUES = [
    # (line to replace, replacement, words the message must contain)
    ('width = "400 mm"', 'width = "-400 mm"', ["[track] width", "-400 mm", "(0, inf)"]),
    ('contact_length = "1.5 m"', "contact_length = 0", ["[track] contact_length", "(0, inf)"]),
    ('K = "25 mm" ', "K = 0 ", ["[soil] K", "= 0", "(0, inf) m"]),
    ('K = "25 mm" ', 'K = "-2 cm" ', ["[soil] K", "-2 cm"]),
    ("n = 0.7 ", "n = 0 ", ["[soil] n", "(0, inf)"]),
    ("n = 0.7 ", "n = -0.5 ", ["[soil] n", "-0.5"]),
    ('delta = "29.9 deg"', 'delta = "90 deg"', ["[soil] delta", "90 deg", "[0, 90) deg"]),
    ('delta = "29.9 deg"', "delta = -1", ["[soil] delta", "-1", "[0, 90)"]),
    ('c_a = "2.69 kPa"', 'c_a = "-1 kPa"', ["[soil] c_a", "-1 kPa", "[0, inf) Pa"]),
    ('c_a = "2.69 kPa"', 'c_a = "two"', ["[soil] c_a", "'two'", "not a number"]),
    ('c_a = "2.69 kPa"', 'c_a = "2.69 kPaa"', ["[soil] c_a", "2.69 kPaa"]),
    ('c_a = "2.69 kPa"', 'c_a = "2.69 m"', ["[soil] c_a", "expected Pa"]),
    ('c_a = "2.69 kPa"', "c_a = true", ["[soil] c_a", "True", "not a number"]),
    ('weight = "24 kN"', 'weight = "0 kN"', ["[vehicle] weight", "(0, inf) N"]),
    ("tracks = 2", "tracks = 0", ["[vehicle] tracks", "0"]),
    ("tracks = 2", "tracks = 1.5", ["[vehicle] tracks", "whole number"]),
    ('cg_ahead = "100 mm"', 'cg_ahead = "0.8 m"', ["[vehicle] cg_ahead", "0.8 m",
                                                   "beyond the contact", "(-0.75, 0.75) m"]),
    ('cg_ahead = "100 mm"', 'cg_ahead = "-0.75 m"', ["[vehicle] cg_ahead", "-0.75"]),
    ('drawbar_height = "400 mm"', "drawbar_height = -0.1", ["[vehicle] drawbar_height"]),
    ("internal_loss = 0.03", "internal_loss = 1.2", ["[track] internal_loss", "[0, 1)"]),
    ('wrap_angle = "180 deg"', 'wrap_angle = "400 deg"', ["[track] wrap_angle", "(0, 360]"]),
    ("drive_friction = 0.5", "drive_friction = 0", ["[track] drive_friction", "(0, inf)"]),
    ('pretension = "2.5 kN"', 'pretension = "-1 kN"', ["[track] pretension", "[0, inf) N"]),
    ('k_phi = "1515.04 kN/m^(n+2)"', 'k_phi = "-1515.04 kN/m^(n+2)"',
     ["k_c/width + k_phi", "must be > 0"]),
    ("slip = { start = 0.0, stop = 0.6, num = 25 }",
     "slip = { start = 0.0, stop = 1.5, num = 25 }",
     ["[run] slip.stop", "1.5", "[0, 1]"]),
    ("slip = { start = 0.0, stop = 0.6, num = 25 }",
     "slip = { start = -0.1, stop = 0.6, num = 25 }",
     ["[run] slip.start", "-0.1", "[0, 1]"]),
    ("slip = { start = 0.0, stop = 0.6, num = 25 }", "slip = { start = 0.5, stop = 0.2, num = 5 }",
     ["slip.stop", "below"]),
    ("slip = { start = 0.0, stop = 0.6, num = 25 }", "slip = { start = 0.0, stop = 0.6, num = 0 }",
     ["slip.num", "whole number"]),
    ('models = ["uniform", "trapezoidal", "rigid", "flexible"]', 'models = ["uniform", "bogus"]',
     ["[run] models", "'bogus'", "uniform, trapezoidal, multipeak, rigid, flexible"]),
    ("c_a = ", "c_aa = ", ["unknown key [soil] c_aa"]),
    ("[run]", "[runs]", ["unknown table [runs]"]),
    ('K = "25 mm" ', 'K = "25 mm ', ["malformed TOML", "line 17"]),
]


@pytest.mark.parametrize("old, new, words", BAD_VALUES, ids=[b[1][:30] for b in BAD_VALUES])
def test_bad_values_name_key_value_and_range(case_file, old, new, words):
    path = case_file([(old, new)])
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(path))
    for w in words:
        assert w in msg, (w, msg)


@pytest.mark.parametrize("key", ["c_a =", "delta =", "K =", "k_c =", "k_phi =", "n =",
                                 "weight =", "width =", "contact_length =", "wheel_radius =",
                                 "wheel_spacing =", "pretension =", "drive_friction ="])
def test_missing_required_key(case_file, key):
    path = case_file(remove=[key])
    with pytest.raises(CaseFileError, match=r"missing key \[\w+\] " + key.split()[0]):
        load_case(path)


def test_missing_table(case_file):
    text = default_case_text()
    text = text[: text.index("[track]")] + text[text.index("[run]"):]
    with pytest.raises(CaseFileError, match=r"missing table \[track\]"):
        load_case(case_file(text=text))


def test_optional_keys_take_defaults(case_file):
    path = case_file(remove=["wrap_angle", "internal_loss", "tracks", "[run]", "models",
                             "slip =", "c =", "phi ="])
    c = load_case(path)
    assert (c.track.wrap_angle, c.track.internal_loss, c.vehicle.tracks) == (180.0, 0.03, 2)
    assert c.soil.c is None and c.soil.phi is None
    assert c.run.models == MODEL_NAMES


def test_missing_file_and_not_utf8(tmp_path):
    with pytest.raises(CaseFileError, match="cannot read the case file"):
        load_case(tmp_path / "nope.toml")
    p = tmp_path / "bin.toml"
    p.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(CaseFileError, match="not UTF-8"):
        load_case(p)


def test_replace_checks_like_a_case_file(case):
    c2 = case.replace(soil__c_a="1.55 kPa", vehicle__weight=30e3)
    assert (c2.soil.c_a, c2.vehicle.weight) == pytest.approx((1550.0, 30e3), rel=1e-14)
    assert case.soil.c_a == pytest.approx(2690.0, rel=1e-14)  # the original is untouched
    with pytest.raises(InputError, match=r"\[soil\] K"):
        case.replace(soil__K=-1.0)
    with pytest.raises(InputError, match="unknown parameter"):
        case.replace(c_a=1.0)
    with pytest.raises(InputError, match=r"unknown key \[soil\] bogus"):
        case.replace(soil__bogus=1.0)


def test_to_dict_round_trips(case):
    # to_dict hands over the floats themselves: exact
    assert parse_case(case.to_dict(), origin=case.origin) == case


def test_parameters_cover_the_dataclasses():
    from dataclasses import fields


    for table, cls in (("soil", Soil), ("vehicle", Vehicle), ("track", Track)):
        spec = {p.key for p in PARAMETERS if p.table == table}
        assert spec == {f.name for f in fields(cls)}


def test_default_case_file_parses_with_tomllib():
    raw = tomllib.loads(default_case_text())
    assert set(raw) == {"soil", "vehicle", "track", "run"}


def test_import_loads_no_user_layer_libraries():
    """The equation layer imports numpy and scipy only (STYLE.md)."""
    code = "import trackcalc; trackcalc.sweep(trackcalc.default_case(), 'trapezoidal')"
    loaded, _ = loaded_modules(code, ("matplotlib", "ipywidgets", "openpyxl", "IPython"),
                               check=True)
    assert loaded == []


def test_case_file_doc_is_generated_from_the_parameters():
    # docs/case-file.md carries the key table of PARAMETERS; it must be current
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "docs" / "gen_case_table.py"
    out = subprocess.run([sys.executable, str(script), "--check"], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_summary_shows_every_key_value_in_display_units(case):
    text = case.summary()
    for p in PARAMETERS:  # the units are the registry's display units
        value = getattr(getattr(case, p.table), p.key)
        if p.display_unit not in ("", "-") and isinstance(value, float) and p.symbol:
            assert f"{p.symbol} = {p.to_display(value):.6g} {p.display_unit}" in text, p.key
    lines = text.splitlines()
    assert lines[0] == "soil: Table 4.1 soil, 21.6 % water content"
    for item in ("c_a = 2.69 kPa", "δ = 29.9 deg", "K = 25 mm", "k_c = 5.27 kN/m^(n+1)",
                 "k_φ = 1515.04 kN/m^(n+2)", "n = 0.7", "c = 2.59 kPa", "φ = 31.1 deg",
                 "W = 24 kN", "n_t = 2", "e = 0.1 m", "h = 0.4 m", "b = 0.4 m", "L = 1.5 m",
                 "r = 0.3 m", "l_w = 1.2 m", "T_0 = 2.5 kN", "μ = 0.5", "θ_w = 180 deg",
                 "f_i = 0.03", "sinkage = equilibrium", "β = auto", "exit_rule = ratio"):
        assert item in text, item
    assert [ln.split(":")[0] for ln in lines if not ln.startswith(" ")] == [
        "soil", "vehicle", "track", "run"]
    assert lines[-1] == "run: uniform, trapezoidal, rigid, flexible at 25 slips from 0 to 0.6"
    assert not text.endswith("\n") and case.origin not in text


def test_summary_follows_the_case(case_file):
    case = parse_case(tomllib.loads(default_case_text()), origin="/some/where/case.toml")
    variant = case.replace(soil__c_a="1.55 kPa", track__tilt="0.5 deg", soil__name="",
                           run__models=["rigid"], run__slip={"start": 0.1, "stop": 0.3, "num": 3})
    text = variant.summary()
    assert "c_a = 1.55 kPa" in text and "β = 0.5 deg" in text
    assert text.startswith("soil: (unnamed)\n")
    assert text.endswith("run: rigid at 3 slips from 0.1 to 0.3")
    no_c_phi = load_case(case_file(remove=["c =", "phi ="])).summary()
    assert " φ =" not in no_c_phi and " c =" not in no_c_phi  # optional keys left out
    assert "/some/where" not in case.summary()
    # six significant digits, whatever the value
    assert "K = 24.9865 mm" in case.replace(soil__K=0.024986496891990395).summary()


def test_summary_shows_a_table_4_1_soil(case_file):
    path = case_file(replacements=[('c_a = "2.69 kPa"', "table_4_1_water_content = 25.0")],
                     remove=["delta =", "c =", "phi ="])
    text = load_case(path).summary()
    assert "w = 25 %" in text and "c_a = 2.64036 kPa" in text


# --------------------------------------------------------------------------- a mass for a force


@pytest.mark.parametrize("text, kg", [
    ("24 t", 24e3), ("24 tonne", 24e3), ("2400 kg", 2400.0), ("5000 lb", 5000 * 0.45359237),
    ("24 metric_ton", 24e3), ("24 short_ton", 24 * 907.18474),
])
def test_a_mass_for_a_force_is_its_weight(text, kg):
    """A tractor's weight in tonnes: mass times standard gravity, 9.80665 m/s² exactly."""
    assert to_si(text, "force", "[vehicle] weight") == pytest.approx(kg * 9.80665, rel=1e-14)


def test_a_weight_in_tonnes_in_a_case_file(case_file):
    case = load_case(case_file([('weight = "24 kN"', 'weight = "2.4 t"')]))
    assert case.vehicle.weight == pytest.approx(2400 * 9.80665, rel=1e-14)


@pytest.mark.parametrize("text", ["24 ton", "24 tons", "24 Ton"])
def test_an_ambiguous_ton_is_refused(text):
    with pytest.raises(InputError, match="ambiguous.*short ton.*long ton.*write t"):
        to_si(text, "force", "[vehicle] weight")


def test_a_mass_is_no_length_and_a_length_no_force():
    with pytest.raises(InputError, match=r"has units of \[mass\], expected m"):
        to_si("24 kg", "length", "[track] width")
    with pytest.raises(InputError, match=r"expected N \(or a mass, taken as its weight\)"):
        to_si("24 m", "force", "[vehicle] weight")


# --------------------------------------------------------------------------- letter case


@pytest.mark.parametrize("text, kind, n, meant", [
    ("2.69 kpa", "pressure", None, ['"2.69 kPa"']),
    ("2.69 KPA", "pressure", None, ['"2.69 kPa"']),
    ("1 pa", "pressure", None, ['"1 Pa"']),          # pint reads "pa" as a picoyear
    ("1 PA", "pressure", None, ['"1 Pa"']),          # and "PA" as a petaampere
    ("2 Psi", "pressure", None, ['"2 psi"']),
    ("24 KN", "force", None, ['"24 kN"']),
    ("24 kn", "force", None, ['"24 kN"']),           # a knot, to pint
    ("24 T", "force", None, ['"24 t"']),             # a tesla, to pint
    ("400 M", "length", None, ['"400 m"']),          # a molar, to pint
    ("28 DEG", "angle", None, ['"28 deg"']),
    ("5.27 KN/M^(n+1)", "bekker_kc", 0.7, ['"5.27 kN/m^(n+1)"']),
    ("5.27 kn/m^1.7", "bekker_kc", 0.7, ['"5.27 kN/m^1.7"']),
])
def test_a_wrongly_cased_unit_names_the_spelling_meant(text, kind, n, meant):
    with pytest.raises(InputError) as info:
        to_si(text, kind, "[soil] x", n=n)
    msg = str(info.value)
    assert msg.startswith(f"[soil] x = {text!r} ")
    assert msg.endswith(f"; did you mean {' or '.join(meant)}?")


@pytest.mark.parametrize("text, kind, meant", [
    ("24 mn", "force", ['"24 mN"', '"24 MN"']),     # milli- or mega-: never guessed
    ("1 mpa", "pressure", ['"1 mPa"', '"1 MPa"']),
    ("25 MM", "length", ['"25 mm"', '"25 Mm"']),    # pint: a megamolar
])
def test_an_ambiguous_case_is_refused_and_every_reading_named(text, kind, meant):
    with pytest.raises(InputError) as info:
        to_si(text, kind, "x")
    assert str(info.value).endswith(f"did you mean {' or '.join(meant)}?")


def test_a_unit_of_another_kind_gets_no_case_hint():
    for text, kind in (("2.69 blargs", "pressure"), ("25 kPa", "length"), ("2.69 m", "pressure")):
        with pytest.raises(InputError) as info:
            to_si(text, kind, "x")
        assert "did you mean" not in str(info.value)


def test_a_wrongly_cased_unit_in_a_case_file(case_file):
    with pytest.raises(CaseFileError) as info:
        load_case(case_file([('c_a = "2.69 kPa"', 'c_a = "2.69 kpa"')]))
    assert str(info.value).endswith('[soil] c_a = \'2.69 kpa\' is not a number with a known unit '
                                    '(\'kpa\' is not defined in the unit registry); did you mean '
                                    '"2.69 kPa"?')


# --------------------------------------------------------------------------- plausibility


PLAUSIBILITY = [
    # (line to replace, replacement, the warning after "case.toml: ")
    ('width = "400 mm"', "width = 400",
     '[track] width = 400 m is far outside real tracks (0.1-2 m): did you mean "400 mm"?'),
    ('width = "400 mm"', 'width = "40 m"',
     '[track] width = 40 m is far outside real tracks (0.1-2 m): did you mean "40 cm"?'),
    ('contact_length = "1.5 m"', "contact_length = 1500",
     '[track] contact_length = 1500 m is far outside real tracks (0.2-10 m): did you mean '
     '"1500 mm"?'),
    ('K = "25 mm" ', "K = 25 ",
     '[soil] K = 25 m is far outside real soils (0.2-200 mm): did you mean "25 mm"?'),
    ('c_a = "2.69 kPa"', "c_a = 2.69",
     '[soil] c_a = 2.69 Pa is far outside real soils (0.05-200 kPa): did you mean "2.69 kPa"?'),
    ('c = "2.59 kPa"', 'c = "2590 kPa"',
     '[soil] c = 2590 kPa is far outside real soils (0.05-200 kPa): did you mean "2590 Pa"?'),
    ('k_phi = "1515.04 kN/m^(n+2)"', "k_phi = 1515.04",
     "[soil] k_phi = 1515.04 N/m^(n+2) is far outside real soils (10-100000 kN/m^(n+2)): did "
     'you mean "1515.04 kN/m^(n+2)"?'),
    ('delta = "29.9 deg"', "delta = 0.52",
     '[soil] delta = 0.52 deg is far outside real soils (2-60 deg): did you mean "0.52 rad"?'),
    ('weight = "24 kN"', "weight = 24",
     '[vehicle] weight = 24 N is far outside real vehicles (0.5-20000 kN): did you mean "24 kN" '
     'or "24 t"?'),
    ('weight = "24 kN"', 'weight = "24 kg"',
     '[vehicle] weight = 24 kg is far outside real vehicles (0.5-20000 kN): did you mean '
     '"24 kN" or "24 t"?'),
    ('drawbar_height = "400 mm"', "drawbar_height = 400",
     '[vehicle] drawbar_height = 400 m is far outside real vehicles (0.02-2.5 m): did you mean '
     '"400 mm"?'),
    ('pretension = "2.5 kN"', "pretension = 2.5",
     '[track] pretension = 2.5 N is far outside real tracks (0.1-1000 kN): did you mean '
     '"2.5 kN" or "2.5 t"?'),
    ("drive_friction = 0.5", "drive_friction = 50",
     '[track] drive_friction = 50 is far outside real tracks (0.05-2): did you mean "50 %"?'),
    ('wrap_angle = "180 deg"', "wrap_angle = 3.14159",
     "[track] wrap_angle = 3.14159 deg is far outside real tracks (30-360 deg): did you mean "
     '"3.14159 rad"?'),
    ('width = "400 mm"', "width = 4000",  # neither mm nor cm fits: no suggestion
     "[track] width = 4000 m is far outside real tracks (0.1-2 m)"),
    ("n = 0.7 ", "n = 70 ", '[soil] n = 70 is far outside real soils (0.03-3): did you mean '
     '"70 %"?'),
]


@pytest.mark.parametrize("old, new, message", PLAUSIBILITY, ids=[p[1] for p in PLAUSIBILITY])
def test_a_value_far_outside_real_cases_is_read_with_a_warning(case_file, old, new, message):
    from trackcalc import PlausibilityWarning

    path = case_file([(old, new)])
    with pytest.warns(PlausibilityWarning) as record:
        case = load_case(path)
    assert [str(w.message) for w in record] == [f"{path}: {message}"]
    assert case.origin == str(path)  # the case is read all the same


def test_typical_values_and_zero_give_no_warning(case_file, recwarn):
    load_case(case_file())  # the default case
    load_case(case_file([('c_a = "2.69 kPa"', "c_a = 0"), ('pretension = "2.5 kN"',
                                                          "pretension = 0"),
                         ('drawbar_height = "400 mm"', "drawbar_height = 0")]))
    assert [w for w in recwarn if w.category.__name__ == "PlausibilityWarning"] == []


def test_filled_soil_values_are_not_judged(case_file, recwarn):
    # a named soil fills n, k_c, k_phi, c, phi: the data files' values, not the user's
    path = case_file(remove=["n =", "k_c =", "k_phi =", "c =", "phi ="],
                     replacements=[("[soil]", '[soil]\nfrom_soil = "wong-snow-sweden"')])
    load_case(path)
    assert len(recwarn) == 0


def test_an_invalid_case_is_an_error_without_warnings(case_file, recwarn):
    path = case_file([('width = "400 mm"', "width = 400"), ('delta = "29.9 deg"', "delta = 95")])
    with pytest.raises(CaseFileError, match="delta = 95"):
        load_case(path)
    assert len(recwarn) == 0


def test_case_replace_does_not_warn(case, recwarn):
    case.replace(track__width=400.0)  # a program, not a file: it means what it says
    assert len(recwarn) == 0


# ---------------------------------------------------------------------------
# issue 17: the key meant, a plain fraction, the default file's comments


@pytest.mark.parametrize("old, new, message", [
    ('pretension = "2.5 kN"', 'pretention = "2.5 kN"',
     "unknown key [track] pretention; did you mean pretension? (known keys: width, "),
    ('c_a = "2.69 kPa"', 'weight = "24 kN"',
     "unknown key [soil] weight: weight belongs in [vehicle]"),
    ("c_a = ", "c_aa = ", "unknown key [soil] c_aa; did you mean c_a? (known keys: "),
    ("[run]", "[runs]", "unknown table [runs]; did you mean [run]? (known tables: soil, "
                        "vehicle, track, run, correlation)"),
    ("models = [", "model = [", "unknown key [run] model; did you mean models?"),
    ("slip = { start", "slip = { strat",
     "unknown key [run] slip.strat; did you mean slip.start? (known keys of [run] slip: "),
    ("# trackcalc case file", 'weight = "24 kN"\n# x',
     'weight = "24 kN" stands above every table line: it is a key of [vehicle]; move it '
     "below the [vehicle] line"),
    ('K = "25 mm"', 'K = { value = "25 mm", sdd = "2 mm" }', "unknown key 'sdd' (did you "
                                                            "mean 'sd'?)"),
])
def test_an_unknown_key_in_a_case_file_names_the_key_meant(case_file, old, new, message):
    path = case_file([(old, new)])
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name, message", [
    ("soil__k", "unknown key [soil] k (soil__k): did you mean soil__K? (known keys of [soil]: "),
    ("soil__weight", "unknown key [soil] weight (soil__weight): did you mean vehicle__weight? "
                     "(weight belongs in [vehicle])"),
    ("track__pretention", "did you mean track__pretension?"),
    ("run__slips", "did you mean run__slip?"),
    ("K", "unknown parameter 'K': did you mean soil__K? (keys are table__key)"),
    ("soil_K", "did you mean soil__K?"),
    ("soil.K", "did you mean soil__K?"),
    ("trak__width", "did you mean track__width?"),
    ("xyz", "unknown parameter 'xyz': use table__key, e.g. soil__c_a"),
])
def test_case_replace_names_the_key_meant(case, name, message):
    with pytest.raises(InputError) as info:
        case.replace(**{name: 1.0})
    assert message in str(info.value)


@pytest.mark.parametrize("text, want", [("1/3", 1 / 3), ("2/3", 2 / 3), (" 1 / 3 ", 1 / 3),
                                        ("-1/4", -0.25), ("0.5/2", 0.25), ("1,5/3", 0.5)])
def test_a_dimensionless_value_may_be_a_plain_fraction(text, want):
    # exact: "a/b" is float(a) / float(b), the one division the expression 1 / 3 is too
    assert to_si(text, "dimensionless", "[track] exit_ratio") == want


def test_a_fraction_over_zero_is_refused_by_name():
    with pytest.raises(InputError, match=r"\[track\] exit_ratio = '1/0': a fraction's "
                                         r"denominator must not be 0"):
        to_si("1/0", "dimensionless", "[track] exit_ratio")


def test_the_default_case_file_writes_one_third_and_reads_it_exactly(case):
    raw = tomllib.loads(default_case_text())
    # issue 17: trackcalc init wrote exit_ratio = 0.3333333333333333
    assert raw["track"]["exit_ratio"] == raw["track"]["okello_C"] == "1/3"
    # the default case's results do not change: the same float as the registry's 1.0 / 3.0
    assert case.track.exit_ratio == case.track.okello_C == 1.0 / 3.0


def test_the_default_case_files_comments_are_aligned_after_a_space():
    # issue 17: k_phi = "1515.04 kN/m^(n+2)"# frictional modulus ..., no space before "#"
    columns = set()
    for line in default_case_text().splitlines():
        if line.startswith("#") or "#" not in line or "=" not in line.split("#")[0]:
            continue
        code, _, _ = line.partition("#")
        assert code.endswith("  "), line
        columns.add(len(code))
    assert len(columns) == 1, columns


def test_a_huge_integer_beyond_pythons_digit_limit_is_refused_by_name(case):
    with pytest.raises(InputError, match=r"\[soil\] K = an integer of about 5001 digits is too "
                                         r"large"):
        case.replace(soil__K=10**5000)
