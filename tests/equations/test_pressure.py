"""Tests of trackcalc.equations.pressure: eqs. 4.3-4.6, weight transfer and partial contact.

Equilibrium is checked independently of the package's own algebra: the load
and the centroid of every distribution are integrated with
``scipy.integrate.quad``.  quad integrates a straight line exactly up to
round-off (21-point Gauss-Kronrod), so those checks are at ~1e-13.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from trackcalc import InputError
from trackcalc.equations.pressure import (
    LinearContact,
    centre_of_pressure,
    linear_contact,
    trapezoid_end_pressures,
    trapezoid_end_pressures_derivative,
    trapezoid_pressure,
    uniform_pressure,
)

EPS = np.finfo(float).eps
B, L, W = 0.4, 1.5, 12e3
SETTINGS = settings(max_examples=80, deadline=None)


def load_and_centroid(pressure_at, start, length, width):
    """b * int p dx and int x p dx / int p dx over [start, start + length], by quad."""
    opts = {"epsabs": 0.0, "epsrel": 2e-14, "limit": 100}
    force, _ = quad(pressure_at, start, start + length, **opts)
    moment, _ = quad(lambda x: x * pressure_at(x), start, start + length, **opts)
    return width * force, moment / force


# ---------------------------------------------------------------------- eq. 4.3

def test_uniform_pressure_written_out():
    assert float(uniform_pressure(W, B, L)) == pytest.approx(W / (B * L), rel=2 * EPS)
    assert float(uniform_pressure(0.0, B, L)) == 0.0
    p = uniform_pressure(np.array([[6e3], [12e3]]), B, np.array([1.0, 1.5, 3.25]))
    assert p.shape == (2, 3)
    np.testing.assert_allclose(p, np.array([[6e3], [12e3]]) / (B * np.array([1.0, 1.5, 3.25])),
                               rtol=2 * EPS)


@pytest.mark.parametrize("args, name", [
    ((-1.0, B, L), "weight"), ((W, -0.4, L), "width"), ((W, 0.0, L), "width"),
    ((W, B, 0.0), "contact_length"), ((W, B, -1.5), "contact_length"),
])
def test_uniform_pressure_bad_inputs(args, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        uniform_pressure(*args)


# ---------------------------------------------------------------- weight transfer

def test_centre_of_pressure_written_out():
    # x_cp = L/2 - e + F_h h / W (MODEL-NOTES, weight transfer)
    assert float(centre_of_pressure(1.5, 0.1, 6e3, 0.4, 24e3)) == pytest.approx(
        0.75 - 0.1 + 6e3 * 0.4 / 24e3, rel=4 * EPS)
    # no pull, or no hitch height: the static centre
    assert float(centre_of_pressure(1.5, 0.1, 0.0, 0.4, 24e3)) == pytest.approx(0.65, rel=EPS)
    assert float(centre_of_pressure(1.5, -0.2, 9e3, 0.0, 24e3)) == pytest.approx(0.95, rel=EPS)
    # a push (negative pull) moves the load forward
    assert float(centre_of_pressure(1.5, 0.0, -3e3, 0.5, 24e3)) < 0.75
    F = np.array([0.0, 1e3, 5e3])
    x = centre_of_pressure(1.5, np.array([[0.0], [0.1]]), F, 0.4, 24e3)
    assert x.shape == (2, 3)
    np.testing.assert_allclose(x[1], 0.65 + F * 0.4 / 24e3, rtol=4 * EPS)


@pytest.mark.parametrize("weight", [0.0, -24e3])
def test_centre_of_pressure_bad_weight(weight):
    with pytest.raises(InputError, match=r"^weight = "):
        centre_of_pressure(1.5, 0.1, 6e3, 0.4, weight)


# ------------------------------------------------------------------- eqs. 4.4-4.6

@pytest.mark.parametrize("u", [1 / 3, 0.4, 0.5, 0.6, 2 / 3])
def test_trapezoid_end_pressures_written_out(u):
    pbar = W / (B * L)
    p1, p2 = trapezoid_end_pressures(pbar, u * L, L)
    assert float(p1) == pytest.approx(2 * pbar * (2 - 3 * u), rel=8 * EPS, abs=1e-9)
    assert float(p2) == pytest.approx(2 * pbar * (3 * u - 1), rel=8 * EPS, abs=1e-9)
    assert float(p1 + p2) == pytest.approx(2 * pbar, rel=8 * EPS)  # eq. 4.4


def test_trapezoid_limits():
    pbar = W / (B * L)
    p1, p2 = trapezoid_end_pressures(pbar, L / 2, L)
    assert float(p1) == pytest.approx(pbar, rel=4 * EPS) and float(p2) == pytest.approx(
        pbar, rel=4 * EPS)
    # third points: triangles, one end pressure vanishes
    p1, p2 = trapezoid_end_pressures(pbar, L / 3, L)
    assert abs(float(p2)) <= 8 * EPS * pbar and float(p1) == pytest.approx(2 * pbar, rel=8 * EPS)
    p1, p2 = trapezoid_end_pressures(pbar, 2 * L / 3, L)
    assert abs(float(p1)) <= 8 * EPS * pbar and float(p2) == pytest.approx(2 * pbar, rel=8 * EPS)


@SETTINGS
@given(weight=st.floats(1e2, 1e5), width=st.floats(0.1, 1.0), length=st.floats(0.3, 5.0),
       u=st.floats(1 / 3, 2 / 3))
def test_trapezoid_equilibrium(weight, width, length, u):
    # the load integrates to W and its centroid is x_cp
    x_cp = u * length
    pbar = weight / (width * length)
    p1, p2 = trapezoid_end_pressures(pbar, x_cp, length)
    assert min(float(p1), float(p2)) >= -1e-12 * pbar

    def p(x):
        return float(trapezoid_pressure(x, p1, p2, length))

    force, centroid = load_and_centroid(p, 0.0, length, width)
    assert force == pytest.approx(weight, rel=1e-13)
    assert centroid == pytest.approx(x_cp, rel=1e-13)


def test_trapezoid_pressure_line():
    x = np.linspace(0.0, L, 11)
    p = trapezoid_pressure(x, 32e3, 8e3, L)
    np.testing.assert_allclose(p, 32e3 + (8e3 - 32e3) * x / L, rtol=4 * EPS)
    assert float(p[0]) == 32e3 and float(p[-1]) == pytest.approx(8e3, rel=4 * EPS)
    # one line serves eqs. 4.5 and 4.6: the mirror image
    np.testing.assert_allclose(trapezoid_pressure(L - x, 8e3, 32e3, L), p, rtol=1e-15, atol=1e-11)
    # broadcasting: a sweep of end pressures (m, 1) against nodes (n,)
    p1 = np.array([[10e3], [20e3], [30e3]])
    assert trapezoid_pressure(x, p1, 40e3 - p1, L).shape == (3, 11)


def test_trapezoid_shapes():
    pbar = np.array([[1e4], [2e4]])
    x_cp = np.array([0.5, 0.75, 1.0])
    p1, p2 = trapezoid_end_pressures(pbar, x_cp, 1.5)
    assert p1.shape == p2.shape == (2, 3)
    np.testing.assert_allclose(p1 + p2, np.broadcast_to(2 * pbar, (2, 3)), rtol=8 * EPS)
    p1, p2 = trapezoid_end_pressures(2e4, 0.75, 1.5)
    assert np.ndim(p1) == np.ndim(p2) == 0


@pytest.mark.parametrize("x_cp", [0.49, 1.01, 0.0, -0.2, 1.6, [0.7, 1.2]])
def test_trapezoid_outside_middle_third(x_cp):
    with pytest.raises(InputError, match=r"^centre_of_pressure = .* outside the middle third"):
        trapezoid_end_pressures(2e4, x_cp, 1.5)


def test_trapezoid_bad_length():
    with pytest.raises(InputError, match=r"^contact_length = "):
        trapezoid_end_pressures(2e4, 0.75, 0.0)
    with pytest.raises(InputError, match=r"^contact_length = "):
        trapezoid_end_pressures_derivative(2e4, 0.0)


def test_trapezoid_unchecked_is_the_same_numbers():
    # check=False skips the checks of a solver loop, not a bit of the result: the same code
    # on the same arrays in one process, so bit equality is guaranteed (exact)
    x_cp = np.linspace(L / 3, 2 * L / 3, 7)
    for a, b in zip(trapezoid_end_pressures(2e4, x_cp, L, check=False),
                    trapezoid_end_pressures(2e4, x_cp, L), strict=True):
        np.testing.assert_array_equal(a, b)


def test_trapezoid_end_pressures_derivative_closed_form():
    # dp1/dx_cp = -6 pbar/L, dp2/dx_cp = 6 pbar/L: one product, one division
    pbar = W / (B * L)
    d1, d2 = trapezoid_end_pressures_derivative(pbar, L)
    assert float(d1) == pytest.approx(-6 * pbar / L, rel=2 * EPS)
    assert float(d2) == pytest.approx(6 * pbar / L, rel=2 * EPS)
    # the mean pressure does not move (eq. 4.4): d2 is -d1 with the same rounding, so the
    # sum is an exact zero
    assert float(d1 + d2) == 0.0
    pbar = np.array([[1e4], [2e4]])
    d1, d2 = trapezoid_end_pressures_derivative(pbar, np.array([1.0, 1.5, 3.0]))
    assert d1.shape == d2.shape == (2, 3)


@pytest.mark.parametrize("u", [0.36, 0.5, 0.64])
def test_trapezoid_end_pressures_derivative_finite_difference(u):
    # the end pressures are linear in x_cp: a central difference is exact up to
    # round-off, eps p / h ~ 1e-12 relative for h = 1e-4 L
    pbar, h = W / (B * L), 1e-4 * L
    lo = trapezoid_end_pressures(pbar, u * L - h, L)
    hi = trapezoid_end_pressures(pbar, u * L + h, L)
    for d, a, b in zip(trapezoid_end_pressures_derivative(pbar, L), lo, hi, strict=True):
        assert float(d) == pytest.approx((float(b) - float(a)) / (2 * h), rel=1e-10)


# ---------------------------------------------------------------- partial contact

@pytest.mark.parametrize("u", [0.34, 0.45, 0.5, 0.6, 0.66])
def test_linear_contact_is_the_trapezoid_in_the_middle_third(u):
    pbar = W / (B * L)
    lc = linear_contact(W, B, L, u * L)
    assert isinstance(lc, LinearContact)
    p1, p2 = trapezoid_end_pressures(pbar, u * L, L)
    assert float(lc.start) == 0.0 and float(lc.length) == L  # the whole track, as given: exact
    assert float(lc.p_start) == pytest.approx(float(p1), rel=8 * EPS)
    assert float(lc.p_end) == pytest.approx(float(p2), rel=8 * EPS)


@pytest.mark.parametrize("u", [0.01, 0.2, 0.8, 0.99])
def test_linear_contact_triangles_written_out(u):
    # MODEL-NOTES / linear_contact Notes: base c = 3(L - x_cp) at the rear or
    # 3 x_cp at the front, peak 2 W/(b c)
    x_cp = u * L
    lc = linear_contact(W, B, L, x_cp)
    c = 3 * (L - x_cp) if u > 2 / 3 else 3 * x_cp
    peak = 2 * W / (B * c)
    # the package forms 1 - x_cp/L, this test L - x_cp: near the rear end the
    # rounding of x_cp/L is amplified by 1/(1 - u)
    rel = 8 * EPS / min(u, 1 - u)
    assert float(lc.length) == pytest.approx(c, rel=rel)
    if u > 2 / 3:
        assert float(lc.start) == pytest.approx(L - c, rel=rel)
        assert float(lc.p_start) == 0.0 and float(lc.p_end) == pytest.approx(peak, rel=rel)
    else:
        assert float(lc.start) == 0.0
        assert float(lc.p_end) == 0.0 and float(lc.p_start) == pytest.approx(peak, rel=rel)


@SETTINGS
@given(weight=st.floats(1e2, 1e5), width=st.floats(0.1, 1.0), length=st.floats(0.3, 5.0),
       u=st.floats(1e-3, 1 - 1e-3))
def test_linear_contact_equilibrium(weight, width, length, u):
    x_cp = u * length
    lc = linear_contact(weight, width, length, x_cp)
    start, c = float(lc.start), float(lc.length)
    p_start, p_end = float(lc.p_start), float(lc.p_end)
    # the loaded part lies on the track and the pressure is never negative
    assert 0.0 <= start and start + c <= length * (1 + 4 * EPS) and c > 0
    assert p_start >= 0.0 and p_end >= 0.0

    def p(x):
        return p_start + (p_end - p_start) * (x - start) / c

    force, centroid = load_and_centroid(p, start, c, width)
    # a short rear triangle (u near 1) is evaluated at x - start with x near L: that
    # difference loses log10(L/c) digits, so the tolerance grows with L/c (u = 0.999
    # gives L/c = 333 and a force 1.04e-13 off, once seen with the flat 1e-13)
    rel = 1e-13 * max(1.0, length / c)
    assert force == pytest.approx(weight, rel=rel)
    assert centroid == pytest.approx(x_cp, rel=rel)


def test_linear_contact_continuous_at_third_points():
    for third in (1 / 3, 2 / 3):
        below = linear_contact(W, B, L, third * L * (1 - 1e-12))
        above = linear_contact(W, B, L, third * L * (1 + 1e-12))
        for a, b in zip(below, above, strict=True):
            assert float(a) == pytest.approx(float(b), rel=1e-10, abs=1e-6)


def test_linear_contact_shapes():
    x_cp = np.array([0.1, 0.75, 1.4])
    lc = linear_contact(np.array([[6e3], [12e3]]), B, L, x_cp)
    for field in lc:
        assert np.shape(field) == (2, 3)
    np.testing.assert_allclose(lc.length[1],
                               [0.3, 1.5, 0.3], rtol=8 * EPS)


@pytest.mark.parametrize("x_cp", [0.0, 1.5, -0.1, 2.0, float("nan"), [0.5, 1.6]])
def test_linear_contact_outside_contact(x_cp):
    with pytest.raises(InputError, match=r"^centre_of_pressure = .* outside the contact"):
        linear_contact(W, B, L, x_cp)


@pytest.mark.parametrize("args, name", [
    ((-1.0, B, L, 0.75), "weight"), ((W, -0.4, L, 0.75), "width"),
    ((W, B, 0.0, 0.75), "contact_length"),
])
def test_linear_contact_bad_inputs(args, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        linear_contact(*args)


def test_linear_contact_tiny_contact_is_finite():
    # near the end of the track the loaded part shrinks to a point but stays finite
    lc = linear_contact(W, B, L, L * (1 - 1e-9))
    assert math.isfinite(float(lc.p_end)) and float(lc.length) == pytest.approx(3e-9 * L,
                                                                                rel=1e-6)
