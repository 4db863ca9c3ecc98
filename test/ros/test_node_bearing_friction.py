# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node with ``model.kind`` (docs/model.md C15): declared through the schema, set over DDS.

A real node process on loopback (ros_harness.py): the parameter is a string the node
declares with the schema's choices; setting it to ``bearing_friction`` re-predicts the
measured state with that model (the library's depth), a bad kind is refused by name.
"""

from __future__ import annotations

from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter

import pytest

from anchor_predictor.model import predict

from ..ros_harness import Side, open_side, run_node


@pytest.fixture(scope="module")
def node_proc(tmp_path_factory):
    yield from run_node(tmp_path_factory, "node_bearing_friction")


@pytest.fixture(scope="module")
def side(node_proc):
    yield from open_side(Side("anchor_predictor_bearing_friction_test"))


def test_model_kind_is_declared_and_switches_the_model(side, params):
    side.publish_state(22.0, -3.0)
    assert side.wait_depth(predict(params, drop_height=22.0, speed=3.0).final_depth,
                           every=lambda: side.publish_state(22.0, -3.0))
    client = side.parameters()
    got = side.call(client.get_parameters(["model.kind", "model.tip_bearing_factor"])).values
    assert (got[0].type, got[0].string_value) == (ParameterType.PARAMETER_STRING,
                                                  "sharma2019")
    assert got[1].double_value == 12.0
    result = side.call(client.set_parameters([Parameter("model.kind",
                                                        value="bearing_friction")]))
    assert result.results[0].successful, result.results[0].reason
    other = params.updated({"model.kind": "bearing_friction"})
    expected = predict(other, drop_height=22.0, speed=3.0).final_depth
    assert expected != pytest.approx(predict(params, drop_height=22.0, speed=3.0)
                                     .final_depth, rel=0.05)
    assert side.wait_depth(expected, every=lambda: side.publish_state(22.0, -3.0))
    result = side.call(client.set_parameters([Parameter("model.kind", value="hydro")]))
    assert not result.results[0].successful
    assert "model.kind = 'hydro'" in result.results[0].reason
