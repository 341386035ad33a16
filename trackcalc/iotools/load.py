"""Loading a case from any file a user has: a TOML case file or a calculation workbook."""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

from ..core.errors import CaseFileError
from ..models.case import Case
from .casefile import parse_case
from .soiltoml import fragment_note
from .workbook_reader import read_case_from_workbook

__all__ = ["load_case", "case_text_of", "MAX_CASE_BYTES"]

#: Largest case file read (a case is a few kB).
MAX_CASE_BYTES = 2**20

#: A UTF-8 byte order mark, which Windows editors (Notepad) put at the start of a file.
_BOM = "\ufeff"


def case_text_of(data: bytes, where: str = "") -> str:
    """The text of a case file's bytes: UTF-8, without a byte order mark, lines ended by ``\\n``.

    A UTF-8 byte order mark at the start (Windows Notepad saves one; TOML does
    not allow it) is dropped, and old-Mac line ends (a carriage return alone)
    and Windows ones (``\\r\\n``) become ``\\n``.  TOML allows a carriage return
    nowhere but just before ``\\n`` (not in a string, not in a comment), so
    that no file TOML reads is read differently: only files it would refuse
    are taken.

    Parameters
    ----------
    data : bytes
        the file's content [-]
    where : str, optional
        the file's name and ``": "``, for the message [-]

    Raises
    ------
    CaseFileError
        for bytes that are not UTF-8 text.

    Examples
    --------
    >>> case_text_of(b"\\xef\\xbb\\xbf[soil]\\rn = 0.7\\r")
    '[soil]\\nn = 0.7\\n'
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise CaseFileError(f"{where}the case file is not UTF-8 text") from None
    if text.startswith(_BOM):
        text = text[len(_BOM):]
    return text.replace("\r\n", "\n").replace("\r", "\n")


#: A run of digits (TOML allows underscores between them) of a number.
_DIGITS = re.compile(r"[0-9][0-9_]*")


def _too_many_digits(text: str, where: str) -> str:
    """The message of a number with more digits than Python converts (tomllib's ValueError)."""
    limit = sys.get_int_max_str_digits()  # 4300 by default (Python 3.11)
    table = ""
    for number, line in enumerate(text.splitlines(), start=1):
        head = re.match(r"\s*\[+\s*([^\]]+?)\s*\]", line)
        if head and not re.match(r"\s*[\w\"'.-]+\s*=", line):
            table = f"[{head.group(1)}] "
        for m in _DIGITS.finditer(line):
            digits = m.group(0).replace("_", "")
            if len(digits) <= limit:
                continue
            keys = re.findall(r"([\w-]+)\s*=", line[:m.start()])  # K = { value = ..., sd =
            key = " ".join(dict.fromkeys(keys[:1] + keys[-1:])) or "a value"
            return (f"{where}line {number}: {table}{key} = {digits[:8]}... ({len(digits)} "
                    f"digits) is too large: the largest number a computation holds is "
                    f"{sys.float_info.max:.4g} (and TOML is read up to {limit} digits)")
    return f"{where}a number with more than {limit} digits: no value is that large"


def load_case(path) -> Case:
    """Read a TOML case file, or the Inputs sheet of a workbook trackcalc wrote.

    Parameters
    ----------
    path : str or Path
        the case file (``.toml``), or a calculation workbook (``.xlsx``,
        :func:`trackcalc.iotools.workbook_reader.read_case_from_workbook`)

    Raises
    ------
    CaseFileError
        for a file that cannot be read, malformed TOML (with its line) or a
        bad value; for the values a fit's ``--toml`` wrote (not a whole
        case), what they are and how to use them
        (:func:`~trackcalc.iotools.soiltoml.fragment_note`).

    Notes
    -----
    A UTF-8 byte order mark and old-Mac or Windows line ends are taken
    (:func:`case_text_of`).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "case.toml"
    >>> from trackcalc import default_case_text
    >>> _ = p.write_text(default_case_text())
    >>> load_case(p).soil.c_a
    2690.0
    """
    p = Path(path)
    if p.suffix.lower() == ".xlsx":  # a calculation workbook trackcalc wrote, perhaps edited
        return read_case_from_workbook(p)
    if p.is_dir():
        raise CaseFileError(f"{p}: cannot read the case file (it is a folder)")
    try:
        with open(p, "rb") as handle:  # bounded: /dev/zero or a stray binary is no case
            data = handle.read(MAX_CASE_BYTES + 1)
    except OSError as exc:
        raise CaseFileError(f"{p}: cannot read the case file ({exc.strerror})") from None
    if len(data) > MAX_CASE_BYTES:
        raise CaseFileError(f"{p}: larger than {MAX_CASE_BYTES // 2**20} MiB: not a case file")
    text = case_text_of(data, f"{p}: ")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(f"{p}: malformed TOML: {exc}") from None
    except ValueError:  # an integer beyond Python's limit of digits (tomllib converts it)
        raise CaseFileError(_too_many_digits(text, f"{p}: ")) from None
    try:
        return parse_case(raw, origin=str(p))
    except CaseFileError:
        note = fragment_note(text, raw)
        if note is None:
            raise
        raise CaseFileError(f"{p}: {note}") from None
