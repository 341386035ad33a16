"""The Monte Carlo band and convergence plots draw the numbers of the analysis (issue 12)."""

from __future__ import annotations

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
import pytest

from trackcalc import default_case
from trackcalc.analysis.uncertainty import (
    delta_method,
    monte_carlo,
    running_statistics,
)
from trackcalc.core.errors import InputError
from trackcalc.models.case import Uncertainty
from trackcalc.ui.plotting import plot_bands, plot_convergence

SLIPS = [0.05, 0.1, 0.2, 0.4]


@pytest.fixture(scope="module")
def bands():
    case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
        ("soil.c_a", "soil.K"), (300.0, 0.005), ((1.0, 0.0), (0.0, 1.0))))
    return monte_carlo(case, ["uniform", "trapezoidal"], n=200, seed=4, slip=SLIPS), \
        delta_method(case, ["uniform", "trapezoidal"], slip=SLIPS)


def test_the_band_is_the_percentiles_in_kn(bands):
    b, d = bands
    fig, ax, art = plot_bands(b, first_order=d)
    t = b.table()
    for m in ("uniform", "trapezoidal"):
        rows = t[t.model == m]
        np.testing.assert_allclose(art[m]["median"].get_xdata(), rows["slip"] * 100)
        np.testing.assert_allclose(art[m]["median"].get_ydata(),
                                   rows["drawbar_pull_N_q500"] / 1e3, rtol=1e-14)
        verts = art[m]["band"].get_paths()[0].vertices
        assert verts[:, 1].max() == pytest.approx(rows["drawbar_pull_N_q975"].max() / 1e3)
        assert verts[:, 1].min() == pytest.approx(rows["drawbar_pull_N_q025"].min() / 1e3)
    assert "[kN]" in ax.get_ylabel()
    assert any("first order" in t.get_text() for t in ax.get_legend().get_texts())
    plt.close(fig)


def test_efficiency_in_percent_and_a_bad_column(bands):
    b, _ = bands
    fig, ax, art = plot_bands(b, "tractive_efficiency")
    t = b.table()
    rows = t[t.model == "uniform"]
    np.testing.assert_allclose(art["uniform"]["mean"].get_ydata(),
                               rows["tractive_efficiency_mean"] * 100)
    assert "[%]" in ax.get_ylabel()
    plt.close(fig)
    with pytest.raises(InputError, match="plot_bands draws"):
        plot_bands(b, "sinkage")


def test_convergence_draws_the_running_statistics(bands):
    b, d = bands
    r = running_statistics(b.values["uniform"]["drawbar_pull_N"][:, 2])
    fig, ax, art = plot_convergence(r, exact=(d["drawbar_pull_N_mean"][2],
                                              d["drawbar_pull_N_sd"][2]))
    np.testing.assert_allclose(art["mean"].get_ydata(), r["mean"] / 1e3)
    np.testing.assert_allclose(art["sd"].get_ydata(), r["sd"] / 1e3)
    assert ax.get_xscale() == "log"
    plt.close(fig)
