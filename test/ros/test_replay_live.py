# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
anchor-replay --play into a running anchor_predictor_node with use_sim_time:=true.

Real processes over DDS on loopback: conftest.py gives this test process its own
locked ROS_DOMAIN_ID, loopback-only discovery and a temporary ROS_LOG_DIR, and the node
and player processes inherit them. The live node coalesces superseded states, so what
it publishes is a subset of the offline replay's predictions: every live profile must
be one the offline replay made for the same measurement stamp, and the last must be the
offline replay's last.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import threading
import time
from collections import defaultdict
from pathlib import Path

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64
from trajectory_msgs.msg import JointTrajectory

from anchor_predictor import bags

from anchor_predictor import replay

from ..helpers import REPO
from ..ros_harness import NodeProcess

SAMPLE = REPO / "data" / "sample_installation" / "mcap"
BIN = Path(sys.executable).parent
RELIABLE = QoSProfile(depth=500, reliability=ReliabilityPolicy.RELIABLE)


def stamp(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


class Listener:
    """Collects the node's /profile, /final_depth and /diagnostics in a spinning thread."""

    def __init__(self):
        self.context = Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("replay_test_listener", context=self.context)
        self.lock = threading.Lock()
        self.profiles: list[tuple[int, float]] = []
        self.finals: list[float] = []
        self.status: dict[str, str] = {}
        self.node.create_subscription(JointTrajectory, "/profile", self._profile, RELIABLE)
        self.node.create_subscription(Float64, "/final_depth", self._final, RELIABLE)
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._diag, RELIABLE)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _profile(self, msg):
        with self.lock:
            self.profiles.append((stamp(msg.header), msg.points[-1].positions[0]))

    def _final(self, msg):
        with self.lock:
            self.finals.append(msg.data)

    def _diag(self, msg):
        with self.lock:
            self.status = {kv.key: kv.value for kv in msg.status[0].values}

    def clear(self):
        with self.lock:
            self.profiles.clear()
            self.finals.clear()

    def snapshot(self):
        with self.lock:
            return list(self.profiles), list(self.finals), dict(self.status)

    def wait_for(self, predicate, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate(*self.snapshot()):
                return True
            time.sleep(0.05)
        return False

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def finals_by_stamp(run) -> dict[int, set[float]]:
    finals = defaultdict(set)
    for record in run.predictions:
        finals[record.request.stamp_ns].add(record.prediction.final_depth)
    return finals


@pytest.fixture(scope="module")
def offline():
    """Return the offline replay of the sample: the run and its final depths by stamp."""
    run = replay.replay(SAMPLE, *replay.load_config(None)[:2])
    return run, finals_by_stamp(run)


@pytest.fixture(scope="module")
def offline_site_soil(offline):
    """
    Return the final depths by stamp of an offline replay on the sample's own soil.

    A reset forgets the measurements, not the parameters a soil message has set, so a
    node replaying the bag again starts from the soil the first pass left.
    """
    params, settings, _ = replay.load_config(None)
    run = replay.replay(SAMPLE, offline[0].tracker.params, settings)
    assert run.tracker.params != params
    return finals_by_stamp(run)


@pytest.fixture(scope="module")
def listener():
    listener = Listener()
    yield listener
    listener.close()


@pytest.fixture(scope="module")
def node(listener, tmp_path_factory):
    # The bundled config as the node finds it (no --params-file), its own input timeout.
    proc = NodeProcess(tmp_path_factory.mktemp("replay_live") / "node.log",
                       "-p", "use_sim_time:=true", params_file=None, input_timeout=None)
    try:
        deadline = time.monotonic() + 30
        while (listener.node.count_publishers("/profile") == 0
               and time.monotonic() < deadline and proc.process.poll() is None):
            time.sleep(0.05)
        assert listener.node.count_publishers("/profile") > 0, "node did not come up"
        yield proc.process
    finally:
        code, _ = proc.stop(timeout=10)   # SIGINT, then killed after 10 s
        output = proc.output()
        assert code == 0, output
        assert "Traceback" not in output


# Live, DDS keeps each topic in order but not the two topics relative to each other: a
# height may arrive before the speed sample recorded 3 ms ahead of it, and the node then
# also predicts once from the neighbouring speed sample, for the same stamp. That state
# is one the offline replay never sees; its final depth differs by ~1e-5 m. Exactly
# equal, or within 1 mm of one the offline replay made for that stamp, counts.
PAIRING_TOLERANCE_M = 1e-3


def made_offline(depth: float, offline_depths: set) -> bool:
    return depth in offline_depths or any(abs(depth - d) <= PAIRING_TOLERANCE_M
                                          for d in offline_depths)


def play(*args: str) -> subprocess.CompletedProcess:
    result = subprocess.run([str(BIN / "anchor-replay"), str(SAMPLE), "--play", *args],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return result


def test_play_into_the_node_gives_the_offline_final_depths(node, listener, offline):
    run, finals = offline
    last = run.final
    listener.clear()
    result = play("--rate", "2")
    assert "played 320 messages" in result.stdout
    assert listener.wait_for(lambda p, f, s: p and p[-1][0] == last.request.stamp_ns, 10)
    profiles, published, status = listener.snapshot()
    with bags.BagReader(SAMPLE) as reader:
        first, end = reader.start_time - 10**9, reader.end_time
    for made, depth in profiles:
        assert first <= made <= end                   # stamped in bag time
        assert made_offline(depth, finals[made])      # one the offline replay made
    assert profiles[-1][1] == last.prediction.final_depth
    assert published[-1] == last.prediction.final_depth
    # Coalescing may drop superseded states, but most get through at twice real time.
    assert len(profiles) > len(run.predictions) // 2


def test_replaying_again_and_looping_reset_the_nodes_inputs(node, listener, offline,
                                                            offline_site_soil):
    run, finals = offline
    first, last = run.predictions[0], run.final
    listener.wait_for(lambda p, f, s: "resets" in s, 5)
    before = int(listener.snapshot()[2].get("resets", "0"))
    listener.clear()
    play("--rate", "4", "--loop", "2")
    # The second pass rewinds (and the first too, if the node has played the bag before).
    assert listener.wait_for(lambda p, f, s: p and p[-1][0] == last.request.stamp_ns
                             and int(s.get("resets", "0")) >= before + 1, 10)
    profiles, _, status = listener.snapshot()
    # Each pass starts from the bag's beginning: the clock and the stamps jump back,
    # the node forgets its inputs and predicts the hanging anchor again, as offline.
    stamps = [s for s, _ in profiles]
    jumps = [i for i in range(1, len(stamps)) if stamps[i] < stamps[i - 1]]
    assert len(jumps) == 1
    # The pass after the rewind predicts the hanging anchor again. (The first pass's
    # first height can meet a node whose clock still stands at the previous run's end.)
    assert first.request.stamp_ns in stamps[jumps[0]:]
    assert all(made_offline(depth, finals[made] | offline_site_soil[made])
               for made, depth in profiles)
    # After the soil message every pass predicts exactly as the offline replay.
    soil_time = run.soil_updates[0] - run.start_ns
    for made, depth in profiles:
        if made - run.start_ns > soil_time + 10**8:
            assert made_offline(depth, finals[made])
    assert profiles[-1][1] == last.prediction.final_depth
    assert "jumped back" in status["last_reset"]


# The player sees a stop within its 1 / clock_rate sleep and then waits 0.5 s for reliable
# samples in flight: about 0.6 s. The bound is STOP_BOUND_S = 10 s, over 10x that on the
# 2-core VM (up to 1.7x slower), so that it cannot flap; a player that ignores the signal
# is killed at the bound and fails. The tight figure: scripts/benchmark_node_stop.py.
STOP_BOUND_S = 10.0


def test_play_stops_cleanly_on_sigint(node, listener):
    """
    Check that the player stops cleanly on SIGINT.

    SIGINT while the player is observed playing (the node predicts from its
    messages), not after a sleep that assumes it.
    """
    listener.clear()
    process = subprocess.Popen([str(BIN / "anchor-replay"), str(SAMPLE), "--play",
                                "--loop", "--wait", "0"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        assert listener.wait_for(lambda p, f, s: len(p) >= 3, 60.0), "nothing played"
        assert process.poll() is None
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=STOP_BOUND_S)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert process.returncode == 0, err
    assert "Traceback" not in err
    assert int(re.search(r"played (\d+) messages", out)[1]) > 0, out
