# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""soil.strength_scale: a multiplier on K and nothing else (docs/model.md C11)."""

import pytest

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.physics.models import solve_reference
from anchor_predictor.physics.models.sharma2019.resistance import PenetrationResistance
from anchor_predictor.physics.schema.specs import ParameterError

from ....helpers import PARAMS_FILE


@pytest.fixture(scope="module")
def base():
    return load_parameters(PARAMS_FILE).updated({"soil.mudline_strength": 2000.0})


def test_default_is_one_and_bounds_are_refused_in_one_line(base):
    assert base.soil_strength_scale == 1.0
    for bad, rule in ((0.0, "> 0"), (-1.0, "> 0"), (1e3, "<= 100"), (float("nan"), "> 0")):
        with pytest.raises(ParameterError) as err:
            base.updated({"soil.strength_scale": bad})
        text = str(err.value)
        assert text.startswith(f"soil.strength_scale = {bad!r}: must be a finite number")
        assert rule in text and "\n" not in text


def test_scale_two_equals_doubling_mudline_strength_and_gradient(base):
    """K = R_f scale (s_u0 + k d): scale 2 is exactly s_u0 -> 2 s_u0, k -> 2 k."""
    scaled = base.updated({"soil.strength_scale": 2.0})
    doubled = base.updated({"soil.mudline_strength": 2 * base.soil_mudline_strength,
                            "soil.strength_gradient": 2 * base.soil_strength_gradient})
    a, b = PenetrationResistance(scaled), PenetrationResistance(doubled)
    for d in (0.3, 7.0, 15.3, 30.0):
        ca, cb = a.coefficients(d), b.coefficients(d)
        for field in ("lithostatic", "inertia", "strength_normal", "friction", "added_mass"):
            assert float(getattr(ca, field)) == pytest.approx(float(getattr(cb, field)),
                                                              rel=1e-13)
    pa, pb = predict(scaled, impact_speed=20.0), predict(doubled, impact_speed=20.0)
    assert pa.final_depth == pytest.approx(pb.final_depth, rel=1e-12)
    assert pa.time_to_rest == pytest.approx(pb.time_to_rest, rel=1e-12)
    # A stronger site stops the anchor shallower.
    assert pa.final_depth < predict(base, impact_speed=20.0).final_depth


def test_scale_leaves_the_lithostatic_and_inertia_terms_alone(base):
    one = PenetrationResistance(base).coefficients(20.0)
    half = PenetrationResistance(base.updated({"soil.strength_scale": 0.5})).coefficients(20.0)
    assert float(half.lithostatic) == float(one.lithostatic)
    assert float(half.added_mass) == float(one.added_mass)
    assert float(half.strength_normal) == pytest.approx(0.5 * float(one.strength_normal),
                                                        rel=1e-13)


def test_reference_solver_agrees_with_a_scaled_site(base):
    params = base.updated({"soil.strength_scale": 1.7})
    direct = solve_reference(params, 15.0)
    fast = predict(params, impact_speed=15.0)
    assert direct.final_depth == pytest.approx(fast.final_depth, rel=1e-4)
    assert direct.time_to_rest == pytest.approx(fast.time_to_rest, rel=1e-4)
    assert direct.max_speed == pytest.approx(fast.max_speed, rel=1e-4)
    # Not trivially equal to the unscaled case.
    assert direct.final_depth < 0.9 * predict(base, impact_speed=15.0).final_depth
