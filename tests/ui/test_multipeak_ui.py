"""The multi-peak model in the explorer, the app and the plots."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import trackcalc  # noqa: E402
from trackcalc.ui.app import build_app, explorer_options  # noqa: E402
from trackcalc.ui.plotting import pressure_line_data  # noqa: E402
from trackcalc.ui.widgets import ModelExplorer  # noqa: E402

pytest.importorskip("ipywidgets")


def test_explorer_has_a_road_wheels_slider_that_sets_a_whole_number():
    models = ["uniform", "multipeak"]
    ex = ModelExplorer(trackcalc.default_case(), models, **explorer_options(models))
    try:
        s = ex.sliders["road_wheels"]
        assert s.value == 2 and s.description == "road wheels n_w"
        s.value = 5
        assert ex.case.track.road_wheels == 5 and isinstance(ex.case.track.road_wheels, int)
        row = ex.results[(ex.results.model == "multipeak")].iloc[-1]
        ref = trackcalc.sweep(trackcalc.default_case().replace(track__road_wheels=5),
                              "multipeak", [row.slip]).iloc[0]
        assert row.drawbar_pull_N == pytest.approx(ref.drawbar_pull_N, rel=1e-12)
    finally:
        ex.close()


def test_app_ticks_the_model_on_and_brings_the_slider():
    app = build_app()
    try:
        assert not app.model_boxes["multipeak"].value
        app.model_boxes["multipeak"].value = True
        assert "multipeak" in app.explorer.models
        assert "road_wheels" in app.explorer.sliders
    finally:
        app.explorer.close()


def test_pressure_panel_draws_the_cosine():
    case = trackcalc.default_case().replace(track__road_wheels=3)
    x, p = pressure_line_data(case, "multipeak", 0.2)
    pbar = case.track_load / (case.track.width * case.track.contact_length) / 1e3  # kPa
    inside = (x > 0.05) & (x < 1.45)
    assert p.max() == pytest.approx(2 * pbar, rel=1e-12)  # the ends, under the wheels
    mid = np.interp([0.375, 0.75, 1.125], x[inside], p[inside])
    # 16 nodes or more per period: linear between them, within 3 % of the peak
    np.testing.assert_allclose(mid, [0.0, 2 * pbar, 0.0], atol=0.06 * pbar)
