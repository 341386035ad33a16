"""The API reference of the documentation site, made from every module's ``__all__``.

A Sphinx extension (``docs/conf.py`` loads it), so that the reference follows the code with
nobody keeping a list:

- When the build starts (``config-inited``) it writes one page per module of trackcalc into
  ``docs/api/`` (``trackcalc.models.sweep.rst``, ...; git-ignored, rewritten only when they
  change): the module's docstring, a table of its public names with their one-line
  summaries, and the full entry of each name the module defines.  A name that a package
  re-exports (``trackcalc.sweep``, ``trackcalc.models.Case``) is listed on the package's
  page with a link to the one entry, in the module that defines it.
- A name of ``__all__`` without a docstring (a function, a class, a public method, or a
  constant without its ``#:`` comment) is a warning, which the build's ``-W`` turns into a
  failure (``tests/package/test_docs.py``).
- A cross-reference to a re-exported path (``:func:`trackcalc.sweep```), or to a name that
  a module imported (``:class:`Case``` in ``trackcalc.models.sweep``), resolves to that one
  entry (``missing-reference``); one that names nothing stays a warning.

:func:`public_names` is what the test checks the built site against.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import importlib.util
import inspect
import pkgutil
import re
from pathlib import Path

from docutils import nodes
from sphinx import addnodes
from sphinx.pycode import ModuleAnalyzer
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

PACKAGE = "trackcalc"

#: Modules left out of the reference: ``python -m trackcalc.cli`` has no API.
SKIPPED = ("trackcalc.cli.__main__",)

#: A constant whose value prints in more characters than this is shown without its value.
VALUE_WIDTH = 70


@dataclasses.dataclass(frozen=True)
class Name:
    """One public name: where it is listed, and the entry that documents it."""

    module: str  #: the module whose ``__all__`` lists it
    name: str  #: the name in that module
    home: str  #: the module that defines it (its entry is on that module's page)
    home_name: str  #: its name there (the same but for ``import x as y``)
    kind: str  #: "class", "exception", "function", "data" or "module"

    @property
    def path(self) -> str:
        """The dotted path a user imports: ``trackcalc.sweep``."""
        return f"{self.module}.{self.name}"

    @property
    def target(self) -> str:
        """The dotted path of the one entry: ``trackcalc.models.sweep.sweep``."""
        return f"{self.home}.{self.home_name}"


def module_names() -> list[str]:
    """Every module of the package, in the order of a walk (a package before its modules)."""
    pkg = importlib.import_module(PACKAGE)
    names = [PACKAGE]
    for info in pkgutil.walk_packages(pkg.__path__, PACKAGE + "."):
        if info.name in SKIPPED or any(p.startswith("_") for p in info.name.split(".")[1:]):
            continue
        names.append(info.name)
    return names


def _all_of(module: str) -> list[str]:
    return list(getattr(importlib.import_module(module), "__all__", []))


def _imports_of(module: str) -> dict[str, tuple[str, str]]:
    """The names a module binds by ``from ... import`` (at any depth outside functions):
    name -> (absolute module, name there)."""
    mod = importlib.import_module(module)
    source = inspect.getsource(mod)
    is_package = Path(mod.__file__).name == "__init__.py"
    base = module.split(".") if is_package else module.split(".")[:-1]
    found: dict[str, tuple[str, str]] = {}

    def visit(nodes):
        for node in nodes:
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    parts = base[: len(base) - (node.level - 1)]
                    origin = ".".join(parts + ([node.module] if node.module else []))
                else:
                    origin = node.module or ""
                for alias in node.names:
                    found[alias.asname or alias.name] = (origin, alias.name)
            elif isinstance(node, (ast.If, ast.Try)):
                visit(node.body)
                visit(node.orelse)
                for handler in getattr(node, "handlers", []):
                    visit(handler.body)
                visit(getattr(node, "finalbody", []))

    visit(ast.parse(source).body)
    return found


def _kind(obj) -> str:
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if callable(obj):  # a function, or one wrapped (functools.cache)
        return "function"
    return "data"


def public_names() -> list[Name]:
    """Every name of every module's ``__all__``, each with the module that defines it.

    A name that a module imports from a module that lists it in its own ``__all__`` is a
    re-export and lives there (followed to the end of the chain); any other name lives in
    the module that lists it.
    """
    imports: dict[str, dict[str, tuple[str, str]]] = {}

    def home_of(module: str, name: str, seen=()) -> tuple[str, str]:
        if module not in imports:
            imports[module] = _imports_of(module)
        origin = imports[module].get(name)
        if origin and origin[0].startswith(PACKAGE) and (origin[0], origin[1]) not in seen:
            try:
                listed = origin[1] in _all_of(origin[0])
            except ImportError:
                listed = False
            if listed:
                return home_of(origin[0], origin[1], seen + ((module, name),))
        return module, name

    names = []
    for module in module_names():
        mod = importlib.import_module(module)
        for name in _all_of(module):
            home, home_name = home_of(module, name)
            names.append(Name(module, name, home, home_name, _kind(getattr(mod, name))))
    return names


def _own_doc(obj) -> str:
    """The docstring an object has of its own (not a class's generated signature line)."""
    if inspect.isclass(obj):
        doc = obj.__dict__.get("__doc__") or ""
        generated = f"{obj.__name__}("  # dataclasses and NamedTuples write their signature
        return "" if doc.startswith(generated) else doc.strip()
    if isinstance(obj, property):
        return (obj.fget.__doc__ or "").strip() if obj.fget else ""
    return (getattr(obj, "__doc__", None) or "").strip()


def attribute_docs(module: str) -> dict[str, str]:
    """The ``#:`` comments (or docstrings after the assignment) of a module's constants."""
    analyzer = ModuleAnalyzer.for_module(module)
    return {name: "\n".join(lines).strip()
            for (scope, name), lines in analyzer.find_attr_docs().items() if scope == ""}


def missing_docstrings(names: list[Name]) -> list[str]:
    """The dotted paths of public entries without a docstring: names defined in a module's
    ``__all__``, and the public methods and properties their classes define."""
    missing = []
    attr_docs: dict[str, dict[str, str]] = {}
    for n in names:
        if (n.module, n.name) != (n.home, n.home_name):
            continue  # a re-export: its entry is checked where it lives
        obj = getattr(importlib.import_module(n.home), n.home_name)
        if n.kind == "data":
            if n.home not in attr_docs:
                attr_docs[n.home] = attribute_docs(n.home)
            if not attr_docs[n.home].get(n.home_name):
                missing.append(n.target)
            continue
        if n.kind == "module":
            continue  # its own page carries its docstring
        if not _own_doc(obj):
            missing.append(n.target)
        if inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if attr.startswith("_"):
                    continue
                if isinstance(value, (staticmethod, classmethod)):
                    value = value.__func__
                if (inspect.isfunction(value) or isinstance(value, property)) \
                        and not _own_doc(value):
                    missing.append(f"{n.target}.{attr}")
    return missing


def _short_value(module: str, name: str) -> bool:
    return len(repr(getattr(importlib.import_module(module), name))) <= VALUE_WIDTH


def page_text(module: str, names: list[Name]) -> str:
    """The reStructuredText of one module's page."""
    mine = [n for n in names if n.module == module]
    own = [n for n in mine if (n.home, n.home_name) == (module, n.name)]
    elsewhere = [n for n in mine if n not in own]
    title = f"``{module}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {module}", "",
             f".. currentmodule:: {module}", ""]
    if own:
        lines += [".. rubric:: Contents", "", ".. autosummary::", ""]
        lines += [f"   {n.name}" for n in own]
        lines += [""]
    if elsewhere:
        # one table per module that defines them, read in that module (its summaries'
        # references are to its names)
        lines += [".. rubric:: Defined in other modules, importable from here", ""]
        for home in dict.fromkeys(n.home for n in elsewhere):
            lines += [f"From :mod:`{home}`:", "", f".. currentmodule:: {home}", "",
                      ".. autosummary::", ""]
            lines += [f"   {n.home_name}" for n in elsewhere if n.home == home]
            lines += [""]
        lines += [f".. currentmodule:: {module}", ""]
    for n in own:
        if n.kind in ("class", "exception"):
            directive = "autoexception" if n.kind == "exception" else "autoclass"
            lines += [f".. {directive}:: {n.name}", "   :members:"]
            bases = getattr(importlib.import_module(module), n.name).__bases__
            if any(b not in (object, tuple) for b in bases):  # not "Bases: object"
                lines += ["   :show-inheritance:"]
        elif n.kind == "function":
            lines += [f".. autofunction:: {n.name}"]
        elif n.kind == "data":
            lines += [f".. autodata:: {n.name}"]
            if not _short_value(module, n.name):
                lines += ["   :no-value:"]
        else:
            continue
        lines += [""]
    return "\n".join(lines)


def write_pages(app, config) -> None:
    """Write the API pages into ``<srcdir>/api/`` (``config-inited``), and warn of every
    public entry without a docstring."""
    folder = Path(app.srcdir) / "api"
    folder.mkdir(exist_ok=True)
    names = public_names()
    wanted = {}
    for module in module_names():
        wanted[f"{module}.rst"] = page_text(module, names)
    for old in folder.glob(f"{PACKAGE}*.rst"):
        if old.name not in wanted:
            old.unlink()
    for file, text in wanted.items():
        path = folder / file
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
    for target in missing_docstrings(names):
        logger.warning("%s has no docstring: every public name gets one", target,
                       type="trackcalc", subtype="docstring")


_ALIASES: dict[str, str] = {}
_IMPORTS: dict[str, dict[str, tuple[str, str]]] = {}


def _aliases() -> dict[str, str]:
    """Every public path that is a re-export -> the path of its entry."""
    if not _ALIASES:
        _ALIASES.update({n.path: n.target for n in public_names() if n.path != n.target})
    return _ALIASES


def _trackcalc_module(path: str):
    """The module of trackcalc at a dotted path, or None (``__main__`` is never imported)."""
    if not (path == PACKAGE or path.startswith(PACKAGE + ".")) or "__main__" in path:
        return None
    try:
        return importlib.import_module(path)
    except ImportError:
        return None


def _canonical(path: str) -> str | None:
    """The path of the entry that documents what a dotted path reaches through a
    re-export or an import (``trackcalc.sweep`` -> ``trackcalc.models.sweep.sweep``,
    ``trackcalc.models.sweep.RESULT_COLUMNS`` -> ``trackcalc.models.results.RESULT_COLUMNS``),
    or None when it is no such path."""
    parts = path.split(".")
    aliases = _aliases()
    for i in range(len(parts), 0, -1):  # the longest prefix that is a re-export
        head = ".".join(parts[:i])
        if head in aliases:
            return ".".join([aliases[head], *parts[i:]])
    for i in range(len(parts) - 1, 0, -1):  # a name that a module imported
        module = ".".join(parts[:i])
        if _trackcalc_module(module) is None:
            continue
        if module not in _IMPORTS:
            _IMPORTS[module] = _imports_of(module)
        origin = _IMPORTS[module].get(parts[i])
        if origin is None or not origin[0].startswith(PACKAGE):
            return None
        target = f"{origin[0]}.{origin[1]}"
        return _canonical(".".join([target, *parts[i + 1:]])) or ".".join(
            [target, *parts[i + 1:]])
    return None


def _attributes(cls) -> set[str]:
    """The attributes of a class: what it and its bases define, its dataclass or NamedTuple
    fields, and every ``self.<name> = ...`` of its methods."""
    names = set()
    for klass in inspect.getmro(cls):
        if not klass.__module__.startswith(PACKAGE):
            continue
        names |= set(vars(klass)) | set(getattr(klass, "__annotations__", {}))
        try:
            tree = ast.parse(inspect.getsource(klass).lstrip())
        except (OSError, TypeError, SyntaxError):
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store) \
                    and isinstance(node.value, ast.Name) and node.value.id == "self":
                names.add(node.attr)
    return names


def _owner_holds(domain, owner: str, name: str) -> bool:
    """Whether the documented ``owner`` (a module page or a class entry) has ``name``."""
    module = _trackcalc_module(owner) if owner in domain.modules else None
    if module is not None:
        if hasattr(module, name):
            return True
        if not hasattr(module, "__path__"):
            return False
        return importlib.util.find_spec(f"{owner}.{name}") is not None  # __main__
    entry = domain.objects.get(owner)
    if entry is None or entry.objtype not in ("class", "exception"):
        return False
    module_name, _, qual = owner.rpartition(".")
    while module_name and _trackcalc_module(module_name) is None:
        module_name, _, head = module_name.rpartition(".")
        qual = f"{head}.{qual}"
    obj = _trackcalc_module(module_name)
    for part in qual.split("."):
        obj = getattr(obj, part, None)
    return inspect.isclass(obj) and name in _attributes(obj)


def resolve_alias(app, env, node, contnode):
    """``missing-reference``: resolve a Python reference that Sphinx did not find.

    - To a re-export or an imported name: the one entry of that object.
    - To a name without an entry of its own that exists in a documented owner (an instance
      attribute or dataclass field of a class, a module's internal constant or private
      helper, the ``__main__`` module): the entry of the owner.

    A reference to a name that exists nowhere is left to warn (and fail the build)."""
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip(".~")
    module = node.get("py:module")
    klass = node.get("py:class")
    candidates = []
    if module and klass:
        candidates.append(f"{module}.{klass}.{target}")
    if module:
        candidates.append(f"{module}.{target}")
    candidates.append(target)
    domain = env.get_domain("py")
    refdoc = node.get("refdoc", "")
    for candidate in candidates:
        new = _canonical(candidate)
        if new is not None:
            found = domain.resolve_xref(env, refdoc, app.builder, node["reftype"], new,
                                        _retarget(node, new), contnode)
            if found is not None:
                return found
    for candidate in candidates:
        owner, _, name = candidate.rpartition(".")
        if not owner:
            continue
        for path in (owner, _canonical(owner)):
            if path and _owner_holds(domain, path, name):
                kind = "mod" if path in domain.modules else "class"
                return domain.resolve_xref(env, refdoc, app.builder, kind, path,
                                           _retarget(node, path), contnode)
    return None


def _retarget(node, target):
    new = node.deepcopy()
    new["reftarget"] = target
    new["py:module"] = None
    new["py:class"] = None
    return new


#: Inline code that names a dotted path: ``equations.soil.bekker_pressure``, ``trackcalc.sweep()``.
DOTTED = re.compile(r"(?:[A-Za-z_]\w*\.)+[A-Za-z_]\w*(?:\(\))?")


class CodeLinks(SphinxPostTransform):
    """Inline code that names a documented object links to its entry.

    The user guide names functions by their path inside the package, in code
    (``equations.soil.bekker_pressure`` is ``trackcalc.equations.soil.bekker_pressure``,
    docs/model.md); a path that is an entry of the reference, directly or as a re-export,
    becomes a link to it.  Anything else stays plain code: no guess, no warning.
    """

    default_priority = 5  # before Sphinx resolves the references (10)

    def run(self, **kwargs) -> None:
        domain = self.env.get_domain("py")
        for node in list(self.document.findall(nodes.literal)):
            if isinstance(node.parent, (nodes.reference, addnodes.pending_xref)) \
                    or "xref" in node.get("classes", []):
                continue
            text = node.astext()
            if not DOTTED.fullmatch(text):
                continue
            path = text.removesuffix("()")
            for candidate in (path, f"{PACKAGE}.{path}"):
                target = candidate if candidate in domain.objects else _canonical(candidate)
                if target in domain.objects or target in domain.modules:
                    ref = addnodes.pending_xref(
                        "", refdomain="py", reftype="obj", reftarget=target,
                        refexplicit=True, refwarn=False, refdoc=self.env.docname)
                    ref["py:module"] = None
                    ref["py:class"] = None
                    node.replace_self(ref)
                    ref += node
                    break


def setup(app):
    app.connect("config-inited", write_pages)
    app.connect("missing-reference", resolve_alias)
    app.add_post_transform(CodeLinks)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
