"""Ctrl-C (and SIGTERM) while ``trackcalc`` starts: one line and status 130, never a traceback.

Issue 17 (fuzz findings): an interrupt during start-up printed a traceback from whatever
module was being imported.  The moments are made exact, not timed: a ``sitecustomize``
on PYTHONPATH installs an import hook that sends the signal to the process when a given
module is first imported, so each test interrupts the real command (the console script,
or ``python -m trackcalc.cli``) at one known moment of its start-up:

- ``trackcalc.core``: inside ``import trackcalc``, the first import after trackcalc's
  own first line (before it, the interpreter's start-up is not trackcalc's: a Ctrl-C
  there is Python's own KeyboardInterrupt, and a SIGTERM there the default death,
  silent, status -15);
- ``importlib.metadata`` (the version, in ``import trackcalc``), ``trackcalc.cli`` and
  ``argparse`` (the parser's module, before ``main`` runs);
- ``trackcalc.cli.run``, ``numpy``, ``pandas``: the dispatcher's import of the
  sub-command, where the signals are held until the imports are done;
- ``openpyxl``: during the work (the workbook writer imports it), where ``main``
  reports the interrupt and no output file is left.
"""

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

HOOK = """
    import importlib.abc, os, signal, sys
    _AT = os.environ.get("TRACKCALC_TEST_SIGNAL_AT")
    _SIG = getattr(signal, os.environ.get("TRACKCALC_TEST_SIGNAL", "SIGINT"))

    class _Interrupt(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name == _AT:
                sys.meta_path.remove(self)
                os.kill(os.getpid(), _SIG)
            return None

    if _AT:
        sys.meta_path.insert(0, _Interrupt())
"""

MOMENTS = ["trackcalc.core", "importlib.metadata", "trackcalc.cli", "argparse",
           "trackcalc.cli.run", "numpy", "pandas", "openpyxl"]


@pytest.fixture(scope="module")
def hook_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hook")
    (folder / "sitecustomize.py").write_text(textwrap.dedent(HOOK), encoding="utf-8")
    return folder


def command(how):
    if how == "-m":
        return [sys.executable, "-m", "trackcalc.cli"]
    script = shutil.which("trackcalc", path=str(Path(sys.executable).parent))
    if script is None:
        pytest.skip("no trackcalc console script beside this Python")
    return [script]


def interrupted(hook_dir, tmp_path, how, at, signal_name="SIGINT"):
    env = dict(os.environ, TRACKCALC_TEST_SIGNAL_AT=at, TRACKCALC_TEST_SIGNAL=signal_name,
               PYTHONPATH=os.pathsep.join([str(hook_dir),
                                           *filter(None, [os.environ.get("PYTHONPATH")])]))
    return subprocess.run([*command(how), "run", "--model", "uniform", "-o", "out.csv",
                           "-o", "book.xlsx"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("how, at", [("script", at) for at in MOMENTS]
                         + [("-m", at) for at in ("trackcalc.core", "argparse", "numpy")])
def test_ctrl_c_at_each_moment_of_start_up(hook_dir, tmp_path, how, at):
    done = interrupted(hook_dir, tmp_path, how, at)
    assert (done.returncode, done.stderr) == (130, "trackcalc: interrupted\n"), done.stderr
    assert done.stdout == "" or at == "openpyxl"  # the table is printed before the workbook
    assert list(tmp_path.iterdir()) == []  # no output file, no temporary


@pytest.mark.parametrize("at", ["trackcalc.core", "argparse", "numpy"])
def test_sigterm_at_moments_of_start_up(hook_dir, tmp_path, at):
    done = interrupted(hook_dir, tmp_path, "script", at, "SIGTERM")
    assert (done.returncode, done.stderr) == (130, "trackcalc: interrupted\n"), done.stderr
    assert list(tmp_path.iterdir()) == []


def test_the_hook_reaches_the_command(hook_dir, tmp_path):
    # the hook itself: a module the command never imports is no interrupt
    done = interrupted(hook_dir, tmp_path, "script", "no.such.module")
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book.xlsx", "out.csv"]


def test_a_program_that_imports_trackcalc_keeps_its_own_ctrl_c(tmp_path):
    # the quiet start-up handler is the command's only: a script or a notebook that
    # imports trackcalc gets Python's KeyboardInterrupt, which it may catch
    code = ("import signal, trackcalc, trackcalc.cli\n"
            "assert signal.getsignal(signal.SIGINT) is signal.default_int_handler\n"
            "assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=tmp_path, timeout=60)
    assert done.returncode == 0, done.stderr


SPAWNED = """
import multiprocessing, signal, sys

def handler(_):
    import trackcalc  # noqa: F401
    return signal.getsignal(signal.SIGINT) is signal.default_int_handler

if __name__ == "__main__":
    sys.argv[0] = "/usr/local/bin/trackcalc"  # as in the command, whose workers copy it
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        print(pool.map(handler, [0]))
"""


def test_a_spawned_worker_of_the_command_keeps_its_own_ctrl_c(tmp_path):
    # a process pool's worker (spawn, forkserver) copies the command's sys.argv; it is not
    # the command, and a Ctrl-C there is the pool's to handle
    script = tmp_path / "spawned.py"
    script.write_text(SPAWNED, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          cwd=tmp_path, timeout=120)
    assert (done.returncode, done.stdout) == (0, "[True]\n"), done.stderr
