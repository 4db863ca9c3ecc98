# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The tracker and time (issue 9, defects 3 and 4).

A sample from the future, and the pairing of a height with the speed sample stamped at
the same instant.
"""

import pytest

from anchor_predictor.tracking import OK, WARN, Settings, Tracker
from test.tracking_feed import MS, T0


def test_a_height_from_the_future_is_refused_and_does_not_blank_the_topic(params):
    """
    Check that a height from the future is refused and does not blank the topic.

    Issue 9 defect 3: a range of 25 m stamped 0.9 s ahead was accepted (two
    predictions from it), became the newest height, and the next 8 good heights were
    dropped as out of order. Refused; every good height after it is predicted from.
    """
    tracker = Tracker(params)
    made = []
    for k in range(20):
        now = T0 + k * 100 * MS
        tracker.speed(now, -0.05, now)
        if k == 5:
            outcome = tracker.height(now + 900 * MS, 25.0, now)
            assert not outcome.accepted and "node.future_tolerance" in outcome.reason
            assert tracker.run_pending() is None
            assert tracker.status(now).level == WARN
        outcome = tracker.height(now, 25.0 + 0.01 * k, now)
        assert outcome.accepted, outcome.reason
        done = tracker.run_pending()
        assert done is not None and done[1] is not None
        made.append(done[0].drop_height)
    assert made == pytest.approx([25.0 + 0.01 * k for k in range(20)])
    assert tracker.out_of_order == 0 and tracker.rejected_by_kind["drop_height"] == 1


def test_a_speed_from_the_future_is_refused_and_later_speeds_are_not_out_of_order(params):
    tracker = Tracker(params)
    tracker.speed(T0, -1.0, T0)
    assert not tracker.speed(T0 + 500 * MS, -1.0, T0 + 50 * MS).accepted
    for k in range(1, 6):
        assert tracker.speed(T0 + k * 50 * MS, -1.0, T0 + k * 50 * MS).accepted
    assert tracker.out_of_order == 0


def test_within_the_future_tolerance_a_stamp_is_accepted(params):
    """
    Check that within the future tolerance a stamp is accepted.

    Clocks a little apart (here 200 ms ahead, under the 0.25 s default: a sim-time
    /clock published at 40 Hz and played at rate 4 lags 100 ms) are normal.
    """
    tracker = Tracker(params)
    assert Settings().future_tolerance == 0.25
    assert tracker.height(T0 + 200 * MS, 30.0, T0).accepted
    strict = Tracker(params, Settings(future_tolerance=0.05))
    assert not strict.height(T0 + 200 * MS, 30.0, T0).accepted


def flips(levels):
    return sum(1 for a, b in zip(levels, levels[1:]) if a != b)


@pytest.mark.parametrize("period_ms", [51, 60, 100])
def test_same_instant_stamps_pair_without_flicker(params, period_ms):
    """
    Check that same-instant stamps pair without flicker.

    Issue 9 defect 4: both sensors stamped at the same instant, the height handled
    first and paired with the previous IMU sample (51 ms > node.max_skew = 50 ms back):
    24 WARN/OK flips in 5 s although every prediction was made. The height waits for
    the speed sample of its instant: no flip, and every height is predicted from with
    the speed of its own instant.
    """
    tracker = Tracker(params)
    levels, paired = [], []
    k = 0
    while k * period_ms < 5000:
        stamp = T0 + k * period_ms * MS
        vz = -0.01 * (k % 3)                     # hanging, heaving a little
        if k % 2 == 0:                           # a height at every second IMU instant
            assert tracker.height(stamp, 30.0 + 0.01 * (k % 4), stamp).accepted
            levels.append(tracker.status(stamp).level)
            done = tracker.run_pending()
            if done is not None:                 # paired with a previous speed at once
                paired.append(done[0])
        assert tracker.speed(stamp, vz, stamp + 2 * MS).accepted
        levels.append(tracker.status(stamp + 2 * MS).level)
        done = tracker.run_pending()
        if done is not None:
            paired.append(done[0])
        k += 1
    assert flips(levels) == 0 and set(levels) == {OK}
    heights = {r.height_stamp_ns for r in paired}
    assert len(heights) == (k + 1) // 2
    # The last request of each height is paired with the speed sample of its instant.
    last = {}
    for r in paired:
        last[r.height_stamp_ns] = r
    assert all(r.speed_stamp_ns == h for h, r in last.items())


def test_the_wait_is_bounded_by_max_skew_of_node_time(params):
    """
    Check that the wait is bounded by max_skew of node time.

    An IMU that stopped: the waiting height turns "not paired" (WARN) once
    node.max_skew of node time has passed since it arrived, on /diagnostics even without
    another input; before that the status is unchanged.
    """
    tracker = Tracker(params, Settings(max_skew=0.05))
    tracker.speed(T0, -0.01, T0)
    tracker.height(T0, 30.0, T0)
    assert tracker.run_pending() is not None
    assert tracker.status(T0).level == OK
    later = T0 + 200 * MS                         # the IMU has gone quiet
    tracker.height(later, 30.01, later)
    assert tracker.run_pending() is None
    assert tracker.status(later + 40 * MS).level == OK
    status = tracker.status(later + 60 * MS)
    assert status.level == WARN and "not paired" in status.message
    # A speed sample at the height's instant pairs it again.
    tracker.speed(later, -0.01, later + 70 * MS)
    done = tracker.run_pending()
    assert done is not None and done[0].speed_stamp_ns == later
    assert tracker.status(later + 70 * MS).level == OK


def test_a_later_speed_outside_the_skew_warns_at_once(params):
    tracker = Tracker(params, Settings(max_skew=0.05))
    tracker.speed(T0, -0.01, T0)
    tracker.height(T0 + 200 * MS, 30.0, T0 + 200 * MS)   # waits
    assert tracker.status(T0 + 200 * MS).level == OK
    tracker.speed(T0 + 300 * MS, -0.01, T0 + 300 * MS)   # after it, but 100 ms away
    status = tracker.status(T0 + 300 * MS)
    assert status.level == WARN and "not paired" in status.message
