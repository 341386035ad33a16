"""The Excel calculation sheets: structure, formulas, round trip, atomic writes, LibreOffice.

The LibreOffice tests recalculate every test workbook headlessly in one
soffice run (``excel_helpers.recalculate``) and compare every formula cell
with trackcalc's own value; they skip without LibreOffice, except in CI
(``CI=true``), where its absence fails them.

Inputs read back from a workbook that openpyxl wrote are compared exactly: every float is
written with all its digits and parsed back, the same bits on any machine.  What
LibreOffice saved (15 significant digits) or recalculated is compared to a tolerance.
"""

from __future__ import annotations

import dataclasses
import math
import re
import zipfile
from pathlib import Path

import excel_helpers as xh  # tests/excel_helpers.py (tests/conftest.py puts tests/ on sys.path)
import numpy as np
import pytest
from isolation import loaded_modules  # tests/isolation.py

import trackcalc
from trackcalc.core.errors import CaseFileError, InputError
from trackcalc.core.parameters import PARAMETERS
from trackcalc.iotools.workbook_reader import read_case_from_workbook, read_workbook
from trackcalc.models.case import make_run
from trackcalc.reports import workbook
from trackcalc.reports.workbook.cells import wrapped_lines

# the models of the default book (multipeak has its own: test_multipeak_workbook.py)
ALL = list(trackcalc.default_case().run.models)


def same_case(a, b):
    """Cases equal but for where they were read from."""
    return dataclasses.replace(a, origin="") == dataclasses.replace(b, origin="")


def variant_case():
    """Every branch: the drive limit caps the thrust, a high hitch moves the trapezoid's
    centre of pressure beyond the rear third point (partial contact), a fixed tilt lifts the
    rigid track's front end out of the soil, Okello's exit rule."""
    return trackcalc.default_case().replace(
        track__pretension="1200 N", vehicle__drawbar_height="1.2 m", track__tilt="1 deg",
        track__exit_rule="okello")


@pytest.fixture(scope="module")
def default_book(tmp_path_factory):
    """The default case, every model, node sheets at slip 0.2: built once, saved."""
    case = trackcalc.default_case()
    book = workbook.build_workbook(case)
    path = tmp_path_factory.mktemp("books") / "default.xlsx"
    book.workbook.save(path)
    return case, book, path


@pytest.fixture(scope="module")
def small_book(tmp_path_factory):
    """A uniform-only workbook: quick to edit with openpyxl."""
    path = tmp_path_factory.mktemp("small") / "small.xlsx"
    return workbook.write_workbook(trackcalc.default_case(), path, models="uniform")


@pytest.fixture(scope="module")
def saved(default_book):
    """The default workbook as openpyxl reads it back from disk."""
    return xh.load_formulas(default_book[2])


# ---------------------------------------------------------------------------
# import hygiene
# ---------------------------------------------------------------------------

def test_importing_trackcalc_and_its_excel_module_does_not_load_openpyxl():
    code = "import trackcalc, trackcalc.reports.workbook, trackcalc.iotools.workbook_reader"
    loaded, _ = loaded_modules(code, ("openpyxl",), check=True)
    assert loaded == []


# ---------------------------------------------------------------------------
# structure
# ---------------------------------------------------------------------------

def test_sheets_in_order(saved):
    assert saved.sheetnames == ["Inputs", "Results", "Charts", "Uniform", "Trapezoidal",
                                "Rigid", "Flexible", "Data", "About"]
    assert saved.calculation.fullCalcOnLoad


def test_uniform_only_without_node_sheets(tmp_path):
    p = workbook.write_workbook(trackcalc.default_case(), tmp_path / "u.xlsx", models="uniform",
                             node_slip=None)
    wb = xh.load_formulas(p)
    assert wb.sheetnames == ["Inputs", "Results", "Charts", "Uniform", "Data", "About"]
    assert read_workbook(p).node_slip is None


def _input_rows(wb):
    ws = wb["Inputs"]
    return {ws.cell(row=r, column=1).value: r for r in range(1, ws.max_row + 1)
            if isinstance(ws.cell(row=r, column=1).value, str)
            and re.fullmatch(r"(soil|vehicle|track|run)\.\w+", ws.cell(row=r, column=1).value)}


def _input_col(wb, header):
    """The column of the Inputs table headed ``header``."""
    ws = wb["Inputs"]
    row = next(r for r in range(1, 20) if ws.cell(row=r, column=1).value == "key")
    return next(c.column for c in ws[row] if c.value == header)


def test_every_input_has_a_row_a_defined_name_and_the_input_style(saved, default_book):
    case = default_book[0]
    rows = _input_rows(saved)
    keys = [f"{p.table}.{p.key}" for p in PARAMETERS]
    keys += ["run.models", "run.slip_start", "run.slip_stop", "run.slip_num", "run.node_slip"]
    assert list(rows) == keys
    ws = saved["Inputs"]
    for p in PARAMETERS:
        r = rows[f"{p.table}.{p.key}"]
        name = workbook.INPUT_NAMES[f"{p.table}.{p.key}"]
        assert name == f"in_{p.key}"
        dest = list(saved.defined_names[name].destinations)
        assert dest == [("Inputs", f"$D${r}")], name
        assert ws.cell(row=r, column=4).style == "Input"
        # symbol, description, unit and source columns are filled
        assert ws.cell(row=r, column=2).value == (p.symbol or None)
        assert ws.cell(row=r, column=3).value == p.description
        assert ws.cell(row=r, column=_input_col(saved, "source")).value
        v = getattr(getattr(case, p.table), p.key)
        v = "auto" if p.kind == "tilt" and v is None else v
        shown = ws.cell(row=r, column=4).value
        assert shown == (None if v == "" else v), p.key  # an empty string is a blank cell


def test_defined_names_are_names_excel_accepts(saved):
    names = list(saved.defined_names)
    assert len({n.lower() for n in names}) == len(names), "names are case-insensitive in Excel"
    cell_like = re.compile(r"^[A-Za-z]{1,3}\d+$")
    r1c1 = re.compile(r"^[RrCc](\d*|[RrCc]?\d*)$|^[Rr]\d*[Cc]\d*$")
    for n in names:
        assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.]{0,254}", n), n
        assert not cell_like.match(n) and not r1c1.match(n), n
        for sheet, _ref in saved.defined_names[n].destinations:
            assert sheet in saved.sheetnames, (n, sheet)


def test_data_validation_of_every_checked_input(saved):
    ws = saved["Inputs"]
    rows = _input_rows(saved)
    covered = {}
    for dv in ws.data_validations.dataValidation:
        for rng in dv.sqref.ranges:
            covered[rng.coord] = dv
    spec = {f"{p.table}.{p.key}": p for p in PARAMETERS}
    for key, r in rows.items():
        p = spec.get(key)
        ref = f"D{r}"
        if p is not None and p.kind == "str" or key == "run.models":
            assert ref not in covered, key
            continue
        dv = covered[ref]
        assert dv.showErrorMessage and dv.error, key
        if p is None:
            assert dv.type in ("decimal", "whole"), key
        elif p.kind == "choice":
            assert dv.type == "list"
            assert dv.formula1.strip('"').split(",") == list(p.choices)
        elif p.kind == "int":
                assert (dv.type, dv.operator, dv.formula1) == ("whole", "greaterThanOrEqual",
                                                               f"{p.lo:g}"), key
        else:
            assert dv.type == "custom", key
            f = dv.formula1
            assert f"ISNUMBER({ref})" in f
            if p.lo is not None:
                assert f"{ref}{'>' if p.lo_open else '>='}{p.lo:g}" in f, key
            if p.hi is not None:
                assert f"{ref}{'<' if p.hi_open else '<='}{p.hi:g}" in f, key
    assert 'OR(D' in covered[f"D{rows['track.tilt']}"].formula1  # "auto" or an angle


def test_frozen_headers(saved):
    assert saved["Inputs"].freeze_panes == "A7"
    assert saved["Results"].freeze_panes == "A5"
    assert saved["Data"].freeze_panes == "B2"
    ws = saved["Uniform"]
    assert ws.freeze_panes is not None
    header_row = int(re.sub(r"\D", "", ws.freeze_panes)) - 1
    assert ws.cell(row=header_row, column=1).value == "slip i [-]"


def _table_column(ws, model):
    """The first column of a model's table on the Results sheet (its label in row 3)."""
    return next(c for c in range(1, ws.max_column + 1)
                if str(ws.cell(row=3, column=c).value).startswith(f"{model}:"))


def test_results_tables_have_units_in_headers(saved):
    ws = saved["Results"]
    heads = [c.value for c in ws[4] if c.value]
    assert heads.count("drawbar pull F_h [N]") == len(ALL)
    assert all(h.endswith("]") or h == "drive limited" for h in heads)
    # uniform: formulas on the Uniform sheet; the others: values
    assert str(ws["B5"].value).startswith("='Uniform'!")
    trap = _table_column(ws, "trapezoidal")
    assert isinstance(ws.cell(row=6, column=trap + 1).value, float)  # trapezoidal F_t, a value


def test_charts_exist_with_their_series(default_book):
    wb = default_book[1].workbook
    charts = wb["Charts"]._charts
    titles = [c.title.tx.rich.p[0].r[0].t for c in charts]
    counts = [len(c.series) for c in charts]
    assert len(charts) == len(ALL) + 2
    assert counts == [3] * len(ALL) + [len(ALL), len(ALL)]
    assert "Drawbar pull against slip, all models" in titles
    assert "Tractive efficiency against slip, all models" in titles
    from openpyxl.chart import ScatterChart

    for c in charts:
        assert isinstance(c, ScatterChart)
        assert c.x_axis.delete is False and c.y_axis.delete is False


def _chart_title(chart):
    return chart.title.tx.rich.p[0].r[0].t


def _ref_values(wb, ref):
    """The cells of a chart reference such as ``'Results'!$A$33:$A$57``, as the writer left
    them (formulas as text)."""
    sheet, cells = ref.rsplit("!", 1)
    ws = wb[sheet.strip("'")]
    return [c.value for row in ws[cells.replace("$", "")] for c in row]


def test_chart_series_have_distinct_colours_and_dashes(default_book):
    """Not shades of one colour (chart style 13): a colour and a dash of its own per series,
    the models in the colours of trackcalc's plots."""
    from trackcalc.core.styles import MODEL_DASHES, model_hex

    charts = default_book[1].workbook["Charts"]._charts
    for chart in charts:
        styles = [(s.graphicalProperties.line.solidFill.srgbClr,
                   s.graphicalProperties.line.prstDash) for s in chart.series]
        colours, dashes = zip(*styles, strict=True)
        assert None not in colours and None not in dashes, _chart_title(chart)
        assert len(set(colours)) == len(colours), (_chart_title(chart), colours)
        assert len(set(dashes)) == len(dashes), (_chart_title(chart), dashes)
        if "all models" in _chart_title(chart):
            names = [s.tx.v for s in chart.series]
            assert names == ALL
            assert list(colours) == [model_hex(m) for m in ALL]
            assert list(dashes) == [MODEL_DASHES[m] for m in ALL]


def test_chart_colours_are_the_plots_colours():
    """core.styles holds the models' colours for both; its hex are matplotlib's defaults."""
    import matplotlib.colors as mcolors
    from matplotlib import rcParamsDefault

    from trackcalc.core import styles
    from trackcalc.ui import plotting

    assert plotting.MODEL_COLOURS is styles.MODEL_COLOURS
    cycle = rcParamsDefault["axes.prop_cycle"].by_key()["color"]
    for name, hex_ in styles.CYCLE_HEX.items():
        assert mcolors.to_hex(cycle[int(name[1:])]).upper() == "#" + hex_


def test_chart_forces_are_in_kN_and_the_axes_fit_the_data(default_book):
    case, book, _ = default_book
    wb = book.workbook
    df = trackcalc.sweep(case, ALL)
    forces = ["tractive_effort_N", "motion_resistance_N", "drawbar_pull_N"]
    for chart in wb["Charts"]._charts:
        title = _chart_title(chart)
        x, y = chart.x_axis, chart.y_axis
        assert (x.scaling.min, x.scaling.max, x.majorUnit) == (0.0, 0.6, 0.1)  # slips 0..0.6
        assert x.number_format.formatCode == "0%"
        for s in chart.series:
            assert len(_ref_values(wb, s.xVal.numRef.f)) == len(_ref_values(wb, s.yVal.numRef.f))
        if "efficiency" in title:
            data = df["tractive_efficiency"].to_numpy()
            assert y.number_format.formatCode == "0%"
        else:
            data = (df["drawbar_pull_N"] if "all models" in title else
                    df.loc[df["model"] == title.split(":")[0], forces]).to_numpy() / 1e3
            # from the kN chart data under each Results table: formulas on the N values
            assert y.title.tx.rich.p[0].r[0].t.endswith("[kN]")
            assert y.number_format.formatCode in ("0", "0.0")  # no "20,000.0"
            for s in chart.series:
                ref = s.yVal.numRef.f
                col, row = re.search(r"\$([A-Z]+)\$(\d+)", ref).groups()
                assert wb["Results"][f"{col}{int(row) - 1}"].value.endswith("[kN]"), ref
                assert re.fullmatch(r"=[A-Z]+\d+/1000", _ref_values(wb, ref)[0]), ref
        # the bounds: the data's, rounded out to whole major units
        lo, hi, step = y.scaling.min, y.scaling.max, y.majorUnit
        assert lo <= data.min() < lo + step and hi - step < data.max() <= hi, title
        assert (hi - lo) / step <= 10, title


def test_no_chart_straddles_a_page_break(default_book):
    """Two chart rows to a page: a row break between every second chart row and the next,
    and each chart inside its page (15 pt rows, the Charts sheet's default)."""
    ws = default_book[1].workbook["Charts"]
    breaks = [b.id for b in ws.row_breaks.brk]
    area_last = int(re.search(r"(\d+)$", ws.print_area).group(1))
    bounds = [0, *breaks, area_last]
    pages = set()
    for chart in ws._charts:
        top = int(re.sub(r"\D", "", chart.anchor))  # a cell such as "K22" before saving
        rows = math.ceil(chart.height / 2.54 * 72 / 15.0)
        bottom = top + rows - 1
        page = next(k for k in range(len(bounds) - 1) if bounds[k] < top <= bounds[k + 1])
        assert bottom <= bounds[page + 1], (_chart_title(chart), top, bottom, bounds)
        pages.add(page)
    assert len(pages) == 2 and len(ws._charts) == 6


def test_every_sheet_prints_fitted_to_the_page_width(saved):
    for ws in saved.worksheets:
        ps = ws.page_setup
        assert ws.print_area, ws.title
        assert ps.orientation == "landscape", ws.title
        assert ws.sheet_properties.pageSetUpPr.fitToPage, ws.title
        assert ps.fitToHeight == (1 if ws.title == "Inputs" else 0), ws.title  # one page
        assert ps.fitToWidth == (3 if ws.title == "Data" else 1), ws.title
        assert ws.oddFooter.right.text == "page &P of &N"
    assert saved["Inputs"].print_title_rows == "$6:$6"
    assert saved["Results"].print_title_rows == "$3:$4"
    assert saved["Data"].print_title_rows == "$1:$1" and saved["Data"].print_title_cols == "$A:$B"
    # Results: one page per model table (in N; the kN chart data below them not printed)
    areas = saved["Results"].print_area.split(",")
    assert len(areas) == len(ALL) and all(a.endswith("$29") for a in areas)
    ws = saved["Uniform"]
    header_row = int(re.sub(r"\D", "", ws.freeze_panes)) - 1
    assert ws.print_title_rows == f"${header_row}:${header_row}"


def test_node_sheets_print_their_blocks_and_the_head_of_the_node_table(saved):
    for title in ("Trapezoidal", "Rigid", "Flexible"):
        ws = saved[title]
        label = next(r for r in range(1, 100) if str(ws.cell(row=r, column=1).value)
                     .startswith("Nodes along the track"))
        assert [b.id for b in ws.row_breaks.brk] == [label - 1]  # the table on a new page
        first = label + 2
        assert ws.print_area.endswith(f"${first + workbook.PRINT_NODES - 1}")
        n_nodes = sum(1 for r in range(first, ws.max_row + 1)
                      if isinstance(ws.cell(row=r, column=1).value, int))
        assert n_nodes > 2 * workbook.PRINT_NODES
        assert ws["A4"].value.startswith(f"Printed: the blocks above the node table and its "
                                         f"first {workbook.PRINT_NODES} of {n_nodes} nodes")


def test_inputs_sheet_is_readable(saved, default_book):
    ws = saved["Inputs"]
    rows = _input_rows(saved)
    longest = max(len(k) for k in rows)
    assert ws.column_dimensions["A"].width >= longest + 2  # no key cut off
    for key, r in rows.items():
        desc = ws.cell(row=r, column=3)
        assert desc.alignment.wrap_text, key
        lines = wrapped_lines(desc.value, ws.column_dimensions["C"].width)
        if lines > 1:  # a wrapped description gets the height it needs, not the row below
            assert ws.row_dimensions[r].height >= 15 * lines, key
        value = ws.cell(row=r, column=4)
        if isinstance(value.value, float):
            assert value.number_format != "General", key
    assert ws.cell(row=rows["track.exit_ratio"], column=4).number_format == "#,##0.000000"
    assert ws.cell(row=rows["soil.k_phi"], column=4).number_format == "#,##0"
    # up to date: green; edited: red on amber (conditional formatting on the status text)
    for sheet, coord in (("Inputs", "B4"), ("Results", "B2"), ("Rigid", "B3")):
        cell = saved[sheet][coord]
        assert cell.font.color.rgb.endswith("006100"), (sheet, coord)
        rules = [rule for cf in saved[sheet].conditional_formatting for rule in cf.rules
                 if coord in str(cf.sqref)]
        assert len(rules) == 1 and rules[0].formula == [f'LEFT({coord},6)<>"Result"']
        assert rules[0].dxf.font.color.rgb.endswith("C00000")


def test_inputs_show_each_value_in_its_display_unit(saved, default_book):
    """Column F: the SI input of D in the unit the other sheets speak, as a formula on D."""
    case, book, _ = default_book
    ws = saved["Inputs"]
    heads = [c.value for c in ws[6]]
    assert heads[:9] == ["key", "symbol", "description", "value", "unit", "in display units",
                         "valid range", "source", "value used for the results"]
    rows, col = _input_rows(saved), _input_col(saved, "in display units")
    letter = ws.cell(row=1, column=col).column_letter
    shown = {}
    for p in PARAMETERS:
        r = rows[f"{p.table}.{p.key}"]
        cell = ws.cell(row=r, column=col)
        v = getattr(getattr(case, p.table), p.key)
        if p.kind in ("str", "choice", "int", "tilt") or v is None:
            assert cell.value is None, p.key
            continue
        assert cell.value == f'=IF(ISNUMBER(D{r}),D{r}{"/1000" if p.scale == 1e3 else ""}' \
            f'{"*1000" if p.scale == 1e-3 else ""},"")', p.key
        check = book.checks[("Inputs", f"{letter}{r}")]
        assert check.expected == pytest.approx(v / p.scale, rel=1e-15), p.key
        unit = "" if p.display_unit in ("", "-") else f' "{p.display_unit}"'
        assert cell.number_format.endswith(unit), p.key
        shown[p.key] = (check.expected, p.display_unit)
    # the values the issue found in SI (5,270 N/m^(n+1), 30,000 N) in kN and kPa
    assert shown["k_c"] == (pytest.approx(5.27, rel=1e-12), "kN/m^(n+1)")
    assert shown["k_phi"] == (pytest.approx(1515.04, rel=1e-12), "kN/m^(n+2)")
    assert shown["c_a"] == (pytest.approx(2.69, rel=1e-12), "kPa")
    assert shown["weight"] == (pytest.approx(24.0, rel=1e-12), "kN")
    assert shown["K"] == (pytest.approx(25.0, rel=1e-12), "mm")
    # the reader still takes column D (SI): the round trip is unchanged
    assert same_case(read_case_from_workbook(default_book[2]), case)


def test_stored_slips_are_the_decimals_asked_for(saved):
    """0.1, not np.linspace's 0.09999999999999999: VLOOKUP(0.1, ..., FALSE) finds its row."""
    decimals = [k * 25 / 1000 for k in range(25)]  # 0, 0.025, ..., 0.6 as typed
    # the run makes its slips with this integer arithmetic, one correctly rounded division
    # each: the same bits on any machine, and bit equality is the point (VLOOKUP's match)
    assert trackcalc.default_case().run.slip.tolist() == decimals
    columns = {"Data": [saved["Data"].cell(row=r, column=2).value for r in range(2, 102)],
               "Uniform": []}
    ws = saved["Uniform"]
    first = int(re.sub(r"\D", "", ws.freeze_panes))
    columns["Uniform"] = [ws.cell(row=first + k, column=1).value for k in range(25)]
    res = saved["Results"]
    valued = [c for c in range(1, res.max_column + 1)
              if "trackcalc's values" in str(res.cell(row=3, column=c).value)]
    assert len(valued) == 3
    for col in valued:  # the Results tables of trackcalc's values
        columns[f"Results col {col}"] = [saved["Results"].cell(row=5 + k, column=col).value
                                         for k in range(25)]
    for where, values in columns.items():
        assert values == decimals * (len(values) // 25), where
        assert all(repr(v) == f"{v!r:.6}" or len(repr(v)) <= 5 for v in values), where


def test_about_names_version_case_options_and_equations(saved):
    text = " ".join(str(c.value) for row in saved["About"].iter_rows() for c in row if c.value)
    assert f"trackcalc {trackcalc.__version__}" in text
    assert "<built-in default>" in text
    for s in ("Uniform", "Trapezoidal", "Rigid", "Flexible"):
        assert s in text
    assert "4.30" in text and "4.13–4.18" in text and "equilibrium" in text
    assert workbook.FORMAT_MARKER in text


# ---------------------------------------------------------------------------
# formulas, statically
# ---------------------------------------------------------------------------

def _formulas(wb):
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if c.data_type == "f":
                    yield ws.title, c.coordinate, c.value
        for dv in ws.data_validations.dataValidation:
            for f in (dv.formula1, dv.formula2):
                if f and dv.type == "custom":
                    yield ws.title, str(dv.sqref), "=" + f


_REF = re.compile(r"^(('[^']+'|[A-Za-z]+)!)?\$?[A-Za-z]{1,3}\$?\d+(:\$?[A-Za-z]{1,3}\$?\d+)?$")


def test_every_function_is_a_classic_excel_function(saved):
    from openpyxl.formula import Tokenizer
    from openpyxl.utils import FORMULAE

    names = {n.lower() for n in saved.defined_names}
    n_formulas = 0
    for sheet, coord, text in _formulas(saved):
        n_formulas += 1
        assert "_xl" not in text.lower(), (sheet, coord, text)
        for tok in Tokenizer(text).items:
            if tok.type == "FUNC" and tok.subtype == "OPEN":
                fn = tok.value[:-1].upper()
                assert fn in FORMULAE, f"{sheet}!{coord}: {fn} in {text}"
            elif tok.type == "OPERAND" and tok.subtype == "RANGE":
                ok = _REF.match(tok.value) or tok.value.lower() in names
                assert ok, f"{sheet}!{coord}: {tok.value!r} is neither a cell nor a name"
    assert n_formulas > 10000


def test_every_formula_cell_has_trackcalcs_value_to_match(saved, default_book):
    cells = {(ws.title, c.coordinate) for ws in saved.worksheets for row in ws.iter_rows()
             for c in row if c.data_type == "f"}
    assert cells == set(default_book[1].checks)


def test_node_sheets_agree_with_trackcalc_within_their_stated_tolerance(default_book):
    """The trapezoid sums (evaluated as the formulas evaluate them) against Gauss quadrature.

    Each check of a node-sheet total carries both numbers: ``exact`` is the
    sheet's trapezoid value, ``expected`` trackcalc's; the stated tolerance
    is twice the change of the sums on the halved node set.
    """
    case, book, _ = default_book
    Wt = case.track_load
    n = 0
    for (sheet, _), chk in book.checks.items():
        if chk.exact is None or isinstance(chk.expected, str):
            continue
        n += 1
        assert abs(chk.exact - chk.expected) <= chk.atol, (sheet, chk)
    assert n > 40
    assert set(book.tolerances) == {"Trapezoidal", "Rigid", "Flexible"}
    # h^2 on the flat contacts, h^(1+n) where the flexible track's pressure vanishes
    assert book.tolerances["Trapezoidal"] < 2e-5 * Wt
    assert book.tolerances["Rigid"] < 2e-5 * Wt
    assert book.tolerances["Flexible"] < 2e-4 * Wt


# ---------------------------------------------------------------------------
# reading back
# ---------------------------------------------------------------------------

def test_round_trip_gives_the_same_case(default_book):
    case, _, path = default_book
    back = read_workbook(path)
    assert same_case(back.case, case)
    assert back.case.origin == str(path)
    assert back.node_slip == 0.2
    assert back.case.track.tilt is None  # "auto"


def test_round_trip_of_strings_choices_optional_keys_and_run_options(tmp_path, case_file):
    p = case_file(replacements=[('tilt = "auto"', 'tilt = "2 deg"'),
                                ('sinkage = "equilibrium"', 'sinkage = "chapter"'),
                                ('exit_rule = "ratio"', 'exit_rule = "karafiath"'),
                                ('name = "Table 4.1 soil', 'name = "Sandy loam, Table 4.1 soil')],
                  remove=("c = ", "phi = "))
    case = trackcalc.load_case(p)
    assert case.soil.c is None and case.track.tilt == 2.0
    out = workbook.write_workbook(case, tmp_path / "b.xlsx", models=["uniform", "trapezoidal"],
                               slip=np.linspace(0.0, 0.5, 6), node_slip=0.3)
    back = read_workbook(out)
    expected = dataclasses.replace(case, run=make_run(
        ["uniform", "trapezoidal"], 0.0, 0.5, 6))
    assert same_case(back.case, expected)
    assert back.case.soil.source == case.soil.source  # long text
    assert back.node_slip == 0.3


def test_sinkage_override_is_recorded(tmp_path):
    case = trackcalc.default_case()
    out = workbook.write_workbook(case, tmp_path / "b.xlsx", models="uniform", sinkage="chapter")
    back = read_case_from_workbook(out)
    assert back.track.sinkage == "chapter"
    about = " ".join(str(c.value) for row in xh.load_formulas(out)["About"].iter_rows()
                     for c in row if c.value)
    assert "set for this export" in about


def test_results_given_are_written_not_recomputed(tmp_path, monkeypatch):
    case = trackcalc.default_case()
    df = trackcalc.sweep(case, ["uniform", "trapezoidal"], [0.1, 0.2, 0.4])
    monkeypatch.setattr(trackcalc.models, "sweep", None)  # a recomputation would fail
    out = workbook.write_workbook(case, tmp_path / "b.xlsx", results=df, node_slip=None)
    back = read_case_from_workbook(out)
    assert back.run.models == ("uniform", "trapezoidal")
    assert (back.run.slip_start, back.run.slip_stop, back.run.slip_num) == (0.1, 0.4, 3)
    ws = xh.load_formulas(out)["Results"]
    trap = _table_column(ws, "trapezoidal")
    assert ws.cell(row=7, column=trap + 5).value == pytest.approx(df["drawbar_pull_N"].iloc[5],
                                                                  rel=1e-15)


def _edit(path, out, values):
    """Set Inputs cells by their defined names with openpyxl, as a script would."""
    wb = xh.load_formulas(path)
    for key, v in values.items():
        ((sheet, ref),) = wb.defined_names[workbook.INPUT_NAMES[key]].destinations
        wb[sheet][ref.replace("$", "")] = v
    wb.save(out)
    return out


def test_edited_inputs_are_read_back(small_book, tmp_path):
    case = trackcalc.default_case()
    out = _edit(small_book, tmp_path / "edited.xlsx", {
        "soil.c_a": 1550, "soil.delta": "28 deg", "vehicle.tracks": 4.0,
        "track.sinkage": "chapter", "track.tilt": 2, "soil.c": None,
        "run.models": "uniform, rigid", "run.slip_num": 11, "run.slip_stop": 0.5,
        "run.node_slip": None})
    back = read_workbook(out)
    want = case.replace(soil__c_a=1550.0, soil__delta=28.0, vehicle__tracks=4,
                        track__sinkage="chapter", track__tilt=2.0)
    want = dataclasses.replace(want, soil=dataclasses.replace(want.soil, c=None),
                               run=make_run(["uniform", "rigid"], 0.0, 0.5, 11))
    assert same_case(back.case, want)
    assert back.node_slip is None


@pytest.mark.parametrize("key, value, message", [
    ("soil.delta", 95, "[soil] delta = 95 is outside the valid range [0, 90) deg"),
    ("soil.c_a", "2.69 kPm", "[soil] c_a"),
    ("vehicle.tracks", 2.5, "[vehicle] tracks = 2.5 must be a whole number >= 1"),
    ("track.sinkage", "balanced", "[track] sinkage = 'balanced' is not one of equilibrium, "
                                  "chapter"),
    ("track.width", None, "missing key [track] width (track width, m)"),
    ("run.models", "uniform, tracked", "[run] models: unknown model 'tracked'"),
    ("run.slip_stop", 1.5, "[run] slip.stop = 1.5 is outside the valid range [0, 1]"),
    ("run.node_slip", "fast", "[run] node_slip = 'fast' must be a number in [0, 1]"),
])
def test_a_bad_value_gets_the_case_file_message_and_its_cell(small_book, tmp_path, key, value,
                                                              message):
    path = _edit(small_book, tmp_path / "bad.xlsx", {key: value})
    with pytest.raises(CaseFileError) as err:
        read_case_from_workbook(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(f"{path}: ")
    assert message in msg
    row = _input_rows(xh.load_formulas(path))[key]
    assert msg.endswith(f"(cell Inputs!D{row})")


def test_a_value_with_its_unit_is_read(small_book, tmp_path):
    path = _edit(small_book, tmp_path / "units.xlsx",
                 {"soil.c_a": "2.2 kPa", "track.width": "450 mm"})
    back = read_case_from_workbook(path)
    assert back.soil.c_a == pytest.approx(2200.0, rel=1e-15)
    assert back.track.width == pytest.approx(0.45, rel=1e-15)


def test_a_formula_typed_into_an_input_needs_its_computed_value(small_book, tmp_path):
    path = _edit(small_book, tmp_path / "formula.xlsx", {"soil.c_a": "=2000+690"})
    with pytest.raises(CaseFileError, match=r"soil.c_a \(cell Inputs!D\d+\) is a formula with "
                                            "no computed value"):
        read_case_from_workbook(path)


def test_a_workbook_trackcalc_did_not_write_is_refused(tmp_path):
    from openpyxl import Workbook

    wb = Workbook()
    wb.active["A1"] = "my own sheet"
    wb.save(tmp_path / "other.xlsx")
    with pytest.raises(CaseFileError, match="not a workbook written by trackcalc .it has no "
                                            "Inputs sheet"):
        read_case_from_workbook(tmp_path / "other.xlsx")
    wb.active.title = "Inputs"
    wb.save(tmp_path / "other2.xlsx")
    with pytest.raises(CaseFileError, match="no 'trackcalc-workbook/1' marker"):
        read_case_from_workbook(tmp_path / "other2.xlsx")


def test_unreadable_files_are_clear_errors(tmp_path):
    with pytest.raises(CaseFileError, match="no such file"):
        read_case_from_workbook(tmp_path / "missing.xlsx")
    (tmp_path / "text.xlsx").write_text("not a zip", encoding="utf-8")
    with pytest.raises(CaseFileError, match=r"not a readable Excel workbook \(\.xlsx\)"):
        read_case_from_workbook(tmp_path / "text.xlsx")
    with zipfile.ZipFile(tmp_path / "empty.xlsx", "w") as z:
        z.writestr("hello.txt", "hi")
    with pytest.raises(CaseFileError, match="not a readable Excel workbook"):
        read_case_from_workbook(tmp_path / "empty.xlsx")


# ---------------------------------------------------------------------------
# writing: atomic, clear errors
# ---------------------------------------------------------------------------

def test_a_failed_export_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "book.xlsx"
    target.write_bytes(b"the old workbook")
    xh.fail_after_saving(monkeypatch)
    with pytest.raises(RuntimeError, match="disk on fire"):
        workbook.write_workbook(trackcalc.default_case(), target, models="uniform")
    assert target.read_bytes() == b"the old workbook"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book.xlsx"]


def test_a_failed_export_leaves_no_file(tmp_path, monkeypatch):
    xh.fail_after_saving(monkeypatch)
    with pytest.raises(RuntimeError):
        workbook.write_workbook(trackcalc.default_case(), tmp_path / "new.xlsx", models="uniform")
    assert list(tmp_path.iterdir()) == []


def test_a_bad_case_leaves_no_file(tmp_path):
    with pytest.raises(InputError, match="unknown model 'tracked'"):
        workbook.write_workbook(trackcalc.default_case(), tmp_path / "b.xlsx", models="tracked")
    with pytest.raises(CaseFileError, match="node_slip = 2 must be a number in"):
        workbook.write_workbook(trackcalc.default_case(), tmp_path / "b.xlsx", node_slip=2)
    assert list(tmp_path.iterdir()) == []


def test_an_existing_workbook_is_replaced(tmp_path):
    target = tmp_path / "book.xlsx"
    target.write_bytes(b"old")
    assert workbook.write_workbook(trackcalc.default_case(), target, models="uniform") == target
    assert read_case_from_workbook(target).soil.c_a == 2690.0


def test_unwritable_paths_are_one_line_errors(tmp_path, monkeypatch):
    case = trackcalc.default_case()
    with pytest.raises(CaseFileError, match="folder .* does not exist"):
        workbook.write_workbook(case, tmp_path / "no" / "such" / "book.xlsx", models="uniform")
    (tmp_path / "file").write_text("x", encoding="utf-8")
    with pytest.raises(CaseFileError, match="does not exist"):
        workbook.write_workbook(case, tmp_path / "file" / "book.xlsx", models="uniform")
    with pytest.raises(CaseFileError, match="must end in .xlsx"):
        workbook.write_workbook(case, tmp_path / "book.xls", models="uniform")
    (tmp_path / "dir.xlsx").mkdir()
    with pytest.raises(CaseFileError, match="it is a folder"):
        workbook.write_workbook(case, tmp_path / "dir.xlsx", models="uniform")

    from openpyxl import Workbook

    def denied(self, filename):
        raise PermissionError(13, "Permission denied", str(filename))

    monkeypatch.setattr(Workbook, "save", denied)
    with pytest.raises(CaseFileError) as err:
        workbook.write_workbook(case, tmp_path / "book.xlsx", models="uniform")
    assert str(err.value) == f"cannot write {tmp_path / 'book.xlsx'}: Permission denied"
    assert not (tmp_path / "book.xlsx").exists()


# ---------------------------------------------------------------------------
# LibreOffice: the workbooks really recalculate
# ---------------------------------------------------------------------------

EDIT = {"soil.c_a": 1800.0, "soil.delta": 27.5, "soil.K": 0.02, "vehicle.weight": 30000.0,
        "track.width": 0.45, "track.pretension": 1500.0}
EDITED_SLIPS = [0.0, 1e-4, 0.003, 0.07, 0.33, 1.0]


@pytest.fixture(scope="module")
def recalculated(default_book, tmp_path_factory):
    """Every test workbook, recalculated by LibreOffice in one run."""
    xh.require_soffice()
    folder = tmp_path_factory.mktemp("lo-in")
    books = {"default": default_book[1], "variant": workbook.build_workbook(variant_case(),
                                                                         node_slip=0.5),
             "soil_wong": workbook.build_workbook(soil_wong_case(), node_slip=0.2)}
    paths = {}
    for name, book in books.items():
        paths[name] = folder / f"{name}.xlsx"
        book.workbook.save(paths[name])
    # inputs and slips edited with openpyxl, as a user's script would (a smaller book:
    # openpyxl takes seconds to load and save the full one)
    small = workbook.build_workbook(trackcalc.default_case(), models=["uniform", "rigid"])
    small.workbook.save(folder / "to_edit.xlsx")
    wb = xh.load_formulas(folder / "to_edit.xlsx")
    for key, v in EDIT.items():
        ((sheet, ref),) = wb.defined_names[workbook.INPUT_NAMES[key]].destinations
        wb[sheet][ref.replace("$", "")] = v
    ws = wb["Uniform"]
    first = int(re.sub(r"\D", "", ws.freeze_panes))
    for n, i in enumerate(EDITED_SLIPS):
        ws.cell(row=first + n, column=1, value=i)
    paths["edited"] = folder / "edited.xlsx"
    wb.save(paths["edited"])
    # the soil's own shear and Wong's internal resistance, with c, phi and the speed
    # edited: the named cells shear_cohesion, shear_angle, internal_resistance_wong follow
    small = workbook.build_workbook(soil_wong_case(), models=["uniform", "rigid"])
    small.workbook.save(folder / "soil_to_edit.xlsx")
    wb = xh.load_formulas(folder / "soil_to_edit.xlsx")
    for key, v in SOIL_EDIT.items():
        ((sheet, ref),) = wb.defined_names[workbook.INPUT_NAMES[key]].destinations
        wb[sheet][ref.replace("$", "")] = v
    paths["soil_edited"] = folder / "soil_edited.xlsx"
    wb.save(paths["soil_edited"])
    paths["lookup"] = folder / "lookup.xlsx"
    _lookup_book().save(paths["lookup"])
    out = xh.recalculate(list(paths.values()), tmp_path_factory.mktemp("lo-out"))
    values = {name: xh.load_values(o) for name, o in zip(paths, out, strict=True)}
    return books, values, dict(zip(paths, out, strict=True))


def soil_wong_case():
    """The default case with [track] shear = "soil" and Wong's internal resistance."""
    return trackcalc.default_case().replace(track__shear="soil", vehicle__speed="12 km/h",
                                            track__internal_resistance_rule="wong")


#: Edits of the soil-shear workbook: c, phi and the speed, and c_a (which must not matter).
SOIL_EDIT = {"soil.c": 4000.0, "soil.phi": 26.0, "vehicle.speed": 5.0, "soil.c_a": 100.0}


#: The default run's slips, written as decimals in the lookups' formula text.
RUN_SLIPS = [k * 25 / 1000 for k in range(25)]  # 0, 0.025, ..., 0.6


def _lookup_book():
    """The default run (uniform live, trapezoidal values) with a sheet that looks every slip
    up, exactly (``FALSE``), as the decimal typed into a formula: ``VLOOKUP(0.1, ...)``."""
    book = workbook.build_workbook(trackcalc.default_case(), models=["uniform", "trapezoidal"],
                                node_slip=None)
    wb = book.workbook
    first = int(re.sub(r"\D", "", wb["Uniform"].freeze_panes))
    res = wb["Results"]  # the trapezoidal table, after the uniform one: its first ten columns
    col = next(c for c in range(1, res.max_column + 1)
               if str(res.cell(row=3, column=c).value).startswith("trapezoidal"))
    from openpyxl.utils import get_column_letter

    _TRAP, _TRAP_END = (get_column_letter(c) for c in (col, col + 9))
    tables = {"B": "Results!$A$5:$J$29",  # uniform, formulas on the Uniform sheet
              "C": f"Results!${_TRAP}$5:${_TRAP_END}$29",  # trapezoidal, trackcalc's values
              "D": f"Uniform!$A${first}:$M${first + 24}",
              "E": "Data!$B$2:$G$26"}
    column = {"B": 6, "C": 6, "D": 13, "E": 6}  # the drawbar pull F_h [N]
    ws = wb.create_sheet("Lookup")
    for n, i in enumerate(RUN_SLIPS, start=1):
        ws.cell(row=n, column=1, value=i)
        for col, table in tables.items():
            ws[f"{col}{n}"] = f"=VLOOKUP({i!r},{table},{column[col]},FALSE)"
        # LibreOffice's lookups and "-" forgive a difference in the last bits (its VLOOKUP
        # finds 0.09999999999999999 for 0.1; Excel's exact match does not): its
        # RAWSUBTRACT shows the stored slip itself minus the decimal
        for col, cell in (("F", f"Results!{_TRAP}{4 + n}"), ("G", f"Data!B{1 + n}")):
            ws[f"{col}{n}"] = f"=_xlfn.ORG.LIBREOFFICE.RAWSUBTRACT({cell},{i!r})"
    return wb


def test_vlookup_finds_every_slip_of_the_run(recalculated):
    """The stored slips are the decimals asked for, so an exact lookup of 0.1 finds its row
    in every table (np.linspace's 0.09999999999999999 did not)."""
    _, values, _ = recalculated
    ws = values["lookup"]["Lookup"]
    df = trackcalc.sweep(trackcalc.default_case(), ["uniform", "trapezoidal"])
    want = {m: df.loc[df["model"] == m, "drawbar_pull_N"].to_numpy() for m in
            ("uniform", "trapezoidal")}
    assert 0.1 in RUN_SLIPS
    for n, i in enumerate(RUN_SLIPS):
        got = {col: ws[f"{col}{n + 1}"].value for col in "BCDEFG"}
        assert all(isinstance(v, (int, float)) for v in got.values()), (i, got)  # not #N/A
        assert got["F"] == 0 and got["G"] == 0, (i, got)  # the stored slip is the decimal
        for col, model in (("B", "uniform"), ("C", "trapezoidal"), ("D", "uniform"),
                           ("E", "uniform")):
            assert got[col] == pytest.approx(want[model][n], rel=1e-12, abs=1e-9), (i, col)


def _documented_pages():
    """The pages docs/excel.md says the default workbook prints on, and its table's sum."""
    text = (Path(__file__).resolve().parents[2] / "docs" / "excel.md").read_text("utf-8")
    (said,) = re.findall(r"The default case prints\s+on (\d+) pages", text)
    table = text.split("| sheet | prints | pages |", 1)[1].split("\n\n", 1)[0]
    cells = [ln.rsplit("|", 2)[1].strip() for ln in table.splitlines()[2:]]
    sheets = [ln.split("|")[1].strip() for ln in table.splitlines()[2:]]
    per = [int(c.split()[0]) * (3 if s.startswith("Trapezoidal, Rigid, Flexible") else 1)
           for c, s in zip(cells, sheets, strict=True)]
    return int(said), sum(per)


def test_the_default_workbook_prints_on_the_pages_docs_excel_md_says(default_book, tmp_path):
    """LibreOffice's PDF export honours the page setup: the count docs/excel.md gives (228
    before the page setup; 22 while the last Inputs rows spilled to a second page)."""
    (pdf,) = xh.convert([default_book[2]], tmp_path, "pdf")
    pages = xh.pdf_pages(pdf)
    said, table = _documented_pages()
    assert pages == said == table, (pages, said, table)
    assert pages <= 40


def test_the_inputs_sheet_prints_on_one_page(default_book, tmp_path):
    wb = xh.load_formulas(default_book[2])
    for name in wb.sheetnames:
        if name != "Inputs":
            del wb[name]
    wb.save(tmp_path / "inputs.xlsx")
    (pdf,) = xh.convert([tmp_path / "inputs.xlsx"], tmp_path / "pdf", "pdf")
    assert xh.pdf_pages(pdf) == 1


def test_no_cell_holds_an_error_value(recalculated):
    _, values, _ = recalculated
    for name, wb in values.items():
        for ws in wb.worksheets:
            for row in ws.iter_rows():
                for c in row:
                    if isinstance(c.value, str):
                        assert not c.value.startswith(xh.ERROR_VALUES), (name, ws.title,
                                                                         c.coordinate, c.value)


@pytest.mark.parametrize("name", ["default", "variant", "soil_wong"])
def test_every_formula_cell_matches_trackcalc(recalculated, name):
    """Closed form to 1e-9 relative; node sheets to their stated tolerance."""
    books, values, _ = recalculated
    bad = xh.compare(books[name], values[name])
    assert not bad, "\n".join(bad[:20])


def test_variants_exercise_the_branches(recalculated):
    books, values, _ = recalculated
    v = values["variant"]
    limited = [v["Uniform"][f"Q{r}"].value for r in range(1, 60)]
    assert "yes" in limited and "no" in limited  # the drive limit caps the thrust, or not
    ws = v["Trapezoidal"]
    labels = {ws.cell(row=r, column=1).value: ws.cell(row=r, column=3).value
              for r in range(1, 60)}
    assert labels["relative centre of pressure"] > 2 / 3  # the rear triangle (D7)
    assert labels["start of the loaded part"] > 0
    rigid = v["Rigid"]
    labels = {rigid.cell(row=r, column=1).value: rigid.cell(row=r, column=3).value
              for r in range(1, 60)}
    assert labels["front sinkage"] < 0  # the front end lifted out of the soil


def test_uniform_sheet_reproduces_the_sweep_to_1e12(recalculated, default_book):
    case = default_book[0]
    _, values, _ = recalculated
    ws = values["default"]["Uniform"]
    df = trackcalc.sweep(case, "uniform")
    _compare_uniform(ws, df, case, rtol=1e-12)


def _compare_uniform(ws, df, case, rtol):
    first = next(r for r in range(1, 60) if ws.cell(row=r, column=1).value == "slip i [-]") + 1
    cols = {"I": "tractive_effort_N", "J": "external_resistance_N",
            "K": "internal_resistance_N", "L": "motion_resistance_N", "M": "drawbar_pull_N",
            "N": "traction_coefficient", "O": "net_traction_ratio", "P": "tractive_efficiency"}
    for n, rec in enumerate(df.itertuples(index=False)):
        r = first + n
        assert ws[f"A{r}"].value == pytest.approx(rec.slip, rel=1e-15, abs=1e-300)
        for col, key in cols.items():
            scale = case.vehicle.weight if key.endswith("_N") else 1.0
            assert ws[f"{col}{r}"].value == pytest.approx(getattr(rec, key), rel=rtol,
                                                          abs=1e-14 * scale), (r, key)
        assert ws[f"Q{r}"].value == ("yes" if rec.drive_limited else "no")


def test_an_edited_input_changes_the_results_as_trackcalc_predicts(recalculated, default_book):
    _, values, files = recalculated
    case = default_book[0]
    edited = case.replace(**{k.replace(".", "__"): v for k, v in EDIT.items()})
    edited = dataclasses.replace(edited, run=make_run(["uniform", "rigid"], 0.0,
                                                                     0.6, 25))
    df = trackcalc.sweep(edited, "uniform", EDITED_SLIPS)
    wb = values["edited"]
    _compare_uniform(wb["Uniform"], df, edited, rtol=1e-10)  # slips down to 1e-4
    # the Results table and so the charts follow the Uniform sheet
    res = wb["Results"]
    for n, rec in enumerate(df.itertuples(index=False)):
        assert res.cell(row=5 + n, column=6).value == pytest.approx(rec.drawbar_pull_N,
                                                                    rel=1e-10)
    # the results really moved, and the sheet says the solver values are stale
    before = trackcalc.sweep(case, "uniform", EDITED_SLIPS)
    assert np.all(np.abs(df.drawbar_pull_N.to_numpy() - before.drawbar_pull_N.to_numpy()) > 5)
    assert wb["Inputs"]["B4"].value.startswith("Inputs edited since export")
    # the display column follows the edited SI inputs: 1800 Pa is 1.8 kPa, 30000 N 30 kN
    rows, col = _input_rows(wb), _input_col(wb, "in display units")
    for key, (value, unit) in {"soil.c_a": (1.8, "kPa"), "vehicle.weight": (30.0, "kN"),
                               "soil.K": (20.0, "mm"), "track.pretension": (1.5, "kN")}.items():
        assert wb["Inputs"].cell(row=rows[key], column=col).value == pytest.approx(
            value, rel=1e-12), (key, unit)
    assert wb["Rigid"]["B3"].value.startswith("Inputs edited since export")
    # and the workbook a spreadsheet program saved reads back as the edited case
    back = read_case_from_workbook(files["edited"])
    for table, d in edited.to_dict().items():
        got = back.to_dict()[table]
        for k, v in d.items():
            if isinstance(v, float):  # LibreOffice writes 15 significant digits
                assert got[k] == pytest.approx(v, rel=1e-14), (table, k)
            else:
                assert got[k] == v, (table, k)


def test_soil_shear_and_wong_workbook_recalculates_as_trackcalc(recalculated):
    """shear = "soil", internal_resistance_rule = "wong": the Uniform sheet is the sweep to 1e-12,
    the named cells hold c, phi and Wong's R_in per track, and editing c, phi and the speed
    in the workbook moves the results as trackcalc predicts (c_a no longer matters)."""
    books, values, files = recalculated
    case = soil_wong_case()
    wb = values["soil_wong"]
    _compare_uniform(wb["Uniform"], trackcalc.sweep(case, "uniform"), case, rtol=1e-12)
    named = {n: books["soil_wong"].workbook.defined_names[n].destinations for n in
             ("shear_cohesion", "shear_angle", "internal_resistance_wong")}
    got = {n: wb[sheet][ref.replace("$", "")].value for n, ((sheet, ref),) in named.items()}
    R_in = (24e3 / 9.80665 / 1000) * (222 + 3 * 12) / 2  # per track [N], written out here
    # 2590 and 31.1 have fewer than 15 digits: LibreOffice gives them back exactly
    assert got["shear_cohesion"] == case.soil.c and got["shear_angle"] == case.soil.phi
    assert got["internal_resistance_wong"] == pytest.approx(R_in, rel=1e-12)
    edited = case.replace(**{k.replace(".", "__"): v for k, v in SOIL_EDIT.items()})
    edited = dataclasses.replace(edited, run=make_run(["uniform", "rigid"], 0.0,
                                                                     0.6, 25))
    df = trackcalc.sweep(edited, "uniform")
    ws = values["soil_edited"]["Uniform"]
    _compare_uniform(ws, df, edited, rtol=1e-12)
    without_c_a = edited.replace(soil__c_a=case.soil.c_a)  # c_a is not in the soil's law
    # c_a enters no operation: the same code on the same numbers in this process, so the
    # sweep is bit-identical, which is what shows that c_a is not used
    assert trackcalc.sweep(without_c_a, "uniform").equals(df)
    before = trackcalc.sweep(case, "uniform")
    assert np.all(np.abs(df.drawbar_pull_N.to_numpy() - before.drawbar_pull_N.to_numpy()) > 5)
    back = read_case_from_workbook(files["soil_edited"])
    assert (back.track.shear, back.track.internal_resistance_rule) == ("soil", "wong")
    assert back.vehicle.speed == pytest.approx(5.0, rel=1e-14)
