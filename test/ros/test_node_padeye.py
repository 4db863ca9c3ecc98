# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The top's and padeye's final depths on /diagnostics, from the node as a real process.

The node runs with ``anchor.padeye_offset`` from its parameter file, in the namespace
/padeye (so that it never meets test_node's node); the key values are held to the
library's final depth less ``anchor.length`` and the offset, also for a rest with the
top above the mudline, and the offset is a declared, settable double with its rule.
"""

from __future__ import annotations

import textwrap

import pytest
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter

from anchor_predictor.model import load_parameters, predict

from ..ros_harness import PARAMS_FILE, Side, open_side, run_node, values_of

NS = "/padeye"
NODE = NS + "/anchor_predictor"
OFFSET = 12.5
LENGTH = 15.3
EXTRA = textwrap.dedent(f"""
/**:
  ros__parameters:
    anchor:
      padeye_offset: {OFFSET}
""")


@pytest.fixture(scope="module")
def padeye_node(tmp_path_factory):
    path = tmp_path_factory.mktemp("padeye") / "padeye.yaml"
    path.write_text(EXTRA)
    yield from run_node(tmp_path_factory, "padeye_node", "--params-file", str(path),
                        "-r", f"__ns:={NS}")


@pytest.fixture(scope="module")
def side(padeye_node):
    yield from open_side(Side("padeye_test", namespace=NS))


def wait_keys(side, params, height, speed):
    """Return the key values of the status once it shows the prediction for the state."""
    expected = predict(params, drop_height=height, speed=speed).final_depth
    assert side.wait_depth(expected, every=lambda: side.publish_state(height, -speed))
    status = side.wait_status("", check=lambda s: values_of(s)["final_depth (m)"]
                              == f"{expected:.4f}",
                              every=lambda: side.publish_state(height, -speed))
    assert status is not None
    return expected, values_of(status)


def test_key_values_are_the_final_depth_less_length_and_offset(side):
    params = load_parameters(PARAMS_FILE)
    final, values = wait_keys(side, params, 20.0, 5.0)
    assert final > LENGTH
    assert values["top_depth (m)"] == f"{final - LENGTH:.4f}"
    assert values["padeye_depth (m)"] == f"{final - OFFSET:.4f}"


def test_a_shallow_rest_gives_negative_depths(side):
    client = side.parameters(NODE)
    stiff = Parameter("soil.strength_gradient", Parameter.Type.DOUBLE, 40000.0)
    (result,) = side.call(client.set_parameters([stiff])).results
    assert result.successful, result.reason
    try:
        params = load_parameters(PARAMS_FILE).updated({"soil.strength_gradient": 40000.0})
        final, values = wait_keys(side, params, 0.5, 2.0)
        assert final < OFFSET
        top, padeye = float(values["top_depth (m)"]), float(values["padeye_depth (m)"])
        assert top == pytest.approx(final - LENGTH, abs=1e-4) and top < 0
        assert padeye == pytest.approx(final - OFFSET, abs=1e-4) and padeye < 0
    finally:
        back = Parameter("soil.strength_gradient", Parameter.Type.DOUBLE, 1500.0)
        side.call(client.set_parameters([back]))


def test_offset_is_a_declared_double_with_its_rule(side):
    client = side.parameters(NODE)
    (value,) = side.call(client.get_parameters(["anchor.padeye_offset"])).values
    assert value.type == ParameterType.PARAMETER_DOUBLE
    assert value.double_value == OFFSET
    (descriptor,) = side.call(client.describe_parameters(["anchor.padeye_offset"])).descriptors
    assert "at most anchor.length" in descriptor.additional_constraints
    too_long = Parameter("anchor.padeye_offset", Parameter.Type.DOUBLE, LENGTH + 1.0)
    (result,) = side.call(client.set_parameters([too_long])).results
    assert not result.successful
    assert "anchor.padeye_offset" in result.reason and "anchor.length" in result.reason
