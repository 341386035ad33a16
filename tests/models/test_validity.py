"""Cases no track can have: refused before the models run, or at the slip that breaks them.

The reproducers come from a fuzzer's run through ``load_case`` + ``sweep``
(issue 10): bare numbers for k_c, k_phi in kN units, absurd weights and
numbers of tracks, overflowing moduli.  Each must end in one TrackcalcError
that names the parameters, never in a sinkage of metres, a raw numpy/scipy
error, a RuntimeWarning or a NaN.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import trackcalc
from trackcalc import InputError, PlausibilityWarning, SolverError, TrackcalcError
from trackcalc.models.validity import (
    MIN_PRESSURE,
    MIN_SINKAGE,
    check_load_bearing,
    check_sinkage,
    mean_pressure,
    static_sinkage,
)

MODELS = ["uniform", "trapezoidal", "rigid", "flexible"]


def test_static_sinkage_is_bekker_under_the_mean_pressure(module_case):
    s, tr = module_case.soil, module_case.track
    p = module_case.track_load / (tr.width * tr.contact_length)
    expected = (p / (s.k_c / tr.width + s.k_phi)) ** (1.0 / s.n)  # eq. 2.1 inverted
    assert static_sinkage(module_case) == pytest.approx(expected, rel=1e-14)
    # check_load_bearing returns that call's value
    assert check_load_bearing(module_case) == static_sinkage(module_case)


@pytest.mark.parametrize("model", MODELS)
def test_kN_numbers_taken_as_N_are_refused_with_a_hint(module_case, model):
    soft = module_case.replace(soil__k_c=5.27, soil__k_phi=1515.04)  # Wong's table values, bare
    with pytest.raises(InputError) as info:
        trackcalc.sweep(soft, model, [0.0, 0.2])
    msg = str(info.value)
    assert msg.startswith("the soil is too soft for the load: the track would sink 39.3998 m")
    for words in ("wheel radius 0.3 m", "weight = 24000 N", "k_c = 5.27", "k_phi = 1515.04",
                  "n = 0.7", 'write "5.27 kN/m^(n+1)" and "1515.04 kN/m^(n+2)"'):
        assert words in msg, words
    assert "\n" not in msg


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("changes, words", [
    ({"soil__k_phi": 10.0, "soil__k_c": 0.0}, "too soft"),
    ({"vehicle__weight": 1e9}, "would sink 8118.53 m"),
    ({"vehicle__weight": 1e308}, "would sink without bound"),
    ({"vehicle__weight": 1e-6}, "the load does not sink the track"),
    ({"vehicle__weight": 5e-324}, "the load does not sink the track"),
    ({"vehicle__tracks": 10**12}, "tracks = 1000000000000"),
])
def test_absurd_loads_end_in_one_named_error(module_case, model, changes, words):
    case = module_case.replace(**changes)
    with pytest.raises(InputError, match="weight = .* N on tracks") as info:
        trackcalc.sweep(case, model, [0.0, 0.2, 0.6])
    assert words in str(info.value)
    with pytest.raises(InputError):
        trackcalc.MODELS[model](case, [0.1])
    with pytest.raises(InputError):
        trackcalc.contact_profile(case, model, 0.1)


def test_just_above_the_smallest_pressure_computes(module_case):
    # the weight whose mean pressure is 1.01 x 100 Pa: every model gives finite results, and
    # on the default soil the sinkage is still above 1 um (no warning: errors in this suite)
    tr = module_case.track
    weight = 1.01 * MIN_PRESSURE * tr.width * tr.contact_length * module_case.vehicle.tracks
    case = module_case.replace(vehicle__weight=weight)
    assert mean_pressure(case) == pytest.approx(1.01 * MIN_PRESSURE, rel=1e-12)
    assert static_sinkage(case) > MIN_SINKAGE
    for model in MODELS:
        df = trackcalc.sweep(case, model, [0.0, 0.2, 0.6])
        assert np.isfinite(df.select_dtypes("number").to_numpy(dtype=float)).all(), model
    below = module_case.replace(vehicle__weight=weight / 1.02)  # 99 Pa: refused
    with pytest.raises(InputError, match=r"mean pressure 99\.0\d* Pa is below 100 Pa"):
        check_load_bearing(below)


@pytest.mark.parametrize("model", MODELS)
def test_a_stiff_soil_that_barely_sinks_computes_with_a_warning(module_case, model):
    # issue 17: Wong's WES heavy clay at 40 % sinks 0.22 um under the default track; it was
    # refused ("below 1e-06 m"); now computed, with one PlausibilityWarning saying why
    case = module_case.replace(soil__n=0.11, soil__k_c=1840.0, soil__k_phi=103270.0)
    assert 1e-7 < static_sinkage(case) < MIN_SINKAGE
    with pytest.warns(PlausibilityWarning, match=r"barely sinks the track: 2\.22e-07 m"):
        df = trackcalc.sweep(case, model, [0.0, 0.2, 0.6])
    values = df.select_dtypes("number").to_numpy(dtype=float)
    assert np.isfinite(values).all()
    # the thrust is the shear law's, the compaction resistance negligible: at 20 % slip the
    # pull lies below the Coulomb limit A c_a + W tan(delta) and above half of it
    s, tr, v = case.soil, case.track, case.vehicle
    limit = v.tracks * tr.width * tr.contact_length * s.c_a + v.weight * np.tan(
        np.radians(s.delta))
    pull = float(df["drawbar_pull_N"].iloc[1])
    assert 0.4 * limit < pull < limit
    if model != "flexible":  # its two wheel arcs carry the load and sink 15 mm: not negligible
        assert float(df["external_resistance_N"].max()) < 1e-2 * v.weight


def test_the_smallest_sinkage_the_models_take_is_floating_point(module_case):
    # n = 0.005 makes (p/k)^(1/n) underflow to 0: refused with a message, not a 0 passed on
    case = module_case.replace(soil__n=0.005)
    with pytest.raises(InputError, match="static sinkage .* underflows"):
        check_load_bearing(case)


def test_overflowing_modulus_is_refused_when_the_case_is_made(module_case):
    with pytest.raises(InputError, match=r"k_c/width \+ k_phi = inf .* not a finite number"):
        module_case.replace(soil__k_c=1e308)


def test_weight_transfer_that_sinks_the_rear_too_deep_names_the_slip(module_case):
    # static sinkage 0.25 m under 0.3 m wheels: the level track is possible, but the
    # tilt under a high hitch puts the rear 0.38 m deep at 30 % slip
    case = module_case.replace(soil__k_phi=39600.0, vehicle__drawbar_height=0.6)
    assert 0.2 < static_sinkage(case) < case.track.wheel_radius
    with pytest.raises(SolverError, match=r"rigid model: at slip = 0\.3 the rear of its contact "
                       r"would sink 0\.38\d+ m, deeper than the wheel radius 0\.3 m") as info:
        trackcalc.sweep(case, "rigid", [0.0, 0.3, 0.6])
    assert info.value.slips == (0.3, 0.6)  # every slip that sinks too deep, for sweep_models
    assert trackcalc.sweep(case, "uniform", [0.3])["max_sinkage_m"].iloc[0] < 0.3


def test_a_flat_track_deeper_than_its_wheels_is_told_what_ends(module_case):
    # issue 17: a flat model whose rear sinks past the wheel radius said "the soil cannot
    # carry the load"; the soil carries it, the model's geometry ends: the message says so,
    # with the sinkage, the radius, what the model does not represent and what to change
    case = module_case.replace(soil__k_phi=39600.0, vehicle__drawbar_height=0.6,
                               vehicle__cg_ahead=-0.3)
    assert static_sinkage(case) < case.track.wheel_radius  # the level track is possible
    with pytest.raises(SolverError) as info:
        trackcalc.sweep(case, "trapezoidal", [0.0, 0.3])
    msg = str(info.value)
    assert "cannot carry" not in msg
    for words in ("trapezoidal model: at slip = 0 the rear of its contact would sink 0.46",
                  "deeper than the wheel radius 0.3 m", "wheel axles would be below the soil",
                  "the model's geometry does not represent", "the soil does carry the load",
                  "To compute this case:", "a wider or longer track", "drawbar_height",
                  "cg_ahead", "k_phi = 39600"):
        assert words in msg, words
    assert "\n" not in msg


def test_check_sinkage_passes_states_inside_the_wheels(module_case):
    check_sinkage(module_case, "uniform", [0.0, 0.5], [0.01, 0.299])
    with pytest.raises(SolverError, match="at slip = 0.5 .* would sink nan m"):
        check_sinkage(module_case, "uniform", [0.0, 0.5], [0.01, np.nan])


@settings(max_examples=25, deadline=None)
@given(k_phi=st.floats(1e2, 1e8), k_c=st.floats(-1e3, 1e5), n=st.floats(0.2, 1.5),
       weight=st.floats(1e1, 1e7), model=st.sampled_from(MODELS))
def test_any_soil_and_load_gives_an_error_or_a_possible_track(module_case, k_phi, k_c, n, weight,
                                                              model):
    try:
        case = module_case.replace(soil__k_phi=k_phi, soil__k_c=k_c, soil__n=n,
                                   vehicle__weight=weight)
        with warnings.catch_warnings():  # a soil that barely sinks is computed and warned of
            warnings.simplefilter("ignore", PlausibilityWarning)
            df = trackcalc.sweep(case, model, [0.0, 0.1, 0.5])
    except TrackcalcError as exc:
        assert "\n" not in str(exc)
        return
    values = df.select_dtypes("number").to_numpy(dtype=float)
    assert np.isfinite(values).all()
    assert (df["max_sinkage_m"] < case.track.wheel_radius).all()
    assert (df["max_sinkage_m"] > 0).all()
