"""Decimal commas (issue 17): one comma between digits is a decimal point, everywhere a value is
typed; a number that reads two ways is refused with both readings.

Before: pint read ``"24,5 kN"`` as 245 kN, ``"0,4 m"`` as 0 m and ``"1,5 m"`` as 15 m, silently.
"""

from __future__ import annotations

import openpyxl
import pytest

import trackcalc
from trackcalc.cli import main
from trackcalc.core.errors import CaseFileError, InputError
from trackcalc.core.units import decimal_point, to_si
from trackcalc.iotools.workbook_format import INPUT_NAMES
from trackcalc.iotools.workbook_reader import read_case_from_workbook
from trackcalc.reports.workbook import write_workbook
from trackcalc.ui.controls import ValueSlider


@pytest.mark.parametrize("text, kind, si", [
    ("24,5 kN", "force", 24.5e3),
    ("0,4 m", "length", 0.4),
    ("1,5 m", "length", 1.5),
    ("0,400 m", "length", 0.4),  # led by 0: no thousands grouping reads it
    ("2,69 kPa", "pressure", 2.69e3),
    ("2,5e3 Pa", "pressure", 2.5e3),
    ("-0,5 deg", "angle", -0.5),
    ("3,5 %", "dimensionless", 0.035),
    ("1,5000 m", "length", 1.5),  # four digits: no grouping either
    ("24,5", "force", 24.5),  # a bare number (SI) too
])
def test_a_decimal_comma_is_a_decimal_point(text, kind, si):
    # 1e-15: the value is the point form's, parsed once (a decimal to a float)
    assert to_si(text, kind, "x") == pytest.approx(si, rel=1e-15)
    assert to_si(text, kind, "x") == to_si(text.replace(",", "."), kind, "x")


def test_a_bekker_unit_takes_a_decimal_comma():
    assert to_si("5,27 kN/m^(n+1)", "bekker_kc", "k_c", n=0.7) == pytest.approx(5270.0,
                                                                                rel=1e-15)


@pytest.mark.parametrize("text, readings", [
    ("1,500 kN", ("1.5", "1500")),
    ("12,345", ("12.345", "12345")),
    ("-1,250 mm", ("1.25", "1250")),
])
def test_a_number_that_reads_two_ways_is_refused_with_both(text, readings):
    with pytest.raises(InputError) as err:
        to_si(text, "force" if "kN" in text else "length", "[vehicle] weight")
    msg = str(err.value)
    assert msg.startswith(f"[vehicle] weight = {text!r}")
    assert all(r in msg for r in readings), msg


@pytest.mark.parametrize("text", ["1,234,5", "1.234,5", "1,234.5 kN", "1,234,567"])
def test_grouped_digits_are_refused(text):
    with pytest.raises(InputError, match="groups its digits"):
        decimal_point(text, "x")


@pytest.mark.parametrize("text", ["24.5 kN", "1500 N", "kN", "0.4 m", "1e3"])
def test_text_without_a_decimal_comma_is_unchanged(text):
    assert decimal_point(text, "x") == text


def test_case_files_read_decimal_commas(case_file):
    path = case_file([('weight = "24 kN"', 'weight = "24,5 kN"'),
                      ('drawbar_height = "400 mm"', 'drawbar_height = "0,45 m"')])
    case = trackcalc.load_case(path)
    assert case.vehicle.weight == pytest.approx(24.5e3, rel=1e-15)
    assert case.vehicle.drawbar_height == pytest.approx(0.45, rel=1e-15)


def test_a_case_file_with_an_ambiguous_comma_is_refused_naming_the_key(case_file):
    path = case_file([('weight = "24 kN"', 'weight = "1,500 kN"')])
    with pytest.raises(CaseFileError) as err:
        trackcalc.load_case(path)
    msg = str(err.value)
    assert "weight" in msg and "1.5" in msg and "1500" in msg and str(path) in msg


def test_case_replace_reads_a_decimal_comma(case):
    assert case.replace(track__width="0,45 m").track.width == pytest.approx(0.45, rel=1e-15)


def test_a_workbook_input_typed_with_a_decimal_comma(tmp_path, case):
    book = write_workbook(case, tmp_path / "book.xlsx", models=["uniform"])
    wb = openpyxl.load_workbook(book)
    name = INPUT_NAMES["vehicle.weight"]
    sheet, ref = next(iter(wb.defined_names[name].destinations))
    wb[sheet][ref.replace("$", "")] = "24,5 kN"  # typed as text, in an English Excel
    wb.save(book)
    assert read_case_from_workbook(book).vehicle.weight == pytest.approx(24.5e3, rel=1e-15)


def test_the_slip_option_reads_a_decimal_comma_and_percent(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["run", "--model", "uniform", "--slip", "0:0,6:4", "-o", str(out)]) == 0
    import pandas as pd

    # 1e-15: 0,6 is parsed as 0.6, then numpy's linspace
    assert pd.read_csv(out)["slip"].tolist() == pytest.approx([0.0, 0.2, 0.4, 0.6], abs=1e-15)
    out2 = tmp_path / "p.csv"
    assert main(["run", "--model", "uniform", "--slip", "0%:60%:4", "-o", str(out2)]) == 0
    assert pd.read_csv(out2)["slip"].tolist() == pytest.approx([0.0, 0.2, 0.4, 0.6], abs=1e-15)


@pytest.mark.parametrize("text, words", [
    ("0:60:25", ["did you mean 0:0.6:25", "0%:60%:25"]),
    ("0:1,500:3", ["1.5", "1500"]),
])
def test_the_slip_option_says_what_was_meant(capsys, text, words):
    assert main(["run", "--model", "uniform", "--slip", text]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and all(w in err for w in words), err


def test_the_explorer_box_follows_the_same_rule():
    s = ValueSlider("weight", "weight [kN]", 24.0, 1.0, 100.0, 0.5, ".1f")
    s.box.value = "24,5"
    assert s.value == 24.5 and s.note == ""
    s.box.value = "1,500"
    assert s.value == 24.5  # kept
    assert "1.5" in s.note and "1500" in s.note and "keeps" in s.note
