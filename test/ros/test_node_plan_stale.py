# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
recommended_drop_height never holds a number for old inputs (issue 31, item 12), over DDS.

After a soil change the latched height of the old soil gave way to NaN at once and to
the new plan as soon as it existed; /diagnostics shows a plan's height only for the
current inputs, so that topic and diagnostics agree (before: the old 302.04 m stayed
latched for minutes while /diagnostics said "computing" beside a height never
published). The site is figure3_uncertain.yaml (16,384 samples: a plan takes a second
or more, long enough to be seen computing).
"""

from __future__ import annotations

import math

import pytest
from std_msgs.msg import String

from anchor_predictor.model import load_parameters, plan_drop

from ..helpers import REPO, params_file_with
from ..ros_harness import open_side, run_node, values_of
from .test_node_plan import PLAN, PlanSide

UNCERTAIN = REPO / "config" / "scenarios" / "figure3_uncertain.yaml"


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    return params_file_with(tmp_path_factory, "plan_stale", PLAN, base=UNCERTAIN)


@pytest.fixture(scope="module")
def plan_node(tmp_path_factory, plan_file):
    yield from run_node(tmp_path_factory, "plan_stale_node", params_file=plan_file)


@pytest.fixture(scope="module")
def side(plan_node):
    yield from open_side(PlanSide("anchor_predictor_plan_stale_test"))


def test_new_soil_gives_nan_then_the_new_plan_and_diagnostics_agree(side, plan_file):
    params = load_parameters(plan_file)
    old = plan_drop(params, 35.0, 0.9).drop_height
    new = plan_drop(params.updated({"soil.strength_gradient": 2500.0}), 35.0,
                    0.9).drop_height
    assert abs(new - old) > 1.0
    assert side.wait_height(lambda h: h == old, 60.0), side.heights
    seen = len(side.heights)
    first_status = len(side.diagnostics)
    side.soil_pub.publish(String(data="soil.strength_gradient: 2500.0"))
    assert side.wait_height(lambda h: h == new, 60.0), side.heights
    after = side.heights[seen:]
    # NaN first (the old soil's height withdrawn at once), then the new plan only.
    assert math.isnan(after[0]) and after[-1] == new, after
    assert all(math.isnan(h) or h == new for h in after), after
    # /diagnostics never showed the old height after the change, and showed the new one
    # only once it was published.
    assert side.wait_status("", check=lambda s: values_of(s).get(
        "plan drop_height (m)") == f"{new:.4f}", timeout=20.0) is not None
    shown = [values_of(s).get("plan drop_height (m)")
             for _, s in side.diagnostics[first_status:]]
    assert f"{old:.4f}" not in shown[1:], shown
    states = [(values_of(s).get("plan state"), values_of(s).get("plan drop_height (m)"))
              for _, s in side.diagnostics[first_status:]]
    assert all(height is None for state, height in states if state == "computing"), states
