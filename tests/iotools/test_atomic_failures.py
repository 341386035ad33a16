"""The one writer when things go wrong: killed, the disk full, a folder not writable.

Issue 17 (fuzz findings, signals and files): SIGKILL during a workbook write left a
nested temporary ``..book.xlsx.XXXX.tmp.xlsx.YYYY.tmp.xlsx`` that no later run removed
(the command's temporary file handed to the workbook writer, which made its own beside
it); a full disk during an xlsx write printed ``Exception ignored ... Traceback`` after
the error line; ``trackcalc init`` into a folder where no file can be made named the
temporary file instead of the file asked for.

The real failures are made in a subprocess: a file-size limit (``RLIMIT_FSIZE``, with
SIGXFSZ ignored, so that a write fails with EFBIG as it does with ENOSPC on a full disk)
and a SIGKILL sent by the process to itself from inside openpyxl's save.
"""

import os
import re
import subprocess
import sys
import textwrap
import time

import pytest

import trackcalc
from trackcalc.cli import main
from trackcalc.iotools import atomic
from trackcalc.iotools.atomic import STALE_TEMPORARY_S, OutputTransaction, write_atomic
from trackcalc.reports.workbook import write_workbook


def run_python(code, cwd):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_a_workbook_in_a_transaction_has_one_temporary(tmp_path, monkeypatch):
    # while openpyxl saves, the folder holds the command's temporary file and nothing else
    import openpyxl.workbook.workbook as wbmod

    seen = []
    save = wbmod.Workbook.save

    def spy(self, filename):
        seen.append(temporaries(tmp_path))
        return save(self, filename)

    monkeypatch.setattr(wbmod.Workbook, "save", spy)
    with OutputTransaction() as outputs:
        target = outputs.add("-o", tmp_path / "book.xlsx", suffixes=(".xlsx",))
        outputs.write(target, lambda tmp: write_workbook(trackcalc.default_case(), tmp,
                                                         models="uniform", node_slip=None))
        outputs.commit()
    assert len(seen) == 1 and len(seen[0]) == 1, seen
    assert seen[0][0].startswith(".book.xlsx.") and seen[0][0].endswith(".tmp.xlsx")
    assert temporaries(tmp_path) == [] and (tmp_path / "book.xlsx").exists()


def test_write_atomic_alone_still_goes_through_its_own_temporary(tmp_path):
    target = tmp_path / "case.toml"
    names = []
    write_atomic(target, lambda tmp: names.append(tmp.name) or tmp.write_text("x"))
    assert names[0].startswith(".case.toml.") and names[0].endswith(".tmp.toml")
    assert target.read_text() == "x" and temporaries(tmp_path) == []


KILLED = """
    import os, signal, sys
    import openpyxl.workbook.workbook as wbmod
    def save(self, filename):  # half a workbook, then killed as by the OOM killer
        with open(filename, "wb") as f:
            f.write(b"PK half a workbook")
        os.kill(os.getpid(), signal.SIGKILL)
    wbmod.Workbook.save = save
    from trackcalc.cli import main
    sys.exit(main(["run", "--model", "uniform", "-o", "book.xlsx", "-o", "out.csv"]))
"""


def test_sigkill_during_a_workbook_write_leaves_what_a_later_run_removes(tmp_path):
    (tmp_path / "book.xlsx").write_bytes(b"the old workbook")
    done = run_python(KILLED, tmp_path)
    assert done.returncode == -9
    left = temporaries(tmp_path)
    # one temporary per target, of the one pattern; nothing nested in another
    assert len(left) == 2 and not any(n.startswith("..") for n in left), left
    assert {n.split(".tmp")[0].rsplit(".", 1)[0] for n in left} == {".book.xlsx", ".out.csv"}
    assert (tmp_path / "book.xlsx").read_bytes() == b"the old workbook"
    assert not (tmp_path / "out.csv").exists()
    # what earlier versions left: the workbook writer's temporary beside the command's
    legacy = tmp_path / "..book.xlsx.k3j9x2ab.tmp.xlsx.q8w7e6r5.tmp.xlsx"
    legacy.write_bytes(b"PK")
    young = run_python("from trackcalc.cli import main; main(['run', '--model', 'uniform', "
                       "'-o', 'book.xlsx', '-o', 'out.csv'])", tmp_path)
    assert young.returncode == 0, young.stderr
    assert sorted(temporaries(tmp_path)) == sorted(left + [legacy.name])  # too young to go
    old = time.time() - STALE_TEMPORARY_S - 60
    for name in left + [legacy.name]:
        os.utime(tmp_path / name, (old, old))
    again = run_python("from trackcalc.cli import main; main(['run', '--model', 'uniform', "
                       "'-o', 'book.xlsx', '-o', 'out.csv'])", tmp_path)
    assert again.returncode == 0, again.stderr
    assert temporaries(tmp_path) == []  # a later run removes them, nested ones too


FULL = """
    import resource, signal, sys
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails (EFBIG)
    resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))
    from trackcalc.cli import main
    sys.exit(main({argv}))
"""


XLSX = ["run", "--model", "uniform", "-o", "book.xlsx"]


@pytest.mark.parametrize("argv, limit", [(XLSX, 600), (XLSX, 2000), (XLSX, 6000),
                                         (["run", "--model", "uniform", "-o", "out.csv", "-o",
                                           "book.xlsx"], 2000)],
                         ids=["xlsx-600", "xlsx-2000", "xlsx-6000", "csv+xlsx-2000"])
def test_a_full_disk_during_an_xlsx_write_is_one_line(tmp_path, argv, limit):
    # the limit cuts the file at several points of openpyxl's save (bytes written)
    done = run_python(FULL.format(limit=limit, argv=argv), tmp_path)
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr  # no "Exception ignored", no traceback
    assert re.fullmatch(r"trackcalc: error: cannot write (book\.xlsx|out\.csv): File too large",
                        lines[0]), lines
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written, nothing left


def test_no_file_can_be_made_in_the_folder_names_the_target(tmp_path, monkeypatch, capsys):
    # as root a read-only folder is writable: the refusal is made where the writer meets it
    def refuse(prefix, suffix, dir):
        raise PermissionError(13, "Permission denied", os.path.join(dir, f"{prefix}x{suffix}"))

    monkeypatch.setattr(atomic.tempfile, "mkstemp", refuse)
    path = tmp_path / "ro" / "base.toml"
    path.parent.mkdir()
    code = main(["init", str(path)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err == (f"trackcalc: error: {path}: cannot write in folder {path.parent} "
                   "(Permission denied)\n")  # the file asked for, not .base.toml.x.tmp.toml


def test_a_write_that_fails_names_the_target_not_the_temporary(tmp_path):
    target = tmp_path / "case.toml"

    def fail(tmp):
        raise OSError(28, "No space left on device", str(tmp))

    with pytest.raises(OSError) as err:
        write_atomic(target, fail)
    assert err.value.filename == str(target) and err.value.errno == 28
    assert temporaries(tmp_path) == [] and not target.exists()
