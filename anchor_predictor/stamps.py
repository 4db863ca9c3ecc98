# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Stamps: builtin_interfaces/Time (``sec``, ``nanosec``) and integer nanoseconds.

The one conversion the node, the replay, the monitor and the bag writer share; no ROS
import, so it works with rclpy messages and rosbags' types alike.
"""

from __future__ import annotations

NS_PER_S = 1_000_000_000


def to_ns(stamp) -> int:
    """Integer ns of anything with ``sec`` and ``nanosec`` (Time, Duration)."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def split_ns(ns: int) -> tuple[int, int]:
    """(sec, nanosec) of integer ns, nanosec in [0, 1e9) (also for negative ns)."""
    return divmod(int(ns), NS_PER_S)
