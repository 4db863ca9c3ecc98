#!/usr/bin/env python3
# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Memory per lifecycle cycle: the package's node against a bare rclpy lifecycle node.

One cycle is configure, activate, deactivate, cleanup. Two ways, each node in a fresh
process: *served*, the node spinning (rclpy's EventsExecutor, as ``anchor_predictor_node``
does; the package's node is the console script itself) and driven from this process
through its ``~/change_state`` service, as a lifecycle manager would; *in process*, the
node's own ``trigger_*`` calls without an executor (the transitions alone). RSS
(``/proc/<pid>/statm``) after ``--warmup`` cycles (an eighth of them served) and then
20 times over ``--cycles`` (``--served-cycles``); the growth per cycle is the
least-squares slope of RSS over cycles. The bare node (``BareLifecycleNode`` below)
creates in configure and destroys in cleanup the same kinds of entities as the
package's ``Pipeline``: subscriptions to Range, TwistStamped and String (two with QoS
overriding options), four lifecycle publishers (JointTrajectory, two Float64, Path), two
timers (one on a steady clock of its own), one graph query and three worker threads,
and it publishes a DiagnosticArray of about the same size on every transition. What the
bare node grows is rclpy's (and rcl's and Fast DDS's) share; the difference is the package's.

A second pass of each, with tracemalloc, splits the Python-level growth by the frame
that allocated it (the package, rclpy, other): the package's own, per cycle, is the
number to hold near zero.

    .venv/bin/python scripts/benchmark_lifecycle_memory.py [--cycles 2000]
        [--served-cycles 200] [--warmup 200] [--traced-cycles 300]

Loopback only, in a ROS domain of its own (claimed like the demo's when ROS_DOMAIN_ID
is unset). About 2-4 minutes on the 2-core machine: a served cycle is four service calls,
70-90 ms when quiet, several times that under load.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from bench_common import REPO, isolate_ros, machine

_LOCK = isolate_ros()   # before rclpy is imported (here and in the child processes)
KINDS = ("package", "bare")
# RSS read this many times over a run, for the slope.
CHECKS = 20


def rss_kib() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def _bare_node_class():
    import threading

    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from geometry_msgs.msg import TwistStamped
    from nav_msgs.msg import Path
    from rclpy.clock import Clock, ClockType
    from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
    from rclpy.qos import qos_profile_sensor_data
    from rclpy.qos_overriding_options import QoSOverridingOptions
    from sensor_msgs.msg import Range
    from std_msgs.msg import Float64, String
    from trajectory_msgs.msg import JointTrajectory

    class BareLifecycleNode(LifecycleNode):
        """The package's entities per configure, without the package (module doc)."""

        def __init__(self):
            super().__init__("bare_lifecycle")
            self._diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
            self._parts = None

        def _status(self, message):
            values = [KeyValue(key=f"key {i}", value=str(i)) for i in range(70)]
            msg = DiagnosticArray(status=[DiagnosticStatus(name="bare", message=message,
                                                           values=values)])
            self._diag.publish(msg)

        def on_configure(self, state):
            qos = QoSOverridingOptions.with_default_policies
            subs = [self.create_subscription(Range, "drop_height", lambda m: None,
                                             qos_profile_sensor_data,
                                             qos_overriding_options=qos()),
                    self.create_subscription(TwistStamped, "speed", lambda m: None,
                                             qos_profile_sensor_data,
                                             qos_overriding_options=qos()),
                    self.create_subscription(String, "soil", lambda m: None,
                                             qos_profile_sensor_data)]
            pubs = [self.create_lifecycle_publisher(t, n, 1) for t, n in (
                (JointTrajectory, "profile"), (Float64, "final_depth"),
                (Float64, "impact_speed"), (Path, "predicted_path"))]
            # The status period on the node clock, the soil watch on a steady clock of
            # its own (as soil_subscriptions.py), which asks the graph.
            timers = [self.create_timer(1.0, lambda: None),
                      self.create_timer(0.5, lambda: None,
                                        clock=Clock(clock_type=ClockType.STEADY_TIME))]
            self.get_publishers_info_by_topic("/soil")
            stop = threading.Event()
            # The prediction, band and plan workers.
            workers = [threading.Thread(target=stop.wait) for _ in range(3)]
            for worker in workers:
                worker.start()
            self._parts = (subs, pubs, timers, stop, workers)
            self._status("configured")
            return TransitionCallbackReturn.SUCCESS

        def on_activate(self, state):
            super().on_activate(state)
            self._status("active")
            return TransitionCallbackReturn.SUCCESS

        def on_deactivate(self, state):
            super().on_deactivate(state)
            self._status("inactive")
            return TransitionCallbackReturn.SUCCESS

        def on_cleanup(self, state):
            subs, pubs, timers, stop, workers = self._parts
            stop.set()
            for worker in workers:
                worker.join()
            for t in timers:
                t.cancel()
                self.destroy_timer(t)
            for s in subs:
                self.destroy_subscription(s)
            for p in pubs:
                self.destroy_lifecycle_publisher(p)
            self._parts = None
            self._status("unconfigured")
            return TransitionCallbackReturn.SUCCESS

    return BareLifecycleNode


def serve_bare() -> int:
    """Spin the bare node until SIGINT/SIGTERM or its driver is gone (the served bare node)."""
    import rclpy
    from rclpy.experimental import EventsExecutor

    from anchor_predictor.ros import runtime
    driver = os.getppid()
    stop = runtime.init_with_stop_signals([])    # the package's own stop handling
    node = _bare_node_class()()
    executor = EventsExecutor()
    executor.add_node(node)
    # An orphan (the driver killed by a timeout) ends itself instead of lingering.
    runtime.spin_until(executor, stop, lambda: os.getppid() != driver)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def rss_of(pid: int) -> int:
    with open(f"/proc/{pid}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def served(kind: str, cycles: int, warmup: int) -> dict:
    """Start ``kind`` as a spinning process and cycle it through ``~/change_state``."""
    import signal
    import tempfile

    import rclpy
    import rclpy.executors
    from lifecycle_msgs.msg import Transition
    from lifecycle_msgs.srv import ChangeState, GetState
    if kind == "package":
        name = "/anchor_predictor"
        command = [str(Path(sys.executable).parent / "anchor_predictor_node"), "--ros-args",
                   "--params-file", str(REPO / "config" / "params.yaml"),
                   "-p", "autostart:=false", "--log-level", "warn"]
    else:
        name = "/bare_lifecycle"
        command = [sys.executable, __file__, "--serve-bare"]
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
    rclpy.init()
    driver = rclpy.create_node("lifecycle_memory_driver")
    client = driver.create_client(ChangeState, f"{name}/change_state")
    # One executor for every call (rclpy.spin_until_future_complete makes one per call).
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(driver)
    try:
        if not client.wait_for_service(timeout_sec=60.0):
            raise SystemExit(f"{kind}: no {name}/change_state")
        # Fast DDS drops a reply while the server has not matched this side's reply
        # reader yet (test/ros_harness.py until_answered): a read-only call answered
        # first shows replies come back, before a transition is asked for.
        state = driver.create_client(GetState, f"{name}/get_state")
        for _ in range(60):
            future = state.call_async(GetState.Request())
            executor.spin_until_future_complete(future, timeout_sec=1.0)
            if future.result() is not None:
                break
        else:
            raise SystemExit(f"{kind}: {name}/get_state never answered")
        steps = (Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE,
                 Transition.TRANSITION_DEACTIVATE, Transition.TRANSITION_CLEANUP)

        def cycle():
            for step in steps:
                future = client.call_async(ChangeState.Request(
                    transition=Transition(id=step)))
                executor.spin_until_future_complete(future, timeout_sec=30.0)
                if future.result() is None or not future.result().success:
                    raise SystemExit(f"{kind}: transition {step} failed")

        for _ in range(warmup):
            cycle()
        points, started = [(0, rss_of(proc.pid))], time.monotonic()
        for n in range(1, cycles + 1):
            cycle()
            if n % max(cycles // CHECKS, 1) == 0:
                points.append((n, rss_of(proc.pid)))
        return {"kind": kind, "cycles": cycles, "points": points,
                "seconds": time.monotonic() - started}
    finally:
        executor.shutdown()
        driver.destroy_node()
        rclpy.try_shutdown()        # a SIGINT/SIGTERM here has shut it down already
        proc.send_signal(signal.SIGINT)
        proc.wait(30.0)


def child(kind: str, cycles: int, warmup: int, traced: bool) -> dict:
    """Run the cycles of one node in this process; return what was measured."""
    import gc
    import tracemalloc

    import rclpy
    from rclpy.parameter import Parameter
    rclpy.init()
    if kind == "package":
        from anchor_predictor.ros.node import PredictorNode
        node = PredictorNode(parameter_overrides=[Parameter("autostart", value=False)])
        import logging   # the node's INFO line per transition: not the memory asked for
        logging.disable(logging.INFO)
        node.get_logger().set_level(rclpy.logging.LoggingSeverity.WARN)
    else:
        node = _bare_node_class()()

    def cycle():
        for step in (node.trigger_configure, node.trigger_activate,
                     node.trigger_deactivate, node.trigger_cleanup):
            step()

    if traced:
        # From before the warm-up: a bounded cache that replaces its entries (the
        # model's tables of the last parameter sets) then cancels out instead of showing
        # as growth (entries made before the start would not be traced).
        tracemalloc.start(30)
    for _ in range(warmup):
        cycle()
    gc.collect()
    out = {"kind": kind, "cycles": cycles}
    if traced:
        before = tracemalloc.take_snapshot()
    points, started = [(0, rss_kib())], time.monotonic()
    for n in range(1, cycles + 1):
        cycle()
        if n % max(cycles // CHECKS, 1) == 0 and not traced:
            points.append((n, rss_kib()))
    out["seconds"] = time.monotonic() - started
    if traced:
        gc.collect()
        stats = tracemalloc.take_snapshot().compare_to(before, "traceback")
        split = {"package": 0, "rclpy": 0, "other": 0}
        for st in stats:
            where = st.traceback[-1].filename      # the frame that allocated
            part = ("package" if f"{os.sep}anchor_predictor{os.sep}" in where
                    else "rclpy" if f"{os.sep}rclpy{os.sep}" in where else "other")
            split[part] += st.size_diff
        out["python_bytes"] = split
    else:
        out["points"] = points
    node.destroy_node()
    rclpy.shutdown()
    return out


def slope(points: list[tuple[int, int]]) -> float:
    """Return the least-squares slope of RSS (KiB) over cycles."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    return sum((x - mx) * (y - my) for x, y in points) / sum((x - mx) ** 2 for x, _ in points)


def run_child(kind: str, cycles: int, warmup: int, traced: bool) -> dict:
    proc = subprocess.run([sys.executable, __file__, "--child", kind, "--cycles", str(cycles),
                           "--warmup", str(warmup)] + (["--traced"] if traced else []),
                          capture_output=True, text=True, timeout=900, cwd=REPO)
    if proc.returncode != 0:
        raise SystemExit(f"{kind}: exit status {proc.returncode}\n{proc.stderr[-3000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--cycles", type=int, default=2000)
    parser.add_argument("--served-cycles", type=int, default=200)
    parser.add_argument("--warmup", type=int, default=200)
    parser.add_argument("--traced-cycles", type=int, default=300)
    parser.add_argument("--child", choices=KINDS)
    parser.add_argument("--traced", action="store_true")
    parser.add_argument("--serve-bare", action="store_true")
    args = parser.parse_args()
    if args.serve_bare:
        return serve_bare()
    if args.child:
        print(json.dumps(child(args.child, args.cycles, args.warmup, args.traced)))
        return 0
    print(f"lifecycle memory ({machine()}; configure, activate, deactivate, cleanup; "
          f"{args.warmup} warm-up cycles first)", flush=True)
    for way, cycles, run in (
            ("served", args.served_cycles,
             lambda kind: served(kind, args.served_cycles, args.warmup // 8)),
            ("in process", args.cycles,
             lambda kind: run_child(kind, args.cycles, args.warmup, False))):
        rss = {}
        for kind in KINDS:
            r = run(kind)
            first, last = r["points"][0][1], r["points"][-1][1]
            rss[kind] = slope(r["points"])
            print(f"  {way:10s} {kind:8s} RSS {first / 1024:7.2f} -> {last / 1024:7.2f} MiB"
                  f" over {cycles} cycles: {rss[kind]:5.2f} KiB per cycle "
                  f"({r['seconds'] / cycles * 1e3:.1f} ms per cycle)", flush=True)
        print(f"  {way:10s} the package's share: {rss['package'] - rss['bare']:+.2f} KiB "
              "per cycle (RSS, package minus bare)", flush=True)
    for kind in KINDS:
        r = run_child(kind, args.traced_cycles, args.warmup, True)
        per = {k: v / args.traced_cycles for k, v in r["python_bytes"].items()}
        print(f"  {kind:8s} Python-level growth (tracemalloc, {args.traced_cycles} cycles): "
              + ", ".join(f"{k} {v:+.0f} B" for k, v in per.items()) + " per cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
