"""``trackcalc run --samples``: Monte Carlo bands from a case with uncertain values (issue 12)."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd
import pytest

from trackcalc import cli, load_case
from trackcalc.analysis.uncertainty import monte_carlo
from trackcalc.cli import run as cli_run
from trackcalc.iotools.casefile import default_case_text
from trackcalc.iotools.soiltoml import case_text

SOIL = """[soil]
name = "Table 4.1 soil with uncertainty"
n = 0.7
k_c = "5.27 kN/m^(n+1)"
k_phi = "1515.04 kN/m^(n+2)"
c = "2.59 kPa"
phi = "31.1 deg"
c_a = { value = "2.69 kPa", sd = "0.2 kPa" }
delta = { value = "29.9 deg", interval = ["27.9 deg", "31.9 deg"] }
K = { value = "25 mm", sd = "3 mm" }

[correlation]
"soil.c_a, soil.delta" = -0.9
"""


@pytest.fixture
def case_file(tmp_path):
    path = tmp_path / "uncertain.toml"
    path.write_text(case_text(SOIL), encoding="utf-8")
    return path


def test_run_samples_prints_bands_and_writes_csv_and_workbook(case_file, tmp_path, capsys):
    import openpyxl

    csv, book = tmp_path / "bands.csv", tmp_path / "bands.xlsx"
    code = cli.main(["run", str(case_file), "--model", "uniform,trapezoidal", "--slip",
                     "0:0.4:9", "--samples", "300", "--seed", "7", "-o", str(csv), "-o",
                     str(book)])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "Monte Carlo: 300 samples (seed 7)" in out
    assert "soil.c_a ± 0.2 kPa" in out and "soil.K ± 3 mm" in out
    assert "1st-order sd" in out and "largest drawbar pull [kN]" in out
    df = pd.read_csv(csv, comment="#")
    for col in ("drawbar_pull_N", "tractive_efficiency"):
        for s in ("mean", "sd", "q025", "q500", "q975"):
            assert f"{col}_{s}" in df.columns
    assert len(df) == 2 * 9 and set(df["model"]) == {"uniform", "trapezoidal"}
    # the same seed through the API gives the same numbers
    ref = monte_carlo(load_case(case_file), ["uniform", "trapezoidal"], n=300, seed=7,
                      slip=np.linspace(0, 0.4, 9)).table()
    np.testing.assert_allclose(df["drawbar_pull_N_q975"], ref["drawbar_pull_N_q975"],
                               rtol=1e-9)
    wb = openpyxl.load_workbook(book)
    assert "Bands" in wb.sheetnames and wb.sheetnames[-1] == "About"
    assert wb["Bands chart"]._charts
    wb.close()


def test_samples_need_an_uncertain_case_and_sensible_options(tmp_path, capsys):
    for argv, message in ((["--samples", "10"], "no uncertainty"),
                          (["--samples", "0"], "--samples 0"),
                          (["--samples", "10", "--processes", "0"], "--processes 0"),
                          (["--samples", "10", "--processes", "2", "--scheduler", "x:1"],
                           "give one of them")):
        code = cli.main(["run"] + argv)
        out, err = capsys.readouterr()
        assert code == 2, (argv, err)
        assert message in err and err.count("\n") == 1, (argv, err)


def test_no_uncertainty_is_refused_before_the_table(case_file, tmp_path, run_main):
    """Issue 17: the error came after the whole table was printed; now before any work,
    as a bad -o is, with the case it is about."""
    code, out, err = run_main("run", "--samples", "10")
    assert code == 2 and out == "", out
    assert err == ("trackcalc: error: --samples 10: the built-in case gives no uncertainty: "
                   "write a value as { value = ..., sd = ... } in the case file "
                   "(docs/case-file.md)\n")
    plain = tmp_path / "plain.toml"
    plain.write_text(default_case_text(), encoding="utf-8")
    code, out, err = run_main("run", plain, "--samples", "10", "-o", tmp_path / "b.csv")
    assert code == 2 and out == "" and f"{plain} gives no uncertainty" in err
    assert not (tmp_path / "b.csv").exists()


@pytest.mark.parametrize("argv, message", [
    (["--samples", "1"], "--samples 1 must be a whole number >= 2: one sample has no spread"),
    (["--samples", "-3"], "--samples -3 must be a whole number >= 2"),
    (["--samples", str(10 ** 12)], "is more than 1,000,000, the most run --samples takes"),
    (["--samples", "4", "--seed", "-1"], "--seed -1 must be a whole number >= 0"),
    (["--samples", "4", "--processes", "1000000"],
     "--processes 1000000 is outside the valid range [1, 256]"),
    (["--samples", "4", "--processes", "-2"], "--processes -2 is outside the valid range"),
    (["--samples", "4", "--connect-timeout", "5"], "give --scheduler tcp://HOST:PORT too"),
    (["--samples", "4", "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "0"],
     "--connect-timeout 0 is outside the valid range (0, 300] s"),
    (["--samples", "4", "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "nan"],
     "--connect-timeout nan is outside"),
])
def test_sample_options_are_refused_in_one_line_before_any_work(case_file, argv, message,
                                                                 run_main):
    """Issue 17's fuzz: --seed -1 gave a traceback, --samples 1 NaN sd columns without a
    word, 10^12 samples an impossible allocation, --processes 1000000 forked to the
    process limit.  Each is now one line before the table."""
    code, out, err = run_main("run", case_file, "--model", "uniform", *argv)
    assert code == 2 and out == "", (argv, out)
    assert err.startswith("trackcalc: error: ") and err.count("\n") == 1, err
    assert message in err, err


def test_samples_beyond_the_memory_are_refused_with_the_most_that_fit(case_file, monkeypatch,
                                                                      run_main):
    """The estimate of monte_carlo_memory against half the machine's memory (here made
    100 MB, so that the test does not depend on the machine): the line says how much,
    and the most samples that fit."""
    monkeypatch.setattr(cli_run, "memory_budget", lambda: 50_000_000)
    monkeypatch.setattr("trackcalc.cli.limits.memory_budget", lambda: 50_000_000)
    code, out, err = run_main("run", case_file, "--model", "uniform,trapezoidal", "--slip",
                              "0:0.6:61", "--samples", "500000")
    assert code == 2 and out == ""
    need = cli_run.monte_carlo_memory(500_000, 2, 61, 3)
    assert (f"--samples 500000 of 2 models at 61 slips needs about {need / 1e9:.2g} GB of "
            "memory, more than half of this machine's 100 MB: give at most") in err, err
    most = int(err.split("give at most ")[1].split()[0])
    assert cli_run.monte_carlo_memory(most, 2, 61, 3) <= 50_000_000
    assert cli_run.monte_carlo_memory(int(most * 1.05), 2, 61, 3) > 50_000_000
    assert err.count("\n") == 1


def test_progress_estimate_and_times_on_stderr(case_file, run_main):
    """Each model's time at the end (and, the models being quick, no estimate); the bands
    on stdout unchanged.  Before issue 17 a run printed nothing on stderr."""
    code, out, err = run_main("run", case_file, "--model", "uniform,trapezoidal,rigid",
                              "--slip", "0:0.4:3", "--samples", "20")
    assert code == 0, err
    lines = err.splitlines()
    assert [ln.split(":")[0] for ln in lines[:3]] == ["uniform", "trapezoidal", "rigid"], err
    for ln in lines[:3]:
        assert " 20 samples in " in ln and " a sample)" in ln, ln
    assert lines[3].startswith("3 models, 20 samples each, and the first-order sd: "), err
    assert len(lines) == 4 and "\r" not in err  # not a terminal: plain lines only
    assert "Monte Carlo: 20 samples (seed 0)" in out and "samples in" not in out


def test_processes_are_bounded_by_the_work_and_the_cpus(case_file, monkeypatch, run_main):
    """16 samples of the uniform model are one block of the vectorised solve: no pool at
    all; 16 of the rigid model at most 16 processes and the CPUs.  The pool is recorded,
    not started (a thread pool stands in)."""
    from concurrent.futures import ThreadPoolExecutor

    from trackcalc.cli import executors

    made = []

    def pool(max_workers):
        made.append(max_workers)
        return ThreadPoolExecutor(max_workers=max_workers)

    monkeypatch.setattr(executors.concurrent.futures, "ProcessPoolExecutor", pool)
    code, out, err = run_main("run", case_file, "--model", "uniform", "--slip", "0:0.4:3",
                              "--samples", "16", "--processes", "100")
    assert code == 0, err
    assert made == []
    assert err.splitlines()[0] == ("trackcalc: --processes 100: 1 process, no pool, as 16 "
                                   "samples of uniform are 1 block of work (the uniform and "
                                   "trapezoidal models solve 512 samples at once)")
    monkeypatch.setattr(executors, "available_cpus", lambda: 3)
    code, out, err = run_main("run", case_file, "--model", "rigid", "--slip", "0:0.4:3",
                              "--samples", "16", "--processes", "100")
    assert code == 0, err
    assert made == [3]
    assert err.splitlines()[0] == ("trackcalc: --processes 100: 3 processes, as this run may "
                                   "use 3 CPUs")
    code, out, err = run_main("run", case_file, "--model", "rigid", "--slip", "0:0.4:3",
                              "--samples", "16", "--processes", "2")
    assert code == 0 and made == [3, 2] and "--processes" not in err  # as asked: no line


def assert_same_bands(a, b):
    """Two bands CSVs of the same seed: the same notes (after the first line, which names
    the command) and the same numbers to round-off.  The serial run hands batch_sweep
    chunks of other sizes than a pool or a cluster does, whose vectorised node sums may
    round otherwise in the last bit on another processor: 1e-12 relative, and an atol
    (in N, or -) for the columns that are 0."""
    def notes(path):
        return [ln for ln in path.read_text().splitlines()[1:] if ln.startswith("#")]

    assert notes(a) == notes(b)
    pd.testing.assert_frame_equal(pd.read_csv(a, comment="#"), pd.read_csv(b, comment="#"),
                                  check_exact=False, rtol=1e-12, atol=1e-9)


def test_samples_on_a_process_pool_equal_the_serial_run(case_file, tmp_path, capsys):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for out, extra in ((a, []), (b, ["--processes", "2"])):
        code = cli.main(["run", str(case_file), "--model", "trapezoidal", "--slip", "0:0.4:5",
                         "--samples", "200", "-o", str(out)] + extra)
        assert code == 0, capsys.readouterr().err
    capsys.readouterr()
    assert_same_bands(a, b)


@pytest.mark.skipif(os.environ.get("CI", "").lower() != "true" and
                    __import__("importlib").util.find_spec("distributed") is None,
                    reason="dask.distributed is not installed (pip install '.[cluster]')")
def test_samples_on_a_dask_cluster_equal_the_serial_run(case_file, tmp_path, capsys):
    from distributed import LocalCluster

    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None,
                      # its HTTP server on a free port: the default 8787 may be taken (another
                      # run on the machine), and distributed then warns, an error here
                      scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as cluster:
        code = cli.main(["run", str(case_file), "--model", "uniform", "--slip", "0:0.4:5",
                         "--samples", "150", "-o", str(b), "--scheduler",
                         cluster.scheduler_address])
        assert code == 0, capsys.readouterr().err
    code = cli.main(["run", str(case_file), "--model", "uniform", "--slip", "0:0.4:5",
                     "--samples", "150", "-o", str(a)])
    assert code == 0
    capsys.readouterr()
    assert_same_bands(a, b)


def test_a_workbook_carries_the_uncertainty_back(case_file, tmp_path, capsys):
    """The Uncertainty sheet holds each sd and the correlations; `trackcalc run book.xlsx
    --samples` samples the same distribution (openpyxl writes 16 significant digits, so
    an sd comes back to 1e-15, not bit for bit)."""
    import openpyxl

    book = tmp_path / "book.xlsx"
    assert cli.main(["run", str(case_file), "--model", "uniform", "-o", str(book)]) == 0
    capsys.readouterr()
    assert "Uncertainty" in openpyxl.load_workbook(book).sheetnames
    start, back = load_case(case_file).uncertainty, load_case(book).uncertainty
    assert back.names == start.names and back.correlation == start.correlation
    np.testing.assert_allclose(back.sd, start.sd, rtol=1e-15)
    csv = tmp_path / "b.csv"
    assert cli.main(["run", str(book), "--samples", "50", "--slip", "0:0.2:3", "-o",
                     str(csv)]) == 0
    assert "Monte Carlo: 50 samples" in capsys.readouterr().out
    # an sd whose key has no value on the Inputs sheet is refused by name
    wb = openpyxl.load_workbook(book)
    wb["Uncertainty"]["A4"] = "vehicle.speed"  # optional, not given in this case
    wb.save(book)
    assert cli.main(["run", str(book)]) == 2
    err = capsys.readouterr().err
    assert "vehicle.speed (cell Uncertainty!B4) has an sd but no value" in err
