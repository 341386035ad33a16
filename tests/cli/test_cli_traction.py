"""``trackcalc compare`` and ``trackcalc fit-traction`` on field-sized, messy records (issue 11)."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from trackcalc import cli, default_case
from trackcalc.analysis.synthetic import synthetic_traction
from trackcalc.iotools.casefile import default_case_text
from trackcalc.iotools.datafiles import sample_records

N_FIELD = 35_000
TRUTH = {"soil__K": "40 mm", "track__internal_loss": 0.05}


@pytest.fixture(scope="module")
def field(tmp_path_factory):
    """35,000 points at two loads, with 1 % lost drawbar pulls, 2 % negative slips
    and 0.5 % slips above 1 (a speed sensor that dropped out), as a logger writes them."""
    rng = np.random.default_rng(7)
    truth = default_case().replace(**TRUTH)
    frames = [synthetic_traction(truth.replace(vehicle__weight=w), "trapezoidal",
                                 rng.uniform(0.005, 0.5, N_FIELD // 2), seed=k, test=f"load{k}")
              for k, w in enumerate((24e3, 30e3))]
    df = pd.concat(frames, ignore_index=True)
    n = len(df)
    lost = rng.random(n) < 0.01
    braking = ~lost & (rng.random(n) < 0.02)
    above = ~lost & ~braking & (rng.random(n) < 0.005)
    df.loc[lost, "drawbar_pull_N"] = np.nan
    df.loc[braking, "slip"] = -rng.uniform(0.001, 0.03, int(braking.sum()))
    df.loc[above, "slip"] = rng.uniform(1.01, 3.0, int(above.sum()))
    folder = tmp_path_factory.mktemp("field")
    path = folder / "field.csv"
    with path.open("w", encoding="utf-8") as f:
        f.write("# synthetic field records for the test (trackcalc.analysis.synthetic)\n")
        df.to_csv(f, index=False, float_format="%.6g")
    case = folder / "case.toml"
    case.write_text(default_case_text(), encoding="utf-8")
    return {"csv": path, "case": case, "lost": int(lost.sum()), "braking": int(braking.sum()),
            "above": int(above.sum()), "n": n}


def count_in(text, kind):
    m = re.search(rf"(excluded|kept) (\d+) rows? with {kind}", text)
    return int(m.group(2)) if m else 0


def test_compare_35000_messy_points_reports_every_kind(field, capsys):
    code = cli.main(["compare", str(field["case"]), str(field["csv"]),
                     "--model", "trapezoidal,flexible"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert f"{field['n']} data rows" in out
    assert count_in(out, "negative slip") == field["braking"]
    assert count_in(out, "slip above 1") == field["above"]
    assert count_in(out, "missing drawbar_pull") == field["lost"]  # kept for the effort
    kept = field["n"] - field["braking"] - field["above"]
    rows = {m: re.search(rf"^{m}\s+drawbar pull\s+(\d+)", out, re.M) for m in
            ("trapezoidal", "flexible")}
    assert int(rows["trapezoidal"].group(1)) == kept - field["lost"]
    assert re.search(r"^flexible\s+tractive effort\s+" + str(kept) + r"\b", out, re.M)
    assert "largest interpolation error" in out  # the grid is stated, with its error
    assert err == ""


def test_fit_traction_35000_points_gives_back_the_truth(field, capsys):
    code = cli.main(["fit-traction", str(field["case"]), str(field["csv"]), "--model",
                     "trapezoidal", "--free", "K,internal_loss,c_a", "--loss", "soft_l1"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert count_in(out, "negative slip") == field["braking"]
    k = re.search(r"^\s+K\s+([\d.]+)\s+([\d.e-]+)\s+\[([\d.]+), ([\d.]+)\]\s+mm", out, re.M)
    assert k, out
    assert float(k.group(3)) <= 40.0 + 0.05 and float(k.group(4)) >= 40.0 - 0.05
    assert "robust loss soft_l1" in out
    assert "before calibration:" in out and "after calibration:" in out


def test_fit_traction_on_the_sample_with_runs_and_a_bad_option(capsys, tmp_path):
    sample = str(sample_records("traction"))
    case = tmp_path / "case.toml"
    case.write_text(default_case_text(), encoding="utf-8")
    code = cli.main(["fit-traction", str(case), sample, "--free", "c_a,delta", "--test",
                     "run1,run2"])
    out, err = capsys.readouterr()
    assert code == 0
    assert "determined only together" in err and "runs at different loads" in err
    for argv, message in (
            (["--free", "K", "--loss", "l3"], "--loss l3: unknown loss"),
            (["--free", "K", "--model", "tank"], "--model: unknown model 'tank'"),
            (["--free", "Kc"], "free parameter 'Kc' is not a case key"),
            (["--free", "K", "--f-scale", "3 m"], "--f-scale"),
            (["--free", "K", "--bins", "0"], "--bins 0"),
            (["--free", "K", "--test", "run9"], "no test 'run9'"),
            (["--free", "K", "-o", str(tmp_path / "x.docx")], "unknown output format")):
        code = cli.main(["fit-traction", str(case), sample] + argv)
        out, err = capsys.readouterr()
        assert code == 2, (argv, out, err)
        assert message in err and err.count("\n") == 1, (argv, err)


def test_compare_refuses_records_that_are_not_traction_records(tmp_path, capsys):
    case = tmp_path / "case.toml"
    case.write_text(default_case_text(), encoding="utf-8")
    code = cli.main(["compare", str(case), str(sample_records("sinkage"))])
    _, err = capsys.readouterr()
    assert code == 2 and "missing column: slip" in err and err.count("\n") == 1


def test_fit_traction_writes_the_keys_the_case_and_the_reports(field, tmp_path, capsys):
    keys, case_out, points = tmp_path / "keys.toml", tmp_path / "cal.toml", tmp_path / "p.csv"
    code = cli.main(["fit-traction", str(field["case"]), str(field["csv"]), "--free",
                     "K,internal_loss", "--toml", str(keys), "--case-toml", str(case_out),
                     "-o", str(points)])
    out, err = capsys.readouterr()
    assert code == 0, err
    text = keys.read_text(encoding="utf-8")
    assert "[soil]\nK = " in text and "[track]\ninternal_loss = " in text
    assert ", sd = " in text and "95 % interval" in text and "[correlation]" in text
    assert "Made by: trackcalc fit-traction" in text
    from trackcalc import load_case

    cal = load_case(case_out)
    k = float(re.search(r"^K = \{ value = ([^,]+),", text, re.M).group(1))
    assert cal.soil.K == k and abs(k - 0.040) < 0.001
    assert cal.uncertainty.names == ("soil.K", "track.internal_loss")
    df = pd.read_csv(points, comment="#")
    assert len(df) == 2 * (field["n"] - field["braking"] - field["above"]) - field["lost"]
    np.testing.assert_allclose(df["trapezoidal_residual_N"],
                               df["measured_N"] - df["trapezoidal_N"], rtol=0, atol=1e-6)
    # a second run refuses to overwrite, before any work, and leaves the files as they were
    before = keys.read_bytes()
    code = cli.main(["fit-traction", str(field["case"]), str(field["csv"]), "--free", "K",
                     "--toml", str(keys)])
    _, err = capsys.readouterr()
    assert code == 2 and "exists; use --force" in err and keys.read_bytes() == before


def test_compare_writes_a_workbook_and_a_plot(tmp_path, capsys):
    import openpyxl

    case = tmp_path / "case.toml"
    case.write_text(default_case_text(), encoding="utf-8")
    book, png = tmp_path / "report.xlsx", tmp_path / "plot.png"
    code = cli.main(["compare", str(case), str(sample_records("traction")), "--model",
                     "uniform,trapezoidal", "-o", str(book), "-o", str(png)])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert f"wrote {book}" in out and f"wrote {png}" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    wb = openpyxl.load_workbook(book)
    assert {"Summary", "Records"} <= set(wb.sheetnames)
    wb.close()


def test_a_plot_without_matplotlib_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "matplotlib" else real(name, *a))
    case = tmp_path / "case.toml"
    case.write_text(default_case_text(), encoding="utf-8")
    code = cli.main(["compare", str(case), str(sample_records("traction")), "-o",
                     str(tmp_path / "plot.png")])
    out, err = capsys.readouterr()
    assert code == 2 and "needs matplotlib" in err and out == ""
    assert list(tmp_path.iterdir()) == [case]
