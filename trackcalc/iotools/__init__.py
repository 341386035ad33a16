"""Layer 5, input and output: everything that reads or writes a file, and its format.

- :mod:`.datafiles`: where the shipped data files are;
- :mod:`.atomic`: the one writer; every file trackcalc writes appears whole
  or not at all (:func:`~.atomic.write_atomic` for one file, the command
  line's :class:`~.atomic.OutputTransaction` for several), and no other
  module renames a file;
- :mod:`.terrain`: named terrains, Table 4.1;
- :mod:`.records`: bevameter CSV records;
- :mod:`.traction`: measured traction records, CSV or xlsx;
- :mod:`.casefile`: TOML case files; :mod:`.soiltoml`: fitted ``[soil]`` tables;
- :mod:`.workbook_format`: the calculation workbook's file format, shared by
  its writer and its reader; :mod:`.workbook_reader`: a calculation
  workbook's inputs read back into a case;
- :mod:`.load`: a case from either kind of file.

Units are converted at this edge, once, with :mod:`trackcalc.core.units`.
The documents made from results (the workbooks' writers, text tables) are
the layer above, :mod:`trackcalc.reports`.
"""
