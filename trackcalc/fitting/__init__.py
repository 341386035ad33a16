r"""Layer 2, fitting: soil parameters with their uncertainty from bevameter test data.

Least-squares fits of the equations (:mod:`trackcalc.equations.soil`) to
bevameter records, in three modules: :mod:`.statistics` (:class:`FitResult`,
:func:`fit_statistics`, the least-squares driver, :class:`FitWarning`; the
traction calibration reports through them too), :mod:`.sinkage`
(pressure–sinkage: Bekker's :math:`k_c`, :math:`k_\phi`, n, eq. 2.1) and
:mod:`.shear` (shear and friction: K, the peaks and the Coulomb line, eqs.
2.6, 2.11, 4.1, 4.2).  Imports the equations and the foundation only; the
readers of record files live in :mod:`trackcalc.iotools.records`.
"""

from .shear import (
    SURFACES,
    RecordFit,
    ShearFit,
    coulomb_line,
    fit_coulomb_line,
    fit_shear,
    fit_shear_curve,
    fit_shear_joint,
)
from .sinkage import (
    SOIL_N_RANGE,
    PlateFit,
    SinkageFit,
    bekker_two_plate,
    fit_bekker,
    fit_pressure_sinkage,
    fit_sinkage,
)
from .statistics import FitResult, FitWarning, fit_statistics

__all__ = [
    "FitWarning",
    "FitResult",
    "PlateFit",
    "SinkageFit",
    "RecordFit",
    "ShearFit",
    "SOIL_N_RANGE",
    "SURFACES",
    "coulomb_line",
    "fit_pressure_sinkage",
    "fit_bekker",
    "bekker_two_plate",
    "fit_sinkage",
    "fit_shear_curve",
    "fit_coulomb_line",
    "fit_shear_joint",
    "fit_shear",
    "fit_statistics",
]
