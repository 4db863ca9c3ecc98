# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""A simulated drop recorded as ``ros2 bag record`` would record the node's inputs."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from anchor_predictor.sim import drop as ds
from anchor_predictor.tracking.outputs import QosSpec

from .messages import header_message
from .qos import rosbags_qos
from .reader import typestore
from .topic_names import absolute_topic
from .writer import BagWriter


# Recorded input topics, as `ros2 bag record` names them (absolute), and their types.
INPUT_TYPES = {"/drop_height": "sensor_msgs/msg/Range",
               "/speed": "geometry_msgs/msg/TwistStamped",
               "/soil": "std_msgs/msg/String"}


# What a sensor driver typically offers: sensor-data QoS for the sensors, reliable soil.
INPUT_QOS = {"/drop_height": QosSpec(reliable=False, transient_local=False, depth=5),
             "/speed": QosSpec(reliable=False, transient_local=False, depth=5),
             "/soil": QosSpec(reliable=True, transient_local=False, depth=10)}


def write_simulated_drop(drop, path: str | Path, *, storage: str = "sqlite3",
                         force: bool = False, latency_ns: tuple[int, int] = (500_000, 2_500_000),
                         seed: int = 0, custom_data: Mapping[str, str] | None = None,
                         height_frame: str = "anchor_altimeter",
                         speed_frame: str = "anchor_imu") -> dict[str, int]:
    """
    Record a :class:`~anchor_predictor.sim.drop.SimulatedDrop` as a bag.

    Each reading is written as ``ros2 bag record`` would receive it: bag time = the
    reading's stamp plus a transport latency drawn uniformly from ``latency_ns`` (ns),
    in bag-time order, on ``/drop_height`` (Range: the altimeter metadata of
    drop_simulation), ``/speed`` (TwistStamped, ``twist.linear.z``) and ``/soil``
    (String). ``custom_data`` goes into the metadata (label synthetic data there).
    Returns the message count per topic.
    """
    types = typestore().types
    Range, TwistStamped = types["sensor_msgs/msg/Range"], types["geometry_msgs/msg/TwistStamped"]
    Twist, Vector3 = types["geometry_msgs/msg/Twist"], types["geometry_msgs/msg/Vector3"]
    String = types["std_msgs/msg/String"]
    rng = np.random.default_rng(seed)
    rows = []
    for event in drop.events():
        if event.topic == ds.TOPIC_HEIGHT:
            msg = Range(header=header_message(event.stamp_ns, height_frame),
                        radiation_type=ds.ALTIMETER_RADIATION_TYPE,
                        field_of_view=ds.ALTIMETER_FIELD_OF_VIEW,
                        min_range=ds.ALTIMETER_MIN_RANGE, max_range=ds.ALTIMETER_MAX_RANGE,
                        range=event.value, variance=0.0)
        elif event.topic == ds.TOPIC_SPEED:
            msg = TwistStamped(header=header_message(event.stamp_ns, speed_frame),
                               twist=Twist(linear=Vector3(x=0.0, y=0.0, z=event.value),
                                           angular=Vector3(x=0.0, y=0.0, z=0.0)))
        else:
            msg = String(data=event.value)
        received = event.stamp_ns + int(rng.integers(*latency_ns, endpoint=True))
        rows.append((received, absolute_topic(event.topic), msg))
    rows.sort(key=lambda row: row[0])
    with BagWriter(path, storage=storage, force=force, custom_data=custom_data) as writer:
        for topic, msgtype in INPUT_TYPES.items():
            writer.add_topic(topic, msgtype, [rosbags_qos(INPUT_QOS[topic])])
        for received, topic, msg in rows:
            writer.write(topic, received, msg)
    return dict(writer.counts)
