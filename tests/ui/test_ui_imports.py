"""The plots draw, they do not compute: trackcalc/ui imports no geometry, profile, contact
or pressure equations.

The track's outline, the ends of each stretch of contact and the stresses there come from
the models (trackcalc.models.contact_solution, track_outline).  The check reads every
import statement of every module under trackcalc/ui, at module level and inside
functions; the soil laws (trackcalc.equations.soil) stay allowed, since the soil explorer
and the Coulomb-line plot draw those laws themselves.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from isolation import loaded_modules  # tests/isolation.py

ROOT = Path(__file__).resolve().parents[2]
UI = ROOT / "trackcalc" / "ui"

#: The equation modules the user interface must not use.
BANNED = tuple(f"trackcalc.equations.{m}" for m in ("geometry", "profiles", "contact",
                                                     "pressure"))


def _module(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(source: str, module: str, is_package: bool = False) -> list[tuple[str, int]]:
    """``(module or module.name, line)`` of every import in ``source``, relative ones resolved."""
    package = module if is_package else module.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            out.append((target, node.lineno))
            out += [(f"{target}.{alias.name}", node.lineno) for alias in node.names]
    return out


def banned_imports(source: str, module: str, is_package: bool = False) -> list[str]:
    """The imports of ``source`` that reach a module of :data:`BANNED`."""
    return [f"{module}:{line} imports {name}" for name, line in imported(source, module,
                                                                         is_package)
            if any(name == b or name.startswith(b + ".") for b in BANNED)]


def test_the_ui_imports_no_geometry_profile_contact_or_pressure():
    files = sorted(UI.rglob("*.py"))
    assert len(files) >= 10  # the plotting package and the explorers' modules are read
    bad = []
    for path in files:
        bad += banned_imports(path.read_text(encoding="utf-8"), _module(path),
                              path.name == "__init__.py")
    assert bad == [], "\n".join(bad)


@pytest.mark.parametrize("source", [
    "from ..equations.geometry import entry_angle",
    "from ...equations import profiles",
    "from trackcalc.equations.contact import integrate_contact_stresses",
    "import trackcalc.equations.pressure",
    "def f():\n    from ..equations.geometry import entry_angle\n",
])
def test_the_check_finds_a_banned_import(source):
    module = ("trackcalc.ui.plotting.shape" if source.startswith("from ...")
              else "trackcalc.ui.plotting")
    assert banned_imports(source, module) != []


@pytest.mark.parametrize("source", [
    "from ..equations.soil import bekker_pressure",
    "from ..models import contact_solution, track_outline",
    "from ...models.sweep import contact_stretches",
])
def test_the_check_lets_the_soil_laws_and_the_models_through(source):
    assert banned_imports(source, "trackcalc.ui.plotting.contact") == []


def test_the_plots_load_no_widget_library():
    """The plots share the redraw helpers of trackcalc.ui.canvas, which loads ipywidgets only
    for a live figure: the command line's plots need matplotlib alone."""
    loaded, _ = loaded_modules("import trackcalc.ui.plotting",
                               ("ipywidgets", "IPython", "ipympl"), cwd=ROOT, check=True)
    assert loaded == []
