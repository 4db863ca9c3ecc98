# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 node ``anchor_monitor``: the prediction as it converges during a drop.

It prints the prediction, then a summary, then exits.

Subscribes (relative names) to ``profile`` of the predictor (reliable, transient local;
it carries the final depth and the impact speed too), ``/diagnostics`` for the predictor's
counters and ``drop_simulator/truth`` (the simulator's JSON truth, with the recording's end stamp;
subscribed to once ``profile`` has a publisher, so that a simulator waiting for it starts
its drop only when the predictor's profiles reach this monitor).
It prints one line per prediction, at most one per ``print_period`` s of measurement
time (the first, and every change of phase, always): the state predicted from (tip
depth below the mudline, negative above it; in the soil the node's dead-reckoned one),
its speed, the predicted final depth and impact speed (a prediction from the soil has
none: the one predicted last from above the mudline stays, as on the latched topic)
and the simulated phase at the state's stamp (hanging, falling, in soil), and the summary once
the node clock passes the recording's end by ``settle_time`` s; without a simulator, after
``max_duration`` s. Exit status 0 if a prediction was received, 1 otherwise.
"""

from __future__ import annotations

import json
import sys
from typing import cast

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from anchor_predictor.parameter_files import NODE_NAME
from anchor_predictor.ros import runtime
from anchor_predictor.ros.qos import LATCHED_QOS as LATCHED
from anchor_predictor.stamps import NS_PER_S, to_ns
from anchor_predictor.tracking.outputs import status_name

NS = NS_PER_S


class Monitor(Node):
    """Console view of the predictor's output."""

    def __init__(self, out=sys.stdout, **kwargs):
        super().__init__("anchor_monitor", **kwargs)
        self.out = out
        self.print_period = self.declare_parameter("print_period", 0.25).value
        self.settle_time = self.declare_parameter("settle_time", 1.0).value
        self.max_duration = self.declare_parameter("max_duration", 120.0).value
        # The predictor in this monitor's namespace, by default.
        self.predictor = self.declare_parameter("predictor_status", status_name(
            self.get_namespace().rstrip("/") + "/" + NODE_NAME)).value
        self.truth: dict | None = None
        self.status = None
        self.received = 0
        self.last: tuple | None = None      # (stamp_ns, height, speed, depth, impact)
        self.printed_ns: int | None = None
        self.printed_phase = ""
        self.done = False
        self.started_ns = self.get_clock().now().nanoseconds
        self.profile_sub = self.create_subscription(JointTrajectory, "profile",
                                                    self._on_profile, LATCHED)
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 10)
        # The truth is subscribed to once the predictor's profile is heard: the simulator
        # starts its drop when the truth has a subscriber, and a drop started before the
        # predictor and this monitor found each other lost its hanging phase from view (a
        # loaded CI machine printed no "hanging" row).
        self.truth_sub = None
        self.create_timer(0.1, self._check_end)
        self._print(f"{'time [s]':>9} {'tip depth [m]':>14} {'speed [m/s]':>12} "
                    f"{'final depth [m]':>16} {'impact [m/s]':>13}  phase")

    def _print(self, text: str) -> None:
        print(text, file=self.out, flush=True)

    def _on_truth(self, msg: String) -> None:
        self.truth = json.loads(msg.data)

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == self.predictor:
                self.status = status

    def _phase(self, stamp_ns: int) -> str:
        if self.truth is None:
            return ""
        if stamp_ns < self.truth["release_ns"]:
            return "hanging"
        if stamp_ns < self.truth["impact_ns"]:
            return "falling"
        return "in soil"

    def _on_profile(self, msg: JointTrajectory) -> None:
        if not msg.points:
            return
        self.received += 1
        first, last = msg.points[0], msg.points[-1]
        stamp = to_ns(msg.header.stamp)
        # Impact speed: the speed where the profile crosses the mudline; a profile from a
        # state in the soil has no impact ahead: the last one predicted stays.
        if first.positions[0] > 0.0:
            impact = self.last[4] if self.last is not None else None
        else:
            impact = next(p.velocities[0] for p in msg.points if p.positions[0] >= 0.0)
        self.last = (stamp, first.positions[0], first.velocities[0], last.positions[0],
                     impact)
        phase = self._phase(stamp)
        due = (self.printed_ns is None or phase != self.printed_phase
               or stamp - self.printed_ns >= self.print_period * NS)
        if due:
            self._print_line(phase)

    def _print_line(self, phase: str) -> None:
        stamp, tip, speed, depth, impact = cast(tuple, self.last)   # after a profile came
        origin = self.truth["release_ns"] if self.truth else self.started_ns
        impact_text = "" if impact is None else f"{impact:.2f}"
        self._print(f"{(stamp - origin) / NS:+9.2f} {tip:14.2f} {speed:12.2f} "
                    f"{depth:16.2f} {impact_text:>13}  {phase}")
        self.printed_ns, self.printed_phase = stamp, phase

    def _check_end(self) -> None:
        if self.truth_sub is None and self.profile_sub.get_publisher_count() > 0:
            self.truth_sub = self.create_subscription(String, "drop_simulator/truth",
                                                      self._on_truth, LATCHED)
        now = self.get_clock().now().nanoseconds
        if self.truth is not None:
            end = self.truth["end_ns"] + self.settle_time * NS
        else:
            end = self.started_ns + self.max_duration * NS
        if now >= end or now - self.started_ns > self.max_duration * NS:
            self._summary()
            self.done = True

    def _summary(self) -> None:
        if self.last is not None and self.printed_ns != self.last[0]:
            self._print_line(self._phase(self.last[0]))
        self._print("")
        if self.last is None:
            self._print("summary: no prediction received")
            return
        values = {kv.key: kv.value for kv in self.status.values} if self.status else {}
        counts = ", ".join(f"{values.get(k, '?')} {k.replace('_', ' ')}" for k in (
            "predictions_made", "requests_coalesced", "inputs_rejected"))
        _, tip, speed, depth, impact = self.last
        self._print(f"summary: {self.received} predictions received (node: {counts})")
        where = (f"{tip:.2f} m below the mudline ({values.get('state source', '?')})"
                 if tip > 0.0 else f"{-tip:.2f} m above the mudline")
        self._print(f"  last state predicted from: tip {where}, {speed:.2f} m/s down")
        if self.truth is not None:
            true_depth, true_impact = self.truth["final_depth"], self.truth["impact_speed"]
            self._print(f"  final depth:  predicted {depth:7.2f} m, simulated "
                        f"{true_depth:7.2f} m (error {depth - true_depth:+.2f} m)")
            if impact is not None:
                self._print(f"  impact speed: predicted {impact:7.2f} m/s, simulated "
                            f"{true_impact:7.2f} m/s (error {impact - true_impact:+.2f} "
                            "m/s; last predicted above the mudline)")
        else:
            self._print(f"  final depth {depth:.2f} m"
                        + ("" if impact is None else f", impact speed {impact:.2f} m/s"))
        if self.status is not None:
            level = {b"\x00": "OK", b"\x01": "WARN", b"\x02": "ERROR"}.get(
                self.status.level, "?")
            age = values.get("input_age (s)", "")
            # How long the inputs have been silent: at rest that is no fault (the
            # simulator stops with the recording; docs/ros_interface.md, "Rest").
            self._print(f"  node status: {level}: {self.status.message}"
                        + (f" (newest input {float(age):.1f} s old)" if age else ""))


def main(args: list[str] | None = None) -> int:
    """Console script ``anchor_monitor``: exit status 0 if a prediction was received."""
    return runtime.run("anchor_monitor", Monitor, args, done=lambda node: node.done,
                       status=lambda node: 0 if node is not None and node.last is not None
                       else 1)


if __name__ == "__main__":
    sys.exit(main())
