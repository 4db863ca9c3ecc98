# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The per-point physics against independent truth.

The shape (2.8), the flow (2.4)-(2.7), the stresses (2.12), the traction (2.14) and the
pressure (2.17)-(2.18).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.physics.models.sharma2019 import clay

from anchor_predictor.physics.models.sharma2019 import flow

from anchor_predictor.physics import shape
from anchor_predictor.physics.soil import rate_law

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


def test_rate_factor_law():
    gref = 0.17
    u_ref = 2 * R * gref
    assert rate_law.rate_factor(0.0, R, 0.2, gref) == 1.0
    assert rate_law.rate_factor(0.5 * u_ref, R, 0.2, gref) == 1.0  # no weakening below reference
    assert rate_law.rate_factor(math.e * u_ref, R, 0.2, gref) == pytest.approx(1.2)
    assert rate_law.rate_factor(math.e ** 3 * u_ref, R, 0.5, gref) == pytest.approx(2.5)
