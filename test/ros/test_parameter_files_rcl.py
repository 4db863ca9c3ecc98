# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Each section form of parameter_file_forms against a real rclpy node on those files.

The oracle: ``rclpy.init(args=['--ros-args', '--params-file', f, ...])`` in a context of
its own, a node with that full name declaring every override, and what it then holds.
"""

import array
import json
import os

import pytest
import rclpy
from rclpy.parameter import parameter_value_to_python
from rclpy.signals import SignalHandlerOptions

from anchor_predictor.cli import predict as predict_cli
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import (document_sections, merge_sections,
                                              model_values, node_parameters,
                                              parameters_from_yaml_text, read_parameter_file)
from anchor_predictor.physics.schema.entries import SCHEMA
from anchor_predictor.physics.schema.parameters import make_parameters
from anchor_predictor.physics.schema.specs import ParameterError

from ..parameter_file_forms import FORMS, REFUSED, same

# Parameters every rclpy node declares itself.
ROS_OWN = {"use_sim_time", "start_type_description_service"}


def received_by_rclpy(paths, full_name):
    """Return what a node named ``full_name`` holds on these files, or REFUSED."""
    namespace, _, name = full_name.rpartition("/")
    args = ["--ros-args"] + [a for p in paths for a in ("--params-file", str(p))]
    context = rclpy.Context()
    try:
        rclpy.init(args=args, context=context,
                   signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError:   # rcl refuses the file (RCLError, a RuntimeError)
        return REFUSED
    try:
        node = rclpy.create_node(name, namespace=namespace or "/", context=context,
                                 automatically_declare_parameters_from_overrides=True)
        values = {n: p.value for n, p in node.get_parameters_by_prefix("").items()
                  if n not in ROS_OWN}
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    return {n: list(v) if isinstance(v, (array.array, list)) else v
            for n, v in values.items()}


def received_by_reader(paths, full_name):
    """Return what the reader gives the node, or REFUSED."""
    try:
        found = merge_sections(document_sections(p.read_text(), str(p)) for p in paths)
    except ParameterError:
        return REFUSED
    return node_parameters(found, full_name)


@pytest.mark.parametrize("form", sorted(FORMS))
def test_the_reader_gives_what_rclpy_gives(tmp_path, form):
    texts, full_name, expected = FORMS[form]
    paths = []
    for i, text in enumerate(texts):
        paths.append(tmp_path / f"params{i}.yaml")
        paths[-1].write_text(text)
    assert os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE") == "LOCALHOST"
    oracle = received_by_rclpy(paths, full_name)
    assert same(oracle, expected), (form, oracle)
    assert same(received_by_reader(paths, full_name), oracle), form


def test_the_bundled_file_gives_the_node_what_the_reader_reads(tmp_path):
    from ..helpers import PARAMS_FILE
    oracle = received_by_rclpy([PARAMS_FILE], "/anchor_predictor")
    assert same(parameters_from_yaml_text(PARAMS_FILE.read_text()), oracle)


# -- the node as a process, and the tool, on one file of three sections -----------------

THREE_SECTIONS = ("anchor_predictor:\n  ros__parameters:\n"
                  "    soil: {density: 1700.0}\n    gravity: 9.8\n")


def test_the_node_and_anchor_predict_read_one_file_alike(tmp_path, capsys):
    """Both get what the reader gives: sections in file order, the last one winning."""
    from ..helpers import PARAMS_FILE
    from ..ros_harness import NodeProcess, Side
    path = tmp_path / "three.yaml"
    path.write_text(THREE_SECTIONS + PARAMS_FILE.read_text() + "/**/anchor_predictor:\n"
                    "  ros__parameters:\n    soil: {density: 1900.0}\n")
    expected = load_parameters(path)
    assert (expected.soil_density, expected.gravity) == (1900.0, 9.81)
    assert predict_cli.main(["--params-file", str(path), "--impact-speed", "10",
                             "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["final_depth_m"] == predict(expected, impact_speed=10.0).final_depth
    # In a namespace the relative anchor_predictor section no longer applies.
    in_ns = make_parameters(model_values(read_parameter_file(path, "/pf/anchor_predictor")))
    proc = NodeProcess(tmp_path / "node.log", "-r", "__ns:=/pf", params_file=path)
    side = Side("pf_test", namespace="/pf")
    try:
        client = side.parameters("/pf/anchor_predictor")
        names = [s.name for s in SCHEMA]
        got = side.call(client.get_parameters(names)).values
        held = {n: parameter_value_to_python(v) for n, v in zip(names, got)}
        held = {n: tuple(v) if isinstance(v, list) else v for n, v in held.items()}
    finally:
        side.close()
        proc.stop()
    assert {n: held[n] for n in names} == {n: in_ns[n] for n in names}
    assert (held["soil.density"], held["gravity"]) == (1900.0, 9.81)
