"""The import-isolation check the test groups share: which modules a fresh interpreter
loaded.

Several tests promise that some import leaves a library unloaded (``import trackcalc``
loads no matplotlib, ``trackcalc --version`` no numpy, the workbook module no openpyxl).
Only a fresh interpreter can show it: ``loaded_modules`` runs the code with ``python -c``
and reports which of the named modules are in ``sys.modules`` when the code ends, however
it ends (a ``sys.exit`` or an exception in the code still reports).  tests/conftest.py puts
this folder on ``sys.path``: ``from isolation import loaded_modules``.
"""

from __future__ import annotations

import ast
import subprocess
import sys
import textwrap

#: The start of the report line the fresh interpreter prints last: ``LOADED [names]``.
REPORT = "LOADED"


def loaded_modules(code: str, modules, *argv: str, cwd=None, check: bool = False):
    """Run ``code`` in a fresh interpreter; which of ``modules`` did it load?

    Parameters
    ----------
    code : str — Python source, run as ``python -c`` with ``argv`` in ``sys.argv[1:]``
    modules : iterable of str — the top-level module names to look for in ``sys.modules``
    argv : str — the command-line arguments of the run
    cwd : path, optional — the working folder of the run (default: this one)
    check : bool — raise ``subprocess.CalledProcessError`` if the run exits non-zero

    Returns
    -------
    loaded : list of str — the names in ``modules`` that were loaded, sorted
    run : subprocess.CompletedProcess — the exit code and the text of stdout and stderr;
        stdout ends with the report line ``LOADED [names]``
    """
    names = tuple(modules)
    script = (f"try:\n{textwrap.indent(code, '    ')}\nfinally:\n"
              f"    import sys as _sys\n"
              f"    print({REPORT!r}, sorted(m for m in {names!r} if m in _sys.modules))\n")
    run = subprocess.run([sys.executable, "-c", script, *argv], capture_output=True,
                         text=True, cwd=cwd, check=check)
    reports = [ln for ln in run.stdout.splitlines() if ln.startswith(REPORT + " [")]
    assert reports, f"the fresh interpreter printed no {REPORT} line:\n{run.stderr}"
    return ast.literal_eval(reports[-1][len(REPORT) + 1:]), run
