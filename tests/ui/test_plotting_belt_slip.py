"""The performance plots' band where the belt slips on the drive wheel (issue 18).

The band is drawn from the sweep's ``belt_slip`` column: it spans exactly the slips with
``belt_slip`` > 0, on every panel, and follows an explorer's update.  Exact float equality
of the band's ends is right here: they are the sweep's slips times 100, copied.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc.ui.plotting import (
    BELT_SLIP_LABEL,
    belt_slip_runs,
    plot_performance,
    shade_belt_slip,
)


def _band_extent(patch):
    """(left, right) of an axvspan (a Rectangle) in data coordinates."""
    return float(patch.get_x()), float(patch.get_x() + patch.get_width())


def _band_height(patch):
    """Height of an axvspan in axes coordinates (1 for a full band)."""
    return float(patch.get_height())


def _limited_sweep():
    """The default case with a locked tensioner: the belt slips from about 2 % slip."""
    case = trackcalc.default_case().replace(track__tensioner="locked")
    return trackcalc.sweep(case, ["uniform", "trapezoidal"], np.linspace(0.0, 0.3, 31))


def test_runs_are_exactly_the_slips_with_belt_slip():
    df = pd.DataFrame({"model": "uniform", "slip": [0.0, 0.1, 0.2, 0.3, 0.4, 0.5],
                       "belt_slip": [0.0, 0.02, 0.0, 0.0, 0.1, 0.2]})
    assert belt_slip_runs(df, "uniform") == [(10.0, 10.0), (40.0, 50.0)]
    assert belt_slip_runs(df.drop(columns="belt_slip"), "uniform") == []
    assert belt_slip_runs(df.assign(belt_slip=0.0), "uniform") == []


def test_the_band_spans_exactly_the_slips_where_the_belt_slips():
    df = _limited_sweep()
    fig, axes, _ = plot_performance(df)
    bands = fig.belt_slip_bands
    runs = {}
    for model in ("uniform", "trapezoidal"):
        rows = df[df["model"] == model]
        slipping = 100.0 * rows.loc[rows["belt_slip"] > 0, "slip"].to_numpy()
        assert 0 < slipping.size < len(rows)
        # the belt slips from one slip on: one run, from the first to the last such slip
        runs[model] = belt_slip_runs(df, model)
        assert runs[model] == [(slipping.min(), slipping.max())]
    anywhere = 100.0 * np.unique(df.loc[df["belt_slip"] > 0, "slip"].to_numpy())
    # two models: a grey band over the slips where any belt slips, a strip per model on top
    assert len(bands) == 3 * 4
    full = [b for b in bands if _band_height(b) == pytest.approx(1.0)]
    strips = [b for b in bands if _band_height(b) < 0.1]
    assert len(full) == 4 and len(strips) == 8
    assert {_band_extent(b) for b in full} == {(anywhere.min(), anywhere.max())}
    assert {_band_extent(b) for b in strips} == {r for m in runs for r in runs[m]}
    labels = [b.get_label() for b in bands if not b.get_label().startswith("_")]
    assert labels == [BELT_SLIP_LABEL]
    legend = [t.get_text() for t in axes.flat[0].get_legend().get_texts()]
    assert BELT_SLIP_LABEL in legend
    plt.close(fig)


def test_no_band_where_the_belt_never_slips():
    df = trackcalc.sweep(trackcalc.default_case(), "uniform")
    assert not (df["belt_slip"] > 0).any()
    fig, _, _ = plot_performance(df)
    assert fig.belt_slip_bands == []
    plt.close(fig)


def test_one_model_has_the_plain_label_and_the_band_is_replaced_on_update():
    df = _limited_sweep()
    uniform = df[df["model"] == "uniform"]
    fig, axes, _ = plot_performance(uniform)
    assert [b.get_label() for b in fig.belt_slip_bands][0] == BELT_SLIP_LABEL
    new = shade_belt_slip(axes, uniform.assign(belt_slip=0.0), previous=fig.belt_slip_bands)
    assert new == []
    assert not any(p.get_label() == BELT_SLIP_LABEL for ax in axes.flat for p in ax.patches)
    plt.close(fig)


@pytest.mark.parametrize("n_models", [1, 2])
def test_plots_compute_nothing(n_models, monkeypatch):
    """The band comes from the column: a made-up belt_slip moves it, the physics does not."""
    df = trackcalc.sweep(trackcalc.default_case(), ["uniform", "trapezoidal"][:n_models],
                         [0.0, 0.1, 0.2, 0.3])
    df = df.assign(belt_slip=np.where(df["slip"] >= 0.2, 0.01, 0.0))
    fig, _, _ = plot_performance(df)
    assert {_band_extent(b) for b in fig.belt_slip_bands} == {(20.0, 30.0)}
    plt.close(fig)
