"""trackcalc: tractive performance of a rubber track on soft soil.

The package is built in layers, each a folder, each importing only the
layers below it (``docs/architecture.md``):

0. :mod:`trackcalc.core`: errors and checks, the parameter registry, units;
1. :mod:`trackcalc.equations`: the chapter's equations as plain vectorised
   functions by topic (soil, pressure, contact, geometry, profiles,
   resistance, drive, performance);
2. :mod:`trackcalc.fitting`: soil parameters from bevameter records;
3. :mod:`trackcalc.models`: cases, the four track models, the sweep;
4. :mod:`trackcalc.analysis`: models against measured traction, calibration;
5. :mod:`trackcalc.iotools`: files: case files, records, terrain tables,
   the workbook reader, atomic writes;
6. :mod:`trackcalc.reports`: documents made from the results: the
   calculation and traction workbooks, the bands sheet, text tables;
7. :mod:`trackcalc.ui`: plots and widgets (not loaded by ``import trackcalc``);
8. :mod:`trackcalc.cli`: the command line.

This module is the public API on top of them.
"""

from typing import TYPE_CHECKING

from .core.errors import (
    CaseFileError,
    InputError,
    PlausibilityWarning,
    SolverError,
    TrackcalcError,
)
from .core.version import __version__

if TYPE_CHECKING:  # the names below are imported on first use (__getattr__)
    from .analysis import calibrate_traction, compare_traction
    from .iotools.casefile import default_case, default_case_text, parse_case
    from .iotools.load import load_case
    from .iotools.traction import read_traction_records
    from .models import MODELS, RESULT_COLUMNS, Case, contact_profile, sweep, sweep_models

__all__ = [
    "Case", "default_case", "default_case_text", "load_case", "parse_case", "sweep",
    "sweep_models", "contact_profile", "MODELS", "RESULT_COLUMNS", "read_traction_records",
    "compare_traction", "calibrate_traction", "TrackcalcError", "InputError", "CaseFileError",
    "SolverError", "PlausibilityWarning", "__version__",
]

#: Public names that live in the layers below, and the module of each: they are
#: imported when first used (PEP 562), so that ``import trackcalc.cli`` (which
#: imports this package first) and ``trackcalc --version`` load no numpy,
#: scipy, pandas or pint.  ``from trackcalc import sweep`` works as before.
_LAZY = {
    "default_case": "iotools.casefile",
    "default_case_text": "iotools.casefile",
    "parse_case": "iotools.casefile",
    "load_case": "iotools.load",
    "Case": "models",
    "MODELS": "models",
    "RESULT_COLUMNS": "models",
    "contact_profile": "models",
    "sweep": "models",
    "sweep_models": "models",
    "read_traction_records": "iotools.traction",
    "compare_traction": "analysis",
    "calibrate_traction": "analysis",
}

#: The layers that ``import trackcalc`` loaded before it was lazy; ``trackcalc.models``
#: and the like still work without their own import statement.
_SUBPACKAGES = ("core", "equations", "fitting", "models", "analysis", "iotools")


def __getattr__(name):
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # looked up once
        return value
    if name in _SUBPACKAGES:  # trackcalc.models, ...: a layer, imported on first use
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
