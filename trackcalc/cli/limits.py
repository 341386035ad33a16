"""The counts a command accepts: samples, seeds, and the memory they would take.

A count typed on the command line is bounded by what the machine can do
before any work starts, and refused with one line that gives the limit and
why: ``run --samples`` at most :data:`MAX_SAMPLES`, ``sensitivity --samples``
at most :data:`MAX_SOBOL_SAMPLES`, each also within :func:`memory_budget`
(half the machine's memory) by an estimate from the counts (samples, models,
slips, keys); a seed is a whole number >= 0 (numpy's generators take no
other).
"""

from __future__ import annotations

import os

from ..core.errors import CaseFileError

__all__ = ["MAX_SAMPLES", "MIN_SAMPLES", "MAX_SOBOL_SAMPLES", "physical_memory",
           "memory_budget", "check_seed", "check_memory", "size_text", "round_down"]

#: The most samples of ``run --samples`` [-]: at a million the Monte Carlo error of a
#: band's sd is 0.07 % of it (1/sqrt(2N)), far below what a plot or a table shows, and
#: the rigid and flexible models would take hours.
MAX_SAMPLES = 1_000_000

#: The fewest samples of ``run --samples`` [-]: one sample has no spread (its sd is
#: NaN, its percentiles are the sample itself).
MIN_SAMPLES = 2

#: The largest Sobol base sample of ``sensitivity --samples`` [-]: 2^16, where the
#: indices' sampling error (about 1/sqrt(N), shown by their bootstrap intervals) is a
#: few thousandths; the model is solved N (keys + 2) times and the bootstrap holds
#: 2 x 999 x N numbers, so a larger N costs minutes and gigabytes for no visible change.
MAX_SOBOL_SAMPLES = 2 ** 16


def physical_memory() -> int | None:
    """The machine's memory [bytes], or None where the system does not say."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):  # not POSIX
        return None


def memory_budget() -> int | None:
    """The most memory a command's estimate may reach: half the machine's [bytes]."""
    total = physical_memory()
    return None if total is None else total // 2


def size_text(nbytes: float) -> str:
    """``1.2 GB``, ``350 MB``: a size in decimal units, two or three digits.

    Examples
    --------
    >>> size_text(1.234e9), size_text(3.5e8), size_text(8.8e13)
    ('1.2 GB', '350 MB', '88 TB')
    """
    for unit, size in (("EB", 1e18), ("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6),
                       ("kB", 1e3)):
        if nbytes >= size:
            v = nbytes / size
            return f"{v:.2g} {unit}" if v < 10 else f"{v:.0f} {unit}"
    return f"{nbytes:.0f} B"


def round_down(n: int) -> int:
    """``n`` rounded down to two significant digits, for a limit a person reads.

    Examples
    --------
    >>> round_down(718890), round_down(64), round_down(7)
    (710000, 64, 7)
    """
    n = int(n)
    if n < 100:
        return n
    step = 10 ** (len(str(n)) - 2)
    return n // step * step


def check_seed(seed, option: str = "--seed") -> None:
    """Refuse a seed numpy's generators do not take: a whole number >= 0."""
    if seed is not None and seed < 0:
        raise CaseFileError(f"{option} {seed} must be a whole number >= 0 (the seed of "
                            "numpy's random generator)")


def check_memory(what: str, estimate: int, fewer: str) -> None:
    """Refuse work whose memory ``estimate`` exceeds :func:`memory_budget`, in one line.

    ``what`` names the work (``--samples 500000 of 4 models at 61 slips``),
    ``fewer`` what to change (``give at most 100000 samples, or fewer models``).
    """
    budget = memory_budget()
    if budget is not None and estimate > budget:
        raise CaseFileError(f"{what} needs about {size_text(estimate)} of memory, more than "
                            f"half of this machine's {size_text(2 * budget)}: {fewer}")
