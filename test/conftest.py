"""Test-wide ROS isolation: loopback discovery only, a ROS_DOMAIN_ID of this test
process's own (locked so that concurrent test runs never share one), logs in a temporary
folder. Set before anything imports rclpy; child processes inherit it."""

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
