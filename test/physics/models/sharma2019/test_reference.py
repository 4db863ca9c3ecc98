# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The straightforward solver (per-point quadrature + solve_ivp) against the fast path.

Agreement here checks the tabulation of resistance.py and the hand-written DOPRI5 of
motion.py against an implementation that shares only the per-point physics (clay, shape).
Each solve takes a few tenths of a second. The reference's own vectorised quadrature
(``gauss_kronrod``) is held here to scalar ``scipy.integrate.quad`` of the same physics
point by point (to the rule's exactness and per-integral error control in
test/physics/integrate/test_quadrature.py).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.physics import shape
from anchor_predictor.physics.models import solve_reference
from anchor_predictor.physics.models.sharma2019 import clay
from anchor_predictor.physics.models.sharma2019 import reference as direct_solver
from anchor_predictor.physics.models.sharma2019.resistance import PenetrationResistance

from ....helpers import REPO

LAYERED = REPO / "config" / "scenarios" / "layered_site.yaml"

FORMS = ("paper", "area_weighted")


@pytest.fixture(scope="module")
def base():
    return load_parameters(default_params_path())


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("impact_speed", [0.0, 20.0])
def test_final_depth_and_time_to_rest_agree_with_predict(base, form, impact_speed):
    params = base.updated({"model.traction_integral": form})
    direct = solve_reference(params, impact_speed)
    fast = predict(params, impact_speed=impact_speed)
    assert direct.final_depth == pytest.approx(fast.final_depth, rel=1e-4)
    assert direct.time_to_rest == pytest.approx(fast.time_to_rest, rel=1e-4)
    assert direct.max_speed == pytest.approx(fast.max_speed, rel=1e-4)
    assert direct.speed[-1] == 0.0 and direct.time[-1] == direct.time_to_rest
    assert direct.depth[-1] == direct.final_depth
    # Only rounding near the tip may stop an integral short of 1e-10, never by 1e-8.
    assert direct.quadrature_shortfall < 1e-8


@pytest.mark.parametrize("changes", [
    {"soil.mudline_strength": 5000.0},
    {"anchor.radius": 0.178, "anchor.length": 3.649, "anchor.mass": 2789.37,
     "soil.density": 1400.0, "soil.adhesion_factor": 0.22, "soil.rate_parameter": 0.23},
])
def test_agreement_with_mudline_strength_and_another_geometry(base, changes):
    """s_u0 > 0 (docs/model.md C9) and the Tyro 86 geometry, one impact speed each."""
    params = base.updated(changes)
    direct = solve_reference(params, 15.0)
    fast = predict(params, impact_speed=15.0)
    assert direct.final_depth == pytest.approx(fast.final_depth, rel=1e-4)
    assert direct.time_to_rest == pytest.approx(fast.time_to_rest, rel=1e-4)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("depth, speed", [(0.05, 2.0), (0.3, 5.0), (2.0, 10.0),
                                          (10.0, 20.0), (15.3, 3.0), (25.0, 0.1)])
def test_forces_agree_with_the_tables(base, form, depth, speed):
    """
    Check that the forces agree with the tables, pointwise.

    Pointwise: entering (d < length, cumulative tables), at full embedment, beyond;
    below and above the rate-law threshold 2 R gamma_ref = 0.204 m/s.

    Within a few centimetres of the tip the forces are tiny and the cubic splines of the
    tables are only good to ~1e-5 relative there, hence the absolute floor of 1e-9 of the
    weight (1 mN here) on the forces.
    """
    params = base.updated({"model.traction_integral": form})
    accel, normal, shear = direct_solver.DirectModel(params).forces(depth, speed)
    t_accel, t_normal, t_shear = (float(v) for v in
                                  PenetrationResistance(params).forces(depth, speed))
    floor = 1e-9 * params.anchor_mass * params.gravity
    assert accel == pytest.approx(t_accel, rel=1e-6, abs=1e-9)
    assert normal == pytest.approx(t_normal, rel=1e-6, abs=floor)
    assert shear == pytest.approx(t_shear, rel=1e-6, abs=floor)


def test_no_soil_force_at_the_mudline(base):
    model = direct_solver.DirectModel(base)
    accel, normal, shear = model.forces(0.0, 10.0)
    assert (normal, shear) == (0.0, 0.0)
    assert accel == pytest.approx(base.gravity)


def test_refuses_a_negative_impact_speed(base):
    with pytest.raises(ValueError, match="impact_speed"):
        solve_reference(base, -1.0)
    with pytest.raises(ValueError, match="impact_speed"):
        solve_reference(base, math.nan)


def test_the_soil_of_many_depths_is_the_soil_of_each():
    model = direct_solver.DirectModel(load_parameters(LAYERED))
    depths = np.array([0.0, 2.0, 4.0, 4.5, 5.0, 15.0, 29.999, 30.0, 47.0])
    many = model.soil_at(depths)
    for i, depth in enumerate(depths):
        assert tuple(float(column[i]) for column in many) == model.soil(float(depth))


def scalar_quad_integrals(model, depth, speed):
    """(N_0n, shear, M_a) as the solver did before: scalar points, one quad per integral."""
    p, radius, h = model.params, model.radius, depth + model.z_tip
    rate = model.rate_factor(speed)

    def surface(s):
        z = model.z_tip + s * s
        f, fp = float(shape.ovoid_radius(z, radius)), float(shape.ovoid_slope(z, radius))
        weight = math.sqrt(1.0 + fp * fp) if model.area_weighted else 1.0
        return z, f, fp, 2.0 * math.pi * f * weight * 2.0 * s

    def traction(s, part):
        z, f, fp, measure = surface(s)
        strength, slope, rho, far_field = model.soil(h - z)
        return measure * float(clay.profile_vertical_traction(
            z, far_field, speed, 0.0, radius, f, fp, model.plastic_radius, rho, rate,
            strength, slope, p.soil_adhesion_factor)[part])

    def added(s):
        z, f, fp, measure = surface(s)
        bracket = float(clay.pressure_bracket_terms(z, radius, model.plastic_radius, f)[0])
        return model.soil(h - z)[2] * bracket * fp / math.sqrt(1.0 + fp * fp) * measure

    length = min(model.z_tail, h) - model.z_tip
    edges = [0.0] + sorted(math.sqrt(h - k - model.z_tip) for k in model.kinks
                           if 0.0 < h - k - model.z_tip < length) + [math.sqrt(length)]
    return [sum(quad(g, a, b, epsabs=0.0, epsrel=1e-11, limit=200)[0]
                for a, b in zip(edges[:-1], edges[1:]))
            for g in (lambda s: traction(s, 0), lambda s: traction(s, 1), added)]


@pytest.mark.parametrize("site, form, depth, speed", [
    ("linear", "paper", 0.3, 5.0), ("linear", "paper", 10.0, 20.0),
    ("linear", "area_weighted", 28.0, 0.1), ("layered", "paper", 18.0, 5.0),
    ("layered", "area_weighted", 40.0, 12.0)])
def test_vectorised_quadrature_agrees_with_scalar_quad(base, site, form, depth, speed):
    """The layered points put three and two profile points on the body (split panels)."""
    params = (base if site == "linear" else load_parameters(LAYERED)).updated(
        {"model.traction_integral": form})
    model = direct_solver.DirectModel(params)
    normal, shear, added = scalar_quad_integrals(model, depth, speed)
    assert model.static_forces(depth, speed) == pytest.approx((normal, shear), rel=1e-11)
    assert model.added_mass(depth) == pytest.approx(added, rel=1e-11)
