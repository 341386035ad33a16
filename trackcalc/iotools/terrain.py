"""Published soil values: named terrains and the chapter's Table 4.1.

- ``terrain_values.csv``: published Bekker and Mohr–Coulomb values of named
  terrains (Wong 2008, Table 2.3, and two lunar soils), one row a soil, each
  with its source; :func:`list_soils` and :func:`named_soil` read it.
- ``table_4_1.csv``: the chapter's Table 4.1 (Yu 1996), soil shear and
  soil–rubber friction at three water contents, with the ratio of their
  coefficients of friction (:func:`friction_ratio`) computed once as it is
  read; :func:`table_4_1_at` interpolates it inside the measured range.
"""

from __future__ import annotations

import difflib
import functools

import numpy as np

from ..core.errors import InputError, check_finite
from ..core.units import to_si
from ..equations.soil import mohr_coulomb_shear_strength, rubber_friction_limit
from .datafiles import data_file
from .records import read_csv

__all__ = ["TABLE_4_1_SOURCE", "terrain_values", "list_soils", "named_soil", "table_4_1",
           "table_4_1_range", "table_4_1_at", "friction_ratio"]

#: Where Table 4.1 comes from.
TABLE_4_1_SOURCE = "thesis Table 4.1 (Yu 1996)"

# ---------------------------------------------------------------------------
# published values


def _reference_rows(name):
    p, _, header, rows, _ = read_csv(data_file(name))
    return p, header, [dict(zip(header[1], cells, strict=True)) | {"_line": line}
                       for line, cells in rows]


@functools.lru_cache(maxsize=1)
def _terrains():
    path, _, rows = _reference_rows("terrain")
    out = {}
    for r in rows:
        where = f"{path}, line {r['_line']}"
        n = to_si(r["n"], "dimensionless", f"{where}, column n")
        out[r["id"]] = {
            "id": r["id"],
            "terrain": r["terrain"],
            "water_content": float(r["water_content_pct"]) if r["water_content_pct"] else None,
            "n": n,
            "k_c": to_si(f"{r['k_c_kN/m^(n+1)']} kN/m^(n+1)", "bekker_kc",
                         f"{where}, column k_c", n=n),
            "k_phi": to_si(f"{r['k_phi_kN/m^(n+2)']} kN/m^(n+2)", "bekker_kphi",
                           f"{where}, column k_phi", n=n),
            "c": to_si(f"{r['c_kPa']} kPa", "pressure", f"{where}, column c"),
            "phi": to_si(r["phi_deg"], "angle", f"{where}, column phi"),
            "K_shear": float(r["K_shear_m"]) if r["K_shear_m"] else None,
            "source": r["source"],
            "note": r["note"],
        }
    return out


def terrain_values() -> list[dict]:
    """Every row of ``terrain_values.csv``, converted to SI (angles in degrees).

    Returns
    -------
    list of dict
        keys ``id``, ``terrain``, ``water_content`` [%] or None, ``n`` [-],
        ``k_c`` [N/m^(n+1)], ``k_phi`` [N/m^(n+2)], ``c`` [Pa], ``phi``
        [deg], ``K_shear`` (soil on soil, eq. 2.6) [m] or None, ``source``,
        ``note``
    """
    return [dict(v) for v in _terrains().values()]


def list_soils() -> list[str]:
    """Ids of the named soils a case file can take with ``[soil] from_soil``.

    Examples
    --------
    >>> "wong-sandy-loam-lll-15" in list_soils()
    True
    """
    return list(_terrains())


def named_soil(soil_id: str) -> dict:
    """The case-file ``[soil]`` keys that a named soil gives, SI (angles in degrees).

    Parameters
    ----------
    soil_id : str
        one of :func:`list_soils` [-]

    Returns
    -------
    dict
        ``name``, ``source``, ``n`` [-], ``k_c`` [N/m^(n+1)], ``k_phi``
        [N/m^(n+2)], ``c`` [Pa], ``phi`` [deg].  Not the rubber's ``c_a``,
        ``delta``, ``K``, which no terrain table gives.

    Raises
    ------
    InputError
        for an unknown id (with the nearest ids).

    Examples
    --------
    >>> s = named_soil("wong-sandy-loam-lll-15")
    >>> s["n"], round(s["k_c"], 6), round(s["k_phi"], 6), s["c"], s["phi"]
    (0.7, 5270.0, 1515040.0, 1720.0, 29.0)
    """
    terrains = _terrains()
    if soil_id not in terrains:
        near = difflib.get_close_matches(str(soil_id), list(terrains), n=3)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise InputError(f"no named soil {soil_id!r} in trackcalc/data/terrain_values.csv"
                         f"{hint} (see `trackcalc soils`, which lists the {len(terrains)}; in "
                         "Python trackcalc.iotools.terrain.list_soils())")
    t = terrains[soil_id]
    wc = f" {t['water_content']:g} %" if t["water_content"] is not None else ""
    source = f"n, k_c, k_phi, c, phi: {t['source']} ({soil_id})"
    if t["note"]:
        source += f"; {t['note']}"
    return {"name": f"{t['terrain']}{wc}", "source": source, "n": t["n"], "k_c": t["k_c"],
            "k_phi": t["k_phi"], "c": t["c"], "phi": t["phi"]}


def friction_ratio(delta, phi):
    r"""tan δ/tan φ: the coefficient of soil–rubber friction over the soil's own (Table 4.1).

    Parameters
    ----------
    delta : array_like
        soil–rubber friction angle [deg]
    phi : array_like
        angle of internal friction of the soil [deg]

    Returns
    -------
    ndarray
        :math:`\tan\delta/\tan\phi` [-]

    Notes
    -----
    The ratio of the pressure terms of the two Coulomb lines at the same
    pressure with no adhesion or cohesion:
    :func:`~trackcalc.equations.soil.rubber_friction_limit` (eq. 4.1) over
    :func:`~trackcalc.equations.soil.mohr_coulomb_shear_strength` (eq. 2.11),
    the two coefficients of friction the chapter compares (0.84–0.95 in
    Table 4.1).

    Examples
    --------
    >>> round(float(friction_ratio(29.9, 31.1)), 3)
    0.953
    """
    return rubber_friction_limit(1.0, 0.0, delta) / mohr_coulomb_shear_strength(1.0, 0.0, phi)


@functools.lru_cache(maxsize=1)
def _table_4_1():
    _, _, rows = _reference_rows("table-4.1")
    cols = {"water_content": ("water_content_pct", 1.0), "phi": ("phi_deg", 1.0),
            "c": ("c_kPa", 1e3), "delta": ("delta_deg", 1.0), "c_a": ("c_a_kPa", 1e3)}
    table = {k: np.array([float(r[name]) * f for r in rows]) for k, (name, f) in cols.items()}
    table["friction_ratio"] = friction_ratio(table["delta"], table["phi"])
    return table


def table_4_1() -> dict:
    """The chapter's Table 4.1 (Yu 1996), SI (angles in degrees).

    Returns
    -------
    dict of ndarray
        ``water_content`` (dry basis) [%], ``phi`` [deg], ``c`` [Pa] (soil
        shear, steel grousers), ``delta`` [deg], ``c_a`` [Pa] (soil–rubber
        friction), ``friction_ratio`` (tan δ/tan φ, :func:`friction_ratio`)
        [-]

    Examples
    --------
    >>> t = table_4_1()
    >>> t["water_content"].tolist(), t["c_a"].tolist()
    ([10.9, 21.6, 35.3], [1550.0, 2690.0, 2490.0])
    """
    return {k: v.copy() for k, v in _table_4_1().items()}


def table_4_1_range() -> tuple[float, float]:
    """Lowest and highest water content of Table 4.1 [%]."""
    w = _table_4_1()["water_content"]
    return float(w.min()), float(w.max())


def table_4_1_at(water_content) -> dict:
    """Soil shear and soil–rubber friction of Table 4.1 at a water content, interpolated.

    Parameters
    ----------
    water_content : array_like
        water content on a dry basis, inside the measured range 10.9–35.3 [%]

    Returns
    -------
    dict
        ``c_a`` [Pa], ``delta`` [deg], ``c`` [Pa], ``phi`` [deg], linear in
        the water content between the measured ones (``np.interp``)

    Raises
    ------
    InputError
        for a water content outside the measured range: the table is not
        extrapolated.

    Examples
    --------
    >>> t = table_4_1_at(21.6)
    >>> t["c_a"], t["delta"]
    (2690.0, 29.9)
    >>> round(float(table_4_1_at(25.0)["c_a"]), 3)
    2640.365
    """
    t = _table_4_1()
    w = check_finite("water_content", water_content)
    lo, hi = table_4_1_range()
    if np.any((w < lo) | (w > hi)):
        bad = w[(w < lo) | (w > hi)].flat[0] if w.ndim else float(w)
        raise InputError(f"water content {bad:g} % is outside the measured range of Table 4.1, "
                         f"{lo:g}-{hi:g} % (it is interpolated, never extrapolated)")
    out = {}
    for key in ("c_a", "delta", "c", "phi"):
        v = np.interp(w, t["water_content"], t[key])
        out[key] = float(v) if np.ndim(v) == 0 else v
    return out


