"""What every test group shares: the tests folder on sys.path, the Agg backend, the
hypothesis profile and the case fixtures.

The tests sit in one folder per layer (tests/README.md); the helper modules they import by
name (``closed_forms``, ``excel_helpers``, ``app_process``) stay in this folder, which is
put on ``sys.path`` here, once, for every group.
"""

import os
import sys
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

#: This folder, where the helper modules are.  pytest's default import mode ("prepend")
#: puts it first on sys.path already when it imports this file; the line below makes that
#: independent of the import mode (``--import-mode=importlib`` adds nothing).
TESTS = str(Path(__file__).resolve().parent)
if TESTS not in sys.path:
    sys.path.insert(0, TESTS)

import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

import trackcalc  # noqa: E402

#: The conftest.py files are fixtures, not doctest modules.  pytest loads each folder's
#: conftest.py as a plugin under the name "conftest" (the folders are not packages);
#: ``--doctest-modules`` (addopts) would import each one again as a test file by that name
#: and find the last one loaded instead ("import file mismatch").  They hold no doctests.
collect_ignore_glob = ["conftest.py", "*/conftest.py"]

# CI draws the same hypothesis examples on every run (a failure there is the
# code's, reproducible, not a lucky draw); elsewhere each run draws new ones
# and keeps what fails in .hypothesis/ to try first next time.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def case():
    """The built-in default case."""
    return trackcalc.default_case()


@pytest.fixture(scope="module")
def module_case():
    """The built-in default case, made once for all the tests of a module (a Case is frozen:
    ``Case.replace`` gives a new one, so no test can change it for the next)."""
    return trackcalc.default_case()


@pytest.fixture
def case_file(tmp_path):
    """Write a case file from the default text with some lines replaced."""

    def make(replacements=(), remove=(), text=None, name="case.toml"):
        body = trackcalc.default_case_text() if text is None else text
        for old, new in replacements:
            assert old in body, old
            body = body.replace(old, new)
        lines = [ln for ln in body.splitlines() if not any(ln.startswith(r) for r in remove)]
        p = tmp_path / name
        p.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return p

    return make
