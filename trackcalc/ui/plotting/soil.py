"""The bevameter records and their fits (sections 4.2, 4.3; notebook 01).

Plate pressure–sinkage with the joint fit of eq. 2.1, shear records with each
record's fit, and Table 4.1's Coulomb lines (the soil laws drawn themselves).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ...core.errors import InputError
from ...equations.soil import mohr_coulomb_shear_strength, rubber_friction_limit

__all__ = ["SHEAR_SURFACE_TITLES", "plot_sinkage_fit", "plot_shear_fits", "plot_coulomb_lines"]


#: Panel title of each surface of :func:`plot_shear_fits`.
SHEAR_SURFACE_TITLES = {"rubber": "rubber plate (eqs. 4.1, 4.2)",
                        "steel": "steel grousers (eqs. 2.6, 2.11)"}


def plot_sinkage_fit(records, fit, ax=None, sinkage=None):
    """Plate pressure–sinkage records with the joint fit of eq. 2.1 and its 95 % band.

    Parameters
    ----------
    records : SinkageRecords
        the plate records (:func:`trackcalc.iotools.records.read_sinkage_csv`) [-]
    fit : SinkageFit or FitResult
        the records' fit (``records.fit()``) or its joint fit
        (:func:`trackcalc.fitting.fit_bekker`) [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    sinkage : array_like, optional
        sinkages to draw the curves at, > 0; default 100 points from 2.5 %
        to 106.25 % of the deepest record [m]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    artists : dict
        per plate label, ``{"points": Line2D, "fit": Line2D, "band":
        PolyCollection}``; x the sinkage [mm], y the pressure [kPa] [-]

    Raises
    ------
    InputError
        if ``fit`` has no joint fit (``records.fit(joint=False)``).

    Notes
    -----
    Each plate's curve is :meth:`FitResult.predict
    <trackcalc.fitting.FitResult.predict>` at its Bekker b, the band
    :meth:`FitResult.band <trackcalc.fitting.FitResult.band>`: the
    confidence band of the mean curve, not a band for single points.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.records import read_sinkage_csv
    >>> records = read_sinkage_csv(sample_records("sinkage"))
    >>> fig, ax, artists = plot_sinkage_fit(records, records.fit())
    >>> list(artists)
    ['A', 'B', 'C']
    >>> plt.close(fig)
    """
    joint = getattr(fit, "joint", fit)
    if joint is None:
        raise InputError("plot_sinkage_fit: the fit has no joint fit of k_c, k_phi, n "
                         "(fit the records with joint=True)")
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2), layout="constrained")
    z = (np.linspace(0.025, 1.0625, 100) * float(records.sinkage.max()) if sinkage is None
         else np.asarray(sinkage, dtype=float))
    artists = {}
    for plate in records.plates:
        sel = records.plate == plate
        b = float(records.width[sel][0])
        (points,) = ax.plot(1e3 * records.sinkage[sel], records.pressure[sel] / 1e3, "o",
                            ms=3.5, label=f"plate {plate}, b = {1e3 * b:.0f} mm")
        lo, hi = joint.band(z, b)
        (curve,) = ax.plot(1e3 * z, joint.predict(z, b) / 1e3, color=points.get_color())
        band = ax.fill_between(1e3 * z, lo / 1e3, hi / 1e3, color=points.get_color(),
                               alpha=0.25, lw=0)
        artists[plate] = {"points": points, "fit": curve, "band": band}
    pct = f"{100 * joint.confidence:g} %"
    ax.set(xlabel="sinkage z [mm]", ylabel="pressure p [kPa]",
           title=f"Pressure–sinkage records and the joint fit of eq. 2.1 (band: {pct})")
    ax.legend()
    return ax.figure, ax, artists


def plot_shear_fits(records, fits, axes=None, displacement=None):
    """Shear records against displacement with each record's fit of eqs. 2.6/4.2 (Figure 4.1).

    Parameters
    ----------
    records : ShearRecords or sequence of ShearRecords
        the records of each surface (:func:`trackcalc.iotools.records.read_shear_csv`) [-]
    fits : ShearFit or sequence of ShearFit
        their fits (``records.fit(surface=...)``), one per records [-]
    axes : sequence of matplotlib.axes.Axes, optional
        one panel per surface; default a new figure of side-by-side panels
        with a shared stress axis [-]
    displacement : array_like, optional
        displacements to draw the curves at; default 100 points from 0 to
        31/30 of the largest record [m]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of the axes [-]
    axes : tuple of Axes
        one per surface, titled from :data:`SHEAR_SURFACE_TITLES` [-]
    artists : dict
        per ``(surface, record label)``, ``{"points": Line2D, "fit": Line2D,
        "band": PolyCollection}``; x the displacement [mm], y the stress
        [kPa] [-]

    Raises
    ------
    InputError
        if ``records``, ``fits`` and ``axes`` differ in number.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.datafiles import sample_records
    >>> from trackcalc.iotools.records import read_shear_csv
    >>> rubber = read_shear_csv(sample_records("shear-rubber"))
    >>> fig, axes, artists = plot_shear_fits(rubber, rubber.fit())
    >>> sorted(artists)[0]
    ('rubber', 'p10')
    >>> plt.close(fig)
    """
    records = list(records) if isinstance(records, (list, tuple)) else [records]
    fits = list(fits) if isinstance(fits, (list, tuple)) else [fits]
    if len(records) != len(fits):
        raise InputError(f"plot_shear_fits: {len(records)} sets of records but {len(fits)} fits")
    if axes is None:
        _, axes = plt.subplots(1, len(fits), figsize=(5.5 * len(fits), 4.0), sharey=True,
                               layout="constrained", squeeze=False)
        axes[0, 0].figure.suptitle(
            "Stress against displacement and the fit of each record (cf. Figure 4.1)")
    axes = list(np.asarray(axes, dtype=object).flat)
    if len(axes) != len(fits):
        raise InputError(f"plot_shear_fits: {len(fits)} fits need {len(fits)} axes, "
                         f"got {len(axes)}")
    j_max = max(float(r.displacement.max()) for r in records)
    j = (np.linspace(0.0, j_max * 31.0 / 30.0, 100) if displacement is None
         else np.asarray(displacement, dtype=float))
    artists = {}
    for ax, rec, fit in zip(axes, records, fits, strict=True):
        for label, rf in fit.records.items():
            sel = rec.record == label
            (points,) = ax.plot(1e3 * rec.displacement[sel], rec.shear_stress[sel] / 1e3, "o",
                                ms=3, label=f"p = {rf.normal_pressure / 1e3:.0f} kPa")
            lo, hi = rf.fit.band(j)
            (curve,) = ax.plot(1e3 * j, rf.fit.predict(j) / 1e3, color=points.get_color())
            band = ax.fill_between(1e3 * j, lo / 1e3, hi / 1e3, color=points.get_color(),
                                   alpha=0.25, lw=0)
            artists[fit.surface, label] = {"points": points, "fit": curve, "band": band}
        ax.set(xlabel="displacement j [mm]",
               title=SHEAR_SURFACE_TITLES.get(fit.surface, fit.surface))
        ax.legend(fontsize=8)
    axes[0].set_ylabel("shear stress τ [kPa]")
    return axes[0].figure, tuple(axes), artists


def plot_coulomb_lines(table, fits=(), ax=None, pressure=None):
    """Table 4.1's Coulomb lines, soil on soil (eq. 2.11) and rubber on soil (eq. 4.1), with fits.

    Parameters
    ----------
    table : dict
        :func:`trackcalc.iotools.terrain.table_4_1`: ``water_content`` [%],
        ``c`` [Pa], ``phi`` [deg], ``c_a`` [Pa], ``delta`` [deg] per row [-]
    fits : sequence of ShearFit, optional
        fitted records to add: the peaks of their records and the line
        fitted through them (solid for steel grousers, dashed for rubber) [-]
    ax : matplotlib.axes.Axes, optional
        where to draw; default a new figure [-]
    pressure : array_like, optional
        normal pressures to draw the lines at; default 50 points from 0 to
        1.125 times the largest record's pressure (45 kPa without fits) [Pa]

    Returns
    -------
    fig : matplotlib.figure.Figure
        the figure of ``ax`` [-]
    ax : matplotlib.axes.Axes
        the axes [-]
    lines : dict
        ``{(water content, "soil" | "rubber"): Line2D}`` for the table and
        ``{(surface, "peaks" | "line"): Line2D}`` for the fits; x the normal
        pressure [kPa], y the stress [kPa] [-]

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from trackcalc.iotools.terrain import table_4_1
    >>> fig, ax, lines = plot_coulomb_lines(table_4_1())
    >>> sorted(lines)[:2]
    [(10.9, 'rubber'), (10.9, 'soil')]
    >>> plt.close(fig)
    """
    fits = list(fits) if isinstance(fits, (list, tuple)) else [fits]
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2), layout="constrained")
    if pressure is None:
        p_max = max((rf.normal_pressure for f in fits for rf in f.records.values()),
                    default=40e3)
        pressure = np.linspace(0.0, 1.125 * p_max, 50)
    p = np.asarray(pressure, dtype=float)
    lines = {}
    for i, w in enumerate(np.asarray(table["water_content"], dtype=float).tolist()):
        tau_soil = mohr_coulomb_shear_strength(p, table["c"][i], table["phi"][i])
        tau_rubber = rubber_friction_limit(p, table["c_a"][i], table["delta"][i])
        (soil,) = ax.plot(p / 1e3, tau_soil / 1e3, label=f"{w:.1f} %: soil on soil (c, φ)")
        (rubber,) = ax.plot(p / 1e3, tau_rubber / 1e3, "--", color=soil.get_color(),
                            label=f"{w:.1f} %: rubber on soil (c_a, δ)")
        lines[w, "soil"], lines[w, "rubber"] = soil, rubber
    for fit in fits:
        marker, style = ("o", "--") if fit.surface == "rubber" else ("s", "-")
        pressures = np.array([rf.normal_pressure for rf in fit.records.values()])
        peaks = np.array([rf.fit["tau_max"] for rf in fit.records.values()])
        (lines[fit.surface, "peaks"],) = ax.plot(pressures / 1e3, peaks / 1e3, marker, color="k",
                                                 mfc="none",
                                                 label=f"peaks of the {fit.surface} records")
        (lines[fit.surface, "line"],) = ax.plot(p / 1e3, fit.line.predict(p) / 1e3, style,
                                                color="k", lw=0.8,
                                                label=f"line fitted to the {fit.surface} peaks")
    ax.set(xlabel="normal pressure p [kPa]", ylabel="peak stress [kPa]",
           title="Table 4.1: Coulomb lines of eqs. 2.11 (solid) and 4.1 (dashed)")
    ax.legend(fontsize=7, ncol=2)
    return ax.figure, ax, lines
