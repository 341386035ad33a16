"""Measured traction records (slip, drawbar pull, tractive effort) from CSV or xlsx files.

:func:`read_traction_records` reads field or test-rig records of a tracked
vehicle: slip against drawbar pull and/or tractive effort (gross thrust),
one row a point, several runs in one file.  Field data are messy, so a row
the models cannot use (an empty, NaN or non-numeric slip or force; a slip
outside [0, 1]) is *excluded and reported*, never dropped silently: see
:attr:`TractionRecords.excluded` and :meth:`TractionRecords.report`.  A file
that is malformed as a whole (no slip or force column, an unknown unit, a
header only) raises :class:`~trackcalc.iotools.records.RecordFileError`
naming the file, the line and the column.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core.errors import InputError, PlausibilityWarning
from ..core.units import parse_number
from .records import RecordColumns, RecordFileError, read_csv

__all__ = ["TractionRecords", "read_traction_records", "FORCE_QUANTITIES",
           "SLIP_PCT_AS_FRACTION"]

#: Measured force quantities a file may hold (vehicle totals, or per track).
FORCE_QUANTITIES = ("drawbar_pull", "tractive_effort")

_FORCE = {"N": 1.0, "kN": 1e3}
_SLIP = {"": 1.0, "pct": 1e-2}  # ``slip`` (fraction) or ``slip_pct`` (%)
_OPTIONAL = {  # quantity -> units -> SI factor
    "speed": {"m_s": 1.0, "km_h": 1 / 3.6},
    "sinkage": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "weight": {"N": 1.0, "kN": 1e3},
}
_SHOWN_LINES = 5  # line numbers shown per kind in the report

#: A ``slip_pct`` column whose every slip is at most this many percent most likely holds
#: fractions (Excel's percent format shows 5 % and stores 0.05): warned of [%].
SLIP_PCT_AS_FRACTION = 1.0


#: The kind of a value too large for a float once converted to SI (``1e306`` kN).
_OVERFLOW = "beyond the range of a float once in SI"


def _first_lines(lines, shown=_SHOWN_LINES):
    text = ", ".join(str(n) for n in lines[:shown])
    return text + (", ..." if len(lines) > shown else "")


@dataclass(frozen=True, eq=False)
class TractionRecords:
    """Traction records of a file, SI units, one array element a kept point.

    Attributes
    ----------
    path : str
        the file [-]
    comments : tuple of str
        the file's comment lines (source, units) [-]
    test : ndarray of str
        the run (test) name of each point; the file's stem where the file
        has no ``test`` column [-]
    slip : ndarray
        slip i, a fraction in [0, 1] [-]
    forces : dict of str to ndarray
        the measured forces by quantity name (``"drawbar_pull"``,
        ``"tractive_effort"``), as in the file: vehicle totals or per track;
        NaN where a kept row lacks that force (it has another) [N]
    per_track : dict of str to bool
        for each quantity of ``forces``: the values are per track [-]
    line : ndarray of int
        the line of the file (Excel row of an xlsx sheet) of each kept point [-]
    speed, sinkage, weight : ndarray or None
        the optional columns (NaN where a cell was unusable): speed [m/s],
        sinkage [m], vehicle weight [N]
    excluded : dict of str to list of int
        kind of problem -> lines of the rows left out for it [-]
    flagged : dict of str to list of int
        kind of oddity -> lines of rows kept with it (duplicated rows, an
        unusable optional cell) [-]
    n_rows : int
        data rows read from the file, kept or not [-]
    """

    path: str
    comments: tuple
    test: np.ndarray
    slip: np.ndarray
    forces: dict
    per_track: dict
    line: np.ndarray
    speed: np.ndarray | None = None
    sinkage: np.ndarray | None = None
    weight: np.ndarray | None = None
    excluded: dict = field(default_factory=dict)
    flagged: dict = field(default_factory=dict)
    n_rows: int = 0

    @property
    def drawbar_pull(self) -> np.ndarray | None:
        """Measured drawbar pull, or None if the file has none [N]."""
        return self.forces.get("drawbar_pull")

    @property
    def tractive_effort(self) -> np.ndarray | None:
        """Measured tractive effort (gross thrust), or None if the file has none [N]."""
        return self.forces.get("tractive_effort")

    @property
    def tests(self) -> list[str]:
        """Run (test) names in the order they first appear."""
        return list(dict.fromkeys(self.test.tolist()))

    def __len__(self) -> int:
        return int(self.slip.size)

    def select(self, tests) -> TractionRecords:
        """The records of some runs only (a name or a list of names).

        The ``excluded`` and ``flagged`` reports stay those of the whole file.
        """
        tests = [tests] if isinstance(tests, str) else list(tests)
        unknown = [t for t in tests if t not in self.tests]
        if unknown:
            raise InputError(f"{self.path}: no test {unknown[0]!r}; tests: "
                             f"{', '.join(self.tests)}")
        sel = np.isin(self.test, tests)

        def pick(a):
            return None if a is None else a[sel]

        return replace(self, test=self.test[sel], slip=self.slip[sel],
                       forces={q: f[sel] for q, f in self.forces.items()},
                       line=self.line[sel], speed=pick(self.speed),
                       sinkage=pick(self.sinkage), weight=pick(self.weight))

    def vehicle_totals(self, n_tracks: int) -> TractionRecords:
        """The records with per-track forces multiplied by ``n_tracks`` [-].

        Forces that are vehicle totals already are left as they are.

        Examples
        --------
        >>> import numpy as np
        >>> rec = TractionRecords("f.csv", (), np.array(["a"]), np.array([0.1]),
        ...                       {"drawbar_pull": np.array([5e3])}, {"drawbar_pull": True},
        ...                       np.array([2]))
        >>> tot = rec.vehicle_totals(2)
        >>> tot.drawbar_pull.tolist(), tot.per_track
        ([10000.0], {'drawbar_pull': False})
        """
        if (isinstance(n_tracks, bool) or not isinstance(n_tracks, (int, float, np.integer))
                or int(n_tracks) != n_tracks or n_tracks < 1):
            raise InputError(f"n_tracks = {n_tracks!r} must be a whole number >= 1")
        forces = {q: f * n_tracks if self.per_track[q] else f for q, f in self.forces.items()}
        return replace(self, forces=forces, per_track={q: False for q in self.forces})

    def report(self) -> str:
        """What was read, kept, excluded and flagged, one line a kind.

        Lines such as ``excluded 12 rows with negative slip (lines 14, 15,
        90, ...)``; the first line gives the totals.  After :meth:`select`,
        "kept" counts the selected runs' points; the rest is the whole file's.
        """
        n_excluded = sum(len(lines) for lines in self.excluded.values())
        out = [f"{self.path}: {self.n_rows} data rows, {len(self)} kept, {n_excluded} excluded"]
        for kind, lines in self.excluded.items():
            out.append(f"excluded {len(lines)} row{'s' if len(lines) != 1 else ''} with "
                       f"{kind} (line{'s' if len(lines) != 1 else ''} {_first_lines(lines)})")
        for kind, lines in self.flagged.items():
            out.append(f"kept {len(lines)} row{'s' if len(lines) != 1 else ''} with {kind} "
                       f"(line{'s' if len(lines) != 1 else ''} {_first_lines(lines)})")
        return "\n".join(out)

    def to_frame(self):
        """The records as a pandas DataFrame, SI units in the column names."""
        import pandas as pd  # optional here: only for a table

        data = {"test": self.test, "slip": self.slip}
        for q, f in self.forces.items():
            data[f"{q}{'_per_track' if self.per_track[q] else ''}_N"] = f
        for name, values in (("speed_m_s", self.speed), ("sinkage_m", self.sinkage),
                             ("weight_N", self.weight)):
            if values is not None:
                data[name] = values
        data["line"] = self.line
        return pd.DataFrame(data)


# ---------------------------------------------------------------------------
# reading


_FORCE_NAME = re.compile(r"(drawbar_pull|tractive_effort)(_per_track)?(?:_(.*))?\Z")


def _columns(p, header):
    """Slip, force and optional columns of a header: (index, name, factor) each."""
    cols = RecordColumns(p, header)  # checks that no column appears twice
    line, names = header
    slip, forces, optional = [], {}, {}
    for i, name in enumerate(names):
        if name == "slip" or name.startswith("slip_"):
            unit = name[5:]
            if unit not in _SLIP or name == "slip_":
                raise RecordFileError(p, line, name, f"unknown unit {unit!r}; use slip "
                                      "(a fraction) or slip_pct (percent)")
            slip.append((i, name, _SLIP[unit]))
            continue
        m = _FORCE_NAME.match(name)
        if m:
            quantity, per, unit = m.group(1), bool(m.group(2)), m.group(3)
            if unit not in _FORCE:
                raise RecordFileError(p, line, name,
                                      f"unknown unit {unit!r}; use "
                                      f"{quantity}{'_per_track' if per else ''}_<N|kN>")
            if quantity in forces:
                raise RecordFileError(p, line, name, f"{quantity} is given twice "
                                      f"({forces[quantity][0][1]}, {name})")
            forces[quantity] = ((i, name, _FORCE[unit]), per)
            continue
        for quantity, units in _OPTIONAL.items():
            if name.startswith(quantity + "_"):
                unit = name[len(quantity) + 1:]
                if unit not in units:
                    raise RecordFileError(p, line, name, f"unknown unit {unit!r}; use "
                                          f"{quantity}_<{'|'.join(units)}>")
                if quantity in optional:
                    raise RecordFileError(p, line, name, f"{quantity} is given twice "
                                          f"({optional[quantity][1]}, {name})")
                optional[quantity] = (i, name, units[unit])
    if not slip:
        raise RecordFileError(p, line, "slip", "missing column: slip (a fraction) or "
                              f"slip_pct (percent); the header has: {', '.join(names)}")
    if len(slip) > 1:
        raise RecordFileError(p, line, slip[1][1], f"slip is given twice ({slip[0][1]}, "
                              f"{slip[1][1]})")
    if not forces:
        raise RecordFileError(p, line, "drawbar_pull_<N|kN>",
                              "missing column: no measured force (drawbar_pull_<N|kN>, "
                              "tractive_effort_<N|kN>, or either with _per_track before the "
                              f"unit); the header has: {', '.join(names)}")
    return slip[0], forces, optional, cols.index("test")


def _value(cell, decimal_comma):
    """A cell as a float; None if empty or not finite; a str if it is not a number."""
    if cell is None:
        return None
    if isinstance(cell, (int, float)) and not isinstance(cell, bool):
        value = float(cell)
    else:
        text = str(cell).strip()
        if text == "":
            return None
        try:
            value = parse_number(text, decimal_comma)
        except ValueError:
            return text
    return value if math.isfinite(value) else None


def _read_csv(p):
    """Comments, header, data rows and badly cut rows of a CSV file.

    :func:`trackcalc.iotools.records.read_csv`, except that a row with more
    or fewer cells than the header (a logger's line cut short) is returned
    apart, to be reported, rather than raised: a data point problem, not a
    bad file.
    """
    cut: list[int] = []
    return (*read_csv(p, cut_rows=cut), cut)


def _read_xlsx(p):
    """Comments, header and data rows of the first sheet of an xlsx file, as :func:`read_csv`."""
    import openpyxl  # optional: only for xlsx files

    try:
        wb = openpyxl.load_workbook(p, read_only=True, data_only=True)
    except OSError as exc:
        raise RecordFileError(p, None, None, f"cannot read the file ({exc.strerror})") from None
    except Exception as exc:  # openpyxl raises zipfile and KeyError alike on a bad file
        raise RecordFileError(p, None, None, f"not a readable xlsx workbook ({exc})") from None
    try:
        comments, header, rows = [], None, []
        for number, values in enumerate(wb.worksheets[0].iter_rows(values_only=True),
                                        start=1):
            if all(v is None or (isinstance(v, str) and not v.strip()) for v in values):
                continue
            first = values[0]
            if isinstance(first, str) and first.lstrip().startswith("#"):
                comments.append(" ".join(str(v) for v in values if v is not None)
                                .strip().lstrip("#").strip())
                continue
            if header is None:
                names = ["" if v is None else str(v).strip() for v in values]
                while names and names[-1] == "":
                    names.pop()
                header = (number, names)
                continue
            cells = list(values[:len(header[1])])
            cells += [None] * (len(header[1]) - len(cells))
            rows.append((number, cells))
    finally:
        wb.close()
    if header is None:
        raise RecordFileError(p, None, None, "no header row with the column names on the "
                              "first sheet")
    if not rows:
        raise RecordFileError(p, header[0], None, "no data rows below the header")
    return p, tuple(comments), header, rows, False, []


def read_traction_records(path, duplicates="keep") -> TractionRecords:
    """Read measured traction records (slip, drawbar pull, tractive effort).

    Parameters
    ----------
    path : str or Path
        a CSV file, or an ``.xlsx`` workbook (its first sheet) [-]
    duplicates : {"keep", "drop"}, optional
        a row whose cells repeat an earlier row's exactly: kept and flagged
        (``"keep"``), or excluded (``"drop"``); reported either way [-]

    Returns
    -------
    TractionRecords

    Raises
    ------
    RecordFileError
        naming the file (and the line and column where there is one): no
        slip column, no force column, an unknown unit, a quantity given
        twice, a header only, no usable row at all.

    Warns
    -----
    PlausibilityWarning
        for a ``slip_pct`` column whose every slip is
        :data:`SLIP_PCT_AS_FRACTION` % or less: most likely fractions (a
        spreadsheet's percent format stores 5 % as 0.05), which would make
        a calibrated K a hundred times too small with a fine R².

    Notes
    -----
    Lines starting with ``#`` are comments (say where the data come from);
    the first other line names the columns, each name ending with its unit;
    one row a point.  On an xlsx sheet (the first sheet; values, not
    formulas), a row whose first cell starts with ``#`` is a comment, and
    line numbers are Excel row numbers.

    ====================================== ====================================
    column                                 meaning
    ====================================== ====================================
    ``slip`` or ``slip_pct``               slip, a fraction or in percent
    ``drawbar_pull_<N|kN>``                drawbar pull, vehicle total
    ``tractive_effort_<N|kN>``             tractive effort (gross thrust), total
    ``drawbar_pull_per_track_<N|kN>``      drawbar pull of one track
    ``tractive_effort_per_track_<N|kN>``   tractive effort of one track
    ``test`` (optional)                    the run's name; several runs a file
    ``speed_<m_s|km_h>`` (optional)        travel speed
    ``sinkage_<m|cm|mm>`` (optional)       sinkage
    ``weight_<N|kN>`` (optional)           vehicle weight
    ====================================== ====================================

    At least one force column is needed.  Other columns are ignored.  A row
    is excluded, and reported by kind with its line, for an empty, NaN,
    infinite or non-numeric slip, a slip below 0 (braking, a sensor offset)
    or above 1, or no usable force at all; a value too large for a float
    once converted to SI (``1e306`` kN) is unusable too, and counted under
    its own kind.  A row that lacks one force but
    has another is kept for the other: the lacking value is NaN, and the row
    is flagged (``kept 1 row with missing drawbar_pull``); an unusable
    optional cell becomes NaN and is flagged too.  Per-track forces are kept
    per track (``per_track``); :meth:`TractionRecords.vehicle_totals`
    converts them.

    Examples
    --------
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> rec = read_traction_records(sample_records("traction"))
    >>> rec.tests, rec.per_track
    (['run1', 'run2', 'run3'], {'drawbar_pull': False, 'tractive_effort': False})
    >>> print(rec.report().replace(rec.path, "FILE"))
    FILE: 122 data rows, 121 kept, 1 excluded
    excluded 1 row with negative slip (line 54)
    kept 1 row with missing drawbar_pull (line 23)
    kept 1 row with duplicated cells (line 34)
    """
    if duplicates not in ("keep", "drop"):
        raise InputError(f"duplicates = {duplicates!r} is not 'keep' or 'drop'")
    p = Path(path)
    if p.suffix.lower() in (".xlsx", ".xlsm"):
        p, comments, header, rows, decimal_comma, cut = _read_xlsx(p)
    else:
        p, comments, header, rows, decimal_comma, cut = _read_csv(p)
    slip_col, force_cols, opt_cols, test_i = _columns(p, header)
    excluded, flagged = {}, {}
    if cut:
        excluded["a wrong number of cells"] = cut
    out_test, out_slip, out_line = [], [], []
    out_force = {q: [] for q in force_cols}
    out_opt = {q: [] for q in opt_cols}
    seen = set()
    default_test = p.stem

    for line, cells in rows:
        reason = None
        si, _, sf = slip_col
        s = _value(cells[si], decimal_comma)
        if s is None:
            reason = "missing slip"
        elif isinstance(s, str):
            reason = "non-numeric slip"
        else:
            s *= sf
            if s < 0:
                reason = "negative slip"
            elif s > 1:
                reason = "slip above 1"
        forces, lacking = {}, []
        if reason is None:
            for q, ((fi, _, ff), _per) in force_cols.items():
                f = _value(cells[fi], decimal_comma)
                if f is None or isinstance(f, str):
                    lacking.append(f"{'missing' if f is None else 'non-numeric'} {q}")
                    f = math.nan
                elif not math.isfinite(f * ff):  # 1e306 kN: finite as read, not in N
                    lacking.append(f"{q} {_OVERFLOW}")
                    f = math.nan
                else:
                    f *= ff
                forces[q] = f
            if len(lacking) == len(force_cols):  # no force at all: nothing to compare
                reason = " and ".join(lacking)
        if reason is not None:
            excluded.setdefault(reason, []).append(line)
            continue
        key = tuple(cells)
        if key in seen:
            if duplicates == "drop":
                excluded.setdefault("duplicated cells", []).append(line)
                continue
            flagged.setdefault("duplicated cells", []).append(line)
        else:
            seen.add(key)
        if test_i is not None:
            name = "" if cells[test_i] is None else str(cells[test_i]).strip()
            if name == "":
                flagged.setdefault("an empty test name", []).append(line)
        else:
            name = default_test
        for kind in lacking:  # another force of the row is kept
            flagged.setdefault(kind, []).append(line)
        for q, (oi, _, of) in opt_cols.items():
            v = _value(cells[oi], decimal_comma)
            if v is None or isinstance(v, str):
                if v is not None:
                    flagged.setdefault(f"non-numeric {q}", []).append(line)
                elif cells[oi] not in (None, ""):
                    flagged.setdefault(f"NaN {q}", []).append(line)
                v = math.nan
            elif not math.isfinite(v * of):
                flagged.setdefault(f"{q} {_OVERFLOW}", []).append(line)
                v = math.nan
            else:
                v *= of
            out_opt[q].append(v)
        out_test.append(name)
        out_slip.append(s)
        out_line.append(line)
        for q, f in forces.items():
            out_force[q].append(f)

    n_rows = len(rows) + len(cut)
    if slip_col[1] == "slip_pct" and out_slip \
            and max(out_slip) <= SLIP_PCT_AS_FRACTION / 100:
        shown = f"{100 * min(out_slip):.4g} % to {100 * max(out_slip):.4g} %"
        warnings.warn(PlausibilityWarning(
            f"{p}, column slip_pct: every slip is {SLIP_PCT_AS_FRACTION:g} % or less "
            f"({shown}): fractions in a percent column (a spreadsheet's percent format "
            "shows 5 % and stores 0.05)? Name the column slip for fractions"), stacklevel=2)
    if not out_slip:
        summary = "; ".join(f"{len(v)} with {k}" for k, v in excluded.items())
        lines = sorted([n for n, _ in rows] + cut)
        raise RecordFileError(p, f"{lines[0]}-{lines[-1]}" if len(lines) > 1 else lines[0],
                              None, f"no usable row ({summary})")
    return TractionRecords(
        str(p), comments, np.array(out_test, dtype=str), np.array(out_slip),
        {q: np.array(v) for q, v in out_force.items()},
        {q: per for q, (_, per) in force_cols.items()},
        np.array(out_line, dtype=int),
        speed=np.array(out_opt["speed"]) if "speed" in out_opt else None,
        sinkage=np.array(out_opt["sinkage"]) if "sinkage" in out_opt else None,
        weight=np.array(out_opt["weight"]) if "weight" in out_opt else None,
        excluded=excluded, flagged=flagged, n_rows=n_rows)

