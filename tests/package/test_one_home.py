"""One home per formula: every equation function is called by the package.

A formula lives in one function of ``trackcalc.equations``; models, the
workbook writer and the plots call it instead of re-typing it.  A public
equation function that nothing outside its own module calls (only its
doctest) is either a copy of a formula typed again elsewhere, or a duplicate
of another function: both are what this test catches.

References are read from the source with ``ast``: a module calls a function
when it imports the name from the function's module (``from
..equations.soil import bekker_sinkage``) and uses it, or uses it as an
attribute of that module imported under a name (``soil.bekker_sinkage``).
Docstrings and comments do not count.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import trackcalc.equations

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "trackcalc"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _resolve(node: ast.ImportFrom, this: str, is_package: bool) -> str:
    """The absolute module name of a ``from ... import``."""
    if not node.level:
        return node.module or ""
    base = (this if is_package else this.rpartition(".")[0]).split(".")
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def calls_in(source: str, this: str, is_package: bool = False) -> set[tuple[str, str]]:
    """``(module, name)`` of every function of another trackcalc module that ``source`` uses."""
    tree = ast.parse(source)
    imported = {}  # local name -> (module, name)
    modules = {}  # local name -> module
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = _resolve(node, this, is_package)
            for alias in node.names:
                local = alias.asname or alias.name
                imported[local] = (target, alias.name)
                modules[local] = f"{target}.{alias.name}"  # in case it is a module
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.asname:
                    modules[alias.asname] = alias.name
    used = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id in imported:
            used.add(imported[node.id])
        elif isinstance(node, ast.Attribute):
            chain = []
            value = node
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name):
                root = modules.get(value.id, value.id)
                chain.reverse()
                # trackcalc.equations.soil.bekker_sinkage or soil.bekker_sinkage
                for k in range(len(chain)):
                    used.add((".".join([root, *chain[:k]]), chain[k]))
    return used


def package_calls() -> dict[str, set[tuple[str, str]]]:
    """``{module: {(module, name), ...}}`` for every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        this = _module_name(path)
        out[this] = calls_in(path.read_text(encoding="utf-8"), this, path.name == "__init__.py")
    return out


def equation_functions() -> list[tuple[str, str]]:
    """``(module, name)`` of every public function of ``trackcalc.equations.*``."""
    out = []
    for info in pkgutil.iter_modules(trackcalc.equations.__path__):
        module = importlib.import_module(f"trackcalc.equations.{info.name}")
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if inspect.isfunction(obj) and obj.__module__ == module.__name__:
                out.append((module.__name__, name))
    return out


CALLS = package_calls()


def callers(module: str, name: str) -> list[str]:
    return sorted(m for m, used in CALLS.items() if m != module and (module, name) in used)


def test_there_are_equation_functions_to_check():
    functions = equation_functions()
    assert len(functions) >= 30
    assert ("trackcalc.equations.soil", "bekker_sinkage") in functions


@pytest.mark.parametrize("module, name", equation_functions(),
                         ids=[f"{m.rpartition('.')[2]}.{n}" for m, n in equation_functions()])
def test_every_equation_function_has_a_caller(module, name):
    # a function called only by its doctest is a formula typed again somewhere else,
    # or a duplicate: call it where the formula is used, or remove it
    assert callers(module, name), f"{module}.{name} is called by nothing but its own module"


# ------------------------------------------------------------ the checker can fail

def test_checker_counts_an_import_that_is_used():
    src = "from ..equations.soil import bekker_sinkage\nz = bekker_sinkage(1.0, 2, 3, 4, 5)\n"
    assert ("trackcalc.equations.soil", "bekker_sinkage") in calls_in(src, "trackcalc.models.x")


def test_checker_ignores_an_unused_import_and_a_docstring():
    src = ('"""bekker_sinkage(p, k_c, k_phi, n, b)"""\n'
           "from ..equations.soil import bekker_sinkage\n")
    assert calls_in(src, "trackcalc.models.x") == set()


def test_checker_ignores_a_local_name_that_shadows_nothing_imported():
    # a parameter called like a function of another module is not a call of it
    src = "def f(drawbar_pull):\n    return drawbar_pull\n"
    assert calls_in(src, "trackcalc.equations.pressure") == set()


def test_checker_counts_a_module_attribute():
    src = "from ..equations import soil\nz = soil.bekker_sinkage(1.0, 2, 3, 4, 5)\n"
    assert ("trackcalc.equations.soil", "bekker_sinkage") in calls_in(src, "trackcalc.models.x")


# ------------------------------------------------------------ formulas typed again

#: The characteristic expressions of the chapter's formulas, as ``ast.unparse`` writes them
#: (``np.`` and ``math.`` dropped, names free).  Each may appear in ``trackcalc/equations/``,
#: the one home of formulas; anywhere else it is a formula typed again, which should call the
#: equation function (or its derivative companion) instead.
NAME = r"[A-Za-z_][\w.\[\]]*"
RETYPED = {
    "Bekker pressure (eq. 2.1): (k_c/b + k_phi) z^n":
        rf"\(\s*{NAME} / {NAME} \+ {NAME}\s*\) \* {NAME} \*\* {NAME}",
    "the Bekker derivative z^n / b":
        rf"^{NAME} \*\* {NAME} / {NAME}$",
    "shear development (eqs. 2.6, 4.2): 1 - exp(-j/K)":
        rf"(?:expm1\(-\(?{NAME} / {NAME}\)?\)|1(?:\.0)? - exp\(-\(?{NAME} / {NAME}\)?\))",
    "a Coulomb line (eqs. 2.11, 4.1): c + p tan(phi)":
        rf"\+ .*\* tan\(radians\({NAME}\)\)",
    "the entry angle (eq. 4.13): arccos(1 - z/r)":
        rf"arccos\(1(?:\.0)? - {NAME} / {NAME}\)",
    "the shear displacement (eq. 4.25): l - (1 - i) x":
        rf"{NAME} - \(1(?:\.0)? - {NAME}\) \* {NAME}",
    "the belt friction limit (eq. 4.32): T0 (exp(mu theta) - 1)":
        rf"\(?exp\({NAME} \* {NAME}\) - 1(?:\.0)?\)?",
}


def retyped_in(source: str) -> list[tuple[int, str, str]]:
    """``(line, formula, expression)`` of each expression in ``source`` that types a formula.

    Every expression node is unparsed and matched, so a formula is found however it
    is spaced or parenthesised; docstrings and comments are not code and do not count.
    """
    out = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, (ast.BinOp, ast.Call, ast.UnaryOp)):
            continue
        text = ast.unparse(node).replace("np.", "").replace("math.", "")
        for formula, pattern in RETYPED.items():
            if re.search(pattern, text):
                out.append((node.lineno, formula, text))
    return out


def test_no_formula_is_typed_again_outside_the_equations():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if PACKAGE / "equations" in path.parents:
            continue
        seen = set()
        for line, formula, text in retyped_in(path.read_text(encoding="utf-8")):
            if (line, formula) not in seen:  # an inner node of the same match
                seen.add((line, formula))
                found.append(f"{path.relative_to(ROOT)}:{line}: {formula}: {text}")
    assert found == [], "formulas typed again (call the equation function):\n" + "\n".join(found)


@pytest.mark.parametrize("source, formula", [
    ("p = (k_c / width + k_phi) * z ** n\n", "Bekker pressure"),
    ("g = z**n / b\n", "the Bekker derivative"),
    ("t = -np.expm1(-j / K)\n", "shear development"),
    ("t = 1 - np.exp(-(j / K))\n", "shear development"),
    ("tau = c_a + p * np.tan(np.radians(delta))\n", "a Coulomb line"),
    ("a = np.degrees(np.arccos(1.0 - z / r))\n", "the entry angle"),
    ("j = arc - (1 - slip) * x\n", "the shear displacement"),
    ("f = t0 * (math.exp(mu * theta) - 1)\n", "the belt friction limit"),
])
def test_the_scan_finds_each_formula(source, formula):
    assert any(f.startswith(formula) for _, f, _ in retyped_in(source)), retyped_in(source)


def test_the_scan_ignores_a_docstring_and_other_arithmetic():
    src = ('"""tau = (c_a + p tan(delta)) (1 - exp(-j/K))"""\n'
           "x = a + b * c\ny = np.exp(a) * 2\nz = k * zn @ p\n")
    assert retyped_in(src) == []
