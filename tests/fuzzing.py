"""The fuzzer's harness (tests/package/test_fuzz.py): each case bounded in time, its outcome
told apart and tallied, the failures kept with their reproducers.

An outcome is fine (results, or a refusal in one line), a traceback (any other exception,
a numpy RuntimeWarning included), a hang (past the case's bound, a SIGALRM in this
process) or a silent wrong answer (the case's own check says why).  Cases known to fail
on this branch and fixed on another are counted apart, by the patterns given to
:class:`Tally`.
"""

from __future__ import annotations

import collections
import contextlib
import re
import signal
import warnings

import pytest

from trackcalc import PlausibilityWarning, TrackcalcError
from trackcalc.fitting import FitWarning

__all__ = ["CASE_BOUND_S", "Hang", "bounded", "Tally", "one_line_error"]

#: Longest a case may take before it counts as a hang [s].
CASE_BOUND_S = 20.0


class Hang(BaseException):
    """A case ran past its bound (a BaseException, so that no ``except Exception`` eats it)."""


@contextlib.contextmanager
def bounded(seconds=CASE_BOUND_S):
    """Raise :class:`Hang` in this thread after ``seconds``."""

    def alarm(signum, frame):
        raise Hang

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class Tally:
    """The cases of the fuzz tests, their outcomes and the failures with their reproducers."""

    KINDS = ("tracebacks", "hangs", "silent wrong answers")

    def __init__(self, expected=()):
        self.known = list(expected)  # (group, pattern of the case's name, whose item)
        self.cases = 0
        self.counts = collections.Counter()
        self.expected = collections.Counter()
        self.failures = []  # (group, name, kind, detail)

    def expected_for(self, group, name):
        for g, pattern, owner in self.known:
            if g == group and re.search(pattern, name):
                return owner
        return None

    def record(self, group, name, kind, detail):
        owner = self.expected_for(group, name)
        if owner:
            self.expected[owner] += 1
        else:
            self.counts[kind] += 1
            self.failures.append((group, name, kind, detail))

    def run(self, group, name, call, bound=CASE_BOUND_S):
        """``call()`` bounded in time, RuntimeWarnings made errors; it returns None (fine)
        or the reason of a silent wrong answer; any exception but a one-line TrackcalcError
        is a traceback (a one-line TrackcalcError is a refusal, and fine)."""
        self.cases += 1
        try:
            with bounded(bound), warnings.catch_warnings():
                warnings.simplefilter("error", RuntimeWarning)
                warnings.simplefilter("ignore", FitWarning)
                warnings.simplefilter("ignore", PlausibilityWarning)
                wrong = call()
        except Hang:
            self.record(group, name, "hangs", f"past {bound:g} s")
            return
        except TrackcalcError as exc:
            if "\n" in str(exc):
                self.record(group, name, "tracebacks", f"a message of several lines: {exc}")
            return
        except Exception as exc:  # noqa: BLE001 - the reproducer is the point
            self.record(group, name, "tracebacks", f"{type(exc).__name__}: {exc}")
            return
        if wrong:
            self.record(group, name, "silent wrong answers", wrong)

    def check(self, group):
        """Fail with every failure of ``group`` and its reproducer."""
        mine = [f for f in self.failures if f[0] == group]
        if mine:
            lines = [f"{kind}: {name}\n    {detail}" for _, name, kind, detail in mine[:25]]
            pytest.fail(f"{len(mine)} {group} case(s) failed:\n" + "\n".join(lines))

    def summary(self):
        text = (f"fuzz: {self.cases} cases, {self.counts['tracebacks']} tracebacks, "
                f"{self.counts['hangs']} hangs, {self.counts['silent wrong answers']} silent "
                "wrong answers")
        if self.expected:
            text += (f" ({sum(self.expected.values())} expected on this branch, fixed on "
                     "others: " + "; ".join(f"{n} x {o}" for o, n in self.expected.items())
                     + ")")
        return text




def one_line_error(exc, *must_name):
    """None if ``exc``'s message is one line naming each of ``must_name``, else the reason."""
    msg = str(exc)
    if "\n" in msg:
        return f"a message of several lines: {msg!r}"
    missing = [str(n) for n in must_name if str(n) not in msg]
    return f"the message does not name {missing}: {msg}" if missing else None
