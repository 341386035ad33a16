"""What a long ``run --samples`` says while it works: an estimate, a progress line, the times.

:class:`SampleProgress` is the ``progress(model, done, total)`` callback of
:func:`~trackcalc.analysis.uncertainty.monte_carlo`.  On stderr, per model:

- after the model's first chunk (:func:`~trackcalc.analysis.uncertainty.monte_carlo_chunks`
  makes it small for the rigid and flexible models), when the extrapolated
  time reaches ``after_s``: ``about 150 s for 2000 samples of flexible (from
  the first 20 in 1.5 s)``, before the long part;
- while it runs: on a terminal one line redrawn in place, ``flexible:
  1200/2000 samples (60 %), 1 min 30 s, about 60 s left``; to a file or a pipe
  (a log) the same as plain lines, one every ``every_s`` at most;
- when it is done, always: ``flexible: 2000 samples in 2 min 31 s (75.5 ms a sample)``.

A few lines of code rather than tqdm, which is not a dependency: tqdm's bar
would give the live line, but not the estimate from the first chunk, the
plain lines of a log at a stated interval, or the times per model at the
end, which are the point here.  The standard library only.
"""

from __future__ import annotations

import sys
import time

from .console import flush, is_terminal, say

__all__ = ["SampleProgress", "duration_text"]


def duration_text(seconds: float) -> str:
    """A duration as a person reads it: ``0.42 s``, ``12 s``, ``2 min 31 s``, ``1 h 05 min``.

    Examples
    --------
    >>> [duration_text(s) for s in (0.042, 4.2, 12.3, 151, 3900)]
    ['0.04 s', '4.2 s', '12 s', '2 min 31 s', '1 h 05 min']
    """
    s = max(0.0, float(seconds))
    if s < 1:
        return f"{s:.2f} s"
    if s < 10:
        return f"{s:.1f} s"
    if s < 100:
        return f"{s:.0f} s"
    s = round(s)
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


class SampleProgress:
    """The ``progress(model, done, total)`` of ``run --samples``: estimate, progress, times.

    Parameters
    ----------
    stream : file, optional
        where to write (default ``sys.stderr`` at each call) [-]
    after_s : float, optional
        a model whose estimate is shorter than this gets no estimate and no
        progress line, only its time at the end [s]
    every_s : float, optional
        the least time between two plain progress lines to a file or pipe [s]
    clock : callable, optional
        the clock (``time.perf_counter``) [s]
    """

    def __init__(self, stream=None, after_s: float = 2.0, every_s: float = 10.0,
                 clock=time.perf_counter):
        self._stream = stream
        self.after_s, self.every_s, self.clock = after_s, every_s, clock
        self.times: dict = {}  # model -> (samples, seconds), filled as each model ends
        self._model = None
        self._drawn = 0  # characters of the live line now on the terminal

    @property
    def stream(self):
        """Where the lines go: the stream given, else ``sys.stderr`` at the time of writing."""
        return sys.stderr if self._stream is None else self._stream

    def __call__(self, model: str, done: int, total: int) -> None:
        now = self.clock()
        if done == 0 or model != self._model:  # a model starts
            self._model, self._start, self._last = model, now, now
            self._long = None  # not yet known whether this model is a long one
            if done == 0:
                return
        elapsed = now - self._start
        if self._long is None:  # the first chunk: extrapolate
            estimate = elapsed / done * total
            self._long = estimate >= self.after_s and done < total
            if self._long:
                self._line(f"about {duration_text(estimate)} for {total} samples of {model} "
                           f"(from the first {done} in {duration_text(elapsed)})")
        if done >= total:
            self.times[model] = (total, elapsed)
            per = elapsed / total if total else 0.0
            per = f"{1e6 * per:.3g} µs" if per < 1e-3 else f"{1e3 * per:.3g} ms"
            self._line(f"{model}: {total} samples in {duration_text(elapsed)} ({per} a sample)")
            return
        if not self._long:
            return
        left = elapsed / done * (total - done)
        text = (f"{model}: {done}/{total} samples ({100 * done / total:.0f} %), "
                f"{duration_text(elapsed)}, about {duration_text(left)} left")
        if is_terminal(self.stream):
            self._live(text)
        elif now - self._last >= self.every_s:
            self._line(text)
            self._last = now

    def close(self) -> None:
        """End a live line that is still drawn (an interrupted run)."""
        if self._drawn:
            say(file=self.stream)
            self._drawn = 0
            flush(self.stream)

    def _live(self, text: str) -> None:
        """``text`` over the line drawn before, padded to cover what was longer."""
        say("\r" + text.ljust(self._drawn), end="", file=self.stream)
        self._drawn = len(text)
        flush(self.stream)

    def _line(self, text: str) -> None:
        """``text`` as a line of its own, over a live line if one is drawn."""
        if self._drawn:
            say("\r" + text.ljust(self._drawn), file=self.stream)
            self._drawn = 0
        else:
            say(text, file=self.stream)
        flush(self.stream)
