"""Benchmark: ``trackcalc run --samples`` end to end, start-up included.

Run from the repository root::

    /tmp/venv/bin/python bench/bench_samples.py [--processes 2]
    /tmp/venv/bin/python bench/bench_samples.py --readme [--processes 2]

Issue 12's goals on this machine: the trapezoidal model, 10,000 samples x 61
slips, in at most 6 s; the flexible model, 1,000 samples x 61 slips, in at
most 40 s, each through ``trackcalc run CASE --samples N`` in a fresh
process (start-up, reading the case, the samples, the delta method beside
them, the printed bands and a bands CSV).  The case is the default case
with standard deviations on c_a, delta and K (correlated, as a shear fit
gives them) and on k_phi.

``--readme`` times the README's own line instead (issue 17): ``trackcalc run
CASE --samples 2000 -o bands.xlsx``, the four models at the case's 25 slips,
and prints each model's time as the command reports it on stderr.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from trackcalc.iotools.soiltoml import case_text

UNCERTAIN = """
[soil]
name = "Table 4.1 soil, 21.6 % water content, with uncertainty"
n = 0.7
k_c = "5.27 kN/m^(n+1)"
c = "2.59 kPa"
phi = "31.1 deg"
c_a = { value = "2.69 kPa", sd = "0.2 kPa" }
delta = { value = "29.9 deg", sd = "1.0 deg" }
K = { value = "25 mm", sd = "3 mm" }
k_phi = { value = "1515.04 kN/m^(n+2)", sd = "100 kN/m^(n+2)" }

[correlation]
"soil.c_a, soil.delta" = -0.9
"""


def uncertain_case_text() -> str:
    """The default case with the [soil] table above (values with their sd) in place."""
    return case_text(UNCERTAIN.strip() + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--processes", type=int, default=None)
    ap.add_argument("--readme", action="store_true",
                    help="the README's line: four models, 2000 samples, -o bands.xlsx")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "uncertain.toml"
        case.write_text(uncertain_case_text(), encoding="utf-8")
        if args.readme:
            cmd = [sys.executable, "-m", "trackcalc.cli", "run", str(case), "--samples", "2000",
                   "-o", str(Path(tmp) / "bands.xlsx")]
            if args.processes:
                cmd += ["--processes", str(args.processes)]
            t0 = time.perf_counter()
            run = subprocess.run(cmd, capture_output=True, text=True)
            dt = time.perf_counter() - t0
            for line in run.stderr.splitlines():
                print("  " + line)
            status = "ok" if run.returncode == 0 else f"exit {run.returncode}"
            print(f"four models: 2000 samples x 25 slips, -o bands.xlsx, end to end {dt:.1f} s "
                  f"({status}{', --processes ' + str(args.processes) if args.processes else ''})")
            return 0
        for model, n in (("trapezoidal", 10_000), ("flexible", 1_000)):
            cmd = [sys.executable, "-m", "trackcalc.cli", "run", str(case), "--model", model,
                   "--slip", "0:0.6:61", "--samples", str(n), "-o", str(Path(tmp) / "b.csv")]
            if args.processes:
                cmd += ["--processes", str(args.processes)]
            t0 = time.perf_counter()
            run = subprocess.run(cmd, capture_output=True, text=True)
            dt = time.perf_counter() - t0
            status = "ok" if run.returncode == 0 else f"exit {run.returncode}: {run.stderr}"
            print(f"{model}: {n} samples x 61 slips, end to end {dt:.2f} s ({status})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
