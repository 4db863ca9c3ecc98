# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The speed band's raw material: each sample's speed at the depths of a grid.

The speed band's raw material: each sample's speed at the depths of a grid, from the
step ends the ensemble integrator recorded (physics/ensemble.py). Units: m, m/s.
"""

from __future__ import annotations

import numpy as np


def speed_on_grid(points: tuple, n: int, grid_m: np.ndarray, chunk: int = 512) -> np.ndarray:
    """
    Return the speed (m/s) of each sample at each grid depth, (n, len(grid)).

    Speed (m/s) of each sample at each grid depth, (n, len(grid)), from the step ends
    of the soil phase: u^2/2 is cubic-Hermite-interpolated in depth, its slope being
    du/dt (d(u^2/2)/dd = du/dt). A sample at rest above a grid depth has speed 0 there;
    a grid depth above a sample's first soil point is NaN (the caller fills the water).
    Samples are taken ``chunk`` at a time (small temporaries are cheaper).
    """
    ids, d, u, a = points
    order = np.argsort(ids, kind="stable")
    ids, d, u, a = ids[order], d[order], u[order], a[order]
    e_pts = 0.5 * u * u
    lo = min(float(d.min()), float(grid_m.min()))
    span = max(float(d.max()), float(grid_m.max())) - lo + 1.0
    keys = ids * span + (d - lo)
    g_rel = grid_m - lo
    out = np.empty((n, len(grid_m)))
    last = len(ids) - 1
    for first in range(0, n, chunk):
        rows = np.arange(first, min(first + chunk, n))
        queries = (rows[:, None] * span + g_rel[None, :]).ravel()
        pos = np.searchsorted(keys, queries, side="right") - 1
        sample = np.repeat(rows, len(grid_m))
        before = (pos < 0) | (ids[np.maximum(pos, 0)] != sample)
        j = np.minimum(np.maximum(pos, 0), last - 1)
        inside = ~before & (pos < last) & (ids[j + 1] == sample)
        d0 = d[j]
        width = d[j + 1] - d0
        moving = inside & (width > 0.0)
        x = np.where(moving, (queries - (ids[j] * span + (d0 - lo)))
                     / np.where(moving, width, 1.0), 0.0)
        # Hermite basis on [0, 1]: e = e0 h00 + w a0 h10 + e1 h01 + w a1 h11.
        xm = 1.0 - x
        e = e_pts[j] * (1.0 + 2.0 * x) * xm * xm
        e += width * a[j] * x * xm * xm
        e += e_pts[j + 1] * x * x * (3.0 - 2.0 * x)
        e -= width * a[j + 1] * x * x * xm
        e = np.where(moving, e, np.where(inside, e_pts[j], 0.0))
        speed = np.sqrt(2.0 * np.maximum(e, 0.0))
        speed[before] = np.nan
        out[rows] = speed.reshape(len(rows), len(grid_m))
    return out
