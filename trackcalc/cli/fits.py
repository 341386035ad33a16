"""``trackcalc fit-sinkage`` and ``fit-shear``: soil values from bevameter records.

``trackcalc fit-sinkage FILE.csv [--toml OUT.toml]`` fits k_c, k_phi and n
to plate-sinkage records (section 4.2), ``trackcalc fit-shear FILE.csv
[--surface rubber|steel] [--toml OUT.toml]`` fits K and c_a, delta (or c,
phi) to shear-plate records (section 4.3).  Both print the estimates with
their intervals and write the fitted ``[soil]`` table as ``{ value, sd }``.

A fitted value that no case file takes (a negative delta or c_a, from a
shear stress that falls as the normal pressure rises) is printed with its
warning, but not written to ``--toml``: the command then ends with one error
line, exit status 2, and no file (a snippet that ``trackcalc run`` refuses
is no soil).
"""

from __future__ import annotations

import warnings

from ..core.errors import CaseFileError
from ..core.parameters import parameter
from ..core.version import __version__
from ..fitting import SURFACES
from ..iotools.atomic import OutputTransaction
from ..iotools.records import read_shear_csv, read_sinkage_csv
from ..iotools.soiltoml import fit_soil_toml
from .common import print_fit_warnings, toml_target
from .console import say

__all__ = ["cmd_fit_sinkage", "cmd_fit_shear"]


def _est(fit, name, scale, fmt):
    """``estimate [lo, hi]`` of one parameter, in display units."""
    lo, hi = fit.interval(name)
    v = fit[name]
    return f"{v / scale:{fmt}} [{lo / scale:{fmt}}, {hi / scale:{fmt}}]"


def _fit_header(args, command, what):
    pct = f"{100 * args.confidence:g} %"
    return [f"[soil] values fitted by trackcalc {__version__} ({command}) from {args.file}:",
            what, f"SI units (angles in degrees); sd: the standard error; {pct} intervals in the "
            "comments; [correlation]: the fit's correlations.",
            "Merge into the [soil] and [correlation] tables of a case file (docs/case-file.md, "
            "Uncertain values)."]


def _check_soil_values(soil, out) -> None:
    """Refuse to write to ``--toml`` a fitted value outside its key's valid range."""
    for key, value in soil.items():
        p = parameter("soil", key)
        if not p.within(value):
            raise CaseFileError(f"--toml {out} not written: the fitted [soil] {key} = "
                                f"{value:.6g} {p.unit} is outside the valid range "
                                f"{p.range_text()} {p.unit} of a case file (see the warnings "
                                "above; check the records)")


def cmd_fit_sinkage(args, outputs: OutputTransaction) -> int:
    """``trackcalc fit-sinkage``: each plate's k and n, and k_c, k_phi, n jointly."""
    if args.per_plate and args.toml:
        raise CaseFileError("--toml needs k_c and k_phi, which --per-plate does not fit")
    out = toml_target(args, outputs)
    records = read_sinkage_csv(args.file, min_plate_sizes=1 if args.per_plate else 2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = records.fit(joint=not args.per_plate, confidence=args.confidence)
    pct = f"{100 * args.confidence:g} %"
    say(f"trackcalc {__version__}: fit-sinkage {args.file}")
    say(f"each plate, p = k z^n (eq. 2.1); k in kN/m^(n+2), {pct} intervals in brackets")
    head = (f"{'plate':<12}{'b mm':>8}{'points':>7}  {'method':<7}{'k':>32}  {'n':>26}"
            f"{'R²':>10}")
    say(head)
    say("-" * len(head))
    for pf in fit.plates.values():
        for method, r in (("nls", pf.nls), ("log", pf.log)):
            say(f"{pf.label:<12.12}{1e3 * pf.width:>8.4g}{r.n_points:>7d}  {method:<7}"
                f"{_est(r, 'k', 1e3, '.2f'):>32}  {_est(r, 'n', 1.0, '.4f'):>26}"
                f"{r.r_squared:>10.6f}")
    say("(nls: nonlinear least squares; log: Wong's weighted log-linear fit)")
    if fit.joint is not None:
        say()
        say(fit.joint.summary())
        if fit.two_plate is not None:
            t = fit.two_plate
            say(f"  two-plate closed form at n = {t['n']:.6g}: k_c = {t['k_c'] / 1e3:.6g} "
                f"kN/m^(n+1), k_phi = {t['k_phi'] / 1e3:.6g} kN/m^(n+2)")
    print_fit_warnings(caught)
    if out is not None:
        _check_soil_values(fit.soil, out)
        n_sizes = len(set(records.width.tolist()))
        text = fit_soil_toml(fit, _fit_header(
            args, "fit-sinkage", f"k_c, k_phi, n jointly over {n_sizes} plate sizes by "
            "nonlinear least squares (eq. 2.1)."))
        outputs.write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        outputs.commit()
        say(f"wrote {out}")
    return 0


def cmd_fit_shear(args, outputs: OutputTransaction) -> int:
    """``trackcalc fit-shear``: each record's tau_max and K, the line through the peaks."""
    out = toml_target(args, outputs)
    records = read_shear_csv(args.file)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = records.fit(surface=args.surface, method=args.method, confidence=args.confidence)
    c_name, angle_name = SURFACES[args.surface]
    pct = f"{100 * args.confidence:g} %"
    say(f"trackcalc {__version__}: fit-shear {args.file} ({args.surface})")
    say(f"each record, tau = tau_max (1 - exp(-j/K)) (eqs. 2.6, 4.2); {pct} intervals in "
        "brackets")
    head = (f"{'record':<12}{'p kPa':>9}{'points':>7}  {'tau_max kPa':>28}  {'K mm':>26}"
            f"{'R²':>10}")
    say(head)
    say("-" * len(head))
    for rf in fit.records.values():
        r = rf.fit
        say(f"{rf.label:<12.12}{rf.normal_pressure / 1e3:>9.4g}{r.n_points:>7d}  "
            f"{_est(r, 'tau_max', 1e3, '.3f'):>28}  {_est(r, 'K', 1e-3, '.2f'):>26}"
            f"{r.r_squared:>10.6f}")
    for result in (fit.line, fit.K, fit.joint):
        say()
        say(result.summary())
    source = ("the joint fit" if args.method == "joint"
              else f"the line through the peaks{' and the mean K' if 'K' in fit.soil else ''}")
    say()
    say(f"[soil] values from {source}: " + ", ".join(
        f"{k} = {v:.6g}" for k, v in fit.soil.items()) + " (SI, degrees)")
    print_fit_warnings(caught)
    if out is not None:
        _check_soil_values(fit.soil, out)
        what = ("rubber on soil (eqs. 4.1, 4.2)" if args.surface == "rubber"
                else "soil on soil, steel grousers (eqs. 2.6, 2.11)")
        text = fit_soil_toml(fit, _fit_header(
            args, "fit-shear", f"{c_name}, {angle_name} of {what}, from {source}."))
        outputs.write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        outputs.commit()
        say(f"wrote {out}")
    return 0
