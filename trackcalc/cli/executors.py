"""Where ``run --samples`` solves its samples: a bounded local pool or a dask cluster, in time.

:func:`check_executor_options` checks ``--processes``, ``--scheduler`` and
``--connect-timeout`` before any work: ``--processes`` between 1 and
:data:`MAX_PROCESSES`, the address of the form ``tcp://HOST:PORT``
(:func:`parse_scheduler_address`), dask.distributed installed.
:func:`open_executor` then makes the executor:

- ``--processes N``: a process pool of at most as many processes as this run
  may use CPUs (:func:`available_cpus`) and as the work has pieces to share
  (:func:`pool_size`), said in one line when that is fewer than N; one
  process is no pool (the samples are solved here);
- ``--scheduler tcp://HOST:PORT``: a dask.distributed client, connected
  within ``--connect-timeout`` seconds (:data:`DEFAULT_CONNECT_TIMEOUT`) or
  refused with one line (:func:`connect_scheduler`); :func:`probe_scheduler`
  checks the same before any work.
"""

from __future__ import annotations

import concurrent.futures
import importlib.util
import math
import os
import re
import socket
import sys
import threading
import time

from ..core.errors import CaseFileError
from ..core.parameters import FLAT_MODELS
from ..models.batch import FLAT_CHUNK
from .console import say

__all__ = ["MAX_PROCESSES", "DEFAULT_CONNECT_TIMEOUT", "MAX_CONNECT_TIMEOUT", "available_cpus",
           "parse_scheduler_address", "check_executor_options", "pool_size", "open_executor",
           "connect_timeout", "probe_scheduler", "connect_scheduler"]

#: The most ``--processes`` accepted [-]: more is a typo, not a pool (the pool is
#: bounded by the CPUs anyway, so that a script written for a large machine runs on a
#: small one).
MAX_PROCESSES = 256

#: How long ``--scheduler`` waits for a dask scheduler to answer, by default [s].
DEFAULT_CONNECT_TIMEOUT = 10.0

#: The longest ``--connect-timeout`` accepted [s].
MAX_CONNECT_TIMEOUT = 300.0

_SCHEDULER_EXAMPLE = "tcp://127.0.0.1:8786"


def available_cpus() -> int:
    """The CPUs this process may run on (its affinity where the system says, else all)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not Linux
        return max(1, os.cpu_count() or 1)


def parse_scheduler_address(text: str, option: str = "--scheduler") -> tuple[str, int]:
    """``(host, port)`` of a dask scheduler's address ``tcp://HOST:PORT``; else one line why.

    HOST is a name or an IPv4 address, or an IPv6 address in brackets
    (``tcp://[::1]:8786``); PORT a whole number in [1, 65535].  Other
    schemes are refused: ``tls://`` needs certificates trackcalc does not
    pass, ``inproc://`` reaches only a scheduler in this process, and
    ``http://`` is a web address (a scheduler's dashboard), not a scheduler.

    Examples
    --------
    >>> parse_scheduler_address("tcp://127.0.0.1:8786"), parse_scheduler_address("tcp://[::1]:1")
    (('127.0.0.1', 8786), ('::1', 1))
    >>> parse_scheduler_address("tcp://127.0.0.1:abc")
    Traceback (most recent call last):
    ...
    trackcalc.core.errors.CaseFileError: --scheduler 'tcp://127.0.0.1:abc': the port 'abc' must
    be a whole number in [1, 65535], e.g. tcp://127.0.0.1:8786
    """
    s = str(text).strip()
    scheme, sep, rest = s.partition("://")
    if not sep:
        if re.fullmatch(r"[A-Za-z0-9.-]+:[0-9]+", s):
            raise CaseFileError(f"{option} {text!r} must be tcp://HOST:PORT; did you mean "
                                f"tcp://{s}?")
        raise CaseFileError(f"{option} {text!r} must be a dask scheduler's address "
                            f"tcp://HOST:PORT, e.g. {_SCHEDULER_EXAMPLE}")
    scheme = scheme.lower()
    if scheme in ("http", "https"):
        raise CaseFileError(f"{option} {text!r} is a web address (a scheduler's dashboard?); "
                            f"a dask scheduler's address is tcp://HOST:PORT, e.g. "
                            f"{_SCHEDULER_EXAMPLE}")
    if scheme != "tcp":
        why = {"tls": "tls needs certificates, which trackcalc does not pass",
               "inproc": "inproc reaches only a scheduler inside this process",
               }.get(scheme, f"{scheme!r} is not one trackcalc connects over")
        raise CaseFileError(f"{option} {text!r}: only tcp:// addresses are supported ({why}); "
                            f"e.g. {_SCHEDULER_EXAMPLE}")
    m = re.fullmatch(r"(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+)(?::(.*))?", rest)
    if not m:
        raise CaseFileError(f"{option} {text!r}: {rest!r} is not HOST:PORT (a host name or "
                            f"address and a port), e.g. {_SCHEDULER_EXAMPLE}")
    host, port = m.group(1).strip("[]"), m.group(2)
    if port is None:
        raise CaseFileError(f"{option} {text!r} has no port: write tcp://{m.group(1)}:PORT, "
                            "e.g. :8786 (dask's default)")
    if not re.fullmatch(r"[0-9]+", port, flags=re.ASCII) or not 1 <= int(port) <= 65535:
        raise CaseFileError(f"{option} {text!r}: the port {port!r} must be a whole number in "
                            f"[1, 65535], e.g. {_SCHEDULER_EXAMPLE}")
    return host, int(port)


def check_executor_options(args) -> None:
    """``--processes``, ``--scheduler`` and ``--connect-timeout`` checked, before any work."""
    processes = getattr(args, "processes", None)
    scheduler = getattr(args, "scheduler", None)
    timeout = getattr(args, "connect_timeout", None)
    if processes is not None and scheduler:
        raise CaseFileError("--processes and --scheduler: give one of them")
    if processes is not None and not 1 <= processes <= MAX_PROCESSES:
        why = ("a pool is no larger than the CPUs anyway: this run may use "
               f"{available_cpus()}" if processes > MAX_PROCESSES
               else "at least one process solves the samples")
        raise CaseFileError(f"--processes {processes} is outside the valid range [1, "
                            f"{MAX_PROCESSES}] ({why})")
    if timeout is not None:
        if not scheduler:
            raise CaseFileError("--connect-timeout is the wait for --scheduler: give "
                                "--scheduler tcp://HOST:PORT too")
        if not (math.isfinite(timeout) and 0 < timeout <= MAX_CONNECT_TIMEOUT):
            raise CaseFileError(f"--connect-timeout {timeout:g} is outside the valid range "
                                f"(0, {MAX_CONNECT_TIMEOUT:g}] s")
    if scheduler:
        parse_scheduler_address(scheduler)
        if importlib.util.find_spec("distributed") is None:
            raise CaseFileError("--scheduler needs dask.distributed: pip install "
                                "'trackcalc[cluster]'")


def pool_size(requested: int, models, samples: int) -> tuple[int, str | None]:
    """The processes worth starting for ``samples`` of ``models``, and why, if fewer.

    At most the CPUs this run may use, and at most the pieces the work can be
    cut into: a sample each for the rigid and flexible models, a block of
    :data:`~trackcalc.models.batch.FLAT_CHUNK` samples for the uniform and
    trapezoidal models (solved together, vectorised).  Returns ``(processes,
    reason)``, the reason None when all ``requested`` are used.

    Examples
    --------
    >>> workers, why = pool_size(100, ["uniform"], 16)
    >>> workers, why[:41]
    (1, '16 samples of uniform are 1 block of work')
    """
    cpus = available_cpus()
    pieces = max(samples if m not in FLAT_MODELS else -(-samples // FLAT_CHUNK)
                 for m in models)
    if requested <= min(cpus, pieces):
        return requested, None
    if pieces <= cpus:
        flat = all(m in FLAT_MODELS for m in models)
        what = (f"{pieces} block{'s' if pieces > 1 else ''} of work (the uniform and "
                f"trapezoidal models solve {FLAT_CHUNK} samples at once)" if flat
                else f"{pieces} piece{'s' if pieces > 1 else ''} of work")
        return pieces, f"{samples} samples of {', '.join(models)} are {what}"
    return cpus, f"this run may use {cpus} CPU{'s' if cpus > 1 else ''}"


def open_executor(args, models, samples: int):
    """``(executor, close)`` for ``args``: None (here), a bounded pool or a dask client."""
    if args.processes is not None:
        workers, why = pool_size(args.processes, models, samples)
        if why:
            say(f"trackcalc: --processes {args.processes}: "
                f"{'1 process, no pool' if workers == 1 else f'{workers} processes'}, as "
                f"{why}", file=sys.stderr)
        if workers == 1:
            return None, lambda: None
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=workers)
        return pool, pool.shutdown
    if args.scheduler:
        client = connect_scheduler(args.scheduler, connect_timeout(args))
        return client.get_executor(), client.close
    return None, lambda: None


def connect_timeout(args) -> float:
    """``--connect-timeout``, or :data:`DEFAULT_CONNECT_TIMEOUT` [s]."""
    timeout = getattr(args, "connect_timeout", None)
    return DEFAULT_CONNECT_TIMEOUT if timeout is None else float(timeout)


def probe_scheduler(address: str, timeout: float = DEFAULT_CONNECT_TIMEOUT) -> None:
    """Check, within ``timeout`` s, that a dask scheduler answers at ``address``; else one line.

    A plain TCP connection (a closed port is refused at once, not after
    dask's retries), then dask's handshake (``distributed.comm.connect``)
    under ``asyncio.wait_for``, so that a listener that accepts and never
    answers, or answers in another protocol, is given up cleanly; both
    closed again.  ``run --samples --scheduler`` probes before any work, so
    that a wrong address is said before the table, not after it.
    """
    host, port = parse_scheduler_address(address)
    deadline = time.monotonic() + timeout
    _within(lambda: _probe(address, host, port, deadline, timeout), address, timeout)


def connect_scheduler(address: str, timeout: float = DEFAULT_CONNECT_TIMEOUT):
    """A dask.distributed ``Client`` of the scheduler at ``address``, within ``timeout`` s.

    The probe of :func:`probe_scheduler`, then the client, all within the
    one ``timeout``.  Every failure is a
    :class:`~trackcalc.core.errors.CaseFileError` of one line.
    """
    host, port = parse_scheduler_address(address)
    deadline = time.monotonic() + timeout

    def connect():
        from distributed import Client  # an optional extra: imported only when asked for

        _probe(address, host, port, deadline, timeout)
        try:
            return Client(address, timeout=max(0.01, deadline - time.monotonic()))
        except Exception as exc:
            raise CaseFileError(f"the dask client could not start ({type(exc).__name__}: "
                                f"{_one_line(exc)})") from None

    return _within(connect, address, timeout, cleanup=lambda client: client.close())


def _within(work, address, timeout, cleanup=None):
    """``work()`` in a thread, waited for no longer than ``timeout`` (and a second).

    So that nothing inside dask can keep the command waiting: a result that
    comes after the caller gave up is cleaned up (``cleanup(result)``).
    Errors become one line naming ``--scheduler ADDRESS``.
    """
    where = f"--scheduler {address}"
    state: dict = {"abandoned": False}
    lock = threading.Lock()

    def attempt():
        try:
            result = work()
        except BaseException as exc:  # handed to the caller, which says it in one line
            state["error"] = exc
            return
        with lock:
            if state["abandoned"]:  # the caller gave up: leave nothing open
                if cleanup is not None:
                    cleanup(result)
            else:
                state["result"] = result

    thread = threading.Thread(target=attempt, name="trackcalc-connect", daemon=True)
    thread.start()
    thread.join(timeout + 1.0)
    with lock:
        if thread.is_alive():
            state["abandoned"] = True
            raise CaseFileError(f"{where}: no dask scheduler answered within {timeout:g} s "
                                "(--connect-timeout)")
    if "error" in state:
        exc = state["error"]
        if isinstance(exc, CaseFileError):
            raise CaseFileError(f"{where}: {exc}")
        raise CaseFileError(f"{where}: cannot connect ({type(exc).__name__}: "
                            f"{_one_line(exc)})")
    return state["result"]


def _one_line(exc) -> str:
    text = " ".join(str(exc).split())
    return text[:200] + ("..." if len(text) > 200 else "")


def _probe(address, host, port, deadline, timeout) -> None:
    """A TCP connection and dask's handshake, each closed again; a CaseFileError says which."""
    import asyncio  # with dask only: the command line's start-up does without it

    from distributed.comm import connect  # an optional extra: imported only when asked for

    try:
        sock = socket.create_connection((host, port),
                                        timeout=max(0.01, deadline - time.monotonic()))
    except socket.gaierror:
        raise CaseFileError(f"unknown host {host!r}") from None
    except ConnectionRefusedError:
        raise CaseFileError("nothing listens there (connection refused): start the scheduler "
                            "(dask scheduler) or check the address") from None
    except TimeoutError:
        raise CaseFileError(f"no connection within {timeout:g} s (--connect-timeout)") \
            from None
    except OSError as exc:
        raise CaseFileError(f"cannot reach it ({exc.strerror or exc})") from None
    sock.close()

    async def handshake():
        left = max(0.01, deadline - time.monotonic())
        comm = await asyncio.wait_for(connect(address, timeout=left), left)
        await comm.close()

    try:
        asyncio.run(handshake())
    except TimeoutError:
        raise CaseFileError(f"the connection was accepted but no dask scheduler answered "
                            f"within {timeout:g} s (--connect-timeout); is something else "
                            "listening there? (a scheduler listens on 8786 by default, its "
                            "dashboard, http, on 8787)") from None
    except Exception as exc:
        raise CaseFileError("something answers there, but not as a dask scheduler (a web "
                            "server? its reply is not dask's protocol: "
                            f"{type(exc).__name__}: {_one_line(exc)})") from None
