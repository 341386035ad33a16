"""The ``trackcalc`` command line: the headless job.

``trackcalc run [CASE] [--model M1,M2] [--slip START:STOP:NUM] [-o OUT.csv]``
computes a case (the built-in default when CASE is omitted), prints a table
in kN and % and writes the results.  ``trackcalc init PATH`` writes the
default case as a commented TOML file to start from.
``trackcalc fit-sinkage FILE.csv [--toml OUT.toml]`` and ``trackcalc fit-shear
FILE.csv [--surface rubber|steel] [--toml OUT.toml]`` fit bevameter records
(sections 4.2, 4.3), print the estimates with their intervals and write the
fitted ``[soil]`` table.  ``trackcalc compare CASE RECORDS`` sets models
against measured traction records, ``trackcalc fit-traction CASE RECORDS
--free K,c_a`` calibrates case keys to them (issue 11).

Every error the user can cause ends the command with one line on stderr,
``trackcalc: error: ...``, exit status 2, and no output file written or left
half-written.

A reader that stops early (``trackcalc run | head``) is not an error: the
rest of the output goes to the null device, the command finishes its work
(writes its ``-o`` files) and exits 0, without a message.  Status 0 rather
than 141 (a death by SIGPIPE, what ``cat | head`` reports) because the work
asked for was done: only the display was cut short, by the reader's choice,
and a script under ``set -o pipefail`` should not fail for it.

Start-up: this module imports only the standard library, the parameter
registry and the errors at module level; each command imports what it needs
(numpy, pandas, scipy, pint come with the models and the readers), so that
``trackcalc --version`` and ``--help`` answer at once (bench/bench_startup.py).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import warnings
from pathlib import Path

from .core.errors import CaseFileError, PlausibilityWarning, TrackcalcError
from .core.parameters import MODEL_NAMES, SINKAGE_MODES
from .core.version import __version__

__all__ = ["main"]


def _say(*args, file=None, **kwargs) -> None:
    """``print``, except that a reader gone away silences the stream instead of failing.

    ``trackcalc run | head`` closes the pipe after ten lines; the next write
    raises BrokenPipeError.  The stream's file descriptor is then pointed at
    the null device (the recipe of the Python documentation, "Note on
    SIGPIPE"), so that later writes and the flush at exit succeed quietly,
    and the command carries on.
    """
    stream = sys.stdout if file is None else file
    try:
        print(*args, file=stream, **kwargs)
    except BrokenPipeError:
        _to_devnull(stream)


def _flush(stream) -> None:
    try:
        stream.flush()
    except BrokenPipeError:
        _to_devnull(stream)
    except (AttributeError, ValueError):  # a replaced or closed stream: nothing to flush
        pass


def _to_devnull(stream) -> None:
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):  # not a file (a test's StringIO)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)


def _parse_slip(text: str):
    parts = text.split(":")
    if len(parts) != 3:
        raise CaseFileError(f"--slip {text!r} must be START:STOP:NUM, e.g. 0:0.6:25")
    from .core.units import parse_number

    try:  # plain ASCII decimals: float() would take "3_0" and full-width digits
        start, stop = parse_number(parts[0].strip()), parse_number(parts[1].strip())
        if not re.fullmatch(r"[0-9]+", parts[2].strip(), flags=re.ASCII):
            raise ValueError(parts[2])
        num = int(parts[2])
    except ValueError:
        raise CaseFileError(f"--slip {text!r} must be START:STOP:NUM with numbers, "
                            "e.g. 0:0.6:25") from None
    return start, stop, num


def _parse_models(text: str):
    models = [m.strip() for m in text.split(",") if m.strip()]
    if not models:
        raise CaseFileError("--model needs at least one model name")
    for m in models:
        if m not in MODEL_NAMES:
            raise CaseFileError(f"--model: unknown model {m!r}; valid models: "
                                f"{', '.join(MODEL_NAMES)}")
    return models


class _Outputs:
    """The files one command writes: checked and reserved before any work, written all or none.

    :meth:`add` checks a target (a file name, not a folder, in a folder that
    exists) and reserves a temporary file beside it, which also proves that
    the folder is writable; so a bad ``-o`` fails before anything is computed
    or printed.  :meth:`write` fills the temporary file, :meth:`commit`
    renames every temporary file onto its target once all are written.  On
    leaving the ``with`` block, temporary files not committed are removed, so
    a failure anywhere leaves the targets as they were.
    """

    def __init__(self):
        self._staged: dict[Path, Path] = {}  # target -> its temporary file

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for tmp in self._staged.values():
            tmp.unlink(missing_ok=True)
        self._staged.clear()

    def __iter__(self):
        return iter(list(self._staged))

    def add(self, option: str, path, suffixes: tuple[str, ...] = ()) -> Path:
        """Check ``path`` (given as ``option``) and reserve its temporary file."""
        import tempfile

        out = Path(path)
        if out.is_dir():
            raise CaseFileError(f"{option} {out} is a folder; give a file name"
                                + (f" ending in {' or '.join(suffixes)}" if suffixes else ""))
        if suffixes and out.suffix.lower() not in suffixes:
            raise CaseFileError(f"{option} {out}: unknown output format "
                                f"{out.suffix or '(none)'!r}; use a "
                                f"{' or '.join(suffixes)} file")
        folder = out.parent
        if not folder.exists():
            raise CaseFileError(f"{option} {out}: folder {folder} does not exist")
        if not folder.is_dir():
            raise CaseFileError(f"{option} {out}: {folder} is not a folder")
        key = out.resolve()
        if any(t.resolve() == key for t in self._staged):
            raise CaseFileError(f"{option} {out} is given twice")
        _check_replaceable(option, out)
        _remove_stale_temporaries(out)
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=f".tmp{out.suffix}",
                                       dir=folder)
        except OSError as exc:
            raise CaseFileError(f"{option} {out}: cannot write in folder {folder} "
                                f"({exc.strerror or exc})") from None
        os.close(fd)
        self._staged[out] = Path(tmp)
        return out

    def write(self, target: Path, write) -> None:
        """``write(tmp)`` fills the temporary file of ``target``."""
        tmp = self._staged[target]
        try:
            write(tmp)
        except OSError as exc:
            raise CaseFileError(f"cannot write {target}: {exc.strerror or exc}") from None
        except CaseFileError as exc:  # the workbook writer names the file it was given
            raise CaseFileError(str(exc).replace(str(tmp), str(target))) from None

    def commit(self) -> list[Path]:
        """Rename every temporary file onto its target; on a failure, remove those renamed."""
        umask = os.umask(0)
        os.umask(umask)
        done = []
        try:
            for target, tmp in self._staged.items():
                os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private
                os.replace(tmp, target)
                done.append(target)
        except OSError as exc:
            for target in done:  # all or none: the ones of this run already in place go
                target.unlink(missing_ok=True)
            failed = next(t for t in self._staged if t not in done)
            removed = f" (removed {', '.join(map(str, done))}, written by this run)" if done \
                else ""
            raise CaseFileError(f"cannot write {failed}: {exc.strerror or exc}{removed}") \
                from None
        finally:
            self._staged = {t: p for t, p in self._staged.items() if t not in done}
        return done


#: Most rows printed to a terminal (a file or a pipe gets every row).
TERMINAL_ROWS = 400


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


#: A temporary file of a run that was killed is removed by a later run after this [s].
STALE_TEMPORARY_S = 3600.0


def _check_replaceable(option: str, out: Path) -> None:
    """Refuse to replace what a user would not want replaced underneath them."""
    lock = out.parent / f".~lock.{out.name}#"
    if lock.exists():  # LibreOffice's lock file: the workbook is open there
        raise CaseFileError(f"{option} {out} is open in LibreOffice (lock file {lock.name}): "
                            "close it there first, or write to another name")
    if out.is_symlink():
        raise CaseFileError(f"{option} {out} is a symbolic link to {os.readlink(out)}: give "
                            "the file itself (a new file would replace the link)")
    if out.exists() and not out.stat().st_mode & 0o222:
        raise CaseFileError(f"{option} {out} exists and is read-only: make it writable or "
                            "write to another name")


def _remove_stale_temporaries(out: Path) -> None:
    """Remove what a killed run (SIGKILL, power loss) left beside ``out``: ``.NAME.*.tmp*``.

    Only files of that pattern, older than :data:`STALE_TEMPORARY_S`, so that a
    run still writing the same target keeps its own.
    """
    import time

    now = time.time()
    for tmp in out.parent.glob(f".{out.name}.*.tmp*"):
        try:
            if tmp.is_file() and now - tmp.stat().st_mtime > STALE_TEMPORARY_S:
                tmp.unlink()
        except OSError:
            pass  # not ours to fight over: a file we cannot remove stays


def _cmd_run(args, outputs: _Outputs) -> int:
    for out in args.output or []:  # before any work, the imports included: a bad -o costs nothing
        outputs.add("-o", out, suffixes=(".csv", ".xlsx"))

    from dataclasses import replace

    from .iotools.casefile import default_case
    from .iotools.load import load_case
    from .models.case import make_run
    from .models.sweep import sweep
    from .reports.tables import format_table

    node_slip = 0.2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        if args.case and Path(args.case).suffix.lower() == ".xlsx":
            from .iotools.workbook_reader import read_workbook

            book = read_workbook(args.case)  # the case and the node slip, in one reading
            case, node_slip = book.case, book.node_slip or node_slip
        else:
            case = load_case(args.case) if args.case else default_case()
    _print_warnings(caught, PlausibilityWarning)
    run = case.run
    models = _parse_models(args.model) if args.model else list(run.models)
    if args.slip:
        start, stop, num = _parse_slip(args.slip)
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
    _say(f"trackcalc {__version__}: {case.origin}")
    _say(f"soil: {case.soil.name or '(unnamed)'}; vehicle {case.vehicle.weight / 1e3:g} kN "
         f"on {case.vehicle.tracks} tracks")
    if len(df) > TERMINAL_ROWS and _is_terminal(sys.stdout):  # a long table nobody reads
        shown = df.iloc[:TERMINAL_ROWS // 2]
        _say(format_table(shown))
        _say(f"... {len(df) - len(shown)} more rows of {len(df)}: write them all with "
             "-o results.csv, or pipe the output")
    else:
        _say(format_table(df))
    bands = _run_samples(args, case, models) if args.samples is not None else None
    for out in outputs:
        if out.suffix.lower() == ".xlsx":
            from .reports.workbook import write_workbook

            outputs.write(out, lambda tmp: write_workbook(
                case, tmp, models=models, slip=case.run.slip, node_slip=node_slip,
                sinkage=args.sinkage, results=df, bands=bands))
        elif bands is not None:  # a CSV of a sampled run is the band table
            from .reports.bandsheet import bands_csv_text

            text = bands_csv_text(bands)
            outputs.write(out, lambda tmp, text=text: tmp.write_text(text, encoding="utf-8"))
        else:
            outputs.write(out, lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))
    for out in outputs.commit():
        _say(f"wrote {out}")
    return 0


class _Progress:
    """``samples 1200/4000 (30 %)`` on stderr, redrawn in place: only on a terminal, and
    only once a run has taken a couple of seconds (a short run prints nothing)."""

    def __init__(self, what: str, after_s: float = 2.0):
        import time

        self.what, self.after_s, self.start = what, after_s, time.perf_counter()
        self.shown = False
        self.live = _is_terminal(sys.stderr)

    def __call__(self, done: int, total: int) -> None:
        import time

        elapsed = time.perf_counter() - self.start
        if not self.live or (elapsed < self.after_s and not self.shown):
            return
        self.shown = True
        sys.stderr.write(f"\r{self.what} {done}/{total} ({100 * done / total:.0f} %), "
                         f"{elapsed:.0f} s")
        sys.stderr.flush()

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _executor(args):
    """The executor of ``--processes N`` or ``--scheduler ADDRESS``, and what closes it."""
    if args.processes is not None and args.scheduler:
        raise CaseFileError("--processes and --scheduler: give one of them")
    if args.processes is not None:
        if args.processes < 1:
            raise CaseFileError(f"--processes {args.processes} must be a whole number >= 1")
        from concurrent.futures import ProcessPoolExecutor

        ex = ProcessPoolExecutor(max_workers=args.processes)
        return ex, ex.shutdown
    if args.scheduler:
        try:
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
    """The Monte Carlo bands of ``run --samples``: printed, returned for the -o files."""
    from .analysis.uncertainty import delta_method, monte_carlo
    from .reports.tables import format_bands

    if args.samples < 1:
        raise CaseFileError(f"--samples {args.samples} must be a whole number >= 1")
    executor, close = _executor(args)
    progress = _Progress("samples")
    try:
        bands = monte_carlo(case, models, n=args.samples, seed=args.seed, slip=case.run.slip,
                            executor=executor, progress=progress)
        first_order = delta_method(case, models, slip=case.run.slip, executor=executor)
    finally:
        progress.close()
        close()
    _say()
    _say(format_bands(bands, first_order))
    return bands


def _cmd_init(args, outputs: _Outputs) -> int:
    from .iotools.atomic import write_atomic
    from .iotools.casefile import default_case_text

    path = Path(args.path)
    if path.exists() and not args.force:
        raise CaseFileError(f"{path} exists; use --force to overwrite it")
    write_atomic(path, lambda tmp: tmp.write_text(default_case_text(), encoding="utf-8"))
    _say(f"wrote {path}")
    return 0


def _toml_target(args, outputs: _Outputs):
    """The --toml path, checked and reserved before any work so that a refusal costs nothing."""
    if not args.toml:
        return None
    out = Path(args.toml)
    if out.exists() and not args.force:
        raise CaseFileError(f"--toml {out} exists; use --force to overwrite it")
    return outputs.add("--toml", out)


def _print_fit_warnings(caught):
    from .fitting import FitWarning

    for msg in dict.fromkeys(str(w.message) for w in caught
                             if issubclass(w.category, FitWarning)):
        _say(f"trackcalc: warning: {msg}", file=sys.stderr)


def _print_warnings(caught, category):
    """Warnings of ``category`` as one line each on stderr; the others passed on as they were."""
    for w in caught:
        if issubclass(w.category, category):
            _say(f"trackcalc: warning: {w.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)


def _est(fit, name, scale, fmt):
    """``estimate [lo, hi]`` of one parameter, in display units."""
    lo, hi = fit.interval(name)
    v = fit[name]
    return f"{v / scale:{fmt}} [{lo / scale:{fmt}}, {hi / scale:{fmt}}]"


def _fit_header(args, command, what):
    pct = f"{100 * args.confidence:g} %"
    return [f"[soil] values fitted by trackcalc {__version__} ({command}) from {args.file}:",
            what, f"SI units (angles in degrees); sd: the standard error; {pct} intervals in the "
            "comments; [correlation]: the fit's correlations.",
            "Merge into the [soil] and [correlation] tables of a case file (docs/case-file.md, "
            "Uncertain values)."]


def _cmd_fit_sinkage(args, outputs: _Outputs) -> int:
    from .iotools.records import read_sinkage_csv
    from .iotools.soiltoml import fit_soil_toml

    if args.per_plate and args.toml:
        raise CaseFileError("--toml needs k_c and k_phi, which --per-plate does not fit")
    out = _toml_target(args, outputs)
    records = read_sinkage_csv(args.file, min_plate_sizes=1 if args.per_plate else 2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = records.fit(joint=not args.per_plate, confidence=args.confidence)
    pct = f"{100 * args.confidence:g} %"
    _say(f"trackcalc {__version__}: fit-sinkage {args.file}")
    _say(f"each plate, p = k z^n (eq. 2.1); k in kN/m^(n+2), {pct} intervals in brackets")
    head = (f"{'plate':<12}{'b mm':>8}{'points':>7}  {'method':<7}{'k':>32}  {'n':>26}"
            f"{'R²':>10}")
    _say(head)
    _say("-" * len(head))
    for pf in fit.plates.values():
        for method, r in (("nls", pf.nls), ("log", pf.log)):
            _say(f"{pf.label:<12.12}{1e3 * pf.width:>8.4g}{r.n_points:>7d}  {method:<7}"
                 f"{_est(r, 'k', 1e3, '.2f'):>32}  {_est(r, 'n', 1.0, '.4f'):>26}"
                 f"{r.r_squared:>10.6f}")
    _say("(nls: nonlinear least squares; log: Wong's weighted log-linear fit)")
    if fit.joint is not None:
        _say()
        _say(fit.joint.summary())
        if fit.two_plate is not None:
            t = fit.two_plate
            _say(f"  two-plate closed form at n = {t['n']:.6g}: k_c = {t['k_c'] / 1e3:.6g} "
                 f"kN/m^(n+1), k_phi = {t['k_phi'] / 1e3:.6g} kN/m^(n+2)")
    _print_fit_warnings(caught)
    if out is not None:
        n_sizes = len(set(records.width.tolist()))
        text = fit_soil_toml(fit, _fit_header(
            args, "fit-sinkage", f"k_c, k_phi, n jointly over {n_sizes} plate sizes by "
            "nonlinear least squares (eq. 2.1)."))
        outputs.write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        outputs.commit()
        _say(f"wrote {out}")
    return 0


def _cmd_fit_shear(args, outputs: _Outputs) -> int:
    from .fitting import SURFACES
    from .iotools.records import read_shear_csv
    from .iotools.soiltoml import fit_soil_toml

    out = _toml_target(args, outputs)
    records = read_shear_csv(args.file)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = records.fit(surface=args.surface, method=args.method, confidence=args.confidence)
    c_name, angle_name = SURFACES[args.surface]
    pct = f"{100 * args.confidence:g} %"
    _say(f"trackcalc {__version__}: fit-shear {args.file} ({args.surface})")
    _say(f"each record, tau = tau_max (1 - exp(-j/K)) (eqs. 2.6, 4.2); {pct} intervals in "
         "brackets")
    head = (f"{'record':<12}{'p kPa':>9}{'points':>7}  {'tau_max kPa':>28}  {'K mm':>26}"
            f"{'R²':>10}")
    _say(head)
    _say("-" * len(head))
    for rf in fit.records.values():
        r = rf.fit
        _say(f"{rf.label:<12.12}{rf.normal_pressure / 1e3:>9.4g}{r.n_points:>7d}  "
             f"{_est(r, 'tau_max', 1e3, '.3f'):>28}  {_est(r, 'K', 1e-3, '.2f'):>26}"
             f"{r.r_squared:>10.6f}")
    for result in (fit.line, fit.K, fit.joint):
        _say()
        _say(result.summary())
    source = ("the joint fit" if args.method == "joint"
              else f"the line through the peaks{' and the mean K' if 'K' in fit.soil else ''}")
    _say()
    _say(f"[soil] values from {source}: " + ", ".join(
        f"{k} = {v:.6g}" for k, v in fit.soil.items()) + " (SI, degrees)")
    _print_fit_warnings(caught)
    if out is not None:
        what = ("rubber on soil (eqs. 4.1, 4.2)" if args.surface == "rubber"
                else "soil on soil, steel grousers (eqs. 2.6, 2.11)")
        text = fit_soil_toml(fit, _fit_header(
            args, "fit-shear", f"{c_name}, {angle_name} of {what}, from {source}."))
        outputs.write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        outputs.commit()
        _say(f"wrote {out}")
    return 0


_REPORT_SUFFIXES = (".xlsx", ".csv", ".png", ".pdf", ".svg")


def _load_case_arg(path):
    """A case from a TOML file or a workbook trackcalc wrote, plausibility warnings printed."""
    from .iotools.load import load_case

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PlausibilityWarning)
        case = load_case(path)
    _print_warnings(caught, PlausibilityWarning)
    return case


def _read_records(args):
    """The traction records of ``args.records``, the runs of ``--test`` only, report printed."""
    from .iotools.traction import read_traction_records

    rec = read_traction_records(args.records, duplicates=args.duplicates)
    if args.test:
        rec = rec.select([t.strip() for t in args.test.split(",") if t.strip()])
    _say(rec.report())
    return rec


def _with_file(exc: TrackcalcError, path) -> TrackcalcError:
    """The error of a model or a fit, with the case file it is about in front."""
    text = str(exc)
    return type(exc)(text if text.startswith(str(path)) else f"{path}: {text}")


def _add_report_targets(args, outputs: _Outputs, suffixes=_REPORT_SUFFIXES) -> None:
    """Check and reserve every ``-o`` before any work; a plot needs matplotlib."""
    for out in args.output or []:
        target = outputs.add("-o", out, suffixes=suffixes)
        if target.suffix.lower() in (".png", ".pdf", ".svg"):
            import importlib.util

            if importlib.util.find_spec("matplotlib") is None:
                raise CaseFileError(f"-o {target}: a plot needs matplotlib: pip install "
                                    "matplotlib (or the notebooks extra, "
                                    "pip install 'trackcalc[notebooks]')")


def _write_reports(outputs: _Outputs, comparison, fit=None) -> None:
    """Fill every ``-o`` target of compare/fit-traction: a workbook, the points as CSV, a plot."""
    for out in outputs:
        suffix = out.suffix.lower()
        if suffix == ".xlsx":
            from .reports.fieldbook import write_comparison_workbook, write_traction_workbook

            if fit is None:
                outputs.write(out, lambda tmp: write_comparison_workbook(tmp, comparison))
            else:
                outputs.write(out, lambda tmp: write_traction_workbook(tmp, fit))
        elif suffix == ".csv":
            from .reports.fieldbook import write_comparison_csv

            outputs.write(out, lambda tmp: write_comparison_csv(tmp, comparison))
        elif suffix in (".png", ".pdf", ".svg"):
            outputs.write(out, lambda tmp, suffix=suffix: _save_plot(tmp, suffix, comparison,
                                                                     fit))


def _save_plot(path, suffix, comparison, fit):
    import matplotlib

    matplotlib.use("Agg")  # headless: no display needed
    import matplotlib.pyplot as plt

    from .ui.plotting import plot_calibration, plot_traction_comparison, plot_traction_residuals

    quantities = comparison.quantities
    if fit is not None:  # one row a measured quantity: curves before/after, residuals
        fig, axes = plt.subplots(len(quantities), 2, figsize=(14.0, 5.2 * len(quantities)),
                                 squeeze=False, constrained_layout=True)
        for k, q in enumerate(quantities):
            plot_calibration(fit, quantity=q, axes=axes[k])
    else:  # one column a measured quantity: records and curves, residuals below
        fig, axes = plt.subplots(2, len(quantities), figsize=(7.5 * len(quantities), 9.0),
                                 squeeze=False, constrained_layout=True)
        for k, q in enumerate(quantities):
            plot_traction_comparison(comparison, quantity=q, ax=axes[0, k])
            plot_traction_residuals(comparison, quantity=q, ax=axes[1, k])
    try:  # "tight": the legends beside the axes and the titles stay inside the picture
        fig.savefig(path, format=suffix[1:], dpi=120, bbox_inches="tight")
    finally:
        plt.close(fig)


def _cmd_compare(args, outputs: _Outputs) -> int:
    _add_report_targets(args, outputs)  # before any work: a bad -o costs nothing
    from .analysis.compare import compare_traction

    case = _load_case_arg(args.case)
    models = _parse_models(args.model) if args.model else list(case.run.models)
    _say(f"trackcalc {__version__}: compare {case.origin} with {args.records}")
    rec = _read_records(args)
    try:
        comparison = compare_traction(case, rec, models, exact=args.exact)
    except TrackcalcError as exc:
        raise _with_file(exc, args.case) from None
    _say()
    _say(comparison.summary())
    _write_reports(outputs, comparison)
    for out in outputs.commit():
        _say(f"wrote {out}")
    return 0


def _parse_force(text: str, option: str) -> float:
    """A force given on the command line, a number in N or a quantity string ("0.3 kN")."""
    from .core.units import to_si

    return float(to_si(text, "force", option))


def _cmd_fit_traction(args, outputs: _Outputs) -> int:
    _add_report_targets(args, outputs)
    out_toml = _toml_target(args, outputs)
    out_case = None
    if args.case_toml:
        out_case = Path(args.case_toml)
        if out_case.exists() and not args.force:
            raise CaseFileError(f"--case-toml {out_case} exists; use --force to overwrite it")
        outputs.add("--case-toml", out_case)
    from .analysis.calibrate import LOSSES, calibrate_traction

    if args.loss not in LOSSES:
        raise CaseFileError(f"--loss {args.loss}: unknown loss; use one of {', '.join(LOSSES)}")
    f_scale = _parse_force(args.f_scale, "--f-scale") if args.f_scale else None
    if args.bins is not None and args.bins < 1:
        raise CaseFileError(f"--bins {args.bins} must be a whole number >= 1")
    if args.model not in MODEL_NAMES:
        raise CaseFileError(f"--model: unknown model {args.model!r}; valid models: "
                            f"{', '.join(MODEL_NAMES)}")
    case = _load_case_arg(args.case)
    _say(f"trackcalc {__version__}: fit-traction {case.origin} with {args.records}")
    rec = _read_records(args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            fit = calibrate_traction(case, rec, args.model, args.free, loss=args.loss,
                                     f_scale=f_scale, bins=args.bins,
                                     confidence=args.confidence, exact=args.exact)
        except TrackcalcError as exc:
            raise _with_file(exc, args.case) from None
    _say()
    _say(fit.summary())
    _say()
    _say("before calibration:")
    _say(fit.start.summary())
    _say("after calibration:")
    _say(fit.calibrated.summary())
    _print_fit_warnings(caught)
    if out_toml is not None or out_case is not None:
        import shlex

        from .iotools.soiltoml import traction_case_toml, traction_fit_toml

        header = ("Made by: trackcalc " + " ".join(shlex.quote(a) for a in args.argv),)
        for target, make in ((out_toml, traction_fit_toml), (out_case, traction_case_toml)):
            if target is not None:
                text = make(fit, records_file=str(args.records), header=header)
                outputs.write(target, lambda tmp, text=text: tmp.write_text(text,
                                                                            encoding="utf-8"))
    _write_reports(outputs, fit.calibrated, fit)
    for out in outputs.commit():
        _say(f"wrote {out}")
    return 0


_SENSITIVITY_SUFFIXES = (".csv", ".xlsx", ".png", ".pdf", ".svg")


def _parse_one_slip(text: str) -> float:
    from .core.units import parse_number

    try:
        slip = parse_number(text.strip())
    except ValueError:
        raise CaseFileError(f"--slip {text!r} must be one slip, a number in [0, 1], e.g. 0.2") \
            from None
    if not 0.0 <= slip <= 1.0:
        raise CaseFileError(f"--slip {text} is outside the valid range [0, 1]")
    return slip


def _cmd_sensitivity(args, outputs: _Outputs) -> int:
    _add_report_targets(args, outputs, _SENSITIVITY_SUFFIXES)  # before any work
    slip = _parse_one_slip(args.slip)
    if args.model not in MODEL_NAMES:
        raise CaseFileError(f"--model: unknown model {args.model!r}; valid models: "
                            f"{', '.join(MODEL_NAMES)}")
    n = args.samples
    if n < 0 or n == 1 or n & (n - 1):
        import math

        good = 2 ** max(1, round(math.log2(max(n, 2))))
        raise CaseFileError(f"--samples {n} must be 0 (no Sobol indices) or a power of 2 "
                            f"(the balance of Sobol' points), e.g. {good}")
    from .analysis.sensitivity import (
        SensitivityWarning,
        one_at_a_time,
        sensitivity_table,
        sobol_indices,
    )

    case = _load_case_arg(args.case)
    _say(f"trackcalc {__version__}: sensitivity of {case.origin}")
    if not case.uncertainty:
        _say("the case gives no uncertainty: every key moved by +-10 % of its value (one at a "
             "time)" + ("" if args.samples == 0 else "; for the Sobol indices, sd = 10 % / "
                        "1.96 (+-10 % as a 95 % interval)"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SensitivityWarning)
        try:
            oat = one_at_a_time(case, args.model, slip, names=args.keys, result=args.result)
            indices = None if args.samples == 0 else sobol_indices(
                case, args.model, slip, names=args.keys, result=args.result, n=args.samples,
                seed=args.seed)
        except TrackcalcError as exc:
            raise _with_file(exc, args.case) from None
    _say()
    _say(oat.summary())
    if indices is not None:
        _say()
        _say(indices.summary())
    _print_warnings(caught, SensitivityWarning)
    table = sensitivity_table(oat, indices)
    for out in outputs:
        suffix = out.suffix.lower()
        if suffix == ".csv":
            outputs.write(out, lambda tmp: table.to_csv(tmp, index=False, float_format="%.10g"))
        elif suffix == ".xlsx":
            outputs.write(out, lambda tmp: _write_sensitivity_xlsx(tmp, table, oat, indices))
        else:
            outputs.write(out, lambda tmp, suffix=suffix: _save_sensitivity_plot(
                tmp, suffix, oat, indices))
    for out in outputs.commit():
        _say(f"wrote {out}")
    return 0


def _write_sensitivity_xlsx(path, table, oat, indices):
    import pandas as pd

    notes = list(oat.notes) + (list(indices.notes) if indices is not None else [])
    with pd.ExcelWriter(path, engine="openpyxl") as book:
        table.to_excel(book, sheet_name="Sensitivity", index=False)
        pd.DataFrame({"note": notes}).to_excel(book, sheet_name="Notes", index=False)


def _save_sensitivity_plot(path, suffix, oat, indices):
    import matplotlib

    matplotlib.use("Agg")  # headless: no display needed
    import matplotlib.pyplot as plt

    from .ui.plotting import plot_sobol, plot_tornado

    rows = len(oat.table)
    panels = 1 if indices is None else 2
    fig, axes = plt.subplots(1, panels, figsize=(9.0 * panels, 1.8 + 0.6 * rows),
                             squeeze=False, constrained_layout=True)
    plot_tornado(oat, ax=axes[0, 0])
    if indices is not None:
        plot_sobol(indices, ax=axes[0, 1])
    try:
        fig.savefig(path, format=suffix[1:], dpi=120, bbox_inches="tight")
    finally:
        plt.close(fig)


def _cmd_app(args, outputs: _Outputs) -> int:  # writes no file: outputs stays empty
    try:
        from .ui.app import main as app_main
    except ModuleNotFoundError:  # ipywidgets or matplotlib: the app extra is not installed
        _say("trackcalc: error: install the app extra: pip install 'trackcalc[app]'",
             file=sys.stderr)
        return 2
    return app_main(args.case, port=args.port, open_browser=not args.no_browser)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line, like every other error."""

    def error(self, message):  # noqa: D102 - argparse API
        self.exit(2, f"trackcalc: error: {message} (see {self.prog} --help)\n")

    def _print_message(self, message, file=None):  # --help | head: no traceback
        if message:
            _say(message, end="", file=file or sys.stderr)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="trackcalc",
        description="Tractive performance of a rubber track on soft soil (thesis chapter IV).",
        epilog="Exit status: 0 when the command did its work (also when the reader of its "
               "output stops early, as `| head` does), 2 for an input, a file or an option "
               "that cannot be used (one line on stderr, no output file written).")
    parser.add_argument("--version", action="version", version=f"trackcalc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("run", help="compute a case and print/write the results")
    p.add_argument("case", nargs="?",
                   help="TOML case file, or a workbook trackcalc wrote (default: the built-in "
                        "case)")
    p.add_argument("--model", help=f"comma-separated models ({', '.join(MODEL_NAMES)})")
    p.add_argument("--slip", help="slip sweep START:STOP:NUM, slips in [0, 1]")
    p.add_argument("--sinkage", choices=SINKAGE_MODES,
                   help="rigid/flexible: wheel sinkage from equilibrium (default) or 4.19/4.20")
    p.add_argument("-o", "--output", action="append", metavar="OUT",
                   help="write the results to OUT.csv (table) or OUT.xlsx (calculation "
                        "workbook); may be repeated")
    p.add_argument("--samples", type=int, metavar="N",
                   help="Monte Carlo: N samples of the case's uncertain values "
                        "({ value, sd } in the case file); prints the bands, -o bands.csv "
                        "writes them, -o book.xlsx adds a Bands sheet")
    p.add_argument("--seed", type=int, default=0,
                   help="seed of the samples (default 0): the same seed, the same bands")
    p.add_argument("--processes", type=int, metavar="N",
                   help="solve the samples in a local pool of N processes")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="solve the samples on a dask.distributed cluster, e.g. "
                        "tcp://127.0.0.1:8786 (pip install 'trackcalc[cluster]')")
    p.set_defaults(func=_cmd_run)
    p = sub.add_parser("init", help="write the default case as a commented TOML file")
    p.add_argument("path", help="where to write the case file")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=_cmd_init)
    p = sub.add_parser("fit-sinkage",
                       help="fit k_c, k_phi, n to bevameter plate-sinkage records (CSV)")
    p.add_argument("file", help="CSV of plate, shape, size, sinkage, pressure (data/README.md)")
    p.add_argument("--per-plate", action="store_true",
                   help="fit each plate's k and n only (one plate size is enough)")
    _add_fit_output(p)
    p.set_defaults(func=_cmd_fit_sinkage)
    p = sub.add_parser("fit-shear",
                       help="fit K and c_a, delta (or c, phi) to shear-plate records (CSV)")
    p.add_argument("file", help="CSV of test, normal pressure, displacement, shear stress "
                   "(data/README.md)")
    p.add_argument("--surface", choices=("rubber", "steel"), default="rubber",
                   help="rubber plate: c_a, delta (eq. 4.1, default); steel grousers: c, phi "
                   "(eq. 2.11)")
    p.add_argument("--method", choices=("peaks", "joint"), default="peaks",
                   help="[soil] from the line through the peaks and the mean K (default) or "
                   "from the joint fit of all records")
    _add_fit_output(p)
    p.set_defaults(func=_cmd_fit_shear)
    p = sub.add_parser("compare", help="set models against measured traction records")
    _add_traction_input(p)
    p.add_argument("--model", help=f"comma-separated models ({', '.join(MODEL_NAMES)}; "
                   "default: the case's [run] models)")
    _add_report_output(p)
    p.set_defaults(func=_cmd_compare)
    p = sub.add_parser("fit-traction",
                       help="calibrate case keys (K, c_a, internal_loss, ...) to measured "
                            "traction records")
    _add_traction_input(p)
    p.add_argument("--model", default="trapezoidal",
                   help=f"the model to calibrate ({', '.join(MODEL_NAMES)}; default "
                        "trapezoidal)")
    p.add_argument("--free", required=True,
                   help="comma-separated case keys to calibrate, e.g. K,c_a or "
                        "soil.K,track.internal_loss")
    p.add_argument("--loss", default="linear",
                   help="least-squares loss: linear (default), or a robust soft_l1, huber, "
                        "cauchy, arctan for data with outliers")
    p.add_argument("--f-scale", metavar="FORCE",
                   help="the robust loss's scale, e.g. '300 N' (default: 1.4826 x the median "
                        "absolute residual of the plain fit)")
    p.add_argument("--bins", type=int,
                   help="fit the means of this many slip bins per weight, quantity and run")
    _add_report_output(p)
    _add_fit_output(p)
    p.add_argument("--case-toml", metavar="CASE.toml",
                   help="write the whole case with the calibrated values put in, a case file "
                        "that trackcalc run reads")
    p.set_defaults(func=_cmd_fit_traction)
    p = sub.add_parser("sensitivity",
                       help="which input moves a result most: one-at-a-time +-1 sd swings "
                            "and Sobol indices at one slip")
    p.add_argument("case", help="TOML case file, or a workbook trackcalc wrote; its "
                   "uncertainty ({ value = ..., sd = ... }) gives the sds (else +-10 %%)")
    p.add_argument("--slip", required=True, help="the slip, in [0, 1], e.g. 0.2")
    p.add_argument("--model", default="trapezoidal",
                   help=f"the model ({', '.join(MODEL_NAMES)}; default trapezoidal)")
    p.add_argument("--result", default="drawbar_pull_N",
                   help="the result column (default drawbar_pull_N; also tractive_effort_N, "
                        "tractive_efficiency, ...)")
    p.add_argument("--keys", help="comma-separated case keys, e.g. soil.K,soil.c_a (default: "
                   "the case's uncertain keys, or the soil's c_a, delta, K, n, k_c, k_phi)")
    p.add_argument("--samples", type=int, default=1024,
                   help="Sobol base sample, a power of 2 (default 1024; the model is solved "
                        "samples x (keys + 2) times); 0: one at a time only")
    p.add_argument("--seed", type=int, default=0, help="seed of the Sobol sample (default 0)")
    p.add_argument("-o", "--output", action="append", metavar="OUT",
                   help="write OUT.csv (one row per key: swings and indices), OUT.xlsx (the "
                        "same and the notes) or OUT.png/.pdf/.svg (tornado chart and Sobol "
                        "indices); may be repeated")
    p.set_defaults(func=_cmd_sensitivity)
    p = sub.add_parser("app", help="open the dashboard in the browser (needs the app extra)")
    p.add_argument("case", nargs="?",
                   help="TOML case file or workbook to open with (default: the built-in case)")
    p.add_argument("--port", type=int, help="port on 127.0.0.1 (default 8866, or a free one)")
    p.add_argument("--no-browser", action="store_true",
                   help="only print the address; do not open a browser")
    p.set_defaults(func=_cmd_app)
    return parser


def _add_traction_input(p):
    p.add_argument("case", help="TOML case file, or a workbook trackcalc wrote: the vehicle, "
                   "track and soil of the test")
    p.add_argument("records", help="traction records, CSV or xlsx: slip or slip_pct, "
                   "drawbar_pull_<N|kN> and/or tractive_effort_<N|kN> (data/README.md)")
    p.add_argument("--test", help="comma-separated runs (the test column) to use; default all")
    p.add_argument("--duplicates", choices=("keep", "drop"), default="keep",
                   help="rows repeating an earlier row exactly: keep (default) or drop; "
                        "reported either way")
    p.add_argument("--exact", action="store_true", default=None,
                   help="solve the model at every distinct slip, however many (default: "
                        "exactly up to 1000, else on a slip grid with a stated error)")


def _add_report_output(p):
    p.add_argument("-o", "--output", action="append", metavar="OUT",
                   help="write OUT.xlsx (records, model values, residuals, charts), OUT.csv "
                        "(the points with model values and residuals) or OUT.png/.pdf/.svg "
                        "(the plot); may be repeated")


def _add_fit_output(p):
    p.add_argument("--toml", metavar="OUT.toml",
                   help="write the fitted values as { value, sd } (sd: the standard error), "
                        "commented with their intervals, and their correlations, to OUT.toml")
    p.add_argument("--force", action="store_true", help="overwrite an existing OUT.toml")
    p.add_argument("--confidence", type=float, default=0.95,
                   help="level of the intervals (default 0.95)")


def _terminate(signum, frame):  # SIGTERM ends the run as Ctrl-C does: temporaries removed
    raise KeyboardInterrupt


def main(argv=None) -> int:
    """Entry point of the ``trackcalc`` console script.

    Exit status 0 on success, 2 for an error the user can correct (one line
    on stderr), 130 when interrupted (Ctrl-C or SIGTERM: no traceback, no
    output file written or left half-written).
    """
    import signal

    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread (a test harness): keep the default
        pass
    try:
        args = build_parser().parse_args(argv)
        args.argv = list(sys.argv[1:] if argv is None else argv)
        try:
            with _Outputs() as outputs:  # what is not committed is removed, on any failure
                return args.func(args, outputs)
        except KeyboardInterrupt:
            _say("trackcalc: interrupted", file=sys.stderr)
            return 130
        except TrackcalcError as exc:
            _say(f"trackcalc: error: {exc}", file=sys.stderr)
            return 2
        except OSError as exc:
            where = f"{exc.filename}: " if exc.filename else ""
            _say(f"trackcalc: error: {where}{exc.strerror or exc}", file=sys.stderr)
            return 2
    finally:  # what is still buffered goes out now, where a closed pipe is handled
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        _flush(sys.stdout)
        _flush(sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
