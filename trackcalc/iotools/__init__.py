"""Layer 5, input and output: everything that touches a file.

- :mod:`.datafiles`: where the shipped data files are;
- :mod:`.atomic`: the one writer; every file trackcalc writes appears whole
  or not at all (:func:`~.atomic.write_atomic` for one file, the command
  line's :class:`~.atomic.OutputTransaction` for several), and no other
  module renames a file;
- :mod:`.terrain`: named terrains, Table 4.1;
- :mod:`.records`: bevameter CSV records;
- :mod:`.traction`: measured traction records, CSV or xlsx;
- :mod:`.casefile`: TOML case files; :mod:`.soiltoml`: fitted ``[soil]`` tables;
- :mod:`.workbook` and :mod:`.workbook_reader`: the Excel calculation
  workbook, written and read back;
- :mod:`.fieldbook`: the traction comparison and calibration workbooks;
- :mod:`.bandsheet`: the Monte Carlo Bands sheet and CSV;
- :mod:`.sheetlayout`: the page setup, chart and chart-grid helpers the
  workbooks share;
- :mod:`.load`: a case from either kind of file;
- :mod:`.tables`: plain-text tables.

Units are converted at this edge, once, with :mod:`trackcalc.core.units`.
"""
