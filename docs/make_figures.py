"""Write the figures of the README and the documentation.

Run from anywhere::

    python docs/make_figures.py

It writes ``docs/img/performance.png``: the four performance curves
(:func:`trackcalc.ui.plotting.plot_performance`) of the built-in default case,
all four track models; and ``docs/img/calibration.png``: the trapezoidal
model calibrated to the sample traction records
(:func:`trackcalc.ui.plotting.plot_calibration`); and ``docs/img/bands.png``: the
Monte Carlo band of the drawbar pull with the soil fitted to the sample bevameter
records (:func:`trackcalc.ui.plotting.plot_bands`, as notebook 06 makes it).  The PNG
carries no version metadata, so it changes only when the results or the plot do.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

import trackcalc
from trackcalc.core.parameters import MODEL_NAMES
from trackcalc.ui.plotting import plot_performance

matplotlib.use("Agg")

IMG = Path(__file__).resolve().parent / "img"
MODELS = list(MODEL_NAMES)  # all four, in the registry's order


def performance_figure(path: Path) -> Path:
    """The 4-panel performance plot of the default case, all four track models."""
    import matplotlib.pyplot as plt

    case = trackcalc.default_case()
    results = trackcalc.sweep(case, MODELS, np.linspace(0.0, 0.6, 121))
    fig, _, _ = plot_performance(results)
    v, t = case.vehicle, case.track
    fig.suptitle(f"trackcalc default case: {v.weight / 1e3:g} kN on {v.tracks} rubber tracks "
                 f"{t.width:g} m × {t.contact_length:g} m, {case.soil.name}", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150, metadata={"Software": None})
    plt.close(fig)
    return path


def calibration_figure(path: Path) -> Path:
    """K and internal_loss of the trapezoidal model calibrated to the sample traction records."""
    import warnings

    import matplotlib.pyplot as plt

    from trackcalc.iotools.datafiles import sample_records
    from trackcalc.ui.plotting import plot_calibration

    records = trackcalc.read_traction_records(sample_records("traction"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = trackcalc.calibrate_traction(trackcalc.default_case(), records, "trapezoidal",
                                           "K, internal_loss")
    fig, _, _ = plot_calibration(fit, "drawbar_pull")
    fig.set_size_inches(13.0, 4.8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path


def bands_figure(path: Path) -> Path:
    """Drawbar pull and its 95 % band, the soil's uncertainty from the sample records' fits."""
    import tomllib
    import warnings

    import matplotlib.pyplot as plt

    from trackcalc.analysis.uncertainty import delta_method, monte_carlo
    from trackcalc.iotools.datafiles import sample_records
    from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
    from trackcalc.iotools.soiltoml import case_text, fit_soil_toml
    from trackcalc.ui.plotting import plot_bands

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fits = [read_sinkage_csv(sample_records("sinkage")).fit(),
                read_shear_csv(sample_records("shear-rubber")).fit(surface="rubber")]
    case = trackcalc.parse_case(tomllib.loads(case_text(fit_soil_toml(fits))))
    slips = np.linspace(0.0, 0.6, 121).round(4)
    models = ["uniform", "trapezoidal"]
    bands = monte_carlo(case, models, n=1000, seed=1, slip=slips)
    fig, _, _ = plot_bands(bands, first_order=delta_method(case, models, slip=slips))
    fig.set_size_inches(8.0, 4.8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)
    return path


def main() -> None:
    for path in (performance_figure(IMG / "performance.png"),
                 calibration_figure(IMG / "calibration.png"),
                 bands_figure(IMG / "bands.png")):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
