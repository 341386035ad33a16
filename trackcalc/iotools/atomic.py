"""Writing files, the one home of it: a file appears whole or not at all.

Every file trackcalc writes goes through this module, and no other module
renames or replaces a file (``tests/iotools/test_atomic.py`` checks).  The content
goes to a temporary file beside the target, ``.NAME.XXXXXXXX.tmpSUFFIX``
(for ``book.xlsx``: ``.book.xlsx.k3j9x2ab.tmp.xlsx``, in the same folder, so
that the rename is atomic), which is renamed onto the target once it is
whole, with the usual permissions (the umask's, not the temporary file's
private ones).  A failure removes the temporary file and leaves the target
as it was.

- :class:`OutputTransaction`: the files of one command (``trackcalc run -o
  r.csv -o book.xlsx``), checked and reserved before any work, then
  renamed onto their targets together, or none of them.
- :func:`write_atomic`: one file through the same steps (the workbooks, the
  fieldbook's CSV, the explorers' exports, ``trackcalc init``).
- :func:`check_replaceable`: what neither of them replaces: a workbook open in
  LibreOffice, a symbolic link, a read-only file.
- :func:`remove_stale_temporaries`: the temporary files a killed run left
  beside a target, after :data:`STALE_TEMPORARY_S`.

One temporary name pattern: a writer handed a temporary file of a
transaction (the command line gives the workbook writer its ``-o``
temporary) writes into it, rather than beside it through a temporary of its
own, so that a run killed half-way (SIGKILL) leaves one ``.NAME.*.tmp*``
file per target, which a later run removes.  A failure names the target,
never the temporary file; and what a half-done writer leaves to fail again
on its way out (openpyxl's ZipFile, closing itself on a full disk) is
released here, quietly, since the error it met is already reported.
"""

from __future__ import annotations

import gc
import os
import sys
import tempfile
import time
import traceback
from pathlib import Path

from ..core.errors import CaseFileError

__all__ = ["OutputTransaction", "write_atomic", "check_replaceable",
           "remove_stale_temporaries", "STALE_TEMPORARY_S"]

#: A temporary file of a run that was killed is removed by a later run after this [s].
STALE_TEMPORARY_S = 3600.0


def check_replaceable(path, option: str = "") -> None:
    """Refuse to replace what a user would not want replaced underneath them.

    Parameters
    ----------
    path : str or Path
        the file to be written [-]
    option : str, optional
        the command-line option that named it (``"-o"``), in front of the message [-]

    Raises
    ------
    CaseFileError
        when LibreOffice's lock file ``.~lock.NAME#`` stands beside it (the
        workbook is open there), when it is a symbolic link (a new file would
        replace the link, not the file it points to), or when it exists and is
        read-only
    """
    out = Path(path)
    name = f"{option} {out}" if option else str(out)
    lock = out.parent / f".~lock.{out.name}#"
    if lock.exists():  # LibreOffice's lock file: the workbook is open there
        raise CaseFileError(f"{name} is open in LibreOffice (lock file {lock.name}): "
                            "close it there first, or write to another name")
    if out.is_symlink():
        raise CaseFileError(f"{name} is a symbolic link to {os.readlink(out)}: give "
                            "the file itself (a new file would replace the link)")
    if out.exists() and not out.stat().st_mode & 0o222:
        raise CaseFileError(f"{name} exists and is read-only: make it writable or "
                            "write to another name")


def remove_stale_temporaries(path) -> None:
    """Remove what a killed run (SIGKILL, power loss) left beside ``path``: ``.NAME.*.tmp*``.

    Only files of that pattern, older than :data:`STALE_TEMPORARY_S`, so that a
    run still writing the same target keeps its own; and the nested
    ``..NAME.*.tmp*`` that versions before issue 17 left (a workbook writer's
    temporary beside the command's).

    Parameters
    ----------
    path : str or Path
        the file about to be written [-]
    """
    out = Path(path)
    now = time.time()
    stale = [*out.parent.glob(f".{out.name}.*.tmp*"), *out.parent.glob(f"..{out.name}.*.tmp*")]
    for tmp in stale:
        try:
            if tmp.is_file() and now - tmp.stat().st_mtime > STALE_TEMPORARY_S:
                tmp.unlink()
        except OSError:
            pass  # not ours to fight over: a file we cannot remove stays


#: The temporary files of the open transactions: a writer handed one writes into it.
_RESERVED: set[str] = set()


def _key(path) -> str:
    return os.path.abspath(path)


def _reserve(target: Path, option: str = "") -> Path:
    """A new empty temporary file beside ``target``, ``.NAME.XXXXXXXX.tmpSUFFIX``.

    Raises
    ------
    CaseFileError
        when no file can be made in the folder, naming the target (after
        ``option``, the command-line option that named it), not the temporary file
    """
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}",
                                   dir=folder)
    except OSError as exc:
        name = f"{option} {target}" if option else str(target)
        raise CaseFileError(f"{name}: cannot write in folder {folder} "
                            f"({exc.strerror or exc})") from None
    os.close(fd)
    return Path(tmp)


def _release(exc: BaseException) -> None:
    """Free what a failed writer left in the frames of ``exc``, ignoring what it raises then.

    openpyxl's save leaves its ZipFile open when a write fails (a full disk);
    collected later, the ZipFile closes itself, fails again, and Python prints
    ``Exception ignored in ... Traceback`` after the error line.  Its frames
    are cleared here, under a hook that drops what the finalisers raise: the
    error they would repeat is the one being reported.
    """
    hook = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        traceback.clear_frames(exc.__traceback__)
        gc.collect()
    finally:
        sys.unraisablehook = hook


def _named(exc: OSError, tmp: Path, target: Path) -> OSError:
    """``exc``, naming ``target`` where it named the temporary file (or nothing)."""
    if exc.filename not in (None, str(tmp)) or exc.errno is None:
        return exc
    return type(exc)(exc.errno, exc.strerror, str(target))


def _file_mode() -> int:
    """The mode of a new file under the process's umask (mkstemp makes its files private)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _publish(tmp: Path, target: Path, mode: int) -> None:
    """Give ``tmp`` the usual mode and rename it onto ``target``."""
    os.chmod(tmp, mode)
    os.replace(tmp, target)


class OutputTransaction:
    """The files one command writes: checked and reserved before any work, written all or none.

    :meth:`add` checks a target (a file name, not a folder, in a folder that
    exists) and reserves a temporary file beside it, which also proves that
    the folder is writable; so a bad ``-o`` fails before anything is computed
    or printed.  :meth:`write` fills the temporary file, :meth:`commit`
    renames every temporary file onto its target once all are written.  On
    leaving the ``with`` block, temporary files not committed are removed, so
    a failure anywhere leaves the targets as they were.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> with OutputTransaction() as outputs:
    ...     target = outputs.add("-o", folder / "a.txt", suffixes=(".txt",))
    ...     outputs.write(target, lambda tmp: tmp.write_text("whole", encoding="utf-8"))
    ...     [p.name for p in outputs.commit()]
    ['a.txt']
    >>> sorted(p.name for p in folder.iterdir())
    ['a.txt']
    """

    def __init__(self):
        self._staged: dict[Path, Path] = {}  # target -> its temporary file

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for tmp in self._staged.values():
            _RESERVED.discard(_key(tmp))
            tmp.unlink(missing_ok=True)
        self._staged.clear()

    def __iter__(self):
        return iter(list(self._staged))

    def add(self, option: str, path, suffixes: tuple[str, ...] = ()) -> Path:
        """Check ``path`` (given as ``option``) and reserve its temporary file.

        Parameters
        ----------
        option : str
            the command-line option that named the file, for the messages [-]
        path : str or Path
            the file to write [-]
        suffixes : tuple of str, optional
            the suffixes allowed (lower case, with the dot); any when empty [-]

        Returns
        -------
        Path
            ``path``, the key of :meth:`write`

        Raises
        ------
        CaseFileError
            for a folder, an unknown suffix, a missing folder, a target given
            twice, one :func:`check_replaceable` refuses, or a folder where no
            file can be made
        """
        out = Path(path)
        if out.is_dir():
            raise CaseFileError(f"{option} {out} is a folder; give a file name"
                                + (f" ending in {' or '.join(suffixes)}" if suffixes else ""))
        if suffixes and out.suffix.lower() not in suffixes:
            raise CaseFileError(f"{option} {out}: unknown output format "
                                f"{out.suffix or '(none)'!r}; use a "
                                f"{' or '.join(suffixes)} file")
        folder = out.parent
        if not folder.exists():
            raise CaseFileError(f"{option} {out}: folder {folder} does not exist")
        if not folder.is_dir():
            raise CaseFileError(f"{option} {out}: {folder} is not a folder")
        key = out.resolve()
        if any(t.resolve() == key for t in self._staged):
            raise CaseFileError(f"{option} {out} is given twice")
        check_replaceable(out, option)
        remove_stale_temporaries(out)
        tmp = _reserve(out, option)
        self._staged[out] = tmp
        _RESERVED.add(_key(tmp))
        return out

    def write(self, target: Path, write) -> None:
        """``write(tmp)`` fills the temporary file of ``target``.

        Raises
        ------
        CaseFileError
            for an ``OSError`` of ``write``, naming ``target``; a
            ``CaseFileError`` of ``write`` names ``target`` instead of the
            temporary file
        """
        tmp = self._staged[target]
        try:
            write(tmp)
        except OSError as exc:
            _release(exc)
            raise CaseFileError(f"cannot write {target}: {exc.strerror or exc}") from None
        except CaseFileError as exc:  # the workbook writer names the file it was given
            raise CaseFileError(str(exc).replace(str(tmp), str(target))) from None

    def commit(self) -> list[Path]:
        """Rename every temporary file onto its target; on a failure, remove those renamed.

        All or none: when a rename fails, or the run is interrupted between
        two renames (Ctrl-C, or SIGTERM made a ``KeyboardInterrupt``), the
        targets this commit has already replaced are removed, so that no mix
        of this run's files and older ones is left.

        Returns
        -------
        list of Path
            the targets written, in the order they were added

        Raises
        ------
        CaseFileError
            when a rename fails, naming the file and the files removed
        """
        mode = _file_mode()
        done: list[Path] = []
        current = None
        try:
            for target, tmp in self._staged.items():
                current = target
                _publish(tmp, target, mode)
                done.append(target)
        except BaseException as exc:
            if (not isinstance(exc, OSError) and current is not None and current not in done
                    and not self._staged[current].exists()):
                done.append(current)  # interrupted after its rename, before it was counted
            for target in done:  # all or none: the ones of this run already in place go
                target.unlink(missing_ok=True)
            if not isinstance(exc, OSError):
                raise
            removed = f" (removed {', '.join(map(str, done))}, written by this run)" if done \
                else ""
            raise CaseFileError(f"cannot write {current}: {exc.strerror or exc}{removed}") \
                from None
        finally:
            for target in done:
                _RESERVED.discard(_key(self._staged[target]))
            self._staged = {t: p for t, p in self._staged.items() if t not in done}
        return done


def write_atomic(path, write) -> Path:
    """Write one file through a temporary file in the same folder, then rename.

    ``write(tmp_path)`` writes the content; if it raises, the temporary file
    is removed and an existing file at ``path`` is left untouched.  The
    target is checked first (:func:`check_replaceable`), and temporary files
    that killed runs left beside it are removed (:func:`remove_stale_temporaries`).
    A ``path`` that is itself the temporary file of an open
    :class:`OutputTransaction` is written directly: the transaction renames
    it, and no second temporary file is made beside it.

    Parameters
    ----------
    path : str or Path
        the file to write [-]
    write : callable
        ``write(tmp_path)`` writes the whole content to ``tmp_path`` [-]

    Returns
    -------
    Path
        ``path``

    Raises
    ------
    CaseFileError
        for a folder that does not exist or where no file can be made, or a
        target that :func:`check_replaceable` refuses
    OSError
        when the content cannot be written or renamed, naming ``path`` (not
        the temporary file); what else ``write`` raises is passed on as it is
        (the callers name the file in their messages)

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "case.toml"
    >>> write_atomic(p, lambda tmp: tmp.write_text("[soil]\\n", encoding="utf-8")).name
    'case.toml'
    >>> p.read_text(encoding="utf-8")
    '[soil]\\n'
    """
    path = Path(path)
    if _key(path) in _RESERVED:  # a transaction's temporary file: it is renamed by the transaction
        try:
            write(path)
        except OSError as exc:
            _release(exc)
            raise
        return path
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise CaseFileError(f"cannot write {path}: folder {folder} does not exist")
    check_replaceable(path)
    remove_stale_temporaries(path)
    tmp = _reserve(path)
    try:
        write(tmp)
        _publish(tmp, path, _file_mode())
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        _release(exc)
        raise _named(exc, tmp, path) from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
