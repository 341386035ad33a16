"""Layer 3, the models: cases, the four track models on the shared contact mechanism, the sweep.

:mod:`.case` (the parameter dataclasses), :mod:`.validity` (whether the soil
can carry the track at all), :mod:`.results` (what a model returns),
:mod:`.flat` (uniform, dynamic trapezoidal and multi-peak pressure),
:mod:`.wheeled` (rigid track with tilt, flexible track on wheels: the
:class:`~.wheeled.WheeledProblem` and its fixed- and free-tilt solves),
:mod:`.solver` (the batched damped Newton they use), :mod:`.sweep`
(:func:`sweep` and :func:`contact_profile` over every model; the ends of
each stretch of contact, :func:`contact_ends`; :func:`contact_solution`, the
profile, its ends and the sweep's row from one solve; :func:`track_outline`,
the whole track of a solved state, for drawing), :mod:`.outcome`
(:func:`sweep_models`: every model that solves, and why and where the others
fail; the status line's pull at 20 % slip and peak efficiency).
They call the equations (:mod:`trackcalc.equations`) and know nothing of
files, workbooks or widgets.
"""

from .case import Case, Run, Soil, Track, Vehicle
from .flat import multipeak_track, trapezoidal_track, uniform_track
from .outcome import (
    ModelFailure,
    SweepOutcome,
    performance_summary,
    performance_text,
    sweep_models,
)
from .results import DIAGNOSTIC_COLUMNS, RESULT_COLUMNS
from .sweep import (
    MODELS,
    ContactSolution,
    contact_ends,
    contact_profile,
    contact_solution,
    sweep,
    track_outline,
)
from .wheeled import flexible_track, rigid_track

__all__ = ["Case", "Soil", "Vehicle", "Track", "Run", "uniform_track", "trapezoidal_track",
           "multipeak_track",
           "rigid_track", "flexible_track", "sweep", "contact_profile", "contact_ends",
           "contact_solution", "ContactSolution", "track_outline", "MODELS",
           "RESULT_COLUMNS", "DIAGNOSTIC_COLUMNS", "sweep_models", "SweepOutcome",
           "ModelFailure", "performance_summary", "performance_text"]
