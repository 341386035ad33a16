"""The live figures of the explorers and the redraw that keeps them fast.

A figure of an explorer (:class:`LiveFigure`) is an ipympl canvas in a kernel with
ipympl installed, else a PNG image (:func:`live_canvas_available`,
:func:`use_interactive_backend` for pyplot's own figures); never a pyplot figure, so no
other cell shows it.  :class:`FastRedraw` blits the moving artists while the rest of
the figure stays, and :func:`held_range` and :func:`follow_lines` keep an axis' limits
while they still suit the data, so that a small change redraws no axis.  The plots
(:mod:`trackcalc.ui.plotting`) use these helpers too; ipywidgets is loaded only when a
live figure is made.
"""

from __future__ import annotations

import base64
import io

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["held_range", "follow_lines", "FastRedraw", "live_canvas_available",
           "use_interactive_backend", "in_kernel", "LiveFigure", "NO_IPYMPL_NOTE"]


#: The one line said when ipympl is missing.
NO_IPYMPL_NOTE = ("The plots are images redrawn on each change; for live figures install "
                  "ipympl (python -m pip install ipympl) and restart the kernel.")


def held_range(shown, wanted, data, fill=0.7) -> tuple:
    """The range to show on an axis: the present one while it still suits the data.

    Parameters
    ----------
    shown : (float, float)
        the range shown now [data unit]
    wanted : (float, float)
        the range the data alone would get (with its margins) [data unit]
    data : (float, float)
        the smallest and largest value to show [data unit]
    fill : float, optional
        keep ``shown`` only while ``wanted`` spans at least this fraction of
        it, so that shrunken data are not left in a corner [-]

    Returns
    -------
    tuple of float
        ``shown`` if it holds ``data`` (to round-off) and ``wanted`` fills
        ``fill`` of it, else ``wanted``

    Examples
    --------
    >>> held_range((0.0, 10.0), (0.0, 9.5), (0.0, 9.0))  # a small change: keep
    (0.0, 10.0)
    >>> held_range((0.0, 10.0), (0.0, 12.0), (0.0, 11.0))  # out of the range: follow
    (0.0, 12.0)
    >>> held_range((0.0, 10.0), (0.0, 3.0), (0.0, 2.8))  # much smaller: follow
    (0.0, 3.0)
    """
    s0, s1 = (float(v) for v in shown)
    w0, w1 = (float(v) for v in wanted)
    d0, d1 = (float(v) for v in data)
    tol = 1e-9 * (s1 - s0)  # round-off of data on an edge (a contact starting at -2e-19 m)
    if s0 - tol <= d0 and d1 <= s1 + tol and (w1 - w0) >= fill * (s1 - s0):
        return (s0, s1)
    return (w0, w1)


def follow_lines(ax, lines, fill=0.7) -> bool:
    """Fit the y range of an axes to its lines, keeping it while it still suits them.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : iterable of Line2D
        the lines to show [-]
    fill : float, optional
        as :func:`held_range` [-]

    Returns
    -------
    bool
        whether the limits changed [-]

    Notes
    -----
    The wanted range is the data's with the axes' y margin (as autoscaling
    would give); it replaces the present range only when the data leave it
    or fill less than ``fill`` of it, so that small changes leave the ticks
    where they are and a redraw can blit the lines alone.
    """
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in lines]
    ys = [y[np.isfinite(y)] for y in ys]
    ys = [y for y in ys if y.size]
    if not ys:
        return False
    d0 = min(float(y.min()) for y in ys)
    d1 = max(float(y.max()) for y in ys)
    pad = ax.margins()[1] * (d1 - d0)
    if pad <= 1e-12 * max(abs(d0), abs(d1), 1e-300):  # a flat line: a range around it
        pad = 0.05 * abs(d0) if d0 != 0.0 else 1.0
    w0, w1 = d0 - pad, d1 + pad
    new = held_range(ax.get_ylim(), (w0, w1), (d0, d1), fill)
    if new == tuple(ax.get_ylim()):
        return False
    ax.set_ylim(*new)
    return True


class FastRedraw:
    """Redraw a figure whose moving artists changed, rendering as little as it can.

    The moving artists are marked animated.  Every full draw of the canvas
    (the first, a resize, a browser's request) renders everything else
    once — axes, ticks, labels, legends: the background —, keeps a copy of
    it and draws the moving artists on top.  After a change, :meth:`redraw`
    restores that copy and draws only the moving artists (blitting) while
    the background is still right: the same size, limits, labels and
    titles on every axes; otherwise it draws the whole figure once.  A
    ``savefig`` draws everything as usual.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        the figure, on an Agg-based canvas (Agg, ipympl) [-]
    artists : iterable of matplotlib.artist.Artist
        the artists that move [-]

    Attributes
    ----------
    counts : dict
        how many redraws were ``"blit"`` and how many ``"full"`` [-]

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from matplotlib.backends.backend_agg import FigureCanvasAgg
    >>> fig = Figure()
    >>> canvas = FigureCanvasAgg(fig)
    >>> ax = fig.add_subplot()
    >>> (line,) = ax.plot([0, 1], [0, 1])
    >>> fast = FastRedraw(fig, [line])
    >>> fast.redraw(), fast.redraw()
    ('full', 'blit')
    >>> line.set_ydata([0, 0.9]); fast.redraw()
    'blit'
    >>> _ = ax.set_ylim(0, 2); fast.redraw()
    'full'
    """

    def __init__(self, figure, artists=()):
        self.figure = figure
        self.artists = []
        self.counts = {"blit": 0, "full": 0}
        self._background = None
        self._key = None
        self.add(*artists)
        self._cid = figure.canvas.mpl_connect("draw_event", self._on_draw)

    def add(self, *artists) -> None:
        """Mark more artists as moving."""
        for artist in artists:
            artist.set_animated(True)
            self.artists.append(artist)

    def background_key(self) -> tuple:
        """What the background shows: figure size, and per axes its box, limits and labels."""
        fig = self.figure
        key = [tuple(fig.get_size_inches()), float(fig.dpi)]
        for ax in fig.axes:
            titles = tuple(ax.get_title(loc) for loc in ("left", "right"))
            if not ax.title.get_animated():
                titles += (ax.get_title(),)
            key.append((tuple(ax.get_position().bounds), tuple(ax.get_xlim()),
                        tuple(ax.get_ylim()), ax.get_xlabel(), ax.get_ylabel(), titles,
                        ax.get_visible()))
        return tuple(key)

    def redraw(self) -> str:
        """Show the moved artists: ``"blit"`` if only they were drawn, else ``"full"``."""
        canvas = self.figure.canvas
        if self._background is None or self.background_key() != self._key:
            canvas.draw()  # calls _on_draw, which draws the moving artists
            return "full"
        canvas.restore_region(self._background)
        self._draw_artists()
        canvas.blit(self.figure.bbox)
        self.counts["blit"] += 1
        return "blit"

    def forget(self) -> None:
        """Drop the kept background: the next redraw draws everything."""
        self._background = None

    def _draw_artists(self) -> None:
        for artist in sorted(self.artists, key=lambda a: a.get_zorder()):
            if artist.get_visible() and artist.figure is not None:
                self.figure.draw_artist(artist)

    def _on_draw(self, event) -> None:
        canvas = self.figure.canvas
        if canvas.is_saving() or (event is not None and event.canvas is not canvas):
            return  # savefig draws the animated artists itself
        self._background = canvas.copy_from_bbox(self.figure.bbox)
        self._draw_artists()
        self._key = self.background_key()
        self.counts["full"] += 1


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


def in_kernel() -> bool:
    """Whether this runs in a Jupyter kernel (a notebook, Voilà), not plain Python."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - ipywidgets depends on IPython
        return False
    return getattr(get_ipython(), "kernel", None) is not None


def _use_live_canvas() -> bool:
    """ipympl canvases in a kernel with ipympl; PNG images elsewhere (plain Python, tests)."""
    return in_kernel() and live_canvas_available()


class LiveFigure:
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
            import ipywidgets  # here: the plots use this module without widgets

            FigureCanvasAgg(self.figure)
            self._image = ipywidgets.Image(format="png")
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
        """Close the figure and its canvas or image."""
        if self.live:
            self.view.close()
        else:
            self._image.close()
