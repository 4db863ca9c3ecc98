# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The fins' soil force by quadrature, for the plain reference solvers (docs/model.md C12).

A second implementation beside the closed forms of ``fins`` (none of which it uses), for
the tests to hold the fast paths to: the fins' shear is n 2 w alpha times the integral
of s_u over their embedded length (``PointSoil.integral``), their bearing n N_c w t s_u
at the leading edge. Units: m, N.
"""

from __future__ import annotations

from anchor_predictor.physics.soil.point_soil import STRENGTH, PointSoil


def fin_forces(soil: PointSoil, tip_depth_m: float) -> tuple[float, float]:
    """
    Return the fins' (bearing, shear) at R_f = 1 (N) at tip depth d (m), docs/model.md C12.

    Nothing while the leading edge is above the mudline, or without fins.
    """
    p = soil.params
    edge = tip_depth_m - p.anchor_fin_offset
    if p.anchor_fin_count == 0 or edge <= 0.0:
        return 0.0, 0.0
    n, w = p.anchor_fin_count, p.anchor_fin_span
    top = max(0.0, edge - p.anchor_fin_length)
    # s_u is linear on each piece: scalar quad is cheaper here than the vector rule.
    integral = soil.integral(STRENGTH, top, edge)
    bearing = n * p.anchor_fin_bearing_factor * w * p.anchor_fin_thickness
    return (bearing * soil.soil(edge)[0],
            n * 2.0 * w * p.soil_adhesion_factor * integral)
