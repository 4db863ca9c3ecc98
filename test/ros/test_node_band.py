# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's band (issue 11) as a real process over DDS.

Latched final_depth_p10/p50/p90 and profile_band equal predict_band of the measured state,
band key values on /diagnostics, the newest state wins a burst (coalesced), no band without
varied parameters.
"""

from __future__ import annotations

import os

import pytest
from std_msgs.msg import Float64
from trajectory_msgs.msg import JointTrajectory

from anchor_predictor.model import load_parameters, predict, predict_band

from ..helpers import PARAMS_FILE, params_file_with
from ..ros_harness import (LATCHED, LATE_DEPTH_10, NodeProcess, Side, claim_other_domain,
                           open_side, run_node, values_of)

UNCERTAINTY = ("    uncertainty:\n"
               "      parameters: [soil.strength_gradient, soil.adhesion_factor]\n"
               "      cov: [0.2, 0.25]\n      samples: 2048\n")


class BandSide(Side):
    def __init__(self, name, domain_id=None, results_qos=LATCHED):
        super().__init__(name, domain_id=domain_id, results_qos=results_qos)
        self.bands = {t: [] for t in ("final_depth_p10", "final_depth_p50",
                                      "final_depth_p90")}
        for topic, values in self.bands.items():
            self.node.create_subscription(Float64, topic,
                                          lambda m, v=values: v.append(m.data),
                                          results_qos)
        self.band_profiles: list[JointTrajectory] = []
        self.node.create_subscription(JointTrajectory, "profile_band",
                                      self.band_profiles.append, results_qos)

    def wait_band(self, expected, every=None, timeout=60.0) -> bool:
        # 60 s: a 2048-sample band takes 1-2 s on a quiet core, far more on shared ones.
        def arrived():
            return all(self.bands[f"final_depth_{p}"]
                       and self.bands[f"final_depth_{p}"][-1]
                       == getattr(expected, f"final_depth_{p}") for p in ("p10", "p50", "p90"))
        return bool(self.spin_until(arrived, timeout, every))


@pytest.fixture(scope="module")
def band_params_file(tmp_path_factory):
    return params_file_with(tmp_path_factory, "band", UNCERTAINTY)


@pytest.fixture(scope="module")
def band_node(tmp_path_factory, band_params_file):
    yield from run_node(tmp_path_factory, "band_node", params_file=band_params_file)


@pytest.fixture(scope="module")
def side(band_node):
    yield from open_side(BandSide("anchor_predictor_band_test"))


def test_band_of_the_measured_state_is_published_latched(side, band_params_file):
    params = load_parameters(band_params_file)
    expected = predict_band(params, drop_height=20.0, speed=5.0)
    point = predict(params, drop_height=20.0, speed=5.0)
    # Re-sent with one stamp: one state, so one band (a fresh stamp each time would
    # have the node compute a 2048-sample band for every copy while this waits).
    first = side.now_msg()
    assert side.wait_band(expected, every=lambda: side.publish_state(20.0, -5.0, first)), \
        side.bands
    assert side.wait_depth(point.final_depth, timeout=5.0)
    assert side.spin_until(lambda: side.band_profiles and side.band_profiles[-1]
                           .points[-1].positions[0] == expected.depth_grid[-1], 5.0)
    band = side.band_profiles[-1]
    assert band.joint_names == ["anchor_tip_p10", "anchor_tip_p50", "anchor_tip_p90"]
    assert band.header.frame_id == "mudline"
    assert len(band.points) == len(expected.depth_grid)
    for i, p in enumerate(band.points):
        assert list(p.positions) == [expected.depth_grid[i]] * 3
        assert list(p.velocities) == [expected.speed_p10[i], expected.speed_p50[i],
                                      expected.speed_p90[i]]
    status = side.wait_status("", check=lambda s: values_of(s).get(
        "band_final_depth_p50 (m)") == f"{expected.final_depth_p50:.4f}")
    assert status is not None
    values = values_of(status)
    assert values["band_samples"] == "2048" and values["band_failed"] == "0"
    assert values["band_driver"] == expected.driver
    assert values["band_spread (m)"] == f"{expected.spread:.4f}"
    assert float(values["band_compute_time (ms)"]) > 0.0
    # A late subscriber that would keep 10 gets the latched band of the newest state
    # only: one message per band topic (documented depth 1; discovery does not show it).
    # One state, its messages re-sent with the same stamp (the same state: one band),
    # so that no band of a later copy comes after the late subscriber has joined.
    newer = predict_band(params, drop_height=21.0, speed=5.0)
    stamp = side.now_msg()
    assert side.wait_band(newer, every=lambda: side.publish_state(21.0, -5.0, stamp)), \
        side.bands
    late = BandSide("anchor_predictor_band_late", results_qos=LATE_DEPTH_10)
    try:
        assert late.wait_band(newer, timeout=10.0)
        assert late.spin_until(lambda: late.band_profiles, 5.0)
        late.spin_for(1.0)      # anything more than the latched message would come now
        assert {topic: len(values) for topic, values in late.bands.items()} == {
            topic: 1 for topic in late.bands}, late.bands
        assert len(late.band_profiles) == 1
    finally:
        late.close()


def test_a_burst_ends_with_the_band_of_the_newest_state(side, band_params_file):
    params = load_parameters(band_params_file)
    heights = [30.0 - 0.5 * i for i in range(20)]
    for h in heights:
        side.publish_state(h, -1.0)
        side.spin_for(0.01)
    expected = predict_band(params, drop_height=heights[-1], speed=1.0)
    stamp = side.now_msg()      # one state re-sent: one band more at most
    assert side.wait_band(expected, every=lambda: side.publish_state(heights[-1], -1.0,
                                                                     stamp))
    status = side.wait_status("", check=lambda s: values_of(s).get(
        "band_final_depth_p50 (m)") == f"{expected.final_depth_p50:.4f}")
    values = values_of(status)
    # Far fewer bands than point predictions: states offered during a band coalesce.
    assert int(values["band_coalesced"]) > 0
    assert int(values["bands_computed"]) < int(values["predictions_made"])


def test_no_band_topics_without_varied_parameters(tmp_path):
    # In a domain of its own: the band node of this module's other tests is still up.
    domain, lock = claim_other_domain()
    proc = NodeProcess(tmp_path / "node.log", env=dict(os.environ, ROS_DOMAIN_ID=str(domain)))
    s = BandSide("anchor_predictor_no_band", domain_id=domain)
    try:
        expected = predict(load_parameters(PARAMS_FILE), drop_height=12.0, speed=1.0)
        assert s.wait_depth(expected.final_depth, every=lambda: s.publish_state(12.0, -1.0))
        s.spin_for(1.0)
        assert not any(s.bands.values()) and not s.band_profiles
        status = s.wait_status("predicting")
        assert "band_samples" not in values_of(status)
    finally:
        s.close()
        proc.stop()
        lock.close()


def test_uncertainty_set_at_runtime_changes_the_band(side, band_params_file):
    """
    Check that uncertainty set at runtime changes the band.

    ros2 param set (atomically: the lists must agree) re-runs the prediction; the band
    of the new settings follows.
    """
    from rclpy.parameter import Parameter

    client = side.parameters()
    result = side.call(client.set_parameters_atomically([
        Parameter("uncertainty.parameters", Parameter.Type.STRING_ARRAY,
                  ["soil.rate_parameter"]),
        Parameter("uncertainty.cov", Parameter.Type.DOUBLE_ARRAY, [0.3]),
        Parameter("uncertainty.samples", Parameter.Type.INTEGER, 1024)]))
    assert result.result.successful, result.result.reason
    params = load_parameters(band_params_file).updated({
        "uncertainty.parameters": ["soil.rate_parameter"], "uncertainty.cov": [0.3],
        "uncertainty.samples": 1024})
    expected = predict_band(params, drop_height=14.0, speed=2.0)
    stamp = side.now_msg()      # one state re-sent: one band
    assert side.wait_band(expected, every=lambda: side.publish_state(14.0, -2.0, stamp))
    bad = side.call(client.set_parameters_atomically([
        Parameter("uncertainty.cov", Parameter.Type.DOUBLE_ARRAY, [0.3, 0.2])]))
    assert not bad.result.successful and "uncertainty.cov has 2 values" in bad.result.reason
