# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 9, the node side: the node in real processes over DDS on loopback.

The node as an integrator meets it (conftest.py isolates the domain). Per-topic QoS
overrides, start-up refusals of the params file, soil publishers without QoS warnings, log
rate limiting by kind of reason, start-up signals, the full diagnostic name, ``~/reset``,
``predicted_path`` and the time keys on /diagnostics.
"""

from __future__ import annotations

import signal
import sys
import time

import pytest
import rclpy
from nav_msgs.msg import Path as PathMsg
from rclpy.context import Context
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String
from std_srvs.srv import Trigger

from anchor_predictor.model import predict
from anchor_predictor.ros.rejection_log import RejectionLog, reason_key
from anchor_predictor.ros.startup import StartupError, check_params_files
from anchor_predictor.ros.callbacks import OUR_NAMES
from test.ros_harness import (LATCHED, RELIABLE, NodeProcess, Side, open_side,
                              run_node, values_of, wait_loading_rclpy)

NS = "/integ"
FRAME = "seabed"


@pytest.fixture(scope="module")
def node_proc(tmp_path_factory):
    yield from run_node(tmp_path_factory, "integ", "-r", f"__ns:={NS}",
                        "-p", f"node.frame_id:={FRAME}")


@pytest.fixture(scope="module")
def side(node_proc):
    s = Side("integ_test", namespace=NS)
    s.paths: list = []
    s.node.create_subscription(PathMsg, "predicted_path", s.paths.append, LATCHED)
    yield from open_side(s)


def wait_exit(proc: NodeProcess, timeout: float = 20.0) -> int:
    try:
        return proc.process.wait(timeout)
    finally:
        proc.stop()


# -- defect 1: one QoS override per topic -------------------------------------------

def test_qos_override_touches_only_its_topic(tmp_path, params):
    ns = "/qos"
    proc = NodeProcess(tmp_path / "node_qos.log", "-r", f"__ns:={ns}", "-p",
                       f"qos_overrides.{ns}/drop_height.subscription.reliability:=reliable")
    other = Side("qos_test", namespace=ns)
    try:
        def reliability(topic):
            infos = other.node.get_subscriptions_info_by_topic(f"{ns}/{topic}")
            return infos[0].qos_profile.reliability if infos else None
        assert other.spin_until(lambda: reliability("soil") is not None, 15.0)
        assert reliability("drop_height") == ReliabilityPolicy.RELIABLE
        assert reliability("speed") == ReliabilityPolicy.BEST_EFFORT
        assert reliability("soil") == ReliabilityPolicy.BEST_EFFORT
        # The IMU publishes with sensor-data QoS (best effort): its speed must be used.
        expected = predict(params, drop_height=20.0, speed=5.0)
        assert other.wait_depth(expected.final_depth,
                                every=lambda: other.publish_state(20.0, -5.0)), \
            (other.depths[-3:], expected.final_depth)
    finally:
        other.close()
        proc.stop()


# -- defects 6 and 7: the params file at start ------------------------------------

def fatal_lines(output: str) -> list[str]:
    return [line for line in output.splitlines() if "FATAL" in line]


@pytest.mark.parametrize("text,words", [
    ("/**:\n  ros__parameters:\n    soil:\n      strenght_gradient: 3000.0\n",
     ["'soil.strenght_gradient'", "did you mean 'soil.strength_gradient'"]),
    ("/**/anchor_predictor:\n  ros__parameters:\n    node:\n      input_timout: 2.0\n",
     ["'node.input_timout'", "did you mean 'node.input_timeout'"]),
])
def test_unknown_parameter_in_params_file_is_fatal(tmp_path, text, words):
    extra = tmp_path / "typo.yaml"
    extra.write_text(text)
    proc = NodeProcess(tmp_path / "node_typo.log", "--params-file", str(extra),
                       "-r", "__ns:=/typo")
    code = wait_exit(proc)
    output = proc.output()
    assert code == 2, output
    lines = fatal_lines(output)
    assert len(lines) == 1 and all(w in lines[0] for w in words), output
    assert "Traceback" not in output and "ready" not in output


@pytest.mark.parametrize("content,words", [
    (None, "cannot read it"),
    ("/**:\n  ros__parameters:\n    soil: [1, {a: 2}\n", "not valid YAML"),
    ("- just\n- a list\n", "expected a mapping"),
    ("/**:\n  parameters: {}\n", "must contain a mapping 'ros__parameters'"),
    # Valid YAML and known names, but rcl itself refuses it (a list of mixed types).
    ("/**:\n  ros__parameters:\n    anchor:\n      mass: [1, 'a']\n", "params file"),
])
def test_missing_or_malformed_params_file_is_one_fatal_line(tmp_path, content, words):
    path = tmp_path / "given.yaml"
    if content is not None:
        path.write_text(content)
    proc = NodeProcess(tmp_path / "node_bad.log", params_file=path)
    code = wait_exit(proc)
    output = proc.output()
    assert code == 2, output
    lines = fatal_lines(output)
    assert len(lines) == 1 and words in lines[0], output
    assert "Traceback" not in output


def test_params_file_check_follows_rcl_sections(tmp_path):
    path = tmp_path / "shared.yaml"
    path.write_text("other_node:\n  ros__parameters:\n    whatever: 1\n"
                    "/vessel/anchor_predictor:\n  ros__parameters:\n    soil:\n"
                    "      density: 1900.0\n      densty: 1.0\n"
                    "/**:\n  ros__parameters:\n    use_sim_time: true\n"
                    "    qos_overrides:\n      /speed:\n        subscription:\n"
                    "          reliability: reliable\n")
    args = ["--ros-args", "--params-file", str(path)]
    check_params_files(args, OUR_NAMES)   # root namespace: the /vessel section is not its
    with pytest.raises(StartupError, match="'soil.densty' .*did you mean 'soil.density'"):
        check_params_files(args + ["-r", "__ns:=/vessel"], OUR_NAMES)


# -- defect 9: soil publishers of both kinds, no QoS warning -----------------------

def test_soil_publishers_of_both_kinds_work_without_qos_warning(tmp_path, params):
    ns = "/soilqos"
    incompatible = []
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    early = rclpy.create_node("latched_soil", context=context, namespace=ns)
    latched_pub = early.create_publisher(String, "soil", QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    latched_pub.publish(String(data='{"soil.strength_gradient": 1700}'))
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(early)
    proc = NodeProcess(tmp_path / "node_soil.log", "-r", f"__ns:={ns}")
    other = Side("soil_test", namespace=ns)
    try:
        client = other.parameters(f"{ns}/anchor_predictor")

        def gradient():
            executor.spin_once(timeout_sec=0)
            return other.call(client.get_parameters(
                ["soil.strength_gradient"])).values[0].double_value
        # Sent before the node was up, by a latched publisher: delivered.
        assert other.spin_until(lambda: gradient() == 1700.0, 30.0)   # shared cores: slow
        other.spin_for(3.0)   # the latched reader's window is over
        events = PublisherEventCallbacks(incompatible_qos=incompatible.append)
        volatile_pubs = [other.node.create_publisher(String, "soil", qos, event_callbacks=events)
                         for qos in (RELIABLE, qos_profile_sensor_data)]
        for value, pub in zip((1600.0, 1650.0), volatile_pubs):
            assert other.spin_until(lambda: gradient() == value, 30.0, every=lambda: pub.publish(
                String(data=f'{{"soil.strength_gradient": {value}}}'))), value
        other.spin_for(1.5)
        assert incompatible == []
    finally:
        other.close()
        proc.stop()
        executor.shutdown()
        early.destroy_node()
        rclpy.shutdown(context=context)


# -- defect 11: log rate limiting by kind of reason ---------------------------------

def test_reason_key_drops_the_numbers():
    a = "stale: stamp 2.013 s older than the node clock (node.input_timeout = 1 s)"
    b = "stale: stamp 2.118 s older than the node clock (node.input_timeout = 1 s)"
    assert reason_key(a) == reason_key(b)
    assert reason_key("range = -2.0 m: must be >= 0") != reason_key(a)
    assert reason_key("range = nan m: must be finite") != \
        reason_key("range = inf m: must be finite")
    clock = iter([0.0, 0.5, 1.0, 1.5, 2.5, 2.6]).__next__
    log = RejectionLog(2.0, clock=clock)
    assert [log.admit("speed", r) for r in (a, b, a, "range = -1 m: must be >= 0", b, a)] \
        == [True, False, False, True, True, False]


def test_stale_imu_is_logged_once_per_period(tmp_path):
    ns = "/flood"
    proc = NodeProcess(tmp_path / "node_flood.log", "-r", f"__ns:={ns}", input_timeout=1.0)
    other = Side("flood_test", namespace=ns)
    try:
        assert other.wait_status("waiting for drop_height", 15.0) is not None
        start = time.monotonic()
        while time.monotonic() - start < 1.5:   # 2.0x s behind, a new age every sample
            stamp = rclpy.time.Time(nanoseconds=other.node.get_clock().now().nanoseconds
                                    - int(2.0e9 + 1e6 * (time.monotonic() - start)))
            other.publish_speed(-5.0, stamp.to_msg())
            other.spin_for(0.01)
        assert other.wait_status("speed rejected: stale") is not None
    finally:
        other.close()
        code, _ = proc.stop()
    warnings = [line for line in proc.output().splitlines() if "speed rejected" in line]
    assert code == 0 and 1 <= len(warnings) <= 2, warnings


# -- defect 13: start-up signals ----------------------------------------------------

@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("command", [None, [sys.executable, "-m", "anchor_predictor.ros.node"]])
def test_signal_while_loading_ends_the_node_at_once(tmp_path, sig, command):
    proc = NodeProcess(tmp_path / "node_load.log", "-r", "__ns:=/loading", command=command)
    # Once rclpy's import has begun (its C extension mapped; the stop handlers come just
    # before it), not after a fixed sleep: on a loaded machine 0.4 s was still before
    # the handlers, and the signal raised KeyboardInterrupt in Python's own imports.
    wait_loading_rclpy(proc)   # loading rclpy, numpy and scipy takes 0.7 s or more
    code, seconds = proc.stop(sig)
    output = proc.output()
    assert code == 0 and "Traceback" not in output, output
    assert "ready" not in output, "the node was up: the signal came too late to test this"
    # Before: the node finished loading and starting first (0.7-1.7 s measured). At once
    # means before rclpy is initialised (its first log line), not a wall-clock figure
    # (the fix takes < 0.3 s on a quiet machine, more when its cores are shared); the
    # bound only catches a hang.
    assert "rclpy initialised" not in output, output
    assert seconds < 10.0, seconds


# -- the asks: diagnostic name, ~/reset, predicted_path, time keys ------------------

def test_diagnostic_status_named_with_the_full_node_name(side):
    status = side.wait_status("", 30.0)
    assert status is not None
    assert status.name == f"{NS}/anchor_predictor: prediction"
    assert status.hardware_id == f"{NS}/anchor_predictor"


def test_predicted_path_and_time_keys(side, params):
    expected = predict(params, drop_height=21.0, speed=4.0)
    stamps = []
    assert side.wait_depth(expected.final_depth,
                           every=lambda: stamps.append(side.publish_state(21.0, -4.0)))
    assert side.spin_until(lambda: side.paths and side.paths[-1].header.stamp in stamps, 5.0)
    path = side.paths[-1]
    stamp_ns = path.header.stamp.sec * 10**9 + path.header.stamp.nanosec
    ref = expected.profile
    assert path.header.frame_id == FRAME and len(path.poses) == len(ref.time)
    for pose, depth, t in zip(path.poses, ref.depth, ref.time):
        assert pose.header.frame_id == FRAME
        assert pose.pose.position.z == -depth
        assert (pose.pose.position.x, pose.pose.position.y) == (0.0, 0.0)
        assert pose.pose.orientation.w == 1.0
        got_ns = pose.header.stamp.sec * 10**9 + pose.header.stamp.nanosec
        assert got_ns == stamp_ns + round(t * 1e9)
    assert path.poses[0].pose.position.z == 21.0    # z up: 21 m above the mudline
    status = side.wait_status("predicting", check=lambda s: values_of(s)[
        "final_depth (m)"] == f"{expected.final_depth:.4f}")
    values = values_of(status)
    assert values["time_to_impact (s)"] == f"{expected.time_to_impact:.4f}"
    assert values["time_to_rest (s)"] == f"{expected.time_to_rest:.4f}"


def test_reset_service_clears_state_keeps_parameters_and_latched_outputs(side, params):
    expected = predict(params, drop_height=19.0, speed=3.0)
    assert side.wait_depth(expected.final_depth,
                           every=lambda: side.publish_state(19.0, -3.0))
    before = values_of(side.wait_status("predicting"))
    client = side.node.create_client(Trigger, f"{NS}/anchor_predictor/reset")
    assert side.spin_until(client.service_is_ready, 10.0)
    response = side.call(client.call_async(Trigger.Request()))
    assert response.success
    assert "drop_height 19 m" in response.message and "speed samples" in response.message
    status = side.wait_status("waiting for drop_height")
    assert status is not None
    values = values_of(status)
    assert int(values["resets"]) == int(before["resets"]) + 1
    assert values["last_reset"] == "reset by ~/reset"
    # Nothing left to clear the second time.
    assert "nothing" in side.call(client.call_async(Trigger.Request())).message
    # Parameters kept; a late subscriber still gets the latched results.
    got = side.call(side.parameters(f"{NS}/anchor_predictor").get_parameters(
        ["node.frame_id", "soil.strength_gradient"])).values
    assert [got[0].string_value, got[1].double_value] == [FRAME, 1500.0]
    late = Side("integ_late", namespace=NS)
    try:
        paths = []
        late.node.create_subscription(PathMsg, "predicted_path", paths.append, LATCHED)
        assert late.spin_until(lambda: late.depths and late.profiles and paths, 10.0)
        assert late.depths[-1] == expected.final_depth
    finally:
        late.close()
    # A new drop starts over.
    other = predict(params, drop_height=12.0, speed=2.0)
    assert side.wait_depth(other.final_depth, every=lambda: side.publish_state(12.0, -2.0))


def test_replay_output_bag_has_the_predicted_path(tmp_path, params):
    from anchor_predictor import bags
    from anchor_predictor.replay.output_bag import OutputBag
    from anchor_predictor.tracking import Request
    from rclpy.serialization import deserialize_message
    prediction = predict(params, drop_height=10.0, speed=2.0)
    request = Request(1, params, 10.0, 2.0, 5_000_000_000, 5_000_000_000, 5_000_000_000,
                      "test")
    out = tmp_path / "out"
    with OutputBag(out, storage="sqlite3", force=False, custom_data={}) as bag:
        bag.prediction(5_000_000_000, request, prediction, "mudline")
    with bags.BagReader(out) as reader:
        raw = [m for m in reader.messages() if m.topic == "/predicted_path"]
        assert reader.topics["/predicted_path"].msgtype == "nav_msgs/msg/Path"
    assert len(raw) == 1
    path = deserialize_message(bytes(raw[0].data), PathMsg)
    assert [p.pose.position.z for p in path.poses] == [-d for d in prediction.profile.depth]
    assert path.poses[-1].header.stamp.sec * 10**9 + path.poses[-1].header.stamp.nanosec \
        == 5_000_000_000 + round(prediction.profile.time[-1] * 1e9)
