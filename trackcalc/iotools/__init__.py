"""Layer 5, input and output: everything that touches a file.

:mod:`.datafiles` (the shipped data files), :mod:`.atomic` (writes that
appear whole or not at all), :mod:`.terrain` (named terrains, Table 4.1),
:mod:`.records` (bevameter CSV records),
:mod:`.traction` (measured traction records, CSV or xlsx), :mod:`.casefile` (TOML case files),
:mod:`.soiltoml` (fitted ``[soil]`` tables), :mod:`.workbook` and
:mod:`.workbook_reader` (the Excel calculation workbook), :mod:`.load` (a case
from either kind of file), :mod:`.tables` (plain-text tables).  Units are
converted at this edge, once, with :mod:`trackcalc.core.units`.
"""
