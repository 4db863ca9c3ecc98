# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Predictions from the mudline.

docs/model.md's reference table, the paper's section-3 claims, the solver against scipy, and
the API's contract.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from anchor_predictor.model import PredictionError, load_parameters, predict
from anchor_predictor.physics.integrate import scalar as motion
from anchor_predictor.physics.models import soil_model
from anchor_predictor.physics.models.sharma2019.resistance import PenetrationResistance

from ..helpers import PARAMS_FILE

# docs/model.md, "Reference values": U0 -> (depth, time, max speed) paper; (depth, time) area.
REFERENCE = {
    0: ((30.41, 3.716, 13.63), (27.42, 3.562)),
    10: ((33.56, 2.857, 16.91), (30.48, 2.707)),
    20: ((40.71, 2.392, 24.29), (37.25, 2.259)),
    30: ((49.39, 2.154, 33.16), (45.30, 2.033)),
}


@pytest.mark.parametrize("u0", sorted(REFERENCE))
def test_reference_table_paper_form(params, u0):
    (depth, time, vmax), _ = REFERENCE[u0]
    r = predict(params, impact_speed=u0)
    assert r.final_depth == pytest.approx(depth, rel=5e-3)
    assert r.time_to_rest == pytest.approx(time, rel=5e-3)
    assert r.max_speed == pytest.approx(vmax, rel=5e-3)


@pytest.mark.parametrize("u0", sorted(REFERENCE))
def test_reference_table_area_weighted_form(params, u0):
    _, (depth, time) = REFERENCE[u0]
    r = predict(params.updated({"model.traction_integral": "area_weighted"}), impact_speed=u0)
    assert r.final_depth == pytest.approx(depth, rel=5e-3)
    assert r.time_to_rest == pytest.approx(time, rel=5e-3)


def test_surface_forms_differ_by_about_ten_percent(params):
    paper = predict(params, impact_speed=20).final_depth
    area = predict(params.updated({"model.traction_integral": "area_weighted"}),
                   impact_speed=20).final_depth
    assert 0.05 < (paper - area) / paper < 0.15


@pytest.mark.parametrize("u0", [0.0, 5.0, 20.0, 30.0])
def test_speed_grows_peaks_then_falls_to_zero(params, u0):
    r = predict(params, impact_speed=u0)
    i = int(np.argmax(r.speed))
    assert 0 < i < len(r.speed) - 1
    assert np.all(np.diff(r.speed[: i + 1]) > 0)
    assert np.all(np.diff(r.speed[i:]) < 0)
    assert r.speed[-1] == 0.0 and r.max_speed >= r.speed.max()
    assert r.depth_at_max_speed == pytest.approx(np.interp(r.max_speed, r.speed[: i + 1],
                                                           r.depth[: i + 1]), abs=0.5)


def test_faster_impact_goes_deeper_and_stops_earlier(params):
    results = [predict(params, impact_speed=u) for u in (0, 5, 10, 15, 20, 25, 30)]
    depths = [r.final_depth for r in results]
    times = [r.time_to_rest for r in results]
    assert np.all(np.diff(depths) > 0)
    assert np.all(np.diff(times) < 0)
    # "This maximum is reached earlier for anchors whose impact speed is greater."
    t_peak = [r.time[np.argmax(r.speed)] for r in results]
    assert np.all(np.diff(t_peak) <= 0)


@pytest.mark.parametrize("u0", [10.0, 20.0, 30.0])
def test_shear_exceeds_normal_over_most_of_the_run(params, u0):
    """
    Check that shear exceeds normal resistance over most of the run.

    Section 3: shear and normal resistance are comparable, the former greater, for
    the most part of the run.
    """
    r = predict(params, impact_speed=u0, samples=801)
    prof = r.profile
    moving = prof.speed > 0.05 * r.max_speed
    assert np.mean(prof.shear_force[moving] > prof.normal_force[moving]) > 0.6
    late = prof.time > prof.time[np.argmax(prof.speed)]
    assert np.all(prof.shear_force[late] > prof.normal_force[late])
    assert np.all(prof.shear_force[late] < 2.0 * prof.normal_force[late])


@pytest.mark.parametrize("u0", [10.0, 20.0, 30.0])
def test_rate_enhancement_peaks_with_speed(params, u0):
    """
    Check what peaks at peak speed: the rate enhancement R_f, not both resistances.

    Section 3 also says both resistances peak at peak speed.

    That cannot hold literally: N = m (g - du/dt) equals m g at peak speed and must exceed it for
    the anchor to stop, so the total peaks at the peak deceleration (late in docs/model.md's
    reference motion). What does peak at peak speed is the rate enhancement R_f of the strength:
    the shear resistance relative to its static value at the same depth.
    """
    r = predict(params, impact_speed=u0, samples=801)
    prof = r.profile
    i_peak = int(np.argmax(prof.speed))
    static_shear = PenetrationResistance(params).coefficients(prof.depth).friction
    embedded = prof.depth > 0.5
    amplification = prof.shear_force[embedded] / static_shear[embedded]
    assert prof.time[embedded][np.argmax(amplification)] == pytest.approx(
        prof.time[i_peak], abs=2 * (prof.time[1] - prof.time[0]))


def test_shear_dominance_grows_with_impact_speed(params):
    """
    Check that the shear's dominance grows with the impact speed.

    At low impact speeds the claim 'shear greater for the most part' is marginal: the
    share of the moving run with shear > normal is about one half at U0 = 0 and grows
    with the impact speed (the rate effect acts on the strength, not the pressure).
    """
    shares = []
    for u0 in (0.0, 5.0, 10.0, 20.0, 30.0):
        r = predict(params, impact_speed=u0, samples=801)
        prof = r.profile
        moving = prof.speed > 0.05 * r.max_speed
        shares.append(np.mean(prof.shear_force[moving] > prof.normal_force[moving]))
    assert np.all(np.diff(shares) > 0), shares
    assert 0.4 < shares[0] < 0.6 and shares[-1] > 0.8


@pytest.mark.parametrize("form", ["paper", "area_weighted"])
def test_forces_balance_the_motion(params, form):
    """
    Check that the profile's forces balance its motion.

    The profile's forces and du/dt at its own states (d, u) are the model's, evaluated
    independently: the reference solver's per-point quadrature of the tractions (2.14),
    (2.15) and the added mass (none of resistance.py), with the added-mass reaction
    M_a du/dt at the profile's du/dt in the normal part.
    """
    from anchor_predictor.physics.models.sharma2019.reference import DirectModel

    p = params.updated({"model.traction_integral": form})
    prof = predict(p, impact_speed=20).profile
    direct = DirectModel(p)
    n = len(prof.time)
    for i in sorted({1, n // 8, n // 3, n // 2, (3 * n) // 4, n - 2, n - 1}):
        d, u, a = float(prof.depth[i]), float(prof.speed[i]), float(prof.acceleration[i])
        assert a == pytest.approx(direct.acceleration(d, u), rel=1e-6, abs=1e-6), i
        normal0, shear = direct.static_forces(d, u)
        normal = normal0 + direct.added_mass(d) * a
        assert prof.normal_force[i] == pytest.approx(normal, rel=1e-6), i
        assert prof.shear_force[i] == pytest.approx(shear, rel=1e-6), i


def test_profile_grid_and_units(params):
    r = predict(params, impact_speed=20, samples=51)
    assert len(r.time) == len(r.depth) == len(r.speed) == 51
    assert r.time[0] == 0.0 and r.time[-1] == r.time_to_rest
    assert np.allclose(np.diff(r.time), r.time_to_rest / 50)
    assert r.depth[0] == 0.0 and r.depth[-1] == r.final_depth
    assert r.speed[0] == 20.0 and set(r.profile.phase) == {"soil"}
    assert r.impact_speed == 20.0 and r.time_to_impact == 0.0


def test_solver_matches_scipy_solve_ivp_on_the_same_right_hand_side(params):
    res = PenetrationResistance(params)
    acc = res.scalar_acceleration()

    def stop(t, y):
        return y[1]
    stop.terminal, stop.direction = True, -1
    for u0 in (0.0, 20.0):
        ref = solve_ivp(lambda t, y: (y[1], acc(y[0], y[1])), (0, 50), [0.0, u0],
                        method="DOP853", rtol=1e-12, atol=1e-12, events=stop,
                        dense_output=True)
        r = predict(params, impact_speed=u0)
        assert r.final_depth == pytest.approx(ref.y_events[0][0][0], rel=2e-6)
        assert r.time_to_rest == pytest.approx(ref.t_events[0][0], rel=2e-6)
        d_ref, u_ref = ref.sol(r.time)
        assert np.allclose(r.depth, d_ref, rtol=0, atol=1e-4)
        assert np.allclose(r.speed, u_ref, rtol=0, atol=1e-4)


@pytest.mark.parametrize("scenario", [None, "finned_dpa.yaml", "layered_site.yaml"])
@pytest.mark.parametrize("kind", ["sharma2019", "bearing_friction"])
def test_the_scalar_right_hand_side_is_plain_floats_everywhere(params, scenario, kind):
    """
    Check that du/dt is a Python float in every range of depth and speed.

    At the mudline, entering, on a site profile's range and beyond, below and above the
    rate law's threshold: a numpy scalar here would make every DOPRI step's arithmetic
    numpy-scalar arithmetic (twice the cost of a step, with the same numbers).
    """
    base = params if scenario is None else load_parameters(
        PARAMS_FILE.parent / "scenarios" / scenario)
    p = base.updated({"model.kind": kind})
    acc = soil_model(p).resistance(p).scalar_acceleration()
    depths = [0.0, 1e-3, 0.5 * base.anchor_length, base.anchor_length,
              base.anchor_length + 2.0, 3.0 * base.anchor_length, 200.0]
    for d in depths:
        for u in (0.0, 0.05, 1.0, 20.0):
            assert type(acc(d, u)) is float, (d, u, type(acc(d, u)))


def test_dopri_solves_a_linear_oscillator_exactly():
    """
    Check that the DOPRI5 solver solves a linear oscillator exactly.

    d'' = -w^2 d from rest at d = 1: u = -w sin(w t) reaches 0 again at t = pi / w.
    """
    w = 2.0
    traj, index = motion.integrate(lambda d, u: -w * w * d, 1.0, 0.0,
                                   [motion.Crossing(1, 0.0, +1)], t_max=10.0,
                                   rtol=1e-10, atol=(1e-12, 1e-12))
    assert index == 0
    assert traj.t_end == pytest.approx(math.pi / w, rel=1e-9)
    assert traj.d[-1] == pytest.approx(-1.0, rel=1e-8)
    t = np.linspace(0, traj.t_end, 37)
    d, u = traj.sample(t)
    assert np.allclose(d, np.cos(w * t), atol=1e-7)
    assert np.allclose(u, -w * np.sin(w * t), atol=1e-7)


def test_stop_is_located_accurately(params):
    """At the reported stop the speed is zero and the deceleration is the model's."""
    r = predict(params, impact_speed=20)
    acc = PenetrationResistance(params).scalar_acceleration()
    a_end = acc(r.final_depth, 0.0)
    assert a_end < 0
    # Stepping back by dt from the stop on the dense profile gives u ~ -a dt.
    dt = r.time[-1] - r.time[-2]
    assert r.speed[-2] == pytest.approx(-a_end * dt, rel=0.05)


def test_start_in_soil_and_resting_state(params):
    r = predict(params, impact_speed=20)
    mid = len(r.time) // 3
    again = predict(params, tip_depth=float(r.depth[mid]), speed=float(r.speed[mid]))
    assert again.final_depth == pytest.approx(r.final_depth, rel=1e-5)
    assert again.impact_speed is None and again.time_to_impact is None
    # At rest deep in the soil, the static resistance carries the weight: it stays.
    rest = predict(params, tip_depth=r.final_depth, speed=0.0)
    assert rest.final_depth == r.final_depth and rest.time_to_rest == 0.0
    m, g = params.anchor_mass, params.gravity
    assert np.allclose(rest.profile.normal_force + rest.profile.shear_force, m * g)


@pytest.mark.parametrize("kwargs,match", [
    (dict(impact_speed=-1.0), "impact_speed = -1.0 m/s: must be >= 0"),
    (dict(impact_speed=float("nan")), "impact_speed = nan: must be a finite number"),
    (dict(impact_speed="fast"), "impact_speed = 'fast': must be a finite number"),
    (dict(drop_height=-2.0), "drop_height = -2.0 m: must be >= 0"),
    (dict(drop_height=float("inf")), "drop_height = inf: must be a finite number"),
    (dict(tip_depth=-0.5, speed=1.0), "tip_depth = -0.5 m: must be >= 0"),
    (dict(drop_height=5.0, speed=-3.0), "speed = -3.0 m/s: must be >= 0"),
    (dict(), "give exactly one of impact_speed, drop_height, tip_depth"),
    (dict(impact_speed=3.0, drop_height=2.0), "give exactly one of"),
    (dict(impact_speed=3.0, speed=2.0), "speed goes with drop_height or tip_depth"),
])
def test_bad_start_states_are_refused_clearly(params, kwargs, match):
    with pytest.raises(PredictionError, match=match.replace("(", r"\(").replace(")", r"\)")):
        predict(params, **kwargs)


def test_soil_too_weak_to_stop_the_anchor_is_an_error(params):
    # Without strength only the lithostatic pressure on the nose resists (docs/model.md C6).
    # (The lightest soil the schema allows, just denser than the water, and a heavy anchor.)
    weak = params.updated({"soil.strength_gradient": 0.0, "soil.density": 1026.0,
                           "anchor.mass": 1e6})
    with pytest.raises(PredictionError, match="does not come to rest within 1000 m"):
        predict(weak, impact_speed=20)


def test_mudline_strength_slows_the_anchor(params):
    base = predict(params, impact_speed=20).final_depth
    stiffer = predict(params.updated({"soil.mudline_strength": 5000.0}), impact_speed=20)
    assert stiffer.final_depth < base


def test_max_speed_and_its_depth_match_an_event_on_zero_acceleration(params):
    acc = PenetrationResistance(params).scalar_acceleration()

    def peak(t, y):
        return acc(y[0], y[1])
    peak.terminal, peak.direction = True, -1
    for u0 in (0.0, 20.0):
        ref = solve_ivp(lambda t, y: (y[1], acc(y[0], y[1])), (0, 50), [0.0, u0],
                        method="DOP853", rtol=1e-12, atol=1e-12, events=peak)
        r = predict(params, impact_speed=u0)
        assert r.max_speed == pytest.approx(ref.y_events[0][0][1], rel=1e-6)
        assert r.depth_at_max_speed == pytest.approx(ref.y_events[0][0][0], abs=1e-4)


@pytest.mark.parametrize("changes", [
    {"soil.strength_gradient": 1e6}, {"soil.mudline_strength": 1e7},
    {"soil.reference_strain_rate": 1e-6}, {"soil.rate_parameter": 5.0},
    {"anchor.radius": 1e-3, "anchor.length": 1.0, "anchor.mass": 1.0},
    {"anchor.mass": 1e7, "soil.strength_gradient": 0.0, "soil.density": 1025.001},
])
def test_extreme_allowed_parameters_end_with_a_result_or_a_clear_error(params, changes):
    """
    Check that extreme allowed parameters end with a result or a clear error.

    Every value the schema accepts either predicts to rest or raises PredictionError
    (no hang: a stalled step size or a non-finite acceleration is reported).
    """
    p = params.updated(changes)
    for start in (dict(impact_speed=30.0), dict(drop_height=50.0), dict(impact_speed=0.0)):
        try:
            r = predict(p, **start)
        except PredictionError as exc:
            assert str(exc) and "\n" not in str(exc)
        else:
            assert r.speed[-1] == 0.0 and math.isfinite(r.final_depth)


def test_start_limits_and_deep_starts(params):
    with pytest.raises(PredictionError, match=r"impact_speed = 1e\+300 m/s: must be <= 500"):
        predict(params, impact_speed=1e300)
    with pytest.raises(PredictionError, match="drop_height = 20000.0 m: must be <= 12000"):
        predict(params, drop_height=20000.0)
    # The 1000 m soil limit counts from the start, not from the mudline.
    deep = predict(params, tip_depth=1500.0, speed=1.0)
    assert deep.final_depth > 1500.0 and deep.time_to_rest < 1.0


def test_a_slender_anchor_is_resolved_at_the_nose():
    """
    Check that a slender anchor is resolved at the nose.

    The table's panels follow the slenderness: R = 1 cm on 15 m matches quadrature
    (with a fixed 256 panels the nose forces were 1e-3 off).
    """
    from .models.sharma2019.test_resistance import direct_force
    p = load_parameters(PARAMS_FILE).updated({"anchor.radius": 0.01, "anchor.mass": 50.0})
    res = PenetrationResistance(p)
    for d in (0.005, 0.01, 0.05, 3.0):
        c = res.coefficients(d)
        rf = float(res.rate_factor(10.0))
        normal = (float(c.lithostatic) + float(c.inertia) * 100.0
                  + rf * float(c.strength_normal))
        want_normal, want_shear = direct_force(p, d, 10.0, 0.0, False)
        # Half a radius into the soil the friction is a fraction of a newton: 1e-4 there.
        tol = 1e-4 if d < 0.01 else 1e-5
        assert normal == pytest.approx(want_normal, rel=tol)
        assert rf * float(c.friction) == pytest.approx(want_shear, rel=tol)


def test_rate_factor_is_one_for_upward_speed_in_both_paths(params):
    res = PenetrationResistance(params)
    assert float(res.rate_factor(-10.0)) == 1.0
    acc = res.scalar_acceleration()
    a_vec, _, _ = res.forces(20.0, -10.0)
    assert acc(20.0, -10.0) == pytest.approx(float(a_vec), rel=1e-12)
