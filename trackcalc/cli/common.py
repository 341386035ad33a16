"""What several sub-commands share: option checks, the case argument, the output targets.

:func:`check_model` and :func:`parse_models` (``--model``),
:func:`load_case_arg` (a case file or workbook, its plausibility warnings
printed), :func:`with_file` (a model's error with the case file in front),
:func:`toml_target` (``--toml``), :func:`add_report_targets` (``-o`` of
compare, fit-traction and sensitivity) and :func:`print_fit_warnings`.
Imported by the sub-command modules only, never by the parser.
"""

from __future__ import annotations

import importlib.util
import sys
import warnings
from pathlib import Path

from ..core.errors import CaseFileError, PlausibilityWarning, TrackcalcError
from ..core.parameters import MODEL_NAMES
from ..fitting import FitWarning
from ..iotools.atomic import OutputTransaction
from ..iotools.load import load_case
from .console import print_warnings, say

__all__ = ["REPORT_SUFFIXES", "PLOT_SUFFIXES", "check_model", "parse_models", "load_case_arg",
           "with_file", "toml_target", "add_report_targets", "print_fit_warnings"]

#: The ``-o`` files of compare and fit-traction.
REPORT_SUFFIXES = (".xlsx", ".csv", ".png", ".pdf", ".svg")

#: The ``-o`` files that are pictures (they need matplotlib).
PLOT_SUFFIXES = (".png", ".pdf", ".svg")


def check_model(name: str) -> None:
    """Refuse a model name that :data:`~trackcalc.core.parameters.MODEL_NAMES` does not hold."""
    if name not in MODEL_NAMES:
        raise CaseFileError(f"--model: unknown model {name!r}; valid models: "
                            f"{', '.join(MODEL_NAMES)}")


def parse_models(text: str) -> list[str]:
    """The models of ``--model M1,M2``, each checked."""
    models = [m.strip() for m in text.split(",") if m.strip()]
    if not models:
        raise CaseFileError("--model needs at least one model name")
    for m in models:
        check_model(m)
    return models


def load_case_arg(path):
    """A case from a TOML file or a workbook trackcalc wrote, plausibility warnings printed."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        case = load_case(path)
    print_warnings(caught, PlausibilityWarning)
    return case


def with_file(exc: TrackcalcError, path) -> TrackcalcError:
    """The error of a model or a fit, with the case file it is about in front."""
    text = str(exc)
    return type(exc)(text if text.startswith(str(path)) else f"{path}: {text}")


def toml_target(args, outputs: OutputTransaction):
    """The --toml path, checked and reserved before any work so that a refusal costs nothing."""
    if not args.toml:
        return None
    out = Path(args.toml)
    if out.exists() and not args.force:
        raise CaseFileError(f"--toml {out} exists; use --force to overwrite it")
    return outputs.add("--toml", out)


def add_report_targets(args, outputs: OutputTransaction, suffixes=REPORT_SUFFIXES) -> None:
    """Check and reserve every ``-o`` before any work; a plot needs matplotlib."""
    for out in args.output or []:
        target = outputs.add("-o", out, suffixes=suffixes)
        if target.suffix.lower() in PLOT_SUFFIXES:
            if importlib.util.find_spec("matplotlib") is None:
                raise CaseFileError(f"-o {target}: a plot needs matplotlib: pip install "
                                    "matplotlib (or the notebooks extra, "
                                    "pip install 'trackcalc[notebooks]')")


def print_fit_warnings(caught):
    """The fits' warnings among ``caught``, each once, as one line on stderr."""
    for msg in dict.fromkeys(str(w.message) for w in caught
                             if issubclass(w.category, FitWarning)):
        say(f"trackcalc: warning: {msg}", file=sys.stderr)
