# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Samples creeping at the rate law's threshold that cannot come to rest in their time.

Where the weight exceeds the soil's static resistance (R_f = 1) by a little, a sample
does not stop: it sinks at the speed u_c where R_f(u_c) makes up the difference, a few
times 2 R gamma_dot_ref (1.7e-5 m/s for the finned DPA). The balance is stiff (du/dt
changes by lambda C / (m u) per m/s of speed), so the explicit steps of
``integrate.vector`` shrink to ~1e-4 s and such a sample takes the integrator's every
step (dopri.MAX_STEPS) before it is marked failed, a minute of CPU for a band.

:func:`cannot_rest` decides it at once (docs/model.md C18). A sample at (t, d, u) whose
du/dt is positive at speed u_lo = LOW u and negative at u_hi = HIGH u at every depth from
d to d + L, L = u_hi (T - t), keeps its speed between them while it is in that
interval (the trajectory cannot cross either edge), so it moves less than L before T
and comes to rest (u through 0) neither there nor anywhere else before T. With T its
time limit t_max (``vector``), the integrator marks it failed when t passes t_max; the
rule marks it failed now. The depths checked are a
grid of GRID points over the interval and every depth kink of the right-hand side in it
(``EnsembleTables.events`` on the depth), between which du/dt is smooth. Units: m, s,
m/s.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from anchor_predictor.physics.arrays import BoolArray, FloatArray, IntArray
from anchor_predictor.physics.integrate.contract import EnsembleTables

# The step of the first check of the samples still moving: most of a band's samples
# come to rest in 16-200 steps; a creeping one takes all 100,000.
CHECK_EVERY = 128
# Then the few still moving are checked this often: most reach their balance within
# tens of steps and are moved along it at once (C19) or failed (C18), not carried at
# their held step to a next check 256 steps on (docs/model.md, after C18).
RECHECK_EVERY = 32

# The speed bracket, as multiples of the sample's speed: on the balance u = u_c, du/dt
# is within ~1e-6 m/s^2 of 0 and changes by ~1e-2 m/s^2 over 5 % of u; at 1 % of u
# (below the threshold, R_f = 1 for the creeping ones) it is the static balance.
LOW, HIGH = 0.01, 1.05
# Only samples whose reach L is at most this are checked (slow ones: 2.6e-2 m/s with
# the hour of MAX_TIME_S), so that a check of many samples stays cheap.
MAX_REACH_M = 100.0
GRID = 129

# du/dt (m/s^2) of the rows ``sel`` of the samples at depths and speeds (one row each).
Acceleration = Callable[[FloatArray, FloatArray, IntArray], FloatArray]


def depth_kinks(tables: EnsembleTables) -> FloatArray:
    """Return the depths (m) where the right-hand side has a kink: its depth events."""
    # events[0] is the rest (u through 0), not a kink.
    return np.array([e.value for e in tables.events[1:] if e.component == 0], float)


def check_due(steps: int) -> bool:
    """Return True at the steps where the moving samples are checked (C18, C19)."""
    return steps >= CHECK_EVERY and steps % RECHECK_EVERY == 0


def cannot_rest(acceleration: Acceleration, t: FloatArray, d: FloatArray, u: FloatArray,
                t_max: FloatArray, kinks: FloatArray) -> BoolArray:
    """
    Return the samples that come to rest nowhere before their t_max (see the module doc).

    ``t``, ``d``, ``u``, ``t_max`` (s, m, m/s, s: T) per sample; ``kinks`` the depths (m)
    where the right-hand side has a kink.
    """
    result = np.zeros(len(d), bool)
    u_hi = HIGH * u
    reach = u_hi * (t_max - t)
    with np.errstate(invalid="ignore"):
        sel = np.flatnonzero((u > 0.0) & (reach > 0.0) & (reach <= MAX_REACH_M))
    if not len(sel):
        return result
    depths = _depths(d[sel], reach[sel], kinks)
    rows = np.repeat(sel, depths.shape[1])
    flat = depths.ravel()
    low = acceleration(flat, np.repeat(LOW * u[sel], depths.shape[1]), rows)
    high = acceleration(flat, np.repeat(u_hi[sel], depths.shape[1]), rows)
    width = depths.shape[1]
    result[sel] = ((low.reshape(-1, width) > 0.0).all(axis=1)
                   & (high.reshape(-1, width) < 0.0).all(axis=1))
    return result


def _depths(d: FloatArray, reach: FloatArray, kinks: FloatArray) -> FloatArray:
    """Return (samples, GRID + kinks) depths (m): the grid over [d, d + reach], the kinks in it."""
    grid = d[:, None] + reach[:, None] * np.linspace(0.0, 1.0, GRID)[None, :]
    kinks = kinks[(kinks > d.min()) & (kinks < (d + reach).max())]
    if not len(kinks):
        return grid
    # A kink outside a sample's interval is moved to its nearer end (checked twice).
    inside = np.clip(kinks[None, :], d[:, None], (d + reach)[:, None])
    return np.concatenate([grid, inside], axis=1)
