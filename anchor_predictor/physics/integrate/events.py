# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Event location on a Dormand-Prince step's dense output, for many samples at once.

The ensemble integrator (``vector``) ends a step where a component crosses an
event value (rest, full embedment, the rate law's threshold): the crossing is the root
of the step's quartic dense output (scipy's RK45 interpolant, coefficients RK45.P),
found by a safeguarded Newton iteration per sample. Units as the state: m, m/s, s.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import RK45

from anchor_predictor.physics.arrays import FloatArray

_P: FloatArray = np.asarray(RK45.P, float)


def dense_q(k: FloatArray) -> FloatArray:
    """
    Return the dense-output coefficients Q (n, 4) of one component of a step.

    From the stages k (7, n); the dense output of a step is y0 + h sum_j Q_j x^(j+1).
    """
    return k.T @ _P


def poly(q: FloatArray, x: FloatArray) -> FloatArray:
    """Return sum_j q_j x^(j+1) (n,): the dense output's increment over h."""
    return x * (q[:, 0] + x * (q[:, 1] + x * (q[:, 2] + x * q[:, 3])))


def locate(q: FloatArray, y_old: FloatArray, value: float, h: FloatArray,
           y_new: FloatArray | None = None) -> FloatArray:
    """
    Return the fraction x in (0, 1] where y_old + h * poly(q, x) = value.

    Safeguarded Newton on the bracket [0, 1], started at the linear interpolation of
    y_old and y_new (the step's end value; at 1/2 without it), which saves a few
    iterations over a start at 1/2.
    """
    n = len(y_old)
    lo, hi = np.zeros(n), np.ones(n)
    f_lo = y_old - value
    if y_new is None:
        x = np.full(n, 0.5)
    else:
        # A crossing: y_old and y_new are on opposite sides of value (or y_new on it).
        x = np.clip((value - y_old) / (y_new - y_old), 1e-3, 1.0)
    for _ in range(40):
        f = y_old + h * poly(q, x) - value
        same = (f < 0.0) == (f_lo < 0.0)
        lo = np.where(same, x, lo)
        f_lo = np.where(same, f, f_lo)
        hi = np.where(same, hi, x)
        slope = h * (q[:, 0] + x * (2.0 * q[:, 1] + x * (3.0 * q[:, 2] + x * 4.0 * q[:, 3])))
        with np.errstate(divide="ignore", invalid="ignore"):
            x_new = x - f / slope
        ok = (lo < x_new) & (x_new < hi)
        x_next = np.where(ok, x_new, 0.5 * (lo + hi))
        done = (np.abs(f) < 1e-14 * (1.0 + abs(value))) | (hi - lo < 1e-15)
        x = np.where(done, x, x_next)
        if done.all():
            break
    return x
