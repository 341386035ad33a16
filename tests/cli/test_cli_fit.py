"""The fit-sinkage and fit-shear commands: tables, the [soil] snippet, and clean failures."""

import tomllib

import pytest
from isolation import loaded_modules  # tests/isolation.py

import trackcalc
from trackcalc import load_case
from trackcalc.cli import main
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.soiltoml import case_text

SINKAGE = str(sample_records("sinkage"))
RUBBER = str(sample_records("shear-rubber"))
STEEL = str(sample_records("shear-steel"))


def test_fit_sinkage_prints_intervals_and_writes_the_soil_table(tmp_path, run_main):
    out_toml = tmp_path / "soil.toml"
    code, out, err = run_main("fit-sinkage", SINKAGE, "--toml", str(out_toml))
    assert code == 0 and err == ""
    fit = read_sinkage_csv(SINKAGE).fit()
    for word in ("plate", "nls", "log", "k_c", "k_phi", "95 % interval", "kN/m^(n+1)",
                 f"wrote {out_toml}"):
        assert word in out, word
    row = next(ln for ln in out.splitlines() if ln.startswith("A ") and " nls " in ln)
    assert f"{fit.plates['A'].nls['k'] / 1e3:.2f}" in row
    text = out_toml.read_text()
    assert text.startswith("# [soil] values fitted by trackcalc") and "fit-sinkage" in text
    soil = tomllib.loads(text)["soil"]
    assert {k: v["value"] for k, v in soil.items()} == fit.soil  # every digit
    assert {k: v["sd"] for k, v in soil.items()} == {
        k: fit.joint.standard_error(k) for k in fit.soil}
    # the snippet goes straight into a case: the default's rubber keys plus the fit
    rubber = 'c_a = "2.69 kPa"\ndelta = 29.9\nK = "25 mm"\n'
    path = tmp_path / "case.toml"
    path.write_text(case_text(text.replace("[soil]\n", "[soil]\n" + rubber)))
    case = load_case(path)
    assert case.soil.k_c == fit.soil["k_c"] and case.soil.n == fit.soil["n"]
    assert case.uncertainty.names == ("soil.n", "soil.k_c", "soil.k_phi")
    assert case.uncertainty.correlation[1][2] == float(fit.joint.correlation[0, 1])
    df = trackcalc.sweep(case, "uniform", [0.2])
    assert df["drawbar_pull_N"].iloc[0] > 0


def test_fit_sinkage_two_plates_prints_the_closed_form(tmp_path, run_main):
    lines = [ln for ln in sample_records("sinkage").read_text().splitlines()
             if not ln.startswith("B,")]
    two = tmp_path / "two.csv"
    two.write_text("\n".join(lines) + "\n")
    code, out, _ = run_main("fit-sinkage", str(two))
    assert code == 0
    assert "two-plate closed form at n = " in out


@pytest.mark.parametrize("surface, keys", [("rubber", {"c_a", "delta", "K"}),
                                           ("steel", {"c", "phi"})])
@pytest.mark.parametrize("method", ["peaks", "joint"])
def test_fit_shear_surfaces_and_methods(tmp_path, surface, keys, method, run_main):
    out_toml = tmp_path / "shear.toml"
    path = RUBBER if surface == "rubber" else STEEL
    code, out, err = run_main("fit-shear", path, "--surface", surface, "--method", method,
                              "--toml", str(out_toml))
    assert code == 0 and err == ""
    fit = read_shear_csv(path).fit(surface, method)
    soil = tomllib.loads(out_toml.read_text())["soil"]
    assert set(soil) == keys and {k: v["value"] for k, v in soil.items()} == fit.soil
    assert all(v["sd"] > 0 for v in soil.values())
    for word in ("record", "tau_max kPa", "K mm", "through the peaks", "joint", "p10"):
        assert word in out, word


def test_fit_shear_default_is_rubber_peaks(run_main):
    code, out, _ = run_main("fit-shear", RUBBER)
    assert code == 0
    assert "(rubber)" in out and "c_a + p tan delta" in out
    assert "[soil] values from the line through the peaks and the mean K" in out


def test_fit_warnings_go_to_stderr_and_the_command_succeeds(tmp_path, run_main):
    # two plates whose k barely differ and a low-pressure noise: k_c comes out negative
    rows = ["plate,width_mm,sinkage_mm,pressure_kPa"]
    for label, width, ps in (("A", 50, (30.0, 48.0, 64.0)), ("B", 100, (31.0, 49.0, 65.0))):
        rows += [f"{label},{width},{z},{p}" for z, p in zip((10, 20, 30), ps, strict=True)]
    path = tmp_path / "neg.csv"
    path.write_text("\n".join(rows) + "\n")
    code, out, err = run_main("fit-sinkage", str(path), "--toml", str(tmp_path / "s.toml"))
    assert code == 0
    assert "trackcalc: warning: all plates: k_c = " in err and "is negative" in err
    assert (tmp_path / "s.toml").exists()


def test_per_plate_fits_one_plate(tmp_path, run_main):
    lines = [ln for ln in sample_records("sinkage").read_text().splitlines()
             if not ln.startswith(("B,", "C,"))]
    one = tmp_path / "one.csv"
    one.write_text("\n".join(lines) + "\n")
    code, out, err = run_main("fit-sinkage", str(one), "--per-plate")
    assert code == 0 and "k_c" not in out and " nls " in out
    code, _, err = run_main("fit-sinkage", str(one), "--per-plate", "--toml",
                            str(tmp_path / "x.toml"))
    assert code == 2 and "--per-plate" in err
    assert not (tmp_path / "x.toml").exists()


BAD = [
    # (command, file text, words of the one-line error)
    ("fit-sinkage", "plate,width_mm,pressure_kPa\nA,50,10\n",
     ["line 1, column sinkage_<m|cm|mm>: missing column"]),
    ("fit-sinkage", "width_mm,sinkage_mm,pressure_kPa\n50,10,12\n50,x,20\n",
     ["line 3, column sinkage_mm: 'x' is not a number"]),
    ("fit-sinkage", "width_mm,sinkage_mm,pressure_kPa\n50,10,12\n50,-20,20\n",
     ["line 3, column sinkage_mm: the sinkage must be > 0, not -20"]),
    ("fit-sinkage", "width_mm,sinkage_mm,pressure_kPa\n0,10,12\n50,20,20\n",
     ["line 2, column width_mm: the plate width must be > 0, not 0"]),
    ("fit-sinkage", "width_mm,sinkage_mm,pressure_kPa\n50,10,12\n50,20,20\n50,30,26\n",
     ["lines 2-4, column width_mm: 1 plate size (b = 50 mm)", "2 or more sizes"]),
    ("fit-shear", "test,normal_pressure_kPa,displacement_mm,shear_stress_kPa\n"
     "a,10,0,0\na,10,5,3\na,10,5,4\n",
     ["line 4, column displacement_mm: the displacement of record 'a' does not increase"]),
    ("fit-shear", "normal_pressure_kPa,displacement_mm\n10,0\n",
     ["line 1, column shear_stress_<Pa|kPa|MPa>: missing column"]),
]


@pytest.mark.parametrize("command, text, words", BAD, ids=[b[2][0][:40] for b in BAD])
def test_bad_records_fail_with_one_line_and_write_nothing(tmp_path, command, text, words, run_main):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    out_toml = tmp_path / "out.toml"
    code, out, err = run_main(command, str(path), "--toml", str(out_toml))
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"trackcalc: error: {path}, line")
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv"]


def test_existing_output_is_kept_unless_forced(tmp_path, run_main):
    out_toml = tmp_path / "soil.toml"
    out_toml.write_text("keep me\n")
    code, _, err = run_main("fit-shear", RUBBER, "--toml", str(out_toml))
    assert code == 2 and "exists; use --force" in err
    assert out_toml.read_text() == "keep me\n"
    code, _, _ = run_main("fit-shear", RUBBER, "--toml", str(out_toml), "--force")
    assert code == 0 and "c_a = " in out_toml.read_text()
    code, _, err = run_main("fit-shear", RUBBER, "--toml", str(tmp_path / "no" / "x.toml"))
    assert code == 2 and "does not exist" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["soil.toml"]  # no temporary left


def test_bad_options(capsys, tmp_path, run_main):
    code, _, err = run_main("fit-shear", RUBBER, "--confidence", "1.5")
    assert code == 2 and "confidence = 1.5" in err
    with pytest.raises(SystemExit) as info:
        main(["fit-shear", RUBBER, "--surface", "wood"])
    assert info.value.code == 2
    assert "invalid choice: 'wood'" in capsys.readouterr().err
    code, _, err = run_main("fit-sinkage", str(tmp_path / "missing.csv"))
    assert code == 2 and "missing.csv: cannot read the file" in err


def test_console_entry_point_and_existing_commands(capsys):
    """The real entry point in a fresh interpreter; the fit commands (trackcalc.fitting,
    the record readers of trackcalc.iotools) load none of the user-layer libraries
    (STYLE.md)."""
    code = "import sys; from trackcalc.cli import main; sys.exit(main(sys.argv[1:]))"
    _, r = loaded_modules(code, ("matplotlib", "ipywidgets", "IPython", "openpyxl"),
                          "fit-shear", STEEL, "--surface", "steel")  # ends LOADED [...]
    assert r.returncode == 0, r.stderr
    assert "c + p tan phi through the peaks" in r.stdout
    assert "LOADED []" in r.stdout
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    for command in ("run", "init", "fit-sinkage", "fit-shear"):
        assert command in out
