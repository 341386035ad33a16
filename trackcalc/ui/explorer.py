"""The explorer base that the track-model and the soil explorers share.

:class:`Explorer` gathers a burst of changes from the browser into one update,
guards the callbacks (an error is shown, not lost), writes the exports next to an
existing file rather than over it, with a download link, after "Writing…" and with
its buttons disabled (:mod:`trackcalc.ui.exports`), refuses to export while the
controls describe a case the plots cannot show, shows a static picture where its
widgets cannot be (:data:`STATIC_NOTE`), and closes the explorers a notebook cell
made in an earlier run of that cell.
"""

from __future__ import annotations

import asyncio
import base64
import html
import math
import time
import weakref
from pathlib import Path

import ipywidgets as widgets

from ..core.errors import TrackcalcError
from .canvas import NO_IPYMPL_NOTE, in_kernel, live_canvas_available
from .exports import Busy, download_link, free_path

__all__ = ["Explorer", "COALESCE_S", "STATIC_NOTE"]


#: Changes that arrive from the browser within this time after an update
#: [s] are gathered into one update with the latest values: a burst of key
#: presses never queues up updates of values already passed.
COALESCE_S = 0.02

#: What the explorer cell shows where its widgets cannot be (a notebook
#: opened without running it): this line above a picture of the figures.
STATIC_NOTE = "Run the notebook to get the sliders (a picture of the starting case):"


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


#: The explorers alive: ``{(cell, kind, export name): [(weakref, execution count), ...]}``.
_LIVE: dict = {}


def _execution() -> tuple:
    """The running notebook cell and its execution count, or ``("", None)`` outside a kernel.

    The cell is the id JupyterLab sends with the code, else (nbclient, Voilà)
    a hash of the code itself: running the same cell again gives the same key.
    """
    try:
        from IPython import get_ipython

        shell = get_ipython()
        kernel = getattr(shell, "kernel", None)
        parent = (kernel.get_parent("shell") if kernel is not None else None) or {}
    except Exception:  # noqa: BLE001 - an old or odd kernel: no registry
        return "", None
    if not parent:
        return "", None
    cell = parent.get("metadata", {}).get("cellId") or ""
    if not cell:
        code = parent.get("content", {}).get("code", "")
        cell = f"code-{hash(code) & 0xFFFFFFFF:08x}"
    return cell, getattr(shell, "execution_count", None)


def _register(explorer) -> None:
    """Close the explorers this cell made in an earlier run (same kind and export name)."""
    cell, count = _execution()
    if count is None:  # plain Python: nothing runs again
        return
    key = (cell, explorer._kind, explorer.export_name)
    kept = []
    for ref, old_count in _LIVE.get(key, []):
        other = ref()
        if other is None:
            continue
        if old_count != count:
            other.close()
        else:
            kept.append((ref, old_count))
    _LIVE[key] = [*kept, (weakref.ref(explorer), count)]


class Explorer:
    """The machinery both explorers share: scheduling, export, registry, display.

    A subclass builds its controls and figures, then calls
    :meth:`_start_machinery`; it provides ``update()`` (recompute from the
    controls and move the artists), ``_set_error(exc, unexpected)``,
    ``widget`` (its whole widget tree), ``export_path`` (the export box),
    ``export_buttons`` (disabled while an export writes) and either
    ``live_figures`` (``{name: LiveFigure}``) or its own ``_figures()``.  It
    calls :meth:`_show_error` where an update fails and :meth:`_clear_error`
    where one succeeds, and writes its exports through :meth:`_exporting`.  Its
    class attribute ``_kind`` names it in the registry that closes the explorers
    a cell made when the cell runs again.

    Attributes
    ----------
    error : str
        why the plots do not show what the controls say (the last update's
        error, which the status line shows); empty when they do.  An export
        is refused while it is not empty [-]
    """

    _kind = "explorer"

    def _start_machinery(self, export_name: str) -> None:
        self.export_name = export_name
        self.update_count = 0
        self.last_update_s = float("nan")
        self.last_timings = {}
        self.last_redraw = {}
        self._want = None
        self._handle = None
        self._quiet_until = 0.0
        self._closed = False
        self.progress = widgets.HTML(layout=widgets.Layout(display="none"))
        self.progress.add_class("trackcalc-progress")
        self._set_progress("done")
        self.error = ""
        self.export_status = widgets.HTML()
        self.export_status.add_class("trackcalc-export-status")
        self._busy = Busy(self.export_buttons, self._show_export_status)
        self.note = widgets.HTML(f"<i>{html.escape(NO_IPYMPL_NOTE)}</i>"
                                 if in_kernel() and not live_canvas_available() else "")
        _register(self)

    # -- scheduling ------------------------------------------------------

    def _request(self, what: str, from_browser: bool) -> None:
        """Ask for an update (``"update"``) or a redraw of the panels (``"panels"``).

        From Python it runs at once.  From the browser it runs from the
        event loop, after the messages already waiting: changes that arrive
        during an update, or within :data:`COALESCE_S` after it, become one
        update with the latest values.
        """
        self._want = "update" if "update" in (what, self._want) else what
        loop = _running_loop() if from_browser else None
        if loop is None:
            if self._handle is not None:
                self._handle.cancel()
                self._handle = None
            self._flush()
            return
        if self._handle is None:
            self._set_progress("busy")
            delay = COALESCE_S if time.monotonic() < self._quiet_until else 0.0
            self._handle = loop.call_later(delay, self._flush)

    def _flush(self) -> None:
        self._handle = None
        what, self._want = self._want, None
        if what is None or self._closed:
            return
        try:
            self._guarded(self.update if what == "update" else self._update_panels_only)
        finally:
            self._quiet_until = time.monotonic() + COALESCE_S
            self.update_count += 1
            self._set_progress("done")

    def _update_panels_only(self):  # pragma: no cover - the soil explorer has no panels
        return self.update()

    def apply_pending(self) -> None:
        """Run now an update the browser asked for that is still waiting.

        Changes from the browser are gathered for :data:`COALESCE_S`; an export
        (or anything else that reads the explorer's case) calls this first, so that it
        sees the controls' last values.
        """
        if self._handle is not None:
            self._handle.cancel()
            self._flush()

    def _set_progress(self, state: str) -> None:
        ms = 1e3 * self.last_update_s if math.isfinite(self.last_update_s) else 0.0
        parts = "".join(f" data-{k}-ms=\"{1e3 * v:.1f}\"" for k, v in self.last_timings.items())
        parts += "".join(f" data-redraw-{k}=\"{v}\"" for k, v in self.last_redraw.items())
        self.progress.value = (f"<span data-state=\"{state}\" data-count=\"{self.update_count}\""
                               f" data-ms=\"{ms:.1f}\"{parts}>{state} {self.update_count}</span>")

    def _show_error(self, text: str) -> None:
        """Record an update's error (the status line says it): exports are refused."""
        self.error = text

    def _clear_error(self) -> None:
        self.error = ""

    def _guarded(self, action) -> None:
        """Run a callback's action; no exception escapes into the widget machinery."""
        try:
            action()
        except Exception as exc:  # noqa: BLE001 - shown to the user instead of lost
            self._set_error(exc, unexpected=not isinstance(exc, TrackcalcError))

    # -- export ----------------------------------------------------------

    def _exporting(self, write):
        """Run ``write()`` (which writes one file and says so) as an export does.

        A waiting update runs first (:meth:`apply_pending`).  While the plots
        cannot show what the controls say (:attr:`error`), nothing is written:
        the file would hold the last valid case under the controls' values.
        Else :attr:`export_status` says "Writing…" at once and the export buttons
        are disabled until ``write`` returns (:class:`~trackcalc.ui.exports.Busy`).

        Returns
        -------
        what ``write`` returns, or None if the export was refused
        """
        if self._busy.running:
            return None
        self.apply_pending()
        if self.error:
            self.export_status.value = (
                "<span style='color:#b00'><b>Not exported</b>: the controls describe a case "
                f"that cannot be computed ({html.escape(self.error)}).</span><br>The plots "
                "still show the last valid case; change the controls (or reset them) and "
                "export again.")
            return None
        return self._busy.run(write)

    def _show_export_status(self, text: str) -> None:
        self.export_status.value = text

    def _export_target(self, path, suffix: str) -> Path:
        """The file to write: ``path`` or the export box's text, never an existing file."""
        text = self.export_path.value.strip() if path is None else str(path)
        target = Path(text or self.export_name).expanduser()
        if target.suffix.lower() not in (".xlsx", ".toml"):
            target = target.with_name(target.name + suffix)
        elif target.suffix.lower() != suffix:
            target = target.with_suffix(suffix)
        return free_path(target.absolute())

    def _exported(self, out: Path, mime: str, what: str) -> None:
        self.export_status.value = (
            f"<span style='color:#060'>✓ Wrote {what} <code>{html.escape(str(out))}</code></span>"
            f" — {download_link(out, mime)}")

    def _export_failed(self, exc) -> None:
        self.export_status.value = (
            f"<span style='color:#b00'><b>Export failed</b>: {html.escape(str(exc))}</span>"
            "<br>Nothing was written; change the name or folder and export again.")

    # -- display and closing ---------------------------------------------

    def _figures(self):
        return list(self.live_figures.values())

    def close(self) -> None:
        """Close the figures and the widgets (the cell's output goes blank)."""
        if self._closed:
            return
        self._closed = True
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None
        for fig in self._figures():
            fig.close()
        for w in self._own_widgets():
            w.close()
        for key, entries in list(_LIVE.items()):
            _LIVE[key] = [(ref, n) for ref, n in entries if ref() not in (self, None)]
            if not _LIVE[key]:
                del _LIVE[key]

    def _own_widgets(self):
        out, stack = [], [self.widget]
        while stack:
            w = stack.pop()
            out.append(w)
            stack.extend(getattr(w, "children", ()))
        return out

    def static_html(self) -> str:
        """The static picture: :data:`STATIC_NOTE` and the figures as images."""
        images = "".join(
            f"<img src=\"data:image/png;base64,{base64.b64encode(f.picture()).decode('ascii')}\""
            f" alt=\"{html.escape(f.name)}\" style=\"max-width: 100%\"><br>"
            for f in self._figures())
        return f"<p><i>{html.escape(STATIC_NOTE)}</i></p>{images}"

    def _repr_mimebundle_(self, **kwargs):
        """Display as :attr:`widget`; without a kernel, a picture and one line instead."""
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = f"{type(self).__name__}: {STATIC_NOTE[:-1]}."
        bundle["text/html"] = self.static_html()
        return bundle
