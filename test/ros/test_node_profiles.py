# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node with a site profile (docs/model.md C11), as a real process over DDS.

The profile as double-array parameters with descriptors, the soil message carrying the
three arrays (atomically), the beyond_profile WARN on /diagnostics, refusals.

The node runs in the namespace /site, so that it never meets test_node's node.
"""

from __future__ import annotations

import textwrap

import pytest
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter
from std_msgs.msg import String

from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import parameters_from_yaml_text
from anchor_predictor.physics.schema.parameters import make_parameters

from ..ros_harness import PARAMS_FILE, NodeProcess, Side, open_side, run_node, values_of

NS = "/site"
NODE = NS + "/anchor_predictor"
SITE = textwrap.dedent("""
/**:
  ros__parameters:
    soil:
      profile_depth: [0, 4, 5, 15, 30]
      profile_strength: [1000.0, 6000.0, 20000.0, 30000.0, 50000.0]
      profile_density: [1450.0, 1550.0, 1750.0, 1800.0, 1900.0]
""")
NAMES = ["soil.profile_depth", "soil.profile_strength", "soil.profile_density"]


def site_params():
    base = load_parameters(PARAMS_FILE).as_dict()
    return make_parameters({**base, **parameters_from_yaml_text(SITE)})


@pytest.fixture(scope="module")
def site_node(tmp_path_factory):
    site = tmp_path_factory.mktemp("site") / "site.yaml"
    site.write_text(SITE)
    yield from run_node(tmp_path_factory, "site_node", "--params-file", str(site),
                        "-r", f"__ns:={NS}")


@pytest.fixture(scope="module")
def side(site_node):
    yield from open_side(Side("site_profile_test", namespace=NS))


def test_prediction_with_the_profile_and_the_beyond_profile_warning(side):
    params = site_params()
    deep = predict(params, drop_height=40.0, speed=8.0)
    assert deep.beyond_profile
    assert side.wait_depth(deep.final_depth, every=lambda: side.publish_state(40.0, -8.0))
    status = side.wait_status("final depth below the last point of the site profile",
                              every=lambda: side.publish_state(40.0, -8.0))
    assert status is not None and status.level == b"\x01"
    assert values_of(status)["beyond_profile"] == "true"
    shallow = predict(params, drop_height=1.0, speed=0.0)
    assert not shallow.beyond_profile
    assert side.wait_depth(shallow.final_depth, every=lambda: side.publish_state(1.0, 0.0))
    status = side.wait_status("predicting", check=lambda s: values_of(s)["beyond_profile"]
                              == "false", every=lambda: side.publish_state(1.0, 0.0))
    assert status is not None and status.level == b"\x00"


def test_profile_parameters_are_double_arrays_with_descriptors(side):
    client = side.parameters(NODE)
    got = side.call(client.get_parameters(NAMES)).values
    # The file's integer depths are stored as the doubles they are.
    assert [v.type for v in got] == [ParameterType.PARAMETER_DOUBLE_ARRAY] * 3
    assert list(got[0].double_array_value) == [0.0, 4.0, 5.0, 15.0, 30.0]
    described = side.call(client.describe_parameters(
        NAMES + ["soil.strength_gradient", "soil.mudline_strength"])).descriptors
    by_name = {d.name: d for d in described}
    for name in NAMES:
        assert by_name[name].type == ParameterType.PARAMETER_DOUBLE_ARRAY
    assert ("soil.mudline_strength and soil.strength_gradient are not used"
            in by_name["soil.profile_depth"].description)
    for name in ("soil.strength_gradient", "soil.mudline_strength"):
        assert "Not used when soil.profile_depth is given" in by_name[name].description
    assert "strictly increasing from 0" in by_name["soil.profile_depth"].description
    assert "strictly increasing, starting at 0" in \
        by_name["soil.profile_depth"].additional_constraints
    assert "as many values as soil.profile_depth" in \
        by_name["soil.profile_density"].additional_constraints


def test_soil_message_sets_the_three_arrays_atomically(side):
    params = site_params()
    new = {"soil.profile_depth": [0.0, 10.0, 40.0],
           "soil.profile_strength": [2000.0, 15000.0, 60000.0],
           "soil.profile_density": [1600.0, 1700.0, 1900.0]}
    changed = params.updated(new)
    expected = predict(changed, drop_height=12.0, speed=3.0)
    side.soil_pub.publish(String(data="soil:\n" + "".join(
        f"  {n.split('.')[1]}: {v}\n" for n, v in new.items())))
    assert side.wait_depth(expected.final_depth, every=lambda: side.publish_state(12.0, -3.0))
    client = side.parameters(NODE)
    got = side.call(client.get_parameters(NAMES)).values
    assert [list(v.double_array_value) for v in got] == list(new.values())

    # Unequal lengths: refused whole, nothing changes (not even the valid first array).
    side.soil_pub.publish(String(data='{"soil.profile_depth": [0, 3, 9, 20], '
                                      '"soil.profile_strength": [1000, 2000, 3000]}'))
    status = side.wait_status("soil rejected: soil.profile_strength")
    assert status is not None and "must have as many values" in status.message
    got = side.call(client.get_parameters(NAMES)).values
    assert [list(v.double_array_value) for v in got] == list(new.values())

    # Back to the file's profile, in JSON.
    side.soil_pub.publish(String(data='{"soil.profile_depth": [0, 4, 5, 15, 30], '
                                      '"soil.profile_strength": [1000, 6000, 20000, 30000, '
                                      '50000], "soil.profile_density": [1450, 1550, 1750, '
                                      '1800, 1900]}'))
    back = predict(params, drop_height=12.5, speed=3.0)
    assert side.wait_depth(back.final_depth, every=lambda: side.publish_state(12.5, -3.0))


@pytest.mark.parametrize("value,words", [
    ([0.0, 5.0, 5.0, 15.0, 30.0], "must be strictly increasing"),
    ([1.0, 4.0, 5.0, 15.0, 30.0], "must start at 0"),
    ([0.0, 4.0], "must have as many values"),
])
def test_param_set_of_a_bad_profile_is_refused(side, value, words):
    client = side.parameters(NODE)
    result = side.call(client.set_parameters([Parameter("soil.profile_depth",
                                                        Parameter.Type.DOUBLE_ARRAY, value)]))
    assert not result.results[0].successful
    assert words in result.results[0].reason
    got = side.call(client.get_parameters(["soil.profile_depth"])).values[0]
    assert list(got.double_array_value) == [0.0, 4.0, 5.0, 15.0, 30.0]


def test_a_bad_profile_in_the_file_stops_the_node_at_start(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SITE.replace("[0, 4, 5, 15, 30]", "[0, 4, 3, 15, 30]"))
    proc = NodeProcess(tmp_path / "bad.log", "--params-file", str(bad),
                       "-r", "__ns:=/badsite")
    code = proc.process.wait(30)
    proc.stop()
    assert code != 0
    assert "soil.profile_depth" in proc.output() and "strictly increasing" in proc.output()
