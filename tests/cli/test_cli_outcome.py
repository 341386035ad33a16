"""The command line with models that fail, warn, or barely sink the soil (issue 17).

``trackcalc run``: every model that solves is printed and written, each that
fails gets a line on stderr with its reason and slips, exit status 3 (2 when
nothing solved, and then no file is written); ``compare`` the same with the
others compared; ``fit-traction`` of a model that fails exit status 2 with the
reason.  The sweep's warnings (a zero-slip thrust, a soil that barely sinks)
come once each, and no numpy warning or traceback reaches the terminal.
"""

from __future__ import annotations

import csv

import openpyxl
import pytest

from trackcalc.iotools.datafiles import sample_records

#: Wong's named soils fill n, k_c, k_phi, c and phi; the default case's lines go.
SOIL_KEYS = ["n =", "k_c =", "k_phi =", "c =", "phi ="]


def _soil(soil):
    return ("[soil]", f'[soil]\nfrom_soil = "{soil}"')


@pytest.fixture
def heavy_tractor(case_file):
    """25 t on Hanamoto's 32 % sandy loam: no trapezoidal equilibrium at any slip."""
    return case_file(remove=SOIL_KEYS, replacements=[
        _soil("wong-sandy-loam-hanamoto-32"), ('weight = "24 kN"', 'weight = "25 t"'),
        ('width = "400 mm"', 'width = "0.9 m"'),
        ('contact_length = "1.5 m"', 'contact_length = "3 m"'),
        ('wheel_radius = "300 mm"', 'wheel_radius = "0.8 m"'),
        ('wheel_spacing = "1.2 m"', 'wheel_spacing = "3.2 m"')], name="heavy.toml")


def _rows(text):
    return [line for line in text.splitlines() if line.split()[:1] and line.split()[0] in (
        "uniform", "trapezoidal", "rigid", "flexible")]


def test_run_shows_the_models_that_solve_and_says_why_one_does_not(heavy_tractor, tmp_path,
                                                                   run_main):
    out_csv, book = tmp_path / "out.csv", tmp_path / "book.xlsx"
    code, out, err = run_main("run", heavy_tractor, "-o", out_csv, "-o", book)
    assert code == 3
    models = {line.split()[0] for line in _rows(out)}
    assert models == {"uniform", "rigid", "flexible"}
    lines = err.splitlines()
    failure = [ln for ln in lines if "trapezoidal model: no result" in ln]
    assert failure == [f"trackcalc: warning: {heavy_tractor}: trapezoidal model: no result at "
                       "any of the 25 slips: no weight-transfer equilibrium at slip = 0: the "
                       "centre of pressure would leave the contact (drawbar_height = 0.4 m, "
                       "cg_ahead = 0.1 m)"]
    assert lines[-1].startswith("trackcalc: warning: the table and the -o files hold what was "
                                "solved") and lines[-1].endswith("exit status 3")
    with out_csv.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 75 and {r["model"] for r in rows} == {"uniform", "rigid", "flexible"}
    wb = openpyxl.load_workbook(book)
    sheet = wb["Trapezoidal"]  # the failed model's sheet says why instead of numbers
    assert sheet["A1"].value == "Trapezoidal: not computed"
    assert sheet["A3"].value.startswith("trapezoidal model: no result at any of the 25 slips")
    results = [c.value for c in wb["Results"]["A"] if isinstance(c.value, str)]
    assert any(v.startswith("trapezoidal model: no result") for v in results)
    assert wb["Results"]["E1"].value == "No result: trapezoidal (25 of 25 slips); why: below " \
                                        "the tables"  # on the printed page
    # the workbook reads back with every model asked for, the failing one too
    code, out, err = run_main("run", book)
    assert code == 3 and "trapezoidal model: no result" in err


def test_run_with_nothing_solved_exits_2_and_writes_nothing(heavy_tractor, tmp_path,
                                                            run_main):
    out_csv = tmp_path / "out.csv"
    code, out, err = run_main("run", heavy_tractor, "--model", "trapezoidal", "-o", out_csv)
    assert code == 2 and out == ""
    assert err.splitlines() == [f"trackcalc: error: {heavy_tractor}: trapezoidal model: no "
                                "result at any of the 25 slips: no weight-transfer equilibrium "
                                "at slip = 0: the centre of pressure would leave the contact "
                                "(drawbar_height = 0.4 m, cg_ahead = 0.1 m)"]
    assert not out_csv.exists()


def test_run_keeps_the_slips_a_model_solves(case_file, tmp_path, run_main):
    path = case_file([('cg_ahead = "100 mm"', 'cg_ahead = "700 mm"'),
                      ('drawbar_height = "400 mm"', 'drawbar_height = "1 m"')])
    out_csv = tmp_path / "out.csv"
    code, out, err = run_main("run", path, "--model", "uniform,trapezoidal", "--slip",
                              "0:0.4:17", "-o", out_csv)
    assert code == 3
    assert "trapezoidal model: no result at 3 of 17 slips (0–5 %), solves from 7.5 % on: " \
           "no weight-transfer equilibrium at slip = 0" in err
    with out_csv.open(encoding="utf-8") as f:
        trapezoidal = [float(r["slip"]) for r in csv.DictReader(f) if r["model"] == "trapezoidal"]
    assert len(trapezoidal) == 14 and min(trapezoidal) == pytest.approx(0.075, rel=1e-12)
    assert len([ln for ln in _rows(out) if ln.startswith("trapezoidal")]) == 14


def test_help_text_names_exit_status_3():
    from trackcalc.cli import build_parser

    text = " ".join(build_parser().format_help().split())
    assert "3 when some models (or some slips of a model) failed and the others' results were " \
           "printed and written" in text


def test_compare_compares_the_others_and_fit_traction_refuses(case_file, run_main, tmp_path):
    path = case_file([('cg_ahead = "100 mm"', 'cg_ahead = "700 mm"'),
                      ('drawbar_height = "400 mm"', 'drawbar_height = "1 m"')])
    records = sample_records("traction")
    report = tmp_path / "cmp.csv"
    code, out, err = run_main("compare", path, records, "--model", "uniform,trapezoidal",
                              "-o", report)
    assert code == 3
    assert "uniform      drawbar pull" in out and "trapezoidal: not compared" in out
    assert f"trackcalc: warning: {path}: trapezoidal model: no result at 7 of 40 slips " \
           "(1–7 %)" in err
    assert "# trapezoidal model: not compared: " in report.read_text(encoding="utf-8")
    code, out, err = run_main("fit-traction", path, records, "--model", "trapezoidal",
                              "--free", "K")
    assert code == 2
    assert err.splitlines()[-1].startswith(
        f"trackcalc: error: {path}: the trapezoidal model cannot be solved for the starting "
        "case: trapezoidal model: no result at 7 of 40 slips (1–7 %): no weight-transfer "
        "equilibrium at slip = 0.01")


def test_a_zero_slip_thrust_is_warned_of_once(case_file, run_main):
    path = case_file(remove=SOIL_KEYS, replacements=[
        _soil("wong-snow-us"), ('weight = "24 kN"', 'weight = "25 t"'),
        ('width = "400 mm"', 'width = "0.8 m"'), ('contact_length = "1.5 m"',
                                                  'contact_length = "3 m"'),
        ('wheel_radius = "300 mm"', 'wheel_radius = "0.7 m"'),
        ('wheel_spacing = "1.2 m"', 'wheel_spacing = "3 m"'),
        ('pretension = "2.5 kN"', 'pretension = "20 kN"')])
    code, out, err = run_main("run", path)
    assert code == 0
    notes = [ln for ln in err.splitlines() if "at zero slip the soil thrust" in ln]
    assert len(notes) == 1
    assert notes[0].startswith(f"trackcalc: warning: {path}: flexible model: at zero slip the "
                               "soil thrust is 144.6 kN, 100 % of its largest")


def test_a_stiff_clay_is_computed_with_one_warning(case_file, run_main):
    # issue 17: refused before ("the load does not sink the track: 2.2e-07 m ...")
    path = case_file(remove=SOIL_KEYS, replacements=[_soil("wong-heavy-clay-wes-40")])
    code, out, err = run_main("run", path)
    assert code == 0
    assert {line.split()[0] for line in _rows(out)} == {"uniform", "trapezoidal", "rigid",
                                                        "flexible"}
    assert err.splitlines() == [f"trackcalc: warning: {path}: the load barely sinks the track: "
                                + err.split("the load barely sinks the track: ", 1)[1].strip()]


@pytest.mark.parametrize("line, failed", [
    ('c_a = "1e30"', ("rigid", "flexible")),
    ("wheel_spacing = 1e308", ("flexible",)),
])
def test_absurd_values_give_one_line_each_and_no_numpy_warning(case_file, run_cli, line,
                                                               failed):
    # issue 17: a LinAlgError traceback (rigid), a brentq ValueError traceback (flexible),
    # numpy RuntimeWarnings before the error (wheel_spacing = 1e308); in a real process, so
    # that what a terminal would show is what is checked
    key = line.split(" =")[0]
    old = {"c_a": 'c_a = "2.69 kPa"', "wheel_spacing": 'wheel_spacing = "1.2 m"'}[key]
    path = case_file([(old, line)])
    proc = run_cli("run", str(path))
    assert proc.returncode == 3
    assert "Traceback" not in proc.stderr and "Warning:" not in proc.stderr
    for model in failed:
        assert f"{model} model: no result" in proc.stderr
    body = [ln for ln in proc.stderr.splitlines() if "far outside real" not in ln]
    assert len(body) == len(failed) + 1  # one line per failed model, one to say what it means
