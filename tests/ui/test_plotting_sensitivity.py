"""Tests of the sensitivity plots of trackcalc.ui.plotting: what is drawn is the study's data."""

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
import pytest

import trackcalc
from trackcalc.analysis.sensitivity import SensitivityWarning, one_at_a_time, sobol_indices
from trackcalc.core.errors import InputError
from trackcalc.models.case import Uncertainty
from trackcalc.ui.plotting import plot_sobol, plot_tornado

#: every figure a test draws is closed after it (tests/ui/conftest.py)
pytestmark = pytest.mark.usefixtures("close_figures")


@pytest.fixture(scope="module")
def case():
    return dataclasses.replace(trackcalc.default_case(), uncertainty=Uncertainty(
        ("soil.c_a", "soil.delta", "soil.K"), (300.0, 1.0, 0.03),
        ((1.0, -0.9, 0.0), (-0.9, 1.0, 0.0), (0.0, 0.0, 1.0))))


@pytest.fixture(scope="module")
def oat(case):
    return one_at_a_time(case, "uniform", [0.2, 0.4], names="c_a, delta, K, internal_loss")


@pytest.fixture(scope="module")
def indices(case):
    with pytest.warns(SensitivityWarning):
        return sobol_indices(case, "uniform", 0.2, names="c_a, delta, K, internal_loss", n=64)


def test_tornado_bars_are_the_swings(oat):
    fig, ax, art = plot_tornado(oat, slip=0.4)
    rows = oat.table[oat.table["slip"] == 0.4]
    assert art["keys"] == rows["name"].tolist()
    base = rows["base_result"].iloc[0] / 1e3
    assert art["base"].get_xdata()[0] == pytest.approx(base)
    y = [bar.get_y() + bar.get_height() / 2 for bar in art["low"]]
    assert y == sorted(y, reverse=True)  # the largest swing on top
    for bar, lo in zip(art["low"], rows["low_result"], strict=True):
        assert bar.get_x() == pytest.approx(base)
        assert bar.get_x() + bar.get_width() == pytest.approx(lo / 1e3, rel=1e-12)
    ends = [b.get_x() + b.get_width() for b in art["high"]]
    np.testing.assert_allclose(ends, rows["high_result"] / 1e3, rtol=1e-12)
    assert "[kN]" in ax.get_xlabel()


def test_tornado_marks_a_step_at_the_edge(oat):
    _, ax, _ = plot_tornado(oat, slip=0.2)  # K: 25 mm - 30 mm stops at 0
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert any("0 mm*" in t for t in labels)
    assert any("valid range's edge" in t.get_text() for t in ax.texts)


def test_tornado_takes_the_table_and_needs_a_slip_of_several(oat):
    with pytest.raises(InputError, match="give slip="):
        plot_tornado(oat)
    with pytest.raises(InputError, match="no slip 0.3"):
        plot_tornado(oat, slip=0.3)
    one = oat.table[oat.table["slip"] == 0.2]
    _, ax, art = plot_tornado(one)
    assert len(art["low"]) == 4


def test_sobol_bars_and_whiskers_are_the_indices(indices):
    fig, ax, art = plot_sobol(indices)
    t = indices.table
    assert art["keys"] == t["name"].tolist()
    # the bars are drawn with the table's numbers as their widths: exact
    np.testing.assert_array_equal([b.get_width() for b in art["ST"]], t["ST"])
    np.testing.assert_array_equal([b.get_width() for b in art["S1"]], t["S1"])
    segments = art["ST_whiskers"].lines[2][0].get_segments()
    for seg, lo, hi, st in zip(segments, t["ST_lo"], t["ST_hi"], t["ST"], strict=True):
        assert seg[0][0] == pytest.approx(min(lo, st)) and seg[1][0] == pytest.approx(hi)
    assert "correlations are ignored" in ax.get_title()
    assert ax.get_xlim()[1] >= 1.0


def test_plots_save(oat, indices, tmp_path):
    fig, axes = plt.subplots(1, 2, figsize=(16, 5), layout="constrained")
    plot_tornado(oat, ax=axes[0], slip=0.2)
    plot_sobol(indices, ax=axes[1])
    fig.savefig(tmp_path / "s.png", dpi=60)
    assert (tmp_path / "s.png").stat().st_size > 1000


def test_titles_say_how_the_keys_were_moved(oat, indices):
    _, ax, _ = plot_tornado(oat, slip=0.2)  # the case's sds, and internal_loss without one
    assert "±1 sd or ±10 %" in ax.get_title()
    plain = trackcalc.default_case()  # no uncertainty at all: +-10 % of every value
    ten = one_at_a_time(plain, "uniform", 0.2, names="K, c_a")
    _, ax, _ = plot_tornado(ten)
    assert "one key at a time, ±10 %" in ax.get_title() and "sd" not in ax.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["key at −10 % (left value)", "key at +10 % (right value)"]
    sd_only = one_at_a_time(oat_case_with_sds(), "uniform", 0.2)
    _, ax, _ = plot_tornado(sd_only)
    assert "one key at a time, ±1 sd\n" in ax.get_title()
    s = sobol_indices(plain, "uniform", 0.2, names="K, c_a", n=8)
    _, ax, _ = plot_sobol(s)
    title = ax.get_title()
    assert "95 % intervals" in title
    assert "each key's sd = 10 % of its value / 1.96 (±10 % as a 95 % interval)" in title


def oat_case_with_sds():
    return dataclasses.replace(trackcalc.default_case(), uncertainty=Uncertainty(
        ("soil.c_a", "soil.K"), (300.0, 0.003), ((1.0, 0.0), (0.0, 1.0))))


def test_tornado_says_where_the_drive_limits_the_thrust():
    case = trackcalc.default_case().replace(track__pretension="1.8 kN")
    _, ax, _ = plot_tornado(one_at_a_time(case, "uniform", 0.2, names="c_a, pretension"))
    assert any("the drive limits the thrust at this slip: the soil's keys cannot move it"
               in t.get_text() for t in ax.texts)
    _, ax, _ = plot_tornado(one_at_a_time(trackcalc.default_case(), "uniform", 0.2,
                                          names="c_a"))
    assert not any("drive limits" in t.get_text() for t in ax.texts)
