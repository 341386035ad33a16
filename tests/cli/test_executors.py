"""``run --samples --processes/--scheduler``: a bounded pool, a cluster reached in time (issue 17).

The listeners are on 127.0.0.1 and live only as long as their test; every run of the
command that could wait on one is a subprocess with a timeout, so that a regression
fails the test instead of hanging the suite.
"""

from __future__ import annotations

import importlib.util
import socket
import subprocess
import sys
import threading

import pytest

from trackcalc.cli import executors
from trackcalc.cli.executors import (
    DEFAULT_CONNECT_TIMEOUT,
    MAX_PROCESSES,
    parse_scheduler_address,
    pool_size,
    probe_scheduler,
)
from trackcalc.core.errors import CaseFileError
from trackcalc.iotools.soiltoml import case_text

needs_dask = pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                                reason="dask.distributed is not installed")

UNCERTAIN = """[soil]
name = "uncertain"
n = 0.7
k_c = "5.27 kN/m^(n+1)"
k_phi = "1515.04 kN/m^(n+2)"
c = "2.59 kPa"
phi = "31.1 deg"
c_a = { value = "2.69 kPa", sd = "0.2 kPa" }
delta = "29.9 deg"
K = "25 mm"
"""


@pytest.fixture(scope="module")
def unc(tmp_path_factory):
    path = tmp_path_factory.mktemp("cases") / "unc.toml"
    path.write_text(case_text(UNCERTAIN), encoding="utf-8")
    return path


@pytest.mark.parametrize("text, host, port", [
    ("tcp://127.0.0.1:8786", "127.0.0.1", 8786),
    ("tcp://scheduler.example:1", "scheduler.example", 1),
    ("TCP://h:65535", "h", 65535),
    ("tcp://[::1]:8786", "::1", 8786),
    (" tcp://10.0.0.2:9000 ", "10.0.0.2", 9000),
])
def test_the_address_form_tcp_host_port(text, host, port):
    assert parse_scheduler_address(text) == (host, port)


@pytest.mark.parametrize("text, message", [
    ("nonsense", "must be a dask scheduler's address tcp://HOST:PORT"),
    ("127.0.0.1:8786", "did you mean tcp://127.0.0.1:8786?"),
    ("tcp://127.0.0.1:abc", "the port 'abc' must be a whole number in [1, 65535]"),
    ("tcp://127.0.0.1:0", "the port '0' must be a whole number in [1, 65535]"),
    ("tcp://127.0.0.1:65536", "the port '65536' must be"),
    ("tcp://127.0.0.1:٨٧", "the port '٨٧' must be"),  # Arabic-Indic digits: int() takes them
    ("tcp://127.0.0.1", "has no port"),
    ("tcp://:8786", "is not HOST:PORT"),
    ("tcp://a b:1", "is not HOST:PORT"),
    ("tls://127.0.0.1:8786", "only tcp:// addresses are supported (tls needs certificates"),
    ("inproc://x", "(inproc reaches only a scheduler inside this process)"),
    ("ucx://127.0.0.1:8786", "only tcp:// addresses are supported ('ucx' is not one"),
    ("http://127.0.0.1:8787/status", "is a web address (a scheduler's dashboard?)"),
])
def test_other_addresses_are_refused_by_what_is_wrong(text, message):
    with pytest.raises(CaseFileError) as info:
        parse_scheduler_address(text)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert str(info.value).startswith(f"--scheduler {text!r}")


@pytest.mark.parametrize("address", ["nonsense", "tcp://127.0.0.1:abc", "tls://127.0.0.1:1",
                                     "inproc://x", "http://127.0.0.1:8787"])
def test_bad_addresses_are_one_line_before_any_work(unc, address, run_main):
    """Issue 17's fuzz: each of these gave a traceback from distributed, after the table."""
    code, out, err = run_main("run", unc, "--model", "uniform", "--slip", "0:0.2:3",
                              "--samples", "4", "--scheduler", address)
    assert code == 2 and out == "", out
    assert err.startswith(f"trackcalc: error: --scheduler {address!r}") and err.count("\n") == 1


def test_pool_size_bounded_by_cpus_and_work(monkeypatch):
    monkeypatch.setattr(executors, "available_cpus", lambda: 4)
    assert pool_size(2, ["flexible"], 1000) == (2, None)
    assert pool_size(4, ["flexible"], 1000) == (4, None)
    assert pool_size(100, ["flexible"], 1000) == (4, "this run may use 4 CPUs")
    assert pool_size(100, ["rigid"], 3) == (3, "3 samples of rigid are 3 pieces of work")
    # the flat models solve blocks of 512 samples; a wheeled model beside them sets the work
    assert pool_size(8, ["uniform", "trapezoidal"], 1100)[0] == 3
    assert pool_size(8, ["uniform", "flexible"], 1100) == (4, "this run may use 4 CPUs")
    assert pool_size(1, ["uniform"], 10) == (1, None)


def test_the_limits_stated_in_the_help_are_the_code_s():
    from trackcalc.cli import build_parser

    run = build_parser()._subparsers._group_actions[0].choices["run"]
    helps = {a.dest: a.help for a in run._actions}
    assert f"(1 to {MAX_PROCESSES};" in helps["processes"]
    assert f"(default {DEFAULT_CONNECT_TIMEOUT:g}, at most " \
           f"{executors.MAX_CONNECT_TIMEOUT:g})" in helps["connect_timeout"]


@pytest.fixture
def listener():
    """``listener(reply)``: a port on 127.0.0.1 that accepts connections and, for each, sends
    ``reply`` (if any) after the first bytes it reads, then holds the connection open
    until the test ends (never answering dask's handshake)."""
    socks, done = [], threading.Event()

    def make(reply=None):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        s.listen()
        s.settimeout(0.2)
        socks.append(s)

        def serve():
            held = []
            while not done.is_set():
                try:
                    c, _ = s.accept()
                except (TimeoutError, OSError):
                    continue
                held.append(c)
                if reply is not None:
                    c.settimeout(5)
                    try:
                        c.recv(65536)
                        c.sendall(reply)
                    except OSError:
                        pass
            for c in held:
                c.close()

        threading.Thread(target=serve, daemon=True).start()
        return s.getsockname()[1]

    yield make
    done.set()
    for s in socks:
        s.close()


def run_bounded(*args, timeout=60):
    """``trackcalc ARGS`` in a subprocess that may not outlive ``timeout`` seconds: a hang
    (issue 17: for ever) fails the test."""
    return subprocess.run([sys.executable, "-m", "trackcalc.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


@needs_dask
def test_a_listener_that_never_answers_is_given_up_within_the_connect_timeout(unc, listener):
    port = listener()
    r = run_bounded("run", unc, "--model", "uniform", "--slip", "0:0.2:3", "--samples", "4",
                    "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "1")
    assert r.returncode == 2 and r.stdout == "", r.stdout
    assert r.stderr == (f"trackcalc: error: --scheduler tcp://127.0.0.1:{port}: the connection "
                        "was accepted but no dask scheduler answered within 1 s "
                        "(--connect-timeout); is something else listening there? (a "
                        "scheduler listens on 8786 by default, its dashboard, http, on "
                        "8787)\n")


@needs_dask
def test_a_listener_answering_http_is_not_a_scheduler(unc, listener):
    """A web server's reply read as dask's frames asked for a 3 EiB buffer (a traceback)."""
    port = listener(b"HTTP/1.1 400 Bad Request\r\nContent-Type: text/html\r\n\r\n"
                    + b"<html>" * 20000)
    r = run_bounded("run", unc, "--model", "uniform", "--slip", "0:0.2:3", "--samples", "4",
                    "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "5")
    assert r.returncode == 2 and r.stdout == "", r.stdout
    assert r.stderr.startswith(f"trackcalc: error: --scheduler tcp://127.0.0.1:{port}: "
                               "something answers there, but not as a dask scheduler")
    assert r.stderr.count("\n") == 1, r.stderr


@needs_dask
def test_a_closed_port_is_refused_at_once_by_name(unc):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    r = run_bounded("run", unc, "--model", "uniform", "--slip", "0:0.2:3", "--samples", "4",
                    "--scheduler", f"tcp://127.0.0.1:{port}")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (f"trackcalc: error: --scheduler tcp://127.0.0.1:{port}: nothing "
                        "listens there (connection refused): start the scheduler (dask "
                        "scheduler) or check the address\n")


@needs_dask
def test_the_watchdog_gives_up_on_whatever_keeps_the_connection_waiting(monkeypatch):
    """Beyond the handshake's own bound, the whole connection runs in a thread waited for
    no longer than the timeout and a second: here a probe that blocks until released."""
    release = threading.Event()
    monkeypatch.setattr(executors, "_probe", lambda *a: release.wait(30))
    try:
        with pytest.raises(CaseFileError) as info:
            probe_scheduler("tcp://127.0.0.1:9", timeout=0.1)
    finally:
        release.set()
    assert str(info.value) == ("--scheduler tcp://127.0.0.1:9: no dask scheduler answered "
                               "within 0.1 s (--connect-timeout)")
