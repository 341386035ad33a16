"""The file format of the calculation workbook: what its writer and its reader agree on.

The writer (:mod:`trackcalc.reports.workbook`) lays the Inputs and
Uncertainty sheets out with these names, headers and defined names; the
reader (:mod:`.workbook_reader`) finds the case in them.  Each is typed here
once: the format marker, the names of the sheets the reader reads, the
headers of their tables, the run options beside the case parameters, the
defined name of each input cell, and the check of the node slip.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import CaseFileError
from ..core.parameters import MODEL_NAMES, PARAMETERS

__all__ = ["FORMAT_PREFIX", "FORMAT_MARKER", "INPUTS_SHEET", "UNCERTAINTY_SHEET", "KEY_HEADER",
           "VALUE_HEADER", "INPUT_HEADERS", "RUN_ROWS", "INPUT_NAMES", "SD_HEADERS",
           "CORRELATION_HEADERS", "check_node_slip"]

#: What every format marker starts with; the version follows.
FORMAT_PREFIX = "trackcalc-workbook/"

#: Written on the Inputs sheet; :func:`~trackcalc.iotools.workbook_reader.read_workbook`
#: requires it.
FORMAT_MARKER = FORMAT_PREFIX + "1"

#: The sheet of the case parameters and the run options.
INPUTS_SHEET = "Inputs"

#: The sheet of a case's uncertain inputs (standard deviations, correlations).
UNCERTAINTY_SHEET = "Uncertainty"

#: The Inputs table's headers of the key and the value columns, which the reader looks for.
KEY_HEADER, VALUE_HEADER = "key", "value"

#: The headers of the Inputs table, left to right: the value (SI, the input the formulas
#: use and the reader reads) and its unit, then the same value in the display unit the
#: other sheets speak (kN, kPa, mm; a formula on the value, not read back).
INPUT_HEADERS = (KEY_HEADER, "symbol", "description", VALUE_HEADER, "unit",
                 "in display units", "valid range", "source", "value used for the results")

#: Run options stored on the Inputs sheet beside the case parameters:
#: (key, symbol, description, unit, range text).
RUN_ROWS = (
    ("run.models", "", "models to compute, comma-separated (" + ", ".join(MODEL_NAMES) + ")",
     "", "names"),
    ("run.slip_start", "i_0", "first slip of the sweep", "-", "[0, 1]"),
    ("run.slip_stop", "i_1", "last slip of the sweep", "-", "[0, 1]"),
    ("run.slip_num", "", "number of slips in the sweep", "", "whole number >= 1"),
    ("run.node_slip", "i_n", "slip of the node-by-node sheets (empty: no node sheets)", "-",
     "[0, 1]"),
)

#: Defined name of each Inputs key (``in_`` + the key; run options by their name).
INPUT_NAMES = {f"{p.table}.{p.key}": f"in_{p.key}" for p in PARAMETERS}
INPUT_NAMES.update({key: "in_" + key.split(".", 1)[1] for key, *_ in RUN_ROWS})

#: Headers of the Uncertainty sheet's two tables: each key's sd, then the correlations.
SD_HEADERS = ("key", "sd", "unit")
CORRELATION_HEADERS = ("pair", "correlation")  #: the Uncertainty sheet's correlation table


def check_node_slip(node_slip):
    """The node slip of the node-by-node sheets as a float in [0, 1], or None for none.

    Parameters
    ----------
    node_slip : float or None
        slip of the node sheets [-]

    Returns
    -------
    float or None
        ``node_slip`` as a float [-]

    Raises
    ------
    CaseFileError
        for anything but None or a number in [0, 1].

    Examples
    --------
    >>> check_node_slip(0.2), check_node_slip(None)
    (0.2, None)
    """
    if node_slip is None:
        return None
    if isinstance(node_slip, bool) or not isinstance(node_slip, (int, float, np.floating)) \
            or not np.isfinite(node_slip) or not 0.0 <= float(node_slip) <= 1.0:
        raise CaseFileError(f"node_slip = {node_slip!r} must be a number in [0, 1]")
    return float(node_slip)
