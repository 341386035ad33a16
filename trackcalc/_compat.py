"""The import paths of trackcalc 0.1 (before the layered layout), kept working.

Up to 5a5cba7 every module sat directly in ``trackcalc/``; they now live in
the layer folders (``docs/architecture.md``).  ``import trackcalc.soil`` and
``from trackcalc.excel import write_workbook`` still work: :class:`_Finder`
answers the old names with a module that forwards every attribute to the
new module(s), imported only when first used (so ``import trackcalc`` still
loads no matplotlib, ipywidgets or openpyxl).  New code should use the new
paths (listed in :data:`MOVED`); README.md lists the move.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types

#: Old module -> the module(s) its names now live in, searched in order.
MOVED: dict[str, tuple[str, ...]] = {
    "errors": ("core.errors",),
    "units": ("core.units",),
    "soil": ("equations.soil",),
    "pressure": ("equations.pressure",),
    "contact": ("equations.contact",),
    "geometry": ("equations.geometry",),
    "profiles": ("equations.profiles",),
    "resistance": ("equations.resistance",),
    "drive": ("equations.drive",),
    "performance": ("equations.performance",),
    "case": ("models.case", "core.parameters", "iotools.casefile", "iotools.load"),
    "soildata": ("iotools.datafiles", "iotools.terrain", "iotools.records", "iotools.soiltoml"),
    "excel": ("reports.workbook", "iotools.workbook_reader"),
    "plotting": ("ui.plotting",),
    "widgets": ("ui.widgets",),
    "soil_widgets": ("ui.soil_widgets",),
}


class _Forward(types.ModuleType):
    """A module whose attributes are those of the new modules, looked up on first use."""

    def __getattr__(self, name):
        for target in self.__trackcalc_targets__:
            module = importlib.import_module(f"trackcalc.{target}")
            if hasattr(module, name):
                value = getattr(module, name)
                setattr(self, name, value)
                return value
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r} (it moved "
                             f"to trackcalc.{self.__trackcalc_targets__[0]})")

    def __dir__(self):
        names = set()
        for target in self.__trackcalc_targets__:
            module = importlib.import_module(f"trackcalc.{target}")
            names.update(getattr(module, "__all__", dir(module)))
        return sorted(names)


class _Loader(importlib.abc.Loader):
    def create_module(self, spec):
        module = _Forward(spec.name, f"Moved: see trackcalc.{MOVED[spec.name[10:]][0]}.")
        module.__trackcalc_targets__ = MOVED[spec.name[10:]]
        return module

    def exec_module(self, module):
        targets = module.__trackcalc_targets__
        if len(targets) == 1:  # one new home: the old name is that very module
            sys.modules[module.__name__] = importlib.import_module(f"trackcalc.{targets[0]}")


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname.startswith("trackcalc.") and fullname[10:] in MOVED:
            return importlib.util.spec_from_loader(fullname, _Loader())
        return None


def install() -> None:
    """Put the finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.insert(0, _Finder())
