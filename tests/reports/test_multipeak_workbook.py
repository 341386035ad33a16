"""The multi-peak model in the calculation workbook: Results, the Multipeak node sheet.

Every formula cell of the Multipeak sheet (pressure p̄[1 + cos(2Nπt)] per node,
trapezoid sums, the closed-form thrust) is recalculated by LibreOffice and
compared with trackcalc's value within its stated Check; the closed-form cell
agrees with ``equations.contact.multipeak_thrust`` to 1e-12 of W_t.
"""

from __future__ import annotations

import excel_helpers as xh  # tests/excel_helpers.py
import numpy as np
import pytest

import trackcalc
from trackcalc.iotools.workbook_reader import read_workbook
from trackcalc.reports import workbook


@pytest.fixture(scope="module")
def books(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mp")
    out = {}
    for name, case in {"two": trackcalc.default_case(),
                       "five": trackcalc.default_case().replace(track__road_wheels=5),
                       "soil": trackcalc.default_case().replace(track__road_wheels=3,
                                                                track__shear="soil")}.items():
        book = workbook.build_workbook(case, models=["uniform", "multipeak"],
                                       slip=[0.0, 0.05, 0.2, 0.6], node_slip=0.2)
        path = folder / f"{name}.xlsx"
        book.workbook.save(path)
        out[name] = (case, book, path)
    return out


def test_sheets_results_and_round_trip(books):
    case, book, path = books["five"]
    wb = book.workbook
    assert "Multipeak" in wb.sheetnames and "Results" in wb.sheetnames
    heads = [c.value for c in wb["Results"][3] if c.value]
    assert any("multipeak" in str(h) for h in heads)
    back = read_workbook(path)
    assert back.case.track.road_wheels == 5
    assert back.case.run.models == ("uniform", "multipeak")
    # the node sheet's totals agree with trackcalc within the stated tolerance
    tol = book.tolerances["Multipeak"]
    assert 0 < tol < 1e-3 * case.track_load


def test_every_formula_recalculates_in_libreoffice(books, tmp_path):
    xh.require_soffice()
    paths = [p for _, _, p in books.values()]
    out = xh.recalculate(paths, tmp_path)
    for (name, (case, book, _)), o in zip(books.items(), out, strict=True):
        values = xh.load_values(o)
        bad = xh.compare(book, values, sheets=["Multipeak", "Inputs"])
        assert not bad, (name, bad[:5])
        # the closed form's cell is the equation function's value
        from trackcalc.equations.contact import multipeak_thrust
        ws = values["Multipeak"]
        row = next(r for r in range(1, 60) if ws.cell(row=r, column=1).value
                   == "soil thrust in closed form")
        s, tr, law = case.soil, case.track, case.shear_law
        ref = float(multipeak_thrust(0.2, case.track_load, tr.contact_length, tr.width,
                                     law.cohesion, law.angle, s.K, tr.road_wheels - 1))
        assert ws.cell(row=row, column=3).value == pytest.approx(ref, rel=1e-12)
        # the pressure column peaks at 2 p̄ under the wheels and carries the load
        pbar = case.track_load / (tr.width * tr.contact_length)
        first = row + 1
        while ws.cell(row=first, column=1).value != "node":
            first += 1
        p = np.array([ws.cell(row=r, column=8).value for r in range(first + 1, first + 40)])
        assert p[0] == pytest.approx(2 * pbar, rel=1e-12) and np.all(p >= 0)
