"""Before/after comparison: every number trackcalc produces, at two commits.

Run from the repository root::

    python bench/compare_refactor.py --before e55e2fa          # this tree against e55e2fa
    python bench/compare_refactor.py --dump out.pkl             # only dump this tree

The script checks out ``--before`` in a temporary ``git worktree``, runs the
dump below on it (in a subprocess, with that tree first on ``sys.path``) and
on this tree, and compares the two. It uses only the public API and import
paths that every tree since the layered layout (dce9085) has: the layer
modules (``trackcalc.iotools.records``, ``.soiltoml``, ``.datafiles``), and
the workbook through :func:`room`, which takes it from ``trackcalc.reports``
where a tree has that layer and from ``trackcalc.iotools`` where not, so the
same code runs on both trees.

What is dumped, for the default case and eleven variants (soft and stiff
soil, K = 1 mm, n = 1.1, a hitch and an offset centre of gravity, a fixed
tilt, the three exit rules, a short track, several drive limits):

- ``sweep`` of all four models at 25 and at 7 odd slips, both sinkage modes;
- ``contact_profile`` of every model at two slips, both sinkage modes;
- the bevameter fits of the three sample records (estimates, standard
  errors, intervals, RMSE, R²) and the TOML they write;
- every cell of the calculation workbook (values and formula texts) and the
  checks the workbook states for its formulas;
- the command line's table and ``trackcalc init``'s file.

Numbers must agree to ``--rtol`` (1e-12) relative to the largest magnitude
of their column (so that a value of 1e-17 beside 1e4 is not compared alone);
strings, column names, shapes and dtypes must match exactly.  Exit code 0
when everything agrees, 1 otherwise, with the differences listed.
"""

from __future__ import annotations

import argparse
import os
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path

VARIANTS = {
    "default": {},
    "soft": {"soil__k_c": "2.0 kN/m^(n+1)", "soil__k_phi": "400 kN/m^(n+2)"},
    "stiff_K": {"soil__K": "1 mm"},
    "n_1.1": {"soil__n": 1.1, "soil__k_phi": "6000 kN/m^(n+2)", "soil__k_c": "10 kN/m^(n+1)"},
    "hitch_cg": {"vehicle__drawbar_height": "0.45 m", "vehicle__cg_ahead": "0.12 m"},
    "cg_behind": {"vehicle__cg_ahead": "-0.2 m", "vehicle__drawbar_height": "0.2 m"},
    "fixed_tilt": {"track__tilt": 2.5},
    "okello": {"track__exit_rule": "okello", "track__okello_C": 0.25},
    "karafiath": {"track__exit_rule": "karafiath"},
    "ratio_half": {"track__exit_ratio": 0.5},
    "drive_limited": {"track__pretension": "1.5 kN", "track__drive_friction": 0.3},
    "heavy_loss": {"track__internal_loss": 0.08, "vehicle__weight": "30 kN"},
}

MODELS = ["uniform", "trapezoidal", "rigid", "flexible"]
ODD_SLIPS = [0.0, 0.013, 0.05, 0.111, 0.2, 0.37, 0.6]


def room(name: str):
    """The module ``name`` (workbook, fieldbook, bandsheet, tables) of the tree imported.

    ``trackcalc.reports.<name>`` where the tree has a reports layer, else
    ``trackcalc.iotools.<name>`` (e55e2fa and the trees before it).  An import
    error inside the module itself is raised, not taken for a missing layer.  The
    layer is looked for in the folder of the ``trackcalc`` imported: an editable
    install's finder would otherwise answer ``trackcalc.reports`` from the
    checkout it was installed from, whichever tree is first on ``sys.path``.
    """
    import importlib
    from pathlib import Path

    import trackcalc

    for layer in ("reports", "iotools"):
        if not (Path(trackcalc.__file__).parent / layer).is_dir():
            continue
        try:
            return importlib.import_module(f"trackcalc.{layer}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name not in (f"trackcalc.{layer}", f"trackcalc.{layer}.{name}"):
                raise
    raise ModuleNotFoundError(f"neither trackcalc.reports.{name} nor trackcalc.iotools.{name}")


def _frame(df):
    return {"columns": list(df.columns), "dtypes": [str(t) for t in df.dtypes],
            "data": {c: df[c].to_numpy() for c in df.columns}}


def _fit(res):
    """A FitResult's numbers and texts (its callables left out)."""
    import dataclasses

    if res is None:
        return None
    out = {f.name: getattr(res, f.name) for f in dataclasses.fields(res)
           if not f.name.startswith("_")}
    out["summary"] = res.summary()
    return out


def _fits(obj):
    """A SinkageFit or ShearFit, its FitResults dumped field by field."""
    import dataclasses

    out = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, dict):
            out[f.name] = {k: (_fits(x) if dataclasses.is_dataclass(x) else x)
                           for k, x in v.items()}
        elif dataclasses.is_dataclass(v):
            out[f.name] = _fit(v) if hasattr(v, "summary") else _fits(v)
        else:
            out[f.name] = v
    return out


def dump() -> dict:
    """Every number and text the public API and the command line produce."""
    import io
    import warnings
    from contextlib import redirect_stdout

    import openpyxl

    import trackcalc
    from trackcalc import cli
    from trackcalc.iotools.datafiles import sample_records
    from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
    from trackcalc.iotools.soiltoml import fit_soil_toml

    workbook = room("workbook")

    warnings.simplefilter("ignore")
    out: dict = {}
    base = trackcalc.default_case()
    for vname, changes in VARIANTS.items():
        case = base.replace(**changes) if changes else base
        for sinkage in ("equilibrium", "chapter"):
            for slips, sname in ((None, "run"), (ODD_SLIPS, "odd")):
                for m in MODELS:
                    key = f"sweep/{vname}/{sinkage}/{sname}/{m}"
                    try:
                        out[key] = _frame(trackcalc.sweep(case, m, slips, sinkage=sinkage))
                    except trackcalc.TrackcalcError as exc:
                        out[key] = f"{type(exc).__name__}: {exc}"
            for m in MODELS:
                for s in (0.07, 0.3):
                    key = f"profile/{vname}/{sinkage}/{m}/{s}"
                    try:
                        out[key] = _frame(trackcalc.contact_profile(case, m, s, sinkage=sinkage))
                    except trackcalc.TrackcalcError as exc:
                        out[key] = f"{type(exc).__name__}: {exc}"
    # fits of the shipped sample records
    sink = read_sinkage_csv(sample_records("sinkage"))
    for joint in (True, False):
        fit = sink.fit(joint=joint)
        out[f"fit/sinkage/joint={joint}"] = {"fit": _fits(fit)}
        if joint:
            out[f"fit/sinkage/joint={joint}"]["toml"] = fit_soil_toml(fit)
    for kind, surface in (("shear-rubber", "rubber"), ("shear-steel", "steel")):
        rec = read_shear_csv(sample_records(kind))
        for method in ("peaks", "joint"):
            fit = rec.fit(surface=surface, method=method)
            out[f"fit/{kind}/{method}"] = {"fit": _fits(fit), "toml": fit_soil_toml(fit)}
    # the workbook, cell by cell
    with tempfile.TemporaryDirectory() as tmp:
        for vname in ("default", "hitch_cg", "okello"):
            case = base.replace(**VARIANTS[vname]) if VARIANTS[vname] else base
            for sinkage in (None, "chapter"):
                path = Path(tmp) / f"{vname}.xlsx"
                book = workbook.build_workbook(case, sinkage=sinkage)
                workbook.write_workbook(case, path, sinkage=sinkage)
                wb = openpyxl.load_workbook(path)
                cells = {}
                for ws in wb.worksheets:
                    for row in ws.iter_rows():
                        for c in row:
                            if c.value is not None:
                                v = c.value
                                if hasattr(v, "isoformat"):
                                    v = "<date>"
                                elif isinstance(v, str) and v.startswith("20") and ":" in v:
                                    v = "<timestamp>"
                                cells[f"{ws.title}!{c.coordinate}"] = v
                names = sorted(wb.defined_names.keys()) if hasattr(wb.defined_names, "keys") \
                    else sorted(d.name for d in wb.defined_names.definedName)
                checks = {k: {"expected": v.expected, "rtol": v.rtol, "atol": v.atol,
                              "exact": v.exact, "scale": v.scale}
                          for k, v in sorted(book.checks.items())}
                out[f"workbook/{vname}/{sinkage}"] = {"cells": cells, "names": names,
                                                      "sheets": wb.sheetnames, "checks": checks}
    # the command line
    with tempfile.TemporaryDirectory() as tmp:
        for args in (["run"], ["run", "--model", "trapezoidal,flexible", "--slip", "0:0.5:11"],
                     ["run", "--sinkage", "chapter"]):
            buf = io.StringIO()
            with redirect_stdout(buf):
                code = cli.main(args)
            out["cli/" + " ".join(args)] = (code, buf.getvalue())
        toml = Path(tmp) / "init.toml"
        with redirect_stdout(io.StringIO()):
            cli.main(["init", str(toml)])
        out["cli/init"] = toml.read_text()
    return out


# --------------------------------------------------------------------------- comparison

def _numeric(a):
    import numpy as np

    return isinstance(a, (int, float, np.number, np.ndarray)) and not isinstance(a, bool) and \
        (not isinstance(a, np.ndarray) or a.dtype.kind in "fiuc")


def compare(before, after, rtol, path="", diffs=None, worst=None):
    """Append a line to ``diffs`` for every difference; track the worst relative one."""
    import numpy as np

    diffs = [] if diffs is None else diffs
    worst = {"rel": 0.0, "where": ""} if worst is None else worst
    if isinstance(before, dict) and isinstance(after, dict):
        if set(before) != set(after):
            only_b = sorted(set(before) - set(after))[:5]
            only_a = sorted(set(after) - set(before))[:5]
            diffs.append(f"{path}: keys differ (before only {only_b}, after only {only_a})")
        for k in sorted(set(before) & set(after), key=str):
            compare(before[k], after[k], rtol, f"{path}/{k}", diffs, worst)
        return diffs, worst
    if isinstance(before, (list, tuple)) and isinstance(after, (list, tuple)):
        if len(before) != len(after):
            diffs.append(f"{path}: length {len(before)} -> {len(after)}")
            return diffs, worst
        if all(_numeric(x) for x in before) and all(_numeric(x) for x in after) and before:
            before, after = np.asarray(before, dtype=float), np.asarray(after, dtype=float)
        else:
            for i, (b, a) in enumerate(zip(before, after, strict=True)):
                compare(b, a, rtol, f"{path}[{i}]", diffs, worst)
            return diffs, worst
    if _numeric(before) and _numeric(after):
        b, a = np.asarray(before), np.asarray(after)
        if b.shape != a.shape:
            diffs.append(f"{path}: shape {b.shape} -> {a.shape}")
            return diffs, worst
        if b.dtype.kind in "iu" and a.dtype.kind in "iu":
            if not np.array_equal(b, a):
                diffs.append(f"{path}: integers differ")
            return diffs, worst
        b, a = b.astype(float), a.astype(float)
        same_nan = np.array_equal(np.isnan(b), np.isnan(a))
        if not same_nan:
            diffs.append(f"{path}: NaN pattern differs")
            return diffs, worst
        fin = np.isfinite(b) & np.isfinite(a)
        if not np.array_equal(b[~fin & ~np.isnan(b)], a[~fin & ~np.isnan(a)]):
            diffs.append(f"{path}: infinities differ")
        if fin.any():
            scale = np.max(np.abs(b[fin]))
            err = np.max(np.abs(b[fin] - a[fin]))
            rel = err / scale if scale > 0 else err
            if rel > worst["rel"]:
                worst.update(rel=float(rel), where=path)
            if rel > rtol:
                diffs.append(f"{path}: relative difference {rel:.3g} > {rtol:g}")
        return diffs, worst
    if isinstance(before, np.ndarray) or isinstance(after, np.ndarray):
        if np.asarray(before).tolist() != np.asarray(after).tolist():
            diffs.append(f"{path}: arrays differ")
        return diffs, worst
    if type(before) is not type(after) and not (isinstance(before, str) and isinstance(after, str)):
        diffs.append(f"{path}: type {type(before).__name__} -> {type(after).__name__} "
                     f"({before!r:.80} -> {after!r:.80})")
        return diffs, worst
    if before != after:
        diffs.append(f"{path}: {before!r:.200} -> {after!r:.200}")
    return diffs, worst


def _dump_tree(tree: Path, target: Path):
    env = dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
    code = ("import pickle, sys; sys.path.insert(0, sys.argv[1]); "
            "sys.path.insert(0, sys.argv[2]); import compare_refactor as c; "
            "pickle.dump(c.dump(), open(sys.argv[3], 'wb'))")
    subprocess.run([sys.executable, "-c", code, str(tree), str(Path(__file__).parent),
                    str(target)], check=True, env=env, cwd=tree)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", help="git revision to compare this tree with")
    ap.add_argument("--dump", help="only write this tree's dump to a pickle")
    ap.add_argument("--rtol", type=float, default=1e-12)
    args = ap.parse_args(argv)
    root = Path(__file__).resolve().parents[1]
    if args.dump:
        _dump_tree(root, Path(args.dump))
        return 0
    if not args.before:
        ap.error("give --before REV (or --dump FILE)")
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "before"
        subprocess.run(["git", "-C", str(root), "worktree", "add", "--detach", str(tree),
                        args.before], check=True, capture_output=True)
        try:
            _dump_tree(tree, Path(tmp) / "before.pkl")
        finally:
            subprocess.run(["git", "-C", str(root), "worktree", "remove", "--force", str(tree)],
                           check=False, capture_output=True)
        _dump_tree(root, Path(tmp) / "after.pkl")
        with open(Path(tmp) / "before.pkl", "rb") as f:
            before = pickle.load(f)
        with open(Path(tmp) / "after.pkl", "rb") as f:
            after = pickle.load(f)
    diffs, worst = compare(before, after, args.rtol)
    n_items = len(before)
    for d in diffs[:200]:
        print(d)
    print(f"{n_items} results compared ({args.before} -> this tree); largest relative "
          f"difference {worst['rel']:.3g} at {worst['where'] or '-'}; "
          f"{len(diffs)} difference(s) above rtol = {args.rtol:g} or in text")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
