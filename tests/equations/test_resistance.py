"""Tests of trackcalc.equations.resistance: eq. 4.30, compaction work, Bekker's rigid wheel
(4.19, 4.20).

References: the printed equations written out with ``math``, Bekker's
rigid-wheel compaction resistance (MODEL-NOTES closed forms; Wong 2008,
eq. 2.66) written out, and ``scipy.integrate.quad`` of the defining integrals.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from trackcalc import InputError
from trackcalc.equations.resistance import (
    compaction_resistance,
    compaction_resistance_derivative,
    rigid_wheel_sinkage,
    track_compaction_resistance,
)
from trackcalc.equations.soil import bekker_sinkage, bekker_sinkage_derivative

EPS = np.finfo(float).eps
# Wong (2008) Table 2.3 (REFERENCE-DATA.md), SI: (n, k_c, k_phi)
SOILS = {
    "sandy loam 15%": (0.7, 5.27e3, 1515.04e3),
    "sandy loam 22%": (0.2, 2.56e3, 43.12e3),
    "dry sand": (1.1, 0.99e3, 1528.43e3),
    "clayey soil 38%": (0.5, 13.19e3, 692.15e3),
    "snow (US)": (1.6, 4.37e3, 196.72e3),
    "heavy clay 40%": (0.11, 1.84e3, 103.27e3),
}
B, L, W, R = 0.4, 1.5, 12e3, 0.3
SETTINGS = settings(max_examples=60, deadline=None)


def eq_4_30(weight, width, length, k_c, k_phi, n):
    """R_e = b / ((n+1) (k_c/b + k_phi)^(1/n)) (W/(bL))^((n+1)/n), as printed."""
    return (width / ((n + 1) * math.pow(k_c / width + k_phi, 1 / n))
            * math.pow(weight / (width * length), (n + 1) / n))


def eq_4_19(load, width, radius, k_c, k_phi, n):
    """z = [3 W / (b (3 - n) (k_c/b + k_phi) sqrt(2 r))]^(2/(2n+1)), as printed."""
    return math.pow(3 * load / (width * (3 - n) * (k_c / width + k_phi) * math.sqrt(2 * radius)),
                    2 / (2 * n + 1))


def bekker_wheel_resistance(load, width, radius, k_c, k_phi, n):
    """Bekker's rigid-wheel compaction resistance (MODEL-NOTES closed forms)."""
    D = 2 * radius
    e = (2 * n + 2) / (2 * n + 1)
    return (math.pow(3 * load, e)
            / (math.pow(3 - n, e) * (n + 1) * math.pow(k_c + width * k_phi, 1 / (2 * n + 1))
               * math.pow(D, (n + 1) / (2 * n + 1))))


# --------------------------------------------------------------------------- eq. 4.30

@pytest.mark.parametrize("soil", sorted(SOILS))
@pytest.mark.parametrize("weight", [1e3, 12e3, 60e3])
def test_track_compaction_eq_4_30(soil, weight):
    n, k_c, k_phi = SOILS[soil]
    expected = eq_4_30(weight, B, L, k_c, k_phi, n)
    # powers with exponent (n+1)/n amplify ulp errors by up to ~1/n
    out = float(track_compaction_resistance(weight, B, L, k_c, k_phi, n))
    assert out == pytest.approx(expected, rel=32 * EPS / n)


@pytest.mark.parametrize("soil", sorted(SOILS))
def test_compaction_at_uniform_sinkage_is_eq_4_30(soil):
    # the work of pressing the soil to z = (W/(bLk))^(1/n) is eq. 4.30
    n, k_c, k_phi = SOILS[soil]
    z = math.pow(W / (B * L) / (k_c / B + k_phi), 1 / n)
    out = float(compaction_resistance(z, k_c, k_phi, n, B))
    assert out == pytest.approx(eq_4_30(W, B, L, k_c, k_phi, n), rel=64 * EPS / n)
    assert out == pytest.approx(float(track_compaction_resistance(W, B, L, k_c, k_phi, n)),
                                rel=64 * EPS / n)


@pytest.mark.parametrize("soil", sorted(SOILS))
@pytest.mark.parametrize("z", [1e-4, 0.01, 0.08])
def test_compaction_is_the_work_of_bekker_pressure(soil, z):
    # R_c = b int_0^z k z'^n dz'; quad handles the z'^n endpoint (n < 1) to ~1e-12
    n, k_c, k_phi = SOILS[soil]
    k = k_c / B + k_phi
    work, _ = quad(lambda s: k * s**n, 0.0, z, epsabs=0.0, epsrel=1e-13, limit=200)
    assert float(compaction_resistance(z, k_c, k_phi, n, B)) == pytest.approx(B * work, rel=1e-11)


def test_compaction_limits_and_shapes():
    n, k_c, k_phi = SOILS["sandy loam 15%"]
    assert float(compaction_resistance(0.0, k_c, k_phi, n, B)) == 0.0
    assert float(track_compaction_resistance(0.0, B, L, k_c, k_phi, n)) == 0.0
    # n = 1: b k z^2 / 2
    assert float(compaction_resistance(0.02, k_c, k_phi, 1.0, B)) == pytest.approx(
        B * (k_c / B + k_phi) * 0.02**2 / 2, rel=4 * EPS)
    z = np.array([0.0, 0.01, 0.02])
    widths = np.array([[0.2], [0.4]])
    out = compaction_resistance(z, k_c, k_phi, n, widths)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out[1], compaction_resistance(z, k_c, k_phi, n, 0.4), rtol=0)
    assert track_compaction_resistance(np.array([6e3, 12e3]), B, L, k_c, k_phi, n).shape == (2,)
    assert np.ndim(track_compaction_resistance(W, B, L, k_c, k_phi, n)) == 0


@SETTINGS
@given(w1=st.floats(0.0, 1e5), w2=st.floats(0.0, 1e5), soil=st.sampled_from(sorted(SOILS)))
def test_compaction_grows_with_load(w1, w2, soil):
    n, k_c, k_phi = SOILS[soil]
    lo, hi = sorted((w1, w2))
    assert (track_compaction_resistance(lo, B, L, k_c, k_phi, n)
            <= track_compaction_resistance(hi, B, L, k_c, k_phi, n))


@pytest.mark.parametrize("call, name", [
    (lambda: compaction_resistance(-0.01, 5e3, 1.5e6, 0.7, B), "sinkage"),
    (lambda: compaction_resistance(0.01, 5e3, 1.5e6, 0.0, B), "n"),
    (lambda: compaction_resistance(0.01, 5e3, 1.5e6, 0.7, -0.4), "width"),
    (lambda: track_compaction_resistance(-1.0, B, L, 5e3, 1.5e6, 0.7), "weight"),
    (lambda: track_compaction_resistance(W, -0.4, L, 5e3, 1.5e6, 0.7), "width"),
    (lambda: track_compaction_resistance(W, B, 0.0, 5e3, 1.5e6, 0.7), "contact_length"),
    (lambda: track_compaction_resistance(W, B, L, 5e3, 1.5e6, -0.7), "n"),
])
def test_compaction_bad_inputs(call, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        call()


def test_compaction_non_positive_modulus():
    with pytest.raises(InputError, match=r"k_c/width \+ k_phi"):
        compaction_resistance(0.01, -1e6, 1e6, 0.7, B)


# ------------------------------------------------------- derivative of the compaction

@pytest.mark.parametrize("soil", sorted(SOILS))
@pytest.mark.parametrize("z", [1e-3, 0.02, 0.08])
def test_compaction_derivative_closed_form(soil, z):
    # dR_c/dz = b k z^n, written out with math: a division, an add, a pow, two products
    n, k_c, k_phi = SOILS[soil]
    expected = B * (k_c / B + k_phi) * math.pow(z, n)
    out = float(compaction_resistance_derivative(z, k_c, k_phi, n, B))
    assert out == pytest.approx(expected, rel=8 * EPS)


@pytest.mark.parametrize("soil", sorted(SOILS))
@pytest.mark.parametrize("z", [1e-3, 0.02, 0.08])
def test_compaction_derivative_finite_difference(soil, z):
    # central difference, step h = 1e-4 z: truncation n (n - 1)(h/z)^2/6 < 1e-8
    # relative (n <= 1.6), round-off ~ eps z / h ~ 2e-12; 1e-7 covers both
    n, k_c, k_phi = SOILS[soil]
    h = 1e-4 * z
    fd = (float(compaction_resistance(z + h, k_c, k_phi, n, B))
          - float(compaction_resistance(z - h, k_c, k_phi, n, B))) / (2 * h)
    assert float(compaction_resistance_derivative(z, k_c, k_phi, n, B)) == pytest.approx(
        fd, rel=1e-7)


@pytest.mark.parametrize("soil", sorted(SOILS))
def test_compaction_rate_with_the_peak_pressure(soil):
    # the chain of the two companions is dR_c/dp = b z/n (p = k z^n): what a Newton step
    # on the peak pressure needs; a few ulp from each of the pows
    n, k_c, k_phi = SOILS[soil]
    p = 30e3
    z = float(bekker_sinkage(p, k_c, k_phi, n, B))
    rate = (float(compaction_resistance_derivative(z, k_c, k_phi, n, B))
            * float(bekker_sinkage_derivative(p, k_c, k_phi, n, B)))
    assert rate == pytest.approx(B * z / n, rel=64 * EPS / n)


@SETTINGS
@given(p=st.floats(1.0, 1e6), n=st.floats(0.1, 2.0), k_c=st.floats(-1e3, 1e5),
       k_phi=st.floats(1e4, 5e6))
def test_compaction_grows_with_the_peak_pressure_at_rate_bz_over_n(p, n, k_c, k_phi):
    # property: the chained companions are positive and equal b z/n to a few ulp per pow
    z = float(bekker_sinkage(p, k_c, k_phi, n, B))
    rate = (float(compaction_resistance_derivative(z, k_c, k_phi, n, B))
            * float(bekker_sinkage_derivative(p, k_c, k_phi, n, B)))
    assert rate > 0
    assert rate == pytest.approx(B * z / n, rel=64 * EPS / n)


def test_compaction_derivative_limits_shapes_and_checks():
    n, k_c, k_phi = SOILS["sandy loam 15%"]
    assert float(compaction_resistance_derivative(0.0, k_c, k_phi, n, B)) == 0.0
    # n = 1: R_c = b k z^2/2, dR_c/dz = b k z
    assert float(compaction_resistance_derivative(0.02, k_c, k_phi, 1.0, B)) == pytest.approx(
        B * (k_c / B + k_phi) * 0.02, rel=4 * EPS)
    z = np.array([0.0, 0.01, 0.02])
    widths = np.array([[0.2], [0.4]])
    assert compaction_resistance_derivative(z, k_c, k_phi, n, widths).shape == (2, 3)
    assert np.ndim(compaction_resistance_derivative(0.01, k_c, k_phi, n, B)) == 0
    for f in (compaction_resistance, compaction_resistance_derivative):
        # check=False skips the checks of a solver loop, not a bit of the result: the same
        # code on the same arrays in one process, so bit equality is guaranteed (exact)
        np.testing.assert_array_equal(f(z, k_c, k_phi, n, B, check=False),
                                      f(z, k_c, k_phi, n, B))
    with pytest.raises(InputError, match=r"^sinkage = "):
        compaction_resistance_derivative(-0.01, k_c, k_phi, n, B)
    with pytest.raises(InputError, match=r"^n = "):
        compaction_resistance_derivative(0.01, k_c, k_phi, 0.0, B)
    with pytest.raises(InputError, match=r"^width = "):
        compaction_resistance_derivative(0.01, k_c, k_phi, n, -0.4)


# ------------------------------------------------------------------ Bekker rigid wheel

# soil and wheel-load pairs inside Bekker's range (z <= D/4); the others are
# covered by the error and warning tests below
WHEEL_CASES = [(soil, load) for soil in sorted(SOILS) for load in (100.0, 1e3, 6e3)
               if eq_4_19(load, B, R, *SOILS[soil][1:], SOILS[soil][0]) <= R / 2]


def test_wheel_cases_cover_every_soil():
    assert {soil for soil, _ in WHEEL_CASES} == set(SOILS) and len(WHEEL_CASES) >= 12


@pytest.mark.parametrize("soil, load", WHEEL_CASES)
def test_rigid_wheel_sinkage_eq_4_19(soil, load):
    n, k_c, k_phi = SOILS[soil]
    z = eq_4_19(load, B, R, k_c, k_phi, n)
    assert float(rigid_wheel_sinkage(load, B, R, k_c, k_phi, n)) == pytest.approx(
        z, rel=32 * EPS / n)


@pytest.mark.parametrize("soil, load", WHEEL_CASES)
def test_rigid_wheel_resistance_bekker_closed_form(soil, load):
    # Bekker's rigid-wheel compaction resistance (Wong 2008, eq. 2.66) is the
    # compaction work to the sinkage of eq. 4.19: the package computes it so
    n, k_c, k_phi = SOILS[soil]
    expected = bekker_wheel_resistance(load, B, R, k_c, k_phi, n)
    z = rigid_wheel_sinkage(load, B, R, k_c, k_phi, n)
    out = float(compaction_resistance(z, k_c, k_phi, n, B))
    assert out == pytest.approx(expected, rel=64 * EPS / n)


def _arc_load(load, n, k_c, k_phi, width=B, radius=R):
    """b * int Bekker pressure * cos over the arc of contact that eq. 4.13 gives."""
    z0 = float(rigid_wheel_sinkage(load, width, radius, k_c, k_phi, n))
    k = k_c / width + k_phi
    entry = math.acos(1 - z0 / radius)  # eq. 4.13, angle from the vertical

    def vertical(a):  # local sinkage z = r cos(a) - (r - z0)
        return k * max(radius * math.cos(a) - (radius - z0), 0.0) ** n * math.cos(a) * radius

    # the z^n endpoint at entry limits quad to ~1e-10, far below the tolerances
    force, _ = quad(vertical, 0.0, entry, epsabs=0.0, epsrel=1e-10, limit=200)
    return width * force, z0 / (2 * radius)


def _bekker_factor(n):
    # Bekker replaces int_0^1 (1 - u^2)^n du = sqrt(pi) G(n+1) / (2 G(n+3/2)) by its
    # two-term expansion 1 - n/3 = (3 - n)/3 (exact for n = 0 and n = 1)
    exact = math.sqrt(math.pi) * math.gamma(n + 1) / (2 * math.gamma(n + 1.5))
    return exact / (1 - n / 3)


ARC_CASES = [(n, load) for n in (0.2, 0.5, 0.7, 1.0, 1.1, 1.6)
             for load in (10.0, 100.0, 1e3, 6e3)
             if eq_4_19(load, B, R, 5.27e3, 1515.04e3, n) <= R / 2]


@pytest.mark.parametrize("n, load", ARC_CASES)
def test_rigid_wheel_arc_carries_the_load(n, load):
    # Integrating Bekker's pressure over the arc of eq. 4.13 at the sinkage of
    # eq. 4.19 returns the load only to Bekker's two approximations:
    #  - small sinkage, x^2 = D(z0 - z) instead of the circle: measured
    #    relative error -0.19 to -0.45 times z0/D over these soils, so the
    #    bound 0.5 z0/D;
    #  - the (3 - n)/3 factor (see _bekker_factor): -4.7 % at n = 0.7, +24 %
    #    at n = 1.6, zero at n = 1.
    # Default-case soil (n = 0.7), 6 kN on one 0.3 m wheel: the arc carries
    # 6.5 % less than the load (z0/D = 0.055).
    _, k_c, k_phi = SOILS["sandy loam 15%"]
    force, z_over_D = _arc_load(load, n, k_c, k_phi)
    assert abs(force / load / _bekker_factor(n) - 1) <= 0.5 * z_over_D


def test_rigid_wheel_arc_exact_in_the_limit():
    # n = 1, vanishing sinkage: both approximations become exact
    _, k_c, k_phi = SOILS["sandy loam 15%"]
    errors = []
    for load in (1e-2, 1.0, 100.0):
        force, z_over_D = _arc_load(load, 1.0, k_c, k_phi)
        errors.append(abs(force / load - 1))
        assert abs(force / load - 1) <= 0.5 * z_over_D
    assert errors[0] < errors[1] < errors[2] and errors[0] < 1e-4


def test_rigid_wheel_limits_and_shapes():
    n, k_c, k_phi = SOILS["sandy loam 15%"]
    assert float(rigid_wheel_sinkage(0.0, B, R, k_c, k_phi, n)) == 0.0
    loads = np.array([[1e3], [3e3]])
    radii = np.array([0.25, 0.3, 0.4])
    z = rigid_wheel_sinkage(loads, B, radii, k_c, k_phi, n)
    assert z.shape == (2, 3)
    assert z[1, 2] == pytest.approx(eq_4_19(3e3, B, 0.4, k_c, k_phi, n), rel=32 * EPS)
    rc = compaction_resistance(z, k_c, k_phi, n, B)
    assert rc.shape == (2, 3)
    # a larger wheel sinks less and rolls more easily
    assert np.all(np.diff(z, axis=1) < 0) and np.all(np.diff(rc, axis=1) < 0)


@pytest.mark.parametrize("n", [3.0, 3.5])
def test_rigid_wheel_n_at_least_3(n):
    with pytest.raises(InputError, match=r"^n = "):
        rigid_wheel_sinkage(1e3, B, R, 5e3, 1.5e6, n)


def test_rigid_wheel_sinks_deeper_than_radius():
    n, k_c, k_phi = SOILS["sandy loam 22%"]  # n = 0.2: 10 kN sink a 0.3 m wheel 0.6 m
    assert eq_4_19(10e3, B, R, k_c, k_phi, n) > R
    with pytest.raises(InputError, match=r"sinkage = .* deeper than the wheel radius"):
        rigid_wheel_sinkage(10e3, B, R, k_c, k_phi, n)
    with pytest.raises(InputError, match="sinkage"):
        rigid_wheel_sinkage([100.0, 10e3], B, R, k_c, k_phi, n)


def test_rigid_wheel_warns_beyond_quarter_diameter():
    n, k_c, k_phi = SOILS["sandy loam 15%"]
    load = 50e3  # z = 0.19 m on a 0.3 m wheel: between D/4 and r
    assert R / 2 < eq_4_19(load, B, R, k_c, k_phi, n) < R
    with pytest.warns(UserWarning, match="small-sinkage"):
        z = rigid_wheel_sinkage(load, B, R, k_c, k_phi, n)
    assert float(z) == pytest.approx(eq_4_19(load, B, R, k_c, k_phi, n), rel=32 * EPS)


@pytest.mark.parametrize("call, name", [
    (lambda f: f(-1.0, B, R, 5e3, 1.5e6, 0.7), "load"),
    (lambda f: f(1e3, -0.4, R, 5e3, 1.5e6, 0.7), "width"),
    (lambda f: f(1e3, B, 0.0, 5e3, 1.5e6, 0.7), "wheel_radius"),
    (lambda f: f(1e3, B, R, 5e3, 1.5e6, 0.0), "n"),
])
def test_rigid_wheel_bad_inputs(call, name):
    with pytest.raises(InputError, match=rf"^{name} = "):
        call(rigid_wheel_sinkage)
