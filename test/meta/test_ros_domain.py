# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""ROS_DOMAIN_ID claiming (ros_domain.py), as conftest.py, ros/test_node.py and the demo use it."""

import os
import subprocess
import sys

import pytest

from anchor_predictor.ros.domain import (DEMO_FIRST, DEMO_LAST, FIRST, LAST, SAFE_LAST,
                                         claim_domain, domain_rotation)


@pytest.mark.parametrize("step", [1, 37])
def test_rotation_visits_every_id_once(step):
    """
    Check that the rotation visits every id once.

    Properties only: every id of the pool once, from the given start on, and runs
    from distinct starts apart at every position (two claimers never try the same id
    in lock-step).
    """
    pool = list(range(FIRST, LAST + 1))
    runs = {start: domain_rotation(start, step=step) for start in pool}
    for start, run in runs.items():
        assert run[0] == start
        assert len(run) == len(pool) and sorted(run) == pool
    for a in pool:
        for b in pool:
            if a != b:
                assert all(x != y for x, y in zip(runs[a], runs[b])), (a, b, step)
    demo = domain_rotation(90, step=step, first=DEMO_FIRST, last=DEMO_LAST)
    assert demo[0] == 90 and sorted(demo) == list(range(DEMO_FIRST, DEMO_LAST + 1))


def test_domains_handed_out_avoid_the_ephemeral_port_range():
    """
    Check that the domains handed out avoid the ephemeral port range.

    DDS uses UDP ports from 7400 + 250 * domain; ids above 101 reach the Linux
    ephemeral range (32768..). Tests and demo each have their own pool within 1..101.
    """
    tests, demo = set(range(FIRST, LAST + 1)), set(range(DEMO_FIRST, DEMO_LAST + 1))
    assert not tests & demo and 0 not in tests | demo
    assert max(tests | demo) <= SAFE_LAST == 101
    assert 7400 + 250 * SAFE_LAST < 32768 <= 7400 + 250 * (SAFE_LAST + 1)
    mine = int(os.environ["ROS_DOMAIN_ID"])     # conftest.py's
    assert mine in tests
    domain, handle = claim_domain(domain_rotation(mine, step=37)[1:])   # test_node's
    handle.close()
    assert domain in tests
    from anchor_predictor.ros import demo as demo_module
    domain, handle = demo_module.claim_domain()
    handle.close()
    assert domain in demo


def test_a_claimed_domain_is_not_claimed_again():
    mine = int(os.environ["ROS_DOMAIN_ID"])     # held by conftest.py for this process
    with pytest.raises(RuntimeError, match="no free ROS_DOMAIN_ID"):
        claim_domain([mine])
    domain, handle = claim_domain(domain_rotation(mine, step=37)[1:])
    try:
        assert domain != mine
        with pytest.raises(RuntimeError):
            claim_domain([domain])
    finally:
        handle.close()


def test_importable_before_rclpy():
    code = ("import sys, anchor_predictor.ros.domain; "
            "print([m for m in sys.modules if m.split('.')[0] == 'rclpy'])")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0 and result.stdout.strip() == "[]", result.stderr
