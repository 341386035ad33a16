"""Tests of trackcalc.equations.performance: eqs. 4.33-4.35 and the net traction ratio.

The exact comparisons below are of one subtraction or division of whole numbers of newtons
whose result is a binary number (8800, 0.5, 0.25): IEEE 754 rounds these the same on
every machine.  The zeros of the efficiency are set, not computed.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trackcalc import InputError
from trackcalc.equations.performance import (
    drawbar_pull,
    net_traction_ratio,
    traction_coefficient,
    tractive_efficiency,
)

EPS = np.finfo(float).eps


def test_drawbar_pull_eq_4_33():
    # F_h = F_t - (R_e + R_i): whole newtons, so exact
    assert float(drawbar_pull(10e3, 1.2e3)) == 8.8e3
    Ft = np.array([0.0, 5e3, 16e3])
    np.testing.assert_array_equal(drawbar_pull(Ft, 40.0), Ft - 40.0)
    assert drawbar_pull(Ft, np.array([[0.0], [100.0]])).shape == (2, 3)


def test_traction_coefficients_eq_4_34():
    assert float(traction_coefficient(6e3, 12e3)) == 0.5
    assert float(net_traction_ratio(3e3, 12e3)) == 0.25
    F = np.array([-100.0, 0.0, 6e3])
    np.testing.assert_allclose(traction_coefficient(F, 24e3), F / 24e3, rtol=EPS)
    np.testing.assert_allclose(net_traction_ratio(F, 24e3), F / 24e3, rtol=EPS)
    assert traction_coefficient(F, np.array([[12e3], [24e3]])).shape == (2, 3)


@pytest.mark.parametrize("weight", [0.0, -1.0])
def test_coefficients_bad_weight(weight):
    with pytest.raises(InputError, match=r"^weight = "):
        traction_coefficient(6e3, weight)
    with pytest.raises(InputError, match=r"^weight = "):
        net_traction_ratio(3e3, weight)


@pytest.mark.parametrize("Fh, Ft, i", [(8e3, 10e3, 0.1), (1.0, 1e4, 0.5), (9.7e3, 1e4, 1e-6),
                                       (5e3, 5e3, 0.0)])
def test_efficiency_eq_4_35(Fh, Ft, i):
    # eta = F_h V / (2 T omega), T = F_t r / 2, V = r omega (1 - i)  ->  (F_h/F_t)(1 - i)
    r, omega = 0.3, 4.0
    T, V = Ft * r / 2, r * omega * (1 - i)
    assert float(tractive_efficiency(Fh, Ft, i)) == pytest.approx(Fh * V / (2 * T * omega),
                                                                 rel=4 * EPS)


def test_efficiency_zero_where_no_pull():
    Fh = np.array([-50.0, 0.0, -1e-12, 2e3])
    Ft = np.array([100.0, 100.0, 100.0, 4e3])
    # zeros by construction (atol=0 keeps them exact), 0.5 x 0.8 to round-off
    np.testing.assert_allclose(tractive_efficiency(Fh, Ft, 0.2), [0.0, 0.0, 0.0, 0.4],
                               rtol=4 * EPS, atol=0)
    # full slip: no travel, no useful power
    assert float(tractive_efficiency(2e3, 4e3, 1.0)) == 0.0


def test_efficiency_at_zero_slip_without_warning():
    # at i = 0 the thrust is 0 and the drawbar pull is -R: eta = 0, no 0/0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise"):
            eta = tractive_efficiency(np.array([-40.0, 0.0]), np.array([0.0, 0.0]), 0.0)
            assert float(tractive_efficiency(0.0, 0.0, 0.0)) == 0.0
    np.testing.assert_array_equal(eta, 0.0)


@settings(max_examples=80, deadline=None)
@given(Ft=st.floats(0.0, 1e5), R=st.floats(0.0, 1e4), i=st.floats(0.0, 1.0))
def test_efficiency_bounded(Ft, R, i):
    Fh = float(drawbar_pull(Ft, R))
    eta = float(tractive_efficiency(Fh, Ft, i))
    assert 0.0 <= eta <= 1.0 - i + 4 * EPS
    if Fh > 0:
        assert eta == pytest.approx(Fh / Ft * (1 - i), rel=4 * EPS)
    else:
        assert eta == 0.0


def test_efficiency_shapes():
    Ft = np.array([1e3, 2e3, 4e3])
    eta = tractive_efficiency(0.9 * Ft, Ft, np.array([[0.0], [0.1]]))
    assert eta.shape == (2, 3)
    np.testing.assert_allclose(eta, [[0.9] * 3, [0.81] * 3], rtol=4 * EPS)
    assert np.ndim(tractive_efficiency(1.0, 2.0, 0.1)) == 0


@pytest.mark.parametrize("slip", [-0.01, 1.01, float("nan")])
def test_efficiency_bad_slip(slip):
    with pytest.raises(InputError, match=r"^slip = "):
        tractive_efficiency(1e3, 2e3, slip)
