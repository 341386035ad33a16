"""The Bands sheet of trackcalc.reports.bandsheet: charts one can read, names not cut off, sds
in display units (issue 17)."""

from __future__ import annotations

import dataclasses

import pytest
from openpyxl import Workbook

import trackcalc
from trackcalc.analysis.uncertainty import monte_carlo
from trackcalc.models.case import Uncertainty
from trackcalc.reports.bandsheet import write_bands_sheet

MODELS = ["uniform", "trapezoidal", "rigid"]


@pytest.fixture(scope="module")
def sheets():
    case = dataclasses.replace(trackcalc.default_case(), uncertainty=Uncertainty(
        ("soil.c_a", "soil.K"), (200.0, 0.002), ((1.0, 0.0), (0.0, 1.0))))
    bands = monte_carlo(case, MODELS, n=20, seed=1, slip=[0.0, 0.1, 0.2, 0.4])
    wb = Workbook()
    ws = write_bands_sheet(wb, bands)
    return bands, ws, wb["Bands chart"]


def test_one_chart_per_model_with_its_band_and_two_legend_entries(sheets):
    _, _, chart_ws = sheets
    charts = chart_ws._charts
    assert len(charts) == len(MODELS)
    for model, ch in zip(MODELS, charts, strict=True):
        assert ch.title.tx.rich.p[0].r[0].t.startswith(f"{model}: drawbar pull")
        assert [s.tx.v for s in ch.series] == ["median", "95 % band (2.5 % and 97.5 %)",
                                               "97.5 %"]
        # the band's two edges share one legend entry: two entries, over the plot
        assert [(e.idx, e.delete) for e in ch.legend.legendEntry] == [(2, True)]
        assert ch.legend.position == "t"
        colours = {s.graphicalProperties.line.solidFill.srgbClr for s in ch.series}
        assert len(colours) == 1  # the model's own colour, median and band


def test_result_names_fit_their_column(sheets):
    bands, ws, _ = sheets
    longest = max(len(r) for r in bands.derived()["result"])
    assert ws.column_dimensions["B"].width >= longest + 2


def test_uncertain_values_are_given_in_display_units(sheets):
    _, ws, _ = sheets
    (line,) = [c.value for c in ws["A"] if isinstance(c.value, str)
               and c.value.startswith("uncertain values")]
    assert line.endswith("soil.c_a sd 0.2 kPa, soil.K sd 2 mm")
