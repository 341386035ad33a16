"""The import paths of trackcalc 0.1 keep working after the layered layout (trackcalc._compat)."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import trackcalc
from trackcalc import _compat


@pytest.mark.parametrize("old, targets", sorted(_compat.MOVED.items()))
def test_every_old_module_imports_and_forwards_its_names(old, targets):
    module = importlib.import_module(f"trackcalc.{old}")
    for target in targets:
        new = importlib.import_module(f"trackcalc.{target}")
        for name in getattr(new, "__all__", []):
            assert getattr(module, name) is getattr(new, name), (old, name)


def test_single_home_modules_are_the_new_module_itself():
    import trackcalc.soil

    import trackcalc.equations.soil

    assert trackcalc.soil is trackcalc.equations.soil
    assert trackcalc.excel.write_workbook is trackcalc.reports.workbook.write_workbook


def test_old_from_imports():
    from trackcalc.case import PARAMETERS, Case, default_case_text, make_run, parse_case
    from trackcalc.excel import read_case_from_workbook, write_workbook
    from trackcalc.soildata import named_soil, read_sinkage_csv, sample_records, soil_toml

    assert callable(read_case_from_workbook) and callable(write_workbook)
    assert parse_case is trackcalc.parse_case and Case is trackcalc.Case
    assert PARAMETERS and callable(make_run)
    assert default_case_text() == trackcalc.default_case_text()
    assert read_sinkage_csv(sample_records("sinkage")).plates
    assert named_soil and soil_toml


def test_unknown_names_say_where_the_module_moved():
    with pytest.raises(AttributeError, match="moved to trackcalc.iotools"):
        trackcalc.soildata.no_such_function  # noqa: B018
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        trackcalc.nothing  # noqa: B018


def test_old_paths_do_not_load_the_user_interface_early():
    code = ("import sys, trackcalc, trackcalc.soil, trackcalc.case, trackcalc.soildata; "
            "print(sorted(m for m in ('matplotlib', 'ipywidgets', 'openpyxl') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
