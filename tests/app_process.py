"""Starting a ``trackcalc app`` server in its own process group, stopping it; counting its kernels.

:func:`start_server` starts the command and waits for the line with its address (the
fixtures of ``tests/ui/test_app_browser.py``, ``tests/ui/test_appserver.py`` and
``tests/package/test_fuzz.py``).  :func:`stop_server`, shared with
``bench/bench_browser.py``: SIGTERM first, so that ``trackcalc app`` stops Voilà and Voilà
shuts its kernel down, then SIGKILL to the whole process group, so that nothing of it is
left.  :func:`server_kernels` lists the Python kernels of such a server (Linux: ``/proc``).
"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import threading
import time

__all__ = ["start_server", "stop_server", "server_kernels", "READY"]

#: How ``trackcalc app`` says it is ready: this, then its address.
READY = "trackcalc app: http://127.0.0.1:"


def start_server(cmd: list[str], timeout: float, **popen):
    """Start ``cmd`` (a ``trackcalc app`` command line) in a session of its own.

    Its output (stdout and stderr) is read line by line into a list by a thread.  Waits
    until the server prints its address (:data:`READY`), exits, or ``timeout`` seconds
    pass.  Returns ``(proc, url, log)``: ``url`` the address printed, None if none was;
    the caller stops ``proc`` with :func:`stop_server` either way.
    """
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True, **popen)
    log: list[str] = []
    urls: queue.Queue = queue.Queue()

    def read():
        for line in proc.stdout:
            log.append(line)
            if line.startswith(READY):
                urls.put(line.split()[2])

    threading.Thread(target=read, daemon=True).start()
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            return proc, urls.get(timeout=1.0), log
        except queue.Empty:
            if proc.poll() is not None:
                break
    return proc, None, log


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
