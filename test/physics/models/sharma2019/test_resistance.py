# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The tabulated soil force (2.15) against direct quadrature of the per-point traction."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.physics.models.sharma2019 import clay

from anchor_predictor.model import load_parameters
from anchor_predictor.physics import shape
from anchor_predictor.physics.models.sharma2019.resistance import (PenetrationResistance,
                                                                   geometry_table)
from anchor_predictor.physics.soil import rate_law

from ....helpers import PARAMS_FILE


@pytest.fixture(scope="module")
def params():
    return load_parameters(PARAMS_FILE).updated({"soil.mudline_strength": 3000.0})


def direct_force(p, tip_depth, speed, dudt, area_weighted):
    """N = 2 pi int T F w dz over z_s..min(L, h), by adaptive quadrature in s."""
    radius = p.anchor_radius
    z_s, tail = -radius / 2, p.anchor_length - radius / 2
    h = tip_depth - radius / 2
    upper = min(tail, h)
    rf = float(rate_law.rate_factor(speed, radius, p.soil_rate_parameter,
                                    p.soil_reference_strain_rate))

    def integrand(s, part):
        z = z_s + s * s
        f, fp = shape.ovoid_radius(z, radius), shape.ovoid_slope(z, radius)
        normal, shear = clay.vertical_traction(
            z, h, speed, dudt, radius, f, fp, p.soil_plastic_radius_ratio * radius,
            p.soil_density, rf, p.soil_strength_gradient, p.soil_adhesion_factor,
            p.soil_mudline_strength, p.gravity)
        w = math.sqrt(1 + fp * fp) if area_weighted else 1.0
        return 2 * math.pi * float((normal, shear)[part]) * f * w * 2 * s

    s_up = math.sqrt(upper - z_s)
    return tuple(quad(integrand, 0.0, s_up, args=(part,), epsabs=0, epsrel=1e-11,
                      limit=200)[0] for part in (0, 1))


@pytest.mark.parametrize("form", ["paper", "area_weighted"])
@pytest.mark.parametrize("tip_depth,speed,dudt", [
    (0.05, 20.0, 9.0), (0.3, 20.0, 5.0), (2.0, 15.0, -3.0), (9.7, 24.0, 0.0),
    (15.3, 10.0, -12.0), (22.0, 0.1, -15.0), (40.0, 6.0, -20.0)])
def test_tabulated_force_equals_direct_quadrature(params, form, tip_depth, speed, dudt):
    p = params.updated({"model.traction_integral": form})
    res = PenetrationResistance(p)
    c = res.coefficients(tip_depth)
    rf = float(res.rate_factor(speed))
    normal = (float(c.lithostatic) + float(c.inertia) * speed ** 2
              + rf * float(c.strength_normal) + float(c.added_mass) * dudt)
    shear = rf * float(c.friction)
    want_normal, want_shear = direct_force(p, tip_depth, speed, dudt, form == "area_weighted")
    scale = abs(want_normal) + abs(want_shear)
    assert normal == pytest.approx(want_normal, rel=1e-6, abs=1e-7 * scale)
    assert shear == pytest.approx(want_shear, rel=1e-6, abs=1e-7 * scale)


def test_scalar_right_hand_side_equals_vectorised_forces(params):
    res = PenetrationResistance(params)
    acc = res.scalar_acceleration()
    rng = np.random.default_rng(1)
    d = np.concatenate([rng.uniform(0, 15.3, 200), rng.uniform(15.3, 60, 50)])
    u = rng.uniform(0, 35, d.size)
    vec, _, _ = res.forces(d, u)
    assert np.allclose([acc(di, ui) for di, ui in zip(d, u)], vec, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("area_weighted", [False, True])
def test_geometry_quadrature_converges(area_weighted):
    """Whole-body integrals: Gauss-Legendre panels in s converge to adaptive quadrature."""
    radius, length = 0.6, 15.3
    # Two-point rules on 2, 8 and 32 panels (4th order), then the production rule.
    rough = [geometry_table(radius, length, 4.0, area_weighted, panels=n, gauss_points=2).full
             for n in (2, 8, 32)]
    fine = geometry_table(radius, length, 4.0, area_weighted, panels=256).full
    from anchor_predictor.physics.models.sharma2019.resistance import surface_integrands
    for name in ("p", "p_log", "n", "s", "added"):
        exact, _ = quad(lambda s: float(surface_integrands(-radius / 2 + s * s, radius,
                                                           4 * radius, area_weighted)[name])
                        * 2 * s, 0.0, math.sqrt(length), epsabs=0, epsrel=1e-12, limit=400)
        assert fine[name] == pytest.approx(exact, rel=1e-10)
        errors = [abs(r[name] - exact) for r in rough]
        assert errors[0] > 10 * errors[1] > 100 * errors[2], (name, errors)


def test_table_interpolation_converges_with_panels(params):
    """Check that the spline in s converges: 64 -> 256 panels shrinks the error against 1024."""
    d = np.linspace(0.01, 15.2, 97)
    ref = PenetrationResistance(params, panels=1024).coefficients(d)
    errs = []
    for panels in (64, 256):
        c = PenetrationResistance(params, panels=panels).coefficients(d)
        errs.append(np.max(np.abs(c.strength_normal - ref.strength_normal))
                    / np.max(np.abs(ref.strength_normal)))
    assert errs[1] < errs[0] / 8
    assert errs[1] < 1e-7


def test_added_mass_is_the_dudt_part_of_the_force(params):
    res = PenetrationResistance(params)
    n1 = direct_force(params, 10.0, 12.0, 0.0, False)[0]
    n2 = direct_force(params, 10.0, 12.0, 5.0, False)[0]
    assert (n2 - n1) / 5.0 == pytest.approx(float(res.coefficients(10.0).added_mass), rel=1e-7)
