"""Tests of trackcalc.equations.contact: quadrature nodes, eq. 4.25 and the stress integrator.

The references are the closed forms of MODEL-NOTES ("Closed forms to test
against"), written out below in 50-digit ``decimal`` arithmetic so that
they carry no cancellation of their own at small slip (``1 - (1 - e^-x)/x``
loses every digit in double precision as ``x -> 0``), and
``scipy.integrate.quad`` of the defining integrals on tilted and curved
profiles.  Nothing here builds a reference with a package helper.

Tolerances.  On a flat track ``j = i x`` is formed without cancellation
(``(l - x) + i x``; the printed ``l - (1 - i) x`` would cost ``eps / i``
relative at small slip), ``expm1`` keeps full precision, and the sum over a
few hundred positive terms adds some tens of ulp: ``rtol = 64 eps``
(1.4e-14) at every slip, 1e-6 included.  Measured worst: 1e-15.
"""

import math

import numpy as np
import pytest
from closed_forms import (  # tests/closed_forms.py (tests/conftest.py puts tests/ on sys.path)
    linear_thrust,
    multipeak_thrust,
    triangle_thrust,
    uniform_thrust,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from trackcalc import InputError
from trackcalc.equations.contact import (
    ContactForces,
    integrate_contact_stresses,
    shear_displacement,
)
from trackcalc.equations.quadrature import (
    GAUSS_ORDER,
    graded_nodes,
    graded_rule,
    grading_levels,
    profile_levels,
)

EPS = np.finfo(float).eps

# one track of the default case (track, load per track, Table 4.1 soil at 21.6 %)
B, L, W = 0.4, 1.5, 12e3
C_A, DELTA = 2.69e3, 29.9
TAN_D = math.tan(math.radians(DELTA))

SLIPS = np.array([1e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.025, 0.1, 0.2, 0.35, 0.5, 0.75, 0.9, 1.0])
L_OVER_K = [1.0, 2.0, 10.0, 60.0, 300.0, 1000.0, 5000.0]


def slip_rtol(i):
    """Relative tolerance of a flat-track thrust at slip ``i`` (module docstring)."""
    return 64 * EPS if np.ndim(i) == 0 else np.full(np.shape(i), 64 * EPS)


def flat(length, levels):
    """Flat contact on graded nodes: (l, x, weights)."""
    t, w = graded_nodes(levels)
    x = length * t
    return x, x, length * w


def thrust_of(p, length, K, slip, levels=None, c_a=C_A, delta=DELTA, width=B):
    levels = grading_levels(length / K) if levels is None else levels
    arc, x, wl = flat(length, levels)
    p = p(x) if callable(p) else p
    return integrate_contact_stresses(arc, x, 0.0, wl, p, slip, c_a, delta, K, width)


# ------------------------------------------------------------------------------ the nodes

@pytest.mark.parametrize("levels", [1, 2, 5, 12, 30])
@pytest.mark.parametrize("ends", [(True, False), (False, True), (True, True), (False, False)])
def test_graded_nodes_exact_for_polynomials(levels, ends):
    t, w = graded_nodes(levels, *ends)
    assert np.all((t > 0) & (t < 1)) and np.all(np.diff(t) > 0) and np.all(w > 0)
    # Gauss-Legendre with 16 points per panel is exact to degree 31
    for deg in (0, 1, 2, 7, 15, 31):
        assert float(np.sum(w * t**deg)) == pytest.approx(1.0 / (deg + 1), rel=32 * EPS)


@pytest.mark.parametrize("levels", [2, 9, 20])
def test_graded_nodes_panels(levels):
    t, w = graded_nodes(levels)
    assert t.size == GAUSS_ORDER * levels
    # the first panel is [0, 2^-(levels-1)]: its weights sum to its width
    assert float(np.sum(w[:GAUSS_ORDER])) == pytest.approx(2.0 ** -(levels - 1), rel=16 * EPS)
    # grading towards the end is the mirror image
    te, we = graded_nodes(levels, grade_start=False, grade_end=True)
    np.testing.assert_allclose(te, 1.0 - t[::-1], rtol=0, atol=2 * EPS)
    np.testing.assert_allclose(we, w[::-1], rtol=0, atol=0)


@settings(max_examples=80, deadline=None)
@given(r=st.floats(1e-3, 1e15))
def test_grading_levels_contract(r):
    # documented contract: the first panel (2^-(levels-1) of the length)
    # spans at most 8 K, with no more levels than that needs; the closed-form
    # tests below are what show that this is enough
    levels = grading_levels(r)
    assert 2 <= levels <= 60
    if levels < 60:
        assert 2.0 ** -(levels - 1) * r <= 8.0
        if levels > 2:
            assert 2.0 ** -(levels - 2) * r > 8.0


def test_grading_levels_examples():
    assert grading_levels(0.1) == grading_levels(1.0) == 2
    assert grading_levels(np.array([3.0, 100.0])) == grading_levels(100.0)
    assert grading_levels(1e300) == 60


@pytest.mark.parametrize("r", [0.1, 8.0, 60.0, 1500.0, 1e300])
def test_profile_levels(r):
    # one end: the depth for r; both ends: that depth for the interval that grows j
    # at the slip's rate, one level less (at least 2) for the others
    assert profile_levels(r) == grading_levels(r)
    front, other = profile_levels(r, both=True)
    assert front == grading_levels(r) and other == max(2, front - 1)
    assert all(isinstance(v, int) for v in (front, other))


@pytest.mark.parametrize("levels", [2, 6, 12])
@pytest.mark.parametrize("power", [0.11, 0.5, 0.7, 1.6])
def test_graded_rule_end_weights(levels, power):
    t, w, w0, w1 = graded_rule(levels, power)
    assert t.size == w.size == w0.size == w1.size == GAUSS_ORDER * levels
    assert np.all((t > 0) & (t < 1)) and np.all(np.diff(t) > 0)
    for deg in range(16):
        # smooth weights: interpolatory on the end panels, exact to degree 15
        assert float(np.sum(w * t**deg)) == pytest.approx(1 / (deg + 1), rel=64 * EPS)
        # t^power q(t): int_0^1 t^(power+deg) dt = 1/(power + deg + 1)
        assert float(np.sum(w0 * t ** (power + deg))) == pytest.approx(
            1 / (power + deg + 1), rel=64 * EPS)
        # (1-t)^power q(t): the Beta function B(deg + 1, power + 1)
        beta = math.gamma(deg + 1) * math.gamma(power + 1) / math.gamma(power + deg + 2)
        assert float(np.sum(w1 * (1 - t) ** power * t**deg)) == pytest.approx(beta, rel=64 * EPS)


def test_graded_rule_against_quad():
    # int_0^1 t^0.7 cos(t) dt, quad with the algebraic weight (QAWS) for reference
    ref, _ = quad(np.cos, 0.0, 1.0, weight="alg", wvar=(0.7, 0.0), epsabs=0, epsrel=1e-13)
    t, _, w0, _ = graded_rule(6, 0.7)
    assert float(np.sum(w0 * t**0.7 * np.cos(t))) == pytest.approx(ref, rel=1e-13)
    # power 0 is plain Gauss-Legendre: the graded nodes themselves
    t, w, w0, w1 = graded_rule(6, 0.0)
    tg, wg = graded_nodes(6)
    np.testing.assert_allclose(t, tg, rtol=4 * EPS)
    for weights in (w, w0, w1):
        np.testing.assert_allclose(weights, wg, rtol=1e-12)


# ------------------------------------------------------------------ eq. 4.25 displacement

def test_shear_displacement_flat_and_curved():
    x = np.linspace(0.0, 1.5, 7)
    # flat track: j = i x (eq. 4.7)
    np.testing.assert_allclose(shear_displacement(x, x, 0.2), 0.2 * x, rtol=8 * EPS, atol=1e-16)
    # pure slip (i = 1): j = l - 0 x = l; locked (i = 0) on a flat track: j = 0, both exactly
    np.testing.assert_array_equal(shear_displacement(2 * x, x, 1.0), 2 * x)
    np.testing.assert_array_equal(shear_displacement(x, x, 0.0), 0.0)
    # arc of a wheel of radius r from the bottom: l = r a, x = r sin a (eqs. 4.26-4.28)
    r, a, i = 0.3, np.linspace(0, 0.8, 5), 0.15
    j = shear_displacement(r * a, r * np.sin(a), i)
    np.testing.assert_allclose(j, r * a - (1 - i) * r * np.sin(a), rtol=4 * EPS, atol=1e-17)
    assert np.all(j >= 0)


def test_shear_displacement_shapes():
    x = np.linspace(0.0, 1.0, 5)
    i = np.array([[0.0], [0.5], [1.0]])
    assert shear_displacement(x, x, i).shape == (3, 5)
    assert np.ndim(shear_displacement(1.0, 1.0, 0.3)) == 0


@pytest.mark.parametrize("slip", [-1e-9, 1.0 + 1e-9, 2.0, float("nan")])
def test_shear_displacement_bad_slip(slip):
    with pytest.raises(InputError, match=r"^slip = "):
        shear_displacement(1.0, 1.0, slip)


# -------------------------------------------------- integrator against the closed forms

@pytest.mark.parametrize("LK", L_OVER_K)
def test_uniform_pressure_wong(LK):
    K = L / LK
    f = thrust_of(W / (B * L), L, K, SLIPS[:, None])
    ref = np.array([uniform_thrust(L, K, i, W, C_A, TAN_D, B) for i in SLIPS])
    assert np.all(np.abs(f.thrust / ref - 1) <= slip_rtol(SLIPS))
    # a flat track carries the load and has no pressure resistance
    np.testing.assert_allclose(f.vertical, W, rtol=16 * EPS)
    np.testing.assert_array_equal(f.resistance, 0.0)


@pytest.mark.parametrize("LK", L_OVER_K)
@pytest.mark.parametrize("p1, p2", [(32e3, 8e3), (8e3, 32e3), (40e3, 0.0), (0.0, 40e3),
                                    (20e3, 20e3), (1e3, 39e3)])
def test_linear_pressure_closed_form(LK, p1, p2):
    K = L / LK
    f = thrust_of(lambda x: p1 + (p2 - p1) * x / L, L, K, SLIPS[:, None])
    ref = np.array([linear_thrust(L, K, i, p1, p2, C_A, TAN_D, B) for i in SLIPS])
    assert np.all(np.abs(f.thrust / ref - 1) <= slip_rtol(SLIPS))
    np.testing.assert_allclose(f.vertical, B * L * (p1 + p2) / 2, rtol=16 * EPS)


@settings(max_examples=60, deadline=None)
@given(
    LK=st.floats(1.0, 5000.0),
    slip=st.floats(1e-6, 1.0),
    # zero or physically sized: products of tiny values make subnormal thrusts
    # (5e-316 N) that carry only a few significant bits
    p1=st.one_of(st.just(0.0), st.floats(1e-3, 1e5)),
    p2=st.one_of(st.just(0.0), st.floats(1e-3, 1e5)),
    c_a=st.one_of(st.just(0.0), st.floats(1e-3, 2e4)),
    delta=st.one_of(st.just(0.0), st.floats(1e-3, 45.0)),
)
def test_linear_pressure_closed_form_random(LK, slip, p1, p2, c_a, delta):
    K = L / LK
    tan_d = math.tan(math.radians(delta))
    ref = linear_thrust(L, K, slip, p1, p2, c_a, tan_d, B)
    f = thrust_of(lambda x: p1 + (p2 - p1) * x / L, L, K, slip, c_a=c_a, delta=delta)
    if ref == 0.0:  # no adhesion and no pressure
        assert float(f.thrust) == 0.0
    else:
        assert abs(float(f.thrust) / ref - 1) <= slip_rtol(slip)


@pytest.mark.parametrize("LK", L_OVER_K)
@pytest.mark.parametrize("peak", ["front", "rear"])
def test_triangles(LK, peak):
    K = L / LK
    pbar = W / (B * L)
    shape = (lambda x: 2 * pbar * (1 - x / L)) if peak == "front" else (lambda x: 2 * pbar * x / L)
    f = thrust_of(shape, L, K, SLIPS[:, None])
    ref = np.array([triangle_thrust(L, K, i, W, C_A, TAN_D, B, peak) for i in SLIPS])
    assert np.all(np.abs(f.thrust / ref - 1) <= slip_rtol(SLIPS))


@pytest.mark.parametrize("LK", [1.0, 60.0, 1000.0, 5000.0])
@pytest.mark.parametrize("peaks", [1, 2, 3, 4, 5, 6])
def test_multipeak_cosine(LK, peaks):
    # The cosine is not a polynomial.  Grading towards the front (the levels
    # grading_levels picks for the exponential) leaves the rear half [L/2, L]
    # to one 16-point panel, which resolves up to 6 peaks to round-off;
    # extra levels at the front change nothing (measured worst over L/K from 1
    # to 5000: 1-5 peaks 1e-15, 6 peaks 1.6e-14, 7 peaks 6e-13, 8 peaks 8e-11,
    # 12 peaks 4e-6, 20 peaks 0.2 whatever the levels).  Fewer levels than
    # grading_levels(L/K) fail at large L/K (L/K = 1000 with 4 levels: 3e-6).
    K = L / LK
    pbar = W / (B * L)
    f = thrust_of(lambda x: pbar * (1 + np.cos(2 * peaks * np.pi * x / L)), L, K,
                  SLIPS[:, None])
    ref = np.array([multipeak_thrust(L, K, i, W, C_A, TAN_D, B, peaks) for i in SLIPS])
    # cos evaluated in double at ~1000 nodes: a few more ulp than the linear case
    assert np.all(np.abs(f.thrust / ref - 1) <= slip_rtol(SLIPS) + 1e-13)
    np.testing.assert_allclose(f.vertical, W, rtol=1e-13)


@pytest.mark.parametrize("peaks", [8, 12])
def test_multipeak_cosine_graded_both_ends(peaks):
    # grading both halves halves the widest panel: 12 peaks to round-off
    LK = 60.0
    K = L / LK
    t, w = graded_nodes(grading_levels(LK), grade_start=True, grade_end=True)
    x = L * t
    pbar = W / (B * L)
    p = pbar * (1 + np.cos(2 * peaks * np.pi * x / L))
    slips = SLIPS[SLIPS >= 1e-3]
    f = integrate_contact_stresses(x, x, 0.0, L * w, p, slips[:, None], C_A, DELTA, K, B)
    ref = np.array([multipeak_thrust(L, K, i, W, C_A, TAN_D, B, peaks) for i in slips])
    assert np.all(np.abs(f.thrust / ref - 1) <= slip_rtol(slips) + 1e-13)


# ------------------------------------------------ tilted and curved profiles against quad

def _quad(f, a, b):
    val, _ = quad(f, a, b, epsabs=0.0, epsrel=1e-13, limit=400)
    return val


@pytest.mark.parametrize("beta_deg", [0.0, 2.0, 8.0])
@pytest.mark.parametrize("slip", [0.005, 0.1, 0.6, 1.0])
def test_tilted_track_against_quad(beta_deg, slip):
    # rigid track tilted by beta (4.10-4.12): x = l cos(beta), z = z0 + l sin(beta)
    beta, K, n, k, z0 = math.radians(beta_deg), 0.025, 1.0, 1.53e6, 0.004
    length = 1.5
    t, w = graded_nodes(grading_levels(2 * length / K))
    arc = length * t
    x, z = arc * math.cos(beta), z0 + arc * math.sin(beta)
    f = integrate_contact_stresses(arc, x, beta, length * w, k * z**n, slip, C_A, DELTA, K, B)

    def tau(s):
        j = s - (1 - slip) * s * math.cos(beta)
        return (C_A + k * (z0 + s * math.sin(beta)) ** n * TAN_D) * -math.expm1(-j / K)

    def p(s):
        return k * (z0 + s * math.sin(beta)) ** n

    thrust = B * _quad(lambda s: tau(s) * math.cos(beta), 0, length)
    vertical = B * _quad(lambda s: p(s) * math.cos(beta) + tau(s) * math.sin(beta), 0, length)
    # quad is asked for 1e-13; the integrands are smooth
    assert float(f.thrust) == pytest.approx(thrust, rel=1e-12)
    assert float(f.vertical) == pytest.approx(vertical, rel=1e-12)
    # resistance b int p dz = b k (z_rear^(n+1) - z_front^(n+1))/(n+1), exactly
    z1 = z0 + length * math.sin(beta)
    assert float(f.resistance) == pytest.approx(B * k * (z1**2 - z0**2) / 2, rel=1e-12, abs=1e-9)


def _wheel_arc(r, z0, exit_fraction):
    """Arc of a wheel sunk by z0 from entry (front) past the bottom to a rear exit."""
    a1 = math.acos(1 - z0 / r)
    a2 = exit_fraction * a1
    length = r * (a1 + a2)

    def at(s):
        phi = a1 - np.asarray(s) / r  # slope angle, the angle from the vertical
        return phi, r * (math.sin(a1) - np.sin(phi)), r * np.cos(phi) - (r - z0)

    return length, at, r * math.cos(a2) - (r - z0)


@pytest.mark.parametrize("n", [0.11, 0.5, 0.7, 1.0, 2.0])
@pytest.mark.parametrize("slip", [0.01, 0.3, 1.0])
def test_wheel_arc_against_quad(n, slip):
    r, z0, K = 0.3, 0.04, 0.025
    k = 5.27e3 / B + 1515.04e3
    length, at, z_exit = _wheel_arc(r, z0, 1 / 3)
    # At entry the sinkage vanishes linearly, so k z^n ~ s^n: graded_rule puts
    # Gauss-Jacobi nodes for that weight on the first panel (pressure
    # weights).  Plain graded nodes leave 5e-8 on the resistance at n = 0.7.
    t, w, w0, _ = graded_rule(grading_levels(2 * length / K), n)
    s = length * t
    phi, x, z = at(s)
    p = k * np.maximum(z, 0.0) ** n
    f = integrate_contact_stresses(s, x, phi, length * w, p, slip, C_A, DELTA, K, B,
                                   pressure_weights=length * w0)

    def parts(u):
        ph, xx, zz = at(u)
        pp = k * max(float(zz), 0.0) ** n
        j = max(u - (1 - slip) * float(xx), 0.0)
        return float(ph), float(xx), pp, (C_A + pp * TAN_D) * -math.expm1(-j / K)

    def thrust_density(u):
        ph, _, _, tau = parts(u)
        return tau * math.cos(ph)

    def vertical_density(u):
        ph, _, pp, tau = parts(u)
        return pp * math.cos(ph) + tau * math.sin(ph)

    def moment_density(u):
        return parts(u)[1] * vertical_density(u)

    # quad is asked for 1e-13; for n < 1 it meets the s^n endpoint by
    # subdivision, which leaves it at ~1e-12 (measured)
    rel = 1e-12 if n >= 1 else 1e-11
    assert float(f.thrust) == pytest.approx(B * _quad(thrust_density, 0, length), rel=rel)
    assert float(f.vertical) == pytest.approx(B * _quad(vertical_density, 0, length), rel=rel)
    assert float(f.moment) == pytest.approx(B * _quad(moment_density, 0, length), rel=rel)
    # MODEL-NOTES: with a pressure of the local sinkage only, the net resistance
    # over any shape is b k z_end^(n+1)/(n+1) (z_end where contact ends); the
    # rising rear part pushes, so the net is below the compaction to z0
    net = B * k * z_exit ** (n + 1) / (n + 1)
    assert float(f.resistance) == pytest.approx(net, rel=256 * EPS)
    assert float(f.resistance) < B * k * z0 ** (n + 1) / (n + 1)


def test_moment_on_a_flat_track():
    # the centre of the vertical force of a straight-line pressure is its centroid
    K = 0.025
    for p1, p2 in [(2e4, 2e4), (32e3, 8e3), (0.0, 40e3)]:
        f = thrust_of(lambda x, p1=p1, p2=p2: p1 + (p2 - p1) * x / L, L, K, 0.3)
        centroid = L * (p1 + 2 * p2) / (3 * (p1 + p2))
        assert float(f.moment / f.vertical) == pytest.approx(centroid, rel=32 * EPS)


# -------------------------------------------------------------- limits and properties

def test_zero_slip_gives_zero_thrust_without_warning():
    f = thrust_of(W / (B * L), L, 0.025, np.zeros((2, 1)))
    np.testing.assert_array_equal(f.thrust, 0.0)
    np.testing.assert_allclose(f.vertical, W, rtol=16 * EPS)


@pytest.mark.parametrize("LK", [1.0, 60.0, 5000.0])
def test_small_and_large_slip_limits(LK):
    K = L / LK
    limit = B * L * C_A + W * TAN_D
    # i -> 0: F ~ limit * lam/2 (first term of g), lam = i L/K
    i = 1e-9
    f = thrust_of(W / (B * L), L, K, i)
    lam = i * LK
    assert float(f.thrust) == pytest.approx(limit * (lam / 2 - lam**2 / 6), rel=slip_rtol(i))
    # i = 1 with L/K = 5000: g = 1 - 1/5000 to round-off
    f = thrust_of(W / (B * L), L, K, 1.0)
    assert float(f.thrust) == pytest.approx(limit * (1 - (1 - math.exp(-LK)) / LK), rel=64 * EPS)


LOADS = st.floats(1e3, 5e4)
SETTINGS = settings(max_examples=50, deadline=None)


@SETTINGS
@given(LK=st.floats(1.0, 5000.0), i1=st.floats(0.0, 1.0), i2=st.floats(0.0, 1.0),
       weight=LOADS, c_a=st.floats(0.0, 1e4), delta=st.floats(0.0, 45.0),
       front_share=st.floats(0.0, 1.0))
def test_thrust_monotone_and_bounded(LK, i1, i2, weight, c_a, delta, front_share):
    K = L / LK
    pbar = weight / (B * L)
    p1, p2 = 2 * pbar * front_share, 2 * pbar * (1 - front_share)
    slips = np.array(sorted((i1, i2)))
    f = thrust_of(lambda x: p1 + (p2 - p1) * x / L, L, K, slips[:, None], c_a=c_a, delta=delta)
    limit = B * L * c_a + weight * math.tan(math.radians(delta))
    assert 0.0 <= f.thrust[0] <= f.thrust[1] <= limit * (1 + 64 * EPS)
    if slips[0] == 0.0:
        assert f.thrust[0] == 0.0


@SETTINGS
@given(LK=st.floats(1.0, 5000.0), slip=st.floats(1e-4, 1.0), weight=LOADS,
       c_a=st.floats(0.0, 1e4), delta=st.floats(1.0, 45.0), tilt=st.floats(0.05, 1.0))
def test_rear_heavy_beats_uniform_beats_front_heavy(LK, slip, weight, c_a, delta, tilt):
    # the same load W; rear-heavy puts the pressure where j (and tau) is large
    K = L / LK
    pbar = weight / (B * L)
    hi, lo = pbar * (1 + tilt), pbar * (1 - tilt)
    kw = {"c_a": c_a, "delta": delta}
    rear = thrust_of(lambda x: lo + (hi - lo) * x / L, L, K, slip, **kw)
    uniform = thrust_of(pbar, L, K, slip, **kw)
    front = thrust_of(lambda x: hi + (lo - hi) * x / L, L, K, slip, **kw)
    for f in (rear, uniform, front):
        assert float(f.vertical) == pytest.approx(weight, rel=64 * EPS)
    assert float(rear.thrust) > float(uniform.thrust) > float(front.thrust)


# -------------------------------------------------------------------------------- shapes

def test_result_type_and_shapes():
    arc, x, wl = flat(L, 8)
    p = W / (B * L)
    one = integrate_contact_stresses(arc, x, 0.0, wl, p, 0.2, C_A, DELTA, 0.025, B)
    assert isinstance(one, ContactForces)
    assert np.ndim(one.thrust) == np.ndim(one.vertical) == np.ndim(one.resistance) == 0
    # a sweep: slip (m, 1) against nodes (n,)
    slips = np.array([0.0, 0.1, 0.5])
    many = integrate_contact_stresses(arc, x, 0.0, wl, p, slips[:, None], C_A, DELTA, 0.025, B)
    assert many.thrust.shape == (3,)
    single = integrate_contact_stresses(arc, x, 0.0, wl, p, 0.1, C_A, DELTA, 0.025, B)
    assert many.thrust[1] == pytest.approx(float(single.thrust), rel=4 * EPS)
    # per-slip profiles of shape (m, n), e.g. a pressure that moves with slip
    pm = np.stack([np.full_like(x, p), p * 2 * x / L, p * 2 * (1 - x / L)])
    per = integrate_contact_stresses(arc, x, 0.0, wl, pm, slips[:, None], C_A, DELTA, 0.025, B)
    assert per.thrust.shape == (3,)
    for r in range(3):
        single = integrate_contact_stresses(arc, x, 0.0, wl, pm[r], slips[r], C_A, DELTA, 0.025, B)
        assert per.thrust[r] == pytest.approx(float(single.thrust), rel=4 * EPS, abs=0)
    # broadcasting over a parameter grid: slip (m, 1, 1) x pressure (k, 1) x nodes (n,)
    grid = integrate_contact_stresses(arc, x, 0.0, wl, np.array([[1e4], [2e4]]),
                                      slips[:, None, None], C_A, DELTA, 0.025, B)
    assert grid.thrust.shape == (3, 2)


# ---------------------------------------------------------------------------- bad inputs

def _call(**kw):
    arc, x, wl = flat(L, 8)
    args = {"pressure": 2e4, "slip": 0.2, "c_a": C_A, "delta": DELTA, "K": 0.025, "width": B}
    args.update(kw)
    return integrate_contact_stresses(arc, x, 0.0, wl, **args)


@pytest.mark.parametrize("kw, name", [
    ({"width": -0.4}, "width"), ({"width": 0.0}, "width"),
    ({"K": 0.0}, "K"), ({"K": -0.01}, "K"),
    ({"delta": -1.0}, "delta"), ({"delta": 90.0}, "delta"),
    ({"c_a": -1.0}, "c_a"),
    ({"slip": -0.1}, "slip"), ({"slip": 1.5}, "slip"),
    ({"slip": np.array([0.1, 1.01])[:, None]}, "slip"),
])
def test_bad_inputs(kw, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        _call(**kw)


def test_rule_construction_rejects_meaningless_levels():
    from trackcalc.equations.quadrature import graded_nodes, grading_levels

    with pytest.raises(InputError, match="levels = 0"):
        graded_nodes(0)
    with pytest.raises(InputError, match="length / K"):
        grading_levels(float("nan"))
    with pytest.raises(InputError, match="length / K"):
        grading_levels(-3.0)


def test_contractions_equal_the_node_by_node_sums():
    # contract=True (the batched flat models) adds the node sums in another order:
    # equal to round-off, in every shape the flat models use
    arc, x, wl = flat(L, 8)
    t = x / L
    slips = np.array([0.0, 0.05, 0.3, 1.0])
    cases = [
        dict(pressure=W / (B * L), slip=slips[:, None], c_a=C_A, delta=DELTA, K=0.025, width=B),
        dict(pressure=np.stack([np.zeros_like(t), 1 - t, t]), slip=slips[:, None, None],
             c_a=np.array([C_A, 0.0, 0.0])[:, None], delta=DELTA, K=0.025, width=B),
        # per-point parameters: (points, 1) against nodes
        dict(pressure=np.full((4, x.size), 2e4), slip=slips[:, None],
             c_a=np.array([0.0, 1e3, 2e3, 4e3])[:, None], delta=np.array([10.0, 20, 30, 40])[
                 :, None], K=np.array([0.001, 0.01, 0.02, 0.05])[:, None],
             width=np.array([0.2, 0.3, 0.4, 0.5])[:, None]),
    ]
    for kw in cases:
        slow = integrate_contact_stresses(arc, x, 0.0, wl, **kw)
        fast = integrate_contact_stresses(arc, x, 0.0, wl, contract=True, **kw)
        for a, b in zip(fast.__dict__.values(), slow.__dict__.values(), strict=True):
            a, b = np.broadcast_arrays(a, b)
            assert a.shape == np.shape(fast.thrust) or a.shape == b.shape
            np.testing.assert_allclose(a, b, rtol=32 * EPS, atol=32 * EPS * np.max(np.abs(b)))


# --------------------------------------------------------------------------- multi-peak (issue 18)

from trackcalc.equations.contact import multipeak_thrust as tc_multipeak_thrust  # noqa: E402
from trackcalc.equations.contact import uniform_thrust as tc_uniform_thrust  # noqa: E402
from trackcalc.equations.pressure import multipeak_pressure  # noqa: E402


@pytest.mark.parametrize("N", [1, 2, 3, 5])
@pytest.mark.parametrize("slip", [0.001, 0.02, 0.1, 0.3, 0.6])
def test_multipeak_thrust_against_quadrature(N, slip):
    # independent: eq. 4.9 with eq. 4.2 under p = pbar [1 + cos(2 N pi x / L)], by scipy's
    # adaptive quadrature (1e-13 relative asked; the closed form is exact)
    W, L, b, ca, d, K = 12e3, 1.5, 0.4, 2.69e3, 29.9, 0.025
    pbar, tan_d = W / (b * L), math.tan(math.radians(d))

    def tau(x):
        p = pbar * (1 + math.cos(2 * N * math.pi * x / L))
        return b * (ca + p * tan_d) * -math.expm1(-slip * x / K)

    ref = quad(tau, 0.0, L, limit=400, epsabs=0, epsrel=1e-13,
               points=[k * L / (2 * N) for k in range(1, 2 * N)])[0]
    got = float(tc_multipeak_thrust(slip, W, L, b, ca, d, K, N))
    assert got == pytest.approx(ref, rel=1e-11)
    # and the 50-digit closed form of tests/closed_forms.py, typed apart: to round-off
    assert got == pytest.approx(multipeak_thrust(L, K, slip, W, ca, tan_d, b, N), rel=1e-13)


def test_multipeak_thrust_is_below_the_uniform_and_tends_to_it():
    slips = np.linspace(0.0, 0.6, 31)[1:]
    args = (12e3, 1.5, 0.4, 2.69e3, 29.9, 0.025)
    uniform = tc_uniform_thrust(slips, *args)
    gaps = [uniform - tc_multipeak_thrust(slips, *args, N) for N in (1, 2, 4, 8, 16, 64)]
    assert all(np.all(g > 0) for g in gaps)  # peaks at both ends: load where j is small
    assert all(np.all(a > b) for a, b in zip(gaps, gaps[1:], strict=False))  # falls with N
    assert np.max(gaps[-1] / uniform) < 2e-3  # and tends to the uniform thrust


def test_multipeak_thrust_is_zero_at_zero_slip_and_needs_whole_spacings():
    assert float(tc_multipeak_thrust(0.0, 12e3, 1.5, 0.4, 2.69e3, 29.9, 0.025, 2)) == 0.0
    with pytest.raises(InputError, match="whole number"):
        tc_multipeak_thrust(0.1, 12e3, 1.5, 0.4, 2.69e3, 29.9, 0.025, 1.5)
    with pytest.raises(InputError, match="spacings"):
        tc_multipeak_thrust(0.1, 12e3, 1.5, 0.4, 2.69e3, 29.9, 0.025, 0)


@pytest.mark.parametrize("N", [1, 2, 7])
def test_multipeak_pressure_carries_the_load_and_peaks_under_the_wheels(N):
    L, pbar = 1.5, 20e3
    mean = quad(lambda x: float(multipeak_pressure(x, pbar, L, N)), 0.0, L, limit=200,
                epsabs=0, epsrel=1e-13)[0] / L
    assert mean == pytest.approx(pbar, rel=1e-12)
    wheels = np.arange(N + 1) * L / N
    np.testing.assert_allclose(multipeak_pressure(wheels, pbar, L, N), 2 * pbar, rtol=1e-14)
    np.testing.assert_allclose(multipeak_pressure(wheels[:-1] + L / (2 * N), pbar, L, N), 0.0,
                               atol=1e-10 * pbar)
