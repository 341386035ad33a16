"""Benchmark: many parameter sets at once through ``trackcalc.models.batch.batch_sweep``.

Run from the repository root::

    PYTHONPATH=. /tmp/venv/bin/python bench/bench_batch.py [--trap-sets 10000] [--flex-sets 1000]
        [--slips 61] [--workers 2] [--repeats 3] [--ref-slips 61] [--profile]

Issue 12's goals on a 2-core machine: the trapezoidal model for 10,000 sets
x 61 slips in at most 3 s, the flexible model for 1,000 sets x 61 slips in
at most 30 s.  The sets are a Monte Carlo sample around the default case
(K, c_a, delta, n, k_phi normal with a few per cent of spread, seeded).
Each model is timed serially and with a ``ProcessPoolExecutor`` of
``--workers`` processes (its start-up included: a fresh pool each repeat).

The per-slip ratio: the trapezoidal batch's time per (set, slip) point
against the brentq + quad reference of ``bench/bench_sweep.py`` (its
``Reference`` class, imported, not copied) for the default case at
``--ref-slips`` slips; the reference's drawbar pull is compared with the
batch's first set (the default case itself) too.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import trackcalc
from trackcalc.models.batch import batch_sweep

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_sweep import Reference, best_of  # noqa: E402  (the brentq + quad reference)

NAMES = ["soil.K", "soil.c_a", "soil.delta", "soil.n", "soil.k_phi"]


def sample(case, n, seed=12):
    """n sets around the case: the case itself first, then normal draws."""
    s = case.soil
    rng = np.random.default_rng(seed)
    mean = np.array([s.K, s.c_a, s.delta, s.n, s.k_phi])
    sd = mean * np.array([0.12, 0.10, 0.05, 0.05, 0.10])
    values = mean + sd * rng.standard_normal((n, mean.size))
    values[0] = mean
    return values


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trap-sets", type=int, default=10_000)
    ap.add_argument("--flex-sets", type=int, default=1_000)
    ap.add_argument("--slips", type=int, default=61)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ref-slips", type=int, default=61)
    ap.add_argument("--profile", action="store_true",
                    help="cProfile of the serial trapezoidal batch")
    args = ap.parse_args(argv)

    case = trackcalc.default_case()
    slip = np.linspace(case.run.slip_start, case.run.slip_stop, args.slips)
    print(f"trackcalc {trackcalc.__version__}, numpy {np.__version__}, Python "
          f"{sys.version.split()[0]}; {args.slips} slips from {slip[0]:g} to {slip[-1]:g}; "
          f"keys {', '.join(NAMES)}")

    results = {}
    for model, n, goal in (("trapezoidal", args.trap_sets, 3.0),
                           ("flexible", args.flex_sets, 30.0)):
        if n <= 0:
            continue
        values = sample(case, n)
        reps = args.repeats if model == "trapezoidal" else 1
        t_ser, b = best_of(lambda m=model, v=values: batch_sweep(case, m, NAMES, v, slip), reps)

        def pooled(m=model, v=values):
            with ProcessPoolExecutor(args.workers) as pool:
                return batch_sweep(case, m, NAMES, v, slip, executor=pool)

        t_par, bp = best_of(pooled, reps)
        same = all(np.array_equal(b.columns[c], bp.columns[c], equal_nan=True)
                   for c in b.columns) and b.errors == bp.errors
        results[model] = (t_ser, b)
        print(f"{model}: {n} sets x {slip.size} slips, {int(b.ok.sum())} solved")
        print(f"  serial:            {t_ser:8.3f} s  ({t_ser / n * 1e3:.3f} ms a set)")
        print(f"  {args.workers} processes:       {t_par:8.3f} s  (pool start-up included); "
              f"bit-identical to serial: {same}")
        best = min(t_ser, t_par)
        print(f"  goal <= {goal:g} s: {'met' if best <= goal else 'NOT met'} ({best:.2f} s)")

    if "trapezoidal" in results:
        t_ser, b = results["trapezoidal"]
        ref = Reference(case)
        ri = np.linspace(case.run.slip_start, case.run.slip_stop, args.ref_slips)
        nt = case.vehicle.tracks
        t_ref, pull = best_of(lambda: nt * np.array([ref.trapezoidal(float(i)) for i in ri]),
                            args.repeats)
        per_ref = t_ref / ri.size
        per_pkg = t_ser / (b.values.shape[0] * slip.size)
        print(f"per slip: reference (brentq + quad, {ri.size} slips) {per_ref * 1e6:.1f} us, "
              f"trapezoidal batch {per_pkg * 1e6:.3f} us: {per_ref / per_pkg:.0f}x "
              f"(goal >= 50x)")
        mine = batch_sweep(case, "trapezoidal", NAMES, b.values[:1], ri)
        got = mine.columns["drawbar_pull_N"][0]
        print(f"  largest drawbar-pull difference to the reference: "
              f"{np.max(np.abs(got - pull) / np.maximum(np.abs(pull), 1e-300)):.1e} relative")

    if args.profile:
        values = sample(case, args.trap_sets)
        prof = cProfile.Profile()
        prof.enable()
        batch_sweep(case, "trapezoidal", NAMES, values, slip)
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(20)


if __name__ == "__main__":
    main()
