"""Tests of ``trackcalc sensitivity``: the tables printed, the files written, one-line errors."""

from __future__ import annotations

import contextlib
import io

import numpy as np
import openpyxl
import pandas as pd
import pytest

from trackcalc import default_case, load_case
from trackcalc.analysis.sensitivity import one_at_a_time, sensitivity_inputs, sobol_indices
from trackcalc.cli import main
from trackcalc.cli import sensitivity as cli_sensitivity
from trackcalc.iotools.casefile import default_case_text


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cases") / "case.toml"
    path.write_text(default_case_text(), encoding="utf-8")
    return path


def test_prints_both_tables_in_display_units(case_file, run_main):
    code, out, err = run_main("sensitivity", case_file, "--slip", "0.2", "--model", "uniform",
                              "--keys", "soil.K,soil.c_a", "--samples", "64")
    assert code == 0, err
    assert "the case gives no uncertainty: soil.K, soil.c_a each moved by -10 % and +10 %" in out
    assert "one at a time, uniform model, drawbar_pull_N at slip 0.2: 15.12 kN" in out
    assert "Sobol indices, uniform model" in out and "64 x 4 = 256 evaluations" in out
    oat = one_at_a_time(default_case(), "uniform", 0.2, names="K, c_a")
    r = oat.table.iloc[0]
    assert f"{r['swing'] / 1e3:>10.4g}" in out  # the swing in kN, as the function gives it


def test_writes_csv_xlsx_png(case_file, tmp_path, run_main):
    csv, xlsx, png = tmp_path / "s.csv", tmp_path / "s.xlsx", tmp_path / "t.png"
    code, out, err = run_main("sensitivity", case_file, "--slip", "0.3", "--model", "uniform",
                              "--keys", "K,c_a,delta", "--samples", "32", "--seed", "4",
                              "-o", csv, "-o", xlsx, "-o", png)
    assert code == 0, err
    table = pd.read_csv(csv, comment="#")
    s = sobol_indices(default_case(), "uniform", 0.3, names="K,c_a,delta", n=32, seed=4)
    got = table.set_index("name")["ST"]
    want = s.table.set_index("name")["ST"]
    np.testing.assert_allclose(got[want.index], want, rtol=1e-9)  # written with 10 digits
    assert list(table["swing"]) == sorted(table["swing"], reverse=True)
    book = openpyxl.load_workbook(xlsx)
    assert book.sheetnames == ["Sensitivity"]
    assert png.stat().st_size > 1000 and png.read_bytes()[:4] == b"\x89PNG"


@pytest.fixture(scope="module")
def written(case_file, tmp_path_factory):
    """The default case without uncertainty, every key, uniform model: CSV and xlsx, once."""
    out = tmp_path_factory.mktemp("sens")
    csv, xlsx = out / "s.csv", out / "s.xlsx"
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["sensitivity", str(case_file), "--slip", "0.2", "--model", "uniform",
                     "--samples", "16", "-o", str(csv), "-o", str(xlsx)])
    assert code == 0, stderr.getvalue()
    return csv, xlsx, stdout.getvalue()


def test_csv_has_display_values_beside_display_units(written):
    csv, _, _ = written
    oat = one_at_a_time(default_case(), "uniform", 0.2)
    t = pd.read_csv(csv, comment="#").set_index("name")
    # each key's values in the unit beside them: K 25 mm, k_phi 1515.04 kN/m^(n+2), not SI
    want = {"soil.K": ("mm", 25.0), "soil.c_a": ("kPa", 2.69), "soil.k_phi": ("kN/m^(n+2)",
            1515.04), "soil.k_c": ("kN/m^(n+1)", 5.27), "track.pretension": ("kN", 2.5),
            "soil.delta": ("deg", 29.9)}
    for key, (unit, value) in want.items():
        assert t.loc[key, "unit"] == unit, key
        assert t.loc[key, "value"] == pytest.approx(value, rel=1e-9), key  # 10 digits
        assert t.loc[key, "step"] == pytest.approx(0.1 * value, rel=1e-9), key
    assert set(t["result_unit"]) == {"kN"}
    r = oat.table.set_index("name")
    np.testing.assert_allclose(t.loc[r.index, "swing"], r["swing"] / 1e3, rtol=1e-9)
    np.testing.assert_allclose(t.loc[r.index, "low_change"],
                               (r["low_result"] - r["base_result"]) / 1e3, rtol=1e-8,
                               atol=1e-12)
    head = [ln for ln in csv.read_text(encoding="utf-8").splitlines() if ln.startswith("#")]
    text = "\n".join(head)
    for part in ("# case: ", "case.toml", "# model: uniform", "# slip: 20 %",
                 "# keys moved: soil.c_a, soil.delta, soil.K, soil.n, soil.k_c, soil.k_phi, "
                 "track.pretension, track.drive_friction, track.wrap_angle: -10 % and +10 %",
                 "# Sobol indices: 16 × 11 = 176 evaluations, seed 0",
                 "# note: the case gives no sd"):
        assert part in text, part


def test_xlsx_is_a_formatted_sheet_with_a_native_tornado(written):
    from openpyxl.chart import BarChart

    _, xlsx, _ = written
    ws = openpyxl.load_workbook(xlsx)["Sensitivity"]
    cells = {c.value: c for row in ws.iter_rows() for c in row if isinstance(c.value, str)}
    assert "case.toml" in "".join(cells) and "keys moved" in cells and "notes" in cells
    header = cells["key"].row
    heads = [ws.cell(header, j).value for j in range(1, ws.max_column + 1)]
    assert heads[:4] == ["key", "what", "unit", "value"]
    assert "change at −step [kN]" in heads and "swing [kN]" in heads and "ST" in heads
    col = {h: j for j, h in enumerate(heads, start=1)}
    rows = {ws.cell(r, 1).value: r for r in range(header + 1, header + 10)}
    assert ws.cell(rows["soil.K"], col["unit"]).value == "mm"
    assert ws.cell(rows["soil.K"], col["value"]).value == pytest.approx(25.0, rel=1e-12)
    assert ws.cell(rows["soil.K"], col["swing [kN]"]).number_format == "#,##0.000"
    assert ws.column_dimensions["B"].width >= 20
    # print setup: A4 landscape, one page wide, a print area
    assert ws.page_setup.orientation == "landscape" and ws.page_setup.fitToWidth == 1
    assert ws.print_area and ws.sheet_properties.pageSetUpPr.fitToPage
    charts = ws._charts
    assert len(charts) == 2 and all(isinstance(ch, BarChart) for ch in charts)
    tornado = charts[0]
    assert tornado.type == "bar" and len(tornado.series) == 2
    refs = [s.val.numRef.f for s in tornado.series]
    letters = [openpyxl.utils.get_column_letter(col[h]) for h in ("change at −step [kN]",
                                                                    "change at +step [kN]")]
    assert [r.split("!")[1].split(":")[0].strip("$")[0] for r in refs] == letters
    assert [s.tx.v for s in tornado.series] == ["key at −10 %", "key at +10 %"]
    assert "±10 %" in tornado.title.tx.rich.p[0].r[0].t


def test_no_uncertainty_lists_the_keys_moved(written):
    _, _, out = written
    assert ("the case gives no uncertainty: soil.c_a, soil.delta, soil.K, soil.n, soil.k_c, "
            "soil.k_phi, track.pretension, track.drive_friction, track.wrap_angle each moved "
            "by -10 % and +10 % of its value") in out


def test_the_drive_limit_is_said(tmp_path, run_main):
    text = default_case_text().replace('pretension = "2.5 kN"', 'pretension = "1.8 kN"')
    path = tmp_path / "limited.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_main("sensitivity", path, "--slip", "0.2", "--model", "uniform",
                              "--samples", "0", "-o", tmp_path / "s.xlsx")
    assert code == 0, err
    assert "at slip 0.2 the drive limits the thrust" in out
    assert "soil.c_a, soil.delta, soil.K swing 0 for that reason" in out
    ws = openpyxl.load_workbook(tmp_path / "s.xlsx")["Sensitivity"]
    texts = [c.value for row in ws.iter_rows() for c in row if isinstance(c.value, str)]
    assert any("the drive limits the thrust at this slip: the soil's keys cannot move it" in t
               for t in texts)


def test_samples_zero_is_one_at_a_time_only(case_file, run_main):
    code, out, _ = run_main("sensitivity", case_file, "--slip", "0.2", "--model", "uniform",
                            "--keys", "K", "--samples", "0")
    assert code == 0 and "one at a time" in out and "Sobol" not in out, out


def test_correlated_case_warns_on_one_line(tmp_path, run_main):
    text = default_case_text()
    text = text.replace('c_a = "2.69 kPa"', 'c_a = { value = "2.69 kPa", sd = "0.2 kPa" }')
    text = text.replace('delta = "29.9 deg"', 'delta = { value = "29.9 deg", sd = "0.5 deg" }')
    text += '\n[correlation]\n"soil.c_a, soil.delta" = -0.9\n'
    path = tmp_path / "corr.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_main("sensitivity", path, "--slip", "0.2", "--model", "uniform",
                              "--samples", "16")
    # the reader reads uncertain values and [correlation] (issue 12): a user error here
    # (exit 2) is a regression of the reader or of the command, not a reason to skip
    assert code == 0, err
    lines = [ln for ln in err.splitlines() if ln.startswith("trackcalc: warning:")]
    assert len(lines) == 1 and "assume independent inputs" in lines[0]
    assert "case sd" in out


def test_correlated_case_warns_on_one_line_given_the_case(case_file, monkeypatch, run_main):
    import dataclasses

    from trackcalc.models.case import Uncertainty

    case = dataclasses.replace(default_case(), uncertainty=Uncertainty(
        ("soil.c_a", "soil.delta"), (200.0, 0.5), ((1.0, -0.9), (-0.9, 1.0))))
    monkeypatch.setattr(cli_sensitivity, "load_case_arg", lambda path: case)
    code, out, err = run_main("sensitivity", case_file, "--slip", "0.2", "--model", "uniform",
                              "--samples", "16")
    assert code == 0, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("trackcalc: warning: Sobol indices assume")
    assert "case sd" in out and "no uncertainty" not in out
    assert "independent marginals" in out


@pytest.mark.parametrize("argv, match", [
    (["--slip", "1.5"], "outside the valid range [0, 1]"),
    (["--slip", "abc"], "must be one slip"),
    (["--slip", "0.2", "--model", "tank"], "unknown model 'tank'"),
    (["--slip", "0.2", "--samples", "100"], "--samples 100 must be 0 (no Sobol"),
    (["--slip", "0.2", "--samples", "-1"], "e.g. 2"),
    (["--slip", "0.2", "--result", "speed", "--model", "uniform"], "unknown result 'speed'"),
    (["--slip", "0.2", "--keys", "nonsense", "--model", "uniform"], "not a case key"),
    (["--slip", "0.2", "-o", "out.txt"], "unknown output format '.txt'"),
    # issue 17's fuzz: 2^40 asked for an 80 TiB allocation, 2^20 ran without bound
    (["--slip", "0.2", "--samples", str(2 ** 40)], f"--samples {2 ** 40} is more than 65536"),
    (["--slip", "0.2", "--samples", str(2 ** 20)], "the most sensitivity --samples takes"),
    (["--slip", "0.2", "--seed", "-1"], "--seed -1 must be a whole number >= 0"),
    (["--slip", "0.2", "--samples", "100000"], "e.g. 65536"),
])
def test_errors_are_one_line(case_file, tmp_path, monkeypatch, argv, match, run_main):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_main("sensitivity", case_file, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("trackcalc: error:") and match in err
    assert not list(tmp_path.iterdir())  # nothing written


def test_bad_output_folder_fails_before_work(case_file, tmp_path, run_main):
    code, out, err = run_main("sensitivity", case_file, "--slip", "0.2", "-o",
                              tmp_path / "no" / "x.csv")
    assert code == 2 and "does not exist" in err and out == ""


def test_a_sobol_sample_beyond_the_memory_is_refused_before_any_work(case_file, monkeypatch,
                                                                     run_main):
    """The estimate (sobol_memory: the bootstrap's 2 x 999 numbers a base sample and the
    sets' columns) against half the machine's memory, here made 100 MB."""
    monkeypatch.setattr(cli_sensitivity, "memory_budget", lambda: 50_000_000)
    monkeypatch.setattr("trackcalc.cli.limits.memory_budget", lambda: 50_000_000)
    code, out, err = run_main("sensitivity", case_file, "--slip", "0.2", "--samples", "8192")
    assert code == 2 and err.count("\n") == 1, err
    # a case without uncertainty varies the soil's six keys and the drive's three
    keys = len(sensitivity_inputs(load_case(case_file), None))
    assert keys == 9
    need = cli_sensitivity.sobol_memory(8192, keys)
    assert (f"--samples 8192 of {keys} keys needs about {need / 1e6:.0f} MB of memory, more "
            "than half of this machine's 100 MB: give at most --samples 1024, or fewer --keys"
            ) in err
    assert cli_sensitivity.sobol_memory(1024, keys) <= 50_000_000 < \
        cli_sensitivity.sobol_memory(2048, keys)
    assert "one at a time" not in out  # before any work


#: The six keys a case without uncertainty varies in its soil (it varies the drive's three too)
SOIL_KEYS = "soil.c_a,soil.delta,soil.K,soil.n,soil.k_c,soil.k_phi"


def test_the_memory_estimate_lies_above_the_measured_peak():
    """tracemalloc sees numpy's buffers: the peak of a Sobol study of the soil's 6 keys at one
    slip and at three, against sobol_memory (an estimate that is meant to be at or above)."""
    import tracemalloc
    import warnings

    case = default_case()
    sobol_indices(case, "trapezoidal", 0.2, names="K", n=4)  # one-time caches out of the way
    for model, n, slips in (("trapezoidal", 4096, [0.2]), ("uniform", 2048, [0.1, 0.2, 0.3]),
                            ("rigid", 16, [0.2])):
        tracemalloc.start()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the case's correlations: not the point here
                sobol_indices(case, model, slips, n=n, names=SOIL_KEYS)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        need = cli_sensitivity.sobol_memory(n, 6, len(slips))
        assert peak <= need, (model, peak, need)
        if n > 1000:  # where the counts, not the fixed working memory, make the peak
            assert peak > 0.5 * need, (model, peak, need)
