"""Tests of what trackcalc.models.sweep hands the plots: contact_solution (one solve: the
profile, the ends of its stretches of contact and the sweep's row), contact_ends,
contact_stretches and track_outline."""

import importlib
import warnings

import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc.core.errors import InputError
from trackcalc.equations.geometry import entry_angle
from trackcalc.equations.soil import (
    bekker_pressure,
    bekker_sinkage,
    shear_stress_development,
)
from trackcalc.models import contact_ends, contact_profile, contact_solution, sweep, track_outline
from trackcalc.models.sweep import END_COLUMNS, contact_stretches

MODELS = ("uniform", "trapezoidal", "rigid", "flexible")
SLIPS = (0.0, 0.07, 0.3, 0.6)
VARIANTS = {
    "default": {},
    "soil shear": {"track__shear": "soil"},
    "fixed tilt": {"track__tilt": 1.0},
    "hitch": {"vehicle__drawbar_height": "0.45 m", "vehicle__cg_ahead": "0.12 m"},
    "okello": {"track__exit_rule": "okello", "track__okello_C": 0.25},
}


def _case(variant):
    base = trackcalc.default_case()
    return base.replace(**VARIANTS[variant]) if VARIANTS[variant] else base


def _solutions(case, model, sinkage=None):
    """contact_solution at each of SLIPS that has a state (at least two of them)."""
    out = []
    for slip in SLIPS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Bekker's small-sinkage advisory
            try:
                out.append(contact_solution(case, model, slip, sinkage=sinkage))
            except trackcalc.TrackcalcError:  # no equilibrium at this slip: nothing to check
                pass
    assert len(out) >= 2
    return out


def _close(a, b):
    """Equal to 1e-12 relative to the largest magnitude (round-off of reordered sums)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(float(np.max(np.abs(a))), float(np.max(np.abs(b))), 1e-300)
    np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-12 * scale)


# ---------------------------------------------------------------------------
# What the plots computed themselves up to e55e2fa (trackcalc/ui/plotting.py), kept here
# as the reference the models' results must reproduce
# ---------------------------------------------------------------------------

def _old_runs(arc, weights):
    gap = np.flatnonzero(np.diff(arc) > weights[:-1] + weights[1:])
    cuts = np.concatenate([[0], gap + 1, [arc.size]])
    return list(zip(cuts[:-1].tolist(), cuts[1:].tolist(), strict=True))


def _old_through(values, arc, at, i, j):
    if arc[j] == arc[i]:
        return values[i]
    return values[i] + (values[j] - values[i]) * (at - arc[i]) / (arc[j] - arc[i])


def _old_shear_kpa(case, pressure_kpa, displacement):
    limit = case.shear_law.strength(1e3 * np.asarray(pressure_kpa, dtype=float))
    return shear_stress_development(limit, np.maximum(displacement, 0.0), case.soil.K) / 1e3


def _old_ends(case, model, prof):
    """[(x, p [kPa], tau [kPa]) at the start, at the end] of each stretch, as the plot had it."""
    ln = prof["l_m"].to_numpy(dtype=float)
    xn = prof["x_m"].to_numpy(dtype=float)
    jn = prof["shear_displacement_m"].to_numpy(dtype=float)
    pn = prof["pressure_Pa"].to_numpy(dtype=float) / 1e3
    if model in ("uniform", "trapezoidal"):
        loaded = float(prof["weight_m"].sum())
        start, end = max(0.0, _old_through(xn, ln, 0.0, 0, 1)), _old_through(xn, ln, loaded,
                                                                              -1, -2)
        p_start = max(0.0, _old_through(pn, ln, 0.0, 0, 1))
        p_end = max(0.0, _old_through(pn, ln, loaded, -1, -2))
        t_start = float(_old_shear_kpa(case, p_start, _old_through(jn, ln, 0.0, 0, 1)))
        t_end = float(_old_shear_kpa(case, p_end, _old_through(jn, ln, loaded, -1, -2)))
        return [((start, p_start, t_start), (end, p_end, t_end))]
    s, tr = case.soil, case.track
    zn = prof["z_m"].to_numpy(dtype=float)
    wn = prof["weight_m"].to_numpy(dtype=float)
    wp = prof["pressure_weight_m"].to_numpy(dtype=float)
    at_surface = np.abs(wp - wn) > 1e-12 * np.abs(wn)
    out, previous_end = [], 0.0
    for k, (a, b) in enumerate(_old_runs(ln, wn)):
        i0, i1 = a, min(a + 1, b - 1)
        if k == 0:
            l_start = 0.0
        else:
            dz = zn[i1] - zn[i0]
            l_start = ln[i0] - zn[i0] * (ln[i1] - ln[i0]) / dz if dz > 0 else ln[i0]
            l_start = min(max(l_start, previous_end), ln[i0])
        l_end = l_start + float(wn[a:b].sum())
        previous_end = l_end
        ends = []
        for at, i, j in ((l_start, i0, i1), (l_end, b - 1, max(b - 2, a))):
            x_e = _old_through(xn, ln, at, i, j)
            z_e = 0.0 if at_surface[i] else max(0.0, _old_through(zn, ln, at, i, j))
            p_e = float(bekker_pressure(z_e, s.k_c, s.k_phi, s.n, tr.width)) / 1e3
            t_e = float(_old_shear_kpa(case, p_e, _old_through(jn, ln, at, i, j)))
            ends.append((x_e, p_e, t_e))
        out.append(tuple(ends))
    return out


def _old_outline(case, model, state):
    """(track, underside, points) as (x, height) pairs, as the plot had them."""
    tr = case.track
    zf, zr = float(state["front_sinkage_m"]), float(state["rear_sinkage_m"])
    beta = np.radians(float(state["tilt_deg"]))
    if model == "rigid":
        u = np.linspace(0.0, tr.contact_length, 201)
        under = (u * np.cos(beta), -zf - u * np.sin(beta))
        return under, under, {}
    r, lw = tr.wheel_radius, tr.wheel_spacing
    a1f, a2f, a1r, a2r = (np.radians(float(state[f"{k}_deg"])) for k in (
        "entry_angle_front", "exit_angle_front", "entry_angle_rear", "exit_angle_rear"))
    front, rear = (0.0, r - zf), (lw * np.cos(beta), r - zr)

    def rim(centre, psi):
        psi = np.asarray(psi, dtype=float)
        return centre[0] + r * np.sin(psi), centre[1] - r * np.cos(psi)

    C, F = rim(front, a2f), rim(rear, -a1r)
    half = 0.5 * (a2f + a1r)
    t = np.linspace(0.0, 1.0, 121)
    chord = np.hypot(F[0] - C[0], F[1] - C[1]) * t * np.sinc(half * t / np.pi) / np.sinc(
        half / np.pi)
    slope = -a2f + half * t
    span = (C[0] + chord * np.cos(slope), C[1] - chord * np.sin(slope))
    psi_h = min(a2r, float(np.radians(entry_angle(max(zr, 0.0), r))))
    around_front = rim(front, np.linspace(-np.pi - beta, a2f, 241))
    around_rear = rim(rear, np.linspace(-a1r, np.pi - beta, 241))
    track = tuple(np.concatenate([f[:], s[1:-1], b[:], f[:1]]) for f, s, b in zip(
        around_front, span, around_rear, strict=True))
    under_front = rim(front, np.linspace(-a1f, a2f, 121))
    under_rear = rim(rear, np.linspace(-a1r, psi_h, 121))
    under = tuple(np.concatenate([f, s[1:-1], b]) for f, s, b in zip(
        under_front, span, under_rear, strict=True))
    points = {"A": rim(front, -a1f), "C": C, "F": F, "H": rim(rear, psi_h)}
    return track, under, points


# ---------------------------------------------------------------------------
# contact_solution: one solve, the same profile and sweep row
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("sinkage", ["equilibrium", "chapter"])
def test_solution_is_the_profile_and_the_sweep_row(model, sinkage):
    case = trackcalc.default_case()
    sol = contact_solution(case, model, 0.2, sinkage=sinkage)
    assert sol.model == model and sol.slip == 0.2
    # the same computation as contact_profile and sweep: equal to round-off, and in fact
    # bit for bit (bench/compare_refactor.py checks contact_profile itself)
    pd.testing.assert_frame_equal(sol.profile, contact_profile(case, model, 0.2, sinkage=sinkage),
                                  check_exact=False, rtol=1e-12, atol=0.0)
    row = sweep(case, model, [0.2], sinkage=sinkage).iloc[0]
    assert list(sol.state.index) == list(row.index)
    assert sol.state["model"] == model
    numeric = [k for k in row.index if k != "model"]
    _close(sol.state[numeric].to_numpy(dtype=float), row[numeric].to_numpy(dtype=float))


def test_one_solve_gives_profile_ends_and_state(monkeypatch):
    sweep_module = importlib.import_module("trackcalc.models.sweep")  # the name is a function's
    calls = []
    real = sweep_module.solve_wheeled
    monkeypatch.setattr(sweep_module, "solve_wheeled",
                        lambda *a, **k: calls.append(a[2]) or real(*a, **k))
    contact_solution(trackcalc.default_case(), "flexible", 0.3)
    assert calls == ["flexible"]


def test_unknown_model_and_slip_are_input_errors():
    case = trackcalc.default_case()
    with pytest.raises(InputError, match="unknown model"):
        contact_solution(case, "tracked", 0.2)
    with pytest.raises(InputError, match="one slip"):
        contact_solution(case, "uniform", [0.1, 0.2])
    with pytest.raises(InputError, match="unknown model"):
        contact_ends(case, "tracked", contact_profile(case, "uniform", 0.2))
    with pytest.raises(InputError, match="rigid and flexible"):
        track_outline(case, "uniform", sweep(case, "uniform", [0.2]).iloc[0])


# ---------------------------------------------------------------------------
# contact_ends and contact_stretches
# ---------------------------------------------------------------------------

def test_stretches_of_a_lifted_span():
    case = trackcalc.default_case()
    sol = contact_solution(case, "flexible", 0.2)
    assert bool(sol.state["partial_contact"])  # the span lifts out of the soil here
    runs = contact_stretches(sol.profile)
    assert runs == [(0, runs[0][1]), (runs[0][1], len(sol.profile))]
    assert sol.ends[["first_node", "stop_node"]].to_numpy().tolist() == [list(r) for r in runs]
    assert contact_stretches(contact_profile(case, "uniform", 0.2)) == [(0, 64)]


def test_ends_columns():
    sol = contact_solution(trackcalc.default_case(), "rigid", 0.2)
    assert list(sol.ends.columns) == ["first_node", "stop_node"] + [
        f"{end}_{c}" for end in ("start", "end") for c in END_COLUMNS]
    assert sol.ends["first_node"].dtype.kind == "i"


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("model", MODELS)
def test_end_stresses_are_the_soil_laws_at_the_end_sinkages(variant, model):
    case = _case(variant)
    s, law = case.soil, case.shear_law
    for sol in _solutions(case, model, None):
        prof, ends = sol.profile, sol.ends
        ln = prof["l_m"].to_numpy()
        for e in ("start", "end"):
            z, p = ends[f"{e}_z_m"].to_numpy(), ends[f"{e}_pressure_Pa"].to_numpy()
            j = ends[f"{e}_shear_displacement_m"].to_numpy()
            assert np.all(z >= 0.0) and np.all(p >= 0.0) and np.all(j >= 0.0)
            # eq. 2.1 at the end's sinkage (for the flat models the sinkage of its pressure)
            _close(p, bekker_pressure(z, s.k_c, s.k_phi, s.n, case.track.width))
            if model in ("uniform", "trapezoidal"):
                _close(z, bekker_sinkage(p, s.k_c, s.k_phi, s.n, case.track.width))
            # eqs. 4.1/2.11 and 4.2 (or 2.6) at the end's pressure and displacement
            _close(ends[f"{e}_shear_stress_Pa"].to_numpy(),
                   shear_stress_development(law.strength(p), j, s.K))
        # the ends lie beyond the outermost nodes of their stretch, the first at l = 0
        assert ends["start_l_m"].iloc[0] == 0.0
        for row in ends.itertuples():
            a, b = row.first_node, row.stop_node
            assert row.start_l_m <= ln[a] and row.end_l_m >= ln[b - 1]
            weights = prof["weight_m"].to_numpy()[a:b].sum()
            assert row.end_l_m - row.start_l_m == pytest.approx(weights, rel=1e-12)


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("sinkage", ["equilibrium", "chapter"])
@pytest.mark.parametrize("model", MODELS)
def test_ends_are_what_the_plots_computed_before(variant, sinkage, model):
    case = _case(variant)
    for sol in _solutions(case, model, sinkage):
        old = _old_ends(case, model, sol.profile)
        assert len(old) == len(sol.ends)
        for (start, end), row in zip(old, sol.ends.itertuples(), strict=True):
            new = ((row.start_x_m, row.start_pressure_Pa / 1e3, row.start_shear_stress_Pa / 1e3),
                   (row.end_x_m, row.end_pressure_Pa / 1e3, row.end_shear_stress_Pa / 1e3))
            _close(np.array([start, end]), np.array(new))


# ---------------------------------------------------------------------------
# track_outline: the outline of equations.profiles for a case's state
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("sinkage", ["equilibrium", "chapter"])
@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_outline_is_what_the_plots_computed_before(variant, sinkage, model):
    case = _case(variant)
    for sol in _solutions(case, model, sinkage):
        track, under, points = _old_outline(case, model, sol.state)
        new = track_outline(case, model, sol.state)
        for old_xy, new_xz in ((track, new["track"]), (under, new["underside"])):
            assert new_xz[0].shape == old_xy[0].shape
            _close(new_xz[0], old_xy[0])
            _close(-new_xz[1], old_xy[1])  # the models' sinkage is the drawing's depth
        for name, (x, y) in points.items():
            px, pz = new["points"][name]
            _close([px, -pz], [x, y])
