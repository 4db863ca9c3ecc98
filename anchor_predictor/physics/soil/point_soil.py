# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The soil at a point, for the plain reference solvers of every model (docs/model.md C11).

The site profile (or the linear profile, its one-piece case) evaluated piece by piece
at a depth, with none of the fast paths' closed forms or tables: s_u (Pa), ds_u/dd
(Pa/m), rho (kg/m^3) and the lithostatic sigma_v (Pa), and the integral of s_u or rho
between two depths by adaptive quadrature (``scipy.integrate.quad``) split at the
profile points. Depths d >= 0 in m below the mudline.
"""

from __future__ import annotations

import bisect

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import quad

from anchor_predictor.physics.arrays import FloatArray
from anchor_predictor.physics.integrate.quadrature import QUAD_EPSABS, QUAD_EPSREL, QUAD_LIMIT
from anchor_predictor.physics.schema.parameters import Parameters
from anchor_predictor.physics.soil.profile import SoilProfile

# Columns of ``PointSoil.soil``: what ``integral`` integrates.
STRENGTH, DENSITY = 0, 2


class PointSoil:
    """The soil of one parameter set at single depths (SI units), piece by piece."""

    def __init__(self, params: Parameters):
        self.params = params
        # The points' depths and, per piece, (S_k, G_k, P_k, Q_k, W_k) (C11).
        prof = SoilProfile.from_parameters(params)
        self._depth = np.array(prof.depth, float)
        self._pieces = np.stack((prof.strength, prof.strength_slope, prof.density,
                                 prof.density_slope, prof.overburden)).astype(float)
        self._depth_list: list[float] = self._depth.tolist()
        self._piece_list: list[list[float]] = self._pieces.T.tolist()
        self._kinks: list[float] = prof.kinks.tolist()

    @property
    def kinks(self) -> list[float]:
        """Depths (m) of the profile points below the mudline, where s_u' and rho' jump."""
        return list(self._kinks)

    def soil_at(self, depth_m: ArrayLike
                ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """
        (s_u in Pa, ds_u/dd in Pa/m, rho in kg/m^3, sigma_v in Pa) at depths d >= 0 (m).

        Piece k holds D_k <= d < D_{k+1} (the first piece also what lies above D_0).
        """
        d = np.asarray(depth_m, float)
        k = np.maximum(np.searchsorted(self._depth, d, side="right") - 1, 0)
        strength, slope, rho, rho_slope, overburden = self._pieces[:, k]
        e = d - self._depth[k]
        return (strength + slope * e, slope, rho + rho_slope * e,
                self.params.gravity * (overburden + rho * e + 0.5 * rho_slope * e * e))

    def soil(self, depth_m: float) -> tuple[float, float, float, float]:
        """
        (s_u in Pa, ds_u/dd in Pa/m, rho in kg/m^3, sigma_v in Pa) at depth d >= 0 (m).

        ``soil_at``'s piece rule for one depth in plain floats (the scalar quadratures of
        the fins and of the bearing-friction reference call it point by point).
        """
        k = max(bisect.bisect_right(self._depth_list, depth_m) - 1, 0)
        strength, slope, rho, rho_slope, overburden = self._piece_list[k]
        e = depth_m - self._depth_list[k]
        return (strength + slope * e, slope, rho + rho_slope * e,
                self.params.gravity * (overburden + rho * e + 0.5 * rho_slope * e * e))

    def integral(self, column: int, low_m: float, high_m: float) -> float:
        """
        Return the integral of ``soil`` column STRENGTH (Pa m) or DENSITY (kg/m^2).

        From ``low_m`` to ``high_m`` (m, low <= high), by adaptive quadrature split at the
        profile points (the integrand is linear on each piece).
        """
        edges = [low_m] + [k for k in self._kinks if low_m < k < high_m] + [high_m]
        total: float = sum(quad(lambda x: self.soil(x)[column], lo, hi, epsabs=QUAD_EPSABS,
                                epsrel=QUAD_EPSREL, limit=QUAD_LIMIT)[0]
                           for lo, hi in zip(edges[:-1], edges[1:]) if hi > lo)
        return total
