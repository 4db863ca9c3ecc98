# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Site data as depth series in SI units: a CSV table, or an AGS4 file (python-ags4).

CSV: a header row naming each column with its unit, ``depth (m)``, ``depth [m]`` or
``depth_m``; a strength column (``strength``, ``s_u``, ``su``, ``cu``) in Pa, kPa or MPa;
optionally a density column (``density``, ``rho``, ``bulk_density``) in kg/m3, t/m3,
Mg/m3 or g/cm3, or a unit weight (``unit_weight``, ``gamma``) in kN/m3 (rho = gamma/g).

AGS4 (the geotechnical data transfer format): for the CPT (group SCPT, depth SCPT_DPTH),
s_u = (q_t - sigma_v0) / N_kt with q_t = SCPT_QT, or qc + (1 - a) u2 from SCPT_RES,
SCPT_PWP2 and the cone area ratio SCPG_CAR, or qc alone (said in the notes); sigma_v0 =
g * integral of the density (SCPT_BDEN where given, else the density the caller
passes) from the mudline, plus rho_w g (water depth) for readings not zeroed at the
seabed. Direct strength records: in-situ vane IVAN_IVAN at IVAN_DPTH and triaxial
TRIT_CU at SPEC_DPTH (kPa).
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

G = 9.81  # m/s^2, for unit weights and the overburden


class SiteDataError(ValueError):
    """Site data that cannot be read or converted (message is one line)."""


@dataclass
class SiteSeries:
    """Depth (m, increasing), strength (Pa) and optionally density (kg/m^3) samples."""

    depth: np.ndarray
    strength: np.ndarray
    density: np.ndarray | None
    source: str
    notes: list = field(default_factory=list)


_STRENGTH = {"pa": 1.0, "kpa": 1e3, "mpa": 1e6, "kn/m2": 1e3, "kn/m^2": 1e3}
_DENSITY = {"kg/m3": 1.0, "kg/m^3": 1.0, "kg_m3": 1.0, "t/m3": 1e3, "t/m^3": 1e3,
            "mg/m3": 1e3, "mg/m^3": 1e3, "g/cm3": 1e3, "g/cm^3": 1e3}
_WEIGHT = {"kn/m3": 1e3 / G, "kn/m^3": 1e3 / G, "kn_m3": 1e3 / G}
_DEPTH = {"m": 1.0, "cm": 0.01}
_NAMES = {"depth": ("depth",), "strength": ("strength", "s_u", "su", "cu"),
          "density": ("density", "rho", "bulk_density"), "weight": ("unit_weight", "gamma")}


def _split_header(text: str, column: int) -> tuple[str, str]:
    """('name', 'unit') of a CSV header cell; SiteDataError without a unit."""
    cell = text.strip()
    match = re.fullmatch(r"(.+?)\s*[\[(]\s*([^\])]+?)\s*[\])]", cell)
    if match:
        return match.group(1).strip().lower().replace(" ", "_"), match.group(2).lower()
    lowered = cell.lower()
    for units in (_DEPTH, _STRENGTH, _DENSITY, _WEIGHT):
        for unit in sorted(units, key=len, reverse=True):
            suffix = "_" + unit.replace("/", "_").replace("^", "")
            if lowered.endswith(suffix):
                return lowered[:-len(suffix)], unit
    if _kind(lowered.replace(" ", "_")) is None:
        return lowered, ""  # another column (a remark): ignored, needs no unit
    raise SiteDataError(f"CSV column {column + 1} {cell!r}: no unit in the header (write "
                        "e.g. 'depth (m)', 'strength (kPa)', 'density (kg/m3)')")


def _kind(name: str) -> str | None:
    for kind, names in _NAMES.items():
        if name in names:
            return kind
    return None


def read_csv(path: str | Path) -> SiteSeries:
    """Return a CSV table (see the module doc) as a SiteSeries."""
    path = Path(path)
    try:
        rows = list(csv.reader(path.read_text(encoding="utf-8-sig").splitlines()))
    except OSError as exc:
        raise SiteDataError(f"{path}: cannot read ({exc.strerror})") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if len(rows) < 2:
        raise SiteDataError(f"{path}: needs a header row and at least one data row")
    columns: dict[str, tuple[int, float]] = {}
    for i, cell in enumerate(rows[0]):
        name, unit = _split_header(cell, i)
        kind = _kind(name)
        table = {"depth": _DEPTH, "strength": _STRENGTH, "density": _DENSITY,
                 "weight": _WEIGHT}.get(kind)
        if table is None:
            continue  # another column (e.g. a remark): ignored
        if unit not in table:
            raise SiteDataError(f"{path}: column {cell.strip()!r}: unit {unit!r} not one of "
                                f"{', '.join(table)}")
        columns[kind] = (i, table[unit])
    for needed in ("depth", "strength"):
        if needed not in columns:
            raise SiteDataError(f"{path}: no {needed} column (header names: "
                                f"{', '.join(_NAMES[needed])}, with a unit)")
    values = {kind: [] for kind in columns}
    for line, row in enumerate(rows[1:], 2):
        for kind, (i, factor) in columns.items():
            try:
                number = float(row[i])
            except (IndexError, ValueError):
                raise SiteDataError(f"{path}: line {line}: {kind} "
                                    f"{row[i] if i < len(row) else ''!r} is not a number") \
                    from None
            if not math.isfinite(number):
                raise SiteDataError(f"{path}: line {line}: {kind} {number!r} is not finite")
            values[kind].append(number * factor)
    density = values.get("density", values.get("weight"))
    return SiteSeries(np.array(values["depth"]), np.array(values["strength"]),
                      None if density is None else np.array(density), str(path))


def _ags4_tables(path: Path) -> dict:
    from python_ags4 import AGS4
    try:
        tables, _ = AGS4.AGS4_to_dataframe(str(path))
    except FileNotFoundError:
        raise SiteDataError(f"{path}: cannot read (no such file)") from None
    except Exception as exc:  # the reader's own errors: not an AGS4 file
        raise SiteDataError(f"{path}: not a readable AGS4 file ({exc})") from None
    return {name: AGS4.convert_to_numeric(df) for name, df in tables.items()}


def _location(df, location: str | None, group: str, path: Path):
    ids = sorted(set(df["LOCA_ID"].astype(str))) if "LOCA_ID" in df else []
    if location is None:
        if len(ids) > 1:
            raise SiteDataError(f"{path}: {group} has several locations ({', '.join(ids)});"
                                " choose one with --location")
        return df
    if location not in ids:
        raise SiteDataError(f"{path}: {group} has no location {location!r} "
                            f"(has {', '.join(ids) or 'none'})")
    return df[df["LOCA_ID"].astype(str) == location]


def _column(df, name):
    return np.asarray(df[name], float) if name in df else None


def read_ags4_cpt(path: str | Path, n_kt: float, density: float | None = None,
                  location: str | None = None, water_depth: float = 0.0,
                  water_density: float = 1025.0) -> SiteSeries:
    """s_u from the CPT records (group SCPT) of an AGS4 file, see the module doc."""
    path = Path(path)
    if not (math.isfinite(n_kt) and n_kt > 0):
        raise SiteDataError(f"--nkt = {n_kt!r}: must be a finite number > 0")
    tables = _ags4_tables(path)
    if "SCPT" not in tables or len(tables["SCPT"]) == 0:
        raise SiteDataError(f"{path}: no CPT records (group SCPT)")
    df = _location(tables["SCPT"], location, "SCPT", path).sort_values("SCPT_DPTH")
    depth = _column(df, "SCPT_DPTH")
    notes = []
    q_t = _column(df, "SCPT_QT")
    if q_t is None or np.isnan(q_t).all():
        q_c, u_2 = _column(df, "SCPT_RES"), _column(df, "SCPT_PWP2")
        if q_c is None:
            raise SiteDataError(f"{path}: SCPT has neither SCPT_QT nor SCPT_RES")
        car = None
        if "SCPG" in tables and "SCPG_CAR" in tables["SCPG"]:
            car = float(np.nanmean(_column(tables["SCPG"], "SCPG_CAR")))
        if u_2 is not None and car is not None and math.isfinite(car):
            q_t = q_c + (1.0 - car) * np.nan_to_num(u_2)
            notes.append(f"q_t = q_c + (1 - {car:g}) u2 (SCPG_CAR)")
        else:
            q_t = q_c
            notes.append("q_t taken as q_c (no SCPT_QT, no u2 with a cone area ratio)")
    q_t = q_t * 1e6  # MPa -> Pa
    rho = _column(df, "SCPT_BDEN")
    if rho is not None and not np.isnan(rho).all():
        rho = rho * 1e3  # Mg/m3 -> kg/m3
        if np.isnan(rho).any():
            raise SiteDataError(f"{path}: SCPT_BDEN is missing on some records")
        notes.append("sigma_v0 from SCPT_BDEN")
        measured = True
    elif density is not None:
        rho = np.full(depth.size, float(density))
        notes.append(f"sigma_v0 from a constant density {density:g} kg/m3 (--density; "
                     "no profile_density: set soil.density to it)")
        measured = False
    else:
        raise SiteDataError(f"{path}: no SCPT_BDEN: give the soil's bulk density with "
                            "--density (kg/m3) for sigma_v0")
    ok = np.isfinite(depth) & np.isfinite(q_t)
    depth, q_t, rho = depth[ok], q_t[ok], rho[ok]
    # sigma_v0 = g int_0^d rho: the first record's density up from the mudline, then the
    # trapezoidal rule between records (rho linear between them, as in the profile).
    overburden = np.concatenate(([rho[0] * depth[0]],
                                 0.5 * (rho[1:] + rho[:-1]) * np.diff(depth)))
    sigma_v0 = G * np.cumsum(overburden) + water_density * G * water_depth
    strength = (q_t - sigma_v0) / n_kt
    negative = int(np.sum(strength < 0.0))
    if negative:
        notes.append(f"{negative} records with q_t < sigma_v0 set to s_u = 0")
    notes.insert(0, f"s_u = (q_t - sigma_v0) / N_kt, N_kt = {n_kt:g}")
    return SiteSeries(depth, np.maximum(strength, 0.0), rho if measured else None,
                      f"{path} (SCPT)", notes)


def read_ags4_direct(path: str | Path, location: str | None = None) -> SiteSeries:
    """Direct strength records of an AGS4 file: vane (IVAN) and triaxial (TRIT), kPa."""
    path = Path(path)
    tables = _ags4_tables(path)
    depths, values, used = [], [], []
    for group, depth_name, value_name in (("IVAN", "IVAN_DPTH", "IVAN_IVAN"),
                                          ("TRIT", "SPEC_DPTH", "TRIT_CU")):
        if group not in tables or value_name not in tables[group]:
            continue
        df = _location(tables[group], location, group, path)
        d, v = _column(df, depth_name), _column(df, value_name)
        ok = np.isfinite(d) & np.isfinite(v)
        depths.append(d[ok])
        values.append(v[ok] * 1e3)
        used.append(f"{group} ({int(ok.sum())})")
    if not used or sum(len(d) for d in depths) == 0:
        raise SiteDataError(f"{path}: no direct strength records (IVAN_IVAN, TRIT_CU)")
    depth, strength = np.concatenate(depths), np.concatenate(values)
    # Several records at one depth: their mean.
    unique, inverse = np.unique(depth, return_inverse=True)
    mean = np.bincount(inverse, weights=strength) / np.bincount(inverse)
    return SiteSeries(unique, mean, None, f"{path} ({', '.join(used)})",
                      ["direct strength records: " + ", ".join(used)])
