"""No file of the repository names a module path of trackcalc 0.1, and none of them imports.

Before the layered layout every module sat directly in ``trackcalc/``; issue 16 removed
those paths and the shim that kept them working.  This test reads every Python file,
notebook, Markdown and TOML file of the repository (the package, the tests, the docs, the
benchmarks, the notebooks and their outputs) for a flat path, ``trackcalc.<module>`` with
one of the old module names, or an import of one (``from trackcalc import <module>``, or
a relative import inside the package that lands on one).  A layer path with the same last
name, such as ``trackcalc.equations.soil``, is the new home and is fine.
"""

from __future__ import annotations

import ast
import importlib
import json
import re
import subprocess
from pathlib import Path

import pytest

import trackcalc

ROOT = Path(__file__).resolve().parents[2]

#: The modules of trackcalc 0.1 that moved into the layers (issue 16 removed the shim).
OLD_MODULES = ("errors", "units", "soil", "pressure", "contact", "geometry", "profiles",
               "resistance", "drive", "performance", "case", "soildata", "excel", "plotting",
               "widgets", "soil_widgets")

#: The kinds of file read.
SUFFIXES = {".py", ".md", ".ipynb", ".toml", ".cfg", ".txt", ".rst", ".yml", ".yaml"}

_NAMES = "|".join(sorted(OLD_MODULES, key=len, reverse=True))
#: trackcalc.<old>, not preceded by a dot or a word (trackcalc.equations.soil is fine), and
#: trackcalc/<old>.py, the file of the old layout.
OLD_PATH = re.compile(rf"(?<![\w.])trackcalc(?:\.(?:{_NAMES})\b|/(?:{_NAMES})\.py\b)")


def repository_files() -> list[Path]:
    """The files of the repository: git's tracked and untracked (not ignored) files, or,
    outside a git checkout, every file but those in hidden and build folders."""
    try:
        out = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                             capture_output=True, text=True, check=True).stdout
        paths = [ROOT / line for line in out.splitlines() if line]
    except (OSError, subprocess.CalledProcessError):
        skip = {"build", "dist", "__pycache__"}
        paths = [p for p in ROOT.rglob("*")
                 if not any(part.startswith(".") or part in skip or part.endswith(".egg-info")
                            for part in p.relative_to(ROOT).parts[:-1])]
    return sorted(p for p in paths if p.suffix in SUFFIXES and p.is_file())


def _module_of(path: Path) -> str | None:
    """The dotted name of a module of the package (None outside ``trackcalc/``)."""
    rel = path.relative_to(ROOT)
    if rel.parts[0] != "trackcalc":
        return None
    parts = list(rel.with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def old_imports(source: str, module: str | None = None, is_package: bool = False):
    """(line, what) of each import in ``source`` that lands on an old module.

    ``module`` is the dotted name of the file inside the package (for its relative
    imports); ``is_package`` says whether it is an ``__init__.py``.
    """
    tree = ast.parse(source)
    package = (module if is_package else module.rpartition(".")[0]) if module else None
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [(a.name, None) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                if package is None:
                    continue
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([node.module] if node.module else []))
            targets = [(base, a.name) for a in node.names]
        else:
            continue
        for target, name in targets:
            full = [target] + ([f"{target}.{name}"] if name and target == "trackcalc" else [])
            for t in full:
                parts = t.split(".")
                if len(parts) >= 2 and parts[0] == "trackcalc" and parts[1] in OLD_MODULES:
                    yield node.lineno, t


def _code_of_notebook(text: str) -> str:
    """The code cells of a notebook as one Python source (IPython magics left out)."""
    cells = json.loads(text).get("cells", [])
    lines = []
    for cell in cells:
        if cell.get("cell_type") == "code":
            src = "".join(cell.get("source", []))
            lines += [ln for ln in src.splitlines() if not ln.lstrip().startswith(("%", "!"))]
    return "\n".join(lines) + "\n"


def old_paths_in(path: Path) -> list[str]:
    """Each place where ``path`` names or imports an old module, as ``file:line: text``."""
    rel = path.relative_to(ROOT).as_posix()
    text = path.read_text(encoding="utf-8")
    found = [f"{rel}:{n}: {line.strip()}" for n, line in enumerate(text.splitlines(), 1)
             if OLD_PATH.search(line)]
    if path.suffix == ".py":
        found += [f"{rel}:{n}: imports {t}"
                  for n, t in old_imports(text, _module_of(path), path.name == "__init__.py")]
    elif path.suffix == ".ipynb":
        found += [f"{rel} (code line {n}): imports {t}"
                  for n, t in old_imports(_code_of_notebook(text))]
    elif path.suffix == ".md":
        found += [f"{rel}:{n}: {line.strip()}" for n, line in enumerate(text.splitlines(), 1)
                  if re.search(rf"from trackcalc import [^`\n]*\b(?:{_NAMES})\b(?![.\w])", line)]
    return found


def test_no_file_names_an_old_module_path():
    files = repository_files()
    assert any(p.name == "architecture.md" for p in files)  # the walk found the repository
    found = [hit for path in files for hit in old_paths_in(path)]
    assert not found, ("the module paths of trackcalc 0.1 are gone (issue 16); use the "
                       "layer path of each name (docs/architecture.md):\n" + "\n".join(found))


@pytest.mark.parametrize("old", OLD_MODULES)
def test_an_old_module_neither_imports_nor_is_an_attribute(old):
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module(f"trackcalc.{old}")
    assert not hasattr(trackcalc, old)


def test_the_layers_are_attributes_of_the_package():
    assert trackcalc.models.sweep.__name__ == "sweep"
    assert trackcalc.iotools.__name__ == "trackcalc.iotools"


# --------------------------------------------------------------------------- the finder


def test_the_finder_finds_old_paths_and_passes_new_ones():
    old, new = "trackcalc." + "soil", "trackcalc.equations.soil"
    assert OLD_PATH.search(f"import {old}") and OLD_PATH.search(f"x = {old}.bekker_pressure")
    assert OLD_PATH.search(f"see trackcalc/{'excel'}.py")
    assert not OLD_PATH.search(f"import {new}") and not OLD_PATH.search("trackcalc.soiltoml")
    assert not OLD_PATH.search("trackcalc.ui.soil_widgets") and not OLD_PATH.search("mytrackcalc")
    src = ("from trackcalc import InputError, " + "soildata\n"
           "from trackcalc.iotools import records\n")
    assert [t for _, t in old_imports(src)] == ["trackcalc." + "soildata"]
    # inside the package: from . import <old> in trackcalc/__init__.py lands on an old module,
    # from . import soil in trackcalc/equations/__init__.py on the new one
    assert list(old_imports("from . import soil\n", "trackcalc", True))
    assert not list(old_imports("from . import soil\n", "trackcalc.equations", True))
    assert list(old_imports("from ..soil import x\n", "trackcalc.models.flat"))
    assert not list(old_imports("from ..equations.soil import x\n", "trackcalc.models.flat"))
