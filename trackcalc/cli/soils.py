"""``trackcalc soils``: the named soils a case file can take with ``[soil] from_soil``.

``trackcalc soils [-o soils.csv]`` prints one line per named soil of
``data/terrain_values.csv`` (:func:`trackcalc.iotools.terrain.terrain_values`):
its id, name, the values ``from_soil`` fills in (n, k_c, k_phi, c, phi, in the
registry's display units) and their source; ``-o`` writes the same as CSV.

There is no ``--water-content``: each named soil is one published row at the
water content in its name, and Table 4.1's interpolation in the water content
(``[soil] table_4_1_water_content``) is of the chapter's own soil, which is not
a named soil.
"""

from __future__ import annotations

import csv
import io

from ..core.parameters import parameter
from ..iotools.atomic import OutputTransaction
from ..iotools.terrain import TABLE_4_1_SOURCE, named_soil, table_4_1_range, terrain_values
from .console import say

__all__ = ["cmd_soils", "soil_rows", "format_soils", "soils_csv_text", "SOIL_VALUES"]

#: The ``[soil]`` keys a named soil fills in, in the order they are shown.
SOIL_VALUES = ("n", "k_c", "k_phi", "c", "phi")


def soil_rows() -> list[dict]:
    """One dict per named soil: ``id``, ``name``, the :data:`SOIL_VALUES` in display units
    (registry), ``source`` and ``note``."""
    rows = []
    for t in terrain_values():
        named = named_soil(t["id"])
        row = {"id": t["id"], "name": named["name"]}
        for key in SOIL_VALUES:
            row[key] = parameter("soil", key).to_display(t[key])
        row["source"], row["note"] = t["source"], t["note"]
        rows.append(row)
    return rows


def _heading(key: str) -> str:
    """A value column's heading: the key and its display unit, ``k_c kN/m^(n+1)``."""
    unit = parameter("soil", key).display_unit
    return key if unit in ("", "-") else f"{key} {unit}"


def format_soils(rows) -> str:
    """The named soils as a plain table: id, name, n, k_c, k_phi, c, phi, source.

    Examples
    --------
    >>> print(format_soils(soil_rows()).splitlines()[0])  # doctest: +NORMALIZE_WHITESPACE
    id  name  n  k_c kN/m^(n+1)  k_phi kN/m^(n+2)  c kPa  phi deg  source
    """
    heads = ["id", "name", *(_heading(k) for k in SOIL_VALUES), "source"]
    cells = [[r["id"], r["name"], *(f"{r[k]:.6g}" for k in SOIL_VALUES), r["source"]]
             for r in rows]
    widths = [max(len(h), *(len(c[j]) for c in cells)) for j, h in enumerate(heads)]
    numeric = range(2, 2 + len(SOIL_VALUES))

    def line(items):
        return "  ".join(s.rjust(w) if j in numeric else s.ljust(w)
                         for j, (s, w) in enumerate(zip(items, widths, strict=True))).rstrip()

    out = [line(heads), line(["-" * w for w in widths])]
    out += [line(c) for c in cells]
    return "\n".join(out)


def soils_csv_text(rows) -> str:
    """The named soils as CSV: a column per key, its unit at the end of its name
    (``k_c_kN/m^(n+1)``, as in ``data/terrain_values.csv``), 15 significant digits."""
    buf = io.StringIO()
    heads = ["id", "name", *(_heading(k).replace(" ", "_") for k in SOIL_VALUES),
             "source", "note"]
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(heads)
    for r in rows:
        writer.writerow([r["id"], r["name"], *(f"{r[k]:.15g}" for k in SOIL_VALUES),
                         r["source"], r["note"]])
    return buf.getvalue()


def cmd_soils(args, outputs: OutputTransaction) -> int:
    """``trackcalc soils``: the named soils printed, and written to every ``-o``."""
    for out in args.output or []:  # before any work: a bad -o costs nothing
        outputs.add("-o", out, suffixes=(".csv",))
    rows = soil_rows()
    lo, hi = table_4_1_range()
    say(f"{len(rows)} named soils (data/terrain_values.csv): [soil] from_soil = \"<id>\" fills "
        "n, k_c, k_phi, c, phi (and name, source) where the [soil] table does not give them")
    say(format_soils(rows))
    say(f"c_a, delta and K (rubber on soil) are not in these rows: they come from a rubber "
        f"test (trackcalc fit-shear) or, for the chapter's own soil, from Table 4.1 "
        f"({TABLE_4_1_SOURCE}) with [soil] table_4_1_water_content between {lo:g} and {hi:g} "
        "(percent)")
    text = soils_csv_text(rows)
    for out in outputs:
        outputs.write(out, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    for out in outputs.commit():
        say(f"wrote {out}")
    return 0
