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


def _quiet_interrupts_while_the_command_starts():
    """Ctrl-C or SIGTERM while the ``trackcalc`` command starts: one line, exit status 130.

    Until :func:`trackcalc.cli.main` takes over (it makes both a
    KeyboardInterrupt and reports it), an interrupt would print a traceback
    from whatever module was being imported.  Only in the command itself (the
    console script, ``python -m trackcalc.cli``): a program or notebook that
    imports trackcalc keeps Python's own Ctrl-C.  Before this line runs, the
    interpreter's start-up is not trackcalc's (a SIGTERM then is the default,
    silent death).
    """
    import os
    import signal
    import sys

    name = os.path.splitext(os.path.basename(sys.argv[0]))[0] if sys.argv else ""
    orig = list(getattr(sys, "orig_argv", ()))  # python -m trackcalc.cli ...
    as_module = any(orig[i:i + 2] == ["-m", "trackcalc.cli"] for i in range(len(orig)))
    if name not in ("trackcalc", "trackcalc-script") and not as_module:
        return
    mp = sys.modules.get("multiprocessing")  # a worker of a pool (spawn) copies sys.argv
    if mp is not None and mp.parent_process() is not None:
        return

    def stop(signum, frame):  # nothing is written yet: no file to clean up
        os.write(2, b"trackcalc: interrupted\n")
        os._exit(130)

    try:
        signal.signal(signal.SIGINT, stop)
        signal.signal(signal.SIGTERM, stop)
    except (ValueError, OSError):  # not the main thread: nothing to do
        pass


_quiet_interrupts_while_the_command_starts()

from typing import TYPE_CHECKING  # noqa: E402

from .core.errors import (  # noqa: E402
    CaseFileError,
    InputError,
    PlausibilityWarning,
    SolverError,
    TrackcalcError,
)
from .core.version import __version__  # noqa: E402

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
