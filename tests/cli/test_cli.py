"""The command line end to end: tables, CSV output, init, and clean failures."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from isolation import loaded_modules  # tests/isolation.py

import trackcalc
from trackcalc.cli import main


def test_run_default_prints_table_and_writes_csv(tmp_path, run_cli):
    out = tmp_path / "res.csv"
    r = run_cli("run", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "F_h kN" in r.stdout and "trapezoidal" in r.stdout
    df = pd.read_csv(out)
    assert list(df.columns[:10]) == trackcalc.RESULT_COLUMNS
    case = trackcalc.default_case()
    ref = trackcalc.sweep(case, case.run.models)
    # the CSV carries 10 significant digits
    np.testing.assert_allclose(df["drawbar_pull_N"], ref["drawbar_pull_N"], rtol=1e-9, atol=1e-9)
    assert len(df) == len(case.run.models) * 25
    assert df["model"].unique().tolist() == list(case.run.models)


def test_run_case_model_and_slip_options(tmp_path, case_file):
    path = case_file()
    out = tmp_path / "r.csv"
    assert main(["run", str(path), "--model", "trapezoidal", "--slip", "0.1:0.3:3", "-o",
                 str(out)]) == 0
    df = pd.read_csv(out)
    assert df["model"].unique().tolist() == ["trapezoidal"]
    np.testing.assert_allclose(df["slip"], [0.1, 0.2, 0.3])


def test_table_values(capsys):
    assert main(["run", "--model", "uniform", "--slip", "0.2:0.2:1"]) == 0
    text = capsys.readouterr().out
    row = [ln for ln in text.splitlines() if ln.startswith("uniform")][0].split()
    ref = trackcalc.sweep(trackcalc.default_case(), "uniform", [0.2]).iloc[0]
    assert float(row[1]) == 20.0
    assert float(row[2]) == pytest.approx(ref.tractive_effort_N / 1e3, abs=5e-4)
    assert float(row[6]) == pytest.approx(ref.drawbar_pull_N / 1e3, abs=5e-4)
    assert float(row[9]) == pytest.approx(100 * ref.tractive_efficiency, abs=0.05)


def test_init_writes_a_loadable_commented_case(tmp_path):
    p = tmp_path / "new.toml"
    assert main(["init", str(p)]) == 0
    text = p.read_text()
    assert text.startswith("#") and "ASSUMED" in text
    assert trackcalc.load_case(p).soil == trackcalc.default_case().soil
    assert main(["init", str(p)]) == 2  # refuses to overwrite
    assert main(["init", str(p), "--force"]) == 0


@pytest.mark.parametrize(
    "args, words",
    [
        (["run", "--slip", "0:1.5:3"], ["--slip stop = 1.5", "[0, 1]"]),
        (["run", "--slip=-0.1:0.5:3"], ["--slip start = -0.1"]),
        (["run", "--slip", "0:1"], ["START:STOP:NUM"]),
        (["run", "--model", "rigidd"], ["unknown model 'rigidd'"]),
        (["run", "missing.toml"], ["missing.toml", "cannot read"]),
        (["run", "-o", "out.xyz"], ["unknown output format", ".xyz"]),
        (["run", "-o", "no/such/dir/out.csv"], ["folder", "does not exist"]),
    ],
)
def test_errors_are_one_line_without_output(tmp_path, args, words, run_cli):
    r = run_cli(*args, cwd=tmp_path)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("trackcalc: error: ")
    for w in words:
        assert w in lines[0]
    assert "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "old, new, words",
    [
        ('width = "400 mm"', 'width = "-0.4 m"', ["[track] width = -0.4 m", "(0, inf) m"]),
        ('K = "25 mm" ', "K = 0 ", ["[soil] K = 0"]),
        ('delta = "29.9 deg"', 'delta = "95 deg"', ["[soil] delta = 95 deg", "[0, 90)"]),
        ('c_a = "2.69 kPa"', 'c_a = "abc"', ["[soil] c_a = 'abc'"]),
        ('cg_ahead = "100 mm"', 'cg_ahead = "1 m"', ["cg_ahead = 1 m", "beyond the contact"]),
        ("[soil]", "[soil", ["malformed TOML", "line 8"]),
    ],
)
def test_bad_case_file_fails_cleanly_and_keeps_old_output(tmp_path, case_file, old, new, words,
                                                          run_cli):
    path = case_file([(old, new)])
    out = tmp_path / "old.csv"
    out.write_text("previous results\n")
    r = run_cli("run", str(path), "-o", str(out))
    assert r.returncode == 2
    line = r.stderr.strip()
    assert "\n" not in line and line.startswith("trackcalc: error: ")
    for w in words:
        assert w in line, line
    assert out.read_text() == "previous results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.toml", "old.csv"]


def test_failed_write_leaves_no_partial_file(tmp_path, monkeypatch):
    out = tmp_path / "r.csv"
    out.write_text("keep me\n")

    def boom(self, *a, **k):
        with open(a[0], "w") as fh:
            fh.write("half")
        raise OSError(28, "No space left on device", str(a[0]))

    monkeypatch.setattr(pd.DataFrame, "to_csv", boom)
    assert main(["run", "-o", str(out)]) == 2
    assert out.read_text() == "keep me\n"
    assert [p.name for p in tmp_path.iterdir()] == ["r.csv"]


def test_run_prints_the_shared_table(capsys):
    """`trackcalc run` prints reports.tables.format_table of its sweep, as the notebooks do."""
    from trackcalc.reports.tables import format_table

    assert main(["run", "--model", "uniform,rigid", "--slip", "0:0.4:5", "--sinkage",
                 "chapter"]) == 0
    out = capsys.readouterr().out
    df = trackcalc.sweep(trackcalc.default_case(), ["uniform", "rigid"],
                         np.linspace(0.0, 0.4, 5), sinkage="chapter")
    assert format_table(df) in out
    assert out.splitlines()[2:2 + 12] == format_table(df).splitlines()


def test_version_and_help_load_no_numpy():
    """`trackcalc --version` and `--help` answer without numpy, pandas, scipy or pint (start-up)."""
    code = ("import trackcalc.cli\n"
            "for argv in (['--version'], ['--help'], ['run', '--help']):\n"
            "    try:\n"
            "        trackcalc.cli.main(argv)\n"
            "    except SystemExit:\n"
            "        pass\n")
    heavy = ("numpy", "pandas", "scipy", "pint", "openpyxl", "matplotlib")
    _, r = loaded_modules(code, heavy)  # its output ends with the line LOADED [...]
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "LOADED []"
    assert f"trackcalc {trackcalc.__version__}" in r.stdout and "run --help" not in r.stderr


def test_lazy_public_api_keeps_its_names():
    code = ("import sys, trackcalc\n"
            "assert 'numpy' not in sys.modules\n"
            "from trackcalc import sweep, load_case, Case, MODELS\n"
            "assert all(hasattr(trackcalc, n) for n in trackcalc.__all__)\n"
            "assert set(trackcalc.__all__) <= set(dir(trackcalc))\n"
            "assert trackcalc.models.sweep is sweep\n"
            "assert trackcalc.iotools.__name__ == 'trackcalc.iotools'\n"  # a layer, on first use
            "print('ok')\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.stdout.strip() == "ok", r.stderr


def test_a_reader_that_stops_early_is_not_an_error(tmp_path):
    """`trackcalc run -o r.csv | head -1`: no message, exit 0, and the file is still written."""
    out = tmp_path / "r.csv"
    # 5000 rows (about 500 kB) overflow any pipe buffer: the write after `head` exits must fail
    cmd = [sys.executable, "-m", "trackcalc.cli", "run", "--model", "uniform", "--slip",
           "0:0.6:5000", "-o", str(out)]
    writer = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    reader = subprocess.Popen([sys.executable, "-c", "import sys; print(sys.stdin.readline())"],
                              stdin=writer.stdout, stdout=subprocess.PIPE, text=True)
    writer.stdout.close()  # only the reader holds the pipe now
    first, _ = reader.communicate(timeout=120)
    err = writer.stderr.read().decode()
    writer.stderr.close()
    assert writer.wait(timeout=120) == 0, err
    assert err == ""
    assert first.startswith("trackcalc ")
    assert len(pd.read_csv(out)) == 5000


def test_a_closed_stdout_before_any_output(tmp_path):
    """The reader is gone before the first line: still no message and exit 0."""
    writer = subprocess.Popen([sys.executable, "-m", "trackcalc.cli", "run", "--model",
                               "uniform", "--slip", "0:0.6:3"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    writer.stdout.close()
    err = writer.stderr.read().decode()
    writer.stderr.close()
    assert writer.wait(timeout=120) == 0
    assert err == ""


# --------------------------------------------------------------------------- -o: all or none


@pytest.mark.parametrize("outs, words", [
    (["nodir/out.xlsx"], ["-o nodir/out.xlsx", "folder nodir does not exist"]),
    (["ok.csv", "nodir/out.csv"], ["-o nodir/out.csv", "folder nodir does not exist"]),
    (["ok.csv", "book.xlsx", "out.txt"], ["-o out.txt", "unknown output format '.txt'"]),
    (["sub"], ["-o sub is a folder", ".csv or .xlsx"]),
    (["plain/out.csv"], ["-o plain/out.csv", "plain is not a folder"]),
    (["r.csv", "./r.csv"], ["-o r.csv is given twice"]),
])
def test_output_targets_are_checked_before_anything_is_computed_or_printed(tmp_path, outs, words,
                                                                           run_cli):
    (tmp_path / "sub").mkdir()
    (tmp_path / "plain").write_text("a file\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    args = [a for o in outs for a in ("-o", o)]
    r = run_cli("run", "--model", "uniform", "--slip", "0.1:0.2:2", *args, cwd=tmp_path)
    assert r.returncode == 2
    assert r.stdout == ""  # not a line of the table before the refusal
    line = r.stderr.strip()
    assert "\n" not in line and line.startswith("trackcalc: error: ")
    for w in words:
        assert w in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no file, no temporary


def test_an_unwritable_folder_is_refused_before_the_run(tmp_path, monkeypatch, capsys):
    import tempfile

    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)  # as a read-only folder would (even for root)
    assert main(["run", "-o", str(tmp_path / "r.csv")]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert "cannot write in folder" in err and "Permission denied" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root writes into a read-only folder")
def test_a_read_only_folder_is_refused_before_the_run(tmp_path, run_cli):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        r = run_cli("run", "-o", str(ro / "r.csv"))
    finally:
        ro.chmod(0o700)
    assert r.returncode == 2 and r.stdout == ""
    assert "cannot write in folder" in r.stderr
    assert list(ro.iterdir()) == []


def test_one_failed_output_writes_none_and_keeps_the_old_files(tmp_path, monkeypatch):
    from trackcalc.reports import workbook

    first, second = tmp_path / "r.csv", tmp_path / "book.xlsx"
    first.write_text("old results\n")

    def full_disk(case, path, **kw):
        Path(path).write_bytes(b"half a workbook")
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(workbook, "write_workbook", full_disk)
    assert main(["run", "--model", "uniform", "-o", str(first), "-o", str(second)]) == 2
    assert first.read_text() == "old results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


def test_a_failed_rename_removes_the_outputs_of_this_run(tmp_path, monkeypatch, capsys):
    first, second = tmp_path / "a.csv", tmp_path / "b.csv"
    real = os.replace

    def replace(src, dst):
        if Path(dst) == second:
            raise OSError(30, "Read-only file system")
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    assert main(["run", "--model", "uniform", "-o", str(first), "-o", str(second)]) == 2
    err = capsys.readouterr().err
    assert f"cannot write {second}" in err and f"removed {first}" in err
    assert list(tmp_path.iterdir()) == []


def test_several_outputs_are_all_written(tmp_path, capsys):
    outs = [tmp_path / "a.csv", tmp_path / "b.xlsx", tmp_path / "c.csv"]
    assert main(["run", "--model", "uniform", "--slip", "0:0.2:3",
                 *[a for o in outs for a in ("-o", str(o))]]) == 0
    assert capsys.readouterr().out.splitlines()[-3:] == [f"wrote {o}" for o in outs]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.xlsx", "c.csv"]
    assert oct(outs[0].stat().st_mode & 0o777) == oct(0o666 & ~_umask())
    assert trackcalc.load_case(outs[1]).soil == trackcalc.default_case().soil


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_fit_toml_target_is_checked_before_the_fit(tmp_path, run_cli):
    from trackcalc.iotools.datafiles import sample_records

    r = run_cli("fit-shear", str(sample_records("shear-rubber")), "--toml", "nodir/soil.toml",
                cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert "--toml nodir/soil.toml: folder nodir does not exist" in r.stderr


# --------------------------------------------------------------------------- plausibility


def test_a_unit_slip_is_one_warning_line_and_the_run_goes_on(tmp_path, case_file, run_cli):
    # slips that leave a track the soil can carry (weight = 24 N on a 400 m track does
    # not sink it, and is refused: test_a_unit_slip_that_breaks_the_case_is_refused)
    path = case_file([('drawbar_height = "400 mm"', "drawbar_height = 400"),
                      ('pretension = "2.5 kN"', "pretension = 2.5")])
    out = tmp_path / "r.csv"
    r = run_cli("run", str(path), "--model", "uniform", "--slip", "0.2:0.2:1", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert r.stderr.splitlines() == [
        f"trackcalc: warning: {path}: [vehicle] drawbar_height = 400 m is far outside real "
        'vehicles (0.02-2.5 m): did you mean "400 mm"?',
        f"trackcalc: warning: {path}: [track] pretension = 2.5 N is far outside real "
        'tracks (0.1-1000 kN): did you mean "2.5 kN" or "2.5 t"?',
    ]
    assert "warning" not in r.stdout and "uniform" in r.stdout  # computed as written
    assert out.exists()


def test_a_unit_slip_that_breaks_the_case_is_refused(tmp_path, case_file, run_cli):
    path = case_file([('width = "400 mm"', "width = 400"), ('weight = "24 kN"', "weight = 24")])
    out = tmp_path / "r.csv"
    r = run_cli("run", str(path), "--model", "uniform", "-o", str(out))
    assert r.returncode == 2
    lines = r.stderr.splitlines()
    assert [ln.split(":")[1] for ln in lines] == [" warning", " warning", " error"]
    assert 'did you mean "400 mm"?' in lines[1]
    assert "the load does not sink the track" in lines[2] and "width = 400 m" in lines[2]
    assert not out.exists()


def test_a_plausible_case_prints_no_warning(case_file, run_cli):
    r = run_cli("run", str(case_file()), "--model", "uniform", "--slip", "0.2:0.2:1")
    assert r.returncode == 0 and r.stderr == ""


def test_a_weight_in_tonnes_on_the_command_line(case_file, capsys):
    path = case_file([('weight = "24 kN"', 'weight = "2.4 t"')])
    assert main(["run", str(path), "--model", "uniform", "--slip", "0.2:0.2:1"]) == 0
    assert "vehicle 23.536 kN on 2 tracks" in capsys.readouterr().out  # 2.4 t x 9.80665 m/s²


# --------------------------------------------------------------------------- issue 17


def test_init_writes_a_space_before_every_comment_and_one_third(tmp_path, run_main):
    p = tmp_path / "base.toml"
    code, _, _ = run_main("init", p)
    assert code == 0
    text = p.read_text(encoding="utf-8")
    assert 'k_phi = "1515.04 kN/m^(n+2)"  # frictional modulus' in text
    assert "0.3333333333333333" not in text
    assert 'exit_ratio = "1/3" ' in text and 'okello_C = "1/3" ' in text
    assert trackcalc.load_case(p).track.exit_ratio == 1.0 / 3.0  # the same float: exact


@pytest.mark.parametrize("args, command", [
    (["fit-sinkage", "sinkage"], "fit-sinkage"),
    (["fit-shear", "shear-rubber"], "fit-shear"),
    (["fit-shear", "shear-steel", "--surface", "steel"], "fit-shear"),
])
def test_running_a_fits_toml_says_what_it_is(tmp_path, run_main, args, command):
    from trackcalc.iotools.datafiles import sample_records

    out = tmp_path / "calibrated.toml"
    code, _, _ = run_main(args[0], sample_records(args[1]), *args[2:], "--toml", out)
    assert code == 0
    code, stdout, err = run_main("run", out)
    assert code == 2 and stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"trackcalc: error: {out}: the [soil] values that trackcalc "
                               f"{command} --toml fitted (from ")
    assert "not a whole case: paste its [soil] lines into a case file's [soil] table" in lines[0]


def test_running_a_fit_tractions_toml_gives_the_case_toml_command(tmp_path, run_main):
    from trackcalc.iotools.datafiles import data_file, sample_records

    keys, whole = tmp_path / "keys.toml", tmp_path / "whole.toml"
    code, _, _ = run_main("fit-traction", data_file("default_case.toml"),
                          sample_records("traction"), "--free", "K", "--toml", keys,
                          "--case-toml", whole)
    assert code == 0
    code, _, err = run_main("run", keys, "--model", "uniform", "--slip", "0.2:0.2:1")
    assert code == 2
    assert "the values soil.K that trackcalc fit-traction --toml calibrated (to " in err
    assert ("--free K --case-toml calibrated.toml  or paste each table's lines into the same "
            "table of a case file") in err
    # the whole case that --case-toml wrote is a case
    code, _, err = run_main("run", whole, "--model", "uniform", "--slip", "0.2:0.2:1")
    assert code == 0, err


def test_soils_lists_the_named_soils_and_writes_them(tmp_path, run_main):
    from trackcalc.iotools.terrain import list_soils, named_soil

    out = tmp_path / "soils.csv"
    code, stdout, err = run_main("soils", "-o", out)
    assert code == 0 and err == ""
    lines = stdout.splitlines()
    assert lines[1].split() == ["id", "name", "n", "k_c", "kN/m^(n+1)", "k_phi", "kN/m^(n+2)",
                                "c", "kPa", "phi", "deg", "source"]
    row = next(ln for ln in lines if ln.startswith("wong-sandy-loam-lll-15 "))
    assert row.split()[-9:] == ["0.7", "5.27", "1515.04", "1.72", "29", "Wong", "(2008)",
                                "Table", "2.3"]
    assert lines[-1] == f"wrote {out}"
    table = pd.read_csv(out, keep_default_na=False)
    assert table["id"].tolist() == list_soils()
    assert list(table.columns) == ["id", "name", "n", "k_c_kN/m^(n+1)", "k_phi_kN/m^(n+2)",
                                   "c_kPa", "phi_deg", "source", "note"]
    for _, r in table.iterrows():  # 15 significant digits: within 1e-14 of the SI values
        s = named_soil(r["id"])
        assert r["name"] == s["name"]
        got = [r["n"], 1e3 * r["k_c_kN/m^(n+1)"], 1e3 * r["k_phi_kN/m^(n+2)"],
               1e3 * r["c_kPa"], r["phi_deg"]]
        np.testing.assert_allclose(got, [s[k] for k in ("n", "k_c", "k_phi", "c", "phi")],
                                   rtol=1e-14)


def test_soils_refuses_an_output_it_cannot_write(tmp_path, run_main):
    code, stdout, err = run_main("soils", "-o", tmp_path / "soils.xlsx")
    assert code == 2 and stdout == ""
    assert "unknown output format '.xlsx'; use a .csv file" in err


def test_an_unknown_named_soil_points_to_the_soils_command(case_file, run_main):
    path = case_file([('name = "Table 4.1', 'from_soil = "wong-sandy-lom-lll-15"\nname = "T')])
    code, _, err = run_main("run", path)
    assert code == 2
    assert "did you mean wong-sandy-loam-lll-15" in err
    assert "see `trackcalc soils`" in err and "soildata" not in err
