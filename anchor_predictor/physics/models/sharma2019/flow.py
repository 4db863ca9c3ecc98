# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Kinematics of the clay around the anchor, Sharma (2019) equations (2.4)-(2.7).

Velocities are relative to the anchor, in the anchor's frame (r radial, z along the axis
towards the tail, both in m); u is the anchor's downward speed (m/s), du/dt its rate
(m/s^2). The source sits at the origin; r~ = sqrt(r^2 + z^2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from anchor_predictor.physics.arrays import FloatArray


def stream_function(r_m: ArrayLike, z_m: ArrayLike, speed_m_s: float, radius_m: float
                    ) -> FloatArray:
    """Psi = (R^2 cos(phi) - 2 r^2) u / 4 (m^3/s), equation (2.4); phi = atan2(r, z)."""
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    cos_phi = z / np.hypot(r, z)
    psi: FloatArray = (radius_m ** 2 * cos_phi - 2.0 * r * r) * speed_m_s / 4.0
    return psi


def relative_velocity(r_m: ArrayLike, z_m: ArrayLike, speed_m_s: float, radius_m: float
                      ) -> tuple[FloatArray, FloatArray]:
    """(u_r, u_z) in m/s of equation (2.5): a point source of strength pi u R^2 plus u k."""
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    rt = np.hypot(r, z)
    factor = speed_m_s * radius_m ** 2 / (4.0 * rt ** 2)
    return factor * r / rt, factor * z / rt + speed_m_s


def strain_rate_tensor(r_m: float, z_m: float, speed_m_s: float, radius_m: float
                       ) -> FloatArray:
    """D (1/s) of equation (2.6) as a 3x3 array in the (e_r, e_theta, k) basis."""
    rt = np.hypot(r_m, z_m)
    s, c = r_m / rt, z_m / rt
    q = speed_m_s * radius_m ** 2 / (4.0 * rt ** 3)
    tensor: FloatArray = q * np.array([[c * c - 2 * s * s, 0.0, -3 * s * c],
                                       [0.0, 1.0, 0.0],
                                       [-3 * s * c, 0.0, s * s - 2 * c * c]])
    return tensor


def strain_rate_magnitude(r_m: ArrayLike, z_m: ArrayLike, speed_m_s: float, radius_m: float
                          ) -> FloatArray:
    """|D| = sqrt(D_ij D_ij) = sqrt(6) u R^2 / (4 r~^3) (1/s), stated after (2.7)."""
    rt = np.hypot(np.asarray(r_m, float), np.asarray(z_m, float))
    magnitude: FloatArray = np.sqrt(6.0) * speed_m_s * radius_m ** 2 / (4.0 * rt ** 3)
    return magnitude


def radial_acceleration(r_m: ArrayLike, z_m: ArrayLike, speed_m_s: float, dudt_m_s2: float,
                        radius_m: float) -> FloatArray:
    """a_r (m/s^2) of equation (2.7)."""
    r, z = np.asarray(r_m, float), np.asarray(z_m, float)
    rt = np.hypot(r, z)
    u2 = speed_m_s ** 2
    accel: FloatArray = (radius_m ** 2 * r / (4.0 * rt ** 3)) * (
        dudt_m_s2 - 3.0 * z * u2 / rt ** 2 - radius_m ** 2 * u2 / (2.0 * rt ** 3))
    return accel
