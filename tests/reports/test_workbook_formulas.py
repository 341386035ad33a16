"""One builder per Excel formula (trackcalc.reports.workbook.formulas), and no formula typed twice.

The sheets of the calculation workbook compose their formulas from the
builders; a formula that carries an equation (a power, an exponential, a
trigonometric function, a minimum) is not typed in a sheet module, so the
Uniform sheet, the node sheets and the Inputs validation cannot drift apart.
LibreOffice recalculates the built formulas in tests/reports/test_excel.py.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from trackcalc.reports.workbook import formulas

PACKAGE = Path(formulas.__file__).resolve().parent

#: What only an equation's formula contains: a sheet module that types one of these in a
#: formula (a string without spaces that names a cell: an input ``in_...``, a field of an
#: f-string or a template) re-types a builder's formula.
EQUATION_TOKENS = ("EXP(", "TAN(", "COS(", "SIN(", "MIN(", "^(", "^in_", "9.80665", "_nodes_w,",
                   "/in_width", "in_width*")


def _strings(tree):
    """Every string literal of a module, f-strings with their fields as ``X``."""
    parts = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.JoinedStr):
            parts.update(id(v) for v in node.values)
            yield node.lineno, "".join(v.value if isinstance(v, ast.Constant) else "X"
                                       for v in node.values)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and \
                id(node) not in parts:
            yield node.lineno, node.value


def retyped_formulas(source: str) -> list[tuple[int, str]]:
    """``(line, text)`` of each string in ``source`` that looks like an equation's formula."""
    out = []
    for line, text in _strings(ast.parse(source)):
        names_a_cell = "in_" in text or "X" in text or "{" in text
        if " " not in text and names_a_cell and any(t in text for t in EQUATION_TOKENS):
            out.append((line, text))
    return out


@pytest.mark.parametrize("module", sorted(p.name for p in PACKAGE.glob("*.py")
                                          if p.name != "formulas.py"))
def test_no_sheet_module_types_an_equation_formula(module):
    found = retyped_formulas((PACKAGE / module).read_text(encoding="utf-8"))
    assert found == [], f"{module}: build these with reports.workbook.formulas: {found}"


def test_the_check_finds_a_retyped_formula():
    source = ('def f(pre, r):\n'
              '    a = f"=(H{r}/{pre}_k)^(1/in_n)"\n'
              '    b = "in_pretension*(EXP(in_drive_friction*RADIANS(in_wrap_angle))-1)"\n'
              '    c = "eq. 2.1 inverted: z = (p/k)^(1/n)"\n')
    assert [line for line, _ in retyped_formulas(source)] == [2, 3]


def test_every_builder_is_used_by_a_sheet():
    used = set()
    for path in PACKAGE.glob("*.py"):
        if path.name == "formulas.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Name):
                used.add(node.id)
    unused = [name for name in formulas.__all__ if name not in used]
    assert unused == []


@pytest.mark.parametrize("text, expected", [
    (formulas.xl_bekker_modulus("in_k_c", "in_k_phi", "in_width"), "(in_k_c/in_width)+in_k_phi"),
    (formulas.xl_bekker_sinkage("uf_p", "uf_k", "in_n"), "(uf_p/uf_k)^(1/in_n)"),
    (formulas.xl_bekker_pressure("F9", "rg_k", "in_n"), "IF(F9>0,rg_k*(F9^in_n),0)"),
    (formulas.xl_compaction_resistance("uf_z", "uf_k", "in_n", "in_width"),
     "(in_width*uf_k*(uf_z^(in_n+1)))/(in_n+1)"),
    (formulas.xl_friction_limit("in_width", "in_contact_length", "shear_cohesion", "uf_Wt",
                                "shear_angle"),
     "(in_width*in_contact_length*shear_cohesion)+(uf_Wt*TAN(RADIANS(shear_angle)))"),
    (formulas.xl_belt_friction_factor("in_drive_friction", "in_wrap_angle"),
     "EXP(in_drive_friction*RADIANS(in_wrap_angle))"),
    (formulas.xl_tensioner_drive_limit("in_tensioner", "in_pretension", "uf_E", "in_tight_share"),
     'IF(in_tensioner="locked",(in_pretension*(uf_E-1))/(1+(in_tight_share*(uf_E-1))),'
     "in_pretension*(uf_E-1))"),
    (formulas.xl_required_pretension("D12", "uf_E", "uf_a"), "D12*((1/(uf_E-1))+uf_a)"),
    (formulas.xl_belt_slip("A12", "AB12"), "IF(AB12<1,(A12-AB12)/(1-AB12),0)"),
    (formulas.xl_soil_slip_start("U12"), "MAX(2*U12,U12/(1-U12))"),
    (formulas.xl_tractive_effort("D12", "uf_Fmax", "uf_Fslip"),
     "IF(D12>uf_Fmax,uf_Fslip,D12)"),
    (formulas.xl_shear_stress("shear_cohesion", "H9", "tz_tand", "I9", "in_K"),
     "(shear_cohesion+(H9*tz_tand))*(1-EXP(-(I9/in_K)))"),
    (formulas.xl_tractive_efficiency("{M}", "{I}", "{A}"),
     "IF(AND({M}>0,{I}>0),({M}/{I})*(1-{A}),0)"),
    (formulas.xl_trapezoid_sum("tz_nodes_w", "tz_nodes_fv", "tz_nodes_x"),
     "SUMPRODUCT(tz_nodes_w,tz_nodes_fv,tz_nodes_x)"),
])
def test_builders_give_the_formula_texts_of_the_sheets(text, expected):
    # the workbook's formula texts are part of its format (compare_refactor compares them)
    assert text == expected


def test_the_shear_factor_template_fills_per_row():
    text = formulas.xl_shear_factor("{B}").format(B="B12")
    assert text.startswith("IF(B12<0.05,B12*(1/2-B12*") and text.endswith(
        "1-((1-EXP(-B12))/B12))")
    assert "{" not in text


def test_the_newton_step_is_the_shear_factor_over_its_slope():
    text = formulas.xl_soil_slip_newton_step("V12", "U12")
    assert text.startswith("V12-((IF(V12<0.05,") and text.endswith("))/(V12^2)))")
    assert text.count("EXP(-V12)") == 2  # in S and in its slope
