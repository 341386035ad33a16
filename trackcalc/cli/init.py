"""``trackcalc init PATH``: write the default case as a commented TOML file to start from.

An existing file is kept unless ``--force`` is given; the file is written
atomically (:func:`trackcalc.iotools.atomic.write_atomic`), so a failure
leaves the old one as it was.
"""

from __future__ import annotations

from pathlib import Path

from ..core.errors import CaseFileError
from ..iotools.atomic import OutputTransaction, write_atomic
from ..iotools.casefile import default_case_text
from .console import say

__all__ = ["cmd_init"]


def cmd_init(args, outputs: OutputTransaction) -> int:  # one file: outputs stays empty
    """``trackcalc init``: the default case file at ``args.path``."""
    path = Path(args.path)
    if path.exists() and not args.force:
        raise CaseFileError(f"{path} exists; use --force to overwrite it")
    write_atomic(path, lambda tmp: tmp.write_text(default_case_text(), encoding="utf-8"))
    say(f"wrote {path}")
    return 0
