"""The cells of the calculation workbook: the writer, and what every formula cell must give.

:class:`Writer` writes values, formulas, headers and defined names, and records
for each formula cell the :class:`Check` it must meet after recalculation;
:class:`Book` is a built workbook with those checks.  Beside them: the number
formats of a unit and of an input value, the data validation of an input cell,
the status cell (up to date or edited), and the wrapped-line arithmetic that
makes rows tall enough for their text (:func:`wrapped_lines`,
:func:`fit_row_heights`, :data:`LINE_HEIGHT`; the traction workbooks use them
too).  openpyxl is imported inside the functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..sheetlayout import column_letter
from .formulas import xl_bekker_modulus

__all__ = ["EXACT_RTOL", "Check", "Book", "number_format", "validation", "value_format",
           "LINE_HEIGHT", "wrapped_lines", "fit_row_heights", "Writer", "STATUS_OK",
           "STATUS_STALE", "status_check", "status_style", "bold"]


#: Relative tolerance of formula cells that repeat trackcalc's arithmetic
#: (the closed-form sheet, the node-level cells): what a spreadsheet that
#: computes in double precision must reproduce.
EXACT_RTOL = 1e-9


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


def number_format(unit: str) -> str:
    """The display format of a result in ``unit`` (an SI unit string of the registry)."""
    return {
        "N": "#,##0.000", "Pa": "#,##0.000", "m": "0.000000", "deg": "0.0000",
        "rad": "0.000000", "N/m": "#,##0.000", "-": "0.000000", "N m": "#,##0.000",
    }.get(unit, "General")


def validation(p, ref: str):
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
        conds.append(f"({xl_bekker_modulus(ref, 'in_k_phi', 'in_width')})>0")
    if p.key == "k_phi":
        conds.append(f"({xl_bekker_modulus('in_k_c', ref, 'in_width')})>0")
    formula = "AND(" + ",".join(conds) + ")"
    if p.kind == "tilt":
        formula = f'OR({ref}="auto",{formula})'
    return dict(type="custom", formula1=formula, allow_blank=p.default is not None)


def value_format(v) -> str:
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


LINE_HEIGHT = 15.0  #: points, one line of 11 pt text


def wrapped_lines(text, width: float, bold=False) -> int:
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


def fit_row_heights(ws, rows, cols):
    """Row heights that show every wrapped cell of ``cols`` (letters) in ``rows`` whole.

    A cell in a smaller font than 11 pt takes more characters to a line and less
    height to each.
    """
    from openpyxl.styles import Alignment

    widths = {c: ws.column_dimensions[c].width or 8.43 for c in cols}
    for r in rows:
        height = LINE_HEIGHT
        for c in cols:
            cell = ws[f"{c}{r}"]
            if isinstance(cell.value, str) and cell.value and not cell.value.startswith("="):
                cell.alignment = Alignment(wrap_text=True, vertical="top")
                size = min(float(cell.font.sz or 11.0) / 11.0, 1.0)  # 12 pt: as 11
                n = wrapped_lines(cell.value, widths[c] / size, bool(cell.font.b))
                height = max(height, LINE_HEIGHT * size * n)
        if height > LINE_HEIGHT:
            ws.row_dimensions[r].height = height + 2
            for c in ws[r]:  # the other cells of a tall row at its top, beside the text
                if c.value is not None and c.alignment.vertical != "top":
                    c.alignment = Alignment(vertical="top", wrap_text=c.alignment.wrap_text,
                                            horizontal=c.alignment.horizontal)


class Writer:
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
        """Define the workbook name ``name`` for one cell."""
        from openpyxl.workbook.defined_name import DefinedName

        ref = f"'{ws.title}'!${column_letter(col)}${row}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=ref)

    def range_name(self, name: str, ws, col: str, first: int, last: int):
        """Define the workbook name ``name`` for rows ``first`` to ``last`` of column ``col``."""
        from openpyxl.workbook.defined_name import DefinedName

        ref = f"'{ws.title}'!${col}${first}:${col}${last}"
        self.wb.defined_names[name] = DefinedName(name, attr_text=ref)

    def value(self, ws, row, col, value, fmt=None, style=None):
        """Write a value (a number gets the format ``fmt``); returns the cell."""
        c = ws.cell(row=row, column=col, value=value)
        if style:
            c.style = style
        if fmt and not isinstance(value, str):
            c.number_format = fmt
        return c

    def formula(self, ws, row, col, text, check: Check, fmt=None, bold=False):
        """Write the formula ``text`` and record the :class:`Check` it must meet."""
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
        """Write a table header (bold, shaded, wrapped)."""
        c = ws.cell(row=row, column=col, value=text)
        c.style = "trackcalc header"
        return c

    def title(self, ws, text, note=None):
        """Write a sheet's title in A1 and an italic note in A2."""
        from openpyxl.styles import Alignment, Font

        ws["A1"] = text
        ws["A1"].font = Font(bold=True, size=13)
        if note:
            ws["A2"] = note
            ws["A2"].alignment = Alignment(wrap_text=False)
            ws["A2"].font = Font(italic=True)


#: The About sheet's status line of a workbook as written, and of one edited since.
STATUS_OK = "Results up to date with these inputs."


#: See STATUS_OK.
STATUS_STALE = ("Inputs edited since export: formulas have recalculated, the solver values "
                 "(grey) and the Results of the non-uniform models have not; run trackcalc run "
                 "on this workbook.")


def status_check(stale=False):
    """What a status cell must show: up to date, or (``stale``) the warning."""
    return Check(expected=STATUS_STALE if stale else STATUS_OK)


def status_style(ws, cell):
    """Green while the results are up to date, a warning (red on amber) once inputs change."""
    from openpyxl.formatting.rule import FormulaRule
    from openpyxl.styles import Font, PatternFill

    cell.font = Font(bold=True, color="006100")
    cell.fill = PatternFill("solid", fgColor="C6EFCE")
    ws.conditional_formatting.add(cell.coordinate, FormulaRule(
        formula=[f'LEFT({cell.coordinate},6)<>"Result"'], stopIfTrue=True,
        font=Font(bold=True, color="C00000"),
        fill=PatternFill(start_color="FFEB9C", end_color="FFEB9C", fill_type="solid")))


def bold():
    """A bold font."""
    from openpyxl.styles import Font

    return Font(bold=True)
