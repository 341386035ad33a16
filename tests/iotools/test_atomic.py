"""The one writer, trackcalc/iotools/atomic.py: whole files or none, nothing replaced by surprise.

The command line's transaction is tested end to end in tests/cli/test_cli.py and
tests/cli/test_input_edges.py; here: that no other module renames a file, that
write_atomic makes the same checks as the transaction (so every writer
refuses a symbolic link, a read-only file and a workbook open in
LibreOffice), and that an interrupt between two renames leaves no mix.
"""

from __future__ import annotations

import ast
import os
import time
from pathlib import Path

import pytest

import trackcalc
from trackcalc.core.errors import CaseFileError
from trackcalc.iotools.atomic import (
    STALE_TEMPORARY_S,
    OutputTransaction,
    check_replaceable,
    write_atomic,
)

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "trackcalc"

#: ``module.function`` calls that rename or replace a file.
RENAMES = {("os", "replace"), ("os", "rename"), ("os", "renames"), ("shutil", "move")}


def renames_in(source: str) -> list[int]:
    """Lines of ``source`` that rename or replace a file."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module in ("os", "shutil"):
            if any((node.module, alias.name) in RENAMES for alias in node.names):
                lines.append(node.lineno)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            owner, name = node.func.value, node.func.attr
            if isinstance(owner, ast.Name) and (owner.id, name) in RENAMES:
                lines.append(node.lineno)
            elif name in ("rename", "replace") and len(node.args) == 1 and not node.keywords:
                # Path.rename(target), Path.replace(target): str.replace takes two
                # arguments, DataFrame.rename, Case.replace and dataclasses.replace keywords
                lines.append(node.lineno)
    return sorted(lines)


# --------------------------------------------------------------------------- one home


def test_no_module_but_atomic_renames_or_replaces_a_file():
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        lines = renames_in(path.read_text(encoding="utf-8"))
        if lines:
            found[str(path.relative_to(ROOT))] = lines
    assert set(found) == {"trackcalc/iotools/atomic.py"}, found


@pytest.mark.parametrize("source", [
    "import os\nos.replace(a, b)",
    "import os\nos.rename(a, b)",
    "import shutil\nshutil.move(a, b)",
    "from os import replace",
    "from pathlib import Path\nPath(a).rename(b)",
    "tmp.replace(target)",
])
def test_the_rename_finder_finds_a_rename(source):
    assert renames_in(source) != []


@pytest.mark.parametrize("source", [
    "text.replace('a', 'b')",
    "case.replace(soil__n=0.8)",
    "dataclasses.replace(case, **changes)",
    "df.rename(columns={'a': 'b'})",
])
def test_the_rename_finder_leaves_other_replaces_alone(source):
    assert renames_in(source) == []


# --------------------------------------------------------------------------- write_atomic


def _text(content):
    return lambda tmp: tmp.write_text(content, encoding="utf-8")


def test_write_atomic_uses_the_transactions_temporary_name(tmp_path):
    seen = []

    def write(tmp):
        seen.append(tmp)
        tmp.write_text("x", encoding="utf-8")

    write_atomic(tmp_path / "case.toml", write)
    with OutputTransaction() as outputs:
        target = outputs.add("-o", tmp_path / "r.csv")
        outputs.write(target, write)
    for tmp, name in zip(seen, ("case.toml", "r.csv"), strict=True):
        assert tmp.parent == tmp_path
        assert tmp.name.startswith(f".{name}.") and tmp.name.endswith(f".tmp{Path(name).suffix}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.toml"]  # r.csv not committed


def test_write_atomic_refuses_a_symbolic_link(tmp_path):
    real = tmp_path / "real.toml"
    real.write_text("old", encoding="utf-8")
    link = tmp_path / "link.toml"
    link.symlink_to(real)
    with pytest.raises(CaseFileError, match="is a symbolic link to"):
        write_atomic(link, _text("new"))
    assert link.is_symlink() and real.read_text(encoding="utf-8") == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.toml", "real.toml"]


def test_write_atomic_refuses_a_read_only_file_and_an_open_workbook(tmp_path):
    ro = tmp_path / "ro.toml"
    ro.write_text("old", encoding="utf-8")
    ro.chmod(0o444)
    with pytest.raises(CaseFileError) as info:
        write_atomic(ro, _text("new"))
    assert str(info.value) == (f"{ro} exists and is read-only: make it writable or write to "
                               "another name")
    assert ro.read_text(encoding="utf-8") == "old"
    book = tmp_path / "book.xlsx"
    (tmp_path / ".~lock.book.xlsx#").write_text("user,host,...", encoding="utf-8")
    with pytest.raises(CaseFileError, match="is open in LibreOffice"):
        write_atomic(book, _text("new"))
    assert not book.exists()


def test_check_replaceable_names_the_option(tmp_path):
    ro = tmp_path / "ro.csv"
    ro.write_text("old", encoding="utf-8")
    ro.chmod(0o444)
    with pytest.raises(CaseFileError, match=r"^-o .*ro\.csv exists and is read-only"):
        check_replaceable(ro, "-o")
    check_replaceable(tmp_path / "new.csv", "-o")  # a new file: nothing to refuse


def test_write_atomic_removes_stale_temporaries(tmp_path):
    target = tmp_path / "case.toml"
    stale = tmp_path / ".case.toml.abc123.tmp"  # what a killed run of an older writer left
    fresh = tmp_path / ".case.toml.def456.tmp.toml"  # perhaps another run, still writing
    stale.write_text("x", encoding="utf-8")
    fresh.write_text("y", encoding="utf-8")
    old = time.time() - 2 * STALE_TEMPORARY_S
    os.utime(stale, (old, old))
    write_atomic(target, _text("new"))
    assert target.exists() and not stale.exists() and fresh.exists()


def test_write_workbook_refuses_a_read_only_workbook(tmp_path):
    from trackcalc.reports.workbook import write_workbook

    book = tmp_path / "book.xlsx"
    book.write_bytes(b"old")
    book.chmod(0o444)
    with pytest.raises(CaseFileError, match="exists and is read-only"):
        write_workbook(trackcalc.default_case(), book, models="uniform")
    assert book.read_bytes() == b"old"


# --------------------------------------------------------------------------- the writers


def test_init_force_refuses_a_symbolic_link(tmp_path, capsys):
    from trackcalc.cli import main

    real = tmp_path / "real.toml"
    real.write_text("mine", encoding="utf-8")
    link = tmp_path / "case.toml"
    link.symlink_to(real)
    assert main(["init", str(link), "--force"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"trackcalc: error: {link} is a symbolic link to")
    assert err.count("\n") == 1
    assert link.is_symlink() and real.read_text(encoding="utf-8") == "mine"


def test_the_soil_explorer_does_not_replace_a_symbolic_link(tmp_path, monkeypatch):
    pytest.importorskip("ipywidgets")
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from trackcalc.ui.soil_widgets import SoilCurveExplorer

    monkeypatch.chdir(tmp_path)
    link = tmp_path / "soil.toml"
    link.symlink_to(tmp_path / "elsewhere.toml")  # dangling: the explorer sees no file there
    ex = SoilCurveExplorer({"k_c": 5.27e3, "k_phi": 1515.04e3, "n": 0.7, "c_a": 2.69e3,
                            "delta": 29.9, "K": 0.025}, export_name="soil")
    try:
        assert ex.export_toml(link) is None
        assert "Export failed" in ex.export_status.value
        assert "is a symbolic link to" in ex.export_status.value
    finally:
        ex.close()
    assert link.is_symlink() and not (tmp_path / "elsewhere.toml").exists()


# --------------------------------------------------------------------------- interrupted


def _interrupt_at(monkeypatch, target: Path, after: bool):
    """os.replace raises KeyboardInterrupt for ``target``: before or after renaming."""
    real = os.replace

    def replace(src, dst):
        if Path(dst) == target:
            if after:
                real(src, dst)
            raise KeyboardInterrupt
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace)


@pytest.mark.parametrize("after", [False, True])
def test_an_interrupt_between_two_renames_leaves_none_of_this_runs_files(tmp_path, monkeypatch,
                                                                          capsys, after):
    """Ctrl-C (or SIGTERM) during the commit: the files already renamed go too (issue 17).

    ``after``: the interrupt comes just after a rename, before the commit counted it."""
    from trackcalc.cli import main

    first, second = tmp_path / "a.csv", tmp_path / "b.csv"
    _interrupt_at(monkeypatch, first if after else second, after)
    assert main(["run", "--model", "uniform", "--slip", "0:0.2:3", "-o", str(first), "-o",
                 str(second)]) == 130
    assert capsys.readouterr().err == "trackcalc: interrupted\n"
    assert list(tmp_path.iterdir()) == []  # no output, no temporary file
