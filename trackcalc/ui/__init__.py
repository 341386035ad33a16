"""Layer 6, the user interface: matplotlib plots and ipywidgets explorers.

:mod:`.plotting` (a package: figures of the chapter's quantities, one module
per kind of plot: ``style``, ``performance``, ``contact``, ``shape``, ``soil``,
``field``, ``uncertainty``, ``sensitivity``), :mod:`.canvas` (the redraw that
keeps a live figure fast), :mod:`.widgets` (the track-model explorer),
:mod:`.soil_widgets` (the soil-curve explorer).  They import matplotlib and
ipywidgets, which ``import trackcalc`` never loads.
"""
