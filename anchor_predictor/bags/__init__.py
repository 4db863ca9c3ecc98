# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
rosbag2 recordings with the pure-Python ``rosbags`` library (no rclpy, no rosbag2).

Reading (:mod:`.reader`), writing (:mod:`.writer`), QoS records (:mod:`.qos`), messages
built as CDR (:mod:`.messages`), topic names as a bag holds them (:mod:`.topic_names`)
and a simulated drop recorded as the node's inputs (:mod:`.recording`). The names below
are the package's public interface.
"""

from .messages import header_message, joint_trajectory_cdr, path_cdr, time_message
from .qos import offered_spec, rosbags_qos
from .reader import (BAG_VERSION, STORAGES, BagError, BagReader, BagWriteError, MessageError,
                     RawMessage, TopicInfo, deserialize, is_bag_directory, serialize,
                     typestore)
from .recording import INPUT_QOS, INPUT_TYPES, write_simulated_drop
from .topic_names import absolute_topic
from .writer import BagWriter

__all__ = ["BAG_VERSION", "INPUT_QOS", "INPUT_TYPES", "STORAGES", "BagError", "BagReader",
           "BagWriteError", "BagWriter", "MessageError", "RawMessage", "TopicInfo",
           "absolute_topic", "deserialize", "header_message", "is_bag_directory",
           "joint_trajectory_cdr", "offered_spec", "path_cdr", "rosbags_qos", "serialize",
           "time_message", "typestore", "write_simulated_drop"]
