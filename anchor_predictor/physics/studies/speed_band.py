# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The speed band's raw material: each sample's speed at the depths of a grid.

From the step ends the ensemble integrator recorded (``integrate.vector``). Units: m, m/s.
"""

from __future__ import annotations

import numpy as np


def speed_on_grid(points: tuple, n: int, grid_m: np.ndarray, chunk: int = 128) -> np.ndarray:
    """
    Return the speed (m/s) of each sample at each grid depth, (n, len(grid)).

    From the step ends of the soil phase: u^2/2 is cubic-Hermite-interpolated in depth, its
    slope being du/dt (d(u^2/2)/dd = du/dt). A sample at rest above a grid depth has speed 0
    there; a grid depth above a sample's first soil point is NaN (the caller fills the water).
    Samples are taken ``chunk`` at a time (small temporaries are cheaper).
    """
    ids, d, u, a = points
    order = np.argsort(ids, kind="stable")
    ids, d, u, a = ids[order], d[order], u[order], a[order]
    e_pts = 0.5 * u * u
    lo = min(float(d.min()), float(grid_m.min()))
    span = max(float(d.max()), float(grid_m.max())) - lo + 1.0
    keys = ids * span + (d - lo)
    # Per interval [j, j + 1] (the last row is a dummy): start depth, 1 / width (0 for
    # none) and the Hermite cubic e(x) = c0 + c1 x + c2 x^2 + c3 x^3 on x in [0, 1].
    width = np.diff(d, append=d[-1])
    with np.errstate(divide="ignore"):
        inv = np.where(width > 0.0, 1.0 / width, 0.0)
    e1, wa0 = np.append(e_pts[1:], e_pts[-1]), width * a
    wa1 = width * np.append(a[1:], a[-1])
    table = np.stack([d - lo, inv, e_pts, wa0, 3.0 * (e1 - e_pts) - 2.0 * wa0 - wa1,
                      2.0 * (e_pts - e1) + wa0 + wa1], axis=1)
    # Each sample's points are [start, end): before start NaN, from the last one on 0.
    start = np.searchsorted(ids, np.arange(n + 1))
    g_rel = grid_m - lo
    out = np.empty((n, len(grid_m)))
    for first in range(0, n, chunk):
        rows = np.arange(first, min(first + chunk, n))
        queries = rows[:, None] * span + g_rel[None, :]
        pos = np.searchsorted(keys, queries, side="right") - 1
        row = table.take(pos, axis=0, mode="wrap")          # (rows, grid, 6)
        x = (g_rel - row[..., 0]) * row[..., 1]
        e = row[..., 5] * x
        e += row[..., 4]
        e *= x
        e += row[..., 3]
        e *= x
        e += row[..., 2]
        np.maximum(e, 0.0, out=e)
        e *= 2.0
        speed = np.sqrt(e, out=e)
        speed[pos >= start[rows + 1, None] - 1] = 0.0
        speed[pos < start[rows, None]] = np.nan
        out[rows] = speed
    return out
