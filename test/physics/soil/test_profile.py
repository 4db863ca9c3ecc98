# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Site soil profiles (docs/model.md C11).

Schema rules, the profile itself, the strength term of (2.18), the tabulated fast path
against the linear model and the plain solver.
"""

import math
import textwrap

import numpy as np
import pytest
from scipy.integrate import quad

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import parameters_from_yaml_text
from anchor_predictor.physics import shape
from anchor_predictor.physics.models import solve_reference
from anchor_predictor.physics.models.sharma2019 import clay, reference as reference_solver
from anchor_predictor.physics.models.sharma2019.resistance import PenetrationResistance
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.physics.soil.profile import SoilProfile

from ...helpers import PARAMS_FILE

# A soft crust over a stiffer layer, the density growing with depth.
LAYERED = {"soil.profile_depth": [0.0, 3.0, 3.5, 12.0, 25.0],
           "soil.profile_strength": [2000.0, 5000.0, 15000.0, 25000.0, 45000.0],
           "soil.profile_density": [1500.0, 1600.0, 1800.0, 1850.0, 1950.0]}
FIELDS = ("lithostatic", "inertia", "strength_normal", "friction", "added_mass")


@pytest.fixture(scope="module")
def base():
    return load_parameters(PARAMS_FILE).updated({"soil.mudline_strength": 3000.0})


def linear_as_profile(p, **extra):
    s0, k = p.soil_mudline_strength, p.soil_strength_gradient
    return p.updated({"soil.profile_depth": [0.0, 50.0],
                      "soil.profile_strength": [s0, s0 + 50.0 * k], **extra})


# -- schema ---------------------------------------------------------------------------

@pytest.mark.parametrize("changes,message", [
    ({"soil.profile_depth": [0.0, 5.0], "soil.profile_strength": [1.0]},
     "soil.profile_strength = [1.0]: must have as many values as soil.profile_depth (2), "
     "has 1"),
    ({"soil.profile_depth": [0.0, 5.0], "soil.profile_strength": [1.0, 2.0],
      "soil.profile_density": [1800.0]},
     "soil.profile_density = [1800.0]: must be empty or have as many values as "
     "soil.profile_depth (2), has 1"),
    ({"soil.profile_depth": [0.5, 5.0], "soil.profile_strength": [1.0, 2.0]},
     "soil.profile_depth = [0.5, 5.0]: must start at 0 (the mudline)"),
    ({"soil.profile_depth": [0.0, 5.0, 5.0], "soil.profile_strength": [1.0, 2.0, 3.0]},
     "soil.profile_depth = [0.0, 5.0, 5.0]: must be strictly increasing (5 follows 5)"),
    ({"soil.profile_depth": [0.0, math.nan], "soil.profile_strength": [1.0, 2.0]},
     "soil.profile_depth[1] = nan: each value must be a finite number >= 0 and <= 1000 (m)"),
    ({"soil.profile_depth": [0.0, 1.0], "soil.profile_strength": [1.0, -2.0]},
     "soil.profile_strength[1] = -2.0: each value must be a finite number >= 0"),
    ({"soil.profile_depth": [0.0, 1.0], "soil.profile_strength": [1.0, 2.0],
      "soil.profile_density": [1800.0, 9000.0]},
     "soil.profile_density[1] = 9000.0: each value must be a finite number > 0 and <= 5000"),
    ({"soil.profile_depth": "0, 5"},
     "soil.profile_depth = '0, 5': must be a list of at most 1000 finite numbers"),
    ({"soil.profile_depth": [0.0, "deep"], "soil.profile_strength": [1.0, 2.0]},
     "soil.profile_depth[1] = 'deep': each value must be a finite number >= 0 and <= 1000 "
     "(m), not str"),
    ({"soil.profile_depth": [0.0, True], "soil.profile_strength": [1.0, 2.0]},
     "soil.profile_depth[1] = True: each value must be a finite number"),
    ({"soil.profile_density": [1800.0]},
     "soil.profile_density = [1800.0]: must be empty or have as many values"),
])
def test_bad_profiles_are_refused_in_one_line(base, changes, message):
    with pytest.raises(ParameterError) as err:
        base.updated(changes)
    text = str(err.value)
    assert text.startswith(message), text
    assert "\n" not in text


def test_profile_arrays_from_a_ros2_parameter_file():
    text = textwrap.dedent("""
    /**:
      ros__parameters:
        anchor: {mass: 100000.0, radius: 0.6, length: 15.3}
        soil:
          density: 2000.0
          strength_gradient: 1500.0
          adhesion_factor: 0.4
          rate_parameter: 0.2
          profile_depth: [0.0, 3.0, 20.0]
          profile_strength: [1.0e3, 4.0e3, 3.0e4]
          profile_density: [1600.0, 1700.0, 1900.0]
    """)
    flat = parameters_from_yaml_text(text)
    from anchor_predictor.physics.schema.parameters import make_parameters
    p = make_parameters(flat)
    assert p.soil_profile_depth == (0.0, 3.0, 20.0)
    assert p.soil_profile_strength == (1e3, 4e3, 3e4)
    assert p.soil_profile_density == (1600.0, 1700.0, 1900.0)
    assert hash(p) == hash(make_parameters(flat))  # a cache key, as the linear set


# -- the profile ----------------------------------------------------------------------

def test_profile_interpolates_and_extrapolates_as_specified(base):
    prof = SoilProfile.from_parameters(base.updated({**LAYERED, "soil.strength_scale": 2.0}))
    # Hand-checked: linear between points, the last gradient below, density kept.
    assert prof.strength_at(1.5) == pytest.approx(2 * 3500.0)
    assert prof.strength_at(3.25) == pytest.approx(2 * 10000.0)
    assert prof.strength_at(35.0) == pytest.approx(2 * (45000.0 + 10 * 20000.0 / 13.0))
    assert prof.strength_slope_at(30.0) == pytest.approx(2 * 20000.0 / 13.0)
    assert prof.density_at(7.75) == pytest.approx(1825.0)
    assert prof.density_at(60.0) == 1950.0
    for d in (0.7, 3.2, 11.0, 40.0):
        weight, _ = quad(prof.density_at, 0.0, d, points=[3.0, 3.5, 12.0, 25.0],
                         epsabs=0, epsrel=1e-12)
        assert prof.lithostatic_at(d) == pytest.approx(base.gravity * weight, rel=1e-12)
    one = SoilProfile.from_parameters(base.updated({"soil.profile_depth": [0.0],
                                                    "soil.profile_strength": [7000.0]}))
    assert one.strength_at(80.0) == 7000.0 and one.strength_slope_at(80.0) == 0.0
    assert one.density_at(80.0) == base.soil_density


@pytest.mark.parametrize("z", [-0.25, 0.0, 0.4, 2.0, 8.0])
def test_strength_term_is_the_integral_of_2_17_with_the_local_gradient(z):
    """
    Check the strength term against the integral of (2.17) with the local gradient.

    (2.17) at fixed z depends on K and dK/dz there only; with K = R_f s_u(h - z) the
    pressure is sqrt3 R_f (2 s_u - z s_u') ln r~ (C11), checked against the linear
    (2.17) of a line tangent to the profile at that depth.
    """
    radius, h, u, dudt, rp, rf = 0.6, 10.0, 18.0, -7.5, 2.4, 1.3
    prof = SoilProfile.from_parameters(load_parameters(PARAMS_FILE).updated(LAYERED))
    d = h - z
    s_u, slope = float(prof.strength_at(d)), float(prof.strength_slope_at(d))
    rho, far = float(prof.density_at(d)), float(prof.lithostatic_at(d))
    f = float(shape.ovoid_radius(z, radius))
    integral, _ = quad(lambda r: clay.radial_pressure_gradient(
        r, z, h, u, dudt, radius, rho, rf, slope, s_u - slope * d), f, rp,
        epsabs=0, epsrel=1e-12)
    closed = clay.profile_surface_pressure(z, far, u, dudt, radius, f, rp, rho, rf, s_u,
                                           slope)
    assert closed == pytest.approx(far - integral, rel=1e-10)


# -- fast path ------------------------------------------------------------------------

@pytest.mark.parametrize("form", ["paper", "area_weighted"])
def test_a_profile_equal_to_the_linear_one_gives_the_linear_result(base, form):
    linear = base.updated({"model.traction_integral": form})
    profiled = linear_as_profile(linear, **{"soil.profile_density": [2000.0, 2000.0]})
    for u0 in (0.0, 10.0, 30.0):
        a, b = predict(linear, impact_speed=u0), predict(profiled, impact_speed=u0)
        for name in ("final_depth", "time_to_rest", "max_speed", "depth_at_max_speed"):
            assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-6), name
        assert not a.beyond_profile and not b.beyond_profile
    d = np.linspace(0.0, 90.0, 301)
    ca = PenetrationResistance(linear).coefficients(d)
    cb = PenetrationResistance(profiled).coefficients(d)
    for name in FIELDS:
        x, y = getattr(ca, name), getattr(cb, name)
        assert np.max(np.abs(y - x)) <= 1e-9 * np.max(np.abs(x)), name


def test_scalar_right_hand_side_equals_vectorised_forces_with_a_profile(base):
    res = PenetrationResistance(base.updated(LAYERED))
    acc = res.scalar_acceleration()
    rng = np.random.default_rng(3)
    d = np.concatenate([rng.uniform(0, 15.3, 100), rng.uniform(15.3, 40.3, 100),
                        rng.uniform(40.3, 80, 30), [15.3, 40.3]])
    u = rng.uniform(0, 35, d.size)
    vec, _, _ = res.forces(d, u)
    assert np.allclose([acc(di, ui) for di, ui in zip(d, u)], vec, rtol=1e-12, atol=1e-12)


def test_profile_tables_converge_with_the_depth_step(base):
    p = base.updated(LAYERED)
    d = np.linspace(15.3, 40.3, 211)
    fine = PenetrationResistance(p, depth_step=0.01).coefficients(d)
    errors = []
    for step in (0.4, 0.1):
        c = PenetrationResistance(p, depth_step=step).coefficients(d)
        errors.append(max(np.max(np.abs(getattr(c, f) - getattr(fine, f)))
                          / np.max(np.abs(getattr(fine, f))) for f in FIELDS))
    # Second order (a kink passing the tail makes a jump in the second derivative),
    # small: the default step (0.15 m here) moves final depths by < 5e-6 relative.
    assert errors[1] < errors[0] / 8 and errors[1] < 2e-5, errors


@pytest.mark.parametrize("depth, speed", [(0.5, 3.0), (3.2, 10.0), (10.0, 5.0),
                                          (15.3, 5.0), (18.0, 5.0), (28.0, 0.1),
                                          (50.0, 2.0)])
def test_forces_agree_with_the_plain_solver_pointwise(base, depth, speed):
    params = base.updated(LAYERED)
    want = reference_solver.DirectModel(params).forces(depth, speed)
    got = [float(v) for v in PenetrationResistance(params).forces(depth, speed)]
    floor = 1e-9 * params.anchor_mass * params.gravity
    # The acceleration is weight minus resistance: its error is the force error over
    # the mass, bounded here by 1e-5 g.
    assert got[0] == pytest.approx(want[0], rel=1e-5, abs=1e-5 * params.gravity)
    assert got[1] == pytest.approx(want[1], rel=1e-5, abs=floor)
    assert got[2] == pytest.approx(want[2], rel=1e-5, abs=floor)


@pytest.mark.parametrize("impact_speed", [5.0, 25.0])
def test_layered_site_agrees_with_the_plain_solver(base, impact_speed):
    params = base.updated(LAYERED)
    direct = solve_reference(params, impact_speed)
    fast = predict(params, impact_speed=impact_speed)
    assert fast.final_depth == pytest.approx(direct.final_depth, rel=1e-4)
    assert fast.time_to_rest == pytest.approx(direct.time_to_rest, rel=1e-4)
    assert fast.max_speed == pytest.approx(direct.max_speed, rel=1e-4)
    # The profile matters: the same site as a line through its ends is another result.
    assert abs(fast.final_depth / predict(base, impact_speed=impact_speed).final_depth
               - 1.0) > 0.02


def test_beyond_profile_reports_an_extrapolated_final_depth(base):
    deep = predict(base.updated(LAYERED), impact_speed=20.0)
    assert deep.final_depth > 25.0 and deep.beyond_profile
    longer = {**LAYERED, "soil.profile_depth": LAYERED["soil.profile_depth"][:-1] + [60.0]}
    shallow = predict(base.updated(longer), impact_speed=20.0)
    assert shallow.final_depth < 60.0 and not shallow.beyond_profile
    assert not predict(base, impact_speed=20.0).beyond_profile  # no profile, no flag


def test_a_stiffer_layer_stops_the_anchor_near_it(base):
    """
    Check that a stiffer layer stops the anchor near it.

    A soft crust over a layer 20x stronger: the tip comes to rest in the layer, and
    a stronger layer (strength_scale) gives a shallower rest.
    """
    crust = {"soil.profile_depth": [0.0, 10.0, 10.5],
             "soil.profile_strength": [1000.0, 2000.0, 200000.0]}
    soft = predict(base.updated(crust), impact_speed=10.0)
    assert 10.0 < soft.final_depth < 16.0
    stronger = predict(base.updated({**crust, "soil.strength_scale": 1.5}), impact_speed=10.0)
    assert stronger.final_depth < soft.final_depth
