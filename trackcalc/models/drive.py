"""The friction drive of a track: its limit for the case's tensioner, and the belt's slip.

The one place the models ask what the drive passes: :func:`drive_tight_share`
says which share of the loop the tensioner puts at the tight side's tension
(0 for a constant-force tensioner, the case's ``[track] tight_share`` for
locked wheel centres), :func:`drive_limit` the largest effort the drive
passes (eq. 4.32 and docs/model.md, section 3.8).
"""

from __future__ import annotations

from ..equations.drive import friction_drive_limit
from .case import Track

__all__ = ["drive_tight_share", "drive_limit"]


def drive_tight_share(track: Track):
    """The share a of the loop at the tight side's tension, for the track's tensioner [-].

    0 for ``tensioner = "constant"`` (the slack side held at the pretension:
    eq. 4.32 as it was), ``track.tight_share`` for ``"locked"``.

    Examples
    --------
    >>> from trackcalc import default_case
    >>> case = default_case()
    >>> drive_tight_share(case.track)
    0.0
    >>> drive_tight_share(case.replace(track__tensioner="locked").track)
    0.5
    """
    return track.tight_share if track.tensioner == "locked" else 0.0


def drive_limit(track: Track, friction=None):
    """The largest effort one track's friction drive passes [N] (eq. 4.32, its tensioner).

    ``friction``: the coefficient to use, the track's ``drive_friction`` if
    None (the kinetic one once the belt slips).

    Examples
    --------
    >>> from trackcalc import default_case
    >>> case = default_case()
    >>> round(float(drive_limit(case.track)), 3)
    9526.193
    >>> round(float(drive_limit(case.replace(track__tensioner="locked").track)), 3)
    3278.971
    """
    mu = track.drive_friction if friction is None else friction
    return friction_drive_limit(track.pretension, mu, track.wrap_angle, drive_tight_share(track))
