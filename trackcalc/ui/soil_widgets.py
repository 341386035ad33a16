"""Sliders on the soil parameters and the curves they shape (user layer, needs ipywidgets).

:class:`SoilCurveExplorer` puts sliders on Bekker's k_c, k_phi, n (eq. 2.1)
and on the shear parameters c_a, delta, K (eqs. 4.1, 4.2; or c, phi, K of
eqs. 2.6, 2.11 for steel grousers) and keeps two plots up to date: pressure
against sinkage for each plate size, and shear stress against displacement
for each normal pressure, drawn over the bevameter records.  The notebook
``01_soil_characterisation.ipynb`` uses it to show how each parameter shapes
the curves.  The curves come from :mod:`trackcalc.equations.soil`; nothing here is an
equation of its own.

Setting ``explorer.sliders["n"].value`` in plain Python runs the same
handler a browser would, so the logic is tested with pytest.  The sliders,
the figure, the export and the registry of live explorers are those of
:mod:`trackcalc.ui.controls`, :mod:`trackcalc.ui.canvas` and
:mod:`trackcalc.ui.explorer`.  Not imported by ``import trackcalc``.
"""

from __future__ import annotations

import dataclasses
import html
import time
import tomllib
from pathlib import Path

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

from ..core.errors import InputError, TrackcalcError
from ..core.parameters import parameter
from ..equations.soil import bekker_pressure, shear_stress_development
from ..fitting import SURFACES
from ..iotools.atomic import write_atomic
from ..iotools.casefile import default_case, default_case_text, parse_case
from ..iotools.soiltoml import case_text, soil_toml
from ..models import sweep
from ..models.case import ShearLaw
from ..reports.workbook import EXPLORER_MARK, write_workbook
from .canvas import LiveFigure, follow_lines
from .controls import MIME_TOML, MIME_XLSX, ValueSlider, button, label_width, to_si
from .explorer import Explorer

__all__ = ["SoilCurveExplorer"]

#: Plate sizes b [m] and normal pressures [Pa] drawn when no records are given.
DEFAULT_WIDTHS = (0.05, 0.1, 0.15)
DEFAULT_PRESSURES = (10e3, 20e3, 30e3, 40e3)

#: The track's shear law (``[track] shear``) of each test surface: a rubber plate
#: slides on the soil (eq. 4.1), steel grousers shear soil on soil (eq. 2.11).
SURFACE_SHEAR = {"rubber": "rubber", "steel": "soil"}


def _slider_specs(surface):
    """The sliders of one surface: label, display unit and scale from the registry.

    Parameters
    ----------
    surface : {"rubber", "steel"}
        which Coulomb line the shear sliders describe (``c_a``, ``delta`` or
        ``c``, ``phi``) [-]

    Returns
    -------
    tuple of tuple
        ``(key, label, unit, SI value of one display unit, step, format,
        lo(v), hi(v))`` per slider; step and range in display units

    Examples
    --------
    >>> [s[:4] for s in _slider_specs("steel")][3:5]
    [('c', 'cohesion c', 'kPa', 1000.0), ('phi', 'internal friction angle φ', 'deg', 1.0)]
    """
    c, angle = SURFACES[surface]
    ranges = (  # key, step, format, lo(v), hi(v): the sliders' own choices
        ("k_c", 0.1, ".2f", lambda v: min(0.0, 2.0 * v), lambda v: max(4.0 * abs(v), 50.0)),
        ("k_phi", 1.0, ".0f", lambda v: 0.0, lambda v: max(4.0 * v, 100.0)),
        ("n", 0.01, ".2f", lambda v: min(0.05, v), lambda v: max(1.6, 1.5 * v)),
        (c, 0.01, ".2f", lambda v: min(0.0, v), lambda v: max(3.0 * v, 10.0)),
        (angle, 0.1, ".1f", lambda v: min(0.0, v), lambda v: min(89.0, max(60.0, 1.5 * v))),
        ("K", 0.5, ".1f", lambda v: min(0.5, v), lambda v: max(4.0 * v, 100.0)),
    )
    out = []
    for key, step, fmt, lo, hi in ranges:
        p = parameter("soil", key)
        out.append((key, p.label, p.display_unit, p.scale, step, fmt, lo, hi))
    return tuple(out)


class SoilCurveExplorer(Explorer):
    """Sliders on k_c, k_phi, n and on c_a, delta, K; the soil curves follow.

    Parameters
    ----------
    soil : dict
        starting values, SI (degrees for angles): ``k_c`` [N/m^(n+1)],
        ``k_phi`` [N/m^(n+2)], ``n`` [-], ``K`` [m] and ``c_a``, ``delta``
        (rubber) or ``c``, ``phi`` (steel) [Pa, deg]; e.g. the merged
        ``soil`` of a :class:`~trackcalc.fitting.SinkageFit` and a
        :class:`~trackcalc.fitting.ShearFit`
    sinkage : SinkageRecords, optional
        plate records to draw; their plate sizes are the curves' [-]
    shear : ShearRecords, optional
        shear records to draw; their normal pressures are the curves' [-]
    surface : {"rubber", "steel"}, optional
        which Coulomb line the shear sliders describe (eq. 4.1 or 2.11) [-]
    continuous_update : bool, optional
        recompute while a slider is dragged (True) or on release only [-]
    case : Case, optional
        the case the exports put the soil into (its vehicle, track and run,
        and the soil keys without a slider); default the built-in case [-]
    export_name : str, optional
        the name (in the working folder) that the exports start from;
        existing files are never overwritten: ``_2``, ``_3``, ... are added [-]

    Attributes
    ----------
    controls : dict of str to ValueSlider
        the sliders with their number boxes, by parameter name, in display
        units (kN/m^(n+1), kN/m^(n+2), -, kPa, deg, mm)
    sliders : dict of str to ipywidgets.FloatSlider
        the same controls' sliders
    values : dict
        the parameters the plots show (the last valid setting), SI
    sinkage_lines, shear_lines : dict
        ``{plate size b [m]: Line2D}`` and ``{normal pressure [Pa]: Line2D}``
    figure : matplotlib.figure.Figure
        the one figure, updated in place (not a pyplot figure)
    status : ipywidgets.HTML
        the RMSE of the curves against the records and what was changed,
        or why an update failed
    export_status : ipywidgets.HTML
        the last export: "Writing…" while it writes, then the file written and
        a download link, or why not
    error : str
        why the plots do not show what the sliders say (the status line's
        error); empty when they do.  The exports are refused while it is not
        empty
    widget : ipywidgets.VBox
        sliders, status, buttons and figure, ready to ``display``

    Notes
    -----
    A slider change recomputes the curves with :func:`trackcalc.equations.soil.bekker_pressure`
    (eq. 2.1) and :func:`trackcalc.equations.soil.shear_stress_development` of the
    Coulomb limit (:meth:`shear_law`: eqs. 2.11 or 4.1 with 2.6 or 4.2, the
    :class:`~trackcalc.models.case.ShearLaw` a case uses) and moves the lines with
    ``set_ydata``.  A slider the user has not moved keeps its exact starting
    value (the browser's rounding to the step is not a move,
    :class:`~trackcalc.ui.widgets.ValueSlider`).  A setting those laws
    reject (for example k_c/b + k_phi <= 0) is reported in :attr:`status`
    and leaves the plots as they were.

    Examples
    --------
    >>> soil = {"k_c": 5.27e3, "k_phi": 1515.04e3, "n": 0.7, "c_a": 2.69e3, "delta": 29.9,
    ...         "K": 0.025}
    >>> ex = SoilCurveExplorer(soil)
    >>> ex.sliders["k_c"].value = 5.3  # the browser's rounding of 5.27: no change
    >>> ex.values["k_c"]
    5270.0
    >>> ex.sliders["n"].value = 0.8
    >>> ex.values["n"]
    0.8
    >>> ex.close()
    """

    _kind = "soil"

    def __init__(self, soil, sinkage=None, shear=None, surface="rubber",
                 continuous_update=True, case=None, export_name="trackcalc_soil"):
        if surface not in SURFACES:
            raise InputError(f"surface = {surface!r} is not one of "
                             f"{', '.join(map(repr, SURFACES))}")
        self.surface = surface
        self.specs = _slider_specs(surface)
        missing = [s[0] for s in self.specs if s[0] not in soil]
        if missing:
            raise InputError(f"soil needs {', '.join(missing)} to start the sliders")
        self.case = default_case() if case is None else case
        self.sinkage_records, self.shear_records = sinkage, shear
        if sinkage is not None:
            self.widths = tuple(sorted(set(sinkage.width.tolist())))
            z_max = float(sinkage.sinkage.max())
        else:
            self.widths, z_max = DEFAULT_WIDTHS, 0.08
        if shear is not None:
            self.pressures = tuple(sorted(set(shear.normal_pressure.tolist())))
            j_max = float(shear.displacement.max())
        else:
            self.pressures, j_max = DEFAULT_PRESSURES, 0.15
        self.z = np.linspace(0.0, 1.05 * z_max, 121)
        self.j = np.linspace(0.0, 1.05 * j_max, 121)
        self.start_values = {s[0]: float(soil[s[0]]) for s in self.specs}
        self.values = dict(self.start_values)
        width = label_width([f"{label} [{unit}]" for _k, label, unit, *_ in self.specs])
        self.controls = {}
        for key, label, unit, to_si_scale, step, fmt, lo, hi in self.specs:
            v = self.values[key] / to_si_scale
            self.controls[key] = ValueSlider(
                key, f"{label} [{unit}]", v, lo(v), hi(v), step, fmt, label_width=width,
                tooltip=f"[soil] {key}: {parameter('soil', key).description}",
                on_change=lambda _c, from_browser: self._request("update", from_browser))
        self.sliders = {key: c.slider for key, c in self.controls.items()}
        for slider in self.sliders.values():
            slider.continuous_update = continuous_update
        self.status = widgets.HTML()
        self.status.add_class("trackcalc-status")
        self.reset_button = button("Reset", "trackcalc-reset",
                                    "Set every slider back to its start")
        self.export_path = widgets.Text(
            value=export_name, description="export as",
            tooltip="File name (or path) without suffix; an existing file is never replaced",
            style={"description_width": "5.5em"}, layout=widgets.Layout(width="24em"))
        self.export_path.add_class("trackcalc-export-name")
        self.export_toml_button = button(
            "Export case file (TOML)", "trackcalc-export-toml",
            "Write a case file with this soil (the case's vehicle, track and run)",
            icon="file-text-o")
        self.export_button = button(
            "Export to Excel", "trackcalc-export",
            "Write the calculation workbook of the case with this soil", icon="file-excel-o")
        self.export_buttons = [self.export_toml_button, self.export_button]
        self._start_machinery(export_name)
        self._build_figure()
        self.reset_button.on_click(lambda _button: self._guarded(self.reset))
        self.export_toml_button.on_click(lambda _button: self._guarded(self.export_toml))
        self.export_button.on_click(lambda _button: self._guarded(self.export))
        self._set_status()
        left = widgets.VBox([widgets.HTML("<b>Pressure–sinkage (eq. 2.1)</b>")]
                            + [self.controls[s[0]].widget for s in self.specs[:3]],
                            layout=widgets.Layout(margin="0 2em 0 0"))
        right = widgets.VBox([widgets.HTML("<b>Shear (eqs. 2.6, 2.11 / 4.1, 4.2)</b>")]
                             + [self.controls[s[0]].widget for s in self.specs[3:]])
        buttons = widgets.HBox([self.reset_button, self.export_path, self.export_toml_button,
                                self.export_button],
                               layout=widgets.Layout(flex_flow="row wrap", margin="0.3em 0"))
        self.widget = widgets.VBox([
            widgets.HBox([left, right], layout=widgets.Layout(flex_flow="row wrap")),
            buttons, self.status, self.export_status, self.note, self._view, self.progress])

    # -- curves ------------------------------------------------------------

    def curves(self, values=None):
        """The model curves of a set of parameters (default :attr:`values`).

        Returns
        -------
        sinkage, shear : dict
            ``{b: pressure over self.z}`` [Pa] and ``{p: stress over self.j}`` [Pa]

        Raises
        ------
        TrackcalcError
            if the soil laws reject the parameters.
        """
        v = self.values if values is None else values
        sink = {b: bekker_pressure(self.z, v["k_c"], v["k_phi"], v["n"], b) for b in self.widths}
        law = self.shear_law(v)
        shear = {p: shear_stress_development(law.strength(p), self.j, v["K"])
                 for p in self.pressures}
        return sink, shear

    def shear_law(self, values=None) -> ShearLaw:
        """The Coulomb line of the surface at a set of parameters (default :attr:`values`).

        Returns
        -------
        ShearLaw
            eq. 4.1 (``c_a``, ``delta``) for the rubber plate, eq. 2.11
            (``c``, ``phi``) for steel grousers, as a case with that
            ``[track] shear`` would use it [-]
        """
        v = self.values if values is None else values
        keys = SURFACES[self.surface]
        return ShearLaw(SURFACE_SHEAR[self.surface], v[keys[0]], v[keys[1]], keys)

    def rmse(self, values=None):
        """RMSE of the curves against the records: (sinkage, shear) [Pa], NaN without records."""
        v = self.values if values is None else values
        out = [np.nan, np.nan]
        if self.sinkage_records is not None:
            r = self.sinkage_records
            model = bekker_pressure(r.sinkage, v["k_c"], v["k_phi"], v["n"], r.width)
            out[0] = float(np.sqrt(np.mean((r.pressure - model) ** 2)))
        if self.shear_records is not None:
            r = self.shear_records
            model = shear_stress_development(self.shear_law(v).strength(r.normal_pressure),
                                             r.displacement, v["K"])
            out[1] = float(np.sqrt(np.mean((r.shear_stress - model) ** 2)))
        return tuple(out)

    # -- updates -----------------------------------------------------------

    def values_from_sliders(self) -> dict:
        """The parameters the sliders describe, SI (unmoved sliders keep their exact start)."""
        out = {}
        for key, _label, _unit, scale, *_ in self.specs:
            c = self.controls[key]
            out[key] = to_si(c.value, scale) if c.moved else self.start_values[key]
        return out

    def changes(self) -> list:
        """What the plotted values changed, as ``"soil.n from 0.70 to 0.80"`` (display units)."""
        return [f"soil.{key} from {a} to {b}{unit}" for key, _l, a, b, unit in self._moves()]

    def _moves(self) -> list:
        """``(key, label, from, to, unit)`` of every value of :attr:`values` not at its start."""
        out = []
        for key, label, unit, scale, *_ in self.specs:
            if self.values[key] != self.start_values[key]:
                c = self.controls[key]
                out.append((key, label, c.text(c.start), c.text(self.values[key] / scale),
                            "" if unit == "-" else f" {unit}"))
        return out

    def soil_case(self):
        """The export's case: :attr:`case` with the soil the plots show; its origin says what moved.

        Raises
        ------
        TrackcalcError
            if the case check rejects the soil.
        """
        case = self.case.replace(**{f"soil__{k}": v for k, v in self.values.items()})
        moved = self.changes()
        if not moved:
            return case
        joiner = "; " if EXPLORER_MARK in case.origin else EXPLORER_MARK
        return dataclasses.replace(case, origin=case.origin + joiner + "; ".join(moved))

    def update(self) -> bool:
        """Recompute from the sliders and move the lines; return whether it worked."""
        t0 = time.perf_counter()
        values = self.values_from_sliders()
        try:
            sink, shear = self.curves(values)
            rmse = self.rmse(values)
        except TrackcalcError as exc:
            self._set_error(exc)
            return False
        self.values = values
        for b, line in self.sinkage_lines.items():
            line.set_ydata(sink[b] / 1e3)
        for p, line in self.shear_lines.items():
            line.set_ydata(shear[p] / 1e3)
        for ax in self.axes:
            follow_lines(ax, ax.get_lines())
        self.last_redraw["soil"] = self._live.redraw()
        self.last_update_s = time.perf_counter() - t0
        self._set_status(rmse)
        return True

    def reset(self) -> None:
        """Set every slider back to its start and update once."""
        for control in self.controls.values():
            control.reset()
        self.update()

    def export_toml(self, path=None):
        """Write a case file (TOML) with the soil the plots show; never over a file.

        The vehicle, track and run are those of :attr:`case` (its file's text
        when it came from one, the built-in case's otherwise); if the file
        would not read back as that case, only the ``[soil]`` table is
        written, to merge into a case file.  Moved values carry a comment.

        Returns
        -------
        pathlib.Path or None
            the file written, or None (:attr:`export_status` says why): also
            while the sliders give a soil the plots cannot show (:attr:`error`)
        """
        return self._exporting(lambda: self._write_toml(path))

    def _write_toml(self, path):
        try:
            target = self._export_target(path, ".toml")
            text = self._toml_text()
            out = write_atomic(target, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        except (TrackcalcError, OSError) as exc:
            self._export_failed(exc)
            return None
        self._exported(out, MIME_TOML, "the case file")
        return out

    def export(self, path=None):
        """Write the calculation workbook of :meth:`soil_case`; never over a file.

        Returns
        -------
        pathlib.Path or None
            the workbook written, or None (:attr:`export_status` says why): also
            while the sliders give a soil the plots cannot show (:attr:`error`)
        """
        return self._exporting(lambda: self._write_workbook(path))

    def _write_workbook(self, path):
        try:
            target = self._export_target(path, ".xlsx")
            case = self.soil_case()
            out = write_workbook(case, target, results=sweep(case, list(case.run.models)))
        except (TrackcalcError, OSError) as exc:
            self._export_failed(exc)
            return None
        self._exported(out, MIME_XLSX, "the workbook")
        return out

    def close(self) -> None:
        """Close the figure and the widgets."""
        super().close()
        plt.close(self.figure)  # a no-op: the figure is not pyplot's (kept for old callers)

    # -- internals ---------------------------------------------------------

    def _toml_text(self) -> str:
        soil = dict(self.case.to_dict()["soil"])
        soil.update(self.values)
        comments = {}
        for item in self.changes():
            key, _, what = item.partition(" ")
            comments[key.split(".", 1)[1]] = f"changed in the soil explorer {what}"
        origin = self.case.origin.partition(EXPLORER_MARK)[0]
        base_file = Path(origin)
        from_file = base_file.suffix.lower() == ".toml" and base_file.is_file()
        base = base_file.read_text(encoding="utf-8") if from_file else default_case_text()
        header = [f"[soil] from the soil explorer (trackcalc.ui.soil_widgets); vehicle, track "
                  f"and run from {base_file.name if from_file else 'the built-in case'}"]
        table = soil_toml(soil, comments, header)
        text = case_text(table, base)
        back = parse_case(tomllib.loads(text))
        if (back.vehicle, back.track, back.run) != (self.case.vehicle, self.case.track,
                                                     self.case.run):
            header = ["[soil] from the soil explorer (trackcalc.ui.soil_widgets): merge it "
                      "into the [soil] table of a case file (docs/case-file.md)"]
            text = soil_toml(soil, comments, header)
        return text

    def _figures(self):
        return [self._live]

    def _build_figure(self):
        sink, shear = self.curves()
        self._live = LiveFigure((10.0, 4.0), "soil")
        self.figure = self._live.figure
        axes = [self.figure.add_subplot(1, 2, k) for k in (1, 2)]
        # fixed margins, not a layout engine, which would be recomputed on every redraw
        self.figure.subplots_adjust(left=0.07, right=0.985, bottom=0.12, top=0.92, wspace=0.22)
        self.axes = tuple(axes)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        self.sinkage_lines, self.shear_lines = {}, {}
        ax = axes[0]
        for i, b in enumerate(self.widths):
            colour = colours[i % len(colours)]
            if self.sinkage_records is not None:
                sel = self.sinkage_records.width == b
                ax.plot(1e3 * self.sinkage_records.sinkage[sel],
                        self.sinkage_records.pressure[sel] / 1e3, "o", ms=3, color=colour)
            (self.sinkage_lines[b],) = ax.plot(1e3 * self.z, sink[b] / 1e3, color=colour,
                                               label=f"b = {1e3 * b:g} mm")
        ax.set(xlabel="sinkage z [mm]", ylabel="pressure p [kPa]",
               title="Bekker, eq. 2.1")
        ax.legend(fontsize=8, loc="upper left")
        ax = axes[1]
        for i, p in enumerate(self.pressures):
            colour = colours[i % len(colours)]
            if self.shear_records is not None:
                sel = self.shear_records.normal_pressure == p
                ax.plot(1e3 * self.shear_records.displacement[sel],
                        self.shear_records.shear_stress[sel] / 1e3, "o", ms=3, color=colour)
            (self.shear_lines[p],) = ax.plot(1e3 * self.j, shear[p] / 1e3, color=colour,
                                             label=f"p = {p / 1e3:g} kPa")
        eq = "eqs. 4.1, 4.2" if self.surface == "rubber" else "eqs. 2.6, 2.11"
        ax.set(xlabel="displacement j [mm]", ylabel="shear stress τ [kPa]",
               title=f"{self.surface} on soil, {eq}")
        ax.legend(fontsize=8, loc="lower right")
        self._view = self._live.view
        self._live.start([*self.sinkage_lines.values(), *self.shear_lines.values()])

    def _set_error(self, exc, unexpected=False) -> None:
        what = f"unexpected {type(exc).__name__}: {exc}" if unexpected else str(exc)
        self._show_error(what)
        self.status.value = (f"<span style='color:#b00'><b>Not updated</b>: "
                             f"{html.escape(what)}</span><br>The plots still show the "
                             "last valid setting.")

    def _set_status(self, rmse=None) -> None:
        rmse = self.rmse() if rmse is None else rmse
        parts = []
        if np.isfinite(rmse[0]):
            parts.append(f"pressure–sinkage {rmse[0] / 1e3:.3f} kPa")
        if np.isfinite(rmse[1]):
            parts.append(f"shear {rmse[1] / 1e3:.3f} kPa")
        text = ("✓ RMSE of the curves against the records: " + "; ".join(parts)
                if parts else "✓ (no records to compare with)")
        moved = self._moves()
        text += (". Starting values." if not moved else ". Changed: " + "; ".join(
            f"{label} {a} → {b}{unit}" for _key, label, a, b, unit in moved) + ".")
        for c in self.controls.values():
            if c.note:
                text += f"<br><span style='color:#a60'>⚠ {html.escape(c.note)}</span>"
        self.status.value = text
        self._clear_error()
