"""Measured traction records (trackcalc.iotools.traction): units, runs, xlsx, messy rows.

Field data are messy: every row left out must be reported by kind with its
line, a malformed file must name the file (and line and column), and a
long logger file must read quickly.
"""

import time

import numpy as np
import pytest

from trackcalc import InputError
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import RecordFileError
from trackcalc.iotools.traction import TractionRecords, read_traction_records


def write(tmp_path, text, name="t.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_units_are_converted_to_si(tmp_path):
    path = write(tmp_path, "# field test, 2024\n"
                 "slip_pct,drawbar_pull_kN,tractive_effort_N,speed_km_h,sinkage_mm,weight_kN\n"
                 "10,12.5,20000,3.6,45,100\n"
                 "20,15,22000,7.2,50,100\n")
    rec = read_traction_records(path)
    assert isinstance(rec, TractionRecords)
    assert rec.comments == ("field test, 2024",)
    np.testing.assert_allclose(rec.slip, [0.1, 0.2])
    np.testing.assert_allclose(rec.drawbar_pull, [12.5e3, 15e3])
    np.testing.assert_allclose(rec.tractive_effort, [20e3, 22e3])
    np.testing.assert_allclose(rec.speed, [1.0, 2.0])
    np.testing.assert_allclose(rec.sinkage, [0.045, 0.050])
    np.testing.assert_allclose(rec.weight, [100e3, 100e3])
    assert rec.per_track == {"drawbar_pull": False, "tractive_effort": False}
    assert rec.line.tolist() == [3, 4]
    assert rec.tests == ["t"]  # no test column: the file's stem
    assert rec.excluded == {} and rec.flagged == {}
    frame = rec.to_frame()
    assert list(frame.columns) == ["test", "slip", "drawbar_pull_N", "tractive_effort_N",
                                   "speed_m_s", "sinkage_m", "weight_N", "line"]


def test_slip_as_a_fraction_and_forces_per_track(tmp_path):
    path = write(tmp_path, "slip,drawbar_pull_per_track_kN,tractive_effort_N\n"
                 "0.1,5,20000\n0.2,6,21000\n")
    rec = read_traction_records(path)
    np.testing.assert_allclose(rec.slip, [0.1, 0.2])
    assert rec.per_track == {"drawbar_pull": True, "tractive_effort": False}
    np.testing.assert_allclose(rec.drawbar_pull, [5e3, 6e3])  # kept per track
    assert "drawbar_pull_per_track_N" in rec.to_frame().columns
    total = rec.vehicle_totals(2)
    np.testing.assert_allclose(total.drawbar_pull, [10e3, 12e3])
    np.testing.assert_allclose(total.tractive_effort, [20e3, 21e3])  # a total already
    assert total.per_track == {"drawbar_pull": False, "tractive_effort": False}
    np.testing.assert_allclose(rec.drawbar_pull, [5e3, 6e3])  # the original is unchanged
    for bad in (0, 1.5, "2", True):
        with pytest.raises(InputError, match="n_tracks"):
            rec.vehicle_totals(bad)


def test_a_european_csv_with_semicolons_and_decimal_commas(tmp_path):
    rec = read_traction_records(write(tmp_path, "slip_pct;drawbar_pull_kN\n12,5;3,25\n"))
    # % and kN are converted (a division, a multiplication): to round-off
    assert rec.slip.tolist() == pytest.approx([0.125], rel=1e-15)
    assert rec.drawbar_pull.tolist() == pytest.approx([3250.0], rel=1e-15)


def test_several_runs_and_select(tmp_path):
    path = write(tmp_path, "test,slip,drawbar_pull_N\n"
                 "a,0.1,100\na,0.2,200\nb,0.1,110\nb,0.3,310\nc,0.2,220\n")
    rec = read_traction_records(path)
    assert rec.tests == ["a", "b", "c"]
    sub = rec.select(["a", "c"])
    assert sub.tests == ["a", "c"]
    assert sub.line.tolist() == [2, 3, 6]
    np.testing.assert_allclose(sub.drawbar_pull, [100, 200, 220])
    assert rec.select("b").slip.tolist() == [0.1, 0.3]  # parsed, not converted: exact
    with pytest.raises(InputError, match="no test 'd'"):
        rec.select("d")


def test_xlsx_first_sheet_with_excel_row_numbers(tmp_path):
    openpyxl = pytest.importorskip("openpyxl")
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.append(["# rig test, synthetic"])
    ws.append(["test", "slip_pct", "drawbar_pull_per_track_kN"])
    ws.append(["r1", 5, 4.5])
    ws.append(["r1", -2, 0.1])  # braking: excluded
    ws.append([None, None, None])  # blank row: skipped
    ws.append(["r2", 10, "n/a"])  # a text cell in a number column: excluded
    ws.append(["# sensor re-zeroed"])  # a comment below the header: not a data row
    ws.append(["r2", 15, 6.0])
    other = wb.create_sheet("other")
    other.append(["nothing", "here"])
    path = tmp_path / "rig.xlsx"
    wb.save(path)
    rec = read_traction_records(path)
    assert rec.comments == ("rig test, synthetic", "sensor re-zeroed")
    assert rec.tests == ["r1", "r2"]
    np.testing.assert_allclose(rec.slip, [0.05, 0.15])
    np.testing.assert_allclose(rec.drawbar_pull, [4.5e3, 6e3])
    assert rec.per_track == {"drawbar_pull": True}
    assert rec.line.tolist() == [3, 8]
    assert rec.excluded == {"negative slip": [4], "non-numeric drawbar_pull": [6]}


def test_each_messy_kind_is_reported_with_counts_and_lines(tmp_path):
    path = write(tmp_path, "# messy\n"
                 "test,slip,drawbar_pull_N\n"
                 "a,0.1,100\n"      # 3 kept
                 "a,,200\n"         # 4 missing slip
                 "a,NaN,200\n"      # 5 missing slip
                 "a,-0.02,5\n"      # 6 negative slip
                 "a,-0.01,5\n"      # 7 negative slip
                 "a,1.2,300\n"      # 8 slip above 1
                 "a,0.2,nan\n"      # 9 missing force
                 "a,0.3,\n"         # 10 missing force
                 "a,0.3,#VALUE!\n"  # 11 non-numeric force
                 "a,0.1,100\n"      # 12 a duplicate of line 3, kept
                 "a,x,100\n"        # 13 non-numeric slip
                 "a,0.4,400\n")     # 14 kept
    rec = read_traction_records(path)
    assert rec.line.tolist() == [3, 12, 14]
    assert rec.n_rows == 12
    assert rec.excluded == {"missing slip": [4, 5], "negative slip": [6, 7],
                            "slip above 1": [8], "missing drawbar_pull": [9, 10],
                            "non-numeric drawbar_pull": [11], "non-numeric slip": [13]}
    assert rec.flagged == {"duplicated cells": [12]}
    report = rec.report()
    assert "12 data rows, 3 kept, 9 excluded" in report
    assert "excluded 2 rows with negative slip (lines 6, 7)" in report
    assert "excluded 1 row with slip above 1 (line 8)" in report
    assert "kept 1 row with duplicated cells (line 12)" in report
    dropped = read_traction_records(path, duplicates="drop")
    assert dropped.line.tolist() == [3, 14]
    assert dropped.excluded["duplicated cells"] == [12]


def test_a_line_cut_short_is_excluded_not_raised(tmp_path):
    path = write(tmp_path, "test,slip,drawbar_pull_N\nA,0.1,100\nA,0.2,200,7\nA,0.3,300\nA,0.")
    rec = read_traction_records(path)
    assert rec.line.tolist() == [2, 4]
    assert rec.excluded == {"a wrong number of cells": [3, 5]}
    assert rec.n_rows == 4
    assert "excluded 2 rows with a wrong number of cells (lines 3, 5)" in rec.report()


def test_report_shows_the_first_lines_of_a_long_list(tmp_path):
    rows = "".join(f"{-0.01 * (k + 1):.2f},{k}\n" for k in range(12))
    rec = read_traction_records(write(tmp_path, "slip,drawbar_pull_N\n0.1,1\n" + rows))
    assert rec.excluded["negative slip"] == list(range(3, 15))
    assert "excluded 12 rows with negative slip (lines 3, 4, 5, 6, 7, ...)" in rec.report()


def test_a_bad_optional_cell_keeps_the_row_and_is_flagged(tmp_path):
    rec = read_traction_records(write(tmp_path, "slip,drawbar_pull_N,speed_km_h\n"
                                      "0.1,100,3.6\n0.2,200,fast\n0.3,300,\n"))
    assert rec.line.tolist() == [2, 3, 4]
    assert rec.speed[0] == pytest.approx(1.0)
    assert np.isnan(rec.speed[1:]).all()
    assert rec.flagged == {"non-numeric speed": [3]}


@pytest.mark.parametrize("text, line, match", [
    ("drawbar_pull_N\n100\n", 1, "missing column: slip"),
    ("slip,speed_km_h\n0.1,3\n", 1, "no measured force"),
    ("slip,drawbar_pull_lbf\n0.1,3\n", 1, "unknown unit 'lbf'"),
    ("slip_frac,drawbar_pull_N\n0.1,3\n", 1, "unknown unit 'frac'"),
    ("slip,drawbar_pull_N,speed_mph\n0.1,3,2\n", 1, "unknown unit 'mph'"),
    ("slip,drawbar_pull_N,drawbar_pull_per_track_kN\n0.1,3,2\n", 1, "given twice"),
    ("# only a header\nslip,drawbar_pull_N\n", 2, "no data rows"),
    ("slip_,drawbar_pull_N\n0.1,3\n", 1, "unknown unit"),
    ("slip,drawbar_pull_N\n-0.1,3\nnan,4\n", "2-3", "no usable row"),
])
def test_malformed_files_raise_naming_file_and_line(tmp_path, text, line, match):
    path = write(tmp_path, text, "bad.csv")
    with pytest.raises(RecordFileError, match=match) as info:
        read_traction_records(path)
    assert info.value.path == str(path)
    assert info.value.line == line
    assert str(path) in str(info.value)


def test_a_missing_file_and_a_bad_xlsx_raise(tmp_path):
    with pytest.raises(RecordFileError, match="cannot read"):
        read_traction_records(tmp_path / "none.csv")
    bad = write(tmp_path, "not a workbook", "bad.xlsx")
    with pytest.raises(RecordFileError, match="bad.xlsx"):
        read_traction_records(bad)


def test_a_35000_row_file_reads_quickly(tmp_path):
    rng = np.random.default_rng(1)
    n = 35_000
    slip = np.round(rng.uniform(-0.05, 1.05, n), 5)  # as written: the tests below agree
    pull = 1e4 * (1 - np.exp(-slip / 0.1)) + rng.normal(size=n) * 300
    lines = [f"run{k % 3},{s:.5f},{f:.1f}\n"
             for k, (s, f) in enumerate(zip(slip, pull, strict=True))]
    path = write(tmp_path, "test,slip,drawbar_pull_N\n" + "".join(lines))
    start = time.perf_counter()
    rec = read_traction_records(path)
    elapsed = time.perf_counter() - start
    assert elapsed < 3.0, elapsed
    kept = (slip >= 0) & (slip <= 1)
    assert len(rec) == kept.sum()
    assert len(rec.excluded["negative slip"]) == (slip < 0).sum()
    assert len(rec.excluded["slip above 1"]) == (slip > 1).sum()
    assert rec.tests == ["run0", "run1", "run2"]


def test_the_shipped_sample(tmp_path):
    rec = read_traction_records(sample_records("traction"))
    assert any("SYNTHETIC" in c for c in rec.comments)
    assert rec.tests == ["run1", "run2", "run3"]
    assert len(rec) == 121  # 3 x 40 slips plus the kept duplicate
    assert {k: len(v) for k, v in rec.excluded.items()} == {"negative slip": 1}
    assert {k: len(v) for k, v in rec.flagged.items()} == {"missing drawbar_pull": 1,
                                                          "duplicated cells": 1}
    # the row without a drawbar pull keeps its tractive effort
    lost = rec.line == rec.flagged["missing drawbar_pull"][0]
    assert np.isnan(rec.drawbar_pull[lost]).all() and np.isfinite(rec.tractive_effort[lost]).all()
    assert np.isfinite(rec.tractive_effort).all()
    assert sorted(set(rec.weight.tolist())) == [24e3, 30e3]
    assert rec.slip.min() >= 0.01 and rec.slip.max() <= 0.40


def test_a_row_lacking_one_force_is_kept_for_the_other(tmp_path):
    path = write(tmp_path, "slip,drawbar_pull_kN,tractive_effort_kN\n"
                           "0.1,5.0,6.0\n"       # 2 both
                           "0.2,nan,7.0\n"       # 3 no pull: kept for the effort
                           "0.3,6.0,x\n"         # 4 effort not a number: kept for the pull
                           "0.4,,\n")            # 5 neither: excluded
    rec = read_traction_records(path)
    assert rec.line.tolist() == [2, 3, 4]
    assert rec.excluded == {"missing drawbar_pull and missing tractive_effort": [5]}
    assert rec.flagged == {"missing drawbar_pull": [3], "non-numeric tractive_effort": [4]}
    assert rec.drawbar_pull[1] != rec.drawbar_pull[1]  # NaN
    assert rec.tractive_effort.tolist()[:2] == pytest.approx([6000.0, 7000.0], rel=1e-15)  # kN
    assert "kept 1 row with missing drawbar_pull (line 3)" in rec.report()
