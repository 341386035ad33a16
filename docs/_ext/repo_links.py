"""Markdown links to files of the repository, in a site that holds only some of them.

The Markdown of ``docs/`` and the READMEs that the site includes (``README.md`` on the front
page, ``data/README.md``, ``tests/README.md``, ``bench/README.md``) link to each other by
their paths in the repository, as they should on GitHub.  In the site a README is a page
(``data/README.md`` is ``data.html``): this post-transform, which runs before MyST resolves
the links, points a link to such a README (or to its folder) at its page, with the same
section anchor.  A link to any other file of the repository (a script, a notebook's
source) has no page in the site: it is shown as the file's path in code style, without a
link.  A link to a path that is not in the repository is left to MyST, which warns.
"""

from __future__ import annotations

from pathlib import Path

from docutils import nodes
from sphinx import addnodes
from sphinx.transforms.post_transforms import SphinxPostTransform

#: The READMEs of the repository that are pages of the site: repository path -> page.
PAGES = {
    "README.md": "index",
    "data/README.md": "data",
    "tests/README.md": "development/tests",
    "bench/README.md": "development/bench",
}


def _repository_path(root: Path, srcdir: Path, docname: str, target: str) -> str | None:
    """The path in the repository of a link's target, or None when it names no file."""
    bases = [(srcdir / docname).parent, root]
    bases += [(root / readme).parent for readme, page in PAGES.items() if page == docname]
    for candidate in [Path(target)] + [base / target for base in bases]:
        try:
            path = candidate.resolve(strict=False)
            rel = path.relative_to(root)
        except ValueError:
            continue
        for suffix in ("", ".md"):
            full = root / (rel.as_posix() + suffix)
            if full.is_file():
                return (rel.as_posix() + suffix)
            if full.is_dir() and (full / "README.md").is_file():
                return (rel / "README.md").as_posix()
    return None


class RepositoryLinks(SphinxPostTransform):
    """Point MyST links to the repository's READMEs at their pages (before MyST runs)."""

    default_priority = 8  # MyST's reference resolver runs at 9

    def run(self, **kwargs) -> None:
        root = Path(self.config.repository_root)
        srcdir = Path(self.env.srcdir)
        for node in list(self.document.findall(addnodes.pending_xref)):
            if node.get("reftype") != "myst":
                continue
            target = node["reftarget"]
            if node.get("refdomain") == "doc":
                if target in self.env.all_docs:
                    continue
            elif "://" in target or target.startswith(("#", "mailto:")):
                continue
            rel = _repository_path(root, srcdir, node.get("refdoc", self.env.docname),
                                   target.split("#")[0])
            if rel is None:
                continue
            page = PAGES.get(rel)
            if page is not None and page in self.env.all_docs:
                node["refdomain"] = "doc"
                node["reftarget"] = page
                anchor = node.get("reftargetid") or (
                    target.split("#", 1)[1] if "#" in target else None)
                node["reftargetid"] = anchor
                continue
            text = node.astext() or rel
            node.replace_self(nodes.literal(text, text, classes=["repository-path"]))


def setup(app):
    app.add_config_value("repository_root", "", "env")
    app.add_post_transform(RepositoryLinks)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
