"""Interactive explorer of the track models (user layer, needs ipywidgets).

:class:`ModelExplorer` puts sliders on the soil, vehicle and track
parameters of a case and keeps two figures up to date: the slip sweep
(:func:`trackcalc.ui.plotting.plot_performance`) and, below it with its own
slip slider, the panels the caller chooses — the contact pressure or the
shear stress along the track (:func:`trackcalc.ui.plotting.plot_contact_distribution`)
and the deformed track over the soil (:func:`trackcalc.ui.plotting.plot_track_shape`).
Optional controls (``extra=``) set the tilt of the rigid and flexible tracks
(or leave it to the weight transfer), the exit-angle rule and ratio, and
the sinkage mode.  The logic needs no kernel: setting
``explorer.sliders["c_a"].value`` in plain Python runs the same handler a
browser would, so it is tested with pytest.

The pieces both explorers share live here too: :class:`ValueSlider` (a
slider whose value the browser's rounding cannot change, with a box to type
an exact number), the figures (an ipympl canvas when ipympl is installed,
else a PNG image; never a pyplot figure, so no other cell shows them), the
redraw that blits the moving lines, the export with a download link, and
the registry that closes an explorer when its cell runs again.

Not imported by ``import trackcalc``.  No ``%matplotlib`` magic is needed:
the explorers make their own canvases.
"""

from __future__ import annotations

import asyncio
import base64
import dataclasses
import html
import io
import math
import textwrap
import time
import warnings
import weakref
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..core.errors import InputError, TrackcalcError
from ..core.parameters import EXIT_RULES, SINKAGE_MODES, parameter
from ..iotools.workbook import EXPLORER_MARK, write_workbook
from ..models import contact_profile, sweep
from .plotting import (
    FastRedraw,
    contact_line_data,
    contact_title,
    draw_track_shape,
    follow_lines,
    performance_data,
    plot_contact_distribution,
    plot_performance,
    set_pressure_limits,
    track_shape_data,
    update_track_shape,
)

__all__ = ["SliderSpec", "ChoiceSpec", "SLIDERS", "SOIL_SHEAR_SLIDERS", "SPEED_SLIDER",
           "case_sliders", "EXTRA_SLIDERS", "CHOICES", "EXTRA_CONTROLS",
           "PANELS", "ModelExplorer", "ValueSlider", "use_interactive_backend",
           "live_canvas_available"]

#: Points of the explorer's default slip sweep.
DEFAULT_SLIP_POINTS = 61

#: With ``continuous_update=None`` the sliders recompute while dragged if
#: one update (sweep and panels, without drawing; the faster of two runs)
#: takes less than this [s].  Measured with 61 slips: about 10 ms for the two
#: flat models, 45 ms with the rigid track added, 75 ms with the flexible
#: one (bench/bench_explorer.py).
CONTINUOUS_UPDATE_BUDGET_S = 0.1

#: Changes that arrive from the browser within this time after an update
#: [s] are gathered into one update with the latest values: a burst of key
#: presses never queues up updates of values already passed.
COALESCE_S = 0.02

#: What the explorer cell shows where its widgets cannot be (a notebook
#: opened without running it): this line above a picture of the figures.
STATIC_NOTE = "Run the notebook to get the sliders (a picture of the starting case):"

#: The one line said when ipympl is missing.
NO_IPYMPL_NOTE = ("The plots are images redrawn on each change; for live figures install "
                  "ipympl (python -m pip install ipympl) and restart the kernel.")

_MIME_XLSX = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
_MIME_TOML = "application/toml"


# ---------------------------------------------------------------------------
# Figures: a live ipympl canvas, or a PNG image
# ---------------------------------------------------------------------------

def live_canvas_available() -> bool:
    """Whether ipympl is installed, so the explorers show live canvases [-]."""
    try:
        import ipympl.backend_nbagg  # noqa: F401
    except ImportError:
        return False
    return True


def use_interactive_backend() -> bool:
    """Make pyplot's figures live ipympl canvases in a notebook; return whether it could.

    The explorers do not need this (they make their own canvases).  For
    pyplot figures of one's own: with ipympl installed this is
    ``%matplotlib widget``; without it, one line says what to install and
    pyplot stays as it is (the notebook's ``%matplotlib inline`` images).

    Returns
    -------
    bool
        True if pyplot now draws on ipympl canvases [-]
    """
    if not live_canvas_available():
        print(NO_IPYMPL_NOTE)
        return False
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - ipywidgets depends on IPython
        get_ipython = None
    shell = get_ipython() if get_ipython else None
    if shell is not None and getattr(shell, "kernel", None) is not None:
        shell.run_line_magic("matplotlib", "widget")
    else:
        plt.switch_backend("module://ipympl.backend_nbagg")
    return True


def _in_kernel() -> bool:
    """Whether this runs in a Jupyter kernel (a notebook, Voilà), not plain Python."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - ipywidgets depends on IPython
        return False
    return getattr(get_ipython(), "kernel", None) is not None


def _use_live_canvas() -> bool:
    """ipympl canvases in a kernel with ipympl; PNG images elsewhere (plain Python, tests)."""
    return _in_kernel() and live_canvas_available()


class _LiveFigure:
    """One figure of an explorer: its canvas, the widget that shows it, its fast redraw.

    The figure is not a pyplot figure (pyplot would show it again in any
    cell that calls ``plt.show()``): in a kernel with ipympl installed it
    gets an ipympl canvas and manager, else an Agg canvas shown as a PNG
    image.
    """

    def __init__(self, figsize, name: str):
        self.name = name
        self.figure = Figure(figsize=figsize)
        self.fast = None
        if _use_live_canvas():
            from ipympl.backend_nbagg import Canvas, FigureManager

            canvas = Canvas(self.figure)
            FigureManager(canvas, 0)
            canvas.header_visible = False
            canvas.footer_visible = False
            canvas.resizable = False
            canvas.toolbar_position = "right"
            self.view, self._image = canvas, None
        else:
            FigureCanvasAgg(self.figure)
            self._image = widgets.Image(format="png")
            self.view = self._image
        self.view.add_class("trackcalc-figure")
        self.view.add_class(f"trackcalc-figure-{name}")

    @property
    def live(self) -> bool:
        """True on an ipympl canvas [-]."""
        return self._image is None

    def start(self, artists) -> None:
        """Mark the moving artists and draw the first frame."""
        self.fast = FastRedraw(self.figure, artists)
        if self.live:
            self.view.syncing_data_url = False  # no bare-base64 frame for the browser
        self.redraw()
        if self.live:
            # what ipympl's own display (Canvas._repr_mimebundle_) sets and a canvas inside
            # a box never gets: its size and a first image as a data URL (ipympl's frames
            # before the browser is there store bare base64, which the browser cannot show)
            canvas = self.view
            ratio = getattr(canvas, "device_pixel_ratio", 1.0) or 1.0
            w, h = canvas.get_width_height(physical=True)
            canvas.syncing_data_url = True
            canvas._size = (w / ratio, h / ratio)
            canvas._data_url = "data:image/png;base64," + base64.b64encode(
                self.png()).decode("ascii")
            canvas.syncing_data_url = False

    def redraw(self) -> str:
        """Show the moved artists (``"blit"``) or everything (``"full"``)."""
        how = self.fast.redraw()
        if self._image is not None:
            self._image.value = self.png()
        return how

    def png(self) -> bytes:
        """The canvas as drawn, as PNG bytes."""
        from PIL import Image

        pixels = np.asarray(self.figure.canvas.buffer_rgba())
        with io.BytesIO() as out:
            Image.fromarray(pixels).save(out, format="png")
            return out.getvalue()

    def picture(self, dpi=72) -> bytes:
        """The whole figure at a low resolution, as PNG bytes (for the static picture)."""
        with io.BytesIO() as out:
            self.figure.savefig(out, format="png", dpi=dpi)
            return out.getvalue()

    def close(self) -> None:
        if self.live:
            self.view.close()
        else:
            self._image.close()


# ---------------------------------------------------------------------------
# A slider whose value the browser cannot change
# ---------------------------------------------------------------------------

def _decimals(step: float) -> int:
    """Decimals of a slider step: 0.01 -> 2, 0.05 -> 2, 0.5 -> 1, 1 -> 0."""
    return max(0, -math.floor(math.log10(step) + 1e-9))


def _fmt_decimals(fmt: str) -> int:
    """Decimals of a readout format such as ``".2f"`` (0 without a precision)."""
    return int(fmt.split(".")[1].rstrip("f")) if "." in fmt else 0


def to_si(value: float, scale: float) -> float:
    """A value in display units in SI, as the decimal numbers multiply: 5.3 kN -> 5300.0 N.

    Examples
    --------
    >>> 5.300000000000001 * 1000.0, to_si(5.3, 1000.0), to_si(25.5, 0.001)
    (5300.000000000001, 5300.0, 0.0255)
    """
    return float(Decimal(repr(float(value))) * Decimal(repr(float(scale))))


class ValueSlider:
    """A slider and a box for a number, on one value the browser's rounding cannot change.

    Parameters
    ----------
    name : str
        the name; the widgets get the CSS classes ``trackcalc-slider-<name>``
        and ``trackcalc-value-<name>`` [-]
    description : str
        the text beside the slider, unit in brackets [-]
    value : float
        the starting value [display unit]
    lo, hi, step : float
        the slider's range and step [display unit]
    fmt : str
        format of the number in the box for values on the step [-]
    tooltip : str, optional
        shown on hovering the slider [-]
    label_width : str, optional
        CSS width of the description, wide enough for the unit [-]
    on_change : callable, optional
        ``on_change(control, from_browser)`` after a real change [-]

    Attributes
    ----------
    value : float
        the value in use [display unit]: the starting value, exactly, until
        the user moves the slider (then the decimal the slider shows, on its
        step) or types a number in the box (then that number)
    start : float
        the starting value [display unit]
    slider : ipywidgets.FloatSlider
        the slider (no readout: the box shows the value)
    box : ipywidgets.Text
        the value, to read or to type; a number beyond the slider's range
        widens the range
    note : str
        what the last typed text did that needs saying (empty if nothing)
    widget : ipywidgets.HBox
        slider and box

    Notes
    -----
    A FloatSlider's browser view rounds its value to the step and sends it
    back on first display (and whenever the kernel sets a value off the
    step).  An incoming value equal to the slider's rounding of
    :attr:`value` — from 0 or from the slider's minimum, as the browser
    counts its steps — is taken as that echo and changes nothing.

    Examples
    --------
    >>> s = ValueSlider("k_c", "k_c [kN/m^(n+1)]", 5.27, 0.0, 50.0, 0.1, ".2f")
    >>> s.slider.value = 5.3  # the browser's echo of 5.27 on its 0.1 step
    >>> s.value, s.moved
    (5.27, False)
    >>> s.slider.value = 5.4  # a real move: the decimal shown
    >>> s.value, s.box.value
    (5.4, '5.40')
    >>> s.box.value = "75"  # typed above the range: the range follows
    >>> s.value, s.slider.max
    (75.0, 75.0)
    """

    def __init__(self, name, description, value, lo, hi, step, fmt, tooltip="",
                 label_width="15em", on_change=None):
        self.name = name
        self.description = description
        self.step = float(step)
        self.fmt = fmt
        self.start = float(value)
        self.value = float(value)
        self.note = ""
        self.on_change = on_change
        self._holding = False
        self.slider = widgets.FloatSlider(
            value=self.value, min=min(lo, self.value), max=max(hi, self.value), step=step,
            readout=False, description=description, tooltip=tooltip,
            style={"description_width": label_width},
            layout=widgets.Layout(width=f"calc({label_width} + 8.5em)"))
        self.box = widgets.Text(value=self.text(), continuous_update=False,
                                tooltip=f"{description}: type a number and press Enter",
                                layout=widgets.Layout(width="5.8em"))
        self.slider.add_class("trackcalc-slider")
        self.slider.add_class(f"trackcalc-slider-{name}")
        self.box.add_class("trackcalc-value")
        self.box.add_class(f"trackcalc-value-{name}")
        self.widget = widgets.HBox([self.slider, self.box])
        self.slider.observe(self._on_slider, names="value")
        self.box.observe(self._on_box, names="value")

    # -- state -----------------------------------------------------------

    @property
    def moved(self) -> bool:
        """Whether :attr:`value` differs from the start [-]."""
        return self.value != self.start

    @property
    def disabled(self) -> bool:
        return self.slider.disabled

    @disabled.setter
    def disabled(self, value: bool) -> None:
        self.slider.disabled = self.box.disabled = bool(value)

    def text(self, value=None) -> str:
        """A value as the box shows it: on the step in the slider's format, else 6 digits."""
        v = self.value if value is None else float(value)
        d = _fmt_decimals(self.fmt)
        return format(v, self.fmt) if round(v, d) == v else f"{v:.6g}"

    def is_echo(self, shown: float) -> bool:
        """Whether a slider value is the browser's rounding of :attr:`value` [-]."""
        v, lo, hi = self.value, self.slider.min, self.slider.max
        if shown == v:
            return True
        for grid in (round(v / self.step) * self.step,
                     lo + round((v - lo) / self.step) * self.step):
            grid = min(max(grid, lo), hi)
            if abs(shown - grid) <= 1e-9 * max(1.0, abs(grid)):
                return True
        return False

    def set(self, value: float) -> None:
        """Set :attr:`value` exactly (from Python), the slider to it and the box; no callback."""
        self.value = float(value)
        self.note = ""
        self._show(move_slider=True)

    def reset(self) -> None:
        """Back to the start, without a callback."""
        self.set(self.start)

    # -- events ----------------------------------------------------------

    def _show(self, move_slider: bool) -> None:
        self._holding = True
        try:
            if move_slider:
                v = self.value
                if v > self.slider.max:
                    self.slider.max = v
                if v < self.slider.min:
                    self.slider.min = v
                self.slider.value = v
            self.box.value = self.text()
        finally:
            self._holding = False

    def _on_slider(self, change) -> None:
        if self._holding:
            return
        shown = float(change["new"])
        if self.is_echo(shown):
            return
        self.value = round(shown, _decimals(self.step))
        self.note = ""
        self._show(move_slider=False)
        self._changed(change)

    def _on_box(self, change) -> None:
        if self._holding:
            return
        text = change["new"].strip()
        try:
            value = float(text.replace(",", "."))
            if not math.isfinite(value):
                raise ValueError(text)
        except ValueError:
            self.note = f"{self.description}: {text!r} is not a number; it keeps {self.text()}"
            self._show(move_slider=False)
            self._changed(change)
            return
        lo, hi = self.slider.min, self.slider.max
        self.value = value
        self.note = ""
        if not lo <= value <= hi:
            self.note = (f"{self.description}: {self.text()} is beyond the slider's range "
                         f"{format(lo, self.fmt)} to {format(hi, self.fmt)}; the range now "
                         "includes it")
        self._show(move_slider=True)
        self._changed(change)

    def _changed(self, change) -> None:
        if self.on_change is not None:
            self.on_change(self, _from_browser(change))


def _from_browser(change) -> bool:
    """Whether a trait change came from the browser (ipywidgets locks the property then)."""
    owner = change.get("owner") if isinstance(change, dict) else getattr(change, "owner", None)
    return bool(getattr(owner, "_property_lock", None))


def _running_loop():
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


# ---------------------------------------------------------------------------
# What both explorers share: scheduling, export, registry, display
# ---------------------------------------------------------------------------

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


def _free_path(path: Path) -> Path:
    """``path``, or with ``_2``, ``_3``, ... before the suffix if it exists."""
    if not path.exists():
        return path
    k = 2
    while True:
        candidate = path.with_name(f"{path.stem}_{k}{path.suffix}")
        if not candidate.exists():
            return candidate
        k += 1


def _download_link(path: Path, mime: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    name = html.escape(path.name, quote=True)
    return (f"<a download=\"{name}\" href=\"data:{mime};base64,{data}\" "
            f"class=\"trackcalc-download\" style=\"text-decoration: underline\">"
            f"download {html.escape(path.name)}</a>")


class _Explorer:
    """The machinery both explorers share (not public)."""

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
        self.export_status = widgets.HTML()
        self.export_status.add_class("trackcalc-export-status")
        self.note = widgets.HTML(f"<i>{html.escape(NO_IPYMPL_NOTE)}</i>"
                                 if _in_kernel() and not live_canvas_available() else "")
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

    def _set_progress(self, state: str) -> None:
        ms = 1e3 * self.last_update_s if math.isfinite(self.last_update_s) else 0.0
        parts = "".join(f" data-{k}-ms=\"{1e3 * v:.1f}\"" for k, v in self.last_timings.items())
        parts += "".join(f" data-redraw-{k}=\"{v}\"" for k, v in self.last_redraw.items())
        self.progress.value = (f"<span data-state=\"{state}\" data-count=\"{self.update_count}\""
                               f" data-ms=\"{ms:.1f}\"{parts}>{state} {self.update_count}</span>")

    def _guarded(self, action) -> None:
        """Run a callback's action; no exception escapes into the widget machinery."""
        try:
            action()
        except Exception as exc:  # noqa: BLE001 - shown to the user instead of lost
            self._set_error(exc, unexpected=not isinstance(exc, TrackcalcError))

    # -- export ----------------------------------------------------------

    def _export_target(self, path, suffix: str) -> Path:
        """The file to write: ``path`` or the export box's text, never an existing file."""
        text = self.export_path.value.strip() if path is None else str(path)
        target = Path(text or self.export_name).expanduser()
        if target.suffix.lower() not in (".xlsx", ".toml"):
            target = target.with_name(target.name + suffix)
        elif target.suffix.lower() != suffix:
            target = target.with_suffix(suffix)
        return _free_path(target.absolute())

    def _exported(self, out: Path, mime: str, what: str) -> None:
        self.export_status.value = (
            f"<span style='color:#060'>✓ Wrote {what} <code>{html.escape(str(out))}</code></span>"
            f" — {_download_link(out, mime)}")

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


@dataclass(frozen=True)
class SliderSpec:
    """One slider of :class:`ModelExplorer`.

    Attributes: ``name`` (key in :attr:`ModelExplorer.sliders`), ``table``
    and ``key`` of the case parameter, ``label`` and ``unit`` shown beside
    the slider, ``to_si`` (SI value of one display unit), ``step`` and
    ``fmt`` (readout format) of the slider, and the functions ``lo`` and
    ``hi`` giving the range from the case value in display units.
    """

    name: str
    table: str
    key: str
    label: str
    unit: str
    to_si: float
    step: float
    fmt: str
    lo: object
    hi: object

    @property
    def description(self) -> str:
        """The text beside the slider, unit in brackets."""
        return f"{self.label} [{self.unit}]"

    def display_value(self, case) -> float:
        """The case's value in display units (0 for an unset value, the automatic tilt)."""
        value = getattr(getattr(case, self.table), self.key)
        return 0.0 if value is None else value / self.to_si


@dataclass(frozen=True)
class ChoiceSpec:
    """One set of toggle buttons of :class:`ModelExplorer`: a case key with named values."""

    name: str
    table: str
    key: str
    label: str
    options: tuple[str, ...]

    def value(self, case) -> str:
        """The case's value."""
        return getattr(getattr(case, self.table), self.key)


def _slider(table, key, step, fmt, lo, hi) -> SliderSpec:
    """A slider on one case key: label, display unit and scale from the registry.

    Parameters
    ----------
    table, key : str
        the case parameter (:func:`trackcalc.core.parameters.parameter`) [-]
    step, fmt : float, str
        the slider's step [display unit] and readout format [-]
    lo, hi : callable
        the slider's range from the case value [display unit]

    Returns
    -------
    SliderSpec
        named ``key`` in :attr:`ModelExplorer.sliders`

    Examples
    --------
    >>> s = _slider("soil", "K", 0.5, ".1f", lambda v: 0.0, lambda v: 100.0)
    >>> s.description, s.to_si
    ('shear deformation modulus K [mm]', 0.001)
    """
    p = parameter(table, key)
    return SliderSpec(key, table, key, p.label, p.display_unit, p.scale, step, fmt, lo, hi)


#: The sliders every explorer has, in the order shown: ranges are set around
#: the case's values; labels, units and scales are the registry's.
SLIDERS = (
    _slider("soil", "c_a", 0.01, ".2f", lambda v: 0.0, lambda v: max(3.0 * v, 10.0)),
    _slider("soil", "delta", 0.1, ".1f",
            lambda v: 0.0, lambda v: max(v, min(89.0, max(45.0, 1.5 * v)))),
    _slider("soil", "K", 0.5, ".1f", lambda v: min(1.0, v), lambda v: max(4.0 * v, 100.0)),
    _slider("soil", "k_c", 0.1, ".2f",
            lambda v: min(0.0, 2.0 * v), lambda v: max(4.0 * abs(v), 50.0)),
    _slider("soil", "k_phi", 1.0, ".0f",
            lambda v: min(0.0, 2.0 * v), lambda v: max(4.0 * abs(v), 100.0)),
    _slider("soil", "n", 0.01, ".2f", lambda v: min(0.1, v), lambda v: max(1.5, 1.5 * v)),
    _slider("vehicle", "weight", 0.1, ".1f", lambda v: 0.25 * v, lambda v: 3.0 * v),
    _slider("vehicle", "drawbar_height", 0.01, ".2f",
            lambda v: 0.0, lambda v: max(3.0 * v, 1.0)),
    _slider("track", "pretension", 0.1, ".1f", lambda v: 0.0, lambda v: max(3.0 * v, 10.0)),
)

#: The shear sliders of a case with ``[track] shear = "soil"``: c and phi take the
#: places (and ranges) of c_a and delta, labelled from the registry.
SOIL_SHEAR_SLIDERS = (
    _slider("soil", "c", 0.01, ".2f", lambda v: 0.0, lambda v: max(3.0 * v, 10.0)),
    _slider("soil", "phi", 0.1, ".1f",
            lambda v: 0.0, lambda v: max(v, min(89.0, max(45.0, 1.5 * v)))),
)

#: The speed slider of a case with ``[track] internal_resistance_rule = "wong"``, after the
#: vehicle's sliders.
SPEED_SLIDER = _slider("vehicle", "speed", 0.1, ".1f", lambda v: 0.0,
                       lambda v: max(3.0 * v, 30.0))


def case_sliders(case) -> list:
    """The explorer's base sliders for a case: :data:`SLIDERS`, on the shear pair in use.

    With ``[track] shear = "soil"`` the shear sliders act on ``c`` and ``phi``
    (:data:`SOIL_SHEAR_SLIDERS`) instead of ``c_a`` and ``delta``; with
    ``[track] internal_resistance_rule = "wong"`` a speed slider (:data:`SPEED_SLIDER`)
    follows the vehicle's.

    Examples
    --------
    >>> import trackcalc
    >>> [s.name for s in case_sliders(trackcalc.default_case())][:2]
    ['c_a', 'delta']
    >>> soil = trackcalc.default_case().replace(track__shear="soil")
    >>> [s.description for s in case_sliders(soil)][:2]
    ['cohesion c [kPa]', 'internal friction angle φ [deg]']
    """
    out = list(SLIDERS)
    if case.track.shear == "soil":
        out[0:2] = SOIL_SHEAR_SLIDERS
    if case.track.internal_resistance_rule == "wong":
        last = max(k for k, spec in enumerate(out) if spec.table == "vehicle")
        out.insert(last + 1, SPEED_SLIDER)
    return out


#: Optional sliders of the rigid and flexible tracks (``extra=``).  The tilt
#: slider comes with a checkbox: ticked, the tilt follows from the weight
#: transfer (``[track] tilt = "auto"``).
EXTRA_SLIDERS = (
    _slider("track", "tilt", 0.05, ".2f",
            lambda v: 0.0, lambda v: min(44.0, max(5.0, 2.0 * v))),
    _slider("track", "exit_ratio", 0.01, ".2f", lambda v: 0.0, lambda v: 1.0),
    _slider("track", "okello_C", 0.01, ".2f", lambda v: 0.0, lambda v: 1.0),
)

#: Optional toggle buttons (``extra=``).
CHOICES = (
    ChoiceSpec("sinkage", "track", "sinkage", parameter("track", "sinkage").label,
               SINKAGE_MODES),
    ChoiceSpec("exit_rule", "track", "exit_rule", parameter("track", "exit_rule").label,
               EXIT_RULES),
)

#: Names accepted by ``ModelExplorer(extra=...)``.
EXTRA_CONTROLS = tuple(s.name for s in EXTRA_SLIDERS) + tuple(c.name for c in CHOICES)

#: Panels accepted by ``ModelExplorer(panels=...)``, drawn below the
#: performance curves in the order given.
PANELS = ("pressure", "shear", "shape")

_PANEL_QUANTITY = {"pressure": "pressure", "shear": "shear_stress"}
_GROUPS = (("Soil", "soil"), ("Vehicle", "vehicle"), ("Track", "track"))
_AUTO_TILT = "auto"

#: Sizes of the explorer's figures [in]: the performance curves, and the
#: panels below them (one row of stress plots; the track shape takes a row).
_PERF_SIZE = (7.2, 4.2)
_PANEL_WIDTH, _STRESS_HEIGHT = 7.2, 2.3
_PANEL_TITLE_SIZE = 9.5


def _button(description: str, css_class: str, tooltip: str, icon: str = "",
            width: str = "auto", **kwargs):
    """A button of the explorers and the app, with its CSS class (the browser tests find it).

    >>> _button("Reset", "trackcalc-reset", "Set every slider back").description
    'Reset'
    """
    b = widgets.Button(description=description, icon=icon, tooltip=tooltip,
                       layout=widgets.Layout(width=width), **kwargs)
    b.add_class(css_class)
    return b


def _label_width(descriptions) -> str:
    """A CSS width that shows the longest description in full.

    0.52 em a character is the widest of the labels measured in Chromium
    (13 px sans-serif: "frictional modulus k_φ [kN/m^(n+2)]" takes 16.9 em).
    """
    return f"{0.52 * max(len(d) for d in descriptions) + 1.0:.1f}em"


class ModelExplorer(_Explorer):
    """Sliders on a case, and the plots of the track models kept up to date.

    Parameters
    ----------
    case : Case
        the starting case; the sliders are centred on its values [-]
    models : sequence of str, optional
        models to sweep and plot [-]
    slip : array_like, optional
        slips of the sweep, in [0, 1]; default 61 points over the case's
        ``[run] slip`` range [-]
    pressure_slip : float, optional
        slip of the panels below the curves at the start, in [0, 1] [-]
    continuous_update : bool or None, optional
        recompute while a slider is dragged (True) or on release only
        (False); None (default) measures one update at the start and
        recomputes while dragging if it takes less than
        :data:`CONTINUOUS_UPDATE_BUDGET_S` [-]
    extra : sequence of str, optional
        optional controls from :data:`EXTRA_CONTROLS`: ``"tilt"`` (a slider
        and an "auto (weight transfer)" checkbox, ``[track] tilt``),
        ``"exit_ratio"``, ``"okello_C"`` (sliders), ``"sinkage"``,
        ``"exit_rule"`` (toggle buttons) [-]
    panels : sequence of str, optional
        panels below the performance curves, from :data:`PANELS`:
        ``"pressure"`` and ``"shear"`` (the stress along the track, every
        model), ``"shape"`` (the deformed track over the soil, at true
        scale and vertically exaggerated) [-]
    shape_model : {"flexible", "rigid"}, optional
        the model of the ``"shape"`` panel; default the flexible track if it
        is among ``models``, else the rigid one [-]
    export_name : str, optional
        the workbook's name (in the working folder) that Export starts
        from; an existing file is never overwritten: ``_2``, ``_3``, ...
        are added.  Running the same cell again replaces the explorer of
        that cell and name [-]

    Attributes
    ----------
    controls : dict of str to ValueSlider
        the parameter sliders with their number boxes, keyed by
        :data:`SLIDERS` names (``"c_a"``, ``"delta"``, ``"K"``, ``"k_c"``,
        ``"k_phi"``, ``"n"``, ``"weight"``, ``"drawbar_height"``,
        ``"pretension"``; ``"c"``, ``"phi"`` in place of ``"c_a"``,
        ``"delta"`` for a case with ``[track] shear = "soil"``, and
        ``"speed"`` with ``internal_resistance_rule = "wong"``: :func:`case_sliders`)
        and the extra slider names, in display units
    sliders : dict of str to ipywidgets.FloatSlider
        the same controls' sliders
    tilt_auto : ipywidgets.Checkbox or None
        ticked: the tilt follows from the weight transfer and the tilt
        slider is disabled (with ``extra=("tilt",)``)
    choices : dict of str to ipywidgets.ToggleButtons
        the extra toggle buttons, keyed by :data:`CHOICES` names
    slip_control, slip_slider : ValueSlider, ipywidgets.FloatSlider
        slip of the panels below the curves [%]
    case : Case
        the case the plots show (the last valid setting); a case with moved
        controls says so in its ``origin`` (see :meth:`changes`)
    results : pandas.DataFrame
        :func:`trackcalc.sweep` of :attr:`case`
    figure, panel_figure : matplotlib.figure.Figure
        the performance curves, and the panels below them (None without
        panels), updated in place; neither is a pyplot figure
    lines : dict
        ``{(model, quantity): Line2D}`` of the performance panels
    pressure_lines, shear_lines : dict
        ``{model: Line2D}`` of the pressure and shear-stress panels (empty
        without them); their axes are :attr:`pressure_ax`, :attr:`shear_ax`
    shape_artists : TrackShapeArtists or None
        the artists of the shape panel (:func:`trackcalc.ui.plotting.draw_track_shape`)
    views : dict
        ``{"performance": widget, "panels": widget}``: the ipympl canvases,
        or PNG images without ipympl
    update_cost_s : float
        time one update took without drawing, measured at the start [s]
    last_update_s : float
        time the last update took, drawing included [s]
    last_redraw : dict
        how each figure was redrawn last: ``"blit"`` or ``"full"``
    update_count : int
        updates finished so far; :attr:`progress` shows it to a browser [-]
    status : ipywidgets.HTML
        the outcome of the last update, or the error that prevented it
    export_status : ipywidgets.HTML
        the last export: the file written and a download link, or why not
    progress : ipywidgets.HTML
        hidden; ``<span data-state="busy|done" data-count=N data-ms=T>``,
        for a browser test to wait on (CSS class ``trackcalc-progress``)
    widget : ipywidgets.VBox
        controls, status, figures and slip slider, ready to ``display``

    Raises
    ------
    TrackcalcError
        if the starting case cannot be swept.
    InputError
        if an extra control, a panel or the shape model is unknown.

    Notes
    -----
    Each change builds a new case with :meth:`Case.replace` from the
    starting case: a control that has not been moved keeps the case's exact
    value (the browser's rounding of a slider to its step is not a move,
    :class:`ValueSlider`), a moved one gives the decimal it shows.  The case
    is swept, the panels recomputed and the plotted artists moved
    (``set_data``, a wheel's ``center``); the figures are never rebuilt,
    their limits stay while they still suit the data, and a figure whose
    axes did not change is redrawn by blitting the moving artists
    (:class:`trackcalc.ui.plotting.FastRedraw`).  Changes from the browser are
    gathered: a burst of steps gives one update with the last values.

    A :class:`~trackcalc.TrackcalcError` from the case check or the solve
    (:class:`~trackcalc.SolverError`) is shown in :attr:`status` and
    leaves the plots, :attr:`case` and :attr:`results` as they were; any
    other exception in a widget callback is shown there too rather than
    lost in the kernel log.  Warnings raised during an update are shown in
    :attr:`status`.

    Examples
    --------
    >>> import trackcalc
    >>> ex = ModelExplorer(trackcalc.default_case())
    >>> ex.sliders["k_c"].value = 5.3  # the browser's rounding of 5.27: no change
    >>> ex.case is ex.base_case
    True
    >>> ex.sliders["c_a"].value = 3.5
    >>> ex.case.soil.c_a, ex.changes()
    (3500.0, ['soil.c_a from 2.69 to 3.50 kPa'])
    >>> ex.close()
    """

    _kind = "model"

    def __init__(self, case, models=("uniform", "trapezoidal"), slip=None, pressure_slip=0.2,
                 continuous_update=None, extra=(), panels=("pressure",), shape_model=None,
                 export_name="trackcalc_case"):
        self.base_case = case
        self.models = [models] if isinstance(models, str) else list(models)
        self.extra = tuple(extra)
        self.panels = tuple(panels)
        _check_names("extra control", self.extra, EXTRA_CONTROLS)
        _check_names("panel", self.panels, PANELS)
        if shape_model is None:
            shape_model = "flexible" if "flexible" in self.models else "rigid"
        if shape_model not in ("flexible", "rigid"):
            raise InputError(f"shape_model = {shape_model!r} is not one of flexible, rigid")
        self.shape_model = shape_model
        if slip is None:
            run = case.run
            n = DEFAULT_SLIP_POINTS if run.slip_stop > run.slip_start else 1
            slip = np.linspace(run.slip_start, run.slip_stop, n)
        self.slip = np.atleast_1d(np.asarray(slip, dtype=float))
        self.case = case
        self.results = sweep(case, self.models, self.slip)

        self._base_specs = case_sliders(case)
        self._specs = self._base_specs + [s for s in EXTRA_SLIDERS if s.name in self.extra]
        self._choice_specs = [c for c in CHOICES if c.name in self.extra]
        widths = {id(s): _label_width([t.description for t in group])
                  for group in self._columns() for s in group}
        self.controls = {}
        for spec in self._specs:
            v = spec.display_value(case)
            self.controls[spec.name] = ValueSlider(
                spec.name, spec.description, v, spec.lo(v), spec.hi(v), spec.step, spec.fmt,
                tooltip=_tooltip(spec.table, spec.key, spec.description),
                label_width=widths[id(spec)], on_change=self._on_control)
        self.sliders = {name: c.slider for name, c in self.controls.items()}
        self.tilt_auto = None
        if "tilt" in self.controls:
            self.tilt_auto = widgets.Checkbox(
                value=case.track.tilt is None, description=_AUTO_TILT, indent=False,
                tooltip="Ticked: the tilt follows from the weight transfer (the force and "
                        "moment balance, or the wheel sinkages in the chapter's mode)",
                layout=widgets.Layout(width="auto"))
            self.tilt_auto.add_class("trackcalc-tilt-auto")
            self.controls["tilt"].disabled = self.tilt_auto.value
        self.choices = {}
        for c in self._choice_specs:
            self.choices[c.name] = widgets.ToggleButtons(
                options=c.options, value=c.value(case), description=c.label,
                tooltip=_tooltip(c.table, c.key, c.label),
                style={"button_width": "8.5em", "description_width": "initial"})
            self.choices[c.name].add_class(f"trackcalc-choice-{c.name}")
        s_lo, s_hi = 100.0 * float(self.slip.min()), 100.0 * float(self.slip.max())
        panel_words = {("pressure",): "the pressure plot", ("shear",): "the shear plot",
                       ("shape",): "the track drawing"}
        slip_label = f"slip of {panel_words.get(self.panels, 'the plots below')} [%]"
        self.slip_control = ValueSlider(
            "slip", slip_label, float(np.clip(100.0 * pressure_slip, s_lo, s_hi)), s_lo, s_hi,
            0.5, ".1f", label_width=_label_width([slip_label]),
            on_change=lambda _c, from_browser: self._request("panels", from_browser))
        self.slip_slider = self.slip_control.slider
        self.status = widgets.HTML()
        self.status.add_class("trackcalc-status")
        self.reset_button = _button("Reset to the case", "trackcalc-reset",
                                    "Set every control back to the starting case")
        self.export_path = widgets.Text(
            value=f"{export_name}.xlsx", description="workbook",
            tooltip="File name (or path) of the workbook; an existing file is never replaced",
            style={"description_width": "5em"}, layout=widgets.Layout(width="28em"))
        self.export_path.add_class("trackcalc-export-name")
        self.export_button = _button(
            "Export to Excel", "trackcalc-export",
            "Write the case and results shown as a calculation workbook", icon="file-excel-o")
        self._start_machinery(export_name)

        self._build_figures()
        self.update_cost_s = self._measure()
        if continuous_update is None:
            continuous_update = self.update_cost_s < CONTINUOUS_UPDATE_BUDGET_S
        self.continuous_update = bool(continuous_update)
        for slider in [*self.sliders.values(), self.slip_slider]:
            slider.continuous_update = self.continuous_update

        for control in self.choices.values():
            control.observe(self._on_choice, names="value")
        if self.tilt_auto is not None:
            self.tilt_auto.observe(self._on_tilt_auto, names="value")
        self.reset_button.on_click(lambda _button: self._guarded(self.reset))
        self.export_button.on_click(lambda _button: self._guarded(self.export))
        self._panels_failed = False
        self._set_ok()
        self.widget = self._layout()

    # -- properties ------------------------------------------------------

    @property
    def pressure_slip(self) -> float:
        """Slip of the panels below the curves, from :attr:`slip_control` [-]."""
        return self.slip_control.value / 100.0

    @property
    def figures(self) -> list:
        """The explorer's figures: the performance curves, then the panels."""
        return [f.figure for f in self._figures()]

    @property
    def views(self) -> dict:
        """``{name: widget}`` of the figures (ipympl canvases or PNG images)."""
        return {name: f.view for name, f in self.live_figures.items()}

    # -- updates ---------------------------------------------------------

    def changes(self) -> list:
        """What was changed from the starting case, as ``"soil.c_a from 2.69 to 3.50 kPa"``.

        The key is the case file's (``table.key``), the values those the
        controls show, in their display units; for the case's ``origin``
        and the exported workbook (its Inputs' source column and About).
        """
        return [f"{key} from {a} to {b}{unit}" for key, _label, a, b, unit in self._moves()]

    def _moves(self) -> list:
        """``(key, label, from, to, unit)`` of every control moved from the starting case."""
        out = []
        for spec in self._specs:
            if spec.name == "tilt":
                continue
            c = self.controls[spec.name]
            if c.moved:
                unit = "" if spec.unit == "-" else f" {spec.unit}"
                out.append((f"{spec.table}.{spec.key}", spec.label, c.text(c.start), c.text(),
                            unit))
        if self.tilt_auto is not None:
            base = self.base_case.track.tilt
            base = "auto" if base is None else base
            now = self._tilt_setting()
            if now != base:
                def shown(t):
                    return "auto" if t == "auto" else f"{self.controls['tilt'].text(t)} deg"
                out.append(("track.tilt", parameter("track", "tilt").label, shown(base),
                            shown(now), ""))
        for c in self._choice_specs:
            value = self.choices[c.name].value
            if value != c.value(self.base_case):
                out.append((f"{c.table}.{c.key}", c.label, c.value(self.base_case), value, ""))
        return out

    def _tilt_setting(self):
        if self.tilt_auto.value:
            return "auto"
        return self.controls["tilt"].value  # deg, the case's exact value until moved

    def case_from_sliders(self):
        """The case the controls describe (raises TrackcalcError if invalid).

        Returns
        -------
        Case
            :attr:`base_case` with every moved control's value, in SI (the
            decimal shown, :func:`to_si`), its ``origin`` saying what was
            changed; :attr:`base_case` itself if nothing was [-]
        """
        changes = {}
        for spec in self._specs:
            if spec.name == "tilt":
                continue
            c = self.controls[spec.name]
            if c.moved:
                changes[f"{spec.table}__{spec.key}"] = to_si(c.value, spec.to_si)
        if self.tilt_auto is not None:
            base = self.base_case.track.tilt
            tilt = self._tilt_setting()
            if tilt != ("auto" if base is None else base):
                changes["track__tilt"] = tilt
        for c in self._choice_specs:
            value = self.choices[c.name].value
            if value != c.value(self.base_case):
                changes[f"{c.table}__{c.key}"] = value
        if not changes:
            return self.base_case
        case = self.base_case.replace(**changes)
        origin = self.base_case.origin
        joiner = "; " if EXPLORER_MARK in origin else EXPLORER_MARK
        return dataclasses.replace(case, origin=origin + joiner + "; ".join(self.changes()))

    def update(self) -> bool:
        """Recompute from the controls and move the artists; return whether it worked.

        Returns
        -------
        bool
            False if the controls give an invalid case or the solve fails;
            :attr:`status` then says why and nothing else changed [-]
        """
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                case = self.case_from_sliders()
                results = sweep(case, self.models, self.slip)
                panels = self._panel_data(case, results)
        except TrackcalcError as exc:
            self._set_error(exc)
            return False
        t1 = time.perf_counter()
        self.case, self.results = case, results
        self._panels_failed = False
        for (model, quantity), line in self.lines.items():
            line.set_ydata(performance_data(results, model, quantity)[1])
        for ax in self.axes.flat:
            follow_lines(ax, ax.get_lines())
        self._set_panels(panels)
        self._redraw(("performance", "panels"))
        t2 = time.perf_counter()
        self.last_update_s = t2 - t0
        self.last_timings = {"compute": t1 - t0, "draw": t2 - t1}
        self._set_ok(caught)
        return True

    def update_panels(self) -> bool:
        """Redraw the panels below the curves for :attr:`case` at :attr:`pressure_slip`.

        Returns
        -------
        bool
            False if the solve fails; :attr:`status` then says why [-]
        """
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                panels = self._panel_data(self.case, self.results)
        except TrackcalcError as exc:
            self._set_error(exc)
            self._panels_failed = True
            return False
        self._set_panels(panels)
        self._redraw(("panels",))
        self.last_update_s = time.perf_counter() - t0
        if caught or self._panels_failed:  # else the status still tells the last update
            self._set_ok(caught)
        self._panels_failed = False
        return True

    #: The former name of :meth:`update_panels`.
    update_pressure = update_panels

    def _update_panels_only(self):
        return self.update_panels()

    def reset(self) -> None:
        """Set every control back to the starting case and update once."""
        for control in self.controls.values():
            control.reset()
        self._holding = True
        try:
            if self.tilt_auto is not None:
                self.tilt_auto.value = self.base_case.track.tilt is None
            for c in self._choice_specs:
                self.choices[c.name].value = c.value(self.base_case)
        finally:
            self._holding = False
        self.update()

    def export(self, path=None):
        """Write the case and results shown as a calculation workbook, never over a file.

        Parameters
        ----------
        path : str or Path, optional
            the ``.xlsx`` file; default the text of :attr:`export_path`
            (a name or a path), in the working folder.  If the file exists,
            ``_2``, ``_3``, ... are added to the name [-]

        Returns
        -------
        pathlib.Path or None
            the workbook written (:func:`trackcalc.iotools.workbook.write_workbook`,
            the node-by-node sheets at the panels' slip), or None if it
            could not be: :attr:`export_status` says why
        """
        try:
            target = self._export_target(path, ".xlsx")
            out = write_workbook(self.case, target, models=self.models, slip=self.slip,
                                 node_slip=self.pressure_slip, results=self.results)
        except (TrackcalcError, OSError) as exc:
            self._export_failed(exc)
            return None
        self._exported(out, _MIME_XLSX, "the workbook")
        return out

    # -- internals -------------------------------------------------------

    def _build_figures(self) -> None:
        """The performance curves on one figure, the panels on another, at fixed margins."""
        perf = _LiveFigure(_PERF_SIZE, "performance")
        w, h = _PERF_SIZE
        # fixed margins, not a layout engine: the layout would be recomputed
        # on every full redraw and jump with the tick labels
        gs = perf.figure.add_gridspec(2, 2, left=0.08, right=0.985, bottom=0.5 / h,
                                      top=1.0 - 0.12 / h, wspace=0.28, hspace=0.1)
        top_left = perf.figure.add_subplot(gs[0, 0])
        perf_axes = [top_left] + [perf.figure.add_subplot(gs[r, c], sharex=top_left)
                                  for r, c in ((0, 1), (1, 0), (1, 1))]
        _, self.axes, self.lines = plot_performance(self.results, axes=perf_axes)
        for ax in self.axes.flat:  # the long labels fit the panels' height
            ax.yaxis.label.set_fontsize(9)
            ax.xaxis.label.set_fontsize(9)
        legend = self.axes.flat[0].get_legend()
        if legend is not None:
            legend.set_loc("lower right")  # the tractive effort rises from the left
        self.figure = perf.figure
        self.live_figures = {"performance": perf}
        moving = {"performance": list(self.lines.values()), "panels": []}

        self.pressure_ax = self.shear_ax = None
        self.pressure_lines, self.shear_lines = {}, {}
        self.shape_artists = None
        self.panel_figure = None
        if self.panels:
            moving["panels"] = self._build_panel_figure()
        for name, fig in self.live_figures.items():
            fig.start(moving[name])

    def _build_panel_figure(self) -> list:
        """The panels' figure: the track drawing on the left, the stresses on the right.

        One kind of panel alone takes the whole width.  Heights are chosen so
        that the true-scale view shows both wheels of the flexible track.
        """
        slip = self.pressure_slip
        stress = [p for p in self.panels if p != "shape"]
        shape = "shape" in self.panels
        top, bottom, gap = 0.3, 0.5, 0.5
        if shape and stress:
            bottom += 0.35  # the drawing's legend
        if shape:
            side = bool(stress)
            width = (0.56 if side else 0.9) * _PANEL_WIDTH  # of the drawing's axes [in]
            # equal aspect: the flexible track's wheels are 0.34 of the width high
            h_true = (0.36 if self.shape_model == "flexible" else 0.2) * width
            h_ex = 1.35
            body = h_true + 0.3 + h_ex
        else:
            body = _STRESS_HEIGHT * len(stress) + gap * (len(stress) - 1)
        total = top + bottom + body
        panel = _LiveFigure((_PANEL_WIDTH, total), "panels")
        fig = panel.figure
        box = dict(left=0.115, right=0.985, bottom=bottom / total, top=1.0 - top / total)
        if shape and stress:
            outer = fig.add_gridspec(1, 2, width_ratios=(1.45, 1.0), wspace=0.22, **box)
            shape_spec, stress_spec = outer[0], outer[1]
        else:
            outer = fig.add_gridspec(1, 1, **box)
            shape_spec = stress_spec = outer[0]
        moving = []
        if shape:
            sub = shape_spec.subgridspec(2, 1, height_ratios=(h_true, h_ex),
                                         hspace=0.3 / (0.5 * (h_true + h_ex)))
            ax_true = fig.add_subplot(sub[0])
            ax_ex = fig.add_subplot(sub[1], sharex=ax_true)
            data = track_shape_data(self.case, slip, model=self.shape_model)
            self.shape_artists = draw_track_shape(data, (ax_true, ax_ex))
            ax_true.title.set_fontsize(_PANEL_TITLE_SIZE)
            if side:  # no room in the views: one row of legend under the figure
                ax_true.get_legend().remove()
                fig.legend(*ax_true.get_legend_handles_labels(), loc="lower left",
                           bbox_to_anchor=(0.01, 0.0), ncols=5, fontsize=7, frameon=False)
            moving += list(self.shape_artists.values())
        if stress:
            sub = stress_spec.subgridspec(len(stress), 1, hspace=gap / _STRESS_HEIGHT)
            for k, name in enumerate(stress):
                ax = fig.add_subplot(sub[k])
                _, _, lines = plot_contact_distribution(self.case, self.models, slip,
                                                        _PANEL_QUANTITY[name], ax=ax)
                legend = ax.get_legend()
                if legend is not None:  # where the lines seldom go (they are drawn over it):
                    # between the flexible track's wheels, else where the pressure is low
                    legend.set_loc("upper center" if "flexible" in self.models else "upper left")
                ax.title.set_fontsize(_PANEL_TITLE_SIZE)
                if shape:  # a narrow column: the long label on two lines
                    ax.set_xlabel(textwrap.fill(ax.get_xlabel(), 40))
                moving += list(lines.values())  # the title changes with the slip only
                if name == "pressure":
                    self.pressure_ax, self.pressure_lines = ax, lines
                else:
                    self.shear_ax, self.shear_lines = ax, lines
        for ax in fig.axes:
            ax.yaxis.label.set_fontsize(9)
            ax.xaxis.label.set_fontsize(9)
        self.panel_figure = fig
        self.live_figures["panels"] = panel
        return moving

    def _measure(self) -> float:
        """Time one update's computation (sweep and panels) of the starting case [s].

        The faster of two runs, so that a busy moment of the machine does not
        decide the sliders' behaviour.
        """
        best = float("inf")
        for _ in range(2):
            t0 = time.perf_counter()
            results = sweep(self.case, self.models, self.slip)
            self._panel_data(self.case, results)
            best = min(best, time.perf_counter() - t0)
        return best

    def _panel_data(self, case, results=None) -> dict:
        """Everything the panels show at :attr:`pressure_slip`; changes nothing.

        ``results``, the sweep of ``case``, gives the shape's state when the
        slip is one of the sweep's (the same solve; a one-slip sweep would
        cost as much as the whole sweep of a wheeled model).
        """
        slip = self.pressure_slip
        out = {}
        lines_needed = any(p in _PANEL_QUANTITY for p in self.panels)
        names = list(self.models) if lines_needed else []
        if "shape" in self.panels and self.shape_model not in names:
            names.append(self.shape_model)
        profiles = {m: contact_profile(case, m, slip) for m in names}
        if lines_needed:
            out["lines"] = {m: contact_line_data(case, m, slip, profile=profiles[m])
                            for m in self.models}
        if "shape" in self.panels:
            state = None
            if results is not None:
                rows = results[(results["model"] == self.shape_model)
                               & np.isclose(results["slip"], slip, rtol=0.0, atol=1e-12)]
                state = rows.iloc[0] if len(rows) else None
            if state is None:
                state = sweep(case, self.shape_model, [slip]).iloc[0]
            out["shape"] = track_shape_data(case, slip, model=self.shape_model,
                                            profile=profiles[self.shape_model], state=state)
        return out

    def _set_panels(self, panels) -> None:
        slip = self.pressure_slip
        for panel, ax, lines in (("pressure", self.pressure_ax, self.pressure_lines),
                                 ("shear", self.shear_ax, self.shear_lines)):
            if ax is None:
                continue
            quantity = _PANEL_QUANTITY[panel]
            for model, d in panels["lines"].items():
                lines[model].set_data(d["x"], d[quantity])
            set_pressure_limits(ax, lines.values(), hold=True)
            ax.title.set_text(contact_title(quantity, slip))
        if self.shape_artists is not None:
            update_track_shape(self.shape_artists, panels["shape"], hold=True)
            self.shape_artists.axes["true"].title.set_fontsize(_PANEL_TITLE_SIZE)

    def _redraw(self, which) -> None:
        for name in which:
            fig = self.live_figures.get(name)
            if fig is not None:
                self.last_redraw[name] = fig.redraw()

    def _on_control(self, control, from_browser) -> None:
        if control.note:
            self.status.value = (f"<span style='color:#a60'>⚠ {html.escape(control.note)}"
                                 "</span><br>" + self.status.value)
        self._request("update", from_browser)

    def _on_choice(self, change) -> None:
        if not getattr(self, "_holding", False):
            self._request("update", _from_browser(change))

    def _on_tilt_auto(self, change) -> None:
        self.controls["tilt"].disabled = bool(change["new"])
        if not getattr(self, "_holding", False):
            self._request("update", _from_browser(change))

    def _set_ok(self, caught=()) -> None:
        df = self.results
        moved = self._moves()
        what = ("Starting case" if not moved else "Changed from the starting case: " + "; ".join(
            f"{label} {a} → {b}{unit}" for _key, label, a, b, unit in moved))
        parts = []
        for model in self.models:
            rows = df[df["model"] == model]
            k = int(np.argmax(rows["drawbar_pull_N"].to_numpy()))
            parts.append(f"{model} {rows['drawbar_pull_N'].iloc[k] / 1e3:.2f} kN at "
                         f"{100 * rows['slip'].iloc[k]:.1f} % slip")
        text = f"✓ {html.escape(what)}. Largest drawbar pull: {'; '.join(parts)}."
        limited = df[df["drive_limited"]]
        if not limited.empty:
            text += (f" The friction drive limits the tractive effort above "
                     f"{100 * limited['slip'].min():.1f} % slip (raise the pretension).")
        if "vertical_residual_N" in df:
            residual = df["vertical_residual_N"].abs().max()
            if residual > 1e-6 * self.case.vehicle.weight:
                text += (f" The chapter's sinkages leave a vertical force out of balance by up "
                         f"to {residual / 1e3:.1f} kN ({residual / self.case.vehicle.weight:.1f}"
                         f" times the weight).")
        notes = [c.note for c in self.controls.values() if c.note]
        if self.slip_control.note:
            notes.append(self.slip_control.note)
        for w in [*notes, *dict.fromkeys(str(w.message) for w in caught)]:
            text += f"<br><span style='color:#a60'>⚠ {html.escape(w)}</span>"
        self.status.value = text

    def _set_error(self, exc, unexpected=False) -> None:
        what = f"unexpected {type(exc).__name__}: {exc}" if unexpected else str(exc)
        self.status.value = (
            f"<span style='color:#b00'><b>Not updated</b>: {html.escape(what)}</span>"
            "<br>The plots still show the last valid case.")

    def _columns(self):
        """The sliders of the two columns of controls: soil (and track), the rest."""
        wheeled = [s for s in self._specs if s in EXTRA_SLIDERS]
        left = [s for s in self._base_specs
                if s.table == "soil" or (wheeled and s.table == "track")]
        right = [s for s in self._specs if s not in left]
        return left, right

    def _layout(self):
        columns = []
        for k, specs in enumerate(self._columns()):
            items = []
            for title, table in _GROUPS:
                group = [s for s in specs if s.table == table and s not in EXTRA_SLIDERS]
                if group:
                    items.append(widgets.HTML(f"<b>{title}</b>"))
                    items += [self.controls[s.name].widget for s in group]
            extra = [s for s in specs if s in EXTRA_SLIDERS]
            if k == 1 and (extra or self._choice_specs):
                items.append(widgets.HTML("<b>Rigid and flexible track</b>"))
                for spec in extra:
                    row = self.controls[spec.name].widget
                    items.append(widgets.HBox([row, self.tilt_auto]) if spec.name == "tilt"
                                 else row)
                items += [self.choices[c.name] for c in self._choice_specs]
            columns.append(widgets.VBox(items))
        columns[0].layout.margin = "0 2em 0 0"
        controls = widgets.HBox(columns, layout=widgets.Layout(flex_flow="row wrap"))
        buttons = widgets.HBox([self.reset_button, self.export_path, self.export_button],
                               layout=widgets.Layout(flex_flow="row wrap", margin="0.3em 0"))
        plots = [self.views["performance"]]
        if "panels" in self.views:  # beside the curves if the page is wide enough, else below
            plots.append(widgets.VBox([self.slip_control.widget, self.views["panels"]]))
        figures = widgets.HBox(plots, layout=widgets.Layout(flex_flow="row wrap",
                                                            align_items="flex-start"))
        return widgets.VBox([controls, buttons, self.status, self.export_status, self.note,
                             figures, self.progress])


def _check_names(what: str, names, valid) -> None:
    for name in names:
        if name not in valid:
            raise InputError(f"unknown {what} {name!r}; valid: {', '.join(valid)}")


def _tooltip(table: str, key: str, fallback: str) -> str:
    try:
        return f"[{table}] {key}: {parameter(table, key).description}"
    except KeyError:  # pragma: no cover
        return fallback
