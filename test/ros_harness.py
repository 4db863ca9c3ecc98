# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS harness of the node tests: the node as a process, the test's side over DDS.

conftest.py gives each test process its own locked ROS_DOMAIN_ID, loopback-only
discovery and a temporary ROS_LOG_DIR; the node processes inherit them. The test side
talks to them with rclpy. Waits poll with bounded timeouts; inputs are re-published
with fresh stamps while waiting, because a best-effort sample sent before both sides
have matched is lost.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import (DurabilityPolicy, QoSProfile, ReliabilityPolicy,
                       qos_profile_sensor_data)
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Range
from std_msgs.msg import Float64, String
from trajectory_msgs.msg import JointTrajectory

from anchor_predictor.ros.domain import claim_domain, domain_rotation

from .helpers import PARAMS_FILE, REPO  # noqa: F401 (REPO: for the node tests)
NODE_SCRIPT = Path(sys.executable).parent / "anchor_predictor_node"
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# A late subscriber that would keep up to 10 latched messages: it receives exactly the
# history the publisher kept (which DDS discovery does not show).
LATE_DEPTH_10 = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
# The node's functional tests run with a long input timeout, so that a parameter change
# seconds after the last measurement still re-runs the prediction.
TEST_TIMEOUT_S = 30.0


def claim_other_domain() -> tuple[int, object]:
    """
    Claim another ROS_DOMAIN_ID for this process.

    Locked like conftest.py's: the others in its pool (ros_domain.FIRST..LAST) are tried
    in strides of 37 from this process's own.
    """
    mine = int(os.environ["ROS_DOMAIN_ID"])
    return claim_domain(domain_rotation(mine, step=37)[1:])


class NodeProcess:
    """The console script in a subprocess, its output in a file."""

    def __init__(self, log_path: Path, *ros_args: str, script: Path = NODE_SCRIPT,
                 env: dict | None = None, params_file: Path | None = PARAMS_FILE,
                 input_timeout: float | None = TEST_TIMEOUT_S,
                 command: list[str] | None = None):
        assert script.exists(), f"{script} missing: run .venv/bin/pip install --no-deps -e ."
        args = (command or [str(script)]) + ["--ros-args"]
        if params_file is not None:
            args += ["--params-file", str(params_file)]
        if input_timeout is not None:
            args += ["-p", f"node.input_timeout:={input_timeout}"]
        args += list(ros_args)
        self.log_path = log_path
        self._log = open(log_path, "w")
        self.process = subprocess.Popen(args, stdout=self._log, stderr=subprocess.STDOUT,
                                        env=env)

    def output(self) -> str:
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text()

    def stop(self, sig=signal.SIGINT, timeout: float = 5.0) -> tuple[int, float]:
        """Send ``sig``; (exit status, seconds until exit)."""
        started = time.monotonic()
        if self.process.poll() is None:
            self.process.send_signal(sig)
        try:
            code = self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            code = self.process.wait()
        self._log.close()
        return code, time.monotonic() - started


class Side:
    """
    The test's end: publishers to and subscribers from one node, in one domain.

    ``results=False``: no subscriptions to the latched results (final_depth,
    impact_speed, profile), for a test that floods the node and reads only /diagnostics:
    deserialising a 201-point profile per prediction cost such a test most of its CPU.
    """

    def __init__(self, name: str, domain_id: int | None = None, namespace: str = "/",
                 results_qos: QoSProfile = LATCHED, results: bool = True):
        self.results_qos = results_qos
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(name, context=self.context, namespace=namespace)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.height_pub = self.node.create_publisher(Range, "drop_height", RELIABLE)
        self.height_be_pub = self.node.create_publisher(Range, "drop_height",
                                                        qos_profile_sensor_data)
        self.speed_pub = self.node.create_publisher(TwistStamped, "speed",
                                                    qos_profile_sensor_data)
        self.soil_pub = self.node.create_publisher(String, "soil", RELIABLE)
        self.clock_pub = self.node.create_publisher(Clock, "/clock", RELIABLE)
        self.depths: list[float] = []
        self.impacts: list[float] = []
        self.profiles: list[JointTrajectory] = []
        self.diagnostics: list = []
        if results:
            self.subscribe()
        self.node.create_subscription(DiagnosticArray, "/diagnostics",
                                      self._on_diagnostics, RELIABLE)

    def subscribe(self):
        """(Again) subscribe to the latched results."""
        qos = self.results_qos
        self.node.create_subscription(Float64, "final_depth",
                                      lambda m: self.depths.append(m.data), qos)
        self.node.create_subscription(Float64, "impact_speed",
                                      lambda m: self.impacts.append(m.data), qos)
        self.node.create_subscription(JointTrajectory, "profile", self.profiles.append, qos)

    def _on_diagnostics(self, msg: DiagnosticArray):
        for status in msg.status:
            if status.name.endswith(": prediction"):
                self.diagnostics.append((msg.header.stamp, status))

    def now_msg(self):
        return self.node.get_clock().now().to_msg()

    def publish_height(self, height, stamp=None, best_effort=False):
        msg = Range()
        msg.header.stamp = stamp or self.now_msg()
        msg.range = height
        (self.height_be_pub if best_effort else self.height_pub).publish(msg)
        return msg.header.stamp

    def publish_speed(self, vz, stamp=None):
        msg = TwistStamped()
        msg.header.stamp = stamp or self.now_msg()
        msg.twist.linear.z = vz
        self.speed_pub.publish(msg)

    def publish_state(self, height, vz, stamp=None):
        stamp = stamp or self.now_msg()
        self.publish_speed(vz, stamp)
        self.publish_height(height, stamp)
        return stamp

    def spin_until(self, predicate, timeout: float = 10.0, every=None, period=0.25):
        """
        Spin until predicate() is true; return its last value.

        Meanwhile every() is called each ``period`` s.
        """
        deadline = time.monotonic() + timeout
        next_call = 0.0
        while True:
            result = predicate()
            if result or time.monotonic() > deadline:
                return result
            if every is not None and time.monotonic() >= next_call:
                every()
                next_call = time.monotonic() + period
            self.executor.spin_once(timeout_sec=0.02)

    def spin_for(self, seconds: float):
        self.spin_until(lambda: False, timeout=seconds)

    def wait_depth(self, expected: float, every=None, timeout: float = 15.0) -> bool:
        return bool(self.spin_until(
            lambda: self.depths and self.depths[-1] == expected, timeout, every))

    def wait_status(self, words: str, timeout: float = 30.0, every=None, check=None):
        """
        Wait for the newest status of this side's node whose message contains ``words``.

        It must also satisfy check(status); None if none came.
        """
        hardware_id = self.node.get_namespace().rstrip("/") + "/anchor_predictor"

        def found():
            for stamp, status in reversed(self.diagnostics):
                if status.hardware_id == hardware_id and words in status.message \
                        and (check is None or check(status)):
                    return status
            return None
        return self.spin_until(found, timeout, every)

    def parameters(self, node_name="/anchor_predictor") -> AsyncParameterClient:
        client = AsyncParameterClient(self.node, node_name)
        assert self.spin_until(client.services_are_ready, 10.0)
        self.until_answered(lambda: client.get_parameters(["use_sim_time"]))
        return client

    def until_answered(self, ask, timeout: float = 20.0) -> None:
        """
        Ask a read-only service (``ask()`` returns the call's future) until it answers.

        A service is ready once the server's request reader is matched, but Fast DDS
        drops a reply when the server has not yet matched this side's reply reader (it
        waits 100 ms, then logs "client will not receive response"): under load the
        first call that changes something could run and its reply be lost. A side's
        clients of one server are announced together; an answered read shows replies
        reach this side.
        """
        deadline = time.monotonic() + timeout
        while not self.spin_until(ask().done, 1.0):
            assert time.monotonic() < deadline, "no reply from the service"

    def call(self, future, timeout=10.0):
        assert self.spin_until(future.done, timeout), "service call timed out"
        return future.result()

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def maps_rclpy(pid: int) -> bool:
    """Return whether process ``pid`` has mapped rclpy's C extension (rclpy's import begun)."""
    try:
        with open(f"/proc/{pid}/maps") as maps:
            return any("_rclpy_pybind11" in line for line in maps)
    except OSError:
        return False


def wait_loading_rclpy(proc: NodeProcess, timeout: float = 60.0) -> None:
    """Wait until the node process has begun loading rclpy (or has ended)."""
    deadline = time.monotonic() + timeout
    while not maps_rclpy(proc.process.pid) and proc.process.poll() is None \
            and time.monotonic() < deadline:
        time.sleep(0.001)


def run_node(tmp_path_factory, folder: str, *ros_args: str, **kwargs):
    """Yield the node as a process, its log in a fresh ``folder``; stop it (fixture body)."""
    proc = NodeProcess(tmp_path_factory.mktemp(folder) / "node.log", *ros_args, **kwargs)
    yield proc
    proc.stop()


def open_side(side: Side):
    """Yield ``side``, then close it (fixture body)."""
    yield side
    side.close()


def values_of(status) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}
