"""Uncertain values in case files: { value, sd }, { value, interval }, [correlation].

The reader (trackcalc.iotools.casefile) builds Case.uncertainty; Case.to_dict,
the fits' TOML (iotools.soiltoml) and traction_case_toml write it back; the
sampler (analysis.sampling) draws from it.

Values given with a unit ("2.69 kPa", "2 mm") are converted, a multiplication, and are
compared to a tolerance; bare numbers, correlations and values written with every digit
and read back are the same floats on any machine and are compared exactly.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

import trackcalc
from trackcalc import CaseFileError, default_case_text, load_case, parse_case
from trackcalc.analysis.sampling import sample_values
from trackcalc.iotools.casefile import Z_95
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.soiltoml import case_text, correlation_toml, fit_soil_toml, soil_toml
from trackcalc.models.case import Uncertainty

BASE = default_case_text()


def text_with(*changes, extra=""):
    """The default case file with some lines replaced and text appended."""
    text = BASE
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new)
    return text + extra


def parse(text, origin="case.toml"):
    return parse_case(tomllib.loads(text), origin=origin)


K_SD = ('K = "25 mm"', 'K = { value = "25 mm", sd = "2 mm" }')
CA_SD = ('c_a = "2.69 kPa"', 'c_a = { value = "2.69 kPa", sd = "0.2 kPa" }')
DELTA_SD = ('delta = "29.9 deg"', 'delta = { value = "29.9 deg", sd = 0.5 }')


# ---------------------------------------------------------------------------
# the forms


def test_no_uncertainty_is_none():
    assert parse(BASE).uncertainty is None
    assert trackcalc.default_case().uncertainty is None


def test_sd_form_with_units_and_bare_si():
    case = parse(text_with(K_SD, CA_SD, DELTA_SD))
    unc = case.uncertainty
    # the registry's order (soil c_a, delta, K), whatever the file's
    assert unc.names == ("soil.c_a", "soil.delta", "soil.K")
    assert unc.sd == pytest.approx((200.0, 0.5, 0.002), rel=1e-14)
    assert unc.correlation == ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    assert (case.soil.c_a, case.soil.delta, case.soil.K) == pytest.approx((2690.0, 29.9, 0.025),
                                                                          rel=1e-14)


def test_sd_units_of_angles_moduli_and_forces():
    case = parse(text_with(
        ('delta = "29.9 deg"', 'delta = { value = "29.9 deg", sd = "0.01 rad" }'),
        ('k_c = "5.27 kN/m^(n+1)"', 'k_c = { value = "5.27 kN/m^(n+1)", sd = "0.5 kN/m^1.7" }'),
        ('weight = "24 kN"', 'weight = { value = "24 kN", sd = "0.1 t" }'),
        ('width = "400 mm"', 'width = { value = 0.4, sd = 0.005 }')))
    unc = case.uncertainty
    assert unc.names == ("soil.delta", "soil.k_c", "vehicle.weight", "track.width")
    assert unc.sd_of("soil.delta") == pytest.approx(math.degrees(0.01), rel=1e-15)
    assert unc.sd_of("soil.k_c") == pytest.approx(500.0, rel=1e-15)
    assert unc.sd_of("vehicle.weight") == pytest.approx(100 * 9.80665, rel=1e-15)
    assert unc.sd_of("track.width") == 0.005


def test_interval_form_gives_sd_and_may_leave_the_value_out():
    case = parse(text_with(
        ('K = "25 mm"', 'K = { value = "25 mm", interval = ["21 mm", "29 mm"] }'),
        ('c_a = "2.69 kPa"', 'c_a = { interval = ["2.29 kPa", "3.09 kPa"] }'),
        ('n = 0.7', 'n = { interval = [0.6, 0.8] }')))
    unc = case.uncertainty
    assert unc.sd_of("soil.K") == pytest.approx(0.008 / (2 * 1.959963984540054), rel=1e-12)
    assert unc.sd_of("soil.c_a") == pytest.approx(800.0 / (2 * Z_95), rel=1e-12)
    assert case.soil.c_a == pytest.approx(2690.0, rel=1e-15)  # the middle
    assert case.soil.n == pytest.approx(0.7, rel=1e-15)
    # n is known before k_c's unit "kN/m^(n+1)" is read
    assert case.soil.k_c == pytest.approx(5270.0, rel=1e-15)


def test_sd_zero_is_kept_as_known_exactly():
    case = parse(text_with(('K = "25 mm"', 'K = { value = "25 mm", sd = 0 }'), CA_SD))
    assert case.uncertainty.names == ("soil.c_a", "soil.K")
    assert case.uncertainty.sd_of("soil.K") == 0.0
    s = sample_values(case, 500, seed=3)
    # an sd of 0 leaves the value itself in every draw (value + 0 x z): exact
    assert case.soil.K == pytest.approx(0.025, rel=1e-14)
    assert np.all(s.values[:, 1] == case.soil.K)


def test_uncertain_value_given_wins_over_table_4_1_and_a_named_soil():
    soil = """[soil]
from_soil = "wong-sandy-loam-michigan-11"
table_4_1_water_content = 21.6
c_a = { value = "2.0 kPa", sd = "0.1 kPa" }
n = { value = 0.9, sd = 0.02 }
K = "25 mm"
"""
    start = BASE.index("[soil]")
    stop = BASE.index("[vehicle]")
    case = parse(BASE[:start] + soil + "\n" + BASE[stop:])
    assert case.soil.c_a == pytest.approx(2000.0, rel=1e-14) and case.soil.n == 0.9
    assert case.uncertainty.names == ("soil.c_a", "soil.n")
    assert case.uncertainty.sd == pytest.approx((100.0, 0.02), rel=1e-14)


def test_correlation_table():
    case = parse(text_with(K_SD, CA_SD, DELTA_SD, extra='\n[correlation]\n'
                           '"soil.delta, soil.c_a" = -0.93\n"soil.K, soil.delta" = 0.2\n'))
    rho = np.array(case.uncertainty.correlation)
    assert rho[0, 1] == rho[1, 0] == -0.93 and rho[1, 2] == rho[2, 1] == 0.2
    assert rho[0, 2] == 0.0 and np.all(np.diag(rho) == 1.0)
    assert case.uncertainty.pairs() == {"soil.c_a, soil.delta": -0.93,
                                        "soil.delta, soil.K": 0.2}


def test_summary_shows_sd_only_where_given():
    case = parse(text_with(K_SD))
    assert "K = 25 ± 2 mm" in case.summary()
    assert case.summary().replace(" ± 2", "") == trackcalc.default_case().summary()


# ---------------------------------------------------------------------------
# errors: one line, naming the file and the key


ERRORS = [
    ((('K = "25 mm"', 'K = { value = "25 mm", sd = "-2 mm" }'),), "",
     ['[soil] K sd = "-2 mm"', "negative", ">= 0"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", sd = "2 kPa" }'),), "",
     ["[soil] K sd = '2 kPa'", "expected m"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", sdd = "2 mm" }'),), "",
     ["[soil] K = {", "unknown key 'sdd'", "interval = [lo, hi]"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", sd = "2 mm", interval = [0.02, 0.03] }'),), "",
     ["[soil] K = {", "give sd or interval, not both"]),
    ((('K = "25 mm"', 'K = { value = "25 mm" }'),), "", ["[soil] K = {", "give sd or interval"]),
    ((('K = "25 mm"', 'K = { sd = "2 mm" }'),), "", ["[soil] K = {", "missing value"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", interval = ["21 mm"] }'),), "",
     ['[soil] K interval = ["21 mm"]', "must be two values"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", interval = "21 mm" }'),), "",
     ['[soil] K interval = "21 mm"', "must be two values"]),
    ((('K = "25 mm"', 'K = { value = "25 mm", interval = ["29 mm", "21 mm"] }'),), "",
     ['[soil] K interval = ["29 mm", "21 mm"]', "lower bound must be below"]),
    ((('K = "25 mm"', 'K = { value = "26 mm", interval = ["21 mm", "29 mm"] }'),), "",
     ['[soil] K = { value = "26 mm"', "middle of its 95 % normal interval, 0.025 m"]),
    ((('K = "25 mm"', 'K = { value = "-25 mm", sd = "2 mm" }'),), "",
     ["[soil] K = -25 mm is outside the valid range (0, inf) m"]),
    ((('sinkage = "equilibrium"', 'sinkage = { value = "equilibrium", sd = 1 }'),), "",
     ["[track] sinkage = {", "only a numeric value", "a choice of equilibrium, chapter"]),
    ((('tracks = 2', 'tracks = { value = 2, sd = 1 }'),), "",
     ["[vehicle] tracks = {", "only a numeric value", "whole number"]),
    ((('name = "Table 4.1 soil, 21.6 % water content"', 'name = { value = "x", sd = 1 }'),), "",
     ["[soil] name = {", "only a numeric value", "text"]),
    ((('tilt = "auto"', 'tilt = { value = "auto", sd = 1 }'),), "",
     ["[track] tilt = {", "automatic tilt has no uncertainty"]),
    ((K_SD,), '\n[correlation]\n"soil.K, soil.c_a" = 0.3\n',
     ['[correlation] "soil.K, soil.c_a" = 0.3', "soil.c_a has no sd", "keys with one: soil.K"]),
    ((K_SD, CA_SD), '\n[correlation]\n"soil.K, soil.c_a" = 1.5\n',
     ['[correlation] "soil.K, soil.c_a" = 1.5', "outside the valid range [-1, 1]"]),
    ((K_SD, CA_SD), '\n[correlation]\n"soil.K, soil.c_a" = "0.5"\n',
     ['[correlation] "soil.K, soil.c_a"', "must be a number in [-1, 1]"]),
    ((K_SD, CA_SD), '\n[correlation]\n"soil.K, soil.c_a" = 0.5\n"soil.c_a, soil.K" = 0.5\n',
     ['[correlation] "soil.c_a, soil.K"', "given twice", '"soil.K, soil.c_a"']),
    ((K_SD,), '\n[correlation]\n"soil.K, soil.K" = 0.5\n',
     ['[correlation] "soil.K, soil.K"', "with itself"]),
    ((K_SD,), '\n[correlation]\nK = "25 mm"\n',
     ['[correlation] "K" must name two keys', "move it above the [correlation] line"]),
    ((K_SD, CA_SD, DELTA_SD), '\n[correlation]\n"soil.c_a, soil.delta" = 0.9\n'
     '"soil.delta, soil.K" = 0.9\n"soil.c_a, soil.K" = -0.9\n',
     ['[correlation]: "soil.c_a, soil.delta" = 0.9, "soil.delta, soil.K" = 0.9, '
      '"soil.c_a, soil.K" = -0.9 are not possible together', "positive semi-definite"]),
]


@pytest.mark.parametrize("changes, extra, words", ERRORS,
                         ids=[f"error{i}" for i in range(len(ERRORS))])
def test_errors_are_one_line_naming_file_key_and_value(changes, extra, words):
    with pytest.raises(CaseFileError) as info:
        parse(text_with(*changes, extra=extra))
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("case.toml: ")
    for word in words:
        assert word in msg, (word, msg)


def test_water_content_cannot_carry_an_uncertainty():
    soil = '[soil]\ntable_4_1_water_content = { value = 21.6, sd = 1 }\nK = "25 mm"\n' \
           'n = 0.7\nk_c = 5270.0\nk_phi = 1515040.0\n'
    start, stop = BASE.index("[soil]"), BASE.index("[vehicle]")
    with pytest.raises(CaseFileError, match=r"table_4_1_water_content = \{.*only chooses"):
        parse(BASE[:start] + soil + "\n" + BASE[stop:])


def test_a_perfect_correlation_is_possible():
    case = parse(text_with(K_SD, CA_SD, extra='\n[correlation]\n"soil.c_a, soil.K" = -1\n'))
    assert case.uncertainty.pairs() == {"soil.c_a, soil.K": -1.0}


# ---------------------------------------------------------------------------
# round trips


@pytest.fixture
def uncertain_case():
    return parse(text_with(
        K_SD, CA_SD, DELTA_SD,
        ('weight = "24 kN"', 'weight = { value = "24 kN", interval = ["23 kN", "25 kN"] }'),
        extra='\n[correlation]\n"soil.c_a, soil.delta" = -0.93\n'
              '"vehicle.weight, soil.K" = 0.1234567890123\n'))


def test_to_dict_round_trips(uncertain_case):
    d = uncertain_case.to_dict()
    assert d["soil"]["K"] == pytest.approx({"value": 0.025, "sd": 0.002}, rel=1e-14)
    assert d["correlation"] == {"soil.c_a, soil.delta": -0.93,
                                "soil.K, vehicle.weight": 0.1234567890123}
    back = parse_case(d, origin=uncertain_case.origin)
    assert back == uncertain_case
    assert back.uncertainty == uncertain_case.uncertainty


def test_written_case_file_round_trips_every_digit(uncertain_case, tmp_path):
    d = uncertain_case.to_dict()
    table = soil_toml(d["soil"]) + "\n" + correlation_toml(d["correlation"])
    w = d["vehicle"]["weight"]  # the other tables of a case, written as a writer would
    text = case_text(table, BASE.replace('weight = "24 kN"', 'weight = '
                                         f'{{ value = {w["value"]!r}, sd = {w["sd"]!r} }}'))
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    back = load_case(path)
    for a, b in zip(back.uncertainty.sd, uncertain_case.uncertainty.sd, strict=True):
        assert repr(a) == repr(b)
    assert back.uncertainty == uncertain_case.uncertainty
    assert back.soil == uncertain_case.soil


def test_case_text_drops_the_old_soil_pairs_and_keeps_the_others(uncertain_case):
    base = text_with(K_SD, CA_SD, ('weight = "24 kN"', 'weight = { value = "24 kN", sd = 100 }'),
                     ('width = "400 mm"', 'width = { value = 0.4, sd = 0.001 }'),
                     extra='\n[correlation]\n"soil.c_a, soil.K" = 0.5\n'
                           '"vehicle.weight, track.width" = 0.25\n')
    sink = read_sinkage_csv(sample_records("sinkage")).fit()
    table = fit_soil_toml(sink, extra={"c_a": 2690.0, "delta": 29.9, "K": 0.025})
    case = parse(case_text(table, base))
    assert case.uncertainty.names == ("soil.n", "soil.k_c", "soil.k_phi", "vehicle.weight",
                                      "track.width")
    pairs = case.uncertainty.pairs()
    assert pairs["vehicle.weight, track.width"] == 0.25
    assert "soil.c_a, soil.K" not in pairs and len(pairs) == 4


# ---------------------------------------------------------------------------
# the fits' TOML, loaded as a case


def test_fits_toml_loads_with_the_fits_values_sd_and_correlations(tmp_path):
    sink = read_sinkage_csv(sample_records("sinkage")).fit()
    rubber = read_shear_csv(sample_records("shear-rubber")).fit("rubber", method="joint")
    steel = read_shear_csv(sample_records("shear-steel")).fit("steel")
    path = tmp_path / "fitted.toml"
    path.write_text(case_text(fit_soil_toml([sink, rubber, steel])), encoding="utf-8")
    case = load_case(path)
    unc = case.uncertainty
    for result, keys in ((sink.joint, ("k_c", "k_phi", "n")),
                         (rubber.joint, ("c_a", "delta", "K")), (steel.line, ("c", "phi"))):
        for i, a in enumerate(keys):
            assert getattr(case.soil, a) == result[a]  # every digit
            assert unc.sd_of(f"soil.{a}") == result.standard_error(a)
            for b in keys[i + 1:]:
                got = unc.correlation[unc.names.index(f"soil.{a}")][unc.names.index(f"soil.{b}")]
                assert got == float(result.correlation[result._index(a), result._index(b)])
    # no correlation between keys of different fits
    assert unc.correlation[unc.names.index("soil.c_a")][unc.names.index("soil.c")] == 0.0
    assert set(case.uncertainty.pairs()) == {
        "soil.c_a, soil.delta", "soil.c_a, soil.K", "soil.delta, soil.K", "soil.n, soil.k_c",
        "soil.n, soil.k_phi", "soil.k_c, soil.k_phi", "soil.c, soil.phi"}


def test_peaks_shear_fit_correlates_only_the_line():
    rubber = read_shear_csv(sample_records("shear-rubber")).fit("rubber")  # peaks + mean K
    data = tomllib.loads(fit_soil_toml(rubber))
    assert data["correlation"] == {"soil.c_a, soil.delta": float(rubber.line.correlation[0, 1])}
    assert data["soil"]["K"]["sd"] == rubber.K.standard_error("K")


# ---------------------------------------------------------------------------
# sampling a parsed case


def test_sampling_a_parsed_case_gives_the_stated_sd_and_correlations():
    # sd far inside the valid ranges (c_a 13 sd above 0, delta 120 sd below 90, K 12 sd
    # above 0): truncation removes nothing, so the draws are the untruncated normal
    case = parse(text_with(K_SD, CA_SD, DELTA_SD, extra='\n[correlation]\n'
                           '"soil.c_a, soil.delta" = -0.93\n"soil.delta, soil.K" = 0.3\n'))
    n = 20_000
    s = sample_values(case, n, seed=12)
    assert s.values.shape == (n, 3) and s.drawn == n
    unc = case.uncertainty
    sd = s.values.std(axis=0, ddof=1)
    # the sample sd of a normal has relative standard error 1/sqrt(2(n-1)) = 0.0050:
    # 4 of them (a false failure about once in 16,000 runs per value)
    np.testing.assert_allclose(sd, unc.sd, rtol=4 / math.sqrt(2 * (n - 1)))
    mean = s.values.mean(axis=0)
    for m, mu, sigma in zip(mean, (2690.0, 29.9, 0.025), unc.sd, strict=True):
        assert abs(m - mu) <= 4 * sigma / math.sqrt(n)  # 4 standard errors of a mean
    # the sample correlation has standard error about (1 - rho^2)/sqrt(n): 4 of them
    r = np.corrcoef(s.values, rowvar=False)
    rho = np.array(unc.correlation)
    tol = 4 * (1 - rho ** 2) / math.sqrt(n) + 1e-12
    assert np.all(np.abs(r - rho) <= tol), (r, rho)


def test_sampling_truncates_to_the_valid_range_and_counts_the_rejections():
    case = parse(text_with(('c_a = "2.69 kPa"', 'c_a = { value = "0.2 kPa", sd = "0.2 kPa" }')))
    s = sample_values(case, 20_000, seed=5)
    assert np.all(s.values[:, 0] >= 0.0)
    # P(c_a < 0) = Phi(-1) = 0.1587 of the draws
    lost = s.drawn - 20_000
    assert s.rejected == {"soil.c_a": lost}
    assert lost / s.drawn == pytest.approx(0.1587, abs=4 * math.sqrt(0.16 * 0.84 / s.drawn))
    assert "rejected (soil.c_a" in s.describe()


def test_uncertainty_equality_is_by_value():
    a = Uncertainty(("soil.K",), (0.002,), ((1.0,),))
    assert a == Uncertainty(("soil.K",), (0.002,), ((1.0,),))
    assert a != Uncertainty(("soil.K",), (0.003,), ((1.0,),))
    assert hash(a) == hash(Uncertainty(("soil.K",), (0.002,), ((1.0,),)))


def test_case_text_leaves_no_empty_correlation_table():
    base = text_with(K_SD, CA_SD, extra='\n[correlation]\n"soil.c_a, soil.K" = 0.5\n')
    text = case_text(soil_toml({"c_a": 2690.0, "delta": 29.9, "K": 0.025, "n": 0.7,
                                "k_c": 5270.0, "k_phi": 1515040.0}), base)
    assert "[correlation]" not in text and parse(text).uncertainty is None
