"""The Inputs and Uncertainty sheets of the calculation workbook.

:func:`write_inputs` writes every case parameter and the run options, each
value a named input cell with its valid range as data validation, the values
the results were computed with beside them (the status cell compares the
two), and the values the case's choices select (the shear law in use, Wong's
internal resistance) as named formulas.  :func:`write_uncertainty` writes the
standard deviations and correlations of the uncertain inputs.  The layout is
the file format of :mod:`trackcalc.iotools.workbook_format`, which the reader
reads back.
"""

from __future__ import annotations

from pathlib import Path

from ...core.parameters import PARAMETERS
from ...iotools.workbook_format import (
    CORRELATION_HEADERS,
    FORMAT_MARKER,
    INPUT_HEADERS,
    INPUT_NAMES,
    KEY_HEADER,
    RUN_ROWS,
    SD_HEADERS,
    VALUE_HEADER,
)
from ...models.case import Case
from ...models.results import internal_terms
from ..sheetlayout import column_letter, page_setup
from .cells import (
    STATUS_OK,
    STATUS_STALE,
    Check,
    Writer,
    fit_row_heights,
    number_format,
    status_check,
    status_style,
    validation,
    value_format,
)
from .formulas import xl_display_value, xl_shear_choice, xl_wong_internal_resistance

__all__ = ["EXPLORER_MARK", "write_inputs", "write_uncertainty"]


#: Columns of the Inputs table: the key, its value, and the value the results were computed with.
_KEY_COL = INPUT_HEADERS.index(KEY_HEADER) + 1
_VALUE_COL = INPUT_HEADERS.index(VALUE_HEADER) + 1
_UNIT_COL = INPUT_HEADERS.index("unit") + 1
_DISPLAY_COL = INPUT_HEADERS.index("in display units") + 1
_RANGE_COL = INPUT_HEADERS.index("valid range") + 1
_SOURCE_COL = INPUT_HEADERS.index("source") + 1
_USED_COL = len(INPUT_HEADERS)

#: Widths of the Inputs columns B to I (A fits the longest key): the table prints on one
#: A4 page, landscape (columns A to H; I, the copy of D the status compares, is on screen),
#: most descriptions and sources on one line, a long text value in a smaller font.
_INPUT_WIDTHS = (7, 72, 32, 12, 18, 24, 38, 22)

#: A text value longer than this (the soil's source) is shown in :data:`_LONG_TEXT_SIZE` pt.
_LONG_TEXT = 120
_LONG_TEXT_SIZE = 8


#: A case changed in an explorer (trackcalc.ui) says so in its origin, after this mark:
#: ``"<built-in default> | changed in the explorer: soil.c_a from 2.69 to 3.50 kPa; ..."``.
EXPLORER_MARK = " | changed in the explorer: "


def _param_value(case: Case, p):
    v = getattr(getattr(case, p.table), p.key)
    if p.kind == "tilt" and v is None:
        return "auto"
    return v


def _source_text(case: Case, p, value) -> str:
    origin, _, changed = case.origin.partition(EXPLORER_MARK)
    if origin.startswith("<"):
        where = "built-in default case" if "default" in origin else "case built in Python"
    elif origin.lower().endswith(".xlsx"):
        where = f"workbook {Path(origin).name}"
    else:
        where = f"case file {Path(origin).name}"
    parts = [where]
    for item in changed.split("; ") if changed else ():
        key, _, what = item.partition(" ")
        if key == f"{p.table}.{p.key}":
            parts.append(f"changed in the explorer {what}")
    if p.default not in (None, "optional") and value == (
            "auto" if p.kind == "tilt" and p.default == "auto" else p.default):
        parts.append("trackcalc default")
    if p.table == "soil" and p.key not in ("name", "source"):
        parts.append("see soil.source")
    return "; ".join(parts)


def write_inputs(w: Writer, ws, case: Case, node_slip):
    """The Inputs sheet: the parameters, the run options, the status and the acting values."""
    from openpyxl.styles import Alignment, Font
    from openpyxl.worksheet.datavalidation import DataValidation

    w.title(ws, "trackcalc — inputs",
            "Edit the values in column D (input cells, named in_<key>), then run  trackcalc run "
            "<this file>  to recompute everything. Numbers in D are SI (angles in degrees); "
            "column F shows each in the unit the other sheets use (kN, kPa, mm).")
    ws["A3"] = "workbook format"
    ws["B3"] = FORMAT_MARKER
    w.name("tc_format", ws, 3, 2)
    ws["A4"] = "status"
    ws["A4"].font = Font(bold=True)
    status = ws.cell(row=4, column=2)
    hrow = 6
    for j, h in enumerate(INPUT_HEADERS, start=1):
        w.header(ws, hrow, j, h)
    rows = []
    for p in PARAMETERS:
        v = _param_value(case, p)
        rows.append((f"{p.table}.{p.key}", p.symbol, p.description, v, p.si_unit,
                     p.range_text() + (f" {p.si_unit}" if p.si_unit not in ("", "-") else ""),
                     _source_text(case, p, v), p))
    run = case.run
    run_values = {"run.models": ", ".join(run.models), "run.slip_start": run.slip_start,
                  "run.slip_stop": run.slip_stop, "run.slip_num": run.slip_num,
                  "run.node_slip": node_slip}
    for key, sym, desc, unit, rng in RUN_ROWS:
        rows.append((key, sym, desc, run_values[key], unit, rng, "run options of this export",
                     None))
    r = hrow + 1
    first = r
    for key, sym, desc, v, unit, rng, src, p in rows:
        ws.cell(row=r, column=_KEY_COL, value=key).font = Font(name="Consolas")
        ws.cell(row=r, column=2, value=sym)
        ws.cell(row=r, column=3, value=desc).alignment = Alignment(wrap_text=True,
                                                                    vertical="top")
        c = ws.cell(row=r, column=_VALUE_COL, value=v)
        c.style = "Input"
        c.number_format = value_format(v)
        if isinstance(v, str) and len(v) > _LONG_TEXT:
            c.font = Font(name=c.font.name, size=_LONG_TEXT_SIZE, color=c.font.color)
        ws.cell(row=r, column=_UNIT_COL, value=unit)
        ws.cell(row=r, column=_RANGE_COL, value=rng)
        ws.cell(row=r, column=_SOURCE_COL, value=src)
        used = ws.cell(row=r, column=_USED_COL, value=v)
        used.style = "trackcalc solver value"
        used.number_format = value_format(v)
        if isinstance(v, str) and len(v) > _LONG_TEXT:  # its start, not a tall row
            used.alignment = Alignment(wrap_text=False, vertical="top")
        w.name(INPUT_NAMES[key], ws, r, _VALUE_COL)
        ref = f"{column_letter(_VALUE_COL)}{r}"
        _display_cell(w, ws, r, p, v, ref)
        if p is not None:
            spec = validation(p, ref)
            text = f"{p.description}; {p.range_text()} {p.si_unit}".strip()
        else:
            spec = {
                "run.slip_start": dict(type="decimal", operator="between", formula1="0",
                                       formula2="1"),
                "run.slip_stop": dict(type="decimal", operator="between", formula1="0",
                                      formula2="1"),
                "run.slip_num": dict(type="whole", operator="greaterThanOrEqual",
                                     formula1="1"),
                "run.node_slip": dict(type="decimal", operator="between", formula1="0",
                                      formula2="1", allow_blank=True),
            }.get(key)
            text = f"{desc}; {rng}"
        if spec is not None:
            dv = DataValidation(showErrorMessage=True, showInputMessage=True,
                                errorTitle=key[:32], error=f"{key}: {text}"[:255],
                                promptTitle=key[:32], prompt=text[:255], **spec)
            ws.add_data_validation(dv)
            dv.add(ref)
        r += 1
    last = r - 1
    vcol, ucol = column_letter(_VALUE_COL), column_letter(_USED_COL)
    w.formula(ws, 4, 2,
              f'=IF(SUMPRODUCT((({vcol}{first}:{vcol}{last})<>({ucol}{first}:{ucol}{last}))*1)'
              f'=0,"{STATUS_OK}","{STATUS_STALE}")', status_check())
    status_style(ws, status)
    w.name("tc_status", ws, 4, 2)
    _write_acting_inputs(w, ws, case, hrow)
    key_width = 1.2 * max(len(row[0]) for row in rows) + 2  # Consolas is wider than a digit
    for j, width in enumerate((key_width, *_INPUT_WIDTHS), start=1):
        ws.column_dimensions[column_letter(j)].width = width
    wrapped = "".join(column_letter(j) for j in (3, _VALUE_COL, _RANGE_COL, _SOURCE_COL))
    fit_row_heights(ws, range(first, last + 1), wrapped)
    ws.freeze_panes = ws.cell(row=hrow + 1, column=1)
    # one page: fitted to the page's width and height (docs/excel.md, Printing)
    for r in range(first, last + 1):  # a gap between the right-aligned values and the text
        for j in (_RANGE_COL, _UNIT_COL):
            cell = ws.cell(row=r, column=j)
            cell.alignment = Alignment(horizontal="left", indent=1,
                                       vertical=cell.alignment.vertical,
                                       wrap_text=cell.alignment.wrap_text)
    page_setup(ws, f"A1:{column_letter(_SOURCE_COL)}{last}", title_rows=f"{hrow}:{hrow}",
               fit_height=1)


def _display_cell(w: Writer, ws, r: int, p, v, ref: str):
    """The value in its display unit, with the unit in the number format (``2.69 kPa``).

    A formula on the SI input cell, so that it follows an edit; not read back (the reader
    reads column D).  Written for the numeric keys that have a value at export; empty for
    text, choices, counts, the tilt and the run options.
    """
    if p is None or p.kind in ("str", "choice", "int", "tilt") or \
            not isinstance(v, (int, float)) or isinstance(v, bool):
        return
    shown = p.to_display(float(v))
    unit = p.display_unit
    fmt = value_format(shown) + (f' "{unit}"' if unit not in ("", "-") else "")
    w.formula(ws, r, _DISPLAY_COL, xl_display_value(ref, p.scale),
              Check(shown, rtol=1e-12), fmt=fmt)


def write_uncertainty(w: Writer, ws, case: Case):
    """The Uncertainty sheet: each uncertain key's sd, then the correlations that are not 0.

    The means are the values on the Inputs sheet.
    :func:`trackcalc.iotools.workbook_reader.read_workbook` reads both tables back, so
    that ``trackcalc run book.xlsx --samples N`` samples the same distribution as the case
    file did.
    """
    unc = case.uncertainty
    w.title(ws, "trackcalc — uncertain inputs",
            "Standard deviations of some inputs (their means are the values on the Inputs "
            "sheet) and their correlations; trackcalc run <this file> --samples N samples them "
            "(a correlated normal, truncated to each key's valid range).")
    row = 3
    for j, h in enumerate(SD_HEADERS, start=1):
        w.header(ws, row, j, h)
    units = {f"{p.table}.{p.key}": p.si_unit for p in PARAMETERS}
    for name, sd in zip(unc.names, unc.sd, strict=True):
        row += 1
        ws.cell(row=row, column=1, value=name)
        c = ws.cell(row=row, column=2, value=float(sd))
        c.style = "Input"
        c.number_format = value_format(float(sd))
        ws.cell(row=row, column=3, value=units.get(name, ""))
    row += 2
    for j, h in enumerate(CORRELATION_HEADERS, start=1):
        w.header(ws, row, j, h)
    for pair, rho in unc.pairs().items():
        row += 1
        ws.cell(row=row, column=1, value=pair)
        c = ws.cell(row=row, column=2, value=float(rho))
        c.style = "Input"
        c.number_format = "0.000000"
    for col, width in zip("ABC", (34, 16, 14), strict=True):
        ws.column_dimensions[col].width = width
    page_setup(ws, f"A1:C{row}", landscape=False)


def _write_acting_inputs(w: Writer, ws, case: Case, hrow: int):
    """The values the case's choices select, as named formula cells beside the inputs.

    ``shear_cohesion`` and ``shear_angle`` are the Coulomb line that acts on
    the track (``[track] shear``: c_a, delta or c, phi; models.case.track_shear),
    ``internal_resistance_wong`` Wong's internal resistance per track (0 unless
    ``[track] internal_resistance_rule = "wong"``).  Every sheet's formulas use
    them, so that editing c (or the choice) recalculates the results that
    depend on it.  The headers avoid "key" and "value", which name the
    reader's columns.
    """
    from openpyxl.styles import Alignment

    law = case.shear_law
    _, wong = internal_terms(case)
    col = _USED_COL + 2
    for j, h in enumerate(("derived from the inputs", "in use", "unit", "how"), start=col):
        w.header(ws, hrow, j, h)
    rows = [
        ("shear_cohesion", "cohesion of the shear law in use",
         xl_shear_choice("in_shear", "in_c", "in_c_a"),
         Check(law.cohesion), "Pa", '[track] shear: "rubber" c_a (eq. 4.1), "soil" c (eq. 2.11)'),
        ("shear_angle", "friction angle of the shear law in use",
         xl_shear_choice("in_shear", "in_phi", "in_delta"), Check(law.angle), "deg",
         '[track] shear: "rubber" delta (eq. 4.1), "soil" phi (eq. 2.11)'),
        # the vehicle's mass in tonnes times (222 + 3 V[km/h]) N, over the tracks; 0 with
        # the chapter's fraction, which the sheets apply to F_t themselves
        ("internal_resistance_wong", "Wong's internal resistance per track",
         xl_wong_internal_resistance("in_weight", "in_speed", "in_tracks"),
         Check(wong, atol=1e-12), "N",
         '[track] internal_resistance_rule = "wong": W[t] (222 + 3 V[km/h]) / n_t; else 0'),
    ]
    for k, (name, label, text, chk, unit, how) in enumerate(rows, start=hrow + 1):
        ws.cell(row=k, column=col, value=label).alignment = Alignment(wrap_text=True,
                                                                       vertical="top")
        w.formula(ws, k, col + 1, text, chk, fmt=number_format(unit))
        w.name(name, ws, k, col + 1)
        ws.cell(row=k, column=col + 2, value=unit)
        ws.cell(row=k, column=col + 3, value=how).alignment = Alignment(wrap_text=True,
                                                                         vertical="top")
    for j, width in zip(range(col, col + 4), (30, 14, 7, 44), strict=True):
        ws.column_dimensions[column_letter(j)].width = width
