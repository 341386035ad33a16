"""Benchmark: every model's sweep with and without the drive's limit (issue 18).

Run from the repository root (PYTHONPATH=<tree> to time another tree)::

    python bench/bench_drive.py [--slips 25] [--repeats 5]

Times ``trackcalc.sweep`` of each model (uniform, trapezoidal, rigid,
flexible) on the default case (the drive never limits: the belt's slip costs
nothing) and on a case whose drive limits from about 1 % slip (pretension
1 kN, ``tensioner = "locked"``; on a tree without the tensioner key, the
pretension alone).  Best of ``--repeats`` (``time.perf_counter``).
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

import trackcalc
from trackcalc import default_case, sweep

MODELS = ("uniform", "trapezoidal", "rigid", "flexible")


def limited_case():
    """Pretension 1 kN with the wheel centres locked (the pretension alone on an older tree)."""
    case = default_case().replace(track__pretension="1 kN")
    try:
        return case.replace(track__tensioner="locked")
    except trackcalc.InputError:
        return case


def best(f, repeats):
    """The best time of ``repeats`` calls of ``f`` [s]."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slips", type=int, default=25)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)
    slips = np.linspace(0.0, 0.6, args.slips)
    print(f"trackcalc from {trackcalc.__file__}, {args.slips} slips, best of {args.repeats}")
    for label, case in (("default", default_case()), ("drive-limited", limited_case())):
        for model in MODELS:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sweep(case, model, slips)  # warm caches (nodes, imports)
                t = best(lambda c=case, m=model: sweep(c, m, slips), args.repeats)
            print(f"{label:14s} {model:12s} {1e3 * t:9.2f} ms")


if __name__ == "__main__":
    main()
