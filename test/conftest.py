# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Test-wide ROS isolation, set before anything imports rclpy.

Test-wide ROS isolation: loopback discovery only, a ROS_DOMAIN_ID of this test
process's own (locked so that concurrent test runs never share one), logs in a temporary
folder. Set before anything imports rclpy; child processes inherit it.
"""

import os
import tempfile

from anchor_predictor.ros.domain import (FIRST, LAST, claim_domain,  # no rclpy import
                                         domain_rotation)

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_STATIC_PEERS", None)
os.environ["ROS_LOG_DIR"] = tempfile.mkdtemp(prefix="anchor_predictor_roslog_")

# The first free domain id in FIRST..LAST (1..80: below the ids whose DDS ports fall in
# the ephemeral range, see ros_domain), from a start that depends on the pid, locked for
# the life of this process (the open lock file is kept in _held).
_domain, _held = claim_domain(domain_rotation(FIRST + os.getpid() % (LAST - FIRST + 1)))
os.environ["ROS_DOMAIN_ID"] = str(_domain)


# -- the `ros` marker ------------------------------------------------------------------
# Tests that start ROS (rclpy in-process, or node/simulator/monitor/colcon subprocesses)
# or import rclpy carry the marker `ros`, applied here by module or test name so that test
# files need no decorator. `pytest -m "not ros"` runs the pure tests; `make test` runs all.
import sys  # noqa: E402

import pytest  # noqa: E402

# Whole modules: every test in them starts ROS (the first two import rclpy at the top).
ROS_MODULES = frozenset({"test_node.py", "test_replay_live.py", "test_node_demo.py",
                         "test_lifecycle.py",
                         "test_colcon.py", "test_node_integration.py", "test_cdr.py",
                         "test_node_profiles.py", "test_node_band.py", "test_node_plan.py",
                         "test_parameter_files_rcl.py", "test_node_plan_profile.py",
                         "test_node_inputs_defects.py", "test_node_padeye.py",
                         "test_parallel_domains.py", "test_node_bearing_friction.py",
                         "test_node_faults.py"})
# Single tests in otherwise pure modules that import rclpy (module::test name).
ROS_TESTS = frozenset({
    "test_outputs.py::test_the_node_publishes_exactly_the_outputs_with_their_qos",
    "test_replay.py::test_output_bag_is_read_by_rosbags_and_rclpy",
    "test_replay.py::test_outputs_are_filled_exactly_as_the_node_fills_them",
    "test_replay_robustness.py::test_play_of_an_unreadable_bag_is_a_clear_error",  # rclpy
    "test_replay_band.py::test_band_messages_are_filled_exactly_as_the_node_fills_them",
    "test_fins.py::test_the_node_declares_the_fin_count_as_an_integer",
})


def pytest_configure(config):
    config.addinivalue_line("markers", "linter: an ament linter over the sources")
    config.addinivalue_line("markers", "ros: starts ROS (rclpy in-process or node "
                            "subprocesses) or imports rclpy; deselect with -m 'not ros'")


def _ros_deselected(config) -> bool:
    """Return True when the -m expression refuses a test whose only marker is `ros`."""
    expression = config.getoption("markexpr", "") or ""
    if "ros" not in expression:
        return False
    try:
        from _pytest.mark.expression import Expression
        return not Expression.compile(expression).evaluate(
            lambda name, **kwargs: name == "ros")
    except Exception:  # a pytest without this API: collect, deselect later
        return False


def pytest_ignore_collect(collection_path, config):
    # Not even imported when deselected: test_node.py imports rclpy at the top.
    if collection_path.name in ROS_MODULES and _ros_deselected(config):
        return True
    return None


# The longest modules, longest first (seconds of test time per file, summed from
# --durations on a quiet fresh clone, 2026-12-17): with --dist loadfile a worker takes a
# whole file, so a long file handed out last keeps one worker busy while the other idles.
# ROS files (33-5 s) and pure ones (9-3 s) in one order, so that both `make test` and
# `pytest -m "not ros"` start with their longest. The rest keep their order.
LONG_MODULES = ("test_node.py", "test_node_integration.py", "test_replay_live.py",
                "test_lifecycle.py", "test_replay.py", "test_node_band.py",
                "test_node_demo.py", "test_calibration_misspecified.py", "test_lint.py",
                "test_node_plan.py", "test_node_inputs_defects.py",
                "test_calibration_cli.py", "test_node_plan_profile.py", "test_calibration.py",
                "test_parallel_domains.py", "test_band.py", "test_outputs.py",
                "test_node_profiles.py", "test_replay_robustness.py", "test_cli.py",
                "test_node_padeye.py", "test_parameter_files_rcl.py", "test_planning.py",
                "test_replay_band.py", "test_calibration_bayes.py", "test_colcon.py",
                "test_layers.py", "test_compare_models.py", "test_tracking_rest.py",
                "test_tracking_gates.py", "test_cli_band.py", "test_prediction.py",
                "test_options.py")


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.path.name
        name = item.originalname if hasattr(item, "originalname") else item.name
        if module in ROS_MODULES or f"{module}::{name}" in ROS_TESTS:
            item.add_marker(pytest.mark.ros)
    rank = {module: k for k, module in enumerate(LONG_MODULES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: in-file order


# What this process's own collection did, for test_markers.py: a `-m "not ros"` run over
# the whole of test/ is itself the collection that test checks, and needs no second one.
COLLECTION: dict = {}


def pytest_collection_finish(session):
    COLLECTION.update(
        markexpr=session.config.getoption("markexpr", "") or "",
        errors=session.testsfailed, rclpy_loaded="rclpy" in sys.modules,
        modules=frozenset(name.split(".")[-1] for name in sys.modules
                          if name.startswith("test.test_")),
        nodeids=[item.nodeid for item in session.items])


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    # A test that imports rclpy without the `ros` marker is an error (it would make
    # `pytest -m "not ros"` load ROS); detectable only while rclpy is not yet loaded,
    # i.e. in a `-m "not ros"` run, where the ROS modules are not even collected.
    before = "rclpy" in sys.modules
    result = yield  # re-raises the test's own failure
    if not before and "rclpy" in sys.modules and item.get_closest_marker("ros") is None:
        pytest.fail(f"{item.nodeid} imports rclpy but is not marked `ros`: add it to "
                    "ROS_MODULES or ROS_TESTS in test/conftest.py", pytrace=False)
    return result


@pytest.fixture(scope="module")
def params():
    """Return the bundled parameters (config/params.yaml); a module may define its own."""
    from anchor_predictor.model import load_parameters
    from .helpers import PARAMS_FILE
    return load_parameters(PARAMS_FILE)
