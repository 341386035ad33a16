"""Tests of the traction plots of trackcalc.ui.plotting: what is drawn is the comparison's data."""

import warnings
from types import SimpleNamespace

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import PathCollection, PolyCollection

import trackcalc
from trackcalc.analysis import calibrate_traction, compare_traction
from trackcalc.core.errors import InputError
from trackcalc.core.styles import MODEL_COLOURS
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.traction import read_traction_records
from trackcalc.ui.plotting import (
    SCATTER_LIMIT,
    binned_medians,
    model_linestyle,
    plot_calibration,
    plot_traction_comparison,
    plot_traction_residuals,
)

MODELS = ["uniform", "trapezoidal"]


#: every figure a test draws is closed after it (tests/ui/conftest.py)
pytestmark = pytest.mark.usefixtures("close_figures")


@pytest.fixture(scope="module")
def records():
    return read_traction_records(sample_records("traction"))


@pytest.fixture(scope="module")
def comparison(records):
    return compare_traction(trackcalc.default_case(), records, MODELS)


@pytest.fixture(scope="module")
def calibration(records):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the fit's warnings are calibrate.py's to test
        return calibrate_traction(trackcalc.default_case(), records, "trapezoidal",
                                  "K, internal_loss")


@pytest.fixture(scope="module")
def big_comparison():
    """35,000 synthetic points at two loads: any object with the records' attributes will do."""
    rng = np.random.default_rng(11)
    n = 35_000
    slip = rng.uniform(0.005, 0.4, n)
    weight = np.where(rng.random(n) < 0.5, 24e3, 30e3)
    pull = 16e3 * (1.0 - np.exp(-slip / 0.05)) * weight / 24e3 + rng.normal(0.0, 500.0, n)
    rec = SimpleNamespace(slip=slip, forces={"drawbar_pull": pull},
                          per_track={"drawbar_pull": False}, test=np.full(n, "big"),
                          line=np.arange(n) + 2, weight=weight, report=lambda: "35000 points")
    return compare_traction(trackcalc.default_case(), rec, MODELS)


def _median_bins(slip_pct, force_kn, bins):
    """Medians per bin computed independently of binned_medians: pandas.cut on the same edges."""
    edges = np.linspace(slip_pct.min(), slip_pct.max(), bins + 1)
    cut = pd.cut(slip_pct, edges, right=False, include_lowest=True)
    df = pd.DataFrame({"bin": cut, "slip": slip_pct, "force": force_kn})
    df.loc[slip_pct == slip_pct.max(), "bin"] = cut.categories[-1]  # the last bin is closed
    g = df.groupby("bin", observed=True)
    return g["slip"].median().to_numpy(), g["force"].median().to_numpy()


# ---------------------------------------------------------------------------
# binned_medians


def test_binned_medians_are_numpys_per_bin():
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 40, 500), rng.normal(10, 2, 500)
    b = binned_medians(x, y, bins=8)
    edges = np.linspace(x.min(), x.max(), 9)
    for k in range(8):
        sel = (x >= edges[k]) & ((x < edges[k + 1]) if k < 7 else (x <= edges[k + 1]))
        # binned_medians takes its median as the 50 % percentile, which interpolates between
        # the two middle values otherwise than np.median averages them: round-off.  The
        # rest are the very calls binned_medians makes on the same points: exact
        assert b["median"][k] == pytest.approx(np.median(y[sel]), rel=1e-12)
        assert b["x"][k] == np.median(x[sel])
        assert b["q25"][k] == np.percentile(y[sel], 25)
        assert b["q75"][k] == np.percentile(y[sel], 75)
        assert b["count"][k] == sel.sum()
    assert b["count"].sum() == x.size
    np.testing.assert_array_equal(b["edges"], edges)


def test_binned_medians_skip_empty_bins_and_check_input():
    b = binned_medians([0.0, 0.1, 9.9, 10.0], [1.0, 2.0, 3.0, 4.0], bins=10)
    assert b["count"].tolist() == [2, 2]
    with pytest.raises(InputError, match="bins"):
        binned_medians([1.0], [1.0], bins=0)
    with pytest.raises(InputError, match="same number"):
        binned_medians([1.0, 2.0], [1.0])


def test_model_linestyles_follow_the_workbook_dashes():
    assert [model_linestyle(m) for m in ("uniform", "trapezoidal", "rigid", "flexible")] == \
        ["-", "--", "-.", ":"]


# ---------------------------------------------------------------------------
# plot_traction_comparison


@pytest.mark.parametrize("quantity", ["drawbar_pull", "tractive_effort"])
def test_comparison_curves_are_the_comparisons_in_kn(comparison, quantity):
    fig, ax, art = plot_traction_comparison(comparison, quantity)
    curves = comparison.curves
    weights = sorted(curves["weight_N"].unique())
    assert sorted(art["curves"]) == sorted((m, w) for m in MODELS for w in weights)
    for (model, w), line in art["curves"].items():
        rows = curves[(curves.model == model) & (curves.weight_N == w)]
        # the comparison's own columns, scaled by the same one operation: exact
        np.testing.assert_array_equal(line.get_xdata(), rows["slip"].to_numpy() * 100)
        np.testing.assert_array_equal(line.get_ydata(), rows[f"{quantity}_N"].to_numpy() / 1e3)
        assert line.get_linestyle() == model_linestyle(model)
        assert f"W = {w / 1e3:g} kN" in line.get_label() and model in line.get_label()
    # the lightest load's curve has the model's own colour
    assert matplotlib.colors.same_color(art["curves"]["uniform", 24e3].get_color(),
                                        MODEL_COLOURS["uniform"])
    assert ax.get_ylabel().endswith("[kN]") and ax.get_xlabel() == "Slip $i$ [%]"
    assert "measured" in ax.get_title()


def test_few_points_are_a_scatter_of_the_measured_values(comparison):
    fig, ax, art = plot_traction_comparison(comparison)
    assert art["density"] is None and art["colorbar"] is None
    pts = comparison.points[comparison.points.quantity == "drawbar_pull"]
    assert len(pts) <= SCATTER_LIMIT
    assert not any(type(c).__name__ == "PolyCollection" for c in ax.collections)  # no hexbin
    total = 0
    for w, sc in art["points"].items():
        assert isinstance(sc, PathCollection)
        sel = pts[pts.weight_N == w]
        np.testing.assert_allclose(sc.get_offsets(),
                                   np.column_stack([sel.slip * 100, sel.measured_N / 1e3]),
                                   rtol=1e-15)
        total += len(sel)
    assert total == len(pts)


def test_many_points_are_a_hexbin_with_points_per_cell(big_comparison):
    fig, ax, art = plot_traction_comparison(big_comparison)
    assert art["points"] == {}
    hb = art["density"]
    assert isinstance(hb, PolyCollection)
    # every point is counted in one cell
    assert hb.get_array().sum() == len(big_comparison.points)
    assert "points per cell" in art["colorbar"].ax.get_xlabel()
    # no point drawn one by one: no scatter collection of 35,000 offsets
    assert all(len(c.get_offsets()) < 35_000 for c in ax.collections if c is not hb)


def test_the_limit_decides_scatter_or_hexbin(comparison):
    n = int((comparison.points.quantity == "drawbar_pull").sum())
    _, _, below = plot_traction_comparison(comparison, scatter_limit=n)
    _, _, above = plot_traction_comparison(comparison, scatter_limit=n - 1)
    assert below["density"] is None and above["density"] is not None


@pytest.mark.parametrize("fixture", ["comparison", "big_comparison"])
def test_binned_medians_per_weight_are_numpys(request, fixture):
    cmp = request.getfixturevalue(fixture)
    bins = 12
    fig, ax, art = plot_traction_comparison(cmp, bins=bins)
    pts = cmp.points[cmp.points.quantity == "drawbar_pull"]
    for w, container in art["medians"].items():
        sel = pts[pts.weight_N == w]
        x, med = _median_bins(sel.slip.to_numpy() * 100, sel.measured_N.to_numpy() / 1e3, bins)
        data_line = container.lines[0]
        np.testing.assert_allclose(data_line.get_xdata(), x, rtol=1e-12)
        np.testing.assert_allclose(data_line.get_ydata(), med, rtol=1e-12)
        b = art["bins"][w]
        assert b["count"].sum() == len(sel)
        # the error bars span the quartiles
        seg = container.lines[2][0].get_segments()
        np.testing.assert_allclose([s[0][1] for s in seg], b["q25"], rtol=1e-12)
        np.testing.assert_allclose([s[1][1] for s in seg], b["q75"], rtol=1e-12)


def test_comparison_on_given_axes_and_bad_quantity(comparison):
    fig, axes = plt.subplots(1, 2)
    out_fig, out_ax, _ = plot_traction_comparison(comparison, ax=axes[1])
    assert out_fig is fig and out_ax is axes[1] and len(axes[0].lines) == 0
    with pytest.raises(InputError, match="unknown quantity"):
        plot_traction_comparison(comparison, "thrust")


def test_a_quantity_the_records_lack_is_refused(records):
    only_pull = SimpleNamespace(slip=records.slip,
                                forces={"drawbar_pull": records.forces["drawbar_pull"]},
                                per_track={"drawbar_pull": False}, test=records.test,
                                line=records.line, weight=records.weight)
    cmp = compare_traction(trackcalc.default_case(), only_pull, "uniform")
    with pytest.raises(InputError, match="no tractive effort"):
        plot_traction_comparison(cmp, "tractive_effort")


def test_legend_is_outside_the_data(comparison):
    fig, ax, _ = plot_traction_comparison(comparison)
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= ax.get_window_extent().x1  # to the right of the axes
    assert legend.x1 <= fig.bbox.x1 + 1  # and not cut off


# ---------------------------------------------------------------------------
# plot_traction_residuals


def test_residuals_are_measured_minus_model_in_kn(comparison):
    fig, ax, art = plot_traction_residuals(comparison, bins=10)
    assert art["zero"].get_ydata() == [0.0, 0.0]
    assert "measured − model [kN]" in ax.get_ylabel()
    pts = comparison.points[comparison.points.quantity == "drawbar_pull"]
    for model in MODELS:
        resid_kn = (pts.measured_N - pts[f"{model}_N"]).to_numpy() / 1e3
        x, med = _median_bins(pts.slip.to_numpy() * 100, resid_kn, 10)
        line = art[model]["median"]
        np.testing.assert_allclose(line.get_xdata(), x, rtol=1e-12)
        np.testing.assert_allclose(line.get_ydata(), med, rtol=1e-9)
        assert matplotlib.colors.same_color(line.get_color(), MODEL_COLOURS[model])
        # few points: the raw residuals drawn faint
        raw = art[model]["points"]
        assert raw is not None and raw.get_alpha() < 0.5
        np.testing.assert_allclose(raw.get_offsets()[:, 1], resid_kn, rtol=1e-12)


def test_many_residuals_are_not_drawn_one_by_one(big_comparison):
    fig, ax, art = plot_traction_residuals(big_comparison)
    assert all(art[m]["points"] is None for m in MODELS)
    assert art["uniform"]["bins"]["count"].sum() == len(big_comparison.points)


# ---------------------------------------------------------------------------
# plot_calibration


def test_calibration_draws_start_dashed_and_calibrated_solid(calibration):
    fig, (ax_rec, ax_res), art = plot_calibration(calibration)
    assert len(fig.axes) == 2
    for which, style, cmp in (("start", "--", calibration.start),
                              ("calibrated", "-", calibration.calibrated)):
        curves = cmp.curves
        assert sorted(art[which]) == [24e3, 30e3]
        for w, line in art[which].items():
            rows = curves[curves.weight_N == w]
            assert line.get_linestyle() == style
            # the comparison's own columns, scaled by the same one operation: exact
            np.testing.assert_array_equal(line.get_ydata(), rows["drawbar_pull_N"] / 1e3)
            np.testing.assert_array_equal(line.get_xdata(), rows["slip"] * 100)
    # the calibrated curve meets the medians better than the starting one
    assert (np.abs(art["residuals"]["calibrated"]["bins"]["median"]).mean()
            < np.abs(art["residuals"]["start"]["bins"]["median"]).mean())
    assert art["zero"].get_ydata() == [0.0, 0.0]
    assert "measured − model [kN]" in ax_res.get_ylabel()
    labels = [t.get_text() for t in ax_res.get_legend().get_texts()]
    assert labels[0].startswith("start: K = 25 mm, internal_loss = 0.03")
    assert labels[1].startswith("calibrated: K = 40.1")


def test_calibration_on_given_axes(calibration):
    fig, axes = plt.subplots(2, 1)
    out_fig, out_axes, _ = plot_calibration(calibration, "tractive_effort", axes=axes)
    assert out_fig is fig and list(out_axes) == list(axes)
    with pytest.raises(InputError, match="2 axes"):
        plot_calibration(calibration, axes=[axes[0]])
