# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's inputs of issue 19, items 1-2, in the pure tracker.

A spike after a dropout is refused by the physical bound over the gap, and a believed
outlier is dropped once the samples after it agree with each other (item 1); the first
height waits for its speed sample when a speed publisher exists, and is predicted at
speed 0, said so, when none does (item 2). The truth is ``predict`` of the state the
anchor is really in: 30 m above the mudline at 5 m/s (41.73 m), not 100 m/s (109.39 m)
nor at rest (41.35 m). Over DDS: ros/test_node_inputs_defects.py.
"""

from anchor_predictor.model import predict
from anchor_predictor.physics.anchor.water import WaterColumn
from anchor_predictor.tracking import Settings, Tracker
from anchor_predictor.tracking.gates import RESEED_SAMPLES
from anchor_predictor.tracking.health import NO_SPEED_PUBLISHER

NS = 1_000_000_000
T0 = 1_700_000_000 * NS


class Feed:
    """A tracker fed on a node clock that runs with the stamps; its predictions kept."""

    def __init__(self, params, speed_source=None):
        self.tracker = Tracker(params, Settings())
        if speed_source is not None:
            self.tracker.speed_source(speed_source)
        self.now = T0
        self.finals: list[float] = []

    def step(self, seconds):
        self.now += round(seconds * NS)

    def run(self):
        done = self.tracker.run_pending()
        if done is not None and done[1] is not None:
            self.finals.append(done[1].final_depth)

    def speed(self, vz):
        outcome = self.tracker.speed(self.now, vz, self.now)
        self.run()
        return outcome

    def height(self, value):
        outcome = self.tracker.height(self.now, value, self.now)
        self.run()
        return outcome

    def values(self):
        return dict(self.tracker.status(self.now).values)


def test_a_spike_after_a_dropout_is_refused_and_the_good_samples_taken(params):
    truth = predict(params, drop_height=30.0, speed=5.0).final_depth      # 41.73 m
    spiked = predict(params, drop_height=30.0, speed=100.0).final_depth   # 109.39 m
    feed = Feed(params)
    for _ in range(10):
        feed.speed(-5.0)
        feed.height(30.0)
        feed.step(0.05)
    for _ in range(20):                 # 1 s of heights, no speed sample
        feed.height(30.0)
        feed.step(0.05)
    spike = feed.speed(-100.0)
    assert not spike.accepted
    assert "after a gap longer than node.input_timeout" in spike.reason
    # What the anchor can gain in the 1.05 s: W'/m' of the free fall, no more.
    water = WaterColumn.from_parameters(params)
    gain = water.submerged_weight_n / water.effective_mass_kg
    assert f"{gain * 1.05 + 0.2:.3g} m/s at {gain:.3g} m/s^2" in spike.reason
    feed.height(30.0)
    for _ in range(10):
        feed.step(0.053)
        assert feed.speed(-5.0).accepted        # before: "changed by +95 m/s in 0.053 s"
        feed.height(30.0)
    assert feed.finals and set(feed.finals) == {truth} and spiked not in feed.finals
    assert feed.values()["implausible speed"] == "1"
    # A change the anchor can make in the gap passes: from 5 m/s, 12 m/s after 1.05 s.
    feed.step(1.05)
    assert feed.speed(-12.0).accepted


def test_a_believed_outlier_is_dropped_once_the_samples_after_it_agree(params):
    truth = predict(params, drop_height=30.0, speed=5.0).final_depth
    spiked = predict(params, drop_height=30.0, speed=100.0).final_depth
    feed = Feed(params)
    # The first sample is the spike: there is nothing to compare it with.
    assert feed.speed(-100.0).accepted
    feed.height(30.0)
    assert feed.finals == [spiked]
    refused = []
    for i in range(RESEED_SAMPLES):
        feed.step(0.053)
        refused.append(not feed.speed(-5.0 - 0.01 * i).accepted)
        feed.height(30.0)
    # The first ones are refused against the spike; the third, agreeing with them,
    # re-seeds the gate (before: refused until the spike aged out, 1 s later).
    assert refused == [True] * (RESEED_SAMPLES - 1) + [False]
    values = feed.values()
    assert values["speed reseeds"] == "1"
    assert "twist.linear.z = -100 m/s" in values["last speed reseed"]
    assert "that reference was the outlier" in values["last speed reseed"]
    feed.step(0.053)
    assert feed.speed(-5.0).accepted
    feed.height(30.0)
    assert feed.finals[-1] == truth
    # The spike is gone from the speed history: a height stamped at its instant no
    # longer pairs with it.
    speeds = [s.value for s in feed.tracker.measured.speeds]
    assert 100.0 not in speeds and speeds[:RESEED_SAMPLES] == [5.0, 5.01, 5.02]


def test_the_first_height_waits_for_its_speed_when_a_publisher_exists(params):
    truth = predict(params, drop_height=30.0, speed=5.0).final_depth      # 41.73 m
    at_rest = predict(params, drop_height=30.0, speed=0.0).final_depth    # 41.35 m
    feed = Feed(params, speed_source=True)
    feed.height(30.0)                   # handled before the speed of the same instant
    assert feed.finals == []            # before: 41.35 m latched at once
    feed.speed(-5.0)
    assert feed.finals == [truth] and at_rest != truth
    # No speed sample within node.max_skew: "not paired", as for any later height.
    late = Feed(params, speed_source=True)
    late.height(30.0)
    late.step(0.06)
    status = late.tracker.status(late.now)
    assert "not paired" in status.message and late.finals == []


def test_without_a_speed_publisher_speed_0_is_assumed_and_said(params):
    at_rest = predict(params, drop_height=30.0, speed=0.0).final_depth
    feed = Feed(params, speed_source=False)
    feed.height(30.0)
    assert feed.finals == [at_rest]
    assert feed.tracker.status(feed.now).message == NO_SPEED_PUBLISHER
    # Unknown (the pure default) is as before: speed 0, the usual message.
    plain = Feed(params)
    plain.height(30.0)
    assert plain.finals == [at_rest]
    assert plain.tracker.status(plain.now).message == "predicting"
