"""``run --samples`` progress: the estimate before the long part, the line, the times (issue 17).

The clock is given, so that every line is known exactly: no timing in the tests.
"""

from __future__ import annotations

import io

from trackcalc.cli.progress import SampleProgress, duration_text


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


class Terminal(io.StringIO):
    def isatty(self):
        return True


def feed(progress, clock, calls):
    for t, model, done, total in calls:
        clock.t = 100.0 + t
        progress(model, done, total)


# a long flexible run and a short uniform one: (seconds from the start, model, done, total)
CALLS = [(0.0, "uniform", 0, 2000), (0.1, "uniform", 100, 2000), (0.4, "uniform", 2000, 2000),
         (0.4, "flexible", 0, 2000), (1.9, "flexible", 20, 2000),
         (6.4, "flexible", 100, 2000), (12.4, "flexible", 200, 2000),
         (16.4, "flexible", 300, 2000), (150.4, "flexible", 2000, 2000)]


def test_to_a_log_an_estimate_plain_lines_at_most_every_10_s_and_the_times():
    clock, out = Clock(), io.StringIO()
    p = SampleProgress(stream=out, clock=clock)
    feed(p, clock, CALLS)
    p.close()
    assert out.getvalue().splitlines() == [
        "uniform: 2000 samples in 0.40 s (200 µs a sample)",
        "about 2 min 30 s for 2000 samples of flexible (from the first 20 in 1.5 s)",
        "flexible: 200/2000 samples (10 %), 12 s, about 1 min 48 s left",
        "flexible: 2000 samples in 2 min 30 s (75 ms a sample)",
    ]
    assert set(p.times) == {"uniform", "flexible"}
    assert p.times["uniform"][0] == p.times["flexible"][0] == 2000
    # differences of the clock's floats: to round-off
    assert abs(p.times["uniform"][1] - 0.4) < 1e-9 and abs(p.times["flexible"][1] - 150) < 1e-9


def test_on_a_terminal_one_line_redrawn_in_place():
    clock, out = Clock(), Terminal()
    p = SampleProgress(stream=out, clock=clock)
    feed(p, clock, CALLS[3:8])  # flexible, interrupted after 300 samples
    text = out.getvalue()
    assert text.startswith("about 2 min 30 s for 2000 samples of flexible (from the first 20 "
                           "in 1.5 s)\n")
    live = text.split("\n", 1)[1]
    assert live.count("\r") == 4 and "\n" not in live  # each chunk over the last
    assert live.startswith("\rflexible: 20/2000 samples (1 %), 1.5 s, about 2 min 28 s left")
    assert live.endswith("\rflexible: 300/2000 samples (15 %), 16 s, about 91 s left      ")
    p.close()  # interrupted: the drawn line is ended
    assert out.getvalue().endswith("left      \n")
    p.close()  # twice: nothing more
    assert out.getvalue().endswith("left      \n")


def test_on_a_terminal_the_time_replaces_the_progress_line_covering_it():
    clock, out = Clock(), Terminal()
    p = SampleProgress(stream=out, clock=clock)
    feed(p, clock, CALLS[3:])
    last = out.getvalue().split("\r")[-1]
    assert last.startswith("flexible: 2000 samples in 2 min 30 s (75 ms a sample)")
    assert last.endswith("\n") and len(last.rstrip("\n")) >= len(
        "flexible: 300/2000 samples (15 %), 16 s, about 91 s left")  # padded over it
    p.close()
    assert out.getvalue().endswith("\n") and not out.getvalue().endswith("\n\n")


def test_a_quick_model_gets_only_its_time():
    clock, out = Clock(), Terminal()
    p = SampleProgress(stream=out, clock=clock)
    feed(p, clock, CALLS[:3])
    assert out.getvalue() == "uniform: 2000 samples in 0.40 s (200 µs a sample)\n"


def test_durations():
    assert [duration_text(s) for s in (-1.0, 0.0, 0.042, 0.994, 1.0, 9.94, 10.0, 99.4, 100.0,
                                       3599.4, 3600, 7322)] \
        == ["0.00 s", "0.00 s", "0.04 s", "0.99 s", "1.0 s", "9.9 s", "10 s", "99 s",
            "1 min 40 s", "59 min 59 s", "1 h 00 min", "2 h 02 min"]
