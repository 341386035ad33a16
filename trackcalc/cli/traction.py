"""``trackcalc compare`` and ``fit-traction``: the models against measured traction records.

``trackcalc compare CASE RECORDS`` sets models against the records
(residuals, RMSE, bias, R²); ``trackcalc fit-traction CASE RECORDS --free
K,c_a`` calibrates case keys to them (issue 11).  Both write ``-o`` reports:
a workbook, the points as CSV, a plot; fit-traction also the calibrated
values (``--toml``) and the whole calibrated case (``--case-toml``).

A model that cannot be solved at the measured slips is left out of a
comparison of several (a line on stderr says why and where; exit status 3);
when it is the only model, or the model fit-traction calibrates, that is
the error (exit status 2).
"""

from __future__ import annotations

import shlex
import sys
import warnings
from pathlib import Path

from ..analysis.calibrate import LOSSES, calibrate_traction
from ..analysis.compare import compare_traction
from ..core.errors import CaseFileError, PlausibilityWarning, TrackcalcError
from ..core.units import to_si
from ..core.version import __version__
from ..iotools.atomic import OutputTransaction
from ..iotools.soiltoml import traction_case_toml, traction_fit_toml
from ..iotools.traction import read_traction_records
from ..reports.fieldbook import (
    write_comparison_csv,
    write_comparison_workbook,
    write_traction_workbook,
)
from .common import (
    EXIT_SOME_FAILED,
    PLOT_SUFFIXES,
    add_report_targets,
    check_model,
    load_case_arg,
    parse_models,
    print_fit_warnings,
    toml_target,
    with_file,
)
from .console import print_warnings, say

try:  # the plots of -o OUT.png/.pdf/.svg need matplotlib, an optional extra
    from .figures import save_traction_plot
except ModuleNotFoundError:  # then a plot is refused before any work (add_report_targets)
    save_traction_plot = None

__all__ = ["cmd_compare", "cmd_fit_traction"]


def _read_records(args):
    """The traction records of ``args.records``, the runs of ``--test`` only, report printed."""
    with warnings.catch_warnings(record=True) as caught:  # slip fractions in slip_pct
        warnings.simplefilter("always", PlausibilityWarning)
        rec = read_traction_records(args.records, duplicates=args.duplicates)
    print_warnings(caught, PlausibilityWarning)
    if args.test:
        rec = rec.select([t.strip() for t in args.test.split(",") if t.strip()])
    say(rec.report())
    return rec


def _write_reports(outputs: OutputTransaction, comparison, fit=None) -> None:
    """Fill every ``-o`` target of compare/fit-traction: a workbook, the points as CSV, a plot."""
    for out in outputs:
        suffix = out.suffix.lower()
        if suffix == ".xlsx":
            if fit is None:
                outputs.write(out, lambda tmp: write_comparison_workbook(tmp, comparison))
            else:
                outputs.write(out, lambda tmp: write_traction_workbook(tmp, fit))
        elif suffix == ".csv":
            outputs.write(out, lambda tmp: write_comparison_csv(tmp, comparison))
        elif suffix in PLOT_SUFFIXES:
            outputs.write(out, lambda tmp, suffix=suffix: save_traction_plot(
                tmp, suffix, comparison, fit))


def cmd_compare(args, outputs: OutputTransaction) -> int:
    """``trackcalc compare``: the comparison printed and written to every ``-o``."""
    add_report_targets(args, outputs)  # before any work: a bad -o costs nothing
    case = load_case_arg(args.case)
    models = parse_models(args.model) if args.model is not None else list(case.run.models)
    say(f"trackcalc {__version__}: compare {case.origin} with {args.records}")
    rec = _read_records(args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        try:
            comparison = compare_traction(case, rec, models, exact=args.exact)
        except TrackcalcError as exc:
            raise with_file(exc, args.case, args.records) from None
    _print_once(caught)
    say()
    say(comparison.summary())
    for failure in comparison.failures:
        say(f"trackcalc: warning: {args.case}: {failure.describe()}; the other models are "
            f"compared (exit status {EXIT_SOME_FAILED})", file=sys.stderr)
    _write_reports(outputs, comparison)
    for out in outputs.commit():
        say(f"wrote {out}")
    return EXIT_SOME_FAILED if comparison.failures else 0


def _print_once(caught) -> None:
    """The models' plausibility warnings among ``caught``, each once (the others passed on)."""
    seen, once = set(), []
    for w in caught:
        key = (w.category, str(w.message))
        if key not in seen:
            seen.add(key)
            once.append(w)
    print_warnings(once, PlausibilityWarning)


def _parse_force(text: str, option: str) -> float:
    """A force given on the command line, a number in N or a quantity string ("0.3 kN")."""
    return float(to_si(text, "force", option))


def cmd_fit_traction(args, outputs: OutputTransaction) -> int:
    """``trackcalc fit-traction``: the calibration printed, its reports and case files written."""
    add_report_targets(args, outputs)
    out_toml = toml_target(args, outputs)
    out_case = None
    if args.case_toml:
        out_case = Path(args.case_toml)
        if out_case.exists() and not args.force:
            raise CaseFileError(f"--case-toml {out_case} exists; use --force to overwrite it")
        outputs.add("--case-toml", out_case)
    if args.loss not in LOSSES:
        raise CaseFileError(f"--loss {args.loss}: unknown loss; use one of {', '.join(LOSSES)}")
    f_scale = _parse_force(args.f_scale, "--f-scale") if args.f_scale else None
    if args.bins is not None and args.bins < 1:
        raise CaseFileError(f"--bins {args.bins} must be a whole number >= 1")
    check_model(args.model)
    case = load_case_arg(args.case)
    say(f"trackcalc {__version__}: fit-traction {case.origin} with {args.records}")
    rec = _read_records(args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            fit = calibrate_traction(case, rec, args.model, args.free, loss=args.loss,
                                     f_scale=f_scale, bins=args.bins,
                                     confidence=args.confidence, exact=args.exact)
        except TrackcalcError as exc:
            raise with_file(exc, args.case, args.records) from None
    say()
    say(fit.summary())
    say()
    say("before calibration:")
    say(fit.start.summary())
    say("after calibration:")
    say(fit.calibrated.summary())
    print_fit_warnings(caught)
    _print_once([w for w in caught if issubclass(w.category, PlausibilityWarning)])
    if out_toml is not None or out_case is not None:
        header = ("Made by: trackcalc " + " ".join(shlex.quote(a) for a in args.argv),)
        for target, make in ((out_toml, traction_fit_toml), (out_case, traction_case_toml)):
            if target is not None:
                text = make(fit, records_file=str(args.records), header=header)
                outputs.write(target, lambda tmp, text=text: tmp.write_text(text,
                                                                            encoding="utf-8"))
    _write_reports(outputs, fit.calibrated, fit)
    for out in outputs.commit():
        say(f"wrote {out}")
    return 0
