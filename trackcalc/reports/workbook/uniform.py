"""The Uniform sheet: the uniform-pressure model as live Excel formulas on the named inputs.

:func:`write_uniform` writes the closed form of the thrust integral (Wong's,
:func:`trackcalc.equations.contact.uniform_thrust`) and the losses, drawbar
pull and efficiency per slip, every number a formula on the Inputs sheet's
named cells (eqs. 2.1, 4.1–4.3, 4.9, 4.30, 4.32–4.35), so that the sheet and
its chart recalculate when an input or a slip is edited.
"""

from __future__ import annotations

import numpy as np

from ...equations.contact import uniform_thrust
from ...equations.pressure import uniform_pressure
from ...equations.resistance import track_compaction_resistance
from ...equations.soil import bekker_modulus, bekker_sinkage
from ...models.case import Case
from ...models.drive import drive_limit
from ..sheetlayout import column_letter, page_setup
from .cells import LINE_HEIGHT, Check, Writer, bold, number_format, wrapped_lines
from .formulas import (
    xl_bekker_modulus,
    xl_bekker_sinkage,
    xl_compaction_resistance,
    xl_drawbar_pull,
    xl_drive_limited,
    xl_friction_drive_limit,
    xl_friction_limit,
    xl_internal_resistance,
    xl_shear_factor,
    xl_shear_length_ratio,
    xl_track_load,
    xl_tractive_efficiency,
    xl_tractive_effort,
    xl_uniform_pressure,
)

__all__ = ["write_uniform"]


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
    Fmax = float(drive_limit(tr))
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
        ("friction-drive limit per track", "F_max", "uf_Fmax",
         xl_friction_drive_limit("in_pretension", "in_drive_friction", "in_wrap_angle"), Fmax,
         "N",
         "eq. 4.32 corrected (D3): T_0 (exp(mu theta_w) - 1)"),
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
        ("tractive effort per track F_t = MIN(F_s, F_max) [N]",
         xl_tractive_effort("{D}", "uf_Fmax"), "#,##0.000"),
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
    }
    scale = {c: (W if c in "IJKLM" else Wt if c in "DEFGH" else 1.0) for c in expected}
    first = hrow + 1
    for n, ii in enumerate(i):
        row = first + n
        w.value(ws, row, 1, float(ii), fmt="0.000", style="Input")
        letters = {L: f"{L}{row}" for L in "ABCDEFGHIJKLMNOPQ"}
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
                     "drive_limited": "Q"}}
