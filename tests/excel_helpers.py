"""LibreOffice as the check that an exported workbook really recalculates.

``recalculate`` converts workbooks with ``soffice --headless --convert-to
xlsx`` under a private profile set to always recalculate on load
(``OOXMLRecalcMode`` = 0; docs/excel.md, TOOLING-NOTES), one profile per
soffice process, and checks that every output exists.  The converted copies
carry the computed values of every formula; read them with
``openpyxl.load_workbook(path, data_only=True)``.  ``convert`` does the same to
other formats (``pdf``: how the workbook prints) and ``pdf_pages`` counts the pages.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path

import pytest

_PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
           xmlns:xs="http://www.w3.org/2001/XMLSchema"
           xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" \
oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" \
oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""

#: Error values a recalculated cell must never hold.
ERROR_VALUES = ("#VALUE!", "#NAME?", "#DIV/0!", "#REF!", "#NUM!", "#N/A", "#NULL!", "Err:")


def soffice() -> str | None:
    """Path of LibreOffice's ``soffice``, or None."""
    return shutil.which("soffice") or shutil.which("libreoffice")


def require_soffice() -> str:
    """``soffice``, or skip the test; in CI (``CI=true``) its absence fails it."""
    exe = soffice()
    if exe is None:
        msg = ("LibreOffice (soffice) is not installed: the recalculation tests need it "
               "(apt-get install -y libreoffice-calc-nogui)")
        if os.environ.get("CI") == "true":
            pytest.fail(msg + "; CI must install it (.ci/run)")
        pytest.skip(msg)
    return exe


def recalculate(paths, outdir, timeout=180) -> list[Path]:
    """Recalculate workbooks with LibreOffice; returns the converted copies in ``outdir``.

    One soffice process converts all ``paths`` in turn, with its own
    profile (two processes sharing a profile fail silently).
    """
    return convert(paths, outdir, "xlsx", timeout)


def convert(paths, outdir, fmt, timeout=180) -> list[Path]:
    """Convert workbooks with LibreOffice to ``fmt`` (``"xlsx"``, ``"pdf"``) in ``outdir``.

    The private profile recalculates every formula on load, so a PDF shows
    computed values, not empty formula cells.
    """
    exe = require_soffice()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = [Path(p).resolve() for p in paths]
    if len({p.name for p in paths}) != len(paths):
        raise ValueError("workbooks to convert need distinct file names")
    if any(p.parent == outdir.resolve() for p in paths):
        raise ValueError("outdir must differ from the folder of the workbooks")
    with tempfile.TemporaryDirectory(prefix="lo-profile-") as profile:
        user = Path(profile) / "user"
        user.mkdir()
        (user / "registrymodifications.xcu").write_text(_PROFILE, encoding="utf-8")
        cmd = [exe, f"-env:UserInstallation=file://{profile}", "--headless", "--norestore",
               "--nologo", "--convert-to", fmt, "--outdir", str(outdir), *map(str, paths)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL)
    out = [outdir / p.with_suffix("." + fmt).name for p in paths]
    missing = [str(o) for o in out if not o.is_file()]
    if missing:
        raise AssertionError(f"LibreOffice did not write {missing} (exit {proc.returncode}): "
                             f"{proc.stdout.strip()} {proc.stderr.strip()}")
    return out


def pdf_pages(path) -> int:
    """Pages of a PDF that LibreOffice wrote: its ``/Type /Page`` objects."""
    return len(re.findall(rb"/Type\s*/Page(?![s\w])", Path(path).read_bytes()))


def load_values(path):
    """The recalculated workbook with cell values (openpyxl, ``data_only=True``)."""
    from openpyxl import load_workbook

    with warnings.catch_warnings():
        # LibreOffice's output may carry extensions openpyxl does not read
        warnings.filterwarnings("ignore", category=UserWarning, module=r"openpyxl\b")
        return load_workbook(path, data_only=True)


def load_formulas(path):
    """The workbook as written, formulas as text."""
    from openpyxl import load_workbook

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=UserWarning, module=r"openpyxl\b")
        return load_workbook(path)


def compare(book, values, sheets=None):
    """Compare every formula cell of ``book`` (a :class:`trackcalc.reports.workbook.Book`)
    with ``values``.

    Returns a list of failure messages (empty: all agree).  Each cell must
    lie within the tolerance of its :class:`~trackcalc.reports.workbook.Check` from
    trackcalc's value and, where the check has one, within 1e-9 relative of
    the value its own formula gives in double precision.
    """
    from trackcalc.reports.workbook import EXACT_RTOL

    bad = []
    for (sheet, coord), chk in book.checks.items():
        if sheets is not None and sheet not in sheets:
            continue
        got = values[sheet][coord].value
        where = f"{sheet}!{coord}"
        if isinstance(got, str) and got.startswith(ERROR_VALUES):
            bad.append(f"{where}: error value {got}")
            continue
        if isinstance(chk.expected, str):
            if got != chk.expected:
                bad.append(f"{where}: {got!r} != {chk.expected!r}")
            continue
        if not isinstance(got, (int, float)) or isinstance(got, bool):
            bad.append(f"{where}: {got!r} is not a number (expected {chk.expected!r})")
            continue
        exp = float(chk.expected)
        if abs(got - exp) > chk.rtol * abs(exp) + chk.atol:
            bad.append(f"{where}: {got!r} vs trackcalc {exp!r} (rtol {chk.rtol:g}, "
                       f"atol {chk.atol:g})")
        if chk.exact is not None:
            ex = float(chk.exact)
            scale = max(abs(ex), chk.scale)
            if abs(got - ex) > EXACT_RTOL * scale:
                bad.append(f"{where}: {got!r} vs its own formula in double precision {ex!r}")
    return bad


def fail_after_saving(monkeypatch):
    """Make every openpyxl save write a complete file, then fail: the writer's temporary
    file exists and is whole when the error comes, as after a late disk failure."""
    from openpyxl import Workbook

    real = Workbook.save

    def save(self, filename):
        real(self, filename)  # a complete temporary file, then the failure
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(Workbook, "save", save)
