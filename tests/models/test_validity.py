"""Cases no track can have: refused before the models run, or at the slip that breaks them.

The reproducers come from a fuzzer's run through ``load_case`` + ``sweep``
(issue 10): bare numbers for k_c, k_phi in kN units, absurd weights and
numbers of tracks, overflowing moduli.  Each must end in one TrackcalcError
that names the parameters, never in a sinkage of metres, a raw numpy/scipy
error, a RuntimeWarning or a NaN.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import trackcalc
from trackcalc import InputError, SolverError, TrackcalcError
from trackcalc.models.validity import (
    MIN_SINKAGE,
    check_load_bearing,
    check_sinkage,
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


def test_just_above_the_smallest_sinkage_computes(module_case):
    # the weight whose static sinkage is 1.01 um: every model gives finite results
    s, tr = module_case.soil, module_case.track
    k = s.k_c / tr.width + s.k_phi
    p = k * (1.01 * MIN_SINKAGE) ** s.n
    weight = p * tr.width * tr.contact_length * module_case.vehicle.tracks
    case = module_case.replace(vehicle__weight=weight)
    assert static_sinkage(case) == pytest.approx(1.01 * MIN_SINKAGE, rel=1e-12)
    for model in MODELS:
        df = trackcalc.sweep(case, model, [0.0, 0.2, 0.6])
        assert np.isfinite(df.select_dtypes("number").to_numpy(dtype=float)).all(), model


def test_overflowing_modulus_is_refused_when_the_case_is_made(module_case):
    with pytest.raises(InputError, match=r"k_c/width \+ k_phi = inf .* not a finite number"):
        module_case.replace(soil__k_c=1e308)


def test_weight_transfer_that_sinks_the_rear_too_deep_names_the_slip(module_case):
    # static sinkage 0.25 m under 0.3 m wheels: the level track is possible, but the
    # tilt under a high hitch puts the rear 0.38 m deep at 30 % slip
    case = module_case.replace(soil__k_phi=39600.0, vehicle__drawbar_height=0.6)
    assert 0.2 < static_sinkage(case) < case.track.wheel_radius
    with pytest.raises(SolverError, match=r"rigid model: at slip = 0\.3 the track would sink "
                       r"0\.38\d+ m, deeper than the wheel radius 0\.3 m"):
        trackcalc.sweep(case, "rigid", [0.0, 0.3, 0.6])
    assert trackcalc.sweep(case, "uniform", [0.3])["max_sinkage_m"].iloc[0] < 0.3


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
        df = trackcalc.sweep(case, model, [0.0, 0.1, 0.5])
    except TrackcalcError as exc:
        assert "\n" not in str(exc)
        return
    values = df.select_dtypes("number").to_numpy(dtype=float)
    assert np.isfinite(values).all()
    assert (df["max_sinkage_m"] < case.track.wheel_radius).all()
    assert (df["max_sinkage_m"] > 0).all()
