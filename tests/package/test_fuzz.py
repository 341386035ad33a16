"""A seeded fuzzer of our own: the error promise under mutated case files, records and workbooks.

Every input a user can hand trackcalc ends in one of two ways: results that
are finite and physically possible (no sinkage at or below the wheels'
axles), or one :class:`~trackcalc.TrackcalcError` whose message is a single
line.  Never another exception, a numpy RuntimeWarning, a NaN or a hang.
The mutations are drawn from a fixed seed, so a failure names its mutation
and reproduces; the counts keep the whole file to about half a minute.
"""

from __future__ import annotations

import io
import random
import warnings
import zipfile

import numpy as np
import pytest

import trackcalc
from trackcalc import TrackcalcError
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.workbook_reader import read_case_from_workbook
from trackcalc.reports.workbook import write_workbook

SEED = 20261216

#: Replacement values for a case-file key: numbers across the float range,
#: signs, specials, big integers, strings with and without units, wrong types.
VALUES = [
    "0", "-1", "1e-300", "5e-324", "1e300", "1e308", "-1e308", "nan", "inf", "-inf",
    "2147483648", "18446744073709551616", "1" + "0" * 320, "3", "0.5", "12", "400", "1e6",
    '"2.69 kPa"', '"635 mm"', '"28 deg"', '"3 %"', '"24 kN"', '"5.27 kN/m^(n+1)"', '"1 m"',
    '"2.69 kpa"', '"12 parsecs"', '"kPa"', '""', '"nan kPa"', '"1e400 Pa"', '"-5 mm"',
    "true", "[1, 2]", "{ a = 1 }", '"auto"', '"chapter"', '"okello"', '"x" ', "1979-05-27",
]


def _lines_with_keys(text):
    return [k for k, ln in enumerate(text.splitlines())
            if "=" in ln and not ln.lstrip().startswith("#") and not ln.lstrip().startswith("[")]


def mutate_case(text: str, rng: random.Random) -> str:
    lines = text.splitlines()
    keyed = _lines_with_keys(text)
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        k = rng.choice(keyed)
        key = lines[k].split("=", 1)[0]
        kind = rng.random()
        if kind < 0.75:
            lines[k] = f"{key}= {rng.choice(VALUES)}"
        elif kind < 0.85:
            lines[k] = ""  # a key left out
        elif kind < 0.92:
            lines.insert(k, lines[k])  # a key given twice: malformed TOML
        else:
            cut = rng.randrange(len(lines[k]) + 1)
            lines[k] = lines[k][:cut]  # a line cut short
    return "\n".join(lines) + "\n"


def _check_results(case, df):
    for model, rows in df.groupby("model"):
        numbers = rows.select_dtypes("number").astype(float)
        # a diagnostic another model fills is empty (NaN) for this one: leave it out
        filled = numbers.loc[:, ~numbers.isna().all()]
        assert set(trackcalc.RESULT_COLUMNS[1:]) <= set(filled.columns), model
        bad = [c for c in filled if not np.isfinite(filled[c]).all()]
        assert not bad, f"{model}: NaN or inf in {bad}"
        assert (rows["max_sinkage_m"] < case.track.wheel_radius).all(), "sinkage past the wheels"


def _run_case(path, models):
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # numpy's overflow/invalid: a defect
        warnings.simplefilter("ignore", UserWarning)  # plausibility warnings are allowed
        try:
            case = trackcalc.load_case(path)
            df = trackcalc.sweep(case, models, [0.0, 0.05, 0.3, 0.6])
        except TrackcalcError as exc:
            assert "\n" not in str(exc), str(exc)
            return "refused"
    _check_results(case, df)
    return "computed"


@pytest.mark.parametrize("models, count", [(["uniform", "trapezoidal"], 800),
                                           (["rigid", "flexible"], 120)])
def test_mutated_case_files(tmp_path, models, count):
    rng = random.Random(f"{SEED}-{models}")
    base = trackcalc.default_case_text()
    outcomes = {"refused": 0, "computed": 0}
    for k in range(count):
        text = mutate_case(base, rng)
        path = tmp_path / f"case_{k}.toml"
        path.write_text(text, encoding="utf-8")
        try:
            outcomes[_run_case(path, models)] += 1
        except Exception as exc:  # noqa: BLE001 - the reproducer is the point
            pytest.fail(f"mutation {k} ({type(exc).__name__}: {exc}):\n{text}")
    # the mutations reach both ends: many refusals, and valid variants computed
    assert outcomes["refused"] > count // 4 and outcomes["computed"] > count // 20, outcomes


def mutate_csv(text: str, rng: random.Random) -> str:
    lines = text.splitlines()
    data = [k for k, ln in enumerate(lines) if ln and not ln.startswith("#")]
    for _ in range(rng.choice([1, 2, 4])):
        k = rng.choice(data)
        cells = lines[k].split(",")
        kind = rng.random()
        if kind < 0.6:
            cells[rng.randrange(len(cells))] = rng.choice(
                ["", "nan", "-1", "1e400", "abc", "0", "1,5", '"', "3_2.74", "１２", "inf",
                 "-0", "1e-320", "   ", "9" * 400])
            lines[k] = ",".join(cells)
        elif kind < 0.75:
            lines[k] = ",".join(cells[:-1])  # a cell missing
        elif kind < 0.85:
            lines[k] = lines[k].replace(",", ";")  # a European separator
        elif kind < 0.92:
            del lines[k]
        else:
            lines.insert(k, lines[k])  # a duplicated row
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("kind", ["sinkage", "shear-rubber", "shear-steel"])
def test_mutated_records(tmp_path, kind):
    rng = random.Random(f"{SEED}-{kind}")
    base = sample_records(kind).read_text(encoding="utf-8")
    reader = read_sinkage_csv if kind == "sinkage" else read_shear_csv
    surface = {"shear-rubber": "rubber", "shear-steel": "steel"}.get(kind)
    for k in range(120):
        text = mutate_csv(base, rng)
        path = tmp_path / f"rec_{k}.csv"
        path.write_text(text, encoding="utf-8")
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            warnings.simplefilter("ignore", UserWarning)  # FitWarning: allowed
            try:
                rec = reader(path)
                fit = rec.fit() if surface is None else rec.fit(surface)
            except TrackcalcError as exc:
                assert "\n" not in str(exc), str(exc)
                continue
            except Exception as exc:  # noqa: BLE001
                pytest.fail(f"record mutation {k} ({type(exc).__name__}: {exc}):\n{text}")
        assert all(np.isfinite(v) for v in fit.soil.values()), (k, fit.soil)


def test_damaged_workbooks(tmp_path):
    rng = random.Random(f"{SEED}-xlsx")
    good = tmp_path / "good.xlsx"
    write_workbook(trackcalc.default_case(), good, models="uniform", node_slip=None)
    raw = good.read_bytes()
    members = zipfile.ZipFile(good).namelist()
    variants = []
    for _ in range(60):  # a flipped bit anywhere
        b = bytearray(raw)
        pos = rng.randrange(len(b))
        b[pos] ^= 1 << rng.randrange(8)
        variants.append(("flip", bytes(b)))
    for name in members:  # one member cut in half
        out = io.BytesIO()
        with zipfile.ZipFile(good) as zi, zipfile.ZipFile(out, "w") as zo:
            for n in members:
                d = zi.read(n)
                zo.writestr(n, d[: len(d) // 2] if n == name else d)
        variants.append((f"truncated {name}", out.getvalue()))
    for _ in range(6):  # the file cut short
        variants.append(("cut", raw[: rng.randrange(len(raw))]))
    for k, (what, data) in enumerate(variants):
        path = tmp_path / f"bad_{k}.xlsx"
        path.write_bytes(data)
        try:
            case = read_case_from_workbook(path)
        except TrackcalcError as exc:
            assert "\n" not in str(exc) and str(path) in str(exc), str(exc)
            continue
        except Exception as exc:  # noqa: BLE001
            pytest.fail(f"workbook {k} ({what}): {type(exc).__name__}: {exc}")
        assert isinstance(case, trackcalc.Case)


def test_mutated_case_files_through_the_command_line(tmp_path, capsys):
    # what a user runs: exit 0 with a table, or exit 2 with one error line (and perhaps
    # warning lines before it); never a traceback, never another exit status
    from trackcalc.cli import main

    rng = random.Random(f"{SEED}-cli")
    base = trackcalc.default_case_text()
    codes = {0: 0, 2: 0}
    for k in range(120):
        text = mutate_case(base, rng)
        path = tmp_path / f"cli_{k}.toml"
        path.write_text(text, encoding="utf-8")
        out = tmp_path / f"cli_{k}.csv"
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            try:
                code = main(["run", str(path), "--model", "uniform,trapezoidal,rigid",
                             "--slip", "0:0.6:4", "-o", str(out)])
            except BaseException as exc:  # noqa: BLE001 - SystemExit included
                pytest.fail(f"cli mutation {k}: {type(exc).__name__}: {exc}\n{text}")
        captured = capsys.readouterr()
        assert code in codes, (k, code, captured.err)
        codes[code] += 1
        lines = captured.err.splitlines()
        if code == 2:
            assert lines and lines[-1].startswith("trackcalc: error: "), (k, captured.err)
            assert all(ln.startswith("trackcalc: warning: ") for ln in lines[:-1]), k
            assert not out.exists() and not list(tmp_path.glob(f".cli_{k}.csv.*"))
        else:
            assert all(ln.startswith("trackcalc: warning: ") for ln in lines), k
            df = __import__("pandas").read_csv(out)
            assert np.isfinite(df[trackcalc.RESULT_COLUMNS[1:]].to_numpy(dtype=float)).all()
    assert codes[0] > 10 and codes[2] > 30, codes


def mutate_traction(text: str, rng: random.Random) -> str:
    """mutate_csv, plus the header's units and field-like values (weights, huge slips)."""
    text = mutate_csv(text, rng)
    lines = text.splitlines()
    head = next(k for k, ln in enumerate(lines) if ln and not ln.startswith("#"))
    r = rng.random()
    if r < 0.08:  # a unit nobody knows, or a column twice
        lines[head] = lines[head].replace(rng.choice(["_kN", "_pct", "weight_kN"]),
                                          rng.choice(["_lbf", "", "_kN,drawbar_pull_N"]), 1)
    elif r < 0.16:
        data = [k for k in range(head + 1, len(lines)) if lines[k]]
        k = rng.choice(data)
        cells = lines[k].split(",")
        if len(cells) >= 3:  # the weight: zero, negative, absurd
            cells[2] = rng.choice(["0", "-24", "1e12", "0.0001", "nan"])
            lines[k] = ",".join(cells)
    return "\n".join(lines) + "\n"


def test_mutated_traction_records(tmp_path):
    """Mutated traction records through the reader, a comparison of two models and a
    calibration: a one-line error, or finite metrics and estimates."""
    from trackcalc.analysis import calibrate_traction, compare_traction
    from trackcalc.iotools.traction import read_traction_records

    rng = random.Random(f"{SEED}-traction")
    base = sample_records("traction").read_text(encoding="utf-8")
    case = trackcalc.default_case()
    outcomes = {"refused": 0, "computed": 0}
    for k in range(120):
        text = mutate_traction(base, rng)
        path = tmp_path / f"traction_{k}.csv"
        path.write_text(text, encoding="utf-8")
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            warnings.simplefilter("ignore", UserWarning)  # FitWarning: allowed
            try:
                rec = read_traction_records(path)
                cmp = compare_traction(case, rec, ["uniform", "trapezoidal"])
                fit = calibrate_traction(case, rec, "uniform", "K") if k % 4 == 0 else None
            except TrackcalcError as exc:
                assert "\n" not in str(exc), str(exc)
                outcomes["refused"] += 1
                continue
            except Exception as exc:  # noqa: BLE001
                pytest.fail(f"traction mutation {k} ({type(exc).__name__}: {exc}):\n{text}")
        outcomes["computed"] += 1
        cols = [c for c in cmp.points if c.endswith("_N")]
        assert np.isfinite(cmp.points[cols].to_numpy()).all(), k
        assert np.isfinite(cmp.metrics["rmse_N"]).all(), k
        if fit is not None:
            assert np.isfinite(fit.fit.estimates).all(), k
    assert outcomes["refused"] > 5 and outcomes["computed"] > 60, outcomes
