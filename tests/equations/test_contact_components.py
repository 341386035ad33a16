"""Tests of equations.contact's per-node stress components and the uniform closed form.

``stress_components`` gives the integrands of the stress integrator at each
node (the workbook's node sheets sum them by the trapezoid rule);
``uniform_thrust`` is Wong's closed form of the thrust under uniform
pressure (the workbook's Uniform sheet evaluates it).  The references are
the 50-digit closed form of tests/closed_forms.py and the integrator itself.

Tolerances.  ``uniform_thrust`` multiplies the friction limit by the mean
shear factor ``1 + expm1(-x)/x``, x = iL/K: at x >= 0.05 that sum of two
numbers near 1 and -1 keeps about ``eps / (x/2)`` relative, at most 1e-14;
below, the Taylor series to x^7 is truncated at x^8/9!, below 5e-15 of the
factor.  So 2e-14 relative against the 50-digit reference (measured worst:
5e-15).  Against the integrator (graded Gauss nodes, exact to round-off on
this integrand: tests/equations/test_contact.py) 64 eps more.
"""

import math
import warnings

import closed_forms  # tests/closed_forms.py (tests/conftest.py puts tests/ on sys.path)
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trackcalc import InputError
from trackcalc.equations.contact import (
    integrate_contact_stresses,
    shear_displacement,
    stress_components,
    uniform_thrust,
)
from trackcalc.equations.quadrature import graded_nodes, grading_levels
from trackcalc.equations.soil import shear_stress_development

EPS = np.finfo(float).eps
B, L, W = 0.4, 1.5, 12e3
C_A, DELTA, K = 2.69e3, 29.9, 0.02
TAN_D = math.tan(math.radians(DELTA))
SLIPS = [0.0, 1e-6, 1e-4, 1e-3, 0.01, 0.05, 0.1, 0.2, 0.5, 0.9, 1.0]
RTOL = 2e-14  # the module docstring


# --------------------------------------------------------------------- uniform_thrust

@pytest.mark.parametrize("LK", [0.5, 1.0, 10.0, 75.0, 1000.0, 5000.0])
def test_uniform_thrust_against_the_50_digit_closed_form(LK):
    K_ = L / LK
    got = uniform_thrust(SLIPS, W, L, B, C_A, DELTA, K_)
    ref = np.array([closed_forms.uniform_thrust(L, K_, i, W, C_A, TAN_D, B) for i in SLIPS])
    np.testing.assert_allclose(got, ref, rtol=RTOL, atol=0.0)


@pytest.mark.parametrize("x", [0.05 * (1 - 1e-9), 0.05, 0.05 * (1 + 1e-9)])
def test_the_series_meets_the_closed_form_where_they_switch(x):
    # x = iL/K on either side of 0.05: the factor is continuous to the tolerance
    slip = x * K / L
    ref = closed_forms.uniform_thrust(L, K, slip, W, C_A, TAN_D, B)
    assert float(uniform_thrust(slip, W, L, B, C_A, DELTA, K)) == pytest.approx(ref, rel=RTOL)


@pytest.mark.parametrize("slip", [0.0, 0.003, 0.1, 0.6, 1.0])
def test_uniform_thrust_equals_the_integrator_under_uniform_pressure(slip):
    t, w = graded_nodes(grading_levels(L / K))
    x = L * t
    f = integrate_contact_stresses(x, x, 0.0, L * w, W / (B * L), slip, C_A, DELTA, K, B)
    assert float(uniform_thrust(slip, W, L, B, C_A, DELTA, K)) == pytest.approx(
        float(f.thrust), rel=RTOL + 64 * EPS, abs=0.0)


def test_uniform_thrust_limits():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the removable singularity at zero slip: no warning
        assert float(uniform_thrust(0.0, W, L, B, C_A, DELTA, K)) == 0.0
    # at large iL/K the factor tends to 1: the friction limit b L c_a + W tan(delta)
    limit = B * L * C_A + W * TAN_D
    far = float(uniform_thrust(1.0, W, L, B, C_A, DELTA, 1e-6))
    assert far == pytest.approx(limit * (1 - 1e-6 / L), rel=1e-12)
    # no adhesion, no friction: no thrust
    assert float(uniform_thrust(0.3, W, L, B, 0.0, 0.0, K)) == 0.0


def test_uniform_thrust_shapes():
    assert np.shape(uniform_thrust(0.1, W, L, B, C_A, DELTA, K)) == ()
    assert np.shape(uniform_thrust([0.1, 0.2, 0.3], W, L, B, C_A, DELTA, K)) == (3,)
    both = uniform_thrust(np.array([[0.1], [0.2]]), [W, 2 * W, 3 * W], L, B, C_A, DELTA, K)
    assert both.shape == (2, 3)
    one = uniform_thrust(0.2, 2 * W, L, B, C_A, DELTA, K)
    assert both[1, 1] == pytest.approx(float(one), rel=1e-15)


@pytest.mark.parametrize("kw, name", [
    ({"slip": 1.2}, "slip"), ({"load": -1.0}, "load"), ({"contact_length": 0.0},
                                                          "contact_length"),
    ({"width": -0.4}, "width"), ({"c_a": -1.0}, "c_a"), ({"delta": 90.0}, "delta"),
    ({"K": 0.0}, "K"),
])
def test_uniform_thrust_rejects_meaningless_values(kw, name):
    args = dict(slip=0.1, load=W, contact_length=L, width=B, c_a=C_A, delta=DELTA, K=K) | kw
    with pytest.raises(InputError, match=name):
        uniform_thrust(**args)


@settings(max_examples=60, deadline=None)
@given(i1=st.floats(0.0, 1.0), i2=st.floats(0.0, 1.0), LK=st.floats(0.1, 5000.0),
       c_a=st.floats(0.0, 1e4), delta=st.floats(0.0, 45.0))
def test_uniform_thrust_grows_with_slip_below_the_friction_limit(i1, i2, LK, c_a, delta):
    lo, hi = sorted((i1, i2))
    f_lo, f_hi = uniform_thrust([lo, hi], W, L, B, c_a, delta, L / LK)
    limit = B * L * c_a + W * math.tan(math.radians(delta))
    # the factor rises from 0 to 1; 1e-14 relative covers its round-off (docstring)
    assert f_lo <= f_hi * (1 + 1e-14) + 1e-300
    assert 0.0 <= f_hi <= limit * (1 + 1e-14)


# ------------------------------------------------------------------ stress_components

def test_components_of_a_level_and_a_sloping_node():
    thrust, vertical, resistance = stress_components([20e3, 20e3], [5e3, 5e3], [0.0, 0.1], B)
    # level: the shear stress pushes, the pressure carries, nothing resists
    assert thrust[0] == B * 5e3 and vertical[0] == B * 20e3 and resistance[0] == 0.0
    c, s = math.cos(0.1), math.sin(0.1)
    np.testing.assert_allclose([thrust[1], vertical[1], resistance[1]],
                               [B * 5e3 * c, B * (20e3 * c + 5e3 * s), B * 20e3 * s],
                               rtol=4 * EPS)


@pytest.mark.parametrize("beta_deg", [0.0, 3.0, 10.0])
@pytest.mark.parametrize("slip", [0.02, 0.3, 1.0])
def test_components_summed_with_the_weights_are_the_integrators_forces(beta_deg, slip):
    # a tilted rigid plate (eqs. 4.10-4.12) on the integrator's own nodes
    beta, n, k, z0 = math.radians(beta_deg), 0.8, 1.5e6, 0.004
    t, w = graded_nodes(grading_levels(2 * L / K))
    arc = L * t
    x = arc * math.cos(beta)
    p = k * (z0 + arc * math.sin(beta)) ** n
    f = integrate_contact_stresses(arc, x, beta, L * w, p, slip, C_A, DELTA, K, B)
    tau = shear_stress_development(C_A + p * TAN_D, shear_displacement(arc, x, slip), K)
    thrust, vertical, resistance = stress_components(p, tau, np.full(arc.shape, beta), B)
    # the same products, summed in another order: some ulp of the largest term
    for got, ref in ((thrust, f.thrust), (vertical, f.vertical), (resistance, f.resistance)):
        assert float(np.sum(L * w * got)) == pytest.approx(float(ref), rel=1e-13, abs=1e-9)


def test_components_broadcast_and_check_the_width():
    thrust, vertical, resistance = stress_components(np.ones((2, 1)), np.ones(3), 0.0, B)
    assert thrust.shape == vertical.shape == resistance.shape == (2, 3)
    with pytest.raises(InputError, match="width"):
        stress_components(1.0, 1.0, 0.0, 0.0)
