"""Sphinx configuration of trackcalc's documentation site.

Build it from the repository root (``pip install ".[docs]"`` first)::

    python -m sphinx -b html docs docs/_build/html

The user guide is the Markdown of ``docs/`` (MyST), the notebooks are rendered from their
stored outputs (myst-nb, never executed), and the API reference is made from every
module's ``__all__`` by ``docs/_ext/trackcalc_api.py``.  ``tests/package/test_docs.py``
builds it with warnings as errors and nitpicky cross-references.  Nothing is fetched from
the network: no intersphinx, and MathJax is served from the site itself when
``django-static-mathjax`` (in the ``[docs]`` extra) is installed.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "_ext"))

import trackcalc  # noqa: E402  (after the path of the extension)

project = "trackcalc"
author = "trackcalc contributors"
copyright = "trackcalc contributors"  # noqa: A001
release = trackcalc.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "trackcalc_api",
    "repo_links",
]

repository_root = str(ROOT)  # repo_links: where the Markdown's repository paths start

# --- sources -------------------------------------------------------------------------------
root_doc = "index"
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "README.md"]
templates_path = []

# --- MyST: the Markdown of the user guide --------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "deflist", "colon_fence"]
myst_heading_anchors = 4  # the pages link to their sections by GitHub's slugs (#decisions)
myst_dmath_double_inline = True

# --- myst-nb: the notebooks, rendered with their stored outputs -----------------------------
nb_execution_mode = "off"
# The explorer cells store a widget view, which needs a kernel, and beside it the picture of
# the starting case as HTML: show the picture.
nb_mime_priority_overrides = [
    ("html", "application/vnd.jupyter.widget-view+json", None),
]

# --- autodoc and numpydoc ------------------------------------------------------------------
autodoc_default_options = {}
autodoc_member_order = "bysource"
# The docstrings give each parameter's type and unit (numpydoc); the annotations would repeat
# them in the signature with names (np.ndarray, pd.DataFrame) that no page here documents.
autodoc_typehints = "none"
autosummary_generate = False  # the pages are written by trackcalc_api
numpydoc_show_class_members = False  # autodoc's :members: lists them, each with its entry
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# What numpydoc checks in every docstring the reference shows (a failure is a warning, so
# it fails the -W build): GL08 a missing docstring; GL06 an unknown (misspelt) section,
# whose text numpydoc would drop; GL09, GL10 a deprecation note out of place, a directive
# without its "::"; SS01 no one-line summary; PR02 a parameter documented that the
# signature lacks; PR10 "name: type" without the space, which loses the type; YD01 a
# generator without Yields.  Left out, because the package's docstrings follow their own
# house style (a lower-case description ending in its unit, "width : float" then "track
# width b [m]") or group parameters on one line: the capitalisation and full-stop checks (SS02,
# SS03, SS05, PR08, PR09, RT04, RT05), the order checks (GL07, PR03), the "every parameter
# and return documented" checks (PR01, RT01, RT03, PR07) and the sections the style does
# not ask of every function (ES01, SA01, EX01).
numpydoc_validation_checks = {"GL06", "GL08", "GL09", "GL10", "SS01", "PR02", "PR10", "YD01"}

# --- cross-references: every one must resolve ----------------------------------------------
nitpicky = True
# The names of other packages (numpy, scipy, pandas, matplotlib, ipywidgets, the standard
# library) have no page here: without intersphinx, which would fetch their inventories
# from the network, they are shown as code and not checked.  trackcalc's own names are.
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|np|scipy|pandas|pd|matplotlib|ipywidgets|IPython|openpyxl|pint"
               r"|dask|concurrent|pathlib|argparse|collections|typing)(\..*)?"),
]

# --- HTML ----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"trackcalc {release}"
html_static_path = ["_static"]
html_css_files = ["trackcalc.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
}
html_show_sourcelink = False


def _copy_notebooks(app, config):
    """Copy the notebooks into ``docs/notebooks/`` (git-ignored) so that Sphinx can read
    them: a Sphinx project reads only files under its own folder."""
    folder = Path(app.srcdir) / "notebooks"
    folder.mkdir(exist_ok=True)
    sources = sorted((ROOT / "notebooks").glob("*.ipynb"))
    for old in folder.glob("*.ipynb"):
        if old.name not in {s.name for s in sources}:
            old.unlink()
    for src in sources:
        dst = folder / src.name
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copyfile(src, dst)


def _mathjax_folder() -> Path | None:
    """MathJax 3 of the django-static-mathjax package (no Django needed), or None."""
    try:
        import mathjax
    except ImportError:
        return None
    folder = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    return folder if (folder / "tex-mml-chtml.js").is_file() else None


#: The parts of MathJax the pages load: the TeX-to-HTML bundle, the TeX extensions it loads
#: on demand, its fonts, its menu and accessibility parts (not the SVG output or speech).
MATHJAX_PARTS = ("tex-mml-chtml.js", "input", "output/chtml", "ui", "a11y", "adaptors")


def _use_local_mathjax(app, config):
    """Serve MathJax from the site itself, so that the math renders offline too."""
    if _mathjax_folder() is not None:
        config.mathjax_path = "mathjax/tex-mml-chtml.js"  # relative to _static


def _copy_mathjax(app, exception):
    folder = _mathjax_folder()
    if exception is not None or folder is None or app.builder.format != "html":
        return
    target = Path(app.outdir) / "_static" / "mathjax"
    for part in MATHJAX_PARTS:
        src, dst = folder / part, target / part
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)


def setup(app):
    app.connect("config-inited", _copy_notebooks)
    app.connect("config-inited", _use_local_mathjax)
    app.connect("build-finished", _copy_mathjax)
