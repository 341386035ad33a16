"""Benchmark: the cost of one slider step of the explorers, inside the kernel.

Run from the repository root::

    PYTHONPATH=. /tmp/venv/bin/python bench/bench_explorer.py [--steps 12] [--notebook 04]

Each notebook's explorer is built as the notebook builds it, on ipympl's
canvas (the widget a browser shows), without a browser: ipywidgets run
without a kernel and fire the slider's handler at once, and the canvases
are put in the state a connected browser leaves them in.  One step moves
the ``k_c`` slider by one step (alternately one and two steps above its
start) and is timed from ``slider.value = ...`` to the new frame's PNG
being ready to send: the new case, the sweep, the panels' data, moving the
artists and drawing — for the explorer before this branch, which only
asked for a frame (``draw_idle``), the ``canvas.draw()`` the browser's
request then runs.  "of which drawing" is the Agg rendering and the PNG of
the changed pixels.

Works on both versions of ``trackcalc.ui.widgets`` (to compare before and
after, run it with ``PYTHONPATH`` on a checkout of each).  The browser adds
the round trips and decoding the PNG; a real-browser measurement of the
whole path is a separate script.  The median and the fastest of the steps
are printed, in ms.
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import sys
import time

import matplotlib

matplotlib.use("module://ipympl.backend_nbagg")

import matplotlib.pyplot as plt  # noqa: E402

import trackcalc  # noqa: E402
from trackcalc.ui.widgets import ModelExplorer  # noqa: E402

#: The explorers of the notebooks, as the notebooks build them.
NOTEBOOKS = {
    "02": dict(models=["uniform", "trapezoidal"]),
    "03": dict(models=["uniform", "trapezoidal", "rigid"], extra=("tilt", "sinkage"),
               panels=("shape", "pressure")),
    "04": dict(models=["uniform", "trapezoidal", "flexible"],
               extra=("exit_ratio", "tilt", "sinkage"), panels=("shape", "pressure")),
}


def canvases(explorer):
    """The ipympl canvases an explorer shows (one figure, or several)."""
    figures = getattr(explorer, "figures", None) or [explorer.figure]
    return [f.canvas for f in figures]


def connect(explorer) -> None:
    """Put the canvases in the state a connected browser leaves them in.

    Until the browser says it is there, ipympl also encodes every frame as a
    full PNG for the notebook file (``_data_url``); a browser turns that off.
    """
    for canvas in canvases(explorer):
        canvas.syncing_data_url = False


def draw(explorer) -> float:
    """Draw as ipympl does when the browser asks for a frame; return the time [s].

    The explorer before this branch asked for a frame with ``draw_idle``
    (the browser then requests it: ``canvas.draw()``, which renders the
    figure with Agg and sends the changed pixels as a PNG).  The explorer
    now draws itself in the update (blitting where it can), so there is
    nothing left to do here.
    """
    if hasattr(explorer, "last_redraw"):
        return 0.0
    t0 = time.perf_counter()
    for canvas in canvases(explorer):
        canvas.draw()
    return time.perf_counter() - t0


def figure_module():
    """The module of the explorers' live figures: trackcalc.ui.canvas, or (before it) the
    module of ModelExplorer."""
    try:
        return importlib.import_module("trackcalc.ui.canvas")
    except ImportError:
        return sys.modules[ModelExplorer.__module__]


def bench(name: str, steps: int, slider: str = "k_c") -> dict:
    module = figure_module()
    if hasattr(module, "_use_live_canvas"):  # ipympl canvases outside a kernel too
        module._use_live_canvas = lambda: True
    ex = ModelExplorer(trackcalc.default_case(), **NOTEBOOKS[name])
    drawing = []
    fig_class = getattr(module, "LiveFigure", getattr(module, "_LiveFigure", None))
    if fig_class is not None:  # time the drawing inside the update
        original = fig_class.redraw

        def timed(self):
            t0 = time.perf_counter()
            how = original(self)
            drawing.append(time.perf_counter() - t0)
            return how

        fig_class.redraw = timed
    try:
        connect(ex)
        draw(ex)  # the first frame (a full image) is not a step
        s = ex.sliders[slider]
        start = s.value
        steps_s, draws, kinds = [], [], []
        for k in range(steps):
            target = start + (s.step if k % 2 == 0 else 2 * s.step)
            drawing.clear()
            t0 = time.perf_counter()
            s.value = target
            t_update = time.perf_counter() - t0
            t_draw = draw(ex)
            steps_s.append(t_update + t_draw)
            draws.append(t_draw + sum(drawing))
            kinds.append("/".join(getattr(ex, "last_redraw", {}).values()) or "draw_idle")
        return {"step": steps_s, "draw": draws, "kinds": kinds}
    finally:
        if fig_class is not None:
            fig_class.redraw = original
        ex.close()
        plt.close("all")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=12)
    parser.add_argument("--notebook", choices=sorted(NOTEBOOKS), action="append")
    args = parser.parse_args(argv)
    print(f"{'notebook':<9} {'one step ms':>18} {'of which drawing':>18}  redraws")
    print(f"{'':<9} {'median (fastest)':>18} {'median (fastest)':>18}")
    for name in args.notebook or sorted(NOTEBOOKS):
        t = bench(name, args.steps)
        u, d = t["step"], t["draw"]
        kinds = ", ".join(f"{k} x{t['kinds'].count(k)}" for k in dict.fromkeys(t["kinds"]))
        print(f"{name:<9} {1e3 * statistics.median(u):8.1f} ({1e3 * min(u):6.1f}) "
              f"{1e3 * statistics.median(d):9.1f} ({1e3 * min(d):6.1f})  {kinds}")


if __name__ == "__main__":
    main()
