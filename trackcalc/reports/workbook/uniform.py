"""The Uniform sheet: the uniform-pressure model as live Excel formulas on the named inputs.

:func:`write_uniform` writes the closed form of the thrust integral (Wong's,
:func:`trackcalc.equations.contact.uniform_thrust`) and the losses, drawbar
pull and efficiency per slip, every number a formula on the Inputs sheet's
named cells (eqs. 2.1, 4.1–4.3, 4.9, 4.30, 4.32–4.35), so that the sheet and
its chart recalculate when an input or a slip is edited.  The drive: the limit
of the case's tensioner (constant or locked), the utilisation, the required
pretension and, where the belt slips on the drive wheel, the soil's slip, by
:data:`NEWTON_STEPS` Newton steps in cells on the closed form of the thrust,
and the belt's slip (docs/excel.md, docs/model.md section 3.8).
"""

from __future__ import annotations

import numpy as np

from ...equations.contact import uniform_thrust
from ...equations.pressure import uniform_pressure
from ...equations.resistance import track_compaction_resistance
from ...equations.soil import bekker_modulus, bekker_sinkage
from ...models.case import Case
from ...models.drive import drive_limit, drive_tight_share
from ..sheetlayout import column_letter, page_setup
from .cells import LINE_HEIGHT, Check, Writer, bold, number_format, wrapped_lines
from .formulas import (
    xl_bekker_modulus,
    xl_bekker_sinkage,
    xl_belt_friction_factor,
    xl_belt_slip,
    xl_compaction_resistance,
    xl_drawbar_pull,
    xl_drive_limited,
    xl_drive_utilisation,
    xl_friction_limit,
    xl_internal_resistance,
    xl_required_pretension,
    xl_shear_factor,
    xl_shear_length_ratio,
    xl_slipping_friction,
    xl_soil_slip,
    xl_soil_slip_newton_step,
    xl_soil_slip_start,
    xl_tensioner_drive_limit,
    xl_tensioner_share,
    xl_track_load,
    xl_tractive_efficiency,
    xl_tractive_effort,
    xl_uniform_pressure,
)

__all__ = ["write_uniform", "NEWTON_STEPS", "newton_chain"]

#: Newton steps in cells for the soil slip at which the uniform track's mean shear factor
#: S(x) = 1 - (1 - e^-x)/x equals t = F_t/F_lim.  From x_0 = MAX(2t, t/(1-t)), left of the
#: root, the steps on the rising, concave S climb to it without overshooting, and
#: quadratically: over t in (1e-8, 0.999) the largest relative error in x is 3e-6 after
#: three steps, 6e-12 after four and 3e-14 (the conditioning of S, round-off) after five;
#: on the default case with a locked tensioner 1.1e-8 after four, 6e-16 after five
#: (docs/excel.md, tests/reports/test_excel_drive.py).
NEWTON_STEPS = 5

#: The per-slip table's columns (1-based) of the Newton chain's last step, the soil slip and
#: the belt slip: after the 17 columns A-Q of the thrust and the performance, R-U the drive,
#: V the chain's start.
_X_LAST_COL, _SOIL_SLIP_COL, _BELT_SLIP_COL = (22 + NEWTON_STEPS, 23 + NEWTON_STEPS,
                                               24 + NEWTON_STEPS)


def _flim_note(case: Case) -> str:
    if case.shear_law.law == "soil":
        return "eq. 2.11 over the contact: b L c + W_t tan(phi) ([track] shear = soil)"
    return "eq. 4.1 over the contact: b L c_a + W_t tan(delta)"


def _ri_header(case: Case) -> str:
    if case.track.internal_resistance_rule == "wong":
        return "internal resistance per track R_i = Wong's R_in / n_t [N]"
    return "internal resistance per track R_i = f_i F_t [N]"


def write_uniform(w: Writer, ws, case: Case, df):
    """The Uniform sheet; returns where its per-slip results are, for the Results sheet."""

    s, tr, v = case.soil, case.track, case.vehicle
    nt, W, Wt = v.tracks, v.weight, case.track_load
    _X_LAST, _SOIL_SLIP, _BELT_SLIP = (column_letter(c) for c in (
        _X_LAST_COL, _SOIL_SLIP_COL, _BELT_SLIP_COL))
    w.title(ws, "Uniform pressure model — closed form, every result a live formula "
            "(eqs. 2.1, 4.1–4.3, 4.9, 4.30, 4.32–4.35)",
            "Change an input (sheet Inputs) or a slip (column A): every cell and chart "
            "recalculates. Per track first, then the vehicle (× n_t tracks).")
    k = float(bekker_modulus(s.k_c, s.k_phi, tr.width))
    p = float(uniform_pressure(Wt, tr.width, tr.contact_length))
    z = float(bekker_sinkage(p, s.k_c, s.k_phi, s.n, tr.width))
    Re = float(track_compaction_resistance(Wt, tr.width, tr.contact_length, s.k_c, s.k_phi, s.n))
    # eq. 4.1 over the contact area b L under the uniform pressure
    Flim = tr.width * tr.contact_length * float(case.shear_law.strength(p))
    a = float(drive_tight_share(tr))
    E = float(np.exp(tr.drive_friction * np.radians(tr.wrap_angle)))
    Fmax = float(drive_limit(tr))
    mu_slip = tr.drive_friction if tr.drive_friction_kinetic is None else \
        tr.drive_friction_kinetic
    E_slip = float(np.exp(mu_slip * np.radians(tr.wrap_angle)))
    Fslip = float(drive_limit(tr, mu_slip))
    derived = [
        ("load on one track", "W_t", "uf_Wt", xl_track_load("in_weight", "in_tracks"), Wt, "N",
         "D1: W_t = W / n_t"),
        ("ground pressure", "p", "uf_p", xl_uniform_pressure("uf_Wt", "in_width",
                                                             "in_contact_length"), p, "Pa",
         "eq. 4.3: p = W_t/(b L)"),
        ("Bekker modulus", "k", "uf_k", xl_bekker_modulus("in_k_c", "in_k_phi", "in_width"), k,
         "N/m^(n+2)",
         "eq. 2.1: k = k_c/b + k_phi"),
        ("sinkage", "z", "uf_z", xl_bekker_sinkage("uf_p", "uf_k", "in_n"), z, "m",
         "eq. 2.1 inverted: z = (p/k)^(1/n)"),
        ("compaction resistance per track", "R_e", "uf_Re",
         xl_compaction_resistance("uf_z", "uf_k", "in_n", "in_width"), Re, "N",
         "eq. 4.30: R_e = b k z^(n+1)/(n+1)"),
        ("friction limit of the thrust", "F_lim", "uf_Flim",
         xl_friction_limit("in_width", "in_contact_length", "shear_cohesion", "uf_Wt",
                           "shear_angle"),
         Flim, "N", _flim_note(case)),
        ("belt-friction ratio of the drive", "E", "uf_E",
         xl_belt_friction_factor("in_drive_friction", "in_wrap_angle"), E, "-",
         "Euler–Eytelwein: E = exp(mu theta_w), tight over slack side"),
        ("tight share in use", "a", "uf_a", xl_tensioner_share("in_tensioner", "in_tight_share"),
         a, "-", "a = tight_share for a locked tensioner, 0 for a constant one"),
        ("friction-drive limit per track", "F_max", "uf_Fmax",
         xl_tensioner_drive_limit("in_tensioner", "in_pretension", "uf_E", "in_tight_share"),
         Fmax, "N",
         "eq. 4.32 corrected (D3): T_0 (E - 1); locked: T_0 (E - 1)/(1 + a (E - 1))"),
        ("drive friction once the belt slips", "mu_s", "uf_mu_slip",
         xl_slipping_friction("in_drive_friction_kinetic", "in_drive_friction"), mu_slip, "-",
         "drive_friction_kinetic if given, else drive_friction"),
        ("belt-friction ratio once the belt slips", "E_s", "uf_E_slip",
         xl_belt_friction_factor("uf_mu_slip", "in_wrap_angle"), E_slip, "-",
         "E_s = exp(mu_s theta_w)"),
        ("what the drive passes while the belt slips, per track", "F_slip", "uf_Fslip",
         xl_tensioner_drive_limit("in_tensioner", "in_pretension", "uf_E_slip",
                                  "in_tight_share"), Fslip, "N",
         "the limit with mu_s: F_max unless a kinetic friction is given"),
    ]
    for j, h in enumerate(("quantity", "symbol", "value", "unit", "equation"), start=1):
        w.header(ws, 4, j, h)
    r = 5
    for label, sym, name, text, val, unit, eq in derived:
        ws.cell(row=r, column=1, value=label)
        ws.cell(row=r, column=2, value=sym)
        w.formula(ws, r, 3, text, Check(val, atol=1e-15 * max(abs(val), 1.0)),
                  fmt=number_format(unit))
        ws.cell(row=r, column=4, value=unit)
        ws.cell(row=r, column=5, value=eq)
        w.name(name, ws, r, 3)
        r += 1
    r += 1
    ws.cell(row=r, column=1, value="Per slip. Slips (column A) are values you may edit.").font \
        = bold()
    r += 1
    cols = [
        ("slip i [-]", None, "0.000"),
        ("i L / K [-]", xl_shear_length_ratio("{A}", "in_contact_length", "in_K"), "0.000000"),
        ("mean shear factor 1 - K/(iL) (1 - exp(-iL/K)) [-]", xl_shear_factor("{B}"),
         "0.000000000"),
        ("soil thrust per track F_s [N]", "uf_Flim*{C}", "#,##0.000"),
        ("tractive effort per track F_t = F_s, or F_slip where F_s > F_max [N]",
         xl_tractive_effort("{D}", "uf_Fmax", "uf_Fslip"), "#,##0.000"),
        ("compaction resistance per track R_e [N]", "uf_Re", "#,##0.000"),
        (_ri_header(case), xl_internal_resistance("{E}"), "#,##0.000"),
        ("drawbar pull per track F = F_t - R_e - R_i [N]", xl_drawbar_pull("{E}", "{F}", "{G}"),
         "#,##0.000"),
        ("tractive effort F_t [N]", "in_tracks*{E}", "#,##0.000"),
        ("external resistance R_e [N]", "in_tracks*{F}", "#,##0.000"),
        ("internal resistance R_i [N]", "in_tracks*{G}", "#,##0.000"),
        ("motion resistance R_r = R_e + R_i [N]", "{J}+{K}", "#,##0.000"),
        ("drawbar pull F_h [N]", "in_tracks*{H}", "#,##0.000"),
        ("traction coefficient C_ct = F_t/W [-]", "{I}/in_weight", "0.000000"),
        ("net traction ratio F_h/W [-]", "{M}/in_weight", "0.000000"),
        ("tractive efficiency (F_h/F_t)(1 - i) [-]", xl_tractive_efficiency("{M}", "{I}", "{A}"),
         "0.000000"),
        ("drive limited", xl_drive_limited("{D}", "uf_Fmax"), None),
        ("drive limit F_max (vehicle) [N]", "in_tracks*uf_Fmax", "#,##0.000"),
        ("drive utilisation F_s/F_max [-]", xl_drive_utilisation("{D}", "uf_Fmax"), "0.000000"),
        ("required pretension per track T_0 = F_s (1/(E - 1) + a) [N]",
         xl_required_pretension("{D}", "uf_E", "uf_a"), "#,##0.000"),
        ("mean shear factor the soil works at t = F_t/F_lim [-]", "IF(uf_Flim>0,{E}/uf_Flim,0)",
         "0.000000000"),
        ("Newton start x_0 = MAX(2t, t/(1-t)) [-]", xl_soil_slip_start("{U}"), "0.000000"),
        *((f"Newton step x_{k} [-]", xl_soil_slip_newton_step(f"{{{column_letter(21 + k)}}}",
                                                             "{U}"), "0.000000")
          for k in range(1, NEWTON_STEPS + 1)),
        ("soil slip i_s = x K/L where the belt slips, else i [-]",
         xl_soil_slip("{D}", "uf_Fmax", f"{{{_X_LAST}}}", "in_K", "in_contact_length", "{A}"),
         "0.000000"),
        ("belt slip on the drive wheel s_b = (i - i_s)/(1 - i_s) [-]",
         xl_belt_slip("{A}", f"{{{_SOIL_SLIP}}}"), "0.000000"),
    ]
    hrow = r
    for j, (h, _, _) in enumerate(cols, start=1):
        w.header(ws, hrow, j, h)
    i = df["slip"].to_numpy(dtype=float)
    # the closed form that the sheet's formulas evaluate (the sweep's F_s is its quadrature)
    law = case.shear_law
    Fs = uniform_thrust(i, Wt, tr.contact_length, tr.width, law.cohesion, law.angle, s.K)
    Ft = df["tractive_effort_N"].to_numpy(dtype=float)
    expected = {
        "B": i * tr.contact_length / s.K,
        "C": Fs / Flim,
        "D": Fs,
        "E": Ft / nt,
        "F": df["external_resistance_N"].to_numpy(dtype=float) / nt,
        "G": df["internal_resistance_N"].to_numpy(dtype=float) / nt,
        "H": df["drawbar_pull_N"].to_numpy(dtype=float) / nt,
        "I": Ft,
        "J": df["external_resistance_N"].to_numpy(dtype=float),
        "K": df["internal_resistance_N"].to_numpy(dtype=float),
        "L": df["motion_resistance_N"].to_numpy(dtype=float),
        "M": df["drawbar_pull_N"].to_numpy(dtype=float),
        "N": df["traction_coefficient"].to_numpy(dtype=float),
        "O": df["net_traction_ratio"].to_numpy(dtype=float),
        "P": df["tractive_efficiency"].to_numpy(dtype=float),
        "Q": np.where(df["drive_limited"].to_numpy(dtype=bool), "yes", "no"),
        "R": df["drive_limit_N"].to_numpy(dtype=float),
        "S": df["drive_utilisation"].to_numpy(dtype=float),
        "T": df["required_pretension_N"].to_numpy(dtype=float),
        "U": Ft / nt / Flim if Flim > 0 else 0.0 * Ft,
        _SOIL_SLIP: df["soil_slip"].to_numpy(dtype=float),
        _BELT_SLIP: df["belt_slip"].to_numpy(dtype=float),
    }
    chain = newton_chain(expected["U"], case)
    chain_cols = [column_letter(22 + k) for k in range(len(chain))]
    expected.update(zip(chain_cols, chain, strict=True))
    # forces to 1e-13 of the weight; slips and the chain's x to 1e-12 absolute besides the
    # relative 1e-9 (a belt slip just above the limit is a small difference of two slips)
    scale = {c: (W if c in ("I", "J", "K", "L", "M", "R") else Wt if c in "DEFGHT" else
                 10.0 if c in chain_cols or c in (_SOIL_SLIP, _BELT_SLIP) else 1.0)
             for c in expected}
    first = hrow + 1
    for n, ii in enumerate(i):
        row = first + n
        w.value(ws, row, 1, float(ii), fmt="0.000", style="Input")
        letters = {column_letter(j): f"{column_letter(j)}{row}" for j in range(1, len(cols) + 1)}
        for j, (_, text, fmt) in enumerate(cols[1:], start=2):
            L = column_letter(j)
            ex = expected[L][n]
            ex = str(ex) if L == "Q" else float(ex)
            chk = Check(ex) if L == "Q" else Check(ex, atol=1e-13 * scale[L])
            w.formula(ws, row, j, text.format(**letters), chk, fmt=fmt)
    ws.freeze_panes = ws.cell(row=first, column=2)
    ws.column_dimensions["A"].width = 32
    for j in range(2, len(cols) + 1):
        ws.column_dimensions[column_letter(j)].width = 13
    ws.row_dimensions[hrow].height = LINE_HEIGHT * max(
        wrapped_lines(h, 13, bold=True) for h, _, _ in cols[1:]) + 2
    last = first + len(i) - 1
    page_setup(ws, f"A1:{column_letter(len(cols))}{last}", title_rows=f"{hrow}:{hrow}")
    return {"first": first, "last": first + len(i) - 1,
            "cols": {"slip": "A", "tractive_effort_N": "I", "external_resistance_N": "J",
                     "internal_resistance_N": "K", "motion_resistance_N": "L",
                     "drawbar_pull_N": "M", "traction_coefficient": "N",
                     "net_traction_ratio": "O", "tractive_efficiency": "P",
                     "drive_limited": "Q", "drive_limit_N": "R", "drive_utilisation": "S",
                     "required_pretension_N": "T", "soil_slip": _SOIL_SLIP,
                     "belt_slip": _BELT_SLIP}}


def newton_chain(target, case: Case):
    """x_0, ..., x_N of the sheet's Newton chain for S(x) = t, in double precision as its
    cells compute them (each chain cell's check; the last gives the soil slip where the belt
    slips).  S is the closed form of the thrust over the friction limit, its Taylor branch
    included (:func:`~trackcalc.equations.contact.uniform_thrust` at i = x K/L); the slope
    S'(x) is the chain's numerical method (the cells' series below x = 0.05)."""
    s, tr, law = case.soil, case.track, case.shear_law
    L, K = tr.contact_length, s.K
    t = np.asarray(target, dtype=float)
    # the friction limit over the contact, as the sheet's uf_Flim (eq. 4.1 or 2.11)
    flim = tr.width * L * float(law.strength(float(uniform_pressure(case.track_load, tr.width,
                                                                     L))))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = np.maximum(2.0 * t, t / (1.0 - t))
        out = [x]
        for _ in range(NEWTON_STEPS):
            # the steps stay left of the root, x <= i L/K; min(., 1) only absorbs round-off
            Fs = uniform_thrust(np.minimum(x * K / L, 1.0), case.track_load, L, tr.width,
                                law.cohesion, law.angle, K)
            S = Fs / flim
            series = 0.5 - x * (1 / 3 - x * (1 / 8 - x * (1 / 30 - x * (1 / 144 - x * (
                1 / 840 - x / 5760)))))
            slope = np.where(x < 0.05, series, (1.0 - (1.0 + x) * np.exp(-x)) / x**2)
            x = x - (S - t) / slope
            out.append(x)
    return out
