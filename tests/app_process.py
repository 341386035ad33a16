"""Stopping a ``trackcalc app`` server started in its own process group.

Shared by ``tests/ui/test_app_browser.py`` and ``bench/bench_browser.py``: SIGTERM first,
so that ``trackcalc app`` stops Voilà and Voilà shuts its kernel down, then SIGKILL to
the whole process group, so that nothing of it is left.
"""

from __future__ import annotations

import os
import signal
import subprocess

__all__ = ["stop_server"]


def stop_server(proc: subprocess.Popen) -> None:
    """Stop ``proc`` (started with ``start_new_session=True``) and everything it started."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait(5)
