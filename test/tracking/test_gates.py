# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The tracker's plausibility gates (issue 9, defects 2 and 12).

Outliers a sensor can send but an anchor cannot produce are refused, counted and never
integrated; a genuine fall and impact pass.
"""

import pytest

from anchor_predictor.model import load_parameters
from anchor_predictor.sim import drop as drop_simulation
from anchor_predictor.tracking import WARN, Settings, Tracker
from test.tracking_feed import deliver, MS, T0


def run_drop(tracker, drop, extra=(), predict_each=True):
    """
    Feed a simulated drop as the replay does; return the outcomes and results.

    ``extra`` (stamp, topic, value) events are inserted in stamp order; node time = the
    stamp. Returns the outcomes of the extra events and every finished prediction's
    result. Without ``predict_each`` only the state after the last event is predicted
    (the states between coalesce, as in a busy node): the gates see the same inputs.
    """
    events = [(e.stamp_ns, e.topic, e.value, False) for e in drop.events()]
    events += [(s, t, v, True) for s, t, v in extra]
    events.sort(key=lambda e: e[0])
    outcomes, results = [], []
    for k, (stamp, topic, value, is_extra) in enumerate(events):
        outcome = deliver(tracker, stamp, topic, value, stamp)
        if is_extra:
            outcomes.append((outcome, tracker.status(stamp)))
        if not (predict_each or k == len(events) - 1):
            continue
        done = tracker.run_pending()
        if done is not None and done[1] is not None:
            results.append(tracker.last_result)
    return outcomes, results


def values(status):
    return dict(status.values)


@pytest.fixture(scope="module")
def clean_drop(params):
    """Return a simulated 30 m drop and its tracker's last result without a spike (once)."""
    drop = drop_simulation.simulate_drop(params, 30.0, seed=1, start_ns=T0)
    clean = Tracker(params)
    run_drop(clean, drop)
    return drop, clean.last_result


@pytest.mark.parametrize("spike", [-100.0, -400.0])
def test_a_speed_spike_after_impact_is_refused_and_never_integrated(params, clean_drop,
                                                                    spike):
    """
    Check that a speed spike after impact is refused and never integrated.

    Issue 9 defect 2: one twist.linear.z = -100 (or -400) sample 0.6 s after impact
    moved the dead-reckoned final depth by metres. Refused, the run is the clean one.
    """
    drop, clean = clean_drop
    tracker = Tracker(params)
    at = drop.impact_ns + 600 * MS + 1 * MS          # between two IMU samples
    ((outcome, status),), _ = run_drop(tracker, drop, [(at, "speed", spike)])
    assert not outcome.accepted and "max_acceleration" in outcome.reason
    assert tracker.last_result.final_depth == clean.final_depth
    assert tracker.last_result.request == clean.request
    assert tracker.measured.gates.refused == {"drop_height": 0, "speed": 1}
    # Shown: WARN until the next good speed sample, and counted.
    assert status.level == WARN and "implausible" in status.message
    shown = values(tracker.status(drop.end_ns))
    assert shown["implausible speed"] == "1" and shown["rejected speed"] == "1"


def test_a_range_jump_is_refused_and_the_next_good_range_accepted(params):
    """Issue 9 defect 2: a range jump 30 -> 5000 m was accepted and predicted from."""
    tracker = Tracker(params)
    for k in range(5):
        t = T0 + k * 100 * MS
        tracker.speed(t, 0.05, t)
        assert tracker.height(t, 30.0 + 0.02 * k, t).accepted
        tracker.run_pending()
    t = T0 + 500 * MS
    outcome = tracker.height(t, 5000.0, t)
    assert not outcome.accepted and "more than the speed allows" in outcome.reason
    assert tracker.run_pending() is None
    assert tracker.last_result.request.drop_height == pytest.approx(30.08)
    # The refused range is not the reference: the next plausible one is accepted.
    assert tracker.height(t + 100 * MS, 30.1, t + 100 * MS).accepted
    assert tracker.measured.gates.refused["drop_height"] == 1
    assert values(tracker.status(t))["implausible drop_height"] == "1"


def test_a_height_may_change_as_fast_as_the_measured_speed_allows(params):
    """
    Check that a height may change as fast as the measured speed allows.

    The height gate follows the IMU: 2.5 m in 0.1 s passes at 25 m/s measured, and
    the same change with the anchor measured hanging still does not.
    """
    settings = Settings()
    falling, hanging = Tracker(params, settings), Tracker(params, settings)
    for tracker, vz in ((falling, -25.0), (hanging, 0.0)):
        tracker.speed(T0, vz, T0)
        assert tracker.height(T0, 30.0, T0).accepted
        tracker.speed(T0 + 100 * MS, vz, T0 + 100 * MS)
    assert falling.height(T0 + 100 * MS, 27.5, T0 + 100 * MS).accepted
    refused = hanging.height(T0 + 100 * MS, 27.5, T0 + 100 * MS)
    assert not refused.accepted and "implausible" in refused.reason


def test_without_an_imu_the_heights_themselves_bound_the_speed(params):
    """
    Check that without an IMU the heights themselves bound the speed.

    No speed topic: a free fall from rest seen only by the altimeter at 10 Hz is
    followed (the speed the last two heights imply bounds the next change).
    """
    tracker = Tracker(params)
    g = 9.81
    for k in range(30):                               # 3 s of free fall, 44 m
        t = T0 + k * 100 * MS
        assert tracker.height(t, 60.0 - 0.5 * g * (k * 0.1) ** 2, t).accepted, k
    assert tracker.measured.gates.refused["drop_height"] == 0


def test_old_references_do_not_gate(params):
    """
    Check that old references do not gate, but a speed is held to physics after a gap.

    A height reference older than node.input_timeout is not compared with: after a
    silent second the anchor may be anywhere. A speed after such a gap is bounded by
    what the anchor can do in it (issue 19 item 1; ros/test_node_inputs_defects.py): from
    rest 30 m up it gains at most W'/m' = 8.1 m/s^2 in 1.1 s, so 8.5 m/s passes and
    30 m/s does not.
    """
    tracker = Tracker(params)
    tracker.speed(T0, 0.0, T0)
    tracker.height(T0, 30.0, T0)
    later = T0 + 1100 * MS
    assert not tracker.speed(later, -30.0, later).accepted
    assert tracker.speed(later, -8.5, later).accepted
    assert tracker.height(later, 10.0, later).accepted


@pytest.mark.parametrize("config", ["config/params.yaml",
                                    "config/scenarios/figure4_tyro86.yaml"])
@pytest.mark.parametrize("drop_height,rates", [(30.0, (10.0, 20.0)),
                                               (150.0, (10.0, 20.0)),
                                               (30.0, (50.0, 200.0))])
@pytest.mark.parametrize("seed", range(6))
def test_simulated_drops_pass_the_gates(config, drop_height, rates, seed):
    """
    Check that simulated drops pass the gates.

    A genuine fall and impact, with the simulator's noise (altimeter 0.05 m, IMU
    0.03 m/s white + 0.01 m/s/sqrt(s) drift), seeds 0-5: zero refusals, for the bundled
    anchor and the Tyro 86 penetrator (the hardest deceleration of the bundled
    configurations), from 30 and 150 m, at the default rates and at 50/200 Hz.
    """
    params = load_parameters(config)
    drop = drop_simulation.simulate_drop(params, drop_height, seed=seed, start_ns=T0,
                                         altimeter_rate=rates[0], imu_rate=rates[1])
    tracker = Tracker(params)
    _, results = run_drop(tracker, drop, predict_each=False)
    assert tracker.inputs_rejected == 0, tracker.last_error
    assert tracker.measured.gates.refused == {"drop_height": 0, "speed": 0}
    assert results and results[-1].final_depth == pytest.approx(drop.final_depth, abs=0.5)


@pytest.mark.parametrize("kind,value,words", [
    ("height", 1e6, "above 12000 m"), ("height", 12000.5, "above 12000 m"),
    ("speed", -1e6, "faster than 500 m/s"), ("speed", -500.5, "faster than 500 m/s")])
def test_values_outside_the_models_domain_are_refused_as_inputs(params, kind, value, words):
    """
    Check that values outside the model's domain are refused as inputs.

    Issue 9 defect 12: a 1e6 m range (no span declared) or a 1e6 m/s speed gave
    ERROR "prediction failed"; it is an input refused (WARN), as the first sample too,
    and the model is never asked.
    """
    tracker = Tracker(params)
    outcome = getattr(tracker, kind)(T0, value, T0)
    assert not outcome.accepted and words in outcome.reason
    assert tracker.run_pending() is None
    status = tracker.status(T0)
    assert status.level == WARN and "rejected" in status.message
    assert tracker.prediction_errors == 0
    # At the limit itself the model predicts.
    tracker.height(T0 + 1, 12000.0 if kind == "height" else 30.0, T0 + 1)
    if kind == "speed":
        tracker.speed(T0 + 1, -500.0, T0 + 1)
    done = tracker.run_pending()
    assert done is not None and done[1] is not None and tracker.prediction_errors == 0
