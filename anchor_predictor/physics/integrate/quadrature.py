# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Globally adaptive Gauss-Kronrod (21-point) quadrature of vector-valued integrands.

The quadrature of the paper model's plain reference (``models.sharma2019.reference``):
QUADPACK's dqk21 rule (Piessens et al. 1983, *QUADPACK*, Springer) on panels that are
bisected, the worst first, until every component meets its own relative tolerance, as
``scipy.integrate.quad`` (dqagse) does for one integrand. Written out because it evaluates
the integrand on all of a step's nodes in one vectorised call: ``quad`` point by point was
20 times slower there, and ``scipy.integrate.cubature`` (the same error test) two to three
times slower, as it calls the integrand twice per panel and rebuilds its rule per call.
The units are the integrand's.
"""

from __future__ import annotations

import warnings
from typing import Callable, Sequence

import numpy as np
from scipy.integrate import IntegrationWarning

from anchor_predictor.physics.arrays import FloatArray

# Bisections that leave a panel's integral and error unchanged before the quadrature gives
# up on rounding: QUADPACK dqagse's count (iroff1 >= 6).
ROUNDOFF_STALLS = 6
# The plain references' tolerances (this rule and scipy's quad): far below the 1e-8 of
# the time integration, so that the integrals are not what limits the agreement with
# the fast path.
QUAD_EPSREL = 1e-10
QUAD_EPSABS = 0.0
QUAD_LIMIT = 200

# integrand(x): the nodes (n,) to the m integrands there, (n, m).
Integrand = Callable[[FloatArray], FloatArray]

# QUADPACK's dqk21 (Piessens et al. 1983), as doubles: the 21 Kronrod nodes on [-1, 1], their
# weights; the 10 Gauss nodes are the odd-indexed ones, with the Gauss weights.
_XK = np.array([0.9956571630258081, 0.9739065285171717, 0.9301574913557082, 0.8650633666889845,
                0.7808177265864169, 0.6794095682990244, 0.5627571346686047, 0.4333953941292472,
                0.2943928627014602, 0.14887433898163122])
_WK = np.array([0.011694638867371874, 0.032558162307964725, 0.054755896574351995,
                0.07503967481091996, 0.0931254545836976, 0.10938715880229764, 0.12349197626206584,
                0.13470921731147334, 0.14277593857706009, 0.14773910490133849])
_WK0 = 0.1494455540029169
_WG = np.array([0.06667134430868814, 0.1494513491505806, 0.21908636251598204, 0.26926671930999635,
                0.29552422471475287])
KRONROD_NODES = np.concatenate((-_XK, [0.0], _XK[::-1]))
KRONROD_WEIGHTS = np.concatenate((_WK, [_WK0], _WK[::-1]))
GAUSS_WEIGHTS = np.zeros(21)
GAUSS_WEIGHTS[1:10:2], GAUSS_WEIGHTS[11:20:2] = _WG, _WG[::-1]


# misc: without scipy's stubs IntegrationWarning is Any (a UserWarning subclass).
class QuadratureShortfall(IntegrationWarning):  # type: ignore[misc]
    """An integral stopped above its tolerance; ``relative_error`` is the worst estimate."""

    def __init__(self, message: str, relative_error: float) -> None:
        super().__init__(message)
        self.relative_error = relative_error


def _kronrod_panels(integrand: Integrand, low: FloatArray, high: FloatArray
                    ) -> tuple[FloatArray, FloatArray]:
    """(K21 estimates, |K21 - G10| errors) per panel [low_i, high_i], each (panels, m)."""
    half = 0.5 * (high - low)
    nodes = 0.5 * (high + low)[:, None] + half[:, None] * KRONROD_NODES
    values = integrand(nodes.ravel()).reshape(nodes.shape + (-1,))
    kronrod = half[:, None] * np.einsum("j,ijm->im", KRONROD_WEIGHTS, values)
    gauss = half[:, None] * np.einsum("j,ijm->im", GAUSS_WEIGHTS, values)
    return kronrod, np.abs(kronrod - gauss)


def gauss_kronrod(integrand: Integrand, edges: Sequence[float] | FloatArray,
                  rtol: float = 1e-10, limit: int = 200, panels: int = 1) -> FloatArray:
    """
    Integrals of a vector-valued integrand over [edges[0], edges[-1]], globally adaptive.

    ``integrand(x)`` maps the nodes (n,) to (n, m): m integrands at once. The range starts
    as ``panels`` equal panels between each two consecutive ``edges`` (put edges where the
    integrand jumps or kinks); the panel with the largest error relative to an integral's
    tolerance is bisected until, for EACH integral, the sum of the panels' |K21 - G10| is
    at most ``rtol`` times its magnitude (no absolute tolerance, as ``quad(epsabs=0)``).
    Like QUADPACK's dqagse (``quad``) it stops with a warning and the estimate so far at
    ``limit`` panels, or on rounding in the integrand: ROUNDOFF_STALLS bisections that
    left an integral and its error where they were.
    """
    edges = np.asarray(edges, float)
    keep = edges[1:] > edges[:-1]
    step = (edges[1:] - edges[:-1])[keep] / panels
    low = (edges[:-1][keep][:, None] + step[:, None] * np.arange(panels)).ravel()
    high = np.append(low[1:], edges[-1])
    if low.size == 0:
        raise ValueError(f"gauss_kronrod: edges {edges.tolist()} span no interval")
    estimate, error = _kronrod_panels(integrand, low, high)
    stalls = 0
    while True:
        total: FloatArray = estimate.sum(axis=0)
        allowed = rtol * np.abs(total)
        excess = error.sum(axis=0) > allowed
        if not excess.any():
            return total
        if low.size >= limit or stalls >= ROUNDOFF_STALLS:
            why = f"{limit} panels" if low.size >= limit else "roundoff in the integrand"
            relative = (error.sum(axis=0) / np.abs(total))[excess]
            warnings.warn(QuadratureShortfall(
                f"gauss_kronrod: {why} left integral(s) {np.flatnonzero(excess).tolist()} "
                f"at relative errors {relative.tolist()} > rtol = {rtol:g}",
                float(np.max(relative))), stacklevel=2)
            return total
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.where(excess, error / allowed, 0.0)
        i, j = np.unravel_index(int(np.argmax(share)), share.shape)
        mid = 0.5 * (low[i] + high[i])
        halves = _kronrod_panels(integrand, np.array([low[i], mid]), np.array([mid, high[i]]))
        split = halves[0][:, j].sum()
        if (halves[1][:, j].sum() >= 0.99 * error[i, j]
                and abs(split - estimate[i, j]) <= 1e-5 * abs(split)):
            stalls += 1
        low = np.concatenate((np.delete(low, i), [low[i], mid]))
        high = np.concatenate((np.delete(high, i), [mid, high[i]]))
        estimate = np.concatenate((np.delete(estimate, i, axis=0), halves[0]))
        error = np.concatenate((np.delete(error, i, axis=0), halves[1]))
