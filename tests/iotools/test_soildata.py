"""Soil data (trackcalc.iotools: terrain, records, soiltoml): named soils, Table 4.1, bevameter
CSV records, case files.

Bad records must name the file, the line and the column; the published
values must match their sources; a published parameter set and a fitted
one must survive the trip through a case file with their units.

Values read from a file without a unit conversion (parsed decimals, every digit of a
fitted value written and read back, Table 4.1 at its own water contents) are compared
exactly: parsing gives the same float on any machine.  Converted values (kN to N, cm to
m) are compared to a stated tolerance.
"""

import importlib.util
import tomllib
from pathlib import Path

import numpy as np
import pytest

import trackcalc
from trackcalc import CaseFileError, InputError, load_case
from trackcalc.core.parameters import PARAMETERS
from trackcalc.fitting import SOIL_N_RANGE
from trackcalc.iotools.datafiles import DATA_FILES, sample_records
from trackcalc.iotools.records import RecordFileError, read_shear_csv, read_sinkage_csv
from trackcalc.iotools.soiltoml import case_text, fit_soil_toml, soil_toml
from trackcalc.iotools.terrain import (
    list_soils,
    named_soil,
    table_4_1,
    table_4_1_at,
    table_4_1_range,
    terrain_values,
)

ROOT = Path(__file__).resolve().parents[2]
PACKAGE_DATA = ROOT / "data"


# ---------------------------------------------------------------------------
# published values


# Rows of REFERENCE-DATA.md (Wong 2008, Table 2.3; Ding et al. 2015), in the
# published units, typed in again here as an independent transcription.
PUBLISHED = {
    "wong-dry-sand-lll-0": (1.1, 0.99, 1528.43, 1.04, 28),
    "wong-sandy-loam-lll-15": (0.7, 5.27, 1515.04, 1.72, 29),
    "wong-sandy-loam-michigan-11": (0.9, 52.53, 1127.97, 4.83, 20),
    "wong-clayey-soil-thailand-38": (0.5, 13.19, 692.15, 4.14, 13),
    "wong-heavy-clay-wes-40": (0.11, 1.84, 103.27, 20.69, 6),
    "wong-lete-sand": (0.79, 102, 5301, 1.3, 31.1),
    "wong-rubicon-sandy-loam-43": (0.66, 6.9, 752, 3.7, 29.8),
    "wong-grenville-loam-24": (1.01, 0.06, 5880, 3.1, 29.8),
    "wong-snow-sweden": (1.44, 10.55, 66.08, 6, 20.7),
    "ding-lunar-soil": (1.0, 1.4, 820, 0.17, 35),
    "ding-hit-lss1": (1.10, 15.6, 2407.4, 0.25, 31.9),
}


@pytest.mark.parametrize("soil_id", PUBLISHED)
def test_named_soils_carry_the_published_values_in_si(soil_id):
    n, k_c, k_phi, c, phi = PUBLISHED[soil_id]
    s = named_soil(soil_id)
    assert s["n"] == n
    assert s["k_c"] == pytest.approx(1e3 * k_c, rel=1e-13)  # kN -> N, converted with pint
    assert s["k_phi"] == pytest.approx(1e3 * k_phi, rel=1e-13)
    assert s["c"] == pytest.approx(1e3 * c, rel=1e-13)
    assert s["phi"] == phi
    assert s["source"] and soil_id in s["source"]


def test_every_row_has_a_source_and_the_table_is_complete():
    rows = terrain_values()
    assert len(rows) == len(list_soils()) == 23
    assert all(r["source"] for r in rows)
    assert {r["id"] for r in rows} >= set(PUBLISHED)
    # K of soil on soil only where a source gives one
    assert {r["id"] for r in rows if r["K_shear"] is not None} == {
        "wong-dry-sand-lll-0", "wong-clayey-soil-thailand-38", "ding-lunar-soil", "ding-hit-lss1"}
    rubicon = next(r for r in rows if r["id"] == "wong-rubicon-sandy-loam-43")
    assert "30.2" in rubicon["note"]  # the other transcription is recorded


def test_soil_n_range_is_that_of_wongs_table():
    ns = [r["n"] for r in terrain_values() if r["id"].startswith("wong-")]
    assert SOIL_N_RANGE == (min(ns), max(ns))


def test_unknown_soil_suggests_near_ids():
    with pytest.raises(InputError, match="did you mean wong-sandy-loam-lll-15"):
        named_soil("wong-sandy-loam-lll-16")


def test_table_4_1_values_and_interpolation():
    t = table_4_1()
    assert t["water_content"].tolist() == [10.9, 21.6, 35.3]
    assert t["phi"].tolist() == [33.9, 31.1, 30.9]
    assert t["c"].tolist() == [1620.0, 2590.0, 3340.0]
    assert t["delta"].tolist() == [29.4, 29.9, 28.7]
    assert t["c_a"].tolist() == [1550.0, 2690.0, 2490.0]
    for i, w in enumerate(t["water_content"]):  # the measured points exactly
        at = table_4_1_at(w)
        assert [at[k] for k in ("c_a", "delta", "c", "phi")] == [t[k][i] for k in
                                                                 ("c_a", "delta", "c", "phi")]
    mid = table_4_1_at(0.5 * (21.6 + 35.3))
    assert mid["c_a"] == pytest.approx(0.5 * (2690.0 + 2490.0), rel=1e-14)
    assert mid["delta"] == pytest.approx(0.5 * (29.9 + 28.7), rel=1e-14)
    arr = table_4_1_at([10.9, 25.0, 35.3])
    assert arr["c"].shape == (3,)


def test_table_4_1_carries_the_ratio_of_the_coefficients_of_friction():
    from trackcalc.iotools.terrain import friction_ratio

    t = table_4_1()
    # independent of the Coulomb-line functions it is computed with: tan(delta)/tan(phi)
    # itself, to a few ulp (two tangents and a division)
    direct = np.tan(np.radians(t["delta"])) / np.tan(np.radians(t["phi"]))
    np.testing.assert_allclose(t["friction_ratio"], direct, rtol=8 * np.finfo(float).eps)
    # the chapter's comparison: 0.84-0.95
    np.testing.assert_allclose(t["friction_ratio"], [0.839, 0.953, 0.915], atol=5e-4)
    assert float(friction_ratio(30.0, 30.0)) == pytest.approx(1.0, rel=1e-15)
    assert friction_ratio([20.0, 25.0], 30.0).shape == (2,)


@pytest.mark.parametrize("w", [10.8, 35.4, 0.25, 50.0])
def test_table_4_1_is_not_extrapolated(w):
    with pytest.raises(InputError, match=rf"water content {w:g} % is outside the measured range "
                                         r"of Table 4.1, 10.9-35.3 %"):
        table_4_1_at(w)


def test_case_parameter_range_is_the_tables():
    p = next(p for p in PARAMETERS if p.key == "table_4_1_water_content")
    assert (p.lo, p.hi) == table_4_1_range()


# ---------------------------------------------------------------------------
# case files naming a soil


def _case(case_file, soil_lines, remove=()):
    """The default case with some [soil] keys removed, then some lines added to [soil]."""
    keep, in_source = [], False
    for ln in trackcalc.default_case_text().splitlines():
        if in_source:  # the rest of a multi-line source string
            in_source = '"""' not in ln
            continue
        key = ln.split("=")[0].strip() if "=" in ln and not ln.startswith("#") else None
        if key in remove:
            in_source = ln.count('"""') == 1
            continue
        keep.append(ln)
    text = "\n".join(keep) + "\n"
    text = text.replace("[soil]\n", "[soil]\n" + "".join(f"{ln}\n" for ln in soil_lines), 1)
    return case_file(text=text)


BEKKER_KEYS = ["k_c", "k_phi", "n"]
FRICTION_KEYS = ["c_a", "delta", "c", "phi"]


def test_named_soil_and_table_4_1_reproduce_the_default_case(case_file, case):
    """The default case is Wong's sandy loam (LLL, 15 %) with Table 4.1 at 21.6 %."""
    path = _case(case_file, ['from_soil = "wong-sandy-loam-lll-15"',
                             "table_4_1_water_content = 21.6"],
                 remove=BEKKER_KEYS + FRICTION_KEYS + ["name", "source"])
    soil = load_case(path).soil
    for key in BEKKER_KEYS + FRICTION_KEYS + ["K"]:
        assert getattr(soil, key) == pytest.approx(getattr(case.soil, key), rel=1e-14), key
    assert soil.from_soil == "wong-sandy-loam-lll-15"
    assert soil.table_4_1_water_content == 21.6
    assert "Table 4.1" in soil.source and "Wong (2008) Table 2.3" in soil.source
    assert "Sandy loam (LLL) 15 %" in soil.name


def test_explicit_keys_win_over_named_soil_and_table(case_file):
    path = _case(case_file, ['from_soil = "wong-sandy-loam-michigan-11"',
                             'table_4_1_water_content = "25 %"'],
                 remove=["k_c", "k_phi", "c_a", "c"])
    soil = load_case(path).soil
    michigan = named_soil("wong-sandy-loam-michigan-11")
    at25 = table_4_1_at(25.0)
    assert soil.n == 0.7  # given in the table
    assert soil.k_c == michigan["k_c"] and soil.k_phi == michigan["k_phi"]
    assert soil.c_a == at25["c_a"] and soil.c == at25["c"]  # Table 4.1 before from_soil's c
    assert soil.delta == 29.9 and soil.phi == 31.1  # given in the table
    assert soil.name == "Table 4.1 soil, 21.6 % water content"  # given
    assert soil.table_4_1_water_content == 25.0


def test_named_soil_alone_needs_the_rubber_keys(case_file):
    path = _case(case_file, ['from_soil = "ding-lunar-soil"'],
                 remove=BEKKER_KEYS + ["K", "name", "source"])
    with pytest.raises(CaseFileError, match=r"missing key \[soil\] K"):
        load_case(path)


@pytest.mark.parametrize("line, words", [
    ("table_4_1_water_content = 40.0", ["[soil] table_4_1_water_content = 40 %",
                                        "measured range of Table 4.1, 10.9-35.3 %",
                                        "never extrapolated"]),
    ("table_4_1_water_content = 0.25", ["= 0.25 %", "a bare number is in percent"]),
    ('table_4_1_water_content = "5 %"', ["= 5 %", "10.9-35.3 %"]),
    ('table_4_1_water_content = "wet"', ["[soil] table_4_1_water_content", "'wet'"]),
    ('from_soil = "sandy-loam"', ["[soil] from_soil = 'sandy-loam'", "no named soil"]),
    ("from_soil = 3", ["[soil] from_soil = 3 must be a string"]),
])
def test_bad_soil_references_name_the_key(case_file, line, words):
    path = _case(case_file, [line])
    with pytest.raises(CaseFileError) as info:
        load_case(path)
    msg = str(info.value)
    assert msg.startswith(str(path)) and "\n" not in msg
    for w in words:
        assert w in msg, (w, msg)


def test_a_case_naming_a_soil_round_trips_through_to_dict(case_file):
    path = _case(case_file, ['from_soil = "wong-lete-sand"', "table_4_1_water_content = 30"],
                 remove=BEKKER_KEYS + FRICTION_KEYS + ["name", "source"])
    case = load_case(path)
    assert trackcalc.parse_case(case.to_dict(), origin=case.origin) == case
    assert case.replace(soil__c_a=1e3).soil.c_a == 1e3


def test_a_published_set_round_trips_through_a_case_file_with_its_units(case_file):
    """Michigan sandy loam (11 %) as published (kN/m^(n+1), kN/m^(n+2), kPa, deg),
    written in a case file with its units, read back in SI, and again through a
    fit of its noise-free records and the fitted [soil] table."""
    n, k_c, k_phi, c, phi = PUBLISHED["wong-sandy-loam-michigan-11"]
    lines = [f"n = {n}", f'k_c = "{k_c} kN/m^(n+1)"', f'k_phi = "{k_phi} kN/m^(n+2)"',
             f'c = "{c} kPa"', f'phi = "{phi} deg"']
    path = _case(case_file, lines, remove=BEKKER_KEYS + ["c", "phi"])
    soil = load_case(path).soil
    ref = named_soil("wong-sandy-loam-michigan-11")
    for key in ("n", "k_c", "k_phi", "c", "phi"):
        assert getattr(soil, key) == pytest.approx(ref[key], rel=1e-14), key
    # the same values through bevameter records, a fit and the fitted [soil] table
    from trackcalc.equations.soil import bekker_pressure
    from trackcalc.fitting import fit_sinkage

    z = np.tile(np.linspace(0.005, 0.08, 16), 2)
    b = np.repeat([0.05, 0.2], 16)
    fit = fit_sinkage(np.repeat(["A", "B"], 16), z,
                      bekker_pressure(z, soil.k_c, soil.k_phi, soil.n, b), b)
    table = fit_soil_toml(fit, header=["fitted"],
                          extra={"c_a": "2.69 kPa", "delta": 29.9, "K": 0.025})
    base = trackcalc.default_case_text()
    fitted = load_case(case_file(text=case_text(table, base), name="fitted.toml")).soil
    for key in ("n", "k_c", "k_phi"):
        assert getattr(fitted, key) == fit.soil[key]  # written with every digit
        assert getattr(fitted, key) == pytest.approx(ref[key], rel=1e-8)


# ---------------------------------------------------------------------------
# the sample records and their generator


def test_sample_records_read_with_their_units():
    sink = read_sinkage_csv(sample_records("sinkage"), min_plate_sizes=2)
    assert sink.plates == ["A", "B", "C"]
    assert sorted(set(sink.width.tolist())) == [0.05, 0.1, 0.15]  # smaller side, radius
    assert set(sink.shape.tolist()) == {"rectangle", "circle"}
    assert sink.sinkage.min() == pytest.approx(0.004) and sink.sinkage.max() == pytest.approx(0.08)
    assert sink.line[0] == 10 and sink.comments[0].startswith("SYNTHETIC")
    shear = read_shear_csv(sample_records("shear-rubber"))
    assert shear.records == ["p10", "p20", "p30", "p40"]
    assert sorted(set(shear.normal_pressure.tolist())) == [10e3, 20e3, 30e3, 40e3]
    assert shear.displacement.max() == pytest.approx(0.15)
    assert len(sink.to_frame()) == sink.sinkage.size
    assert list(shear.to_frame().columns)[:2] == ["record", "normal_pressure_Pa"]


def test_sample_fits_recover_the_stated_parameters():
    """The stated parameters lie inside the fits' 95 % intervals."""
    sink = read_sinkage_csv(sample_records("sinkage")).fit()
    for key, value in {"k_c": 5.27e3, "k_phi": 1515.04e3, "n": 0.7}.items():
        lo, hi = sink.joint.interval(key)
        assert lo < value < hi, key
    rubber = read_shear_csv(sample_records("shear-rubber")).fit("rubber")
    for key, value in {"c_a": 2.69e3, "delta": 29.9}.items():
        lo, hi = rubber.line.interval(key)
        assert lo < value < hi, key
    lo, hi = rubber.K.interval("K")
    assert lo < 0.025 < hi
    steel = read_shear_csv(sample_records("shear-steel")).fit("steel")
    for key, value in {"c": 2.59e3, "phi": 31.1}.items():
        lo, hi = steel.line.interval(key)
        assert lo < value < hi, key


def test_generator_reproduces_the_shipped_records(tmp_path):
    spec = importlib.util.spec_from_file_location("make_sample_records",
                                                  ROOT / "data" / "make_sample_records.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert gen.main(["--out", str(tmp_path)]) == 0
    for name in ("sample_sinkage.csv", "sample_shear_rubber.csv", "sample_shear_steel.csv"):
        assert (tmp_path / name).read_text() == (PACKAGE_DATA / name).read_text(), name
    assert gen.main(["--check"]) == 0


def test_data_files_are_documented_and_shipped():
    readme = (ROOT / "data" / "README.md").read_text(encoding="utf-8")
    files = sorted(p.name for p in PACKAGE_DATA.iterdir() if p.suffix in (".csv", ".toml"))
    for name in files + ["make_sample_records.py"]:
        assert name in readme, name
    for name in DATA_FILES.values():
        assert (PACKAGE_DATA / name).is_file()
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    setup = pyproject["tool"]["setuptools"]
    assert setup["package-dir"]["trackcalc.data"] == "data"  # installed from data/ itself
    globs = setup["package-data"]["trackcalc.data"]
    assert all(any(Path(f).match(g) for g in globs) for f in files)
    assert not (ROOT / "trackcalc" / "data").exists()  # one copy only, in data/


# ---------------------------------------------------------------------------
# bad records: file, line and column


SINKAGE_HEADER = "plate,shape,width_mm,length_mm,radius_mm,sinkage_mm,pressure_kPa"
GOOD_SINKAGE = [
    "A,rectangle,50,250,,10,50.0",
    "A,rectangle,50,250,,20,80.0",
    "B,circle,,,100,10,40.0",
    "B,circle,,,100,20,65.0",
]


def write_sinkage(tmp_path, rows, header=SINKAGE_HEADER, name="plates.csv"):
    p = tmp_path / name
    p.write_text("# test records\n" + header + "\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return p


BAD_SINKAGE = [
    # (header or None, row index to replace, replacement, line, column, words)
    ("plate,shape,width_mm,length_mm,radius_mm,pressure_kPa", None,
     [",".join(r.split(",")[:5] + r.split(",")[6:]) for r in GOOD_SINKAGE], 2,
     "sinkage_<m|cm|mm>", ["missing column"]),
    (None, 1, "A,rectangle,50,250,,abc,80.0", 4, "sinkage_mm", ["'abc' is not a number"]),
    (None, 1, "A,rectangle,50,250,,-20,80.0", 4, "sinkage_mm", ["sinkage must be > 0, not -20"]),
    (None, 0, "A,rectangle,50,250,,0,50.0", 3, "sinkage_mm", ["sinkage must be > 0, not 0"]),
    (None, 0, "A,rectangle,0,250,,10,50.0", 3, "width_mm", ["plate width must be > 0, not 0"]),
    (None, 2, "B,circle,,,-100,10,40.0", 5, "radius_mm", ["radius must be > 0, not -100"]),
    (None, 2, "B,circle,,,,10,40.0", 5, "radius_mm", ["empty cell"]),
    (None, 3, "B,circle,,,100,20,-65", 6, "pressure_kPa", ["pressure must be > 0, not -65"]),
    (None, 3, "B,circle,,,100,20,nan", 6, "pressure_kPa", ["not a finite number"]),
    (None, 1, "A,triangle,50,250,,20,80.0", 4, "shape", ["'triangle'"]),
    (None, 1, "A,rectangle,60,250,,20,80.0", 4, "width_mm", ["plate 'A' changes size",
                                                             "line 3"]),
    (None, 1, "A,rectangle,50,250,20,80.0", 4, None, ["6 cells", "7 columns"]),
    ("plate,shape,width_in,length_mm,radius_mm,sinkage_mm,pressure_kPa", None, None, 2,
     "width_in", ["unknown unit 'in'"]),
    ("plate,shape,width_mm,length_mm,sinkage_mm,pressure_kPa", None,
     [",".join(r.split(",")[:4] + r.split(",")[5:]) for r in GOOD_SINKAGE], 2,
     "radius_<m|cm|mm>", ["line 5 is a circular plate"]),
]


@pytest.mark.parametrize("header, index, row, line, column, words", BAD_SINKAGE,
                         ids=[f"{b[4]}-{b[5][0][:20]}" for b in BAD_SINKAGE])
def test_bad_sinkage_records_name_file_line_and_column(tmp_path, header, index, row, line,
                                                       column, words):
    rows = list(GOOD_SINKAGE)
    if index is not None:
        rows[index] = row
    elif row is not None:  # a whole new set of rows (for a changed header)
        rows = row
    path = write_sinkage(tmp_path, rows, header or SINKAGE_HEADER)
    with pytest.raises(RecordFileError) as info:
        read_sinkage_csv(path)
    err = info.value
    assert isinstance(err, CaseFileError)
    assert (err.path, err.line, err.column) == (str(path), line, column)
    msg = str(err)
    assert msg.startswith(f"{path}, line {line}") and "\n" not in msg
    if column:
        assert f"column {column}" in msg
    for w in words:
        assert w in msg, (w, msg)


def test_one_plate_size_where_k_c_and_k_phi_are_asked_for(tmp_path):
    path = write_sinkage(tmp_path, GOOD_SINKAGE[:2])
    assert read_sinkage_csv(path).plates == ["A"]  # fine for a per-plate fit
    with pytest.raises(RecordFileError, match=r"plates.csv, lines 3-4, column width_mm / "
                                              r"length_mm: 1 plate size \(b = 50 mm\): k_c and "
                                              r"k_phi need plates of 2 or more sizes"):
        read_sinkage_csv(path, min_plate_sizes=2)
    with pytest.raises(RecordFileError, match="lines 3-4"):
        read_sinkage_csv(path).fit()
    # a rectangle and a circle of the same b are one plate size in Bekker's law
    same = write_sinkage(tmp_path, GOOD_SINKAGE[:2] + ["C,circle,,,50,10,50.0"], name="s.csv")
    with pytest.raises(RecordFileError, match="column width_mm / length_mm / radius_mm"):
        read_sinkage_csv(same, min_plate_sizes=2)


def test_sinkage_defaults_and_units(tmp_path):
    path = write_sinkage(tmp_path, ["5,0.01,50000", "5,0.02,80000", "10,0.01,40000"],
                         header="width_cm,sinkage_m,pressure_Pa")
    rec = read_sinkage_csv(path)
    # cm to m is a multiplication (pint): to round-off
    assert rec.width.tolist() == pytest.approx([0.05, 0.05, 0.1], rel=1e-15)
    assert rec.plates == ["rectangle 50 mm", "rectangle 100 mm"]
    assert rec.pressure.tolist() == [50000.0, 80000.0, 40000.0]


SHEAR_HEADER = "test,normal_pressure_kPa,displacement_mm,shear_stress_kPa"
GOOD_SHEAR = ["a,10,0,0.0", "a,10,5,3.0", "a,10,10,5.0", "b,20,0,0.1", "b,20,5,6.0",
              "b,20,10,9.5"]

BAD_SHEAR = [
    ("test,normal_pressure_kPa,shear_stress_kPa", None,
     [",".join(r.split(",")[:2] + r.split(",")[3:]) for r in GOOD_SHEAR], 2,
     "displacement_<m|cm|mm>", ["missing column"]),
    (None, 2, "a,10,5,5.0", 5, "displacement_mm", ["does not increase", "5 after 5 on line 4"]),
    (None, 2, "a,10,4,5.0", 5, "displacement_mm", ["does not increase"]),
    (None, 1, "a,10,-5,3.0", 4, "displacement_mm", ["displacement must be >= 0, not -5"]),
    (None, 1, "a,12,5,3.0", 4, "normal_pressure_kPa", ["changes from 10 kPa (line 3)"]),
    (None, 1, "a,10,5,x", 4, "shear_stress_kPa", ["'x' is not a number"]),
    (None, 4, "a,20,15,6.0", 7, "test", ["record 'a' resumes after another record"]),
    (None, 0, "a,-10,0,0.0", 3, "normal_pressure_kPa", ["must be >= 0, not -10"]),
    (None, 0, ",10,0,0.0", 3, "test", ["empty cell"]),
]


@pytest.mark.parametrize("header, index, row, line, column, words", BAD_SHEAR,
                         ids=[f"{b[4]}-{b[5][0][:20]}" for b in BAD_SHEAR])
def test_bad_shear_records_name_file_line_and_column(tmp_path, header, index, row, line,
                                                     column, words):
    rows = list(GOOD_SHEAR)
    if index is not None:
        rows[index] = row
    elif row is not None:
        rows = row
    path = write_sinkage(tmp_path, rows, header or SHEAR_HEADER, name="shear.csv")
    with pytest.raises(RecordFileError) as info:
        read_shear_csv(path)
    err = info.value
    assert (err.line, err.column) == (line, column)
    msg = str(err)
    assert msg.startswith(f"{path}, line {line}, column {column}: ")
    for w in words:
        assert w in msg, (w, msg)


def test_shear_records_without_test_labels_split_at_pressure_changes(tmp_path):
    rows = [r.split(",", 1)[1] for r in GOOD_SHEAR]
    path = write_sinkage(tmp_path, rows, "normal_pressure_Pa,displacement_m,shear_stress_Pa",
                         name="shear.csv")
    rec = read_shear_csv(path)
    assert rec.records == ["p = 0.01 kPa", "p = 0.02 kPa"]
    again = write_sinkage(tmp_path, rows + ["10,20,1"], "normal_pressure_Pa,displacement_m,"
                          "shear_stress_Pa", name="again.csv")
    with pytest.raises(RecordFileError, match="line 9, column normal_pressure_Pa: .*label the "
                                              "tests in a 'test' column"):
        read_shear_csv(again)


def test_unreadable_files(tmp_path):
    with pytest.raises(RecordFileError, match="nope.csv: cannot read the file"):
        read_sinkage_csv(tmp_path / "nope.csv")
    bad = tmp_path / "bin.csv"
    bad.write_bytes(b"\xff\xfe\x00x")
    with pytest.raises(RecordFileError, match="not UTF-8"):
        read_shear_csv(bad)
    empty = tmp_path / "empty.csv"
    empty.write_text("# only a comment\n")
    with pytest.raises(RecordFileError, match="no header line"):
        read_shear_csv(empty)
    head = tmp_path / "head.csv"
    head.write_text(SHEAR_HEADER + "\n\n")
    with pytest.raises(RecordFileError, match="head.csv, line 1: no data rows"):
        read_shear_csv(head)
    dup = write_sinkage(tmp_path, ["1,1,1,1"], "sinkage_mm,pressure_kPa,width_mm,sinkage_mm",
                        name="dup.csv")
    with pytest.raises(RecordFileError, match="column sinkage_mm: the column appears twice"):
        read_sinkage_csv(dup)


# ---------------------------------------------------------------------------
# writing [soil] tables and case files


def test_soil_toml_round_trips_every_digit():
    soil = {"name": 'loam "A"\nwet', "c_a": 2736.2402312278823, "delta": 29.78660381147257,
            "K": 1e-05, "k_c": -12.5}
    text = soil_toml(soil, {"c_a": "Pa"}, header=["fitted", ""])
    assert text.startswith("# fitted\n#\n[soil]\n")
    assert tomllib.loads(text)["soil"] == soil
    with pytest.raises(InputError, match="non-finite"):
        soil_toml({"c_a": float("nan")})
    with pytest.raises(InputError, match="cannot write"):
        soil_toml({"c_a": [1.0]})


def test_fit_soil_toml_comments_and_steel_K():
    steel = read_shear_csv(sample_records("shear-steel")).fit("steel")
    text = fit_soil_toml(steel)
    soil = tomllib.loads(text)["soil"]
    assert set(soil) == {"c", "phi"}
    assert soil["phi"] == {"value": steel.soil["phi"],
                           "sd": steel.line.standard_error("phi")}
    assert "K (soil on soil, eq. 2.6)" in text and "not a case key" in text
    line = next(ln for ln in text.splitlines() if ln.startswith("phi ="))
    assert "# deg; 95 % interval [" in line
    with pytest.raises(InputError, match="per-plate fit gives no k_c"):
        fit_soil_toml(read_sinkage_csv(sample_records("sinkage")).fit(joint=False))


def test_case_text_replaces_only_the_soil_table(case):
    text = case_text(soil_toml({"c_a": 1.0e3, "delta": 20.0}))
    raw = tomllib.loads(text)
    assert raw["soil"] == {"c_a": 1000.0, "delta": 20.0}
    default = tomllib.loads(trackcalc.default_case_text())
    for table in ("vehicle", "track", "run"):
        assert raw[table] == default[table]
    with pytest.raises(InputError, match="exactly one"):
        case_text("[soil]\n", base_text="[vehicle]\n")


def test_fit_soil_toml_of_several_fits():
    sink = read_sinkage_csv(sample_records("sinkage")).fit()
    rubber = read_shear_csv(sample_records("shear-rubber")).fit("rubber")
    steel = read_shear_csv(sample_records("shear-steel")).fit("steel")
    text = fit_soil_toml([sink, rubber, steel], extra={"name": "fitted"})
    data = tomllib.loads(text)
    soil = data["soil"]
    assert {k: v["value"] if isinstance(v, dict) else v for k, v in soil.items()} == {
        "name": "fitted", **sink.soil, **rubber.soil, **steel.soil}
    assert list(soil)[0] == "name"
    assert text.count(", sd = ") == 8 and text.count("95 % interval") == 8
    # correlations within each fit only: k_c, k_phi, n jointly; c_a, delta of the line
    # through the peaks (the mean K is a fit of its own); c, phi of the steel line
    assert set(data["correlation"]) == {
        "soil.k_c, soil.k_phi", "soil.k_c, soil.n", "soil.k_phi, soil.n",
        "soil.c_a, soil.delta", "soil.c, soil.phi"}
    with pytest.raises(InputError, match=r"give \[soil\] c_a"):
        fit_soil_toml([rubber, rubber])
