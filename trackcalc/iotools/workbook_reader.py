"""Reading a calculation workbook's (possibly edited) Inputs sheet back into a case.

:func:`read_case_from_workbook` reads the Inputs sheet of a workbook that
:func:`~trackcalc.reports.workbook.write_workbook` wrote (and a person may
have edited) back into a :class:`~trackcalc.models.case.Case`, with the same
checks and messages as a case file.  What the sheets look like, the writer and
this reader take from :mod:`.workbook_format`.
"""

from __future__ import annotations

import difflib
import io
import re
import warnings
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from xml.etree.ElementTree import ParseError

from ..core.errors import CaseFileError
from ..core.parameters import CASE_TABLES, PARAMETERS, key_hint, spec
from ..models.case import Case
from .casefile import parse_case
from .workbook_format import (
    CORRELATION_HEADERS,
    FORMAT_MARKER,
    FORMAT_PREFIX,
    INPUTS_SHEET,
    KEY_HEADER,
    RUN_ROWS,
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



#: The keys of each table on the Inputs sheet, as the sheet writes them (``run.slip_start``).
_SHEET_KEYS = {t: tuple(spec(t)) for t in CASE_TABLES}
_SHEET_KEYS["run"] = tuple(key.split(".", 1)[1] for key, *_ in RUN_ROWS)


def _cell_message(msg: str, cells: dict, uncertain: dict | None = None) -> str:
    """Append the cell of the first ``[table] key`` (or correlation pair) the message names.

    ``cells`` maps ``table.key`` to its Inputs value cell; ``uncertain`` maps
    ``table.key`` to the Uncertainty sheet's sd and unit cells, and each
    correlation pair to its cell, for the messages about an sd, an interval or
    a correlation.
    """
    uncertain = uncertain or {}
    m = re.search(r'\[correlation\] "([^"]*)"', msg)
    if m and uncertain.get(m.group(1)):
        return f"{msg} (cell {uncertain[m.group(1)][0]})"
    m = re.search(r"\[(soil|vehicle|track|run)\] (?:slip\.)?(\w+)", msg)
    if m:
        table, key = m.groups()
        if table == "run" and "slip." in msg[m.start():m.end()]:
            key = "slip_" + key
        after = msg[m.end():]
        if f"{table}.{key}" in uncertain and re.match(r" (sd|interval)\b| = \{", after):
            sd_cell, unit_cell = uncertain[f"{table}.{key}"]
            return f"{msg} (cell {sd_cell}, its unit in {unit_cell})"
        ref = cells.get(f"{table}.{key}")
        if ref:
            return f"{msg} (cell Inputs!{ref})"
    return msg


def _unknown_input(table: str, name: str) -> str | None:
    """The message of a ``table.name`` that is no key of the sheet; None for a row that is
    no key at all (a note whose table is nothing like a case table's name)."""
    spell = lambda t, k: f"{t}.{k}"  # noqa: E731 - how the sheet writes a key
    if table in _SHEET_KEYS:
        hint = key_hint(table, name, _SHEET_KEYS[table], spell=spell)
    else:
        near = [t for t in _SHEET_KEYS if t.lower() == table.lower()] or \
            difflib.get_close_matches(table.lower(), list(_SHEET_KEYS), n=1)
        homes = [t for t in _SHEET_KEYS if name in _SHEET_KEYS[t]]
        if near and name in _SHEET_KEYS[near[0]]:
            hint = f"did you mean {near[0]}.{name}?"
        elif homes:
            hint = f"did you mean {homes[0]}.{name}?"
        elif near:
            hint = ""
        else:
            return None
    listed = ", ".join(f"{table}.{k}" for k in _SHEET_KEYS.get(table, ()))
    text = f"unknown key {table}.{name}"
    if hint:
        return f"{text}; {hint}"
    return f"{text}; known keys: {listed}" if listed else (
        f"{text}: tables are {', '.join(_SHEET_KEYS)}")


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
                    TypeError, OSError, ParseError, zlib.error, EOFError, RuntimeError,
                    NotImplementedError) as exc:
                # ParseError: a damaged sheet's XML; zlib.error: a damaged compressed member;
                # RuntimeError, NotImplementedError: zipfile's answer to a member whose flag
                # bits (flipped) say encrypted or an unknown compression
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
        key_cell = ws.cell(row=r, column=kcol)
        key = key_cell.value
        m = re.fullmatch(r"(\w+)\.(\w+)", key.strip()) if isinstance(key, str) else None
        if m is None:
            continue
        key = key.strip()
        if m.group(2) not in _SHEET_KEYS.get(m.group(1), ()):
            msg = _unknown_input(*m.groups())
            if msg is None:
                continue
            raise CaseFileError(f"{p}: {msg} (cell {INPUTS_SHEET}!{key_cell.coordinate})")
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
    uncertain = _read_uncertainty(p, wb, raw)
    try:
        case = parse_case(raw, origin=str(p))
    except CaseFileError as exc:
        raise CaseFileError(_cell_message(str(exc), cells, uncertain)) from None
    return WorkbookInputs(case=case, node_slip=node_slip)


def _read_uncertainty(p, book, raw) -> dict:
    """The Uncertainty sheet's sds and correlations, into ``raw`` as a case file gives them.

    Each ``key | sd | unit`` row makes the Inputs value ``{value, sd}``, the sd
    read in the unit of its row (:func:`_sd_in_unit`); each ``pair |
    correlation`` row goes into ``raw["correlation"]``; :func:`parse_case` checks
    them as it checks a case file's.  Returns the cells of each row, for the
    messages: ``{"table.key": (sd cell, unit cell), pair: (cell, None)}``.
    """
    cells: dict = {}
    if UNCERTAINTY_SHEET not in book.sheetnames:
        return cells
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
            name = a.strip()
            table, _, key = name.partition(".")
            if table not in CASE_TABLES or key not in _SHEET_KEYS[table]:
                msg = _unknown_input(table, key) or f"unknown key {name}"
                raise CaseFileError(f"{p}: {msg} (cell {UNCERTAINTY_SHEET}!"
                                    f"{ws.cell(row=r, column=1).coordinate})")
            if key not in raw[table]:
                raise CaseFileError(f"{p}: {name} (cell {where}) has an sd but no value "
                                    "on the Inputs sheet")
            unit_cell = ws.cell(row=r, column=3)
            unit_where = f"{UNCERTAINTY_SHEET}!{unit_cell.coordinate}"
            sd = _sd_in_unit(b, unit_cell.value, spec(table)[key],
                             f"{p}: [{table}] {key} sd (cell {where}, its unit in {unit_where})")
            raw[table][key] = {"value": raw[table][key], "sd": sd}
            cells[name] = (where, unit_where)
        else:
            raw.setdefault("correlation", {})[a.strip()] = b
            cells[a.strip()] = (where, None)
    return cells


#: A number alone, as a cell holds it in text: digits, a point or a comma, an exponent.
_BARE_NUMBER = re.compile(r"\s*[-+]?(?:\d[\d.,]*|[.,]\d+)(?:[eE][-+]?\d+)?\s*")


def _sd_in_unit(sd, unit, p, label: str):
    """An sd cell's value in the unit its row shows, as a case file's sd gives it.

    A number typed in the unit of the row (``2`` beside ``mm``) is that many of
    the unit: ``"2 mm"``.  In the key's SI unit (the unit the workbook writes),
    or with no unit (``-``, empty), the number is passed on unchanged, so that a
    workbook's sd reads back to every digit.  A text that carries its own unit
    (``"2 mm"``) is taken as written.
    """
    if unit is None or (isinstance(unit, str) and unit.strip() in ("", "-", p.si_unit)):
        return sd
    if not isinstance(unit, str):
        raise CaseFileError(f"{label}: the unit {unit!r} is not a unit's name, such as "
                            f"{p.display_unit or p.si_unit}")
    if isinstance(sd, bool) or not isinstance(sd, (int, float, str)):
        return sd  # parse_case names what is wrong with it
    if isinstance(sd, str):
        if not _BARE_NUMBER.fullmatch(sd):
            return sd  # it carries its own unit
        sd = sd.strip()
    else:
        sd = repr(sd)
    return f"{sd} {unit.strip()}"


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
