# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's inputs of issue 19, items 1-2, as real processes over DDS.

Item 1, the issue's scenario: the anchor hangs 30 m up at 5 m/s (41.73 m); after more
than node.input_timeout without a speed sample one twist.linear.z = -100 arrives, then
good -5 m/s samples. The spike is refused by the physical bound over the gap, the good
samples are taken, final_depth never reads 109.39 m. Item 2: on a fresh node the first
drop_height handled before the speed sample of its instant waits for it (the first
final_depth is 41.73 m, not the 41.35 m of speed 0); a node with no speed publisher
predicts at speed 0 and says so. The pure tracker: tracking/test_input_defects.py.
"""

from __future__ import annotations

from anchor_predictor.model import predict
from anchor_predictor.tracking.health import NO_SPEED_PUBLISHER

from ..ros_harness import NodeProcess, Side, values_of


def _matched(side: Side) -> bool:
    return side.height_pub.get_subscription_count() >= 1 \
        and side.speed_pub.get_subscription_count() >= 1


def _node_and_side(tmp_path, name: str, **kwargs):
    proc = NodeProcess(tmp_path / f"{name}.log", "-r", f"__ns:=/{name}", **kwargs)
    side = Side(f"{name}_test", namespace=f"/{name}")
    return proc, side


def test_a_spike_after_a_dropout_is_refused_over_dds(tmp_path, params):
    truth = predict(params, drop_height=30.0, speed=5.0).final_depth      # 41.73 m
    spiked = predict(params, drop_height=30.0, speed=100.0).final_depth   # 109.39 m
    proc, side = _node_and_side(tmp_path, "spike", input_timeout=1.0)
    try:
        assert side.wait_depth(truth, every=lambda: side.publish_state(30.0, -5.0),
                               timeout=30.0), proc.output()[-2000:]
        # More than node.input_timeout of heights without a speed sample.
        side.spin_for(1.1)
        stamp = side.publish_height(30.0)
        side.publish_speed(-100.0, stamp)
        side.spin_for(0.06)

        def good():
            side.publish_state(30.0, -5.0)
        # The good samples, as an IMU sends them (every 53 ms here) for a second.
        side.spin_until(lambda: False, 1.0, every=good, period=0.053)
        status = side.wait_status("", every=good, check=lambda s: values_of(s)[
            "final_depth (m)"] == f"{truth:.4f}" and "after a gap" in values_of(s)[
            "last_error"])
        assert status is not None, side.diagnostics[-1][1] if side.diagnostics else None
        assert spiked not in side.depths and side.depths[-1] == truth   # before: 109.39
        # Only the spike refused: the good samples after it were taken.
        assert values_of(status)["implausible speed"] == "1"
    finally:
        side.close()
        proc.stop()


def test_the_first_height_waits_for_its_speed_sample_over_dds(tmp_path, params):
    truth = predict(params, drop_height=30.0, speed=5.0).final_depth      # 41.73 m
    at_rest = predict(params, drop_height=30.0, speed=0.0).final_depth    # 41.35 m
    proc, side = _node_and_side(tmp_path, "first")
    try:
        assert side.spin_until(lambda: _matched(side), 20.0)
        side.spin_for(0.5)            # the node has seen both publishers too

        def height_then_speed():
            stamp = side.publish_height(30.0)
            side.spin_for(0.01)       # handled first, as when both arrive together
            side.publish_speed(-5.0, stamp)
        assert side.wait_depth(truth, every=height_then_speed, timeout=20.0)
        assert side.depths[0] == truth and at_rest not in side.depths   # before: 41.35
    finally:
        side.close()
        proc.stop()


def test_without_a_speed_publisher_the_node_assumes_rest_and_says_so(tmp_path, params):
    at_rest = predict(params, drop_height=30.0, speed=0.0).final_depth
    proc, side = _node_and_side(tmp_path, "nospeed")
    try:
        side.node.destroy_publisher(side.speed_pub)
        assert side.wait_depth(at_rest, every=lambda: side.publish_height(30.0),
                               timeout=20.0)
        status = side.wait_status(NO_SPEED_PUBLISHER,
                                  every=lambda: side.publish_height(30.0))
        assert status is not None and status.level == b"\x00"
    finally:
        side.close()
        proc.stop()
