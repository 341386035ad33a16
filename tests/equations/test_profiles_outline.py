"""Tests of the outlines of trackcalc.equations.profiles: the span arc, rigid_outline,
flexible_outline (the whole track of a solved state, which the plots draw)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from trackcalc.equations.profiles import (
    _circular_arc,
    flexible_outline,
    flexible_profile,
    rigid_outline,
    rigid_profile,
)
from trackcalc.equations.quadrature import graded_rule

R, LW = 0.3, 1.2  # the default case's wheel radius and spacing [m]
RULE = graded_rule(4, 0.7, both=True)

ANGLES = ("entry_angle_front_deg", "exit_angle_front_deg", "entry_angle_rear_deg",
          "exit_angle_rear_deg")


def _distance_to_path(px, pz, x, z):
    """Distance of each point (px, pz) to the polyline (x, z)."""
    ax_, az = x[:-1], z[:-1]
    dx, dz = np.diff(x), np.diff(z)
    t = ((px[:, None] - ax_) * dx + (pz[:, None] - az) * dz) / (dx**2 + dz**2)
    t = np.clip(t, 0.0, 1.0)
    return np.min(np.hypot(ax_ + t * dx - px[:, None], az + t * dz - pz[:, None]), axis=1)


def _outline_of(profile, k=0):
    """flexible_outline of state k of a flexible_profile, from the profile's own angles."""
    info = profile.info
    return flexible_outline(R, LW, FRONT[k], REAR[k], float(info["tilt_deg"][k]),
                            *(float(info[a][k]) for a in ANGLES))


FRONT = np.array([0.013, 0.02, 0.05, 0.1])
REAR = np.array([0.023, 0.03, 0.05, 0.12])


# ---------------------------------------------------------------------------
# the span arc (_circular_arc)
# ---------------------------------------------------------------------------

def test_circular_arc_quarter_circle():
    # a quarter of the unit circle from its bottom, heading along x: closed form
    x, z, slope = _circular_arc(0.0, 0.0, 0.0, 1.0, np.pi / 2)
    assert x == pytest.approx(1.0, abs=1e-15)
    assert z == pytest.approx(1.0, abs=1e-15)
    assert slope == pytest.approx(np.pi / 2, abs=1e-15)


def test_circular_arc_straight_line_needs_no_special_case():
    s = np.linspace(0.0, 2.0, 5)
    x, z, slope = _circular_arc(1.0, 0.5, 0.3, 0.0, s)
    np.testing.assert_allclose(x, 1.0 + s * np.cos(0.3), rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(z, 0.5 + s * np.sin(0.3), rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(slope, np.full(5, 0.3))


@settings(max_examples=50, deadline=None)
@given(st.floats(-0.5, 0.5), st.floats(0.01, 5.0), st.floats(0.0, 1.0))
def test_circular_arc_points_lie_on_the_circle(slope0, curvature, fraction):
    # the centre is a radius along the normal (-sin, cos) of the start's direction
    s = fraction * np.pi / curvature  # up to half the circle
    x, z, slope = _circular_arc(0.2, 0.1, slope0, curvature, s)
    cx, cz = 0.2 - np.sin(slope0) / curvature, 0.1 + np.cos(slope0) / curvature
    assert np.hypot(x - cx, z - cz) == pytest.approx(1.0 / curvature, rel=1e-12)
    assert slope == pytest.approx(slope0 + curvature * s, rel=1e-15, abs=1e-15)


def test_circular_arc_broadcasts():
    s = np.linspace(0.0, 1.0, 7)
    x, z, slope = _circular_arc(np.zeros((3, 1)), np.zeros((3, 1)), np.zeros((3, 1)),
                               np.array([[0.0], [0.5], [1.0]]), s)
    assert x.shape == z.shape == slope.shape == (3, 7)
    x1, z1, _ = _circular_arc(0.0, 0.0, 0.0, 0.5, s)
    np.testing.assert_array_equal(x[1], x1)
    np.testing.assert_array_equal(z[1], z1)


# ---------------------------------------------------------------------------
# rigid_outline
# ---------------------------------------------------------------------------

def test_rigid_outline_is_the_tilted_plate():
    x, z = rigid_outline(1.5, 0.02, 1.0)
    u = np.linspace(0.0, 1.5, 201)
    b = np.radians(1.0)
    np.testing.assert_allclose(x, u * np.cos(b), rtol=1e-15, atol=0)
    np.testing.assert_allclose(z, 0.02 + u * np.sin(b), rtol=1e-15, atol=0)


def test_rigid_outline_holds_the_profile_nodes():
    zf, tilt = np.array([0.02, -0.005]), np.radians([1.0, 2.0])  # the second front is lifted
    prof = rigid_profile(zf, tilt, 1.5, graded_rule(4, 0.7))
    x, z = rigid_outline(1.5, zf, np.degrees(tilt))
    assert x.shape == (2, 201)
    for k in range(2):
        px, pz = prof.x_origin[k] + prof.x[k], prof.z[k]
        assert np.max(_distance_to_path(px, pz, x[k], z[k])) < 1e-12


# ---------------------------------------------------------------------------
# flexible_outline
# ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def profile():
    return flexible_profile(FRONT, REAR, R, LW, RULE)


@pytest.mark.parametrize("k", range(len(FRONT)))
def test_flexible_outline_points_and_wheels(profile, k):
    o = _outline_of(profile, k)
    (xf, zf), (xr, zr) = o["front_wheel"], o["rear_wheel"]
    beta = np.radians(profile.info["tilt_deg"][k])
    # the centres a radius above the wheel bottoms, one spacing apart along the tilt
    assert (xf, zf) == (0.0, pytest.approx(FRONT[k] - R, abs=1e-15))
    assert zr == pytest.approx(REAR[k] - R, abs=1e-15)
    assert np.hypot(xr - xf, zr - zf) == pytest.approx(LW, rel=1e-12)
    assert xr == pytest.approx(LW * np.cos(beta), rel=1e-15)
    # A on the surface (eq. 4.13); A, C on the front rim, F, H on the rear one
    pts = o["points"]
    assert pts["A"][1] == pytest.approx(0.0, abs=1e-15)
    for name, (cx, cz) in (("A", (xf, zf)), ("C", (xf, zf)), ("F", (xr, zr)), ("H", (xr, zr))):
        assert np.hypot(pts[name][0] - cx, pts[name][1] - cz) == pytest.approx(R, rel=1e-12)
    # H at the exit angle or, if shallower, where the rim meets the surface
    assert pts["H"][1] >= -1e-15
    # the path closes, and the underside runs from A to H through C and F
    tx, tz = o["track"]
    assert (tx[0], tz[0]) == (tx[-1], tz[-1])
    ux, uz = o["underside"]
    assert (ux[0], uz[0]) == pts["A"] and (ux[-1], uz[-1]) == pts["H"]
    for name in "CF":
        assert np.min(np.hypot(ux - pts[name][0], uz - pts[name][1])) == 0.0


@pytest.mark.parametrize("k", range(len(FRONT)))
def test_flexible_outline_span_joins_the_wheels(profile, k):
    """The arc from C, its slope turning by alpha_2f + alpha_1r, ends at F (eqs. 4.14, 4.18)."""
    o = _outline_of(profile, k)
    ux, uz = o["underside"]
    C, F = o["points"]["C"], o["points"]["F"]
    i_c = int(np.flatnonzero((ux == C[0]) & (uz == C[1]))[0])
    i_f = int(np.flatnonzero((ux == F[0]) & (uz == F[1]))[0])
    span = np.hypot(np.diff(ux[i_c:i_f + 1]), np.diff(uz[i_c:i_f + 1]))
    assert span.size == 120  # 121 points of the span, its end points the rims'
    # equal steps of arc length give equal chords, the last one, to the rear wheel's F,
    # too: the arc meets the rim where the geometry puts F (round-off of the angles,
    # which the sweep gives in degrees: about 1e-13)
    assert span.max() == pytest.approx(span.min(), rel=1e-9)


@pytest.mark.parametrize("k", range(len(FRONT)))
def test_flexible_outline_holds_the_profile_nodes(profile, k):
    o = _outline_of(profile, k)
    px = profile.x_origin[k] + profile.x[k]
    pz = profile.z[k]
    # the chords of the sampled arcs are off the true curve by up to r (dpsi)^2 / 8
    assert np.max(_distance_to_path(px, pz, *o["underside"])) < 3e-5
    assert np.max(_distance_to_path(px, pz, *o["track"])) < 3e-5


def test_flexible_outline_broadcasts_over_states(profile):
    info = profile.info
    o = flexible_outline(R, LW, FRONT, REAR, info["tilt_deg"], *(info[a] for a in ANGLES))
    assert o["track"][0].shape == (len(FRONT), 602)
    assert o["underside"][1].shape == (len(FRONT), 361)
    assert o["points"]["C"][0].shape == (len(FRONT),)
    for k in range(len(FRONT)):
        one = _outline_of(profile, k)
        for key in ("track", "underside"):
            for a, b in zip(o[key], one[key], strict=True):
                np.testing.assert_allclose(a[k], b, rtol=1e-14, atol=1e-15)
