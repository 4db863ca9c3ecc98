# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""Stamps and feeding of the tracker tests: readings in as the replay feeds them."""

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S  # an arbitrary epoch stamp (ns)


def deliver(tracker, stamp_ns: int, topic: str, value, now_ns: int):
    """Hand one reading of ``topic`` (drop_height, speed or soil) to the tracker."""
    if topic == "drop_height":
        return tracker.height(stamp_ns, value, now_ns)
    if topic == "speed":
        return tracker.speed(stamp_ns, value, now_ns)
    return tracker.soil(value, now_ns)


def fed(tracker, drop):
    """Feed every reading of a simulated drop (node time = the stamp); yield each run."""
    for event in drop.events():
        deliver(tracker, event.stamp_ns, event.topic, event.value, event.stamp_ns)
        yield tracker.run_pending()
