# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The anchor_predictor node as a real process over DDS on loopback.

The harness (the node process, the test's side, the domain rules) is ros_harness.py.
"""

from __future__ import annotations

import math
import os
import re
import signal
import sys
import time
from pathlib import Path

import pytest
import rclpy
from builtin_interfaces.msg import Time
from rcl_interfaces.msg import ParameterType
from rclpy.context import Context
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Range
from std_srvs.srv import Trigger
from std_msgs.msg import String

from anchor_predictor.model import predict

from ..ros_harness import (LATE_DEPTH_10, TEST_TIMEOUT_S, NodeProcess, Side,
                           claim_other_domain, open_side, run_node, values_of,
                           wait_loading_rclpy)


@pytest.fixture(scope="module")
def node_proc(tmp_path_factory):
    yield from run_node(tmp_path_factory, "node")


@pytest.fixture(scope="module")
def side(node_proc):
    yield from open_side(Side("anchor_predictor_test"))


def test_prediction_equals_library_for_the_measured_state(side, params):
    expected = predict(params, drop_height=20.0, speed=5.0)
    stamps = []
    assert side.wait_depth(expected.final_depth,
                           every=lambda: stamps.append(side.publish_state(20.0, -5.0)))
    assert side.spin_until(lambda: side.impacts and side.impacts[-1]
                           == expected.impact_speed, 5.0)
    # final_depth and profile are separate topics: the (larger) profile of the same
    # prediction may arrive after the depth, so wait for the one of this state.
    assert side.spin_until(lambda: side.profiles and side.profiles[-1].header.stamp
                           in stamps and side.profiles[-1].points[0].velocities[0]
                           == expected.speed[0], 5.0)
    profile = side.profiles[-1]
    assert profile.joint_names == ["anchor_tip"]
    assert profile.header.frame_id == "mudline"
    ref = expected.profile
    assert len(profile.points) == len(ref.time)
    for i, point in enumerate(profile.points):
        assert point.positions[0] == ref.depth[i]
        assert point.velocities[0] == ref.speed[i]
        assert point.accelerations[0] == ref.acceleration[i]
        t = point.time_from_start.sec + point.time_from_start.nanosec * 1e-9
        assert t == pytest.approx(ref.time[i], abs=1e-9)
    assert profile.points[0].positions[0] == -20.0
    status = side.wait_status("predicting", check=lambda s: values_of(s)[
        "final_depth (m)"] == f"{expected.final_depth:.4f}")
    assert status is not None and status.level == b"\x00"
    values = values_of(status)
    for key in ("final_depth (m)", "impact_speed (m/s)", "time_to_rest (s)",
                "compute_time (ms)", "input_age (s)", "predictions_made",
                "requests_coalesced", "inputs_rejected", "last_error"):
        assert key in values
    assert float(values["final_depth (m)"]) == pytest.approx(expected.final_depth,
                                                             abs=1e-4)


def test_late_subscriber_gets_latched_results(side, params):
    """
    Check that a late subscriber gets the latched results: the last one of each only.

    Two states predicted, then a late subscriber that would keep 10 latched messages
    (depth 10, transient local): it receives exactly one message per result topic, the
    last, as the interface says (docs/ros_interface.md: reliable, transient local, depth
    1). DDS discovery does not carry the history depth: this is where it is checked.
    """
    first = predict(params, drop_height=15.5, speed=2.5)
    expected = predict(params, drop_height=15.0, speed=2.0)
    assert side.wait_depth(first.final_depth,
                           every=lambda: side.publish_state(15.5, -2.5))
    # The same stamp each time: one state, so no later copy's result follows the late
    # subscriber's joining.
    stamp = side.now_msg()
    assert side.wait_depth(expected.final_depth,
                           every=lambda: side.publish_state(15.0, -2.0, stamp))
    assert side.spin_until(lambda: side.impacts and side.impacts[-1]
                           == expected.impact_speed and side.profiles[-1].points[-1]
                           .positions[0] == expected.final_depth, 5.0)
    late = Side("anchor_predictor_late", results_qos=LATE_DEPTH_10)
    try:
        assert late.spin_until(lambda: late.depths and late.impacts and late.profiles, 10.0)
        late.spin_for(1.0)      # anything more than the latched message would come now
        assert late.depths == [expected.final_depth]
        assert late.impacts == [expected.impact_speed]
        assert len(late.profiles) == 1
        assert late.profiles[0].points[-1].positions[0] == expected.final_depth
    finally:
        late.close()


def test_best_effort_and_reliable_publishers_both_accepted(side, params):
    def send(height, best_effort):
        stamp = side.now_msg()
        side.publish_speed(0.0, stamp)
        side.publish_height(height, stamp, best_effort=best_effort)

    for height, best_effort in ((11.0, True), (12.0, False)):
        expected = predict(params, drop_height=height, speed=0.0)
        assert side.wait_depth(expected.final_depth, every=lambda: send(
            height, best_effort)), (height, best_effort)


def test_dead_reckoning_in_the_soil_once_the_altimeter_is_silent(side, params):
    """
    Check dead reckoning in the soil once the altimeter is silent.

    Heights, then only speeds, as in a penetration: the node predicts from the tip
    depth dead-reckoned from the last height (the test's own trapezoid), publishes no
    impact speed for those states and keeps the latched one.
    """
    ns = 1_000_000_000
    # A new drop: the earlier tests' state on this node would make a jump from a hanging
    # anchor to 20 m/s implausible (node.max_acceleration), as it should.
    client = side.node.create_client(Trigger, "/anchor_predictor/reset")
    assert side.spin_until(client.service_is_ready, 10.0)
    assert side.call(client.call_async(Trigger.Request())).success
    t0 = side.node.get_clock().now().nanoseconds
    t0_msg = Time(sec=t0 // ns, nanosec=t0 % ns)
    height, u0 = 0.25, 20.0   # exact in Range.range's float32
    above = predict(params, drop_height=height, speed=u0)
    # The last altimeter state: speed and height with the same stamp (the same
    # message again is the same state, so re-publishing while waiting is harmless).
    assert side.wait_depth(above.final_depth,
                           every=lambda: side.publish_state(height, -u0, t0_msg))
    assert side.spin_until(lambda: side.impacts and side.impacts[-1]
                           == above.impact_speed, 5.0)
    impacts_before = len(side.impacts)
    depth, t_prev, u_prev = -height, t0, u0
    for k in range(1, 7):
        t, u = t0 + k * 50_000_000, u0 + 0.5 * k
        depth += 0.5 * (u_prev + u) * ((t - t_prev) / 1e9)
        t_prev, u_prev = t, u
        assert depth > 0.0
        expected = predict(params, tip_depth=depth, speed=u)
        stamp = Time(sec=t // ns, nanosec=t % ns)
        assert side.wait_depth(expected.final_depth,
                               every=lambda: side.publish_speed(-u, stamp)), k
        assert side.spin_until(lambda: side.profiles and side.profiles[-1].header.stamp
                               == stamp, 5.0), k
        profile = side.profiles[-1]
        assert len(profile.points) == len(expected.profile.time) == 201
        first = profile.points[0]
        assert (first.positions[0], first.velocities[0]) == (depth, u)
        assert (first.time_from_start.sec, first.time_from_start.nanosec) == (0, 0)
        assert [p.positions[0] for p in profile.points] == expected.profile.depth.tolist()
    side.spin_for(0.3)
    assert len(side.impacts) == impacts_before   # none from a state in the soil
    status = side.wait_status("predicting in the soil (dead reckoning from the last "
                              "altimeter reading)", check=lambda s: values_of(s)[
                                  "state tip_depth (m)"] == f"{depth:.4f}")
    assert status is not None and status.level == b"\x00"
    values = values_of(status)
    assert values["state source"] == "dead reckoning"
    assert values["state drop_height (m)"] == ""
    assert values["impact_speed (m/s)"] == f"{above.impact_speed:.4f}"
    late = Side("anchor_predictor_late_soil")
    try:
        assert late.spin_until(lambda: late.depths and late.impacts and late.profiles, 10.0)
        assert late.depths == [expected.final_depth]
        assert late.impacts == [above.impact_speed]     # latched from above the mudline
    finally:
        late.close()


def test_parameter_change_reruns_prediction_and_bad_values_refused(side, node_proc, params):
    side.publish_state(22.0, -3.0)
    assert side.wait_depth(predict(params, drop_height=22.0, speed=3.0).final_depth,
                           every=lambda: side.publish_state(22.0, -3.0))
    client = side.parameters()
    changed = params.updated({"anchor.mass": 120000.0})
    # An integer is accepted for a float parameter, as `ros2 param set` sends one.
    result = side.call(client.set_parameters([Parameter("anchor.mass", value=120000)]))
    assert result.results[0].successful, result.results[0].reason
    assert side.wait_depth(predict(changed, drop_height=22.0, speed=3.0).final_depth)
    got = side.call(client.get_parameters(["anchor.mass"])).values[0]
    assert (got.type, got.double_value) == (ParameterType.PARAMETER_DOUBLE, 120000.0)

    for name, value, words in [("anchor.mass", "heavy", "not str"),
                               ("anchor.length", 0.5, "must exceed anchor.radius"),
                               ("soil.adhesion_factor", 1.5, "soil.adhesion_factor"),
                               ("anchor.mass", 0.0, "anchor.mass = 0.0"),
                               ("node.max_skew", -1.0, "node.max_skew")]:
        result = side.call(client.set_parameters([Parameter(name, value=value)]))
        assert not result.results[0].successful, name
        assert result.results[0].reason
        # This rejection's own status (an earlier one of the same name is in the history;
        # diagnostics may hold a burst's later message changes to the next period).
        status = side.wait_status(f"parameter rejected: {name} = {value!r}")
        assert status is not None and status.level == b"\x01", (name, value)
        assert words in status.message
    # Nothing changed: the set still gives the prediction of the accepted change.
    assert side.wait_depth(predict(changed, drop_height=21.0, speed=3.0).final_depth,
                           every=lambda: side.publish_state(21.0, -3.0))
    result = side.call(client.set_parameters([Parameter("anchor.mass", value=100000.0)]))
    assert result.results[0].successful
    assert "parameter rejected: anchor.length" in node_proc.output()  # the log line


def test_an_exclusive_bound_is_refused_with_the_schemas_rule(side):
    """
    Check the SetParameters reply for a value below an exclusive bound (anchor.mass > 0).

    The node's reason, the schema's rule; not rclpy's range "Min: 0.0", which says 0 is
    allowed. The descriptor holds the rule as text and no range that contradicts it.
    """
    client = side.parameters()
    for value in (-5.0, 0.0):
        result = side.call(client.set_parameters([Parameter("anchor.mass", value=value)]))
        reply = result.results[0]
        assert not reply.successful
        assert f"anchor.mass = {value!r}" in reply.reason and "> 0" in reply.reason, reply
        assert "Min:" not in reply.reason, reply
    (described,) = side.call(client.describe_parameters(["anchor.mass"])).descriptors
    assert "must be a finite number > 0 and <= 1e+07" in described.additional_constraints
    assert not described.floating_point_range
    (inclusive,) = side.call(client.describe_parameters(["anchor.radius"])).descriptors
    assert [(r.from_value, r.to_value) for r in inclusive.floating_point_range] == \
        [(1e-3, 10.0)]


def test_soil_message_changes_prediction_and_shows_in_parameters(side, params):
    assert side.wait_depth(predict(params, drop_height=18.0, speed=4.0).final_depth,
                           every=lambda: side.publish_state(18.0, -4.0))
    side.soil_pub.publish(String(data='{"soil.strength_gradient": 1800, '
                                      '"soil.adhesion_factor": 0.35}'))
    soil = params.updated({"soil.strength_gradient": 1800.0, "soil.adhesion_factor": 0.35})
    assert side.wait_depth(predict(soil, drop_height=18.0, speed=4.0).final_depth)
    client = side.parameters()
    got = side.call(client.get_parameters(["soil.strength_gradient",
                                           "soil.adhesion_factor"])).values
    assert [v.double_value for v in got] == [1800.0, 0.35]
    # Back to the file's soil, in YAML this time.
    side.soil_pub.publish(String(data="soil:\n  strength_gradient: 1500.0\n"
                                      "  adhesion_factor: 0.4\n"))
    assert side.wait_depth(predict(params, drop_height=18.0, speed=4.0).final_depth)


@pytest.mark.parametrize("text,words", [
    ("soil: {density: [", "not valid JSON or YAML"),
    ("[1, 2, 3]", "expected a mapping"),
    ('{"soil.adhesion_factor": 1.5}', "soil.adhesion_factor = 1.5"),
    ('{"soil.density": "heavy"}', "not str"),
    ('{"anchor.mass": 5.0}', "only soil.* parameters"),
    ('{"soil.porosity": 0.5}', "unknown soil parameter"),
    ("[" * 5000, "nested too deeply"),      # a RecursionError in the parser once killed it
])
def test_bad_soil_message_rejected_and_changes_nothing(side, params, text, words):
    side.soil_pub.publish(String(data=text))
    status = side.wait_status("soil rejected: ")
    assert status is not None
    status = side.wait_status(words)
    assert status is not None and status.level == b"\x01", text
    client = side.parameters()
    got = side.call(client.get_parameters(["soil.adhesion_factor", "soil.density"])).values
    assert [v.double_value for v in got] == [0.4, 2000.0]
    assert side.wait_depth(predict(params, drop_height=17.0, speed=1.0).final_depth,
                           every=lambda: side.publish_state(17.0, -1.0))


@pytest.mark.parametrize("kind,value,words", [
    ("height", math.nan, "range = nan m: must be finite"),
    ("height", -2.0, "range = -2.0 m: must be >= 0"),
    ("speed", math.nan, "twist.linear.z = nan m/s: must be finite"),
    ("speed", -math.inf, "twist.linear.z = -inf m/s: must be finite"),
    ("speed", 3.0, "upward faster than node.upward_speed_tolerance"),
    ("stale", 0.0, "stale: stamp"),
])
def test_bad_measurement_rejected_and_node_keeps_answering(side, node_proc, params, kind,
                                                           value, words):
    good = predict(params, drop_height=19.0, speed=2.5)
    assert side.wait_depth(good.final_depth, every=lambda: side.publish_state(19.0, -2.5))
    count = len(side.depths)
    resets = values_of(side.diagnostics[-1][1])["resets"]

    def send_bad():
        if kind == "height":
            side.publish_height(value)
        elif kind == "speed":
            side.publish_speed(value)
        else:
            now = side.node.get_clock().now().nanoseconds - int(2 * TEST_TIMEOUT_S * 1e9)
            side.publish_height(25.0, stamp=rclpy.time.Time(nanoseconds=now).to_msg())

    status = side.wait_status(words, every=send_bad)
    assert status is not None and status.level == b"\x01", words
    # A good state still in flight when the wait above ended may come in late; any
    # other depth is a prediction from the rejected input (height 25 m, speed 3 m/s up).
    late = side.depths[count:]
    assert all(d == good.final_depth for d in late), ("a rejected input produced a "
                                                      "prediction", late)
    assert words.split(":")[0] in node_proc.output()  # the log line
    # A refused sample changes nothing: a stale one once reset all inputs first.
    assert values_of(status)["resets"] == resets
    other = predict(params, drop_height=16.5, speed=2.5)
    assert side.wait_depth(other.final_depth, every=lambda: side.publish_state(16.5, -2.5))


@pytest.fixture
def in_process_node():
    """
    Yield a PredictorNode in this process, in a domain of its own.

    Its outputs must not reach the node process's tests.
    """
    from anchor_predictor.ros.node import PredictorNode
    domain, lock = claim_other_domain()
    context = Context()
    rclpy.init(context=context, domain_id=domain,
               signal_handler_options=SignalHandlerOptions.NO)
    node = PredictorNode(context=context)
    try:
        yield node
    finally:
        node.close()
        rclpy.try_shutdown(context=context)
        lock.close()


def test_unexpected_exception_in_a_callback_is_counted_not_raised(in_process_node):
    """
    Check that an unexpected exception in a callback is counted, not raised.

    In process: a callback whose tracker raises something unforeseen logs it, counts
    a rejected input of that kind, and returns (the executor would otherwise die).
    """
    node = in_process_node

    def broken(*args, **kwargs):
        raise RuntimeError("boom")
    node.tracker.height = broken
    node.tracker.check_soil = broken
    node.tracker.check_parameters = broken
    msg = Range()
    msg.header.stamp = node.get_clock().now().to_msg()
    msg.range = 10.0
    node._on_height(msg)
    node._on_soil(String(data="soil.density: 1900"))
    result = node.set_parameters([Parameter("soil.density", Parameter.Type.DOUBLE,
                                            1900.0)])[0]
    assert not result.successful and "internal error" in result.reason
    assert node.tracker.rejected_by_kind["drop_height"] == 1
    assert node.tracker.rejected_by_kind["soil"] == 1
    assert node.tracker.rejected_by_kind["parameter"] >= 1
    assert "unexpected RuntimeError" in node.tracker.last_error
    # The node still serves: the tracker mended, a height gives a prediction.
    del node.tracker.height
    msg.header.stamp = node.get_clock().now().to_msg()
    node._on_height(msg)
    deadline = time.monotonic() + 10.0
    while node.tracker.predictions_made < 1 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert node.tracker.predictions_made == 1


def test_heave_of_hanging_anchor_is_no_error(side, params):
    expected = predict(params, drop_height=23.0, speed=0.0)
    assert side.wait_depth(expected.final_depth,
                           every=lambda: side.publish_state(23.0, +0.4))
    assert side.wait_status("predicting") is not None


# A stop is seen within runtime.spin_until's 0.05 s period and the worker is joined
# within 1 s (PredictorNode.close); on the 2-core VM, shared and up to 1.7x slower, a
# stop takes about 0.1-0.3 s. The bound here is STOP_BOUND_S = 10 s (30x the slow figure,
# so that it cannot flap): it catches a node that hangs on a signal (it is then killed
# and its status is -9), not one that is slow. The tight figure (< 1 s) is measured and
# printed by scripts/benchmark_node_stop.py.
STOP_BOUND_S = 10.0
# A signal while the node still loads is acted on once rclpy is initialised and the
# node made (main carries on to spin_until, which returns at once): about 1.5-2.5 s on
# the loaded VM (scripts/benchmark_node_stop.py), hence a bound of 30 s there.
STARTUP_STOP_BOUND_S = 30.0


def test_sigint_and_sigterm_exit_clean(tmp_path, side):
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = NodeProcess(tmp_path / f"node_{sig.name}.log", "-r", "__ns:=/stopping")
        other = Side("stopper", namespace="/stopping")
        try:
            assert other.spin_until(lambda: any(
                status.hardware_id == "/stopping/anchor_predictor"
                for _, status in other.diagnostics), 15.0,
                every=lambda: other.publish_state(20.0, -5.0))
            # Stop it while it works: a burst of inputs just before the signal.
            for i in range(20):
                other.publish_state(20.0 + 0.1 * i, -5.0)
            code, seconds = proc.stop(sig, timeout=STOP_BOUND_S)
        finally:
            other.close()
        output = proc.output()
        assert code == 0, (sig.name, code, seconds, output)
        assert "Traceback" not in output, output


# The node's first log line once rclpy is initialised (node.main); before it, the node
# is still loading: rclpy, numpy and scipy.
RCLPY_UP = re.compile(r"\[INFO\] \[(\d+)\.(\d+)\] \[anchor_predictor\]: rclpy initialised")


def _signal_while_loading(tmp_path: Path, command, sig, attempt: int):
    """
    Send ``sig`` to the node while it loads rclpy.

    Start the node, wait until it has begun loading rclpy (its C extension mapped,
    seen in /proc), send ``sig``; (exit status, output, wall time of the signal, ns).
    """
    proc = NodeProcess(tmp_path / f"node_early_{sig.name}_{attempt}.log",
                       "-r", "__ns:=/early", command=command)
    wait_loading_rclpy(proc)
    sent_ns = time.time_ns()
    code, _ = proc.stop(sig, timeout=STARTUP_STOP_BOUND_S)
    return code, proc.output(), sent_ns


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("command", [
    None,                                                 # the console script
    [sys.executable, "-m", "anchor_predictor.ros.node"],  # as the demo runs it
], ids=["script", "module"])
def test_signal_during_startup_exits_clean(tmp_path, command, sig):
    """
    Check that a signal while rclpy, numpy and scipy load ends the node cleanly (status 0).

    Cleanly also means no traceback.

    That it landed then is checked, not assumed: the signal was sent once rclpy's import had begun
    and before the node logged "rclpy initialised" (the log line's wall-clock stamp is later than
    the signal's). On a loaded machine the test side may be descheduled past that window: up to
    three attempts, each one of which must exit clean, and at least one must have landed in the
    window.
    """
    landed = []
    for attempt in range(3):
        code, output, sent_ns = _signal_while_loading(tmp_path, command, sig, attempt)
        assert code == 0, (sig.name, code, output)
        assert "Traceback" not in output, output
        up = RCLPY_UP.search(output)
        # Absent: stopped before rclpy.init; present: stamped after the signal.
        landed.append(up is None or int(up[1]) * 1_000_000_000 + int(up[2]) > sent_ns)
        if landed[-1]:
            break
    assert any(landed), f"the signal never arrived before rclpy was initialised: {output}"


def test_sim_time_stamps_and_backward_jump_resets(tmp_path, params):
    proc = NodeProcess(tmp_path / "node_sim.log", "-r", "__ns:=/simtime",
                       "-p", "use_sim_time:=true", input_timeout=None)
    other = Side("simtime_test", namespace="/simtime")
    try:
        bag = rclpy.time.Time(seconds=1000.0).to_msg()

        def feed(clock_msg, height, vz=None):
            other.clock_pub.publish(Clock(clock=clock_msg))
            if vz is not None:
                other.publish_speed(vz, clock_msg)
            other.publish_height(height, clock_msg)

        first = predict(params, drop_height=20.0, speed=5.0)
        # Bag time is decades old for the wall clock: accepted only on the bag's clock.
        assert other.wait_depth(first.final_depth, every=lambda: feed(bag, 20.0, -5.0))
        assert other.spin_until(lambda: other.profiles
                                and other.profiles[-1].header.stamp == bag, 5.0)
        # The bag loops: time goes back to 10 s. The speed of the old run is forgotten;
        # the looped run's first height waits for its own speed sample, as a speed
        # publisher exists (issue 19 item 2; the sim clock stands still here).
        looped = rclpy.time.Time(seconds=10.0).to_msg()
        second = predict(params, drop_height=25.0, speed=0.0)
        assert other.wait_depth(second.final_depth, every=lambda: feed(looped, 25.0, 0.0))
        assert other.spin_until(lambda: other.profiles[-1].header.stamp == looped, 5.0)
        # The newest status that counts the reset (one published just before the
        # looped inputs were handled would not yet): waited for, not taken as it comes.
        status = other.wait_status("predicting",
                                   check=lambda s: int(values_of(s)["resets"]) >= 1)
        assert status is not None, other.diagnostics[-1]
        assert "jumped back" in values_of(status)["last_reset"]
        stamp, _ = other.diagnostics[-1]
        assert stamp.sec < 100, "diagnostics not stamped in bag time"
    finally:
        other.close()
        code, _ = proc.stop()
    assert code == 0


def test_two_runs_in_two_domains_do_not_see_each_other(tmp_path, side, params):
    domain, lock = claim_other_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    proc = NodeProcess(tmp_path / "node_b.log", env=env)
    other = Side("anchor_predictor_test_b", domain_id=domain)
    try:
        mine = predict(params, drop_height=13.0, speed=1.0).final_depth
        theirs = predict(params, drop_height=27.0, speed=6.0).final_depth
        assert other.wait_depth(theirs, every=lambda: other.publish_state(27.0, -6.0))
        assert side.wait_depth(mine, every=lambda: side.publish_state(13.0, -1.0))
        other.spin_for(1.0)
        assert mine not in other.depths
        assert theirs not in side.depths
        assert other.depths[-1] == theirs
    finally:
        other.close()
        proc.stop()
        lock.close()


def test_diagnostics_status_is_computed_under_the_publishing_lock(tmp_path, params):
    """
    Check that the diagnostics status is computed under the publishing lock.

    Over DDS: the statuses on /diagnostics never go back in time, though the worker
    (after each prediction) and the executor (every 10 ms here, and on each rejected
    input) publish them concurrently. Alternating good and bad inputs change the
    status message each time, so both threads publish; in consecutive messages the
    counters predictions_made and inputs_rejected and the header stamp never
    decrease.
    """
    proc = NodeProcess(tmp_path / "node_diag.log", "-r", "__ns:=/diagrace",
                       "-p", "node.diagnostic_period:=0.01")
    # Only /diagnostics is read: the results would cost this side (and the node, which
    # then sends them) far more CPU than the race itself.
    other = Side("diagrace_test", namespace="/diagrace", results=False)
    try:
        counter = iter(range(10**6))

        def feed():
            k = next(counter)
            other.publish_state(15.0 + 0.01 * (k % 500), -3.0)
            other.publish_height(-1.0)          # rejected: range must be >= 0

        seen = {"scanned": 0, "ours": 0, "last": None}    # each status looked at once

        def enough():
            for _, status in other.diagnostics[seen["scanned"]:]:
                if status.hardware_id == "/diagrace/anchor_predictor":
                    seen["ours"] += 1
                    seen["last"] = status
            seen["scanned"] = len(other.diagnostics)
            return seen["ours"] >= 1000 \
                and int(values_of(seen["last"])["predictions_made"]) >= 200
        # 120 s: about 4 s on a quiet machine; far more when its cores are shared.
        assert other.spin_until(enough, 120.0, every=feed, period=0.005), \
            (len(other.diagnostics), proc.output()[-2000:])
        ours = [(stamp.sec * 1_000_000_000 + stamp.nanosec, values_of(status))
                for stamp, status in other.diagnostics
                if status.hardware_id == "/diagrace/anchor_predictor"]
    finally:
        other.close()
        code, _ = proc.stop()
    assert code == 0
    counters = ("predictions_made", "inputs_rejected")
    for (t0, before), (t1, after) in zip(ours, ours[1:]):
        assert t1 >= t0, (t0, t1)
        for key in counters:
            assert int(after[key]) >= int(before[key]), (key, before[key], after[key])
    assert int(ours[-1][1]["inputs_rejected"]) > int(ours[0][1]["inputs_rejected"])


def test_worker_survives_a_failing_status_publish(in_process_node):
    """
    Check that the worker survives a failing status publish.

    In process: /diagnostics publishing raises (not while stopping); the worker logs
    it and serves the next requests instead of dying silently: three heights, three
    predictions, each waited for (observed), none assumed after a sleep.
    """
    node = in_process_node

    def broken(msg):
        raise RuntimeError("publish failed")
    node._diag_pub.publish = broken
    for n, height in enumerate((20.0, 19.8, 19.6), start=1):   # plausible steps
        now = node.get_clock().now().nanoseconds
        assert node.tracker.height(now, height, now).requested
        deadline = time.monotonic() + 10.0
        while node.tracker.predictions_made < n and time.monotonic() < deadline:
            time.sleep(0.01)
        assert node.tracker.predictions_made == n, (n, node.tracker.last_error)
