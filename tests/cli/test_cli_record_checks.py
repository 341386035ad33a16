"""fit-sinkage, fit-shear, compare and fit-traction on records that are not what their
columns say (issue 17, fuzz findings): a warning line naming the column, or one error line
and no file; never an absurd soil with exit 0 in silence."""

from trackcalc.iotools.datafiles import sample_records


def edited(tmp_path, kind, edit, name="rec.csv"):
    """A sample record file with ``edit(header, rows)`` applied (rows: lists of cells)."""
    lines = sample_records(kind).read_text(encoding="utf-8").splitlines()
    head = next(k for k, ln in enumerate(lines) if not ln.startswith("#"))
    header = lines[head].split(",")
    rows = [ln.split(",") for ln in lines[head + 1:]]
    edit(header, rows)
    path = tmp_path / name
    path.write_text("\n".join(lines[:head] + [",".join(header)] + [",".join(r) for r in rows])
                    + "\n", encoding="utf-8")
    return path


def rename(old, new):
    def edit(header, rows):
        header[header.index(old)] = new
    return edit


def warnings_of(err):
    return [ln for ln in err.splitlines() if ln.startswith("trackcalc: warning: ")]


def test_fit_sinkage_with_kpa_under_pressure_pa_warns_of_the_column(tmp_path, run_main):
    path = edited(tmp_path, "sinkage", rename("pressure_kPa", "pressure_Pa"))
    code, _, err = run_main("fit-sinkage", path)
    assert code == 0
    lines = warnings_of(err)
    assert len(lines) == 1 and lines == err.splitlines(), err
    assert "fitted [soil] k_phi = " in lines[0] and "column pressure_Pa in kPa?" in lines[0]


def test_fit_shear_with_mm_under_displacement_m_warns_of_the_column(tmp_path, run_main):
    path = edited(tmp_path, "shear-rubber", rename("displacement_mm", "displacement_m"))
    code, _, err = run_main("fit-shear", path)
    assert code == 0
    lines = warnings_of(err)
    assert len(lines) == 1 and "column displacement_m in mm?" in lines[0], err


def test_a_falling_shear_stress_writes_no_negative_delta(tmp_path, run_main):
    # the normal pressures put in reverse order: the peaks fall as the pressure rises
    def reverse_pressures(header, rows):
        i = header.index("normal_pressure_kPa")
        order = sorted({r[i] for r in rows}, key=float)
        swap = dict(zip(order, reversed(order), strict=True))
        for r in rows:
            r[i] = swap[r[i]]

    path = edited(tmp_path, "shear-rubber", reverse_pressures)
    out = tmp_path / "soil.toml"
    code, stdout, err = run_main("fit-shear", path, "--toml", out)
    assert code == 2
    assert "delta = -" in stdout  # the fit is still shown, as fitted
    lines = err.splitlines()
    assert all(ln.startswith("trackcalc: warning: ") for ln in lines[:-1])
    assert any("delta = -" in ln and "outside [0, 90)" in ln for ln in lines[:-1])
    assert lines[-1].startswith(f"trackcalc: error: --toml {out} not written: the fitted "
                                "[soil] delta = -")
    assert "valid range [0, 90) deg" in lines[-1]
    assert not out.exists() and list(tmp_path.glob(".soil.toml*")) == []
    code, _, _ = run_main("fit-shear", path)  # without --toml: shown, warned, exit 0
    assert code == 0


def test_fit_traction_on_slip_fractions_in_slip_pct_warns(tmp_path, run_main):
    def to_fractions(header, rows):
        i = header.index("slip_pct")
        for r in rows:
            r[i] = f"{float(r[i]) / 100:g}"

    path = edited(tmp_path, "traction", to_fractions)
    case = tmp_path / "base.toml"
    assert run_main("init", case)[0] == 0
    code, _, err = run_main("fit-traction", case, path, "--model", "uniform", "--free", "K")
    assert code == 0
    assert any("column slip_pct: every slip is 1 % or less" in ln for ln in warnings_of(err))
    code, _, err = run_main("compare", case, path, "--model", "uniform")
    assert code == 0 and "column slip_pct" in err


def test_compare_refuses_forces_at_1e300_kn(tmp_path, run_main):
    def huge(header, rows):
        for r in rows:
            r[3] = r[4] = "1e300"

    path = edited(tmp_path, "traction", huge)
    case = tmp_path / "base.toml"
    run_main("init", case)
    out = tmp_path / "cmp.csv"
    code, _, err = run_main("compare", case, path, "--model", "uniform", "-o", out)
    assert code == 2
    assert err.splitlines() == [err.strip()] and err.startswith(
        f"trackcalc: error: {path}: line ")
    assert "drawbar_pull = 1e+300 kN is more than 1000 times the vehicle weight" in err
    assert not out.exists()
