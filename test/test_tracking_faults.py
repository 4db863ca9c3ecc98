# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Faults mid-drop in the pure tracker (issue 36).

Item 1, rule Z (tracking/dead_reckoning.py): a range of 0 says "at or below the
mudline", never where; after a speed gap stopped the dead reckoning it must not restart
the depth at the mudline. The live test over DDS is test_node_faults.py, the offline
replay of a recording test_replay_faults.py.
"""

import dataclasses

import pytest

from anchor_predictor.sim import drop as drop_simulation
from anchor_predictor.tracking import OK, WARN, Settings, Tracker
from test.tracking_feed import MS, S, T0, fed

# The gap of the issue: the IMU silent for 1.2 s from 0.4 s after the impact, longer than
# node.input_timeout (1 s by default).
GAP_START_S, GAP_S = 0.4, 1.2


def with_speed_gap(drop, start_s: float = GAP_START_S, length_s: float = GAP_S):
    """Return ``drop`` without its IMU samples from ``start_s`` after impact for ``length_s``."""
    t = drop.speed_stamps_ns
    t0 = drop.impact_ns + round(start_s * S)
    keep = (t < t0) | (t >= t0 + round(length_s * S))
    return dataclasses.replace(
        drop, speed_stamps_ns=t[keep], vertical_velocities=drop.vertical_velocities[keep],
        true_vertical_velocities=drop.true_vertical_velocities[keep],
        true_depths_at_speed=drop.true_depths_at_speed[keep])


def run_through(params, drop):
    """Feed a simulated drop through a tracker on the default settings; return it."""
    tracker = Tracker(params, Settings())
    for _ in fed(tracker, drop):
        pass
    return tracker


@pytest.mark.parametrize("seed", [1, 4])
def test_zero_altimeter_and_a_speed_gap_keep_the_last_good_prediction_with_warn(params,
                                                                                seed):
    """
    Check that a zero altimeter with a speed gap in the soil latches no shallow depth.

    Before rule Z the first 0 after the gap restarted the depth at the mudline: seed 1
    latched 27.65 m for 41.35 m, status OK "at rest in the soil".
    """
    drop = drop_simulation.simulate_drop(params, 30.0, seed=seed, after_impact="zero",
                                         start_ns=T0)
    gapped = with_speed_gap(drop)
    assert len(gapped.speed_stamps_ns) < len(drop.speed_stamps_ns) - 20
    tracker = run_through(params, gapped)
    final = tracker.last_result
    # The last good prediction: a dead-reckoned state from before the gap, 0.4 s into
    # the soil, whose prediction is near the truth (the model is the simulator's).
    assert final.request.in_soil and final.request.stamp_ns < drop.impact_ns + 0.4 * S
    assert final.final_depth == pytest.approx(drop.final_depth, abs=1.0)
    status = tracker.status(gapped.end_ns)
    assert status.level == WARN
    assert status.message.startswith("dead reckoning stopped (speed gap of 1.2")
    assert "drop_height 0 (at or below the mudline) cannot restart the depth" in \
        status.message
    # The silent altimeter keeps the same last prediction (it always did).
    silent = run_through(params, with_speed_gap(drop_simulation.simulate_drop(
        params, 30.0, seed=seed, start_ns=T0)))
    assert silent.last_result.final_depth == final.final_depth
    assert silent.status(gapped.end_ns).level == WARN


def test_a_zero_after_a_gap_changes_nothing_a_height_above_the_mudline_restarts(params):
    tracker = Tracker(params, Settings(input_timeout=1.0))
    tracker.height(T0, 0.2, now_ns=T0)
    tracker.run_pending()
    for k in range(1, 5):           # 20 m/s down for 0.2 s: 3.8 m into the soil
        tracker.speed(T0 + k * 50 * MS, -20.0, now_ns=T0 + k * 50 * MS)
    request = tracker.run_pending()[0]
    assert request.in_soil and request.tip_depth == pytest.approx(3.8, abs=1e-9)
    resumed = T0 + 1400 * MS        # 1.2 s without a speed sample
    assert tracker.speed(resumed, -2.0, now_ns=resumed).accepted
    for k in range(1, 6):           # the altimeter reads 0 in the soil
        t = resumed + k * 100 * MS
        outcome = tracker.height(t, 0.0, now_ns=t)
        assert outcome.accepted and not outcome.requested
        assert tracker.speed(t + 3 * MS, -2.0, now_ns=t + 3 * MS).accepted
        assert tracker.run_pending() is None, "a 0 restarted the depth at the mudline"
    status = tracker.status(resumed + 600 * MS)
    assert status.level == WARN and "cannot restart the depth" in status.message
    assert dict(status.values)["state tip_depth (m)"] == "3.8000"
    # A -Inf (too close) is the same reading as 0 (REP 117).
    t = resumed + 700 * MS
    assert not tracker.height(t, float("-inf"), now_ns=t).requested
    # A height above the mudline is measured (the anchor recovered, 2 s later: the height
    # gate has no reference that old): the next drop starts from it.
    t = resumed + 2700 * MS
    assert tracker.height(t, 4.0, now_ns=t).accepted
    assert tracker.speed(t + 3 * MS, 0.0, now_ns=t + 3 * MS).requested
    request = tracker.run_pending()[0]
    assert (request.source, request.drop_height) == ("altimeter", 4.0)
    assert tracker.status(t + 3 * MS).level == OK


def test_a_zero_before_the_next_speed_sample_does_not_replace_a_positive_height(params):
    """A 0 right after the last echo: the dead reckoning goes on from the echo, not from 0."""
    tracker = Tracker(params, Settings(input_timeout=1.0))
    tracker.speed(T0 - 10 * MS, -20.0, now_ns=T0 - 10 * MS)
    tracker.height(T0, 0.6, now_ns=T0)
    tracker.run_pending()
    assert not tracker.height(T0 + 20 * MS, 0.0, now_ns=T0 + 20 * MS).requested
    for k in range(1, 4):
        tracker.speed(T0 + k * 40 * MS, -20.0, now_ns=T0 + k * 40 * MS)
    request = tracker.run_pending()[0]
    # From 0.6 m above at 20 m/s for 0.12 s: 1.8 m into the soil (from 0 it were 2.4 m).
    assert request.in_soil and request.tip_depth == pytest.approx(1.8, abs=1e-9)


def test_a_dead_imu_with_a_zero_altimeter_says_why_no_height_counts(params):
    """The IMU stops before the impact for good; the zeros keep coming: WARN, not OK."""
    tracker = Tracker(params, Settings(input_timeout=1.0))
    tracker.speed(T0 - 10 * MS, -15.0, now_ns=T0 - 10 * MS)
    tracker.height(T0, 1.0, now_ns=T0)
    tracker.run_pending()
    for k in range(1, 16):
        t = T0 + k * 100 * MS
        assert tracker.height(t, 0.0, now_ns=t).accepted
        assert tracker.run_pending() is None
    status = tracker.status(T0 + 1500 * MS)
    assert status.level == WARN
    assert status.message.startswith("no fresh drop_height above the mudline")
    assert "cannot restart the depth" in status.message
