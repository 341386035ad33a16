"""The sensitivity sheet and CSV of trackcalc.reports.sensitivitysheet: display units, a
sheet that prints on one page, a block and charts per slip (issue 17)."""

from __future__ import annotations

import io

import excel_helpers as xh  # tests/excel_helpers.py (tests/conftest.py puts tests/ on sys.path)
import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc.analysis.sensitivity import one_at_a_time, sobol_indices
from trackcalc.reports.sensitivitysheet import (
    build_sensitivity_workbook,
    display_table,
    sensitivity_csv_text,
    write_sensitivity_workbook,
)


@pytest.fixture(scope="module")
def study():
    case = trackcalc.default_case()
    oat = one_at_a_time(case, "uniform", [0.1, 0.3])
    return case, oat, sobol_indices(case, "uniform", [0.1, 0.3], n=16)


def test_display_table_is_the_si_table_in_display_units(study):
    _, oat, s = study
    t = display_table(oat, s)
    si = oat.table
    # one row per slip and key, in the same order; each value over its registry scale
    assert t["name"].tolist() == si["name"].tolist()
    np.testing.assert_allclose(t["value"], si["value"] / si["scale"], rtol=1e-15)
    np.testing.assert_allclose(t["high_value"], si["high_value"] / si["scale"], rtol=1e-15)
    np.testing.assert_allclose(t["swing"], si["swing"] / 1e3, rtol=1e-15)
    np.testing.assert_allclose(t["high_change"] * 1e3, si["high_result"] - si["base_result"],
                               rtol=1e-12, atol=1e-9)
    merged = t.merge(s.table[["slip", "name", "sd"]], on=["slip", "name"])
    np.testing.assert_allclose(merged["sobol_sd"], merged["sd"] / si.set_index(
        ["slip", "name"]).loc[list(zip(merged["slip"], merged["name"], strict=True)),
                              "scale"].to_numpy(), rtol=1e-15)


def test_csv_reads_back_after_its_comment_lines(study):
    case, oat, s = study
    text = sensitivity_csv_text(oat, s, case)
    back = pd.read_csv(io.StringIO(text), comment="#")
    pd.testing.assert_frame_equal(back[["slip", "name", "unit"]],
                                  display_table(oat, s)[["slip", "name", "unit"]])
    assert text.startswith("# trackcalc sensitivity study: which input moves the drawbar pull")


def test_a_block_and_two_charts_per_slip_one_without_sobol(study):
    case, oat, s = study
    ws = build_sensitivity_workbook(oat, s, case)["Sensitivity"]
    heads = [c.value for c in ws["A"] if isinstance(c.value, str) and c.value.startswith("At ")]
    assert [h.split(":")[0] for h in heads] == ["At slip 10 %", "At slip 30 %"]
    assert len(ws._charts) == 4
    ws = build_sensitivity_workbook(oat, None, case)["Sensitivity"]
    assert len(ws._charts) == 2
    header = next(r for r in ws.iter_rows() if r[0].value == "key")
    assert "ST" not in [c.value for c in header] and "Sobol sd" not in [c.value for c in header]


def test_the_sheet_prints_on_one_page(tmp_path):
    case = trackcalc.default_case().replace(track__pretension="1.8 kN")
    oat = one_at_a_time(case, "trapezoidal", 0.2)
    s = sobol_indices(case, "trapezoidal", 0.2, n=16)
    path = tmp_path / "in" / "sensitivity.xlsx"
    path.parent.mkdir()
    write_sensitivity_workbook(path, oat, s, case)
    (pdf,) = xh.convert([path], tmp_path / "pdf", "pdf")
    assert xh.pdf_pages(pdf) == 1
