"""ROS_DOMAIN_ID claiming (ros_domain.py), as conftest.py, test_node.py and the demo use it."""

import os
import subprocess
import sys

import pytest

from anchor_predictor.ros.domain import (DEMO_FIRST, DEMO_LAST, FIRST, LAST, SAFE_LAST,
                                         claim_domain, domain_rotation)


def test_rotation_visits_every_id_once():
    count = LAST - FIRST + 1
    start = FIRST + os.getpid() % count
    assert domain_rotation(start) == [FIRST + (start - FIRST + k) % count
                                      for k in range(count)]
    assert domain_rotation(57, step=37)[1:] == [FIRST + (57 - FIRST + k * 37) % count
                                               for k in range(1, count)]
    for args in ((start,), (57, 37)):
        assert sorted(domain_rotation(*args)) == list(range(FIRST, LAST + 1))
    assert domain_rotation(DEMO_FIRST, first=DEMO_FIRST, last=DEMO_LAST) == list(
        range(DEMO_FIRST, DEMO_LAST + 1))


def test_domains_handed_out_avoid_the_ephemeral_port_range():
    """DDS uses UDP ports from 7400 + 250 * domain; ids above 101 reach the Linux
    ephemeral range (32768..). Tests and demo each have their own pool within 1..101."""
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
