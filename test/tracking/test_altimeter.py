# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
REP 117 altimeter readings in the tracker (issue 9 defect 8).

-Inf is "too close to measure" (the tip at the mudline, or within min_range of it), +Inf
"no return"; a range of 0 from a sensor with min_range > 0 is the -Inf case.
"""

import math

import pytest

from anchor_predictor.tracking import OK, WARN, Settings, Tracker
from anchor_predictor.tracking.altimeter import MEASURED, NO_RETURN, TOO_CLOSE, read_range
from test.tracking_feed import MS, T0

INF = math.inf


@pytest.mark.parametrize("reading,span,expected", [
    (-INF, (0.3, 100.0), (0.0, TOO_CLOSE)), (-INF, (0.0, 0.0), (0.0, TOO_CLOSE)),
    (0.0, (0.3, 100.0), (0.0, TOO_CLOSE)), (0.0, (0.0, 100.0), (0.0, MEASURED)),
    (INF, (0.3, 100.0), (None, NO_RETURN)), (12.5, (0.3, 100.0), (12.5, MEASURED))])
def test_rep117_meanings(reading, span, expected):
    assert read_range(reading, *span) == expected


def test_minus_inf_hanging_low_is_the_mudline_state(params):
    """Before: "-Inf: must be finite", refused. Now: the tip at the mudline."""
    tracker = Tracker(params)
    outcome = tracker.height(T0, -INF, T0, 0.3, 100.0)
    assert outcome.accepted
    done = tracker.run_pending()
    assert done[0].drop_height == 0.0 and done[1] is not None
    assert tracker.inputs_rejected == 0
    values = dict(tracker.status(T0).values)
    assert values["ranges too close (-Inf)"] == "1"


def test_zero_below_min_range_is_too_close_not_outside_the_span(params):
    """Before: "range = 0.0 m: outside the sensor's span [0.3, 100] m"."""
    tracker = Tracker(params)
    assert tracker.height(T0, 0.0, T0, 0.3, 100.0).accepted
    assert tracker.run_pending()[0].drop_height == 0.0
    # Between 0 and min_range is still outside the span.
    refused = tracker.height(T0 + 100 * MS, 0.1, T0 + 100 * MS, 0.3, 100.0)
    assert not refused.accepted and "span" in refused.reason


def test_minus_inf_in_the_soil_changes_nothing(params):
    """While the dead reckoning runs, -Inf is the 0 of "at or below the mudline"."""
    tracker = Tracker(params, Settings(input_timeout=2.0))
    tracker.height(T0, 0.5, T0, 0.3, 100.0)
    tracker.run_pending()
    tracker.speed(T0 + 50 * MS, -20.0, T0 + 50 * MS)
    before = tracker.run_pending()[0]
    assert before.in_soil
    outcome = tracker.height(T0 + 60 * MS, -INF, T0 + 60 * MS, 0.3, 100.0)
    assert outcome.accepted and not outcome.requested
    tracker.speed(T0 + 100 * MS, -19.0, T0 + 100 * MS)
    after = tracker.run_pending()[0]
    assert after.in_soil and after.height_stamp_ns == T0     # not restarted from 0


def test_plus_inf_is_no_return_ignored_not_refused(params):
    """
    Before: "+Inf: must be finite", refused (WARN).

    Now ignored and counted: no height, so the state and its freshness are unchanged, no warning of
    its own.
    """
    tracker = Tracker(params)
    tracker.speed(T0, -0.01, T0)
    tracker.height(T0, 30.0, T0, 0.3, 100.0)
    tracker.run_pending()
    outcome = tracker.height(T0 + 100 * MS, INF, T0 + 100 * MS, 0.3, 100.0)
    assert not outcome.accepted and outcome.ignored and "no return" in outcome.reason
    assert tracker.run_pending() is None
    assert tracker.inputs_rejected == 0
    status = tracker.status(T0 + 100 * MS)
    assert status.level == OK
    assert dict(status.values)["ranges without return (+Inf)"] == "1"
    # Only +Inf for longer than node.input_timeout: no fresh height (as a silent one).
    for k in range(2, 15):
        t = T0 + k * 100 * MS
        tracker.speed(t, -0.01, t)
        tracker.height(t, INF, t, 0.3, 100.0)
    status = tracker.status(T0 + 1400 * MS)
    assert status.level == WARN and "no fresh drop_height" in status.message


def test_nan_is_still_refused(params):
    tracker = Tracker(params)
    outcome = tracker.height(T0, math.nan, T0, 0.3, 100.0)
    assert not outcome.accepted and "finite" in outcome.reason
