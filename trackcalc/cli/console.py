"""What the command line prints: lines that survive a reader gone away, warnings on one line.

:func:`say` is ``print`` for a pipe that ``head`` may close, :func:`flush`
empties a stream the same way, :func:`is_terminal` tells a terminal from a
file or a pipe, :func:`print_warnings` turns caught warnings into
``trackcalc: warning: ...`` lines.  The standard library only: the parser
and ``--help`` use it, and they load nothing heavy (start-up time).
"""

from __future__ import annotations

import os
import sys
import warnings

__all__ = ["say", "flush", "is_terminal", "print_warnings"]


def say(*args, file=None, **kwargs) -> None:
    """``print``, except that a reader gone away silences the stream instead of failing.

    ``trackcalc run | head`` closes the pipe after ten lines; the next write
    raises BrokenPipeError.  The stream's file descriptor is then pointed at
    the null device (the recipe of the Python documentation, "Note on
    SIGPIPE"), so that later writes and the flush at exit succeed quietly,
    and the command carries on.
    """
    stream = sys.stdout if file is None else file
    try:
        print(*args, file=stream, **kwargs)
    except BrokenPipeError:
        _to_devnull(stream)


def flush(stream) -> None:
    """Flush ``stream``; a reader gone away silences it, as in :func:`say`."""
    try:
        stream.flush()
    except BrokenPipeError:
        _to_devnull(stream)
    except (AttributeError, ValueError):  # a replaced or closed stream: nothing to flush
        pass


def _to_devnull(stream) -> None:
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):  # not a file (a test's StringIO)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)


def is_terminal(stream) -> bool:
    """True when ``stream`` is a terminal, not a file, a pipe or a test's buffer."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def print_warnings(caught, category):
    """Warnings of ``category`` as one line each on stderr; the others passed on as they were."""
    for w in caught:
        if issubclass(w.category, category):
            say(f"trackcalc: warning: {w.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)
