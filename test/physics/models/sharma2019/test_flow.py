# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The flow around the ovoid (models/sharma2019/flow.py) against independent truth.

The flow (2.4)-(2.7): its strain rate and its radial acceleration, from finite
differences of its velocity field.
"""

import numpy as np
import pytest

from anchor_predictor.physics.models.sharma2019 import flow

R = 0.6


def test_strain_rate_magnitude_from_finite_differences_of_the_velocity_field():
    """|D| = sqrt(6) u R^2 / (4 r~^3): build D from (2.5) numerically, independently of (2.6)."""
    u, eps = 7.0, 1e-6
    for r, z in [(0.9, 0.3), (1.5, -0.8), (0.7, 4.0), (3.0, 0.0)]:
        def vel(rr, zz):
            return np.array(flow.relative_velocity(rr, zz, u, R))
        dr = (vel(r + eps, z) - vel(r - eps, z)) / (2 * eps)
        dz = (vel(r, z + eps) - vel(r, z - eps)) / (2 * eps)
        ur = vel(r, z)[0]
        # Axisymmetric strain rate in (r, theta, z): D_thth = u_r / r.
        d = np.array([[dr[0], 0.0, 0.5 * (dz[0] + dr[1])],
                      [0.0, ur / r, 0.0],
                      [0.5 * (dz[0] + dr[1]), 0.0, dz[1]]])
        assert np.allclose(d, flow.strain_rate_tensor(r, z, u, R), rtol=1e-6, atol=1e-9)
        assert np.sqrt(np.sum(d * d)) == pytest.approx(
            flow.strain_rate_magnitude(r, z, u, R), rel=1e-6)
        assert np.trace(d) == pytest.approx(0.0, abs=1e-7)  # incompressible


def test_radial_acceleration_is_the_material_derivative_of_the_flow():
    """(2.7): a_r = du_r/dt + u . grad u_r, with du_r/dt from du/dt at fixed position."""
    u, dudt, eps = 5.0, -3.0, 1e-6
    for r, z in [(0.9, 0.3), (1.2, -0.5), (2.0, 3.0)]:
        ur, uz = flow.relative_velocity(r, z, u, R)
        dur_dr = (flow.relative_velocity(r + eps, z, u, R)[0]
                  - flow.relative_velocity(r - eps, z, u, R)[0]) / (2 * eps)
        dur_dz = (flow.relative_velocity(r, z + eps, u, R)[0]
                  - flow.relative_velocity(r, z - eps, u, R)[0]) / (2 * eps)
        dur_dt = flow.relative_velocity(r, z, dudt, R)[0]  # linear in u
        expected = dur_dt + ur * dur_dr + uz * dur_dz
        assert flow.radial_acceleration(r, z, u, dudt, R) == pytest.approx(expected, rel=1e-6)
