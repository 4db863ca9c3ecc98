# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's plan on a site profile (issue 19, item 8) as a real process over DDS.

/diagnostics says ``plan beyond_profile`` true while the plan's final depth lies below
the profile's last point (the layered site's 30 m), false once it does not.
"""

from __future__ import annotations

import pytest
from rclpy.parameter import Parameter

from anchor_predictor.model import load_parameters, plan_drop

from ..helpers import REPO, params_file_with
from ..ros_harness import open_side, run_node, values_of
from .test_node_plan import PLAN, PlanSide

LAYERED = REPO / "config" / "scenarios" / "layered_site.yaml"


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    return params_file_with(tmp_path_factory, "plan_profile", PLAN, base=LAYERED)


@pytest.fixture(scope="module")
def plan_node(tmp_path_factory, plan_file):
    yield from run_node(tmp_path_factory, "plan_profile_node", params_file=plan_file)


@pytest.fixture(scope="module")
def side(plan_node):
    yield from open_side(PlanSide("anchor_predictor_plan_profile_test"))


def test_the_plan_says_when_it_rests_beyond_the_profile(side, plan_file):
    params = load_parameters(plan_file)
    last = params.soil_profile_depth[-1]
    for target, beyond in ((35.0, "true"), (28.0, "false")):
        expected = plan_drop(params, target, 0.9)
        assert expected.beyond_profile is (expected.final_depth_p50 > last)
        if target != 35.0:
            client = side.parameters()
            done = side.call(client.set_parameters([Parameter("plan.target_depth",
                                                              value=target)]))
            assert done.results[0].successful
        assert side.wait_height(lambda h: h == expected.drop_height), side.heights
        status = side.wait_status("", check=lambda s: values_of(s).get(
            "plan drop_height (m)") == f"{expected.drop_height:.4f}")
        assert status is not None
        assert values_of(status)["plan beyond_profile"] == beyond, target
