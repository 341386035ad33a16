"""Tests of trackcalc.reports.tables: the command line's table, its options, and the fit tables."""

import numpy as np
import pandas as pd
import pytest

import trackcalc
from trackcalc import InputError
from trackcalc.core.parameters import MODEL_NAMES
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.terrain import table_4_1
from trackcalc.models.results import DIAGNOSTIC_COLUMNS, RESULT_COLUMNS
from trackcalc.reports.tables import (
    CLI_COLUMNS,
    COLUMNS,
    Column,
    format_fit_summaries,
    format_plate_fits,
    format_record_fits,
    format_records,
    format_table,
    format_table_4_1,
    format_table_4_1_at,
    format_two_plate,
)


def _table_before(df) -> str:
    """format_table as it was at 5a5cba7, verbatim: the command line's output must not change."""
    cols = [
        ("model", "model", "{:<12s}", None),
        ("slip", "slip %", "{:>7.1f}", 100.0),
        ("tractive_effort_N", "F_t kN", "{:>9.3f}", 1e-3),
        ("external_resistance_N", "R_e kN", "{:>8.3f}", 1e-3),
        ("internal_resistance_N", "R_i kN", "{:>8.3f}", 1e-3),
        ("motion_resistance_N", "R_r kN", "{:>8.3f}", 1e-3),
        ("drawbar_pull_N", "F_h kN", "{:>9.3f}", 1e-3),
        ("traction_coefficient", "C_ct %", "{:>7.1f}", 100.0),
        ("net_traction_ratio", "F_h/W %", "{:>8.1f}", 100.0),
        ("tractive_efficiency", "eta %", "{:>6.1f}", 100.0),
    ]
    widths = [len(fmt.format("x" if scale is None else 0.0)) for _, _, fmt, scale in cols]
    head = "  ".join(f"{label:>{w}s}" if i else f"{label:<{w}s}"
                     for i, ((_, label, _, _), w) in enumerate(zip(cols, widths, strict=True)))
    lines = [head, "-" * len(head)]
    for row in df.itertuples(index=False):
        d = row._asdict()
        cells = []
        for key, _, fmt, scale in cols:
            v = d[key]
            cells.append(fmt.format(v if scale is None else v * scale))
        flag = "  (drive limit)" if d.get("drive_limited") else ""
        lines.append("  ".join(cells) + flag)
    return "\n".join(lines)


@pytest.fixture(scope="module")
def sweeps():
    case = trackcalc.default_case()
    limited = case.replace(track__pretension="1.5 kN", track__drive_friction=0.3)
    slips = [0.0, 0.013, 0.05, 0.111, 0.2, 0.37, 0.6]
    return {
        "default": trackcalc.sweep(case, MODEL_NAMES),
        "chapter": trackcalc.sweep(case, ["rigid", "flexible"], slips, sinkage="chapter"),
        "limited": trackcalc.sweep(limited, MODEL_NAMES, slips),
    }


@pytest.fixture(scope="module")
def fits():
    sinkage = read_sinkage_csv(sample_records("sinkage"))
    rubber = read_shear_csv(sample_records("shear-rubber"))
    steel = read_shear_csv(sample_records("shear-steel"))
    return {"sinkage": sinkage, "rubber": rubber, "steel": steel, "sink_fit": sinkage.fit(),
            "two": sinkage.select(["A", "C"]).fit(), "rubber_fit": rubber.fit(surface="rubber"),
            "steel_fit": steel.fit(surface="steel")}


# --------------------------------------------------------------------------- format_table


@pytest.mark.parametrize("name", ["default", "chapter", "limited"])
def test_default_table_is_the_command_lines_table_unchanged(sweeps, name):
    assert format_table(sweeps[name]) == _table_before(sweeps[name])


def test_the_drive_limited_rows_are_flagged(sweeps):
    lines = format_table(sweeps["limited"]).splitlines()[2:]
    flagged = [ln.endswith("(drive limit)") for ln in lines]
    assert flagged == sweeps["limited"]["drive_limited"].tolist() and any(flagged)


def test_every_sweep_column_has_a_format():
    names = RESULT_COLUMNS + [column for _, column, _ in DIAGNOSTIC_COLUMNS]
    assert set(names) <= set(COLUMNS)
    assert list(CLI_COLUMNS) == RESULT_COLUMNS
    for col in COLUMNS.values():
        assert col.align in "<>" and col.width >= 1


def test_slips_select_rows_in_the_order_of_the_sweep(sweeps):
    df = sweeps["default"]  # 25 slips from 0 to 0.6: 0.1 is 0.1 + O(1e-17)
    text = format_table(df, ["model", "slip", "drawbar_pull_N"], slips=[0.3, 0.1])
    rows = [ln.split() for ln in text.splitlines()[2:]]
    assert [(r[0], float(r[1])) for r in rows] == [
        (m, s) for m in MODEL_NAMES for s in (10.0, 30.0)]
    ref = df[np.isclose(df.slip, 0.1) & (df.model == "rigid")].iloc[0]
    got = next(r for r in rows if r[0] == "rigid" and r[1] == "10.0")
    assert float(got[2]) == pytest.approx(ref.drawbar_pull_N / 1e3, abs=5e-4)


def test_a_slip_or_model_not_in_the_sweep_is_named(sweeps):
    with pytest.raises(InputError, match="slip 0.42 is not in the sweep"):
        format_table(sweeps["default"], slips=[0.1, 0.42])
    with pytest.raises(InputError, match="model 'wheeled' is not in the sweep"):
        format_table(sweeps["default"], models=["wheeled"])


def test_models_select_rows(sweeps):
    text = format_table(sweeps["default"], models="flexible", slips=[0.2])
    rows = text.splitlines()[2:]
    assert len(rows) == 1 and rows[0].startswith("flexible")


def test_unknown_column_is_named(sweeps):
    with pytest.raises(InputError, match="no column 'drawbar_pull'"):
        format_table(sweeps["default"], ["drawbar_pull"])


def test_decimals_by_column_and_for_all(sweeps):
    df = sweeps["default"]
    one = df[np.isclose(df.slip, 0.2) & (df.model == "uniform")]
    by_key = format_table(one, ["slip", "tractive_efficiency"],
                          decimals={"tractive_efficiency": 4}).splitlines()[2].split()
    assert by_key[0] == "20.0"
    assert by_key[1] == f"{100 * one.tractive_efficiency.iloc[0]:.4f}"
    every = format_table(one, ["model", "slip", "drawbar_pull_N"], decimals=1).splitlines()[2]
    assert every.split()[1:] == ["20.0", f"{one.drawbar_pull_N.iloc[0] / 1e3:.1f}"]


def test_vertical_force_ratio_needs_the_weight_and_is_one_in_equilibrium(sweeps):
    case = trackcalc.default_case()
    df = sweeps["default"]
    with pytest.raises(InputError, match="needs the vehicle weight"):
        format_table(df, ["model", "vertical_force_ratio"])
    text = format_table(df, ["model", "vertical_force_ratio"], models=["rigid", "flexible"],
                        weight=case.vehicle.weight)
    assert {ln.split()[1] for ln in text.splitlines()[2:]} == {"1.000"}
    chapter = sweeps["chapter"]
    text = format_table(chapter, ["model", "vertical_force_ratio"], weight=case.vehicle.weight)
    got = [float(ln.split()[1]) for ln in text.splitlines()[2:]]
    np.testing.assert_allclose(got, chapter.vertical_force_N / case.vehicle.weight, atol=5e-4)


def test_shown_drive_limited_column_replaces_the_flag(sweeps):
    text = format_table(sweeps["limited"], ["model", "slip", "drive_limited"])
    assert "(drive limit)" not in text and "True" in text and "False" in text


def test_columns_of_ones_own_and_column_objects(sweeps):
    df = pd.concat([sweeps["default"][sweeps["default"].model == "uniform"].head(2)
                    .assign(setting=s, ratio=r) for s, r in (("auto", 1 / 3), ("0.5 deg", 0.1))])
    text = format_table(df, ["setting", "ratio", Column("slip", "i", 6, ".3f")])
    head, rule, *rows = text.splitlines()
    assert head.split() == ["setting", "ratio", "i"] and set(rule) == {"-"}
    assert rows[0].split() == ["auto", "0.333333", "0.000"]
    assert rows[2].split() == ["0.5", "deg", "0.1", "0.000"]
    assert len({len(r) for r in rows}) == 1  # aligned


def test_heading_and_rows_have_one_width(sweeps):
    keys = [c for c in COLUMNS if c in sweeps["chapter"].columns]
    lines = format_table(sweeps["chapter"], keys).splitlines()
    assert len({len(ln) for ln in lines}) == 1


# --------------------------------------------------------------------------- records and fits


def test_format_records_describes_each_file(fits):
    text = format_records(fits["sinkage"], fits["rubber"])
    lines = text.splitlines()
    assert lines[0].startswith("sample_sinkage.csv: SYNTHETIC")
    assert lines[1] == "  plate A: rectangle b =  50.0 mm, 20 points to z = 80.0 mm"
    assert lines[4].startswith("sample_shear_rubber.csv: SYNTHETIC")
    assert lines[5] == "  record p10: p =  10.0 kPa, 31 points to j = 150.0 mm"
    assert len(lines) == 1 + 3 + 1 + 4


def test_format_plate_fits_shows_the_fits(fits):
    fit = fits["sink_fit"]
    rows = [ln.split() for ln in format_plate_fits(fit).splitlines()[1:]]
    assert [(r[0], r[2]) for r in rows] == [(p, m) for p in "ABC" for m in ("nls", "log")]
    a = fit.plates["A"].nls
    assert float(rows[0][3]) == pytest.approx(a["k"] / 1e3, abs=0.005)
    assert float(rows[0][6]) == pytest.approx(a["n"], abs=5e-5)
    assert rows[0][4] == f"[{a.interval('k')[0] / 1e3:.2f},"
    assert float(rows[0][9]) == pytest.approx(a.r_squared, abs=5e-6)


def test_format_two_plate_and_its_error(fits):
    two = fits["two"]
    first, second = format_two_plate(two).splitlines()
    assert first.startswith("plates A and C, joint fit:")
    assert f"k_c = {two.joint['k_c'] / 1e3:.6f}" in first
    assert f"k_c = {two.two_plate['k_c'] / 1e3:.6f}" in second
    assert first.index("k_c") == second.index("k_c")
    with pytest.raises(InputError, match="no two-plate check"):
        format_two_plate(fits["sink_fit"])  # three plate sizes


def test_format_record_fits_shows_each_record(fits):
    rows = [ln.split() for ln in
            format_record_fits(fits["rubber_fit"], fits["steel_fit"]).splitlines()[1:]]
    assert [(r[0], r[1]) for r in rows] == [(s, f"p{p}") for s in ("rubber", "steel")
                                            for p in (10, 20, 30, 40)]
    rf = fits["steel_fit"].records["p40"].fit
    assert float(rows[-1][3]) == pytest.approx(rf["tau_max"] / 1e3, abs=5e-4)
    assert float(rows[-1][6]) == pytest.approx(rf["K"] * 1e3, abs=5e-3)


def test_format_fit_summaries_expands_the_fit_sets(fits):
    r, s = fits["rubber_fit"], fits["steel_fit"]
    assert format_fit_summaries(r.line, s.line) == r.line.summary() + "\n" + s.line.summary()
    assert format_fit_summaries(r) == "\n".join(f.summary() for f in (r.line, r.K, r.joint))
    assert format_fit_summaries(fits["sink_fit"]) == fits["sink_fit"].joint.summary()
    with pytest.raises(InputError, match="no fit to show"):
        format_fit_summaries(fits["sinkage"])


def test_format_table_4_1_ratios(fits):
    text = format_table_4_1(fits["steel_fit"], fits["rubber_fit"], label="fitted")
    rows = [ln.split() for ln in text.splitlines()[1:]]
    t = table_4_1()
    # independent of the package's Coulomb lines: the coefficients of friction themselves
    ratio = np.tan(np.radians(t["delta"])) / np.tan(np.radians(t["phi"]))
    np.testing.assert_allclose([float(r[-2]) for r in rows[:3]], ratio, atol=5e-4)
    np.testing.assert_allclose([float(r[-1]) for r in rows[:3]], t["c_a"] / t["c"], atol=5e-4)
    s, r = fits["steel_fit"].line, fits["rubber_fit"].line
    assert rows[3][0] == "fitted"
    assert float(rows[3][-2]) == pytest.approx(
        np.tan(np.radians(r["delta"])) / np.tan(np.radians(s["phi"])), abs=5e-4)
    with pytest.raises(InputError, match="give no phi, c"):
        format_table_4_1(fits["rubber_fit"])


def test_format_table_4_1_at_gives_the_reason_outside_the_range():
    lines = format_table_4_1_at([21.6, 5.0]).splitlines()
    assert lines[0] == ("w = 21.6 %: c_a = 2.690 kPa, delta = 29.900 deg, c = 2.590 kPa, "
                        "phi = 31.100 deg")
    assert lines[1].startswith("w =  5.0 %: water content 5 % is outside the measured range")
