"""The drive's case keys (issue 18): tensioner, tight_share, drive_friction_kinetic.

Each bad value is refused in one line naming the key, the value and the valid range;
the keys travel through a case file, Case.replace, Case.to_dict and the summary.
"""

import dataclasses
import math

import pytest

from trackcalc import InputError, default_case, parse_case
from trackcalc.core.parameters import TENSIONERS, spec
from trackcalc.models.case import check_case
from trackcalc.models.drive import drive_limit, drive_tight_share


def test_registry_entries_follow_wrap_angle_with_the_contract_defaults():
    keys = list(spec("track"))
    at = keys.index("wrap_angle")
    assert keys[at + 1:at + 4] == ["tensioner", "tight_share", "drive_friction_kinetic"]
    tr = default_case().track
    assert (tr.tensioner, tr.tight_share, tr.drive_friction_kinetic) == ("constant", 0.5, None)
    assert TENSIONERS == ("constant", "locked")


@pytest.mark.parametrize("change, words", [
    (dict(track__tensioner="fixed"), ["[track] tensioner", "'fixed'", "constant, locked"]),
    (dict(track__tight_share=1.0), ["[track] tight_share", "1", "(0, 1)"]),
    (dict(track__tight_share=0.0), ["[track] tight_share", "0", "(0, 1)"]),
    (dict(track__drive_friction_kinetic=0.6),
     ["[track] drive_friction_kinetic = 0.6", "drive_friction = 0.5", "(0, drive_friction]"]),
    (dict(track__drive_friction_kinetic=0.0), ["[track] drive_friction_kinetic", "(0, inf)"]),
])
def test_bad_drive_values_are_one_clear_line(change, words):
    with pytest.raises(InputError) as e:
        default_case().replace(**change)
    msg = str(e.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


@pytest.mark.parametrize("track_change, words", [
    (dict(tensioner="spring"), ["[track] tensioner = 'spring'", "constant, locked"]),
    (dict(tight_share=1.5), ["[track] tight_share = 1.5", "(0, 1)"]),
    (dict(drive_friction_kinetic=0.7), ["drive_friction_kinetic = 0.7", "drive_friction = 0.5"]),
])
def test_check_case_refuses_a_track_built_directly(track_change, words):
    c = default_case()
    track = dataclasses.replace(c.track, **track_change)
    with pytest.raises(InputError) as e:
        check_case(c.soil, c.vehicle, track)
    for w in words:
        assert w in str(e.value)


def test_kinetic_equal_to_static_is_allowed():
    assert default_case().replace(track__drive_friction_kinetic=0.5).track \
        .drive_friction_kinetic == 0.5


def test_keys_round_trip_through_to_dict_and_a_case_file():
    c = default_case().replace(track__tensioner="locked", track__tight_share=0.26,
                               track__drive_friction_kinetic=0.4)
    back = parse_case(c.to_dict())
    assert back.track == c.track
    assert "tensioner = locked, a = 0.26, μ_k = 0.4" in c.summary()
    assert "tensioner" not in default_case().summary()


def test_drive_limit_takes_the_tensioners_share():
    c = default_case()
    T0, mu = c.track.pretension, c.track.drive_friction
    E = math.exp(mu * math.pi)
    assert drive_tight_share(c.track) == 0.0
    # constant: eq. 4.32 corrected, T0 (E - 1), bit for bit the earlier call
    assert float(drive_limit(c.track)) == pytest.approx(T0 * (E - 1), rel=1e-14)
    locked = c.replace(track__tensioner="locked").track
    # a = 1/2: 2 T0 tanh(mu theta / 2), about 3.28 kN against 9.53 kN
    assert float(drive_limit(locked)) == pytest.approx(2 * T0 * math.tanh(mu * math.pi / 2),
                                                       rel=1e-12)
    assert float(drive_limit(locked)) < float(drive_limit(c.track))
    # the tight share is used only by the locked tensioner
    other = c.replace(track__tight_share=0.9).track
    assert float(drive_limit(other)) == float(drive_limit(c.track))
