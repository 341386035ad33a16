"""Layer 7, the user interface: matplotlib plots and ipywidgets explorers.

:mod:`.plotting` (a package: figures of the chapter's quantities, one module
per kind of plot: ``style``, ``performance``, ``contact``, ``shape``, ``soil``,
``field``, ``uncertainty``, ``sensitivity``), :mod:`.canvas` (the live figures
and their fast redraw: blitting, held axis limits, the backend choice),
:mod:`.controls` (sliders, slider tables, buttons, labels), :mod:`.explorer`
(the explorer base: scheduling, export, static display, the registry of live
explorers), :mod:`.widgets` (the track-model explorer), :mod:`.soil_widgets`
(the soil-curve explorer), :mod:`.exports` (files written beside a notebook:
free names, download links, "Writing…", the notebooks' Export button),
:mod:`.app` (the code-free dashboard that ``trackcalc app`` serves with Voilà)
and :mod:`.appserver` (that server: its kernels, its guards, its log).  The
plots draw what the models hand over; nothing here imports the geometry,
profile, contact or pressure equations.  They import matplotlib and
ipywidgets, which ``import trackcalc`` never loads.
"""
