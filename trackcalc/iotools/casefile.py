"""Case files: TOML tables read, checked and converted to SI.

A case is four TOML tables, ``[soil]``, ``[vehicle]``, ``[track]`` and an
optional ``[run]`` (``docs/case-file.md``).  The registry
(:data:`trackcalc.core.parameters.PARAMETERS`) describes every key once; the
reader, the command line, ``trackcalc init`` and the documentation all use it.

A valid value far outside real tracks, vehicles and soils (the registry's
``typical`` range) is read, but once the whole case is valid it is reported
with a :class:`~trackcalc.core.errors.PlausibilityWarning` naming the unit
probably meant: ``[track] width = 400 m is far outside real tracks (0.1-2 m):
did you mean "400 mm"?``.

A numeric value may carry its uncertainty, ``K = { value = "25 mm", sd = "2 mm" }``
or ``K = { value = "25 mm", interval = ["21 mm", "29 mm"] }`` (a 95 % normal
interval), with correlations in a ``[correlation]`` table; they make
:attr:`Case.uncertainty <trackcalc.models.case.Case.uncertainty>`
(docs/case-file.md, "Uncertain values").
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import tomllib
import warnings
from typing import Any

import numpy as np

from ..core.errors import CaseFileError, InputError, PlausibilityWarning
from ..core.parameters import CASE_TABLES, Parameter, implausible, key_hint
from ..core.parameters import spec as table_spec
from ..core.units import to_si
from ..models.case import Case, Run, Soil, Track, Uncertainty, Vehicle, check_case, make_run
from . import terrain
from .datafiles import data_file

__all__ = ["default_case", "parse_case", "default_case_text", "unknown_key_message"]

#: The tables of a case file, in the order they are read.
_TABLES = (*CASE_TABLES, "run", "correlation")

#: z of a two-sided 95 % normal interval, Phi^-1(0.975): sd = (hi - lo) / (2 z).
Z_95 = 1.959963984540054

#: How near the middle of its interval a value must lie, relative to the bounds [-].
MIDPOINT_RTOL = 1e-9

#: The keys of an uncertain value's inline table.
_UNCERTAIN_KEYS = ("value", "sd", "interval")
_FORM = '{ value = ..., sd = ... } or { value = ..., interval = [lo, hi] }'


def _shown(v) -> str:
    """A TOML value as written, for messages: ``"2 mm"``, ``0.002``, ``["21 mm", "29 mm"]``."""
    if isinstance(v, list):
        return "[" + ", ".join(_shown(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_shown(x)}" for k, x in v.items()) + " }"
    return f'"{v}"' if isinstance(v, str) else f"{v!r}"


def _inline(spec_u: dict) -> str:
    """An uncertain value's inline table as written, for messages."""
    return _shown(spec_u)


def _number_parameter(p: Parameter, label: str, spec_u: dict) -> Parameter:
    """The registry entry of a key that may carry an uncertainty (the tilt as an angle)."""
    why = None
    if p.kind == "choice":
        why = f"a choice of {', '.join(p.choices)}"
    elif p.kind == "str":
        why = "text"
    elif p.kind == "int":
        why = "a whole number (a count)"
    elif p.key == "table_4_1_water_content":
        why = ("only chooses the Table 4.1 values c_a, delta, c, phi, read once: give their "
               "uncertainty instead")
    if why:
        raise CaseFileError(f"{label} = {_inline(spec_u)}: only a numeric value can carry an "
                            f"uncertainty (sd, interval); {p.key} is {why}")
    return dataclasses.replace(p, kind="angle") if p.kind == "tilt" else p


def _split_uncertain(data: dict, table: str, where: str) -> tuple[dict, dict]:
    """Plain values for the reader, and each uncertain value's inline table, checked in form.

    A value left out of an interval's table is put in as None, to be filled
    with the interval's middle once ``n`` is known (:func:`_uncertain_values`).
    """
    plain, uncertain = dict(data), {}
    spec = table_spec(table)
    for key, v in data.items():
        if not isinstance(v, dict) or key not in spec:
            continue
        label = f"{where}[{table}] {key}"
        _number_parameter(spec[key], label, v)
        unknown = [k for k in v if k not in _UNCERTAIN_KEYS]
        if unknown:
            near = difflib.get_close_matches(str(unknown[0]).lower(), _UNCERTAIN_KEYS, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise CaseFileError(f"{label} = {_inline(v)}: unknown key {unknown[0]!r}{hint}; an "
                                f"uncertain value is {_FORM}")
        if ("sd" in v) == ("interval" in v):
            raise CaseFileError(f"{label} = {_inline(v)}: give sd or interval"
                                f"{', not both' if 'sd' in v else ''}: {_FORM}")
        if "sd" in v and "value" not in v:
            raise CaseFileError(f"{label} = {_inline(v)}: missing value; {_FORM}")
        if "interval" in v and (not isinstance(v["interval"], list) or len(v["interval"]) != 2):
            raise CaseFileError(f"{label} interval = {_shown(v['interval'])} must be two values "
                                "[lo, hi], a 95 % interval, e.g. [\"21 mm\", \"29 mm\"]")
        uncertain[key] = v
        plain[key] = v.get("value")
    return plain, uncertain


def _uncertain_values(uncertain: dict, table: str, plain: dict, where: str,
                      n: float | None) -> dict[str, float]:
    """The standard deviation of each uncertain value, SI; the middle of each interval
    put into ``plain`` where the value is left out."""
    spec = table_spec(table)
    sds = {}
    for key, v in uncertain.items():
        p = _number_parameter(spec[key], f"[{table}] {key}", v)
        label = f"[{table}] {key}"
        unit = p.si_unit if p.si_unit not in ("", "-") else "the unit of the value"

        def number(x, what, p=p, label=label, unit=unit):
            if isinstance(x, bool) or not isinstance(x, (str, numbers.Real)):
                raise CaseFileError(f"{where}{label} {what} = {x!r} must be a number or a "
                                    f"quantity string in {unit}")
            try:
                val = p.to_number(x, f"{label} {what}", n=n)
            except InputError as exc:
                raise CaseFileError(f"{where}{exc}") from None
            if not math.isfinite(val):
                raise CaseFileError(f"{where}{label} {what} = {x!r} is not finite")
            return val

        if "sd" in v:
            sd = number(v["sd"], "sd")
            if sd < 0:
                raise CaseFileError(f"{where}{label} sd = {_shown(v['sd'])} is "
                                    f"negative: a standard deviation is >= 0 ({unit}; 0: known "
                                    "exactly)")
        else:
            lo, hi = (number(x, f"interval[{i}]") for i, x in enumerate(v["interval"]))
            if not lo < hi:
                raise CaseFileError(f"{where}{label} interval = {_shown(v['interval'])}: the lower "
                                    f"bound must be below the upper ({lo:g} >= {hi:g} {unit})")
            sd = (hi - lo) / (2.0 * Z_95)
            mid = 0.5 * (lo + hi)
            if "value" not in v:
                plain[key] = mid
            else:
                value = number(v["value"], "value")
                if abs(value - mid) > MIDPOINT_RTOL * max(abs(lo), abs(hi)):
                    raise CaseFileError(
                        f"{where}{label} = {_inline(v)}: the value must lie at the middle of "
                        f"its 95 % normal interval, {mid:.12g} {unit} (within {MIDPOINT_RTOL:g} "
                        "relative); leave the value out to take the middle")
        sds[key] = sd
    return sds


def _read_table(raw: dict, table: str, where: str,
                notes: list[str] | None = None,
                sds: dict | None = None) -> dict[str, Any]:
    """The keys of one table, converted and checked; plausibility warnings go to ``notes``,
    the standard deviations of uncertain values to ``sds`` (``{"table.key": sd}``)."""
    spec = table_spec(table)
    data = raw.get(table)
    if data is None:
        raise CaseFileError(f"{where}missing table [{table}]")
    if not isinstance(data, dict):
        raise CaseFileError(f"{where}[{table}] must be a table")
    unknown = sorted(set(data) - set(spec))
    if unknown:
        raise CaseFileError(f"{where}{unknown_key_message(table, unknown[0])}")
    given = set(data)  # only the user's own values are judged, not those filled in
    data, uncertain = _split_uncertain(data, table, where)
    if "n" in uncertain:  # the units of k_c, k_phi (and their sd) need n first
        _uncertain_values({"n": uncertain["n"]}, table, data, where, None)
    if table == "soil":
        data = _fill_soil(data, where)  # a value given, uncertain or not, wins
    n = None
    if table == "soil" and "n" in data:
        try:
            n = to_si(data["n"], "dimensionless", "[soil] n")
        except InputError as exc:
            raise CaseFileError(f"{where}{exc}") from None
    table_sds = _uncertain_values(uncertain, table, data, where, n)
    if sds is not None:
        sds.update({f"{table}.{k}": v for k, v in table_sds.items()})
    out: dict[str, Any] = {}
    for key, p in spec.items():
        if key not in data:
            if p.required:
                raise CaseFileError(f"{where}missing key [{table}] {key} ({p.description}, "
                                    f"{p.unit})")
            if not p.optional:
                out[key] = None if (p.kind == "tilt" and p.default == "auto") else p.default
            continue
        try:
            out[key] = p.convert(data[key], f"[{table}] {key}", n=n)
        except InputError as exc:
            raise CaseFileError(f"{where}{exc}") from None
        if key in uncertain and out[key] is None:  # tilt = { value = "auto", ... }
            raise CaseFileError(f"{where}[{table}] {key} = {_inline(uncertain[key])}: an "
                                "automatic tilt has no uncertainty; give a fixed angle")
        if notes is not None and key in given:
            note = implausible(p, data[key], out[key], f"[{table}] {key}")
            if note:
                notes.append(f"{where}{note}")
    return out


def _fill_soil(data: dict, where: str) -> dict:
    """Fill ``[soil]`` keys not given from ``from_soil`` and ``table_4_1_water_content``.

    Keys given in the table win; then Table 4.1 (c_a, delta, c, phi, all of
    the one soil the chapter measured); then the named soil (n, k_c, k_phi,
    c, phi).  ``name`` and ``source`` say where the filled values come from.
    """
    named = table = None
    soil_id = data.get("from_soil", "")
    if not isinstance(soil_id, str):
        raise CaseFileError(f"{where}[soil] from_soil = {soil_id!r} must be a string")
    if soil_id:
        try:
            named = terrain.named_soil(soil_id)
        except InputError as exc:
            raise CaseFileError(f"{where}[soil] from_soil = {soil_id!r}: {exc}") from None
    if "table_4_1_water_content" in data:
        label = f"{where}[soil] table_4_1_water_content"
        v = data["table_4_1_water_content"]
        try:  # in percent, not yet checked: out of Table 4.1's range is said below
            w = table_spec("soil")["table_4_1_water_content"].to_number(
                v, "[soil] table_4_1_water_content")
        except InputError as exc:
            raise CaseFileError(f"{where}{exc}") from None
        try:
            table = terrain.table_4_1_at(w)
        except InputError:
            lo, hi = terrain.table_4_1_range()
            hint = " (a bare number is in percent)" if 0 < w < 1 else ""
            raise CaseFileError(
                f"{label} = {w:g} % is outside the measured range of Table 4.1, "
                f"{lo:g}-{hi:g} %{hint}: it is interpolated, never extrapolated") from None
    if named is None and table is None:
        return data
    filled = dict(named or {})
    if table is not None:
        w_text = f"{w:g} % water content"
        filled.update(table)
        filled["table_4_1_water_content"] = w
        t_source = f"c_a, delta, c, phi: {terrain.TABLE_4_1_SOURCE}, interpolated at {w_text}"
        if named is None:
            filled["name"] = f"Table 4.1 soil, {w_text}"
            filled["source"] = t_source
        else:
            filled["name"] = f"{named['name']}; friction of Table 4.1 at {w_text}"
            filled["source"] = f"{t_source}. {named['source'].replace(', c, phi:', ':')}"
    out = dict(filled)
    out.update(data)
    if table is not None:
        out["table_4_1_water_content"] = w
    return out


#: The keys of ``[run]`` and of its ``slip`` table.
_RUN_KEYS = ("models", "slip")
_SLIP_KEYS = ("start", "stop", "num")


def unknown_key_message(table: str, key: str, known=None) -> str:
    """The message of a key that ``[table]`` does not have: what it most likely meant.

    Parameters
    ----------
    table : str
        ``"soil"``, ``"vehicle"``, ``"track"`` or ``"run"`` [-]
    key : str
        the key as written; ``"slip.x"`` for a key of ``[run] slip`` [-]
    known : sequence of str, optional
        the table's keys; default the registry's [-]

    Returns
    -------
    str
        ``unknown key [table] key``, then the key probably meant
        (:func:`~trackcalc.core.parameters.key_hint`) and the known keys; for a
        key of another table, only where it belongs [-]

    Examples
    --------
    >>> unknown_key_message("soil", "weight")
    'unknown key [soil] weight: weight belongs in [vehicle]'
    >>> unknown_key_message("run", "model", ("models", "slip"))
    'unknown key [run] model; did you mean models? (known keys: models, slip)'
    """
    own = table_spec(table) if known is None else known
    if key.startswith("slip.") and table == "run":
        hint = key_hint("run", key[5:], own, spell=lambda t, k: f"slip.{k}")
        if not hint.startswith("did you mean slip."):
            hint = ""
        listed = f"known keys of [run] slip: {', '.join(own)}"
    else:
        hint = key_hint(table, key, own)
        listed = f"known keys: {', '.join(own)}"
    if "belongs in" in hint:
        return f"unknown key [{table}] {key}: {hint}"
    if hint:
        return f"unknown key [{table}] {key}; {hint} ({listed})"
    return f"unknown key [{table}] {key}; {listed}"


def _unknown_table_message(name: str, value) -> str:
    """The message of a table (or a top-level key) that a case file does not have."""
    for t in CASE_TABLES:  # a key written above every table line
        if not isinstance(value, dict) and name in table_spec(t):
            return (f"{name} = {_shown(value)} stands above every table line: it is a key of "
                    f"[{t}]; move it below the [{t}] line")
    near = difflib.get_close_matches(str(name).lower(), _TABLES, n=1)
    hint = f"; did you mean [{near[0]}]?" if near else ""
    return f"unknown table [{name}]{hint} (known tables: {', '.join(_TABLES)})"


def _read_run(raw: dict, where: str) -> Run:
    data = raw.get("run", {})
    if not isinstance(data, dict):
        raise CaseFileError(f"{where}[run] must be a table")
    unknown = sorted(set(data) - {"models", "slip"})
    if unknown:
        raise CaseFileError(f"{where}{unknown_key_message('run', unknown[0], _RUN_KEYS)}")
    models = data.get("models", list(Run.models))
    if isinstance(models, str):
        models = [m.strip() for m in models.split(",")]
    if not isinstance(models, list) or not models or not all(isinstance(m, str) for m in models):
        raise CaseFileError(f"{where}[run] models = {models!r} must be a list of model names")
    slip = data.get("slip", {})
    if not isinstance(slip, dict):
        raise CaseFileError(f"{where}[run] slip must be a table {{start, stop, num}}")
    unknown = sorted(set(slip) - set(_SLIP_KEYS))
    if unknown:
        msg = unknown_key_message("run", f"slip.{unknown[0]}", _SLIP_KEYS)
        raise CaseFileError(f"{where}{msg}")
    start = slip.get("start", Run.slip_start)
    stop = slip.get("stop", Run.slip_stop)
    num = slip.get("num", Run.slip_num)
    try:
        return make_run(models, start, stop, num, where=where)
    except InputError as exc:
        raise CaseFileError(str(exc)) from None


def _correlation(raw: dict, sds: dict, where: str) -> Uncertainty | None:
    """The case's :class:`Uncertainty` from the standard deviations and ``[correlation]``.

    Names in the order of the registry (soil, vehicle, track); identity
    correlation where ``[correlation]`` says nothing; None without any sd.
    """
    data = raw.get("correlation", {})
    if not isinstance(data, dict):
        raise CaseFileError(f'{where}[correlation] must be a table: "soil.c_a, soil.delta" = '
                            "-0.93")
    names = [f"{t}.{p.key}" for t in ("soil", "vehicle", "track") for p in table_spec(t).values()
             if f"{t}.{p.key}" in sds]
    index = {name: i for i, name in enumerate(names)}
    rho = np.eye(len(names))
    seen = {}
    with_sd = ", ".join(names) or "none"
    for pair, value in data.items():
        label = f'{where}[correlation] "{pair}"'
        parts = [x.strip() for x in pair.split(",")]
        if len(parts) != 2 or not all(parts):
            hint = ""
            if any(pair in table_spec(t) for t in ("soil", "vehicle", "track")):
                hint = (f"; {pair} looks like a key of another table, written below "
                        "[correlation]: move it above the [correlation] line")
            raise CaseFileError(f'{label} must name two keys, "table.key, table.key" (e.g. '
                                f'"soil.c_a, soil.delta"){hint}')
        for name in parts:
            if name not in index:
                raise CaseFileError(f"{label} = {value!r}: {name} has no sd; a correlation "
                                    f"needs two keys with an sd or interval (keys with one: "
                                    f"{with_sd})")
        a, b = parts
        if a == b:
            raise CaseFileError(f"{label} = {value!r}: a key's correlation with itself is 1; "
                                "name two different keys")
        key = frozenset(parts)
        if key in seen:
            raise CaseFileError(f'{label} = {value!r}: the pair is given twice (also as '
                                f'"{seen[key]}"); give each pair once')
        seen[key] = pair
        if (isinstance(value, bool) or not isinstance(value, (int, float))
                or not math.isfinite(value)):
            raise CaseFileError(f"{label} = {value!r} must be a number in [-1, 1]")
        if abs(value) > 1:
            raise CaseFileError(f"{label} = {value!r} is outside the valid range [-1, 1]")
        rho[index[a], index[b]] = rho[index[b], index[a]] = float(value)
    if not names:
        return None
    w, v = np.linalg.eigh(rho)
    if w[0] < -1e-10:
        involved = {names[i] for i in np.flatnonzero(np.abs(v[:, 0]) > 0.05)}
        given = [f'"{p}" = {data[p]!r}' for p in data
                 if {x.strip() for x in p.split(",")} <= involved] or [
                 f'"{p}" = {data[p]!r}' for p in data]
        raise CaseFileError(f"{where}[correlation]: {', '.join(given)} are not possible together "
                            f"(the correlation matrix is not positive semi-definite: smallest "
                            f"eigenvalue {w[0]:.3g}); make them weaker")
    return Uncertainty(tuple(names), tuple(float(sds[n]) for n in names),
                       tuple(tuple(float(x) for x in row) for row in rho))


def parse_case(raw: dict, origin: str = "<dict>") -> Case:
    """Build a checked :class:`Case` from case-file tables (as ``tomllib`` returns them).

    Raises
    ------
    CaseFileError
        naming the key, its value and the valid range.

    Warns
    -----
    PlausibilityWarning
        for each valid value far outside real tracks, vehicles and soils
        (the registry's ``typical`` ranges), naming the unit probably meant.
    """
    where = "" if origin.startswith("<") else f"{origin}: "
    if not isinstance(raw, dict):
        raise CaseFileError(f"{where}a case must be a table of tables")
    unknown = sorted(set(raw) - set(_TABLES))
    if unknown:
        raise CaseFileError(f"{where}{_unknown_table_message(unknown[0], raw[unknown[0]])}")
    notes: list[str] = []
    sds: dict[str, float] = {}
    soil = Soil(**_read_table(raw, "soil", where, notes, sds))
    vehicle = Vehicle(**_read_table(raw, "vehicle", where, notes, sds))
    track = Track(**_read_table(raw, "track", where, notes, sds))
    run = _read_run(raw, where)
    uncertainty = _correlation(raw, sds, where)
    try:  # cross-checks between tables
        check_case(soil, vehicle, track)
    except InputError as exc:
        raise CaseFileError(f"{where}{exc}") from None
    for note in notes:  # a valid case only: an error is reported alone
        warnings.warn(PlausibilityWarning(note), stacklevel=2)
    return Case(soil=soil, vehicle=vehicle, track=track, run=run, origin=origin,
                uncertainty=uncertainty)


def default_case_text() -> str:
    """The built-in default case as a commented TOML file."""
    return data_file("default_case.toml").read_text("utf-8")


def default_case() -> Case:
    """The built-in default case (``trackcalc init`` writes it out with comments).

    Examples
    --------
    >>> c = default_case()
    >>> c.track_load, c.track.width, c.soil.k_phi
    (12000.0, 0.4, 1515040.0)
    """
    return parse_case(tomllib.loads(default_case_text()), origin="<built-in default>")
