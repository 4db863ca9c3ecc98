# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
A CSV table of site data: a header row naming each column with its unit.

``depth (m)``, ``depth [m]`` or ``depth_m``; a strength column (``strength``, ``s_u``,
``su``, ``cu``) in Pa, kPa or MPa; optionally a density column (``density``, ``rho``,
``bulk_density``) in kg/m3, t/m3, Mg/m3 or g/cm3, or a unit weight (``unit_weight``,
``gamma``) in kN/m3 (rho = gamma/g). The delimiter is the one of ``,``, ``;`` and tab
that the header row holds most of; with ``;`` or tab a decimal comma is read.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np

from . import units
from .series import SiteDataError, SiteSeries

_TABLES = {"depth": units.LENGTH, "strength": units.STRESS, "density": units.DENSITY,
           "weight": units.WEIGHT}
_NAMES = {"depth": ("depth",), "strength": ("strength", "s_u", "su", "cu"),
          "density": ("density", "rho", "bulk_density"), "weight": ("unit_weight", "gamma")}
_SUFFIXES = ("m", "cm", "pa", "kpa", "mpa", "kn/m2", "kg/m3", "t/m3", "mg/m3", "g/cm3",
             "kn/m3")
_DELIMITERS = {",": "comma", ";": "semicolon", "\t": "tab"}


def _split_header(text: str, column: int) -> tuple[str, str]:
    """('name', 'unit') of a CSV header cell; SiteDataError without a unit."""
    cell = text.strip()
    match = re.fullmatch(r"(.+?)\s*[\[(]\s*([^\])]+?)\s*[\])]", cell)
    if match:
        return match.group(1).strip().lower().replace(" ", "_"), match.group(2).lower()
    lowered = cell.lower()
    for unit in sorted(_SUFFIXES, key=len, reverse=True):
        suffix = "_" + unit.replace("/", "_")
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


def _delimiter(header: str) -> str:
    counts = {d: header.count(d) for d in _DELIMITERS}
    best = max(counts, key=lambda d: (counts[d], d == ","))
    return best if counts[best] else ","


def _columns(path: Path, header: list) -> dict:
    columns: dict[str, tuple[int, float]] = {}
    for i, cell in enumerate(header):
        name, unit = _split_header(cell, i)
        kind = _kind(name)
        if kind is None:
            continue  # another column (e.g. a remark): ignored
        try:
            columns[kind] = (i, units.factor(unit, _TABLES[kind], f"column {cell.strip()!r}"))
        except ValueError as exc:
            raise SiteDataError(f"{path}: {exc}") from None
    found = ", ".join(repr(c.strip()) for c in header)
    for needed in ("depth", "strength"):
        if needed not in columns:
            raise SiteDataError(f"{path}: no {needed} column (header names: "
                                f"{', '.join(_NAMES[needed])}, with a unit); the header "
                                f"has {found}")
    return columns


def read_csv(path: str | Path) -> SiteSeries:
    """Return a CSV table (see the module doc) as a SiteSeries."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()
    except OSError as exc:
        raise SiteDataError(f"{path}: cannot read ({exc.strerror})") from None
    delimiter = _delimiter(next((line for line in lines if line.strip()), ""))
    rows = [r for r in csv.reader(lines, delimiter=delimiter) if r and any(c.strip() for c in r)]
    if len(rows) < 2:
        raise SiteDataError(f"{path}: needs a header row and at least one data row")
    columns = _columns(path, rows[0])
    decimal_comma = delimiter != ","
    values: dict[str, list[float]] = {kind: [] for kind in columns}
    for line, row in enumerate(rows[1:], 2):
        for kind, (i, factor) in columns.items():
            cell = row[i].strip() if i < len(row) else ""
            try:
                number = float(cell.replace(",", ".") if decimal_comma else cell)
            except ValueError:
                raise SiteDataError(f"{path}: line {line}: {kind} {cell!r} is not a "
                                    "number") from None
            if not math.isfinite(number):
                raise SiteDataError(f"{path}: line {line}: {kind} {number!r} is not finite")
            values[kind].append(number * factor)
    density = values.get("density", values.get("weight"))
    notes = [] if delimiter == "," else [
        f"CSV delimiter: {_DELIMITERS[delimiter]} (decimal comma read)"]
    return SiteSeries(np.array(values["depth"]), np.array(values["strength"]),
                      None if density is None else np.array(density), str(path), notes)
