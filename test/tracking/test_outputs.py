# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""The contents of the node's outputs (outputs.py), shared by the node and the replay."""

import time

import pytest

from anchor_predictor.tracking import outputs
from anchor_predictor.model import load_parameters, predict
from anchor_predictor.parameter_files import default_params_path
from anchor_predictor.tracking import WARN, Request, Status

from ..fresh_imports import loaded_by
from ..helpers import REPO


def test_no_rclpy_or_rosbags_import():
    loaded = loaded_by("import anchor_predictor.tracking.outputs")
    assert isinstance(loaded, list) and not {"rclpy", "rosbags"} & set(loaded), loaded


def test_profile_contents_are_the_prediction_with_times_rounded_to_the_ns():
    params = load_parameters(default_params_path())
    prediction = predict(params, drop_height=10.0, speed=3.0)
    request = Request(1, params, 10.0, 3.0, 123_456_789, 123_456_789, None, "drop_height")
    contents = outputs.profile_contents(request, prediction, "mudline")
    assert (contents.stamp_ns, contents.frame_id, contents.joint_names) == \
        (123_456_789, "mudline", ["anchor_tip"])
    ref = prediction.profile
    assert contents.points() == [(d, u, a, round(t * 1_000_000_000)) for d, u, a, t in zip(
        ref.depth.tolist(), ref.speed.tolist(), ref.acceleration.tolist(),
        ref.time.tolist())]
    assert all(type(v) in (float, int) for v in contents.points()[0])
    assert outputs.scalar_results(prediction) == (prediction.final_depth,
                                                  prediction.impact_speed)


@pytest.mark.parametrize("full", [None, "/vessel/anchor_predictor"])
def test_status_fields(full):
    # Named as diagnostic_updater names its tasks: the full node name, namespace included.
    status = Status(WARN, "waiting for drop_height", (("resets", "0"),))
    fields = (outputs.status_fields(status) if full is None
              else outputs.status_fields(status, full))
    full = full or "/anchor_predictor"
    assert fields == (WARN, f"{full}: prediction", "waiting for drop_height", full,
                      [("resets", "0")])
    assert outputs.diagnostics_stamp_ns(-5) == 0


def _absolute(topic: str, namespace: str) -> str:
    return topic if topic.startswith("/") else f"{namespace}/{topic}"


def test_the_node_publishes_exactly_the_outputs_with_their_qos(tmp_path):
    """
    Check that the node publishes exactly the outputs, with their QoS.

    Over DDS, from a second node in another process: the node (in namespace /outq)
    publishes on exactly the topics of OUTPUTS (besides the standard /rosout,
    /parameter_events and the lifecycle's ~/transition_event), each with its type and the
    reliability and durability of its QoS (the history depth is not carried by discovery:
    the bag test below checks it).
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions

    from ..ros_harness import NodeProcess

    namespace = "/outq"
    want = {_absolute(t, namespace): (msgtype, spec)
            for t, (msgtype, spec) in outputs.OUTPUTS.items()}
    proc = NodeProcess(tmp_path / "node.log", "-r", f"__ns:={namespace}")
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    observer = rclpy.create_node("outputs_observer", context=context)
    try:
        def graph():
            if ("anchor_predictor", namespace) not in \
                    observer.get_node_names_and_namespaces():
                return {}, {t: [] for t in want}
            by_node = dict(observer.get_publisher_names_and_types_by_node(
                "anchor_predictor", namespace))
            ours = ("anchor_predictor", namespace)
            infos = {t: [i for i in observer.get_publishers_info_by_topic(t)
                         if (i.node_name, i.node_namespace) == ours]
                     for t in want}
            return by_node, infos

        deadline = time.monotonic() + 30.0
        while True:
            by_node, infos = graph()
            if (set(want) <= set(by_node) and all(infos.values())) \
                    or time.monotonic() > deadline:
                break
            time.sleep(0.1)
    finally:
        observer.destroy_node()
        rclpy.shutdown(context=context)
        code, _ = proc.stop()
    assert code == 0, proc.output()
    standard = {"/rosout", "/parameter_events", f"{namespace}/anchor_predictor/transition_event"}
    assert set(by_node) - standard == set(want), by_node
    for topic, (msgtype, spec) in want.items():
        assert by_node[topic] == [msgtype], topic
        (info,) = infos[topic]
        assert info.topic_type == msgtype, topic
        assert info.qos_profile.reliability == (
            ReliabilityPolicy.RELIABLE if spec.reliable else ReliabilityPolicy.BEST_EFFORT), \
            topic
        assert info.qos_profile.durability == (
            DurabilityPolicy.TRANSIENT_LOCAL if spec.transient_local
            else DurabilityPolicy.VOLATILE), topic


def test_the_replay_writes_exactly_the_outputs_with_their_qos(tmp_path):
    """
    Check that the replay writes exactly the outputs, with their QoS.

    The replay's output bag, its metadata.yaml read as plain YAML: exactly the topics
    of OUTPUTS (absolute), each with its type and one offered QoS profile of keep-last
    history with the depth, reliability and durability of OUTPUTS.
    """
    import yaml

    from anchor_predictor import replay

    sample = REPO / "data" / "sample_installation" / "mcap"
    assert replay.main([str(sample), "--out", str(tmp_path / "out")]) == 0
    info = yaml.safe_load((tmp_path / "out" / "metadata.yaml").read_text())
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"]
              for t in info["rosbag2_bagfile_information"]["topics_with_message_count"]}
    want = {_absolute(t, ""): value for t, value in outputs.OUTPUTS.items()}
    assert set(topics) == set(want)
    for topic, (msgtype, spec) in want.items():
        meta = topics[topic]
        assert meta["type"] == msgtype, topic
        qos = meta["offered_qos_profiles"]
        if isinstance(qos, str):        # older rosbag2 metadata: a YAML string
            qos = yaml.safe_load(qos)
        (offered,) = qos
        history = (offered["history"], offered["depth"])
        assert history in (("keep_last", spec.depth), (1, spec.depth)), topic
        assert offered["reliability"] in (("reliable", 1) if spec.reliable
                                          else ("best_effort", 2)), topic
        assert offered["durability"] in (("transient_local", 1) if spec.transient_local
                                         else ("volatile", 2)), topic


def test_stamp_conversions_round_trip():
    from types import SimpleNamespace

    from anchor_predictor.stamps import split_ns, to_ns
    for ns in (0, 1, 999_999_999, 1_000_000_000, 1_700_000_000_123_456_789, -1):
        sec, nanosec = split_ns(ns)
        assert 0 <= nanosec < 1_000_000_000
        assert to_ns(SimpleNamespace(sec=sec, nanosec=nanosec)) == ns
