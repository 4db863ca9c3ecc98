# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Mark every test below test/ros/ `ros`: the tests that start ROS or import rclpy.

No list of names: a module is a ROS test by being here. test/conftest.py leaves this
folder out of the collection when the `-m` expression deselects `ros`, so that its
modules, which import rclpy at the top, are not even imported then.
"""

from pathlib import Path

import pytest

ROS_DIR = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.resolve().is_relative_to(ROS_DIR):
            item.add_marker(pytest.mark.ros)
