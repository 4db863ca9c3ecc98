# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The Dormand-Prince 5(4) pair of both integrators: tableau, step control, first step.

The tableau and its 4th-order dense output are scipy's ``RK45`` (coefficients read from
scipy, not copied); the step control is scipy's (safety 0.9, factors 0.2 to 10, error
exponent -1/5). The scalar integrator (``scalar``) takes the plain-float copies, the
ensemble integrator (``vector``) the arrays; both take the first step from
:func:`initial_step`. Units as the state: m, m/s, s.
"""

from __future__ import annotations

import math
from typing import Any, Callable, overload

import numpy as np
from scipy.integrate import RK45

from anchor_predictor.physics.arrays import FloatArray, BoolArray

# Arrays for the ensemble, plain floats for the scalar path (float arithmetic on numpy
# scalars costs more than the right-hand side).
A: FloatArray = np.asarray(RK45.A, float)
B: FloatArray = np.asarray(RK45.B, float)
E: FloatArray = np.asarray(RK45.E, float)
P: FloatArray = np.asarray(RK45.P, float)
A_ROWS: list[list[float]] = [[float(a) for a in row] for row in RK45.A]
B_ROW = [float(b) for b in RK45.B]
E_ROW = [float(e) for e in RK45.E]
P_ROWS: list[list[float]] = P.tolist()
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERR_EXP = -1.0 / 5.0
# A prediction takes tens of steps; this many means the solution is not one the model
# describes (or the step size has collapsed), and the caller is told so.
MAX_STEPS = 100_000


@overload
def initial_step(rhs: Callable[[float, float], float], d: float, u: float, a: float,
                 rtol: float, atol_d: float, atol_u: float) -> float:
    ...


@overload
def initial_step(rhs: Callable[[FloatArray, FloatArray], FloatArray], d: FloatArray,
                 u: FloatArray, a: FloatArray, rtol: float, atol_d: float,
                 atol_u: FloatArray) -> FloatArray:
    ...


# Any: one body for both overloads, floats or arrays (see the docstring).
def initial_step(rhs: Callable[[Any, Any], Any], d: Any, u: Any, a: Any, rtol: float,
                 atol_d: float, atol_u: Any) -> Any:
    """
    Return the first step size (s): Hairer, Norsett & Wanner, as scipy's select_initial_step.

    Plain floats (one solution; ``rhs(d, u)`` returns du/dt) or arrays (one step per
    sample, ``rhs`` vectorised). Written once for both: each operator keeps the
    arithmetic of its type (``x ** 2`` is pow for a float, a product for an array), and
    the branches are taken per sample.
    """
    vector = isinstance(d, np.ndarray)
    sqrt = np.sqrt if vector else math.sqrt
    sd, su = atol_d + abs(d) * rtol, atol_u + abs(u) * rtol
    n0 = sqrt(((d / sd) ** 2 + (u / su) ** 2) / 2)
    n1 = sqrt(((u / sd) ** 2 + (a / su) ** 2) / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        h0 = _choose(vector, (n0 < 1e-5) | (n1 < 1e-5), lambda: 1e-6,
                     lambda: 0.01 * n0 / n1)
    a1 = rhs(d + h0 * u, u + h0 * a)
    n2 = sqrt((((u + h0 * a) - u) / sd) ** 2 / 2 + ((a1 - a) / su) ** 2 / 2) / h0
    larger = np.maximum if vector else max
    big = larger(n1, n2)
    with np.errstate(divide="ignore"):
        h1 = _choose(vector, big <= 1e-15, lambda: larger(1e-6, h0 * 1e-3),
                     lambda: (0.01 / big) ** (1.0 / 5.0))
    return (np.minimum if vector else min)(100 * h0, h1)


def _choose(vector: bool, condition: bool | BoolArray, if_true: Callable[[], Any],
            if_false: Callable[[], Any]) -> Any:
    """if_true() where condition holds, else if_false(): per sample for arrays."""
    if vector:
        return np.where(condition, if_true(), if_false())
    return if_true() if condition else if_false()
