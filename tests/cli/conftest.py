"""Fixtures of the command-line tests: the two ways of running ``trackcalc``.

``run_cli`` runs the real console entry point (``python -m trackcalc.cli``) in a fresh
interpreter; ``run_main`` calls :func:`trackcalc.cli.main` in this process, quicker, with
its output captured by pytest's ``capsys``.
"""

import subprocess
import sys

import pytest

from trackcalc.cli import main


@pytest.fixture
def run_cli():
    """``run_cli(*args, cwd=None)``: ``trackcalc ARGS`` in a subprocess, its
    ``CompletedProcess`` with the exit code and the text of stdout and stderr."""

    def run(*args, cwd=None):
        return subprocess.run([sys.executable, "-m", "trackcalc.cli", *args],
                              capture_output=True, text=True, cwd=cwd)

    return run


@pytest.fixture
def run_main(capsys):
    """``run_main(*args)``: ``trackcalc.cli.main`` on the arguments (each made a string) in
    this process; ``(exit code, stdout, stderr)``, the output read off ``capsys``."""

    def run(*args):
        code = main([str(a) for a in args])
        out, err = capsys.readouterr()
        return code, out, err

    return run
