# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The numpy-built CDR of the two large outputs against two independent serializers.

rosbags byte for byte (it zeroes the padding, as cdr.py does) and rclpy by its messages
after deserializing (rmw leaves padding bytes undefined, so bytes are not compared).
"""

from __future__ import annotations

import numpy as np
import pytest
from nav_msgs.msg import Path
from rclpy.serialization import deserialize_message
from trajectory_msgs.msg import JointTrajectory

from anchor_predictor import bags
from anchor_predictor.cdr import joint_trajectory_cdr, path_cdr

STAMP_NS = 1_700_000_000_123_456_789


def rosbags_path(stamp_ns, frame_id, stamps, z):
    types = bags.typestore().types
    pose, point = types["geometry_msgs/msg/Pose"], types["geometry_msgs/msg/Point"]
    identity = types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)
    poses = [types["geometry_msgs/msg/PoseStamped"](
        header=bags.header_message(int(s), frame_id),
        pose=pose(position=point(x=0.0, y=0.0, z=float(zz)), orientation=identity))
        for s, zz in zip(stamps, z)]
    return bags.serialize(types["nav_msgs/msg/Path"](
        header=bags.header_message(stamp_ns, frame_id), poses=poses), "nav_msgs/msg/Path")


# Frame ids of every length modulo 8 move the poses' doubles between the two alignments.
@pytest.mark.parametrize("frame_id", ["", "a", "ab", "abc", "mudline", "seabed_frame"])
@pytest.mark.parametrize("count", [0, 1, 2, 7])
def test_path_cdr_matches_rosbags_and_rclpy(frame_id, count):
    stamps = STAMP_NS + np.arange(count, dtype=np.int64) * 1_000_003_007
    z = np.linspace(30.0, -38.5, count)
    data = path_cdr(STAMP_NS, frame_id, stamps, z)
    assert data == bytes(rosbags_path(STAMP_NS, frame_id, stamps, z))
    msg = deserialize_message(data, Path)
    assert msg.header.frame_id == frame_id and len(msg.poses) == count
    for pose, s, zz in zip(msg.poses, stamps, z):
        assert pose.header.frame_id == frame_id
        assert pose.header.stamp.sec * 10**9 + pose.header.stamp.nanosec == s
        assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) \
            == (0.0, 0.0, zz)
        assert pose.pose.orientation.w == 1.0


@pytest.mark.parametrize("frame_id", ["", "ab", "mudline"])
def test_joint_trajectory_cdr_matches_rclpy(frame_id):
    n = 5
    depth, speed, accel = np.linspace(-20, 38, n), np.linspace(5, 0, n), np.full(n, -3.0)
    times = np.arange(n, dtype=np.int64) * 700_000_001
    msg = deserialize_message(joint_trajectory_cdr(STAMP_NS, frame_id, ["anchor_tip"],
                                                   depth, speed, accel, times),
                              JointTrajectory)
    assert msg.header.frame_id == frame_id and msg.joint_names == ["anchor_tip"]
    assert [p.positions[0] for p in msg.points] == depth.tolist()
    assert [p.velocities[0] for p in msg.points] == speed.tolist()
    assert [p.time_from_start.sec * 10**9 + p.time_from_start.nanosec
            for p in msg.points] == times.tolist()
