"""The sensitivity study in files: a formatted sheet with a native tornado chart, and CSV.

:func:`write_sensitivity_workbook` (``trackcalc sensitivity ... -o s.xlsx``)
writes one sheet, *Sensitivity*, that prints on A4: what was studied (the
case, its soil and values, the model, the result, the slip, the keys and how
they were moved, the Sobol sample and seed), the notes of both studies
(:func:`~trackcalc.analysis.sensitivity.study_notes`: where the drive limits
the thrust, why a key with no swing can have a large Sobol index), then per
slip the table of the swings and indices and two native bar charts: the
tornado (the change of the result with each key at its -step and +step) and
the Sobol indices.  :func:`sensitivity_csv_text` is the same table as CSV
after ``#`` lines that say the same.

Every value is in its display unit (:func:`display_table`): a key in its
registry's :attr:`~trackcalc.core.parameters.Parameter.display_unit` (kPa,
mm, kN/m^(n+2)), the result in kN (a force), % (the efficiency) or as it is;
the slip as a fraction.  openpyxl is imported inside the functions.
"""

from __future__ import annotations

import datetime
import math

import numpy as np
import pandas as pd

from ..analysis.sensitivity import (
    CASE_SD,
    OneAtATime,
    SobolIndices,
    result_unit,
    sensitivity_table,
    step_text,
    study_notes,
)
from ..core.styles import CYCLE_HEX
from ..core.version import __version__
from .sheetlayout import chart_title, column_letter, page_setup
from .workbook.cells import LINE_HEIGHT, value_format, wrapped_lines

__all__ = ["display_table", "sensitivity_csv_text", "build_sensitivity_workbook",
           "write_sensitivity_workbook", "DISPLAY_COLUMNS"]

#: The columns of :func:`display_table` in the key's display unit (column ``unit``) and
#: in the result's (column ``result_unit``).
DISPLAY_COLUMNS = {"unit": ("value", "step", "low_value", "high_value", "sobol_sd"),
                   "result_unit": ("base_result", "low_result", "high_result", "low_change",
                                   "high_change", "swing")}

#: The colours of the -step and +step bars and of S1 and ST: those of the plots
#: (ui.plotting.sensitivity.SENSITIVITY_COLOURS: cycle C9 and C4).
_LOW, _HIGH = CYCLE_HEX["C9"], CYCLE_HEX["C4"]

_RESULT_TEXT = {"drawbar_pull_N": ("drawbar pull", "F_h"),
                "tractive_effort_N": ("tractive effort", "F_t"),
                "tractive_efficiency": ("tractive efficiency", "η"),
                "traction_coefficient": ("traction coefficient", "C_ct"),
                "net_traction_ratio": ("net traction ratio", "F_h/W"),
                "motion_resistance_N": ("motion resistance", "R_r"),
                "external_resistance_N": ("external resistance", "R_e"),
                "internal_resistance_N": ("internal resistance", "R_i")}


def _result_text(result: str) -> tuple[str, str]:
    """The words and the symbol of a result column."""
    return _RESULT_TEXT.get(result, (result.removesuffix("_N").replace("_", " "), result))


def display_table(oat: OneAtATime, indices: SobolIndices | None = None) -> pd.DataFrame:
    """Both studies in one table in display units: what the CSV and the sheet show.

    The columns of :func:`~trackcalc.analysis.sensitivity.sensitivity_table`
    with ``value``, ``step``, ``low_value``, ``high_value`` and ``sobol_sd``
    in the key's display unit (column ``unit``), ``base_result``,
    ``low_result``, ``high_result`` and ``swing`` in the result's (column
    ``result_unit``: kN for a force, % for the efficiency), and two more in
    it: ``low_change`` and ``high_change``, the result at the step minus the
    result at the case's values (the tornado's bars).

    Parameters
    ----------
    oat : OneAtATime
        the one-at-a-time study [-]
    indices : SobolIndices, optional
        the Sobol indices at the same slips [-]

    Returns
    -------
    pandas.DataFrame

    Examples
    --------
    >>> from trackcalc import default_case
    >>> from trackcalc.analysis.sensitivity import one_at_a_time
    >>> t = display_table(one_at_a_time(default_case(), "uniform", 0.2, names="K, c_a"))
    >>> t[["name", "unit", "value", "result_unit", "swing"]].round(3).values.tolist()
    [['soil.c_a', 'kPa', 2.69, 'kN', 0.574], ['soil.K', 'mm', 25.0, 'kN', 0.275]]
    """
    unit, scale = result_unit(oat.result)
    table = sensitivity_table(oat, indices)
    key_scale = oat.table["scale"].to_numpy(dtype=float)
    out = table.copy()
    for col in DISPLAY_COLUMNS["unit"]:
        if col in out:
            out[col] = out[col].to_numpy(dtype=float) / key_scale
    out.insert(out.columns.get_loc("base_result"), "result_unit", unit)
    out["low_change"] = out["low_result"] - out["base_result"]
    out["high_change"] = out["high_result"] - out["base_result"]
    for col in DISPLAY_COLUMNS["result_unit"]:
        out[col] = out[col].to_numpy(dtype=float) / scale
    order = [c for c in out.columns if c not in ("low_change", "high_change")]
    at = order.index("swing")
    return out[order[:at] + ["low_change", "high_change"] + order[at:]]


def _what(case, oat: OneAtATime, indices) -> list[tuple[str, str]]:
    """``(label, text)`` of what was studied: the case, the model, the keys, the sample."""
    words, symbol = _result_text(oat.result)
    unit, _ = result_unit(oat.result)
    inputs = oat.table.drop_duplicates("name").set_index("name")
    names = list(oat.names) or inputs.index.tolist()
    ten = [n for n in names if inputs.at[n, "source"] != CASE_SD]
    rows = [("case", case.origin if case is not None else "(not given)")]
    if case is not None:
        rows += [("soil", case.soil.name or "(unnamed)"), ("case values", case.summary())]
    rows += [("model", f"{oat.model}"),
             ("result", f"{words} {symbol} [{unit}] ({oat.result})"),
             ("slip", ", ".join(f"{100 * s:.4g} %" for s in oat.slip)),
             ("keys moved", f"{', '.join(names)}: "
              + ("-10 % and +10 % of each value (the case gives no sd)"
                 if len(ten) == len(names) else
                 ("-1 and +1 sd (the case's)" + (f"; -10 % and +10 % of the value of "
                                                 f"{', '.join(ten)} (no sd)" if ten else ""))))]
    if indices is None:
        rows.append(("Sobol indices", "not computed (--samples 0)"))
    else:
        rows.append(("Sobol indices", f"{indices.n} × {len(indices.names) + 2} = "
                     f"{indices.evaluations:,} evaluations, seed {indices.seed}, "
                     f"{100 * indices.confidence:g} % bootstrap intervals"))
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    rows.append(("written by", f"trackcalc {__version__}, "
                 f"{now.isoformat().replace('+00:00', 'Z')}"))
    return rows


def sensitivity_csv_text(oat: OneAtATime, indices: SobolIndices | None = None,
                         case=None) -> str:
    """The study as CSV: ``#`` lines (what was studied, the notes), then :func:`display_table`.

    ``pandas.read_csv(io.StringIO(text), comment="#")`` reads the table back.

    Examples
    --------
    >>> import io
    >>> from trackcalc import default_case
    >>> from trackcalc.analysis.sensitivity import one_at_a_time
    >>> case = default_case()
    >>> text = sensitivity_csv_text(one_at_a_time(case, "uniform", 0.2, names="K"), case=case)
    >>> text.splitlines()[0]
    '# trackcalc sensitivity study: which input moves the drawbar pull most'
    >>> pd.read_csv(io.StringIO(text), comment="#")[["name", "unit", "step"]].values.tolist()
    [['soil.K', 'mm', 2.5]]
    """
    words, _ = _result_text(oat.result)
    head = [f"trackcalc sensitivity study: which input moves the {words} most"]
    for label, text in _what(case, oat, indices):
        lines = text.splitlines() or [""]
        head.append(f"{label}: {lines[0]}")
        head += [f"  {ln}" for ln in lines[1:]]
    head += [f"note: {n}" for n in study_notes(oat, indices)]
    head.append("columns value, step, low_value, high_value, sobol_sd in the key's display "
                "unit (column unit); base_result, low_result, high_result, low_change, "
                "high_change, swing in column result_unit; slip a fraction")
    table = display_table(oat, indices)
    return ("".join(f"# {h}\n" for h in head)
            + table.to_csv(index=False, float_format="%.10g", lineterminator="\n"))


# ---------------------------------------------------------------------------
# the workbook
# ---------------------------------------------------------------------------

#: Columns of the sheet's table: (header, column of display_table, width, kind).
_COLUMNS = (
    ("key", "name", 22, "key"), ("what", "label", 26, "text"), ("unit", "unit", 11, "text"),
    ("value", "value", 11, "value"), ("−step", "low_value", 11, "value"),
    ("+step", "high_value", 11, "value"), ("step from", "source", 13, "text"),
    ("{s} at −step [{u}]", "low_result", 11, "result"),
    ("{s} at +step [{u}]", "high_result", 11, "result"),
    ("change at −step [{u}]", "low_change", 11, "result"),
    ("change at +step [{u}]", "high_change", 11, "result"),
    ("swing [{u}]", "swing", 11, "result"),
    ("Sobol sd", "sobol_sd", 10, "value"), ("S1", "S1", 8, "index"),
    ("S1 {p} low", "S1_lo", 8, "index"), ("S1 {p} high", "S1_hi", 8, "index"),
    ("ST", "ST", 8, "index"), ("ST {p} low", "ST_lo", 8, "index"),
    ("ST {p} high", "ST_hi", 8, "index"),
)

_TEXT_COLS = 12  # the label column A and the text spanning B to L


def _result_format(unit: str) -> str:
    return {"kN": "#,##0.000", "%": "0.00"}.get(unit, "0.0000")


def _bar_chart(title, axis_title, n_rows):
    """A horizontal bar chart, the first category on top, the value axis below."""
    from openpyxl.chart import BarChart

    ch = BarChart()
    ch.type = "bar"
    ch.grouping = "clustered"
    chart_title(ch, title)
    ch.y_axis.title = axis_title
    ch.x_axis.delete = False
    ch.y_axis.delete = False
    ch.x_axis.scaling.orientation = "maxMin"  # the table's first row (largest) on top
    ch.y_axis.crosses = "max"  # the value axis at the bottom (the last category)
    ch.x_axis.tickLblPos = "low"  # the keys' labels at the left, clear of negative bars
    ch.legend.position = "b"
    ch.width = 16.0
    ch.height = max(6.0, 2.8 + 0.75 * n_rows)
    return ch


def _bar_series(ws, col, first, last, title, colour):
    from openpyxl.chart import Reference, Series

    s = Series(Reference(ws, min_col=col, min_row=first, max_row=last), title=title)
    s.graphicalProperties.solidFill = colour
    s.graphicalProperties.line.solidFill = colour
    return s


def build_sensitivity_workbook(oat: OneAtATime, indices: SobolIndices | None = None,
                               case=None):
    """The sensitivity workbook in memory (see :func:`write_sensitivity_workbook`).

    Returns
    -------
    openpyxl.Workbook
    """
    from openpyxl import Workbook
    from openpyxl.chart import Reference
    from openpyxl.styles import Alignment, Font, PatternFill
    from openpyxl.worksheet.cell_range import CellRange

    table = display_table(oat, indices)
    words, symbol = _result_text(oat.result)
    unit, _ = result_unit(oat.result)
    pct = f"{100 * (indices.confidence if indices is not None else 0.95):g} %"
    columns = [c for c in _COLUMNS if indices is not None or c[3] != "index"
               and c[1] != "sobol_sd"]
    wb = Workbook()
    wb.properties.creator = "trackcalc"
    wb.properties.title = f"trackcalc sensitivity of the {words}"
    ws = wb.active
    ws.title = "Sensitivity"
    for j, (_, _, width, _) in enumerate(columns, start=1):
        ws.column_dimensions[column_letter(j)].width = width
    text_width = sum(c[2] for c in columns[1:_TEXT_COLS])
    bold, top = Font(bold=True), Alignment(vertical="top", wrap_text=True)
    head_fill = PatternFill("solid", fgColor="DDEBF7")
    step = step_text(oat.table["source"])
    ws["A1"] = (f"Sensitivity of the {words} {symbol}: which input moves it most "
                f"({oat.model} model, one key at a time {step}"
                + ("" if indices is None else ", Sobol indices") + ")")
    ws["A1"].font = Font(bold=True, size=13)
    ws["A2"] = (f"Values in display units: each key in its unit (column C), the {words} in "
                f"{unit}; the tornado chart shows the change of the {words} with each key at "
                "its -step and +step, the others at the case's values.")
    ws["A2"].font = Font(italic=True)
    row = 3

    def item(label, text, warn=False):
        nonlocal row
        row += 1
        ws.cell(row, 1, label).font = bold
        ws.cell(row, 1).alignment = Alignment(vertical="top")
        c = ws.cell(row, 2, text)
        c.alignment = top
        if warn:
            c.font = Font(bold=True, color="C00000")
        ws.merged_cells.add(CellRange(f"B{row}:{column_letter(_TEXT_COLS)}{row}"))
        n = wrapped_lines(text, text_width)
        if n > 1:
            ws.row_dimensions[row].height = LINE_HEIGHT * n + 2

    for label, text in _what(case, oat, indices):
        item(label, text)
    for k, note in enumerate(study_notes(oat, indices)):
        limits = "drive limits the thrust" in note or "total Sobol index of" in note
        item("notes" if k == 0 else "", note, warn=limits)
    charts_at = []
    for m, s in enumerate(oat.slip):
        rows = table[np.isclose(table["slip"], float(s), rtol=0.0, atol=1e-12)]
        base = float(rows["base_result"].iloc[0])
        row += 2
        head = f"At slip {100 * float(s):.4g} %: {symbol} = {base:,.4g} {unit} at the case's values"
        if oat.drive_limited is not None and oat.drive_limited[m]:
            head += ("; the drive limits the thrust at this slip: the soil's keys cannot "
                     "move it")
        ws.cell(row, 1, head).font = Font(bold=True, size=12)
        row += 1
        for j, (h, _, _, _) in enumerate(columns, start=1):
            c = ws.cell(row, j, h.format(s=symbol, u=unit, p=pct))
            c.font, c.fill, c.alignment = bold, head_fill, top
        ws.row_dimensions[row].height = LINE_HEIGHT * max(
            wrapped_lines(h.format(s=symbol, u=unit, p=pct), w, bold=True)
            for h, _, w, _ in columns) + 2
        first = row + 1
        for rec in rows.to_dict("records"):
            row += 1
            for j, (_, col, _, kind) in enumerate(columns, start=1):
                v = rec.get(col)
                if isinstance(v, (float, np.floating)):
                    v = float(v)
                    if not math.isfinite(v):
                        v = None
                c = ws.cell(row, j, v)
                if kind == "text" and j > 2:
                    c.alignment = Alignment(horizontal="center")
                if col == "low_value" and rec["low_edge"] or col == "high_value" and \
                        rec["high_edge"]:
                    c.font = Font(italic=True)  # stopped at the valid range's edge (notes)
                if kind == "key":
                    c.font = Font(name="Consolas")
                elif kind == "value" and v is not None:
                    c.number_format = value_format(v)
                elif kind == "result":
                    c.number_format = _result_format(unit)
                elif kind == "index":
                    c.number_format = "0.000"
        last = row
        cols = {col: j for j, (_, col, _, _) in enumerate(columns, start=1)}
        sources = rows["source"]
        tornado = _bar_chart(f"{words.capitalize()} at slip {100 * float(s):.4g} %: one key "
                             f"at a time, {step_text(sources)}",
                             f"change of {symbol} from {base:,.4g} {unit} [{unit}]", len(rows))
        tornado.overlap = 100
        tornado.gapWidth = 40
        tornado.y_axis.number_format = "0.0" if unit == "kN" else "0.00"
        tornado.series.append(_bar_series(ws, cols["low_change"], first, last,
                                          f"key at {step_text(sources, '−')}", _LOW))
        tornado.series.append(_bar_series(ws, cols["high_change"], first, last,
                                          f"key at {step_text(sources, '+')}", _HIGH))
        tornado.set_categories(Reference(ws, min_col=1, min_row=first, max_row=last))
        charts = [tornado]
        if indices is not None:
            sobol = _bar_chart(f"{words.capitalize()} at slip {100 * float(s):.4g} %: Sobol "
                               "indices", "share of the variance [-]", len(rows))
            sobol.gapWidth = 60
            sobol.series.append(_bar_series(ws, cols["S1"], first, last, "first order S1",
                                            _LOW))
            sobol.series.append(_bar_series(ws, cols["ST"], first, last, "total ST", _HIGH))
            sobol.set_categories(Reference(ws, min_col=1, min_row=first, max_row=last))
            lo = min(0.0, float(np.nanmin(rows[["S1_lo", "ST_lo"]].to_numpy())))
            sobol.y_axis.scaling.min = math.floor(lo * 5) / 5  # a whole major unit
            sobol.y_axis.scaling.max = 1.0
            sobol.y_axis.majorUnit = 0.2
            sobol.y_axis.number_format = "0.0"
            charts.append(sobol)
        row += 2
        charts_at.append((row, charts))
        height_rows = math.ceil(max(c.height for c in charts) / 0.53) + 1  # 15 pt rows
        row += height_rows
    for r, charts in charts_at:
        ws.add_chart(charts[0], f"A{r}")
        if len(charts) > 1:
            # the second chart beside the first: past the columns 16 cm take
            used, j = 0.0, 0
            while used < 16.6 and j < len(columns):
                used += columns[j][2] * 0.19 + 0.13
                j += 1
            ws.add_chart(charts[1], f"{column_letter(j + 1)}{r}")
    last_col = column_letter(len(columns))
    page_setup(ws, f"A1:{last_col}{row}")
    ws.oddFooter.left.text = "trackcalc sensitivity study"
    return wb


def write_sensitivity_workbook(path, oat: OneAtATime, indices: SobolIndices | None = None,
                               case=None):
    """Write the sensitivity sheet to ``path`` (``.xlsx``); the caller makes it atomic.

    The command line writes through its
    :class:`~trackcalc.iotools.atomic.OutputTransaction`, which hands this a
    temporary path beside the target and renames it when every output is
    written.

    Parameters
    ----------
    path : str or Path
        the file to write [-]
    oat : OneAtATime
        the one-at-a-time study [-]
    indices : SobolIndices, optional
        the Sobol indices at the same slips [-]
    case : Case, optional
        the case studied: its origin, soil and values go on the sheet [-]
    """
    build_sensitivity_workbook(oat, indices, case).save(path)
