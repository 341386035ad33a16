"""Stopping a ``trackcalc app`` server started in its own process group; counting its kernels.

Shared by ``tests/ui/test_app_browser.py``, ``tests/ui/test_appserver.py`` and
``bench/bench_browser.py``: SIGTERM first, so that ``trackcalc app`` stops Voilà and Voilà
shuts its kernel down, then SIGKILL to the whole process group, so that nothing of it is
left.  :func:`server_kernels` lists the Python kernels of such a server (Linux: ``/proc``).
"""

from __future__ import annotations

import os
import signal
import subprocess

__all__ = ["stop_server", "server_kernels"]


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


def server_kernels(proc: subprocess.Popen) -> list[int]:
    """The process ids of the Python kernels of the server ``proc``: the
    ``ipykernel_launcher`` processes among its descendants (jupyter_client starts each
    kernel in a session of its own, so the process tree is what ties them to it)."""
    parents, cmdlines = {}, {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as f:
                stat = f.read()
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmdlines[int(entry)] = f.read()
        except OSError:
            continue  # gone meanwhile
        # "pid (name) state ppid ...": the name may hold spaces and parentheses
        parents[int(entry)] = int(stat[stat.rindex(b")") + 2:].split()[1])
    tree, todo = set(), [proc.pid]
    while todo:
        pid = todo.pop()
        children = [c for c, p in parents.items() if p == pid and c not in tree]
        tree.update(children)
        todo.extend(children)
    return sorted(pid for pid in tree if b"ipykernel_launcher" in cmdlines.get(pid, b""))
