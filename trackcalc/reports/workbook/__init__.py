"""Excel calculation sheets that recalculate.

:func:`write_workbook` exports a case and its slip sweep as an ``.xlsx``
calculation sheet that an engineer can open, read, check and recalculate:

``Inputs``
    every case parameter (key, symbol, description, value, unit, valid range,
    source), each value cell a defined name ``in_<key>`` with data
    validation of its range, and the run options.
``Results``
    one table per model against slip (vehicle totals), frozen headers.
``Charts``
    native scatter charts of the forces and the efficiency against slip.
``Uniform``
    the uniform-pressure model as live Excel formulas on the named inputs
    (the closed form of the thrust integral, eqs. 4.3, 4.9, 4.30, 4.32–4.35).
``Trapezoidal``, ``Rigid``, ``Flexible``
    node-by-node sheets at one slip, as the thesis spreadsheet worked: one row
    per node, pressure, shear displacement, shear stress and force components
    as formulas, totals by the trapezoid rule; the solver's results that a
    sheet cannot reproduce (the weight-transfer fixed point, the wheel
    sinkages and the geometry) enter as labelled values.
``Data``
    the whole sweep, every column, as values.
``About``
    version, date, case, options, and the equations each sheet implements.

:func:`~trackcalc.iotools.workbook_reader.read_case_from_workbook` reads the
Inputs sheet of such a workbook (possibly edited) back into a
:class:`~trackcalc.models.case.Case`, with the same checks and messages as a
case file; the layout both sides agree on is
:mod:`trackcalc.iotools.workbook_format`, and ``docs/excel.md`` describes it.

The package is one module per concern: :mod:`.cells` (the writer, the
:class:`Check` of each formula cell, number formats, validation, row
heights), :mod:`.formulas` (one builder for the text of each Excel formula
that carries an equation), :mod:`.inputs` (the Inputs and Uncertainty
sheets), :mod:`.uniform` (the live Uniform sheet), :mod:`.nodes` (the nodes
of the node sheets and their sums), :mod:`.node_sheets` (the Trapezoidal,
Rigid and Flexible sheets), :mod:`.node_totals` (their totals blocks),
:mod:`.summary` (Results, Charts, Data, About) and this module
(:func:`build_workbook`, :func:`write_workbook`).  openpyxl is imported
inside the functions, so that importing this package (or :mod:`trackcalc`)
does not load it.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from ...core.errors import CaseFileError, TrackcalcError
from ...core.parameters import MODEL_NAMES, SINKAGE_MODES
from ...iotools.atomic import write_atomic
from ...iotools.workbook_format import (
    FORMAT_MARKER,
    INPUT_NAMES,
    INPUTS_SHEET,
    UNCERTAINTY_SHEET,
    check_node_slip,
)
from ...models.case import Case, make_run
from ...models.sweep import sweep
from ..bandsheet import write_bands_sheet
from ..sheetlayout import page_setup
from .cells import EXACT_RTOL, Book, Check, Writer
from .inputs import EXPLORER_MARK, write_inputs, write_uncertainty  # noqa: F401 - ui uses the mark
from .node_sheets import PRINT_NODES, SHEET_TITLES, write_node_sheet
from .nodes import NODE_INTERVALS
from .summary import write_about, write_charts, write_data, write_results
from .uniform import write_uniform

__all__ = [
    "write_workbook",
    "build_workbook",
    "Book",
    "Check",
    "FORMAT_MARKER",
    "NODE_INTERVALS",
    "PRINT_NODES",
    "EXACT_RTOL",
    "INPUT_NAMES",
]


def build_workbook(case: Case, models=None, slip=None, node_slip=0.2, sinkage=None,
                   results=None, failures=()) -> Book:
    """Build the calculation workbook in memory (see :func:`write_workbook`).

    Returns
    -------
    Book
        the openpyxl workbook, the value every formula cell must take after
        recalculation (``checks``) and the stated tolerance of each node sheet.
    """
    from openpyxl import Workbook
    from openpyxl.styles import Font

    node_slip = check_node_slip(node_slip)
    if sinkage is not None and sinkage not in SINKAGE_MODES:
        raise CaseFileError(f"sinkage = {sinkage!r} is not one of {', '.join(SINKAGE_MODES)}")
    failed = {f.model: f for f in failures or ()}
    if results is not None:
        names = list(dict.fromkeys(results["model"]))
        if failed:  # the models asked for, those that failed everywhere too
            asked = (list(failed) if models is None else
                     [models] if isinstance(models, str) else list(models))
            names += [m for m in asked if m in failed and m not in names]
            if models is not None:
                names = [m for m in asked if m in names]
        df = results.reset_index(drop=True)
    else:
        if models is None:
            names = list(case.run.models)
        else:
            names = [models] if isinstance(models, str) else list(models)
        df = sweep(case, names, slip, sinkage=sinkage)
    for m in names:
        if m not in MODEL_NAMES:
            raise CaseFileError(f"unknown model {m!r}; valid models: {', '.join(MODEL_NAMES)}")
    frames = {m: df[df["model"] == m].reset_index(drop=True) for m in names}
    slips = frames[names[0]]["slip"].to_numpy(dtype=float)
    if failed:  # a failed model has no rows at some slips: the sweep is the one asked for
        frames = {m: f for m, f in frames.items() if not f.empty}
        slips = np.unique(df["slip"].to_numpy(dtype=float) if slip is None
                          else np.asarray(slip, dtype=float))
    run = make_run(names, float(np.min(slips)), float(np.max(slips)), int(slips.size))
    sinkage_note = ""
    track = case.track
    if sinkage is not None and sinkage != track.sinkage:
        sinkage_note = f" (set for this export; the case file says {track.sinkage})"
        track = dataclasses.replace(track, sinkage=sinkage)
    case = dataclasses.replace(case, run=run, track=track)

    wb = Workbook()
    wb.calculation.fullCalcOnLoad = True
    wb.properties.creator = "trackcalc"
    wb.properties.title = "trackcalc calculation sheet"
    wb.properties.keywords = FORMAT_MARKER
    w = Writer(wb)
    ws_in = wb.active
    ws_in.title = INPUTS_SHEET
    write_inputs(w, ws_in, case, node_slip)
    sheets = [INPUTS_SHEET]
    if case.uncertainty:
        write_uncertainty(w, wb.create_sheet(UNCERTAINTY_SHEET), case)
        sheets.append(UNCERTAINTY_SHEET)
    ws_res = wb.create_sheet("Results")
    ws_chart = wb.create_sheet("Charts")
    sheets += ["Results", "Charts"]
    uniform_layout = None
    if "uniform" in frames:
        ws_u = wb.create_sheet(SHEET_TITLES["uniform"])
        uniform_layout = write_uniform(w, ws_u, case, frames["uniform"])
        sheets.append(ws_u.title)
    elif "uniform" in failed:
        _write_not_computed(wb.create_sheet(SHEET_TITLES["uniform"]), failed["uniform"])
    book = Book(wb, w.checks, w.tolerances)
    if node_slip is not None:
        for m in ("trapezoidal", "multipeak", "rigid", "flexible"):
            if m in frames:
                ws_n = wb.create_sheet(SHEET_TITLES[m])
                try:
                    write_node_sheet(w, ws_n, case, m, node_slip, sinkage)
                except TrackcalcError as exc:
                    if m not in failed:  # a model that solved the sweep: the export fails
                        raise
                    wb.remove(ws_n)
                    _write_not_computed(wb.create_sheet(SHEET_TITLES[m]), failed[m],
                                        f"has no node table: the model has no solution at "
                                        f"the node slip {node_slip:g} ({exc})")
                    continue
                sheets.append(SHEET_TITLES[m])
            elif m in failed:
                _write_not_computed(wb.create_sheet(SHEET_TITLES[m]), failed[m])
    blocks = write_results(w, ws_res, case, frames, uniform_layout)
    if failed:  # a line on the printed page, the reasons below the tables
        ws_res.cell(row=1, column=5, value="No result: " + ", ".join(
            f"{f.model} ({len(f.failed_slips)} of {f.n_slips} slips)" for f in failed.values())
            + "; why: below the tables").font = Font(bold=True)
        row = ws_res.max_row + 2
        ws_res.cell(row=row, column=1, value="Models without a result at some slips (no "
                    "rows there in the tables above):").font = Font(bold=True)
        for k, f in enumerate(failed.values(), start=1):
            ws_res.cell(row=row + k, column=1, value=f.describe())
    write_charts(ws_chart, ws_res, blocks)
    ws_data = wb.create_sheet("Data")
    write_data(w, ws_data, df)
    ws_about = wb.create_sheet("About")
    sheets += ["Data", "About"]
    write_about(w, ws_about, case, names, slips, node_slip, sinkage_note, sheets, book)
    return book


def _write_not_computed(ws, failure, detail=None) -> None:
    """A model's sheet that says why it holds no numbers (the model failed)."""
    from openpyxl.styles import Alignment, Font

    ws["A1"] = f"{ws.title}: not computed"
    ws["A1"].font = Font(bold=True, size=14)
    ws["A3"] = failure.describe()
    if detail:
        ws["A4"] = f"This sheet {detail}"
    ws["A6"] = ("The other models' sheets hold their results; the Results sheet lists what "
                "failed. Change the inputs the message names and export again.")
    ws.column_dimensions["A"].width = 110
    for cell in ("A3", "A4", "A6"):
        ws[cell].alignment = Alignment(wrap_text=True, vertical="top")
    page_setup(ws, "A1:A6")  # one landscape page, the column's width on it


def write_workbook(case: Case, path, models=None, slip=None, node_slip=0.2, sinkage=None,
                   results=None, bands=None, failures=()) -> Path:
    """Write the calculation workbook of a case to an ``.xlsx`` file, atomically.

    Parameters
    ----------
    case : Case
        the calculation case
    path : str or Path
        the workbook to write; must end in ``.xlsx`` [-]
    models : str or sequence of str, optional
        models to compute; default the case's ``[run] models`` [-]
    slip : array_like, optional
        slips of the sweep, in [0, 1]; default the case's ``[run] slip`` [-]
    node_slip : float or None, optional
        slip of the node-by-node sheets (trapezoidal, rigid, flexible); None
        writes none [-]
    sinkage : {"equilibrium", "chapter"}, optional
        sinkage mode of the rigid and flexible models; default the case's.
        The Inputs sheet records the mode used [-]
    results : pandas.DataFrame, optional
        a sweep of this case (:func:`trackcalc.sweep`) to write instead of
        computing it; its models and slips then define the run [-]
    failures : sequence of ModelFailure, optional
        the models of ``results`` that failed at some slips
        (:func:`trackcalc.models.sweep_models`): ``results`` has no rows
        there; a model without any has a sheet that says why instead of
        numbers, as has a node sheet whose slip it failed at, and the Results
        sheet lists them [-]
    bands : Bands, optional
        Monte Carlo bands of the case (:func:`trackcalc.analysis.uncertainty.monte_carlo`):
        adds a Bands sheet and its chart before About
        (:func:`trackcalc.reports.bandsheet.write_bands_sheet`) [-]

    Returns
    -------
    Path
        ``path``

    Raises
    ------
    CaseFileError
        for a path that cannot be written (missing folder, no permission,
        not ``.xlsx``); a failed export leaves no file and an existing file
        untouched.

    Examples
    --------
    >>> import tempfile, pathlib, trackcalc
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "book.xlsx"
    >>> write_workbook(trackcalc.default_case(), p, models="uniform").name
    'book.xlsx'
    >>> trackcalc.load_case(p).soil.c_a
    2690.0
    """

    p = Path(path)
    if p.suffix.lower() != ".xlsx":
        raise CaseFileError(f"cannot write {p}: an Excel workbook must end in .xlsx")
    if p.is_dir():
        raise CaseFileError(f"cannot write {p}: it is a folder")
    book = build_workbook(case, models=models, slip=slip, node_slip=node_slip, sinkage=sinkage,
                          results=results, failures=failures)
    if bands is not None:
        wb = book.workbook
        write_bands_sheet(wb, bands)
        for name in ("Bands", "Bands chart"):  # before About, which stays last
            wb.move_sheet(name, offset=wb.sheetnames.index("About") - wb.sheetnames.index(name))
    try:
        return write_atomic(p, lambda tmp: book.workbook.save(tmp))
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise CaseFileError(f"cannot write {p}: {reason}") from None
