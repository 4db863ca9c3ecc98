# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's drop plan (issue 13) as a real process over DDS.

The latched recommended_drop_height equals plan_drop of the node's parameters, follows a
parameter or soil change, is NaN for an unreachable target, and /diagnostics shows the plan
and the measured hang height against it.
"""

from __future__ import annotations

import math

import pytest
from rclpy.parameter import Parameter
from std_msgs.msg import Float64, String

from anchor_predictor.model import load_parameters, plan_drop

from ..helpers import params_file_with
from ..ros_harness import LATCHED, Side, open_side, run_node, values_of

PLAN = "    plan:\n      target_depth: 35.0\n      confidence: 0.9\n"


class PlanSide(Side):
    def __init__(self, name):
        super().__init__(name)
        self.heights: list[float] = []
        self.node.create_subscription(Float64, "recommended_drop_height",
                                      lambda m: self.heights.append(m.data), LATCHED)

    def wait_height(self, check, timeout=20.0, every=None) -> bool:
        return bool(self.spin_until(lambda: self.heights and check(self.heights[-1]),
                                    timeout, every))


@pytest.fixture(scope="module")
def plan_params_file(tmp_path_factory):
    return params_file_with(tmp_path_factory, "plan", PLAN)


@pytest.fixture(scope="module")
def plan_node(tmp_path_factory, plan_params_file):
    yield from run_node(tmp_path_factory, "plan_node", params_file=plan_params_file)


@pytest.fixture(scope="module")
def side(plan_node):
    yield from open_side(PlanSide("anchor_predictor_plan_test"))


def test_the_recommendation_is_the_plan_of_the_nodes_parameters(side, plan_params_file):
    params = load_parameters(plan_params_file)
    expected = plan_drop(params, 35.0, 0.9)
    assert side.wait_height(lambda h: h == expected.drop_height), side.heights
    status = side.wait_status("", check=lambda s: values_of(s).get(
        "plan drop_height (m)") == f"{expected.drop_height:.4f}")
    assert status is not None
    values = values_of(status)
    assert values["plan target_depth (m)"] == "35.000"
    assert values["plan confidence"] == "0.900"
    assert values["plan reachable"] == "true"
    assert values["plan max_reachable_depth (m)"] == f"{expected.max_reachable_depth:.4f}"
    # The hang height against the plan: the anchor hanging 20 m and 5 m above the
    # mudline is above and below the plan (9.78 m here) by so much.
    assert 5.0 < expected.drop_height < 20.0
    for hang, side_word in ((20.0, "above"), (5.0, "below")):
        assert side.wait_status("", every=lambda: side.publish_state(hang, 0.0),
                                check=lambda s: values_of(s).get("hang_height vs plan (m)")
                                == f"{hang - expected.drop_height:+.3f} ({side_word} the "
                                   "plan)"), hang
    late = PlanSide("anchor_predictor_plan_late")
    try:
        assert late.wait_height(lambda h: h == expected.drop_height, 10.0)
    finally:
        late.close()


def test_a_soil_change_replans(side, plan_params_file):
    params = load_parameters(plan_params_file).updated({"soil.strength_gradient": 2500.0})
    expected = plan_drop(params, 35.0, 0.9)
    side.soil_pub.publish(String(data="soil.strength_gradient: 2500.0"))
    assert side.wait_height(lambda h: h == expected.drop_height), side.heights
    client = side.parameters()
    restore = side.call(client.set_parameters([
        Parameter("soil.strength_gradient", value=1500.0)]))
    assert restore.results[0].successful


def test_an_unreachable_target_publishes_nan_and_says_so(side, plan_params_file):
    params = load_parameters(plan_params_file)
    deepest = plan_drop(params, 500.0, 0.9)
    assert not deepest.reachable
    client = side.parameters()
    result = side.call(client.set_parameters([Parameter("plan.target_depth", value=500.0)]))
    assert result.results[0].successful
    assert side.wait_height(math.isnan), side.heights
    status = side.wait_status("", check=lambda s: values_of(s).get("plan reachable")
                              == "false")
    assert status is not None
    values = values_of(status)
    assert values["plan max_reachable_depth (m)"] == f"{deepest.max_reachable_depth:.4f}"
    assert values["plan drop_height (m)"] == ""
    # A bad confidence is refused by the schema's rule; the plan stays as it was.
    refused = side.call(client.set_parameters([Parameter("plan.confidence", value=1.0)]))
    assert not refused.results[0].successful
    assert "plan.confidence" in refused.results[0].reason
    back = side.call(client.set_parameters([Parameter("plan.target_depth", value=35.0)]))
    assert back.results[0].successful
    expected = plan_drop(params, 35.0, 0.9)
    assert side.wait_height(lambda h: h == expected.drop_height), side.heights
