"""The layer rule of docs/architecture.md, read from the package's own import statements.

Every ``import`` and ``from ... import`` in ``trackcalc/`` (at module level
and inside functions) is resolved to the trackcalc module it names.  The
tests fail on an import of a higher layer, on a cycle anywhere in the graph,
on a function-level import between trackcalc's own modules outside the
command line's dispatcher, and on an equation module that imports more than numpy, scipy
and the standard library.  A second group checks that the rule can fail:
the same checker run on small made-up import graphs.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from isolation import loaded_modules  # tests/isolation.py

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "trackcalc"

#: Layer of each top-level folder or module of the package (docs/architecture.md).
LAYERS = {
    "core": 0,
    "equations": 1,
    "fitting": 2,
    "models": 3,
    "analysis": 4,
    "iotools": 5,
    "reports": 6,
    "ui": 7,
    "cli": 8,
    "__init__": 9,  # the public API
}

#: Where a function-level import of a trackcalc module is allowed (start-up time): the
#: command line's dispatcher, which imports the chosen sub-command's module only.
LAZY_ALLOWED = {"trackcalc.cli": "_command"}

#: What an equation module may import besides trackcalc.core and its own layer.
EQUATION_IMPORTS = {"numpy", "scipy", "__future__", "dataclasses", "typing", "math", "warnings",
                    "functools"}


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def layer_of(module: str) -> int:
    parts = module.split(".")
    if len(parts) == 1:
        return LAYERS["__init__"]
    return LAYERS[parts[1]]


def _layer_or_none(module: str) -> int | None:
    """The layer of ``module``, or None if its folder is not in :data:`LAYERS`."""
    parts = module.split(".")
    return LAYERS.get("__init__" if len(parts) == 1 else parts[1])


def imports_of(path: Path):
    """``(imported module, line, inside a function)`` for every import in a file."""
    return imports_in(path.read_text(encoding="utf-8"), module_name(path),
                      path.name == "__init__.py")


def imports_in(source: str, this: str, is_package: bool = False):
    """``(imported module, line, inside a function)`` for every import in ``source``."""
    tree = ast.parse(source)
    package = this if is_package else this.rpartition(".")[0]
    out = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef,
                                                      ast.Lambda))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    out.append((alias.name, child.lineno, in_function))
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")
                    base = base[:len(base) - (child.level - 1)]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                if target.startswith("trackcalc"):
                    # "from . import x" may import a submodule x
                    for alias in child.names:
                        sub = f"{target}.{alias.name}"
                        out.append((sub if _is_module(sub) else target, child.lineno,
                                    in_function))
                else:
                    out.append((target, child.lineno, in_function))
            visit(child, inner)

    visit(tree, False)
    return out


def _is_module(name: str) -> bool:
    path = ROOT.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def graph():
    """``{module: [(imported trackcalc module, line, inside a function), ...]}``."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        out[module_name(path)] = [(m, line, lazy) for m, line, lazy in imports_of(path)
                                  if m == "trackcalc" or m.startswith("trackcalc.")]
    return out


def violations(edges: dict) -> list[str]:
    """Every breach of the layer rule in an import graph."""
    bad = []
    for mod, targets in edges.items():
        for target, line, lazy in targets:
            if target == mod:
                continue
            if layer_of(target) > layer_of(mod):
                bad.append(f"{mod}:{line} imports {target}, a higher layer")
            if lazy and mod != "trackcalc" and mod not in LAZY_ALLOWED:
                bad.append(f"{mod}:{line} imports {target} inside a function")
    bad += [f"import cycle: {' -> '.join(c)}" for c in cycles(edges)]
    return bad


def cycles(edges: dict) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    nxt = [0]

    def strong(v):
        index[v] = low[v] = nxt[0]
        nxt[0] += 1
        stack.append(v)
        on.add(v)
        for w, _, _ in edges.get(v, ()):
            if w not in edges:
                continue
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in edges:
        if v not in index:
            strong(v)
    return out


def private_uses(source: str, this: str, is_package: bool = False) -> list[str]:
    """``"line: module._name"`` for each private name of another trackcalc module that ``source``
    uses: imported by name (``from .widgets import _button``) or reached as an attribute of a
    module imported under a name (``from . import widgets`` then ``widgets._button``).

    A private name (one leading underscore, not a dunder) is its module's own business: a helper
    two modules share gets a public name in the module that owns it (docs/architecture.md).
    """
    tree = ast.parse(source)
    package = this if is_package else this.rpartition(".")[0]
    modules = {}  # local name -> the trackcalc module it is bound to
    out = []

    def private(name):
        return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))

    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("trackcalc") or target == this:
                continue
            for alias in node.names:
                if private(alias.name):
                    out.append(f"{node.lineno}: {target}.{alias.name}")
                elif _is_module(f"{target}.{alias.name}"):
                    modules[alias.asname or alias.name] = f"{target}.{alias.name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("trackcalc"):
                    local = alias.asname or alias.name.split(".")[0]
                    modules[local] = alias.name if alias.asname else "trackcalc"
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and private(node.attr):
            chain, value = [node.attr], node.value
            while isinstance(value, ast.Attribute):
                chain.append(value.attr)
                value = value.value
            if isinstance(value, ast.Name) and value.id in modules:
                owner = ".".join([modules[value.id], *reversed(chain[1:])])
                if owner != this and _is_module(owner):
                    out.append(f"{node.lineno}: {owner}.{node.attr}")
    return out


# --------------------------------------------------------------------------- the package


def test_every_module_has_a_layer():
    unplaced = [mod for mod in graph() if _layer_or_none(mod) is None]
    assert not unplaced, (f"modules in a folder the layer table (LAYERS) does not name: "
                          f"{', '.join(unplaced)}; add the folder to LAYERS and to "
                          "docs/architecture.md")


def test_no_upward_import_no_cycle_no_function_level_import():
    assert violations(graph()) == []


def test_package_imports_are_resolved():
    # the checker sees the imports that matter: the models use the equations,
    # the workbook writer the models, the command line its sub-commands lazily
    # and each sub-command (here run) what it needs at module level
    edges = graph()
    assert any(m == "trackcalc.equations.contact" for m, _, _ in edges["trackcalc.models.flat"])
    assert any(m == "trackcalc.models.sweep" for m, _, _ in edges["trackcalc.reports.workbook"])
    assert any(m == "trackcalc.cli.run" and lazy for m, _, lazy in edges["trackcalc.cli"])
    assert any(m == "trackcalc.reports.workbook" and not lazy
               for m, _, lazy in edges["trackcalc.cli.run"])


def function_level_imports(path: Path) -> list[tuple[str, int, str]]:
    """``(function, line, imported trackcalc module)`` for each import inside a function."""
    text = path.read_text(encoding="utf-8")
    this = module_name(path)
    out = []
    for fn in ast.walk(ast.parse(text)):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    source = ast.get_source_segment(text, node)
                    for target, _, _ in imports_in(source, this, path.name == "__init__.py"):
                        if target.startswith("trackcalc"):
                            out.append((fn.name, node.lineno, target))
    return out


def test_function_level_imports_are_the_dispatchers_only():
    """In the command line's own module, only the dispatcher imports inside a function:
    the sub-command modules import at module level (start-up stays short because the
    dispatcher imports only the chosen one)."""
    for module, dispatcher in LAZY_ALLOWED.items():
        path = PACKAGE.joinpath(*module.split(".")[1:], "__init__.py")
        found = function_level_imports(path)
        assert {fn for fn, _, _ in found} == {dispatcher}, found
        assert any(t == "trackcalc.cli.run" for _, _, t in found)


def test_no_module_uses_another_modules_private_names():
    bad = [f"{module_name(path)}:{use}" for path in sorted(PACKAGE.rglob("*.py"))
           for use in private_uses(path.read_text(encoding="utf-8"), module_name(path),
                                   path.name == "__init__.py")]
    assert bad == [], "private names used across modules (give them a public name):\n" + \
        "\n".join(bad)


#: The most lines a module may have: past it a module is usually several concerns, and
#: becomes a package of rooms (docs/architecture.md).
MAX_MODULE_LINES = 1000


def test_no_module_is_over_a_thousand_lines():
    long = {str(p.relative_to(ROOT)): n for p in sorted(PACKAGE.rglob("*.py"))
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES}
    assert long == {}, f"modules over {MAX_MODULE_LINES} lines (make each a package of rooms)"


def test_equations_import_numpy_scipy_and_core_only():
    for path in sorted((PACKAGE / "equations").glob("*.py")):
        for target, line, _ in imports_of(path):
            top = target.split(".")[0]
            if top == "trackcalc":
                assert target.split(".")[1] in ("core", "equations"), (path.name, line, target)
            else:
                assert top in EQUATION_IMPORTS, (path.name, line, target)


def test_import_trackcalc_loads_no_user_interface_library():
    code = "import trackcalc; trackcalc.sweep(trackcalc.default_case(), 'uniform', [0.1])"
    loaded, _ = loaded_modules(code, ("matplotlib", "ipywidgets", "openpyxl", "IPython"),
                               cwd=ROOT, check=True)
    assert loaded == []


# --------------------------------------------------------------------------- the checker


def _edges(**kw):
    return {k.replace("__", "."): [(t, 1, lazy) for t, lazy in v] for k, v in kw.items()}


def test_checker_finds_a_module_without_a_layer():
    assert _layer_or_none("trackcalc.reportz.workbook") is None
    assert _layer_or_none("trackcalc") == LAYERS["__init__"]
    assert _layer_or_none("trackcalc.models.case") == LAYERS["models"]


def test_checker_finds_an_upward_import():
    edges = _edges(trackcalc__equations__soil=[("trackcalc.models.case", False)],
                   trackcalc__models__case=[])
    assert any("higher layer" in v for v in violations(edges))


def test_checker_finds_a_cycle_inside_a_layer():
    edges = _edges(trackcalc__iotools__casefile=[("trackcalc.iotools.workbook_reader", False)],
                   trackcalc__iotools__workbook_reader=[("trackcalc.iotools.casefile", False)])
    assert any("cycle" in v for v in violations(edges))


def test_checker_finds_a_function_level_import_but_allows_it_in_the_cli():
    edges = _edges(trackcalc__reports__workbook=[("trackcalc.models.sweep", True)],
                   trackcalc__models__sweep=[])
    assert any("inside a function" in v for v in violations(edges))
    assert violations(_edges(trackcalc__cli=[("trackcalc.models.sweep", True)],
                             trackcalc__models__sweep=[])) == []
    # a sub-command module of the command line imports at module level
    assert any("inside a function" in v for v in violations(
        _edges(trackcalc__cli__run=[("trackcalc.models.sweep", True)],
               trackcalc__models__sweep=[])))


@pytest.mark.parametrize("source, found", [
    ("from .widgets import _button\n", ["1: trackcalc.ui.widgets._button"]),
    ("from trackcalc.ui.plotting.shape import _nice_at_most\n",
     ["1: trackcalc.ui.plotting.shape._nice_at_most"]),
    ("from . import widgets\nwidgets._button()\n", ["2: trackcalc.ui.widgets._button"]),
    ("import trackcalc.ui.widgets as w\nw._button\n", ["2: trackcalc.ui.widgets._button"]),
    ("from .widgets import ModelExplorer, __all__\nModelExplorer._kind\n", []),
    ("from . import widgets\nwidgets.button()\n", []),
])
def test_checker_finds_a_private_name_of_another_module(source, found):
    assert private_uses(source, "trackcalc.ui.app") == found


@pytest.mark.parametrize("source, expected", [
    ("from ..core.errors import InputError", "trackcalc.core.errors"),
    ("from . import soil", "trackcalc.equations.soil"),
    ("def f():\n    from ..models import Case", "trackcalc.models"),
])
def test_relative_imports_resolve(source, expected):
    found = imports_in(source + "\n", "trackcalc.equations.probe")
    assert found[0][0] == expected
    assert found[0][2] == source.startswith("def")


def test_every_layer_is_installed():
    """Each folder of the package is listed in pyproject.toml's packages: a folder
    left out works in a checkout (editable install) and is missing from a wheel."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))[
        "tool"]["setuptools"]["packages"])
    folders = {module_name(p) for p in PACKAGE.rglob("__init__.py")}
    assert folders <= listed, sorted(folders - listed)
    assert set(LAYERS) - {"cli", "__init__"} <= {f.split(".")[1] for f in folders
                                                              if "." in f}
