"""ruff, with the configuration in pyproject.toml, finds nothing in the repository's Python.

The package, the tests, the benchmarks, the docs scripts and the notebooks (ruff lints
``.ipynb`` files with the same rules).  ruff is in the ``[test]`` extra, so the README's
test command runs it; a missing ruff fails this test rather than skipping it.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: What ruff checks: every folder of the repository that holds Python or notebooks.
CHECKED = ("trackcalc", "tests", "bench", "docs", "notebooks")


def test_ruff_finds_nothing():
    run = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", *CHECKED],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, f"ruff check {' '.join(CHECKED)}:\n{run.stdout}{run.stderr}"
