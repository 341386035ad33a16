"""The Monte Carlo bands in files: a Bands sheet with a chart, and the bands as CSV.

:func:`write_bands_sheet` adds to a calculation workbook a sheet with the
bands of :class:`~trackcalc.analysis.uncertainty.Bands` (per model and slip:
mean, standard deviation and the 2.5, 50 and 97.5 % percentiles of the
drawbar pull, the tractive effort and the tractive efficiency; forces in
kN), the spread of the derived results (the largest pull, the best
efficiency and their slips), how the samples were drawn (each uncertain
value's sd in its display unit), and, on the Bands chart sheet, one chart per
model of its drawbar pull's median and 95 % band (two legend entries each).
The values are the Monte Carlo results, not formulas: a sampled study does
not recalculate in a spreadsheet.
:func:`bands_csv_text` is the whole band table, every numeric column, SI.
"""

from __future__ import annotations

import numpy as np

from ..analysis.uncertainty import STATISTICS, Bands
from ..core.parameters import parameter
from ..core.styles import model_hex
from ..core.version import __version__
from .sheetlayout import CHART_COLS, chart_grid, page_setup, scatter, series

__all__ = ["write_bands_sheet", "bands_csv_text", "BAND_COLUMNS"]

#: Columns of the Bands sheet: (result column, header, scale to the shown unit).
BAND_COLUMNS = (("drawbar_pull_N", "F_h [kN]", 1e-3),
                ("tractive_effort_N", "F_t [kN]", 1e-3),
                ("tractive_efficiency", "eta [%]", 100.0))

_STAT_TEXT = {"mean": "mean", "sd": "sd", "q025": "2.5 %", "q500": "median", "q975": "97.5 %"}


def bands_csv_text(bands: Bands) -> str:
    """The band table as CSV: ``#`` lines on the samples, then one row per model and slip.

    Columns ``model, slip, n_ok`` and, for every numeric result column R
    (SI: forces in N, ratios as fractions), ``R_mean, R_sd, R_q025,
    R_q500, R_q975``.

    Examples
    --------
    >>> import dataclasses
    >>> from trackcalc import default_case
    >>> from trackcalc.analysis.uncertainty import monte_carlo
    >>> from trackcalc.models.case import Uncertainty
    >>> case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
    ...     ("soil.c_a",), (200.0,), ((1.0,),)))
    >>> text = bands_csv_text(monte_carlo(case, "uniform", n=50, slip=[0.1, 0.2]))
    >>> text.splitlines()[2].split(",")[:5]
    ['model', 'slip', 'n_ok', 'tractive_effort_N_mean', 'tractive_effort_N_sd']
    """
    head = [f"# trackcalc {__version__}: Monte Carlo bands of {bands.case.origin}"]
    head += [f"# {line}" for line in bands.describe().splitlines()]
    return "\n".join(head) + "\n" + bands.table().to_csv(index=False, float_format="%.10g")


def write_bands_sheet(wb, bands: Bands, title: str = "Bands"):
    """Add the Bands sheet (tables and the drawbar pull's band chart) to an openpyxl workbook.

    Returns the new worksheet.
    """
    from openpyxl.styles import Alignment, Font

    ws = wb.create_sheet(title)
    bold = Font(bold=True)
    ws["A1"] = "Monte Carlo bands: how sure the results are"
    ws["A1"].font = Font(bold=True, size=13)
    lines = bands.describe().splitlines()
    unc = bands.case.uncertainty
    lines.append("uncertain values (mean = the case's value): " + ", ".join(
        f"{n} sd {_sd_text(n, s)}" for n, s in zip(unc.names, unc.sd, strict=True)))
    lines.append("values, not formulas: a sampled study does not recalculate in a "
                 "spreadsheet; trackcalc run --samples recomputes it")
    for k, text in enumerate(lines, start=2):
        ws.cell(k, 1, text)
    row = len(lines) + 3
    # derived results
    ws.cell(row, 1, "Derived results of each sampled curve").font = bold
    row += 1
    heads = ["model", "result", "unit"] + [_STAT_TEXT[s] for s in STATISTICS] + ["samples"]
    for c, h in enumerate(heads, start=1):
        ws.cell(row, c, h).font = bold
    der = bands.derived()
    result_width = max([13] + [len(str(r)) + 2 for r in der["result"]])  # no name cut off
    for rec in der.itertuples(index=False):
        row += 1
        scale, unit = (1e-3, "kN") if rec.unit == "N" else (100.0, "%")
        vals = [rec.model, rec.result, unit] + [getattr(rec, s) * scale for s in STATISTICS]
        for c, v in enumerate(vals + [rec.n_ok], start=1):
            cell = ws.cell(row, c, float(v) if isinstance(v, (float, np.floating)) else v)
            if c > 3 and c < len(heads):
                cell.number_format = "0.000"
    row += 2
    # the band table
    ws.cell(row, 1, "Bands against slip").font = bold
    row += 1
    heads = ["model", "slip i"] + [f"{h} {_STAT_TEXT[s]}" for _, h, _ in BAND_COLUMNS
                                     for s in STATISTICS]
    for c, h in enumerate(heads, start=1):
        cell = ws.cell(row, c, h)
        cell.font = bold
        cell.alignment = Alignment(wrap_text=True, vertical="top")
    header_row = row
    t = bands.table()
    blocks = {}
    for m in bands.models:
        part = t[t["model"] == m]
        first = row + 1
        for rec in part.to_dict("records"):
            row += 1
            ws.cell(row, 1, m)
            ws.cell(row, 2, float(rec["slip"])).number_format = "0.0%"  # as the Results sheet
            c = 3
            for col, _, scale in BAND_COLUMNS:
                for s in STATISTICS:
                    ws.cell(row, c, float(rec[f"{col}_{s}"]) * scale).number_format = "0.000"
                    c += 1
        blocks[m] = (first, row)
    for c in range(1, len(heads) + 1):
        ws.column_dimensions[ws.cell(header_row, c).column_letter].width = \
            result_width if c == 2 else 11 if c > 2 else 13
    ws.row_dimensions[header_row].height = 30
    # the charts: per model its drawbar pull's median and 95 % band, two legend entries
    from openpyxl.chart.legend import LegendEntry

    col_med = 3 + STATISTICS.index("q500")
    charts = []
    for n, (m, (first, last)) in enumerate(blocks.items()):
        part = t[t["model"] == m]
        xs = [part["slip"].to_numpy()]
        ys = [part[f"drawbar_pull_N_{s}"].to_numpy() / 1e3 for s in ("q025", "q975")]
        ch = scatter(f"{m}: drawbar pull F_h, median and 95 % band", "F_h [kN]", xs, ys)
        colour = model_hex(m, n)
        ch.series.append(series(ws, col_med, 2, first, last, "median", colour, "solid"))
        for s, label in (("q025", "95 % band (2.5 % and 97.5 %)"), ("q975", "97.5 %")):
            ser = series(ws, 3 + STATISTICS.index(s), 2, first, last, label, colour, "dash")
            ser.graphicalProperties.line.width = 12700  # 1 pt: the band's edges
            ch.series.append(ser)
        ch.legend.legendEntry = [LegendEntry(idx=2, delete=True)]  # one entry for the band
        ch.legend.position = "t"
        charts.append(ch)
    chart_ws = wb.create_sheet(f"{title} chart")
    area, breaks = chart_grid(chart_ws, charts)
    page_setup(chart_ws, area, row_breaks=breaks)
    last_col = ws.cell(1, max(len(heads), 2 * CHART_COLS // 2)).column_letter
    page_setup(ws, f"A1:{last_col}{row}", title_rows=f"{header_row}:{header_row}")
    return ws


def _sd_text(name: str, sd: float) -> str:
    """An uncertain value's sd in its display unit: ``0.2 kPa``, ``2 mm``."""
    table, _, key = name.partition(".")
    try:
        p = parameter(table, key)
    except KeyError:
        return f"{sd:.4g}"
    unit = "" if p.display_unit in ("", "-") else f" {p.display_unit}"
    return f"{p.to_display(float(sd)):.4g}{unit}"
