# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The pure tracker: validation, pairing, time jumps, coalescing, soil messages, health."""

import math
import threading

import numpy as np
import pytest

from anchor_predictor.model import predict
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.tracking import (ERROR, OK, WARN, InputRejected, Settings, Tracker,
                                       parse_soil)
from test.tracking_feed import fed, MS, S, T0


@pytest.fixture
def tracker(params):
    return Tracker(params, Settings(input_timeout=2.0, max_skew=0.05))


def take(tracker):
    request = tracker.take(timeout=0)
    assert request is not None
    return request


def test_first_height_without_speed_is_hanging_at_rest(tracker):
    outcome = tracker.height(T0, 30.0, now_ns=T0)
    assert outcome.accepted and outcome.requested
    request = take(tracker)
    assert (request.drop_height, request.speed, request.speed_stamp_ns) == (30.0, 0.0, None)
    assert request.stamp_ns == T0


def test_pairs_nearest_speed_within_skew_and_stamps_newest(tracker):
    tracker.speed(T0 - 40_000_000, -3.0, now_ns=T0)   # 40 ms before the height
    tracker.speed(T0 + 10_000_000, -4.0, now_ns=T0)   # 10 ms after: nearest
    tracker.height(T0, 25.0, now_ns=T0 + 10_000_000)
    request = take(tracker)
    assert (request.drop_height, request.speed) == (25.0, 4.0)
    assert request.stamp_ns == T0 + 10_000_000


def test_speed_too_far_from_height_gives_no_prediction_and_warns(tracker):
    tracker.speed(T0, -3.0, now_ns=T0)
    tracker.height(T0 + 200_000_000, 25.0, now_ns=T0 + 200_000_000)
    assert tracker.take(timeout=0) is None
    # The height waits node.max_skew for a speed sample at or after its stamp (no
    # warning meanwhile, see tracking/test_timing.py); then it is not paired.
    assert tracker.status(T0 + 200_000_000).level == OK
    status = tracker.status(T0 + 260_000_000)
    assert status.level == WARN and "not paired" in status.message


def test_heave_within_tolerance_is_rest_beyond_is_rejected(tracker):
    assert tracker.speed(T0, 0.4, now_ns=T0).accepted
    tracker.height(T0, 30.0, now_ns=T0)
    assert take(tracker).speed == 0.0
    outcome = tracker.speed(T0 + 1, 2.0, now_ns=T0)
    assert not outcome.accepted and "upward_speed_tolerance" in outcome.reason
    assert tracker.rejected_by_kind["speed"] == 1


@pytest.mark.parametrize("kind,value,words", [
    ("height", float("nan"), "finite"),      # +-Inf: REP 117 (tracking/test_altimeter.py)
    ("height", -0.5, ">= 0"), ("height", "ten", "number"),
    ("speed", float("nan"), "finite"), ("speed", float("-inf"), "finite"),
])
def test_bad_measurements_rejected_with_reason_and_last_state_kept(tracker, kind, value,
                                                                   words):
    tracker.height(T0, 20.0, now_ns=T0)
    take(tracker)
    outcome = getattr(tracker, kind)(T0 + 1000, value, now_ns=T0)
    assert not outcome.accepted and words in outcome.reason
    assert tracker.take(timeout=0) is None
    status = tracker.status(T0)
    assert status.level == WARN and status.message.startswith(
        ("drop_height" if kind == "height" else "speed") + " rejected")
    assert dict(status.values)["inputs_rejected"] == "1"


def test_range_outside_declared_sensor_span_rejected(tracker):
    outcome = tracker.height(T0, 150.0, now_ns=T0, min_range=0.0, max_range=100.0)
    assert not outcome.accepted and "span" in outcome.reason
    assert tracker.height(T0, 50.0, now_ns=T0, min_range=0.0, max_range=100.0).accepted
    # An undeclared span (both 0, the message default) is not a limit (3 s later, so
    # that the height gate does not compare with the 50 m of before).
    assert tracker.height(T0 + 3 * S, 150.0, now_ns=T0 + 3 * S, min_range=0.0,
                          max_range=0.0).accepted


def test_unstamped_and_stale_and_future_inputs_rejected(tracker):
    assert "unstamped" in tracker.height(0, 10.0, now_ns=T0).reason
    assert "stale" in tracker.height(T0 - 3 * S, 10.0, now_ns=T0).reason
    assert "ahead" in tracker.speed(T0 + 3 * S, -1.0, now_ns=T0).reason
    assert tracker.take(timeout=0) is None


def test_no_clock_yet_skips_age_checks(tracker):
    assert tracker.height(5 * S, 10.0, now_ns=0).accepted
    assert take(tracker).drop_height == 10.0


def test_stale_state_is_not_repredicted_on_parameter_change(tracker, params):
    tracker.height(T0, 20.0, now_ns=T0)
    take(tracker)
    changed = params.updated({"soil.strength_gradient": 1800.0})
    assert not tracker.apply(changed, now_ns=T0 + 5 * S)
    assert tracker.params == changed
    status = tracker.status(T0 + 5 * S)
    assert status.level == WARN and "stale" in status.message
    # Fresh: a parameter change re-runs from the current state.
    tracker.height(T0 + 6 * S, 20.0, now_ns=T0 + 6 * S)
    take(tracker)
    assert tracker.apply(params, now_ns=T0 + 6 * S)
    assert take(tracker).trigger == "parameters"


def test_backward_stamp_jump_resets_and_accepts_new_run(tracker):
    tracker.speed(T0 + 100 * S, -2.0, now_ns=T0 + 100 * S)
    tracker.height(T0 + 100 * S, 20.0, now_ns=T0 + 100 * S)
    take(tracker)
    outcome = tracker.height(T0 + 1 * S, 30.0, now_ns=T0 + 1 * S)   # the bag looped
    assert outcome.accepted and "jumped back" in outcome.reset
    request = take(tracker)
    # The speed of the old run is gone: hanging at rest again.
    assert (request.drop_height, request.speed) == (30.0, 0.0)
    assert tracker.resets == 1


def test_clock_going_back_resets(tracker):
    tracker.height(T0, 20.0, now_ns=T0)
    take(tracker)
    assert "clock jumped back" in tracker.clock(T0 - 10 * S)
    assert tracker.height(T0 - 10 * S, 5.0, now_ns=T0 - 10 * S).accepted
    assert take(tracker).drop_height == 5.0


def test_small_reordering_ignored_not_rejected(tracker):
    tracker.height(T0, 20.0, now_ns=T0)
    outcome = tracker.height(T0 - 1000, 21.0, now_ns=T0)
    assert not outcome.accepted and outcome.ignored
    assert tracker.inputs_rejected == 0 and tracker.out_of_order == 1


def test_superseded_requests_are_coalesced(tracker):
    for i in range(5):
        tracker.height(T0 + i * 1000, 20.0 + 0.1 * i, now_ns=T0)
    request = take(tracker)
    assert request.drop_height == 20.4
    assert tracker.requests_coalesced == 4


def test_identical_state_is_not_requested_twice(tracker):
    tracker.height(T0, 20.0, now_ns=T0)
    take(tracker)
    assert not tracker.height(T0, 20.0, now_ns=T0).requested


def test_worker_wakes_on_input_and_on_stop(tracker):
    taken = []
    thread = threading.Thread(target=lambda: taken.append(tracker.take()))
    thread.start()
    tracker.height(T0, 20.0, now_ns=T0)
    thread.join(2.0)
    assert taken and taken[0].drop_height == 20.0
    thread = threading.Thread(target=lambda: taken.append(tracker.take()))
    thread.start()
    tracker.stop()
    thread.join(2.0)
    assert not thread.is_alive() and taken[-1] is None


def test_run_pending_matches_library_and_reports_ok(tracker, params):
    tracker.speed(T0, -6.0, now_ns=T0)
    tracker.height(T0, 18.0, now_ns=T0)
    request, prediction, error = tracker.run_pending()
    assert error == ""
    assert prediction.final_depth == predict(params, drop_height=18.0,
                                             speed=6.0).final_depth
    status = tracker.status(T0)
    assert status.level == OK and status.message == "predicting"
    values = dict(status.values)
    assert values["predictions_made"] == "1"
    # The model call is timed, as in the node.
    assert tracker.last_result.compute_s > 0 and float(values["compute_time (ms)"]) > 0
    assert float(values["final_depth (m)"]) == pytest.approx(prediction.final_depth,
                                                             abs=1e-4)


def test_prediction_failure_is_error_until_next_success(tracker, params):
    # No strength and barely denser than water (the lightest clay the schema allows):
    # a 1000 t anchor does not stop within 1000 m of soil.
    weak = params.updated({"soil.strength_gradient": 0.0, "soil.density": 1026.0,
                           "anchor.mass": 1e6})
    tracker.apply(weak, now_ns=T0)
    tracker.height(T0, 10.0, now_ns=T0)
    _, prediction, error = tracker.run_pending()
    assert prediction is None and error
    assert tracker.status(T0).level == ERROR
    tracker.apply(params, now_ns=T0)
    tracker.run_pending()
    assert tracker.status(T0).level == OK


def test_soil_text_forms_and_rejections(tracker, params):
    assert parse_soil('{"soil.density": 1900, "soil.rate_parameter": 2e-1}') == {
        "soil.density": 1900.0, "soil.rate_parameter": 0.2}
    assert parse_soil("soil:\n  strength_gradient: 1800.0\n") == {
        "soil.strength_gradient": 1800.0}
    for text, words in [("", "empty"), ("[1, 2]", "mapping"), ("soil: {density: [",
                                                               "not valid"),
                        ("anchor.mass: 5.0", "only soil"), ("soil.colour: 1.0", "unknown"),
                        ("soil.density: -1.0", "soil.density"),
                        ("soil.density: .nan", "soil.density"),
                        ("soil.density: heavy", "not str"),
                        ("x" * 20000, "characters")]:
        with pytest.raises(InputRejected, match=words):
            parse_soil(text)
    before = tracker.params
    outcome = tracker.soil("soil.adhesion_factor: 1.5")
    assert not outcome.accepted and tracker.params == before
    assert tracker.soil("soil.adhesion_factor: 0.5").accepted
    assert tracker.params.soil_adhesion_factor == 0.5


def test_yaml_alias_bomb_refused_quickly():
    text = "a: &a {soil.density: 1.0}\n" + "".join(
        f"b{i}: &b{i} {{x: *{'a' if i == 0 else f'b{i - 1}'}, "
        f"y: *{'a' if i == 0 else f'b{i - 1}'}}}\n"
        for i in range(30))
    with pytest.raises(InputRejected):
        parse_soil(text)


def test_parameter_checks_use_the_schema_and_cross_field_rules(tracker):
    with pytest.raises(InputRejected, match="anchor.length"):
        tracker.check_parameters({"anchor.length": 0.5})
    with pytest.raises(InputRejected, match="not str"):
        tracker.check_parameters({"anchor.mass": "heavy"})
    with pytest.raises(InputRejected, match="node.input_timeout"):
        tracker.check_parameters({"node.input_timeout": 0.0})
    params, settings = tracker.check_parameters({"node.max_skew": 0.1,
                                                 "anchor.mass": 120000,
                                                 "use_sim_time": True})
    assert settings.max_skew == 0.1 and params.anchor_mass == 120000.0


def test_settings_from_params_file_values():
    settings = Settings.from_values({"node.input_timeout": 3.0, "node.frame_id": "seabed",
                                     "anchor.mass": 1.0})
    assert (settings.input_timeout, settings.frame_id) == (3.0, "seabed")
    with pytest.raises(ValueError, match="unknown node setting"):
        Settings.from_values({"node.colour": 1.0})


def test_node_defaults_and_replay_config_are_the_bundled_file(params):
    from anchor_predictor.parameter_files import model_values
    from anchor_predictor.physics.schema.parameters import make_parameters
    from anchor_predictor.tracking import bundled_defaults, load_config

    defaults = bundled_defaults()
    assert None not in defaults.values()
    assert defaults["node.frame_id"] == "mudline" and "use_sim_time" not in defaults
    loaded, settings, path = load_config(None)
    assert path == default_params_path()
    assert loaded == params == make_parameters(model_values(defaults))
    assert settings == Settings.from_values(defaults) == Settings()


# -- dead reckoning below the mudline ------------------------------------------------------


def trapezoid(h0, t_h, samples):
    """
    Return the tip depth by the trapezoidal rule, computed here on its own.

    After ``samples`` [(stamp ns, downward speed)] newer than a height h0 at t_h, by the
    README's rule (no earlier sample: the speed at t_h is the first sample's).
    """
    depth, (t0, u0) = -h0, (t_h, samples[0][1])
    for t, u in samples:
        depth += 0.5 * (u0 + u) * (t - t0) / S
        t0, u0 = t, u
    return depth


def feed_speeds(tracker, samples, now_offset=0):
    requests = []
    for t, u in samples:
        assert tracker.speed(t, -u, now_ns=t + now_offset).accepted
        request = tracker.take(timeout=0)
        if request is not None:
            requests.append(request)
    return requests


def test_dead_reckoning_predicts_from_the_soil_state_once_below_the_mudline(tracker, params):
    tracker.height(T0, 1.0, now_ns=T0)
    first = take(tracker)
    assert first.source == "altimeter" and first.tip_depth is None
    samples = [(T0 + k * 50 * MS, 20.0 - k) for k in range(1, 6)]
    requests = feed_speeds(tracker, samples)
    # 50 ms at ~20 m/s: still 0.05 m above after the first sample, which the pairing
    # takes (50 ms = node.max_skew from the height); in the soil from the second on.
    assert trapezoid(1.0, T0, samples[:1]) < 0 < trapezoid(1.0, T0, samples[:2])
    assert len(requests) == 5
    assert (requests[0].source, requests[0].drop_height, requests[0].speed) == (
        "altimeter", 1.0, 19.0)
    for n, request in enumerate(requests[1:], start=2):
        t, u = samples[n - 1]
        assert request.source == "dead reckoning" and request.drop_height is None
        assert request.tip_depth == pytest.approx(trapezoid(1.0, T0, samples[:n]),
                                                  abs=1e-12)
        assert (request.speed, request.stamp_ns, request.speed_stamp_ns) == (u, t, t)
        assert request.height_stamp_ns == T0
    # A parameter change re-runs from the soil state.
    changed = params.updated({"soil.strength_gradient": 1800.0})
    assert tracker.apply(changed, now_ns=samples[-1][0])
    again = take(tracker)
    assert (again.trigger, again.tip_depth) == ("parameters", requests[-1].tip_depth)


def test_soil_prediction_is_the_library_one_and_keeps_the_impact_speed(params):
    samples = [(T0 + k * 50 * MS, 20.0 - k) for k in range(1, 3)]
    tracker2 = Tracker(params, Settings(input_timeout=2.0))
    tracker2.height(T0, 1.0, now_ns=T0)
    tracker2.run_pending()
    impact = tracker2.last_result.impact_speed
    assert impact is not None
    feed_speeds(tracker2, samples[:1])
    tracker2.speed(samples[1][0], -samples[1][1], now_ns=samples[1][0])
    request, prediction, error = tracker2.run_pending()
    assert error == "" and request.in_soil
    expected = predict(params, tip_depth=request.tip_depth, speed=request.speed)
    assert prediction.final_depth == expected.final_depth
    assert prediction.impact_speed is None and prediction.profile.depth[0] > 0
    assert tracker2.last_result.impact_speed is None
    status = tracker2.status(samples[1][0])
    values = dict(status.values)
    assert status.level == OK and status.message == (
        "predicting in the soil (dead reckoning from the last altimeter reading)")
    assert values["impact_speed (m/s)"] == f"{impact:.4f}"     # the latched one
    assert values["state source"] == "dead reckoning"
    assert values["state tip_depth (m)"] == f"{request.tip_depth:.4f}"
    assert values["state drop_height (m)"] == ""


def test_speed_at_the_height_instant_is_interpolated_and_older_samples_do_not_count(
        tracker):
    tracker.speed(T0 - 400 * MS, -1.0, now_ns=T0)     # long before: no area
    tracker.speed(T0 - 20 * MS, -10.0, now_ns=T0)     # paired with the height
    tracker.height(T0, 0.2, now_ns=T0)
    assert take(tracker).speed == 10.0
    tracker.speed(T0 + 30 * MS, -15.0, now_ns=T0 + 30 * MS)
    request = take(tracker)
    u_h = 10.0 + (15.0 - 10.0) * 20 / 50           # linear between -20 ms and +30 ms
    assert request.tip_depth == pytest.approx(-0.2 + 0.5 * (u_h + 15.0) * 0.030, abs=1e-12)


def test_fresh_heights_keep_the_paired_state_and_a_new_height_restarts(tracker):
    samples = [(T0 + k * 50 * MS, 20.0) for k in range(1, 4)]
    tracker.height(T0, 3.5, now_ns=T0)
    take(tracker)
    for request in feed_speeds(tracker, samples):   # 3 m of 3.5: above the mudline
        assert request.source == "altimeter" and request.drop_height == 3.5
    # A height older than the newest speed: the kept samples newer than it count.
    t_h = T0 + 120 * MS
    tracker.height(t_h, 0.5, now_ns=t_h)
    request = take(tracker)
    assert request.source == "dead reckoning"
    assert request.tip_depth == pytest.approx(-0.5 + 20.0 * 0.030, abs=1e-12)
    assert request.height_stamp_ns == t_h and request.stamp_ns == samples[-1][0]
    # A height newer than every speed sample: the pairing's state again.
    tracker.height(T0 + 200 * MS, 0.4, now_ns=T0 + 200 * MS)
    request = take(tracker)
    assert (request.source, request.drop_height, request.tip_depth) == ("altimeter", 0.4,
                                                                        None)


def test_speed_gap_longer_than_the_input_timeout_stops_dead_reckoning(tracker):
    tracker.height(T0, 0.1, now_ns=T0)
    take(tracker)
    feed_speeds(tracker, [(T0 + 50 * MS, 20.0)])
    late = T0 + 50 * MS + 2100 * MS               # 2.1 s later (input_timeout 2 s)
    assert tracker.speed(late, -0.5, now_ns=late).accepted
    assert tracker.take(timeout=0) is None
    status = tracker.status(late)
    assert status.level == WARN and "dead reckoning stopped" in status.message
    assert tracker.speed(late + 50 * MS, -0.5, now_ns=late + 50 * MS).accepted
    assert tracker.take(timeout=0) is None        # until the next height
    tracker.height(late + 60 * MS, 0.05, now_ns=late + 60 * MS)
    assert take(tracker).source == "altimeter"
    tracker.speed(late + 100 * MS, -5.0, now_ns=late + 100 * MS)
    u_h = 0.5 + (5.0 - 0.5) * 10 / 50             # interpolated at the height's stamp
    assert take(tracker).tip_depth == pytest.approx(-0.05 + 0.5 * (u_h + 5.0) * 0.040,
                                                    abs=1e-12)


def test_reset_forgets_the_dead_reckoning(tracker):
    tracker.height(T0 + 100 * S, 0.1, now_ns=T0 + 100 * S)
    take(tracker)
    assert feed_speeds(tracker, [(T0 + 100 * S + 50 * MS, 20.0)])[-1].in_soil
    # The bag looped: a speed from the start again resets; no height, no state.
    outcome = tracker.speed(T0 + 1 * S, -20.0, now_ns=T0 + 1 * S)
    assert "jumped back" in outcome.reset
    assert tracker.take(timeout=0) is None
    assert tracker.status(T0 + 1 * S).message == "waiting for drop_height"
    tracker.height(T0 + 1 * S + 10 * MS, 5.0, now_ns=T0 + 1 * S + 10 * MS)
    assert take(tracker).drop_height == 5.0


def test_zero_range_is_at_or_below_the_mudline(tracker):
    tracker.height(T0, 0.5, now_ns=T0)
    take(tracker)
    samples = [(T0 + k * 50 * MS, 20.0) for k in range(1, 5)]
    feed_speeds(tracker, samples[:1])             # -0.5 + 1.0 = +0.5 m
    # A 0 reading while dead reckoning runs says nothing new: no restart, no state.
    outcome = tracker.height(T0 + 60 * MS, 0.0, now_ns=T0 + 60 * MS)
    assert outcome.accepted and not outcome.requested
    request = feed_speeds(tracker, samples[1:2])[-1]
    assert request.tip_depth == pytest.approx(trapezoid(0.5, T0, samples[:2]), abs=1e-12)
    # Without a dead reckoning (here: since a reset) a 0 reading is the mudline state,
    # and the dead reckoning takes over from it as soon as the integral is positive.
    tracker.reset("test")
    t1 = T0 + 300 * MS
    tracker.height(t1, 0.0, now_ns=t1)
    first = take(tracker)
    assert (first.source, first.drop_height) == ("altimeter", 0.0)
    request = feed_speeds(tracker, [(t1 + 50 * MS, 4.0)])[-1]
    assert request.tip_depth == pytest.approx(4.0 * 0.050, abs=1e-12)


def test_simulated_drop_dead_reckons_alike_with_a_silent_or_a_zero_altimeter(params):
    """
    Check that a silent and a zero altimeter dead-reckon alike.

    The simulator's two altimeters below the mudline (same seed, so the same IMU
    readings and the same heights above): silent, or 0 at its normal rate. The 0
    readings change nothing, so both give the same soil states, and the last one, at
    rest, is near the simulated final depth.
    """
    from anchor_predictor.sim import drop as drop_simulation

    soil_states = {}
    for after in ("silent", "zero"):
        drop = drop_simulation.simulate_drop(params, 20.0, seed=4, after_impact=after,
                                             start_ns=T0)
        tracker = Tracker(params)
        states = []
        for done in fed(tracker, drop):
            if done is not None and done[0].in_soil:
                states.append((done[0].stamp_ns, done[0].tip_depth, done[0].speed))
                assert done[1].impact_speed is None
        soil_states[after] = states
        # From one of the first IMU samples below the mudline on, every one is a soil
        # state (the first ones may still dead-reckon above it: noise).
        first = states[0][0]
        assert drop.impact_ns < first < drop.impact_ns + 150_000_000
        # ... up to the one at which the anchor is at rest (tracking/rest.py): then the
        # final state is held and nothing more is predicted.
        rest = int(dict(tracker.status(drop.end_ns).values)["rest stamp (ns)"])
        assert drop.rest_ns < rest < drop.end_ns
        assert [s for s, _, _ in states] == [int(t) for t in drop.speed_stamps_ns
                                             if first <= t <= rest]
        # The dead-reckoned depth follows the truth within the IMU's error: its drift
        # since the start of the recording (~0.03 m/s after 7 s) over the ~4.5 s from
        # the last height to the end, plus noise.
        errors = [d - drop.true_depths_at_speed[np.searchsorted(drop.speed_stamps_ns, s)]
                  for s, d, _ in states]
        assert max(abs(e) for e in errors) < 0.3
        assert tracker.last_result.final_depth == pytest.approx(states[-1][1], abs=1e-3)
        assert tracker.status(drop.end_ns).message.startswith("at rest in the soil")
    assert soil_states["zero"] == soil_states["silent"] and len(soil_states["zero"]) > 40


@pytest.mark.parametrize("text", ["[" * 5000, "{" * 5000, "- " * 5000 + "1",
                                  "soil: " + "[" * 3000])
def test_deeply_nested_soil_message_is_refused_not_raised(tracker, text):
    with pytest.raises(InputRejected, match="nested too deeply"):
        parse_soil(text)
    outcome = tracker.soil(text)
    assert not outcome.accepted and "nested too deeply" in outcome.reason
    assert tracker.rejected_by_kind["soil"] == 1


def test_any_parser_failure_is_a_soil_rejection(monkeypatch):
    import anchor_predictor.tracking.soil_messages as tracking

    def broken(text):
        raise MemoryError("parser gave up")
    monkeypatch.setattr(tracking, "load_yaml", broken)
    with pytest.raises(InputRejected, match="not valid JSON or YAML: MemoryError"):
        parse_soil("soil.density: 1900")


def test_a_stale_sample_is_refused_without_resetting_the_inputs(params):
    settings = Settings(input_timeout=1.0, time_jump_threshold=0.5)
    tracker = Tracker(params, settings)
    assert tracker.height(T0, 10.0, T0).accepted
    assert tracker.speed(T0, -2.0, T0).accepted
    stale = T0 - 5 * S
    for outcome in (tracker.height(stale, 12.0, T0), tracker.speed(stale, -1.0, T0)):
        assert not outcome.accepted and "stale" in outcome.reason and not outcome.reset
    assert tracker.resets == 0
    assert tracker.status(T0).message != "waiting for drop_height"
    # A fresh stamp older than the newest input by more than the threshold resets.
    newer = T0 + int(0.9 * S)
    assert tracker.speed(newer, -2.0, newer).accepted
    outcome = tracker.height(T0 + int(0.2 * S), 9.0, newer)
    assert outcome.accepted and "time jumped back" in outcome.reset
    assert tracker.resets == 1


def test_a_clock_reset_is_reported_also_by_a_refused_input(params):
    tracker = Tracker(params, Settings(time_jump_threshold=0.5))
    assert tracker.height(T0, 10.0, T0).accepted
    outcome = tracker.height(T0 - 3 * S, math.nan, T0 - 3 * S)
    assert not outcome.accepted and "node clock jumped back" in outcome.reset
    assert tracker.resets == 1


@pytest.mark.parametrize("rate_hz", [20, 100, 200])
def test_silent_altimeter_warns_no_fresh_height_at_any_imu_rate(params, rate_hz):
    """
    Check that a silent altimeter warns "no fresh height" at any IMU rate.

    The README's WARN for a silent altimeter while the speeds come on: at 100 Hz and
    more the kept speed history no longer reaches back to the height's stamp, which
    once showed as "not paired" instead.
    """
    tracker = Tracker(params, Settings(input_timeout=1.0))
    assert tracker.height(T0, 20.0, T0).requested
    step = S // rate_hz
    for k in range(3 * rate_hz):                  # 3 s of a hanging anchor, no height
        stamp = T0 + k * step
        tracker.speed(stamp, 0.0, stamp)
    assert tracker.status(stamp).message == ("no fresh drop_height (older than "
                                             "node.input_timeout): last prediction kept")


def test_dead_reckon_is_the_trackers_dead_reckoning(params):
    """
    Check that dead_reckon is the tracker's dead reckoning.

    The pure function the replay's speed-depth series uses gives the tracker's soil
    states: heave rule, interpolation at the height, trapezoids, a gap stops it.
    """
    from anchor_predictor.tracking import Sample, dead_reckon
    tracker = Tracker(params, Settings(input_timeout=1.0, max_skew=0.05))
    speeds = [(-0.05, 0.3), (0.02, 1.0), (0.07, 3.0), (0.12, 4.5), (0.17, 0.2),
              (0.22, -0.1), (1.5, 2.0), (1.55, 2.5)]   # 0.2 m/s heave up; a 1.28 s gap
    assert tracker.height(T0, 0.05, T0).accepted
    states, accepted = [], []
    for t, down in speeds:
        stamp = T0 + round(t * S)
        if tracker.speed(stamp, -down, stamp).accepted:
            accepted.append(Sample(stamp, max(down, 0.0)))
            request = tracker.take(timeout=0)
            if request is not None and request.in_soil:
                states.append((request.stamp_ns, request.tip_depth, request.speed))
    points, stopped = dead_reckon(Sample(T0, 0.05), accepted, 1.0)
    assert stopped and len(points) == 5 and len(states) >= 3
    assert states == [p for p in points if p[1] > 0.0]
