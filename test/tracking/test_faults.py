# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Faults mid-drop in the pure tracker (issue 36).

Item 1, rule Z (tracking/dead_reckoning.py): a range of 0 says "at or below the
mudline", never where; after a speed gap stopped the dead reckoning it must not restart
the depth at the mudline. The live test over DDS is ros/test_node_faults.py, the offline
replay of a recording replay/test_faults.py.
"""

import dataclasses

import pytest

from anchor_predictor.sim import drop as drop_simulation
from anchor_predictor.tracking import OK, WARN, Settings, Tracker
from test.tracking_feed import MS, S, T0, deliver, fed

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


# -- item 2: what came in, per input topic ---------------------------------------------

def test_every_input_is_counted_per_topic_with_the_largest_stamp_gap(params):
    """
    Check the counts a stalled node and bad inputs leave on the status (issue 36 item 2).

    A 200 Hz altimeter and IMU, hanging; 3 s of both lost (a stalled node), a NaN height,
    an upward speed beyond the tolerance, a reordered speed and a +Inf range. Before,
    the status had no such keys.
    """
    tracker = Tracker(params, Settings(input_timeout=1.0))
    sent = {"drop_height": 0, "speed": 0}
    t = T0
    for k in range(1000):                   # 5 s at 200 Hz, of which 3 s are lost
        t = T0 + k * 5 * MS
        if 200 <= k < 800:
            continue
        tracker.height(t, 30.0, now_ns=t)
        tracker.speed(t + 2 * MS, 0.0, now_ns=t + 2 * MS)
        sent["drop_height"] += 1
        sent["speed"] += 1
    tracker.height(t + 3 * MS, float("nan"), now_ns=t + 3 * MS)      # refused
    tracker.speed(t + 4 * MS, 5.0, now_ns=t + 4 * MS)                # refused: upward
    tracker.speed(t + 1 * MS, 0.0, now_ns=t + 4 * MS)                # ignored: reordered
    tracker.height(t + 4 * MS, float("inf"), now_ns=t + 4 * MS)      # ignored: no return
    tracker.soil("soil.density: 1900", now_ns=t + 4 * MS)            # accepted
    tracker.soil("soil.density: -1", now_ns=t + 4 * MS)              # refused
    values = dict(tracker.status(t + 5 * MS).values)
    assert [values[f"drop_height {k}"] for k in ("received", "accepted", "refused",
                                                 "ignored")] == [
        str(sent["drop_height"] + 2), str(sent["drop_height"]), "1", "1"]
    assert [values[f"speed {k}"] for k in ("received", "accepted", "refused", "ignored")] \
        == [str(sent["speed"] + 2), str(sent["speed"]), "1", "1"]
    assert [values[f"soil {k}"] for k in ("received", "accepted", "refused", "ignored")] \
        == ["2", "1", "1", "0"]
    # The hole: from the stamp before the loss to the one after it, 601 periods.
    assert values["drop_height largest stamp gap (s)"] == "3.005"
    assert values["speed largest stamp gap (s)"] == "3.005"
    assert values["drop_height period (s)"] == "0.0050"
    # A reset starts a new drop: the gaps start over, the counts stay.
    tracker.reset("test")
    values = dict(tracker.status(t + 5 * MS).values)
    assert values["speed largest stamp gap (s)"] == "0.000"
    assert values["speed received"] == str(sent["speed"] + 2)


# -- item 3: a dead altimeter's age ------------------------------------------------------

def test_a_late_height_is_stated_long_before_the_input_timeout(params):
    """
    Check that the status says the altimeter stopped, within a few of its periods.

    Before, the node predicted under OK "predicting" until node.input_timeout (1 s):
    still OK after 0.3 s here. The silent altimeter of a drop (no echo below the
    mudline) is never late.
    """
    tracker = Tracker(params, Settings(input_timeout=1.0))
    for k in range(200):                    # 1 s hanging, 200 Hz altimeter and IMU
        t = T0 + k * 5 * MS
        tracker.height(t, 30.0, now_ns=t)
        tracker.speed(t + 2 * MS, 0.0, now_ns=t + 2 * MS)
        tracker.run_pending()
    last_height = t
    levels = {}
    for k in range(1, 61):                  # the altimeter dead, the IMU on for 0.3 s
        t = last_height + 2 * MS + k * 5 * MS
        tracker.speed(t, 0.0, now_ns=t)
        tracker.run_pending()
        levels[(t - last_height) // MS] = tracker.status(t)
    # Late after 3 periods + node.max_skew = 65 ms; not before.
    assert all(s.level == OK for age, s in levels.items() if age <= 65)
    late = levels[max(levels)]
    assert late.level == WARN and late.message.startswith("drop_height late")
    assert dict(late.values)["drop_height age (s)"] == "0.302"
    first_late = min(age for age, s in levels.items() if s.level == WARN)
    assert first_late <= 70
    # A fresh height ends it.
    tracker.height(t + 1 * MS, 30.0, now_ns=t + 1 * MS)
    tracker.run_pending()
    assert tracker.status(t + 2 * MS).level == OK
    # A silent altimeter below the mudline (the simulator's, at 200 Hz): never late.
    drop = drop_simulation.simulate_drop(params, 20.0, seed=3, start_ns=T0,
                                         altimeter_rate=200.0, imu_rate=200.0)
    tracker = Tracker(params, Settings())
    for event in drop.events():
        deliver(tracker, event.stamp_ns, event.topic, event.value, event.stamp_ns)
        tracker.run_pending()
        assert not tracker.status(event.stamp_ns, values=False).message.startswith(
            "drop_height late"), (event.stamp_ns - drop.impact_ns) / S
    assert tracker.status(drop.end_ns).message.startswith("at rest in the soil")


# -- item 4: the diagnostics rate -------------------------------------------------------

class _Statuses:
    """A replay sink that keeps the statuses (node time ns, status) that went out."""

    def __init__(self):
        self.out = []

    def status(self, now_ns, status):
        self.out.append((now_ns, status))


def test_statuses_refusing_every_input_go_out_at_the_diagnostic_period(params):
    """
    Check /diagnostics is bounded while every input is refused (issue 36 item 4).

    The node clock jumps back 10 s with the sensors' stamps unchanged (200 Hz + 200 Hz):
    every input is refused as from the future, the shown refusal alternating between the
    two topics. The rule of the node and the replay (replay.offline._Diagnostics, the
    node's StatusGate): a level change at once, a few message changes per
    node.diagnostic_period. Before: 2,400 statuses in the 6 s (one per input).
    """
    from anchor_predictor.replay.offline import _Diagnostics

    tracker = Tracker(params, Settings(input_timeout=1.0, diagnostic_period=1.0))
    sink = _Statuses()
    diagnostics = _Diagnostics(tracker, sink, T0)
    jump_ns = 10 * S
    for k in range(1400):                   # 1 s as it should be, then 6 s jumped back
        stamp = T0 + k * 5 * MS
        now = stamp if k < 200 else stamp - jump_ns
        for kind, value, t in (("drop_height", 30.0, stamp), ("speed", 0.0, stamp + 2 * MS)):
            diagnostics.tick(now)
            deliver(tracker, t, kind, value, now)
            diagnostics.publish(now)
            tracker.run_pending()
            diagnostics.publish(now)
    jumped = [(t, s) for t, s in sink.out if t < T0]     # node time after the jump
    assert all(s.level == WARN for _, s in jumped[1:])
    assert {s.message.split(" ")[0] for _, s in jumped} >= {"drop_height", "speed"}
    # 6 s at a 1 s period: at most 3 message changes per period go out at once
    # (status.MESSAGE_BURST, as docs/ros_interface.md says), then the rest waits (the
    # replay's ticks at bag time do not come: its clock went back). 19 now.
    assert 6 <= len(jumped) <= 6 * 4 + 1, len(jumped)
    for t, _ in jumped:
        assert sum(t <= u < t + 1 * S for u, _ in jumped) <= 4
