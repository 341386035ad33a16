"""Tests of trackcalc.ui.plotting: the plotted data are the sweep's, in display units."""

import io

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given, reject, settings
from hypothesis import strategies as st
from isolation import loaded_modules  # tests/isolation.py

import trackcalc
from trackcalc.equations.soil import (
    bekker_pressure,
    rubber_friction_limit,
    shear_stress_development,
)
from trackcalc.ui import plotting as ui_plotting
from trackcalc.ui.plotting import (
    MODEL_COLOURS,
    PERFORMANCE_QUANTITIES,
    contact_line_data,
    performance_data,
    plot_contact_distribution,
    plot_performance,
    plot_pressure_distribution,
    plot_shear_distribution,
    plot_track_shape,
    pressure_line_data,
    shear_line_data,
    track_shape_data,
    update_track_shape,
)

MODELS = ["uniform", "trapezoidal"]


@pytest.fixture
def df(case):  # case: the default case, from conftest.py
    return trackcalc.sweep(case, MODELS)


#: every figure a test draws is closed after it (tests/ui/conftest.py)
pytestmark = pytest.mark.usefixtures("close_figures")


def _integrals(x, p):
    """Exact integrals of a piecewise-linear p(x): (∫p dx, ∫x p dx) (Simpson per segment)."""
    dx = np.diff(x)
    xm, pm = 0.5 * (x[1:] + x[:-1]), 0.5 * (p[1:] + p[:-1])
    area = np.sum(dx * pm)
    moment = np.sum(dx / 6.0 * (x[:-1] * p[:-1] + 4.0 * xm * pm + x[1:] * p[1:]))
    return area, moment


def test_import_trackcalc_loads_no_plotting_library():
    loaded, _ = loaded_modules("import trackcalc", ("matplotlib", "ipywidgets", "IPython"),
                               check=True)
    assert loaded == []


def test_performance_lines_are_the_sweep_in_display_units(df):
    fig, axes, lines = plot_performance(df)
    assert axes.shape == (2, 2)
    assert set(lines) == {(m, q) for m in MODELS for q in PERFORMANCE_QUANTITIES}
    for (model, quantity), line in lines.items():
        rows = df[df["model"] == model]
        factor = PERFORMANCE_QUANTITIES[quantity][2]
        np.testing.assert_allclose(line.get_xdata(), 100 * rows["slip"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(line.get_ydata(), factor * rows[quantity], rtol=1e-12,
                                   atol=1e-12)
        assert line.axes.figure is fig
        assert line.get_label() == model


def test_performance_axes_order_labels_and_legend(df):
    fig, axes, lines = plot_performance(df)
    for ax, (quantity, (label, unit, _)) in zip(axes.flat, PERFORMANCE_QUANTITIES.items(),
                                                 strict=True):
        assert lines["uniform", quantity].axes is ax
        assert ax.get_ylabel() == f"{label} [{unit}]"
    for ax in axes[1]:
        assert ax.get_xlabel() == "Slip $i$ [%]"
    legend = axes[0, 0].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == MODELS
    # the same model has the same colour on every panel
    for model in MODELS:
        assert len({lines[model, q].get_color() for q in PERFORMANCE_QUANTITIES}) == 1


def test_performance_on_given_axes(df):
    fig, given_axes = plt.subplots(1, 4)
    out_fig, axes, lines = plot_performance(df[df["model"] == "uniform"], axes=given_axes)
    assert out_fig is fig
    assert list(axes.flat) == list(given_axes)
    assert len(lines) == 4
    for ax in given_axes:  # unshared axes each keep their slip label
        assert ax.get_xlabel() == "Slip $i$ [%]"


def test_performance_wrong_number_of_axes(df):
    _, given_axes = plt.subplots(1, 3)
    with pytest.raises(ValueError, match="4 Axes, got 3"):
        plot_performance(df, axes=given_axes)


def test_performance_data_unknown_model_and_quantity(df):
    with pytest.raises(KeyError, match="rigid"):
        performance_data(df, "rigid", "drawbar_pull_N")
    with pytest.raises(KeyError):
        performance_data(df, "uniform", "slip")


def test_uniform_pressure_is_flat(case):
    x, p = pressure_line_data(case, "uniform", 0.2)
    expected = case.track_load / (case.track.width * case.track.contact_length) / 1e3
    assert x[0] == 0.0 and x[-1] == case.track.contact_length
    np.testing.assert_allclose(p, expected, rtol=1e-12)


@pytest.mark.parametrize("height", [0.0, 0.4, 2.5])
@pytest.mark.parametrize("slip", [0.0, 0.05, 0.3])
def test_pressure_line_matches_the_sweep(case, height, slip):
    """Load, centre and end pressures of the drawn line are those the model solved."""
    c = case.replace(vehicle__drawbar_height=height)
    row = trackcalc.sweep(c, "trapezoidal", [slip]).iloc[0]
    x, p = pressure_line_data(c, "trapezoidal", slip)
    area, moment = _integrals(x, p * 1e3)
    # the polyline is exact for a straight-line pressure: round-off tolerances
    assert area * c.track.width == pytest.approx(c.track_load, rel=1e-10)
    assert moment / area == pytest.approx(row["centre_of_pressure_m"], rel=1e-10)
    assert p[0] * 1e3 == pytest.approx(row["front_pressure_Pa"], rel=1e-9, abs=1e-6)
    assert p[-1] * 1e3 == pytest.approx(row["rear_pressure_Pa"], rel=1e-9, abs=1e-6)
    unloaded = x < row["contact_start_m"]
    assert np.all(p[unloaded] == 0.0)
    assert np.all(np.diff(x) >= 0.0)


def test_partial_contact_draws_zero_over_the_front(case):
    c = case.replace(vehicle__drawbar_height=2.5)
    row = trackcalc.sweep(c, "trapezoidal", [0.3]).iloc[0]
    assert row["contact_start_m"] > 0.5  # a triangle at the rear: the test means something
    x, p = pressure_line_data(c, "trapezoidal", 0.3)
    assert x[0] == 0.0 and p[0] == 0.0 and p[1] == 0.0
    assert x[1] == pytest.approx(row["contact_start_m"], rel=1e-12)


def test_pressure_line_length_does_not_depend_on_slip(case):
    c = case.replace(vehicle__drawbar_height=2.5)
    sizes = {len(pressure_line_data(c, m, s)[0]) for m in MODELS for s in (0.0, 0.1, 0.6)}
    assert len(sizes) == 1


@settings(max_examples=30, deadline=None)
@given(height=st.floats(0.0, 3.0), slip=st.floats(0.0, 1.0), cg=st.floats(-0.5, 0.5))
def test_pressure_line_carries_the_load(height, slip, cg):
    c = trackcalc.default_case().replace(vehicle__drawbar_height=height, vehicle__cg_ahead=cg)
    try:
        x, p = pressure_line_data(c, "trapezoidal", slip)
    except trackcalc.SolverError:  # no equilibrium: the vehicle would tip (tested below)
        reject()
    area, _ = _integrals(x, p * 1e3)
    assert np.all(p >= 0.0)
    assert area * c.track.width == pytest.approx(c.track_load, rel=1e-9)


def test_pressure_line_of_a_tipping_vehicle_is_refused():
    # found by the property above: a high hitch, the centre of gravity far ahead and
    # the pull negative at zero slip move the centre of pressure out of the contact
    c = trackcalc.default_case().replace(vehicle__drawbar_height=2.0, vehicle__cg_ahead=0.5)
    with pytest.raises(trackcalc.SolverError, match="slip = 0: the centre of pressure would "
                       "leave the contact"):
        pressure_line_data(c, "trapezoidal", 0.0)


def test_plot_pressure_distribution(case):
    fig, ax, lines = plot_pressure_distribution(case, MODELS, 0.2)
    assert list(lines) == MODELS
    for model, line in lines.items():
        # the plot draws contact_line_data(case, model, slip), the call pressure_line_data
        # makes: the same numbers, exactly
        x, p = pressure_line_data(case, model, 0.2)
        np.testing.assert_array_equal(line.get_xdata(), x)
        np.testing.assert_array_equal(line.get_ydata(), p)
    assert ax.get_xlim() == (0.0, case.track.contact_length)
    assert ax.get_ylim()[0] == 0.0
    assert ax.get_ylim()[1] > max(np.max(line.get_ydata()) for line in lines.values())
    assert ax.get_ylabel() == "Contact pressure $p$ [kPa]"
    assert "20.0 % slip" in ax.get_title()
    assert ax.figure is fig


def test_plot_pressure_single_model_on_given_axes(case):
    fig, ax0 = plt.subplots()
    out_fig, ax, lines = plot_pressure_distribution(case, "trapezoidal", 0.1, ax=ax0)
    assert out_fig is fig and ax is ax0
    assert list(lines) == ["trapezoidal"]


# ---------------------------------------------------------------------------
# Stresses along the rigid and flexible tracks
# ---------------------------------------------------------------------------

WHEELED = ["rigid", "flexible"]


def _row(case, model, slip, sinkage=None):
    return trackcalc.sweep(case, model, [slip], sinkage=sinkage).iloc[0]


def test_model_colours_are_fixed_by_name(case):
    df = trackcalc.sweep(case, ["flexible", "uniform"], [0.0, 0.2])
    _, _, lines = plot_performance(df)
    assert lines["uniform", "drawbar_pull_N"].get_color() == MODEL_COLOURS["uniform"]
    assert lines["flexible", "drawbar_pull_N"].get_color() == MODEL_COLOURS["flexible"]
    renamed = df.assign(model=df["model"] + " (chapter)")
    _, _, lines = plot_performance(renamed)  # other labels take colours no model has
    colours = {line.get_color() for line in lines.values()}
    assert len(colours) == 2 and not colours & set(MODEL_COLOURS.values())


@pytest.mark.parametrize("model", MODELS + WHEELED)
def test_line_nodes_are_the_profile(case, model):
    """Between the added end points the lines are the nodes of contact_profile, in kPa."""
    prof = trackcalc.models.contact_profile(case, model, 0.2)
    d = contact_line_data(case, model, 0.2)
    again = contact_line_data(case, model, 0.2, profile=prof)
    # without a profile contact_line_data solves contact_profile(case, model, slip) itself,
    # the very call above: exact
    for key in ("x", "pressure", "shear_stress"):
        np.testing.assert_array_equal(d[key], again[key])
    inner = np.isin(d["x"], prof["x_m"].to_numpy())
    np.testing.assert_allclose(d["pressure"][inner], prof["pressure_Pa"] / 1e3, rtol=1e-15)
    np.testing.assert_allclose(d["shear_stress"][inner], prof["shear_stress_Pa"] / 1e3,
                               rtol=1e-15)
    assert np.all(d["pressure"] >= 0.0) and np.all(d["shear_stress"] >= 0.0)
    assert np.all(np.diff(d["x"]) >= -1e-12)
    assert d["pressure"][0] == 0.0 or model in MODELS  # drawn from zero at the entry
    assert d["pressure"][-1] == 0.0 or model in MODELS


def test_rigid_lines_end_at_the_solved_end_pressures(case):
    row = _row(case, "rigid", 0.2)
    d = contact_line_data(case, "rigid", 0.2)
    beta = np.radians(row["tilt_deg"])
    # the sinkage is linear along the plate: the extended ends are exact to round-off
    assert d["x"][0] == pytest.approx(0.0, abs=1e-15) and d["x"][-1] == pytest.approx(
        case.track.contact_length * np.cos(beta), rel=1e-12)
    assert 1e3 * d["pressure"][1] == pytest.approx(row["front_pressure_Pa"], rel=1e-9)
    assert 1e3 * d["pressure"][-2] == pytest.approx(row["rear_pressure_Pa"], rel=1e-9)
    assert d["shear_stress"][1] == 0.0  # no displacement yet at the first contact


def test_rigid_lifted_front_carries_nothing(case):
    c = case.replace(track__tilt=2.0)
    row = _row(c, "rigid", 0.2)
    assert row["partial_contact"]
    d = contact_line_data(c, "rigid", 0.2)
    start = row["contact_start_m"] * np.cos(np.radians(row["tilt_deg"]))
    assert d["x"][0] == 0.0 and d["pressure"][0] == 0.0
    assert d["x"][1] == pytest.approx(start, rel=1e-9)
    assert np.all(d["pressure"][d["x"] < start * (1 - 1e-9)] == 0.0)
    assert d["pressure"][2] == 0.0  # the plate enters at the surface


@pytest.mark.parametrize("sinkage", ["equilibrium", "chapter"])
def test_rigid_pressure_line_carries_the_vertical_force(case, sinkage):
    """b(∫p dx + tan β ∫τ dx) is the vertical force 4.10 (the load, in equilibrium)."""
    row = _row(case, "rigid", 0.2, sinkage)
    d = contact_line_data(case, "rigid", 0.2, sinkage=sinkage)
    b, beta = case.track.width, np.radians(row["tilt_deg"])
    area_p, _ = _integrals(d["x"], 1e3 * d["pressure"])
    area_t, _ = _integrals(d["x"], 1e3 * d["shear_stress"])
    vertical = b * (area_p + np.tan(beta) * area_t)
    # piecewise-linear rule over 64 graded nodes on a smooth z^0.7 profile: 1e-4
    assert vertical == pytest.approx(row["vertical_force_N"] / case.vehicle.tracks, rel=1e-4)


def test_flexible_lines_peak_under_the_wheels(case):
    row = _row(case, "flexible", 0.2)
    assert row["partial_contact"]  # the span lifts out of the soil: the test means something
    d = contact_line_data(case, "flexible", 0.2)
    x, p, tau = d["x"], d["pressure"], d["shear_stress"]
    lw = case.track.wheel_spacing
    assert x[0] < 0.0 and p[0] == 0.0 and p[1] == 0.0  # entry A, on the surface
    front, rear = x < 0.5 * lw, x >= 0.5 * lw
    assert abs(x[front][np.argmax(p[front])]) < 0.02  # under the front wheel centre
    assert abs(x[rear][np.argmax(p[rear])] - lw) < 0.02
    # node maximum of the model; the line adds only end points, which are lower
    assert 1e3 * p.max() == pytest.approx(row["peak_pressure_Pa"], rel=1e-12)
    lifted = np.linspace(0.3, 0.9, 7)  # the span is out of the soil: the lines are zero
    assert np.all(np.interp(lifted, x, p) == 0.0) and np.all(np.interp(lifted, x, tau) == 0.0)
    # where the span re-enters the soil the sinkage, hence the pressure, is zero
    k = np.flatnonzero((x > 0.5) & (p > 0))[0]
    assert p[k - 1] == 0.0 and x[k - 1] < x[k] and x[k - 2] == x[k - 1]
    exit_p = 1e3 * p[-2]
    s = case.soil
    assert exit_p == pytest.approx(
        bekker_pressure(row["exit_sinkage_m"], s.k_c, s.k_phi, s.n,
                                       case.track.width), rel=1e-4)  # straight extension on the arc


def test_flat_shear_line(case):
    x, tau = shear_line_data(case, "uniform", 0.2)
    x_p, _ = pressure_line_data(case, "uniform", 0.2)
    np.testing.assert_array_equal(x, x_p)  # both from the same contact_line_data call: exact
    s, p = case.soil, case.track_load / (case.track.width * case.track.contact_length)
    expected = shear_stress_development(
        rubber_friction_limit(p, s.c_a, s.delta), 0.2 * x[1:-1], s.K) / 1e3
    np.testing.assert_allclose(tau[2:-2], expected[1:-1], rtol=1e-12)
    assert tau[0] == tau[1] == 0.0 and tau[-1] == 0.0


def test_plot_shear_and_wheeled_axes(case):
    fig, ax, lines = plot_shear_distribution(case, MODELS + WHEELED, 0.2)
    assert list(lines) == MODELS + WHEELED
    x, tau = shear_line_data(case, "flexible", 0.2)
    # the line is drawn from the same contact_line_data call: exact
    np.testing.assert_array_equal(lines["flexible"].get_ydata(), tau)
    assert ax.get_xlim()[0] == pytest.approx(min(x))  # the flexible entry lies ahead of 0
    assert ax.get_title() == "Shear stress at 20.0 % slip"
    assert "front wheel centre" in ax.get_xlabel()
    assert ax.get_legend().get_title().get_text() == "model"


def test_plot_contact_distribution_unknown_quantity(case):
    with pytest.raises(KeyError):
        plot_contact_distribution(case, "uniform", 0.2, quantity="sinkage")


def test_sinkage_mode_reaches_the_lines(case):
    eq = contact_line_data(case, "flexible", 0.2, sinkage="equilibrium")
    ch = contact_line_data(case, "flexible", 0.2, sinkage="chapter")
    via_case = contact_line_data(case.replace(track__sinkage="chapter"), "flexible", 0.2)
    assert ch["pressure"].max() > 1.2 * eq["pressure"].max()  # 4.19 sinks the wheels deeper
    # the argument and the case's key choose the same solve: the same numbers to round-off
    # (1e-12 relative; atol in kPa for the lifted span's zeros)
    np.testing.assert_allclose(ch["pressure"], via_case["pressure"], rtol=1e-12, atol=1e-12)


# ---------------------------------------------------------------------------
# The track shape
# ---------------------------------------------------------------------------

def _distance_to_path(px, py, x, y):
    """Distance of each point (px, py) to the polyline (x, y)."""
    ax_, ay = x[:-1], y[:-1]
    dx, dy = np.diff(x), np.diff(y)
    t = ((px[:, None] - ax_) * dx + (py[:, None] - ay) * dy) / (dx**2 + dy**2)
    t = np.clip(t, 0.0, 1.0)
    return np.min(np.hypot(ax_ + t * dx - px[:, None], ay + t * dy - py[:, None]), axis=1)


def _circle_through(p1, p2, p3):
    """Centre and radius of the circle through three points."""
    (x1, y1), (x2, y2), (x3, y3) = p1, p2, p3
    a = np.array([[x2 - x1, y2 - y1], [x3 - x1, y3 - y1]], dtype=float)
    rhs = 0.5 * np.array([x2**2 - x1**2 + y2**2 - y1**2, x3**2 - x1**2 + y3**2 - y1**2])
    c = np.linalg.solve(a, rhs)
    return c, float(np.hypot(x1 - c[0], y1 - c[1]))


@pytest.mark.parametrize("sinkage", ["equilibrium", "chapter"])
def test_flexible_shape_geometry(case, sinkage):
    row = _row(case, "flexible", 0.2, sinkage)
    d = track_shape_data(case, 0.2, sinkage=sinkage)
    r, lw = case.track.wheel_radius, case.track.wheel_spacing
    (xf, yf), (xr, yr) = d["wheels"]["front"], d["wheels"]["rear"]
    # the wheels sit at their sinkages, one wheel spacing apart
    assert yf - r == pytest.approx(-row["front_sinkage_m"], abs=1e-15)
    assert yr - r == pytest.approx(-row["rear_sinkage_m"], abs=1e-15)
    assert np.hypot(xr - xf, yr - yf) == pytest.approx(lw, rel=1e-12)
    # A on the surface, C on the front wheel, F on the rear wheel, H at the exit sinkage
    A, C, F, H = (np.array(d["points"][k]) for k in "ACFH")
    assert A[1] == pytest.approx(0.0, abs=1e-12)
    assert np.hypot(*(C - (xf, yf))) == pytest.approx(r, rel=1e-12)
    assert np.hypot(*(F - (xr, yr))) == pytest.approx(r, rel=1e-12)
    assert H[1] == pytest.approx(-row["exit_sinkage_m"], abs=1e-12)
    # the span C-F is an arc of the model's radius, tangent to both wheels from outside
    tx, ty = d["track"]
    on_span = (tx > C[0] + 1e-9) & (tx < F[0] - 1e-9) & (ty < 0.5 * r)
    k = np.flatnonzero(on_span)
    centre, radius = _circle_through(C, (tx[k[len(k) // 2]], ty[k[len(k) // 2]]), F)
    assert radius == pytest.approx(row["span_radius_m"], rel=1e-6)
    assert np.hypot(*(centre - (xf, yf))) == pytest.approx(radius + r, rel=1e-9)
    assert np.hypot(*(centre - (xr, yr))) == pytest.approx(radius + r, rel=1e-9)
    assert centre[1] < 0.0  # the span arches upwards between the wheels
    # the closed path goes over the tops of the wheels (its last point is a copy of the first)
    assert tx[0] == tx[-1] and ty[0] == ty[-1]
    assert ty.max() == pytest.approx(max(yf, yr) + r, abs=1e-5)  # 241 points round a wheel
    # the profile nodes lie on the drawn path (sampling of the arcs: 3e-5 m)
    cx, cy = d["contact"]
    ok = np.isfinite(cx)
    assert np.isnan(cx).sum() == (1 if row["partial_contact"] else 0)
    assert np.max(_distance_to_path(cx[ok], cy[ok], tx, ty)) < 3e-5
    # the soil: undisturbed ahead, never above the surface, the rut behind
    sx, sy = d["soil"]
    assert np.all(sy <= 0.0)
    assert np.all(sy[sx < A[0]] == 0.0)
    assert sy[-1] == pytest.approx(-row["exit_sinkage_m"], abs=1e-12)
    assert d["depth"] == pytest.approx(max(row["max_sinkage_m"], row["rear_sinkage_m"]),
                                       rel=1e-3)


def test_rigid_shape_geometry(case):
    c = case.replace(track__tilt=2.0)
    row = _row(c, "rigid", 0.2)
    d = track_shape_data(c, 0.2, model="rigid")
    tx, ty = d["track"]
    L = c.track.contact_length
    assert np.hypot(tx[-1] - tx[0], ty[-1] - ty[0]) == pytest.approx(L, rel=1e-12)
    assert ty[0] == pytest.approx(-row["front_sinkage_m"], abs=1e-15)
    assert ty[-1] == pytest.approx(-row["rear_sinkage_m"], rel=1e-12)
    assert d["wheels"] == {} and d["points"] == {}
    cx, cy = d["contact"]
    assert np.max(_distance_to_path(cx, cy, tx, ty)) < 1e-12
    sx, sy = d["soil"]
    assert sy[-1] == pytest.approx(-row["rear_sinkage_m"], rel=1e-12)
    assert np.all(sy[sx < row["contact_start_m"] * 0.99] == 0.0)  # lifted front: no rut


def test_shape_only_for_the_wheeled_models(case):
    with pytest.raises(trackcalc.InputError, match="rigid and flexible"):
        track_shape_data(case, 0.2, model="uniform")


def test_plot_track_shape_to_scale(case, caplog):
    fig, axes, art = plot_track_shape(case, 0.2)
    assert len(axes) == 2 and art.views == ("true", "exaggerated")
    data = track_shape_data(case, 0.2)
    r = case.track.wheel_radius
    assert art["true", "front_wheel"].center == pytest.approx(data["wheels"]["front"])
    assert art["true", "front_wheel"].radius == r
    with caplog.at_level("WARNING", logger="matplotlib"):
        fig.canvas.draw()
    assert caplog.records == []  # no "Ignoring fixed y limits" from the fixed aspect
    true, ex = axes
    # true scale: one metre is as long up as across
    scale = true.transData.transform([[0, 0], [1, 1]])
    assert scale[1, 1] - scale[0, 1] == pytest.approx(scale[1, 0] - scale[0, 0], rel=1e-9)
    # the exaggerated view: heights in mm at the factor it states
    k = art.shown_exaggeration
    assert f"×{k:g}" in ex.get_ylabel() and "[mm]" in ex.get_ylabel()
    s = ex.transData.transform([[0, 0], [1, 1]])
    assert (s[1, 1] - s[0, 1]) / (s[1, 0] - s[0, 0]) == pytest.approx(k / 1e3, rel=1e-9)
    lo, hi = ex.get_ylim()
    assert lo < -1e3 * data["depth"] and hi > 0.0  # the contact and the rut are in view
    lo, hi = true.get_ylim()
    assert lo < -data["depth"] and hi > max(data["wheels"]["front"][1], data["wheels"]["rear"][
        1]) + 0.9 * r
    assert "true scale" in true.get_title()


def test_update_track_shape_moves_artists_in_place(case):
    fig, axes, art = plot_track_shape(case, 0.2)
    before = dict(art)
    heavy = case.replace(vehicle__weight=48e3)
    data = track_shape_data(heavy, 0.3, sinkage="chapter")
    update_track_shape(art, data)
    assert dict(art) == before  # the same artist objects
    assert art["true", "front_wheel"].center == pytest.approx(data["wheels"]["front"])
    assert art["true", "rear_wheel"].center == pytest.approx(data["wheels"]["rear"])
    # the artists take these arrays (heights x 1e3, the same one multiplication): exact
    np.testing.assert_array_equal(art["true", "track"].get_xdata(), data["track"][0])
    np.testing.assert_array_equal(art["exaggerated", "track"].get_ydata(), 1e3 * data["track"][1])
    np.testing.assert_array_equal(art["true", "soil"].get_ydata(), data["soil"][1])
    assert art["exaggerated", "H"].xy == pytest.approx(
        (data["points"]["H"][0], 1e3 * data["points"]["H"][1]))
    assert "30.0 % slip, chapter sinkage" in axes[0].get_title()
    assert axes[1].get_ylim()[0] < -1e3 * data["depth"]


def test_plot_track_shape_options(case):
    fig, ax0 = plt.subplots()
    out_fig, axes, art = plot_track_shape(case, 0.1, ax=ax0, model="rigid", views=["exaggerated"],
                                          exaggeration=20)
    assert out_fig is fig and axes == (ax0,)
    assert art.shown_exaggeration == 20.0 and "×20" in ax0.get_ylabel()
    assert ("exaggerated", "front_wheel") not in art
    assert "Rigid track at 10.0 % slip" in ax0.get_title()
    with pytest.raises(ValueError, match="views"):
        plot_track_shape(case, 0.1, ax=ax0)
    with pytest.raises(ValueError, match="unknown view"):
        plot_track_shape(case, 0.1, ax=ax0, views=["side"])


@pytest.mark.parametrize("value, expected", [(0.3, 1.0), (1.0, 1.0), (1.9, 1.0), (2.0, 2.0),
                                             (4.99, 2.0), (7.0, 5.0), (12.0, 10.0),
                                             (260.0, 200.0), (np.inf, 1.0)])
def test_nice_exaggeration(value, expected):
    assert ui_plotting.shape._nice_at_most(value) == expected


@pytest.mark.parametrize("view, factor", [("true", 1.0), ("exaggerated", None)])
def test_single_view_in_a_laid_out_figure(case, caplog, view, factor):
    """On an axes of its own the box shrinks to the aspect; matplotlib does not complain."""
    fig, ax = plt.subplots(figsize=(9, 3.5), layout="constrained")
    _, _, art = plot_track_shape(case, 0.2, ax=ax, views=[view], model="rigid")
    with caplog.at_level("WARNING", logger="matplotlib"):
        fig.canvas.draw()
    assert caplog.records == []
    k = art.shown_exaggeration if factor is None else factor
    unit = 1.0 if view == "true" else 1e-3  # metres per y unit
    s = ax.transData.transform([[0, 0], [1, 1]])
    assert (s[1, 1] - s[0, 1]) / (s[1, 0] - s[0, 0]) == pytest.approx(k * unit, rel=1e-6)


# --------------------------------------------------------------------------- bevameter plots


@pytest.fixture(scope="module")
def bevameter():
    from trackcalc.iotools.datafiles import sample_records
    from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv

    sinkage = read_sinkage_csv(sample_records("sinkage"))
    rubber = read_shear_csv(sample_records("shear-rubber"))
    steel = read_shear_csv(sample_records("shear-steel"))
    return {"sinkage": sinkage, "rubber": rubber, "steel": steel, "sink_fit": sinkage.fit(),
            "rubber_fit": rubber.fit(surface="rubber"), "steel_fit": steel.fit(surface="steel")}


def test_plot_sinkage_fit_draws_records_fit_and_band(bevameter):
    from trackcalc.ui.plotting import plot_sinkage_fit

    rec, fit = bevameter["sinkage"], bevameter["sink_fit"]
    fig, ax, art = plot_sinkage_fit(rec, fit)
    assert list(art) == rec.plates and ax.figure is fig
    for plate, a in art.items():
        sel = rec.plate == plate
        b = rec.width[sel][0]
        # the records themselves, scaled by the same one multiplication: exact
        np.testing.assert_array_equal(a["points"].get_xdata(), 1e3 * rec.sinkage[sel])
        np.testing.assert_array_equal(a["points"].get_ydata(), rec.pressure[sel] / 1e3)
        z = a["fit"].get_xdata() / 1e3
        np.testing.assert_allclose(z[[0, -1]], [0.002, 0.085], rtol=1e-12)  # 2.5 %..106.25 %
        np.testing.assert_allclose(a["fit"].get_ydata(), fit.joint.predict(z, b) / 1e3,
                                   rtol=1e-12)
        band = a["band"].get_paths()[0].vertices[:, 1]
        lo, hi = fit.joint.band(z, b)
        assert band.min() == pytest.approx(lo.min() / 1e3, rel=1e-9)
        assert band.max() == pytest.approx(hi.max() / 1e3, rel=1e-9)
        assert a["fit"].get_color() == a["points"].get_color()
    assert "band: 95 %" in ax.get_title() and ax.get_xlabel() == "sinkage z [mm]"
    # the joint fit itself, on given axes and sinkages
    _, ax2 = plt.subplots()
    _, out, art2 = plot_sinkage_fit(rec, fit.joint, ax=ax2, sinkage=[0.01, 0.02])
    assert out is ax2 and art2["A"]["fit"].get_xdata().tolist() == [10.0, 20.0]


def test_plot_sinkage_fit_needs_a_joint_fit(bevameter):
    from trackcalc.ui.plotting import plot_sinkage_fit

    rec = bevameter["sinkage"]
    with pytest.raises(trackcalc.InputError, match="no joint fit"):
        plot_sinkage_fit(rec, rec.fit(joint=False))


def test_plot_shear_fits_one_panel_per_surface(bevameter):
    from trackcalc.ui.plotting import SHEAR_SURFACE_TITLES, plot_shear_fits

    recs = [bevameter["rubber"], bevameter["steel"]]
    fits = [bevameter["rubber_fit"], bevameter["steel_fit"]]
    fig, axes, art = plot_shear_fits(recs, fits)
    assert len(axes) == 2 and all(ax.figure is fig for ax in axes)
    assert [ax.get_title() for ax in axes] == [SHEAR_SURFACE_TITLES["rubber"],
                                               SHEAR_SURFACE_TITLES["steel"]]
    assert axes[0].get_shared_y_axes().joined(axes[0], axes[1])
    assert sorted(art) == sorted((f.surface, k) for f in fits for k in f.records)
    rec, rf = recs[1], fits[1].records["p30"]
    a = art["steel", "p30"]
    sel = rec.record == "p30"
    np.testing.assert_array_equal(a["points"].get_ydata(), rec.shear_stress[sel] / 1e3)
    j = a["fit"].get_xdata() / 1e3
    assert j[0] == 0.0 and j[-1] == pytest.approx(0.155, rel=1e-12)
    np.testing.assert_allclose(a["fit"].get_ydata(), rf.fit.predict(j) / 1e3, rtol=1e-12)
    # one surface, not in a list; a mismatch is named
    _, axes1, art1 = plot_shear_fits(recs[0], fits[0])
    assert len(axes1) == 1 and {s for s, _ in art1} == {"rubber"}
    with pytest.raises(trackcalc.InputError, match="2 sets of records but 1 fits"):
        plot_shear_fits(recs, fits[:1])
    _, ax = plt.subplots()
    with pytest.raises(trackcalc.InputError, match="need 2 axes"):
        plot_shear_fits(recs, fits, axes=[ax])


def test_plot_coulomb_lines_are_the_chapters_equations(bevameter):
    from trackcalc.equations.soil import mohr_coulomb_shear_strength, rubber_friction_limit
    from trackcalc.iotools.terrain import table_4_1
    from trackcalc.ui.plotting import plot_coulomb_lines

    t = table_4_1()
    fits = [bevameter["steel_fit"], bevameter["rubber_fit"]]
    fig, ax, lines = plot_coulomb_lines(t, fits)
    for i, w in enumerate(t["water_content"].tolist()):
        p = lines[w, "soil"].get_xdata() * 1e3
        np.testing.assert_allclose(lines[w, "soil"].get_ydata(),
                                   mohr_coulomb_shear_strength(p, t["c"][i], t["phi"][i]) / 1e3)
        np.testing.assert_allclose(lines[w, "rubber"].get_ydata(),
                                   rubber_friction_limit(p, t["c_a"][i], t["delta"][i]) / 1e3)
        assert lines[w, "rubber"].get_linestyle() == "--"
        assert lines[w, "rubber"].get_color() == lines[w, "soil"].get_color()
    assert p[-1] == pytest.approx(45e3)  # 1.125 x the largest record's 40 kPa
    peaks = lines["rubber", "peaks"].get_ydata()
    np.testing.assert_allclose(peaks, [rf.fit["tau_max"] / 1e3
                                       for rf in bevameter["rubber_fit"].records.values()])
    np.testing.assert_allclose(lines["steel", "line"].get_ydata(),
                               bevameter["steel_fit"].line.predict(p) / 1e3)
    assert lines["steel", "line"].get_linestyle() == "-"
    _, _, table_only = plot_coulomb_lines(t, pressure=[0.0, 10e3])
    assert len(table_only) == 6 and table_only[10.9, "soil"].get_xdata().tolist() == [0.0, 10.0]


# ---------------------------------------------------------------------------
# Limits that hold while they suit the data, and the redraw that blits
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("shown, wanted, data, expected", [
    ((0.0, 10.0), (0.0, 9.5), (0.0, 9.0), (0.0, 10.0)),  # inside, fills: keep
    ((0.0, 10.0), (0.0, 10.6), (0.0, 10.1), (0.0, 10.6)),  # out at the top: follow
    ((0.0, 10.0), (-1.0, 9.0), (-0.5, 8.0), (-1.0, 9.0)),  # out at the bottom: follow
    ((0.0, 10.0), (0.0, 6.0), (0.0, 5.5), (0.0, 6.0)),  # fills less than 0.7: follow
    ((0.0, 1.5), (-2e-19, 1.5), (-2e-19, 1.5), (0.0, 1.5)),  # round-off on the edge: keep
])
def test_held_range(shown, wanted, data, expected):
    assert ui_plotting.held_range(shown, wanted, data) == expected


def test_follow_lines_keeps_the_ticks_for_small_changes():
    from trackcalc.ui.plotting import follow_lines

    fig, ax = plt.subplots()
    (line,) = ax.plot([0, 1, 2], [0.0, 5.0, 10.0])
    before = ax.get_ylim()
    line.set_ydata([0.0, 5.0, 10.2])  # within the margin
    assert not follow_lines(ax, [line]) and ax.get_ylim() == before
    line.set_ydata([0.0, 5.0, 13.0])  # above the top: the range follows, with the margin
    assert follow_lines(ax, [line]) and ax.get_ylim() == pytest.approx((-0.65, 13.65))
    line.set_ydata([1.0, 1.0, 1.0])  # a flat line gets a range around it
    assert follow_lines(ax, [line]) and ax.get_ylim() == pytest.approx((0.95, 1.05))
    plt.close(fig)


def test_set_pressure_limits_hold(case):
    fig, ax, lines = plot_contact_distribution(case, MODELS, 0.2)
    before = ax.get_xlim(), ax.get_ylim()
    heavier = case.replace(vehicle__weight=24.5e3)
    for model, line in lines.items():
        d = contact_line_data(heavier, model, 0.2)
        line.set_data(d["x"], d["pressure"])
    ui_plotting.set_pressure_limits(ax, lines.values(), hold=True)
    assert (ax.get_xlim(), ax.get_ylim()) == before
    ui_plotting.set_pressure_limits(ax, lines.values())  # without hold: exact fit
    assert ax.get_ylim()[1] > before[1][1]
    plt.close(fig)


def test_update_track_shape_hold_keeps_limits_and_exaggeration(case):
    fig, axes, art = plot_track_shape(case, 0.2)
    fig.canvas.draw()
    limits = [(ax.get_xlim(), ax.get_ylim()) for ax in axes]
    label, k = axes[1].get_ylabel(), art.shown_exaggeration
    data = track_shape_data(case.replace(soil__k_c=5.4e3), 0.2)
    update_track_shape(art, data, hold=True)
    fig.canvas.draw()
    assert [(ax.get_xlim(), ax.get_ylim()) for ax in axes] == limits
    assert axes[1].get_ylabel() == label and art.shown_exaggeration == k
    np.testing.assert_array_equal(art["exaggerated", "track"].get_ydata(), 1e3 * data["track"][1])
    deep = track_shape_data(case.replace(vehicle__weight=60e3), 0.2)
    update_track_shape(art, deep, hold=True)  # much deeper: the limits follow
    assert axes[1].get_ylim()[0] < limits[1][1][0]
    plt.close(fig)


def test_fast_redraw_blits_the_same_pixels_as_a_full_draw(case):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from trackcalc.ui.plotting import FastRedraw

    fig = Figure(figsize=(4, 3), dpi=50)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    (line,) = ax.plot([0, 1, 2], [0.0, 1.0, 0.5])
    ax.set_ylim(0, 2)
    fast = FastRedraw(fig, [line, ax.title])
    assert fast.redraw() == "full" and fast.counts == {"blit": 0, "full": 1}
    line.set_ydata([0.5, 1.5, 1.0])
    ax.set_title("moved")  # an animated title needs no full draw
    assert fast.redraw() == "blit"
    blitted = np.array(fig.canvas.buffer_rgba(), copy=True)
    fig.canvas.draw()  # a full draw of the same state
    np.testing.assert_array_equal(np.asarray(fig.canvas.buffer_rgba()), blitted)
    ax.set_xlabel("x")  # the background changed
    assert fast.redraw() == "full" and fast.counts["full"] == 3
    saved = fig.savefig(buf := io.BytesIO(), format="png")  # savefig draws everything itself
    assert saved is None and buf.getvalue()[:4] == b"\x89PNG" and fast.counts["full"] == 3
    assert fast.redraw() == "blit"  # and leaves the kept background alone
