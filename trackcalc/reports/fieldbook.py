"""Workbooks and CSV files of measured traction against the models, and of a calibration.

:func:`write_comparison_workbook` (``trackcalc compare ... -o report.xlsx``)
and :func:`write_traction_workbook` (``trackcalc fit-traction``) write an
``.xlsx`` file a colleague can open, read and print:

``Summary``
    what was compared, the case, the records' report (rows read, kept,
    excluded and why), how each model was solved, the metrics (RMSE, bias,
    MAE, R², kN); for a calibration also the estimates with standard errors
    and intervals (display units), the correlation matrix, R², RMSE, the
    loss, its scale, the binning and the warnings.
``Charts``
    per measured quantity: the measured points (markers) with the model
    curves over them (lines), and the residuals against slip; at most
    :data:`CHART_POINTS` points a quantity (every k-th, said in the title).
``Records``
    one row per measured point and quantity: test, line, slip, weight,
    quantity, measured [kN], then per model its value [kN] and the residual
    as a formula (``=measured - model``) that recalculates.
``Curves``
    the model curves the charts draw [kN].
``Chart data``
    the points the charts draw (every k-th), as values.

The workbook is written in openpyxl's write-only mode (70,000 rows in
seconds, not minutes) and atomically (:func:`~trackcalc.iotools.atomic.write_atomic`).
:func:`write_comparison_csv` writes the points table (SI, as
:attr:`~trackcalc.analysis.Comparison.points`) with ``#`` comment lines
naming the case and how the models were solved.  The layout is described
in ``docs/excel.md``.  openpyxl is imported inside the functions.
"""

from __future__ import annotations

import datetime
import math
from pathlib import Path

import numpy as np

from ..analysis import Comparison, TractionFit
from ..core.errors import CaseFileError
from ..core.parameters import display_unit
from ..core.styles import CYCLE_HEX, model_hex
from ..core.version import __version__
from ..iotools.atomic import write_atomic
from .sheetlayout import chart_grid, column_letter, page_setup, scatter, series
from .workbook.cells import LINE_HEIGHT, value_format, wrapped_lines

__all__ = ["write_comparison_workbook", "write_traction_workbook", "write_comparison_csv",
           "CHART_POINTS", "PRINT_RECORDS", "PRINT_DATA"]

#: Most measured points a chart draws per quantity (every k-th beyond) [-].
CHART_POINTS = 2000

#: Whether the data sheets (Records, Curves, Chart data) print: by default only the
#: Summary and the Charts do; each data sheet's print area is then one empty cell, which
#: Excel and LibreOffice print as nothing [-].
PRINT_DATA = False

#: Rows of the Records and Chart data sheets that print with :data:`PRINT_DATA` (the
#: sheets keep every row) [-].
PRINT_RECORDS = 1000

_QUANTITY_TEXT = {"drawbar_pull": "drawbar pull F_h", "tractive_effort": "tractive effort F_t"}
_KN = "#,##0.000"
_SLIP = "0.0000"
_MEASURED_MARKERS = ("circle", "triangle", "diamond", "square", "x")
_MEASURED_COLOURS = ("404040", CYCLE_HEX["C7"], CYCLE_HEX["C5"], CYCLE_HEX["C9"], CYCLE_HEX["C8"])
_WEIGHT_DASHES = ("solid", "dash", "sysDot", "lgDashDot")
_SUMMARY_COLS = 9  # A (labels) and eight table columns
_SUMMARY_WIDTHS = (30,) + (14,) * (_SUMMARY_COLS - 1)


# ---------------------------------------------------------------------------
# what is written: one "variant" per model column pair
# ---------------------------------------------------------------------------

class _Variant:
    """One model column of the Records sheet: a model, from one Comparison."""

    def __init__(self, label, model, comparison, colour, dash, curve_label):
        self.label, self.model, self.comparison = label, model, comparison
        self.colour, self.dash, self.curve_label = colour, dash, curve_label


def _compare_variants(comparison):
    return [_Variant(m, m, comparison, model_hex(m, n), "solid", m)
            for n, m in enumerate(comparison.models)]


def _fit_variants(tf):
    m = tf.model
    return [_Variant(f"{m} (start)", m, tf.start, CYCLE_HEX["C7"], "dash",
                     f"{m}, starting values"),
            _Variant(f"{m} (calibrated)", m, tf.calibrated, model_hex(m), "solid",
                     f"{m}, calibrated")]


# ---------------------------------------------------------------------------
# cells
# ---------------------------------------------------------------------------

class _Cells:
    """Write-only cells with shared styles (one style object per kind: fast)."""

    def __init__(self, ws):
        from openpyxl.cell import WriteOnlyCell
        from openpyxl.styles import Alignment, Font, PatternFill

        self.ws = ws
        self._cell = WriteOnlyCell
        proto = {
            "title": dict(font=Font(bold=True, size=13)),
            "note": dict(font=Font(italic=True)),
            "bold": dict(font=Font(bold=True)),
            "header": dict(font=Font(bold=True), fill=PatternFill("solid", fgColor="DDEBF7"),
                           alignment=Alignment(wrap_text=True, vertical="top")),
            "wrap": dict(alignment=Alignment(wrap_text=True, vertical="top")),
            "top": dict(alignment=Alignment(vertical="top")),
            "boldtop": dict(font=Font(bold=True), alignment=Alignment(vertical="top")),
            "warn": dict(font=Font(bold=True, color="C00000"),
                         alignment=Alignment(wrap_text=True, vertical="top")),
            "kn": dict(number_format=_KN), "slip": dict(number_format=_SLIP),
            "int": dict(number_format="0"), "r2": dict(number_format="0.0000"),
            "g6": dict(number_format="0.000000"),
        }
        self._styles = {}
        for name, attrs in proto.items():
            c = WriteOnlyCell(ws, value=0)
            for k, v in attrs.items():
                setattr(c, k, v)
            self._styles[name] = c._style

    def number(self, value):
        """A number shown to six significant digits (:func:`.workbook.cells.value_format`)."""
        if isinstance(value, (np.floating, np.integer)):
            value = value.item()
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            return self(value)
        fmt = value_format(value)
        if fmt not in self._styles:
            c = self._cell(self.ws, value=0)
            c.number_format = fmt
            self._styles[fmt] = c._style
        return self(value, fmt)

    def __call__(self, value, kind=None):
        if isinstance(value, (np.floating, np.integer)):
            value = value.item()
        if isinstance(value, float) and not math.isfinite(value):
            value = None
        if kind is None:
            return value
        c = self._cell(self.ws, value=value)
        c._style = self._styles[kind]
        return c


def _start(ws, widths, freeze=None):
    """What a write-only sheet writes before its first row: widths, frozen panes, fit to page.

    The print area, page setup and footer follow at the end (:func:`_finish`).
    """
    for j, wd in enumerate(widths, start=1):
        ws.column_dimensions[column_letter(j)].width = wd
    if freeze:
        ws.freeze_panes = freeze
    ws.sheet_properties.pageSetUpPr.fitToPage = True


def _finish(ws, area, **kw):
    page_setup(ws, area, **kw)
    ws.oddFooter.left.text = "trackcalc field-test report"


def _finish_data(ws, area, ncols, **kw):
    """A data sheet's page setup: ``area`` with :data:`PRINT_DATA`, else nothing to print."""
    if PRINT_DATA:
        _finish(ws, area, **kw)
    else:  # an empty cell right of the table: the sheet prints no page
        kw.pop("title_rows", None)
        empty = f"{column_letter(ncols + 2)}1"
        _finish(ws, f"{empty}:{empty}", **kw)


_NOT_PRINTED = ("not printed by default (the Summary and the Charts are the report): set "
                "trackcalc.reports.fieldbook.PRINT_DATA, or give the sheet a print area")


def _append(ws, row, values, lines=1):
    """Append row ``row`` (its height set first: a write-only row is written at once)."""
    if lines > 1:
        ws.row_dimensions[row].height = LINE_HEIGHT * lines + 2
    ws.append(values)


# ---------------------------------------------------------------------------
# Records, Curves, Chart data
# ---------------------------------------------------------------------------

def _records_sheet(ws, points, variants):
    """One row per point; per variant its value [kN] and the residual formula."""
    cells = _Cells(ws)
    n = len(points)
    ncols = 6 + 2 * len(variants)
    widths = [12, 9, 10, 11, 16, 13] + [max(14, len(v.label) + 8) for v in variants
                                        for _ in (0, 1)]
    _start(ws, widths, "A4")
    ws.append([cells("Measured points and the models at their slips (forces in kN, "
                     "vehicle totals)", "title")])
    printed = min(n, PRINT_RECORDS)
    note = ("residual = measured − model, a formula in each row; slip as a fraction; "
            + (_NOT_PRINTED if not PRINT_DATA else "" if printed == n else
               f"the print area holds the first {printed:,} of {n:,} rows (all are on the "
               "sheet)")).rstrip("; ")
    ws.append([cells(note, "note")])
    heads = ["test", "line of the file", "slip i [-]", "weight W [kN]", "quantity",
             "measured [kN]"]
    for v in variants:
        heads += [f"{v.label} [kN]", f"residual {v.label} [kN]"]
    _append(ws, 3, [cells(h, "header") for h in heads],
            max(wrapped_lines(h, wd, bold=True) for h, wd in zip(heads, widths, strict=True)))
    test = points["test"].astype(str).tolist()
    line = points["line"].astype(int).tolist()
    slip = points["slip"].astype(float).tolist()
    weight = (points["weight_N"].to_numpy(dtype=float) / 1e3).tolist()
    quantity = [q.replace("_", " ") for q in points["quantity"]]
    measured = (points["measured_N"].to_numpy(dtype=float) / 1e3).tolist()
    model = [(v.comparison.points[f"{v.model}_N"].to_numpy(dtype=float) / 1e3).tolist()
             for v in variants]
    cols = [(column_letter(6 + 2 * k + 1)) for k in range(len(variants))]
    for i in range(n):
        r = i + 4
        row = [test[i], line[i], cells(slip[i], "slip"), cells(weight[i], "kn"), quantity[i],
               cells(measured[i], "kn")]
        for k, c in enumerate(cols):
            row += [cells(model[k][i], "kn"), cells(f"=F{r}-{c}{r}", "kn")]
        ws.append(row)
    _finish_data(ws, f"A1:{column_letter(ncols)}{3 + printed}", ncols, title_rows="3:3")
    return 4, 3 + n


def _curve_frames(variants):
    """``(variant, weight [N], frame)`` per curve, in the order they are written."""
    out = []
    for v in variants:
        cv = v.comparison.curves
        cv = cv[cv["model"] == v.model]
        for w in dict.fromkeys(cv["weight_N"]):
            out.append((v, float(w), cv[cv["weight_N"] == w]))
    return out


def _curves_sheet(ws, variants):
    """The model curves [kN]; returns ``{(variant label, weight): (first, last)}`` rows."""
    cells = _Cells(ws)
    _start(ws, (28, 12, 10, 14, 14), "A4")
    ws.append([cells("Model curves over the records' slips (vehicle totals, kN)", "title")])
    ws.append([cells("each model solved at 121 slips from 0 to just beyond the largest measured "
                     "slip, at each weight of the records"
                     + ("" if PRINT_DATA else f"; {_NOT_PRINTED}"), "note")])
    _append(ws, 3, [cells(h, "header") for h in ("curve", "weight W [kN]", "slip i [-]",
                                                 "drawbar pull F_h [kN]",
                                                 "tractive effort F_t [kN]")], 2)
    rows, r = {}, 4
    for v, w, df in _curve_frames(variants):
        first = r
        for s, dp, te in zip(df["slip"].tolist(), df["drawbar_pull_N"].tolist(),
                             df["tractive_effort_N"].tolist(), strict=True):
            ws.append([v.curve_label, cells(w / 1e3, "kn"), cells(float(s), "slip"),
                       cells(dp / 1e3, "kn"), cells(te / 1e3, "kn")])
            r += 1
        rows[(v.label, w)] = (first, r - 1)
    _finish_data(ws, f"A1:E{r - 1}", 5, landscape=False, title_rows="3:3")
    return rows


def _chart_points(points, quantity):
    """Every k-th point of a quantity, so that at most CHART_POINTS are drawn: (index, k, n)."""
    idx = np.flatnonzero((points["quantity"] == quantity).to_numpy())
    k = max(1, math.ceil(idx.size / CHART_POINTS))
    return idx[::k], k, idx.size


def _chart_data_sheet(ws, points, variants):
    """The charted points, per quantity and weight a block of rows (values)."""
    cells = _Cells(ws)
    widths = [16, 12, 9, 10, 13] + [max(14, len(v.label) + 8) for v in variants]
    _start(ws, widths, "A4")
    ws.append([cells("The points the charts draw (values; every k-th point of the Records "
                     "sheet where there are many)", "title")])
    ws.append([cells("residual = measured − model [kN]; " + (
        f"the print area holds at most the first {PRINT_RECORDS:,} rows" if PRINT_DATA
        else _NOT_PRINTED), "note")])
    heads = ["quantity", "weight W [kN]", "line of the file", "slip i [-]", "measured [kN]"]
    heads += [f"residual {v.label} [kN]" for v in variants]
    _append(ws, 3, [cells(h, "header") for h in heads],
            max(wrapped_lines(h, wd, bold=True) for h, wd in zip(heads, widths, strict=True)))
    blocks, r = {}, 4
    for q in dict.fromkeys(points["quantity"]):
        idx, k, n = _chart_points(points, q)
        sel = points.iloc[idx]
        for w in sorted(dict.fromkeys(sel["weight_N"])):
            part = sel[sel["weight_N"] == w]
            order = np.argsort(part["slip"].to_numpy(), kind="stable")
            part = part.iloc[order]
            res = [(v.comparison.points[f"{v.model}_residual_N"].to_numpy(dtype=float)
                    [part.index.to_numpy()] / 1e3).tolist() for v in variants]
            first = r
            for i, (ln, s, m) in enumerate(zip(part["line"].tolist(), part["slip"].tolist(),
                                               (part["measured_N"] / 1e3).tolist(),
                                               strict=True)):
                ws.append([q.replace("_", " "), cells(float(w) / 1e3, "kn"), int(ln),
                           cells(float(s), "slip"), cells(m, "kn"),
                           *[cells(x[i], "kn") for x in res]])
                r += 1
            blocks[(q, float(w))] = (first, r - 1, k, n)
    # like Records, it prints (with PRINT_DATA) its first PRINT_RECORDS rows: the charts
    # are the print of it
    _finish_data(ws, f"A1:{column_letter(len(heads))}{max(min(r - 1, 3 + PRINT_RECORDS), 3)}",
                 len(heads), title_rows="3:3")
    return blocks


def _marker_series(ws, col_y, col_x, first, last, title, colour, symbol, hollow=False):
    """A scatter series of markers only (measured points, residuals).

    ``hollow`` markers (an outline, no fill) let the model lines under a cloud of
    measured points show through.
    """
    from openpyxl.chart import Reference, Series

    s = Series(Reference(ws, min_col=col_y, min_row=first, max_row=last),
               Reference(ws, min_col=col_x, min_row=first, max_row=last), title=title)
    s.marker.symbol = symbol
    s.marker.size = 3 if hollow else 4
    if hollow:
        s.marker.graphicalProperties.noFill = True
    else:
        s.marker.graphicalProperties.solidFill = colour
    s.marker.graphicalProperties.line.solidFill = colour
    s.marker.graphicalProperties.line.width = 6350  # 0.5 pt
    s.graphicalProperties.line.noFill = True
    s.smooth = False
    return s


def _every(k, n):
    if k == 1:
        return f"all {n:,} points"
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"every {k}{suffix} of {n:,} points"


def _charts_sheet(ws, ws_data, ws_curves, points, variants, blocks, curve_rows, what):
    """Per quantity: measured points with the curves, and the residuals against slip."""
    cells = _Cells(ws)
    _start(ws, ())
    ws.append([cells(f"{what}: forces in kN, vehicle totals; markers are measured points, "
                     "lines the models", "title")])
    charts = []
    quantities = list(dict.fromkeys(points["quantity"]))
    weights = sorted(dict.fromkeys(points["weight_N"].astype(float)))
    curve_col = {"drawbar_pull": 4, "tractive_effort": 5}
    for q in quantities:
        qb = {w: b for (qq, w), b in blocks.items() if qq == q}
        k, n = next(iter(qb.values()))[2:]
        sel = points[points["quantity"] == q]
        cv = [v.comparison.curves[v.comparison.curves["model"] == v.model] for v in variants]
        ys = [sel["measured_N"] / 1e3] + [c[f"{q}_N"] / 1e3 for c in cv]
        xs = [sel["slip"]] + [c["slip"] for c in cv]
        name = _QUANTITY_TEXT[q]
        x_max = max(float(np.max(x)) for x in xs)  # the axis ends with the curves
        ch = scatter(f"{name.rsplit(' ', 1)[0]}: measured ({_every(k, n)}), models",
                      f"{name} [kN]", xs, ys, x_max=x_max)
        ch.legend.position = "b"  # under the plot, the chart's whole width
        for j, (w, (first, last, _, _)) in enumerate(sorted(qb.items())):
            label = "measured" + (f", {w / 1e3:g} kN" if len(weights) > 1 else "")
            ch.series.append(_marker_series(ws_data, 5, 4, first, last, label,
                                            _MEASURED_COLOURS[j % len(_MEASURED_COLOURS)],
                                            _MEASURED_MARKERS[j % len(_MEASURED_MARKERS)],
                                            hollow=True))
        for v in variants:
            for j, w in enumerate(weights):
                first, last = curve_rows[(v.label, w)]
                dash = v.dash if len(weights) == 1 else _WEIGHT_DASHES[j % len(_WEIGHT_DASHES)]
                label = v.label + (f", {w / 1e3:g} kN" if len(weights) > 1 else "")
                ch.series.append(series(ws_curves, curve_col[q], 3, first, last, label,
                                         v.colour, dash))
        charts.append(ch)
        res = [v.comparison.points.loc[sel.index, f"{v.model}_residual_N"] / 1e3
               for v in variants]
        rch = scatter(f"{name.rsplit(' ', 1)[0]}: residual ({_every(k, n)})",
                       "measured − model [kN]", [sel["slip"]], res, x_max=x_max)
        rch.legend.position = "b"
        rch.y_axis.crosses = "autoZero"
        for m, v in enumerate(variants):
            for first, last, _, _ in qb.values():
                rch.series.append(_marker_series(
                    ws_data, 6 + m, 4, first, last, v.label, v.colour,
                    _MEASURED_MARKERS[m % len(_MEASURED_MARKERS)]))
        if len(qb) > 1:  # one legend entry per model, not per weight block
            from openpyxl.chart.legend import LegendEntry

            rch.legend.legendEntry = [LegendEntry(idx=i, delete=True)
                                      for i in range(len(rch.series)) if i % len(qb)]
        charts.append(rch)
    area, breaks = chart_grid(ws, charts)
    _finish(ws, area, row_breaks=breaks)
    return charts


# ---------------------------------------------------------------------------
# Summary
# ---------------------------------------------------------------------------

class _Summary:
    """The Summary sheet, row by row: text rows wrap across B:I, tables start in A."""

    def __init__(self, ws):
        from openpyxl.worksheet.cell_range import CellRange

        self.ws, self.cells, self.row = ws, _Cells(ws), 0
        self._range = CellRange
        _start(ws, _SUMMARY_WIDTHS)
        self._text_width = sum(_SUMMARY_WIDTHS[1:])

    def append(self, values, height_lines=1):
        self.row += 1
        _append(self.ws, self.row, values, height_lines)

    def title(self, text, note=None):
        self.append([self.cells(text, "title")])
        if note:
            self.append([self.cells(note, "note")])

    def blank(self):
        self.append([])

    def section(self, text):
        self.blank()
        self.append([self.cells(text, "bold")])

    def item(self, label, text, warn=False):
        text = str(text)
        n = max(wrapped_lines(text, self._text_width), wrapped_lines(label, 30, bold=True))
        self.append([self.cells(label, "boldtop"), self.cells(text, "warn" if warn else "wrap")],
                    n)
        self.ws.merged_cells.add(self._range(f"B{self.row}:{column_letter(_SUMMARY_COLS)}{self.row}"))

    def header(self, heads):
        n = max(wrapped_lines(h, wd, bold=True) for h, wd in zip(heads, _SUMMARY_WIDTHS,
                                                                   strict=False))
        self.append([self.cells(h, "header") for h in heads], n)

    def row_of(self, values, kinds):
        self.append([self.cells.number(v) if k == "g6" else self.cells(v, k)
                     for v, k in zip(values, kinds, strict=True)])


def _case_rows(s: _Summary, case):
    s.item("case", case.origin)
    s.item("soil", case.soil.name or "(unnamed)")
    s.item("case values", case.summary())


def _records_rows(s: _Summary, comparison):
    lines = comparison.report.splitlines() if comparison.report else []
    if lines:
        s.item("records", lines[0])
        for ln in lines[1:]:
            s.item("", ln)
    q = ", ".join(q.replace("_", " ") for q in comparison.quantities)
    p = comparison.points
    s.item("measured", f"{q}: {len(p):,} points (a point per measured quantity), slips "
           f"{p['slip'].min():.4g} to {p['slip'].max():.4g}, weights "
           + ", ".join(f"{w / 1e3:g} kN" for w in sorted(dict.fromkeys(p["weight_N"]))))


def _metrics_rows(s: _Summary, variants):
    s.section("How the models meet the records (forces in kN; residual = measured − model, "
              "bias = mean residual)")
    s.header(["model", "quantity", "test", "points", "RMSE [kN]", "bias [kN]", "MAE [kN]",
              "R² [-]"])
    for v in variants:
        m = v.comparison.metrics
        m = m[m["model"] == v.model]
        for row in m.itertuples(index=False):
            s.row_of([v.label, row.quantity.replace("_", " "), row.test, int(row.n),
                      row.rmse_N / 1e3, row.bias_N / 1e3, row.mae_N / 1e3, row.r_squared],
                     ["top", None, None, "int", "kn", "kn", "kn", "r2"])


def _about_rows(s: _Summary):
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    s.item("written by", f"trackcalc {__version__}, {now.isoformat().replace('+00:00', 'Z')}")


_SHEETS_TEXT = ("Charts: measured points with the model curves, and the residuals against slip. "
                "Records: every point, the model values at its slip and the residual as a "
                "formula. Curves: the curves' data. Chart data: the points the charts draw. "
                "Forces in kN, vehicle totals. Layout: docs/excel.md of trackcalc.")


def _build(path, title, note, summary_rows, points, variants, what):
    from openpyxl import Workbook

    wb = Workbook(write_only=True)
    wb.calculation.fullCalcOnLoad = True
    wb.properties.creator = "trackcalc"
    wb.properties.title = title
    ws_sum = wb.create_sheet("Summary")
    ws_chart = wb.create_sheet("Charts")
    ws_rec = wb.create_sheet("Records")
    ws_curves = wb.create_sheet("Curves")
    ws_data = wb.create_sheet("Chart data")
    s = _Summary(ws_sum)
    s.title(title, note)
    s.blank()
    summary_rows(s)
    _metrics_rows(s, variants)
    s.blank()
    s.item("sheets", _SHEETS_TEXT + ("" if PRINT_DATA else " Printing prints this Summary "
                                     "and the Charts; the data sheets are on screen."))
    _about_rows(s)
    _finish(ws_sum, f"A1:{column_letter(_SUMMARY_COLS)}{s.row}", landscape=False)
    _records_sheet(ws_rec, points, variants)
    curve_rows = _curves_sheet(ws_curves, variants)
    blocks = _chart_data_sheet(ws_data, points, variants)
    _charts_sheet(ws_chart, ws_data, ws_curves, points, variants, blocks, curve_rows, what)
    return wb


def _save(path, build):
    p = Path(path)
    if p.suffix.lower() != ".xlsx":
        raise CaseFileError(f"cannot write {p}: an Excel workbook must end in .xlsx")
    if p.is_dir():
        raise CaseFileError(f"cannot write {p}: it is a folder")
    try:
        return write_atomic(p, lambda tmp: build().save(tmp))
    except OSError as exc:
        raise CaseFileError(f"cannot write {p}: {exc.strerror or exc}") from None


def write_comparison_workbook(path, comparison: Comparison) -> Path:
    """Write measured traction against the models as an ``.xlsx`` workbook, atomically.

    Parameters
    ----------
    path : str or Path
        the workbook; must end in ``.xlsx`` [-]
    comparison : Comparison
        from :func:`trackcalc.analysis.compare_traction`

    Returns
    -------
    Path
        ``path``

    Raises
    ------
    CaseFileError
        for a path that cannot be written; a failed write leaves no file and
        an existing file untouched.

    Examples
    --------
    >>> import tempfile, pathlib, trackcalc
    >>> from trackcalc.analysis import compare_traction
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.traction import read_traction_records
    >>> rec = read_traction_records(sample_records("traction"))
    >>> cmp = compare_traction(trackcalc.default_case(), rec, "uniform")
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "report.xlsx"
    >>> write_comparison_workbook(p, cmp).name
    'report.xlsx'
    """
    variants = _compare_variants(comparison)

    def rows(s):
        s.item("compared", "measured traction records against the "
               + ", ".join(comparison.models) + " model" + ("s" if len(variants) > 1 else "")
               + ", each solved with the case's parameters at the measured slips and, where "
               "the records give one, the run's weight")
        _case_rows(s, comparison.case)
        _records_rows(s, comparison)
        for model, how in comparison.evaluation.items():
            s.item(f"{model} model", how)

    return _save(path, lambda: _build(
        path, "Traction records against the models",
        "residual = measured − model: a negative bias means the model predicts more than "
        "was measured", rows, comparison.points, variants, "Records against the models"))


def _estimate_rows(s: _Summary, tf: TractionFit):
    fit = tf.fit
    pct = f"{100 * fit.confidence:g} %"
    s.section(f"Calibrated values ({pct} intervals; display units)")
    s.header(["parameter", "case key", "estimate", "standard error", f"{pct} lower",
              f"{pct} upper", "unit", "starting value"])
    start = tf.start.case
    for (name, est, se, lo, hi, unit), key, si_unit in zip(fit.rows(), tf.free, fit.units,
                                                           strict=True):
        table, _, k = key.rpartition(".")
        _, scale = display_unit(name, si_unit)
        v0 = float(getattr(getattr(start, table), k)) / scale
        s.row_of([name, key, est, se, lo, hi, unit, v0],
                 ["top", None, "g6", "g6", "g6", "g6", None, "g6"])
    if len(tf.free) > 1:
        s.section("Correlation of the estimates")
        names = [n for n, *_ in fit.rows()]
        s.header(["", *names])
        for n, row in zip(names, tf.correlation, strict=True):
            s.row_of([n, *[float(x) for x in row]], ["bold"] + ["r2"] * len(names))


def write_traction_workbook(path, traction_fit: TractionFit) -> Path:
    """Write a calibration to traction records as an ``.xlsx`` workbook, atomically.

    Like :func:`write_comparison_workbook`, with the estimates, standard
    errors, intervals and correlations on the Summary sheet and, on the
    Records sheet, the model with the starting and with the calibrated
    values beside each point.

    Parameters
    ----------
    path : str or Path
        the workbook; must end in ``.xlsx`` [-]
    traction_fit : TractionFit
        from :func:`trackcalc.analysis.calibrate_traction`

    Returns
    -------
    Path
        ``path``

    Raises
    ------
    CaseFileError
        for a path that cannot be written; a failed write leaves no file and
        an existing file untouched.
    """
    tf = traction_fit
    variants = _fit_variants(tf)
    fit = tf.fit

    def rows(s):
        s.item("calibrated", f"{', '.join(tf.free)} of the {tf.model} model, by least squares "
               "on the measured points (measured − model, N)")
        _case_rows(s, tf.start.case)
        _records_rows(s, tf.calibrated)
        s.item("points fitted", f"{fit.n_points:,} ({fit.dof:,} degrees of freedom)")
        s.item("R², RMSE", f"R² = {fit.r_squared:.6f}, RMSE = {fit.rmse / 1e3:.4g} kN")
        s.item("loss", tf.loss + ("" if tf.f_scale is None else
                                  f", f_scale = {tf.f_scale:.4g} N"))
        s.item("binning", tf.binning or "none: every point fitted")
        for note in tf.notes:
            s.item("how it was solved", note)
        if fit.warnings:
            for w in fit.warnings:
                s.item("warning", w, warn=True)
        else:
            s.item("warnings", "none")
        _estimate_rows(s, tf)

    title = f"Calibration of {', '.join(k.rpartition('.')[2] for k in tf.free)} to traction " \
            "records"
    return _save(path, lambda: _build(
        path, title, f"{tf.model} model, starting and calibrated values; residual = measured − "
        "model", rows, tf.calibrated.points, variants, "Calibration"))


# ---------------------------------------------------------------------------
# CSV
# ---------------------------------------------------------------------------

def comparison_csv_text(comparison: Comparison) -> str:
    """The points table as CSV text, ``#`` lines first (see :func:`write_comparison_csv`)."""
    head = [f"measured traction against the models, written by trackcalc {__version__}",
            f"case: {comparison.case.origin}"]
    head += [f"records: {ln}" for ln in comparison.report.splitlines()]
    head += [f"{m} model: {how}" for m, how in comparison.evaluation.items()]
    head += ["one row per measured point and quantity; vehicle totals in N; weight_N is the "
             "weight the models used; <model>_residual_N = measured_N - <model>_N",
             "metrics (RMSE, bias, R²) per model and quantity: trackcalc compare prints them; "
             "the .xlsx report has them on its Summary sheet"]
    lines = "".join(f"# {h}\n" for h in head)
    return lines + comparison.points.to_csv(index=False, float_format="%.17g",
                                            lineterminator="\n")


def write_comparison_csv(path, comparison: Comparison) -> Path:
    """Write the compared points as CSV, atomically: one row per point and quantity.

    The CSV carries the points, not the metrics (those are a few lines, on
    the workbook's Summary sheet and printed by ``trackcalc compare``): the
    columns of :attr:`~trackcalc.analysis.Comparison.points`, SI units in
    their names (``slip``, ``weight_N``, ``measured_N``, ``<model>_N``,
    ``<model>_residual_N``), every float with all its digits.  ``#`` lines
    at the top name the case, the records' report and how each model was
    solved; ``pandas.read_csv(path, comment="#")`` reads it back.

    Parameters
    ----------
    path : str or Path
        the file [-]
    comparison : Comparison
        from :func:`trackcalc.analysis.compare_traction`

    Returns
    -------
    Path
        ``path``
    """
    text = comparison_csv_text(comparison)
    p = Path(path)
    try:
        return write_atomic(p, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    except OSError as exc:
        raise CaseFileError(f"cannot write {p}: {exc.strerror or exc}") from None
