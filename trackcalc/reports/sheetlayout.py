"""How trackcalc's workbooks look and print: columns, page setup, scatter charts, the chart grid.

Shared by the calculation workbook (:mod:`.workbook`), the traction workbook
(:mod:`.fieldbook`) and the Bands sheet (:mod:`.bandsheet`), so that every
sheet prints on A4 with the same footer and every chart has the same size,
axes fitted to its data and the same grid on its sheet.  openpyxl is imported
inside the functions.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["column_letter", "page_setup", "nice_axis", "axis_format", "scatter", "series",
           "chart_title", "CHART_SIZE", "CHART_COLS", "CHART_ROWS", "CHART_TITLE_SIZE",
           "chart_grid"]


def column_letter(index: int) -> str:
    """The letters of a column, from its number (1 is ``A``, 27 is ``AA``)."""
    from openpyxl.utils import get_column_letter

    return get_column_letter(index)


def page_setup(ws, area, landscape=True, title_rows=None, title_cols=None, fit_width=1,
                row_breaks=(), fit_height=0):
    """How a sheet prints: its print area, A4, fit to ``fit_width`` pages wide.

    ``area`` is a range or a list of ranges (each range starts a page);
    ``row_breaks`` are rows after which a new page starts; ``fit_height`` the
    pages tall it is shrunk to (0: as many as it takes).  The footer names the
    sheet and the page.
    """
    from openpyxl.worksheet.page import PageMargins
    from openpyxl.worksheet.pagebreak import Break
    from openpyxl.worksheet.worksheet import Worksheet

    ws.print_area = area
    ws.page_setup.orientation = "landscape" if landscape else "portrait"
    ws.page_setup.paperSize = Worksheet.PAPERSIZE_A4  # also for write-only sheets
    ws.sheet_properties.pageSetUpPr.fitToPage = True
    ws.page_setup.fitToWidth = fit_width
    ws.page_setup.fitToHeight = fit_height
    if title_rows:
        ws.print_title_rows = title_rows
    if title_cols:
        ws.print_title_cols = title_cols
    for r in row_breaks:
        ws.row_breaks.append(Break(id=r))
    ws.page_margins = PageMargins(left=0.5, right=0.5, top=0.6, bottom=0.6, header=0.3,
                                  footer=0.3)
    ws.oddFooter.left.text = "trackcalc calculation sheet"
    ws.oddFooter.center.text = "&A"
    ws.oddFooter.right.text = "page &P of &N"


def nice_axis(lo: float, hi: float, ticks: int = 6):
    """Axis bounds and major unit around the data ``[lo, hi]``: steps 1, 2, 2.5, 5 × 10^k.

    The bounds are the data's, rounded out to whole steps, and include 0 when the
    data do not start far from it.
    """
    lo, hi = float(lo), float(hi)
    if lo > 0 and lo < 0.5 * hi:
        lo = 0.0
    if hi < 0 and hi > 0.5 * lo:
        hi = 0.0
    span = hi - lo
    if span <= 0:
        span = abs(hi) or 1.0
        lo, hi = lo - 0.5 * span, hi + 0.5 * span
        span = hi - lo
    raw = span / ticks
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * mag >= raw * (1 - 1e-9))
    amin = math.floor(lo / step + 1e-9) * step
    amax = math.ceil(hi / step - 1e-9) * step
    return float(f"{amin:.12g}"), float(f"{amax:.12g}"), float(f"{step:.12g}")


def axis_format(step: float, percent=False) -> str:
    """A tick-label format with the decimals that the major unit needs."""
    if percent:
        step *= 100.0
    decimals = 0
    while decimals < 6 and abs(step * 10 ** decimals - round(step * 10 ** decimals)) > 1e-9:
        decimals += 1
    return ("0" + ("." + "0" * decimals if decimals else "")) + ("%" if percent else "")


#: Size of a chart's title [pt]: one line over the plot, not two lines of 14 pt.
CHART_TITLE_SIZE = 11


def chart_title(chart, text, size=CHART_TITLE_SIZE):
    """Set a chart's title, bold at ``size`` points (openpyxl's default is 14 pt)."""
    from openpyxl.chart.text import RichText, Text
    from openpyxl.chart.title import Title
    from openpyxl.drawing.text import (
        CharacterProperties,
        Paragraph,
        ParagraphProperties,
        RegularTextRun,
    )

    props = CharacterProperties(sz=int(size * 100), b=True)
    para = Paragraph(pPr=ParagraphProperties(defRPr=props), r=[RegularTextRun(rPr=props,
                                                                              t=text)])
    chart.title = Title(tx=Text(rich=RichText(p=[para])), overlay=False)


def scatter(title, y_title, xs, ys, y_percent=False, x_max=None):
    """A scatter chart with lines, its axes fitted to the data ``xs``, ``ys``.

    ``x_max`` ends the x axis there (where the data end) rather than at the
    next whole major unit of the data.
    """
    from openpyxl.chart import ScatterChart

    ch = ScatterChart()
    chart_title(ch, title)
    ch.height, ch.width = CHART_SIZE
    ch.x_axis.title = "slip i [%]"
    ch.y_axis.title = y_title
    ch.x_axis.delete = False
    ch.y_axis.delete = False
    ch.legend.position = "b"
    for axis, data, pct in ((ch.x_axis, xs, True), (ch.y_axis, ys, y_percent)):
        data = np.concatenate([np.asarray(d, dtype=float).ravel() for d in data])
        data = data[np.isfinite(data)]
        amin, amax, step = nice_axis(data.min(), data.max()) if data.size else (0, 1, 0.2)
        axis.scaling.min, axis.scaling.max, axis.majorUnit = amin, amax, step
        axis.number_format = axis_format(step, pct)
    if x_max is not None:
        ch.x_axis.scaling.max = float(x_max)
    ch.x_axis.axPos = "b"
    ch.x_axis.crosses = "min"  # the slip axis at the bottom, also below negative forces
    return ch


def series(ws, col_y, col_x, first, last, title, colour, dash):
    """A chart line of the rows ``first`` to ``last`` of two columns of ``ws``, 2.25 pt wide."""
    from openpyxl.chart import Reference, Series

    xs = Reference(ws, min_col=col_x, min_row=first, max_row=last)
    ys = Reference(ws, min_col=col_y, min_row=first, max_row=last)
    s = Series(ys, xs, title=title)
    s.marker.symbol = "none"
    s.smooth = False
    line = s.graphicalProperties.line
    line.solidFill = colour
    line.prstDash = dash
    line.width = 28575  # 2.25 pt
    return s


#: Chart size (height, width) [cm], and the layout of the Charts sheet: two charts side
#: by side, every chart row CHART_ROWS rows high, two chart rows to a printed page.
CHART_SIZE = (9.0, 16.0)


CHART_COLS = 10  #: columns of the default width per chart (16.9 cm)


CHART_ROWS = 19  #: rows of the default height per chart row (10 cm)


def chart_grid(ws, charts):
    """Anchor ``charts`` on ``ws`` two to a row; return the print area and the page breaks.

    Two chart rows to a page: a page break after every second one, a row above
    the next chart (a chart anchored on the first row of a page draws its
    frame on the page before).
    """
    for n, ch in enumerate(charts):
        r = 3 + CHART_ROWS * (n // 2)
        c = 1 + CHART_COLS * (n % 2)
        ws.add_chart(ch, f"{column_letter(c)}{r}")
    chart_rows = (len(charts) + 1) // 2
    last_row = 2 + CHART_ROWS * chart_rows
    breaks = [1 + CHART_ROWS * k for k in range(2, chart_rows, 2)]
    return f"A1:{column_letter(2 * CHART_COLS)}{last_row}", breaks
