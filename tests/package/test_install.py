"""The installed package finds its data files (data/ is installed as trackcalc.data).

These tests run the trackcalc that ``pip install .`` put in the environment
(``python -I`` from a temporary folder, so that the checkout is not on the
path), as CI does after installing ``.[test]``.  With an editable install or
none they are skipped: the checkout's own ``data/`` is then what is read.
"""

from __future__ import annotations

import importlib.metadata
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _installed_copy():
    # the distribution pip installed, not the egg-info a build leaves in the checkout
    # (whose files are relative to the checkout itself; CI's venv may lie inside it)
    dists = [d for d in importlib.metadata.distributions(name="trackcalc")
             if Path(str(d.locate_file(""))).resolve() != ROOT]
    if not dists:
        return None
    files = [str(f) for f in (dists[0].files or [])]
    if not any(f.startswith("trackcalc/") and f.endswith(".py") for f in files):
        return None  # an editable install: the package is the checkout itself
    return files


FILES = _installed_copy()
# CI installs the package (.ci/run): there a missing install is a failure, not a skip
needs_install = pytest.mark.skipif(FILES is None and not os.environ.get("CI"),
                                   reason="trackcalc is not installed from a wheel here "
                                   "(editable or not at all)")


def setup_module():
    assert FILES is not None, "CI=true but trackcalc is not installed from a wheel"


@needs_install
def test_every_data_file_is_installed_once():
    shipped = sorted(p.name for p in (ROOT / "data").iterdir()
                     if p.suffix in (".csv", ".toml"))
    installed = sorted(Path(f).name for f in FILES if f.startswith("trackcalc/data/")
                       and Path(f).suffix in (".csv", ".toml"))
    assert installed == shipped
    assert not [f for f in FILES if f.endswith(".csv") and not f.startswith("trackcalc/data/")]


@needs_install
def test_installed_package_runs_outside_the_checkout(tmp_path):
    code = """
import json, trackcalc
from trackcalc.iotools.datafiles import data_folder, sample_records
from trackcalc.iotools.records import read_sinkage_csv
fit = read_sinkage_csv(sample_records("sinkage")).fit()
print(json.dumps({"file": trackcalc.__file__, "data": str(data_folder()),
                  "c_a": trackcalc.default_case().soil.c_a, "n": fit.soil["n"]}))
"""
    out = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, check=True)
    got = json.loads(out.stdout)
    # the installed copy (in site-packages, perhaps of a venv inside the checkout), not
    # the checkout's own trackcalc/
    assert Path(got["file"]).parent != ROOT / "trackcalc"
    assert "site-packages" in Path(got["file"]).parts
    assert Path(got["data"]).parent == Path(got["file"]).parent  # trackcalc/data
    assert got["c_a"] == pytest.approx(2690.0, rel=1e-14) and 0.3 < got["n"] < 1.2


@needs_install
def test_installed_command_line_runs_and_fits(tmp_path):
    exe = shutil.which("trackcalc", path=str(Path(sys.executable).parent))
    assert exe, "the trackcalc console script is not installed beside the interpreter"
    run = subprocess.run([exe, "run", "--model", "uniform", "-o", "out.csv"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "out.csv").read_text().startswith("model,slip,")
    code = ("from trackcalc.iotools.datafiles import sample_records; "
            "print(sample_records('shear-rubber'))")
    record = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True,
                            cwd=tmp_path, check=True).stdout.strip()
    fit = subprocess.run([exe, "fit-shear", record], cwd=tmp_path, capture_output=True,
                         text=True)
    assert fit.returncode == 0, fit.stderr
    assert "c_a" in fit.stdout
