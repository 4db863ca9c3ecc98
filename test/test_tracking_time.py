"""The tracker and time (issue 9, defects 3 and 4): a sample from the future, and the
pairing of a height with the speed sample stamped at the same instant."""

import pytest

from anchor_predictor.model import load_parameters
from anchor_predictor.physics.parameters import default_params_path
from anchor_predictor.tracking import OK, WARN, Settings, Tracker

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S


@pytest.fixture(scope="module")
def params():
    return load_parameters(default_params_path())


def test_a_height_from_the_future_is_refused_and_does_not_blank_the_topic(params):
    """Issue 9 defect 3: a range of 25 m stamped 0.9 s ahead was accepted (two
    predictions from it), became the newest height, and the next 8 good heights were
    dropped as out of order. Refused; every good height after it is predicted from."""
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
    """Clocks a little apart (here 200 ms ahead, under the 0.25 s default: a sim-time
    /clock published at 40 Hz and played at rate 4 lags 100 ms) are normal."""
    tracker = Tracker(params)
    assert Settings().future_tolerance == 0.25
    assert tracker.height(T0 + 200 * MS, 30.0, T0).accepted
    strict = Tracker(params, Settings(future_tolerance=0.05))
    assert not strict.height(T0 + 200 * MS, 30.0, T0).accepted
