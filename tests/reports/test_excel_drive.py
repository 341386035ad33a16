"""The drive on the live Uniform sheet, recalculated by LibreOffice (issue 18).

The sheet computes the drive limit of the case's tensioner (an IF on the tensioner cell),
the drive utilisation, the required pretension, and where the belt slips on the drive
wheel the soil slip (five Newton steps in cells on the closed form of the thrust) and the
belt slip.  LibreOffice recalculates them to trackcalc's values: 1e-9 relative (slips with
1e-12 absolute besides: a belt slip just above the limit is a small difference of two
slips), for both tensioners and for cases where the drive limits lightly and heavily.
The soil slip of the sheet's chain is also checked, without LibreOffice, against an
independent root find of the closed form (brentq to 1e-15).
"""

from __future__ import annotations

import excel_helpers as xh  # tests/excel_helpers.py
import numpy as np
import pytest
from scipy.optimize import brentq

import trackcalc
from trackcalc.core.errors import StickSlipWarning
from trackcalc.equations.contact import uniform_thrust
from trackcalc.models.drive import drive_limit
from trackcalc.reports import workbook
from trackcalc.reports.workbook.uniform import NEWTON_STEPS, newton_chain

#: The drive's columns of the sweep on the Uniform sheet: (sweep column, header start).
DRIVE_COLUMNS = {
    "drive_limit_N": "drive limit F_max (vehicle)",
    "drive_utilisation": "drive utilisation",
    "required_pretension_N": "required pretension per track",
    "soil_slip": "soil slip i_s",
    "belt_slip": "belt slip on the drive wheel",
}

pytestmark = pytest.mark.filterwarnings("ignore::trackcalc.core.errors.StickSlipWarning")

SLIPS = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4, 0.6, 1.0]


def cases():
    """Both tensioners, the drive not limiting, limiting from 2 % and from below 1 %."""
    default = trackcalc.default_case()
    return {
        "constant": default,  # the drive never limits up to 100 % slip
        "locked": default.replace(track__tensioner="locked"),  # from about 1.8 %
        "locked_front": default.replace(track__tensioner="locked", track__tight_share=0.76),
        "weak": default.replace(track__pretension="600 N"),  # constant, from about 1.1 %
        "heavy": default.replace(track__pretension="150 N", track__tensioner="locked",
                                 track__tight_share=0.3),  # the soil at a fraction of 1 %
        # once the belt slips the drive passes the kinetic limit (and warns: stick-slip)
        "kinetic": default.replace(track__tensioner="locked", track__drive_friction_kinetic=0.4),
    }


def _reference_soil_slip(case, slip):
    """The soil slip from the closed form by brentq, independently of the sheet's chain."""
    s, tr, law = case.soil, case.track, case.shear_law
    limit = float(drive_limit(tr))
    slipping = limit if tr.drive_friction_kinetic is None else float(
        drive_limit(tr, tr.drive_friction_kinetic))

    def thrust(i):
        return float(uniform_thrust(i, case.track_load, tr.contact_length, tr.width,
                                    law.cohesion, law.angle, s.K))

    if thrust(slip) <= limit:
        return slip
    return brentq(lambda i: thrust(i) - slipping, 0.0, slip, xtol=1e-300, rtol=1e-15,
                  maxiter=500)


@pytest.mark.parametrize("name", ["locked", "weak", "heavy"])
def test_thenewton_chain_finds_the_soil_slip(name):
    """After the chain's five steps the soil slip agrees with a root find to 1e-13 relative
    (the steps before: the error falls quadratically, the reason five are enough)."""
    case = cases()[name]
    s, tr, law = case.soil, case.track, case.shear_law
    flim = tr.width * tr.contact_length * law.cohesion + case.track_load * np.tan(
        np.radians(law.angle))
    limit = float(drive_limit(tr))
    slip = np.array([i for i in SLIPS if i > 0.0])
    ref = np.array([_reference_soil_slip(case, i) for i in slip])
    limited = ref < slip
    assert limited.any()
    chain = newton_chain(np.full(slip.shape, limit / flim), case)
    assert len(chain) == NEWTON_STEPS + 1
    x_ref = ref * tr.contact_length / s.K
    errors = [float(np.max(np.abs(x - x_ref)[limited] / x_ref[limited])) for x in chain]
    assert errors[-1] < 1e-13, errors
    assert errors[-2] < 1e-6, errors  # four steps already close; the fifth reaches round-off
    assert errors[0] > errors[2] > errors[-1] or errors[0] < 1e-13


def test_the_package_agrees_with_the_reference_soil_slip():
    for name, case in cases().items():
        df = trackcalc.sweep(case, "uniform", SLIPS)
        ref = np.array([_reference_soil_slip(case, i) for i in SLIPS])
        assert np.allclose(df["soil_slip"].to_numpy(), ref, rtol=1e-9, atol=1e-13), name


@pytest.fixture(scope="module")
def recalculated(tmp_path_factory):
    """Each case's uniform workbook and the default one with every model, by LibreOffice."""
    xh.require_soffice()
    folder = tmp_path_factory.mktemp("drive-in")
    books, paths = {}, {}
    for name, case in cases().items():
        books[name] = workbook.build_workbook(case, models=["uniform", "trapezoidal"],
                                              slip=SLIPS, node_slip=0.2)
        paths[name] = folder / f"{name}.xlsx"
        books[name].workbook.save(paths[name])
    out = xh.recalculate(list(paths.values()), tmp_path_factory.mktemp("drive-out"))
    return books, {n: xh.load_values(o) for n, o in zip(paths, out, strict=True)}


@pytest.mark.parametrize("name", list(cases()))
def test_every_formula_cell_matches_trackcalc(recalculated, name):
    books, values = recalculated
    bad = xh.compare(books[name], values[name])
    assert not bad, "\n".join(bad[:20])


def _uniform_columns(ws):
    """{sweep column: column letter} of the Uniform sheet's drive columns, and the first row."""
    hrow = next(r for r in range(1, 80) if ws.cell(row=r, column=1).value == "slip i [-]")
    letters = {}
    for c in range(1, ws.max_column + 1):
        head = str(ws.cell(row=hrow, column=c).value or "")
        for key, start in DRIVE_COLUMNS.items():
            if head.startswith(start):
                letters[key] = ws.cell(row=hrow, column=c).column_letter
    assert set(letters) == set(DRIVE_COLUMNS), letters
    return letters, hrow + 1


@pytest.mark.parametrize("name", list(cases()))
def test_the_uniform_sheet_computes_the_drive_as_trackcalc(recalculated, name):
    _, values = recalculated
    case = cases()[name]
    df = trackcalc.sweep(case, "uniform", SLIPS)
    ws = values[name]["Uniform"]
    letters, first = _uniform_columns(ws)
    for n, rec in enumerate(df.itertuples(index=False)):
        for key, col in letters.items():
            want = getattr(rec, key)
            atol = 1e-12 if key.endswith("slip") else 0.0
            assert ws[f"{col}{first + n}"].value == pytest.approx(want, rel=1e-9, abs=atol), \
                (name, rec.slip, key)
        # the identity of the two slips, in the sheet's own numbers
        i_s, s_b = (ws[f"{letters[k]}{first + n}"].value for k in ("soil_slip", "belt_slip"))
        assert (1 - rec.slip) == pytest.approx((1 - i_s) * (1 - s_b), rel=1e-14, abs=1e-15)


def test_the_cases_exercise_the_branches(recalculated):
    _, values = recalculated
    limited = {}
    for name in cases():
        ws = values[name]["Uniform"]
        letters, first = _uniform_columns(ws)
        belt = [ws[f"{letters['belt_slip']}{first + n}"].value for n in range(len(SLIPS))]
        limited[name] = sum(b > 0 for b in belt)
    assert limited["constant"] == 0
    assert limited["locked"] >= 6 and limited["weak"] >= 6 and limited["heavy"] >= 8
    # the locked limit is the lower: the IF took the tensioner's branch
    rows = {n: values[n]["Uniform"] for n in ("constant", "locked")}
    fmax = {n: next(ws.cell(row=r, column=3).value for r in range(1, 40)
                    if ws.cell(row=r, column=2).value == "F_max") for n, ws in rows.items()}
    assert fmax["constant"] == pytest.approx(9526.193452, rel=1e-9)
    assert fmax["locked"] == pytest.approx(3278.971013, rel=1e-9)


def test_results_and_node_sheets_carry_the_drive(recalculated):
    _, values = recalculated
    wb = values["locked"]
    res = wb["Results"]
    heads = [str(res.cell(row=4, column=c).value) for c in range(1, res.max_column + 1)]
    for start in ("soil slip i_s", "belt slip on the drive wheel", "drive limit F_max",
                  "drive utilisation", "required pretension per track"):
        assert sum(h.startswith(start) for h in heads) == 2, start  # uniform and trapezoidal
    ws = wb["Trapezoidal"]
    labels = {ws.cell(row=r, column=1).value for r in range(1, 80)}
    for label in ("soil slip (the slip of the node table)", "belt slip on the drive wheel",
                  "drive utilisation", "required pretension per track",
                  "friction-drive limit (vehicle)"):
        assert label in labels, label


def test_the_kinetic_case_warns_and_the_sheet_passes_the_kinetic_limit(recalculated):
    with pytest.warns(StickSlipWarning, match="stick and slip"):
        trackcalc.sweep(cases()["kinetic"], "uniform", SLIPS)
    _, values = recalculated
    ws = values["kinetic"]["Uniform"]
    named = {ws.cell(row=r, column=2).value: ws.cell(row=r, column=3).value
             for r in range(1, 40)}
    tr = cases()["kinetic"].track
    assert named["F_slip"] == pytest.approx(float(drive_limit(tr, 0.4)), rel=1e-9)
    assert named["F_slip"] < named["F_max"]
