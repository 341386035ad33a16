"""``trackcalc run``: compute a case, print the table, write the results.

``trackcalc run [CASE] [--model M1,M2] [--slip START:STOP:NUM] [-o OUT.csv]``
sweeps a case (the built-in default when CASE is omitted, a TOML case file
or a workbook trackcalc wrote), prints the table in kN and % and writes it
to ``-o`` files: a CSV of the table or the calculation workbook.  With
``--samples N`` it adds the Monte Carlo bands of the case's uncertain values
(printed, the CSV of the bands, a Bands sheet in the workbook), solved in a
local pool (``--processes``) or on a dask cluster (``--scheduler``).
"""

from __future__ import annotations

import concurrent.futures
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

from ..analysis.uncertainty import delta_method, monte_carlo
from ..core.errors import CaseFileError, PlausibilityWarning, TrackcalcError
from ..core.version import __version__
from ..iotools.atomic import OutputTransaction
from ..iotools.casefile import default_case
from ..iotools.load import load_case
from ..iotools.workbook_reader import read_workbook
from ..models.case import make_run
from ..models.sweep import sweep
from ..reports import workbook  # write_workbook looked up at each call (a test replaces it)
from ..reports.bandsheet import bands_csv_text
from ..reports.tables import format_bands, format_table
from .common import parse_models, parse_slip_range
from .console import is_terminal, print_warnings, say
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
    models = parse_models(args.model) if args.model else list(run.models)
    if args.slip:
        start, stop, num = parse_slip_range(args.slip)
    else:
        start, stop, num = run.slip_start, run.slip_stop, run.slip_num
    label = "--slip " if args.slip else "[run] slip."
    case = replace(case, run=make_run(models, start, stop, num, label=label))
    try:
        df = sweep(case, models, case.run.slip, sinkage=args.sinkage)
    except TrackcalcError as exc:  # a model's refusal: say which file it is about
        if args.case and not str(exc).startswith(str(args.case)):
            raise type(exc)(f"{args.case}: {exc}") from None
        raise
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
    bands = _run_samples(args, case, models) if args.samples is not None else None
    for out in outputs:
        if out.suffix.lower() == ".xlsx":
            outputs.write(out, lambda tmp: workbook.write_workbook(
                case, tmp, models=models, slip=case.run.slip, node_slip=node_slip,
                sinkage=args.sinkage, results=df, bands=bands))
        elif bands is not None:  # a CSV of a sampled run is the band table
            text = bands_csv_text(bands)
            outputs.write(out, lambda tmp, text=text: tmp.write_text(text, encoding="utf-8"))
        else:
            outputs.write(out, lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))
    for out in outputs.commit():
        say(f"wrote {out}")
    return 0


def _executor(args):
    """The executor of ``--processes N`` or ``--scheduler ADDRESS``, and what closes it."""
    if args.processes is not None and args.scheduler:
        raise CaseFileError("--processes and --scheduler: give one of them")
    if args.processes is not None:
        if args.processes < 1:
            raise CaseFileError(f"--processes {args.processes} must be a whole number >= 1")
        ex = concurrent.futures.ProcessPoolExecutor(max_workers=args.processes)
        return ex, ex.shutdown
    if args.scheduler:
        try:  # an optional extra, and a second to import: only when asked for
            from distributed import Client
        except ModuleNotFoundError:
            raise CaseFileError("--scheduler needs dask.distributed: pip install "
                                "'trackcalc[cluster]'") from None
        try:
            client = Client(args.scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise CaseFileError(f"--scheduler {args.scheduler}: cannot connect ({exc})") \
                from None
        return client.get_executor(), client.close
    return None, lambda: None


def _run_samples(args, case, models):
    """The Monte Carlo bands of ``run --samples``: printed, returned for the -o files.

    Progress, an estimate before a long model and each model's time go to
    stderr (:class:`~trackcalc.cli.progress.SampleProgress`); the bands to stdout.
    """
    if args.samples < 1:
        raise CaseFileError(f"--samples {args.samples} must be a whole number >= 1")
    executor, close = _executor(args)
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
