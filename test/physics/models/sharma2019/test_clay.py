# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The clay's per-point physics (models/sharma2019/clay.py) against independent truth.

The stresses (2.12), the traction (2.14) and the pressure (2.17)-(2.18); the shape (2.8)
is held in test/physics/test_shape.py, the flow (2.4)-(2.7) in test_flow.py, the rate
factor in test/physics/soil/test_rate_law.py.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.physics.models.sharma2019 import clay

from anchor_predictor.physics.models.sharma2019 import flow

from anchor_predictor.physics import shape

R = 0.6


def test_stress_is_the_postyield_law_with_the_flow_strain_rate():
    """(2.12) = -p 1 + sqrt(2) K D/|D| (2.9) with D from (2.6)."""
    r, z, p, k = 0.8, -0.2, 1.2e5, 3.0e4
    d = flow.strain_rate_tensor(r, z, 4.0, R)
    sigma = -p * np.eye(3) + math.sqrt(2) * k * d / np.sqrt(np.sum(d * d))
    srr, szz, srz, stt = clay.stress_components(r, z, p, k)
    assert [srr, stt, szz, srz] == pytest.approx(
        [sigma[0, 0], sigma[1, 1], sigma[2, 2], sigma[0, 2]], rel=1e-12)
    # p is minus the mean stress, as (2.9) defines it.
    assert -(srr + szz + stt) / 3 == pytest.approx(p, rel=1e-12)


SOIL = dict(radius_m=R, soil_density_kg_m3=2000.0, factor=1.37,
            strength_gradient_pa_m=1500.0, mudline_strength_pa=2500.0)


@pytest.mark.parametrize("z", [-0.25, -0.1, 0.0, 0.4, 2.0, 8.0])
def test_closed_form_pressure_equals_integral_of_the_radial_gradient(z):
    """(2.18) with s_u0 (docs/model.md C9) = lithostatic at r_p minus the integral of (2.17)."""
    h, u, dudt, rp = 10.0, 18.0, -7.5, 4 * R
    f = float(shape.ovoid_radius(z, R))
    integral, _ = quad(lambda r: clay.radial_pressure_gradient(r, z, h, u, dudt, **SOIL),
                       f, rp, epsabs=0, epsrel=1e-12)
    litho = SOIL["soil_density_kg_m3"] * 9.81 * (h - z)
    expected = litho - integral
    closed = clay.surface_pressure(z, h, u, dudt, R, f, rp, SOIL["soil_density_kg_m3"],
                                   SOIL["factor"], SOIL["strength_gradient_pa_m"],
                                   SOIL["mudline_strength_pa"], 9.81)
    assert closed == pytest.approx(expected, rel=1e-10)


def test_radial_pressure_gradient_follows_from_momentum_balance():
    """
    Check that the radial pressure gradient follows from the momentum balance.

    (2.17) from (2.16): d(s_rr)/dr + d(s_rz)/dz + (s_rr - s_thth)/r = rho_s a_r, with
    the stresses (2.12), K = R_f (s_u0 + k (h - z)) and the acceleration (2.7).
    """
    h, u, dudt, eps = 10.0, 18.0, -7.5, 1e-5
    rho, rf, k, su0 = (SOIL["soil_density_kg_m3"], SOIL["factor"],
                       SOIL["strength_gradient_pa_m"], SOIL["mudline_strength_pa"])

    def strength(z):
        return clay.shear_strength(h - z, rf, k, su0)

    for r, z in [(0.9, 0.3), (1.1, -0.4), (1.7, 2.5)]:
        def s_rr(rr):
            return clay.stress_components(rr, z, 0.0, strength(z))[0]

        def s_rz(zz):
            return clay.stress_components(r, zz, 0.0, strength(zz))[2]

        _, _, _, s_tt = clay.stress_components(r, z, 0.0, strength(z))
        deviatoric = ((s_rr(r + eps) - s_rr(r - eps)) / (2 * eps)
                      + (s_rz(z + eps) - s_rz(z - eps)) / (2 * eps)
                      + (s_rr(r) - s_tt) / r)
        # With p: d(-p)/dr + deviatoric = rho a_r  =>  dp/dr = deviatoric - rho a_r.
        dp_dr = deviatoric - rho * flow.radial_acceleration(r, z, u, dudt, R)
        assert clay.radial_pressure_gradient(r, z, h, u, dudt, **SOIL) == pytest.approx(
            dp_dr, rel=1e-6)


def test_traction_split_equals_equation_2_14_from_the_stresses():
    z = np.array([-0.29, -0.2, 0.0, 0.5, 3.0])
    h, u, dudt, rp, alpha = 6.0, 12.0, 2.0, 4 * R, 0.4
    f, fp = shape.ovoid_radius(z, R), shape.ovoid_slope(z, R)
    p = clay.surface_pressure(z, h, u, dudt, R, f, rp, 2000.0, 1.3, 1500.0, 800.0)
    k = clay.shear_strength(h - z, 1.3, 1500.0, 800.0)
    srr, szz, srz, _ = clay.stress_components(f, z, p, k)
    direct = (fp * (2 * srz * fp - srr - szz * fp ** 2) / (1 + fp ** 2) ** 1.5
              + alpha * k / np.sqrt(1 + fp ** 2))
    normal, shear = clay.vertical_traction(z, h, u, dudt, R, f, fp, rp, 2000.0, 1.3,
                                           1500.0, alpha, 800.0)
    assert np.allclose(normal + shear, direct, rtol=1e-12)
    assert np.allclose(shear, alpha * k / np.sqrt(1 + fp ** 2), rtol=1e-12)
