"""The multi-peak model: Wong's p = pbar [1 + cos(2 N pi x / L)] under road wheels.

The thrust is the shared integrator's (``integrate_contact_stresses`` on the
flat contact); it is checked against the closed form
``trackcalc.equations.contact.multipeak_thrust`` (exact: 1e-9 asked, round-off
measured) and against an independent 50-digit closed form (tests/closed_forms.py).
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_forms import multipeak_thrust as multipeak_50_digits  # tests/closed_forms.py

import trackcalc
from trackcalc.equations.contact import multipeak_thrust, uniform_thrust
from trackcalc.equations.quadrature import graded_nodes, grading_levels
from trackcalc.equations.resistance import compaction_resistance
from trackcalc.equations.soil import bekker_sinkage
from trackcalc.models.batch import batch_sweep
from trackcalc.models.flat import flat_nodes, multipeak_track, uniform_track

SLIPS = np.array([0.0, 1e-4, 0.003, 0.02, 0.1, 0.2, 0.37, 0.6, 1.0])


def closed(case, slip):
    s, tr, sh = case.soil, case.track, case.shear_law
    return multipeak_thrust(slip, case.track_load, tr.contact_length, tr.width, sh.cohesion,
                            sh.angle, s.K, tr.road_wheels - 1)


@pytest.mark.parametrize("wheels", list(range(2, 12)))  # N = 1 ... 10
@pytest.mark.parametrize("K", [0.025, 0.0015, 0.3])  # L/K = 60, 1000, 5
def test_thrust_by_the_integrator_is_the_closed_form(wheels, K):
    # exact rule: 1e-9 asked of the contract; measured below 1e-14 for N <= 20
    case = trackcalc.default_case().replace(track__road_wheels=wheels, soil__K=K)
    r = multipeak_track(case, SLIPS)
    ref = closed(case, SLIPS)
    np.testing.assert_allclose(r["soil_thrust"], ref, rtol=1e-9, atol=0)
    assert float(r["soil_thrust"][0]) == 0.0
    for i, got in zip(SLIPS[1:], r["soil_thrust"][1:], strict=True):
        tr, sh = case.track, case.shear_law
        ref50 = multipeak_50_digits(tr.contact_length, K, float(i), case.track_load,
                                    sh.cohesion, np.tan(np.radians(sh.angle)), tr.width,
                                    wheels - 1)
        assert got == pytest.approx(ref50, rel=1e-12)


def test_the_soil_shear_law_form_too():
    # [track] shear = "soil": c and phi in place of c_a and delta, same closed form
    case = trackcalc.default_case().replace(track__shear="soil", track__road_wheels=4)
    assert case.shear_law.keys == ("c", "phi")
    r = multipeak_track(case, SLIPS)
    np.testing.assert_allclose(r["soil_thrust"], closed(case, SLIPS), rtol=1e-12)


@pytest.mark.parametrize("N", range(1, 11))
def test_node_rule_converges_and_resolves_every_period(N):
    # panels no wider than one wheel spacing L/N; splitting them further changes the
    # thrust by round-off only, while the graded panels alone fail beyond about N = 7
    case = trackcalc.default_case().replace(track__road_wheels=N + 1)
    t, w = flat_nodes(case, "multipeak")
    widths = np.diff(np.unique(np.round(np.r_[0.0, t, 1.0], 15)))
    assert t.size >= 16 * N and widths.max() <= 1.0 / N  # 16 nodes in each period at least
    base = multipeak_track(case, SLIPS)["soil_thrust"]
    finer = case.replace(soil__K=case.soil.K)  # the same case, on a rule twice as fine:
    levels = grading_levels(case.track.contact_length / case.soil.K)
    t2, w2 = graded_nodes(levels + 1, max_panel=0.5 / N)
    from trackcalc.models.flat import flat_points
    out, _ = flat_points(finer, "multipeak", SLIPS, t2, w2)
    np.testing.assert_allclose(base, out["soil_thrust"], rtol=1e-13, atol=1e-10)


def test_default_nodes_are_the_uniform_models_for_two_and_three_wheels():
    case = trackcalc.default_case()
    for wheels in (2, 3):
        t, w = flat_nodes(case.replace(track__road_wheels=wheels), "multipeak")
        t0, w0 = flat_nodes(case)
        assert np.array_equal(t, t0) and np.array_equal(w, w0)


def test_thrust_tends_to_the_uniform_one_and_stays_below_it():
    # the peaks at both ends put normal load where the shear displacement j = i x is small
    # (the front): there the friction limit c_a + p tan(delta) is mobilised least, so the
    # thrust is below the uniform pressure's; the deficit falls like 1/N^2
    case = trackcalc.default_case()
    slips = SLIPS[1:]
    uniform = uniform_track(case, slips)["soil_thrust"]
    gaps = []
    for wheels in (2, 3, 5, 9, 17, 65):
        thrust = multipeak_track(case.replace(track__road_wheels=wheels), slips)["soil_thrust"]
        gaps.append(uniform - thrust)
    assert all(np.all(g > 0) for g in gaps)
    assert all(np.all(a > b) for a, b in zip(gaps, gaps[1:], strict=False))
    assert np.max(gaps[-1] / uniform) < 2e-3
    # the uniform track's own thrust is Wong's closed form: the limit is that one
    np.testing.assert_allclose(uniform, uniform_thrust(slips, case.track_load, 1.5, 0.4,
                                                       2690.0, 29.9, 0.025), rtol=1e-12)


@pytest.mark.parametrize("wheels", [2, 4, 11])
def test_mean_pressure_is_pbar_and_the_load_is_carried(wheels):
    case = trackcalc.default_case().replace(track__road_wheels=wheels)
    r = multipeak_track(case, SLIPS)
    np.testing.assert_allclose(r["vertical_force"], case.track_load, rtol=1e-13)
    np.testing.assert_allclose(r["vertical_residual"], 0.0, atol=1e-9 * case.track_load)
    prof = trackcalc.contact_profile(case, "multipeak", 0.2)
    pbar = case.track_load / (case.track.width * case.track.contact_length)
    mean = float((prof.weight_m * prof.pressure_Pa).sum()) / case.track.contact_length
    assert mean == pytest.approx(pbar, rel=1e-13)
    assert prof.pressure_Pa.max() == pytest.approx(2 * pbar, rel=1e-3)  # nodes near the peaks
    assert prof.pressure_Pa.min() >= 0.0
    assert np.allclose(r["centre_of_pressure"], 0.75) and not r["partial_contact"].any()


def test_compaction_resistance_from_the_peak_pressure():
    # the deepest sinkage is under the wheels, at 2 pbar (eq. 2.1), and eq. 4.30 of it
    case = trackcalc.default_case().replace(track__road_wheels=3)
    s, tr = case.soil, case.track
    r = multipeak_track(case, [0.0, 0.3])
    pbar = case.track_load / (tr.width * tr.contact_length)
    z = float(bekker_sinkage(2 * pbar, s.k_c, s.k_phi, s.n, tr.width))
    np.testing.assert_allclose(r["max_sinkage"], z, rtol=1e-15)
    np.testing.assert_allclose(r["external_resistance"],
                               compaction_resistance(z, s.k_c, s.k_phi, s.n, tr.width),
                               rtol=1e-15)
    assert np.all(r["peak_pressure"] == 2 * pbar)
    # deeper than the uniform track's, so more resistance
    assert np.all(r["external_resistance"] > uniform_track(case, [0.0, 0.3])["external_resistance"])


def test_vectorised_in_slip_and_shapes():
    case = trackcalc.default_case().replace(track__road_wheels=4)
    whole = multipeak_track(case, SLIPS)
    one_by_one = np.array([float(multipeak_track(case, i)["drawbar_pull"]) for i in SLIPS])
    np.testing.assert_allclose(whole["drawbar_pull"], one_by_one, rtol=1e-14, atol=1e-9)
    grid = multipeak_track(case, SLIPS.reshape(3, 3))
    assert grid["drawbar_pull"].shape == (3, 3)
    assert np.shape(multipeak_track(case, 0.2)["drawbar_pull"]) == ()


def test_drive_limit_internal_losses_and_pull_go_through_track_result():
    case = trackcalc.default_case().replace(track__pretension="1 kN", track__road_wheels=3)
    r = multipeak_track(case, SLIPS)
    limit = 1e3 * (np.exp(0.5 * np.pi) - 1)  # eq. 4.32 as corrected, mu = 0.5, 180 deg
    np.testing.assert_allclose(r["tractive_effort"], np.minimum(r["soil_thrust"], limit),
                               rtol=1e-15)
    assert r["drive_limited"][-1] and not r["drive_limited"][0]
    np.testing.assert_allclose(r["internal_resistance"], 0.03 * r["tractive_effort"],
                               rtol=1e-15)
    np.testing.assert_allclose(r["drawbar_pull"], r["tractive_effort"]
                               - r["external_resistance"] - r["internal_resistance"],
                               rtol=1e-12, atol=1e-9)


def test_sweep_and_batch_sweep_agree():
    case = trackcalc.default_case().replace(track__road_wheels=5)
    df = trackcalc.sweep(case, ["uniform", "multipeak"], [0.05, 0.2])
    mp = df[df.model == "multipeak"]
    assert len(mp) == 2 and np.isfinite(mp.drawbar_pull_N).all()
    b = batch_sweep(case, "multipeak", ["soil.K", "track.width"],
                    [[0.025, 0.4], [0.04, 0.5], [-1.0, 0.4]], [0.05, 0.2])
    np.testing.assert_allclose(b.columns["drawbar_pull_N"][0], mp.drawbar_pull_N, rtol=1e-9)
    other = trackcalc.sweep(case.replace(soil__K=0.04, track__width=0.5), "multipeak",
                            [0.05, 0.2])
    np.testing.assert_allclose(b.columns["drawbar_pull_N"][1], other.drawbar_pull_N,
                               rtol=1e-9)
    assert b.ok.tolist() == [True, True, False] and "[soil] K" in b.errors[2]


def test_contact_ends_give_the_peaks_at_both_wheels():
    case = trackcalc.default_case().replace(track__road_wheels=3)
    sol = trackcalc.models.contact_solution(case, "multipeak", 0.2)
    pbar = case.track_load / (case.track.width * case.track.contact_length)
    e = sol.ends.iloc[0]
    assert e.start_pressure_Pa == pytest.approx(2 * pbar, rel=1e-12)
    assert e.end_pressure_Pa == pytest.approx(2 * pbar, rel=1e-12)
    assert (e.start_x_m, e.end_x_m) == (0.0, pytest.approx(1.5, rel=1e-12))
