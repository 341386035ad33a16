"""Tests of trackcalc.equations.drive: the friction-drive limit (eq. 4.32, corrected) and R_i."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trackcalc import InputError
from trackcalc.equations.drive import friction_drive_limit, internal_resistance

EPS = np.finfo(float).eps


@pytest.mark.parametrize("T0", [0.0, 500.0, 2500.0, 1e5])
@pytest.mark.parametrize("mu", [0.05, 0.3, 0.5, 1.2])
def test_drive_limit_euler_eytelwein(T0, mu):
    # T_t = T_0 exp(mu theta), theta = pi for a half wrap: F = T_0 (exp(mu pi) - 1)
    expected = T0 * (math.exp(mu * math.pi) - 1)
    # exp(x) - 1 written naively loses ~eps/x relative for small mu pi
    rel = 4 * EPS * (1 + 1 / (mu * math.pi))
    assert float(friction_drive_limit(T0, mu)) == pytest.approx(expected, rel=rel, abs=0)
    # 180 deg is the default wrap: the same call, exact
    assert float(friction_drive_limit(T0, mu, 180.0)) == float(friction_drive_limit(T0, mu))


def test_drive_limit_default_case_value():
    # 2.5 kN pre-tension, mu = 0.5 (default case): 2500 (e^(pi/2) - 1)
    assert float(friction_drive_limit(2500.0, 0.5)) == pytest.approx(
        2500.0 * (math.exp(math.pi / 2) - 1), rel=4 * EPS)


@pytest.mark.parametrize("wrap", [30.0, 90.0, 270.0, 360.0])
def test_drive_limit_wrap_angle(wrap):
    theta = math.radians(wrap)
    assert float(friction_drive_limit(1e3, 0.4, wrap)) == pytest.approx(
        1e3 * math.expm1(0.4 * theta), rel=4 * EPS)


def test_drive_limit_limits():
    # small mu theta: F -> T0 mu theta, with full relative precision (expm1)
    assert float(friction_drive_limit(1e3, 1e-12)) == pytest.approx(1e3 * 1e-12 * math.pi,
                                                                     rel=1e-11)
    assert float(friction_drive_limit(0.0, 0.5)) == 0.0


@settings(max_examples=60, deadline=None)
@given(T0=st.floats(0, 1e5), mu1=st.floats(1e-3, 2.0), mu2=st.floats(1e-3, 2.0),
       wrap=st.floats(1.0, 360.0))
def test_drive_limit_monotone(T0, mu1, mu2, wrap):
    lo, hi = sorted((mu1, mu2))
    a = float(friction_drive_limit(T0, lo, wrap))
    b = float(friction_drive_limit(T0, hi, wrap))
    assert 0.0 <= a <= b
    assert float(friction_drive_limit(T0, hi, min(wrap, 180.0))) <= float(
        friction_drive_limit(T0, hi, max(wrap, 180.0)))


def test_drive_shapes():
    T0 = np.array([[1e3], [2e3]])
    mu = np.array([0.2, 0.4, 0.6])
    out = friction_drive_limit(T0, mu)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out[1], 2e3 * np.expm1(mu * np.pi), rtol=4 * EPS)
    assert np.ndim(friction_drive_limit(1e3, 0.5)) == 0


@pytest.mark.parametrize("args, name", [
    ((-1.0, 0.5), "pretension"),
    ((1e3, 0.0), "drive_friction"), ((1e3, -0.1), "drive_friction"),
    ((1e3, 0.5, 0.0), "wrap_angle"), ((1e3, 0.5, 361.0), "wrap_angle"),
    ((float("inf"), 0.5), "pretension"),
])
def test_drive_limit_bad_inputs(args, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        friction_drive_limit(*args)


# ---------------------------------------------------------------- internal resistance

def test_internal_resistance_is_three_percent():
    # section 4.6: R_i = 0.03 F_t
    Ft = np.array([0.0, 1e3, 8.45e3])
    np.testing.assert_allclose(internal_resistance(Ft), 0.03 * Ft, rtol=2 * EPS)
    assert float(internal_resistance(1e4, 0.05)) == pytest.approx(500.0, rel=2 * EPS)
    assert float(internal_resistance(1e4, 0.0)) == 0.0
    assert internal_resistance(Ft, np.array([[0.0], [0.03]])).shape == (2, 3)


@pytest.mark.parametrize("fraction", [-0.01, 1.0, 1.5])
def test_internal_resistance_bad_fraction(fraction):
    with pytest.raises(InputError, match=r"^internal_loss = "):
        internal_resistance(1e4, fraction)
