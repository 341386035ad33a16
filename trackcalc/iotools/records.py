"""Bevameter records from CSV files: pressure-sinkage and shear tests.

Bevameter records are CSV files in the formats :func:`read_sinkage_csv` and
:func:`read_shear_csv` describe; the shipped samples (``data/``) are
synthetic records made by ``data/make_sample_records.py``.  A bad file
raises :class:`RecordFileError` naming the file, the line and the column.
``SinkageRecords.fit`` and ``ShearRecords.fit`` call :mod:`trackcalc.fitting`.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.errors import CaseFileError, InputError
from ..core.parameters import parameter
from ..core.units import parse_number
from ..fitting import fit_shear, fit_sinkage

__all__ = ["RecordFileError", "SinkageRecords", "ShearRecords", "read_sinkage_csv",
           "read_shear_csv", "read_csv", "unit_hint", "LARGEST_LENGTH", "LARGEST_PRESSURE"]

_LENGTH = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
_PRESSURE = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6}

#: The largest length and pressure a bevameter record holds [m], [Pa]: beyond them a
#: cell is no measurement (no plate is a kilometre wide or sinks or slides that far, a
#: pressure above 1 GPa crushes rock), and the fits' sums of squares of such numbers
#: would overflow; a cell beyond is refused, naming its line and column.
LARGEST_LENGTH, LARGEST_PRESSURE = 1e3, 1e9

#: The record column whose unit a fitted [soil] key is proportional to, and that
#: column's units: pressures in kPa in a ``pressure_Pa`` column make k_c and k_phi
#: a thousand times too small, displacements in mm in ``displacement_m`` a K of metres.
_SCALES_WITH = {"k_c": ("pressure", _PRESSURE), "k_phi": ("pressure", _PRESSURE),
                "c_a": ("shear_stress", _PRESSURE), "c": ("shear_stress", _PRESSURE),
                "K": ("displacement", _LENGTH)}


class RecordFileError(CaseFileError):
    """A data file that cannot be read; says which file, line and column.

    Attributes: ``path``, ``line`` (a number, a range such as ``"5-64"``, or
    None) and ``column`` (a column name or None).
    """

    def __init__(self, path, line, column, message):
        self.path, self.line, self.column = str(path), line, column
        where = [str(path)]
        if line is not None:
            where.append(f"line{'s' if isinstance(line, str) else ''} {line}")
        if column is not None:
            where.append(f"column {column}")
        super().__init__(f"{', '.join(where)}: {message}")


# ---------------------------------------------------------------------------
# CSV reading with line numbers


def read_csv(path, cut_rows: list | None = None):
    """Comments, header (line, names) and data rows (line, cells) of a CSV file.

    Lines starting with ``#`` are comments, blank lines are skipped; a field
    may be quoted but not span lines, and a quote must be closed.  A UTF-8
    byte-order mark (Excel's "CSV UTF-8") is skipped, and lines may end in
    LF, CRLF or a lone CR (an old Mac's files): only these end a line.  The
    separator is a comma, or a semicolon where the header has semicolons and
    no commas (the CSV of a European spreadsheet, whose numbers then carry
    decimal commas).

    Parameters
    ----------
    path : str or Path
        the CSV file [-]
    cut_rows : list, optional
        where given, a data row with more or fewer cells than the header, or
        an unreadable one (a logger's line cut short), is not an error: its
        line number is appended here, to be reported by the caller [-]

    Returns
    -------
    tuple
        ``(path, comments, (header line, names), [(line, cells), ...],
        decimal_comma)``
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise RecordFileError(p, None, None, f"cannot read the file ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise RecordFileError(p, None, None, "the file is not UTF-8 text") from None
    comments, header, rows = [], None, []
    delimiter = ","
    # CRLF (Windows), CR (old Mac) and LF end a line, nothing else: str.splitlines would
    # also break at a form feed or U+2028 inside a cell
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped[1:].strip())
            continue
        if header is None and ";" in line and "," not in line:
            delimiter = ";"  # a European spreadsheet's CSV: decimal commas in the numbers
        try:
            cells = [c.strip() for c in next(csv.reader([line], delimiter=delimiter,
                                                        strict=True))]
        except csv.Error as exc:
            if header is not None and cut_rows is not None:
                cut_rows.append(number)
                continue
            what = "header" if header is None else "line"
            raise RecordFileError(p, number, None, f"unreadable CSV {what} ({exc}): a quote "
                                  "that is not closed?") from None
        if header is None:
            header = (number, cells)
        elif len(cells) != len(header[1]):
            if cut_rows is None:
                raise RecordFileError(p, number, None, f"{len(cells)} cells, but the header "
                                      f"(line {header[0]}) names {len(header[1])} columns")
            cut_rows.append(number)
        else:
            rows.append((number, cells))
    if header is None:
        raise RecordFileError(p, None, None, "no header line with the column names")
    if not rows and not cut_rows:
        raise RecordFileError(p, header[0], None, "no data rows below the header")
    return p, tuple(comments), header, rows, delimiter == ";"


class RecordColumns:
    """Find a file's columns by quantity and convert their cells to SI."""

    def __init__(self, path, header, decimal_comma=False):
        self.path = path
        self.decimal_comma = decimal_comma
        self.line, self.names = header
        seen = set()
        for name in self.names:
            if name in seen:
                raise RecordFileError(path, self.line, name, "the column appears twice")
            seen.add(name)

    def find(self, quantity, units, required=True):
        """Index, name and SI factor of the column ``quantity_<unit>`` (or None)."""
        hits = [(i, n) for i, n in enumerate(self.names) if n.startswith(quantity + "_")]
        spelled = f"{quantity}_<{'|'.join(units)}>"
        if not hits:
            if required:
                raise RecordFileError(self.path, self.line, spelled,
                                      f"missing column; the header has: {', '.join(self.names)}")
            return None
        if len(hits) > 1:
            raise RecordFileError(self.path, self.line, hits[1][1],
                                  f"{quantity} is given twice ({hits[0][1]}, {hits[1][1]})")
        i, name = hits[0]
        unit = name[len(quantity) + 1:]
        if unit not in units:
            raise RecordFileError(self.path, self.line, name,
                                  f"unknown unit {unit!r}; use one of {', '.join(units)} "
                                  f"(column {spelled})")
        return i, name, units[unit]

    def index(self, name):
        return self.names.index(name) if name in self.names else None

    def number(self, line, cells, column, what, lo=None, lo_open=False, largest=None):
        """The cell of ``column`` (index, name, factor) on a row, in SI, checked.

        ``lo`` (open with ``lo_open``) bounds the value as written; ``largest``, where
        given, its magnitude in SI.
        """
        i, name, factor = column
        text = cells[i]
        if text == "":
            raise RecordFileError(self.path, line, name, f"empty cell: {what} is needed")
        try:
            value = parse_number(text, self.decimal_comma)
        except ValueError:
            hint = ""
            if "," in text and not self.decimal_comma:
                hint = "; a decimal comma? this file separates cells with commas"
            raise RecordFileError(self.path, line, name,
                                  f"{text!r} is not a number ({what}){hint}") from None
        if not np.isfinite(value):
            raise RecordFileError(self.path, line, name, f"{text!r} is not a finite number")
        if lo is not None and (value <= lo if lo_open else value < lo):
            bound = f"> {lo:g}" if lo_open else f">= {lo:g}"
            raise RecordFileError(self.path, line, name, f"{what} must be {bound}, not {text}")
        if largest is not None and not abs(value * factor) <= largest:
            unit = "m" if largest == LARGEST_LENGTH else "Pa"
            raise RecordFileError(self.path, line, name,
                                  f"{what} {text} is beyond any bevameter record (more than "
                                  f"{largest:g} {unit}): not a measurement")
        return value * factor


def unit_hint(path, columns):
    """The ``hint`` of a fit of records (:func:`trackcalc.fitting.fit_sinkage`, ``fit_shear``).

    ``hint(key, value)`` names the unit of the record column that would put
    an implausible fitted value among real soils: ``sample.csv: column
    pressure_Pa in kPa? (pressure_kPa would give k_phi = 1515 kN/m^(n+2))``.

    Parameters
    ----------
    path : str
        the record file [-]
    columns : dict
        quantity -> the name of its column in the file, e.g.
        ``{"pressure": "pressure_Pa"}`` [-]

    Examples
    --------
    >>> hint = unit_hint("s.csv", {"displacement": "displacement_m"})
    >>> hint("K", 25.0)
    's.csv: column displacement_m in mm? (displacement_mm would give K = 25 mm)'
    """

    def hint(key, value):
        if key not in _SCALES_WITH or _SCALES_WITH[key][0] not in columns:
            return None
        quantity, units = _SCALES_WITH[key]
        column = columns[quantity]
        unit = column[len(quantity) + 1:]
        p = parameter("soil", key)
        lo, hi = p.typical
        for other, factor in units.items():
            v = value * factor / units[unit]
            if other != unit and lo <= v <= hi:
                return (f"{path}: column {column} in {other}? ({quantity}_{other} would give "
                        f"{key} = {p.to_display(v):.6g} {p.display_unit})")
        return f"{path}: check the unit of column {column}"

    return hint


def _line_range(lines):
    return f"{lines[0]}-{lines[-1]}" if len(lines) > 1 else lines[0]


# ---------------------------------------------------------------------------
# pressure-sinkage records


@dataclass(frozen=True, eq=False)
class SinkageRecords:
    """Plate sinkage records of a CSV file, SI units, one element a point.

    Attributes
    ----------
    path : str
        the file [-]
    plate, shape : ndarray of str
        plate label and shape (``"rectangle"`` or ``"circle"``) of each point [-]
    width : ndarray
        Bekker's b of each point's plate: the smaller side of a rectangle,
        the radius of a circle [m]
    sinkage : ndarray
        sinkage z > 0 [m]
    pressure : ndarray
        plate pressure p > 0 [Pa]
    line : ndarray of int
        line of the file each point comes from [-]
    comments : tuple of str
        the file's comment lines (source, units) [-]
    size_columns : tuple of str
        the columns that gave the plate sizes [-]
    columns : dict
        quantity -> its column in the file (``{"sinkage": "sinkage_mm",
        "pressure": "pressure_kPa"}``), for the warnings of a fit [-]
    """

    path: str
    plate: np.ndarray
    shape: np.ndarray
    width: np.ndarray
    sinkage: np.ndarray
    pressure: np.ndarray
    line: np.ndarray
    comments: tuple = ()
    size_columns: tuple = ()
    columns: dict = field(default_factory=dict)

    @property
    def plates(self) -> list[str]:
        """Plate labels in the order they first appear."""
        return list(dict.fromkeys(self.plate.tolist()))

    def select(self, plates) -> SinkageRecords:
        """The records of some plates only (e.g. two, for the two-plate check)."""
        plates = [plates] if isinstance(plates, str) else list(plates)
        unknown = [p for p in plates if p not in self.plates]
        if unknown:
            raise InputError(f"{self.path}: no plate {unknown[0]!r}; plates: "
                             f"{', '.join(self.plates)}")
        sel = np.isin(self.plate, plates)
        return SinkageRecords(self.path, self.plate[sel], self.shape[sel], self.width[sel],
                              self.sinkage[sel], self.pressure[sel], self.line[sel],
                              self.comments, self.size_columns, dict(self.columns))

    def fit(self, joint=True, confidence=0.95):
        """Fit the records: :func:`trackcalc.fitting.fit_sinkage`.

        A fitted value far outside real soils is warned of with the unit of
        the column that would make it real (:func:`unit_hint`).

        Raises
        ------
        RecordFileError
            with ``joint``, if the records have fewer than two plate sizes.
        """
        if joint:
            _require_plate_sizes(self, 2)
        return fit_sinkage(self.plate, self.sinkage, self.pressure, self.width, joint=joint,
                           confidence=confidence, hint=unit_hint(self.path, self.columns))

    def to_frame(self):
        """The records as a pandas DataFrame (SI units)."""
        import pandas as pd  # optional here: only for a table

        return pd.DataFrame({"plate": self.plate, "shape": self.shape, "width_m": self.width,
                             "sinkage_m": self.sinkage, "pressure_Pa": self.pressure,
                             "line": self.line})


def _require_plate_sizes(records, minimum):
    sizes = np.unique(records.width)
    if sizes.size < minimum:
        shown = ", ".join(f"{1e3 * s:.6g} mm" for s in sizes)
        raise RecordFileError(
            records.path, _line_range(records.line.tolist()), " / ".join(records.size_columns),
            f"{sizes.size} plate size{'s' if sizes.size != 1 else ''} (b = {shown}): k_c and "
            f"k_phi need plates of {minimum} or more sizes")


def read_sinkage_csv(path, min_plate_sizes=1) -> SinkageRecords:
    """Read plate pressure–sinkage records from a CSV file.

    Parameters
    ----------
    path : str or Path
        the CSV file [-]
    min_plate_sizes : int, optional
        fewest different plate sizes the file must hold: 2 where k_c and
        k_phi are to be fitted [-]

    Returns
    -------
    SinkageRecords

    Raises
    ------
    RecordFileError
        naming the file, the line and the column: a missing column, an
        unknown unit, an empty or non-numeric cell, a sinkage, plate size or
        pressure that is not positive, or beyond any record
        (:data:`LARGEST_LENGTH`, :data:`LARGEST_PRESSURE`), a plate label
        whose size changes, fewer plate sizes than ``min_plate_sizes``.

    Notes
    -----
    The format (``data/README.md``): lines starting with ``#`` are comments
    (say where the data come from); the first other line names the columns;
    one row a point.  A column's name ends with its unit:

    ============================ ======================================
    column                       meaning
    ============================ ======================================
    ``plate`` (optional)         label of the plate; default from shape and size
    ``shape`` (optional)         ``rectangle`` (default) or ``circle``
    ``width_<m|cm|mm>``          rectangle: one side
    ``length_<m|cm|mm>``         rectangle: the other side (optional)
    ``radius_<m|cm|mm>``         circle: its radius
    ``sinkage_<m|cm|mm>``        sinkage z > 0
    ``pressure_<Pa|kPa|MPa>``    plate pressure p > 0
    ============================ ======================================

    Bekker's b (eq. 2.1) is the smaller side of a rectangle and the radius of
    a circle.  Other columns are ignored.

    Examples
    --------
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> rec = read_sinkage_csv(sample_records("sinkage"), min_plate_sizes=2)
    >>> rec.plates, sorted(set(rec.width.tolist()))
    (['A', 'B', 'C'], [0.05, 0.1, 0.15])
    """
    p, comments, header, rows, decimal_comma = read_csv(path)
    cols = RecordColumns(p, header, decimal_comma)
    z_col = cols.find("sinkage", _LENGTH)
    p_col = cols.find("pressure", _PRESSURE)
    w_col = cols.find("width", _LENGTH, required=False)
    l_col = cols.find("length", _LENGTH, required=False)
    r_col = cols.find("radius", _LENGTH, required=False)
    shape_i, plate_i = cols.index("shape"), cols.index("plate")
    out = {k: [] for k in ("plate", "shape", "width", "sinkage", "pressure", "line")}
    sizes_by_plate = {}
    used = set()
    for line, cells in rows:
        shape = cells[shape_i].lower() if shape_i is not None else "rectangle"
        if shape not in ("rectangle", "circle"):
            raise RecordFileError(p, line, "shape", f"{cells[shape_i]!r} is not 'rectangle' or "
                                  "'circle'")
        if shape == "circle":
            if r_col is None:
                raise RecordFileError(p, header[0], "radius_<m|cm|mm>",
                                      f"missing column: line {line} is a circular plate")
            b = cols.number(line, cells, r_col, "the plate radius", 0, lo_open=True,
                            largest=LARGEST_LENGTH)
            used.add(r_col[1])
            size_text = f"r = {1e3 * b:.6g} mm"
        else:
            if w_col is None:
                raise RecordFileError(p, header[0], "width_<m|cm|mm>",
                                      f"missing column: line {line} is a rectangular plate")
            b = cols.number(line, cells, w_col, "the plate width", 0, lo_open=True,
                            largest=LARGEST_LENGTH)
            used.add(w_col[1])
            size_text = f"{1e3 * b:.6g} mm"
            if l_col is not None and cells[l_col[0]] != "":
                length = cols.number(line, cells, l_col, "the plate length", 0, lo_open=True,
                                     largest=LARGEST_LENGTH)
                used.add(l_col[1])
                size_text += f" x {1e3 * length:.6g} mm"
                b = min(b, length)
        label = cells[plate_i] if plate_i is not None and cells[plate_i] else \
            f"{shape} {size_text}"
        z = cols.number(line, cells, z_col, "the sinkage", 0, lo_open=True, largest=LARGEST_LENGTH)
        pr = cols.number(line, cells, p_col, "the pressure", 0, lo_open=True,
                         largest=LARGEST_PRESSURE)
        if label in sizes_by_plate and sizes_by_plate[label][0] != (shape, b):
            column = r_col[1] if shape == "circle" else w_col[1]
            raise RecordFileError(p, line, column, f"plate {label!r} changes size or shape "
                                  f"(it was {sizes_by_plate[label][0][0]} b = "
                                  f"{1e3 * sizes_by_plate[label][0][1]:.6g} mm on line "
                                  f"{sizes_by_plate[label][1]})")
        sizes_by_plate.setdefault(label, ((shape, b), line))
        for key, value in (("plate", label), ("shape", shape), ("width", b), ("sinkage", z),
                           ("pressure", pr), ("line", line)):
            out[key].append(value)
    records = SinkageRecords(
        str(p), np.array(out["plate"], dtype=str), np.array(out["shape"], dtype=str),
        np.array(out["width"]), np.array(out["sinkage"]), np.array(out["pressure"]),
        np.array(out["line"], dtype=int), comments,
        tuple(c for c in (w_col and w_col[1], l_col and l_col[1], r_col and r_col[1])
              if c in used), {"sinkage": z_col[1], "pressure": p_col[1]})
    _require_plate_sizes(records, min_plate_sizes)
    return records


# ---------------------------------------------------------------------------
# shear records


@dataclass(frozen=True, eq=False)
class ShearRecords:
    """Shear (or friction) records of a CSV file, SI units, one element a point.

    Attributes
    ----------
    path : str
        the file [-]
    record : ndarray of str
        record label of each point (one test at one normal pressure) [-]
    normal_pressure : ndarray
        normal pressure of the point's record [Pa]
    displacement : ndarray
        shear displacement j >= 0, increasing within a record [m]
    shear_stress : ndarray
        measured shear or frictional stress [Pa]
    line : ndarray of int
        line of the file each point comes from [-]
    comments : tuple of str
        the file's comment lines (source, units) [-]
    columns : dict
        quantity -> its column in the file (``{"displacement":
        "displacement_mm", ...}``), for the warnings of a fit [-]
    """

    path: str
    record: np.ndarray
    normal_pressure: np.ndarray
    displacement: np.ndarray
    shear_stress: np.ndarray
    line: np.ndarray
    comments: tuple = ()
    columns: dict = field(default_factory=dict)

    @property
    def records(self) -> list[str]:
        """Record labels in file order."""
        return list(dict.fromkeys(self.record.tolist()))

    def fit(self, surface="rubber", method="peaks", confidence=0.95):
        """Fit the records: :func:`trackcalc.fitting.fit_shear`.

        A fitted value far outside real soils is warned of with the unit of
        the column that would make it real (:func:`unit_hint`).
        """
        return fit_shear(self.record, self.normal_pressure, self.displacement,
                         self.shear_stress, surface=surface, method=method,
                         confidence=confidence, hint=unit_hint(self.path, self.columns))

    def to_frame(self):
        """The records as a pandas DataFrame (SI units)."""
        import pandas as pd  # optional here: only for a table

        return pd.DataFrame({"record": self.record, "normal_pressure_Pa": self.normal_pressure,
                             "displacement_m": self.displacement,
                             "shear_stress_Pa": self.shear_stress, "line": self.line})


def read_shear_csv(path) -> ShearRecords:
    """Read shear-plate (or friction-plate) records from a CSV file.

    Parameters
    ----------
    path : str or Path
        the CSV file [-]

    Returns
    -------
    ShearRecords

    Raises
    ------
    RecordFileError
        naming the file, the line and the column: a missing column, an
        unknown unit, an empty or non-numeric cell, a negative normal
        pressure or displacement, a value beyond any record
        (:data:`LARGEST_LENGTH`, :data:`LARGEST_PRESSURE`), a displacement
        that does not increase
        within a record, a normal pressure that changes within a labelled
        record, a record whose rows are not together.

    Notes
    -----
    Comments (``#``) and a header line as in :func:`read_sinkage_csv`; one
    row a point, each record's rows together and in order of displacement:

    ================================ ======================================
    column                           meaning
    ================================ ======================================
    ``test`` (optional)              label of the record; default: a new
                                     record wherever the normal pressure
                                     changes
    ``normal_pressure_<Pa|kPa|MPa>`` normal pressure of the test, >= 0
    ``displacement_<m|cm|mm>``       shear displacement j >= 0, increasing
    ``shear_stress_<Pa|kPa|MPa>``    measured shear or frictional stress
    ================================ ======================================

    Examples
    --------
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> rec = read_shear_csv(sample_records("shear-rubber"))
    >>> rec.records
    ['p10', 'p20', 'p30', 'p40']
    """
    p, comments, header, rows, decimal_comma = read_csv(path)
    cols = RecordColumns(p, header, decimal_comma)
    p_col = cols.find("normal_pressure", _PRESSURE)
    j_col = cols.find("displacement", _LENGTH)
    t_col = cols.find("shear_stress", _PRESSURE)
    test_i = cols.index("test")
    out = {k: [] for k in ("record", "p", "j", "tau", "line")}
    finished, current, last = set(), None, None  # last: (line, pressure, displacement)
    for line, cells in rows:
        pressure = cols.number(line, cells, p_col, "the normal pressure", 0,
                               largest=LARGEST_PRESSURE)
        j = cols.number(line, cells, j_col, "the displacement", 0, largest=LARGEST_LENGTH)
        tau = cols.number(line, cells, t_col, "the shear stress", largest=LARGEST_PRESSURE)
        if test_i is not None:
            if cells[test_i] == "":
                raise RecordFileError(p, line, "test", "empty cell: the record label is needed")
            label, key_column = cells[test_i], "test"
        else:
            label, key_column = f"p = {pressure / 1e3:.6g} kPa", p_col[1]
        if label != current:
            if label in finished:
                raise RecordFileError(p, line, key_column,
                                      f"record {label!r} resumes after another record: keep "
                                      "each record's rows together"
                                      + ("" if test_i is not None else
                                         " (or label the tests in a 'test' column)"))
            if current is not None:
                finished.add(current)
            current, last = label, None
        elif last is not None:
            if pressure != last[1]:
                raise RecordFileError(p, line, p_col[1],
                                      f"the normal pressure of record {label!r} changes from "
                                      f"{last[1] / 1e3:.6g} kPa (line {last[0]}) to "
                                      f"{pressure / 1e3:.6g} kPa")
            if not j > last[2]:
                raise RecordFileError(p, line, j_col[1],
                                      f"the displacement of record {label!r} does not increase "
                                      f"({cells[j_col[0]]} after "
                                      f"{last[2] / j_col[2]:.6g} on line {last[0]})")
        last = (line, pressure, j)
        for key, value in (("record", label), ("p", pressure), ("j", j), ("tau", tau),
                           ("line", line)):
            out[key].append(value)
    return ShearRecords(str(p), np.array(out["record"], dtype=str), np.array(out["p"]),
                        np.array(out["j"]), np.array(out["tau"]),
                        np.array(out["line"], dtype=int), comments,
                        {"normal_pressure": p_col[1], "displacement": j_col[1],
                         "shear_stress": t_col[1]})


