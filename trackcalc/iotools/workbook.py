"""Excel calculation sheets that recalculate, and reading their inputs back.

:func:`write_workbook` exports a case and its slip sweep as an ``.xlsx``
calculation sheet that an engineer can open, read, check and recalculate:

``Inputs``
    every case parameter (key, symbol, description, value, unit, valid range,
    source), each value cell a defined name ``in_<key>`` with data
    validation of its range, and the run options.
``Results``
    one table per model against slip (vehicle totals), frozen headers.
``Charts``
    native scatter charts of the forces and the efficiency against slip.
``Uniform``
    the uniform-pressure model as live Excel formulas on the named inputs
    (the closed form of the thrust integral, eqs. 4.3, 4.9, 4.30, 4.32–4.35).
``Trapezoidal``, ``Rigid``, ``Flexible``
    node-by-node sheets at one slip, as the thesis spreadsheet worked: one row
    per node, pressure, shear displacement, shear stress and force components
    as formulas, totals by the trapezoid rule; the solver's results that a
    sheet cannot reproduce (the weight-transfer fixed point, the wheel
    sinkages and the geometry) enter as labelled values.
``Data``
    the whole sweep, every column, as values.
``About``
    version, date, case, options, and the equations each sheet implements.

:func:`read_case_from_workbook` reads the Inputs sheet of such a workbook
(possibly edited) back into a :class:`~trackcalc.models.case.Case`, with the same
checks and messages as a case file.  The layout is described in
``docs/excel.md``.

openpyxl is imported inside the functions, so that importing this module
(or :mod:`trackcalc`) does not load it.
"""

from __future__ import annotations

import dataclasses
import datetime
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..core.errors import CaseFileError
from ..core.parameters import MODEL_NAMES, PARAMETERS, SINKAGE_MODES
from ..core.styles import MODEL_DASHES, QUANTITY_STYLES, model_hex
from ..core.version import __version__
from ..equations.contact import shear_displacement
from ..equations.drive import friction_drive_limit
from ..equations.geometry import tilt_angle
from ..equations.performance import tractive_efficiency
from ..equations.pressure import linear_contact, trapezoid_pressure, uniform_pressure
from ..equations.profiles import flexible_profile, rigid_profile
from ..equations.resistance import compaction_resistance, track_compaction_resistance
from ..equations.soil import (
    bekker_modulus,
    bekker_pressure,
    bekker_sinkage,
    shear_stress_development,
)
from ..models.case import Case, make_run
from ..models.results import internal_terms, track_internal_resistance
from ..models.sweep import sweep
from .atomic import write_atomic
from .bandsheet import write_bands_sheet
from .sheetlayout import (  # noqa: F401 - the layout helpers, also used by fieldbook
    _CHART_COLS,
    _CHART_ROWS,
    _CHART_SIZE,
    _axis_format,
    _chart_grid,
    _col,
    _nice_axis,
    _page_setup,
    _scatter,
    _series,
)

__all__ = [
    "write_workbook",
    "build_workbook",
    "Book",
    "Check",
    "FORMAT_MARKER",
    "NODE_INTERVALS",
    "PRINT_NODES",
    "EXACT_RTOL",
    "INPUT_NAMES",
]

#: Written on the Inputs sheet; :func:`~trackcalc.iotools.workbook_reader.read_workbook`
#: requires it.
FORMAT_MARKER = "trackcalc-workbook/1"

#: Equal intervals of the trapezoid rule per contact interval of a node sheet
#: (the flexible track has up to four: front arc, two span pieces, rear arc).
NODE_INTERVALS = {"trapezoidal": 400, "rigid": 400, "flexible": 200}

#: Rows of a node table that a node sheet prints (its print area ends there).
PRINT_NODES = 60

#: Relative tolerance of formula cells that repeat trackcalc's arithmetic
#: (the closed-form sheet, the node-level cells): what a spreadsheet that
#: computes in double precision must reproduce.
EXACT_RTOL = 1e-9

_SHEET_TITLES = {"uniform": "Uniform", "trapezoidal": "Trapezoidal", "rigid": "Rigid",
                 "flexible": "Flexible"}
_PREFIX = {"uniform": "uf", "trapezoidal": "tz", "rigid": "rg", "flexible": "fx"}

#: Run options stored on the Inputs sheet beside the case parameters:
#: (key, symbol, description, unit, range text).
_RUN_ROWS = (
    ("run.models", "", "models to compute, comma-separated (" + ", ".join(MODEL_NAMES) + ")",
     "", "names"),
    ("run.slip_start", "i_0", "first slip of the sweep", "-", "[0, 1]"),
    ("run.slip_stop", "i_1", "last slip of the sweep", "-", "[0, 1]"),
    ("run.slip_num", "", "number of slips in the sweep", "", "whole number >= 1"),
    ("run.node_slip", "i_n", "slip of the node-by-node sheets (empty: no node sheets)", "-",
     "[0, 1]"),
)

#: Defined name of each Inputs key (``in_`` + the key; run options by their name).
INPUT_NAMES = {f"{p.table}.{p.key}": f"in_{p.key}" for p in PARAMETERS}
INPUT_NAMES.update({key: "in_" + key.split(".", 1)[1] for key, *_ in _RUN_ROWS})


@dataclass(frozen=True)
class Check:
    """What one formula cell must evaluate to.

    ``expected`` is trackcalc's own value; a recalculated cell must lie
    within ``rtol * |expected| + atol`` of it.  For cells whose formula is a
    discretisation (the trapezoid rule of the node sheets) ``exact`` is the
    value the formula itself gives in double precision (trackcalc evaluates
    the same trapezoid sum), to be met to :data:`EXACT_RTOL` relative to
    ``max(|exact|, scale)``; ``scale`` is the size of the operands (a residual
    such as ``V - W_t`` is a small difference of large numbers).
    """

    expected: Any
    rtol: float = EXACT_RTOL
    atol: float = 0.0
    exact: Any = None
    scale: float = 0.0


@dataclass
class Book:
    """A built workbook and the value every formula cell must take.

    ``checks`` maps ``(sheet title, cell coordinate)`` to :class:`Check`;
    ``tolerances`` maps each node sheet to its stated discretisation
    tolerance on forces per track [N].
    """

    workbook: Any
    checks: dict = field(default_factory=dict)
    tolerances: dict = field(default_factory=dict)


# ---------------------------------------------------------------------------
# small helpers
# ---------------------------------------------------------------------------


def _param_value(case: Case, p):
    v = getattr(getattr(case, p.table), p.key)
    if p.kind == "tilt" and v is None:
        return "auto"
    return v


def _number_format(unit: str) -> str:
    return {
        "N": "#,##0.000", "Pa": "#,##0.000", "m": "0.000000", "deg": "0.0000",
        "rad": "0.000000", "N/m": "#,##0.000", "-": "0.000000", "N m": "#,##0.000",
    }.get(unit, "General")


def _validation(p, ref: str):
    """DataValidation arguments for one input cell (``ref`` like ``D9``), or None."""
    if p.kind == "str":
        return None
    if p.kind == "choice":
        return dict(type="list", formula1='"' + ",".join(p.choices) + '"', allow_blank=False)
    if p.kind == "int":
        return dict(type="whole", operator="greaterThanOrEqual", formula1=f"{p.lo:g}")
    conds = [f"ISNUMBER({ref})"]
    if p.lo is not None:
        conds.append(f"{ref}{'>' if p.lo_open else '>='}{p.lo:g}")
    if p.hi is not None:
        conds.append(f"{ref}{'<' if p.hi_open else '<='}{p.hi:g}")
    if p.key == "cg_ahead":  # the cross-check of parse_case
        conds.append(f"ABS({ref})<(in_contact_length/2)")
    if p.key == "k_c":
        conds.append(f"(({ref}/in_width)+in_k_phi)>0")
    if p.key == "k_phi":
        conds.append(f"((in_k_c/in_width)+{ref})>0")
    formula = "AND(" + ",".join(conds) + ")"
    if p.kind == "tilt":
        formula = f'OR({ref}="auto",{formula})'
    return dict(type="custom", formula1=formula, allow_blank=p.default is not None)


def _value_format(v) -> str:
    """A number format that shows an input as the number it is, to 6 significant digits.

    ``1/3`` shows ``0.333333`` (the cell keeps every digit), ``2690`` shows
    ``2,690``, ``0.025`` shows ``0.025``, ``0.4`` shows ``0.40`` (at least two
    decimals, so that a value typed over it, 0.45, shows as typed); very small or
    large numbers are shown in scientific notation.
    """
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        return "General"
    a = abs(v)
    if a and (a < 1e-3 or a >= 1e9):
        return "0.00###E+00"
    if a >= 1 and float(v).is_integer():
        return "#,##0"
    digits = repr(float(f"{v:.6g}")).split(".")[1].rstrip("0")  # 1e-3 <= |v| < 1e9
    return "#,##0." + "0" * max(2, len(digits))


#: Text of one line of a wrapped cell: characters per unit of column width.  Excel's
#: unit is the width of a digit; prose averages narrower (about 1.2 characters in
#: Calibri, 1.25 as LibreOffice prints it with its substitute fonts), bold text wider:
#: a little less than either, so that no wrapped line is cut off.
_CHARS_PER_WIDTH = 1.15
_CHARS_PER_WIDTH_BOLD = 1.0
_LINE_HEIGHT = 15.0  # points, one line of 11 pt text


def _wrapped_lines(text, width: float, bold=False) -> int:
    """Lines that ``text`` takes, word-wrapped in a column ``width`` characters wide."""
    per = max(1, int(width * (_CHARS_PER_WIDTH_BOLD if bold else _CHARS_PER_WIDTH)))
    lines = 0
    for para in str(text).split("\n"):
        count, used = 1, 0
        for word in para.split():
            n = len(word)
            if used and used + 1 + n <= per:
                used += 1 + n
            elif used:
                count, used = count + 1, n
            else:
                used = n
            while used > per:
                count, used = count + 1, used - per
        lines += count
    return lines


def _fit_row_heights(ws, rows, cols):
    """Row heights that show every wrapped cell of ``cols`` (letters) in ``rows`` whole."""
    from openpyxl.styles import Alignment

    widths = {c: ws.column_dimensions[c].width or 8.43 for c in cols}
    for r in rows:
        n = 1
        for c in cols:
            cell = ws[f"{c}{r}"]
            if isinstance(cell.value, str) and cell.value and not cell.value.startswith("="):
                cell.alignment = Alignment(wrap_text=True, vertical="top")
                n = max(n, _wrapped_lines(cell.value, widths[c], bool(cell.font.b)))
        if n > 1:
            ws.row_dimensions[r].height = _LINE_HEIGHT * n + 2
            for c in ws[r]:  # the other cells of a tall row at its top, beside the text
                if c.value is not None and c.alignment.vertical != "top":
                    c.alignment = Alignment(vertical="top", wrap_text=c.alignment.wrap_text,
                                            horizontal=c.alignment.horizontal)


class _Writer:
    """Writes cells and records what every formula cell must evaluate to."""

    def __init__(self, wb):
        self.wb = wb
        self.checks: dict = {}
        self.tolerances: dict = {}
        self._styles()

    def _styles(self):
        from openpyxl.styles import Alignment, Font, NamedStyle, PatternFill

        solver = NamedStyle(name="trackcalc solver value")
        solver.fill = PatternFill("solid", fgColor="E7E6E6")
        solver.font = Font(italic=True, color="3A3A3A")
        self.wb.add_named_style(solver)
        head = NamedStyle(name="trackcalc header")
        head.font = Font(bold=True)
        head.fill = PatternFill("solid", fgColor="DDEBF7")
        head.alignment = Alignment(wrap_text=True, vertical="top")
        self.wb.add_named_style(head)

    def name(self, name: str, ws, row: int, col: int):
        from openpyxl.workbook.defined_name import DefinedName

        ref = f"'{ws.title}'!${_col(col)}${row}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=ref)

    def range_name(self, name: str, ws, col: str, first: int, last: int):
        from openpyxl.workbook.defined_name import DefinedName

        ref = f"'{ws.title}'!${col}${first}:${col}${last}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=ref)

    def value(self, ws, row, col, value, fmt=None, style=None):
        c = ws.cell(row=row, column=col, value=value)
        if style:
            c.style = style
        if fmt and not isinstance(value, str):
            c.number_format = fmt
        return c

    def formula(self, ws, row, col, text, check: Check, fmt=None, bold=False):
        from openpyxl.styles import Font

        if not text.startswith("="):
            text = "=" + text
        c = ws.cell(row=row, column=col, value=text)
        if fmt:
            c.number_format = fmt
        if bold:
            c.font = Font(bold=True)
        self.checks[(ws.title, c.coordinate)] = check
        return c

    def header(self, ws, row, col, text):
        c = ws.cell(row=row, column=col, value=text)
        c.style = "trackcalc header"
        return c

    def title(self, ws, text, note=None):
        from openpyxl.styles import Alignment, Font

        ws["A1"] = text
        ws["A1"].font = Font(bold=True, size=13)
        if note:
            ws["A2"] = note
            ws["A2"].alignment = Alignment(wrap_text=False)
            ws["A2"].font = Font(italic=True)


def _status_check(stale=False):
    return Check(expected=_STATUS_STALE if stale else _STATUS_OK)


def _status_style(ws, cell):
    """Green while the results are up to date, a warning (red on amber) once inputs change."""
    from openpyxl.formatting.rule import FormulaRule
    from openpyxl.styles import Font, PatternFill

    cell.font = Font(bold=True, color="006100")
    cell.fill = PatternFill("solid", fgColor="C6EFCE")
    ws.conditional_formatting.add(cell.coordinate, FormulaRule(
        formula=[f'LEFT({cell.coordinate},6)<>"Result"'], stopIfTrue=True,
        font=Font(bold=True, color="C00000"),
        fill=PatternFill(start_color="FFEB9C", end_color="FFEB9C", fill_type="solid")))


_STATUS_OK = "Results up to date with these inputs."
_STATUS_STALE = ("Inputs edited since export: formulas have recalculated, the solver values "
                 "(grey) and the Results of the non-uniform models have not; run trackcalc run "
                 "on this workbook.")


# ---------------------------------------------------------------------------
# Inputs
# ---------------------------------------------------------------------------

_INPUT_HEADERS = ("key", "symbol", "description", "value", "unit", "valid range", "source",
                  "value used for the results")
_KEY_COL, _VALUE_COL, _USED_COL = 1, 4, 8


#: A case changed in an explorer (trackcalc.ui) says so in its origin, after this mark:
#: ``"<built-in default> | changed in the explorer: soil.c_a from 2.69 to 3.50 kPa; ..."``.
EXPLORER_MARK = " | changed in the explorer: "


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


def _write_inputs(w: _Writer, ws, case: Case, node_slip):
    from openpyxl.styles import Alignment, Font
    from openpyxl.worksheet.datavalidation import DataValidation

    w.title(ws, "trackcalc — inputs",
            "Edit the values in column D (input cells, named in_<key>), then run  trackcalc run "
            "<this file>  to recompute everything. Numbers are SI (angles in degrees).")
    ws["A3"] = "workbook format"
    ws["B3"] = FORMAT_MARKER
    w.name("tc_format", ws, 3, 2)
    ws["A4"] = "status"
    ws["A4"].font = Font(bold=True)
    status = ws.cell(row=4, column=2)
    hrow = 6
    for j, h in enumerate(_INPUT_HEADERS, start=1):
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
    for key, sym, desc, unit, rng in _RUN_ROWS:
        rows.append((key, sym, desc, run_values[key], unit, rng, "run options of this export",
                     None))
    r = hrow + 1
    first = r
    for key, sym, desc, v, unit, rng, src, p in rows:
        ws.cell(row=r, column=1, value=key).font = Font(name="Consolas")
        ws.cell(row=r, column=2, value=sym)
        ws.cell(row=r, column=3, value=desc).alignment = Alignment(wrap_text=True,
                                                                    vertical="top")
        c = ws.cell(row=r, column=_VALUE_COL, value=v)
        c.style = "Input"
        c.number_format = _value_format(v)
        ws.cell(row=r, column=5, value=unit)
        ws.cell(row=r, column=6, value=rng)
        ws.cell(row=r, column=7, value=src)
        used = ws.cell(row=r, column=_USED_COL, value=v)
        used.style = "trackcalc solver value"
        used.number_format = _value_format(v)
        w.name(INPUT_NAMES[key], ws, r, _VALUE_COL)
        ref = f"{_col(_VALUE_COL)}{r}"
        if p is not None:
            spec = _validation(p, ref)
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
    vcol, ucol = _col(_VALUE_COL), _col(_USED_COL)
    w.formula(ws, 4, 2,
              f'=IF(SUMPRODUCT((({vcol}{first}:{vcol}{last})<>({ucol}{first}:{ucol}{last}))*1)'
              f'=0,"{_STATUS_OK}","{_STATUS_STALE}")', _status_check())
    _status_style(ws, status)
    w.name("tc_status", ws, 4, 2)
    _write_acting_inputs(w, ws, case, hrow)
    key_width = 1.2 * max(len(row[0]) for row in rows) + 2  # Consolas is wider than a digit
    for col, width in zip("ABCDEFGH", (key_width, 8, 50, 26, 11, 20, 36, 26), strict=True):
        ws.column_dimensions[col].width = width
    _fit_row_heights(ws, range(first, last + 1), "CDFGH")
    ws.freeze_panes = ws.cell(row=hrow + 1, column=1)
    _page_setup(ws, f"A1:H{last}", title_rows=f"{hrow}:{hrow}")


#: The sheet of a case's uncertain inputs (standard deviations, correlations).
UNCERTAINTY_SHEET = "Uncertainty"


def _write_uncertainty(w: _Writer, ws, case: Case):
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
    for j, h in enumerate(("key", "sd", "unit"), start=1):
        w.header(ws, row, j, h)
    units = {f"{p.table}.{p.key}": p.si_unit for p in PARAMETERS}
    for name, sd in zip(unc.names, unc.sd, strict=True):
        row += 1
        ws.cell(row=row, column=1, value=name)
        c = ws.cell(row=row, column=2, value=float(sd))
        c.style = "Input"
        c.number_format = _value_format(float(sd))
        ws.cell(row=row, column=3, value=units.get(name, ""))
    row += 2
    for j, h in enumerate(("pair", "correlation"), start=1):
        w.header(ws, row, j, h)
    for pair, rho in unc.pairs().items():
        row += 1
        ws.cell(row=row, column=1, value=pair)
        c = ws.cell(row=row, column=2, value=float(rho))
        c.style = "Input"
        c.number_format = "0.000000"
    for col, width in zip("ABC", (34, 16, 14), strict=True):
        ws.column_dimensions[col].width = width
    _page_setup(ws, f"A1:C{row}", landscape=False)


#: Formula of Wong's internal resistance per track (docs/model.md, D32): the
#: vehicle's mass in tonnes times (222 + 3 V[km/h]) N, over the tracks; 0 with the
#: chapter's fraction, which the sheets apply to F_t themselves.
_WONG_FORMULA = ('IF(in_internal_resistance_rule="wong",(((in_weight/9.80665)/1000)*'
                 '(222+(3*(in_speed*3.6))))/in_tracks,0)')

#: The internal resistance per track R_i of a tractive effort cell ``{F}``.
_INTERNAL_FORMULA = ('IF(in_internal_resistance_rule="wong",internal_resistance_wong,'
                     'in_internal_loss*{F})')


def _write_acting_inputs(w: _Writer, ws, case: Case, hrow: int):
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
        ("shear_cohesion", "cohesion of the shear law in use", 'IF(in_shear="soil",in_c,in_c_a)',
         Check(law.cohesion), "Pa", '[track] shear: "rubber" c_a (eq. 4.1), "soil" c (eq. 2.11)'),
        ("shear_angle", "friction angle of the shear law in use",
         'IF(in_shear="soil",in_phi,in_delta)', Check(law.angle), "deg",
         '[track] shear: "rubber" delta (eq. 4.1), "soil" phi (eq. 2.11)'),
        ("internal_resistance_wong", "Wong's internal resistance per track", _WONG_FORMULA,
         Check(wong, atol=1e-12), "N",
         '[track] internal_resistance_rule = "wong": W[t] (222 + 3 V[km/h]) / n_t; else 0'),
    ]
    for k, (name, label, text, chk, unit, how) in enumerate(rows, start=hrow + 1):
        ws.cell(row=k, column=col, value=label).alignment = Alignment(wrap_text=True,
                                                                       vertical="top")
        w.formula(ws, k, col + 1, text, chk, fmt=_number_format(unit))
        w.name(name, ws, k, col + 1)
        ws.cell(row=k, column=col + 2, value=unit)
        ws.cell(row=k, column=col + 3, value=how).alignment = Alignment(wrap_text=True,
                                                                         vertical="top")
    for j, width in zip(range(col, col + 4), (30, 14, 7, 44), strict=True):
        ws.column_dimensions[_col(j)].width = width


# ---------------------------------------------------------------------------
# Uniform: the closed form as live formulas
# ---------------------------------------------------------------------------

_SHEAR_FACTOR = ("IF({x}<0.05,{x}*(1/2-{x}*(1/6-{x}*(1/24-{x}*(1/120-{x}*(1/720-{x}*"
                 "(1/5040-{x}/40320)))))),1-((1-EXP(-{x}))/{x}))")


def _flim_note(case: Case) -> str:
    if case.shear_law.law == "soil":
        return "eq. 2.11 over the contact: b L c + W_t tan(phi) ([track] shear = soil)"
    return "eq. 4.1 over the contact: b L c_a + W_t tan(delta)"


def _ri_header(case: Case) -> str:
    if case.track.internal_resistance_rule == "wong":
        return "internal resistance per track R_i = Wong's R_in / n_t [N]"
    return "internal resistance per track R_i = f_i F_t [N]"


def _write_uniform(w: _Writer, ws, case: Case, df):

    s, tr, v = case.soil, case.track, case.vehicle
    nt, W, Wt = v.tracks, v.weight, case.track_load
    w.title(ws, "Uniform pressure model — closed form, every result a live formula "
            "(eqs. 2.1, 4.1–4.3, 4.9, 4.30, 4.32–4.35)",
            "Change an input (sheet Inputs) or a slip (column A): every cell and chart "
            "recalculates. Per track first, then the vehicle (× n_t tracks).")
    k = float(bekker_modulus(s.k_c, s.k_phi, tr.width))
    p = float(uniform_pressure(Wt, tr.width, tr.contact_length))
    z = float(bekker_sinkage(p, s.k_c, s.k_phi, s.n, tr.width))
    Re = float(track_compaction_resistance(Wt, tr.width, tr.contact_length, s.k_c, s.k_phi, s.n))
    # eq. 4.1 over the contact area b L under the uniform pressure
    Flim = tr.width * tr.contact_length * float(case.shear_law.strength(p))
    Fmax = float(friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle))
    derived = [
        ("load on one track", "W_t", "uf_Wt", "in_weight/in_tracks", Wt, "N",
         "D1: W_t = W / n_t"),
        ("ground pressure", "p", "uf_p", "uf_Wt/(in_width*in_contact_length)", p, "Pa",
         "eq. 4.3: p = W_t/(b L)"),
        ("Bekker modulus", "k", "uf_k", "(in_k_c/in_width)+in_k_phi", k, "N/m^(n+2)",
         "eq. 2.1: k = k_c/b + k_phi"),
        ("sinkage", "z", "uf_z", "(uf_p/uf_k)^(1/in_n)", z, "m",
         "eq. 2.1 inverted: z = (p/k)^(1/n)"),
        ("compaction resistance per track", "R_e", "uf_Re",
         "(in_width*uf_k*(uf_z^(in_n+1)))/(in_n+1)", Re, "N",
         "eq. 4.30: R_e = b k z^(n+1)/(n+1)"),
        ("friction limit of the thrust", "F_lim", "uf_Flim",
         "(in_width*in_contact_length*shear_cohesion)+(uf_Wt*TAN(RADIANS(shear_angle)))",
         Flim, "N", _flim_note(case)),
        ("friction-drive limit per track", "F_max", "uf_Fmax",
         "in_pretension*(EXP(in_drive_friction*RADIANS(in_wrap_angle))-1)", Fmax, "N",
         "eq. 4.32 corrected (D3): T_0 (exp(mu theta_w) - 1)"),
    ]
    for j, h in enumerate(("quantity", "symbol", "value", "unit", "equation"), start=1):
        w.header(ws, 4, j, h)
    r = 5
    for label, sym, name, text, val, unit, eq in derived:
        ws.cell(row=r, column=1, value=label)
        ws.cell(row=r, column=2, value=sym)
        w.formula(ws, r, 3, text, Check(val, atol=1e-15 * max(abs(val), 1.0)),
                  fmt=_number_format(unit))
        ws.cell(row=r, column=4, value=unit)
        ws.cell(row=r, column=5, value=eq)
        w.name(name, ws, r, 3)
        r += 1
    r += 1
    ws.cell(row=r, column=1, value="Per slip. Slips (column A) are values you may edit.").font \
        = _bold()
    r += 1
    cols = [
        ("slip i [-]", None, "0.000"),
        ("i L / K [-]", "({A}*in_contact_length)/in_K", "0.000000"),
        ("mean shear factor 1 - K/(iL) (1 - exp(-iL/K)) [-]", _SHEAR_FACTOR.format(x="{B}"),
         "0.000000000"),
        ("soil thrust per track F_s [N]", "uf_Flim*{C}", "#,##0.000"),
        ("tractive effort per track F_t = MIN(F_s, F_max) [N]", "MIN({D},uf_Fmax)",
         "#,##0.000"),
        ("compaction resistance per track R_e [N]", "uf_Re", "#,##0.000"),
        (_ri_header(case), _INTERNAL_FORMULA.format(F="{E}"), "#,##0.000"),
        ("drawbar pull per track F = F_t - R_e - R_i [N]", "{E}-{F}-{G}", "#,##0.000"),
        ("tractive effort F_t [N]", "in_tracks*{E}", "#,##0.000"),
        ("external resistance R_e [N]", "in_tracks*{F}", "#,##0.000"),
        ("internal resistance R_i [N]", "in_tracks*{G}", "#,##0.000"),
        ("motion resistance R_r = R_e + R_i [N]", "{J}+{K}", "#,##0.000"),
        ("drawbar pull F_h [N]", "in_tracks*{H}", "#,##0.000"),
        ("traction coefficient C_ct = F_t/W [-]", "{I}/in_weight", "0.000000"),
        ("net traction ratio F_h/W [-]", "{M}/in_weight", "0.000000"),
        ("tractive efficiency (F_h/F_t)(1 - i) [-]", "IF(AND({M}>0,{I}>0),({M}/{I})*(1-{A}),0)",
         "0.000000"),
        ("drive limited", 'IF({D}>uf_Fmax,"yes","no")', None),
    ]
    hrow = r
    for j, (h, _, _) in enumerate(cols, start=1):
        w.header(ws, hrow, j, h)
    i = df["slip"].to_numpy(dtype=float)
    Fs = df["soil_thrust_N"].to_numpy(dtype=float) / nt
    Ft = df["tractive_effort_N"].to_numpy(dtype=float)
    expected = {
        "B": i * tr.contact_length / s.K,
        "C": Fs / Flim,
        "D": Fs,
        "E": Ft / nt,
        "F": df["external_resistance_N"].to_numpy(dtype=float) / nt,
        "G": df["internal_resistance_N"].to_numpy(dtype=float) / nt,
        "H": df["drawbar_pull_N"].to_numpy(dtype=float) / nt,
        "I": Ft,
        "J": df["external_resistance_N"].to_numpy(dtype=float),
        "K": df["internal_resistance_N"].to_numpy(dtype=float),
        "L": df["motion_resistance_N"].to_numpy(dtype=float),
        "M": df["drawbar_pull_N"].to_numpy(dtype=float),
        "N": df["traction_coefficient"].to_numpy(dtype=float),
        "O": df["net_traction_ratio"].to_numpy(dtype=float),
        "P": df["tractive_efficiency"].to_numpy(dtype=float),
        "Q": np.where(df["drive_limited"].to_numpy(dtype=bool), "yes", "no"),
    }
    scale = {c: (W if c in "IJKLM" else Wt if c in "DEFGH" else 1.0) for c in expected}
    first = hrow + 1
    for n, ii in enumerate(i):
        row = first + n
        w.value(ws, row, 1, float(ii), fmt="0.000", style="Input")
        letters = {L: f"{L}{row}" for L in "ABCDEFGHIJKLMNOPQ"}
        for j, (_, text, fmt) in enumerate(cols[1:], start=2):
            L = _col(j)
            ex = expected[L][n]
            ex = str(ex) if L == "Q" else float(ex)
            chk = Check(ex) if L == "Q" else Check(ex, atol=1e-13 * scale[L])
            w.formula(ws, row, j, text.format(**letters), chk, fmt=fmt)
    ws.freeze_panes = ws.cell(row=first, column=2)
    ws.column_dimensions["A"].width = 32
    for j in range(2, len(cols) + 1):
        ws.column_dimensions[_col(j)].width = 13
    ws.row_dimensions[hrow].height = _LINE_HEIGHT * max(
        _wrapped_lines(h, 13, bold=True) for h, _, _ in cols[1:]) + 2
    last = first + len(i) - 1
    _page_setup(ws, f"A1:{_col(len(cols))}{last}", title_rows=f"{hrow}:{hrow}")
    return {"first": first, "last": first + len(i) - 1,
            "cols": {"slip": "A", "tractive_effort_N": "I", "external_resistance_N": "J",
                     "internal_resistance_N": "K", "motion_resistance_N": "L",
                     "drawbar_pull_N": "M", "traction_coefficient": "N",
                     "net_traction_ratio": "O", "tractive_efficiency": "P",
                     "drive_limited": "Q"}}


def _bold():
    from openpyxl.styles import Font

    return Font(bold=True)


# ---------------------------------------------------------------------------
# Node-by-node sheets
# ---------------------------------------------------------------------------

def _uniform_rule(N):
    """A reference rule on [0, 1] with equal steps: nodes k/N, trapezoid weights."""
    t = np.linspace(0.0, 1.0, N + 1)
    wt = np.full(N + 1, 1.0 / N)
    wt[0] = wt[-1] = 0.5 / N
    return t, wt, wt, wt


def _trapezoid_weights(l_chunks):
    """Trapezoid weights of each chunk of arc lengths, concatenated."""
    out = []
    for lc in l_chunks:
        d = np.diff(lc)
        wgt = np.zeros(lc.size)
        wgt[:-1] += 0.5 * d
        wgt[1:] += 0.5 * d
        out.append(wgt)
    return np.concatenate(out)


@dataclass
class _Nodes:
    """Node table of one sheet: chunks of nodes along the contact."""

    seg: list  # segment label per node
    chunk: np.ndarray  # chunk index per node
    l: np.ndarray  # noqa: E741 - arc length from first contact [m]
    xc: np.ndarray  # horizontal distance from first contact [m]
    xpos: np.ndarray  # horizontal position in the model's frame [m]
    z: np.ndarray
    theta: np.ndarray
    p: np.ndarray
    t: np.ndarray | None = None  # fraction of the loaded length (flat contact)

    def weights(self):
        return _trapezoid_weights([self.l[self.chunk == c] for c in np.unique(self.chunk)])

    def halved(self):
        """Index of every second node of each chunk (chunks of even interval count)."""
        idx = []
        for c in np.unique(self.chunk):
            k = np.flatnonzero(self.chunk == c)
            idx.append(k[::2])
        return np.concatenate(idx)


def _node_forces(case: Case, nodes: _Nodes, slip):
    """Per-node trackcalc values: j, tau and the force components per unit length."""

    s, b = case.soil, case.track.width
    j = shear_displacement(nodes.l, nodes.xc, slip)
    tau = shear_stress_development(case.shear_law.strength(nodes.p), j, s.K)
    c, sn = np.cos(nodes.theta), np.sin(nodes.theta)
    return {"j": j, "tau": tau, "fs": b * tau * c, "fv": b * (nodes.p * c + tau * sn),
            "fr": b * nodes.p * sn}


def _integrals(nodes: _Nodes, comp, idx=None):
    """Trapezoid sums of thrust, vertical force, pressure resistance and moment."""
    if idx is None:
        wgt = nodes.weights()
        sel = slice(None)
    else:
        sel = idx
        chunk, ll = nodes.chunk[idx], nodes.l[idx]
        wgt = _trapezoid_weights([ll[chunk == c] for c in np.unique(chunk)])
    fs, fv, fr, xc = comp["fs"][sel], comp["fv"][sel], comp["fr"][sel], nodes.xc[sel]
    return np.array([np.sum(wgt * fs), np.sum(wgt * fv), np.sum(wgt * fr),
                     np.sum(wgt * fv * xc)])


def _sweep_row(case, model, slip, sinkage):

    return sweep(case, model, [slip], sinkage=sinkage).iloc[0]


def _fixed_point(row, nt):
    """The solver's drawbar pull per track F (the weight-transfer unknown) [N]."""
    res = row.get("weight_transfer_residual_N", 0.0)
    res = 0.0 if not np.isfinite(res) else res
    return float((row["drawbar_pull_N"] - res) / nt)


def _trapezoidal_nodes(case, slip, sinkage):

    row = _sweep_row(case, "trapezoidal", slip, sinkage)
    tr = case.track
    xcp = float(row["centre_of_pressure_m"])
    lc = linear_contact(case.track_load, tr.width, tr.contact_length, xcp)
    start, Lc, p1, p2 = (float(v) for v in lc)
    N = NODE_INTERVALS["trapezoidal"]
    t = np.linspace(0.0, 1.0, N + 1)
    ll = Lc * t
    p = trapezoid_pressure(t, p1, p2, 1.0)  # in the loaded part's coordinate t = x/L_c

    z = bekker_sinkage(p, case.soil.k_c, case.soil.k_phi, case.soil.n, tr.width)
    nodes = _Nodes(seg=["loaded part"] * t.size, chunk=np.zeros(t.size, dtype=int), l=ll,
                   xc=ll, xpos=start + ll, z=z, theta=np.zeros(t.size), p=p, t=t)
    return row, nodes, dict(xcp=xcp, start=start, Lc=Lc, p1=p1, p2=p2)


def _wheeled_nodes(case, model, slip, sinkage):

    row = _sweep_row(case, model, slip, sinkage)
    s, tr = case.soil, case.track
    zf = np.array([float(row["front_sinkage_m"])])
    zr = np.array([float(row["rear_sinkage_m"])])
    N = NODE_INTERVALS[model]
    rule = _uniform_rule(N)
    if model == "rigid":
        L = tr.contact_length
        beta = np.radians(tilt_angle(zf, zr, L))
        prof = rigid_profile(zf, beta, L, rule)
        labels = ["rigid plate"]
    else:
        prof = flexible_profile(zf, zr, tr.wheel_radius, tr.wheel_spacing, rule, tr.exit_rule,
                                tr.exit_ratio, tr.okello_C)
        labels = ["ABC front wheel", "CDEF span", "CDEF span, behind the lifted part",
                  "FGH rear wheel"]
    ll, xx, zz, th = prof.l[0], prof.x[0], prof.z[0], np.asarray(prof.theta[0], dtype=float)
    n_chunks = ll.size // (N + 1)
    # the builders map the rule onto each contact interval in turn: N + 1 nodes each
    if ll.size != n_chunks * (N + 1) or n_chunks > len(labels) or not all(
            np.all(np.diff(ll[c * (N + 1):(c + 1) * (N + 1)]) >= 0) for c in range(n_chunks)):
        raise RuntimeError(f"{model} profile: {ll.size} nodes are not intervals of {N + 1} "
                           "equally spaced nodes; the node sheet needs updating")
    keep, seg, chunk = [], [], []
    for c in range(n_chunks):
        sl = slice(c * (N + 1), (c + 1) * (N + 1))
        if ll[sl][-1] - ll[sl][0] <= 1e-12 * max(tr.contact_length, tr.wheel_spacing):
            continue  # an empty interval (the span does not lift, the rear wheel is out)
        k = np.arange(c * (N + 1), (c + 1) * (N + 1))
        keep.append(k)
        seg += [labels[c]] * k.size
        chunk += [len(keep) - 1] * k.size
    keep = np.concatenate(keep)
    if model == "flexible" and not bool(row["partial_contact"]):
        seg = [x.replace(", behind the lifted part", "") for x in seg]
    x0 = float(prof.x_origin[0])
    nodes = _Nodes(seg=seg, chunk=np.array(chunk), l=ll[keep], xc=xx[keep],
                   xpos=x0 + xx[keep], z=zz[keep], theta=th[keep],
                   p=bekker_pressure(zz[keep], s.k_c, s.k_phi, s.n, tr.width))
    return row, nodes, dict(x_origin=x0, prof=prof)


def _write_kv_block(w: _Writer, ws, row, title, items, with_tc=False):
    """A labelled block of quantities; returns the next free row.

    ``items``: dicts with label, symbol, unit, note and either ``value`` (a
    solver value) or ``formula`` with ``check``; optional ``name``,
    ``tc`` (trackcalc's value, shown beside the formula), ``estimate``.
    """
    ws.cell(row=row, column=1, value=title).font = _bold()
    row += 1
    heads = ["quantity", "symbol", "value", "unit", "equation / note"]
    if with_tc:
        heads = ["quantity", "symbol", "this sheet", "unit", "equation / note",
                 "trackcalc (quadrature)", "sheet - trackcalc", "trapezoid error estimate"]
    for j, h in enumerate(heads, start=1):
        w.header(ws, row, j, h)
    row += 1
    for it in items:
        ws.cell(row=row, column=1, value=it["label"])
        ws.cell(row=row, column=2, value=it.get("symbol", ""))
        fmt = it.get("fmt") or _number_format(it.get("unit", ""))
        if "formula" in it:
            w.formula(ws, row, 3, it["formula"], it["check"], fmt=fmt, bold=it.get("bold", False))
        else:
            w.value(ws, row, 3, it["value"], fmt=fmt, style="trackcalc solver value")
        ws.cell(row=row, column=4, value=it.get("unit", ""))
        ws.cell(row=row, column=5, value=it.get("note", ""))
        if it.get("name"):
            w.name(it["name"], ws, row, 3)
        if with_tc and it.get("tc") is not None:
            tc = it["tc"]
            w.value(ws, row, 6, tc, fmt=fmt, style="trackcalc solver value")
            chk = it["check"]
            exact = chk.exact if chk.exact is not None else chk.expected
            w.formula(ws, row, 7, f"=C{row}-F{row}",
                      Check(0.0, rtol=0.0, atol=chk.atol + chk.rtol * abs(tc),
                            exact=float(exact) - tc, scale=max(chk.scale, abs(tc))), fmt=fmt)
            if it.get("estimate") is not None:
                w.value(ws, row, 8, it["estimate"], fmt=fmt, style="trackcalc solver value")
        row += 1
    return row + 1


_NODE_COLS = ("node", "segment", "x position [m]", "arc length from first contact l [m]",
              "horizontal distance from first contact x [m]", "sinkage z [m]",
              "slope theta [rad]", "pressure p [Pa]", "shear displacement j [m]",
              "shear stress tau [Pa]", "trapezoid weight w [m]",
              "thrust per unit length b tau cos(theta) [N/m]",
              "vertical force per unit length b (p cos(theta) + tau sin(theta)) [N/m]",
              "resistance per unit length b p sin(theta) [N/m]")


def _write_node_table(w: _Writer, ws, row, case, nodes: _Nodes, comp, pre, slip_name, trapezoid):
    """The node table; returns the (first, last) data rows."""
    from openpyxl.styles import Alignment

    for j, h in enumerate(_NODE_COLS, start=1):
        w.header(ws, row, j, h)
    if trapezoid:
        ws.cell(row=row, column=15, value="fraction of the loaded length t [-]").style = \
            "trackcalc header"
    first = row + 1
    n = nodes.l.size
    last = first + n - 1
    wgt = nodes.weights()
    colscale = {k: max(float(np.max(np.abs(v))), 1e-300) for k, v in
                {"p": nodes.p, "j": comp["j"], "tau": comp["tau"], "w": wgt, "fs": comp["fs"],
                 "fv": comp["fv"], "fr": comp["fr"], "l": nodes.l, "x": nodes.xpos,
                 "z": nodes.z}.items()}

    def chk(key, val):
        return Check(float(val), atol=1e-12 * colscale[key])

    chunk = nodes.chunk
    solver = "trackcalc solver value"
    for k in range(n):
        r = first + k
        w.value(ws, r, 1, k + 1).alignment = Alignment(horizontal="center")
        ws.cell(row=r, column=2, value=nodes.seg[k])
        if trapezoid:
            w.value(ws, r, 15, float(nodes.t[k]), fmt="0.0000", style=solver)
            w.formula(ws, r, 4, f"={pre}_Lc*O{r}", chk("l", nodes.l[k]), fmt="0.000000")
            w.formula(ws, r, 3, f"={pre}_start+D{r}", chk("x", nodes.xpos[k]), fmt="0.000000")
            w.formula(ws, r, 5, f"=D{r}", chk("l", nodes.xc[k]), fmt="0.000000")
            w.formula(ws, r, 8, f"={pre}_p1+(({pre}_p2-{pre}_p1)*O{r})", chk("p", nodes.p[k]),
                      fmt="#,##0.000")
            w.formula(ws, r, 6, f"=(H{r}/{pre}_k)^(1/in_n)", chk("z", nodes.z[k]),
                      fmt="0.000000")
            w.value(ws, r, 7, 0.0, fmt="0.000000", style=solver)
        else:
            w.value(ws, r, 3, float(nodes.xpos[k]), fmt="0.000000", style=solver)
            w.value(ws, r, 4, float(nodes.l[k]), fmt="0.000000", style=solver)
            w.value(ws, r, 5, float(nodes.xc[k]), fmt="0.000000", style=solver)
            w.value(ws, r, 6, float(nodes.z[k]), fmt="0.000000", style=solver)
            w.value(ws, r, 7, float(nodes.theta[k]), fmt="0.000000", style=solver)
            w.formula(ws, r, 8, f"=IF(F{r}>0,{pre}_k*(F{r}^in_n),0)", chk("p", nodes.p[k]),
                      fmt="#,##0.000")
        w.formula(ws, r, 9, f"=MAX(0,(D{r}-E{r})+({slip_name}*E{r}))", chk("j", comp["j"][k]),
                  fmt="0.000000")
        w.formula(ws, r, 10, f"=(shear_cohesion+(H{r}*{pre}_tand))*(1-EXP(-(I{r}/in_K)))",
                  chk("tau", comp["tau"][k]), fmt="#,##0.000")
        head = k == 0 or chunk[k - 1] != chunk[k]
        tail = k == n - 1 or chunk[k + 1] != chunk[k]
        if head:
            wf = f"=(D{r + 1}-D{r})/2"
        elif tail:
            wf = f"=(D{r}-D{r - 1})/2"
        else:
            wf = f"=(D{r + 1}-D{r - 1})/2"
        w.formula(ws, r, 11, wf, chk("w", wgt[k]), fmt="0.0000000")
        w.formula(ws, r, 12, f"=in_width*J{r}*COS(G{r})", chk("fs", comp["fs"][k]),
                  fmt="#,##0.000")
        w.formula(ws, r, 13, f"=in_width*((H{r}*COS(G{r}))+(J{r}*SIN(G{r})))",
                  chk("fv", comp["fv"][k]), fmt="#,##0.000")
        w.formula(ws, r, 14, f"=in_width*H{r}*SIN(G{r})", chk("fr", comp["fr"][k]),
                  fmt="#,##0.000")
    widths = (7, 22, 12, 14, 14, 12, 12, 14, 14, 14, 13, 16, 18, 16, 14)
    for j, wd in enumerate(widths, start=1):
        ws.column_dimensions[_col(j)].width = wd
    return first, last


def _node_table_header_height(ws, row):
    """The node table's header row high enough for its wrapped (bold) headers."""
    n = max(_wrapped_lines(c.value, ws.column_dimensions[c.column_letter].width, bold=True)
            for c in ws[row] if isinstance(c.value, str))
    ws.row_dimensions[row].height = _LINE_HEIGHT * n + 2


@dataclass
class _SheetSums:
    """A node sheet's trapezoid sums beside trackcalc's values, and their tolerances.

    Forces per track [N]; ``_sh`` the sheet's sums, ``_tc`` trackcalc's
    (quadrature) values; ``est`` the estimates ``|T(h) - T(2h)|`` of F_s, V,
    R_p and M; ``x0`` the first contact in the model's frame [m].
    """

    Wt: float
    lever_len: float
    x0: float
    est: np.ndarray
    tol: float
    tol_m: float
    Fs_sh: float
    V_sh: float
    Rp_sh: float
    M_sh: float
    Fs_tc: float
    V_tc: float
    xbar_tc: float
    Re_tc: float
    Ft_tc: float
    Ri_tc: float
    Fh_tc: float
    F_fix: float

    @property
    def xbar_sh(self):
        return self.x0 + self.M_sh / self.V_sh

    @property
    def xbar_tol(self):
        return (self.tol_m + abs(self.M_sh / self.V_sh) * self.tol) / abs(self.V_sh)


def _sheet_sums(case, model, nodes, comp, row, x0):
    """Trapezoid sums over the nodes and over every second node, and trackcalc's values."""
    nt, Wt = case.vehicle.tracks, case.track_load
    tr = case.track
    T = _integrals(nodes, comp)
    T2 = _integrals(nodes, comp, nodes.halved())
    est = np.abs(T - T2)
    # The trapezoid rule of order p >= 1 on halved steps: E(h) ~ (T(h) - T(2h))/(2^p - 1),
    # so |T(h) - T(2h)| bounds the error; twice it is the stated tolerance.
    tol = 2.0 * float(np.max(est[:3])) + 1e-9 * Wt
    lever_len = tr.contact_length if model != "flexible" else tr.wheel_spacing
    tol_m = 2.0 * float(est[3]) + 1e-9 * Wt * lever_len
    Fs_sh, V_sh, Rp_sh, M_sh = (float(v) for v in T)
    return _SheetSums(
        Wt=Wt, lever_len=lever_len, x0=x0, est=est, tol=tol, tol_m=tol_m,
        Fs_sh=Fs_sh, V_sh=V_sh, Rp_sh=Rp_sh, M_sh=M_sh,
        Fs_tc=float(row["soil_thrust_N"]) / nt, V_tc=float(row["vertical_force_N"]) / nt,
        xbar_tc=float(row["centre_of_pressure_m"]),
        Re_tc=float(row["external_resistance_N"]) / nt,
        Ft_tc=float(row["tractive_effort_N"]) / nt,
        Ri_tc=float(row["internal_resistance_N"]) / nt,
        Fh_tc=float(row["drawbar_pull_N"]) / nt, F_fix=_fixed_point(row, nt))


def _force_items(q: _SheetSums, pre):
    """Soil thrust and vertical force: trapezoid sums of the node table."""
    Wt, tol, est = q.Wt, q.tol, q.est
    return [
        dict(label="soil thrust", symbol="F_s", unit="N", name=f"{pre}_Fs",
             formula=f"=SUMPRODUCT({pre}_nodes_w,{pre}_nodes_fs)", tc=q.Fs_tc,
             estimate=float(est[0]),
             check=Check(q.Fs_tc, rtol=0, atol=tol, exact=q.Fs_sh, scale=Wt),
             note="eq. 4.9 / 4.23: sum of w × b tau cos(theta)"),
        dict(label="vertical force", symbol="V", unit="N", name=f"{pre}_V",
             formula=f"=SUMPRODUCT({pre}_nodes_w,{pre}_nodes_fv)", tc=q.V_tc,
             estimate=float(est[1]),
             check=Check(q.V_tc, rtol=0, atol=tol, exact=q.V_sh, scale=Wt),
             note="eq. 4.10 / 4.22: sum of w × b (p cos + tau sin); carries W_t"),
    ]


def _resistance_items(q: _SheetSums, model, pre, Rc):
    """The external resistance R_e and, on a tilted or curved contact, its parts.

    ``Rc`` is ``(formula, value)`` of a closed-form compaction part, or None.
    Returns the items and the sheet's R_e [N].
    """
    Wt, tol, est = q.Wt, q.tol, q.est
    items = []
    if model == "trapezoidal":
        Re_sh, Re_formula = q.Re_tc, f"={pre}_Rc"
        Re_chk = Check(q.Re_tc, atol=1e-12 * Wt)
        Re_note = "eq. 4.30 at the peak sinkage (D5), closed form"
    else:
        items.append(dict(label="pressure resistance", symbol="R_p", unit="N",
                          name=f"{pre}_Rp", formula=f"=SUMPRODUCT({pre}_nodes_w,{pre}_nodes_fr)",
                          tc=q.Re_tc - (Rc[1] if Rc else 0.0), estimate=float(est[2]),
                          check=Check(q.Re_tc - (Rc[1] if Rc else 0.0), rtol=0, atol=tol,
                                      exact=q.Rp_sh, scale=Wt),
                          note="eq. 4.12 / 4.31: sum of w × b p sin(theta)"))
        items.append(dict(label="first moment of V about the first contact", symbol="M",
                          unit="N m", name=f"{pre}_M",
                          formula=f"=SUMPRODUCT({pre}_nodes_w,{pre}_nodes_fv,{pre}_nodes_x)",
                          tc=(q.xbar_tc - q.x0) * q.V_tc, estimate=float(est[3]),
                          check=Check((q.xbar_tc - q.x0) * q.V_tc, rtol=0, atol=q.tol_m,
                                      exact=q.M_sh, scale=Wt * q.lever_len),
                          note="sum of w × x × b (p cos + tau sin)"))
        items.append(dict(label="centre of the vertical force", symbol="x_V", unit="m",
                          name=f"{pre}_xV", formula=f"={pre}_x0+({pre}_M/{pre}_V)", tc=q.xbar_tc,
                          check=Check(q.xbar_tc, rtol=0, atol=q.xbar_tol, exact=q.xbar_sh,
                                      scale=q.lever_len),
                          note="x_origin + M/V (the model's frame)"))
        if Rc:
            items.append(dict(label="compaction down to the front sinkage", symbol="R_c",
                              unit="N", name=f"{pre}_Rc", formula=Rc[0],
                              check=Check(Rc[1], atol=1e-12 * Wt),
                              note="b k max(z_f, 0)^(n+1)/(n+1) (section 3.12 of model.md)"))
            Re_sh = q.Rp_sh + Rc[1]
            Re_formula = f"={pre}_Rp+{pre}_Rc"
            Re_note = "R_p + R_c = b k z_rear^(n+1)/(n+1)"
        else:
            Re_sh = q.Rp_sh
            Re_formula = f"={pre}_Rp"
            Re_note = "eq. 4.31: the pressure resistance"
        Re_chk = Check(q.Re_tc, rtol=0, atol=tol, exact=Re_sh, scale=Wt)
    items.append(dict(label="external resistance per track", symbol="R_e", unit="N",
                      name=f"{pre}_Re", formula=Re_formula, tc=q.Re_tc, check=Re_chk,
                      note=Re_note))
    return items, Re_sh


def _performance_items(case, q: _SheetSums, model, pre, row, Re_sh):
    """Drive limit, losses, drawbar pull, the vehicle's figures and the two residuals."""
    nt, W, Wt = case.vehicle.tracks, case.vehicle.weight, case.track_load
    tr = case.track
    tol, Ft_tc, Ri_tc, Fh_tc, Re_tc = q.tol, q.Ft_tc, q.Ri_tc, q.Fh_tc, q.Re_tc
    Fmax = float(friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle))
    Ft_sh = min(q.Fs_sh, Fmax)
    Ri_sh = float(track_internal_resistance(case, Ft_sh))
    Fh_sh = Ft_sh - Re_sh - Ri_sh  # as the cell computes it, (F_t - R_e) - R_i
    eta_sh = float(tractive_efficiency(Fh_sh, Ft_sh, float(row["slip"])))
    eta_tol = 3.0 * tol / max(abs(Ft_tc), 1e-300) + 1e-12
    return [
        dict(label="tractive effort per track", symbol="F_t", unit="N", name=f"{pre}_Ft",
             formula=f"=MIN({pre}_Fs,{pre}_Fmax)", tc=Ft_tc,
             check=Check(Ft_tc, rtol=0, atol=tol, exact=Ft_sh, scale=Wt),
             note="D8: MIN(F_s, F_max), eq. 4.32"),
        dict(label="internal resistance per track", symbol="R_i", unit="N", name=f"{pre}_Ri",
             formula="=" + _INTERNAL_FORMULA.format(F=f"{pre}_Ft"), tc=Ri_tc,
             check=Check(Ri_tc, rtol=0, atol=tol, exact=Ri_sh, scale=Wt),
             note=("D32: Wong's R_in / n_t (internal_resistance_wong)"
                   if tr.internal_resistance_rule == "wong" else "section 4.6: f_i F_t")),
        dict(label="drawbar pull per track", symbol="F", unit="N", name=f"{pre}_Fh",
             formula=f"={pre}_Ft-{pre}_Re-{pre}_Ri", tc=Fh_tc, bold=True,
             check=Check(Fh_tc, rtol=0, atol=2 * tol, exact=Fh_sh, scale=Wt),
             note="eqs. 4.29, 4.33: F_t - R_e - R_i"),
        dict(label="tractive effort (vehicle)", symbol="F_t", unit="N",
             formula=f"=in_tracks*{pre}_Ft", tc=nt * Ft_tc,
             check=Check(nt * Ft_tc, rtol=0, atol=nt * tol, exact=nt * Ft_sh, scale=W),
             note="× n_t (D1)"),
        dict(label="motion resistance (vehicle)", symbol="R_r", unit="N",
             formula=f"=in_tracks*({pre}_Re+{pre}_Ri)", tc=nt * (Re_tc + Ri_tc),
             check=Check(nt * (Re_tc + Ri_tc), rtol=0, atol=2 * nt * tol,
                         exact=nt * (Re_sh + Ri_sh), scale=W), note="eq. 4.29: R_e + R_i"),
        dict(label="drawbar pull (vehicle)", symbol="F_h", unit="N", bold=True,
             formula=f"=in_tracks*{pre}_Fh", tc=nt * Fh_tc,
             check=Check(nt * Fh_tc, rtol=0, atol=2 * nt * tol, exact=nt * Fh_sh, scale=W),
             note="eq. 4.33"),
        dict(label="traction coefficient", symbol="C_ct", unit="-",
             formula=f"=(in_tracks*{pre}_Ft)/in_weight", tc=float(row["traction_coefficient"]),
             check=Check(float(row["traction_coefficient"]), rtol=0, atol=tol / Wt,
                         exact=nt * Ft_sh / W, scale=1.0), note="eq. 4.34: F_t/W"),
        dict(label="net traction ratio", symbol="F_h/W", unit="-",
             formula=f"=(in_tracks*{pre}_Fh)/in_weight", tc=float(row["net_traction_ratio"]),
             check=Check(float(row["net_traction_ratio"]), rtol=0, atol=2 * tol / Wt,
                         exact=nt * Fh_sh / W, scale=1.0), note="F_h/W"),
        dict(label="tractive efficiency", symbol="eta", unit="-", bold=True,
             formula=f"=IF(AND({pre}_Fh>0,{pre}_Ft>0),({pre}_Fh/{pre}_Ft)*(1-{pre}_slip),0)",
             tc=float(row["tractive_efficiency"]),
             check=Check(float(row["tractive_efficiency"]), rtol=0, atol=eta_tol, exact=eta_sh,
                         scale=1.0),
             note="eq. 4.35 (D13): (F_h/F_t)(1 - i), 0 where F_h <= 0"),
        dict(label="vertical residual V - W_t", symbol="", unit="N",
             formula=f"={pre}_V-{pre}_Wt", tc=q.V_tc - Wt,
             check=Check(q.V_tc - Wt, rtol=0, atol=tol, exact=q.V_sh - Wt, scale=Wt),
             note=("0 in equilibrium (4.10/4.22); in the chapter sinkage mode the sinkages "
                   "come from 4.19/4.20 and the residual is reported")
             if model != "trapezoidal" else "0: the pressure carries the load"),
        dict(label="weight-transfer residual F - F(solver)", symbol="", unit="N",
             formula=f"={pre}_Fh-{pre}_Fsolve", tc=Fh_tc - q.F_fix,
             check=Check(Fh_tc - q.F_fix, rtol=0, atol=2 * tol, exact=Fh_sh - q.F_fix,
                         scale=Wt),
             note="0 at the solver's fixed point (D6, D14), to the tolerance below"),
    ]


def _moment_items(case, q: _SheetSums, model, pre, row):
    """The load centre of the tilted vehicle and the moment residual (rigid, flexible)."""
    lever = "in_contact_length" if model == "rigid" else "in_wheel_spacing"
    beta = math.radians(float(row["tilt_deg"]))
    load = (0.5 * q.lever_len - case.vehicle.cg_ahead) * math.cos(beta) + \
        q.F_fix * case.vehicle.drawbar_height / q.Wt
    load_centre = dict(label="load centre", symbol="x_W", unit="m", name=f"{pre}_xW",
                       formula=(f"=(({lever}/2)-in_cg_ahead)*COS({pre}_beta)+"
                                f"(({pre}_Fsolve*in_drawbar_height)/{pre}_Wt)"),
                       check=Check(load, atol=1e-12 * q.lever_len),
                       note="D24: (lever/2 - e) cos(beta) + F h/W_t")
    residual = dict(label="moment residual x_V - x_W", symbol="", unit="m",
                    formula=f"={pre}_xV-{pre}_xW", tc=q.xbar_tc - load,
                    check=Check(q.xbar_tc - load, rtol=0, atol=q.xbar_tol,
                                exact=q.xbar_sh - load, scale=q.lever_len),
                    note="0 in the equilibrium sinkage mode with the tilt free")
    return load_centre, residual


def _totals_items(case, model, pre, nodes, comp, row, extra_resistance):
    """The totals block of a node sheet: trapezoid sums, drive, losses, vehicle, checks."""
    q = _sheet_sums(case, model, nodes, comp, row, extra_resistance.get("x_origin", 0.0))
    items = _force_items(q, pre)
    resistance, Re_sh = _resistance_items(q, model, pre, extra_resistance.get("compaction"))
    items += resistance
    items += _performance_items(case, q, model, pre, row, Re_sh)
    if model != "trapezoidal":
        load_centre, residual = _moment_items(case, q, model, pre, row)
        items.insert(-2, load_centre)  # before the vertical and weight-transfer residuals
        items.append(residual)
    items.append(dict(label="stated tolerance of the trapezoid rule (forces per track)",
                      symbol="", unit="N", value=q.tol,
                      note="2 × largest |T(h) - T(2h)| of F_s, V, R_p (halved node set) "
                           "+ 1e-9 W_t; forces on this sheet agree with trackcalc to it"))
    return items, q.tol


_NODE_SHEET_TITLES = {
    "trapezoidal": ("Trapezoidal pressure with weight transfer — node by node at slip "
                    "i = {slip:g} (eqs. 4.2, 4.4–4.9, 4.30, 4.32–4.35; D5–D7)"),
    "rigid": ("Rigid track with tilt — node by node at slip i = {slip:g} "
              "(eqs. 2.1, 4.2, 4.10–4.12, 4.25, 4.29–4.35; section 4.4.2)"),
    "flexible": ("Flexible track on its wheels — node by node at slip i = {slip:g} "
                 "(eqs. 2.1, 4.2, 4.13–4.28, 4.31–4.35; section 4.4.3)"),
}


def _node_sheet_title(w: _Writer, ws, model, slip):
    """Title, subtitle and the status cell of a node sheet."""
    N = NODE_INTERVALS[model]
    w.title(ws, _NODE_SHEET_TITLES[model].format(slip=slip),
            f"Grey cells are trackcalc's solver values at this slip; every other number is a "
            f"formula. Totals are trapezoid-rule sums over the nodes ({N} equal intervals per "
            f"contact interval); trackcalc integrates by Gauss quadrature.")
    ws["A3"] = "status"
    _status_style(ws, w.formula(ws, 3, 2, "=tc_status", _status_check()))


def _common_items(case, pre, slip, F_fix):
    """Solver values and derived inputs that every node sheet shows."""
    s, tr = case.soil, case.track
    Wt = case.track_load
    soil_shear = case.shear_law.law == "soil"
    k = float(bekker_modulus(s.k_c, s.k_phi, tr.width))
    Fmax = float(friction_drive_limit(tr.pretension, tr.drive_friction, tr.wrap_angle))
    solver = [
        dict(label="slip", symbol="i", unit="-", value=float(slip), name=f"{pre}_slip",
             note="the node slip of this export (Inputs run.node_slip)"),
        dict(label="drawbar pull per track at the weight-transfer fixed point", symbol="F",
             unit="N", value=F_fix, name=f"{pre}_Fsolve",
             note="solved by trackcalc (D14 / the batched Newton of section 3.14)"),
    ]
    derived = [
        dict(label="load on one track", symbol="W_t", unit="N", name=f"{pre}_Wt",
             formula="=in_weight/in_tracks", check=Check(Wt, atol=1e-12 * Wt),
             note="D1: W/n_t"),
        dict(label="Bekker modulus", symbol="k", unit="N/m^(n+2)", name=f"{pre}_k",
             formula="=(in_k_c/in_width)+in_k_phi", check=Check(k), fmt="#,##0.000",
             note="eq. 2.1: k_c/b + k_phi"),
        dict(label="tan(phi)" if soil_shear else "tan(delta)",
             symbol="tan φ" if soil_shear else "tan δ", unit="-", name=f"{pre}_tand",
             formula="=TAN(RADIANS(shear_angle))",
             check=Check(math.tan(math.radians(case.shear_law.angle))),
             note="eq. 2.11 ([track] shear = soil)" if soil_shear else "eq. 4.1"),
        dict(label="friction-drive limit per track", symbol="F_max", unit="N",
             name=f"{pre}_Fmax",
             formula="=in_pretension*(EXP(in_drive_friction*RADIANS(in_wrap_angle))-1)",
             check=Check(Fmax), note="eq. 4.32 corrected (D3)"),
    ]
    return solver, derived


def _trapezoidal_items(case, pre, row, geo):
    """The trapezoidal sheet's pressure line, peak sinkage and compaction, as formulas."""
    s, tr = case.soil, case.track
    Wt = case.track_load
    L, b = tr.contact_length, tr.width
    pbar = float(uniform_pressure(Wt, b, L))
    xcp, Lc, start, p1, p2 = geo["xcp"], geo["Lc"], geo["start"], geo["p1"], geo["p2"]
    u = xcp / L
    pmax = max(p1, p2)
    zmax = float(bekker_sinkage(pmax, s.k_c, s.k_phi, s.n, b))
    Re = float(compaction_resistance(zmax, s.k_c, s.k_phi, s.n, b))
    derived = [
        dict(label="mean pressure", symbol="p̄", unit="Pa", name=f"{pre}_pbar",
             formula=f"={pre}_Wt/(in_width*in_contact_length)", check=Check(pbar),
             note="eq. 4.4: (p_1 + p_2)/2 = W_t/(bL)"),
        dict(label="centre of pressure from the front", symbol="x_cp", unit="m",
             name=f"{pre}_xcp",
             formula=(f"=(in_contact_length/2)-in_cg_ahead+"
                      f"(({pre}_Fsolve*in_drawbar_height)/{pre}_Wt)"),
             check=Check(xcp, atol=1e-12 * L), note="D6: L/2 - e + F h/W_t"),
        dict(label="relative centre of pressure", symbol="u", unit="-", name=f"{pre}_u",
             formula=f"={pre}_xcp/in_contact_length", check=Check(u), note="x_cp/L"),
        dict(label="loaded length", symbol="L_c", unit="m", name=f"{pre}_Lc",
             formula=(f"=IF({pre}_u>2/3,3*(1-{pre}_u),IF({pre}_u<1/3,3*{pre}_u,1))"
                      "*in_contact_length"),
             check=Check(Lc), note="D7: 3(L - x_cp) or 3 x_cp beyond the third points"),
        dict(label="start of the loaded part", symbol="x_0", unit="m", name=f"{pre}_start",
             formula=f"=IF({pre}_u>2/3,in_contact_length-{pre}_Lc,0)",
             check=Check(start, atol=1e-12 * L), note="D7"),
        dict(label="pressure at the start of the loaded part", symbol="p_1", unit="Pa",
             name=f"{pre}_p1",
             formula=(f"=IF({pre}_u>2/3,0,IF({pre}_u<1/3,(2*{pre}_pbar*in_contact_length)"
                      f"/{pre}_Lc,2*{pre}_pbar*(2-(3*{pre}_u))))"),
             check=Check(p1, atol=1e-12 * pbar), note="eqs. 4.4–4.6 and D7"),
        dict(label="pressure at the end of the loaded part", symbol="p_2", unit="Pa",
             name=f"{pre}_p2",
             formula=(f"=IF({pre}_u>2/3,(2*{pre}_pbar*in_contact_length)/{pre}_Lc,"
                      f"IF({pre}_u<1/3,0,2*{pre}_pbar*((3*{pre}_u)-1)))"),
             check=Check(p2, atol=1e-12 * pbar), note="eqs. 4.4–4.6 and D7"),
        dict(label="peak sinkage", symbol="z_max", unit="m", name=f"{pre}_zmax",
             formula=f"=(MAX({pre}_p1,{pre}_p2)/{pre}_k)^(1/in_n)", check=Check(zmax),
             note="eq. 2.1 at the peak pressure (D5)"),
        dict(label="compaction resistance at the peak sinkage", symbol="R_c", unit="N",
             name=f"{pre}_Rc",
             formula=f"=(in_width*{pre}_k*({pre}_zmax^(in_n+1)))/(in_n+1)",
             check=Check(Re, atol=1e-12 * Wt), note="eq. 4.30 generalised (D5)"),
    ]
    return [], derived, {}


def _rigid_items(case, pre, row, geo):
    """The rigid sheet's sinkages and first contact, its tilt and the compaction to z_f."""
    s, tr = case.soil, case.track
    zf, zr = float(row["front_sinkage_m"]), float(row["rear_sinkage_m"])
    beta = math.radians(float(tilt_angle(zf, zr, tr.contact_length)))
    solver = [
        dict(label="front sinkage", symbol="z_f", unit="m", value=zf, name=f"{pre}_zf",
             note="negative: the front end is lifted out of the soil"),
        dict(label="rear sinkage", symbol="z_rear", unit="m", value=zr, name=f"{pre}_zr"),
        dict(label="first contact, horizontal from the front end", symbol="x_origin",
             unit="m", value=geo["x_origin"], name=f"{pre}_x0"),
        dict(label="contact length (arc)", symbol="L_c", unit="m",
             value=float(row["contact_length_m"])),
    ]
    derived = [dict(label="tilt", symbol="β", unit="rad", name=f"{pre}_beta",
                    formula=f"=ASIN(({pre}_zr-{pre}_zf)/in_contact_length)",
                    check=Check(beta, atol=1e-15),
                    note="sin(beta) = (z_rear - z_f)/L")]
    z0 = max(zf, 0.0)
    Rc = float(compaction_resistance(z0, s.k_c, s.k_phi, s.n, tr.width))
    extra = {"compaction": (f"=(in_width*{pre}_k*(MAX({pre}_zf,0)^(in_n+1)))/(in_n+1)", Rc),
             "x_origin": geo["x_origin"]}
    return solver, derived, extra


def _flexible_items(case, pre, row, geo):
    """The flexible sheet's wheel sinkages and the solver's geometry (angles, span)."""
    tr = case.track
    info = geo["prof"].info
    zf, zr = float(row["front_sinkage_m"]), float(row["rear_sinkage_m"])
    solver = [
        dict(label="front wheel sinkage", symbol="z_f", unit="m", value=zf,
             name=f"{pre}_zf"),
        dict(label="rear wheel sinkage", symbol="z_r", unit="m", value=zr,
             name=f"{pre}_zr"),
        dict(label="tilt", symbol="β", unit="deg", value=float(info["tilt_deg"][0]),
             name=f"{pre}_beta_deg", note="eq. 4.17"),
        dict(label="front entry angle", symbol="α_1f", unit="deg",
             value=float(info["entry_angle_front_deg"][0]), note="eq. 4.13"),
        dict(label="front exit angle", symbol="α_2f", unit="deg",
             value=float(info["exit_angle_front_deg"][0]),
             note=f"exit rule {tr.exit_rule} (eq. 4.21, D26)"),
        dict(label="rear entry angle", symbol="α_1r", unit="deg",
             value=float(info["entry_angle_rear_deg"][0]), note="eq. 4.18"),
        dict(label="rear exit angle", symbol="α_2r", unit="deg",
             value=float(info["exit_angle_rear_deg"][0])),
        dict(label="span radius", symbol="R", unit="m",
             value=float(info["span_radius"][0]), note="eqs. 4.14–4.16 (D4)"),
        dict(label="span lifted out of the soil", symbol="", unit="",
             value="yes" if bool(info["span_lifted"][0]) else "no"),
        dict(label="contact length (arc, in the soil)", symbol="", unit="m",
             value=float(info["contact_length"][0])),
        dict(label="first contact, horizontal from the front wheel centre",
             symbol="x_origin", unit="m", value=geo["x_origin"], name=f"{pre}_x0"),
    ]
    derived = [dict(label="tilt", symbol="β", unit="rad", name=f"{pre}_beta",
                    formula=f"=RADIANS({pre}_beta_deg)",
                    check=Check(math.radians(float(info["tilt_deg"][0])), atol=1e-15),
                    note="the solver's tilt in radians")]
    return solver, derived, {"x_origin": geo["x_origin"]}


#: The model-specific blocks of a node sheet: (solver values, derived formulas, extra
#: inputs of the totals) from (case, prefix, sweep row, node geometry).
_MODEL_ITEMS = {"trapezoidal": _trapezoidal_items, "rigid": _rigid_items,
                "flexible": _flexible_items}


def _node_sheet(w: _Writer, ws, case: Case, model: str, slip: float, sinkage):
    """One node-by-node sheet: solver values, derived formulas, totals, node table."""
    from openpyxl.styles import Font

    pre = _PREFIX[model]
    if model == "trapezoidal":
        row, nodes, geo = _trapezoidal_nodes(case, slip, sinkage)
    else:
        row, nodes, geo = _wheeled_nodes(case, model, slip, sinkage)
    comp = _node_forces(case, nodes, slip)
    _node_sheet_title(w, ws, model, slip)
    solver, derived = _common_items(case, pre, slip, _fixed_point(row, case.vehicle.tracks))
    more_solver, more_derived, extra = _MODEL_ITEMS[model](case, pre, row, geo)
    solver += more_solver
    derived += more_derived
    if model != "trapezoidal":
        solver.insert(2, dict(label="sinkage mode", symbol="", unit="",
                              value=case.track.sinkage,
                              note="equilibrium: force and moment balance; chapter: eqs. "
                                   "4.19/4.20 (D23)"))
    r = _write_kv_block(w, ws, 5, "Solver values (trackcalc, at this slip)", solver)
    r = _write_kv_block(w, ws, r, "Derived from the inputs (formulas)", derived)
    items, tol = _totals_items(case, model, pre, nodes, comp, row, extra)
    r = _write_kv_block(w, ws, r, "Totals per track by the trapezoid rule over the nodes, "
                        "then the vehicle", items, with_tc=True)
    ws.cell(row=r, column=1,
            value="Nodes along the track, front to rear (one row per node)").font = _bold()
    first, last = _write_node_table(w, ws, r + 1, case, nodes, comp, pre, f"{pre}_slip",
                                    model == "trapezoidal")
    for key, col in (("w", "K"), ("fs", "L"), ("fv", "M"), ("fr", "N"), ("x", "E")):
        w.range_name(f"{pre}_nodes_{key}", ws, col, first, last)
    ws.column_dimensions["A"].width = 40
    ws.column_dimensions["B"].width = 31  # the node table's segment labels
    ws.column_dimensions["E"].width = 36
    _fit_row_heights(ws, range(5, r), "AEFGH")
    _node_table_header_height(ws, r + 1)
    # on paper: the blocks, then a page with the head of the node table (not its
    # hundreds of rows; the totals above sum them all)
    shown = min(last - first + 1, PRINT_NODES)
    ws["A4"] = (f"Printed: the blocks above the node table and its first {shown} of "
                f"{last - first + 1} nodes (the print area); the totals sum every node. To print "
                "the whole table, clear or extend the print area.")
    ws["A4"].font = Font(italic=True)
    width = 15 if model == "trapezoidal" else 14
    _page_setup(ws, f"A1:{_col(width)}{first + shown - 1}", row_breaks=[r - 1])
    w.tolerances[ws.title] = tol
    return tol


# ---------------------------------------------------------------------------
# Results, charts, data, about
# ---------------------------------------------------------------------------

_RESULT_HEADERS = (
    ("slip", "slip i [%]", "0.0%"),
    ("tractive_effort_N", "tractive effort F_t [N]", "#,##0.0"),
    ("external_resistance_N", "external resistance R_e [N]", "#,##0.0"),
    ("internal_resistance_N", "internal resistance R_i [N]", "#,##0.0"),
    ("motion_resistance_N", "motion resistance R_r [N]", "#,##0.0"),
    ("drawbar_pull_N", "drawbar pull F_h [N]", "#,##0.0"),
    ("traction_coefficient", "traction coefficient C_ct [%]", "0.0%"),
    ("net_traction_ratio", "net traction ratio F_h/W [%]", "0.0%"),
    ("tractive_efficiency", "tractive efficiency η [%]", "0.0%"),
    ("drive_limited", "drive limited", None),
)


#: The chart data under each Results table: the slip and the forces in kN, formulas on
#: the table above (its N values stay as they are): (sweep column, header).
_CHART_HEADERS = (
    ("slip", "slip i [%]"),
    ("tractive_effort_N", "tractive effort F_t [kN]"),
    ("motion_resistance_N", "motion resistance R_r [kN]"),
    ("drawbar_pull_N", "drawbar pull F_h [kN]"),
)


@dataclass
class _ResultBlock:
    """Where one model's tables are on the Results sheet, and its values for the axes."""

    col: int  # first column of the table
    first: int  # first and last data rows of the table in N
    last: int
    kn_first: int  # first and last data rows of the chart data in kN
    kn_last: int
    kn_cols: dict  # sweep column -> column of its chart data
    values: dict  # sweep column -> the values shown (kN for forces)


def _write_results(w: _Writer, ws, case, frames, uniform_layout):
    from openpyxl.styles import Alignment, Font

    W = case.vehicle.weight
    w.title(ws, "Results — vehicle totals against slip")
    ws["A2"] = "status"
    _status_style(ws, w.formula(ws, 2, 2, "=tc_status", _status_check()))
    blocks = {}
    col = 1
    width = len(_RESULT_HEADERS)
    offset = {k: j for j, (k, _, _) in enumerate(_RESULT_HEADERS)}
    for model, df in frames.items():
        live = model == "uniform" and uniform_layout is not None
        label = (f"{model}: live formulas (sheet Uniform)" if live else
                 f"{model}: trackcalc's values (re-run after editing the inputs)")
        c = ws.cell(row=3, column=col, value=label)
        c.font = _bold()
        ws.merge_cells(start_row=3, start_column=col, end_row=3, end_column=col + width - 1)
        for j, (_, head, _) in enumerate(_RESULT_HEADERS):
            w.header(ws, 4, col + j, head)
        first = 5
        for n, rec in enumerate(df.itertuples(index=False)):
            d = rec._asdict()
            r = first + n
            for j, (key, _, fmt) in enumerate(_RESULT_HEADERS):
                val = d[key]
                if key == "drive_limited":
                    val = "yes" if bool(val) else "no"
                else:
                    val = float(val)
                if live:
                    src = f"='Uniform'!{uniform_layout['cols'][key]}{uniform_layout['first'] + n}"
                    scale = W if key.endswith("_N") else 1.0
                    chk = Check(val) if isinstance(val, str) else Check(val, atol=1e-13 * scale)
                    w.formula(ws, r, col + j, src, chk, fmt=fmt)
                else:
                    w.value(ws, r, col + j, val, fmt=fmt)
        last = first + len(df) - 1
        # the charts' data: slip and forces in kN, formulas on the table above
        label_row = last + 2
        ws.cell(row=label_row, column=col, value=f"{model}: forces in kN, the data of the "
                "charts (formulas on the table above; not printed)").font = Font(italic=True)
        kn_first = label_row + 2
        kn_cols, values = {}, {}
        for j, (key, head) in enumerate(_CHART_HEADERS):
            w.header(ws, label_row + 1, col + j, head)
            kn_cols[key] = col + j
            src_col = _col(col + offset[key])
            factor = 1.0 if key == "slip" else 1e-3
            vals = df[key].to_numpy(dtype=float) * factor
            values[key] = vals
            for n, v in enumerate(vals):
                text = (f"={src_col}{first + n}" if key == "slip" else
                        f"={src_col}{first + n}/1000")
                atol = 0.0 if key == "slip" else 1e-13 * W * factor
                w.formula(ws, kn_first + n, col + j, text, Check(float(v), atol=atol),
                          fmt="0.0%" if key == "slip" else "#,##0.000")
        values["tractive_efficiency"] = df["tractive_efficiency"].to_numpy(dtype=float)
        blocks[model] = _ResultBlock(col, first, last, kn_first, kn_first + len(df) - 1,
                                     kn_cols, values)
        for j in range(width):
            ws.column_dimensions[_col(col + j)].width = 13
        col += width + 1
    ws.row_dimensions[4].height = 45
    for cell in ws[4]:
        cell.alignment = Alignment(wrap_text=True, vertical="top")
    for b in blocks.values():
        ws.row_dimensions[b.kn_first - 1].height = 45
    ws.freeze_panes = "A5"
    # one page per model: its table in N (the kN chart data below it is left out)
    areas = [f"{_col(b.col)}1:{_col(b.col + width - 1)}{b.last}" for b in blocks.values()]
    _page_setup(ws, areas, title_rows="3:4")
    return blocks


def _write_charts(ws_chart, ws_res, blocks):
    ws_chart["A1"] = ("Charts of the Results sheet, forces in kN (the uniform curves follow the "
                      "inputs live; the axes are set to the exported data)")
    ws_chart["A1"].font = _bold()
    slips = [b.values["slip"] for b in blocks.values()]
    charts = []
    for model, b in blocks.items():
        keys = ("tractive_effort_N", "motion_resistance_N", "drawbar_pull_N")
        ch = _scatter(f"{model}: tractive effort, motion resistance and drawbar pull",
                      "force [kN]", [b.values["slip"]], [b.values[k] for k in keys])
        for key, name in zip(keys, ("tractive effort F_t", "motion resistance R_r",
                                    "drawbar pull F_h"), strict=True):
            colour, dash = QUANTITY_STYLES[key]
            ch.series.append(_series(ws_res, b.kn_cols[key], b.kn_cols["slip"], b.kn_first,
                                     b.kn_last, name, colour, dash))
        charts.append(ch)
    if len(blocks) > 1:
        ch = _scatter("Drawbar pull against slip, all models", "drawbar pull F_h [kN]", slips,
                      [b.values["drawbar_pull_N"] for b in blocks.values()])
        for n, (model, b) in enumerate(blocks.items()):
            ch.series.append(_series(ws_res, b.kn_cols["drawbar_pull_N"], b.kn_cols["slip"],
                                     b.kn_first, b.kn_last, model, model_hex(model, n),
                                     MODEL_DASHES.get(model, "solid")))
        charts.append(ch)
    ch = _scatter("Tractive efficiency against slip, all models", "tractive efficiency η [%]",
                  slips, [b.values["tractive_efficiency"] for b in blocks.values()],
                  y_percent=True)
    for n, (model, b) in enumerate(blocks.items()):
        eta = b.col + [k for k, _, _ in _RESULT_HEADERS].index("tractive_efficiency")
        ch.series.append(_series(ws_res, eta, b.col, b.first, b.last, model,
                                 model_hex(model, n), MODEL_DASHES.get(model, "solid")))
    charts.append(ch)
    area, breaks = _chart_grid(ws_chart, charts)
    _page_setup(ws_chart, area, row_breaks=breaks)
    return charts


def _data_format(column: str) -> str:
    """Display format of a sweep column, from its unit suffix (the values keep every digit)."""
    if column == "slip":
        return "0.000"
    unit = {"N": "N", "Pa": "Pa", "m": "m", "deg": "deg"}.get(column.rsplit("_", 1)[-1], "-")
    return "#,##0.0" if unit == "Pa" else _number_format(unit)


#: Pages side by side that the Data sheet prints on (its 30-odd columns at a legible size).
_DATA_PAGES_WIDE = 3


def _write_data(w: _Writer, ws, df):
    cols = [c for c in df.columns if not df[c].isna().all()]
    for j, c in enumerate(cols, start=1):
        w.header(ws, 1, j, c)
        ws.column_dimensions[_col(j)].width = max(12, min(len(c) + 2, 28))
    formats = [_data_format(c) for c in cols]
    for n, rec in enumerate(df[cols].itertuples(index=False), start=2):
        for j, val in enumerate(rec, start=1):
            if isinstance(val, (bool, np.bool_)):
                val = bool(val)
            elif isinstance(val, (float, np.floating)):
                val = None if not np.isfinite(val) else float(val)
            c = ws.cell(row=n, column=j, value=val)
            if isinstance(val, float):
                c.number_format = formats[j - 1]
    ws.freeze_panes = "B2"
    _page_setup(ws, f"A1:{_col(len(cols))}{len(df) + 1}", title_rows="1:1",
                title_cols="A:B", fit_width=_DATA_PAGES_WIDE)


_SHEET_DOC = {
    "Inputs": ("every case parameter and the run options; the value cells are named in_<key>",
               "—"),
    "Results": ("vehicle totals against slip, one table per model; uniform live, the others "
                "trackcalc's values; under each table its forces in kN, the charts' data",
                "eqs. 4.29, 4.33–4.35"),
    "Charts": ("forces [kN] and tractive efficiency against slip (native scatter charts)", "—"),
    "Uncertainty": ("standard deviations and correlations of the uncertain inputs (their "
                    "means on Inputs), read back by trackcalc run <this file> --samples N",
                    "—"),
    "Uniform": ("uniform pressure, closed form as live formulas",
                "2.1, 4.1–4.3, 4.9 (closed form, D2), 4.30, 4.32 (D3), §4.6, 4.29, 4.33–4.35"),
    "Trapezoidal": ("straight-line pressure with weight transfer, node by node at the node "
                    "slip; the fixed point F a solver value",
                    "4.2, 4.4–4.6 with D6/D7, 4.7 (= 4.25), 4.9 (trapezoid rule), 4.30 (D5), "
                    "4.32–4.35"),
    "Rigid": ("tilted rigid plate, node by node; sinkages and F solver values",
              "2.1, 4.2, 4.10–4.12 (D12), 4.17, 4.25, compaction to z_f, 4.32–4.35"),
    "Flexible": ("flexible track on its wheels, node by node; sinkages, angles, span radius "
                 "and F solver values",
                 "2.1, 4.2, 4.13–4.18, 4.21, 4.22, 4.23, 4.25–4.28, 4.31, 4.32–4.35"),
    "Data": ("the whole sweep as trackcalc computed it, every column", "—"),
    "About": ("this page", "—"),
}


def _write_about(w: _Writer, ws, case, models, slips, node_slip, sinkage_note, sheets, book):

    w.title(ws, "About this workbook")
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    tr = case.track
    origin, _, changed = case.origin.partition(EXPLORER_MARK)
    rows = [
        ("written by", f"trackcalc {__version__}"),
        ("date (UTC)", now.isoformat().replace("+00:00", "Z")),
        ("case", origin),
        *([("changed in the explorer", changed)] if changed else []),
        ("soil", case.soil.name or "(unnamed)"),
        ("models", ", ".join(models)),
        ("slip sweep", f"{len(slips)} slips from {min(slips):g} to {max(slips):g}"
         + ("" if np.allclose(slips, case.run.slip, rtol=0, atol=1e-15)
            else " (not evenly spaced: Inputs record start, stop, num)")),
        ("node slip", "none" if node_slip is None else f"{node_slip:g}"),
        ("sinkage mode (rigid, flexible)", tr.sinkage + sinkage_note),
        ("tilt (rigid, flexible)", "auto" if tr.tilt is None else f"{tr.tilt:g} deg"),
        ("exit rule (flexible)", f"{tr.exit_rule} (exit ratio {tr.exit_ratio:g}, "
         f"C = {tr.okello_C:g})"),
        ("workbook format", FORMAT_MARKER),
        ("documentation", "docs/excel.md and docs/model.md of trackcalc (equation and "
         "decision numbers D1… refer to docs/model.md)"),
        ("reading it back", "trackcalc run <this file> reads the Inputs sheet (edited or not) "
         "and recomputes"),
    ]
    r = 3
    for k, val in rows:
        ws.cell(row=r, column=1, value=k).font = _bold()
        ws.cell(row=r, column=2, value=val)
        r += 1
    r += 1
    for j, h in enumerate(("sheet", "contents", "chapter equations it implements"), start=1):
        w.header(ws, r, j, h)
    r += 1
    for name in sheets:
        text, eqs = _SHEET_DOC[name]
        ws.cell(row=r, column=1, value=name)
        ws.cell(row=r, column=2, value=text)
        ws.cell(row=r, column=3, value=eqs)
        r += 1
    r += 1
    ws.cell(row=r, column=1, value="tolerances").font = _bold()
    ws.cell(row=r, column=2, value=(
        "Uniform: the closed form of trackcalc's quadrature, equal to round-off (checked to "
        "1e-9 relative after recalculation). Node sheets: trapezoid rule with equal steps; the "
        "pressure k z^n vanishes like distance^n where the contact meets the surface, so the "
        "error falls like h^(1+n) there and like h^2 elsewhere. Stated tolerance per sheet "
        "(forces per track):"))
    r += 1
    for title, tol in book.tolerances.items():
        ws.cell(row=r, column=2, value=f"{title}: {tol:.3g} N "
                f"({tol / case.track_load:.2g} of the track load)")
        r += 1
    ws.column_dimensions["A"].width = 28
    ws.column_dimensions["B"].width = 100
    ws.column_dimensions["C"].width = 70
    _fit_row_heights(ws, range(3, r), "BC")
    _page_setup(ws, f"A1:C{r - 1}")


# ---------------------------------------------------------------------------
# public API
# ---------------------------------------------------------------------------

def check_node_slip(node_slip):
    if node_slip is None:
        return None
    if isinstance(node_slip, bool) or not isinstance(node_slip, (int, float, np.floating)) \
            or not np.isfinite(node_slip) or not 0.0 <= float(node_slip) <= 1.0:
        raise CaseFileError(f"node_slip = {node_slip!r} must be a number in [0, 1]")
    return float(node_slip)


def build_workbook(case: Case, models=None, slip=None, node_slip=0.2, sinkage=None,
                   results=None) -> Book:
    """Build the calculation workbook in memory (see :func:`write_workbook`).

    Returns
    -------
    Book
        the openpyxl workbook, the value every formula cell must take after
        recalculation (``checks``) and the stated tolerance of each node sheet.
    """
    from openpyxl import Workbook


    node_slip = check_node_slip(node_slip)
    if sinkage is not None and sinkage not in SINKAGE_MODES:
        raise CaseFileError(f"sinkage = {sinkage!r} is not one of {', '.join(SINKAGE_MODES)}")
    if results is not None:
        names = list(dict.fromkeys(results["model"]))
        df = results.reset_index(drop=True)
    else:
        if models is None:
            names = list(case.run.models)
        else:
            names = [models] if isinstance(models, str) else list(models)
        df = sweep(case, names, slip, sinkage=sinkage)
    for m in names:
        if m not in MODEL_NAMES:
            raise CaseFileError(f"unknown model {m!r}; valid models: {', '.join(MODEL_NAMES)}")
    frames = {m: df[df["model"] == m].reset_index(drop=True) for m in names}
    slips = frames[names[0]]["slip"].to_numpy(dtype=float)
    run = make_run(names, float(np.min(slips)), float(np.max(slips)), int(slips.size))
    sinkage_note = ""
    track = case.track
    if sinkage is not None and sinkage != track.sinkage:
        sinkage_note = f" (set for this export; the case file says {track.sinkage})"
        track = dataclasses.replace(track, sinkage=sinkage)
    case = dataclasses.replace(case, run=run, track=track)

    wb = Workbook()
    wb.calculation.fullCalcOnLoad = True
    wb.properties.creator = "trackcalc"
    wb.properties.title = "trackcalc calculation sheet"
    wb.properties.keywords = FORMAT_MARKER
    w = _Writer(wb)
    ws_in = wb.active
    ws_in.title = "Inputs"
    _write_inputs(w, ws_in, case, node_slip)
    sheets = ["Inputs"]
    if case.uncertainty:
        _write_uncertainty(w, wb.create_sheet(UNCERTAINTY_SHEET), case)
        sheets.append(UNCERTAINTY_SHEET)
    ws_res = wb.create_sheet("Results")
    ws_chart = wb.create_sheet("Charts")
    sheets += ["Results", "Charts"]
    uniform_layout = None
    if "uniform" in frames:
        ws_u = wb.create_sheet("Uniform")
        uniform_layout = _write_uniform(w, ws_u, case, frames["uniform"])
        sheets.append("Uniform")
    book = Book(wb, w.checks, w.tolerances)
    if node_slip is not None:
        for m in ("trapezoidal", "rigid", "flexible"):
            if m in frames:
                ws_n = wb.create_sheet(_SHEET_TITLES[m])
                _node_sheet(w, ws_n, case, m, node_slip, sinkage)
                sheets.append(_SHEET_TITLES[m])
    blocks = _write_results(w, ws_res, case, frames, uniform_layout)
    _write_charts(ws_chart, ws_res, blocks)
    ws_data = wb.create_sheet("Data")
    _write_data(w, ws_data, df)
    ws_about = wb.create_sheet("About")
    sheets += ["Data", "About"]
    _write_about(w, ws_about, case, names, slips, node_slip, sinkage_note, sheets, book)
    return book


def write_workbook(case: Case, path, models=None, slip=None, node_slip=0.2, sinkage=None,
                   results=None, bands=None) -> Path:
    """Write the calculation workbook of a case to an ``.xlsx`` file, atomically.

    Parameters
    ----------
    case : Case
        the calculation case
    path : str or Path
        the workbook to write; must end in ``.xlsx`` [-]
    models : str or sequence of str, optional
        models to compute; default the case's ``[run] models`` [-]
    slip : array_like, optional
        slips of the sweep, in [0, 1]; default the case's ``[run] slip`` [-]
    node_slip : float or None, optional
        slip of the node-by-node sheets (trapezoidal, rigid, flexible); None
        writes none [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models; default the case's.
        The Inputs sheet records the mode used [-]
    results : pandas.DataFrame, optional
        a sweep of this case (:func:`trackcalc.sweep`) to write instead of
        computing it; its models and slips then define the run [-]
    bands : Bands, optional
        Monte Carlo bands of the case (:func:`trackcalc.analysis.uncertainty.monte_carlo`):
        adds a Bands sheet and its chart before About
        (:func:`trackcalc.iotools.bandsheet.write_bands_sheet`) [-]

    Returns
    -------
    Path
        ``path``

    Raises
    ------
    CaseFileError
        for a path that cannot be written (missing folder, no permission,
        not ``.xlsx``); a failed export leaves no file and an existing file
        untouched.

    Examples
    --------
    >>> import tempfile, pathlib, trackcalc
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "book.xlsx"
    >>> write_workbook(trackcalc.default_case(), p, models="uniform").name
    'book.xlsx'
    >>> trackcalc.load_case(p).soil.c_a
    2690.0
    """

    p = Path(path)
    if p.suffix.lower() != ".xlsx":
        raise CaseFileError(f"cannot write {p}: an Excel workbook must end in .xlsx")
    if p.is_dir():
        raise CaseFileError(f"cannot write {p}: it is a folder")
    book = build_workbook(case, models=models, slip=slip, node_slip=node_slip, sinkage=sinkage,
                          results=results)
    if bands is not None:
        wb = book.workbook
        write_bands_sheet(wb, bands)
        for name in ("Bands", "Bands chart"):  # before About, which stays last
            wb.move_sheet(name, offset=wb.sheetnames.index("About") - wb.sheetnames.index(name))
    try:
        return write_atomic(p, lambda tmp: book.workbook.save(tmp))
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise CaseFileError(f"cannot write {p}: {reason}") from None


