# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Every input bound of the tracker at its edge: just inside accepted, just outside not.

The bounds are the documented rules (docs/ros_interface.md, "Input rules"; the module
docs of tracking/gates.py, timing.py, pairing.py, rest.py, altimeter.py). Each test
isolates one term of a rule (the others made negligible) and probes it at 1 -
EDGE and 1 + EDGE of its value, so that the bound made twice too loose (or too
strict) fails it. Stamps are node time (now = stamp) unless the rule is about the
clock.
"""

import pytest

from anchor_predictor.physics.schema.entries import ALL_SPECS
from anchor_predictor.physics.schema.specs import ArraySpec, IntegerSpec, ParameterError
from anchor_predictor.tracking import Settings, Tracker
from anchor_predictor.tracking.settings import SETTING_SPECS
from test.tracking_feed import MS, S, T0

EDGE = 0.02          # relative distance of the probes from the bound
TINY = 1e-3          # a term made negligible (m/s^2, m/s or m)
INSIDE, OUTSIDE = 1.0 - EDGE, 1.0 + EDGE


def accepted(outcome) -> bool:
    return outcome.accepted and not outcome.ignored


def ns(seconds: float) -> int:
    return round(seconds * S)


# -- the speed gate: |change| <= max_acceleration * dt + speed_noise ---------------------


@pytest.mark.parametrize("sign", [+1, -1], ids=["faster", "slower"])
@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_speed_gate_max_acceleration_edge(params, sign, factor, passes):
    settings = Settings(max_acceleration=50.0, speed_noise=0.0)
    dt = 0.1
    tracker = Tracker(params, settings)
    assert tracker.speed(T0, -10.0, T0).accepted
    vz = -10.0 - sign * factor * 50.0 * dt
    outcome = tracker.speed(T0 + ns(dt), vz, T0 + ns(dt))
    assert accepted(outcome) is passes, outcome.reason
    if not passes:
        assert "node.max_acceleration" in outcome.reason


@pytest.mark.parametrize("sign", [+1, -1], ids=["faster", "slower"])
@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_speed_gate_speed_noise_edge(params, sign, factor, passes):
    settings = Settings(max_acceleration=TINY, speed_noise=0.3)
    tracker = Tracker(params, settings)
    assert tracker.speed(T0, -5.0, T0).accepted
    at = T0 + 10 * MS           # max_acceleration * dt = 1e-5 m/s: negligible
    outcome = tracker.speed(at, -5.0 - sign * factor * 0.3, at)
    assert accepted(outcome) is passes, outcome.reason


# -- the height gate: |change| <= v dt + max_acceleration dt^2 / 2 + height_noise ---------


@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_height_gate_height_noise_edge(params, factor, passes):
    tracker = Tracker(params, Settings(max_acceleration=TINY, height_noise=0.4))
    assert tracker.height(T0, 20.0, T0).accepted
    at = T0 + 10 * MS
    outcome = tracker.height(at, 20.0 - factor * 0.4, at)
    assert accepted(outcome) is passes, outcome.reason
    if not passes:
        assert "node.height_noise" in outcome.reason


@pytest.mark.parametrize("sign", [+1, -1], ids=["down", "up"])
@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_height_gate_max_acceleration_edge(params, sign, factor, passes):
    """No speed measured, one height before: the change allowed is a dt^2 / 2."""
    tracker = Tracker(params, Settings(max_acceleration=8.0, height_noise=0.0))
    assert tracker.height(T0, 20.0, T0).accepted
    at = T0 + 1 * S                                        # allowed: 4 m
    outcome = tracker.height(at, 20.0 - sign * factor * 4.0, at)
    assert accepted(outcome) is passes, outcome.reason


@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_height_gate_measured_speed_edge(params, factor, passes):
    """A speed sample within node.max_skew of the last height bounds v: allowed v dt."""
    tracker = Tracker(params, Settings(max_acceleration=TINY, height_noise=0.0))
    assert tracker.speed(T0, -6.0, T0).accepted
    assert tracker.height(T0, 30.0, T0).accepted
    at = T0 + 500 * MS                                     # allowed: 3 m (+ 1e-4 m)
    outcome = tracker.height(at, 30.0 - factor * 3.0, at)
    assert accepted(outcome) is passes, outcome.reason


@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_height_gate_speed_of_the_last_two_heights_edge(params, factor, passes):
    """No IMU: the speed the last two heights imply bounds v (1.9 m/s here)."""
    tracker = Tracker(params, Settings(max_acceleration=4.0, height_noise=0.0))
    assert tracker.height(T0, 30.0, T0).accepted
    assert tracker.height(T0 + 1 * S, 28.1, T0 + 1 * S).accepted   # 1.9 m of 2 m allowed
    at = T0 + 2 * S                                        # allowed: 1.9 + 2 = 3.9 m
    outcome = tracker.height(at, 28.1 - factor * 3.9, at)
    assert accepted(outcome) is passes, outcome.reason


@pytest.mark.parametrize("factor,gated", [(INSIDE, True), (OUTSIDE, False)])
def test_gate_references_expire_after_input_timeout(params, factor, gated):
    """A reference older than node.input_timeout is not compared with."""
    settings = Settings(input_timeout=2.0, max_acceleration=TINY, speed_noise=0.0,
                        height_noise=0.0)
    tracker = Tracker(params, settings)
    assert tracker.speed(T0, -1.0, T0).accepted
    assert tracker.height(T0, 30.0, T0).accepted
    at = T0 + ns(factor * 2.0)
    assert accepted(tracker.speed(at, -9.0, at)) is not gated
    assert accepted(tracker.height(at, 20.0, at)) is not gated


# -- stamps: node.input_timeout, node.future_tolerance, node.time_jump_threshold ---------


@pytest.mark.parametrize("kind", ["height", "speed"])
@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_stale_stamp_edge(params, kind, factor, passes):
    tracker = Tracker(params, Settings(input_timeout=0.8))
    now = T0 + 10 * S
    outcome = getattr(tracker, kind)(now - ns(factor * 0.8), 30.0 if kind == "height"
                                     else -1.0, now)
    assert accepted(outcome) is passes, outcome.reason
    if not passes:
        assert "stale" in outcome.reason and "node.input_timeout" in outcome.reason


@pytest.mark.parametrize("kind", ["height", "speed"])
@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_future_stamp_edge(params, kind, factor, passes):
    tracker = Tracker(params, Settings(future_tolerance=0.3))
    outcome = getattr(tracker, kind)(T0 + ns(factor * 0.3), 30.0 if kind == "height"
                                     else -1.0, T0)
    assert accepted(outcome) is passes, outcome.reason
    if not passes:
        assert "node.future_tolerance" in outcome.reason


@pytest.mark.parametrize("factor,resets", [(INSIDE, False), (OUTSIDE, True)])
def test_stamp_jump_back_edge(params, factor, resets):
    """A stamp older than the newest input by more than node.time_jump_threshold resets."""
    tracker = Tracker(params, Settings(time_jump_threshold=1.5, input_timeout=100.0))
    now = T0 + 10 * S
    assert tracker.height(now, 30.0, now).accepted
    outcome = tracker.speed(now - ns(factor * 1.5), -1.0, now)
    assert bool(outcome.reset) is resets, outcome
    if resets:
        assert "time jumped back" in outcome.reset


@pytest.mark.parametrize("factor,resets", [(INSIDE, False), (OUTSIDE, True)])
def test_clock_jump_back_edge(params, factor, resets):
    """The node clock going back by more than node.time_jump_threshold resets."""
    tracker = Tracker(params, Settings(time_jump_threshold=1.5, input_timeout=100.0))
    now = T0 + 10 * S
    assert tracker.height(now - 5 * S, 30.0, now).accepted
    reason = tracker.clock(now - ns(factor * 1.5))
    assert bool(reason) is resets, reason
    assert (dict(tracker.status(now).values)["resets"] == "1") is resets


# -- pairing: node.max_skew ------------------------------------------------------------


@pytest.mark.parametrize("factor,paired", [(INSIDE, True), (OUTSIDE, False)])
def test_pairing_max_skew_edge(params, factor, paired):
    """A height pairs with a speed sample at most node.max_skew away (a later one exists)."""
    tracker = Tracker(params, Settings(max_skew=0.1))
    assert tracker.speed(T0, -2.0, T0).accepted
    assert tracker.speed(T0 + 1 * S, -2.0, T0 + 1 * S).accepted
    stamp = T0 + ns(factor * 0.1)
    tracker.height(stamp, 30.0, T0 + 1 * S)
    done = tracker.run_pending()
    if paired:
        assert done is not None and done[0].speed_stamp_ns == T0
    else:
        assert done is None
        assert "not paired" in tracker.status(T0 + 1 * S).message


@pytest.mark.parametrize("factor,waiting", [(INSIDE, True), (OUTSIDE, False)])
def test_pairing_wait_ends_after_max_skew_of_node_time(params, factor, waiting):
    tracker = Tracker(params, Settings(max_skew=0.1))
    assert tracker.speed(T0, -2.0, T0).accepted
    late = T0 + 1 * S                                  # no speed at or after it yet
    tracker.height(late, 30.0, late)
    assert tracker.run_pending() is None
    status = tracker.status(late + ns(factor * 0.1))
    assert ("not paired" in status.message) is not waiting, status.message


# -- node.upward_speed_tolerance -------------------------------------------------------


@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
def test_upward_speed_tolerance_edge(params, factor, passes):
    tracker = Tracker(params, Settings(upward_speed_tolerance=0.8))
    outcome = tracker.speed(T0, factor * 0.8, T0)
    assert accepted(outcome) is passes, outcome.reason


# -- rest: |vz| <= node.speed_noise for node.rest_time, in the soil ----------------------


PERIOD_MS = 50
PENETRATION = [-20.0, -16.0, -12.0, -8.0, -4.0, -1.0]   # decelerating from 0.5 m above


def rest_flags(params, settings, quiet):
    """Feed a penetration then ``quiet`` speeds, 50 ms apart; at_rest after each quiet one."""
    tracker = Tracker(params, settings)
    t = T0
    assert tracker.height(t, 0.5, t).accepted
    flags = []
    for k, vz in enumerate(PENETRATION + list(quiet)):
        stamp = t + (k + 1) * PERIOD_MS * MS
        assert tracker.speed(stamp, vz, stamp).accepted, (k, vz)
        if k >= len(PENETRATION):
            flags.append(dict(tracker.status(stamp).values)["at_rest"] == "true")
    return flags


@pytest.mark.parametrize("sign", [+1, -1], ids=["upward", "downward"])
@pytest.mark.parametrize("rest_time", [0.5, 0.3])
def test_rest_after_exactly_rest_time_of_quiet_samples(params, sign, rest_time):
    """
    Check that rest comes after node.rest_time of quiet samples, not before.

    Quiet samples every 50 ms just inside the band (0.98 node.speed_noise, upward or
    downward): the first quiet one starts the wait; at rest with the one stamped
    node.rest_time later, not with the one before.
    """
    settings = Settings(speed_noise=0.2, rest_time=rest_time)
    flags = rest_flags(params, settings, [sign * INSIDE * 0.2] * 20)
    first = round(rest_time * 1000 / PERIOD_MS)
    assert flags.index(True) == first, flags


@pytest.mark.parametrize("sign", [+1, -1], ids=["upward", "downward"])
@pytest.mark.parametrize("factor,restarts", [(INSIDE, False), (OUTSIDE, True)])
def test_rest_band_edge_with_upward_and_downward_samples(params, sign, factor, restarts):
    """One sample just outside the band (either way) restarts the wait; just inside not."""
    settings = Settings(speed_noise=0.2, rest_time=0.5)
    quiet = [0.05] * 4 + [sign * factor * 0.2] + [0.05] * 20
    flags = rest_flags(params, settings, quiet)
    assert flags.index(True) == (4 + 1 + 10 if restarts else 10), flags


# -- the model's domain and the sensor's span ------------------------------------------


@pytest.mark.parametrize("factor,passes", [(INSIDE, True), (OUTSIDE, False)])
@pytest.mark.parametrize("end", ["min", "max"])
def test_declared_sensor_span_edges(params, factor, passes, end):
    """A reading within [min_range, max_range] is a height; outside it is refused."""
    low, high = 2.0, 40.0
    value = low / factor if end == "min" else high * factor
    outcome = Tracker(params).height(T0, value, T0, min_range=low, max_range=high)
    assert accepted(outcome) is passes, outcome.reason
    if not passes:
        assert "outside the sensor's span" in outcome.reason


# -- the declared range of every parameter and setting ---------------------------------


def _probes(spec):
    """
    Yield (value, accepted) just inside and just outside each declared bound, and at it.

    An integer steps by 1; an array of numbers (ArraySpec) is "> minimum and <=
    maximum" whatever minimum_inclusive says, as its allowed() text declares.
    """
    integer = isinstance(spec, IntegerSpec)
    low_inclusive = spec.minimum_inclusive and not isinstance(spec, ArraySpec)
    for bound, inclusive, side in ((spec.minimum, low_inclusive, -1),
                                   (spec.maximum, spec.maximum_inclusive, +1)):
        if bound is None:
            continue
        step = 1 if integer else EDGE * (abs(bound) if bound else 1e-3)
        yield bound - side * step, True
        yield bound + side * step, False
        yield bound, inclusive


NUMBER_SPECS = [s for s in [*ALL_SPECS.values(), *SETTING_SPECS]
                if s.choices is None and (s.minimum is not None or s.maximum is not None)]


@pytest.mark.parametrize("spec", NUMBER_SPECS, ids=[s.name for s in NUMBER_SPECS])
def test_every_declared_bound_at_its_edge(spec):
    """Each number's declared bounds: inside accepted, outside refused, the bound as declared."""
    for value, ok in _probes(spec):
        probe = [value] if spec.array or isinstance(spec, ArraySpec) else value
        if ok:
            spec.validate(probe)
        else:
            with pytest.raises(ParameterError, match=spec.name):
                spec.validate(probe)


@pytest.mark.parametrize("name,factor,ok", [
    ("node.max_skew", OUTSIDE, False), ("node.rest_time", INSIDE, True)])
def test_setting_bounds_hold_through_settings_updated(name, factor, ok):
    """Settings.updated (the node's and replay's path) applies the same bounds."""
    spec = next(s for s in SETTING_SPECS if s.name == name)
    value = spec.maximum * factor
    if ok:
        assert Settings().updated({name: value}).as_dict()[name] == value
    else:
        with pytest.raises(ParameterError, match=name):
            Settings().updated({name: value})
