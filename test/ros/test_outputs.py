# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's outputs (tracking/outputs.py) as the node offers them over DDS.

The topics, types and QoS that tracking/test_outputs.py holds without ROS, seen here by
a second node in another process.
"""

import time

from anchor_predictor.tracking import outputs

from ..tracking.test_outputs import _absolute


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
