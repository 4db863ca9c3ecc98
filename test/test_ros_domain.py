"""ROS_DOMAIN_ID claiming (ros_domain.py), as conftest.py, test_node.py and the demo use it."""

import os
import subprocess
import sys

import pytest

from anchor_predictor.ros_domain import claim_domain, domain_rotation


def test_rotation_visits_every_id_once():
    start = 1 + os.getpid() % 200
    assert domain_rotation(start) == [1 + (start - 1 + k) % 200 for k in range(200)]
    assert domain_rotation(57, step=37)[1:] == [1 + (56 + k * 37) % 200
                                               for k in range(1, 200)]
    for args in ((start,), (57, 37)):
        assert sorted(domain_rotation(*args)) == list(range(1, 201))
    assert domain_rotation(101, first=101, last=200) == list(range(101, 201))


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
    code = ("import sys, anchor_predictor.ros_domain; "
            "print([m for m in sys.modules if m.split('.')[0] == 'rclpy'])")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0 and result.stdout.strip() == "[]", result.stderr
