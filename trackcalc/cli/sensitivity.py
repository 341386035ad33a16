"""``trackcalc sensitivity``: which input moves a result most, at one slip.

``trackcalc sensitivity CASE --slip 0.2`` swings each uncertain key of the
case by +-1 sd, one at a time, and computes the Sobol indices of the result
over them (``--samples``, a power of 2; 0 for the swings only).  ``-o``
writes the table in display units as CSV (after ``#`` lines on the case, the
options and the notes) or as a formatted xlsx sheet with the tornado and the
indices as native charts (:mod:`trackcalc.reports.sensitivitysheet`), or the
tornado chart and the indices as a picture.
"""

from __future__ import annotations

import math
import warnings

from ..analysis.sensitivity import (
    BOOTSTRAP_RESAMPLES,
    CASE_SD,
    SensitivityWarning,
    interaction_notes,
    one_at_a_time,
    sensitivity_inputs,
    sobol_indices,
)
from ..analysis.uncertainty import WORKING_MEMORY
from ..core.errors import CaseFileError, TrackcalcError
from ..core.version import __version__
from ..iotools.atomic import OutputTransaction
from ..reports.sensitivitysheet import sensitivity_csv_text, write_sensitivity_workbook
from .common import add_report_targets, check_model, load_case_arg, parse_slip, with_file
from .console import print_warnings, say
from .limits import MAX_SOBOL_SAMPLES, check_memory, check_seed, memory_budget

try:  # the pictures of -o OUT.png/.pdf/.svg need matplotlib, an optional extra
    from .figures import save_sensitivity_plot
except ModuleNotFoundError:  # then a picture is refused before any work (add_report_targets)
    save_sensitivity_plot = None

__all__ = ["cmd_sensitivity", "sobol_memory"]

_SENSITIVITY_SUFFIXES = (".csv", ".xlsx", ".png", ".pdf", ".svg")


def _parse_one_slip(text: str) -> float:
    try:
        slip = parse_slip(text)
    except CaseFileError as exc:
        if "is not a slip" not in str(exc):  # a decimal comma that reads two ways: as it says
            raise
        raise CaseFileError(f"--slip {text!r} must be one slip, a number in [0, 1] or a "
                            "percentage, e.g. 0.2 or 20%") from None
    if not 0.0 <= slip <= 1.0:
        raise CaseFileError(f"--slip {text} is outside the valid range [0, 1]")
    return slip


def cmd_sensitivity(args, outputs: OutputTransaction) -> int:
    """``trackcalc sensitivity``: the swings and indices printed and written to every ``-o``."""
    add_report_targets(args, outputs, _SENSITIVITY_SUFFIXES)  # before any work
    slip = _parse_one_slip(args.slip)
    check_model(args.model)
    n = args.samples
    if n < 0 or n == 1 or n & (n - 1):
        good = min(2 ** max(1, round(math.log2(max(n, 2)))), MAX_SOBOL_SAMPLES)
        raise CaseFileError(f"--samples {n} must be 0 (no Sobol indices) or a power of 2 "
                            f"(the balance of Sobol' points), e.g. {good}")
    if n > MAX_SOBOL_SAMPLES:
        raise CaseFileError(f"--samples {n} is more than {MAX_SOBOL_SAMPLES} (2^16), the most "
                            "sensitivity --samples takes: there the indices' sampling error "
                            "is a few thousandths (their intervals show it), and more costs "
                            "minutes and gigabytes for no visible change")
    check_seed(args.seed)
    case = load_case_arg(args.case)
    if n:  # the memory of the Sobol sample, from the keys it varies, before any work
        try:
            keys = len(sensitivity_inputs(case, args.keys))
        except TrackcalcError as exc:
            raise with_file(exc, args.case) from None
        need, most = sobol_memory(n, keys), n
        budget = memory_budget()
        while budget and most > 2 and sobol_memory(most, keys) > budget:
            most //= 2
        check_memory(f"--samples {n} of {keys} key{'s' if keys > 1 else ''}", need,
                     f"give at most --samples {most}, or fewer --keys")
    say(f"trackcalc {__version__}: sensitivity of {case.origin}")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SensitivityWarning)
        try:
            inputs = sensitivity_inputs(case, args.keys)
            ten = [x.name for x in inputs if x.source != CASE_SD]
            if ten:
                say(("the case gives no uncertainty: " if not case.uncertainty else
                     "without an sd in the case: ") + ", ".join(ten) + " each moved by -10 % "
                    "and +10 % of its value (one at a time)" + (
                        "" if args.samples == 0 else "; for the Sobol indices, sd = 10 % / "
                        "1.96 (+-10 % as a 95 % interval)"))
            oat = one_at_a_time(case, args.model, slip, names=args.keys, result=args.result)
            indices = None if args.samples == 0 else sobol_indices(
                case, args.model, slip, names=args.keys, result=args.result, n=args.samples,
                seed=args.seed)
        except TrackcalcError as exc:
            raise with_file(exc, args.case) from None
    say()
    say(oat.summary())
    if indices is not None:
        say()
        say(indices.summary())
        for note in interaction_notes(oat, indices):  # no swing, a large total index: why
            say(f"  {note}")
    print_warnings(caught, SensitivityWarning)
    for out in outputs:
        suffix = out.suffix.lower()
        if suffix == ".csv":
            text = sensitivity_csv_text(oat, indices, case)
            outputs.write(out, lambda tmp, text=text: tmp.write_text(text, encoding="utf-8"))
        elif suffix == ".xlsx":
            outputs.write(out, lambda tmp: write_sensitivity_workbook(tmp, oat, indices, case))
        else:
            outputs.write(out, lambda tmp, suffix=suffix: save_sensitivity_plot(
                tmp, suffix, oat, indices))
    for out in outputs.commit():
        say(f"wrote {out}")
    return 0


def sobol_memory(n: int, keys: int, slips: int = 1) -> int:
    """About the most memory ``sensitivity --samples n`` holds [bytes].

    The bootstrap of the intervals holds its resample indices and the
    resampled results, two numbers per resample
    (:data:`~trackcalc.analysis.sensitivity.BOOTSTRAP_RESAMPLES`) and base
    sample; the solve holds every column of the sweep (about 30) for the
    ``n (keys + 2)`` sets at each slip, and their values; and the solvers
    work in :data:`~trackcalc.analysis.uncertainty.WORKING_MEMORY`.  Measured
    peaks lie below it, at about 0.9 of it at one slip
    (``tests/cli/test_cli_sensitivity.py``).

    Examples
    --------
    >>> from trackcalc.cli.limits import size_text
    >>> size_text(sobol_memory(1024, 6)), size_text(sobol_memory(2 ** 16, 6))
    ('36 MB', '1.3 GB')
    """
    sets = int(n) * (int(keys) + 2)
    return (int(n) * 2 * 8 * BOOTSTRAP_RESAMPLES + WORKING_MEMORY
            + sets * (int(slips) * 30 * 8 + 3 * 8 * int(keys)))

