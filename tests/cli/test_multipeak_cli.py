"""The multi-peak model on the command line: run, compare, fit-traction, [run] models."""

from __future__ import annotations

import pandas as pd
import pytest

import trackcalc
from trackcalc.cli import main
from trackcalc.iotools.datafiles import data_file


def test_run_with_the_model_and_road_wheels_from_the_case_file(tmp_path, case_file):
    path = case_file([("road_wheels = 2 ", "road_wheels = 5 "),
                      ('models = ["uniform", "trapezoidal", "rigid", "flexible"]',
                       'models = ["uniform", "multipeak"]')])
    out = tmp_path / "r.csv"
    assert main(["run", str(path), "--slip", "0.1:0.3:3", "-o", str(out)]) == 0
    df = pd.read_csv(out)
    assert list(dict.fromkeys(df.model)) == ["uniform", "multipeak"]
    ref = trackcalc.sweep(trackcalc.load_case(path), "multipeak", [0.1, 0.2, 0.3])
    got = df[df.model == "multipeak"].drawbar_pull_N.to_numpy()
    # the CSV holds 10 significant digits
    assert got == pytest.approx(ref.drawbar_pull_N.to_numpy(), rel=1e-9)


def test_model_option_compare_and_fit_traction(tmp_path, capsys):
    case = tmp_path / "case.toml"
    assert main(["init", str(case)]) == 0
    records = str(data_file("sample_traction.csv"))
    assert main(["run", "--model", "multipeak", "--slip", "0.2:0.2:1"]) == 0
    assert "multipeak" in capsys.readouterr().out
    assert main(["compare", str(case), records, "--model", "uniform,multipeak"]) == 0
    out = capsys.readouterr().out
    assert "multipeak    drawbar pull" in out and "uniform      drawbar pull" in out
    assert main(["fit-traction", str(case), records, "--model", "multipeak", "--free", "K"]) == 0
    assert "after calibration" in capsys.readouterr().out.lower()
    assert main(["sensitivity", str(case), "--model", "multipeak", "--slip", "0.2"]) == 0
