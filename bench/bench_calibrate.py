"""Benchmark: calibrating three case keys to 35,000 measured traction points.

Run from the repository root::

    /tmp/venv/bin/python bench/bench_calibrate.py [--points 35000] [--models trapezoidal,flexible]

Issue 11's goals on this machine: three parameters of the trapezoidal model
in at most 10 s, of the flexible model in at most 120 s.  The records are
made by :func:`trackcalc.analysis.synthetic.synthetic_traction` from the
default case with K = 40 mm, c_a = 3.0 kPa and internal_loss = 0.05 (the
default case has 25 mm, 2.69 kPa and 0.03) with the model being timed, slips
uniform in [0.5 %, 50 %],
noise 300 N on the drawbar pull and 200 N on the tractive effort, at two
loads (24 and 30 kN, half the points each), written to a CSV with 1 % NaN
drawbar pulls and 2 % negative slips, as a field logger gives them.

Each model is timed twice: ``calibrate_traction`` in-process from the
records already read (the calibration itself), and ``trackcalc
fit-traction`` end to end in a fresh process (start-up, reading the CSV,
the calibration, both comparisons and the printed report).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

import trackcalc
from trackcalc.analysis import calibrate_traction
from trackcalc.analysis.synthetic import synthetic_traction
from trackcalc.fitting import FitWarning
from trackcalc.iotools.casefile import default_case_text
from trackcalc.iotools.traction import read_traction_records
from trackcalc.reports import fieldbook

TRUTH = {"soil__K": "40 mm", "soil__c_a": "3.0 kPa", "track__internal_loss": 0.05}
FREE = "K,c_a,internal_loss"


def make_file(path: Path, n: int, seed: int = 11, model: str = "trapezoidal") -> None:
    """Write ``n`` synthetic points of ``model`` with NaNs and negative slips to ``path``."""
    rng = np.random.default_rng(seed)
    truth = trackcalc.default_case().replace(**TRUTH)
    frames = []
    for k, w in enumerate((24e3, 30e3)):
        slip = rng.uniform(0.005, 0.5, n // 2 + (n % 2 if k == 0 else 0))
        frames.append(synthetic_traction(truth.replace(vehicle__weight=w), model, slip,
                                         seed=seed + k, test=f"load{k + 1}"))
    df = pd.concat(frames, ignore_index=True)
    lost = rng.random(len(df)) < 0.01
    df.loc[lost, "drawbar_pull_N"] = np.nan
    braking = rng.random(len(df)) < 0.02
    df.loc[braking, "slip"] = -rng.uniform(0.001, 0.03, int(braking.sum()))
    df.to_csv(path, index=False, float_format="%.6g")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=35_000)
    ap.add_argument("--models", default="trapezoidal,flexible")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "field.csv"
        case_path = Path(tmp) / "case.toml"
        case_path.write_text(default_case_text(), encoding="utf-8")
        for model in args.models.split(","):
            make_file(path, args.points, model=model)  # records of the model itself
            t0 = time.perf_counter()
            rec = read_traction_records(path)
            t_read = time.perf_counter() - t0
            print(f"{model}: {args.points} points read in {t_read:.2f} s; "
                  f"{rec.report().splitlines()[0].split(': ', 1)[1]}")
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", FitWarning)
                fit = calibrate_traction(trackcalc.default_case(), rec, model, FREE)
            t_fit = time.perf_counter() - t0
            t0 = time.perf_counter()
            fieldbook.write_comparison_workbook(Path(tmp) / "fieldbook.xlsx", fit.calibrated)
            t_book = time.perf_counter() - t0
            print(f"{model}: the comparison workbook of {args.points} points written in "
                  f"{t_book:.2f} s")
            est = ", ".join(f"{k} = {v:.5g}" for k, v in fit.estimates().items())
            print(f"{model}: calibrate_traction {t_fit:.2f} s ({est}; {fit.notes[0]})")
            t0 = time.perf_counter()
            run = subprocess.run([sys.executable, "-m", "trackcalc.cli", "fit-traction",
                                  str(case_path), str(path), "--model", model, "--free", FREE],
                                 capture_output=True, text=True)
            t_cli = time.perf_counter() - t0
            status = "ok" if run.returncode == 0 else f"exit {run.returncode}: {run.stderr}"
            print(f"{model}: trackcalc fit-traction end to end {t_cli:.2f} s ({status})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
