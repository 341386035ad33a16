"""Layer 6, the user interface: matplotlib plots and ipywidgets explorers.

:mod:`.plotting` (figures of the chapter's quantities), :mod:`.widgets` (the
track-model explorer), :mod:`.soil_widgets` (the soil-curve explorer).  They
import matplotlib and ipywidgets, which ``import trackcalc`` never loads.
"""
