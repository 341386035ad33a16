"""Reading a calculation workbook's (possibly edited) Inputs sheet back into a case.

:func:`read_case_from_workbook` reads the Inputs sheet of a workbook that
:func:`~trackcalc.reports.workbook.write_workbook` wrote (and a person may
have edited) back into a :class:`~trackcalc.models.case.Case`, with the same
checks and messages as a case file.  What the sheets look like, the writer and
this reader take from :mod:`.workbook_format`.
"""

from __future__ import annotations

import io
import re
import warnings
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from xml.etree.ElementTree import ParseError

from ..core.errors import CaseFileError
from ..core.parameters import PARAMETERS
from ..models.case import Case
from .casefile import parse_case
from .workbook_format import (
    CORRELATION_HEADERS,
    FORMAT_MARKER,
    FORMAT_PREFIX,
    INPUTS_SHEET,
    KEY_HEADER,
    SD_HEADERS,
    UNCERTAINTY_SHEET,
    VALUE_HEADER,
    check_node_slip,
)

__all__ = ["read_workbook", "read_case_from_workbook", "WorkbookInputs", "MAX_WORKBOOK_BYTES"]

#: Largest workbook read (the default case's is about 0.3 MiB).
MAX_WORKBOOK_BYTES = 64 * 2**20


@dataclass(frozen=True)
class WorkbookInputs:
    """What :func:`read_workbook` finds on the Inputs sheet."""

    case: Case
    node_slip: float | None



def _cell_message(msg: str, cells: dict) -> str:
    """Append the Inputs cell of the first ``[table] key`` the message names."""
    m = re.search(r"\[(soil|vehicle|track|run)\] (?:slip\.)?(\w+)", msg)
    if m:
        table, key = m.groups()
        if table == "run" and "slip." in msg[m.start():m.end()]:
            key = "slip_" + key
        ref = cells.get(f"{table}.{key}")
        if ref:
            return f"{msg} (cell Inputs!{ref})"
    return msg


def read_workbook(path) -> WorkbookInputs:
    """Read the Inputs sheet of a workbook trackcalc wrote (and a person may have edited).

    Parameters
    ----------
    path : str or Path
        the ``.xlsx`` workbook [-]

    Returns
    -------
    WorkbookInputs
        the checked case (its run options included) and the node slip

    Raises
    ------
    CaseFileError
        for a file that cannot be read, a workbook trackcalc did not write,
        or a bad value (the message of a case file, with the cell).
    """
    from openpyxl import load_workbook
    from openpyxl.utils.exceptions import InvalidFileException

    p = Path(path)
    if p.is_dir():
        raise CaseFileError(f"{p}: cannot read the workbook (it is a folder)")
    if not p.exists():
        raise CaseFileError(f"{p}: cannot read the workbook (no such file)")

    def load(data_only):
        with warnings.catch_warnings():
            # Workbooks saved by Excel carry extensions openpyxl drops with a warning
            # (data-validation lists, conditional formats): harmless for the inputs.
            warnings.filterwarnings("ignore", category=UserWarning, module=r"openpyxl\b")
            try:
                # our own handle, closed even when openpyxl fails half-way through
                with open(p, "rb") as handle:
                    data = handle.read(MAX_WORKBOOK_BYTES + 1)
                if len(data) > MAX_WORKBOOK_BYTES:
                    raise CaseFileError(f"{p}: larger than {MAX_WORKBOOK_BYTES // 2**20} MiB: "
                                        "not a workbook trackcalc wrote")
                return load_workbook(io.BytesIO(data), data_only=data_only)
            except (InvalidFileException, zipfile.BadZipFile, KeyError, ValueError,
                    TypeError, OSError, ParseError, zlib.error, EOFError) as exc:
                # ParseError: a damaged sheet's XML; zlib.error: a damaged compressed member
                detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
                raise CaseFileError(f"{p}: not a readable Excel workbook (.xlsx): "
                                    f"{detail}") from None

    wb = load(False)
    if INPUTS_SHEET not in wb.sheetnames:
        raise CaseFileError(f"{p}: not a workbook written by trackcalc (it has no "
                            f"{INPUTS_SHEET} sheet); export one with  trackcalc run CASE -o "
                            "book.xlsx")
    ws = wb[INPUTS_SHEET]
    marker = None
    header = None
    for row in ws.iter_rows(min_row=1, max_row=min(ws.max_row, 30)):
        for c in row:
            if isinstance(c.value, str) and c.value.startswith(FORMAT_PREFIX):
                marker = c.value
            if c.value == KEY_HEADER and header is None:
                header = c.row
    if marker is None:
        raise CaseFileError(f"{p}: not a workbook written by trackcalc (its Inputs sheet has "
                            f"no {FORMAT_MARKER!r} marker)")
    if marker != FORMAT_MARKER:
        raise CaseFileError(f"{p}: workbook format {marker!r} is not {FORMAT_MARKER!r}; it was "
                            "written by another version of trackcalc")
    no_header = (f"{p}: the {INPUTS_SHEET} sheet has no header row with {KEY_HEADER!r} and "
                 f"{VALUE_HEADER!r}")
    if header is None:
        raise CaseFileError(no_header)
    heads = {c.value: c.column for c in ws[header] if isinstance(c.value, str)}
    if KEY_HEADER not in heads or VALUE_HEADER not in heads:
        raise CaseFileError(no_header)
    kcol, vcol = heads[KEY_HEADER], heads[VALUE_HEADER]
    kinds = {f"{q.table}.{q.key}": q.kind for q in PARAMETERS}
    raw: dict[str, dict] = {"soil": {}, "vehicle": {}, "track": {}, "run": {}}
    cells, seen = {}, set()
    cached = None
    node_slip = None
    for r in range(header + 1, ws.max_row + 1):
        key = ws.cell(row=r, column=kcol).value
        if not isinstance(key, str) or not re.fullmatch(r"(soil|vehicle|track|run)\.\w+",
                                                        key.strip()):
            continue
        key = key.strip()
        if key in seen:
            raise CaseFileError(f"{p}: key {key} appears twice on the Inputs sheet")
        seen.add(key)
        cell = ws.cell(row=r, column=vcol)
        cells[key] = cell.coordinate
        v = cell.value
        if isinstance(v, str) and v.startswith("="):
            if cached is None:
                cached = load(True)[INPUTS_SHEET]
            v = cached[cell.coordinate].value
            if v is None:
                raise CaseFileError(f"{p}: {key} (cell Inputs!{cell.coordinate}) is a formula "
                                    "with no computed value; save the workbook in a "
                                    "spreadsheet program first, or type the value")
        if isinstance(v, str):
            v = v.strip()
            if v == "":
                v = None
        if v is None:
            continue
        if isinstance(v, float) and kinds.get(key) == "int" and v.is_integer():
            v = int(v)
        table, name = key.split(".", 1)
        if table == "run":
            if name == "node_slip":
                try:
                    node_slip = check_node_slip(v)
                except CaseFileError:
                    raise CaseFileError(f"{p}: [run] node_slip = {v!r} must be a number in "
                                        f"[0, 1] (cell Inputs!{cell.coordinate})") from None
            elif name == "models":
                raw["run"]["models"] = v
            elif name in ("slip_start", "slip_stop", "slip_num"):
                if name == "slip_num" and isinstance(v, float) and v.is_integer():
                    v = int(v)
                raw["run"].setdefault("slip", {})[name[5:]] = v
            else:
                raw["run"][name] = v
            continue
        raw[table][name] = v
    _read_uncertainty(p, wb, raw)
    try:
        case = parse_case(raw, origin=str(p))
    except CaseFileError as exc:
        raise CaseFileError(_cell_message(str(exc), cells)) from None
    return WorkbookInputs(case=case, node_slip=node_slip)


def _read_uncertainty(p, book, raw) -> None:
    """The Uncertainty sheet's sds and correlations, into ``raw`` as a case file gives them.

    Each ``key | sd`` row makes the Inputs value ``{value, sd}``; each ``pair |
    correlation`` row goes into ``raw["correlation"]``; :func:`parse_case` checks
    them as it checks a case file's.
    """
    if UNCERTAINTY_SHEET not in book.sheetnames:
        return
    ws = book[UNCERTAINTY_SHEET]
    mode = None
    for r in range(1, ws.max_row + 1):
        a, b = ws.cell(row=r, column=1).value, ws.cell(row=r, column=2).value
        if (a, b) == SD_HEADERS[:2]:
            mode = "sd"
            continue
        if (a, b) == CORRELATION_HEADERS:
            mode = "correlation"
            continue
        if mode is None or not isinstance(a, str) or not a.strip() or b is None:
            continue
        where = f"{UNCERTAINTY_SHEET}!{ws.cell(row=r, column=2).coordinate}"
        if mode == "sd":
            table, _, key = a.strip().partition(".")
            if table not in ("soil", "vehicle", "track") or key not in raw[table]:
                raise CaseFileError(f"{p}: {a.strip()} (cell {where}) has an sd but no value "
                                    "on the Inputs sheet")
            raw[table][key] = {"value": raw[table][key], "sd": b}
        else:
            raw.setdefault("correlation", {})[a.strip()] = b


def read_case_from_workbook(path) -> Case:
    """Read the case on the Inputs sheet of a workbook trackcalc wrote.

    Parameters
    ----------
    path : str or Path
        the ``.xlsx`` workbook [-]

    Returns
    -------
    Case
        the checked case, run options (models, slip sweep) included; its
        ``origin`` is the workbook's path

    Raises
    ------
    CaseFileError
        as :func:`read_workbook`.
    """
    return read_workbook(path).case
