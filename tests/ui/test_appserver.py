"""Tests of trackcalc.ui.appserver: the command line of the server, and the server itself.

The first half needs no server: the command line :func:`voila_command` builds, the
options ``trackcalc app`` refuses, the choice of kernels to stop, the paths refused, and
:func:`main` with a stand-in for the server.  The second half starts the real
``trackcalc app`` (Voilà, on 127.0.0.1 and a free port) once for the module, with a short
idle timeout and few pages so that it runs in seconds: bad requests get 4xx and leave no
traceback in its log, twenty page loads leave no kernel behind, and the log holds none of
the warnings that do not concern a local server.  Those skip without Voilà, except in CI.
"""

from __future__ import annotations

import concurrent.futures
import http.client
import importlib.util
import os
import subprocess
import sys
import textwrap
import time

import pytest
from app_process import server_kernels, start_server, stop_server  # tests/ is on sys.path

import trackcalc
from trackcalc import cli
from trackcalc.ui import appserver
from trackcalc.ui.appserver import (
    ENV_CASE,
    INSTALL_HINT,
    NOTEBOOK,
    app_environment,
    free_port,
    kernels_to_stop,
    refused_path,
    voila_command,
)

# --------------------------------------------------------------------------- the command line


def test_voila_command_and_environment(tmp_path, monkeypatch):
    cmd = voila_command(12345, idle_timeout=30.0, max_pages=8)
    assert cmd[:3] == [sys.executable, "-c", appserver.SERVE_CODE] and cmd[3] == str(NOTEBOOK)
    assert {"--no-browser", "--port=12345", "--Voila.ip=127.0.0.1",
            "--Voila.port_retries=0"} <= set(cmd)
    # kernels no page is connected to are culled; an open page keeps its own
    assert {"--MappingKernelManager.cull_idle_timeout=30",
            "--MappingKernelManager.cull_interval=10",
            "--MappingKernelManager.cull_connected=False",
            "--AppKernelManager.max_kernels=8"} <= set(cmd)
    if os.name == "posix":  # IPC sockets in the server's private folder, not TCP
        assert "--KernelManager.transport=ipc" in cmd
    monkeypatch.chdir(tmp_path)
    env = app_environment("case.toml", base={"PATH": "/bin", ENV_CASE: "old"})
    assert env == {"PATH": "/bin", ENV_CASE: str(tmp_path / "case.toml")}
    assert ENV_CASE not in app_environment(None, base={ENV_CASE: "old"})


def test_kernels_to_stop_frees_places_held_by_no_page():
    # (id, connections, state, last activity): an open page, two gone, one rendering
    running = [("open", 1, "idle", 5.0), ("old", 0, "idle", 1.0), ("busy", 0, "busy", 0.0),
               ("newer", 0, "idle", 3.0)]
    assert kernels_to_stop(running, 5) == []  # room for one more
    assert kernels_to_stop(running, 4) == ["old"]  # the oldest that no page holds
    assert kernels_to_stop(running, 3) == ["old", "newer"]
    assert kernels_to_stop(running, 2) is None  # an open page and a render in progress stay
    assert kernels_to_stop([], 1) == []


@pytest.mark.parametrize("path, status", [
    ("/", None), ("/voila/static/voila.js", None), ("/voila/templates/lab/static/x.css", None),
    ("/api/kernels/abc/channels", None), ("/%00", 400), ("/a%0ab", 400), ("/%7F", 400),
    ("/..", 400), ("/a/../b", 400), ("/voila/templates/../x", 400), ("/a/%2E%2e/b", 400),
    ("/a/.%2e", 400), ("/logout", 404), ("/logout/", 404), ("/voila/templates/x", 404),
    ("/voila/templates/lab/static/", 404), ("/a..b", None), ("/.hidden", None),
    ("/%ff%fe", 400), ("/a/%C3", 400), ("/%ed%a0%80", 400), ("/%C3%A9", None),
])
def test_refused_paths(path, status):
    assert refused_path(path) == status


@pytest.mark.parametrize("args, words", [
    (["--max-pages", "0"], "--max-pages 0 must be from 1 to 64"),
    (["--max-pages", "1000"], "--max-pages 1000 must be from 1 to 64"),
    (["--idle-timeout", "0"], "--idle-timeout 0 must be from 1 to 86400 s"),
    (["--idle-timeout", "nan"], "--idle-timeout nan must be from 1 to 86400 s"),
])
def test_cli_app_refuses_bad_options_in_one_line(args, words, capsys, monkeypatch):
    monkeypatch.setattr(appserver.subprocess, "Popen", _no_popen)
    assert cli.main(["app", "--no-browser", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"trackcalc: error: {words}") and err.count("\n") == 1


def test_cli_app_without_voila_says_what_to_install(monkeypatch, capsys):
    monkeypatch.setattr(appserver.importlib.util, "find_spec", lambda name: None)
    assert cli.main(["app", "--no-browser"]) == 2
    assert capsys.readouterr().err == f"trackcalc: error: {INSTALL_HINT}\n"


def test_cli_app_refuses_an_unreadable_case_before_starting(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(appserver.subprocess, "Popen", _no_popen)
    assert cli.main(["app", str(tmp_path / "nope.toml"), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trackcalc: error: ") and "nope.toml" in err and err.count("\n") == 1


def test_cli_app_refuses_a_port_in_use(capsys, monkeypatch):
    import socket

    monkeypatch.setattr(appserver.subprocess, "Popen", _no_popen)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert cli.main(["app", "--no-browser", "--port", str(port)]) == 2
    assert f"--port {port}" in capsys.readouterr().err


def _no_popen(*args, **kwargs):  # pragma: no cover - must not be reached
    raise AssertionError("the server must not start")


def test_main_prints_the_address_opens_the_browser_and_returns_the_servers_status(
        monkeypatch, capsys):
    # a stand-in for the server: listens on the port for a moment, then exits 3
    fake = textwrap.dedent("""
        import socket, sys, time
        s = socket.socket(); s.bind(("127.0.0.1", int(sys.argv[1]))); s.listen()
        time.sleep(1.0); sys.exit(3)
    """)
    seen = {}

    def command(port, **kwargs):
        seen.update(kwargs)
        return [sys.executable, "-c", fake, str(port)]

    monkeypatch.setattr(appserver, "voila_command", command)
    opened = []
    monkeypatch.setattr(appserver.webbrowser, "open", opened.append)
    port = free_port()
    assert appserver.main(None, port=port, open_browser=True, idle_timeout=12.0,
                          max_pages=3) == 3
    url = f"http://127.0.0.1:{port}/"
    assert capsys.readouterr().out == f"trackcalc app: {url}  (Ctrl-C to stop)\n"
    assert opened == [url]
    assert seen == {"idle_timeout": 12.0, "max_pages": 3}


def test_main_reports_a_server_that_dies_at_start(monkeypatch, capsys):
    monkeypatch.setattr(appserver, "voila_command",
                        lambda port, **kw: [sys.executable, "-c", "raise SystemExit(1)"])
    assert appserver.main(None, port=free_port(), open_browser=False) == 2
    assert "stopped at start (exit status 1)" in capsys.readouterr().err


def test_trackcalc_app_help_names_the_kernel_options():
    out = subprocess.run([sys.executable, "-m", "trackcalc.cli", "app", "--help"],
                         capture_output=True, text=True, check=True)
    assert "--max-pages" in out.stdout and "--idle-timeout" in out.stdout


# --------------------------------------------------------------------------- the server

#: The server's idle timeout and page limit in these tests (short, so that they run in
#: seconds; the defaults are 30 s and 8).
IDLE_S, PAGES = 2.0, 3

#: Longest wait for the server's address line [s].
START_S = 90.0

#: What the log of a local single-user server must not show (issue 17): warnings that do
#: not concern it, and tracebacks.
NOISE = ("not trusted", "without encryption", "websocket_ping_timeout", "_xsrf",
         "Traceback", "Uncaught exception")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    if importlib.util.find_spec("voila") is None:
        if os.environ.get("CI"):
            pytest.fail("the server tests need Voilà; CI must install the test extra")
        pytest.skip("the server tests need Voilà (pip install voila)")
    folder = tmp_path_factory.mktemp("appserver")
    case = folder / "one_model.toml"  # one quick model: a page load is mostly the kernel
    case.write_text("\n".join(
        'models = ["uniform"]' if ln.startswith("models =") else ln
        for ln in trackcalc.default_case_text().splitlines()) + "\n", encoding="utf-8")
    port = free_port()
    cmd = [sys.executable, "-m", "trackcalc.cli", "app", str(case), "--no-browser",
           "--port", str(port), "--idle-timeout", str(IDLE_S), "--max-pages", str(PAGES)]
    proc, url, log = start_server(cmd, START_S)
    try:
        assert url is not None, "".join(log)
        yield {"port": port, "proc": proc, "log": log}
    finally:
        stop_server(proc)
        proc.stdout.close()


def _request(port, method, path, timeout=120.0):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        conn.request(method, path, body=b"" if method in ("POST", "PUT") else None)
        response = conn.getresponse()
        response.read()
        return response.status
    finally:
        conn.close()


#: Requests the fuzzer of issue 17 made answer 500 with a traceback, and their kin.
BAD_REQUESTS = [
    ("GET", "/logout"), ("GET", "/logout/"), ("GET", "/%00"), ("GET", "/a%00b"),
    ("GET", "/%ff%fe"),
    ("GET", "/voila/templates/../x"), ("GET", "/voila/templates/x"),
    ("GET", "/voila/static/../../etc/passwd"), ("GET", "/../../etc/passwd"),
    ("GET", "/voila/files/%2e%2e/x"), ("GET", "/voila/files/x"), ("GET", "/%0d%0aSet-Cookie:x"),
    ("POST", "/voila/api/shutdown/00000000-0000-0000-0000-000000000000"),
    ("DELETE", "/api/kernels/00000000-0000-0000-0000-000000000000"),
    ("GET", "/api/kernels/00000000-0000-0000-0000-000000000000/channels"),
    ("PUT", "/"), ("POST", "/logout"),
]


def test_bad_requests_get_4xx_and_leave_no_traceback(server):
    statuses = {f"{m} {p}": _request(server["port"], m, p) for m, p in BAD_REQUESTS}
    assert all(400 <= s < 500 for s in statuses.values()), statuses
    for want in ("GET /logout", "GET /%00", "GET /voila/templates/../x"):
        assert statuses[want] in (400, 404), statuses
    time.sleep(0.5)  # the log line of the last request
    log = "".join(server["log"])
    assert "Traceback" not in log and "Uncaught exception" not in log, log


def test_page_loads_leave_no_kernel_behind_and_never_more_than_the_limit(server):
    """Twenty page loads that never open a browser (the fuzzer's curl): never more than
    PAGES kernels, and none left after the idle timeout (the culler)."""
    port, proc = server["port"], server["proc"]
    first_line = len(server["log"])  # the lines of this test (the bad requests' are theirs)
    peaks = []

    def load(_k):
        status = _request(port, "GET", "/")
        peaks.append(len(server_kernels(proc)))
        return status

    # more loads at once than places: a load that finds every place taken by a page still
    # rendering is refused with 503 (one line in the log, no traceback)
    with concurrent.futures.ThreadPoolExecutor(max_workers=PAGES + 1) as pool:
        statuses = list(pool.map(load, range(20 - (PAGES + 2))))
    assert set(statuses) <= {200, 503} and 200 in statuses, statuses
    # one after another: each finds room by stopping the oldest kernel no page holds
    statuses = [load(k) for k in range(PAGES + 2)]
    assert statuses == [200] * (PAGES + 2), statuses
    assert 1 <= max(peaks) <= PAGES, peaks  # kernels seen, never more than the limit
    deadline = time.monotonic() + 60.0  # "count the kernels after a minute", at most
    while server_kernels(proc) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert server_kernels(proc) == [], "".join(server["log"][-20:])
    log = "".join(server["log"][first_line:])
    assert "Culling 'idle' kernel" in log  # the culler gave them back, and said so
    for noise in NOISE:
        assert noise not in log, (noise, log)
