# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Release to rest: the water phase and re-prediction from measured states.

The free fall through the water against its closed form, and re-prediction from any
measured state along a predicted profile.
"""

import math

import numpy as np
import pytest

from anchor_predictor.model import PredictionError, predict
from anchor_predictor.physics import shape
from anchor_predictor.physics.anchor import water
from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.physics.integrate import scalar as motion


def test_water_coefficients_from_parameters(params):
    col = WaterColumn.from_parameters(params)
    volume = shape.displaced_volume(params.anchor_radius, params.anchor_length,
                                    params.anchor_volume)
    assert volume == pytest.approx(16.745, rel=1e-3)  # Rankine ovoid, R = 0.6, 15.3 m
    assert col.submerged_weight_n == pytest.approx((1e5 - 1025 * volume) * 9.81)
    assert col.effective_mass_kg == pytest.approx(1e5 + 0.02 * 1025 * volume)
    assert col.drag_factor_kg_m == pytest.approx(0.5 * 1025 * 0.7 * math.pi * 0.36)
    explicit = params.updated({"anchor.volume": 12.0})
    assert shape.displaced_volume(explicit.anchor_radius, explicit.anchor_length,
                                  explicit.anchor_volume) == 12.0


@pytest.mark.parametrize("height", [0.5, 10.0, 40.0, 150.0])
@pytest.mark.parametrize("start_speed", [0.0, 8.0, 45.0, 70.0])
def test_water_phase_matches_closed_form(params, height, start_speed):
    """
    Check the water phase against its closed form.

    u^2 = v_t^2 + (u0^2 - v_t^2) exp(-rho_w C_D A s / m_eff) at the mudline, to 1e-6;
    covers starts below and above the terminal speed (44.8 m/s here).
    """
    col = WaterColumn.from_parameters(params)
    r = predict(params, drop_height=height, speed=start_speed)
    expected = float(col.speed_after_distance(start_speed, height))
    assert r.impact_speed == pytest.approx(expected, rel=1e-6)
    # Every water sample lies on the closed form too.
    prof = r.profile
    wet = prof.phase == "water"
    fallen = prof.depth[wet] + height
    assert np.allclose(prof.speed[wet], col.speed_after_distance(start_speed, fallen),
                       rtol=1e-6)
    assert 40.0 < col.terminal_speed() < 47.0


def test_time_to_impact_matches_closed_form(params):
    """From rest: u = v_t tanh(a t / v_t), s = (v_t^2 / a) ln cosh(a t / v_t), a = W/m_eff."""
    col = WaterColumn.from_parameters(params)
    vt, a = col.terminal_speed(), col.submerged_weight_n / col.effective_mass_kg
    for height in (5.0, 60.0):
        r = predict(params, drop_height=height)
        t = vt / a * math.acosh(math.exp(height * a / vt ** 2))
        assert r.time_to_impact == pytest.approx(t, rel=1e-6)


def test_released_anchor_approaches_but_never_exceeds_terminal_speed(params):
    vt = WaterColumn.from_parameters(params).terminal_speed()
    impacts = []
    for height in (10.0, 50.0, 150.0, 2000.0):
        r = predict(params, drop_height=height, water_samples=400)
        wet = r.profile.phase == "water"
        assert np.all(r.profile.speed[wet] < vt)
        assert np.all(np.diff(r.profile.speed[wet]) > 0)
        assert r.impact_speed < vt
        impacts.append(r.impact_speed)
    assert np.all(np.diff(impacts) > 0)
    assert impacts[-1] == pytest.approx(vt, rel=1e-4)
    # From above the terminal speed it slows towards it, never below.
    r = predict(params, drop_height=200.0, speed=70.0)
    assert vt < r.impact_speed < 70.0


def test_drop_height_zero_is_exactly_the_impact_speed_prediction(params):
    for u0 in (0.0, 12.5, 30.0):
        a = predict(params, impact_speed=u0)
        b = predict(params, drop_height=0.0, speed=u0)
        for name in ("final_depth", "time_to_rest", "max_speed", "depth_at_max_speed",
                     "impact_speed", "time_to_impact", "start_depth", "start_speed"):
            assert getattr(a, name) == getattr(b, name), name
        for name in ("time", "depth", "speed", "acceleration", "normal_force",
                     "shear_force", "phase"):
            assert np.array_equal(getattr(a.profile, name), getattr(b.profile, name)), name


def test_continuous_profile_through_both_phases(params):
    r = predict(params, drop_height=30.0, samples=101, water_samples=50)
    prof = r.profile
    assert list(prof.phase[:50]) == ["water"] * 50 and list(prof.phase[50:]) == ["soil"] * 101
    assert np.all(np.diff(prof.time) > 0)
    assert np.all(np.diff(prof.depth) >= 0)
    assert prof.depth[0] == -30.0 and np.all(prof.depth[:50] < 0)
    assert prof.depth[50] == 0.0 and prof.time[50] == pytest.approx(r.time_to_impact)
    assert prof.speed[50] == r.impact_speed
    assert np.all(prof.normal_force[:50] == 0) and np.all(prof.shear_force[:50] == 0)
    assert r.drop_height == 30.0 and r.final_depth > predict(
        params, impact_speed=0.0).final_depth


def _restart(params, depth, speed):
    if depth < 0:
        return predict(params, drop_height=-depth, speed=speed)
    return predict(params, tip_depth=depth, speed=speed)


@pytest.mark.parametrize("start", [dict(drop_height=25.0), dict(drop_height=80.0, speed=5.0),
                                   dict(drop_height=3.0, speed=30.0),
                                   dict(impact_speed=15.0)])
def test_repredicting_from_any_sample_agrees(params, start):
    """
    Check that re-predicting from any sample agrees.

    Take sample states along a profile (water and soil), predict again from each: the
    final depth and the remaining time agree with the first prediction to 1e-4.
    """
    first = predict(params, **start, samples=61, water_samples=30)
    prof = first.profile
    for i in range(0, len(prof.time), 3):
        again = _restart(params, float(prof.depth[i]), float(prof.speed[i]))
        assert again.final_depth == pytest.approx(first.final_depth, rel=1e-4)
        remaining = first.time_to_rest - float(prof.time[i])
        assert again.time_to_rest == pytest.approx(remaining, rel=1e-4, abs=1e-6)
        if prof.phase[i] == "water":
            assert again.impact_speed == pytest.approx(first.impact_speed, rel=1e-4)


def test_anchor_lighter_than_water_is_refused_before_predicting(params):
    from anchor_predictor.physics.schema.specs import ParameterError
    with pytest.raises(ParameterError, match="does not sink"):
        params.updated({"anchor.mass": 15000.0})


def test_no_drag_falls_freely(params):
    no_drag = params.updated({"anchor.drag_coefficient": 0.0})
    col = WaterColumn.from_parameters(no_drag)
    r = predict(no_drag, drop_height=20.0)
    assert r.impact_speed == pytest.approx(
        math.sqrt(2 * col.submerged_weight_n / col.effective_mass_kg * 20.0), rel=1e-6)
    assert col.terminal_speed() == math.inf


def test_water_phase_depends_only_on_what_the_limits_statement_says(params):
    """
    Check that the water phase depends only on what the limits statement says.

    water.py states the free fall uses m, V, rho_w, C_D, C_a, R and g, and leaves out the
    line, tilt, wake and current. So no soil parameter changes the impact, and the
    statement is there for the user to read.
    """
    base = predict(params, drop_height=40.0)
    soft = predict(params.updated({"soil.strength_gradient": 500.0, "soil.density": 1500.0,
                                   "soil.adhesion_factor": 0.2}), drop_height=40.0)
    assert soft.impact_speed == base.impact_speed
    assert soft.time_to_impact == base.time_to_impact
    assert soft.final_depth > base.final_depth
    doc = water.__doc__.lower()
    for left_out in ("installation line", "tilt", "wake", "current", "reynolds"):
        assert left_out in doc


def test_water_solver_event_is_exact_at_the_mudline(params):
    col = WaterColumn.from_parameters(params)
    traj, index = motion.integrate(col.scalar_acceleration(), -12.0, 0.0,
                                   [motion.Crossing(0, 0.0, +1)], t_max=100.0)
    assert index == 0 and traj.d[-1] == 0.0


def test_bad_release_states(params):
    with pytest.raises(PredictionError, match="drop_height = -1.0 m: must be >= 0"):
        predict(params, drop_height=-1.0)
    with pytest.raises(PredictionError, match="speed = nan: must be a finite number"):
        predict(params, drop_height=1.0, speed=float("nan"))
