"""The workbook reader's edges (trackcalc.iotools.workbook_reader): the Uncertainty sheet's
unit column, the cells its messages name, and the keys of the Inputs sheet that are no keys.

A workbook is written once per module from a case with uncertain values (the uniform model
only: quick), and each test edits a copy with openpyxl.  An sd read in the SI unit the
workbook writes is passed on unchanged, and compared exactly (the same float, read back
from the file); one typed in another unit is converted by pint, a multiplication by a
power of ten, and compared at 1e-15 relative.
"""

from __future__ import annotations

import dataclasses

import openpyxl
import pytest

import trackcalc
from trackcalc import CaseFileError
from trackcalc.iotools.workbook_reader import read_workbook
from trackcalc.models.case import Uncertainty
from trackcalc.reports.workbook import write_workbook


@pytest.fixture(scope="module")
def book(tmp_path_factory):
    """A uniform-only workbook of the default case with sd on K and the pretension."""
    case = dataclasses.replace(trackcalc.default_case(), uncertainty=Uncertainty(
        ("soil.K", "track.pretension"), (0.002, 300.0), ((1.0, 0.0), (0.0, 1.0))))
    return write_workbook(case, tmp_path_factory.mktemp("wb") / "unc.xlsx", models="uniform")


def _rows(ws):
    """``{key: row}`` of a sheet's column A."""
    return {ws.cell(r, 1).value: r for r in range(1, ws.max_row + 1)
            if isinstance(ws.cell(r, 1).value, str)}


def edited(book, tmp_path, uncertainty=None, inputs=None, name="edited.xlsx"):
    """A copy of ``book`` with Uncertainty rows ``{key: (sd, unit)}`` and Inputs key cells
    ``{old key: new key}`` changed."""
    wb = openpyxl.load_workbook(book)
    ws = wb["Uncertainty"]
    rows = _rows(ws)
    for key, (sd, unit) in (uncertainty or {}).items():
        r = rows.get(key)
        if r is None:  # a new row below the last sd row
            r = max(rows["soil.K"], rows["track.pretension"]) + 1
            ws.insert_rows(r)
            ws.cell(r, 1, key)
            rows = _rows(ws)
        ws.cell(r, 2, sd)
        ws.cell(r, 3, unit)
    inp = wb["Inputs"]
    for old, new in (inputs or {}).items():
        inp.cell(_rows(inp)[old], 1, new)
    out = tmp_path / name
    wb.save(out)
    return out


def test_the_written_sds_read_back_to_every_digit(book):
    unc = read_workbook(book).case.uncertainty
    assert unc.names == ("soil.K", "track.pretension")
    assert unc.sd == (0.002, 300.0)  # the SI unit of the sheet: the same floats


@pytest.mark.parametrize("sd, unit, want", [
    (2, "mm", 0.002),          # issue 17: read as 2 m before
    (0.2, "cm", 0.002),
    ("2,5", "mm", 0.0025),     # a decimal comma in a text cell
    ("2 mm", "m", 0.002),      # a text that carries its own unit is taken as written
    (0.002, "m", 0.002),
    (0.002, "-", 0.002),
    (0.002, None, 0.002),
])
def test_an_sd_is_read_in_the_unit_of_its_row(book, tmp_path, sd, unit, want):
    path = edited(book, tmp_path, {"soil.K": (sd, unit)})
    got = read_workbook(path).case.uncertainty.sd_of("soil.K")
    assert got == pytest.approx(want, rel=1e-15)


def test_a_force_sd_in_kN(book, tmp_path):
    path = edited(book, tmp_path, {"track.pretension": (0.5, "kN")})
    # issue 17: 0.5 "kN" was read as 0.5 N
    assert read_workbook(path).case.uncertainty.sd_of("track.pretension") == pytest.approx(
        500.0, rel=1e-15)


@pytest.mark.parametrize("sd, unit, words", [
    (-2, "mm", '[soil] K sd = "-2 mm" is negative'),
    (2, "kPa", "[soil] K sd = '2 kPa' has units of"),
    (2, "parsecs per fortnight", "[soil] K sd = '2 parsecs per fortnight'"),
    (2, 3, "the unit 3 is not a unit's name, such as mm"),
    (-0.002, "m", "[soil] K sd = -0.002 is negative"),
])
def test_an_error_in_an_sd_names_its_cell_on_the_uncertainty_sheet(book, tmp_path, sd, unit,
                                                                     words):
    path = edited(book, tmp_path, {"soil.K": (sd, unit)})
    with pytest.raises(CaseFileError) as info:
        read_workbook(path)
    msg = str(info.value)
    row = _rows(openpyxl.load_workbook(path)["Uncertainty"])["soil.K"]
    assert words in msg
    assert f"Uncertainty!B{row}" in msg and f"Uncertainty!C{row}" in msg
    assert "Inputs!" not in msg  # issue 17: the Inputs cell of K was named
    assert "\n" not in msg


def test_an_error_in_a_correlation_names_its_cell(book, tmp_path):
    wb = openpyxl.load_workbook(book)
    ws = wb["Uncertainty"]
    r = _rows(ws)["pair"] + 1
    ws.cell(r, 1, "soil.K, track.pretension")
    ws.cell(r, 2, 1.5)
    path = tmp_path / "rho.xlsx"
    wb.save(path)
    with pytest.raises(CaseFileError) as info:
        read_workbook(path)
    assert "is outside the valid range [-1, 1]" in str(info.value)
    assert str(info.value).endswith(f"(cell Uncertainty!B{r})")


@pytest.mark.parametrize("old, new, words", [
    ("track.pretension", "track.pretention", "unknown key track.pretention; did you mean "
                                             "track.pretension?"),
    ("soil.c_a", "soil.weight", "unknown key soil.weight; did you mean vehicle.weight? "
                                "(weight belongs in [vehicle])"),
    ("soil.c_a", "soill.c_a", "unknown key soill.c_a; did you mean soil.c_a?"),
    ("run.slip_num", "run.slip_nun", "did you mean run.slip_num?"),
])
def test_a_mistyped_key_on_the_inputs_sheet_gets_the_key_meant(book, tmp_path, old, new,
                                                               words):
    path = edited(book, tmp_path, inputs={old: new})
    with pytest.raises(CaseFileError) as info:
        read_workbook(path)
    row = _rows(openpyxl.load_workbook(path)["Inputs"])[new]
    assert words in str(info.value)
    assert str(info.value).endswith(f"(cell Inputs!A{row})")


def test_a_mistyped_key_on_the_uncertainty_sheet_gets_the_key_meant(book, tmp_path):
    wb = openpyxl.load_workbook(book)
    ws = wb["Uncertainty"]
    r = _rows(ws)["soil.K"]
    ws.cell(r, 1, "soil.k")
    path = tmp_path / "key.xlsx"
    wb.save(path)
    with pytest.raises(CaseFileError, match=rf"unknown key soil\.k; did you mean soil\.K\? "
                                            rf"\(cell Uncertainty!A{r}\)"):
        read_workbook(path)
