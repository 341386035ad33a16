"""Layer 6, reports: documents composed from the results, above the files they are written to.

:mod:`.workbook` (the Excel calculation workbook that recalculates; its
reader, which turns a workbook back into a case, is
:mod:`trackcalc.iotools.workbook_reader`), :mod:`.fieldbook` (the traction
comparison and calibration workbooks), :mod:`.bandsheet` (the Monte Carlo
Bands sheet and CSV), :mod:`.sensitivitysheet` (the sensitivity study's sheet and
CSV), :mod:`.sheetlayout` (the page setup, chart and
chart-grid helpers they share) and :mod:`.tables` (plain-text tables for the
terminal and the notebooks).  A report computes nothing of the model: it
calls the models and the analysis and lays their results out; the file it
goes into is written by :mod:`trackcalc.iotools.atomic`.  openpyxl is
imported inside the functions that write a workbook.
"""
