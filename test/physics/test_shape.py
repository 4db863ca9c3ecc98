# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The ovoid shape (physics/shape.py) against independent truth.

The shape (2.8): its tip and shank, its slope, its volume, and that it is the zero
streamline of the flow (2.4).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.physics import shape
from anchor_predictor.physics.models.sharma2019 import flow

R = 0.6


def test_shape_tip_is_stagnation_point_and_radius_tends_to_shank():
    assert shape.ovoid_radius(-R / 2, R) == pytest.approx(0.0, abs=1e-12)
    assert shape.ovoid_radius(1e4, R) == pytest.approx(R, rel=1e-9)
    # F grows monotonically from the tip to the shank radius.
    z = np.linspace(-R / 2 + 1e-9, 50 * R, 2000)
    f = shape.ovoid_radius(z, R)
    assert np.all(np.diff(f) > 0) and np.all(f < R)


def test_shape_is_the_zero_streamline_of_the_flow():
    # On r = F(z) the stream function (2.4) takes its tip value -R^2 u / 4.
    z = np.linspace(-R / 2 + 1e-6, 20 * R, 200)
    psi = flow.stream_function(shape.ovoid_radius(z, R), z, 3.0, R)
    assert np.allclose(psi, -R ** 2 * 3.0 / 4, rtol=0, atol=1e-10)


def test_shape_slope_matches_finite_difference_and_tip_singularity():
    z = np.linspace(-R / 2 + 0.01, 10 * R, 50)
    eps = 1e-6
    fd = (shape.ovoid_radius(z + eps, R) - shape.ovoid_radius(z - eps, R)) / (2 * eps)
    assert np.allclose(shape.ovoid_slope(z, R), fd, rtol=1e-6)
    # F' ~ c (z - z_s)^(-1/2) near the tip.
    s = np.array([1e-6, 1e-8])
    ratio = shape.ovoid_slope(-R / 2 + s, R) * np.sqrt(s)
    assert ratio[0] == pytest.approx(ratio[1], rel=1e-2)


def test_ovoid_volume_closed_form_equals_quadrature():
    length = 15.3
    v, _ = quad(lambda z: math.pi * shape.ovoid_radius(z, R) ** 2, -R / 2, length - R / 2,
                epsabs=0, epsrel=1e-12, limit=200)
    assert shape.ovoid_volume(R, length) == pytest.approx(v, rel=1e-10)
