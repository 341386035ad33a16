"""The field-test workbooks and CSV (reports.fieldbook) and the calibrated TOML (iotools.soiltoml).

Values are read back with openpyxl and compared with the Comparison and
TractionFit they were written from; LibreOffice (``excel_helpers``) checks
that the residual formulas recalculate to measured - model; it skips without
LibreOffice, except in CI.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
import warnings
from types import SimpleNamespace

import excel_helpers as xh  # tests/excel_helpers.py (tests/conftest.py puts tests/ on sys.path)
import numpy as np
import openpyxl
import pandas as pd
import pytest

import trackcalc
from trackcalc.analysis import calibrate_traction, compare_traction
from trackcalc.core.errors import CaseFileError
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.soiltoml import traction_case_toml, traction_fit_toml
from trackcalc.iotools.traction import read_traction_records
from trackcalc.reports import fieldbook

SHEETS = ["Summary", "Charts", "Records", "Curves", "Chart data"]


@pytest.fixture(scope="module")
def records():
    return read_traction_records(sample_records("traction"))


@pytest.fixture(scope="module")
def comparison(records):
    return compare_traction(trackcalc.default_case(), records, ["uniform", "trapezoidal"])


@pytest.fixture(scope="module")
def traction_fit(records):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return calibrate_traction(trackcalc.default_case(), records, "trapezoidal",
                                  "K, internal_loss", loss="soft_l1")


@pytest.fixture(scope="module")
def books(comparison, traction_fit, tmp_path_factory):
    folder = tmp_path_factory.mktemp("fieldbooks")
    cmp_path = fieldbook.write_comparison_workbook(folder / "compare.xlsx", comparison)
    fit_path = fieldbook.write_traction_workbook(folder / "fit.xlsx", traction_fit)
    return {"compare": cmp_path, "fit": fit_path}


def stored(values):
    """What openpyxl stores of floats: 16 significant digits (``"%.16g"``, openpyxl's
    ``safe_string``), so a value reads back as ``float("%.16g" % v)``, not always ``v``.

    The tests compare the cells exactly with this: the same formatting and parsing of the
    same numbers, which gives the same bits on any machine."""
    return [float(f"{v:.16g}") if isinstance(v, float) else v for v in values]


def _records_columns(ws):
    """Header text -> column index of the Records sheet (headers on row 3)."""
    return {c.value: c.column for c in ws[3] if c.value}


def test_sheets_in_order(books):
    for path in books.values():
        assert xh.load_formulas(path).sheetnames == SHEETS


def test_records_hold_measured_and_model_values_in_kN_exactly(books, comparison,
                                                              traction_fit):
    cases = {"compare": [(m, comparison, m) for m in comparison.models],
             "fit": [("trapezoidal (start)", traction_fit.start, "trapezoidal"),
                     ("trapezoidal (calibrated)", traction_fit.calibrated, "trapezoidal")]}
    for name, variants in cases.items():
        ws = xh.load_formulas(books[name])["Records"]
        cols = _records_columns(ws)
        pts = variants[0][1].points
        assert ws.max_row == 3 + len(pts)
        got = list(ws.iter_rows(min_row=4, values_only=True))
        measured = [r[cols["measured [kN]"] - 1] for r in got]
        assert measured == stored((pts["measured_N"] / 1e3).tolist())
        assert [r[cols["slip i [-]"] - 1] for r in got] == stored(pts["slip"].tolist())
        assert [r[0] for r in got] == pts["test"].tolist()
        assert [r[1] for r in got] == pts["line"].tolist()
        for label, cmp, model in variants:
            col = cols[f"{label} [kN]"]
            assert [r[col - 1] for r in got] == stored((cmp.points[f"{model}_N"] / 1e3).tolist())


def test_residuals_are_formulas_measured_minus_model(books):
    ws = xh.load_formulas(books["fit"])["Records"]
    cols = _records_columns(ws)
    from openpyxl.utils import get_column_letter as L

    for label in ("trapezoidal (start)", "trapezoidal (calibrated)"):
        model, res = cols[f"{label} [kN]"], cols[f"residual {label} [kN]"]
        for r in (4, 50, ws.max_row):
            assert ws.cell(r, res).value == f"=F{r}-{L(model)}{r}"


def test_summary_lists_estimates_intervals_correlation_and_metrics(books, traction_fit):
    ws = xh.load_formulas(books["fit"])["Summary"]
    rows = [tuple(c for c in r) for r in ws.iter_rows(values_only=True)]
    for name, est, se, lo, hi, unit in traction_fit.fit.rows():
        row = next(r for r in rows if r[0] == name and r[2] is not None
                   and isinstance(r[2], float))
        assert row[2:7] == (*stored([float(est), float(se), float(lo), float(hi)]), unit)
    text = "\n".join(str(v) for r in rows for v in r if v is not None)
    assert "soft_l1, f_scale = 236.5 N" in text
    assert "R² = 0.990800" in text
    assert "excluded 1 row with negative slip (line 54)" in text
    assert "solved exactly at 40 distinct slips" in text
    assert "Correlation of the estimates" in text
    k_row = next(r for r in rows if r[0] == "K" and r[2] is not None
                 and not isinstance(r[1], str))
    assert k_row[1] == 1.0 and math.isclose(k_row[2], traction_fit.correlation[0, 1])
    n_metric_rows = sum(1 for r in rows if r[0] in ("trapezoidal (start)",
                                                     "trapezoidal (calibrated)"))
    assert n_metric_rows == 2 * len(traction_fit.start.metrics)


def test_warnings_are_in_words(tmp_path, records):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tf = calibrate_traction(trackcalc.default_case(), records.select(["run1"])
                                if hasattr(records, "select") else records, "uniform",
                                "c_a, delta")
    assert tf.fit.warnings
    ws = xh.load_formulas(fieldbook.write_traction_workbook(tmp_path / "w.xlsx", tf))["Summary"]
    shown = [r[1] for r in ws.iter_rows(values_only=True) if r[0] == "warning"]
    assert shown == list(tf.fit.warnings)


def test_every_sheet_has_print_setup(books):
    for path in books.values():
        for ws in xh.load_formulas(path).worksheets:
            assert ws.print_area, ws.title
            assert ws.sheet_properties.pageSetUpPr.fitToPage, ws.title
            assert ws.page_setup.fitToWidth == 1 and ws.page_setup.fitToHeight == 0, ws.title
            assert int(ws.page_setup.paperSize) == int(ws.PAPERSIZE_A4), ws.title
            assert ws.oddFooter.right.text == "page &P of &N", ws.title
            assert ws.oddFooter.center.text == "&A", ws.title
            if ws.title not in ("Summary", "Charts"):
                assert ws.freeze_panes == "A4", ws.title
                # the data sheets print nothing by default: one empty cell right of the table
                (ref,) = re.findall(r"!\$([A-Z]+)\$1$", ws.print_area)
                col = openpyxl.utils.column_index_from_string(ref)
                assert col > ws.max_column and ws.print_title_rows is None, ws.title
                assert "not printed by default" in ws["A2"].value, ws.title


def test_charts_points_with_curves_and_residuals(books, comparison):
    ws = xh.load_formulas(books["compare"])["Charts"]
    charts = ws._charts
    assert len(charts) == 2 * len(comparison.quantities)
    weights = comparison.points["weight_N"].nunique()
    main = charts[0]
    # measured (markers, one series per weight), then a line per model and weight
    assert len(main.series) == weights + weights * len(comparison.models)
    for s in main.series[:weights]:
        assert s.marker.symbol != "none" and s.graphicalProperties.line.noFill
    for s in main.series[weights:]:  # read back, "none" may come as None
        assert s.marker.symbol in (None, "none") and not s.graphicalProperties.line.noFill
    assert all(s.marker.symbol not in (None, "none") for s in charts[1].series)


def test_csv_round_trip(tmp_path, comparison):
    path = fieldbook.write_comparison_csv(tmp_path / "points.csv", comparison)
    text = path.read_text(encoding="utf-8")
    head = [ln for ln in text.splitlines() if ln.startswith("#")]
    assert "# case: <built-in default>" in head
    assert any("uniform model: solved exactly" in ln for ln in head)
    # the file holds 17 significant digits (%.17g), and Python's float() (the python engine)
    # reads each back as the very float written, on any machine; the C engine's own parser
    # need not round every 17-digit number correctly, so exact would then test the parser
    back = pd.read_csv(path, comment="#", engine="python")
    pd.testing.assert_frame_equal(back, comparison.points, check_exact=True,
                                  check_dtype=False)


def test_calibrated_toml_fragment_matches_fit_soil_toml_form(traction_fit):
    text = traction_fit_toml(traction_fit, records_file="field.csv")
    data = tomllib.loads(text)
    fit = traction_fit.fit
    se_k, se_loss = fit.standard_error("K"), fit.standard_error("internal_loss")
    assert data == {
        "soil": {"K": {"value": traction_fit.case.soil.K, "sd": se_k}},
        "track": {"internal_loss": {"value": traction_fit.case.track.internal_loss,
                                    "sd": se_loss}},
        "correlation": {"soil.K, track.internal_loss": float(fit.correlation[0, 1])}}
    lo, hi = fit.interval("K")
    k_line = next(ln for ln in text.splitlines() if ln.startswith("K = "))
    assert k_line == (f"K = {{ value = {traction_fit.case.soil.K!r}, sd = {se_k!r} }}  # m; "
                      f"95 % interval [{lo:.6g}, {hi:.6g}]")
    assert "traction records field.csv" in text
    assert "loss soft_l1, f_scale = 236.5 N; no binning." in text
    assert f"R² = {fit.r_squared:.6f}" in text


def test_calibrated_case_file_loads_back_exactly(tmp_path, traction_fit):
    path = tmp_path / "calibrated.toml"
    path.write_text(traction_case_toml(traction_fit), encoding="utf-8")
    back = trackcalc.load_case(path)
    # the TOML holds repr's digits, which tomllib parses back to the same floats: exact
    assert dataclasses.replace(back, origin="", uncertainty=None) == dataclasses.replace(
        traction_fit.case, origin="")
    assert repr(back.soil.K) == repr(traction_fit.fit["K"])
    assert repr(back.track.internal_loss) == repr(traction_fit.fit["internal_loss"])
    # the calibrated keys carry the calibration's standard errors and correlation
    fit = traction_fit.fit
    assert back.uncertainty.names == ("soil.K", "track.internal_loss")
    assert back.uncertainty.sd == tuple(float(s) for s in fit.standard_errors)
    assert back.uncertainty.correlation[0][1] == float(fit.correlation[0, 1])


def test_a_failed_write_leaves_no_file_and_an_old_one_untouched(tmp_path, monkeypatch,
                                                                comparison, traction_fit):
    old = tmp_path / "old.xlsx"
    old.write_bytes(b"the old workbook")
    xh.fail_after_saving(monkeypatch)
    with pytest.raises(RuntimeError, match="disk on fire"):
        fieldbook.write_comparison_workbook(tmp_path / "new.xlsx", comparison)
    with pytest.raises(RuntimeError, match="disk on fire"):
        fieldbook.write_traction_workbook(old, traction_fit)
    assert old.read_bytes() == b"the old workbook"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.xlsx"]


def test_bad_paths_are_one_line_errors(tmp_path, comparison):
    with pytest.raises(CaseFileError, match="must end in .xlsx"):
        fieldbook.write_comparison_workbook(tmp_path / "r.xls", comparison)
    with pytest.raises(CaseFileError, match="does not exist"):
        fieldbook.write_comparison_workbook(tmp_path / "no" / "r.xlsx", comparison)
    with pytest.raises(CaseFileError, match="does not exist"):
        fieldbook.write_comparison_csv(tmp_path / "no" / "r.csv", comparison)


def _large_records(n, seed=1):
    rng = np.random.default_rng(seed)
    slip = rng.uniform(0.0, 0.4, n)
    pull = 30e3 * (1 - np.exp(-slip / 0.04)) + rng.normal(0, 500, n)
    return SimpleNamespace(slip=slip, forces={"drawbar_pull": pull, "tractive_effort": pull + 2e3},
                           per_track={"drawbar_pull": False, "tractive_effort": False},
                           test=np.array(["big"] * n), line=np.arange(2, n + 2), weight=None)


def test_35000_points_are_all_written_and_charts_are_thinned(tmp_path):
    # how long it takes is bench/bench_calibrate.py's measure, not a test's
    cmp = compare_traction(trackcalc.default_case(), _large_records(35_000), "uniform")
    path = fieldbook.write_comparison_workbook(tmp_path / "big.xlsx", cmp)
    wb = xh.load_formulas(path)
    assert wb["Records"].max_row == 3 + 70_000
    k = math.ceil(35_000 / fieldbook.CHART_POINTS)
    assert wb["Chart data"].max_row == 3 + 2 * len(range(0, 35_000, k))
    assert f"every {k}th of 35,000 points" in str(wb["Charts"]._charts[0].title.tx.rich.p[0].r[0].t)


@pytest.fixture(scope="module")
def recalculated(books, tmp_path_factory):
    xh.require_soffice()
    out = xh.recalculate(list(books.values()), tmp_path_factory.mktemp("lo-out"))
    return dict(zip(books, out, strict=True))


def test_libreoffice_recalculates_the_residuals(recalculated, comparison, traction_fit):
    expected = {"compare": [(m, comparison, m) for m in comparison.models],
                "fit": [("trapezoidal (start)", traction_fit.start, "trapezoidal"),
                        ("trapezoidal (calibrated)", traction_fit.calibrated, "trapezoidal")]}
    for name, variants in expected.items():
        ws = xh.load_values(recalculated[name])["Records"]
        cols = _records_columns(ws)
        rows = list(ws.iter_rows(min_row=4, values_only=True))
        measured = np.array([r[cols["measured [kN]"] - 1] for r in rows])
        for label, cmp, model in variants:
            got = np.array([r[cols[f"residual {label} [kN]"] - 1] for r in rows], dtype=float)
            want = measured - (cmp.points[f"{model}_N"] / 1e3).to_numpy()
            # LibreOffice keeps 15 significant digits of the inputs it reads
            scale = np.maximum(np.abs(want), np.abs(measured))
            assert np.all(np.abs(got - want) <= 1e-9 * scale), label
            assert np.allclose(got, cmp.points[f"{model}_residual_N"] / 1e3, rtol=1e-9,
                               atol=1e-9)


def test_the_workbooks_print_their_summary_and_charts(books, tmp_path):
    """LibreOffice prints the Summary and the Charts of each: 2 pages (the calibration
    workbook printed 24 before, 22 of them its data sheets)."""
    pdfs = xh.convert(list(books.values()), tmp_path / "pdf", "pdf")
    for pdf in pdfs:
        assert xh.pdf_pages(pdf) == 2, pdf


def test_data_sheets_print_their_head_when_asked(comparison, tmp_path, monkeypatch):
    monkeypatch.setattr(fieldbook, "PRINT_DATA", True)
    monkeypatch.setattr(fieldbook, "PRINT_RECORDS", 50)
    wb = xh.load_formulas(fieldbook.write_comparison_workbook(tmp_path / "p.xlsx", comparison))
    for name in ("Records", "Chart data"):
        assert wb[name].print_area.startswith(f"'{name}'!$A$1:") and \
            wb[name].print_area.endswith("$53"), name
        assert wb[name].print_title_rows == "$3:$3"
    assert "the print area holds the first 50 of" in wb["Records"]["A2"].value


def test_calibration_charts_have_room(books):
    """Legends under the plot, hollow small markers over which the lines show, the slip axis
    ending with the curves."""
    wb = xh.load_formulas(books["fit"])
    curves = wb["Curves"]
    top = max(c.value for c in curves["C"][3:] if isinstance(c.value, float))
    for ch in wb["Charts"]._charts:
        assert ch.legend.position == "b"
        assert ch.x_axis.scaling.max == pytest.approx(top, rel=1e-12)
        assert ch.title.tx.rich.p[0].r[0].rPr.sz == 1100  # 11 pt, not two lines of 14
    measured = [s for s in wb["Charts"]._charts[0].series if "Chart data" in s.yVal.numRef.f]
    assert measured and all(s.marker.graphicalProperties.noFill for s in measured)
    assert all(s.marker.size == 3 for s in measured)
