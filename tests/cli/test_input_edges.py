"""Reproducers of the fuzzer's report (issue 10): API and file edges that must fail cleanly."""

from __future__ import annotations

import numpy as np
import pytest

import trackcalc
from trackcalc import CaseFileError, InputError
from trackcalc.models.case import MAX_SLIPS, make_run

MODELS = ["uniform", "trapezoidal", "rigid", "flexible"]


@pytest.mark.parametrize("model", MODELS)
def test_an_empty_slip_array_is_refused_by_every_model(module_case, model):
    with pytest.raises(InputError, match=r"^slip = \[\] has no slip"):
        trackcalc.sweep(module_case, model, [])
    with pytest.raises(InputError, match=r"^slip = \[\] has no slip"):
        trackcalc.MODELS[model](module_case, [])


@pytest.mark.parametrize("model", [[], (), "", 3, ["uniform", 3], [["uniform"]]])
def test_no_model_or_a_model_that_is_not_a_name(module_case, model):
    with pytest.raises(InputError, match="model"):
        trackcalc.sweep(module_case, model, [0.1])


@pytest.mark.parametrize("slip", ["fast", [0.1 + 1j], {"a": 1}, [[0.1], [0.2, 0.3]]])
def test_a_slip_that_is_not_numbers(module_case, slip):
    with pytest.raises(InputError, match=r"^slip = .* is not a number"):
        trackcalc.sweep(module_case, "uniform", slip)
    with pytest.raises(InputError, match=r"^slip = "):
        trackcalc.contact_profile(module_case, "uniform", slip)


def test_a_contact_profile_is_at_one_slip(module_case):
    with pytest.raises(InputError, match="slip has 2 values: a contact profile is at one slip"):
        trackcalc.contact_profile(module_case, "uniform", [0.1, 0.2])
    # one value is one slip
    assert len(trackcalc.contact_profile(module_case, "uniform", [0.2])) > 10


def test_numpy_numbers_are_numbers(module_case):
    c = module_case.replace(vehicle__tracks=np.int64(4), vehicle__weight=np.float32(3e4),
                            soil__K=np.int64(1))
    assert (c.vehicle.tracks, c.vehicle.weight, c.soil.K) == (4, 30000.0, 1.0)
    assert type(c.vehicle.tracks) is int


@pytest.mark.parametrize("changes, words", [
    ({"soil__K": 2**1100}, "[soil] K = 13582985... (332 digits) is too large"),
    ({"vehicle__tracks": 2**64}, "[vehicle] tracks = 18446744... (20 digits) is too large"),
    ({"vehicle__weight": 10**310}, "[vehicle] weight = 10000000... (311 digits) is too large"),
])
def test_huge_integers_are_refused_by_name(module_case, changes, words):
    with pytest.raises(InputError) as info:
        module_case.replace(**changes)
    assert str(info.value).startswith(words)
    assert len(str(info.value)) < 200  # the digits are not repeated


def test_huge_integer_in_a_case_file(case_file):
    path = case_file([('K = "25 mm" ', "K = 1" + "0" * 310 + " ")])
    with pytest.raises(CaseFileError, match=r"case\.toml: \[soil\] K = 10000000\.\.\. "
                       r"\(311 digits\) is too large"):
        trackcalc.load_case(path)


def test_the_number_of_slips_is_bounded():
    assert make_run(["uniform"], 0.0, 1.0, MAX_SLIPS).slip_num == MAX_SLIPS
    for num in (MAX_SLIPS + 1, 2147483648, 10**10):
        with pytest.raises(InputError, match=r"num = \d+ is more slips than a sweep takes"):
            make_run(["uniform"], 0.0, 1.0, num)
    with pytest.raises(InputError, match="more than a sweep takes"):
        trackcalc.sweep(trackcalc.default_case(), "uniform", np.zeros(MAX_SLIPS + 1))


def test_slip_count_on_the_command_line(capsys):
    from trackcalc.cli import main

    assert main(["run", "--slip", "0:1:10000000000"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "more slips than a sweep takes" in err


def test_a_huge_drive_friction_means_no_drive_limit(module_case):
    # e^(mu theta) overflows for mu = 400: the drive holds any thrust, without a warning
    df = trackcalc.sweep(module_case.replace(track__drive_friction=400.0), "uniform", [0.0, 0.5])
    assert not df["drive_limited"].any()
    assert np.isfinite(df["drawbar_pull_N"]).all()


def test_endless_or_odd_case_files(tmp_path):
    with pytest.raises(CaseFileError, match=r"^/dev/zero: larger than 1 MiB: not a case file"):
        trackcalc.load_case("/dev/zero")
    with pytest.raises(CaseFileError, match=r"cannot read the case file \(it is a folder\)"):
        trackcalc.load_case(tmp_path)
    folder = tmp_path / "book.xlsx"
    folder.mkdir()
    with pytest.raises(CaseFileError, match=r"cannot read the workbook \(it is a folder\)"):
        trackcalc.load_case(folder)
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (2**20 + 1))
    with pytest.raises(CaseFileError, match="larger than 1 MiB"):
        trackcalc.load_case(big)


# --------------------------------------------------------------------------- record files


def _sinkage_text(sep=",", decimal="."):
    from trackcalc.iotools.datafiles import sample_records

    lines = sample_records("sinkage").read_text(encoding="utf-8").splitlines()
    out = []
    for ln in lines:
        if ln.startswith("#") or not ln.strip():
            out.append(ln)
        else:
            out.append(sep.join(c.replace(".", decimal) for c in ln.split(",")))
    return "\n".join(out) + "\n"


def test_a_european_csv_is_read_like_the_original(tmp_path):
    from trackcalc.iotools.records import read_sinkage_csv

    plain, euro = tmp_path / "plain.csv", tmp_path / "euro.csv"
    plain.write_text(_sinkage_text(), encoding="utf-8")
    euro.write_text(_sinkage_text(";", ","), encoding="utf-8")
    a, b = read_sinkage_csv(plain), read_sinkage_csv(euro)
    # the same decimal digits, parsed: the same floats, exactly
    np.testing.assert_array_equal(a.sinkage, b.sinkage)
    np.testing.assert_array_equal(a.pressure, b.pressure)


@pytest.mark.parametrize("cell, words", [
    ("3_2.74", "'3_2.74' is not a number"),
    ("１２", "'１２' is not a number"),
    ("1,5", None),  # splits the row: a cell count error, with the hint below otherwise
])
def test_record_numbers_are_plain_decimals(tmp_path, cell, words):
    from trackcalc.iotools.records import RecordFileError, read_sinkage_csv

    lines = _sinkage_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln and not ln.startswith("#")) + 1
    cells = lines[k].split(",")
    cells[-1] = f'"{cell}"' if "," in cell else cell
    lines[k] = ",".join(cells)
    path = tmp_path / "r.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(RecordFileError) as info:
        read_sinkage_csv(path)
    msg = str(info.value)
    assert f"line {k + 1}" in msg
    assert (words or "a decimal comma? this file separates cells with commas") in msg


def test_an_unclosed_quote_is_named(tmp_path):
    from trackcalc.iotools.records import RecordFileError, read_sinkage_csv

    lines = _sinkage_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln and not ln.startswith("#")) + 2
    lines[k] = '"' + lines[k]
    path = tmp_path / "q.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(RecordFileError, match=rf"line {k + 1}: unreadable CSV line .* quote"):
        read_sinkage_csv(path)


# --------------------------------------------------------------------------- unit strings


@pytest.mark.parametrize("text", ["3_2.74 kPa", "3_2.74", "１２ kPa", "２.５"])
def test_quantities_are_plain_decimals(text):
    from trackcalc.core.units import to_si

    with pytest.raises(InputError, match="is not a number in decimal notation"):
        to_si(text, "pressure", "[soil] c_a")


def test_a_long_garbage_unit_string_is_refused_at_once():
    import time

    from trackcalc.core.units import to_si

    text = "1 " + "m*" * 50_000
    t0 = time.perf_counter()
    with pytest.raises(InputError) as info:
        to_si(text, "length", "[soil] K")
    assert time.perf_counter() - t0 < 0.5  # was over 60 s in pint's parser
    assert "characters long" in str(info.value) and len(str(info.value)) < 200


# --------------------------------------------------------------------------- output targets


def test_a_workbook_open_in_libreoffice_is_not_replaced(tmp_path, run_main):
    out = tmp_path / "book.xlsx"
    out.write_bytes(b"old")
    (tmp_path / ".~lock.book.xlsx#").write_text("user,host,...")
    code, _, err = run_main("run", "--model", "uniform", "-o", str(out))
    assert code == 2
    assert "is open in LibreOffice" in err
    assert out.read_bytes() == b"old"


def test_read_only_and_linked_targets_are_refused(tmp_path, run_main):
    ro = tmp_path / "ro.csv"
    ro.write_text("old")
    ro.chmod(0o444)
    code, _, err = run_main("run", "--model", "uniform", "-o", str(ro))
    assert code == 2
    assert "exists and is read-only" in err
    real = tmp_path / "real.csv"
    real.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    code, _, err = run_main("run", "--model", "uniform", "-o", str(link))
    assert code == 2
    assert "is a symbolic link to" in err
    assert real.read_text() == "old" and link.is_symlink()


def test_a_killed_runs_temporary_file_is_cleaned_up_later(tmp_path, run_main):
    import os
    import time

    out = tmp_path / "r.csv"
    stale = tmp_path / ".r.csv.abc123.tmp.csv"  # what a SIGKILL leaves
    fresh = tmp_path / ".r.csv.def456.tmp.csv"  # perhaps another run, still writing
    stale.write_text("x")
    fresh.write_text("y")
    old = time.time() - 2 * 3600
    os.utime(stale, (old, old))
    code, _, _ = run_main("run", "--model", "uniform", "--slip", "0.1:0.1:1", "-o", str(out))
    assert code == 0
    assert out.exists() and not stale.exists() and fresh.exists()


def test_ctrl_c_and_sigterm_exit_130_without_a_traceback(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "big.xlsx"
    proc = subprocess.Popen([sys.executable, "-m", "trackcalc.cli", "run", "--slip",
                             "0:1:2001", "-o", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)  # past the imports, inside the sweep
    proc.send_signal(signal.SIGTERM)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130, err
    assert err.strip() == "trackcalc: interrupted"
    assert list(tmp_path.iterdir()) == []  # no output, no temporary file


def test_a_long_table_is_cut_on_a_terminal_not_in_a_pipe(monkeypatch, capsys):
    import trackcalc.cli as cli
    from trackcalc.cli import run as cli_run

    args = ["run", "--model", "uniform,trapezoidal", "--slip", "0:0.6:301"]
    assert cli.main(args) == 0  # captured: not a terminal, every row
    assert capsys.readouterr().out.count("\ntrapezoidal ") == 301
    monkeypatch.setattr(cli_run, "is_terminal", lambda stream: True)
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert f"... {602 - cli_run.TERMINAL_ROWS // 2} more rows of 602: write them all with -o" in out
    assert out.count("\nuniform ") == cli_run.TERMINAL_ROWS // 2


@pytest.mark.parametrize("text", ["０:0.5:3", "0:0.5:1_0", "0:0.5:３", "0:1e400:3"])
def test_slip_option_takes_plain_numbers(capsys, text):
    from trackcalc.cli import main

    assert main(["run", "--slip", text]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--slip" in err


def test_a_millimetre_contact_is_refused_not_sunk_70_m(module_case):
    tiny = module_case.replace(track__contact_length=0.001, vehicle__cg_ahead=0.0)
    for model in MODELS:
        with pytest.raises(InputError, match="the soil is too soft for the load"):
            trackcalc.sweep(tiny, model, [0.2])


def test_the_command_line_names_the_case_file_of_a_model_error(case_file, capsys):
    from trackcalc.cli import main

    path = case_file([("n = 0.7 ", "n = 3.5 "), ('k_c = "5.27 kN/m^(n+1)"', "k_c = 5e3"),
                      ('k_phi = "1515.04 kN/m^(n+2)"', "k_phi = 1e9")])
    assert main(["run", str(path), "--model", "rigid"]) == 2
    err = capsys.readouterr().err.splitlines()[-1]
    assert err == (f"trackcalc: error: {path}: rigid model: no result at any of the 25 slips: "
                   "[soil] n (the rigid track, eq. 4.19) = 3.5 is outside the valid range (0, 3)")
