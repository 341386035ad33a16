"""Record files whose columns say one thing and hold another (issue 17, fuzz findings).

The bevameter and traction readers trust a column's unit; when the numbers are in
another unit the fit looks fine and is wrong.  The readers warn, naming the column
and the unit that would make the result real.  Also: a file from Excel (a UTF-8
BOM), from an old Mac (CR-only lines) and values too large for a float once
converted to SI, which are counted, not lost.
"""

import warnings

import numpy as np
import pytest

from trackcalc import PlausibilityWarning
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import RecordFileError, read_shear_csv, read_sinkage_csv
from trackcalc.iotools.traction import SLIP_PCT_AS_FRACTION, read_traction_records


def relabel(tmp_path, kind, old, new, name="rec.csv"):
    """A sample record file whose header says ``new`` where it said ``old``."""
    lines = sample_records(kind).read_text(encoding="utf-8").splitlines()
    head = next(k for k, ln in enumerate(lines) if not ln.startswith("#"))
    assert old in lines[head]
    lines[head] = lines[head].replace(old, new)
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def plausibility(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [str(w.message) for w in caught if w.category is PlausibilityWarning]


def test_kpa_in_a_pressure_pa_column_names_the_column(tmp_path):
    path = relabel(tmp_path, "sinkage", "pressure_kPa", "pressure_Pa")
    fit, msgs = plausibility(lambda: read_sinkage_csv(path).fit())
    assert len(msgs) == 1, msgs
    assert msgs[0].startswith("fitted [soil] k_phi = ")
    assert f"{path}: column pressure_Pa in kPa? (pressure_kPa would give k_phi = " in msgs[0]
    # the k_phi the hint names is the fit of the file read in kPa
    right = read_sinkage_csv(sample_records("sinkage")).fit()
    assert f"k_phi = {right.soil['k_phi'] / 1e3:.6g} kN/m^(n+2))" in msgs[0]
    assert fit.soil["k_phi"] == pytest.approx(right.soil["k_phi"] / 1e3, rel=1e-6)


def test_mm_in_a_displacement_m_column_names_the_column(tmp_path):
    path = relabel(tmp_path, "shear-rubber", "displacement_mm", "displacement_m")
    fit, msgs = plausibility(lambda: read_shear_csv(path).fit())
    assert len(msgs) == 1 and msgs[0].startswith("fitted [soil] K = "), msgs
    assert "column displacement_m in mm? (displacement_mm would give K = " in msgs[0]
    assert fit.soil["K"] > 1.0  # metres: what the header says


def test_records_in_their_columns_units_do_not_warn():
    for reader, kind in ((read_sinkage_csv, "sinkage"), (read_shear_csv, "shear-rubber")):
        rec = reader(sample_records(kind))
        assert set(rec.columns.values()) <= set(rec.to_frame().columns) | {
            "sinkage_mm", "pressure_kPa", "normal_pressure_kPa", "displacement_mm",
            "shear_stress_kPa"}
        rec.fit()  # any warning is an error under the project's filterwarnings


def test_slip_fractions_in_a_percent_column_warn(tmp_path):
    # Excel's percent format shows 5 % and stores 0.05: exported as numbers, a slip_pct
    # column then holds fractions, and a calibrated K comes out a hundred times too small
    lines = sample_records("traction").read_text(encoding="utf-8").splitlines()
    head = next(k for k, ln in enumerate(lines) if not ln.startswith("#"))
    rows = [ln.split(",") for ln in lines[head + 1:]]
    for cells in rows:
        cells[1] = f"{float(cells[1]) / 100:g}"
    path = tmp_path / "fractions.csv"
    path.write_text("\n".join(lines[:head + 1] + [",".join(c) for c in rows]) + "\n")
    rec, msgs = plausibility(lambda: read_traction_records(path))
    assert len(msgs) == 1, msgs
    assert msgs[0].startswith(f"{path}, column slip_pct: every slip is "
                              f"{SLIP_PCT_AS_FRACTION:g} % or less (0.01 % to 0.4 %)")
    assert "Name the column slip for fractions" in msgs[0]
    np.testing.assert_allclose(rec.slip.max(), 0.004)  # read as the header says


def test_percent_slips_and_fractions_under_slip_do_not_warn(tmp_path):
    read_traction_records(sample_records("traction"))  # 1 % to 40 %: no warning
    path = tmp_path / "f.csv"
    path.write_text("slip,drawbar_pull_kN\n0.001,1\n0.004,2\n", encoding="utf-8")
    read_traction_records(path)  # tiny fractions under "slip": what the header says


def test_forces_beyond_the_float_range_in_newtons_are_counted(tmp_path):
    # 1e306 kN is a finite number as read, and infinite in N: no longer dropped unreported
    path = tmp_path / "t.csv"
    path.write_text("slip_pct,drawbar_pull_kN,tractive_effort_kN,weight_kN\n"
                    "10,12,13,24\n"
                    "20,1e306,14,24\n"  # the effort is kept, the pull flagged
                    "30,1e306,1e306,24\n"  # nothing usable: excluded
                    "40,15,16,1e306\n")  # the weight unusable: flagged, the row kept
    rec = read_traction_records(path)
    kind = "drawbar_pull beyond the range of a float once in SI"
    assert rec.flagged[kind] == [3]
    both = f"{kind} and tractive_effort beyond the range of a float once in SI"
    assert rec.excluded == {both: [4]}
    assert rec.flagged["weight beyond the range of a float once in SI"] == [5]
    assert rec.line.tolist() == [2, 3, 5] and np.isnan(rec.drawbar_pull[1])
    assert np.isnan(rec.weight[2]) and np.isfinite(rec.tractive_effort).all()
    report = rec.report()
    assert "4 data rows, 3 kept, 1 excluded" in report
    assert f"kept 1 row with {kind} (line 3)" in report


@pytest.mark.parametrize("ending", ["\r\n", "\r"], ids=["CRLF", "CR-only"])
@pytest.mark.parametrize("bom", [False, True], ids=["", "BOM"])
@pytest.mark.parametrize("kind", ["sinkage", "shear-rubber", "traction"])
def test_excel_and_old_mac_files_read_as_the_original(tmp_path, kind, ending, bom):
    # decided with the case files: line endings are normalised, a UTF-8 BOM is skipped
    text = sample_records(kind).read_text(encoding="utf-8")
    path = tmp_path / "copy.csv"
    path.write_bytes(("\ufeff" if bom else "").encode() + text.replace("\n", ending).encode())
    reader = {"sinkage": read_sinkage_csv, "shear-rubber": read_shear_csv,
              "traction": read_traction_records}[kind]
    a, b = reader(sample_records(kind)), reader(path)
    fa, fb = a.to_frame(), b.to_frame()
    if kind == "traction":  # the default run name is the file's stem
        fa, fb = fa.drop(columns="test"), fb.drop(columns="test")
    assert fa.equals(fb) and a.comments == b.comments  # the same numbers, bit for bit


def test_only_line_breaks_break_lines(tmp_path):
    # str.splitlines also breaks at form feeds, U+0085 and U+2028, which a cell or a
    # comment may hold: only CR and LF end a line of a record file
    path = tmp_path / "t.csv"
    path.write_text("# logger \x0c export\ntest,slip,drawbar_pull_kN\nrun\x851,0.1,5\n"
                    "run\u20282,0.2,6\n", encoding="utf-8")
    rec = read_traction_records(path)
    assert rec.comments == ("logger \x0c export",)
    assert rec.tests == ["run\x851", "run\u20282"] and rec.excluded == {}


@pytest.mark.parametrize("kind, column, cell", [
    ("sinkage", "pressure_kPa", "1e300"), ("sinkage", "sinkage_mm", "1e12"),
    ("shear-rubber", "shear_stress_kPa", "-1e300"), ("shear-rubber", "displacement_mm", "1e7")])
def test_a_cell_no_bevameter_measures_is_refused(tmp_path, kind, column, cell):
    # a pressure of 1e300 kPa leaked a numpy overflow warning from the fit (found by the
    # fuzzer); beyond 1 km or 1 GPa a cell is no measurement: refused with its line
    lines = sample_records(kind).read_text(encoding="utf-8").splitlines()
    head = next(k for k, ln in enumerate(lines) if not ln.startswith("#"))
    i = lines[head].split(",").index(column)
    cells = lines[head + 3].split(",")
    cells[i] = cell
    lines[head + 3] = ",".join(cells)
    path = tmp_path / "r.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    reader = read_sinkage_csv if kind == "sinkage" else read_shear_csv
    with pytest.raises(RecordFileError) as err:
        reader(path).fit()
    msg = str(err.value)
    assert msg.startswith(f"{path}, line {head + 4}, column {column}: ")
    assert f"{cell} is beyond any bevameter record (more than 1" in msg and "\n" not in msg
