# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 node ``drop_simulator``: the sensor readings of one simulated drop.

In real time, as the vessel's sensors would publish them, then it exits.

The readings come from :func:`anchor_predictor.sim.drop.simulate_drop` (hanging
with heave, release, free fall, penetration; noisy altimeter and IMU velocity; one soil
message). The truth is the library's prediction on ``params_file`` with the ``soil``
changes applied, so the predictor node, started on the params file alone, converges on
it once the soil message arrives.

Topics (relative names):

- ``drop_height`` sensor_msgs/Range, ``speed`` geometry_msgs/TwistStamped: sensor-data
  QoS (best effort), as sensor drivers publish;
- ``soil`` std_msgs/String: reliable, transient local;
- ``drop_simulator/truth`` std_msgs/String, reliable, transient local: JSON with the
  simulated ``drop_height`` (m), ``impact_speed`` (m/s), ``final_depth`` (m) and the
  stamps (ns) ``start_ns``, ``release_ns``, ``impact_ns``, ``rest_ns``, ``end_ns``,
  published before the first reading (the monitor reads it).

Parameters: ``params_file`` (""= bundled config/params.yaml), ``soil`` (YAML/JSON
``soil.*`` changes to the file's soil: the simulated seabed), ``drop_height`` m,
``hang_time`` s, ``rest_time`` s, ``altimeter_rate`` Hz, ``imu_rate`` Hz,
``altimeter_noise`` m, ``speed_noise`` m/s, ``seed``, ``frame_id``,
``wait_for_subscribers`` s (start once drop_height, speed and soil have a subscriber,
or after this long), ``wait_for_monitor`` (also wait for a subscriber of the truth).
"""

from __future__ import annotations

import json
import sys

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Range
from std_msgs.msg import String

from anchor_predictor.parameter_files import default_params_path, load_parameters
from anchor_predictor.physics.schema.specs import ParameterError
from anchor_predictor.ros import runtime
from anchor_predictor.ros.qos import LATCHED_QOS as LATCHED
from anchor_predictor.sim import drop as sim
from anchor_predictor.tracking import InputRejected, parse_soil

# The simulated site: stiffer than the params file's Kaolin, with some mudline strength.
DEFAULT_SOIL = "soil.strength_gradient: 1800.0\nsoil.mudline_strength: 1000.0\n"
TICK_S = 0.005
LINGER_S = 1.0  # after the last reading, so that reliable subscribers get the tail


class DropSimulator(Node):
    """Publish one :class:`~anchor_predictor.sim.drop.SimulatedDrop`."""

    def __init__(self, **kwargs):
        super().__init__("drop_simulator", **kwargs)
        get = self._declare
        params_file = get("params_file", "")
        soil = get("soil", DEFAULT_SOIL)
        self.frame_id = get("frame_id", "altimeter")
        self.wait_s = get("wait_for_subscribers", 10.0)
        self.wait_for_monitor = get("wait_for_monitor", False)
        settings = dict(drop_height=get("drop_height", 30.0),
                        hang_time=get("hang_time", 2.0), rest_time=get("rest_time", 1.0),
                        altimeter_rate=get("altimeter_rate", 10.0),
                        imu_rate=get("imu_rate", 20.0),
                        altimeter_noise=get("altimeter_noise", 0.05),
                        speed_noise=get("speed_noise", 0.03), seed=get("seed", 1))
        truth = load_parameters(params_file or default_params_path())
        if soil.strip():
            truth = truth.updated(parse_soil(soil))
        self.settings, self.truth = settings, truth
        self.height_pub = self.create_publisher(Range, sim.TOPIC_HEIGHT,
                                                qos_profile_sensor_data)
        self.speed_pub = self.create_publisher(TwistStamped, sim.TOPIC_SPEED,
                                               qos_profile_sensor_data)
        self.soil_pub = self.create_publisher(String, sim.TOPIC_SOIL, LATCHED)
        self.truth_pub = self.create_publisher(String, "drop_simulator/truth", LATCHED)
        self.events: list[sim.SensorEvent] = []
        self.next_event = 0
        self.finished = False
        self.created_ns = self.get_clock().now().nanoseconds
        self.started = False
        self.finish_ns = None
        self.timer = self.create_timer(TICK_S, self._tick)

    def _declare(self, name, default):
        return self.declare_parameter(name, default).value

    def _subscribed(self) -> bool:
        publishers = [self.height_pub, self.speed_pub, self.soil_pub]
        if self.wait_for_monitor:
            publishers.append(self.truth_pub)
        return all(p.get_subscription_count() > 0 for p in publishers)

    def _start(self, now_ns: int) -> None:
        drop = sim.simulate_drop(self.truth, start_ns=now_ns, **self.settings)
        self.events = list(drop.events())
        self.truth_pub.publish(String(data=json.dumps({
            "drop_height": drop.drop_height, "impact_speed": drop.impact_speed,
            "final_depth": drop.final_depth, "start_ns": drop.start_ns,
            "release_ns": drop.release_ns, "impact_ns": drop.impact_ns,
            "rest_ns": drop.rest_ns, "end_ns": drop.end_ns})))
        self.started = True
        self.get_logger().info(
            f"simulating a release from {drop.drop_height:g} m after "
            f"{self.settings['hang_time']:g} s hanging: {len(self.events)} readings over "
            f"{drop.duration:.1f} s; truth: impact {drop.impact_speed:.2f} m/s, final "
            f"depth {drop.final_depth:.2f} m")

    def _tick(self) -> None:
        now = self.get_clock().now().nanoseconds
        if not self.started:
            if self._subscribed() or now - self.created_ns > self.wait_s * 1e9:
                self._start(now)
            return
        while self.next_event < len(self.events) and \
                self.events[self.next_event].stamp_ns <= now:
            self._publish(self.events[self.next_event])
            self.next_event += 1
        if self.next_event >= len(self.events):
            if self.finish_ns is None:
                self.finish_ns = now
            elif now - self.finish_ns > LINGER_S * 1e9:
                self.finished = True

    def _publish(self, event: sim.SensorEvent) -> None:
        stamp = rclpy.time.Time(nanoseconds=event.stamp_ns).to_msg()
        if event.topic == sim.TOPIC_HEIGHT:
            msg = Range(radiation_type=sim.ALTIMETER_RADIATION_TYPE,
                        field_of_view=sim.ALTIMETER_FIELD_OF_VIEW,
                        min_range=sim.ALTIMETER_MIN_RANGE,
                        max_range=sim.ALTIMETER_MAX_RANGE, range=event.value)
            msg.header.stamp, msg.header.frame_id = stamp, self.frame_id
            self.height_pub.publish(msg)
        elif event.topic == sim.TOPIC_SPEED:
            msg = TwistStamped()
            msg.header.stamp, msg.header.frame_id = stamp, "anchor"
            msg.twist.linear.z = event.value
            self.speed_pub.publish(msg)
        else:
            self.soil_pub.publish(String(data=event.value))


def main(args: list[str] | None = None) -> int:
    """Console script ``drop_simulator``: exits 0 after the drop (or on SIGINT/SIGTERM)."""
    return runtime.run("drop_simulator", DropSimulator, args,
                       refusals=(ParameterError, InputRejected, ValueError),
                       done=lambda node: node.finished)


if __name__ == "__main__":
    sys.exit(main())
