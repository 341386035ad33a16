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


# --------------------------------------------------------------------------- the tensioner
# (issue 18) friction_drive_limit's tight share a: 0 holds the slack side at T_0 (a constant
# force tensioner, eq. 4.32), a > 0 locks the wheel centres and holds the loop's mean tension.

from scipy.integrate import quad  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

from trackcalc.equations.drive import (  # noqa: E402
    belt_slip,
    required_pretension,
    tight_share_estimate,
)


@pytest.mark.parametrize("mu", [0.05, 0.3, 0.5, 1.2])
@pytest.mark.parametrize("a", [0.1, 0.25, 0.5, 0.8])
def test_locked_limit_holds_the_mean_tension(mu, a):
    # independent: find the slack side T_2 at which a share a of the loop at T_1 = E T_2 and
    # the rest at T_2 average to T_0, by a bracketed root; the drive passes T_1 - T_2
    T0, E = 2500.0, math.exp(mu * math.pi)
    T2 = brentq(lambda t2: a * E * t2 + (1 - a) * t2 - T0, 0.0, T0, xtol=1e-14, rtol=1e-15)
    assert float(friction_drive_limit(T0, mu, tight_share=a)) == pytest.approx(
        T2 * (E - 1), rel=1e-12)


def test_constant_tensioner_is_a_zero_share_bit_for_bit():
    # a = 0 takes the constant branch, the same expression as before issue 18: exact
    mu = np.linspace(0.05, 2.0, 40)
    np.testing.assert_array_equal(friction_drive_limit(2500.0, mu, 180.0, 0.0),
                                  2500.0 * np.expm1(mu * np.radians(180.0)))


@pytest.mark.parametrize("mu", [0.05, 0.5, 1.5])
def test_half_share_is_the_two_span_belt(mu):
    # a = 1/2: F = 2 T_0 tanh(mu theta / 2), the classic belt drive with fixed centres
    assert float(friction_drive_limit(2500.0, mu, tight_share=0.5)) == pytest.approx(
        2 * 2500.0 * math.tanh(mu * math.pi / 2), rel=1e-13)


def test_locked_limit_is_below_the_constant_one_and_falls_with_the_share():
    a = np.linspace(0.0, 0.95, 20)
    F = friction_drive_limit(2500.0, 0.5, 180.0, a)
    assert np.all(np.diff(F) < 0) and F[0] == pytest.approx(friction_drive_limit(2500.0, 0.5),
                                                             rel=1e-15)
    # the default case: about 9.5 kN per track with a constant tensioner, 3.3 kN locked at 1/2
    assert F[0] == pytest.approx(9526.19, abs=0.01)
    assert float(friction_drive_limit(2500.0, 0.5, tight_share=0.5)) == pytest.approx(
        3278.97, abs=0.01)


def test_locked_limit_tends_to_pretension_over_share():
    # however good the friction, the slack side cannot go below zero: F -> T_0 / a
    assert float(friction_drive_limit(2500.0, 50.0, tight_share=0.25)) == pytest.approx(
        1e4, rel=1e-12)
    assert float(friction_drive_limit(2500.0, 1e4, tight_share=0.25)) == 1e4  # E overflows


@settings(max_examples=200, deadline=None)
@given(F=st.floats(0.0, 1e6), mu=st.floats(0.05, 2.0), wrap=st.floats(30.0, 360.0),
       a=st.sampled_from([0.0, 0.1, 0.5, 0.9]))
def test_required_pretension_inverts_the_limit(F, mu, wrap, a):
    T0 = float(required_pretension(F, mu, wrap, a))
    assert float(friction_drive_limit(T0, mu, wrap, a)) == pytest.approx(F, rel=1e-12, abs=1e-9)


def _loop_mean_tension_share(drive, l, r, Lc, mu, theta):  # noqa: E741 - the wheel spacing l
    """The tight share from the tension integrated along the loop, segment by segment."""
    T2 = 1.0
    E = math.exp(mu * theta)
    T1 = E * T2
    loop = 2 * l + 2 * math.pi * r
    wrap = quad(lambda phi: T2 * math.exp(mu * phi) * r, 0.0, theta, epsabs=0, epsrel=1e-13)[0]
    contact = quad(lambda s: T2 + (T1 - T2) * s / Lc, 0.0, Lc, epsabs=0, epsrel=1e-13)[0]
    tight = (l + math.pi * r) if drive == "front" else 0.0
    slack = loop - r * theta - Lc - tight
    mean = (wrap + contact + T1 * tight + T2 * slack) / loop
    return (mean / T2 - 1) / (E - 1)


@pytest.mark.parametrize("drive", ["rear", "front"])
@pytest.mark.parametrize("mu", [0.2, 0.5, 1.0])
def test_tight_share_estimate_is_the_loops_mean_tension(drive, mu):
    got = float(tight_share_estimate(drive, 1.2, 0.3, 1.5, mu))
    assert got == pytest.approx(_loop_mean_tension_share(drive, 1.2, 0.3, 1.5, mu, math.pi),
                                rel=1e-12)
    assert 0 < got < 1


def test_front_drive_has_the_larger_share():
    rear, front = (float(tight_share_estimate(d, 1.2, 0.3, 1.5, 0.5)) for d in ("rear", "front"))
    assert front > rear
    # the difference is the top run and the idler's half turn over the loop
    assert front - rear == pytest.approx((1.2 + math.pi * 0.3) / (2.4 + 2 * math.pi * 0.3),
                                         rel=1e-14)


def test_tight_share_estimate_refuses_an_unknown_drive():
    with pytest.raises(InputError, match="drive = 'middle' is not one of rear, front"):
        tight_share_estimate("middle", 1.2, 0.3, 1.5, 0.5)


@settings(max_examples=300, deadline=None)
@given(i=st.floats(0.0, 1.0), frac=st.floats(0.0, 1.0))
def test_wheel_slip_is_soil_slip_and_belt_slip(i, frac):
    i_s = i * frac
    s_b = float(belt_slip(i, i_s))
    assert 0.0 <= s_b <= 1.0
    # (1 - i) = (1 - i_s)(1 - s_b), to round-off
    assert (1 - i_s) * (1 - s_b) == pytest.approx(1 - i, abs=4 * EPS)


def test_belt_slip_is_zero_below_the_limit_and_grows_above():
    i = np.linspace(0.0, 0.6, 13)
    np.testing.assert_array_equal(belt_slip(i, i), 0.0)  # (i - i) / (1 - i): exactly 0
    s = belt_slip(i[2:], np.full(11, i[2]))
    assert s[0] == 0.0 and np.all(np.diff(s) > 0)


def test_belt_slip_refuses_a_soil_slip_above_the_wheels():
    with pytest.raises(InputError, match="soil_slip must not exceed wheel_slip"):
        belt_slip(0.1, 0.2)
