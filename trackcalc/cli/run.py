"""``trackcalc run``: compute a case, print the table, write the results.

``trackcalc run [CASE] [--model M1,M2] [--slip START:STOP:NUM] [-o OUT.csv]``
sweeps a case (the built-in default when CASE is omitted, a TOML case file
or a workbook trackcalc wrote), prints the table in kN and % and writes it
to ``-o`` files: a CSV of the table or the calculation workbook.  With
``--samples N`` it adds the Monte Carlo bands of the case's uncertain values
(printed, the CSV of the bands, a Bands sheet in the workbook), solved in a
local pool (``--processes``) or on a dask cluster (``--scheduler``), with an
estimate, progress and each model's time on stderr; its options are checked
before any work.

A model that fails (at every slip or at some) does not stop the others
(:func:`~trackcalc.models.outcome.sweep_models`): the table and the ``-o``
files hold what was solved, a line on stderr says per failed model why and
at which slips, and the exit status is 3 (2 when no model solved at any
slip).
"""

from __future__ import annotations

import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

from ..analysis.uncertainty import delta_method, monte_carlo, monte_carlo_memory
from ..core.errors import CaseFileError, PlausibilityWarning, StickSlipWarning, TrackcalcError
from ..core.version import __version__
from ..iotools.atomic import OutputTransaction
from ..iotools.casefile import default_case
from ..iotools.load import load_case
from ..iotools.workbook_reader import read_workbook
from ..models.case import make_run
from ..models.drive import drive_onsets, drive_text
from ..models.outcome import sweep_models
from ..reports import workbook  # write_workbook looked up at each call (a test replaces it)
from ..reports.bandsheet import bands_csv_text
from ..reports.tables import format_bands, format_table
from .common import EXIT_SOME_FAILED, parse_models, parse_slip_range
from .console import is_terminal, print_warnings, say
from .executors import check_executor_options, connect_timeout, open_executor, probe_scheduler
from .limits import (
    MAX_SAMPLES,
    MIN_SAMPLES,
    check_memory,
    check_seed,
    memory_budget,
    round_down,
)
from .progress import SampleProgress, duration_text

__all__ = ["cmd_run", "TERMINAL_ROWS"]

#: Most rows printed to a terminal (a file or a pipe gets every row).
TERMINAL_ROWS = 400


def cmd_run(args, outputs: OutputTransaction) -> int:
    """``trackcalc run``: the sweep printed and written to every ``-o``."""
    for out in args.output or []:  # before any work: a bad -o costs nothing
        outputs.add("-o", out, suffixes=(".csv", ".xlsx"))
    node_slip = 0.2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        if args.case and Path(args.case).suffix.lower() == ".xlsx":
            book = read_workbook(args.case)  # the case and the node slip, in one reading
            case, node_slip = book.case, book.node_slip or node_slip
        else:
            case = load_case(args.case) if args.case else default_case()
    print_warnings(caught, PlausibilityWarning)
    run = case.run
    models = parse_models(args.model) if args.model is not None else list(run.models)
    if args.slip:
        start, stop, num = parse_slip_range(args.slip)
    else:
        start, stop, num = run.slip_start, run.slip_stop, run.slip_num
    label = "--slip " if args.slip else "[run] slip."
    case = replace(case, run=make_run(models, start, stop, num, label=label))
    _check_samples(args, case, models)  # before any work, as the -o files: a refusal costs nothing
    where = f"{args.case}: " if args.case else ""
    try:
        outcome = sweep_models(case, models, case.run.slip, sinkage=args.sinkage)
    except TrackcalcError as exc:  # what no model can take: say which file it is about
        if args.case and not str(exc).startswith(str(args.case)):
            raise type(exc)(f"{args.case}: {exc}") from None
        raise
    df = outcome.frame
    if df.empty:  # nothing could be computed: each model's reason, exit status 2
        for failure in outcome.failures:
            say(f"trackcalc: error: {where}{failure.describe()}", file=sys.stderr)
        return 2
    say(f"trackcalc {__version__}: {case.origin}")
    say(f"soil: {case.soil.name or '(unnamed)'}; vehicle {case.vehicle.weight / 1e3:g} kN "
        f"on {case.vehicle.tracks} tracks")
    if len(df) > TERMINAL_ROWS and is_terminal(sys.stdout):  # a long table nobody reads
        shown = df.iloc[:TERMINAL_ROWS // 2]
        say(format_table(shown))
        say(f"... {len(df) - len(shown)} more rows of {len(df)}: write them all with "
            "-o results.csv, or pipe the output")
    else:
        say(format_table(df))
    for line in drive_text(case, drive_onsets(df, case)):  # what the pretension must be
        say(line)
    _report_outcome(outcome, where)
    sampled = [m for m in models if outcome.failure(m) is None]
    if args.samples is not None and len(sampled) < len(models):
        say(f"trackcalc: warning: --samples: the bands leave out "
            f"{', '.join(outcome.failed_models)}, which failed for the case itself",
            file=sys.stderr)
    bands = (_run_samples(args, case, sampled) if args.samples is not None and sampled
             else None)
    with warnings.catch_warnings(record=True) as caught:  # the sweep has said them once
        warnings.simplefilter("always", PlausibilityWarning)
        warnings.simplefilter("always", StickSlipWarning)  # said by the sweep: kept here
        _write_outputs(args, outputs, case, models, node_slip, outcome, bands)
    said = {str(w) for w in outcome.warnings}
    print_warnings([w for w in caught if str(w.message) not in said
                    and not issubclass(w.category, StickSlipWarning)], PlausibilityWarning)
    for out in outputs.commit():
        say(f"wrote {out}")
    return EXIT_SOME_FAILED if outcome.failures else 0


def _report_outcome(outcome, where: str) -> None:
    """The sweep's warnings and its failed models, one line each on stderr."""
    for w in outcome.warnings:
        say(f"trackcalc: warning: {where}{w}", file=sys.stderr)
    for failure in outcome.failures:
        say(f"trackcalc: warning: {where}{failure.describe()}", file=sys.stderr)
    if outcome.failures:
        say("trackcalc: warning: the table and the -o files hold what was solved (a slip "
            "without a result has no row; the workbook's sheets of a model that failed say "
            f"why); exit status {EXIT_SOME_FAILED}", file=sys.stderr)


def _write_outputs(args, outputs: OutputTransaction, case, models, node_slip, outcome,
                   bands) -> None:
    """Fill every ``-o`` target: the workbook, the bands' CSV or the table's CSV."""
    df = outcome.frame
    for out in outputs:
        if out.suffix.lower() == ".xlsx":
            outputs.write(out, lambda tmp: workbook.write_workbook(
                case, tmp, models=models, slip=case.run.slip, node_slip=node_slip,
                sinkage=args.sinkage, results=df, bands=bands, failures=outcome.failures))
        elif bands is not None:  # a CSV of a sampled run is the band table
            text = bands_csv_text(bands)
            outputs.write(out, lambda tmp, text=text: tmp.write_text(text, encoding="utf-8"))
        else:
            outputs.write(out, lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))


def _check_samples(args, case, models) -> None:
    """The options of ``--samples`` checked before any work, as the ``-o`` files are.

    The count (:data:`~trackcalc.cli.limits.MIN_SAMPLES` to
    :data:`~trackcalc.cli.limits.MAX_SAMPLES`, and within the memory budget by
    :func:`~trackcalc.analysis.uncertainty.monte_carlo_memory`), the seed, the
    pool or cluster options (:func:`~trackcalc.cli.executors.check_executor_options`)
    and that the case gives an uncertainty at all; last, that the ``--scheduler``
    answers (:func:`~trackcalc.cli.executors.probe_scheduler`, within its
    connect timeout).  A refusal costs nothing; :func:`_run_samples` counts on
    these checks having been made.
    """
    n = args.samples
    if n is None:
        return
    if n < MIN_SAMPLES:
        why = ("one sample has no spread (its sd would be NaN)" if n == 1
               else "it is the number of samples")
        raise CaseFileError(f"--samples {n} must be a whole number >= {MIN_SAMPLES}: {why}; "
                            "e.g. --samples 1000")
    if n > MAX_SAMPLES:
        raise CaseFileError(f"--samples {n} is more than {MAX_SAMPLES:,}, the most run "
                            "--samples takes: there the Monte Carlo error of a band's sd is "
                            "0.07 % of it, and more samples change nothing a table shows")
    check_seed(args.seed)
    check_executor_options(args)
    if not case.uncertainty:
        raise CaseFileError(f"--samples {n}: {args.case or 'the built-in case'} gives no "
                            "uncertainty: write a value as { value = ..., sd = ... } in the "
                            "case file (docs/case-file.md)")
    slips, keys = case.run.slip.size, len(case.uncertainty.names)
    need = monte_carlo_memory(n, len(models), slips, keys)
    budget, fixed = memory_budget(), monte_carlo_memory(0, len(models), slips, keys)
    most = max(0, budget - fixed) * n // (need - fixed) if budget else n  # linear in n
    check_memory(f"--samples {n} of {len(models)} model{'s' if len(models) > 1 else ''} "
                 f"at {slips} slip{'s' if slips > 1 else ''}", need,
                 f"give at most {round_down(most)} samples, or fewer models or slips")
    if args.scheduler:  # last: it may take up to --connect-timeout
        probe_scheduler(args.scheduler, connect_timeout(args))


def _run_samples(args, case, models):
    """The Monte Carlo bands of ``run --samples``: printed, returned for the -o files.

    Progress, an estimate before a long model and each model's time go to
    stderr (:class:`~trackcalc.cli.progress.SampleProgress`); the bands to stdout.
    """
    executor, close = open_executor(args, models, args.samples)
    progress = SampleProgress()
    start = time.perf_counter()
    try:
        bands = monte_carlo(case, models, n=args.samples, seed=args.seed, slip=case.run.slip,
                            executor=executor, progress=progress)
        first_order = delta_method(case, models, slip=case.run.slip, executor=executor)
    finally:
        progress.close()
        close()
    if len(models) > 1:
        say(f"{len(models)} models, {args.samples} samples each, and the first-order sd: "
            f"{duration_text(time.perf_counter() - start)}", file=sys.stderr)
    say()
    say(format_bands(bands, first_order))
    return bands
