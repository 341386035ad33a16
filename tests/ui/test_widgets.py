"""Tests of trackcalc.ui.widgets: slider changes, run without a kernel, update the plot in place.

Exact comparisons of floats here are of three kinds, each the same bits on any machine: a
value passed on without arithmetic (a slider's start, a case file or workbook read back,
every digit written); Python's own IEEE-754 arithmetic on a typed decimal (5.4 kPa is
5400.0 Pa, not 5400.000000000001: the point of those tests); and the explorer's results
against the same call (``sweep(case, models, slip)``, the explorer's own) in this process.
Numbers computed along another path are compared to a stated tolerance.
"""

import asyncio
import html
import warnings

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc.core.errors import SolverError
from trackcalc.ui import canvas as ui_canvas
from trackcalc.ui import explorer as ui_explorer
from trackcalc.ui import widgets as ui_widgets
from trackcalc.ui.controls import _decimals
from trackcalc.ui.explorer import STATIC_NOTE
from trackcalc.ui.plotting import (
    PERFORMANCE_QUANTITIES,
    contact_line_data,
    pressure_line_data,
    track_shape_data,
)
from trackcalc.ui.soil_widgets import SoilCurveExplorer
from trackcalc.ui.widgets import (
    DEFAULT_SLIP_POINTS,
    SLIDERS,
    ModelExplorer,
    ValueSlider,
)

MODELS = ["uniform", "trapezoidal"]


@pytest.fixture
def explorer():
    ex = ModelExplorer(trackcalc.default_case())
    yield ex
    ex.close()


def _assert_lines_show(ex, df):
    for (model, quantity), line in ex.lines.items():
        rows = df[df["model"] == model]
        expected = PERFORMANCE_QUANTITIES[quantity][2] * rows[quantity].to_numpy()
        np.testing.assert_allclose(line.get_ydata(), expected, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(line.get_xdata(), 100 * rows["slip"].to_numpy(), atol=1e-12)


def _snapshot(ex):
    return {k: np.array(line.get_ydata(), copy=True) for k, line in ex.lines.items()}


def test_starting_state(explorer):
    ex = explorer
    assert ex.case is ex.base_case
    assert set(ex.sliders) == {s.name for s in SLIDERS}
    assert len(ex.slip) == DEFAULT_SLIP_POINTS
    assert ex.slip[0] == 0.0 and ex.slip[-1] == pytest.approx(0.6)
    # the explorer's own call, sweep(case, models, slip), on the same case: bit-identical
    pd.testing.assert_frame_equal(ex.results, trackcalc.sweep(ex.case, MODELS, ex.slip))
    _assert_lines_show(ex, ex.results)
    assert "Starting case" in ex.status.value
    assert isinstance(ex.widget, widgets.Box)
    assert set(ex.lines) == {(m, q) for m in MODELS for q in PERFORMANCE_QUANTITIES}


@pytest.mark.parametrize("spec", SLIDERS, ids=lambda s: s.name)
def test_slider_ranges_and_descriptions(explorer, spec):
    slider = explorer.sliders[spec.name]
    assert slider.min <= spec.display_value(explorer.case) <= slider.max
    assert slider.value == spec.display_value(explorer.case)
    assert slider.description.endswith(f"[{spec.unit}]")
    assert slider.continuous_update


def test_setting_c_a_updates_case_and_lines_in_place(explorer):
    ex = explorer
    fig, axes = ex.figure, list(ex.figure.axes)
    line_ids = {k: id(v) for k, v in ex.lines.items()}
    before = ex.case
    ex.sliders["c_a"].value = 4.2
    assert ex.case is not before
    assert ex.case.soil.c_a == pytest.approx(4200.0, rel=1e-15)
    # the other parameters keep their exact values
    assert ex.case.soil.k_phi == before.soil.k_phi
    assert ex.case.vehicle == before.vehicle and ex.case.track == before.track
    expected = trackcalc.sweep(ex.case, MODELS, ex.slip)
    pd.testing.assert_frame_equal(ex.results, expected)  # the explorer's own call: exact
    _assert_lines_show(ex, expected)
    assert ex.figure is fig
    assert ex.figure.axes == axes
    assert {k: id(v) for k, v in ex.lines.items()} == line_ids
    assert "Changed from the starting case: adhesion c_a 2.69 → 4.20 kPa" in ex.status.value
    assert ex.changes() == ["soil.c_a from 2.69 to 4.20 kPa"]


@pytest.mark.parametrize("spec", SLIDERS, ids=lambda s: s.name)
def test_each_slider_sets_its_parameter_in_si(explorer, spec):
    slider = explorer.sliders[spec.name]
    value = slider.value + 0.3 * (slider.max - slider.value)
    slider.value = value
    shown = round(value, _decimals(spec.step))  # a move gives the decimal the slider shows
    assert explorer.controls[spec.name].value == shown
    got = getattr(getattr(explorer.case, spec.table), spec.key)
    assert got == pytest.approx(shown * spec.to_si, rel=1e-15)
    _assert_lines_show(explorer, trackcalc.sweep(explorer.case, MODELS, explorer.slip))


def test_axes_rescale_with_the_data(explorer):
    ax = explorer.lines["uniform", "tractive_effort_N"].axes
    top = ax.get_ylim()[1]
    explorer.sliders["weight"].value = 3 * explorer.sliders["weight"].value * 0.9
    assert ax.get_ylim()[1] > top


def test_invalid_combination_sets_status_and_keeps_plot(explorer):
    ex = explorer
    ex.sliders["k_c"].value = 0.0  # still valid: k_phi carries the soil
    valid_case, valid_results, shown = ex.case, ex.results, _snapshot(ex)
    ex.sliders["k_phi"].value = 0.0  # k_c/b + k_phi = 0: no such soil
    assert "Not updated" in ex.status.value
    assert "k_c/width + k_phi" in ex.status.value
    assert ex.case is valid_case and ex.results is valid_results
    for k, y in shown.items():  # not redrawn since the snapshot: the very same numbers
        np.testing.assert_array_equal(ex.lines[k].get_ydata(), y)
    ex.sliders["k_phi"].value = 1000.0  # valid again: the plot follows
    assert "Not updated" not in ex.status.value
    assert ex.case.soil.k_phi == pytest.approx(1.0e6)
    _assert_lines_show(ex, trackcalc.sweep(ex.case, MODELS, ex.slip))


def test_solver_error_is_shown_not_raised(explorer, monkeypatch):
    def failing_sweep(*args, **kwargs):
        raise SolverError("no weight-transfer equilibrium at slip = 0.3")

    shown = _snapshot(explorer)
    monkeypatch.setattr("trackcalc.ui.widgets.sweep", failing_sweep)
    explorer.sliders["drawbar_height"].value = 0.9
    assert "no weight-transfer equilibrium at slip = 0.3" in explorer.status.value
    assert explorer.case is explorer.base_case
    for k, y in shown.items():  # not redrawn since the snapshot: the very same numbers
        np.testing.assert_array_equal(explorer.lines[k].get_ydata(), y)


def test_error_text_is_escaped(explorer, monkeypatch):
    def failing_sweep(*args, **kwargs):
        raise SolverError("x < 0 & <b>")

    monkeypatch.setattr("trackcalc.ui.widgets.sweep", failing_sweep)
    explorer.sliders["n"].value = 0.8
    assert "x &lt; 0 &amp; &lt;b&gt;" in explorer.status.value


def test_warnings_go_to_the_status(explorer, monkeypatch):
    real_sweep = trackcalc.sweep

    def warning_sweep(*args, **kwargs):
        warnings.warn("sinkage beyond the small-sinkage range", UserWarning, stacklevel=2)
        return real_sweep(*args, **kwargs)

    monkeypatch.setattr("trackcalc.ui.widgets.sweep", warning_sweep)
    explorer.sliders["c_a"].value = 3.0  # no warning escapes (pytest turns them into errors)
    assert "sinkage beyond the small-sinkage range" in explorer.status.value
    assert explorer.case.soil.c_a == pytest.approx(3000.0)


def test_drive_limit_is_reported(explorer):
    explorer.sliders["pretension"].value = 0.5
    assert explorer.results["drive_limited"].any()
    assert "belt slips on the drive wheel from" in explorer.status.value
    assert explorer.belt_slip_bands  # and the curves shade where


def test_the_drive_controls_and_the_tight_share_enabled_only_for_locked():
    ex = ModelExplorer(trackcalc.default_case(), "uniform",
                       extra=("tensioner", "tight_share", "drive_friction", "wrap_angle"))
    try:
        assert isinstance(ex.choices["tensioner"], widgets.Dropdown)
        assert ex.choices["tensioner"].options == ("constant", "locked")
        assert ex.controls["tight_share"].disabled  # constant: a is not used
        assert not ex.belt_slip_bands and "belt slips" not in ex.status.value
        ex.choices["tensioner"].value = "locked"
        assert not ex.controls["tight_share"].disabled
        assert ex.case.track.tensioner == "locked"
        # the default case limits from about 1.8 % with a = 0.5: the status says where
        first = ex.results.loc[ex.results["drive_limited"], "slip"].min()
        assert 0.015 < first < 0.025
        assert f"belt slips on the drive wheel from {100 * first:.1f} % slip" in ex.status.value
        assert ex.belt_slip_bands
        ex.sliders["tight_share"].value = 0.2
        assert ex.case.track.tight_share == pytest.approx(0.2)
        ex.choices["tensioner"].value = "constant"
        assert ex.controls["tight_share"].disabled
        assert not ex.belt_slip_bands  # the bands follow the update
        ex.sliders["drive_friction"].value = 0.3
        ex.sliders["wrap_angle"].value = 120.0
        assert (ex.case.track.drive_friction, ex.case.track.wrap_angle) == (0.3, 120.0)
        ex.reset()
        assert ex.controls["tight_share"].disabled and ex.case.track.tensioner == "constant"
    finally:
        ex.close()


def test_slip_slider_moves_only_the_pressure_lines(explorer):
    ex = explorer
    results, shown = ex.results, _snapshot(ex)
    ex.slip_slider.value = 45.0
    assert ex.pressure_slip == pytest.approx(0.45)
    for model, line in ex.pressure_lines.items():
        x, p = pressure_line_data(ex.case, model, 0.45)
        # the explorer hands contact_line_data the profile it solved: another path than
        # pressure_line_data's own, so round-off (positions of about 1 m, some exactly 0)
        np.testing.assert_allclose(line.get_xdata(), x, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(line.get_ydata(), p, rtol=1e-12, atol=1e-12)
    assert "45.0 % slip" in ex.pressure_ax.get_title()
    assert ex.results is results
    for k, y in shown.items():  # not redrawn since the snapshot: the very same numbers
        np.testing.assert_array_equal(ex.lines[k].get_ydata(), y)


def test_parameter_change_redraws_pressure_at_chosen_slip(explorer):
    ex = explorer
    ex.slip_slider.value = 10.0
    ex.sliders["drawbar_height"].value = 2.5  # the trapezoid becomes a rear triangle
    x, p = pressure_line_data(ex.case, "trapezoidal", 0.1)
    line = ex.pressure_lines["trapezoidal"]
    # another path than the explorer's (which passes its solved profile): round-off, on
    # positions of about 1 m and pressures of about 10 kPa, some exactly 0
    np.testing.assert_allclose(line.get_xdata(), x, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(line.get_ydata(), p, rtol=1e-12, atol=1e-12)
    assert line.get_ydata()[0] == 0.0  # the unloaded front: a zero by construction
    assert ex.pressure_ax.get_ylim()[1] > np.max(p)


def test_reset_restores_the_case(explorer):
    ex = explorer
    ex.sliders["c_a"].value = 5.0
    ex.sliders["weight"].value = 30.0
    ex.reset_button.click()
    assert ex.case is ex.base_case
    assert all(ex.sliders[s.name].value == s.display_value(ex.base_case) for s in SLIDERS)
    _assert_lines_show(ex, trackcalc.sweep(ex.base_case, MODELS, ex.slip))


def test_figure_image_follows_the_plot(explorer):
    """Outside a kernel (and without ipympl) the figure is a PNG re-rendered on change."""
    view = explorer.views["performance"]
    assert isinstance(view, widgets.Image)
    before = view.value
    assert before[:8] == b"\x89PNG\r\n\x1a\n"
    explorer.sliders["delta"].value = 40.0
    assert view.value != before


def test_displays_as_its_widget(explorer):
    bundle = explorer._repr_mimebundle_()
    view = bundle["application/vnd.jupyter.widget-view+json"]
    assert view["model_id"] == explorer.widget.model_id


def test_options():
    ex = ModelExplorer(trackcalc.default_case(), models="uniform", slip=[0.0, 0.1, 0.3],
                       pressure_slip=0.9, continuous_update=False)
    try:
        assert set(ex.lines) == {("uniform", q) for q in PERFORMANCE_QUANTITIES}
        assert ex.slip_slider.max == pytest.approx(30.0)
        assert ex.slip_slider.value == pytest.approx(30.0)  # clipped to the sweep
        assert not ex.sliders["c_a"].continuous_update
        ex.sliders["K"].value = 10.0
        assert ex.case.soil.K == pytest.approx(0.01)
        _assert_lines_show(ex, trackcalc.sweep(ex.case, "uniform", [0.0, 0.1, 0.3]))
    finally:
        ex.close()


def test_close_releases_the_figures_and_widgets():
    before = plt.get_fignums()
    ex = ModelExplorer(trackcalc.default_case(), models="uniform")
    assert plt.get_fignums() == before  # not pyplot's: no plt.show() elsewhere shows them
    ex.close()
    assert ex.widget.comm is None and ex.sliders["c_a"].comm is None
    assert ex.views["performance"].comm is None


# ---------------------------------------------------------------------------
# Extra controls and panels (rigid and flexible tracks)
# ---------------------------------------------------------------------------

RIGID = ["uniform", "rigid"]
FLEXIBLE = ["uniform", "flexible"]
SLIPS = np.linspace(0.0, 0.6, 13)  # a short sweep keeps these tests quick


@pytest.fixture
def rigid_explorer():
    ex = ModelExplorer(trackcalc.default_case(), RIGID, slip=SLIPS, extra=("tilt", "sinkage"),
                       panels=("shape", "pressure", "shear"))
    yield ex
    ex.close()


@pytest.fixture
def flexible_explorer():
    ex = ModelExplorer(trackcalc.default_case(), FLEXIBLE, slip=SLIPS,
                       extra=("tilt", "exit_ratio", "sinkage", "exit_rule", "okello_C"),
                       panels=("shape", "pressure"))
    yield ex
    ex.close()


def _assert_panels_show(ex):
    slip = ex.pressure_slip
    for quantity, lines in (("pressure", ex.pressure_lines), ("shear_stress", ex.shear_lines)):
        for model, line in lines.items():
            d = contact_line_data(ex.case, model, slip)
            np.testing.assert_allclose(line.get_xdata(), d["x"], rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(line.get_ydata(), d[quantity], rtol=1e-7, atol=1e-9)
    if ex.shape_artists is not None:
        data = track_shape_data(ex.case, slip, model=ex.shape_model)
        wheel = ex.shape_artists.get(("true", "front_wheel"))
        if wheel is not None:
            assert wheel.center == pytest.approx(data["wheels"]["front"], rel=1e-9, abs=1e-12)
        track = ex.shape_artists["true", "track"]
        np.testing.assert_allclose(track.get_ydata(), data["track"][1], rtol=1e-7, atol=1e-10)


def test_extra_controls_and_panels_start_from_the_case(flexible_explorer):
    ex = flexible_explorer
    assert set(ex.sliders) == {s.name for s in SLIDERS} | {"tilt", "exit_ratio", "okello_C"}
    assert ex.tilt_auto.value and ex.sliders["tilt"].disabled  # the default tilt is "auto"
    assert ex.sliders["tilt"].value == 0.0
    assert ex.sliders["exit_ratio"].value == pytest.approx(1 / 3)
    assert ex.choices["sinkage"].value == "equilibrium"
    assert ex.choices["exit_rule"].value == "ratio"
    assert ex.case is ex.base_case and ex.case_from_sliders() is ex.base_case
    assert ex.shape_model == "flexible" and ex.shear_ax is None and ex.shear_lines == {}
    assert set(ex.pressure_lines) == set(FLEXIBLE)
    assert "the plots below" in ex.slip_slider.description
    _assert_lines_show(ex, trackcalc.sweep(ex.case, FLEXIBLE, SLIPS))
    _assert_panels_show(ex)
    assert "Starting case" in ex.status.value


def test_tilt_slider_and_auto_checkbox(rigid_explorer):
    ex = rigid_explorer
    ex.tilt_auto.value = False  # a fixed tilt, at the slider's 0 deg
    assert not ex.sliders["tilt"].disabled
    assert ex.case.track.tilt == 0.0
    ex.sliders["tilt"].value = 1.5
    assert ex.case.track.tilt == pytest.approx(1.5)
    expected = trackcalc.sweep(trackcalc.default_case().replace(track__tilt=1.5), RIGID, SLIPS)
    pd.testing.assert_frame_equal(ex.results, expected)  # the explorer's own call: exact
    assert np.allclose(ex.results.loc[ex.results.model == "rigid", "tilt_deg"], 1.5)
    assert "tilt angle β auto → 1.50 deg" in ex.status.value
    _assert_panels_show(ex)
    ex.tilt_auto.value = True  # back to the weight transfer
    assert ex.sliders["tilt"].disabled and ex.case.track.tilt is None
    # the explorer's own call on the starting case: exact
    pd.testing.assert_frame_equal(ex.results, trackcalc.sweep(ex.base_case, RIGID, SLIPS))


def test_fixed_tilt_case_starts_unticked():
    case = trackcalc.default_case().replace(track__tilt="0.5 deg")
    ex = ModelExplorer(case, "rigid", slip=SLIPS, extra=("tilt",), panels=())
    try:
        assert not ex.tilt_auto.value and ex.sliders["tilt"].value == pytest.approx(0.5)
        assert ex.case_from_sliders() is case
        ex.tilt_auto.value = True
        assert ex.case.track.tilt is None
        assert "tilt angle β 0.50 deg → auto" in ex.status.value
        ex.reset_button.click()
        assert ex.case is case and not ex.tilt_auto.value
    finally:
        ex.close()


def test_sinkage_toggle_reports_the_vertical_residual(rigid_explorer):
    ex = rigid_explorer
    ex.choices["sinkage"].value = "chapter"
    assert ex.case.track.sinkage == "chapter"
    # the explorer's own call: exact
    pd.testing.assert_frame_equal(ex.results, trackcalc.sweep(ex.case, RIGID, SLIPS))
    assert "sinkage equilibrium → chapter" in ex.status.value
    assert "out of balance" in ex.status.value
    _assert_panels_show(ex)
    assert "chapter sinkage" in ex.shape_artists.axes["true"].get_title()


def test_exit_ratio_and_rule(flexible_explorer):
    ex = flexible_explorer
    wheel = ex.shape_artists["true", "rear_wheel"]
    before = wheel.center
    ex.sliders["exit_ratio"].value = 0.5
    assert ex.case.track.exit_ratio == pytest.approx(0.5)
    row = ex.results[(ex.results.model == "flexible")].iloc[0]
    assert row["exit_angle_front_deg"] == pytest.approx(0.5 * row["entry_angle_front_deg"])
    assert ex.shape_artists["true", "rear_wheel"] is wheel and wheel.center != before
    _assert_panels_show(ex)
    ex.choices["exit_rule"].value = "okello"
    ex.sliders["okello_C"].value = 0.2
    assert ex.case.track.exit_rule == "okello" and ex.case.track.okello_C == pytest.approx(0.2)
    assert "exit-angle rule ratio → okello" in ex.status.value
    _assert_panels_show(ex)


def test_slip_slider_moves_the_shape_and_the_panels(flexible_explorer):
    ex = flexible_explorer
    results, shown = ex.results, _snapshot(ex)
    artists = dict(ex.shape_artists)
    ex.slip_slider.value = 45.0
    assert ex.results is results
    for k, y in shown.items():  # the slip slider does not touch the curves: the same numbers
        np.testing.assert_array_equal(ex.lines[k].get_ydata(), y)
    assert dict(ex.shape_artists) == artists
    assert "45.0 % slip" in ex.shape_artists.axes["true"].get_title()
    assert ex.pressure_ax.get_title() == "Contact pressure at 45.0 % slip"
    _assert_panels_show(ex)


def test_weight_moves_the_wheels(flexible_explorer):
    ex = flexible_explorer
    ex.sliders["weight"].value = 36.0
    row = trackcalc.sweep(ex.case, "flexible", [ex.pressure_slip]).iloc[0]
    r = ex.case.track.wheel_radius
    assert ex.shape_artists["true", "front_wheel"].center[1] == pytest.approx(
        r - row["front_sinkage_m"], rel=1e-9)
    _assert_panels_show(ex)


def test_a_real_solver_failure_is_shown(flexible_explorer):
    ex = flexible_explorer
    shown, centre = _snapshot(ex), ex.shape_artists["true", "front_wheel"].center
    # a tilt fixed at 10 deg: the wheel loads cannot balance, no flexible equilibrium
    ex.sliders["tilt"].value = 10.0
    ex.tilt_auto.value = False
    assert "Not updated" in ex.status.value and "no equilibrium" in ex.status.value
    assert ex.case is ex.base_case
    # the first move (tilt still auto) redrew the starting case, the shape from the sweep's
    # state rather than a solve of its own as when the panel was built: the same numbers to
    # round-off, not to the bit (0.286652811958365 against ...506 on an AVX2 machine)
    for k, y in shown.items():
        np.testing.assert_allclose(ex.lines[k].get_ydata(), y, rtol=1e-12, atol=1e-12)
    assert ex.shape_artists["true", "front_wheel"].center == pytest.approx(centre, rel=1e-12,
                                                                            abs=1e-12)
    ex.tilt_auto.value = True  # valid again
    assert "Not updated" not in ex.status.value
    assert ex.case.track.tilt is None


def test_panel_solver_error_is_shown_not_raised(flexible_explorer, monkeypatch):
    ex = flexible_explorer

    def failing_profile(*args, **kwargs):
        raise SolverError("flexible track: no equilibrium found at slip = 0.45")

    monkeypatch.setattr("trackcalc.ui.widgets.contact_solution", failing_profile)
    ex.sliders["c_a"].value = 3.0  # the sweep works, the panels do not: nothing changes
    assert "slip = 0.45" in ex.status.value
    assert ex.case is ex.base_case
    ex.slip_slider.value = 45.0
    assert "Not updated" in ex.status.value
    monkeypatch.undo()
    ex.slip_slider.value = 40.0  # the panels work again: the error is cleared
    assert "Not updated" not in ex.status.value
    assert ex.shape_artists.axes["true"].get_title().startswith("Flexible track at 40.0 %")


def test_slip_slider_keeps_an_error_of_the_last_update(flexible_explorer):
    ex = flexible_explorer
    ex.sliders["tilt"].value = 10.0
    ex.tilt_auto.value = False  # no equilibrium: the plots keep the base case
    ex.slip_slider.value = 30.0  # the panels of the base case move, the message stays
    assert "Not updated" in ex.status.value
    assert "30.0 % slip" in ex.pressure_ax.get_title()


def test_unexpected_errors_do_not_escape_a_callback(rigid_explorer, monkeypatch):
    def broken(*args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr("trackcalc.ui.widgets.track_shape_data", broken)
    rigid_explorer.sliders["c_a"].value = 3.0
    assert "unexpected ZeroDivisionError: a bug" in rigid_explorer.status.value
    rigid_explorer.slip_slider.value = 30.0
    assert "unexpected ZeroDivisionError" in rigid_explorer.status.value
    with pytest.raises(ZeroDivisionError):  # called directly, the method does raise
        rigid_explorer.update()


def test_reset_restores_every_control(flexible_explorer):
    ex = flexible_explorer
    ex.tilt_auto.value = False
    ex.sliders["tilt"].value = 0.5
    ex.sliders["exit_ratio"].value = 0.4
    ex.choices["sinkage"].value = "chapter"
    ex.reset_button.click()
    assert ex.case is ex.base_case
    assert ex.tilt_auto.value and ex.sliders["tilt"].disabled
    assert ex.choices["sinkage"].value == "equilibrium"
    assert ex.sliders["exit_ratio"].value == pytest.approx(1 / 3)
    _assert_panels_show(ex)


def test_rigid_shape_panel_without_wheels(rigid_explorer):
    ex = rigid_explorer
    assert ex.shape_model == "rigid"
    assert ("true", "front_wheel") not in ex.shape_artists
    assert set(ex.shear_lines) == set(RIGID)
    assert ex.shear_ax.get_title() == "Shear stress at 20.0 % slip"


def test_continuous_update_from_the_measured_cost(monkeypatch):
    case = trackcalc.default_case()
    monkeypatch.setattr("trackcalc.ui.widgets.CONTINUOUS_UPDATE_BUDGET_S", 0.0)
    ex = ModelExplorer(case, "uniform", slip=SLIPS)
    assert ex.update_cost_s > 0.0 and not ex.continuous_update
    assert not ex.sliders["c_a"].continuous_update and not ex.slip_slider.continuous_update
    ex.close()
    monkeypatch.setattr("trackcalc.ui.widgets.CONTINUOUS_UPDATE_BUDGET_S", float("inf"))
    ex = ModelExplorer(case, "uniform", slip=SLIPS)
    assert ex.continuous_update and ex.sliders["c_a"].continuous_update
    ex.close()
    ex = ModelExplorer(case, "uniform", slip=SLIPS, continuous_update=False)  # the caller decides
    assert not ex.sliders["n"].continuous_update
    ex.close()


@pytest.mark.parametrize("kwargs, match", [({"extra": ("slope",)}, "extra control 'slope'"),
                                            ({"panels": ("sinkage",)}, "panel 'sinkage'"),
                                            ({"shape_model": "uniform"}, "shape_model")])
def test_unknown_options(kwargs, match):
    with pytest.raises(trackcalc.InputError, match=match):
        ModelExplorer(trackcalc.default_case(), "uniform", slip=SLIPS, **kwargs)


def test_export_button_writes_the_current_state(explorer, tmp_path):
    from trackcalc.iotools.workbook_reader import read_case_from_workbook

    explorer.sliders["c_a"].value = 1.8  # kPa
    target = tmp_path / "state.xlsx"
    explorer.export_path.value = str(target)
    explorer.export_button.click()
    assert target.exists() and "Wrote" in explorer.export_status.value
    back = read_case_from_workbook(target)
    assert back.soil.c_a == pytest.approx(1800.0, rel=1e-12)
    # the workbook keeps every digit of each input and reads it back: exact
    assert back.soil == explorer.case.soil and back.vehicle == explorer.case.vehicle


def test_export_to_a_missing_folder_is_shown_not_raised(explorer, tmp_path):
    explorer.export_path.value = str(tmp_path / "no" / "such" / "book.xlsx")
    explorer.export_button.click()
    assert "Export failed" in explorer.export_status.value
    assert "does not exist" in explorer.export_status.value
    assert "Not updated" not in explorer.status.value  # not the bad-parameter message
    assert not (tmp_path / "no").exists()
    explorer.export_path.value = str(tmp_path / "book.xlsx")  # the next one works: cleared
    explorer.export_button.click()
    assert "Export failed" not in explorer.export_status.value
    assert "Wrote" in explorer.export_status.value


def test_export_says_writing_and_disables_the_button_until_done(explorer, tmp_path,
                                                                monkeypatch):
    real, seen = ui_widgets.write_workbook, {}

    def spy(*args, **kwargs):  # what the browser has been sent when the writing starts
        seen["status"] = explorer.export_status.value
        seen["disabled"] = explorer.export_button.disabled
        return real(*args, **kwargs)

    monkeypatch.setattr(ui_widgets, "write_workbook", spy)
    explorer.export_path.value = str(tmp_path / "book.xlsx")
    explorer.export_button.click()
    assert "Writing…" in seen["status"] and seen["disabled"] is True
    assert not explorer.export_button.disabled
    assert "Wrote the workbook" in explorer.export_status.value


def test_export_is_refused_while_the_controls_give_a_case_the_plots_cannot_show(
        explorer, tmp_path):
    ex = explorer
    ex.sliders["k_c"].value = 0.0
    ex.sliders["k_phi"].value = 0.0  # no such soil: the plots keep the last valid case
    assert "Not updated" in ex.status.value and "k_c/width + k_phi" in ex.error
    target = tmp_path / "book.xlsx"
    assert ex.export(target) is None and not target.exists()
    assert "Not exported" in ex.export_status.value
    assert "k_c/width + k_phi" in ex.export_status.value  # why
    assert "Wrote" not in ex.export_status.value and not list(tmp_path.iterdir())
    ex.sliders["k_phi"].value = 1000.0  # valid again: the export writes what is shown
    assert ex.error == ""
    out = ex.export(target)
    assert out == target and trackcalc.load_case(out).soil.k_phi == pytest.approx(1.0e6)


def test_a_panel_error_refuses_the_export_until_the_panels_work(flexible_explorer, tmp_path,
                                                               monkeypatch):
    ex = flexible_explorer

    def failing(*args, **kwargs):
        raise SolverError("flexible track: no equilibrium found at slip = 0.45")

    monkeypatch.setattr(ui_widgets, "contact_solution", failing)
    ex.slip_slider.value = 45.0
    assert "slip = 0.45" in ex.error and ex.export(tmp_path / "b.xlsx") is None
    monkeypatch.undo()
    ex.slip_slider.value = 40.0
    assert ex.error == "" and ex.export(tmp_path / "b.xlsx") == tmp_path / "b.xlsx"


def test_export_runs_a_waiting_update_from_the_browser_first(tmp_path):
    ex = ModelExplorer(trackcalc.default_case(), "uniform", slip=SLIPS)
    try:
        async def change_then_export():
            ex.sliders["c_a"].set_state({"value": 3.1})  # a comm message: the update waits
            assert ex.case is ex.base_case
            return ex.export(tmp_path / "book.xlsx")

        out = asyncio.run(change_then_export())
        assert trackcalc.load_case(out).soil.c_a == 3100.0  # the value the controls show
    finally:
        ex.close()


def test_soil_explorer_refuses_to_export_a_soil_it_cannot_draw(tmp_path):
    ex = SoilCurveExplorer(SOIL)
    try:
        ex.sliders["k_c"].value = -20.0  # k_c/b + k_phi <= 0 for the 50 mm plate
        ex.sliders["k_phi"].value = 0.0
        assert "Not updated" in ex.status.value and ex.error
        assert ex.export_toml(tmp_path / "s.toml") is None
        assert ex.export(tmp_path / "s.xlsx") is None
        assert "Not exported" in ex.export_status.value and not list(tmp_path.iterdir())
        ex.reset()
        assert ex.error == "" and ex.export_toml(tmp_path / "s.toml") == tmp_path / "s.toml"
    finally:
        ex.close()


def test_soil_explorer_disables_both_export_buttons_while_it_writes(tmp_path, monkeypatch):
    from trackcalc.ui import soil_widgets

    ex = SoilCurveExplorer(SOIL)
    real, seen = soil_widgets.write_workbook, {}

    def spy(*args, **kwargs):
        seen["buttons"] = (ex.export_button.disabled, ex.export_toml_button.disabled)
        seen["status"] = ex.export_status.value
        return real(*args, **kwargs)

    monkeypatch.setattr(soil_widgets, "write_workbook", spy)
    try:
        ex.export_path.value = str(tmp_path / "soil")
        ex.export_button.click()
        assert seen["buttons"] == (True, True) and "Writing…" in seen["status"]
        assert not ex.export_button.disabled and not ex.export_toml_button.disabled
        assert (tmp_path / "soil.xlsx").exists()
    finally:
        ex.close()


# ---------------------------------------------------------------------------
# The browser's echo, provenance, export, and what the browser sees
# ---------------------------------------------------------------------------

#: The explorers of notebooks 02, 03 and 04 (a short sweep keeps them quick).
NOTEBOOK_EXPLORERS = {
    "02": dict(models=MODELS),
    "03": dict(models=["uniform", "trapezoidal", "rigid"], extra=("tilt", "sinkage"),
               panels=("shape", "pressure")),
    "04": dict(models=["uniform", "trapezoidal", "flexible"],
               extra=("exit_ratio", "tilt", "sinkage"), panels=("shape", "pressure")),
}


def _echo(ex):
    """Do what the browser does on first display: send back each slider rounded to its step."""
    for slider in [*ex.sliders.values(), ex.slip_slider]:
        slider.value = round(slider.value / slider.step) * slider.step


def _inputs(path):
    """The Inputs sheet of a workbook: {key: (value, source)}, and the About sheet's rows."""
    from openpyxl import load_workbook

    wb = load_workbook(path)
    ws = wb["Inputs"]
    source = next(c.column for c in ws[6] if c.value == "source")  # by its header
    inputs = {ws.cell(r, 1).value: (ws.cell(r, 4).value, ws.cell(r, source).value)
              for r in range(7, ws.max_row + 1) if ws.cell(r, 1).value}
    about = {wb["About"].cell(r, 1).value: wb["About"].cell(r, 2).value
             for r in range(1, wb["About"].max_row + 1)}
    return inputs, about


@pytest.mark.parametrize("notebook", sorted(NOTEBOOK_EXPLORERS))
def test_the_browsers_rounding_changes_nothing(notebook, tmp_path):
    case = trackcalc.default_case()
    ex = ModelExplorer(case, slip=SLIPS, **NOTEBOOK_EXPLORERS[notebook])
    try:
        status, results = ex.status.value, ex.results
        untouched = tmp_path / "untouched.xlsx"
        assert ex.export(untouched) == untouched
        _echo(ex)
        assert ex.case is ex.base_case and ex.results is results
        assert ex.status.value == status and "Starting case" in status
        assert ex.pressure_slip == 0.2
        out = ex.export(tmp_path / "after_echo.xlsx")
        back = trackcalc.load_case(out)
        # the case's own k_c, exactly (not 5300.000000000001), which is 5.27 kN converted
        assert back.soil.k_c == case.soil.k_c == pytest.approx(5270.0, rel=1e-14)
        assert back.track.exit_ratio == case.track.exit_ratio  # 1/3, not 0.33
        assert back.soil == case.soil and back.vehicle == case.vehicle
        inputs, about = _inputs(out)
        assert inputs == _inputs(untouched)[0]
        assert not any("explorer" in str(src) for _v, src in inputs.values())
        assert "changed in the explorer" not in about
    finally:
        ex.close()


def test_the_flexible_explorer_shows_the_notebooks_drawbar_pull():
    """Notebook 04's explorer showed 12.10 kN (exit ratio 0.33) instead of 12.08 (1/3) at 60 %.

    The status line gives the pull at 20 % slip (issue 17): 10.45 kN with 0.33, 10.43 with 1/3.
    """
    ex = ModelExplorer(trackcalc.default_case(), **NOTEBOOK_EXPLORERS["04"])
    try:
        _echo(ex)
        assert "flexible 10.43 kN;" in ex.status.value
        assert ex.controls["exit_ratio"].value == 1 / 3
        assert ex.controls["exit_ratio"].box.value == "0.333333"
    finally:
        ex.close()


def test_a_move_takes_the_decimal_shown(explorer):
    ex = explorer
    ex.sliders["k_c"].value = 5.300000000000001 + 0.1  # one step up, as the browser sends it
    assert ex.controls["k_c"].value == 5.4
    assert ex.case.soil.k_c == 5400.0
    assert ex.controls["k_c"].box.value == "5.40"
    ex.sliders["k_c"].value = 5.3  # moved back by the user: 5.30, as shown
    assert ex.case.soil.k_c == 5300.0
    ex.reset_button.click()  # the case's own value again
    assert ex.case is ex.base_case and ex.controls["k_c"].value == 5.27
    ex.sliders["k_c"].value = 5.3  # and the browser's echo of the reset is no move
    assert ex.case is ex.base_case


def test_provenance_in_the_status_the_case_and_the_workbook(explorer, tmp_path):
    ex = explorer
    ex.sliders["c_a"].value = 3.5
    ex.sliders["weight"].value = 30.0
    assert ex.changes() == ["soil.c_a from 2.69 to 3.50 kPa",
                            "vehicle.weight from 24.0 to 30.0 kN"]
    assert ("Changed from the starting case: adhesion c_a 2.69 → 3.50 kPa; vehicle weight W "
            "24.0 → 30.0 kN") in ex.status.value
    assert ex.case.origin == ("<built-in default> | changed in the explorer: soil.c_a from 2.69 "
                              "to 3.50 kPa; vehicle.weight from 24.0 to 30.0 kN")
    inputs, about = _inputs(ex.export(tmp_path / "moved.xlsx"))
    assert inputs["soil.c_a"] == (3500.0, "built-in default case; changed in the explorer from "
                                  "2.69 to 3.50 kPa; see soil.source")
    assert inputs["vehicle.weight"][1] == ("built-in default case; changed in the explorer from "
                                           "24.0 to 30.0 kN")
    assert inputs["soil.k_c"][1] == "built-in default case; see soil.source"
    assert about["case"] == "<built-in default>"
    assert about["changed in the explorer"] == ("soil.c_a from 2.69 to 3.50 kPa; vehicle.weight "
                                                "from 24.0 to 30.0 kN")


def test_typed_values_beyond_the_range_widen_it(explorer):
    ex = explorer
    control = ex.controls["c_a"]
    assert ex.sliders["c_a"].max == 10.0
    control.box.value = "25"
    assert ex.case.soil.c_a == 25000.0 and ex.sliders["c_a"].max == 25.0
    assert ex.sliders["c_a"].value == 25.0 and control.box.value == "25.00"
    assert ("beyond the slider's range 0.00 to 10.00; the range now includes it"
            in html.unescape(ex.status.value))
    control.box.value = "2.6951"  # typed: taken exactly, though off the slider's step
    assert ex.case.soil.c_a == pytest.approx(2695.1, rel=1e-15)
    ex.sliders["c_a"].value = 2.7  # the browser's rounding of the typed value: no change
    assert ex.case.soil.c_a == pytest.approx(2695.1, rel=1e-15)
    control.box.value = "lots"
    assert "'lots' is not a number" in html.unescape(ex.status.value)
    assert ex.case.soil.c_a == pytest.approx(2695.1, rel=1e-15) and control.box.value == "2.6951"


def test_value_slider_echo_from_its_minimum():
    """The browser counts the steps from the slider's minimum; either rounding is an echo."""
    s = ValueSlider("K", "K [mm]", 24.8, 0.3, 100.0, 0.5, ".1f")
    s.slider.value = 24.8  # the value itself
    s.slider.value = 24.8 - 0.3 + 0.3  # float noise of the same value
    s.slider.value = 0.3 + round((24.8 - 0.3) / 0.5) * 0.5  # 24.8 from 0.3: on the grid
    s.slider.value = 25.0  # from 0
    assert not s.moved and s.value == 24.8
    s.slider.value = 25.3
    assert s.moved and s.value == 25.3


def test_a_burst_from_the_browser_gives_one_update_with_the_last_value():
    ex = ModelExplorer(trackcalc.default_case(), "uniform", slip=SLIPS)
    try:
        start = ex.update_count

        async def burst():
            for v in (2.8, 2.9, 3.0, 3.1):  # as comm messages: the property is locked
                ex.sliders["c_a"].set_state({"value": v})
            assert ex.update_count == start  # not yet: after the messages already waiting
            assert 'data-state="busy"' in ex.progress.value
            await asyncio.sleep(0.2)

        asyncio.run(burst())
        assert ex.update_count == start + 1
        assert ex.case.soil.c_a == 3100.0
        assert 'data-state="done"' in ex.progress.value
        assert f'data-count="{start + 1}"' in ex.progress.value
    finally:
        ex.close()


def test_small_steps_blit_and_big_ones_redraw(rigid_explorer):
    ex = rigid_explorer
    ex.sliders["k_c"].value = 5.4
    assert ex.last_redraw == {"performance": "blit", "panels": "blit"}
    ax = ex.lines["uniform", "tractive_effort_N"].axes
    top = ax.get_ylim()[1]
    ex.sliders["weight"].value = 60.0  # the curves leave their axes
    assert ex.last_redraw["performance"] == "full" and ax.get_ylim()[1] > top
    ex.slip_slider.value = 40.0  # the panels only
    assert ex.last_redraw["panels"] in ("blit", "full")
    assert "40.0 % slip" in ex.pressure_ax.get_title()


def test_export_never_overwrites_and_offers_a_download(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ex = ModelExplorer(trackcalc.default_case(), "uniform", slip=SLIPS, export_name="02_models")
    try:
        assert ex.export_path.value == "02_models.xlsx"
        first = ex.export()
        second = ex.export()
        assert first == tmp_path / "02_models.xlsx" and second == tmp_path / "02_models_2.xlsx"
        assert str(second) in ex.export_status.value
        assert 'download="02_models_2.xlsx"' in ex.export_status.value
        assert ('href="data:application/vnd.openxmlformats-officedocument.spreadsheetml.sheet;'
                'base64,') in ex.export_status.value
        ex.export_path.value = "other"  # no suffix: .xlsx is added
        assert ex.export() == tmp_path / "other.xlsx"
    finally:
        ex.close()


def test_running_the_cell_again_closes_the_old_explorer(monkeypatch):
    def make(name="cell"):
        return ModelExplorer(trackcalc.default_case(), "uniform", slip=SLIPS, export_name=name)

    monkeypatch.setattr(ui_explorer, "_execution", lambda: ("cell-a", 1))
    first, twin = make(), make()  # two in one run of a cell: both stay
    monkeypatch.setattr(ui_explorer, "_execution", lambda: ("cell-a", 2))
    second, other = make(), make("else")  # the cell again: the old ones go
    monkeypatch.setattr(ui_explorer, "_execution", lambda: ("cell-b", 3))
    elsewhere = make()  # another cell with the same name: both stay
    try:
        assert twin.widget.comm is None and twin.views["performance"].comm is None
        assert first.widget.comm is None
        assert second.widget.comm is not None and other.widget.comm is not None
        assert elsewhere.widget.comm is not None
        monkeypatch.setattr(ui_explorer, "_execution", lambda: ("", None))
        alone = make()  # plain Python: nothing is closed
        assert second.widget.comm is not None
        alone.close()
    finally:
        for ex in (first, second, other, elsewhere):
            ex.close()


def test_the_cell_shows_a_picture_where_there_are_no_widgets(explorer):
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"].startswith("ModelExplorer: Run the notebook")
    assert "VBox" not in bundle["text/plain"]
    assert STATIC_NOTE in bundle["text/html"]
    assert bundle["text/html"].count("<img src=\"data:image/png;base64,") == 2


def test_css_classes_for_a_browser_test(flexible_explorer):
    ex = flexible_explorer
    for name, control in ex.controls.items():
        assert f"trackcalc-slider-{name}" in control.slider._dom_classes
        assert f"trackcalc-value-{name}" in control.box._dom_classes
    assert "trackcalc-slider-slip" in ex.slip_slider._dom_classes
    assert "trackcalc-status" in ex.status._dom_classes
    assert "trackcalc-export" in ex.export_button._dom_classes
    assert "trackcalc-figure-performance" in ex.views["performance"]._dom_classes
    assert "trackcalc-figure-panels" in ex.views["panels"]._dom_classes
    assert "trackcalc-progress" in ex.progress._dom_classes


def test_labels_are_wide_enough_for_their_units(flexible_explorer):
    """0.5 em a character shows every label whole in Chromium (checked with a screenshot)."""
    for control in flexible_explorer.controls.values():
        width = float(control.slider.style.description_width.removesuffix("em"))
        assert width >= 0.5 * len(control.description) + 0.5


def test_without_ipympl_one_line_says_what_to_install(monkeypatch, capsys):
    monkeypatch.setattr(ui_canvas, "live_canvas_available", lambda: False)
    assert ui_canvas.use_interactive_backend() is False
    out = capsys.readouterr().out
    assert out.count("\n") == 1 and "pip install ipympl" in out


# ---------------------------------------------------------------------------
# The soil explorer (notebook 01)
# ---------------------------------------------------------------------------

SOIL = {"k_c": 5.27e3, "k_phi": 1515.04e3, "n": 0.7, "c_a": 2.69e3, "delta": 29.9, "K": 0.025}


def test_soil_explorer_echo_changes_nothing(tmp_path):
    from trackcalc.iotools.datafiles import sample_records
    from trackcalc.iotools.records import read_sinkage_csv

    sink = read_sinkage_csv(sample_records("sinkage"))
    soil = {**sink.fit().soil, "c_a": 2.69e3, "delta": 29.9, "K": 0.025}
    ex = SoilCurveExplorer(soil, sinkage=sink)
    try:
        status, rmse = ex.status.value, ex.rmse()
        _echo_soil(ex)
        # the echo is no move: the same values, and rmse() the same code on them (exact)
        assert ex.values == soil and ex.rmse() == rmse and ex.status.value == status
        assert "Starting values" in status
    finally:
        ex.close()


def _echo_soil(ex):
    for slider in ex.sliders.values():
        slider.value = round(slider.value / slider.step) * slider.step


def test_soil_explorer_exports_a_case_file_and_a_workbook(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ex = SoilCurveExplorer(SOIL, export_name="01_soil")
    try:
        _echo_soil(ex)
        ex.sliders["n"].value = 0.8
        assert "Changed: sinkage exponent n 0.70 → 0.80" in ex.status.value
        toml = ex.export_toml()
        assert toml == tmp_path / "01_soil.toml" and "download=\"01_soil.toml\"" in (
            ex.export_status.value)
        case = trackcalc.load_case(toml)
        assert case.soil.n == 0.8 and case.soil.k_c == 5270.0 and case.soil.K == 0.025  # given
        assert case.vehicle == trackcalc.default_case().vehicle
        assert "changed in the soil explorer from 0.70 to 0.80" in toml.read_text()
        book = ex.export()
        assert book == tmp_path / "01_soil.xlsx"
        inputs, about = _inputs(book)
        assert inputs["soil.n"][0] == 0.8
        assert "changed in the explorer from 0.70 to 0.80" in inputs["soil.n"][1]
        assert about["changed in the explorer"] == "soil.n from 0.70 to 0.80"
        assert ex.export_toml() == tmp_path / "01_soil_2.toml"
        ex.export_path.value = str(tmp_path / "missing" / "x")
        assert ex.export_toml() is None and "Export failed" in ex.export_status.value
    finally:
        ex.close()


def test_soil_explorer_blits_small_steps():
    ex = SoilCurveExplorer(SOIL)
    try:
        ex.sliders["K"].value = 25.5
        assert ex.last_redraw == {"soil": "blit"}
        assert ex.values["K"] == 0.0255
    finally:
        ex.close()


# --------------------------------------------------------------------------- shear law, speed


def test_soil_shear_sliders_act_on_c_and_phi():
    """[track] shear = "soil": the shear sliders are c and phi, labelled from the registry."""
    from trackcalc.core.parameters import parameter

    case = trackcalc.default_case().replace(track__shear="soil")
    ex = ModelExplorer(case)
    try:
        assert "c_a" not in ex.sliders and "delta" not in ex.sliders
        assert {"c", "phi"} <= set(ex.sliders) and "speed" not in ex.sliders
        for key in ("c", "phi"):
            p = parameter("soil", key)
            assert ex.sliders[key].description == f"{p.label} [{p.display_unit}]"
        assert ex.sliders["c"].value == pytest.approx(2.59, rel=1e-15)
        before = ex.case
        ex.sliders["c"].value = 4.0
        assert ex.case.soil.c == pytest.approx(4000.0, rel=1e-15)
        assert ex.case.soil.c_a == before.soil.c_a and ex.case.track.shear == "soil"
        expected = trackcalc.sweep(ex.case, MODELS, ex.slip)
        pd.testing.assert_frame_equal(ex.results, expected)  # the explorer's own call: exact
        assert not np.allclose(expected["tractive_effort_N"],
                               trackcalc.sweep(before, MODELS, ex.slip)["tractive_effort_N"])
        _assert_lines_show(ex, expected)
    finally:
        ex.close()


def test_wong_internal_resistance_brings_a_speed_slider():
    case = trackcalc.default_case().replace(track__internal_resistance_rule="wong",
                                            vehicle__speed="12 km/h")
    ex = ModelExplorer(case)
    try:
        assert ex.sliders["speed"].value == pytest.approx(12.0, rel=1e-14)
        assert ex.sliders["speed"].description == "travel speed V [km/h]"
        ex.sliders["speed"].value = 30.0
        assert ex.case.vehicle.speed == pytest.approx(30.0 / 3.6, rel=1e-15)
        R_in = (24e3 / 9.80665 / 1000) * (222 + 3 * 30.0)  # the vehicle's [N]
        np.testing.assert_allclose(ex.results["internal_resistance_N"], R_in, rtol=1e-13)
    finally:
        ex.close()
